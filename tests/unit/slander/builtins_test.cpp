// Built-ins: every builtins.def row has a kernel; built-ins against scalar reference
// implementations point by point, under a partial mask (inactive points must keep their value);
// derivatives against analytic ones.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "builtin_table.h"
#include "kernels.h"
#include "lib/noise.h"
#include "test_util.h"

using namespace slander;
using slander::test::load;
using slander::test::plane_grid;
using V3 = Imath::V3f;

TEST(SlanderBuiltins, EveryRowOfBuiltinsDefHasAKernel) {
  const auto& rows = slander::detail::builtin_rows();
  ASSERT_GT(rows.size(), 150u);
  std::string missing;
  for (const auto& r : rows)
    if (!slander::detail::builtin_kernel(r.id)) missing += " " + r.id;
  EXPECT_TRUE(missing.empty()) << "built-ins without a kernel:" << missing;
}

namespace {

constexpr float kSentinel = -12345.0f;

struct Arg {
  char code;                       // f, p, v, n, c
  std::function<float(int, int)> value;  // (point, component)
};

std::string tname(char c) {
  switch (c) {
    case 'f': return "float";
    case 'p': return "point";
    case 'v': return "vector";
    case 'n': return "normal";
    case 'c': return "color";
    default: return "?";
  }
}
int ncomp(char c) { return c == 'f' ? 1 : 3; }

// Runs `call id $r args...` under `if (s > 0.4)` on an n-point grid; args are varying params
// fed by primitive variables. Returns $r's values (component-major), or empty on failure.
std::vector<float> run_call(const std::string& id, char ret, const std::vector<Arg>& args, int n) {
  std::string t = "SLC 1\nsurface t\nglobal varying float s\n";
  for (std::size_t k = 0; k < args.size(); ++k) t += "param varying " + tname(args[k].code) + " a" + std::to_string(k) + "\n";
  t += "local varying " + tname(ret) + " r";
  for (int c = 0; c < ncomp(ret); ++c) t += " " + std::to_string(kSentinel);
  t += "\ntemp varying float $c\nconst uniform float $lim 0.41\n.code\n.main\ngt $c s $lim\nif $c 3 3\ncall " + id + " r";
  for (std::size_t k = 0; k < args.size(); ++k) t += " a" + std::to_string(k);
  t += "\n";
  auto p = load(t);
  if (!p) return {};
  auto g = plane_grid(n, 1);
  for (std::size_t k = 0; k < args.size(); ++k) {
    PrimVar pv;
    pv.name = "a" + std::to_string(k);
    pv.type = {args[k].code == 'f' ? BaseType::Float : args[k].code == 'c' ? BaseType::Color : BaseType::Point, 0};
    pv.varying = true;
    for (int c = 0; c < ncomp(args[k].code); ++c)
      for (int i = 0; i < n; ++i) pv.data.push_back(args[k].value(i, c));
    g->primvars.push_back(pv);
  }
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  if (ex.run() != StopReason::Finished) return {};
  return ex.values("r")->floats;
}

// Checks run_call against ref(point) for active points and the sentinel elsewhere.
void check(const std::string& id, char ret, const std::vector<Arg>& args,
           const std::function<V3(int)>& ref, float tol = 1e-5f) {
  const int n = 16;
  std::vector<float> got = run_call(id, ret, args, n);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(n * ncomp(ret))) << id;
  for (int i = 0; i < n; ++i) {
    float s = n > 1 ? static_cast<float>(i) / (n - 1) : 0.0f;
    V3 want = ref(i);
    for (int c = 0; c < ncomp(ret); ++c) {
      float g = got[c * n + i];
      if (s > 0.41f) EXPECT_NEAR(g, want[c], tol * std::max(1.0f, std::fabs(want[c]))) << id << " point " << i << " comp " << c;
      else EXPECT_EQ(g, kSentinel) << id << " inactive point " << i << " was written";
    }
  }
}

float va(int i, int c) { return -2.0f + 0.3f * i + 0.7f * c; }
float vb(int i, int c) { return 1.5f - 0.2f * i + 0.1f * c * c; }
float vpos(int i, int c) { return 0.1f + 0.37f * i + 0.05f * c; }
float vunit(int i, int c) { return -0.9f + 0.11f * i + 0.01f * c; }
V3 tri(float (*f)(int, int), int i) { return V3(f(i, 0), f(i, 1), f(i, 2)); }
V3 fl(float x) { return V3(x, x, x); }

}  // namespace

