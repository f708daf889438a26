// Blobby: regions of a lattice over the field's support, polygonised by marching tetrahedra
// into quads that are projected onto the implicit surface when diced (see blobby.h).
//
//   BlobbyRegion [lo, hi) cells --split--> halves (culled by the field's interval bound)
//                                 \-> ≤ 8³ cells: triangles (ItemGroup) --> 3 BlobbyPieces each
//   BlobbyPiece = SurfacePiece over a BlobbyQuad (chord corners, points projected on the surface)
//                 + dice: N = −∇f, primitive variables blended by the leaves' field values.
//
// No cracks: lattice points, and the crossing on each lattice edge, are computed from global
// lattice indices only (the edge taken in a canonical direction), so neighbouring regions and
// triangles share their vertices exactly; the Kuhn split of every cube into six tetrahedra
// along its main diagonal agrees on every shared face.
#include "blobby.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "item_group.h"
#include "prims.h"

namespace dice::detail {

namespace {

constexpr int kLeafCells = 8;   // a region of at most this many cells a side is polygonised
constexpr int kMaxCells = 128;  // lattice cells a side at most


struct BlobbyShared {
  std::shared_ptr<const BlobbyField> field;
  std::shared_ptr<const PrimitiveInfo> info;
  M44 camera_to_object;
  V3 origin, cell;
  int dims[3] = {1, 1, 1};
  float pad = 0;  // how far a diced point may be from its chord triangle (half a cell)
  // Deformation motion: the field at each later time (same program); empty when static.
  std::vector<std::shared_ptr<const BlobbyField>> later;
  // The object-space box b at every time: b and where its leaves carry it (a point's later
  // position is a convex blend of its leaves' carried points and itself).
  Box3 swept(const Box3& b, const std::vector<char>* active) const {
    Box3 out = b;
    if (b.isEmpty()) return out;
    for (const auto& f : later)
      for (int i = 0; i < field->leaves(); ++i)
        if (!active || (*active)[size_t(i)]) out.extendBy(field->carry_box(i, *f, b));
    return out;
  }
  V3 point(int i, int j, int k) const {
    return V3(origin.x + float(i) * cell.x, origin.y + float(j) * cell.y,
              origin.z + float(k) * cell.z);
  }
};

// One quad of a triangle: bilinear corners (0,0) (1,0) (0,1) (1,1) on the chord triangle; each
// point moves onto the surface along the field's gradient (Newton steps, at most half a cell).
class BlobbyQuad : public Surface {
 public:
  BlobbyQuad(std::shared_ptr<const BlobbyShared> s, std::shared_ptr<const std::vector<char>> active,
             const std::array<V3, 4>& c)
      : s_(std::move(s)), active_(std::move(active)), c_(c) {}
  void eval_row(const float* us, int n, float v, Grid& g, size_t off) const override {
    for (int k = 0; k < n; ++k) {
      float u = us[k];
      V3 a = c_[0] + (c_[1] - c_[0]) * u, b = c_[2] + (c_[3] - c_[2]) * u;
      V3 p = a + (b - a) * v;
      V3 tu = (c_[1] - c_[0]) * (1 - v) + (c_[3] - c_[2]) * v, tv = b - a;
      V3 n_;
      if (project(p, n_)) {
        tu -= n_ * (tu ^ n_);
        tv -= n_ * (tv ^ n_);
      }
      size_t at = off + size_t(k);
      g.P.set(at, p), g.dPdu.set(at, tu), g.dPdv.set(at, tv);
    }
  }
  Box3 bound(float u0, float u1, float v0, float v1) const override {
    Box3 b;
    const float us[2] = {u0, u1}, vs[2] = {v0, v1};
    for (float v : vs)
      for (float u : us) {
        V3 a = c_[0] + (c_[1] - c_[0]) * u, bb = c_[2] + (c_[3] - c_[2]) * u;
        b.extendBy(a + (bb - a) * v);
      }
    b.min -= V3(s_->pad), b.max += V3(s_->pad);
    return b;
  }
  const BlobbyShared& shared() const { return *s_; }
  const std::vector<char>* active() const { return active_.get(); }

