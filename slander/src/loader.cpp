// The .slc loader: text -> validated Program (docs/bytecode.md). Lines are tokenized, the
// header, shader line and symbol table parsed, then instructions with their operands checked
// against opcodes.def signatures, labels against the structure of the code (blocks must nest),
// and every instruction given its typed kernel (kernels.h). Every problem is reported as
// `file:line:col: error: ...` with the line and a caret; the loader never crashes or hangs.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <unordered_map>

#include "buffy/read_file.h"
#include "builtin_table.h"
#include "kernels.h"
#include "slander/grid.h"
#include "slander/program.h"

namespace slander {

namespace {

constexpr int kMaxErrors = 50;
constexpr int kMaxArray = 1 << 20;
constexpr std::size_t kMaxText = 256u << 20;

struct Token {
  std::string text;  // string literals: unescaped contents
  bool is_string = false;
  int col = 1;
};

struct Loader {
  Loader(std::string_view n, DiagnosticSink& s) : name(n), sink(s) {}
  std::string_view name;
  DiagnosticSink& sink;
  int errors = 0;
  int shader_line = 0;  // .slc line of the shader line
  std::vector<std::string_view> lines;
  Program prog;
  std::unordered_map<std::string, int> sym_index;

  void error(int line, int col, const std::string& msg) {
    ++errors;
    if (errors > kMaxErrors) return;
    Diagnostic d;
    d.loc.file = intern_file_name(name);
    d.loc.line = line;
    d.loc.col = col;
    d.message = errors == kMaxErrors ? msg + " (too many errors; stopping)" : msg;
    if (line >= 1 && line <= static_cast<int>(lines.size())) {
      d.source_line = buffy::printable_source_line(lines[line - 1], 400);
      d.caret_col = col;
    }
    sink.report(d);
  }

  // Splits one line into tokens; false after reporting on a malformed string.
  bool tokenize(int lineno, std::string_view s, std::vector<Token>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < s.size()) {
      char c = s[i];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i;
        continue;
      }
      if (c == '#') break;
      Token t;
      t.col = static_cast<int>(i) + 1;
      if (c == '"') {
        t.is_string = true;
        ++i;
        bool closed = false;
        while (i < s.size()) {
          char d = s[i++];
          if (d == '"') {
            closed = true;
            break;
          }
          if (d == '\\' && i < s.size()) {
            char e = s[i++];
            t.text += e == 'n' ? '\n' : e == 't' ? '\t' : e;
          } else {
            t.text += d;
          }
        }
        if (!closed) {
          error(lineno, t.col, "unterminated string literal");
          return false;
        }
      } else {
        while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r' && s[i] != '#') t.text += s[i++];
      }
      out.push_back(std::move(t));
    }
    return true;
  }

