// The buffy command line is a set of subcommands (render, view, shade, catrib, disasm, compare, ...).
// Each lives in its own viewer/commands/cmd_<name>.cpp and registers itself here with a static
// CommandRegistration; main.cpp builds the CLI11 app from the registry and runs the chosen one.
// A command's own helpers live in namespace buffy::cmd_<name> (inside an anonymous namespace):
// the command files are compiled as unity sources (CMakeLists.txt), several files to one
// translation unit, so file-local names such as StderrSink, Args or reg must not meet.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace buffy {

// Adds the subcommand's options to `sub` and returns the function that runs it (its exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandInfo {
  std::string name;
  std::string help;
  CommandSetup setup;
};

std::vector<CommandInfo>& command_registry();

struct CommandRegistration {
  CommandRegistration(std::string name, std::string help, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

}  // namespace buffy
