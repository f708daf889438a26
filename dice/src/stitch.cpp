// Stitching T-junctions between pieces of one root split to different depths.
//
// Every piece of a root is a dyadic sub-rectangle of the root's [0,1]², reached by `depth` binary
// splits, and the renderer's decision for any piece (cull, split, dice at a size) depends on the
// piece alone (SplitOracle). So a piece about to dice can rebuild the split tree from its root
// (origin key = its key without the bits of its own splits) and find the leaves that will be
// diced across each of its sides. Along a side, a neighbour's interval and this piece's either
// coincide or one contains the other 2^d times. On their overlap O (the finer interval) both
// present s = max(1, min(r_fine, r_coarse >> d)) segments, where r is each side's own (natural)
// rate: the same number computed from either side. The coarse piece raises its grid so that O
// holds at least s of its segments, so both grids have every vertex of that polyline (O's end
// points included: no vertex of one lies inside a segment of the other), and each snaps its
// extra vertices onto it (Grid::snap_edges with spans). Shared vertices are evaluated at the
// same dyadic parameters, so they are bitwise equal, and after displacement (the renderer
// re-snaps) they still are.
#include <cmath>

#include "surface.h"

namespace dice::detail {

namespace {

// k for w = 2^-k (w in (0, 1]); -1 when w is not a power of two.
int halvings(float w) {
  int e = 0;
  const float m = std::frexp(w, &e);
  if (m != 0.5f || e > 1) return -1;
  return 1 - e;
}

// d for ratio = 2^d (ratio >= 1); -1 otherwise.
int doublings(float ratio) {
  int e = 0;
  const float m = std::frexp(ratio, &e);
  if (m != 0.5f || e < 1) return -1;
  return e - 1;
}

struct Leaf {
  float a0, a1;  // its interval along the shared line
  int rate;      // segments its facing side presents by itself
};

constexpr int kMaxVisits = 512;  // split-tree nodes one plan may rebuild
constexpr int kMaxSegments = 4096;  // a grid side raised beyond this is not stitched

}  // namespace

bool SurfacePiece::plan_stitch(const DiceSettings& s, const DiceEstimate& e, int& nu, int& nv,
                               std::vector<Grid::EdgeSpan> spans[4]) const {
  if (!s.oracle) return false;
  const int hu = halvings(u1_ - u0_), hv = halvings(v1_ - v0_);
  if (hu < 0 || hv < 0 || hu + hv == 0 || hu + hv > key.depth()) return false;
  // The root's first piece, as the renderer met it.
  SurfacePiece origin(root_, 0.0f, 1.0f, 0.0f, 1.0f);
  origin.object = object;
  origin.key = {key.root, key.path >> (hu + hv)};

  // Leaves across each side: side 0 (v = v0) and 2 (v = v1) along u, 1 (u = u1) and 3 (u = u0)
  // along v.
  std::vector<Leaf> across[4];
  int visits = 0;
  bool overflow = false;
  auto overlaps_u = [&](const SurfacePiece& p) { return p.u0_ < u1_ && p.u1_ > u0_; };
  auto overlaps_v = [&](const SurfacePiece& p) { return p.v0_ < v1_ && p.v1_ > v0_; };
  auto relevant = [&](const SurfacePiece& p) {
    return (overlaps_u(p) && ((p.v0_ < v0_ && p.v1_ >= v0_) || (p.v1_ > v1_ && p.v0_ <= v1_))) ||
           (overlaps_v(p) && ((p.u0_ < u0_ && p.u1_ >= u0_) || (p.u1_ > u1_ && p.u0_ <= u1_)));
  };
  auto visit = [&](auto& self, const SurfacePiece& p) -> void {
    if (overflow || !relevant(p)) return;
    if (++visits > kMaxVisits) {
      overflow = true;
      return;
    }
    DiceEstimate pe;
    const SplitOracle::Decision d = s.oracle->decide(p, pe);
    if (d == SplitOracle::Decision::Cull) return;
    if (d == SplitOracle::Decision::Split) {
      std::vector<PrimitivePtr> mine;
      p.split(pe, mine);
      for (const PrimitivePtr& c : mine)
        if (const auto* sp = dynamic_cast<const SurfacePiece*>(c.get())) self(self, *sp);
      return;
    }
    if (overlaps_u(p) && p.v1_ == v0_) across[0].push_back({p.u0_, p.u1_, p.natural_rate(s, pe, 2)});
    if (overlaps_u(p) && p.v0_ == v1_) across[2].push_back({p.u0_, p.u1_, p.natural_rate(s, pe, 0)});
    if (overlaps_v(p) && p.u0_ == u1_) across[1].push_back({p.v0_, p.v1_, p.natural_rate(s, pe, 3)});
    if (overlaps_v(p) && p.u1_ == u0_) across[3].push_back({p.v0_, p.v1_, p.natural_rate(s, pe, 1)});
  };
  visit(visit, origin);
  if (overflow) return false;

  // The agreed segment count on each overlap, and the grid each side needs.
  struct Overlap {
    int index, parts;  // O is part `index` of `parts` equal parts of this side
    int segments;
  };
  std::vector<Overlap> plan[4];
  int need_u = nu - 1, need_v = nv - 1;
  bool any = false;
  for (int k = 0; k < 4; ++k) {
    if (across[k].empty()) continue;
    const bool along_u = k == 0 || k == 2;
    const float a0 = along_u ? u0_ : v0_, a1 = along_u ? u1_ : v1_;
    const int mine = natural_rate(s, e, k);
    for (const Leaf& l : across[k]) {
      Overlap o{0, 1, 0};
      if (l.a1 - l.a0 >= a1 - a0) {  // the neighbour is as coarse or coarser
        const int d = doublings((l.a1 - l.a0) / (a1 - a0));
        if (d < 0 || d > 30) return false;
        o.segments = std::max(1, std::min(mine, l.rate >> d));
      } else {  // finer: O is one of 2^d parts of this side
        const int d = doublings((a1 - a0) / (l.a1 - l.a0));
        if (d < 0 || d > 30) return false;
        const float at = (l.a0 - a0) / (l.a1 - l.a0);
        if (at != std::floor(at) || at < 0 || at >= float(1 << d)) return false;
        o.index = int(at), o.parts = 1 << d;
        o.segments = std::max(1, std::min(l.rate, mine >> d));
        const int64_t need = int64_t(o.segments) << d;
        if (need > kMaxSegments) return false;
        (along_u ? need_u : need_v) = std::max(along_u ? need_u : need_v, int(need));
      }
      plan[k].push_back(o);
      any = true;
    }
  }
  if (!any) return false;
  nu = need_u + 1, nv = need_v + 1;
  for (int k = 0; k < 4; ++k) {
    const int n = (k == 0 || k == 2) ? nu - 1 : nv - 1;
    for (const Overlap& o : plan[k]) {
      const int count = n / o.parts;
      spans[k].push_back({o.index * count, count, o.segments});
    }
  }
  return true;
}

}  // namespace dice::detail
