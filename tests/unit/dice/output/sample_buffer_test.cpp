// Sampling: exact coverage, crack-free shared edges, clipping, deterministic jitter, z.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dice/output/sample_buffer.h"
#include "test_grid.h"

using dice::HiderOptions;
using dice::PixelBlock;
using dice::SampleBuffer;
using dice_test::OwnedGrid;

namespace {

HiderOptions box_options(int xs, int ys, bool jitter) {
  HiderOptions o;
  o.xres = 64;
  o.yres = 64;
  o.xsamples = xs;
  o.ysamples = ys;
  o.jitter = jitter;
  o.filter = {dice::FilterType::box, 1.0f, 1.0f};
  return o;
}

}  // namespace

TEST(DiceOutput, HalfCoveredPixelGetsHalfCoverageWithBoxFilter) {
  for (bool jitter : {false, true}) {
    SampleBuffer sb(box_options(16, 16, jitter), {});
    sb.reset({0, 0, 4, 4});
    // Covers x in [0, 2.5]: pixel column 2 is half covered.
    OwnedGrid g = OwnedGrid::rect(0.0f, 0.0f, 2.5f, 4.0f, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
    sb.insert(g.view());
    PixelBlock block;
    sb.resolve(block);
    for (int y = 0; y < 4; ++y) {
      EXPECT_FLOAT_EQ(block.a[block.index(0, y)], 1.0f);
      EXPECT_FLOAT_EQ(block.a[block.index(1, y)], 1.0f);
      // Strata are 1/16 pixel wide and x = 2.5 is a stratum boundary: exactly half.
      EXPECT_NEAR(block.a[block.index(2, y)], 0.5f, 1e-6f) << "jitter " << jitter;
      EXPECT_FLOAT_EQ(block.a[block.index(3, y)], 0.0f);
    }
  }
}

TEST(DiceOutput, BigQuadCoverageEqualsItsArea) {
  // A rotated square (side 20, area 400) as a 2x2-vertex grid, i.e. one big micropolygon.
  const float cx = 32.3f, cy = 31.7f, s = 10.0f, a = 0.4f;
  OwnedGrid g;
  g.nu = g.nv = 2;
  const float corners[4][2] = {{-s, -s}, {s, -s}, {-s, s}, {s, s}};  // (u,v) order
  for (auto& c : corners) {
    g.x.push_back(cx + c[0] * std::cos(a) - c[1] * std::sin(a));
    g.y.push_back(cy + c[0] * std::sin(a) + c[1] * std::cos(a));
    g.z.push_back(2.0f);
    for (int ch = 0; ch < 3; ++ch) {
      g.ci[size_t(ch)].push_back(1.0f);
      g.oi[size_t(ch)].push_back(1.0f);
    }
  }
  SampleBuffer sb(box_options(4, 4, true), {});
  sb.reset({0, 0, 64, 64});
  sb.insert(g.view());
  PixelBlock block;
  sb.resolve(block);
  double area = 0;
  for (float v : block.a) area += v;
  EXPECT_NEAR(area, 400.0, 400.0 * 0.01);
}

TEST(DiceOutput, NoCracksInsideAPerturbedGrid) {
  // An 9x9-vertex grid over [2,14]^2 whose interior vertices are jiggled: every sample inside
  // the square must be covered by exactly one micropolygon, every sample outside by none.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jig(-0.35f, 0.35f);
  OwnedGrid g = OwnedGrid::rect(2.0f, 2.0f, 14.0f, 14.0f, 3.0f, 9, 9, {1, 0, 0}, {0.5f, 0.5f, 0.5f});
  for (int v = 1; v < 8; ++v)
    for (int u = 1; u < 8; ++u) {
      g.x[size_t(v * 9 + u)] += jig(rng);
      g.y[size_t(v * 9 + u)] += jig(rng);
    }
  SampleBuffer sb(box_options(5, 5, true), {});
  sb.reset({0, 0, 16, 16});
  sb.insert(g.view());
  const dice::PixelRect& r = sb.sample_pixels();
  for (int py = r.y0; py < r.y1; ++py)
    for (int px = r.x0; px < r.x1; ++px)
      for (int k = 0; k < sb.samples_per_pixel(); ++k) {
        const float x = sb.sample_x(px, py, k), y = sb.sample_y(px, py, k);
        const bool inside = x > 2.0f && x < 14.0f && y > 2.0f && y < 14.0f;
        ASSERT_EQ(sb.sample_value(px, py, k).fragments, inside ? 1 : 0)
            << "sample at " << x << "," << y;
      }
}

TEST(DiceOutput, SamplesOnEdgesAndVerticesAreCoveredExactlyOnce) {
  // Unjittered 2x2 samples sit at .25 and .75; the grid's vertices are on a 0.25 lattice, so many
  // samples fall exactly on shared edges, diagonals and vertices. The tie rule must give each to
  // exactly one micropolygon. Two grids share the edge x = 4.
  SampleBuffer sb(box_options(2, 2, false), {});
  sb.reset({0, 0, 8, 8});
  OwnedGrid left = OwnedGrid::rect(0.25f, 0.25f, 4.0f, 7.75f, 2.0f, 16, 31, {1, 1, 1}, {0.5f, 0.5f, 0.5f});
  OwnedGrid right = OwnedGrid::rect(4.0f, 0.25f, 7.75f, 7.75f, 2.0f, 16, 31, {1, 1, 1}, {0.5f, 0.5f, 0.5f});
  // Shear the right grid's interior so its diagonals run differently.
  for (int v = 0; v < 31; ++v)
    for (int u = 1; u < 15; ++u) right.x[size_t(v * 16 + u)] += (v % 2) ? 0.25f : 0.0f;
  sb.insert(left.view());
  sb.insert(right.view());
  const dice::PixelRect& r = sb.sample_pixels();
  int covered = 0;
  for (int py = r.y0; py < r.y1; ++py)
    for (int px = r.x0; px < r.x1; ++px)
      for (int k = 0; k < 4; ++k) {
        const float x = sb.sample_x(px, py, k), y = sb.sample_y(px, py, k);
        const int n = sb.sample_value(px, py, k).fragments;
        const bool interior = x > 0.25f && x < 7.75f && y > 0.25f && y < 7.75f;
        if (interior) {
          ASSERT_EQ(n, 1) << "sample at " << x << "," << y;
          ++covered;
        }
        ASSERT_LE(n, 1) << "sample at " << x << "," << y;
      }
  EXPECT_EQ(covered, 14 * 14);  // samples at .25 steps, minus the outer boundary
}

TEST(DiceOutput, MicropolygonsOfEitherWindingAreSampled) {
  // A grid whose u axis runs right-to-left (clockwise in raster) covers the same samples.
  SampleBuffer sb(box_options(4, 4, true), {});
  sb.reset({0, 0, 8, 8});
  OwnedGrid g = OwnedGrid::rect(6.0f, 1.0f, 2.0f, 5.0f, 1.0f, 5, 5, {1, 1, 1}, {1, 1, 1});
  sb.insert(g.view());
  PixelBlock block;
  sb.resolve(block);
  double area = 0;
  for (float v : block.a) area += v;
  EXPECT_NEAR(area, 16.0, 1e-4);
}

TEST(DiceOutput, NearAndFarClippingRejectSamples) {
  HiderOptions o = box_options(2, 2, false);
  o.near_clip = 1.0f;
  o.far_clip = 10.0f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 4, 4});
  OwnedGrid too_near = OwnedGrid::rect(0, 0, 4, 4, 0.5f, 2, 2, {1, 1, 1}, {1, 1, 1});
  OwnedGrid too_far = OwnedGrid::rect(0, 0, 4, 4, 20.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  sb.insert(too_near.view());
  sb.insert(too_far.view());
  for (int k = 0; k < 4; ++k) EXPECT_EQ(sb.sample_value(1, 1, k).fragments, 0);
  // A tilted quad from z = 0 at x = 0 to z = 4 at x = 4: only x >= 1 survives the near plane.
  OwnedGrid tilt = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  tilt.z = {0.001f, 4.0f, 0.001f, 4.0f};
  sb.insert(tilt.view());
  EXPECT_EQ(sb.sample_value(0, 1, 0).fragments, 0);  // x = 0.25, z ~ 0.25
  EXPECT_EQ(sb.sample_value(1, 1, 0).fragments, 1);  // x = 1.25, z ~ 1.25
  EXPECT_NEAR(sb.sample_value(2, 1, 1).z, 2.75f, 1e-3f);  // z interpolated linearly
}

