// Dtime(x) through whole frames: a shader calling it sees a moving grid at its first and last
// motion times (a time twin, docs/dice.md), so Dtime(P) equals dPdtime, Dtime of a nonlinear
// function of P equals that function's change along the motion (computed per point from P and
// dPdtime), Du/Dv stay right on the doubled grid, and a static object gets 0. Values are read
// back as AOVs of the shader's output variables over fully covered pixels.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "dice/output/framebuffer.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

namespace fs = std::filesystem;
using namespace dice;

namespace {

// dp = Dtime(P) against ref = dPdtime; df = Dtime(f) against dfref, f's change from P to the
// point's position one motion span later (P + dPdtime * dtime, with the shutter = the motion
// span); dvv = Dv(v), 1 wherever the derivative is taken within one time of the twin.
const char* kProbe = R"(
float f(point p) { return p[0] * p[0] + sin(3 * p[1]) + p[0] * p[2]; }
surface dtime_probe(output varying vector dp = 0; output varying vector ref = 0;
                    output varying float df = 0; output varying float dfref = 0;
                    output varying float dvv = 0) {
  dp = Dtime(P);
  ref = dPdtime;
  float here = f(P);
  df = Dtime(here);
  dfref = dtime > 0 ? (f(P + dPdtime * dtime) - here) / dtime : 0;
  dvv = Dv(v);
  Ci = Cs; Oi = Os;
})";

class DiceDtime : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("buffy_dtime_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "dtime_probe.sl") << kProbe;
    lib_ = std::make_unique<ShaderLibrary>(
        sink_, std::vector<std::string>{BUFFY_SHADER_DIR, dir_.string()});
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::unique_ptr<Framebuffer> render(const std::string& world) {
    const std::string rib = R"(Format 48 48 1
PixelSamples 2 2
PixelFilter "box" 1 1
Projection "orthographic"
ScreenWindow -2 2 -2 2
Shutter 0 1
WorldBegin
Translate 0 0 5
Surface "dtime_probe"
)" + world + "\nWorldEnd\n";
    std::unique_ptr<Framebuffer> fb;
    SceneBuilder builder(sink_, [&](Scene& s) {
      Renderer r(s, *lib_, sink_);
      EXPECT_TRUE(r.prepare());
      fb = std::make_unique<Framebuffer>(
          s.options.hider,
          std::vector<AovSpec>{{"dp", 3}, {"ref", 3}, {"df", 1}, {"dfref", 1}, {"dvv", 1}});
      EXPECT_TRUE(r.render(*fb, RenderOptions{})) << sink_.text();
    });
    builder.set_rib_path((dir_ / "test.rib").string());
    ribparse::parse_string(rib, "test.rib", builder, sink_);
    EXPECT_EQ(sink_.count(ribparse::Severity::Error), 0u) << sink_.text();
    return fb;
  }

  // Calls f(x, y) for every pixel the object covers completely.
  template <typename F>
  int for_covered(const Framebuffer& fb, F&& f) {
    int n = 0;
    for (int y = 0; y < fb.height(); ++y)
      for (int x = 0; x < fb.width(); ++x)
        if (fb.rgba_at(x, y)[3] > 0.999f) f(x, y), ++n;
    return n;
  }

  ribparse::CollectingSink sink_;
  fs::path dir_;
  std::unique_ptr<ShaderLibrary> lib_;
};

// A sphere of radius 1 moving by (0.6, 0.3, 0.4) over the shutter: dPdtime is that vector at
// every point, and Dtime(P) must be too.
const char* kMovingSphere = R"(
MotionBegin [0 1]
  Translate 0 0 0
  Translate 0.6 0.3 0.4
MotionEnd
Sphere 1 -1 1 360)";

}  // namespace

TEST_F(DiceDtime, DtimeOfPEqualsdPdtimeOnAMovingSphere) {
  auto fb = render(kMovingSphere);
  ASSERT_TRUE(fb);
  const int n = for_covered(*fb, [&](int x, int y) {
    for (int c = 0; c < 3; ++c) {
      const float want[3] = {0.6f, 0.3f, 0.4f};
      EXPECT_NEAR(fb->aov_at(1, c, x, y), want[c], 1e-4) << x << "," << y;
      EXPECT_NEAR(fb->aov_at(0, c, x, y), fb->aov_at(1, c, x, y), 1e-4)
          << x << "," << y << " c" << c;
    }
  });
  EXPECT_GT(n, 150);  // the pixels covered over the whole shutter (about 260)
}

TEST_F(DiceDtime, DtimeOfANonlinearFunctionFollowsTheMotion) {
  auto fb = render(kMovingSphere);
  ASSERT_TRUE(fb);
  double mag = 0;
  const int n = for_covered(*fb, [&](int x, int y) {
    EXPECT_NEAR(fb->aov_at(2, 0, x, y), fb->aov_at(3, 0, x, y), 1e-3) << x << "," << y;
    mag += std::fabs(fb->aov_at(3, 0, x, y));
    // Dv(v) = 1 within each time of the doubled grid (no difference across its seam).
    EXPECT_NEAR(fb->aov_at(4, 0, x, y), 1.0f, 1e-3) << x << "," << y;
  });
  ASSERT_GT(n, 150);
  EXPECT_GT(mag / n, 0.2);  // the reference is far from 0: a Dtime of 0 fails
}

TEST_F(DiceDtime, DtimeIsZeroOnAStaticObject) {
  auto fb = render("Sphere 1 -1 1 360");
  ASSERT_TRUE(fb);
  const int n = for_covered(*fb, [&](int x, int y) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(fb->aov_at(0, c, x, y), 0.0f);
    EXPECT_EQ(fb->aov_at(2, 0, x, y), 0.0f);
    EXPECT_NEAR(fb->aov_at(4, 0, x, y), 1.0f, 1e-3);
  });
  EXPECT_GT(n, 300);
}
