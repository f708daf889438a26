// Shaders compiled in-process by giles and run by the VM: a turbulence loop stepped with a
// breakpoint, the value of `mag` after each iteration checked against plain C++ (golden
// sequence), and the standard shaders of scenes/shaders loading and running.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "giles/compiler.h"
#include "lib/noise.h"
#include "test_util.h"

using namespace slander;
using slander::test::plane_grid;

namespace {

const char* kTurbulence =
    "surface turb(float octaves = 4)\n"                        // 1
    "{\n"                                                       // 2
    "    float mag = 0;\n"                                      // 3
    "    float freq = 1;\n"                                     // 4
    "    float i;\n"                                            // 5
    "    for (i = 0; i < octaves; i += 1) {\n"                  // 6
    "        mag += abs(noise(P * freq) - 0.5) / freq;\n"       // 7
    "        freq *= 2;\n"                                      // 8
    "    }\n"                                                   // 9
    "    Ci = mag;\n"                                           // 10
    "}\n";

std::shared_ptr<const Program> compile(const std::string& src, const std::string& name) {
  giles::Compiler c;
  giles::Result r = c.compile_buffer(src, name);
  EXPECT_TRUE(r.ok) << r.diagnostics_text();
  if (!r.ok) return nullptr;
  CollectingSink sink;
  auto p = load_slc_text(r.slc, name, sink);
  EXPECT_TRUE(p) << sink.text() << r.slc;
  return p;
}

// A breakpoint condition compiled (giles) against `shader` and loaded, for the running shader
// `for_shader` (null: any).
BreakCondition::Compiled compiled_condition(const Program& shader, const std::string& expression,
                                            const Program* for_shader = nullptr) {
  giles::ExpressionResult er = giles::Compiler().compile_expression(shader, expression);
  EXPECT_TRUE(er.ok) << er.diagnostics_text();
  CollectingSink sink;
  auto cp = er.ok ? load_slc_text(er.slc, "<condition>", sink) : nullptr;
  EXPECT_TRUE(cp) << sink.text() << er.slc;
  return {for_shader, cp, er.result, {}};
}

}  // namespace

TEST(SlanderCompiled, TurbulenceStepsMatchGoldenSequence) {
  auto p = compile(kTurbulence, "turb.sl");
  ASSERT_TRUE(p);
  auto g = plane_grid(8, 8);
  for (int i = 0; i < g->npoints(); ++i) g->comp(Global::P, 2)[i] = 0.3f;
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  ex.add_breakpoint("turb.sl", 8);  // after mag has been updated in this iteration
  std::vector<std::vector<float>> mags;
  while (ex.run() == StopReason::Breakpoint) {
    auto v = ex.values("mag");
    ASSERT_TRUE(v);
    mags.push_back(v->floats);
  }
  ASSERT_TRUE(ex.finished()) << (ex.errors().empty() ? "" : ex.errors()[0].message);
  ASSERT_EQ(mags.size(), 4u);
  for (int i = 0; i < g->npoints(); ++i) {
    Imath::V3f P(g->comp(Global::P, 0)[i], g->comp(Global::P, 1)[i], g->comp(Global::P, 2)[i]);
    float mag = 0, freq = 1;
    for (int k = 0; k < 4; ++k) {
      mag += std::fabs(slander::lib::noise(P * freq) - 0.5f) / freq;
      freq *= 2;
      EXPECT_NEAR(mags[k][mags[k].size() == 1 ? 0 : i], mag, 1e-5f) << "iteration " << k << " point " << i;
    }
    EXPECT_NEAR(g->comp(Global::Ci, 0)[i], mag, 1e-5f);
  }
}

TEST(SlanderCompiled, StandardShadersLoadAndRun) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(SLANDER_SCENES_DIR) / "shaders";
  if (!fs::exists(dir)) GTEST_SKIP() << "no scenes/shaders";
  int ran = 0;
  for (const auto& ent : fs::directory_iterator(dir)) {
    if (ent.path().extension() != ".sl") continue;
    giles::Compiler c;
    giles::Result r = c.compile(ent.path().string());
    if (!r.ok) continue;  // the compiler's own tests cover failures
    CollectingSink sink;
    auto p = load_slc_text(r.slc, ent.path().filename().string(), sink);
    ASSERT_TRUE(p) << ent.path() << "\n" << sink.text();
    auto g = plane_grid(6, 6);
    ShadingEngine e(nullptr, &sink);
    ShaderInstance inst(p);
    Execution ex(e, *g, inst);
    EXPECT_EQ(ex.run(), StopReason::Finished) << ent.path() << (ex.errors().empty() ? "" : ex.errors()[0].message);
    ++ran;
  }
  EXPECT_GE(ran, 10);
}

