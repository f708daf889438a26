// `buffy view DOCUMENT [--script FILE]`: the viewer/debugger. DOCUMENT is a RIB scene, or an
// .sl shader shown on a preview sphere. With --script the real window is driven by the script
// (see viewer/script.h) and the exit code says whether every command succeeded.
// `buffy view --image SHADER.sl|.slc -i A.exr [-i name=B.png] [--param NAME VALUE] [--res WxH]`
// debugs an image shader as `buffy imgshade` runs it (viewer/image_engine.h).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <memory>

#include "buffy/read_file.h"
#include "command.h"
#include "imgshade/image_shade.h"
#include "viewer/debug_session.h"
#include "viewer/image_engine.h"
#include "viewer/scene_engine.h"
#include "viewer/script.h"
#include "viewer/viewer_app.h"

namespace buffy::cmd_view {
namespace {

struct ViewArgs {
  std::string document;
  std::string script;
  int width = 1280;
  int height = 800;
  bool exit_after_script = false;
  // --image: an image shader over inputs instead of a scene.
  std::string image, res;
  std::vector<std::string> inputs, includes;
  std::vector<std::pair<std::string, std::string>> params;
  int tile = 32;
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
    std::string text, error;
    if (!buffy::read_file(args.script, &text)) {
      print_error(fmt::format("buffy view: cannot read script {}", args.script));
      return 1;
    }
    auto commands = parse_script(text, args.script, error);
    if (!commands) {
      print_error(error);
      return 1;
    }
    options.script = std::move(*commands);
    options.script_path = args.script;
    options.has_script = true;
  }
  if (args.image.empty() == args.document.empty()) {
    print_error("buffy view: give a document (a RIB scene or an .sl shader) or --image SHADER");
    return 1;
  }
  if (args.image.empty() && (!args.inputs.empty() || !args.params.empty() || !args.res.empty())) {
    print_error("buffy view: -i, --param and --res go with --image SHADER");
    return 1;
  }
  // The engine's messages go to stderr and, through the queue, to the window's log panel.
  options.engine_messages = std::make_shared<MessageQueue>();
  auto engine_sink = [queue = options.engine_messages, print_error](const std::string& m) {
    print_error(m);
    queue->push(m);
  };
  std::unique_ptr<SessionEngine> engine;
  if (!args.image.empty()) {
    ImageDebugOptions image;
    image.inputs = args.inputs;
    image.params = args.params;
    image.tile = args.tile;
    image.include_paths = args.includes;
    if (!args.res.empty() && !imgshade::parse_resolution(args.res, image.xres, image.yres)) {
      print_error(fmt::format("buffy view: --res wants WxH, got '{}'", args.res));
      return 1;
    }
    engine = make_image_engine(std::move(image), engine_sink);
  } else {
    engine = make_scene_engine(engine_sink);
  }
  if (!engine) {
    print_error("buffy view: this build has no renderer (dice, slander, giles and ribparse are needed)");
    return 1;
  }
  DebugSession session(std::move(engine), print_error);
  if (!session.open(args.image.empty() ? args.document : args.image)) return 1;
  return run_viewer(session, options, print_error);
}

buffy::CommandRegistration reg{
    "view", "open the viewer and shader debugger on a RIB scene or an SL shader",
    [](CLI::App& sub) {
      auto args = std::make_shared<ViewArgs>();
      sub.add_option("document", args->document, "a RIB scene, or an .sl shader (shown on a sphere)");
      sub.add_option("--image", args->image,
                     "debug an image shader (.sl or .slc, surface or imager) over the -i inputs, as "
                     "`buffy imgshade` runs it");
      sub.add_option("-i,--input", args->inputs, "with --image: [NAME=]FILE input image (texture in0, in1, ...)");
      sub.add_option("--param", args->params, "with --image: NAME VALUE (numbers separated by commas for triples)");
      sub.add_option("--res", args->res, "with --image: WxH output size (default: the first input's)");
      sub.add_option("--tile", args->tile, "with --image: tile edge in pixels (one grid per tile)")
          ->check(CLI::Range(1, 4096));
      sub.add_option("-I", args->includes, "with --image: include path for .sl sources");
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
}  // namespace buffy::cmd_view
