// Shared vocabulary of slander's SL math library (slander/src/lib/).
//
// The VM (slander core) shades whole grids: every varying value is an array of npoints floats
// (structure of arrays, one array per component). The library therefore offers each heavy
// built-in twice: a scalar form (one point, the oracle for tests) and a batch form over SoA
// arrays. Uniform arguments are passed to batch forms as a FloatArg with stride 0, varying ones
// with stride 1, so the VM never has to broadcast a uniform into a temporary array.
//
// Faults (singular matrix, bad spline basis, missing texture ...) are reported through a
// FaultSink the caller injects; the library never prints and never exits, and always writes a
// defined result.
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>

namespace slander::lib {

// Receives one human-readable message per fault; the VM prefixes the shader source location.
using FaultSink = std::function<void(std::string_view message)>;

// A float operand of a batch call: uniform (stride 0) or varying (stride 1, npoints values).
struct FloatArg {
  const float* data = nullptr;
  int stride = 0;
  float operator[](int i) const { return data[static_cast<std::ptrdiff_t>(i) * stride]; }
  static FloatArg uniform(const float* v) { return {v, 0}; }
  static FloatArg varying(const float* v) { return {v, 1}; }
};

// A triple operand (point/vector/normal/color) of a batch call, one array per component.
struct TripleArg {
  FloatArg x, y, z;
  static TripleArg uniform(const float* xyz) { return {{xyz, 0}, {xyz + 1, 0}, {xyz + 2, 0}}; }
  static TripleArg varying(const float* x, const float* y, const float* z) {
    return {{x, 1}, {y, 1}, {z, 1}};
  }
};

// Optional running mask of a batch call: nullptr means every point is active; otherwise only
// points with mask[i] != 0 are computed and written (inactive outputs are left untouched).
using Mask = const std::uint8_t*;

inline bool active(Mask mask, int i) { return mask == nullptr || mask[i] != 0; }

}  // namespace slander::lib
