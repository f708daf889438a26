// The debug interface: an Execution owns the VM state of ONE shader run on ONE grid and can be
// advanced a little at a time (step an instruction, a source line, over/into/out of inlined
// user functions, run to a line or breakpoint) and inspected at every stop (location, inlined
// call stack, every symbol's values over the grid, the running mask, statistics). It never
// blocks: each call runs until its stop condition and returns, so a GUI can single-step between
// frames. Normal rendering uses the same interpreter with the debug hook pointer null.
//
// Conditional breakpoints: a condition is "SYMBOL OP NUMBER" (OP one of < <= > >= == !=) over a
// float symbol (a triple compares its component .x/.y/.z or [0..2] if written NAME[i]), true at
// ANY active point or at ALL active points; or a full SL boolean expression compiled by giles'
// in-process API (giles::Compiler::compile_expression(program, "s > 0.5 && Ci[0] < 0.1")):
// load its .slc with load_slc_text and add it to BreakCondition::compiled. Its param,
// global and local symbols are bound to the running shader's symbols of the same name, and it
// runs over the current mask each time the breakpoint's line is reached.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "slander/program.h"
#include "slander/shading_engine.h"

namespace slander {

enum class StopReason {
  Step,        // the requested step completed
  Breakpoint,  // a breakpoint (its hit count and condition satisfied)
  Predicate,   // run_until's predicate held
  Finished,    // the shader ran to its end
  Error,       // a runtime error (instruction budget, ...): see errors()
  Fault,       // run_to_fault: an instruction produced NaN or Inf (see last_fault())
};
std::string_view stop_reason_name(StopReason r);

// What an advance of an Execution runs until (one per stepping call below).
enum class StepMode {
  Instruction,  // step_instruction: one instruction
  LineInto,     // step_line: the next instruction on another source line, entering calls
  LineOver,     // step_over: the same, but not deeper than the current inlined function
  Out,          // step_out: until the current inlined function has returned
  Run,          // run: to a breakpoint or the end
  ToLine,       // run_to_line: to the first instruction of a (file, line)
  Until,        // run_until: until a predicate holds
  ToFault,      // run_to_fault: just after the first instruction that produces a NaN or Inf
};

struct StackFrame {
  std::string function;   // "" for a shader body, else the user function
  CodeLocation location;  // current location in that frame (call site for outer frames)
  int pc = 0;
  // The shader the frame runs in (its files give location.file): the Execution's own shader,
  // or, for the innermost frames while a light runs under the debugger, that light.
  const Program* program = nullptr;
  int light = -1;  // index into the group's lights; -1: the Execution's own shader
};

// A variable as the source names it, visible in one frame of the call stack.
struct ScopeVariable {
  std::string name;    // as written ("x")
  std::string symbol;  // the .slc symbol holding it ("x@half", or the argument's symbol)
  SymKind kind = SymKind::Local;  // Param (the shader's), Global, or Local (incl. formals)
};

// The variables visible at instruction `pc` of `program`, in the function whose body holds it:
// what Execution::visible_variables(0) returns when stopped there.
std::vector<ScopeVariable> variables_at(const Program& program, int pc);

struct VarStats {
  double min = 0, max = 0, mean = 0, stddev = 0;
  int count = 0;  // finite values counted (active points × components)
  int nan = 0, inf = 0;
};

// A copy of one symbol's values at a stop.
struct SymbolValues {
  std::string name;
  TypeSpec type;
  bool varying = false;
  int npoints = 1;  // 1 for uniform
  // Element e, component c of point i: floats[(e * ncomp + c) * npoints + i].
  std::vector<float> floats;
  std::vector<std::string> strings;  // element e of point i: strings[e * npoints + i]
  float at(int point, int comp = 0, int elem = 0) const;
};

// An instruction that produced NaN or Inf at active points (fault tracking, see
// Execution::set_fault_tracking).
struct FaultReport {
  int pc = -1;            // the instruction that produced it
  CodeLocation location;  // its source location
  std::string instruction;  // its text ("div $t3 a b")
  std::string symbol;     // the written symbol that holds the NaN/Inf (.slc name)
  bool nan = true;        // NaN (else ±Inf)
  std::vector<int> points;  // the active points where it appeared
  // A math built-in's NaN is replaced by 0 by the VM (and counted): the points are not known,
  // `zeroed` says how many there were.
  int zeroed = 0;
  struct Operand {
    std::string name;
    std::vector<float> value;  // at points[0] (1 or 3 floats); empty for strings/arrays
  };
  std::vector<Operand> operands;  // the instruction's read operands
};

// A varying local read at points where it was never assigned (fault tracking).
struct UninitRead {
  int pc = -1;
  CodeLocation location;
  std::string symbol;  // .slc name
  int points = 0;      // active points that read it unassigned
};

struct BreakCondition {
  std::string symbol;  // "x", "Ci[1]", "P.z"
  enum class Cmp { Lt, Le, Gt, Ge, Eq, Ne } cmp = Cmp::Gt;
  float value = 0;
  bool all_points = false;  // false: any active point
  // A compiled condition (see above), against the Program `shader` (null: any shader, its names
  // bound to the running shader's). When set, symbol/cmp/value are ignored.
  struct Compiled {
    const Program* shader = nullptr;
    std::shared_ptr<const Program> program;
    std::string result;  // the float symbol of `program` holding the condition
    std::vector<int> pcs;  // the pcs of `shader` it is for (empty: all)
  };
  // One per shader for a line several shaders share (a header they all include), and per set of
  // names in scope there (a function inlined twice binds its formals to other symbols at each
  // call): the one for the running shader and pc is used; where none is, it does not hold.
  std::vector<Compiled> compiled;
};
// Parses "x > 0.5", "Ci[0] <= 1"; nullopt if malformed.
std::optional<BreakCondition> parse_break_condition(std::string_view text);

struct Breakpoint {
  int id = 0;
  std::string file;  // basename or full path of the .sl file; "" = any file
  int line = 0;
  int hit_target = 0;  // stop at the N-th hit only (0 = every hit)
  std::optional<BreakCondition> condition;
  bool enabled = true;
  int hits = 0;  // times the line was reached (and the condition held)
};

class Execution {
 public:
  // The group gives lights and message-passing partners (may be null: no lights).
  Execution(ShadingEngine& engine, ShadingGrid& grid, const ShaderInstance& shader,
            const ShaderGroup* group = nullptr);
  ~Execution();
  Execution(const Execution&) = delete;
  Execution& operator=(const Execution&) = delete;

