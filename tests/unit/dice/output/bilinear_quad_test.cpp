// Micropolygons sampled as bilinear patches: coverage of a twisted (bow-tie) micropolygon, the
// bilinear depth of a non-planar one, a collapsed edge, both layers of a fold, against the
// analytic answers. Two triangles split along a diagonal get each of these wrong.
#include <gtest/gtest.h>

#include <cmath>

#include "dice/output/sample_buffer.h"
#include "test_grid.h"

using dice::HiderOptions;
using dice::SampleBuffer;
using dice_test::OwnedGrid;

namespace {

HiderOptions options(int xs) {
  HiderOptions o;
  o.xres = 64;
  o.yres = 64;
  o.xsamples = xs;
  o.ysamples = xs;
  o.jitter = true;
  o.filter = {dice::FilterType::box, 1.0f, 1.0f};
  return o;
}

// A single micropolygon with corners c[0..3] in loop order (grid (0,0) (1,0) (1,1) (0,1)) and
// depths z[0..3]; opacity 0.5 keeps every layer, 1 gives the depth of the nearest.
OwnedGrid quad(const float cx[4], const float cy[4], const float cz[4], float opacity = 0.5f) {
  OwnedGrid g = OwnedGrid::rect(0, 0, 1, 1, 1, 2, 2, {1, 1, 1}, {opacity, opacity, opacity});
  static constexpr int kVertex[4] = {0, 1, 3, 2};  // loop corner -> grid index
  for (int c = 0; c < 4; ++c) {
    g.x[size_t(kVertex[c])] = cx[c];
    g.y[size_t(kVertex[c])] = cy[c];
    g.z[size_t(kVertex[c])] = cz[c];
  }
  return g;
}

}  // namespace

TEST(DiceBilinear, BowTieCoversItsTwoTriangles) {
  // Corners (0,0) (2,0) (0,2) (2,2) in loop order, scaled by 12 and moved by 4: the patch is
  // x = 2(u + v - 2uv), y = 2v, so a row at height y spans [y, 2 - y]: the bow tie
  // |x - 1| <= |y - 1| (area 2, half of the square), which two triangles split along a
  // diagonal would cover as the whole lower-left triangle plus the upper-left one.
  const float s = 12, o = 4;
  const float cx[4] = {o, o + 2 * s, o, o + 2 * s}, cy[4] = {o, o, o + 2 * s, o + 2 * s};
  const float cz[4] = {1, 2, 3, 4};
  OwnedGrid g = quad(cx, cy, cz, 1.0f);
  SampleBuffer sb(options(4), {});
  sb.reset({0, 0, 32, 32});
  sb.insert(g.view());
  const dice::PixelRect& r = sb.sample_pixels();
  int wrong = 0, covered = 0, expected = 0;
  double max_dz = 0;
  for (int py = r.y0; py < r.y1; ++py)
    for (int px = r.x0; px < r.x1; ++px)
      for (int k = 0; k < sb.samples_per_pixel(); ++k) {
        const double x = (sb.sample_x(px, py, k) - o) / s, y = (sb.sample_y(px, py, k) - o) / s;
        const bool in = y >= 0 && y <= 2 && std::fabs(x - 1) <= std::fabs(y - 1);
        const auto v = sb.sample_value(px, py, k);
        // Samples within 1e-4 of the outline may go either way (float positions).
        const bool near_edge = std::fabs(std::fabs(x - 1) - std::fabs(y - 1)) < 1e-4 ||
                               std::fabs(y) < 1e-4 || std::fabs(y - 2) < 1e-4;
        if ((v.fragments > 0) != in && !near_edge) ++wrong;
        covered += v.fragments > 0;
        expected += in;
        if (v.fragments == 1 && in && !near_edge && std::fabs(y - 1) > 1e-3) {
          // Analytic (u, v): v = y / 2, u = (x / 2 - v) / (1 - 2v); depth is bilinear there.
          const double vv = y / 2, uu = (x / 2 - vv) / (1 - 2 * vv);
          const double z = (1 - uu) * (1 - vv) * 1 + uu * (1 - vv) * 2 + uu * vv * 3 + (1 - uu) * vv * 4;
          max_dz = std::max(max_dz, std::fabs(double(v.z) - z));
        }
      }
  EXPECT_EQ(wrong, 0);
  EXPECT_NEAR(covered, expected, 2);
  // Area 2 (in units of s²) at 16 samples per pixel.
  EXPECT_NEAR(double(covered), 2.0 * s * s * 16, 2.0 * s * s * 16 * 0.03);
  EXPECT_LT(max_dz, 1e-4);
}

