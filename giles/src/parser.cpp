// Parser implementation (see parser.h).
#include "parser.h"

#include <cstdlib>

namespace giles {

const char* base_name(Base b) {
  switch (b) {
    case Base::Error: return "<error>";
    case Base::Void: return "void";
    case Base::Float: return "float";
    case Base::String: return "string";
    case Base::Color: return "color";
    case Base::Point: return "point";
    case Base::Vector: return "vector";
    case Base::Normal: return "normal";
    case Base::Matrix: return "matrix";
  }
  return "?";
}

std::string type_name(const Type& t) {
  std::string s = base_name(t.base);
  if (t.array == 0) s += "[]";
  if (t.array > 0) s += "[" + std::to_string(t.array) + "]";
  return s;
}

bool parse_type_keyword(const std::string& s, Base& out) {
  static const std::pair<const char*, Base> kTypes[] = {
      {"float", Base::Float},   {"string", Base::String}, {"color", Base::Color},
      {"point", Base::Point},   {"vector", Base::Vector}, {"normal", Base::Normal},
      {"matrix", Base::Matrix}, {"void", Base::Void}};
  for (const auto& [n, b] : kTypes)
    if (s == n) {
      out = b;
      return true;
    }
  return false;
}

bool is_type_keyword(const std::string& s) {
  Base b;
  return parse_type_keyword(s, b);
}

namespace {

struct SyntaxError {};
struct TooDeep {};

constexpr int kMaxDepth = 300;

bool is_shader_kind(const std::string& s) {
  return s == "surface" || s == "displacement" || s == "light" || s == "volume" ||
         s == "imager" || s == "transformation";
}

class Parser {
 public:
  Parser(std::vector<Token> toks, DiagEngine& d) : t_(std::move(toks)), diags_(d) {
    if (t_.empty() || t_.back().kind != TokKind::Eof) {
      Token eof;
      eof.kind = TokKind::Eof;
      if (!t_.empty()) eof.loc = t_.back().loc;
      t_.push_back(eof);
    }
  }

  TranslationUnit unit() {
    TranslationUnit tu;
    try {
      while (!at_eof() && !diags_.too_many_errors()) {
        if (accept(";")) continue;
        try {
          tu.items.push_back(top_item());
        } catch (SyntaxError&) {
          skip_top_level();
        }
      }
    } catch (TooDeep&) {
    }
    return tu;
  }

  ExprPtr lone_expression() {
    try {
      ExprPtr e = expr();
      if (!at_eof()) error_here("unexpected '" + spell(cur()) + "' after the expression");
      return e;
    } catch (SyntaxError&) {
    } catch (TooDeep&) {
    }
    return nullptr;
  }

 private:
  const Token& cur() const { return t_[p_]; }
  const Token& peek(size_t k = 1) const { return t_[std::min(p_ + k, t_.size() - 1)]; }
  bool at_eof() const { return cur().kind == TokKind::Eof; }
  void advance() {
    if (!at_eof()) ++p_;
  }
  bool is_punct(const char* s) const { return cur().punct(s); }
  bool is_ident(const char* s) const { return cur().kind == TokKind::Ident && cur().text == s; }
  bool accept(const char* s) {
    if (is_punct(s)) {
      advance();
      return true;
    }
    return false;
  }
  [[noreturn]] void error_here(const std::string& msg) {
    diags_.error(cur().loc, msg);
    throw SyntaxError{};
  }
  std::string describe(const Token& t) const {
    if (t.kind == TokKind::Eof) return "end of file";
    return "'" + spell(t) + "'";
  }
  void expect(const char* s, const char* context = nullptr) {
    if (accept(s)) return;
    std::string m = std::string("expected '") + s + "'";
    if (context) m += std::string(" ") + context;
    m += ", found " + describe(cur());
    // A missing ';' or ')' at the end of a line is reported just after the previous token.
    if (p_ > 0 && (cur().loc.file != t_[p_ - 1].loc.file || cur().loc.line != t_[p_ - 1].loc.line)) {
      const Token& prev = t_[p_ - 1];
      SourceLoc at = prev.loc;
      at.col += static_cast<uint32_t>(spell(prev).size());
      diags_.error(at, m);
      resume_here_ = true;  // the next line probably starts the next statement
      throw SyntaxError{};
    }
    error_here(m);
  }
  std::string expect_ident(const char* what) {
    if (cur().kind != TokKind::Ident || is_type_keyword(cur().text))
      error_here(std::string("expected ") + what + ", found " + describe(cur()));
    std::string s = cur().text;
    advance();
    return s;
  }
  struct DepthGuard {
    Parser& p;
    explicit DepthGuard(Parser& pp) : p(pp) {
      if (++p.depth_ > kMaxDepth) {
        if (!p.too_deep_reported_) p.diags_.error(p.cur().loc, "nesting too deep (more than 300 levels)");
        p.too_deep_reported_ = true;
        throw TooDeep{};
      }
    }
    ~DepthGuard() { --p.depth_; }
  };

