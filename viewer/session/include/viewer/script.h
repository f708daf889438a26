// The viewer's script language (`buffy view SCENE --script FILE`): one command per line, `#`
// starts a comment. Parsing is separate from running so errors are reported, with their line,
// before the window opens. The GUI runs the commands one per frame through the debug session.
//
//   render                    render the scene until done
//   pick X Y                  select the object that won raster pixel (X, Y)
//   break LINE [if EXPR]      set a breakpoint (conditional: stops where EXPR holds at any point)
//   delete LINE               clear a breakpoint
//   run                       restart the selected object's shaders and run to a breakpoint
//   continue                  run to the next breakpoint (or the end)
//   step | next | finish      step one line into / over / out of user functions
//   stepi                     step one instruction
//   until LINE                run to a line
//   reset                     back to the first instruction
//   inspect VAR [LO HI]       add an inspector (fixed range when LO HI are given)
//   inspect VAR --at LINE     a film strip: VAR at each hit of LINE side by side (a fresh run)
//   filmstrip VAR LINE PATH   the same, written as one PNG (the current grid)
//   back | forward            time travel: view the previous / next recorded stop
//   watch EXPR                add a watch: any SL expression (the rest of the line), shown like
//                             an inspector and re-evaluated at every stop
//   nan                       run to the next instruction that produces NaN or Inf
//   alias EXPR                aliasing analysis of a variable or expression (aliasing.h); the
//                             viewer shows its spectrum and the aliasing overlay
//   spectrum PATH             the analysis' power spectrum as a PNG
//   range VAR LO HI           count VAR's points outside [LO, HI] at every stop
//   range VAR                 run to the next instruction that writes VAR outside its range
//   overlay VAR               splat an inspected variable (or a watch's expression) into the image
//   edit PATH                 replace the shader source with PATH's text (relative to the current
//                             folder, else to the script's), recompile, re-run to the
//                             line (compile errors are shown and kept in the state, not fatal)
//   screenshot PATH           PNG of the whole window
//   save VAR PATH             save an inspector's flat image
//   state PATH                write the session state as JSON
//   quit
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace buffy::viewer {

enum class ScriptOp {
  Render, Pick, Break, Delete, Run, Continue, Step, Next, Finish, Stepi, Until, Reset,
  Inspect, Overlay, Edit, Screenshot, Save, State, Quit, Watch, Nan, Back, Forward, Filmstrip,
  Alias, Spectrum, Range,
};

struct ScriptCommand {
  ScriptOp op = ScriptOp::Quit;
  int line = 0;             // line in the script file
  std::string text;         // the command as written (for messages)
  int x = 0, y = 0;         // pick
  int target_line = 0;      // break, delete, until, filmstrip, inspect --at
  std::string name;         // inspect, overlay, save: variable; break: condition
  std::string path;         // edit, screenshot, save, state; break: FILE of FILE:LINE
  bool fixed_range = false; // inspect LO HI, range LO HI
  float lo = 0.0f, hi = 1.0f;
};

// Parses a whole script. On the first bad line returns nothing and sets `error` to
// "FILE:LINE:COL: error: message" followed by the line and a caret.
std::optional<std::vector<ScriptCommand>> parse_script(std::string_view text,
                                                       const std::string& filename,
                                                       std::string& error);

const char* script_op_name(ScriptOp op);

}  // namespace buffy::viewer
