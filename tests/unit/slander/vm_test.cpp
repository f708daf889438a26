// The VM executing hand-written .slc over grids: results point by point against plain C++,
// nested varying control flow (if/else, loops with break/continue, inlined functions with
// return), parameter binding, faults, arrays and the instruction budget.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "lib/noise.h"
#include "test_util.h"

using namespace slander;
using slander::test::load;
using slander::test::plane_grid;

namespace {

std::string doc_example() { return slander::test::bytecode_doc_example(); }

bool run_surface(const std::shared_ptr<const Program>& p, ShadingGrid& g, ShaderInstance* inst_in = nullptr,
                 ShadingEngine* eng = nullptr, CollectingSink* sink_out = nullptr) {
  CollectingSink sink;
  ShadingEngine local(nullptr, sink_out ? sink_out : &sink);
  ShadingEngine& e = eng ? *eng : local;
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = inst_in ? inst_in : &inst;
  return e.run_surface(g, grp);
}

float ci(const ShadingGrid& g, int i, int c = 0) { return g.comp(Global::Ci, c)[i]; }

}  // namespace

TEST(SlanderVM, DocumentedExampleMatchesPlainCpp) {
  auto p = load(doc_example());
  ASSERT_TRUE(p);
  auto g = plane_grid(9, 7);
  ASSERT_TRUE(run_surface(p, *g));
  for (int i = 0; i < g->npoints(); ++i) {
    float s = g->comp(Global::s, 0)[i], t = g->comp(Global::t, 0)[i];
    Imath::V3f P(g->comp(Global::P, 0)[i], g->comp(Global::P, 1)[i], g->comp(Global::P, 2)[i]);
    float f = s > 0.5f ? t * 0.5f : 1.0f;
    for (int k = 0; k < 3; ++k) f += slander::lib::noise(P * static_cast<float>(k));
    float kh = 0.5f * 2.0f;
    EXPECT_NEAR(ci(*g, i, 0), 1.0f * f * kh, 1e-5f) << i;
    EXPECT_NEAR(ci(*g, i, 1), 0.5f * f * kh, 1e-5f) << i;
    EXPECT_NEAR(ci(*g, i, 2), 0.25f * f * kh, 1e-5f) << i;
  }
}

