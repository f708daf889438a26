// The .slc lexical form of a string literal (docs/bytecode.md, "Lexical rules"): double quotes,
// with \" \\ \n \t escaped. One function for everything that writes .slc text or shows its
// strings: giles' writer and lowering, `giles --info`, slander's disassembly.
#pragma once

#include <string>
#include <string_view>

namespace slander {

inline std::string slc_quote(std::string_view s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += "\\\"";
    else if (c == '\\') o += "\\\\";
    else if (c == '\n') o += "\\n";
    else if (c == '\t') o += "\\t";
    else o += c;
  }
  return o + "\"";
}

}  // namespace slander
