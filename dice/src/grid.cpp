// Grid storage, projection to raster, geometric normals and crack-preventing edge snapping.
#include "dice/grid.h"

#include <algorithm>
#include <cmath>

namespace dice {

void Grid::allocate(int nu_, int nv_) {
  nu = nu_, nv = nv_;
  size_t n = size();
  P.resize(n), N.resize(n), Ng.resize(n), dPdu.resize(n), dPdv.resize(n);
  u.resize(n), v.resize(n), s.resize(n), t.resize(n);
  Cs.resize(n), Os.resize(n);
  Ci.resize(0), Oi.resize(0), raster.resize(0);
  vars.clear();
  motion_times.clear();
  motion_P.clear();
  has_N = false;
  std::fill(edge_segments, edge_segments + 4, 0);
  for (auto& spans : edge_spans) spans.clear();
}

const GridVar* Grid::find_var(const std::string& name) const {
  for (auto& v : vars)
    if (v.name == name) return &v;
  return nullptr;
}

void Grid::project(const Camera& cam) {
  size_t n = size();
  raster.resize(n);
  for (size_t i = 0; i < n; ++i) {
    V3 r = cam.to_raster(V3(P.x[i], P.y[i], P.z[i]));
    raster.x[i] = r.x, raster.y[i] = r.y, raster.z[i] = r.z;
  }
}

void Grid::compute_geometric_normals(bool flip) {
  float sign = flip ? -1.0f : 1.0f;
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      size_t k = index(i, j);
      V3 a = dPdu.get(k), b = dPdv.get(k);
      V3 c = a.cross(b);
      float len = c.length();
      if (!(len > 1e-12f * std::max(1e-30f, a.length() * b.length())) || len == 0) {
        // Degenerate derivative (a pole, a collapsed edge): use the differences of the
        // neighbouring points, looking one row/column inwards.
        int i0 = std::max(0, i - 1), i1 = std::min(nu - 1, i + 1);
        int j0 = std::max(0, j - 1), j1 = std::min(nv - 1, j + 1);
        V3 du_ = P.get(index(i1, j)) - P.get(index(i0, j));
        V3 dv_ = P.get(index(i, j1)) - P.get(index(i, j0));
        if (du_.length2() == 0) {
          int jj = j == 0 ? std::min(nv - 1, 1) : std::max(0, nv - 2);
          du_ = P.get(index(i1, jj)) - P.get(index(i0, jj));
        }
        if (dv_.length2() == 0) {
          int ii = i == 0 ? std::min(nu - 1, 1) : std::max(0, nu - 2);
          dv_ = P.get(index(ii, j1)) - P.get(index(ii, j0));
        }
        c = du_.cross(dv_);
        len = c.length();
      }
      c = len > 0 ? c * (sign / len) : V3(0, 0, 0);
      Ng.set(k, c);
    }
  }
}

namespace {
// Snaps points (start + k*stride), k = 0..count-1, to the polyline through every `step`-th point.
void snap_line(Vec3Array& a, size_t start, size_t stride, int count, int step) {
  if (step <= 1) return;
  for (int k = 0; k < count - 1; k += step) {
    int k1 = std::min(k + step, count - 1);
    V3 p0 = a.get(start + stride * size_t(k)), p1 = a.get(start + stride * size_t(k1));
    for (int m = k + 1; m < k1; ++m) {
      float t = float(m - k) / float(k1 - k);
      a.set(start + stride * size_t(m), p0 * (1 - t) + p1 * t);
    }
  }
}
}  // namespace

void Grid::snap_edges() {
  auto step_of = [](int segments, int points) {
    int grid_segments = points - 1;
    if (segments <= 0 || segments >= grid_segments) return 1;
    return std::max(1, grid_segments / segments);
  };
  // top v=0 (row 0), right u=1 (last column), bottom v=1 (last row), left u=0 (column 0).
  const size_t start[4] = {0, index(nu - 1, 0), index(0, nv - 1), 0};
  const size_t stride[4] = {1, size_t(nu), 1, size_t(nu)};
  const int points[4] = {nu, nv, nu, nv};
  for (int k = 0; k < 4; ++k) {
    if (edge_spans[k].empty()) {
      snap_line(P, start[k], stride[k], points[k], step_of(edge_segments[k], points[k]));
      continue;
    }
    for (const EdgeSpan& sp : edge_spans[k]) {
      if (sp.first < 0 || sp.count <= 0 || sp.first + sp.count > points[k] - 1) continue;
      snap_line(P, start[k] + stride[k] * size_t(sp.first), stride[k], sp.count + 1,
                step_of(sp.segments, sp.count + 1));
    }
  }
}

}  // namespace dice
