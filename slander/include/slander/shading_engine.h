// The renderer's entry point to the VM. A ShaderInstance is a loaded Program plus the parameter
// values of its RIB call; a ShaderGroup is every shader bound to one primitive (displacement,
// surface, atmosphere, interior/exterior volumes and the active lights). ShadingEngine runs them
// over a ShadingGrid: displacement → surface (each light runs on the same grid the first time an
// illuminance/diffuse/... needs it; L/Cl/Ol are cached per light per grid) → atmosphere.
//
// Threads: Programs, ShaderInstances and Textures are shared read-only; make one ShadingEngine
// per thread (it owns the scratch memory of its runs). RendererServices must be thread-safe.
#pragma once

#include <Imath/ImathMatrix.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "slander/diagnostics.h"
#include "slander/grid.h"
#include "slander/program.h"

namespace slander {

namespace lib {
class TextureAccess;
}

// A value for a shader parameter (from the RIB call) or an attribute/option query.
struct ParamValue {
  std::string name;
  TypeSpec type;
  bool varying = false;            // only meaningful for primvars; RIB values are uniform
  std::vector<float> floats;       // ncomp * elements
  std::vector<std::string> strings;

  static ParamValue of_float(std::string name, float f);
  static ParamValue of_triple(std::string name, BaseType base, float x, float y, float z);
  static ParamValue of_string(std::string name, std::string s);
};

// A light computed by the host program instead of a light shader (slander/embed.h's light
// callbacks). The VM calls illuminate() once per grid and surface position set, like a light
// shader's run, and caches the answer the same way.
struct HostLightQuery {
  int n = 0;                                         // points
  const float* Ps[3] = {nullptr, nullptr, nullptr};  // the surface positions (current space)
  // To fill for every point (prefilled: L 0, Cl 0, Ol 1, lit 0):
  float* L[3] = {nullptr, nullptr, nullptr};   // from the surface point towards the light
  float* Cl[3] = {nullptr, nullptr, nullptr};  // the light's colour arriving at the point
  float* Ol[3] = {nullptr, nullptr, nullptr};
  std::uint8_t* lit = nullptr;                 // 1 where the light reaches the point
};
class HostLight {
 public:
  virtual ~HostLight() = default;
  // An ambient light (no direction): it only adds to ambient(), `lit` and L are ignored.
  virtual bool ambient() const { return false; }
  virtual void illuminate(const HostLightQuery& q) const = 0;
};

// An area light's surface (RiAreaLightSource's geometry), sampled by the renderer. A light
// instance with one runs its shader samples() times per grid, each run with the light's P and N
// the sample's position and normal on the surface (one sample per lit point and run, current
// space); each run is a light of its own for illuminance/diffuse/specular, its Cl divided by
// samples() and multiplied by the transmission from the lit point to the sample (rays).
class AreaLightShape {
 public:
  virtual ~AreaLightShape() = default;
  virtual int samples() const = 0;
  // Sample k of samples() for lit point `point` (at Ps) of a grid with the given seed; false if
  // the shape has no surface (nothing is lit).
  virtual bool sample(std::uint64_t seed, int point, int k, const float Ps[3], float P[3], float N[3]) const = 0;
};

class ShaderInstance {
 public:
  explicit ShaderInstance(std::shared_ptr<const Program> program);
  std::shared_ptr<const Program> program;
  std::vector<ParamValue> params;  // values given in the RIB call; override defaults
  // "shader" space: the transform in effect when the shader was instanced, shader → current.
  Imath::M44f shader_to_current;
  // A host light (program is then null): used in ShaderGroup::lights like a light shader.
  std::shared_ptr<const HostLight> host_light;
  // An area light's shape (light instances only; null: a light at shader space's origin).
  std::shared_ptr<const AreaLightShape> area;
  // Replaces or adds a value by name.
  void set_param(ParamValue v);
  const ParamValue* find_param(std::string_view name) const;
};

struct ShaderGroup {
  const ShaderInstance* displacement = nullptr;
  const ShaderInstance* surface = nullptr;
  const ShaderInstance* atmosphere = nullptr;
  const ShaderInstance* interior = nullptr;
  const ShaderInstance* exterior = nullptr;
  std::vector<const ShaderInstance*> lights;  // the lights that are on for this primitive
};

// Texture maps shared by every engine of a renderer (thread-safe), over OpenImageIO.
class Textures {
 public:
  explicit Textures(DiagnosticSink* sink = nullptr);
  ~Textures();
  Textures(const Textures&) = delete;
  Textures& operator=(const Textures&) = delete;
  void set_search_path(std::string_view path);  // RenderMan "texture" searchpath
  // Bound on the texture cache's memory (Option "limits" "texturememory"); <= 0 keeps OIIO's.
  void set_memory_limit_mb(float mb);
  // Binds a map name to a file ahead of the search path (e.g. "in0" for an input image).
  void set_alias(std::string_view name, std::string file);
  float memory_limit_mb() const;  // as OIIO's cache has it now
  lib::TextureAccess& access();

