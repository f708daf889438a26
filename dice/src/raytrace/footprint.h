// Texture filtering at ray hits: ray cones. Every ray carries a cone (its width at the origin
// and its spread, radians: width grows by spread per unit length); at a hit the footprint is
// W = width + t * spread. When the hit object's shaders take derivatives (texture, environment,
// shadow, Du/Dv, area, calculatenormal, filterstep: builtins.def's BF_DERIV rows), each hit is
// shaded as a 2 x 2 stencil of points on its surface spanning that footprint, so the VM's
// finite differences (and the filter widths they give texture()) are the cone's:
//   q[0] the hit,  q[1] the hit + the footprint's axis along the ray's direction in the surface
//   (W / cos(incidence), the elongation of a cone meeting a slanted surface),  q[2] the hit + the
//   perpendicular axis (W),  q[3] both.
// The stencil's points interpolate the hit micropolygon's corners bilinearly (extrapolating past
// its edges when the footprint is larger), so s, t, P, N and the primitive variables all differ
// across it as they do across the surface.
#pragma once

#include "ray_scene.h"

namespace dice::detail {

// The four stencil points of `hit` (same grid and corners, other weights) for a ray of
// direction `dir` and footprint width W. A degenerate micropolygon gives four copies of the hit.
void footprint_stencil(const RayScene& scene, const RayHit& hit, const V3& dir, float W, RayHit q[4]);

// Whether the group's surface shader (or one of its lights) takes derivatives (a shadow() whose
// map is "raytrace", a constant or a parameter with that value, takes none).
bool needs_derivatives(const slander::ShaderGroup& group);

}  // namespace dice::detail
