// The debug adapter driven by a scripted client: framed JSON in, framed JSON out, over the real
// engine on data/dbg_scope.sl (a shader on the preview sphere).
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "viewer/dap_server.h"
#include "viewer/scene_engine.h"

using namespace buffy::viewer;
using nlohmann::json;

namespace {

const std::string kData = std::string(VIEWER_TEST_DATA);

std::string frame(const json& j) {
  const std::string text = j.dump();
  return "Content-Length: " + std::to_string(text.size()) + "\r\n\r\n" + text;
}

std::vector<json> unframe(const std::string& text) {
  std::vector<json> out;
  std::size_t pos = 0;
  while ((pos = text.find("Content-Length: ", pos)) != std::string::npos) {
    const std::size_t n = std::strtoull(text.c_str() + pos + 16, nullptr, 10);
    const std::size_t body = text.find("\r\n\r\n", pos) + 4;
    out.push_back(json::parse(text.substr(body, n)));
    pos = body + n;
  }
  return out;
}

struct Client {
  DapServer server{[](MessageSink sink) { return make_scene_engine(std::move(sink)); }};
  int seq = 1;
  // Sends one request through the framing layer; returns every message sent back.
  std::vector<json> send(const std::string& command, json args = json::object()) {
    std::istringstream in(frame({{"seq", seq++}, {"type", "request"}, {"command", command}, {"arguments", args}}));
    std::ostringstream out;
    run_dap(in, out, server);
    return unframe(out.str());
  }
  static const json* find(const std::vector<json>& msgs, const std::string& type, const std::string& name) {
    for (const json& m : msgs)
      if (m["type"] == type && m.value(type == "event" ? "event" : "command", "") == name) return &m;
    return nullptr;
  }
};

double first_number(const std::string& s) { return std::strtod(s.c_str() + (s[0] == '(' ? 1 : 0), nullptr); }

}  // namespace

