// Split and dice decisions: grids match the shading rate, big pieces split in their longer
// direction with deterministic keys, and neighbouring grids meet without cracks.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace dice;

namespace {
Camera perspective_camera(int res = 200) {
  CameraOptions o;
  o.xres = o.yres = res;
  o.projection = ProjectionKind::Perspective;
  o.fov = 60;
  return Camera(o);
}

std::vector<PrimitivePtr> plane(const std::array<V3, 4>& corners) {
  auto root = std::make_shared<detail::SurfaceRoot>();
  root->info = test::info();
  root->surface = detail::make_bilinear(corners);
  for (int c = 0; c < 4; ++c) root->binding.varying[size_t(c)].idx[0] = c;
  std::vector<PrimitivePtr> out;
  out.push_back(std::make_unique<detail::SurfacePiece>(root, 0.0f, 1.0f, 0.0f, 1.0f));
  return out;
}

float max_raster_edge(const Grid& g, const Camera& cam) {
  float m = 0;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      V3 a = cam.to_raster(g.P.get(g.index(i, j)));
      if (i + 1 < g.nu) {
        V3 b = cam.to_raster(g.P.get(g.index(i + 1, j)));
        m = std::max(m, std::hypot(a.x - b.x, a.y - b.y));
      }
      if (j + 1 < g.nv) {
        V3 b = cam.to_raster(g.P.get(g.index(i, j + 1)));
        m = std::max(m, std::hypot(a.x - b.x, a.y - b.y));
      }
    }
  return m;
}

// Every point of `pts` lies on the polyline `line` (within eps).
void expect_on_polyline(const std::vector<V3>& pts, const std::vector<V3>& line, float eps) {
  for (const V3& p : pts) {
    float best = 1e30f;
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      V3 a = line[k], b = line[k + 1], d = b - a;
      float t = d.length2() > 0 ? std::clamp(((p - a) ^ d) / d.length2(), 0.0f, 1.0f) : 0.0f;
      best = std::min(best, (a + d * t - p).length());
    }
    EXPECT_LT(best, eps) << p;
  }
}

// Recursively splits until diceable; appends the leaf pieces.
void refine(PrimitivePtr p, const DiceSettings& s, std::vector<PrimitivePtr>& leaves,
            int depth = 0) {
  DiceEstimate e = p->estimate(s);
  if (e.diceable || depth > 20) {
    leaves.push_back(std::move(p));
    return;
  }
  std::vector<PrimitivePtr> kids;
  p->split(e, kids);
  for (auto& k : kids) refine(std::move(k), s, leaves, depth + 1);
}
}  // namespace

TEST(DiceSplit, GridsMatchShadingRate) {
  Camera cam = perspective_camera();
  M44 m;
  m.setTranslation(V3(0, 0, 20));
  detail::QuadricParams q;  // sphere radius 1 at distance 20
  auto prims = test::quadric(q, m);
  for (float rate : {1.0f, 4.0f, 16.0f}) {
    DiceSettings s;
    s.camera = &cam;
    s.shading_rate = rate;
    s.max_grid_size = 1 << 20;
    DiceEstimate e = prims[0]->estimate(s);
    ASSERT_TRUE(e.diceable);
    Grid g;
    ASSERT_TRUE(prims[0]->dice(s, e, g));
    EXPECT_LE(max_raster_edge(g, cam), 1.6f * std::sqrt(rate)) << rate;
    EXPECT_GT(max_raster_edge(g, cam), 0.3f * std::sqrt(rate)) << rate;
  }
}

