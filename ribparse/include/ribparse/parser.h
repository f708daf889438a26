// The RIB parser: ASCII and binary RIB (RISpec 3.2.1 App. C), mixed freely, from gzip-compressed
// or plain files (detected by content). It checks each request (argument count and types, the
// block it is legal in, parameter list types and value counts) and calls an RiTarget; errors go
// to a DiagnosticSink in the `file:line:col: error: message` format, and parsing resumes at the
// next request (RenderMan's ErrorHandler semantics: ignore / print / abort).
//
//   bytes -> (gunzip) -> Lexer (tokens with file:line:col) -> request table (requests.def:
//   arguments, legal scopes) -> ParamList typing and class-count checks -> RiTarget
//
// A Parser keeps its state (Declare dictionary, block nesting, options read by IfBegin, the
// ErrorHandler mode) across several parse_file/parse_string calls, so files given in sequence
// behave as one stream.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ribparse/diagnostics.h"
#include "ribparse/ri_target.h"

namespace ribparse {

// RenderMan's error handlers: ignore errors (not reported; parse still fails), print them
// (report and go on with the next request), abort (report the first error and stop).
enum class ErrorMode { Ignore, Print, Abort };

struct ParseOptions {
  // Directories searched for ReadArchive (after the directory of the including file).
  // `Option "searchpath" "archive"` in the RIB replaces it ("&" stands for the previous path,
  // "@" for this default).
  std::vector<std::string> archive_search_path;
  ErrorMode mode = ErrorMode::Print;
  size_t max_archive_depth = 32;            // nested ReadArchive levels
  bool expand_archives = true;              // false: pass ReadArchive/ArchiveBegin on to the target
  size_t max_file_bytes = size_t(1) << 32;  // after decompression
  size_t max_array_values = size_t(1) << 28;  // values in one [ ] array
  size_t max_string_bytes = size_t(1) << 24;
  size_t max_errors = 1000;           // stop after this many errors (reported as one more)
  // Check where each request may stand (requests.def). Off for archive fragments read on their
  // own (catrib without --strict): block pairing is still checked.
  bool check_scope = true;
  // Lenient forms become errors: an option request inside the world block (otherwise a
  // warning, and the request is ignored).
  bool strict = false;
};

// Archive name resolution, shared by ReadArchive and Procedural "DelayedReadArchive": `name`
// (backslashes read as '/') is looked up in each directory of `search_path` (relative ones
// relative to `including_dir`), then in `including_dir`, then in the current folder; in each
// place as written, then with ".rib" added (or removed, when the name ends in ".rib").
// Returns the path found, or empty.
std::string find_archive(std::string_view name, const std::vector<std::string>& search_path,
                         std::string_view including_dir);
// A searchpath option value ("dir:&:@"; backslashes read as '/') as a list of directories:
// "&" stands for `previous`, "@" for `standard`.
std::vector<std::string> expand_search_path(std::string_view value,
                                            const std::vector<std::string>& previous,
                                            const std::vector<std::string>& standard);

class Parser {
 public:
  Parser(RiTarget& target, DiagnosticSink& sink, ParseOptions options = {});
  ~Parser();
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;

  // Parses one file (plain or gzip). Returns true when no error was found in it.
  bool parse_file(const std::string& path);
  // Parses text (ASCII or binary RIB bytes, or gzip data) named `name` in diagnostics.
  bool parse_string(std::string_view text, std::string_view name = "<string>");
  // Ends the stream: reports blocks left open (WorldBegin without WorldEnd, ...).
  // Returns true when the whole stream had no error.
  bool finish();

  size_t error_count() const;
  size_t warning_count() const;

  struct Impl;  // opaque (src/parser_impl.h)

 private:
  std::unique_ptr<Impl> impl_;
};

// One-shot helpers: a Parser over one input, finish() included.
bool parse_file(const std::string& path, RiTarget& target, DiagnosticSink& sink,
                const ParseOptions& options = {});
bool parse_string(std::string_view text, std::string_view name, RiTarget& target,
                  DiagnosticSink& sink, const ParseOptions& options = {});

}  // namespace ribparse
