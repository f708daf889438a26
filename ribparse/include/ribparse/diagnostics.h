// Diagnostics of the RIB parser: where something is (SourceLoc), what went wrong (Diagnostic),
// where reports go (DiagnosticSink, injected by the caller), and the one text format used
// everywhere: `file:line:col: error: message`, then the source line and a caret line.
// The library never prints; it hands each Diagnostic to the sink and carries on.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ribparse {

// A position in a RIB file. `file` points into a process-wide pool of interned file names
// (see intern_file_name), so a SourceLoc can be copied and stored cheaply and stays valid for
// the life of the program. line and col are 1-based; 0 means unknown.
struct SourceLoc {
  std::string_view file;
  int line = 0;
  int col = 0;
};

// Returns a stable view of `name` (the same view for equal names), valid until program exit.
std::string_view intern_file_name(std::string_view name);

enum class Severity { Info, Warning, Error, Severe };

// RenderMan error codes (RISpec App. C.1, ri.h RIE_*), carried by each diagnostic.
enum class ErrorCode {
  NoError = 0,
  NoMem = 1,
  System = 2,
  NoFile = 3,
  BadFile = 4,
  Version = 5,
  Incapable = 11,
  Unimplement = 12,
  Limit = 13,
  Bug = 14,
  NotStarted = 23,
  Nesting = 24,
  NotOptions = 25,
  NotAttribs = 26,
  NotPrims = 27,
  IllState = 28,
  BadMotion = 29,
  BadSolid = 30,
  BadToken = 41,
  Range = 42,
  Consistency = 43,
  BadHandle = 44,
  NoShader = 45,
  MissingData = 46,
  Syntax = 47,
  Math = 61,
};

struct Diagnostic {
  SourceLoc loc;
  Severity severity = Severity::Error;
  ErrorCode code = ErrorCode::NoError;
  std::string message;
  std::string source_line;  // the text of loc.line (control bytes shown as '?'), may be empty
  int caret_col = 0;        // 1-based column of the caret within source_line (0: no caret)
};

// "info", "warning", "error", "fatal error".
std::string_view severity_name(Severity s);

// The exact text of a diagnostic:
//   file:line:col: error: message\n
//   <source line>\n
//   <spaces (tabs kept)>^\n
// The last two lines are omitted when the source line is unknown; ":line:col" is omitted when
// the line is unknown (0), e.g. for a file that cannot be opened.
std::string format_diagnostic(const Diagnostic& d);

class DiagnosticSink {
 public:
  virtual ~DiagnosticSink();
  virtual void report(const Diagnostic& d) = 0;
};

// Keeps every diagnostic (tests, tools that post-process them).
class CollectingSink : public DiagnosticSink {
 public:
  void report(const Diagnostic& d) override { diagnostics.push_back(d); }
  // All diagnostics formatted and concatenated.
  std::string text() const;
  size_t count(Severity s) const;
  std::vector<Diagnostic> diagnostics;
};

}  // namespace ribparse
