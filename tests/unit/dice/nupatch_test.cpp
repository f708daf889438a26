// NuPatch: exact rational circles, derivatives against finite differences, bounds of split
// pieces, [min, max] clipping, vertex variables through the surface's basis, shared span edges,
// bad input reported; TrimCurve loops (odd-winding rule) and trimmed pieces.
#include <gtest/gtest.h>

#include <cmath>

#include "nupatch.h"
#include "test_util.h"

using namespace dice;

namespace {

// Half cylinder of radius 1, axis z, from two exact quarter circles (the conformance scene's).
detail::NuPatchParams half_cylinder() {
  detail::NuPatchParams np;
  np.nu = 5, np.uorder = 3, np.uknot = {0, 0, 0, 1, 1, 2, 2, 2}, np.umin = 0, np.umax = 2;
  np.nv = 2, np.vorder = 2, np.vknot = {0, 0, 1, 1}, np.vmin = 0, np.vmax = 1;
  const float h = float(M_SQRT1_2);
  np.Pw = {1, 0, -1, 1, h, h, -h, h, 0, 1, -1, 1, -h, h, -h, h, -1, 0, -1, 1,
           1, 0, 1,  1, h, h, h,  h, 0, 1, 1,  1, -h, h, h,  h, -1, 0, 1,  1};
  return np;
}

std::vector<PrimitivePtr> build(const detail::NuPatchParams& np,
                                std::shared_ptr<detail::PrimitiveInfo> info = nullptr) {
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err;
  if (!info) info = test::info();
  EXPECT_TRUE(detail::build_nupatch(np, info, 0, seq, out, &err)) << err;
  return out;
}

}  // namespace

TEST(DiceNuPatch, RationalQuadraticIsAnExactCircle) {
  auto pieces = build(half_cylinder());
  ASSERT_EQ(pieces.size(), 2u);  // two non-empty spans in u
  for (const auto& p : pieces) {
    Grid g = test::dice_at(*p, 17, 5);
    for (size_t i = 0; i < g.size(); ++i) {
      V3 q = g.P.get(i);
      EXPECT_NEAR(std::hypot(q.x, q.y), 1.0f, 1e-5f);
      EXPECT_GE(q.y, -1e-6f);
    }
  }
}

TEST(DiceNuPatch, DerivativesMatchFiniteDifferences) {
  detail::NuPatchParams np;
  np.nu = 6, np.uorder = 4, np.uknot = {0, 0, 0, 0, 0.3f, 1, 1.7f, 1.7f, 1.7f, 1.7f};
  np.umin = 0, np.umax = 1.7f;
  np.nv = 4, np.vorder = 3, np.vknot = {0, 0, 0, 1, 2, 2, 2}, np.vmin = 0, np.vmax = 2;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 6; ++i) {
      float w = 1.0f + 0.3f * float((i + j) % 3);
      float x = float(i) * 0.5f, y = float(j) * 0.7f, z = std::sin(float(i * 3 + j));
      np.Pw.insert(np.Pw.end(), {x * w, y * w, z * w, w});
    }
  auto pieces = build(np);
  ASSERT_EQ(pieces.size(), 6u);  // 3 u spans × 2 v spans
  const auto* piece = dynamic_cast<const detail::SurfacePiece*>(pieces[2].get());
  ASSERT_NE(piece, nullptr);
  const detail::Surface& s = *piece->root().surface;
  Grid g;
  g.P.resize(3), g.dPdu.resize(3), g.dPdv.resize(3);
  const float h = 1e-3f;
  for (float u : {0.1f, 0.5f, 0.9f})
    for (float v : {0.2f, 0.6f}) {
      float us[3] = {u - h, u, u + h};
      s.eval_row(us, 3, v, g, 0);
      V3 fd = (g.P.get(2) - g.P.get(0)) / (2 * h), d = g.dPdu.get(1);
      EXPECT_NEAR((fd - d).length(), 0.0f, 2e-3f * (1 + d.length()));
      V3 dv = g.dPdv.get(1);
      s.eval_row(&us[1], 1, v - h, g, 0);
      V3 a = g.P.get(0);
      s.eval_row(&us[1], 1, v + h, g, 0);
      V3 fdv = (g.P.get(0) - a) / (2 * h);
      EXPECT_NEAR((fdv - dv).length(), 0.0f, 2e-3f * (1 + dv.length()));
    }
}

