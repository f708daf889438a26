// The debugger's record of texture(), environment() and shadow() lookups: when an Execution
// (debug.cpp) runs a shader, the lookup kernels (builtins_texture.cpp) write each call's filter
// footprint here, per point, the last time the call ran. Normal rendering leaves
// EngineCtx::lookups null and records nothing.
//
// Per call: s, t (the lookup's map coordinates: texture's s,t; an environment's lat-long
// coordinates of its direction; a shadow's coordinates in the depth map), swidth / twidth (the
// footprint's extent along s and t, the "width" multipliers applied) and mip (the MIP level
// OpenImageIO's anisotropic filter reads, from the map's resolution: log2 of the footprint's
// minor axis in texels, the axes' ratio limited to 32 as OIIO does; 0 when the map is unknown).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lib/lib_common.h"

namespace slander::detail {

struct Exec;

struct LookupLog {
  struct Entry {
    int pc = -1;
    std::string call;  // "texture", "environment", "shadow"
    std::vector<float> field[5];  // s, t, swidth, twidth, mip: x.n floats each
    std::vector<std::uint8_t> ran;  // the points it ran for, the last time
  };
  static constexpr const char* kFields[5] = {"s", "t", "swidth", "twidth", "mip"};
  std::vector<Entry> entries;  // in the order the calls first ran
  void clear() { entries.clear(); }
};

// One footprint: the map coordinates and their derivatives along the grid's two directions
// (already times du / dv), with the width multipliers.
struct Footprint {
  lib::FloatArg s, t, dsdx, dtdx, dsdy, dtdy;
  float swidth = 1.0f, twidth = 1.0f;
  bool mip = true;  // false: the lookup reads the map's full resolution (shadow's PCF)
};

// Records a lookup of `map` at the current pc over the active points (no-op outside debugging).
void log_lookup(Exec& x, const char* call, const std::string& map, const Footprint& f);

}  // namespace slander::detail
