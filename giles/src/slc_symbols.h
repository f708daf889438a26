// giles' view of a loaded .slc (slander::Program, read by slander's loader: the one .slc reader):
// a symbol's values spelled as the .slc spells them, and its type in giles' terms.
#pragma once

#include <string>

#include "ast.h"
#include "slander/program.h"

namespace giles {

// The shortest text that reads back as the same float (what giles writes for it, e.g. "0.5").
std::string slc_number(float v);
// The symbol's initial values as .slc tokens, space-separated: its strings quoted
// (slander::slc_quote), then its floats (slc_number). Empty when it has none.
std::string slc_values(const slander::Symbol& s);
// The symbol's type as giles' Type (array -1 when not an array).
Type giles_type(const slander::TypeSpec& t);

}  // namespace giles
