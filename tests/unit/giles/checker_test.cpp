// Checking and lowering: storage inference, the errors of the language, robustness limits.
#include <gtest/gtest.h>

#include <fmt/format.h>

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

// Inlining a chain of two calls a level doubles the code at each level: the instruction limit
// ends it with an error. The limit was once met with a bogus instruction index that the call's
// fnenter patch then wrote past (a crash found by building this chain); both parities of the
// limit are tried, as the last instruction before it is an fnenter or an fnexit.
TEST(GilesChecker, InliningPastTheInstructionLimitIsAnErrorNotACrash) {
  std::string chain = "void f40() { }\n";
  for (int i = 39; i >= 0; --i) chain += fmt::format("void f{}() {{ f{}(); f{}(); }}\n", i, i + 1, i + 1);
  for (size_t limit : {1000, 1001}) {
    giles::Options o;
    o.max_instructions = limit;
    for (const std::string& src : {chain + "surface t() { f0(); }\n", chain}) {  // a shader; functions only
      giles::Result r = compile(src, o);
      EXPECT_FALSE(r.ok);
      EXPECT_NE(r.diagnostics_text().find(fmt::format("shader too large: more than {} instructions after inlining", limit)),
                std::string::npos) << r.diagnostics_text();
    }
  }
}

// A nested function that calls the function it is nested in: checking its body inlines the
// enclosing function, which defines the nested one again. Each definition is checked once;
// before, a file of functions only queued the nested body again at every check, for ever (a
// hang found by the fuzzer; the input is in its seed corpus as timeout_nested_calls_enclosing.sl).
TEST(GilesChecker, ANestedFunctionCallingItsEnclosingOneIsCheckedOnce) {
  const std::string src =
      "float outer(float x)\n{\n    void inner() {\n        void innermost() { }\n"
      "        float c = outer(1);\n    }\n    return x;\n}\n";
  giles::Result r = compile(src);
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_TRUE(r.no_shader);
  EXPECT_TRUE(giles_test::has_line(r.diagnostics_text(), "test.sl:5:15: warning: unused variable 'c'")) << r.diagnostics_text();
  r = compile("surface t()\n{\n" + src + "    Ci = outer(s);\n}\n");  // the same inside a shader
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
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
  EXPECT_FALSE(compile("light l() { Cl = L; }").ok);  // no L outside illuminate/solar
  giles::Result amb = compile("light l() { L = 0; Cl = 1; }");  // the classic ambient light's L = 0
  EXPECT_TRUE(amb.ok) << amb.diagnostics_text();
  EXPECT_NE(amb.diagnostics_text().find("warning: 'L' outside illuminate or solar has no effect"), std::string::npos);
  EXPECT_TRUE(compile("surface s1() { P += N * 0.1; N = calculatenormal(P); I = -I; Ci = 1; }").ok);
  EXPECT_TRUE(compile("light l() { Cl = length(I); }").ok);
  EXPECT_TRUE(compile("surface s1(float alpha = 1) { Ci = alpha; }").ok);  // alpha: imagers only
  EXPECT_FALSE(compile("surface s1() { Ci = alpha; }").ok);
  EXPECT_FALSE(compile("imager i(float alpha = 1) { Ci = alpha; }").ok);
  EXPECT_TRUE(compile("light l() { solar() { L = vector(0, 0, 1); Cl = 1; } }").ok);
  EXPECT_FALSE(compile("surface s1() { Ci = Cl; }").ok);
  EXPECT_TRUE(compile("imager i() { Ci *= 0.5; alpha = 1; }").ok);
  // The pixel position (slander/pixel_space.h) is readable in imagers, not writable.
  EXPECT_TRUE(compile("imager i() { Ci = color(s, t, u * v + du + dv); }").ok);
  EXPECT_FALSE(compile("imager i() { s = 0; }").ok);
  EXPECT_FALSE(compile("imager i() { Ci = N; }").ok);
}

TEST(GilesChecker, ShaderWithErrorsProducesNoCode) {
  giles::Result r = compile_body("Ci = 1 + ;");
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.slc.empty());
}

TEST(GilesChecker, MultipleOrMissingShadersAreErrors) {
  EXPECT_FALSE(compile("surface a() {}\nsurface b() {}").ok);
  EXPECT_FALSE(compile("").ok);
}

// A file of functions only (a header compiled by itself) is checked; it compiles to nothing.
TEST(GilesChecker, FunctionsOnlyFileCompilesToNothing) {
  giles::Result r = compile("float f() { return 1; }\ncolor g(color c) { return c * f(); }");
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_TRUE(r.no_shader);
  EXPECT_TRUE(r.slc.empty());
  EXPECT_NE(r.diagnostics_text().find("note: no shader in this file"), std::string::npos);
  r = compile("float f() { return nosuch; }");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("undeclared variable 'nosuch'"), std::string::npos);
}

TEST(GilesChecker, ClassicCompilerLeniency) {
  // uniform/varying return types
  giles::Result r = compile("uniform float urand() { return 4; }\nvarying float vr() { return s; }\n"
                            "surface t() { Ci = urand() + vr(); }");
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  // implicit colour <-> point conversion: a warning, the components copied
  r = compile("surface t() { point p = Cs; color c = P; Ci = c + p; }");
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.diagnostics_text().find("warning: implicit conversion from color to point"), std::string::npos);
  // comp/setcomp on points, mix/pow on colours
  r = compile("surface t() { point p = P; setcomp(p, 1, comp(P, 0)); "
              "Ci = mix(Cs, color(1), color(0.5, 0.2, 1)) + pow(Cs, color(2)) + comp(N, 2) + ycomp(p); }");
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find("call mix_cccc"), std::string::npos) << r.slc;
  EXPECT_NE(r.slc.find("call pow_ccc"), std::string::npos) << r.slc;
  EXPECT_NE(r.slc.find("call setcomp_xOpff"), std::string::npos) << r.slc;
  // array initialisers: too few values is a warning, too many an error
  r = compile("surface t(float k[3] = {1, 2}) { float a[3] = {1}; Ci = a[0] + k[1]; }");
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.diagnostics_text().find("warning: array 'a' has 3 elements, the initializer 1"), std::string::npos);
  EXPECT_NE(r.diagnostics_text().find("warning: array 'k' has 3 elements, the default 2"), std::string::npos);
  EXPECT_TRUE(has_line(r.slc, "param uniform float[3] k 1 2 0")) << r.slc;
  r = compile("surface t() { float a[2] = {1, 2, 3}; Ci = a[0]; }");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("error: array 'a' has 2 elements, the initializer 3"), std::string::npos);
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
