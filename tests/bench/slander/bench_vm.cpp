// slander benchmark: points shaded per second by the VM for plastic (with an ambient and a
// distant light), a 6-octave turbulence and a marble, on 64-, 256- and 1024-point grids, beside
// the same shaders written as plain C++ loops over the grid. Prints a table; never asserts on
// time. Times are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), not wall time, so that a
// loaded machine disturbs the figures less.
//
//   bench_slander                      the table
//   bench_slander SHADER POINTS REPS   REPS runs of the VM, then REPS of the C++ loop, untimed
//                                      (for callgrind: --toggle-collect='*run_surface*' and
//                                      --toggle-collect='*cpp_<shader>*' give the instruction counts)
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include "giles/compiler.h"
#include "lib/noise.h"
#include "lib/spline.h"
#include "slander/program.h"
#include "slander/shading_engine.h"

using namespace slander;
using V3 = Imath::V3f;

namespace {

const char* kPlastic = R"(surface plastic(float Ka = 1; float Kd = .5; float Ks = .5; float roughness = .1;
                          color specularcolor = 1;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Cs * (Ka * ambient() + Kd * diffuse(Nf)) + specularcolor * Ks * specular(Nf, V, roughness));
})";

const char* kTurb = R"(surface turb6(float octaves = 6)
{
    float mag = 0, freq = 1, i;
    for (i = 0; i < octaves; i += 1) {
        mag += abs(noise(P * freq) - 0.5) / freq;
        freq *= 2;
    }
    Ci = mag;
    Oi = 1;
})";

const char* kMarble = R"(surface marble(color a = color(0.9, 0.9, 0.85); color b = color(0.3, 0.3, 0.35))
{
    point PP = P * 4;
    float t = 0, f = 1, i;
    for (i = 0; i < 4; i += 1) {
        t += abs(noise(PP * f) - 0.5) / f;
        f *= 2;
    }
    float x = 0.5 + 0.5 * sin(xcomp(PP) * 2 + t * 6);
    Ci = spline(x, a, a, b, a, b, b);
    Oi = 1;
})";

const char* kAmbient = "SLC 1\nlight amb\nparam uniform float intensity 0.1\nglobal varying color Cl\n.code\n.main\nmov Cl intensity\n";
const char* kDistant =
    "SLC 1\nlight dist\nparam uniform float intensity 1\nparam uniform vector direction 0.3 -0.4 1\n"
    "global varying color Cl\nconst uniform float $0 0\n.code\n.main\nsolar_cone direction $0 2\nmov Cl intensity\n";

