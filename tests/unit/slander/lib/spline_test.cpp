// spline(), smoothstep() and filterstep(): knot interpolation, known points per basis, clamping,
// knot-count faults, batch == scalar; filterstep limits, symmetry and monotonicity.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lib/spline.h"

namespace sl = slander::lib;
using Imath::V3f;

TEST(SlanderLibSpline, BasisNamesResolve) {
  EXPECT_EQ(sl::spline_basis_from_name("catmull-rom"), sl::SplineBasis::CatmullRom);
  EXPECT_EQ(sl::spline_basis_from_name("bezier"), sl::SplineBasis::Bezier);
  EXPECT_EQ(sl::spline_basis_from_name("bspline"), sl::SplineBasis::BSpline);
  EXPECT_EQ(sl::spline_basis_from_name("b-spline"), sl::SplineBasis::BSpline);
  EXPECT_EQ(sl::spline_basis_from_name("hermite"), sl::SplineBasis::Hermite);
  EXPECT_EQ(sl::spline_basis_from_name("linear"), sl::SplineBasis::Linear);
  EXPECT_EQ(sl::spline_basis_from_name("power"), sl::SplineBasis::Power);
  EXPECT_FALSE(sl::spline_basis_from_name("cubic").has_value());
}

TEST(SlanderLibSpline, CatmullRomInterpolatesInnerKnotsAndUsesEndsAsTangents) {
  const float k[] = {-10, 0, 1, 4, 9, 50};  // 6 knots, 3 segments through 0, 1, 4, 9
  const auto cr = sl::SplineBasis::CatmullRom;
  EXPECT_FLOAT_EQ(sl::spline(cr, 0.0f, k, 6), 0.0f);
  EXPECT_FLOAT_EQ(sl::spline(cr, 1.0f / 3, k, 6), 1.0f);
  EXPECT_FLOAT_EQ(sl::spline(cr, 2.0f / 3, k, 6), 4.0f);
  EXPECT_FLOAT_EQ(sl::spline(cr, 1.0f, k, 6), 9.0f);
  // Clamping of t.
  EXPECT_FLOAT_EQ(sl::spline(cr, -3.0f, k, 6), 0.0f);
  EXPECT_FLOAT_EQ(sl::spline(cr, 7.0f, k, 6), 9.0f);
  // Midpoint of segment 1 (knots 0,1,4,9): (-p0 + 9p1 + 9p2 - p3)/16.
  EXPECT_FLOAT_EQ(sl::spline(cr, 0.5f, k, 6), (-0.0f + 9 * 1 + 9 * 4 - 9) / 16.0f);
  // Catmull-Rom reproduces straight lines exactly.
  const float line[] = {-1, 0, 1, 2, 3};
  for (float t = 0; t <= 1.0f; t += 0.05f) EXPECT_NEAR(sl::spline(cr, t, line, 5), 2.0f * t, 1e-5f);
  // The first and last knots shape the curve without being reached.
  const float other[] = {10, 0, 1, 4, 9, -50};
  EXPECT_NE(sl::spline(cr, 0.1f, k, 6), sl::spline(cr, 0.1f, other, 6));
  EXPECT_FLOAT_EQ(sl::spline(cr, 0.0f, other, 6), 0.0f);
}

TEST(SlanderLibSpline, BSplineKnownPoints) {
  const float k[] = {0, 6, 12, 6};
  const auto b = sl::SplineBasis::BSpline;
  EXPECT_FLOAT_EQ(sl::spline(b, 0.0f, k, 4), (0 + 4 * 6 + 12) / 6.0f);
  EXPECT_FLOAT_EQ(sl::spline(b, 1.0f, k, 4), (6 + 4 * 12 + 6) / 6.0f);
  const float line[] = {0, 1, 2, 3, 4, 5};
  for (float t = 0; t <= 1.0f; t += 0.1f) EXPECT_NEAR(sl::spline(b, t, line, 6), 1.0f + 3.0f * t, 1e-5f);
}

TEST(SlanderLibSpline, BezierPassesThroughEveryThirdKnot) {
  const float k[] = {0, 3, 3, 6, 9, 9, 12};  // two segments
  const auto bz = sl::SplineBasis::Bezier;
  EXPECT_FLOAT_EQ(sl::spline(bz, 0.0f, k, 7), 0.0f);
  EXPECT_FLOAT_EQ(sl::spline(bz, 0.5f, k, 7), 6.0f);
  EXPECT_FLOAT_EQ(sl::spline(bz, 1.0f, k, 7), 12.0f);
  // Midpoint of the first segment: (p0 + 3p1 + 3p2 + p3)/8.
  EXPECT_FLOAT_EQ(sl::spline(bz, 0.25f, k, 7), (0 + 9 + 9 + 6) / 8.0f);
}

