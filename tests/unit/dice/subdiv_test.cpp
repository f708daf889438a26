// SubdivisionMesh: limit surface inside its bounds, no cracks between faces, n-gons split into
// sub-faces, tags (hole, interpolateboundary, crease), vertex and facevarying variables on the
// limit surface, and bad or degenerate input reported without crashing.
#include <gtest/gtest.h>

#include <cmath>

#include "subdiv.h"
#include "test_util.h"

using namespace dice;

namespace {

detail::SubdivInput cube() {
  detail::SubdivInput in;
  in.scheme = "catmull-clark";
  in.nverts = {4, 4, 4, 4, 4, 4};
  in.verts = {0, 1, 3, 2, 4, 6, 7, 5, 0, 4, 5, 1, 2, 3, 7, 6, 0, 2, 6, 4, 1, 5, 7, 3};
  in.P = {V3(-1, -1, -1), V3(1, -1, -1), V3(-1, 1, -1), V3(1, 1, -1),
          V3(-1, -1, 1),  V3(1, -1, 1),  V3(-1, 1, 1),  V3(1, 1, 1)};
  return in;
}

// Splits the mesh down to its surface pieces (one per face or sub-face).
std::vector<PrimitivePtr> leaves(const detail::SubdivInput& in,
                                 std::shared_ptr<detail::PrimitiveInfo> info = nullptr,
                                 std::string* warning = nullptr) {
  std::vector<PrimitivePtr> work;
  uint64_t seq = 0;
  std::string err, warn;
  if (!info) info = test::info();
  EXPECT_TRUE(detail::build_subdivision_mesh(in, info, 0, seq, work, &err, &warn)) << err;
  if (warning) *warning = warn;
  return test::leaves(std::move(work));
}

}  // namespace

TEST(DiceSubdiv, CubeLimitSurfaceInsideItsBounds) {
  auto pieces = leaves(cube());
  ASSERT_EQ(pieces.size(), 6u);
  for (const auto& p : pieces) {
    Box3 b = p->bound();
    Grid g = test::dice_at(*p, 9, 9);
    for (size_t i = 0; i < g.size(); ++i) {
      V3 q = g.P.get(i);
      EXPECT_TRUE(b.intersects(q));
      EXPECT_LT(q.length(), std::sqrt(3.0f));
      EXPECT_GT(q.length(), 0.5f);
      // The normal points outwards (as polygons orient a cube given in this order).
      EXPECT_GT(g.Ng.get(i) ^ q, 0.0f) << i;
    }
  }
}

TEST(DiceSubdiv, NeighbouringFacesMeetWithoutCracks) {
  auto pieces = leaves(cube());
  std::vector<Grid> grids;
  for (const auto& p : pieces) grids.push_back(test::dice_at(*p, 9, 9));
  // Every boundary point of every grid lies on some other grid's boundary.
  for (size_t a = 0; a < grids.size(); ++a) {
    const Grid& ga = grids[a];
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) {
        if (i != 0 && i != 8 && j != 0 && j != 8) continue;
        V3 q = ga.P.get(ga.index(i, j));
        float best = 1e30f;
        for (size_t b = 0; b < grids.size(); ++b) {
          if (b == a) continue;
          for (size_t k = 0; k < grids[b].size(); ++k)
            best = std::min(best, (grids[b].P.get(k) - q).length());
        }
        EXPECT_LT(best, 2e-5f) << "grid " << a << " point " << i << "," << j;
      }
  }
}

TEST(DiceSubdiv, PolygonsSplitIntoSubFaces) {
  detail::SubdivInput in;
  in.scheme = "catmull-clark";
  in.nverts = {5, 5, 4, 4, 4, 4, 4};
  in.verts = {4, 3, 2, 1, 0, 5, 6, 7, 8, 9, 0, 1, 6, 5, 1,
              2, 7, 6, 2, 3, 8, 7, 3, 4, 9, 8, 4, 0, 5, 9};
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 5; ++i) {
      float a = float(M_PI / 2 + 2 * M_PI * i / 5);
      in.P.push_back(V3(std::cos(a), std::sin(a), k ? 1.0f : -1.0f));
    }
  auto pieces = leaves(in);
  EXPECT_EQ(pieces.size(), 15u);  // 5 + 5 sub-faces of the pentagons, 5 quads
  for (const auto& p : pieces) {
    Grid g = test::dice_at(*p, 5, 5);
    for (size_t i = 0; i < g.size(); ++i) EXPECT_TRUE(std::isfinite(g.P.x[i]));
  }
}

TEST(DiceSubdiv, HoleRemovesAFace) {
  auto in = cube();
  in.tags = {"hole"};
  in.nargs = {1, 0};
  in.intargs = {0};
  EXPECT_EQ(leaves(in).size(), 5u);
}

