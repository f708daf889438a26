// The inspectors panel: a row per inspected variable (or expression) with its flat u×v image of
// the current grid (inactive points dimmed, NaN/Inf highlighted), range controls (auto or fixed),
// min / max / mean / standard deviation and a histogram over the active points of every grid of
// the object. Clicking a point of the flat image shows every variable's numbers there.
#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <map>

#include "panels.h"

namespace buffy::viewer::gui {

namespace {

void draw_inspector(AppState& app, std::size_t index, bool& remove) {
  Inspector& in = app.session.inspectors()[index];
  ImGui::PushID(int(index));
  ImGui::BeginGroup();
  if (in.watch) ImGui::TextColored(colours::kDim, "watch");
  if (in.watch) ImGui::SameLine();
  ImGui::TextColored(colours::kAccent, "%s", in.var.c_str());
  ImGui::SameLine();
  bool overlay = app.overlay == int(index);
  if (ImGui::Checkbox("overlay", &overlay)) app.overlay = overlay ? int(index) : -1, app.composite_dirty = true;
  ImGui::SameLine();
  bool fixed = in.fixed_range;
  if (ImGui::Checkbox("fixed", &fixed)) {
    if (fixed && !in.fixed_range) in.range = in.shown();
    in.fixed_range = fixed;
    app.composite_dirty = true;
  }
  if (in.fixed_range) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(130);
    if (ImGui::DragFloatRange2("##range", &in.range.lo, &in.range.hi, 0.01f)) app.composite_dirty = true;
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("save")) {
    const int g = std::clamp(app.grid_index, 0, std::max(0, int(in.grids.size()) - 1));
    std::string error;
    const std::string path = fmt::format("buffy_{}_grid{}.png", in.var, g);
    if (in.grids.empty()) app.message("save: nothing to save for " + in.var, true);
    else if (save_image(grid_image(in.grids[g], in.shown()), path, error)) app.message("saved " + path, false);
    else app.message(error, true);
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("x")) remove = true;

  if (!in.error.empty()) {
    ImGui::TextColored(colours::kError, "%s", in.error.c_str());
    ImGui::EndGroup();
    ImGui::PopID();
    return;
  }
  const float image_h = 132.0f;
  const int g = std::clamp(app.grid_index, 0, std::max(0, int(in.grids.size()) - 1));
  if (!in.grids.empty()) {
    const GridValues& grid = in.grids[g];
    InspectorTexture& tex = app.inspector_textures[(in.watch ? "watch:" : "") + in.var];
    const DisplayRange range = in.shown();
    if (tex.version != app.version || tex.grid != g || tex.range.lo != range.lo || tex.range.hi != range.hi) {
      tex.texture.upload(grid_image(grid, range));
      tex.version = app.version;
      tex.grid = g;
      tex.range = range;
    }
    const float aspect = grid.nv > 0 ? float(grid.nu) / float(grid.nv) : 1.0f;
    const ImVec2 size(std::min(image_h * aspect, 220.0f), std::min(image_h, 220.0f / std::max(aspect, 1e-3f)));
    const ImVec2 p = ImGui::GetCursorScreenPos();
    ImGui::Image(tex.texture.imgui_id(), size);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left) && grid.nu > 0 && grid.nv > 0) {
      const ImVec2 m = ImGui::GetIO().MousePos;
      const int u = std::clamp(int((m.x - p.x) / size.x * grid.nu), 0, grid.nu - 1);
      const int v = std::clamp(int((m.y - p.y) / size.y * grid.nv), 0, grid.nv - 1);
      app.point = GridPoint{g, v * grid.nu + u, u, v};
    }
    if (app.point && app.point->grid == g && grid.nu > 0 && grid.nv > 0) {
      const float cx = p.x + (app.point->u + 0.5f) * size.x / grid.nu;
      const float cy = p.y + (app.point->v + 0.5f) * size.y / grid.nv;
      ImGui::GetWindowDrawList()->AddRect(ImVec2(cx - 4, cy - 4), ImVec2(cx + 4, cy + 4), colours::kOutline);
    }
    ImGui::SameLine();
  }
  ImGui::BeginGroup();
  const GridStats& st = in.stats;
  ImGui::Text("min %-10.4g max %-10.4g", st.min, st.max);
  ImGui::Text("mean %-9.4g std %-10.4g", st.mean, st.stddev);
  ImGui::TextColored(colours::kDim, "%zu active points · %zu grid%s", st.points, in.grids.size(),
                       in.grids.size() == 1 ? "" : "s");
  if (st.nan_count || st.inf_count)
    ImGui::TextColored(colours::kError, "NaN %zu  Inf %zu", st.nan_count, st.inf_count);
  draw_range_controls(app, in);
  std::vector<float> bins(st.histogram.begin(), st.histogram.end());
  ImGui::PlotHistogram("##hist", bins.data(), int(bins.size()), 0, nullptr, 0.0f, FLT_MAX,
                       ImVec2(std::max(140.0f, ImGui::GetContentRegionAvail().x), 52));
  const DisplayRange r = in.shown();
  ImGui::TextColored(colours::kDim, "range [%.4g, %.4g]%s", r.lo, r.hi, in.fixed_range ? " fixed" : " auto");
  ImGui::EndGroup();
  ImGui::EndGroup();
  ImGui::PopID();
}

