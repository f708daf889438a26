// Statistics of one variable over the active points of one or several grids (the grids an
// object was diced into): min, max, mean, standard deviation, NaN/Inf counts and a histogram
// over [min, max]. Multi-channel values (colours, vectors) are counted channel by channel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "viewer/grid_values.h"

namespace buffy::viewer {

struct GridStats {
  std::size_t points = 0;    // active points looked at
  std::size_t samples = 0;   // finite values counted (points × channels, minus NaN/Inf)
  std::size_t nan_count = 0;
  std::size_t inf_count = 0;
  std::size_t out_of_range = 0;  // active points outside a user range check (range_check.h)
  double min = 0.0;
  double max = 0.0;
  double mean = 0.0;
  double stddev = 0.0;  // population standard deviation
  std::vector<std::uint32_t> histogram;  // `bins` equal bins over [min, max]
};

// Statistics over the active points of `grids`. Inactive points are ignored, as are NaN and
// Inf values (they are counted apart). With no finite sample, min = max = mean = stddev = 0.
GridStats compute_stats(std::span<const GridValues* const> grids, int bins = 32);
GridStats compute_stats(const GridValues& grid, int bins = 32);

}  // namespace buffy::viewer
