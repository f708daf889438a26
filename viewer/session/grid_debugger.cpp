// GridDebugger (grid_debugger.h): every grid's Execution moved together, read together.
#include "grid_debugger.h"

#include <fmt/format.h>
#include <giles/compiler.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <tuple>

namespace buffy::viewer {

namespace {

class CollectSink : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override {
    std::string text = slander::format_diagnostic(d);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    messages.push_back(text);
  }
  std::vector<std::string> messages;
};

void trim_newlines(std::string& text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
}

}  // namespace

void GridDebugger::start(std::vector<DebuggedGrid> grids, std::string shader_name,
                         std::string source_path, std::string slc_text) {
  clear();
  grids_ = std::move(grids);
  for (DebuggedGrid& g : grids_) {
    g.exec->set_instruction_budget(kInstructionBudget);
    g.exec->set_fault_tracking(true);
    g.exec->reset();  // tracking starts from the first instruction
  }
  program_ = grids_.empty() ? nullptr : &grids_.front().exec->program();
  shader_name_ = std::move(shader_name);
  source_path_ = std::move(source_path);
  slc_text_ = std::move(slc_text);
}

void GridDebugger::clear() {
  grids_.clear();
  program_ = nullptr;
  installed_.clear();
  watch_cache_.clear();
  fault_.reset();
}

StopReason GridDebugger::step(SessionEngine::Step kind, int target_line,
                              const std::vector<Breakpoint>& breakpoints, std::string& error) {
  using Step = SessionEngine::Step;
  if (grids_.empty()) {
    error = "no shader running";
    return StopReason::Error;
  }
  if (!install_breakpoints(breakpoints, error)) return StopReason::Error;
  fault_.reset();
  const std::string file = main_file();
  bool any_breakpoint = false;
  for (DebuggedGrid& g : grids_) {
    slander::Execution& x = *g.exec;
    if (x.finished()) continue;
    slander::StopReason r = slander::StopReason::Finished;
    switch (kind) {
      case Step::Instruction:
        r = x.step_instruction();
        break;
      case Step::Line:
        r = x.step_line();
        break;
      case Step::Over:
        r = x.step_over();
        break;
      case Step::Out:
        r = x.step_out();
        break;
      case Step::Continue:
        r = x.run();
        break;
      case Step::RunToLine:
        r = x.run_to_line(file, target_line);
        break;
      case Step::Fault:
        r = x.run_to_fault();
        break;
    }
    if (r == slander::StopReason::Error) {
      std::string text;
      for (const auto& d : x.errors()) text += slander::format_diagnostic(d);
      trim_newlines(text);
      error = text.empty() ? "the shader stopped with a runtime error" : text;
      return StopReason::Error;
    }
    any_breakpoint |= r == slander::StopReason::Breakpoint;
    if (r == slander::StopReason::Fault && !x.faults().empty() && !fault_)
      fault_ = to_fault(g, x.faults().back());
  }
  // Grids that reach the end early (a branch none of their points take) wait there, out of the
  // stop: the session stands where the first unfinished grid stands.
  if (fault_) {
    // The overlay marks the points of every grid that stopped at the same instruction.
    for (const DebuggedGrid& g : grids_) {
      if (int(&g - grids_.data()) == fault_->grid || g.exec->faults().empty()) continue;
      const slander::FaultReport& r = g.exec->faults().back();
      if (r.pc != fault_->pc || g.exec->finished()) continue;
      for (int p : r.points)
        if (std::size_t(p) * 2 + 1 < g.raster.size())
          fault_->raster.insert(fault_->raster.end(), {g.raster[p * 2], g.raster[p * 2 + 1]});
    }
    return StopReason::Fault;
  }
  if (all_finished()) return StopReason::Finished;
  return any_breakpoint ? StopReason::Breakpoint : StopReason::Step;
}

SourceLocation GridDebugger::location() const {
  const slander::Execution* x = current();
  if (!x) return {};
  return source_location(x->location());
}

