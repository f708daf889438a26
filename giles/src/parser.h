// Parser: recursive descent over the preprocessed token stream, building the AST (ast.h) of
// RISpec 3.2 App. B's grammar (plus the liberal forms classic shaders use: commas between typed
// formals, `+`-prefixed numbers, bare float conditions). A syntax error reports, skips to the
// next statement and carries on; nesting deeper than a fixed limit is an error, not a crash.
#pragma once

#include <vector>

#include "ast.h"
#include "diag_engine.h"
#include "token.h"

namespace giles {

TranslationUnit parse(std::vector<Token> tokens, DiagEngine& diags);

// Parses a single expression (conditional breakpoints); null after a syntax error.
ExprPtr parse_expression(std::vector<Token> tokens, DiagEngine& diags);

bool is_type_keyword(const std::string& s);
bool parse_type_keyword(const std::string& s, Base& out);

}  // namespace giles
