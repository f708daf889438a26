// The preprocessor: macros (object-like, function-like, # and ##, recursion), conditionals,
// #include search, #line, and that locations map back to what the user wrote.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace {

std::string pp(const std::string& src, giles::Options o = {}) {
  giles::Result r = giles::Compiler(o).preprocess_buffer(src, "pp.sl");
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  std::string out;
  std::istringstream in(r.slc);
  std::string line;
  while (std::getline(in, line)) {  // drop markers and blank lines: compare the token text only
    if (line.rfind("#line", 0) == 0) continue;
    size_t b = line.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    out += (out.empty() ? "" : "\n") + line.substr(b);
  }
  return out;
}

TEST(GilesPreprocessor, ObjectAndFunctionMacros) {
  EXPECT_EQ(pp("#define N 3\n#define SQR(x) ((x)*(x))\nN SQR(N+1)\n"), "3 ((3+1)*(3+1))");
}

TEST(GilesPreprocessor, StringizeAndPaste) {
  EXPECT_EQ(pp("#define S(x) #x\n#define G(a,b) a##b\nS(a + \"q\") G(K, d) G(1, 2)\n"),
            "\"a + \\\"q\\\"\" Kd 12");
}

TEST(GilesPreprocessor, RecursiveMacrosTerminate) {
  EXPECT_EQ(pp("#define A B + 1\n#define B A * 2\nA\n"), "A * 2 + 1");
  EXPECT_EQ(pp("#define f(x) f(x + 1)\nf(0)\n"), "f(0 + 1)");
}

TEST(GilesPreprocessor, ExponentialExpansionIsAnErrorNotAHang) {
  std::string src;
  src += "#define X0 a a\n";
  for (int i = 1; i < 40; ++i)
    src += "#define X" + std::to_string(i) + " X" + std::to_string(i - 1) + " X" +
           std::to_string(i - 1) + "\n";
  src += "X39\n";
  giles::Result r = giles::Compiler().preprocess_buffer(src, "big.sl");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("exceeds"), std::string::npos);
}

TEST(GilesPreprocessor, DeeplyNestedMacroArgumentsAreAnError) {
  std::string src = "#define f(x) x\n";
  for (int i = 0; i < 5000; ++i) src += "f(";
  src += "1";
  for (int i = 0; i < 5000; ++i) src += ")";
  giles::Result r = giles::Compiler().preprocess_buffer(src + "\n", "deep.sl");
  EXPECT_FALSE(r.ok);
}

TEST(GilesPreprocessor, ConditionalsAndDefined) {
  EXPECT_EQ(pp("#define A 2\n#if A * 2 == 4 && defined(A) && !defined B\nyes\n#elif 1\nno\n#else\nno\n#endif\n"),
            "yes");
  EXPECT_EQ(pp("#ifdef NOPE\na\n#elif (3 > 2) ? 0 : 1\nb\n#else\nc\n#endif\n"), "c");
  EXPECT_EQ(pp("#if 0\n#if 1\nx\n#endif\n#else\ny\n#endif\n"), "y");
}

// Found by fuzzing (UBSan): a floating constant beyond long long's range, and negating the
// smallest value, were undefined behaviour. Now they clamp and wrap as C's unsigned arithmetic.
TEST(GilesPreprocessor, IfArithmeticAtTheEdgesOfItsRange) {
  EXPECT_EQ(pp("#if 8.9e86 > 9223372036854775806\nbig\n#endif\n"), "big");
  // Unary minus applies to the clamped constant: -(LLONG_MAX).
  EXPECT_EQ(pp("#if -8.9e86 == -9223372036854775807\nsmall\n#endif\n"), "small");
  EXPECT_EQ(pp("#if -(-9223372036854775807 - 1) < 0\nwraps\n#endif\n"), "wraps");
  EXPECT_EQ(pp("#if (-9223372036854775807 - 1) / -1 < 0\nwraps\n#endif\n"), "wraps");
  EXPECT_EQ(pp("#if 2.9 == 2\ntruncated\n#endif\n"), "truncated");
}

TEST(GilesPreprocessor, CommandLineDefines) {
  giles::Options o;
  o.defines = {{"LEVEL", "3"}, {"FLAG", ""}};
  EXPECT_EQ(pp("LEVEL FLAG\n", o), "3 1");
}

