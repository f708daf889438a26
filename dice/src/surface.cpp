// SurfacePiece: bound, dicing estimate, split and dice for every parametric surface (quadrics,
// bilinear and bicubic patches, polygon pieces). Dicing evaluates whole rows through the
// Surface, transforms to camera space, computes normals and interpolates primitive variables.
#include "surface.h"

#include <algorithm>
#include <cmath>
#include <typeinfo>

namespace dice {
Primitive::~Primitive() = default;
}

namespace dice::detail {

namespace {


int pow2ceil(float x, int limit) {
  if (!(x > 1)) return 1;
  if (x >= float(limit)) return limit;
  int n = 1;
  while (float(n) < x) n <<= 1;
  return n;
}

// Exact at both ends, and exact for dyadic ranges and power-of-two counts.
inline float lerp_param(float a, float b, int i, int n) {
  if (i == n) return b;
  return a + (b - a) * (float(i) / float(n));
}

void transform_points(Vec3Array& a, const M44& m, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    float x = a.x[i], y = a.y[i], z = a.z[i];
    float w = x * m[0][3] + y * m[1][3] + z * m[2][3] + m[3][3];
    float iw = w != 0 ? 1.0f / w : 1.0f;
    a.x[i] = (x * m[0][0] + y * m[1][0] + z * m[2][0] + m[3][0]) * iw;
    a.y[i] = (x * m[0][1] + y * m[1][1] + z * m[2][1] + m[3][1]) * iw;
    a.z[i] = (x * m[0][2] + y * m[1][2] + z * m[2][2] + m[3][2]) * iw;
  }
}
void transform_vectors(Vec3Array& a, const M44& m, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    float x = a.x[i], y = a.y[i], z = a.z[i];
    a.x[i] = x * m[0][0] + y * m[1][0] + z * m[2][0];
    a.y[i] = x * m[0][1] + y * m[1][1] + z * m[2][1];
    a.z[i] = x * m[0][2] + y * m[1][2] + z * m[2][2];
  }
}

// Value of component c of a corner (weighted sum of items).
inline float corner_value(const PrimvarSource& s, const Corner& k, int c) {
  float v = 0;
  for (int m = 0; m < k.n; ++m) {
    size_t at = size_t(k.idx[m]) * size_t(s.components) + size_t(c);
    if (at < s.values.size()) v += k.w[m] * s.values[at];
  }
  return v;
}

}  // namespace

Box3 SurfacePiece::bound() const {
  Box3 b = transform_box(root_->surface->bound(u0_, u1_, v0_, v1_), root_->info->to_camera);
  // A moving piece is bounded over its whole path: every motion sample's bound (the path
  // between two samples is their linear blend, inside the union of the two boxes).
  for (int k = 1; k < root_->motion_samples(); ++k) {
    Box3 bk = transform_box(root_->surface_at(k).bound(u0_, u1_, v0_, v1_), root_->to_camera_at(k));
    if (!bk.isEmpty()) b.extendBy(bk);
  }
  return b;
}

float SurfacePiece::edge_length(const DiceSettings& s, bool in_u, float fixed, float a,
                                float b) const {
  constexpr int kSamples = 5;
  thread_local Grid g;  // scratch: no allocation per call
  if (g.P.size() != kSamples) g.P.resize(kSamples), g.dPdu.resize(kSamples), g.dPdv.resize(kSamples);
  float ps[kSamples];
  for (int i = 0; i < kSamples; ++i) ps[i] = lerp_param(a, b, i, kSamples - 1);
  if (in_u) {
    root_->surface->eval_row(ps, kSamples, fixed, g, 0);
  } else {
    for (int i = 0; i < kSamples; ++i) root_->surface->eval_row(&fixed, 1, ps[i], g, size_t(i));
  }
  transform_points(g.P, root_->info->to_camera, kSamples);
  const Camera& cam = *s.camera;
  float len = 0;
  V3 prev;
  for (int i = 0; i < kSamples; ++i) {
    V3 p = g.P.get(size_t(i));
    if (cam.perspective() && p.z < cam.eye_split_plane()) return 1e30f;
    V3 r = cam.to_raster(p);
    if (i > 0) len += std::hypot(r.x - prev.x, r.y - prev.y);
    prev = r;
  }
  return std::isfinite(len) ? len : 1e30f;
}

