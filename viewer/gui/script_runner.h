// Drives the GUI from a parsed script: one command per frame (after two quiet frames, so the
// window has settled and screenshots show the result of the previous command). `render` waits,
// frame after frame, until the render is done. A failed command stops the script with
// "SCRIPT:LINE: error: ..." and exit code 1.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app_state.h"
#include "viewer/script.h"

namespace buffy::viewer::gui {

class ScriptRunner {
 public:
  ScriptRunner(std::vector<ScriptCommand> commands, std::string path);

  enum class Status { Running, Done, Quit, Failed };
  // Called once per frame before the UI is built. May ask for a screenshot of this frame.
  Status tick(AppState& app);
  std::optional<std::string> take_screenshot_request();
  // Called after the screenshot was attempted.
  void screenshot_result(bool ok, const std::string& error);
  const std::string& error() const { return error_; }

 private:
  bool execute(AppState& app, const ScriptCommand& cmd);
  bool fail(const ScriptCommand& cmd, const std::string& message);

  std::vector<ScriptCommand> commands_;
  std::string path_;
  std::size_t next_ = 0;
  int settle_ = 2;
  bool waiting_render_ = false;
  std::optional<std::string> screenshot_;
  const ScriptCommand* screenshot_cmd_ = nullptr;
  bool failed_ = false;
  bool quit_ = false;
  std::string error_;
};

}  // namespace buffy::viewer::gui
