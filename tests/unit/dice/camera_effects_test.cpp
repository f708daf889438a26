// Whole-frame renders of the camera effects with analytic answers: motion blur conserves the
// covered area and follows every motion sample, deformation blur averages the swept area, the
// thin lens keeps the focal plane sharp and spreads a point over its circle of confusion, CSG
// silhouettes match the analytic areas of union, intersection and difference, Sides 1 works per
// micropolygon and ClippingPlane per sample.
#include <gtest/gtest.h>

#include <cmath>

#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;

namespace {
struct Frame {
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  std::unique_ptr<Framebuffer> fb;
  std::unique_ptr<ShaderLibrary> lib;
  std::unique_ptr<Renderer> renderer;
  float alpha(int x, int y) const { return fb->rgba_at(x, y)[3]; }
  float red(int x, int y) const { return fb->rgba_at(x, y)[0]; }
  double alpha_sum() const {
    double s = 0;
    for (size_t i = 3; i < fb->rgba().size(); i += 4) s += fb->rgba()[i];
    return s;
  }
};

std::unique_ptr<Frame> render(const std::string& rib) {
  auto f = std::make_unique<Frame>();
  SceneBuilder builder(f->sink, [&](Scene& s) { f->scenes.push_back(std::move(s)); });
  ribparse::parse_string(rib, "test.rib", builder, f->sink);
  EXPECT_EQ(f->scenes.size(), 1u) << f->sink.text();
  if (f->scenes.empty()) return f;
  const Scene& s = f->scenes[0];
  f->lib = std::make_unique<ShaderLibrary>(f->sink, std::vector<std::string>{BUFFY_SHADER_DIR});
  f->renderer = std::make_unique<Renderer>(s, *f->lib, f->sink);
  EXPECT_TRUE(f->renderer->prepare());
  f->fb = std::make_unique<Framebuffer>(s.options.hider, std::vector<AovSpec>{});
  EXPECT_TRUE(f->renderer->render(*f->fb, RenderOptions{})) << f->sink.text();
  EXPECT_EQ(f->sink.count(ribparse::Severity::Error), 0u) << f->sink.text();
  return f;
}

// 64x64 orthographic, 32 pixels per unit, box filter: pixel alpha = covered fraction.
const char* kOrtho = R"(
  Format 64 64 1
  ScreenWindow -1 1 -1 1
  PixelSamples 4 4
  PixelFilter "box" 1 1
  Shutter 0 1
)";
constexpr double kPixelsPerUnit2 = 32.0 * 32.0;

// Circle-circle lens area for radius r and centre distance 2c.
double lens_area(double r, double c) { return 2 * r * r * std::acos(c / r) - 2 * c * std::sqrt(r * r - c * c); }
}  // namespace

TEST(DiceMotion, TranslationConservesAreaAndSmears) {
  // A 0.5-unit square moving 1 unit right: 256 pixels of coverage spread over a trapezoid
  // whose plateau is 16/32 = 0.5 opaque.
  auto f = render(std::string(kOrtho) + R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      MotionBegin [0 1]
        Translate -0.75 0 0
        Translate 0.25 0 0
      MotionEnd
      Polygon "P" [-0.25 -0.25 0  0.25 -0.25 0  0.25 0.25 0  -0.25 0.25 0]
    WorldEnd)");
  ASSERT_TRUE(f->fb);
  EXPECT_NEAR(f->alpha_sum(), 0.25 * kPixelsPerUnit2, 0.01 * 0.25 * kPixelsPerUnit2);
  // Plateau: x in [-0.5, 0] units = pixels 16..31; rows 25..38 are inside the square's span.
  double plateau = 0;
  int n = 0;
  for (int y = 25; y < 39; ++y)
    for (int x = 17; x < 31; ++x, ++n) plateau += f->alpha(x, y);
  EXPECT_NEAR(plateau / n, 0.5, 0.02);
  // The ramps: pixel 8 (x = -0.75) is covered while the left edge has not passed it,
  // t < 0.25; pixels beyond the path's end (x > 0.5) never.
  double ramp = 0;
  for (int y = 25; y < 39; ++y) ramp += f->alpha(8, y);
  EXPECT_NEAR(ramp / 14, 0.25 + 0.5 / 32, 0.03);
  EXPECT_EQ(f->alpha(50, 32), 0.0f);
}