TEST(ViewerDap, ScriptedSessionOverTheRealEngine) {
  Client c;
  auto init = c.send("initialize", {{"linesStartAt1", true}, {"adapterID", "buffy"}});
  ASSERT_TRUE(Client::find(init, "response", "initialize"));
  EXPECT_TRUE((*Client::find(init, "response", "initialize"))["body"]["supportsStepBack"]);
  EXPECT_TRUE(Client::find(init, "event", "initialized"));
  // The initialized event comes after the response.
  EXPECT_EQ(init[0]["type"], "response");

  auto launch = c.send("launch", {{"shader", kData + "/dbg_scope.sl"}});
  ASSERT_TRUE((*Client::find(launch, "response", "launch"))["success"]) << launch.back().dump();

  auto bps = c.send("setBreakpoints", {{"source", {{"path", kData + "/dbg_scope.sl"}}},
                                       {"breakpoints", {{{"line", 5}}, {{"line", 16}, {"condition", "r > 0.5"}}}}});
  const json& bpr = *Client::find(bps, "response", "setBreakpoints");
  ASSERT_EQ(bpr["body"]["breakpoints"].size(), 2u);
  EXPECT_TRUE(bpr["body"]["breakpoints"][0]["verified"]);

  auto done = c.send("configurationDone");
  const json* stopped = Client::find(done, "event", "stopped");
  ASSERT_TRUE(stopped) << done.back().dump();
  EXPECT_EQ((*stopped)["body"]["reason"], "breakpoint");
  const int thread = (*stopped)["body"]["threadId"];

  auto threads = c.send("threads");
  EXPECT_GE((*Client::find(threads, "response", "threads"))["body"]["threads"].size(), 1u);

  auto st = c.send("stackTrace", {{"threadId", thread}});
  const json& frames = (*Client::find(st, "response", "stackTrace"))["body"]["stackFrames"];
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0]["name"], "scale");
  EXPECT_EQ(frames[0]["line"], 5);
  EXPECT_EQ(frames[1]["name"], "dbg_scope");
  EXPECT_EQ(frames[1]["line"], 11);

  auto scopes = c.send("scopes", {{"frameId", 0}});
  const json& sc = (*Client::find(scopes, "response", "scopes"))["body"]["scopes"];
  ASSERT_EQ(sc.size(), 3u);
  EXPECT_EQ(sc[0]["name"], "Locals");
  auto vars = c.send("variables", {{"variablesReference", sc[0]["variablesReference"]}});
  const json& locals = (*Client::find(vars, "response", "variables"))["body"]["variables"];
  std::map<std::string, json> by_name;
  for (const json& v : locals) by_name[v["name"]] = v;
  ASSERT_TRUE(by_name.count("x") && by_name.count("k") && by_name.count("y")) << locals.dump();
  EXPECT_FALSE(by_name.count("r"));
  EXPECT_EQ(by_name["k"]["value"], "3");
  // y = x k at the focus point; the statistics are the children.
  const double x = first_number(by_name["x"]["value"]), y = first_number(by_name["y"]["value"]);
  EXPECT_NEAR(y, 3 * x, 1e-4);
  ASSERT_GT(by_name["y"]["variablesReference"].get<int>(), 0);
  auto stats = c.send("variables", {{"variablesReference", by_name["y"]["variablesReference"]}});
  const json& rows = (*Client::find(stats, "response", "variables"))["body"]["variables"];
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0]["name"], "min");

  // evaluate: any SL expression, in the scope of the frame.
  auto ev = c.send("evaluate", {{"expression", "x * k + 1"}, {"frameId", 0}, {"context", "watch"}});
  const json& evr = *Client::find(ev, "response", "evaluate");
  ASSERT_TRUE(evr["success"]) << evr.dump();
  EXPECT_NEAR(first_number(evr["body"]["result"]), 3 * x + 1, 1e-4);
  auto bad = c.send("evaluate", {{"expression", "x +* 1"}, {"frameId", 0}});
  EXPECT_FALSE((*Client::find(bad, "response", "evaluate"))["success"]);
  // "alias EXPR": the aliasing analysis' statistics (the preview renders at 3 x 3 samples).
  auto alias = c.send("evaluate", {{"expression", "alias x"}, {"frameId", 0}});
  const json& ar = *Client::find(alias, "response", "evaluate");
  ASSERT_TRUE(ar["success"]) << ar.dump();
  EXPECT_NE(ar["body"]["result"].get<std::string>().find("of the object"), std::string::npos) << ar.dump();
  EXPECT_NE(ar["body"]["result"].get<std::string>().find("PixelSamples 3 x 3"), std::string::npos) << ar.dump();
  auto no_alias = c.send("evaluate", {{"expression", "alias nosuch"}, {"frameId", 0}});
  EXPECT_FALSE((*Client::find(no_alias, "response", "evaluate"))["success"]);

  // Step out of scale, then back (time travel) and forward again.
  auto out = c.send("stepOut", {{"threadId", thread}});
  ASSERT_TRUE(Client::find(out, "event", "stopped"));
  auto st2 = c.send("stackTrace", {{"threadId", thread}});
  EXPECT_EQ((*Client::find(st2, "response", "stackTrace"))["body"]["stackFrames"].size(), 1u);
  auto back = c.send("stepBack", {{"threadId", thread}});
  ASSERT_TRUE(Client::find(back, "event", "stopped"));
  auto st3 = c.send("stackTrace", {{"threadId", thread}});
  const json& f3 = (*Client::find(st3, "response", "stackTrace"))["body"]["stackFrames"];
  ASSERT_EQ(f3.size(), 2u);
  EXPECT_EQ(f3[0]["line"], 5);
  auto next = c.send("next", {{"threadId", thread}});  // replays the recorded stop forward
  ASSERT_TRUE(Client::find(next, "event", "stopped"));
  // Continue to the end: terminated.
  auto cont = c.send("continue", {{"threadId", thread}});
  ASSERT_TRUE(Client::find(cont, "response", "continue"));
  for (int i = 0; i < 4 && !Client::find(cont, "event", "terminated"); ++i) cont = c.send("continue", {{"threadId", thread}});
  EXPECT_TRUE(Client::find(cont, "event", "terminated"));
  auto bye = c.send("disconnect");
  EXPECT_TRUE((*Client::find(bye, "response", "disconnect"))["success"]);
  EXPECT_TRUE(c.server.done());
}

