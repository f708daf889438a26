// Source files of one compilation and the mapping from a physical position (file index, line,
// column) to the presumed one the user sees (after #line). Every token and AST node carries a
// compact SourceLoc into this manager; diagnostics and the .slc line table resolve it here.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace giles {

struct SourceLoc {
  uint32_t file = 0;  // index into SourceManager (0 = none)
  uint32_t line = 0;  // physical 1-based line
  uint32_t col = 0;   // 1-based column
  bool valid() const { return file != 0; }
};

struct PresumedLoc {
  std::string_view file;
  int line = 0;
  int col = 0;
};

class SourceManager {
 public:
  SourceManager();
  // Registers a file's text; returns its index (>= 1).
  uint32_t add(std::string name, std::string text);
  const std::string& name(uint32_t file) const { return files_[file]->name; }
  const std::string& text(uint32_t file) const { return files_[file]->text; }
  // `#line N "name"` seen on physical line `at`: the following line is presumed N in `name`.
  void add_line_directive(uint32_t file, uint32_t at, uint32_t presumed_next, std::string name);
  PresumedLoc presumed(SourceLoc loc) const;
  // The physical source line of loc, without its newline.
  std::string_view line_text(SourceLoc loc) const;
  size_t file_count() const { return files_.size(); }

 private:
  struct LineDirective {
    uint32_t after;  // applies to physical lines > after
    uint32_t presumed_next;
    std::string name;
  };
  struct File {
    std::string name;
    std::string text;
    std::vector<uint32_t> line_starts;
    std::vector<LineDirective> directives;
  };
  std::vector<std::unique_ptr<File>> files_;
};

}  // namespace giles
