#include "test_util.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace slander::test {

std::shared_ptr<const Program> load(const std::string& text, const std::string& name) {
  CollectingSink sink;
  auto p = load_slc_text(text, name, sink);
  EXPECT_TRUE(p) << sink.text();
  return p;
}

std::string load_errors(const std::string& text, const std::string& name) {
  CollectingSink sink;
  auto p = load_slc_text(text, name, sink);
  EXPECT_FALSE(p) << "expected the load to fail";
  return sink.text();
}

std::unique_ptr<ShadingGrid> plane_grid(int nu, int nv) {
  auto g = std::make_unique<ShadingGrid>(nu, nv);
  float du = nu > 1 ? 1.0f / (nu - 1) : 1.0f, dv = nv > 1 ? 1.0f / (nv - 1) : 1.0f;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      int k = j * nu + i;
      float u = nu > 1 ? i * du : 0.0f, v = nv > 1 ? j * dv : 0.0f;
      g->set(Global::u, k, u);
      g->set(Global::v, k, v);
      g->set(Global::s, k, u);
      g->set(Global::t, k, v);
      g->set(Global::du, k, du);
      g->set(Global::dv, k, dv);
      g->set(Global::P, k, u, v, 0.0f);
      g->set(Global::N, k, 0, 0, 1);
      g->set(Global::Ng, k, 0, 0, 1);
      g->set(Global::I, k, u, v, 1.0f);
      g->set(Global::dPdu, k, 1, 0, 0);
      g->set(Global::dPdv, k, 0, 1, 0);
    }
  g->fill(Global::E, 0, 0, -1);
  return g;
}

std::string bytecode_doc_example() {
  std::ifstream f(SLANDER_DOCS_DIR "/bytecode.md");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string doc = ss.str();
  std::size_t h = doc.find("## Complete example");
  std::size_t b = doc.find("```\nSLC 1", h);
  if (h == std::string::npos || b == std::string::npos) return "";
  b += 4;
  std::size_t e = doc.find("```", b);
  return doc.substr(b, e - b);
}

}  // namespace slander::test
