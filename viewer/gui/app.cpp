// The viewer's main loop: open a GLFW window with an OpenGL 3.3 core context, set up Dear ImGui
// (GLFW + OpenGL3 backends), then every frame: pull the render's latest buckets from the
// session, let the script runner (if any) issue its next command, lay out the fixed panels for
// the window size, draw, and (when a script asked) read the back buffer into a PNG before the
// swap. The renderer runs on the engine's worker thread; the GUI never waits for it.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <GL/gl.h>
#include <algorithm>
#include <fmt/format.h>
#include <memory>

#include "app_state.h"
#include "panels.h"
#include "script_runner.h"
#include "viewer/viewer_app.h"

namespace buffy::viewer {

namespace {

using gui::Action;
using gui::AppState;
using gui::PanelRect;

bool save_screenshot(int width, int height, const std::string& path, std::string& error) {
  RgbaImage image;
  image.resize(width, height);
  std::vector<std::uint8_t> rows(std::size_t(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < height; ++y)  // GL's row 0 is the bottom
    std::copy_n(&rows[std::size_t(height - 1 - y) * width * 4], std::size_t(width) * 4, image.at(0, y));
  for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = 255;
  return save_image(image, path, error);
}

void draw_toolbar(AppState& app, PanelRect rect) {
  DebugSession& s = app.session;
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  ImGui::Begin("##toolbar", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                         ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextColored(gui::colours::kAccent, "buffy");
  ImGui::SameLine();
  const std::string& doc = s.document();
  ImGui::TextColored(gui::colours::kDim, "%s", doc.substr(doc.find_last_of('/') + 1).c_str());
  ImGui::SameLine(0, 18);
  if (ImGui::Button("Render")) app.perform(Action::Render);
  ImGui::SameLine(0, 18);
  const bool can_run = s.debugging();
  ImGui::BeginDisabled(!can_run);
  struct Button {
    Action action;
    const char* key;
  };
  const Button buttons[] = {{Action::Run, "Ctrl+F5"},          {Action::Reset, "Shift+F5"},
                            {Action::Continue, "F5"},          {Action::StepInto, "F11"},
                            {Action::StepOver, "F10"},         {Action::StepOut, "Shift+F11"},
                            {Action::StepInstruction, "F7"},   {Action::RunToCursor, "Ctrl+F10"},
                            {Action::RunToFault, "F8"},        {Action::StepBack, "Alt+Left"},
                            {Action::StepForward, "Alt+Right"}};
  for (const Button& b : buttons) {
    if (ImGui::Button(gui::action_label(b.action))) app.perform(b.action);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", b.key);
    ImGui::SameLine();
  }
  ImGui::EndDisabled();
  ImGui::SameLine(0, 18);
  if (s.debugging()) {
    const bool finished = s.stop_reason() == StopReason::Finished;
    ImGui::TextColored(finished ? gui::colours::kOk : gui::colours::kAccent, "%s", stop_reason_name(s.stop_reason()));
    ImGui::SameLine();
    ImGui::Text("%s:%d", s.location().file.substr(s.location().file.find_last_of('/') + 1).c_str(), s.location().line);
  } else if (s.selected()) {
    ImGui::TextColored(gui::colours::kError, "shader not running");
  } else {
    ImGui::TextColored(gui::colours::kDim, "pick an object");
  }
  ImGui::End();
}

void draw_status(AppState& app, PanelRect rect) {
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                        ImGuiWindowFlags_NoSavedSettings);
  if (!app.log.empty()) {
    const std::string& last = app.log.back().text;
    const std::string first_line = last.substr(0, last.find('\n'));
    ImGui::TextColored(gui::severity_colour(app.log.back().severity, gui::colours::kDim), "%s", first_line.c_str());
  }
  ImGui::End();
}

void handle_keys(AppState& app) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  if (pressed(GLFW_KEY_R) && !io.KeyCtrl) app.perform(Action::Render);
  if (!app.session.debugging()) return;
  if (pressed(GLFW_KEY_F5)) app.perform(io.KeyShift ? Action::Reset : io.KeyCtrl ? Action::Run : Action::Continue);
  if (pressed(GLFW_KEY_F10)) app.perform(io.KeyCtrl ? Action::RunToCursor : Action::StepOver);
  if (pressed(GLFW_KEY_F11)) app.perform(io.KeyShift ? Action::StepOut : Action::StepInto);
  if (pressed(GLFW_KEY_F7)) app.perform(Action::StepInstruction);
  if (pressed(GLFW_KEY_F8)) app.perform(Action::RunToFault);
  if (pressed(GLFW_KEY_LEFT) && io.KeyAlt) app.perform(Action::StepBack);
  if (pressed(GLFW_KEY_RIGHT) && io.KeyAlt) app.perform(Action::StepForward);
  if (pressed(GLFW_KEY_F9) && app.cursor_line > 0) app.session.toggle_breakpoint(app.cursor_line), ++app.version;
}

void layout_and_draw(AppState& app, int w, int h) {
  const float W = float(w), H = float(h);
  const float top = 40.0f, bottom = 26.0f;
  const float body = std::max(H - top - bottom, 100.0f);
  const float left_w = std::floor(W * 0.5f);
  const float image_h = std::floor(body * 0.62f);
  const float source_h = std::floor(body * 0.52f);
  draw_toolbar(app, {{0, 0}, {W, top}});
  gui::draw_image_panel(app, {{0, top}, {left_w, image_h}});
  gui::draw_object_panel(app, {{0, top + image_h}, {left_w, body - image_h}});
  gui::draw_source_panel(app, {{left_w, top}, {W - left_w, source_h}});
  gui::draw_inspector_panel(app, {{left_w, top + source_h}, {W - left_w, body - source_h}});
  draw_status(app, {{0, H - bottom}, {W, bottom}});
}

}  // namespace

int run_viewer(DebugSession& session, const ViewerOptions& options, const MessageSink& errors) {
  glfwSetErrorCallback([](int code, const char* text) { fmt::print(stderr, "buffy view: GLFW error {}: {}\n", code, text); });
  if (!glfwInit()) {
    errors("buffy view: cannot initialise GLFW (is there a display? try xvfb-run)");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  const std::string title = "buffy — " + session.document();
  GLFWwindow* window = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!window) {
    errors("buffy view: cannot open an OpenGL 3.3 window");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options.has_script ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // fixed layout: nothing to remember
  float xscale = 1.0f, yscale = 1.0f;
  glfwGetWindowContentScale(window, &xscale, &yscale);
  auto app = std::make_unique<AppState>(session);
  app->fonts = gui::load_fonts(std::max(1.0f, xscale));
  gui::apply_theme();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  // Session messages go to the log panel (errors in red) as well as where they went before.
  MessageSink previous_sink = session.set_sink([&app, &previous_sink](const std::string& m) {
    if (app) app->message(m, true);
    if (previous_sink) previous_sink(m);
  });

  std::unique_ptr<gui::ScriptRunner> runner;
  if (options.has_script) runner = std::make_unique<gui::ScriptRunner>(options.script, options.script_path);
  else if (options.render_on_open) app->perform(Action::Render);

  int exit_code = 0;
  bool script_done = false;
  while (!glfwWindowShouldClose(window)) {
    glfwWaitEventsTimeout(runner && !script_done ? 0.004 : 0.03);
    if (session.update_frame(app->frame)) app->composite_dirty = true;
    if (options.engine_messages)
      for (const std::string& m : options.engine_messages->take()) app->engine_message(m);
    if (runner && !script_done) {
      const auto status = runner->tick(*app);
      if (status == gui::ScriptRunner::Status::Failed) {
        errors(runner->error());
        exit_code = 1;
        break;
      }
      if (status == gui::ScriptRunner::Status::Quit) break;
      if (status == gui::ScriptRunner::Status::Done) {
        script_done = true;
        if (options.exit_after_script) break;
      }
    }
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::PushFont(app->fonts.ui);
    if (!runner || script_done) handle_keys(*app);
    int w = 0, h = 0;
    glfwGetWindowSize(window, &w, &h);
    layout_and_draw(*app, w, h);
    ImGui::PopFont();
    ImGui::Render();
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    glViewport(0, 0, fw, fh);
    glClearColor(0.08f, 0.085f, 0.095f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (runner) {
      if (auto path = runner->take_screenshot_request()) {
        std::string error;
        const bool ok = save_screenshot(fw, fh, *path, error);
        runner->screenshot_result(ok, error);
        if (ok) app->message("screenshot " + *path, false);
      }
    }
    glfwSwapBuffers(window);
  }
  session.set_sink(previous_sink);
  app.reset();  // textures go before the context
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace buffy::viewer
