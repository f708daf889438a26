// Maps made from RIB (MakeTexture, MakeLatLongEnvironment, MakeCubeFaceEnvironment, MakeShadow)
// and depth maps written by the "zfile" / "shadow" displays, checked against known answers:
// the made files are tiled MIP maps holding the source texels; each cube face lands where the
// RISpec orientation table puts it; a shadow cast by a half-plane ends at its analytic edge.
#include <Imath/ImathVec.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dice/output/display.h"
#include "dice/output/framebuffer.h"
#include "dice/output/maps.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

namespace fs = std::filesystem;
using namespace dice;

namespace {

// Each test runs in its own scratch folder (relative map names resolve there).
class DiceMaps : public ::testing::Test {
 protected:
  void SetUp() override {
    old_ = fs::current_path();
    dir_ = fs::temp_directory_path() /
           ("buffy_maps_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::current_path(dir_);
  }
  void TearDown() override {
    fs::current_path(old_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Parses the RIB, renders every frame and writes its displays (as `buffy render` does).
  // Returns the diagnostics' text; the last frame's framebuffer stays in fb_.
  std::string run(const std::string& rib, int* errors = nullptr) {
    ribparse::CollectingSink sink;
    ShaderLibrary lib(sink, std::vector<std::string>{BUFFY_SHADER_DIR, dir_.string()});
    SceneBuilder builder(sink, [&](Scene& s) {
      std::vector<DisplayRequest> displays;
      for (DisplayRequest d : s.options.displays) {
        std::string err;
        EXPECT_TRUE(resolve_display(d, {}, err)) << err;
        displays.push_back(d);
      }
      Renderer r(s, lib, sink);
      EXPECT_TRUE(r.prepare());
      fb_ = std::make_unique<Framebuffer>(s.options.hider, std::vector<AovSpec>{});
      EXPECT_TRUE(r.render(*fb_, RenderOptions{}));
      for (const DisplayRequest& d : displays)
        EXPECT_TRUE(write_display(*fb_, d, {}, [&](const std::string& m) { ADD_FAILURE() << m; }));
    });
    builder.set_rib_path((dir_ / "test.rib").string());
    ribparse::parse_string(rib, "test.rib", builder, sink);
    if (errors) *errors = builder.errors();
    return sink.text();
  }

  static void write_constant(const std::string& name, int w, int h, const float* rgb) {
    OIIO::ImageBuf b(OIIO::ImageSpec(w, h, 3, OIIO::TypeFloat));
    OIIO::ImageBufAlgo::fill(b, {rgb[0], rgb[1], rgb[2]});
    ASSERT_TRUE(b.write(name, OIIO::TypeUInt8));
  }

  fs::path old_, dir_;
  std::unique_ptr<Framebuffer> fb_;
};

const float kFaceColours[6][3] = {{1, 0, 0}, {0, 1, 1}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, 1, 0}};
const char* kFaceNames[6] = {"px.tif", "nx.tif", "py.tif", "ny.tif", "pz.tif", "nz.tif"};

}  // namespace

TEST_F(DiceMaps, MakeTextureWritesATiledMipMapWithTheWrapModes) {
  OIIO::ImageBuf checker(OIIO::ImageSpec(64, 64, 3, OIIO::TypeFloat));
  const float white[] = {1, 1, 1}, blue[] = {0, 0, 1};
  OIIO::ImageBufAlgo::checker(checker, 8, 8, 1, white, blue);
  ASSERT_TRUE(checker.write("c.tif", OIIO::TypeUInt8));
  int errors = -1;
  const std::string log = run(R"(MakeTexture "c.tif" "c.tex" "periodic" "clamp" "gaussian" 2 2)", &errors);
  EXPECT_EQ(errors, 0) << log;
  OIIO::ImageBuf tex("c.tex");
  ASSERT_TRUE(tex.init_spec("c.tex", 0, 0)) << tex.geterror();
  EXPECT_EQ(tex.spec().tile_width, 64);
  EXPECT_EQ(tex.nmiplevels(), 7);  // 64 → 1
  EXPECT_EQ(tex.spec().get_string_attribute("wrapmodes"), "periodic,clamp");
  // The top level holds the source texels.
  ASSERT_TRUE(tex.read(0, 0, true, OIIO::TypeFloat));
  float px[3];
  tex.getpixel(3, 3, px);
  EXPECT_NEAR(px[2], 1.0f, 1e-3f);
  EXPECT_NEAR(px[0], 1.0f, 1e-3f);
  tex.getpixel(11, 3, px);
  EXPECT_NEAR(px[0], 0.0f, 1e-3f);
}

TEST_F(DiceMaps, BadRequestsAreErrorsOfThatRequestOnly) {
  const float grey[] = {0.5f, 0.5f, 0.5f};
  write_constant("g.tif", 8, 8, grey);
  int errors = -1;
  const std::string log = run(R"(MakeTexture "missing.tif" "a.tex" "black" "black" "box" 1 1
MakeTexture "g.tif" "b.tex" "repeat" "black" "box" 1 1
MakeTexture "g.tif" "c.tex" "black" "black" "lanczos99" 1 1
MakeShadow "g.tif" "d.shad"
MakeCubeFaceEnvironment "g.tif" "g.tif" "g.tif" "g.tif" "g.tif" "missing.tif" "e.env" 90 "box" 1 1
MakeTexture "g.tif" "ok.tex" "black" "black" "box" 1 1
)",
                              &errors);
  EXPECT_EQ(errors, 5) << log;
  EXPECT_NE(log.find("test.rib:1:"), std::string::npos) << log;
  EXPECT_NE(log.find("cannot find picture \"missing.tif\""), std::string::npos) << log;
  EXPECT_NE(log.find("unknown wrap mode \"repeat\""), std::string::npos) << log;
  EXPECT_NE(log.find("unknown filter \"lanczos99\""), std::string::npos) << log;
  EXPECT_NE(log.find("no worldtocamera/worldtoscreen"), std::string::npos) << log;
  for (const char* f : {"a.tex", "b.tex", "c.tex", "d.shad", "e.env"}) EXPECT_FALSE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists("ok.tex"));
}

