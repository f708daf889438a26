// Writes a Program as .slc text (docs/bytecode.md) and validates every instruction against its
// row of slander/opcodes.def (operand count and kinds, label ranges) and every `call` against its
// builtins.def row, so giles can never emit what the loader would reject for shape reasons.
#include <algorithm>
#include <map>
#include <string>
#include <tuple>

#include "builtins.h"
#include "diag_engine.h"
#include "ir.h"
#include "op_table.h"
#include "slander/slc_text.h"

namespace giles {

namespace {

const char* kind_word(SymKind k) {
  switch (k) {
    case SymKind::Param: return "param";
    case SymKind::Global: return "global";
    case SymKind::Local: return "local";
    case SymKind::Temp: return "temp";
    case SymKind::Const: return "const";
  }
  return "temp";
}

// Empty if the instruction fits its opcode row; otherwise what is wrong.
std::string check_instr(const Instr& in, const Program& p) {
  auto it = op_signatures().find(in.op);
  if (it == op_signatures().end()) return "unknown opcode '" + in.op + "'";
  const std::string& sig = it->second;
  size_t k = 0;
  for (char c : sig) {
    if (c == '*') {
      for (; k < in.ops.size(); ++k)
        if (in.ops[k].kind != Operand::Sym) return "operand " + std::to_string(k + 1) + " must be a symbol";
      break;
    }
    if (k >= in.ops.size()) return "too few operands";
    const Operand& o = in.ops[k++];
    Operand::Kind want = (c == 'w' || c == 'r' || c == 'm') ? Operand::Sym
                         : c == 'l'                         ? Operand::Label
                         : c == 's'                         ? Operand::Str
                         : c == 'i'                         ? Operand::Int
                                                            : Operand::Builtin;
    if (o.kind != want) return "operand " + std::to_string(k) + " has the wrong kind";
    if (o.kind == Operand::Sym && (o.value < 0 || static_cast<size_t>(o.value) >= p.syms.size()))
      return "operand " + std::to_string(k) + " names no symbol";
    if (o.kind == Operand::Label && (o.value < 0 || static_cast<size_t>(o.value) > p.code.size()))
      return "label out of range";
  }
  if (k != in.ops.size()) return "too many operands";
  if (in.op == "call") {
    const BuiltinSig* row = nullptr;
    for (const auto& s : builtin_table())
      if (s.id == in.ops[0].text) row = &s;
    if (!row) return "unknown built-in '" + in.ops[0].text + "'";
    size_t n = in.ops.size() - 1 - (row->ret.base == Base::Void ? 0 : 1);
    if (n < row->args.size()) return "too few arguments for " + row->id;
    if (!row->repeat_last && !row->token_values && !row->ellipsis && n != row->args.size())
      return "too many arguments for " + row->id;
  }
  return {};
}

}  // namespace

bool write_slc(const Program& prog, const SourceManager& sm, DiagEngine& diags, std::string& out) {
  out.clear();
  out += "SLC 1\n";
  // The shader line; `dtime` when the code calls Dtime (the renderer then shades its moving grids
  // at both shutter times, docs/bytecode.md).
  const bool dtime = std::any_of(prog.code.begin(), prog.code.end(), [](const Instr& in) {
    return in.op == "call" && !in.ops.empty() && in.ops[0].text.starts_with("Dtime_");
  });
  out += prog.shader_kind + " " + prog.shader_name + (dtime ? " dtime" : "") + "\n";
  // Symbols: params, globals (canonical order), locals, temps, consts.
  std::vector<size_t> order;
  for (size_t i = 0; i < prog.syms.size(); ++i) order.push_back(i);
  auto rank = [&](size_t i) {
    const Symbol& s = prog.syms[i];
    int kr = s.kind == SymKind::Param ? 0 : s.kind == SymKind::Global ? 1 : s.kind == SymKind::Local ? 2
             : s.kind == SymKind::Temp ? 3 : 4;
    int g = 0;
    if (s.kind == SymKind::Global) {
      const auto& gv = global_vars();
      for (size_t k = 0; k < gv.size(); ++k)
        if (s.name == gv[k].name) g = static_cast<int>(k);
    }
    return std::make_pair(kr, g);
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank(a) < rank(b); });
  for (size_t i : order) {
    const Symbol& s = prog.syms[i];
    if (!s.verbatim.empty()) {
      out += s.verbatim + "\n";
      continue;
    }
    out += kind_word(s.kind);
    if (s.output) out += " output";
    out += s.varying ? " varying " : " uniform ";
    out += base_name(s.type.base);
    if (s.type.array > 0) out += "[" + std::to_string(s.type.array) + "]";
    out += " " + s.name;
    for (const auto& v : s.values) out += " " + v;
    out += "\n";
  }
  out += ".code\n";
  // Variable scopes (debug data). A local whose symbol has its source name and whose scope runs
  // to the end of the code (the shader body's own locals) needs none: it is visible everywhere.
  std::vector<VarScope> vars;
  for (const VarScope& v : prog.vars)
    if (v.begin < v.end && (prog.syms[static_cast<size_t>(v.sym)].name != v.name || v.end < prog.code.size()))
      vars.push_back(v);
  std::sort(vars.begin(), vars.end(), [&](const VarScope& a, const VarScope& b) {
    return std::tie(a.begin, a.end, a.name) < std::tie(b.begin, b.end, b.name);
  });
  for (const VarScope& v : vars)
    out += ".var " + v.name + " " + prog.syms[static_cast<size_t>(v.sym)].name + " " + std::to_string(v.begin) +
           " " + std::to_string(v.end) + "\n";
  std::string last_loc;
  size_t section = 0;
  bool ok = true;
  for (size_t pc = 0; pc <= prog.code.size(); ++pc) {
    while (section < prog.sections.size() && prog.sections[section].begin == pc) {
      const Section& s = prog.sections[section++];
      out += s.param.empty() ? ".main\n" : ".init " + s.param + "\n";
      last_loc.clear();
    }
    if (pc == prog.code.size()) break;
    const Instr& in = prog.code[pc];
    std::string problem = check_instr(in, prog);
    if (!problem.empty()) {
      diags.error(in.loc, "internal compiler error: instruction " + std::to_string(pc) + " '" +
                              in.op + "': " + problem);
      ok = false;
      continue;
    }
    if (in.loc.valid()) {
      PresumedLoc p = sm.presumed(in.loc);
      std::string l = ".loc " + slander::slc_quote(p.file) + " " + std::to_string(p.line) + " " +
                      std::to_string(p.col);
      if (l != last_loc) {
        out += l + "\n";
        last_loc = l;
      }
    }
    out += in.op;
    for (const Operand& o : in.ops) {
      out += ' ';
      switch (o.kind) {
        case Operand::Sym: out += prog.syms[static_cast<size_t>(o.value)].name; break;
        case Operand::Label:
        case Operand::Int: out += std::to_string(o.value); break;
        case Operand::Str: out += slander::slc_quote(o.text); break;
        case Operand::Builtin: out += o.text; break;
      }
    }
    out += '\n';
  }
  return ok;
}

}  // namespace giles
