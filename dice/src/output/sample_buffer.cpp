// The stochastic hider's sampling half: sample positions and exact micropolygon coverage.
// Each quad micropolygon is two triangles sharing its (u,v)-(u+1,v+1) diagonal. Coverage uses
// edge functions evaluated in double from float inputs, always with the edge's endpoints in a
// canonical (lexicographic) order, so the two triangles on either side of an edge compute the
// very same number with opposite signs; a sample exactly on an edge (value 0) belongs to the
// side whose directed edge satisfies the tie rule (dy < 0, or dy == 0 and dx > 0), which is the
// same as nudging the sample by an infinitesimal (1, epsilon): never both sides, never neither.
// Visible hits become fragments: an opaque one replaces the sample's opaque slot when nearer;
// transparent ones go on the sample's list (composited in resolve.cpp).
#include <algorithm>
#include <cmath>

#include "dice/output/sample_buffer.h"
#include "sample_hash.h"

namespace dice {

namespace {

constexpr size_t kMaxFragments = size_t(1) << 24;  // per bucket; beyond, transparent hits drop

float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

void HiderStats::add(const HiderStats& o) {
  grids += o.grids;
  micropolygons += o.micropolygons;
  sample_tests += o.sample_tests;
  fragments += o.fragments;
  culled_micropolygons += o.culled_micropolygons;
}

struct SampleBuffer::Triangle {
  int v[3];  // grid vertex indices, counter-clockwise in the edge-function sense (area > 0)
  double ex[3], ey[3];     // canonical base point of edge i (edge i goes v[i] -> v[(i+1)%3])
  double edx[3], edy[3];   // canonical direction
  double sign[3];          // +1 if canonical == directed, -1 otherwise
  bool owns[3];            // tie rule for the directed edge
  double inv_area;
  int flat_vertex;
  float bx0, by0, bx1, by1;  // bound
};

SampleBuffer::SampleBuffer(const HiderOptions& options, std::vector<AovSpec> aovs)
    : options_(options), aovs_(std::move(aovs)) {
  // Limits: bad options never make a bucket unbounded.
  options_.xsamples = std::clamp(options_.xsamples, 1, 64);
  options_.ysamples = std::clamp(options_.ysamples, 1, 64);
  auto width = [](float w) { return std::isfinite(w) ? clampf(w, 0.01f, 32.0f) : 2.0f; };
  options_.filter.xwidth = width(options_.filter.xwidth);
  options_.filter.ywidth = width(options_.filter.ywidth);
  xs_ = options_.xsamples;
  ys_ = options_.ysamples;
  for (AovSpec& a : aovs_) {
    a.components = a.components >= 3 ? 3 : 1;
    aov_floats_ += a.components;
  }
}

int SampleBuffer::margin(float filter_width) {
  return std::max(0, int(std::ceil(double(filter_width) * 0.5 - 0.5)));
}

RasterBox SampleBuffer::sample_region() const {
  return {float(sample_pixels_.x0), float(sample_pixels_.y0), float(sample_pixels_.x1),
          float(sample_pixels_.y1)};
}

void SampleBuffer::reset(const PixelRect& bucket) {
  bucket_ = bucket;
  if (bucket_.x1 < bucket_.x0) bucket_.x1 = bucket_.x0;
  if (bucket_.y1 < bucket_.y0) bucket_.y1 = bucket_.y0;
  const int mx = margin(options_.filter.xwidth), my = margin(options_.filter.ywidth);
  sample_pixels_ = {bucket_.x0 - mx, bucket_.y0 - my, bucket_.x1 + mx, bucket_.y1 + my};
  if (bucket_.empty()) sample_pixels_ = {bucket_.x0, bucket_.y0, bucket_.x0, bucket_.y0};
  const size_t spp = size_t(xs_) * size_t(ys_);
  const size_t n = size_t(sample_pixels_.width()) * size_t(sample_pixels_.height()) * spp;
  sx_.resize(n);
  sy_.resize(n);
  opaque_.assign(n, -1);
  opaque_z_.assign(n, std::numeric_limits<float>::infinity());
  opaque_z2_.assign(n, std::numeric_limits<float>::infinity());
  list_.assign(n, -1);
  fragments_.clear();
  fragment_aovs_.clear();
  stats_ = {};
  size_t s = 0;
  for (int py = sample_pixels_.y0; py < sample_pixels_.y1; ++py)
    for (int px = sample_pixels_.x0; px < sample_pixels_.x1; ++px)
      for (int j = 0; j < ys_; ++j)
        for (int i = 0; i < xs_; ++i, ++s) {
          const int k = j * xs_ + i;
          float jx = 0.5f, jy = 0.5f;
          if (options_.jitter) {
            jx = output_detail::hash_unit(px, py, k, 0, options_.seed);
            jy = output_detail::hash_unit(px, py, k, 1, options_.seed);
          }
          sx_[s] = float(px) + (float(i) + jx) / float(xs_);
          sy_[s] = float(py) + (float(j) + jy) / float(ys_);
          // Keep the sample strictly inside its pixel despite float rounding.
          if (sx_[s] >= float(px + 1)) sx_[s] = std::nextafter(float(px + 1), float(px));
          if (sy_[s] >= float(py + 1)) sy_[s] = std::nextafter(float(py + 1), float(py));
        }
}

bool SampleBuffer::holds(int px, int py, int k) const {
  return px >= sample_pixels_.x0 && px < sample_pixels_.x1 && py >= sample_pixels_.y0 &&
         py < sample_pixels_.y1 && k >= 0 && k < xs_ * ys_;
}

float SampleBuffer::sample_x(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  const size_t s = (size_t(py - sample_pixels_.y0) * size_t(sample_pixels_.width()) +
                    size_t(px - sample_pixels_.x0)) * size_t(xs_ * ys_) + size_t(k);
  return sx_[s];
}

float SampleBuffer::sample_y(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  const size_t s = (size_t(py - sample_pixels_.y0) * size_t(sample_pixels_.width()) +
                    size_t(px - sample_pixels_.x0)) * size_t(xs_ * ys_) + size_t(k);
  return sy_[s];
}

void SampleBuffer::insert(const MicroGrid& grid) {
  ++stats_.grids;
  if (grid.nu < 2 || grid.nv < 2 || !grid.x || !grid.y || !grid.z) return;
  if (sample_pixels_.empty()) return;
  // Which grid AOV feeds each requested AOV (-1: none, reads 0).
  int aov_map_small[16];
  std::vector<int> aov_map_big;
  int* aov_map = aov_map_small;
  if (aovs_.size() > 16) {
    aov_map_big.resize(aovs_.size());
    aov_map = aov_map_big.data();
  }
  for (size_t k = 0; k < aovs_.size(); ++k) {
    aov_map[k] = -1;
    for (size_t g = 0; g < grid.aovs.size(); ++g)
      if (grid.aovs[g].name == aovs_[k].name) {
        aov_map[k] = int(g);
        break;
      }
  }
  const float rx0 = float(sample_pixels_.x0), ry0 = float(sample_pixels_.y0);
  const float rx1 = float(sample_pixels_.x1), ry1 = float(sample_pixels_.y1);
  const float near_clip = options_.near_clip, far_clip = options_.far_clip;
  const float* X = grid.x;
  const float* Y = grid.y;
  const float* Z = grid.z;
  const int nu = grid.nu;
  for (int v = 0; v + 1 < grid.nv; ++v) {
    for (int u = 0; u + 1 < nu; ++u) {
      const int i00 = v * nu + u, i10 = i00 + 1, i01 = i00 + nu, i11 = i01 + 1;
      const int idx[4] = {i00, i10, i11, i01};
      float bx0 = X[i00], bx1 = X[i00], by0 = Y[i00], by1 = Y[i00];
      float zmin = Z[i00], zmax = Z[i00];
      bool bad = false;
      for (int c = 0; c < 4; ++c) {
        const float x = X[idx[c]], y = Y[idx[c]], z = Z[idx[c]];
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || z <= 0.0f) bad = true;
        bx0 = std::min(bx0, x);
        bx1 = std::max(bx1, x);
        by0 = std::min(by0, y);
        by1 = std::max(by1, y);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
      }
      if (bx1 < rx0 || bx0 >= rx1 || by1 < ry0 || by0 >= ry1) continue;
      ++stats_.micropolygons;
      if (bad || zmax < near_clip || zmin > far_clip) {
        ++stats_.culled_micropolygons;
        continue;
      }
      // Two triangles sharing the diagonal i00-i11.
      const int tris[2][3] = {{i00, i10, i11}, {i00, i11, i01}};
      for (const auto& tv : tris) {
        Triangle t;
        t.v[0] = tv[0];
        t.v[1] = tv[1];
        t.v[2] = tv[2];
        t.flat_vertex = i00;
        const double ax = X[t.v[0]], ay = Y[t.v[0]];
        const double area = (double(X[t.v[1]]) - ax) * (double(Y[t.v[2]]) - ay) -
                            (double(Y[t.v[1]]) - ay) * (double(X[t.v[2]]) - ax);
        if (area == 0.0 || !std::isfinite(area)) continue;
        if (area < 0) std::swap(t.v[1], t.v[2]);
        t.inv_area = 1.0 / std::fabs(area);
        t.bx0 = t.bx1 = X[t.v[0]];
        t.by0 = t.by1 = Y[t.v[0]];
        for (int e = 0; e < 3; ++e) {
          const int p = t.v[e], q = t.v[(e + 1) % 3];
          const float px = X[p], py = Y[p], qx = X[q], qy = Y[q];
          t.bx0 = std::min(t.bx0, px);
          t.bx1 = std::max(t.bx1, px);
          t.by0 = std::min(t.by0, py);
          t.by1 = std::max(t.by1, py);
          const bool canonical = px < qx || (px == qx && py < qy);
          const float cx0 = canonical ? px : qx, cy0 = canonical ? py : qy;
          const float cx1 = canonical ? qx : px, cy1 = canonical ? qy : py;
          t.ex[e] = cx0;
          t.ey[e] = cy0;
          t.edx[e] = double(cx1) - double(cx0);
          t.edy[e] = double(cy1) - double(cy0);
          t.sign[e] = canonical ? 1.0 : -1.0;
          const float dx = qx - px, dy = qy - py;
          t.owns[e] = dy < 0.0f || (dy == 0.0f && dx > 0.0f);
        }
        insert_triangle(t, grid, aov_map);
      }
    }
  }
}

void SampleBuffer::insert_triangle(const Triangle& t, const MicroGrid& grid, const int* aov_map) {
  const int spx0 = sample_pixels_.x0, spy0 = sample_pixels_.y0;
  const int pw = sample_pixels_.width();
  // Clamp in float first: raster bounds can be far beyond int range near the eye.
  auto to_pixel = [](float v, int lo, int hi) {
    return int(std::floor(std::clamp(v, float(lo), float(hi))));
  };
  const int px0 = to_pixel(t.bx0, spx0, sample_pixels_.x1 - 1);
  const int px1 = to_pixel(t.bx1, spx0, sample_pixels_.x1 - 1);
  const int py0 = to_pixel(t.by0, spy0, sample_pixels_.y1 - 1);
  const int py1 = to_pixel(t.by1, spy0, sample_pixels_.y1 - 1);
  if (px0 > px1 || py0 > py1) return;
  const int spp = xs_ * ys_;
  const float near_clip = options_.near_clip, far_clip = options_.far_clip;
  const float* Z = grid.z;
  const int a = t.v[0], b = t.v[1], c = t.v[2];
  for (int py = py0; py <= py1; ++py) {
    for (int px = px0; px <= px1; ++px) {
      const size_t base = (size_t(py - spy0) * size_t(pw) + size_t(px - spx0)) * size_t(spp);
      for (int k = 0; k < spp; ++k) {
        const size_t s = base + size_t(k);
        const float sxf = sx_[s], syf = sy_[s];
        if (sxf < t.bx0 || sxf > t.bx1 || syf < t.by0 || syf > t.by1) continue;
        ++stats_.sample_tests;
        double e[3];
        bool inside = true;
        for (int i = 0; i < 3 && inside; ++i) {
          const double val =
              t.edx[i] * (double(syf) - t.ey[i]) - t.edy[i] * (double(sxf) - t.ex[i]);
          e[i] = t.sign[i] * val;
          inside = e[i] > 0.0 || (e[i] == 0.0 && t.owns[i]);
        }
        if (!inside) continue;
        // Barycentric weights: the edge opposite a vertex gives its weight.
        const float w0 = float(e[1] * t.inv_area), w1 = float(e[2] * t.inv_area);
        const float w2 = float(e[0] * t.inv_area);
        const float z = w0 * Z[a] + w1 * Z[b] + w2 * Z[c];
        if (!(z >= near_clip && z <= far_clip)) continue;
        if (z >= opaque_z_[s]) {
          // Hidden behind the nearest opaque surface; still the second-nearest candidate.
          if (z < opaque_z2_[s]) {
            bool opaque = true;
            for (int ch = 0; ch < 3; ++ch) {
              const float* o = grid.oi[ch];
              const float ov = !o ? 1.0f
                                  : (grid.flat ? o[t.flat_vertex]
                                               : w0 * o[a] + w1 * o[b] + w2 * o[c]);
              opaque = opaque && ov >= options_.opaque_threshold;
            }
            if (opaque) opaque_z2_[s] = z;
          }
          continue;
        }
        float ci[3], oi[3];
        for (int ch = 0; ch < 3; ++ch) {
          const float* cp = grid.ci[ch];
          const float* op = grid.oi[ch];
          if (grid.flat) {
            ci[ch] = cp ? cp[t.flat_vertex] : 0.0f;
            oi[ch] = op ? op[t.flat_vertex] : 1.0f;
          } else {
            ci[ch] = cp ? w0 * cp[a] + w1 * cp[b] + w2 * cp[c] : 0.0f;
            oi[ch] = op ? w0 * op[a] + w1 * op[b] + w2 * op[c] : 1.0f;
          }
        }
        const bool opaque = oi[0] >= options_.opaque_threshold &&
                            oi[1] >= options_.opaque_threshold &&
                            oi[2] >= options_.opaque_threshold;
        std::int32_t slot;
        if (opaque) {
          opaque_z2_[s] = opaque_z_[s];
          opaque_z_[s] = z;
          slot = opaque_[s];
          if (slot < 0) {
            if (fragments_.size() >= kMaxFragments) continue;
            slot = std::int32_t(fragments_.size());
            fragments_.push_back({});
            fragment_aovs_.resize(fragments_.size() * size_t(aov_floats_));
            opaque_[s] = slot;
          }
        } else {
          if (fragments_.size() >= kMaxFragments) continue;
          slot = std::int32_t(fragments_.size());
          fragments_.push_back({});
          fragment_aovs_.resize(fragments_.size() * size_t(aov_floats_));
        }
        ++stats_.fragments;
        Fragment& f = fragments_[size_t(slot)];
        f.z = z;
        for (int ch = 0; ch < 3; ++ch) {
          f.ci[ch] = ci[ch];
          f.oi[ch] = oi[ch];
        }
        f.id = grid.object_id;
        f.matte = grid.matte;
        if (!opaque) {
          f.next = list_[s];
          list_[s] = slot;
        } else {
          f.next = -1;
        }
        float* out = fragment_aovs_.data() + size_t(slot) * size_t(aov_floats_);
        for (size_t k2 = 0; k2 < aovs_.size(); ++k2) {
          const int g = aov_map[k2];
          const int nc = aovs_[k2].components;
          for (int ch = 0; ch < nc; ++ch) {
            float val = 0.0f;
            if (g >= 0) {
              const MicroGridAov& ga = grid.aovs[size_t(g)];
              const int gc = std::min(ch, std::max(ga.components, 1) - 1);
              const float* d = (gc < 3) ? ga.data[gc] : nullptr;
              if (d) val = grid.flat ? d[t.flat_vertex] : w0 * d[a] + w1 * d[b] + w2 * d[c];
            }
            *out++ = val;
          }
        }
      }
    }
  }
}

}  // namespace dice
