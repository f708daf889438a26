// The session over every shader of one object (data/dbg_stages.rib): displacement, a surface
// with an illuminance loop and output varyings, two lights (one the named handle "key") and an
// atmosphere. Stepping into the light from illuminance, into the displacement and the
// atmosphere, breakpoints in the light's source, and the debugger's values against the render:
// `lit` read at the end of the surface equals the AOV `buffy render` writes. And conditions in a
// header a surface and its light share (data/dbg_shared.rib).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "viewer/debug_session.h"
#include "viewer/scene_engine.h"

using namespace buffy::viewer;

namespace {

const std::string kData = std::string(VIEWER_TEST_DATA);
const std::string kScene = kData + "/dbg_stages.rib";

// Lines of the shaders in data/ (kept in step with the files).
constexpr int kLitIlluminance = 5;  // dbg_lit.sl: illuminance(P, Nf, PI / 2) {
constexpr int kLitAfterLoop = 9;    // dbg_lit.sl: lit = comp(sum, 0);
constexpr int kLitEnd = 12;         // dbg_lit.sl: Oi = Os;
constexpr int kKeyD2 = 4;           // dbg_key.sl: float d2 = L . L;
constexpr int kKeyCl = 5;           // dbg_key.sl: Cl = intensity * lightcolor / d2;
constexpr int kHazeK = 4;           // dbg_haze.sl: float k = 1 - exp(-density * d);
constexpr int kSharedF = 4;         // dbg_shared.h: float f = 1 / (1 + d * d);

struct Stages {
  std::vector<std::string> messages;
  DebugSession session{make_scene_engine(nullptr), [this](const std::string& m) { messages.push_back(m); }};
  explicit Stages(const std::string& scene = kScene) {
    EXPECT_TRUE(session.open(scene)) << log();
    session.wait_render();
    EXPECT_TRUE(session.select_named("ball")) << log();
  }
  std::string log() const {
    std::string s;
    for (const auto& m : messages) s += m + "\n";
    return s;
  }
  std::vector<GridValues> read(const std::string& name, int frame = 0) {
    std::vector<GridValues> grids;
    std::string error;
    EXPECT_TRUE(session.read_in_frame(name, grids, error, frame)) << name << ": " << error;
    return grids;
  }
  std::string file() const { return std::filesystem::path(session.location().file).filename().string(); }
  nlohmann::json state() const { return nlohmann::json::parse(session.state_json()); }
};

}  // namespace

// The debug run starts in the displacement (the render's first stage), and a step at its end
// goes on into the surface of the same grid.
TEST(ViewerStages, StartsInTheDisplacementThenTheSurface) {
  Stages sc;
  ASSERT_TRUE(sc.session.debugging()) << sc.log();
  EXPECT_EQ(sc.file(), "dbg_bumps.sl");
  ASSERT_FALSE(sc.session.stack_shaders().empty());
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_bumps displacement");
  EXPECT_EQ(sc.session.where(), "dbg_bumps displacement (line 3)");
  // h = Km * sin(s * freq * 2 pi) over the grid, from s read at the same stop.
  ASSERT_TRUE(sc.session.step_line());
  EXPECT_EQ(sc.session.location().line, 4);
  const auto h = sc.read("h"), s = sc.read("s");
  int checked = 0;
  for (std::size_t g = 0; g < h.size(); ++g)
    for (int i = 0; i < h[g].npoints(); ++i) {
      if (!h[g].is_active(i)) continue;
      EXPECT_NEAR(h[g].value(i, 0), 0.04f * std::sin(s[g].value(i, 0) * 5.0f * 2.0f * float(M_PI)), 1e-6f);
      ++checked;
    }
  EXPECT_GT(checked, 100);
  // Out of the displacement: a step at its end stops at the surface's first line.
  for (int k = 0; k < 4 && sc.file() == "dbg_bumps.sl"; ++k) ASSERT_TRUE(sc.session.step_line());
  EXPECT_EQ(sc.file(), "dbg_lit.sl") << sc.session.location().file;
  EXPECT_EQ(sc.session.location().line, 3);
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_lit surface");
}