// Time travel: a slider over the recorded stops (the inspectors and overlay follow it).
void draw_timeline(AppState& app) {
  DebugSession& s = app.session;
  const History& h = s.history();
  if (h.size() == 0) return;
  int index = int(h.index());
  ImGui::SetNextItemWidth(220);
  const RecordedStop& at = h.at(h.index());
  if (ImGui::SliderInt("##timeline", &index, 0, int(h.size()) - 1,
                       fmt::format("stop {} · line {}", at.number, at.line).c_str()) &&
      index != int(h.index())) {
    s.history_seek(std::size_t(index));
    app.changed();
  }
  ImGui::SameLine();
  ImGui::TextColored(h.live() ? colours::kDim : colours::kAccent, "%s %zu stops, %.1f of %.0f MB%s",
                     h.live() ? "live ·" : "past ·", h.size(), double(h.bytes()) / (1 << 20), double(h.limit()) / (1 << 20),
                     h.dropped() ? fmt::format(" ({} dropped)", h.dropped()).c_str() : "");
}

// The film strip of `inspect VAR --at LINE`: VAR at each hit of LINE, left to right.
void draw_filmstrip(AppState& app) {
  const auto& strip = app.session.filmstrip();
  if (!strip) return;
  ImGui::TextColored(colours::kAccent, "%s at line %d", strip->var.c_str(), strip->line);
  ImGui::SameLine();
  ImGui::TextColored(colours::kDim, "%zu hits, range [%.4g, %.4g]", strip->frames.size(), strip->range.lo, strip->range.hi);
  ImGui::SameLine();
  if (ImGui::SmallButton("x##strip")) {
    app.session.clear_filmstrip();
    return;
  }
  std::vector<const GridValues*> frames;
  for (const FilmFrame& f : strip->frames)
    if (!f.grids.empty()) frames.push_back(&f.grids[std::clamp(app.grid_index, 0, int(f.grids.size()) - 1)]);
  if (frames.empty()) return;
  if (app.filmstrip_version != app.version || app.filmstrip_grid != app.grid_index) {
    app.filmstrip_texture.upload(strip_image(frames, strip->range));
    app.filmstrip_version = app.version;
    app.filmstrip_grid = app.grid_index;
  }
  const float scale = std::min(64.0f / std::max(1, frames[0]->nv), ImGui::GetContentRegionAvail().x /
                                                                     std::max(1.0f, float(app.filmstrip_texture.width())));
  ImGui::Image(app.filmstrip_texture.imgui_id(),
               ImVec2(float(app.filmstrip_texture.width()) * scale, float(app.filmstrip_texture.height()) * scale));
  ImGui::Separator();
}

}  // namespace

void draw_inspector_panel(AppState& app, PanelRect rect) {
  DebugSession& s = app.session;
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  ImGui::Begin("Inspectors", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::SetNextItemWidth(170);
  const bool enter = ImGui::InputTextWithHint("##add", "variable or expression", app.add_buffer,
                                              sizeof app.add_buffer, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Inspect") || enter) && app.add_buffer[0]) {
    // A plain variable (name, name[i], name.x) is inspected; anything else is a watch.
    const std::string text = app.add_buffer;
    const bool plain = std::all_of(text.begin(), text.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '[' || c == ']' || c == '.';
    });
    if (plain) s.add_inspector(text);
    else s.add_watch(text);
    app.add_buffer[0] = 0;
    app.changed();
  }
  ImGui::SameLine();
  if (ImGui::Button("Watch") && app.add_buffer[0]) {
    s.add_watch(app.add_buffer);
    app.add_buffer[0] = 0;
    app.changed();
  }
  ImGui::SameLine();
  if (ImGui::BeginCombo("##vars", "variables", ImGuiComboFlags_NoPreview)) {
    for (const VariableInfo& v : s.variables())
      if (ImGui::Selectable(fmt::format("{} {}", v.type, v.name).c_str())) s.add_inspector(v.name), app.changed();
    ImGui::EndCombo();
  }
  if (s.grid_count() > 1) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    int g = app.grid_index + 1;
    if (ImGui::SliderInt("grid", &g, 1, s.grid_count())) app.grid_index = g - 1;
  }
  draw_timeline(app);
  ImGui::Separator();
  ImGui::BeginChild("##inspectors");
  draw_alias_section(app);
  draw_filmstrip(app);
  std::size_t remove_at = s.inspectors().size();
  for (std::size_t i = 0; i < s.inspectors().size(); ++i) {
    bool remove = false;
    draw_inspector(app, i, remove);
    if (remove) remove_at = i;
    ImGui::Separator();
  }
  if (s.inspectors().empty())
    ImGui::TextColored(colours::kDim, "Add a variable to see it over the grid (e.g. Ci, N, s).");
  ImGui::EndChild();
  if (remove_at < s.inspectors().size()) {
    if (app.overlay == int(remove_at)) app.overlay = -1;
    else if (app.overlay > int(remove_at)) --app.overlay;
    s.remove_inspector(remove_at);
    app.changed();
  }
  ImGui::End();
}

}  // namespace buffy::viewer::gui
