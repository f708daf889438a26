// Helpers shared by the kernels: typed views of symbol storage and the loops over active points.
// Varying kernels are tight loops over the grid: all points when the mask is full (the common
// case, vectorised by the compiler), masked blends otherwise; uniform kernels run once.
#pragma once

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cmath>

#include "exec.h"

namespace slander::detail {

using V3 = Imath::V3f;
using M44 = Imath::M44f;

// A symbol's storage: component c of element e of point i is p[(e*ncomp + c)*cs + i*vs].
struct View {
  float* p = nullptr;
  int cs = 1;  // floats between components
  int vs = 0;  // 1 varying, 0 uniform
  float f(int i, int c = 0) const { return p[c * cs + i * vs]; }
  float& fr(int i, int c = 0) const { return p[c * cs + i * vs]; }
  V3 t(int i, int e = 0) const {
    int b = e * 3;
    return V3(p[b * cs + i * vs], p[(b + 1) * cs + i * vs], p[(b + 2) * cs + i * vs]);
  }
  void set_t(int i, const V3& v, int e = 0) const {
    int b = e * 3;
    p[b * cs + i * vs] = v.x;
    p[(b + 1) * cs + i * vs] = v.y;
    p[(b + 2) * cs + i * vs] = v.z;
  }
  M44 m(int i, int e = 0) const {
    M44 r;
    for (int k = 0; k < 16; ++k) r[k / 4][k % 4] = p[(e * 16 + k) * cs + i * vs];
    return r;
  }
  void set_m(int i, const M44& v, int e = 0) const {
    for (int k = 0; k < 16; ++k) p[(e * 16 + k) * cs + i * vs] = v[k / 4][k % 4];
  }
};

inline View view(const Exec& x, int sym) { return {x.d(sym), x.cs(sym), x.v(sym) ? 1 : 0}; }

// Calls f(i) for every active point (once with i = 0 when !varying).
template <class F>
inline void for_points(const Exec& x, bool varying, F&& f) {
  if (!varying) {
    f(0);
    return;
  }
  if (x.all_on) {
    for (int i = 0; i < x.n; ++i) f(i);
  } else {
    const std::uint8_t* m = x.mask;
    for (int i = 0; i < x.n; ++i)
      if (m[i]) f(i);
  }
}

// Element-wise loop d[i] = f(a[i], b[i]) over one component array, with uniform operands
// broadcast (AV/BV false) and the mask blended in.
template <bool AV, bool BV, class F>
inline void loop2(const Exec& x, float* d, const float* a, const float* b, F f) {
  const int n = x.n;
  const float a0 = a[0], b0 = b[0];
  if (x.all_on) {
    for (int i = 0; i < n; ++i) d[i] = f(AV ? a[i] : a0, BV ? b[i] : b0);
  } else {
    const std::uint8_t* m = x.mask;
    for (int i = 0; i < n; ++i) {
      float r = f(AV ? a[i] : a0, BV ? b[i] : b0);
      d[i] = m[i] ? r : d[i];
    }
  }
}

template <bool AV, class F>
inline void loop1(const Exec& x, float* d, const float* a, F f) {
  const int n = x.n;
  const float a0 = a[0];
  if (x.all_on) {
    for (int i = 0; i < n; ++i) d[i] = f(AV ? a[i] : a0);
  } else {
    const std::uint8_t* m = x.mask;
    for (int i = 0; i < n; ++i) {
      float r = f(AV ? a[i] : a0);
      d[i] = m[i] ? r : d[i];
    }
  }
}

}  // namespace slander::detail