std::vector<std::string> GridDebugger::call_stack() const {
  std::vector<std::string> out;
  const slander::Execution* x = current();
  if (!x) return out;
  for (const slander::StackFrame& f : x->call_stack()) {
    const SourceLocation loc = source_location(f.location);
    const std::string file =
        loc.file.empty() ? std::string("?") : std::filesystem::path(loc.file).filename().string();
    out.push_back(fmt::format("{}  {}:{}", f.function.empty() ? shader_name_ : f.function, file,
                              f.location.line));
  }
  return out;
}

std::vector<FrameInfo> GridDebugger::frames() const {
  std::vector<FrameInfo> out;
  const slander::Execution* x = current();
  if (!x) return out;
  for (const slander::StackFrame& f : x->call_stack()) {
    const SourceLocation loc = source_location(f.location);
    const std::string kind = program_ ? std::string(slander::shader_type_name(program_->type())) : std::string("shader");
    out.push_back({f.function.empty() ? shader_name_ : f.function, loc.file, loc.line, shader_name_ + " " + kind});
  }
  return out;
}

std::vector<UninitInfo> GridDebugger::uninitialised_reads() const {
  std::vector<UninitInfo> out;
  for (const DebuggedGrid& g : grids_)
    for (const slander::UninitRead& u : g.exec->uninitialised_reads()) {
      const SourceLocation loc = source_location(u.location);
      const std::string name = source_name(u.symbol);
      auto it = std::find_if(out.begin(), out.end(), [&](const UninitInfo& o) {
        return o.line == loc.line && o.variable == name && o.file == loc.file;
      });
      if (it == out.end())
        out.push_back({loc.file, loc.line, name, u.points});
      else
        it->points += u.points;
    }
  std::sort(out.begin(), out.end(), [](const UninitInfo& a, const UninitInfo& b) {
    return std::tie(a.line, a.variable) < std::tie(b.line, b.variable);
  });
  return out;
}

std::vector<VariableInfo> GridDebugger::variables_in_frame(int frame) const {
  std::vector<VariableInfo> out;
  const slander::Execution* x = current();
  if (!program_ || !x) return out;
  for (const slander::ScopeVariable& v : x->visible_variables(frame)) {
    const int k = program_->find_symbol(v.symbol);
    if (k < 0) continue;
    const slander::Symbol& s = program_->symbols()[k];
    if (s.type.base == slander::BaseType::String || s.type.base == slander::BaseType::Void)
      continue;
    if (s.type.base == slander::BaseType::Matrix) continue;
    const char* scope = v.kind == slander::SymKind::Param    ? "param"
                        : v.kind == slander::SymKind::Global ? "global"
                                                             : "local";
    out.push_back({v.name, slander::type_name(s.type), s.varying, scope, v.symbol});
  }
  return out;
}

bool GridDebugger::read_in_frame(const std::string& name, std::vector<GridValues>& out,
                                 std::string& error, int frame) const {
  out.clear();
  const auto ref = parse_symbol_ref(name);
  if (!ref) {
    error = fmt::format("cannot inspect '{}': give a variable, name[i] or name.x", name);
    return false;
  }
  const std::string symbol = resolve_symbol(ref->symbol, frame);
  // A global the shader never mentions (P in most imagers) is not one of its symbols: it is read
  // from the grid, which holds what the host gave it.
  const auto global = slander::global_from_name(symbol);
  for (const DebuggedGrid& g : grids_) {
    auto values = g.exec->values(symbol);
    if (!values && global) values = grid_global(*g.grid, *global);
    if (!values) {
      error = fmt::format("no variable '{}' in shader {}", ref->symbol, shader_name_);
      return false;
    }
    GridValues grid;
    if (!to_grid(*values, *ref, g, grid, error)) return false;
    out.push_back(std::move(grid));
  }
  return true;
}

