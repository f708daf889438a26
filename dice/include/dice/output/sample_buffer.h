// SampleBuffer: the stochastic hider's per-bucket sample store (one per worker thread, reused
// from bucket to bucket with reset(); not thread-safe itself).
//   reset(bucket)   lays out jittered stratified sample positions over the bucket's pixels plus
//                   the filter margin (sample_region()); positions depend only on the pixel
//                   coordinates and HiderOptions::seed, so output is independent of scheduling.
//   insert(grid)    samples every micropolygon of a raster-space MicroGrid exactly as the
//                   bilinear patch of its corners (bilinear_quad.h): a non-folding one by its
//                   outline's exact-sign edge functions and a tie rule, so micropolygons sharing
//                   an edge never double-cover a sample or leave a gap, a folding one by the
//                   roots of its inversion; z and (unless flat) Ci, Oi, AOVs are interpolated
//                   bilinearly at the sample's (u, v); samples outside [near_clip, far_clip] are rejected, and a
//                   micropolygon with a vertex at or behind the eye (z <= 0 or not finite) is
//                   dropped (the scene side splits at the eye plane). Opaque fragments replace
//                   what is behind them (early-out); transparent ones are kept in a depth list.
//   Motion blur and depth of field (HiderOptions::motion_blur/depth_of_field): each sample also
//                   has a time in the shutter interval and a point on the lens, stratified
//                   separately (xs*ys strata each) and paired with the position strata by a
//                   per-pixel permutation, so they too depend only on the pixel. Moving grids
//                   (and every grid when the lens is open) go through a second sampler that
//                   places each micropolygon's vertices at the sample's time and lens point
//                   before the same exact coverage test; static scenes never touch it.
//   CSG             hits on solids' surfaces (MicroGrid::csg_node) are all kept per sample and
//                   resolved through HiderOptions::csg when compositing (see csg.h).
//   resolve(block)  composites each sample front to back (Ci, Oi premultiplied; matte fragments
//                   hide but add nothing), then filters samples to pixels with normalised
//                   weights; depth per the depth filter over the pixel's own samples; object id
//                   = the id most samples of the pixel picked (ties: the nearest); AOVs filtered.
// The renderer must insert every grid whose raster bound touches sample_region(), which is
// larger than the bucket by the filter margin (neighbouring buckets sample the margin again).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "dice/output/aov.h"
#include "dice/output/hider_options.h"
#include "dice/output/micro_grid.h"
#include "dice/output/pixel_block.h"

namespace dice {

namespace output_detail {
struct BilinearQuad;
}

// A raster-space rectangle (floating-point pixels).
struct RasterBox {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct HiderStats {
  std::uint64_t grids = 0;
  std::uint64_t micropolygons = 0;       // micropolygons whose bound met the sample region
  std::uint64_t sample_tests = 0;        // point-in-triangle tests
  std::uint64_t fragments = 0;           // visible hits kept (opaque or transparent)
  std::uint64_t culled_micropolygons = 0;  // dropped: vertex behind the eye, all clipped, etc.
  void add(const HiderStats& o);
};

class SampleBuffer {
 public:
  SampleBuffer(const HiderOptions& options, std::vector<AovSpec> aovs);

  // Start a new bucket (pixels, whole-image raster coordinates). Clears all samples.
  void reset(const PixelRect& bucket);

  // The pixels whose samples this buffer holds (bucket + filter margin, not clamped to the image)
  // and the same area as a raster box: grids whose bound misses it need not be inserted.
  const PixelRect& sample_pixels() const { return sample_pixels_; }
  RasterBox sample_region() const;
  const PixelRect& bucket() const { return bucket_; }

  void insert(const MicroGrid& grid);

  // Resolve the bucket into `block` (resized to the bucket); see the file comment.
  void resolve(PixelBlock& block) const;

  // Filter margin in pixels on each side: ceil(width/2 - 0.5).
  static int margin(float filter_width);

  // --- introspection (tests, the viewer's statistics) ---
  int samples_per_pixel() const { return xs_ * ys_; }
  // Sample k (0 <= k < samples_per_pixel) of pixel (px, py) in sample_pixels(): raster position
  // (NaN, and an empty SampleValue below, for a sample the buffer does not hold).
  bool holds(int px, int py, int k) const;
  float sample_x(int px, int py, int k) const;
  float sample_y(int px, int py, int k) const;
  // The sample's time (shutter open when there is no motion blur) and lens point (unit disk;
  // 0, 0 for a pinhole).
  float sample_time(int px, int py, int k) const;
  float sample_lens_u(int px, int py, int k) const;
  float sample_lens_v(int px, int py, int k) const;
  // The sample's level-of-detail value in [0, 1): a per-pixel rotation of the golden-ratio
  // sequence over k, so each pixel's samples spread evenly (see MicroGrid::lod_lo).
  float sample_lod(int px, int py, int k) const;
  // Composited sample values (front-to-back over all fragments): rgb colour, alpha (mean of
  // the three opacity channels composited), depth (see HiderOptions::z_threshold; +inf when
  // nothing), winning object id, and how many fragments the sample holds.
  struct SampleValue {
    float r = 0, g = 0, b = 0, a = 0;
    float z = std::numeric_limits<float>::infinity();
    float z2 = std::numeric_limits<float>::infinity();  // second-nearest opaque depth
    std::uint32_t id = kNoObject;
    int fragments = 0;
  };
  SampleValue sample_value(int px, int py, int k) const;
  const HiderStats& stats() const { return stats_; }
  const HiderOptions& options() const { return options_; }
  const std::vector<AovSpec>& aovs() const { return aovs_; }

