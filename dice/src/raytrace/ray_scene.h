// RayScene: the frame's geometry as Embree sees it, built once, lazily, the first time a shader
// casts a ray, and shared read-only by every thread afterwards.
//
//   Scene objects --split/dice (the renderer's primitives, displacement shaders run)--> RayGrids
//   RayGrids --one Embree quad geometry each (shared buffers)--> two Embree scenes:
//       "trace":        objects with Attribute "visibility" "trace" on (trace, gather, indirectdiffuse)
//       "transmission": objects that are not "transparent" to shadows (transmission, shadow
//                       ("raytrace"), visibility, occlusion)
//
// Dicing for rays follows the camera's estimate (at a 4x coarser shading rate) where a piece is
// in view (in front of the eye, its raster bound within a picture's size of the picture); other
// pieces are split to 1/16 of the scene's size and diced at 8 x 8 micropolygons.
//
// Motion blur: a moving grid (motion samples, MotionBegin) is an Embree motion-blur geometry with
// one vertex buffer per time step over the shutter (the motion samples themselves when they are
// evenly spaced over it, else 4 steps per motion segment, at most 129); a ray's time in [0, 1]
// (shutter open .. close) selects where it sees the geometry, and a hit's P is taken at it.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dice/grid.h"
#include "dice/scene.h"
#include "slander/shading_engine.h"

namespace dice::detail {

struct ShaderSet;

// How a hit affects a transmission ray (Attribute "visibility" "transmission" and
// "shade" "transmissionhitmode").
enum class ShadowMode : std::uint8_t { Transparent, Opaque, Opacity, Shader };

// The ray attributes of one scene object.
struct RayAttributes {
  bool camera = true, trace = true;
  ShadowMode shadow = ShadowMode::Opaque;
  std::vector<std::string> membership;  // Attribute "grouping" "membership" (trace subsets)
};
RayAttributes ray_attributes(const Attributes& a);

struct RayGrid {
  uint32_t object = 0;  // index into Scene::objects
  Grid grid;            // displaced P, N, Ng, dPdu, dPdv, u, v, s, t, Cs, Os, primitive variables
  std::vector<float> vertices;    // x y z per point and time step (+ one float: Embree reads 16 bytes)
  int time_steps = 1;             // > 1: a moving grid, vertices holds time_steps copies
  std::vector<uint32_t> quads;    // 4 point indices per micropolygon
};

// A hit: the grid, the point indices of its micropolygon's corners and their weights.
struct RayHit {
  bool hit = false;
  float t = 0;
  uint32_t grid = 0;
  uint32_t idx[4] = {0, 0, 0, 0};
  float w[4] = {0, 0, 0, 0};
  float time = 0;  // the ray's time (0 shutter open .. 1 close)
};

enum class RayKind : int { Trace = 0, Transmission = 1 };
enum class HitSides : std::uint8_t { Both, Front, Back };

class RayScene {
 public:
  using ShaderSets = std::function<const ShaderSet&(uint32_t object)>;
  RayScene(const Scene& scene, ShaderSets sets, slander::RendererServices* services,
           slander::DiagnosticSink* sink);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // The closest hit along org + t dir with tnear < t < tfar (dir need not be unit: t scales
  // with it). Sides and subset reject hits (the ray continues past them).
  // `time` in [0, 1] over the shutter: where moving geometry is seen.
  RayHit intersect(RayKind kind, const V3& org, const V3& dir, float tnear, float tfar,
                   HitSides sides = HitSides::Both, const std::string* subset = nullptr, float time = 0) const;
  // Whether anything is hit in (tnear, tfar) (no sides or subset test).
  bool occluded(RayKind kind, const V3& org, const V3& dir, float tnear, float tfar, float time = 0) const;
  // A hit's position at its ray's time (its grid's P for static grids).
  V3 position(const RayHit& h) const;
  // Whether any grid moves (after the first build).
  bool has_motion() const { return moving_; }

  const RayGrid& grid(uint32_t i) const { return grids_[i]; }
  uint32_t grid_count() const { return uint32_t(grids_.size()); }
  // Tessellates and builds now (area lights sample the grids before any ray is cast).
  void prepare() const { scene_for(RayKind::Transmission); }
  const Scene& scene() const { return scene_; }
  const RayAttributes& attributes(uint32_t object) const { return attrs_[object]; }
  // Interpolated Vec3Array / float array of a hit's grid.
  static V3 lerp(const Vec3Array& a, const RayHit& h) {
    V3 r(0.0f);
    for (int k = 0; k < 4; ++k) r += a.get(h.idx[k]) * h.w[k];
    return r;
  }
  static float lerp(const std::vector<float>& a, const RayHit& h) {
    float r = 0;
    for (int k = 0; k < 4; ++k) r += a[h.idx[k]] * h.w[k];
    return r;
  }
  // Micropolygons in the ray scene (after the first build), for statistics.
  size_t micropolygons() const;
  // Builds both scenes now (normally they are built on the first ray).
  void build();

 private:
  void tessellate();
  // rg.vertices (and time_steps) for a diced grid: its motion samples over the shutter.
  void motion_steps(const Grid& g, const Vec3Array& undisplaced, RayGrid& rg) const;
  RTCScene scene_for(RayKind kind) const;

  const Scene& scene_;
  ShaderSets sets_;
  slander::RendererServices* services_;
  slander::DiagnosticSink* sink_;
  std::vector<RayAttributes> attrs_;
  RTCDevice device_ = nullptr;
  mutable std::once_flag tessellated_, built_[2];
  mutable RTCScene scenes_[2] = {nullptr, nullptr};
  std::vector<RayGrid> grids_;
  bool moving_ = false;
};

}  // namespace dice::detail
