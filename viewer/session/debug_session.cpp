// DebugSession: the bookkeeping between a user (GUI, script, debug adapter) and the engine that
// renders and runs shaders. The engine does the work; the session remembers the selection, the
// breakpoints, the inspectors, where execution stands, and turns that into JSON.
#include "viewer/debug_session.h"

#include "buffy/read_file.h"
#include "session_json.h"

#include <algorithm>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

namespace buffy::viewer {

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::NotStarted: return "not started";
    case StopReason::Step: return "step";
    case StopReason::Breakpoint: return "breakpoint";
    case StopReason::Finished: return "finished";
    case StopReason::Error: return "error";
    case StopReason::Fault: return "nan";
    case StopReason::Range: return "range";
  }
  return "?";
}

DisplayRange Inspector::shown() const {
  if (fixed_range) return range;
  if (stats.samples == 0) return {0.0f, 1.0f};
  if (stats.max > stats.min) return {float(stats.min), float(stats.max)};
  // A constant: show it mid-grey-ish rather than black.
  return {float(stats.min) - 0.5f, float(stats.max) + 0.5f};
}

DebugSession::DebugSession(std::unique_ptr<SessionEngine> engine, MessageSink sink)
    : engine_(std::move(engine)), sink_(std::move(sink)) {}

DebugSession::~DebugSession() = default;

void DebugSession::report(const std::string& message) const {
  if (sink_) sink_(message);
}

MessageSink DebugSession::set_sink(MessageSink sink) {
  std::swap(sink, sink_);
  return sink;
}

bool DebugSession::open(const std::string& path) {
  std::string error;
  if (!engine_->open(path, error)) {
    report(error);
    return false;
  }
  document_ = path;
  selected_.reset();
  debugging_ = false;
  rendered_ = false;
  return true;
}

void DebugSession::start_render() {
  engine_->start_render();
  rendered_ = true;
}

void DebugSession::wait_render() {
  if (!rendered_) start_render();
  engine_->wait_render();
}

bool DebugSession::update_frame(RenderFrame& frame) {
  const std::uint64_t version = frame.version;
  const bool done = frame.done;
  const int width = frame.width;
  engine_->snapshot(frame);  // copies only when something landed since frame.version
  return frame.version != version || frame.done != done || frame.width != width;
}

bool DebugSession::pick(int x, int y) {
  RenderFrame frame;
  frame.version = ~std::uint64_t(0);
  engine_->snapshot(frame);
  if (frame.width == 0) {
    report("pick: nothing rendered yet (run `render` first)");
    return false;
  }
  if (x < 0 || y < 0 || x >= frame.width || y >= frame.height) {
    report("pick: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
           std::to_string(frame.width) + "x" + std::to_string(frame.height) + " image");
    return false;
  }
  const std::uint32_t id = frame.ids[std::size_t(y) * frame.width + x];
  if (id == 0) {
    report("pick: no object at pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")");
    return false;
  }
  return select_object(id);
}

std::vector<FrameInfo> DebugSession::frames() {
  if (!debugging_) return {};
  if (!history_.live()) {  // a recorded stop: its stack strings "function  file:line"
    std::vector<FrameInfo> out;
    for (const std::string& f : stack_) {
      FrameInfo fi;
      fi.function = f.substr(0, f.find(' '));
      const std::size_t colon = f.rfind(':');
      fi.file = f.substr(f.find_last_of(' ') + 1, colon - f.find_last_of(' ') - 1);
      fi.line = colon == std::string::npos ? 0 : std::atoi(f.c_str() + colon + 1);
      const std::size_t k = out.size();
      if (k < stack_shaders_.size()) fi.shader = stack_shaders_[k];
      out.push_back(fi);
    }
    return out;
  }
  return engine_->frames();
}