void fill(ShadingGrid& g) {
  int n = g.nu();
  for (int j = 0; j < g.nv(); ++j)
    for (int i = 0; i < n; ++i) {
      int k = j * n + i;
      float u = static_cast<float>(i) / (n - 1), v = static_cast<float>(j) / (g.nv() - 1);
      g.set(Global::P, k, u - 0.5f, 0.5f - v, 1.0f);
      g.set(Global::I, k, u - 0.5f, 0.5f - v, 1.0f);
      g.set(Global::N, k, 0, 0, -1);
      g.set(Global::Ng, k, 0, 0, -1);
      g.set(Global::u, k, u);
      g.set(Global::v, k, v);
      g.set(Global::s, k, u);
      g.set(Global::t, k, v);
      g.set(Global::du, k, 1.0f / (n - 1));
      g.set(Global::dv, k, 1.0f / (g.nv() - 1));
    }
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU seconds per call of f: the best of 5 batches of at least 0.05 s each (the minimum is the
// least disturbed by other processes sharing the caches and cores).
double measure(const std::function<void()>& f) {
  f();  // warm up
  double best = 1e30;
  for (int batch = 0; batch < 5; ++batch) {
    int reps = 0;
    double t0 = cpu_seconds(), el = 0;
    while (el < 0.05) {
      f();
      ++reps;
      el = cpu_seconds() - t0;
    }
    best = std::min(best, el / reps);
  }
  return best;
}

V3 normalize(const V3& v) {
  float l = v.length();
  return l > 0 ? v / l : V3(0);
}

// ---- the same shaders as plain C++ loops over the grid ----
void cpp_plastic(ShadingGrid& g) {
  const V3 ldir = normalize(V3(0.3f, -0.4f, 1.0f));
  int n = g.npoints();
  for (int i = 0; i < n; ++i) {
    V3 N(g.comp(Global::N, 0)[i], g.comp(Global::N, 1)[i], g.comp(Global::N, 2)[i]);
    V3 I(g.comp(Global::I, 0)[i], g.comp(Global::I, 1)[i], g.comp(Global::I, 2)[i]);
    V3 Ng(g.comp(Global::Ng, 0)[i], g.comp(Global::Ng, 1)[i], g.comp(Global::Ng, 2)[i]);
    V3 Nf = normalize(N);
    if ((-I).dot(Ng) < 0) Nf = -Nf;
    V3 V = -normalize(I);
    V3 L = -ldir;
    float nd = L.dot(Nf);
    float diff = nd > 0 ? nd : 0;
    float spec = 0;
    if (nd > 0) {
      V3 H = normalize(L + V);
      spec = std::pow(std::max(0.0f, Nf.dot(H)), 1.0f / 0.1f);
    }
    for (int c = 0; c < 3; ++c) {
      float cs = g.comp(Global::Cs, c)[i], os = g.comp(Global::Os, c)[i];
      g.comp(Global::Ci, c)[i] = os * (cs * (1.0f * 0.1f + 0.5f * diff) + 1.0f * 0.5f * spec);
      g.comp(Global::Oi, c)[i] = os;
    }
  }
}

void cpp_turb(ShadingGrid& g) {
  int n = g.npoints();
  for (int i = 0; i < n; ++i) {
    V3 P(g.comp(Global::P, 0)[i], g.comp(Global::P, 1)[i], g.comp(Global::P, 2)[i]);
    float mag = 0, freq = 1;
    for (int k = 0; k < 6; ++k) {
      mag += std::fabs(lib::noise(P * freq) - 0.5f) / freq;
      freq *= 2;
    }
    for (int c = 0; c < 3; ++c) g.comp(Global::Ci, c)[i] = mag;
  }
}

void cpp_marble(ShadingGrid& g) {
  int n = g.npoints();
  V3 a(0.9f, 0.9f, 0.85f), b(0.3f, 0.3f, 0.35f);
  V3 knots[6] = {a, a, b, a, b, b};
  for (int i = 0; i < n; ++i) {
    V3 PP = V3(g.comp(Global::P, 0)[i], g.comp(Global::P, 1)[i], g.comp(Global::P, 2)[i]) * 4.0f;
    float t = 0, f = 1;
    for (int k = 0; k < 4; ++k) {
      t += std::fabs(lib::noise(PP * f) - 0.5f) / f;
      f *= 2;
    }
    float x = 0.5f + 0.5f * std::sin(PP.x * 2 + t * 6);
    V3 c = lib::spline(lib::SplineBasis::CatmullRom, x, knots, 6);
    for (int k = 0; k < 3; ++k) g.comp(Global::Ci, k)[i] = c[k];
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Fixed-repetition mode (for callgrind): one shader, one grid size, REPS runs of each side.
  const char* only = argc > 3 ? argv[1] : nullptr;
  int only_points = argc > 3 ? std::atoi(argv[2]) : 0, fixed_reps = argc > 3 ? std::atoi(argv[3]) : 0;
  CollectingSink sink;
  giles::Compiler comp;
  struct Case {
    const char* name;
    const char* src;
    void (*cpp)(ShadingGrid&);
  } cases[] = {{"plastic", kPlastic, cpp_plastic}, {"turbulence6", kTurb, cpp_turb}, {"marble", kMarble, cpp_marble}};
  auto amb = load_slc_text(kAmbient, "amb", sink), dist = load_slc_text(kDistant, "dist", sink);
  if (!amb || !dist) {
    std::fprintf(stderr, "%s", sink.text().c_str());
    return 1;
  }
  ShaderInstance la(amb), ld(dist);
  if (!only) std::printf("%-12s %6s %16s %16s %8s\n", "shader", "points", "VM points/s", "C++ points/s", "VM/C++");
  for (const auto& c : cases) {
    if (only && std::strcmp(only, c.name) != 0) continue;
    giles::Result r = comp.compile_buffer(c.src, std::string(c.name) + ".sl");
    if (!r.ok) {
      std::fprintf(stderr, "%s", r.diagnostics_text().c_str());
      return 1;
    }
    auto prog = load_slc_text(r.slc, c.name, sink);
    if (!prog) {
      std::fprintf(stderr, "%s", sink.text().c_str());
      return 1;
    }
    ShaderInstance inst(prog);
    ShaderGroup grp;
    grp.surface = &inst;
    grp.lights = {&la, &ld};
    for (int side : {8, 16, 32}) {
      if (only && side * side != only_points) continue;
      ShadingGrid g(side, side);
      fill(g);
      ShadingEngine e(nullptr, &sink);
      if (only) {
        for (int k = 0; k < fixed_reps; ++k) e.run_surface(g, grp);
        for (int k = 0; k < fixed_reps; ++k) c.cpp(g);
        continue;
      }
      double tvm = measure([&] { e.run_surface(g, grp); });
      double tcpp = measure([&] { c.cpp(g); });
      int n = side * side;
      std::printf("%-12s %6d %16.0f %16.0f %8.2f\n", c.name, n, n / tvm, n / tcpp, tvm / tcpp);
    }
  }
  return 0;
}
