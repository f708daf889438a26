// End to end with the VM's loader: every shader giles compiles (golden, classic, standard,
// corpus) loads in slander without a diagnostic, and so does a condition program.
#include <gtest/gtest.h>

#include "slander/diagnostics.h"
#include "slander/program.h"
#include "test_util.h"

namespace {

std::vector<std::string> all_shaders() {
  std::vector<std::string> out;
  std::string root = BUFFY_SOURCE_DIR;
  for (const std::string& dir : {std::string(GILES_TEST_DIR) + "/golden", std::string(GILES_TEST_DIR) + "/classic",
                                root + "/scenes/shaders", root + "/scenes/shaders/examples", root + "/scenes/corpus",
                                root + "/scenes/corpus/wild"})
    for (const auto& f : giles_test::list_files(dir, ".sl"))
      if (f != "rmannotes.sl") out.push_back(dir + "/" + f);
  return out;
}

giles::Compiler compiler() {
  giles::Options o;
  std::string root = BUFFY_SOURCE_DIR;
  o.include_paths = {root + "/scenes/corpus/include", root + "/scenes/shaders",
                     std::string(GILES_TEST_DIR) + "/classic", std::string(GILES_TEST_DIR) + "/golden"};
  return giles::Compiler(o);
}

TEST(GilesSlander, EveryCompiledShaderLoads) {
  int loaded = 0;
  for (const auto& path : all_shaders()) {
    // The wild corpus uses only the standard headers (found by default).
    giles::Result r = path.find("/wild/") != std::string::npos ? giles::Compiler().compile(path) : compiler().compile(path);
    if (!r.ok || r.no_shader) continue;  // the golden error cases, function libraries
    slander::CollectingSink sink;
    auto prog = slander::load_slc_text(r.slc, path + ".slc", sink);
    EXPECT_TRUE(prog != nullptr) << path << "\n" << sink.text();
    EXPECT_EQ(sink.errors(), 0) << path << "\n" << sink.text();
    loaded += prog != nullptr;
  }
  EXPECT_GT(loaded, 80);
}

TEST(GilesSlander, ConditionProgramLoads) {
  std::string root = BUFFY_SOURCE_DIR;
  giles::Result r = compiler().compile(std::string(GILES_TEST_DIR) + "/golden/inline.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  giles::ExpressionResult e = compiler().compile_expression(r.slc, "total > 1 && c < 0.5 || s > t");
  ASSERT_TRUE(e.ok) << e.diagnostics_text();
  slander::CollectingSink sink;
  EXPECT_TRUE(slander::load_slc_text(e.slc, "cond.slc", sink) != nullptr) << sink.text();
}

}  // namespace
