// Golden files: every golden/NAME.sl compiles to exactly golden/NAME.slc, or (for the broken
// ones) fails with exactly the diagnostics in golden/NAME.err. Set GILES_UPDATE_GOLDEN=1 to
// rewrite the expected files after an intended change (then review the diff).
#include <gtest/gtest.h>

#include <cstdlib>

#include "test_util.h"

namespace {

const std::string kDir = std::string(GILES_TEST_DIR) + "/golden";

class GilesGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(GilesGolden, MatchesExpectedOutput) {
  const std::string name = GetParam();
  const std::string stem = name.substr(0, name.size() - 3);
  std::string src = giles_test::read_file(kDir + "/" + name);
  giles::Options o;
  o.include_paths.push_back(kDir);
  giles::Result r = giles::Compiler(o).compile_buffer(src, name);
  std::string slc_path = kDir + "/" + stem + ".slc", err_path = kDir + "/" + stem + ".err";
  if (std::getenv("GILES_UPDATE_GOLDEN")) {
    std::filesystem::remove(slc_path);
    std::filesystem::remove(err_path);
    if (r.ok) {
      giles_test::write_file(slc_path, r.slc);
    }
    if (!r.diagnostics.empty()) {
      giles_test::write_file(err_path, r.diagnostics_text());
    }
  }
  bool expect_ok = std::filesystem::exists(slc_path);
  ASSERT_TRUE(expect_ok || std::filesystem::exists(err_path)) << "no golden file for " << name;
  EXPECT_EQ(r.ok, expect_ok) << r.diagnostics_text();
  if (expect_ok) {
    EXPECT_EQ(r.slc, giles_test::read_file(slc_path));
  }
  std::string want_err = std::filesystem::exists(err_path) ? giles_test::read_file(err_path) : "";
  EXPECT_EQ(r.diagnostics_text(), want_err);
}

// Compiling twice gives byte-identical output (the .slc is a golden-file format).
TEST_P(GilesGolden, IsDeterministic) {
  std::string src = giles_test::read_file(kDir + "/" + GetParam());
  giles::Options o;
  o.include_paths.push_back(kDir);
  giles::Result a = giles::Compiler(o).compile_buffer(src, GetParam());
  giles::Result b = giles::Compiler(o).compile_buffer(src, GetParam());
  EXPECT_EQ(a.slc, b.slc);
  EXPECT_EQ(a.diagnostics_text(), b.diagnostics_text());
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param.substr(0, info.param.size() - 3);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Files, GilesGolden,
                         ::testing::ValuesIn(giles_test::list_files(kDir, ".sl")), test_name);

}  // namespace
