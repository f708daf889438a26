// Lights run on the surface's grid: diffuse()/ambient() against the analytic sums, an
// illuminance loop (with cone and category) equal to diffuse(), lightsource() message passing,
// and a light's cached result reused across calls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_util.h"

using namespace slander;
using slander::test::load;
using slander::test::plane_grid;

namespace {

const char* kAmbient = R"(SLC 1
light amb
param uniform float intensity 0.1
global varying color Cl
.code
.main
mov Cl intensity
)";
const char* kDistant = R"(SLC 1
light dist
param uniform float intensity 1
param uniform vector direction 0 0 -1
param uniform string __category "key"
global varying color Cl
.code
.main
solar_cone direction intensity 2
mov Cl intensity
)";
const char* kPoint = R"(SLC 1
light pt
param uniform float intensity 1
param uniform point from 0.5 0.5 1
param uniform string __category "fill"
global varying vector L
global varying color Cl
temp varying float $d
temp varying color $c
.code
.main
illuminate from 4
dot $d L L
div $c intensity $d
mov Cl $c
)";

const char* kSurface = R"(SLC 1
surface lit
global varying normal N
global varying point P
global varying vector L
global varying color Cl
global varying color Ci
global varying color Os
local varying color dif
local varying color amb
local varying color acc
local varying color keyonly
local varying float seen
temp varying vector $ln
temp varying float $dot
temp varying color $t
temp uniform float $ok
temp uniform float $inten
const uniform float $halfpi 1.57079633
const uniform float $0 0
const uniform string $key "key"
const uniform string $iname "intensity"
.code
.main
call diffuse_cn dif N
call ambient_c amb
mov acc $0
illuminance_cone P N $halfpi 10
call normalize_vv $ln L
dot $dot $ln N
mul $t Cl $dot
add acc acc $t
call lightsource_fsOa $ok $iname $inten
add seen seen $inten
mov keyonly $0
illuminance_cat $key P 13
add keyonly keyonly Cl
mov Ci dif
)";

}  // namespace

TEST(SlanderLighting, DiffuseAmbientAndIlluminanceAgree) {
  auto amb = load(kAmbient, "amb.slc"), dist = load(kDistant, "dist.slc"), pt = load(kPoint, "pt.slc");
  auto surf = load(kSurface, "lit.slc");
  ASSERT_TRUE(amb && dist && pt && surf);
  ShaderInstance la(amb), ld(dist), lp(pt), s(surf);
  lp.set_param(ParamValue::of_float("intensity", 2.0f));
  ShaderGroup grp;
  grp.surface = &s;
  grp.lights = {&la, &ld, &lp};
  auto g = plane_grid(6, 5);
  ShadingEngine e;
  Execution ex(e, *g, s, &grp);
  ASSERT_EQ(ex.run(), StopReason::Finished);
  auto dif = *ex.values("dif"), amb_v = *ex.values("amb"), acc = *ex.values("acc"), key = *ex.values("keyonly"),
       seen = *ex.values("seen");
  for (int i = 0; i < g->npoints(); ++i) {
    float u = g->comp(Global::u, 0)[i], v = g->comp(Global::v, 0)[i];
    Imath::V3f Ls(0.5f - u, 0.5f - v, 1.0f);
    float d2 = Ls.dot(Ls);
    float want = 1.0f + (2.0f / d2) * (1.0f / std::sqrt(d2));  // distant + point (Cl·cos)
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(dif.at(i, c), want, 1e-4f) << i;
      EXPECT_NEAR(acc.at(i, c), want, 1e-4f) << i;
      EXPECT_NEAR(amb_v.at(i, c), 0.1f, 1e-6f);
      EXPECT_NEAR(key.at(i, c), 1.0f, 1e-6f);  // only the "key" light
    }
    EXPECT_NEAR(seen.at(i), 1.0f + 2.0f, 1e-6f);  // lightsource("intensity") of each non-ambient light
  }
}

namespace {
// The host's versions of amb.slc and pt.slc (HostLight, as slander/embed.h's callbacks make).
struct HostAmbient : HostLight {
  bool ambient() const override { return true; }
  void illuminate(const HostLightQuery& q) const override {
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < q.n; ++i) q.Cl[c][i] = 0.1f;
  }
};
struct HostPoint : HostLight {
  void illuminate(const HostLightQuery& q) const override {
    for (int i = 0; i < q.n; ++i) {
      Imath::V3f L(0.5f - q.Ps[0][i], 0.5f - q.Ps[1][i], 1.0f - q.Ps[2][i]);  // towards (0.5,0.5,1)
      for (int c = 0; c < 3; ++c) {
        q.L[c][i] = L[c];
        q.Cl[c][i] = 2.0f / L.dot(L);
      }
      q.lit[i] = 1;
    }
  }
};
}  // namespace