  void skip_top_level() {
    int depth = 0;
    while (!at_eof()) {
      if (is_punct("{")) ++depth;
      if (is_punct("}")) {
        --depth;
        if (depth <= 0) {
          advance();
          if (depth == 0) return;
          depth = 0;
          continue;
        }
      }
      if (depth == 0 && is_punct(";")) {
        advance();
        return;
      }
      advance();
    }
  }

  // Skips to just after the next ';' or to the next '}' at this nesting level.
  void synchronize() {
    int depth = 0;
    while (!at_eof()) {
      if (is_punct("{")) ++depth;
      else if (is_punct("}")) {
        if (depth == 0) return;
        --depth;
        if (depth == 0) {
          advance();
          return;
        }
      } else if (is_punct(";") && depth == 0) {
        advance();
        return;
      }
      advance();
    }
  }

  // ---- top level ----
  std::shared_ptr<FuncDef> top_item() {
    if (cur().kind == TokKind::Ident && is_shader_kind(cur().text) &&
        peek().kind == TokKind::Ident && peek(2).punct("(")) {
      auto f = std::make_shared<FuncDef>();
      f->loc = cur().loc;
      f->is_shader = true;
      f->shader_kind = cur().text;
      if (f->shader_kind == "transformation")
        diags_.error(cur().loc, "transformation shaders were removed in RenderMan 3.2");
      advance();
      f->ret = Type{Base::Void, -1};
      f->name = expect_ident("a shader name");
      expect("(");
      formals(*f, true);
      expect(")", "after the shader parameters");
      f->body = block();
      return f;
    }
    return function_def(true);
  }

  std::shared_ptr<FuncDef> function_def(bool top) {
    auto f = std::make_shared<FuncDef>();
    f->loc = cur().loc;
    if (is_ident("uniform") || is_ident("varying")) advance();
    Base b;
    if (cur().kind == TokKind::Ident && parse_type_keyword(cur().text, b) &&
        peek().kind == TokKind::Ident) {
      f->ret = Type{b, -1};
      advance();
    } else if (cur().kind == TokKind::Ident && peek().punct("(")) {
      f->ret = Type{Base::Void, -1};  // old style: no return type
    } else {
      error_here(std::string(top ? "expected a shader or function definition" : "expected a function definition") +
                 ", found " + describe(cur()));
    }
    if (is_punct("[")) error_here("functions cannot return arrays");
    f->loc = cur().loc;
    f->name = expect_ident("a function name");
    expect("(");
    formals(*f, false);
    expect(")", "after the function parameters");
    f->body = block();
    return f;
  }

  // Shader parameters (with defaults) or function formals. Groups are separated by ';' (or by
  // ',' followed by a type); names after ',' share the group's type.
  void formals(FuncDef& f, bool shader) {
    if (is_punct(")")) return;
    for (;;) {
      if (is_punct(")")) return;
      Formal proto;
      proto.loc = cur().loc;
      bool got_qual = true;
      while (got_qual) {
        got_qual = false;
        if (is_ident("output")) {
          proto.output = true;
          advance();
          got_qual = true;
        } else if (is_ident("uniform") || is_ident("varying")) {
          proto.storage = is_ident("uniform") ? Storage::Uniform : Storage::Varying;
          advance();
          got_qual = true;
        } else if (is_ident("extern")) {
          error_here("'extern' is not allowed on a parameter");
        }
      }
      Base b;
      if (cur().kind != TokKind::Ident || !parse_type_keyword(cur().text, b) || b == Base::Void)
        error_here("expected a parameter type, found " + describe(cur()));
      advance();
      for (;;) {
        Formal fm;
        fm.output = proto.output;
        fm.storage = proto.storage;
        fm.loc = cur().loc;
        fm.name = expect_ident("a parameter name");
        fm.type = Type{b, -1};
        if (accept("[")) {
          if (is_punct("]")) {
            fm.type.array = 0;
          } else {
            ExprPtr n = expr();
            fm.type.array = array_length(*n);
          }
          expect("]");
        }
        if (accept("=")) {
          if (!shader) diags_.error(fm.loc, "function parameters cannot have default values");
          fm.default_value = initializer();
        } else if (shader) {
          diags_.error(fm.loc, "shader parameter '" + fm.name + "' needs a default value");
        }
        f.formals.push_back(std::move(fm));
        if (accept(",")) {
          Base b2;
          if (cur().kind == TokKind::Ident &&
              (parse_type_keyword(cur().text, b2) || is_ident("output") || is_ident("uniform") ||
               is_ident("varying")))
            break;  // a new typed group after ','
          continue;
        }
        if (accept(";")) break;
        if (is_punct(")")) return;
        error_here("expected ',', ';' or ')' in the parameter list, found " + describe(cur()));
      }
    }
  }

