// The debugger's Execution: one shader run on one grid, advanced by steps. It drives the same
// interpreter as rendering with a DebugHook that decides, before each instruction, whether to
// pause (step counts, line changes, inlined-call depth, breakpoints with hit counts and
// conditions, a caller's predicate). Inspection copies symbol values, the running mask and
// statistics out of the VM state at the stop.
#include "slander/debug.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "debug_faults.h"
#include "engine.h"

namespace slander {

std::string_view stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::Step: return "step";
    case StopReason::Breakpoint: return "breakpoint";
    case StopReason::Predicate: return "predicate";
    case StopReason::Finished: return "finished";
    case StopReason::Error: return "error";
    case StopReason::Fault: return "fault";
  }
  return "?";
}

float SymbolValues::at(int point, int comp, int elem) const {
  int nc = type.ncomp();
  std::size_t k = (static_cast<std::size_t>(elem) * nc + comp) * npoints + (npoints > 1 ? point : 0);
  return k < floats.size() ? floats[k] : 0.0f;
}

namespace {

// A variable, optionally with one component: "x", "x@f", "Ci[1]", "P.z". Anything else ("d2 *
// intensity", "-x", "f(x)") is an expression for the compiled path.
bool simple_operand(std::string_view s) {
  auto ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '@' || c == '$'; };
  std::size_t i = 0;
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  while (i < s.size() && ident(s[i])) ++i;
  if (i == 0) return false;
  if (i == s.size()) return true;
  if (s[i] == '.') return i + 2 == s.size() && std::string_view("xyzrgb").find(s[i + 1]) != std::string_view::npos;
  if (s[i] != '[' || s.back() != ']' || i + 2 >= s.size()) return false;
  for (std::size_t k = i + 1; k + 1 < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
  return true;
}

}  // namespace

std::optional<BreakCondition> parse_break_condition(std::string_view text) {
  static const std::pair<std::string_view, BreakCondition::Cmp> ops[] = {
      {"<=", BreakCondition::Cmp::Le}, {">=", BreakCondition::Cmp::Ge}, {"==", BreakCondition::Cmp::Eq},
      {"!=", BreakCondition::Cmp::Ne}, {"<", BreakCondition::Cmp::Lt},  {">", BreakCondition::Cmp::Gt}};
  for (auto& [tok, cmp] : ops) {
    std::size_t p = text.find(tok);
    if (p == std::string_view::npos) continue;
    auto trim = [](std::string_view s) {
      while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
      while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
      return s;
    };
    std::string_view lhs = trim(text.substr(0, p)), rhs = trim(text.substr(p + tok.size()));
    if (lhs.empty() || rhs.empty() || !simple_operand(lhs)) return std::nullopt;
    std::string num(rhs);
    char* end = nullptr;
    float v = std::strtof(num.c_str(), &end);
    if (end != num.c_str() + num.size()) return std::nullopt;
    BreakCondition c;
    c.symbol = std::string(lhs);
    c.cmp = cmp;
    c.value = v;
    return c;
  }
  return std::nullopt;
}

struct Execution::State : detail::DebugHook {
  Execution* owner = nullptr;
  detail::Exec x;
  detail::EngineCtx ctx;
  mutable detail::Exec cond_exec;  // compiled breakpoint conditions run here
  std::vector<std::vector<float>> saved;  // grid globals at construction
  bool prepared = false;
  // This run's light cache (ctx.lights points here, so Executions sharing an engine never
  // share lights), and the light running under the hook (-1: none).
  std::vector<detail::LightResult> lights;
  int sub = -1;
  bool sub_at_block_end = false;  // it started at the end of an illuminance body
  bool after_light = false;       // the shader resumes at the instruction that ran the light
  // hook state
  StepMode mode = StepMode::Instruction;
  const std::function<bool(const Execution&)>* pred = nullptr;
  int steps = 0;
  int start_line = 0, start_file = -1, start_depth = 0;
  const detail::Exec* start_exec = nullptr;
  int target_line = 0;
  std::string target_file;
  int prev_pc = -1;
  const detail::Exec* prev_exec = nullptr;
  bool first = true;
  bool entry = true;  // nothing has run since the start (reset)
  bool track = false;  // fault tracking
  detail::FaultTracker tracker;
  detail::LookupLog lookups;  // texture lookups' footprints (lookup_log.h)
  StopReason reason = StopReason::Step;

