// The image panel: shows the composite of the render as it lands (bucket by bucket), fitted to
// the panel, with wheel zoom around the cursor and right/middle-drag pan. A left click picks
// the object under the pixel; the selected object is outlined and, when an inspector is chosen
// as overlay, its variable is splatted over the object's pixels.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "panels.h"

namespace buffy::viewer::gui {

bool update_composite(AppState& app) {
  const RenderFrame& f = app.frame;
  if (!app.composite_dirty || f.width <= 0) return false;
  app.composite_dirty = false;
  RgbaImage& img = app.composite;
  img.resize(f.width, f.height);
  const float bg[3] = {0.07f, 0.075f, 0.085f};
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const float* px = &f.rgba[(std::size_t(y) * f.width + x) * 4];
      std::uint8_t* out = img.at(x, y);
      const float a = std::clamp(px[3], 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {
        const float v = std::isfinite(px[c]) ? px[c] + bg[c] * (1.0f - a) : 1.0f;
        out[c] = std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
      }
      out[3] = 255;
    }
  }
  const auto& selected = app.session.selected();
  if (!selected) return true;
  const std::uint32_t id = selected->id;
  auto& inspectors = app.session.inspectors();
  if (app.overlay >= 0 && app.overlay < int(inspectors.size())) {
    const Inspector& in = inspectors[app.overlay];
    for (const GridValues& g : in.grids) splat_grid(img, g, in.shown(), f.ids, id);
  }
  splat_alias_overlay(app, img);
  // "Run to NaN": the points where the faulting instruction produced NaN/Inf, as magenta crosses.
  if (const auto& fault = app.session.fault())
    for (std::size_t k = 0; k + 1 < fault->raster.size(); k += 2) {
      const int cx = int(std::floor(fault->raster[k])), cy = int(std::floor(fault->raster[k + 1]));
      const int reach = fault->range ? 0 : 2;  // a range stop marks many points: dots, not crosses
      for (int d = -reach; d <= reach; ++d)
        for (const auto& [x, y] : {std::pair{cx + d, cy}, std::pair{cx, cy + d}}) {
          if (x < 0 || y < 0 || x >= f.width || y >= f.height) continue;
          std::uint8_t* out = img.at(x, y);
          out[0] = fault->range ? 0 : 255, out[1] = fault->range ? 230 : 0, out[2] = 255;  // range: cyan
        }
    }
  if (app.outline && f.ids.size() == std::size_t(f.width) * f.height) {
    auto id_at = [&](int x, int y) {
      if (x < 0 || y < 0 || x >= f.width || y >= f.height) return ~0u;
      return f.ids[std::size_t(y) * f.width + x];
    };
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        if (id_at(x, y) != id) continue;
        if (id_at(x - 1, y) != id || id_at(x + 1, y) != id || id_at(x, y - 1) != id || id_at(x, y + 1) != id) {
          std::uint8_t* out = img.at(x, y);
          out[0] = 255, out[1] = 200, out[2] = 40;
        }
      }
  }
  return true;
}

