// Colour spaces for SL's `color "space" (a,b,c)` constructor and ctransform() (RISpec §15.3).
//
// Every conversion goes through linear RGB: from → rgb → to. Supported names (case-sensitive
// as in SL, plus "XYZ" as an alias): "rgb", "hsv", "hsl", "xyz"/"XYZ" (CIE 1931 XYZ for Rec.709
// primaries, D65 white, so rgb (1,1,1) → Y = 1), "xyY", "YIQ" (NTSC 1953). Hue h ∈ [0,1)
// (fraction of a turn: red 0, green 1/3, blue 2/3); s, v, l ∈ [0,1] for in-gamut colours.
#pragma once

#include <Imath/ImathVec.h>

#include <cstdint>
#include <optional>
#include <string_view>

#include "lib_common.h"

namespace slander::lib {

enum class ColorSpace : std::uint8_t { Rgb, Hsv, Hsl, Xyz, XyY, Yiq };

std::optional<ColorSpace> color_space_from_name(std::string_view name);
std::string_view color_space_name(ColorSpace space);

Imath::V3f rgb_to_space(ColorSpace to, const Imath::V3f& rgb);
Imath::V3f space_to_rgb(ColorSpace from, const Imath::V3f& c);
Imath::V3f ctransform(ColorSpace from, ColorSpace to, const Imath::V3f& c);

// Batch: out may alias in (component arrays of n points).
void ctransform_batch(ColorSpace from, ColorSpace to, const TripleArg& in, float* ox, float* oy,
                      float* oz, int n, Mask mask = nullptr);

}  // namespace slander::lib
