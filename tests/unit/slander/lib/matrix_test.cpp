// Matrix helpers: SL post-concatenation semantics, inverse (and its singular fault), comp
// bounds, and the row-vector point/vector/normal transforms with homogeneous divide.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lib/matrix_ops.h"

namespace sl = slander::lib;
using Imath::M44f;
using Imath::V3f;

namespace {
void expect_near(const V3f& a, const V3f& b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}
constexpr float kPi = 3.14159265358979f;
}  // namespace

TEST(SlanderLibMatrix, TranslateRotateScalePostConcatenateLikeRi) {
  const M44f I;
  expect_near(sl::transform_point(sl::sl_translate(I, {1, 2, 3}), {1, 1, 1}), {2, 3, 4});
  // rotate takes radians; +90° about z takes x to y (right-hand rule).
  expect_near(sl::transform_point(sl::sl_rotate(I, kPi / 2, {0, 0, 1}), {1, 0, 0}), {0, 1, 0});
  expect_near(sl::transform_point(sl::sl_scale(I, {2, 3, 4}), {1, 1, 1}), {2, 3, 4});
  // Post-concatenation: the newest transform applies to points first (as RiTranslate after
  // RiScale: P is translated, then scaled).
  const M44f m = sl::sl_translate(sl::sl_scale(I, {2, 2, 2}), {1, 0, 0});
  expect_near(sl::transform_point(m, {0, 0, 0}), {2, 0, 0});
  const M44f n = sl::sl_scale(sl::sl_translate(I, {1, 0, 0}), {2, 2, 2});
  expect_near(sl::transform_point(n, {0, 0, 0}), {1, 0, 0});
  // A zero axis leaves the matrix alone.
  EXPECT_TRUE(sl::matrix_equal(sl::sl_rotate(m, 1.0f, {0, 0, 0}), m));
}

TEST(SlanderLibMatrix, InverseTimesMatrixIsIdentity) {
  M44f m = sl::sl_rotate(sl::sl_scale(sl::sl_translate(M44f(), {3, -2, 5}), {2, 0.5f, 4}), 0.7f, {1, 2, 3});
  m[0][3] = 0.1f;  // make it projective as well
  bool ok = false;
  const M44f inv = sl::inverse(m, &ok);
  EXPECT_TRUE(ok);
  const M44f p = inv * m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(p[r][c], r == c ? 1.0f : 0.0f, 1e-5f);
  EXPECT_NEAR(sl::determinant(m) * sl::determinant(inv), 1.0f, 1e-4f);
  EXPECT_NEAR(sl::determinant(sl::sl_scale(M44f(), {2, 3, 4})), 24.0f, 1e-5f);
}

TEST(SlanderLibMatrix, SingularInverseIsReportedAndGivesIdentity) {
  std::vector<std::string> faults;
  M44f z = sl::sl_scale(M44f(), {1, 0, 1});
  bool ok = true;
  const M44f inv = sl::inverse(z, &ok, [&](std::string_view m) { faults.emplace_back(m); });
  EXPECT_FALSE(ok);
  EXPECT_TRUE(sl::matrix_equal(inv, M44f()));
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_NE(faults[0].find("singular"), std::string::npos);
  M44f nan;
  nan[1][1] = std::nanf("");
  EXPECT_TRUE(sl::matrix_equal(sl::inverse(nan, &ok), M44f()));
  EXPECT_FALSE(ok);
}