DiceEstimate SurfacePiece::estimate(const DiceSettings& s) const {
  float step = std::sqrt(std::max(s.shading_rate, 1e-4f));
  int limit = 1 << 20;
  float um = 0.5f * (u0_ + u1_), vm = 0.5f * (v0_ + v1_);
  float lu = std::max({edge_length(s, true, v0_, u0_, u1_), edge_length(s, true, v1_, u0_, u1_),
                       edge_length(s, true, vm, u0_, u1_)});
  float lv = std::max({edge_length(s, false, u0_, v0_, v1_), edge_length(s, false, u1_, v0_, v1_),
                       edge_length(s, false, um, v0_, v1_)});
  int ru = pow2ceil(lu / step, limit), rv = pow2ceil(lv / step, limit);
  DiceEstimate e;
  e.nu = ru + 1, e.nv = rv + 1;
  e.split_u = ru >= rv;
  e.diceable = int64_t(ru) * int64_t(rv) <= int64_t(std::max(1, s.max_grid_size)) &&
               ru < limit && rv < limit;
  return e;
}

void SurfacePiece::split(const DiceEstimate& hint, std::vector<PrimitivePtr>& out) const {
  PrimitivePtr a, b;
  if (hint.split_u) {
    float um = 0.5f * (u0_ + u1_);
    if (!(um > u0_ && um < u1_)) return;
    a = std::make_unique<SurfacePiece>(root_, u0_, um, v0_, v1_);
    b = std::make_unique<SurfacePiece>(root_, um, u1_, v0_, v1_);
  } else {
    float vm = 0.5f * (v0_ + v1_);
    if (!(vm > v0_ && vm < v1_)) return;
    a = std::make_unique<SurfacePiece>(root_, u0_, u1_, v0_, vm);
    b = std::make_unique<SurfacePiece>(root_, u0_, u1_, vm, v1_);
  }
  a->object = b->object = object;
  a->key = key.child(0), b->key = key.child(1);
  out.push_back(std::move(a));
  out.push_back(std::move(b));
}

int SurfacePiece::natural_rate(const DiceSettings& s, const DiceEstimate& e, int k) const {
  const float step = std::sqrt(std::max(s.shading_rate, 1e-4f));
  const int su = std::max(1, std::max(2, e.nu) - 1), sv = std::max(1, std::max(2, e.nv) - 1);
  switch (k) {
    case 0: return pow2ceil(edge_length(s, true, v0_, u0_, u1_) / step, su);
    case 1: return pow2ceil(edge_length(s, false, u1_, v0_, v1_) / step, sv);
    case 2: return pow2ceil(edge_length(s, true, v1_, u0_, u1_) / step, su);
    default: return pow2ceil(edge_length(s, false, u0_, v0_, v1_) / step, sv);
  }
}

