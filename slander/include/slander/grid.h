// ShadingGrid: one grid of nu × nv points shaded together, as structure-of-arrays. The renderer
// (dice) fills the globals it has (P, N, Ng, I, dPdu, dPdv, u, v, du, dv, s, t, Cs, Os, E, time,
// ...) and the primitive variables interpolated to the grid; the VM reads them in place and
// writes its results (Ci, Oi, P, N ...) back into the same arrays.
//
// Layout: point (iu, iv) is index iv * nu + iu (u varies fastest). A varying global's component
// c is the array comp(g, c)[0 .. npoints); components are stride() floats apart, each array is
// 64-byte aligned. A uniform global (E, time, dtime, ncomps, alpha) holds one value per
// component.
#pragma once

#include <Imath/ImathMatrix.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "slander/types.h"

namespace slander {

enum class Global : std::uint8_t {
#define GLOBAL(name, base, varying) name,
#include "slander/globals.def"
#undef GLOBAL
};
inline constexpr int kGlobalCount = 0
#define GLOBAL(name, base, varying) +1
#include "slander/globals.def"
#undef GLOBAL
    ;

std::string_view global_name(Global g);
BaseType global_type(Global g);
bool global_varying(Global g);
std::optional<Global> global_from_name(std::string_view name);

// A primitive variable on the grid. Renderer classes constant/uniform give varying = false
// (one value); varying/vertex/facevarying are already interpolated to the grid points
// (varying = true). Layout: element e, component c of point i is
//   data[(e * ncomp + c) * npoints + i]   (varying)      data[e * ncomp + c]   (uniform).
// A primitive variable overrides the shader parameter of the same name and type.
struct PrimVar {
  std::string name;
  TypeSpec type;
  bool varying = false;
  std::vector<float> data;
  std::vector<std::string> strings;
};

// 64-byte aligned float storage.
struct AlignedFree {
  void operator()(float* p) const;
};
using AlignedFloats = std::unique_ptr<float[], AlignedFree>;
AlignedFloats make_aligned_floats(std::size_t count);  // zero-filled

class ShadingGrid {
 public:
  ShadingGrid(int nu, int nv);
  ShadingGrid(const ShadingGrid&) = delete;
  ShadingGrid& operator=(const ShadingGrid&) = delete;

  int nu() const { return nu_; }
  int nv() const { return nv_; }
  int npoints() const { return nu_ * nv_; }
  int stride() const { return stride_; }  // floats between component arrays (>= npoints)

  float* comp(Global g, int c) { return data_.get() + offset_[static_cast<int>(g)] + c * gstride(g); }
  const float* comp(Global g, int c) const {
    return data_.get() + offset_[static_cast<int>(g)] + c * gstride(g);
  }
  // Sets every point (or the one uniform value) of a global.
  void fill(Global g, float x, float y = 0.0f, float z = 0.0f);
  // Reads point i of a global (uniform globals ignore i) as up to 3 floats.
  void get(Global g, int i, float* out) const;
  void set(Global g, int i, float x, float y = 0.0f, float z = 0.0f);

  std::vector<PrimVar> primvars;
  const PrimVar* find_primvar(std::string_view name) const;

  // Seed of random() for this grid: keep it stable for the same object and grid so that a
  // debug session reproduces the render.
  std::uint64_t id = 0;
  // The primitive's "object" space to "current" (camera) space.
  Imath::M44f object_to_current;
  // 0 for an ordinary grid. > 0: the grid holds its points twice (a time twin, for Dtime; see
  // docs/dice.md): rows [nv/2, nv) are the surface points of rows [0, nv/2) this much time later
  // (point i and i + npoints/2 are one point at the two times). Du/Dv/Deriv do not difference
  // across the two halves.
  float twin_time = 0.0f;

 private:
  int gstride(Global g) const { return global_varying(g) ? stride_ : 1; }
  int nu_, nv_, stride_;
  int offset_[kGlobalCount];
  AlignedFloats data_;
};

}  // namespace slander
