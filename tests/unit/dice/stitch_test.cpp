// T-junctions between grids split to different depths, rendered over an empty background: no
// pixel the surface covers may let the background through (alpha < 1).
// DiceStitch.TiltedDiskCracksOnlyWithoutStitching is the scene that proves it: without stitching
// (RenderOptions::stitch false) background shows through inside the disk, with it none does.
// The other two (displaced plane and sphere, ShadingRate 1) never leaked without stitching either
// (docs/dice.md says why: their shared edges' rates agree, or the chords they disagree on lie
// within a hundredth of a pixel); they guard the stitching under displacement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;

namespace {

struct Leaks {
  int pixels = 0;          // pixels whose alpha is below 1
  int covered_pixels = 0;  // of those, pixels the surface analytically covers
  uint64_t grids = 0;
  int depths = 0;       // distinct split depths among the diced grids
};

// `covered(x, y)`: whether pixel (x, y) lies wholly inside the surface's analytic image.
Leaks render_leaks(const std::string& rib, bool stitch = true,
                   const std::function<bool(int, int)>& covered = {}) {
  Leaks out;
  ribparse::CollectingSink sink;
  std::vector<Scene> scenes;
  SceneBuilder builder(sink, [&](Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(rib, "stitch.rib", builder, sink);
  EXPECT_EQ(scenes.size(), 1u) << sink.text();
  if (scenes.empty()) return out;
  ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  Renderer r(scenes[0], lib, sink);
  EXPECT_TRUE(r.prepare()) << sink.text();
  Framebuffer fb(scenes[0].options.hider, {});
  RenderOptions ro;
  ro.stitch = stitch;
  EXPECT_TRUE(r.render(fb, ro)) << sink.text();
  const int w = fb.width(), h = fb.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool leak = fb.rgba()[(size_t(y) * size_t(w) + size_t(x)) * 4 + 3] < 1.0f - 1e-5f;
      out.pixels += leak;
      if (leak && covered && covered(x, y)) ++out.covered_pixels;
    }
  out.grids = r.stats().grids;
  // The split depths the object's grids were diced at.
  std::vector<int> seen;
  r.grids_of_object(1, [&](DebugGrid& g) {
    const int d = g.key.depth();
    if (std::find(seen.begin(), seen.end(), d) == seen.end()) seen.push_back(d);
    return true;
  });
  out.depths = int(seen.size());
  return out;
}

}  // namespace

TEST(DiceStitch, DisplacedPerspectivePlaneLeaksNoBackground) {
  // A plane receding from z = 1 to z = 100 fills the frame: near pieces split many more times
  // than far ones, small grids (gridsize 16) make many T-junctions, and the ripples move P by
  // up to 0.4 along N.
  const Leaks l = render_leaks(R"(
    Format 96 72 1
    Projection "perspective" "fov" 60
    PixelSamples 4 4
    PixelFilter "box" 1 1
    ShadingRate 1
    Option "limits" "gridsize" [16]
    WorldBegin
      Attribute "displacementbound" "float sphere" [0.4]
      Displacement "ripples" "amplitude" 0.4 "wavelength" 0.02 "damping" 0
      Surface "constant"
      Patch "bilinear" "P" [-1 -1 1  1 -1 1  -100 60 100  100 60 100]
    WorldEnd)");
  EXPECT_GE(l.depths, 3);
  EXPECT_EQ(l.pixels, 0);
}

TEST(DiceStitch, CloseSphereLeaksNoBackground) {
  // A sphere of radius 1 seen from 0.3 away fills the frame (high curvature against the view
  // distance), its pole in view: pieces split unevenly around the pole and towards the rim,
  // small grids, displaced. (A pole torn open by a displacement that varies along it, as a
  // paraboloid's tip under ripples centred elsewhere, is the surface's own hole, not a crack.)
  const Leaks l = render_leaks(R"(
    Format 96 72 1
    Projection "perspective" "fov" 60
    PixelSamples 4 4
    PixelFilter "box" 1 1
    ShadingRate 1
    Option "limits" "gridsize" [16]
    WorldBegin
      Translate 0.1 0.05 1.3
      Attribute "displacementbound" "float sphere" [0.2]
      Displacement "ripples" "amplitude" 0.2 "wavelength" 0.02 "damping" 0
      Surface "constant"
      Sphere 1 -1 1 360
    WorldEnd)");
  EXPECT_GE(l.depths, 3);
  EXPECT_EQ(l.pixels, 0);
}


TEST(DiceStitch, TiltedDiskCracksOnlyWithoutStitching) {
  // A disk tilted 40 degrees seen from 3 away, its centre in view: its u edges are arcs (curved
  // in raster space: circles of 20-100 pixels around the centre's image), perspective makes the
  // two halves of an arc unequal in length, so across a T-junction the coarse side's rate and
  // the fine sides' rates disagree (docs/dice.md); ShadingRate 64 makes the chords they
  // disagree on 4-8 pixels long, so the arcs' sagitta opens cracks a sample wide. Gridsize 4:
  // many splits, to different depths around the centre.
  const char* rib = R"(
    Format 128 96 1
    Projection "perspective" "fov" 60
    PixelSamples 4 4
    PixelFilter "box" 1 1
    ShadingRate 64
    Option "limits" "gridsize" [4]
    WorldBegin
      Translate 0 0 3
      Rotate 40 1 0 0
      Surface "constant"
      Disk 0 3.5 360
    WorldEnd)";
  // The analytic image: the plane through (0, 0, 3) whose far side is the top of the frame
  // (z = 3 + y tan 40 in camera space), inside radius 3.5 of that point. A pixel is covered
  // when its four corners are inside radius 3.45 (the disk's image is convex).
  const double tan_half = std::tan(30.0 * M_PI / 180.0), c = std::cos(40.0 * M_PI / 180.0),
               s = std::sin(40.0 * M_PI / 180.0);
  auto inside = [&](double px, double py) {
    const double dx = (2.0 * px / 128.0 - 1.0) * (4.0 / 3.0) * tan_half;
    const double dy = (1.0 - 2.0 * py / 96.0) * tan_half;
    const double t = 3.0 * c / (c - s * dy);  // n = (0, -sin 40, cos 40), n·p = 3 cos 40
    if (!(t > 0)) return false;
    const double hx = t * dx, hy = t * dy, hz = t - 3.0;
    return hx * hx + hy * hy + hz * hz < 3.45 * 3.45;
  };
  auto covered = [&](int x, int y) {
    return inside(x, y) && inside(x + 1, y) && inside(x, y + 1) && inside(x + 1, y + 1);
  };
  int covered_count = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 128; ++x) covered_count += covered(x, y);
  EXPECT_GT(covered_count, 128 * 96 * 3 / 4);  // the mask is the disk, not a sliver of it

  const Leaks with = render_leaks(rib, true, covered);
  const Leaks without = render_leaks(rib, false, covered);
  EXPECT_GE(with.depths, 4);
  EXPECT_EQ(with.covered_pixels, 0);
  // Measured: 13 covered pixels leak without stitching (two cracks along arcs left and right
  // of the centre). The uncovered area above the disk's rim leaks alike with and without.
  EXPECT_GE(without.covered_pixels, 5);
  EXPECT_GT(without.pixels, with.pixels);
}
