// Internal: the bridge between diced grids and the shading VM.
//   Grid (dice) --fill_shading_grid--> slander::ShadingGrid --ShadingEngine--> Ci, Oi, P, N
// ShadingContext holds the shader instances of one render (one set per distinct Attributes,
// lights shared), built once in Renderer::prepare and read-only afterwards.
#pragma once

#include <map>
#include <atomic>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "dice/object_shading.h"
#include "dice/output/pixel_block.h"
#include "dice/renderer.h"
#include "dice/scene.h"
#include "slander/grid.h"
#include "slander/shading_engine.h"

namespace dice::detail {

struct ShaderSet {
  std::unique_ptr<slander::ShaderInstance> surface, displacement, atmosphere, interior, exterior;
  slander::ShaderGroup group;
  bool default_surface = true;  // no usable surface shader: the built-in default
  // Set when a stage ran out of its instruction budget on some grid: it is not run again this
  // frame (it would be on every grid). Shared by the render threads.
  mutable std::atomic<bool> surface_runaway{false}, displacement_runaway{false},
      atmosphere_runaway{false};
  std::vector<GridLight> light_names;  // parallel to group.lights
};

// What a GridShading needs of its renderer (Renderer::Impl): the scene, each object's shaders,
// and the once-per-frame report of a shader that ran out of its budget (true: it did, and is
// flagged in `flag` so no later grid runs it).
struct StageHost {
  virtual ~StageHost() = default;
  virtual const Scene& stage_scene() const = 0;
  virtual const ShaderSet& stage_shaders(uint32_t object) const = 0;
  virtual bool note_runaway(bool out_of_budget, const slander::ShaderInstance& inst, std::atomic<bool>& flag) = 0;
};

// Thread-safe forwarding of slander diagnostics into the RIB-side sink, with a cap so a shader
// failing on every grid reports a bounded number of messages.
class SharedSink : public slander::DiagnosticSink {
 public:
  explicit SharedSink(ribparse::DiagnosticSink& to) : to_(to) {}
  void report(const slander::Diagnostic& d) override;
  int errors() const { return errors_; }

 private:
  ribparse::DiagnosticSink& to_;
  std::mutex mutex_;
  // Warnings already passed on: the VM reports a warning once per engine, and every render
  // thread has its own engine, so the same warning would come once per thread.
  std::set<std::string> warned_;
  int reported_ = 0;
  int errors_ = 0;
};

class Services : public slander::RendererServices {
 public:
  Services(const Scene& scene, slander::Textures* textures) : scene_(scene), textures_(textures) {}
  bool space_to_current(std::string_view space, Imath::M44f& m) override;
  bool option(std::string_view name, slander::ParamValue& out) override;
  void clipping(float& near_plane, float& far_plane) override;
  slander::Textures* textures() override { return textures_; }

 private:
  const Scene& scene_;
  slander::Textures* textures_;
};

// A RIB shader call as a ShaderInstance (parameter values converted, points to camera space).
std::unique_ptr<slander::ShaderInstance> make_instance(std::shared_ptr<const slander::Program> p,
                                                       const ShaderUse& use);

// Copies the diced grid's globals and primitive variables into `sg`: sized nu × nv, or nu × 2nv
// for a time twin (slander::ShadingGrid::twin_time; both halves get the grid as diced, the caller
// then sets the second half's P with set_positions).
void fill_shading_grid(const Grid& g, const Object& obj, bool perspective, uint32_t object_id,
                       const PieceKey& key, slander::ShadingGrid& sg);

// P and I (from the eye to P; orthographic: along +z) of the points [at, at + P.size()) of `sg`.
void set_positions(const Vec3Array& P, bool perspective, size_t at, slander::ShadingGrid& sg);

// Ci = Os·Cs·(0.2 + 0.8·|N̂·Î|), Oi = Os: the surface used when none is given or found.
void default_surface(slander::ShadingGrid& sg);

// Runs an Imager shader over a bucket's pixels (after exposure). Per pixel: P = raster position
// of the pixel centre (x + 0.5, y + 0.5, 0), u = s = (x + 0.5) / xres, v = t = (y + 0.5) / yres,
// du = 1 / xres, dv = 1 / yres (slander/pixel_space.h, as `buffy imgshade`), Ci = (r, g, b) (premultiplied, as resolved),
// Oi = (a, a, a), alpha = a, ncomps = 3, time = dtime = 0. SL's alpha is a uniform global, so
// pixels are shaded in groups sharing one alpha value: the whole block as one width × height
// grid when every pixel agrees, otherwise one n × 1 grid per distinct value (pixels in raster
// order; derivatives then run along that row). Written back: r, g, b = Ci; a = alpha if the
// shader changed alpha, else the mean of Oi if it changed Oi, else unchanged. z, ids and AOVs
// are left alone. A group whose run fails (reported to the engine's sink) keeps its pixels.
void run_imager(slander::ShadingEngine& engine, const slander::ShaderInstance& imager,
                PixelBlock& block, int xres, int yres);

}  // namespace dice::detail
