// Internal: a micropolygon as the bilinear patch of its four raster-space corners, the hider's
// point-in-micropolygon test (as PRMan and Aqsis sample micropolygons), shared by the static
// sampler (sample_buffer.cpp) and the motion/lens sampler (sample_blur.cpp).
//
//   B(u, v) = a + b·u + c·v + d·u·v,  corners 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1) (the boundary
//   loop: grid vertices (u,v) (u+1,v) (u+1,v+1) (u,v+1)); depth and every shaded value are
//   interpolated bilinearly at the (u, v) a sample inverts to.
//
// The Jacobian of B is the bilinear blend of its four corner values, so when they agree in sign
// the patch does not fold and covers exactly the region inside its outline (the usual, convex
// micropolygon). Coverage is then decided by the outline's four edge functions, evaluated in
// double from float inputs with each edge's endpoints in canonical (lexicographic) order and
// the tie rule (dy < 0, or dy == 0 and dx > 0 owns the edge), so two micropolygons sharing an
// edge compute the very same number with opposite signs: never both, never neither. Only a
// covered sample is inverted (one quadratic) for its (u, v). A patch whose corner Jacobians
// disagree folds over itself in raster space (a twisted, non-planar micropolygon seen edge-on,
// or a non-convex or bow-tie outline): its coverage is the exact image of the unit square, a
// sample is covered by every root of the inversion inside [0,1]², and two roots are the two
// layers of the fold, both deposited. Zero-area patches (every corner Jacobian 0) cover nothing.
#pragma once

#include <algorithm>
#include <cmath>

namespace dice::output_detail {

struct BilinearQuad {
  // Patch coefficients (raster space, double).
  double ax, ay, bx, by, cx, cy, dx, dy;
  // Outline edges in canonical form (non-folding patches only): base point, direction, sign
  // of the canonical direction relative to the positive loop, and the tie rule. Zero-length
  // edges (a collapsed edge: a pole) are `live` false and always pass.
  double ex[4], ey[4], edx[4], edy[4], sign[4];
  bool owns[4], live[4];
  bool folds = false;
  float bx0, by0, bx1, by1;  // bound of the four corners
  // The inversion's per-patch terms (invert_quad): b × d and b × c.
  double bd, bc;
};

// Sets q up from the corners (loop order). False when the patch has no area.
inline bool setup_quad(const float* X, const float* Y, BilinearQuad& q) {
  const double x0 = X[0], y0 = Y[0], x1 = X[1], y1 = Y[1], x2 = X[2], y2 = Y[2], x3 = X[3],
               y3 = Y[3];
  q.ax = x0, q.ay = y0;
  q.bx = x1 - x0, q.by = y1 - y0;
  q.cx = x3 - x0, q.cy = y3 - y0;
  q.dx = x0 - x1 + x2 - x3, q.dy = y0 - y1 + y2 - y3;
  q.bd = q.bx * q.dy - q.by * q.dx;
  q.bc = q.bx * q.cy - q.by * q.cx;
  // Corner Jacobians: dB/du at v = 0 is (1 - 0), at v = 1 is (2 - 3); dB/dv at u = 0 is
  // (3 - 0), at u = 1 is (2 - 1).
  auto cross = [](double ux, double uy, double vx, double vy) { return ux * vy - uy * vx; };
  const double j00 = cross(x1 - x0, y1 - y0, x3 - x0, y3 - y0);
  const double j10 = cross(x1 - x0, y1 - y0, x2 - x1, y2 - y1);
  const double j11 = cross(x2 - x3, y2 - y3, x2 - x1, y2 - y1);
  const double j01 = cross(x2 - x3, y2 - y3, x3 - x0, y3 - y0);
  const bool pos = j00 > 0 || j10 > 0 || j11 > 0 || j01 > 0;
  const bool neg = j00 < 0 || j10 < 0 || j11 < 0 || j01 < 0;
  if (!pos && !neg) return false;
  if (!std::isfinite(j00 + j10 + j11 + j01)) return false;
  q.folds = pos && neg;
  q.bx0 = std::min({X[0], X[1], X[2], X[3]});
  q.bx1 = std::max({X[0], X[1], X[2], X[3]});
  q.by0 = std::min({Y[0], Y[1], Y[2], Y[3]});
  q.by1 = std::max({Y[0], Y[1], Y[2], Y[3]});
  if (q.folds) return true;
  // The positive loop: 0 1 2 3 when the Jacobian is positive, else 0 3 2 1.
  static constexpr int kPos[4] = {0, 1, 2, 3}, kNeg[4] = {0, 3, 2, 1};
  const int* loop = pos ? kPos : kNeg;
  for (int e = 0; e < 4; ++e) {
    const int p = loop[e], r = loop[(e + 1) & 3];
    const float px = X[p], py = Y[p], qx = X[r], qy = Y[r];
    const bool canonical = (px < qx) | ((px == qx) & (py < qy));
    const float cx0 = canonical ? px : qx, cy0 = canonical ? py : qy;
    const float cx1 = canonical ? qx : px, cy1 = canonical ? qy : py;
    q.ex[e] = cx0;
    q.ey[e] = cy0;
    q.edx[e] = double(cx1) - double(cx0);
    q.edy[e] = double(cy1) - double(cy0);
    q.sign[e] = canonical ? 1.0 : -1.0;
    const float ddx = qx - px, ddy = qy - py;
    q.owns[e] = ddy < 0.0f || (ddy == 0.0f && ddx > 0.0f);
    q.live[e] = ddx != 0.0f || ddy != 0.0f;
  }
  return true;
}

// The outline test of a non-folding patch (exact, with the tie rule).
inline bool outline_covers(const BilinearQuad& q, double sx, double sy) {
  for (int e = 0; e < 4; ++e) {
    if (!q.live[e]) continue;
    const double v = q.sign[e] * (q.edx[e] * (sy - q.ey[e]) - q.edy[e] * (sx - q.ex[e]));
    if (!(v > 0.0 || (v == 0.0 && q.owns[e]))) return false;
  }
  return true;
}

// The (u, v) of point (sx, sy): up to two solutions of B(u, v) = p. Returns how many, each in
// uv[k][0..1], not yet checked against [0,1]².
inline int invert_quad(const BilinearQuad& q, double sx, double sy, double uv[2][2]) {
  const double hx = sx - q.ax, hy = sy - q.ay;
  auto cross = [](double ux, double uy, double vx, double vy) { return ux * vy - uy * vx; };
  // h = b u + c v + d u v; crossing with (c + d u) leaves A u² + B u + C = 0.
  const double A = q.bd;  // cross(b, d)
  const double B = q.bc - cross(hx, hy, q.dx, q.dy);
  const double C = -cross(hx, hy, q.cx, q.cy);
  double us[2];
  int n = 0;
  const double scale = std::fabs(B) + std::fabs(A) + std::fabs(C);
  if (scale == 0.0) {
    us[n++] = 0.0;  // every u solves it (the point is a collapsed corner)
  } else if (std::fabs(A) <= 1e-12 * scale) {
    if (B != 0.0) us[n++] = -C / B;  // a parallelogram in u: linear
  } else {
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) {
      if (disc < -1e-12 * B * B) return 0;
      us[n++] = -B / (2.0 * A);  // a double root (the fold's edge), within rounding
    } else {
      // The stable pair: q / A and C / q.
      const double r = -0.5 * (B + std::copysign(std::sqrt(disc), B));
      us[n++] = r / A;
      if (r != 0.0) us[n++] = C / r;
    }
  }
  int out = 0;
  for (int k = 0; k < n; ++k) {
    const double u = us[k];
    // v from h - b u = v (c + d u), by least squares (whichever axis is larger).
    const double wx = q.cx + q.dx * u, wy = q.cy + q.dy * u;
    const double ww = wx * wx + wy * wy;
    double v;
    if (ww > 0.0) {
      v = ((hx - q.bx * u) * wx + (hy - q.by * u) * wy) / ww;
    } else {
      // c + d u = 0: the v edge collapses at this u; v is free, take the nearest to the
      // point along the u = const line of the other corners (its midpoint).
      v = 0.5;
    }
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    uv[out][0] = u;
    uv[out][1] = v;
    ++out;
  }
  return out;
}