  static bool parse_float(const std::string& s, float& out) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) return false;
    if (!std::isfinite(v) && s.find_first_of("nNiI") == std::string::npos) return false;
    out = static_cast<float>(v);
    return true;
  }
  static bool parse_int(const std::string& s, int& out) {
    if (s.empty() || s.size() > 9) return false;
    auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && out >= 0;
  }

  void parse_symbol(int ln, const std::vector<Token>& tk) {
    std::size_t k = 0;
    Symbol sy;
    static const std::pair<std::string_view, SymKind> kinds[] = {
        {"param", SymKind::Param}, {"global", SymKind::Global}, {"local", SymKind::Local},
        {"temp", SymKind::Temp}, {"const", SymKind::Const}};
    bool found = false;
    for (auto& [n, kd] : kinds)
      if (!tk[0].is_string && tk[0].text == n) {
        sy.kind = kd;
        found = true;
      }
    if (!found) {
      error(ln, tk[0].col, "expected a symbol line (param, global, local, temp, const) or .code, got '" + tk[0].text + "'");
      return;
    }
    k = 1;
    if (k < tk.size() && tk[k].text == "output" && !tk[k].is_string) {
      if (sy.kind != SymKind::Param) error(ln, tk[k].col, "'output' is only allowed on parameters");
      sy.output = true;
      ++k;
    }
    if (k >= tk.size() || (tk[k].text != "uniform" && tk[k].text != "varying") || tk[k].is_string) {
      error(ln, k < tk.size() ? tk[k].col : 1, "expected 'uniform' or 'varying'");
      return;
    }
    sy.varying = tk[k].text == "varying";
    ++k;
    if (k >= tk.size() || tk[k].is_string) {
      error(ln, k < tk.size() ? tk[k].col : 1, "expected a type");
      return;
    }
    {
      std::string tname = tk[k].text;
      std::size_t br = tname.find('[');
      std::string basepart = tname.substr(0, br);
      auto b = base_from_name(basepart);
      if (!b) {
        error(ln, tk[k].col, "unknown type '" + tname + "'");
        return;
      }
      sy.type.base = *b;
      if (br != std::string::npos) {
        if (tname.back() != ']') {
          error(ln, tk[k].col, "malformed array type '" + tname + "'");
          return;
        }
        int len = 0;
        if (!parse_int(tname.substr(br + 1, tname.size() - br - 2), len) || len < 1 || len > kMaxArray) {
          error(ln, tk[k].col, "bad array length in '" + tname + "' (1.." + std::to_string(kMaxArray) + ")");
          return;
        }
        sy.type.array_len = len;
      }
      ++k;
    }
    if (k >= tk.size() || tk[k].is_string) {
      error(ln, k < tk.size() ? tk[k].col : 1, "expected a symbol name");
      return;
    }
    sy.name = tk[k].text;
    int name_col = tk[k].col;
    char c0 = sy.name[0];
    if ((c0 >= '0' && c0 <= '9') || c0 == '-' || c0 == '+' || c0 == '.') {
      error(ln, name_col, "bad symbol name '" + sy.name + "'");
      return;
    }
    ++k;
    std::size_t nvals = tk.size() - k;
    if (sy.type.base == BaseType::String) {
      if (nvals != 0 && nvals != static_cast<std::size_t>(sy.type.elements())) {
        error(ln, tk[k].col, "expected " + std::to_string(sy.type.elements()) + " string value(s)");
        return;
      }
      for (; k < tk.size(); ++k) {
        if (!tk[k].is_string) {
          error(ln, tk[k].col, "expected a string literal");
          return;
        }
        sy.strings.push_back(tk[k].text);
      }
    } else {
      std::size_t want = static_cast<std::size_t>(sy.type.ncomp()) * sy.type.elements();
      if (nvals != 0 && nvals != want) {
        error(ln, tk[k].col, "expected " + std::to_string(want) + " value(s) for " + type_name(sy.type) + ", got " + std::to_string(nvals));
        return;
      }
      for (; k < tk.size(); ++k) {
        float f = 0;
        if (tk[k].is_string || !parse_float(tk[k].text, f)) {
          error(ln, tk[k].col, "expected a number, got '" + tk[k].text + "'");
          return;
        }
        sy.values.push_back(f);
      }
    }
    if (sy.kind == SymKind::Const && nvals == 0) {
      error(ln, name_col, "constant '" + sy.name + "' has no value");
      return;
    }
    if (sy.kind == SymKind::Global) {
      auto g = global_from_name(sy.name);
      if (!g) {
        error(ln, name_col, "'" + sy.name + "' is not a predefined global variable");
        return;
      }
      if (global_type(*g) != sy.type.base || sy.type.array_len != 0 || global_varying(*g) != sy.varying) {
        error(ln, name_col, "global '" + sy.name + "' must be " + std::string(global_varying(*g) ? "varying " : "uniform ") + std::string(base_name(global_type(*g))));
        return;
      }
      sy.global = static_cast<int>(*g);
    }
    if (sym_index.count(sy.name)) {
      error(ln, name_col, "symbol '" + sy.name + "' is declared twice");
      return;
    }
    sym_index.emplace(sy.name, static_cast<int>(prog.symbols_.size()));
    if (sy.kind == SymKind::Param) prog.params_.push_back(static_cast<int>(prog.symbols_.size()));
    prog.symbols_.push_back(std::move(sy));
  }

  int lookup(int ln, const Token& t) {
    if (t.is_string) {
      error(ln, t.col, "expected a symbol name, got a string literal");
      return -1;
    }
    auto it = sym_index.find(t.text);
    if (it == sym_index.end()) {
      error(ln, t.col, "unknown symbol '" + t.text + "'");
      return -1;
    }
    return it->second;
  }

  // Parses the operands of an instruction per the opcode signature. Label values are checked
  // later (range and nesting).
  bool parse_operands(int ln, const std::vector<Token>& tk, Instruction& in, std::vector<int>& cols) {
    std::string_view sig = op_signature(in.op);
    std::vector<char> letters;
    for (char c : sig)
      if (c != ' ') letters.push_back(c);
    std::size_t k = 1;
    bool ok = true;
    for (char l : letters) {
      if (l == '*') {
        for (; k < tk.size(); ++k) {
          int s = lookup(ln, tk[k]);
          if (s < 0) ok = false;
          in.args.push_back(s);
          cols.push_back(tk[k].col);
        }
        break;
      }
      if (k >= tk.size()) {
        error(ln, static_cast<int>(lines[ln - 1].size()) + 1, "too few operands for '" + std::string(op_name(in.op)) + "' (signature \"" + std::string(sig) + "\")");
        return false;
      }
      const Token& t = tk[k];
      switch (l) {
        case 'w': case 'r': case 'm': {
          int s = lookup(ln, t);
          if (s < 0) ok = false;
          in.args.push_back(s);
          cols.push_back(t.col);
          break;
        }
        case 'l': case 'i': {
          int v = 0;
          if (t.is_string || !parse_int(t.text, v)) {
            error(ln, t.col, std::string(l == 'l' ? "expected a label (instruction number)" : "expected a non-negative integer") + ", got '" + t.text + "'");
            ok = false;
          }
          in.args.push_back(v);
          cols.push_back(t.col);
          break;
        }
        case 's':
          if (!t.is_string) {
            error(ln, t.col, "expected a string literal");
            ok = false;
          }
          in.str = t.text;
          break;
        case 'b': {
          if (t.is_string) {
            error(ln, t.col, "expected a built-in id");
            ok = false;
            break;
          }
          in.builtin = detail::find_builtin(t.text);
          if (in.builtin < 0) {
            error(ln, t.col, "unknown built-in function '" + t.text + "'");
            ok = false;
          }
          break;
        }
        default: break;
      }
      ++k;
    }
    if (k < tk.size()) {
      error(ln, tk[k].col, "too many operands for '" + std::string(op_name(in.op)) + "' (signature \"" + std::string(sig) + "\")");
      return false;
    }
    return ok;
  }

  bool run(std::string_view text) {
    if (text.size() > kMaxText) {
      error(1, 1, "file too large");
      return false;
    }
    std::size_t pos = 0;
    while (pos <= text.size()) {
      std::size_t nl = text.find('\n', pos);
      if (nl == std::string_view::npos) {
        if (pos < text.size()) lines.push_back(text.substr(pos));
        break;
      }
      lines.push_back(text.substr(pos, nl - pos));
      pos = nl + 1;
    }
    enum class Stage { Header, Shader, Symbols, Code };
    Stage stage = Stage::Header;
    std::vector<Token> tk;
    std::vector<std::vector<int>> operand_cols;
    CodeLocation pending{};
    bool have_pending = false;
    std::unordered_map<std::string, int> file_index;
    int section = -2;  // -2 none yet, -1 main, else init param symbol
    std::vector<std::pair<int, int>> sections;  // (begin pc, symbol or -1)
    bool saw_main = false;
    std::vector<int> var_lines;  // .slc line of each .var (for diagnostics)
    for (int ln = 1; ln <= static_cast<int>(lines.size()); ++ln) {
      if (!tokenize(ln, lines[ln - 1], tk)) continue;
      if (tk.empty()) continue;
      switch (stage) {
        case Stage::Header:
          if (tk.size() != 2 || tk[0].text != "SLC" || tk[0].is_string) {
            error(ln, tk[0].col, "not a .slc file: expected the header 'SLC 1'");
            return false;
          }
          if (tk[1].text != "1") {
            error(ln, tk[1].col, "unsupported .slc version '" + tk[1].text + "' (this VM reads version 1)");
            return false;
          }
          stage = Stage::Shader;
          break;
        case Stage::Shader: {
          auto st = tk[0].is_string ? std::nullopt : shader_type_from_name(tk[0].text);
          if (!st || tk.size() < 2 || tk.size() > 3 || tk[1].is_string) {
            error(ln, tk[0].col, "expected the shader line '<surface|displacement|light|volume|imager> <name> [dtime]'");
            return false;
          }
          if (tk.size() == 3 && (tk[2].is_string || tk[2].text != "dtime")) {
            error(ln, tk[2].col, "unknown shader-line flag '" + tk[2].text + "' (expected 'dtime')");
            return false;
          }
          prog.type_ = *st;
          prog.name_ = tk[1].text;
          prog.uses_dtime_ = tk.size() == 3;
          shader_line = ln;
          stage = Stage::Symbols;
          break;
        }
        case Stage::Symbols:
          if (!tk[0].is_string && tk[0].text == ".code") {
            if (tk.size() != 1) error(ln, tk[1].col, "unexpected text after .code");
            stage = Stage::Code;
            break;
          }
          parse_symbol(ln, tk);
          break;
        case Stage::Code: {
          const Token& t0 = tk[0];
          if (!t0.is_string && !t0.text.empty() && t0.text[0] == '.') {
            if (t0.text == ".loc") {
              int line = 0, col = 0;
              if (tk.size() != 4 || !tk[1].is_string || !parse_int(tk[2].text, line) || !parse_int(tk[3].text, col)) {
                error(ln, t0.col, "expected '.loc \"file\" LINE COL'");
                break;
              }
              auto it = file_index.find(tk[1].text);
              int fi;
              if (it == file_index.end()) {
                fi = static_cast<int>(prog.files_.size());
                prog.files_.push_back(tk[1].text);
                file_index.emplace(tk[1].text, fi);
              } else {
                fi = it->second;
              }
              pending = CodeLocation{fi, line, col};
              have_pending = true;
            } else if (t0.text == ".init") {
              if (saw_main) {
                error(ln, t0.col, ".init after .main");
                break;
              }
              if (tk.size() != 2) {
                error(ln, t0.col, "expected '.init PARAM'");
                break;
              }
              int s = lookup(ln, tk[1]);
              if (s < 0) break;
              Symbol& sy = prog.symbols_[s];
              if (sy.kind != SymKind::Param) {
                error(ln, tk[1].col, "'" + sy.name + "' is not a parameter");
                break;
              }
              if (sy.init_begin >= 0) {
                error(ln, tk[1].col, "second .init block for '" + sy.name + "'");
                break;
              }
              sections.push_back({static_cast<int>(prog.code_.size()), s});
              section = s;
            } else if (t0.text == ".var") {
              int b = 0, e = 0;
              if (tk.size() != 5 || tk[1].is_string || tk[2].is_string || !parse_int(tk[3].text, b) ||
                  !parse_int(tk[4].text, e)) {
                error(ln, t0.col, "expected '.var NAME SYMBOL BEGIN END'");
                break;
              }
              int sym = lookup(ln, tk[2]);
              if (sym < 0) break;
              var_lines.push_back(ln);
              prog.var_scopes_.push_back(VarScope{tk[1].text, sym, b, e});
            } else if (t0.text == ".main") {
              if (saw_main) {
                error(ln, t0.col, "second .main");
                break;
              }
              saw_main = true;
              sections.push_back({static_cast<int>(prog.code_.size()), -1});
              section = -1;
            } else {
              error(ln, t0.col, "unknown directive '" + t0.text + "'");
            }
            break;
          }
          if (section == -2) {
            error(ln, t0.col, "instruction before .init or .main");
            section = -1;
            saw_main = true;
            sections.push_back({static_cast<int>(prog.code_.size()), -1});
          }
          auto op = t0.is_string ? std::nullopt : op_from_name(t0.text);
          if (!op) {
            error(ln, t0.col, "unknown opcode '" + t0.text + "'");
            break;
          }
          Instruction in;
          in.op = *op;
          in.slc_line = ln;
          std::vector<int> cols;
          // Errors are counted: the load stops after this pass, the instruction keeps the pcs.
          parse_operands(ln, tk, in, cols);
          if (have_pending) {
            if (prog.lines_.empty() || prog.lines_.back().loc.file != pending.file ||
                prog.lines_.back().loc.line != pending.line || prog.lines_.back().loc.col != pending.col)
              prog.lines_.push_back({static_cast<int>(prog.code_.size()), pending});
            have_pending = false;
          }
          prog.code_.push_back(std::move(in));
          operand_cols.push_back(std::move(cols));
          if (prog.code_.size() > (1u << 24)) {
            error(ln, 1, "too many instructions");
            return false;
          }
          break;
        }
      }
    }
    if (stage != Stage::Code) {
      error(static_cast<int>(lines.size()), 1, stage == Stage::Header ? "empty file: expected the header 'SLC 1'" : stage == Stage::Shader ? "missing shader line" : "missing .code");
      return false;
    }
    if (errors) return false;
    if (!saw_main) {
      sections.push_back({static_cast<int>(prog.code_.size()), -1});
    }
    // Section ranges.
    int ncode = static_cast<int>(prog.code_.size());
    std::vector<std::pair<int, int>> ranges;  // [begin, end) per section
    for (std::size_t i = 0; i < sections.size(); ++i) {
      int b = sections[i].first;
      int e = i + 1 < sections.size() ? sections[i + 1].first : ncode;
      ranges.push_back({b, e});
      if (sections[i].second >= 0) {
        prog.symbols_[sections[i].second].init_begin = b;
        prog.symbols_[sections[i].second].init_end = e;
      } else {
        prog.main_begin_ = b;
        if (e != ncode) {
          error(prog.code_[b < ncode ? b : ncode - 1].slc_line, 1, ".main must be the last section");
          return false;
        }
      }
    }
    for (auto& [b, e] : ranges) validate_section(b, e, operand_cols);
    for (std::size_t k = 0; k < prog.var_scopes_.size(); ++k) {
      const VarScope& v = prog.var_scopes_[k];
      if (v.begin < 0 || v.begin > v.end || v.end > ncode)
        error(var_lines[k], 1, "variable scope [" + std::to_string(v.begin) + ", " + std::to_string(v.end) +
                                   ") is outside the code (" + std::to_string(ncode) + " instructions)");
    }
    if (errors) return false;
    // Kernels.
    for (int pc = 0; pc < ncode; ++pc) {
      Instruction& in = prog.code_[pc];
      int fl = op_flags(in.op);
      std::string err;
      if (in.op == Op::op_call) {
        if (!detail::choose_builtin_kernel(prog, in, err)) error(in.slc_line, 1, err);
        const auto& row = detail::builtin_rows()[in.builtin];
        if (row.flags & detail::BF_LIGHTS) prog.uses_lighting_ = true;
        if (row.name == "Dtime" && !prog.uses_dtime_)
          error(in.slc_line, 1, "Dtime is called but the shader line (line " + std::to_string(shader_line) +
                                    ") does not carry the 'dtime' flag");
      } else if (!(fl & (OPF_CONTROL | OPF_JUMP)) && in.op != Op::op_nop && in.op != Op::op_fnexit) {
        if (!detail::choose_kernel(prog, in, err)) error(in.slc_line, operand_cols[pc].empty() ? 1 : operand_cols[pc][0], err);
      } else {
        check_control_types(in, operand_cols[pc]);
      }
      if (fl & OPF_LIGHT) prog.uses_lighting_ = true;
    }
    return errors == 0;
  }

  void check_control_types(const Instruction& in, const std::vector<int>& cols) {
    auto want = [&](int idx, bool ok, const char* what) {
      if (!ok) error(in.slc_line, idx < static_cast<int>(cols.size()) ? cols[idx] : 1, std::string("operand of '") + std::string(op_name(in.op)) + "' must be " + what);
    };
    auto is = [&](int idx, auto pred) { return pred(prog.symbols_[in.args[idx]].type); };
    auto isf = [](const TypeSpec& t) { return t.base == BaseType::Float && !t.is_array(); };
    auto ist = [](const TypeSpec& t) { return t.is_triple() && !t.is_array(); };
    auto iss = [](const TypeSpec& t) { return t.base == BaseType::String && !t.is_array(); };
    switch (in.op) {
      case Op::op_if: case Op::op_loop: want(0, is(0, isf), "a float condition"); break;
      case Op::op_illuminance: case Op::op_illuminate: want(0, is(0, ist), "a point"); break;
      case Op::op_illuminance_cone: case Op::op_illuminate_cone:
        want(0, is(0, ist), "a point"); want(1, is(1, ist), "a vector"); want(2, is(2, isf), "a float angle"); break;
      case Op::op_illuminance_cat:
        want(0, is(0, iss), "a category string"); want(1, is(1, ist), "a point"); break;
      case Op::op_illuminance_cat_cone:
        want(0, is(0, iss), "a category string"); want(1, is(1, ist), "a point"); want(2, is(2, ist), "a vector"); want(3, is(3, isf), "a float angle"); break;
      case Op::op_solar_cone: want(0, is(0, ist), "a vector"); want(1, is(1, isf), "a float angle"); break;
      default: break;
    }
  }

  struct Block {
    int end;
    bool loop, fn, varying;
  };

  // Labels in range and properly nested; break/continue levels; return inside a function.
  // (A uniform destination under varying control is legal: it is written when any point is
  // active, docs/bytecode.md "Storage".)
  void validate_section(int b, int e, const std::vector<std::vector<int>>& cols) {
    std::vector<Block> st;
    st.push_back({e, false, false, false});
    for (int pc = b; pc < e; ++pc) {
      while (st.size() > 1 && pc >= st.back().end) st.pop_back();
      Instruction& in = prog.code_[pc];
      auto label_col = [&](int idx) { return idx < static_cast<int>(cols[pc].size()) ? cols[pc][idx] : 1; };
      int loops = 0;
      bool in_fn = false;
      for (int k = static_cast<int>(st.size()) - 1; k >= 0; --k) {
        if (st[k].fn) {
          in_fn = true;
          break;
        }
        loops += st[k].loop;
      }
      std::string_view sig = op_signature(in.op);
      // label checks
      std::vector<int> labels;
      std::vector<int> label_idx;
      {
        int ai = 0;
        for (char c : sig) {
          if (c == ' ' || c == 's' || c == 'b') continue;
          if (c == '*') break;
          if (c == 'l') {
            labels.push_back(in.args[ai]);
            label_idx.push_back(ai);
          }
          ++ai;
        }
      }
      int limit = st.back().end;
      bool prev_ok = true;
      int prev = pc + 1;
      for (std::size_t li = 0; li < labels.size(); ++li) {
        int L = labels[li];
        if (L > e || L < b) {
          error(in.slc_line, label_col(label_idx[li]), "label " + std::to_string(L) + " is outside this code section [" + std::to_string(b) + ", " + std::to_string(e) + "]");
          prev_ok = false;
          break;
        }
        if (L < prev || L > limit) {
          error(in.slc_line, label_col(label_idx[li]), "label " + std::to_string(L) + " does not nest: expected " + std::to_string(prev) + " <= label <= " + std::to_string(limit));
          prev_ok = false;
          break;
        }
        prev = L;
      }
      auto var = [&](int ai) { return in.args[ai] >= 0 && prog.symbols_[in.args[ai]].varying; };
      switch (in.op) {
        case Op::op_break: case Op::op_continue:
          if (in.args[0] < 1 || in.args[0] > loops)
            error(in.slc_line, label_col(0), std::string(op_name(in.op)) + " " + std::to_string(in.args[0]) + " but only " + std::to_string(loops) + " enclosing loop(s)");
          break;
        case Op::op_return:
          if (!in_fn) error(in.slc_line, 1, "return outside an inlined function (fnenter)");
          break;
        default: break;
      }
      if (!prev_ok) continue;
      switch (in.op) {
        case Op::op_if:
          if (labels[0] == pc + 1 && labels[1] == pc + 1) break;
          st.push_back({labels[1], false, false, var(0)});
          st.push_back({labels[0], false, false, var(0)});
          break;
        case Op::op_loop:
          st.push_back({labels[2], true, false, var(0)});
          st.push_back({labels[1], false, false, var(0)});
          st.push_back({labels[0], false, false, var(0)});
          break;
        case Op::op_fnenter:
          if (labels[0] >= e || prog.code_[labels[0]].op != Op::op_fnexit)
            error(in.slc_line, label_col(0), "fnenter's label must be the pc of its fnexit");
          st.push_back({labels[0], false, true, false});
          break;
        case Op::op_illuminance: case Op::op_illuminance_cone: case Op::op_illuminance_cat:
        case Op::op_illuminance_cat_cone:
          if (prog.type_ != ShaderType::Surface && prog.type_ != ShaderType::Volume)
            error(in.slc_line, 1, "illuminance is only allowed in surface and volume shaders");
          st.push_back({labels[0], true, false, true});
          break;
        case Op::op_illuminate: case Op::op_illuminate_cone: case Op::op_solar: case Op::op_solar_cone:
          if (prog.type_ != ShaderType::Light)
            error(in.slc_line, 1, std::string(op_name(in.op)) + " is only allowed in light shaders");
          st.push_back({labels[0], false, false, true});
          break;
        default: break;
      }
    }
  }
};

}  // namespace

