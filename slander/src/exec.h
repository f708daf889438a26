// detail::Exec: the VM state of one shader run over one grid. Symbol storage (one aligned arena
// per Exec, reused across runs), the frame stack of structured control flow with its masks, the
// pc, the instruction budget and the fault counters. The interpreter (interp.cpp) advances it
// one instruction at a time; kernels (kernels_*.cpp, builtins_*.cpp) read and write symbol data
// through it. Resumable: the debugger stops between any two instructions.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slander/grid.h"
#include "slander/program.h"
#include "slander/shading_engine.h"

namespace slander::detail {

struct EngineCtx;
struct Exec;

// Debug hook: checked before each instruction; null in normal rendering.
struct DebugHook {
  virtual ~DebugHook() = default;
  virtual bool before(Exec& x) = 0;  // true: pause before the instruction at x.pc
  // At the end of an illuminance body, before the loop moves on to its next light (the
  // debugger runs that light under its hook here). true: pause (x.pc stays at the block end).
  virtual bool before_block_end(Exec&) { return false; }
};

enum class FrameKind : std::uint8_t { Root, IfThen, IfElse, LoopCond, LoopBody, LoopStep, Func,
                                      Illuminance, LightBody };

struct Frame {
  FrameKind kind = FrameKind::Root;
  int op_pc = -1;  // pc of the control op
  int end = 0;     // end of the current block
  std::uint8_t* mask = nullptr;  // active points of the current block
  std::uint8_t* run = nullptr;   // loops/illuminance: points still iterating
  std::uint8_t* alt = nullptr;   // if: the else mask; illuminance: scratch
  int light = -1;                // illuminance: current light
  int depth = 0;                 // index of this frame (for its mask buffers)
};

struct SymFaults {
  int nan = 0, inf = 0, div_zero = 0, domain = 0;
};

enum class RunResult { Done, Paused, Error };

// The scratch slots of Exec::scratch, by owner. A range is written BASE + component.
enum Scratch : int {
  kScratchDerivU = 0,        // 0..2: d/du of a triple's components (area, calculatenormal)
  kScratchDerivV = 3,        // 3..5: d/dv of them
  kScratchDeriv = 0,         // Du/Dv/Deriv: the result component
  kScratchDerivDenU = 1,     // Deriv: d(den)/du
  kScratchDerivDenV = 2,     // Deriv: d(den)/dv
  kScratchDerivDen = 3,      // Deriv: both, 2 strides
  kScratchDerivV2 = 4,       // Deriv: d/dv of the result component
  kScratchFilterDu = 0,      // filterstep: d(s)/du, d(s)/dv
  kScratchFilterDv = 1,
  kScratchFilterLo = 5,      // filterstep: the filtered edges
  kScratchFilterHi = 6,
  kScratchTexCoords = 8,     // 8..11: texture/environment coordinates of the 4-corner forms
  kScratchFootprintX = 12,   // 12..14: a triple's footprint along u
  kScratchFootprintY = 15,   // 15..17: along v
  kScratchRayWidth = 18,     // each point's ray-cone start width (builtins_ray.cpp)
  kScratchRayOrigin = 20,    // 20..22: a uniform ray origin broadcast
  kScratchRayDir = 23,       // 23..25: a uniform ray direction broadcast
  kScratchRayEnd = 26,       // 26..28: shadow("raytrace"): the segment from P to the light
  kScratchRayColour = 29,    // 29..31: trace/transmission/visibility/indirectdiffuse colour
  kScratchRayResult = 32,    // trace's distance, occlusion's value, gather's hit flags
  kScratchGatherIndex = 33,  // gather: the sample index, angle and sample count, broadcast
  kScratchGatherAngle = 34,
  kScratchGatherSamples = 35,
  kScratchJumpMask = 41,     // break/continue/return: the points leaving (bytes)
  kScratchLightN = 42,       // 42..44: diffuse/specular: the unit normal (lighting.cpp)
  kScratchLightV = 45,       // 45..47: specular: the unit view vector
  kScratchLightWork = 48,    // 48..50: specular: N.H, the lobe, the points to sum (bytes)
  kScratchLightGlobals = 64, // 64 + symbol: a light's private copy of a global it writes
};

struct Exec {
  const Program* prog = nullptr;
  EngineCtx* ctx = nullptr;
  int n = 1;        // points
  int stride = 16;  // floats between components of a varying symbol
  int nu = 1, nv = 1;

  std::vector<float*> data;  // per symbol: component 0 of element 0
  std::vector<int> cstep;    // per symbol: floats between components (stride, or 1 if uniform)
  std::vector<std::uint8_t> vary;
  std::vector<std::vector<std::string>> str;  // string symbols: elements * (varying ? n : 1)
  std::vector<std::size_t> offsets;  // per symbol, into the arena
  AlignedFloats arena;
  std::size_t arena_size = 0;

  // running mask
  const std::uint8_t* mask = nullptr;
  bool all_on = true;
  bool any_on = true;  // the running mask has an active point (else the block is skipped)
  std::vector<Frame> frames;
  std::vector<std::unique_ptr<std::uint8_t[]>> mask_buffers;  // 3 per frame depth
  int mask_buffer_stride = 0;  // the stride mask_buffers were allocated for
  std::vector<std::uint8_t> full_mask;

  int pc = 0;
  int section_end = 0;
  std::uint64_t executed = 0;
  std::uint64_t budget = 0;  // 0 = unlimited
  bool done = false;
  bool failed = false;
  bool out_of_budget = false;  // the error that stopped the run was the instruction budget
  std::vector<Diagnostic> errors;

  std::vector<SymFaults> faults;
  std::uint32_t random_counter = 0;

  // light shaders: which points an illuminate/solar ran for, and whether any did
  std::vector<std::uint8_t> lit;
  bool illuminated = false;

  // Scratch floats for kernels (valid until the next scratch() call of the same slot); the
  // slots are named (Scratch below) so that kernels which call one another never share one.
  float* scratch(int slot, int floats);
  std::vector<AlignedFloats> scratch_bufs;
  std::vector<int> scratch_sizes;

  // ---- accessors used by kernels ----
  float* d(int sym) const { return data[sym]; }
  bool v(int sym) const { return vary[sym] != 0; }
  int cs(int sym) const { return cstep[sym]; }
  bool active(int i) const { return all_on || mask[i]; }
  const Symbol& sym(int s) const { return prog->symbols()[s]; }

  // Records a runtime error at the current pc; the run stops.
  void error(const std::string& message);
  void count_faults(int sym, int comps);  // scans active values of sym for NaN/Inf (NaN -> 0)
};

// Interpreter entry points (interp.cpp).
void exec_bind_storage(Exec& x, const Program& prog, int npoints, int stride, int nu, int nv);
void exec_start(Exec& x, int begin, int end);  // all points active
void exec_start_masked(Exec& x, int begin, int end, const std::uint8_t* mask);
RunResult exec_run(Exec& x, DebugHook* hook);
// Inlined call depth at the current pc and the frames' functions (for the debugger).
int exec_fn_depth(const Exec& x);

}  // namespace slander::detail