TEST(SlanderCompiled, ConditionalBreakpointWithCompiledExpression) {
  auto p = compile(kTurbulence, "turb.sl");
  ASSERT_TRUE(p);
  auto g = plane_grid(8, 8);
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  BreakCondition cond;
  cond.compiled.push_back(compiled_condition(*p, "mag > 0.15 && s > 0.5"));
  ex.add_breakpoint("turb.sl", 8, 0, cond);
  ASSERT_EQ(ex.run(), StopReason::Breakpoint);
  auto mag = *ex.values("mag");
  bool any = false;
  for (int i = 0; i < g->npoints(); ++i) {
    bool h = mag.at(i) > 0.15f && g->comp(Global::s, 0)[i] > 0.5f;
    any |= h;
  }
  EXPECT_TRUE(any);
  // a condition that never holds never stops
  ex.reset();
  ex.clear_breakpoints();
  BreakCondition nc;
  nc.compiled.push_back(compiled_condition(*p, "mag > 100"));
  ex.add_breakpoint("turb.sl", 8, 0, nc);
  EXPECT_EQ(ex.run(), StopReason::Finished);
}

// A compiled condition for a named shader runs only while that shader runs: compiled for another
// Program (another shader with the same line, as in a shared header) it never holds here; once a
// compilation for this Program is added, that one is used.
TEST(SlanderCompiled, CompiledConditionForAnotherShaderDoesNotHold) {
  auto p = compile(kTurbulence, "turb.sl");
  auto other = compile(kTurbulence, "turb.sl");
  ASSERT_TRUE(p && other);
  auto g = plane_grid(8, 8);
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  BreakCondition cond;
  cond.compiled.push_back(compiled_condition(*p, "mag > 0.15", other.get()));
  ex.add_breakpoint("turb.sl", 8, 0, cond);
  EXPECT_EQ(ex.run(), StopReason::Finished);
  ex.reset();
  ex.clear_breakpoints();
  cond.compiled.push_back(compiled_condition(*p, "mag > 0.15", p.get()));
  ex.add_breakpoint("turb.sl", 8, 0, cond);
  EXPECT_EQ(ex.run(), StopReason::Breakpoint);
}

// Ns in a light shader is the shading normal of the lit surface point (Aqsis, PRMan): a light
// that returns it as its colour gives back the surface's per-point N.
TEST(SlanderCompiled, LightSeesTheLitPointsNormalAsNs) {
  auto light = compile(
      "light nsl() { illuminate(point \"shader\" (0, 0, 1)) Cl = color(xcomp(Ns), ycomp(Ns), zcomp(Ns)); }",
      "nsl.sl");
  auto surf = compile("surface nss() { Ci = 0; illuminance(P) { Ci += Cl; } }", "nss.sl");
  ASSERT_TRUE(light && surf);
  auto g = plane_grid(8, 8);
  for (int i = 0; i < g->npoints(); ++i)
    g->set(Global::N, i, 0.1f * static_cast<float>(i % 8), 0.05f * static_cast<float>(i / 8), 1.0f);
  ShadingEngine e;
  ShaderInstance li(light), si(surf);
  ShaderGroup grp;
  grp.surface = &si;
  grp.lights = {&li};
  ASSERT_TRUE(e.run_surface(*g, grp));
  for (int i = 0; i < g->npoints(); ++i) {
    EXPECT_FLOAT_EQ(g->comp(Global::Ci, 0)[i], 0.1f * static_cast<float>(i % 8)) << i;
    EXPECT_FLOAT_EQ(g->comp(Global::Ci, 1)[i], 0.05f * static_cast<float>(i / 8)) << i;
    EXPECT_FLOAT_EQ(g->comp(Global::Ci, 2)[i], 1.0f) << i;
  }
}

