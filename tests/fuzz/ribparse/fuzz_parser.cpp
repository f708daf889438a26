// The parser's fuzz entry point: any bytes go through the whole parser (ASCII, binary, gzip)
// into a RibWriter, and the written text through it again. The normal form must be a fixed
// point: a clean input's output reads back to the same text, and any output does after one
// more pass (an input that stops at its error limit leaves its blocks open, as an abort does,
// so only its second pass is final). A crash, hang, sanitizer report or abort() is a bug.
#include <cstdint>
#include <cstdlib>
#include <sstream>

#include "ribparse/parser.h"
#include "ribparse/rib_writer.h"

namespace {

class NullSink : public ribparse::DiagnosticSink {
 public:
  void report(const ribparse::Diagnostic& d) override {
    // Formatting must never fail either. The first diagnostics of a pass are formatted (every
    // error kind reaches the formatter that way); the rest of a long run of errors is not, to keep
    // the executions fast.
    if (formatted_ >= 20) return;
    ++formatted_;
    volatile size_t n = ribparse::format_diagnostic(d).size();
    (void)n;
  }

 private:
  int formatted_ = 0;
};

std::string write(std::string_view data, bool* ok) {
  ribparse::ParseOptions o;
  o.expand_archives = false;          // no file system access from fuzz inputs
  o.max_file_bytes = size_t(8) << 20;  // bounded memory per input
  o.max_array_values = size_t(1) << 20;
  o.max_string_bytes = size_t(1) << 20;
  o.max_errors = 200;
  std::ostringstream os;
  NullSink sink;
  {
    ribparse::RibWriter writer(os);
    ribparse::Parser parser(writer, sink, o);
    parser.parse_string(data, "fuzz.rib");
    *ok = parser.finish();
  }
  return os.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bool ok1 = false, ok2 = false, ok3 = false;
  std::string first = write(std::string_view(reinterpret_cast<const char*>(data), size), &ok1);
  std::string second = write(first, &ok2);
  if (ok1 && second != first) std::abort();
  if (second == first) return 0;  // write() is deterministic: a third pass would repeat the second
  std::string third = write(second, &ok3);
  if (third != second) std::abort();
  return 0;
}
