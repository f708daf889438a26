// NuPatch: non-uniform rational B-spline surfaces of any order (RISpec 3.2.1 §5.3).
//
//   RIB (n, order, knots, min, max per direction, P / Pw / Pz)
//     --> one SurfaceRoot per non-empty knot span clipped to [min, max]
//     --> each root is that span as a rational Bezier patch (homogeneous control points)
//
// The Bezier control points of a span [a, b] are blossoms of the B-spline, B(a^(p-k) b^k),
// computed by de Boor's algorithm with one argument per level; the same extraction matrix
// turns vertex variables into Bezier coefficients. Evaluation is Bernstein in homogeneous
// space followed by the projection; bounds of any sub-rectangle come from the sub-patch's
// control points (de Casteljau blossoms of the span's Bezier net), whose projected hull
// contains the surface when every weight is positive. Trim loops (trim.cpp) are applied by
// the dice hook `trim_grid`.
#include <algorithm>
#include <cmath>

#include "nupatch.h"

namespace dice::detail {
namespace {

using V4d = std::array<double, 4>;

// (p+1)×(p+1) matrix E with bezier[k] = Σ_m E[k][m] · ctrl[s-p+m] for the span starting at
// knot s, restricted to [a, b].
std::vector<double> extraction(const std::vector<float>& t, int p, int s, double a, double b) {
  int n = p + 1;
  std::vector<double> E(size_t(n * n), 0.0);
  std::vector<double> d(size_t(n * n));
  for (int k = 0; k < n; ++k) {
    // d[i] as coefficient rows over the n local control points (identity to start).
    std::fill(d.begin(), d.end(), 0.0);
    for (int i = 0; i < n; ++i) d[size_t(i * n + i)] = 1.0;
    for (int r = 1; r <= p; ++r) {
      double x = r <= p - k ? a : b;
      for (int j = p; j >= r; --j) {
        int i = s - p + j;  // knot index of d_i
        double lo = t[size_t(i)], hi = t[size_t(i + p + 1 - r)];
        double alpha = hi > lo ? (x - lo) / (hi - lo) : 0.0;
        for (int m = 0; m < n; ++m)
          d[size_t(j * n + m)] =
              (1 - alpha) * d[size_t((j - 1) * n + m)] + alpha * d[size_t(j * n + m)];
      }
    }
    for (int m = 0; m < n; ++m) E[size_t(k * n + m)] = d[size_t(p * n + m)];
  }
  return E;
}

// Bernstein weights of degree p at t and their derivatives.
void bernstein(int p, double t, double* w, double* dw) {
  // de Casteljau-style triangle for stability.
  std::array<double, 32> b{};
  auto basis = [&](int deg, double* out) {
    out[0] = 1;
    for (int j = 1; j <= deg; ++j) {
      double saved = 0;
      for (int r = 0; r < j; ++r) {
        double tmp = out[r];
        out[r] = saved + (1 - t) * tmp;
        saved = t * tmp;
      }
      out[j] = saved;
    }
  };
  basis(p, w);
  if (!dw) return;
  if (p == 0) {
    dw[0] = 0;
    return;
  }
  basis(p - 1, b.data());
  for (int i = 0; i <= p; ++i) {
    double lo = i > 0 ? b[size_t(i - 1)] : 0.0, hi = i < p ? b[size_t(i)] : 0.0;
    dw[i] = p * (lo - hi);
  }
}

// Blossom of a degree-p Bezier polygon (stride apart in `pts`, 4D) at p arguments.
V4d blossom(const V4d* pts, int stride, int p, const double* args) {
  std::array<V4d, 32> q;
  for (int i = 0; i <= p; ++i) q[size_t(i)] = pts[i * stride];
  for (int r = 1; r <= p; ++r) {
    double x = args[r - 1];
    for (int i = 0; i <= p - r; ++i)
      for (int c = 0; c < 4; ++c)
        q[size_t(i)][size_t(c)] += x * (q[size_t(i + 1)][size_t(c)] - q[size_t(i)][size_t(c)]);
  }
  return q[0];
}

class NurbsSpan : public Surface {
 public:
  NurbsSpan(int pu, int pv, std::vector<V4d> bez, std::vector<double> Eu, std::vector<double> Ev,
            int cu0, int cv0, int nu_ctrl, std::shared_ptr<const std::vector<float>> weights)
      : pu_(pu),
        pv_(pv),
        bez_(std::move(bez)),
        Eu_(std::move(Eu)),
        Ev_(std::move(Ev)),
        cu0_(cu0),
        cv0_(cv0),
        nctrl_u_(nu_ctrl),
        w_(std::move(weights)) {}