TEST(DiceSplit, BigPiecesSplitAlongLongerDirection) {
  Camera cam = perspective_camera(400);
  // Wide and short: 8 units in x, 1 in y, at z = 5.
  auto p = plane({V3(-4, -0.5f, 5), V3(4, -0.5f, 5), V3(-4, 0.5f, 5), V3(4, 0.5f, 5)});
  p[0]->key.root = 7;
  DiceSettings s;
  s.camera = &cam;
  s.max_grid_size = 256;
  DiceEstimate e = p[0]->estimate(s);
  EXPECT_FALSE(e.diceable);
  EXPECT_TRUE(e.split_u);
  std::vector<PrimitivePtr> kids;
  p[0]->split(e, kids);
  ASSERT_EQ(kids.size(), 2u);
  EXPECT_EQ(kids[0]->key.root, 7u);
  EXPECT_EQ(kids[0]->key.depth(), 1);
  EXPECT_TRUE(kids[0]->key < kids[1]->key);
  auto* a = static_cast<const detail::SurfacePiece*>(kids[0].get());
  EXPECT_FLOAT_EQ(a->u1(), 0.5f);
  EXPECT_FLOAT_EQ(a->v1(), 1.0f);
}

TEST(DiceSplit, SiblingEdgesAreBitwiseIdentical) {
  Camera cam = perspective_camera();
  M44 m;
  m.setTranslation(V3(0, 0, 4));
  detail::QuadricParams q;
  auto prims = test::quadric(q, m);
  DiceEstimate half;
  half.split_u = true;
  std::vector<PrimitivePtr> kids;
  prims[0]->split(half, kids);
  Grid a = test::dice_at(*kids[0], 9, 9), b = test::dice_at(*kids[1], 9, 9);
  for (int j = 0; j < 9; ++j) {
    EXPECT_EQ(a.P.x[a.index(8, j)], b.P.x[b.index(0, j)]);
    EXPECT_EQ(a.P.y[a.index(8, j)], b.P.y[b.index(0, j)]);
    EXPECT_EQ(a.P.z[a.index(8, j)], b.P.z[b.index(0, j)]);
  }
}

TEST(DiceSplit, NeighbouringGridsMeetWithoutCracks) {
  // A ground plane receding from the camera: near pieces dice finely, far ones coarsely, so
  // neighbours along v have different grid sizes.
  Camera cam = perspective_camera(256);
  auto p = plane({V3(-2, -1, 1.2f), V3(2, -1, 1.2f), V3(-2, -1, 30), V3(2, -1, 30)});
  DiceSettings s;
  s.camera = &cam;
  s.max_grid_size = 64;
  std::vector<PrimitivePtr> leaves;
  refine(std::move(p[0]), s, leaves);
  ASSERT_GT(leaves.size(), 4u);
  struct Diced {
    const detail::SurfacePiece* piece;
    Grid grid;
  };
  std::vector<Diced> diced;
  for (auto& l : leaves) {
    Diced d{static_cast<const detail::SurfacePiece*>(l.get()), {}};
    DiceEstimate e = l->estimate(s);
    ASSERT_TRUE(l->dice(s, e, d.grid));
    diced.push_back(std::move(d));
  }
  int shared_edges = 0;
  bool different_sizes = false;
  for (auto& A : diced)
    for (auto& B : diced) {
      // B directly below A (A.v1 == B.v0) with overlapping u ranges.
      if (A.piece->v1() != B.piece->v0()) continue;
      float lo = std::max(A.piece->u0(), B.piece->u0()), hi = std::min(A.piece->u1(), B.piece->u1());
      if (!(hi > lo)) continue;
      std::vector<V3> ea, eb;
      for (int i = 0; i < A.grid.nu; ++i) {
        float u = A.grid.u[A.grid.index(i, A.grid.nv - 1)];
        if (u >= lo && u <= hi) ea.push_back(A.grid.P.get(A.grid.index(i, A.grid.nv - 1)));
      }
      for (int i = 0; i < B.grid.nu; ++i) {
        float u = B.grid.u[B.grid.index(i, 0)];
        if (u >= lo && u <= hi) eb.push_back(B.grid.P.get(B.grid.index(i, 0)));
      }
      different_sizes |= A.grid.nu != B.grid.nu;
      float eps = 1e-4f;
      if (eb.size() >= 2) expect_on_polyline(ea, eb, eps);
      if (ea.size() >= 2) expect_on_polyline(eb, ea, eps);
      ++shared_edges;
    }
  EXPECT_GT(shared_edges, 0);
  EXPECT_TRUE(different_sizes);
}
