// RIB tokenizer (see lexer.h). Hot path: whitespace skipping and numbers inside arrays; numbers
// take a fast exact path for short mantissas and fall back to std::from_chars.
#include "lexer.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace ribparse::detail {

namespace {

enum CharClass : uint8_t { kRegular, kSpace, kNewline, kSpecial, kBinary, kControl };

struct CharTable {
  CharClass c[256];
  constexpr CharTable() : c{} {
    for (int i = 0; i < 256; ++i) {
      if (i >= 0x80) c[i] = kBinary;
      else if (i == '\n') c[i] = kNewline;
      else if (i == ' ' || i == '\t' || i == '\r' || i == '\f' || i == '\v') c[i] = kSpace;
      else if (i == '"' || i == '#' || i == '[' || i == ']') c[i] = kSpecial;
      else if (i < 0x20 || i == 0x7f) c[i] = kControl;
      else c[i] = kRegular;
    }
  }
};
constexpr CharTable kChars;

constexpr float kPow10f[] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f, 1e10f};
constexpr double kPow10d[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                              1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                              1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool is_delimiter(unsigned char c) { return kChars.c[c] != kRegular; }

}  // namespace

bool parse_float(std::string_view text, double* value, bool* overflow) {
  *overflow = false;
  const char* s = text.data();
  const char* e = s + text.size();
  const char* p = s;
  bool neg = false;
  if (p < e && (*p == '+' || *p == '-')) neg = *p++ == '-';
  uint64_t m = 0;
  int digits = 0, frac = 0;
  while (p < e && unsigned(*p - '0') < 10) {
    if (digits < 19) m = m * 10 + unsigned(*p - '0');
    ++digits, ++p;
  }
  if (p < e && *p == '.') {
    ++p;
    while (p < e && unsigned(*p - '0') < 10) {
      if (digits < 19) m = m * 10 + unsigned(*p - '0'), ++frac;
      ++digits, ++p;
    }
  }
  // More than 19 digits do not fit the exact paths: std::from_chars decides.
  bool many = digits > 19;
  if (digits == 0) return false;
  int exp = 0;
  if (p < e && (*p == 'e' || *p == 'E')) {
    ++p;
    bool eneg = false;
    if (p < e && (*p == '+' || *p == '-')) eneg = *p++ == '-';
    if (p >= e || unsigned(*p - '0') >= 10) return false;
    while (p < e && unsigned(*p - '0') < 10) {
      if (exp < 100000) exp = exp * 10 + (*p - '0');
      ++p;
    }
    if (eneg) exp = -exp;
  }
  if (p != e) return false;
  int e10 = exp - frac;
  if (!many) {
    if (m < (1u << 24) && e10 >= -10 && e10 <= 10) {
      float f = float(m);
      f = e10 < 0 ? f / kPow10f[-e10] : f * kPow10f[e10];
      *value = neg ? -f : f;
      return true;
    }
    if (m < (uint64_t(1) << 53) && e10 >= -22 && e10 <= 22) {
      double d = double(m);
      d = e10 < 0 ? d / kPow10d[-e10] : d * kPow10d[e10];
      float f = float(d);
      if (std::isinf(f)) return *overflow = true, true;
      *value = neg ? -double(f) : double(f);
      return true;
    }
  }
  double d = 0;
  const char* start = (s < e && *s == '+') ? s + 1 : s;
  auto [ptr, ec] = std::from_chars(start, e, d);
  if (ec == std::errc::result_out_of_range) {
    // Underflow (tiny values) becomes zero; overflow is an error.
    if (exp < 0) return *value = 0, true;
    return *overflow = true, true;
  }
  if (ec != std::errc() || ptr != e) return false;
  if (std::fabs(d) > double(std::numeric_limits<float>::max())) return *overflow = true, true;
  *value = double(float(d));
  return true;
}