TEST(DiceNuPatch, BoundsContainEverySplitPiece) {
  auto pieces = build(half_cylinder());
  std::vector<PrimitivePtr> work;
  for (auto& p : pieces) work.push_back(std::move(p));
  for (int level = 0; level < 4; ++level) {
    std::vector<PrimitivePtr> next;
    for (auto& p : work) {
      DiceEstimate e;
      e.split_u = level % 2 == 0;
      p->split(e, next);
    }
    work = std::move(next);
  }
  ASSERT_EQ(work.size(), 32u);
  for (const auto& p : work) {
    Box3 b = p->bound();
    Grid g = test::dice_at(*p, 9, 9);
    for (size_t i = 0; i < g.size(); ++i) EXPECT_TRUE(b.intersects(g.P.get(i)));
    // Tight: a sixteenth of the circle is far smaller than the whole.
    EXPECT_LT((b.max - b.min).x, 0.6f);
  }
}

TEST(DiceNuPatch, MinMaxClipTheParameterRange) {
  auto np = half_cylinder();
  np.umin = 0.5f, np.umax = 1.5f;
  auto pieces = build(np);
  ASSERT_EQ(pieces.size(), 2u);
  float lo = 10, hi = -10;
  for (const auto& p : pieces) {
    Grid g = test::dice_at(*p, 5, 2);
    for (size_t i = 0; i < g.size(); ++i) {
      lo = std::min(lo, g.u[i]), hi = std::max(hi, g.u[i]);
      V3 q = g.P.get(i);
      EXPECT_NEAR(std::hypot(q.x, q.y), 1.0f, 1e-5f);
      // The quarter-to-quarter part: angles from 45 to 135 degrees.
      EXPECT_GE(q.y, float(M_SQRT1_2) - 1e-4f);
    }
  }
  EXPECT_FLOAT_EQ(lo, 0.5f);
  EXPECT_FLOAT_EQ(hi, 1.5f);
  // Texture coordinates run over [umin, umax] × [vmin, vmax] (RISpec): s from 0 to 1.
  Grid a = test::dice_at(*pieces[0], 5, 2), b = test::dice_at(*pieces[1], 5, 2);
  EXPECT_NEAR(a.s[0], 0.0f, 1e-6f);
  EXPECT_NEAR(b.s[4], 1.0f, 1e-6f);
  EXPECT_NEAR(a.s[4], 0.5f, 1e-6f);  // u = 1 is the middle of [0.5, 1.5]
}

