// SL spline(), smoothstep() and filterstep() (RISpec 3.2.1 §15.1).
//
// spline([basis,] t, f1 ... fn): t is clamped to [0,1] and mapped onto the curve's segments.
// Knot rules per basis (nknots >= 4 always):
//   catmull-rom (default), bspline: any n >= 4, n-3 segments, step 1. With catmull-rom,
//       spline(0) == f2 and spline(1) == f(n-1): the first and last values only shape tangents.
//   bezier:  n = 3k+4 (4, 7, 10, ...), step 3; curve passes through f1, f4, f7, ... (the spec's
//       "4n+3" reads as this rule, which is what Aqsis and PRMan accept).
//   hermite: n = 2k+4 (4, 6, 8, ...), knots are (value, tangent) pairs, step 2.
//   linear:  any n >= 4: piecewise linear through f2 ... f(n-1); f1 and fn are unused.
//   power:   n = 4k+4, each group of 4 are polynomial coefficients (RiBasis power basis), step 4.
// A knot count that does not fit its basis is a fault: reported, and the result is f2 (never a
// read past the array).
//
// filterstep(edge, s1, s2, filter): the step function step(edge, x) averaged over x ∈ [s1,s2]
// with the filter's kernel (box, triangle, catmull-rom, gaussian) spanning that interval; result
// in [0,1], 0 when the whole interval is below the edge. s1 == s2 degenerates to step(edge, s1).
// The one-value SL form filterstep(edge, s) uses the interval s ± w/2 where the VM computes
// w = width * (|Du(s) du| + |Dv(s) dv|).
#pragma once

#include <Imath/ImathVec.h>

#include <cstdint>
#include <optional>
#include <string_view>

#include "lib_common.h"

namespace slander::lib {

enum class SplineBasis : std::uint8_t { CatmullRom, BSpline, Bezier, Hermite, Linear, Power };

std::optional<SplineBasis> spline_basis_from_name(std::string_view name);  // "catmull-rom", ...
// True when nknots fits the basis' rule above.
bool spline_knot_count_valid(SplineBasis basis, int nknots);

// Scalar forms over a knot array (the array form of SL spline; the list form packs its args).
float spline(SplineBasis basis, float t, const float* knots, int nknots,
             const FaultSink& fault = {});
Imath::V3f spline(SplineBasis basis, float t, const Imath::V3f* knots, int nknots,
                  const FaultSink& fault = {});

// Batch: knots[k] is the k-th knot operand (uniform or varying). ncomp = 1 (float) or 3
// (triples: knots3[k] per knot). Returns false (after one fault report) on a bad knot count, in
// which case out receives knot 2 (index 1).
bool spline_batch(SplineBasis basis, FloatArg t, const FloatArg* knots, int nknots, float* out,
                  int n, Mask mask = nullptr, const FaultSink& fault = {});
bool spline_batch3(SplineBasis basis, FloatArg t, const TripleArg* knots, int nknots, float* ox,
                   float* oy, float* oz, int n, Mask mask = nullptr, const FaultSink& fault = {});

float smoothstep(float edge0, float edge1, float x);

enum class FilterKind : std::uint8_t { Box, Triangle, CatmullRom, Gaussian };
// "box", "triangle", "catmull-rom", "gaussian" (also "b-spline"? no: unknown names → nullopt;
// the VM falls back to the default catmull-rom, since unknown options are ignored in SL).
std::optional<FilterKind> filter_kind_from_name(std::string_view name);

float filterstep(float edge, float s1, float s2, FilterKind filter = FilterKind::CatmullRom);
// Batch of the two-value form: out[i] = filterstep(edge[i], s1[i], s2[i], filter).
void filterstep_batch(FloatArg edge, FloatArg s1, FloatArg s2, FilterKind filter, float* out,
                      int n, Mask mask = nullptr);

}  // namespace slander::lib
