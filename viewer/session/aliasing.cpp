// The aliasing analysis (aliasing.h): local frequency from SL's micropolygon changes, the raster
// mapping, and the grid's power spectrum through FFTW (opened on first use: only the aliasing
// analysis needs it, so no other `buffy` process loads it).
#include "viewer/aliasing.h"

#include <fftw3.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "buffy/lazy_library.h"

namespace buffy::viewer {

namespace {

constexpr int kWindow = 2;  // the estimate's window: (2 * kWindow + 1)² points
constexpr double kTwoPi = 6.283185307179586;

struct Vec2 {
  double x = 0, y = 0;
};

// The raster step of one micropolygon along u and v at point (i, j) (forward, backward at the
// last row/column); false where the raster mapping is unknown or not finite.
bool raster_steps(const GridValues& g, int i, int j, Vec2& ru, Vec2& rv) {
  if (g.raster.size() < std::size_t(g.npoints()) * 2 || g.nu < 2 || g.nv < 2) return false;
  auto at = [&](int a, int b) {
    return Vec2{g.raster[std::size_t(b * g.nu + a) * 2],
                g.raster[std::size_t(b * g.nu + a) * 2 + 1]};
  };
  const int i0 = i + 1 < g.nu ? i : i - 1, j0 = j + 1 < g.nv ? j : j - 1;
  const Vec2 p = at(i0, j), pu = at(i0 + 1, j), q = at(i, j0), pv = at(i, j0 + 1);
  ru = {pu.x - p.x, pu.y - p.y};
  rv = {pv.x - q.x, pv.y - q.y};
  return std::isfinite(ru.x) && std::isfinite(ru.y) && std::isfinite(rv.x) && std::isfinite(rv.y);
}

// Solves J^T w = k with J = [ru rv] (columns); false when J is singular.
bool solve_transposed(const Vec2& ru, const Vec2& rv, const Vec2& k, Vec2& w) {
  const double det = ru.x * rv.y - ru.y * rv.x;
  if (!(std::fabs(det) > 1e-12)) return false;
  w.x = (k.x * rv.y - ru.y * k.y) / det;
  w.y = (ru.x * k.y - rv.x * k.x) / det;
  return true;
}

float channel_value(const GridValues* g, int p, int c) {
  if (!g || g->data.empty()) return 0.0f;
  const int point = g->npoints() == 1 ? 0 : p;
  return g->value(point, std::min(c, g->channels - 1));
}

// One channel of one grid: the per-point estimates, merged into `out` where this channel's
// ratio is the largest so far.
void analyse_channel(const AliasInput& in, int c, PixelSampling sampling, AliasGrid& out,
                     std::vector<float>& best) {
  const GridValues& g = *in.values;
  const int nu = g.nu, nv = g.nv, n = g.npoints();
  std::vector<double> yu(static_cast<std::size_t>(n)), yv(static_cast<std::size_t>(n));
  double scale = 0.0;
  for (int p = 0; p < n; ++p) {
    yu[std::size_t(p)] = channel_value(in.change_u, p, c);
    yv[std::size_t(p)] = channel_value(in.change_v, p, c);
    const float v = g.value(p, c);
    if (std::isfinite(v)) scale = std::max(scale, double(std::fabs(v)));
  }
  // Changes below float resolution of the values are quantisation, not signal.
  const double floor2 = std::pow(scale * 4e-6, 2.0);
  auto active = [&](int i, int j) {
    return g.is_active(j * nu + i) && std::isfinite(g.value(j * nu + i, c));
  };
  auto Y = [&](const std::vector<double>& y, int i, int j) { return y[std::size_t(j * nu + i)]; };
  const double nyq_x = sampling.x * 0.5, nyq_y = sampling.y * 0.5;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int p = j * nu + i;
      const float du_change = float(std::fabs(yu[std::size_t(p)])),
                  dv_change = float(std::fabs(yv[std::size_t(p)]));
      out.change_u[std::size_t(p)] = std::max(out.change_u[std::size_t(p)], du_change);
      out.change_v[std::size_t(p)] = std::max(out.change_v[std::size_t(p)], dv_change);
      if (!active(i, j)) continue;
      // Along u: y_n = change from n to n+1, n in [1, nu-3] so that y_{n-1}, y_{n+1} exist.
      double num_u = 0, den_u = 0, num_v = 0, den_v = 0, cross = 0;
      int terms_u = 0, terms_v = 0;
      for (int m = std::max(0, j - kWindow); m <= std::min(nv - 1, j + kWindow); ++m)
        for (int k = std::max(0, i - kWindow); k <= std::min(nu - 1, i + kWindow); ++k) {
          if (k >= 1 && k + 2 < nu && active(k - 1, m) && active(k, m) && active(k + 1, m) &&
              active(k + 2, m)) {
            const double y = Y(yu, k, m);
            num_u += y * (Y(yu, k - 1, m) + Y(yu, k + 1, m));
            den_u += 2.0 * y * y;
            ++terms_u;
          }
          if (m >= 1 && m + 2 < nv && active(k, m - 1) && active(k, m) && active(k, m + 1) &&
              active(k, m + 2)) {
            const double y = Y(yv, k, m);
            num_v += y * (Y(yv, k, m - 1) + Y(yv, k, m + 1));
            den_v += 2.0 * y * y;
            ++terms_v;
          }
          if (k >= 1 && k + 1 < nu && m >= 1 && m + 1 < nv && active(k - 1, m) &&
              active(k + 1, m) && active(k, m - 1) && active(k, m + 1))
            cross += (Y(yu, k - 1, m) + Y(yu, k, m)) * (Y(yv, k, m - 1) + Y(yv, k, m));
        }
      if (terms_u == 0 || terms_v == 0) continue;
      Vec2 ru, rv;
      if (!raster_steps(g, i, j, ru, rv)) continue;
      auto omega = [&](double num, double den, int terms) {
        if (den <= 2.0 * floor2 * terms) return 0.0;  // flat along this axis
        return std::acos(std::clamp(num / den, -1.0, 1.0));
      };
      const Vec2 k{omega(num_u, den_u, terms_u) / kTwoPi,
                   (cross < 0 ? -1.0 : 1.0) * omega(num_v, den_v, terms_v) / kTwoPi};
      Vec2 w, grad;
      if (!solve_transposed(ru, rv, k, w)) continue;
      solve_transposed(ru, rv, Vec2{yu[std::size_t(p)], yv[std::size_t(p)]}, grad);
      const double ratio = std::max(std::fabs(w.x) / nyq_x, std::fabs(w.y) / nyq_y);
      out.change_pixel[std::size_t(p)] =
          std::max(out.change_pixel[std::size_t(p)], float(std::hypot(grad.x, grad.y)));
      std::uint8_t flags = kAliasMeasured;
      if (ratio > 1.0) flags |= kAliasAliasing;
      const double grid_nyquist = 0.5 / std::max(std::hypot(ru.x, ru.y), std::hypot(rv.x, rv.y));
      if (grid_nyquist < std::min(nyq_x, nyq_y)) flags |= kAliasGridLimited;
      if (ratio <= best[std::size_t(p)] && (out.flags[std::size_t(p)] & kAliasMeasured)) continue;
      best[std::size_t(p)] = float(ratio);
      out.ratio[std::size_t(p)] = float(ratio);
      out.ku[std::size_t(p)] = float(k.x);
      out.kv[std::size_t(p)] = float(k.y);
      out.frequency[std::size_t(p)] = float(std::hypot(w.x, w.y));
      out.flags[std::size_t(p)] = flags;
    }
}

int pow2_at_least(int n) {
  int s = 1;
  while (s < n) s *= 2;
  return s;
}

// The FFTW functions used here, from libfftw3 opened on first use.
struct Fftw {
  decltype(&::fftw_alloc_real) alloc_real = nullptr;
  decltype(&::fftw_alloc_complex) alloc_complex = nullptr;
  decltype(&::fftw_plan_dft_r2c_2d) plan_dft_r2c_2d = nullptr;
  decltype(&::fftw_execute) execute = nullptr;
  decltype(&::fftw_destroy_plan) destroy_plan = nullptr;
  decltype(&::fftw_free) free = nullptr;
};

// Null (the reason in `error`) when libfftw3 cannot be loaded.
const Fftw* fftw(std::string& error) {
  static buffy::LazyLibrary lib("FFTW", {"libfftw3.so.3"});
  static std::string load_error;
  static const Fftw* const f = []() -> const Fftw* {
    static Fftw t;
    auto get = [](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(lib.symbol(name, &load_error));
      return fn != nullptr;
    };
    const bool ok = get(t.alloc_real, "fftw_alloc_real") && get(t.alloc_complex, "fftw_alloc_complex") &&
                    get(t.plan_dft_r2c_2d, "fftw_plan_dft_r2c_2d") && get(t.execute, "fftw_execute") &&
                    get(t.destroy_plan, "fftw_destroy_plan") && get(t.free, "fftw_free");
    return ok ? &t : nullptr;
  }();
  if (!f) error = load_error;
  return f;
}

struct FftwPlan {
  const Fftw& fftw;
  int size = 0;
  double* in = nullptr;
  fftw_complex* out = nullptr;
  fftw_plan plan = nullptr;
  FftwPlan(const Fftw& f, int s) : fftw(f), size(s) {
    in = fftw.alloc_real(std::size_t(s) * s);
    out = fftw.alloc_complex(std::size_t(s) * (s / 2 + 1));
    plan = fftw.plan_dft_r2c_2d(s, s, in, out, FFTW_ESTIMATE);
  }
  ~FftwPlan() {
    if (plan) fftw.destroy_plan(plan);
    fftw.free(in);
    fftw.free(out);
  }
  FftwPlan(const FftwPlan&) = delete;
  FftwPlan& operator=(const FftwPlan&) = delete;
};

// The mean raster steps of a grid (over points with a finite mapping).
bool mean_steps(const GridValues& g, Vec2& ru, Vec2& rv) {
  ru = rv = {};
  int count = 0;
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      Vec2 a, b;
      if (!raster_steps(g, i, j, a, b)) continue;
      ru.x += a.x, ru.y += a.y, rv.x += b.x, rv.y += b.y;
      ++count;
    }
  if (count == 0) return false;
  ru.x /= count, ru.y /= count, rv.x /= count, rv.y /= count;
  return true;
}

