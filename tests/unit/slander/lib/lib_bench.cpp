// Speed of the SL math library's batch forms over a grid-sized batch (not a test: it prints
// figures). Run: slander_lib_bench [--benchmark_filter=...]. items/s = shaded points per second.
#include <benchmark/benchmark.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <vector>

#include "lib/color_spaces.h"
#include "lib/matrix_ops.h"
#include "lib/noise.h"
#include "lib/sl_match.h"
#include "lib/spline.h"
#include "lib/texture_access.h"

namespace sl = slander::lib;

namespace {

constexpr int kGrid = 1024;  // a 32×32 grid

struct Grid {
  std::vector<float> x, y, z, out, ox, oy, oz;
  Grid() : x(kGrid), y(kGrid), z(kGrid), out(kGrid), ox(kGrid), oy(kGrid), oz(kGrid) {
    for (int i = 0; i < kGrid; ++i) {
      x[i] = 0.37f * static_cast<float>(i % 32);
      y[i] = 0.29f * static_cast<float>(i / 32);
      z[i] = 0.5f + 0.01f * static_cast<float>(i);
    }
  }
  sl::NoiseCoords coords(int dims) const {
    return {dims, sl::FloatArg::varying(x.data()), sl::FloatArg::varying(y.data()),
            sl::FloatArg::varying(z.data()), sl::FloatArg::varying(z.data())};
  }
};

void noise_float(benchmark::State& state) {
  Grid g;
  const int dims = static_cast<int>(state.range(0));
  for (auto _ : state) {
    sl::noise_batch(sl::NoiseKind::Noise, g.coords(dims), nullptr, g.out.data(), kGrid);
    benchmark::DoNotOptimize(g.out.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(noise_float)->Arg(1)->Arg(2)->Arg(3)->Arg(4);

void noise_color3d(benchmark::State& state) {
  Grid g;
  for (auto _ : state) {
    sl::noise_batch3(sl::NoiseKind::Noise, g.coords(3), nullptr, g.ox.data(), g.oy.data(), g.oz.data(), kGrid);
    benchmark::DoNotOptimize(g.ox.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(noise_color3d);

void cellnoise3d(benchmark::State& state) {
  Grid g;
  for (auto _ : state) {
    sl::noise_batch(sl::NoiseKind::CellNoise, g.coords(3), nullptr, g.out.data(), kGrid);
    benchmark::DoNotOptimize(g.out.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(cellnoise3d);

void spline_catmull_rom_8(benchmark::State& state) {
  Grid g;
  std::vector<float> t(kGrid);
  for (int i = 0; i < kGrid; ++i) t[i] = static_cast<float>(i) / kGrid;
  const float k[8] = {0, 1, 3, 2, 5, 4, 6, 7};
  std::vector<sl::FloatArg> knots;
  for (const float& v : k) knots.push_back(sl::FloatArg::uniform(&v));
  for (auto _ : state) {
    sl::spline_batch(sl::SplineBasis::CatmullRom, sl::FloatArg::varying(t.data()), knots.data(), 8, g.out.data(), kGrid);
    benchmark::DoNotOptimize(g.out.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(spline_catmull_rom_8);

void ctransform_rgb_hsv(benchmark::State& state) {
  Grid g;
  for (auto _ : state) {
    sl::ctransform_batch(sl::ColorSpace::Rgb, sl::ColorSpace::Hsv,
                         sl::TripleArg::varying(g.x.data(), g.y.data(), g.z.data()), g.ox.data(), g.oy.data(),
                         g.oz.data(), kGrid);
    benchmark::DoNotOptimize(g.ox.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(ctransform_rgb_hsv);

void transform_points(benchmark::State& state) {
  Grid g;
  const Imath::M44f m = sl::sl_rotate(sl::sl_translate(Imath::M44f(), {1, 2, 3}), 0.3f, {1, 1, 0});
  for (auto _ : state) {
    sl::transform_points(m, sl::TripleArg::varying(g.x.data(), g.y.data(), g.z.data()), g.ox.data(), g.oy.data(),
                         g.oz.data(), kGrid);
    benchmark::DoNotOptimize(g.ox.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(transform_points);

void match_pattern(benchmark::State& state) {
  const auto re = sl::Regex::compile("^(diffuse|specular)_[0-9]+$");
  for (auto _ : state) benchmark::DoNotOptimize(re->search("specular_12345"));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(match_pattern);

struct Maps {
  std::filesystem::path dir;
  Maps() {
    dir = std::filesystem::temp_directory_path() / "buffy_slmath_bench";
    std::filesystem::create_directories(dir);
    OIIO::ImageBuf checker(OIIO::ImageSpec(512, 512, 3, OIIO::TypeFloat));
    const float a[] = {1, 0.5f, 0.2f}, b[] = {0, 0.1f, 0.3f};
    OIIO::ImageBufAlgo::checker(checker, 32, 32, 1, a, b);
    OIIO::ImageSpec config;
    config.attribute("wrapmodes", "periodic");
    OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, checker, (dir / "c.tx").string(), config);
    OIIO::ImageSpec zs(512, 512, 1, OIIO::TypeFloat);
    Imath::M44f ident;
    zs.attribute("worldtocamera", OIIO::TypeMatrix, &ident[0][0]);
    zs.attribute("worldtoscreen", OIIO::TypeMatrix, &ident[0][0]);
    OIIO::ImageBuf z(zs);
    const float five[] = {5};
    OIIO::ImageBufAlgo::fill(z, five);
    z.write((dir / "z.tif").string());
  }
  ~Maps() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

void texture_color(benchmark::State& state) {
  static Maps maps;
  sl::TextureAccess tex;
  tex.set_search_path(maps.dir.string());
  Grid g;
  for (int i = 0; i < kGrid; ++i) {
    g.x[i] = static_cast<float>(i % 32) / 32;
    g.y[i] = static_cast<float>(i / 32) / 32;
  }
  const float d = static_cast<float>(state.range(0)) / 512.0f, zero = 0;
  float* outs[] = {g.ox.data(), g.oy.data(), g.oz.data()};
  for (auto _ : state) {
    tex.texture("c.tx", {}, sl::FloatArg::varying(g.x.data()), sl::FloatArg::varying(g.y.data()),
                sl::FloatArg::uniform(&d), sl::FloatArg::uniform(&zero), sl::FloatArg::uniform(&zero),
                sl::FloatArg::uniform(&d), 3, outs, kGrid);
    benchmark::DoNotOptimize(g.ox.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(texture_color)->Arg(1)->Arg(16);  // footprint in texels

void shadow_pcf(benchmark::State& state) {
  static Maps maps;
  sl::TextureAccess tex;
  tex.set_search_path(maps.dir.string());
  Grid g;
  for (int i = 0; i < kGrid; ++i) {
    g.x[i] = static_cast<float>(i % 32) / 16 - 1;
    g.y[i] = static_cast<float>(i / 32) / 16 - 1;
    g.z[i] = 10;
  }
  sl::TextureOptions opt;
  opt.samples = static_cast<float>(state.range(0));
  const float d[3] = {0.01f, 0, 0}, e[3] = {0, 0.01f, 0};
  for (auto _ : state) {
    tex.shadow("z.tif", opt, sl::TripleArg::varying(g.x.data(), g.y.data(), g.z.data()), sl::TripleArg::uniform(d),
               sl::TripleArg::uniform(e), Imath::M44f(), g.out.data(), kGrid);
    benchmark::DoNotOptimize(g.out.data());
  }
  state.SetItemsProcessed(state.iterations() * kGrid);
}
BENCHMARK(shadow_pcf)->Arg(16)->Arg(64);

}  // namespace

BENCHMARK_MAIN();
