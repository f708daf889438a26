// The viewer application (`buffy view`): a GLFW window with Dear ImGui panels over a
// DebugSession (render, source, inspectors, object). With a script, the same window is driven
// by script commands, one per frame (see script.h), for GUI tests and batch screenshots.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "viewer/debug_session.h"
#include "viewer/script.h"

namespace buffy::viewer {

// Messages the engine reports from any thread (the render worker's warnings, a debug run's
// run-time warnings); the window's frame loop takes them into its log panel.
class MessageQueue {
 public:
  void push(std::string message) {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(std::move(message));
  }
  std::vector<std::string> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(messages_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<std::string> messages_;
};

struct ViewerOptions {
  int width = 1280;
  int height = 800;
  bool render_on_open = true;       // interactive: start rendering at once
  std::string script_path;          // for messages
  std::vector<ScriptCommand> script;
  bool has_script = false;
  bool exit_after_script = false;   // close the window when the script ends without `quit`
  // The engine's messages, shown in the log panel (the engine's sink pushes them here).
  std::shared_ptr<MessageQueue> engine_messages;
};

// Runs the window until it is closed (or the script quits). Returns the exit code: 0, or 1 when
// the window cannot open or a script command fails (the reason goes to `errors`).
int run_viewer(DebugSession& session, const ViewerOptions& options, const MessageSink& errors);

}  // namespace buffy::viewer