  // Moves p onto the level set; n = the unit gradient there. False (p unchanged) where the
  // gradient vanishes or the surface is further than half a cell.
  bool project(V3& p, V3& n) const {
    const BlobbyField& f = *s_->field;
    V3 q = p, g;
    float tol = 1e-5f * s_->pad;
    for (int it = 0; it < 12; ++it) {
      float d = f.eval(q, &g, nullptr, active_.get()) - kBlobbyThreshold;
      float gg = g ^ g;
      if (!(gg > 1e-24f)) return false;
      float step = d / std::sqrt(gg);
      if (std::abs(step) <= tol) break;
      q -= g * (d / gg);
      if ((q - p).length() > s_->pad) return false;
    }
    float l = g.length();
    if (!(l > 0)) return false;
    n = g / l;
    p = q;
    return true;
  }

 private:
  std::shared_ptr<const BlobbyShared> s_;
  std::shared_ptr<const std::vector<char>> active_;
  std::array<V3, 4> c_;
};

// A surface piece of a blobby quad; dice adds the field's normals and blended variables.
class BlobbyPiece : public Primitive {
 public:
  BlobbyPiece(std::shared_ptr<const SurfaceRoot> root, float u0, float u1, float v0, float v1)
      : root_(root), base_(std::move(root), u0, u1, v0, v1) {}
  Box3 bound() const override {
    const auto& quad = static_cast<const BlobbyQuad&>(*root_->surface);
    if (quad.shared().later.empty()) return base_.bound();
    // Deforming: the sub-quad's box at every time, through every motion matrix.
    const Box3 b = quad.shared().swept(
        quad.bound(base_.u0(), base_.u1(), base_.v0(), base_.v1()), quad.active());
    const PrimitiveInfo& info = *root_->info;
    Box3 out = transform_box(b, info.to_camera);
    for (const M44& m : info.motion_to_camera) out.extendBy(transform_box(b, m));
    return out;
  }
  DiceEstimate estimate(const DiceSettings& s) const override { return base_.estimate(s); }
  void split(const DiceEstimate& hint, std::vector<PrimitivePtr>& out) const override {
    SurfacePiece b(root_, base_.u0(), base_.u1(), base_.v0(), base_.v1());
    b.object = object, b.key = key;
    std::vector<PrimitivePtr> halves;
    b.split(hint, halves);
    for (auto& h : halves) {
      const auto& sp = static_cast<const SurfacePiece&>(*h);
      auto p = std::make_unique<BlobbyPiece>(root_, sp.u0(), sp.u1(), sp.v0(), sp.v1());
      p->object = sp.object, p->key = sp.key;
      out.push_back(std::move(p));
    }
  }
  bool dice(const DiceSettings& s, const DiceEstimate& e, Grid& g) const override {
    if (!base_.dice(s, e, g)) return false;
    finish(g);
    return true;
  }

