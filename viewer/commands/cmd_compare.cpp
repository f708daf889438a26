// `buffy compare A B [--failthresh X] [--failpercent P] [--warnthresh W] [--diff OUT]
//                    [--scale S] [--quiet]`
// Compares two images with OpenImageIO (dice::compare_images) and prints PSNR, the largest
// error and the failing-pixel percentage. A pixel fails when any channel differs by more than
// failthresh (default 0.02, about 5/255); the images match when at most failpercent (default
// 0.5 %) of the pixels fail. Exit codes: 0 within the thresholds, 1 outside them, 2 when the
// images cannot be compared (missing or unreadable file, different sizes or channel counts).
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "command.h"
#include "dice/output/image_compare.h"

namespace buffy::cmd_compare {
namespace {

struct CompareArgs {
  std::string a, b;
  dice::CompareOptions options;
  bool quiet = false;
};

int run_compare(const CompareArgs& args) {
  const dice::CompareResult r = dice::compare_images(args.a, args.b, args.options);
  if (!r.ok) {
    fmt::print(stderr, "buffy compare: error: {}\n", r.error);
    return 2;
  }
  if (!args.quiet) {
    fmt::print("{} vs {}: {}x{}, {} channel{}\n", args.a, args.b, r.width, r.height, r.channels,
               r.channels == 1 ? "" : "s");
    if (std::isinf(r.psnr))
      fmt::print("  PSNR: inf (identical)\n");
    else
      fmt::print("  PSNR: {:.2f} dB\n", r.psnr);
    fmt::print("  max error: {:.6g} at ({}, {}) channel {}\n", r.max_error, r.max_x, r.max_y,
               r.max_c);
    fmt::print("  mean error: {:.6g}, rms error: {:.6g}\n", r.mean_error, r.rms_error);
    fmt::print("  failing pixels (> {:g}): {} ({:.4f}%, allowed {:g}%)\n",
               args.options.failthresh, r.fail_pixels, r.fail_percent, args.options.failpercent);
    if (r.diff_written) fmt::print("  difference image: {}\n", args.options.diff_file);
  }
  if (!args.options.diff_file.empty() && !r.diff_written)
    fmt::print(stderr, "buffy compare: warning: {}\n", r.error);
  fmt::print("{}\n", r.pass ? "PASS" : "FAIL");
  return r.pass ? 0 : 1;
}

buffy::CommandRegistration reg{
    "compare",
    "Compare two images (exit 0: match, 1: differ beyond the thresholds, 2: cannot compare)",
    [](CLI::App& sub) {
      auto args = std::make_shared<CompareArgs>();
      sub.add_option("A", args->a, "First image")->required();
      sub.add_option("B", args->b, "Second image (the reference)")->required();
      sub.add_option("--failthresh", args->options.failthresh,
                     "A pixel fails when a channel differs by more than this")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--failpercent", args->options.failpercent,
                     "Allowed percentage of failing pixels")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 100.0));
      sub.add_option("--warnthresh", args->options.warnthresh, "Threshold for warnings (counted)")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--diff", args->options.diff_file,
                     "Write the difference image here (|A-B| scaled to be visible)");
      sub.add_option("--scale", args->options.diff_scale,
                     "Scale of the difference image (default: largest difference = white)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--quiet,-q", args->quiet, "Print only PASS or FAIL");
      return std::function<int()>([args] { return run_compare(*args); });
    }};

}  // namespace
}  // namespace buffy::cmd_compare
