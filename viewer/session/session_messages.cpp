// The session's diagnostic text (session_messages.h).
#include "session_messages.h"

#include <fmt/format.h>

namespace buffy::viewer {

void trim_newlines(std::string& text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
}

void MessageCollector::report(const slander::Diagnostic& d) {
  std::string text = slander::format_diagnostic(d);
  trim_newlines(text);
  std::lock_guard lock(mutex_);
  if (seen_.insert(text).second) messages_.push_back(std::move(text));
}

std::string MessageCollector::take() {
  std::lock_guard lock(mutex_);
  std::string out = fmt::format("{}", fmt::join(messages_, "\n"));
  messages_.clear();
  seen_.clear();
  return out;
}

CompileError compile_error(const giles::Diagnostic& d) {
  std::string text = giles::format_diagnostic(d);
  trim_newlines(text);
  return CompileError{d.loc.line, d.loc.col, text};
}

}  // namespace buffy::viewer
