// Storage inference against values: shaders whose locals are assigned under partial masks
// (varying if/while/for, after a varying break/continue/return, inside illuminance, inside a
// function inlined under a varying if) are compiled by giles, run by slander over a grid, and
// compared point by point with the same code run as scalar C++ per point.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "giles/compiler.h"
#include "slander/diagnostics.h"
#include "slander/grid.h"
#include "slander/program.h"
#include "slander/shading_engine.h"
#include "../slander/test_util.h"  // grids over [0,1]²

namespace {

using slander::Global;

using slander::test::plane_grid;

struct Shaded {
  giles::Result compiled;
  std::vector<float> u, v, ci;
};

// Compiles `body` as the body of a surface shader (after `functions`), shades a 13x11 grid.
Shaded shade(const std::string& body, const std::string& functions = "") {
  Shaded out;
  out.compiled = giles::Compiler().compile_buffer(functions + "\nsurface t()\n{\n" + body + "\n}\n", "t.sl");
  if (!out.compiled.ok) {
    ADD_FAILURE() << out.compiled.diagnostics_text();
    return out;
  }
  slander::CollectingSink sink;
  auto prog = slander::load_slc_text(out.compiled.slc, "t.slc", sink);
  if (!prog) {
    ADD_FAILURE() << sink.text() << "\n" << out.compiled.slc;
    return out;
  }
  auto g = plane_grid(13, 11);
  slander::ShadingEngine eng(nullptr, &sink);
  slander::ShaderInstance inst(prog);
  slander::ShaderGroup grp;
  grp.surface = &inst;
  if (!eng.run_surface(*g, grp)) {
    ADD_FAILURE() << sink.text();
    return out;
  }
  for (int i = 0; i < g->npoints(); ++i) {
    out.u.push_back(g->comp(Global::u, 0)[i]);
    out.v.push_back(g->comp(Global::v, 0)[i]);
    out.ci.push_back(g->comp(Global::Ci, 0)[i]);
  }
  return out;
}

void expect_values(const Shaded& r, const std::function<float(float, float)>& ref) {
  ASSERT_FALSE(r.ci.empty());
  int bad = 0;
  for (size_t i = 0; i < r.ci.size() && bad < 5; ++i) {
    float want = ref(r.u[i], r.v[i]);
    if (std::fabs(r.ci[i] - want) > 1e-5f) {
      ++bad;
      ADD_FAILURE() << "u=" << r.u[i] << " v=" << r.v[i] << ": " << r.ci[i] << ", want " << want << "\n"
                    << r.compiled.slc;
    }
  }
}

bool has_warning(const giles::Result& r, const std::string& text) {
  return r.diagnostics_text().find(text) != std::string::npos;
}

// The example of issue 10: n must be ceil(u*10) at every point.
TEST(GilesStorageValues, ForWithVaryingBreak) {
  Shaded r = shade(
      "float n = 0; uniform float k;\n"
      "for (k = 0; k < 10; k += 1) { if (k >= u * 10) break; n += 1; }\n"
      "Ci = n;");
  expect_values(r, [](float u, float) {
    float n = 0;
    for (float k = 0; k < 10; k += 1) {
      if (k >= u * 10) break;
      n += 1;
    }
    return n;
  });
  expect_values(r, [](float u, float) { return std::min(10.0f, std::ceil(u * 10)); });
  EXPECT_NE(r.compiled.slc.find("local varying float n"), std::string::npos) << r.compiled.slc;
  EXPECT_NE(r.compiled.slc.find("local uniform float k"), std::string::npos) << r.compiled.slc;
}

TEST(GilesStorageValues, AssignmentBeforeABreakInTheLoop) {
  // `last = k` comes before the break in the text but runs with fewer points in later iterations.
  Shaded r = shade(
      "float last = -1; uniform float k;\n"
      "for (k = 0; k < 8; k += 1) { last = k; if (k >= u * 8) break; }\n"
      "Ci = last;");
  expect_values(r, [](float u, float) {
    float last = -1;
    for (float k = 0; k < 8; k += 1) {
      last = k;
      if (k >= u * 8) break;
    }
    return last;
  });
}

TEST(GilesStorageValues, VaryingContinue) {
  Shaded r = shade(
      "float n = 0; float w = 0; uniform float k;\n"
      "for (k = 0; k < 8; k += 1) { w = k; if (k < u * 8) continue; n += 1; w = 0; }\n"
      "Ci = n * 100 + w;");
  expect_values(r, [](float u, float) {
    float n = 0, w = 0;
    for (float k = 0; k < 8; k += 1) {
      w = k;
      if (k < u * 8) continue;
      n += 1;
      w = 0;
    }
    return n * 100 + w;
  });
}

TEST(GilesStorageValues, VaryingIfWhileFor) {
  Shaded r = shade(
      "float a = 0; if (u > 0.5) a = 1; else a = 2;\n"
      "float i = 0; float b = 0; while (i < v * 5) { i += 1; b += 2; }\n"
      "float c = 0; float k; for (k = 0; k < u * 6; k += 1) c += 1;\n"
      "Ci = a * 10000 + b * 100 + c;");
  expect_values(r, [](float u, float v) {
    float a = u > 0.5f ? 1 : 2;
    float i = 0, b = 0;
    while (i < v * 5) {
      i += 1;
      b += 2;
    }
    float c = 0;
    for (float k = 0; k < u * 6; k += 1) c += 1;
    return a * 10000 + b * 100 + c;
  });
}

const char* kCount =
    "float count(float lim) {\n"
    "  float n = 0; uniform float k;\n"
    "  for (k = 0; k < 10; k += 1) { if (k >= lim) break; n += 1; }\n"
    "  return n;\n"
    "}\n"
    "float early(float x) {\n"
    "  float r = 0; uniform float i;\n"
    "  for (i = 0; i < 6; i += 1) { if (i > x * 6) return r; r += 1; }\n"
    "  return r + 100;\n"
    "}\n";

float count_ref(float lim) {
  float n = 0;
  for (float k = 0; k < 10; k += 1) {
    if (k >= lim) break;
    n += 1;
  }
  return n;
}

float early_ref(float x) {
  float r = 0;
  for (float i = 0; i < 6; i += 1) {
    if (i > x * 6) return r;
    r += 1;
  }
  return r + 100;
}

TEST(GilesStorageValues, InlinedFunctionsUnderAVaryingIf) {
  Shaded r = shade(
      "float r = -1; float e = -1;\n"
      "if (v > 0.3) { r = count(u * 10); e = early(u); }\n"
      "Ci = r * 1000 + e;",
      kCount);
  expect_values(r, [](float u, float v) {
    float rr = -1, e = -1;
    if (v > 0.3f) {
      rr = count_ref(u * 10);
      e = early_ref(u);
    }
    return rr * 1000 + e;
  });
}

TEST(GilesStorageValues, VaryingReturnInAFunctionCalledUniformly) {
  Shaded r = shade("Ci = early(u) + count(7);", kCount);
  expect_values(r, [](float u, float) { return early_ref(u) + count_ref(7); });
}

// noises.h style: uniform loop counters of a function called inside varying code keep the SIMD
// meaning and need no warning (every active point runs the same iterations).
TEST(GilesStorageValues, UniformCountersOfInlinedFunctionsStayUniform) {
  Shaded r = shade(
      "float r = 0; if (u > 0.4) r = octaves(P, 4);\n"
      "Ci = r;",
      "float octaves(point p; uniform float oct) {\n"
      "  varying float sum = 0; uniform float i; uniform float amp = 1;\n"
      "  for (i = 0; i < oct; i += 1) { sum += amp * (xcomp(p) + i); amp *= 0.5; }\n"
      "  return sum;\n"
      "}\n");
  expect_values(r, [](float u, float) {
    if (!(u > 0.4f)) return 0.0f;
    float sum = 0, amp = 1;
    for (float i = 0; i < 4; i += 1) {
      sum += amp * (u + i);
      amp *= 0.5f;
    }
    return sum;
  });
  EXPECT_FALSE(has_warning(r.compiled, "warning")) << r.compiled.diagnostics_text();
  EXPECT_NE(r.compiled.slc.find("local uniform float i@octaves"), std::string::npos) << r.compiled.slc;
}

// A declared uniform assigned under a varying condition: legal, with the SIMD meaning (assigned
// when any point runs it, seen by all points), and a warning because the points disagree.
TEST(GilesStorageValues, DeclaredUniformUnderAVaryingIf) {
  Shaded r = shade("uniform float k = 0; if (u > 0.5) k = 1; Ci = k;");
  expect_values(r, [](float, float) { return 1.0f; });
  EXPECT_TRUE(has_warning(r.compiled, "uniform variable 'k' is assigned under a varying condition"))
      << r.compiled.diagnostics_text();
}

TEST(GilesStorageValues, InsideIlluminanceIsVarying) {
  giles::Result r = giles::Compiler().compile_buffer(
      "surface t() { float n = 0; float m = 0; illuminance(P) { n += 1; } m = n; Ci = m; }", "t.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find("local varying float n"), std::string::npos) << r.slc;
  EXPECT_NE(r.slc.find("local varying float m"), std::string::npos) << r.slc;
}

TEST(GilesStorageValues, UniformStaysUniformWithoutPartialMasks) {
  giles::Result r = giles::Compiler().compile_buffer(
      "surface t(float Kd = 1) { float a = Kd * 2; uniform float k; float b = 0;\n"
      "for (k = 0; k < 4; k += 1) { if (k > 2) break; b += a; }\n"
      "if (Kd > 0) b += 1; Ci = b; }",
      "t.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  EXPECT_NE(r.slc.find("local uniform float a"), std::string::npos) << r.slc;
  EXPECT_NE(r.slc.find("local uniform float b"), std::string::npos) << r.slc;
  EXPECT_FALSE(has_warning(r, "warning")) << r.diagnostics_text();
}

}  // namespace

namespace {

// The corpus shader of the for/break example, shaded: its colour is mix(lo, hi, n / bands) with
// n = ceil(u * bands) per point.
TEST(GilesStorageValues, CorpusStepcountShadesCeilPerPoint) {
  giles::Result r = giles::Compiler().compile(std::string(BUFFY_SOURCE_DIR) + "/scenes/corpus/wild/stepcount.sl");
  ASSERT_TRUE(r.ok) << r.diagnostics_text();
  slander::CollectingSink sink;
  auto prog = slander::load_slc_text(r.slc, "stepcount.slc", sink);
  ASSERT_TRUE(prog) << sink.text();
  auto g = plane_grid(21, 3);
  slander::ShadingEngine eng(nullptr, &sink);
  slander::ShaderInstance inst(prog);
  slander::ShaderGroup grp;
  grp.surface = &inst;
  ASSERT_TRUE(eng.run_surface(*g, grp)) << sink.text();
  for (int i = 0; i < g->npoints(); ++i) {
    float u = g->comp(Global::u, 0)[i];
    float n = std::min(10.0f, std::ceil(u * 10));
    float w = n / 10;
    EXPECT_NEAR(g->comp(Global::Ci, 0)[i], 0.1f * (1 - w) + 1.0f * w, 1e-5f) << "u=" << u;
    EXPECT_NEAR(g->comp(Global::Ci, 2)[i], 0.6f * (1 - w) + 0.3f * w, 1e-5f) << "u=" << u;
  }
}

}  // namespace

namespace {

// Output formals bound to array elements go through a copy: it is inferred like any variable
// (value from a loop-carried local, written under a varying if).
TEST(GilesStorageValues, ElementOutputsOfInlinedFunctions) {
  Shaded r = shade(
      "float a[3] = {0, 0, 0}; float k = 0; float i;\n"
      "for (i = 0; i < 3; i += 1) { k = u * i; }\n"
      "setv(a[1], k); if (v > 0.5) setv(a[2], 1);\n"
      "Ci = a[1] + a[2] * 10;",
      "void setv(output float x; float val) { x = val; }\n");
  expect_values(r, [](float u, float v) { return u * 2 + (v > 0.5f ? 10.0f : 0.0f); });
}

}  // namespace