TEST(DiceMotion, ThreeSampleTransformTakesTheBentPath) {
  // Times 0, 0.5, 1: (-0.75, 0) -> (0, 0.6) -> (0.75, 0). The straight first-to-last path
  // would pass y = 0 at x = 0; the bent one passes y = 0.6 there.
  auto f = render(std::string(kOrtho) + R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      MotionBegin [0 0.5 1]
        ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  -0.75 0 0 1]
        ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  0 0.6 0 1]
        ConcatTransform [1 0 0 0  0 1 0 0  0 0 1 0  0.75 0 0 1]
      MotionEnd
      Polygon "P" [-0.1 -0.1 0  0.1 -0.1 0  0.1 0.1 0  -0.1 0.1 0]
    WorldEnd)");
  ASSERT_TRUE(f->fb);
  EXPECT_GT(f->alpha(32, 32 - 19), 0.05f);  // (0, 0.6) in raster: y = 32 - 19.2
  EXPECT_EQ(f->alpha(32, 32), 0.0f);
  EXPECT_NEAR(f->alpha_sum(), 0.04 * kPixelsPerUnit2, 0.03 * 0.04 * kPixelsPerUnit2);
}

TEST(DiceMotion, DeformingSphereAveragesItsSweptArea) {
  // Radius 0.25 -> 0.5 linearly: mean area = pi * integral (0.25 + 0.25 t)^2 dt.
  auto f = render(std::string(kOrtho) + R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      MotionBegin [0 1]
        Sphere 0.25 -0.25 0.25 360
        Sphere 0.5 -0.5 0.5 360
      MotionEnd
    WorldEnd)");
  ASSERT_TRUE(f->fb);
  const double mean_area = M_PI * (0.0625 + 0.0625 + 0.0625 / 3.0);
  EXPECT_NEAR(f->alpha_sum(), mean_area * kPixelsPerUnit2, 0.01 * mean_area * kPixelsPerUnit2);
  EXPECT_FLOAT_EQ(f->alpha(32, 32), 1.0f);                    // inside r = 0.25 always
  EXPECT_GT(f->alpha(32 + 12, 32), 0.05f);                     // r = 0.375: covered part time
  EXPECT_LT(f->alpha(32 + 12, 32), 0.95f);
}

TEST(DiceMotion, DeformingPolygonNeedsMatchingTopology) {
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  SceneBuilder b(sink, [&](Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(std::string(kOrtho) + R"(
    WorldBegin
      MotionBegin [0 1]
        Polygon "P" [0 0 0  1 0 0  0 1 0]
        Polygon "P" [0 0 0  1 0 0  1 1 0  0 1 0]
      MotionEnd
      MotionBegin [0 1]
        Sphere 1 -1 1 360
      MotionEnd
    WorldEnd)", "test.rib", b, sink);
  // The topology mismatch (ours) and one request for two times (the parser's).
  EXPECT_EQ(sink.count(ribparse::Severity::Error), 2u) << sink.text();
  ASSERT_EQ(scenes.size(), 1u);
  EXPECT_EQ(scenes[0].objects.size(), 2u);  // each block still renders its first request
}

namespace {
// Perspective 64x64, fov 90 (screen [-1,1]: 32 pixels per unit of x/z), thin lens.
std::string lens_scene(const std::string& dof, const std::string& world) {
  return R"(
    Format 64 64 1
    PixelSamples 8 8
    PixelFilter "box" 1 1
    Projection "perspective" "fov" [90]
    )" + dof + "\nWorldBegin\n" + world + "\nWorldEnd\n";
}
}  // namespace

TEST(DiceLens, FocalPlaneIsSharp) {
  const std::string world = R"(
      Surface "constant"
      Translate 0 0 6
      Polygon "P" [-1.3 -1.1 0  1.7 -1.1 0  1.7 0.9 0  -1.3 0.9 0]
  )";
  auto pinhole = render(lens_scene("", world));
  auto lens = render(lens_scene("DepthOfField 2 0.5 6", world));
  ASSERT_TRUE(pinhole->fb && lens->fb);
  float worst = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) worst = std::max(worst, std::fabs(pinhole->alpha(x, y) - lens->alpha(x, y)));
  EXPECT_LT(worst, 0.02f);
}