// Step into at the illuminance line opens the light: its source, its frames on top of the
// surface's, its variables on the surface's grid (Ps is the surface's P there).
TEST(ViewerStages, StepIntoTheLightFromIlluminance) {
  Stages sc;
  sc.session.set_breakpoint(kLitIlluminance);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.file(), "dbg_lit.sl");
  ASSERT_EQ(sc.session.location().line, kLitIlluminance);
  const auto surface_P = sc.read("P");
  // The loop runs the lights in order: the ambient light (handle 1) first (the VM runs it to
  // learn it is ambient), then the key light.
  ASSERT_TRUE(sc.session.step_line()) << sc.log();
  EXPECT_EQ(sc.file(), "ambientlight.sl");
  ASSERT_FALSE(sc.session.stack_shaders().empty());
  EXPECT_EQ(sc.session.stack_shaders().front(), "ambientlight light '1'");
  // Its end returns to the illuminance line, and the next step enters the key light.
  for (int k = 0; k < 10 && sc.file() != "dbg_key.sl"; ++k) {
    ASSERT_TRUE(sc.session.step_line()) << sc.log();
    if (sc.file() == "dbg_lit.sl") {
      EXPECT_EQ(sc.session.location().line, kLitIlluminance);
    } else if (sc.file() != "dbg_key.sl") {
      EXPECT_EQ(sc.file(), "ambientlight.sl");
    }
  }
  ASSERT_EQ(sc.file(), "dbg_key.sl") << sc.session.location().file;
  EXPECT_EQ(sc.session.location().line, 3);
  ASSERT_GE(sc.session.call_stack().size(), 2u);
  EXPECT_EQ(sc.session.stack_shaders()[0], "dbg_key light 'key'");
  EXPECT_EQ(sc.session.stack_shaders().back(), "dbg_lit surface");
  const nlohmann::json st = sc.state();
  EXPECT_EQ(st["where"], "dbg_lit surface > dbg_key light 'key' (line " + std::to_string(sc.session.location().line) + ")");
  EXPECT_EQ(st["stack_shaders"][0], "dbg_key light 'key'");
  // The outer frame is the surface at its illuminance.
  const std::vector<FrameInfo> frames = sc.session.frames();
  ASSERT_GE(frames.size(), 2u);
  EXPECT_EQ(std::filesystem::path(frames.back().file).filename(), "dbg_lit.sl");
  EXPECT_EQ(frames.back().line, kLitIlluminance);
  // Run to Cl's line: d2 = L.L with L = Ps - from, Ps the surface's P, from the light's position.
  for (int k = 0; k < 4 && sc.file() == "dbg_key.sl" && sc.session.location().line < kKeyCl; ++k)
    ASSERT_TRUE(sc.session.step_line());
  ASSERT_EQ(sc.file(), "dbg_key.sl");
  ASSERT_EQ(sc.session.location().line, kKeyCl);
  // The light's L is Ps - from, Ps the surface's P at its illuminance (the light runs on the
  // surface's grid); d2 = L.L.
  const auto L = sc.read("L"), d2 = sc.read("d2"), from = sc.read("from");
  const auto outer_P = sc.read("P", int(sc.session.call_stack().size()) - 1);  // the surface frame
  ASSERT_EQ(L.size(), surface_P.size());
  int checked = 0;
  for (std::size_t g = 0; g < L.size(); ++g)
    for (int i = 0; i < L[g].npoints(); ++i) {
      if (!d2[g].is_active(i)) continue;
      float ref = 0;
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(outer_P[g].value(i, c), surface_P[g].value(i, c));
        const float l = surface_P[g].value(i, c) - from[g].value(from[g].npoints() == 1 ? 0 : i, c);
        EXPECT_NEAR(L[g].value(i, c), l, 1e-5f) << "grid " << g << " point " << i;
        ref += l * l;
      }
      EXPECT_NEAR(d2[g].value(i, 0), ref, 1e-5f * ref) << "grid " << g << " point " << i;
      ++checked;
    }
  EXPECT_GT(checked, 100);
  // The light's origin is "shader" space's (0,0,0): the camera-space position of Translate -2 2 -3.
  EXPECT_NEAR(from[0].value(0, 0), -2.0f, 1e-5f);
  EXPECT_NEAR(from[0].value(0, 1), 2.0f, 1e-5f);
  EXPECT_NEAR(from[0].value(0, 2), 2.0f, 1e-5f);
  // Step out: back in the surface, at its illuminance.
  ASSERT_TRUE(sc.session.step_out());
  EXPECT_EQ(sc.file(), "dbg_lit.sl");
  EXPECT_EQ(sc.session.location().line, kLitIlluminance);
  EXPECT_EQ(sc.session.stack_shaders().size(), 1u);
}

