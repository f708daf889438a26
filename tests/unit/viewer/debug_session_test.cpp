// The session's bookkeeping, driven through a small scripted engine (a test double standing in
// for dice + slander): a 2×1 image whose pixel 1 is object 5, a shader of lines 1..4.
#include "viewer/debug_session.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace buffy::viewer;

namespace {

class FakeEngine : public SessionEngine {
 public:
  int line = 1;
  int last_line = 4;
  std::vector<int> seen_breakpoints;
  bool open(const std::string& path, std::string& error) override {
    if (path == "missing.rib") {
      error = "missing.rib: cannot open";
      return false;
    }
    return true;
  }
  void start_render() override {}
  void wait_render() override {}
  void snapshot(RenderFrame& f) override {
    f.width = 2;
    f.height = 1;
    f.rgba.assign(8, 0.5f);
    f.ids = {0, 5};
    f.done = true;
    f.version = 1;
  }
  std::optional<ObjectInfo> object(std::uint32_t id) override {
    if (id != 5) return std::nullopt;
    return ObjectInfo{5, "ball", {{"surface", "plastic", "plastic.sl", {"plastic.sl"}}}};
  }
  bool begin_debug(std::uint32_t, const std::string& source, std::vector<CompileError>& errors,
                   std::string&) override {
    if (source.find("oops") != std::string::npos) {
      errors.push_back({2, 3, "plastic.sl:2:3: error: oops"});
      return false;
    }
    line = 1;
    return true;
  }
  std::string shader_name() override { return "plastic"; }
  std::string source_path() override { return "plastic.sl"; }
  std::string source_text() override { return "surface plastic() {\n  Ci = 1;\n}\n"; }
  int grid_count() override { return 1; }
  StopReason step(Step kind, int target, const std::vector<Breakpoint>& bps, std::string&) override {
    seen_breakpoints.clear();
    for (const auto& b : bps) seen_breakpoints.push_back(b.line);
    if (kind == Step::RunToLine) {
      line = target;
      return StopReason::Step;
    }
    if (kind == Step::Continue) {
      for (const auto& b : bps)
        if (b.line > line) {
          line = b.line;
          return StopReason::Breakpoint;
        }
      line = last_line;
      return StopReason::Finished;
    }
    if (++line >= last_line) return StopReason::Finished;
    return StopReason::Step;
  }
  SourceLocation location() override { return {"plastic.sl", line}; }
  std::vector<std::string> call_stack() override { return {"plastic"}; }
  std::vector<VariableInfo> variables() override { return {{"x", "float", true, "local", "x"}}; }
  bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error) override {
    if (name != "x") {
      error = "unknown variable " + name;
      return false;
    }
    GridValues g;
    g.nu = 2;
    g.nv = 1;
    g.data = {float(line), float(line) + 2.0f};
    grids.push_back(g);
    return true;
  }
};

struct Fixture {
  std::vector<std::string> messages;
  FakeEngine* engine = new FakeEngine;
  DebugSession session{std::unique_ptr<SessionEngine>(engine),
                       [this](const std::string& m) { messages.push_back(m); }};
};

}  // namespace

TEST(Viewer, SessionOpenFailureIsReported) {
  Fixture f;
  EXPECT_FALSE(f.session.open("missing.rib"));
  ASSERT_EQ(f.messages.size(), 1u);
  EXPECT_EQ(f.messages[0], "missing.rib: cannot open");
}

TEST(Viewer, SessionPickSelectsTheObjectThatWonThePixel) {
  Fixture f;
  ASSERT_TRUE(f.session.open("scene.rib"));
  f.session.wait_render();
  EXPECT_FALSE(f.session.pick(0, 0));  // background
  EXPECT_FALSE(f.session.pick(9, 0));  // outside
  EXPECT_EQ(f.messages.size(), 2u);
  ASSERT_TRUE(f.session.pick(1, 0));
  ASSERT_TRUE(f.session.selected());
  EXPECT_EQ(f.session.selected()->name, "ball");
  EXPECT_EQ(f.session.shader_name(), "plastic");
  EXPECT_TRUE(f.session.debugging());
  EXPECT_EQ(f.session.location().line, 1);
}

TEST(Viewer, SessionStepsNeedASelectionAndStopAtTheEnd) {
  Fixture f;
  EXPECT_FALSE(f.session.step_line());
  EXPECT_FALSE(f.messages.empty());
  ASSERT_TRUE(f.session.pick(1, 0));
  EXPECT_TRUE(f.session.step_line());
  EXPECT_EQ(f.session.location().line, 2);
  EXPECT_TRUE(f.session.step_line());
  EXPECT_TRUE(f.session.step_line());
  EXPECT_EQ(f.session.stop_reason(), StopReason::Finished);
  EXPECT_FALSE(f.session.step_line());  // a failed step once finished
}

TEST(Viewer, SessionBreakpointsAndInspectors) {
  Fixture f;
  ASSERT_TRUE(f.session.pick(1, 0));
  f.session.set_breakpoint(3);
  f.session.set_breakpoint(2, "x > 1");
  f.session.toggle_breakpoint(4);
  f.session.toggle_breakpoint(4);
  ASSERT_EQ(f.session.breakpoints().size(), 2u);
  EXPECT_EQ(f.session.breakpoints()[0].line, 2);
  EXPECT_EQ(f.session.breakpoints()[0].condition, "x > 1");
  f.session.add_inspector("x");
  f.session.add_inspector("nope");
  ASSERT_TRUE(f.session.continue_());
  EXPECT_EQ(f.session.stop_reason(), StopReason::Breakpoint);
  EXPECT_EQ(f.session.location().line, 2);
  EXPECT_EQ(f.engine->seen_breakpoints, (std::vector<int>{2, 3}));
  const Inspector& x = f.session.inspectors()[0];
  EXPECT_DOUBLE_EQ(x.stats.min, 2.0);
  EXPECT_DOUBLE_EQ(x.stats.max, 4.0);
  EXPECT_EQ(f.session.inspectors()[1].error, "unknown variable nope");

  const auto state = nlohmann::json::parse(f.session.state_json());
  EXPECT_EQ(state["object"], "ball");
  EXPECT_EQ(state["shader"], "plastic");
  EXPECT_EQ(state["file"], "plastic.sl");
  EXPECT_EQ(state["line"], 2);
  EXPECT_EQ(state["status"], "breakpoint");
  ASSERT_EQ(state["inspectors"].size(), 2u);
  EXPECT_EQ(state["inspectors"][0]["var"], "x");
  EXPECT_DOUBLE_EQ(state["inspectors"][0]["mean"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(state["inspectors"][0]["stddev"].get<double>(), 1.0);
}

TEST(Viewer, SessionRecompileErrorsKeepTheEditAndSuccessReturnsToTheLine) {
  Fixture f;
  ASSERT_TRUE(f.session.pick(1, 0));
  ASSERT_TRUE(f.session.step_line());
  ASSERT_TRUE(f.session.step_line());
  EXPECT_EQ(f.session.location().line, 3);
  EXPECT_FALSE(f.session.recompile("surface plastic() { oops }"));
  ASSERT_EQ(f.session.compile_errors().size(), 1u);
  EXPECT_EQ(f.session.compile_errors()[0].line, 2);
  EXPECT_EQ(f.session.source_text(), "surface plastic() { oops }");
  ASSERT_TRUE(f.session.recompile("surface plastic() { Ci = 1; }"));
  EXPECT_TRUE(f.session.compile_errors().empty());
  EXPECT_EQ(f.session.location().line, 3);  // re-run to where it stood
}
