// slander's diagnostics: a location in a .slc or .sl file, one message, and the sink the caller
// injects. The library never prints: the loader and the VM hand every error, warning and
// runtime fault report to the sink. The text format is the project's:
//   file:line:col: error: message
//   <source line>
//   <spaces>^
#pragma once

#include <string>
#include <vector>

namespace slander {

struct SourceLoc {
  std::string file;
  int line = 0;  // 1-based; 0 = unknown
  int col = 0;
};

enum class Severity { Info, Warning, Error };

struct Diagnostic {
  SourceLoc loc;
  Severity severity = Severity::Error;
  std::string message;
  std::string source_line;  // may be empty
  int caret_col = 0;        // 1-based, 0 = no caret
};

// The exact text above (the last two lines only when source_line is known), ending in '\n'.
std::string format_diagnostic(const Diagnostic& d);

class DiagnosticSink {
 public:
  virtual ~DiagnosticSink() = default;
  virtual void report(const Diagnostic& d) = 0;
};

// Keeps every diagnostic (tests, tools).
class CollectingSink : public DiagnosticSink {
 public:
  void report(const Diagnostic& d) override { diagnostics.push_back(d); }
  std::string text() const;
  int errors() const;
  std::vector<Diagnostic> diagnostics;
};

// Drops everything (normal rendering when the caller does not care).
class NullSink : public DiagnosticSink {
 public:
  void report(const Diagnostic&) override {}
};

}  // namespace slander
