// The real SessionEngine (see scene_engine.h):
//
//   open:         RIB --ribparse--> dice::SceneBuilder --> Scene --> dice::Renderer (prepared)
//                 (an .sl document: compiled by giles to learn its name, then a preview RIB
//                 with that surface on a sphere goes the same way)
//   start_render: a worker thread renders into a dice::Framebuffer; its bucket callback copies
//                 each finished bucket into `frame_` under a mutex, which the GUI snapshots
//   begin_debug:  Renderer::shade_object_grids(id, Stage::Displacement) re-dices the object as
//                 the render did and fills each grid's globals (dice::GridShading, the render's
//                 own shading path); each grid's stages (displacement, surface, atmosphere) then
//                 run one after the other under a slander::Execution, and GridShading::complete
//                 does what the render does between them (P copied back, edges snapped, I,
//                 Sides culling); lights run inside the surface's Execution when it queries them
//   step:         the same step on every grid's Execution (a stage that ends moves its grid on
//                 to the next stage); the first unfinished grid's location is where the
//                 session stands
//   read:         Execution::values → GridValues (+ mask, + raster positions of the grid)
#include <buffy/read_file.h>
#include <dice/object_shading.h>
#include <dice/output/framebuffer.h>
#include <dice/renderer.h>
#include <dice/scene_builder.h>
#include <dice/shader_library.h>
#include <giles/compiler.h>
#include <ribparse/parser.h>
#include <slander/debug.h>
#include <slander/program.h>
#include <slander/shading_engine.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <tuple>
#include <mutex>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "range_watch.h"
#include "viewer/scene_engine.h"

namespace buffy::viewer {

namespace {

namespace fs = std::filesystem;

// Instruction budget per grid per step command: a runaway loop becomes an error, not a hang.
constexpr std::uint64_t kInstructionBudget = 200'000'000;

std::string read_file(const std::string& path) {
  std::string text;
  buffy::read_file(path, &text);
  return text;
}

std::string exe_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

class RibSink : public ribparse::DiagnosticSink {
 public:
  explicit RibSink(MessageSink out) : out_(std::move(out)) {}
  void report(const ribparse::Diagnostic& d) override {
    if (d.severity == ribparse::Severity::Info) return;
    std::string text = ribparse::format_diagnostic(d);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    if (d.severity != ribparse::Severity::Warning) ++errors_;
    if (out_) out_(text);
  }
  int errors() const { return errors_; }

 private:
  MessageSink out_;
  int errors_ = 0;
};

class SlanderSink : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override {
    std::string text = slander::format_diagnostic(d);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    messages.push_back(text);
  }
  std::vector<std::string> messages;
};

CompileError to_compile_error(const giles::Diagnostic& d) {
  std::string text = giles::format_diagnostic(d);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return CompileError{d.loc.line, d.loc.col, text};
}

// One grid of the object under the debugger: its shading (globals, stages, as the render
// shades it), the Execution of the stage it stands in (kept after the last one finished, for
// reading), and the raster positions of its points (after displacement).
struct DebugGridState {
  std::unique_ptr<dice::GridShading> shading;
  std::unique_ptr<slander::Execution> exec;
  dice::Stage stage = dice::Stage::Done;  // exec's stage
  std::vector<float> raster;              // x, y per point
  bool done() const { return shading->stage() == dice::Stage::Done; }
};

// "name", "name[2]", "name.x" (x y z, r g b): the symbol, and the element/component chosen.
struct SymbolRef {
  std::string symbol;
  int index = -1;      // [i]: array element, or component of a triple
  int component = -1;  // .x/.y/.z
};

std::optional<SymbolRef> parse_symbol_ref(const std::string& text) {
  SymbolRef ref;
  std::string s = text;
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\t'; }), s.end());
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
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit) || digits.size() > 6)
      return std::nullopt;
    ref.index = std::stoi(digits);
    s = s.substr(0, open);
  }
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return std::nullopt;
  ref.symbol = s;
  return ref;
}

class SceneEngine : public SessionEngine {
 public:
  explicit SceneEngine(MessageSink sink) : sink_(std::move(sink)), rib_sink_(sink_) {}
  ~SceneEngine() override {
    wait_render();
    end_debug();
  }