// For a non-folding patch whose outline covers the point: the one (u, v), clamped to [0,1]².
inline void quad_uv(const BilinearQuad& q, double sx, double sy, float& u, float& v) {
  double uv[2][2];
  const int n = invert_quad(q, sx, sy, uv);
  double bu = 0.5, bv = 0.5, best = 1e300;
  for (int k = 0; k < n; ++k) {
    const double du = uv[k][0] < 0 ? -uv[k][0] : (uv[k][0] > 1 ? uv[k][0] - 1 : 0);
    const double dv = uv[k][1] < 0 ? -uv[k][1] : (uv[k][1] > 1 ? uv[k][1] - 1 : 0);
    if (du + dv < best) best = du + dv, bu = uv[k][0], bv = uv[k][1];
  }
  u = float(std::clamp(bu, 0.0, 1.0));
  v = float(std::clamp(bv, 0.0, 1.0));
}

// For a folding patch: the roots inside [0,1]² (tolerance 1e-9, shared edges must not open).
inline int folded_uv(const BilinearQuad& q, double sx, double sy, float u[2], float v[2]) {
  double uv[2][2];
  const int n = invert_quad(q, sx, sy, uv);
  constexpr double kTol = 1e-9;
  int out = 0;
  for (int k = 0; k < n; ++k) {
    if (uv[k][0] < -kTol || uv[k][0] > 1 + kTol || uv[k][1] < -kTol || uv[k][1] > 1 + kTol)
      continue;
    const float fu = float(std::clamp(uv[k][0], 0.0, 1.0)), fv = float(std::clamp(uv[k][1], 0.0, 1.0));
    if (out == 1 && fu == u[0] && fv == v[0]) continue;  // a double root
    u[out] = fu, v[out] = fv;
    ++out;
  }
  return out;
}

// Bilinear weights of corners 0..3 (loop order) at (u, v).
inline void quad_weights(float u, float v, float w[4]) {
  w[0] = (1 - u) * (1 - v);
  w[1] = u * (1 - v);
  w[2] = u * v;
  w[3] = (1 - u) * v;
}

}  // namespace dice::output_detail
