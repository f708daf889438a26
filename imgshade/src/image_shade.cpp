// imgshade: tiles of pixels as shading grids (imgshade/image_shade.h).
// Flow: prepare (read inputs → RGBA float, bind them as texture names, size, check AOVs)
//       → shade (TBB over tiles: make_grid → run_surface / run_imager → copy Ci, Oi, AOVs)
//       → write (OpenImageIO).
#include "imgshade/image_shade.h"

#include "dice/output/image_file.h"
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "giles/compiler.h"
#include "slander/pixel_space.h"
#include "slander/shared_textures.h"

namespace imgshade {

using slander::Global;

namespace {

void report(slander::DiagnosticSink& sink, const std::string& file, const std::string& message,
            slander::Severity sev = slander::Severity::Error) {
  slander::Diagnostic d;
  d.loc.file = file;
  d.severity = sev;
  d.message = message;
  sink.report(d);
}

// Serialises the worker threads' diagnostics into the caller's sink.
class LockedSink : public slander::DiagnosticSink {
 public:
  explicit LockedSink(slander::DiagnosticSink& to) : to_(to) {}
  void report(const slander::Diagnostic& d) override {
    std::lock_guard<std::mutex> lock(mutex_);
    to_.report(d);
  }

 private:
  slander::DiagnosticSink& to_;
  std::mutex mutex_;
};

// Spaces and texture maps for image shaders: every camera-like space is raster space.
class ImageServices : public slander::RendererServices {
 public:
  explicit ImageServices(slander::DiagnosticSink*) {}
  bool space_to_current(std::string_view space, Imath::M44f& m) override {
    if (space == "current" || space == "raster" || space == "world" || space == "camera" ||
        space == "screen") {
      m = Imath::M44f();
      return true;
    }
    if (space == "NDC") {
      m = Imath::M44f();
      m.setScale(Imath::V3f(float(xres), float(yres), 1.0f));
      return true;
    }
    return false;
  }
  bool option(std::string_view name, slander::ParamValue& out) override {
    if (name == "Format") {
      out.name = "Format";
      out.type = {slander::BaseType::Float, 3};
      out.floats = {float(xres), float(yres), 1.0f};
      return true;
    }
    return false;
  }
  void print(std::string_view text) override {
    if (!print_fn) return;
    std::lock_guard<std::mutex> lock(print_mutex);
    print_fn(text);
  }
  slander::Textures* textures() override { return &slander::shared_textures(); }
  int xres = 0, yres = 0;
  std::function<void(std::string_view)> print_fn;
  std::mutex print_mutex;
};

struct Aov {
  std::string name;
  int ncomp = 1;
};

}  // namespace

std::shared_ptr<const slander::Program> load_shader(const std::string& path,
                                                    const std::vector<std::string>& include_paths,
                                                    slander::DiagnosticSink& sink) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    report(sink, path, "cannot read the shader");
    return nullptr;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  if (path.size() > 3 && path.compare(path.size() - 3, 3, ".sl") == 0) {
    giles::Options gopt;
    gopt.include_paths = include_paths;
    giles::Result r = giles::Compiler(gopt).compile(path);
    for (const auto& d : r.diagnostics) sink.report(d);  // one Diagnostic type (common/)
    if (!r.ok) return nullptr;
    if (r.no_shader) {
      report(sink, path, "the file defines no shader");
      return nullptr;
    }
    text = r.slc;
  }
  return slander::load_slc_text(text, path, sink);
}

std::vector<Input> parse_inputs(const std::vector<std::string>& texts) {
  std::vector<Input> out;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string& in = texts[i];
    const auto eq = in.find('=');
    if (eq != std::string::npos && eq > 0) out.push_back({in.substr(0, eq), in.substr(eq + 1)});
    else out.push_back({"in" + std::to_string(i), in});
  }
  return out;
}

bool parse_resolution(const std::string& text, int& xres, int& yres) {
  char x = 0, extra = 0;
  int w = 0, h = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) return false;
  if (w < 1 || h < 1 || w > 65536 || h > 65536) return false;
  xres = w;
  yres = h;
  return true;
}