// Step over the illuminance line does not stop in the light; a breakpoint in the light's
// source does, when the surface's illuminance runs it.
TEST(ViewerStages, BreakpointInTheLightsSource) {
  Stages sc;
  sc.session.set_breakpoint(kLitIlluminance);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_TRUE(sc.session.step_over());
  EXPECT_EQ(sc.file(), "dbg_lit.sl");
  EXPECT_GT(sc.session.location().line, kLitIlluminance);
  sc.session.clear_breakpoints();
  sc.session.set_breakpoint(kKeyD2, {}, 0, "dbg_key.sl");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Breakpoint);
  EXPECT_EQ(sc.file(), "dbg_key.sl");
  EXPECT_EQ(sc.session.location().line, kKeyD2);
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_key light 'key'");
  // Continue: the light finishes, the surface and the atmosphere run to their end.
  sc.session.clear_breakpoints();
  ASSERT_TRUE(sc.session.continue_());
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished);
}

// A condition on a breakpoint in the light's source is an expression over the light's own
// variables (its local d2, its parameter intensity): giles compiles it against the light's
// Program, not the surface's (which has neither). A condition that never holds never stops there.
TEST(ViewerStages, ConditionOnABreakpointInTheLightsSource) {
  Stages sc;
  sc.session.set_breakpoint(kKeyCl, "d2 * intensity > 200 && intensity > 1", 0, "dbg_key.sl");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.session.stop_reason(), StopReason::Breakpoint) << sc.log();
  EXPECT_EQ(sc.file(), "dbg_key.sl");
  EXPECT_EQ(sc.session.location().line, kKeyCl);
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_key light 'key'");
  // The first grid stands where some active point meets the condition (intensity is 16).
  const auto d2 = sc.read("d2");
  ASSERT_FALSE(d2.empty());
  bool met = false;
  for (int i = 0; i < d2[0].npoints(); ++i)
    if (d2[0].is_active(i) && d2[0].value(i, 0) * 16 > 200) met = true;
  EXPECT_TRUE(met);
  // A watch there reads the light's variables too.
  std::vector<GridValues> w;
  std::string error;
  ASSERT_TRUE(sc.session.evaluate("d2 * intensity", w, error)) << error;
  ASSERT_EQ(w.size(), d2.size());
  for (int i = 0; i < d2[0].npoints(); ++i)
    if (d2[0].is_active(i)) {
      EXPECT_FLOAT_EQ(w[0].value(i, 0), d2[0].value(i, 0) * 16) << i;
    }

  sc.session.clear_breakpoints();
  sc.session.set_breakpoint(kKeyCl, "d2 * intensity < 0 && intensity > 1", 0, "dbg_key.sl");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished) << sc.log();
}

