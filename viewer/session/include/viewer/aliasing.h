// Aliasing analysis of one variable over an object's grids (the seed's "spectral properties …
// to aid anti-aliasing"). Inputs per grid: the variable's values, its change per micropolygon
// along u and v as SL computes it (`Du(x) * du`, `Dv(x) * dv`, run by the VM on the grid) and
// the grid's raster positions. Outputs:
//   - per point: the change per micropolygon, the change per pixel (the raster-space gradient,
//     through the grid's raster mapping), the local frequency (cycles per micropolygon along u
//     and v, and cycles per pixel), and whether it exceeds half the pixel sampling rate;
//   - the 2-D power spectrum of the u×v image (FFTW) with the pixel sampling's Nyquist limit
//     mapped into the grid's frequency plane, and the grid's own Nyquist limit (its border);
//   - statistics: the fraction of the object's points that alias, the largest frequency, ...
//
// The local frequency along u at a point comes from the micropolygon changes y_n around it: for
// a sinusoid of Ω radians per micropolygon, y_{n-1} + y_{n+1} = 2 cos Ω · y_n at every n, so
// cos Ω = Σ y_n (y_{n-1} + y_{n+1}) / (2 Σ y_n²) over a 5×5 window (least squares: exact for a
// sinusoid whatever its phase and offset, the spectral centroid of the changes otherwise). The
// sign of Ω_v relative to Ω_u is that of Σ c_u c_v (central changes). The frequency in cycles per
// pixel is w = J^-T k (J: raster change per micropolygon step). A point aliases when
// |w_x| > xsamples / 2 or |w_y| > ysamples / 2 (PixelSamples). Frequencies above the grid's own
// Nyquist limit (half a cycle per micropolygon) fold back and cannot be told from the grid's
// values: where the grid's Nyquist limit (in pixels) is below the pixel sampling's, the point
// is counted as `grid_limited` (shade finer to see them).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "viewer/grid_values.h"
#include "viewer/inspector_image.h"

namespace buffy::viewer {

// PixelSamples of the scene: samples per pixel along x and y.
struct PixelSampling {
  float x = 1.0f;
  float y = 1.0f;
};

// Per-point flags of an aliasing analysis.
enum AliasFlag : std::uint8_t {
  kAliasMeasured =
      1,  // a frequency could be estimated (enough active neighbours, a raster mapping)
  kAliasAliasing = 2,     // its frequency exceeds half the pixel sampling rate
  kAliasGridLimited = 4,  // the grid's Nyquist limit (in pixels) is below the pixel sampling's
};

struct AliasGrid {
  int nu = 0, nv = 0;
  // Per point (nu * nv), the largest over the variable's channels:
  std::vector<float> change_u;      // |Du(x) * du|: change per micropolygon along u
  std::vector<float> change_v;      // |Dv(x) * dv|
  std::vector<float> change_pixel;  // |gradient in raster space|: change per pixel (0 unmeasured)
  std::vector<float> ku, kv;        // cycles per micropolygon along u, v (kv signed relative to ku)
  std::vector<float> frequency;     // cycles per pixel |w|
  std::vector<float> ratio;         // max(|w_x| / (xsamples/2), |w_y| / (ysamples/2)): > 1 aliases
  std::vector<std::uint8_t> flags;  // AliasFlag bits
  std::vector<std::uint8_t> active;
  std::vector<float> raster;  // x, y per point (for the overlay)
};

// The power spectrum of the u×v image(s): size × size bins, DC at (size/2, size/2); bin (i, j)
// is the frequency ((i - size/2) / size, (j - size/2) / size) cycles per micropolygon along
// (u, v). Each grid's values (mean removed, Hann window) are zero-padded to size × size.
struct AliasSpectrum {
  int size = 0;
  int grid = -1;  // the grid it is of (-1: every grid, powers summed)
  std::vector<float> power;
  // The pixel sampling's Nyquist limit in this plane: the parallelogram k = J^T w for
  // w = (±xsamples/2, ±ysamples/2), J the mean raster step of the grids: 4 corners (ku, kv).
  std::array<float, 8> limit{};
  bool has_limit = false;
  double power_beyond = 0.0;  // fraction of the power outside the limit (0 when there is none)
};

struct AliasStats {
  std::size_t points = 0;        // active points
  std::size_t measured = 0;      // of them, with a frequency estimate
  std::size_t aliasing = 0;      // of them, above half the pixel sampling rate
  std::size_t grid_limited = 0;  // of them, where the grid cannot show what the pixels would alias
  double measured_area = 0.0;    // raster area (pixels) of the measured points
  double aliasing_area = 0.0;    // of them, aliasing
  double fraction = 0.0;  // aliasing_area / measured_area: the fraction of the object that aliases
  double max_frequency = 0.0;                           // cycles per pixel
  double max_ratio = 0.0;                               // of frequency to the pixel Nyquist limit
  double pixel_nyquist_x = 0.5, pixel_nyquist_y = 0.5;  // cycles per pixel
  double grid_nyquist =
      0.0;  // smallest over the points: 0.5 / (largest raster step), cycles per pixel
  double max_change_u = 0.0, max_change_v = 0.0, mean_change_u = 0.0, mean_change_v = 0.0;
  double max_change_pixel = 0.0, mean_change_pixel = 0.0;
};

struct AliasReport {
  std::string var;
  int channels = 1;
  PixelSampling sampling;
  std::vector<AliasGrid> grids;
  AliasStats stats;
  AliasSpectrum spectrum;
};

// One grid's input: the variable, its changes per micropolygon (Du(x)*du, Dv(x)*dv; same
// channels) and raster positions (in `values.raster`).
struct AliasInput {
  const GridValues* values = nullptr;
  const GridValues* change_u = nullptr;
  const GridValues* change_v = nullptr;
};

// The analysis; `spectrum_grid` chooses the grid of the spectrum (-1: all of them). False and
// `error` when the inputs do not match (sizes, channels) or FFTW (libfftw3, opened on first use)
// cannot be loaded.
bool analyse_aliasing(std::span<const AliasInput> grids, PixelSampling sampling, int spectrum_grid,
                      AliasReport& out, std::string& error);

// The spectrum as an image (pixels × pixels): log power (6 decades below the peak), the pixel
// Nyquist limit drawn in yellow, the grid's Nyquist limit (the border) in cyan, axes in grey.
RgbaImage spectrum_image(const AliasSpectrum& spectrum, int pixels = 256);

// The overlay as a 3-channel grid per AliasGrid (for splat_grid / grid_image with range [0, 1]):
// green (low frequency) to yellow (at the limit) by ratio, red where it aliases, blue-grey where
// unmeasured, orange tint where grid-limited.
GridValues alias_overlay_grid(const AliasGrid& grid);

}  // namespace buffy::viewer
