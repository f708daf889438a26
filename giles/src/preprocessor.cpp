// Preprocessor implementation (see preprocessor.h).
#include "preprocessor.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "buffy/read_file.h"

namespace giles {

namespace {
constexpr size_t kMaxIncludeDepth = 64;
constexpr int kMaxArgDepth = 200;

// A source or include file: only regular files (a folder named like a header is skipped).
bool read_source(const std::string& path, std::string& out) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && buffy::read_file(path, &out);
}

std::string dir_of(const std::string& path) {
  std::filesystem::path p(path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

Token make_number(long long v, SourceLoc loc) {
  Token t;
  t.kind = TokKind::Number;
  t.text = std::to_string(v);
  t.loc = loc;
  return t;
}
}  // namespace

Preprocessor::Preprocessor(SourceManager& sm, DiagEngine& diags, const Options& opts)
    : sm_(sm), diags_(diags), opts_(opts) {
  // Predefined: the renderer's identity, then the user's -D definitions.
  std::string pre = "#define BUFFY 1\n#define __BUFFY__ 1\n";
  for (const auto& [name, value] : opts.defines)
    pre += "#define " + name + " " + (value.empty() ? std::string("1") : value) + "\n";
  uint32_t f = sm_.add("<command line>", pre);
  push_file(f, ".");
  while (next().kind != TokKind::Eof) {
  }
  files_.clear();
  lookahead_.clear();
  conds_.clear();
}

void Preprocessor::push_file(uint32_t file, std::string dir) {
  files_.push_back({file, std::make_unique<Lexer>(sm_.text(file), file, diags_), std::move(dir),
                    conds_.size(), {}});
}

bool Preprocessor::enter_file(const std::string& path) {
  std::string text;
  if (!read_source(path, text)) {
    diags_.file_error(path, "cannot open file");
    return false;
  }
  push_file(sm_.add(path, std::move(text)), dir_of(path));
  return true;
}

void Preprocessor::enter_buffer(std::string text, std::string name) {
  std::string dir = dir_of(name);
  push_file(sm_.add(std::move(name), std::move(text)), std::move(dir));
}

Preprocessor::Raw Preprocessor::next_raw() {
  if (!lookahead_.empty()) {
    Raw r = std::move(lookahead_.back());
    lookahead_.pop_back();
    return r;
  }
  while (!buffers_.empty()) {
    Buffer& b = buffers_.back();
    if (b.pos < b.toks.size()) return {std::move(b.toks[b.pos++]), false};  // read once
    if (b.sentinel) {
      Token eof;
      eof.kind = TokKind::Eof;
      return {eof, false};
    }
    if (!b.macro.empty() && --active_macros_[b.macro] == 0) active_macros_.erase(b.macro);
    buffers_.pop_back();
  }
  while (!files_.empty()) {
    FileInput& f = files_.back();
    if (!f.pending.empty()) {
      Token t = std::move(f.pending.back());
      f.pending.pop_back();
      return {std::move(t), true};
    }
    if (!f.ended) {
      Token t = f.lexer->next();
      if (t.kind != TokKind::Eof) return {std::move(t), true};
      f.ended = true;  // report the end once (it ends a directive line), pop on the next read
      Raw r{std::move(t), true, true};
      return r;
    }
    while (conds_.size() > f.cond_base) {
      diags_.error(conds_.back().loc, "unterminated conditional directive");
      conds_.pop_back();
    }
    files_.pop_back();
  }
  Token eof;
  eof.kind = TokKind::Eof;
  return {eof, true};
}

std::vector<Token> Preprocessor::directive_line() {
  std::vector<Token> line;
  for (;;) {
    Raw r = next_raw();
    if (r.file_end) break;
    if (r.t.kind == TokKind::Eof || r.t.bol || !r.from_file) {
      // A token read ahead from a file goes back to that file, so that an #include pushed by
      // this directive is read before it.
      if (r.from_file && r.t.kind != TokKind::Eof && !files_.empty())
        files_.back().pending.push_back(std::move(r.t));
      else
        push_back(std::move(r));
      break;
    }
    line.push_back(std::move(r.t));
  }
  return line;
}

Token Preprocessor::next() {
  for (;;) {
    if (fatal_) {
      Token eof;
      eof.kind = TokKind::Eof;
      return eof;
    }
    Raw r = next_raw();
    if (r.file_end) continue;
    if (r.from_file && r.t.bol && r.t.punct("#")) {
      directive(r.t);
      continue;
    }
    if (r.t.kind == TokKind::Eof) return std::move(r.t);
    if (!active()) continue;
    Token& t = r.t;
    if (t.kind == TokKind::Ident && !t.no_expand) {
      auto it = macros_.find(t.text);
      if (it != macros_.end()) {
        if (active_macros_.count(t.text)) {
          t.no_expand = true;  // painted: never expands again (stops recursion)
          return std::move(t);
        }
        if (it->second->function_like) {
          Raw n = next_raw();
          while (n.file_end) n = next_raw();
          bool paren = n.t.punct("(");
          push_back(std::move(n));
          if (!paren) return std::move(t);
        }
        // Held, not copied: the definition stays alive even if the map changes meanwhile.
        std::shared_ptr<const Macro> m = it->second;
        if (expand_macro(t, *m)) continue;
        return std::move(t);
      }
    }
    return std::move(t);
  }
}

bool Preprocessor::collect_args(const Token& name, const Macro& m,
                                std::vector<std::vector<Token>>& args) {
  next_raw();  // the '('
  int depth = 0;
  args.emplace_back();
  for (;;) {
    Raw r = next_raw();
    if (r.file_end) continue;
    if (r.t.kind == TokKind::Eof) {
      if (!r.from_file) push_back(r);  // keep a sentinel for its owner
      diags_.error(name.loc, "unterminated invocation of macro '" + name.text + "'");
      return false;
    }
    if (r.t.punct("(")) ++depth;
    if (r.t.punct(")")) {
      if (depth == 0) break;
      --depth;
    }
    if (r.t.punct(",") && depth == 0 &&
        !(m.variadic && args.size() == m.params.size())) {
      args.emplace_back();
      continue;
    }
    args.back().push_back(std::move(r.t));
  }
  if (m.params.empty() && args.size() == 1 && args[0].empty()) args.clear();
  size_t want = m.params.size();
  if (m.variadic && args.size() == want - 1) args.emplace_back();
  if (args.size() != want) {
    diags_.error(name.loc, "macro '" + name.text + "' takes " + std::to_string(want) +
                               " argument(s), " + std::to_string(args.size()) + " given");
    return false;
  }
  return true;
}

std::vector<Token> Preprocessor::expand_tokens(std::vector<Token> toks) {
  std::vector<Token> out;
  if (++arg_depth_ > kMaxArgDepth) {
    if (arg_depth_ == kMaxArgDepth + 1 && !toks.empty())
      diags_.error(toks.front().loc, "macro arguments nested too deeply");
    fatal_ = true;
    --arg_depth_;
    return out;
  }
  out.reserve(toks.size());  // an expansion is usually at least as long as its input
  size_t base = buffers_.size();
  std::vector<Raw> saved;
  saved.swap(lookahead_);
  Buffer b;
  b.toks = std::move(toks);
  b.sentinel = true;
  buffers_.push_back(std::move(b));
  ++force_active_;
  for (;;) {
    Token t = next();
    if (t.kind == TokKind::Eof) break;
    out.push_back(std::move(t));
  }
  --force_active_;
  // Drop anything left above and including our sentinel (after a fatal error).
  while (buffers_.size() > base) {
    Buffer& top = buffers_.back();
    if (!top.macro.empty() && --active_macros_[top.macro] == 0) active_macros_.erase(top.macro);
    buffers_.pop_back();
  }
  lookahead_.clear();
  lookahead_.swap(saved);
  --arg_depth_;
  return out;
}

bool Preprocessor::expand_macro(const Token& name, const Macro& m) {
  std::vector<std::vector<Token>> args;
  if (m.function_like && !collect_args(name, m, args)) return false;
  auto param_index = [&](const Token& t) -> int {
    if (!m.function_like || t.kind != TokKind::Ident) return -1;
    for (size_t i = 0; i < m.params.size(); ++i)
      if (m.params[i] == t.text) return static_cast<int>(i);
    return -1;
  };
  std::vector<std::vector<Token>> expanded(args.size());
  std::vector<bool> have_expanded(args.size(), false);
  Token placemarker;
  placemarker.kind = TokKind::Other;

  std::vector<Token> out;
  const auto& body = m.body;
  out.reserve(body.size());
  for (size_t i = 0; i < body.size(); ++i) {
    const Token& bt = body[i];
    if (m.function_like && bt.punct("#") && i + 1 < body.size() && param_index(body[i + 1]) >= 0) {
      const auto& a = args[static_cast<size_t>(param_index(body[i + 1]))];
      Token s;
      s.kind = TokKind::String;
      for (size_t k = 0; k < a.size(); ++k) {
        if (k > 0 && a[k].space) s.text += ' ';
        s.text += spell(a[k]);
      }
      s.space = bt.space;
      out.push_back(s);
      ++i;
      continue;
    }
    if (bt.punct("##") && i + 1 < body.size() && !out.empty()) {
      const Token& rt = body[i + 1];
      std::vector<Token> rhs;
      int pi = param_index(rt);
      if (pi >= 0) rhs = args[static_cast<size_t>(pi)];
      else rhs.push_back(rt);
      ++i;
      if (rhs.empty()) continue;  // pasting with an empty argument: the lhs stays
      Token& lhs = out.back();
      if (lhs.kind == TokKind::Other && lhs.text.empty()) {
        lhs = rhs[0];
      } else {
        std::string joined = spell(lhs) + spell(rhs[0]);
        Token pasted;
        if (!lex_single(joined, pasted)) {
          diags_.error(name.loc, "pasting \"" + spell(lhs) + "\" and \"" + spell(rhs[0]) +
                                     "\" does not give a valid token");
          pasted = rhs[0];
        }
        pasted.space = lhs.space;
        lhs = pasted;
      }
      for (size_t k = 1; k < rhs.size(); ++k) out.push_back(rhs[k]);
      continue;
    }
    int pi = param_index(bt);
    if (pi >= 0) {
      size_t p = static_cast<size_t>(pi);
      bool next_paste = i + 1 < body.size() && body[i + 1].punct("##");
      if (next_paste) {
        if (args[p].empty()) out.push_back(placemarker);
        for (const auto& a : args[p]) out.push_back(a);
      } else {
        if (!have_expanded[p]) {
          expanded[p] = expand_tokens(args[p]);
          have_expanded[p] = true;
          if (fatal_) return false;
        }
        bool first = true;
        for (Token a : expanded[p]) {
          if (first) a.space = bt.space;
          first = false;
          out.push_back(std::move(a));
        }
      }
      continue;
    }
    out.push_back(bt);
  }
  // Placemarkers dropped in place (no second vector of the whole expansion).
  std::vector<Token> result = std::move(out);
  size_t kept = 0;
  for (auto& t : result) {
    if (t.kind == TokKind::Other && t.text.empty()) continue;
    t.loc = name.loc;
    t.bol = false;
    if (&result[kept] != &t) result[kept] = std::move(t);
    ++kept;
  }
  result.resize(kept);
  if (!result.empty()) result.front().space = name.space;
  expanded_tokens_ += result.size() + 1;
  if (expanded_tokens_ > opts_.max_expanded_tokens) {
    diags_.error(name.loc, "macro expansion of '" + name.text + "' exceeds " +
                               std::to_string(opts_.max_expanded_tokens) + " tokens");
    fatal_ = true;
    return false;
  }
  Buffer b;
  b.toks = std::move(result);
  b.macro = name.text;
  ++active_macros_[name.text];
  buffers_.push_back(std::move(b));
  return true;
}

void Preprocessor::directive(const Token& hash) {
  std::vector<Token> line = directive_line();
  if (line.empty()) return;  // the null directive
  Token kw = line.front();
  line.erase(line.begin());
  const std::string& d = kw.text;
  bool skipping = !active();

  if (d == "if" || d == "ifdef" || d == "ifndef") {
    Cond c{false, false, false, !skipping, kw.loc};
    if (!skipping) {
      bool v = false;
      if (d == "if") {
        v = eval_if(kw, line);
      } else if (line.empty() || line[0].kind != TokKind::Ident) {
        diags_.error(kw.loc, "#" + d + " needs a macro name");
      } else {
        v = macros_.count(line[0].text) > 0;
        if (d == "ifndef") v = !v;
      }
      c.active = v;
      c.taken = v;
    }
    conds_.push_back(c);
    return;
  }
  if (d == "elif" || d == "else" || d == "endif") {
    size_t base = files_.empty() ? 0 : files_.back().cond_base;
    if (conds_.size() <= base) {
      diags_.error(kw.loc, "#" + d + " without #if");
      return;
    }
    Cond& c = conds_.back();
    if (d == "endif") {
      conds_.pop_back();
      return;
    }
    if (c.else_seen) {
      diags_.error(kw.loc, "#" + d + " after #else");
      return;
    }
    if (d == "else") {
      c.else_seen = true;
      c.active = c.parent_active && !c.taken;
      c.taken = c.taken || c.active;
      return;
    }
    if (c.parent_active && !c.taken) {
      c.active = eval_if(kw, line);
      c.taken = c.active;
    } else {
      c.active = false;
    }
    return;
  }
  if (skipping) return;
  if (d == "define") return do_define(kw, line);
  if (d == "undef") {
    if (line.empty() || line[0].kind != TokKind::Ident)
      diags_.error(kw.loc, "#undef needs a macro name");
    else
      macros_.erase(line[0].text);
    return;
  }
  if (d == "include") return do_include(kw, line);
  if (d == "line" || kw.kind == TokKind::Number) {
    if (kw.kind == TokKind::Number) line.insert(line.begin(), kw);
    return do_line(kw, line);
  }
  if (d == "pragma" || d == "ident") return;
  if (d == "error" || d == "warning") {
    std::string msg;
    for (const auto& t : line) msg += (msg.empty() ? "" : " ") + spell(t);
    if (d == "error")
      diags_.error(kw.loc, "#error " + msg);
    else
      diags_.warning(kw.loc, "#warning " + msg);
    return;
  }
  diags_.error(kw.loc, "unknown preprocessor directive '#" + d + "'");
}

void Preprocessor::do_define(const Token& at, std::vector<Token>& line) {
  if (line.empty() || line[0].kind != TokKind::Ident) {
    diags_.error(at.loc, "#define needs a macro name");
    return;
  }
  Macro m;
  m.loc = line[0].loc;
  std::string name = line[0].text;
  size_t i = 1;
  if (i < line.size() && line[i].punct("(") && !line[i].space) {
    m.function_like = true;
    ++i;
    bool ok = false;
    while (i < line.size()) {
      const Token& t = line[i++];
      if (t.punct(")")) {
        ok = true;
        break;
      }
      if (t.punct(",")) continue;
      if (t.punct(".") && i + 1 < line.size() && line[i].punct(".") && line[i + 1].punct(".")) {
        i += 2;
        m.variadic = true;
        m.params.push_back("__VA_ARGS__");
        continue;
      }
      if (t.kind != TokKind::Ident) {
        diags_.error(t.loc, "invalid macro parameter '" + spell(t) + "'");
        return;
      }
      m.params.push_back(t.text);
    }
    if (!ok) {
      diags_.error(at.loc, "missing ')' in macro parameter list");
      return;
    }
  }
  m.body.assign(line.begin() + static_cast<long>(i), line.end());
  if (!m.body.empty()) m.body.front().space = false;
  if (!m.body.empty() && (m.body.front().punct("##") || m.body.back().punct("##"))) {
    diags_.error(m.body.front().loc, "'##' cannot appear at either end of a macro body");
    return;
  }
  auto it = macros_.find(name);
  if (it != macros_.end()) {
    const Macro& old = *it->second;
    bool same = old.function_like == m.function_like && old.params == m.params &&
                old.body.size() == m.body.size();
    for (size_t k = 0; same && k < m.body.size(); ++k) same = old.body[k].text == m.body[k].text;
    if (!same) diags_.warning(line[0].loc, "macro '" + name + "' redefined");
  }
  macros_[name] = std::make_shared<const Macro>(std::move(m));
}

void Preprocessor::do_include(const Token& at, std::vector<Token>& line) {
  if (!line.empty() && line[0].kind == TokKind::Ident) line = expand_tokens(line);
  std::string name;
  bool angle = false;
  if (!line.empty() && line[0].kind == TokKind::String) {
    name = line[0].text;
  } else if (!line.empty() && line[0].punct("<")) {
    angle = true;
    size_t k = 1;
    for (; k < line.size() && !line[k].punct(">"); ++k) name += spell(line[k]);
    if (k == line.size()) name.clear();
  }
  if (name.empty()) {
    diags_.error(at.loc, "#include expects \"file\" or <file>");
    return;
  }
  if (files_.size() >= kMaxIncludeDepth) {
    diags_.error(at.loc, "#include nested too deeply (recursive include of '" + name + "'?)");
    fatal_ = true;
    return;
  }
  std::vector<std::string> dirs;
  if (!angle && !files_.empty()) dirs.push_back(files_.back().dir);
  for (const auto& d : opts_.include_paths) dirs.push_back(d);
  if (angle && !files_.empty()) dirs.push_back(files_.back().dir);
  std::string text;
  std::filesystem::path np(name);
  std::vector<std::string> candidates;
  if (np.is_absolute()) candidates.push_back(name);
  else
    for (const auto& d : dirs) candidates.push_back((std::filesystem::path(d) / np).string());
  for (const auto& c : candidates) {
    if (read_source(c, text)) {
      std::string shown = c.rfind("./", 0) == 0 ? c.substr(2) : c;
      push_file(sm_.add(shown, std::move(text)), dir_of(c));
      return;
    }
  }
  diags_.error(line[0].loc, "cannot open include file '" + name + "'");
}

void Preprocessor::do_line(const Token& at, std::vector<Token>& line) {
  if (line.empty() || line[0].kind != TokKind::Number) {
    diags_.error(at.loc, "#line expects a line number");
    return;
  }
  char* end = nullptr;
  long n = std::strtol(line[0].text.c_str(), &end, 10);
  if (*end != '\0' || n <= 0 || n > 100'000'000) {
    diags_.error(line[0].loc, "invalid line number in #line");
    return;
  }
  std::string name;
  if (line.size() > 1 && line[1].kind == TokKind::String) name = line[1].text;
  if (!files_.empty())
    sm_.add_line_directive(files_.back().file, at.loc.line, static_cast<uint32_t>(n), name);
}

// ---- #if expressions: C integer arithmetic over the macro-expanded line ----
namespace {
struct IfParser {
  const std::vector<Token>& t;
  DiagEngine& diags;
  SourceLoc at;
  size_t i = 0;
  bool bad = false;
  int depth = 0;

  bool accept(const char* p) {
    if (i < t.size() && t[i].punct(p)) {
      ++i;
      return true;
    }
    return false;
  }
  void fail(const std::string& m) {
    if (!bad) diags.error(i < t.size() ? t[i].loc : at, m);
    bad = true;
  }
  // Two's-complement wrap-around, as C's unsigned arithmetic: -LLONG_MIN stays LLONG_MIN.
  static long long wrap(unsigned long long u) { return static_cast<long long>(u); }
  // A floating constant (not C, but accepted): truncated, and clamped to the range of the
  // integer type (the cast itself is undefined outside it); NaN is 0.
  static long long to_integer(double d) {
    if (std::isnan(d)) return 0;
    if (d >= 9.2233720368547758e18) return std::numeric_limits<long long>::max();
    if (d <= -9.2233720368547758e18) return std::numeric_limits<long long>::min();
    return static_cast<long long>(d);
  }
  long long primary() {
    if (++depth > 200) {
      fail("#if expression nested too deeply");
      return 0;
    }
    long long v = 0;
    if (i >= t.size()) {
      fail("missing operand in #if expression");
    } else if (accept("(")) {
      v = ternary();
      if (!accept(")")) fail("expected ')' in #if expression");
    } else if (accept("-")) {
      v = wrap(0ULL - static_cast<unsigned long long>(primary()));
    } else if (accept("+")) {
      v = primary();
    } else if (accept("!")) {
      v = !primary();
    } else if (accept("~")) {
      v = ~primary();
    } else if (t[i].kind == TokKind::Number) {
      std::string s = t[i].text;
      while (!s.empty() && (s.back() == 'u' || s.back() == 'U' || s.back() == 'l' || s.back() == 'L'))
        s.pop_back();
      char* end = nullptr;
      v = std::strtoll(s.c_str(), &end, 0);
      if (*end != '\0') {
        double dv = std::strtod(s.c_str(), &end);
        if (*end != '\0') fail("invalid number '" + t[i].text + "' in #if expression");
        v = to_integer(dv);
      }
      ++i;
    } else if (t[i].kind == TokKind::Ident) {
      ++i;  // an identifier that is not a macro is 0
    } else {
      fail("unexpected '" + spell(t[i]) + "' in #if expression");
    }
    --depth;
    return v;
  }
  long long binary(int level) {
    static const std::vector<std::vector<const char*>> ops = {
        {"||"}, {"&&"}, {"|"}, {"^"}, {"&"}, {"==", "!="}, {"<", ">", "<=", ">="},
        {"<<", ">>"}, {"+", "-"}, {"*", "/", "%"}};
    if (level == static_cast<int>(ops.size())) return primary();
    long long v = binary(level + 1);
    for (;;) {
      const char* op = nullptr;
      for (const char* o : ops[static_cast<size_t>(level)])
        if (i < t.size() && t[i].punct(o)) op = o;
      if (!op || bad) return v;
      ++i;
      long long r = binary(level + 1);
      std::string o(op);
      if (o == "||") v = v || r;
      else if (o == "&&") v = v && r;
      else if (o == "|") v |= r;
      else if (o == "^") v ^= r;
      else if (o == "&") v &= r;
      else if (o == "==") v = v == r;
      else if (o == "!=") v = v != r;
      else if (o == "<") v = v < r;
      else if (o == ">") v = v > r;
      else if (o == "<=") v = v <= r;
      else if (o == ">=") v = v >= r;
      else if (o == "<<") v = (r < 0 || r > 62) ? 0 : static_cast<long long>(static_cast<unsigned long long>(v) << r);
      else if (o == ">>") v = (r < 0 || r > 62) ? 0 : v >> r;
      else if (o == "+") v = static_cast<long long>(static_cast<unsigned long long>(v) + static_cast<unsigned long long>(r));
      else if (o == "-") v = static_cast<long long>(static_cast<unsigned long long>(v) - static_cast<unsigned long long>(r));
      else if (o == "*") v = static_cast<long long>(static_cast<unsigned long long>(v) * static_cast<unsigned long long>(r));
      else if (r == 0) fail("division by zero in #if expression");
      else if (o == "/") v = (r == -1) ? wrap(0ULL - static_cast<unsigned long long>(v)) : v / r;
      else v = (r == -1) ? 0 : v % r;
    }
  }
  long long ternary() {
    long long c = binary(0);
    if (accept("?")) {
      long long a = ternary();
      if (!accept(":")) fail("expected ':' in #if expression");
      long long b = ternary();
      return c ? a : b;
    }
    return c;
  }
};
}  // namespace

bool Preprocessor::eval_if(const Token& at, std::vector<Token>& line) {
  std::vector<Token> pre;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i].kind == TokKind::Ident && line[i].text == "defined") {
      bool paren = i + 1 < line.size() && line[i + 1].punct("(");
      size_t n = i + (paren ? 2 : 1);
      if (n >= line.size() || line[n].kind != TokKind::Ident ||
          (paren && (n + 1 >= line.size() || !line[n + 1].punct(")")))) {
        diags_.error(line[i].loc, "defined needs a macro name");
        return false;
      }
      pre.push_back(make_number(macros_.count(line[n].text) ? 1 : 0, line[i].loc));
      i = n + (paren ? 1 : 0);
      continue;
    }
    pre.push_back(line[i]);
  }
  std::vector<Token> e = expand_tokens(pre);
  if (e.empty()) {
    diags_.error(at.loc, "#" + at.text + " with no expression");
    return false;
  }
  IfParser p{e, diags_, at.loc};
  long long v = p.ternary();
  if (!p.bad && p.i < e.size()) p.fail("unexpected '" + spell(e[p.i]) + "' in #if expression");
  return !p.bad && v != 0;
}

