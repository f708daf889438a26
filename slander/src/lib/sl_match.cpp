// match(): a POSIX ERE parser that compiles straight to a Pike-VM program, and the VM that runs
// it. Fragments are built with relative jump offsets, so a fragment can be appended, wrapped or
// duplicated (for {m,n}) by copying; the finished program is made absolute once. The run keeps
// one thread list per subject position, deduplicated by program counter, so its cost is
// O(|program| · |subject|) whatever the pattern.
#include "sl_match.h"

#include <cstring>

namespace slander::lib {

enum class Op : std::uint8_t { Char, Any, Class, Split, Jmp, Bol, Eol, Match };

struct Regex::Inst {
  Op op;
  unsigned char ch;
  int x;  // Split/Jmp: target (relative while building, absolute after); Class: class index
  int y;  // Split: second target
};

namespace {

constexpr size_t kMaxPattern = 4096;
constexpr size_t kMaxProgram = 65536;
constexpr int kMaxRepeat = 255;
constexpr int kMaxDepth = 200;

using Inst = Regex::Inst;
using Frag = std::vector<Inst>;

struct Parser {
  std::string_view p;
  size_t pos = 0;
  int depth = 0;
  std::string error;
  std::vector<std::uint64_t>* classes;

  bool fail(const std::string& m) {
    if (error.empty()) error = m + " at offset " + std::to_string(pos);
    return false;
  }
  bool eof() const { return pos >= p.size(); }
  bool too_big(const Frag& f) {
    if (f.size() <= kMaxProgram) return false;
    fail("pattern compiles to more than " + std::to_string(kMaxProgram) + " instructions");
    return true;
  }

  static Inst inst(Op op, int x = 0, int y = 0, unsigned char ch = 0) { return {op, ch, x, y}; }

  static void append(Frag& a, const Frag& b) { a.insert(a.end(), b.begin(), b.end()); }

  static Frag star(const Frag& e) {
    const int n = static_cast<int>(e.size());
    Frag f;
    f.push_back(inst(Op::Split, 1, n + 2));
    append(f, e);
    f.push_back(inst(Op::Jmp, -(n + 1)));
    return f;
  }
  static Frag plus(const Frag& e) {
    const int n = static_cast<int>(e.size());
    Frag f = e;
    f.push_back(inst(Op::Split, -n, 1));
    return f;
  }
  static Frag quest(const Frag& e) {
    const int n = static_cast<int>(e.size());
    Frag f;
    f.push_back(inst(Op::Split, 1, n + 1));
    append(f, e);
    return f;
  }

  bool parse_alt(Frag& out) {
    if (++depth > kMaxDepth) return fail("pattern nests deeper than " + std::to_string(kMaxDepth));
    Frag a;
    if (!parse_concat(a)) return false;
    while (!eof() && p[pos] == '|') {
      ++pos;
      Frag b;
      if (!parse_concat(b)) return false;
      Frag f;
      f.push_back(inst(Op::Split, 1, static_cast<int>(a.size()) + 2));
      append(f, a);
      f.push_back(inst(Op::Jmp, static_cast<int>(b.size()) + 1));
      append(f, b);
      a = std::move(f);
      if (too_big(a)) return false;
    }
    out = std::move(a);
    --depth;
    return true;
  }

  bool parse_concat(Frag& out) {
    out.clear();
    while (!eof() && p[pos] != '|' && p[pos] != ')') {
      Frag piece;
      if (!parse_repeat(piece)) return false;
      append(out, piece);
      if (too_big(out)) return false;
    }
    return true;
  }

  // {m}, {m,}, {m,n}; returns false (pos unchanged) if the text is not a bound.
  bool parse_bound(int* lo, int* hi) {
    size_t q = pos + 1;
    auto number = [&](int* v) {
      const size_t s = q;
      long n = 0;
      while (q < p.size() && p[q] >= '0' && p[q] <= '9') {
        n = n * 10 + (p[q] - '0');
        if (n > 100000) n = 100000;
        ++q;
      }
      *v = static_cast<int>(n);
      return q > s;
    };
    if (!number(lo)) return false;
    *hi = *lo;
    if (q < p.size() && p[q] == ',') {
      ++q;
      if (!number(hi)) *hi = -1;  // unbounded
    }
    if (q >= p.size() || p[q] != '}') return false;
    pos = q + 1;
    return true;
  }