// After the surface, the atmosphere of the same grid: d = length(I) there.
TEST(ViewerStages, StepIntoTheAtmosphere) {
  Stages sc;
  sc.session.set_breakpoint(kHazeK, {}, 0, "dbg_haze.sl");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.file(), "dbg_haze.sl");
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_haze atmosphere");
  const auto d = sc.read("d"), I = sc.read("I");
  int checked = 0;
  for (std::size_t g = 0; g < d.size(); ++g)
    for (int i = 0; i < d[g].npoints(); ++i) {
      if (!d[g].is_active(i)) continue;
      const float x = I[g].value(i, 0), y = I[g].value(i, 1), z = I[g].value(i, 2);
      EXPECT_NEAR(d[g].value(i, 0), std::sqrt(x * x + y * y + z * z), 1e-5f);
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

// The debugger's grids are the renderer's: `lit` read in the debugger at the end of the
// surface equals the `lit` AOV `buffy render` writes, at pixels inside the ball. The scene
// samples each pixel once at its centre (PixelSamples 1 1, jitter 0, a 1x1 box filter) with
// ShadingInterpolation "constant", so a pixel's AOV is the value at the first corner (u, v) of
// the frontmost micropolygon covering its centre, a float written unquantized: the two must
// agree to float rounding (1e-6), which they only do if displacement, edge snapping, culling,
// I and the lights are the same in both.
TEST(ViewerStages, OutputReadAtTheEndEqualsTheRenderedAov) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(VIEWER_TEST_BINARY_DIR) / "aov_equality";
  fs::create_directories(dir);
  fs::copy(kData, dir, fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  const std::string cmd = std::string("cd '") + dir.string() + "' && '" + BUFFY_EXE + "' render dbg_stages.rib";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto in = OIIO::ImageInput::open((dir / "dbg_stages_lit.tif").string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec spec = in->spec();
  std::vector<float> aov(std::size_t(spec.width) * spec.height * spec.nchannels);
  ASSERT_TRUE(in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, aov.data()));
  in->close();

  Stages sc;
  sc.session.set_breakpoint(kLitEnd);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.file(), "dbg_lit.sl");
  ASSERT_EQ(sc.session.location().line, kLitEnd);
  const auto lit = sc.read("lit"), P = sc.read("P");
  ASSERT_FALSE(lit.empty());
  int compared = 0;
  double worst = 0;
  float lo = 1e30f, hi = -1e30f;
  for (int py = 20; py < 100; py += 7)
    for (int px = 40; px < 120; px += 7) {
      const float x = float(px) + 0.5f, y = float(py) + 0.5f;
      // The frontmost micropolygon whose triangles (i00 i10 i11, i00 i11 i01) hold the centre.
      float best_z = 1e30f, value = 0;
      bool edge = false;
      for (std::size_t g = 0; g < lit.size(); ++g) {
        const GridValues& G = lit[g];
        const auto rx = [&](int i) { return G.raster[std::size_t(i) * 2]; };
        const auto ry = [&](int i) { return G.raster[std::size_t(i) * 2 + 1]; };
        for (int v = 0; v + 1 < G.nv; ++v)
          for (int u = 0; u + 1 < G.nu; ++u) {
            const int i00 = v * G.nu + u, i10 = i00 + 1, i01 = i00 + G.nu, i11 = i01 + 1;
            for (const auto& t : {std::array<int, 3>{i00, i10, i11}, std::array<int, 3>{i00, i11, i01}}) {
              double w[3];
              for (int e = 0; e < 3; ++e) {
                const int a = t[std::size_t((e + 1) % 3)], b = t[std::size_t((e + 2) % 3)];
                w[e] = (double(rx(b)) - rx(a)) * (double(y) - ry(a)) - (double(ry(b)) - ry(a)) * (double(x) - rx(a));
              }
              const bool inside = (w[0] >= 0 && w[1] >= 0 && w[2] >= 0) || (w[0] <= 0 && w[1] <= 0 && w[2] <= 0);
              if (!inside) continue;
              const double area = std::fabs(w[0] + w[1] + w[2]);
              if (area == 0) continue;
              const double z = (std::fabs(w[0]) * P[g].value(t[0], 2) + std::fabs(w[1]) * P[g].value(t[1], 2) +
                                std::fabs(w[2]) * P[g].value(t[2], 2)) / area;
              if (z < best_z) {
                best_z = float(z);
                value = G.value(i00, 0);
                edge = std::min({std::fabs(w[0]), std::fabs(w[1]), std::fabs(w[2])}) < 1e-4 * area;
              }
            }
          }
      }
      if (best_z > 1e29f || edge) continue;  // background, or on an edge the hider may give either side
      const float rendered = aov[(std::size_t(py) * spec.width + px) * spec.nchannels];
      EXPECT_NEAR(rendered, value, 1e-6f) << "pixel " << px << " " << py;
      worst = std::max(worst, double(std::fabs(rendered - value)));
      lo = std::min(lo, value), hi = std::max(hi, value);
      ++compared;
    }
  EXPECT_GT(compared, 50);
  EXPECT_GT(hi - lo, 0.2f) << "the key light must light the ball unevenly for the comparison to mean something";
  RecordProperty("pixels_compared", compared);
  RecordProperty("worst_difference", std::to_string(worst));
}