// bake(file, s, t, value) gathers a frame's samples; when the renderer's Textures closes they
// become a map that texture() reads back in the next frame: here color(s, t, 0.25).
TEST(SlanderCompiled, BakeWritesAMapThatTextureReadsBack) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slander_bake_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "baked.tif").string();
  auto bake = compile("surface bk() { bake(\"" + file + "\", s, t, color(s, t, 0.25)); Ci = 0; }", "bk.sl");
  auto read = compile("surface rd() { Ci = texture(\"" + file + "\", s, t); }", "rd.sl");
  ASSERT_TRUE(bake && read);
  struct Services : RendererServices {
    Textures tex;
    Textures* textures() override { return &tex; }
  };
  {
    Services frame1;
    auto g = plane_grid(300, 300);  // more than one sample per texel of the 256x256 map
    ShadingEngine e(&frame1);
    ShaderInstance inst(bake);
    ShaderGroup grp;
    grp.surface = &inst;
    ASSERT_TRUE(e.run_surface(*g, grp));
    EXPECT_FALSE(fs::exists(file));  // written when the frame's texture system closes
  }
  ASSERT_TRUE(fs::exists(file));
  Services frame2;
  auto g = plane_grid(17, 17);
  ShadingEngine e(&frame2);
  ShaderInstance inst(read);
  ShaderGroup grp;
  grp.surface = &inst;
  ASSERT_TRUE(e.run_surface(*g, grp));
  for (int i = 0; i < g->npoints(); ++i) {
    float s = g->comp(Global::s, 0)[i], t = g->comp(Global::t, 0)[i];
    if (t < 0.15f || t > 0.85f || s < 0.15f || s > 0.85f) continue;  // footprint reaches the border
    EXPECT_NEAR(g->comp(Global::Ci, 0)[i], s, 0.02f) << s << " " << t;
    EXPECT_NEAR(g->comp(Global::Ci, 1)[i], t, 0.02f) << s << " " << t;
    EXPECT_NEAR(g->comp(Global::Ci, 2)[i], 0.25f, 0.01f) << s << " " << t;
  }
  fs::remove_all(dir);
}

// The ray calls hand the renderer their options and a seed that depends on the grid and the
// call only: the same grid gives the same seeds, two calls of one run different ones.
TEST(SlanderCompiled, RayCallsPassTheirOptionsAndGridSeeds) {
  struct Rays : RendererServices {
    std::vector<RayOptions> opts;
    std::vector<std::uint64_t> seeds;
    void trace(const RayBatch& b, float* r, float* g, float* bl, float* dist) override {
      opts.push_back(b.options);
      seeds.push_back(b.seed);
      for (int i = 0; i < b.n; ++i) {
        if (r) r[i] = g[i] = bl[i] = 0.5f;
        if (dist) dist[i] = 2.0f;
      }
    }
    void occlusion(const RayBatch& b, float* out) override {
      opts.push_back(b.options);
      seeds.push_back(b.seed);
      for (int i = 0; i < b.n; ++i) out[i] = 0.25f;
    }
    int ray_level() override { return 1; }
  };
  auto p = compile(R"(surface rays() {
    color c = trace(P, N, "samples", 4, "samplecone", 0.5, "label", "gloss", "bias", 0.2,
                    "maxdist", 3, "hitsides", "front");
    float d = trace(P, N);
    float o = occlusion(P, N, 32, "coneangle", 0.7, "distribution", "uniform");
    Ci = c * d * o * raylevel(); })", "rays.sl");
  ASSERT_TRUE(p);
  Rays services;
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  ShadingEngine e(&services);
  auto g = plane_grid(4, 4);
  g->id = 7;
  ASSERT_TRUE(e.run_surface(*g, grp));
  ASSERT_EQ(services.opts.size(), 3u);
  const RayOptions& t = services.opts[0];
  EXPECT_EQ(t.samples, 4);
  EXPECT_FLOAT_EQ(t.samplecone, 0.5f);
  EXPECT_EQ(t.label, "gloss");
  EXPECT_FLOAT_EQ(t.bias, 0.2f);
  EXPECT_FLOAT_EQ(t.maxdist, 3.0f);
  EXPECT_EQ(t.hitsides, "front");
  EXPECT_EQ(services.opts[1].samples, 1);  // no options: the defaults
  EXPECT_LT(services.opts[1].bias, 0.0f);
  EXPECT_EQ(services.opts[2].samples, 32);
  EXPECT_FLOAT_EQ(services.opts[2].coneangle, 0.7f);
  EXPECT_EQ(services.opts[2].distribution, "uniform");
  EXPECT_NEAR(g->comp(Global::Ci, 0)[5], 0.5f * 2.0f * 0.25f * 1.0f, 1e-6f);
  EXPECT_NE(services.seeds[0], services.seeds[1]);
  // The same grid again: the same seeds (whatever engine or thread runs it).
  std::vector<std::uint64_t> first = services.seeds;
  services.seeds.clear();
  ShadingEngine e2(&services);
  ASSERT_TRUE(e2.run_surface(*g, grp));
  EXPECT_EQ(services.seeds, first);
  // Another grid id: other seeds.
  services.seeds.clear();
  g->id = 8;
  ASSERT_TRUE(e.run_surface(*g, grp));
  EXPECT_NE(services.seeds[0], first[0]);
}
