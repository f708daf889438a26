// Helpers for the ribparse tests: parse a RIB snippet and get back the normalized RIB the
// RibWriter makes of it, plus the formatted diagnostics.
#pragma once

#include <string>
#include <string_view>

#include "ribparse/parser.h"
#include "ribparse/rib_writer.h"

namespace ribtest {

struct Result {
  std::string out;    // RibWriter output
  std::string diags;  // formatted diagnostics
  bool ok = false;    // parse reported no error
  size_t errors = 0;
};

Result cat(std::string_view rib, const ribparse::ParseOptions& opts = {},
           const ribparse::WriterOptions& wopts = {}, std::string_view name = "test.rib");
// Just the output, asserting nothing.
inline std::string out(std::string_view rib) { return cat(rib).out; }

std::string gzip(std::string_view data);
std::string read_text(const std::string& path);
void write_text(const std::string& path, std::string_view text);
// A fresh empty directory under the system temp dir.
std::string temp_dir(const std::string& tag);

}  // namespace ribtest
