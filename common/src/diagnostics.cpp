// Diagnostics: interned file names, the one error text format, and the standard sinks.
#include "buffy/diagnostics.h"

#include <cstdio>
#include <mutex>
#include <set>

namespace buffy {

std::string_view intern_file_name(std::string_view name) {
  // Names live in a never-freed set so that every SourceLoc stays valid.
  static std::mutex mutex;
  static auto* pool = new std::set<std::string, std::less<>>();
  std::lock_guard<std::mutex> lock(mutex);
  auto it = pool->find(name);
  if (it == pool->end()) it = pool->emplace(name).first;
  return *it;
}

std::string_view severity_name(Severity s) {
  switch (s) {
    case Severity::Note: return "note";
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
    case Severity::Severe: return "fatal error";
  }
  return "error";
}

std::string printable_source_line(std::string_view line, size_t max_len) {
  if (line.size() > max_len) line = line.substr(0, max_len);
  std::string out;
  out.reserve(line.size());
  for (char c : line) out += (static_cast<unsigned char>(c) < 32 && c != '\t') ? '?' : c;
  return out;
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string out;
  out.reserve(d.loc.file.size() + d.message.size() + 2 * d.source_line.size() + 48);  // one allocation
  out += d.loc.file.empty() ? std::string_view("<input>") : d.loc.file;
  if (d.loc.line > 0) {
    out += ':';
    out += std::to_string(d.loc.line);
    out += ':';
    out += std::to_string(d.loc.col);
  }
  out += ": ";
  out += severity_name(d.severity);
  out += ": ";
  out += d.message;
  out += '\n';
  if (d.loc.line > 0 && (!d.source_line.empty() || d.caret_col > 0)) {
    out += d.source_line;
    out += '\n';
    if (d.caret_col > 0) {
      for (int i = 0; i + 1 < d.caret_col && i < static_cast<int>(d.source_line.size()); ++i)
        out += d.source_line[static_cast<size_t>(i)] == '\t' ? '\t' : ' ';
      out += "^\n";
    }
  }
  return out;
}

DiagnosticSink::~DiagnosticSink() = default;

std::string CollectingSink::text() const {
  std::string out;
  for (const auto& d : diagnostics) out += format_diagnostic(d);
  return out;
}

size_t CollectingSink::count(Severity s) const {
  size_t n = 0;
  for (const auto& d : diagnostics) n += d.severity == s;
  return n;
}

void StderrSink::report(const Diagnostic& d) { std::fputs(format_diagnostic(d).c_str(), stderr); }

}  // namespace buffy