TEST(SlanderLighting, HostLightsMixWithLightShaders) {
  // The same sums as DiffuseAmbientAndIlluminanceAgree with the ambient and point lights given
  // by the host: no category, no lightsource() values, the rest identical.
  auto dist = load(kDistant, "dist.slc"), surf = load(kSurface, "lit.slc");
  ASSERT_TRUE(dist && surf);
  ShaderInstance la(nullptr), ld(dist), lp(nullptr), s(surf);
  la.host_light = std::make_shared<HostAmbient>();
  lp.host_light = std::make_shared<HostPoint>();
  ShaderGroup grp;
  grp.surface = &s;
  grp.lights = {&la, &ld, &lp};
  auto g = plane_grid(6, 5);
  ShadingEngine e;
  Execution ex(e, *g, s, &grp);
  ASSERT_EQ(ex.run(), StopReason::Finished);
  auto dif = *ex.values("dif"), amb_v = *ex.values("amb"), acc = *ex.values("acc"), key = *ex.values("keyonly"),
       seen = *ex.values("seen");
  for (int i = 0; i < g->npoints(); ++i) {
    float u = g->comp(Global::u, 0)[i], v = g->comp(Global::v, 0)[i];
    Imath::V3f Ls(0.5f - u, 0.5f - v, 1.0f);
    float d2 = Ls.dot(Ls);
    float want = 1.0f + (2.0f / d2) * (1.0f / std::sqrt(d2));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(dif.at(i, c), want, 1e-4f) << i;
      EXPECT_NEAR(acc.at(i, c), want, 1e-4f) << i;
      EXPECT_NEAR(amb_v.at(i, c), 0.1f, 1e-6f);
      EXPECT_NEAR(key.at(i, c), 1.0f, 1e-6f);
    }
    // Only the light shader answers lightsource(): for the host point light the query fails and
    // leaves its output as it was (the distant light's 1), so seen = 1 + 1, not 1 + 2.
    EXPECT_NEAR(seen.at(i), 2.0f, 1e-6f);
  }
}

TEST(SlanderLighting, LightsRunThroughShadingEngine) {
  auto dist = load(kDistant), surf = load(R"(SLC 1
surface d
global varying normal N
global varying color Ci
.code
.main
call diffuse_cn Ci N
)");
  ASSERT_TRUE(dist && surf);
  ShaderInstance ld(dist), s(surf);
  ld.set_param(ParamValue::of_float("intensity", 0.25f));
  ShaderGroup grp;
  grp.surface = &s;
  grp.lights = {&ld};
  auto g = plane_grid(4, 4);
  ShadingEngine e;
  ASSERT_TRUE(e.shade(*g, grp));
  for (int i = 0; i < g->npoints(); ++i) EXPECT_NEAR(g->comp(Global::Ci, 1)[i], 0.25f, 1e-6f);
  // run_light fills L (surface -> light) and Cl on the grid
  ASSERT_TRUE(e.run_light(*g, ld));
  EXPECT_NEAR(g->comp(Global::L, 2)[3], 1.0f, 1e-6f);
  EXPECT_NEAR(g->comp(Global::Cl, 0)[3], 0.25f, 1e-6f);
}