  const detail::Exec& cur() const { return sub >= 0 ? *lights[static_cast<std::size_t>(sub)].exec : x; }
  const detail::EngineCtx& cur_ctx() const { return sub >= 0 ? *lights[static_cast<std::size_t>(sub)].ctx : ctx; }

  // The Exec that frame `frame` of call_stack() runs in: the light's first frames, then ours.
  const detail::Exec& exec_of_frame(int frame) const {
    if (sub < 0) return x;
    return frame <= detail::exec_fn_depth(cur()) ? cur() : x;
  }

  // Inlined-call depth over the shader and the light running inside it.
  int depth_of(const detail::Exec& ex) const {
    int d = detail::exec_fn_depth(x);
    return &ex == &x ? d : d + 1 + detail::exec_fn_depth(ex);
  }

  bool line_event(const detail::Exec& ex, int pc) const {
    if (prev_pc < 0 || prev_exec != &ex) return true;
    CodeLocation a = ex.prog->location(pc), b = ex.prog->location(prev_pc);
    return a.line != b.line || a.file != b.file || pc != prev_pc + 1;
  }

  bool before(detail::Exec& ex) override {
    const bool own = &ex == &x;
    int pc = ex.pc;
    bool skip_checks = first;
    first = false;
    if (own && track && tracker.after(ex) && mode == StepMode::ToFault) {
      reason = StopReason::Fault;
      return true;  // just after the instruction that produced it
    }
    bool ev = line_event(ex, pc);
    CodeLocation loc = ex.prog->location(pc);
    bool stop = false;
    if (!skip_checks) {
      switch (mode) {
        case StepMode::Instruction: stop = true; break;
        case StepMode::LineInto:
        case StepMode::LineOver: {
          bool depth_ok = mode == StepMode::LineInto || depth_of(ex) <= start_depth;
          stop = ev && depth_ok &&
                 (&ex != start_exec || loc.line != start_line || loc.file != start_file || pc <= prev_pc);
          break;
        }
        case StepMode::Out: stop = depth_of(ex) < start_depth; break;
        case StepMode::ToLine: {
          if (ev && loc.line == target_line && loc.file >= 0) {
            std::vector<int> pcs = ex.prog->pcs_for_line(target_file, target_line);
            stop = !pcs.empty() && std::find(pcs.begin(), pcs.end(), pc) != pcs.end();
            if (!stop && !pcs.empty()) {
              CodeLocation want = ex.prog->location(pcs[0]);
              stop = want.file == loc.file;
            }
          }
          break;
        }
        case StepMode::Until: stop = pred && (*pred)(*owner); break;
        case StepMode::Run:      // only breakpoints stop it
        case StepMode::ToFault:  // only a fault (above) or a breakpoint stops it
          break;
      }
      if (stop) reason = mode == StepMode::Until ? StopReason::Predicate : StopReason::Step;
    }
    // Back at the instruction that ran a light: its breakpoints counted when it was reached.
    const bool returning = own && after_light;
    after_light = false;
    // breakpoints count every arrival at their line (also the first instruction of a call)
    if (!stop && ev && loc.file >= 0 && !returning) {
      for (auto& bp : owner->breakpoints_) {
        if (!bp.enabled || bp.line != loc.line) continue;
        std::vector<int> pcs = ex.prog->pcs_for_line(bp.file, bp.line);
        bool at = false;
        for (int p : pcs)
          if (ex.prog->location(p).file == loc.file) at = true;
        if (!at) continue;
        // Resuming from this very stop skips it; but a run from the very start stops once at a
        // breakpoint on the first instruction (stop on entry).
        if (skip_checks && !(entry && (mode == StepMode::Run || mode == StepMode::ToLine))) continue;
        if (bp.condition && !condition_holds(*bp.condition)) continue;
        ++bp.hits;
        if (bp.hit_target == 0 || bp.hits == bp.hit_target) {
          stop = true;
          reason = StopReason::Breakpoint;
        }
      }
    }
    if (stop) return true;
    if (own && run_lights(false)) return true;
    if (own && track) tracker.before(ex);
    prev_exec = &ex;
    prev_pc = pc;
    return false;
  }

