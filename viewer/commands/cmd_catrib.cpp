// `buffy catrib FILE...`: parses RIB (ASCII, binary or gzip) and writes it back to stdout as
// normalized ASCII RIB (or binary with --binary). Where a request may stand is checked only
// with --strict (archive fragments print as they are). ReadArchive is kept as a request unless
// --expand inlines the archives. Diagnostics go to stderr; the exit code is 1 when any error
// was reported. The files are parsed as one stream, like the renderer would.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <iterator>
#include <memory>

#include "command.h"
#include "ribparse/parser.h"
#include "ribparse/rib_writer.h"

namespace buffy::cmd_catrib {
namespace {

class StderrSink : public ribparse::DiagnosticSink {
 public:
  void report(const ribparse::Diagnostic& d) override {
    std::string text = ribparse::format_diagnostic(d);
    std::fwrite(text.data(), 1, text.size(), stderr);
  }
};

struct CatribArgs {
  std::vector<std::string> files;
  std::vector<std::string> search_path;
  bool binary = false;
  bool expand = false;
  std::string error_mode = "print";
  bool strict = false;
};

int run_catrib(const CatribArgs& args) {
  std::ios::sync_with_stdio(false);
  ribparse::WriterOptions wopt;
  wopt.binary = args.binary;
  ribparse::RibWriter writer(std::cout, wopt);
  StderrSink sink;
  ribparse::ParseOptions popt;
  popt.expand_archives = args.expand;
  popt.archive_search_path = args.search_path;
  // Without --strict a file is printed wherever its requests stand (an archive fragment has
  // no WorldBegin); block pairing is always checked.
  popt.check_scope = args.strict;
  popt.strict = args.strict;
  popt.mode = args.error_mode == "ignore"  ? ribparse::ErrorMode::Ignore
              : args.error_mode == "abort" ? ribparse::ErrorMode::Abort
                                           : ribparse::ErrorMode::Print;
  ribparse::Parser parser(writer, sink, popt);
  for (const std::string& f : args.files) {
    if (f == "-") {
      std::string data((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
      parser.parse_string(data, "<stdin>");
    } else {
      parser.parse_file(f);
    }
  }
  bool ok = parser.finish();
  writer.flush();
  return ok && parser.error_count() == 0 ? 0 : 1;
}

buffy::CommandRegistration reg{
    "catrib", "Parse RIB files and write them to stdout as normalized RIB",
    [](CLI::App& sub) {
      auto args = std::make_shared<CatribArgs>();
      sub.add_option("files", args->files, "RIB files (ASCII, binary or gzip; '-' for stdin)")
          ->required();
      sub.add_flag("--binary", args->binary, "write binary RIB (RISpec App. C.2 encoding)");
      sub.add_flag("--expand", args->expand, "inline ReadArchive and ArchiveBegin/End archives");
      sub.add_option("-I,--archive-path", args->search_path,
                     "directory searched by ReadArchive (repeatable)");
      sub.add_flag("--strict", args->strict,
                   "check where each request may stand (RISpec block rules) as errors");
      sub.add_option("--errors", args->error_mode, "error handler: ignore, print or abort")
          ->check(CLI::IsMember({"ignore", "print", "abort"}));
      return std::function<int()>([args] { return run_catrib(*args); });
    }};

}  // namespace
}  // namespace buffy::cmd_catrib
