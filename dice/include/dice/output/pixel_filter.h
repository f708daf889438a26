// Pixel reconstruction filters (PixelFilter name xwidth ywidth), RISpec §4.1.2 and App. E.
// A filter is evaluated at an offset (x, y) in pixels from the pixel centre and is zero outside
// [-xwidth/2, xwidth/2] x [-ywidth/2, ywidth/2]. resolve() normalises the weights of each pixel,
// so a filter's overall scale does not matter.
//   box          1
//   triangle     (1 - |x|/(xwidth/2)) (1 - |y|/(ywidth/2))       separable
//   catmull-rom  radial Catmull-Rom cubic in r = |(x,y)|, zero for r >= 2   (App. E: not separable)
//   gaussian     exp(-2 ((2x/xwidth)^2 + (2y/ywidth)^2))          separable
//   sinc         sinc(x) sinc(y) with sinc(t) = sin(pi t)/(pi t), truncated at the widths
//   mitchell     Mitchell-Netravali (B = C = 1/3) in 4x/xwidth, 4y/ywidth   separable (extension)
//   blackman-harris  4-term Blackman-Harris window over the widths          separable (extension)
#pragma once

#include <string_view>

namespace dice {

enum class FilterType { box, triangle, catmull_rom, gaussian, sinc, mitchell, blackman_harris };

struct PixelFilter {
  FilterType type = FilterType::gaussian;
  float xwidth = 2.0f;
  float ywidth = 2.0f;
};

// RIB names: "box", "triangle", "catmull-rom", "gaussian", "sinc", "mitchell",
// "blackman-harris" (also "separable-*" spellings and "catmullrom"). False if unknown.
bool parse_filter_type(std::string_view name, FilterType& out);
std::string_view filter_type_name(FilterType type);

// The filter's value at offset (x, y) pixels from the pixel centre (0 outside the support).
float filter_eval(const PixelFilter& f, float x, float y);

// True if filter_eval(f, x, y) == g(x) * h(y) for this filter type.
bool filter_is_separable(FilterType type);

// For a separable filter: its 1-D factor at offset t for the given width (xwidth for x, ywidth
// for y), so filter_eval(f, x, y) equals filter_eval_1d(f.type, x, f.xwidth) *
// filter_eval_1d(f.type, y, f.ywidth) up to rounding. 0 outside [-width/2, width/2).
float filter_eval_1d(FilterType type, float t, float width);

}  // namespace dice
