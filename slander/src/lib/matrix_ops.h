// SL matrix and transform helpers (RISpec 3.2.1 §15.2, §15.4).
//
// Convention (RenderMan, same as Imath): row vectors, P' = P · M, translation in row 3.
// A "current → space" matrix therefore transforms a current-space point p as p * M.
// translate/rotate/scale post-concatenate like RiTranslate/RiRotate/RiScale: the new transform is
// applied to points first, result = T · m (so transform(translate(m, t), p) == (p + t) · m).
// rotate() takes radians (RiRotate takes degrees).
#pragma once

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include "lib_common.h"

namespace slander::lib {

Imath::M44f sl_translate(const Imath::M44f& m, const Imath::V3f& t);
Imath::M44f sl_rotate(const Imath::M44f& m, float angle_radians, const Imath::V3f& axis);
Imath::M44f sl_scale(const Imath::M44f& m, const Imath::V3f& s);

float determinant(const Imath::M44f& m);
// Inverse; a singular (or non-finite) matrix is reported through fault and gives the identity
// (the same defined result OSL gives), ok = false.
Imath::M44f inverse(const Imath::M44f& m, bool* ok = nullptr, const FaultSink& fault = {});

bool matrix_equal(const Imath::M44f& a, const Imath::M44f& b);  // exact, component-wise

// comp(m, row, col) / setcomp: indices are floats in SL, floored; out of 0..3 is a fault (the
// result is 0 / the matrix unchanged), the return value says whether access was in bounds.
bool matrix_comp(const Imath::M44f& m, float row, float col, float* value,
                 const FaultSink& fault = {});
bool matrix_setcomp(Imath::M44f& m, float row, float col, float value,
                    const FaultSink& fault = {});

// Transforms. Points divide by the homogeneous w (a w of 0 leaves x,y,z undivided); vectors
// use the upper 3×3; normals use the inverse transpose of the upper 3×3 (pass the matrix that
// transforms points; a singular matrix gives the normal transformed by the adjugate, which has the
// right direction up to scale).
Imath::V3f transform_point(const Imath::M44f& m, const Imath::V3f& p);
Imath::V3f transform_vector(const Imath::M44f& m, const Imath::V3f& v);
Imath::V3f transform_normal(const Imath::M44f& m, const Imath::V3f& n);

// Batch transforms over SoA arrays; outputs may alias inputs.
void transform_points(const Imath::M44f& m, const TripleArg& in, float* ox, float* oy, float* oz,
                      int n, Mask mask = nullptr);
void transform_vectors(const Imath::M44f& m, const TripleArg& in, float* ox, float* oy,
                       float* oz, int n, Mask mask = nullptr);
void transform_normals(const Imath::M44f& m, const TripleArg& in, float* ox, float* oy,
                       float* oz, int n, Mask mask = nullptr);

// point rotate(point Q; float angle; point P1, P2): rotate Q by angle radians about the axis
// through P1 and P2 (right-hand rule about P2 - P1). P1 == P2 returns Q unchanged.
Imath::V3f rotate_point(const Imath::V3f& q, float angle, const Imath::V3f& p1,
                        const Imath::V3f& p2);

}  // namespace slander::lib
