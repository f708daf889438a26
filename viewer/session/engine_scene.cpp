// The real SessionEngine (see scene_engine.h):
//
//   open:         RIB --ribparse--> dice::SceneBuilder --> Scene --> dice::Renderer (prepared)
//                 (an .sl document: compiled by giles to learn its name, then a preview RIB
//                 with that surface on a sphere goes the same way)
//   start_render: the RenderWorker's thread renders into a dice::Framebuffer; its bucket
//                 callback copies each finished bucket into the worker's frame (the GUI snapshots)
//   begin_debug:  Renderer::shade_object_grids(id, Stage::Displacement) re-dices the object as
//                 the render did and fills each grid's globals (dice::GridShading, the render's
//                 own shading path); each grid's stages (displacement, surface, atmosphere) then
//                 run one after the other under a slander::Execution, and GridShading::complete
//                 does what the render does between them (P copied back, edges snapped, I,
//                 Sides culling); lights run inside the surface's Execution when it queries them
//   step, read:   GridDebugger (grid_debugger.h) over the grids (StagedDebugger below: a stage
//                 that ends moves its grid on to the next stage); the first unfinished grid's
//                 location is where the session stands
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
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "edited_shader.h"
#include "grid_debugger.h"
#include "render_worker.h"
#include "session_messages.h"
#include "viewer/scene_engine.h"

namespace buffy::viewer {

namespace {

namespace fs = std::filesystem;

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
    trim_newlines(text);
    if (d.severity != ribparse::Severity::Warning) ++errors_;
    if (out_) out_(text);
  }
  int errors() const { return errors_; }

 private:
  MessageSink out_;
  int errors_ = 0;
};

// The debugger over an object's grids, each running its stages (displacement, surface,
// atmosphere) one after the other as the render shades it (dice::GridShading): a stage's
// Execution (the edited surface, if any, in place of the surface) is replaced by the next
// stage's when it ends; lights run inside the surface's Execution when it queries them.
class StagedDebugger : public GridDebugger {
 public:
  ~StagedDebugger() override { end(); }

  void begin(std::vector<std::unique_ptr<dice::GridShading>> grids, slander::ShadingEngine& engine,
             const slander::ShaderInstance* edited_surface, const slander::Program& surface) {
    end();
    engine_ = &engine;
    edited_ = edited_surface;
    std::vector<DebuggedGrid> debugged(grids.size());
    for (std::size_t i = 0; i < grids.size(); ++i) {
      stages_.push_back({std::move(grids[i])});
      make_exec(stages_.back(), debugged[i]);
    }
    start(std::move(debugged), surface, surface.name());
  }

  void end() {
    clear();  // executions go before the grids' shading they run on
    stages_.clear();
    engine_ = nullptr;
    edited_ = nullptr;
  }

 protected:
  bool done(const DebuggedGrid& g) const override { return stage(g).shading->stage() == dice::Stage::Done; }

  // The stage's Execution ran to its end: the grid moves on (GridShading::complete does what
  // the render does after that stage), and its next stage, if any, starts.
  void finish_stage(DebuggedGrid& g) override {
    Staged& s = stage(g);
    s.shading->complete(true, false);
    s.shading->raster_positions(g.raster);
    if (done(g)) return;
    make_exec(s, g);
    prepare(*g.exec);
  }

  // "plastic surface", "dented displacement", "distantlight light 'key'".
  std::string shader_label(const DebuggedGrid& g, const slander::StackFrame& f) const override {
    const Staged& s = stage(g);
    const slander::Program& prog = f.program ? *f.program : g.exec->program();
    if (f.light >= 0) {
      const auto& lights = s.shading->lights();
      const std::string handle = std::size_t(f.light) < lights.size() ? lights[std::size_t(f.light)].handle : std::string("?");
      return fmt::format("{} light '{}'", prog.name(), handle);
    }
    return fmt::format("{} {}", prog.name(), dice::stage_name(s.stage));
  }

