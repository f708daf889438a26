// Area lights (RiAreaLightSource): the geometry declared after an AreaLightSource in its
// attribute block is the light's surface. GridAreaLight samples it: the ray scene's diced grids
// of those objects (current space, displaced), split into triangles, picked by area; a sample's
// normal is the geometric normal the shaders see as Ng on that surface (orientation and
// ReverseOrientation applied when dicing). slander runs the light once per sample
// (slander::AreaLightShape: Cl / samples times the transmission from the lit point to the
// sample).
#pragma once

#include <cstdint>
#include <mutex>
#include <vector>

#include "ray_scene.h"
#include "slander/shading_engine.h"

namespace dice::detail {

class GridAreaLight : public slander::AreaLightShape {
 public:
  // light: the index into Scene::lights whose geometry (Attributes::area_light) is sampled.
  GridAreaLight(const RayScene& rays, int32_t light, int samples) : rays_(rays), light_(light), samples_(samples) {}
  int samples() const override { return samples_; }
  // Sample k of samples() for a lit point: stratified over the surface's area (Hammersley,
  // rotated per point), uniform in area; false if the light has no surface.
  bool sample(std::uint64_t seed, int point, int k, const float Ps[3], float P[3], float N[3]) const override;
  // The sampled surface's total area (after the first sample or area() call).
  float area() const;

 private:
  struct Tri {
    V3 a, e1, e2;  // a + s e1 + t e2
    V3 n;          // unit, the surface's Ng side
  };
  void build() const;

  const RayScene& rays_;
  int32_t light_;
  int samples_;
  mutable std::once_flag once_;
  mutable std::vector<Tri> tris_;
  mutable std::vector<double> cdf_;  // running area
  mutable double area_ = 0;
};

}  // namespace dice::detail
