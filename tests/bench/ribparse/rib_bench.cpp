// Parse-throughput benchmark (a program that prints figures, not a test). Generates a large
// RIB of numeric arrays in memory (PointsPolygons meshes with P, N and st, as exporters write
// them), then times the parser over it with a target that only counts what it receives, and
// prints MB/s. Also times the same scene as binary RIB and through the RibWriter.
//   ribparse_bench [MEGABYTES]   (default 256)
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>

#include "ribparse/parser.h"
#include "ribparse/rib_writer.h"

namespace {

class CountingTarget : public ribparse::RiTarget {
 public:
  size_t meshes = 0, values = 0;
  void points_polygons(const ribparse::SourceLoc&, std::span<const int> nv,
                       std::span<const int> v, const ribparse::ParamList& p) override {
    ++meshes;
    values += nv.size() + v.size();
    for (const auto& param : p) values += param.value_count();
  }
};

class QuietSink : public ribparse::DiagnosticSink {
 public:
  size_t n = 0;
  void report(const ribparse::Diagnostic&) override { ++n; }
};

std::string generate(size_t target_bytes) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-10, 10);
  std::string rib = "WorldBegin\n";
  rib.reserve(target_bytes + (1 << 20));
  char buf[32];
  const int grid = 32;  // 32x32 quads per mesh
  while (rib.size() < target_bytes) {
    rib += "AttributeBegin\nPointsPolygons [";
    for (int i = 0; i < grid * grid; ++i) rib += "4 ";
    rib += "] [";
    for (int y = 0; y < grid; ++y)
      for (int x = 0; x < grid; ++x) {
        int a = y * (grid + 1) + x;
        std::snprintf(buf, sizeof buf, "%d %d %d %d ", a, a + 1, a + grid + 2, a + grid + 1);
        rib += buf;
      }
    const int npts = (grid + 1) * (grid + 1);
    rib += "] \"P\" [";
    for (int i = 0; i < npts * 3; ++i) {
      std::snprintf(buf, sizeof buf, "%.6g ", double(u(rng)));
      rib += buf;
    }
    rib += "] \"N\" [";
    for (int i = 0; i < npts * 3; ++i) {
      std::snprintf(buf, sizeof buf, "%.4f ", double(u(rng) / 10));
      rib += buf;
    }
    rib += "] \"st\" [";
    for (int i = 0; i < npts * 2; ++i) {
      std::snprintf(buf, sizeof buf, "%.5f ", double(u(rng) / 20 + 0.5f));
      rib += buf;
    }
    rib += "]\nAttributeEnd\n";
  }
  rib += "WorldEnd\n";
  return rib;
}

// Process CPU time: the figure that matters on a shared, loaded machine (wall time is printed
// too).
double cpu_now() { return double(std::clock()) / CLOCKS_PER_SEC; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void time_parse(const char* label, const std::string& data, int repeats) {
  double best = 1e30, best_wall = 1e30;
  size_t meshes = 0, values = 0, errors = 0;
  for (int r = 0; r < repeats; ++r) {
    CountingTarget t;
    QuietSink sink;
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpu_now();
    ribparse::parse_string(data, "bench.rib", t, sink);
    best = std::min(best, cpu_now() - c0);
    best_wall = std::min(best_wall, seconds_since(t0));
    meshes = t.meshes, values = t.values, errors = sink.n;
  }
  double mb = double(data.size()) / 1e6;
  std::printf("%-24s %7.1f MB: %7.1f MB/s CPU (%.3f s), %7.1f MB/s wall (%zu meshes, %.1f M "
              "values, %zu errors)\n",
              label, mb, mb / best, best, mb / best_wall, meshes, double(values) / 1e6, errors);
}

}  // namespace

int main(int argc, char** argv) {
  size_t mb = argc > 1 ? size_t(std::atol(argv[1])) : 256;
  auto t0 = std::chrono::steady_clock::now();
  std::string ascii = generate(mb << 20);
  std::printf("generated %.1f MB of ASCII RIB in %.2f s\n", double(ascii.size()) / 1e6,
              seconds_since(t0));
  time_parse("ASCII parse", ascii, 3);

  // Binary RIB of the same scene (a quarter of it, to bound memory).
  std::string part = generate(std::max<size_t>(1, mb / 4) << 20);
  std::ostringstream bin;
  {
    ribparse::WriterOptions w;
    w.binary = true;
    ribparse::RibWriter writer(bin, w);
    QuietSink sink;
    ribparse::parse_string(part, "part.rib", writer, sink);
  }
  std::string binary = bin.str();
  time_parse("binary parse", binary, 3);

  // Parse + write back as ASCII (catrib's path).
  double c1 = cpu_now();
  std::ostringstream out;
  {
    ribparse::RibWriter writer(out);
    QuietSink sink;
    ribparse::parse_string(part, "part.rib", writer, sink);
  }
  double s = cpu_now() - c1;
  std::printf("%-24s %7.1f MB: %7.1f MB/s CPU\n", "ASCII parse + RibWriter",
              double(part.size()) / 1e6, double(part.size()) / 1e6 / s);
  return 0;
}