bool SurfacePiece::dice(const DiceSettings& s, const DiceEstimate& e, Grid& g) const {
  int nu = std::max(2, e.nu), nv = std::max(2, e.nv);
  std::vector<Grid::EdgeSpan> spans[4];
  const bool stitched = plan_stitch(s, e, nu, nv, spans);
  g.allocate(nu, nv);
  std::vector<float> us(static_cast<size_t>(nu)), vs(static_cast<size_t>(nv));
  for (int i = 0; i < nu; ++i) us[size_t(i)] = lerp_param(u0_, u1_, i, nu - 1);
  for (int j = 0; j < nv; ++j) vs[size_t(j)] = lerp_param(v0_, v1_, j, nv - 1);
  const Surface& surf = *root_->surface;
  for (int j = 0; j < nv; ++j) surf.eval_row(us.data(), nu, vs[size_t(j)], g, g.index(0, j));

  const PrimitiveInfo& info = *root_->info;
  size_t n = g.size();
  // Default s, t for polygons are object-space x and y (taken before the transform).
  bool polygon_st = info.polygon && info.ist < 0 && info.is < 0;
  if (polygon_st) {
    std::copy(g.P.x.begin(), g.P.x.end(), g.s.begin());
    std::copy(g.P.y.begin(), g.P.y.end(), g.t.begin());
  }
  transform_points(g.P, info.to_camera, n);
  transform_vectors(g.dPdu, info.to_camera, n);
  transform_vectors(g.dPdv, info.to_camera, n);
  // Derivatives with respect to the primitive's global (u, v).
  float su = 1.0f / (root_->gu1 - root_->gu0), sv = 1.0f / (root_->gv1 - root_->gv0);
  for (size_t i = 0; i < n; ++i) {
    g.dPdu.x[i] *= su, g.dPdu.y[i] *= su, g.dPdu.z[i] *= su;
    g.dPdv.x[i] *= sv, g.dPdv.y[i] *= sv, g.dPdv.z[i] *= sv;
  }
  for (int j = 0; j < nv; ++j) {
    float gv = root_->gv0 + vs[size_t(j)] * (root_->gv1 - root_->gv0);
    for (int i = 0; i < nu; ++i) {
      size_t k = g.index(i, j);
      g.u[k] = root_->gu0 + us[size_t(i)] * (root_->gu1 - root_->gu0);
      g.v[k] = gv;
    }
  }
  g.du = (u1_ - u0_) * (root_->gu1 - root_->gu0) / float(nu - 1);
  g.dv = (v1_ - v0_) * (root_->gv1 - root_->gv0) / float(nv - 1);

  // Crack prevention: each boundary edge presents the rate its own geometry asks for, and
  // where a neighbour of another split depth meets it, the rate the two agree on (stitch.cpp).
  for (int k = 0; k < 4; ++k) g.edge_segments[k] = natural_rate(s, e, k);
  if (stitched)
    for (int k = 0; k < 4; ++k) g.edge_spans[k] = spans[k];
  g.snap_edges();

  // Motion: the same (u, v) points at each later motion time, snapped at the same edge rates.
  if (root_->motion_samples() >= 2) {
    const int nt = root_->motion_samples();
    g.motion_times = info.motion_times;
    g.motion_P.resize(size_t(nt - 1));
    Grid scratch;
    scratch.nu = nu, scratch.nv = nv;
    scratch.P.resize(n), scratch.dPdu.resize(n), scratch.dPdv.resize(n);
    for (int k = 1; k < nt; ++k) {
      const Surface& sk = root_->surface_at(k);
      for (int j = 0; j < nv; ++j) sk.eval_row(us.data(), nu, vs[size_t(j)], scratch, g.index(0, j));
      transform_points(scratch.P, root_->to_camera_at(k), n);
      std::copy(g.edge_segments, g.edge_segments + 4, scratch.edge_segments);
      for (int side = 0; side < 4; ++side) scratch.edge_spans[side] = g.edge_spans[side];
      scratch.snap_edges();
      g.motion_P[size_t(k - 1)] = scratch.P;
    }
  }

  g.compute_geometric_normals(info.flip_normals);
  interpolate_vars(g, us, vs);
  if (!polygon_st && info.ist < 0 && info.is < 0) {
    // s, t from the texture coordinates at the corners of the (global) parameter square.
    const auto& tc = info.attrs ? info.attrs->texture_coords
                                : std::array<float, 8>{0, 0, 1, 0, 0, 1, 1, 1};
    const SurfaceRoot& r = *root_;
    float iu = 1.0f / (r.su1 - r.su0), iv = 1.0f / (r.sv1 - r.sv0);
    for (size_t k = 0; k < n; ++k) {
      float a = (g.u[k] - r.su0) * iu, b = (g.v[k] - r.sv0) * iv;
      float w0 = (1 - a) * (1 - b), w1 = a * (1 - b), w2 = (1 - a) * b, w3 = a * b;
      if (info.is < 0) g.s[k] = w0 * tc[0] + w1 * tc[2] + w2 * tc[4] + w3 * tc[6];
      if (info.it < 0) g.t[k] = w0 * tc[1] + w1 * tc[3] + w2 * tc[5] + w3 * tc[7];
    }
  }
  if (!g.has_N) {
    g.N = g.Ng;
  }
  return true;
}