 private:
  struct Fragment {
    float z;
    float ci[3];
    float oi[3];
    std::uint32_t id;
    bool matte;
    std::int16_t csg;   // CSG primitive node, or -1
    std::int32_t next;  // next fragment of the same sample's transparent list, or -1
  };
  // Composites sample `sample` front to back into `out` and the picked fragment's AOVs into
  // aov_out (aov_floats_ values; zeros when nothing is picked). `order` is scratch space.
  void composite(size_t sample, SampleValue& out, float* aov_out,
                 std::vector<std::int32_t>& order) const;
  // Appends the sample's visible CSG hits nearer than zo to `order` (sorted among themselves).
  void csg_survivors(size_t s, float zo, std::vector<std::int32_t>& order) const;
  // One micropolygon with raster corners qx, qy and grid vertices vi (corner loop order) over
  // the samples in its bound: the bilinear patch (output_detail::BilinearQuad) is set up only
  // when a sample lies in the bound.
  void insert_quad(const float* qx, const float* qy, const int* vi, const MicroGrid& grid,
                   const int* aov_map);
  // The extents of a grid's vertex rows and columns (false when a vertex is not finite or not in
  // front of the eye).
  static bool vertex_extents(const float* X, const float* Y, const float* Z, int nu, int nv,
                             float* col_lo, float* col_hi, float* row_lo, float* row_hi);
  void layout_time_and_lens();
  // Lens stratum -> point on the unit disk (jitter ju, jv in [0,1)), and the stratum's bound
  // (u0, u1, v0, v1) over every jitter.
  void lens_point(int stratum, float ju, float jv, float& lu, float& lv) const;
  void lens_bound(int stratum, float out[4]) const;
  // Moving grids and depth of field (sample_blur.cpp).
  void insert_blurred(const MicroGrid& grid, const int* aov_map);
  // Records a hit of sample s at depth z with bilinear weights w[0..3] on grid vertices
  // vi[0..3] (defined in sample_deposit.h, shared by both samplers).
  inline void deposit(size_t s, float z, const float* w, const int* vi, int flat_vertex,
                      const MicroGrid& grid, const int* aov_map);
  float lod_of_sample(size_t s) const;
  size_t sample_index(int px, int py, int k) const {
    return (size_t(py - sample_pixels_.y0) * size_t(sample_pixels_.width()) +
            size_t(px - sample_pixels_.x0)) * size_t(xs_ * ys_) + size_t(k);
  }

  HiderOptions options_;
  std::vector<AovSpec> aovs_;
  int aov_floats_ = 0;  // sum of components
  int xs_ = 1, ys_ = 1;
  PixelRect bucket_;
  PixelRect sample_pixels_;
  // Per sample (index = ((py - y0) * w + (px - x0)) * spp + k):
  std::vector<float> sx_, sy_;
  std::vector<float> st_;             // time (motion blur only)
  std::vector<float> slu_, slv_;      // lens point (depth of field only)
  // Per pixel, stratum j -> the sample k in that time stratum (motion blur) or else lens
  // stratum (depth of field only): the blurred sampler visits one stratum at a time.
  std::vector<std::int32_t> stratum_sample_;
  std::vector<std::int32_t> csg_list_;  // head of the sample's CSG hit list, or -1 (solids only)
  mutable std::vector<std::uint8_t> csg_parity_;  // composite() scratch
  std::vector<std::int32_t> opaque_;  // index into fragments_ of the nearest opaque, or -1
  std::vector<float> opaque_z_;       // its depth (+inf: none), the early-out test
  std::vector<float> opaque_z2_;      // second-nearest opaque depth (midpoint depth filter)
  std::vector<std::int32_t> list_;    // head of the sample's transparent fragment list, or -1
  std::vector<Fragment> fragments_;
  std::vector<float> fragment_aovs_;  // aov_floats_ per fragment
  HiderStats stats_;
  // insert() scratch: vertex column then row extents, micropolygon columns meeting the region.
  std::vector<float> edge_lo_, edge_hi_;
  std::vector<std::uint8_t> meets_;
  // resolve() scratch: composited samples, their AOVs, separable filter weights.
  mutable std::vector<SampleValue> resolve_values_;
  mutable std::vector<float> resolve_aovs_, resolve_wx_, resolve_wy_;
  mutable std::vector<std::int32_t> resolve_order_;
};

}  // namespace dice
