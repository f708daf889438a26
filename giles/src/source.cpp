// Source texts and the physical -> presumed location mapping (see source.h).
#include "source.h"

#include <algorithm>

namespace giles {

SourceManager::SourceManager() { files_.push_back(std::make_unique<File>()); }

uint32_t SourceManager::add(std::string name, std::string text) {
  auto f = std::make_unique<File>();
  f->name = std::move(name);
  f->text = std::move(text);
  f->line_starts.push_back(0);
  for (uint32_t i = 0; i < f->text.size(); ++i)
    if (f->text[i] == '\n') f->line_starts.push_back(i + 1);
  files_.push_back(std::move(f));
  return static_cast<uint32_t>(files_.size() - 1);
}

void SourceManager::add_line_directive(uint32_t file, uint32_t at, uint32_t presumed_next,
                                       std::string name) {
  if (file == 0 || file >= files_.size()) return;
  auto& f = *files_[file];
  if (name.empty()) name = f.directives.empty() ? f.name : f.directives.back().name;
  f.directives.push_back({at, presumed_next, std::move(name)});
}

PresumedLoc SourceManager::presumed(SourceLoc loc) const {
  if (loc.file == 0 || loc.file >= files_.size()) return {"<unknown>", 0, 0};
  const File& f = *files_[loc.file];
  PresumedLoc p{f.name, static_cast<int>(loc.line), static_cast<int>(loc.col)};
  // Directives are recorded in increasing physical order; the last one before loc applies.
  auto it = std::upper_bound(f.directives.begin(), f.directives.end(), loc.line,
                             [](uint32_t line, const LineDirective& d) { return line <= d.after; });
  if (it != f.directives.begin()) {
    const LineDirective& d = *std::prev(it);
    p.file = d.name;
    p.line = static_cast<int>(d.presumed_next + (loc.line - d.after - 1));
  }
  return p;
}

std::string_view SourceManager::line_text(SourceLoc loc) const {
  if (loc.file == 0 || loc.file >= files_.size()) return {};
  const File& f = *files_[loc.file];
  if (loc.line == 0 || loc.line > f.line_starts.size()) return {};
  size_t b = f.line_starts[loc.line - 1];
  size_t e = f.text.find('\n', b);
  if (e == std::string::npos) e = f.text.size();
  if (e > b && f.text[e - 1] == '\r') --e;
  return std::string_view(f.text).substr(b, e - b);
}

}  // namespace giles
