// Actions shared by toolbar buttons, keyboard shortcuts and script commands (see app_state.h).
#include "app_state.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace buffy::viewer::gui {

const char* action_label(Action action) {
  switch (action) {
    case Action::Render: return "Render";
    case Action::Run: return "Run";
    case Action::Reset: return "Reset";
    case Action::Continue: return "Continue";
    case Action::StepInto: return "Step into";
    case Action::StepOver: return "Step over";
    case Action::StepOut: return "Step out";
    case Action::StepInstruction: return "Step instr";
    case Action::RunToCursor: return "Run to cursor";
    case Action::RunToFault: return "Run to NaN";
    case Action::StepBack: return "Back";
    case Action::StepForward: return "Forward";
  }
  return "?";
}

namespace {
void append(AppState& app, std::string text, buffy::Severity severity) {
  app.log.push_back({std::move(text), severity});
  if (app.log.size() > 200) app.log.erase(app.log.begin());
  ++app.logged;
}

bool says(const std::string& text, const char* kind) {
  // "kind: ..." at the start, or "file:line:col: kind: ..." on any of its lines.
  const std::string tag = std::string(kind) + ": ";
  return text.rfind(tag, 0) == 0 || text.find(": " + tag) != std::string::npos ||
         text.find("\n" + tag) != std::string::npos;
}
}  // namespace

void AppState::message(const std::string& text, bool error) {
  append(*this, (error ? "error: " : "") + text, error ? buffy::Severity::Error : buffy::Severity::Info);
}

void AppState::engine_message(const std::string& text) {
  // The engine's sink passes text (MessageSink), formatted by buffy::format_diagnostic.
  using buffy::Severity;
  const Severity severity =
      says(text, "error") ? Severity::Error : says(text, "warning") ? Severity::Warning : Severity::Info;
  append(*this, text, severity);
}

void AppState::changed() {
  ++version;
  composite_dirty = true;
  if (session.debugging()) {
    follow_current_line = true;
    if (grid_index >= session.grid_count()) grid_index = 0;
  }
  if (overlay >= int(session.inspectors().size())) overlay = -1;
}

bool AppState::perform(Action action) {
  DebugSession& s = session;
  bool ok = true;
  switch (action) {
    case Action::Render:
      s.start_render();
      frame = RenderFrame{};
      break;
    case Action::Run: ok = s.run(); break;
    case Action::Reset: ok = s.reset(); break;
    case Action::Continue: ok = s.continue_(); break;
    case Action::StepInto: ok = s.step_line(); break;
    case Action::StepOver: ok = s.step_over(); break;
    case Action::StepOut: ok = s.step_out(); break;
    case Action::StepInstruction: ok = s.step_instruction(); break;
    case Action::RunToFault: ok = s.run_to_fault(); break;
    case Action::StepBack: ok = s.history_back(); break;
    case Action::StepForward: ok = s.history_forward(); break;
    case Action::RunToCursor:
      if (cursor_line <= 0) {
        message("run to cursor: click a source line first", true);
        return false;
      }
      ok = s.run_to_line(cursor_line);
      break;
  }
  changed();
  if (ok && s.fault()) {
    const FaultInfo& f = *s.fault();
    message(fmt::format("{}: {} produced at {}:{} by {} ({} point{})", action_label(action),
                        f.range ? "out-of-range " + f.variable : f.nan ? "NaN" : "Inf",
                        f.file, f.line, f.instruction, f.points.size(), f.points.size() == 1 ? "" : "s"),
            true);
    return ok;
  }
  if (ok && action != Action::Render)
    message(std::string(action_label(action)) + ": " + stop_reason_name(s.stop_reason()) + " at " +
                s.location().file + ":" + std::to_string(s.location().line),
            false);
  return ok;
}

bool AppState::pick(int x, int y) {
  picked_pixel = {x, y};
  const bool ok = session.pick(x, y);
  editing = false;
  point.reset();
  grid_index = 0;
  cursor_line = 0;
  changed();
  if (ok) {
    std::string kind = "surface";  // the debugged shader's kind (an image's may be an imager)
    for (const ShaderRef& ref : session.selected()->shaders)
      if (ref.name == session.shader_name() && ref.kind != "light") kind = ref.kind;
    message("picked " + session.selected()->name + " at (" + std::to_string(x) + ", " +
                std::to_string(y) + "): " + kind + " " + session.shader_name(),
            false);
    if (auto p = point_at_pixel(float(x) + 0.5f, float(y) + 0.5f)) {
      point = p;
      grid_index = p->grid;
    }
  }
  return ok;
}

bool AppState::recompile(const std::string& text) {
  const bool ok = session.recompile(text);
  changed();
  // Back to the source view either way: on failure it shows the edited text with each error at
  // its line (Edit opens that text again to fix it).
  editing = false;
  if (ok) {
    message("recompiled " + session.shader_name() + ", re-ran to line " +
                std::to_string(session.location().line),
            false);
  } else {
    message("recompile failed: " + std::to_string(session.compile_errors().size()) + " error(s)", true);
  }
  return ok;
}

std::optional<GridPoint> AppState::point_at_pixel(float x, float y) {
  if (!session.debugging()) return std::nullopt;
  std::vector<GridValues> values;
  std::string error;
  if (!session.read("P", values, error)) return std::nullopt;
  const std::vector<GridValues>* grids = &values;
  std::optional<GridPoint> best;
  float best_d = std::numeric_limits<float>::max();
  for (int g = 0; g < int(grids->size()); ++g) {
    const GridValues& values = (*grids)[g];
    if (values.raster.size() != std::size_t(values.npoints()) * 2) continue;
    for (int i = 0; i < values.npoints(); ++i) {
      const float dx = values.raster[i * 2] - x, dy = values.raster[i * 2 + 1] - y;
      const float d = dx * dx + dy * dy;
      if (d < best_d) {
        best_d = d;
        best = GridPoint{g, i, i % values.nu, i / values.nu};
      }
    }
  }
  return best;
}

}  // namespace buffy::viewer::gui
