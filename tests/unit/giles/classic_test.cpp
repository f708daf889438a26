// Real-world shaders compile: our classic-style collection (tests/unit/giles/classic), the
// fifteen standard shaders and examples (scenes/shaders), and the teammates' corpus
// (scenes/corpus).
#include <gtest/gtest.h>

#include "test_util.h"

namespace {

struct Case {
  std::string dir, file, include;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  std::string root = BUFFY_SOURCE_DIR;
  auto add = [&](const std::string& dir, const std::string& include) {
    for (const auto& f : giles_test::list_files(dir, ".sl"))
      if (f != "rmannotes.sl") out.push_back({dir, f, include});
  };
  add(std::string(GILES_TEST_DIR) + "/classic", std::string(GILES_TEST_DIR) + "/classic");
  add(root + "/scenes/shaders", root + "/scenes/shaders");
  add(root + "/scenes/shaders/examples", root + "/scenes/shaders");
  add(root + "/scenes/corpus", root + "/scenes/corpus/include");
  add(root + "/scenes/corpus/wild", "");  // only the standard headers (scenes/shaders/include)
  return out;
}

class GilesClassic : public ::testing::TestWithParam<Case> {};

TEST_P(GilesClassic, Compiles) {
  const Case& c = GetParam();
  giles::Options o;
  if (!c.include.empty()) o.include_paths.push_back(c.include);
  giles::Result r = giles::Compiler(o).compile(c.dir + "/" + c.file);
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  if (c.file == "library_only.sl") {  // functions only: checked, nothing written
    EXPECT_TRUE(r.no_shader);
    EXPECT_TRUE(r.slc.empty());
    return;
  }
  EXPECT_EQ(r.slc.rfind("SLC 1\n", 0), 0u);
}

std::string name_of(const ::testing::TestParamInfo<Case>& info) {
  std::string d = info.param.dir;
  std::string tag = d.find("classic") != std::string::npos ? "classic"
                    : d.find("examples") != std::string::npos ? "examples"
                    : d.find("wild") != std::string::npos     ? "wild"
                    : d.find("corpus") != std::string::npos   ? "corpus"
                                                              : "standard";
  std::string n = tag + "_" + info.param.file.substr(0, info.param.file.size() - 3);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Shaders, GilesClassic, ::testing::ValuesIn(cases()), name_of);

TEST(GilesClassicSet, HasTheExpectedCollections) {
  int classic = 0, standard = 0;
  for (const auto& c : cases()) {
    classic += c.dir.find("classic") != std::string::npos;
    standard += c.dir.size() >= 14 && c.dir.substr(c.dir.size() - 14) == "scenes/shaders";
  }
  EXPECT_GE(classic, 10);
  EXPECT_GE(standard, 15);
  int corpus = 0;
  for (const auto& c : cases()) corpus += c.dir.find("scenes/corpus") != std::string::npos;
  EXPECT_GE(corpus, 60);  // issue 10: at least 60 real-world-style shaders
}

}  // namespace