  void eval_row(const float* us, int n, float v, Grid& g, size_t off) const override {
    double bv[32], dbv[32], bu[32], dbu[32];
    bernstein(pv_, v, bv, dbv);
    int nu = pu_ + 1;
    std::array<V4d, 32> Q{}, dQ{};
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j <= pv_; ++j)
        for (int c = 0; c < 4; ++c) {
          double h = bez_[size_t(j * nu + i)][size_t(c)];
          Q[size_t(i)][size_t(c)] += bv[j] * h;
          dQ[size_t(i)][size_t(c)] += dbv[j] * h;
        }
    for (int k = 0; k < n; ++k) {
      bernstein(pu_, us[k], bu, dbu);
      V4d H{}, Hu{}, Hv{};
      for (int i = 0; i < nu; ++i)
        for (int c = 0; c < 4; ++c) {
          H[size_t(c)] += bu[i] * Q[size_t(i)][size_t(c)];
          Hu[size_t(c)] += dbu[i] * Q[size_t(i)][size_t(c)];
          Hv[size_t(c)] += bu[i] * dQ[size_t(i)][size_t(c)];
        }
      double w = H[3] != 0 ? H[3] : 1e-30;
      double px = H[0] / w, py = H[1] / w, pz = H[2] / w;
      size_t at = off + size_t(k);
      g.P.set(at, V3(float(px), float(py), float(pz)));
      g.dPdu.set(at, V3(float((Hu[0] - px * Hu[3]) / w), float((Hu[1] - py * Hu[3]) / w),
                        float((Hu[2] - pz * Hu[3]) / w)));
      g.dPdv.set(at, V3(float((Hv[0] - px * Hv[3]) / w), float((Hv[1] - py * Hv[3]) / w),
                        float((Hv[2] - pz * Hv[3]) / w)));
    }
  }

  Box3 bound(float u0, float u1, float v0, float v1) const override {
    int nu = pu_ + 1, nv = pv_ + 1;
    std::vector<V4d> rows(size_t(nu * nv));
    double args[32];
    // Sub-range in u of every row, then in v of every column.
    for (int j = 0; j < nv; ++j)
      for (int k = 0; k < nu; ++k) {
        for (int r = 0; r < pu_; ++r) args[r] = r < pu_ - k ? u0 : u1;
        rows[size_t(j * nu + k)] = blossom(&bez_[size_t(j * nu)], 1, pu_, args);
      }
    Box3 b;
    for (int i = 0; i < nu; ++i)
      for (int k = 0; k < nv; ++k) {
        for (int r = 0; r < pv_; ++r) args[r] = r < pv_ - k ? v0 : v1;
        V4d h = blossom(&rows[size_t(i)], nu, pv_, args);
        double w = h[3] > 1e-30 ? h[3] : 1e-30;
        b.extendBy(V3(float(h[0] / w), float(h[1] / w), float(h[2] / w)));
      }
    V3 pad = (b.max - b.min) * 1e-5f + V3(1e-6f);
    b.min -= pad, b.max += pad;
    return b;
  }

