// Unit vectors over a grid, as loops GCC vectorises (lighting.cpp's light sums, normalize()).
// Every value is the one the point-by-point form gives: Imath's length(), then v / l, 0 for a
// zero vector. Imath's length() takes a careful path when length² < 2·FLT_MIN; a grid with such
// a vector takes the point-by-point form instead.
#pragma once

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace slander::detail {

// A unit vector (0 for a zero vector), through Imath's length().
[[gnu::always_inline]] inline Imath::V3f unit_of(const Imath::V3f& v) {
  float l = v.length();
  return l > 0.0f ? v / l : Imath::V3f(0.0f);
}

inline constexpr float kTinyLength2 = 2.0f * std::numeric_limits<float>::min();

// unit_of(a, b, c) for a vectorised loop, where no length² is below kTinyLength2 (the caller
// checks, or flags `tiny` and redoes those points with unit_of).
[[gnu::always_inline]] inline void unit_fast(float a, float b, float c, float& oa, float& ob, float& oc,
                                             int& tiny) {
  float l2 = a * a + b * b + c * c;
  tiny |= l2 < kTinyLength2;
  float l = std::sqrt(l2);
  float qa = a / l, qb = b / l, qc = c / l;  // unconditional: the loop has no branch
  bool ok = l > 0.0f;
  oa = ok ? qa : 0.0f;
  ob = ok ? qb : 0.0f;
  oc = ok ? qc : 0.0f;
}

// out[c][0..n) = unit_of(in) (NEG: of -in) at every point; in[c] with point step vs (0: one
// uniform value). out may be in (normalize in place).
template <bool NEG>
void unit_soa(int n, const float* const in[3], int vs, float* const out[3]) {
  using V3 = Imath::V3f;
  if (!vs) {
    V3 v(in[0][0], in[1][0], in[2][0]);
    V3 u = unit_of(NEG ? -v : v);
    for (int c = 0; c < 3; ++c) std::fill(out[c], out[c] + n, u[c]);
    return;
  }
  const float *X = in[0], *Y = in[1], *Z = in[2];
  float *ox = out[0], *oy = out[1], *oz = out[2];
  int tiny = 0;
  for (int i = 0; i < n; ++i) tiny |= X[i] * X[i] + Y[i] * Y[i] + Z[i] * Z[i] < kTinyLength2;
  if (tiny) {
    for (int i = 0; i < n; ++i) {
      V3 v(X[i], Y[i], Z[i]);
      V3 u = unit_of(NEG ? -v : v);
      ox[i] = u.x;
      oy[i] = u.y;
      oz[i] = u.z;
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    float a = NEG ? -X[i] : X[i], b = NEG ? -Y[i] : Y[i], c = NEG ? -Z[i] : Z[i];
    unit_fast(a, b, c, ox[i], oy[i], oz[i], tiny);
  }
}

}  // namespace slander::detail
