// Internals of ribparse::Parser, shared by parser*.cpp:
//   parser.cpp           the driver: inputs, the request loop, scope checks, errors, archives
//   parser_params.cpp    argument readers and parameter-list typing / class-count validation
//   parser_generated.cpp the handlers of the requests whose grammar is their requests.def
//                        signature (Form Gen / Check): read, then check_<Name>, then the target
//   parser_requests.cpp  hand-written handlers and check hooks of the non-geometric requests
//   parser_geometry.cpp  those of the primitives (topology, indices, class counts)
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "if_expr.h"
#include "lexer.h"
#include "ribparse/parser.h"
#include "ribparse/request_sig.h"

namespace ribparse::detail {

enum ScopeBit : unsigned { kB = 1, kF = 2, kW = 4, kS = 8, kOb = 16 };
enum class Category { Other, Block, Option, Attribute, Transform, Primitive, Texture, Conditional };

enum class RequestId : int {
#define RIB_REQUEST(name, cat, scopes, moving, method, form, sig) name,
#include "ribparse/requests.def"
#undef RIB_REQUEST
  Count
};

struct RequestInfo {
  std::string_view name;
  Category category;
  unsigned scopes;
  bool moving;
};
const RequestInfo& request_info(RequestId id);
// Null when the name is not a request.
const RequestId* find_request(std::string_view name);

enum class BlockKind { Frame, World, Attribute, Transform, Solid, Object, Motion, Resource, Archive };

// Per-block snapshot of the parser state that the block restores when it ends.
struct AttrState {
  int ustep = 3, vstep = 3;
  std::map<std::string, Value, std::less<>> attributes;  // "category:name" -> value (IfBegin)
};
struct OptState {
  int ncomps = 3;
  std::map<std::string, Value, std::less<>> options;
  std::vector<std::string> archive_path;
  bool archive_path_set = false;
};

struct Block {
  BlockKind kind;
  SourceLoc loc;
  std::shared_ptr<const std::string> data;  // the input holding the Begin, for diagnostics
  size_t offset = 0;                        // of the Begin keyword in *data
  bool restores_attributes = false;
  AttrState saved_attr;
  bool restores_options = false;
  OptState saved_opt;
};

// One input being read: a file, a string, or an inline archive replay.
struct Input {
  std::shared_ptr<const std::string> data;  // owns the bytes
  std::string_view file;                    // interned name
  std::string dir;                          // directory for relative ReadArchive
  std::string key;                          // canonical path (cycle detection), or "@name"
  std::unique_ptr<Lexer> lexer;
};

struct InlineArchive {
  std::shared_ptr<const std::string> data;
  size_t begin = 0, end = 0;
  std::string_view file;
  int line = 1, col = 1;
};

struct ConditionalFrame {
  bool taken = false;      // some branch already ran
  bool active = false;     // the current branch runs
  bool parent_active = true;
  bool seen_else = false;
  SourceLoc loc;
};

struct ClassCounts {
  size_t constant = 1, uniform = 1, varying = 1, vertex = 1, facevarying = 1, facevertex = 1;
};

// What kind of request a parameter list belongs to: decides how undeclared tokens are treated.
enum class ParamContext { Shader, Option, Primitive };

std::string describe_token(const Token& t);

}  // namespace ribparse::detail

namespace ribparse {

struct Parser::Impl {
  Impl(RiTarget& t, DiagnosticSink& s, ParseOptions o);

  RiTarget& target;
  DiagnosticSink& sink;
  ParseOptions opts;
  ErrorMode mode;
  size_t errors = 0, warnings = 0;
  bool aborted = false;
  bool limit_reported = false;

  detail::BinaryTables tables;
  // The stream's Declares; a name not declared there is looked up in the built-in standard
  // table (shared by all parsers, built once).
  std::unordered_map<std::string, Declaration> declarations;
  const Declaration* find_declaration(const std::string& name) const;
  // True for a name still typed only by the built-in standard table (not by a Declare).
  bool builtin_declared(const std::string& name) const;
  std::vector<detail::Block> blocks;
  detail::AttrState attr;
  detail::OptState opt;
  std::vector<std::unique_ptr<detail::Input>> inputs;
  std::map<std::string, detail::InlineArchive, std::less<>> inline_archives;
  std::vector<detail::ConditionalFrame> conditionals;
  std::set<std::string, std::less<>> light_handles, object_handles;
  int frame_number = 0;

  struct Motion {
    bool active = false;
    std::vector<float> times;
    size_t count = 0;
    detail::RequestId request = detail::RequestId::Count;
    SourceLoc loc;
    bool unexpanded_archive = false;  // a ReadArchive passed on: the count is not checked
  } motion;

  // Reusable scratch storage (capacity kept across requests).
  ParamList params;
  std::vector<size_t> param_offsets;  // byte offset of each parameter's token (diagnostics)
  std::vector<int> ints[4];
  std::vector<float> floats[6];
  std::vector<std::string> strings[2];
  std::vector<double> scratch_numbers;
  std::unordered_set<std::string> seen_names;  // duplicate check of long parameter lists

  // Current request.
  detail::RequestId req = detail::RequestId::Count;
  SourceLoc req_loc;
  size_t req_offset = 0;
  detail::Lexer* lex = nullptr;
  detail::Input* input = nullptr;

