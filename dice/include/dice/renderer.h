// Renderer: renders one Scene bucket by bucket, in parallel (TBB), into a Framebuffer.
//
//   prepare(): load every shader the scene names, make the shader instances per attribute set
//   render():  roots go to the bucket where their (displacement-grown, filter-grown) raster bound
//              starts; each bucket splits its pieces (children whose bound starts in a later
//              bucket are forwarded there), dices the small ones into grids, shades them
//              (displacement → surface with lights → atmosphere), hands each grid to the hider
//              of this bucket and forwards it to the later buckets it overlaps, then resolves.
//              Buckets run in anti-diagonal waves (every forward goes right/down), each bucket's
//              inputs sorted by piece key, so the image is identical for any thread count.
//   shade_object_grids(): the debugger's entry: re-splits and re-dices one object with the
//              same decisions and shades its grids up to a stage through GridShading, the code
//              path render() shades with (object_shading.h).
#pragma once

#include <cstdint>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dice/grid.h"
#include "dice/output/framebuffer.h"
#include "dice/scene.h"
#include "dice/shader_library.h"
#include "ribparse/diagnostics.h"

namespace slander {
class ShadingGrid;
struct ShaderGroup;
class ShaderInstance;
class ShadingEngine;
}  // namespace slander

namespace dice {

class GridShading;
class ShadingHook;
class Primitive;
enum class Stage : std::uint8_t;

struct RenderStats {
  uint64_t grids = 0;           // grids diced and shaded
  uint64_t micropolygons = 0;   // in those grids
  uint64_t splits = 0;          // pieces split
  uint64_t culled = 0;          // pieces culled (off screen, clipped, backfacing, hidden LOD)
  uint64_t buckets = 0;
  size_t peak_grid_bytes = 0;   // most memory held at once by shaded grids awaiting buckets
  double seconds = 0;
  // The bucket layout and each bucket's cost: the CPU time of the thread that processed it
  // (row-major, buckets_x per row), for load-balance and scaling figures.
  int buckets_x = 0, buckets_y = 0;
  std::vector<float> bucket_cpu_seconds;
};

// What the viewer needs to know of an object (picking and the shader list).
struct ObjectInfo {
  uint32_t id = 0;  // the id the framebuffer holds per pixel
  std::string name;
  std::string request;  // "Sphere", "PointsPolygons", ...
  std::string surface, displacement, atmosphere;
  std::vector<std::string> lights;
  ribparse::SourceLoc loc;
};

// A grid ready to shade, as handed to grids_of_object's callback.
struct DebugGrid {
  uint32_t object_id = 0;
  PieceKey key;
  const Grid* grid = nullptr;                 // the diced grid (raster filled before displacement)
  slander::ShadingGrid* shading = nullptr;    // globals and primitive variables filled
  const slander::ShaderGroup* shaders = nullptr;
};

struct RenderOptions {
  int threads = 0;  // 0: TBB's default
  // Called after each bucket (serialised): buckets done, total.
  std::function<void(int, int)> progress;
  // Draw only these buckets' pixels? (no: the whole crop window is rendered)
  // Tests only: false dices every piece without T-junction stitching (docs/dice.md, rule 4),
  // to show the cracks it closes.
  bool stitch = true;
};

class Renderer {
 public:
  Renderer(const Scene& scene, ShaderLibrary& shaders, ribparse::DiagnosticSink& sink);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Loads shaders and builds instances. False if a shader failed in a way that makes the frame
  // meaningless (errors are reported; missing surface shaders fall back to the default surface).
  bool prepare();
  // Renders the frame into `fb` (whose options must be the scene's hider options and AOVs).
  bool render(Framebuffer& fb, const RenderOptions& options = {});

  // Calls `cb` with every shading-ready grid of object `id`, in the order rendering dices them
  // (the same splits and grid sizes, independent of buckets). The grid's data is valid during
  // the call only. Returns false if the id is unknown. `cb` returns false to stop early.
  using GridCallback = std::function<bool(DebugGrid&)>;
  bool grids_of_object(uint32_t id, const GridCallback& cb);
  // "The grids of object X shaded up to stage S": every grid of object `id` (at most
  // `max_grids`), split and diced as rendering dices it, shaded by GridShading through the
  // stages before `up_to` (Stage::Done: every stage) with `engine` (null: one made by
  // make_shading_engine), `hook` (may be null) told of each grid and offered each stage.
  // Culled grids are left out; empty for an unknown id.
  std::vector<std::unique_ptr<GridShading>> shade_object_grids(uint32_t id, Stage up_to, ShadingHook* hook = nullptr,
                                                               size_t max_grids = SIZE_MAX,
                                                               slander::ShadingEngine* engine = nullptr);
  // A shading engine as the render's threads have it: the renderer's services (coordinate
  // systems, textures, rays, options), its instruction budget; messages go to `sink` (null:
  // the renderer's).
  std::unique_ptr<slander::ShadingEngine> make_shading_engine(buffy::DiagnosticSink* sink = nullptr);
  // Raster x, y of every point of a shading grid at its current P (e.g. after the debugger ran
  // the displacement shader), to splat a variable's values into the image.
  void raster_positions(const slander::ShadingGrid& g, std::vector<float>& x,
                        std::vector<float>& y) const;

  const std::vector<ObjectInfo>& objects() const { return objects_; }
  const ObjectInfo* object(uint32_t id) const;
  const RenderStats& stats() const { return stats_; }
  const Scene& scene() const { return scene_; }

  struct Impl;

 private:
  bool walk_object(uint32_t id, const std::function<bool(const Primitive&, Grid&)>& cb);
  const Scene& scene_;
  ShaderLibrary& shaders_;
  ribparse::DiagnosticSink& sink_;
  std::vector<ObjectInfo> objects_;
  RenderStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dice