TEST(DiceBilinear, NonPlanarQuadHasBilinearDepth) {
  // A square outline whose corners lie on a hyperbolic paraboloid: z = 1 + u + v - 2uv·1.5.
  // Two triangles along the 0-2 diagonal would put z = 1.25 at the centre; the patch has 1.625.
  const float cx[4] = {4, 28, 28, 4}, cy[4] = {4, 4, 28, 28};
  const float cz[4] = {1, 2, 0.5f, 2};
  OwnedGrid g = quad(cx, cy, cz, 1.0f);
  SampleBuffer sb(options(2), {});
  sb.reset({0, 0, 32, 32});
  sb.insert(g.view());
  const dice::PixelRect& r = sb.sample_pixels();
  int covered = 0;
  double max_dz = 0;
  for (int py = r.y0; py < r.y1; ++py)
    for (int px = r.x0; px < r.x1; ++px)
      for (int k = 0; k < sb.samples_per_pixel(); ++k) {
        const double x = sb.sample_x(px, py, k), y = sb.sample_y(px, py, k);
        const auto v = sb.sample_value(px, py, k);
        const bool in = x > 4 && x < 28 && y > 4 && y < 28;
        ASSERT_EQ(v.fragments, in ? 1 : 0) << x << "," << y;
        if (!in) continue;
        ++covered;
        const double u = (x - 4) / 24, w = (y - 4) / 24;
        const double z = (1 - u) * (1 - w) * 1 + u * (1 - w) * 2 + u * w * 0.5 + (1 - u) * w * 2;
        max_dz = std::max(max_dz, std::fabs(double(v.z) - z));
      }
  EXPECT_EQ(covered, 24 * 24 * 4);
  EXPECT_LT(max_dz, 1e-5);
}

TEST(DiceBilinear, CollapsedEdgeCoversItsTriangle) {
  // Corners 1 and 2 coincide (a pole): the patch is the triangle (4,4) (28,16) (4,28).
  const float cx[4] = {4, 28, 28, 4}, cy[4] = {4, 16, 16, 28};
  const float cz[4] = {1, 1, 1, 1};
  OwnedGrid g = quad(cx, cy, cz);
  SampleBuffer sb(options(2), {});
  sb.reset({0, 0, 32, 32});
  sb.insert(g.view());
  const dice::PixelRect& r = sb.sample_pixels();
  int wrong = 0;
  for (int py = r.y0; py < r.y1; ++py)
    for (int px = r.x0; px < r.x1; ++px)
      for (int k = 0; k < sb.samples_per_pixel(); ++k) {
        const double x = sb.sample_x(px, py, k), y = sb.sample_y(px, py, k);
        // Inside: x > 4, and between the lines from (4,4) and (4,28) to (28,16).
        const double top = 4 + (x - 4) * 0.5, bottom = 28 - (x - 4) * 0.5;
        const bool in = x > 4 && y > top && y < bottom;
        const bool edge = std::fabs(y - top) < 1e-4 || std::fabs(y - bottom) < 1e-4;
        if ((sb.sample_value(px, py, k).fragments == 1) != in && !edge) ++wrong;
        EXPECT_LE(sb.sample_value(px, py, k).fragments, 1);
      }
  EXPECT_EQ(wrong, 0);
}

