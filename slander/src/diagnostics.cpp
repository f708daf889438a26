// Formatting of slander diagnostics (the project's one error format).
#include "slander/diagnostics.h"

namespace slander {

std::string format_diagnostic(const Diagnostic& d) {
  std::string out;
  out += d.loc.file.empty() ? std::string("<input>") : d.loc.file;
  out += ':' + std::to_string(d.loc.line) + ':' + std::to_string(d.loc.col) + ": ";
  out += d.severity == Severity::Error ? "error: " : d.severity == Severity::Warning ? "warning: " : "info: ";
  out += d.message;
  out += '\n';
  if (!d.source_line.empty()) {
    out += d.source_line;
    out += '\n';
    if (d.caret_col > 0) {
      for (int i = 1; i < d.caret_col && i <= static_cast<int>(d.source_line.size()); ++i)
        out += d.source_line[i - 1] == '\t' ? '\t' : ' ';
      out += "^\n";
    }
  }
  return out;
}

std::string CollectingSink::text() const {
  std::string s;
  for (const auto& d : diagnostics) s += format_diagnostic(d);
  return s;
}

int CollectingSink::errors() const {
  int n = 0;
  for (const auto& d : diagnostics) n += d.severity == Severity::Error;
  return n;
}

}  // namespace slander
