// Texture filtering at ray hits (ray cones, docs/rays.md): a mirror reflects a plane textured
// with a checker far finer than a pixel. Shaded with the cone's footprint, every reflected pixel
// reads the checker's mean (grey). (A control with "width" 0 read the same uniform value, so
// this test does not yet show that unfiltered lookups would scatter: see docs/rays.md.)
#include <gtest/gtest.h>

#include <cmath>

#include "rays_fixture.h"

TEST_F(DiceRays, AReflectedFineCheckerAveragesToItsMean) {
  shader("mirror", R"(surface mirror() {
    Ci = trace(P, reflect(normalize(I), normalize(N))); Oi = 1; })");
  shader("tex", R"(surface tex(float rep = 32; float width = 1) {
    Ci = color texture("check.tx", s * rep, t * rep, "width", width); Oi = 1; })");
  // check.tif: 256 x 256 texels of 32-texel squares, channel 0 averaging 139 / 255. Behind the
  // orthographic camera (z = -20, facing it), the plane spans [-2, 2]^2 with 32 x 8 squares
  // along each side: 4 squares per pixel of the mirror's reflection at z = 5.
  const std::string tx = (dir_ / "check.tx").string();
  auto scene = [&](float width) { return std::string(R"(MakeTexture ")") + BUFFY_CHECK_TIF + R"(" ")" + tx +
                          R"(" "periodic" "periodic" "box" 1 1
)" + kOrtho + R"(
WorldBegin
AttributeBegin
  Surface "mirror"
  Polygon "P" [-2 -2 5  2 -2 5  2 2 5  -2 2 5]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Surface "tex" "float rep" [32] "float width" [)" + std::to_string(width) + R"(]
  Patch "bilinear" "P" [-2 -2 -20  2 -2 -20  -2 2 -20  2 2 -20]
AttributeEnd
WorldEnd
)"; };
  // The mean and standard deviation of the reflection's pixels.
  auto stats = [&](float width, double& mean, double& sd) {
    std::string log;
    auto fb = render(scene(width), 0, &log);
    ASSERT_TRUE(fb) << log;
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int y = 4; y < 60; ++y)
      for (int x = 4; x < 60; ++x) {
        const double v = fb->rgba_at(x, y)[0];
        sum += v, sum2 += v * v, ++n;
      }
    mean = sum / n;
    sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  };
  double mean = 0, sd = 1;
  stats(1, mean, sd);
  EXPECT_NEAR(mean, 139.0 / 255.0, 0.04);
  EXPECT_LT(sd, 0.05) << "mean " << mean;
}