TEST(SlanderBuiltins, FloatMathAgainstScalarReference) {
  struct Case {
    const char* id;
    float (*f)(int, int);
    std::function<float(float)> ref;
  };
  std::vector<Case> cases = {
      {"radians_ff", va, [](float a) { return a * 3.14159265f / 180.0f; }},
      {"degrees_ff", va, [](float a) { return a * 180.0f / 3.14159265f; }},
      {"sin_ff", va, [](float a) { return std::sin(a); }},
      {"cos_ff", va, [](float a) { return std::cos(a); }},
      {"tan_ff", vunit, [](float a) { return std::tan(a); }},
      {"asin_ff", vunit, [](float a) { return std::asin(a); }},
      {"acos_ff", vunit, [](float a) { return std::acos(a); }},
      {"atan_ff", va, [](float a) { return std::atan(a); }},
      {"exp_ff", va, [](float a) { return std::exp(a); }},
      {"sqrt_ff", vpos, [](float a) { return std::sqrt(a); }},
      {"inversesqrt_ff", vpos, [](float a) { return 1.0f / std::sqrt(a); }},
      {"log_ff", vpos, [](float a) { return std::log(a); }},
      {"abs_ff", va, [](float a) { return std::fabs(a); }},
      {"sign_ff", va, [](float a) { return a > 0 ? 1.0f : a < 0 ? -1.0f : 0.0f; }},
      {"floor_ff", va, [](float a) { return std::floor(a); }},
      {"ceil_ff", va, [](float a) { return std::ceil(a); }},
      {"round_ff", va, [](float a) { return std::round(a); }},
      {"noise_ff", va, [](float a) { return slander::lib::noise(a); }},
      {"cellnoise_ff", va, [](float a) { return slander::lib::cellnoise(a); }},
  };
  for (const auto& cs : cases)
    check(cs.id, 'f', {{'f', cs.f}}, [&](int i) { return fl(cs.ref(cs.f(i, 0))); });
}

TEST(SlanderBuiltins, TwoArgumentMathAgainstScalarReference) {
  check("atan_fff", 'f', {{'f', va}, {'f', vb}}, [](int i) { return fl(std::atan2(va(i, 0), vb(i, 0))); });
  check("pow_fff", 'f', {{'f', vpos}, {'f', vb}}, [](int i) { return fl(std::pow(vpos(i, 0), vb(i, 0))); });
  check("log_fff", 'f', {{'f', vpos}, {'f', [](int i, int) { return 2.0f + i; }}},
        [](int i) { return fl(std::log(vpos(i, 0)) / std::log(2.0f + i)); });
  check("mod_fff", 'f', {{'f', va}, {'f', [](int, int) { return 0.7f; }}},
        [](int i) { return fl(va(i, 0) - 0.7f * std::floor(va(i, 0) / 0.7f)); });
  check("step_fff", 'f', {{'f', [](int, int) { return 0.0f; }}, {'f', va}}, [](int i) { return fl(va(i, 0) < 0 ? 0.0f : 1.0f); });
  check("smoothstep_ffff", 'f', {{'f', [](int, int) { return -1.0f; }}, {'f', [](int, int) { return 1.0f; }}, {'f', va}},
        [](int i) {
          float t = std::clamp((va(i, 0) + 1.0f) / 2.0f, 0.0f, 1.0f);
          return fl(t * t * (3 - 2 * t));
        });
  check("noise_fff", 'f', {{'f', va}, {'f', vb}}, [](int i) { return fl(slander::lib::noise(va(i, 0), vb(i, 0))); });
}

TEST(SlanderBuiltins, ComponentwiseTriplesAgainstScalarReference) {
  check("min_cccR", 'c', {{'c', va}, {'c', vb}}, [](int i) {
    return V3(std::min(va(i, 0), vb(i, 0)), std::min(va(i, 1), vb(i, 1)), std::min(va(i, 2), vb(i, 2)));
  });
  check("max_fffR", 'f', {{'f', va}, {'f', vb}, {'f', vpos}}, [](int i) {
    return fl(std::max({va(i, 0), vb(i, 0), vpos(i, 0)}));
  });
  check("clamp_pppp", 'p', {{'p', va}, {'p', [](int, int) { return -0.5f; }}, {'p', [](int, int) { return 0.5f; }}},
        [](int i) { return V3(std::clamp(va(i, 0), -.5f, .5f), std::clamp(va(i, 1), -.5f, .5f), std::clamp(va(i, 2), -.5f, .5f)); });
  check("mix_cccf", 'c', {{'c', va}, {'c', vb}, {'f', [](int i, int) { return i / 15.0f; }}},
        [](int i) { float a = i / 15.0f; return tri(va, i) * (1 - a) + tri(vb, i) * a; });
  check("noise_cp", 'c', {{'p', va}}, [](int i) { return slander::lib::vnoise(tri(va, i)); });
  check("noise_fp", 'f', {{'p', va}}, [](int i) { return fl(slander::lib::noise(tri(va, i))); });
  check("noise_fpf", 'f', {{'p', va}, {'f', vb}}, [](int i) { return fl(slander::lib::noise(tri(va, i), vb(i, 0))); });
}