  bool before_block_end(detail::Exec& ex) override { return &ex == &x && run_lights(true); }

  // Runs, under this hook, each light the shader's next step would run (detail::pending_light).
  // True when one paused (the shader then pauses too, before its instruction or block end).
  bool run_lights(bool block_end) {
    for (;;) {
      const detail::PendingLight pl = detail::pending_light(x, block_end);
      if (pl.light < 0) return false;
      detail::LightResult* lr = detail::begin_light_run(x, pl.light, pl.pos[0], pl.pos[1], pl.pos[2], pl.pstep_v);
      if (!lr) return false;
      sub = pl.light;
      sub_at_block_end = block_end;
      if (lr->exec->failed) {
        finish_light(false);
        continue;
      }
      const detail::RunResult r = detail::exec_run(*lr->exec, this);
      if (r == detail::RunResult::Paused) return true;
      finish_light(r == detail::RunResult::Done);
      if (x.failed) return false;  // the shader's instruction stops on it
    }
  }

  void finish_light(bool ok) {
    detail::LightResult& lr = lights[static_cast<std::size_t>(sub)];
    sub = -1;
    detail::end_light_run(x, lr, ok);
  }

  // Binds a compiled expression program's shader symbols to the running shader's storage (by
  // name) and runs it over the current mask. False (and why) when it cannot.
  bool run_bound(const Program& cp, std::string& why) const {
    const detail::Exec& e = cur();
    detail::Exec& ce = cond_exec;
    detail::exec_bind_storage(ce, cp, e.n, e.stride, e.nu, e.nv);
    ce.ctx = const_cast<detail::EngineCtx*>(&cur_ctx());
    ce.budget = 1000000;
    const auto& syms = cp.symbols();
    for (std::size_t s = 0; s < syms.size(); ++s) {
      if (syms[s].kind == SymKind::Temp || syms[s].kind == SymKind::Const) continue;
      // `$bound:NAME` (giles' watches: a temporary a source name is bound to) binds to NAME.
      std::string_view name = syms[s].name;
      if (name.rfind("$bound:", 0) == 0) name.remove_prefix(7);
      int m = e.prog->find_symbol(name);
      if (m < 0 && syms[s].kind == SymKind::Global && cur_ctx().grid) {
        ce.data[s] = cur_ctx().grid->comp(static_cast<Global>(syms[s].global), 0);
        continue;
      }
      if (m < 0) {
        why = "'" + syms[s].name + "' is not a variable of the running shader";
        return false;
      }
      const Symbol& ms = e.prog->symbols()[m];
      if (!(ms.type == syms[s].type) || ms.varying != syms[s].varying) {
        why = "'" + syms[s].name + "' does not match the running shader's variable";
        return false;
      }
      if (ms.type.base == BaseType::String) {
        ce.str[s] = e.str[m];
      } else {
        ce.data[s] = e.data[m];
        ce.cstep[s] = e.cstep[m];
      }
    }
    exec_start_masked(ce, cp.main_begin(), cp.main_end(), e.mask ? e.mask : e.full_mask.data());
    if (detail::exec_run(ce, nullptr) != detail::RunResult::Done) {
      why = ce.errors.empty() ? "the expression did not run to its end" : ce.errors.front().message;
      return false;
    }
    return true;
  }

