// Conditional RIB expressions (see if_expr.h): a recursive-descent evaluator with a depth limit.
#include "if_expr.h"

#include <cctype>
#include <charconv>
#include <cmath>

namespace ribparse::detail {

bool glob_match(std::string_view pat, std::string_view text) {
  // Iterative matcher with single-star backtracking: linear-ish, never exponential.
  size_t p = 0, t = 0, star = std::string_view::npos, mark = 0;
  auto match_one = [&](size_t& pp, char c) -> bool {
    if (pat[pp] == '?') return ++pp, true;
    if (pat[pp] == '[') {
      size_t q = pp + 1;
      bool neg = q < pat.size() && (pat[q] == '!' || pat[q] == '^');
      if (neg) ++q;
      bool ok = false;
      size_t first = q;
      while (q < pat.size() && (pat[q] != ']' || q == first)) {
        if (q + 2 < pat.size() && pat[q + 1] == '-' && pat[q + 2] != ']') {
          ok |= c >= pat[q] && c <= pat[q + 2];
          q += 3;
        } else {
          ok |= c == pat[q];
          ++q;
        }
      }
      if (q >= pat.size()) return pat[pp] == c ? (++pp, true) : false;  // no ']': literal '['
      pp = q + 1;
      return ok != neg;
    }
    if (pat[pp] == c) return ++pp, true;
    return false;
  };
  while (t < text.size()) {
    if (p < pat.size() && pat[p] == '*') {
      star = ++p;
      mark = t;
      continue;
    }
    size_t pp = p;
    if (p < pat.size() && match_one(pp, text[t])) {
      p = pp;
      ++t;
      continue;
    }
    if (star == std::string_view::npos) return false;
    p = star;
    t = ++mark;
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}

namespace {

class Evaluator {
 public:
  Evaluator(std::string_view s, const ValueLookup& lookup) : s_(s), lookup_(lookup) {}

  bool run(bool* result, std::string* error) {
    Value v;
    if (!parse_or(v)) return *error = error_, false;
    skip();
    if (i_ != s_.size()) {
      *error = "unexpected '" + std::string(s_.substr(i_, 16)) + "' in condition";
      return false;
    }
    *result = truthy(v);
    return true;
  }

 private:
  static bool truthy(const Value& v) { return v.is_string ? !v.str.empty() : v.num != 0; }
  static Value number(double d) {
    Value v;
    v.num = d;
    return v;
  }

  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(std::string_view op) {
    skip();
    if (s_.substr(i_, op.size()) == op) {
      i_ += op.size();
      return true;
    }
    return false;
  }
  bool fail(std::string msg) {
    if (error_.empty()) error_ = std::move(msg);
    return false;
  }
  bool enter() {
    if (++depth_ > 200) return fail("condition nested too deeply");
    return true;
  }

  bool parse_or(Value& out) {
    if (!enter()) return false;
    if (!parse_and(out)) return false;
    while (eat("||")) {
      Value r;
      if (!parse_and(r)) return false;
      out = number(truthy(out) || truthy(r));
    }
    --depth_;
    return true;
  }
  bool parse_and(Value& out) {
    if (!parse_cmp(out)) return false;
    while (eat("&&")) {
      Value r;
      if (!parse_cmp(r)) return false;
      out = number(truthy(out) && truthy(r));
    }
    return true;
  }
  bool parse_cmp(Value& out) {
    if (!parse_unary(out)) return false;
    static constexpr std::string_view ops[] = {"==", "!=", "<=", ">=", "=~", "<", ">"};
    for (std::string_view op : ops) {
      if (!eat(op)) continue;
      Value r;
      if (!parse_unary(r)) return false;
      out = number(compare(op, out, r));
      return true;
    }
    return true;
  }
  static std::string as_string(const Value& v) {
    if (v.is_string) return v.str;
    char buf[32];
    auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v.num);
    return std::string(buf, ec == std::errc() ? p : buf);
  }
  static bool compare(std::string_view op, const Value& a, const Value& b) {
    if (op == "=~") return glob_match(as_string(b), as_string(a));
    int c;
    if (!a.is_string && !b.is_string) {
      c = a.num < b.num ? -1 : a.num > b.num ? 1 : 0;
    } else {
      std::string x = as_string(a), y = as_string(b);
      c = x < y ? -1 : x > y ? 1 : 0;
    }
    if (op == "==") return c == 0;
    if (op == "!=") return c != 0;
    if (op == "<") return c < 0;
    if (op == "<=") return c <= 0;
    if (op == ">") return c > 0;
    return c >= 0;
  }
  bool parse_unary(Value& out) {
    if (!enter()) return false;
    skip();
    bool ok;
    if (i_ < s_.size() && s_[i_] == '!' && s_.substr(i_, 2) != "!=") {
      ++i_;
      ok = parse_unary(out);
      if (ok) out = number(!truthy(out));
    } else if (i_ < s_.size() && s_[i_] == '-' && !(i_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_ + 1])))) {
      ++i_;
      ok = parse_unary(out);
      if (ok) out = number(-(out.is_string ? 0 : out.num));
    } else {
      ok = parse_primary(out);
    }
    --depth_;
    return ok;
  }
  std::string read_name() {
    size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == ':' || s_[i_] == '.'))
      ++i_;
    return std::string(s_.substr(b, i_ - b));
  }
  bool variable(Value& out) {
    std::string name;
    if (i_ < s_.size() && s_[i_] == '{') {
      size_t close = s_.find('}', i_);
      if (close == std::string_view::npos) return fail("missing '}' in condition");
      name = std::string(s_.substr(i_ + 1, close - i_ - 1));
      i_ = close + 1;
    } else {
      name = read_name();
    }
    if (name.empty()) return fail("missing variable name after '$'");
    const Value* v = lookup_(name);
    out = v ? *v : Value{true, 0, ""};
    return true;
  }
  bool parse_primary(Value& out) {
    skip();
    if (i_ >= s_.size()) return fail("unexpected end of condition");
    char c = s_[i_];
    if (c == '(') {
      ++i_;
      if (!parse_or(out)) return false;
      if (!eat(")")) return fail("missing ')' in condition");
      return true;
    }
    if (c == '\'' || c == '"') {
      size_t close = s_.find(c, i_ + 1);
      if (close == std::string_view::npos) return fail("unterminated string in condition");
      out = Value{true, 0, std::string(s_.substr(i_ + 1, close - i_ - 1))};
      i_ = close + 1;
      return true;
    }
    if (c == '$') {
      ++i_;
      return variable(out);
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') {
      size_t b = i_;
      ++i_;
      while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                                s_[i_] == 'e' || s_[i_] == 'E' ||
                                ((s_[i_] == '-' || s_[i_] == '+') &&
                                 (s_[i_ - 1] == 'e' || s_[i_ - 1] == 'E'))))
        ++i_;
      double d = 0;
      std::string_view text = s_.substr(b, i_ - b);
      if (!text.empty() && text[0] == '+') text.remove_prefix(1);
      auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), d);
      if (ec != std::errc() || p != text.data() + text.size() || !std::isfinite(d))
        return fail("invalid number '" + std::string(s_.substr(b, i_ - b)) + "' in condition");
      out = number(d);
      return true;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::string word = read_name();
      if (word == "true") return out = number(1), true;
      if (word == "false") return out = number(0), true;
      if (word == "defined") {
        if (!eat("(")) return fail("expected '(' after defined");
        skip();
        if (i_ < s_.size() && s_[i_] == '$') ++i_;
        std::string name = read_name();
        if (!eat(")")) return fail("missing ')' after defined(");
        out = number(lookup_(name) != nullptr);
        return true;
      }
      if (word == "concat") {
        if (!eat("(")) return fail("expected '(' after concat");
        std::string acc;
        if (!eat(")")) {
          do {
            Value v;
            if (!parse_or(v)) return false;
            acc += as_string(v);
          } while (eat(","));
          if (!eat(")")) return fail("missing ')' after concat(");
        }
        out = Value{true, 0, acc};
        return true;
      }
      out = Value{true, 0, word};
      return true;
    }
    return fail(std::string("unexpected '") + c + "' in condition");
  }

  std::string_view s_;
  const ValueLookup& lookup_;
  size_t i_ = 0;
  int depth_ = 0;
  std::string error_;
};

}  // namespace

bool evaluate_condition(std::string_view expr, const ValueLookup& lookup, bool* result,
                        std::string* error) {
  Evaluator e(expr, lookup);
  return e.run(result, error);
}

}  // namespace ribparse::detail
