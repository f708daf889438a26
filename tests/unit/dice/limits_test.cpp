// Absurd input ends in a clear message, never in a crash, an out-of-memory or hours of work: a
// Format whose framebuffer cannot fit, and a shader loop that would never end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dice/frame.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;
namespace fs = std::filesystem;

namespace {

struct Rendered {
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  std::unique_ptr<Framebuffer> fb;
  bool ok = false;
};

std::unique_ptr<Rendered> render(const std::string& rib, const std::string& shader_dir) {
  auto r = std::make_unique<Rendered>();
  SceneBuilder builder(r->sink, [&](Scene& s) { r->scenes.push_back(std::move(s)); });
  ribparse::parse_string(rib, "limits.rib", builder, r->sink);
  if (r->scenes.size() != 1) return r;
  ShaderLibrary lib(r->sink, {shader_dir, BUFFY_SHADER_DIR});
  Renderer renderer(r->scenes[0], lib, r->sink);
  renderer.prepare();
  r->fb = std::make_unique<Framebuffer>(r->scenes[0].options.hider, std::vector<AovSpec>{});
  RenderOptions ro;
  ro.threads = 2;
  r->ok = renderer.render(*r->fb, ro);
  return r;
}

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(DiceLimits, AbsurdFormatIsRefusedBeforeAllocating) {
  ribparse::CollectingSink sink;
  ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  std::vector<std::string> messages;
  std::vector<FrameResult> results;
  FrameSettings settings;
  settings.message = [&](const std::string& m) { messages.push_back(m); };
  const fs::path out = fs::temp_directory_path() / ("buffy_limits_" + std::to_string(getpid()) + ".tif");
  SceneBuilder builder(sink, [&](Scene& s) { results.push_back(render_frame(s, lib, sink, settings)); });
  ribparse::parse_string("Format 1000000000 1000000000 1\nDisplay \"" + out.string() +
                             "\" \"file\" \"rgba\"\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n",
                         "format.rib", builder, sink);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].written);
  EXPECT_TRUE(results[0].errors);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("1000000000x1000000000 pixels"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("CropWindow"), std::string::npos) << messages[0];
  EXPECT_FALSE(fs::exists(out));
}

TEST(DiceLimits, RunawayShaderStopsOnceAndFallsBackToTheDefaultSurface) {
  // A loop of 10^12 iterations under a budget of 10^5 instructions: the first grid(s) to run it
  // report the budget, the shader is not run again this frame (one warning), and every grid of
  // the sphere is shaded by the default surface, so the image equals the sphere without a shader.
  const fs::path dir = fs::temp_directory_path() / ("buffy_runaway_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "spin.sl") << "surface spin() {\n"
                                    "  float i, x = 0;\n"
                                    "  for (i = 0; i < 1e12; i += 1) x += 1;\n"
                                    "  Ci = color(x);\n"
                                    "}\n";
  const std::string head = R"(Format 48 48 1
    Option "limits" "shaderinstructions" [100000]
    Option "limits" "gridsize" [16]
    WorldBegin
    Translate 0 0 4
  )";
  auto runaway = render(head + "Surface \"spin\"\nSphere 1 -1 1 360\nWorldEnd\n", dir.string());
  auto plain = render(head + "Sphere 1 -1 1 360\nWorldEnd\n", dir.string());
  fs::remove_all(dir);
  ASSERT_TRUE(runaway->fb && plain->fb);
  const std::string text = runaway->sink.text();
  EXPECT_FALSE(runaway->ok);  // the budget errors are errors of the frame
  EXPECT_EQ(occurrences(text, "is not run again this frame"), 1u) << text;
  const size_t budget_errors = occurrences(text, "instruction budget of 100000 exceeded");
  EXPECT_GE(budget_errors, 1u) << text;
  EXPECT_LE(budget_errors, 2u) << text;  // at most one grid per render thread
  EXPECT_NE(text.find("spin.sl:3:"), std::string::npos) << text;  // where the loop is
  ASSERT_EQ(runaway->fb->rgba().size(), plain->fb->rgba().size());
  EXPECT_EQ(runaway->fb->rgba(), plain->fb->rgba());
}

TEST(DiceLimits, AShadersRunTimeWarningIsReportedOncePerFrameNotOncePerThread) {
  // Every render thread has its own shading engine, and the VM warns once per engine: the
  // frame's sink passes the same warning (same place, same text) on once.
  const fs::path dir = fs::temp_directory_path() / ("buffy_warn_once_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "past_end.sl") << "surface past_end() {\n"
                                        "  float a[3] = {1, 2, 3};\n"
                                        "  Ci = a[5 + 0 * s];\n"
                                        "}\n";
  auto r = render("Format 48 48 1\nOption \"limits\" \"gridsize\" [16]\nWorldBegin\nTranslate 0 0 4\n"
                  "Surface \"past_end\"\nSphere 1 -1 1 360\nWorldEnd\n",
                  dir.string());
  fs::remove_all(dir);
  const std::string text = r->sink.text();
  EXPECT_EQ(occurrences(text, "index 5 out of range [0,2] for 'a'"), 1u) << text;
  EXPECT_NE(text.find("past_end.sl:3:"), std::string::npos) << text;
}

TEST(DiceLimits, AbsurdShadingRateIsClampedWithAWarning) {
  // ShadingRate 1e-9 asks for 10^9 micropolygons per pixel. The rate is clamped to 1e-3 (one
  // warning naming the line) and the frame renders without errors.
  auto r = render("Format 8 8 1\nPixelSamples 1 1\nProjection \"orthographic\"\nWorldBegin\n"
                  "Translate 0 0 5\nShadingRate 1e-9\nSphere 0.5 -0.5 0.5 360\nWorldEnd\n",
                  BUFFY_SHADER_DIR);
  ASSERT_TRUE(r->ok);
  const std::string text = r->sink.text();
  EXPECT_EQ(occurrences(text, "ShadingRate 1e-09 is below 0.001"), 1u) << text;
  EXPECT_NE(text.find("limits.rib:6"), std::string::npos) << text;
  EXPECT_EQ(r->sink.errors(), 0) << text;
}
