// ShadingGrid storage: one aligned block holding every global, component arrays stride() apart.
#include "slander/grid.h"

#include <cstdlib>
#include <cstring>
#include <new>

namespace slander {

void AlignedFree::operator()(float* p) const { std::free(p); }

AlignedFloats make_aligned_floats(std::size_t count) {
  std::size_t bytes = ((count * sizeof(float) + 63) / 64) * 64;
  if (bytes == 0) bytes = 64;
  void* p = std::aligned_alloc(64, bytes);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, bytes);
  return AlignedFloats(static_cast<float*>(p));
}

ShadingGrid::ShadingGrid(int nu, int nv) : nu_(nu < 1 ? 1 : nu), nv_(nv < 1 ? 1 : nv) {
  stride_ = ((nu_ * nv_ + 15) / 16) * 16;
  std::size_t total = 0;
  for (int g = 0; g < kGlobalCount; ++g) {
    offset_[g] = static_cast<int>(total);
    Global gl = static_cast<Global>(g);
    int nc = TypeSpec{global_type(gl), 0}.ncomp();
    total += global_varying(gl) ? static_cast<std::size_t>(nc) * stride_ : 16;
  }
  data_ = make_aligned_floats(total);
  fill(Global::ncomps, 3.0f);
  fill(Global::Cs, 1.0f, 1.0f, 1.0f);
  fill(Global::Os, 1.0f, 1.0f, 1.0f);
}

void ShadingGrid::fill(Global g, float x, float y, float z) {
  int nc = TypeSpec{global_type(g), 0}.ncomp();
  float vals[3] = {x, y, z};
  int n = global_varying(g) ? npoints() : 1;
  for (int c = 0; c < nc; ++c) {
    float* p = comp(g, c);
    for (int i = 0; i < n; ++i) p[i] = vals[c];
  }
}

void ShadingGrid::get(Global g, int i, float* out) const {
  int nc = TypeSpec{global_type(g), 0}.ncomp();
  int k = global_varying(g) ? i : 0;
  for (int c = 0; c < nc; ++c) out[c] = comp(g, c)[k];
}

void ShadingGrid::set(Global g, int i, float x, float y, float z) {
  int nc = TypeSpec{global_type(g), 0}.ncomp();
  float vals[3] = {x, y, z};
  int k = global_varying(g) ? i : 0;
  for (int c = 0; c < nc; ++c) comp(g, c)[k] = vals[c];
}

const PrimVar* ShadingGrid::find_primvar(std::string_view name) const {
  for (const auto& p : primvars)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace slander
