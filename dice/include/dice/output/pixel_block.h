// PixelBlock: one bucket's resolved pixels, structure of arrays, before they go into the
// Framebuffer. Flow: SampleBuffer::resolve fills it (filtered rgba, filtered AOVs, depth per the
// depth filter, winning object id), apply_exposure() applies gain/gamma, the imager hook (an
// Imager shader run by the scene side, if any) may rewrite r/g/b/a, then
// Framebuffer::write_block copies it into the frame. Quantization happens when a display is
// written, since each display may quantize differently.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dice/output/hider_options.h"

namespace dice {

struct PixelBlock {
  PixelRect rect;  // the bucket's pixels (whole-image raster coordinates)
  // Each array has rect.width()*rect.height() entries, row-major from rect.x0, rect.y0.
  std::vector<float> r, g, b, a, z;
  std::vector<std::uint32_t> id;  // winning object per pixel (kNoObject for background)
  // aov[k][c] holds component c of the k-th AovSpec (same order as the SampleBuffer's list).
  std::vector<std::vector<std::vector<float>>> aov;

  int width() const { return rect.width(); }
  int height() const { return rect.height(); }
  size_t index(int x, int y) const {
    return size_t(y - rect.y0) * size_t(rect.width()) + size_t(x - rect.x0);
  }
};

// colour = (colour * gain) ^ (1/gamma) for r, g, b (negative values clamp to 0 before the power
// when gamma != 1); alpha, z, ids and AOVs are left alone.
void apply_exposure(PixelBlock& block, float gain, float gamma);

// The Imager hook: runs an Imager shader over a bucket's pixels (P = pixel centre in raster
// space, Ci = r,g,b, alpha = a), after exposure and before quantization. Null means no imager.
using ImagerHook = std::function<void(PixelBlock&)>;

}  // namespace dice
