// The debug session: everything the viewer does that is not drawing. It is shared by the GUI,
// the script runner and (later) a Debug Adapter Protocol server, so it owns no GUI code.
//
// Flow: open a document (a RIB scene, or one shader on a preview sphere) → render it on a worker
// thread (the GUI polls `framebuffer()` each frame, buckets appear as they finish) → `pick` a
// pixel: the object that won it is selected → the session asks its engine to re-dice exactly
// that object's grids, as the render did, and to run the object's shaders over them under the
// VM's debug hooks → run / step / breakpoints move every grid's execution together → at each
// stop, inspectors read any variable over all the object's grids (with the running mask and
// raster positions), and statistics are computed over the active points.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/aliasing.h"
#include "viewer/grid_stats.h"
#include "viewer/grid_values.h"
#include "viewer/history.h"
#include "viewer/inspector_image.h"

namespace buffy::viewer {

// Messages for the user ("file:line:col: error: message" + source + caret for errors).
using MessageSink = std::function<void(const std::string& message)>;

struct ShaderRef {
  std::string kind;         // "surface", "displacement", "light", "atmosphere", ...
  std::string name;         // shader name as in the RIB
  std::string source_path;  // its .sl file, empty when not found
  std::vector<std::string> files;  // every source file of its compiled code (the .sl, its headers)
};

struct ObjectInfo {
  std::uint32_t id = 0;
  std::string name;  // `Attribute "identifier" "name"`, or a generated one
  std::vector<ShaderRef> shaders;
};

struct SourceLocation {
  std::string file;
  int line = 0;
};

enum class StopReason { NotStarted, Step, Breakpoint, Finished, Error, Fault, Range };
const char* stop_reason_name(StopReason reason);

struct Breakpoint {
  int line = 0;
  std::string condition;  // SL expression; empty = unconditional
  int hit_target = 0;     // stop at the N-th hit only (0 = every hit)
  // The source file (a path or a file name) of another shader of the object (a light, the
  // displacement, the atmosphere); empty: the surface's source being debugged.
  std::string file;
};

// One frame of the inlined call stack, innermost first.
struct FrameInfo {
  std::string function;  // the shader's name for a shader's body
  std::string file;
  int line = 0;
  // Which of the object's shaders the frame runs in: "plastic surface", "dented displacement",
  // "distantlight light 'key'" (a light's frames come first while it runs from illuminance).
  std::string shader;
};

struct CompileError {
  int line = 0;
  int column = 0;
  std::string message;  // the full formatted diagnostic
};

struct VariableInfo {
  std::string name;
  std::string type;   // "float", "color", "point", ...
  bool varying = true;
  std::string scope = "local";  // "param", "global" or "local" (locals and function formals)
  std::string symbol;           // the .slc symbol holding it (empty: the same as name)
};

// One variable's value at one grid point, for "click a point, see every variable".
struct PointValue {
  std::string name;
  std::string type;
  std::vector<float> values;  // 1 or 3
};

// "Run to next NaN": the instruction that produced NaN or Inf, where, and with what.
struct FaultInfo {
  int grid = 0;
  std::string file;
  int line = 0;
  int pc = -1;
  std::string instruction;  // "div $t3 a b"
  std::string variable;     // the written symbol (.slc name: a temporary or a variable)
  bool nan = true;          // NaN, else ±Inf
  std::vector<int> points;  // points of that grid where it appeared
  std::vector<float> raster;  // x, y raster positions of those points and of the same
                              // instruction's points in every other grid stopped there (overlay)
  int zeroed = 0;           // a math built-in's NaN the VM replaced by 0 (points unknown)
  std::vector<PointValue> operands;  // the read operands at the first point
  // A range stop (run_to_range): the variable left its user range [lo, hi]; `points` are
  // where, `operands` holds the variable's value at the first of them.
  bool range = false;
  float lo = 0.0f, hi = 0.0f;
};

// A varying local read where some active points never assigned it.
struct UninitInfo {
  std::string file;
  int line = 0;
  std::string variable;
  int points = 0;  // over every grid
};

struct RenderFrame {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;          // width * height * 4, row 0 at the top
  std::vector<std::uint32_t> ids;   // object id per pixel, 0 = background
  std::uint64_t version = 0;        // bumps whenever a bucket lands
  int buckets_done = 0;
  int buckets_total = 0;
  bool done = false;
};

// What the engine must provide (see engine_scene.cpp for the one that drives dice + slander).
// Kept abstract so the session's bookkeeping can be tested without a renderer.
class SessionEngine {
 public:
  virtual ~SessionEngine() = default;
  virtual bool open(const std::string& path, std::string& error) = 0;
  // Renders on a worker thread; `snapshot` copies what has landed so far into `frame` (it may
  // skip the copy when nothing changed since frame.version and frame already holds pixels).
  virtual void start_render() = 0;
  virtual void snapshot(RenderFrame& frame) = 0;
  virtual void wait_render() = 0;
  virtual std::optional<ObjectInfo> object(std::uint32_t id) = 0;
  // Re-dices one object and prepares its surface shader for debugging (at the first
  // instruction). `source` non-empty means compile this text instead of the shader's file.
  virtual bool begin_debug(std::uint32_t id, const std::string& source,
                           std::vector<CompileError>& errors, std::string& error) = 0;
  virtual std::string shader_name() = 0;
  virtual std::string source_path() = 0;
  virtual std::string source_text() = 0;  // the source being debugged
  virtual int grid_count() = 0;
  enum class Step { Instruction, Line, Over, Out, Continue, RunToLine, Fault };
  // Moves all grids; stops at breakpoints (given) for Continue / RunToLine / line steps.
  virtual StopReason step(Step kind, int target_line, const std::vector<Breakpoint>& breakpoints,
                          std::string& error) = 0;
  virtual SourceLocation location() = 0;
  virtual std::vector<std::string> call_stack() = 0;
  virtual std::vector<FrameInfo> frames() {
    std::vector<FrameInfo> out;
    const SourceLocation at = location();
    for (const std::string& f : call_stack()) out.push_back({f.substr(0, f.find(' ')), at.file, at.line, {}});
    return out;
  }
  virtual std::vector<VariableInfo> variables() = 0;
  // Values of a variable over every grid, with mask and raster positions.
  virtual bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error) = 0;
  // The same for frame `frame` of the call stack (0 = innermost): names as that frame sees them.
  virtual std::vector<VariableInfo> variables_in_frame(int frame) {
    return frame == 0 ? variables() : std::vector<VariableInfo>{};
  }
  virtual bool read_in_frame(const std::string& name, std::vector<GridValues>& grids, std::string& error,
                             int frame) {
    if (frame == 0) return read(name, grids, error);
    error = "this engine has no outer frames";
    return false;
  }
  // After a Step::Fault stop: the fault (none when the shader ran to its end without one).
  virtual std::optional<FaultInfo> fault() { return std::nullopt; }
  // Reads of unassigned varying locals so far (since begin_debug / reset).
  virtual std::vector<UninitInfo> uninitialised_reads() { return {}; }
  // A watch: any SL expression over every grid at the current stop.
  virtual bool evaluate(const std::string& expression, std::vector<GridValues>& grids, std::string& error) {
    (void)expression;
    grids.clear();
    error = "this engine cannot evaluate expressions";
    return false;
  }
  // PixelSamples of the scene (the aliasing analysis' sampling rate).
  virtual PixelSampling pixel_sampling() { return {}; }
  // Runs every grid to just after the first instruction that writes `var` (a variable, name[i]
  // or name.x) outside [lo, hi] at an active point (or a breakpoint, or the end); the stop is
  // Range and fault() says where (FaultInfo::range).
  virtual StopReason run_to_range(const std::string& var, float lo, float hi, const std::vector<Breakpoint>& breakpoints,
                                  std::string& error) {
    (void)var, (void)lo, (void)hi, (void)breakpoints;
    error = "this engine cannot run to a range";
    return StopReason::Error;
  }
};