  // Runs a compiled condition program over the current mask.
  bool compiled_condition_holds(const BreakCondition& c) const {
    const detail::Exec& e = cur();
    const BreakCondition::Compiled* k = nullptr;
    for (const BreakCondition::Compiled& candidate : c.compiled)
      if (candidate.program && (!candidate.shader || candidate.shader == e.prog) &&
          (candidate.pcs.empty() || std::find(candidate.pcs.begin(), candidate.pcs.end(), e.pc) != candidate.pcs.end())) {
        k = &candidate;
        break;
      }
    if (!k) return false;  // compiled for other shaders (or other calls) only
    const Program& cp = *k->program;
    int res = cp.find_symbol(k->result);
    if (res < 0 || cp.symbols()[res].type.base != BaseType::Float) return false;
    std::string why;
    if (!run_bound(cp, why)) return false;
    const auto& syms = cp.symbols();
    const float* p = cond_exec.data[res];
    int cnt = syms[res].varying ? e.n : 1;
    bool any = false, all = true;
    for (int i = 0; i < cnt; ++i) {
      if (cnt > 1 && !e.active(i)) continue;
      bool h = p[i] != 0.0f;
      any |= h;
      all &= h;
    }
    return c.all_points ? all : any;
  }

  bool condition_holds(const BreakCondition& c) const {
    if (!c.compiled.empty()) return compiled_condition_holds(c);
    const detail::Exec& e = cur();
    std::string name = c.symbol;
    int comp = 0;
    std::size_t br = name.find('[');
    std::size_t dot = name.find('.');
    if (br != std::string::npos && name.back() == ']') {
      comp = std::atoi(name.substr(br + 1).c_str());
      name = name.substr(0, br);
    } else if (dot != std::string::npos && dot + 2 == name.size()) {
      char k = name[dot + 1];
      comp = k == 'x' || k == 'r' ? 0 : k == 'y' || k == 'g' ? 1 : 2;
      name = name.substr(0, dot);
    }
    int s = e.prog->find_symbol(name);
    if (s < 0) return false;
    const Symbol& sy = e.prog->symbols()[s];
    if (sy.type.base == BaseType::String || comp < 0 || comp >= sy.type.ncomp() * sy.type.elements()) return false;
    const float* p = e.data[s] + comp * e.cstep[s];
    int cnt = sy.varying ? e.n : 1;
    bool any = false, all = true;
    for (int i = 0; i < cnt; ++i) {
      if (cnt > 1 && !e.active(i)) continue;
      float v = p[i];
      bool h = false;
      switch (c.cmp) {
        case BreakCondition::Cmp::Lt: h = v < c.value; break;
        case BreakCondition::Cmp::Le: h = v <= c.value; break;
        case BreakCondition::Cmp::Gt: h = v > c.value; break;
        case BreakCondition::Cmp::Ge: h = v >= c.value; break;
        case BreakCondition::Cmp::Eq: h = v == c.value; break;
        case BreakCondition::Cmp::Ne: h = v != c.value; break;
      }
      any |= h;
      all &= h;
    }
    return c.all_points ? all && cnt > 0 : any;
  }
};

Execution::Execution(ShadingEngine& engine, ShadingGrid& grid, const ShaderInstance& shader,
                     const ShaderGroup* group)
    : engine_(engine), grid_(grid), shader_(shader), group_(group), state_(std::make_unique<State>()) {
  state_->owner = this;
  for (int g = 0; g < kGlobalCount; ++g) {
    Global gl = static_cast<Global>(g);
    int nc = TypeSpec{global_type(gl), 0}.ncomp();
    int n = global_varying(gl) ? grid.npoints() : 1;
    std::vector<float> v;
    for (int c = 0; c < nc; ++c) v.insert(v.end(), grid.comp(gl, c), grid.comp(gl, c) + n);
    state_->saved.push_back(std::move(v));
  }
  state_->x.budget = engine.instruction_budget();
  reset();
}

Execution::~Execution() = default;

void Execution::reset() {
  State& s = *state_;
  for (int g = 0; g < kGlobalCount; ++g) {
    Global gl = static_cast<Global>(g);
    int nc = TypeSpec{global_type(gl), 0}.ncomp();
    int n = global_varying(gl) ? grid_.npoints() : 1;
    for (int c = 0; c < nc; ++c) std::memcpy(grid_.comp(gl, c), s.saved[g].data() + c * n, sizeof(float) * n);
  }
  s.sub = -1;
  s.after_light = false;
  if (group_) detail::reset_lights(s.lights, group_->lights);
  else s.lights.clear();
  if (shader_.program && shader_.program->type() == ShaderType::Surface) {
    grid_.fill(Global::Ci, 0.0f, 0.0f, 0.0f);
    grid_.fill(Global::Oi, 1.0f, 1.0f, 1.0f);
  }
  std::uint64_t budget = s.x.budget;
  detail::init_ctx(s.ctx, engine_, grid_, shader_, group_);
  s.ctx.lights = &s.lights;
  s.lookups.clear();
  s.ctx.lookups = &s.lookups;
  s.prepared = shader_.program && detail::prepare_exec(s.x, s.ctx, grid_, shader_, budget);
  if (!s.prepared && shader_.program) s.x.failed = true;
  s.prev_pc = -1;
  s.prev_exec = nullptr;
  s.first = true;
  s.entry = true;
  s.tracker.reset(s.x);
}