TEST_F(DiceMaps, CubeFacesLandWhereTheOrientationTableSaysAndLatLongIsZUp) {
  for (int f = 0; f < 6; ++f) write_constant(kFaceNames[f], 16, 16, kFaceColours[f]);
  // The px face: its left half (towards +z, the face's "right" axis being -z) black.
  {
    OIIO::ImageBuf b(OIIO::ImageSpec(16, 16, 3, OIIO::TypeFloat));
    OIIO::ImageBufAlgo::fill(b, {1.0f, 0.0f, 0.0f});
    OIIO::ImageBufAlgo::fill(b, {0.0f, 0.0f, 0.0f}, OIIO::ROI(0, 8, 0, 16));
    ASSERT_TRUE(b.write("px.tif", OIIO::TypeUInt8));
  }
  // A lat-long map: top half (north, +z) white, bottom black.
  {
    OIIO::ImageBuf b(OIIO::ImageSpec(64, 32, 3, OIIO::TypeFloat));
    OIIO::ImageBufAlgo::fill(b, {1.0f, 1.0f, 1.0f}, OIIO::ROI(0, 64, 0, 16));
    ASSERT_TRUE(b.write("ll.tif", OIIO::TypeUInt8));
  }
  int errors = -1;
  const std::string log = run(R"(MakeCubeFaceEnvironment "px.tif" "nx.tif" "py.tif" "ny.tif" "pz.tif" "nz.tif" "cube.env" 90 "box" 1 1
MakeLatLongEnvironment "ll.tif" "ll.env" "box" 1 1
)",
                              &errors);
  ASSERT_EQ(errors, 0) << log;
  OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
  ts->attribute("latlong_up", "z");  // as slander's TextureAccess reads them
  OIIO::TextureOpt opt;
  auto look = [&](const char* file, Imath::V3f d, float* rgb) {
    const Imath::V3f zero(0.0f);
    EXPECT_TRUE(ts->environment(OIIO::ustring(file), opt, d, zero, zero, 3, rgb)) << ts->geterror();
  };
  float c[3];
  const Imath::V3f axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 1; f < 6; ++f) {
    SCOPED_TRACE(kFaceNames[f]);
    look("cube.env", axes[f], c);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], kFaceColours[f][k], 0.02f);
  }
  look("cube.env", Imath::V3f(1, 0, -0.5f), c);  // right half of px: red
  EXPECT_NEAR(c[0], 1.0f, 0.02f);
  look("cube.env", Imath::V3f(1, 0, 0.5f), c);  // left half of px: black
  EXPECT_NEAR(c[0], 0.0f, 0.02f);
  // Seams: directions either side of the +x/+y edge (6° off it, a face texel is 5.6°) see
  // their own faces.
  look("cube.env", Imath::V3f(1, 0.8f, -0.5f), c);
  EXPECT_NEAR(c[0], 1.0f, 0.05f);
  look("cube.env", Imath::V3f(0.8f, 1, 0.0f), c);
  EXPECT_NEAR(c[1], 1.0f, 0.05f);
  look("ll.env", Imath::V3f(0.3f, 0.2f, 1), c);
  EXPECT_NEAR(c[0], 1.0f, 0.02f);
  look("ll.env", Imath::V3f(0.3f, 0.2f, -1), c);
  EXPECT_NEAR(c[0], 0.0f, 0.02f);
  OIIO::TextureSystem::destroy(ts);
}