TEST(SlanderVM, NestedVaryingIfElse) {
  auto p = load(R"(SLC 1
surface nested
global varying float s
global varying float t
global varying color Ci
local varying float x
temp varying float $a
temp varying float $b
const uniform float $h 0.5
const uniform float $1 1
const uniform float $2 2
const uniform float $3 3
.code
.main
gt $a s $h
if $a 7 8
gt $b t $h
if $b 5 6
mov x $1
mov x $2
nop
mov x $3
mov Ci x
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(8, 8);
  ASSERT_TRUE(run_surface(p, *g));
  for (int i = 0; i < g->npoints(); ++i) {
    float s = g->comp(Global::s, 0)[i], t = g->comp(Global::t, 0)[i];
    float want = s > 0.5f ? (t > 0.5f ? 1.0f : 2.0f) : 3.0f;
    EXPECT_EQ(ci(*g, i), want) << "s=" << s << " t=" << t;
  }
}

TEST(SlanderVM, VaryingLoopWithBreakAndContinue) {
  auto p = load(R"(SLC 1
surface loops
global varying float s
global varying color Ci
local varying float i
local varying float acc
temp varying float $c
temp varying float $lim
temp varying float $b
const uniform float $0 0
const uniform float $1 1
const uniform float $10 10
const uniform float $3 3
.code
.main
mov i $0
mov acc $0
mul $lim s $10
loop $c 5 12 13
lt $c i $10
ge $b i $lim
if $b 8 8
break 1
eq $b i $3
if $b 11 11
continue 1
add acc acc $1
add i i $1
mov Ci acc
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(11, 3);
  ASSERT_TRUE(run_surface(p, *g));
  for (int k = 0; k < g->npoints(); ++k) {
    float lim = g->comp(Global::s, 0)[k] * 10.0f;
    float acc = 0;
    for (float i = 0; i < 10; i += 1) {
      if (i >= lim) break;
      if (i == 3) continue;
      acc += 1;
    }
    EXPECT_EQ(ci(*g, k), acc) << "lim=" << lim;
  }
}

TEST(SlanderVM, ReturnFromInlinedFunctionUnderVaryingIf) {
  auto p = load(R"(SLC 1
surface fn
global varying float s
global varying color Ci
local varying float r
temp varying float $c
const uniform float $0 0
const uniform float $half 0.5
const uniform float $1 1
const uniform float $2 2
.code
.main
mov r $0
fnenter "f" 8
gt $c s $half
if $c 6 6
mov r $1
return
mov r $2
add r r $1
fnexit
mov Ci r
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(8, 2);
  ASSERT_TRUE(run_surface(p, *g));
  for (int k = 0; k < g->npoints(); ++k) {
    float s = g->comp(Global::s, 0)[k];
    EXPECT_EQ(ci(*g, k), s > 0.5f ? 1.0f : 3.0f) << s;
  }
}

// A return inside a loop of an inlined function: the returned points take no further
// iteration and skip the code after the loop.
TEST(SlanderVM, ReturnInsideALoopLeavesItForGood) {
  auto p = load(R"(SLC 1
surface fnloop
global varying float u
global varying color Ci
local varying float r
local uniform float k
temp uniform float $c
temp varying float $x
temp varying float $b
const uniform float $0 0
const uniform float $1 1
const uniform float $6 6
const uniform float $100 100
.code
.main
fnenter "f" 12
mov r $0
mov k $0
loop $c 5 10 11
lt $c k $6
mul $x u $6
gt $b k $x
if $b 9 9
return
add r r $1
add k k $1
add r r $100
fnexit
mov Ci r
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(13, 2);
  ASSERT_TRUE(run_surface(p, *g));
  for (int i = 0; i < g->npoints(); ++i) {
    float u = g->comp(Global::u, 0)[i];
    float r = 0;
    bool returned = false;
    for (float k = 0; k < 6 && !returned; k += 1) {
      if (k > u * 6) returned = true;
      else r += 1;
    }
    if (!returned) r += 100;
    EXPECT_EQ(ci(*g, i), r) << "u=" << u;
  }
}

// When every active point has left the loop body (a uniform break), the rest of the body does
// not run, not even its uniform instructions (which would otherwise run once for no point).
TEST(SlanderVM, UniformWritesAfterAllPointsBreakDoNotRun) {
  auto p = load(R"(SLC 1
surface brk
global varying color Ci
local uniform float n
local uniform float k
temp uniform float $c
temp uniform float $b
const uniform float $0 0
const uniform float $1 1
const uniform float $7 7
const uniform float $10 10
.code
.main
mov n $0
mov k $0
loop $c 4 8 9
lt $c k $10
ge $b k $7
if $b 7 7
break 1
add n n $1
add k k $1
mov Ci n
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(4, 2);
  ASSERT_TRUE(run_surface(p, *g));
  for (int i = 0; i < g->npoints(); ++i) EXPECT_EQ(ci(*g, i), 7.0f);
}

// A uniform variable written under a varying condition takes the value when any point runs the
// write, and every point sees it (the SIMD meaning, docs/bytecode.md); when no point runs it,
// it keeps its value.
TEST(SlanderVM, UniformWriteUnderVaryingIfHasTheSimdMeaning) {
  auto p = load(R"(SLC 1
surface simd
global varying float s
global varying color Ci
local uniform float x
local uniform float y
temp varying float $a
temp varying float $b
const uniform float $h 0.5
const uniform float $big 2
const uniform float $1 1
const uniform float $3 3
.code
.main
gt $a s $h
if $a 3 3
mov x $1
gt $b s $big
if $b 6 6
mov y $3
add x x y
mov Ci x
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(8, 2);
  ASSERT_TRUE(run_surface(p, *g));
  for (int i = 0; i < g->npoints(); ++i) EXPECT_EQ(ci(*g, i), 1.0f);
}

TEST(SlanderVM, UniformConditionTakesOneBranch) {
  auto p = load(R"(SLC 1
surface uni
param uniform float K 1
global varying color Ci
temp uniform float $c
const uniform float $0 0
const uniform float $5 5
const uniform float $7 7
.code
.main
gt $c K $0
if $c 3 4
mov Ci $5
mov Ci $7
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(4, 4);
  ASSERT_TRUE(run_surface(p, *g));
  EXPECT_EQ(ci(*g, 5), 5.0f);
  ShaderInstance inst(p);
  inst.set_param(ParamValue::of_float("K", -1.0f));
  ASSERT_TRUE(run_surface(p, *g, &inst));
  EXPECT_EQ(ci(*g, 5), 7.0f);
}

TEST(SlanderVM, ParameterBindingOrder) {
  auto p = load(R"(SLC 1
surface params
param uniform float Ka 1
param uniform float Kb
param varying float Kc 0
global varying color Ci
const uniform float $2 2
.code
.init Kb
mul Kb Ka $2
.main
triple Ci Ka Kb Kc
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(3, 3);
  ASSERT_TRUE(run_surface(p, *g));
  EXPECT_EQ(ci(*g, 4, 0), 1.0f);
  EXPECT_EQ(ci(*g, 4, 1), 2.0f);  // expression default from Ka
  EXPECT_EQ(ci(*g, 4, 2), 0.0f);
  ShaderInstance inst(p);
  inst.set_param(ParamValue::of_float("Ka", 3.0f));
  ASSERT_TRUE(run_surface(p, *g, &inst));
  EXPECT_EQ(ci(*g, 4, 0), 3.0f);
  EXPECT_EQ(ci(*g, 4, 1), 6.0f);
  inst.set_param(ParamValue::of_float("Kb", 5.0f));
  ASSERT_TRUE(run_surface(p, *g, &inst));
  EXPECT_EQ(ci(*g, 4, 1), 5.0f);
  // a varying primitive variable overrides the parameter of the same name and type
  PrimVar pv;
  pv.name = "Kc";
  pv.type = {BaseType::Float, 0};
  pv.varying = true;
  for (int i = 0; i < g->npoints(); ++i) pv.data.push_back(g->comp(Global::u, 0)[i]);
  g->primvars.push_back(pv);
  ASSERT_TRUE(run_surface(p, *g, &inst));
  for (int i = 0; i < g->npoints(); ++i) EXPECT_EQ(ci(*g, i, 2), g->comp(Global::u, 0)[i]);
}

TEST(SlanderVM, FaultsAreCountedPerVariable) {
  auto p = load(R"(SLC 1
surface faults
global varying float s
global varying color Ci
local varying float q
local varying float l
temp varying float $m
const uniform float $half 0.5
const uniform float $1 1
.code
.main
sub $m s $half
div q $1 $m
call log_ff l $m
add $m q l
mov Ci $m
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(5, 1);  // s = 0, .25, .5, .75, 1: one zero divisor, two negative logs, one log(0)
  CollectingSink sink;
  ShadingEngine e(nullptr, &sink);
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  ASSERT_TRUE(e.run_surface(*g, grp));
  int div0 = 0, nan = 0;
  for (const auto& f : e.faults()) {
    if (f.symbol == "q") div0 += f.div_zero;
    if (f.symbol == "l") nan += f.nan;
  }
  EXPECT_EQ(div0, 1);
  EXPECT_EQ(nan, 3);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(std::isfinite(ci(*g, i)));
}

TEST(SlanderVM, ArraysAreBoundsChecked) {
  auto p = load(R"(SLC 1
surface arr
global varying float s
global varying color Ci
local varying float[3] a
temp varying float $x
temp varying float $y
const uniform float $1 1
const uniform float $7 7
.code
.main
arrset a $1 s
arrget $x a $1
arrget $y a $7
triple Ci $x $y $x
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(4, 1);
  CollectingSink sink;
  ShadingEngine e(nullptr, &sink);
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  ASSERT_TRUE(e.run_surface(*g, grp));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ci(*g, i), g->comp(Global::s, 0)[i]);
  int domain = 0;
  for (const auto& f : e.faults()) domain += f.domain;
  EXPECT_EQ(domain, 4);
  EXPECT_NE(sink.text().find("out of range"), std::string::npos) << sink.text();
}

TEST(SlanderVM, InstructionBudgetStopsRunawayLoop) {
  auto p = load(R"(SLC 1
surface forever
local varying float x
temp uniform float $c
const uniform float $1 1
.code
.main
loop $c 2 3 3
mov $c $1
add x x $1
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(2, 2);
  CollectingSink sink;
  ShadingEngine e(nullptr, &sink);
  e.set_instruction_budget(1000);
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  EXPECT_FALSE(e.run_surface(*g, grp));
  EXPECT_NE(sink.text().find("instruction budget of 1000 exceeded"), std::string::npos) << sink.text();
}

TEST(SlanderVM, SpaceConstructorsUseRendererServices) {
  struct Services : RendererServices {
    bool space_to_current(std::string_view space, Imath::M44f& m) override {
      if (space != "world") return false;
      m.makeIdentity();
      m.setTranslation(Imath::V3f(10, 20, 30));
      return true;
    }
  } services;
  auto p = load(R"(SLC 1
surface sp
global varying color Ci
temp uniform point $p
temp uniform vector $v
temp uniform point $q
const uniform float $0 0
const uniform float $1 1
.code
.main
triple $p $0 $0 $1
fromspace $q "world" $p
triple $v $0 $0 $1
fromspace $v "world" $v
add $q $q $v
mov Ci $q
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(2, 2);
  ShadingEngine e(&services);
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  ASSERT_TRUE(e.run_surface(*g, grp));
  EXPECT_EQ(ci(*g, 0, 0), 10.0f);
  EXPECT_EQ(ci(*g, 0, 1), 20.0f);
  EXPECT_EQ(ci(*g, 0, 2), 32.0f);  // point translated, vector not
}

TEST(SlanderVM, EmptyInfiniteLoopMeetsTheBudget) {
  auto p = load(R"(SLC 1
surface spin
const uniform float $1 1
.code
.main
loop $1 1 1 1
)");
  ASSERT_TRUE(p);
  auto g = plane_grid(2, 2);
  CollectingSink sink;
  ShadingEngine e(nullptr, &sink);
  e.set_instruction_budget(5000);
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  EXPECT_FALSE(e.run_surface(*g, grp));
  EXPECT_NE(sink.text().find("instruction budget of 5000 exceeded"), std::string::npos) << sink.text();
}

TEST(SlanderVM, OneEngineShadesGridsOfGrowingSize) {
  auto p = load(doc_example());
  ASSERT_TRUE(p);
  ShadingEngine e;
  ShaderInstance inst(p);
  ShaderGroup grp;
  grp.surface = &inst;
  for (int side : {2, 9, 33, 4, 64}) {
    auto g = plane_grid(side, side);
    ASSERT_TRUE(e.run_surface(*g, grp)) << side;
    EXPECT_TRUE(std::isfinite(ci(*g, g->npoints() - 1)));
  }
}