StopReason Execution::advance(StepMode mode, const std::function<bool(const Execution&)>* pred) {
  State& s = *state_;
  if (!s.prepared || s.x.failed) return StopReason::Error;
  if (s.x.done) return StopReason::Finished;
  s.mode = mode;
  s.pred = pred;
  s.first = true;
  const detail::Exec& at = s.cur();
  CodeLocation loc = at.prog->location(at.pc);
  s.start_line = loc.line;
  s.start_file = loc.file;
  s.start_exec = &at;
  s.start_depth = s.depth_of(at);
  if (s.sub >= 0) {
    // Inside a light: it goes on first; the shader resumes where it ran the light.
    const detail::RunResult lr = detail::exec_run(*s.lights[static_cast<std::size_t>(s.sub)].exec, &s);
    if (lr == detail::RunResult::Paused) {
      s.entry = false;
      return s.reason;
    }
    s.finish_light(lr == detail::RunResult::Done);
    if (s.x.failed) return StopReason::Error;
    s.after_light = true;
  }
  detail::RunResult r = detail::exec_run(s.x, &s);
  s.entry = false;
  if (r == detail::RunResult::Error) return StopReason::Error;
  if (r == detail::RunResult::Done) {
    if (s.track && s.tracker.after(s.x) && mode == StepMode::ToFault) return StopReason::Fault;  // the last instruction
    return StopReason::Finished;
  }
  return s.reason;
}

StopReason Execution::step_instruction() { return advance(StepMode::Instruction, nullptr); }
StopReason Execution::step_line() { return advance(StepMode::LineInto, nullptr); }
StopReason Execution::step_over() { return advance(StepMode::LineOver, nullptr); }
StopReason Execution::step_out() { return advance(StepMode::Out, nullptr); }
StopReason Execution::run() { return advance(StepMode::Run, nullptr); }
StopReason Execution::run_to_line(std::string_view file, int line) {
  state_->target_file = std::string(file);
  state_->target_line = line;
  return advance(StepMode::ToLine, nullptr);
}
void Execution::set_fault_tracking(bool on) { state_->track = on; }
bool Execution::fault_tracking() const { return state_->track; }
StopReason Execution::run_to_fault() { return advance(StepMode::ToFault, nullptr); }
const std::vector<FaultReport>& Execution::faults() const { return state_->tracker.faults; }
const std::vector<UninitRead>& Execution::uninitialised_reads() const { return state_->tracker.uninit; }

StopReason Execution::run_until(const std::function<bool(const Execution&)>& pred) { return advance(StepMode::Until, &pred); }

int Execution::add_breakpoint(std::string file, int line, int hit_target, std::optional<BreakCondition> condition) {
  Breakpoint bp;
  bp.id = next_bp_id_++;
  bp.file = std::move(file);
  bp.line = line;
  bp.hit_target = hit_target;
  bp.condition = std::move(condition);
  breakpoints_.push_back(std::move(bp));
  return breakpoints_.back().id;
}
bool Execution::remove_breakpoint(int id) {
  for (auto it = breakpoints_.begin(); it != breakpoints_.end(); ++it)
    if (it->id == id) {
      breakpoints_.erase(it);
      return true;
    }
  return false;
}
void Execution::clear_breakpoints() { breakpoints_.clear(); }