TEST(SlanderLibSpline, HermiteUsesValueTangentPairs) {
  const float k[] = {0, 0, 1, 0, 5, 0};  // values 0, 1, 5 with zero tangents: 2 segments
  const auto h = sl::SplineBasis::Hermite;
  EXPECT_FLOAT_EQ(sl::spline(h, 0.0f, k, 6), 0.0f);
  EXPECT_FLOAT_EQ(sl::spline(h, 0.5f, k, 6), 1.0f);
  EXPECT_FLOAT_EQ(sl::spline(h, 1.0f, k, 6), 5.0f);
  EXPECT_FLOAT_EQ(sl::spline(h, 0.25f, k, 6), 0.5f);  // smoothstep-shaped: half way at u = 1/2
  const float slope[] = {0, 1, 1, 1};  // p(u) = u
  EXPECT_FLOAT_EQ(sl::spline(h, 0.3f, slope, 4), 0.3f);
}

TEST(SlanderLibSpline, LinearIgnoresFirstAndLastKnots) {
  const float k[] = {100, 0, 2, 10, -100};
  const auto l = sl::SplineBasis::Linear;
  EXPECT_FLOAT_EQ(sl::spline(l, 0.0f, k, 5), 0.0f);
  EXPECT_FLOAT_EQ(sl::spline(l, 0.25f, k, 5), 1.0f);
  EXPECT_FLOAT_EQ(sl::spline(l, 0.5f, k, 5), 2.0f);
  EXPECT_FLOAT_EQ(sl::spline(l, 0.75f, k, 5), 6.0f);
  EXPECT_FLOAT_EQ(sl::spline(l, 1.0f, k, 5), 10.0f);
}

TEST(SlanderLibSpline, PowerBasisIsAPolynomial) {
  const float k[] = {1, 2, 3, 4};  // u³ + 2u² + 3u + 4
  EXPECT_FLOAT_EQ(sl::spline(sl::SplineBasis::Power, 0.5f, k, 4), 0.125f + 0.5f + 1.5f + 4.0f);
}

TEST(SlanderLibSpline, TriplesInterpolateComponentWise) {
  const V3f k[] = {{0, 0, 0}, {1, 10, 100}, {2, 20, 200}, {3, 30, 300}, {4, 40, 400}};
  const V3f v = sl::spline(sl::SplineBasis::CatmullRom, 0.5f, k, 5);
  EXPECT_NEAR(v.x, 2.0f, 1e-5f);
  EXPECT_NEAR(v.y, 20.0f, 1e-4f);
  EXPECT_NEAR(v.z, 200.0f, 1e-3f);
}

TEST(SlanderLibSpline, BadKnotCountsAreReportedAndDefined) {
  std::vector<std::string> faults;
  sl::FaultSink sink = [&](std::string_view m) { faults.emplace_back(m); };
  const float k[] = {7, 8, 9, 10, 11};
  EXPECT_FLOAT_EQ(sl::spline(sl::SplineBasis::Bezier, 0.5f, k, 5, sink), 8.0f);
  EXPECT_FLOAT_EQ(sl::spline(sl::SplineBasis::CatmullRom, 0.5f, k, 3, sink), 8.0f);
  EXPECT_FLOAT_EQ(sl::spline(sl::SplineBasis::Hermite, 0.5f, k, 5, sink), 8.0f);
  ASSERT_EQ(faults.size(), 3u);
  EXPECT_NE(faults[0].find("bezier"), std::string::npos);
  EXPECT_TRUE(sl::spline_knot_count_valid(sl::SplineBasis::Bezier, 7));
  EXPECT_FALSE(sl::spline_knot_count_valid(sl::SplineBasis::Bezier, 6));
  EXPECT_TRUE(sl::spline_knot_count_valid(sl::SplineBasis::Hermite, 6));
  EXPECT_FALSE(sl::spline_knot_count_valid(sl::SplineBasis::Linear, 3));
}

