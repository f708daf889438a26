// shaders_test: the shaders that ship in scenes/ compile with giles, in-process.
//   scenes/shaders/*.sl          the fifteen standard shaders: compile, and their parameter
//                                names, types, storage and literal defaults match RISpec 3.2.1
//                                Appendix A (read back from the .slc symbol table)
//   scenes/shaders/examples/*.sl the debugging examples: compile, with the expected shader type
//   scenes/corpus/*.sl           the classic-style corpus: every file compiles (one test each)
// Sources are read from the source tree (BUFFY_SCENES_DIR); nothing is written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "giles/compiler.h"

namespace {

namespace fs = std::filesystem;

const fs::path kScenes = BUFFY_SCENES_DIR;

giles::Result compile_file(const fs::path& path,
                           std::vector<std::pair<std::string, std::string>> defines = {}) {
  giles::Options options;
  options.include_paths.push_back((kScenes / "corpus" / "include").string());
  options.defines = std::move(defines);
  giles::Compiler compiler(options);
  return compiler.compile(path.string());
}

giles::ShaderInfo info_of(const giles::Result& result) {
  giles::ShaderInfo info;
  std::vector<giles::Diagnostic> diags;
  EXPECT_TRUE(giles::read_shader_info(result.slc, info, diags));
  return info;
}

std::vector<double> numbers_in(const std::string& text) {
  static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::vector<double> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number);
       it != std::sregex_iterator(); ++it)
    out.push_back(std::strtod(it->str().c_str(), nullptr));
  return out;
}

// One expected parameter. `value` is the literal default; for colours the three components
// are equal to it. Defaults that are expressions (space-qualified points, radians(30)) are
// marked `literal = false` and only their name/type are checked.
struct Param {
  std::string name;
  std::string type;
  double value = 0;
  bool literal = true;
  std::string text;  // for string defaults: the expected string contents
};
Param num(std::string name, std::string type, double value) {
  return Param{std::move(name), std::move(type), value, true, ""};
}
Param expr(std::string name, std::string type) {
  return Param{std::move(name), std::move(type), 0, false, ""};
}
Param str(std::string name, std::string text) {
  return Param{std::move(name), "string", 0, true, std::move(text)};
}

struct Standard {
  std::string name;
  std::string type;
  std::vector<Param> params;
};

const std::vector<Standard>& standard_shaders() {
  static const std::vector<Standard> shaders = {
      {"null", "surface", {}},
      {"constant", "surface", {}},
      {"matte", "surface", {num("Ka", "float", 1), num("Kd", "float", 1)}},
      {"metal", "surface", {num("Ka", "float", 1), num("Ks", "float", 1), num("roughness", "float", 0.1)}},
      {"shinymetal",
       "surface",
       {num("Ka", "float", 1),
        num("Ks", "float", 1),
        num("Kr", "float", 1),
        num("roughness", "float", 0.1),
        str("texturename", "")}},
      {"plastic",
       "surface",
       {num("Ka", "float", 1),
        num("Kd", "float", 0.5),
        num("Ks", "float", 0.5),
        num("roughness", "float", 0.1),
        num("specularcolor", "color", 1)}},
      {"paintedplastic",
       "surface",
       {num("Ka", "float", 1),
        num("Kd", "float", 0.5),
        num("Ks", "float", 0.5),
        num("roughness", "float", 0.1),
        num("specularcolor", "color", 1),
        str("texturename", "")}},
      {"ambientlight", "light", {num("intensity", "float", 1), num("lightcolor", "color", 1)}},
      {"distantlight",
       "light",
       {num("intensity", "float", 1),
        num("lightcolor", "color", 1),
        expr("from", "point"),
        expr("to", "point")}},
      {"pointlight",
       "light",
       {num("intensity", "float", 1), num("lightcolor", "color", 1), expr("from", "point")}},
      {"spotlight",
       "light",
       {num("intensity", "float", 1),
        num("lightcolor", "color", 1),
        expr("from", "point"),
        expr("to", "point"),
        expr("coneangle", "float"),
        expr("conedeltaangle", "float"),
        num("beamdistribution", "float", 2)}},
      {"depthcue",
       "volume",
       {num("mindistance", "float", 0), num("maxdistance", "float", 1), num("background", "color", 0)}},
      {"fog", "volume", {num("distance", "float", 1), num("background", "color", 0)}},
      {"bumpy",
       "displacement",
       {num("Km", "float", 1), num("amplitude", "float", 1), str("texturename", "")}},
      {"background", "imager", {num("background", "color", 1)}},
  };
  return shaders;
}

TEST(Shaders, StandardLibraryHasFifteenShaders) {
  EXPECT_EQ(standard_shaders().size(), 15u);
  for (const auto& s : standard_shaders())
    EXPECT_TRUE(fs::exists(kScenes / "shaders" / (s.name + ".sl"))) << s.name;
}

