// buffy disasm FILE.slc: loads a compiled shader with the VM's loader (so every load error is
// shown exactly as the renderer would report it) and prints the readable listing.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "command.h"
#include "slander/program.h"

namespace buffy::cmd_disasm {
namespace {

class StderrSink : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override {
    std::fputs(slander::format_diagnostic(d).c_str(), stderr);
  }
};

buffy::CommandRegistration reg{"disasm", "Print a compiled shader (.slc) readably", [](CLI::App& sub) {
  auto file = std::make_shared<std::string>();
  sub.add_option("file", *file, "the .slc file")->required();
  return std::function<int()>([file] {
    StderrSink sink;
    auto prog = slander::load_slc_file(*file, sink);
    if (!prog) return 1;
    std::fputs(prog->disassemble().c_str(), stdout);
    return 0;
  });
}};

}  // namespace
}  // namespace buffy::cmd_disasm
