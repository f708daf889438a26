// Patches: bilinear corners, bicubic bases (bezier end points, b-spline and catmull-rom
// formulas, power, hermite), patch meshes (counts, periodic wrap, u/v over the whole mesh) and
// vertex primitive variables following the surface's basis.
#include <gtest/gtest.h>

#include <cmath>

#include "ribparse/ri_target.h"
#include "test_util.h"

using namespace dice;

namespace {
std::array<float, 16> basis(const char* name) {
  ribparse::Basis b;
  EXPECT_TRUE(ribparse::standard_basis(name, &b));
  std::array<float, 16> out;
  std::copy(b.m.begin(), b.m.end(), out.begin());
  return out;
}

// 16 points on the plane z = f(i, j), i along u.
std::array<V3, 16> grid_points(float (*f)(int, int)) {
  std::array<V3, 16> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p[size_t(j * 4 + i)] = V3(float(i), float(j), f(i, j));
  return p;
}

V3 eval(const detail::Surface& s, float u, float v) {
  Grid g;
  g.P.resize(1), g.dPdu.resize(1), g.dPdv.resize(1);
  s.eval_row(&u, 1, v, g, 0);
  return g.P.get(0);
}
}  // namespace

TEST(DicePatch, BilinearCornersAndOrder) {
  auto s = detail::make_bilinear({V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0), V3(1, 1, 1)});
  EXPECT_EQ(eval(*s, 0, 0), V3(0, 0, 0));
  EXPECT_EQ(eval(*s, 1, 0), V3(1, 0, 0));
  EXPECT_EQ(eval(*s, 0, 1), V3(0, 1, 0));
  EXPECT_EQ(eval(*s, 1, 1), V3(1, 1, 1));
  EXPECT_NEAR(eval(*s, 0.5f, 0.5f).z, 0.25f, 1e-6f);
}

TEST(DicePatch, BezierInterpolatesCorners) {
  auto p = grid_points([](int i, int j) { return float(i * j); });
  auto b = basis("bezier");
  auto s = detail::make_bicubic(p, b, b);
  EXPECT_NEAR((eval(*s, 0, 0) - p[0]).length(), 0, 1e-5f);
  EXPECT_NEAR((eval(*s, 1, 0) - p[3]).length(), 0, 1e-5f);
  EXPECT_NEAR((eval(*s, 0, 1) - p[12]).length(), 0, 1e-5f);
  EXPECT_NEAR((eval(*s, 1, 1) - p[15]).length(), 0, 1e-5f);
}

TEST(DicePatch, BSplineAndCatmullRomFormulas) {
  // Along u only (z depends on i): check the 1-D curve formulas at t = 0 and t = 0.5.
  auto p = grid_points([](int i, int) { return float(i * i); });  // z = 0 1 4 9
  auto bs = basis("b-spline"), cr = basis("catmull-rom"), bz = basis("bezier");
  auto sb = detail::make_bicubic(p, bs, bz);
  // Uniform B-spline at t=0: (P0 + 4 P1 + P2) / 6.
  EXPECT_NEAR(eval(*sb, 0, 0).z, (0 + 4 * 1 + 4) / 6.0f, 1e-5f);
  auto sc = detail::make_bicubic(p, cr, bz);
  // Catmull-Rom passes through P1 at t=0 and P2 at t=1.
  EXPECT_NEAR(eval(*sc, 0, 0).z, 1.0f, 1e-5f);
  EXPECT_NEAR(eval(*sc, 1, 0).z, 4.0f, 1e-5f);
  EXPECT_NEAR(eval(*sc, 0, 0).x, 1.0f, 1e-5f);
}

TEST(DicePatch, PowerAndHermiteBases) {
  // Power basis: the geometry holds the coefficients of t³ t² t 1.
  std::array<V3, 16> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p[size_t(j * 4 + i)] = V3(0, 0, 0);
  // z(u, v) = u² (coefficient row for v: only the constant term j = 3).
  p[size_t(3 * 4 + 1)] = V3(0, 0, 1);
  auto pw = basis("power");
  auto s = detail::make_bicubic(p, pw, pw);
  EXPECT_NEAR(eval(*s, 0.5f, 0.3f).z, 0.25f, 1e-6f);
  // Hermite geometry (P0, T0, P1, T1) along u.
  std::array<V3, 16> h;
  for (int j = 0; j < 4; ++j) {
    h[size_t(j * 4 + 0)] = V3(0, 0, 0);
    h[size_t(j * 4 + 1)] = V3(1, 0, 0);
    h[size_t(j * 4 + 2)] = V3(1, 0, 0);
    h[size_t(j * 4 + 3)] = V3(1, 0, 0);
  }
  auto he = basis("hermite");
  auto sh = detail::make_bicubic(h, he, basis("bezier"));
  EXPECT_NEAR(eval(*sh, 0.5f, 0).x, 0.5f, 1e-5f);  // a straight line with unit tangents
  EXPECT_NEAR(eval(*sh, 1, 0).x, 1.0f, 1e-5f);
}