// Preimages of p under the patch, found independently of the hider: Newton's method from a
// lattice of starts, converged roots inside [0,1]² deduplicated. `ambiguous` when a root lies
// within 1e-3 of the square's edge or where the Jacobian nearly vanishes (the fold's rim).
int preimages(const float cx[4], const float cy[4], double px, double py, bool& ambiguous) {
  auto eval = [&](double u, double v, double& x, double& y) {
    const double w[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
    x = y = 0;
    for (int c = 0; c < 4; ++c) x += w[c] * cx[c], y += w[c] * cy[c];
  };
  double roots[8][2];
  int n = 0;
  ambiguous = false;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      double u = (i + 0.5) / 5, v = (j + 0.5) / 5;
      bool ok = false;
      for (int it = 0; it < 60; ++it) {
        double x, y;
        eval(u, v, x, y);
        const double fx = x - px, fy = y - py;
        if (fx * fx + fy * fy < 1e-22) {
          ok = true;
          break;
        }
        const double xu = (1 - v) * (cx[1] - cx[0]) + v * (cx[2] - cx[3]);
        const double yu = (1 - v) * (cy[1] - cy[0]) + v * (cy[2] - cy[3]);
        const double xv = (1 - u) * (cx[3] - cx[0]) + u * (cx[2] - cx[1]);
        const double yv = (1 - u) * (cy[3] - cy[0]) + u * (cy[2] - cy[1]);
        const double det = xu * yv - xv * yu;
        if (std::fabs(det) < 1e-12) break;
        u -= (fx * yv - fy * xv) / det;
        v -= (xu * fy - yu * fx) / det;
      }
      if (!ok || u < -1e-3 || u > 1 + 1e-3 || v < -1e-3 || v > 1 + 1e-3) continue;
      const double xu = (1 - v) * (cx[1] - cx[0]) + v * (cx[2] - cx[3]);
      const double yu = (1 - v) * (cy[1] - cy[0]) + v * (cy[2] - cy[3]);
      const double xv = (1 - u) * (cx[3] - cx[0]) + u * (cx[2] - cx[1]);
      const double yv = (1 - u) * (cy[3] - cy[0]) + u * (cy[2] - cy[1]);
      if (u < 1e-3 || u > 1 - 1e-3 || v < 1e-3 || v > 1 - 1e-3 ||
          std::fabs(xu * yv - xv * yu) < 1.0)
        ambiguous = true;
      bool dup = false;
      for (int k = 0; k < n; ++k)
        dup = dup || std::hypot(roots[k][0] - u, roots[k][1] - v) < 1e-6;
      if (!dup && n < 8) roots[n][0] = u, roots[n][1] = v, ++n;
    }
  return n;
}

TEST(DiceBilinear, FoldedQuadKeepsBothLayersAndZeroAreaNothing) {
  // Corner 2 pulled inside the triangle of the other three: the patch folds over itself near
  // corner 2, and where it does a sample sees both sheets (two fragments). Every sample's
  // fragment count must equal its number of preimages (found independently by Newton).
  const float cx[4] = {4, 28, 10, 4}, cy[4] = {4, 4, 10, 28};
  const float cz[4] = {2, 2, 1, 2};
  OwnedGrid g = quad(cx, cy, cz);
  SampleBuffer sb(options(2), {});
  sb.reset({0, 0, 32, 32});
  sb.insert(g.view());
  const dice::PixelRect& r = sb.sample_pixels();
  int doubles = 0, singles = 0, wrong = 0;
  for (int py = r.y0; py < r.y1; ++py)
    for (int px = r.x0; px < r.x1; ++px)
      for (int k = 0; k < sb.samples_per_pixel(); ++k) {
        const int n = sb.sample_value(px, py, k).fragments;
        bool ambiguous;
        const int want = preimages(cx, cy, sb.sample_x(px, py, k), sb.sample_y(px, py, k), ambiguous);
        if (!ambiguous && n != want) ++wrong;
        doubles += n == 2;
        singles += n == 1;
      }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(doubles, 25);
  EXPECT_GT(singles, 250);
  // Every corner on one line: no area, nothing covered.
  const float lx[4] = {4, 12, 20, 28}, ly[4] = {4, 12, 20, 28}, lz[4] = {1, 1, 1, 1};
  OwnedGrid line = quad(lx, ly, lz);
  SampleBuffer sb2(options(2), {});
  sb2.reset({0, 0, 32, 32});
  sb2.insert(line.view());
  int any = 0;
  const dice::PixelRect& r2 = sb2.sample_pixels();
  for (int py = r2.y0; py < r2.y1; ++py)
    for (int px = r2.x0; px < r2.x1; ++px)
      for (int k = 0; k < sb2.samples_per_pixel(); ++k) any += sb2.sample_value(px, py, k).fragments;
  EXPECT_EQ(any, 0);
}
