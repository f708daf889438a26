// DebugSession: the bookkeeping between a user (GUI, script, debug adapter) and the engine that
// renders and runs shaders. The engine does the work; the session remembers the selection, the
// breakpoints, the inspectors, where execution stands, and turns that into JSON.
#include "viewer/debug_session.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

namespace buffy::viewer {

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::NotStarted: return "not started";
    case StopReason::Step: return "step";
    case StopReason::Breakpoint: return "breakpoint";
    case StopReason::Finished: return "finished";
    case StopReason::Error: return "error";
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
  refresh_inspectors();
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

bool DebugSession::move(SessionEngine::Step kind, int target_line) {
  if (!selected_) {
    report("no object selected: pick one first");
    return false;
  }
  if (!debugging_) {
    report("the selected object's shader is not ready to run (see the errors above)");
    return false;
  }
  if (stop_ == StopReason::Finished && kind != SessionEngine::Step::Continue) {
    report("the shader has finished: reset or run to start again");
    return false;
  }
  std::string error;
  const StopReason reason = engine_->step(kind, target_line, breakpoints_, error);
  stop_ = reason;
  location_ = engine_->location();
  stack_ = engine_->call_stack();
  refresh_inspectors();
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
  if (stop_ == StopReason::Finished && !reset()) return false;
  return move(SessionEngine::Step::Continue, 0);
}
bool DebugSession::step_instruction() { return move(SessionEngine::Step::Instruction, 0); }
bool DebugSession::step_line() { return move(SessionEngine::Step::Line, 0); }
bool DebugSession::step_over() { return move(SessionEngine::Step::Over, 0); }
bool DebugSession::step_out() { return move(SessionEngine::Step::Out, 0); }
bool DebugSession::run_to_line(int line) { return move(SessionEngine::Step::RunToLine, line); }

std::vector<VariableInfo> DebugSession::variables() {
  if (!debugging_) return {};
  return engine_->variables();
}

void DebugSession::set_breakpoint(int line, const std::string& condition) {
  for (Breakpoint& b : breakpoints_)
    if (b.line == line) {
      b.condition = condition;
      return;
    }
  breakpoints_.push_back({line, condition});
  std::sort(breakpoints_.begin(), breakpoints_.end(),
            [](const Breakpoint& a, const Breakpoint& b) { return a.line < b.line; });
}

void DebugSession::clear_breakpoint(int line) {
  std::erase_if(breakpoints_, [&](const Breakpoint& b) { return b.line == line; });
}

void DebugSession::toggle_breakpoint(int line) {
  const bool had = std::any_of(breakpoints_.begin(), breakpoints_.end(),
                               [&](const Breakpoint& b) { return b.line == line; });
  if (had) clear_breakpoint(line);
  else set_breakpoint(line);
}

Inspector& DebugSession::add_inspector(const std::string& var) {
  if (Inspector* existing = find_inspector(var)) return *existing;
  inspectors_.push_back(Inspector{});
  inspectors_.back().var = var;
  refresh_inspectors();
  return inspectors_.back();
}

void DebugSession::remove_inspector(std::size_t index) {
  if (index < inspectors_.size()) inspectors_.erase(inspectors_.begin() + std::ptrdiff_t(index));
}

Inspector* DebugSession::find_inspector(const std::string& var) {
  for (Inspector& inspector : inspectors_)
    if (inspector.var == var) return &inspector;
  return nullptr;
}

void DebugSession::refresh_inspectors() {
  for (Inspector& inspector : inspectors_) {
    inspector.grids.clear();
    inspector.error.clear();
    inspector.stats = GridStats{};
    if (!debugging_) {
      inspector.error = "no shader running";
      continue;
    }
    if (!engine_->read(inspector.var, inspector.grids, inspector.error)) {
      inspector.grids.clear();
      if (inspector.error.empty()) inspector.error = "cannot read " + inspector.var;
      continue;
    }
    std::vector<const GridValues*> grids;
    for (const GridValues& g : inspector.grids) grids.push_back(&g);
    inspector.stats = compute_stats(grids);
  }
}

bool DebugSession::read(const std::string& name, std::vector<GridValues>& grids, std::string& error) {
  grids.clear();
  if (!debugging_) {
    error = "no shader running";
    return false;
  }
  return engine_->read(name, grids, error);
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
  nlohmann::json bps = nlohmann::json::array();
  for (const Breakpoint& b : breakpoints_) bps.push_back({{"line", b.line}, {"condition", b.condition}});
  j["breakpoints"] = bps;
  nlohmann::json errors = nlohmann::json::array();
  for (const CompileError& e : compile_errors_)
    errors.push_back({{"line", e.line}, {"column", e.column}, {"message", e.message}});
  j["compile_errors"] = errors;
  nlohmann::json inspectors = nlohmann::json::array();
  for (const Inspector& in : inspectors_) {
    nlohmann::json i;
    i["var"] = in.var;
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
    inspectors.push_back(i);
  }
  j["inspectors"] = inspectors;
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