  int array_length(const Expr& e) {
    if (e.kind == ExprKind::Number && e.num >= 1 && e.num < 1e7) return static_cast<int>(e.num);
    diags_.error(e.loc, "array length must be a positive constant number");
    return 1;
  }

  ExprPtr initializer() {
    if (is_punct("{")) {
      auto e = std::make_unique<Expr>();
      e->kind = ExprKind::ArrayLit;
      e->loc = cur().loc;
      advance();
      if (!is_punct("}")) {
        for (;;) {
          e->args.push_back(assign());
          if (!accept(",")) break;
        }
      }
      expect("}", "to close the array constant");
      return e;
    }
    return assign();
  }

  // ---- statements ----
  StmtPtr block() {
    DepthGuard g(*this);
    auto s = std::make_unique<Stmt>();
    s->kind = StmtKind::Block;
    s->loc = cur().loc;
    expect("{");
    while (!is_punct("}") && !at_eof() && !diags_.too_many_errors()) {
      size_t start = p_;
      resume_here_ = false;
      try {
        s->body.push_back(statement());
      } catch (SyntaxError&) {
        if (!resume_here_ || p_ == start) synchronize();
        resume_here_ = false;
      }
    }
    s->end_loc = cur().loc;
    expect("}", "to close the block");
    return s;
  }

  bool starts_declaration() const {
    if (cur().kind != TokKind::Ident) return false;
    const std::string& w = cur().text;
    if (w == "extern" || w == "output" || w == "uniform" || w == "varying") return true;
    Base b;
    if (!parse_type_keyword(w, b)) return false;
    // `color (1,0,0)` or `point "world" (...)` at the start of a statement is an expression.
    return peek().kind == TokKind::Ident;
  }

  StmtPtr statement() {
    DepthGuard g(*this);
    auto s = std::make_unique<Stmt>();
    s->loc = cur().loc;
    if (is_punct("{")) return block();
    if (accept(";")) {
      s->kind = StmtKind::Empty;
      return s;
    }
    if (cur().kind == TokKind::Ident) {
      const std::string w = cur().text;
      if (w == "if") {
        advance();
        s->kind = StmtKind::If;
        expect("(", "after 'if'");
        s->expr = expr();
        expect(")", "after the condition");
        s->then_s = statement();
        if (is_ident("else")) {
          advance();
          s->else_s = statement();
        }
        return s;
      }
      if (w == "while") {
        advance();
        s->kind = StmtKind::While;
        expect("(", "after 'while'");
        s->expr = expr();
        expect(")", "after the condition");
        s->then_s = statement();
        return s;
      }
      if (w == "for") {
        advance();
        s->kind = StmtKind::For;
        expect("(", "after 'for'");
        if (starts_declaration()) {  // liberal: `for (float i = 0; ...)`
          s->init_decl = std::make_unique<Stmt>();
          s->init_decl->kind = StmtKind::Decl;
          s->init_decl->loc = cur().loc;
          declaration(s->init_decl->decl);
        } else if (!is_punct(";")) {
          s->init = expr();
        }
        expect(";", "after the loop initialisation");
        if (!is_punct(";")) s->expr = expr();
        expect(";", "after the loop condition");
        if (!is_punct(")")) s->step = expr();
        expect(")", "after the loop increment");
        s->then_s = statement();
        return s;
      }
      if (w == "break" || w == "continue") {
        advance();
        s->kind = w == "break" ? StmtKind::Break : StmtKind::Continue;
        if (cur().kind == TokKind::Number) {
          ExprPtr n = primary();
          s->level = array_length(*n);
        }
        expect(";");
        return s;
      }
      if (w == "return") {
        advance();
        s->kind = StmtKind::Return;
        if (!is_punct(";")) s->expr = expr();
        expect(";", "after the return value");
        return s;
      }
      if ((w == "illuminance" || w == "illuminate" || w == "solar" || w == "gather") &&
          peek().punct("(")) {
        advance();
        s->kind = w == "illuminance" ? StmtKind::Illuminance
                  : w == "illuminate" ? StmtKind::Illuminate
                  : w == "solar"      ? StmtKind::Solar
                                      : StmtKind::Gather;
        expect("(");
        if (!is_punct(")")) {
          for (;;) {
            s->args.push_back(assign());
            if (!accept(",")) break;
          }
        }
        expect(")", ("after the " + w + " arguments").c_str());
        s->then_s = statement();
        if (s->kind == StmtKind::Gather && is_ident("else")) {
          advance();
          s->else_s = statement();
        }
        return s;
      }
      Base b;
      if ((parse_type_keyword(w, b) && peek().kind == TokKind::Ident && peek(2).punct("(")) ||
          (w == "void" && peek().kind == TokKind::Ident)) {
        s->kind = StmtKind::Func;
        s->func = function_def(false);
        return s;
      }
      if (starts_declaration()) {
        s->kind = StmtKind::Decl;
        declaration(s->decl);
        expect(";", "after the declaration");
        return s;
      }
      if (w == "else") error_here("'else' without 'if'");
    }
    s->kind = StmtKind::ExprStmt;
    s->expr = expr();
    expect(";", "after the expression");
    return s;
  }

