// The shading of diced grids, stage by stage, as the render does it: one code path for the
// renderer and the debugger.
//
//   GridShading   one diced grid: its globals filled (P, N, I, s, t, primitive variables,
//                 time/dtime/dPdtime when it moves), then the stages in the render's order:
//                   Displacement  the displacement shader; P copied back into the grid, edges
//                                 re-snapped so neighbours meet, I recomputed, the motion
//                                 samples moved alike; then Sides 1 culling per micropolygon
//                   Surface       the surface shader (its lights run on this grid from its
//                                 illuminance/diffuse/...), or the default surface when there
//                                 is none or it ran out of its budget
//                   Atmosphere    the atmosphere (volume) shader
//                 Stages without a shader are passed by themselves, so shader() is the next
//                 stage's shader until stage() is Done. run() runs the stage with a
//                 slander::ShadingEngine; a debugger runs shader() on shading() itself (under
//                 slander::Execution) and calls complete(), and the grid moves on exactly as
//                 after run().
//   Renderer::shade_object_grids(id, up_to, hook)
//                 "the grids of object X shaded up to stage S": every grid of the object, split
//                 and diced with the render's decisions, shaded through the stages before
//                 `up_to` (Stage::Done: all of them). A ShadingHook may take over any stage.
//                 Culled grids are dropped.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dice/grid.h"
#include "dice/primitive.h"
#include "slander/grid.h"
#include "slander/shading_engine.h"

namespace dice {

namespace detail {
struct StageHost;
}

enum class Stage : std::uint8_t { Displacement, Surface, Atmosphere, Done };
const char* stage_name(Stage s);  // "displacement", "surface", "atmosphere", "done"

// A light of a grid's shader group (parallel to group().lights).
struct GridLight {
  std::string shader;  // its shader's name ("distantlight")
  std::string handle;  // its RIB handle: the sequence number or name ("key", "2")
};

class GridShading {
 public:
  // The diced grid `g` of piece `p` (kept by reference: it must outlive this object, unless
  // `owned` holds it).
  GridShading(detail::StageHost& host, const Primitive& p, Grid& g, std::unique_ptr<Grid> owned = nullptr);
  ~GridShading();
  GridShading(const GridShading&) = delete;
  GridShading& operator=(const GridShading&) = delete;

  Stage stage() const { return stage_; }                        // the next stage to run
  const slander::ShaderInstance* shader() const;                // its shader (null when Done)
  const slander::ShaderGroup& group() const;                    // every shader of the object
  const std::vector<GridLight>& lights() const;                 // group().lights' names
  slander::ShadingGrid& shading() { return sg_; }
  const slander::ShadingGrid& shading() const { return sg_; }
  const Grid& grid() const { return *g_; }
  uint32_t object_id() const { return object_id_; }             // as the framebuffer has it
  const PieceKey& key() const { return key_; }
  bool culled() const { return culled_; }  // Sides 1 and every micropolygon faces away
  // Sides 1: one flag per micropolygon facing away (empty: all visible). Valid from Surface on.
  std::vector<std::uint8_t>& hidden() { return hidden_; }
  bool moving() const { return moving_; }

  // Runs stage() with `engine` and moves on to the next stage with a shader.
  void run(slander::ShadingEngine& engine);
  // The same after the caller ran shader() on shading() itself: ok = it ran to its end,
  // out_of_budget = it stopped on its instruction budget (then it is not run again this frame,
  // as in the render, and a surface falls back to the default surface).
  void complete(bool ok, bool out_of_budget);
  // Raster x, y of every point at the current P (interleaved).
  void raster_positions(std::vector<float>& xy) const;

 private:
  void finish_stage(bool ok, bool out_of_budget);
  void after_displacement();
  void pass_empty_stages();

  detail::StageHost& host_;
  Grid* g_ = nullptr;
  std::unique_ptr<Grid> owned_;
  slander::ShadingGrid sg_;
  uint32_t object_id_ = 0;
  uint32_t object_ = 0;  // index into the scene's objects
  PieceKey key_;
  Stage stage_ = Stage::Displacement;
  bool moving_ = false, culled_ = false;
  Vec3Array undisplaced_;
  std::vector<std::uint8_t> hidden_;
};

// Told of (and able to take over) each stage of shade_object_grids' grids.
class ShadingHook {
 public:
  virtual ~ShadingHook() = default;
  // A new grid, before any stage ran. false: leave it out (and stop the walk).
  virtual bool grid(GridShading&) { return true; }
  // Before stage g.stage() runs: true when the hook ran g.shader() itself and called
  // g.complete(); false lets the renderer run it.
  virtual bool stage(GridShading&) { return false; }
};

}  // namespace dice
