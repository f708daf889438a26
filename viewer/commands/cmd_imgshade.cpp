// buffy imgshade SHADER.sl|.slc -i A.exr [-i name=B.png ...] -o OUT.exr: runs a surface or
// imager shader over every pixel of an image, tile by tile (imgshade/image_shade.h has the
// pixel-space meaning of the globals). Inputs are texture maps "in0", "in1", ... (or the name
// given); the output holds Ci, mean(Oi) as RGBA plus the --aov output variables.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "imgshade/image_shade.h"

namespace buffy::cmd_imgshade {
namespace {

class StderrSink : public slander::DiagnosticSink {
 public:
  void report(const slander::Diagnostic& d) override {
    std::fputs(slander::format_diagnostic(d).c_str(), stderr);
    if (d.severity == slander::Severity::Error) ++errors;
  }
  int errors = 0;
};

struct Options {
  std::string shader, output, res;
  std::vector<std::string> inputs, aovs, includes;
  std::vector<std::pair<std::string, std::string>> params;
  int tile = 32, threads = 0;
  bool quiet = false;
};

int run_imgshade(const Options& o) {
  StderrSink sink;
  imgshade::Options opt;
  opt.inputs = imgshade::parse_inputs(o.inputs);
  if (!o.res.empty()) {
    if (!imgshade::parse_resolution(o.res, opt.xres, opt.yres)) {
      std::fprintf(stderr, "buffy imgshade: --res wants WxH, got '%s'\n", o.res.c_str());
      return 1;
    }
  }
  opt.tile = o.tile;
  opt.threads = o.threads;
  opt.aovs = o.aovs;
  auto prog = imgshade::load_shader(o.shader, o.includes, sink);
  if (!prog) return 1;
  auto inst = std::make_shared<slander::ShaderInstance>(prog);
  for (const auto& [name, value] : o.params) {
    std::string err;
    if (!imgshade::set_param_text(*inst, name, value, &err)) {
      std::fprintf(stderr, "buffy imgshade: --param: %s\n", err.c_str());
      return 1;
    }
  }
  imgshade::ImageJob job(inst, opt, sink);
  if (!job.prepare()) return 1;
  const bool tty = !o.quiet && isatty(fileno(stderr));
  int last = -1;
  bool ok = job.shade([&](int done, int total) {
    if (!tty) return;
    int pct = int(100.0 * done / total);
    if (pct == last && done != total) return;
    last = pct;
    std::fprintf(stderr, "\rimgshade: %3d%% (%d/%d tiles)%s", pct, done, total, done == total ? "\n" : "");
    std::fflush(stderr);
  });
  if (!job.write(o.output)) return 1;
  return ok && sink.errors == 0 ? 0 : 1;
}

buffy::CommandRegistration reg{"imgshade", "Run a surface or imager shader over the pixels of an image",
                               [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("shader", o->shader, "shader source (.sl) or compiled shader (.slc)")->required();
  sub.add_option("-i,--input", o->inputs, "[NAME=]FILE input image, a texture named NAME (default in0, in1, ...)");
  sub.add_option("-o,--output", o->output, "output image (EXR, TIFF: float; PNG, JPEG: 8 bits)")->required();
  sub.add_option("--param", o->params, "NAME VALUE (numbers separated by commas for triples)");
  sub.add_option("--res", o->res, "WxH output size (default: the first input's)");
  sub.add_option("--tile", o->tile, "tile edge in pixels (one shading grid per tile)");
  sub.add_option("--threads", o->threads, "worker threads (0: all cores)");
  sub.add_option("--aov", o->aovs, "NAME: also write output variable NAME as channels");
  sub.add_option("-I", o->includes, "include path for .sl sources");
  sub.add_flag("-q,--quiet", o->quiet, "no progress");
  return std::function<int()>([o] { return run_imgshade(*o); });
}};

}  // namespace
}  // namespace buffy::cmd_imgshade
