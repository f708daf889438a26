// giles: the RenderMan Shading Language compiler, in-process.
//   source (.sl) -> preprocess -> lex -> parse (AST) -> check + lower (types, overloads,
//   uniform/varying, inlining of user functions) -> .slc text (docs/bytecode.md)
// The same Compiler serves the `giles` executable, the viewer's edit-and-recompile, and the
// debugger's conditional breakpoints (compile_expression). Nothing here prints or exits.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "giles/diagnostic.h"

namespace slander {
class Program;  // a loaded .slc (slander/program.h): giles reads .slc only through slander's loader
}

namespace giles {

struct Options {
  std::vector<std::string> include_paths;                    // -I, searched after the includer's folder
  std::vector<std::pair<std::string, std::string>> defines;  // -D NAME[=VALUE] (VALUE "1" if omitted)
  bool warnings = true;            // report warnings (unused variables, lost varying values, ...)
  bool warnings_as_errors = false;
  int max_errors = 50;             // stop after this many errors
  // Tokens all macro expansions of one compilation may produce (then an error, not a hang).
  size_t max_expanded_tokens = 4'000'000;
  // Instructions the shader may have after inlining its function calls (then "shader too
  // large", an error, not an exhausted machine: inlining a chain of two calls a level doubles).
  size_t max_instructions = 2'000'000;
  DiagnosticSink* sink = nullptr;  // optional: gets each diagnostic as it is found (not owned)
  // After include_paths: the folders of $BUFFY_SHADER_INCLUDE (':'-separated), then the standard
  // headers (noises.h, patterns.h, filterwidth.h, rmannotes.sl, ...; standard_include_dir()).
  bool standard_includes = true;
};

// The folder of the standard shader headers: <exe>/../share/buffy/shaders/include when installed,
// else scenes/shaders/include of the checkout (next to the build folder, or the source folder
// giles was built from). Empty if none exists.
std::string standard_include_dir();

struct Result {
  bool ok = false;                      // no errors; `slc` is valid only when ok
  std::string slc;                      // the .slc text (or the preprocessed text for preprocess())
  std::string shader_name;              // name of the (first) shader defined, empty if none
  bool no_shader = false;               // ok, but the file only defines functions: no .slc
  std::vector<Diagnostic> diagnostics;  // every diagnostic, in the order found
  // All diagnostics in the standard text format, concatenated.
  std::string diagnostics_text() const;
};

// A boolean SL expression compiled in the scope of a compiled shader (conditional breakpoints).
// `slc` is a complete .slc file of one shader with no parameters of its own: its symbol table
// lists, with the SAME names as in the shader's .slc, every shader symbol the expression reads
// (marked so that the VM binds them to the running shader's storage), plus its own temporaries,
// and its code computes `result` (a varying float, 1 where the condition holds). See
// docs/giles.md "Conditional breakpoints".
struct ExpressionResult {
  bool ok = false;
  std::string slc;
  std::string result;  // name of the float symbol holding the condition
  std::vector<Diagnostic> diagnostics;
  std::string diagnostics_text() const;
};

class Compiler {
 public:
  explicit Compiler(Options options = {});

  // Compiles the file at `path` (its folder is searched first for quoted #includes).
  Result compile(const std::string& path) const;
  // Compiles `source` as if read from a file named `name`.
  Result compile_buffer(std::string_view source, std::string_view name) const;
  // Runs only the preprocessor (giles -E); the text goes to Result::slc.
  Result preprocess(const std::string& path) const;
  Result preprocess_buffer(std::string_view source, std::string_view name) const;

  // Compiles `expression` (e.g. "s > 0.5 && Ci[0] < 0.1") against the variables of the loaded
  // shader `shader`: its params, globals and locals, by .slc name or by the name as written (the
  // part before '@' or '.'; the first such symbol in the table wins).
  // `names` binds source names to other symbols of the shader first (the variables the debugger
  // sees in scope at a stop: ("x", "x@half")).
  ExpressionResult compile_expression(const slander::Program& shader, std::string_view expression,
                                      const std::vector<std::pair<std::string, std::string>>& names = {}) const;
  // The same for a debugger watch: `result` is a varying temp holding the expression's value, of
  // its own type (float, a triple, matrix or string; not a whole array).
  ExpressionResult compile_watch(const slander::Program& shader, std::string_view expression,
                                 const std::vector<std::pair<std::string, std::string>>& names = {}) const;
  // The same against the shader's .slc text, loaded first with slander::load_slc_text (its
  // diagnostics, named "<slc>", are the result's when it does not load).
  ExpressionResult compile_expression(std::string_view shader_slc, std::string_view expression,
                                      const std::vector<std::pair<std::string, std::string>>& names = {}) const;
  ExpressionResult compile_watch(std::string_view shader_slc, std::string_view expression,
                                 const std::vector<std::pair<std::string, std::string>>& names = {}) const;

  const Options& options() const { return options_; }

 private:
  ExpressionResult compile_debug_expression(std::string_view shader_slc, std::string_view expression,
                                            const std::vector<std::pair<std::string, std::string>>& names,
                                            bool as_value) const;
  ExpressionResult compile_debug_expression(const slander::Program& shader, std::string_view expression,
                                            const std::vector<std::pair<std::string, std::string>>& names,
                                            bool as_value) const;
  Options options_;
};

// Shader parameter and type summary, like sloinfo: from .slc text or SL source.
struct ParamInfo {
  std::string name;
  std::string type;      // "float", "color", "float[4]", ...
  std::string storage;   // "uniform" or "varying"
  bool output = false;
  std::string default_value;  // e.g. "1", "\"plastic\"", "(1 0 0)"; "<expr>" if computed
};
struct ShaderInfo {
  std::string type;  // surface, light, displacement, volume, imager
  std::string name;
  std::vector<ParamInfo> params;
};
// The summary of a loaded shader.
ShaderInfo shader_info(const slander::Program& shader);
// Loads `slc` with slander::load_slc_text (`name` names it in diagnostics: the file name) and
// summarises it; false after reporting every load error to `sink`.
bool read_shader_info(std::string_view slc, std::string_view name, ShaderInfo& out, DiagnosticSink& sink);
// The same, named "<slc>", appending the diagnostics to `diags`.
bool read_shader_info(std::string_view slc, ShaderInfo& out, std::vector<Diagnostic>& diags);
// The sloinfo-style text for `info`.
std::string format_shader_info(const ShaderInfo& info);

}  // namespace giles