bool set_param_text(slander::ShaderInstance& inst, const std::string& name, const std::string& value,
                    std::string* error) {
  const slander::Program& prog = *inst.program;
  int s = prog.find_symbol(name);
  if (s < 0 || prog.symbols()[s].kind != slander::SymKind::Param) {
    if (error) *error = "shader '" + prog.name() + "' has no parameter '" + name + "'";
    return false;
  }
  const slander::Symbol& sy = prog.symbols()[s];
  slander::ParamValue pv;
  pv.name = name;
  pv.type = sy.type;
  if (sy.type.base == slander::BaseType::String) {
    pv.strings.assign(sy.type.elements(), value);
    inst.set_param(std::move(pv));
    return true;
  }
  std::string t = value;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  std::string w;
  bool ok = true;
  while (in >> w) {
    char* end = nullptr;
    float f = std::strtof(w.c_str(), &end);
    if (end != w.c_str() + w.size()) ok = false;
    pv.floats.push_back(f);
  }
  std::size_t want = std::size_t(sy.type.ncomp()) * std::size_t(sy.type.elements());
  if (ok && pv.floats.size() == 1 && want > 1) pv.floats.assign(want, pv.floats[0]);
  if (!ok || pv.floats.size() != want) {
    if (error) *error = "parameter '" + name + "' (" + slander::type_name(sy.type) + ") wants " +
                        std::to_string(want) + " number(s), got '" + value + "'";
    return false;
  }
  inst.set_param(std::move(pv));
  return true;
}

struct ImageJob::Impl {
  std::shared_ptr<const slander::ShaderInstance> shader;
  Options opt;
  slander::DiagnosticSink& user_sink;
  LockedSink sink;
  ImageServices services;
  bool imager = false;
  // The first input as RGBA float (premultiplied as stored), for Cs/Os or Ci/Oi.
  int in_w = 0, in_h = 0;
  std::vector<float> in_rgba;
  std::vector<Aov> aovs;
  std::vector<std::string> channels;
  std::vector<float> pixels;
  int tiles_x = 0, tiles_y = 0;

  Impl(std::shared_ptr<const slander::ShaderInstance> s, Options o, slander::DiagnosticSink& u)
      : shader(std::move(s)), opt(std::move(o)), user_sink(u), sink(u), services(&sink) {}

  bool read_first_input(const std::string& file) {
    dice::ImageData img;
    std::string err;
    if (!dice::read_image(file, img, err)) {
      report(user_sink, file, "cannot read the input image: " + err);
      return false;
    }
    in_w = img.width;
    in_h = img.height;
    const int nc = img.channels;
    int a = img.alpha_channel;
    if (a < 0 && (nc == 2 || nc >= 4)) a = nc == 2 ? 1 : 3;
    const std::vector<float>& raw = img.pixels;
    in_rgba.assign(std::size_t(in_w) * in_h * 4, 1.0f);
    for (std::size_t i = 0; i < std::size_t(in_w) * in_h; ++i) {
      const float* p = raw.data() + i * nc;
      float* q = in_rgba.data() + i * 4;
      if (nc < 3) q[0] = q[1] = q[2] = p[0];
      else q[0] = p[0], q[1] = p[1], q[2] = p[2];
      if (a >= 0) q[3] = p[a];
    }
    return true;
  }

  // The first input's pixel nearest to the output pixel (x, y) (the same pixel when sizes agree).
  const float* input_at(int x, int y) const {
    static const float kWhite[4] = {1, 1, 1, 1};
    if (in_rgba.empty()) return kWhite;
    int ix = in_w == services.xres ? x : std::clamp(int((x + 0.5f) * in_w / services.xres), 0, in_w - 1);
    int iy = in_h == services.yres ? y : std::clamp(int((y + 0.5f) * in_h / services.yres), 0, in_h - 1);
    return in_rgba.data() + (std::size_t(iy) * in_w + ix) * 4;
  }
};

ImageJob::ImageJob(std::shared_ptr<const slander::ShaderInstance> shader, Options options,
                   slander::DiagnosticSink& sink)
    : impl_(std::make_unique<Impl>(std::move(shader), std::move(options), sink)) {}
ImageJob::~ImageJob() = default;