Lexer::Lexer(std::string_view buffer, BinaryTables& tables, size_t max_string_bytes,
             int first_line, int first_col)
    : buf_(buffer),
      p_(reinterpret_cast<const unsigned char*>(buffer.data())),
      end_(p_ + buffer.size()),
      tables_(tables),
      max_string_bytes_(max_string_bytes),
      line_(first_line),
      line_start_(p_),
      col_base_(first_col - 1) {}

Token& Lexer::next() {
  if (has_peek_) {
    has_peek_ = false;
    cur_ ^= 1;
    return slots_[cur_];
  }
  cur_ ^= 1;
  lex(slots_[cur_]);
  return slots_[cur_];
}

Token& Lexer::peek() {
  if (!has_peek_) {
    lex(slots_[cur_ ^ 1]);
    has_peek_ = true;
  }
  return slots_[cur_ ^ 1];
}

size_t Lexer::position() const {
  if (has_peek_) return slots_[cur_ ^ 1].offset;
  return size_t(p_ - reinterpret_cast<const unsigned char*>(buf_.data()));
}

std::string_view Lexer::line_text(size_t offset) const {
  if (offset > buf_.size()) offset = buf_.size();
  size_t b = offset;
  while (b > 0 && buf_[b - 1] != '\n') --b;
  size_t e = offset;
  while (e < buf_.size() && buf_[e] != '\n') ++e;
  if (e > b && buf_[e - 1] == '\r') --e;
  return buf_.substr(b, e - b);
}

void Lexer::error(Token& t, std::string message, ErrorCode code) {
  t.kind = TokKind::Error;
  t.message = std::move(message);
  t.code = code;
}

bool Lexer::need(Token& t, size_t n) {
  if (size_t(end_ - p_) >= n) return true;
  error(t, "truncated binary token (needs " + std::to_string(n) + " more bytes, " +
               std::to_string(end_ - p_) + " left)");
  p_ = end_;
  return false;
}

uint64_t Lexer::read_be(size_t n) {
  uint64_t v = 0;
  for (size_t i = 0; i < n; ++i) v = (v << 8) | *p_++;
  return v;
}

void Lexer::lex(Token& t) {
  for (;;) {
    // Whitespace and comments.
    while (p_ < end_) {
      CharClass cc = kChars.c[*p_];
      if (cc == kSpace) {
        ++p_;
      } else if (cc == kNewline) {
        ++p_;
        ++line_;
        line_start_ = p_;
        col_base_ = 0;
      } else if (*p_ == '#') {
        const unsigned char* start = p_;
        while (p_ < end_ && *p_ != '\n') ++p_;
        if (p_ - start >= 2 && start[1] == '#') {
          StructureComment sc;
          sc.line = line_;
          sc.col = int(start - line_start_) + 1 + col_base_;
          sc.offset = size_t(start - reinterpret_cast<const unsigned char*>(buf_.data()));
          const unsigned char* e = p_;
          while (e > start + 2 && e[-1] == '\r') --e;  // CRLF, and any run of CRs before it
          sc.text.assign(reinterpret_cast<const char*>(start + 2), size_t(e - start - 2));
          structure_comments.push_back(std::move(sc));
        }
      } else {
        break;
      }
    }
    t.line = line_;
    t.col = int(p_ - line_start_) + 1 + col_base_;
    t.offset = size_t(p_ - reinterpret_cast<const unsigned char*>(buf_.data()));
    if (p_ >= end_) {
      t.kind = TokKind::End;
      return;
    }
    unsigned char c = *p_;
    switch (kChars.c[c]) {
      case kSpecial:
        if (c == '[') {
          ++p_;
          t.kind = TokKind::ArrayBegin;
        } else if (c == ']') {
          ++p_;
          t.kind = TokKind::ArrayEnd;
        } else {
          lex_string(t);
        }
        return;
      case kBinary:
        // Definitions (0314, 0315) produce no token: go on with the next one.
        if (!lex_binary(t, c)) continue;
        return;
      case kControl:
        ++p_;
        error(t, c == 0 ? std::string("unexpected NUL byte")
                        : "unexpected control character \\" + std::to_string(c / 64) +
                              std::to_string((c / 8) % 8) + std::to_string(c % 8));
        return;
      default:
        break;
    }
    if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.') {
      lex_number(t);
      return;
    }
    const unsigned char* start = p_;
    while (p_ < end_ && !is_delimiter(*p_)) ++p_;
    t.kind = TokKind::Request;
    t.name = std::string_view(reinterpret_cast<const char*>(start), size_t(p_ - start));
    return;
  }
}