struct Inspector {
  std::string var;            // a variable, or (watch) any SL expression
  bool watch = false;
  bool fixed_range = false;
  DisplayRange range;         // used when fixed_range
  // Refreshed at every stop:
  std::vector<GridValues> grids;
  GridStats stats;
  std::string error;          // why the variable cannot be read here (empty = fine)
  DisplayRange shown() const;  // the range actually used to draw
  // A user range check (range_check.h): active points with a value outside [lo, hi] are
  // counted in stats.out_of_range at every stop.
  bool range_check = false;
  DisplayRange check;
};

// A film strip: one variable's grids at each hit of one line (from a fresh run).
struct FilmFrame {
  int hit = 0;  // 1, 2, ...
  std::vector<GridValues> grids;
  GridStats stats;
};
struct Filmstrip {
  std::string var;
  int line = 0;
  std::vector<FilmFrame> frames;
  DisplayRange range;  // over every frame (so the frames compare)
};

class DebugSession {
 public:
  DebugSession(std::unique_ptr<SessionEngine> engine, MessageSink sink);
  ~DebugSession();

  bool open(const std::string& path);
  const std::string& document() const { return document_; }
  void start_render();
  void wait_render();
  // Copies the framebuffer when it changed since `frame.version`; true when it did.
  bool update_frame(RenderFrame& frame);

