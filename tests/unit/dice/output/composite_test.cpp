// Transparency, matte, picking thresholds, depth filters and exposure.
#include <gtest/gtest.h>

#include <cmath>

#include "dice/output/sample_buffer.h"
#include "test_grid.h"

using dice::HiderOptions;
using dice::PixelBlock;
using dice::SampleBuffer;
using dice_test::OwnedGrid;

namespace {

HiderOptions opts() {
  HiderOptions o;
  o.xres = o.yres = 16;
  o.xsamples = o.ysamples = 2;
  o.filter = {dice::FilterType::box, 1.0f, 1.0f};
  return o;
}

}  // namespace

TEST(DiceOutput, TwoHalfTransparentLayersGiveThreeQuartersOpacity) {
  for (bool near_first : {false, true}) {
    SampleBuffer sb(opts(), {});
    sb.reset({0, 0, 4, 4});
    OwnedGrid nearg = OwnedGrid::rect(0, 0, 4, 4, 2.0f, 2, 2, {1, 0, 0}, {0.5f, 0.5f, 0.5f}, 1);
    OwnedGrid farg = OwnedGrid::rect(0, 0, 4, 4, 4.0f, 2, 2, {0, 0, 1}, {0.5f, 0.5f, 0.5f}, 2);
    if (near_first) sb.insert(nearg.view());
    sb.insert(farg.view());
    if (!near_first) sb.insert(nearg.view());
    PixelBlock block;
    sb.resolve(block);
    const size_t i = block.index(2, 2);
    EXPECT_NEAR(block.a[i], 0.75f, 1e-6f);
    EXPECT_NEAR(block.r[i], 0.5f, 1e-6f);   // front: 0.5 * red
    EXPECT_NEAR(block.b[i], 0.25f, 1e-6f);  // back: (1 - 0.5) * 0.5 * blue
    EXPECT_EQ(block.id[i], 1u);              // the front layer is opaque enough to pick
    EXPECT_TRUE(std::isinf(block.z[i]));     // neither layer reaches the z threshold
  }
}

TEST(DiceOutput, OpaqueSurfaceHidesTransparentOnesBehindIt) {
  SampleBuffer sb(opts(), {});
  sb.reset({0, 0, 4, 4});
  OwnedGrid glass = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 2, 2, {0, 1, 0}, {0.25f, 0.25f, 0.25f}, 1);
  OwnedGrid wall = OwnedGrid::rect(0, 0, 4, 4, 3.0f, 2, 2, {1, 1, 1}, {1, 1, 1}, 2);
  OwnedGrid hidden = OwnedGrid::rect(0, 0, 4, 4, 5.0f, 2, 2, {1, 0, 0}, {0.5f, 0.5f, 0.5f}, 3);
  sb.insert(hidden.view());
  sb.insert(wall.view());
  sb.insert(glass.view());
  const auto v = sb.sample_value(1, 1, 0);
  EXPECT_EQ(v.fragments, 2);  // glass + wall; the hidden layer is behind the wall
  EXPECT_NEAR(v.a, 1.0f, 1e-6f);
  EXPECT_NEAR(v.r, 0.75f, 1e-6f);         // 0.75 * wall white
  EXPECT_NEAR(v.g, 0.25f + 0.75f, 1e-6f);  // glass green + wall
  EXPECT_FLOAT_EQ(v.z, 3.0f);
  EXPECT_EQ(v.id, 1u);
}

TEST(DiceOutput, PickThresholdSkipsNearlyInvisibleSurfaces) {
  HiderOptions o = opts();
  o.pick_threshold = 0.1f;
  SampleBuffer sb(o, {});
  sb.reset({0, 0, 4, 4});
  OwnedGrid haze = OwnedGrid::rect(0, 0, 4, 4, 1.0f, 2, 2, {1, 1, 1}, {0.05f, 0.05f, 0.05f}, 4);
  OwnedGrid solid = OwnedGrid::rect(0, 0, 4, 4, 2.0f, 2, 2, {1, 1, 1}, {1, 1, 1}, 5);
  sb.insert(haze.view());
  sb.insert(solid.view());
  PixelBlock block;
  sb.resolve(block);
  EXPECT_EQ(block.id[block.index(0, 0)], 5u);
}

