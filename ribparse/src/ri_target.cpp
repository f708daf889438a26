// RiTarget's out-of-line pieces: its destructor (the vtable lives here) and the standard bases.
#include "ribparse/ri_target.h"

namespace ribparse {

RiTarget::~RiTarget() = default;

bool standard_basis(std::string_view name, Basis* out) {
  static const Matrix bezier = {-1, 3, -3, 1, 3, -6, 3, 0, -3, 3, 0, 0, 1, 0, 0, 0};
  static const Matrix bspline = {-1.f / 6, 3.f / 6,  -3.f / 6, 1.f / 6, 3.f / 6, -6.f / 6,
                                 3.f / 6,  0,        -3.f / 6, 0,       3.f / 6, 0,
                                 1.f / 6,  4.f / 6,  1.f / 6,  0};
  static const Matrix catmull_rom = {-0.5f, 1.5f, -1.5f, 0.5f, 1, -2.5f, 2, -0.5f,
                                     -0.5f, 0,    0.5f,  0,    0, 1,     0, 0};
  static const Matrix hermite = {2, 1, -2, 1, -3, -2, 3, -1, 0, 1, 0, 0, 1, 0, 0, 0};
  static const Matrix power = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const Matrix* m = nullptr;
  if (name == "bezier") m = &bezier;
  else if (name == "b-spline") m = &bspline;
  else if (name == "catmull-rom") m = &catmull_rom;
  else if (name == "hermite") m = &hermite;
  else if (name == "power") m = &power;
  if (!m) return false;
  out->m = *m;
  out->name = std::string(name);
  return true;
}

int standard_basis_step(std::string_view name) {
  if (name == "bezier") return 3;
  if (name == "b-spline" || name == "catmull-rom") return 1;
  if (name == "hermite") return 2;
  if (name == "power") return 4;
  return 0;
}

}  // namespace ribparse
