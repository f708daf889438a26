// The aliasing analysis in the window: a section at the top of the inspectors (the variable,
// its statistics, the power spectrum with the Nyquist limits), the aliasing overlay splatted
// over the selected object in the render, and each inspector's user range check.
#include <fmt/format.h>
#include <algorithm>
#include <cstdio>

#include "panels.h"

namespace buffy::viewer::gui {

namespace {

void analyse(AppState& app, const std::string& var) {
  DebugSession& s = app.session;
  const int grid = app.alias_one_grid ? app.grid_index : -1;
  app.alias_overlay = s.analyse_aliasing(var, grid);
  app.changed();
}

void draw_report(AppState& app, const AliasReport& r) {
  const AliasStats& st = r.stats;
  if (app.spectrum_version != app.version || app.spectrum_texture.empty()) {
    app.spectrum_texture.upload(spectrum_image(r.spectrum, 256));
    app.spectrum_version = app.version;
  }
  const float side = 168.0f;
  ImGui::Image(app.spectrum_texture.imgui_id(), ImVec2(side, side));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "power spectrum of the u x v image (log, 6 decades)\nyellow: half the pixel sampling rate\n"
        "cyan border: the grid's Nyquist limit (half a cycle per micropolygon)");
  ImGui::SameLine();
  ImGui::BeginGroup();
  const ImVec4 bad = st.aliasing ? colours::kError : colours::kOk;
  ImGui::TextColored(bad, "aliasing on %.1f%% of the object (%zu of %zu points)",
                     st.fraction * 100.0, st.aliasing, st.measured);
  ImGui::Text("max frequency %.4g cycles/pixel = %.3gx the limit", st.max_frequency, st.max_ratio);
  ImGui::TextColored(colours::kDim, "PixelSamples %g x %g: limit %.3g x %.3g cycles/pixel",
                     r.sampling.x, r.sampling.y, st.pixel_nyquist_x, st.pixel_nyquist_y);
  if (st.grid_limited)
    ImGui::TextColored(colours::kAccent,
                       "grid Nyquist %.3g cycles/pixel < the pixels' at %zu points: shade finer",
                       st.grid_nyquist, st.grid_limited);
  else
    ImGui::TextColored(colours::kDim, "grid Nyquist >= %.3g cycles/pixel", st.grid_nyquist);
  ImGui::Text("change / micropolygon  u max %.4g mean %.4g", st.max_change_u, st.mean_change_u);
  ImGui::Text("                       v max %.4g mean %.4g", st.max_change_v, st.mean_change_v);
  ImGui::Text("change / pixel         max %.4g mean %.4g", st.max_change_pixel,
              st.mean_change_pixel);
  ImGui::TextColored(colours::kDim, "spectrum %s: %.1f%% of the power beyond the limit",
                     r.spectrum.grid < 0 ? "of every grid"
                                         : fmt::format("of grid {}", r.spectrum.grid + 1).c_str(),
                     r.spectrum.power_beyond * 100.0);
  ImGui::TextColored(colours::kDim, "overlay: green low, yellow at the limit, red aliasing");
  ImGui::EndGroup();
}

}  // namespace

void draw_alias_section(AppState& app) {
  DebugSession& s = app.session;
  if (!s.debugging()) return;
  const bool open = s.aliasing().has_value() || !s.aliasing_var().empty();
  if (!ImGui::CollapsingHeader("Aliasing", open ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
  ImGui::PushID("alias");
  ImGui::SetNextItemWidth(170);
  const bool enter =
      ImGui::InputTextWithHint("##var", "variable or expression", app.alias_buffer,
                               sizeof app.alias_buffer, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Analyse") || enter) && app.alias_buffer[0]) analyse(app, app.alias_buffer);
  ImGui::SameLine();
  if (ImGui::Checkbox("overlay", &app.alias_overlay)) app.composite_dirty = true;
  ImGui::SameLine();
  if (ImGui::Checkbox("this grid", &app.alias_one_grid) && !s.aliasing_var().empty())
    analyse(app, s.aliasing_var());
  if (!s.aliasing_var().empty()) {
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) {
      s.clear_aliasing();
      app.alias_overlay = false;
      app.changed();
    }
  }
  if (!s.aliasing_error().empty())
    ImGui::TextColored(colours::kError, "%s", s.aliasing_error().c_str());
  if (const auto& r = s.aliasing()) {
    ImGui::TextColored(colours::kAccent, "%s", r->var.c_str());
    draw_report(app, *r);
  }
  ImGui::PopID();
  ImGui::Separator();
}

void draw_range_controls(AppState& app, Inspector& in) {
  DebugSession& s = app.session;
  ImGui::PushID("range");
  bool check = in.range_check;
  if (ImGui::Checkbox("range check", &check)) {
    const DisplayRange r = in.range_check ? in.check : in.shown();
    if (!check) {
      in.range_check = false;
      in.stats.out_of_range = 0;
    } else if (in.watch) {
      in.range_check = true;
      in.check = r;
      s.refresh_inspectors();
    } else {
      s.set_range_check(in.var, r.lo, r.hi);
    }
    app.changed();
  }
  if (in.range_check) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120);
    DisplayRange r = in.check;
    if (ImGui::DragFloatRange2("##check", &r.lo, &r.hi, 0.01f) && r.lo <= r.hi) {
      in.check = r;
      s.refresh_inspectors();
      app.changed();
    }
    ImGui::SameLine();
    ImGui::TextColored(in.stats.out_of_range ? colours::kError : colours::kDim, "%zu out",
                       in.stats.out_of_range);
    if (!in.watch) {
      ImGui::SameLine();
      if (ImGui::SmallButton("run to out-of-range")) {
        const std::string var = in.var;  // `in` may move while the session refreshes
        run_to_range(app, var);
      }
    }
  }
  ImGui::PopID();
}

bool run_to_range(AppState& app, const std::string& var) {
  DebugSession& s = app.session;
  const bool ok = s.run_to_range(var);
  app.changed();
  if (!ok) return false;
  if (const auto& f = s.fault())
    app.message(fmt::format("Run to range: {} left [{:g}, {:g}] at {}:{} by {} ({} point{})",
                            f->variable, f->lo, f->hi, f->file, f->line, f->instruction,
                            f->points.size(), f->points.size() == 1 ? "" : "s"),
                true);
  else
    app.message(fmt::format("Run to range: {} at {}:{}", stop_reason_name(s.stop_reason()),
                            s.location().file, s.location().line),
                false);
  return true;
}

void splat_alias_overlay(AppState& app, RgbaImage& image) {
  const auto& r = app.session.aliasing();
  const auto& selected = app.session.selected();
  if (!app.alias_overlay || !r || !selected) return;
  for (const AliasGrid& g : r->grids)
    splat_grid(image, alias_overlay_grid(g), {0.0f, 1.0f}, app.frame.ids, selected->id);
}

}  // namespace buffy::viewer::gui