bool Execution::finished() const { return state_->x.done; }
bool Execution::failed() const { return state_->x.failed; }
int Execution::pc() const { return state_->cur().pc; }
CodeLocation Execution::location() const {
  const detail::Exec& x = state_->cur();
  return x.prog ? x.prog->location(x.pc) : CodeLocation{};
}
std::string Execution::location_text() const {
  const detail::Exec& x = state_->cur();
  return x.prog ? x.prog->location_text(x.pc) : "";
}

namespace {

// One Exec's inlined frames, innermost first, from `pc` (the current pc or a call's).
void exec_frames(const detail::Exec& x, int pc, int light, std::vector<StackFrame>& out) {
  std::vector<const detail::Frame*> fns;
  for (const auto& f : x.frames)
    if (f.kind == detail::FrameKind::Func) fns.push_back(&f);
  for (int k = static_cast<int>(fns.size()) - 1; k >= 0; --k) {
    StackFrame sf;
    sf.function = x.prog->code()[fns[k]->op_pc].str;
    sf.pc = pc;
    sf.location = x.prog->location(pc);
    sf.program = x.prog;
    sf.light = light;
    out.push_back(sf);
    pc = fns[k]->op_pc;
  }
  StackFrame top;
  top.function = "";
  top.pc = pc;
  top.location = x.prog->location(pc);
  top.program = x.prog;
  top.light = light;
  out.push_back(top);
}

}  // namespace

std::vector<StackFrame> Execution::call_stack() const {
  const State& s = *state_;
  const detail::Exec& x = s.x;
  std::vector<StackFrame> out;
  if (!x.prog) return out;
  int pc = x.pc;
  if (s.sub >= 0) {
    exec_frames(*s.lights[static_cast<std::size_t>(s.sub)].exec, s.cur().pc, s.sub, out);
    // The shader stands at the instruction that runs the light, or at the end of the
    // illuminance body whose loop moves on to it: that illuminance.
    if (s.sub_at_block_end && !x.frames.empty()) pc = x.frames.back().op_pc;
  }
  exec_frames(x, pc, -1, out);
  return out;
}

int Execution::current_light() const { return state_->sub; }
const Program& Execution::current_program() const { return *state_->cur().prog; }

int Execution::npoints() const { return grid_.npoints(); }
std::span<const std::uint8_t> Execution::mask(int frame) const {
  const detail::Exec& x = state_->exec_of_frame(frame);
  if (x.done || !x.mask) return {x.full_mask.data(), static_cast<std::size_t>(x.n)};
  return {x.mask, static_cast<std::size_t>(x.n)};
}
int Execution::active_count() const {
  int c = 0;
  for (auto m : mask()) c += m;
  return c;
}

std::vector<std::string> Execution::lookup_names() const {
  std::vector<std::string> out;
  const detail::Exec& x = state_->x;
  if (!x.prog) return out;
  const auto& entries = state_->lookups.entries;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    int line = x.prog->location(entries[k].pc).line, same = 1;
    for (std::size_t j = 0; j < k; ++j)
      if (entries[j].call == entries[k].call && x.prog->location(entries[j].pc).line == line) ++same;
    std::string base = entries[k].call + "@" + std::to_string(line) + (same > 1 ? "_" + std::to_string(same) : "");
    for (const char* f : detail::LookupLog::kFields) out.push_back(base + "." + f);
  }
  return out;
}

std::optional<SymbolValues> Execution::lookup_values(std::string_view name, std::vector<std::uint8_t>* ran) const {
  const detail::Exec& x = state_->x;
  std::vector<std::string> names = lookup_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] != name) continue;
    const auto& e = state_->lookups.entries[k / 5];
    SymbolValues v;
    v.name = names[k];
    v.type = TypeSpec{BaseType::Float, 0};
    v.varying = true;
    v.npoints = x.n;
    v.floats = e.field[k % 5];
    v.floats.resize(static_cast<std::size_t>(x.n), 0.0f);
    if (ran) *ran = e.ran;
    return v;
  }
  return std::nullopt;
}

