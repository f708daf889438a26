// Texture lookups' filter footprints as inspectable variables (slander's lookup log through the
// session): on a square whose s, t are its parameters u, v, texture(map, 4 s, 2 t) has
// swidth = 4 du and twidth = 2 dv exactly, texture(map) du and dv, and the MIP level is log2 of
// the footprint's minor axis in texels of the 64 x 64 map.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "viewer/debug_session.h"
#include "viewer/scene_engine.h"

using namespace buffy::viewer;

namespace {

const std::string kData = std::string(VIEWER_TEST_DATA);

struct TexScene {
  std::vector<std::string> messages;
  DebugSession session{make_scene_engine(nullptr), [this](const std::string& m) { messages.push_back(m); }};
  TexScene() {
    EXPECT_TRUE(session.open(kData + "/dbg_tex.rib")) << log();
    session.wait_render();
    EXPECT_TRUE(session.pick(32, 32)) << log();
  }
  std::string log() const {
    std::string s;
    for (const auto& m : messages) s += m + "\n";
    return s;
  }
  std::vector<GridValues> read(const std::string& name) {
    std::vector<GridValues> grids;
    std::string error;
    EXPECT_TRUE(session.read(name, grids, error)) << name << ": " << error;
    return grids;
  }
  std::vector<GridValues> eval(const std::string& expr) {
    std::vector<GridValues> grids;
    std::string error;
    EXPECT_TRUE(session.evaluate(expr, grids, error)) << expr << ": " << error;
    return grids;
  }
  bool listed(const std::string& name) {
    for (const VariableInfo& v : session.variables())
      if (v.name == name) return v.scope == "lookup" && v.type == "float";
    return false;
  }
};

// Every point where `got` is active: got == f(ref) (uniform refs broadcast).
template <class F>
int expect_points(const std::vector<GridValues>& got, const std::vector<GridValues>& ref, F f, float tol) {
  int n = 0;
  EXPECT_EQ(got.size(), ref.size());
  for (std::size_t g = 0; g < got.size() && g < ref.size(); ++g)
    for (int i = 0; i < got[g].npoints(); ++i) {
      if (!got[g].is_active(i)) continue;
      const float r = ref[g].value(ref[g].npoints() == 1 ? 0 : i, 0);
      EXPECT_NEAR(got[g].value(i, 0), f(r), tol) << "grid " << g << " point " << i;
      ++n;
    }
  return n;
}

}  // namespace

TEST(ViewerLookups, TextureFootprintIsTheGridsDerivativeOfST) {
  TexScene sc;
  sc.session.set_breakpoint(3);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.session.location().line, 3);
  // Line 2's lookup has run, line 3's not yet.
  EXPECT_TRUE(sc.listed("texture@2.swidth"));
  EXPECT_FALSE(sc.listed("texture@3.swidth"));
  std::vector<GridValues> none;
  std::string error;
  EXPECT_FALSE(sc.session.read("texture@3.s", none, error));
  EXPECT_NE(error.find("no lookup"), std::string::npos) << error;

  const auto s = sc.eval("s"), t = sc.eval("t"), du = sc.eval("du"), dv = sc.eval("dv");
  EXPECT_GT(expect_points(sc.read("texture@2.s"), s, [](float v) { return 4 * v; }, 1e-5f), 100);
  EXPECT_GT(expect_points(sc.read("texture@2.t"), t, [](float v) { return 2 * v; }, 1e-5f), 100);
  EXPECT_GT(expect_points(sc.read("texture@2.swidth"), du, [](float v) { return 4 * v; }, 1e-5f), 100);
  EXPECT_GT(expect_points(sc.read("texture@2.twidth"), dv, [](float v) { return 2 * v; }, 1e-5f), 100);
  // The footprint is axis-aligned: its axes are 4 du * 64 and 2 dv * 64 texels.
  const auto mip = sc.read("texture@2.mip");
  int checked = 0;
  for (std::size_t g = 0; g < mip.size(); ++g)
    for (int i = 0; i < mip[g].npoints(); ++i) {
      if (!mip[g].is_active(i)) continue;
      const float a = 256 * du[g].value(du[g].npoints() == 1 ? 0 : i, 0), b = 128 * dv[g].value(dv[g].npoints() == 1 ? 0 : i, 0);
      const float minor = std::max(std::min(a, b), std::max(a, b) / 32);
      EXPECT_NEAR(mip[g].value(i, 0), minor <= 1 ? 0.0f : std::min(std::log2(minor), 6.0f), 1e-4f);
      ++checked;
    }
  EXPECT_GT(checked, 100);

  // An inspector and a watch of a lookup field refresh at the next stop; the state JSON lists them.
  Inspector& in = sc.session.add_inspector("texture@3.swidth");
  EXPECT_FALSE(in.error.empty());  // not run yet
  sc.session.add_watch("texture@2.twidth");
  sc.session.set_breakpoint(5);
  ASSERT_TRUE(sc.session.continue_()) << sc.log();
  ASSERT_EQ(sc.session.location().line, 5);
  EXPECT_GT(expect_points(sc.read("texture@3.swidth"), du, [](float v) { return v; }, 1e-6f), 100);
  EXPECT_GT(expect_points(sc.read("texture@3.twidth"), dv, [](float v) { return v; }, 1e-6f), 100);
  const Inspector* i3 = sc.session.find_inspector("texture@3.swidth");
  ASSERT_NE(i3, nullptr);
  EXPECT_TRUE(i3->error.empty()) << i3->error;
  EXPECT_GT(i3->stats.points, 100);
  EXPECT_GT(i3->stats.min, 0.0);
  const auto j = nlohmann::json::parse(sc.session.state_json());
  const auto& lookups = j["lookups"];
  EXPECT_NE(std::find(lookups.begin(), lookups.end(), "texture@3.mip"), lookups.end()) << lookups.dump();
  bool watched = false;
  for (const auto& w : j["watches"])
    if (w["expr"] == "texture@2.twidth") watched = !w.contains("error") && w["max"].get<double>() > 0;
  EXPECT_TRUE(watched) << j["watches"].dump();
  // Every variable at one point includes the lookups.
  bool at_point = false;
  for (const PointValue& v : sc.session.values_at(0, 0)) at_point = at_point || v.name == "texture@2.s";
  EXPECT_TRUE(at_point);
}
