// Ray tracing (Embree) through whole frames, against analytic answers: occlusion under a disk is
// its projected solid angle R^2 / (R^2 + h^2); a mirror sphere seen orthographically reflects an
// infinite plane behind the camera inside radius R / sqrt(2); a ray-traced shadow edge lies where
// similar triangles put it; transmission through Os = 0.5 halves the light; gather and the float
// trace see the distance to a plane; frames are bit-identical with 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>

#include "rays_fixture.h"

TEST_F(DiceRays, OcclusionUnderADiskIsItsProjectedSolidAngle) {
  shader("occ", R"(surface occ(float n = 256) {
    normal Nf = faceforward(normalize(N), I);
    Ci = occlusion(P, Nf, n); Oi = 1; })");
  // A small receiver square at z = 5 facing the camera; a disk of radius R, hidden from the
  // camera, h = 1 in front of it. Cosine-weighted occlusion at the axis: R^2 / (R^2 + h^2).
  for (float R : {1.0f, 2.0f}) {
    const std::string rib = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface "occ"
  Polygon "P" [-0.1 -0.1 5  0.1 -0.1 5  0.1 0.1 5  -0.1 0.1 5]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Translate 0 0 4
  Disk 0 )" + std::to_string(R) + R"( 360
AttributeEnd
WorldEnd
)";
    auto fb = render(rib);
    ASSERT_TRUE(fb);
    const float want = R * R / (R * R + 1.0f);
    double sum = 0;
    int n = 0;
    for (int y = 31; y < 33; ++y)  // pixels wholly covered by the receiver
      for (int x = 31; x < 33; ++x) {
        EXPECT_NEAR(fb->rgba_at(x, y)[0], want, 0.03f) << x << "," << y << " R " << R;
        sum += fb->rgba_at(x, y)[0], ++n;
      }
    EXPECT_NEAR(sum / n, want, 0.01) << "R " << R;
  }
}

// occlusion()'s options against the same disk (R = h = 1, half-angle a = 45 degrees). Cosine
// rays in a cone of half-angle c hit it with probability sin^2 a / sin^2 c (1 when c <= a);
// uniform rays over the hemisphere with (1 - cos a); "maxdist" short of the disk sees nothing.
TEST_F(DiceRays, OcclusionHonoursMaxdistConeangleAndDistribution) {
  struct Case {
    const char* options;
    float want;
  };
  const Case cases[] = {
      {R"("maxdist", 0.5)", 0.0f},
      {R"("maxdist", 2)", 0.5f},
      {R"("coneangle", 1.0471976)", 0.5f / 0.75f},
      {R"("coneangle", 0.5)", 1.0f},
      {R"("distribution", "uniform")", 1.0f - std::sqrt(0.5f)},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string name = "occopt" + std::to_string(k++);
    shader(name, "surface " + name + std::string(R"(() {
      normal Nf = faceforward(normalize(N), I);
      Ci = occlusion(P, Nf, 256, )") + c.options + "); Oi = 1; }");
    const std::string rib = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface ")" + name + R"("
  Polygon "P" [-0.1 -0.1 5  0.1 -0.1 5  0.1 0.1 5  -0.1 0.1 5]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Translate 0 0 4
  Disk 0 1 360
AttributeEnd
WorldEnd
)";
    auto fb = render(rib);
    ASSERT_TRUE(fb) << c.options;
    double sum = 0;
    for (int y = 31; y < 33; ++y)
      for (int x = 31; x < 33; ++x) sum += fb->rgba_at(x, y)[0];
    EXPECT_NEAR(sum / 4, c.want, 0.02) << c.options;
  }
}

TEST_F(DiceRays, OcclusionBesideAWallIsOneHalfAndInsideADomeIsOne) {
  shader("occ", R"(surface occ() { Ci = occlusion(P, faceforward(normalize(N), I), 256); Oi = 1; })");
  // A wall (the plane x = 0.2, 400 units wide) perpendicular to the receiver blocks half of the
  // hemisphere of every point beside it.
  const std::string wall = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface "occ"
  Polygon "P" [-0.1 -0.1 5  0.1 -0.1 5  0.1 0.1 5  -0.1 0.1 5]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Polygon "P" [0.2 -200 -200  0.2 200 -200  0.2 200 200  0.2 -200 200]
AttributeEnd
WorldEnd
)";
  auto fb = render(wall);
  ASSERT_TRUE(fb);
  for (int x = 31; x < 33; ++x) EXPECT_NEAR(fb->rgba_at(x, 32)[0], 0.5f, 0.03f) << x;
  // Inside a closed sphere of radius 3 around the receiver: every ray is blocked.
  const std::string dome = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface "occ"
  Polygon "P" [-0.1 -0.1 5  0.1 -0.1 5  0.1 0.1 5  -0.1 0.1 5]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Translate 0 0 5
  Sphere 3 -3 3 360
