// Helpers shared by the giles tests: reading files, listing a folder, compiling inline source.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "giles/compiler.h"

namespace giles_test {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Sorted file names (not paths) in `dir` ending in `ext`.
inline std::vector<std::string> list_files(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ext) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

inline giles::Result compile(const std::string& src, giles::Options o = {}) {
  return giles::Compiler(o).compile_buffer(src, "test.sl");
}

// Wraps a statement list in a surface shader.
inline giles::Result compile_body(const std::string& body, giles::Options o = {}) {
  return compile("surface t() {\n" + body + "\n}\n", o);
}

inline bool has_line(const std::string& text, const std::string& line) {
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l))
    if (l == line) return true;
  return false;
}

}  // namespace giles_test