// Adds one grid's power spectrum (every channel) into `power` (size × size, DC centred); the
// power outside the pixel Nyquist limit goes to `beyond`.
void add_spectrum(const GridValues& g, FftwPlan& fft, PixelSampling sampling,
                  std::vector<double>& power, double& total, double& beyond) {
  const int S = fft.size;
  const int nu = std::min(g.nu, S), nv = std::min(g.nv, S);
  Vec2 ru, rv;
  const bool has_steps = mean_steps(g, ru, rv);
  for (int c = 0; c < g.channels; ++c) {
    double mean = 0;
    int count = 0;
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const int p = j * g.nu + i;
        const float v = g.value(p, c);
        if (g.is_active(p) && std::isfinite(v)) mean += v, ++count;
      }
    if (count == 0) continue;
    mean /= count;
    std::fill(fft.in, fft.in + std::size_t(S) * S, 0.0);
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const int p = j * g.nu + i;
        const float v = g.value(p, c);
        if (!g.is_active(p) || !std::isfinite(v)) continue;
        const double wu = std::pow(std::sin(3.141592653589793 * (i + 0.5) / nu), 2.0);
        const double wv = std::pow(std::sin(3.141592653589793 * (j + 0.5) / nv), 2.0);
        fft.in[std::size_t(j) * S + i] = (v - mean) * wu * wv;
      }
    fft.fftw.execute(fft.plan);
    const int half = S / 2 + 1;
    for (int y = 0; y < S; ++y)
      for (int x = 0; x < S; ++x) {
        const int fu = x - S / 2, fv = y - S / 2;
        int a = (fv + S) % S, b = (fu + S) % S;
        if (b >= half) a = (S - a) % S, b = S - b;  // Hermitian symmetry of a real input
        const fftw_complex& z = fft.out[std::size_t(a) * half + b];
        const double pw = z[0] * z[0] + z[1] * z[1];
        power[std::size_t(y) * S + x] += pw;
        if (fu == 0 && fv == 0) continue;
        total += pw;
        Vec2 w;
        if (has_steps && solve_transposed(ru, rv, Vec2{double(fu) / S, double(fv) / S}, w) &&
            (std::fabs(w.x) > sampling.x * 0.5 || std::fabs(w.y) > sampling.y * 0.5))
          beyond += pw;
      }
  }
}

}  // namespace

