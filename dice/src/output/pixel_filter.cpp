// Pixel reconstruction filters (see dice/output/pixel_filter.h for the formulas and why).
#include "dice/output/pixel_filter.h"

#include <cmath>
#include <numbers>

namespace dice {

bool parse_filter_type(std::string_view name, FilterType& out) {
  if (name.starts_with("separable-")) name.remove_prefix(10);
  struct Entry {
    std::string_view name;
    FilterType type;
  };
  static constexpr Entry kNames[] = {
      {"box", FilterType::box},
      {"triangle", FilterType::triangle},
      {"catmull-rom", FilterType::catmull_rom},
      {"catmullrom", FilterType::catmull_rom},
      {"gaussian", FilterType::gaussian},
      {"sinc", FilterType::sinc},
      {"mitchell", FilterType::mitchell},
      {"blackman-harris", FilterType::blackman_harris},
      {"blackmanharris", FilterType::blackman_harris},
  };
  for (const Entry& e : kNames)
    if (e.name == name) {
      out = e.type;
      return true;
    }
  return false;
}

std::string_view filter_type_name(FilterType type) {
  switch (type) {
    case FilterType::box: return "box";
    case FilterType::triangle: return "triangle";
    case FilterType::catmull_rom: return "catmull-rom";
    case FilterType::gaussian: return "gaussian";
    case FilterType::sinc: return "sinc";
    case FilterType::mitchell: return "mitchell";
    case FilterType::blackman_harris: return "blackman-harris";
  }
  return "box";
}

bool filter_is_separable(FilterType type) { return type != FilterType::catmull_rom; }

namespace {

float sinc1(float t) {
  if (std::fabs(t) < 1e-4f) return 1.0f;
  const float pt = std::numbers::pi_v<float> * t;
  return std::sin(pt) / pt;
}

// Mitchell-Netravali with B = C = 1/3 on [-2, 2].
float mitchell1(float x) {
  constexpr float B = 1.0f / 3.0f, C = 1.0f / 3.0f;
  x = std::fabs(x);
  const float x2 = x * x, x3 = x2 * x;
  if (x < 1.0f)
    return ((12 - 9 * B - 6 * C) * x3 + (-18 + 12 * B + 6 * C) * x2 + (6 - 2 * B)) / 6.0f;
  if (x < 2.0f)
    return ((-B - 6 * C) * x3 + (6 * B + 30 * C) * x2 + (-12 * B - 48 * C) * x + (8 * B + 24 * C)) /
           6.0f;
  return 0.0f;
}

// 4-term Blackman-Harris window, t in [0, 1].
float blackman_harris1(float t) {
  constexpr float a0 = 0.35875f, a1 = 0.48829f, a2 = 0.14128f, a3 = 0.01168f;
  constexpr float tau = 2.0f * std::numbers::pi_v<float>;
  return a0 - a1 * std::cos(tau * t) + a2 * std::cos(2 * tau * t) - a3 * std::cos(3 * tau * t);
}

}  // namespace

float filter_eval_1d(FilterType type, float t, float width) {
  const float h = 0.5f * width;
  if (!(t >= -h && t < h)) return 0.0f;
  switch (type) {
    case FilterType::box: return 1.0f;
    case FilterType::triangle: return std::max(0.0f, 1.0f - std::fabs(t) / h);
    case FilterType::gaussian: {
      const float g = t * 2.0f / width;
      return std::exp(-2.0f * g * g);
    }
    case FilterType::sinc: return sinc1(t);
    case FilterType::mitchell: return mitchell1(t * 4.0f / width);
    case FilterType::blackman_harris: return blackman_harris1(t / width + 0.5f);
    case FilterType::catmull_rom: {
      // Not separable; its profile along an axis.
      const float r = std::fabs(t);
      if (r >= 2.0f) return 0.0f;
      if (r < 1.0f) return 3.0f * r * r * r - 5.0f * r * r + 2.0f;
      return -r * r * r + 5.0f * r * r - 8.0f * r + 4.0f;
    }
  }
  return 0.0f;
}

float filter_eval(const PixelFilter& f, float x, float y) {
  const float hx = 0.5f * f.xwidth, hy = 0.5f * f.ywidth;
  // Half-open support, so a box of width 1 gives each sample to exactly one pixel.
  if (!(x >= -hx && x < hx && y >= -hy && y < hy)) return 0.0f;
  switch (f.type) {
    case FilterType::box: return 1.0f;
    case FilterType::triangle:
      return std::max(0.0f, 1.0f - std::fabs(x) / hx) * std::max(0.0f, 1.0f - std::fabs(y) / hy);
    case FilterType::catmull_rom: {
      const float r2 = x * x + y * y;
      const float r = std::sqrt(r2);
      if (r >= 2.0f) return 0.0f;
      if (r < 1.0f) return 3.0f * r * r2 - 5.0f * r2 + 2.0f;
      return -r * r2 + 5.0f * r2 - 8.0f * r + 4.0f;
    }
    case FilterType::gaussian: {
      const float gx = x * 2.0f / f.xwidth, gy = y * 2.0f / f.ywidth;
      return std::exp(-2.0f * (gx * gx + gy * gy));
    }
    case FilterType::sinc: return sinc1(x) * sinc1(y);
    case FilterType::mitchell: return mitchell1(x * 4.0f / f.xwidth) * mitchell1(y * 4.0f / f.ywidth);
    case FilterType::blackman_harris:
      return blackman_harris1(x / f.xwidth + 0.5f) * blackman_harris1(y / f.ywidth + 0.5f);
  }
  return 0.0f;
}

}  // namespace dice