  void declaration(VarDecl& d) {
    for (;;) {
      if (is_ident("extern")) d.is_extern = true;
      else if (is_ident("output")) d.output = true;
      else if (is_ident("uniform")) d.storage = Storage::Uniform;
      else if (is_ident("varying")) d.storage = Storage::Varying;
      else break;
      advance();
    }
    Base b;
    if (cur().kind != TokKind::Ident || !parse_type_keyword(cur().text, b))
      error_here("expected a type, found " + describe(cur()));
    if (b == Base::Void) error_here("variables cannot be void");
    advance();
    for (;;) {
      Declarator v;
      v.loc = cur().loc;
      v.name = expect_ident("a variable name");
      v.type = Type{b, -1};
      if (accept("[")) {
        if (is_punct("]")) {
          if (!d.is_extern) diags_.error(cur().loc, "local arrays need a length");
          v.type.array = d.is_extern ? 0 : 1;
        } else {
          ExprPtr n = expr();
          v.type.array = array_length(*n);
        }
        expect("]");
      }
      if (accept("=")) v.init = initializer();
      d.vars.push_back(std::move(v));
      if (!accept(",")) break;
    }
  }

  // ---- expressions ----
  ExprPtr make(ExprKind k, SourceLoc loc, std::string name = {}) {
    auto e = std::make_unique<Expr>();
    e->kind = k;
    e->loc = loc;
    e->name = std::move(name);
    return e;
  }

  ExprPtr expr() { return assign(); }

  ExprPtr assign() {
    DepthGuard g(*this);
    ExprPtr lhs = ternary();
    static const char* ops[] = {"=", "+=", "-=", "*=", "/="};
    for (const char* op : ops) {
      if (is_punct(op)) {
        SourceLoc loc = cur().loc;
        advance();
        ExprPtr e = make(ExprKind::Assign, loc, op);
        e->args.push_back(std::move(lhs));
        e->args.push_back(assign());
        return e;
      }
    }
    if (is_punct("++") || is_punct("--"))
      error_here("'" + cur().text + "' is not Shading Language; write '" + cur().text.substr(0, 1) +
                 "= 1'");
    return lhs;
  }

  ExprPtr ternary() {
    ExprPtr c = binary(0);
    if (is_punct("?")) {
      DepthGuard g(*this);
      SourceLoc loc = cur().loc;
      advance();
      ExprPtr e = make(ExprKind::Ternary, loc, "?");
      e->args.push_back(std::move(c));
      e->args.push_back(assign());
      expect(":", "in the conditional expression");
      e->args.push_back(ternary());
      return e;
    }
    return c;
  }

