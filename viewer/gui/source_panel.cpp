// The source panel. Viewing: line numbers, a gutter where a click sets or clears a breakpoint
// (right-click for a conditional one or "run to here"), the current line highlighted and kept in
// view, compile errors marked at their lines. Editing: the whole text in a multiline editor;
// "Recompile" compiles in-process and re-runs to the line execution stood at.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <fmt/format.h>
#include <string_view>

#include "panels.h"

namespace buffy::viewer::gui {

namespace {

std::vector<std::string_view> split_lines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    pos = end + 1;
  }
  if (lines.size() > 1 && lines.back().empty()) lines.pop_back();
  return lines;
}

std::string expand_tabs(std::string_view line) {
  std::string out;
  for (char c : line) {
    if (c == '\t') out.append(4 - out.size() % 4, ' ');
    else out.push_back(c);
  }
  return out;
}

const Breakpoint* breakpoint_at(const DebugSession& s, int line, const std::string& file) {
  for (const Breakpoint& b : s.breakpoints())
    if (b.line == line && b.file == file) return &b;
  return nullptr;
}

void draw_viewer(AppState& app) {
  DebugSession& s = app.session;
  // Inside a light, the displacement or the atmosphere: that shader's source (read-only).
  const std::string file = s.shown_file();
  const std::vector<std::string_view> lines = split_lines(s.shown_text());
  const float line_h = ImGui::GetTextLineHeight() + 2.0f;
  const float digit_w = ImGui::CalcTextSize("0").x;
  const float gutter_w = 30.0f + digit_w * 4.0f + 10.0f;  // [breakpoint][arrow][number]
  const int current = s.debugging() && s.stop_reason() != StopReason::Finished ? s.location().line : 0;
  ImGui::BeginChild("##source", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
  if (app.follow_current_line && current > 0) {
    const float target = (current - 1) * line_h;
    const float top = ImGui::GetScrollY(), height = ImGui::GetWindowHeight();
    if (target < top + line_h || target > top + height - 3 * line_h)
      ImGui::SetScrollY(std::max(0.0f, target - height * 0.35f));
    app.follow_current_line = false;
  }
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float width = std::max(ImGui::GetContentRegionAvail().x, 200.0f);
  ImGuiListClipper clipper;
  clipper.Begin(int(lines.size()), line_h);
  while (clipper.Step()) {
    for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
      const int line = i + 1;
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float text_x = p.x + gutter_w;
      const CompileError* error = nullptr;
      for (const CompileError& e : s.compile_errors())
        if (e.line == line) error = &e;
      ImU32 row_bg = 0;
      if (error) row_bg = colours::kErrorLine;
      else if (line == current) row_bg = colours::kCurrentLine;
      else if (line == app.cursor_line) row_bg = colours::kCursorLine;
      if (row_bg) draw->AddRectFilled(ImVec2(p.x + gutter_w - 4, p.y), ImVec2(p.x + width + 2000, p.y + line_h), row_bg);
      // Gutter: click to toggle a breakpoint.
      ImGui::PushID(line);
      ImGui::InvisibleButton("##gutter", ImVec2(gutter_w - 6, line_h));
      if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) s.toggle_breakpoint(line, file), ++app.version;
      const bool gutter_right = ImGui::IsItemClicked(ImGuiMouseButton_Right);
      ImGui::SameLine(0, 6);
      const std::string text = expand_tabs(lines[i]);
      ImGui::InvisibleButton("##text", ImVec2(std::max(width - gutter_w, ImGui::CalcTextSize(text.c_str()).x + 20), line_h));
      if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) app.cursor_line = line;
      if (gutter_right || ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
        app.cursor_line = line;
        ImGui::OpenPopup("##line_menu");
      }
      if (ImGui::BeginPopup("##line_menu")) {
        ImGui::TextColored(colours::kDim, "line %d", line);
        if (ImGui::MenuItem("Run to here", "Ctrl+F10")) app.perform(Action::RunToCursor);
        if (ImGui::MenuItem("Toggle breakpoint", "F9")) s.toggle_breakpoint(line, file), ++app.version;
        ImGui::Separator();
        ImGui::TextUnformatted("Break when (SL expression):");
        if (app.condition_line != line) {
          const Breakpoint* b = breakpoint_at(s, line, file);
          std::snprintf(app.condition_buffer, sizeof app.condition_buffer, "%s", b ? b->condition.c_str() : "");
          app.condition_line = line;
        }
        ImGui::SetNextItemWidth(260);
        const bool enter = ImGui::InputText("##cond", app.condition_buffer, sizeof app.condition_buffer,
                                            ImGuiInputTextFlags_EnterReturnsTrue);
        if (ImGui::Button("Set conditional breakpoint") || enter) {
          s.set_breakpoint(line, app.condition_buffer, 0, file);
          ++app.version;
          ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
      }
      ImGui::PopID();
      // Gutter marks and the line text.
      if (const Breakpoint* b = breakpoint_at(s, line, file))
        draw->AddCircleFilled(ImVec2(p.x + 8, p.y + line_h * 0.5f), 5.0f,
                              b->condition.empty() ? colours::kBreakpoint : colours::kConditional);
      const std::string number = std::to_string(line);
      draw->AddText(ImVec2(p.x + gutter_w - 12 - digit_w * float(number.size()), p.y + 1),
                    line == current ? IM_COL32(200, 235, 150, 255) : colours::kGutterText, number.c_str());
      if (line == current) {
        const float y = p.y + line_h * 0.5f, x = p.x + 28;
        draw->AddTriangleFilled(ImVec2(x - 8, y - 5), ImVec2(x - 8, y + 5), ImVec2(x, y), IM_COL32(160, 230, 90, 255));
      }
      draw->AddText(ImVec2(text_x, p.y + 1), ImGui::GetColorU32(ImGuiCol_Text), text.c_str());
      if (error) {
        // The first line of the diagnostic without its "file:line:col: " (the row says where).
        std::string first = error->message.substr(0, error->message.find('\n'));
        if (const std::size_t at = first.find(": error: "); at != std::string::npos) first = first.substr(at + 2);
        const float tx = text_x + ImGui::CalcTextSize(text.c_str()).x + 16;
        draw->AddText(ImVec2(tx, p.y + 1), IM_COL32(255, 140, 130, 255), first.c_str());
      }
    }
  }
  ImGui::EndChild();
}

}  // namespace

