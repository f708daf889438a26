// The fixture of the ray-tracing tests (rays_test.cpp, area_lights_test.cpp): shaders written to
// a fresh directory, a RIB rendered with the standard shaders, an orthographic 64 x 64 view.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dice/output/framebuffer.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

namespace fs = std::filesystem;
using namespace dice;

namespace rays_test {

class DiceRays : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("buffy_rays_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  void shader(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / (name + ".sl")) << text;
  }

  // Renders the RIB's (last) frame with `threads` threads into a fresh framebuffer.
  std::unique_ptr<Framebuffer> render(const std::string& rib, int threads = 0, std::string* log = nullptr) {
    ribparse::CollectingSink sink;
    ShaderLibrary lib(sink, std::vector<std::string>{BUFFY_SHADER_DIR, dir_.string()});
    std::unique_ptr<Framebuffer> fb;
    SceneBuilder builder(sink, [&](Scene& s) {
      Renderer r(s, lib, sink);
      EXPECT_TRUE(r.prepare());
      fb = std::make_unique<Framebuffer>(s.options.hider, std::vector<AovSpec>{});
      RenderOptions ro;
      ro.threads = threads;
      EXPECT_TRUE(r.render(*fb, ro)) << sink.text();
    });
    builder.set_rib_path((dir_ / "test.rib").string());
    ribparse::parse_string(rib, "test.rib", builder, sink);
    if (log) *log = sink.text();
    EXPECT_TRUE(fb);
    return fb;
  }

  fs::path dir_;
};

// An orthographic 64 x 64 view of [-2, 2]^2, one sample per pixel, box filter.
inline constexpr const char* kOrtho = R"(Format 64 64 1
PixelSamples 1 1
PixelFilter "box" 1 1
Projection "orthographic"
ScreenWindow -2 2 -2 2
)";

}  // namespace rays_test

using rays_test::DiceRays;
using rays_test::kOrtho;