  bool fill_var(const PrimvarSource& src, int c, const float* us, int nu, const float* vs, int nv,
                float* dst) const override {
    if (src.cls != ribparse::StorageClass::Vertex) return false;
    int mu = pu_ + 1, mv = pv_ + 1;
    // Bezier coefficients of w·x and of w over this span.
    std::vector<double> cx(size_t(mu * mv), 0.0), cw(size_t(mu * mv), 0.0);
    for (int j = 0; j < mv; ++j)
      for (int i = 0; i < mu; ++i) {
        double sx = 0, sw = 0;
        for (int b = 0; b < mv; ++b)
          for (int a = 0; a < mu; ++a) {
            double e = Eu_[size_t(i * mu + a)] * Ev_[size_t(j * mv + b)];
            if (e == 0) continue;
            size_t item = size_t((cv0_ + b) * nctrl_u_ + cu0_ + a);
            double w = w_ ? double((*w_)[item]) : 1.0;
            size_t at = item * size_t(src.components) + size_t(c);
            double x = at < src.values.size() ? src.values[at] : 0.0;
            sx += e * w * x, sw += e * w;
          }
        cx[size_t(j * mu + i)] = sx, cw[size_t(j * mu + i)] = sw;
      }
    double bu[32], bv[32];
    std::vector<double> rx(static_cast<size_t>(mu)), rw(static_cast<size_t>(mu));
    for (int j = 0; j < nv; ++j) {
      bernstein(pv_, vs[j], bv, nullptr);
      for (int i = 0; i < mu; ++i) {
        rx[size_t(i)] = rw[size_t(i)] = 0;
        for (int b = 0; b < mv; ++b)
          rx[size_t(i)] += bv[b] * cx[size_t(b * mu + i)],
              rw[size_t(i)] += bv[b] * cw[size_t(b * mu + i)];
      }
      for (int k = 0; k < nu; ++k) {
        bernstein(pu_, us[k], bu, nullptr);
        double x = 0, w = 0;
        for (int i = 0; i < mu; ++i) x += bu[i] * rx[size_t(i)], w += bu[i] * rw[size_t(i)];
        dst[size_t(j) * size_t(nu) + size_t(k)] = float(w != 0 ? x / w : x);
      }
    }
    return true;
  }

 private:
  int pu_, pv_;
  std::vector<V4d> bez_;  // (pv+1) rows of (pu+1) homogeneous points
  std::vector<double> Eu_, Ev_;
  int cu0_, cv0_, nctrl_u_;
  std::shared_ptr<const std::vector<float>> w_;  // control point weights (null: all 1)
};

bool check_knots(const char* dir, int n, int order, const std::vector<float>& k, float lo, float hi,
                 std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = std::string(dir) + ": " + m;
    return false;
  };
  if (order < 2 || order > 31) return fail("order must be between 2 and 31");
  if (n < order) return fail("fewer control points than the order");
  if (k.size() != size_t(n + order)) return fail("expected n + order knots");
  for (size_t i = 1; i < k.size(); ++i)
    if (!(k[i] >= k[i - 1])) return fail("knots must not decrease");
  if (!(k[size_t(order - 1)] < k[size_t(n)])) return fail("the knot vector has no non-empty span");
  if (!(lo < hi)) return fail("min must be less than max");
  return true;
}

}  // namespace

