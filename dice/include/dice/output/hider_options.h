// HiderOptions: every RIB option that shapes sampling, filtering and quantization, gathered by
// the SceneBuilder (Format, CropWindow, Clipping, PixelSamples, PixelFilter, Exposure, Quantize,
// Hider "hidden" "jitter"/"depthfilter") and read by SampleBuffer, resolve and the displays.
// Defaults are RISpec 3.2's (Table 4.3/4.4).
#pragma once

#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "dice/output/pixel_filter.h"

namespace dice {

// A half-open rectangle of pixels: x0 <= x < x1, y0 <= y < y1, in whole-image raster pixels.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// Quantize "rgba"/"z" one min max ditheramplitude: value = clamp(round(one*v + dither*r), min,
// max) with r uniform in [-1,1]. one == 0 means float output (no quantization).
struct Quantize {
  int one = 255;
  int min = 0;
  int max = 255;
  float dither = 0.5f;
  bool is_float() const { return one == 0; }
};

// How the depth of a pixel is made from the depths of its samples (Hider "depthfilter").
// midpoint: each sample's depth is the mean of its nearest and second-nearest opaque surfaces
// (the nearest alone if there is no second), then the minimum over the pixel's samples.
enum class DepthFilter { min, max, average, midpoint };

bool parse_depth_filter(std::string_view name, DepthFilter& out);

// A ClippingPlane in raster terms: a hit at raster (x, y) and camera depth z is removed when
// (a x + b y + c) * (perspective ? z : 1) + e z + d > 0 (Camera::raster_clip_plane makes it).
struct RasterClipPlane {
  float a = 0, b = 0, c = 0, e = 0, d = 0;
  bool perspective = false;
  bool clips(float x, float y, float z) const {
    return (a * x + b * y + c) * (perspective ? z : 1.0f) + e * z + d > 0.0f;
  }
};

class CsgTree;

struct HiderOptions {
  // Format
  int xres = 640;
  int yres = 480;
  float pixel_aspect = 1.0f;
  // CropWindow as whole-image pixels (see crop_window_pixels); default: the whole image.
  // An empty rect means "whole image" too.
  PixelRect crop;
  // Clipping: camera-space depths outside [near_clip, far_clip] are not visible.
  float near_clip = std::numeric_limits<float>::epsilon();
  float far_clip = std::numeric_limits<float>::infinity();
  // PixelSamples (values < 1 become 1).
  int xsamples = 2;
  int ysamples = 2;
  // Hider "hidden" "jitter" [1]: stratified jittered positions; 0: sample centres of the strata.
  bool jitter = true;
  DepthFilter depth_filter = DepthFilter::min;
  // Seed mixed into every per-pixel hash (the sample positions and dither depend only on the
  // seed and the pixel, never on threads or bucket order).
  unsigned seed = 0;
  // PixelFilter
  PixelFilter filter;  // gaussian 2 2
  // Exposure: colour = (colour * gain) ^ (1/gamma); alpha, z and AOVs untouched.
  float gain = 1.0f;
  float gamma = 1.0f;
  // Quantize "rgba" and "z".
  Quantize quantize_rgba{255, 0, 255, 0.5f};
  Quantize quantize_z{0, 0, 0, 0.0f};
  // A fragment is fully opaque (hides everything behind it, early-out) when each opacity
  // channel is >= opaque_threshold.
  float opaque_threshold = 0.9999f;
  // The depth (z output) of a sample is that of its front-most fragment whose every opacity
  // channel is >= z_threshold (Option "limits" "zthreshold" in other renderers).
  float z_threshold = 0.996f;
  // The object id (picking) and the AOVs of a sample are those of its front-most fragment whose
  // mean opacity is >= pick_threshold.
  float pick_threshold = 0.1f;

  // Motion blur (Shutter open close): with close > open every sample gets a time in
  // [open, close], stratified and paired with the pixel's position strata (see sample_buffer.h);
  // moving grids (MicroGrid::ntimes > 1) are sampled at each sample's time.
  float shutter_open = 0.0f, shutter_close = 0.0f;
  bool motion_blur() const { return shutter_close > shutter_open; }
  // Depth of field (thin lens): each sample gets a point (lu, lv) on the unit lens disk; a vertex
  // at camera depth z is seen displaced by (dof_kx lu, dof_ky lv) * (dof_inv_focus - 1/z) raster
  // pixels (Camera::coc_scale_x/y, 1/focaldistance). dof_kx == 0: a pinhole.
  float dof_kx = 0.0f, dof_ky = 0.0f, dof_inv_focus = 0.0f;
  bool depth_of_field() const { return dof_kx != 0.0f || dof_ky != 0.0f; }
  // ClippingPlane, tested per sample hit.
  std::vector<RasterClipPlane> clip_planes;
  // Solid (CSG) tree: grids with MicroGrid::csg_node >= 0 are resolved per sample through it.
  std::shared_ptr<const CsgTree> csg;
  // The frame camera's matrices (row vectors), written into depth maps (zfile / shadow
  // displays): world → camera, and world → screen with the screen window mapped to [-1,1]².
  float world_to_camera[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  float world_to_screen[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

  // The crop rect actually used: `crop` clamped to the image, or the whole image if empty.
  PixelRect crop_or_full() const;
};

// RISpec CropWindow rounding: x0 = clamp(ceil(xres*xmin), 0, xres-1), last x =
// clamp(ceil(xres*xmax - 1), 0, xres-1), likewise y; returned half-open (last + 1).
PixelRect crop_window_pixels(int xres, int yres, float xmin, float xmax, float ymin, float ymax);

}  // namespace dice
