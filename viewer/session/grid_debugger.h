// The debugging half of a SessionEngine, independent of where the grids come from: a set of
// shading grids, each with a slander::Execution, moved together. Steps apply to every grid; the
// first unfinished grid gives the location and the call stack; reads and watches go over every
// grid with its running mask and raster positions; breakpoints (conditions compiled by giles)
// are installed into every Execution; faults and uninitialised reads are collected; texture
// lookups' footprints read as variables (CALL@LINE.FIELD).
//
// A grid may run several shaders one after the other (the scene engine's displacement, surface,
// atmosphere stages): a subclass overrides done() and finish_stage() (which replaces the grid's
// Execution by the next stage's, made ready by prepare()) and shader_label(). By default a grid
// runs one shader and is done when its Execution has finished (the image engine).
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

// One grid under the debugger: its shading grid and the group its shader runs in (when the
// debugger owns them; null/empty when its engine keeps them), the Execution of the shader it
// runs (kept after the last one has finished, for reading), and the raster x, y of every point
// (for splats and picking).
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

  virtual ~GridDebugger() = default;

  // Takes grids whose `exec` is made (each is prepared here: budget, fault tracking, reset).
  // `program` is the shader being debugged (breakpoints without a file are in its main file).
  // Conditions compile (giles) against each shader with code at their line, watches against the
  // shader they are in.
  void start(std::vector<DebuggedGrid> grids, const slander::Program& program, std::string shader_name);
  void clear();
  bool empty() const { return grids_.empty(); }
  std::vector<DebuggedGrid>& grids() { return grids_; }

  StopReason step(SessionEngine::Step kind, int target_line,
                  const std::vector<Breakpoint>& breakpoints, std::string& error);
  // Every grid to its first write of `var` outside [lo, hi] (range_watch.h).
  StopReason run_to_range(const std::string& var, float lo, float hi,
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

 protected:
  // The grid has run all its shaders.
  virtual bool done(const DebuggedGrid& g) const { return g.exec->finished(); }
  // Its Execution ran to its end: the grid moves on to its next shader, if any.
  virtual void finish_stage(DebuggedGrid& g) { (void)g; }
  // "plastic surface": the shader a frame of the grid's call stack runs in.
  virtual std::string shader_label(const DebuggedGrid& g, const slander::StackFrame& f) const;
  // A global the shader never mentions (P in most imagers) is read from the grid, which holds
  // what the host gave it (off: such a name is not a variable).
  virtual bool reads_grid_globals() const { return true; }

  // A new Execution of a grid made ready: budget, fault tracking, reset, the breakpoints.
  void prepare(slander::Execution& x) const;
  int index_of(const DebuggedGrid& g) const { return int(&g - grids_.data()); }

  std::vector<DebuggedGrid> grids_;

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
  struct ParsedBreakpoint {
    std::string file;
    int line = 0;
    int hits = 0;
    std::optional<slander::BreakCondition> condition;
  };
  static std::optional<SymbolRef> parse_symbol_ref(const std::string& text);
  static std::string source_name(const std::string& symbol);
  static slander::SymbolValues grid_global(const slander::ShadingGrid& grid,
                                           slander::Global global);
  static SourceLocation source_location(const slander::Program& prog,
                                        const slander::CodeLocation& loc);
  static bool is_lookup_name(const std::string& name);
  static const slander::Program* frame_program_of(const DebuggedGrid& g, int frame);
  static void inactive_grid(const DebuggedGrid& g, GridValues& grid);

  FaultInfo to_fault(const DebuggedGrid& g, const slander::FaultReport& r) const;
  bool to_grid(const slander::SymbolValues& values, const SymbolRef& ref, const DebuggedGrid& g,
               GridValues& grid, std::string& error, int frame) const;
  bool read_lookup(const std::string& name, std::vector<GridValues>& out,
                   std::string& error) const;
  std::string main_file() const;
  void apply_breakpoints(slander::Execution& x) const;
  bool install_breakpoints(const std::vector<Breakpoint>& breakpoints, std::string& error);
  std::string resolve_symbol(const std::string& name, int frame) const;
  std::vector<const slander::Program*> shaders() const;
  bool a_shader_has(const std::string& name) const;
  std::vector<const slander::Program*> condition_shaders(const std::string& file, int line,
                                                         bool& exact) const;
  std::optional<slander::BreakCondition> compile_condition(const std::string& file, int line,
                                                           const std::string& text,
                                                           std::string& error) const;
  bool all_finished() const;
  const DebuggedGrid* current_grid() const;
  const slander::Execution* current() const;
  const slander::Program* frame_program(int frame) const;

  const slander::Program* program_ = nullptr;  // the shader being debugged
  std::string shader_name_;
  std::vector<Breakpoint> installed_;
  std::vector<ParsedBreakpoint> breakpoints_;         // as installed in every Execution
  std::map<std::string, CompiledWatch> watch_cache_;  // by shader, expression, names in scope
  std::optional<FaultInfo> fault_;                    // of the last step
};

}  // namespace buffy::viewer
