// The headless debug session over the real engine (dice + slander + giles): a shader on the
// preview sphere, picked, stepped and read. Values are checked against scalar references
// computed here from the globals read at the same stop.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "viewer/debug_session.h"
#include "viewer/scene_engine.h"

using namespace buffy::viewer;

namespace {

const std::string kData = std::string(VIEWER_TEST_DATA);

struct Scene {
  std::vector<std::string> messages;
  // The engine's messages (the render's, the debug run's) and the session's, in one log.
  DebugSession session{make_scene_engine([this](const std::string& m) { messages.push_back(m); }),
                       [this](const std::string& m) { messages.push_back(m); }};
  explicit Scene(const std::string& shader) {
    EXPECT_TRUE(session.open(kData + "/" + shader)) << log();
    session.wait_render();
    EXPECT_TRUE(session.pick(240, 180)) << log();  // the middle of the preview sphere
  }
  std::string log() const {
    std::string s;
    for (const auto& m : messages) s += m + "\n";
    return s;
  }
  std::vector<GridValues> read(const std::string& name, int frame = 0) {
    std::vector<GridValues> grids;
    std::string error;
    EXPECT_TRUE(session.read_in_frame(name, grids, error, frame)) << name << ": " << error;
    return grids;
  }
  bool visible(const std::string& name, int frame = 0) {
    for (const VariableInfo& v : session.variables_in_frame(frame))
      if (v.name == name) return true;
    return false;
  }
};

// Every active point of every grid: f(point values of a, b) == got.
template <class F>
int compare(const std::vector<GridValues>& got, const std::vector<GridValues>& a, const std::vector<GridValues>& b,
            F reference) {
  int checked = 0;
  EXPECT_EQ(got.size(), a.size());
  for (std::size_t g = 0; g < got.size() && g < a.size() && g < b.size(); ++g)
    for (int i = 0; i < got[g].npoints(); ++i) {
      if (!got[g].is_active(i)) continue;
      const int pa = a[g].npoints() == 1 ? 0 : i, pb = b[g].npoints() == 1 ? 0 : i;
      EXPECT_NEAR(got[g].value(i, 0), reference(a[g].value(pa, 0), b[g].value(pb, 0)), 1e-5f) << "grid " << g << " point " << i;
      ++checked;
    }
  return checked;
}

}  // namespace

TEST(ViewerScene, WatchEvaluatesAnyExpressionAtEveryStop) {
  Scene sc("dbg_watch.sl");
  sc.session.set_breakpoint(6);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  EXPECT_EQ(sc.session.location().line, 6);
  Inspector& w = sc.session.add_watch("a * b + Kd");
  ASSERT_TRUE(w.error.empty()) << w.error;
  ASSERT_TRUE(w.watch);
  const auto a = sc.read("a"), b = sc.read("b");
  EXPECT_GT(compare(w.grids, a, b, [](float x, float y) { return x * y + 0.5f; }), 100);
  // A triple-valued watch, and its statistics like an inspector's.
  Inspector& c = sc.session.add_watch("color(s, t, 1) * 2");
  ASSERT_TRUE(c.error.empty()) << c.error;
  ASSERT_FALSE(c.grids.empty());
  EXPECT_EQ(c.grids[0].channels, 3);
  EXPECT_NEAR(c.stats.max, 2.0, 1e-6);
  // Re-evaluated at the next stop: b does not exist yet at line 4, a is 0 there.
  sc.session.set_breakpoint(4);
  ASSERT_TRUE(sc.session.run());
  EXPECT_EQ(sc.session.location().line, 4);
  const Inspector* again = nullptr;
  for (const Inspector& in : sc.session.inspectors())
    if (in.watch && in.var == "a * b + Kd") again = &in;
  ASSERT_NE(again, nullptr);
  EXPECT_NEAR(again->stats.min, 0.5, 1e-6);
  EXPECT_NEAR(again->stats.max, 0.5, 1e-6);
  // A bad expression is that watch's error, with giles' diagnostic; the session goes on.
  Inspector& bad = sc.session.add_watch("a +* 2");
  EXPECT_NE(bad.error.find("error"), std::string::npos) << bad.error;
  const auto state = nlohmann::json::parse(sc.session.state_json());
  ASSERT_EQ(state["watches"].size(), 3u);
  EXPECT_EQ(state["watches"][0]["expr"], "a * b + Kd");
  EXPECT_TRUE(state["watches"][2].contains("error"));
}