bool analyse_aliasing(std::span<const AliasInput> grids, PixelSampling sampling, int spectrum_grid,
                      AliasReport& out, std::string& error) {
  out.grids.clear();
  out.stats = AliasStats{};
  out.spectrum = AliasSpectrum{};
  sampling.x = std::max(sampling.x, 1.0f);
  sampling.y = std::max(sampling.y, 1.0f);
  out.sampling = sampling;
  out.channels = grids.empty() || !grids[0].values ? 1 : grids[0].values->channels;
  for (std::size_t gi = 0; gi < grids.size(); ++gi) {
    const AliasInput& in = grids[gi];
    if (!in.values) {
      error = fmt::format("grid {}: no values", gi);
      return false;
    }
    for (const GridValues* d : {in.change_u, in.change_v})
      if (d && d->npoints() != 1 &&
          (d->npoints() != in.values->npoints() || d->channels != in.values->channels)) {
        error = fmt::format(
            "grid {}: the derivatives ({}x{}x{}) do not match the values ({}x{}x{})", gi, d->nu,
            d->nv, d->channels, in.values->nu, in.values->nv, in.values->channels);
        return false;
      }
  }
  AliasStats& st = out.stats;
  st.pixel_nyquist_x = sampling.x * 0.5;
  st.pixel_nyquist_y = sampling.y * 0.5;
  st.grid_nyquist = 0.0;
  bool first_nyquist = true;
  double sum_u = 0, sum_v = 0, sum_px = 0;
  for (const AliasInput& in : grids) {
    const GridValues& g = *in.values;
    AliasGrid a;
    a.nu = g.nu, a.nv = g.nv;
    const std::size_t n = std::size_t(g.npoints());
    for (auto* v :
         {&a.change_u, &a.change_v, &a.change_pixel, &a.ku, &a.kv, &a.frequency, &a.ratio})
      v->assign(n, 0.0f);
    a.flags.assign(n, 0);
    a.active = g.active;
    a.raster = g.raster;
    std::vector<float> best(n, -1.0f);
    for (int c = 0; c < g.channels; ++c) analyse_channel(in, c, sampling, a, best);
    for (std::size_t p = 0; p < n; ++p) {
      if (!g.is_active(int(p))) continue;
      ++st.points;
      st.max_change_u = std::max(st.max_change_u, double(a.change_u[p]));
      st.max_change_v = std::max(st.max_change_v, double(a.change_v[p]));
      sum_u += a.change_u[p], sum_v += a.change_v[p];
      if (!(a.flags[p] & kAliasMeasured)) continue;
      ++st.measured;
      sum_px += a.change_pixel[p];
      st.max_change_pixel = std::max(st.max_change_pixel, double(a.change_pixel[p]));
      if (a.flags[p] & kAliasAliasing) ++st.aliasing;
      if (a.flags[p] & kAliasGridLimited) ++st.grid_limited;
      st.max_frequency = std::max(st.max_frequency, double(a.frequency[p]));
      st.max_ratio = std::max(st.max_ratio, double(a.ratio[p]));
      Vec2 ru, rv;
      const int i = int(p) % g.nu, j = int(p) / g.nu;
      if (raster_steps(g, i, j, ru, rv)) {
        const double nyq = 0.5 / std::max(std::hypot(ru.x, ru.y), std::hypot(rv.x, rv.y));
        st.grid_nyquist = first_nyquist ? nyq : std::min(st.grid_nyquist, nyq);
        first_nyquist = false;
        // The point's share of the object's raster area (trapezoidal weights: a grid's edge
        // points are shared with its neighbour), so the fraction does not depend on the dicing.
        const double w =
            (i == 0 || i == g.nu - 1 ? 0.5 : 1.0) * (j == 0 || j == g.nv - 1 ? 0.5 : 1.0);
        const double area = w * std::fabs(ru.x * rv.y - ru.y * rv.x);
        st.measured_area += area;
        if (a.flags[p] & kAliasAliasing) st.aliasing_area += area;
      }
    }
    out.grids.push_back(std::move(a));
  }
  if (st.points)
    st.mean_change_u = sum_u / double(st.points), st.mean_change_v = sum_v / double(st.points);
  if (st.measured) {
    st.mean_change_pixel = sum_px / double(st.measured);
    st.fraction = st.measured_area > 0 ? st.aliasing_area / st.measured_area
                                       : double(st.aliasing) / double(st.measured);
  }

  // The spectrum of one grid, or of all of them (powers summed).
  if (grids.empty()) return true;
  if (spectrum_grid >= int(grids.size())) spectrum_grid = -1;
  int largest = 2;
  for (std::size_t gi = 0; gi < grids.size(); ++gi)
    if (spectrum_grid < 0 || int(gi) == spectrum_grid)
      largest = std::max({largest, grids[gi].values->nu, grids[gi].values->nv});
  const int S = std::clamp(pow2_at_least(largest), 64, 512);
  AliasSpectrum& sp = out.spectrum;
  sp.size = S;
  sp.grid = spectrum_grid;
  std::vector<double> power(std::size_t(S) * S, 0.0);
  double total = 0, beyond = 0;
  const Fftw* fftw_lib = fftw(error);
  if (!fftw_lib) return false;
  FftwPlan fft(*fftw_lib, S);
  Vec2 mru, mrv;
  int with_steps = 0;
  for (std::size_t gi = 0; gi < grids.size(); ++gi) {
    if (spectrum_grid >= 0 && int(gi) != spectrum_grid) continue;
    const GridValues& g = *grids[gi].values;
    add_spectrum(g, fft, sampling, power, total, beyond);
    Vec2 ru, rv;
    if (mean_steps(g, ru, rv)) {
      mru.x += ru.x, mru.y += ru.y, mrv.x += rv.x, mrv.y += rv.y;
      ++with_steps;
    }
  }
  sp.power.assign(power.begin(), power.end());
  sp.power_beyond = total > 0 ? beyond / total : 0.0;
  if (with_steps > 0) {
    mru.x /= with_steps, mru.y /= with_steps, mrv.x /= with_steps, mrv.y /= with_steps;
    const double hx = sampling.x * 0.5, hy = sampling.y * 0.5;
    const Vec2 corners[4] = {{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}};
    for (int k = 0; k < 4; ++k) {  // k = J^T w
      sp.limit[std::size_t(k) * 2] = float(mru.x * corners[k].x + mru.y * corners[k].y);
      sp.limit[std::size_t(k) * 2 + 1] = float(mrv.x * corners[k].x + mrv.y * corners[k].y);
    }
    sp.has_limit = true;
  }
  return true;
}

