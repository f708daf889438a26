// `buffy view DOCUMENT [--script FILE]`: the viewer/debugger. DOCUMENT is a RIB scene, or an
// .sl shader shown on a preview sphere. With --script the real window is driven by the script
// (see viewer/script.h) and the exit code says whether every command succeeded.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "command.h"
#include "viewer/debug_session.h"
#include "viewer/scene_engine.h"
#include "viewer/script.h"
#include "viewer/viewer_app.h"

namespace {

struct ViewArgs {
  std::string document;
  std::string script;
  int width = 1280;
  int height = 800;
  bool exit_after_script = false;
};

int run_view(const ViewArgs& args) {
  using namespace buffy::viewer;
  auto print_error = [](const std::string& m) {
    fmt::print(stderr, "{}{}", m, !m.empty() && m.back() == '\n' ? "" : "\n");
  };
  ViewerOptions options;
  options.width = args.width;
  options.height = args.height;
  options.exit_after_script = args.exit_after_script;
  if (!args.script.empty()) {
    std::ifstream in(args.script, std::ios::binary);
    if (!in) {
      print_error(fmt::format("buffy view: cannot read script {}", args.script));
      return 1;
    }
    std::stringstream text;
    text << in.rdbuf();
    std::string error;
    auto commands = parse_script(text.str(), args.script, error);
    if (!commands) {
      print_error(error);
      return 1;
    }
    options.script = std::move(*commands);
    options.script_path = args.script;
    options.has_script = true;
  }
  std::unique_ptr<SessionEngine> engine = make_scene_engine(print_error);
  if (!engine) {
    print_error("buffy view: this build has no renderer (dice, slander, giles and ribparse are needed)");
    return 1;
  }
  DebugSession session(std::move(engine), print_error);
  if (!session.open(args.document)) return 1;
  return run_viewer(session, options, print_error);
}

buffy::CommandRegistration reg{
    "view", "open the viewer and shader debugger on a RIB scene or an SL shader",
    [](CLI::App& sub) {
      auto args = std::make_shared<ViewArgs>();
      sub.add_option("document", args->document, "a RIB scene, or an .sl shader (shown on a sphere)")
          ->required();
      sub.add_option("--script", args->script,
                     "drive the window with a script: render, pick X Y, break LINE, continue, step, "
                     "stepi, next, finish, inspect VAR, screenshot PATH, state PATH, quit, ...");
      sub.add_option("--width", args->width, "window width")->check(CLI::Range(320, 8192));
      sub.add_option("--height", args->height, "window height")->check(CLI::Range(240, 8192));
      sub.add_flag("--exit-after-script", args->exit_after_script,
                   "close the window when the script ends (even without `quit`)");
      return std::function<int()>([args] { return run_view(*args); });
    }};

}  // namespace
