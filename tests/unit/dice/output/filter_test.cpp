// Pixel filters: the RISpec formulas, normalisation, separability, bucket independence.
#include <gtest/gtest.h>

#include <cmath>

#include "dice/output/pixel_filter.h"
#include "dice/output/sample_buffer.h"
#include "test_grid.h"

using dice::FilterType;
using dice::PixelFilter;
using dice_test::OwnedGrid;

TEST(DiceOutput, FilterNamesParse) {
  FilterType t;
  EXPECT_TRUE(dice::parse_filter_type("catmull-rom", t));
  EXPECT_EQ(t, FilterType::catmull_rom);
  EXPECT_TRUE(dice::parse_filter_type("separable-gaussian", t));
  EXPECT_EQ(t, FilterType::gaussian);
  EXPECT_TRUE(dice::parse_filter_type("blackman-harris", t));
  EXPECT_FALSE(dice::parse_filter_type("lanczos-ish", t));
  EXPECT_EQ(dice::filter_type_name(FilterType::sinc), "sinc");
}

TEST(DiceOutput, TriangleFilterWeights) {
  const PixelFilter f{FilterType::triangle, 2.0f, 4.0f};
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0.5f, 0), 0.5f);
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0.5f, -1.0f), 0.25f);
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 1.0f, 0), 0.0f);
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0.25f, 1.5f), 0.75f * 0.25f);
}

TEST(DiceOutput, GaussianFilterMatchesTheSpec) {
  const PixelFilter f{FilterType::gaussian, 2.0f, 2.0f};
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0, 0), 1.0f);
  EXPECT_NEAR(dice::filter_eval(f, 0.999999f, 0), std::exp(-2.0f), 1e-5f);
  EXPECT_NEAR(dice::filter_eval(f, 0.5f, 0.5f), std::exp(-2.0f * 0.5f), 1e-6f);
  EXPECT_EQ(dice::filter_eval(f, 1.01f, 0), 0.0f);  // outside the support
  // Widths scale the argument: a 4-wide gaussian at x = 1 equals a 2-wide one at 0.5.
  const PixelFilter g{FilterType::gaussian, 4.0f, 4.0f};
  EXPECT_FLOAT_EQ(dice::filter_eval(g, 1.0f, 0), dice::filter_eval(f, 0.5f, 0));
}

TEST(DiceOutput, CatmullRomIsRadialAndContinuous) {
  const PixelFilter f{FilterType::catmull_rom, 4.0f, 4.0f};
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0, 0), 2.0f);
  EXPECT_NEAR(dice::filter_eval(f, 0.9999f, 0), dice::filter_eval(f, 1.0001f, 0), 1e-3f);
  EXPECT_NEAR(dice::filter_eval(f, 1.0f, 0), 0.0f, 1e-6f);
  EXPECT_LT(dice::filter_eval(f, 1.5f, 0), 0.0f);  // negative lobe
  EXPECT_NEAR(dice::filter_eval(f, 1.9999f, 0), 0.0f, 1e-3f);
  // Radial: the value depends on the distance only, not the direction.
  EXPECT_NEAR(dice::filter_eval(f, 0.6f, 0.8f), dice::filter_eval(f, 1.0f, 0.0f), 1e-5f);
  EXPECT_FALSE(dice::filter_is_separable(FilterType::catmull_rom));
}

TEST(DiceOutput, SeparableFiltersFactor) {
  for (FilterType t : {FilterType::box, FilterType::triangle, FilterType::gaussian, FilterType::sinc,
                       FilterType::mitchell, FilterType::blackman_harris}) {
    ASSERT_TRUE(dice::filter_is_separable(t));
    const PixelFilter f{t, 3.0f, 5.0f};
    const float c = dice::filter_eval(f, 0, 0);
    ASSERT_NE(c, 0.0f);
    for (float x : {-1.3f, -0.2f, 0.7f, 1.4f})
      for (float y : {-2.1f, -0.4f, 0.9f, 2.3f})
      {
        EXPECT_NEAR(dice::filter_eval(f, x, y) * c, dice::filter_eval(f, x, 0) * dice::filter_eval(f, 0, y),
                    1e-5f)
            << dice::filter_type_name(t) << " at " << x << "," << y;
        // The 1-D factors the resolver uses give the same 2-D weight.
        EXPECT_NEAR(dice::filter_eval(f, x, y),
                    dice::filter_eval_1d(t, x, f.xwidth) * dice::filter_eval_1d(t, y, f.ywidth), 1e-5f)
            << dice::filter_type_name(t) << " at " << x << "," << y;
      }
  }
}

