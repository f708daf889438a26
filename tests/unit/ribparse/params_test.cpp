// Parameter lists: declarations, inline declarations, Declare reaching the target, typed
// lookups with the looked-up flag, and value conversion.
#include <gtest/gtest.h>

#include "test_util.h"

using namespace ribparse;

namespace {

class SurfaceSpy : public RiTarget {
 public:
  std::vector<Param> last;
  std::vector<std::string> declared;
  const ParamList* live = nullptr;
  float kd = -1;
  std::vector<std::string> unused;
  void surface(const SourceLoc&, std::string_view, const ParamList& p) override {
    last.assign(p.begin(), p.end());
    kd = p.get_float("Kd", -1);
    unused.clear();
    for (const Param* u : p.unused()) unused.push_back(u->name);
  }
  void declare(const SourceLoc&, std::string_view name, std::string_view decl,
               const Declaration&) override {
    declared.push_back(std::string(name) + "=" + std::string(decl));
  }
};

std::vector<Param> surface_params(const std::string& rib, std::string* diags = nullptr) {
  SurfaceSpy spy;
  CollectingSink sink;
  parse_string(rib, "p.rib", spy, sink);
  if (diags) *diags = sink.text();
  return spy.last;
}

}  // namespace

TEST(RibParams, ParseDeclaration) {
  Declaration d;
  std::string name, err;
  ASSERT_TRUE(parse_declaration("varying color[2] c", &d, &name, &err));
  EXPECT_EQ(d.storage, StorageClass::Varying);
  EXPECT_EQ(d.type, ParamType::Color);
  EXPECT_EQ(d.array_size, 2);
  EXPECT_EQ(name, "c");
  ASSERT_TRUE(parse_declaration("float", &d, nullptr, &err));
  EXPECT_EQ(d.storage, StorageClass::Uniform);
  EXPECT_FALSE(d.has_storage);
  ASSERT_TRUE(parse_declaration("facevarying normal [3]", &d, nullptr, &err));
  EXPECT_EQ(d.storage, StorageClass::FaceVarying);
  EXPECT_EQ(d.array_size, 3);
  ASSERT_TRUE(parse_declaration("int foo[4]", &d, &name, &err));
  EXPECT_EQ(d.type, ParamType::Integer);
  EXPECT_EQ(d.array_size, 4);
  EXPECT_FALSE(parse_declaration("varying", &d, nullptr, &err));
  EXPECT_EQ(err, "missing type in declaration");
  EXPECT_FALSE(parse_declaration("float[0]", &d, nullptr, &err));
  EXPECT_FALSE(parse_declaration("float[x] a", &d, &name, &err));
  EXPECT_FALSE(parse_declaration("uniform float", &d, &name, &err));
  EXPECT_EQ(err, "missing parameter name in declaration");
}

TEST(RibParams, StandardTokensAreTyped) {
  auto p = surface_params("Surface \"s\" \"Kd\" 0.5 \"specularcolor\" [1 0 0] \"from\" [1 2 3] "
                          "\"texturename\" \"a.tx\"");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].type, ParamType::Float);
  EXPECT_EQ(p[1].type, ParamType::Color);
  EXPECT_EQ(p[1].components, 3);
  EXPECT_EQ(p[2].type, ParamType::Point);
  EXPECT_EQ(p[3].type, ParamType::String);
  EXPECT_EQ(p[3].strings[0], "a.tx");
  for (const auto& q : p) EXPECT_FALSE(q.inferred_type);
}

TEST(RibParams, DeclareIsGlobalAndReachesTheTarget) {
  SurfaceSpy spy;
  CollectingSink sink;
  parse_string("Declare \"amp\" \"uniform float[2]\"\nSurface \"s\" \"amp\" [1 2]\n", "d.rib", spy,
               sink);
  EXPECT_EQ(sink.text(), "");
  ASSERT_EQ(spy.declared.size(), 1u);
  EXPECT_EQ(spy.declared[0], "amp=uniform float[2]");
  ASSERT_EQ(spy.last.size(), 1u);
  EXPECT_EQ(spy.last[0].array_size, 2);
  EXPECT_EQ(spy.last[0].floats, (std::vector<float>{1, 2}));
}