TEST(DiceOutput, MatteObjectsHideButContributeNothing) {
  SampleBuffer sb(opts(), {});
  sb.reset({0, 0, 4, 4});
  OwnedGrid red = OwnedGrid::rect(0, 0, 4, 4, 5.0f, 2, 2, {1, 0, 0}, {1, 1, 1}, 1);
  OwnedGrid matte = OwnedGrid::rect(0, 0, 2, 4, 2.0f, 2, 2, {0, 1, 0}, {1, 1, 1}, 2);
  matte.matte = true;
  OwnedGrid matte_behind = OwnedGrid::rect(2, 0, 4, 4, 8.0f, 2, 2, {0, 1, 0}, {1, 1, 1}, 3);
  matte_behind.matte = true;
  sb.insert(red.view());
  sb.insert(matte.view());
  sb.insert(matte_behind.view());
  PixelBlock block;
  sb.resolve(block);
  const size_t hidden = block.index(1, 1), shown = block.index(3, 1);
  EXPECT_FLOAT_EQ(block.r[hidden], 0.0f);
  EXPECT_FLOAT_EQ(block.g[hidden], 0.0f);
  EXPECT_FLOAT_EQ(block.a[hidden], 0.0f);
  EXPECT_FLOAT_EQ(block.r[shown], 1.0f);
  EXPECT_FLOAT_EQ(block.a[shown], 1.0f);
  EXPECT_FLOAT_EQ(block.g[shown], 0.0f);
}

TEST(DiceOutput, DepthFiltersCombineThePixelsSamples) {
  // Pixel (0,0) with 2x2 unjittered samples: left column at depth 2, right column at depth 6,
  // and a second opaque surface at depth 10 behind everything.
  auto depth_with = [](dice::DepthFilter f) {
    HiderOptions o = opts();
    o.jitter = false;
    o.depth_filter = f;
    SampleBuffer sb(o, {});
    sb.reset({0, 0, 1, 1});
    OwnedGrid left = OwnedGrid::rect(0, 0, 0.5f, 1, 2.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
    OwnedGrid right = OwnedGrid::rect(0.5f, 0, 1, 1, 6.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
    OwnedGrid back = OwnedGrid::rect(0, 0, 1, 1, 10.0f, 2, 2, {1, 1, 1}, {1, 1, 1});
    sb.insert(left.view());
    sb.insert(back.view());
    sb.insert(right.view());
    PixelBlock block;
    sb.resolve(block);
    return block.z[0];
  };
  EXPECT_FLOAT_EQ(depth_with(dice::DepthFilter::min), 2.0f);
  EXPECT_FLOAT_EQ(depth_with(dice::DepthFilter::max), 6.0f);
  EXPECT_FLOAT_EQ(depth_with(dice::DepthFilter::average), 4.0f);
  EXPECT_FLOAT_EQ(depth_with(dice::DepthFilter::midpoint), 6.0f);  // min of (2+10)/2, (6+10)/2
  dice::DepthFilter f;
  EXPECT_TRUE(dice::parse_depth_filter("midpoint", f));
  EXPECT_EQ(f, dice::DepthFilter::midpoint);
  EXPECT_FALSE(dice::parse_depth_filter("median", f));
}

TEST(DiceOutput, ExposureAppliesGainThenGamma) {
  PixelBlock block;
  block.rect = {0, 0, 2, 1};
  block.r = {0.25f, 1.0f};
  block.g = {0.5f, -1.0f};
  block.b = {0.0f, 2.0f};
  block.a = {0.3f, 0.3f};
  dice::apply_exposure(block, 2.0f, 2.0f);
  EXPECT_NEAR(block.r[0], std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(block.g[0], 1.0f, 1e-6f);
  EXPECT_NEAR(block.g[1], 0.0f, 1e-6f);
  EXPECT_NEAR(block.b[1], 2.0f, 1e-6f);
  EXPECT_FLOAT_EQ(block.a[0], 0.3f);  // alpha untouched
}
