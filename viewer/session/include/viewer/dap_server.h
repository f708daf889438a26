// `buffy dap`: a Debug Adapter Protocol server (VS Code or any DAP client) over the same
// DebugSession as the viewer and its scripts. Messages are `Content-Length: N\r\n\r\n` + JSON
// (nlohmann-json). One DAP thread per grid of the debugged object; the stack is the inlined SL
// call stack; scopes are Locals / Parameters / Globals of a frame; a variable's value is the
// value at the focus point (the grid point nearest the launch pixel, else the first active one)
// with a child per statistic (min, max, mean, stddev, NaN, Inf, active points); `evaluate` takes
// any SL expression (a watch); stepBack / reverseContinue walk the session's recorded stops.
//
// Launch arguments: "scene" (a RIB path) with "object" (its identifier name) or "pixel" [x, y],
// or "shader" (an .sl on the preview sphere), or "image" (an image shader, as `buffy imgshade`
// runs it: image_engine.h) with "inputs" ["[NAME=]FILE", ...], "params" {NAME: value}, "res"
// [w, h], "tile" N and "pixel" [x, y] (the focus; default the centre); "stopOnEntry" (bool).
// Source paths are compared by file name with the shader's source.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <mutex>
#include <string>
#include <vector>

#include "viewer/debug_session.h"

namespace buffy::viewer {

class DapServer {
 public:
  // Makes the session's engine at launch (make_scene_engine in `buffy dap`), given the sink
  // for its messages (the render's warnings, the debug run's): they reach the client as
  // "output" events. The engine may report from its render thread.
  using EngineFactory = std::function<std::unique_ptr<SessionEngine>(MessageSink)>;
  explicit DapServer(EngineFactory make_engine);
  ~DapServer();
  // Handles one message; returns the messages to send (responses and events), in order.
  std::vector<nlohmann::json> handle(const nlohmann::json& message);
  bool done() const { return done_; }

 private:
  nlohmann::json response(const nlohmann::json& request, bool success, nlohmann::json body = nlohmann::json::object(),
                          const std::string& message = {});
  nlohmann::json event(const std::string& name, nlohmann::json body = nlohmann::json::object());
  bool launch(const nlohmann::json& args, std::string& error);
  void after_move(bool ok, const char* reason, std::vector<nlohmann::json>& out);
  nlohmann::json variables(int reference);
  std::string value_text(const std::vector<GridValues>& grids) const;
  void choose_focus(int x, int y);

  EngineFactory make_engine_;
  std::unique_ptr<DebugSession> session_;
  std::mutex output_mutex_;  // guards pending_output_ (the engine's render thread reports too)
  std::vector<std::string> pending_output_;
  int seq_ = 1;
  bool lines_from_1_ = true;
  bool stop_on_entry_ = false;
  bool configured_ = false;
  bool launched_ = false;
  bool terminated_ = false;
  bool done_ = false;
  int focus_grid_ = 0, focus_point_ = -1;
};

// Reads framed messages from `in` until disconnect or end of input, writing framed replies to
// `out`. Returns 0 (a malformed message is answered with an output event, never a crash).
int run_dap(std::istream& in, std::ostream& out, DapServer& server);

}  // namespace buffy::viewer