 private:
  std::unique_ptr<lib::TextureAccess> access_;
};

// The token/value options of a ray call (RISpec's trace plus the PRMan/Pixie forms of trace,
// transmission, occlusion, indirectdiffuse, gather and shadow("raytrace")).
struct RayOptions {
  int samples = 1;                  // "samples": rays per point (averaged)
  float samplecone = 0.0f;          // "samplecone" (trace/transmission/shadow "blur"): half-angle, radians
  float coneangle = 1.5707963f;     // "coneangle" (occlusion/indirectdiffuse): half-angle, radians
  float maxdist = 1e30f;            // "maxdist": hits farther away are ignored
  float bias = -1.0f;               // "bias": < 0 takes Option "trace" "bias"
  std::string label;                // "label": rayinfo("label") in the hit's shaders
  std::string subset;               // "subset": only objects of this trace group (Attribute "grouping" "membership")
  std::string hitsides = "both";    // "hitsides": "front", "back" or "both"
  std::string distribution = "cosine";  // "distribution": "cosine" or "uniform" (occlusion/indirectdiffuse)
  std::string hitmode;              // "hitmode": "primitive" or "shader"; empty: the hit's attribute
};

// Rays of one call: n points, SoA origins and directions (or end points, or the hemisphere axis:
// see each method), the running mask (mask[i] != 0: compute point i), the call's options and a
// seed for its sample sequences. The seed depends only on the grid and the call, never on the
// thread, so sampled results are identical for any thread count.
struct RayBatch {
  int n = 0;
  const std::uint8_t* mask = nullptr;
  const float* org[3] = {nullptr, nullptr, nullptr};
  const float* dir[3] = {nullptr, nullptr, nullptr};
  RayOptions options;
  std::uint64_t seed = 0;
  // Per point, may be null: the origins' motion per unit time (dPdtime: a moving surface's rays
  // start where it is at the ray's time) and the footprint's width at the origin (the ray cone
  // that filters texture lookups at the hits).
  const float* dPdtime[3] = {nullptr, nullptr, nullptr};
  const float* width = nullptr;
};

// One output a gather() asks for ("surface:Ci", "surface:<output variable>", "ray:direction",
// "ray:length", "ray:origin", "primitive:P"/"N"/"Ng"/"s"/"t"/"u"/"v"/"Cs"/"Os"): `components`
// arrays of n floats, filled at points that hit (and "ray:*" at every running point).
struct RayOutput {
  std::string name;
  int components = 1;
  float* data[3] = {nullptr, nullptr, nullptr};
};

// gather()'s category: "illuminance" traces the rays; "samplepattern" (PRMan) traces none, it
// only makes the sample directions (every sample runs the hit branch with "ray:origin" and
// "ray:direction" set, the other outputs unchanged).
enum class GatherCategory { Illuminance, SamplePattern };

// What the VM asks of the renderer. Every method has a defined default (no renderer: black
// rays, identity-less spaces unknown, no attributes).
class RendererServices {
 public:
  virtual ~RendererServices() = default;
  // The matrix mapping points of `space` ("world", "object" is handled by the VM from the grid,
  // "camera", "screen", "raster", "NDC", named coordinate systems) into "current" (camera).
  virtual bool space_to_current(std::string_view space, Imath::M44f& m) { return false; }
  // Attribute/option/rendererinfo queries (RISpec Tables 15.4-15.6), e.g. "ShadingRate".
  virtual bool attribute(std::string_view name, ParamValue& out) { return false; }
  virtual bool option(std::string_view name, ParamValue& out) { return false; }
  // trace(P, R): colour arriving at P from direction R; `dist` (may be null) gets the distance
  // to the nearest hit (1e30 on a miss). r, g, b null: only the distance (nothing is shaded).
  // Default: black, no hit.
  virtual void trace(const RayBatch& rays, float* r, float* g, float* b, float* dist);
  // transmission(P0, P1) (dir = P1): light passing from P0 to P1, 1 = unoccluded. Default: 1.
  virtual void transmission(const RayBatch& rays, float* r, float* g, float* b);
  // occlusion(P, N) (dir = N, options.samples rays): fraction of the cone around N that is
  // blocked. Default 0.
  virtual void occlusion(const RayBatch& rays, float* out);
  // indirectdiffuse(P, N) (dir = N): mean colour seen over the cone around N. Default black.
  virtual void indirectdiffuse(const RayBatch& rays, float* r, float* g, float* b);
  // One gather() sample: sample index[i] of samples[i] in the cone of half-angle angle[i] around
  // dir; hit[i] = 1 where the ray hit something (outputs filled there), or, for SamplePattern,
  // wherever a direction was made (no ray is traced). Default: no samples, every ray misses.
  virtual void gather(const RayBatch& rays, GatherCategory category, const float* index,
                      const float* angle, const float* samples, std::vector<RayOutput>& outputs,
                      float* hit);
  // The ray being shaded: raylevel() (0 for camera rays), isshadowray(), and rayinfo's
  // uniform answers ("depth", "label", "shadow"); origin/direction/length come from P and I.
  virtual int ray_level() { return 0; }
  virtual bool is_shadow_ray() { return false; }
  virtual bool rayinfo(std::string_view name, ParamValue& out) { return false; }
  // Camera clipping planes for depth().
  virtual void clipping(float& near_plane, float& far_plane) {
    near_plane = 0.1f;
    far_plane = 10000.0f;
  }
  // printf() output; default: ignored.
  virtual void print(std::string_view text) {}
  virtual Textures* textures() { return nullptr; }
};

// Per-run floating point fault counts of one symbol (NaN/Inf produced, divisions by zero,
// domain errors such as log or sqrt of a negative).
struct FaultCount {
  std::string symbol;
  int nan = 0;
  int inf = 0;
  int div_zero = 0;
  int domain = 0;
};

class ShadingEngine {
 public:
  explicit ShadingEngine(RendererServices* services = nullptr, DiagnosticSink* sink = nullptr);
  ~ShadingEngine();
  ShadingEngine(const ShadingEngine&) = delete;
  ShadingEngine& operator=(const ShadingEngine&) = delete;

