// Lexer implementation (see lexer.h).
#include "lexer.h"

#include <algorithm>
#include <cctype>

namespace giles {

std::string spell(const Token& t) {
  if (t.kind != TokKind::String) return t.text;
  std::string s = "\"";
  for (char c : t.text) {
    switch (c) {
      case '"': s += "\\\""; break;
      case '\\': s += "\\\\"; break;
      case '\n': s += "\\n"; break;
      case '\t': s += "\\t"; break;
      default: s += c;
    }
  }
  return s + "\"";
}

void Lexer::advance() {
  if (pos_ >= text_.size()) return;
  if (text_[pos_] == '\n') {
    ++line_;
    col_ = 1;
  } else {
    ++col_;
  }
  ++pos_;
}

void Lexer::skip_to(size_t end) {
  // Whole runs at a time (comments, identifiers): one search, not a test per character.
  std::string_view run = text_.substr(pos_, end - pos_);
  size_t last_nl = run.rfind('\n');
  if (last_nl == std::string_view::npos) {
    col_ += static_cast<uint32_t>(run.size());
  } else {
    line_ += static_cast<uint32_t>(std::count(run.begin(), run.end(), '\n'));
    col_ = static_cast<uint32_t>(run.size() - last_nl);
  }
  pos_ = end;
}

void Lexer::skip_space(bool& bol, bool& space) {
  for (;;) {
    char c = peek();
    if (c == '\n') {
      at_bol_ = true;
      space = true;
      advance();
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      space = true;
      advance();
    } else if (c == '\\' && (peek(1) == '\n' || (peek(1) == '\r' && peek(2) == '\n'))) {
      advance();
      if (peek() == '\r') advance();
      advance();  // a spliced line continues the current logical line
      space = true;
    } else if (c == '/' && peek(1) == '/') {
      size_t end = text_.find('\n', pos_);  // the newline itself is read next
      skip_to(end == std::string_view::npos ? text_.size() : end);
      space = true;
    } else if (c == '/' && peek(1) == '*') {
      SourceLoc start{file_, line_, col_};
      size_t end = text_.find("*/", pos_ + 2);
      if (end == std::string_view::npos) {
        skip_to(text_.size());
        diags_.error(start, "unterminated /* comment");
      } else {
        skip_to(end + 2);
      }
      space = true;
    } else {
      break;
    }
  }
  bol = at_bol_;
}

static bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
static bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

static const char* const kPuncts[] = {"##", "&&", "||", "==", "!=", "<=", ">=", "+=", "-=", "*=",
                                      "/=", "++", "--", "<<", ">>", "(",  ")",  "{",  "}",  "[",
                                      "]",  ";",  ",",  ".",  "+",  "-",  "*",  "/",  "^",  "=",
                                      "<",  ">",  "!",  "?",  ":",  "#",  "%",  "&",  "|",  "~"};

Token Lexer::next() {
  Token t;
  skip_space(t.bol, t.space);
  at_bol_ = false;
  t.loc = {file_, line_, col_};
  if (pos_ >= text_.size()) {
    t.kind = TokKind::Eof;
    t.bol = true;
    return t;
  }
  char c = peek();
  if (ident_start(c)) {
    t.kind = TokKind::Ident;
    size_t end = pos_ + 1;
    while (end < text_.size() && ident_char(text_[end])) ++end;
    t.text.assign(text_.substr(pos_, end - pos_));
    skip_to(end);
    return t;
  }
  if (std::isdigit(static_cast<unsigned char>(c)) ||
      (c == '.' && std::isdigit(static_cast<unsigned char>(peek(1))))) {
    t.kind = TokKind::Number;  // a C pp-number: digits, letters, '.', exponent signs
    size_t end = pos_;
    for (; end < text_.size(); ++end) {
      char d = text_[end];
      bool sign = (d == '+' || d == '-') && end > pos_ &&
                  (text_[end - 1] == 'e' || text_[end - 1] == 'E');
      if (!sign && !ident_char(d) && d != '.') break;
    }
    t.text.assign(text_.substr(pos_, end - pos_));
    skip_to(end);
    return t;
  }
  if (c == '"') {
    t.kind = TokKind::String;
    advance();
    for (;;) {
      char d = peek();
      if (pos_ >= text_.size() || d == '\n') {
        diags_.error(t.loc, "unterminated string constant");
        break;
      }
      advance();
      if (d == '"') break;
      if (d == '\\') {
        char e = peek();
        if (pos_ >= text_.size()) continue;
        advance();
        switch (e) {
          case 'n': t.text += '\n'; break;
          case 't': t.text += '\t'; break;
          case 'r': t.text += '\r'; break;
          case '\\': t.text += '\\'; break;
          case '"': t.text += '"'; break;
          case '\n': break;  // line splice inside a string
          default: t.text += '\\'; t.text += e;
        }
      } else {
        t.text += d;
      }
    }
    return t;
  }
  for (const char* p : kPuncts) {
    if (p[0] != c) continue;  // most candidates differ in the first character: no compare
    std::string_view ps(p);
    if (text_.substr(pos_, ps.size()) == ps) {
      t.kind = TokKind::Punct;
      t.text = std::string(ps);
      for (size_t i = 0; i < ps.size(); ++i) advance();
      return t;
    }
  }
  t.kind = TokKind::Other;
  t.text = std::string(1, c);
  advance();
  return t;
}

std::string Lexer::rest_of_line() {
  std::string s;
  while (pos_ < text_.size() && peek() != '\n') {
    if (peek() == '\\' && peek(1) == '\n') {
      advance();
      advance();
      continue;
    }
    s += peek();
    advance();
  }
  size_t b = s.find_first_not_of(" \t");
  size_t e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

bool lex_single(std::string_view text, Token& out) {
  SourceManager sm;
  Options o;
  DiagEngine d(sm, o);
  Lexer lx(text, 0, d);
  Token a = lx.next();
  Token b = lx.next();
  if (a.kind == TokKind::Eof || b.kind != TokKind::Eof || a.space || d.error_count() > 0 ||
      a.kind == TokKind::String)
    return false;
  out.kind = a.kind;
  out.text = a.text;
  return true;
}

}  // namespace giles