TEST(ViewerScene, BreakpointOnTheFirstLineStopsOnceThenContinueGoesOn) {
  Scene sc("dbg_watch.sl");
  sc.session.set_breakpoint(4);  // the shader's first line
  sc.session.set_breakpoint(7);
  ASSERT_TRUE(sc.session.run()) << sc.log();
  EXPECT_EQ(sc.session.location().line, 4);
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Breakpoint);
  ASSERT_TRUE(sc.session.continue_()) << sc.log();
  EXPECT_EQ(sc.session.location().line, 7);
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Breakpoint);
  // a was computed on the way: 2 s.
  EXPECT_GT(compare(sc.read("a"), sc.read("s"), sc.read("s"), [](float s, float) { return 2 * s; }), 100);
  ASSERT_TRUE(sc.session.continue_());
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished);
}

// The VM's run-time warnings during a debug run (here an index past the end of an array) reach
// the session's messages, with the line they come from; before, the scene engine collected
// them and never passed them on. The run covers every grid of the sphere, and each grid's VM
// warns once: the warning is passed on once, not once per grid.
TEST(ViewerScene, RunTimeWarningsOfTheDebugRunReachTheSessionMessages) {
  Scene sc("dbg_index.sl");
  sc.messages.clear();  // the render's own
  ASSERT_TRUE(sc.session.run()) << sc.log();
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished);
  EXPECT_GT(sc.session.grid_count(), 1);
  const std::string log = sc.log();
  EXPECT_NE(log.find("dbg_index.sl:6:"), std::string::npos) << log;
  const std::string warning = "index 5 out of range [0,2] for 'a'";
  std::size_t count = 0;
  for (auto at = log.find(warning); at != std::string::npos; at = log.find(warning, at + 1)) ++count;
  EXPECT_EQ(count, 1u) << log.substr(0, 2000);
}

TEST(ViewerScene, FormalsAndLocalsHaveTheirOwnNamesAndScopes) {
  Scene sc("dbg_scope.sl");
  sc.session.set_breakpoint(5);  // return y; inside scale(t, 3)
  ASSERT_TRUE(sc.session.run()) << sc.log();
  ASSERT_EQ(sc.session.location().line, 5);
  ASSERT_EQ(sc.session.call_stack().size(), 2u);
  // Inside scale: x is the formal (bound to t), k = 3, y = x k; the shader's x is not visible.
  EXPECT_TRUE(sc.visible("x"));
  EXPECT_TRUE(sc.visible("k"));
  EXPECT_TRUE(sc.visible("y"));
  EXPECT_FALSE(sc.visible("r"));
  const auto t = sc.read("t"), s = sc.read("s");
  EXPECT_GT(compare(sc.read("x"), t, t, [](float v, float) { return v; }), 100);
  EXPECT_GT(compare(sc.read("y"), t, t, [](float v, float) { return 3 * v; }), 100);
  // The caller's frame sees its own x (= s) at the call site.
  EXPECT_TRUE(sc.visible("x", 1));
  EXPECT_FALSE(sc.visible("y", 1));
  EXPECT_GT(compare(sc.read("x", 1), s, s, [](float v, float) { return v; }), 100);
  // A watch uses the names in scope: x * k is t * 3 here.
  Inspector& w = sc.session.add_watch("x * k");
  ASSERT_TRUE(w.error.empty()) << w.error;
  EXPECT_GT(compare(w.grids, t, t, [](float v, float) { return 3 * v; }), 100);

  // In the block: inner is visible; after it, it is not.
  ASSERT_TRUE(sc.session.run_to_line(14));
  EXPECT_TRUE(sc.visible("inner"));
  EXPECT_FALSE(sc.visible("y"));
  ASSERT_TRUE(sc.session.run_to_line(16));
  EXPECT_FALSE(sc.visible("inner"));
  EXPECT_TRUE(sc.visible("r"));
  EXPECT_GT(compare(sc.read("x"), s, s, [](float v, float) { return v; }), 100);
}