TEST(DiceLens, PointSpreadsOverTheThinLensCircleOfConfusion) {
  // A small square at depth 1.5, focused at 9: the blur disk's radius is the camera's circle of
  // confusion, which equals the thin-lens formula (tested in camera_lens_test.cpp); the covered
  // area is conserved.
  auto f = render(lens_scene("DepthOfField 0.5 0.6 9", R"(
      Surface "constant"
      Translate 0 0 1.5
      Polygon "P" [-0.1 -0.1 0  0.1 -0.1 0  0.1 0.1 0  -0.1 0.1 0]
  )"));
  ASSERT_TRUE(f->fb);
  const float radius = f->scenes[0].camera.coc_radius(1.5f);
  ASSERT_GT(radius, 8.0f);
  ASSERT_LT(radius, 30.0f);
  // Extent of the coverage along the centre row and column.
  int x0 = 64, x1 = -1, y0 = 64, y1 = -1;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if (f->alpha(x, y) > 0) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  const float half_square = 0.1f / 1.5f * 32.0f;
  EXPECT_NEAR(0.5f * float(x1 - x0 + 1), radius + half_square, 1.5f);
  EXPECT_NEAR(0.5f * float(y1 - y0 + 1), radius + half_square, 1.5f);
  const double area = std::pow(0.2 / 1.5 * 32.0, 2);
  EXPECT_NEAR(f->alpha_sum(), area, 0.05 * area);
}

namespace {
// Two spheres of radius 0.5 with centres at x = -0.25 and +0.25, in one solid.
std::unique_ptr<Frame> csg(const std::string& op) {
  return render(std::string(kOrtho) + R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      SolidBegin ")" + op + R"("
        AttributeBegin
          Color [1 0 0]
          Translate -0.25 0 0
          SolidBegin "primitive"
            Sphere 0.5 -0.5 0.5 360
          SolidEnd
        AttributeEnd
        AttributeBegin
          Color [0 0 1]
          Translate 0.25 0 0
          SolidBegin "primitive"
            Sphere 0.5 -0.5 0.5 360
          SolidEnd
        AttributeEnd
      SolidEnd
    WorldEnd)");
}
}  // namespace

TEST(DiceCsg, SilhouettesMatchTheAnalyticAreas) {
  const double r = 0.5, c = 0.25, disk = M_PI * r * r, lens = lens_area(r, c);
  auto u = csg("union");
  auto i = csg("intersection");
  auto d = csg("difference");
  ASSERT_TRUE(u->fb && i->fb && d->fb);
  EXPECT_NEAR(u->alpha_sum(), (2 * disk - lens) * kPixelsPerUnit2, 0.01 * disk * kPixelsPerUnit2);
  EXPECT_NEAR(i->alpha_sum(), lens * kPixelsPerUnit2, 0.01 * disk * kPixelsPerUnit2);
  // A - B: where B's chord is the longer one (nearer B's centre) nothing of A is left.
  EXPECT_NEAR(d->alpha_sum(), (disk - lens / 2) * kPixelsPerUnit2, 0.01 * disk * kPixelsPerUnit2);
  EXPECT_FLOAT_EQ(d->alpha(32 + 8, 32), 0.0f);  // x = +0.25: B's centre, A removed
  EXPECT_FLOAT_EQ(d->alpha(32 - 8, 32), 1.0f);
  EXPECT_FLOAT_EQ(i->alpha(32 + 20, 32), 0.0f);  // only in B
}

TEST(DiceCsg, DifferenceShowsTheBite) {
  // A small sphere B in front of A's centre, subtracted: through the middle the first surface
  // left is B's far side, inside A (B's colour).
  auto f = render(std::string(kOrtho) + R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      SolidBegin "difference"
        Color [1 0 0]
        SolidBegin "primitive" Sphere 0.5 -0.5 0.5 360 SolidEnd
        Color [0 0 1]
        Translate 0 0 -0.4
        SolidBegin "primitive" Sphere 0.25 -0.25 0.25 360 SolidEnd
      SolidEnd
    WorldEnd)");
  ASSERT_TRUE(f->fb);
  EXPECT_FLOAT_EQ(f->alpha(32, 32), 1.0f);
  EXPECT_FLOAT_EQ(f->red(32, 32), 0.0f);
  EXPECT_FLOAT_EQ(f->fb->rgba_at(32, 32)[2], 1.0f);
  EXPECT_FLOAT_EQ(f->red(32 - 12, 32), 1.0f);  // outside B's disk: A's front
  EXPECT_NEAR(f->alpha_sum(), M_PI * 0.25 * kPixelsPerUnit2, 0.01 * M_PI * 0.25 * kPixelsPerUnit2);
}

TEST(DiceSides, OneSidedTransparentSphereShowsOnlyItsFront) {
  // Opacity 0.5: two-sided, the centre composites front and back (0.75); one-sided, only the
  // front, per micropolygon, right up to the silhouette.
  const std::string world = R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      Opacity [0.5 0.5 0.5]
      ShadingRate 16
      Sphere 0.8 -0.8 0.8 360
    WorldEnd)";
  auto two = render(std::string(kOrtho) + world);
  auto one = render(std::string(kOrtho) + "Sides 1\n" + world);
  ASSERT_TRUE(two->fb && one->fb);
  EXPECT_NEAR(two->alpha(32, 32), 0.75f, 1e-4f);
  int inside = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double dx = (x + 0.5 - 32) / 32.0, dy = (y + 0.5 - 32) / 32.0;
      if (std::hypot(dx, dy) > 0.72) continue;  // (micropolygons are coarse: stay inside)
      ++inside;
      EXPECT_NEAR(one->alpha(x, y), 0.5f, 1e-4f) << x << "," << y;
    }
  EXPECT_GT(inside, 1500);
}