  // Back to the start: parameters re-bound, outputs of the grid restored to what they were when
  // the Execution was made, breakpoint hit counts kept.
  void reset();

  StopReason step_instruction();
  StopReason step_line();   // into: the next instruction on a different source line
  StopReason step_over();   // the next line in this function or a caller
  StopReason step_out();    // until the current inlined function has returned
  StopReason run();         // to a breakpoint or the end
  StopReason run_to_line(std::string_view file, int line);
  // Runs until pred holds before an instruction (checked before each instruction).
  StopReason run_until(const std::function<bool(const Execution&)>& pred);

  // Fault tracking (off by default: it scans every instruction's operands): from the next
  // reset, NaN/Inf produced by an instruction and reads of unassigned varying locals are
  // recorded; run_to_fault() stops just after the first instruction that produces NaN or Inf.
  void set_fault_tracking(bool on);
  bool fault_tracking() const;
  StopReason run_to_fault();
  const std::vector<FaultReport>& faults() const;           // in the order they happened
  const std::vector<UninitRead>& uninitialised_reads() const;  // one per (pc, symbol)

  int add_breakpoint(std::string file, int line, int hit_target = 0,
                     std::optional<BreakCondition> condition = std::nullopt);
  bool remove_breakpoint(int id);
  void clear_breakpoints();
  const std::vector<Breakpoint>& breakpoints() const { return breakpoints_; }