TEST(DiceOutput, SincIsZeroAtWholePixels) {
  const PixelFilter f{FilterType::sinc, 6.0f, 6.0f};
  EXPECT_FLOAT_EQ(dice::filter_eval(f, 0, 0), 1.0f);
  EXPECT_NEAR(dice::filter_eval(f, 1.0f, 0), 0.0f, 1e-6f);
  EXPECT_NEAR(dice::filter_eval(f, 0, 2.0f), 0.0f, 1e-6f);
  EXPECT_NEAR(dice::filter_eval(f, 0.5f, 0), 2.0f / 3.14159265f, 1e-5f);
}

TEST(DiceOutput, WeightsAreNormalisedForEveryFilter) {
  // A constant colour covering everything resolves to exactly that colour whatever the filter.
  for (FilterType t : {FilterType::box, FilterType::triangle, FilterType::catmull_rom,
                       FilterType::gaussian, FilterType::sinc, FilterType::mitchell,
                       FilterType::blackman_harris}) {
    dice::HiderOptions o;
    o.xsamples = o.ysamples = 3;
    o.filter = {t, 4.0f, 3.0f};
    dice::SampleBuffer sb(o, {});
    sb.reset({4, 4, 12, 12});
    OwnedGrid g = OwnedGrid::rect(-4, -4, 20, 20, 1.0f, 3, 3, {0.3f, 0.6f, 0.9f}, {1, 1, 1});
    sb.insert(g.view());
    dice::PixelBlock block;
    sb.resolve(block);
    for (size_t i = 0; i < block.r.size(); ++i) {
      ASSERT_NEAR(block.r[i], 0.3f, 1e-5f) << dice::filter_type_name(t);
      ASSERT_NEAR(block.b[i], 0.9f, 1e-5f) << dice::filter_type_name(t);
      ASSERT_NEAR(block.a[i], 1.0f, 1e-5f) << dice::filter_type_name(t);
    }
  }
}

TEST(DiceOutput, GaussianBlursAnEdgeSymmetrically) {
  // A vertical edge at x = 8: with a 2-wide gaussian, pixels 7 and 8 (centres 7.5, 8.5) get
  // coverage c and 1 - c, and pixels further than the support are untouched.
  dice::HiderOptions o;
  o.xsamples = o.ysamples = 8;
  o.jitter = false;
  o.filter = {FilterType::gaussian, 2.0f, 2.0f};
  dice::SampleBuffer sb(o, {});
  sb.reset({4, 0, 12, 4});
  OwnedGrid g = OwnedGrid::rect(-10, -10, 8, 20, 1.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
  sb.insert(g.view());
  dice::PixelBlock block;
  sb.resolve(block);
  const float a7 = block.a[block.index(7, 1)], a8 = block.a[block.index(8, 1)];
  EXPECT_GT(a7, 0.5f);
  EXPECT_LT(a7, 1.0f);
  EXPECT_NEAR(a7 + a8, 1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(block.a[block.index(6, 1)], 1.0f);
  EXPECT_FLOAT_EQ(block.a[block.index(9, 1)], 0.0f);
}

TEST(DiceOutput, ResolvedPixelsDoNotDependOnBucketBoundaries) {
  // The same scene resolved as one 16x16 bucket or as four 8x8 buckets gives identical pixels:
  // each bucket samples its filter margin itself, with the same per-pixel jitter.
  dice::HiderOptions o;
  o.xres = o.yres = 16;
  o.filter = {FilterType::catmull_rom, 4.0f, 4.0f};
  OwnedGrid g = OwnedGrid::rect(2.3f, 3.1f, 13.2f, 11.7f, 1.0f, 7, 6, {1, 0.5f, 0.25f}, {0.7f, 0.7f, 0.7f});
  for (size_t i = 0; i < g.count(); ++i) g.ci[1][i] *= float(i % 5) * 0.2f;
  dice::SampleBuffer whole(o, {});
  whole.reset({0, 0, 16, 16});
  whole.insert(g.view());
  dice::PixelBlock all;
  whole.resolve(all);
  for (int by = 0; by < 16; by += 8)
    for (int bx = 0; bx < 16; bx += 8) {
      dice::SampleBuffer part(o, {});
      part.reset({bx, by, bx + 8, by + 8});
      part.insert(g.view());
      dice::PixelBlock block;
      part.resolve(block);
      for (int y = by; y < by + 8; ++y)
        for (int x = bx; x < bx + 8; ++x) {
          ASSERT_EQ(block.r[block.index(x, y)], all.r[all.index(x, y)]) << x << "," << y;
          ASSERT_EQ(block.g[block.index(x, y)], all.g[all.index(x, y)]) << x << "," << y;
          ASSERT_EQ(block.a[block.index(x, y)], all.a[all.index(x, y)]) << x << "," << y;
        }
    }
}