namespace {

void put(RgbaImage& img, int x, int y, const std::uint8_t rgb[3]) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* o = img.at(x, y);
  o[0] = rgb[0], o[1] = rgb[1], o[2] = rgb[2], o[3] = 255;
}

// Black → purple → orange → pale yellow (a magma-like ramp), t in [0, 1].
void ramp(double t, std::uint8_t out[3]) {
  static const double stops[4][3] = {{0, 0, 4}, {90, 22, 120}, {225, 85, 55}, {252, 250, 190}};
  t = std::clamp(t, 0.0, 1.0) * 3.0;
  const int k = std::min(int(t), 2);
  const double f = t - k;
  for (int c = 0; c < 3; ++c)
    out[c] = std::uint8_t(std::lround(stops[k][c] + (stops[k + 1][c] - stops[k][c]) * f));
}

}  // namespace

RgbaImage spectrum_image(const AliasSpectrum& sp, int pixels) {
  RgbaImage img;
  pixels = std::max(pixels, 8);
  img.resize(pixels, pixels);
  if (sp.size <= 0 || sp.power.size() != std::size_t(sp.size) * sp.size) return img;
  const int S = sp.size;
  double peak = 0;
  for (float p : sp.power) peak = std::max(peak, double(p));
  const double top = std::log10(std::max(peak, 1e-30)), decades = 6.0;
  for (int y = 0; y < pixels; ++y)
    for (int x = 0; x < pixels; ++x) {
      const int bx = std::min(S - 1, x * S / pixels), by = std::min(S - 1, y * S / pixels);
      const double p = sp.power[std::size_t(by) * S + bx];
      std::uint8_t rgb[3];
      ramp(peak > 0 ? (std::log10(std::max(p, 1e-300)) - (top - decades)) / decades : 0.0, rgb);
      put(img, x, y, rgb);
    }
  // Frequency (cycles per micropolygon) → image pixel.
  auto to_px = [&](double k) { return (k + 0.5) * pixels; };
  const std::uint8_t grey[3] = {90, 96, 110}, cyan[3] = {60, 220, 240}, yellow[3] = {255, 230, 40};
  const int mid = int(to_px(0.0));
  for (int t = 0; t < pixels; t += 4) put(img, mid, t, grey), put(img, t, mid, grey);
  for (int t = 0; t < pixels; ++t)  // the grid's own Nyquist limit: ±0.5 cycles per micropolygon
    for (int d = 0; d < 2; ++d)
      put(img, t, d, cyan), put(img, t, pixels - 1 - d, cyan), put(img, d, t, cyan),
          put(img, pixels - 1 - d, t, cyan);
  if (sp.has_limit)
    for (int e = 0; e < 4; ++e) {
      const double ax = to_px(sp.limit[std::size_t(e) * 2]),
                   ay = to_px(sp.limit[std::size_t(e) * 2 + 1]);
      const double bx = to_px(sp.limit[std::size_t((e + 1) % 4) * 2]),
                   by = to_px(sp.limit[std::size_t((e + 1) % 4) * 2 + 1]);
      const int steps = int(std::min(1e5, std::hypot(bx - ax, by - ay) * 2 + 2));
      for (int s = 0; s <= steps; ++s) {
        const double f = double(s) / steps;
        const int x = int(std::floor(ax + (bx - ax) * f)), y = int(std::floor(ay + (by - ay) * f));
        for (int d = 0; d < 2; ++d) put(img, x + d, y, yellow), put(img, x, y + d, yellow);
      }
    }
  return img;
}