  bool finished() const;
  bool failed() const;
  int pc() const;  // the next instruction to run
  CodeLocation location() const;
  std::string location_text() const;  // "file.sl:12:5"
  std::vector<StackFrame> call_stack() const;  // innermost first

  int npoints() const;
  // The running mask (1 = active) and a symbol's values in frame `frame` of call_stack(): the
  // innermost by default, an outer one reads the shader the frame runs in (the shader that
  // called a light sees its own mask and variables at the call).
  std::span<const std::uint8_t> mask(int frame = 0) const;
  int active_count() const;
  // A symbol's values, or (frame 0) a lookup's footprint field (lookup_names()).
  std::optional<SymbolValues> values(std::string_view symbol, int frame = 0) const;
  // The filter footprints of the texture(), environment() and shadow() calls that have run so far
  // (since reset), as varying floats named CALL@LINE.FIELD ("texture@12.s"; a second call of the
  // same kind on one line is CALL@LINE_2), FIELD one of s, t, swidth, twidth, mip: the lookup's
  // map coordinates, the footprint's extent along s and t, and the MIP level the filter reads
  // (slander/src/lookup_log.h says how each call's are measured). The values are from the call's
  // last run; points it did not run for are 0.
  std::vector<std::string> lookup_names() const;
  // `ran` (if given) receives the points the call ran for.
  std::optional<SymbolValues> lookup_values(std::string_view name, std::vector<std::uint8_t>* ran = nullptr) const;
  // The variables visible in frame `frame` of call_stack() (0 = innermost): the shader's
  // parameters and globals, then that frame's locals and formals by their source names, using
  // the program's variable scopes (Program::var_scopes; an inner block's variable shadows an
  // outer one, a scope ends where its block ends). Outer frames see their locals at the call site.
  std::vector<ScopeVariable> visible_variables(int frame = 0) const;
  // The symbol a source name means in `frame` ("" if none is visible).
  std::string resolve(std::string_view name, int frame = 0) const;
  // Runs a program compiled by giles::Compiler::compile_expression/compile_watch over the
  // current mask, its shader symbols bound to this run's storage, and returns its `result`
  // symbol (the values at inactive points are 0). nullopt and `error` when it cannot run.
  std::optional<SymbolValues> evaluate(const Program& expression, std::string_view result,
                                       std::string& error) const;
  // Over the active points (all points when finished); component -1 = all components.
  std::optional<VarStats> stats(std::string_view symbol, int component = -1) const;

  std::uint64_t executed() const;  // instructions executed so far
  void set_instruction_budget(std::uint64_t n);
  const std::vector<Diagnostic>& errors() const;
  const Program& program() const;  // the Execution's own shader
  const ShaderGroup* group() const { return group_; }  // its lights and partners (may be null)
  // Lights run under the debugger: when the shader is about to query a light that is not cached
  // for its positions (illuminance, ambient, diffuse, specular, phong, or an illuminance loop
  // moving on to its next light), that light runs as part of this Execution, on this grid, at
  // the surface's positions, in the order the VM would run it: stepping into such a line enters
  // the light's source, step over steps over it, step out returns to the surface, breakpoints in
  // the light's file stop there. While it runs, location(), call_stack(), mask(), values(),
  // visible_variables(), evaluate() and stats() are the light's (call_stack(): the light's
  // frames first, then the shader's at the call). Fault tracking covers the shader itself.
  int current_light() const;                 // the light running now, -1: the shader itself
  const Program& current_program() const;    // the program of the innermost frame
  ShadingGrid& grid() { return grid_; }
  const ShadingGrid& grid() const { return grid_; }

  struct State;

 private:
  StopReason advance(StepMode mode, const std::function<bool(const Execution&)>* pred);
  ShadingEngine& engine_;
  ShadingGrid& grid_;
  const ShaderInstance& shader_;
  const ShaderGroup* group_;
  std::vector<Breakpoint> breakpoints_;
  int next_bp_id_ = 1;
  std::unique_ptr<State> state_;
};

}  // namespace slander
