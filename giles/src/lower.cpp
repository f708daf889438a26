// Checking + lowering of SL to the register-form Program (see lower.h for the overall shape).
#include "lower.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>

#include "builtins.h"

namespace giles {

namespace {

constexpr int kInf = 1 << 28;
constexpr size_t kMaxInstructions = 2'000'000;
constexpr size_t kMaxInlineDepth = 64;
constexpr int kMaxPasses = 64;

std::string fmt_num(double v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string quote(const std::string& s) {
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

int ncomp(Base b) {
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

bool is_triple_base(Base b) { return ncomp(b) == 3; }
bool is_pointlike_base(Base b) { return b == Base::Point || b == Base::Vector || b == Base::Normal; }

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
  Lowerer(DiagEngine& d) : diags_(d) {}

  bool lower(const TranslationUnit& tu, Program& out);
  bool condition(const Expr& e, const std::string& kind, const std::vector<ExternalSymbol>& ext,
                 Program& out, std::string& result);

 private:
  // ---- pass state ----
  void reset_pass();
  void run_shader_pass(const TranslationUnit& tu, const FuncDef& shader);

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
  void note_write(const Var& var, bool value_varying, SourceLoc loc);
  void mark_read(int sym) { if (sym >= 0 && static_cast<size_t>(sym) < read_.size()) read_[static_cast<size_t>(sym)] = true; }

  // ---- statements ----
  void gen_stmt(const Stmt& s);
  void gen_block(const Stmt& s, bool new_scope = true);
  void gen_decl(const Stmt& s);
  void gen_light_stmt(const Stmt& s);
  void gen_gather(const Stmt& s);
  void check_function_body(const FuncEntry& f);

  DiagEngine& diags_;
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
  std::set<std::string> varying_needed_;      // inferred (persists across passes)
  std::set<std::string> needs_varying_now_;   // found during this pass
  std::unordered_map<std::string, int> local_count_by_name_;
};

// ============================================================================================
// symbols and emission

int Lowerer::add_sym(SymKind k, std::string name, Type t, bool varying) {
  Symbol s;
  s.kind = k;
  s.name = std::move(name);
  s.type = t;
  s.varying = varying;
  prog_.syms.push_back(std::move(s));
  read_.push_back(false);
  return static_cast<int>(prog_.syms.size() - 1);
}

std::string Lowerer::unique_name(const std::string& base) {
  if (used_names_.insert(base).second) return base;
  for (int n = 2;; ++n) {
    std::string c = base + "." + std::to_string(n);
    if (used_names_.insert(c).second) return c;
  }
}

int Lowerer::new_temp(Type t, bool varying, const char* prefix) {
  return add_sym(SymKind::Temp, prefix + std::to_string(temp_counter_++), t, varying);
}

int Lowerer::konst(const ConstVal& c) {
  std::string key = type_name(c.type) + ":";
  std::vector<std::string> vals;
  if (c.type.base == Base::String)
    for (const auto& s : c.strs) vals.push_back(quote(s));
  else
    for (double d : c.nums) vals.push_back(fmt_num(d));
  for (const auto& v : vals) key += v + " ";
  auto it = const_syms_.find(key);
  if (it != const_syms_.end()) return it->second;
  int s = add_sym(SymKind::Const, "$c" + std::to_string(const_syms_.size()), c.type, false);
  prog_.syms[static_cast<size_t>(s)].values = std::move(vals);
  const_syms_[key] = s;
  return s;
}

int Lowerer::konst_float(double v) {
  ConstVal c;
  c.type = Type{Base::Float, -1};
  c.nums = {v};
  return konst(c);
}

int Lowerer::konst_string(const std::string& s) {
  ConstVal c;
  c.type = Type{Base::String, -1};
  c.strs = {s};
  return konst(c);
}

size_t Lowerer::emit(std::string op, std::vector<Operand> ops) {
  if (prog_.code.size() >= kMaxInstructions) {
    if (!fatal_) error(loc_, "shader too large: more than 2000000 instructions after inlining");
    fatal_ = true;
    return prog_.code.size() ? prog_.code.size() - 1 : 0;
  }
  prog_.code.push_back(Instr{std::move(op), std::move(ops), loc_});
  return prog_.code.size() - 1;
}

// ============================================================================================
// names

Var* Lowerer::find_var(const std::string& name) {
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    auto f = (*it)->vars.find(name);
    if (f != (*it)->vars.end()) return &f->second;
  }
  return nullptr;
}

std::optional<Var> Lowerer::lookup_var(const std::string& name, SourceLoc loc, bool report) {
  if (Var* v = find_var(name)) return *v;
  for (const auto& g : global_vars()) {
    if (name != g.name) continue;
    int access = global_access(kind_, name, light_block_ > 0);
    if (access == 0) {
      if (report) {
        bool light_only = name == "L" || name == "Cl" || name == "Ol";
        if (light_only && global_access(kind_, name, true) > 0)
          error(loc, "'" + name + "' is only available inside " +
                         std::string(kind_ == "light" ? "illuminate or solar" : "illuminance"));
        else
          error(loc, "'" + name + "' is not available in " + kind_ + " shaders");
      }
      return std::nullopt;
    }
    auto it = global_syms_.find(name);
    int s;
    if (it == global_syms_.end()) {
      s = add_sym(SymKind::Global, name, Type{g.base, -1}, g.varying);
      global_syms_[name] = s;
    } else {
      s = it->second;
    }
    Var v;
    v.sym = s;
    v.type = Type{g.base, -1};
    v.kind = SymKind::Global;
    v.global = true;
    v.global_access = access;
    v.readonly = access < 2;
    v.name = name;
    v.declared = g.varying ? Storage::Varying : Storage::Uniform;
    return v;
  }
  if (report) error(loc, "undeclared variable '" + name + "'");
  return std::nullopt;
}

std::vector<FuncEntry> Lowerer::lookup_funcs(const std::string& name) {
  std::vector<FuncEntry> out;
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    auto f = (*it)->funcs.find(name);
    if (f != (*it)->funcs.end())
      for (const auto& e : f->second) out.push_back(e);
  }
  auto t = top_funcs_.find(name);
  if (t != top_funcs_.end())
    for (const auto& e : t->second) out.push_back(e);
  return out;
}

// ============================================================================================
// constants

bool Lowerer::const_eval(const Expr& e, const Type& expected, ConstVal& out, int depth) {
  if (depth > 64) return false;
  switch (e.kind) {
    case ExprKind::Number:
      out.type = Type{Base::Float, -1};
      out.nums = {e.num};
      return true;
    case ExprKind::String:
      out.type = Type{Base::String, -1};
      out.strs = {e.str};
      return true;
    case ExprKind::Ident:
      if (e.name == "PI" && !find_var("PI")) {
        out.type = Type{Base::Float, -1};
        out.nums = {3.14159265358979323846};
        return true;
      }
      return false;
    case ExprKind::Tuple: {
      if (e.args.size() != 3 && e.args.size() != 16) return false;
      std::vector<double> v;
      for (const auto& a : e.args) {
        ConstVal c;
        if (!const_eval(*a, Type{Base::Float, -1}, c, depth + 1) || !c.type.scalar(Base::Float))
          return false;
        v.push_back(c.nums[0]);
      }
      if (e.args.size() == 16) out.type = Type{Base::Matrix, -1};
      else out.type = Type{is_triple_base(expected.base) && !expected.is_array() ? expected.base : Base::Point, -1};
      out.nums = v;
      return true;
    }
    case ExprKind::Cast: {
      if (e.has_space) return false;
      ConstVal c;
      if (!const_eval(*e.args[0], e.cast_type, c, depth + 1)) return false;
      Base to = e.cast_type.base;
      if (c.type.is_array()) return false;
      if (c.type.base == to) {
        out = c;
        return true;
      }
      if (c.type.base == Base::Float && is_triple_base(to)) {
        out.type = Type{to, -1};
        out.nums = {c.nums[0], c.nums[0], c.nums[0]};
        return true;
      }
      if (c.type.base == Base::Float && to == Base::Matrix) {
        out.type = Type{to, -1};
        out.nums.assign(16, 0.0);
        for (int i = 0; i < 4; ++i) out.nums[static_cast<size_t>(i * 5)] = c.nums[0];
        return true;
      }
      if (is_pointlike_base(c.type.base) && is_pointlike_base(to)) {
        out = c;
        out.type.base = to;
        return true;
      }
      if (is_triple_base(c.type.base) && is_triple_base(to)) {
        out = c;
        out.type.base = to;
        return true;
      }
      return false;
    }
    case ExprKind::Unary: {
      if (e.name != "-") return false;
      if (!const_eval(*e.args[0], expected, out, depth + 1)) return false;
      if (out.type.base == Base::String || out.type.is_array()) return false;
      for (double& d : out.nums) d = -d;
      return true;
    }
    case ExprKind::Binary: {
      const std::string& op = e.name;
      if (op != "+" && op != "-" && op != "*" && op != "/") return false;
      ConstVal a, b;
      if (!const_eval(*e.args[0], expected, a, depth + 1) ||
          !const_eval(*e.args[1], expected, b, depth + 1))
        return false;
      if (a.type.is_array() || b.type.is_array()) return false;
      bool af = a.type.base == Base::Float, bf = b.type.base == Base::Float;
      bool at = is_triple_base(a.type.base), bt = is_triple_base(b.type.base);
      if (!((af || at) && (bf || bt))) return false;
      if (at && bt && a.type.base != b.type.base) return false;
      Type rt = at ? a.type : b.type;
      size_t n = (at || bt) ? 3 : 1;
      out.type = rt;
      out.nums.clear();
      for (size_t i = 0; i < n; ++i) {
        double x = a.nums[af ? 0 : i], y = b.nums[bf ? 0 : i];
        double r = op == "+" ? x + y : op == "-" ? x - y : op == "*" ? x * y : (y == 0 ? NAN : x / y);
        if (!std::isfinite(r)) return false;
        out.nums.push_back(r);
      }
      return true;
    }
    case ExprKind::Call: {
      // Pure float math on constants folds (so `float a = radians(30)` is a constant default).
      if (!lookup_funcs(e.name).empty() || e.args.empty() || e.args.size() > 3) return false;
      std::vector<double> x;
      for (const auto& a : e.args) {
        ConstVal c;
        if (!const_eval(*a, Type{Base::Float, -1}, c, depth + 1) || !c.type.scalar(Base::Float)) return false;
        x.push_back(c.nums[0]);
      }
      const std::string& n = e.name;
      size_t k = x.size();
      double r;
      if (k == 1 && n == "radians") r = x[0] * 3.14159265358979323846 / 180;
      else if (k == 1 && n == "degrees") r = x[0] * 180 / 3.14159265358979323846;
      else if (k == 1 && n == "sin") r = std::sin(x[0]);
      else if (k == 1 && n == "cos") r = std::cos(x[0]);
      else if (k == 1 && n == "tan") r = std::tan(x[0]);
      else if (k == 1 && n == "asin") r = std::asin(x[0]);
      else if (k == 1 && n == "acos") r = std::acos(x[0]);
      else if (k == 1 && n == "atan") r = std::atan(x[0]);
      else if (k == 2 && n == "atan") r = std::atan2(x[0], x[1]);
      else if (k == 1 && n == "sqrt") r = std::sqrt(x[0]);
      else if (k == 1 && n == "exp") r = std::exp(x[0]);
      else if (k == 1 && n == "log") r = std::log(x[0]);
      else if (k == 2 && n == "pow") r = std::pow(x[0], x[1]);
      else if (k == 1 && n == "abs") r = std::fabs(x[0]);
      else if (k == 1 && n == "floor") r = std::floor(x[0]);
      else if (k == 1 && n == "ceil") r = std::ceil(x[0]);
      else if (k == 2 && n == "min") r = std::min(x[0], x[1]);
      else if (k == 2 && n == "max") r = std::max(x[0], x[1]);
      else if (k == 3 && n == "clamp") r = std::min(std::max(x[0], x[1]), x[2]);
      else return false;
      if (!std::isfinite(r)) return false;
      out.type = Type{Base::Float, -1};
      out.nums = {r};
      return true;
    }
    case ExprKind::ArrayLit: {
      Type el = expected.element();
      out.type = Type{Base::Error, static_cast<int>(e.args.size())};
      for (const auto& a : e.args) {
        ConstVal c;
        if (!const_eval(*a, el, c, depth + 1) || c.type.is_array()) return false;
        if (el.base != Base::Error && c.type.base != el.base) {
          if (c.type.base == Base::Float && is_triple_base(el.base)) {
            c.nums = {c.nums[0], c.nums[0], c.nums[0]};
            c.type.base = el.base;
          } else if (is_triple_base(c.type.base) && is_triple_base(el.base)) {
            c.type.base = el.base;
          } else {
            return false;
          }
        }
        if (out.type.base == Base::Error) out.type.base = c.type.base;
        if (c.type.base != out.type.base) return false;
        out.nums.insert(out.nums.end(), c.nums.begin(), c.nums.end());
        out.strs.insert(out.strs.end(), c.strs.begin(), c.strs.end());
      }
      if (out.type.base == Base::Error) out.type.base = el.base == Base::Error ? Base::Float : el.base;
      return true;
    }
    default: return false;
  }
}

// ============================================================================================
// conversions and storage

Val Lowerer::convert(Val v, const Type& to, SourceLoc loc, bool explicit_cast) {
  if (!v.ok() || to.base == Base::Error) return v;
  if (v.type == to) return v;
  if (to.is_array() || v.type.is_array()) {
    if (to.is_array() && v.type.is_array() && to.base == v.type.base &&
        (to.array == 0 || v.type.array == to.array))
      return v;
    error(loc, "cannot convert " + type_name(v.type) + " to " + type_name(to));
    return Val{};
  }
  Base f = v.type.base, t = to.base;
  if (is_pointlike_base(f) && is_pointlike_base(t)) return Val{v.sym, to, v.varying};
  const Symbol& vs = prog_.syms[static_cast<size_t>(v.sym)];
  if (f == Base::Float && (is_triple_base(t) || t == Base::Matrix)) {
    if (vs.kind == SymKind::Const) {
      ConstVal c;
      c.type = to;
      double x = std::strtod(vs.values[0].c_str(), nullptr);
      if (t == Base::Matrix) {
        c.nums.assign(16, 0.0);
        for (int i = 0; i < 4; ++i) c.nums[static_cast<size_t>(i * 5)] = x;
      } else {
        c.nums = {x, x, x};
      }
      return const_val(c);
    }
    int d = new_temp(to, v.varying);
    mark_read(v.sym);
    emit("mov", {S(d), S(v.sym)});
    return Val{d, to, v.varying};
  }
  if (is_triple_base(f) && is_triple_base(t) && explicit_cast) {
    // colour <-> point-like: component by component
    int c[3];
    for (int i = 0; i < 3; ++i) {
      c[i] = new_temp(Type{Base::Float, -1}, v.varying);
      emit("compget", {S(c[i]), S(v.sym), S(konst_float(i))});
    }
    mark_read(v.sym);
    int d = new_temp(to, v.varying);
    emit("triple", {S(d), S(c[0]), S(c[1]), S(c[2])});
    return Val{d, to, v.varying};
  }
  if (is_triple_base(f) && is_triple_base(t))
    error(loc, "cannot mix " + std::string(base_name(f)) + " and " + base_name(t) +
                   " (write an explicit cast)");
  else
    error(loc, "cannot convert " + type_name(v.type) + " to " + type_name(to));
  return Val{};
}

// The symbol an operation of type t writes: `into` when that is safe, else a new temporary.
int Lowerer::dest_for(const Type& t, bool varying, int into) {
  if (into >= 0) {
    Symbol& d = prog_.syms[static_cast<size_t>(into)];
    if (d.type == t || (d.type.is_pointlike() && t.is_pointlike())) {
      if (d.kind == SymKind::Temp) {
        d.varying = d.varying || varying;
        return into;
      }
      if (d.varying || !varying) return into;
    }
  }
  return new_temp(t, varying);
}

void Lowerer::note_write(const Var& var, bool value_varying, SourceLoc loc) {
  bool need = value_varying || varying_depth_ > 0;
  if (!need) return;
  const Symbol& s = prog_.syms[static_cast<size_t>(var.sym)];
  if (s.varying || s.kind == SymKind::Temp) return;
  if (var.declared == Storage::Default && s.kind == SymKind::Local) {
    needs_varying_now_.insert(s.name);
    return;
  }
  std::string what = s.kind == SymKind::Param ? "uniform parameter" : "uniform variable";
  if (value_varying)
    error(loc, "cannot assign a varying value to " + what + " '" + var.name + "'");
  else
    error(loc, "cannot assign to " + what + " '" + var.name + "' under a varying condition");
}

// ============================================================================================
// expressions

std::optional<LVal> Lowerer::gen_lvalue(const Expr& e, bool report) {
  if (e.kind == ExprKind::Ident) {
    if (e.name == "PI" && !find_var("PI")) {
      if (report) error(e.loc, "cannot assign to the constant 'PI'");
      return std::nullopt;
    }
    auto v = lookup_var(e.name, e.loc, report);
    if (!v) return std::nullopt;
    LVal lv;
    lv.var = *v;
    lv.type = v->type;
    return lv;
  }
  if (e.kind == ExprKind::Index && e.args[0]->kind == ExprKind::Ident) {
    auto v = lookup_var(e.args[0]->name, e.args[0]->loc, report);
    if (!v) return std::nullopt;
    if (!v->type.is_array()) {
      if (report) error(e.loc, "'" + v->name + "' is not an array");
      return std::nullopt;
    }
    Val ix = convert(gen(*e.args[1], Type{Base::Float, -1}), Type{Base::Float, -1}, e.args[1]->loc);
    if (!ix.ok()) return std::nullopt;
    mark_read(ix.sym);
    LVal lv;
    lv.var = *v;
    lv.index = ix.sym;
    lv.index_varying = ix.varying;
    lv.type = v->type.element();
    return lv;
  }
  if (report) error(e.loc, "this expression cannot be assigned to");
  return std::nullopt;
}

Val Lowerer::read_lvalue(const LVal& lv, SourceLoc loc) {
  mark_read(lv.var.sym);
  if (lv.index < 0) return sym_val(lv.var.sym);
  bool varying = prog_.syms[static_cast<size_t>(lv.var.sym)].varying || lv.index_varying;
  int d = new_temp(lv.type, varying);
  SourceLoc save = loc_;
  loc_ = loc;
  emit("arrget", {S(d), S(lv.var.sym), S(lv.index)});
  loc_ = save;
  return Val{d, lv.type, varying};
}

void Lowerer::store(const LVal& lv, Val v, SourceLoc loc) {
  if (!v.ok()) return;
  if (lv.var.readonly) {
    if (lv.var.global)
      error(loc, "cannot assign to '" + lv.var.name + "' in " + kind_ + " shaders (read-only)");
    else if (lv.var.kind == SymKind::Const)
      error(loc, "cannot assign to the constant '" + lv.var.name + "'");
    else
      error(loc, "cannot assign to '" + lv.var.name + "': function parameters are read-only unless declared output");
    return;
  }
  if (lv.var.type.is_array() && lv.index < 0) {
    error(loc, "cannot assign whole arrays");
    return;
  }
  // `mov` itself casts float -> triple/matrix: no temporary needed for a plain variable.
  bool mov_casts = lv.index < 0 && v.type.scalar(Base::Float) &&
                   (lv.type.is_triple() || lv.type.scalar(Base::Matrix));
  if (!mov_casts) v = convert(v, lv.type, loc);
  if (!v.ok()) return;
  SourceLoc save = loc_;
  loc_ = loc;
  note_write(lv.var, v.varying || lv.index_varying, loc);
  mark_read(v.sym);
  if (lv.index >= 0) {
    emit("arrset", {S(lv.var.sym), S(lv.index), S(v.sym)});
  } else if (v.sym != lv.var.sym) {
    emit("mov", {S(lv.var.sym), S(v.sym)});
  }
  loc_ = save;
}

Val Lowerer::gen_cond(const Expr& e) {
  Val c = gen(e, Type{Base::Float, -1});
  if (!c.ok()) return c;
  if (!c.type.scalar(Base::Float)) {
    error(e.loc, "a condition must be a relation or a float, not " + type_name(c.type));
    return Val{};
  }
  mark_read(c.sym);
  return c;
}

Val Lowerer::gen(const Expr& e, const Type& expected, int into) {
  if (fatal_) return Val{};
  SourceLoc save = loc_;
  loc_ = e.loc;
  Val r;
  switch (e.kind) {
    case ExprKind::Number:
      r = Val{konst_float(e.num), Type{Base::Float, -1}, false};
      break;
    case ExprKind::String:
      r = Val{konst_string(e.str), Type{Base::String, -1}, false};
      break;
    case ExprKind::Ident: {
      if (e.name == "PI" && !find_var("PI")) {
        r = Val{konst_float(3.14159265358979323846), Type{Base::Float, -1}, false};
        break;
      }
      auto v = lookup_var(e.name, e.loc, true);
      if (v) {
        r = sym_val(v->sym);
        r.type = v->type;
        mark_read(v->sym);
      }
      break;
    }
    case ExprKind::Index: {
      Val base = gen(*e.args[0], Type{});
      if (!base.ok()) break;
      Val ix = convert(gen(*e.args[1], Type{Base::Float, -1}), Type{Base::Float, -1}, e.args[1]->loc);
      if (!ix.ok()) break;
      loc_ = e.loc;
      mark_read(base.sym);
      mark_read(ix.sym);
      if (base.type.is_array()) {
        int d = dest_for(base.type.element(), base.varying || ix.varying, into);
        emit("arrget", {S(d), S(base.sym), S(ix.sym)});
        r = Val{d, base.type.element(), base.varying || ix.varying};
      } else if (base.type.is_triple()) {
        int d = dest_for(Type{Base::Float, -1}, base.varying || ix.varying, into);
        emit("compget", {S(d), S(base.sym), S(ix.sym)});
        r = Val{d, Type{Base::Float, -1}, base.varying || ix.varying};
      } else if (base.type.scalar(Base::String)) {
        error(e.loc, "channel selection '[...]' is only allowed on the file name of texture(), environment() or shadow()");
      } else {
        error(e.loc, "cannot index a " + type_name(base.type));
      }
      break;
    }
    case ExprKind::Call: r = gen_call(e, expected, into); break;
    case ExprKind::Tuple: r = gen_tuple(e, expected, into); break;
    case ExprKind::Cast: r = gen_cast(e, into); break;
    case ExprKind::Unary: {
      ConstVal c;
      if (e.name == "-" && const_eval(e, expected, c)) {
        r = const_val(c);
        break;
      }
      Val a = gen(*e.args[0], e.name == "!" ? Type{Base::Float, -1} : expected);
      if (!a.ok()) break;
      loc_ = e.loc;
      mark_read(a.sym);
      if (e.name == "!") {
        if (!a.type.scalar(Base::Float)) {
          error(e.loc, "'!' needs a relation or a float, not " + type_name(a.type));
          break;
        }
        int d = dest_for(a.type, a.varying, into);
        emit("not", {S(d), S(a.sym)});
        r = Val{d, a.type, a.varying};
      } else {
        if (a.type.is_array() || a.type.base == Base::String) {
          error(e.loc, "cannot negate a " + type_name(a.type));
          break;
        }
        int d = dest_for(a.type, a.varying, into);
        emit("neg", {S(d), S(a.sym)});
        r = Val{d, a.type, a.varying};
      }
      break;
    }
    case ExprKind::Binary: r = gen_binary(e, expected, into); break;
    case ExprKind::Ternary: {
      Val c = gen_cond(*e.args[0]);
      Val a = gen(*e.args[1], expected);
      Val b = gen(*e.args[2], expected.base != Base::Error ? expected : a.type);
      if (!c.ok() || !a.ok() || !b.ok()) break;
      Type t = a.type;
      if (!(a.type == b.type)) {
        if (a.type.scalar(Base::Float) && (b.type.is_triple() || b.type.scalar(Base::Matrix))) t = b.type;
        else if (b.type.scalar(Base::Float) && (a.type.is_triple() || a.type.scalar(Base::Matrix))) t = a.type;
        else if (a.type.is_pointlike() && b.type.is_pointlike()) t = a.type;
        else {
          error(e.loc, "the two branches of '?:' have different types (" + type_name(a.type) +
                           " and " + type_name(b.type) + ")");
          break;
        }
      }
      if (t.is_array()) {
        error(e.loc, "'?:' cannot select whole arrays");
        break;
      }
      a = convert(a, t, e.args[1]->loc);
      b = convert(b, t, e.args[2]->loc);
      if (!a.ok() || !b.ok()) break;
      loc_ = e.loc;
      mark_read(a.sym);
      mark_read(b.sym);
      bool vy = c.varying || a.varying || b.varying;
      int d = dest_for(t, vy, into);
      if (d == a.sym || d == b.sym || d == c.sym) d = new_temp(t, vy);
      emit("select", {S(d), S(c.sym), S(a.sym), S(b.sym)});
      r = Val{d, t, vy};
      break;
    }
    case ExprKind::Assign: r = gen_assign(e, into); break;
    case ExprKind::ArrayLit:
      error(e.loc, "an array constant {...} is only allowed as an initializer");
      break;
  }
  loc_ = save;
  return r;
}

Val Lowerer::gen_tuple(const Expr& e, const Type& expected, int into) {
  size_t n = e.args.size();
  if (n != 3 && n != 16) {
    error(e.loc, "a tuple must have 3 (point, vector, normal, color) or 16 (matrix) elements, not " +
                     std::to_string(n));
    for (const auto& a : e.args) gen(*a, Type{});
    return Val{};
  }
  Type t{n == 16 ? Base::Matrix : (expected.is_triple() ? expected.base : Base::Point), -1};
  ConstVal c;
  if (const_eval(e, t, c)) return const_val(c);
  std::vector<Operand> ops;
  bool vy = false;
  std::vector<int> parts;
  for (const auto& a : e.args) {
    Val v = convert(gen(*a, Type{Base::Float, -1}), Type{Base::Float, -1}, a->loc);
    if (!v.ok()) return Val{};
    mark_read(v.sym);
    vy = vy || v.varying;
    parts.push_back(v.sym);
  }
  loc_ = e.loc;
  int d = dest_for(t, vy, into);
  if (std::find(parts.begin(), parts.end(), d) != parts.end()) d = new_temp(t, vy);
  ops.push_back(S(d));
  for (int p : parts) ops.push_back(S(p));
  emit(n == 16 ? "matrix" : "triple", std::move(ops));
  return Val{d, t, vy};
}

Val Lowerer::gen_cast(const Expr& e, int into) {
  const Type& to = e.cast_type;
  if (!e.has_space) {
    ConstVal c;
    if (const_eval(e, to, c)) return const_val(c);
  }
  Type inner_expected = to;
  Val v = gen(*e.args[0], inner_expected);
  if (!v.ok()) return v;
  loc_ = e.loc;
  if (to.base == Base::String || to.base == Base::Float) {
    if (!(v.type == to)) {
      error(e.loc, "cannot cast " + type_name(v.type) + " to " + type_name(to));
      return Val{};
    }
    if (e.has_space) error(e.loc, "a space name is only allowed for point, vector, normal, color and matrix");
    return v;
  }
  v = convert(v, to, e.loc, true);
  if (!v.ok()) return v;
  if (!e.has_space) return v;
  if (to.base == Base::Color) {
    std::string sp = e.space;
    if (sp == "rgb" || sp == "RGB") return v;
  }
  mark_read(v.sym);
  int d = dest_for(to, v.varying, into);
  if (d == v.sym) d = new_temp(to, v.varying);
  emit("fromspace", {S(d), Str(e.space), S(v.sym)});
  return Val{d, to, v.varying};
}

Val Lowerer::gen_binary(const Expr& e, const Type& expected, int into) {
  const std::string& op = e.name;
  bool arith = op == "+" || op == "-" || op == "*" || op == "/";
  if (arith) {
    ConstVal c;
    if (const_eval(e, expected, c)) return const_val(c);
  }
  bool logic = op == "&&" || op == "||";
  bool rel = op == "<" || op == ">" || op == "<=" || op == ">=";
  bool eq = op == "==" || op == "!=";
  Type ea = arith ? expected : (logic || rel) ? Type{Base::Float, -1} : Type{};
  Val a = gen(*e.args[0], ea);
  Type eb = ea;
  if (arith && ea.base == Base::Error && a.ok() && a.type.is_triple()) eb = a.type;
  if ((eq || op == "." || op == "^") && a.ok() && a.type.is_triple()) eb = a.type;
  Val b = gen(*e.args[1], eb);
  if (!a.ok() || !b.ok()) return Val{};
  loc_ = e.loc;
  auto bad = [&]() {
    error(e.loc, "operator '" + op + "' cannot be applied to " + type_name(a.type) + " and " +
                     type_name(b.type));
    return Val{};
  };
  if (a.type.is_array() || b.type.is_array()) return bad();
  Base A = a.type.base, B = b.type.base;
  Type rt;
  std::string opname;
  if (logic || rel) {
    if (A != Base::Float || B != Base::Float) return bad();
    rt = Type{Base::Float, -1};
    opname = op == "&&" ? "and" : op == "||" ? "or" : op == "<" ? "lt" : op == ">" ? "gt" : op == "<=" ? "le" : "ge";
  } else if (eq) {
    if (A != B) {
      if (A == Base::Float && (is_triple_base(B) || B == Base::Matrix)) a = convert(a, b.type, e.loc);
      else if (B == Base::Float && (is_triple_base(A) || A == Base::Matrix)) b = convert(b, a.type, e.loc);
      else if (!(is_pointlike_base(A) && is_pointlike_base(B))) return bad();
    }
    rt = Type{Base::Float, -1};
    opname = op == "==" ? "eq" : "ne";
  } else if (op == ".") {
    if (!is_triple_base(A) || !is_triple_base(B)) return bad();
    if ((A == Base::Color) != (B == Base::Color)) return bad();
    rt = Type{Base::Float, -1};
    opname = "dot";
  } else if (op == "^") {
    if (!is_pointlike_base(A) || !is_pointlike_base(B)) return bad();
    rt = Type{Base::Vector, -1};
    opname = "cross";
  } else {
    opname = op == "+" ? "add" : op == "-" ? "sub" : op == "*" ? "mul" : "div";
    if (A == Base::String || B == Base::String) return bad();
    if (A == Base::Matrix || B == Base::Matrix) {
      if (op == "+" || op == "-") {
        if (A != B) return bad();
      }
      if (A == Base::Float) a = convert(a, b.type, e.loc);
      else if (B == Base::Float) b = convert(b, a.type, e.loc);
      else if (A != B) return bad();
      rt = Type{Base::Matrix, -1};
    } else if (A == Base::Float && B == Base::Float) {
      rt = a.type;
    } else if (A == Base::Float) {
      rt = b.type;
    } else if (B == Base::Float) {
      rt = a.type;
    } else if (A == Base::Color || B == Base::Color) {
      if (A != B) {
        error(e.loc, "cannot mix " + std::string(base_name(A)) + " and " + base_name(B) +
                         " in '" + op + "' (write an explicit cast)");
        return Val{};
      }
      rt = a.type;
    } else {
      // point-like arithmetic: point - point = vector, point +/- vector = point
      if (A == Base::Point && B == Base::Point) rt = Type{op == "-" ? Base::Vector : Base::Point, -1};
      else if (A == Base::Point || B == Base::Point) rt = Type{Base::Point, -1};
      else if (A == B) rt = a.type;
      else rt = Type{Base::Vector, -1};
    }
  }
  if (!a.ok() || !b.ok()) return Val{};
  mark_read(a.sym);
  mark_read(b.sym);
  bool vy = a.varying || b.varying;
  int d = dest_for(rt, vy, into);
  bool elementwise = (opname == "add" || opname == "sub" || opname == "mul" || opname == "div") &&
                     rt.base != Base::Matrix;
  if (!elementwise && (d == a.sym || d == b.sym)) d = new_temp(rt, vy);
  emit(opname, {S(d), S(a.sym), S(b.sym)});
  return Val{d, rt, vy};
}

Val Lowerer::gen_assign(const Expr& e, int into) {
  auto lv = gen_lvalue(*e.args[0], true);
  if (!lv) {
    gen(*e.args[1], Type{});
    return Val{};
  }
  if (lv->var.type.is_array() && lv->index < 0) {
    error(e.loc, "cannot assign whole arrays");
    return Val{};
  }
  const std::string& op = e.name;
  int target = (lv->index < 0 && !lv->var.readonly) ? lv->var.sym : -1;
  Val v;
  if (op == "=") {
    v = gen(*e.args[1], lv->type, target);
  } else {
    Val cur = read_lvalue(*lv, e.loc);
    Val rhs = gen(*e.args[1], lv->type);
    if (!cur.ok() || !rhs.ok()) return Val{};
    loc_ = e.loc;
    std::string opname = op == "+=" ? "add" : op == "-=" ? "sub" : op == "*=" ? "mul" : "div";
    Type rt = cur.type;
    bool okt = (cur.type == rhs.type) || rhs.type.scalar(Base::Float) ||
               (cur.type.is_pointlike() && rhs.type.is_pointlike()) ||
               (cur.type.scalar(Base::Float) && rhs.type.is_triple() && false);
    if (cur.type.base == Base::String || cur.type.is_array() || !okt) {
      error(e.loc, "operator '" + op + "' cannot be applied to " + type_name(cur.type) + " and " +
                       type_name(rhs.type));
      return Val{};
    }
    if (rt.base == Base::Matrix && rhs.type.scalar(Base::Float)) rhs = convert(rhs, rt, e.loc);
    mark_read(cur.sym);
    mark_read(rhs.sym);
    bool vy = cur.varying || rhs.varying;
    int d = dest_for(rt, vy, target);
    if (rt.base == Base::Matrix && d == cur.sym) d = new_temp(rt, vy);
    emit(opname, {S(d), S(cur.sym), S(rhs.sym)});
    v = Val{d, rt, vy};
  }
  store(*lv, v, e.loc);
  (void)into;
  if (lv->index >= 0) return v;
  return Val{lv->var.sym, lv->var.type, prog_.syms[static_cast<size_t>(lv->var.sym)].varying || v.varying};
}

// ---- calls ----

int arg_cost(const Type& from, const Type& to, bool output) {
  if (from.base == Base::Error) return 0;
  if (to.is_array()) {
    if (from.is_array() && from.base == to.base && (to.array == 0 || to.array == from.array)) return 0;
    return kInf;
  }
  if (from.is_array()) return kInf;
  if (from.base == to.base) return 0;
  if (is_pointlike_base(from.base) && is_pointlike_base(to.base)) return 1;
  if (output) return kInf;
  if (from.base == Base::Float && is_triple_base(to.base)) return 3;
  return kInf;
}

int ret_cost(const Type& ret, const Type& expected) {
  if (expected.base == Base::Error) return 0;
  if (ret == expected) return 0;
  if (ret.is_pointlike() && expected.is_pointlike()) return 1;
  if (ret.scalar(Base::Float) && (expected.is_triple() || expected.scalar(Base::Matrix))) return 2;
  return 3;
}

int builtin_cost(const BuiltinSig& s, const std::vector<Val>& vals,
                 const std::vector<std::optional<LVal>>& lvals) {
  size_t nf = s.args.size();
  if (vals.size() < nf) return kInf;
  int cost = 0;
  for (size_t i = 0; i < nf; ++i) {
    const BuiltinArg& a = s.args[i];
    if (a.output && !lvals[i]) return kInf;
    if (a.any) {
      if (a.type.is_array() && !vals[i].type.is_array() && vals[i].type.base != Base::Error) return kInf;
      continue;
    }
    int c = arg_cost(vals[i].type, a.type, a.output);
    if (c >= kInf) return kInf;
    cost += c;
  }
  size_t rest = vals.size() - nf;
  if (s.repeat_last) {
    for (size_t i = nf; i < vals.size(); ++i) {
      int c = arg_cost(vals[i].type, s.args.back().type, false);
      if (c >= kInf) return kInf;
      cost += c;
    }
  } else if (s.token_values) {
    if (rest % 2 != 0) return kInf;
    for (size_t i = nf; i < vals.size(); i += 2)
      if (!vals[i].type.scalar(Base::String) && vals[i].type.base != Base::Error) return kInf;
  } else if (!s.ellipsis && rest != 0) {
    return kInf;
  }
  return cost;
}

Val Lowerer::gen_call(const Expr& e, const Type& expected, int into) {
  std::vector<FuncEntry> users = lookup_funcs(e.name);
  std::vector<const BuiltinSig*> builtins = builtins_named(e.name);
  if (users.empty() && builtins.empty()) {
    if (find_var(e.name)) error(e.loc, "'" + e.name + "' is a variable, not a function");
    else error(e.loc, "unknown function '" + e.name + "'");
    for (const auto& a : e.args) gen(*a, Type{});
    return Val{};
  }
  if (users.empty()) return gen_builtin(e, builtins, expected, into);

  // Evaluate arguments (lvalues kept for output formals), then pick the best user function.
  std::vector<Val> vals;
  std::vector<std::optional<LVal>> lvals;
  for (const auto& a : e.args) {
    std::optional<LVal> lv;
    if (a->kind == ExprKind::Ident && (find_var(a->name) || (a->name != "PI")))
      lv = gen_lvalue(*a, false);
    else if (a->kind == ExprKind::Index && a->args[0]->kind == ExprKind::Ident && find_var(a->args[0]->name) &&
             find_var(a->args[0]->name)->type.is_array())
      lv = gen_lvalue(*a, false);
    if (lv) vals.push_back(read_lvalue(*lv, a->loc));
    else vals.push_back(gen(*a, Type{}));
    lvals.push_back(lv);
  }
  loc_ = e.loc;
  int best = kInf;
  const FuncEntry* pick = nullptr;
  for (const auto& f : users) {
    if (f.def->formals.size() != vals.size()) continue;
    int cost = 0;
    for (size_t i = 0; i < vals.size() && cost < kInf; ++i) {
      const Formal& fm = f.def->formals[i];
      if (fm.output && !lvals[i]) {
        cost = kInf;
        break;
      }
      int c = arg_cost(vals[i].type, fm.type, fm.output);
      cost = c >= kInf ? kInf : cost + c;
    }
    if (cost >= kInf) continue;
    cost = cost * 10 + ret_cost(f.def->ret, expected);
    if (cost < best) {
      best = cost;
      pick = &f;
    }
  }
  if (!pick) {
    // No user function fits: a built-in of the same name may.
    if (!builtins.empty()) return gen_builtin(e, builtins, expected, into);
    std::string sig;
    for (size_t i = 0; i < vals.size(); ++i) sig += (i ? ", " : "") + type_name(vals[i].type);
    error(e.loc, "no function '" + e.name + "' takes (" + sig + ")");
    const FuncEntry& f0 = users.front();
    std::string want;
    for (size_t i = 0; i < f0.def->formals.size(); ++i)
      want += (i ? ", " : "") + std::string(f0.def->formals[i].output ? "output " : "") +
              type_name(f0.def->formals[i].type);
    pending_.push_back({Severity::Note, f0.def->loc, "candidate: " + e.name + "(" + want + ")"});
    return Val{};
  }
  return gen_user_call(e, *pick, vals, lvals);
}

Val Lowerer::gen_builtin(const Expr& e, const std::vector<const BuiltinSig*>& cands,
                         const Type& expected, int into) {
  const std::string& name = e.name;
  bool texlike = name == "texture" || name == "environment" || name == "shadow";
  std::vector<Val> vals;
  std::vector<std::optional<LVal>> lvals;
  int channel = -1;
  for (size_t i = 0; i < e.args.size(); ++i) {
    const Expr& a = *e.args[i];
    // Per-position expected type: the one all candidates agree on.
    Type ex;
    bool first = true, agree = true;
    for (const BuiltinSig* s : cands) {
      if (i >= s->args.size() || s->args[i].any) continue;
      if (first) ex = s->args[i].type;
      else if (!(ex == s->args[i].type)) agree = false;
      first = false;
    }
    if (!agree) ex = Type{};
    if (texlike && i == 0 && a.kind == ExprKind::Index) {
      Val base = gen(*a.args[0], Type{Base::String, -1});
      if (base.ok() && base.type.scalar(Base::String)) {
        Val ch = convert(gen(*a.args[1], Type{Base::Float, -1}), Type{Base::Float, -1}, a.args[1]->loc);
        if (ch.ok()) {
          mark_read(ch.sym);
          channel = ch.sym;
        }
        mark_read(base.sym);
        vals.push_back(base);
        lvals.push_back(std::nullopt);
        continue;
      }
    }
    std::optional<LVal> lv;
    bool may_output = false;
    for (const BuiltinSig* s : cands)
      if ((i < s->args.size() && s->args[i].output) || (s->flags & BF_TV_OUTPUT)) may_output = true;
    if (may_output && (a.kind == ExprKind::Ident || a.kind == ExprKind::Index)) {
      bool is_var = a.kind == ExprKind::Ident ? (find_var(a.name) != nullptr || a.name != "PI")
                                              : (a.args[0]->kind == ExprKind::Ident);
      if (is_var) lv = gen_lvalue(a, false);
    }
    if (lv) vals.push_back(read_lvalue(*lv, a.loc));
    else vals.push_back(gen(a, ex));
    lvals.push_back(lv);
  }
  loc_ = e.loc;
  for (const auto& v : vals)
    if (v.type.base == Base::Error) return Val{};
  int best = kInf;
  const BuiltinSig* pick = nullptr;
  for (const BuiltinSig* s : cands) {
    int c = builtin_cost(*s, vals, lvals);
    if (c >= kInf) continue;
    c = c * 10 + ret_cost(s->ret, expected);
    if (c < best) {
      best = c;
      pick = s;
    }
  }
  if (!pick) {
    std::string sig;
    for (size_t i = 0; i < vals.size(); ++i) sig += (i ? ", " : "") + type_name(vals[i].type);
    error(e.loc, "no built-in '" + name + "' takes (" + sig + ")");
    return Val{};
  }
  const BuiltinSig& s = *pick;
  if ((s.flags & BF_LIGHTLOOP) && !(light_block_ > 0 && kind_ != "light"))
    error(e.loc, "'" + name + "()' is only allowed inside an illuminance loop");
  if ((s.flags & BF_SURFACE_ONLY) && kind_ != "surface" && kind_ != "volume")
    error(e.loc, "'" + name + "()' is only allowed in surface and volume shaders");
  if (channel >= 0 && !s.token_values) error(e.loc, "channel selection needs a texture lookup");

  // Convert arguments to the row's types.
  std::vector<int> args;
  bool vy = (s.flags & BF_VARYING_RESULT) != 0;
  std::vector<std::pair<size_t, int>> copy_back;  // (arg index, temp) for element outputs
  for (size_t i = 0; i < vals.size(); ++i) {
    const BuiltinArg* fa = i < s.args.size() ? &s.args[i]
                           : (s.repeat_last ? &s.args.back() : nullptr);
    Val v = vals[i];
    bool out = fa && fa->output;
    bool tv_out = false;
    if (!fa && s.token_values && (s.flags & BF_TV_OUTPUT) && (i - s.args.size()) % 2 == 1) {
      // gather: "surface:..." etc. outputs; texture3d: every value is an output
      const Symbol& nm = prog_.syms[static_cast<size_t>(vals[i - 1].sym)];
      std::string key = nm.kind == SymKind::Const && !nm.values.empty() ? nm.values[0] : "";
      tv_out = s.name == "texture3d" || key.find(':') != std::string::npos;
      if (tv_out && !lvals[i]) {
        error(e.args[i]->loc, "the value of output " + key + " must be a variable");
        return Val{};
      }
    }
    if (fa && !fa->any && !out) {
      v = convert(v, fa->type, e.args[i]->loc);
      if (!v.ok()) return Val{};
    }
    if (!out && !tv_out) {
      mark_read(v.sym);
      vy = vy || v.varying;
    }
    args.push_back(v.sym);
    if (out || tv_out) {
      if (lvals[i]->index >= 0) copy_back.push_back({i, v.sym});
      else args.back() = lvals[i]->var.sym;
    }
    if (name == "pnoise" && fa && i >= (s.args.size() + 1) / 2 && v.varying)
      warning(e.args[i]->loc, "the period of pnoise() should be uniform; its varying value is used per point");
  }
  if (channel >= 0) {
    args.push_back(konst_string("channel"));
    args.push_back(channel);
  }
  loc_ = e.loc;
  // Outputs are written with a varying value whenever any input is varying.
  for (size_t i = 0; i < vals.size(); ++i) {
    const BuiltinArg* fa = i < s.args.size() ? &s.args[i] : nullptr;
    bool out = (fa && fa->output);
    if (!out && !fa && s.token_values && (s.flags & BF_TV_OUTPUT) && (i - s.args.size()) % 2 == 1 && lvals[i])
      out = true;
    if (!out) continue;
    const LVal& lv = *lvals[i];
    if (lv.var.readonly) {
      store(lv, vals[i], e.args[i]->loc);  // reports the read-only error
      return Val{};
    }
    bool msg = (s.flags & BF_MESSAGE) || name == "attribute" || name == "option" ||
               name == "rendererinfo" || name == "textureinfo" || name == "rayinfo";
    if (!msg) note_write(lv.var, vy || lv.index_varying, e.args[i]->loc);
    else note_write(lv.var, lv.index_varying, e.args[i]->loc);
  }
  // texture() without coordinates reads (s, t): list them in the symbol table for the VM.
  if (name == "texture" && s.args.size() == 1) {
    lookup_var("s", e.loc, false);
    lookup_var("t", e.loc, false);
  }
  std::vector<Operand> ops;
  ops.push_back(Bi(s.id));
  int d = -1;
  if (s.ret.base != Base::Void) {
    d = dest_for(s.ret, vy, into);
    if (std::find(args.begin(), args.end(), d) != args.end()) d = new_temp(s.ret, vy);
    ops.push_back(S(d));
  }
  for (int a : args) ops.push_back(S(a));
  emit("call", std::move(ops));
  for (const auto& [i, tmp] : copy_back) store(*lvals[i], sym_val(tmp), e.args[i]->loc);
  if (d < 0) return Val{konst_float(0), Type{Base::Void, -1}, false};
  return Val{d, s.ret, vy};
}

Val Lowerer::gen_user_call(const Expr& e, const FuncEntry& f, std::vector<Val>& vals,
                           std::vector<std::optional<LVal>>& lvals) {
  const FuncDef& def = *f.def;
  if (std::find(inline_stack_.begin(), inline_stack_.end(), &def) != inline_stack_.end()) {
    error(e.loc, "recursive call of '" + def.name + "': Shading Language functions cannot be recursive");
    return Val{};
  }
  if (inline_stack_.size() >= kMaxInlineDepth) {
    error(e.loc, "function calls nested too deeply (more than 64 inlined levels)");
    return Val{};
  }
  inlined_.insert(&def);
  int inst = ++instance_count_[def.name];
  std::string suffix = "@" + def.name + (inst > 1 ? "." + std::to_string(inst) : "");

  // Bind formals: aliases for plain symbols, copies for promoted values and element outputs.
  auto fscope = std::make_shared<Scope>();
  std::vector<std::pair<const LVal*, int>> copy_out;
  for (size_t i = 0; i < def.formals.size(); ++i) {
    const Formal& fm = def.formals[i];
    Val v = vals[i];
    Var bound;
    bound.name = fm.name;
    if (fm.output) {
      const LVal& lv = *lvals[i];
      if (lv.var.readonly) {
        store(lv, v, e.args[i]->loc);
        return Val{};
      }
      if (lv.index < 0) {
        bound = lv.var;
        bound.name = fm.name;
        bound.type = fm.type.is_array() ? lv.var.type : Type{fm.type.base, -1};
        if (bound.type.is_pointlike() && !(lv.var.type == bound.type)) bound.type = lv.var.type;
      } else {
        int tmp = add_sym(SymKind::Local, unique_name(fm.name + suffix), fm.type, v.varying || lv.index_varying);
        mark_read(v.sym);
        emit("mov", {S(tmp), S(v.sym)});
        bound.sym = tmp;
        bound.type = fm.type;
        bound.kind = SymKind::Local;
        bound.declared = Storage::Varying;
        copy_out.push_back({&lv, tmp});
      }
      if (fm.storage == Storage::Uniform && prog_.syms[static_cast<size_t>(bound.sym)].varying)
        error(e.args[i]->loc, "varying argument passed to uniform output parameter '" + fm.name + "' of '" + def.name + "'");
    } else {
      Val c = convert(v, fm.type, e.args[i]->loc);
      if (!c.ok()) return Val{};
      if (fm.storage == Storage::Uniform && c.varying)
        error(e.args[i]->loc, "varying argument passed to uniform parameter '" + fm.name + "' of '" + def.name + "'");
      mark_read(c.sym);
      bound.sym = c.sym;
      bound.type = fm.type.is_array() ? c.type : fm.type;
      bound.readonly = true;
      bound.kind = SymKind::Local;
      bound.declared = c.varying ? Storage::Varying : Storage::Uniform;
    }
    fscope->vars[fm.name] = bound;
  }

  loc_ = e.loc;
  size_t enter = emit("fnenter", {Str(def.name), Lb(0)});
  Frame fr;
  fr.def = &def;
  fr.ret = def.ret;
  fr.entry_varying_depth = varying_depth_;
  if (def.ret.base != Base::Void) fr.ret_sym = new_temp(def.ret, false, "$r");

  auto saved_scopes = std::move(scopes_);
  scopes_.clear();
  scopes_.push_back(f.env ? f.env : std::make_shared<Scope>());
  scopes_.push_back(fscope);
  int saved_loop = loop_depth_;
  loop_depth_ = 0;
  frames_.push_back(fr);
  inline_stack_.push_back(&def);
  gen_block(*def.body);
  inline_stack_.pop_back();
  fr = frames_.back();
  frames_.pop_back();
  loop_depth_ = saved_loop;
  scopes_ = std::move(saved_scopes);

  if (def.ret.base != Base::Void && !fr.saw_return && missing_return_reported_.insert(&def).second)
    error(def.loc, "function '" + def.name + "' must return a " + type_name(def.ret));
  loc_ = e.loc;
  size_t exitpc = emit("fnexit", {});
  if (enter < prog_.code.size()) prog_.code[enter].ops[1].value = static_cast<int>(exitpc);
  for (const auto& [lv, tmp] : copy_out) store(*lv, sym_val(tmp), e.loc);
  if (fr.ret_sym < 0) return Val{konst_float(0), Type{Base::Void, -1}, false};
  prog_.syms[static_cast<size_t>(fr.ret_sym)].varying = fr.ret_varying;
  return Val{fr.ret_sym, def.ret, fr.ret_varying};
}

// ============================================================================================
// statements

void Lowerer::gen_block(const Stmt& s, bool new_scope) {
  if (new_scope) scopes_.push_back(std::make_shared<Scope>());
  for (const auto& st : s.body) {
    if (fatal_) break;
    gen_stmt(*st);
  }
  if (new_scope) scopes_.pop_back();
}

void Lowerer::gen_decl(const Stmt& s) {
  const VarDecl& d = s.decl;
  for (const auto& v : d.vars) {
    loc_ = v.loc;
    if (d.is_extern) {
      Var* found = find_var(v.name);
      std::optional<Var> g;
      if (!found) {
        g = lookup_var(v.name, v.loc, false);
        if (g) found = &*g;
      }
      if (!found) {
        error(v.loc, "extern variable '" + v.name + "' is not declared in an enclosing scope");
        continue;
      }
      bool same = found->type.base == v.type.base ||
                  (is_pointlike_base(found->type.base) && is_pointlike_base(v.type.base));
      if (!same || found->type.is_array() != v.type.is_array())
        error(v.loc, "extern '" + v.name + "' declared " + type_name(v.type) + " but is " +
                         type_name(found->type));
      Var copy = *found;
      bind(v.name, copy);
      continue;
    }
    if (scopes_.back()->vars.count(v.name))
      error(v.loc, "'" + v.name + "' is already declared in this scope");
    std::string base = v.name;
    if (!frames_.empty()) {
      int inst = instance_count_[frames_.back().def->name];
      base += "@" + frames_.back().def->name + (inst > 1 ? "." + std::to_string(inst) : "");
    }
    std::string uname = unique_name(base);
    bool varying = d.storage == Storage::Varying ||
                   (d.storage == Storage::Default && varying_needed_.count(uname));
    // A `uniform` local of a function inlined under a varying condition runs with a partial
    // mask: it becomes varying in that instance (same values, legal for the VM).
    Storage declared = d.storage;
    if (d.storage == Storage::Uniform && !frames_.empty() && frames_.back().entry_varying_depth > 0) {
      varying = true;
      declared = Storage::Varying;
    }
    if (d.output) warning(v.loc, "'output' has no effect on a local variable");
    int sym = add_sym(SymKind::Local, uname, v.type, varying);
    user_locals_.push_back({sym, v.loc, v.name});
    Var var;
    var.sym = sym;
    var.type = v.type;
    var.declared = declared;
    var.kind = SymKind::Local;
    var.name = v.name;
    if (v.init) {
      if (v.type.is_array()) {
        if (v.init->kind != ExprKind::ArrayLit) {
          error(v.init->loc, "an array is initialised with {...}");
        } else {
          if (static_cast<int>(v.init->args.size()) != v.type.array)
            error(v.init->loc, "array '" + v.name + "' has " + std::to_string(v.type.array) +
                                   " elements, the initializer " + std::to_string(v.init->args.size()));
          for (size_t k = 0; k < v.init->args.size() && static_cast<int>(k) < v.type.array; ++k) {
            Val x = gen(*v.init->args[k], v.type.element());
            LVal lv;
            lv.var = var;
            lv.index = konst_float(static_cast<double>(k));
            lv.type = v.type.element();
            store(lv, x, v.init->args[k]->loc);
          }
        }
      } else {
        Val x = gen(*v.init, v.type, sym);
        LVal lv;
        lv.var = var;
        lv.type = v.type;
        store(lv, x, v.loc);
      }
    }
    bind(v.name, var);  // visible after its own initializer
  }
}

void Lowerer::gen_light_stmt(const Stmt& s) {
  std::vector<Val> a;
  for (const auto& e : s.args) a.push_back(gen(*e, Type{}));
  for (const auto& v : a)
    if (!v.ok()) return;
  loc_ = s.loc;
  auto need = [&](size_t i, Base b, const char* what) -> int {
    Type t{b, -1};
    Val v = convert(a[i], t, s.args[i]->loc);
    if (!v.ok()) {
      (void)what;
      return -1;
    }
    mark_read(v.sym);
    return v.sym;
  };
  std::string op;
  std::vector<Operand> ops;
  size_t n = a.size();
  if (light_block_ > 0) error(s.loc, "illuminance, illuminate and solar cannot be nested");
  if (s.kind == StmtKind::Illuminance) {
    if (kind_ != "surface" && kind_ != "volume")
      error(s.loc, "illuminance is only allowed in surface and volume shaders");
    bool cat = n >= 1 && a[0].type.scalar(Base::String);
    size_t rest = n - (cat ? 1 : 0);
    if (rest != 1 && rest != 3) {
      error(s.loc, "illuminance takes ([category,] position [, axis, angle])");
      return;
    }
    op = std::string("illuminance") + (cat ? "_cat" : "") + (rest == 3 ? "_cone" : "");
    size_t k = 0;
    if (cat) ops.push_back(S(need(k++, Base::String, "category")));
    ops.push_back(S(need(k++, Base::Point, "position")));
    if (rest == 3) {
      ops.push_back(S(need(k++, Base::Vector, "axis")));
      ops.push_back(S(need(k++, Base::Float, "angle")));
    }
  } else if (s.kind == StmtKind::Illuminate) {
    if (kind_ != "light") error(s.loc, "illuminate is only allowed in light shaders");
    if (n != 1 && n != 3) {
      error(s.loc, "illuminate takes (position [, axis, angle])");
      return;
    }
    op = n == 3 ? "illuminate_cone" : "illuminate";
    ops.push_back(S(need(0, Base::Point, "position")));
    if (n == 3) {
      ops.push_back(S(need(1, Base::Vector, "axis")));
      ops.push_back(S(need(2, Base::Float, "angle")));
    }
  } else {
    if (kind_ != "light") error(s.loc, "solar is only allowed in light shaders");
    if (n != 0 && n != 2) {
      error(s.loc, "solar takes ([axis, angle])");
      return;
    }
    op = n == 2 ? "solar_cone" : "solar";
    if (n == 2) {
      ops.push_back(S(need(0, Base::Vector, "axis")));
      ops.push_back(S(need(1, Base::Float, "angle")));
    }
  }
  for (const auto& o : ops)
    if (o.value < 0) return;
  loc_ = s.loc;
  ops.push_back(Lb(0));
  size_t at = emit(op, ops);
  ++varying_depth_;
  ++light_block_;
  bool is_loop = s.kind == StmtKind::Illuminance;
  if (is_loop) ++loop_depth_;
  scopes_.push_back(std::make_shared<Scope>());
  gen_stmt(*s.then_s);
  scopes_.pop_back();
  if (is_loop) --loop_depth_;
  --light_block_;
  --varying_depth_;
  if (at < prog_.code.size()) prog_.code[at].ops.back().value = static_cast<int>(pc());
}

void Lowerer::gen_gather(const Stmt& s) {
  // gather(category, P, dir, angle, samples, params...) body [else body]  ->
  //   i = 0; loop (i < samples) { hit = gather(i, ...); if (hit != 0) body else body; } step i += 1
  if (s.args.size() < 5) {
    error(s.loc, "gather takes (category, position, direction, angle, samples, ...)");
    return;
  }
  const std::vector<const BuiltinSig*> rows = builtins_named("gather");
  if (rows.empty()) return;
  Val samples = convert(gen(*s.args[4], Type{Base::Float, -1}), Type{Base::Float, -1}, s.args[4]->loc);
  if (!samples.ok()) return;
  mark_read(samples.sym);
  loc_ = s.loc;
  int i = new_temp(Type{Base::Float, -1}, samples.varying);
  emit("mov", {S(i), S(konst_float(0))});
  size_t at = emit("loop", {S(-1), Lb(0), Lb(0), Lb(0)});
  int c = new_temp(Type{Base::Float, -1}, samples.varying);
  emit("lt", {S(c), S(i), S(samples.sym)});
  if (at < prog_.code.size()) {
    prog_.code[at].ops[0] = S(c);
    prog_.code[at].ops[1] = Lb(pc());
  }
  // The call: the sample index, then the statement's own arguments.
  scopes_.push_back(std::make_shared<Scope>());
  std::vector<Val> vals;
  std::vector<std::optional<LVal>> lvals;
  vals.push_back(sym_val(i));
  lvals.push_back(std::nullopt);
  for (size_t k = 0; k < s.args.size(); ++k) {
    const Expr& a = *s.args[k];
    std::optional<LVal> lv;
    if (k >= 5 && (k - 5) % 2 == 1 && (a.kind == ExprKind::Ident || a.kind == ExprKind::Index))
      lv = gen_lvalue(a, false);
    if (lv) vals.push_back(read_lvalue(*lv, a.loc));
    else vals.push_back(k == 4 ? samples : gen(a, Type{}));
    lvals.push_back(lv);
  }
  loc_ = s.loc;
  const BuiltinSig& sig = *rows.front();
  bool ok = builtin_cost(sig, vals, lvals) < kInf;
  for (const auto& v : vals) ok = ok && v.ok();
  if (!ok) {
    error(s.loc, "gather takes (string category, point P, vector dir, float angle, float samples, \"name\", value...)");
    scopes_.pop_back();
    return;
  }
  std::vector<Operand> ops{Bi(sig.id)};
  int hit = new_temp(Type{Base::Float, -1}, true);
  ops.push_back(S(hit));
  for (size_t k = 0; k < vals.size(); ++k) {
    Val v = vals[k];
    if (k < sig.args.size()) v = convert(v, sig.args[k].type, s.loc);
    if (!v.ok()) {
      scopes_.pop_back();
      return;
    }
    bool out = k >= sig.args.size() && (k - sig.args.size()) % 2 == 1;
    if (out) {
      const Symbol& nm = prog_.syms[static_cast<size_t>(vals[k - 1].sym)];
      std::string key = nm.kind == SymKind::Const && !nm.values.empty() ? nm.values[0] : "";
      if (key.find(':') != std::string::npos) {
        if (!lvals[k] || lvals[k]->index >= 0 || lvals[k]->var.readonly) {
          error(s.args[k - 1]->loc, "the value of output " + key + " must be a writable variable");
        } else {
          note_write(lvals[k]->var, true, s.loc);
          v.sym = lvals[k]->var.sym;
        }
      } else {
        mark_read(v.sym);
      }
    } else {
      mark_read(v.sym);
    }
    ops.push_back(S(v.sym));
  }
  scopes_.pop_back();
  emit("call", std::move(ops));
  int cond = new_temp(Type{Base::Float, -1}, true);
  emit("ne", {S(cond), S(hit), S(konst_float(0))});
  size_t ifat = emit("if", {S(cond), Lb(0), Lb(0)});
  ++varying_depth_;
  ++loop_depth_;
  scopes_.push_back(std::make_shared<Scope>());
  gen_stmt(*s.then_s);
  scopes_.pop_back();
  if (ifat < prog_.code.size()) prog_.code[ifat].ops[1] = Lb(pc());
  if (s.else_s) {
    scopes_.push_back(std::make_shared<Scope>());
    gen_stmt(*s.else_s);
    scopes_.pop_back();
  }
  if (ifat < prog_.code.size()) prog_.code[ifat].ops[2] = Lb(pc());
  --loop_depth_;
  --varying_depth_;
  loc_ = s.loc;
  if (at < prog_.code.size()) prog_.code[at].ops[2] = Lb(pc());
  emit("add", {S(i), S(i), S(konst_float(1))});
  if (at < prog_.code.size()) prog_.code[at].ops[3] = Lb(pc());
}

void Lowerer::gen_stmt(const Stmt& s) {
  if (fatal_) return;
  loc_ = s.loc;
  switch (s.kind) {
    case StmtKind::Empty: return;
    case StmtKind::Block: gen_block(s); return;
    case StmtKind::ExprStmt: gen(*s.expr, Type{}); return;
    case StmtKind::Decl: gen_decl(s); return;
    case StmtKind::Func: {
      FuncEntry fe;
      fe.def = s.func;
      auto env = std::make_shared<Scope>();
      for (const auto& sc : scopes_) {
        for (const auto& [n, v] : sc->vars) env->vars[n] = v;
        for (const auto& [n, fs] : sc->funcs) {
          auto& dst = env->funcs[n];
          dst.insert(dst.begin(), fs.begin(), fs.end());
        }
      }
      fe.env = env;
      // The function sees itself (so that recursion is reported as such) and earlier siblings.
      env->funcs[s.func->name].insert(env->funcs[s.func->name].begin(), FuncEntry{s.func, nullptr});
      scopes_.back()->funcs[s.func->name].insert(scopes_.back()->funcs[s.func->name].begin(), fe);
      defined_.push_back(fe);
      return;
    }
    case StmtKind::If: {
      Val c = gen_cond(*s.expr);
      if (!c.ok()) {
        ++varying_depth_;
        gen_stmt(*s.then_s);
        if (s.else_s) gen_stmt(*s.else_s);
        --varying_depth_;
        return;
      }
      loc_ = s.loc;
      size_t at = emit("if", {S(c.sym), Lb(0), Lb(0)});
      if (c.varying) ++varying_depth_;
      scopes_.push_back(std::make_shared<Scope>());
      gen_stmt(*s.then_s);
      scopes_.pop_back();
      if (at < prog_.code.size()) prog_.code[at].ops[1] = Lb(pc());
      if (s.else_s) {
        scopes_.push_back(std::make_shared<Scope>());
        gen_stmt(*s.else_s);
        scopes_.pop_back();
      }
      if (at < prog_.code.size()) prog_.code[at].ops[2] = Lb(pc());
      if (c.varying) --varying_depth_;
      return;
    }
    case StmtKind::While:
    case StmtKind::For: {
      scopes_.push_back(std::make_shared<Scope>());
      if (s.init) gen(*s.init, Type{});
      loc_ = s.loc;
      size_t at = emit("loop", {S(-1), Lb(0), Lb(0), Lb(0)});
      Val c;
      if (s.expr) c = gen_cond(*s.expr);
      else c = Val{konst_float(1), Type{Base::Float, -1}, false};
      if (!c.ok()) c = Val{konst_float(0), Type{Base::Float, -1}, true};
      if (at < prog_.code.size()) {
        prog_.code[at].ops[0] = S(c.sym);
        prog_.code[at].ops[1] = Lb(pc());
      }
      if (c.varying) ++varying_depth_;
      ++loop_depth_;
      scopes_.push_back(std::make_shared<Scope>());
      gen_stmt(*s.then_s);
      scopes_.pop_back();
      if (at < prog_.code.size()) prog_.code[at].ops[2] = Lb(pc());
      if (s.step) gen(*s.step, Type{});
      if (at < prog_.code.size()) prog_.code[at].ops[3] = Lb(pc());
      --loop_depth_;
      if (c.varying) --varying_depth_;
      scopes_.pop_back();
      return;
    }
    case StmtKind::Break:
    case StmtKind::Continue: {
      const char* w = s.kind == StmtKind::Break ? "break" : "continue";
      if (s.level > loop_depth_) {
        error(s.loc, std::string("'") + w + " " + std::to_string(s.level) + "' is not inside " +
                         std::to_string(s.level) + " loop(s)");
        return;
      }
      emit(w, {Int(s.level)});
      return;
    }
    case StmtKind::Return: {
      if (frames_.empty()) {
        error(s.loc, "'return' is only allowed in functions");
        if (s.expr) gen(*s.expr, Type{});
        return;
      }
      Frame& fr = frames_.back();
      fr.saw_return = true;
      if (fr.ret.base == Base::Void) {
        if (s.expr) error(s.expr->loc, "void function '" + fr.def->name + "' cannot return a value");
      } else if (!s.expr) {
        error(s.loc, "function '" + fr.def->name + "' must return a " + type_name(fr.ret));
      } else {
        const Type ret = fr.ret;  // copies: nested calls in the value may grow frames_
        const int ret_sym = fr.ret_sym;
        Val v = convert(gen(*s.expr, ret, ret_sym), ret, s.expr->loc);
        Frame& f2 = frames_.back();
        if (v.ok()) {
          loc_ = s.loc;
          mark_read(v.sym);
          if (v.sym != f2.ret_sym) {
            loc_ = s.expr->loc;
            emit("mov", {S(f2.ret_sym), S(v.sym)});
          }
          if (v.varying || varying_depth_ > f2.entry_varying_depth) f2.ret_varying = true;
        }
      }
      loc_ = s.loc;
      emit("return", {});
      return;
    }
    case StmtKind::Illuminance:
    case StmtKind::Illuminate:
    case StmtKind::Solar: gen_light_stmt(s); return;
    case StmtKind::Gather: gen_gather(s); return;
  }
}

// A function no call site inlined is still checked once, with its formals as declared.
void Lowerer::check_function_body(const FuncEntry& f) {
  const FuncDef& def = *f.def;
  size_t code_size = prog_.code.size(), sym_size = prog_.syms.size();
  size_t locals_size = user_locals_.size();
  auto fscope = std::make_shared<Scope>();
  for (const auto& fm : def.formals) {
    bool vy = fm.storage != Storage::Uniform;
    int sym = add_sym(SymKind::Local, unique_name(fm.name + "@" + def.name), fm.type, vy);
    Var v;
    v.sym = sym;
    v.type = fm.type;
    v.readonly = !fm.output;
    v.declared = vy ? Storage::Varying : Storage::Uniform;
    v.name = fm.name;
    fscope->vars[fm.name] = v;
  }
  Frame fr;
  fr.def = &def;
  fr.ret = def.ret;
  if (def.ret.base != Base::Void) fr.ret_sym = new_temp(def.ret, true, "$r");
  auto saved_scopes = std::move(scopes_);
  scopes_.clear();
  scopes_.push_back(f.env ? f.env : std::make_shared<Scope>());
  scopes_.push_back(fscope);
  frames_.push_back(fr);
  inline_stack_.push_back(&def);
  int saved_loop = loop_depth_;
  loop_depth_ = 0;
  gen_block(*def.body);
  loop_depth_ = saved_loop;
  inline_stack_.pop_back();
  fr = frames_.back();
  frames_.pop_back();
  scopes_ = std::move(saved_scopes);
  if (def.ret.base != Base::Void && !fr.saw_return && missing_return_reported_.insert(&def).second)
    error(def.loc, "function '" + def.name + "' must return a " + type_name(def.ret));
  // Discard the code: the function is never called.
  for (size_t k = locals_size; k < user_locals_.size() && errors_ == 0; ++k)
    if (!read_[static_cast<size_t>(user_locals_[k].sym)])
      warning(user_locals_[k].loc, "unused variable '" + user_locals_[k].name + "'");
  user_locals_.resize(locals_size);
  prog_.code.resize(code_size);
  prog_.syms.resize(sym_size);
  read_.resize(sym_size);
  for (auto it = const_syms_.begin(); it != const_syms_.end();)
    it = static_cast<size_t>(it->second) >= sym_size ? const_syms_.erase(it) : std::next(it);
  for (auto it = global_syms_.begin(); it != global_syms_.end();)
    it = static_cast<size_t>(it->second) >= sym_size ? global_syms_.erase(it) : std::next(it);
  inlined_.insert(&def);
}

// ============================================================================================
// passes

void Lowerer::reset_pass() {
  prog_ = Program{};
  scopes_.clear();
  top_funcs_.clear();
  global_syms_.clear();
  const_syms_.clear();
  used_names_.clear();
  instance_count_.clear();
  frames_.clear();
  inline_stack_.clear();
  inlined_.clear();
  defined_.clear();
  missing_return_reported_.clear();
  pending_.clear();
  user_locals_.clear();
  read_.clear();
  errors_ = 0;
  temp_counter_ = 0;
  varying_depth_ = loop_depth_ = light_block_ = 0;
  fatal_ = false;
  needs_varying_now_.clear();
  for (const auto& g : global_vars()) used_names_.insert(g.name);
  used_names_.insert("PI");
}

void Lowerer::run_shader_pass(const TranslationUnit& tu, const FuncDef& shader) {
  reset_pass();
  kind_ = shader.shader_kind;
  prog_.shader_kind = kind_;
  prog_.shader_name = shader.name;
  for (const auto& item : tu.items)
    if (!item->is_shader) {
      auto& v = top_funcs_[item->name];
      for (const auto& other : v) {
        bool same = other.def->formals.size() == item->formals.size() && other.def->ret == item->ret;
        for (size_t i = 0; same && i < item->formals.size(); ++i)
          same = other.def->formals[i].type == item->formals[i].type;
        if (same) error(item->loc, "function '" + item->name + "' is defined twice with the same parameters");
      }
      v.push_back(FuncEntry{item, nullptr});
      defined_.push_back(FuncEntry{item, nullptr});
    }
  scopes_.push_back(std::make_shared<Scope>());
  // Parameters: constant defaults become symbol values, others an .init block each.
  for (const auto& fm : shader.formals) {
    if (scopes_.back()->vars.count(fm.name)) error(fm.loc, "parameter '" + fm.name + "' declared twice");
    for (const auto& g : global_vars())
      if (fm.name == g.name) error(fm.loc, "parameter '" + fm.name + "' has the name of a predefined variable");
    Type t = fm.type;
    ConstVal c;
    bool is_const = fm.default_value && const_eval(*fm.default_value, t, c);
    if (t.array == 0) {
      if (is_const && c.type.is_array()) t.array = c.type.array;
      else if (fm.default_value) {
        error(fm.loc, "unsized array parameter '" + fm.name + "' needs a constant {...} default");
        t.array = 1;
      } else {
        t.array = 1;
      }
    }
    bool vy = fm.storage == Storage::Varying;
    int sym = add_sym(SymKind::Param, unique_name(fm.name), t, vy);
    prog_.syms[static_cast<size_t>(sym)].output = fm.output;
    Var v;
    v.sym = sym;
    v.type = t;
    v.declared = fm.storage == Storage::Default ? Storage::Uniform : fm.storage;
    v.kind = SymKind::Param;
    v.name = fm.name;
    if (is_const) {
      // Convert the constant to the parameter's type.
      bool okc = true;
      if (t.is_array()) {
        okc = c.type.is_array() && c.type.array == t.array &&
              (c.type.base == t.base || (is_triple_base(c.type.base) && is_triple_base(t.base)));
      } else if (c.type.is_array()) {
        okc = false;
      } else if (c.type.base == t.base || (is_pointlike_base(c.type.base) && is_pointlike_base(t.base))) {
      } else if (c.type.base == Base::Float && is_triple_base(t.base)) {
        c.nums = {c.nums[0], c.nums[0], c.nums[0]};
      } else if (c.type.base == Base::Float && t.base == Base::Matrix) {
        double x = c.nums[0];
        c.nums.assign(16, 0.0);
        for (int i = 0; i < 4; ++i) c.nums[static_cast<size_t>(i * 5)] = x;
      } else if (is_triple_base(c.type.base) && is_triple_base(t.base)) {
        error(fm.default_value->loc, "cannot mix " + std::string(base_name(c.type.base)) + " and " +
                                         base_name(t.base) + " (write an explicit cast)");
      } else {
        okc = false;
      }
      if (!okc) {
        error(fm.default_value->loc, "default of '" + fm.name + "' is a " + type_name(c.type) +
                                         ", the parameter a " + type_name(t));
      } else {
        auto& vals = prog_.syms[static_cast<size_t>(sym)].values;
        if (t.base == Base::String)
          for (const auto& s : c.strs) vals.push_back(quote(s));
        else
          for (double d : c.nums) vals.push_back(fmt_num(d));
      }
    } else if (fm.default_value) {
      prog_.sections.push_back(Section{prog_.syms[static_cast<size_t>(sym)].name, prog_.code.size()});
      if (t.is_array()) {
        if (fm.default_value->kind != ExprKind::ArrayLit) {
          error(fm.default_value->loc, "an array parameter is initialised with {...}");
        } else {
          if (static_cast<int>(fm.default_value->args.size()) != t.array)
            error(fm.default_value->loc, "array '" + fm.name + "' has " + std::to_string(t.array) +
                                             " elements, the default " + std::to_string(fm.default_value->args.size()));
          for (size_t k = 0; k < fm.default_value->args.size() && static_cast<int>(k) < t.array; ++k) {
            Val x = gen(*fm.default_value->args[k], t.element());
            LVal lv;
            lv.var = v;
            lv.index = konst_float(static_cast<double>(k));
            lv.type = t.element();
            store(lv, x, fm.default_value->args[k]->loc);
          }
        }
      } else {
        Val x = gen(*fm.default_value, t, sym);
        LVal lv;
        lv.var = v;
        lv.type = t;
        store(lv, x, fm.default_value->loc);
      }
    }
    scopes_.back()->vars[fm.name] = v;
  }
  prog_.sections.push_back(Section{"", prog_.code.size()});
  gen_block(*shader.body, true);
  // Bodies of functions no call inlined are still checked.
  for (size_t k = 0; k < defined_.size(); ++k)
    if (!inlined_.count(defined_[k].def.get()) && !fatal_) check_function_body(defined_[k]);
  if (errors_ == 0)  // after errors, "unused" is mostly a consequence of them
    for (const auto& ul : user_locals_)
      if (!read_[static_cast<size_t>(ul.sym)]) warning(ul.loc, "unused variable '" + ul.name + "'");
}

bool Lowerer::lower(const TranslationUnit& tu, Program& out) {
  const FuncDef* shader = nullptr;
  for (const auto& item : tu.items) {
    if (!item->is_shader) continue;
    if (shader) {
      diags_.error(item->loc, "only one shader per file (the first is '" + shader->name + "')");
      return false;
    }
    shader = item.get();
  }
  if (!shader) {
    SourceLoc loc = tu.items.empty() ? SourceLoc{} : tu.items.front()->loc;
    if (loc.valid()) diags_.error(loc, "no shader definition in this file");
    else diags_.file_error("<input>", "no shader definition in this file");
    return false;
  }
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    run_shader_pass(tu, *shader);
    bool changed = false;
    for (const auto& n : needs_varying_now_)
      if (varying_needed_.insert(n).second) changed = true;
    if (!changed) break;
  }
  for (const auto& p : pending_) diags_.report(p.sev, p.loc, p.msg);
  if (errors_ > 0) return false;
  // Temps whose storage was raised after their first use keep the final (varying) flag.
  out = std::move(prog_);
  return true;
}

bool Lowerer::condition(const Expr& e, const std::string& kind,
                        const std::vector<ExternalSymbol>& ext, Program& out, std::string& result) {
  reset_pass();
  kind_ = kind;
  prog_.shader_kind = kind;
  prog_.shader_name = "__condition";
  scopes_.push_back(std::make_shared<Scope>());
  for (const auto& x : ext) {
    int sym = add_sym(x.kind, x.name, x.type, x.varying);
    prog_.syms[static_cast<size_t>(sym)].verbatim = x.line;
    used_names_.insert(x.name);
    if (x.kind == SymKind::Global) global_syms_[x.name] = sym;
    Var v;
    v.sym = sym;
    v.type = x.type;
    v.kind = x.kind;
    v.readonly = true;
    v.global = x.kind == SymKind::Global;
    v.name = x.name;
    std::string shown = x.name.substr(0, x.name.find_first_of("@."));
    if (!scopes_.back()->vars.count(x.name)) scopes_.back()->vars[x.name] = v;
    if (!scopes_.back()->vars.count(shown)) scopes_.back()->vars[shown] = v;
  }
  prog_.sections.push_back(Section{"", 0});
  light_block_ = 1;  // L, Cl, Ol may be inspected wherever the shader has them
  Val c = gen_cond(e);
  for (const auto& p : pending_) diags_.report(p.sev, p.loc, p.msg);
  if (errors_ > 0 || !c.ok()) return false;
  int r = add_sym(SymKind::Temp, "$cond", Type{Base::Float, -1}, true);
  loc_ = e.loc;
  emit("mov", {S(r), S(c.sym)});
  // Drop symbols the expression did not use (globals looked up are kept).
  result = "$cond";
  out = std::move(prog_);
  return true;
}

}  // namespace

bool lower_shader(const TranslationUnit& tu, DiagEngine& diags, Program& out) {
  Lowerer l(diags);
  return l.lower(tu, out);
}

bool lower_condition(const Expr& e, const std::string& shader_kind,
                     const std::vector<ExternalSymbol>& externals, DiagEngine& diags,
                     Program& out, std::string& result) {
  Lowerer l(diags);
  return l.condition(e, shader_kind, externals, out, result);
}

}  // namespace giles
