// Diagnostic text format and the per-compilation DiagEngine (see diag_engine.h).
#include <string>

#include "diag_engine.h"
#include "giles/diagnostic.h"

namespace giles {

const char* severity_name(Severity s) {
  switch (s) {
    case Severity::Note: return "note";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "error";
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string out = d.file;
  if (d.line > 0) out += ":" + std::to_string(d.line) + ":" + std::to_string(d.col);
  out += ": ";
  out += severity_name(d.severity);
  out += ": " + d.message + "\n";
  if (d.line > 0 && d.caret_col > 0) {
    out += d.source_line + "\n";
    std::string pad;
    for (int i = 0; i + 1 < d.caret_col && i < static_cast<int>(d.source_line.size()); ++i)
      pad += d.source_line[static_cast<size_t>(i)] == '\t' ? '\t' : ' ';
    out += pad + "^\n";
  }
  return out;
}

void DiagEngine::file_error(const std::string& file, std::string msg) {
  if (muted_) return;
  Diagnostic d;
  d.file = file;
  d.message = std::move(msg);
  ++errors_;
  diags_.push_back(d);
  if (opts_.sink) opts_.sink(d);
}

void DiagEngine::report(Severity sev, SourceLoc loc, std::string msg) {
  if (muted_) return;
  if (sev == Severity::Warning && !opts_.warnings) return;
  if (sev == Severity::Warning && opts_.warnings_as_errors) sev = Severity::Error;
  if (sev == Severity::Error && errors_ >= opts_.max_errors) return;
  if (!seen_.insert({loc.file, loc.line, loc.col, msg}).second) return;
  Diagnostic d;
  d.severity = sev;
  PresumedLoc p = sm_.presumed(loc);
  d.file = std::string(p.file);
  d.line = p.line;
  d.col = p.col;
  d.message = std::move(msg);
  std::string_view text = sm_.line_text(loc);
  for (char c : text) d.source_line += (static_cast<unsigned char>(c) < 32 && c != '\t') ? '?' : c;
  d.caret_col = loc.valid() ? static_cast<int>(loc.col) : 0;
  if (sev == Severity::Error) ++errors_;
  diags_.push_back(d);
  if (opts_.sink) opts_.sink(d);
  if (sev == Severity::Error && errors_ == opts_.max_errors) {
    Diagnostic stop;
    stop.severity = Severity::Note;
    stop.file = d.file;
    stop.message = "too many errors, stopping";
    diags_.push_back(stop);
    if (opts_.sink) opts_.sink(stop);
  }
}

}  // namespace giles