  ExprPtr binary(int level) {
    static const std::vector<std::vector<const char*>> ops = {
        {"||"}, {"&&"}, {"==", "!="}, {"<", ">", "<=", ">="}, {"+", "-"}, {"^"}, {"*", "/"}, {"."}};
    if (level == static_cast<int>(ops.size())) return unary();
    DepthGuard g(*this);
    ExprPtr lhs = binary(level + 1);
    for (;;) {
      const char* op = nullptr;
      for (const char* o : ops[static_cast<size_t>(level)])
        if (is_punct(o)) op = o;
      if (!op) return lhs;
      SourceLoc loc = cur().loc;
      advance();
      ExprPtr e = make(ExprKind::Binary, loc, op);
      e->args.push_back(std::move(lhs));
      e->args.push_back(binary(level + 1));
      lhs = std::move(e);
    }
  }

  ExprPtr unary() {
    DepthGuard g(*this);
    if (is_punct("-") || is_punct("!")) {
      SourceLoc loc = cur().loc;
      std::string op = cur().text;
      advance();
      ExprPtr e = make(ExprKind::Unary, loc, op);
      e->args.push_back(unary());
      return e;
    }
    if (accept("+")) return unary();
    Base b;
    if (cur().kind == TokKind::Ident && parse_type_keyword(cur().text, b) && b != Base::Void) {
      ExprPtr e = make(ExprKind::Cast, cur().loc);
      e->cast_type = Type{b, -1};
      advance();
      if (cur().kind == TokKind::String) {
        e->space = cur().text;
        e->has_space = true;
        advance();
      }
      e->args.push_back(unary());
      return e;
    }
    return postfix();
  }

  ExprPtr postfix() {
    ExprPtr e = primary();
    while (is_punct("[")) {
      SourceLoc loc = cur().loc;
      advance();
      ExprPtr ix = make(ExprKind::Index, loc);
      ix->args.push_back(std::move(e));
      ix->args.push_back(expr());
      expect("]", "after the index");
      e = std::move(ix);
    }
    return e;
  }

  ExprPtr primary() {
    DepthGuard g(*this);
    const Token& t = cur();
    if (t.kind == TokKind::Number) {
      ExprPtr e = make(ExprKind::Number, t.loc);
      std::string s = t.text;
      if (s.size() > 1 && (s.back() == 'f' || s.back() == 'F') && s.find_first_of("xX") == std::string::npos)
        s.pop_back();
      char* end = nullptr;
      e->num = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0') diags_.error(t.loc, "invalid number '" + t.text + "'");
      advance();
      return e;
    }
    if (t.kind == TokKind::String) {
      ExprPtr e = make(ExprKind::String, t.loc);
      e->str = t.text;
      advance();
      while (cur().kind == TokKind::String) {  // adjacent string constants concatenate
        e->str += cur().text;
        advance();
      }
      return e;
    }
    if (t.kind == TokKind::Ident) {
      if (is_type_keyword(t.text)) error_here("unexpected type '" + t.text + "'");
      static const char* kReserved[] = {"if", "else", "while", "for", "break", "continue",
                                        "return", "uniform", "varying", "output", "extern"};
      for (const char* r : kReserved)
        if (t.text == r) error_here("unexpected keyword '" + t.text + "'");
      SourceLoc loc = t.loc;
      std::string name = t.text;
      advance();
      if (is_punct("(")) {
        ExprPtr e = make(ExprKind::Call, loc, name);
        advance();
        if (!is_punct(")")) {
          for (;;) {
            e->args.push_back(assign());
            if (!accept(",")) break;
          }
        }
        expect(")", "to close the argument list");
        return e;
      }
      return make(ExprKind::Ident, loc, name);
    }
    if (t.punct("(")) {
      SourceLoc loc = t.loc;
      advance();
      ExprPtr first = expr();
      if (accept(")")) return first;
      ExprPtr e = make(ExprKind::Tuple, loc);
      e->args.push_back(std::move(first));
      while (accept(",")) e->args.push_back(assign());
      expect(")", "to close the tuple");
      return e;
    }
    if (t.punct("{")) return initializer();
    error_here("expected an expression, found " + describe(t));
  }

  std::vector<Token> t_;
  size_t p_ = 0;
  DiagEngine& diags_;
  int depth_ = 0;
  bool too_deep_reported_ = false;
  bool resume_here_ = false;
};

}  // namespace

TranslationUnit parse(std::vector<Token> tokens, DiagEngine& diags) {
  Parser p(std::move(tokens), diags);
  return p.unit();
}

ExprPtr parse_expression(std::vector<Token> tokens, DiagEngine& diags) {
  Parser p(std::move(tokens), diags);
  return p.lone_expression();
}

}  // namespace giles