TEST(SlanderLibSpline, BatchMatchesScalar) {
  const int n = 11;
  std::vector<float> t(n), out(n), ox(n), oy(n), oz(n);
  for (int i = 0; i < n; ++i) t[i] = -0.1f + 0.12f * static_cast<float>(i);
  const float uk[6] = {3, -1, 2, 5, 0, 1};
  std::vector<float> varying_knot(n);
  for (int i = 0; i < n; ++i) varying_knot[i] = static_cast<float>(i);
  std::vector<sl::FloatArg> knots;
  for (int k = 0; k < 6; ++k) knots.push_back(sl::FloatArg::uniform(&uk[k]));
  knots[2] = sl::FloatArg::varying(varying_knot.data());
  for (auto basis : {sl::SplineBasis::CatmullRom, sl::SplineBasis::BSpline, sl::SplineBasis::Linear,
                     sl::SplineBasis::Hermite}) {
    ASSERT_TRUE(sl::spline_batch(basis, sl::FloatArg::varying(t.data()), knots.data(), 6, out.data(), n));
    for (int i = 0; i < n; ++i) {
      const float k[6] = {3, -1, varying_knot[i], 5, 0, 1};
      EXPECT_FLOAT_EQ(out[i], sl::spline(basis, t[i], k, 6));
    }
  }
  std::vector<sl::TripleArg> k3;
  const float xyz[6][3] = {{0, 1, 2}, {1, 1, 1}, {2, 4, 8}, {3, 9, 27}, {4, 16, 64}, {5, 25, 125}};
  for (int k = 0; k < 6; ++k) k3.push_back(sl::TripleArg::uniform(xyz[k]));
  ASSERT_TRUE(sl::spline_batch3(sl::SplineBasis::CatmullRom, sl::FloatArg::varying(t.data()), k3.data(), 6,
                                ox.data(), oy.data(), oz.data(), n));
  for (int i = 0; i < n; ++i) {
    V3f k[6];
    for (int j = 0; j < 6; ++j) k[j] = V3f(xyz[j][0], xyz[j][1], xyz[j][2]);
    const V3f e = sl::spline(sl::SplineBasis::CatmullRom, t[i], k, 6);
    EXPECT_FLOAT_EQ(ox[i], e.x);
    EXPECT_FLOAT_EQ(oy[i], e.y);
    EXPECT_FLOAT_EQ(oz[i], e.z);
  }
  EXPECT_FALSE(sl::spline_batch(sl::SplineBasis::Bezier, sl::FloatArg::varying(t.data()), knots.data(), 6,
                                out.data(), n));
  EXPECT_FLOAT_EQ(out[4], -1.0f);
}

TEST(SlanderLibSmoothstep, EndsAndMiddle) {
  EXPECT_EQ(sl::smoothstep(1, 2, 0.5f), 0.0f);
  EXPECT_EQ(sl::smoothstep(1, 2, 2.0f), 1.0f);
  EXPECT_FLOAT_EQ(sl::smoothstep(1, 2, 1.5f), 0.5f);
  EXPECT_FLOAT_EQ(sl::smoothstep(0, 1, 0.25f), 0.15625f);
  EXPECT_EQ(sl::smoothstep(1, 1, 1.0f), 1.0f);
}

TEST(SlanderLibFilterstep, LimitsSymmetryAndShape) {
  for (auto f : {sl::FilterKind::Box, sl::FilterKind::Triangle, sl::FilterKind::CatmullRom,
                 sl::FilterKind::Gaussian}) {
    SCOPED_TRACE(static_cast<int>(f));
    EXPECT_EQ(sl::filterstep(0.5f, 0.0f, 0.2f, f), 0.0f);  // interval wholly below the edge
    EXPECT_EQ(sl::filterstep(0.5f, 0.6f, 0.9f, f), 1.0f);  // wholly above
    EXPECT_NEAR(sl::filterstep(0.5f, 0.4f, 0.6f, f), 0.5f, 1e-6f);  // centred
    // Symmetric: f(c - d) + f(c + d) = 1.
    EXPECT_NEAR(sl::filterstep(0.45f, 0.4f, 0.6f, f) + sl::filterstep(0.55f, 0.4f, 0.6f, f), 1.0f, 1e-5f);
    // Degenerate interval is the plain step.
    EXPECT_EQ(sl::filterstep(0.5f, 0.7f, 0.7f, f), 1.0f);
    EXPECT_EQ(sl::filterstep(0.5f, 0.3f, 0.3f, f), 0.0f);
    // Order of s1, s2 does not matter.
    EXPECT_EQ(sl::filterstep(0.45f, 0.6f, 0.4f, f), sl::filterstep(0.45f, 0.4f, 0.6f, f));
    float prev = 1.0f;
    for (float e = 0.3f; e <= 0.7f; e += 0.01f) {
      const float v = sl::filterstep(e, 0.4f, 0.6f, f);
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 1.0f);
      if (f != sl::FilterKind::CatmullRom) {
        EXPECT_LE(v, prev + 1e-6f);  // non-increasing in edge
      }
      prev = v;
    }
  }
  EXPECT_FLOAT_EQ(sl::filterstep(0.45f, 0.4f, 0.6f, sl::FilterKind::Box), 0.75f);
  EXPECT_FLOAT_EQ(sl::filterstep(0.45f, 0.4f, 0.6f, sl::FilterKind::Triangle), 0.875f);
  EXPECT_EQ(sl::filter_kind_from_name("gaussian"), sl::FilterKind::Gaussian);
  EXPECT_EQ(sl::filter_kind_from_name("catmull-rom"), sl::FilterKind::CatmullRom);
  EXPECT_FALSE(sl::filter_kind_from_name("sinc").has_value());
  float out[3];
  const float e = 0.45f, s1[3] = {0.4f, 0.0f, 0.6f}, s2[3] = {0.6f, 0.1f, 0.9f};
  sl::filterstep_batch(sl::FloatArg::uniform(&e), sl::FloatArg::varying(s1), sl::FloatArg::varying(s2),
                       sl::FilterKind::Box, out, 3);
  EXPECT_FLOAT_EQ(out[0], 0.75f);
  EXPECT_EQ(out[1], 0.0f);
  EXPECT_EQ(out[2], 1.0f);
}