// Skips spaces and newlines (keeping the line bookkeeping) before a number of an array.
void Lexer::skip_blanks() {
  while (p_ < end_) {
    CharClass cc = kChars.c[*p_];
    if (cc == kSpace) {
      ++p_;
    } else if (cc == kNewline) {
      ++p_;
      ++line_;
      line_start_ = p_;
      col_base_ = 0;
    } else {
      break;
    }
  }
}

void Lexer::scan_floats(std::vector<float>& out, size_t limit) {
  if (has_peek_) return;
  while (out.size() < limit) {
    skip_blanks();
    if (p_ >= end_) return;
    unsigned char c = *p_;
    if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.')) return;
    const unsigned char* start = p_;
    const unsigned char* q = p_;
    while (q < end_ && !is_delimiter(*q)) ++q;
    std::string_view text(reinterpret_cast<const char*>(start), size_t(q - start));
    double v;
    bool overflow;
    if (!parse_float(text, &v, &overflow) || overflow) return;  // next() reports it
    out.push_back(float(v));
    p_ = q;
  }
}

void Lexer::scan_ints(std::vector<int>& out, size_t limit) {
  if (has_peek_) return;
  while (out.size() < limit) {
    skip_blanks();
    if (p_ >= end_) return;
    const unsigned char* q = p_;
    bool neg = false;
    if (*q == '-' || *q == '+') neg = *q++ == '-';
    const unsigned char* digits = q;
    int64_t v = 0;
    while (q < end_ && *q >= '0' && *q <= '9' && v <= 2147483648LL) v = v * 10 + (*q++ - '0');
    if (q == digits || (q < end_ && !is_delimiter(*q))) return;
    if (neg) v = -v;
    if (v < -2147483648LL || v > 2147483647LL) return;
    out.push_back(int(v));
    p_ = q;
  }
}

void Lexer::lex_number(Token& t) {
  const unsigned char* start = p_;
  while (p_ < end_ && !is_delimiter(*p_)) ++p_;
  std::string_view text(reinterpret_cast<const char*>(start), size_t(p_ - start));
  // Integer fast path.
  {
    const char* s = text.data();
    const char* e = s + text.size();
    bool neg = false;
    if (s < e && (*s == '-' || *s == '+')) neg = *s++ == '-';
    if (s < e) {
      uint64_t v = 0;
      const char* q = s;
      while (q < e && unsigned(*q - '0') < 10 && v < (uint64_t(1) << 60)) v = v * 10 + unsigned(*q++ - '0');
      if (q == e) {
        t.kind = TokKind::Int;
        t.ival = neg ? -int64_t(v) : int64_t(v);
        return;
      }
    }
  }
  double value = 0;
  bool overflow = false;
  if (!parse_float(text, &value, &overflow)) {
    error(t, "invalid number '" + std::string(text.substr(0, 64)) + "'");
    return;
  }
  if (overflow) {
    error(t, "number '" + std::string(text.substr(0, 64)) + "' is out of range",
          ErrorCode::Range);
    return;
  }
  t.kind = TokKind::Float;
  t.fval = value;
}