// Two tokens written side by side would lex differently ("a" "b" -> "ab", "+" "=" -> "+=").
static bool glues(const std::string& out, const Token& t) {
  if (out.empty() || out.back() == ' ' || out.back() == '\n') return false;
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  std::string s = spell(t);
  char a = out.back(), b = s.empty() ? ' ' : s.front();
  if (word(a) && word(b)) return true;
  return !word(a) && !word(b) && a != '(' && a != ')' && b != '(' && b != ')' && a != '"' && b != '"';
}

std::string Preprocessor::run_to_text() {
  std::string out;
  std::string cur_file;
  int cur_line = 0;
  bool first = true;
  for (;;) {
    Token t = next();
    if (t.kind == TokKind::Eof) break;
    PresumedLoc p = sm_.presumed(t.loc);
    if (first || p.file != cur_file || p.line < cur_line || p.line > cur_line + 8) {
      if (!first) out += '\n';
      out += "#line " + std::to_string(p.line) + " \"" + std::string(p.file) + "\"\n";
      cur_file = std::string(p.file);
      cur_line = p.line;
      first = false;
      out += std::string(static_cast<size_t>(p.col > 1 ? p.col - 1 : 0), ' ');
    } else if (p.line > cur_line) {
      while (cur_line < p.line) {
        out += '\n';
        ++cur_line;
      }
      out += std::string(static_cast<size_t>(p.col > 1 ? p.col - 1 : 0), ' ');
    } else if (t.space || glues(out, t)) {
      out += ' ';
    }
    out += spell(t);
  }
  if (!first) out += '\n';
  return out;
}

}  // namespace giles