TEST(ViewerScene, RunToNanStopsAtTheInstructionsThatProduceThem) {
  Scene sc("dbg_nan.sl");
  ASSERT_TRUE(sc.session.run_to_fault()) << sc.log();
  ASSERT_EQ(sc.session.stop_reason(), StopReason::Fault);
  ASSERT_TRUE(sc.session.fault());
  const FaultInfo first = *sc.session.fault();
  // d * big * big overflows to ±Inf wherever d = s - 0.5 is not 0 (line 9), and no earlier line
  // produced any.
  EXPECT_EQ(first.line, 9);
  EXPECT_FALSE(first.nan);
  EXPECT_GE(first.raster.size(), first.points.size() * 2);
  ASSERT_FALSE(first.operands.empty());
  const auto s = sc.read("s");
  ASSERT_GT(int(s.size()), first.grid);
  int expected = 0;
  for (int i = 0; i < s[first.grid].npoints(); ++i)
    if (s[first.grid].value(i, 0) - 0.5f != 0.0f) ++expected;
  EXPECT_EQ(int(first.points.size()), expected);
  for (int p : first.points) EXPECT_NE(s[first.grid].value(p, 0) - 0.5f, 0.0f);
  // Next: Inf - Inf is NaN (line 10); copying it into Ci (line 11) is not a new one.
  ASSERT_TRUE(sc.session.run_to_fault()) << sc.log();
  ASSERT_EQ(sc.session.stop_reason(), StopReason::Fault);
  EXPECT_EQ(sc.session.fault()->line, 10);
  EXPECT_TRUE(sc.session.fault()->nan);
  EXPECT_EQ(sc.session.fault()->points.size(), first.points.size());
  // The inspector counts them per point.
  Inspector& z = sc.session.add_inspector("z");
  EXPECT_GT(z.stats.nan_count, 0u);
  // The uninitialised read of w at line 8 (points with t <= 0.5), over every grid.
  const auto t = sc.read("t");
  int unassigned = 0;
  for (const GridValues& g : t)
    for (int i = 0; i < g.npoints(); ++i) unassigned += g.value(i, 0) <= 0.5f;
  ASSERT_EQ(sc.session.uninitialised_reads().size(), 1u);
  EXPECT_EQ(sc.session.uninitialised_reads()[0].line, 8);
  EXPECT_EQ(sc.session.uninitialised_reads()[0].variable, "w");
  EXPECT_EQ(sc.session.uninitialised_reads()[0].points, unassigned);
  const auto state = nlohmann::json::parse(sc.session.state_json());
  EXPECT_EQ(state["status"], "nan");
  EXPECT_EQ(state["fault"]["line"], 10);
  EXPECT_EQ(state["uninitialised"][0]["variable"], "w");
  // On to the end: no further fault, the stop is "finished".
  ASSERT_TRUE(sc.session.run_to_fault());
  EXPECT_EQ(sc.session.stop_reason(), StopReason::Finished);
  EXPECT_FALSE(sc.session.fault());
}

