// The frame driver (dice/frame.h): which files a frame writes, with which channels, and what
// is reported when a display cannot be made.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "dice/frame.h"
#include "dice/output/image_file.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;
namespace fs = std::filesystem;

namespace {
// Runs each frame of `rib` through render_frame inside a fresh folder; returns the folder.
struct FrameRun {
  ribparse::CollectingSink sink;
  std::vector<FrameResult> results;
  std::vector<std::string> messages;
  fs::path folder;
};

std::unique_ptr<FrameRun> run(const std::string& rib, const std::string& name, FrameSettings settings) {
  auto r = std::make_unique<FrameRun>();
  r->folder = fs::temp_directory_path() / ("buffy_frame_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(r->folder);
  fs::create_directories(r->folder);
  fs::path here = fs::current_path();
  fs::current_path(r->folder);
  ShaderLibrary lib(r->sink, {BUFFY_SHADER_DIR});
  SceneBuilder* builder_ptr = nullptr;
  settings.declared_components = [&](std::string_view n) { return builder_ptr->declared_components(n); };
  settings.message = [&](const std::string& m) { r->messages.push_back(m); };
  SceneBuilder builder(r->sink, [&](Scene& s) { r->results.push_back(render_frame(s, lib, r->sink, settings)); });
  builder_ptr = &builder;
  ribparse::parse_string(rib, "frame.rib", builder, r->sink);
  fs::current_path(here);
  return r;
}

int channels_of(const fs::path& file) {
  dice::ImageData image;
  std::string error;
  return dice::read_image(file.string(), image, error) ? image.channels : -1;
}

const char* kWorld = R"(
  WorldBegin
    Translate 0 0 5
    Surface "constant"
    Sphere 1 -1 1 360
  WorldEnd
)";
}  // namespace

TEST(DiceFrame, NoDisplayWritesTheDefaultFile) {
  FrameSettings s;
  s.default_display = "scene.tif";
  auto r = run(std::string("Format 32 24 1\n") + kWorld, "default", s);
  ASSERT_EQ(r->results.size(), 1u) << r->sink.text();
  EXPECT_TRUE(r->results[0].written);
  EXPECT_FALSE(r->results[0].errors);
  EXPECT_GT(r->results[0].stats.micropolygons, 0u);
  EXPECT_EQ(channels_of(r->folder / "scene.tif"), 4);  // rgba
}

TEST(DiceFrame, PrimaryOutputRenamesTheFirstDisplayOnly) {
  FrameSettings s;
  s.primary_output = "renamed.png";
  auto r = run(std::string("Format 32 24 1\nDisplay \"a.tif\" \"file\" \"rgb\"\n"
                           "Display \"+b.tif\" \"file\" \"z\"\n") + kWorld, "rename", s);
  ASSERT_EQ(r->results.size(), 1u) << r->sink.text();
  EXPECT_TRUE(r->results[0].written);
  EXPECT_FALSE(fs::exists(r->folder / "a.tif"));
  EXPECT_EQ(channels_of(r->folder / "renamed.png"), 3);
  EXPECT_EQ(channels_of(r->folder / "b.tif"), 1);
}

TEST(DiceFrame, ADisplayThatCannotBeMadeIsReportedAndTheOthersWritten) {
  FrameSettings s;
  auto r = run(std::string("Format 32 24 1\nDisplay \"a.tif\" \"file\" \"rgba\"\n"
                           "Display \"+b.tif\" \"file\" \"nosuchvariable\"\n") + kWorld, "bad", s);
  ASSERT_EQ(r->results.size(), 1u) << r->sink.text();
  EXPECT_FALSE(r->results[0].written);
  ASSERT_EQ(r->messages.size(), 1u);
  EXPECT_EQ(r->messages[0].rfind("display \"b.tif\": unknown output variable \"nosuchvariable\"", 0), 0u)
      << r->messages[0];
  EXPECT_EQ(channels_of(r->folder / "a.tif"), 4);
  EXPECT_FALSE(fs::exists(r->folder / "b.tif"));
}

// Exporters declare their AOVs with DisplayChannel (PRMan 13+, 3Delight, Aqsis 1.6+) instead of
// Declare: the Display that names the channel takes its type from there.
TEST(DiceFrame, DisplayChannelDeclaresTheChannelADisplayNames) {
  FrameSettings s;
  auto r = run(std::string("Format 32 24 1\nDisplay \"a.tif\" \"file\" \"rgba\"\n"
                           "DisplayChannel \"color Ci_diffuse\" \"string filter\" \"box\"\n"
                           "DisplayChannel \"varying float mask1\"\n"
                           "Display \"+d.tif\" \"file\" \"Ci_diffuse\"\n"
                           "Display \"+m.tif\" \"file\" \"mask1\"\n") + kWorld, "channel", s);
  ASSERT_EQ(r->results.size(), 1u) << r->sink.text();
  EXPECT_TRUE(r->results[0].written) << (r->messages.empty() ? "" : r->messages[0]);
  EXPECT_TRUE(r->messages.empty());
  EXPECT_EQ(r->sink.text().find("warning"), std::string::npos) << r->sink.text();
  EXPECT_EQ(channels_of(r->folder / "d.tif"), 3);
  EXPECT_EQ(channels_of(r->folder / "m.tif"), 1);
}

// Aqsis' example scenes pair a file display with a framebuffer display of the same name
// (Display "x.tif" "file" "rgba" + Display "+x.tif" "framebuffer" "rgb"). Headless, the
// framebuffer display is written as a file, but not over the one the file display wrote.
TEST(DiceFrame, AFramebufferDisplayDoesNotOverwriteTheFileDisplaysFile) {
  FrameSettings s;
  auto r = run(std::string("Format 32 24 1\nDisplay \"x.tif\" \"file\" \"rgba\"\n"
                           "Display \"+x.tif\" \"framebuffer\" \"rgb\"\n"
                           "Display \"+window\" \"framebuffer\" \"rgb\"\n") + kWorld, "fbsame", s);
  ASSERT_EQ(r->results.size(), 1u) << r->sink.text();
  EXPECT_TRUE(r->results[0].written);
  EXPECT_EQ(channels_of(r->folder / "x.tif"), 4);
  EXPECT_EQ(channels_of(r->folder / "window.tif"), 3);  // a framebuffer of its own name is written
}