TEST(RibParams, InlineDeclarationAppliesToOneItemOnly) {
  std::string diags;
  auto p = surface_params("Surface \"s\" \"uniform color tint\" [1 0 0]\n"
                          "Surface \"s\" \"tint\" [1 0 0]\n",
                          &diags);
  // The second use is undeclared: a shader parameter whose type is guessed.
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].inferred_type);
  EXPECT_EQ(p[0].type, ParamType::Float);
  EXPECT_EQ(p[0].array_size, 3);
  auto q = surface_params("Surface \"s\" \"uniform color tint\" [1 0 0]");
  EXPECT_TRUE(q[0].inline_declared);
  EXPECT_EQ(q[0].name, "tint");
  EXPECT_EQ(q[0].type, ParamType::Color);
}

TEST(RibParams, IntegersWidenToFloatsButFloatsDoNotNarrow) {
  auto p = surface_params("Surface \"s\" \"Kd\" [1]");
  EXPECT_EQ(p[0].floats, (std::vector<float>{1.f}));
  std::string diags;
  surface_params("Surface \"s\" \"uniform integer n\" [2.5]", &diags);
  EXPECT_NE(diags.find("must hold integers, found 2.5"), std::string::npos);
  auto q = surface_params("Surface \"s\" \"uniform integer n\" [3.0]");
  EXPECT_EQ(q[0].ints, (std::vector<int>{3}));
}

TEST(RibParams, LookupHelpersAndUnusedFlag) {
  SurfaceSpy spy;
  CollectingSink sink;
  parse_string("Surface \"s\" \"Kd\" 0.7 \"Ks\" 0.2", "u.rib", spy, sink);
  EXPECT_FLOAT_EQ(spy.kd, 0.7f);
  EXPECT_EQ(spy.unused, (std::vector<std::string>{"Ks"}));
}

TEST(RibParams, ParamListHelpersOnAbsentAndMismatchedNames) {
  ParamList pl;
  Param& p = pl.add();
  p.name = "n";
  p.type = ParamType::Integer;
  p.ints = {4};
  Param& s = pl.add();
  s.name = "name";
  s.type = ParamType::String;
  s.strings = {"x"};
  EXPECT_EQ(pl.get_int("n", 0), 4);
  EXPECT_FLOAT_EQ(pl.get_float("n", 0), 4.f);
  EXPECT_EQ(pl.get_string("name", "d"), "x");
  EXPECT_EQ(pl.get_string("n", "d"), "d");
  EXPECT_FLOAT_EQ(pl.get_float("missing", 9), 9.f);
  EXPECT_TRUE(pl.get_floats("name").empty());
  EXPECT_EQ(pl.unused().size(), 0u);
  pl.clear();
  EXPECT_TRUE(pl.empty());
  EXPECT_EQ(pl.add().name, "");  // reused storage comes back cleared
}

TEST(RibParams, ColorSamplesChangesColorSize) {
  auto r = ribtest::cat("ColorSamples [1 1 1 0.5 0.5 0.5] [1 0.5 1 0.5 1 0.5]\n"
                        "WorldBegin\nColor [0.1 0.2]\n"
                        "Polygon \"P\" [0 0 0 1 0 0 1 1 0] \"Cs\" [1 0 1 0 1 0]\nWorldEnd\n");
  EXPECT_TRUE(r.ok) << r.diags;
  auto bad = ribtest::cat("ColorSamples [1 1 1 0.5 0.5 0.5] [1 0.5 1 0.5 1 0.5]\nColor [1 1 1]\n");
  EXPECT_NE(bad.diags.find("badcolor: expected 2 components, found 3"), std::string::npos);
}

TEST(RibParams, StandardNameWithOtherShapeOnAShaderFallsBackToInferred) {
  // "intensity" is a float in the standard lights; a custom shader may make it a color, and a
  // renderer that knows the shader decides.
  auto p = surface_params("Surface \"custom\" \"intensity\" [1 0.5 0.25]");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].inferred_type);
  EXPECT_EQ(p[0].array_size, 3);
  // A Declare in the stream is binding, though.
  std::string diags;
  surface_params("Declare \"intensity\" \"uniform float\"\nSurface \"custom\" \"intensity\" [1 0.5]",
                 &diags);
  EXPECT_NE(diags.find("warning: Surface: parameter \"intensity\" has 2 values, expected 1: the extra values are ignored"),
            std::string::npos)
      << diags;
}