namespace {

// A light looking straight down (world -y) over the floor y = 0 (x, z in [-2, 2]); in the map
// frame a half plane at y = 1 covers x < 0.5. The beauty frame sees only the floor from the
// same place, lit by a shadowed solar light: lit where x > 0.5, i.e. 24 of 64 columns.
const char* kShadowLight = R"(
light sunshadow(string shadowname = ""; float bias = 0.01;) {
  solar(vector "world" (0, -1, 0), 0) {
    Cl = 1 - shadow(shadowname, Ps, "bias", bias, "samples", 16);
  }
}
)";

std::string shadow_scene(const std::string& map_display, const std::string& make, const std::string& map) {
  const std::string camera = R"(
  Projection "orthographic"
  ScreenWindow -2 2 -2 2
  Translate 0 0 5
  Rotate -90 1 0 0
)";
  const std::string floor = R"(Polygon "P" [-2 0 -2  2 0 -2  2 0 2  -2 0 2]
)";
  return "FrameBegin 1\n  Format 128 128 1\n  PixelSamples 1 1\n  PixelFilter \"box\" 1 1\n" +
         map_display + camera + "  WorldBegin\n" + floor +
         "  Polygon \"P\" [-3 1 -3  0.5 1 -3  0.5 1 3  -3 1 3]\n  WorldEnd\nFrameEnd\n" + make +
         "FrameBegin 2\n  Format 64 64 1\n  PixelSamples 4 4\n  PixelFilter \"box\" 1 1\n" + camera +
         "  WorldBegin\n  LightSource \"sunshadow\" 1 \"string shadowname\" \"" + map + "\"\n" +
         "  Surface \"matte\" \"Ka\" 0 \"Kd\" 1\n" + floor + "  WorldEnd\nFrameEnd\n";
}

}  // namespace

