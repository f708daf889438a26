// What the GUI panels share: the session they drive, the latest framebuffer, the composite image
// (render + overlay + selection outline) and its texture, the view state of each panel, and the
// action helpers every button, key and script command goes through.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "buffy/diagnostics.h"
#include "texture.h"
#include "theme.h"
#include "viewer/debug_session.h"

namespace buffy::viewer::gui {

enum class Action {
  Render, Run, Reset, Continue, StepInto, StepOver, StepOut, StepInstruction, RunToCursor, RunToFault,
  StepBack, StepForward,
};
const char* action_label(Action action);

struct GridPoint {
  int grid = 0;
  int point = 0;
  int u = 0, v = 0;
};

// An inspector's flat image on the GPU, re-uploaded when the session moved or the range changed.
struct InspectorTexture {
  Texture texture;
  std::uint64_t version = 0;
  int grid = -1;
  DisplayRange range;
};

struct AppState {
  explicit AppState(DebugSession& s) : session(s) {}

  DebugSession& session;
  Fonts fonts;

  // The render and what is drawn over it.
  RenderFrame frame;
  RgbaImage composite;
  Texture image_texture;
  bool composite_dirty = true;
  int overlay = -1;  // index of the inspector splatted into the render, -1 = none
  bool outline = true;

  // Image panel view: zoom 1 = fitted to the panel.
  float zoom = 1.0f;
  float pan_x = 0.0f, pan_y = 0.0f;
  std::optional<std::pair<int, int>> picked_pixel;

  // Source panel.
  int cursor_line = 0;
  bool follow_current_line = true;
  bool editing = false;
  std::string edit_buffer;
  char condition_buffer[256] = {};
  int condition_line = 0;

  // Inspectors.
  int grid_index = 0;
  std::optional<GridPoint> point;  // the point whose numbers are shown
  std::uint64_t version = 1;       // bumps after every session change: textures refresh
  char add_buffer[128] = {};
  std::map<std::string, InspectorTexture> inspector_textures;
  Texture filmstrip_texture;  // the session's film strip, for the current grid
  std::uint64_t filmstrip_version = 0;
  int filmstrip_grid = -1;

  // Aliasing analysis (alias_panel.cpp): its overlay over the render, its spectrum's texture.
  bool alias_overlay = false;
  bool alias_one_grid = false;  // the spectrum of the current grid only
  char alias_buffer[128] = {};
  Texture spectrum_texture;
  std::uint64_t spectrum_version = 0;

  // The log panel: the session's messages (its errors begin "error: ") and the engine's
  // (file:line:col: warning/error: ..., possibly several lines), coloured by severity.
  struct LogLine {
    std::string text;
    buffy::Severity severity = buffy::Severity::Info;  // Info, Warning or Error
  };
  std::vector<LogLine> log;        // the newest 200
  std::size_t logged = 0;          // how many were ever logged

  // Runs an action on the session; false (and logged) when it fails.
  bool perform(Action action);
  bool pick(int x, int y);
  bool recompile(const std::string& text);
  void changed();  // the session moved: refresh everything derived from it
  void message(const std::string& text, bool error);
  // Its severity from the compiler's "file:line:col: error: " / "warning: " form.
  void engine_message(const std::string& text);
  // The grid point nearest raster (x, y) on the selected object, from P's raster positions.
  std::optional<GridPoint> point_at_pixel(float x, float y);
};

}  // namespace buffy::viewer::gui