namespace {

// A copy of symbol `s` (`sy`) of the run `x`: its strings, or its floats component after component
// (`n` points when varying, 1 when uniform).
SymbolValues symbol_values(const detail::Exec& x, int s, const Symbol& sy, int n) {
  SymbolValues v;
  v.name = sy.name;
  v.type = sy.type;
  v.varying = sy.varying;
  v.npoints = sy.varying ? n : 1;
  if (sy.type.base == BaseType::String) {
    v.strings = x.str[s];
    return v;
  }
  const int comps = sy.type.ncomp() * sy.type.elements();
  for (int c = 0; c < comps; ++c) {
    const float* p = x.data[s] + c * x.cstep[s];
    v.floats.insert(v.floats.end(), p, p + v.npoints);
  }
  return v;
}

}  // namespace

std::optional<SymbolValues> Execution::values(std::string_view name, int frame) const {
  const detail::Exec& x = state_->exec_of_frame(frame);
  if (!x.prog) return std::nullopt;
  int s = x.prog->find_symbol(name);
  if (s < 0) return frame == 0 && &x == &state_->x ? lookup_values(name) : std::nullopt;
  return symbol_values(x, s, x.prog->symbols()[s], x.n);
}

std::optional<SymbolValues> Execution::evaluate(const Program& cp, std::string_view result, std::string& error) const {
  const State& st = *state_;
  const detail::Exec& ex = st.cur();
  if (!ex.prog || !st.prepared) {
    error = "the shader is not running";
    return std::nullopt;
  }
  int res = cp.find_symbol(result);
  if (res < 0) {
    error = "the expression program has no symbol '" + std::string(result) + "'";
    return std::nullopt;
  }
  if (!st.run_bound(cp, error)) return std::nullopt;
  const Symbol& sy = cp.symbols()[res];
  SymbolValues v = symbol_values(st.cond_exec, res, sy, ex.n);
  if (sy.type.base == BaseType::String) return v;
  const int comps = sy.type.ncomp() * sy.type.elements();
  // Points outside the mask were not computed: 0, not stale values.
  if (v.npoints > 1 && !ex.done && ex.mask && !ex.all_on)
    for (int c = 0; c < comps; ++c)
      for (int i = 0; i < v.npoints; ++i)
        if (!ex.mask[i]) v.floats[static_cast<std::size_t>(c) * v.npoints + i] = 0.0f;
  return v;
}

namespace {

// The inlined function bodies: each fnenter's pc and the end of its body, in code order.
std::vector<std::pair<int, int>> function_bodies(const Program& p) {
  std::vector<std::pair<int, int>> bodies;
  const auto& code = p.code();
  for (int k = 0; k < static_cast<int>(code.size()); ++k)
    if (code[k].op == Op::op_fnenter && !code[k].args.empty()) bodies.emplace_back(k, code[k].args[0]);
  return bodies;
}

// The pc of the innermost fnenter whose body holds `pc` (-1: the shader body).
int owning_function(const std::vector<std::pair<int, int>>& bodies, int pc) {
  int best = -1;
  for (const auto& [k, end] : bodies) {
    if (k >= pc) break;
    if (pc < end) best = k;  // nested bodies start later: the last one wins
  }
  return best;
}

// The variables visible at `pc` in the body of the function whose fnenter is at `owner` (-1:
// the shader body): params, globals, the body's unscoped locals, then its scoped names.
std::vector<ScopeVariable> variables_in(const Program& p, int pc, int owner) {
  std::vector<ScopeVariable> out;
  std::vector<char> scoped(p.symbols().size(), 0);
  for (const VarScope& v : p.var_scopes()) scoped[v.symbol] = 1;
  for (const Symbol& s : p.symbols())
    if (s.kind == SymKind::Param) out.push_back({s.name, s.name, SymKind::Param});
  for (const Symbol& s : p.symbols())
    if (s.kind == SymKind::Global) out.push_back({s.name, s.name, SymKind::Global});
  auto add = [&](const std::string& name, const std::string& symbol) {
    for (auto& o : out)
      if (o.name == name) {
        o.symbol = symbol;  // an inner declaration shadows
        o.kind = SymKind::Local;
        return;
      }
    out.push_back({name, symbol, SymKind::Local});
  };
  if (owner < 0)
    for (std::size_t i = 0; i < p.symbols().size(); ++i) {
      const Symbol& s = p.symbols()[i];
      if (s.kind == SymKind::Local && !scoped[i] && s.name.find('@') == std::string::npos) add(s.name, s.name);
    }
  // Scopes sorted by start: a later (inner) declaration of a name wins.
  std::vector<const VarScope*> in;
  const std::vector<std::pair<int, int>> bodies = function_bodies(p);
  for (const VarScope& v : p.var_scopes())
    if (v.begin <= pc && pc < v.end && owning_function(bodies, v.begin) == owner) in.push_back(&v);
  std::stable_sort(in.begin(), in.end(), [](const VarScope* a, const VarScope* b) { return a->begin < b->begin; });
  for (const VarScope* v : in) add(v->name, p.symbols()[v->symbol].name);
  return out;
}

}  // namespace

