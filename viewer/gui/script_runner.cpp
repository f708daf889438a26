// The script runner (see script_runner.h). Every command goes through the same AppState actions
// as the buttons, so a script exercises exactly what a user's clicks do.
#include "script_runner.h"

#include "buffy/read_file.h"
#include "panels.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace buffy::viewer::gui {

ScriptRunner::ScriptRunner(std::vector<ScriptCommand> commands, std::string path)
    : commands_(std::move(commands)), path_(std::move(path)) {}

bool ScriptRunner::fail(const ScriptCommand& cmd, const std::string& message) {
  error_ = fmt::format("{}:{}:1: error: '{}' failed: {}", path_, cmd.line, cmd.text, message);
  failed_ = true;
  return false;
}

std::optional<std::string> ScriptRunner::take_screenshot_request() {
  auto request = std::move(screenshot_);
  screenshot_.reset();
  return request;
}

void ScriptRunner::screenshot_result(bool ok, const std::string& error) {
  if (!ok && screenshot_cmd_) fail(*screenshot_cmd_, error);
  screenshot_cmd_ = nullptr;
}

ScriptRunner::Status ScriptRunner::tick(AppState& app) {
  if (failed_) return Status::Failed;
  if (quit_) return Status::Quit;
  if (waiting_render_) {
    if (!app.frame.done) return Status::Running;
    waiting_render_ = false;
    settle_ = 2;
  }
  if (settle_ > 0) {
    --settle_;
    return Status::Running;
  }
  if (next_ >= commands_.size()) return Status::Done;
  const ScriptCommand& cmd = commands_[next_++];
  const std::size_t logged_before = app.logged;
  if (!execute(app, cmd)) {
    if (error_.empty() || !failed_) {
      // The session's own message says why; take the newest error it logged.
      std::string why = "see above";
      const std::size_t fresh = std::min(app.logged - logged_before, app.log.size());
      for (std::size_t i = app.log.size(); i > app.log.size() - fresh; --i)
        if (app.log[i - 1].severity == buffy::Severity::Error) {
          const std::string& text = app.log[i - 1].text;
          why = text.rfind("error: ", 0) == 0 ? text.substr(7) : text;
          break;
        }
      fail(cmd, why);
    }
    return Status::Failed;
  }
  settle_ = 2;
  return quit_ ? Status::Quit : Status::Running;
}

