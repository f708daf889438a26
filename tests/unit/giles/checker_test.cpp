// Checking and lowering: storage inference, the errors of the language, robustness limits.
#include <gtest/gtest.h>

#include "test_util.h"

namespace {

using giles_test::compile;
using giles_test::compile_body;
using giles_test::has_line;

TEST(GilesChecker, LocalAssignedOnlyUniformValuesIsUniform) {
  giles::Result r = compile_body("float k = 2; float j = k * 3; float w = s * k; Ci = w + j;");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_TRUE(has_line(r.slc, "local uniform float k")) << r.slc;
  EXPECT_TRUE(has_line(r.slc, "local uniform float j")) << r.slc;
  EXPECT_TRUE(has_line(r.slc, "local varying float w")) << r.slc;
}

TEST(GilesChecker, AssignmentUnderVaryingConditionMakesALocalVarying) {
  giles::Result r = compile_body("float k = 0; if (s > 0.5) k = 1; Ci = k;");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_TRUE(has_line(r.slc, "local varying float k")) << r.slc;
}

TEST(GilesChecker, VaryingnessPropagatesThroughLoopsToAFixpoint) {
  giles::Result r = compile_body(
      "float a = 0, b = 0, c = 0, i;\n"
      "for (i = 0; i < 4; i += 1) { c = b; b = a; a = s; }\n"
      "Ci = c;");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_TRUE(has_line(r.slc, "local varying float c")) << r.slc;
  EXPECT_TRUE(has_line(r.slc, "local uniform float i")) << r.slc;
}

TEST(GilesChecker, ExplicitUniformRejectsVaryingValues) {
  giles::Result r = compile_body("uniform float k = s;");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("cannot assign a varying value to uniform variable 'k'"),
            std::string::npos);
  r = compile("surface t(float Kd = 1) { Kd = s * 2; }");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("cannot assign a varying value to uniform parameter 'Kd'"),
            std::string::npos);
}

// Issue 10: a declared uniform assigned under a varying condition has the SIMD meaning (PRMan,
// BMRT, aqsl, sdrc): legal, with a warning where points can disagree.
TEST(GilesChecker, ExplicitUniformUnderVaryingConditionWarns) {
  giles::Result r = compile("surface t(float Kd = 1) { if (s > 0) Kd = 2; Ci = Kd; }");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.diagnostics_text().find("warning: uniform parameter 'Kd' is assigned under a varying condition"),
            std::string::npos) << r.diagnostics_text();
  EXPECT_TRUE(has_line(r.slc, "param uniform float Kd 1")) << r.slc;
}

TEST(GilesChecker, ErrorsHaveTheStandardFormat) {
  giles::Result r = giles::Compiler().compile_buffer("surface t()\n{\n    Ci = foo;\n}\n", "x.sl");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.slc.empty());
  EXPECT_EQ(r.diagnostics_text(), "x.sl:3:10: error: undeclared variable 'foo'\n    Ci = foo;\n         ^\n");
}

TEST(GilesChecker, ManyErrorsInOneRun) {
  std::string body;
  for (int i = 0; i < 20; ++i) body += "Ci = undefined" + std::to_string(i) + ";\n";
  giles::Result r = compile_body(body);
  int errors = 0;
  for (const auto& d : r.diagnostics) errors += d.severity == giles::Severity::Error;
  EXPECT_EQ(errors, 20);
}

TEST(GilesChecker, ErrorLimitStopsTheReport) {
  std::string body;
  for (int i = 0; i < 200; ++i) body += "Ci = undefined" + std::to_string(i) + ";\n";
  giles::Options o;
  o.max_errors = 10;
  giles::Result r = compile_body(body, o);
  int errors = 0;
  for (const auto& d : r.diagnostics) errors += d.severity == giles::Severity::Error;
  EXPECT_EQ(errors, 10);
  EXPECT_EQ(r.diagnostics.back().message, "too many errors, stopping");
}