TEST(SlanderBuiltins, GeometryAgainstScalarReference) {
  check("length_fv", 'f', {{'v', va}}, [](int i) { return fl(tri(va, i).length()); });
  check("normalize_vv", 'v', {{'v', va}}, [](int i) { return tri(va, i).normalized(); });
  check("distance_fpp", 'f', {{'p', va}, {'p', vb}}, [](int i) { return fl((tri(va, i) - tri(vb, i)).length()); });
  check("reflect_vvv", 'v', {{'v', va}, {'v', vunit}}, [](int i) {
    V3 I = tri(va, i), N = tri(vunit, i);
    return I - 2.0f * I.dot(N) * N;
  });
  check("faceforward_vvvv", 'v', {{'v', va}, {'v', vb}, {'v', vunit}}, [](int i) {
    V3 N = tri(va, i);
    return (-tri(vb, i)).dot(tri(vunit, i)) < 0 ? -N : N;
  });
  check("ptlined_fppp", 'f', {{'p', va}, {'p', [](int, int) { return 0.0f; }}, {'p', [](int, int c) { return c == 0 ? 1.0f : 0.0f; }}},
        [](int i) {
          V3 q = tri(va, i);
          float t = std::clamp(q.x, 0.0f, 1.0f);
          return fl((q - V3(t, 0, 0)).length());
        });
  check("xcomp_fp", 'f', {{'p', va}}, [](int i) { return fl(va(i, 0)); });
  check("zcomp_fn", 'f', {{'n', va}}, [](int i) { return fl(va(i, 2)); });
}

TEST(SlanderBuiltins, DerivativesMatchAnalytic) {
  // x = 3u + 2v + u*u over a 17 x 9 grid: Du(x) ≈ 3 + 2u (+du forward difference), Dv(x) = 2.
  auto p = load(R"(SLC 1
surface d
global varying float u
global varying float v
global varying point P
local varying float x
local varying float a
local varying float b
local varying float c
local varying float ar
local varying point nn
temp varying float $t
const uniform float $2 2
const uniform float $3 3
.code
.main
mul x u $3
mul $t v $2
add x x $t
mul $t u u
add x x $t
call Du_ff a x
call Dv_ff b x
call Deriv_fff c x u
call area_fp ar P
call calculatenormal_pp nn P
)");
  ASSERT_TRUE(p);
  const int nu = 17, nv = 9;
  auto g = plane_grid(nu, nv);
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  ASSERT_EQ(ex.run(), StopReason::Finished);
  auto a = *ex.values("a"), b = *ex.values("b"), c = *ex.values("c"), ar = *ex.values("ar"), nn = *ex.values("nn");
  float du = 1.0f / (nu - 1), dv = 1.0f / (nv - 1);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      int k = j * nu + i;
      float u = i * du;
      float fwd = i + 1 < nu ? 3 + 2 * u + du : 3 + 2 * u - du;  // exact forward/backward difference
      EXPECT_NEAR(a.at(k), fwd, 1e-3f) << i << "," << j;
      EXPECT_NEAR(b.at(k), 2.0f, 1e-3f);
      EXPECT_NEAR(c.at(k), fwd, 1e-3f);  // Deriv(x, u) = Du(x)/Du(u) + Dv(x)/Dv(u) (Dv(u) = 0)
      EXPECT_NEAR(ar.at(k), du * dv, 1e-6f);
      EXPECT_NEAR(nn.at(k, 2), 1.0f, 1e-5f);
      EXPECT_NEAR(nn.at(k, 0), 0.0f, 1e-5f);
    }
}

