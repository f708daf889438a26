// viewer_gui_selftest SCRIPT: the real viewer window over the synthetic engine, driven by SCRIPT.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "synthetic_engine.h"
#include "viewer/viewer_app.h"

int main(int argc, char** argv) {
  using namespace buffy::viewer;
  if (argc != 2) {
    fmt::print(stderr, "usage: viewer_gui_selftest SCRIPT\n");
    return 2;
  }
  auto print = [](const std::string& m) { fmt::print(stderr, "{}\n", m); };
  std::ifstream in(argv[1], std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::string error;
  auto commands = parse_script(text.str(), argv[1], error);
  if (!commands) {
    print(error);
    return 1;
  }
  ViewerOptions options;
  options.script = std::move(*commands);
  options.script_path = argv[1];
  options.has_script = true;
  options.exit_after_script = true;
  DebugSession session(make_synthetic_engine(), print);
  if (!session.open("synthetic.rib")) return 1;
  return run_viewer(session, options, print);
}
