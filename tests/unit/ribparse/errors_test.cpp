// Golden tests: every golden/ok/*.rib parses cleanly and writes exactly golden/ok/*.out;
// every golden/err/*.rib reports exactly the diagnostics in golden/err/*.err.
// Set RIBPARSE_UPDATE_GOLDEN=1 to rewrite the expected files (then review the diff).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "parser_impl.h"
#include "test_util.h"

namespace fs = std::filesystem;
using ribtest::read_text;

namespace {

std::vector<fs::path> ribs(const char* sub) {
  std::vector<fs::path> out;
  for (auto& e : fs::directory_iterator(fs::path(RIBPARSE_GOLDEN_DIR) / sub))
    if (e.path().extension() == ".rib") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool updating() { return std::getenv("RIBPARSE_UPDATE_GOLDEN") != nullptr; }

}  // namespace

TEST(RibGolden, CleanFilesRoundTripToExpectedText) {
  auto files = ribs("ok");
  ASSERT_GE(files.size(), 6u);
  for (const auto& f : files) {
    auto r = ribtest::cat(read_text(f.string()), {}, {}, f.filename().string());
    fs::path expected = fs::path(f).replace_extension(".out");
    if (updating()) ribtest::write_text(expected.string(), r.out);
    EXPECT_TRUE(r.ok) << f << "\n" << r.diags;
    EXPECT_EQ(r.diags, "") << f;
    EXPECT_EQ(r.out, read_text(expected.string())) << f;
    // The normal form is a fixed point.
    auto again = ribtest::cat(r.out);
    EXPECT_EQ(again.out, r.out) << f;
  }
}

TEST(RibGolden, ErrorMessagesExactText) {
  auto files = ribs("err");
  ASSERT_GE(files.size(), 5u);
  for (const auto& f : files) {
    auto r = ribtest::cat(read_text(f.string()), {}, {}, f.filename().string());
    fs::path expected = fs::path(f).replace_extension(".err");
    if (updating()) ribtest::write_text(expected.string(), r.diags);
    EXPECT_FALSE(r.ok) << f;
    EXPECT_EQ(r.diags, read_text(expected.string())) << f;
  }
}

TEST(RibGolden, EveryRequestIsCoveredByACleanFile) {
  std::string all;
  for (const auto& f : ribs("ok")) all += read_text(f.string()) + "\n";
  using ribparse::detail::RequestId;
  for (int i = 0; i < int(RequestId::Count); ++i) {
    std::string name(ribparse::detail::request_info(RequestId(i)).name);
    bool found = false;
    for (size_t p = all.find(name); p != std::string::npos; p = all.find(name, p + 1)) {
      bool start = p == 0 || std::isspace(static_cast<unsigned char>(all[p - 1]));
      bool end = p + name.size() >= all.size() ||
                 std::isspace(static_cast<unsigned char>(all[p + name.size()]));
      if (start && end) found = true;
    }
    EXPECT_TRUE(found) << name << " is not exercised by any golden/ok file";
  }
  // The 97 keywords of RISpec 3.2.1 plus 13 extensions (ArchiveBegin/End, IfBegin/ElseIf/Else/
  // IfEnd, Resource/ResourceBegin/End, DisplayChannel, ShaderLayer, ConnectShaderLayers,
  // MakeOcclusion) plus 12 passed on as extension_request (GeometricRepresentation, Camera,
  // PixelSampleImager, Shader, System, ScopedCoordinateSystem, Bxdf, Pattern, Light,
  // Integrator, DisplayFilter, SampleFilter).
  EXPECT_EQ(int(RequestId::Count), 97 + 13 + 12);
}

// The lenient forms: every golden/warn/*.rib parses without an error, reports exactly the
// warnings of its .warn file and writes exactly its .out file (a fixed point, read cleanly).
TEST(RibGolden, LenientFormsWarnAndWriteExpectedText) {
  auto files = ribs("warn");
  ASSERT_GE(files.size(), 5u);
  for (const auto& f : files) {
    auto r = ribtest::cat(read_text(f.string()), {}, {}, f.filename().string());
    fs::path warn = fs::path(f).replace_extension(".warn");
    fs::path out = fs::path(f).replace_extension(".out");
    if (updating()) {
      ribtest::write_text(warn.string(), r.diags);
      ribtest::write_text(out.string(), r.out);
    }
    EXPECT_TRUE(r.ok) << f << "\n" << r.diags;
    EXPECT_NE(r.diags.find("warning: "), std::string::npos) << f;
    EXPECT_EQ(r.diags.find("error: "), std::string::npos) << f;
    EXPECT_EQ(r.diags, read_text(warn.string())) << f;
    EXPECT_EQ(r.out, read_text(out.string())) << f;
    auto again = ribtest::cat(r.out);
    EXPECT_EQ(again.diags, "") << f;
    EXPECT_EQ(again.out, r.out) << f;
  }
}

// With --strict (ParseOptions::strict) an option inside the world block is an error.
TEST(RibGolden, StrictMakesOptionsInTheWorldErrors) {
  ribparse::ParseOptions o;
  o.strict = true;
  auto r = ribtest::cat("WorldBegin\nFormat 10 10 1\nWorldEnd\n", o);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.diags,
            "test.rib:2:1: error: Format: not allowed inside a world block (options must come "
            "before WorldBegin)\nFormat 10 10 1\n^\n");
  EXPECT_EQ(r.out, "WorldBegin\nWorldEnd\n");
}

// An unknown basis name costs that Basis request only: the previous basis (and its steps,
// which decide PatchMesh's counts) stays.
TEST(RibGolden, UnknownBasisKeepsThePreviousOne) {
  auto r = ribtest::cat(
      "WorldBegin\nBasis \"b-spline\" 1 \"b-spline\" 1\nBasis \"bsplin\" 3 \"bezier\" 3\n"
      "PatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [" +
      [] {
        std::string p;
        for (int i = 0; i < 20; ++i) p += i ? " 0 0 0" : "0 0 0";
        return p;
      }() +
      "]\nWorldEnd\n");
  EXPECT_EQ(r.errors, 1u) << r.diags;
  EXPECT_NE(r.diags.find("test.rib:3:1: error: Basis: badbasis: unknown basis \"bsplin\""),
            std::string::npos)
      << r.diags;
  EXPECT_NE(r.out.find("PatchMesh \"bicubic\" 5"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("bezier"), std::string::npos) << r.out;
}
