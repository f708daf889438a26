// Diagnostics of the SL compiler: one record per error/warning/note with its source position
// (already mapped back through #include, #line and macro expansions to the file the user wrote),
// and the one text format used everywhere in Buffy:
//   file:line:col: error: message
//   <the source line>
//   <spaces>^
// The library never prints: diagnostics go to the caller's sink and into the compile Result.
#pragma once

#include <functional>
#include <string>

namespace giles {

enum class Severity { Note, Warning, Error };

struct Diagnostic {
  Severity severity = Severity::Error;
  std::string file;         // presumed file name (after #line), as the user wrote it
  int line = 0;             // 1-based; 0 = no position (e.g. a file that cannot be opened)
  int col = 0;              // 1-based
  std::string message;
  std::string source_line;  // text of the physical line, empty when unknown
  int caret_col = 0;        // 1-based caret position within source_line (0 = no caret line)
};

// "note", "warning", "error".
const char* severity_name(Severity s);

// The exact text above, ending in '\n'. Without a position: "file: error: message\n".
std::string format_diagnostic(const Diagnostic& d);

using DiagnosticSink = std::function<void(const Diagnostic&)>;

}  // namespace giles