  // ---- driver (parser.cpp) ----
  bool run_buffer(std::shared_ptr<const std::string> data, size_t begin, size_t end,
                  std::string_view file, std::string dir, std::string key, int line, int col);
  void run_input(detail::Input& in);
  void dispatch(detail::RequestId id);
  bool check_scope(detail::RequestId id);
  unsigned effective_scope() const;
  void flush_structure_comments();
  void record_inline_archive(std::string name);
  void read_archive(const std::string& name);
  std::string resolve_archive(const std::string& name) const;
  // False (after reporting) when blocks nest deeper than the limit.
  bool push_block(detail::BlockKind kind, bool attrs, bool options);
  // Pops to the innermost block of `kind` (reporting and closing inner ones); false if none.
  bool pop_block(detail::BlockKind kind, const char* begin_name);
  void close_block_on_target(const detail::Block& b, const SourceLoc& loc);

  // ---- diagnostics ----
  SourceLoc loc_of(const detail::Token& t) const;
  // `buf` is the text `offset` refers to; empty means the current lexer's buffer.
  void report(Severity sev, ErrorCode code, const SourceLoc& loc, size_t offset,
              std::string message, std::string_view buf = {});
  void error_at(const detail::Token& t, std::string message, ErrorCode code = ErrorCode::Syntax);
  void error_req(std::string message, ErrorCode code);  // at the request keyword
  void error_plain(std::string message, ErrorCode code);  // at the request, no "Name: " prefix
  void warn_req(std::string message);
  std::string req_name() const;

  // ---- argument readers (parser_params.cpp); false after reporting an error ----
  bool arg_int(int* out, const char* what);
  bool arg_float(float* out, const char* what);
  bool arg_string(std::string* out, const char* what);
  bool arg_handle(std::string* out, const char* what);  // int or string
  bool arg_floats(float* out, size_t n, const char* what);  // n numbers or one n-array
  bool read_number(double* v, bool* is_int, const char* what);
  bool arg_float_array(std::vector<float>* out, const char* what);
  bool arg_color(std::vector<float>& c, const char* what);
  bool arg_int_array(std::vector<int>* out, const char* what);
  bool arg_string_array(std::vector<std::string>* out, const char* what);
  // What an array reader's step did with a token: not its kind, took it, or reported an error.
  enum class Took { No, Yes, Failed };
  template <class Bare, class Fast, class Element, class Over>
  bool read_array(const char* kind, const char* what, Bare bare, Fast fast, Element element, Over over);
  bool at_request_end();  // next token starts a new request (or input ends)
  bool read_params(detail::ParamContext ctx);
  bool read_param_value(Param& p, const detail::Token& name_tok, bool inferred,
                        detail::ParamContext ctx);
  bool resolve_param_type(std::string_view token, Param& p, detail::ParamContext ctx,
                          bool* inferred, const detail::Token& at);
  bool validate_counts(const detail::ClassCounts& counts);
  // Non-primitive requests: exactly one item each. For shaders, a parameter typed only by the
  // built-in table whose values do not fit falls back to an inferred type (the shader's own
  // declaration decides, as renderers that read the compiled shader do).
  bool validate_uniform_params(bool shader = false);
  bool require_param(std::string_view name);
  bool expect_no_args();

  // ---- handlers (one per request) and check hooks (Form Check: after the arguments are
  // read, before the target is called; false drops the request) ----
#define RIB_HOOK(sig) RIB_SIG_END(RIB_HOOK_A sig)
#define RIB_HOOK_A(k, ...) RIB_HOOK_##k(__VA_ARGS__) RIB_HOOK_B
#define RIB_HOOK_B(k, ...) RIB_HOOK_##k(__VA_ARGS__) RIB_HOOK_A
#define RIB_HOOK_A_END
#define RIB_HOOK_B_END
#define RIB_HOOK_FLOAT(name, what) , float& name
#define RIB_HOOK_INT(name, what) , int& name
#define RIB_HOOK_STRING(name, what) , std::string& name
#define RIB_HOOK_HANDLE(name, what) , std::string& name
#define RIB_HOOK_BOOL(name, what) , bool& name
#define RIB_HOOK_FLOATS(n, what)
#define RIB_HOOK_ITEM(name) , float& name
#define RIB_HOOK_ARRAY(n, name, what) , std::array<float, n>& name
#define RIB_HOOK_FLOAT_ARRAY(name, what, slot) , std::vector<float>& name
#define RIB_HOOK_INT_ARRAY(name, what, slot) , std::vector<int>& name
#define RIB_HOOK_STRING_ARRAY(name, what, slot) , std::vector<std::string>& name
#define RIB_HOOK_COUNT(name) , int& name
#define RIB_HOOK_PARAMS(context) , ParamList& plist
#define RIB_HOOK_DECL_Check(Name, sig) bool check_##Name(const SourceLoc& loc RIB_HOOK(sig));
#define RIB_HOOK_DECL_Gen(Name, sig)
#define RIB_HOOK_DECL_Hand(Name, sig)
#define RIB_HOOK_DECL_Custom(Name, sig)
#define RIB_HOOK_DECL_Parser(Name, sig)
#define RIB_REQUEST(name, cat, scopes, moving, method, form, sig) \
  void handle_##name();                                           \
  RIB_HOOK_DECL_##form(name, sig)
#include "ribparse/requests.def"
#undef RIB_REQUEST
  // The float group of a signature's (FLOATS, n, ...) being read, and the next item of it.
  float group[16] = {};
  int group_at = 0;
  void extension_request(int nargs, bool with_params);
  void record_options(std::string_view name);
  void record_attributes(std::string_view name);
  bool quadric_params();
  bool drop_degenerate_loops();  // PointsGeneralPolygons (ints[0..2]): false if none is left
};

}  // namespace ribparse
