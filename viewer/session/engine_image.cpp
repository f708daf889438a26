// The image SessionEngine (image_engine.h):
//
//   open:         imgshade::load_shader (.sl via giles, or .slc) → ShaderInstance + params →
//                 imgshade::ImageJob::prepare (inputs bound as textures, resolution, tiles)
//   start_render: the RenderWorker's thread runs ImageJob::shade; each finished tile's Ci and
//                 alpha are copied into its frame (every pixel belongs to object 1)
//   begin_debug:  every tile's grid as imgshade makes it (ImageJob::make_grid), each with a
//                 slander::Execution of the shader (or of a program recompiled from edited
//                 source), on one ShadingEngine over the job's services (spaces, textures)
//   the rest:     GridDebugger (grid_debugger.h)
#include <buffy/read_file.h>
#include <giles/compiler.h>
#include <imgshade/image_shade.h>
#include <slander/debug.h>
#include <slander/program.h>
#include <slander/shading_engine.h>
#include <slander/shared_textures.h>

#include <fmt/format.h>
#include <algorithm>
#include <filesystem>

#include "edited_shader.h"
#include "grid_debugger.h"
#include "render_worker.h"
#include "session_messages.h"
#include "viewer/image_engine.h"

namespace buffy::viewer {

namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kImageId = 1;

class ImageEngine : public SessionEngine {
 public:
  ImageEngine(ImageDebugOptions options, MessageSink sink)
      : options_(std::move(options)), sink_(std::move(sink)) {}
  ~ImageEngine() override {
    wait_render();
    end_debug();
  }

  bool open(const std::string& path, std::string& error) override {
    wait_render();
    end_debug();
    job_.reset();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      error = fmt::format("{}: error: no such file", path);
      return false;
    }
    MessageCollector load_sink;
    program_ = imgshade::load_shader(path, options_.include_paths, load_sink);
    if (!program_) {
      error = load_sink.take();
      return false;
    }
    instance_ = std::make_shared<slander::ShaderInstance>(program_);
    for (const auto& [name, value] : options_.params) {
      std::string why;
      if (!imgshade::set_param_text(*instance_, name, value, &why)) {
        error = fmt::format("{}: error: --param {}: {}", path, name, why);
        return false;
      }
    }
    imgshade::Options opt;
    opt.inputs = imgshade::parse_inputs(options_.inputs);
    opt.xres = options_.xres;
    opt.yres = options_.yres;
    opt.tile = options_.tile;
    job_ = std::make_unique<imgshade::ImageJob>(instance_, opt, job_sink_);
    if (!job_->prepare()) {
      error = job_sink_.take();
      job_.reset();
      return false;
    }
    if (job_->tile_count() > kMaxImageDebugTiles) {
      error = fmt::format(
          "{}: error: the image has {} tiles of {} pixels; the debugger takes at most {} "
          "(give a larger --tile or a smaller --res)",
          path, job_->tile_count(), options_.tile, kMaxImageDebugTiles);
      job_.reset();
      return false;
    }
    // The source the debugger shows: the .sl itself, else the .sl the compiled code names.
    source_path_.clear();
    if (fs::path(path).extension() == ".sl") {
      source_path_ = path;
    } else {
      for (const std::string& file : program_->files())
        if (fs::path(file).extension() == ".sl" && fs::is_regular_file(file, ec)) {
          source_path_ = file;
          break;
        }
    }
    document_ = path;
    render_.reset();
    return true;
  }

  void start_render() override {
    if (!job_ || render_.running()) return;
    render_.start(job_->xres(), job_->yres(), job_->tile_count(), [this] {
      const bool ok = job_->shade({}, [this](int tile) { copy_tile(tile); });
      const std::string messages = job_sink_.take();
      if (!messages.empty() && sink_) sink_(messages);
      if (!ok && sink_)
        sink_(fmt::format("{}: error: some tiles failed to shade (see above)", document_));
    });
  }

  void snapshot(RenderFrame& frame) override { render_.snapshot(frame); }
  void wait_render() override { render_.wait(); }

  std::optional<ObjectInfo> object(std::uint32_t id) override {
    if (!job_ || id != kImageId) return std::nullopt;
    ObjectInfo out;
    out.id = id;
    out.name = "image";
    const char* kind = program_->type() == slander::ShaderType::Imager ? "imager" : "surface";
    out.shaders.push_back({kind, program_->name(), source_path_, program_->files()});
    return out;
  }

