// SL noise family (RISpec 3.2.1 §15.1): noise, snoise, pnoise, cellnoise, random.
//
// Gradient noise is Perlin's improved noise (2002: quintic fade, fixed gradient sets) in 1-4
// dimensions. Lattice points are hashed with a 32-bit integer mixer of the full integer
// coordinates (no 256-entry permutation table), so noise never repeats except pnoise, which wraps
// the lattice coordinates by its integer periods before hashing. Results are deterministic on
// every platform (integer hashing, float arithmetic in a fixed order, no libm in the hot path
// except floor).
//
//   snoise  ∈ [-1, 1], 0 at every integer lattice point
//   noise   = 0.5 + 0.5 * snoise ∈ [0, 1], mean 0.5
//   cellnoise ∈ [0, 1), constant on each integer cell [i, i+1)
//   triple results (color/point/vector noise) use three decorrelated channels (seeds 0, 1, 2);
//   float noise uses channel 0, so float noise(p) == comp(color noise(p), 0).
//
// Dimensions: 1 (float v), 2 (float u, v), 3 (point), 4 (point, float t). Batch forms take the
// coordinates as FloatArgs (x, y, z, w; unused ones ignored) and write npoints results.
#pragma once

#include <Imath/ImathVec.h>

#include <cstdint>

#include "lib_common.h"

namespace slander::lib {

// ---- scalar forms -------------------------------------------------------------------------
float snoise(float x);
float snoise(float x, float y);
float snoise(const Imath::V3f& p);
float snoise(const Imath::V3f& p, float t);

float noise(float x);
float noise(float x, float y);
float noise(const Imath::V3f& p);
float noise(const Imath::V3f& p, float t);

Imath::V3f vnoise(float x);  // triple-valued noise in [0,1]^3
Imath::V3f vnoise(float x, float y);
Imath::V3f vnoise(const Imath::V3f& p);
Imath::V3f vnoise(const Imath::V3f& p, float t);

// Periodic noise: period per axis is rounded to the nearest integer; a period < 1 means "not
// periodic along this axis" (plain noise there). pnoise(x + k*period) == pnoise(x) exactly.
float pnoise(float x, float period);
float pnoise(float x, float y, float px, float py);
float pnoise(const Imath::V3f& p, const Imath::V3f& period);
float pnoise(const Imath::V3f& p, float t, const Imath::V3f& period, float tperiod);
Imath::V3f vpnoise(float x, float period);
Imath::V3f vpnoise(float x, float y, float px, float py);
Imath::V3f vpnoise(const Imath::V3f& p, const Imath::V3f& period);
Imath::V3f vpnoise(const Imath::V3f& p, float t, const Imath::V3f& period, float tperiod);

float cellnoise(float x);
float cellnoise(float x, float y);
float cellnoise(const Imath::V3f& p);
float cellnoise(const Imath::V3f& p, float t);
Imath::V3f vcellnoise(float x);
Imath::V3f vcellnoise(float x, float y);
Imath::V3f vcellnoise(const Imath::V3f& p);
Imath::V3f vcellnoise(const Imath::V3f& p, float t);

// ---- batch forms --------------------------------------------------------------------------
enum class NoiseKind : std::uint8_t {
  Noise,      // [0,1]
  SNoise,     // [-1,1]
  PNoise,     // [0,1], periodic (periods[] used)
  CellNoise,  // [0,1), per cell
};

struct NoiseCoords {
  int dims = 3;  // 1..4
  FloatArg x, y, z, w;  // dims 1: x; 2: x,y; 3: x,y,z; 4: x,y,z,w (w = t)
};

// Float result: out[i] for active i < n. periods: 4 uniform periods (x,y,z,w), only for PNoise.
void noise_batch(NoiseKind kind, const NoiseCoords& in, const float* periods, float* out, int n,
                 Mask mask = nullptr);
// Triple result (color/point/vector noise): ox/oy/oz[i].
void noise_batch3(NoiseKind kind, const NoiseCoords& in, const float* periods, float* ox,
                  float* oy, float* oz, int n, Mask mask = nullptr);

// ---- random() -----------------------------------------------------------------------------
// Deterministic per-point random numbers in [0,1): the value depends only on (seed, point,
// counter, channel). The VM uses seed = grid id (stable across re-dicing of the same object),
// point = index in the grid, counter = how many random() calls this grid has executed so far, so
// a render is repeatable and a debug session reproduces it exactly.
float random_float(std::uint64_t seed, std::uint32_t point, std::uint32_t counter,
                   std::uint32_t channel = 0);
// out[i] = random_float(seed, first_point + i, counter, 0) for active i.
void random_batch(std::uint64_t seed, std::uint32_t first_point, std::uint32_t counter,
                  float* out, int n, Mask mask = nullptr);
// Three channels (color/point random()).
void random_batch3(std::uint64_t seed, std::uint32_t first_point, std::uint32_t counter,
                   float* ox, float* oy, float* oz, int n, Mask mask = nullptr);

}  // namespace slander::lib
