// Collects the diagnostics of one compilation: resolves SourceLocs through the SourceManager,
// formats the caret line, de-duplicates (inlined function bodies are checked once per call
// site), forwards to the caller's sink, and counts errors so the compiler can stop early.
#pragma once

#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "giles/compiler.h"
#include "source.h"

namespace giles {

class DiagEngine {
 public:
  DiagEngine(const SourceManager& sm, const Options& opts) : sm_(sm), opts_(opts) {}
  void error(SourceLoc loc, std::string msg) { report(Severity::Error, loc, std::move(msg)); }
  void warning(SourceLoc loc, std::string msg) { report(Severity::Warning, loc, std::move(msg)); }
  void note(SourceLoc loc, std::string msg) { report(Severity::Note, loc, std::move(msg)); }
  // A diagnostic about a file as a whole (no line).
  void file_error(const std::string& file, std::string msg);
  void report(Severity sev, SourceLoc loc, std::string msg);

  int error_count() const { return errors_; }
  bool too_many_errors() const { return errors_ >= opts_.max_errors; }
  std::vector<Diagnostic>& diagnostics() { return diags_; }

  // While muted, reports are dropped (used by speculative passes such as storage inference).
  void set_muted(bool m) { muted_ = m; }
  bool muted() const { return muted_; }

 private:
  const SourceManager& sm_;
  const Options& opts_;
  std::vector<Diagnostic> diags_;
  std::set<std::tuple<uint32_t, uint32_t, uint32_t, std::string>> seen_;
  int errors_ = 0;
  bool muted_ = false;
};

}  // namespace giles
