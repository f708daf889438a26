// Bilinear and bicubic patch surfaces (any basis matrix: bezier, b-spline, catmull-rom,
// hermite, power or a given one), and PatchMesh / Patch / quadric root building.
// Evaluation uses the RIB basis directly (weights T(u)·M); bounds use the Bezier form of the
// sub-patch (convex hull property), obtained by blossoming.
#include <Imath/ImathMatrix.h>

#include <algorithm>
#include <cmath>

#include "surface.h"

namespace dice::detail {
namespace {

class Bilinear : public Surface {
 public:
  explicit Bilinear(const std::array<V3, 4>& p) : p_(p) {}
  void eval_row(const float* us, int n, float v, Grid& g, size_t off) const override {
    V3 a = p_[0] + (p_[2] - p_[0]) * v, b = p_[1] + (p_[3] - p_[1]) * v;
    V3 du = b - a;
    V3 d0 = p_[2] - p_[0], d1 = p_[3] - p_[1];
    for (int i = 0; i < n; ++i) {
      float u = us[i];
      size_t k = off + size_t(i);
      g.P.set(k, a + du * u);
      g.dPdu.set(k, du);
      g.dPdv.set(k, d0 + (d1 - d0) * u);
    }
  }
  Box3 bound(float u0, float u1, float v0, float v1) const override {
    Box3 b;
    for (float v : {v0, v1})
      for (float u : {u0, u1}) {
        V3 a = p_[0] + (p_[2] - p_[0]) * v, c = p_[1] + (p_[3] - p_[1]) * v;
        b.extendBy(a + (c - a) * u);
      }
    V3 pad = (b.max - b.min) * 1e-6f + V3(1e-7f);
    b.min -= pad, b.max += pad;
    return b;
  }

 private:
  std::array<V3, 4> p_;
};

// weights[i] of T(t)·M, T = [t³ t² t 1]; M row-major.
void basis_weights(const std::array<float, 16>& m, float t, float w[4], float dw[4]) {
  float T[4] = {t * t * t, t * t, t, 1}, dT[4] = {3 * t * t, 2 * t, 1, 0};
  for (int c = 0; c < 4; ++c) {
    w[c] = dw[c] = 0;
    for (int r = 0; r < 4; ++r) w[c] += T[r] * m[size_t(r * 4 + c)], dw[c] += dT[r] * m[size_t(r * 4 + c)];
  }
}

V3 blossom(const V3 p[4], float t1, float t2, float t3) {
  V3 q0 = p[0] + (p[1] - p[0]) * t1, q1 = p[1] + (p[2] - p[1]) * t1, q2 = p[2] + (p[3] - p[2]) * t1;
  V3 r0 = q0 + (q1 - q0) * t2, r1 = q1 + (q2 - q1) * t2;
  return r0 + (r1 - r0) * t3;
}

class Bicubic : public Surface {
 public:
  Bicubic(const std::array<V3, 16>& p, const std::array<float, 16>& mu,
          const std::array<float, 16>& mv)
      : p_(p), mu_(mu), mv_(mv) {
    // Bezier control points: C = Mb⁻¹·M·G in each direction.
    Imath::M44d mb(-1, 3, -3, 1, 3, -6, 3, 0, -3, 3, 0, 0, 1, 0, 0, 0);
    Imath::M44d mbi = mb.inverse();
    Imath::M44d Mu, Mv;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) Mu[r][c] = mu[size_t(r * 4 + c)], Mv[r][c] = mv[size_t(r * 4 + c)];
    Imath::M44d cu = mbi * Mu, cv = mbi * Mv;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        Imath::V3d acc(0);
        for (int b = 0; b < 4; ++b)
          for (int a = 0; a < 4; ++a) {
            const V3& q = p_[size_t(b * 4 + a)];
            acc += Imath::V3d(q.x, q.y, q.z) * (cu[i][a] * cv[j][b]);
          }
        bez_[size_t(j * 4 + i)] = V3(float(acc.x), float(acc.y), float(acc.z));
      }
  }
  void weights(float t, bool in_u, float w[4]) const override {
    float dw[4];
    basis_weights(in_u ? mu_ : mv_, t, w, dw);
  }
  void eval_row(const float* us, int n, float v, Grid& g, size_t off) const override {
    float wv[4], dwv[4];
    basis_weights(mv_, v, wv, dwv);
    V3 Q[4], dQ[4];
    for (int i = 0; i < 4; ++i) {
      Q[i] = dQ[i] = V3(0);
      for (int j = 0; j < 4; ++j) {
        Q[i] += p_[size_t(j * 4 + i)] * wv[j];
        dQ[i] += p_[size_t(j * 4 + i)] * dwv[j];
      }
    }
    for (int k = 0; k < n; ++k) {
      float wu[4], dwu[4];
      basis_weights(mu_, us[k], wu, dwu);
      size_t at = off + size_t(k);
      g.P.set(at, Q[0] * wu[0] + Q[1] * wu[1] + Q[2] * wu[2] + Q[3] * wu[3]);
      g.dPdu.set(at, Q[0] * dwu[0] + Q[1] * dwu[1] + Q[2] * dwu[2] + Q[3] * dwu[3]);
      g.dPdv.set(at, dQ[0] * wu[0] + dQ[1] * wu[1] + dQ[2] * wu[2] + dQ[3] * wu[3]);
    }
  }
  Box3 bound(float u0, float u1, float v0, float v1) const override {
    V3 rows[16];
    for (int j = 0; j < 4; ++j) {
      const V3* r = &bez_[size_t(j * 4)];
      rows[j * 4 + 0] = blossom(r, u0, u0, u0);
      rows[j * 4 + 1] = blossom(r, u0, u0, u1);
      rows[j * 4 + 2] = blossom(r, u0, u1, u1);
      rows[j * 4 + 3] = blossom(r, u1, u1, u1);
    }
    Box3 b;
    for (int i = 0; i < 4; ++i) {
      V3 col[4] = {rows[i], rows[4 + i], rows[8 + i], rows[12 + i]};
      b.extendBy(blossom(col, v0, v0, v0));
      b.extendBy(blossom(col, v0, v0, v1));
      b.extendBy(blossom(col, v0, v1, v1));
      b.extendBy(blossom(col, v1, v1, v1));
    }
    V3 pad = (b.max - b.min) * 1e-5f + V3(1e-6f);
    b.min -= pad, b.max += pad;
    return b;
  }

