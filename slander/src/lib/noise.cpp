// SL noise family: scalar entry points and the grid batch loops over the kernels in
// noise_kernels.h. Channel c of a triple result uses seed channel_seed(c); float results use
// channel 0, so float and triple noise agree on their first component.
#include "noise.h"

#include <cmath>

#include "noise_kernels.h"

namespace slander::lib {
namespace {

using detail::cell_seed;
using detail::channel_seed;

std::int32_t period_of(float p) {
  if (!(p >= 1.0f)) return 0;  // < 1 or NaN: not periodic
  if (p > 1073741824.0f) return 0;
  return static_cast<std::int32_t>(std::lround(p));
}

inline float to_unit(float s) { return 0.5f + 0.5f * s; }

// One channel of any kind/dimension at one point.
inline float eval(NoiseKind kind, int dims, float x, float y, float z, float w,
                  const std::int32_t* per, std::uint32_t channel) {
  if (kind == NoiseKind::CellNoise) {
    const std::uint32_t seed = cell_seed(channel);
    switch (dims) {
      case 1: return detail::cell1(x, seed);
      case 2: return detail::cell2(x, y, seed);
      case 3: return detail::cell3(x, y, z, seed);
      default: return detail::cell4(x, y, z, w, seed);
    }
  }
  const std::uint32_t seed = channel_seed(channel);
  static constexpr std::int32_t kNoPeriod[4] = {0, 0, 0, 0};
  const std::int32_t* p = kind == NoiseKind::PNoise && per ? per : kNoPeriod;
  float s;
  switch (dims) {
    case 1: s = detail::snoise1(x, seed, p[0]); break;
    case 2: s = detail::snoise2(x, y, seed, p[0], p[1]); break;
    case 3: s = detail::snoise3(x, y, z, seed, p[0], p[1], p[2]); break;
    default: s = detail::snoise4(x, y, z, w, seed, p[0], p[1], p[2], p[3]); break;
  }
  return kind == NoiseKind::SNoise ? s : to_unit(s);
}

Imath::V3f eval3(NoiseKind kind, int dims, float x, float y, float z, float w,
                 const std::int32_t* per) {
  return {eval(kind, dims, x, y, z, w, per, 0), eval(kind, dims, x, y, z, w, per, 1),
          eval(kind, dims, x, y, z, w, per, 2)};
}

void periods_from(const float* periods, std::int32_t* out) {
  for (int d = 0; d < 4; ++d) out[d] = periods ? period_of(periods[d]) : 0;
}

int clamp_dims(int dims) { return dims < 1 ? 1 : (dims > 4 ? 4 : dims); }

}  // namespace

// ---- scalar ---------------------------------------------------------------------------------
float snoise(float x) { return detail::snoise1(x, channel_seed(0)); }
float snoise(float x, float y) { return detail::snoise2(x, y, channel_seed(0)); }
float snoise(const Imath::V3f& p) { return detail::snoise3(p.x, p.y, p.z, channel_seed(0)); }
float snoise(const Imath::V3f& p, float t) {
  return detail::snoise4(p.x, p.y, p.z, t, channel_seed(0));
}

float noise(float x) { return to_unit(snoise(x)); }
float noise(float x, float y) { return to_unit(snoise(x, y)); }
float noise(const Imath::V3f& p) { return to_unit(snoise(p)); }
float noise(const Imath::V3f& p, float t) { return to_unit(snoise(p, t)); }

Imath::V3f vnoise(float x) { return eval3(NoiseKind::Noise, 1, x, 0, 0, 0, nullptr); }
Imath::V3f vnoise(float x, float y) { return eval3(NoiseKind::Noise, 2, x, y, 0, 0, nullptr); }
Imath::V3f vnoise(const Imath::V3f& p) {
  return eval3(NoiseKind::Noise, 3, p.x, p.y, p.z, 0, nullptr);
}
Imath::V3f vnoise(const Imath::V3f& p, float t) {
  return eval3(NoiseKind::Noise, 4, p.x, p.y, p.z, t, nullptr);
}

float pnoise(float x, float period) {
  const std::int32_t per[4] = {period_of(period), 0, 0, 0};
  return eval(NoiseKind::PNoise, 1, x, 0, 0, 0, per, 0);
}
float pnoise(float x, float y, float px, float py) {
  const std::int32_t per[4] = {period_of(px), period_of(py), 0, 0};
  return eval(NoiseKind::PNoise, 2, x, y, 0, 0, per, 0);
}
float pnoise(const Imath::V3f& p, const Imath::V3f& period) {
  const std::int32_t per[4] = {period_of(period.x), period_of(period.y), period_of(period.z), 0};
  return eval(NoiseKind::PNoise, 3, p.x, p.y, p.z, 0, per, 0);
}
float pnoise(const Imath::V3f& p, float t, const Imath::V3f& period, float tperiod) {
  const std::int32_t per[4] = {period_of(period.x), period_of(period.y), period_of(period.z),
                               period_of(tperiod)};
  return eval(NoiseKind::PNoise, 4, p.x, p.y, p.z, t, per, 0);
}
Imath::V3f vpnoise(float x, float period) {
  const std::int32_t per[4] = {period_of(period), 0, 0, 0};
  return eval3(NoiseKind::PNoise, 1, x, 0, 0, 0, per);
}
Imath::V3f vpnoise(float x, float y, float px, float py) {
  const std::int32_t per[4] = {period_of(px), period_of(py), 0, 0};
  return eval3(NoiseKind::PNoise, 2, x, y, 0, 0, per);
}
Imath::V3f vpnoise(const Imath::V3f& p, const Imath::V3f& period) {
  const std::int32_t per[4] = {period_of(period.x), period_of(period.y), period_of(period.z), 0};
  return eval3(NoiseKind::PNoise, 3, p.x, p.y, p.z, 0, per);
}
Imath::V3f vpnoise(const Imath::V3f& p, float t, const Imath::V3f& period, float tperiod) {
  const std::int32_t per[4] = {period_of(period.x), period_of(period.y), period_of(period.z),
                               period_of(tperiod)};
  return eval3(NoiseKind::PNoise, 4, p.x, p.y, p.z, t, per);
}

float cellnoise(float x) { return detail::cell1(x, cell_seed(0)); }
float cellnoise(float x, float y) { return detail::cell2(x, y, cell_seed(0)); }
float cellnoise(const Imath::V3f& p) { return detail::cell3(p.x, p.y, p.z, cell_seed(0)); }
float cellnoise(const Imath::V3f& p, float t) {
  return detail::cell4(p.x, p.y, p.z, t, cell_seed(0));
}
Imath::V3f vcellnoise(float x) { return eval3(NoiseKind::CellNoise, 1, x, 0, 0, 0, nullptr); }
Imath::V3f vcellnoise(float x, float y) {
  return eval3(NoiseKind::CellNoise, 2, x, y, 0, 0, nullptr);
}
Imath::V3f vcellnoise(const Imath::V3f& p) {
  return eval3(NoiseKind::CellNoise, 3, p.x, p.y, p.z, 0, nullptr);
}
Imath::V3f vcellnoise(const Imath::V3f& p, float t) {
  return eval3(NoiseKind::CellNoise, 4, p.x, p.y, p.z, t, nullptr);
}

// ---- batch ----------------------------------------------------------------------------------
void noise_batch(NoiseKind kind, const NoiseCoords& in, const float* periods, float* out, int n,
                 Mask mask) {
  std::int32_t per[4];
  periods_from(periods, per);
  const int dims = clamp_dims(in.dims);
  const float zero = 0.0f;
  const FloatArg x = in.x.data ? in.x : FloatArg{&zero, 0};
  const FloatArg y = dims >= 2 && in.y.data ? in.y : FloatArg{&zero, 0};
  const FloatArg z = dims >= 3 && in.z.data ? in.z : FloatArg{&zero, 0};
  const FloatArg w = dims >= 4 && in.w.data ? in.w : FloatArg{&zero, 0};
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    out[i] = eval(kind, dims, x[i], y[i], z[i], w[i], per, 0);
  }
}

