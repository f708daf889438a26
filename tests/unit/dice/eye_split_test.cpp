// Eye splits: a ground plane that runs from in front of the camera through the near plane to
// behind the eye (the floor of nearly every exported scene). Pieces reaching nearer than the
// eye-split plane (half the near distance) are split until they are behind the near plane
// (culled) or wholly beyond the eye-split plane (diced; the hider clips samples nearer than
// the near plane). Pieces still crossing at the eye-split limit are culled. Before, pieces
// straddling the near plane itself could never be diced: past the eye-split limit they split
// on to the 96-level limit, and the render never finished (15 GB within minutes).
#include <gtest/gtest.h>

#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;

namespace {

struct Rendered {
  std::string log;
  double alpha_sum = 0;
  std::vector<double> row_alpha;
  RenderStats stats;
};

Rendered render_floor(const char* clipping) {
  std::string rib = std::string(R"(
    Format 64 64 1
    Projection "perspective" "fov" 90
    PixelSamples 4 4
    PixelFilter "box" 1 1
    ShadingRate 1
    )") + clipping + R"(
    WorldBegin
      Surface "constant"
      Patch "bilinear" "P" [-10 -1 -10  10 -1 -10  -10 -1 10  10 -1 10]
    WorldEnd)";
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  SceneBuilder builder(sink, [&](Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(rib, "floor.rib", builder, sink);
  Rendered out;
  if (scenes.size() != 1) {
    ADD_FAILURE() << sink.text();
    return out;
  }
  ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  Renderer r(scenes[0], lib, sink);
  EXPECT_TRUE(r.prepare());
  Framebuffer fb(scenes[0].options.hider, {});
  EXPECT_TRUE(r.render(fb, RenderOptions{})) << sink.text();
  out.row_alpha.assign(64, 0.0);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) out.row_alpha[size_t(y)] += fb.rgba()[size_t(y * 64 + x) * 4 + 3];
  for (double a : out.row_alpha) out.alpha_sum += a;
  out.stats = r.stats();
  out.log = sink.text();
  return out;
}

}  // namespace

// The floor (y = -1) is seen at screen heights -1/z: from the frame's bottom edge (z = 1) up to
// -0.1 (its far edge, z = 10), 0.9 of the half frame: 0.45 · 64 rows of 64 pixels.
TEST(DiceEyeSplit, FloorThroughTheEyeRendersWithBoundedSplits) {
  Rendered r = render_floor("Clipping 0.2 100");
  EXPECT_NEAR(r.alpha_sum, 0.45 * 64 * 64, 64.0);
  EXPECT_LT(r.stats.splits, 200000u);
}

// Near plane at z = 2 crosses the visible floor at screen height -0.5: rows below it are clipped,
// so the floor covers screen heights (-0.5, -0.1): 0.2 · 64 rows. The pieces that straddle the
// near plane on screen are diced and clipped per sample, not lost.
TEST(DiceEyeSplit, NearPlaneAcrossTheVisibleFloorClipsPerSample) {
  Rendered r = render_floor("Clipping 2 100");
  EXPECT_NEAR(r.alpha_sum, 0.2 * 64 * 64, 64.0);
  // Rows wholly between the near line (row 48) and the far edge (row 35) are fully covered.
  for (int y = 37; y <= 46; ++y) EXPECT_NEAR(r.row_alpha[size_t(y)], 64.0, 1e-3) << "row " << y;
  for (int y = 50; y < 64; ++y) EXPECT_EQ(r.row_alpha[size_t(y)], 0.0) << "row " << y;
  EXPECT_LT(r.stats.splits, 200000u);
}

// Option "limits" "eyesplits": with 2, the floor's first two eye splits leave quadrants that
// are behind the near plane (culled) or still reach nearer than the eye-split plane: culled at
// the limit, so nothing of the floor is left, and the warning says why and what to change.
// The default loses only slivers wholly behind the near plane, and says nothing.
TEST(DiceEyeSplit, EyesplitsOptionBoundsTheSplitsAndWarnsWhenGeometryIsLost) {
  Rendered two = render_floor("Clipping 0.2 100\nOption \"limits\" \"eyesplits\" [2]");
  EXPECT_EQ(two.alpha_sum, 0.0);
  EXPECT_NE(two.log.find("culled after 2 eye splits"), std::string::npos) << two.log;
  EXPECT_NE(two.log.find("floor.rib:11:"), std::string::npos) << two.log;  // the Patch
  Rendered six = render_floor("Clipping 0.2 100\nOption \"limits\" \"eyesplits\" 6");
  EXPECT_GT(six.alpha_sum, 0.0);
  EXPECT_LT(six.alpha_sum, 0.45 * 64 * 64 - 64.0);  // the nearest rows are lost
  EXPECT_NE(six.log.find("culled after 6 eye splits"), std::string::npos) << six.log;
  Rendered def = render_floor("Clipping 0.2 100");
  EXPECT_EQ(def.log.find("eye splits"), std::string::npos) << def.log;
}

