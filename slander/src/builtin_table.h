// The rows of builtins.def parsed once: name, return code, argument codes, flags, mangled id.
// Used by the loader (operand validation of `call`) and by the kernel registry (one kernel per
// row; a test checks every row has one).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace slander::detail {

enum BuiltinFlag : int {
#define BUILTIN_FLAG(name, bit) name = 1 << bit,
#include "slander/builtins.def"
#undef BUILTIN_FLAG
};

struct ArgCode {
  char code = 'f';  // f p v n c m s a
  bool array = false;
  bool output = false;
};

enum class ArgTail { None, Repeat, TokVal, Any };

struct BuiltinRow {
  std::string name, ret, args, id;
  int flags = 0;
  std::vector<ArgCode> fixed;
  ArgTail tail = ArgTail::None;
  bool has_result() const { return ret != "x"; }
};

const std::vector<BuiltinRow>& builtin_rows();
int find_builtin(std::string_view id);  // -1 if unknown
std::string mangle_builtin(std::string_view name, std::string_view ret, std::string_view args);

}  // namespace slander::detail
