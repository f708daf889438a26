// Internal: NuPatch (nupatch.cpp) and its trim loops (trim.cpp).
//
//   TrimCurve --build_trim_loops--> TrimLoops (polylines in (u, v), shared by the attribute)
//   NuPatch   --build_nupatch--> one root per knot span --make_trimmed_piece--> pieces that
//             are dropped outside the loops and split finer where a loop crosses them
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "surface.h"

namespace dice {
// The current trim loops (RISpec TrimCurve), kept by the attributes; see trim.cpp.
struct TrimLoops {
  // Closed polylines in the patch's (u, v) parameter space, flattened from the trim NURBS.
  std::vector<std::vector<V2>> loops;
  bool keep_outside = false;  // Attribute "trimcurve" "sense" "outside"
  // Segment bound for fast rejection.
  float umin = 0, umax = 0, vmin = 0, vmax = 0;
  // Odd-winding rule: true when (u, v) lies in the kept region.
  bool keep(float u, float v) const;
  // 1 = rectangle entirely kept, 0 = entirely trimmed away, -1 = a loop crosses it.
  int classify(float u0, float u1, float v0, float v1) const;
};
}  // namespace dice

namespace dice::detail {

struct NuPatchParams {
  int nu = 0, uorder = 0, nv = 0, vorder = 0;
  std::vector<float> uknot, vknot;
  float umin = 0, umax = 1, vmin = 0, vmax = 1;
  std::vector<float> Pw;  // nu·nv homogeneous points (w·x, w·y, w·z, w)
  std::shared_ptr<const TrimLoops> trim;
};

// Appends one piece per non-empty knot span (clipped to [min, max]).
bool build_nupatch(const NuPatchParams& np, const std::shared_ptr<const PrimitiveInfo>& info,
                   uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                   std::string* error);

// Flattens the trim curves of one TrimCurve request; false with a message on bad input.
bool build_trim_loops(std::span<const int> ncurves, std::span<const int> order,
                      std::span<const float> knot, std::span<const float> min,
                      std::span<const float> max, std::span<const int> n, std::span<const float> u,
                      std::span<const float> v, std::span<const float> w, TrimLoops& out,
                      std::string* error);

// A SurfacePiece, or (when `trim` is set) a piece that honours the trim loops.
PrimitivePtr make_trimmed_piece(std::shared_ptr<const SurfaceRoot> root,
                                std::shared_ptr<const TrimLoops> trim);

}  // namespace dice::detail