  bool begin_debug(std::uint32_t id, const std::string& source, std::vector<CompileError>& errors,
                   std::string& error) override {
    if (render_.running()) {
      error = "the image is still being shaded: pick when it is done";
      return false;
    }
    end_debug();
    if (!job_ || id != kImageId) {
      error = fmt::format("unknown object id {}", id);
      return false;
    }
    const slander::ShaderInstance* shader = instance_.get();
    if (!source.empty()) {
      const std::string name = source_path_.empty() ? program_->name() + ".sl" : source_path_;
      auto edited = compile_edited(source, name, options_.include_paths, errors, error);
      if (!edited) return false;
      if (edited->type() != program_->type()) {
        error = fmt::format("the edited shader is a {} shader; the image runs a {} shader",
                            slander::shader_type_name(edited->type()),
                            slander::shader_type_name(program_->type()));
        return false;
      }
      edited_instance_ = edited_instance(edited, *instance_);
      shader = edited_instance_.get();
      source_text_ = source;
    } else {
      source_text_.clear();
      if (!source_path_.empty()) buffy::read_file(source_path_, &source_text_);
    }
    shading_ = std::make_unique<slander::ShadingEngine>(&job_->services(), &vm_sink_);
    const bool imager = program_->type() == slander::ShaderType::Imager;
    std::vector<DebuggedGrid> grids(std::size_t(job_->tile_count()));
    for (int t = 0; t < job_->tile_count(); ++t) {
      DebuggedGrid& g = grids[std::size_t(t)];
      g.grid = job_->make_grid(t);
      const int n = g.grid->npoints();
      g.raster.resize(std::size_t(n) * 2);
      for (int i = 0; i < n; ++i) {
        g.raster[std::size_t(i) * 2] = g.grid->comp(slander::Global::P, 0)[i];
        g.raster[std::size_t(i) * 2 + 1] = g.grid->comp(slander::Global::P, 1)[i];
      }
      if (!imager) g.group.surface = shader;
      // The grids' addresses (and their groups') stay put: `grids` is moved as a whole below.
      g.exec = std::make_unique<slander::Execution>(*shading_, *g.grid, *shader,
                                                    imager ? nullptr : &g.group);
    }
    debugger_.start(std::move(grids), *shader->program, program_->name());
    shader_name_ = program_->name();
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
  std::vector<FrameInfo> frames() override { return debugger_.frames(); }
  std::vector<VariableInfo> variables() override { return debugger_.variables_in_frame(0); }
  std::vector<VariableInfo> variables_in_frame(int frame) override {
    return debugger_.variables_in_frame(frame);
  }
  bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error) override {
    return debugger_.read_in_frame(name, grids, error, 0);
  }
  bool read_in_frame(const std::string& name, std::vector<GridValues>& grids, std::string& error,
                     int frame) override {
    return debugger_.read_in_frame(name, grids, error, frame);
  }
  std::optional<FaultInfo> fault() override { return debugger_.fault(); }
  std::vector<UninitInfo> uninitialised_reads() override { return debugger_.uninitialised_reads(); }
  bool evaluate(const std::string& expression, std::vector<GridValues>& grids,
                std::string& error) override {
    return debugger_.evaluate(expression, grids, error);
  }

 private:
  // A finished tile's pixels (its thread wrote them before tile_done) into the frame.
  void copy_tile(int tile) {
    int x0, y0, w, h;
    job_->tile_rect(tile, x0, y0, w, h);
    const std::vector<float>& px = job_->pixels();
    const std::size_t nch = job_->channels().size();
    render_.update([&](RenderFrame& frame) {
      for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
          const std::size_t i = std::size_t(y) * frame.width + x;
          std::copy_n(&px[i * nch], 4, &frame.rgba[i * 4]);
          frame.ids[i] = kImageId;
        }
      ++frame.buckets_done;
      ++frame.version;
    });
  }

  void end_debug() {
    debugger_.clear();  // executions go before the engine and instances they point to
    edited_instance_.reset();
    shading_.reset();
  }

  ImageDebugOptions options_;
  MessageSink sink_;
  MessageCollector job_sink_;
  MessageCollector vm_sink_;
  std::string document_;
  std::shared_ptr<const slander::Program> program_;
  std::shared_ptr<slander::ShaderInstance> instance_;
  std::unique_ptr<imgshade::ImageJob> job_;
  RenderWorker render_;  // after the job its render runs

  std::unique_ptr<slander::ShadingEngine> shading_;
  std::unique_ptr<slander::ShaderInstance> edited_instance_;
  GridDebugger debugger_;
  std::string shader_name_, source_path_, source_text_;
};

}  // namespace

std::unique_ptr<SessionEngine> make_image_engine(ImageDebugOptions options, MessageSink sink) {
  return std::make_unique<ImageEngine>(std::move(options), std::move(sink));
}

}  // namespace buffy::viewer