TEST(DiceOutput, MicropolygonBehindTheEyeIsDropped) {
  SampleBuffer sb(box_options(2, 2, false), {});
  sb.reset({0, 0, 4, 4});
  OwnedGrid g = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  g.z[3] = -1.0f;
  sb.insert(g.view());
  EXPECT_EQ(sb.stats().culled_micropolygons, 1u);
  EXPECT_EQ(sb.sample_value(2, 2, 0).fragments, 0);
  // Non-finite raster positions are dropped too (never a crash or a hang).
  OwnedGrid h = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  h.x[1] = std::nanf("");
  sb.insert(h.view());
  EXPECT_EQ(sb.stats().culled_micropolygons, 2u);
}

TEST(DiceOutput, SamplePositionsAreStratifiedAndIndependentOfTheBucket) {
  HiderOptions o = box_options(3, 2, true);
  o.filter = {dice::FilterType::gaussian, 2.0f, 2.0f};
  SampleBuffer a(o, {}), b(o, {});
  a.reset({0, 0, 16, 16});
  b.reset({8, 8, 24, 24});  // pixel (9,9) is in a's bucket and b's bucket, (7,7) in b's margin
  for (int p : {7, 9, 15}) {
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(a.sample_x(p, p, k), b.sample_x(p, p, k));
      EXPECT_EQ(a.sample_y(p, p, k), b.sample_y(p, p, k));
      const int i = k % 3, j = k / 3;
      EXPECT_GE(a.sample_x(p, p, k), float(p) + float(i) / 3.0f);
      EXPECT_LT(a.sample_x(p, p, k), float(p) + float(i + 1) / 3.0f);
      EXPECT_GE(a.sample_y(p, p, k), float(p) + float(j) / 2.0f);
      EXPECT_LT(a.sample_y(p, p, k), float(p) + float(j + 1) / 2.0f);
    }
  }
  EXPECT_EQ(SampleBuffer::margin(2.0f), 1);
  EXPECT_EQ(SampleBuffer::margin(1.0f), 0);
  EXPECT_EQ(SampleBuffer::margin(4.0f), 2);
  EXPECT_EQ(a.sample_pixels().x0, -1);
  EXPECT_EQ(a.sample_pixels().x1, 17);
}

