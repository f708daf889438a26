// Deterministic per-pixel hashing: sample jitter and quantization dither depend only on the
// pixel, the sample/channel index and the seed, never on thread scheduling or bucket order.
#pragma once

#include <cstdint>

namespace dice::output_detail {

inline std::uint32_t hash_u32(std::uint32_t x) {
  // lowbias32 (Chris Wellons): good avalanche for small consecutive inputs.
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

// hash_pixel in two steps: the pixel's part once, then one round per (k, dim).
inline std::uint32_t hash_pixel_base(int x, int y, unsigned seed) {
  const std::uint32_t h = hash_u32(std::uint32_t(x) * 0x9E3779B1U ^ seed);
  return hash_u32(h ^ (std::uint32_t(y) * 0x85EBCA77U));
}
inline std::uint32_t hash_pixel_from(std::uint32_t base, int k, int dim) {
  return hash_u32(base ^ (std::uint32_t(k) * 0xC2B2AE3DU) ^ (std::uint32_t(dim) << 24));
}

inline std::uint32_t hash_pixel(int x, int y, int k, int dim, unsigned seed) {
  return hash_pixel_from(hash_pixel_base(x, y, seed), k, dim);
}

// Uniform in [0, 1) from a hash.
inline float hash_to_unit(std::uint32_t h) { return float(h >> 8) * (1.0f / 16777216.0f); }

// Uniform in [0, 1).
inline float hash_unit(int x, int y, int k, int dim, unsigned seed) {
  return float(hash_pixel(x, y, k, dim, seed) >> 8) * (1.0f / 16777216.0f);
}

}  // namespace dice::output_detail