TEST(SlanderLighting, MessagePassingBetweenStagesAndVolumes) {
  auto disp = load(R"(SLC 1
displacement d
param uniform float Km 0.25
param output varying float height 0
global varying float s
global varying point P
.code
.main
mul height s Km
)", "d.slc");
  auto surf = load(R"(SLC 1
surface m
global varying color Ci
local varying float h
local uniform float km
local varying float ok1
local uniform float ok2
local uniform float ok3
local uniform string name
const uniform string $h "height"
const uniform string $k "Km"
const uniform string $none "nothere"
const uniform string $r "renderer"
.code
.main
call displacement_fsOa ok1 $h h
call displacement_fsOa ok2 $k km
call displacement_fsOa ok3 $none km
call rendererinfo_fsOa ok3 $r name
triple Ci h km ok1
)", "m.slc");
  auto atmo = load(R"(SLC 1
volume fogish
param uniform float density 0.5
global varying color Ci
.code
.main
mul Ci Ci density
)", "a.slc");
  ASSERT_TRUE(disp && surf && atmo);
  ShaderInstance di(disp), si(surf), ai(atmo);
  ShaderGroup grp;
  grp.displacement = &di;
  grp.surface = &si;
  grp.atmosphere = &ai;
  auto g = plane_grid(5, 2);
  ShadingEngine e;
  ASSERT_TRUE(e.shade(*g, grp));
  for (int i = 0; i < g->npoints(); ++i) {
    float s = g->comp(Global::s, 0)[i];
    EXPECT_NEAR(g->comp(Global::Ci, 0)[i], 0.5f * s * 0.25f, 1e-6f);  // surface read height, atmosphere halved
    EXPECT_NEAR(g->comp(Global::Ci, 1)[i], 0.5f * 0.25f, 1e-6f);
    EXPECT_NEAR(g->comp(Global::Ci, 2)[i], 0.5f * 1.0f, 1e-6f);
  }
  // the same surface alone: no displacement bound -> the message fails, outputs untouched
  ShaderGroup alone;
  alone.surface = &si;
  ASSERT_TRUE(e.run_surface(*g, alone));
  EXPECT_EQ(g->comp(Global::Ci, 2)[0], 0.0f);
}

TEST(SlanderLighting, ImagerRunsOverPixels) {
  auto im = load(R"(SLC 1
imager bg
param uniform color background 0.2 0.4 0.6
global varying color Ci
global varying color Oi
global uniform float alpha
temp varying color $t
temp varying color $one
const uniform float $1 1
.code
.main
sub $one $1 Oi
mul $t background $one
add Ci Ci $t
)", "bg.slc");
  ASSERT_TRUE(im);
  ShaderInstance ii(im);
  ShadingGrid g(4, 4);
  g.fill(Global::Ci, 0, 0, 0);
  g.fill(Global::Oi, 0, 0, 0);
  g.set(Global::Oi, 5, 1, 1, 1);
  g.set(Global::Ci, 5, 1, 1, 1);
  ShadingEngine e;
  ASSERT_TRUE(e.run_imager(g, ii));
  EXPECT_NEAR(g.comp(Global::Ci, 1)[0], 0.4f, 1e-6f);
  EXPECT_NEAR(g.comp(Global::Ci, 1)[5], 1.0f, 1e-6f);
}

namespace {
const char* kArraySums = R"(SLC 1
surface sums
global varying normal N
global varying vector I
global varying float u
local varying color df
local varying color sf
local varying vector nf
local varying normal ff
local varying color dm
local varying color sm
local varying vector nm
local varying normal fm
local varying vector V
temp varying vector $t
temp varying float $c
const uniform float $r 0.2
const uniform float $half 0.5
.code
.main
call normalize_vv $t I
neg V $t
call diffuse_cn df N
call specular_cnvf sf N V $r
call normalize_vv nf N
call faceforward_vvv ff N I
lt $c u $half
if $c 12 12
call diffuse_cn dm N
call specular_cnvf sm N V $r
call normalize_vv nm N
call faceforward_vvv fm N I
)";

using V3 = Imath::V3f;
V3 unit(const V3& v) {
  float l = v.length();
  return l > 0.0f ? v / l : V3(0.0f);
}
}  // namespace