TEST(ViewerScene, TimeTravelShowsRecordedStopsAndStepsReplayThem) {
  Scene sc("dbg_loop.sl");
  sc.session.set_breakpoint(7);  // acc += s * (i + 1), reached 4 times
  sc.session.add_inspector("acc");
  sc.session.add_watch("acc - s");
  ASSERT_TRUE(sc.session.run()) << sc.log();
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(sc.session.continue_());
  // Stops: the start, then the 4 hits of line 7. At hit h, acc = s * (1 + ... + (h - 1)).
  const History& h = sc.session.history();
  ASSERT_EQ(h.size(), 5u);
  EXPECT_TRUE(h.live());
  EXPECT_GT(h.bytes(), 0u);
  auto acc_at = [&]() { return sc.session.find_inspector("acc")->stats.max; };
  const auto s = sc.read("s");
  double smax = 0;
  for (const GridValues& g : s)
    for (int i = 0; i < g.npoints(); ++i) smax = std::max<double>(smax, g.value(i, 0));
  EXPECT_NEAR(acc_at(), 6 * smax, 1e-4);
  ASSERT_TRUE(sc.session.history_back());
  EXPECT_FALSE(h.live());
  EXPECT_EQ(sc.session.location().line, 7);
  EXPECT_NEAR(acc_at(), 3 * smax, 1e-4);
  ASSERT_TRUE(sc.session.history_back());
  EXPECT_NEAR(acc_at(), 1 * smax, 1e-4);
  // The watch follows too: acc - s = 0 at hit 2 (and 5 s at the newest stop).
  for (const Inspector& in : sc.session.inspectors())
    if (in.watch) {
      EXPECT_NEAR(in.stats.min, 0.0, 1e-6);
      EXPECT_NEAR(in.stats.max, 0.0, 1e-6);
    }
  const auto state = nlohmann::json::parse(sc.session.state_json());
  EXPECT_EQ(state["history"]["stops"], 5);
  EXPECT_EQ(state["history"]["live"], false);
  EXPECT_EQ(state["history"]["stop"], 3);
  // A step in the past replays forward; continue returns to the newest stop.
  ASSERT_TRUE(sc.session.step_over());
  EXPECT_NEAR(acc_at(), 3 * smax, 1e-4);
  ASSERT_TRUE(sc.session.continue_());
  EXPECT_TRUE(h.live());
  EXPECT_NEAR(acc_at(), 6 * smax, 1e-4);
  // Bounded memory: a small limit drops the oldest stops, never the newest.
  sc.session.set_history_limit(h.at(h.size() - 1).bytes() * 2);
  EXPECT_LE(h.size(), 2u);
  EXPECT_GT(h.dropped(), 0);
  EXPECT_TRUE(h.live());
}

TEST(ViewerScene, FilmstripCollectsAVariableAtEveryHitOfALine) {
  Scene sc("dbg_loop.sl");
  sc.session.set_breakpoint(9);
  ASSERT_TRUE(sc.session.run());
  ASSERT_TRUE(sc.session.make_filmstrip("acc", 7)) << sc.log();
  const auto& strip = sc.session.filmstrip();
  ASSERT_TRUE(strip);
  ASSERT_EQ(strip->frames.size(), 4u);
  // Frame h (1-based) holds acc = s * h (h - 1) / 2 at every point: checked against s.
  const auto s = sc.read("s");
  for (std::size_t f = 0; f < strip->frames.size(); ++f) {
    const double k = double(f) * double(f + 1) / 2.0;
    EXPECT_GT(compare(strip->frames[f].grids, s, s, [&](float v, float) { return float(v * k); }), 100) << "frame " << f;
  }
  // The session went back to where it stood, breakpoints kept.
  EXPECT_EQ(sc.session.location().line, 9);
  ASSERT_EQ(sc.session.breakpoints().size(), 1u);
  EXPECT_EQ(sc.session.breakpoints()[0].line, 9);
  // As one image: 4 grids side by side, 2 pixels apart.
  std::vector<const GridValues*> frames;
  for (const FilmFrame& f : strip->frames) frames.push_back(&f.grids[0]);
  const RgbaImage img = strip_image(frames, strip->range);
  EXPECT_EQ(img.width, 4 * frames[0]->nu + 3 * 2);
  EXPECT_EQ(img.height, frames[0]->nv);
  EXPECT_FALSE(sc.session.make_filmstrip("acc", 3));  // a line with no code is never reached
}
