// GridDebugger (grid_debugger.h): every grid's Execution moved together, read together.
#include "grid_debugger.h"

#include <fmt/format.h>
#include <giles/compiler.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <tuple>

#include "range_watch.h"
#include "session_messages.h"

namespace buffy::viewer {

namespace {
// The program of a debugger expression giles compiled (a watch, a condition), loaded by slander;
// null, and why (giles' or the loader's messages), when either refuses it.
std::shared_ptr<const slander::Program> load_expression(const giles::ExpressionResult& r, const char* name,
                                                        std::string& why) {
  std::shared_ptr<const slander::Program> program;
  if (r.ok) {
    MessageCollector load_sink;
    program = slander::load_slc_text(r.slc, name, load_sink);
    if (!program) why = load_sink.take();
  } else {
    why = r.diagnostics_text();
  }
  trim_newlines(why);
  return program;
}
}  // namespace

void GridDebugger::start(std::vector<DebuggedGrid> grids, const slander::Program& program,
                         std::string shader_name) {
  clear();
  grids_ = std::move(grids);
  for (DebuggedGrid& g : grids_) prepare(*g.exec);
  program_ = &program;
  shader_name_ = std::move(shader_name);
}

void GridDebugger::clear() {
  grids_.clear();
  program_ = nullptr;
  installed_.clear();
  breakpoints_.clear();
  watch_cache_.clear();
  fault_.reset();
}

void GridDebugger::prepare(slander::Execution& x) const {
  x.set_instruction_budget(kInstructionBudget);
  x.set_fault_tracking(true);
  x.reset();  // tracking starts from the first instruction
  apply_breakpoints(x);
}

void GridDebugger::apply_breakpoints(slander::Execution& x) const {
  x.clear_breakpoints();
  for (const ParsedBreakpoint& b : breakpoints_)
    x.add_breakpoint(b.file, b.line, b.hits, b.condition);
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
  const bool single_step =
      kind == Step::Instruction || kind == Step::Line || kind == Step::Over || kind == Step::Out;
  bool any_breakpoint = false;
  for (DebuggedGrid& g : grids_) {
    if (done(g)) continue;
    slander::StopReason r = slander::StopReason::Finished;
    for (;;) {
      slander::Execution& x = *g.exec;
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
      if (r != slander::StopReason::Finished) break;
      // The shader ran to its end: the grid moves on to its next one, if any; a single step
      // stops at the next shader's first instruction.
      finish_stage(g);
      if (done(g)) break;
      if (single_step) {
        r = slander::StopReason::Step;
        break;
      }
    }
    slander::Execution& x = *g.exec;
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
      if (index_of(g) == fault_->grid || g.exec->faults().empty()) continue;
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

StopReason GridDebugger::run_to_range(const std::string& var, float lo, float hi,
                                      const std::vector<Breakpoint>& breakpoints,
                                      std::string& error) {
  if (grids_.empty()) {
    error = "no shader running";
    return StopReason::Error;
  }
  const auto ref = parse_symbol_ref(var);
  if (!ref) {
    error = fmt::format("cannot range-check '{}': give a variable, name[i] or name.x", var);
    return StopReason::Error;
  }
  if (!install_breakpoints(breakpoints, error)) return StopReason::Error;
  fault_.reset();
  const std::string symbol = resolve_symbol(ref->symbol, 0);
  bool any_breakpoint = false;
  for (DebuggedGrid& g : grids_) {
    // The grid's shaders in turn, as step() runs them: the check watches the shaders that have
    // the variable; the others run to their end (or a breakpoint).
    bool checked = false;
    while (!done(g)) {
      slander::Execution& x = *g.exec;
      if (x.finished()) {
        finish_stage(g);
        continue;
      }
      if (!x.values(symbol)) {
        const slander::StopReason r = x.run();
        if (r == slander::StopReason::Breakpoint) {
          any_breakpoint = true;
          break;
        }
        if (r != slander::StopReason::Finished) break;
        continue;
      }
      checked = true;
      RangeRun run = run_to_out_of_range(x, symbol, ref->index, ref->component, lo, hi, g.raster,
                                         index_of(g));
      if (run.error) {
        error = run.message;
        return StopReason::Error;
      }
      any_breakpoint |= run.breakpoint;
      if (run.hit) {
        if (!fault_)
          fault_ = std::move(run.hit);
        else if (run.hit->pc == fault_->pc)
          fault_->raster.insert(fault_->raster.end(), run.hit->raster.begin(),
                                run.hit->raster.end());
        break;
      }
      if (!x.finished()) break;  // stopped at a breakpoint
    }
    if (!checked && !done(g) && !any_breakpoint && !fault_) {
      error = fmt::format("no variable '{}' in the object's shaders", var);
      return StopReason::Error;
    }
  }
  if (fault_) return StopReason::Range;
  if (all_finished()) return StopReason::Finished;
  return any_breakpoint ? StopReason::Breakpoint : StopReason::Step;
}

SourceLocation GridDebugger::location() const {
  const slander::Execution* x = current();
  if (!x) return {};
  return source_location(x->current_program(), x->location());
}

// "function  file:line" per frame, innermost first (frames() also says which shader).
std::vector<std::string> GridDebugger::call_stack() const {
  std::vector<std::string> out;
  for (const FrameInfo& f : frames())
    out.push_back(fmt::format("{}  {}:{}", f.function,
                              f.file.empty() ? std::string("?")
                                             : std::filesystem::path(f.file).filename().string(),
                              f.line));
  return out;
}

std::vector<FrameInfo> GridDebugger::frames() const {
  std::vector<FrameInfo> out;
  const DebuggedGrid* g = current_grid();
  if (!g) return out;
  for (const slander::StackFrame& f : g->exec->call_stack()) {
    const slander::Program& prog = f.program ? *f.program : g->exec->program();
    const SourceLocation loc = source_location(prog, f.location);
    out.push_back({f.function.empty() ? prog.name() : f.function, loc.file, loc.line,
                   shader_label(*g, f)});
  }
  return out;
}

std::string GridDebugger::shader_label(const DebuggedGrid& g, const slander::StackFrame& f) const {
  const slander::Program& prog = f.program ? *f.program : g.exec->program();
  return fmt::format("{} {}", prog.name(), slander::shader_type_name(prog.type()));
}

std::vector<UninitInfo> GridDebugger::uninitialised_reads() const {
  std::vector<UninitInfo> out;
  for (const DebuggedGrid& g : grids_)
    for (const slander::UninitRead& u : g.exec->uninitialised_reads()) {
      const SourceLocation loc = source_location(g.exec->program(), u.location);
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
  const slander::Program* prog = frame_program(frame);
  if (!prog || !x) return out;
  for (const slander::ScopeVariable& v : x->visible_variables(frame)) {
    const int k = prog->find_symbol(v.symbol);
    if (k < 0) continue;
    const slander::Symbol& s = prog->symbols()[k];
    if (s.type.base == slander::BaseType::String || s.type.base == slander::BaseType::Void)
      continue;
    if (s.type.base == slander::BaseType::Matrix) continue;
    const char* scope = v.kind == slander::SymKind::Param    ? "param"
                        : v.kind == slander::SymKind::Global ? "global"
                                                             : "local";
    out.push_back({v.name, slander::type_name(s.type), s.varying, scope, v.symbol});
  }
  // The texture lookups' footprints (slander's lookup_names: "texture@12.swidth").
  if (frame == 0)
    for (const std::string& name : x->lookup_names())
      out.push_back({name, "float", true, "lookup", name});
  return out;
}

// Every grid's values of a variable of the shader the session stands in (frame `frame`); grids
// standing in another shader (ahead or behind, or culled after displacement) give their points
// as inactive zeros.
bool GridDebugger::read_in_frame(const std::string& name, std::vector<GridValues>& out,
                                 std::string& error, int frame) const {
  out.clear();
  if (is_lookup_name(name)) return read_lookup(name, out, error);
  const auto ref = parse_symbol_ref(name);
  if (!ref) {
    error = fmt::format("cannot inspect '{}': give a variable, name[i] or name.x", name);
    return false;
  }
  const slander::Program* prog = frame_program(frame);
  const std::string symbol = resolve_symbol(ref->symbol, frame);
  const auto global = reads_grid_globals() ? slander::global_from_name(symbol) : std::nullopt;
  bool found = false;
  for (const DebuggedGrid& g : grids_) {
    std::optional<slander::SymbolValues> values;
    if (frame_program_of(g, frame) == prog) {
      values = g.exec->values(symbol, frame);
      if (!values && global) values = grid_global(g.exec->grid(), *global);
    }
    GridValues grid;
    if (!values) {
      inactive_grid(g, grid);
      out.push_back(std::move(grid));
      continue;
    }
    found = true;
    if (!to_grid(*values, *ref, g, grid, error, frame)) return false;
    out.push_back(std::move(grid));
  }
  if (!found) {
    error = fmt::format("no variable '{}' in shader {}", ref->symbol,
                        prog ? prog->name() : shader_name_);
    return false;
  }
  return true;
}

// A watch: any SL expression, compiled by giles against the symbols of the shader the session
// stands in with the names in scope at this stop, run by slander over each grid's current mask.
bool GridDebugger::evaluate(const std::string& expression, std::vector<GridValues>& out,
                            std::string& error) {
  out.clear();
  if (is_lookup_name(expression)) return read_lookup(expression, out, error);
  const slander::Execution* x = current();
  if (!x) {
    error = "no shader running";
    return false;
  }
  const slander::Program* prog = &x->current_program();
  std::vector<std::pair<std::string, std::string>> names;
  for (const slander::ScopeVariable& v : x->visible_variables(0))
    if (v.kind == slander::SymKind::Local && v.name != v.symbol)
      names.emplace_back(v.name, v.symbol);
  std::string key = prog->name() + "\n" + expression;
  for (const auto& [n, sym] : names) key += "\n" + n + "=" + sym;
  auto it = watch_cache_.find(key);
  if (it == watch_cache_.end()) {
    CompiledWatch compiled;
    const giles::ExpressionResult r = giles::Compiler().compile_watch(*prog, expression, names);
    compiled.program = load_expression(r, "<watch>", compiled.error);
    compiled.result = r.result;
    it = watch_cache_.emplace(key, std::move(compiled)).first;
  }
  const CompiledWatch& w = it->second;
  if (!w.program) {
    error = w.error;
    return false;
  }
  const SymbolRef whole{};
  for (DebuggedGrid& g : grids_) {
    GridValues grid;
    if (frame_program_of(g, 0) != prog) {
      inactive_grid(g, grid);
      out.push_back(std::move(grid));
      continue;
    }
    const auto values = g.exec->evaluate(*w.program, w.result, error);
    if (!values) return false;
    if (!to_grid(*values, whole, g, grid, error, 0)) return false;
    out.push_back(std::move(grid));
  }
  return true;
}

// "texture@12.s": a lookup's footprint field (no SL symbol has a digit after its '@').
bool GridDebugger::is_lookup_name(const std::string& name) {
  const std::size_t at = name.find('@');
  return at != std::string::npos && at + 1 < name.size() &&
         std::isdigit(static_cast<unsigned char>(name[at + 1]));
}

// A lookup's field over every grid; a point is active where the call ran (its last run).
bool GridDebugger::read_lookup(const std::string& name, std::vector<GridValues>& out,
                               std::string& error) const {
  bool any = false;
  for (const DebuggedGrid& g : grids_) {
    std::vector<std::uint8_t> ran;
    const auto values = g.exec ? g.exec->lookup_values(name, &ran) : std::nullopt;
    GridValues grid;
    if (!values) {  // this grid has not run the call: none of its points are shown
      inactive_grid(g, grid);
      out.push_back(std::move(grid));
      continue;
    }
    any = true;
    if (!to_grid(*values, SymbolRef{}, g, grid, error, 0)) return false;
    grid.active.assign(ran.begin(), ran.end());
    grid.active.resize(std::size_t(grid.npoints()), 0);
    out.push_back(std::move(grid));
  }
  if (!any) {
    out.clear();
    error = fmt::format(
        "no lookup '{}' has run in shader {} (lookups are CALL@LINE.s, .t, .swidth, .twidth, "
        ".mip)",
        name, shader_name_);
    return false;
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

SourceLocation GridDebugger::source_location(const slander::Program& prog,
                                             const slander::CodeLocation& loc) {
  const auto& files = prog.files();
  return {loc.file >= 0 && loc.file < int(files.size()) ? files[loc.file] : std::string(),
          loc.line};
}

// The program frame `frame` of a grid's call stack runs in (null: no such frame).
const slander::Program* GridDebugger::frame_program_of(const DebuggedGrid& g, int frame) {
  if (!g.exec) return nullptr;
  const auto stack = g.exec->call_stack();
  if (frame < 0 || frame >= int(stack.size())) return nullptr;
  return stack[std::size_t(frame)].program;
}

const slander::Program* GridDebugger::frame_program(int frame) const {
  const DebuggedGrid* g = current_grid();
  return g ? frame_program_of(*g, frame) : nullptr;
}

// A grid with no point at this stop: its size, zeros, nothing active.
void GridDebugger::inactive_grid(const DebuggedGrid& g, GridValues& grid) {
  grid.nu = g.exec->grid().nu();
  grid.nv = g.exec->grid().nv();
  grid.channels = 1;
  grid.data.assign(std::size_t(grid.npoints()), 0.0f);
  grid.active.assign(std::size_t(grid.npoints()), 0);
  grid.raster = g.raster;
}

FaultInfo GridDebugger::to_fault(const DebuggedGrid& g, const slander::FaultReport& r) const {
  FaultInfo f;
  f.grid = index_of(g);
  const SourceLocation loc = source_location(g.exec->program(), r.location);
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
// grid's running mask (in frame `frame`) and raster positions.
bool GridDebugger::to_grid(const slander::SymbolValues& values, const SymbolRef& ref,
                           const DebuggedGrid& g, GridValues& grid, std::string& error,
                           int frame) const {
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
  grid.nu = g.exec->grid().nu();
  grid.nv = g.exec->grid().nv();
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
    const auto mask = g.exec->mask(frame);
    grid.active.assign(mask.begin(), mask.end());
    grid.active.resize(std::size_t(n), 0);
  } else if (!all_finished()) {
    grid.active.assign(std::size_t(n), 0);  // finished early: none of its points are at this stop
  }
  grid.raster = g.raster;
  return true;
}

// Every shader the debugged grids run, once each: the debugged one first, then the others (a
// light, the displacement, the atmosphere).
std::vector<const slander::Program*> GridDebugger::shaders() const {
  std::vector<const slander::Program*> progs;
  auto add = [&](const slander::Program* p) {
    if (p && std::find(progs.begin(), progs.end(), p) == progs.end()) progs.push_back(p);
  };
  add(program_);
  for (const DebuggedGrid& g : grids_) {
    add(&g.exec->program());
    if (const slander::ShaderGroup* gr = g.exec->group()) {
      for (const slander::ShaderInstance* s : {gr->displacement, gr->surface, gr->atmosphere})
        if (s) add(s->program.get());
      for (const slander::ShaderInstance* s : gr->lights)
        if (s) add(s->program.get());
    }
  }
  return progs;
}

// Some shader the grids run has the symbol `name`.
bool GridDebugger::a_shader_has(const std::string& name) const {
  const std::vector<const slander::Program*> progs = shaders();
  return std::any_of(progs.begin(), progs.end(), [&](const slander::Program* p) { return p->find_symbol(name) >= 0; });
}

// The shaders a breakpoint's condition at `file`:`line` compiles against: each whose code has
// the line (a header several shaders include has several), each condition binding to its own
// shader's symbols. Where none has, the one whose source files include `file`, else the
// debugged shader, bound by name to whichever shader runs (`exact` false).
std::vector<const slander::Program*> GridDebugger::condition_shaders(const std::string& file, int line,
                                                                     bool& exact) const {
  const std::vector<const slander::Program*> progs = shaders();
  std::vector<const slander::Program*> at_line;
  for (const slander::Program* p : progs)
    if (!p->pcs_for_line(file, line).empty()) at_line.push_back(p);
  exact = !at_line.empty();
  if (exact || progs.empty()) return at_line;
  const std::string base = std::filesystem::path(file).filename().string();
  for (const slander::Program* p : progs)
    for (const std::string& f : p->files())
      if (f == file || std::filesystem::path(f).filename() == base) return {p};
  return {program_};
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
                          a.hit_target == b.hit_target && a.file == b.file;
                 }))
    return true;
  const std::string file = main_file();
  std::vector<ParsedBreakpoint> parsed;
  for (const Breakpoint& b : breakpoints) {
    std::optional<slander::BreakCondition> condition;
    if (!b.condition.empty()) {
      std::string text = b.condition;
      bool all = false;
      if (text.rfind("all ", 0) == 0)
        all = true, text = text.substr(4);
      else if (text.rfind("any ", 0) == 0)
        text = text.substr(4);
      // An SL expression (giles), else "SYMBOL OP NUMBER" (P.z, Ci[1]) over a symbol some
      // shader has; giles' error otherwise.
      condition = compile_condition(b.file.empty() ? file : b.file, b.line, text, error);
      if (!condition) {
        auto simple = slander::parse_break_condition(text);
        if (simple && a_shader_has(simple->symbol.substr(0, simple->symbol.find_first_of("[.")))) {
          condition = std::move(simple);
          error.clear();
        }
      }
      if (!condition) {
        error = fmt::format("breakpoint at line {}: cannot use the condition '{}': {}", b.line,
                            b.condition, error);
        return false;
      }
      condition->all_points = all;
    }
    // A breakpoint without a file is in the debugged shader's source; others in any shader's.
    parsed.push_back({b.file.empty() ? file : b.file, b.line, b.hit_target, condition});
  }
  breakpoints_ = std::move(parsed);
  for (DebuggedGrid& g : grids_) apply_breakpoints(*g.exec);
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
  const slander::Program* prog = frame_program(frame);
  if (!prog) prog = program_;
  if (!prog || prog->find_symbol(name) >= 0) return name;
  std::vector<std::string> functions;
  if (x)
    for (const slander::StackFrame& f : x->call_stack())
      if (!f.function.empty()) functions.push_back(f.function);
  std::string fallback;
  for (const slander::Symbol& sym : prog->symbols()) {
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

// A full SL expression: compiled by giles against each shader of condition_shaders, loaded by
// slander. Where the shader has code on the line, once per set of names in scope there (the
// formals and locals of the function the line is in, as a watch at a stop there sees them; a
// function inlined twice binds them to other symbols at each call). It fails only when it
// compiles for none (the first error): a condition naming a light's parameter at a line of a
// header the surface shares stops in the light only.
std::optional<slander::BreakCondition> GridDebugger::compile_condition(const std::string& file, int line,
                                                                       const std::string& text,
                                                                       std::string& error) const {
  bool exact = false;
  const std::vector<const slander::Program*> progs = condition_shaders(file, line, exact);
  if (progs.empty()) {
    error = "no shader is being debugged";
    return std::nullopt;
  }
  slander::BreakCondition condition;
  std::string first_error;
  auto compile = [&](const slander::Program* prog, const std::vector<std::pair<std::string, std::string>>& names,
                     std::vector<int> pcs) {
    const giles::ExpressionResult r = giles::Compiler().compile_expression(*prog, text, names);
    std::string why;
    std::shared_ptr<const slander::Program> program = load_expression(r, "<condition>", why);
    if (!program) {
      if (first_error.empty()) first_error = why;
      return;
    }
    condition.compiled.push_back({exact ? prog : nullptr, std::move(program), r.result, std::move(pcs)});
  };
  for (const slander::Program* prog : progs) {
    if (!exact) {
      compile(prog, {}, {});
      continue;
    }
    // The line's pcs grouped by the local names in scope at each.
    std::vector<std::pair<std::vector<std::pair<std::string, std::string>>, std::vector<int>>> scopes;
    for (int pc : prog->pcs_for_line(file, line)) {
      std::vector<std::pair<std::string, std::string>> names;
      for (const slander::ScopeVariable& v : slander::variables_at(*prog, pc))
        if (v.kind == slander::SymKind::Local && v.name != v.symbol) names.emplace_back(v.name, v.symbol);
      auto same = std::find_if(scopes.begin(), scopes.end(), [&](const auto& s) { return s.first == names; });
      if (same == scopes.end()) scopes.push_back({std::move(names), {pc}});
      else same->second.push_back(pc);
    }
    for (auto& [names, pcs] : scopes) compile(prog, names, std::move(pcs));
  }
  if (condition.compiled.empty()) {
    error = first_error;
    return std::nullopt;
  }
  return condition;
}

bool GridDebugger::all_finished() const {
  return std::all_of(grids_.begin(), grids_.end(),
                     [this](const DebuggedGrid& g) { return done(g); });
}

const DebuggedGrid* GridDebugger::current_grid() const {
  for (const DebuggedGrid& g : grids_)
    if (!done(g)) return &g;
  return grids_.empty() ? nullptr : &grids_.front();
}

const slander::Execution* GridDebugger::current() const {
  const DebuggedGrid* g = current_grid();
  return g ? g->exec.get() : nullptr;
}

}  // namespace buffy::viewer
