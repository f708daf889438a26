// The debugging half of a SessionEngine, independent of where the grids come from: a set of
// shading grids, each with a slander::Execution of one shader, moved together. Steps apply to
// every grid; the first unfinished grid gives the location and the call stack; reads and watches
// go over every grid with its running mask and raster positions; breakpoints (conditions
// compiled by giles) are installed into every Execution; faults and uninitialised reads are
// collected. The image engine (engine_image.cpp) runs on it; engine_scene.cpp has the same logic
// inline over the renderer's re-diced grids.
#pragma once

#include <slander/debug.h>
#include <slander/grid.h>
#include <slander/program.h>
#include <slander/shading_engine.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/debug_session.h"

namespace buffy::viewer {

// One grid under the debugger: its shading grid, the group its shader runs in, its Execution,
// and the raster x, y of every point (for splats and picking).
struct DebuggedGrid {
  std::unique_ptr<slander::ShadingGrid> grid;
  slander::ShaderGroup group;
  std::unique_ptr<slander::Execution> exec;
  std::vector<float> raster;
};

class GridDebugger {
 public:
  // Instruction budget per grid per step command: a runaway loop becomes an error, not a hang.
  static constexpr std::uint64_t kInstructionBudget = 200'000'000;

  // Takes grids whose `exec` is made (fault tracking is turned on and each is reset here).
  // `slc_text` is the shader's compiled text (conditions and watches compile against it; empty:
  // compiled from `source_path` when first needed).
  void start(std::vector<DebuggedGrid> grids, std::string shader_name, std::string source_path,
             std::string slc_text);
  void clear();
  bool empty() const { return grids_.empty(); }
  std::vector<DebuggedGrid>& grids() { return grids_; }

  StopReason step(SessionEngine::Step kind, int target_line,
                  const std::vector<Breakpoint>& breakpoints, std::string& error);
  SourceLocation location() const;
  std::vector<std::string> call_stack() const;
  std::vector<FrameInfo> frames() const;
  std::optional<FaultInfo> fault() const { return fault_; }
  std::vector<UninitInfo> uninitialised_reads() const;
  std::vector<VariableInfo> variables_in_frame(int frame) const;
  bool read_in_frame(const std::string& name, std::vector<GridValues>& out, std::string& error,
                     int frame) const;
  bool evaluate(const std::string& expression, std::vector<GridValues>& out, std::string& error);

 private:
  struct CompiledWatch {
    std::shared_ptr<const slander::Program> program;
    std::string result;
    std::string error;
  };
  struct SymbolRef {
    std::string symbol;
    int index = -1;      // [i]: array element, or component of a triple
    int component = -1;  // .x/.y/.z
  };
  static std::optional<SymbolRef> parse_symbol_ref(const std::string& text);
  static std::string source_name(const std::string& symbol);
  static slander::SymbolValues grid_global(const slander::ShadingGrid& grid,
                                           slander::Global global);

  SourceLocation source_location(const slander::CodeLocation& loc) const;
  FaultInfo to_fault(const DebuggedGrid& g, const slander::FaultReport& r) const;
  bool to_grid(const slander::SymbolValues& values, const SymbolRef& ref, const DebuggedGrid& g,
               GridValues& grid, std::string& error) const;
  bool shader_slc(std::string& error);
  std::string main_file() const;
  bool install_breakpoints(const std::vector<Breakpoint>& breakpoints, std::string& error);
  std::string resolve_symbol(const std::string& name, int frame) const;
  std::optional<slander::BreakCondition> compile_condition(const std::string& text,
                                                           std::string& error);
  bool all_finished() const;
  const slander::Execution* current() const;

  std::vector<DebuggedGrid> grids_;
  const slander::Program* program_ = nullptr;
  std::string shader_name_, source_path_, slc_text_;
  std::vector<Breakpoint> installed_;
  std::map<std::string, CompiledWatch> watch_cache_;  // by expression and names in scope
  std::optional<FaultInfo> fault_;                    // of the last step
};

}  // namespace buffy::viewer
