// Checking and lowering: walks the AST of the shader, resolves names, types and overloads
// (user functions first, then the built-ins of builtins.def), infers uniform/varying storage,
// inlines every user-function call (with fnenter/fnexit markers for the debugger) and emits
// the register-form Program (ir.h). One walk does both checking and code generation because
// inlining specialises each function body to its call site (argument types and storage).
// Storage inference runs the walk to a fixpoint: a local without `uniform`/`varying` starts
// uniform and becomes varying once a varying value (or a varying condition) reaches it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ast.h"
#include "diag_engine.h"
#include "ir.h"

namespace giles {

// Lowers the (single) shader of `tu`. Returns false after any error (diagnostics in `diags`).
// A file of functions only is checked and leaves `out` empty (no shader kind), with a note.
// At most `max_instructions` after inlining (Options::max_instructions).
bool lower_shader(const TranslationUnit& tu, DiagEngine& diags, Program& out, size_t max_instructions);

// A symbol the debugger's condition expression may read (from the shader's .slc symbol table).
struct ExternalSymbol {
  std::string line;  // the symbol's line in the .slc, copied verbatim to the condition's .slc
  std::string name;
  SymKind kind = SymKind::Local;
  Type type;
  bool varying = true;
};

// Source names the debugger binds to other symbols (the variables in scope at a stop).
using NameBindings = std::vector<std::pair<std::string, std::string>>;  // (as written, symbol)

// Lowers a lone boolean expression over `externals` into `out` (shader kind and name given);
// `result` receives the name of the float temp holding the condition. With `as_value`, the
// expression's own value (any type) is the result instead (debugger watches).
bool lower_condition(const Expr& e, const std::string& shader_kind,
                     const std::vector<ExternalSymbol>& externals, DiagEngine& diags,
                     Program& out, std::string& result, bool as_value = false,
                     const NameBindings& names = {});

}  // namespace giles
