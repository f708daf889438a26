// Binary RIB (RISpec 3.2.1 App. C.2): the spec's own Figure C.1 byte stream, binary output of
// the writer read back, ASCII and binary mixed, and gzip-compressed input.
#include <gtest/gtest.h>

#include "test_util.h"

using ribtest::cat;

namespace {

// Figure C.1 of RISpec 3.2.1, byte for byte.
const char kFigureC1[] =
    "version\212"
    "\003\007\256Error"
    "Handler\225"
    "printDis"
    "play\315\000\233t"
    "est.25.p"
    "ic\317\000\315\001\224f"
    "ile\317\001\315\002\224"
    "rgba\317\002Fo"
    "rmat\201\002\000\201"
    "\0013\200\001Clip"
    "ping\211\031\231\201"
    "'\020\314\272\232Wor"
    "ldBegin\246"
    "\272\314\207\227Decl"
    "are\246\207\315\003\231"
    "directio"
    "n\317\003\315\004\225po"
    "int\317\004\314\224\233"
    "LightSou"
    "rce\246\224\315\005\233"
    "windowli"
    "ght\317\005\200\001\317"
    "\003\310\003?\200\000\000\000"
    "\000\000\000\275\314\314\315\314"
    "\203\225Color\246"
    "\203\310\003?\200\000\000?"
    "\200\000\000?\200\000\000\314"
    "\237\233Orient"
    "ation\246\237\315"
    "\006\222lh\317\006\314\254"
    "\225Sides\246\254"
    "\200\001\314\177\236Att"
    "ributeBe"
    "gin\246\177\314\227\233"
    "MotionBe"
    "gin\246\227\310\002\000"
    "\000\000\000?\200\000\000\314"
    "\270\231Transl"
    "ate\246\270\212\001\353"
    "#\2116\226\212\001\214\314"
    "\314\260\226Spher"
    "e\246\260\200\002\211\2634"
    "\212\001\3633\201\000\257\314"
    "\230\231Motion"
    "End\246\230\314\200\234"
    "Attribut"
    "eEnd\246\200";

class Recorder : public ribparse::RiTarget {
 public:
  float version_ = 0, clip_near = 0, clip_far = 0;
  std::vector<float> translate_, sphere_, light_dir;
  std::string display_, light;
  int xres = 0, yres = 0, sides_ = 0, attribute_blocks = 0;
  void version(const ribparse::SourceLoc&, float v) override { version_ = v; }
  void display(const ribparse::SourceLoc&, std::string_view name, std::string_view type,
               std::string_view mode, const ribparse::ParamList&) override {
    display_ = std::string(name) + "|" + std::string(type) + "|" + std::string(mode);
  }
  void format(const ribparse::SourceLoc&, int x, int y, float) override { xres = x, yres = y; }
  void clipping(const ribparse::SourceLoc&, float n, float f) override { clip_near = n, clip_far = f; }
  void light_source(const ribparse::SourceLoc&, std::string_view name, std::string_view handle,
                    const ribparse::ParamList& p) override {
    light = std::string(name) + "#" + std::string(handle);
    auto d = p.get_floats("direction");
    light_dir.assign(d.begin(), d.end());
  }
  void sides(const ribparse::SourceLoc&, int n) override { sides_ = n; }
  void attribute_begin(const ribparse::SourceLoc&) override { ++attribute_blocks; }
  void translate(const ribparse::SourceLoc&, float x, float y, float z) override {
    translate_ = {x, y, z};
  }
  void sphere(const ribparse::SourceLoc&, float r, float a, float b, float t,
              const ribparse::ParamList&) override {
    sphere_ = {r, a, b, t};
  }
};

}  // namespace