TEST_F(DiceMaps, ShadowEdgeIsAtTheOccludersEdge) {
  { std::ofstream("sunshadow.sl") << kShadowLight; }
  struct Case {
    const char* name;
    std::string display, make, map;
  };
  const Case cases[] = {
      {"zfile + MakeShadow", "  Display \"light.z\" \"zfile\" \"z\"\n",
       "MakeShadow \"light.z\" \"light.shad\"\n", "light.shad"},
      {"shadow display", "  Display \"direct.shad\" \"shadow\" \"z\"\n", "", "direct.shad"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    int errors = -1;
    const std::string log = run(shadow_scene(c.display, c.make, c.map), &errors);
    ASSERT_EQ(errors, 0) << log;
    ASSERT_TRUE(fb_);
    ASSERT_EQ(fb_->width(), 64);
    // Depth map header: the light camera's matrices.
    OIIO::ImageBuf map(c.map);
    ASSERT_TRUE(map.init_spec(c.map, 0, 0)) << map.geterror();
    EXPECT_NE(map.spec().find_attribute("worldtocamera", OIIO::TypeMatrix), nullptr);
    EXPECT_NE(map.spec().find_attribute("worldtoscreen", OIIO::TypeMatrix), nullptr);
    for (int y : {5, 32, 60}) {
      double lit = 0;
      for (int x = 0; x < 64; ++x) lit += fb_->rgba_at(x, y)[0];
      EXPECT_NEAR(lit, 24.0, 0.75) << "row " << y;  // (2 - 0.5) / 4 of 64 columns
      EXPECT_NEAR(fb_->rgba_at(38, y)[0], 0.0f, 0.02f);
      EXPECT_NEAR(fb_->rgba_at(42, y)[0], 1.0f, 0.02f);
    }
  }
}

// `buffy render --frames 2` skips the depth frame: MakeShadow then uses the map already on disk,
// or, when there is none, says which frame writes it.
TEST_F(DiceMaps, MakeShadowAfterASkippedDepthFrameUsesTheFileOrNamesTheFrame) {
  { std::ofstream("sunshadow.sl") << kShadowLight; }
  const std::string rib = shadow_scene("  Display \"light.z\" \"zfile\" \"z\"\n",
                                       "MakeShadow \"light.z\" \"light.shad\"\n", "light.shad");
  auto skip_first = [&](std::string& log) {
    ribparse::CollectingSink sink;
    ShaderLibrary lib(sink, std::vector<std::string>{BUFFY_SHADER_DIR, dir_.string()});
    int rendered = 0;
    SceneBuilder builder(sink, [&](Scene& s) {
      if (s.options.frame == 1) return;  // as --frames 2 does
      Renderer r(s, lib, sink);
      EXPECT_TRUE(r.prepare());
      Framebuffer fb(s.options.hider, {});
      r.render(fb, RenderOptions{});
      ++rendered;
    });
    builder.set_rib_path((dir_ / "test.rib").string());
    ribparse::parse_string(rib, "test.rib", builder, sink);
    log = sink.text();
    EXPECT_EQ(rendered, 1);
    return builder.errors();
  };
  std::string log;
  EXPECT_EQ(skip_first(log), 1) << log;
  EXPECT_NE(log.find("cannot find picture \"light.z\" (frame 1's Display \"zfile\" writes it"),
            std::string::npos) << log;
  EXPECT_NE(log.find("--frames"), std::string::npos) << log;
  // Once the whole file has rendered, light.z is on disk and the skipping run finds it.
  int errors = -1;
  log = run(rib, &errors);
  ASSERT_EQ(errors, 0) << log;
  fs::remove("light.shad");
  EXPECT_EQ(skip_first(log), 0) << log;
  EXPECT_TRUE(fs::exists("light.shad"));
}

// Option "limits" "texturememory" (KB) reaches OpenImageIO's cache: a shader reads the bound
// back from the cache through option("limits:texturememory").
TEST_F(DiceMaps, TextureMemoryOptionReachesTheCache) {
  { std::ofstream("texmem.sl") << "surface texmem() { float kb = -1; option(\"limits:texturememory\", kb); Ci = kb / 10000; Oi = 1; }\n"; }
  for (int kb : {5120, 20480}) {
    const std::string rib = "Option \"limits\" \"texturememory\" [" + std::to_string(kb) +
                            "]\nFormat 8 8 1\nPixelSamples 1 1\nWorldBegin\nSurface \"texmem\"\n"
                            "Translate 0 0 5\nPolygon \"P\" [-9 -9 0  9 -9 0  9 9 0  -9 9 0]\nWorldEnd\n";
    int errors = -1;
    const std::string log = run(rib, &errors);
    ASSERT_EQ(errors, 0) << log;
    ASSERT_TRUE(fb_);
    EXPECT_NEAR(fb_->rgba_at(4, 4)[0], float(kb) / 10000.0f, 1e-4f) << kb;
  }
}

// The standard library's shadowdistant: the same map and floor as above, lit by
// `LightSource "shadowdistant"` pointing straight down: lit where x > 0.5.
TEST_F(DiceMaps, ShadowDistantShadowsWhereTheMapSays) {
  std::string rib = shadow_scene("  Display \"light.z\" \"zfile\" \"z\"\n",
                                 "MakeShadow \"light.z\" \"light.shad\"\n", "light.shad");
  const std::string light = "LightSource \"sunshadow\" 1 \"string shadowname\" \"light.shad\"";
  ASSERT_NE(rib.find(light), std::string::npos);
  rib.replace(rib.find(light), light.size(),
              "LightSource \"shadowdistant\" 1 \"from\" [0 1 0] \"to\" [0 0 0] "
              "\"shadowname\" \"light.shad\" \"bias\" 0.01");
  int errors = -1;
  const std::string log = run(rib, &errors);
  ASSERT_EQ(errors, 0) << log;
  ASSERT_TRUE(fb_);
  for (int y : {5, 32, 60}) {
    double lit = 0;
    for (int x = 0; x < 64; ++x) lit += fb_->rgba_at(x, y)[0];
    EXPECT_NEAR(lit, 24.0, 0.75) << "row " << y;
    EXPECT_NEAR(fb_->rgba_at(38, y)[0], 0.0f, 0.02f);
    EXPECT_NEAR(fb_->rgba_at(42, y)[0], 1.0f, 0.02f);
  }
}

// The standard library's shadowpoint: six 90-degree depth maps from a light at (0, 2, 0), one
// per world axis; five balls at height 1 (below the light and 1.5 out along +x, -x, +z, -z) cast
// shadows centred on the floor at the origin and 3 out along each axis. The beauty frame sees
// the floor alone from above (x, z in [-4, 4]). Each shadow is found only in its own face's
// map: the floor 3 out along x is outside the -y map's frustum, so a light reading the wrong
// map would leave it lit.
TEST_F(DiceMaps, ShadowPointLooksUpEachDirectionInItsFacesMap) {
  const char* faces[6][2] = {{"px", "Rotate -90 0 1 0"}, {"nx", "Rotate 90 0 1 0"},
                             {"py", "Rotate 90 1 0 0"},  {"ny", "Rotate -90 1 0 0"},
                             {"pz", ""},                 {"nz", "Rotate 180 0 1 0"}};
  const std::string floor = "  Polygon \"P\" [-4 0 -4  4 0 -4  4 0 4  -4 0 4]\n";
  std::string rib;
  for (int f = 0; f < 6; ++f) {
    const std::string n = faces[f][0];
    rib += "FrameBegin " + std::to_string(f + 1) +
           "\n  Format 64 64 1\n  PixelSamples 1 1\n  PixelFilter \"box\" 1 1\n"
           "  Display \"" + n + ".z\" \"zfile\" \"z\"\n  Clipping 0.05 20\n"
           "  Projection \"perspective\" \"fov\" 90\n  " + faces[f][1] +
           "\n  Translate 0 -2 0\n  WorldBegin\n" + floor;
    for (const char* at : {"0 1 0", "1.5 1 0", "-1.5 1 0", "0 1 1.5", "0 1 -1.5"})
      rib += std::string("  TransformBegin Translate ") + at +
             " Sphere 0.3 -0.3 0.3 360 TransformEnd\n";
    rib += "  WorldEnd\nFrameEnd\nMakeShadow \"" + n + ".z\" \"" + n + ".shad\"\n";
  }
  rib += "FrameBegin 7\n  Format 64 64 1\n  PixelSamples 2 2\n  PixelFilter \"box\" 1 1\n"
         "  Projection \"orthographic\"\n  ScreenWindow -4 4 -4 4\n"
         "  Translate 0 0 5\n  Rotate -90 1 0 0\n  WorldBegin\n"
         "  LightSource \"shadowpoint\" 1 \"from\" [0 2 0] \"intensity\" 20 \"bias\" 0.02"
         " \"sfpx\" \"px.shad\" \"sfnx\" \"nx.shad\" \"sfpy\" \"py.shad\""
         " \"sfny\" \"ny.shad\" \"sfpz\" \"pz.shad\" \"sfnz\" \"nz.shad\"\n"
         "  Surface \"matte\" \"Ka\" 0 \"Kd\" 1\n" + floor + "  WorldEnd\nFrameEnd\n";
  int errors = -1;
  const std::string log = run(rib, &errors);
  ASSERT_EQ(errors, 0) << log;
  ASSERT_TRUE(fb_);
  ASSERT_EQ(fb_->width(), 64);
  // Pixel (c, r) sees the floor point x = (c + 0.5) / 8 - 4 (z likewise along the rows).
  auto at = [&](int c, int r) { return fb_->rgba_at(c, r)[0]; };
  // Shadow centres: the origin (-y map) and 3 out along +x, -x (x maps), +z, -z (z maps).
  for (auto [c, r] : {std::pair{31, 31}, {55, 31}, {8, 31}, {31, 55}, {31, 8}})
    EXPECT_LT(at(c, r), 0.03f) << "shadow at pixel " << c << "," << r;
  // Lit floor 3 out along x, 2.5 to either side in z (x maps): 20 · 2 / 19.25^1.5 = 0.47.
  for (auto [c, r] : {std::pair{55, 11}, {55, 51}, {8, 11}, {8, 51}})
    EXPECT_NEAR(at(c, r), 0.47f, 0.05f) << "lit at pixel " << c << "," << r;
}
