// The abstract syntax tree of a Shading Language file, as the parser builds it. Every node
// carries its SourceLoc. Types are resolved later by the checker (check.cpp), which walks the
// tree once per inlined call site, so the tree itself stays immutable after parsing.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "source.h"

namespace giles {

enum class Base : unsigned char { Error, Void, Float, String, Color, Point, Vector, Normal, Matrix };

struct Type {
  Base base = Base::Error;
  int array = -1;  // -1: not an array; 0: unsized (parameters, formals); > 0: length
  bool is_array() const { return array >= 0; }
  bool is_triple() const {
    return !is_array() && (base == Base::Color || base == Base::Point || base == Base::Vector ||
                           base == Base::Normal);
  }
  bool is_pointlike() const {
    return !is_array() && (base == Base::Point || base == Base::Vector || base == Base::Normal);
  }
  bool scalar(Base b) const { return !is_array() && base == b; }
  Type element() const { return Type{base, -1}; }
  bool operator==(const Type& o) const { return base == o.base && array == o.array; }
};

const char* base_name(Base b);
std::string type_name(const Type& t);  // "float", "color[3]", "float[]"

enum class Storage : unsigned char { Default, Uniform, Varying };

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

enum class ExprKind {
  Number,   // num
  String,   // str
  Ident,    // name
  Index,    // args[0][args[1]]
  Call,     // name(args...)
  Tuple,    // (args...) with 3 or 16 elements
  Cast,     // cast_type ["space"] args[0]
  Unary,    // op args[0]: "-", "!"
  Binary,   // args[0] op args[1]
  Ternary,  // args[0] ? args[1] : args[2]
  Assign,   // args[0] op args[1], op in = += -= *= /=
  ArrayLit  // {args...}
};

struct Expr {
  ExprKind kind = ExprKind::Number;
  SourceLoc loc;
  std::string name;  // identifier, function name, or operator
  double num = 0;
  std::string str;
  Type cast_type;
  std::string space;  // Cast: the space/colour-space name, if given
  bool has_space = false;
  std::vector<ExprPtr> args;
};

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;
struct FuncDef;

struct Declarator {
  std::string name;
  SourceLoc loc;
  Type type;     // base from the declaration, array length per declarator
  ExprPtr init;  // may be null
};

struct VarDecl {
  bool is_extern = false;
  bool output = false;
  Storage storage = Storage::Default;
  std::vector<Declarator> vars;
};

enum class StmtKind {
  Block, ExprStmt, Decl, If, While, For, Break, Continue, Return,
  Illuminance, Illuminate, Solar, Gather, Func, Empty
};

struct Stmt {
  StmtKind kind = StmtKind::Empty;
  SourceLoc loc;
  std::vector<StmtPtr> body;   // Block statements
  ExprPtr expr;                // ExprStmt, If/While/For condition, Return value
  ExprPtr init, step;          // For (either may be null)
  StmtPtr init_decl;           // For: a declaration as the initialisation (liberal form)
  std::vector<ExprPtr> args;   // Illuminance/Illuminate/Solar/Gather arguments
  StmtPtr then_s, else_s;      // If; loop / lighting bodies use then_s; Gather's else in else_s
  int level = 1;               // break/continue N
  VarDecl decl;                // Decl
  std::shared_ptr<FuncDef> func;  // Func: a nested function definition
  SourceLoc end_loc;           // closing brace of a block
};

struct Formal {
  std::string name;
  SourceLoc loc;
  Type type;
  Storage storage = Storage::Default;
  bool output = false;
  ExprPtr default_value;  // shader parameters
};

struct FuncDef {
  SourceLoc loc;
  bool is_shader = false;
  std::string shader_kind;  // surface, light, displacement, volume, imager
  Type ret;                 // functions; Void for shaders
  std::string name;
  std::vector<Formal> formals;
  StmtPtr body;
};

struct TranslationUnit {
  std::vector<std::shared_ptr<FuncDef>> items;  // shaders and functions in source order
};

}  // namespace giles