  bool parse_repeat(Frag& out) {
    Frag e;
    if (!parse_atom(e)) return false;
    while (!eof()) {
      const char c = p[pos];
      if (c == '*') {
        ++pos;
        e = star(e);
      } else if (c == '+') {
        ++pos;
        e = plus(e);
      } else if (c == '?') {
        ++pos;
        e = quest(e);
      } else if (c == '{') {
        int lo = 0, hi = 0;
        const size_t at = pos;
        if (!parse_bound(&lo, &hi)) break;  // a literal '{'
        if (lo > kMaxRepeat || hi > kMaxRepeat) {
          pos = at;
          return fail("repetition count above " + std::to_string(kMaxRepeat));
        }
        if (hi >= 0 && hi < lo) {
          pos = at;
          return fail("repetition {m,n} with n < m");
        }
        Frag f;
        for (int k = 0; k < lo; ++k) {
          append(f, e);
          if (too_big(f)) return false;
        }
        if (hi < 0) {
          append(f, star(e));
        } else {
          // (e(e(e)?)?)? for the optional copies, built from the inside out.
          Frag opt;
          for (int k = lo; k < hi; ++k) {
            Frag g = e;
            append(g, opt);
            opt = quest(g);
            if (too_big(opt)) return false;
          }
          append(f, opt);
        }
        e = std::move(f);
      } else {
        break;
      }
      if (too_big(e)) return false;
    }
    out = std::move(e);
    return true;
  }

  int new_class() {
    classes->insert(classes->end(), 4, 0);
    return static_cast<int>(classes->size() / 4 - 1);
  }

  static bool in_named_class(std::string_view name, int c, bool* known) {
    *known = true;
    const unsigned char u = static_cast<unsigned char>(c);
    auto between = [&](int a, int b) { return c >= a && c <= b; };
    if (name == "alpha") return between('a', 'z') || between('A', 'Z');
    if (name == "digit") return between('0', '9');
    if (name == "alnum") return between('a', 'z') || between('A', 'Z') || between('0', '9');
    if (name == "upper") return between('A', 'Z');
    if (name == "lower") return between('a', 'z');
    if (name == "space") return c == ' ' || between('\t', '\r');
    if (name == "blank") return c == ' ' || c == '\t';
    if (name == "punct") return between(33, 47) || between(58, 64) || between(91, 96) || between(123, 126);
    if (name == "print") return between(32, 126);
    if (name == "graph") return between(33, 126);
    if (name == "cntrl") return u < 32 || u == 127;
    if (name == "xdigit") return between('0', '9') || between('a', 'f') || between('A', 'F');
    *known = false;
    return false;
  }

  bool parse_bracket(Frag& out) {
    ++pos;  // '['
    const int cls = new_class();
    bool negate = false;
    if (!eof() && p[pos] == '^') {
      negate = true;
      ++pos;
    }
    bool first = true;
    std::uint64_t bits[4] = {0, 0, 0, 0};
    auto add = [&](int c) { bits[(c & 255) >> 6] |= std::uint64_t{1} << (c & 63); };
    while (true) {
      if (eof()) return fail("unterminated bracket expression");
      char c = p[pos];
      if (c == ']' && !first) {
        ++pos;
        break;
      }
      first = false;
      int lo;
      if (c == '[' && pos + 1 < p.size() && (p[pos + 1] == ':' || p[pos + 1] == '.' || p[pos + 1] == '=')) {
        const char kind = p[pos + 1];
        const size_t end = p.find(std::string{kind, ']'}, pos + 2);
        if (end == std::string_view::npos) return fail("unterminated [: :], [. .] or [= =]");
        const std::string_view name = p.substr(pos + 2, end - pos - 2);
        pos = end + 2;
        if (kind == ':') {
          bool known = false;
          for (int ch = 0; ch < 256; ++ch)
            if (in_named_class(name, ch, &known)) add(ch);
          in_named_class(name, 'a', &known);
          if (!known) return fail("unknown character class [:" + std::string(name) + ":]");
          continue;
        }
        if (name.size() != 1) return fail("only single-character collating elements are supported");
        lo = static_cast<unsigned char>(name[0]);
      } else {
        lo = static_cast<unsigned char>(c);
        ++pos;
      }
      if (pos + 1 < p.size() && p[pos] == '-' && p[pos + 1] != ']') {
        int hi = static_cast<unsigned char>(p[pos + 1]);
        pos += 2;
        if (hi < lo) return fail("bracket range out of order");
        for (int ch = lo; ch <= hi; ++ch) add(ch);
      } else {
        add(lo);
      }
    }
    for (int w = 0; w < 4; ++w) {
      const std::uint64_t v = negate ? ~bits[w] : bits[w];
      (*classes)[static_cast<size_t>(cls) * 4 + static_cast<size_t>(w)] = v;
    }
    out.push_back(inst(Op::Class, cls));
    return true;
  }