void noise_batch3(NoiseKind kind, const NoiseCoords& in, const float* periods, float* ox,
                  float* oy, float* oz, int n, Mask mask) {
  std::int32_t per[4];
  periods_from(periods, per);
  const int dims = clamp_dims(in.dims);
  const float zero = 0.0f;
  const FloatArg x = in.x.data ? in.x : FloatArg{&zero, 0};
  const FloatArg y = dims >= 2 && in.y.data ? in.y : FloatArg{&zero, 0};
  const FloatArg z = dims >= 3 && in.z.data ? in.z : FloatArg{&zero, 0};
  const FloatArg w = dims >= 4 && in.w.data ? in.w : FloatArg{&zero, 0};
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    // Read every input before writing: outputs may alias inputs.
    const float xi = x[i], yi = y[i], zi = z[i], wi = w[i];
    const float a = eval(kind, dims, xi, yi, zi, wi, per, 0);
    const float b = eval(kind, dims, xi, yi, zi, wi, per, 1);
    const float c = eval(kind, dims, xi, yi, zi, wi, per, 2);
    ox[i] = a;
    oy[i] = b;
    oz[i] = c;
  }
}

// ---- random ---------------------------------------------------------------------------------
float random_float(std::uint64_t seed, std::uint32_t point, std::uint32_t counter,
                   std::uint32_t channel) {
  std::uint32_t h = detail::mix32(static_cast<std::uint32_t>(seed) ^ 0x5bd1e995U);
  h = detail::hash_step(h, static_cast<std::int32_t>(seed >> 32));
  h = detail::hash_step(h, static_cast<std::int32_t>(point));
  h = detail::hash_step(h, static_cast<std::int32_t>(counter));
  h = detail::hash_step(h, static_cast<std::int32_t>(channel));
  return detail::unit_from_hash(h);
}

void random_batch(std::uint64_t seed, std::uint32_t first_point, std::uint32_t counter,
                  float* out, int n, Mask mask) {
  for (int i = 0; i < n; ++i)
    if (active(mask, i)) out[i] = random_float(seed, first_point + static_cast<std::uint32_t>(i),
                                               counter, 0);
}

void random_batch3(std::uint64_t seed, std::uint32_t first_point, std::uint32_t counter,
                   float* ox, float* oy, float* oz, int n, Mask mask) {
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const std::uint32_t p = first_point + static_cast<std::uint32_t>(i);
    ox[i] = random_float(seed, p, counter, 0);
    oy[i] = random_float(seed, p, counter, 1);
    oz[i] = random_float(seed, p, counter, 2);
  }
}

}  // namespace slander::lib