// A watch: any SL expression, compiled by giles against the shader's symbols with the names in
// scope at this stop, run by slander over each grid's current mask.
bool GridDebugger::evaluate(const std::string& expression, std::vector<GridValues>& out,
                            std::string& error) {
  out.clear();
  const slander::Execution* x = current();
  if (!x) {
    error = "no shader running";
    return false;
  }
  std::vector<std::pair<std::string, std::string>> names;
  for (const slander::ScopeVariable& v : x->visible_variables(0))
    if (v.kind == slander::SymKind::Local && v.name != v.symbol)
      names.emplace_back(v.name, v.symbol);
  std::string key = expression;
  for (const auto& [n, sym] : names) key += "\n" + n + "=" + sym;
  auto it = watch_cache_.find(key);
  if (it == watch_cache_.end()) {
    CompiledWatch compiled;
    if (!shader_slc(error)) return false;
    const giles::ExpressionResult r = giles::Compiler().compile_watch(slc_text_, expression, names);
    if (!r.ok) {
      compiled.error = r.diagnostics_text();
      trim_newlines(compiled.error);
    } else {
      CollectSink load_sink;
      compiled.program = slander::load_slc_text(r.slc, "<watch>", load_sink);
      compiled.result = r.result;
      if (!compiled.program)
        compiled.error = fmt::format("{}", fmt::join(load_sink.messages, "\n"));
    }
    it = watch_cache_.emplace(key, std::move(compiled)).first;
  }
  const CompiledWatch& w = it->second;
  if (!w.program) {
    error = w.error;
    return false;
  }
  const SymbolRef whole{};
  for (DebuggedGrid& g : grids_) {
    const auto values = g.exec->evaluate(*w.program, w.result, error);
    if (!values) return false;
    GridValues grid;
    if (!to_grid(*values, whole, g, grid, error)) return false;
    out.push_back(std::move(grid));
  }
  return true;
}

slander::SymbolValues GridDebugger::grid_global(const slander::ShadingGrid& grid,
                                                slander::Global global) {
  slander::SymbolValues v;
  v.name = std::string(slander::global_name(global));
  v.type = slander::TypeSpec{slander::global_type(global), 0};
  v.varying = slander::global_varying(global);
  v.npoints = v.varying ? grid.npoints() : 1;
  const int ncomp = v.type.ncomp();
  for (int c = 0; c < ncomp; ++c)
    v.floats.insert(v.floats.end(), grid.comp(global, c), grid.comp(global, c) + v.npoints);
  return v;
}

// "name", "name[2]", "name.x" (x y z, r g b): the symbol, and the element/component chosen.
std::optional<GridDebugger::SymbolRef> GridDebugger::parse_symbol_ref(const std::string& text) {
  SymbolRef ref;
  std::string s = text;
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\t'; }),
          s.end());
  if (s.empty()) return std::nullopt;
  const std::size_t dot = s.find('.');
  if (dot != std::string::npos) {
    const std::string sw = s.substr(dot + 1);
    static const std::string kNames[2] = {"xyz", "rgb"};
    if (sw.size() != 1) return std::nullopt;
    for (const auto& names : kNames)
      if (names.find(sw[0]) != std::string::npos) ref.component = int(names.find(sw[0]));
    if (ref.component < 0) return std::nullopt;
    s = s.substr(0, dot);
  }
  const std::size_t open = s.find('[');
  if (open != std::string::npos) {
    if (s.back() != ']') return std::nullopt;
    const std::string digits = s.substr(open + 1, s.size() - open - 2);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit) ||
        digits.size() > 6)
      return std::nullopt;
    ref.index = std::stoi(digits);
    s = s.substr(0, open);
  }
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return std::nullopt;
  ref.symbol = s;
  return ref;
}

// "x@half.2" -> "x" (the name as written); temporaries stay as they are.
std::string GridDebugger::source_name(const std::string& symbol) {
  if (symbol.empty() || symbol[0] == '$') return symbol;
  return symbol.substr(0, symbol.find_first_of("@."));
}