std::vector<ScopeVariable> variables_at(const Program& program, int pc) {
  return variables_in(program, pc, owning_function(function_bodies(program), pc));
}

std::vector<ScopeVariable> Execution::visible_variables(int frame) const {
  std::vector<ScopeVariable> out;
  const State& st = *state_;
  // Frames 0.. of a running light are the light's, the rest the shader's.
  const detail::Exec* xp = &st.x;
  int at_pc = st.x.pc;
  if (st.sub >= 0) {
    const detail::Exec& le = st.cur();
    const int light_frames = detail::exec_fn_depth(le) + 1;
    if (frame < light_frames) {
      xp = &le;
      at_pc = le.pc;
    } else {
      frame -= light_frames;
      if (st.sub_at_block_end && !st.x.frames.empty()) at_pc = st.x.frames.back().op_pc;
    }
  }
  const detail::Exec& x = *xp;
  if (!x.prog) return out;
  const Program& p = *x.prog;
  // The frame's pc and the fnenter that opened its function.
  std::vector<const detail::Frame*> fns;
  for (const auto& f : x.frames)
    if (f.kind == detail::FrameKind::Func) fns.push_back(&f);
  int pc = x.done ? p.main_end() : at_pc;
  int owner = fns.empty() ? -1 : fns.back()->op_pc;
  for (int k = static_cast<int>(fns.size()) - 1, f = 0; k >= 0 && f < frame; --k, ++f) {
    pc = fns[k]->op_pc;
    owner = k > 0 ? fns[k - 1]->op_pc : -1;
  }
  if (frame > static_cast<int>(fns.size())) return out;
  return variables_in(p, pc, owner);
}

std::string Execution::resolve(std::string_view name, int frame) const {
  for (const ScopeVariable& v : visible_variables(frame))
    if (v.name == name) return v.symbol;
  return {};
}

std::optional<VarStats> Execution::stats(std::string_view name, int component) const {
  auto v = values(name);
  if (!v || v->type.base == BaseType::String) return std::nullopt;
  auto m = mask();
  int comps = v->type.ncomp() * v->type.elements();
  VarStats st;
  double sum = 0, sum2 = 0;
  bool firstv = true;
  for (int c = 0; c < comps; ++c) {
    if (component >= 0 && c != component) continue;
    for (int i = 0; i < v->npoints; ++i) {
      if (v->npoints > 1 && !m[i]) continue;
      float f = v->floats[static_cast<std::size_t>(c) * v->npoints + i];
      if (std::isnan(f)) { ++st.nan; continue; }
      if (std::isinf(f)) { ++st.inf; continue; }
      if (firstv) { st.min = st.max = f; firstv = false; }
      st.min = std::min<double>(st.min, f);
      st.max = std::max<double>(st.max, f);
      sum += f;
      sum2 += static_cast<double>(f) * f;
      ++st.count;
    }
  }
  if (st.count > 0) {
    st.mean = sum / st.count;
    st.stddev = std::sqrt(std::max(0.0, sum2 / st.count - st.mean * st.mean));
  }
  return st;
}

std::uint64_t Execution::executed() const { return state_->x.executed; }
void Execution::set_instruction_budget(std::uint64_t n) { state_->x.budget = n; }
const std::vector<Diagnostic>& Execution::errors() const { return state_->x.errors; }
const Program& Execution::program() const { return *shader_.program; }

}  // namespace slander
