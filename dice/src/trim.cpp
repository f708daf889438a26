// TrimCurve: trim loops for NuPatch (RISpec 3.2.1 §5.3), and the piece that honours them.
//
//   TrimCurve (NURBS curves in homogeneous (u, v, w)) --flatten--> closed polylines in (u, v)
//   piece [u0,u1]×[v0,v1]: entirely kept     --> an ordinary SurfacePiece
//                          entirely trimmed  --> dropped (split appends nothing)
//                          crossed by a loop --> split at a quarter of the shading rate until
//                                                it is one micropolygon, kept when its centre is
//
// The kept region follows the odd-winding (even-odd) rule over all loops together, inverted by
// Attribute "trimcurve" "sense" "outside". Trimmed edges are therefore exact to half a
// micropolygon; the pieces along them are small, so only trimmed patches pay for them.
#include <algorithm>
#include <cmath>

#include "nupatch.h"

namespace dice {

bool TrimLoops::keep(float u, float v) const {
  bool inside = false;
  for (const auto& loop : loops) {
    size_t n = loop.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const V2& a = loop[i];
      const V2& b = loop[j];
      if ((a.y > v) != (b.y > v)) {
        float x = a.x + (v - a.y) * (b.x - a.x) / (b.y - a.y);
        if (u < x) inside = !inside;
      }
    }
  }
  return inside != keep_outside;
}

namespace {
// Does segment ab touch the rectangle? (Liang-Barsky clipping.)
bool segment_hits_rect(const V2& a, const V2& b, float u0, float u1, float v0, float v1) {
  float t0 = 0, t1 = 1;
  float dx = b.x - a.x, dy = b.y - a.y;
  auto clip = [&](float p, float q) {
    if (p == 0) return q >= 0;
    float r = q / p;
    if (p < 0) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
    return true;
  };
  return clip(-dx, a.x - u0) && clip(dx, u1 - a.x) && clip(-dy, a.y - v0) && clip(dy, v1 - a.y);
}
}  // namespace

int TrimLoops::classify(float u0, float u1, float v0, float v1) const {
  if (u1 >= umin && u0 <= umax && v1 >= vmin && v0 <= vmax) {
    for (const auto& loop : loops) {
      size_t n = loop.size();
      for (size_t i = 0, j = n - 1; i < n; j = i++)
        if (segment_hits_rect(loop[j], loop[i], u0, u1, v0, v1)) return -1;
    }
  }
  return keep(0.5f * (u0 + u1), 0.5f * (v0 + v1)) ? 1 : 0;
}

}  // namespace dice

namespace dice::detail {
namespace {

// Point of the rational curve at x (de Boor in homogeneous (u·w, v·w, w)).
V2 curve_point(int order, const float* knot, int n, const float* cu, const float* cv,
               const float* cw, double x) {
  int p = order - 1;
  int s = p;
  while (s + 1 < n && double(knot[s + 1]) <= x) ++s;
  double d[32][3];
  for (int j = 0; j <= p; ++j) {
    int i = s - p + j;
    d[j][0] = cu[i], d[j][1] = cv[i], d[j][2] = cw[i];
  }
  for (int r = 1; r <= p; ++r)
    for (int j = p; j >= r; --j) {
      int i = s - p + j;
      double lo = knot[i], hi = knot[i + p + 1 - r];
      double a = hi > lo ? (x - lo) / (hi - lo) : 0.0;
      for (int c = 0; c < 3; ++c) d[j][c] = (1 - a) * d[j - 1][c] + a * d[j][c];
    }
  double w = d[p][2] != 0 ? d[p][2] : 1.0;
  return V2(float(d[p][0] / w), float(d[p][1] / w));
}

}  // namespace

bool build_trim_loops(std::span<const int> ncurves, std::span<const int> order,
                      std::span<const float> knot, std::span<const float> min,
                      std::span<const float> max, std::span<const int> n, std::span<const float> u,
                      std::span<const float> v, std::span<const float> w, TrimLoops& out,
                      std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  out.loops.clear();
  size_t curve = 0, kat = 0, pat = 0;
  constexpr int kSegmentsPerSpan = 48;
  for (int nc : ncurves) {
    std::vector<V2> loop;
    for (int c = 0; c < nc; ++c, ++curve) {
      if (curve >= order.size() || curve >= n.size() || curve >= min.size() || curve >= max.size())
        return fail("fewer order/n/min/max values than curves");
      int k = order[curve], m = n[curve];
      if (k < 2 || k > 31 || m < k) return fail("a trim curve needs order 2..31 and n >= order");
      if (kat + size_t(m + k) > knot.size() || pat + size_t(m) > u.size() ||
          pat + size_t(m) > v.size() || pat + size_t(m) > w.size())
        return fail("too few knots or control points for the trim curves");
      const float* kn = knot.data() + kat;
      for (int i = 1; i < m + k; ++i)
        if (!(kn[i] >= kn[i - 1])) return fail("trim curve knots must not decrease");
      for (int i = 0; i < m; ++i)
        if (!(w[pat + size_t(i)] > 0)) return fail("trim curve weights must be positive");
      double lo = std::max(double(min[curve]), double(kn[k - 1]));
      double hi = std::min(double(max[curve]), double(kn[m]));
      if (!(lo < hi)) return fail("a trim curve's [min, max] misses its knot range");
      for (int s = k - 1; s < m; ++s) {
        double a = std::max(lo, double(kn[s])), b = std::min(hi, double(kn[s + 1]));
        if (!(a < b)) continue;
        for (int i = 0; i < kSegmentsPerSpan; ++i) {
          double x = a + (b - a) * double(i) / kSegmentsPerSpan;
          loop.push_back(curve_point(k, kn, m, u.data() + pat, v.data() + pat, w.data() + pat, x));
        }
      }
      // The curve's end point (the next curve, or the loop's closing, starts there).
      V2 end = curve_point(k, kn, m, u.data() + pat, v.data() + pat, w.data() + pat,
                           std::nextafter(hi, lo));
      loop.push_back(end);
      kat += size_t(m + k);
      pat += size_t(m);
    }
    if (loop.size() >= 3) out.loops.push_back(std::move(loop));
  }
  out.umin = out.vmin = 1e30f, out.umax = out.vmax = -1e30f;
  for (const auto& l : out.loops)
    for (const V2& p : l) {
      out.umin = std::min(out.umin, p.x), out.umax = std::max(out.umax, p.x);
      out.vmin = std::min(out.vmin, p.y), out.vmax = std::max(out.vmax, p.y);
    }
  return true;
}

namespace {

class TrimmedPiece : public Primitive {
 public:
  TrimmedPiece(std::shared_ptr<const SurfaceRoot> root, std::shared_ptr<const TrimLoops> trim,
               float u0, float u1, float v0, float v1)
      : root_(root), trim_(std::move(trim)), piece_(std::move(root), u0, u1, v0, v1) {}

