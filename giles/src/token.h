// Tokens shared by the lexer, the preprocessor and the parser. A token owns its spelling and
// knows where it came from: `loc` is where the user sees it (for a macro expansion: the place of
// the outermost macro invocation), `bol`/`space` are what the preprocessor needs for directives,
// stringizing and the -E output.
#pragma once

#include <string>

#include "source.h"

namespace giles {

enum class TokKind { Eof, Ident, Number, String, Punct, Other };

struct Token {
  TokKind kind = TokKind::Eof;
  std::string text;     // spelling; for String: the decoded value (no quotes)
  SourceLoc loc;
  bool bol = false;     // first token on its (physical) line
  bool space = false;   // preceded by white space
  bool no_expand = false;  // an identifier naming a macro that must not expand (recursion)
  bool is(TokKind k, std::string_view t) const { return kind == k && text == t; }
  bool punct(std::string_view t) const { return kind == TokKind::Punct && text == t; }
};

// The spelling of a token as it would be written in source (strings re-quoted and escaped).
std::string spell(const Token& t);

}  // namespace giles
