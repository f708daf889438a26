// A loaded shader: the symbol table, the code and the line table of one .slc file, validated,
// with a typed kernel chosen for every instruction. Immutable after loading and shared
// (std::shared_ptr<const Program>) by every ShaderInstance and every run, on any thread.
//
// Data flow: .slc text --load_slc_text/load_slc_file--> Program --ShaderInstance + ShadingGrid-->
// ShadingEngine / Execution (shading_engine.h, debug.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "slander/diagnostics.h"
#include "slander/opcodes.h"
#include "slander/types.h"

namespace slander {

namespace detail {
struct Exec;
}
struct Instruction;
using KernelFn = void (*)(detail::Exec& x, const Instruction& in);

enum class SymKind : std::uint8_t { Param, Global, Local, Temp, Const };
std::string_view sym_kind_name(SymKind k);

struct Symbol {
  std::string name;
  SymKind kind = SymKind::Local;
  TypeSpec type;
  bool varying = false;
  bool output = false;
  std::vector<float> values;         // initial value: ncomp * elements floats (or empty = zeros)
  std::vector<std::string> strings;  // string symbols: elements strings (or empty = "")
  int global = -1;                   // Global enum value for kind == Global
  int init_begin = -1, init_end = -1;  // params: pc range of the .init block, or -1
};

struct Instruction {
  Op op = Op::op_nop;
  int slc_line = 0;          // line in the .slc file
  std::vector<int> args;     // every non-string operand, in order: symbol indices, labels, integers
  std::string str;           // the string literal operand, if the op has one
  int builtin = -1;          // call: row index into builtins.def
  KernelFn kernel = nullptr; // chosen by the loader from the operand types and storage
  int aux = 0;               // kernel-specific (e.g. component count, number of arguments)
};

// A source location in the shader's .sl files (for the debugger and runtime errors).
struct CodeLocation {
  int file = -1;  // index into Program::files(); -1 = unknown
  int line = 0;
  int col = 0;
};

// Debug data (`.var NAME SYMBOL BEGIN END`, docs/bytecode.md "Variable scopes"): in the pcs
// [begin, end) the source name `name` means `symbol` (an inlined function's formal bound to its
// argument, a local of an inlined function or of a nested block). Named locals without a scope
// are visible in the whole shader.
struct VarScope {
  std::string name;
  int symbol = -1;
  int begin = 0, end = 0;
};

class Program {
 public:
  ShaderType type() const { return type_; }
  const std::string& name() const { return name_; }
  const std::string& slc_path() const { return slc_path_; }

  const std::vector<Symbol>& symbols() const { return symbols_; }
  const std::vector<int>& parameters() const { return params_; }  // symbol indices, in order
  int find_symbol(std::string_view name) const;                   // -1 if none

  const std::vector<Instruction>& code() const { return code_; }
  int main_begin() const { return main_begin_; }  // main = [main_begin, code().size())
  int main_end() const { return static_cast<int>(code_.size()); }

  // Source location of the instruction at pc (binary search in the line table).
  CodeLocation location(int pc) const;
  const std::vector<std::string>& files() const { return files_; }
  // "file.sl:12:5" or "" when unknown.
  std::string location_text(int pc) const;
  // pcs of the first instruction of each (file, line) group: the debugger's breakpoint sites.
  std::vector<int> pcs_for_line(std::string_view file, int line) const;

  const std::vector<VarScope>& var_scopes() const { return var_scopes_; }
  // The shader calls Dtime (the shader line's `dtime` flag): a renderer shades its moving grids
  // at their first and last motion times (ShadingGrid::twin_time).
  bool uses_dtime() const { return uses_dtime_; }

  // Readable listing (buffy disasm).
  std::string disassemble() const;

  // ---- filled by the loader ----
  struct LineEntry {
    int pc;
    CodeLocation loc;
  };
  ShaderType type_ = ShaderType::Surface;
  std::string name_;
  std::string slc_path_;
  std::vector<Symbol> symbols_;
  std::vector<int> params_;
  std::vector<Instruction> code_;
  int main_begin_ = 0;
  std::vector<std::string> files_;
  std::vector<LineEntry> lines_;  // sorted by pc
  std::vector<VarScope> var_scopes_;
  bool uses_lighting_ = false;    // has an illuminate/solar (light) or light built-ins
  bool uses_dtime_ = false;       // the shader line's `dtime` flag: it calls Dtime
};

// Loads and validates .slc text. `name` is used in diagnostics (the file name). Returns null
// after reporting every error to the sink (never crashes or hangs on bad input).
std::shared_ptr<const Program> load_slc_text(std::string_view text, std::string_view name,
                                             DiagnosticSink& sink);
// Reads the file, then as load_slc_text.
std::shared_ptr<const Program> load_slc_file(const std::string& path, DiagnosticSink& sink);

}  // namespace slander
