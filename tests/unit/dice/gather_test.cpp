// gather()'s categories through whole frames: "samplepattern" traces no rays (the hit branch
// runs for every sample, with "ray:origin" = P and "ray:direction" a unit vector inside the cone,
// whose mean cosine to the axis is the distribution's analytic one); "illuminance" over an empty
// scene never hits; any other category is reported once per call site and traces.
#include <gtest/gtest.h>

#include <cmath>

#include "rays_fixture.h"

namespace {

// A receiver at z = 10 facing the camera, invisible to rays, and (unless `empty`) a plane at
// z = 8, 2 units along its normal, hidden from the camera: what an illuminance gather would hit.
std::string gather_scene(bool empty, const std::string& params = "") {
  std::string rib = std::string(kOrtho) + R"(
WorldBegin
AttributeBegin
  Attribute "visibility" "trace" [0]
  Surface "probe" )" + params + R"(
  Polygon "P" [-0.1 -0.1 10  0.1 -0.1 10  0.1 0.1 10  -0.1 0.1 10]
AttributeEnd
)";
  if (!empty)
    rib += R"(AttributeBegin
  Attribute "visibility" "camera" [0]
  Surface "constant"
  Polygon "P" [-9 -9 8  9 -9 8  9 9 8  -9 9 8]
AttributeEnd
)";
  return rib + "WorldEnd\n";
}

// The probe's pixel: (32, 32) is wholly covered by the receiver.
const float* probe(const std::unique_ptr<Framebuffer>& fb) { return fb->rgba_at(32, 32); }

}  // namespace

TEST_F(DiceRays, SamplepatternGatherRunsTheHitBranchForEverySampleInsideTheCone) {
  // Ci: the fraction of samples that ran the hit branch; the fraction whose direction is a unit
  // vector inside the cone with the origin at P; the mean cosine to the axis. Black if any
  // sample missed or "ray:length"/"surface:Ci" changed (no ray is traced).
  shader("probe", R"(surface probe(float angle = 0.6, n = 64; string dist = "cosine") {
    normal Nf = normalize(faceforward(normalize(N), I));
    float hits = 0, misses = 0, good = 0, len = -1;
    float cosines = 0;
    vector dir = 0;
    point org = 0;
    color c = color(0.5, 0.5, 0.5);
    gather("samplepattern", P, Nf, angle, n, "distribution", dist, "ray:direction", dir,
           "ray:origin", org, "ray:length", len, "surface:Ci", c) {
      hits += 1;
      float ct = normalize(dir) . Nf;
      cosines += ct;
      if (ct >= cos(angle) - 1e-4 && abs(length(dir) - 1) < 1e-4 && length(org - P) < 1e-4) good += 1;
    } else {
      misses += 1;
    }
    Ci = color(hits / n, good / n, cosines / n);
    Oi = 1;
    if (misses > 0 || len != -1 || c != color(0.5, 0.5, 0.5)) Ci = 0; })");
  for (bool empty : {true, false}) {
    for (const char* dist : {"cosine", "uniform"}) {
      auto fb = render(gather_scene(empty, std::string("\"dist\" \"") + dist + "\""));
      ASSERT_TRUE(fb);
      const float* c = probe(fb);
      const double ca = std::cos(0.6);
      // E[cos] over the cone: cosine-weighted 2 (1 - c^3) / (3 (1 - c^2)), uniform (1 + c) / 2.
      const double want = dist[0] == 'c' ? 2 * (1 - ca * ca * ca) / (3 * (1 - ca * ca)) : (1 + ca) / 2;
      EXPECT_NEAR(c[0], 1.0f, 1e-6f) << dist << " empty " << empty;  // 64 of 64 ran the hit branch
      EXPECT_NEAR(c[1], 1.0f, 1e-6f) << dist << " empty " << empty;
      EXPECT_NEAR(c[2], want, 1e-3) << dist << " empty " << empty;
    }
  }
}

TEST_F(DiceRays, IlluminanceGatherOverAnEmptySceneNeverHits) {
  shader("probe", R"(surface probe() {
    normal Nf = faceforward(normalize(N), I);
    float hits = 0, misses = 0, far = 0, len = -1;
    gather("illuminance", P, Nf, 0.6, 16, "ray:length", len) {
      hits += 1;
    } else {
      misses += 1;
      if (len > 1e29) far += 1;
    }
    Ci = color(misses / 16, hits, far / 16);
    Oi = 1; })");
  auto fb = render(gather_scene(true));
  ASSERT_TRUE(fb);
  const float* c = probe(fb);
  EXPECT_NEAR(c[0], 1.0f, 1e-6f);  // every sample missed
  EXPECT_EQ(c[1], 0.0f);
  EXPECT_NEAR(c[2], 1.0f, 1e-6f);  // "ray:length" 1e30 on a miss
}

TEST_F(DiceRays, AnUnknownGatherCategoryIsReportedOncePerCallSiteAndTraces) {
  // Two call sites with the same unknown category: two warnings for the one grid (not one per
  // sample), and both trace like "illuminance" (the plane 2 units away is hit).
  shader("probe", R"(surface probe() {
    normal Nf = faceforward(normalize(N), I);
    float a = 0, b = 0, len = 0;
    gather("radiance", P, Nf, 0, 4, "ray:length", len) { a += len; }
    gather("radiance", P, Nf, 0, 4, "ray:length", len) { b += len; }
    Ci = color(a / 40, b / 40, 0);
    Oi = 1; })");
  std::string log;
  auto fb = render(gather_scene(false), 0, &log);
  ASSERT_TRUE(fb);
  const float* c = probe(fb);
  EXPECT_NEAR(c[0], 0.2f, 1e-4f);  // 4 hits at distance 2
  EXPECT_NEAR(c[1], 0.2f, 1e-4f);
  const std::string msg = "gather category \"radiance\" is not \"illuminance\" or \"samplepattern\"";
  size_t count = 0;
  for (size_t at = log.find(msg); at != std::string::npos; at = log.find(msg, at + 1)) ++count;
  EXPECT_EQ(count, 2u) << log;
  EXPECT_NE(log.find("probe.sl:4:"), std::string::npos) << log;
  EXPECT_NE(log.find("probe.sl:5:"), std::string::npos) << log;
}
