// Lighting constructs of the interpreter: the illuminance loop over the surface's lights and
// the illuminate/solar bodies of light shaders (lighting.cpp).
#pragma once

#include "exec.h"

namespace slander::detail {

// Advances an illuminance frame to its next light with an active point: sets f.light, f.mask
// (= f.run & lit & cone) and the globals L (surface -> light), Cl, Ol. false when none is left.
bool illuminance_next(Exec& x, Frame& f);
// illuminate/solar: narrows f.mask to the points inside the cone, sets L, marks lit points.
void light_body_begin(Exec& x, Frame& f, const Instruction& in);

}  // namespace slander::detail
