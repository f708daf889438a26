// The frame driver (dice/frame.h).
#include "dice/frame.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>
#include <unistd.h>

#include "dice/output/framebuffer.h"

namespace dice {

namespace {

// Physical memory of this machine (0 if unknown).
std::uint64_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

// An absurd Format (say 1e9 x 1e9) is refused before anything is allocated: the whole frame's
// framebuffer may take at most half of the machine's memory.
bool framebuffer_fits(const HiderOptions& hider, const std::vector<AovSpec>& aovs, std::string& why) {
  const std::uint64_t need = Framebuffer::bytes_needed(hider, aovs), have = physical_memory();
  if (have == 0 || need <= have / 2) return true;
  const PixelRect w = hider.crop_or_full();
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  why = fmt::format(
      "the image is {}x{} pixels: its framebuffer would need {:.3g} GiB, more than half of this "
      "machine's {:.3g} GiB; lower Format, or render it in parts with CropWindow",
      w.width(), w.height(), double(need) / kGiB, double(have) / kGiB);
  return false;
}

}  // namespace

FrameResult render_frame(const Scene& scene, ShaderLibrary& shaders, ribparse::DiagnosticSink& sink,
                         const FrameSettings& s) {
  FrameResult result;
  auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& m) {
    if (s.message) s.message(m);
  };
  std::vector<DisplayRequest> displays = scene.options.displays;
  if (displays.empty() && !s.default_display.empty()) {
    DisplayRequest d;
    d.name = s.default_display;
    d.type = "file";
    d.mode = "rgba";
    displays.push_back(d);
  }
  if (!s.primary_output.empty() && !displays.empty()) {
    displays[0].name = s.primary_output;
    if (displays[0].type == "framebuffer") displays[0].type = "file";
  }
  AovLookup lookup = [&](std::string_view name) {
    int c = s.declared_components ? s.declared_components(name) : 0;
    return c > 0 ? c : standard_aov_components(name);
  };
  std::vector<DisplayRequest> resolved;
  for (auto& d : displays) {
    std::string err;
    if (!resolve_display(d, lookup, err)) {
      say("display \"" + d.name + "\": " + err);
      result.written = false;
      continue;
    }
    resolved.push_back(d);
  }
  std::vector<AovSpec> aovs = aovs_for_displays(resolved);
  if (std::string why; !framebuffer_fits(scene.options.hider, aovs, why)) {
    say(why);
    result.written = false;
    result.errors = true;
    return result;
  }
  Framebuffer fb(scene.options.hider, std::move(aovs));
  Renderer renderer(scene, shaders, sink);
  if (!renderer.prepare()) result.errors = true;
  if (!renderer.render(fb, s.render)) result.errors = true;
  if (s.write_frame) {
    if (!s.write_frame(fb, resolved)) result.written = false;
  } else {
    // Headless, a framebuffer display is written as a file; not over the file another display
    // of the frame writes (Aqsis' examples pair Display "x.tif" "file" "rgba" with
    // Display "+x.tif" "framebuffer" "rgb": the rgb window image replaced the rgba file).
    auto file_written_by_another = [&](const DisplayRequest& d) {
      if (d.driver != DisplayDriver::framebuffer || s.framebuffer) return false;
      return std::any_of(resolved.begin(), resolved.end(), [&](const DisplayRequest& o) {
        return o.driver != DisplayDriver::framebuffer && o.file_name == d.file_name;
      });
    };
    for (const auto& d : resolved)
      if (!file_written_by_another(d) && !write_display(fb, d, s.framebuffer, say))
        result.written = false;
  }
  result.stats = renderer.stats();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace dice
