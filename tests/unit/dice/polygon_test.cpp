// Polygons: convex quads become one bilinear piece, other polygons are triangulated into
// quads; the diced area equals the polygon's, holes are cut out, orientation and primitive
// variables follow the vertices.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace dice;

namespace {
std::vector<PrimitivePtr> polys(const std::vector<int>& nloops, const std::vector<int>& nverts,
                                const std::vector<int>& verts, const std::vector<V3>& P,
                                std::shared_ptr<detail::PrimitiveInfo> inf = nullptr) {
  if (!inf) inf = test::info();
  inf->polygon = true;
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err;
  EXPECT_TRUE(detail::build_polygons(nloops, nverts, verts, P, inf, 0, seq, out, &err)) << err;
  return out;
}

// Sum of micropolygon areas (two triangles per quad) of the diced pieces.
double diced_area(const std::vector<PrimitivePtr>& pieces, V3* normal_sum = nullptr) {
  double area = 0;
  for (const auto& p : pieces) {
    Grid g = test::dice_at(*p, 5, 5);
    for (int j = 0; j + 1 < g.nv; ++j)
      for (int i = 0; i + 1 < g.nu; ++i) {
        V3 a = g.P.get(g.index(i, j)), b = g.P.get(g.index(i + 1, j));
        V3 c = g.P.get(g.index(i + 1, j + 1)), d = g.P.get(g.index(i, j + 1));
        area += 0.5 * ((b - a).cross(c - a)).length() + 0.5 * ((c - a).cross(d - a)).length();
      }
    if (normal_sum)
      for (size_t i = 0; i < g.size(); ++i) *normal_sum += g.Ng.get(i);
  }
  return area;
}
}  // namespace

TEST(DicePolygon, ConvexQuadIsOnePiece) {
  std::vector<V3> P = {V3(0, 0, 0), V3(0, 1, 0), V3(1, 1, 0), V3(1, 0, 0)};
  auto out = polys({1}, {4}, {0, 1, 2, 3}, P);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(diced_area(out), 1.0, 1e-5);
}

TEST(DicePolygon, TriangleBecomesThreeQuadsWithItsArea) {
  std::vector<V3> P = {V3(0, 0, 0), V3(2, 0, 0), V3(0, 2, 0)};
  auto out = polys({1}, {3}, {0, 1, 2}, P);
  EXPECT_EQ(out.size(), 3u);
  EXPECT_NEAR(diced_area(out), 2.0, 1e-5);
}

TEST(DicePolygon, ConcavePolygonArea) {
  // An L shape: 3×3 square minus its 2×2 top-right corner.
  std::vector<V3> P = {V3(0, 0, 0), V3(3, 0, 0), V3(3, 1, 0), V3(1, 1, 0),
                       V3(1, 3, 0), V3(0, 3, 0)};
  auto out = polys({1}, {6}, {0, 1, 2, 3, 4, 5}, P);
  EXPECT_NEAR(diced_area(out), 5.0, 1e-4);
}

TEST(DicePolygon, GeneralPolygonHoleIsCutOut) {
  std::vector<V3> P = {V3(0, 0, 0), V3(4, 0, 0), V3(4, 4, 0), V3(0, 4, 0),
                       V3(1, 1, 0), V3(1, 3, 0), V3(3, 3, 0), V3(3, 1, 0)};
  auto out = polys({2}, {4, 4}, {0, 1, 2, 3, 4, 5, 6, 7}, P);
  EXPECT_NEAR(diced_area(out), 16.0 - 4.0, 1e-4);
}

TEST(DicePolygon, OrientationFollowsVertexOrder) {
  std::vector<V3> P = {V3(0, 0, 0), V3(0, 1, 0), V3(1, 1, 0), V3(1, 0, 0), V3(2, 0.5f, 0)};
  V3 n1(0), n2(0);
  diced_area(polys({1}, {4}, {0, 1, 2, 3}, P), &n1);
  diced_area(polys({1}, {4}, {3, 2, 1, 0}, P), &n2);
  EXPECT_GT(std::fabs(n1.z), 0.0f);
  EXPECT_LT(n1.z * n2.z, 0.0f);
  // The triangle path agrees with the quad path for the same winding.
  V3 n3(0);
  diced_area(polys({1}, {3}, {0, 1, 2}, P), &n3);
  EXPECT_GT(n1.z * n3.z, 0.0f);
}

TEST(DicePolygon, VaryingColourInterpolatesAtVertices) {
  std::vector<V3> P = {V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0)};
  ribparse::ParamList params;
  {
    auto& cs = params.add();
    cs.name = "Cs";
    cs.storage = ribparse::StorageClass::Varying;
    cs.type = ribparse::ParamType::Color;
    cs.components = 3;
    cs.floats = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  }
  auto inf = detail::make_info(params, M44(), std::make_shared<Attributes>());
  auto out = polys({1}, {3}, {0, 1, 2}, P, inf);
  for (const auto& p : out) {
    Grid g = test::dice_at(*p, 3, 3);
    for (size_t i = 0; i < g.size(); ++i) {
      // Linear interpolation: Cs = barycentric coordinates (1 - x - y, x, y).
      EXPECT_NEAR(g.Cs.x[i], 1 - g.P.x[i] - g.P.y[i], 1e-5f);
      EXPECT_NEAR(g.Cs.y[i], g.P.x[i], 1e-5f);
      EXPECT_NEAR(g.Cs.z[i], g.P.y[i], 1e-5f);
      EXPECT_FLOAT_EQ(g.s[i], g.P.x[i]);  // polygons: s, t default to object x, y
    }
  }
}

TEST(DicePolygon, BadIndicesAreErrors) {
  std::vector<V3> P = {V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0)};
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err;
  EXPECT_FALSE(detail::build_polygons({1}, {3}, {0, 1, 7}, P, test::info(), 0, seq, out, &err));
  EXPECT_FALSE(err.empty());
}
