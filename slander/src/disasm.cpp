// Program::disassemble: a readable listing (buffy disasm) of the shader, its symbols and code,
// each instruction with its pc, source location and the storage/type of its operands.
#include <cstdio>

#include "builtin_table.h"
#include "slander/program.h"
#include "slander/slc_text.h"

namespace slander {

namespace {
std::string fmt_float(float f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", f);
  return buf;
}
}  // namespace

std::string Program::disassemble() const {
  std::string out;
  out += std::string(shader_type_name(type_)) + " " + name_ + "\n";
  out += "symbols (" + std::to_string(symbols_.size()) + "):\n";
  for (std::size_t i = 0; i < symbols_.size(); ++i) {
    const Symbol& s = symbols_[i];
    char head[64];
    std::snprintf(head, sizeof head, "  %4zu  ", i);
    out += head;
    out += std::string(sym_kind_name(s.kind)) + (s.output ? " output" : "") + (s.varying ? " varying " : " uniform ") +
           type_name(s.type) + " " + s.name;
    if (!s.values.empty() || !s.strings.empty()) {
      out += " =";
      for (float f : s.values) out += " " + fmt_float(f);
      for (const auto& st : s.strings) out += " " + slc_quote(st);
    }
    if (s.init_begin >= 0) out += "  (init code " + std::to_string(s.init_begin) + ".." + std::to_string(s.init_end - 1) + ")";
    out += "\n";
  }
  out += "code (" + std::to_string(code_.size()) + " instructions, main at " + std::to_string(main_begin_) + "):\n";
  for (std::size_t pc = 0; pc < code_.size(); ++pc) {
    const Instruction& in = code_[pc];
    char head[32];
    std::snprintf(head, sizeof head, "  %4zu  ", pc);
    std::string loc = location_text(static_cast<int>(pc));
    std::string locpad = loc;
    if (locpad.size() < 20) locpad.resize(20, ' ');
    out += head + locpad + " " + std::string(op_name(in.op));
    std::string_view sig = op_signature(in.op);
    std::size_t ai = 0;
    auto sym_text = [&](int s) {
      const Symbol& sy = symbols_[s];
      std::string t = sy.name + "(" + (sy.varying ? "v" : "u");
      t += sy.type.is_array() ? "[" : "";
      t += type_code(sy.type.base);
      return t + ")";
    };
    for (char c : sig) {
      if (c == ' ') continue;
      if (c == 's') { out += " " + slc_quote(in.str); continue; }
      if (c == 'b') {
        out += " " + (in.builtin >= 0 ? detail::builtin_rows()[in.builtin].id : std::string("?"));
        continue;
      }
      if (c == '*') {
        for (; ai < in.args.size(); ++ai) out += " " + sym_text(in.args[ai]);
        break;
      }
      if (ai >= in.args.size()) break;
      if (c == 'l' || c == 'i') out += " " + std::to_string(in.args[ai]);
      else out += " " + sym_text(in.args[ai]);
      ++ai;
    }
    out += "\n";
  }
  return out;
}

}  // namespace slander