namespace {

// Pairs one piece of every motion sample (same root parameter range) into a piece whose root
// carries every sample's surface. `info` caches the shared PrimitiveInfo of sample 0's request.
bool merge_pieces(const std::vector<float>& times, const std::vector<const SurfacePiece*>& ps,
                  std::shared_ptr<const PrimitiveInfo>& info, const PrimitiveInfo*& base_info,
                  std::vector<PrimitivePtr>& out) {
  const SurfacePiece* base = ps[0];
  for (size_t k = 1; k < ps.size(); ++k)
    if (!ps[k] || ps[k]->u0() != base->u0() || ps[k]->u1() != base->u1() ||
        ps[k]->v0() != base->v0() || ps[k]->v1() != base->v1())
      return false;
  if (!info || base_info != base->root().info.get()) {
    base_info = base->root().info.get();
    if (base_info->motion_times == times) {
      info = base->root().info;  // the builder gave the request the block's times
    } else {
      auto copy = std::make_shared<PrimitiveInfo>(*base_info);
      // Transform motion with other times than the deformation's cannot be combined.
      if (copy->motion_times != times) copy->motion_to_camera.clear();
      copy->motion_times = times;
      info = std::move(copy);
    }
  }
  auto root = std::make_shared<SurfaceRoot>(base->root());
  root->info = info;
  root->motion_surfaces.clear();
  for (size_t k = 1; k < ps.size(); ++k) root->motion_surfaces.push_back(ps[k]->root().surface);
  auto piece = std::make_unique<SurfacePiece>(root, base->u0(), base->u1(), base->v0(), base->v1());
  piece->object = base->object;
  piece->key = base->key;
  out.push_back(std::move(piece));
  return true;
}

// A deforming primitive that is not yet a surface piece (a subdivision mesh, a group of points
// or curves, a trimmed patch): every sample splits in step (the same topology splits the same
// way), and the pieces they reach are paired. Where the samples stop agreeing (a different
// number of children, or ranges), the first sample's children are used alone.
class MotionGroup : public Primitive {
 public:
  MotionGroup(std::vector<float> times, std::vector<PrimitivePtr> samples)
      : times_(std::move(times)), samples_(std::move(samples)) {
    object = samples_[0]->object;
    key = samples_[0]->key;
  }
  Box3 bound() const override {
    Box3 b;
    for (const auto& s : samples_) {
      Box3 x = s->bound();
      if (!x.isEmpty()) b.extendBy(x);
    }
    return b;
  }
  DiceEstimate estimate(const DiceSettings& s) const override { return samples_[0]->estimate(s); }
  void split(const DiceEstimate& hint, std::vector<PrimitivePtr>& out) const override {
    std::vector<std::vector<PrimitivePtr>> kids(samples_.size());
    for (size_t k = 0; k < samples_.size(); ++k) samples_[k]->split(hint, kids[k]);
    for (const auto& c : kids)
      if (c.size() != kids[0].size()) {
        for (auto& p : kids[0]) out.push_back(std::move(p));
        return;
      }
    std::shared_ptr<const PrimitiveInfo> info;
    const PrimitiveInfo* base_info = nullptr;
    for (size_t i = 0; i < kids[0].size(); ++i) {
      std::vector<const SurfacePiece*> ps;
      for (auto& c : kids) ps.push_back(dynamic_cast<const SurfacePiece*>(c[i].get()));
      if (ps[0] && merge_pieces(times_, ps, info, base_info, out)) continue;
      if (ps[0]) {
        out.push_back(std::move(kids[0][i]));
        continue;
      }
      std::vector<PrimitivePtr> group;
      for (auto& c : kids) group.push_back(std::move(c[i]));
      out.push_back(std::make_unique<MotionGroup>(times_, std::move(group)));
    }
  }
  // A diceable sample that is not a surface piece (a kept trimmed piece): every sample dices
  // to the same (u, v) points; the later ones give the motion positions.
  bool dice(const DiceSettings& s, const DiceEstimate& e, Grid& g) const override {
    if (!samples_[0]->dice(s, e, g)) return false;
    std::vector<Vec3Array> later;
    for (size_t k = 1; k < samples_.size(); ++k) {
      Grid gk;
      if (!samples_[k]->dice(s, e, gk) || gk.nu != g.nu || gk.nv != g.nv) return true;  // static
      later.push_back(std::move(gk.P));
    }
    g.motion_times = times_;
    g.motion_P = std::move(later);
    return true;
  }

