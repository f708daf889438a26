// Internal: Points (points.cpp) and Curves (curves.cpp) builders.
//
//   Points --build_points--> ItemGroup of camera-facing discs
//   Curves --build_curves--> ItemGroup of curves, each a SurfacePiece per segment (ribbons)
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "surface.h"

namespace dice::detail {

// Cube root of |det| of the 3×3 part: how much the transform scales lengths.
float length_scale(const M44& m);

bool build_points(const std::vector<V3>& P, const std::shared_ptr<PrimitiveInfo>& info,
                  bool perspective, uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                  std::string* error);

struct CurvesInput {
  bool cubic = true, periodic = false;
  std::vector<int> nvertices;
  std::vector<V3> P;
  std::array<float, 16> vbasis{};  // RIB row-major (cubic)
  int vstep = 3;
};

bool build_curves(const CurvesInput& in, const std::shared_ptr<PrimitiveInfo>& info,
                  bool perspective, uint32_t object, uint64_t& seq, std::vector<PrimitivePtr>& out,
                  std::string* error);

}  // namespace dice::detail