TEST(SlanderBuiltins, StringsFormatAndMatch) {
  auto p = load(R"(SLC 1
surface s
local uniform string a
local uniform string f
local uniform float m
local uniform float m2
const uniform string $x "abc"
const uniform string $y "def"
const uniform string $pat "%s-%g"
const uniform string $re "^ab.d"
const uniform float $2 2.5
.code
.main
call concat_sssR a $x $y
call format_ssE f $pat a $2
call match_fss m $re a
call match_fss m2 $y $x
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(2, 2);
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  ASSERT_EQ(ex.run(), StopReason::Finished);
  EXPECT_EQ(ex.values("a")->strings[0], "abcdef");
  EXPECT_EQ(ex.values("f")->strings[0], "abcdef-2.5");
  EXPECT_EQ(ex.values("m")->at(0), 1.0f);
  EXPECT_EQ(ex.values("m2")->at(0), 0.0f);
}

TEST(SlanderBuiltins, SplineAndRandomAreDeterministic) {
  auto p = load(R"(SLC 1
surface s
global varying float s
local varying float r1
local varying float r2
local varying float sp
const uniform float $0 0
const uniform float $1 1
const uniform float $2 2
const uniform float $3 3
.code
.main
call random_f r1
call random_f r2
call spline_ffffffR sp s $0 $1 $2 $3
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(16, 1);
  g->id = 77;
  ShadingEngine e;
  ShaderInstance inst(p);
  Execution ex(e, *g, inst);
  ASSERT_EQ(ex.run(), StopReason::Finished);
  auto r1 = *ex.values("r1"), r2 = *ex.values("r2"), sp = *ex.values("sp");
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(r1.at(i), slander::lib::random_float(77, i, 0));
    EXPECT_EQ(r2.at(i), slander::lib::random_float(77, i, 1));
    EXPECT_GE(r1.at(i), 0.0f);
    EXPECT_LT(r1.at(i), 1.0f);
    // catmull-rom through knots 0 1 2 3 on a straight line: spline(t) = 1 + t
    EXPECT_NEAR(sp.at(i), 1.0f + i / 15.0f, 1e-5f);
  }
}

#include <filesystem>

#include "buffy_oiio/plugin.h"

TEST(SlanderBuiltins, TextureLookupThroughRendererTextures) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / "slander_tex_test";
  fs::create_directories(dir);
  std::string file = (dir / "half.tx").string();
  {
    // left half (s < 0.5) red, right half blue; made into a texture through the plugin (the
    // test does not link OpenImageIO: only the tests that look textures up load it)
    std::vector<float> img(64 * 64 * 3);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        float* px = &img[size_t(y * 64 + x) * 3];
        px[0] = x < 32 ? 1.0f : 0.0f;
        px[1] = 0.0f;
        px[2] = x < 32 ? 0.0f : 1.0f;
      }
    std::string error;
    buffy_oiio::Plugin* oiio = buffy_oiio::plugin(&error);
    ASSERT_TRUE(oiio) << error;
    buffy_oiio::WriteJob w;
    w.path = (dir / "half.tif").string();
    w.format = "tiff";
    w.width = w.height = 64;
    w.channels = 3;
    w.pixels = img.data();
    ASSERT_TRUE(oiio->write_image(w, error)) << error;
    buffy_oiio::MapJob job;
    job.files = {w.path};
    job.output = job.name = file;
    job.format = "float";
    ASSERT_TRUE(oiio->make_map(job, error)) << error;
  }
  struct Services : RendererServices {
    Textures tex;
    Textures* textures() override { return &tex; }
  } services;
  std::string text = std::string("SLC 1\nsurface tx\nglobal varying float s\nglobal varying float t\nglobal varying color Ci\n") +
                     "const uniform string $name \"" + file + "\"\n.code\n.main\ncall texture_csffV Ci $name s t\n";
  auto q = load(text);
  ASSERT_TRUE(q);
  auto g = plane_grid(16, 16);
  ShadingEngine e(&services);
  ShaderInstance inst(q);
  ShaderGroup grp;
  grp.surface = &inst;
  ASSERT_TRUE(e.run_surface(*g, grp));
  for (int i = 0; i < g->npoints(); ++i) {
    float s = g->comp(Global::s, 0)[i], t = g->comp(Global::t, 0)[i];
    if (t < 0.15f || t > 0.85f || s < 0.15f || s > 0.85f) continue;  // footprint reaches the black border
    if (s < 0.4f) {
      EXPECT_NEAR(g->comp(Global::Ci, 0)[i], 1.0f, 0.05f) << s;
      EXPECT_NEAR(g->comp(Global::Ci, 2)[i], 0.0f, 0.05f) << s;
    } else if (s > 0.6f) {
      EXPECT_NEAR(g->comp(Global::Ci, 0)[i], 0.0f, 0.05f) << s;
      EXPECT_NEAR(g->comp(Global::Ci, 2)[i], 1.0f, 0.05f) << s;
    }
  }
  fs::remove_all(dir);
}