bool build_nupatch(const NuPatchParams& np, const std::shared_ptr<const PrimitiveInfo>& info,
                   uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                   std::string* error) {
  if (!check_knots("u", np.nu, np.uorder, np.uknot, np.umin, np.umax, error) ||
      !check_knots("v", np.nv, np.vorder, np.vknot, np.vmin, np.vmax, error))
    return false;
  size_t nctrl = size_t(np.nu) * size_t(np.nv);
  if (np.Pw.size() != nctrl * 4) {
    if (error) *error = "expected nu*nv control points";
    return false;
  }
  bool rational = false;
  for (size_t i = 0; i < nctrl; ++i) {
    float w = np.Pw[i * 4 + 3];
    if (!(w > 0) || !std::isfinite(w)) {
      if (error) *error = "control point weights must be positive";
      return false;
    }
    rational = rational || w != 1.0f;
  }
  std::shared_ptr<std::vector<float>> weights;
  if (rational) {
    weights = std::make_shared<std::vector<float>>(nctrl);
    for (size_t i = 0; i < nctrl; ++i) (*weights)[i] = np.Pw[i * 4 + 3];
  }
  int pu = np.uorder - 1, pv = np.vorder - 1;
  int nsegu = np.nu - np.uorder + 1, nsegv = np.nv - np.vorder + 1;
  // Parameter range actually covered: [knot[p], knot[n]] ∩ [min, max].
  float ulo = std::max(np.umin, np.uknot[size_t(pu)]),
        uhi = std::min(np.umax, np.uknot[size_t(np.nu)]);
  float vlo = std::max(np.vmin, np.vknot[size_t(pv)]),
        vhi = std::min(np.vmax, np.vknot[size_t(np.nv)]);
  if (!(ulo < uhi) || !(vlo < vhi)) {
    if (error) *error = "the parametric range [min, max] misses the knot vector's range";
    return false;
  }
  for (int sv = 0; sv < nsegv; ++sv) {
    int kv = sv + pv;
    double tv0 = np.vknot[size_t(kv)], tv1 = np.vknot[size_t(kv + 1)];
    double va = std::max(tv0, double(vlo)), vb = std::min(tv1, double(vhi));
    if (!(va < vb)) continue;
    std::vector<double> Ev = extraction(np.vknot, pv, kv, va, vb);
    for (int su = 0; su < nsegu; ++su) {
      int ku = su + pu;
      double tu0 = np.uknot[size_t(ku)], tu1 = np.uknot[size_t(ku + 1)];
      double ua = std::max(tu0, double(ulo)), ub = std::min(tu1, double(uhi));
      if (!(ua < ub)) continue;
      std::vector<double> Eu = extraction(np.uknot, pu, ku, ua, ub);
      int mu = pu + 1, mv = pv + 1;
      int cu0 = ku - pu, cv0 = kv - pv;
      std::vector<V4d> bez(size_t(mu * mv));
      for (int j = 0; j < mv; ++j)
        for (int i = 0; i < mu; ++i) {
          V4d h{};
          for (int b = 0; b < mv; ++b)
            for (int a = 0; a < mu; ++a) {
              double e = Eu[size_t(i * mu + a)] * Ev[size_t(j * mv + b)];
              if (e == 0) continue;
              const float* q = &np.Pw[size_t((cv0 + b) * np.nu + cu0 + a) * 4];
              // Homogeneous: (w·x, w·y, w·z, w); Pw is given that way already.
              for (int c = 0; c < 4; ++c) h[size_t(c)] += e * double(q[c]);
            }
          bez[size_t(j * mu + i)] = h;
        }
      auto root = std::make_shared<SurfaceRoot>();
      root->info = info;
      PrimvarBinding& bnd = root->binding;
      bnd.uniform_index = sv * nsegu + su;
      // Varying: one value per segment corner, linear in the knot parameter along a segment.
      float fu0 = float((ua - tu0) / (tu1 - tu0)), fu1 = float((ub - tu0) / (tu1 - tu0));
      float fv0 = float((va - tv0) / (tv1 - tv0)), fv1 = float((vb - tv0) / (tv1 - tv0));
      for (int c = 0; c < 4; ++c) {
        float fu = (c & 1) ? fu1 : fu0, fv = (c >> 1) ? fv1 : fv0;
        Corner& k = bnd.varying[size_t(c)];
        k.n = 4;
        for (int m = 0; m < 4; ++m) {
          int cu = su + (m & 1), cv = sv + (m >> 1);
          k.idx[m] = cv * (nsegu + 1) + cu;
          k.w[m] = ((m & 1) ? fu : 1 - fu) * ((m >> 1) ? fv : 1 - fv);
        }
        bnd.facevarying[size_t(c)] = k;
        bnd.vertex4[size_t(c)] = k;  // unused: the surface interpolates vertex variables
      }
      root->surface = std::make_unique<NurbsSpan>(pu, pv, std::move(bez), std::move(Eu), Ev, cu0,
                                                  cv0, np.nu, weights);
      root->gu0 = float(ua), root->gu1 = float(ub);
      root->gv0 = float(va), root->gv1 = float(vb);
      root->su0 = np.umin, root->su1 = np.umax, root->sv0 = np.vmin, root->sv1 = np.vmax;
      auto piece = make_trimmed_piece(std::move(root), np.trim);
      piece->object = object;
      piece->key.root = seq++;
      out.push_back(std::move(piece));
    }
  }
  if (out.empty() && error) *error = "no knot span inside [min, max]";
  return true;
}

}  // namespace dice::detail