TEST(Shaders, StandardShadersCompileWithSpecParameters) {
  for (const auto& expected : standard_shaders()) {
    SCOPED_TRACE(expected.name);
    giles::Result result = compile_file(kScenes / "shaders" / (expected.name + ".sl"));
    ASSERT_TRUE(result.ok) << result.diagnostics_text();
    EXPECT_EQ(result.shader_name, expected.name);
    giles::ShaderInfo info = info_of(result);
    EXPECT_EQ(info.type, expected.type);
    EXPECT_EQ(info.name, expected.name);
    ASSERT_EQ(info.params.size(), expected.params.size());
    for (size_t i = 0; i < expected.params.size(); ++i) {
      const Param& want = expected.params[i];
      const giles::ParamInfo& got = info.params[i];
      SCOPED_TRACE(want.name);
      EXPECT_EQ(got.name, want.name);
      EXPECT_EQ(got.type, want.type);
      EXPECT_EQ(got.storage, "uniform");  // shader parameters default to uniform
      EXPECT_FALSE(got.output);
      if (!want.literal) continue;
      if (want.type == "string") {
        EXPECT_EQ(got.default_value, "\"" + want.text + "\"");
      } else {
        std::vector<double> values = numbers_in(got.default_value);
        ASSERT_FALSE(values.empty()) << "default: " << got.default_value;
        EXPECT_TRUE(values.size() == 1 || values.size() == 3) << got.default_value;
        for (double v : values) EXPECT_NEAR(v, want.value, 1e-6) << got.default_value;
      }
    }
  }
}

TEST(Shaders, ExampleShadersCompile) {
  const std::map<std::string, std::string> expected = {
      {"fbm_turbulence", "surface"}, {"marble", "surface"},   {"wood", "surface"},
      {"brick", "surface"},          {"stripes", "surface"},  {"toon", "surface"},
      {"orennayar", "surface"},      {"ripples", "displacement"}, {"polkadots", "surface"},
      {"checker", "surface"},        {"mirror", "surface"},   {"occlusionmatte", "surface"},
      {"speedcolor", "surface"},     {"arealight", "light"},
  };
  size_t seen = 0;
  for (const auto& entry : fs::directory_iterator(kScenes / "shaders" / "examples")) {
    if (entry.path().extension() != ".sl") continue;
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(name);
    auto it = expected.find(name);
    ASSERT_NE(it, expected.end()) << "example shader not listed in the test: " << name;
    giles::Result result = compile_file(entry.path());
    ASSERT_TRUE(result.ok) << result.diagnostics_text();
    EXPECT_EQ(result.shader_name, name);
    EXPECT_EQ(info_of(result).type, it->second);
    ++seen;
  }
  EXPECT_EQ(seen, expected.size());
}

std::vector<std::string> corpus_files() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(kScenes / "corpus", ec))
    if (entry.path().extension() == ".sl") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class CorpusShader : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusShader, Compiles) {
  giles::Result result = compile_file(kScenes / "corpus" / (GetParam() + ".sl"));
  ASSERT_TRUE(result.ok) << result.diagnostics_text();
  EXPECT_EQ(result.shader_name, GetParam());
  EXPECT_FALSE(result.slc.empty());
}

INSTANTIATE_TEST_SUITE_P(Shaders, CorpusShader, ::testing::ValuesIn(corpus_files()),
                         [](const auto& param_info) { return param_info.param; });

TEST(Shaders, CorpusIsLargeEnough) { EXPECT_GE(corpus_files().size(), 20u); }

TEST(Shaders, MacroStripesCompilesInEveryStyle) {
  for (const char* style : {"1", "2", "3"}) {
    SCOPED_TRACE(style);
    giles::Result result =
        compile_file(kScenes / "corpus" / "macro_stripes.sl", {{"STRIPE_STYLE", style}});
    ASSERT_TRUE(result.ok) << result.diagnostics_text();
  }
}

TEST(Shaders, MacroStripesTokenPastingAndStringizing) {
  giles::Options options;
  options.include_paths.push_back((kScenes / "corpus" / "include").string());
  giles::Compiler compiler(options);
  giles::Result pre = compiler.preprocess((kScenes / "corpus" / "macro_stripes.sl").string());
  ASSERT_TRUE(pre.ok) << pre.diagnostics_text();
  EXPECT_NE(pre.slc.find("warm_a"), std::string::npos);          // name##_a
  EXPECT_NE(pre.slc.find("cool_b"), std::string::npos);
  EXPECT_NE(pre.slc.find("\"shader\""), std::string::npos);      // SPACE_OF(shader)
  EXPECT_EQ(pre.slc.find("@#$%"), std::string::npos);            // inside #if 0
  EXPECT_EQ(pre.slc.find("PAIR_DECL"), std::string::npos);       // fully expanded
}

}  // namespace
