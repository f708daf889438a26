// Parses the builtins.def rows (see builtin_table.h).
#include "builtin_table.h"

#include <unordered_map>

namespace slander::detail {

std::string mangle_builtin(std::string_view name, std::string_view ret, std::string_view args) {
  std::string id(name);
  id += '_';
  auto put = [&](char c) {
    switch (c) {
      case '[': id += 'A'; break;
      case '?': id += 'O'; break;
      case '+': id += 'R'; break;
      case '*': id += 'V'; break;
      case '.': id += 'E'; break;
      default: id += c;
    }
  };
  for (char c : ret) put(c);
  for (char c : args) put(c);
  return id;
}

namespace {
struct RawRow {
  const char *name, *ret, *args;
  int flags;
};
constexpr RawRow kRaw[] = {
#define BUILTIN(name, ret, args, flags) {#name, ret, args, flags},
#include "slander/builtins.def"
#undef BUILTIN
};

std::vector<BuiltinRow> parse_rows() {
  std::vector<BuiltinRow> rows;
  for (const auto& r : kRaw) {
    BuiltinRow row;
    row.name = r.name;
    row.ret = r.ret;
    row.args = r.args;
    row.flags = r.flags;
    row.id = mangle_builtin(row.name, row.ret, row.args);
    ArgCode cur;
    for (char c : row.args) {
      if (c == '[') cur.array = true;
      else if (c == '?') cur.output = true;
      else if (c == '+') row.tail = ArgTail::Repeat;
      else if (c == '*') row.tail = ArgTail::TokVal;
      else if (c == '.') row.tail = ArgTail::Any;
      else {
        cur.code = c;
        row.fixed.push_back(cur);
        cur = ArgCode{};
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}
}  // namespace

const std::vector<BuiltinRow>& builtin_rows() {
  static const std::vector<BuiltinRow> rows = parse_rows();
  return rows;
}

int find_builtin(std::string_view id) {
  static const std::unordered_map<std::string, int> index = [] {
    std::unordered_map<std::string, int> m;
    const auto& rows = builtin_rows();
    for (int i = 0; i < static_cast<int>(rows.size()); ++i) m.emplace(rows[i].id, i);
    return m;
  }();
  auto it = index.find(std::string(id));
  return it == index.end() ? -1 : it->second;
}

}  // namespace slander::detail