TEST(DiceClip, ClippingPlaneCutsPerSample) {
  // Everything at x > 0.1 goes; the plane crosses micropolygons, so the cut is exact per sample.
  auto f = render(std::string(kOrtho) + R"(
    ClippingPlane 0.1 0 0  1 0 0
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      ShadingRate 64
      Polygon "P" [-2 -2 0  2 -2 0  2 2 0  -2 2 0]
    WorldEnd)");
  ASSERT_TRUE(f->fb);
  const float edge = 32 + 0.1f * 32;  // raster x of the plane: 35.2
  for (int x = 0; x < 64; ++x) {
    const float expected = x + 1 <= edge ? 1.0f : (x >= edge ? 0.0f : edge - float(x));
    double column = 0;
    for (int y = 0; y < 64; ++y) column += f->alpha(x, y);
    // Whole pixels exactly; the edge column (x = 35) to within the jitter's noise.
    EXPECT_NEAR(column / 64, expected, expected == 0.0f || expected == 1.0f ? 1e-6 : 0.05) << x;
  }
}

namespace {
// Two representations of a full-frame card: red for low detail, blue for high, crossing over
// between 512 and 1536 pixels of detail; the Detail bound covers 32 x 32 = 1024 pixels.
std::unique_ptr<Frame> lod(float relative_detail) {
  return render(std::string(kOrtho) + "RelativeDetail " + std::to_string(relative_detail) + R"(
    WorldBegin
      Translate 0 0 5
      Surface "constant"
      Detail [-0.5 0.5 -0.5 0.5 0 0]
      AttributeBegin
        DetailRange 0 0 512 1536
        Color [1 0 0]
        Polygon "P" [-2 -2 0  2 -2 0  2 2 0  -2 2 0]
      AttributeEnd
      AttributeBegin
        DetailRange 512 1536 1e38 1e38
        Color [0 0 1]
        Polygon "P" [-2 -2 0  2 -2 0  2 2 0  -2 2 0]
      AttributeEnd
    WorldEnd)");
}
}  // namespace

TEST(DiceLod, DetailRangeBlendsTheTransitionPerSample) {
  auto low = lod(0.25f), mid = lod(1.0f), high = lod(2.0f);
  ASSERT_TRUE(low->fb && mid->fb && high->fb);
  double red = 0, blue = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      EXPECT_FLOAT_EQ(low->red(x, y), 1.0f);
      EXPECT_FLOAT_EQ(high->fb->rgba_at(x, y)[2], 1.0f);
      EXPECT_FLOAT_EQ(high->red(x, y), 0.0f);
      // Halfway through the transition each sample sees exactly one of the two.
      EXPECT_NEAR(mid->alpha(x, y), 1.0f, 1e-5f);
      red += mid->red(x, y), blue += mid->fb->rgba_at(x, y)[2];
    }
  EXPECT_NEAR(red / 4096, 0.5, 0.02);
  EXPECT_NEAR(blue / 4096, 0.5, 0.02);
}
