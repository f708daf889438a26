// One shader variable's values over one shading grid, as the viewer sees them: u×v points,
// 1 channel (float) or 3 (colour, point, vector, normal), the running mask at the moment they
// were read, and each point's raster position (for splatting into the rendered image).
// The debug session fills these from the VM; statistics and inspector images read them.
#pragma once

#include <cstdint>
#include <vector>

namespace buffy::viewer {

struct GridValues {
  int nu = 0;        // points along u
  int nv = 0;        // points along v
  int channels = 1;  // 1 or 3 values per point, interleaved
  std::vector<float> data;            // nu * nv * channels
  std::vector<std::uint8_t> active;   // nu * nv, nonzero = point is running; empty = all run
  std::vector<float> raster;          // nu * nv * 2 raster x, y; empty = unknown

  int npoints() const { return nu * nv; }
  bool is_active(int point) const { return active.empty() || active[point] != 0; }
  float value(int point, int channel) const { return data[point * channels + channel]; }
};

}  // namespace buffy::viewer