bool ImageJob::prepare() {
  Impl& im = *impl_;
  const slander::Program& prog = *im.shader->program;
  const std::string& pname = prog.slc_path().empty() ? prog.name() : prog.slc_path();
  if (prog.type() != slander::ShaderType::Surface && prog.type() != slander::ShaderType::Imager) {
    report(im.user_sink, pname,
           "imgshade runs surface or imager shaders; '" + prog.name() + "' is a " +
               std::string(slander::shader_type_name(prog.type())) + " shader");
    return false;
  }
  im.imager = prog.type() == slander::ShaderType::Imager;
  if (im.opt.tile < 1 || im.opt.tile > 4096) {
    report(im.user_sink, pname, "the tile size must be in 1..4096");
    return false;
  }
  bool ok = true;
  for (std::size_t i = 0; i < im.opt.inputs.size(); ++i) {
    const Input& in = im.opt.inputs[i];
    std::error_code ec;
    if (!std::filesystem::is_regular_file(in.file, ec)) {
      report(im.user_sink, in.file, "cannot find the input image");
      ok = false;
      continue;
    }
    if (i == 0 && !im.read_first_input(in.file)) ok = false;
    slander::shared_textures().set_alias(in.name, std::filesystem::absolute(in.file, ec).string());
  }
  if (!ok) return false;
  im.services.xres = im.opt.xres > 0 ? im.opt.xres : im.in_w;
  im.services.yres = im.opt.yres > 0 ? im.opt.yres : im.in_h;
  if (im.services.xres <= 0 || im.services.yres <= 0 || im.services.xres > 65536 ||
      im.services.yres > 65536) {
    report(im.user_sink, pname, "no output resolution: give an input image or --res WxH (1..65536)");
    return false;
  }
  im.services.print_fn = nullptr;
  im.channels = {"R", "G", "B", "A"};
  im.aovs.clear();
  for (const std::string& name : im.opt.aovs) {
    int s = prog.find_symbol(name);
    const slander::Symbol* sy = s >= 0 ? &prog.symbols()[s] : nullptr;
    if (!sy || sy->kind != slander::SymKind::Param || sy->type.base == slander::BaseType::String ||
        sy->type.is_array() || sy->type.base == slander::BaseType::Matrix) {
      report(im.user_sink, pname,
             "--aov " + name + ": shader '" + prog.name() +
                 "' has no float, colour, point, vector or normal parameter of that name");
      ok = false;
      continue;
    }
    Aov a{name, sy->type.ncomp()};
    im.aovs.push_back(a);
    if (a.ncomp == 1) {
      im.channels.push_back(name);
    } else {
      const char* sfx = sy->type.base == slander::BaseType::Color ? "RGB" : "XYZ";
      for (int c = 0; c < 3; ++c) im.channels.push_back(name + "." + sfx[c]);
    }
  }
  // A last tile one pixel wide or high would have no derivatives across it: the one before it
  // takes that pixel instead.
  auto count = [&](int res) {
    int k = (res + im.opt.tile - 1) / im.opt.tile;
    return k > 1 && res % im.opt.tile == 1 ? k - 1 : k;
  };
  im.tiles_x = count(im.services.xres);
  im.tiles_y = count(im.services.yres);
  im.pixels.assign(std::size_t(im.services.xres) * im.services.yres * im.channels.size(), 0.0f);
  return ok;
}

int ImageJob::xres() const { return impl_->services.xres; }
int ImageJob::yres() const { return impl_->services.yres; }
int ImageJob::tile_count() const { return impl_->tiles_x * impl_->tiles_y; }
slander::RendererServices& ImageJob::services() { return impl_->services; }
const slander::ShaderInstance& ImageJob::shader() const { return *impl_->shader; }
const std::vector<std::string>& ImageJob::channels() const { return impl_->channels; }
const std::vector<float>& ImageJob::pixels() const { return impl_->pixels; }

void ImageJob::tile_rect(int index, int& x0, int& y0, int& w, int& h) const {
  const Impl& im = *impl_;
  const int t = im.opt.tile;
  x0 = (index % im.tiles_x) * t;
  y0 = (index / im.tiles_x) * t;
  w = index % im.tiles_x == im.tiles_x - 1 ? im.services.xres - x0 : t;
  h = index / im.tiles_x == im.tiles_y - 1 ? im.services.yres - y0 : t;
}

