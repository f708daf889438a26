// Colour space conversions: every transform is from → linear RGB → to. The linear spaces (XYZ,
// YIQ) are 3×3 matrices whose inverses are computed once in double precision, so round trips
// are exact to float rounding; hsv/hsl/xyY are the usual non-linear formulas.
#include "color_spaces.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace slander::lib {
namespace {

using M3 = std::array<std::array<double, 3>, 3>;

constexpr M3 kRgbToXyz = {{{0.4124564, 0.3575761, 0.1804375},
                           {0.2126729, 0.7151522, 0.0721750},
                           {0.0193339, 0.1191920, 0.9503041}}};
constexpr M3 kRgbToYiq = {{{0.299, 0.587, 0.114},
                           {0.595716, -0.274453, -0.321263},
                           {0.211456, -0.522591, 0.311135}}};

constexpr M3 invert(const M3& m) {
  const double a = m[0][0], b = m[0][1], c = m[0][2];
  const double d = m[1][0], e = m[1][1], f = m[1][2];
  const double g = m[2][0], h = m[2][1], i = m[2][2];
  const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
  const double det = a * A + b * B + c * C;
  const double r = 1.0 / det;
  return {{{A * r, -(b * i - c * h) * r, (b * f - c * e) * r},
           {B * r, (a * i - c * g) * r, -(a * f - c * d) * r},
           {C * r, -(a * h - b * g) * r, (a * e - b * d) * r}}};
}

constexpr M3 kXyzToRgb = invert(kRgbToXyz);
constexpr M3 kYiqToRgb = invert(kRgbToYiq);

Imath::V3f mul(const M3& m, const Imath::V3f& c) {
  const double x = c.x, y = c.y, z = c.z;
  return {static_cast<float>(m[0][0] * x + m[0][1] * y + m[0][2] * z),
          static_cast<float>(m[1][0] * x + m[1][1] * y + m[1][2] * z),
          static_cast<float>(m[2][0] * x + m[2][1] * y + m[2][2] * z)};
}

// Hue in [0,1) from the max/min decomposition shared by hsv and hsl.
float hue(const Imath::V3f& c, float mx, float delta) {
  if (delta <= 0.0f) return 0.0f;
  float h;
  if (mx == c.x)
    h = (c.y - c.z) / delta;
  else if (mx == c.y)
    h = 2.0f + (c.z - c.x) / delta;
  else
    h = 4.0f + (c.x - c.y) / delta;
  h /= 6.0f;
  if (h < 0.0f) h += 1.0f;
  if (h >= 1.0f) h -= 1.0f;
  return h;
}

Imath::V3f rgb_to_hsv(const Imath::V3f& c) {
  const float mx = std::max({c.x, c.y, c.z});
  const float mn = std::min({c.x, c.y, c.z});
  const float delta = mx - mn;
  const float s = mx != 0.0f ? delta / mx : 0.0f;
  return {hue(c, mx, delta), s, mx};
}

Imath::V3f hsv_to_rgb(const Imath::V3f& hsv) {
  const float s = hsv.y, v = hsv.z;
  if (s == 0.0f) return {v, v, v};
  float h = hsv.x - std::floor(hsv.x);  // wrap hue into [0,1)
  h *= 6.0f;
  if (h >= 6.0f) h = 0.0f;
  const int sector = static_cast<int>(h);
  const float f = h - static_cast<float>(sector);
  const float p = v * (1.0f - s), q = v * (1.0f - s * f), t = v * (1.0f - s * (1.0f - f));
  switch (sector) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

Imath::V3f rgb_to_hsl(const Imath::V3f& c) {
  const float mx = std::max({c.x, c.y, c.z});
  const float mn = std::min({c.x, c.y, c.z});
  const float delta = mx - mn;
  const float l = 0.5f * (mx + mn);
  float s = 0.0f;
  if (delta > 0.0f) {
    const float denom = l <= 0.5f ? (mx + mn) : (2.0f - mx - mn);
    s = denom != 0.0f ? delta / denom : 0.0f;
  }
  return {hue(c, mx, delta), s, l};
}

float hsl_channel(float m1, float m2, float h) {
  h -= std::floor(h);
  if (h * 6.0f < 1.0f) return m1 + (m2 - m1) * h * 6.0f;
  if (h * 2.0f < 1.0f) return m2;
  if (h * 3.0f < 2.0f) return m1 + (m2 - m1) * (2.0f / 3.0f - h) * 6.0f;
  return m1;
}

Imath::V3f hsl_to_rgb(const Imath::V3f& hsl) {
  const float h = hsl.x, s = hsl.y, l = hsl.z;
  if (s == 0.0f) return {l, l, l};
  const float m2 = l <= 0.5f ? l * (1.0f + s) : l + s - l * s;
  const float m1 = 2.0f * l - m2;
  return {hsl_channel(m1, m2, h + 1.0f / 3.0f), hsl_channel(m1, m2, h),
          hsl_channel(m1, m2, h - 1.0f / 3.0f)};
}

// D65 white chromaticity: the xy given to black, whose chromaticity is undefined.
constexpr float kWhiteX = 0.3127f, kWhiteY = 0.3290f;

Imath::V3f xyz_to_xyy(const Imath::V3f& c) {
  const float sum = c.x + c.y + c.z;
  if (sum == 0.0f) return {kWhiteX, kWhiteY, 0.0f};
  return {c.x / sum, c.y / sum, c.y};
}

Imath::V3f xyy_to_xyz(const Imath::V3f& c) {
  const float x = c.x, y = c.y, Y = c.z;
  if (y == 0.0f) return {0.0f, 0.0f, 0.0f};
  return {x * Y / y, Y, (1.0f - x - y) * Y / y};
}

}  // namespace

std::optional<ColorSpace> color_space_from_name(std::string_view name) {
  if (name == "rgb") return ColorSpace::Rgb;
  if (name == "hsv") return ColorSpace::Hsv;
  if (name == "hsl") return ColorSpace::Hsl;
  if (name == "xyz" || name == "XYZ") return ColorSpace::Xyz;
  if (name == "xyY") return ColorSpace::XyY;
  if (name == "YIQ" || name == "yiq") return ColorSpace::Yiq;
  return std::nullopt;
}

std::string_view color_space_name(ColorSpace space) {
  switch (space) {
    case ColorSpace::Rgb: return "rgb";
    case ColorSpace::Hsv: return "hsv";
    case ColorSpace::Hsl: return "hsl";
    case ColorSpace::Xyz: return "xyz";
    case ColorSpace::XyY: return "xyY";
    case ColorSpace::Yiq: return "YIQ";
  }
  return "rgb";
}

Imath::V3f rgb_to_space(ColorSpace to, const Imath::V3f& rgb) {
  switch (to) {
    case ColorSpace::Rgb: return rgb;
    case ColorSpace::Hsv: return rgb_to_hsv(rgb);
    case ColorSpace::Hsl: return rgb_to_hsl(rgb);
    case ColorSpace::Xyz: return mul(kRgbToXyz, rgb);
    case ColorSpace::XyY: return xyz_to_xyy(mul(kRgbToXyz, rgb));
    case ColorSpace::Yiq: return mul(kRgbToYiq, rgb);
  }
  return rgb;
}

Imath::V3f space_to_rgb(ColorSpace from, const Imath::V3f& c) {
  switch (from) {
    case ColorSpace::Rgb: return c;
    case ColorSpace::Hsv: return hsv_to_rgb(c);
    case ColorSpace::Hsl: return hsl_to_rgb(c);
    case ColorSpace::Xyz: return mul(kXyzToRgb, c);
    case ColorSpace::XyY: return mul(kXyzToRgb, xyy_to_xyz(c));
    case ColorSpace::Yiq: return mul(kYiqToRgb, c);
  }
  return c;
}

Imath::V3f ctransform(ColorSpace from, ColorSpace to, const Imath::V3f& c) {
  if (from == to) return c;
  return rgb_to_space(to, space_to_rgb(from, c));
}

void ctransform_batch(ColorSpace from, ColorSpace to, const TripleArg& in, float* ox, float* oy,
                      float* oz, int n, Mask mask) {
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const Imath::V3f r = ctransform(from, to, {in.x[i], in.y[i], in.z[i]});
    ox[i] = r.x;
    oy[i] = r.y;
    oz[i] = r.z;
  }
}

}  // namespace slander::lib
