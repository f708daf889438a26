// Lowerer: symbols and emission, name lookup, constant folding, conversions and storage rules.
#include "lowerer.h"

namespace giles::lowering {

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
  storage_.inferred.push_back(k == SymKind::Temp);
  storage_.control.push_back(0);
  storage_.decl_pc.push_back(-1);
  return static_cast<int>(prog_.syms.size() - 1);
}

std::string Lowerer::unique_name(const std::string& base) {
  if (used_names_.insert(base).second) return base;
  for (int n = 2;; ++n) {
    std::string c = base + "." + std::to_string(n);
    if (used_names_.insert(c).second) return c;
  }
}

void Lowerer::close_scope(const Scope& s) {
  for (const auto& [name, var] : s.vars)
    if (var.begin_pc >= 0 && var.sym >= 0 && name == var.name)
      prog_.vars.push_back(VarScope{name, var.sym, static_cast<size_t>(var.begin_pc), pc()});
}

int Lowerer::new_temp(Type t, bool varying, const char* prefix) {
  return add_sym(SymKind::Temp, prefix + std::to_string(temp_counter_++), t, varying);
}

int Lowerer::konst(const ConstVal& c) {
  std::string key = type_name(c.type) + ":";
  std::vector<std::string> vals;
  if (c.type.base == Base::String)
    for (const auto& s : c.strs) vals.push_back(slander::slc_quote(s));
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
  if (prog_.code.size() >= max_instructions_) {
    if (!fatal_) error(loc_, "shader too large: more than " + std::to_string(max_instructions_) + " instructions after inlining");
    fatal_ = true;
    return kNoInstr;
  }
  Instr in;
  in.op = std::move(op);
  in.ops = std::move(ops);
  in.loc = loc_;
  prog_.code.push_back(std::move(in));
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
  if (is_triple_base(f) && is_triple_base(t)) {
    // colour <-> point-like: component by component. Implicitly too, as the classic compilers
    // do, with a warning: the numbers are copied, their meaning (space) is not converted.
    if (!explicit_cast)
      warning(loc, "implicit conversion from " + std::string(base_name(f)) + " to " + base_name(t) +
                       " (components copied; write a cast to say so)");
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
      // An inferred local becomes varying by the storage pass when the value is.
      if (d.varying || !varying || storage_.inferred[static_cast<size_t>(into)]) return into;
    }
  }
  return new_temp(t, varying);
}

}  // namespace giles::lowering
