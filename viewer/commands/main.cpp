// buffy: one executable, many subcommands (see command.h). Exit codes come from the subcommand.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>

#include "command.h"

namespace buffy {
std::vector<CommandInfo>& command_registry() {
  static std::vector<CommandInfo> registry;
  return registry;
}
}  // namespace buffy

int main(int argc, char** argv) {
  CLI::App app{"buffy: a RenderMan shader development environment"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "buffy 0.1");
  auto& registry = buffy::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::map<CLI::App*, std::function<int()>> runs;
  for (auto& command : registry) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    runs[sub] = command.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (auto& [sub, run] : runs)
    if (sub->parsed()) return run();
  return 1;
}