TEST(GilesChecker, RecursionIsAnError) {
  giles::Result r = compile("float a(float x) { return b(x); }\nfloat b(float x) { return a(x); }\n"
                            "surface t() { Ci = a(s); }");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("cannot be recursive"), std::string::npos) << r.diagnostics_text();
}

TEST(GilesChecker, DeepNestingIsAnErrorNotACrash) {
  std::string e;
  for (int i = 0; i < 100000; ++i) e += "(";
  e += "1";
  for (int i = 0; i < 100000; ++i) e += ")";
  giles::Result r = compile_body("float x = " + e + ";");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("nesting too deep"), std::string::npos);
  std::string b;
  for (int i = 0; i < 100000; ++i) b += "{";
  r = compile_body(b);
  EXPECT_FALSE(r.ok);
}

TEST(GilesChecker, OverloadingByArgumentTypes) {
  giles::Result r = compile("float f(float x) { return 1; }\ncolor f(color x) { return x; }\n"
                            "surface t() { Ci = f(Cs) * f(s); }");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find("fnenter \"f\""), std::string::npos);
}

TEST(GilesChecker, UserFunctionsShadowBuiltinsWhenTheyFit) {
  giles::Result r = compile("float noise(float x) { return 0.5; }\nsurface t() { Ci = noise(s) + noise(P); }");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find("fnenter \"noise\""), std::string::npos);
  EXPECT_NE(r.slc.find("call noise_cp"), std::string::npos);
}

TEST(GilesChecker, InlinedCallsCarryMarkersAndLocations) {
  giles::Result r = giles::Compiler().compile_buffer(
      "float half(float x)\n{\n    return x * 0.5;\n}\nsurface t()\n{\n    Ci = half(s);\n}\n", "h.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find(".loc \"h.sl\" 7 10\nfnenter \"half\""), std::string::npos) << r.slc;
  EXPECT_NE(r.slc.find(".loc \"h.sl\" 3 14\nmul $r"), std::string::npos) << r.slc;
  EXPECT_NE(r.slc.find(".loc \"h.sl\" 7 10\nfnexit"), std::string::npos) << r.slc;
}

TEST(GilesChecker, GlobalsFollowTheShaderType) {
  EXPECT_FALSE(compile("displacement d() { Ci = 1; }").ok);
  EXPECT_TRUE(compile("displacement d() { P += N * 0.1; N = calculatenormal(P); }").ok);
  EXPECT_FALSE(compile("light l() { L = vector(1); }").ok);
  EXPECT_TRUE(compile("light l() { solar() { L = vector(0, 0, 1); Cl = 1; } }").ok);
  EXPECT_FALSE(compile("surface s1() { Ci = Cl; }").ok);
  EXPECT_TRUE(compile("imager i() { Ci *= 0.5; alpha = 1; }").ok);
}

TEST(GilesChecker, ShaderWithErrorsProducesNoCode) {
  giles::Result r = compile_body("Ci = 1 + ;");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.slc.empty());
}

TEST(GilesChecker, MultipleOrMissingShadersAreErrors) {
  EXPECT_FALSE(compile("float f() { return 1; }").ok);
  EXPECT_FALSE(compile("surface a() {}\nsurface b() {}").ok);
}

TEST(GilesChecker, BadInputNeverCrashes) {
  const char* inputs[] = {"", "surface", "surface (", "surface t(", "surface t() {", "}}}}", "\"",
                          "/*", "#if", "#define f(", "surface t() { illuminance() {} }",
                          "surface t() { float a[0]; }", "surface t() { gather() {} }",
                          "surface t(float a[] = 1) {}", "light l() { illuminate(1, 2) {} }",
                          "surface t() { Ci = texture(); }", "surface t() { break 0; }"};
  for (const char* in : inputs) {
    giles::Result r = compile(in);
    EXPECT_FALSE(r.ok) << in;
  }
}

}  // namespace
