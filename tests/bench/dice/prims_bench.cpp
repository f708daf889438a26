// prims_bench [subdiv|curves]: time and memory for the later primitives at 640×480 with the
// built-in default surface: a 1000×1000-face SubdivisionMesh (a rippled sheet, 1M faces) and a
// 1M-curve hair patch (cubic bezier curves, one segment each). Prints the time to build the
// scene (the SceneBuilder request), to render it, grids, micropolygons and peak RSS. Run each
// case in its own process for its own peak memory (the default runs both, subdiv first).
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "dice/output/framebuffer.h"
#include "dice/renderer.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"
#include "ribparse/ri_target.h"

namespace {
class QuietSink : public ribparse::DiagnosticSink {
 public:
  void report(const ribparse::Diagnostic& d) override {
    if (d.severity != ribparse::Severity::Warning)
      fmt::print(stderr, "{}", ribparse::format_diagnostic(d));
  }
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
double rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

ribparse::Param& add(ribparse::ParamList& pl, const char* name, ribparse::ParamType t,
                     ribparse::StorageClass c, int components) {
  auto& p = pl.add();
  p.name = name, p.type = t, p.storage = c, p.components = components;
  return p;
}

void run(const char* what, dice::ShaderLibrary& lib, QuietSink& sink, bool subdiv) {
  std::vector<dice::Scene> scenes;
  dice::SceneBuilder b(sink, [&](dice::Scene& s) { scenes.push_back(std::move(s)); });
  ribparse::parse_string(
      "Format 640 480 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" [40]\n"
      "Translate 0 0 4\nRotate -35 1 0 0\nWorldBegin\nLightSource \"distantlight\" 1\n",
      "bench.rib", b, sink);
  ribparse::SourceLoc loc;
  double t0 = now();
  ribparse::ParamList pl;
  if (subdiv) {
    const int n = 1000;  // faces per side
    auto& P = add(pl, "P", ribparse::ParamType::Point, ribparse::StorageClass::Vertex, 3);
    P.floats.reserve(size_t(n + 1) * size_t(n + 1) * 3);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        float x = -2 + 4.0f * float(i) / n, y = -2 + 4.0f * float(j) / n;
        P.floats.insert(P.floats.end(), {x, y, 0.08f * std::sin(9 * x) * std::cos(7 * y)});
      }
    std::vector<int> nverts(size_t(n) * size_t(n), 4), verts;
    verts.reserve(size_t(n) * size_t(n) * 4);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        int a = j * (n + 1) + i;
        verts.insert(verts.end(), {a, a + 1, a + n + 2, a + n + 1});
      }
    std::vector<std::string> tags = {"interpolateboundary"};
    std::vector<int> nargs = {0, 0};
    b.subdivision_mesh(loc, "catmull-clark", nverts, verts, tags, nargs, {}, {}, pl);
  } else {
    const int n = 1000;  // curves per side
    auto& P = add(pl, "P", ribparse::ParamType::Point, ribparse::StorageClass::Vertex, 3);
    P.floats.reserve(size_t(n) * size_t(n) * 12);
    uint32_t h = 12345;
    auto rnd = [&] {
      h = h * 1664525u + 1013904223u;
      return float(h >> 8) / float(1 << 24);
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        float x = -2 + 4 * (float(i) + rnd()) / n, y = -2 + 4 * (float(j) + rnd()) / n;
        float dx = 0.1f * (rnd() - 0.5f), dy = 0.1f * (rnd() - 0.5f);
        for (int k = 0; k < 4; ++k) {
          float t = float(k) / 3;
          P.floats.insert(P.floats.end(), {x + dx * t * t, y + dy * t * t, 0.35f * t});
        }
      }
    auto& w =
        add(pl, "constantwidth", ribparse::ParamType::Float, ribparse::StorageClass::Constant, 1);
    w.floats = {0.004f};
    ribparse::Basis bez;
    ribparse::standard_basis("bezier", &bez);
    b.basis(loc, bez, 3, bez, 3);
    std::vector<int> nverts(size_t(n) * size_t(n), 4);
    b.curves(loc, "cubic", nverts, "nonperiodic", pl);
  }
  double t1 = now();
  double rss_built = rss_mb();
  b.world_end(loc);
  if (scenes.empty()) return;
  dice::Renderer r(scenes.back(), lib, sink);
  r.prepare();
  dice::Framebuffer fb(scenes.back().options.hider, {});
  dice::RenderOptions ro;
  double t2 = now(), c2 = cpu_s();
  r.render(fb, ro);
  double t3 = now(), c3 = cpu_s();
  const auto& st = r.stats();
  fmt::print(
      "{:<28} build {:6.2f} s  render {:7.2f} s (CPU {:7.2f} s)  grids {:>9}  micropolys {:>10}  "
      "RSS after build {:7.1f} MB  peak RSS {:7.1f} MB  peak grid MB {:6.2f}\n",
      what, t1 - t0, t3 - t2, c3 - c2, st.grids, st.micropolygons, rss_built, rss_mb(),
      double(st.peak_grid_bytes) / 1048576.0);
}
}  // namespace

int main(int argc, char** argv) {
  QuietSink sink;
  dice::ShaderLibrary lib(sink, {BUFFY_SHADER_DIR});
  std::string which = argc > 1 ? argv[1] : "all";
  fmt::print("prims_bench: 640x480, 2x2 samples, default surface, all cores\n");
  if (which == "all" || which == "subdiv") run("SubdivisionMesh 1M faces", lib, sink, true);
  if (which == "all" || which == "curves") run("Curves 1M (cubic bezier)", lib, sink, false);
  return 0;
}
