// Scene: everything SceneBuilder collects for one frame and the Renderer consumes.
//
//   RIB --ribparse--> SceneBuilder (graphics state stacks) --WorldEnd--> Scene
//   Scene = camera + options + lights + objects (each: attributes, shaders, primitives)
//
// Attributes are shared (shared_ptr<const Attributes>) between every primitive declared while
// they were current, so a scene of many primitives costs one copy per AttributeBegin block.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dice/camera.h"
#include "dice/output/csg.h"
#include "dice/output/display.h"
#include "dice/output/hider_options.h"
#include "dice/primitive.h"
#include "ribparse/diagnostics.h"
#include "ribparse/param_list.h"

namespace dice {

struct TrimLoops;  // TrimCurve's loops (dice/src/nupatch.h)

// A shader as requested in RIB: its name, parameters and the transform current at the request
// ("shader" space), with the place it was written. The renderer resolves the name to a program.
struct ShaderUse {
  std::string name;
  ribparse::ParamList params;
  M44 shader_to_camera;
  ribparse::SourceLoc loc;
  bool empty() const { return name.empty(); }
};

struct Light {
  ShaderUse shader;
  std::string handle;  // the RIB sequence number or name
  bool area = false;
  int samples = 16;  // an area light's samples per lit point (Attribute "light" "nsamples")
};

struct Options {
  CameraOptions camera;
  HiderOptions hider;                    // sampling, filter, exposure, quantize, crop
  std::vector<DisplayRequest> displays;  // in RIB order; the first is the primary display
  std::string hider_type = "hidden";     // "null": render nothing
  ShaderUse imager;
  int bucket_size[2] = {16, 16};          // Option "limits" "bucketsize"
  int grid_size = 256;                    // Option "limits" "gridsize": micropolygons per grid
  // Option "limits" "eyesplits": eye splits a piece crossing the eye-split plane may take before
  // it is culled (PRMan's and Aqsis' default is 10; Buffy's 24 loses less near the eye).
  int eye_splits = 24;
  // Option "limits" "shaderinstructions": instructions one shader may execute on one grid
  // (0 = unlimited) before it is stopped as a runaway and not run again this frame.
  std::uint64_t shader_instructions = 50'000'000;
  std::vector<std::string> shader_path, texture_path, archive_path, procedural_path;
  float relative_detail = 1;
  int frame = 0;
  std::map<std::string, ribparse::ParamList> user;  // other Option blocks, by name
};

// The shading and geometry attributes of RISpec §4.2.
struct Attributes {
  V3 color{1, 1, 1}, opacity{1, 1, 1};
  std::array<float, 8> texture_coords{0, 0, 1, 0, 0, 1, 1, 1};
  ShaderUse surface, displacement, atmosphere, interior, exterior;
  std::vector<uint32_t> lights;  // indices into Scene::lights that are on
  float shading_rate = 1;
  // ShadingInterpolation "smooth" (the default): RISpec says "constant", but Aqsis and Pixie
  // interpolate by default and the conformance pack matches them best that way (docs/output.md).
  bool smooth_shading = true;
  bool matte = false;
  int sides = 2;
  // The current orientation, absolute (RISpec §4.2.11): true = right-handed. "outside" sets it to
  // the handedness of the current coordinate system; normals flip where the two disagree.
  bool orientation_rh = false;
  float displacement_bound = 0;     // radius, in displacement_bound_space units
  std::string displacement_bound_space = "object";
  std::string identifier;
  // Level of detail: the camera-space Detail bound, and the part [lod_lo, lod_hi) of the per-
  // sample LOD value range this representation covers (DetailRange transitions); lod_hidden:
  // outside its range.
  Box3 detail_bound;
  bool has_detail = false;
  float lod_lo = 0, lod_hi = 1;
  bool lod_hidden = false;
  std::array<float, 16> ubasis{}, vbasis{};
  int ustep = 3, vstep = 3;
  bool bicubic_bezier_u = true, bicubic_bezier_v = true;
  std::map<std::string, ribparse::ParamList> user;  // other Attribute blocks, by name
  std::shared_ptr<const TrimLoops> trim;  // TrimCurve, applied to NuPatch (null: none)
  int32_t area_light = -1;  // the AreaLightSource (index into Scene::lights) this geometry shapes
};

// One renderable object: the primitives of one RIB request (or of one ObjectInstance), with a
// name for picking. Its object id (what the hider records per pixel) is its index + 1 in
// Scene::objects (id 0 = kNoObject = background).
struct Object {
  std::string name;
  std::shared_ptr<const Attributes> attributes;
  M44 object_to_camera;
  std::vector<std::shared_ptr<const Primitive>> primitives;  // roots, never mutated
  std::string request;  // "Sphere", "PatchMesh", ... (for the viewer)
  int csg_node = -1;    // the primitive solid (Scene::csg) its surfaces bound, or -1
  ribparse::SourceLoc loc;
};

struct Scene {
  Options options;
  Camera camera;
  std::vector<Light> lights;
  std::vector<Object> objects;
  std::map<std::string, M44> coordinate_systems;  // named space → camera (space to camera)
  uint64_t primitive_count = 0;
  std::shared_ptr<const CsgTree> csg;  // SolidBegin blocks (null: none)
  std::string rib_path;  // the RIB file, for shader lookup relative to it
  // Object id (index + 1) → object, or null for kNoObject / out of range.
  const Object* object_by_id(uint32_t id) const {
    return id >= 1 && id <= objects.size() ? &objects[id - 1] : nullptr;
  }
};

}  // namespace dice