GridValues alias_overlay_grid(const AliasGrid& a) {
  GridValues g;
  g.nu = a.nu, g.nv = a.nv, g.channels = 3;
  g.active = a.active;
  g.raster = a.raster;
  const std::size_t n = std::size_t(a.nu) * a.nv;
  g.data.assign(n * 3, 0.0f);
  for (std::size_t p = 0; p < n; ++p) {
    float rgb[3] = {0.3f, 0.32f, 0.38f};  // unmeasured
    if (a.flags[p] & kAliasAliasing) {
      rgb[0] = 1.0f, rgb[1] = 0.08f, rgb[2] = 0.08f;
    } else if (a.flags[p] & kAliasMeasured) {
      const float t = std::clamp(a.ratio[p], 0.0f, 1.0f);  // green → yellow at the limit
      rgb[0] = 0.1f + 0.9f * t, rgb[1] = 0.75f + 0.15f * t, rgb[2] = 0.2f - 0.1f * t;
      if (a.flags[p] & kAliasGridLimited)
        rgb[0] = 0.5f * rgb[0] + 0.5f, rgb[1] = 0.5f * rgb[1] + 0.25f, rgb[2] *= 0.5f;
    }
    std::copy_n(rgb, 3, &g.data[p * 3]);
  }
  return g;
}

}  // namespace buffy::viewer
