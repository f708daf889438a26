// Internal: the scalar kernels behind noise.cpp (integer lattice hashing, Perlin's improved
// gradient noise in 1-4 D, cell noise). Inline so the batch loops in noise.cpp inline them.
// Not part of the library API.
#pragma once

#include <cmath>
#include <cstdint>

namespace slander::lib::detail {

// 32-bit integer finaliser (good avalanche; constants from the "lowbias32" family).
inline std::uint32_t mix32(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352dU;
  h ^= h >> 15;
  h *= 0x846ca68bU;
  h ^= h >> 16;
  return h;
}

inline std::uint32_t hash_step(std::uint32_t h, std::int32_t coord) {
  return mix32(h ^ (static_cast<std::uint32_t>(coord) * 0x9E3779B1U + 0x632BE5ABU));
}

inline std::uint32_t channel_seed(std::uint32_t channel) {
  return mix32(0xA511E9B3U + channel * 0x68E31DA4U);
}

// floor(x) as a lattice index plus the fraction; non-finite and huge inputs are folded into a
// defined range so nothing overflows (NaN behaves as 0).
struct Lattice {
  std::int32_t i;
  float f;
};
inline Lattice lattice(float x) {
  if (!(x == x)) return {0, 0.0f};
  constexpr float kLimit = 1073741824.0f;  // 2^30
  if (x > kLimit) x = kLimit;
  if (x < -kLimit) x = -kLimit;
  const float fl = std::floor(x);
  return {static_cast<std::int32_t>(fl), x - fl};
}

// Period wrap for pnoise: period <= 0 means no wrap.
inline std::int32_t wrap(std::int32_t i, std::int32_t period) {
  if (period <= 0) return i;
  std::int32_t r = i % period;
  return r < 0 ? r + period : r;
}

inline float fade(float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
inline float lerp(float t, float a, float b) { return a + t * (b - a); }

inline float grad1(std::uint32_t h, float x) {
  const float g = static_cast<float>((h & 7U) + 1U);
  return (h & 8U) ? -g * x : g * x;
}
inline float grad2(std::uint32_t h, float x, float y) {
  // 8 directions: the axes and the diagonals.
  switch (h & 7U) {
    case 0: return x + y;
    case 1: return -x + y;
    case 2: return x - y;
    case 3: return -x - y;
    case 4: return x;
    case 5: return -x;
    case 6: return y;
    default: return -y;
  }
}
inline float grad3(std::uint32_t h, float x, float y, float z) {
  // Perlin 2002: the 12 cube edges, padded to 16 with a repeated tetrahedron.
  const std::uint32_t k = h & 15U;
  const float u = k < 8U ? x : y;
  const float v = k < 4U ? y : (k == 12U || k == 14U ? x : z);
  return ((k & 1U) ? -u : u) + ((k & 2U) ? -v : v);
}
inline float grad4(std::uint32_t h, float x, float y, float z, float w) {
  // 32 directions: one coordinate zero (axis k >> 3), the other three ±1 (signs from bits 0-2).
  // The three kept coordinates in order, by selects only: (y,z,w) (x,z,w) (x,y,w) (x,y,z).
  const std::uint32_t k = h & 31U;
  const std::uint32_t zero = k >> 3;
  const float a = zero == 0U ? y : x;
  const float b = zero <= 1U ? z : y;
  const float c = zero <= 2U ? w : z;
  return ((k & 1U) ? -a : a) + ((k & 2U) ? -b : b) + ((k & 4U) ? -c : c);
}

// Scale factors that map each dimension's gradient noise onto [-1,1]. The bounds are the worst
// case over every choice of corner gradients, maximised over the cell by hill climbing:
// 1D 4 (exact, at x = 1/2), 2D 1 (exact, at the centre), 3D 1.03635, 4D 1.53658. The results are
// clamped as well, so rounding can never leave [-1,1].
inline constexpr float kScale1 = 0.25f;
inline constexpr float kScale2 = 1.0f;
inline constexpr float kScale3 = 1.0f / 1.03636f;
inline constexpr float kScale4 = 1.0f / 1.53659f;

inline float clamp_unit(float v) { return v < -1.0f ? -1.0f : (v > 1.0f ? 1.0f : v); }

inline float snoise1(float x, std::uint32_t seed, std::int32_t px = 0) {
  const Lattice lx = lattice(x);
  const std::int32_t x0 = wrap(lx.i, px), x1 = wrap(lx.i + 1, px);
  const float g0 = grad1(hash_step(seed, x0), lx.f);
  const float g1 = grad1(hash_step(seed, x1), lx.f - 1.0f);
  return clamp_unit(kScale1 * lerp(fade(lx.f), g0, g1));
}

inline float snoise2(float x, float y, std::uint32_t seed, std::int32_t px = 0,
                     std::int32_t py = 0) {
  const Lattice lx = lattice(x), ly = lattice(y);
  const std::int32_t x0 = wrap(lx.i, px), x1 = wrap(lx.i + 1, px);
  const std::int32_t y0 = wrap(ly.i, py), y1 = wrap(ly.i + 1, py);
  const std::uint32_t h0 = hash_step(seed, x0), h1 = hash_step(seed, x1);
  const float fx = lx.f, fy = ly.f;
  const float n00 = grad2(hash_step(h0, y0), fx, fy);
  const float n10 = grad2(hash_step(h1, y0), fx - 1.0f, fy);
  const float n01 = grad2(hash_step(h0, y1), fx, fy - 1.0f);
  const float n11 = grad2(hash_step(h1, y1), fx - 1.0f, fy - 1.0f);
  const float u = fade(fx), v = fade(fy);
  return clamp_unit(kScale2 * lerp(v, lerp(u, n00, n10), lerp(u, n01, n11)));
}

inline float snoise3(float x, float y, float z, std::uint32_t seed, std::int32_t px = 0,
                     std::int32_t py = 0, std::int32_t pz = 0) {
  const Lattice lx = lattice(x), ly = lattice(y), lz = lattice(z);
  const std::int32_t x0 = wrap(lx.i, px), x1 = wrap(lx.i + 1, px);
  const std::int32_t y0 = wrap(ly.i, py), y1 = wrap(ly.i + 1, py);
  const std::int32_t z0 = wrap(lz.i, pz), z1 = wrap(lz.i + 1, pz);
  const std::uint32_t h0 = hash_step(seed, x0), h1 = hash_step(seed, x1);
  const std::uint32_t h00 = hash_step(h0, y0), h10 = hash_step(h1, y0);
  const std::uint32_t h01 = hash_step(h0, y1), h11 = hash_step(h1, y1);
  const float fx = lx.f, fy = ly.f, fz = lz.f;
  const float gx = fx - 1.0f, gy = fy - 1.0f, gz = fz - 1.0f;
  const float n000 = grad3(hash_step(h00, z0), fx, fy, fz);
  const float n100 = grad3(hash_step(h10, z0), gx, fy, fz);
  const float n010 = grad3(hash_step(h01, z0), fx, gy, fz);
  const float n110 = grad3(hash_step(h11, z0), gx, gy, fz);
  const float n001 = grad3(hash_step(h00, z1), fx, fy, gz);
  const float n101 = grad3(hash_step(h10, z1), gx, fy, gz);
  const float n011 = grad3(hash_step(h01, z1), fx, gy, gz);
  const float n111 = grad3(hash_step(h11, z1), gx, gy, gz);
  const float u = fade(fx), v = fade(fy), w = fade(fz);
  const float a = lerp(v, lerp(u, n000, n100), lerp(u, n010, n110));
  const float b = lerp(v, lerp(u, n001, n101), lerp(u, n011, n111));
  return clamp_unit(kScale3 * lerp(w, a, b));
}

// One w-slice of 4-D noise: the trilinear blend of the 8 corners that share lattice w = cw.
inline float slice4(const std::uint32_t* hxyz, std::int32_t cw, float fx, float fy, float fz,
                    float fw, float u, float v, float w) {
  const float gx = fx - 1.0f, gy = fy - 1.0f, gz = fz - 1.0f;
  const float n000 = grad4(hash_step(hxyz[0], cw), fx, fy, fz, fw);
  const float n100 = grad4(hash_step(hxyz[1], cw), gx, fy, fz, fw);
  const float n010 = grad4(hash_step(hxyz[2], cw), fx, gy, fz, fw);
  const float n110 = grad4(hash_step(hxyz[3], cw), gx, gy, fz, fw);
  const float n001 = grad4(hash_step(hxyz[4], cw), fx, fy, gz, fw);
  const float n101 = grad4(hash_step(hxyz[5], cw), gx, fy, gz, fw);
  const float n011 = grad4(hash_step(hxyz[6], cw), fx, gy, gz, fw);
  const float n111 = grad4(hash_step(hxyz[7], cw), gx, gy, gz, fw);
  const float a = lerp(v, lerp(u, n000, n100), lerp(u, n010, n110));
  const float b = lerp(v, lerp(u, n001, n101), lerp(u, n011, n111));
  return lerp(w, a, b);
}

inline float snoise4(float x, float y, float z, float t, std::uint32_t seed,
                     std::int32_t px = 0, std::int32_t py = 0, std::int32_t pz = 0,
                     std::int32_t pt = 0) {
  const Lattice lx = lattice(x), ly = lattice(y), lz = lattice(z), lt = lattice(t);
  const std::int32_t x0 = wrap(lx.i, px), x1 = wrap(lx.i + 1, px);
  const std::int32_t y0 = wrap(ly.i, py), y1 = wrap(ly.i + 1, py);
  const std::int32_t z0 = wrap(lz.i, pz), z1 = wrap(lz.i + 1, pz);
  const std::int32_t t0 = wrap(lt.i, pt), t1 = wrap(lt.i + 1, pt);
  // Hash prefixes are shared between corners: 2 + 4 + 8 + 16 mixes instead of 64.
  const std::uint32_t h0 = hash_step(seed, x0), h1 = hash_step(seed, x1);
  const std::uint32_t h00 = hash_step(h0, y0), h10 = hash_step(h1, y0);
  const std::uint32_t h01 = hash_step(h0, y1), h11 = hash_step(h1, y1);
  const std::uint32_t hxyz[8] = {hash_step(h00, z0), hash_step(h10, z0), hash_step(h01, z0),
                                 hash_step(h11, z0), hash_step(h00, z1), hash_step(h10, z1),
                                 hash_step(h01, z1), hash_step(h11, z1)};
  const float u = fade(lx.f), v = fade(ly.f), w = fade(lz.f), s = fade(lt.f);
  const float a = slice4(hxyz, t0, lx.f, ly.f, lz.f, lt.f, u, v, w);
  const float b = slice4(hxyz, t1, lx.f, ly.f, lz.f, lt.f - 1.0f, u, v, w);
  return clamp_unit(kScale4 * lerp(s, a, b));
}

inline float unit_from_hash(std::uint32_t h) {
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);  // [0,1), 24 bits
}

// Cell noise uses seeds of its own so it is independent of the gradient noise.
inline std::uint32_t cell_seed(std::uint32_t channel) { return channel_seed(channel + 64U); }

inline float cell1(float x, std::uint32_t seed) {
  return unit_from_hash(hash_step(seed, lattice(x).i));
}
inline float cell2(float x, float y, std::uint32_t seed) {
  return unit_from_hash(hash_step(hash_step(seed, lattice(x).i), lattice(y).i));
}
inline float cell3(float x, float y, float z, std::uint32_t seed) {
  std::uint32_t h = hash_step(hash_step(seed, lattice(x).i), lattice(y).i);
  return unit_from_hash(hash_step(h, lattice(z).i));
}
inline float cell4(float x, float y, float z, float t, std::uint32_t seed) {
  std::uint32_t h = hash_step(hash_step(seed, lattice(x).i), lattice(y).i);
  h = hash_step(hash_step(h, lattice(z).i), lattice(t).i);
  return unit_from_hash(h);
}

}  // namespace slander::lib::detail