void Lexer::lex_string(Token& t) {
  ++p_;  // opening quote
  t.str.clear();
  const unsigned char* run = p_;
  for (;;) {
    // Copy plain runs in bulk.
    while (p_ < end_ && *p_ != '"' && *p_ != '\\' && *p_ != '\n') ++p_;
    t.str.append(reinterpret_cast<const char*>(run), size_t(p_ - run));
    if (t.str.size() > max_string_bytes_) {
      error(t, "string longer than " + std::to_string(max_string_bytes_) + " bytes",
            ErrorCode::Limit);
      while (p_ < end_ && *p_ != '"') {
        if (*p_ == '\n') ++line_, line_start_ = p_ + 1, col_base_ = 0;
        ++p_;
      }
      if (p_ < end_) ++p_;
      return;
    }
    if (p_ >= end_) {
      error(t, "unterminated string");
      return;
    }
    unsigned char c = *p_;
    if (c == '"') {
      ++p_;
      t.kind = TokKind::String;
      return;
    }
    if (c == '\n') {
      // Strings may span lines: the newline is part of the string.
      t.str += '\n';
      ++p_;
      ++line_;
      line_start_ = p_;
      col_base_ = 0;
      run = p_;
      continue;
    }
    // Escape.
    ++p_;
    if (p_ >= end_) {
      error(t, "unterminated string");
      return;
    }
    c = *p_++;
    switch (c) {
      case 'n': t.str += '\n'; break;
      case 'r': t.str += '\r'; break;
      case 't': t.str += '\t'; break;
      case 'b': t.str += '\b'; break;
      case 'f': t.str += '\f'; break;
      case '\\': t.str += '\\'; break;
      case '"': t.str += '"'; break;
      case '\n':  // line continuation
        ++line_;
        line_start_ = p_;
        col_base_ = 0;
        break;
      default:
        if (c >= '0' && c <= '7') {
          int v = c - '0';
          for (int k = 0; k < 2 && p_ < end_ && *p_ >= '0' && *p_ <= '7'; ++k)
            v = v * 8 + (*p_++ - '0');
          t.str += char(v & 0xff);
        } else if (c == 'a' || c == 'v') {
          t.str += c == 'a' ? '\a' : '\v';
        } else if (c == '\'' || c == '?') {
          t.str += char(c);
        } else {
          // Not a C escape: the backslash stays, so Windows paths ("..\shaders") survive.
          t.str += '\\';
          t.str += char(c);
        }
    }
    run = p_;
  }
}

bool Lexer::read_encoded_string(Token& t, std::string* out) {
  // A string following a definition byte: encoded (0220-0243, 0317/0320) or quoted ASCII.
  while (p_ < end_ && (kChars.c[*p_] == kSpace || kChars.c[*p_] == kNewline)) {
    if (*p_ == '\n') ++line_, line_start_ = p_ + 1, col_base_ = 0;
    ++p_;
  }
  if (p_ >= end_) {
    error(t, "protocolbotch: expected a string after a binary definition");
    return false;
  }
  unsigned char c = *p_;
  Token s;
  if (c == '"') {
    lex_string(s);
  } else if ((c >= 0220 && c <= 0243) || c == 0317 || c == 0320) {
    lex_binary(s, c);
  } else {
    error(t, "protocolbotch: expected a string after a binary definition");
    ++p_;
    return false;
  }
  if (s.kind != TokKind::String) {
    error(t, s.kind == TokKind::Error ? s.message : "protocolbotch: malformed string");
    return false;
  }
  *out = std::move(s.str);
  return true;
}

