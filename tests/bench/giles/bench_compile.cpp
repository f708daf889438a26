// How long the SL compiler takes: compiles a batch of 300 shaders (cycling through every shader
// of tests/unit/giles/classic, scenes/shaders and scenes/corpus) per iteration and reports
// shaders per second; separate figures for the preprocessor alone and one large shader.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "giles/compiler.h"

namespace {

struct Source {
  std::string name, text, include;
};

std::vector<Source> load_sources() {
  std::vector<Source> out;
  std::string root = BUFFY_SOURCE_DIR;
  auto add = [&](const std::string& dir, const std::string& include) {
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().extension() == ".sl" && e.path().filename() != "rmannotes.sl") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      std::ostringstream ss;
      ss << in.rdbuf();
      out.push_back({f.string(), ss.str(), include});
    }
  };
  add(root + "/tests/unit/giles/classic", root + "/tests/unit/giles/classic");
  add(root + "/scenes/shaders", root + "/scenes/shaders");
  add(root + "/scenes/corpus", root + "/scenes/corpus/include");
  return out;
}

const std::vector<Source>& sources() {
  static const std::vector<Source> s = load_sources();
  return s;
}

void BM_CompileBatchOf300(benchmark::State& state) {
  const auto& src = sources();
  if (src.empty()) {
    state.SkipWithError("no shader sources found");
    return;
  }
  std::vector<giles::Compiler> compilers;
  for (const auto& s : src) {
    giles::Options o;
    o.include_paths.push_back(s.include);
    compilers.emplace_back(o);
  }
  size_t ok = 0, total = 0, bytes = 0;
  for (auto _ : state) {
    for (int i = 0; i < 300; ++i) {
      size_t k = static_cast<size_t>(i) % src.size();
      giles::Result r = compilers[k].compile_buffer(src[k].text, src[k].name);
      ok += r.ok;
      bytes += r.slc.size();
      ++total;
    }
  }
  state.counters["shaders/s"] = benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsRate);
  state.counters["distinct"] = static_cast<double>(src.size());
  state.counters["compiled_ok_%"] = total ? 100.0 * static_cast<double>(ok) / static_cast<double>(total) : 0;
  state.counters["slc_bytes/shader"] = total ? static_cast<double>(bytes) / static_cast<double>(total) : 0;
}
BENCHMARK(BM_CompileBatchOf300)->Unit(benchmark::kMillisecond);

void BM_PreprocessOnly(benchmark::State& state) {
  const auto& src = sources();
  size_t n = 0;
  for (auto _ : state) {
    for (const auto& s : src) {
      giles::Options o;
      o.include_paths.push_back(s.include);
      giles::Result r = giles::Compiler(o).preprocess_buffer(s.text, s.name);
      benchmark::DoNotOptimize(r.slc.data());
      ++n;
    }
  }
  state.counters["files/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PreprocessOnly)->Unit(benchmark::kMillisecond);

// One large shader: 200 helper functions, each called from the body (inlining cost).
void BM_CompileLargeShader(benchmark::State& state) {
  std::string src;
  for (int i = 0; i < 200; ++i)
    src += "float f" + std::to_string(i) + "(float x) { float y = x * " + std::to_string(i) +
           "; if (y > 1) y = noise(y); return y + sin(x); }\n";
  src += "surface big() {\n float acc = 0;\n";
  for (int i = 0; i < 200; ++i) src += " acc += f" + std::to_string(i) + "(s + acc);\n";
  src += " Ci = acc;\n}\n";
  size_t instr = 0;
  for (auto _ : state) {
    giles::Result r = giles::Compiler().compile_buffer(src, "big.sl");
    instr = static_cast<size_t>(std::count(r.slc.begin(), r.slc.end(), '\n'));
  }
  state.counters["slc_lines"] = static_cast<double>(instr);
}
BENCHMARK(BM_CompileLargeShader)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
