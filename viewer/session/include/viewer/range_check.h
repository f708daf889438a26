// User range checks: an inspector's variable is expected in [lo, hi]; the active points with a
// finite value outside it (any channel) are counted like NaN and Inf (GridStats::out_of_range),
// and DebugSession::run_to_range stops just after the instruction that writes one.
#pragma once

#include <cstddef>
#include <span>

#include "viewer/grid_values.h"
#include "viewer/inspector_image.h"

namespace buffy::viewer {

// Active points of `grids` with a finite value outside [range.lo, range.hi] in any channel.
std::size_t count_out_of_range(std::span<const GridValues* const> grids, DisplayRange range);

}  // namespace buffy::viewer