bool DebugSession::select_named(const std::string& name) {
  RenderFrame frame;
  frame.version = ~std::uint64_t(0);
  engine_->snapshot(frame);
  std::vector<std::uint32_t> seen;
  for (std::uint32_t id : frame.ids) {
    if (id == 0 || std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
    seen.push_back(id);
    const std::optional<ObjectInfo> info = engine_->object(id);
    if (info && info->name == name) return select_object(id);
  }
  report("no visible object named '" + name + "'");
  return false;
}

bool DebugSession::select_object(std::uint32_t id) {
  std::optional<ObjectInfo> info = engine_->object(id);
  if (!info) {
    report("pick: unknown object id " + std::to_string(id));
    return false;
  }
  selected_ = std::move(info);
  source_text_.clear();
  resume_line_ = 0;
  return begin_debug({});
}

bool DebugSession::begin_debug(const std::string& source) {
  std::string error;
  history_.clear();
  compile_errors_.clear();
  debugging_ = false;
  stop_ = StopReason::NotStarted;
  if (!engine_->begin_debug(selected_->id, source, compile_errors_, error)) {
    for (const CompileError& e : compile_errors_) report(e.message);
    if (!error.empty()) report(error);
    return false;
  }
  shader_name_ = engine_->shader_name();
  source_path_ = engine_->source_path();
  source_text_ = source.empty() ? engine_->source_text() : source;
  grid_count_ = engine_->grid_count();
  debugging_ = true;
  location_ = engine_->location();
  stack_ = engine_->call_stack();
  update_stack_shaders();
  fault_.reset();
  uninit_.clear();
  history_.clear();
  stop_number_ = 0;
  refresh_inspectors();
  record_stop();
  return true;
}

bool DebugSession::recompile(const std::string& text) {
  if (!selected_) {
    report("recompile: no object selected");
    return false;
  }
  // The line to come back to; kept across failed attempts so fixing the error still returns there.
  if (debugging_) resume_line_ = stop_ != StopReason::Finished ? location_.line : 0;
  const int line = resume_line_;
  if (!begin_debug(text)) {
    source_text_ = text;  // keep the user's edit so the errors can be fixed in place
    return false;
  }
  resume_line_ = 0;
  if (line > 0) return run_to_line(line);
  return true;
}

bool DebugSession::ready_to_run() const {
  if (!selected_) {
    report("no object selected: pick one first");
    return false;
  }
  if (!debugging_) {
    report("the selected object's shader is not ready to run (see the errors above)");
    return false;
  }
  return true;
}

bool DebugSession::move(SessionEngine::Step kind, int target_line) {
  if (!ready_to_run()) return false;
  if (!history_.live()) {
    // Viewing the past: steps replay the recorded stops; the others return to the newest.
    const bool step = kind == SessionEngine::Step::Instruction || kind == SessionEngine::Step::Line ||
                      kind == SessionEngine::Step::Over || kind == SessionEngine::Step::Out;
    return step ? history_forward() : history_seek(history_.size() - 1);
  }
  if (stop_ == StopReason::Finished && kind != SessionEngine::Step::Continue && kind != SessionEngine::Step::Fault) {
    report("the shader has finished: reset or run to start again");
    return false;
  }
  std::string error;
  const StopReason reason = engine_->step(kind, target_line, breakpoints_, error);
  stop_ = reason;
  location_ = engine_->location();
  stack_ = engine_->call_stack();
  update_stack_shaders();
  fault_ = reason == StopReason::Fault ? engine_->fault() : std::nullopt;
  uninit_ = engine_->uninitialised_reads();
  refresh_inspectors();
  if (reason != StopReason::Error) record_stop();
  if (reason == StopReason::Error) {
    report(error.empty() ? "step failed" : error);
    return false;
  }
  return true;
}

bool DebugSession::reset() {
  if (!selected_) {
    report("reset: no object selected");
    return false;
  }
  return begin_debug(source_text_);
}

bool DebugSession::run() { return reset() && continue_(); }
bool DebugSession::continue_() {
  if (!history_.live()) return history_seek(history_.size() - 1);
  if (stop_ == StopReason::Finished && !reset()) return false;
  return move(SessionEngine::Step::Continue, 0);
}
bool DebugSession::step_instruction() { return move(SessionEngine::Step::Instruction, 0); }
bool DebugSession::step_line() { return move(SessionEngine::Step::Line, 0); }
bool DebugSession::step_over() { return move(SessionEngine::Step::Over, 0); }
bool DebugSession::step_out() { return move(SessionEngine::Step::Out, 0); }
bool DebugSession::run_to_line(int line) { return move(SessionEngine::Step::RunToLine, line); }
bool DebugSession::run_to_fault() {
  if (!history_.live()) return history_seek(history_.size() - 1);
  if (stop_ == StopReason::Finished && !reset()) return false;
  return move(SessionEngine::Step::Fault, 0);
}

std::vector<VariableInfo> DebugSession::variables() {
  if (!debugging_) return {};
  return engine_->variables();
}

std::vector<VariableInfo> DebugSession::variables_in_frame(int frame) {
  if (!debugging_) return {};
  return engine_->variables_in_frame(frame);
}

void DebugSession::set_breakpoint(int line, const std::string& condition, int hit_target, const std::string& file) {
  for (Breakpoint& b : breakpoints_)
    if (b.line == line && b.file == file) {
      b.condition = condition;
      b.hit_target = hit_target;
      return;
    }
  breakpoints_.push_back({line, condition, hit_target, file});
  std::sort(breakpoints_.begin(), breakpoints_.end(),
            [](const Breakpoint& a, const Breakpoint& b) { return std::tie(a.file, a.line) < std::tie(b.file, b.line); });
}

void DebugSession::clear_breakpoints_in(const std::string& file) {
  std::erase_if(breakpoints_, [&](const Breakpoint& b) { return b.file == file; });
}

void DebugSession::clear_breakpoint(int line, const std::string& file) {
  std::erase_if(breakpoints_, [&](const Breakpoint& b) { return b.line == line && b.file == file; });
}

std::string DebugSession::shown_file() const {
  if (!debugging_ || location_.file.empty() || source_path_.empty()) return {};
  const auto name = [](const std::string& p) { return p.substr(p.find_last_of('/') + 1); };
  return name(location_.file) == name(source_path_) ? std::string() : location_.file;
}

const std::string& DebugSession::shown_text() {
  const std::string file = shown_file();
  if (file.empty()) return source_text_;
  if (file != shown_path_) {
    shown_path_ = file;
    shown_text_.clear();
    if (!buffy::read_file(file, &shown_text_)) shown_text_.clear();  // shown as empty
  }
  return shown_text_;
}

void DebugSession::update_stack_shaders() {
  stack_shaders_.clear();
  for (const FrameInfo& f : engine_->frames()) stack_shaders_.push_back(f.shader);
}

std::string DebugSession::where() const {
  if (!debugging_ || stack_shaders_.empty()) return {};
  std::string out;
  std::string last;
  for (auto it = stack_shaders_.rbegin(); it != stack_shaders_.rend(); ++it) {
    if (it->empty() || *it == last) continue;
    out += (out.empty() ? "" : " > ") + *it;
    last = *it;
  }
  return fmt::format("{} (line {})", out, location_.line);
}

void DebugSession::toggle_breakpoint(int line, const std::string& file) {
  const bool had = std::any_of(breakpoints_.begin(), breakpoints_.end(),
                               [&](const Breakpoint& b) { return b.line == line && b.file == file; });
  if (had) clear_breakpoint(line, file);
  else set_breakpoint(line, {}, 0, file);
}

Inspector& DebugSession::add_inspector(const std::string& var) {
  if (Inspector* existing = find_inspector(var)) return *existing;
  inspectors_.push_back(Inspector{});
  inspectors_.back().var = var;
  refresh_inspectors();
  if (history_.live()) history_.update_newest(recorded_variables());
  return inspectors_.back();
}

Inspector& DebugSession::add_watch(const std::string& expression) {
  for (Inspector& in : inspectors_)
    if (in.watch && in.var == expression) return in;
  inspectors_.push_back(Inspector{});
  inspectors_.back().var = expression;
  inspectors_.back().watch = true;
  refresh_inspectors();
  if (history_.live()) history_.update_newest(recorded_variables());
  return inspectors_.back();
}

std::vector<RecordedVariable> DebugSession::recorded_variables() const {
  std::vector<RecordedVariable> out;
  for (const Inspector& in : inspectors_) out.push_back({in.var, in.watch, in.grids, in.stats, in.error});
  return out;
}

void DebugSession::record_stop() {
  RecordedStop stop;
  stop.number = ++stop_number_;
  stop.file = location_.file;
  stop.line = location_.line;
  stop.status = stop_reason_name(stop_);
  stop.reason = int(stop_);
  stop.stack = stack_;
  stop.stack_shaders = stack_shaders_;
  stop.variables = recorded_variables();
  history_.record(std::move(stop));
}

void DebugSession::show_recorded() {
  const RecordedStop* stop = history_.current();
  if (!stop) return;
  location_ = {stop->file, stop->line};
  stop_ = StopReason(stop->reason);
  stack_ = stop->stack;
  stack_shaders_ = stop->stack_shaders;
  for (Inspector& in : inspectors_) {
    in.grids.clear();
    in.stats = GridStats{};
    in.error = "not recorded at this stop (added later)";
    for (const RecordedVariable& v : stop->variables)
      if (v.var == in.var && v.watch == in.watch) {
        in.grids = v.grids;
        in.stats = v.stats;
        in.error = v.error;
      }
  }
}

bool DebugSession::history_back() {
  if (!history_.back()) {
    report(history_.size() == 0 ? "back: nothing recorded" : "back: this is the oldest recorded stop");
    return false;
  }
  show_recorded();
  return true;
}

bool DebugSession::history_forward() {
  if (!history_.forward()) {
    report("forward: this is the newest stop");
    return false;
  }
  show_recorded();
  if (history_.live()) refresh_inspectors();  // inspectors added in the past read the live state
  return true;
}

bool DebugSession::history_seek(std::size_t index) {
  if (!history_.seek(index)) {
    report("history: no recorded stop " + std::to_string(index));
    return false;
  }
  show_recorded();
  if (history_.live()) refresh_inspectors();
  return true;
}

bool DebugSession::make_filmstrip(const std::string& var, int line, int max_frames) {
  if (!selected_ || !debugging_) {
    report("filmstrip: no shader running (pick an object first)");
    return false;
  }
  const int resume = stop_ != StopReason::Finished && stop_ != StopReason::NotStarted ? location_.line : 0;
  const std::vector<Breakpoint> saved = breakpoints_;
  breakpoints_ = {Breakpoint{line, {}, 0, {}}};
  Filmstrip strip;
  strip.var = var;
  strip.line = line;
  std::string error;
  bool ok = reset();
  while (ok && int(strip.frames.size()) < max_frames) {
    ok = move(SessionEngine::Step::Continue, 0);
    if (!ok || stop_ == StopReason::Finished || location_.line != line) break;
    FilmFrame frame;
    frame.hit = int(strip.frames.size()) + 1;
    const bool plain = engine_->read(var, frame.grids, error);
    if (!plain && !engine_->evaluate(var, frame.grids, error)) {
      report("filmstrip: " + error);
      ok = false;
      break;
    }
    std::vector<const GridValues*> grids;
    for (const GridValues& g : frame.grids) grids.push_back(&g);
    frame.stats = compute_stats(grids);
    strip.frames.push_back(std::move(frame));
  }
  breakpoints_ = saved;
  const bool restored = reset() && (resume <= 0 || run_to_line(resume));
  if (!ok) return false;
  if (strip.frames.empty()) {
    report("filmstrip: line " + std::to_string(line) + " is never reached");
    return false;
  }
  bool first = true;
  for (const FilmFrame& f : strip.frames) {
    if (f.stats.samples == 0) continue;
    strip.range.lo = first ? float(f.stats.min) : std::min(strip.range.lo, float(f.stats.min));
    strip.range.hi = first ? float(f.stats.max) : std::max(strip.range.hi, float(f.stats.max));
    first = false;
  }
  if (strip.range.hi <= strip.range.lo) strip.range = {strip.range.lo - 0.5f, strip.range.lo + 0.5f};
  filmstrip_ = std::move(strip);
  return restored;
}

void DebugSession::remove_inspector(std::size_t index) {
  if (index < inspectors_.size()) inspectors_.erase(inspectors_.begin() + std::ptrdiff_t(index));
}

Inspector* DebugSession::find_inspector(const std::string& var) {
  for (Inspector& inspector : inspectors_)
    if (inspector.var == var && !inspector.watch) return &inspector;
  return nullptr;
}

void DebugSession::refresh_inspectors() {
  if (!history_.live()) {
    show_recorded();
    return;
  }
  for (Inspector& inspector : inspectors_) {
    inspector.grids.clear();
    inspector.error.clear();
    inspector.stats = GridStats{};
    if (!debugging_) {
      inspector.error = "no shader running";
      continue;
    }
    const bool ok = inspector.watch ? engine_->evaluate(inspector.var, inspector.grids, inspector.error)
                                    : engine_->read(inspector.var, inspector.grids, inspector.error);
    if (!ok) {
      inspector.grids.clear();
      if (inspector.error.empty()) inspector.error = "cannot read " + inspector.var;
      continue;
    }
    std::vector<const GridValues*> grids;
    for (const GridValues& g : inspector.grids) grids.push_back(&g);
    inspector.stats = compute_stats(grids);
    if (inspector.range_check) inspector.stats.out_of_range = count_out_of_range(grids, inspector.check);
  }
  refresh_aliasing();
}

bool DebugSession::read(const std::string& name, std::vector<GridValues>& grids, std::string& error) {
  grids.clear();
  if (!debugging_) {
    error = "no shader running";
    return false;
  }
  return engine_->read(name, grids, error);
}

bool DebugSession::read_in_frame(const std::string& name, std::vector<GridValues>& grids, std::string& error,
                                 int frame) {
  grids.clear();
  if (!debugging_) {
    error = "no shader running";
    return false;
  }
  return engine_->read_in_frame(name, grids, error, frame);
}

bool DebugSession::evaluate(const std::string& expression, std::vector<GridValues>& grids, std::string& error) {
  grids.clear();
  if (!debugging_) {
    error = "no shader running";
    return false;
  }
  return engine_->evaluate(expression, grids, error);
}

std::vector<PointValue> DebugSession::values_at(int grid, int point) {
  std::vector<PointValue> out;
  if (!debugging_ || grid < 0 || grid >= grid_count_) return out;
  for (const VariableInfo& var : engine_->variables()) {
    std::vector<GridValues> grids;
    std::string error;
    if (!engine_->read(var.name, grids, error) || grid >= int(grids.size())) continue;
    const GridValues& g = grids[grid];
    // Uniform values come back as one-point grids: every point sees the same value.
    const int p = g.npoints() == 1 ? 0 : point;
    if (p < 0 || p >= g.npoints()) continue;
    PointValue value{var.name, var.type, {}};
    for (int c = 0; c < g.channels; ++c) value.values.push_back(g.value(p, c));
    out.push_back(std::move(value));
  }
  return out;
}

std::string DebugSession::state_json() const {
  nlohmann::json j;
  j["document"] = document_;
  j["object"] = selected_ ? selected_->name : "";
  j["object_id"] = selected_ ? selected_->id : 0;
  nlohmann::json shaders = nlohmann::json::array();
  if (selected_)
    for (const ShaderRef& s : selected_->shaders)
      shaders.push_back({{"kind", s.kind}, {"name", s.name}, {"source", s.source_path}});
  j["shaders"] = shaders;
  j["shader"] = shader_name_;
  j["file"] = location_.file;
  j["line"] = location_.line;
  j["status"] = stop_reason_name(stop_);
  j["debugging"] = debugging_;
  j["grids"] = grid_count_;
  j["stack"] = stack_;
  j["stack_shaders"] = stack_shaders_;
  j["where"] = where();
  nlohmann::json bps = nlohmann::json::array();
  for (const Breakpoint& b : breakpoints_) {
    nlohmann::json bp = {{"line", b.line}, {"condition", b.condition}};
    if (!b.file.empty()) bp["file"] = b.file;
    bps.push_back(bp);
  }
  j["breakpoints"] = bps;
  nlohmann::json errors = nlohmann::json::array();
  for (const CompileError& e : compile_errors_)
    errors.push_back({{"line", e.line}, {"column", e.column}, {"message", e.message}});
  j["compile_errors"] = errors;
  nlohmann::json inspectors = nlohmann::json::array(), watches = nlohmann::json::array();
  for (const Inspector& in : inspectors_) {
    nlohmann::json i;
    i[in.watch ? "expr" : "var"] = in.var;
    i["min"] = in.stats.min;
    i["max"] = in.stats.max;
    i["mean"] = in.stats.mean;
    i["stddev"] = in.stats.stddev;
    i["active"] = in.stats.points;
    i["nan"] = in.stats.nan_count;
    i["inf"] = in.stats.inf_count;
    std::size_t total = 0;
    for (const GridValues& g : in.grids) total += std::size_t(g.npoints());
    i["points"] = total;
    if (!in.error.empty()) i["error"] = in.error;
    add_range_state(in, i);
    (in.watch ? watches : inspectors).push_back(i);
  }
  j["inspectors"] = inspectors;
  j["watches"] = watches;
  if (fault_) {
    nlohmann::json f;
    f["grid"] = fault_->grid;
    f["file"] = fault_->file;
    f["line"] = fault_->line;
    f["instruction"] = fault_->instruction;
    f["variable"] = fault_->variable;
    f["kind"] = fault_->range ? "range" : fault_->nan ? "nan" : "inf";
    f["points"] = fault_->points;
    f["zeroed"] = fault_->zeroed;
    nlohmann::json ops = nlohmann::json::array();
    for (const PointValue& o : fault_->operands) ops.push_back({{"name", o.name}, {"value", o.values}});
    f["operands"] = ops;
    j["fault"] = f;
  } else {
    j["fault"] = nullptr;
  }
  nlohmann::json h;
  h["stops"] = history_.size();
  h["index"] = history_.index();
  h["live"] = history_.live();
  h["bytes"] = history_.bytes();
  h["limit"] = history_.limit();
  h["dropped"] = history_.dropped();
  h["stop"] = history_.current() ? history_.current()->number : 0;
  j["history"] = h;
  if (filmstrip_) {
    nlohmann::json frames = nlohmann::json::array();
    for (const FilmFrame& f : filmstrip_->frames)
      frames.push_back({{"hit", f.hit}, {"min", f.stats.min}, {"max", f.stats.max}, {"mean", f.stats.mean},
                        {"active", f.stats.points}});
    j["filmstrip"] = {{"var", filmstrip_->var}, {"line", filmstrip_->line}, {"frames", frames}};
  } else {
    j["filmstrip"] = nullptr;
  }
  nlohmann::json un = nlohmann::json::array();
  for (const UninitInfo& u : uninit_)
    un.push_back({{"file", u.file}, {"line", u.line}, {"variable", u.variable}, {"points", u.points}});
  j["uninitialised"] = un;
  add_aliasing_state(*this, j);
  // The texture lookups that have run (their footprints read like variables: "texture@12.swidth").
  nlohmann::json lookups = nlohmann::json::array();
  if (debugging_)
    for (const VariableInfo& v : engine_->variables())
      if (v.scope == "lookup") lookups.push_back(v.name);
  j["lookups"] = lookups;
  return j.dump(2);
}

bool DebugSession::write_state(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out << state_json() << "\n";
  if (!out) {
    report("state: cannot write " + path);
    return false;
  }
  return true;
}

}  // namespace buffy::viewer