CodeLocation Program::location(int pc) const {
  if (lines_.empty() || pc < lines_.front().pc) return {};
  std::size_t lo = 0, hi = lines_.size();
  while (hi - lo > 1) {
    std::size_t mid = (lo + hi) / 2;
    if (lines_[mid].pc <= pc) lo = mid;
    else hi = mid;
  }
  return lines_[lo].loc;
}

std::string Program::location_text(int pc) const {
  CodeLocation l = location(pc);
  if (l.file < 0) return "";
  return files_[l.file] + ":" + std::to_string(l.line) + ":" + std::to_string(l.col);
}

static bool file_matches(const std::string& full, std::string_view want) {
  if (want.empty() || full == want) return true;
  if (full.size() > want.size() && full.compare(full.size() - want.size(), want.size(), want) == 0 &&
      full[full.size() - want.size() - 1] == '/')
    return true;
  std::size_t slash = want.rfind('/');
  std::string_view wb = slash == std::string_view::npos ? want : want.substr(slash + 1);
  std::size_t fs = full.rfind('/');
  std::string_view fb = fs == std::string::npos ? std::string_view(full) : std::string_view(full).substr(fs + 1);
  return wb == fb;
}

std::vector<int> Program::pcs_for_line(std::string_view file, int line) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < lines_.size(); ++i) {
    const auto& e = lines_[i];
    if (e.loc.line != line || e.loc.file < 0 || !file_matches(files_[e.loc.file], file)) continue;
    if (!out.empty()) {
      // only the first pc of each contiguous group on that line
      const auto& prev = lines_[i - 1];
      if (prev.loc.line == line && prev.loc.file == e.loc.file) continue;
    }
    out.push_back(e.pc);
  }
  return out;
}

int Program::find_symbol(std::string_view name) const {
  for (std::size_t i = 0; i < symbols_.size(); ++i)
    if (symbols_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::shared_ptr<const Program> load_slc_text(std::string_view text, std::string_view name,
                                             DiagnosticSink& sink) {
  Loader ld(name, sink);
  ld.prog.slc_path_ = std::string(name);
  if (!ld.run(text) || ld.errors) return nullptr;
  return std::make_shared<const Program>(std::move(ld.prog));
}

std::shared_ptr<const Program> load_slc_file(const std::string& path, DiagnosticSink& sink) {
  std::string text;
  if (!buffy::read_file(path, &text)) {
    Diagnostic d;
    d.loc.file = intern_file_name(path);
    d.message = "cannot open '" + path + "'";
    sink.report(d);
    return nullptr;
  }
  return load_slc_text(text, path, sink);
}

}  // namespace slander
