// MicroGrid: the contract between the scene side of the renderer and the hider.
// After a grid has been diced, shaded and projected, the renderer hands the hider a *view* of it
// in raster space: nu x nv vertices (row-major, vertex (u,v) at index v*nu + u), each with raster
// x, y (pixels, fractional; y grows downwards), camera-space depth z (> 0 in front of the eye),
// colour Ci and opacity Oi (RenderMan convention: Ci is already premultiplied by Oi), plus any
// arbitrary output variables (AOVs) the displays asked for. Micropolygon (u,v), 0 <= u < nu-1,
// 0 <= v < nv-1, is the quad of vertices (u,v) (u+1,v) (u+1,v+1) (u,v+1).
// The hider never keeps the pointers beyond SampleBuffer::insert, so the grid's arrays may be
// reused as soon as insert returns.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace dice {

// Object id 0 means "no object" (background): the renderer numbers its objects from 1.
inline constexpr std::uint32_t kNoObject = 0;

// One arbitrary output variable on a grid, structure of arrays: data[c][vertex] for c <
// components (1 for float, 3 for colour/point/vector/normal). Matched by name against the
// AovSpec list the SampleBuffer was built with; AOVs the displays do not ask for are ignored,
// and requested AOVs a grid does not carry read as 0 on that grid.
struct MicroGridAov {
  std::string_view name;
  int components = 1;
  const float* data[3] = {nullptr, nullptr, nullptr};
};

struct MicroGrid {
  int nu = 0;  // vertices per row (>= 2 for any micropolygon to exist)
  int nv = 0;  // rows of vertices (>= 2)
  const float* x = nullptr;  // raster x per vertex
  const float* y = nullptr;  // raster y per vertex
  const float* z = nullptr;  // camera-space depth per vertex
  const float* ci[3] = {nullptr, nullptr, nullptr};  // Ci r, g, b per vertex (premultiplied)
  const float* oi[3] = {nullptr, nullptr, nullptr};  // Oi r, g, b per vertex
  std::span<const MicroGridAov> aovs;
  std::uint32_t object_id = kNoObject;
  // Matte: the grid hides what is behind it but contributes no colour and no alpha.
  bool matte = false;
  // ShadingInterpolation "constant": each micropolygon takes the values of its first vertex
  // (u,v) everywhere; otherwise ("smooth") values are interpolated across it (Gouraud).
  bool flat = false;
  // Motion: ntimes >= 2 positions per vertex at times[0..ntimes), ascending, stored time-major
  // in tx/ty/tz (vertex i at time k: [k * nu * nv + i]); x/y/z are then ignored. Positions at a
  // sample's time are interpolated linearly between the two surrounding times (clamped).
  int ntimes = 0;
  const float* times = nullptr;
  const float* tx = nullptr;
  const float* ty = nullptr;
  const float* tz = nullptr;
  // Sides 1: per micropolygon ((nu-1) x (nv-1), row-major), nonzero = faces away, not sampled.
  const std::uint8_t* hidden = nullptr;
  // The CSG primitive node (CsgTree) this grid's surface bounds; -1: not part of a solid.
  int csg_node = -1;
  // Level of detail: only samples whose LOD value (SampleBuffer::sample_lod, uniform in [0,1)
  // and stratified per pixel) lies in [lod_lo, lod_hi) see this grid (a DetailRange transition).
  float lod_lo = 0.0f, lod_hi = 1.0f;
};

}  // namespace dice