void draw_image_panel(AppState& app, PanelRect rect) {
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  ImGui::Begin("Render", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                      ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoScrollbar |
                                      ImGuiWindowFlags_NoScrollWithMouse);
  const RenderFrame& f = app.frame;
  // Header: progress, overlay choice, outline toggle, fit.
  if (f.buckets_total > 0 && !f.done) {
    ImGui::ProgressBar(float(f.buckets_done) / float(f.buckets_total), ImVec2(160, 0),
                       fmt::format("{}/{} buckets", f.buckets_done, f.buckets_total).c_str());
  } else if (f.done) {
    ImGui::TextColored(colours::kOk, "%dx%d rendered", f.width, f.height);
  } else {
    ImGui::TextColored(colours::kDim, "not rendered (R)");
  }
  ImGui::SameLine();
  auto& inspectors = app.session.inspectors();
  const std::string overlay_label =
      app.overlay >= 0 && app.overlay < int(inspectors.size()) ? inspectors[app.overlay].var : "none";
  ImGui::SetNextItemWidth(130);
  if (ImGui::BeginCombo("overlay", overlay_label.c_str())) {
    if (ImGui::Selectable("none", app.overlay < 0)) app.overlay = -1, app.composite_dirty = true;
    for (int i = 0; i < int(inspectors.size()); ++i)
      if (ImGui::Selectable(inspectors[i].var.c_str(), app.overlay == i)) app.overlay = i, app.composite_dirty = true;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Checkbox("outline", &app.outline)) app.composite_dirty = true;
  ImGui::SameLine();
  if (ImGui::SmallButton("fit")) app.zoom = 1.0f, app.pan_x = app.pan_y = 0.0f;

  if (update_composite(app)) app.image_texture.upload(app.composite);

  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImVec2 avail = ImGui::GetContentRegionAvail();
  avail.y -= ImGui::GetTextLineHeightWithSpacing();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + avail.x, origin.y + avail.y), IM_COL32(18, 19, 22, 255));
  ImGui::InvisibleButton("##image", ImVec2(std::max(avail.x, 1.0f), std::max(avail.y, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  std::string hover_text;
  if (f.width > 0 && !app.image_texture.empty()) {
    const float fit = std::min(avail.x / float(f.width), avail.y / float(f.height));
    const float scale = fit * app.zoom;
    const ImVec2 size(f.width * scale, f.height * scale);
    const ImVec2 pos(origin.x + (avail.x - size.x) * 0.5f + app.pan_x,
                     origin.y + (avail.y - size.y) * 0.5f + app.pan_y);
    draw->PushClipRect(origin, ImVec2(origin.x + avail.x, origin.y + avail.y), true);
    draw->AddImage(app.image_texture.imgui_id(), pos, ImVec2(pos.x + size.x, pos.y + size.y));
    if (app.picked_pixel && app.session.selected()) {
      const float px = pos.x + (app.picked_pixel->first + 0.5f) * scale;
      const float py = pos.y + (app.picked_pixel->second + 0.5f) * scale;
      draw->AddCircle(ImVec2(px, py), 5.0f, colours::kOutline, 12, 1.5f);
    }
    draw->PopClipRect();
    const ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemHovered()) {
      const float ix = (io.MousePos.x - pos.x) / scale, iy = (io.MousePos.y - pos.y) / scale;
      const int x = int(std::floor(ix)), y = int(std::floor(iy));
      if (io.MouseWheel != 0.0f) {
        const float factor = io.MouseWheel > 0 ? 1.2f : 1.0f / 1.2f;
        const float new_zoom = std::clamp(app.zoom * factor, 0.25f, 64.0f);
        // Keep the pixel under the cursor where it is.
        const float new_scale = fit * new_zoom;
        const ImVec2 new_size(f.width * new_scale, f.height * new_scale);
        app.pan_x = io.MousePos.x - ix * new_scale - origin.x - (avail.x - new_size.x) * 0.5f;
        app.pan_y = io.MousePos.y - iy * new_scale - origin.y - (avail.y - new_size.y) * 0.5f;
        app.zoom = new_zoom;
      }
      if (x >= 0 && y >= 0 && x < f.width && y < f.height) {
        const std::size_t i = std::size_t(y) * f.width + x;
        const float* px = &f.rgba[i * 4];
        hover_text = fmt::format("({}, {})  rgb {:.3f} {:.3f} {:.3f}  object {}", x, y, px[0], px[1], px[2],
                                 f.ids.empty() ? 0u : f.ids[i]);
        if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
          const auto& sel = app.session.selected();
          if (sel && !f.ids.empty() && f.ids[i] == sel->id && app.session.debugging()) {
            // Clicking the selected object again chooses the point whose numbers are shown.
            app.picked_pixel = {x, y};
            if (auto p = app.point_at_pixel(ix, iy)) app.point = p, app.grid_index = p->grid, ++app.version;
          } else {
            app.pick(x, y);
          }
        }
      }
    }
    if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                                  ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
      app.pan_x += io.MouseDelta.x;
      app.pan_y += io.MouseDelta.y;
    }
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Right))
      app.zoom = 1.0f, app.pan_x = app.pan_y = 0.0f;
  } else {
    const char* hint = "Press R or the Render button to render the scene";
    const ImVec2 ts = ImGui::CalcTextSize(hint);
    draw->AddText(ImVec2(origin.x + (avail.x - ts.x) * 0.5f, origin.y + (avail.y - ts.y) * 0.5f),
                  IM_COL32(130, 136, 150, 255), hint);
  }
  if (hover_text.empty())
    ImGui::TextColored(colours::kDim, "click: pick an object · wheel: zoom · right-drag: pan");
  else
    ImGui::TextUnformatted(hover_text.c_str());
  ImGui::End();
}

}  // namespace buffy::viewer::gui
