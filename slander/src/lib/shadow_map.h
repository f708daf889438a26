// Internal to texture_access.cpp: a depth map held in memory for percentage-closer filtering,
// and the PCF lookup itself. The depth map is read once (highest resolution level, first
// channel) through OIIO's ImageCache and shared by every lookup.
#pragma once

#include <Imath/ImathMatrix.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <vector>

namespace slander::lib::detail {

struct DepthMap {
  int width = 0;
  int height = 0;
  std::vector<float> z;           // width * height depths (camera-space z of the map's camera)
  Imath::M44f world_to_camera;    // row-vector convention
  Imath::M44f world_to_screen;    // screen x, y ∈ [-1,1] over the map
  float depth(int x, int y) const { return z[static_cast<size_t>(y) * width + x]; }
};

// Where a world-space point lands in the map: texture coordinates (s right, t down) and its
// depth seen from the map's camera. in_front is false for points at or behind the camera plane.
struct MapPoint {
  float s = 0, t = 0, depth = 0;
  bool in_front = false;
};
MapPoint project(const DepthMap& map, const Imath::V3f& world);

// Filter weights over the footprint (a, b ∈ [-½, ½] along its two edges).
enum class PcfFilter : std::uint8_t { Box, Triangle, Gaussian, CatmullRom };

// Weighted fraction of `samples` stratified, jittered samples over the footprint (centre (s,t),
// edge vectors (ds1,dt1) and (ds2,dt2) spanning the parallelogram) whose stored depth is nearer
// than the receiver's depth there minus bias. Samples outside the map count as lit. jitter_seed
// makes it deterministic.
// The receiver is the plane through the lookup point with depth gradient (dzds, dzdt) in map
// coordinates (0, 0: a constant depth): each sample compares the receiver's own depth at its
// position, and one texel's worth of that slope is added to the bias (a texel holds the depth of
// some point inside it, a jittered sample), so a surface does not shadow itself however wide the
// footprint.
float pcf(const DepthMap& map, float s, float t, float ds1, float dt1, float ds2, float dt2,
          float depth, float bias, int samples, std::uint32_t jitter_seed,
          PcfFilter filter = PcfFilter::Box, float dzds = 0.0f, float dzdt = 0.0f);

}  // namespace slander::lib::detail