SourceLocation GridDebugger::source_location(const slander::CodeLocation& loc) const {
  if (!program_) return {std::string(), loc.line};
  const auto& files = program_->files();
  return {loc.file >= 0 && loc.file < int(files.size()) ? files[loc.file] : std::string(),
          loc.line};
}

FaultInfo GridDebugger::to_fault(const DebuggedGrid& g, const slander::FaultReport& r) const {
  FaultInfo f;
  f.grid = int(&g - grids_.data());
  const SourceLocation loc = source_location(r.location);
  f.file = loc.file;
  f.line = loc.line;
  f.pc = r.pc;
  f.instruction = r.instruction;
  f.variable = source_name(r.symbol);
  f.nan = r.nan;
  f.points = r.points;
  for (int p : r.points)
    if (std::size_t(p) * 2 + 1 < g.raster.size())
      f.raster.insert(f.raster.end(), {g.raster[p * 2], g.raster[p * 2 + 1]});
  f.zeroed = r.zeroed;
  for (const auto& op : r.operands) f.operands.push_back({source_name(op.name), "", op.value});
  return f;
}

// One grid's values of a symbol (element/component chosen by `ref`) as GridValues, with the
// grid's running mask and raster positions.
bool GridDebugger::to_grid(const slander::SymbolValues& values, const SymbolRef& ref,
                           const DebuggedGrid& g, GridValues& grid, std::string& error) const {
  const int ncomp = values.type.ncomp();
  const std::string& what = ref.symbol.empty() ? values.name : ref.symbol;
  if (values.type.base == slander::BaseType::String || (ncomp != 1 && ncomp != 3)) {
    error = fmt::format("'{}' is a {}: only floats and triples can be shown", what,
                        slander::type_name(values.type));
    return false;
  }
  int element = 0, component = ref.component;
  if (ref.index >= 0) {
    if (values.type.is_array())
      element = ref.index;
    else if (ncomp == 3 && component < 0)
      component = ref.index;
    else {
      error = fmt::format("'{}' is not an array", what);
      return false;
    }
    if (values.type.is_array() && element >= values.type.elements()) {
      error = fmt::format("{}: index {} is past the end ({} elements)", what, element,
                          values.type.elements());
      return false;
    }
  }
  if (component >= 0 && ncomp != 3) {
    error = fmt::format("'{}' has no components", what);
    return false;
  }
  grid.nu = g.grid->nu();
  grid.nv = g.grid->nv();
  grid.channels = component >= 0 ? 1 : ncomp;
  const int n = grid.npoints();
  grid.data.resize(std::size_t(n) * grid.channels);
  for (int i = 0; i < n; ++i) {
    const int p = values.npoints == 1 ? 0 : i;
    if (component >= 0)
      grid.data[i] = values.at(p, component, element);
    else
      for (int c = 0; c < ncomp; ++c)
        grid.data[std::size_t(i) * ncomp + c] = values.at(p, c, element);
  }
  if (!g.exec->finished()) {
    const auto mask = g.exec->mask();
    grid.active.assign(mask.begin(), mask.end());
    grid.active.resize(std::size_t(n), 0);
  } else if (!all_finished()) {
    grid.active.assign(std::size_t(n), 0);  // finished early: none of its points are at this stop
  }
  grid.raster = g.raster;
  return true;
}

// The shader's .slc text (for compiling conditions and watches); compiled lazily.
bool GridDebugger::shader_slc(std::string& error) {
  if (slc_text_.empty() && !source_path_.empty()) {
    const giles::Result r = giles::Compiler().compile(source_path_);
    if (r.ok) slc_text_ = r.slc;
  }
  if (slc_text_.empty()) {
    error = "the shader's compiled form is not available";
    return false;
  }
  return true;
}

std::string GridDebugger::main_file() const {
  if (!program_ || program_->files().empty()) return {};
  return program_->files().front();
}

