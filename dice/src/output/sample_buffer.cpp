// The stochastic hider's sampling half: sample positions and exact micropolygon coverage.
// Each quad micropolygon is the bilinear patch of its corners (bilinear_quad.h): a non-folding
// one is covered inside its outline, by edge functions evaluated in double from float inputs,
// always with the edge's endpoints in a canonical (lexicographic) order, so the micropolygons
// on either side of an edge compute the very same number with opposite signs; a sample exactly
// on an edge (value 0) belongs to the side whose directed edge satisfies the tie rule (dy < 0,
// or dy == 0 and dx > 0), which is the same as nudging the sample by an infinitesimal
// (1, epsilon): never both sides, never neither. A covered sample's (u, v) comes from inverting
// the patch; depth and values are bilinear there. Folding patches are sampled by inversion.
// Visible hits become fragments: an opaque one replaces the sample's opaque slot when nearer;
// transparent ones go on the sample's list (composited in resolve.cpp).
#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "dice/output/sample_buffer.h"
#include "bilinear_quad.h"
#include "sample_deposit.h"
#include "sample_hash.h"

namespace dice {

namespace {

float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The strata [g0, g1] (pixel * n + sub-stratum, counted from the region's first pixel p0; the
// region ends before pixel p1) whose samples can lie in the raster range [lo, hi].
inline bool strata_in(float lo, float hi, int p0, int p1, int n, int& g0, int& g1) {
  // Relative to the region's first pixel; a sample of stratum g (g = pixel * n + sub-stratum)
  // lies in [g, g + 1] / n up to a few ulps of the raster coordinate.
  const double tol = (std::fabs(double(lo)) + std::fabs(double(hi)) + 1.0) * 0x1p-20;
  const double a = (double(lo) - tol - double(p0)) * double(n);
  const double b = (double(hi) + tol - double(p0)) * double(n);
  const double last = double(p1 - p0) * double(n) - 1.0;
  if (!(b >= 0.0) || !(a <= last + 1.0)) return false;
  g0 = int(std::max(0.0, std::ceil(a) - 1.0));
  g1 = int(std::min(last, std::floor(b)));
  return g0 <= g1;
}

}  // namespace

void HiderStats::add(const HiderStats& o) {
  grids += o.grids;
  micropolygons += o.micropolygons;
  sample_tests += o.sample_tests;
  fragments += o.fragments;
  culled_micropolygons += o.culled_micropolygons;
}

SampleBuffer::SampleBuffer(const HiderOptions& options, std::vector<AovSpec> aovs)
    : options_(options), aovs_(std::move(aovs)) {
  // Limits: bad options never make a bucket unbounded.
  options_.xsamples = std::clamp(options_.xsamples, 1, 64);
  options_.ysamples = std::clamp(options_.ysamples, 1, 64);
  auto width = [](float w) { return std::isfinite(w) ? clampf(w, 0.01f, 32.0f) : 2.0f; };
  options_.filter.xwidth = width(options_.filter.xwidth);
  options_.filter.ywidth = width(options_.filter.ywidth);
  xs_ = options_.xsamples;
  ys_ = options_.ysamples;
  for (AovSpec& a : aovs_) {
    a.components = a.components >= 3 ? 3 : 1;
    aov_floats_ += a.components;
  }
}

int SampleBuffer::margin(float filter_width) {
  return std::max(0, int(std::ceil(double(filter_width) * 0.5 - 0.5)));
}

RasterBox SampleBuffer::sample_region() const {
  return {float(sample_pixels_.x0), float(sample_pixels_.y0), float(sample_pixels_.x1),
          float(sample_pixels_.y1)};
}

void SampleBuffer::reset(const PixelRect& bucket) {
  bucket_ = bucket;
  if (bucket_.x1 < bucket_.x0) bucket_.x1 = bucket_.x0;
  if (bucket_.y1 < bucket_.y0) bucket_.y1 = bucket_.y0;
  const int mx = margin(options_.filter.xwidth), my = margin(options_.filter.ywidth);
  sample_pixels_ = {bucket_.x0 - mx, bucket_.y0 - my, bucket_.x1 + mx, bucket_.y1 + my};
  if (bucket_.empty()) sample_pixels_ = {bucket_.x0, bucket_.y0, bucket_.x0, bucket_.y0};
  const size_t spp = size_t(xs_) * size_t(ys_);
  const size_t n = size_t(sample_pixels_.width()) * size_t(sample_pixels_.height()) * spp;
  sx_.resize(n);
  sy_.resize(n);
  opaque_.assign(n, -1);
  opaque_z_.assign(n, std::numeric_limits<float>::infinity());
  opaque_z2_.assign(n, std::numeric_limits<float>::infinity());
  list_.assign(n, -1);
  csg_list_.clear();  // allocated by the first hit on a solid
  fragments_.clear();
  fragment_aovs_.clear();
  stats_ = {};
  size_t s = 0;
  for (int py = sample_pixels_.y0; py < sample_pixels_.y1; ++py)
    for (int px = sample_pixels_.x0; px < sample_pixels_.x1; ++px) {
      const std::uint32_t h = output_detail::hash_pixel_base(px, py, options_.seed);
      for (int j = 0; j < ys_; ++j)
        for (int i = 0; i < xs_; ++i, ++s) {
          const int k = j * xs_ + i;
          float jx = 0.5f, jy = 0.5f;
          if (options_.jitter) {  // = hash_unit(px, py, k, 0 and 1, seed)
            jx = output_detail::hash_to_unit(output_detail::hash_pixel_from(h, k, 0));
            jy = output_detail::hash_to_unit(output_detail::hash_pixel_from(h, k, 1));
          }
          sx_[s] = float(px) + (float(i) + jx) / float(xs_);
          sy_[s] = float(py) + (float(j) + jy) / float(ys_);
          // Keep the sample strictly inside its pixel despite float rounding.
          if (sx_[s] >= float(px + 1)) sx_[s] = std::nextafter(float(px + 1), float(px));
          if (sy_[s] >= float(py + 1)) sy_[s] = std::nextafter(float(py + 1), float(py));
        }
    }
  if (options_.motion_blur() || options_.depth_of_field()) layout_time_and_lens();
}

void SampleBuffer::lens_point(int stratum, float ju, float jv, float& lu, float& lv) const {
  // Polar strata: xs rings of equal area (r = sqrt) by ys sectors; each stratum is an annular
  // sector, so lens_bound() can bound it exactly.
  const float a = (float(stratum % xs_) + ju) / float(xs_);
  const float b = (float(stratum / xs_) + jv) / float(ys_);
  const float r = std::sqrt(std::min(a, 1.0f)), phi = 2.0f * float(M_PI) * b;
  lu = r * std::cos(phi);
  lv = r * std::sin(phi);
}

void SampleBuffer::lens_bound(int stratum, float out[4]) const {
  const float r0 = std::sqrt(float(stratum % xs_) / float(xs_));
  const float r1 = std::sqrt(float(stratum % xs_ + 1) / float(xs_));
  const float p0 = 2.0f * float(M_PI) * float(stratum / xs_) / float(ys_);
  const float p1 = 2.0f * float(M_PI) * float(stratum / xs_ + 1) / float(ys_);
  float u0 = 1e30f, u1 = -1e30f, v0 = 1e30f, v1 = -1e30f;
  auto add = [&](float r, float p) {
    const float u = r * std::cos(p), v = r * std::sin(p);
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  };
  for (float r : {r0, r1}) {
    add(r, p0), add(r, p1);
    for (int q = 0; q <= 4; ++q) {  // axis directions inside the sector reach the extremes
      const float p = float(q) * 0.5f * float(M_PI);
      if (p > p0 && p < p1) add(r, p);
    }
  }
  constexpr float kPad = 1e-5f;  // float rounding of cos/sin
  out[0] = u0 - kPad, out[1] = u1 + kPad, out[2] = v0 - kPad, out[3] = v1 + kPad;
}

void SampleBuffer::layout_time_and_lens() {
  // Times and lens points are stratified like the positions (xs*ys strata each), and paired
  // with the position strata through a per-pixel permutation so that time, lens and position
  // are uncorrelated; every value depends only on the pixel, the sample and the seed.
  const int spp = xs_ * ys_;
  const size_t n = sx_.size();
  const bool motion = options_.motion_blur(), lens = options_.depth_of_field();
  st_.assign(motion ? n : 0, options_.shutter_open);
  slu_.assign(lens ? n : 0, 0.0f);
  slv_.assign(lens ? n : 0, 0.0f);
  stratum_sample_.assign(n, 0);
  std::vector<int> perm(static_cast<size_t>(spp));
  const unsigned seed = options_.seed;
  auto permute = [&](int px, int py, int dim) {
    for (int i = 0; i < spp; ++i) perm[size_t(i)] = i;
    for (int i = spp - 1; i > 0; --i) {
      const int j = int(output_detail::hash_pixel(px, py, i, dim, seed) % std::uint32_t(i + 1));
      std::swap(perm[size_t(i)], perm[size_t(j)]);
    }
  };
  const float t0 = options_.shutter_open, dt = options_.shutter_close - options_.shutter_open;
  size_t s = 0;
  for (int py = sample_pixels_.y0; py < sample_pixels_.y1; ++py)
    for (int px = sample_pixels_.x0; px < sample_pixels_.x1; ++px, s += size_t(spp)) {
      if (motion) {
        permute(px, py, 2);
        for (int k = 0; k < spp; ++k) {
          const float j = options_.jitter ? output_detail::hash_unit(px, py, k, 3, seed) : 0.5f;
          st_[s + size_t(k)] = t0 + dt * std::min((float(perm[size_t(k)]) + j) / float(spp), 1.0f);
          stratum_sample_[s + size_t(perm[size_t(k)])] = k;
        }
      }
      if (lens) {
        permute(px, py, 4);
        for (int k = 0; k < spp; ++k) {
          const int stratum = perm[size_t(k)];
          const float ju = options_.jitter ? output_detail::hash_unit(px, py, k, 5, seed) : 0.5f;
          const float jv = options_.jitter ? output_detail::hash_unit(px, py, k, 6, seed) : 0.5f;
          float lu, lv;
          lens_point(stratum, ju, jv, lu, lv);
          slu_[s + size_t(k)] = lu;
          slv_[s + size_t(k)] = lv;
          if (!motion) stratum_sample_[s + size_t(stratum)] = k;
        }
      }
    }
}

bool SampleBuffer::holds(int px, int py, int k) const {
  return px >= sample_pixels_.x0 && px < sample_pixels_.x1 && py >= sample_pixels_.y0 &&
         py < sample_pixels_.y1 && k >= 0 && k < xs_ * ys_;
}

float SampleBuffer::sample_x(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  const size_t s = (size_t(py - sample_pixels_.y0) * size_t(sample_pixels_.width()) +
                    size_t(px - sample_pixels_.x0)) * size_t(xs_ * ys_) + size_t(k);
  return sx_[s];
}

float SampleBuffer::sample_y(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  const size_t s = (size_t(py - sample_pixels_.y0) * size_t(sample_pixels_.width()) +
                    size_t(px - sample_pixels_.x0)) * size_t(xs_ * ys_) + size_t(k);
  return sy_[s];
}

float SampleBuffer::lod_of_sample(size_t s) const {
  const size_t spp = size_t(xs_ * ys_), w = size_t(sample_pixels_.width());
  const int k = int(s % spp);
  const size_t p = s / spp;
  const int px = sample_pixels_.x0 + int(p % w), py = sample_pixels_.y0 + int(p / w);
  const float v = output_detail::hash_unit(px, py, 0, 7, options_.seed) + float(k) * 0.618034f;
  return v - std::floor(v);
}

float SampleBuffer::sample_lod(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  return lod_of_sample(sample_index(px, py, k));
}

float SampleBuffer::sample_time(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  return st_.empty() ? options_.shutter_open : st_[sample_index(px, py, k)];
}

float SampleBuffer::sample_lens_u(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  return slu_.empty() ? 0.0f : slu_[sample_index(px, py, k)];
}

float SampleBuffer::sample_lens_v(int px, int py, int k) const {
  if (!holds(px, py, k)) return std::numeric_limits<float>::quiet_NaN();
  return slv_.empty() ? 0.0f : slv_[sample_index(px, py, k)];
}

void SampleBuffer::insert(const MicroGrid& grid) {
  ++stats_.grids;
  if (grid.nu < 2 || grid.nv < 2 || !grid.x || !grid.y || !grid.z) return;
  if (sample_pixels_.empty()) return;
  // Which grid AOV feeds each requested AOV (-1: none, reads 0).
  int aov_map_small[16];
  std::vector<int> aov_map_big;
  int* aov_map = aov_map_small;
  if (aovs_.size() > 16) {
    aov_map_big.resize(aovs_.size());
    aov_map = aov_map_big.data();
  }
  for (size_t k = 0; k < aovs_.size(); ++k) {
    aov_map[k] = -1;
    for (size_t g = 0; g < grid.aovs.size(); ++g)
      if (grid.aovs[g].name == aovs_[k].name) {
        aov_map[k] = int(g);
        break;
      }
  }
  const bool moving = grid.ntimes >= 2 && grid.times && grid.tx && grid.ty && grid.tz;
  if (moving || options_.depth_of_field()) {
    insert_blurred(grid, aov_map);
    return;
  }
  const float rx0 = float(sample_pixels_.x0), ry0 = float(sample_pixels_.y0);
  const float rx1 = float(sample_pixels_.x1), ry1 = float(sample_pixels_.y1);
  const float near_clip = options_.near_clip, far_clip = options_.far_clip;
  const float* X = grid.x;
  const float* Y = grid.y;
  const float* Z = grid.z;
  const int nu = grid.nu, nv = grid.nv;
  // A grid reaches several buckets, and each sees only part of it. One pass over the vertices
  // finds the extent of every vertex row (y) and column (x) and whether every vertex is usable
  // (finite, in front of the eye); rows and columns of micropolygons whose vertices' extent
  // misses the sample region are then skipped without bounding each micropolygon. A grid with
  // an unusable vertex is bounded micropolygon by micropolygon (and those are dropped).
  edge_lo_.resize(size_t(nu) + size_t(nv));
  edge_hi_.resize(size_t(nu) + size_t(nv));
  float* col_lo = edge_lo_.data();
  float* col_hi = edge_hi_.data();
  float* row_lo = col_lo + nu;
  float* row_hi = col_hi + nu;
  const bool clean = vertex_extents(X, Y, Z, nu, nv, col_lo, col_hi, row_lo, row_hi);
  meets_.assign(size_t(nu - 1), 1);
  int u_first = 0, u_last = nu - 2;
  if (clean) {
    u_first = nu, u_last = -1;
    for (int u = 0; u + 1 < nu; ++u) {
      const bool meets = !(std::max(col_hi[u], col_hi[u + 1]) < rx0 ||
                           std::min(col_lo[u], col_lo[u + 1]) >= rx1);
      meets_[size_t(u)] = meets;
      if (meets) u_first = std::min(u_first, u), u_last = u;
    }
  }
  for (int v = 0; v + 1 < nv; ++v) {
    if (clean && (std::max(row_hi[v], row_hi[v + 1]) < ry0 ||
                  std::min(row_lo[v], row_lo[v + 1]) >= ry1))
      continue;
    for (int u = u_first; u <= u_last; ++u) {
      if (!meets_[size_t(u)]) continue;
      if (grid.hidden && grid.hidden[v * (nu - 1) + u]) continue;
      const int i00 = v * nu + u, i10 = i00 + 1, i01 = i00 + nu, i11 = i01 + 1;
      const int idx[4] = {i00, i10, i11, i01};
      float bx0 = X[i00], bx1 = X[i00], by0 = Y[i00], by1 = Y[i00];
      float zmin = Z[i00], zmax = Z[i00];
      bool bad = false;
      for (int c = 1; c < 4; ++c) {
        const float x = X[idx[c]], y = Y[idx[c]], z = Z[idx[c]];
        bx0 = std::min(bx0, x);
        bx1 = std::max(bx1, x);
        by0 = std::min(by0, y);
        by1 = std::max(by1, y);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
      }
      if (!clean)
        for (int c = 0; c < 4; ++c) {
          const float x = X[idx[c]], y = Y[idx[c]], z = Z[idx[c]];
          if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || z <= 0.0f) bad = true;
        }
      if (bx1 < rx0 || bx0 >= rx1 || by1 < ry0 || by0 >= ry1) continue;
      ++stats_.micropolygons;
      if (bad || zmax < near_clip || zmin > far_clip) {
        ++stats_.culled_micropolygons;
        continue;
      }
      const float qx[4] = {X[i00], X[i10], X[i11], X[i01]};
      const float qy[4] = {Y[i00], Y[i10], Y[i11], Y[i01]};
      insert_quad(qx, qy, idx, grid, aov_map);
    }
  }
}

bool SampleBuffer::vertex_extents(const float* X, const float* Y, const float* Z, int nu, int nv,
                                  float* col_lo, float* col_hi, float* row_lo, float* row_hi) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::fill(col_lo, col_lo + nu, kInf);
  std::fill(col_hi, col_hi + nu, -kInf);
  bool clean = true;
  for (int v = 0; v < nv; ++v) {
    const float* xr = X + size_t(v) * size_t(nu);
    const float* yr = Y + size_t(v) * size_t(nu);
    const float* zr = Z + size_t(v) * size_t(nu);
    int u = 0;
    float lo = kInf, hi = -kInf;
#if defined(__SSE2__)
    // (The extents only matter for clean grids, which hold no NaN: min/max order is moot.)
    __m128 vlo = _mm_set1_ps(kInf), vhi = _mm_set1_ps(-kInf);
    __m128 ok = _mm_castsi128_ps(_mm_set1_epi32(-1));
    const __m128 zero = _mm_setzero_ps();
    for (; u + 4 <= nu; u += 4) {
      const __m128 x = _mm_loadu_ps(xr + u), y = _mm_loadu_ps(yr + u), z = _mm_loadu_ps(zr + u);
      vlo = _mm_min_ps(vlo, y);
      vhi = _mm_max_ps(vhi, y);
      _mm_storeu_ps(col_lo + u, _mm_min_ps(_mm_loadu_ps(col_lo + u), x));
      _mm_storeu_ps(col_hi + u, _mm_max_ps(_mm_loadu_ps(col_hi + u), x));
      // Finite: v * 0 == 0 (NaN and infinities give NaN); in front: z > 0.
      const __m128 fin = _mm_and_ps(_mm_cmpeq_ps(_mm_mul_ps(x, zero), zero),
                                    _mm_cmpeq_ps(_mm_mul_ps(y, zero), zero));
      ok = _mm_and_ps(ok, _mm_and_ps(fin, _mm_cmpgt_ps(z, zero)));  // z > 0 fails for NaN, inf ok
      ok = _mm_and_ps(ok, _mm_cmpeq_ps(_mm_mul_ps(z, zero), zero));
    }
    alignas(16) float l4[4], h4[4];
    _mm_store_ps(l4, vlo);
    _mm_store_ps(h4, vhi);
    lo = std::min({l4[0], l4[1], l4[2], l4[3]});
    hi = std::max({h4[0], h4[1], h4[2], h4[3]});
    clean = clean && _mm_movemask_ps(ok) == 0xf;
#endif
    for (; u < nu; ++u) {
      const float x = xr[u], y = yr[u], z = zr[u];
      lo = std::min(lo, y), hi = std::max(hi, y);
      col_lo[u] = std::min(col_lo[u], x), col_hi[u] = std::max(col_hi[u], x);
      clean = clean && std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && z > 0.0f;
    }
    row_lo[v] = lo, row_hi[v] = hi;
  }
  return clean;
}


