// The writer's normal form, the error handler modes, and `buffy catrib` end to end.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "test_util.h"

using ribtest::cat;

namespace {

struct Cli {
  int code;
  std::string out, err;
};

Cli catrib(const std::string& args) {
  std::string d = ribtest::temp_dir("cli");
  std::string cmd = std::string(RIBPARSE_CATRIB) + " catrib " + args + " > " + d + "/out 2> " + d +
                    "/err";
  int status = std::system(cmd.c_str());
  int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return {code, ribtest::read_text(d + "/out"), ribtest::read_text(d + "/err")};
}

}  // namespace

TEST(RibWriter, NormalFormIsAFixedPoint) {
  const char* rib =
      "##RenderMan RIB-Structure 1.1\nversion 3.03 Format 640 480 1.0 Display \"a\\tb\\\\.tif\""
      " \"file\" \"rgba\"\nWorldBegin AttributeBegin Color 1 .5 .25 Surface \"plastic\" "
      "\"Kd\" .5000 Translate 1e-5 1E3 -0\nSphere 1 -1 1 360 AttributeEnd WorldEnd";
  auto first = cat(rib);
  ASSERT_TRUE(first.ok) << first.diags;
  EXPECT_EQ(first.out,
            "##RenderMan RIB-Structure 1.1\nversion 3.03\nFormat 640 480 1\n"
            "Display \"a\\tb\\\\.tif\" \"file\" \"rgba\"\nWorldBegin\n  AttributeBegin\n"
            "    Color [1 0.5 0.25]\n    Surface \"plastic\" \"Kd\" [0.5]\n"
            "    Translate 1e-05 1000 0\n    Sphere 1 -1 1 360\n  AttributeEnd\nWorldEnd\n");
  EXPECT_EQ(cat(first.out).out, first.out);
}

TEST(RibWriter, StringEscapesRoundTrip) {
  auto r = cat("Attribute \"identifier\" \"name\" \"quote\\\" nl\\n oct\\001 bs\\\\\"");
  ASSERT_TRUE(r.ok) << r.diags;
  EXPECT_EQ(r.out, "Attribute \"identifier\" \"name\" [\"quote\\\" nl\\n oct\\001 bs\\\\\"]\n");
  EXPECT_EQ(cat(r.out).out, r.out);
}

TEST(RibErrors, PrintModeReportsAndContinues) {
  auto r = cat("WorldBegin\nSphere 1 1\nDisk 0 1 360\nCone 1\nWorldEnd\n");
  EXPECT_EQ(r.errors, 2u);
  EXPECT_EQ(r.out, "WorldBegin\n  Disk 0 1 360\nWorldEnd\n");
}

TEST(RibErrors, IgnoreModeReportsNothingButStillFails) {
  ribparse::ParseOptions o;
  o.mode = ribparse::ErrorMode::Ignore;
  auto r = cat("WorldBegin\nSphere 1 1\nDisk 0 1 360\nWorldEnd\n", o);
  EXPECT_EQ(r.diags, "");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.out, "WorldBegin\n  Disk 0 1 360\nWorldEnd\n");
}

TEST(RibErrors, AbortModeStopsAtTheFirstError) {
  ribparse::ParseOptions o;
  o.mode = ribparse::ErrorMode::Abort;
  auto r = cat("WorldBegin\nSphere 1 1\nDisk 0 1 360\nCone 1\nWorldEnd\n", o);
  EXPECT_EQ(r.errors, 1u);
  EXPECT_EQ(r.out, "WorldBegin\n");
}

TEST(RibErrors, ErrorHandlerRequestSwitchesMode) {
  auto r = cat("ErrorHandler \"ignore\"\nFoo\nErrorHandler \"print\"\nBar\n");
  EXPECT_EQ(r.diags, "test.rib:4:1: error: unknown request 'Bar'\nBar\n^\n");
  EXPECT_EQ(r.out, "ErrorHandler \"ignore\"\nErrorHandler \"print\"\n");
}

TEST(RibErrors, ErrorLimitStopsRunawayInput) {
  ribparse::ParseOptions o;
  o.max_errors = 5;
  std::string junk;
  for (int i = 0; i < 100; ++i) junk += "Nope\n";
  auto r = cat(junk, o);
  EXPECT_NE(r.diags.find("too many errors (5), stopping"), std::string::npos);
}

TEST(RibErrors, LongLinesAreCutAroundTheCaret) {
  std::string rib = "WorldBegin\nPolygon \"P\" [";
  for (int i = 0; i < 300; ++i) rib += "0 ";
  rib += "x]\nWorldEnd\n";
  auto r = cat(rib);
  ASSERT_FALSE(r.ok);
  auto second = r.diags.find('\n');
  auto third = r.diags.find('\n', second + 1);
  std::string line = r.diags.substr(second + 1, third - second - 1);
  EXPECT_LE(line.size(), 170u);
  EXPECT_EQ(line.substr(0, 3), "...");
}

TEST(RibStructure, CommentsAreKeptInOrder) {
  auto r = cat("##Scene test\n# dropped\nWorldBegin\n##Include other\nWorldEnd\n");
  EXPECT_EQ(r.out, "##Scene test\nWorldBegin\n##Include other\nWorldEnd\n");
}

// Found by fuzz_ribparse: the lexer stripped one CR of a run before the newline, so each pass
// through the writer lost one more and the normal form was not a fixed point.
TEST(RibStructure, TrailingCarriageReturnsAreAllStripped) {
  auto once = cat("##x\r\r\r\nWorldBegin\nWorldEnd\n");
  EXPECT_EQ(once.out, "##x\nWorldBegin\nWorldEnd\n");
  EXPECT_EQ(cat(once.out).out, once.out);
}

