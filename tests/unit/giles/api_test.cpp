// The public API beyond compile(): conditions for breakpoints, shader info, diagnostics sink,
// and the `giles` executable's command line.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "test_util.h"

namespace {

const char* kShader =
    "surface api(float Kd = 0.5; color tint = 1; output varying float aov = 0)\n"
    "{\n    float f = s * Kd;\n    float k = 2;\n    Ci = tint * f * k;\n}\n";

TEST(GilesApi, ConditionCompilesAgainstTheShaderSymbols) {
  giles::Compiler c;
  giles::Result sh = c.compile_buffer(kShader, "api.sl");
  ASSERT_TRUE(sh.ok) << sh.diagnostics_text();
  giles::ExpressionResult e = c.compile_expression(sh.slc, "f > 0.25 && comp(Ci, 0) < Kd");
  ASSERT_TRUE(e.ok) << e.diagnostics_text();
  EXPECT_EQ(e.result, "$cond");
  EXPECT_TRUE(giles_test::has_line(e.slc, "local varying float f")) << e.slc;
  EXPECT_TRUE(giles_test::has_line(e.slc, "param uniform float Kd")) << e.slc;
  EXPECT_TRUE(giles_test::has_line(e.slc, "global varying color Ci")) << e.slc;
  EXPECT_TRUE(giles_test::has_line(e.slc, "temp varying float $cond")) << e.slc;
  EXPECT_EQ(e.slc.rfind("SLC 1\nsurface __condition\n", 0), 0u) << e.slc;
}

TEST(GilesApi, ConditionErrorsAreReported) {
  giles::Compiler c;
  giles::Result sh = c.compile_buffer(kShader, "api.sl");
  ASSERT_TRUE(sh.ok);
  giles::ExpressionResult e = c.compile_expression(sh.slc, "nosuch > 1");
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.diagnostics_text(), "<condition>:1:1: error: undeclared variable 'nosuch'\nnosuch > 1\n^\n");
  e = c.compile_expression(sh.slc, "Ci");
  EXPECT_FALSE(e.ok);
  e = c.compile_expression("garbage", "s > 0");
  EXPECT_FALSE(e.ok);
}

TEST(GilesApi, ShaderInfoFromSlc) {
  giles::Result sh = giles::Compiler().compile_buffer(kShader, "api.sl");
  ASSERT_TRUE(sh.ok);
  giles::ShaderInfo info;
  std::vector<giles::Diagnostic> d;
  ASSERT_TRUE(giles::read_shader_info(sh.slc, info, d));
  EXPECT_EQ(info.type, "surface");
  EXPECT_EQ(info.name, "api");
  ASSERT_EQ(info.params.size(), 3u);
  EXPECT_EQ(info.params[1].type, "color");
  EXPECT_EQ(info.params[1].default_value, "(1 1 1)");
  EXPECT_TRUE(info.params[2].output);
  EXPECT_EQ(info.params[2].storage, "varying");
  EXPECT_EQ(giles::format_shader_info(info),
            "surface \"api\"\n    \"Kd\" \"uniform float\"\n\t\tDefault value: 0.5\n"
            "    \"tint\" \"uniform color\"\n\t\tDefault value: (1 1 1)\n"
            "    \"aov\" \"output varying float\"\n\t\tDefault value: 0\n");
}

TEST(GilesApi, SinkSeesEveryDiagnostic) {
  int seen = 0;
  giles::Options o;
  giles::FunctionSink sink([&](const giles::Diagnostic&) { ++seen; });
  o.sink = &sink;
  giles::Result r = giles::Compiler(o).compile_buffer("surface t() { Ci = a + b; }", "t.sl");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(seen, 2);
  EXPECT_EQ(r.diagnostics.size(), 2u);
}

TEST(GilesApi, WarningsCanBeErrors) {
  giles::Options o;
  o.warnings_as_errors = true;
  EXPECT_FALSE(giles::Compiler(o).compile_buffer("surface t() { float unused = 1; }", "t.sl").ok);
  EXPECT_TRUE(giles::Compiler().compile_buffer("surface t() { float unused = 1; }", "t.sl").ok);
}

