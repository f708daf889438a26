// Engine internals shared by the ShadingEngine (engine.cpp) and the debugger (debug.cpp):
// preparing an Exec for a shader instance on a grid (storage, globals, parameters), collecting
// its faults and errors, and the per-engine caches (stage runs, lights).
#pragma once

#include <memory>
#include <vector>

#include "engine_ctx.h"

namespace slander {

struct ShadingEngine::Impl {
  std::unique_ptr<detail::Exec> stage[5];             // by ShaderType
  std::shared_ptr<detail::EngineCtx> stage_ctx[5];
  std::vector<detail::LightResult> lights;            // cache of the current surface grid
  const detail::Exec* finished[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
  const ShadingGrid* finished_grid[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
};

namespace detail {

// Binds storage, globals (into the grid) and parameters; leaves x ready to start main.
// Returns false (errors in x.errors) if a parameter's init block failed.
bool prepare_exec(Exec& x, EngineCtx& ctx, ShadingGrid& grid, const ShaderInstance& inst,
                  std::uint64_t budget);
// Appends x's fault counts to out and reports x's errors to the sink.
void collect_faults(const Exec& x, std::vector<FaultCount>& out);
void report_errors(const Exec& x, DiagnosticSink& sink);
// The group's lights into a light cache (an area light is one entry per sample).
void reset_lights(std::vector<LightResult>& out, const std::vector<const ShaderInstance*>& lights);
// Sets up ctx for a run of `inst` of the group on grid by engine e.
void init_ctx(EngineCtx& ctx, ShadingEngine& e, ShadingGrid& grid, const ShaderInstance& inst,
              const ShaderGroup* group);

}  // namespace detail
}  // namespace slander
