// Diagnostics as the session shows them: formatted with file:line:col and the caret, trailing
// newlines trimmed. MessageCollector gathers slander's (shader loads, the VM, an image job) for
// the engine to take and pass on; compile_error turns a giles error into a CompileError.
#pragma once

#include <giles/compiler.h>
#include <slander/diagnostics.h>

#include <mutex>
#include <string>
#include <vector>

#include "viewer/debug_session.h"

namespace buffy::viewer {

void trim_newlines(std::string& text);

// Thread-safe: an image job's tiles report from its worker while the session takes.
class MessageCollector : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override;
  // The messages so far, one a line; they are forgotten.
  std::string take();

 private:
  std::mutex mutex_;
  std::vector<std::string> messages_;
};

CompileError compile_error(const giles::Diagnostic& d);

}  // namespace buffy::viewer