TEST(RibCatrib, ExitCodesAndOutput) {
  std::string d = ribtest::temp_dir("catrib");
  ribtest::write_text(d + "/good.rib", "WorldBegin Sphere 1 -1 1 360 WorldEnd\n");
  ribtest::write_text(d + "/bad.rib", "WorldBegin Sphere 1 WorldEnd\n");
  auto good = catrib(d + "/good.rib");
  EXPECT_EQ(good.code, 0);
  EXPECT_EQ(good.out, "WorldBegin\n  Sphere 1 -1 1 360\nWorldEnd\n");
  EXPECT_EQ(good.err, "");
  auto bad = catrib(d + "/bad.rib");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err, d + "/bad.rib:1:12: error: Sphere: missing radius zmin zmax thetamax\n"
                         "WorldBegin Sphere 1 WorldEnd\n           ^\n");
  auto missing = catrib(d + "/none.rib");
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.err, d + "/none.rib: error: cannot open '" + d + "/none.rib'\n");
}

TEST(RibCatrib, BinaryExpandAndReparse) {
  std::string d = ribtest::temp_dir("catrib2");
  ribtest::write_text(d + "/part.rib", "Sphere 1 -1 1 360\n");
  ribtest::write_text(d + "/main.rib", "WorldBegin\nReadArchive \"part.rib\"\nWorldEnd\n");
  auto kept = catrib(d + "/main.rib");
  EXPECT_EQ(kept.out, "WorldBegin\n  ReadArchive \"part.rib\"\nWorldEnd\n");
  auto expanded = catrib("--expand " + d + "/main.rib");
  EXPECT_EQ(expanded.out, "WorldBegin\n  Sphere 1 -1 1 360\nWorldEnd\n");
  auto bin = catrib("--binary --expand " + d + "/main.rib");
  EXPECT_EQ(bin.code, 0);
  ribtest::write_text(d + "/bin.rib", bin.out);
  auto back = catrib(d + "/bin.rib");
  EXPECT_EQ(back.out, expanded.out);
  // Its own output parsed again gives the same text.
  ribtest::write_text(d + "/again.rib", expanded.out);
  EXPECT_EQ(catrib(d + "/again.rib").out, expanded.out);
}

TEST(RibErrors, DeepNestingIsALimitNotACrash) {
  std::string rib;
  for (int i = 0; i < 10005; ++i) rib += "TransformBegin\n";
  auto r = cat(rib);
  EXPECT_NE(r.diags.find("blocks nested deeper than 10000 levels"), std::string::npos);
  // The writer caps its indentation, so the output stays linear in the input.
  size_t longest = 0, start = 0;
  for (size_t i = 0; i < r.out.size(); ++i)
    if (r.out[i] == '\n') longest = std::max(longest, i - start), start = i + 1;
  EXPECT_LE(longest, 32u * 2 + 16);
}

TEST(RibErrors, DuplicateInALongParameterList) {
  std::string rib = "Option \"user\"";
  for (int i = 0; i < 100; ++i) rib += " \"p" + std::to_string(i) + "\" 1";
  auto ok = cat(rib);
  EXPECT_TRUE(ok.ok) << ok.diags;
  auto dup = cat(rib + " \"p7\" 2");
  EXPECT_NE(dup.diags.find("warning: Option: parameter \"p7\" given twice, the last value is used"),
            std::string::npos);
  // The last value, in the place of the first, once.
  EXPECT_TRUE(dup.ok) << dup.diags;
  EXPECT_NE(dup.out.find("\"p6\" [1] \"p7\" [2] \"p8\""), std::string::npos)
      << dup.out;
  EXPECT_EQ(dup.out.find("p7\" [1]"), std::string::npos) << dup.out;
}

// An archive fragment (no WorldBegin) prints as it is; --strict checks where each request may
// stand; unbalanced blocks are errors either way.
TEST(RibCatrib, ArchiveFragmentsAndStrict) {
  std::string d = ribtest::temp_dir("fragment");
  ribtest::write_text(d + "/part.rib",
                      "AttributeBegin\nColor [1 0 0]\nSphere 1 -1 1 360\nAttributeEnd\n");
  auto lenient = catrib(d + "/part.rib");
  EXPECT_EQ(lenient.code, 0);
  EXPECT_EQ(lenient.err, "");
  EXPECT_EQ(lenient.out, "AttributeBegin\n  Color [1 0 0]\n  Sphere 1 -1 1 360\nAttributeEnd\n");
  auto strict = catrib("--strict " + d + "/part.rib");
  EXPECT_EQ(strict.code, 1);
  EXPECT_EQ(strict.err, d + "/part.rib:3:1: error: Sphere: not allowed outside a frame or world "
                            "block (geometry belongs between WorldBegin and WorldEnd or in an "
                            "object definition)\nSphere 1 -1 1 360\n^\n");
  ribtest::write_text(d + "/open.rib", "AttributeBegin\nSphere 1 -1 1 360\n");
  auto open = catrib(d + "/open.rib");
  EXPECT_EQ(open.code, 1);
  EXPECT_EQ(open.err, d + "/open.rib:1:1: error: AttributeBegin without AttributeEnd at end of "
                          "input\nAttributeBegin\n^\n");
  ribtest::write_text(d + "/close.rib", "Sphere 1 -1 1 360\nTransformEnd\n");
  EXPECT_EQ(catrib(d + "/close.rib").code, 1);
}