void draw_source_panel(AppState& app, PanelRect rect) {
  DebugSession& s = app.session;
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  ImGui::Begin("Source", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (!s.selected()) {
    ImGui::TextColored(colours::kDim, "Pick an object in the render to debug its surface shader.");
    ImGui::End();
    return;
  }
  const std::string shown = s.shown_file();
  if (shown.empty()) {
    ImGui::TextColored(colours::kAccent, "%s", s.shader_name().empty() ? "(no surface shader)" : s.shader_name().c_str());
    ImGui::SameLine();
    ImGui::TextColored(colours::kDim, "%s", s.source_path().c_str());
  } else {
    // Stepping inside another shader of the object: which one, and its file.
    const std::string inner = s.stack_shaders().empty() ? std::string() : s.stack_shaders().front();
    ImGui::TextColored(colours::kAccent, "%s", inner.c_str());
    ImGui::SameLine();
    ImGui::TextColored(colours::kDim, "%s (read-only)", shown.c_str());
  }
  const float button_w = 100.0f;
  ImGui::SameLine(std::max(ImGui::GetWindowContentRegionMax().x - button_w * 2 - 8, 260.0f));
  if (!app.editing) {
    if (ImGui::Button("Edit", ImVec2(button_w, 0))) {
      app.editing = true;
      app.edit_buffer = s.source_text();
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(!s.debugging() || app.cursor_line <= 0);
    if (ImGui::Button("Run to cursor", ImVec2(button_w, 0))) app.perform(Action::RunToCursor);
    ImGui::EndDisabled();
  } else {
    const bool ctrl_enter = ImGui::GetIO().KeyCtrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter));
    if (ImGui::Button("Recompile", ImVec2(button_w, 0)) || ctrl_enter) app.recompile(app.edit_buffer);
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(button_w, 0))) app.editing = false;
  }
  if (!s.compile_errors().empty())
    ImGui::TextColored(colours::kError, "%zu compile error(s): fix them and press Recompile",
                       s.compile_errors().size());
  ImGui::PushFont(app.fonts.mono);
  if (app.editing && shown.empty()) {
    ImGui::InputTextMultiline("##edit", &app.edit_buffer, ImVec2(-1, -1), ImGuiInputTextFlags_AllowTabInput);
  } else {
    draw_viewer(app);
  }
  ImGui::PopFont();
  ImGui::End();
}

}  // namespace buffy::viewer::gui
