// Checking + lowering of SL to the register-form Program (see lower.h for the overall shape):
// the fixpoint over storage inference and the two entry points. The Lowerer itself is in
// lowerer.h and lower_*.cpp.
#include "lowerer.h"

namespace giles {
namespace lowering {

// ============================================================================================
// passes

void Lowerer::reset() {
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
  storage_ = StorageInfo{};
  deferred_.clear();
  for (const auto& g : global_vars()) used_names_.insert(g.name);
  used_names_.insert("PI");
}

void Lowerer::check_functions_only(const TranslationUnit& tu) {
  reset();
  kind_ = "surface";  // the most permissive context for globals
  for (const auto& item : tu.items) {
    top_funcs_[item->name].push_back(FuncEntry{item, nullptr});
    defined_.push_back(FuncEntry{item, nullptr});
  }
  scopes_.push_back(std::make_shared<Scope>());
  // defined_ grows as bodies are checked (their nested definitions); each is checked once.
  for (size_t k = 0; k < defined_.size() && !fatal_; ++k)
    if (!inlined_.count(defined_[k].def.get())) check_function_body(defined_[k]);
}

void Lowerer::run_shader(const TranslationUnit& tu, const FuncDef& shader) {
  reset();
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
      if (fm.name == g.name && global_access(kind_, g.name, true) > 0)
        error(fm.loc, "parameter '" + fm.name + "' has the name of a predefined variable");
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
    // A parameter keeps the name it is bound by from RIB; it only yields to a global this shader
    // type can see (e.g. a surface's `alpha` parameter is legal and stays "alpha").
    bool hidden_global = false;
    for (const auto& g : global_vars())
      if (fm.name == g.name && global_access(kind_, g.name, true) == 0) hidden_global = true;
    int sym = add_sym(SymKind::Param, hidden_global ? fm.name : unique_name(fm.name), t, vy);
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
        okc = c.type.is_array() && c.type.array <= t.array &&
              (c.type.base == t.base || (is_triple_base(c.type.base) && is_triple_base(t.base)));
        if (okc && c.type.array < t.array) {  // too few values: the others are 0 (a warning)
          warning(fm.default_value->loc, "array '" + fm.name + "' has " + std::to_string(t.array) +
                                             " elements, the default " + std::to_string(c.type.array) +
                                             " (the others are 0)");
          size_t per = t.base == Base::String ? 0 : static_cast<size_t>(ncomp(t.base));
          if (t.base == Base::String) c.strs.resize(static_cast<size_t>(t.array));
          else c.nums.resize(per * static_cast<size_t>(t.array), 0.0);
          c.type.array = t.array;
        }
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
        warning(fm.default_value->loc, "implicit conversion from " + std::string(base_name(c.type.base)) +
                                           " to " + base_name(t.base) + " (components copied; write a cast to say so)");
      } else {
        okc = false;
      }
      if (!okc) {
        error(fm.default_value->loc, "default of '" + fm.name + "' is a " + type_name(c.type) +
                                         ", the parameter a " + type_name(t));
      } else {
        auto& vals = prog_.syms[static_cast<size_t>(sym)].values;
        if (t.base == Base::String)
          for (const auto& s : c.strs) vals.push_back(slander::slc_quote(s));
        else
          for (double d : c.nums) vals.push_back(fmt_num(d));
      }
    } else if (fm.default_value) {
      prog_.sections.push_back(Section{prog_.syms[static_cast<size_t>(sym)].name, prog_.code.size()});
      if (t.is_array()) {
        if (fm.default_value->kind != ExprKind::ArrayLit) {
          error(fm.default_value->loc, "an array parameter is initialised with {...}");
        } else {
          int n = static_cast<int>(fm.default_value->args.size());
          std::string m = "array '" + fm.name + "' has " + std::to_string(t.array) + " elements, the default " +
                          std::to_string(n);
          if (n > t.array) error(fm.default_value->loc, m);
          else if (n < t.array) warning(fm.default_value->loc, m + " (the others are 0)");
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
    if (!loc.valid()) {
      diags_.file_error("<input>", "no shader definition in this file");
      return false;
    }
    // A library of functions (a header compiled on its own): check every body, write nothing.
    check_functions_only(tu);
    for (const auto& p : pending_) diags_.report(p.sev, p.loc, p.msg);
    if (errors_ > 0) return false;
    diags_.note(loc, "no shader in this file, only functions: nothing to compile");
    out = Program{};
    return true;
  }
  run_shader(tu, *shader);
  if (!fatal_) apply_storage();
  for (const auto& p : pending_) diags_.report(p.sev, p.loc, p.msg);
  if (errors_ > 0) return false;
  out = std::move(prog_);
  return true;
}

bool Lowerer::condition(const Expr& e, const std::string& kind, const std::vector<ExternalSymbol>& ext,
                        Program& out, std::string& result, bool as_value, const NameBindings& names) {
  reset();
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
  // The names in scope at the stop override the first-symbol-wins default.
  for (const auto& [written, symbol] : names) {
    auto it = scopes_.back()->vars.find(symbol);
    if (it != scopes_.back()->vars.end()) {
      Var v = it->second;
      scopes_.back()->vars[written] = v;
    }
  }
  prog_.sections.push_back(Section{"", 0});
  light_block_ = 1;  // L, Cl, Ol may be inspected wherever the shader has them
  Val c = as_value ? gen(e, Type{}) : gen_cond(e);
  for (const auto& p : pending_) diags_.report(p.sev, p.loc, p.msg);
  if (errors_ > 0 || !c.ok()) return false;
  if (as_value && (c.type.base == Base::Void || c.type.is_array())) {
    diags_.report(Severity::Error, e.loc, c.type.is_array() ? "a whole array cannot be watched: watch one element"
                                                            : "the expression has no value");
    return false;
  }
  const char* name = as_value ? "$value" : "$cond";
  int r = add_sym(SymKind::Temp, name, as_value ? c.type : Type{Base::Float, -1}, true);
  loc_ = e.loc;
  emit("mov", {S(r), S(c.sym)});
  result = name;
  out = std::move(prog_);
  return true;
}

// The storage pass over the lowered code (storage.h), then the rules that depend on its result.
void Lowerer::apply_storage() {
  std::vector<StorageFinding> found = infer_storage(prog_, storage_);
  std::set<std::pair<int, std::string>> warned;
  for (const StorageFinding& f : found) {
    const Symbol& s = prog_.syms[static_cast<size_t>(f.sym)];
    std::string name = s.name.substr(0, s.name.find_first_of("@."));
    std::string what = s.kind == SymKind::Param ? "uniform parameter" : "uniform variable";
    SourceLoc loc = prog_.code[f.pc].loc;
    if (f.varying_value) {
      error(loc, "cannot assign a varying value to " + what + " '" + name + "'");
    } else if (warned.insert({f.sym, std::to_string(loc.file) + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.col)}).second) {
      warning(loc, what + " '" + name + "' is assigned under a varying condition: it takes the value " +
                       "when any point runs the assignment, and every point sees it");
    }
  }
  for (auto it = deferred_.rbegin(); it != deferred_.rend(); ++it)
    if (prog_.syms[static_cast<size_t>(it->sym)].varying) {
      if (it->p.sev == Severity::Error) ++errors_;
      pending_.insert(pending_.begin() + static_cast<std::ptrdiff_t>(std::min(it->at, pending_.size())), it->p);
    }
}

}  // namespace lowering

using lowering::Lowerer;

bool lower_shader(const TranslationUnit& tu, DiagEngine& diags, Program& out, size_t max_instructions) {
  Lowerer l(diags, max_instructions);
  return l.lower(tu, out);
}

bool lower_condition(const Expr& e, const std::string& shader_kind,
                     const std::vector<ExternalSymbol>& externals, DiagEngine& diags,
                     Program& out, std::string& result, bool as_value, const NameBindings& names) {
  Lowerer l(diags);
  return l.condition(e, shader_kind, externals, out, result, as_value, names);
}

}  // namespace giles