std::unique_ptr<slander::ShadingGrid> ImageJob::make_grid(int index) const {
  const Impl& im = *impl_;
  int x0, y0, w, h;
  tile_rect(index, x0, y0, w, h);
  auto g = std::make_unique<slander::ShadingGrid>(w, h);
  const int xres = im.services.xres, yres = im.services.yres;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int k = j * w + i;
      slander::set_pixel_globals(*g, k, x0 + i, y0 + j, xres, yres);
      const float* in = im.input_at(x0 + i, y0 + j);
      if (im.imager) {
        g->set(Global::Ci, k, in[0], in[1], in[2]);
        g->set(Global::Oi, k, in[3], in[3], in[3]);
      } else {
        g->set(Global::Cs, k, in[0], in[1], in[2]);
        g->set(Global::Os, k, in[3], in[3], in[3]);
        g->set(Global::N, k, 0.0f, 0.0f, -1.0f);
        g->set(Global::Ng, k, 0.0f, 0.0f, -1.0f);
        g->set(Global::I, k, 0.0f, 0.0f, 1.0f);
        g->set(Global::dPdu, k, float(xres), 0.0f, 0.0f);
        g->set(Global::dPdv, k, 0.0f, float(yres), 0.0f);
      }
    }
  g->fill(Global::E, 0.0f, 0.0f, 0.0f);
  g->fill(Global::alpha, 1.0f);
  g->fill(Global::ncomps, 3.0f);
  g->fill(Global::time, 0.0f);
  g->fill(Global::dtime, 0.0f);
  g->id = std::uint64_t(index) + 1;
  return g;
}

bool ImageJob::shade(const std::function<void(int, int)>& progress, const std::function<void(int)>& tile_done) {
  Impl& im = *impl_;
  const int total = tile_count();
  const int nch = int(im.channels.size());
  std::mutex progress_mutex;
  int done = 0;
  std::atomic<bool> all_ok{true};
  tbb::enumerable_thread_specific<std::unique_ptr<slander::ShadingEngine>> engines;
  auto shade_tile = [&](int index) {
    slander::DiagnosticSink* previous_sink = slander::set_thread_texture_sink(&im.sink);
    auto& engine = engines.local();
    if (!engine) engine = std::make_unique<slander::ShadingEngine>(&im.services, &im.sink);
    std::unique_ptr<slander::ShadingGrid> g = make_grid(index);
    bool ok;
    slander::ShaderType stage;
    if (im.imager) {
      stage = slander::ShaderType::Imager;
      ok = engine->run_imager(*g, *im.shader);
    } else {
      stage = slander::ShaderType::Surface;
      slander::ShaderGroup group;
      group.surface = im.shader.get();
      ok = engine->run_surface(*g, group);
    }
    if (!ok) all_ok = false;
    int x0, y0, w, h;
    tile_rect(index, x0, y0, w, h);
    const int n = w * h;
    std::vector<float> aov(std::size_t(3) * n);
    auto put = [&](int ch, const float* row) {
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
          im.pixels[(std::size_t(y0 + j) * im.services.xres + (x0 + i)) * nch + ch] = row[j * w + i];
    };
    for (int c = 0; c < 3; ++c) put(c, g->comp(Global::Ci, c));
    // An imager that sets the uniform alpha gives every pixel of the tile that alpha (as the
    // renderer's imager stage does); otherwise A is the mean of Oi.
    const float alpha = g->comp(Global::alpha, 0)[0];
    for (int k = 0; k < n; ++k)
      aov[k] = im.imager && alpha != 1.0f
                   ? alpha
                   : (g->comp(Global::Oi, 0)[k] + g->comp(Global::Oi, 1)[k] + g->comp(Global::Oi, 2)[k]) / 3.0f;
    put(3, aov.data());
    int ch = 4;
    for (const Aov& a : im.aovs) {
      if (!engine->read_parameter(stage, a.name, *g, a.ncomp, aov.data()))
        std::fill(aov.begin(), aov.end(), 0.0f);
      for (int c = 0; c < a.ncomp; ++c) put(ch++, aov.data() + std::size_t(c) * n);
    }
    slander::set_thread_texture_sink(previous_sink);
    if (progress || tile_done) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (tile_done) tile_done(index);
      if (progress) progress(done, total);
    }
  };
  tbb::task_arena arena(im.opt.threads > 0 ? im.opt.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, total, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i < r.end(); ++i) shade_tile(i);
    });
  });
  return all_ok;
}

bool ImageJob::write(const std::string& file) {
  Impl& im = *impl_;
  dice::ImageLayout layout;
  layout.width = im.services.xres;
  layout.height = im.services.yres;
  layout.channels = int(im.channels.size());
  layout.channel_names = im.channels;
  layout.alpha_channel = 3;
  std::string err;
  // Float pixels: EXR and TIFF keep them, PNG and the 8-bit formats quantize them.
  if (!dice::write_image(file, dice::image_format_for(file), layout, dice::PixelType::f32,
                         im.pixels.data(), err)) {
    report(im.user_sink, file, "cannot write the output image: " + err);
    return false;
  }
  return true;
}

}  // namespace imgshade