bool Lexer::lex_binary(Token& t, unsigned char c) {
  ++p_;
  if (c <= 0217) {  // integer or fixed point: 0200 + 4d + w, w+1 bytes, d fraction bytes
    size_t w = (c & 3) + 1;
    int d = (c >> 2) & 3;
    if (!need(t, w)) return true;
    uint64_t u = read_be(w);
    int64_t v = int64_t(u);
    if (u & (uint64_t(1) << (8 * w - 1))) v -= int64_t(1) << (8 * w);  // sign extend
    if (d == 0) {
      t.kind = TokKind::Int;
      t.ival = v;
    } else {
      t.kind = TokKind::Float;
      t.fval = double(float(double(v) / double(uint64_t(1) << (8 * d))));
    }
    return true;
  }
  if (c <= 0237) {  // short string
    size_t w = c - 0220;
    if (!need(t, w)) return true;
    t.kind = TokKind::String;
    t.str.assign(reinterpret_cast<const char*>(p_), w);
    p_ += w;
    return true;
  }
  if (c <= 0243) {  // long string
    size_t l = c - 0240 + 1;
    if (!need(t, l)) return true;
    uint64_t len = read_be(l);
    if (len > max_string_bytes_) {
      error(t, "stringtoobig: encoded string of " + std::to_string(len) + " bytes", ErrorCode::Limit);
      p_ = end_;
      return true;
    }
    if (!need(t, size_t(len))) return true;
    t.kind = TokKind::String;
    t.str.assign(reinterpret_cast<const char*>(p_), size_t(len));
    p_ += len;
    return true;
  }
  if (c == 0244 || c == 0245) {  // IEEE float / double
    size_t n = c == 0244 ? 4 : 8;
    if (!need(t, n)) return true;
    uint64_t u = read_be(n);
    double v;
    if (n == 4) {
      uint32_t u32 = uint32_t(u);
      float f;
      std::memcpy(&f, &u32, 4);
      v = f;
    } else {
      std::memcpy(&v, &u, 8);
    }
    if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max())) {
      error(t, std::isnan(v) ? "encoded number is NaN" : "encoded number is out of range",
            ErrorCode::Range);
      return true;
    }
    t.kind = TokKind::Float;
    t.fval = double(float(v));
    return true;
  }
  if (c == 0246) {  // encoded request
    if (!need(t, 1)) return true;
    unsigned code = *p_++;
    if (tables_.requests[code].empty()) {
      error(t, "badripcode: undefined encoded request code " + std::to_string(code));
      return true;
    }
    t.kind = TokKind::Request;
    t.name = tables_.requests[code];
    return true;
  }
  if (c >= 0310 && c <= 0313) {  // float array
    size_t l = c - 0310 + 1;
    if (!need(t, l)) return true;
    uint64_t count = read_be(l);
    if (count > size_t(end_ - p_) / 4) {
      error(t, "truncated encoded float array of " + std::to_string(count) + " values");
      p_ = end_;
      return true;
    }
    t.kind = TokKind::FloatArray;
    t.raw = p_;
    t.count = size_t(count);
    p_ += count * 4;
    return true;
  }
  if (c == 0314) {  // define request
    if (!need(t, 1)) return true;
    unsigned code = *p_++;
    std::string name;
    if (!read_encoded_string(t, &name)) return true;
    if (name.empty() || name.size() > 64) {
      error(t, "protocolbotch: bad request name in definition");
      return true;
    }
    tables_.requests[code] = std::move(name);
    return false;
  }
  if (c == 0315 || c == 0316) {  // define string token
    size_t w = c - 0315 + 1;
    if (!need(t, w)) return true;
    uint32_t id = uint32_t(read_be(w));
    std::string s;
    if (!read_encoded_string(t, &s)) return true;
    if (tables_.strings.size() > (1u << 16) && !tables_.strings.count(id)) {
      error(t, "limitcheck: too many encoded string definitions", ErrorCode::Limit);
      return true;
    }
    tables_.strings[id] = std::move(s);
    return false;
  }
  if (c == 0317 || c == 0320) {  // reference a defined string
    size_t w = c - 0317 + 1;
    if (!need(t, w)) return true;
    uint32_t id = uint32_t(read_be(w));
    auto it = tables_.strings.find(id);
    if (it == tables_.strings.end()) {
      error(t, "badstringtoken: undefined encoded string " + std::to_string(id));
      return true;
    }
    t.kind = TokKind::String;
    t.str = it->second;
    return true;
  }
  error(t, "badtoken: invalid binary token byte \\" + std::to_string(c / 64) +
               std::to_string((c / 8) % 8) + std::to_string(c % 8));
  return true;
}

}  // namespace ribparse::detail