 private:
  void finish(Grid& g) const;
  void deform(Grid& g, const std::vector<float>& wts) const;
  std::shared_ptr<const SurfaceRoot> root_;
  SurfacePiece base_;
};

void BlobbyPiece::finish(Grid& g) const {
  const SurfaceRoot& root = base_.root();
  const auto& quad = static_cast<const BlobbyQuad&>(*root.surface);
  const BlobbyShared& sh = quad.shared();
  const BlobbyField& field = *sh.field;
  const PrimitiveInfo& info = *root.info;
  const size_t n = g.size();
  const int nl = field.leaves();
  std::vector<float> w(size_t(std::max(1, nl)));
  // Per point: normalised weights of the leaves (for the blended variables).
  std::vector<float> wts(n * size_t(std::max(1, nl)), 0.0f);
  for (size_t k = 0; k < n; ++k) {
    V3 p = g.P.get(k), po, grad;
    sh.camera_to_object.multVecMatrix(p, po);
    field.eval(po, &grad, w.data(), quad.active());
    // The outward normal (the field decreases outwards), on the side of Ng.
    V3 nc;
    info.normal_to_camera.multDirMatrix(-grad, nc);
    float l = nc.length();
    V3 ng = g.Ng.get(k);
    if (l > 0) {
      nc /= l;
      if ((nc ^ ng) < 0) nc = -nc;
      g.N.set(k, nc);
    } else {
      g.N.set(k, ng);
    }
    float sum = 0;
    int best = 0;
    for (int i = 0; i < nl; ++i) {
      sum += std::max(0.0f, w[size_t(i)]);
      if (w[size_t(i)] > w[size_t(best)]) best = i;
    }
    float* out = &wts[k * size_t(nl)];
    if (sum > 0) {
      for (int i = 0; i < nl; ++i) out[i] = std::max(0.0f, w[size_t(i)]) / sum;
    } else if (nl > 0) {
      out[best] = 1;
    }
  }
  g.has_N = true;
  if (!sh.later.empty()) deform(g, wts);
  // Variables with one value per leaf (varying, vertex): blended by the weights.
  using SC = ribparse::StorageClass;
  for (size_t vi = 0; vi < info.vars.size(); ++vi) {
    const PrimvarSource& src = info.vars[vi];
    if (src.cls == SC::Constant || src.cls == SC::Uniform || src.type == VarType::String) continue;
    const int i = int(vi);
    if (i == info.iN) continue;  // the field's normal wins
    auto blend = [&](int c, size_t k) {
      float v = 0;
      const float* wk = &wts[k * size_t(nl)];
      for (int m = 0; m < nl; ++m) {
        size_t at = size_t(m) * size_t(src.components) + size_t(c);
        if (wk[m] != 0 && at < src.values.size()) v += wk[m] * src.values[at];
      }
      return v;
    };
    std::vector<float>* std_comps[3] = {nullptr, nullptr, nullptr};
    if (i == info.iCs) std_comps[0] = &g.Cs.x, std_comps[1] = &g.Cs.y, std_comps[2] = &g.Cs.z;
    else if (i == info.iOs) std_comps[0] = &g.Os.x, std_comps[1] = &g.Os.y, std_comps[2] = &g.Os.z;
    else if (i == info.ist) std_comps[0] = &g.s, std_comps[1] = &g.t;
    else if (i == info.is) std_comps[0] = &g.s;
    else if (i == info.it) std_comps[0] = &g.t;
    if (std_comps[0]) {
      for (int c = 0; c < 3 && c < src.components; ++c)
        if (std_comps[c])
          for (size_t k = 0; k < n; ++k) (*std_comps[c])[k] = blend(c, k);
      continue;
    }
    for (GridVar& gv : g.vars) {
      if (gv.name != src.name || gv.uniform) continue;
      for (int c = 0; c < src.components; ++c)
        for (size_t k = 0; k < n; ++k) gv.data[size_t(c) * n + k] = blend(c, k);
      if (src.type == VarType::Point || src.type == VarType::Vector || src.type == VarType::Normal) {
        const M44& m = src.type == VarType::Normal ? info.normal_to_camera : info.to_camera;
        for (int a = 0; a + 2 < src.components; a += 3)
          for (size_t k = 0; k < n; ++k) {
            float* x = &gv.data[size_t(a) * n + k];
            V3 v(x[0], x[n], x[2 * n]), r;
            if (src.type == VarType::Point) m.multVecMatrix(v, r);
            else m.multDirMatrix(v, r);
            x[0] = r.x, x[n] = r.y, x[2 * n] = r.z;
          }
      }
    }
  }
}

// Deformation motion: each point at each later time is its leaves' carried points blended by
// the normalised field weights (wts, nl per point); points no leaf reaches stay. Edges are
// snapped at the grid's rates, as SurfacePiece::dice snaps every motion sample.
void BlobbyPiece::deform(Grid& g, const std::vector<float>& wts) const {
  const SurfaceRoot& root = base_.root();
  const auto& quad = static_cast<const BlobbyQuad&>(*root.surface);
  const BlobbyShared& sh = quad.shared();
  const BlobbyField& field = *sh.field;
  const PrimitiveInfo& info = *root.info;
  const size_t n = g.size();
  const int nl = field.leaves();
  const size_t nt = sh.later.size() + 1;
  if (info.motion_times.size() != nt) return;  // the builder gives the block's times
  g.motion_times = info.motion_times;
  g.motion_P.assign(nt - 1, Vec3Array());
  Grid scratch;
  scratch.nu = g.nu, scratch.nv = g.nv;
  scratch.P.resize(n);
  std::copy(g.edge_segments, g.edge_segments + 4, scratch.edge_segments);
  for (int side = 0; side < 4; ++side) scratch.edge_spans[side] = g.edge_spans[side];
  for (size_t k = 1; k < nt; ++k) {
    const BlobbyField& later = *sh.later[k - 1];
    const M44& to_cam = root.to_camera_at(int(k));
    for (size_t j = 0; j < n; ++j) {
      V3 p = g.P.get(j), po, moved(0), r;
      sh.camera_to_object.multVecMatrix(p, po);
      const float* w = &wts[j * size_t(std::max(1, nl))];
      float used = 0;
      for (int i = 0; i < nl; ++i)
        if (w[i] > 0) moved += field.carry(i, later, po) * w[i], used += w[i];
      moved += po * (1.0f - used);
      to_cam.multVecMatrix(moved, r);
      scratch.P.set(j, r);
    }
    scratch.snap_edges();
    g.motion_P[k - 1] = scratch.P;
  }
}

// The triangles of one polygonised region.
class TriangleSource : public ItemSource {
 public:
  std::shared_ptr<const BlobbyShared> shared;
  std::shared_ptr<const std::vector<char>> active;
  std::vector<std::array<V3, 3>> tris;