TEST(SlanderLighting, ArrayLoopsEqualThePointByPointForm) {
  // diffuse, specular, normalize and faceforward run as loops over the grid's arrays
  // (docs/bytecode.md "Speed"). Their values must be bit for bit those of the point-by-point
  // formulas, with every point running and under a varying if, for zero normals, normals so
  // short that Imath's length() takes its careful path, and normals facing away.
  auto amb = load(kAmbient, "amb.slc"), dist = load(kDistant, "dist.slc"), pt = load(kPoint, "pt.slc");
  auto surf = load(kArraySums, "sums.slc");
  ASSERT_TRUE(amb && dist && pt && surf);
  ShaderInstance la(amb), ld(dist), lp(pt), s(surf);
  lp.set_param(ParamValue::of_float("intensity", 2.0f));
  ShaderGroup grp;
  grp.surface = &s;
  grp.lights = {&la, &ld, &lp};
  auto g = plane_grid(8, 4);
  const int n = g->npoints();
  for (int i = 0; i < n; ++i) {
    V3 nv(std::sin(1.7f * i), std::cos(0.9f * i), 0.6f + 0.1f * (i % 5));
    if (i % 8 == 0) nv = V3(0.0f);
    if (i % 8 == 1) nv = V3(1e-20f, -2e-20f, 1e-20f);  // length² below 2·FLT_MIN
    if (i % 8 == 2) nv = V3(0.0f, 0.0f, -1.0f);         // facing away from both lights
    if (i % 8 == 3) nv = V3(3.0f, -2.0f, 0.5f);         // not unit
    g->set(Global::N, i, nv.x, nv.y, nv.z);
    float u = g->comp(Global::u, 0)[i], v = g->comp(Global::v, 0)[i];
    g->set(Global::I, i, u - 0.5f, v - 0.5f, 1.0f);            // from an eye at (0.5, 0.5, -1)
    g->set(Global::Ng, i, 0.0f, 0.0f, i % 3 == 0 ? -1.0f : 1.0f);  // faceforward flips 2 of 3
  }
  ShadingEngine e;
  Execution ex(e, *g, s, &grp);
  ASSERT_EQ(ex.run(), StopReason::Finished);
  auto df = *ex.values("df"), sf = *ex.values("sf"), nf = *ex.values("nf"), ff = *ex.values("ff");
  auto dm = *ex.values("dm"), sm = *ex.values("sm"), nm = *ex.values("nm"), fm = *ex.values("fm");
  for (int i = 0; i < n; ++i) {
    V3 N(g->comp(Global::N, 0)[i], g->comp(Global::N, 1)[i], g->comp(Global::N, 2)[i]);
    V3 I(g->comp(Global::I, 0)[i], g->comp(Global::I, 1)[i], g->comp(Global::I, 2)[i]);
    V3 P(g->comp(Global::P, 0)[i], g->comp(Global::P, 1)[i], g->comp(Global::P, 2)[i]);
    V3 Ng(g->comp(Global::Ng, 0)[i], g->comp(Global::Ng, 1)[i], g->comp(Global::Ng, 2)[i]);
    V3 V = -unit(I);
    // The two non-ambient lights: unit surface -> light vector and colour.
    V3 Lp = P - V3(0.5f, 0.5f, 1.0f);  // pt.slc's L (light -> surface)
    float d2 = Lp.x * Lp.x + Lp.y * Lp.y + Lp.z * Lp.z;
    struct Light {
      V3 Ln, Cl;
    } lights[2] = {{unit(-V3(0.0f, 0.0f, -1.0f)), V3(1.0f)}, {unit(-Lp), V3(2.0f / d2)}};
    V3 dif(0.0f), spec(0.0f);
    for (const Light& l : lights) {
      float nd = l.Ln.dot(unit(N));
      dif = dif + (nd > 0.0f ? l.Cl * nd : V3(0.0f));
      if (l.Ln.dot(unit(N)) <= 0.0f) continue;
      V3 H = unit(l.Ln + unit(V));
      float nh = std::max(0.0f, unit(N).dot(H));
      spec = spec + l.Cl * std::pow(nh, 8.0f / 0.2f);
    }
    V3 ffw = (-I).dot(Ng) < 0.0f ? -N : N;
    bool on = g->comp(Global::u, 0)[i] < 0.5f;
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(df.at(i, c), dif[c]) << "point " << i << " component " << c;
      EXPECT_EQ(sf.at(i, c), spec[c]) << "point " << i << " component " << c;
      EXPECT_EQ(nf.at(i, c), unit(N)[c]) << "point " << i << " component " << c;
      EXPECT_EQ(ff.at(i, c), ffw[c]) << "point " << i << " component " << c;
      EXPECT_EQ(dm.at(i, c), on ? dif[c] : 0.0f) << "point " << i << " component " << c;
      EXPECT_EQ(sm.at(i, c), on ? spec[c] : 0.0f) << "point " << i << " component " << c;
      EXPECT_EQ(nm.at(i, c), on ? unit(N)[c] : 0.0f) << "point " << i << " component " << c;
      EXPECT_EQ(fm.at(i, c), on ? ffw[c] : 0.0f) << "point " << i << " component " << c;
    }
    if (i % 8 == 1) {
      EXPECT_GT(nf.at(i, 0), 0.3f) << "a tiny normal still normalises";
    }
  }
}
