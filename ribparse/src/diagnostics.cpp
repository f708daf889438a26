// Diagnostics: interned file names, the one error text format, and the collecting sink.
#include "ribparse/diagnostics.h"

#include <memory>
#include <mutex>
#include <set>

namespace ribparse {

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
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
    case Severity::Severe: return "fatal error";
  }
  return "error";
}

std::string format_diagnostic(const Diagnostic& d) {
  std::string out;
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
  if (!d.source_line.empty()) {
    out += d.source_line;
    out += '\n';
    if (d.caret_col > 0) {
      for (int i = 0; i + 1 < d.caret_col && i < int(d.source_line.size()); ++i)
        out += d.source_line[size_t(i)] == '\t' ? '\t' : ' ';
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

}  // namespace ribparse
