#include "viewer/grid_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using buffy::viewer::compute_stats;
using buffy::viewer::GridValues;

static GridValues scalar_grid(int nu, int nv, std::vector<float> data, std::vector<std::uint8_t> active = {}) {
  GridValues g;
  g.nu = nu;
  g.nv = nv;
  g.channels = 1;
  g.data = std::move(data);
  g.active = std::move(active);
  return g;
}

TEST(Viewer, StatsOfAllActivePoints) {
  const GridValues g = scalar_grid(2, 2, {1, 2, 3, 4});
  const auto s = compute_stats(g, 4);
  EXPECT_EQ(s.points, 4u);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(1.25), 1e-12);
  ASSERT_EQ(s.histogram.size(), 4u);
  EXPECT_EQ(s.histogram[0], 1u);
  EXPECT_EQ(s.histogram[1], 1u);
  EXPECT_EQ(s.histogram[2], 1u);
  EXPECT_EQ(s.histogram[3], 1u);
}

TEST(Viewer, StatsIgnoreInactivePoints) {
  const GridValues g = scalar_grid(2, 2, {1, 100, 3, -50}, {1, 0, 1, 0});
  const auto s = compute_stats(g);
  EXPECT_EQ(s.points, 2u);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 3.0);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.stddev, 1.0);
}

TEST(Viewer, StatsCountNanAndInfApart) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const GridValues g = scalar_grid(4, 1, {nan, 2, inf, 4});
  const auto s = compute_stats(g);
  EXPECT_EQ(s.nan_count, 1u);
  EXPECT_EQ(s.inf_count, 1u);
  EXPECT_EQ(s.samples, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
}

TEST(Viewer, StatsSpanSeveralGridsAndChannels) {
  GridValues a = scalar_grid(1, 1, {0});
  GridValues b;
  b.nu = 1;
  b.nv = 1;
  b.channels = 3;
  b.data = {2, 4, 6};
  const GridValues* both[] = {&a, &b};
  const auto s = compute_stats(std::span<const GridValues* const>(both, 2), 8);
  EXPECT_EQ(s.points, 2u);
  EXPECT_EQ(s.samples, 4u);
  EXPECT_DOUBLE_EQ(s.min, 0.0);
  EXPECT_DOUBLE_EQ(s.max, 6.0);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  std::uint32_t total = 0;
  for (auto h : s.histogram) total += h;
  EXPECT_EQ(total, 4u);
  EXPECT_EQ(s.histogram.back(), 1u);  // the maximum lands in the last bin
}

TEST(Viewer, StatsOfNothingAreZero) {
  const GridValues g = scalar_grid(2, 1, {5, 6}, {0, 0});
  const auto s = compute_stats(g);
  EXPECT_EQ(s.points, 0u);
  EXPECT_EQ(s.samples, 0u);
  EXPECT_EQ(s.min, 0.0);
  EXPECT_EQ(s.max, 0.0);
}