TEST(DicePatch, BicubicBoundContainsSubPatch) {
  auto p = grid_points([](int i, int j) { return float((i * 7 + j * 3) % 5) - 2.0f; });
  auto bs = basis("catmull-rom");
  auto s = detail::make_bicubic(p, bs, bs);
  Box3 b = s->bound(0.25f, 0.5f, 0.5f, 1.0f);
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i)
      EXPECT_TRUE(b.intersects(eval(*s, 0.25f + 0.025f * float(i), 0.5f + 0.05f * float(j))));
}

TEST(DicePatch, MeshCountsWrapAndGlobalParameters) {
  auto attrs = std::make_shared<Attributes>();
  attrs->ubasis = attrs->vbasis = basis("b-spline");
  attrs->ustep = attrs->vstep = 1;
  std::vector<V3> P;
  int nu = 6, nv = 5;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) P.push_back(V3(float(i), float(j), 0));
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err;
  ASSERT_TRUE(detail::build_patch_mesh(true, nu, true, nv, false, P, test::info(M44(), attrs), 0,
                                       seq, out, &err))
      << err;
  // u periodic: nu / ustep = 6 patches; v nonperiodic: (5 - 4) / 1 + 1 = 2.
  EXPECT_EQ(out.size(), 12u);
  Grid last = test::dice_at(*out.back(), 3, 3);
  EXPECT_FLOAT_EQ(last.u.back(), 1.0f);
  EXPECT_FLOAT_EQ(last.v.back(), 1.0f);
  EXPECT_NEAR(last.u.front(), 5.0f / 6.0f, 1e-6f);
  // Bilinear nonperiodic: (nu-1)(nv-1).
  out.clear();
  ASSERT_TRUE(detail::build_patch_mesh(false, nu, false, nv, false, P, test::info(), 0, seq, out,
                                       &err));
  EXPECT_EQ(out.size(), 20u);
  EXPECT_FALSE(detail::build_patch_mesh(false, nu, false, nv, false, std::vector<V3>(3), test::info(),
                                        0, seq, out, &err));
}

TEST(DicePatch, VertexVariableFollowsBasisAndVaryingIsBilinear) {
  auto attrs = std::make_shared<Attributes>();
  attrs->ubasis = attrs->vbasis = basis("b-spline");
  attrs->ustep = attrs->vstep = 1;
  std::vector<V3> P;
  std::vector<float> zs;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      float z = float((i * 5 + j * 3) % 4);
      P.push_back(V3(float(i), float(j), z));
      zs.push_back(z);
    }
  ribparse::ParamList params;
  {
    auto& vx = params.add();
    vx.name = "px";
    vx.storage = ribparse::StorageClass::Vertex;
    vx.type = ribparse::ParamType::Float;
    vx.floats = zs;
  }
  {
    auto& vy = params.add();
    vy.name = "corner";
    vy.storage = ribparse::StorageClass::Varying;
    vy.type = ribparse::ParamType::Float;
    vy.floats = {0, 1, 2, 3};
  }
  auto inf = detail::make_info(params, M44(), attrs);
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err;
  ASSERT_TRUE(detail::build_patch_mesh(true, 4, false, 4, false, P, inf, 0, seq, out, &err));
  Grid g = test::dice_at(*out[0], 5, 5);
  const GridVar* px = g.find_var("px");
  const GridVar* corner = g.find_var("corner");
  ASSERT_TRUE(px && corner);
  for (size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(px->data[i], g.P.z[i], 1e-4f);
    float expect = g.u[i] * (1 - g.v[i]) * 1 + (1 - g.u[i]) * g.v[i] * 2 + g.u[i] * g.v[i] * 3;
    EXPECT_NEAR(corner->data[i], expect, 1e-5f);
  }
}
