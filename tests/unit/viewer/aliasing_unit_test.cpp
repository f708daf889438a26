// The aliasing analysis on synthetic grids (no VM): a plane wave over a rotated, scaled raster
// mapping, with the changes per micropolygon as the VM's Du/Dv make them (forward differences,
// the last row/column repeating the one before). The frequency per pixel and the aliasing
// decision are checked against the wave's own frequency.
#include <gtest/gtest.h>

#include <cmath>

#include "viewer/aliasing.h"
#include "viewer/range_check.h"

using namespace buffy::viewer;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Wave {
  GridValues values, du, dv;
};

// nu × nv points; raster = origin + i * ru + j * rv; value = offset + sin(2π (wx x + wy y)).
Wave make_wave(int nu, int nv, double ru_x, double ru_y, double rv_x, double rv_y, double wx,
               double wy) {
  Wave w;
  for (GridValues* g : {&w.values, &w.du, &w.dv})
    g->nu = nu, g->nv = nv, g->channels = 1, g->data.assign(std::size_t(nu * nv), 0);
  w.values.raster.resize(std::size_t(nu * nv) * 2);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double x = 10 + i * ru_x + j * rv_x, y = 20 + i * ru_y + j * rv_y;
      const int p = j * nu + i;
      w.values.raster[std::size_t(p) * 2] = float(x);
      w.values.raster[std::size_t(p) * 2 + 1] = float(y);
      w.values.data[std::size_t(p)] = float(3.0 + std::sin(2 * kPi * (wx * x + wy * y)));
    }
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int p = j * nu + i;
      const int i0 = i + 1 < nu ? i : i - 1, j0 = j + 1 < nv ? j : j - 1;
      w.du.data[std::size_t(p)] =
          w.values.data[std::size_t(j * nu + i0 + 1)] - w.values.data[std::size_t(j * nu + i0)];
      w.dv.data[std::size_t(p)] =
          w.values.data[std::size_t((j0 + 1) * nu + i)] - w.values.data[std::size_t(j0 * nu + i)];
    }
  return w;
}

AliasReport analyse(const Wave& w, PixelSampling sampling) {
  const AliasInput in{&w.values, &w.du, &w.dv};
  AliasReport r;
  std::string error;
  EXPECT_TRUE(analyse_aliasing(std::span<const AliasInput>(&in, 1), sampling, -1, r, error))
      << error;
  return r;
}

}  // namespace

TEST(ViewerAliasingUnit, RotatedGridMapsTheFrequencyThroughTheRasterSteps) {
  // Micropolygons 0.4 pixels wide, rotated 30 degrees; a wave of (0.3, -0.35) cycles per pixel.
  const double c = std::cos(kPi / 6) * 0.4, s = std::sin(kPi / 6) * 0.4;
  const Wave w = make_wave(24, 24, c, s, -s, c, 0.3, -0.35);
  const AliasReport r = analyse(w, {1, 1});
  ASSERT_EQ(r.grids.size(), 1u);
  const AliasGrid& g = r.grids[0];
  const std::size_t p = 12 * 24 + 12;
  EXPECT_TRUE(g.flags[p] & kAliasMeasured);
  EXPECT_NEAR(g.frequency[p], std::hypot(0.3, 0.35), 1e-3);
  EXPECT_NEAR(g.ratio[p], 0.35 / 0.5, 1e-3);
  EXPECT_EQ(r.stats.aliasing, 0u);
  EXPECT_EQ(r.stats.measured, 24u * 24u);
  // The same wave at 0.6 cycles per pixel along y aliases at 1 sample per pixel, not at 2.
  const Wave fast = make_wave(24, 24, c, s, -s, c, 0.3, -0.6);
  EXPECT_EQ(analyse(fast, {1, 1}).stats.aliasing, 24u * 24u);
  EXPECT_EQ(analyse(fast, {2, 2}).stats.aliasing, 0u);
  EXPECT_NEAR(analyse(fast, {2, 2}).stats.max_ratio, 0.6, 1e-3);
}

TEST(ViewerAliasingUnit, FlatValuesHaveNoFrequencyAndMismatchedInputsAreRefused) {
  Wave w = make_wave(8, 8, 1, 0, 0, 1, 0, 0);
  const AliasReport r = analyse(w, {1, 1});
  EXPECT_EQ(r.stats.measured, 64u);
  EXPECT_EQ(r.stats.max_frequency, 0.0);
  w.du.data.resize(10);
  w.du.nu = 5, w.du.nv = 2;
  const AliasInput in{&w.values, &w.du, &w.dv};
  AliasReport bad;
  std::string error;
  EXPECT_FALSE(analyse_aliasing(std::span<const AliasInput>(&in, 1), {1, 1}, -1, bad, error));
  EXPECT_NE(error.find("do not match"), std::string::npos);
}

TEST(ViewerAliasingUnit, InactivePointsAreLeftOut) {
  Wave w = make_wave(16, 16, 0.5, 0, 0, 0.5, 0.2, 0);
  w.values.active.assign(256, 1);
  for (int p = 0; p < 128; ++p) w.values.active[std::size_t(p)] = 0;
  const AliasReport r = analyse(w, {1, 1});
  EXPECT_EQ(r.stats.points, 128u);
  EXPECT_EQ(r.stats.measured, 128u);
  EXPECT_NEAR(r.stats.max_frequency, 0.2, 1e-3);
}

TEST(ViewerRangeUnit, CountsActivePointsOutsideTheRangeInAnyChannel) {
  GridValues g;
  g.nu = 2, g.nv = 2, g.channels = 3;
  g.data = {0, 0, 0, 2, 0, 0, 0, -1, 0, NAN, 0.5f, 0};
  const GridValues* grids[] = {&g};
  EXPECT_EQ(count_out_of_range(grids, {0, 1}), 2u);  // the NaN is counted as NaN, not here
  g.active = {1, 0, 1, 1};
  EXPECT_EQ(count_out_of_range(grids, {0, 1}), 1u);
  EXPECT_EQ(count_out_of_range(grids, {-5, 5}), 0u);
}
