// Percentage-closer filtering over an in-memory depth map (see shadow_map.h).
#include "shadow_map.h"

#include <cmath>

#include "matrix_ops.h"
#include "noise_kernels.h"

namespace slander::lib::detail {

MapPoint project(const DepthMap& map, const Imath::V3f& world) {
  MapPoint r;
  const Imath::V3f cam = transform_point(map.world_to_camera, world);
  r.depth = cam.z;
  r.in_front = cam.z > 0.0f;
  const Imath::V3f scr = transform_point(map.world_to_screen, world);
  r.s = 0.5f * (scr.x + 1.0f);
  r.t = 0.5f * (1.0f - scr.y);
  return r;
}

namespace {

// 1-D filter weight at a ∈ [-½, ½] (the footprint's half-width is ½).
float weight(PcfFilter f, float a) {
  const float x = 2.0f * std::fabs(a);  // 0 at the centre, 1 at the edge
  switch (f) {
    case PcfFilter::Box: return 1.0f;
    case PcfFilter::Triangle: return 1.0f - x;
    case PcfFilter::Gaussian: return std::exp(-2.0f * x * x);
    case PcfFilter::CatmullRom: {
      const float r = 2.0f * x;  // RiCatmullRomFilter radius 2
      return r < 1.0f ? 1.5f * r * r * r - 2.5f * r * r + 1.0f
                      : -0.5f * r * r * r + 2.5f * r * r - 4.0f * r + 2.0f;
    }
  }
  return 1.0f;
}

}  // namespace

float pcf(const DepthMap& map, float s, float t, float ds1, float dt1, float ds2, float dt2,
          float depth, float bias, int samples, std::uint32_t jitter_seed, PcfFilter filter,
          float dzds, float dzdt) {
  if (samples < 1) samples = 1;
  if (samples > 1024) samples = 1024;
  int side = static_cast<int>(std::sqrt(static_cast<float>(samples)));
  if (side < 1) side = 1;
  const float w = static_cast<float>(map.width), h = static_cast<float>(map.height);
  if (!std::isfinite(dzds)) dzds = 0.0f;
  if (!std::isfinite(dzdt)) dzdt = 0.0f;
  // A texel holds the depth of one point somewhere in it (a jittered sample), so allow one
  // texel's worth of the receiver's slope.
  const float test = depth - bias - (std::fabs(dzds) / w + std::fabs(dzdt) / h);
  float shadowed = 0.0f, total_weight = 0.0f;
  std::uint32_t hseed = mix32(jitter_seed ^ 0x2545F491U);
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      hseed = mix32(hseed + 0x9E3779B9U);
      const float jx = unit_from_hash(hseed);
      const float jy = unit_from_hash(mix32(hseed ^ 0x68E31DA4U));
      // Stratum centre plus jitter, in [-0.5, 0.5]² of the footprint.
      const float a = (static_cast<float>(i) + jx) / static_cast<float>(side) - 0.5f;
      const float b = (static_cast<float>(j) + jy) / static_cast<float>(side) - 0.5f;
      const float wt = weight(filter, a) * weight(filter, b);
      total_weight += wt;
      const float ss = s + a * ds1 + b * ds2;
      const float tt = t + a * dt1 + b * dt2;
      if (!(ss >= 0.0f && ss < 1.0f && tt >= 0.0f && tt < 1.0f)) continue;  // outside: lit
      int x = static_cast<int>(ss * w), y = static_cast<int>(tt * h);
      if (x >= map.width) x = map.width - 1;
      if (y >= map.height) y = map.height - 1;
      if (test + (ss - s) * dzds + (tt - t) * dzdt > map.depth(x, y)) shadowed += wt;
    }
  }
  if (!(total_weight > 0.0f)) return 0.0f;
  const float r = shadowed / total_weight;
  return r < 0.0f ? 0.0f : (r > 1.0f ? 1.0f : r);
}

}  // namespace slander::lib::detail
