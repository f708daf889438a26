// Two passes over the active points: Welford's running mean/variance with min and max, then a
// histogram over the range found. Kept free of any GUI or VM type so it is tested alone.
#include "viewer/grid_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace buffy::viewer {

GridStats compute_stats(std::span<const GridValues* const> grids, int bins) {
  GridStats stats;
  double mean = 0.0, m2 = 0.0;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const GridValues* grid : grids) {
    const int n = grid->npoints();
    for (int p = 0; p < n; ++p) {
      if (!grid->is_active(p)) continue;
      ++stats.points;
      for (int c = 0; c < grid->channels; ++c) {
        const float v = grid->value(p, c);
        if (std::isnan(v)) { ++stats.nan_count; continue; }
        if (std::isinf(v)) { ++stats.inf_count; continue; }
        ++stats.samples;
        const double delta = v - mean;
        mean += delta / double(stats.samples);
        m2 += delta * (v - mean);
        lo = std::min(lo, double(v));
        hi = std::max(hi, double(v));
      }
    }
  }
  bins = std::max(bins, 1);
  stats.histogram.assign(bins, 0);
  if (stats.samples == 0) return stats;
  stats.min = lo;
  stats.max = hi;
  stats.mean = mean;
  stats.stddev = std::sqrt(std::max(0.0, m2 / double(stats.samples)));
  const double width = hi - lo;
  for (const GridValues* grid : grids) {
    const int n = grid->npoints();
    for (int p = 0; p < n; ++p) {
      if (!grid->is_active(p)) continue;
      for (int c = 0; c < grid->channels; ++c) {
        const float v = grid->value(p, c);
        if (!std::isfinite(v)) continue;
        int bin = width > 0.0 ? int((v - lo) / width * bins) : 0;
        stats.histogram[std::clamp(bin, 0, bins - 1)]++;
      }
    }
  }
  return stats;
}

GridStats compute_stats(const GridValues& grid, int bins) {
  const GridValues* one[] = {&grid};
  return compute_stats(std::span<const GridValues* const>(one, 1), bins);
}

}  // namespace buffy::viewer