TEST(DiceNuPatch, VertexVariablesFollowTheRationalBasis) {
  // A vertex variable equal to each control point's x reproduces P.x everywhere.
  auto np = half_cylinder();
  ribparse::ParamList params;
  auto& p = params.add();
  p.name = "px";
  p.type = ribparse::ParamType::Float;
  p.storage = ribparse::StorageClass::Vertex;
  for (size_t i = 0; i < 10; ++i) p.floats.push_back(np.Pw[i * 4] / np.Pw[i * 4 + 3]);
  auto info = detail::make_info(params, M44(), std::make_shared<Attributes>());
  auto pieces = build(np, info);
  for (const auto& piece : pieces) {
    Grid g = test::dice_at(*piece, 9, 3);
    const GridVar* v = g.find_var("px");
    ASSERT_NE(v, nullptr);
    for (size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(v->data[i], g.P.x[i], 1e-5f);
  }
}

TEST(DiceNuPatch, NeighbouringSpansShareTheirEdge) {
  auto pieces = build(half_cylinder());
  Grid a = test::dice_at(*pieces[0], 9, 9), b = test::dice_at(*pieces[1], 9, 9);
  for (int j = 0; j < 9; ++j)
    EXPECT_NEAR((a.P.get(a.index(8, j)) - b.P.get(b.index(0, j))).length(), 0.0f, 1e-6f);
}

TEST(DiceNuPatch, BadInputIsReported) {
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  std::string err;
  auto np = half_cylinder();
  np.uknot[3] = 3;  // decreasing
  EXPECT_FALSE(detail::build_nupatch(np, test::info(), 0, seq, out, &err));
  EXPECT_NE(err.find("decrease"), std::string::npos);
  np = half_cylinder();
  np.Pw[3] = 0;
  EXPECT_FALSE(detail::build_nupatch(np, test::info(), 0, seq, out, &err));
  np = half_cylinder();
  np.umin = 3, np.umax = 4;
  EXPECT_FALSE(detail::build_nupatch(np, test::info(), 0, seq, out, &err));
  np = half_cylinder();
  np.Pw.pop_back();
  EXPECT_FALSE(detail::build_nupatch(np, test::info(), 0, seq, out, &err));
  EXPECT_TRUE(out.empty());
}

namespace {
// The conformance scene's loops: an outer square, a rational circle, a triangle.
TrimLoops scene_loops() {
  std::vector<int> ncurves = {1, 1, 1}, order = {2, 3, 2}, n = {5, 9, 4};
  std::vector<float> knot = {0, 0, 1, 2, 3, 4, 4, 0, 0, 0, 1, 1, 2,
                             2, 3, 3, 4, 4, 4, 0, 0, 1, 2, 3, 3};
  std::vector<float> mn = {0, 0, 0}, mx = {4, 4, 3};
  std::vector<float> u = {0.04f, 0.96f,    0.96f, 0.04f,    0.04f, 0.53f, 0.37477f, 0.33f, 0.09192f,
                          0.13f, 0.09192f, 0.33f, 0.37477f, 0.53f, 0.55f, 0.9f,     0.72f, 0.55f};
  std::vector<float> v = {0.04f, 0.04f,    0.96f, 0.96f,    0.04f, 0.62f, 0.57983f, 0.82f, 0.57983f,
                          0.62f, 0.29698f, 0.42f, 0.29698f, 0.62f, 0.2f,  0.2f,     0.5f,  0.2f};
  std::vector<float> w = {1, 1,        1, 1,        1, 1, 0.70711f, 1, 0.70711f,
                          1, 0.70711f, 1, 0.70711f, 1, 1, 1,        1, 1};
  TrimLoops loops;
  std::string err;
  EXPECT_TRUE(detail::build_trim_loops(ncurves, order, knot, mn, mx, n, u, v, w, loops, &err))
      << err;
  return loops;
}
}  // namespace

TEST(DiceTrim, OddWindingKeepsInsideOuterAndOutsideHoles) {
  TrimLoops t = scene_loops();
  ASSERT_EQ(t.loops.size(), 3u);
  EXPECT_TRUE(t.keep(0.8f, 0.8f));     // inside the outer loop only
  EXPECT_FALSE(t.keep(0.02f, 0.5f));   // outside the outer loop
  EXPECT_FALSE(t.keep(0.33f, 0.62f));  // the circle's centre
  EXPECT_FALSE(t.keep(0.33f, 0.80f));  // inside the circle, near its edge (radius 0.2)
  EXPECT_TRUE(t.keep(0.33f, 0.84f));   // just outside it
  EXPECT_FALSE(t.keep(0.72f, 0.3f));   // inside the triangle
  t.keep_outside = true;
  EXPECT_TRUE(t.keep(0.33f, 0.62f));
  EXPECT_FALSE(t.keep(0.8f, 0.8f));
}

TEST(DiceTrim, RectanglesAreClassified) {
  TrimLoops t = scene_loops();
  EXPECT_EQ(t.classify(0.7f, 0.9f, 0.6f, 0.9f), 1);      // kept
  EXPECT_EQ(t.classify(0.28f, 0.38f, 0.57f, 0.67f), 0);  // inside the hole
  EXPECT_EQ(t.classify(0.0f, 0.1f, 0.4f, 0.5f), -1);     // crossed by the outer loop
  EXPECT_EQ(t.classify(0.0f, 1.0f, 0.0f, 1.0f), -1);
}

TEST(DiceTrim, TrimmedPiecesDropTheHolesAndSplitAtTheLoops) {
  auto np = half_cylinder();
  // A flat unit square instead, u, v in [0, 1].
  np.nu = 2, np.uorder = 2, np.uknot = {0, 0, 1, 1}, np.umin = 0, np.umax = 1;
  np.nv = 2, np.vorder = 2, np.vknot = {0, 0, 1, 1}, np.vmin = 0, np.vmax = 1;
  np.Pw = {0, 0, 5, 1, 1, 0, 5, 1, 0, 1, 5, 1, 1, 1, 5, 1};
  np.trim = std::make_shared<TrimLoops>(scene_loops());
  auto pieces = build(np);
  ASSERT_EQ(pieces.size(), 1u);
  Camera cam;  // default: 640×480-ish perspective looking down +z
  DiceSettings s;
  s.camera = &cam;
  s.shading_rate = 16;
  // Split until everything is diceable or dropped; sum the kept area in (u, v).
  std::vector<PrimitivePtr> work;
  work.push_back(std::move(pieces[0]));
  double kept = 0;
  int guard = 0;
  while (!work.empty() && ++guard < 200000) {
    PrimitivePtr p = std::move(work.back());
    work.pop_back();
    DiceEstimate e = p->estimate(s);
    if (e.diceable) {
      Grid g;
      ASSERT_TRUE(p->dice(s, e, g));
      kept += double(g.du) * (g.nu - 1) * double(g.dv) * (g.nv - 1);
      continue;
    }
    p->split(e, work);
  }
  ASSERT_TRUE(work.empty());
  // Outer square 0.92² minus the circle (π 0.2²) minus the triangle (0.35·0.3/2).
  double expect = 0.92 * 0.92 - M_PI * 0.04 - 0.0525;
  EXPECT_NEAR(kept, expect, 0.02);
}
