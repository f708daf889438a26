// dice_bench [surface-shader] [--size WxH] [--threads N] [--4k]: renders a field of spheres, tori
// and patches at growing image sizes (so micropolygon counts grow ~4x per row) with 1 and 2
// threads, and prints time, grids, micropolygons, micropolygons per second and peak memory; then
// the 4K case: a 3840x2160 frame of about 10 M micropolygons (ShadingRate tuned for it). With no
// shader the built-in default surface is used (dicing + hiding cost only); give a shader name
// (e.g. plastic) to include the VM. --size/--threads run one row only (for profiling), --4k only
// the 4K rows.
// Columns: "CPU s" is the process's user+system time during the render and "M/CPU-s"
// micropolygons per CPU second: the per-thread rate, which holds when other work shares the
// cores (wall time, and so Mmpoly/s, does not). "work s" is the thread CPU time spent inside
// buckets (RenderStats::bucket_cpu_seconds) and "2-thr bound" the speedup two threads reach on
// that work under the renderer's bucket order (bucket (x, y) waits for (x-1, y) and (x, y-1);
// dice/src/bucket_queue.h), found by replaying the measured bucket times through that policy
// on two threads: what wall time would show on a quiet machine, short of contention for memory
// bandwidth and caches (which the 2-thread rows' CPU s against the 1-thread rows' show).
// "peak RSS MB" is the process's peak resident memory during the row (VmHWM, reset before
// each row through /proc/self/clear_refs), scene and framebuffer included.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <queue>
#include <string>
#include <vector>

#include "dice/output/framebuffer.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"