  size_t count() const override { return tris.size(); }
  Box3 item_bound(size_t i) const override {
    Box3 b;
    for (const V3& p : tris[i]) b.extendBy(p);
    b.min -= V3(shared->pad), b.max += V3(shared->pad);
    return shared->swept(b, active.get());
  }
  void make_pieces(size_t i, const PieceKey& key, uint32_t object,
                   std::vector<PrimitivePtr>& out) const override {
    const auto& t = tris[i];
    V3 m01 = (t[0] + t[1]) * 0.5f, m12 = (t[1] + t[2]) * 0.5f, m20 = (t[2] + t[0]) * 0.5f;
    V3 c = (t[0] + t[1] + t[2]) / 3.0f;
    const std::array<V3, 4> quads[3] = {{t[0], m01, m20, c}, {t[1], m12, m01, c}, {t[2], m20, m12, c}};
    for (int q = 0; q < 3; ++q) {
      auto root = std::make_shared<SurfaceRoot>();
      root->info = shared->info;
      root->surface = std::make_shared<BlobbyQuad>(shared, active, quads[q]);
      auto p = std::make_unique<BlobbyPiece>(root, 0.0f, 1.0f, 0.0f, 1.0f);
      p->object = object;
      p->key = child_key(key, q, 3);
      out.push_back(std::move(p));
    }
  }
};

class BlobbyRegion : public Primitive {
 public:
  BlobbyRegion(std::shared_ptr<const BlobbyShared> s, const std::array<int, 3>& lo,
               const std::array<int, 3>& hi)
      : s_(std::move(s)), lo_(lo), hi_(hi) {}
  Box3 box() const { return Box3(s_->point(lo_[0], lo_[1], lo_[2]), s_->point(hi_[0], hi_[1], hi_[2])); }
  Box3 bound() const override {
    Box3 b = box();
    b.min -= V3(s_->pad), b.max += V3(s_->pad);
    b = s_->swept(b, nullptr);
    const PrimitiveInfo& info = *s_->info;
    Box3 out = transform_box(b, info.to_camera);
    for (const M44& m : info.motion_to_camera) out.extendBy(transform_box(b, m));
    return out;
  }
  DiceEstimate estimate(const DiceSettings&) const override { return DiceEstimate{}; }
  void split(const DiceEstimate&, std::vector<PrimitivePtr>& out) const override;
  bool dice(const DiceSettings&, const DiceEstimate&, Grid&) const override { return false; }
  // Whether the field can cross the threshold in the box.
  static bool may_cross(const BlobbyField& f, const Box3& b) {
    Interval r = f.range(b);
    return r.lo <= kBlobbyThreshold && r.hi >= kBlobbyThreshold;
  }

