// buffy render SCENE.rib [-o OUT] [--threads N] [--crop X0 X1 Y0 Y1] [--frames A-B]
//              [--tile I/N [--tile-list FILE]] [--allow-programs]
// Parses the RIB, renders each frame (as its WorldEnd arrives, so one frame is in memory at a
// time) and writes the displays it asks for, relative to the current folder. A progress bar
// goes to a terminal; a summary line per frame gives time, grids, micropolygons and peak memory.
// Errors in the scene (a bad request, a missing shader or texture) are reported and cost only
// what failed; the frame still renders. Exit code 0 when every frame was written (warnings and
// such errors included), 1 when a frame could not be written; with --strict any error gives 1.
// --tile I/N renders tile I of an N-tile split of each frame into NAME.tileI.exr instead of its
// displays (dice/tile.h); `buffy stitch` makes the displays from the tiles. --tile-list writes
// the tile files' absolute paths to FILE, one per line (for `buffy farm`'s stitch job).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "command.h"
#include "dice/frame.h"
#include "dice/scene_builder.h"
#include "dice/tile.h"
#include "ribparse/parser.h"

namespace buffy::cmd_render {
namespace {

class PrintSink : public ribparse::DiagnosticSink {
 public:
  void report(const ribparse::Diagnostic& d) override {
    if (d.severity == ribparse::Severity::Error || d.severity == ribparse::Severity::Severe)
      ++errors;
    std::fputs(ribparse::format_diagnostic(d).c_str(), stderr);
  }
  int errors = 0;
};

size_t peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return size_t(ru.ru_maxrss) * 1024;
}

struct Args {
  std::string rib, output;
  int threads = 0;
  std::vector<float> crop;
  bool allow_programs = false;
  std::string frames;
  std::string tile, tile_list;
  bool strict = false;
};

bool parse_frames(const std::string& text, int& a, int& b) {
  if (text.empty()) return true;
  size_t dash = text.find('-');
  try {
    if (dash == std::string::npos) {
      a = b = std::stoi(text);
    } else {
      a = std::stoi(text.substr(0, dash));
      b = std::stoi(text.substr(dash + 1));
    }
  } catch (...) {
    return false;
  }
  return a <= b;
}

int run_render(const Args& args) {
  PrintSink sink;
  int first = std::numeric_limits<int>::min(), last = std::numeric_limits<int>::max();
  if (!parse_frames(args.frames, first, last)) {
    std::fprintf(stderr, "buffy render: bad --frames \"%s\" (expected A-B)\n", args.frames.c_str());
    return 1;
  }
  dice::TileSplit split;
  if (!args.tile.empty()) {
    std::string err;
    if (!dice::parse_tile_split(args.tile, split, err)) {
      std::fprintf(stderr, "buffy render: %s\n", err.c_str());
      return 1;
    }
  }
  std::string exe;
  {
    std::error_code ec;
    exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  }
  dice::ShaderLibrary shaders(sink, dice::ShaderLibrary::default_standard_dirs(exe));
  bool tty = isatty(fileno(stderr));
  int frame_index = 0;
  std::vector<std::string> tiles_written;
  bool failed = false;       // a frame (or one of its displays) could not be written
  bool had_errors = false;   // reported errors (exit 1 only with --strict)
  dice::SceneBuilder* builder_ptr = nullptr;
  auto on_frame = [&](dice::Scene& scene) {
    ++frame_index;
    int number = scene.options.frame != 0 ? scene.options.frame : frame_index;
    if (number < first || number > last) return;
    dice::FrameSettings fs;
    fs.default_display = std::filesystem::path(args.rib).stem().string() + ".tif";
    fs.primary_output = args.output;
    fs.render.threads = args.threads;
    if (tty) {
      fs.render.progress = [&](int done, int total) {
        int width = 40, filled = total > 0 ? done * width / total : width;
        std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(size_t(filled), '#').c_str(),
                     std::string(size_t(width - filled), ' ').c_str(),
                     total > 0 ? done * 100 / total : 100);
        std::fflush(stderr);
      };
    }
    fs.declared_components = [&](std::string_view name) {
      return builder_ptr ? builder_ptr->declared_components(name) : 0;
    };
    fs.message = [&](const std::string& message) {
      if (tty) std::fputs("\r\033[K", stderr);
      std::fprintf(stderr, "buffy render: %s\n", message.c_str());
    };
    std::string tile_path;
    dice::FrameResult r = args.tile.empty()
                              ? dice::render_frame(scene, shaders, sink, fs)
                              : dice::render_frame_tile(scene, shaders, sink, fs, split, &tile_path);
    if (tty) std::fputs("\r\033[K", stderr);
    if (!r.written) failed = true;
    if (r.errors) had_errors = true;
    const dice::RenderStats& st = r.stats;
    std::fprintf(stderr,
                 "frame %d: %dx%d in %.2fs, %llu grids, %llu micropolygons, peak memory %.1f MB "
                 "(grids %.1f MB)\n",
                 number, scene.camera.xres(), scene.camera.yres(), r.seconds,
                 (unsigned long long)st.grids, (unsigned long long)st.micropolygons,
                 double(peak_rss_bytes()) / (1024.0 * 1024.0),
                 double(st.peak_grid_bytes) / (1024.0 * 1024.0));
    if (!tile_path.empty() && r.written) {
      std::fprintf(stderr, "frame %d: tile %d/%d written to %s\n", number, split.index, split.count,
                   tile_path.c_str());
      tiles_written.push_back(std::filesystem::absolute(tile_path).lexically_normal().string());
    }
  };
  dice::SceneBuilder builder(sink, on_frame);
  builder_ptr = &builder;
  builder.set_rib_path(args.rib);
  builder.allow_programs(args.allow_programs);
  if (args.crop.size() == 4) builder.override_crop(args.crop[0], args.crop[1], args.crop[2], args.crop[3]);
  ribparse::ParseOptions po;
  po.strict = args.strict;
  bool parsed = ribparse::parse_file(args.rib, builder, sink, po);
  if (builder.frames_emitted() == 0) {
    if (parsed)
      std::fprintf(stderr, "buffy render: %s has no WorldBegin/WorldEnd block\n",
                   args.rib.c_str());
    failed = true;
  }
  if (!parsed || sink.errors > 0 || builder.errors() > 0) had_errors = true;
  if (!args.tile_list.empty()) {
    std::FILE* list = std::fopen(args.tile_list.c_str(), "w");
    for (const std::string& t : tiles_written)
      if (list) std::fprintf(list, "%s\n", t.c_str());
    if (!list || std::fclose(list) != 0) {
      std::fprintf(stderr, "buffy render: cannot write the tile list %s\n", args.tile_list.c_str());
      failed = true;
    }
  }
  return (failed || (args.strict && had_errors)) ? 1 : 0;
}

buffy::CommandRegistration reg{
    "render", "render a RIB scene to the image files it asks for", [](CLI::App& sub) {
      auto args = std::make_shared<Args>();
      sub.add_option("scene", args->rib, "the RIB file")->required()->check(CLI::ExistingFile);
      sub.add_option("-o,--output", args->output, "file name of the primary display");
      sub.add_option("--threads", args->threads, "render threads (0: all cores)")
          ->check(CLI::Range(0, 1024));
      sub.add_flag("--allow-programs", args->allow_programs,
                   "allow Procedural \"RunProgram\" (runs the RIB's helper programs)");
      sub.add_option("--crop", args->crop, "crop window X0 X1 Y0 Y1 (fractions of the image)")
          ->expected(4);
      sub.add_option("--frames", args->frames, "render only frames A-B (or one frame N)");
      sub.add_option("--tile", args->tile,
                     "render tile I of an N-tile split (I/N, from 0) into NAME.tileI.exr");
      sub.add_option("--tile-list", args->tile_list, "with --tile: write the tile files' paths here");
      sub.add_flag("--strict", args->strict, "exit 1 when any error was reported");
      return std::function<int()>([args] { return run_render(*args); });
    }};

}  // namespace
}  // namespace buffy::cmd_render