namespace {
class QuietSink : public ribparse::DiagnosticSink {
 public:
  void report(const ribparse::Diagnostic& d) override {
    if (d.severity != ribparse::Severity::Warning) fmt::print(stderr, "{}", ribparse::format_diagnostic(d));
  }
};

double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// Peak resident memory (VmHWM) in MB, and its reset (Linux >= 4.0; a no-op elsewhere, so the
// figure is then the process's peak so far).
double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}
void reset_peak_rss() {
  if (FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

struct SceneSpec {
  int width = 640, height = 480;
  int columns = 8, rows = 6;  // primitives, 2 units apart
  float shading_rate = 1;
};

std::string scene_rib(const SceneSpec& spec, const std::string& shader) {
  std::string rib = fmt::format(
      "Format {} {} 1\nPixelSamples 2 2\nShadingRate {}\nProjection \"perspective\" \"fov\" [40]\n"
      "Translate 0 0 14\nWorldBegin\nLightSource \"distantlight\" 1\n",
      spec.width, spec.height, spec.shading_rate);
  if (!shader.empty()) rib += fmt::format("Surface \"{}\"\n", shader);
  for (int j = 0; j < spec.rows; ++j)
    for (int i = 0; i < spec.columns; ++i) {
      float x = float(1 - spec.columns) + 2.0f * float(i), y = float(1 - spec.rows) + 2.0f * float(j);
      rib += fmt::format("AttributeBegin Translate {} {} 0 Color [{} {} 0.5]\n", x, y,
                         0.2 + 0.1 * (i % 8), 0.2 + 0.12 * (j % 6));
      switch ((i + j) % 3) {
        case 0: rib += "Sphere 0.8 -0.8 0.8 360\n"; break;
        case 1: rib += "Rotate 60 1 0 0 Torus 0.6 0.25 0 360 360\n"; break;
        default:
          rib += "Patch \"bicubic\" \"P\" [-0.8 -0.8 0  -0.3 -0.8 0.5  0.3 -0.8 -0.5  0.8 -0.8 0 "
                 "-0.8 -0.3 0.5  -0.3 -0.3 1  0.3 -0.3 0  0.8 -0.3 0.5 "
                 "-0.8 0.3 -0.5  -0.3 0.3 0  0.3 0.3 1  0.8 0.3 -0.5 "
                 "-0.8 0.8 0  -0.3 0.8 0.5  0.3 0.8 -0.5  0.8 0.8 0]\n";
      }
      rib += "AttributeEnd\n";
    }
  rib += "WorldEnd\n";
  return rib;
}

// Makespan of the buckets' work on `threads` threads under the renderer's policy
// (dice/src/bucket_queue.h): a bucket becomes ready when its left and upper neighbours are done;
// a free thread takes the ready bucket on the earliest anti-diagonal (ties: the upper one).
double schedule_makespan(const std::vector<float>& cost, int nbx, int nby, int threads) {
  if (cost.empty() || nbx * nby != int(cost.size())) return 0;
  std::vector<int> waiting(cost.size());
  for (int by = 0; by < nby; ++by)
    for (int bx = 0; bx < nbx; ++bx) waiting[size_t(by * nbx + bx)] = (bx > 0) + (by > 0);
  auto key = [&](int b) { return std::pair<int, int>((b % nbx) + (b / nbx), b / nbx); };
  auto later = [&](int x, int y) { return key(x) > key(y); };
  std::priority_queue<int, std::vector<int>, decltype(later)> ready(later);
  ready.push(0);
  using Done = std::pair<double, int>;  // (end time, bucket)
  std::priority_queue<Done, std::vector<Done>, std::greater<>> running;
  double now = 0;
  int idle = threads;
  size_t finished = 0;
  while (finished < cost.size()) {
    while (idle > 0 && !ready.empty()) {
      const int b = ready.top();
      ready.pop();
      running.push({now + double(cost[size_t(b)]), b});
      --idle;
    }
    if (running.empty()) return 0;  // cannot happen: the dependencies form a lattice
    const auto [t, b] = running.top();
    running.pop();
    now = t;
    ++idle;
    ++finished;
    const int bx = b % nbx, by = b / nbx;
    if (bx + 1 < nbx && --waiting[size_t(b + 1)] == 0) ready.push(b + 1);
    if (by + 1 < nby && --waiting[size_t(b + nbx)] == 0) ready.push(b + nbx);
  }
  return now;
}

void run(const SceneSpec& spec, int threads, const std::string& shader, dice::ShaderLibrary& lib,
         QuietSink& sink) {
  reset_peak_rss();
  std::vector<dice::Scene> scenes;
  dice::SceneBuilder b(sink, [&](dice::Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(scene_rib(spec, shader), "bench.rib", b, sink);
  if (scenes.empty()) return;
  dice::Renderer r(scenes[0], lib, sink);
  r.prepare();
  dice::Framebuffer fb(scenes[0].options.hider, {});
  dice::RenderOptions ro;
  ro.threads = threads;
  const double cpu0 = cpu_seconds();
  auto t0 = std::chrono::steady_clock::now();
  r.render(fb, ro);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - cpu0;
  const auto& st = r.stats();
  double work = 0;
  for (float c : st.bucket_cpu_seconds) work += c;
  const double span2 = schedule_makespan(st.bucket_cpu_seconds, st.buckets_x, st.buckets_y, 2);
  fmt::print("{:>10} {:>7} {:>8} {:>11} {:>8.3f} {:>9.2f} {:>8.3f} {:>8.2f} {:>8.3f} {:>11.2f} "
             "{:>8.2f} {:>11.1f}\n",
             fmt::format("{}x{}", spec.width, spec.height), threads, st.grids, st.micropolygons, s,
             double(st.micropolygons) / s / 1e6, cpu, double(st.micropolygons) / cpu / 1e6, work,
             span2 > 0 ? work / span2 : 0.0, double(st.peak_grid_bytes) / 1048576.0, peak_rss_mb());
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  std::string shader;
  int only_w = 0, only_h = 0, only_threads = 0;
  bool only_4k = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%dx%d", &only_w, &only_h) != 2) only_w = only_h = 0;
    } else if (a == "--threads" && i + 1 < argc) {
      only_threads = std::atoi(argv[++i]);
    } else if (a == "--4k") {
      only_4k = true;
    } else if (!a.empty() && a[0] != '-') {
      shader = a;
    } else {
      fmt::print(stderr, "usage: dice_bench [surface-shader] [--size WxH] [--threads N] [--4k]\n");
      return 2;
    }
  }
  QuietSink sink;
  dice::ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  fmt::print("dice_bench: a field of spheres, tori and bicubic patches, 2x2 samples, surface {}\n",
             shader.empty() ? "(built-in default)" : shader);
  fmt::print("{:>10} {:>7} {:>8} {:>11} {:>8} {:>9} {:>8} {:>8} {:>8} {:>11} {:>8} {:>11}\n",
             "image", "threads", "grids", "micropolys", "wall s", "Mmpoly/s", "CPU s", "M/CPU-s",
             "work s", "2-thr bound", "grid MB", "peak RSS MB");
  std::vector<int> thread_counts = {1, 2};
  if (only_threads > 0) thread_counts = {only_threads};
  if (only_w > 0 && only_h > 0) {
    SceneSpec spec;
    spec.width = only_w, spec.height = only_h;
    for (int t : thread_counts) run(spec, t, shader, lib, sink);
    return 0;
  }
  if (!only_4k)
    for (int res : {160, 320, 640, 1280}) {
      SceneSpec spec;
      spec.width = res, spec.height = res * 3 / 4;
      for (int t : thread_counts) run(spec, t, shader, lib, sink);
    }
  // The 4K frame: 9 x 5 primitives filling 3840x2160, about 10 M micropolygons.
  SceneSpec k4;
  k4.width = 3840, k4.height = 2160, k4.columns = 9, k4.rows = 5, k4.shading_rate = 1.6f;
  for (int t : thread_counts) run(k4, t, shader, lib, sink);
  return 0;
}
