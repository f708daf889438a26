// Colour spaces: known values and round trips through every space.
#include <gtest/gtest.h>

#include <vector>

#include "lib/color_spaces.h"

namespace sl = slander::lib;
using Imath::V3f;

namespace {
void expect_near(const V3f& a, const V3f& b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}
constexpr sl::ColorSpace kAll[] = {sl::ColorSpace::Rgb, sl::ColorSpace::Hsv, sl::ColorSpace::Hsl,
                                   sl::ColorSpace::Xyz, sl::ColorSpace::XyY, sl::ColorSpace::Yiq};
}  // namespace

TEST(SlanderLibColor, NamesResolve) {
  EXPECT_EQ(sl::color_space_from_name("rgb"), sl::ColorSpace::Rgb);
  EXPECT_EQ(sl::color_space_from_name("hsv"), sl::ColorSpace::Hsv);
  EXPECT_EQ(sl::color_space_from_name("hsl"), sl::ColorSpace::Hsl);
  EXPECT_EQ(sl::color_space_from_name("XYZ"), sl::ColorSpace::Xyz);
  EXPECT_EQ(sl::color_space_from_name("xyz"), sl::ColorSpace::Xyz);
  EXPECT_EQ(sl::color_space_from_name("xyY"), sl::ColorSpace::XyY);
  EXPECT_EQ(sl::color_space_from_name("YIQ"), sl::ColorSpace::Yiq);
  EXPECT_FALSE(sl::color_space_from_name("cmyk").has_value());
  for (sl::ColorSpace s : kAll) EXPECT_EQ(sl::color_space_from_name(sl::color_space_name(s)), s);
}

TEST(SlanderLibColor, KnownHsvAndHslValues) {
  const auto hsv = sl::ColorSpace::Hsv, hsl = sl::ColorSpace::Hsl;
  expect_near(sl::rgb_to_space(hsv, {1, 0, 0}), {0, 1, 1});
  expect_near(sl::rgb_to_space(hsv, {0, 1, 0}), {1.0f / 3, 1, 1});
  expect_near(sl::rgb_to_space(hsv, {0, 0, 0.5f}), {2.0f / 3, 1, 0.5f});
  expect_near(sl::rgb_to_space(hsv, {0.5f, 0.5f, 0.5f}), {0, 0, 0.5f});
  expect_near(sl::rgb_to_space(hsv, {1, 0, 1}), {5.0f / 6, 1, 1});
  expect_near(sl::rgb_to_space(hsl, {1, 0, 0}), {0, 1, 0.5f});
  expect_near(sl::rgb_to_space(hsl, {1, 1, 1}), {0, 0, 1});
  expect_near(sl::rgb_to_space(hsl, {0.75f, 0.25f, 0.25f}), {0, 0.5f, 0.5f});
  expect_near(sl::space_to_rgb(hsv, {0.5f, 1, 1}), {0, 1, 1});
  expect_near(sl::space_to_rgb(hsv, {1.5f, 1, 1}), {0, 1, 1});  // hue wraps
  expect_near(sl::space_to_rgb(hsl, {1.0f / 3, 1, 0.5f}), {0, 1, 0});
}

TEST(SlanderLibColor, KnownXyzYiqXyYValues) {
  // D65 white: rgb 1 → XYZ (0.95047, 1, 1.08883), chromaticity (0.3127, 0.3290).
  expect_near(sl::rgb_to_space(sl::ColorSpace::Xyz, {1, 1, 1}), {0.95047f, 1.0f, 1.08883f}, 2e-4f);
  const V3f white = sl::rgb_to_space(sl::ColorSpace::XyY, {1, 1, 1});
  EXPECT_NEAR(white.x, 0.3127f, 2e-4f);
  EXPECT_NEAR(white.y, 0.3290f, 2e-4f);
  EXPECT_NEAR(white.z, 1.0f, 1e-5f);
  expect_near(sl::rgb_to_space(sl::ColorSpace::Xyz, {1, 0, 0}), {0.4124564f, 0.2126729f, 0.0193339f});
  expect_near(sl::rgb_to_space(sl::ColorSpace::Yiq, {1, 1, 1}), {1, 0, 0}, 2e-6f);
  expect_near(sl::rgb_to_space(sl::ColorSpace::Yiq, {1, 0, 0}), {0.299f, 0.595716f, 0.211456f});
  // Black has no chromaticity: it gets the white point's and converts back to black.
  expect_near(sl::ctransform(sl::ColorSpace::Rgb, sl::ColorSpace::XyY, {0, 0, 0}), {0.3127f, 0.3290f, 0});
  expect_near(sl::ctransform(sl::ColorSpace::XyY, sl::ColorSpace::Rgb, {0.3127f, 0.3290f, 0}), {0, 0, 0});
}

TEST(SlanderLibColor, EverySpaceRoundTrips) {
  std::vector<V3f> colours;
  for (float r : {0.0f, 0.2f, 0.5f, 1.0f})
    for (float g : {0.0f, 0.35f, 0.9f})
      for (float b : {0.05f, 0.6f, 1.0f}) colours.push_back({r, g, b});
  for (sl::ColorSpace a : kAll) {
    for (sl::ColorSpace b : kAll) {
      for (const V3f& c : colours) {
        SCOPED_TRACE(std::string(sl::color_space_name(a)) + " -> " + std::string(sl::color_space_name(b)));
        const V3f in_a = sl::rgb_to_space(a, c);
        const V3f in_b = sl::ctransform(a, b, in_a);
        expect_near(sl::ctransform(b, a, in_b), in_a, 2e-5f);
        expect_near(sl::space_to_rgb(b, in_b), c, 2e-5f);
      }
    }
  }
}

TEST(SlanderLibColor, BatchMatchesScalarAndMayAlias) {
  std::vector<float> r = {1, 0, 0.3f, 0.8f}, g = {0, 1, 0.3f, 0.1f}, b = {0, 0, 0.3f, 0.5f};
  const std::vector<float> r0 = r, g0 = g, b0 = b;
  std::vector<std::uint8_t> mask = {1, 1, 0, 1};
  sl::ctransform_batch(sl::ColorSpace::Rgb, sl::ColorSpace::Hsv,
                       sl::TripleArg::varying(r.data(), g.data(), b.data()), r.data(), g.data(),
                       b.data(), 4, mask.data());
  for (int i = 0; i < 4; ++i) {
    const V3f expect = mask[i] ? sl::rgb_to_space(sl::ColorSpace::Hsv, {r0[i], g0[i], b0[i]})
                               : V3f(r0[i], g0[i], b0[i]);
    expect_near({r[i], g[i], b[i]}, expect, 0.0f);
  }
}
