// The RIB tokenizer: one pass over a memory buffer holding ASCII and binary RIB (App. C.2)
// mixed freely. Every token carries its line, column and byte offset. Binary string and
// request definitions live in a BinaryTables object owned by the parser, so inline archives and
// later files of the same stream can use them.
//
//   bytes -> Lexer::next() -> Token {Request | Int | Float | String | '[' | ']' |
//                                    FloatArray (binary 0310) | End | Error}
//
// `##` structure comments are not tokens: they are queued in `structure_comments` for the
// parser to hand to its target before the next request. Plain `#` comments are dropped.
// Bad bytes become Error tokens (always advancing), so no input can stall the parser.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "ribparse/diagnostics.h"

namespace ribparse::detail {

enum class TokKind : uint8_t { End, Request, Int, Float, String, ArrayBegin, ArrayEnd, FloatArray, Error };

struct Token {
  TokKind kind = TokKind::End;
  int line = 0;
  int col = 0;
  size_t offset = 0;        // byte offset of the token in the buffer
  std::string_view name;    // Request: its name (valid while the buffer / tables live)
  std::string str;          // String: the decoded text
  int64_t ival = 0;         // Int
  double fval = 0;          // Float (already checked to be a finite float)
  const unsigned char* raw = nullptr;  // FloatArray: count big-endian IEEE floats
  size_t count = 0;
  std::string message;      // Error: what is wrong
  ErrorCode code = ErrorCode::Syntax;
};

struct BinaryTables {
  std::string requests[256];               // 0314 definitions, by code
  std::unordered_map<uint32_t, std::string> strings;  // 0315 definitions, by token id
};

struct StructureComment {
  int line = 0;
  int col = 0;
  size_t offset = 0;
  std::string text;  // after the "##"
};

class Lexer {
 public:
  Lexer(std::string_view buffer, BinaryTables& tables, size_t max_string_bytes,
        int first_line = 1, int first_col = 1);

  // The next token (the returned reference stays valid until the call after next).
  Token& next();
  // The token next() would return, without consuming it.
  Token& peek();
  // Fast paths for the bodies of numeric arrays: append consecutive plain ASCII numbers (ints
  // widened for floats; for ints only integers in int range) until anything else, which is
  // left for next(). Stops at `limit` values. Does nothing while a token is peeked.
  void scan_floats(std::vector<float>& out, size_t limit);
  void scan_ints(std::vector<int>& out, size_t limit);
  // Byte offset where the next unconsumed token starts (after peek: that token's offset).
  size_t position() const;

  std::string_view buffer() const { return buf_; }
  // The text of the line containing byte `offset` (for diagnostics).
  std::string_view line_text(size_t offset) const;

  std::vector<StructureComment> structure_comments;

 private:
  void skip_blanks();
  void lex(Token& t);
  void lex_number(Token& t);
  void lex_string(Token& t);
  bool lex_binary(Token& t, unsigned char c);  // false: a definition, no token
  bool read_encoded_string(Token& t, std::string* out);  // for 0314/0315 definitions
  void error(Token& t, std::string message, ErrorCode code = ErrorCode::Syntax);
  bool need(Token& t, size_t n);  // n more bytes available, else Error token
  uint64_t read_be(size_t n);

  std::string_view buf_;
  const unsigned char* p_;
  const unsigned char* end_;
  BinaryTables& tables_;
  size_t max_string_bytes_;
  int line_;
  const unsigned char* line_start_;
  int col_base_;  // columns added on the first line (inline archives start mid-line)
  Token slots_[2];
  int cur_ = 0;
  bool has_peek_ = false;
};

// Parses an ASCII number [+-]digits[.digits][e[+-]digits] (no surrounding text). Returns
// false when malformed; *overflow when the magnitude exceeds float range.
bool parse_float(std::string_view text, double* value, bool* overflow);

}  // namespace ribparse::detail