 private:
  std::vector<float> times_;
  std::vector<PrimitivePtr> samples_;
};

}  // namespace

bool merge_motion(const std::vector<float>& times, std::vector<std::vector<PrimitivePtr>>& samples,
                  std::vector<PrimitivePtr>& out, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (samples.size() < 2 || samples.size() != times.size())
    return fail("a motion block needs one request per time");
  const size_t count = samples[0].size();
  for (const auto& s : samples)
    if (s.size() != count) return fail("the motion samples do not have the same topology");
  // Check everything first: on failure the caller keeps the first sample intact.
  for (size_t i = 0; i < count; ++i) {
    const Primitive* a = samples[0][i].get();
    if (!a) return fail("the motion samples do not have the same topology");
    const auto* pa = dynamic_cast<const SurfacePiece*>(a);
    for (const auto& s : samples) {
      const Primitive* b = s[i].get();
      if (!b || typeid(*b) != typeid(*a)) return fail("the motion samples do not have the same topology");
      const auto* pb = dynamic_cast<const SurfacePiece*>(b);
      if (pa && (pb->u0() != pa->u0() || pb->u1() != pa->u1() || pb->v0() != pa->v0() ||
                 pb->v1() != pa->v1()))
        return fail("the motion samples do not have the same topology");
    }
  }
  std::shared_ptr<const PrimitiveInfo> info;  // one per request, shared by its pieces
  const PrimitiveInfo* base_info = nullptr;
  for (size_t i = 0; i < count; ++i) {
    std::vector<const SurfacePiece*> ps;
    for (auto& s : samples) ps.push_back(dynamic_cast<const SurfacePiece*>(s[i].get()));
    if (ps[0]) {
      merge_pieces(times, ps, info, base_info, out);
      continue;
    }
    std::vector<PrimitivePtr> group;
    for (auto& s : samples) group.push_back(std::move(s[i]));
    out.push_back(std::make_unique<MotionGroup>(times, std::move(group)));
  }
  return true;
}

