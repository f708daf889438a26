// RayServices: the renderer's answers to slander's ray calls, traced in a RayScene (Embree).
//
//   trace / indirectdiffuse / gather --rays--> RayScene "trace" --hits--> the hit object's surface
//       shader (with its lights) runs on a grid of the hits, one grid per object and layer;
//       trace continues through partly transparent hits (Ci + (1 - Oi) * behind)
//   transmission / visibility / shadow("raytrace") --segments--> RayScene "transmission": each
//       hit multiplies by (1 - Os), or (1 - Oi) of its shader ("transmissionhitmode" "shader"),
//       or stops ("transmission" "opaque")
//   occlusion --Hammersley cone samples--> any hit in RayScene "transmission"
//
// Sampled calls made while shading a hit use a quarter of their samples per ray level (at least
// one), so nested glossy or occlusion calls do not multiply.
// Options: Option "trace" "maxdepth" (default 10: deeper calls see nothing) and "bias" (default
// 0.01, camera-space units; a call's "bias" wins). Shading a hit is ray level + 1 (raylevel(),
// rayinfo("depth")), on one ShadingEngine per thread and level. Sample sequences are seeded by the
// call (slander's RayBatch::seed) and the point index: the same for any thread count.
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <memory>
#include <vector>

#include "../shading.h"
#include "ray_scene.h"

namespace dice::detail {

class RayServices : public Services {
 public:
  RayServices(const Scene& scene, slander::Textures* textures, RayScene::ShaderSets sets,
              slander::DiagnosticSink* sink);
  ~RayServices() override;

  void trace(const slander::RayBatch& rays, float* r, float* g, float* b, float* dist) override;
  void transmission(const slander::RayBatch& rays, float* r, float* g, float* b) override;
  void occlusion(const slander::RayBatch& rays, float* out) override;
  void indirectdiffuse(const slander::RayBatch& rays, float* r, float* g, float* b) override;
  void gather(const slander::RayBatch& rays, slander::GatherCategory category, const float* index,
              const float* angle, const float* samples, std::vector<slander::RayOutput>& outputs,
              float* hit) override;
  int ray_level() override;
  bool is_shadow_ray() override;
  bool rayinfo(std::string_view name, slander::ParamValue& out) override;

  RayScene& ray_scene() { return rays_; }
  int max_depth() const { return max_depth_; }
  float bias() const { return bias_; }

  // One ray of a batch: the point it answers for, its weight in that point's result.
  struct Ray {
    uint32_t point = 0;
    V3 org, dir;
    float tnear = 0, tfar = 1e30f;
    float weight = 1;  // colour still to come through (trace); transmission so far (shadows)
    float through[3] = {1, 1, 1};
    float time = 0;  // 0 shutter open .. 1 close (moving geometry)
    float width = 0, spread = 0;  // the ray cone: width at the origin, growth per unit length
  };

 private:
  // Colour along each ray (accumulated into r/g/b[point] times its weight; dist[point] = the
  // nearest first hit). r == null: distances only, nothing is shaded.
  void radiance(std::vector<Ray>& rays, const slander::RayOptions& o, uint64_t seed, float* r,
                float* g, float* b, float* dist);
  // Runs the surface shaders of the hit objects on grids of the hits (one per object), at ray
  // level + 1. `after` sees each grid after its run (Ci/Oi, and the engine for output values).
  // Member j's point in sg is j * stride (stride 4: the hits were shaded as footprint stencils,
  // footprint.h).
  using AfterShade = std::function<void(const std::vector<size_t>& members, slander::ShadingEngine& e,
                                        slander::ShadingGrid& sg, int stride)>;
  // dirs/widths (parallel to hits, may be null): each hit's ray direction and cone footprint,
  // for texture filtering at the hits; spread: the rays' mean cone spread (their hits' calls
  // start their cones with it).
  void shade_hits(const std::vector<RayHit>& hits, const std::vector<V3>& origins, bool shadow,
                  const std::string& label, uint64_t seed, const AfterShade& after,
                  const std::vector<V3>* dirs = nullptr, const std::vector<float>* widths = nullptr,
                  float spread = 0);
  // A new ray's cone: the batch's footprint width at point i and a spread from the camera's
  // pixel angle (perspective: width / distance to the eye; camera-level calls) or the hit's ray
  // (deeper calls), plus a sampled cone's share, 2 * cone / sqrt(samples).
  void start_cone(const slander::RayBatch& rb, int i, float cone, int samples, Ray& ray) const;
  slander::ShadingEngine& engine(int level);
  // Ray s of point i of a batch: its time over the shutter (a hash, 0 without motion) and its
  // origin moved to that time along the batch's dPdtime.
  float ray_time(const slander::RayBatch& rb, int i, int s) const;
  V3 moved(const slander::RayBatch& rb, int i, const V3& org, float time) const;

  const Scene& scene_;
  RayScene::ShaderSets sets_;
  slander::DiagnosticSink* sink_;
  RayScene rays_;
  int max_depth_ = 10;
  float bias_ = 0.01f;
  tbb::enumerable_thread_specific<std::vector<std::unique_ptr<slander::ShadingEngine>>> engines_;
};

}  // namespace dice::detail
