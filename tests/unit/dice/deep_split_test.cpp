// Splitting deeper than 40 levels: the piece key's path has 128 bits, the renderer splits up to
// 96 of them. A bilinear patch 6.4·10⁷ pixels wide seen through a 64-pixel window must split
// ~44 times before its pieces are diceable; at the old 40-level limit its pieces were diced as
// they were, into grids clamped to the grid size (micropolygons of ~4 pixels).
#include <gtest/gtest.h>

#include "dice/primitive.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;

TEST(DiceDeepSplit, KeysStayDistinctAndOrderedBeyond64Levels) {
  PieceKey k;
  std::vector<PieceKey> chain;
  for (int d = 0; d < 120; ++d) {
    EXPECT_EQ(k.depth(), d);
    chain.push_back(k);
    k = k.child(unsigned(d) & 1u);
  }
  // A piece sorts after every shallower one of the same root, and siblings are distinct.
  for (size_t i = 1; i < chain.size(); ++i) {
    EXPECT_TRUE(chain[i - 1] < chain[i]);
    EXPECT_FALSE(chain[i] == chain[i - 1].child(chain[i].path_lo() & 1u ? 0u : 1u));
  }
  EXPECT_NE(chain[100].path_hi(), 0u);
}

TEST(DiceDeepSplit, HugePatchSplitsPastFortyLevels) {
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  SceneBuilder builder(sink, [&](Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(R"(
    Format 64 64 1
    Projection "orthographic"
    ScreenWindow 0 2 0 2
    PixelSamples 2 2
    PixelFilter "box" 1 1
    ShadingRate 1
    WorldBegin
      Surface "constant"
      Translate 0 0 5
      Patch "bilinear" "P" [0 0 0  2e6 0 0  0 2e6 0  2e6 2e6 0]
    WorldEnd)", "deep.rib", builder, sink);
  ASSERT_EQ(scenes.size(), 1u) << sink.text();
  ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  Renderer r(scenes[0], lib, sink);
  ASSERT_TRUE(r.prepare());
  Framebuffer fb(scenes[0].options.hider, {});
  ASSERT_TRUE(r.render(fb, RenderOptions{})) << sink.text();
  // Every pixel covered, at about one micropolygon per pixel (4096 pixels).
  double alpha = 0;
  for (size_t i = 3; i < fb.rgba().size(); i += 4) alpha += fb.rgba()[i];
  EXPECT_NEAR(alpha, 64.0 * 64.0, 1e-3);
  EXPECT_GE(r.stats().micropolygons, 4096u);
  EXPECT_LE(r.stats().micropolygons, 4u * 4096u);
}
