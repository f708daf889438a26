// Kernels of the mathematical built-ins (RISpec §15.1): elementary functions, min/max/clamp/mix,
// step/smoothstep/filterstep, spline, derivatives, random and the noise family. Heavy math
// (noise, spline, filterstep) is the SoA batch API of slander/src/lib.
#include <algorithm>
#include <cmath>

#include "builtins_common.h"
#include "lib/noise.h"
#include "lib/spline.h"

namespace slander::detail {

const float* grid_du(const Exec& x) { return x.ctx->grid->comp(Global::du, 0); }
const float* grid_dv(const Exec& x) { return x.ctx->grid->comp(Global::dv, 0); }

void deriv_u(const Exec& x, const float* src, float* out) {
  const float* du = grid_du(x);
  int nu = x.nu, nv = x.nv;
  for (int j = 0; j < nv; ++j) {
    const float* r = src + j * nu;
    float* o = out + j * nu;
    const float* d = du + j * nu;
    if (nu < 2) {
      o[0] = 0.0f;
      continue;
    }
    for (int i = 0; i + 1 < nu; ++i) o[i] = d[i] != 0.0f ? (r[i + 1] - r[i]) / d[i] : 0.0f;
    o[nu - 1] = d[nu - 1] != 0.0f ? (r[nu - 1] - r[nu - 2]) / d[nu - 1] : 0.0f;
  }
}

void deriv_v(const Exec& x, const float* src, float* out) {
  const float* dv = grid_dv(x);
  int nu = x.nu, nv = x.nv;
  // A time twin is two grids of nv / 2 rows: no difference across the seam.
  const int rows = x.ctx->grid->twin_time > 0.0f && nv % 2 == 0 ? nv / 2 : nv;
  if (rows < 2) {
    for (int i = 0; i < nu * nv; ++i) out[i] = 0.0f;
    return;
  }
  for (int j = 0; j < nv; ++j) {
    const int jr = j % rows;
    int j0 = j - jr + (jr + 1 < rows ? jr : jr - 1);
    for (int i = 0; i < nu; ++i) {
      int k = j * nu + i;
      float d = dv[k];
      out[k] = d != 0.0f ? (src[(j0 + 1) * nu + i] - src[j0 * nu + i]) / d : 0.0f;
    }
  }
}

namespace {

constexpr float kPi = 3.14159265358979323846f;
float nanf_() { return std::numeric_limits<float>::quiet_NaN(); }

template <auto F>
void k_f1(Exec& x, const Instruction& in) {
  int d = in.args[0], a = in.args[1];
  if (x.v(d)) {
    if (x.v(a)) loop1<true>(x, x.d(d), x.d(a), F);
    else loop1<false>(x, x.d(d), x.d(a), F);
  } else {
    x.d(d)[0] = F(x.d(a)[0]);
  }
  x.count_faults(d, 1);
}

template <auto F>
void k_f2(Exec& x, const Instruction& in) {
  int d = in.args[0], a = in.args[1], b = in.args[2];
  float* dp = x.d(d);
  if (x.v(d)) {
    bool av = x.v(a), bv = x.v(b);
    if (av && bv) loop2<true, true>(x, dp, x.d(a), x.d(b), F);
    else if (av) loop2<true, false>(x, dp, x.d(a), x.d(b), F);
    else if (bv) loop2<false, true>(x, dp, x.d(a), x.d(b), F);
    else loop2<false, false>(x, dp, x.d(a), x.d(b), F);
  } else {
    dp[0] = F(x.d(a)[0], x.d(b)[0]);
  }
  x.count_faults(d, 1);
}

// Component-wise over triples (or floats): float arguments broadcast. NA = argument count.
template <auto F, int NA>
void k_cwise(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  int nc = x.sym(in.args[0]).type.ncomp();
  View a[NA];
  for (int k = 0; k < NA; ++k) {
    a[k] = view(x, in.args[1 + k]);
    if (x.sym(in.args[1 + k]).type.base == BaseType::Float) a[k].cs = 0;
  }
  for_points(x, d.vs != 0, [&](int i) {
    for (int c = 0; c < nc; ++c) {
      if constexpr (NA == 1) d.fr(i, c) = F(a[0].f(i, c));
      else if constexpr (NA == 2) d.fr(i, c) = F(a[0].f(i, c), a[1].f(i, c));
      else d.fr(i, c) = F(a[0].f(i, c), a[1].f(i, c), a[2].f(i, c));
    }
  });
}

template <bool MAX>
void k_minmax(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  int nc = x.sym(in.args[0]).type.ncomp();
  int na = static_cast<int>(in.args.size()) - 1;
  for_points(x, d.vs != 0, [&](int i) {
    for (int c = 0; c < nc; ++c) {
      float r = view(x, in.args[1]).f(i, c);
      for (int k = 2; k <= na; ++k) {
        float v = view(x, in.args[k]).f(i, c);
        r = MAX ? std::max(r, v) : std::min(r, v);
      }
      d.fr(i, c) = r;
    }
  });
}

// ---- derivatives ----
// Du/Dv/Deriv of float or triple operands. A uniform operand has zero derivative.
template <int MODE>  // 0 Du, 1 Dv, 2 Deriv
void k_deriv(Exec& x, const Instruction& in) {
  int d = in.args[0], a = in.args[1];
  int nc = x.sym(d).type.ncomp();
  View dv = view(x, d);
  float* tmp = x.scratch(kScratchDeriv, x.stride);
  float* den = nullptr;
  if (MODE == 2) {
    int b = in.args[2];
    float* t1 = x.scratch(kScratchDerivDenU, x.stride);
    float* t2 = x.scratch(kScratchDerivDenV, x.stride);
    den = x.scratch(kScratchDerivDen, x.stride * 2);
    if (x.v(b)) {
      deriv_u(x, x.d(b), t1);
      deriv_v(x, x.d(b), t2);
    } else {
      std::fill(t1, t1 + x.n, 0.0f);
      std::fill(t2, t2 + x.n, 0.0f);
    }
    std::copy(t1, t1 + x.n, den);
    std::copy(t2, t2 + x.n, den + x.stride);
  }
  for (int c = 0; c < nc; ++c) {
    if (!x.v(a) || !dv.vs) {
      for_points(x, dv.vs != 0, [&](int i) { dv.fr(i, c) = 0.0f; });
      continue;
    }
    const float* src = x.d(a) + c * x.cs(a);
    if (MODE == 0) {
      deriv_u(x, src, tmp);
    } else if (MODE == 1) {
      deriv_v(x, src, tmp);
    } else {
      float* t3 = x.scratch(kScratchDerivV2, x.stride);
      deriv_u(x, src, tmp);
      deriv_v(x, src, t3);
      for (int i = 0; i < x.n; ++i) {
        float du_den = den[i], dv_den = den[x.stride + i];
        tmp[i] = (du_den != 0.0f ? tmp[i] / du_den : 0.0f) + (dv_den != 0.0f ? t3[i] / dv_den : 0.0f);
      }
    }
    for_points(x, true, [&](int i) { dv.fr(i, c) = tmp[i]; });
  }
}

// Dtime: on a time twin (ShadingGrid::twin_time) point i < n/2 and point i + n/2 are one surface
// point twin_time apart, so both get (x[i + n/2] - x[i]) / twin_time. An ordinary grid or a
// uniform operand give 0.
void k_dtime(Exec& x, const Instruction& in) {
  int d = in.args[0], a = in.args[1];
  int nc = x.sym(d).type.ncomp();
  View dv = view(x, d);
  const float dt = x.ctx->grid->twin_time;
  const int h = x.n / 2;
  const bool twin = dt > 0.0f && 2 * h == x.n && x.v(a) && dv.vs;
  for (int c = 0; c < nc; ++c) {
    if (!twin) {
      for_points(x, dv.vs != 0, [&](int i) { dv.fr(i, c) = 0.0f; });
      continue;
    }
    const float* src = x.d(a) + c * x.cs(a);
    for_points(x, true, [&](int i) {
      const int j = i < h ? i : i - h;
      dv.fr(i, c) = (src[j + h] - src[j]) / dt;
    });
  }
}

// ---- noise family ----
template <lib::NoiseKind K, int DIMS, bool PERIODIC>
void k_noise(Exec& x, const Instruction& in) {
  int d = in.args[0];
  lib::NoiseCoords co;
  co.dims = DIMS;
  float periods[4] = {0, 0, 0, 0};
  // argument layout: float: (x) (x y); point: (p) (p t); periods follow
  int a1 = in.args[1];
  bool a1_triple = x.sym(a1).type.is_triple();
  if (a1_triple) {
    co.x = farg(x, a1, 0);
    co.y = farg(x, a1, 1);
    co.z = farg(x, a1, 2);
    if (DIMS == 4) co.w = farg(x, in.args[2]);
  } else {
    co.x = farg(x, a1);
    if (DIMS == 2) co.y = farg(x, in.args[2]);
  }
  if constexpr (PERIODIC) {
    int first = 1 + (DIMS == 2 || DIMS == 4 ? 2 : 1);
    int p1 = in.args[first];
    if (x.sym(p1).type.is_triple()) {
      for (int c = 0; c < 3; ++c) periods[c] = x.d(p1)[c * x.cs(p1)];
      if (DIMS == 4) periods[3] = x.d(in.args[first + 1])[0];
    } else {
      periods[0] = x.d(p1)[0];
      if (DIMS == 2) periods[1] = x.d(in.args[first + 1])[0];
    }
  }
  int n = npts(x, d);
  lib::Mask m = x.v(d) ? lmask(x) : nullptr;
  if (x.sym(d).type.is_triple()) {
    int cs = x.cs(d);
    float* p = x.d(d);
    lib::noise_batch3(K, co, periods, p, p + cs, p + 2 * cs, n, m);
  } else {
    lib::noise_batch(K, co, periods, x.d(d), n, m);
  }
}

void k_random(Exec& x, const Instruction& in) {
  int d = in.args[0];
  std::uint64_t seed = x.ctx && x.ctx->grid ? x.ctx->grid->id : 0;
  std::uint32_t counter = x.random_counter++;
  int n = npts(x, d);
  lib::Mask m = x.v(d) ? lmask(x) : nullptr;
  if (x.sym(d).type.is_triple()) {
    int cs = x.cs(d);
    float* p = x.d(d);
    lib::random_batch3(seed, 0, counter, p, p + cs, p + 2 * cs, n, m);
  } else {
    lib::random_batch(seed, 0, counter, x.d(d), n, m);
  }
}

// ---- spline ----
lib::SplineBasis basis_of(Exec& x, int sym) {
  const std::string& name = sval(x, sym);
  auto b = lib::spline_basis_from_name(name);
  if (!b) {
    report_once(x, "unknown spline basis '" + name + "' (using catmull-rom)");
    return lib::SplineBasis::CatmullRom;
  }
  return *b;
}

template <bool HAS_BASIS, bool ARRAY>
void k_spline(Exec& x, const Instruction& in) {
  int d = in.args[0];
  int k = 1;
  lib::SplineBasis basis = lib::SplineBasis::CatmullRom;
  if (HAS_BASIS) basis = basis_of(x, in.args[k++]);
  lib::FloatArg t = farg(x, in.args[k++]);
  bool triple = x.sym(d).type.is_triple();
  int n = npts(x, d);
  lib::Mask m = x.v(d) ? lmask(x) : nullptr;
  std::vector<lib::FloatArg> fk;
  std::vector<lib::TripleArg> tk;
  if (ARRAY) {
    int arr = in.args[k];
    int len = x.sym(arr).type.array_len;
    for (int e = 0; e < len; ++e) {
      if (triple) tk.push_back(targ(x, arr, e));
      else fk.push_back(farg(x, arr, e));
    }
  } else {
    for (; k < static_cast<int>(in.args.size()); ++k) {
      if (triple) tk.push_back(targ(x, in.args[k]));
      else fk.push_back(farg(x, in.args[k]));
    }
  }
  if (triple) {
    int cs = x.cs(d);
    float* p = x.d(d);
    lib::spline_batch3(basis, t, tk.data(), static_cast<int>(tk.size()), p, p + cs, p + 2 * cs, n, m, fault_sink(x));
  } else {
    lib::spline_batch(basis, t, fk.data(), static_cast<int>(fk.size()), x.d(d), n, m, fault_sink(x));
  }
}

// ---- filterstep ----
lib::FilterKind filter_from_tokens(Exec& x, const Instruction& in, int first, float* width) {
  lib::FilterKind f = lib::FilterKind::CatmullRom;
  for_tokvals(x, in, first, [&](const std::string& name, int val) {
    const Symbol& vs = x.sym(val);
    if ((name == "width" || name == "swidth") && vs.type.base == BaseType::Float) *width = x.d(val)[0];
    if (name == "filter" && vs.type.base == BaseType::String) {
      auto k = lib::filter_kind_from_name(sval(x, val));
      if (k) f = *k;
    }
  });
  return f;
}

void k_filterstep1(Exec& x, const Instruction& in) {
  int d = in.args[0], e = in.args[1], s = in.args[2];
  float width = 1.0f;
  lib::FilterKind f = filter_from_tokens(x, in, 3, &width);
  int n = npts(x, d);
  float* s1 = x.scratch(kScratchFilterLo, x.stride);
  float* s2 = x.scratch(kScratchFilterHi, x.stride);
  if (x.v(s) && x.v(d)) {
    float* du = x.scratch(kScratchFilterDu, x.stride);
    float* dv = x.scratch(kScratchFilterDv, x.stride);
    deriv_u(x, x.d(s), du);
    deriv_v(x, x.d(s), dv);
    const float* gdu = grid_du(x);
    const float* gdv = grid_dv(x);
    for (int i = 0; i < n; ++i) {
      float w = width * (std::fabs(du[i] * gdu[i]) + std::fabs(dv[i] * gdv[i]));
      s1[i] = x.d(s)[i] - 0.5f * w;
      s2[i] = x.d(s)[i] + 0.5f * w;
    }
  } else {
    for (int i = 0; i < n; ++i) s1[i] = s2[i] = x.d(s)[x.v(s) ? i : 0];
  }
  lib::filterstep_batch(farg(x, e), {s1, n > 1 ? 1 : 0}, {s2, n > 1 ? 1 : 0}, f, x.d(d), n,
                        x.v(d) ? lmask(x) : nullptr);
}

void k_filterstep2(Exec& x, const Instruction& in) {
  int d = in.args[0];
  float width = 1.0f;
  lib::FilterKind f = filter_from_tokens(x, in, 4, &width);
  lib::filterstep_batch(farg(x, in.args[1]), farg(x, in.args[2]), farg(x, in.args[3]), f, x.d(d),
                        npts(x, d), x.v(d) ? lmask(x) : nullptr);
}

}  // namespace

void register_math_builtins() {
  register_builtin("radians_ff", &k_f1<([](float a) { return a * (kPi / 180.0f); })>);
  register_builtin("degrees_ff", &k_f1<([](float a) { return a * (180.0f / kPi); })>);
  register_builtin("sin_ff", &k_f1<([](float a) { return std::sin(a); })>);
  register_builtin("cos_ff", &k_f1<([](float a) { return std::cos(a); })>);
  register_builtin("tan_ff", &k_f1<([](float a) { return std::tan(a); })>);
  register_builtin("asin_ff", &k_f1<([](float a) { return a < -1.0f || a > 1.0f ? nanf_() : std::asin(a); })>);
  register_builtin("acos_ff", &k_f1<([](float a) { return a < -1.0f || a > 1.0f ? nanf_() : std::acos(a); })>);
  register_builtin("atan_ff", &k_f1<([](float a) { return std::atan(a); })>);
  register_builtin("atan_fff", &k_f2<([](float y, float xx) { return std::atan2(y, xx); })>);
  register_builtin("pow_fff", &k_f2<([](float a, float b) {
    return (a < 0.0f && b != std::floor(b)) ? nanf_() : std::pow(a, b); })>);
  register_builtin("exp_ff", &k_f1<([](float a) { return std::exp(a); })>);
  register_builtin("sqrt_ff", &k_f1<([](float a) { return a < 0.0f ? nanf_() : std::sqrt(a); })>);
  register_builtin("inversesqrt_ff", &k_f1<([](float a) { return a <= 0.0f ? nanf_() : 1.0f / std::sqrt(a); })>);
  register_builtin("log_ff", &k_f1<([](float a) { return a <= 0.0f ? nanf_() : std::log(a); })>);
  register_builtin("log_fff", &k_f2<([](float a, float b) {
    return (a <= 0.0f || b <= 0.0f || b == 1.0f) ? nanf_() : std::log(a) / std::log(b); })>);
  register_builtin("mod_fff", &k_f2<([](float a, float b) {
    return b == 0.0f ? nanf_() : a - b * std::floor(a / b); })>);
  register_builtin("abs_ff", &k_f1<([](float a) { return std::fabs(a); })>);
  register_builtin("sign_ff", &k_f1<([](float a) { return a > 0.0f ? 1.0f : a < 0.0f ? -1.0f : 0.0f; })>);
  register_builtin("floor_ff", &k_f1<([](float a) { return std::floor(a); })>);
  register_builtin("ceil_ff", &k_f1<([](float a) { return std::ceil(a); })>);
  register_builtin("round_ff", &k_f1<([](float a) { return std::round(a); })>);
  register_builtin("step_fff", &k_f2<([](float e, float v) { return v < e ? 0.0f : 1.0f; })>);
  register_builtin("smoothstep_ffff", &k_cwise<([](float a, float b, float v) { return lib::smoothstep(a, b, v); }), 3>);
  for (const char* t : {"f", "p", "v", "n", "c"}) {
    std::string T(t);
    register_builtin("min_" + T + T + T + "R", &k_minmax<false>);
    register_builtin("max_" + T + T + T + "R", &k_minmax<true>);
    register_builtin("clamp_" + T + T + T + T, &k_cwise<([](float a, float lo, float hi) { return std::min(std::max(a, lo), hi); }), 3>);
    register_builtin("mix_" + T + T + T + "f", &k_cwise<([](float a, float b, float t) { return a * (1.0f - t) + b * t; }), 3>);
  }
  // Component-wise forms on triples (builtins.def: the classic compilers' overloads).
  for (const char* t : {"c", "p", "v", "n"}) {
    std::string T(t);
    register_builtin("mix_" + T + T + T + T, &k_cwise<([](float a, float b, float w) { return a * (1.0f - w) + b * w; }), 3>);
    register_builtin("abs_" + T + T, &k_cwise<([](float a) { return std::fabs(a); }), 1>);
  }
  for (const char* t : {"c", "p", "v"}) {
    std::string T(t);
    register_builtin("pow_" + T + T + T, &k_cwise<([](float a, float b) {
      return (a < 0.0f && b != std::floor(b)) ? nanf_() : std::pow(a, b); }), 2>);
    register_builtin("floor_" + T + T, &k_cwise<([](float a) { return std::floor(a); }), 1>);
    register_builtin("ceil_" + T + T, &k_cwise<([](float a) { return std::ceil(a); }), 1>);
    register_builtin("sign_" + T + T, &k_cwise<([](float a) { return a > 0.0f ? 1.0f : a < 0.0f ? -1.0f : 0.0f; }), 1>);
    register_builtin("mod_" + T + T + T, &k_cwise<([](float a, float b) {
      return b == 0.0f ? nanf_() : a - b * std::floor(a / b); }), 2>);
  }
  for (const char* t : {"c", "p"}) {
    std::string T(t);
    register_builtin("round_" + T + T, &k_cwise<([](float a) { return std::round(a); }), 1>);
  }
  register_builtin("sqrt_cc", &k_cwise<([](float a) { return a < 0.0f ? nanf_() : std::sqrt(a); }), 1>);
  register_builtin("exp_cc", &k_cwise<([](float a) { return std::exp(a); }), 1>);
  register_builtin("log_cc", &k_cwise<([](float a) { return a <= 0.0f ? nanf_() : std::log(a); }), 1>);
  register_builtin("step_ccc", &k_cwise<([](float e, float v) { return v < e ? 0.0f : 1.0f; }), 2>);
  register_builtin("smoothstep_cccc", &k_cwise<([](float a, float b, float v) { return lib::smoothstep(a, b, v); }), 3>);
  register_builtin("filterstep_fffV", &k_filterstep1);
  register_builtin("filterstep_ffffV", &k_filterstep2);
  for (const char* t : {"f", "c", "p", "v"}) {
    std::string T(t);
    register_builtin("spline_" + T + "f" + T + T + T + T + "R", &k_spline<false, false>);
    register_builtin("spline_" + T + "sf" + T + T + T + T + "R", &k_spline<true, false>);
    register_builtin("spline_" + T + "fA" + T, &k_spline<false, true>);
    register_builtin("spline_" + T + "sfA" + T, &k_spline<true, true>);
  }
  // spline rows with float knots are "fffff+" (value + 4 knots)
  register_builtin("spline_ffffffR", &k_spline<false, false>);
  register_builtin("spline_fsfffffR", &k_spline<true, false>);
  for (const char* sig : {"ff", "cc", "vp", "vv"}) {
    std::string s(sig);
    register_builtin("Du_" + s, &k_deriv<0>);
    register_builtin("Dv_" + s, &k_deriv<1>);
    register_builtin("Deriv_" + s + "f", &k_deriv<2>);
    register_builtin("Dtime_" + s, &k_dtime);
  }
  register_builtin("random_f", &k_random);
  register_builtin("random_c", &k_random);
  register_builtin("random_p", &k_random);
  using NK = lib::NoiseKind;
  for (const char* r : {"f", "c", "p", "v"}) {
    std::string R(r);
    register_builtin("noise_" + R + "f", &k_noise<NK::Noise, 1, false>);
    register_builtin("noise_" + R + "ff", &k_noise<NK::Noise, 2, false>);
    register_builtin("noise_" + R + "p", &k_noise<NK::Noise, 3, false>);
    register_builtin("noise_" + R + "pf", &k_noise<NK::Noise, 4, false>);
    register_builtin("pnoise_" + R + "ff", &k_noise<NK::PNoise, 1, true>);
    register_builtin("pnoise_" + R + "ffff", &k_noise<NK::PNoise, 2, true>);
    register_builtin("pnoise_" + R + "pp", &k_noise<NK::PNoise, 3, true>);
    register_builtin("pnoise_" + R + "pfpf", &k_noise<NK::PNoise, 4, true>);
    register_builtin("cellnoise_" + R + "f", &k_noise<NK::CellNoise, 1, false>);
    register_builtin("cellnoise_" + R + "ff", &k_noise<NK::CellNoise, 2, false>);
    register_builtin("cellnoise_" + R + "p", &k_noise<NK::CellNoise, 3, false>);
    register_builtin("cellnoise_" + R + "pf", &k_noise<NK::CellNoise, 4, false>);
  }
}

}  // namespace slander::detail
