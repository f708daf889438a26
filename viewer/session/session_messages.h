// Diagnostics as the session shows them: formatted with file:line:col and the caret, trailing
// newlines trimmed. MessageCollector gathers slander's (shader loads, the VM, an image job) for
// the engine to take and pass on; compile_error turns a giles error into a CompileError.
#pragma once

#include <giles/compiler.h>
#include <slander/diagnostics.h>
#include <slander/shared_textures.h>

#include <mutex>
#include <string>
#include <unordered_set>
#include <vector>

#include "viewer/debug_session.h"

namespace buffy::viewer {

void trim_newlines(std::string& text);

// Thread-safe: an image job's tiles report from its worker while the session takes.
// Each grid's (or tile's) VM warns once, so a run over many grids repeats its warnings: a
// message identical to one since the last take is dropped.
class MessageCollector : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override;
  // The distinct messages since the last take, one a line, in the order they came.
  std::string take();

 private:
  std::mutex mutex_;
  std::vector<std::string> messages_;
  std::unordered_set<std::string> seen_;
};

// Runs a stretch of the debug run (`run`: a step, a run to a value range) with this thread's
// texture warnings going to `collector` (which also holds the VM's run-time warnings), then
// passes what it collected to `sink`. Returns what `run` returns.
template <class Run>
auto with_vm_messages(MessageCollector& collector, const MessageSink& sink, Run&& run) {
  slander::DiagnosticSink* previous = slander::set_thread_texture_sink(&collector);
  auto result = run();
  slander::set_thread_texture_sink(previous);
  const std::string messages = collector.take();
  if (!messages.empty() && sink) sink(messages);
  return result;
}

CompileError compile_error(const giles::Diagnostic& d);

}  // namespace buffy::viewer
