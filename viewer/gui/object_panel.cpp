// The object panel: the selected object, its shaders, where execution stands and the inlined
// call stack; the numbers of every variable at the clicked grid point; the message log.
#include <fmt/format.h>

#include "panels.h"

namespace buffy::viewer::gui {

namespace {

void draw_object_tab(AppState& app) {
  DebugSession& s = app.session;
  const auto& sel = s.selected();
  if (!sel) {
    ImGui::TextColored(colours::kDim, "No object selected. Click the render to pick one.");
    return;
  }
  ImGui::TextColored(colours::kAccent, "%s", sel->name.c_str());
  ImGui::SameLine();
  ImGui::TextColored(colours::kDim, "(id %u, %d grid%s)", sel->id, s.grid_count(), s.grid_count() == 1 ? "" : "s");
  if (ImGui::BeginTable("##shaders", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("kind", ImGuiTableColumnFlags_WidthFixed, 90);
    ImGui::TableSetupColumn("shader", ImGuiTableColumnFlags_WidthFixed, 120);
    ImGui::TableSetupColumn("source");
    for (const ShaderRef& sh : sel->shaders) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(colours::kDim, "%s", sh.kind.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(sh.name.c_str());
      ImGui::TableNextColumn();
      ImGui::TextColored(colours::kDim, "%s", sh.source_path.empty() ? "(source not found)" : sh.source_path.c_str());
    }
    ImGui::EndTable();
  }
  ImGui::Spacing();
  if (s.debugging()) {
    ImGui::Text("%s at %s:%d", stop_reason_name(s.stop_reason()), s.location().file.c_str(), s.location().line);
    if (const std::string where = s.where(); !where.empty()) ImGui::TextColored(colours::kAccent, "in %s", where.c_str());
    if (!s.call_stack().empty()) {
      ImGui::TextColored(colours::kDim, "call stack (innermost first):");
      const auto& shaders = s.stack_shaders();
      for (std::size_t k = 0; k < s.call_stack().size(); ++k) {
        if (k < shaders.size() && !shaders[k].empty())
          ImGui::BulletText("%s    [%s]", s.call_stack()[k].c_str(), shaders[k].c_str());
        else
          ImGui::BulletText("%s", s.call_stack()[k].c_str());
      }
    }
    if (const auto& f = s.fault()) {
      if (f->range)
        ImGui::TextColored(colours::kError, "%s left [%g, %g] at line %d by %s", f->variable.c_str(), f->lo, f->hi,
                           f->line, f->instruction.c_str());
      else
        ImGui::TextColored(colours::kError, "%s produced at line %d by %s (%s)", f->nan ? "NaN" : "Inf", f->line,
                           f->instruction.c_str(), f->variable.c_str());
      if (f->zeroed) ImGui::TextColored(colours::kDim, "%d NaN replaced by 0 by the built-in", f->zeroed);
      else ImGui::TextColored(colours::kDim, "%zu point%s of grid %d", f->points.size(), f->points.size() == 1 ? "" : "s", f->grid + 1);
      for (const PointValue& o : f->operands) {
        std::string v;
        for (float x : o.values) v += fmt::format("{}{:.6g}", v.empty() ? "" : " ", x);
        ImGui::BulletText("%s = %s", o.name.c_str(), v.c_str());
      }
    }
    for (const UninitInfo& u : s.uninitialised_reads())
      ImGui::TextColored(colours::kError, "line %d reads '%s' unassigned at %d point%s", u.line, u.variable.c_str(),
                         u.points, u.points == 1 ? "" : "s");
  } else {
    ImGui::TextColored(colours::kError, "the surface shader is not running");
  }
}

void draw_point_tab(AppState& app) {
  DebugSession& s = app.session;
  if (!app.point || !s.debugging()) {
    ImGui::TextColored(colours::kDim, "Click a point of the object (or of an inspector image) to see its numbers.");
    return;
  }
  ImGui::Text("grid %d, point (u %d, v %d)", app.point->grid + 1, app.point->u, app.point->v);
  static std::uint64_t cached_version = 0;
  static int cached_grid = -1, cached_point = -1;
  static std::vector<PointValue> values;
  if (cached_version != app.version || cached_grid != app.point->grid || cached_point != app.point->point) {
    values = s.values_at(app.point->grid, app.point->point);
    cached_version = app.version;
    cached_grid = app.point->grid;
    cached_point = app.point->point;
  }
  if (ImGui::BeginTable("##values", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_BordersInnerV)) {
    ImGui::TableSetupColumn("type", ImGuiTableColumnFlags_WidthFixed, 70);
    ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthFixed, 110);
    ImGui::TableSetupColumn("value");
    for (const PointValue& v : values) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(colours::kDim, "%s", v.type.c_str());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(v.name.c_str());
      ImGui::TableNextColumn();
      std::string text;
      for (float f : v.values) text += fmt::format("{:<11.5g}", f);
      ImGui::TextUnformatted(text.c_str());
    }
    ImGui::EndTable();
  }
}

void draw_log_tab(AppState& app) {
  for (const AppState::LogLine& line : app.log) {
    ImGui::PushStyleColor(ImGuiCol_Text, severity_colour(line.severity, ImGui::GetStyleColorVec4(ImGuiCol_Text)));
    ImGui::TextWrapped("%s", line.text.c_str());
    ImGui::PopStyleColor();
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
}

}  // namespace

void draw_object_panel(AppState& app, PanelRect rect) {
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  ImGui::Begin("Object", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTabBar("##object_tabs")) {
    if (ImGui::BeginTabItem("Object")) {
      draw_object_tab(app);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Point")) {
      draw_point_tab(app);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Log")) {
      ImGui::BeginChild("##log");
      draw_log_tab(app);
      ImGui::EndChild();
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

}  // namespace buffy::viewer::gui