 private:
  void polygonise(std::vector<PrimitivePtr>& out) const;
  std::shared_ptr<const BlobbyShared> s_;
  std::array<int, 3> lo_, hi_;
};

void BlobbyRegion::split(const DiceEstimate&, std::vector<PrimitivePtr>& out) const {
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (hi_[size_t(a)] - lo_[size_t(a)] > hi_[size_t(axis)] - lo_[size_t(axis)]) axis = a;
  const int len = hi_[size_t(axis)] - lo_[size_t(axis)];
  if (len <= kLeafCells) {
    polygonise(out);
    return;
  }
  const int mid = lo_[size_t(axis)] + len / 2;
  for (unsigned h = 0; h < 2; ++h) {
    std::array<int, 3> lo = lo_, hi = hi_;
    (h ? lo : hi)[size_t(axis)] = mid;
    auto r = std::make_unique<BlobbyRegion>(s_, lo, hi);
    if (!may_cross(*s_->field, r->box())) continue;
    r->object = object;
    r->key = key.child(h);
    out.push_back(std::move(r));
  }
}

void BlobbyRegion::polygonise(std::vector<PrimitivePtr>& out) const {
  const BlobbyShared& sh = *s_;
  const BlobbyField& f = *sh.field;
  Box3 padded = box();
  padded.min -= sh.cell, padded.max += sh.cell;
  auto active = std::make_shared<const std::vector<char>>(f.active_in(padded));
  const int nx = hi_[0] - lo_[0], ny = hi_[1] - lo_[1], nz = hi_[2] - lo_[2];
  const int px = nx + 1, py = ny + 1;
  std::vector<float> val(size_t(px) * size_t(py) * size_t(nz + 1));
  auto vidx = [&](int i, int j, int k) { return (size_t(k) * size_t(py) + size_t(j)) * size_t(px) + size_t(i); };
  bool any_in = false, any_out = false;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        float v = f.eval(sh.point(lo_[0] + i, lo_[1] + j, lo_[2] + k), nullptr, nullptr, active.get()) -
                  kBlobbyThreshold;
        val[vidx(i, j, k)] = v;
        (v >= 0 ? any_in : any_out) = true;
      }
  if (!any_in || !any_out) return;

