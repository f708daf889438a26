// Lenient RIB through the real parser into SceneBuilder: what the renderer keeps of requests
// real files carry (issue 11). The images are checked end to end by tests/lenient/.
#include <gtest/gtest.h>

#include "dice/scene_builder.h"
#include "ribparse/parser.h"
#include "test_util.h"

using namespace dice;

namespace {
using test::build;

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

// Option requests inside the world block are reported and ignored: the frame is the one set
// up before WorldBegin (what Aqsis and Pixie do with conformance lenient/wrong_block).
TEST(DiceLenient, OptionsInsideTheWorldAreIgnored) {
  auto b = build(R"(
    Format 320 240 1
    PixelSamples 4 4
    Projection "perspective" "fov" 40
    WorldBegin
      Format 640 480 1
      Option "limits" "bucketsize" [8 8]
      Imager "background" "uniform color background" [1 0 0]
      Projection "perspective" "fov" 90
      PixelSamples 1 1
      Sphere 1 -1 1 360
    WorldEnd)");
  ASSERT_EQ(b->scenes.size(), 1u) << b->sink.text();
  EXPECT_TRUE(b->ok) << b->sink.text();
  const Scene& s = b->scenes[0];
  EXPECT_EQ(s.camera.xres(), 320);
  EXPECT_EQ(s.camera.yres(), 240);
  EXPECT_FLOAT_EQ(s.camera.options().fov, 40.0f);
  EXPECT_TRUE(s.options.imager.empty());
  EXPECT_EQ(s.options.hider.xsamples, 4);
  EXPECT_NE(s.options.bucket_size[0], 8);
  EXPECT_EQ(count(b->sink.text(), "warning: "), 5u) << b->sink.text();
  EXPECT_EQ(s.objects.size(), 1u);
}

// Requests of PRMan and later RISpec versions: each warned about once by name and ignored;
// GeometricRepresentation "primitive" is what every primitive is here (no warning).
TEST(DiceLenient, ExtensionRequestsWarnOnceAndAreIgnored) {
  auto b = build(R"(
    Camera "world" "float[2] shutteropening" [0 1]
    WorldBegin
      GeometricRepresentation "primitive"
      Shader "noise" "n1" "float freq" 4
      Shader "noise" "n2" "float freq" 8
      GeometricRepresentation "points"
      Attribute "visibility" "int camera" [1]
      Sphere 1 -1 1 360
    WorldEnd)");
  ASSERT_EQ(b->scenes.size(), 1u) << b->sink.text();
  const std::string text = b->sink.text();
  EXPECT_EQ(count(text, "warning: "), 3u) << text;
  EXPECT_EQ(count(text, "test.rib:2:5: warning: Camera is not supported: the request is ignored"),
            1u)
      << text;
  EXPECT_EQ(count(text, "Shader is not supported"), 1u) << text;
  EXPECT_EQ(count(text, "test.rib:7:7: warning: GeometricRepresentation is not supported"), 1u)
      << text;
  EXPECT_EQ(b->scenes[0].objects.size(), 1u);
  EXPECT_EQ(count(text, "error"), 0u) << text;
}

// A failing request costs that request only: the primitives around it are in the scene.
TEST(DiceLenient, AFailingRequestCostsOnlyItself) {
  auto b = build(R"(
    WorldBegin
      Sphere 1 -1 1 360
      Polygon "P" [0 0 0 1 0 0 1 1 0] "Cs" [1 0 0 0 1 0]
      Basis "nosuch" 3 "bezier" 3
      ReadArchive "nosuch.rib"
      Sphere 1 -1 1
      PatchMesh "bilinear" 2 "nowrap" 2 "nowrap" "P" [0 0 0 1 0 0 0 1 0 1 1 0]
      PointsGeneralPolygons [2] [3 2] [0 1 2 0 1] "P" [0 0 0 1 0 0 1 1 0]
      Disk 0 1 360
    WorldEnd)");
  ASSERT_EQ(b->scenes.size(), 1u) << b->sink.text();
  EXPECT_FALSE(b->ok);
  const std::string text = b->sink.text();
  EXPECT_EQ(count(text, "error: "), 4u) << text;
  ASSERT_EQ(b->scenes[0].objects.size(), 4u) << text;
  EXPECT_EQ(b->scenes[0].objects[0].request, "Sphere");
  EXPECT_EQ(b->scenes[0].objects[1].request, "Patch");  // a one-patch PatchMesh ("nowrap" = nonperiodic)
  EXPECT_EQ(b->scenes[0].objects[2].request, "PointsGeneralPolygons");
  EXPECT_EQ(b->scenes[0].objects[3].request, "Disk");
}

// Search paths written on Windows: backslashes, ";" separators and drive letters (a backslash
// that starts a C escape, "\\r", must be doubled in RIB as always).
TEST(DiceLenient, WindowsSearchPaths) {
  auto b = build(R"(
    Option "searchpath" "shader" "..\shaders"
    Option "searchpath" "shader" "C:\\rib\\shaders;&:@" "texture" "maps\wood;.\maps"
    WorldBegin Sphere 1 -1 1 360 WorldEnd)");
  ASSERT_EQ(b->scenes.size(), 1u) << b->sink.text();
  EXPECT_EQ(b->sink.text(), "");
  EXPECT_EQ(b->scenes[0].options.shader_path,
            (std::vector<std::string>{"C:/rib/shaders", "../shaders", "@"}));
  EXPECT_EQ(b->scenes[0].options.texture_path, (std::vector<std::string>{"maps/wood", "./maps"}));
}
