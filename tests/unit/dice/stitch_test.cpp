// T-junctions between grids split to different depths: surfaces that split unevenly (a plane in
// strong perspective, a sphere seen from close by with its pole in view), displaced so that
// any crack opens wide, rendered over an empty background: no pixel may let the background
// through (alpha < 1). (Neither scene was seen to leak without stitching either: they guard it.)
#include <gtest/gtest.h>

#include <algorithm>

#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

using namespace dice;

namespace {

struct Leaks {
  int pixels = 0;       // pixels whose alpha is below 1
  uint64_t grids = 0;
  int depths = 0;       // distinct split depths among the diced grids
};

Leaks render_leaks(const std::string& rib) {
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
  EXPECT_TRUE(r.render(fb, RenderOptions{})) << sink.text();
  for (size_t i = 3; i < fb.rgba().size(); i += 4) out.pixels += fb.rgba()[i] < 1.0f - 1e-5f;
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