void SampleBuffer::insert_quad(const float* qx, const float* qy, const int* vi,
                               const MicroGrid& grid, const int* aov_map) {
  // The samples that can lie in the corners' bound: sample (i, j) of pixel (px, py) lies in
  // stratum px + [i, i+1)/xs, py + [j, j+1)/ys (up to float rounding, hence the tolerance of
  // strata_in), so only the strata the bound reaches are visited. The candidates inside the
  // bound are gathered without branching, a chunk at a time; the patch is set up on the first
  // non-empty chunk (most micropolygons smaller than the sample spacing have none), then each
  // chunk is tested and its hits deposited. Samples are independent, so visiting them in
  // strata order instead of pixel order deposits the same fragments in every sample.
  const float bx0 = std::min({qx[0], qx[1], qx[2], qx[3]});
  const float bx1 = std::max({qx[0], qx[1], qx[2], qx[3]});
  const float by0 = std::min({qy[0], qy[1], qy[2], qy[3]});
  const float by1 = std::max({qy[0], qy[1], qy[2], qy[3]});
  int gx0, gx1, gy0, gy1;
  if (!strata_in(bx0, bx1, sample_pixels_.x0, sample_pixels_.x1, xs_, gx0, gx1) ||
      !strata_in(by0, by1, sample_pixels_.y0, sample_pixels_.y1, ys_, gy0, gy1))
    return;
  const float* Z = grid.z;
  // Occlusion early-out: a hit's depth is a convex blend of the corners' (float rounding
  // within 7 ulps), so below zlow never; a sample whose cut depth is at or before zlow would
  // ignore the hit (deposit: behind the nearest opaque fragment it only updates the
  // second-nearest depth, which only the midpoint depth filter reads), so it is not inverted.
  const float zmin = std::min({Z[vi[0]], Z[vi[1]], Z[vi[2]], Z[vi[3]]});
  const float zlow = zmin - std::fabs(zmin) * 4e-6f;
  const bool keeps_z2 = grid.csg_node < 0 && options_.depth_filter == DepthFilter::midpoint;
  const float* zcut = keeps_z2 ? opaque_z2_.data() : opaque_z_.data();
  std::uint64_t tests = 0;
  output_detail::BilinearQuad q;
  int state = 0;  // 0: not set up, 1: set up, -1: no area (covers nothing)
  auto hit_at = [&](size_t s, float u, float v) {
    float w[4];
    output_detail::quad_weights(u, v, w);
    const float z = w[0] * Z[vi[0]] + w[1] * Z[vi[1]] + w[2] * Z[vi[2]] + w[3] * Z[vi[3]];
    deposit(s, z, w, vi, vi[0], grid, aov_map);
  };
  auto hit = [&](size_t s) {
    float u, v;
    output_detail::quad_uv(q, sx_[s], sy_[s], u, v);
    hit_at(s, u, v);
  };
  constexpr int kChunk = 64;
  std::uint32_t cs[kChunk + 1];
  int n = 0;
  // The outline test of a non-folding patch over the chunk: the four edge functions in double
  // (two samples at a time in SSE2 doubles where available: the same IEEE operations, so the
  // same numbers, as one by one), combined branch-free; a dead (zero-length) edge passes.
  auto flush = [&] {
    if (state == 0) state = output_detail::setup_quad(qx, qy, q) ? 1 : -1;
    if (state < 0) {  // no area: covers nothing (and is not counted as tested)
      n = 0;
      return;
    }
    tests += std::uint64_t(n);
    if (q.folds) {
      // A folding patch: the roots of its inversion, both layers where it overlaps itself.
      for (int c = 0; c < n; ++c) {
        const size_t s = cs[c];
        if (zlow >= zcut[s]) continue;
        float us[2], vs[2];
        const int r = output_detail::folded_uv(q, sx_[s], sy_[s], us, vs);
        for (int k = 0; k < r; ++k) hit_at(s, us[k], vs[k]);
      }
      n = 0;
      return;
    }
    const bool own0 = q.owns[0] | !q.live[0], own1 = q.owns[1] | !q.live[1];
    const bool own2 = q.owns[2] | !q.live[2], own3 = q.owns[3] | !q.live[3];
    int c = 0;
#if defined(__SSE2__)
    const __m128d all = _mm_castsi128_pd(_mm_set1_epi32(-1)), none = _mm_setzero_pd();
    const __m128d zero = _mm_setzero_pd();
    const __m128d vown0 = own0 ? all : none, vown1 = own1 ? all : none;
    const __m128d vown2 = own2 ? all : none, vown3 = own3 ? all : none;
    auto passes = [&](__m128d e, __m128d own) {
      return _mm_or_pd(_mm_cmpgt_pd(e, zero), _mm_and_pd(_mm_cmpeq_pd(e, zero), own));
    };
    // The edges' terms in registers (hit() writes memory the compiler cannot tell from q).
    __m128d vsg[4], vdx[4], vdy[4], vex[4], vey[4];
    for (int e = 0; e < 4; ++e) {
      vsg[e] = _mm_set1_pd(q.sign[e]), vdx[e] = _mm_set1_pd(q.edx[e]);
      vdy[e] = _mm_set1_pd(q.edy[e]), vex[e] = _mm_set1_pd(q.ex[e]), vey[e] = _mm_set1_pd(q.ey[e]);
    }
    auto edge = [&](__m128d X, __m128d Y, int e) {
      return _mm_mul_pd(vsg[e], _mm_sub_pd(_mm_mul_pd(vdx[e], _mm_sub_pd(Y, vey[e])),
                                           _mm_mul_pd(vdy[e], _mm_sub_pd(X, vex[e]))));
    };
    for (; c + 2 <= n; c += 2) {
      const size_t s0 = cs[c], s1 = cs[c + 1];
      const __m128d X = _mm_set_pd(double(sx_[s1]), double(sx_[s0]));
      const __m128d Y = _mm_set_pd(double(sy_[s1]), double(sy_[s0]));
      const int inside = _mm_movemask_pd(
          _mm_and_pd(_mm_and_pd(passes(edge(X, Y, 0), vown0), passes(edge(X, Y, 1), vown1)),
                     _mm_and_pd(passes(edge(X, Y, 2), vown2), passes(edge(X, Y, 3), vown3))));
      if ((inside & 1) && !(zlow >= zcut[s0])) hit(s0);
      if ((inside & 2) && !(zlow >= zcut[s1])) hit(s1);
    }
#endif
    for (; c < n; ++c) {
      const size_t s = cs[c];
      const double X = sx_[s], Y = sy_[s];
      bool inside = true;
      const bool own[4] = {own0, own1, own2, own3};
      for (int e = 0; e < 4; ++e) {
        const double v = q.sign[e] * (q.edx[e] * (Y - q.ey[e]) - q.edy[e] * (X - q.ex[e]));
        inside = inside & ((v > 0.0) | ((v == 0.0) & own[e]));
      }
      if (inside && !(zlow >= zcut[s])) hit(s);
    }
    n = 0;
  };
  const int spp = xs_ * ys_;
  const size_t row_samples = size_t(sample_pixels_.width()) * size_t(spp);
  const int px0 = gx0 / xs_, i0 = gx0 % xs_;
  for (int gy = gy0; gy <= gy1; ++gy) {
    const size_t row = size_t(gy / ys_) * row_samples + size_t(gy % ys_) * size_t(xs_);
    size_t pixel = row + size_t(px0) * size_t(spp);
    int sub = i0;
    for (int gx = gx0; gx <= gx1; ++gx) {
      const size_t si = pixel + size_t(sub);
      if (++sub == xs_) sub = 0, pixel += size_t(spp);
      const float x = sx_[si], y = sy_[si];
      cs[n] = std::uint32_t(si);
      n += (x >= bx0) & (x <= bx1) & (y >= by0) & (y <= by1);
      if (n == kChunk) flush();
    }
  }
  if (n > 0) flush();
  stats_.sample_tests += tests;
}

}  // namespace dice
