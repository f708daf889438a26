// Sampling an area light's diced surface (see area_light.h).
#include "area_light.h"

#include <algorithm>
#include <cmath>

#include "sampling.h"

namespace dice::detail {

void GridAreaLight::build() const {
  std::call_once(once_, [this] {
    rays_.prepare();
    const Scene& scene = rays_.scene();
    for (uint32_t gi = 0; gi < rays_.grid_count(); ++gi) {
      const RayGrid& rg = rays_.grid(gi);
      if (scene.objects[rg.object].attributes->area_light != light_) continue;
      const Grid& g = rg.grid;
      for (int v = 0; v + 1 < g.nv; ++v)
        for (int u = 0; u + 1 < g.nu; ++u) {
          const size_t i00 = g.index(u, v), i10 = g.index(u + 1, v), i11 = g.index(u + 1, v + 1),
                       i01 = g.index(u, v + 1);
          // The micropolygon's side that Ng points to (the mean of its corners').
          const V3 ng = g.Ng.get(i00) + g.Ng.get(i10) + g.Ng.get(i11) + g.Ng.get(i01);
          for (int half = 0; half < 2; ++half) {
            const V3 a = g.P.get(i00), b = g.P.get(half ? i11 : i10), c = g.P.get(half ? i01 : i11);
            Tri t{a, b - a, c - a, (b - a).cross(c - a)};
            const float len = t.n.length();
            if (!(len > 0) || !std::isfinite(len)) continue;
            t.n /= len;
            if (t.n.dot(ng) < 0) t.n = -t.n;
            area_ += 0.5 * double(len);
            tris_.push_back(t);
            cdf_.push_back(area_);
          }
        }
    }
  });
}

float GridAreaLight::area() const {
  build();
  return float(area_);
}

bool GridAreaLight::sample(std::uint64_t seed, int point, int k, const float*, float P[3], float N[3]) const {
  build();
  if (tris_.empty() || !(area_ > 0)) return false;
  const rays::Rotation rot = rays::rotation(seed, uint64_t(point));
  float u1 = float(k) / float(std::max(1, samples_)) + rot.r1;
  u1 -= std::floor(u1);
  float u2 = rays::radical_inverse(uint32_t(k)) + rot.r2;
  u2 -= std::floor(u2);
  // The triangle holding area u1 * total; u1 rescaled within it is the sample's first coordinate.
  const double target = double(u1) * area_;
  const size_t i = std::min(size_t(std::upper_bound(cdf_.begin(), cdf_.end(), target) - cdf_.begin()), tris_.size() - 1);
  const double lo = i ? cdf_[i - 1] : 0.0, span = cdf_[i] - lo;
  const float r = span > 0 ? float(std::clamp((target - lo) / span, 0.0, 1.0)) : 0.5f;
  // Uniform in the triangle: sqrt warp.
  const float sr = std::sqrt(r);
  const Tri& t = tris_[i];
  const V3 p = t.a + t.e1 * (sr * (1 - u2)) + t.e2 * (sr * u2);
  P[0] = p.x, P[1] = p.y, P[2] = p.z;
  N[0] = t.n.x, N[1] = t.n.y, N[2] = t.n.z;
  return true;
}

}  // namespace dice::detail
