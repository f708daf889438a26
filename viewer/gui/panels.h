// The viewer's panels. Each draws one fixed-position ImGui window (1.86 has no docking; app.cpp
// computes the rectangles from the window size) and acts on the shared AppState.
#pragma once

#include <imgui.h>

#include "app_state.h"
#include "theme.h"

namespace buffy::viewer::gui {

struct PanelRect {
  ImVec2 pos;
  ImVec2 size;
};

// Render with zoom/pan (fitted by default), pick on click, selection outline, variable overlay.
void draw_image_panel(AppState& app, PanelRect rect);
// Rebuilds the composite (render + overlay + outline) when the frame or the session changed;
// true when it did (the texture needs uploading).
bool update_composite(AppState& app);

// Source with line numbers, gutter breakpoints, current line, errors; edit and recompile.
void draw_source_panel(AppState& app, PanelRect rect);

// Inspectors: flat grid image, statistics and histogram per variable; add / remove / save.
void draw_inspector_panel(AppState& app, PanelRect rect);

// Aliasing analysis (alias_panel.cpp): the variable, statistics and spectrum at the top of the
// inspectors; an inspector's range check controls; the aliasing overlay over the render.
void draw_alias_section(AppState& app);
void draw_range_controls(AppState& app, Inspector& inspector);
void splat_alias_overlay(AppState& app, RgbaImage& image);
// Runs to the next write of `var` outside its range check, logs where it stopped.
bool run_to_range(AppState& app, const std::string& var);

// The log's colour for a message: red errors, amber warnings, `info` for the rest.
inline ImVec4 severity_colour(buffy::Severity severity, ImVec4 info) {
  switch (severity) {
    case buffy::Severity::Error:
    case buffy::Severity::Severe: return colours::kError;
    case buffy::Severity::Warning: return colours::kWarning;
    case buffy::Severity::Note:
    case buffy::Severity::Info: break;
  }
  return info;
}

// Selected object, its shaders, the call stack, variables, numbers at the clicked point, log.
void draw_object_panel(AppState& app, PanelRect rect);

}  // namespace buffy::viewer::gui