  // The crossing on the lattice edge between two global lattice points (canonical direction).
  using Idx = std::array<int, 3>;
  std::unordered_map<uint64_t, V3> cache;
  auto crossing = [&](Idx a, float fa, Idx b, float fb) {
    if (std::tie(b[0], b[1], b[2]) < std::tie(a[0], a[1], a[2])) std::swap(a, b), std::swap(fa, fb);
    uint64_t key = 0;
    for (int c = 0; c < 3; ++c) key = key * 1024u + uint64_t(a[size_t(c)] - lo_[size_t(c)] + 1);
    for (int c = 0; c < 3; ++c) key = key * 4u + uint64_t(b[size_t(c)] - a[size_t(c)] + 1);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    V3 pa = sh.point(a[0], a[1], a[2]), pb = sh.point(b[0], b[1], b[2]);
    // Illinois regula falsi on the exact field between the bracketing ends.
    float t0 = 0, t1 = 1, f0 = fa, f1 = fb;
    int side = 0;
    float t = 0.5f;
    for (int it2 = 0; it2 < 24; ++it2) {
      t = f0 != f1 ? t0 - f0 * (t1 - t0) / (f1 - f0) : 0.5f * (t0 + t1);
      if (!(t > t0 && t < t1)) t = 0.5f * (t0 + t1);
      float ft = f.eval(pa + (pb - pa) * t, nullptr, nullptr, active.get()) - kBlobbyThreshold;
      if (std::abs(ft) < 1e-7f || t1 - t0 < 1e-6f) break;
      if ((ft >= 0) == (f0 >= 0)) {
        t0 = t, f0 = ft;
        if (side == -1) f1 *= 0.5f;
        side = -1;
      } else {
        t1 = t, f1 = ft;
        if (side == 1) f0 *= 0.5f;
        side = 1;
      }
    }
    V3 p = pa + (pb - pa) * t;
    cache.emplace(key, p);
    return p;
  };

  auto src = std::make_shared<TriangleSource>();
  src->shared = s_;
  src->active = active;
  src->to_camera = sh.info->to_camera;
  src->motion_to_camera = sh.info->motion_to_camera;
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        // Quick reject: a cube whose eight corners agree has no crossing on its tetrahedra.
        bool in0 = val[vidx(i, j, k)] >= 0, mixed = false;
        for (int c = 1; c < 8 && !mixed; ++c)
          mixed = (val[vidx(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))] >= 0) != in0;
        if (!mixed) continue;
        for (const auto& pm : perms) {
          Idx v[4];
          v[0] = {i, j, k};
          v[1] = v[0], v[1][size_t(pm[0])] += 1;
          v[2] = v[1], v[2][size_t(pm[1])] += 1;
          v[3] = {i + 1, j + 1, k + 1};
          float fv[4];
          Idx gv[4];
          bool in[4];
          int nin = 0;
          for (int c = 0; c < 4; ++c) {
            fv[c] = val[vidx(v[c][0], v[c][1], v[c][2])];
            gv[c] = {v[c][0] + lo_[0], v[c][1] + lo_[1], v[c][2] + lo_[2]};
            in[c] = fv[c] >= 0;
            nin += in[c];
          }
          if (nin == 0 || nin == 4) continue;
          int ins[4], outs[4], ni = 0, no = 0;
          for (int c = 0; c < 4; ++c) (in[c] ? ins[ni++] : outs[no++]) = c;
          V3 cin(0), cout(0);
          for (int c = 0; c < ni; ++c) cin += sh.point(gv[ins[c]][0], gv[ins[c]][1], gv[ins[c]][2]);
          for (int c = 0; c < no; ++c) cout += sh.point(gv[outs[c]][0], gv[outs[c]][1], gv[outs[c]][2]);
          const V3 outward = cout / float(no) - cin / float(ni);
          auto X = [&](int a, int b) { return crossing(gv[a], fv[a], gv[b], fv[b]); };
          auto emit = [&](V3 a, V3 b, V3 c) {
            V3 nrm = (b - a) % (c - a);
            if (!((nrm ^ nrm) > 0)) return;  // degenerate (a crossing at a lattice point)
            if ((nrm ^ outward) < 0) std::swap(b, c);
            src->tris.push_back({a, b, c});
          };
          if (ni == 1 || no == 1) {
            int lone = ni == 1 ? ins[0] : outs[0];
            int o[3], m = 0;
            for (int c = 0; c < 4; ++c)
              if (c != lone) o[m++] = c;
            emit(X(lone, o[0]), X(lone, o[1]), X(lone, o[2]));
          } else {
            int a = ins[0], b = ins[1], c = outs[0], d = outs[1];
            V3 ac = X(a, c), ad = X(a, d), bd = X(b, d), bc = X(b, c);
            emit(ac, ad, bd);
            emit(ac, bd, bc);
          }
        }
      }
  if (src->tris.empty()) return;
  auto g = std::make_unique<ItemGroup>(src, 0, src->tris.size());
  g->object = object;
  g->key = key;
  out.push_back(std::move(g));
}

}  // namespace

