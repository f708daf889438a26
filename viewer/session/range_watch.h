// "Run to the next out-of-range value" on one grid's Execution (slander::Execution::run_until):
// runs until just after an instruction that writes the watched symbol with a value outside
// [lo, hi] at some point (finite values that changed: a write of the same value is not new).
// The engine (engine_scene.cpp) calls it on every grid; the session keeps the bookkeeping.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "viewer/debug_session.h"

namespace slander {
class Execution;
}

namespace buffy::viewer {

struct RangeRun {
  bool error = false;
  std::string message;           // the runtime error
  bool breakpoint = false;       // stopped at a breakpoint first
  std::optional<FaultInfo> hit;  // the instruction, its line, the points (range = true)
};

// `index`/`component` choose an array element or a triple's component as in "name[i]" /
// "name.x" (-1: the whole value, every component checked). `raster` is the grid's x, y per
// point (for the overlay), `grid` its index.
RangeRun run_to_out_of_range(slander::Execution& x, const std::string& symbol, int index,
                             int component, float lo, float hi, const std::vector<float>& raster,
                             int grid);

}  // namespace buffy::viewer