TEST(SlanderLibMatrix, ComponentAccessIsBoundsChecked) {
  M44f m;
  float v = -1;
  EXPECT_TRUE(sl::matrix_setcomp(m, 2.7f, 1.0f, 42.0f));  // indices floor
  EXPECT_TRUE(sl::matrix_comp(m, 2.0f, 1.9f, &v));
  EXPECT_EQ(v, 42.0f);
  EXPECT_EQ(m[2][1], 42.0f);
  int faults = 0;
  auto sink = [&](std::string_view) { ++faults; };
  EXPECT_FALSE(sl::matrix_comp(m, 4.0f, 0.0f, &v, sink));
  EXPECT_EQ(v, 0.0f);
  EXPECT_FALSE(sl::matrix_comp(m, -0.5f, 0.0f, &v, sink));
  EXPECT_FALSE(sl::matrix_setcomp(m, 0.0f, std::nanf(""), 1.0f, sink));
  EXPECT_EQ(faults, 3);
  EXPECT_TRUE(sl::matrix_equal(m, m));
  M44f other = m;
  other[0][0] = 2;
  EXPECT_FALSE(sl::matrix_equal(m, other));
}

TEST(SlanderLibMatrix, PointsVectorsAndNormalsTransformDifferently) {
  const M44f m = sl::sl_scale(sl::sl_translate(M44f(), {10, 0, 0}), {2, 1, 1});
  expect_near(sl::transform_point(m, {1, 1, 0}), {12, 1, 0});  // scaled then translated? no:
  // m = S·T, so p·S·T: scale first, then translate.
  expect_near(sl::transform_vector(m, {1, 1, 0}), {2, 1, 0});   // no translation
  // Normal of the plane x = y (normal (1,-1,0)) after scaling x by 2: plane x = 2y, normal (1,-2,0)/2.
  const V3f n = sl::transform_normal(m, {1, -1, 0});
  expect_near(n, {0.5f, -1.0f, 0.0f});
  const V3f tangent = sl::transform_vector(m, {1, 1, 0});
  EXPECT_NEAR(n.dot(tangent), 0.0f, 1e-6f);
  // Homogeneous divide.
  M44f persp;
  persp[2][3] = 1.0f;  // w = z
  persp[3][3] = 0.0f;
  expect_near(sl::transform_point(persp, {2, 4, 2}), {1, 2, 1});
}

TEST(SlanderLibMatrix, BatchTransformsMatchScalarAndMayAlias) {
  M44f m = sl::sl_rotate(sl::sl_translate(M44f(), {1, 2, 3}), 0.4f, {0, 1, 1});
  m[1][3] = 0.05f;
  std::vector<float> x = {0, 1, 2, -3}, y = {1, 0, 5, 2}, z = {2, 2, -1, 0};
  const std::vector<float> x0 = x, y0 = y, z0 = z;
  std::vector<float> vx(4), vy(4), vz(4), nx(4), ny(4), nz(4);
  const auto in = sl::TripleArg::varying(x0.data(), y0.data(), z0.data());
  sl::transform_vectors(m, in, vx.data(), vy.data(), vz.data(), 4);
  sl::transform_normals(m, in, nx.data(), ny.data(), nz.data(), 4);
  sl::transform_points(m, sl::TripleArg::varying(x.data(), y.data(), z.data()), x.data(), y.data(),
                       z.data(), 4);
  for (int i = 0; i < 4; ++i) {
    const V3f p(x0[i], y0[i], z0[i]);
    expect_near({x[i], y[i], z[i]}, sl::transform_point(m, p));
    expect_near({vx[i], vy[i], vz[i]}, sl::transform_vector(m, p));
    expect_near({nx[i], ny[i], nz[i]}, sl::transform_normal(m, p));
  }
}

TEST(SlanderLibMatrix, RotatePointAboutAnAxisThroughTwoPoints) {
  // Rotate (2,0,0) by 180° about the vertical line through (1,0,0): lands on (0,0,0).
  expect_near(sl::rotate_point({2, 0, 0}, kPi, {1, 0, 0}, {1, 0, 5}), {0, 0, 0});
  expect_near(sl::rotate_point({2, 0, 0}, kPi / 2, {1, 0, 0}, {1, 0, 5}), {1, 1, 0});
  expect_near(sl::rotate_point({2, 3, 4}, 1.0f, {1, 1, 1}, {1, 1, 1}), {2, 3, 4});
}