 private:
  std::array<V3, 16> p_, bez_;
  std::array<float, 16> mu_, mv_;
};

void push_root(std::shared_ptr<SurfaceRoot> root, uint32_t object, uint64_t& seq,
               std::vector<PrimitivePtr>& out) {
  auto piece = std::make_unique<SurfacePiece>(std::move(root), 0.0f, 1.0f, 0.0f, 1.0f);
  piece->object = object;
  piece->key.root = seq++;
  out.push_back(std::move(piece));
}

}  // namespace

std::unique_ptr<Surface> make_bilinear(const std::array<V3, 4>& p) {
  return std::make_unique<Bilinear>(p);
}
std::unique_ptr<Surface> make_bicubic(const std::array<V3, 16>& p, const std::array<float, 16>& mu,
                                      const std::array<float, 16>& mv) {
  return std::make_unique<Bicubic>(p, mu, mv);
}

bool build_patch_mesh(bool bicubic, int nu, bool uperiodic, int nv, bool vperiodic,
                      const std::vector<V3>& P, const std::shared_ptr<const PrimitiveInfo>& info,
                      uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                      std::string* error) {
  const Attributes* at = info->attrs.get();
  int ustep = bicubic ? std::max(1, at ? at->ustep : 3) : 1;
  int vstep = bicubic ? std::max(1, at ? at->vstep : 3) : 1;
  int order = bicubic ? 4 : 2;
  if (nu < (uperiodic ? 1 : order) || nv < (vperiodic ? 1 : order)) {
    if (error) *error = "too few control points for the patch mesh";
    return false;
  }
  if (size_t(nu) * size_t(nv) != P.size()) {
    if (error) *error = "patch mesh has " + std::to_string(P.size()) + " points, expected nu*nv";
    return false;
  }
  int nup = uperiodic ? nu / ustep : (nu - order) / ustep + 1;
  int nvp = vperiodic ? nv / vstep : (nv - order) / vstep + 1;
  if (nup <= 0 || nvp <= 0) {
    if (error) *error = "patch mesh produces no patches";
    return false;
  }
  int nvaru = uperiodic ? nup : nup + 1;
  int nvarv = vperiodic ? nvp : nvp + 1;
  std::array<float, 16> bez{-1, 3, -3, 1, 3, -6, 3, 0, -3, 3, 0, 0, 1, 0, 0, 0};
  std::array<float, 16> mu = at ? at->ubasis : bez, mv = at ? at->vbasis : bez;
  for (int pv = 0; pv < nvp; ++pv) {
    for (int pu = 0; pu < nup; ++pu) {
      auto root = std::make_shared<SurfaceRoot>();
      root->info = info;
      PrimvarBinding& b = root->binding;
      b.uniform_index = pv * nup + pu;
      for (int c = 0; c < 4; ++c) {
        int cu = (pu + (c & 1)) % nvaru, cv = (pv + (c >> 1)) % nvarv;
        b.varying[size_t(c)].idx[0] = cv * nvaru + cu;
        b.facevarying[size_t(c)] = b.varying[size_t(c)];
      }
      if (bicubic) {
        std::array<V3, 16> cp;
        for (int j = 0; j < 4; ++j)
          for (int i = 0; i < 4; ++i) {
            int iu = (pu * ustep + i) % nu, iv = (pv * vstep + j) % nv;
            cp[size_t(j * 4 + i)] = P[size_t(iv * nu + iu)];
            b.vertex16[size_t(j * 4 + i)] = iv * nu + iu;
          }
        b.bicubic = true;
        root->surface = make_bicubic(cp, mu, mv);
      } else {
        std::array<V3, 4> cp;
        for (int c = 0; c < 4; ++c) {
          int iu = (pu + (c & 1)) % nu, iv = (pv + (c >> 1)) % nv;
          cp[size_t(c)] = P[size_t(iv * nu + iu)];
          b.vertex4[size_t(c)].idx[0] = iv * nu + iu;
        }
        root->surface = make_bilinear(cp);
      }
      root->gu0 = float(pu) / float(nup), root->gu1 = float(pu + 1) / float(nup);
      root->gv0 = float(pv) / float(nvp), root->gv1 = float(pv + 1) / float(nvp);
      push_root(std::move(root), object, seq, out);
    }
  }
  return true;
}

void build_quadric(const QuadricParams& q, const std::shared_ptr<const PrimitiveInfo>& info,
                   uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out) {
  auto root = std::make_shared<SurfaceRoot>();
  root->info = info;
  for (int c = 0; c < 4; ++c) {
    root->binding.varying[size_t(c)].idx[0] = c;
    root->binding.vertex4[size_t(c)].idx[0] = c;
    root->binding.facevarying[size_t(c)].idx[0] = c;
  }
  root->surface = make_quadric(q);
  push_root(std::move(root), object, seq, out);
}

}  // namespace dice::detail
