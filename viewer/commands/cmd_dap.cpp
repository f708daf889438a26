// `buffy dap`: the Debug Adapter Protocol server on stdin/stdout (viewer/dap_server.h), for VS
// Code or any DAP client. The client's `launch` names the scene (RIB + object or pixel) or the
// shader (.sl on the preview sphere); messages from the session go out as `output` events.
#include <CLI/CLI.hpp>

#include <iostream>

#include "command.h"
#include "viewer/dap_server.h"
#include "viewer/scene_engine.h"

namespace buffy::cmd_dap {
namespace {

buffy::CommandRegistration reg{"dap", "Debug Adapter Protocol server on stdin/stdout (VS Code, any DAP client)",
                               [](CLI::App&) {
                                 return std::function<int()>([] {
                                   std::ios::sync_with_stdio(false);
                                   buffy::viewer::DapServer server(
                                       [](buffy::viewer::MessageSink sink) { return buffy::viewer::make_scene_engine(std::move(sink)); });
                                   return buffy::viewer::run_dap(std::cin, std::cout, server);
                                 });
                               }};

}  // namespace
}  // namespace buffy::cmd_dap
