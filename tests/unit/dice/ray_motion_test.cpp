// Motion blur for rays: Embree sees moving geometry at each ray's time. A half-plane moving over
// the shutter blurs its ray-traced shadow into the ramp similar triangles and the motion give; a
// moving sphere's own occlusion rays start where it is at their time (it never occludes itself).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rays_fixture.h"

TEST_F(DiceRays, AMovingOccludersRaytracedShadowIsBlurredOverTheShutter) {
  // A point light at the eye; a half-plane x > e at z = 5 with its edge e moving from 0.25 to
  // 0.75 over the shutter; the ground at z = 10 is in shadow beyond 2 e: from 0.5 (t = 0) to 1.5
  // (t = 1). At ground x the shadowed fraction of the shutter is clamp(x - 0.5, 0, 1).
  shader("eyelight", R"(light eyelight() {
    illuminate(point "camera" (0, 0, 0)) { Cl = 1 - shadow("raytrace", Ps, "samples", 64); } })");
  shader("lit", R"(surface lit() { Ci = 0; illuminance(P) { Ci += Cl; } Oi = 1; })");
  const std::string rib = std::string(kOrtho) + R"(
Shutter 0 1
ShadingRate 1
WorldBegin
LightSource "eyelight" 1
AttributeBegin
  Surface "lit"
  Polygon "P" [-50 -50 10  50 -50 10  50 50 10  -50 50 10]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  MotionBegin [0 1]
    Translate 0.25 0 0
    Translate 0.75 0 0
  MotionEnd
  Polygon "P" [0 -50 5  50 -50 5  50 50 5  0 50 5]
AttributeEnd
WorldEnd
)";
  auto fb = render(rib);
  ASSERT_TRUE(fb);
  // Column means over all rows (pixel x covers [-2 + x / 16, -2 + (x + 1) / 16]).
  for (int x : {20, 36, 40, 44, 48, 52, 56, 60}) {
    double sum = 0;
    for (int y = 0; y < 64; ++y) sum += fb->rgba_at(x, y)[0];
    const double gx = -2 + (x + 0.5) / 16.0;
    const double want = 1.0 - std::clamp(gx - 0.5, 0.0, 1.0);
    EXPECT_NEAR(sum / 64, want, 0.06) << "x = " << gx;
  }
}

TEST_F(DiceRays, AMovingSphereDoesNotOccludeItself) {
  shader("occ", R"(surface occ() {
    normal Nf = faceforward(normalize(N), I);
    Ci = occlusion(P, Nf, 64); Oi = 1; })");
  // The sphere moves 1.5 (its radius) along x over the shutter: rays from where a point was
  // shaded would meet the sphere's later positions; from where the point is at their time, never.
  const std::string rib = std::string(kOrtho) + R"(
Shutter 0 1
WorldBegin
AttributeBegin
  Surface "occ"
  Translate -0.5 0 10
  MotionBegin [0 1]
    Translate 0 0 0
    Translate 1.5 0 0
  MotionEnd
  Sphere 1 -1 1 360
AttributeEnd
WorldEnd
)";
  auto fb = render(rib);
  ASSERT_TRUE(fb);
  float most = 0;
  int covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (fb->rgba_at(x, y)[3] < 0.99f) continue;  // wholly covered pixels only
      ++covered;
      most = std::max(most, fb->rgba_at(x, y)[0]);
    }
  EXPECT_GT(covered, 200);
  EXPECT_LT(most, 0.02f);
}
