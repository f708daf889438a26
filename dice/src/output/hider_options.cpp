// Small helpers of the hider's options: depth filter names, CropWindow rounding, AOV lookup.
#include <algorithm>
#include <cmath>

#include "dice/output/aov.h"
#include "dice/output/hider_options.h"

namespace dice {

bool parse_depth_filter(std::string_view name, DepthFilter& out) {
  if (name == "min") out = DepthFilter::min;
  else if (name == "max") out = DepthFilter::max;
  else if (name == "average") out = DepthFilter::average;
  else if (name == "midpoint") out = DepthFilter::midpoint;
  else return false;
  return true;
}

PixelRect HiderOptions::crop_or_full() const {
  const int w = std::max(xres, 0), h = std::max(yres, 0);
  if (crop.empty()) return {0, 0, w, h};
  PixelRect r{std::clamp(crop.x0, 0, w), std::clamp(crop.y0, 0, h), std::clamp(crop.x1, 0, w),
              std::clamp(crop.y1, 0, h)};
  if (r.empty()) return {0, 0, 0, 0};
  return r;
}

PixelRect crop_window_pixels(int xres, int yres, float xmin, float xmax, float ymin, float ymax) {
  if (xres <= 0 || yres <= 0) return {};
  // RIB floats such as 0.15 are not exact (0.15f * 160 = 24.000001): a tolerance of 1e-4 pixel
  // keeps the spec's exact-arithmetic answer (24) instead of rounding up to 25.
  constexpr double kTolerance = 1e-4;
  auto lo = [](int res, float f) {
    return std::clamp(int(std::ceil(double(res) * double(f) - kTolerance)), 0, res - 1);
  };
  auto hi = [](int res, float f) {
    return std::clamp(int(std::ceil(double(res) * double(f) - 1.0 - kTolerance)), 0, res - 1);
  };
  PixelRect r{lo(xres, xmin), lo(yres, ymin), hi(xres, xmax) + 1, hi(yres, ymax) + 1};
  if (r.x1 < r.x0) r.x1 = r.x0;
  if (r.y1 < r.y0) r.y1 = r.y0;
  return r;
}

int find_aov(const std::vector<AovSpec>& aovs, std::string_view name) {
  for (size_t i = 0; i < aovs.size(); ++i)
    if (aovs[i].name == name) return int(i);
  return -1;
}

}  // namespace dice