int run(const std::string& cmd) {
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(GilesCli, WritesSlcInTheCurrentFolderAndReturnsStatus) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "giles_cli_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "src");
  giles_test::write_file((dir / "src" / "api.sl").string(), kShader);
  giles_test::write_file((dir / "src" / "bad.sl").string(), "surface bad() { Ci = x; }\n");
  giles_test::write_file((dir / "src" / "inc.sl").string(),
                         "#include \"h.h\"\nsurface inc() { Ci = VALUE; }\n");
  fs::create_directories(dir / "hdr");
  giles_test::write_file((dir / "hdr" / "h.h").string(), "#ifndef VALUE\n#define VALUE 1\n#endif\n");
  std::string exe = GILES_EXE;
  std::string cd = "cd " + dir.string() + " && ";
  EXPECT_EQ(run(cd + exe + " src/api.sl"), 0);
  EXPECT_TRUE(fs::exists(dir / "api.slc"));
  // The .slc is named after the shader, not the file (as PRMan, Aqsis and Pixie's compilers do).
  giles_test::write_file((dir / "src" / "scales.sl").string(), "surface fish_scales() { Ci = s; }\n");
  EXPECT_EQ(run(cd + exe + " src/scales.sl"), 0);
  EXPECT_TRUE(fs::exists(dir / "fish_scales.slc"));
  EXPECT_FALSE(fs::exists(dir / "scales.slc"));
  EXPECT_EQ(run(cd + exe + " src/bad.sl 2> err.txt"), 1);
  EXPECT_FALSE(fs::exists(dir / "bad.slc"));
  EXPECT_EQ(giles_test::read_file((dir / "err.txt").string()),
            "src/bad.sl:1:22: error: undeclared variable 'x'\nsurface bad() { Ci = x; }\n                     ^\n");
  EXPECT_EQ(run(cd + exe + " -o out.slc src/inc.sl 2> /dev/null"), 1);
  EXPECT_EQ(run(cd + exe + " -I hdr -D VALUE=0.5 -o out.slc src/inc.sl"), 0);
  EXPECT_NE(giles_test::read_file((dir / "out.slc").string()).find("0.5"), std::string::npos);
  EXPECT_EQ(run(cd + exe + " -E -I hdr src/inc.sl > pre.txt"), 0);
  EXPECT_NE(giles_test::read_file((dir / "pre.txt").string()).find("Ci = 1"), std::string::npos);
  EXPECT_EQ(run(cd + exe + " --info api.slc > info.txt"), 0);
  EXPECT_NE(giles_test::read_file((dir / "info.txt").string()).find("surface \"api\""), std::string::npos);
  EXPECT_EQ(run(cd + exe + " --info src/api.sl > info2.txt"), 0);
  EXPECT_EQ(giles_test::read_file((dir / "info.txt").string()),
            giles_test::read_file((dir / "info2.txt").string()));
  EXPECT_EQ(run(cd + exe + " --info missing.slc 2> /dev/null"), 1);
  EXPECT_EQ(run(cd + exe + " 2> /dev/null"), 1);
}

}  // namespace

namespace {

TEST(GilesApi, ConditionSeesInlinedLocalsByTheirWrittenName) {
  giles::Compiler c;
  giles::Result sh = c.compile_buffer(
      "float f(float x) { float y = x * 2; return y; }\nsurface t() { Ci = f(s); }", "t.sl");
  ASSERT_TRUE(sh.ok) << sh.diagnostics_text();
  ASSERT_TRUE(giles_test::has_line(sh.slc, "local varying float y@f")) << sh.slc;
  giles::ExpressionResult e = c.compile_expression(sh.slc, "y > 1");
  ASSERT_TRUE(e.ok) << e.diagnostics_text();
  EXPECT_NE(e.slc.find("gt $t0 y@f $c0"), std::string::npos) << e.slc;
}

}  // namespace

namespace {

TEST(GilesApi, NsIsTheLitPointsNormalInLightsOnly) {
  EXPECT_TRUE(giles::Compiler()
                  .compile_buffer("light l() { illuminate(P) Cl = color(xcomp(Ns), 0, 0); }", "l.sl")
                  .ok);
  giles::Result s = giles::Compiler().compile_buffer("surface m() { Ci = xcomp(Ns); }", "m.sl");
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.diagnostics_text().find("Ns"), std::string::npos) << s.diagnostics_text();
}

TEST(GilesApi, AParameterNamedLikeAnUnavailableGlobalKeepsItsName) {
  giles::Result r = giles::Compiler().compile_buffer("surface m(float alpha = 0.5) { Ci = alpha; }", "m.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find("param uniform float alpha 0.5\n"), std::string::npos) << r.slc;
}

TEST(GilesApi, BakeCompilesForEachValueType) {
  for (const char* v : {"s", "Cs", "P", "I", "N"}) {
    std::string src = std::string("surface b() { bake(\"b.tif\", s, t, ") + v + "); }";
    giles::Result r = giles::Compiler().compile_buffer(src, "b.sl");
    EXPECT_TRUE(r.ok) << v << "\n" << r.diagnostics_text();
  }
}

}  // namespace

namespace {
TEST(GilesApi, DtimeMarksTheShaderLine) {
  // Every overload (float, color, point, vector) compiles; the shader line carries `dtime` only
  // when the code calls it (here inside an inlined function).
  giles::Result r = giles::Compiler().compile_buffer(
      "float speed(point p) { return length(Dtime(p)); }\n"
      "surface m() { color c = Dtime(Cs); vector w = Dtime(vector N); float f = Dtime(s * s);\n"
      "  Ci = c + w + f + speed(P); }",
      "m.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_EQ(r.slc.rfind("SLC 1\nsurface m dtime\n", 0), 0u) << r.slc;
  for (const char* id : {"call Dtime_ff ", "call Dtime_cc ", "call Dtime_vv ", "call Dtime_vp "})
    EXPECT_NE(r.slc.find(id), std::string::npos) << id << "\n" << r.slc;
  giles::Result plain = giles::Compiler().compile_buffer("surface p() { Ci = Du(s); }", "p.sl");
  ASSERT_TRUE(plain.ok) << plain.diagnostics_text();
  EXPECT_EQ(plain.slc.rfind("SLC 1\nsurface p\n", 0), 0u) << plain.slc;
  // The flagged shader line reads back: shader info and breakpoint conditions work on it.
  giles::ShaderInfo info;
  std::vector<giles::Diagnostic> d;
  ASSERT_TRUE(giles::read_shader_info(r.slc, info, d));
  EXPECT_EQ(info.type, "surface");
  EXPECT_EQ(info.name, "m");
  giles::ExpressionResult e = giles::Compiler().compile_expression(r.slc, "f > 0");
  EXPECT_TRUE(e.ok) << e.diagnostics_text();
}
}  // namespace
