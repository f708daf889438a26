// Grid: what dicing produces and shading consumes. nu × nv points (u varies fastest), every
// quantity a structure-of-arrays (x[], y[], z[] per vector), in camera space. After shading the
// same grid carries Ci/Oi and each point's raster position, which the hider samples and the
// debugger uses to splat a variable's grid of values into the image.
//
//   Primitive::dice --> Grid {P, N, Ng, dPdu, dPdv, u, v, s, t, du, dv, Cs, Os, primvars}
//   shading (slander) --> P (displaced), N, Ci, Oi, outputs
//   Grid::project   --> raster {x, y, z} per point --> hider
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dice/camera.h"

namespace dice {

// Three float arrays of equal length.
struct Vec3Array {
  std::vector<float> x, y, z;
  void resize(size_t n) { x.resize(n), y.resize(n), z.resize(n); }
  size_t size() const { return x.size(); }
  V3 get(size_t i) const { return V3(x[i], y[i], z[i]); }
  void set(size_t i, const V3& v) { x[i] = v.x, y[i] = v.y, z[i] = v.z; }
  void fill(const V3& v) {
    std::fill(x.begin(), x.end(), v.x), std::fill(y.begin(), y.end(), v.y);
    std::fill(z.begin(), z.end(), v.z);
  }
};

enum class VarType { Float, Color, Point, Vector, Normal, Matrix, String };

// A primitive variable interpolated onto the grid (beyond the standard ones), bound to the
// shader parameter of the same name. `components` floats per point (per array element times
// array length), stored component-major: data[c * npoints + i]. Uniform ones hold one point.
struct GridVar {
  std::string name;
  VarType type = VarType::Float;
  int components = 1;  // floats per element × array_size
  int array_size = 1;
  bool uniform = false;
  std::vector<float> data;
  std::vector<std::string> strings;  // VarType::String (always uniform)
};

struct Grid {
  int nu = 0, nv = 0;  // points per row, rows
  size_t size() const { return size_t(nu) * size_t(nv); }
  size_t index(int i, int j) const { return size_t(j) * size_t(nu) + size_t(i); }

  Vec3Array P, N, Ng, dPdu, dPdv;  // camera space
  std::vector<float> u, v, s, t;   // per point
  float du = 0, dv = 0;            // parametric spacing (uniform over the grid)
  Vec3Array Cs, Os;                // per point (filled from the attribute when not a primvar)
  bool has_N = false;              // N came from a primitive variable (else N = Ng)
  std::vector<GridVar> vars;
  // Motion blur: the times of the primitive's motion samples (empty: static) and camera-space P
  // at each later time (motion_P[k - 1] at motion_times[k]; P itself is at motion_times[0],
  // where the grid is shaded).
  std::vector<float> motion_times;
  std::vector<Vec3Array> motion_P;

  // After shading:
  Vec3Array Ci, Oi;
  // Raster position (x, y) and camera depth (z), per point, after displacement.
  Vec3Array raster;
  // Segments each boundary edge presents to its neighbours (top v=0, right u=1, bottom v=1,
  // left u=0); 0 = no constraint. See docs/dice.md (cracks).
  int edge_segments[4] = {0, 0, 0, 0};
  // Stitching across split depths: stretches of a boundary edge (grid segments [first, first +
  // count) from its start) that present `segments` segments to the neighbour there. A side with
  // spans uses them instead of edge_segments.
  struct EdgeSpan {
    int first = 0, count = 0, segments = 0;
  };
  std::vector<EdgeSpan> edge_spans[4];

  // Allocates every standard array for nu × nv points (no per-point allocation afterwards).
  void allocate(int nu_, int nv_);
  const GridVar* find_var(const std::string& name) const;
  // Fills `raster` from P through the camera.
  void project(const Camera& cam);
  // Ng = normalize(dPdu × dPdv) (flipped when `flip`), computed from the diced derivatives;
  // where they degenerate (a pole), from finite differences of P over the grid.
  void compute_geometric_normals(bool flip);
  // Moves the points of each boundary edge whose edge_segments (or span) is coarser than the
  // grid onto the coarse edge's polyline, so that the neighbour diced at that coarser rate
  // meets it exactly.
  void snap_edges();
  size_t micropolygons() const {
    return nu > 1 && nv > 1 ? size_t(nu - 1) * size_t(nv - 1) : 0;
  }
};

}  // namespace dice