AttributeEnd
WorldEnd
)";
  fb = render(dome);
  ASSERT_TRUE(fb);
  EXPECT_FLOAT_EQ(fb->rgba_at(32, 32)[0], 1.0f);
}

TEST_F(DiceRays, AMirrorSphereReflectsAPlaneInsideRadiusOverSqrt2) {
  shader("mirror", R"(surface mirror() {
    normal Nf = faceforward(normalize(N), I);
    Ci = trace(P, reflect(normalize(I), Nf)); Oi = 1; })");
  // The plane's colour tells the ray level it was shaded at (1: the mirror's rays).
  shader("level", R"(surface level() { Ci = color(raylevel(), 0, 1 - raylevel()); Oi = 1; })");
  const std::string rib = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface "mirror"
  Translate 0 0 5
  Sphere 1.5 -1.5 1.5 360
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Surface "level"
  Polygon "P" [-500 -500 -1  500 -500 -1  500 500 -1  -500 500 -1]
AttributeEnd
WorldEnd
)";
  auto fb = render(rib);
  ASSERT_TRUE(fb);
  // Orthographic rays along +z reflect towards -z (and reach the plane) where the normal is
  // within 45 degrees of the view: image radius 1.5 / sqrt(2) = 1.06 units = 17.0 pixels.
  const float edge = 1.5f / std::sqrt(2.0f) * 16.0f;
  int first_black = -1;
  for (int x = 32; x < 64; ++x) {
    const float px = float(x) + 0.5f - 32.0f;
    const float* c = fb->rgba_at(x, 31);
    if (px < edge - 1.5f) {
      EXPECT_NEAR(c[0], 1.0f, 1e-3f) << x;  // red: shaded at ray level 1
      EXPECT_NEAR(c[2], 0.0f, 1e-3f) << x;
    }
    if (px > edge + 1.5f) {
      EXPECT_NEAR(c[0], 0.0f, 1e-3f) << x;
    }
    if (first_black < 0 && c[0] < 0.5f) first_black = x;
  }
  EXPECT_NEAR(float(first_black) + 0.5f - 32.0f, edge, 1.0f);
  // Option "trace" "maxdepth" 0: no ray is traced at all.
  auto dark = render(std::string("Option \"trace\" \"maxdepth\" [0]\n") + rib);
  ASSERT_TRUE(dark);
  EXPECT_EQ(dark->rgba_at(32, 32)[0], 0.0f);
}

TEST_F(DiceRays, ARaytracedShadowEdgeLiesAtItsAnalyticPosition) {
  // A point light at the eye (0, 0, 0); a half-plane x > 0.5 at z = 5 (hidden from the camera)
  // shadows the ground z = 10 beyond x = 0.5 * 10 / 5 = 1.0 = pixel 48.
  shader("eyelight", R"(light eyelight(string shadowname = "raytrace") {
    illuminate(point "camera" (0, 0, 0)) { Cl = 1 - shadow(shadowname, Ps); } })");
  shader("lit", R"(surface lit() { Ci = 0; illuminance(P) { Ci += Cl; } Oi = 1; })");
  const std::string rib = std::string(kOrtho) + R"(
ShadingRate 0.25
WorldBegin
LightSource "eyelight" 1
AttributeBegin
  Surface "lit"
  Polygon "P" [-50 -50 10  50 -50 10  50 50 10  -50 50 10]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Polygon "P" [0.5 -50 5  50 -50 5  50 50 5  0.5 50 5]
AttributeEnd
WorldEnd
)";
  auto fb = render(rib);
  ASSERT_TRUE(fb);
  for (int y : {8, 32, 56}) {
    int first_dark = -1;
    for (int x = 0; x < 64; ++x)
      if (first_dark < 0 && fb->rgba_at(x, y)[0] < 0.5f) first_dark = x;
    EXPECT_NEAR(first_dark, 48, 1) << y;  // within the shading interpolation of the edge
    EXPECT_NEAR(fb->rgba_at(40, y)[0], 1.0f, 1e-4f);
    EXPECT_NEAR(fb->rgba_at(56, y)[0], 0.0f, 1e-4f);
  }
}