  // Selects the object that won pixel (x, y) and starts debugging its surface shader.
  bool pick(int x, int y);
  bool select_object(std::uint32_t id);
  const std::optional<ObjectInfo>& selected() const { return selected_; }
  const std::string& shader_name() const { return shader_name_; }
  const std::string& source_path() const { return source_path_; }
  const std::string& source_text() const { return source_text_; }

  // Replaces the source, recompiles in-process; on success re-runs to the line execution stood at.
  bool recompile(const std::string& text);
  const std::vector<CompileError>& compile_errors() const { return compile_errors_; }

  // Execution. Each returns false (and reports) when the step fails.
  bool reset();
  bool run();  // reset, then continue
  bool continue_();
  bool step_instruction();
  bool step_line();  // into
  bool step_over();
  bool step_out();
  bool run_to_line(int line);
  // Runs to the next instruction that produces NaN or Inf at an active point (or a breakpoint,
  // or the end); the stop reason is Fault and fault() says where, which points and operands.
  bool run_to_fault();
  const std::optional<FaultInfo>& fault() const { return fault_; }
  const std::vector<UninitInfo>& uninitialised_reads() const { return uninit_; }
  bool debugging() const { return debugging_; }
  StopReason stop_reason() const { return stop_; }
  const SourceLocation& location() const { return location_; }
  const std::vector<std::string>& call_stack() const { return stack_; }
  // Per call_stack() entry, the shader it runs in (FrameInfo::shader).
  const std::vector<std::string>& stack_shaders() const { return stack_shaders_; }
  // Where execution stands, outermost shader first: "plastic surface > distantlight light
  // 'key' (line 12)"; empty when not debugging.
  std::string where() const;
  std::vector<VariableInfo> variables();
  std::vector<VariableInfo> variables_in_frame(int frame);

  // `file` empty: the surface's source; else another shader's file (see Breakpoint::file).
  void set_breakpoint(int line, const std::string& condition = {}, int hit_target = 0, const std::string& file = {});
  void clear_breakpoints() { breakpoints_.clear(); }
  void clear_breakpoints_in(const std::string& file);  // only those of one file ("" = the surface's)
  // The call stack as frames (innermost first), for the debug adapter.
  std::vector<FrameInfo> frames();
  // Selects the object named `name` among those visible in the render.
  bool select_named(const std::string& name);
  void clear_breakpoint(int line, const std::string& file = {});
  void toggle_breakpoint(int line, const std::string& file = {});
  // The source to show where execution stands: "" while in the surface being debugged (its
  // source_text()), else the file of the light, displacement or atmosphere shader it stands in
  // (shown_text() reads it once).
  std::string shown_file() const;
  const std::string& shown_text();
  const std::vector<Breakpoint>& breakpoints() const { return breakpoints_; }

