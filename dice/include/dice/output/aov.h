// AovSpec: one arbitrary output variable a display asks for ("N", "s", a shader output
// variable), with its number of float components (1 for float, 3 for colour/point/normal/vector).
// The list of AovSpecs of a frame is fixed before rendering (see aovs_for_displays in display.h);
// the SampleBuffer and the Framebuffer store AOVs in that order.
#pragma once

#include <string>
#include <vector>

namespace dice {

struct AovSpec {
  std::string name;
  int components = 1;  // 1 or 3
};

// Index of `name` in `aovs`, or -1.
int find_aov(const std::vector<AovSpec>& aovs, std::string_view name);

}  // namespace dice