  // The whole sequence for one grid: displacement, surface (with its lights), atmosphere.
  bool shade(ShadingGrid& grid, const ShaderGroup& group);
  // The stages one by one (call them in this order for one grid).
  bool run_displacement(ShadingGrid& grid, const ShaderGroup& group);
  bool run_surface(ShadingGrid& grid, const ShaderGroup& group);
  bool run_atmosphere(ShadingGrid& grid, const ShaderGroup& group);
  // Runs one light on a surface grid: fills the grid's L (surface → light), Cl and Ol.
  bool run_light(ShadingGrid& grid, const ShaderInstance& light);
  // Imager: the grid is the pixels (P raster position, Ci, Oi, alpha).
  bool run_imager(ShadingGrid& grid, const ShaderInstance& imager);

  // Limit on executed instructions (loop back edges included) per run, 0 = none: a runaway
  // loop becomes an error. The default (kDefaultInstructionBudget) only stops shaders that would
  // never end: a real shader executes thousands of instructions per grid, a 1000-iteration loop
  // of 100 instructions 10^5.
  static constexpr std::uint64_t kDefaultInstructionBudget = 50'000'000;
  void set_instruction_budget(std::uint64_t n) { budget_ = n; }
  std::uint64_t instruction_budget() const { return budget_; }
  // Whether the last run_* call stopped because it ran out of its instruction budget.
  bool last_run_out_of_budget() const { return out_of_budget_; }
  // Faults of the last run_* call, one entry per symbol with any.
  const std::vector<FaultCount>& faults() const { return faults_; }
  // The values of parameter `name` (an output variable, typically) of the shader that ran last at
  // `stage` on `grid`: `components` rows of grid.npoints() floats (a uniform value repeated, missing
  // components 0). False if that stage did not run on this grid, or has no such non-string parameter.
  bool read_parameter(ShaderType stage, std::string_view name, const ShadingGrid& grid,
                      int components, float* out) const;

  RendererServices* services() const { return services_; }
  DiagnosticSink& sink() const { return *sink_; }

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  friend class Execution;
  RendererServices* services_;
  DiagnosticSink* sink_;
  std::uint64_t budget_ = kDefaultInstructionBudget;
  bool out_of_budget_ = false;
  std::vector<FaultCount> faults_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slander
