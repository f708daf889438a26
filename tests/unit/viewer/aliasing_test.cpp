// The aliasing analysis and range checks through the headless session on the real engine: a
// stripe shader sin(s * f) on a screen-aligned quad whose s spans W = 48 pixels. Its frequency
// is f / (2π W) cycles per pixel, so it aliases exactly when f > π W xsamples (half the pixel
// sampling rate); the grid (ShadingRate 1/16: 0.1875-pixel micropolygons) resolves it far
// beyond that. The threshold is computed here from the scene, and checked just below and above.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "viewer/debug_session.h"
#include "viewer/scene_engine.h"

using namespace buffy::viewer;

namespace {

namespace fs = std::filesystem;
const std::string kData = std::string(VIEWER_TEST_DATA);
constexpr double kPi = 3.14159265358979323846;

// The quad: ScreenWindow -2 2 over 64 pixels = 16 pixels per unit; x in [-1.5, 1.5] = 48 pixels.
constexpr double kQuadPixels = 48.0;

struct StripeScene {
  std::vector<std::string> messages;
  DebugSession session{make_scene_engine(nullptr),
                       [this](const std::string& m) { messages.push_back(m); }};
  StripeScene(double f, int samples, double shading_rate = 0.0625, int grid_size = 256) {
    const fs::path dir =
        fs::temp_directory_path() / fmt::format("buffy_alias_{}_{}", ::getpid(), counter()++);
    fs::create_directories(dir);
    fs::copy_file(kData + "/dbg_stripes.sl", dir / "dbg_stripes.sl",
                  fs::copy_options::overwrite_existing);
    const std::string rib = (dir / "stripes.rib").string();
    std::ofstream(rib) << fmt::format(
        "Format 64 32 1\nPixelSamples {0} {0}\nShadingRate {1}\nOption \"limits\" \"gridsize\" "
        "[{3}]\n"
        "Projection \"orthographic\"\n"
        "ScreenWindow -2 2 -1 1\nTranslate 0 0 5\nWorldBegin\n  AttributeBegin\n"
        "    Attribute \"identifier\" \"name\" [\"quad\"]\n    Surface \"dbg_stripes\" \"float f\" "
        "[{2:.9g}]\n"
        "    Patch \"bilinear\" \"P\" [-1.5 0.5 0  1.5 0.5 0  -1.5 -0.5 0  1.5 -0.5 0]\n  "
        "AttributeEnd\nWorldEnd\n",
        samples, shading_rate, f, grid_size);
    EXPECT_TRUE(session.open(rib)) << log();
    session.wait_render();
    EXPECT_TRUE(session.pick(32, 16)) << log();
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::string log() const {
    std::string s;
    for (const auto& m : messages) s += m + "\n";
    return s;
  }
  // Analyses `var` at the line that assigns Ci (x is set there), or at the end.
  const AliasReport& analyse(const std::string& var, bool at_end = false) {
    if (!at_end) session.set_breakpoint(5);
    EXPECT_TRUE(session.run()) << log();
    EXPECT_TRUE(session.analyse_aliasing(var)) << log();
    EXPECT_TRUE(session.aliasing().has_value()) << session.aliasing_error();
    return *session.aliasing();
  }
};

// The f at which sin(s * f) reaches half the pixel sampling rate.
double threshold(int samples) {
  return kPi * kQuadPixels * samples;
}

}  // namespace

TEST(ViewerAliasing, StripesAliasExactlyAboveHalfThePixelSamplingRate) {
  for (int samples : {1, 2}) {
    const double f0 = threshold(samples);
    {
      StripeScene below(0.98 * f0, samples);
      const AliasReport& r = below.analyse("x");
      EXPECT_GT(r.stats.measured, 10000u) << "samples " << samples;
      EXPECT_EQ(r.stats.aliasing, 0u)
          << "samples " << samples << " max ratio " << r.stats.max_ratio;
      EXPECT_NEAR(r.stats.max_ratio, 0.98, 0.005);
      // The frequency in cycles per pixel: f / (2π W).
      EXPECT_NEAR(r.stats.max_frequency, 0.98 * f0 / (2 * kPi * kQuadPixels), 0.005 * samples);
      EXPECT_EQ(r.sampling.x, float(samples));
      EXPECT_EQ(r.stats.grid_limited, 0u);
    }
    {
      StripeScene above(1.02 * f0, samples);
      const AliasReport& r = above.analyse("x");
      EXPECT_EQ(r.stats.aliasing, r.stats.measured) << "samples " << samples;
      EXPECT_DOUBLE_EQ(r.stats.fraction, 1.0);
      EXPECT_NEAR(r.stats.max_ratio, 1.02, 0.005);
    }
  }
  // PixelSamples matter: what aliases at 1 sample per pixel does not at 2.
  StripeScene one(1.5 * threshold(1), 1), two(1.5 * threshold(1), 2);
  EXPECT_DOUBLE_EQ(one.analyse("x").stats.fraction, 1.0);
  EXPECT_EQ(two.analyse("x").stats.aliasing, 0u);
}

TEST(ViewerAliasing, ChangesPerMicropolygonAndPixelAreSlDerivatives) {
  const double f = 100.0;
  StripeScene sc(f, 1);
  const AliasReport& r = sc.analyse("x");
  // 256 micropolygons across s in [0, 1]: x changes by at most 2 sin(f / 512) per micropolygon
  // along u, nothing along v; per pixel (0.1875 pixels per micropolygon) by that / 0.1875.
  const double step = 2 * std::sin(f / 512.0);
  EXPECT_NEAR(r.stats.max_change_u, step, 1e-3 * step);
  EXPECT_NEAR(r.stats.max_change_v, 0.0, 1e-6);
  EXPECT_NEAR(r.stats.max_change_pixel, step / (kQuadPixels / 256.0),
              2e-3 * step / (kQuadPixels / 256.0));
  // Along u: f / 512 / (2π) cycles per micropolygon.
  ASSERT_FALSE(r.grids.empty());
  const AliasGrid& g = r.grids[0];
  EXPECT_NEAR(g.ku[std::size_t(g.nu * 8 + 8)], f / 256.0 / (2 * kPi), 1e-4);
  EXPECT_NEAR(g.kv[std::size_t(g.nu * 8 + 8)], 0.0, 1e-4);
}

TEST(ViewerAliasing, SpectrumPowerLiesInsideTheLimitBelowAndOutsideAbove) {
  // One 257 x 65 grid (a spectrum's resolution is one over the grid's size).
  const double f0 = threshold(1);
  StripeScene below(0.8 * f0, 1, 0.0625, 16384), above(1.25 * f0, 1, 0.0625, 16384);
  const AliasReport& a = below.analyse("Ci", true);
  const AliasReport& b = above.analyse("Ci", true);
  EXPECT_EQ(a.channels, 3);
  EXPECT_LT(a.spectrum.power_beyond, 0.05);
  EXPECT_GT(b.spectrum.power_beyond, 0.9);
  EXPECT_EQ(b.stats.aliasing, b.stats.measured);
  // The limit: half a cycle per pixel along u is 0.5 * 0.1875 cycles per micropolygon.
  ASSERT_TRUE(a.spectrum.has_limit);
  EXPECT_NEAR(std::fabs(a.spectrum.limit[0]), 0.5 * kQuadPixels / 256.0, 1e-3);
  // The peak of the spectrum sits at the stripes' frequency.
  const AliasSpectrum& sp = a.spectrum;
  int peak = 0;
  for (int i = 0; i < sp.size * sp.size; ++i)
    if (sp.power[std::size_t(i)] > sp.power[std::size_t(peak)]) peak = i;
  const double ku = std::fabs(double(peak % sp.size - sp.size / 2) / sp.size);
  EXPECT_NEAR(ku, 0.8 * f0 / 256.0 / (2 * kPi), 1.0 / sp.size);
  const RgbaImage img = spectrum_image(sp, 128);
  EXPECT_EQ(img.width, 128);
  // The state JSON carries the statistics.
  const auto state = nlohmann::json::parse(above.session.state_json());
  EXPECT_EQ(state["aliasing"]["var"], "Ci");
  EXPECT_DOUBLE_EQ(state["aliasing"]["fraction"].get<double>(), 1.0);
  EXPECT_EQ(state["aliasing"]["pixel_samples"][0], 1.0);
}

TEST(ViewerAliasing, ACoarseGridIsReportedAsGridLimited) {
  // ShadingRate 16: micropolygons of 4 pixels at most, diced in powers of two: 48 / 16 = 3
  // pixels along u, 16 / 4 = 4 along v. Their Nyquist limit (1/8 cycle per pixel) is below the
  // pixel sampling's (1 cycle per pixel at 2 samples).
  StripeScene sc(5.0, 2, 16.0);
  const AliasReport& r = sc.analyse("x");
  EXPECT_GT(r.stats.measured, 0u);
  EXPECT_EQ(r.stats.grid_limited, r.stats.measured);
  EXPECT_NEAR(r.stats.grid_nyquist, 0.5 / 4.0, 1e-4);
  EXPECT_EQ(r.stats.aliasing, 0u);
}

TEST(ViewerAliasing, AnErrorIsReportedNotFatal) {
  StripeScene sc(10.0, 1);
  sc.session.set_breakpoint(5);
  ASSERT_TRUE(sc.session.run());
  EXPECT_FALSE(sc.session.analyse_aliasing("nosuch"));
  EXPECT_FALSE(sc.session.aliasing().has_value());
  EXPECT_FALSE(sc.session.aliasing_error().empty());
  const auto state = nlohmann::json::parse(sc.session.state_json());
  EXPECT_EQ(state["aliasing"]["var"], "nosuch");
}

TEST(ViewerRange, OutOfRangePointsAreCountedAndRunToRangeStopsAtTheWrite) {
  StripeScene sc(10.0, 1);
  sc.session.set_breakpoint(5);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_TRUE(sc.session.set_range_check("x", -0.5f, 0.5f)) << sc.log();
  std::vector<GridValues> s;
  std::string error;
  ASSERT_TRUE(sc.session.read("s", s, error)) << error;
  std::size_t expected = 0;
  for (const GridValues& g : s)
    for (int p = 0; p < g.npoints(); ++p)
      expected += std::fabs(std::sin(g.value(p, 0) * 10.0f)) > 0.5f;
  ASSERT_GT(expected, 100u);
  const Inspector* in = sc.session.find_inspector("x");
  ASSERT_NE(in, nullptr);
  EXPECT_EQ(in->stats.out_of_range, expected);
  auto state = nlohmann::json::parse(sc.session.state_json());
  EXPECT_EQ(state["inspectors"][0]["out_of_range"], expected);
  EXPECT_EQ(state["inspectors"][0]["range"][1], 0.5);

  // From the start: the stop is just after the instruction that writes x (line 4), at the
  // points of the first grid where |sin(10 s)| > 0.5.
  ASSERT_TRUE(sc.session.reset());
  sc.session.clear_breakpoints();
  ASSERT_TRUE(sc.session.run_to_range("x")) << sc.log();
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Range);
  const auto& fault = sc.session.fault();
  ASSERT_TRUE(fault.has_value());
  EXPECT_TRUE(fault->range);
  EXPECT_EQ(fault->line, 4);
  EXPECT_EQ(fault->variable, "x");
  std::vector<int> points;
  const GridValues& g0 = s[std::size_t(fault->grid)];
  for (int p = 0; p < g0.npoints(); ++p)
    if (std::fabs(std::sin(g0.value(p, 0) * 10.0f)) > 0.5f) points.push_back(p);
  EXPECT_EQ(fault->points, points);
  ASSERT_EQ(fault->operands.size(), 1u);
  EXPECT_GT(std::fabs(fault->operands[0].values.at(0)), 0.5f);
  state = nlohmann::json::parse(sc.session.state_json());
  EXPECT_EQ(state["status"], "range");
  EXPECT_EQ(state["fault"]["kind"], "range");
  // Nothing writes x again: the next run goes to the end.
  ASSERT_TRUE(sc.session.run_to_range("x"));
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished);
  // Without a range check there is nothing to run to.
  EXPECT_FALSE(sc.session.run_to_range("s"));
  EXPECT_FALSE(sc.session.set_range_check("x", 1.0f, 0.0f));
}