TEST_F(DiceRays, TransmissionFollowsOpacityAndTheVisibilityAttributes) {
  shader("tr", R"(surface tr() { Ci = transmission(P, point "camera" (0, 0, 0)); Oi = 1; })");
  shader("quarter", R"(surface quarter() { Oi = 0.25; Ci = 0; })");
  auto frame = [&](const std::string& attrs) {
    return std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface "tr"
  Polygon "P" [-1 -1 10  1 -1 10  1 1 10  -1 1 10]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  )" + attrs + R"(
  Polygon "P" [-9 -9 5  9 -9 5  9 9 5  -9 9 5]
AttributeEnd
WorldEnd
)";
  };
  struct Case {
    const char* attrs;
    float want;
  } cases[] = {
      {"", 0.0f},                                                       // opaque
      {"Opacity 0.5 0.5 0.5", 0.5f},                                    // primitive Os
      {"Opacity 0.5 0.5 0.5 Attribute \"visibility\" \"transmission\" [0]", 1.0f},
      {"Attribute \"visibility\" \"transmission\" \"transparent\"", 1.0f},
      {"Surface \"quarter\" Attribute \"shade\" \"transmissionhitmode\" \"shader\"", 0.75f},
  };
  for (const Case& c : cases) {
    auto fb = render(frame(c.attrs));
    ASSERT_TRUE(fb);
    EXPECT_NEAR(fb->rgba_at(32, 32)[0], c.want, 1e-5f) << c.attrs;
  }
}

TEST_F(DiceRays, GatherAndTheFloatTraceSeeTheDistanceToAPlane) {
  // The receiver at z = 10 faces the camera; a plane at z = 8 (hidden from the camera, colour
  // 0.3) is 2 units along its normal.
  shader("probe", R"(surface probe() {
    normal Nf = faceforward(normalize(N), I);
    float len = 0, hits = 0, misses = 0;
    color c = 0, sum = 0;
    gather("illuminance", P, Nf, 0, 4, "ray:length", len, "surface:Ci", c) {
      hits += 1; sum += c;
    } else {
      misses += 1;
    }
    float d = trace(P, Nf);
    Ci = color(len / 10, comp(sum, 0) / max(hits, 1), d / 10);
    Oi = 1;
    if (misses > 0) Ci = 0; })");
  const std::string rib = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Surface "probe"
  Polygon "P" [-1 -1 10  1 -1 10  1 1 10  -1 1 10]
AttributeEnd
AttributeBegin
  Attribute "visibility" "camera" [0]
  Color 0.3 0.3 0.3
  Surface "constant"
  Polygon "P" [-9 -9 8  9 -9 8  9 9 8  -9 9 8]
AttributeEnd
WorldEnd
)";
  auto fb = render(rib);
  ASSERT_TRUE(fb);
  const float* c = fb->rgba_at(32, 32);
  EXPECT_NEAR(c[0], 0.2f, 1e-4f);  // ray:length = 2
  EXPECT_NEAR(c[1], 0.3f, 1e-4f);  // surface:Ci of the plane's constant shader
  EXPECT_NEAR(c[2], 0.2f, 1e-4f);  // float trace() = 2
}

TEST_F(DiceRays, SampledRaysAreBitIdenticalForOneAndTwoThreads) {
  shader("mix", R"(surface mix() {
    normal Nf = faceforward(normalize(N), I);
    Ci = (1 - occlusion(P, Nf, 16)) * 0.5 + 0.5 * trace(P, reflect(normalize(I), Nf), "samples", 4, "samplecone", 0.3);
    Oi = 1; })");
  const std::string rib = R"(Format 96 64 1
PixelSamples 2 2
Projection "perspective" "fov" 40
Translate 0 0 6
WorldBegin
LightSource "pointlight" 1 "from" [2 4 -3] "intensity" 30
AttributeBegin
  Surface "mix"
  Sphere 1 -1 1 360
  Translate 2 0 0.5
  Sphere 0.7 -0.7 0.7 360
AttributeEnd
AttributeBegin
  Surface "plastic"
  Color 0.2 0.6 0.9
  Polygon "P" [-20 -1 -20  20 -1 -20  20 -1 20  -20 -1 20]
AttributeEnd
WorldEnd
)";
  auto one = render(rib, 1);
  auto two = render(rib, 2);
  ASSERT_TRUE(one && two);
  ASSERT_EQ(one->rgba().size(), two->rgba().size());
  size_t differ = 0;
  double sum = 0;
  for (size_t i = 0; i < one->rgba().size(); ++i) {
    differ += one->rgba()[i] != two->rgba()[i];
    sum += one->rgba()[i];
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(sum, 100.0);  // something was drawn
}
