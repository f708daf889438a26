// Internal to giles: the Lowerer (checking + code generation, see lower.h) and its helpers,
// shared by the lower_*.cpp files: lower_symbols.cpp (symbols, names, constants, conversions),
// lower_expr.cpp (expressions), lower_call.cpp (built-in and user calls, inlining),
// lower_stmt.cpp (statements), lower.cpp (passes and the entry points).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "builtins.h"
#include "lower.h"
#include "slander/slc_text.h"
#include "storage.h"

namespace giles::lowering {


inline constexpr int kInf = 1 << 28;
inline constexpr size_t kMaxInstructions = 2'000'000;  // the default of Options::max_instructions
inline constexpr size_t kMaxInlineDepth = 64;

inline std::string fmt_num(double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

inline int ncomp(Base b) {
  switch (b) {
    case Base::Float: return 1;
    case Base::Matrix: return 16;
    case Base::Color:
    case Base::Point:
    case Base::Vector:
    case Base::Normal: return 3;
    default: return 0;
  }
}

inline bool is_triple_base(Base b) { return ncomp(b) == 3; }
inline bool is_pointlike_base(Base b) { return b == Base::Point || b == Base::Vector || b == Base::Normal; }

// A compile-time constant value.
struct ConstVal {
  Type type;
  std::vector<double> nums;
  std::vector<std::string> strs;
};

struct Val {
  int sym = -1;
  Type type;
  bool varying = false;
  bool ok() const { return sym >= 0 && type.base != Base::Error; }
};

struct Var {
  int sym = -1;
  Type type;
  Storage declared = Storage::Default;
  SymKind kind = SymKind::Local;
  bool readonly = false;
  bool global = false;
  int global_access = 2;
  std::string name;  // as written (for messages)
  int begin_pc = -1;  // declared locals and formals: where the scope starts (debug data)
};

struct LVal {
  Var var;
  int index = -1;  // array element index symbol
  Type type;       // type of what is stored
  bool index_varying = false;
};

struct Scope;
struct FuncEntry {
  std::shared_ptr<FuncDef> def;
  std::shared_ptr<Scope> env;  // visible names where it was defined (nested functions)
};
struct Scope {
  std::unordered_map<std::string, Var> vars;
  std::unordered_map<std::string, std::vector<FuncEntry>> funcs;
};

struct Frame {
  const FuncDef* def = nullptr;
  int ret_sym = -1;
  Type ret;
  int entry_varying_depth = 0;
  bool ret_varying = false;
  bool saw_return = false;
};

struct Pending {
  Severity sev;
  SourceLoc loc;
  std::string msg;
};

struct UserLocal {
  int sym;
  SourceLoc loc;
  std::string name;
};

class Lowerer {
 public:
  explicit Lowerer(DiagEngine& d, size_t max_instructions = kMaxInstructions)
      : diags_(d), max_instructions_(max_instructions) {}

  bool lower(const TranslationUnit& tu, Program& out);
  bool condition(const Expr& e, const std::string& kind, const std::vector<ExternalSymbol>& ext,
                 Program& out, std::string& result, bool as_value, const NameBindings& names);

 private:
  // ---- pass state ----
  void reset();
  void run_shader(const TranslationUnit& tu, const FuncDef& shader);
  void check_functions_only(const TranslationUnit& tu);

  // ---- diagnostics (held until the final pass) ----
  void error(SourceLoc loc, std::string m) { pending_.push_back({Severity::Error, loc, std::move(m)}); ++errors_; }
  void warning(SourceLoc loc, std::string m) { pending_.push_back({Severity::Warning, loc, std::move(m)}); }

  // ---- symbols ----
  int add_sym(SymKind k, std::string name, Type t, bool varying);
  std::string unique_name(const std::string& base);
  int new_temp(Type t, bool varying, const char* prefix = "$t");
  int konst(const ConstVal& c);
  int konst_float(double v);
  int konst_string(const std::string& s);
  Val const_val(const ConstVal& c) { return Val{konst(c), c.type, false}; }
  Val sym_val(int s) { return Val{s, prog_.syms[static_cast<size_t>(s)].type, prog_.syms[static_cast<size_t>(s)].varying}; }

  // ---- emission ----
  size_t pc() const { return prog_.code.size(); }
  // Appends an instruction and returns its index, or kNoInstr once the program is full (the
  // "shader too large" error): every patch of an emitted instruction checks `at < code.size()`.
  static constexpr size_t kNoInstr = static_cast<size_t>(-1);
  size_t emit(std::string op, std::vector<Operand> ops);
  static Operand S(int s) { return Operand{Operand::Sym, s, {}}; }
  static Operand Lb(size_t pc) { return Operand{Operand::Label, static_cast<int>(pc), {}}; }
  static Operand Str(std::string s) { return Operand{Operand::Str, 0, std::move(s)}; }
  static Operand Int(int i) { return Operand{Operand::Int, i, {}}; }
  static Operand Bi(std::string id) { return Operand{Operand::Builtin, 0, std::move(id)}; }

  // ---- names ----
  Var* find_var(const std::string& name);
  std::optional<Var> lookup_var(const std::string& name, SourceLoc loc, bool report);
  std::vector<FuncEntry> lookup_funcs(const std::string& name);
  void bind(const std::string& name, Var v) { scopes_.back()->vars[name] = std::move(v); }
  // Records the scopes of the variables declared in `s`, ending here (Program::vars).
  void close_scope(const Scope& s);
  void pop_scope() {
    close_scope(*scopes_.back());
    scopes_.pop_back();
  }

  // ---- constants ----
  bool const_eval(const Expr& e, const Type& expected, ConstVal& out, int depth = 0);

  // ---- expressions ----
  Val gen(const Expr& e, const Type& expected, int into = -1);
  Val gen_cond(const Expr& e);
  Val gen_binary(const Expr& e, const Type& expected, int into);
  Val gen_assign(const Expr& e, int into);
  Val gen_call(const Expr& e, const Type& expected, int into);
  Val gen_builtin(const Expr& e, const std::vector<const BuiltinSig*>& cands,
                  const Type& expected, int into);
  Val gen_user_call(const Expr& e, const FuncEntry& f, std::vector<Val>& vals,
                    std::vector<std::optional<LVal>>& lvals);
  Val gen_cast(const Expr& e, int into);
  Val gen_tuple(const Expr& e, const Type& expected, int into);
  std::optional<LVal> gen_lvalue(const Expr& e, bool report);
  Val read_lvalue(const LVal& lv, SourceLoc loc);
  void store(const LVal& lv, Val v, SourceLoc loc);
  Val convert(Val v, const Type& to, SourceLoc loc, bool explicit_cast = false);
  int dest_for(const Type& t, bool varying, int into);
  // A diagnostic that applies once the storage pass has found `sym` varying.
  void if_varying(int sym, Severity sev, SourceLoc loc, std::string m) {
    deferred_.push_back({sym, pending_.size(), {sev, loc, std::move(m)}});
  }
  void apply_storage();
  void mark_read(int sym) { if (sym >= 0 && static_cast<size_t>(sym) < read_.size()) read_[static_cast<size_t>(sym)] = true; }

  // ---- statements ----
  void gen_stmt(const Stmt& s);
  void gen_block(const Stmt& s, bool new_scope = true);
  void gen_decl(const Stmt& s);
  void gen_light_stmt(const Stmt& s);
  void gen_gather(const Stmt& s);
  void check_function_body(const FuncEntry& f);

  DiagEngine& diags_;
  size_t max_instructions_;
  Program prog_;
  std::string kind_;  // shader kind
  std::vector<std::shared_ptr<Scope>> scopes_;
  std::unordered_map<std::string, std::vector<FuncEntry>> top_funcs_;
  std::unordered_map<std::string, int> global_syms_;
  std::map<std::string, int> const_syms_;
  std::set<std::string> used_names_;
  std::unordered_map<std::string, int> instance_count_;
  std::vector<Frame> frames_;
  std::vector<const FuncDef*> inline_stack_;
  std::set<const FuncDef*> inlined_;
  std::vector<FuncEntry> defined_;  // every function definition seen (for unused-body checks)
  std::set<const FuncDef*> missing_return_reported_;
  std::vector<Pending> pending_;
  std::vector<UserLocal> user_locals_;
  std::vector<bool> read_;
  int errors_ = 0;
  int temp_counter_ = 0;
  int varying_depth_ = 0;
  int loop_depth_ = 0;
  int light_block_ = 0;  // inside illuminance/illuminate/solar
  bool fatal_ = false;
  SourceLoc loc_;
  StorageInfo storage_;                               // per symbol, for the storage pass
  struct Deferred {
    int sym;
    size_t at;  // its place among the pending diagnostics
    Pending p;
  };
  std::vector<Deferred> deferred_;  // see if_varying()
  std::unordered_map<std::string, int> local_count_by_name_;
};

int arg_cost(const Type& from, const Type& to, bool output);
int ret_cost(const Type& ret, const Type& expected);
int builtin_cost(const BuiltinSig& s, const std::vector<Val>& vals,
                 const std::vector<std::optional<LVal>>& lvals);

}  // namespace giles::lowering
