// The viewer application (`buffy view`): a GLFW window with Dear ImGui panels over a
// DebugSession (render, source, inspectors, object). With a script, the same window is driven
// by script commands, one per frame (see script.h), for GUI tests and batch screenshots.
#pragma once

#include <string>
#include <vector>

#include "viewer/debug_session.h"
#include "viewer/script.h"

namespace buffy::viewer {

struct ViewerOptions {
  int width = 1280;
  int height = 800;
  bool render_on_open = true;       // interactive: start rendering at once
  std::string script_path;          // for messages
  std::vector<ScriptCommand> script;
  bool has_script = false;
  bool exit_after_script = false;   // close the window when the script ends without `quit`
};

// Runs the window until it is closed (or the script quits). Returns the exit code: 0, or 1 when
// the window cannot open or a script command fails (the reason goes to `errors`).
int run_viewer(DebugSession& session, const ViewerOptions& options, const MessageSink& errors);

}  // namespace buffy::viewer