void SurfacePiece::interpolate_vars(Grid& g, const std::vector<float>& us,
                                    const std::vector<float>& vs) const {
  const PrimitiveInfo& info = *root_->info;
  const PrimvarBinding& bind = root_->binding;
  const Surface& surf = *root_->surface;
  size_t n = g.size();
  int nu = g.nu, nv = g.nv;
  std::vector<float> wu, wv;  // bicubic weights per column / row
  auto ensure_weights = [&] {
    if (!wu.empty()) return;
    wu.resize(size_t(nu) * 4), wv.resize(size_t(nv) * 4);
    for (int i = 0; i < nu; ++i) surf.weights(us[size_t(i)], true, &wu[size_t(i) * 4]);
    for (int j = 0; j < nv; ++j) surf.weights(vs[size_t(j)], false, &wv[size_t(j) * 4]);
  };
  // Writes component c of variable `src` over the grid into dst[k * stride ... ] (stride 1).
  auto fill = [&](const PrimvarSource& src, int c, float* dst, bool& uniform) {
    using SC = ribparse::StorageClass;
    uniform = false;
    switch (src.cls) {
      case SC::Constant:
      case SC::Uniform: {
        size_t item = src.cls == SC::Constant ? 0 : size_t(bind.uniform_index);
        size_t at = item * size_t(src.components) + size_t(c);
        dst[0] = at < src.values.size() ? src.values[at] : 0.0f;
        uniform = true;
        return;
      }
      case SC::Vertex:
        if (surf.fill_var(src, c, us.data(), nu, vs.data(), nv, dst)) return;
        if (bind.bicubic) {
          ensure_weights();
          float cp[16];
          for (int m = 0; m < 16; ++m) {
            size_t at = size_t(bind.vertex16[size_t(m)]) * size_t(src.components) + size_t(c);
            cp[m] = at < src.values.size() ? src.values[at] : 0.0f;
          }
          for (int j = 0; j < nv; ++j) {
            const float* b = &wv[size_t(j) * 4];
            float row[4];
            for (int a = 0; a < 4; ++a)
              row[a] = b[0] * cp[a] + b[1] * cp[4 + a] + b[2] * cp[8 + a] + b[3] * cp[12 + a];
            for (int i = 0; i < nu; ++i) {
              const float* w = &wu[size_t(i) * 4];
              dst[g.index(i, j)] = w[0] * row[0] + w[1] * row[1] + w[2] * row[2] + w[3] * row[3];
            }
          }
          return;
        }
        [[fallthrough]];
      case SC::Varying:
      case SC::FaceVarying:
      case SC::FaceVertex: {
        if (src.cls != SC::Vertex && surf.fill_var(src, c, us.data(), nu, vs.data(), nv, dst))
          return;
        const auto& corners = src.cls == SC::Vertex      ? bind.vertex4
                              : src.cls == SC::Varying   ? bind.varying
                                                         : bind.facevarying;
        float c0 = corner_value(src, corners[0], c), c1 = corner_value(src, corners[1], c);
        float c2 = corner_value(src, corners[2], c), c3 = corner_value(src, corners[3], c);
        for (int j = 0; j < nv; ++j) {
          float b = vs[size_t(j)];
          float l = c0 + (c2 - c0) * b, r = c1 + (c3 - c1) * b;
          for (int i = 0; i < nu; ++i) dst[g.index(i, j)] = l + (r - l) * us[size_t(i)];
        }
        return;
      }
    }
  };
  auto fill_std = [&](int var, std::vector<float>* comps[], int ncomp) {
    const PrimvarSource& src = info.vars[size_t(var)];
    for (int c = 0; c < ncomp && c < src.components; ++c) {
      bool uniform;
      fill(src, c, comps[c]->data(), uniform);
      if (uniform) std::fill(comps[c]->begin() + 1, comps[c]->begin() + long(n), (*comps[c])[0]);
    }
  };
  V3 cs = info.attrs ? info.attrs->color : V3(1, 1, 1);
  V3 os = info.attrs ? info.attrs->opacity : V3(1, 1, 1);
  if (info.iCs >= 0) {
    std::vector<float>* c[3] = {&g.Cs.x, &g.Cs.y, &g.Cs.z};
    fill_std(info.iCs, c, 3);
  } else {
    g.Cs.fill(cs);
  }
  if (info.iOs >= 0) {
    std::vector<float>* c[3] = {&g.Os.x, &g.Os.y, &g.Os.z};
    fill_std(info.iOs, c, 3);
  } else {
    g.Os.fill(os);
  }
  if (info.ist >= 0) {
    std::vector<float>* c[2] = {&g.s, &g.t};
    fill_std(info.ist, c, 2);
  }
  if (info.is >= 0) {
    std::vector<float>* c[1] = {&g.s};
    fill_std(info.is, c, 1);
  }
  if (info.it >= 0) {
    std::vector<float>* c[1] = {&g.t};
    fill_std(info.it, c, 1);
  }
  if (info.iN >= 0) {
    std::vector<float>* c[3] = {&g.N.x, &g.N.y, &g.N.z};
    fill_std(info.iN, c, 3);
    transform_vectors(g.N, info.normal_to_camera, n);
    for (size_t k = 0; k < n; ++k) {
      V3 v = g.N.get(k);
      float l = v.length();
      g.N.set(k, l > 0 ? v / l : g.Ng.get(k));
      // Given normals decide which side is the front: Ng is turned to agree with N, as Aqsis,
      // Pixie and PRMan do (a clockwise polygon with normals towards the eye faces the eye), so
      // faceforward(N, I) keeps the given normal.
      if (g.N.get(k).dot(g.Ng.get(k)) < 0) g.Ng.set(k, -g.Ng.get(k));
    }
    g.has_N = true;
  }
  for (size_t vi = 0; vi < info.vars.size(); ++vi) {
    int i = int(vi);
    if (i == info.iCs || i == info.iOs || i == info.ist || i == info.is || i == info.it ||
        i == info.iN)
      continue;
    const PrimvarSource& src = info.vars[vi];
    GridVar gv;
    gv.name = src.name;
    gv.type = src.type;
    gv.components = src.components;
    gv.array_size = src.array_size;
    if (src.type == VarType::String) {
      gv.uniform = true;
      size_t per = size_t(std::max(1, src.array_size));
      size_t item = src.cls == ribparse::StorageClass::Uniform ? size_t(bind.uniform_index) : 0;
      for (size_t m = 0; m < per && item * per + m < src.strings.size(); ++m)
        gv.strings.push_back(src.strings[item * per + m]);
      g.vars.push_back(std::move(gv));
      continue;
    }
    bool uniform = src.cls == ribparse::StorageClass::Constant ||
                   src.cls == ribparse::StorageClass::Uniform;
    size_t np = uniform ? 1 : n;
    gv.uniform = uniform;
    gv.data.assign(np * size_t(src.components), 0.0f);
    for (int c = 0; c < src.components; ++c) {
      bool u;
      fill(src, c, gv.data.data() + size_t(c) * np, u);
    }
    // Points, vectors and normals are given in object space: move them to camera space.
    if (src.type == VarType::Point || src.type == VarType::Vector || src.type == VarType::Normal) {
      for (int a = 0; a + 2 < src.components; a += 3) {
        Vec3Array tmp;
        tmp.x.assign(gv.data.begin() + long(size_t(a) * np), gv.data.begin() + long(size_t(a + 1) * np));
        tmp.y.assign(gv.data.begin() + long(size_t(a + 1) * np), gv.data.begin() + long(size_t(a + 2) * np));
        tmp.z.assign(gv.data.begin() + long(size_t(a + 2) * np), gv.data.begin() + long(size_t(a + 3) * np));
        if (src.type == VarType::Point) transform_points(tmp, info.to_camera, np);
        else if (src.type == VarType::Vector) transform_vectors(tmp, info.to_camera, np);
        else transform_vectors(tmp, info.normal_to_camera, np);
        std::copy(tmp.x.begin(), tmp.x.end(), gv.data.begin() + long(size_t(a) * np));
        std::copy(tmp.y.begin(), tmp.y.end(), gv.data.begin() + long(size_t(a + 1) * np));
        std::copy(tmp.z.begin(), tmp.z.end(), gv.data.begin() + long(size_t(a + 2) * np));
      }
    }
    g.vars.push_back(std::move(gv));
  }
}

}  // namespace dice::detail