float blobby_cell_size(const Camera& cam, const BlobbyField& field, const PrimitiveInfo& info) {
  Box3 b = transform_box(field.bound(), info.to_camera);
  if (b.isEmpty()) return 0;
  float z = 1;
  if (cam.perspective()) z = std::max({b.min.z, cam.near_clip(), 1e-3f * std::max(1e-6f, b.max.z)});
  float ppu = cam.pixels_per_unit(z);
  if (!(ppu > 0) || !std::isfinite(ppu)) return 0;
  float rate = info.attrs ? std::max(info.attrs->shading_rate, 1e-4f) : 1.0f;
  return kBlobbyCellPixels * std::sqrt(rate) / ppu / length_scale(info.to_camera);
}

bool build_blobby(std::shared_ptr<const BlobbyField> field,
                  const std::shared_ptr<const PrimitiveInfo>& info, int nleaf, float cell,
                  uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                  std::string* error, std::vector<std::shared_ptr<const BlobbyField>> later) {
  using SC = ribparse::StorageClass;
  for (const PrimvarSource& v : info->vars) {
    if (v.cls == SC::Constant || v.cls == SC::Uniform || v.type == VarType::String) continue;
    size_t need = size_t(std::max(0, nleaf)) * size_t(v.components);
    if (v.values.size() < need) {
      if (error) *error = "\"" + v.name + "\" needs " + std::to_string(nleaf) + " values (one per leaf)";
      return false;
    }
  }
  auto sh = std::make_shared<BlobbyShared>();
  sh->field = field;
  sh->later = std::move(later);
  sh->info = info;
  sh->camera_to_object = info->to_camera.inverse();
  Box3 b = field->bound();
  V3 ext = b.max - b.min;
  float big = std::max({ext.x, ext.y, ext.z});
  if (!(big > 0) || !std::isfinite(big)) {
    if (error) *error = "the field's bound is empty";
    return false;
  }
  b.min -= V3(big * 1e-3f), b.max += V3(big * 1e-3f);
  ext = b.max - b.min;
  // Cells small enough for the smallest blob's shape (a quarter of its support radius) and for
  // the shading rate, at most kMaxCells a side.
  float c = std::min(cell > 0 ? cell : big, field->smallest_leaf() * 0.5f);
  c = std::max(c, 1e-6f * big);
  for (int a = 0; a < 3; ++a) {
    float e = a == 0 ? ext.x : a == 1 ? ext.y : ext.z;
    sh->dims[a] = std::clamp(int(std::ceil(e / c)), 1, kMaxCells);
  }
  sh->origin = b.min;
  sh->cell = V3(ext.x / float(sh->dims[0]), ext.y / float(sh->dims[1]), ext.z / float(sh->dims[2]));
  sh->pad = 0.5f * std::max({sh->cell.x, sh->cell.y, sh->cell.z});
  auto root = std::make_unique<BlobbyRegion>(sh, std::array<int, 3>{0, 0, 0},
                                             std::array<int, 3>{sh->dims[0], sh->dims[1], sh->dims[2]});
  if (!BlobbyRegion::may_cross(*field, root->box())) return true;  // nothing reaches the level
  root->object = object;
  root->key.root = seq++;
  out.push_back(std::move(root));
  return true;
}

}  // namespace dice::detail