bool ScriptRunner::execute(AppState& app, const ScriptCommand& cmd) {
  DebugSession& s = app.session;
  switch (cmd.op) {
    case ScriptOp::Render:
      if (app.frame.buckets_total == 0 && !app.frame.done) app.perform(Action::Render);
      waiting_render_ = true;
      return true;
    case ScriptOp::Pick: return app.pick(cmd.x, cmd.y);
    case ScriptOp::Break:
      if (!cmd.name.empty() && !s.selected())
        return fail(cmd, "pick an object before setting a conditional breakpoint");
      s.set_breakpoint(cmd.target_line, cmd.name, 0, cmd.path);
      app.changed();
      return true;
    case ScriptOp::Delete:
      s.clear_breakpoint(cmd.target_line);
      app.changed();
      return true;
    case ScriptOp::Run: return app.perform(Action::Run);
    case ScriptOp::Continue: return app.perform(Action::Continue);
    case ScriptOp::Step: return app.perform(Action::StepInto);
    case ScriptOp::Next: return app.perform(Action::StepOver);
    case ScriptOp::Finish: return app.perform(Action::StepOut);
    case ScriptOp::Stepi: return app.perform(Action::StepInstruction);
    case ScriptOp::Reset: return app.perform(Action::Reset);
    case ScriptOp::Nan: return app.perform(Action::RunToFault);
    case ScriptOp::Alias: {
      const bool ok = s.analyse_aliasing(cmd.name, app.alias_one_grid ? app.grid_index : -1);
      app.alias_overlay = ok;
      std::snprintf(app.alias_buffer, sizeof app.alias_buffer, "%s", cmd.name.c_str());
      app.changed();
      return ok || fail(cmd, s.aliasing_error());
    }
    case ScriptOp::Spectrum: {
      if (!s.aliasing()) return fail(cmd, "no aliasing analysis (run `alias VAR` first)");
      std::string error;
      if (!save_image(spectrum_image(s.aliasing()->spectrum, 256), cmd.path, error)) return fail(cmd, error);
      return true;
    }
    case ScriptOp::Range: {
      if (!cmd.fixed_range) return run_to_range(app, cmd.name);
      const bool ok = s.set_range_check(cmd.name, cmd.lo, cmd.hi);
      app.changed();
      return ok;
    }
    case ScriptOp::Back: return app.perform(Action::StepBack);
    case ScriptOp::Forward: return app.perform(Action::StepForward);
    case ScriptOp::Filmstrip: {
      if (!s.make_filmstrip(cmd.name, cmd.target_line)) {
        app.changed();
        return fail(cmd, "no film strip (see the log)");
      }
      app.changed();
      std::vector<const GridValues*> frames;
      const Filmstrip& strip = *s.filmstrip();
      for (const FilmFrame& f : strip.frames)
        if (!f.grids.empty()) frames.push_back(&f.grids[std::clamp(app.grid_index, 0, int(f.grids.size()) - 1)]);
      std::string error;
      if (!save_image(strip_image(frames, strip.range), cmd.path, error)) return fail(cmd, error);
      return true;
    }
    case ScriptOp::Until:
      app.cursor_line = cmd.target_line;
      return app.perform(Action::RunToCursor);
    case ScriptOp::Inspect: {
      if (cmd.target_line > 0) {
        const bool ok = s.make_filmstrip(cmd.name, cmd.target_line);
        app.changed();
        return ok || fail(cmd, "no film strip (see the log)");
      }
      Inspector& in = s.add_inspector(cmd.name);
      in.fixed_range = cmd.fixed_range;
      if (cmd.fixed_range) in.range = {cmd.lo, cmd.hi};
      app.changed();
      if (!in.error.empty()) return fail(cmd, in.error);
      return true;
    }
    case ScriptOp::Watch: {
      Inspector& in = s.add_watch(cmd.name);
      app.changed();
      if (!in.error.empty()) return fail(cmd, in.error);
      return true;
    }
    case ScriptOp::Overlay: {
      auto& inspectors = s.inspectors();
      for (std::size_t i = 0; i < inspectors.size(); ++i)
        if (inspectors[i].var == cmd.name) {
          app.overlay = int(i);
          app.composite_dirty = true;
          return true;
        }
      if (cmd.name == "alias" && s.aliasing()) {
        app.alias_overlay = true;
        app.composite_dirty = true;
        return true;
      }
      return fail(cmd, "no inspector for " + cmd.name + " (inspect it first)");
    }
    case ScriptOp::Edit: {
      // Inputs are found relative to the current folder, else to the script's folder.
      std::string path = cmd.path;
      std::error_code ec;
      if (!std::filesystem::exists(path, ec) && std::filesystem::path(path).is_relative())
        path = (std::filesystem::path(path_).parent_path() / path).string();
      std::string text;
      if (!buffy::read_file(path, &text)) return fail(cmd, "cannot read " + cmd.path);
      app.editing = true;
      app.edit_buffer = std::move(text);
      // Compile errors are not a failed command: they are shown at their lines (and listed in
      // the state's compile_errors) until a later edit fixes them.
      app.recompile(app.edit_buffer);
      return true;
    }
    case ScriptOp::Screenshot:
      screenshot_ = cmd.path;
      screenshot_cmd_ = &cmd;
      return true;
    case ScriptOp::Save: {
      Inspector* in = s.find_inspector(cmd.name);
      if (!in) return fail(cmd, "no inspector for " + cmd.name + " (inspect it first)");
      if (in->grids.empty()) return fail(cmd, in->error.empty() ? "nothing to save" : in->error);
      const int g = std::clamp(app.grid_index, 0, int(in->grids.size()) - 1);
      std::string error;
      if (!save_image(grid_image(in->grids[g], in->shown()), cmd.path, error)) return fail(cmd, error);
      return true;
    }
    case ScriptOp::State: {
      // The session's state, and the window's log panel as "log" ({text, severity}, oldest first).
      nlohmann::json state = nlohmann::json::parse(s.state_json());
      nlohmann::json log = nlohmann::json::array();
      for (const AppState::LogLine& line : app.log)
        log.push_back({{"text", line.text}, {"severity", std::string(buffy::severity_name(line.severity))}});
      state["log"] = std::move(log);
      std::ofstream out(cmd.path, std::ios::binary);
      out << state.dump(2) << "\n";
      if (!out) return fail(cmd, "cannot write " + cmd.path);
      return true;
    }
    case ScriptOp::Quit:
      quit_ = true;
      return true;
  }
  return fail(cmd, "unknown command");
}

}  // namespace buffy::viewer::gui
