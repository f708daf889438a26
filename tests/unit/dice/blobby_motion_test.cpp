// Blobby deformation motion blur: `MotionBegin [0 1] Blobby ... Blobby ... MotionEnd` with the
// same code and other floats. A lone ellipsoid blob that moves (or grows) blurs as a Sphere of
// the same size under the same transform motion does; a blob whose samples agree renders as
// the static blob does.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;

namespace {

const char* kHeader = R"(
  Format 80 60 1
  Projection "perspective" "fov" 40
  PixelSamples 6 6
  PixelFilter "box" 1 1
  Shutter 0 1
  WorldBegin
    Translate 0 0 8
    Surface "constant"
)";

// The frame's alpha channel (empty on failure).
std::vector<float> render_alpha(const std::string& body, std::string* messages = nullptr) {
  const std::string rib = std::string(kHeader) + body + "\nWorldEnd\n";
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  SceneBuilder builder(sink, [&](Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(rib, "blobby_motion.rib", builder, sink);
  if (messages) *messages = sink.text();
  EXPECT_EQ(scenes.size(), 1u) << sink.text();
  if (scenes.empty()) return {};
  ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  Renderer r(scenes[0], lib, sink);
  EXPECT_TRUE(r.prepare()) << sink.text();
  Framebuffer fb(scenes[0].options.hider, {});
  EXPECT_TRUE(r.render(fb, RenderOptions{})) << sink.text();
  std::vector<float> a;
  for (size_t i = 3; i < fb.rgba().size(); i += 4) a.push_back(fb.rgba()[i]);
  return a;
}

struct Diff {
  double mean = 0, max = 0;
};
Diff diff(const std::vector<float>& a, const std::vector<float>& b) {
  Diff d;
  if (a.size() != b.size() || a.empty()) return {1e9, 1e9};
  for (size_t i = 0; i < a.size(); ++i) {
    const double e = std::fabs(double(a[i]) - double(b[i]));
    d.mean += e, d.max = std::max(d.max, e);
  }
  d.mean /= double(a.size());
  return d;
}

// An ellipsoid blob whose matrix scales by s and translates by (x, 0, 0): isolated, its level
// set is the sphere of radius s / 2 around (x, 0, 0).
std::string blob(float s, float x) {
  return "Blobby 1 [1001 0] [" + std::to_string(s) + " 0 0 0  0 " + std::to_string(s) +
         " 0 0  0 0 " + std::to_string(s) + " 0  " + std::to_string(x) + " 0 0 1] [\"\"]\n";
}

// Pixels whose alpha is strictly between 0 and 1.
int partial(const std::vector<float>& a) {
  int n = 0;
  for (float v : a) n += v > 0.02f && v < 0.98f;
  return n;
}

}  // namespace

TEST(DiceBlobbyMotion, MovingBlobBlursLikeAMovingSphere) {
  std::string log;
  const auto moving = render_alpha("MotionBegin [0 1]\n" + blob(2, -1.5f) + blob(2, 1.5f) + "MotionEnd", &log);
  EXPECT_EQ(log.find("error"), std::string::npos) << log;
  const auto sphere = render_alpha(
      "MotionBegin [0 1] Translate -1.5 0 0 Translate 1.5 0 0 MotionEnd\nSphere 1 -1 1 360");
  const auto still = render_alpha(blob(2, -1.5f));
  const Diff d = diff(moving, sphere);
  EXPECT_LT(d.mean, 0.002) << d.max;  // measured 0.0002-0.0003
  EXPECT_LT(d.max, 0.1);  // measured 0.056: two samples of 36
  // It does blur: a wide streak of partial coverage that the still blob does not have.
  EXPECT_GT(partial(moving), 3 * partial(still));
  EXPECT_GT(diff(moving, still).mean, 0.05);
}

TEST(DiceBlobbyMotion, GrowingBlobBlursLikeAGrowingSphere) {
  const auto growing = render_alpha("MotionBegin [0 1]\n" + blob(2, 0) + blob(4, 0) + "MotionEnd");
  const auto sphere = render_alpha("MotionBegin [0 1] Scale 1 1 1 Scale 2 2 2 MotionEnd\nSphere 1 -1 1 360");
  const auto small = render_alpha(blob(2, 0));
  const Diff d = diff(growing, sphere);
  EXPECT_LT(d.mean, 0.002) << d.max;  // measured 0.0002-0.0003
  EXPECT_LT(d.max, 0.1);  // measured 0.056: two samples of 36
  EXPECT_GT(diff(growing, small).mean, 0.05);
}

TEST(DiceBlobbyMotion, SamplesThatAgreeRenderAsTheStaticBlob) {
  const auto still = render_alpha(blob(2, 0.3f));
  const auto block = render_alpha("MotionBegin [0 1]\n" + blob(2, 0.3f) + blob(2, 0.3f) + "MotionEnd");
  const Diff d = diff(still, block);
  EXPECT_LT(d.mean, 1e-4);  // measured: identical
  EXPECT_LT(d.max, 0.03);
}

TEST(DiceBlobbyMotion, DifferentCodeInABlockUsesTheFirstSample) {
  std::string log;
  const auto a = render_alpha("MotionBegin [0 1]\n" + blob(2, 0) +
                                  "Blobby 2 [1001 0 1001 16 0 2 0 1] [2 0 0 0 0 2 0 0 0 0 2 0 0 0 0 1 "
                                  "2 0 0 0 0 2 0 0 0 0 2 0 1 0 0 1] [\"\"]\nMotionEnd",
                              &log);
  EXPECT_NE(log.find("its first sample is used"), std::string::npos) << log;
  const Diff d = diff(a, render_alpha(blob(2, 0)));
  EXPECT_EQ(d.max, 0.0);
}