TEST(DiceOutput, ObjectIdAndColourComeFromTheFrontMostSurface) {
  for (bool front_first : {false, true}) {
    SampleBuffer sb(box_options(2, 2, true), {});
    sb.reset({0, 0, 4, 4});
    OwnedGrid back = OwnedGrid::rect(0, 0, 4, 4, 5.0f, 3, 3, {1, 0, 0}, {1, 1, 1}, 7);
    OwnedGrid front = OwnedGrid::rect(0, 0, 2, 4, 3.0f, 3, 3, {0, 1, 0}, {1, 1, 1}, 9);
    if (front_first) sb.insert(front.view());
    sb.insert(back.view());
    if (!front_first) sb.insert(front.view());
    PixelBlock block;
    sb.resolve(block);
    EXPECT_EQ(block.id[block.index(0, 0)], 9u);
    EXPECT_EQ(block.id[block.index(3, 3)], 7u);
    EXPECT_FLOAT_EQ(block.g[block.index(1, 2)], 1.0f);
    EXPECT_FLOAT_EQ(block.r[block.index(1, 2)], 0.0f);
    EXPECT_FLOAT_EQ(block.r[block.index(2, 2)], 1.0f);
    EXPECT_FLOAT_EQ(block.z[block.index(1, 1)], 3.0f);
    EXPECT_FLOAT_EQ(block.z[block.index(3, 1)], 5.0f);
    // Outside the sample region: an empty sample, never an out-of-bounds read.
    EXPECT_EQ(sb.sample_value(-1, 0, 0).fragments, 0);
    EXPECT_TRUE(std::isnan(sb.sample_x(-1, 0, 0)));
  }
}