bool GridDebugger::install_breakpoints(const std::vector<Breakpoint>& breakpoints,
                                       std::string& error) {
  if (breakpoints.size() == installed_.size() &&
      std::equal(breakpoints.begin(), breakpoints.end(), installed_.begin(),
                 [](const Breakpoint& a, const Breakpoint& b) {
                   return a.line == b.line && a.condition == b.condition &&
                          a.hit_target == b.hit_target;
                 }))
    return true;
  const std::string file = main_file();
  std::vector<std::tuple<int, int, std::optional<slander::BreakCondition>>> parsed;
  for (const Breakpoint& b : breakpoints) {
    std::optional<slander::BreakCondition> condition;
    if (!b.condition.empty()) {
      std::string text = b.condition;
      bool all = false;
      if (text.rfind("all ", 0) == 0)
        all = true, text = text.substr(4);
      else if (text.rfind("any ", 0) == 0)
        text = text.substr(4);
      condition = slander::parse_break_condition(text);
      if (!condition) condition = compile_condition(text, error);
      if (!condition) {
        error = fmt::format("breakpoint at line {}: cannot use the condition '{}': {}", b.line,
                            b.condition, error);
        return false;
      }
      condition->all_points = all;
    }
    parsed.emplace_back(b.line, b.hit_target, condition);
  }
  for (DebuggedGrid& g : grids_) {
    g.exec->clear_breakpoints();
    for (const auto& [line, hits, condition] : parsed)
      g.exec->add_breakpoint(file, line, hits, condition);
  }
  installed_ = breakpoints;
  return true;
}

// A name as written in the source: the variable in scope in `frame` (slander's
// visible_variables, from giles' .var scopes); else (a .slc without scopes) the innermost inlined
// function's "name@function", then any.
std::string GridDebugger::resolve_symbol(const std::string& name, int frame) const {
  const slander::Execution* x = current();
  if (x) {
    const std::string sym = x->resolve(name, frame);
    if (!sym.empty()) return sym;
  }
  if (!program_ || program_->find_symbol(name) >= 0) return name;
  std::vector<std::string> functions;
  if (x)
    for (const slander::StackFrame& f : x->call_stack())
      if (!f.function.empty()) functions.push_back(f.function);
  std::string fallback;
  for (const slander::Symbol& sym : program_->symbols()) {
    const std::size_t at = sym.name.find('@');
    if (at == std::string::npos || sym.name.compare(0, at, name) != 0 || at != name.size())
      continue;
    const std::string owner = sym.name.substr(at + 1);
    for (const std::string& f : functions)
      if (owner == f || owner.rfind(f, 0) == 0) return sym.name;
    if (fallback.empty()) fallback = sym.name;
  }
  return fallback.empty() ? name : fallback;
}

// A full SL expression: compiled by giles against the shader's symbols, loaded by slander.
std::optional<slander::BreakCondition> GridDebugger::compile_condition(const std::string& text,
                                                                       std::string& error) {
  if (!shader_slc(error)) return std::nullopt;
  const giles::ExpressionResult r = giles::Compiler().compile_expression(slc_text_, text);
  if (!r.ok) {
    error = r.diagnostics_text();
    trim_newlines(error);
    return std::nullopt;
  }
  CollectSink load_sink;
  auto program = slander::load_slc_text(r.slc, "<condition>", load_sink);
  if (!program) {
    error = fmt::format("{}", fmt::join(load_sink.messages, "\n"));
    return std::nullopt;
  }
  slander::BreakCondition condition;
  condition.program = std::move(program);
  condition.result = r.result;
  return condition;
}

bool GridDebugger::all_finished() const {
  return std::all_of(grids_.begin(), grids_.end(),
                     [](const DebuggedGrid& g) { return g.exec->finished(); });
}

const slander::Execution* GridDebugger::current() const {
  for (const DebuggedGrid& g : grids_)
    if (!g.exec->finished()) return g.exec.get();
  return grids_.empty() ? nullptr : grids_.front().exec.get();
}

}  // namespace buffy::viewer