TEST(SlanderBuiltins, MoreRowsAgainstScalarReference) {
  // periodic noise repeats with its period; cellnoise is constant per cell
  check("pnoise_fff", 'f', {{'f', va}, {'f', [](int, int) { return 3.0f; }}},
        [](int i) { return fl(slander::lib::pnoise(va(i, 0) + 3.0f, 3.0f)); });
  check("cellnoise_fp", 'f', {{'p', va}}, [](int i) {
    V3 p = tri(va, i);
    return fl(slander::lib::cellnoise(V3(std::floor(p.x) + 0.5f, std::floor(p.y) + 0.5f, std::floor(p.z) + 0.5f)));
  });
  check("refract_vvvf", 'v', {{'v', [](int, int c) { return c == 2 ? -1.0f : 0.0f; }}, {'v', [](int, int c) { return c == 2 ? 1.0f : 0.0f; }},
                              {'f', [](int i, int) { return 0.5f + 0.05f * i; }}},
        [](int) { return V3(0, 0, -1); });  // straight through at normal incidence
  check("rotate_ppfpp", 'p', {{'p', [](int, int c) { return c == 0 ? 1.0f : 0.0f; }}, {'f', [](int i, int) { return 0.1f * i; }},
                              {'p', [](int, int) { return 0.0f; }}, {'p', [](int, int c) { return c == 2 ? 1.0f : 0.0f; }}},
        [](int i) { return V3(std::cos(0.1f * i), std::sin(0.1f * i), 0.0f); }, 1e-4f);
  check("spline_pfppppR", 'p', {{'f', [](int i, int) { return i / 15.0f; }}, {'p', [](int, int c) { return -1.0f + c; }},
                                {'p', [](int, int c) { return 0.0f + c; }}, {'p', [](int, int c) { return 1.0f + c; }},
                                {'p', [](int, int c) { return 2.0f + c; }}},
        [](int i) { float t = i / 15.0f; return V3(t, 1 + t, 2 + t); });
  check("Du_cc", 'c', {{'c', va}}, [](int) { return V3(0.3f * 15.0f); }, 1e-3f);  // d(0.3 i)/du with du = 1/15
}

TEST(SlanderBuiltins, DtimeDifferencesTheTwoTimesOfATwinGrid) {
  // x = u*u + P.y: on a 5 x 8 grid holding a 5 x 4 grid twice (twin_time 0.5) whose second half
  // has P.y raised by t(u) = u, Dtime(x) = t(u) / 0.5 at both copies of a point; Dv does not
  // difference across the seam; an ordinary grid gives Dtime 0.
  auto p = load(R"(SLC 1
surface dt dtime
global varying float u
global varying float v
global varying point P
local varying float x
local varying float d
local varying vector dp
local varying float b
temp varying float $t
const uniform float $1 1
.code
.main
mul x u u
compget $t P $1
add x x $t
call Dtime_ff d x
call Dtime_vp dp P
call Dv_ff b v
)");
  ASSERT_TRUE(p);
  EXPECT_TRUE(p->uses_dtime());
  const int nu = 5, nv = 4, n = nu * nv;
  auto twin = [&](float twin_time) {
    auto g = std::make_unique<ShadingGrid>(nu, 2 * nv);
    auto half = plane_grid(nu, nv);
    for (Global gl : {Global::u, Global::v, Global::du, Global::dv})
      for (int i = 0; i < 2 * n; ++i) g->comp(gl, 0)[i] = half->comp(gl, 0)[i % n];
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 2 * n; ++i)
        g->comp(Global::P, c)[i] = half->comp(Global::P, c)[i % n] + (c == 1 && i >= n ? half->comp(Global::u, 0)[i % n] : 0.0f);
    g->twin_time = twin_time;
    return g;
  };
  for (float tt : {0.5f, 0.0f}) {
    auto g = twin(tt);
    ShadingEngine e;
    ShaderInstance inst(p);
    Execution ex(e, *g, inst);
    ASSERT_EQ(ex.run(), StopReason::Finished);
    auto d = *ex.values("d"), dp = *ex.values("dp"), b = *ex.values("b");
    for (int i = 0; i < 2 * n; ++i) {
      const float u = g->comp(Global::u, 0)[i];
      EXPECT_NEAR(d.at(i), tt > 0 ? u / tt : 0.0f, 1e-5f) << i;
      EXPECT_NEAR(dp.at(i, 1), tt > 0 ? u / tt : 0.0f, 1e-5f) << i;
      EXPECT_EQ(dp.at(i, 0), 0.0f);
      if (tt > 0) {
        EXPECT_NEAR(b.at(i), 1.0f, 1e-4f) << i;  // Dv(v) = 1 in both halves
      }
    }
  }
}
