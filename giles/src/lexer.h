// Lexer: turns one file's text into Tokens (C-like: identifiers, pp-numbers, strings, punctuators;
// /* */ and // comments; backslash-newline splices). It knows nothing of directives or macros;
// the preprocessor pulls tokens from it.
#pragma once

#include <string_view>

#include "diag_engine.h"
#include "token.h"

namespace giles {

class Lexer {
 public:
  Lexer(std::string_view text, uint32_t file, DiagEngine& diags)
      : text_(text), file_(file), diags_(diags) {}
  Token next();
  // Rest of the current line, raw (for #error text); consumes up to (not including) the newline.
  std::string rest_of_line();

 private:
  char peek(size_t k = 0) const { return pos_ + k < text_.size() ? text_[pos_ + k] : '\0'; }
  void advance();
  void skip_to(size_t end);  // advances to `end`, keeping line and column
  void skip_space(bool& bol, bool& space);

  std::string_view text_;
  uint32_t file_;
  DiagEngine& diags_;
  size_t pos_ = 0;
  uint32_t line_ = 1, col_ = 1;
  bool at_bol_ = true;
};

// Lexes `text` as exactly one token (for ## pasting); false if it is not a single token.
bool lex_single(std::string_view text, Token& out);

}  // namespace giles