  // Inspectors refresh at every stop.
  Inspector& add_inspector(const std::string& var);
  void remove_inspector(std::size_t index);
  std::vector<Inspector>& inspectors() { return inspectors_; }
  Inspector* find_inspector(const std::string& var);
  // Watches: any SL expression (compiled by giles in the scope of the stop), re-evaluated at
  // every stop and shown like inspectors; kept in inspectors() with `watch` set.
  Inspector& add_watch(const std::string& expression);
  void refresh_inspectors();
  // Any variable (or expression) over every grid of the object, at the current stop.
  bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error);
  bool read_in_frame(const std::string& name, std::vector<GridValues>& grids, std::string& error, int frame);
  // An SL expression over every grid of the object, at the current stop.
  bool evaluate(const std::string& expression, std::vector<GridValues>& grids, std::string& error);
  // Every variable's value at one point of one grid.
  std::vector<PointValue> values_at(int grid, int point);
  int grid_count() const { return grid_count_; }

  // Time travel (history.h): every stop is recorded with its inspectors' and watches' grids.
  // back/forward view older/newer stops (the inspectors follow); while viewing the past, the
  // step commands replay recorded stops forward and continue returns to the newest stop.
  bool history_back();
  bool history_forward();
  bool history_seek(std::size_t index);
  const History& history() const { return history_; }
  void set_history_limit(std::size_t bytes) { history_.set_limit(bytes); }
  bool viewing_past() const { return !history_.live(); }

  // `var` (a variable or an expression) at each hit of `line`, from a fresh run of the shader
  // (at most `max_frames`); afterwards the session is reset and runs back to the line it stood
  // at. The result is kept (filmstrip()) for the viewer.
  bool make_filmstrip(const std::string& var, int line, int max_frames = 64);
  const std::optional<Filmstrip>& filmstrip() const { return filmstrip_; }
  void clear_filmstrip() { filmstrip_.reset(); }

  // Aliasing analysis (aliasing.h, aliasing_session.cpp) of one variable or expression over the
  // object's grids, recomputed at every live stop; `spectrum_grid` -1 = every grid's spectrum.
  bool analyse_aliasing(const std::string& var, int spectrum_grid = -1);
  void clear_aliasing();
  const std::optional<AliasReport>& aliasing() const { return alias_; }
  const std::string& aliasing_var() const { return alias_var_; }
  const std::string& aliasing_error() const { return alias_error_; }
  void refresh_aliasing();

  // User range checks (range_check.cpp): count an inspector's points outside [lo, hi] at every
  // stop (adds the inspector when needed); run to the next instruction that writes the
  // variable outside its range (the stop is Range, fault() says where).
  bool set_range_check(const std::string& var, float lo, float hi);
  bool clear_range_check(const std::string& var);
  bool run_to_range(const std::string& var);

  // The session as JSON (object, shader, file, line, status, stack, breakpoints, inspectors).
  std::string state_json() const;
  bool write_state(const std::string& path);

  void report(const std::string& message) const;
  // Replaces where messages go (the GUI tees them into its log); returns the previous sink.
  MessageSink set_sink(MessageSink sink);

 private:
  // An object is selected and its shader is ready to run (else reported).
  bool ready_to_run() const;
  bool move(SessionEngine::Step kind, int target_line);
  void record_stop();
  void update_stack_shaders();
  void show_recorded();   // inspectors, location and stack from the viewed stop
  std::vector<RecordedVariable> recorded_variables() const;
  bool begin_debug(const std::string& source);

  std::unique_ptr<SessionEngine> engine_;
  MessageSink sink_;
  std::string document_;
  std::optional<ObjectInfo> selected_;
  std::string shader_name_, source_path_, source_text_;
  std::vector<CompileError> compile_errors_;
  bool debugging_ = false;
  StopReason stop_ = StopReason::NotStarted;
  SourceLocation location_;
  std::vector<std::string> stack_;
  std::vector<std::string> stack_shaders_;
  std::vector<Breakpoint> breakpoints_;
  std::string shown_path_, shown_text_;
  std::vector<Inspector> inspectors_;
  int grid_count_ = 0;
  int resume_line_ = 0;  // where a recompile re-runs to
  std::optional<FaultInfo> fault_;
  std::vector<UninitInfo> uninit_;
  History history_;
  int stop_number_ = 0;
  std::optional<Filmstrip> filmstrip_;
  bool rendered_ = false;
  std::string alias_var_, alias_error_;
  int alias_grid_ = -1;
  std::optional<AliasReport> alias_;
};

}  // namespace buffy::viewer