TEST(RibBinary, DecodesFigureC1) {
  Recorder rec;
  ribparse::CollectingSink sink;
  ribparse::Parser parser(rec, sink);
  parser.parse_string(std::string_view(kFigureC1, sizeof kFigureC1 - 1), "figure_c1.rib");
  // The figure's motion block holds a Translate and a Sphere, which RISpec's own rule (one
  // request type per motion block) rejects: those are the only diagnostics.
  for (const auto& d : sink.diagnostics) EXPECT_EQ(d.code, ribparse::ErrorCode::BadMotion);
  EXPECT_EQ(sink.diagnostics.size(), 2u);
  EXPECT_NEAR(rec.version_, 3.03f, 1e-4);
  EXPECT_EQ(rec.display_, "test.25.pic|file|rgba");
  EXPECT_EQ(rec.xres, 512);
  EXPECT_EQ(rec.yres, 307);
  EXPECT_NEAR(rec.clip_near, 0.1f, 1e-4);
  EXPECT_EQ(rec.clip_far, 10000.f);
  EXPECT_EQ(rec.light, "windowlight#1");
  ASSERT_EQ(rec.light_dir.size(), 3u);
  EXPECT_FLOAT_EQ(rec.light_dir[2], -0.1f);
  EXPECT_EQ(rec.sides_, 1);
  EXPECT_EQ(rec.attribute_blocks, 1);
  ASSERT_EQ(rec.translate_.size(), 3u);
  EXPECT_NEAR(rec.translate_[0], 1.91851f, 1e-4);
  EXPECT_NEAR(rec.translate_[1], 0.213234f, 1e-4);
  EXPECT_NEAR(rec.translate_[2], 1.55f, 1e-4);
  EXPECT_TRUE(rec.sphere_.empty());
  // The figure leaves the world block open.
  EXPECT_FALSE(parser.finish());
  EXPECT_NE(sink.text().find("WorldBegin without WorldEnd at end of input"), std::string::npos);
}

TEST(RibBinary, WriterBinaryReadsBackToTheSameAscii) {
  const char* rib =
      "version 3.03\nDeclare \"amp\" \"uniform float\"\nFormat 320 240 1\n"
      "Display \"a long display name.tif\" \"file\" \"rgba\" \"origin\" [-3 70000]\n"
      "WorldBegin\nAttributeBegin\nSurface \"plastic\" \"Kd\" [0.25] \"amp\" 2\n"
      "PointsPolygons [3 3] [0 1 2 0 2 3] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]\n"
      "Basis \"catmull-rom\" 1 \"bezier\" 3\nLightSource \"spot\" \"key light\"\n"
      "AttributeEnd\nWorldEnd\n";
  auto ascii = cat(rib);
  ASSERT_TRUE(ascii.ok) << ascii.diags;
  ribparse::WriterOptions bin;
  bin.binary = true;
  auto binary = cat(rib, {}, bin);
  ASSERT_TRUE(binary.ok);
  EXPECT_NE(binary.out, ascii.out);
  EXPECT_LT(binary.out.find("\246"), binary.out.size());
  auto back = cat(binary.out);
  EXPECT_TRUE(back.ok) << back.diags;
  EXPECT_EQ(back.out, ascii.out);
}

TEST(RibBinary, MixedAsciiAndBinaryTokens) {
  // ASCII request names with binary arguments, and a binary-defined request with ASCII args.
  using namespace std::string_literals;
  std::string rib = "WorldBegin\nSphere \201\000\002 -1 1 \244\103\264\000\000\n"s +
                    "\314\001\225Sides\246\001 1\nWorldEnd\n";
  auto r = cat(rib);
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "WorldBegin\n  Sphere 2 -1 1 360\n  Sides 1\nWorldEnd\n");
}

TEST(RibBinary, GzipInputIsDetectedByContent) {
  std::string rib = "WorldBegin\nSphere 1 -1 1 360\nWorldEnd\n";
  auto r = cat(ribtest::gzip(rib), {}, {}, "scene.rib");  // no .gz suffix needed
  EXPECT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "WorldBegin\n  Sphere 1 -1 1 360\nWorldEnd\n");
}

TEST(RibBinary, CorruptGzipIsAnError) {
  std::string z = ribtest::gzip("WorldBegin\nWorldEnd\n");
  z.resize(z.size() / 2);
  auto r = cat(z, {}, {}, "broken.rib.gz");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.diags, "broken.rib.gz: error: truncated gzip data\n");
}

TEST(RibBinary, GzipBombIsBounded) {
  std::string big(4 << 20, ' ');
  ribparse::ParseOptions o;
  o.max_file_bytes = 1 << 20;
  auto r = cat(ribtest::gzip(big), o, {}, "bomb.rib");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diags.find("exceeds the limit"), std::string::npos);
}
