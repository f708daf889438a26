// Polygons (Polygon, GeneralPolygon, PointsPolygons, PointsGeneralPolygons) become bilinear
// pieces: a convex quadrilateral is one bilinear patch; anything else is triangulated (holes
// are first bridged into the outer loop, then ears are clipped in the polygon's plane) and each
// triangle is cut into three quads at its edge midpoints and centroid, so no piece is
// degenerate. Primitive variables follow as weighted corners (exact for linear interpolation).
#include <algorithm>
#include <cmath>

#include "surface.h"

namespace dice::detail {
namespace {

struct LoopVertex {
  int vertex;  // index into P / varying / vertex data
  int fv;      // face-vertex index (facevarying data)
  V2 p;        // projected position
};

float cross2(const V2& a, const V2& b) { return a.x * b.y - a.y * b.x; }
float signed_area(const std::vector<LoopVertex>& l) {
  float a = 0;
  for (size_t i = 0; i < l.size(); ++i) a += cross2(l[i].p, l[(i + 1) % l.size()].p);
  return 0.5f * a;
}
bool segments_cross(const V2& a, const V2& b, const V2& c, const V2& d) {
  float d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  float d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
bool point_in_triangle(const V2& p, const V2& a, const V2& b, const V2& c) {
  float d1 = cross2(b - a, p - a), d2 = cross2(c - b, p - b), d3 = cross2(a - c, p - c);
  return d1 >= 0 && d2 >= 0 && d3 >= 0;
}

// Merges each hole into the outer loop through a visible bridge (outer CCW, holes CW).
void bridge_holes(std::vector<LoopVertex>& outer, std::vector<std::vector<LoopVertex>>& holes) {
  std::sort(holes.begin(), holes.end(), [](const auto& a, const auto& b) {
    auto mx = [](const std::vector<LoopVertex>& l) {
      float m = -1e30f;
      for (auto& v : l) m = std::max(m, v.p.x);
      return m;
    };
    return mx(a) > mx(b);
  });
  for (size_t h = 0; h < holes.size(); ++h) {
    auto& hole = holes[h];
    if (hole.empty()) continue;
    size_t hm = 0;
    for (size_t i = 1; i < hole.size(); ++i)
      if (hole[i].p.x > hole[hm].p.x) hm = i;
    V2 m = hole[hm].p;
    // The closest outer vertex whose bridge crosses no edge of the outer loop or any hole.
    size_t best = outer.size();
    float bestd = 1e30f;
    for (size_t i = 0; i < outer.size(); ++i) {
      float d = (outer[i].p - m).length2();
      if (d >= bestd) continue;
      bool ok = true;
      for (size_t e = 0; e < outer.size() && ok; ++e)
        ok = !segments_cross(m, outer[i].p, outer[e].p, outer[(e + 1) % outer.size()].p);
      for (size_t o = h; o < holes.size() && ok; ++o)
        for (size_t e = 0; e < holes[o].size() && ok; ++e)
          ok = !segments_cross(m, outer[i].p, holes[o][e].p, holes[o][(e + 1) % holes[o].size()].p);
      if (ok) best = i, bestd = d;
    }
    if (best == outer.size()) continue;  // no visible vertex: drop the hole
    std::vector<LoopVertex> merged(outer.begin(), outer.begin() + long(best) + 1);
    for (size_t k = 0; k <= hole.size(); ++k) merged.push_back(hole[(hm + k) % hole.size()]);
    merged.push_back(outer[best]);
    merged.insert(merged.end(), outer.begin() + long(best) + 1, outer.end());
    outer.swap(merged);
  }
}

// Ear clipping of a CCW loop; appends index triples into `tris`.
void ear_clip(const std::vector<LoopVertex>& loop, std::vector<std::array<size_t, 3>>& tris) {
  std::vector<size_t> idx(loop.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  size_t guard = 0;
  while (idx.size() > 3 && guard < loop.size() * loop.size() + 10) {
    ++guard;
    bool clipped = false;
    for (size_t i = 0; i < idx.size(); ++i) {
      size_t ia = idx[(i + idx.size() - 1) % idx.size()], ib = idx[i], ic = idx[(i + 1) % idx.size()];
      V2 a = loop[ia].p, b = loop[ib].p, c = loop[ic].p;
      if (cross2(b - a, c - b) <= 0) continue;  // reflex or flat
      bool inside = false;
      for (size_t j : idx) {
        if (j == ia || j == ib || j == ic) continue;
        const V2& p = loop[j].p;
        if ((p - a).length2() == 0 || (p - b).length2() == 0 || (p - c).length2() == 0) continue;
        if (point_in_triangle(p, a, b, c)) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.push_back({ia, ib, ic});
      idx.erase(idx.begin() + long(i));
      clipped = true;
      break;
    }
    if (!clipped) {
      // Self-intersecting or degenerate remainder: fan it so nothing is lost.
      for (size_t i = 1; i + 1 < idx.size(); ++i) tris.push_back({idx[0], idx[i], idx[i + 1]});
      return;
    }
  }
  if (idx.size() == 3) tris.push_back({idx[0], idx[1], idx[2]});
}

Corner make_corner(std::initializer_list<std::pair<int, float>> items) {
  Corner c;
  c.n = 0;
  for (auto& [i, w] : items) c.idx[c.n] = i, c.w[c.n] = w, ++c.n;
  return c;
}

}  // namespace

bool build_polygons(const std::vector<int>& nloops, const std::vector<int>& nverts,
                    const std::vector<int>& verts, const std::vector<V3>& P,
                    const std::shared_ptr<const PrimitiveInfo>& info, uint32_t object,
                    uint64_t& seq, std::vector<PrimitivePtr>& out, std::string* error) {
  size_t loop_at = 0, vert_at = 0;
  for (size_t poly = 0; poly < nloops.size(); ++poly) {
    std::vector<std::vector<LoopVertex>> loops;
    for (int l = 0; l < nloops[poly]; ++l) {
      if (loop_at >= nverts.size()) {
        if (error) *error = "nloops and nvertices disagree";
        return false;
      }
      int n = nverts[loop_at++];
      std::vector<LoopVertex> loop;
      for (int k = 0; k < n; ++k) {
        if (vert_at >= verts.size() || verts[vert_at] < 0 || size_t(verts[vert_at]) >= P.size()) {
          if (error) *error = "vertex index out of range";
          return false;
        }
        loop.push_back({verts[vert_at], int(vert_at), V2(0, 0)});
        ++vert_at;
      }
      // Drop consecutive duplicates.
      std::vector<LoopVertex> clean;
      for (auto& v : loop)
        if (clean.empty() || P[size_t(clean.back().vertex)] != P[size_t(v.vertex)]) clean.push_back(v);
      while (clean.size() > 1 && P[size_t(clean.front().vertex)] == P[size_t(clean.back().vertex)])
        clean.pop_back();
      loops.push_back(std::move(clean));
    }
    if (loops.empty() || loops[0].size() < 3) continue;
    // Plane of the outer loop (Newell), projected along its dominant axis.
    V3 nrm(0);
    const auto& o = loops[0];
    for (size_t i = 0; i < o.size(); ++i) {
      V3 a = P[size_t(o[i].vertex)], b = P[size_t(o[(i + 1) % o.size()].vertex)];
      nrm += V3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    int ax = std::fabs(nrm.x) > std::fabs(nrm.y) ? (std::fabs(nrm.x) > std::fabs(nrm.z) ? 0 : 2)
                                                 : (std::fabs(nrm.y) > std::fabs(nrm.z) ? 1 : 2);
    int i0 = (ax + 1) % 3, i1 = (ax + 2) % 3;
    for (auto& loop : loops)
      for (auto& v : loop) v.p = V2(P[size_t(v.vertex)][i0], P[size_t(v.vertex)][i1]);
    bool flipped = false;
    if (signed_area(loops[0]) < 0) {
      flipped = true;  // work on a CCW outer loop; triangles are reversed back below
      for (auto& loop : loops) std::reverse(loop.begin(), loop.end());
    }
    std::vector<std::vector<LoopVertex>> holes;
    for (size_t l = 1; l < loops.size(); ++l) {
      if (loops[l].size() < 3) continue;
      if (signed_area(loops[l]) > 0) std::reverse(loops[l].begin(), loops[l].end());
      holes.push_back(loops[l]);
    }
    std::vector<LoopVertex> outer = loops[0];

    auto add_piece = [&](const std::array<V3, 4>& cp, const std::array<Corner, 4>& vc,
                         const std::array<Corner, 4>& fc) {
      auto root = std::make_shared<SurfaceRoot>();
      root->info = info;
      root->binding.uniform_index = int(poly);
      root->binding.varying = vc;
      root->binding.vertex4 = vc;
      root->binding.facevarying = fc;
      root->surface = make_bilinear(cp);
      auto piece = std::make_unique<SurfacePiece>(std::move(root), 0.0f, 1.0f, 0.0f, 1.0f);
      piece->object = object;
      piece->key.root = seq++;
      out.push_back(std::move(piece));
    };

    // A convex quadrilateral without holes is one bilinear patch: polygon order v0 v1 v2 v3
    // is patch (0,0) (0,1) (1,1) (1,0).
    if (holes.empty() && outer.size() == 4) {
      bool convex = true;
      for (size_t i = 0; i < 4; ++i)
        convex &= cross2(outer[(i + 1) % 4].p - outer[i].p, outer[(i + 2) % 4].p - outer[(i + 1) % 4].p) > 0;
      if (convex) {
        std::vector<LoopVertex> q = outer;
        if (flipped) std::reverse(q.begin(), q.end());  // back to the order given
        int order[4] = {0, 3, 1, 2};                      // patch corner -> polygon vertex
        std::array<V3, 4> cp;
        std::array<Corner, 4> vc, fc;
        for (int c = 0; c < 4; ++c) {
          const LoopVertex& lv = q[size_t(order[c])];
          cp[size_t(c)] = P[size_t(lv.vertex)];
          vc[size_t(c)] = make_corner({{lv.vertex, 1.0f}});
          fc[size_t(c)] = make_corner({{lv.fv, 1.0f}});
        }
        add_piece(cp, vc, fc);
        continue;
      }
    }
    bridge_holes(outer, holes);
    std::vector<std::array<size_t, 3>> tris;
    ear_clip(outer, tris);
    for (auto t : tris) {
      if (flipped) std::swap(t[1], t[2]);
      const LoopVertex &A = outer[t[0]], &B = outer[t[1]], &C = outer[t[2]];
      V3 a = P[size_t(A.vertex)], b = P[size_t(B.vertex)], c = P[size_t(C.vertex)];
      if (((b - a).cross(c - a)).length2() == 0) continue;
      V3 g = (a + b + c) / 3.0f;
      float third = 1.0f / 3.0f;
      // Polygon triangle (a, b, c) in RIB order: quad corners (0,0)=x, (1,0)=mid(x,prev),
      // (0,1)=mid(x,next), (1,1)=centroid keeps the polygon's orientation.
      const LoopVertex* L[3] = {&A, &B, &C};
      V3 p[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        int nx = (k + 1) % 3, pv = (k + 2) % 3;
        std::array<V3, 4> cp = {p[k], (p[k] + p[pv]) * 0.5f, (p[k] + p[nx]) * 0.5f, g};
        auto corners = [&](bool fv) {
          auto id = [&](int m) { return fv ? L[m]->fv : L[m]->vertex; };
          return std::array<Corner, 4>{
              make_corner({{id(k), 1.0f}}), make_corner({{id(k), 0.5f}, {id(pv), 0.5f}}),
              make_corner({{id(k), 0.5f}, {id(nx), 0.5f}}),
              make_corner({{id(0), third}, {id(1), third}, {id(2), third}})};
        };
        add_piece(cp, corners(false), corners(true));
      }
    }
  }
  return true;
}

}  // namespace dice::detail