  bool open(const std::string& path, std::string& error) override {
    wait_render();
    end_debug();
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      error = fmt::format("{}: error: no such file", path);
      return false;
    }
    std::optional<dice::Scene> scene;
    dice::SceneBuilder builder(rib_sink_, [&](dice::Scene& s) {
      if (!scene) scene = std::move(s);
    });
    const bool is_shader = fs::path(path).extension() == ".sl";
    builder.set_rib_path(fs::absolute(path, ec).string());
    if (is_shader) {
      giles::Compiler compiler;
      const giles::Result result = compiler.compile(path);
      if (!result.ok) {
        error = result.diagnostics_text();
        while (!error.empty() && error.back() == '\n') error.pop_back();
        return false;
      }
      ribparse::parse_string(preview_rib(result), path + " (preview)", builder, rib_sink_);
    } else {
      ribparse::parse_file(path, builder, rib_sink_);
    }
    if (!scene) {
      error = fmt::format("{}: error: no frame in the scene (WorldBegin ... WorldEnd)", path);
      return false;
    }
    scene_ = std::make_unique<dice::Scene>(std::move(*scene));
    library_ = std::make_unique<dice::ShaderLibrary>(rib_sink_, dice::ShaderLibrary::default_standard_dirs(exe_path()));
    renderer_ = std::make_unique<dice::Renderer>(*scene_, *library_, rib_sink_);
    if (!renderer_->prepare()) {
      error = fmt::format("{}: error: the scene's shaders could not be prepared", path);
      return false;
    }
    std::lock_guard lock(frame_mutex_);
    frame_ = RenderFrame{};
    return true;
  }

  void start_render() override {
    if (!renderer_ || rendering_) return;
    wait_render();
    {
      std::lock_guard lock(frame_mutex_);
      const int w = scene_->options.hider.xres, h = scene_->options.hider.yres;
      const std::uint64_t version = frame_.version + 1;
      frame_ = RenderFrame{};
      frame_.width = w;
      frame_.height = h;
      frame_.rgba.assign(std::size_t(w) * h * 4, 0.0f);
      frame_.ids.assign(std::size_t(w) * h, 0);
      frame_.version = version;
    }
    rendering_ = true;
    worker_ = std::thread([this] {
      dice::Framebuffer fb(scene_->options.hider, {});
      fb.set_bucket_callback([this](const dice::Framebuffer& f, const dice::PixelRect& b) { copy_bucket(f, b); });
      dice::RenderOptions options;
      options.progress = [this](int done, int total) {
        std::lock_guard lock(frame_mutex_);
        frame_.buckets_done = done;
        frame_.buckets_total = total;
      };
      renderer_->render(fb, options);
      std::lock_guard lock(frame_mutex_);
      frame_.done = true;
      ++frame_.version;
      rendering_ = false;
    });
  }

  void snapshot(RenderFrame& frame) override {
    std::lock_guard lock(frame_mutex_);
    if (frame.version == frame_.version && frame.done == frame_.done && frame.width == frame_.width &&
        !frame.rgba.empty())
      return;
    frame = frame_;
  }

  void wait_render() override {
    if (worker_.joinable()) worker_.join();
  }

  std::optional<ObjectInfo> object(std::uint32_t id) override {
    if (!renderer_) return std::nullopt;
    const dice::ObjectInfo* info = renderer_->object(id);
    if (!info) return std::nullopt;
    ObjectInfo out;
    out.id = id;
    out.name = info->name.empty() ? fmt::format("{}_{}", info->request, id) : info->name;
    const auto dirs = library_->search_dirs(scene_->options.shader_path, scene_->rib_path);
    auto add = [&](const char* kind, const std::string& name) {
      if (!name.empty()) out.shaders.push_back({kind, name, source_for(name, dirs)});
    };
    add("displacement", info->displacement);
    add("surface", info->surface);
    for (const std::string& light : info->lights) add("light", light);
    add("atmosphere", info->atmosphere);
    return out;
  }

  bool begin_debug(std::uint32_t id, const std::string& source, std::vector<CompileError>& errors,
                   std::string& error) override {
    if (rendering_) {
      error = "the render is still running: pick when it is done";
      return false;
    }
    end_debug();
    const dice::ObjectInfo* info = renderer_ ? renderer_->object(id) : nullptr;
    if (!info) {
      error = fmt::format("unknown object id {}", id);
      return false;
    }
    const auto dirs = library_->search_dirs(scene_->options.shader_path, scene_->rib_path);
    source_path_ = source_for(info->surface, dirs);
    std::shared_ptr<const slander::Program> edited;
    if (!source.empty()) {
      giles::Compiler compiler;
      const std::string name = source_path_.empty() ? info->surface + ".sl" : source_path_;
      const giles::Result result = compiler.compile_buffer(source, name);
      for (const giles::Diagnostic& d : result.diagnostics)
        if (d.severity == giles::Severity::Error) errors.push_back(to_compile_error(d));
      if (!result.ok) return false;
      SlanderSink load_sink;
      edited = slander::load_slc_text(result.slc, name, load_sink);
      if (!edited) {
        error = fmt::format("the recompiled shader does not load:\n{}", fmt::join(load_sink.messages, "\n"));
        return false;
      }
      source_text_ = source;
      slc_text_ = result.slc;
    } else {
      slc_text_.clear();
      source_text_ = source_path_.empty() ? std::string() : read_file(source_path_);
    }
    // The render's own engine (its services: spaces, textures, rays) and its grids.
    shading_ = renderer_->make_shading_engine(&vm_sink_);
    auto grids = renderer_->shade_object_grids(id, dice::Stage::Displacement, nullptr, kMaxGrids, shading_.get());
    const bool surface_found = !grids.empty() && grids.front()->group().surface;
    if (grids.empty() || !surface_found) {
      error = fmt::format("object {} has no visible grids (or no surface shader)", out_name(*info));
      return false;
    }
    const slander::ShaderInstance* base = grids.front()->group().surface;
    if (edited) {
      edited_instance_ = std::make_unique<slander::ShaderInstance>(edited);
      edited_instance_->params = base->params;
      edited_instance_->shader_to_current = base->shader_to_current;
    }
    surface_program_ = edited_instance_ ? edited_instance_->program.get() : base->program.get();
    for (auto& gs : grids) {
      DebugGridState state;
      state.shading = std::move(gs);
      grids_.push_back(std::move(state));
    }
    for (DebugGridState& g : grids_) start_stage(g);
    program_ = surface_program_;
    shader_name_ = program_->name();
    installed_.clear();
    return true;
  }

  std::string shader_name() override { return shader_name_; }
  std::string source_path() override { return source_path_; }
  std::string source_text() override { return source_text_; }
  int grid_count() override { return int(grids_.size()); }

  StopReason step(Step kind, int target_line, const std::vector<Breakpoint>& breakpoints,
                  std::string& error) override {
    if (grids_.empty()) {
      error = "no shader running";
      return StopReason::Error;
    }
    if (!install_breakpoints(breakpoints, error)) return StopReason::Error;
    fault_.reset();
    const std::string file = main_file();
    const bool single_step = kind == Step::Instruction || kind == Step::Line || kind == Step::Over || kind == Step::Out;
    bool any_breakpoint = false;
    for (DebugGridState& g : grids_) {
      if (g.done()) continue;
      slander::StopReason r = slander::StopReason::Finished;
      for (;;) {
        slander::Execution& x = *g.exec;
        switch (kind) {
          case Step::Instruction: r = x.step_instruction(); break;
          case Step::Line: r = x.step_line(); break;
          case Step::Over: r = x.step_over(); break;
          case Step::Out: r = x.step_out(); break;
          case Step::Continue: r = x.run(); break;
          case Step::RunToLine: r = x.run_to_line(file, target_line); break;
          case Step::Fault: r = x.run_to_fault(); break;
        }
        if (r != slander::StopReason::Finished) break;
        // The stage ran to its end: the grid moves on to its next stage as the render does; a
        // single step stops at the next stage's first instruction.
        finish_stage(g);
        if (g.done()) break;
        if (single_step) {
          r = slander::StopReason::Step;
          break;
        }
      }
      slander::Execution& x = *g.exec;
      if (r == slander::StopReason::Error) {
        std::string text;
        for (const auto& d : x.errors()) text += slander::format_diagnostic(d);
        while (!text.empty() && text.back() == '\n') text.pop_back();
        error = text.empty() ? "the shader stopped with a runtime error" : text;
        return StopReason::Error;
      }
      any_breakpoint |= r == slander::StopReason::Breakpoint;
      if (r == slander::StopReason::Fault && !x.faults().empty() && !fault_) fault_ = to_fault(g, x.faults().back());
    }
    // Grids that reach the end early (a branch none of their points take) wait there, out of
    // the stop: the session stands where the first unfinished grid stands.
    if (fault_) {
      // The overlay marks the points of every grid that stopped at the same instruction.
      for (const DebugGridState& g : grids_) {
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

  SourceLocation location() override {
    const slander::Execution* x = current();
    if (!x) return {};
    const slander::CodeLocation loc = x->location();
    const auto& files = x->current_program().files();
    return {loc.file >= 0 && loc.file < int(files.size()) ? files[loc.file] : std::string(), loc.line};
  }

  // "function  file:line" per frame, innermost first (frames() also says which shader).
  std::vector<std::string> call_stack() override {
    std::vector<std::string> out;
    for (const FrameInfo& f : frames())
      out.push_back(fmt::format("{}  {}:{}", f.function, f.file.empty() ? std::string("?") : fs::path(f.file).filename().string(), f.line));
    return out;
  }

  std::optional<FaultInfo> fault() override { return fault_; }

  PixelSampling pixel_sampling() override {
    if (!scene_) return {};
    return {float(scene_->options.hider.xsamples), float(scene_->options.hider.ysamples)};
  }

  // Every grid to its first write of `var` outside [lo, hi] (range_watch.h).
  StopReason run_to_range(const std::string& var, float lo, float hi, const std::vector<Breakpoint>& breakpoints,
                          std::string& error) override {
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
    const std::string symbol = resolve_symbol(ref->symbol);
    bool any_breakpoint = false;
    for (DebugGridState& g : grids_) {
      // The grid's stages in turn, as step() runs them: the check watches the stages whose shader
      // has the variable; the others run to their end (or a breakpoint).
      bool checked = false;
      while (!g.done()) {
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
                                           int(&g - grids_.data()));
        if (run.error) {
          error = run.message;
          return StopReason::Error;
        }
        any_breakpoint |= run.breakpoint;
        if (run.hit) {
          if (!fault_) fault_ = std::move(run.hit);
          else if (run.hit->pc == fault_->pc)
            fault_->raster.insert(fault_->raster.end(), run.hit->raster.begin(), run.hit->raster.end());
          break;
        }
        if (!x.finished()) break;  // stopped at a breakpoint
      }
      if (!checked && !g.done() && !any_breakpoint && !fault_) {
        error = fmt::format("no variable '{}' in the object's shaders", var);
        return StopReason::Error;
      }
    }
    if (fault_) return StopReason::Range;
    if (all_finished()) return StopReason::Finished;
    return any_breakpoint ? StopReason::Breakpoint : StopReason::Step;
  }

  std::vector<UninitInfo> uninitialised_reads() override {
    std::vector<UninitInfo> out;
    for (const DebugGridState& g : grids_)
      for (const slander::UninitRead& u : g.exec->uninitialised_reads()) {
        const SourceLocation loc = source_location(g.exec->program(), u.location);
        const std::string name = source_name(u.symbol);
        auto it = std::find_if(out.begin(), out.end(), [&](const UninitInfo& o) {
          return o.line == loc.line && o.variable == name && o.file == loc.file;
        });
        if (it == out.end()) out.push_back({loc.file, loc.line, name, u.points});
        else it->points += u.points;
      }
    std::sort(out.begin(), out.end(), [](const UninitInfo& a, const UninitInfo& b) {
      return std::tie(a.line, a.variable) < std::tie(b.line, b.variable);
    });
    return out;
  }

  std::vector<FrameInfo> frames() override {
    std::vector<FrameInfo> out;
    const DebugGridState* g = current_grid();
    if (!g) return out;
    for (const slander::StackFrame& f : g->exec->call_stack()) {
      const slander::Program& prog = f.program ? *f.program : g->exec->program();
      const SourceLocation loc = source_location(prog, f.location);
      out.push_back({f.function.empty() ? prog.name() : f.function, loc.file, loc.line, shader_label(*g, f)});
    }
    return out;
  }

  std::vector<VariableInfo> variables() override { return variables_in_frame(0); }

  std::vector<VariableInfo> variables_in_frame(int frame) override {
    std::vector<VariableInfo> out;
    const slander::Execution* x = current();
    const slander::Program* prog = frame_program(frame);
    if (!prog || !x) return out;
    for (const slander::ScopeVariable& v : x->visible_variables(frame)) {
      const int k = prog->find_symbol(v.symbol);
      if (k < 0) continue;
      const slander::Symbol& s = prog->symbols()[k];
      if (s.type.base == slander::BaseType::String || s.type.base == slander::BaseType::Void) continue;
      if (s.type.base == slander::BaseType::Matrix) continue;
      const char* scope = v.kind == slander::SymKind::Param    ? "param"
                          : v.kind == slander::SymKind::Global ? "global"
                                                               : "local";
      out.push_back({v.name, slander::type_name(s.type), s.varying, scope, v.symbol});
    }
    // The texture lookups' footprints (slander's lookup_names: "texture@12.swidth").
    if (frame == 0)
      for (const std::string& name : x->lookup_names()) out.push_back({name, "float", true, "lookup", name});
    return out;
  }

  bool read(const std::string& name, std::vector<GridValues>& out, std::string& error) override {
    return read_in_frame(name, out, error, 0);
  }

  // Every grid's values of a variable of the shader the session stands in (frame `frame`);
  // grids standing in another shader (ahead or behind, or culled after displacement) give
  // their points as inactive zeros.
  bool read_in_frame(const std::string& name, std::vector<GridValues>& out, std::string& error, int frame) override {
    out.clear();
    if (is_lookup_name(name)) return read_lookup(name, out, error);
    const auto ref = parse_symbol_ref(name);
    if (!ref) {
      error = fmt::format("cannot inspect '{}': give a variable, name[i] or name.x", name);
      return false;
    }
    const slander::Program* prog = frame_program(frame);
    const std::string symbol = resolve_symbol(ref->symbol, frame);
    bool found = false;
    for (DebugGridState& g : grids_) {
      std::optional<slander::SymbolValues> values;
      if (frame_program_of(g, frame) == prog) values = g.exec->values(symbol, frame);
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
      error = fmt::format("no variable '{}' in shader {}", ref->symbol, prog ? prog->name() : shader_name_);
      return false;
    }
    return true;
  }

  // A watch: any SL expression, compiled by giles against the symbols of the shader the session
  // stands in with the names in scope at this stop, run by slander over each grid's current mask.
  bool evaluate(const std::string& expression, std::vector<GridValues>& out, std::string& error) override {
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
      if (v.kind == slander::SymKind::Local && v.name != v.symbol) names.emplace_back(v.name, v.symbol);
    std::string key = prog->name() + "\n" + expression;
    for (const auto& [n, sym] : names) key += "\n" + n + "=" + sym;
    auto it = watch_cache_.find(key);
    if (it == watch_cache_.end()) {
      CompiledWatch compiled;
      const std::string* slc = slc_for(*prog, error);
      if (!slc) return false;
      const giles::ExpressionResult r = giles::Compiler().compile_watch(*slc, expression, names);
      if (!r.ok) {
        compiled.error = r.diagnostics_text();
        while (!compiled.error.empty() && compiled.error.back() == '\n') compiled.error.pop_back();
      } else {
        SlanderSink load_sink;
        compiled.program = slander::load_slc_text(r.slc, "<watch>", load_sink);
        compiled.result = r.result;
        if (!compiled.program) compiled.error = fmt::format("{}", fmt::join(load_sink.messages, "\n"));
      }
      it = watch_cache_.emplace(key, std::move(compiled)).first;
    }
    const CompiledWatch& w = it->second;
    if (!w.program) {
      error = w.error;
      return false;
    }
    const SymbolRef whole{};
    for (DebugGridState& g : grids_) {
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

 private:
  static constexpr std::size_t kMaxGrids = 4096;

  // "texture@12.s": a lookup's footprint field (no SL symbol has a digit after its '@').
  static bool is_lookup_name(const std::string& name) {
    const std::size_t at = name.find('@');
    return at != std::string::npos && at + 1 < name.size() && std::isdigit(static_cast<unsigned char>(name[at + 1]));
  }

  // A lookup's field over every grid; a point is active where the call ran (its last run).
  bool read_lookup(const std::string& name, std::vector<GridValues>& out, std::string& error) {
    bool any = false;
    for (DebugGridState& g : grids_) {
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
      error = fmt::format("no lookup '{}' has run in shader {} (lookups are CALL@LINE.s, .t, .swidth, .twidth, .mip)",
                          name, shader_name_);
      return false;
    }
    return true;
  }

  static SourceLocation source_location(const slander::Program& prog, const slander::CodeLocation& loc) {
    const auto& files = prog.files();
    return {loc.file >= 0 && loc.file < int(files.size()) ? files[loc.file] : std::string(), loc.line};
  }

  // Runs the stage the grid's shading stands at under a new Execution (the edited surface, if
  // any, in place of the surface), with the session's breakpoints and fault tracking.
  void start_stage(DebugGridState& g) {
    g.stage = g.shading->stage();
    const slander::ShaderInstance* inst = g.shading->shader();
    if (g.stage == dice::Stage::Surface && edited_instance_) inst = edited_instance_.get();
    g.exec.reset();
    g.exec = std::make_unique<slander::Execution>(*shading_, g.shading->shading(), *inst, &g.shading->group());
    g.exec->set_instruction_budget(kInstructionBudget);
    g.exec->set_fault_tracking(true);
    g.exec->reset();  // tracking starts from the first instruction
    apply_breakpoints(*g.exec);
    g.shading->raster_positions(g.raster);
  }

  // The stage's Execution ran to its end: the grid moves on (GridShading::complete does what
  // the render does after that stage), and its next stage, if any, starts.
  void finish_stage(DebugGridState& g) {
    g.shading->complete(true, false);
    g.shading->raster_positions(g.raster);
    if (!g.done()) start_stage(g);
  }

  const DebugGridState* current_grid() const {
    for (const DebugGridState& g : grids_)
      if (!g.done()) return &g;
    return grids_.empty() ? nullptr : &grids_.front();
  }

  // "plastic surface", "dented displacement", "distantlight light 'key'".
  static std::string shader_label(const DebugGridState& g, const slander::StackFrame& f) {
    const slander::Program& prog = f.program ? *f.program : g.exec->program();
    if (f.light >= 0) {
      const auto& lights = g.shading->lights();
      const std::string handle = std::size_t(f.light) < lights.size() ? lights[std::size_t(f.light)].handle : std::string("?");
      return fmt::format("{} light '{}'", prog.name(), handle);
    }
    return fmt::format("{} {}", prog.name(), dice::stage_name(g.stage));
  }

  // The program frame `frame` of a grid's call stack runs in (null: no such frame).
  static const slander::Program* frame_program_of(const DebugGridState& g, int frame) {
    if (!g.exec) return nullptr;
    const auto stack = g.exec->call_stack();
    if (frame < 0 || frame >= int(stack.size())) return nullptr;
    return stack[std::size_t(frame)].program;
  }
  const slander::Program* frame_program(int frame) const {
    const DebugGridState* g = current_grid();
    return g ? frame_program_of(*g, frame) : nullptr;
  }

  // A grid with no point at this stop: its size, zeros, nothing active.
  static void inactive_grid(const DebugGridState& g, GridValues& grid) {
    grid.nu = g.shading->shading().nu();
    grid.nv = g.shading->shading().nv();
    grid.channels = 1;
    grid.data.assign(std::size_t(grid.npoints()), 0.0f);
    grid.active.assign(std::size_t(grid.npoints()), 0);
    grid.raster = g.raster;
  }

  // "x@half.2" -> "x" (the name as written); temporaries stay as they are.
  static std::string source_name(const std::string& symbol) {
    if (symbol.empty() || symbol[0] == '$') return symbol;
    return symbol.substr(0, symbol.find_first_of("@."));
  }

  FaultInfo to_fault(const DebugGridState& g, const slander::FaultReport& r) const {
    FaultInfo f;
    f.grid = int(&g - grids_.data());
    const SourceLocation loc = source_location(g.exec->program(), r.location);
    f.file = loc.file;
    f.line = loc.line;
    f.pc = r.pc;
    f.instruction = r.instruction;
    f.variable = source_name(r.symbol);
    f.nan = r.nan;
    f.points = r.points;
    for (int p : r.points)
      if (std::size_t(p) * 2 + 1 < g.raster.size()) f.raster.insert(f.raster.end(), {g.raster[p * 2], g.raster[p * 2 + 1]});
    f.zeroed = r.zeroed;
    for (const auto& op : r.operands) f.operands.push_back({source_name(op.name), "", op.value});
    return f;
  }

  struct CompiledWatch {
    std::shared_ptr<const slander::Program> program;
    std::string result;
    std::string error;
  };

  // One grid's values of a symbol (element/component chosen by `ref`) as GridValues, with the
  // grid's running mask and raster positions.
  bool to_grid(const slander::SymbolValues& values, const SymbolRef& ref, const DebugGridState& g, GridValues& grid,
               std::string& error, int frame) const {
    const int ncomp = values.type.ncomp();
    const std::string& what = ref.symbol.empty() ? values.name : ref.symbol;
    if (values.type.base == slander::BaseType::String || (ncomp != 1 && ncomp != 3)) {
      error = fmt::format("'{}' is a {}: only floats and triples can be shown", what, slander::type_name(values.type));
      return false;
    }
    int element = 0, component = ref.component;
    if (ref.index >= 0) {
      if (values.type.is_array()) element = ref.index;
      else if (ncomp == 3 && component < 0) component = ref.index;
      else {
        error = fmt::format("'{}' is not an array", what);
        return false;
      }
      if (values.type.is_array() && element >= values.type.elements()) {
        error = fmt::format("{}: index {} is past the end ({} elements)", what, element, values.type.elements());
        return false;
      }
    }
    if (component >= 0 && ncomp != 3) {
      error = fmt::format("'{}' has no components", what);
      return false;
    }
    grid.nu = g.shading->shading().nu();
    grid.nv = g.shading->shading().nv();
    grid.channels = component >= 0 ? 1 : ncomp;
    const int n = grid.npoints();
    grid.data.resize(std::size_t(n) * grid.channels);
    for (int i = 0; i < n; ++i) {
      const int p = values.npoints == 1 ? 0 : i;
      if (component >= 0) grid.data[i] = values.at(p, component, element);
      else
        for (int c = 0; c < ncomp; ++c) grid.data[std::size_t(i) * ncomp + c] = values.at(p, c, element);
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

  // A shader's .slc text (for compiling conditions and watches), compiled lazily from its
  // source: the surface's (or its edited text), or another shader of the object's (a light,
  // the displacement) from the .sl its code names.
  const std::string* slc_for(const slander::Program& prog, std::string& error) {
    if (&prog == surface_program_ || &prog == program_) {
      if (slc_text_.empty() && !source_path_.empty()) {
        const giles::Result r = giles::Compiler().compile(source_path_);
        if (r.ok) slc_text_ = r.slc;
      }
      if (!slc_text_.empty()) return &slc_text_;
    } else {
      auto it = other_slc_.find(&prog);
      if (it == other_slc_.end()) {
        std::string slc;
        std::error_code ec;
        for (const std::string& file : prog.files())
          if (fs::path(file).extension() == ".sl" && fs::exists(file, ec)) {
            const giles::Result r = giles::Compiler().compile(file);
            if (r.ok) slc = r.slc;
            break;
          }
        it = other_slc_.emplace(&prog, std::move(slc)).first;
      }
      if (!it->second.empty()) return &it->second;
    }
    error = fmt::format("the compiled form of shader {} is not available", prog.name());
    return nullptr;
  }

  static std::string out_name(const dice::ObjectInfo& info) {
    return info.name.empty() ? fmt::format("{}_{}", info.request, info.id) : info.name;
  }

  static std::string preview_rib(const giles::Result& shader) {
    return fmt::format(
        "Format 480 360 1\n"
        "PixelSamples 3 3\n"
        "Projection \"perspective\" \"fov\" 28\n"
        "Translate 0 0 5\n"
        "WorldBegin\n"
        "  LightSource \"ambientlight\" 1 \"intensity\" 0.15\n"
        "  LightSource \"distantlight\" 2 \"intensity\" 1 \"from\" [-2 2 -3] \"to\" [0 0 0]\n"
        "  AttributeBegin\n"
        "    Attribute \"identifier\" \"name\" \"preview\"\n"
        "    Color [0.8 0.8 0.8]\n"
        "    Surface \"{}\"\n"
        "    Rotate -90 1 0 0\n"
        "    Sphere 1 -1 1 360\n"
        "  AttributeEnd\n"
        "WorldEnd\n",
        shader.shader_name);
  }

  // The .sl of a shader: beside its .slc, else the file its compiled code says it came from.
  std::string source_for(const std::string& name, const std::vector<std::string>& dirs) const {
    if (name.empty()) return {};
    const std::string found = library_->find(name, dirs);
    if (found.empty()) return {};
    fs::path p(found);
    if (p.extension() == ".sl") return found;
    std::error_code ec;
    p.replace_extension(".sl");
    if (fs::exists(p, ec)) return p.string();
    if (auto program = library_->load(name, dirs, ribparse::SourceLoc{}))
      for (const std::string& file : program->files())
        if (fs::path(file).extension() == ".sl" && fs::exists(file, ec)) return file;
    return {};
  }

  void copy_bucket(const dice::Framebuffer& f, const dice::PixelRect& b) {
    std::lock_guard lock(frame_mutex_);
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) {
        if (!f.contains(x, y) || x < 0 || y < 0 || x >= frame_.width || y >= frame_.height) continue;
        const std::size_t i = std::size_t(y) * frame_.width + x;
        std::copy_n(f.rgba_at(x, y), 4, &frame_.rgba[i * 4]);
        frame_.ids[i] = f.id_at(x, y);
      }
    ++frame_.version;
  }

  std::string main_file() const {
    if (!program_ || program_->files().empty()) return {};
    return program_->files().front();
  }

  bool install_breakpoints(const std::vector<Breakpoint>& breakpoints, std::string& error) {
    if (breakpoints.size() == installed_.size() &&
        std::equal(breakpoints.begin(), breakpoints.end(), installed_.begin(), [](const Breakpoint& a, const Breakpoint& b) {
          return a.line == b.line && a.condition == b.condition && a.hit_target == b.hit_target && a.file == b.file;
        }))
      return true;
    const std::string file = main_file();
    std::vector<ParsedBreakpoint> parsed;
    for (const Breakpoint& b : breakpoints) {
      std::optional<slander::BreakCondition> condition;
      if (!b.condition.empty()) {
        std::string text = b.condition;
        bool all = false;
        if (text.rfind("all ", 0) == 0) all = true, text = text.substr(4);
        else if (text.rfind("any ", 0) == 0) text = text.substr(4);
        condition = slander::parse_break_condition(text);
        if (!condition) condition = compile_condition(text, error);
        if (!condition) {
          error = fmt::format("breakpoint at line {}: cannot use the condition '{}': {}", b.line, b.condition, error);
          return false;
        }
        condition->all_points = all;
      }
      // A breakpoint without a file is in the surface's source; others in any shader's file.
      parsed.push_back({b.file.empty() ? file : b.file, b.line, b.hit_target, condition});
    }
    breakpoints_ = std::move(parsed);
    for (DebugGridState& g : grids_) apply_breakpoints(*g.exec);
    installed_ = breakpoints;
    return true;
  }

  void apply_breakpoints(slander::Execution& x) const {
    x.clear_breakpoints();
    for (const ParsedBreakpoint& b : breakpoints_) x.add_breakpoint(b.file, b.line, b.hits, b.condition);
  }

  // A name as written in the source: the variable in scope in `frame` (slander's
  // visible_variables, from giles' .var scopes); else (a .slc without scopes) the innermost
  // inlined function's "name@function", then any.
  std::string resolve_symbol(const std::string& name, int frame = 0) const {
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
      if (at == std::string::npos || sym.name.compare(0, at, name) != 0 || at != name.size()) continue;
      const std::string owner = sym.name.substr(at + 1);
      for (const std::string& f : functions)
        if (owner == f || owner.rfind(f, 0) == 0) return sym.name;
      if (fallback.empty()) fallback = sym.name;
    }
    return fallback.empty() ? name : fallback;
  }

  // A full SL expression: compiled by giles against the shader's symbols, loaded by slander.
  std::optional<slander::BreakCondition> compile_condition(const std::string& text, std::string& error) {
    const std::string* slc = program_ ? slc_for(*program_, error) : nullptr;
    if (!slc) return std::nullopt;
    const giles::ExpressionResult r = giles::Compiler().compile_expression(*slc, text);
    if (!r.ok) {
      error = r.diagnostics_text();
      while (!error.empty() && error.back() == '\n') error.pop_back();
      return std::nullopt;
    }
    SlanderSink load_sink;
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

  bool all_finished() const {
    return std::all_of(grids_.begin(), grids_.end(), [](const DebugGridState& g) { return g.done(); });
  }

  const slander::Execution* current() const {
    const DebugGridState* g = current_grid();
    return g ? g->exec.get() : nullptr;
  }

  void end_debug() {
    grids_.clear();  // executions go before the engine and instances they point to
    edited_instance_.reset();
    shading_.reset();
    program_ = surface_program_ = nullptr;
    installed_.clear();
    breakpoints_.clear();
    other_slc_.clear();
    watch_cache_.clear();
    fault_.reset();
  }

  MessageSink sink_;
  RibSink rib_sink_;
  SlanderSink vm_sink_;
  std::unique_ptr<dice::Scene> scene_;
  std::unique_ptr<dice::ShaderLibrary> library_;
  std::unique_ptr<dice::Renderer> renderer_;
  std::thread worker_;
  std::atomic<bool> rendering_{false};
  std::mutex frame_mutex_;
  RenderFrame frame_;

  std::unique_ptr<slander::ShadingEngine> shading_;
  std::unique_ptr<slander::ShaderInstance> edited_instance_;
  std::vector<DebugGridState> grids_;
  const slander::Program* program_ = nullptr;          // the surface's (as debugged)
  const slander::Program* surface_program_ = nullptr;
  struct ParsedBreakpoint {
    std::string file;
    int line = 0;
    int hits = 0;
    std::optional<slander::BreakCondition> condition;
  };
  std::vector<ParsedBreakpoint> breakpoints_;            // as installed in every Execution
  std::map<const slander::Program*, std::string> other_slc_;  // other shaders' .slc, lazily
  std::vector<Breakpoint> installed_;
  std::string shader_name_, source_path_, source_text_;
  std::string slc_text_;  // of the shader being debugged (for compiling conditions); lazily made
  std::map<std::string, CompiledWatch> watch_cache_;
  std::optional<FaultInfo> fault_;  // of the last step  // by expression and names in scope
};

}  // namespace

std::unique_ptr<SessionEngine> make_scene_engine(MessageSink sink) {
  return std::make_unique<SceneEngine>(std::move(sink));
}

}  // namespace buffy::viewer