TEST(DiceOutput, FlatShadingUsesTheFirstVertexOfEachMicropolygon) {
  SampleBuffer sb(box_options(4, 4, true), {});
  sb.reset({0, 0, 4, 4});
  OwnedGrid g = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 3, 3, {0, 0, 0}, {1, 1, 1});
  for (size_t i = 0; i < g.count(); ++i) g.ci[0][i] = float(i);  // r = vertex index
  g.flat = true;
  sb.insert(g.view());
  PixelBlock block;
  sb.resolve(block);
  // Micropolygon (1,1) spans pixels [2,4)x[2,4); its first vertex is index 1*3+1 = 4.
  EXPECT_FLOAT_EQ(block.r[block.index(3, 3)], 4.0f);
  EXPECT_FLOAT_EQ(block.r[block.index(0, 0)], 0.0f);
  EXPECT_FLOAT_EQ(block.r[block.index(3, 0)], 1.0f);
  // Smooth shading interpolates instead: pixel (3,3) centre (3.5,3.5) is between vertices 4..8.
  SampleBuffer sm(box_options(4, 4, false), {});
  sm.reset({0, 0, 4, 4});
  g.flat = false;
  sm.insert(g.view());
  sm.resolve(block);
  EXPECT_GT(block.r[block.index(3, 3)], 4.0f);
  EXPECT_LT(block.r[block.index(3, 3)], 8.0f);
}

TEST(DiceOutput, AovsFollowThePickedSurfaceAndAreInterpolated) {
  HiderOptions o = box_options(2, 2, false);
  SampleBuffer sb(o, {{"s", 1}, {"N", 3}, {"missing", 1}});
  sb.reset({0, 0, 4, 4});
  OwnedGrid g = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  g.add_aov("s", 1, {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}});
  g.add_aov("N", 3, {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
  g.add_aov("unused", 1, {{5, 0, 0}, {5, 0, 0}, {5, 0, 0}, {5, 0, 0}});
  sb.insert(g.view());
  PixelBlock block;
  sb.resolve(block);
  ASSERT_EQ(block.aov.size(), 3u);
  EXPECT_NEAR(block.aov[0][0][block.index(1, 2)], 1.5f / 4.0f, 1e-5f);
  EXPECT_NEAR(block.aov[1][2][block.index(1, 2)], 1.0f, 1e-6f);
  EXPECT_NEAR(block.aov[2][0][block.index(1, 2)], 0.0f, 1e-6f);
}

TEST(DiceOutput, HugeMicropolygonsNearTheEyeCoverTheBucket) {
  // Raster positions far outside int range (a grid right in front of the lens).
  SampleBuffer sb(box_options(2, 2, true), {});
  sb.reset({16, 16, 32, 32});
  OwnedGrid g = OwnedGrid::rect(-3e20f, -2e20f, 4e20f, 5e20f, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  sb.insert(g.view());
  PixelBlock block;
  sb.resolve(block);
  for (float a : block.a) ASSERT_FLOAT_EQ(a, 1.0f);
}
