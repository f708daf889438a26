// The debugger's Execution over the documented example: instruction and line stepping,
// step over/into/out of inlined functions, breakpoints with hit counts and conditions, the
// call stack, masks, values and statistics at a stop, run_until, reset, the budget.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_util.h"

using namespace slander;
using slander::test::load;
using slander::test::plane_grid;

namespace {

std::string doc_example() { return slander::test::bytecode_doc_example(); }

struct Fixture {
  std::shared_ptr<const Program> prog = load(doc_example(), "example.slc");
  std::unique_ptr<ShadingGrid> grid = plane_grid(8, 4);
  ShadingEngine engine;
  ShaderInstance inst{prog};
  Execution ex{engine, *grid, inst};
};

}  // namespace

TEST(SlanderDebug, StepInstructionVisitsPcsInOrder) {
  Fixture f;
  EXPECT_EQ(f.ex.pc(), 1);  // main starts after the init block of Kh
  std::vector<int> pcs;
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(f.ex.step_instruction(), StopReason::Step);
    pcs.push_back(f.ex.pc());
  }
  EXPECT_EQ(pcs, (std::vector<int>{2, 3, 4, 5, 6, 7}));  // return leaves the body: next is fnexit
}

TEST(SlanderDebug, StepLineIntoOverAndOut) {
  Fixture f;
  EXPECT_EQ(f.ex.location().line, 9);
  f.ex.step_line();
  EXPECT_EQ(f.ex.location().line, 10);
  f.ex.step_line();
  EXPECT_EQ(f.ex.location().line, 11);  // the call line
  EXPECT_EQ(f.ex.pc(), 4);
  f.ex.step_line();                     // into the inlined function
  EXPECT_EQ(f.ex.location().line, 4);
  auto stack = f.ex.call_stack();
  ASSERT_EQ(stack.size(), 2u);
  EXPECT_EQ(stack[0].function, "half");
  EXPECT_EQ(stack[0].location.line, 4);
  EXPECT_EQ(stack[1].function, "");
  EXPECT_EQ(stack[1].location.line, 11);  // call site
  f.ex.step_out();
  EXPECT_EQ(f.ex.call_stack().size(), 1u);
  EXPECT_EQ(f.ex.location().line, 11);

  Fixture g;
  g.ex.run_to_line("example.sl", 11);
  EXPECT_EQ(g.ex.pc(), 4);
  g.ex.step_over();  // over the call: the next line at depth 0
  EXPECT_EQ(g.ex.call_stack().size(), 1u);
  EXPECT_EQ(g.ex.location().line, 13);
}

TEST(SlanderDebug, MaskAndValuesInsideVaryingBranch) {
  Fixture f;
  f.ex.run_to_line("example.sl", 4);
  auto m = f.ex.mask();
  ASSERT_EQ(static_cast<int>(m.size()), f.grid->npoints());
  for (int i = 0; i < f.grid->npoints(); ++i) EXPECT_EQ(m[i] != 0, f.grid->comp(Global::s, 0)[i] > 0.5f) << i;
  auto v = f.ex.values("s");
  ASSERT_TRUE(v);
  EXPECT_TRUE(v->varying);
  EXPECT_EQ(v->type.base, BaseType::Float);
  auto kh = f.ex.values("Kh");
  ASSERT_TRUE(kh);
  EXPECT_FALSE(kh->varying);
  EXPECT_EQ(kh->at(0), 1.0f);
  auto st = f.ex.stats("s");
  ASSERT_TRUE(st);
  EXPECT_GT(st->min, 0.5);  // over the active points only
  EXPECT_EQ(st->count, 4 * 4);
  EXPECT_FALSE(f.ex.values("nonexistent"));
}

TEST(SlanderDebug, BreakpointHitCountsAndConditions) {
  Fixture f;
  f.ex.add_breakpoint("example.sl", 16, 2);
  ASSERT_EQ(f.ex.run(), StopReason::Breakpoint);
  EXPECT_EQ(f.ex.location().line, 16);
  EXPECT_EQ(f.ex.values("i")->at(0), 1.0f);  // second iteration
  EXPECT_EQ(f.ex.run(), StopReason::Finished);

  Fixture g;
  auto cond = parse_break_condition("i > 1");
  ASSERT_TRUE(cond);
  g.ex.add_breakpoint("example.sl", 16, 0, cond);
  ASSERT_EQ(g.ex.run(), StopReason::Breakpoint);
  EXPECT_EQ(g.ex.values("i")->at(0), 2.0f);
  EXPECT_EQ(g.ex.run(), StopReason::Finished);

  // every hit: three iterations
  Fixture h;
  h.ex.add_breakpoint("example.sl", 16);
  int hits = 0;
  while (h.ex.run() == StopReason::Breakpoint) ++hits;
  EXPECT_EQ(hits, 3);
  EXPECT_TRUE(h.ex.finished());
  EXPECT_FALSE(parse_break_condition("x >"));
  // Only a variable (with one component) takes the simple path; an expression on the left
  // ("d2 * intensity > 200" once became a "symbol" that never exists, so the breakpoint
  // silently never stopped) is left to the compiled path.
  EXPECT_TRUE(parse_break_condition("Ci[1] <= 1"));
  EXPECT_TRUE(parse_break_condition("P.z > 0"));
  EXPECT_TRUE(parse_break_condition("x@half != 2"));
  EXPECT_FALSE(parse_break_condition("d2 * intensity > 200"));
  EXPECT_FALSE(parse_break_condition("-x > 0"));
  EXPECT_FALSE(parse_break_condition("length(P) < 1"));
  EXPECT_FALSE(parse_break_condition("P.w > 0"));
  EXPECT_FALSE(parse_break_condition("Ci[a] > 0"));
}

TEST(SlanderDebug, ConditionOverAllPoints) {
  Fixture f;
  BreakCondition c;
  c.symbol = "f";
  c.cmp = BreakCondition::Cmp::Gt;
  c.value = 0.0f;
  c.all_points = true;
  f.ex.add_breakpoint("example.sl", 16, 0, c);  // f > 0 at ALL points: only after the if
  ASSERT_EQ(f.ex.run(), StopReason::Breakpoint);
  for (int i = 0; i < f.grid->npoints(); ++i) EXPECT_GT(f.ex.values("f")->at(i), 0.0f);
}

TEST(SlanderDebug, RunUntilResetAndFinishedValues) {
  Fixture f;
  auto r = f.ex.run_until([](const Execution& e) { return e.pc() == 15; });
  EXPECT_EQ(r, StopReason::Predicate);
  EXPECT_EQ(f.ex.pc(), 15);
  std::uint64_t n1 = f.ex.executed();
  EXPECT_GT(n1, 0u);
  f.ex.reset();
  EXPECT_EQ(f.ex.pc(), 1);
  EXPECT_EQ(f.ex.executed(), 1u);  // binding ran the init block of Kh (one instruction)
  EXPECT_EQ(f.ex.run(), StopReason::Finished);
  EXPECT_TRUE(f.ex.finished());
  auto st = f.ex.stats("Ci", 0);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->count, f.grid->npoints());
  EXPECT_EQ(st->nan, 0);
}

TEST(SlanderDebug, BudgetTurnsRunawayIntoError) {
  Fixture f;
  f.ex.set_instruction_budget(10);
  EXPECT_EQ(f.ex.run(), StopReason::Error);
  ASSERT_FALSE(f.ex.errors().empty());
  EXPECT_NE(f.ex.errors()[0].message.find("instruction budget"), std::string::npos);
  EXPECT_TRUE(f.ex.failed());
}