// A breakpoint at a line of a header the surface and its light both include (dbg_shared.h): its
// condition compiles against each shader that has code there and binds to that shader's own
// variables. A condition on the light's parameter stops in the light, one on the surface's in
// the surface (the light ran the line first, but has no Kd); one that neither has is an error.
TEST(ViewerStages, ConditionAtALineOfAHeaderTwoShadersShare) {
  Stages sc(kData + "/dbg_shared.rib");
  sc.session.set_breakpoint(kSharedF, "intensity > 1 && d > 0", 0, "dbg_shared.h");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.session.stop_reason(), StopReason::Breakpoint) << sc.log();
  EXPECT_EQ(sc.file(), "dbg_shared.h");
  EXPECT_EQ(sc.session.location().line, kSharedF);
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_shared_light light 'key'");
  // d is the function's parameter as the light called it: the distance to the light.
  const auto d = sc.read("d"), L = sc.read("L");
  ASSERT_FALSE(d.empty());
  int checked = 0;
  for (int i = 0; i < d[0].npoints(); ++i)
    if (d[0].is_active(i)) {
      const float x = L[0].value(i, 0), y = L[0].value(i, 1), z = L[0].value(i, 2);
      EXPECT_NEAR(d[0].value(i, 0), std::sqrt(x * x + y * y + z * z), 1e-4f) << i;
      ++checked;
    }
  EXPECT_GT(checked, 0);

  sc.session.clear_breakpoints();
  sc.session.set_breakpoint(kSharedF, "Kd > 0.5", 0, "dbg_shared.h");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.session.stop_reason(), StopReason::Breakpoint) << sc.log();
  EXPECT_EQ(sc.file(), "dbg_shared.h");
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_shared_surf surface");

  sc.session.clear_breakpoints();
  sc.session.set_breakpoint(kSharedF, "intensity > 100", 0, "dbg_shared.h");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished) << sc.log();

  sc.session.clear_breakpoints();
  sc.session.set_breakpoint(kSharedF, "no_such_name > 1", 0, "dbg_shared.h");
  EXPECT_FALSE(sc.session.run());
  EXPECT_NE(sc.log().find("undeclared variable 'no_such_name'"), std::string::npos) << sc.log();

  // A condition on the formal `d` alone holds in both: the first stop is in the light.
  sc.messages.clear();
  sc.session.clear_breakpoints();
  sc.session.set_breakpoint(kSharedF, "d >= 0", 0, "dbg_shared.h");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.session.stop_reason(), StopReason::Breakpoint) << sc.log();
  EXPECT_EQ(sc.session.stack_shaders().front(), "dbg_shared_light light 'key'");
}