TEST(ViewerDap, BadInputIsAnsweredNotFatal) {
  Client c;
  std::istringstream in("Content-Length: 5\r\n\r\n{oops" + frame({{"seq", 1}, {"type", "request"}, {"command", "threads"}}));
  std::ostringstream out;
  run_dap(in, out, c.server);
  const auto msgs = unframe(out.str());
  ASSERT_EQ(msgs.size(), 2u);
  EXPECT_EQ(msgs[0]["event"], "output");
  EXPECT_FALSE(msgs[1]["success"]);  // threads before launch
  auto launch = c.send("launch", {{"scene", kData + "/missing.rib"}, {"object", "x"}});
  EXPECT_FALSE((*Client::find(launch, "response", "launch"))["success"]);
}

// The engine's messages reach the client as output events: here the debug run's run-time
// warning (an index past the end of an array), with the line it comes from. Before, `buffy
// dap` gave its scene engine no sink and they were lost.
TEST(ViewerDap, TheEnginesWarningsAreOutputEvents) {
  Client c;
  c.send("initialize", {{"linesStartAt1", true}, {"adapterID", "buffy"}});
  auto launch = c.send("launch", {{"shader", kData + "/dbg_index.sl"}});
  ASSERT_TRUE((*Client::find(launch, "response", "launch"))["success"]) << launch.back().dump();
  auto done = c.send("configurationDone");
  std::string output;
  for (const auto* msgs : {&launch, &done})
    for (const json& m : *msgs)
      if (m["type"] == "event" && m["event"] == "output") output += m["body"]["output"].get<std::string>();
  EXPECT_NE(output.find("dbg_index.sl:6:"), std::string::npos) << output;
  EXPECT_NE(output.find("index 5 out of range [0,2] for 'a'"), std::string::npos) << output;
}

// A breakpoint in a header that the object's surface and light include (data/dbg_shared.h) is a
// source of the object's shaders: verified, and its condition on the light's parameter stops in
// the light's call of the header's function.
TEST(ViewerDap, BreakpointInAnIncludedHeader) {
  Client c;
  c.send("initialize", {{"linesStartAt1", true}, {"adapterID", "buffy"}});
  auto launch = c.send("launch", {{"scene", kData + "/dbg_shared.rib"}, {"object", "ball"}});
  ASSERT_TRUE((*Client::find(launch, "response", "launch"))["success"]) << launch.back().dump();
  auto bps = c.send("setBreakpoints", {{"source", {{"path", kData + "/dbg_shared.h"}}},
                                       {"breakpoints", {{{"line", 4}, {"condition", "intensity > 1 && d > 0"}}}}});
  const json& bpr = *Client::find(bps, "response", "setBreakpoints");
  ASSERT_EQ(bpr["body"]["breakpoints"].size(), 1u);
  EXPECT_TRUE(bpr["body"]["breakpoints"][0]["verified"]) << bpr.dump();
  auto elsewhere = c.send("setBreakpoints", {{"source", {{"path", kData + "/dbg_index.sl"}}},
                                             {"breakpoints", {{{"line", 4}}}}});
  EXPECT_FALSE((*Client::find(elsewhere, "response", "setBreakpoints"))["body"]["breakpoints"][0]["verified"]);

  auto done = c.send("configurationDone");
  const json* stopped = Client::find(done, "event", "stopped");
  ASSERT_TRUE(stopped) << done.back().dump();
  EXPECT_EQ((*stopped)["body"]["reason"], "breakpoint");
  auto st = c.send("stackTrace", {{"threadId", (*stopped)["body"]["threadId"]}});
  const json& frames = (*Client::find(st, "response", "stackTrace"))["body"]["stackFrames"];
  ASSERT_GE(frames.size(), 2u);
  EXPECT_EQ(frames[0]["source"]["name"], "dbg_shared.h");
  EXPECT_EQ(frames[0]["line"], 4);
  EXPECT_EQ(frames[0]["source"]["origin"], "dbg_shared_light light 'key'");
}