  bool reads_grid_globals() const override { return false; }

 private:
  struct Staged {
    std::unique_ptr<dice::GridShading> shading;
    dice::Stage stage = dice::Stage::Done;  // the stage the grid's Execution runs
  };
  Staged& stage(const DebuggedGrid& g) { return stages_[std::size_t(index_of(g))]; }
  const Staged& stage(const DebuggedGrid& g) const { return stages_[std::size_t(index_of(g))]; }

  // A new Execution of the stage the grid's shading stands at (prepared by the caller).
  void make_exec(Staged& s, DebuggedGrid& g) {
    s.stage = s.shading->stage();
    const slander::ShaderInstance* inst = s.shading->shader();
    if (s.stage == dice::Stage::Surface && edited_) inst = edited_;
    g.exec.reset();
    g.exec = std::make_unique<slander::Execution>(*engine_, s.shading->shading(), *inst, &s.shading->group());
    s.shading->raster_positions(g.raster);
  }

  std::vector<Staged> stages_;  // parallel to grids_
  slander::ShadingEngine* engine_ = nullptr;
  const slander::ShaderInstance* edited_ = nullptr;
};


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
        trim_newlines(error);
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
    render_.reset();
    return true;
  }

  void start_render() override {
    if (!renderer_ || render_.running()) return;
    render_.start(scene_->options.hider.xres, scene_->options.hider.yres, 0, [this] {
      dice::Framebuffer fb(scene_->options.hider, {});
      fb.set_bucket_callback([this](const dice::Framebuffer& f, const dice::PixelRect& b) { copy_bucket(f, b); });
      dice::RenderOptions options;
      options.progress = [this](int done, int total) {
        render_.update([&](RenderFrame& frame) {
          frame.buckets_done = done;
          frame.buckets_total = total;
        });
      };
      renderer_->render(fb, options);
    });
  }

  void snapshot(RenderFrame& frame) override { render_.snapshot(frame); }
  void wait_render() override { render_.wait(); }

  std::optional<ObjectInfo> object(std::uint32_t id) override {
    if (!renderer_) return std::nullopt;
    const dice::ObjectInfo* info = renderer_->object(id);
    if (!info) return std::nullopt;
    ObjectInfo out;
    out.id = id;
    out.name = info->name.empty() ? fmt::format("{}_{}", info->request, id) : info->name;
    const auto dirs = library_->search_dirs(scene_->options.shader_path, scene_->rib_path);
    auto add = [&](const char* kind, const std::string& name) {
      if (name.empty()) return;
      const auto program = library_->load(name, dirs, ribparse::SourceLoc{});
      out.shaders.push_back({kind, name, source_for(name, dirs), program ? program->files() : std::vector<std::string>{}});
    };
    add("displacement", info->displacement);
    add("surface", info->surface);
    for (const std::string& light : info->lights) add("light", light);
    add("atmosphere", info->atmosphere);
    return out;
  }

  bool begin_debug(std::uint32_t id, const std::string& source, std::vector<CompileError>& errors,
                   std::string& error) override {
    if (render_.running()) {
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
      const std::string name = source_path_.empty() ? info->surface + ".sl" : source_path_;
      edited = compile_edited(source, name, {}, errors, error);
      if (!edited) return false;
      source_text_ = source;
    } else {
      source_text_ = source_path_.empty() ? std::string() : read_file(source_path_);
    }
    // The render's own engine (its services: spaces, textures, rays) and its grids.
    shading_ = renderer_->make_shading_engine(&vm_sink_);
    auto grids = with_vm_messages(vm_sink_, sink_, [&] {
      return renderer_->shade_object_grids(id, dice::Stage::Displacement, nullptr, kMaxGrids, shading_.get());
    });
    const bool surface_found = !grids.empty() && grids.front()->group().surface;
    if (grids.empty() || !surface_found) {
      error = fmt::format("object {} has no visible grids (or no surface shader)", out_name(*info));
      return false;
    }
    const slander::ShaderInstance* base = grids.front()->group().surface;
    if (edited) edited_instance_ = edited_instance(edited, *base);
    const slander::Program& surface = edited_instance_ ? *edited_instance_->program : *base->program;
    debugger_.begin(std::move(grids), *shading_, edited_instance_.get(), surface);
    shader_name_ = surface.name();
    return true;
  }

  std::string shader_name() override { return shader_name_; }
  std::string source_path() override { return source_path_; }
  std::string source_text() override { return source_text_; }
  int grid_count() override { return int(debugger_.grids().size()); }

  StopReason step(Step kind, int target_line, const std::vector<Breakpoint>& breakpoints,
                  std::string& error) override {
    return with_vm_messages(vm_sink_, sink_, [&] { return debugger_.step(kind, target_line, breakpoints, error); });
  }
  SourceLocation location() override { return debugger_.location(); }
  std::vector<std::string> call_stack() override { return debugger_.call_stack(); }
  std::optional<FaultInfo> fault() override { return debugger_.fault(); }

  PixelSampling pixel_sampling() override {
    if (!scene_) return {};
    return {float(scene_->options.hider.xsamples), float(scene_->options.hider.ysamples)};
  }

  StopReason run_to_range(const std::string& var, float lo, float hi, const std::vector<Breakpoint>& breakpoints,
                          std::string& error) override {
    return with_vm_messages(vm_sink_, sink_,
                            [&] { return debugger_.run_to_range(var, lo, hi, breakpoints, error); });
  }
  std::vector<UninitInfo> uninitialised_reads() override { return debugger_.uninitialised_reads(); }
  std::vector<FrameInfo> frames() override { return debugger_.frames(); }
  std::vector<VariableInfo> variables() override { return debugger_.variables_in_frame(0); }
  std::vector<VariableInfo> variables_in_frame(int frame) override { return debugger_.variables_in_frame(frame); }
  bool read(const std::string& name, std::vector<GridValues>& out, std::string& error) override {
    return debugger_.read_in_frame(name, out, error, 0);
  }
  bool read_in_frame(const std::string& name, std::vector<GridValues>& out, std::string& error, int frame) override {
    return debugger_.read_in_frame(name, out, error, frame);
  }
  bool evaluate(const std::string& expression, std::vector<GridValues>& out, std::string& error) override {
    return debugger_.evaluate(expression, out, error);
  }

 private:
  static constexpr std::size_t kMaxGrids = 4096;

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
    render_.update([&](RenderFrame& frame) {
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x) {
          if (!f.contains(x, y) || x < 0 || y < 0 || x >= frame.width || y >= frame.height) continue;
          const std::size_t i = std::size_t(y) * frame.width + x;
          std::copy_n(f.rgba_at(x, y), 4, &frame.rgba[i * 4]);
          frame.ids[i] = f.id_at(x, y);
        }
      ++frame.version;
    });
  }

  void end_debug() {
    debugger_.end();  // executions go before the engine and instances they point to
    edited_instance_.reset();
    shading_.reset();
  }

  MessageSink sink_;
  RibSink rib_sink_;
  MessageCollector vm_sink_;
  std::unique_ptr<dice::Scene> scene_;
  std::unique_ptr<dice::ShaderLibrary> library_;
  std::unique_ptr<dice::Renderer> renderer_;
  RenderWorker render_;  // after the scene and renderer its render uses

  std::unique_ptr<slander::ShadingEngine> shading_;
  std::unique_ptr<slander::ShaderInstance> edited_instance_;
  StagedDebugger debugger_;  // after the engine and instance its executions use
  std::string shader_name_, source_path_, source_text_;
};


}  // namespace

std::unique_ptr<SessionEngine> make_scene_engine(MessageSink sink) {
  return std::make_unique<SceneEngine>(std::move(sink));
}

}  // namespace buffy::viewer
