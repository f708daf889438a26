// The viewer's look: a dark theme with a warm accent, DejaVu fonts when installed (ImGui's
// built-in font otherwise), and the colours panels share (current line, breakpoints, errors).
#pragma once

#include <imgui.h>

namespace buffy::viewer::gui {

struct Fonts {
  ImFont* ui = nullptr;
  ImFont* mono = nullptr;
};

Fonts load_fonts(float scale);
void apply_theme();

namespace colours {
inline constexpr ImU32 kCurrentLine = IM_COL32(70, 96, 40, 255);
inline constexpr ImU32 kCursorLine = IM_COL32(50, 56, 70, 255);
inline constexpr ImU32 kBreakpoint = IM_COL32(220, 60, 60, 255);
inline constexpr ImU32 kConditional = IM_COL32(230, 150, 40, 255);
inline constexpr ImU32 kErrorLine = IM_COL32(110, 30, 30, 255);
inline constexpr ImU32 kGutterText = IM_COL32(120, 126, 140, 255);
inline constexpr ImU32 kOutline = IM_COL32(255, 200, 40, 255);
inline const ImVec4 kAccent = {0.98f, 0.70f, 0.22f, 1.0f};
inline const ImVec4 kDim = {0.60f, 0.63f, 0.70f, 1.0f};
inline const ImVec4 kError = {1.0f, 0.42f, 0.38f, 1.0f};
inline const ImVec4 kWarning = {0.95f, 0.75f, 0.30f, 1.0f};
inline const ImVec4 kOk = {0.55f, 0.85f, 0.45f, 1.0f};
}  // namespace colours

}  // namespace buffy::viewer::gui
