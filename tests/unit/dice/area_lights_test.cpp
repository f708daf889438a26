// Area lights (AreaLightSource on a primitive, raytrace/area_light.h): the irradiance at a point
// on the axis of a disc or rectangle emitter of uniform radiance against the form-factor
// formula, the emitter's orientation (ReverseOrientation turns it away), and its samples'
// shadows (transmission rays).
#include <gtest/gtest.h>

#include <cmath>

#include "rays_fixture.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Radiance `radiance` over a surface of area `area`: each sample contributes
// radiance * area * cos(emitter) / d^2 (slander divides by the samples), so the receiver's
// sum of Cl cos(receiver) estimates the irradiance integral.
const char* kRadiance = R"(light radiant(float radiance = 1, area = 1) {
  illuminate(P, N, PI / 2) { Cl = radiance * area * (normalize(N) . normalize(L)) / (L . L); } })";
const char* kIrradiance = R"(surface irradiance() {
  normal Nf = faceforward(normalize(N), I);
  Ci = 0;
  illuminance(P, Nf, PI / 2) { Ci += Cl * (Nf . normalize(L)); }
  Oi = 1; })";

// The emitter at z = 9 (camera-invisible, light handle 1, turned on again after its block for
// the rest), the receiver a plane at z = 10 facing the eye (orthographic along +z).
std::string scene(const std::string& emitter, const std::string& between = "") {
  return std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Attribute "visibility" "camera" [0] "transmission" ["transparent"]
  Attribute "light" "nsamples" [64]
)" + emitter + R"(
AttributeEnd
Illuminate 1 1
)" + between + R"(
AttributeBegin
  Surface "irradiance"
  Polygon "P" [-50 -50 10  50 -50 10  50 50 10  -50 50 10]
AttributeEnd
WorldEnd
)";
}

// The mean of the 2 x 2 pixels at the centre (points 1/32 off the axis).
double centre(const Framebuffer& fb) {
  double s = 0;
  for (int y = 31; y <= 32; ++y)
    for (int x = 31; x <= 32; ++x) s += fb.rgba_at(x, y)[0];
  return s / 4;
}

}  // namespace

TEST_F(DiceRays, ADiscEmittersIrradianceOnItsAxisIsItsFormFactor) {
  shader("radiant", kRadiance);
  shader("irradiance", kIrradiance);
  // Unit radiance, radius R = 1 at h = 1: E = pi R^2 / (h^2 + R^2) = pi / 2.
  std::string log;
  auto fb = render(scene(R"(  AreaLightSource "radiant" 1 "area" [3.14159265]
  Translate 0 0 9
  Disk 0 1 360
)"), 0, &log);
  ASSERT_TRUE(fb);
  EXPECT_EQ(log.find("AreaLightSource"), std::string::npos) << log;
  EXPECT_NEAR(centre(*fb), kPi / 2, 0.02 * kPi / 2);
  // Off the axis by r (pixel 63, 32: x = 2 - 1/32, y = 1/32): E = pi/2 (1 - (h^2 + r^2 - R^2) /
  // sqrt((h^2 + r^2 + R^2)^2 - 4 r^2 R^2)).
  const double r2 = std::pow(2 - 1 / 32.0, 2) + std::pow(1 / 32.0, 2);
  const double off = kPi / 2 * (1 - r2 / std::sqrt((r2 + 2) * (r2 + 2) - 4 * r2));
  EXPECT_NEAR(fb->rgba_at(63, 32)[0], off, 0.03 * off);
}

TEST_F(DiceRays, ARectangleEmittersIrradianceOnItsAxisIsItsFormFactor) {
  shader("radiant", kRadiance);
  shader("irradiance", kIrradiance);
  // A 2 x 1 rectangle at h = 1: four corner form factors of X = a / h = 1, Y = b / h = 0.5,
  // F = (1 / 2 pi) (X / sqrt(1 + X^2) atan(Y / sqrt(1 + X^2)) + Y / sqrt(1 + Y^2) atan(X / sqrt(1 + Y^2))),
  // E = pi * 4 F for unit radiance.
  const double X = 1, Y = 0.5;
  const double F = (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
                    Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y))) / (2 * kPi);
  const double want = kPi * 4 * F;
  // Counter-clockwise as the eye sees it, the polygon faces the eye (away from the receiver) and
  // lights nothing; the other winding, or the first reversed, faces the receiver.
  const std::string ccw = "[-1 -0.5 9  1 -0.5 9  1 0.5 9  -1 0.5 9]", cw = "[-1 -0.5 9  -1 0.5 9  1 0.5 9  1 -0.5 9]";
  const std::string light = "  AreaLightSource \"radiant\" 1 \"area\" [2]\n";
  auto away = render(scene(light + "  Polygon \"P\" " + ccw + "\n"));
  auto facing = render(scene(light + "  Polygon \"P\" " + cw + "\n"));
  auto reversed = render(scene(light + "  ReverseOrientation\n  Polygon \"P\" " + ccw + "\n"));
  ASSERT_TRUE(away && facing && reversed);
  EXPECT_EQ(centre(*away), 0.0);
  EXPECT_NEAR(centre(*facing), want, 0.02 * want);
  EXPECT_NEAR(centre(*reversed), want, 0.02 * want);
}

TEST_F(DiceRays, AReversedDiscLightsNothingAndAnOccluderCastsItsPenumbra) {
  shader("radiant", kRadiance);
  shader("irradiance", kIrradiance);
  const std::string disc = R"(  AreaLightSource "radiant" 1 "area" [3.14159265]
  Translate 0 0 9
)";
  auto reversed = render(scene(disc + "  ReverseOrientation\n  Disk 0 1 360\n"));
  ASSERT_TRUE(reversed);
  EXPECT_EQ(centre(*reversed), 0.0);
  // An opaque disc of radius 0.25 at z = 9.5 (camera-invisible) hides the emitter's central
  // radius 0.5 from the axis point: E = pi (R^2 / (h^2 + R^2) - r^2 / (h^2 + r^2)) = 0.3 pi.
  auto shadowed = render(scene(disc + "  Disk 0 1 360\n", R"(AttributeBegin
  Attribute "visibility" "camera" [0]
  Translate 0 0 9.5
  Disk 0 0.25 360
AttributeEnd
)"));
  ASSERT_TRUE(shadowed);
  EXPECT_NEAR(centre(*shadowed), 0.3 * kPi, 0.03 * 0.3 * kPi);
}