  Box3 bound() const override { return piece_.bound(); }

  // Estimates with nu = nv = kDrop tell split() to drop the piece (never a real size).
  static constexpr int kDrop = -1;

  DiceEstimate estimate(const DiceSettings& s) const override {
    int c = classify();
    if (c == 1) return piece_.estimate(s);
    DiceEstimate e;
    e.nu = e.nv = kDrop;
    if (c == 0) return e;  // trimmed away: not diceable, split drops it
    DiceSettings fine = s;
    fine.shading_rate = s.shading_rate * 0.25f;
    DiceEstimate f = piece_.estimate(fine);
    if (f.nu <= 2 && f.nv <= 2) {
      // One micropolygon: kept or dropped by its centre.
      if (!keep_centre()) return e;
      f.diceable = true;
      f.nu = f.nv = 2;
      return f;
    }
    f.diceable = false;
    return f;
  }

  void split(const DiceEstimate& hint, std::vector<PrimitivePtr>& out) const override {
    if ((hint.nu == kDrop && hint.nv == kDrop) || classify() == 0) return;
    float u0 = piece_.u0(), u1 = piece_.u1(), v0 = piece_.v0(), v1 = piece_.v1();
    float a0 = u0, a1 = u1, b0 = v0, b1 = v1, c0 = u0, c1 = u1, d0 = v0, d1 = v1;
    if (hint.split_u) {
      float um = 0.5f * (u0 + u1);
      if (!(um > u0 && um < u1)) return;
      a1 = um, c0 = um;
    } else {
      float vm = 0.5f * (v0 + v1);
      if (!(vm > v0 && vm < v1)) return;
      b1 = vm, d0 = vm;
    }
    auto add = [&](float x0, float x1, float y0, float y1, unsigned bit) {
      auto p = std::make_unique<TrimmedPiece>(root_, trim_, x0, x1, y0, y1);
      p->object = object;
      p->key = key.child(bit);
      out.push_back(std::move(p));
    };
    add(a0, a1, b0, b1, 0);
    add(c0, c1, d0, d1, 1);
  }

  bool dice(const DiceSettings& s, const DiceEstimate& e, Grid& grid) const override {
    // The renderer dices anything at its split depth limit: keep only what the loops keep.
    if (e.nu == kDrop || e.nv == kDrop) return false;
    int c = classify();
    if (c == 0 || (c == -1 && !keep_centre())) return false;
    return piece_.dice(s, e, grid);
  }

 private:
  // The piece's rectangle in the patch's global (u, v), where the loops live.
  void global(float& u0, float& u1, float& v0, float& v1) const {
    const SurfaceRoot& r = *root_;
    u0 = r.gu0 + piece_.u0() * (r.gu1 - r.gu0), u1 = r.gu0 + piece_.u1() * (r.gu1 - r.gu0);
    v0 = r.gv0 + piece_.v0() * (r.gv1 - r.gv0), v1 = r.gv0 + piece_.v1() * (r.gv1 - r.gv0);
  }
  int classify() const {
    float u0, u1, v0, v1;
    global(u0, u1, v0, v1);
    return trim_->classify(u0, u1, v0, v1);
  }
  bool keep_centre() const {
    float u0, u1, v0, v1;
    global(u0, u1, v0, v1);
    return trim_->keep(0.5f * (u0 + u1), 0.5f * (v0 + v1));
  }

  std::shared_ptr<const SurfaceRoot> root_;
  std::shared_ptr<const TrimLoops> trim_;
  SurfacePiece piece_;
};

}  // namespace

PrimitivePtr make_trimmed_piece(std::shared_ptr<const SurfaceRoot> root,
                                std::shared_ptr<const TrimLoops> trim) {
  if (!trim || trim->loops.empty())
    return std::make_unique<SurfacePiece>(std::move(root), 0.0f, 1.0f, 0.0f, 1.0f);
  return std::make_unique<TrimmedPiece>(std::move(root), std::move(trim), 0.0f, 1.0f, 0.0f, 1.0f);
}

}  // namespace dice::detail
