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

#include "viewer/grid_stats.h"
#include "viewer/grid_values.h"
#include "viewer/inspector_image.h"

namespace buffy::viewer {

// Messages for the user ("file:line:col: error: message" + source + caret for errors).
using MessageSink = std::function<void(const std::string& message)>;

struct ShaderRef {
  std::string kind;         // "surface", "displacement", "light", "atmosphere", ...
  std::string name;         // shader name as in the RIB
  std::string source_path;  // its .sl file, empty when not found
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

enum class StopReason { NotStarted, Step, Breakpoint, Finished, Error };
const char* stop_reason_name(StopReason reason);

struct Breakpoint {
  int line = 0;
  std::string condition;  // SL expression; empty = unconditional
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
};

// One variable's value at one grid point, for "click a point, see every variable".
struct PointValue {
  std::string name;
  std::string type;
  std::vector<float> values;  // 1 or 3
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
  enum class Step { Instruction, Line, Over, Out, Continue, RunToLine };
  // Moves all grids; stops at breakpoints (given) for Continue / RunToLine / line steps.
  virtual StopReason step(Step kind, int target_line, const std::vector<Breakpoint>& breakpoints,
                          std::string& error) = 0;
  virtual SourceLocation location() = 0;
  virtual std::vector<std::string> call_stack() = 0;
  virtual std::vector<VariableInfo> variables() = 0;
  // Values of a variable (or SL expression) over every grid, with mask and raster positions.
  virtual bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error) = 0;
};

struct Inspector {
  std::string var;
  bool fixed_range = false;
  DisplayRange range;         // used when fixed_range
  // Refreshed at every stop:
  std::vector<GridValues> grids;
  GridStats stats;
  std::string error;          // why the variable cannot be read here (empty = fine)
  DisplayRange shown() const;  // the range actually used to draw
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
  bool debugging() const { return debugging_; }
  StopReason stop_reason() const { return stop_; }
  const SourceLocation& location() const { return location_; }
  const std::vector<std::string>& call_stack() const { return stack_; }
  std::vector<VariableInfo> variables();

  void set_breakpoint(int line, const std::string& condition = {});
  void clear_breakpoint(int line);
  void toggle_breakpoint(int line);
  const std::vector<Breakpoint>& breakpoints() const { return breakpoints_; }

  // Inspectors refresh at every stop.
  Inspector& add_inspector(const std::string& var);
  void remove_inspector(std::size_t index);
  std::vector<Inspector>& inspectors() { return inspectors_; }
  Inspector* find_inspector(const std::string& var);
  void refresh_inspectors();
  // Any variable (or expression) over every grid of the object, at the current stop.
  bool read(const std::string& name, std::vector<GridValues>& grids, std::string& error);
  // Every variable's value at one point of one grid.
  std::vector<PointValue> values_at(int grid, int point);
  int grid_count() const { return grid_count_; }

  // The session as JSON (object, shader, file, line, status, stack, breakpoints, inspectors).
  std::string state_json() const;
  bool write_state(const std::string& path);

  void report(const std::string& message) const;
  // Replaces where messages go (the GUI tees them into its log); returns the previous sink.
  MessageSink set_sink(MessageSink sink);

 private:
  bool move(SessionEngine::Step kind, int target_line);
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
  std::vector<Breakpoint> breakpoints_;
  std::vector<Inspector> inspectors_;
  int grid_count_ = 0;
  int resume_line_ = 0;  // where a recompile re-runs to
  bool rendered_ = false;
};

}  // namespace buffy::viewer