TEST(DiceSubdiv, InterpolateBoundaryReachesTheCorners) {
  detail::SubdivInput in;
  in.scheme = "catmull-clark";
  in.nverts = {4};
  in.verts = {0, 1, 3, 2};
  in.P = {V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0), V3(1, 1, 0.5f)};
  // Without the tag a lone face has no limit surface.
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err, warn;
  ASSERT_TRUE(detail::build_subdivision_mesh(in, test::info(), 0, seq, out, &err, &warn));
  EXPECT_TRUE(out.empty());
  in.tags = {"interpolateboundary"};
  in.nargs = {0, 0};
  auto pieces = leaves(in);
  ASSERT_EQ(pieces.size(), 1u);
  Grid g = test::dice_at(*pieces[0], 3, 3);
  int corners = 0;
  for (size_t i = 0; i < g.size(); ++i)
    for (const V3& c : in.P) corners += (g.P.get(i) - c).length() < 1e-5f;
  EXPECT_EQ(corners, 4);
}

TEST(DiceSubdiv, InfinitelySharpCreaseIsACurveThroughItsEnds) {
  // Open 3×3 grid with interpolateboundary, crease along its middle row of vertices, raised.
  detail::SubdivInput in;
  in.scheme = "catmull-clark";
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      int a = j * 4 + i;
      in.nverts.push_back(4);
      in.verts.insert(in.verts.end(), {a, a + 1, a + 5, a + 4});
    }
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      in.P.push_back(V3(float(i), float(j), (j == 1 && (i == 1 || i == 2)) ? 1.0f : 0.0f));
  auto soft = leaves([&] {
    auto s = in;
    s.tags = {"interpolateboundary"};
    s.nargs = {0, 0};
    return s;
  }());
  in.tags = {"interpolateboundary", "crease"};
  in.nargs = {0, 0, 2, 1};
  in.intargs = {5, 6};
  in.floatargs = {10};
  auto sharp = leaves(in);
  auto max_z = [](const std::vector<PrimitivePtr>& ps) {
    float z = -1e30f;
    for (const auto& p : ps) {
      Grid g = test::dice_at(*p, 9, 9);
      for (size_t i = 0; i < g.size(); ++i) z = std::max(z, g.P.z[i]);
    }
    return z;
  };
  // The crease pulls the surface up towards the creased vertices.
  EXPECT_GT(max_z(sharp), max_z(soft) + 0.05f);
}

TEST(DiceSubdiv, VertexAndFaceVaryingVariables) {
  auto in = cube();
  ribparse::ParamList params;
  auto& px = params.add();
  px.name = "px";
  px.type = ribparse::ParamType::Float;
  px.storage = ribparse::StorageClass::Vertex;
  for (const V3& p : in.P) px.floats.push_back(p.x);
  auto& fv = params.add();
  fv.name = "fv";
  fv.type = ribparse::ParamType::Float;
  fv.storage = ribparse::StorageClass::FaceVarying;
  for (size_t k = 0; k < in.verts.size(); ++k) fv.floats.push_back(float(k / 4));  // face index
  auto info = detail::make_info(params, M44(), std::make_shared<Attributes>());
  auto pieces = leaves(in, info);
  ASSERT_EQ(pieces.size(), 6u);
  for (const auto& p : pieces) {
    Grid g = test::dice_at(*p, 5, 5);
    const GridVar* a = g.find_var("px");
    const GridVar* b = g.find_var("fv");
    ASSERT_TRUE(a && b);
    float face = b->data[0];
    for (size_t i = 0; i < g.size(); ++i) {
      EXPECT_NEAR(a->data[i], g.P.x[i], 1e-5f);  // vertex: through the limit surface
      EXPECT_NEAR(b->data[i], face, 1e-5f);      // facevarying: constant per face here
    }
  }
}

TEST(DiceSubdiv, BadAndDegenerateInputIsReported) {
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err, warn;
  auto in = cube();
  in.nverts[0] = 2, in.nverts[1] = 6;
  EXPECT_FALSE(detail::build_subdivision_mesh(in, test::info(), 0, seq, out, &err, &warn));
  EXPECT_NE(err.find("fewer than 3"), std::string::npos);
  in = cube();
  in.verts[3] = 99;
  EXPECT_FALSE(detail::build_subdivision_mesh(in, test::info(), 0, seq, out, &err, &warn));
  in = cube();
  in.scheme = "sqrt3";
  EXPECT_FALSE(detail::build_subdivision_mesh(in, test::info(), 0, seq, out, &err, &warn));
  EXPECT_TRUE(out.empty());
  // Non-manifold: three faces on one edge, and a face repeating a vertex: built, never crash.
  detail::SubdivInput nm;
  nm.scheme = "catmull-clark";
  nm.nverts = {4, 4, 4, 4};
  nm.verts = {0, 1, 2, 3, 0, 1, 4, 5, 0, 1, 6, 7, 2, 3, 3, 6};
  for (int i = 0; i < 8; ++i) nm.P.push_back(V3(float(i % 3), float(i / 3), float(i % 2)));
  nm.tags = {"interpolateboundary"};
  nm.nargs = {0, 0};
  auto pieces = leaves(nm, nullptr, &warn);
  EXPECT_NE(warn.find("repeat"), std::string::npos);
  for (const auto& p : pieces) {
    Grid g = test::dice_at(*p, 5, 5);
    EXPECT_EQ(g.size(), 25u);
  }
}
