// Theme and fonts (see theme.h).
#include "theme.h"

#include <filesystem>

namespace buffy::viewer::gui {

static ImFont* try_font(const char* const* paths, float size) {
  ImGuiIO& io = ImGui::GetIO();
  for (const char* const* p = paths; *p; ++p) {
    std::error_code ec;
    if (std::filesystem::exists(*p, ec)) return io.Fonts->AddFontFromFileTTF(*p, size);
  }
  return nullptr;
}

Fonts load_fonts(float scale) {
  static const char* const kSans[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                      "/usr/share/fonts/truetype/noto/NotoSans-Regular.ttf", nullptr};
  static const char* const kMono[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
                                      "/usr/share/fonts/truetype/noto/NotoSansMono-Regular.ttf", nullptr};
  Fonts fonts;
  fonts.ui = try_font(kSans, 15.0f * scale);
  fonts.mono = try_font(kMono, 14.0f * scale);
  ImGuiIO& io = ImGui::GetIO();
  if (!fonts.ui) {
    ImFontConfig config;
    config.SizePixels = 13.0f * scale;
    fonts.ui = io.Fonts->AddFontDefault(&config);
  }
  if (!fonts.mono) fonts.mono = fonts.ui;
  return fonts;
}

void apply_theme() {
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 4.0f;
  style.ChildRounding = 3.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.TabRounding = 3.0f;
  style.WindowBorderSize = 1.0f;
  style.FramePadding = {7.0f, 4.0f};
  style.ItemSpacing = {8.0f, 5.0f};
  style.WindowPadding = {8.0f, 6.0f};
  style.ScrollbarSize = 13.0f;
  ImVec4* c = style.Colors;
  const ImVec4 bg = {0.105f, 0.110f, 0.125f, 1.0f};
  const ImVec4 panel = {0.135f, 0.142f, 0.160f, 1.0f};
  const ImVec4 frame = {0.190f, 0.200f, 0.225f, 1.0f};
  const ImVec4 accent = colours::kAccent;
  c[ImGuiCol_WindowBg] = panel;
  c[ImGuiCol_ChildBg] = bg;
  c[ImGuiCol_PopupBg] = {0.12f, 0.125f, 0.14f, 0.98f};
  c[ImGuiCol_Border] = {0.24f, 0.25f, 0.29f, 1.0f};
  c[ImGuiCol_FrameBg] = frame;
  c[ImGuiCol_FrameBgHovered] = {0.24f, 0.25f, 0.29f, 1.0f};
  c[ImGuiCol_FrameBgActive] = {0.28f, 0.29f, 0.33f, 1.0f};
  c[ImGuiCol_TitleBg] = {0.09f, 0.095f, 0.11f, 1.0f};
  c[ImGuiCol_TitleBgActive] = {0.16f, 0.17f, 0.20f, 1.0f};
  c[ImGuiCol_MenuBarBg] = bg;
  c[ImGuiCol_Button] = {0.22f, 0.235f, 0.27f, 1.0f};
  c[ImGuiCol_ButtonHovered] = {0.36f, 0.31f, 0.20f, 1.0f};
  c[ImGuiCol_ButtonActive] = {accent.x * 0.7f, accent.y * 0.7f, accent.z * 0.7f, 1.0f};
  c[ImGuiCol_Header] = {0.24f, 0.25f, 0.29f, 1.0f};
  c[ImGuiCol_HeaderHovered] = {0.33f, 0.30f, 0.22f, 1.0f};
  c[ImGuiCol_HeaderActive] = {0.42f, 0.35f, 0.20f, 1.0f};
  c[ImGuiCol_Tab] = {0.17f, 0.18f, 0.21f, 1.0f};
  c[ImGuiCol_TabHovered] = {0.40f, 0.33f, 0.20f, 1.0f};
  c[ImGuiCol_TabActive] = {0.30f, 0.27f, 0.20f, 1.0f};
  c[ImGuiCol_CheckMark] = accent;
  c[ImGuiCol_SliderGrab] = accent;
  c[ImGuiCol_SliderGrabActive] = accent;
  c[ImGuiCol_PlotHistogram] = {0.90f, 0.62f, 0.20f, 1.0f};
  c[ImGuiCol_PlotHistogramHovered] = {1.0f, 0.80f, 0.35f, 1.0f};
  c[ImGuiCol_Text] = {0.88f, 0.89f, 0.92f, 1.0f};
  c[ImGuiCol_TextDisabled] = colours::kDim;
  c[ImGuiCol_Separator] = {0.24f, 0.25f, 0.29f, 1.0f};
}

}  // namespace buffy::viewer::gui