  bool parse_atom(Frag& out) {
    out.clear();
    const char c = p[pos];
    switch (c) {
      case '(': {
        ++pos;
        if (!eof() && p[pos] == ')') {  // "()" matches the empty string
          ++pos;
          return true;
        }
        if (!parse_alt(out)) return false;
        if (eof() || p[pos] != ')') return fail("missing ')'");
        ++pos;
        return true;
      }
      case '[': return parse_bracket(out);
      case '.': ++pos; out.push_back(inst(Op::Any)); return true;
      case '^': ++pos; out.push_back(inst(Op::Bol)); return true;
      case '$': ++pos; out.push_back(inst(Op::Eol)); return true;
      case '\\':
        if (pos + 1 >= p.size()) return fail("trailing backslash");
        out.push_back(inst(Op::Char, 0, 0, static_cast<unsigned char>(p[pos + 1])));
        pos += 2;
        return true;
      default:
        // '*', '+', '?' with nothing to repeat are taken literally, as most regex(3) do.
        ++pos;
        out.push_back(inst(Op::Char, 0, 0, static_cast<unsigned char>(c)));
        return true;
    }
  }
};

}  // namespace

Regex::Regex() = default;
Regex::Regex(const Regex&) = default;
Regex& Regex::operator=(const Regex&) = default;
Regex::Regex(Regex&&) noexcept = default;
Regex& Regex::operator=(Regex&&) noexcept = default;
Regex::~Regex() = default;

std::optional<Regex> Regex::compile(std::string_view pattern, std::string* error) {
  if (pattern.size() > kMaxPattern) {
    if (error) *error = "pattern longer than " + std::to_string(kMaxPattern) + " characters";
    return std::nullopt;
  }
  Regex re;
  Parser parser{pattern, 0, 0, {}, &re.class_bits_};
  Frag code;
  if (!parser.parse_alt(code) || !parser.eof()) {
    if (parser.error.empty()) parser.fail("unmatched ')'");
    if (error) *error = parser.error;
    return std::nullopt;
  }
  code.push_back(Parser::inst(Op::Match));
  for (size_t i = 0; i < code.size(); ++i) {  // relative → absolute targets
    if (code[i].op == Op::Split || code[i].op == Op::Jmp) {
      code[i].x += static_cast<int>(i);
      code[i].y += static_cast<int>(i);
    }
  }
  re.program_ = std::move(code);
  return re;
}

bool Regex::search(std::string_view subject) const {
  const int n = static_cast<int>(program_.size());
  std::vector<int> cur, next, stack;
  cur.reserve(static_cast<size_t>(n));
  next.reserve(static_cast<size_t>(n));
  std::vector<std::uint32_t> mark(static_cast<size_t>(n), 0);
  std::uint32_t generation = 0;
  bool matched = false;

  // Follow epsilon edges from pc at position pos, adding character-consuming states to list.
  auto add = [&](std::vector<int>& list, int start, size_t pos) {
    stack.push_back(start);
    while (!stack.empty()) {
      const int pc = stack.back();
      stack.pop_back();
      if (mark[static_cast<size_t>(pc)] == generation) continue;
      mark[static_cast<size_t>(pc)] = generation;
      const Inst& in = program_[static_cast<size_t>(pc)];
      switch (in.op) {
        case Op::Jmp: stack.push_back(in.x); break;
        case Op::Split:
          stack.push_back(in.y);
          stack.push_back(in.x);
          break;
        case Op::Bol:
          if (pos == 0) stack.push_back(pc + 1);
          break;
        case Op::Eol:
          if (pos == subject.size()) stack.push_back(pc + 1);
          break;
        case Op::Match: matched = true; break;
        default: list.push_back(pc); break;
      }
    }
  };

  ++generation;
  add(cur, 0, 0);
  for (size_t pos = 0;; ++pos) {
    if (matched) return true;
    if (pos >= subject.size()) return false;
    const unsigned char c = static_cast<unsigned char>(subject[pos]);
    ++generation;
    next.clear();
    for (int pc : cur) {
      const Inst& in = program_[static_cast<size_t>(pc)];
      bool ok = false;
      switch (in.op) {
        case Op::Char: ok = in.ch == c; break;
        case Op::Any: ok = true; break;
        case Op::Class:
          ok = (class_bits_[static_cast<size_t>(in.x) * 4 + (c >> 6)] >> (c & 63)) & 1U;
          break;
        default: break;
      }
      if (ok) add(next, pc + 1, pos + 1);
    }
    add(next, 0, pos + 1);  // unanchored search: a new attempt starts at every position
    std::swap(cur, next);
  }
}

float sl_match(std::string_view pattern, std::string_view subject, const FaultSink& fault) {
  std::string error;
  const std::optional<Regex> re = Regex::compile(pattern, &error);
  if (!re) {
    if (fault) fault("match: bad pattern \"" + std::string(pattern) + "\": " + error);
    return 0.0f;
  }
  return re->search(subject) ? 1.0f : 0.0f;
}

}  // namespace slander::lib