TEST(GilesPreprocessor, UndefAndRedefinitionWarning) {
  giles::Result r = giles::Compiler().preprocess_buffer("#define A 1\n#define A 2\n#undef A\nA\n", "w.sl");
  EXPECT_TRUE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("w.sl:2:9: warning: macro 'A' redefined"), std::string::npos)
      << r.diagnostics_text();
}

TEST(GilesPreprocessor, IncludeSearchesIncluderFolderThenPaths) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "giles_pp_include";
  fs::create_directories(dir / "sub");
  fs::create_directories(dir / "inc");
  giles_test::write_file((dir / "sub" / "near.h").string(), "#define NEAR 1\n#include \"far.h\"\n");
  giles_test::write_file((dir / "inc" / "far.h").string(), "#define FAR 2\n");
  giles_test::write_file((dir / "sub" / "main.sl").string(),
                         "#include \"near.h\"\nsurface m() { Ci = NEAR + FAR; }\n");
  giles::Options o;
  o.include_paths.push_back((dir / "inc").string());
  giles::Result r = giles::Compiler(o).compile((dir / "sub" / "main.sl").string());
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  giles::Result missing = giles::Compiler().compile((dir / "sub" / "main.sl").string());
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.diagnostics_text().find("cannot open include file 'far.h'"), std::string::npos);
}

TEST(GilesPreprocessor, RecursiveIncludeIsAnError) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "giles_pp_recursive";
  fs::create_directories(dir);
  giles_test::write_file((dir / "self.h").string(), "#include \"self.h\"\n");
  giles_test::write_file((dir / "main.sl").string(), "#include \"self.h\"\nsurface m() {}\n");
  giles::Result r = giles::Compiler().compile((dir / "main.sl").string());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.diagnostics_text().find("nested too deeply"), std::string::npos);
}

TEST(GilesPreprocessor, ErrorsInsideIncludesPointAtTheHeader) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "giles_pp_errloc";
  fs::create_directories(dir);
  giles_test::write_file((dir / "bad.h").string(), "float f(float x)\n{\n    return y;\n}\n");
  giles_test::write_file((dir / "main.sl").string(), "#include \"bad.h\"\nsurface m() { Ci = f(s); }\n");
  giles::Result r = giles::Compiler().compile((dir / "main.sl").string());
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].loc.file, (dir / "bad.h").string());
  EXPECT_EQ(r.diagnostics[0].loc.line, 3);
  EXPECT_EQ(r.diagnostics[0].loc.col, 12);
  EXPECT_EQ(r.diagnostics[0].message, "undeclared variable 'y'");
}

TEST(GilesPreprocessor, MacroExpansionErrorsPointAtTheInvocation) {
  giles::Result r = giles::Compiler().compile_buffer(
      "#define BAD(x) ((x) + nosuch)\nsurface m()\n{\n    Ci = BAD(1);\n}\n", "m.sl");
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].loc.line, 4);
  EXPECT_EQ(r.diagnostics[0].loc.col, 10);
}

TEST(GilesPreprocessor, LineDirectiveRenamesAndRenumbers) {
  giles::Result r = giles::Compiler().compile_buffer(
      "surface m()\n{\n#line 40 \"orig.sl\"\n    Ci = nosuch;\n}\n", "gen.sl");
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].loc.file, "orig.sl");
  EXPECT_EQ(r.diagnostics[0].loc.line, 40);
  EXPECT_EQ(r.diagnostics[0].source_line, "    Ci = nosuch;");
}

TEST(GilesPreprocessor, PreprocessedOutputCompilesToTheSameCode) {
  std::string src = giles_test::read_file(std::string(GILES_TEST_DIR) + "/golden/macros.sl");
  giles::Result e = giles::Compiler().preprocess_buffer(src, "macros.sl");
  ASSERT_TRUE(e.ok) << e.diagnostics_text();
  giles::Result a = giles::Compiler().compile_buffer(src, "macros.sl");
  giles::Result b = giles::Compiler().compile_buffer(e.slc, "macros.i");
  ASSERT_TRUE(a.ok && b.ok) << a.diagnostics_text() << b.diagnostics_text();
  auto strip = [](const std::string& s) {  // compare without locations
    std::string out, line;
    std::istringstream in(s);
    while (std::getline(in, line))
      if (line.rfind(".loc", 0) != 0) out += line + "\n";
    return out;
  };
  EXPECT_EQ(strip(a.slc), strip(b.slc));
}

}  // namespace
