// The RIB parser's driver: inputs (files, strings, inline archives) on a stack, the request
// loop with RenderMan's error recovery (report, then skip to the next request keyword), the
// table-driven scope and block-nesting checks (requests.def), conditional RIB, and archives
// (ReadArchive search path, cycle detection, depth limit; ArchiveBegin/End record and replay).
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <unordered_map>

#include "buffy/read_file.h"
#include "input.h"
#include "parser_impl.h"

namespace ribparse {
namespace detail {

namespace {
const RequestInfo kRequests[] = {
#define RIB_REQUEST(name, cat, scopes, moving, method, form, sig) \
  {#name, Category::cat, scopes, moving},
#include "ribparse/requests.def"
#undef RIB_REQUEST
};

const std::unordered_map<std::string_view, RequestId>& request_map() {
  static const auto* map = [] {
    auto* m = new std::unordered_map<std::string_view, RequestId>();
    for (int i = 0; i < int(RequestId::Count); ++i) (*m)[kRequests[i].name] = RequestId(i);
    return m;
  }();
  return *map;
}

std::string_view block_begin_name(BlockKind k) {
  switch (k) {
    case BlockKind::Frame: return "FrameBegin";
    case BlockKind::World: return "WorldBegin";
    case BlockKind::Attribute: return "AttributeBegin";
    case BlockKind::Transform: return "TransformBegin";
    case BlockKind::Solid: return "SolidBegin";
    case BlockKind::Object: return "ObjectBegin";
    case BlockKind::Motion: return "MotionBegin";
    case BlockKind::Resource: return "ResourceBegin";
    case BlockKind::Archive: return "ArchiveBegin";
  }
  return "";
}

std::string_view block_end_name(BlockKind k) {
  switch (k) {
    case BlockKind::Frame: return "FrameEnd";
    case BlockKind::World: return "WorldEnd";
    case BlockKind::Attribute: return "AttributeEnd";
    case BlockKind::Transform: return "TransformEnd";
    case BlockKind::Solid: return "SolidEnd";
    case BlockKind::Object: return "ObjectEnd";
    case BlockKind::Motion: return "MotionEnd";
    case BlockKind::Resource: return "ResourceEnd";
    case BlockKind::Archive: return "ArchiveEnd";
  }
  return "";
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokKind::End: return "end of input";
    case TokKind::Request: return "'" + std::string(t.name.substr(0, 40)) + "'";
    case TokKind::Int: return "number " + std::to_string(t.ival);
    case TokKind::Float: return "a number";
    case TokKind::String: return "string \"" + t.str.substr(0, 40) + "\"";
    case TokKind::ArrayBegin: return "'['";
    case TokKind::ArrayEnd: return "']'";
    case TokKind::FloatArray: return "an array";
    case TokKind::Error: return "an invalid token";
  }
  return "a token";
}

const char* const kRemoved[] = {"Deformation", "MakeBump", "MakeBumpV", "TransformPoints"};

}  // namespace

const RequestInfo& request_info(RequestId id) { return kRequests[int(id)]; }

const RequestId* find_request(std::string_view name) {
  const auto& m = request_map();
  auto it = m.find(name);
  return it == m.end() ? nullptr : &it->second;
}

std::string describe_token(const Token& t) { return describe(t); }

}  // namespace detail

using namespace detail;

namespace {
// The standard declarations, parsed once per process.
const std::unordered_map<std::string, Declaration>& standard_table() {
  static const auto table = [] {
    std::unordered_map<std::string, Declaration> t;
    for (auto& [name, decl] : standard_declarations()) {
      Declaration d;
      std::string err;
      parse_declaration(decl, &d, nullptr, &err);
      t[name] = d;
    }
    return t;
  }();
  return table;
}
}  // namespace

const Declaration* Parser::Impl::find_declaration(const std::string& name) const {
  auto it = declarations.find(name);
  if (it != declarations.end()) return &it->second;
  const auto& standard = standard_table();
  auto st = standard.find(name);
  return st == standard.end() ? nullptr : &st->second;
}

bool Parser::Impl::builtin_declared(const std::string& name) const {
  return !declarations.count(name) && standard_table().count(name);
}

Parser::Impl::Impl(RiTarget& t, DiagnosticSink& s, ParseOptions o)
    : target(t), sink(s), opts(std::move(o)), mode(opts.mode) {}

SourceLoc Parser::Impl::loc_of(const Token& t) const {
  return SourceLoc{input ? input->file : std::string_view(), t.line, t.col};
}

std::string Parser::Impl::req_name() const {
  return req == RequestId::Count ? std::string() : std::string(request_info(req).name);
}

void Parser::Impl::report(Severity sev, ErrorCode code, const SourceLoc& loc, size_t offset,
                          std::string message, std::string_view buf) {
  if (aborted) return;
  bool is_error = sev == Severity::Error || sev == Severity::Severe;
  if (is_error) ++errors;
  else if (sev == Severity::Warning) ++warnings;
  if (is_error && errors > opts.max_errors) {
    if (!limit_reported) {
      limit_reported = true;
      Diagnostic d{loc, Severity::Severe, ErrorCode::Limit,
                   "too many errors (" + std::to_string(opts.max_errors) + "), stopping", {}, 0};
      if (mode != ErrorMode::Ignore) sink.report(d);
    }
    aborted = true;
    return;
  }
  if (mode == ErrorMode::Ignore && sev != Severity::Info) {
    return;
  }
  Diagnostic d;
  d.loc = loc;
  d.severity = sev;
  d.code = code;
  d.message = std::move(message);
  if (buf.empty() && lex && loc.line > 0 && input && loc.file == input->file) buf = lex->buffer();
  if (!buf.empty() && loc.line > 0) {
    if (offset > buf.size()) offset = buf.size();
    // The line around offset (memrchr/memchr: binary RIB can have very long "lines").
    const void* nl_before = offset ? memrchr(buf.data(), '\n', offset) : nullptr;
    size_t b = nl_before ? size_t(static_cast<const char*>(nl_before) - buf.data()) + 1 : 0;
    const void* nl_after = std::memchr(buf.data() + offset, '\n', buf.size() - offset);
    size_t e = nl_after ? size_t(static_cast<const char*>(nl_after) - buf.data()) : buf.size();
    if (e > b && buf[e - 1] == '\r') --e;
    std::string_view line = buf.substr(b, e - b);
    size_t caret = offset - b;
    size_t from = 0;
    if (line.size() > 160 && caret > 80) from = caret - 80;
    std::string_view shown = line.substr(from, 160);
    std::string text;
    text.reserve(shown.size() + 6);
    if (from) text = "...";
    for (char c : shown) {
      unsigned char u = static_cast<unsigned char>(c);
      text += (u == '\t' || (u >= 0x20 && u < 0x7f)) ? c : '?';
    }
    if (from + 160 < line.size()) text += "...";
    d.source_line = std::move(text);
    d.caret_col = int(caret - from + (from ? 3 : 0)) + 1;
  }
  sink.report(d);
  if (is_error && mode == ErrorMode::Abort) aborted = true;
}

void Parser::Impl::error_at(const Token& t, std::string message, ErrorCode code) {
  report(Severity::Error, code, loc_of(t), t.offset, std::move(message));
}

void Parser::Impl::error_req(std::string message, ErrorCode code) {
  report(Severity::Error, code, req_loc, req_offset, req_name() + ": " + message);
}

void Parser::Impl::error_plain(std::string message, ErrorCode code) {
  report(Severity::Error, code, req_loc, req_offset, std::move(message));
}

void Parser::Impl::warn_req(std::string message) {
  report(Severity::Warning, ErrorCode::NoError, req_loc, req_offset, req_name() + ": " + message);
}

// ---- inputs ----

bool Parser::Impl::run_buffer(std::shared_ptr<const std::string> data, size_t begin, size_t end,
                              std::string_view file, std::string dir, std::string key, int line,
                              int col) {
  auto in = std::make_unique<Input>();
  in->data = data;
  in->file = file;
  in->dir = std::move(dir);
  in->key = std::move(key);
  std::string_view view(data->data() + begin, end - begin);
  in->lexer = std::make_unique<Lexer>(view, tables, opts.max_string_bytes, line, col);
  inputs.push_back(std::move(in));
  // Save the state of the request that included us.
  Lexer* saved_lex = lex;
  Input* saved_input = input;
  RequestId saved_req = req;
  SourceLoc saved_loc = req_loc;
  size_t saved_offset = req_offset;
  run_input(*inputs.back());
  lex = saved_lex;
  input = saved_input;
  req = saved_req;
  req_loc = saved_loc;
  req_offset = saved_offset;
  inputs.pop_back();
  return true;
}

void Parser::Impl::flush_structure_comments() {
  if (!lex || lex->structure_comments.empty()) return;
  bool active = conditionals.empty() || conditionals.back().active;
  if (active)
    for (const auto& c : lex->structure_comments)
      target.structure_comment(SourceLoc{input->file, c.line, c.col}, c.text);
  lex->structure_comments.clear();
}

void Parser::Impl::run_input(Input& in) {
  input = &in;
  lex = in.lexer.get();
  bool skipping = false;
  while (!aborted) {
    Token& t = lex->next();
    if (t.kind == TokKind::End) break;
    if (t.kind == TokKind::Error) {
      bool active = conditionals.empty() || conditionals.back().active;
      if (active) error_at(t, t.message, t.code);
      skipping = true;
      continue;
    }
    if (t.kind != TokKind::Request) {
      bool active = conditionals.empty() || conditionals.back().active;
      if (!skipping && active)
        error_at(t, "expected a request, found " + describe_token(t));
      skipping = true;
      continue;
    }
    skipping = true;  // tokens left before the next request belong to a reported error
    const RequestId* id = find_request(t.name);
    bool active = conditionals.empty() || conditionals.back().active;
    if (!id) {
      flush_structure_comments();
      if (!active) continue;
      std::string name(t.name.substr(0, 64));
      for (const char* removed : kRemoved)
        if (name == removed) {
          error_at(t, "'" + name + "' is not part of RenderMan 3.2 (removed), ignored",
                   ErrorCode::Unimplement);
          goto next;
        }
      {
        std::string hint;
        for (int i = 0; i < int(RequestId::Count); ++i) {
          std::string_view known = request_info(RequestId(i)).name;
          if (known.size() == name.size() &&
              std::equal(known.begin(), known.end(), name.begin(), [](char a, char b) {
                return std::tolower(static_cast<unsigned char>(a)) ==
                       std::tolower(static_cast<unsigned char>(b));
              }))
            hint = " (did you mean '" + std::string(known) + "'?)";
        }
        error_at(t, "unknown request '" + name + "'" + hint, ErrorCode::BadToken);
      }
    next:
      continue;
    }
    req = *id;
    req_loc = loc_of(t);
    req_offset = t.offset;
    if (request_info(*id).category == Category::Conditional) {
      flush_structure_comments();
      dispatch(*id);
      continue;
    }
    if (!active) {
      lex->structure_comments.clear();
      continue;
    }
    flush_structure_comments();
    if (!check_scope(*id)) continue;
    dispatch(*id);
  }
  flush_structure_comments();
}

void Parser::Impl::dispatch(RequestId id) {
  switch (id) {
#define RIB_REQUEST(name, cat, scopes, moving, method, form, sig) \
  case RequestId::name:                                           \
    handle_##name();                                              \
    break;
#include "ribparse/requests.def"
#undef RIB_REQUEST
    case RequestId::Count: break;
  }
}

// ---- scopes and blocks ----

unsigned Parser::Impl::effective_scope() const {
  unsigned scope = kB;
  for (const Block& b : blocks) {
    switch (b.kind) {
      case BlockKind::Archive: return kB | kF | kW | kS | kOb;  // an archive body: anything
      case BlockKind::Object: scope = kOb; break;
      case BlockKind::Solid: if (scope != kOb) scope = kS; break;
      case BlockKind::World: if (scope != kOb && scope != kS) scope = kW; break;
      case BlockKind::Frame: if (scope == kB) scope = kF; break;
      default: break;
    }
  }
  return scope;
}

bool Parser::Impl::check_scope(RequestId id) {
  const RequestInfo& info = request_info(id);
  if (motion.active && id == RequestId::ReadArchive) {
    // The archive's own requests are the motion's samples (counted as they are read); when it
    // is passed on unexpanded, the count can no longer be checked.
    if (!opts.expand_archives) motion.unexpanded_archive = true;
  } else if (motion.active && id != RequestId::MotionEnd) {
    if (!info.moving) {
      error_req("not allowed inside MotionBegin/MotionEnd", ErrorCode::BadMotion);
      return false;
    }
    if (motion.request == RequestId::Count) {
      motion.request = id;
    } else if (motion.request != id) {
      error_req("a motion block must repeat one request, but this one started with " +
                    std::string(request_info(motion.request).name),
                ErrorCode::BadMotion);
      return false;
    }
    if (++motion.count > motion.times.size()) {
      error_req("more requests than the " + std::to_string(motion.times.size()) +
                    " times of its MotionBegin",
                ErrorCode::BadMotion);
      return false;
    }
  }
  if (!opts.check_scope) return true;
  unsigned scope = effective_scope();
  if (info.scopes & scope) return true;
  if (info.category == Category::Option && (scope & (kW | kS | kOb)) && !opts.strict) {
    // What both reference renderers do: report it, ignore it, and render the frame with the
    // options given before WorldBegin.
    report(Severity::Warning, ErrorCode::NotOptions, req_loc, req_offset,
           req_name() + ": ignored inside a world block (options must come before WorldBegin)");
    return false;
  }
  const char* where = scope == kB ? "outside a frame or world block"
                      : scope == kF ? "in a frame block outside the world block"
                      : scope == kW ? "inside a world block"
                      : scope == kS ? "inside a solid block"
                                    : "inside an object definition";
  ErrorCode code = ErrorCode::IllState;
  std::string hint;
  switch (info.category) {
    case Category::Option:
    case Category::Texture:
      code = ErrorCode::NotOptions;
      hint = " (options must come before WorldBegin)";
      break;
    case Category::Primitive:
      code = ErrorCode::NotPrims;
      hint = " (geometry belongs between WorldBegin and WorldEnd or in an object definition)";
      break;
    case Category::Attribute: code = ErrorCode::NotAttribs; break;
    case Category::Block: code = ErrorCode::Nesting; break;
    default: break;
  }
  error_req(std::string("not allowed ") + where + hint, code);
  return false;
}

bool Parser::Impl::push_block(BlockKind kind, bool attrs, bool options) {
  constexpr size_t kMaxBlockDepth = 10000;
  if (blocks.size() >= kMaxBlockDepth) {
    error_req("blocks nested deeper than " + std::to_string(kMaxBlockDepth) + " levels",
              ErrorCode::Limit);
    return false;
  }
  Block b;
  b.kind = kind;
  b.loc = req_loc;
  b.restores_attributes = attrs;
  if (attrs) b.saved_attr = attr;
  b.restores_options = options;
  if (options) b.saved_opt = opt;
  if (input && lex) {
    b.data = input->data;
    b.offset = size_t(lex->buffer().data() - input->data->data()) + req_offset;
  }
  blocks.push_back(std::move(b));
  return true;
}

void Parser::Impl::close_block_on_target(const Block& b, const SourceLoc& loc) {
  switch (b.kind) {
    case BlockKind::Frame: target.frame_end(loc); break;
    case BlockKind::World: target.world_end(loc); break;
    case BlockKind::Attribute: target.attribute_end(loc); break;
    case BlockKind::Transform: target.transform_end(loc); break;
    case BlockKind::Solid: target.solid_end(loc); break;
    case BlockKind::Object: target.object_end(loc); break;
    case BlockKind::Motion:
      motion.active = false;
      target.motion_end(loc);
      break;
    case BlockKind::Resource: target.resource_end(loc); break;
    case BlockKind::Archive: target.archive_end(loc); break;
  }
}

bool Parser::Impl::pop_block(BlockKind kind, const char* begin_name) {
  auto it = std::find_if(blocks.rbegin(), blocks.rend(),
                         [&](const Block& b) { return b.kind == kind; });
  if (it == blocks.rend()) {
    error_plain(req_name() + " without a matching " + begin_name, ErrorCode::Nesting);
    return false;
  }
  // Close the blocks opened inside it (each one an error), innermost first.
  while (blocks.back().kind != kind) {
    Block inner = std::move(blocks.back());
    blocks.pop_back();
    std::string where = std::string(inner.loc.file) + ":" + std::to_string(inner.loc.line) +
                        ":" + std::to_string(inner.loc.col);
    error_plain(std::string(block_begin_name(inner.kind)) + " at " + where +
                    " is not closed before " + req_name(),
                ErrorCode::Nesting);
    if (inner.restores_attributes) attr = std::move(inner.saved_attr);
    if (inner.restores_options) opt = std::move(inner.saved_opt);
    close_block_on_target(inner, req_loc);
  }
  Block b = std::move(blocks.back());
  blocks.pop_back();
  if (b.restores_attributes) attr = std::move(b.saved_attr);
  if (b.restores_options) opt = std::move(b.saved_opt);
  return true;
}

// ---- archives ----

std::string Parser::Impl::resolve_archive(const std::string& name) const {
  return find_archive(name, opt.archive_path_set ? opt.archive_path : opts.archive_search_path,
                      input ? std::string_view(input->dir) : std::string_view());
}

void Parser::Impl::read_archive(const std::string& name) {
  SourceLoc loc = req_loc;
  if (inputs.size() > opts.max_archive_depth) {
    error_req("archives nested deeper than " + std::to_string(opts.max_archive_depth) +
                  " levels (reading '" + name + "')",
              ErrorCode::Limit);
    return;
  }
  auto inline_it = inline_archives.find(name);
  if (inline_it != inline_archives.end()) {
    std::string key = "@" + name;
    for (const auto& in : inputs)
      if (in->key == key) {
        error_req("archive '" + name + "' reads itself (cycle)", ErrorCode::Nesting);
        return;
      }
    InlineArchive a = inline_it->second;  // copy: the map may change while it runs
    target.archive_enter(loc, name, "");
    run_buffer(a.data, a.begin, a.end, a.file, input ? input->dir : std::string(), key, a.line,
               a.col);
    target.archive_leave(loc, name);
    return;
  }
  std::string path = resolve_archive(name);
  if (path.empty()) {
    error_req("cannot find archive '" + name + "'", ErrorCode::NoFile);
    return;
  }
  std::error_code ec;
  std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (ec) key = path;
  for (const auto& in : inputs)
    if (in->key == key) {
      error_req("archive '" + name + "' is already being read (ReadArchive cycle)",
                ErrorCode::Nesting);
      return;
    }
  std::string data, err;
  if (!buffy::read_file(path, &data, &err, opts.max_file_bytes)) {
    error_req(err, ErrorCode::NoFile);
    return;
  }
  if (is_gzip(data)) {
    std::string plain;
    if (!gunzip(data, opts.max_file_bytes, &plain, &err)) {
      error_req("'" + path + "': " + err, ErrorCode::BadFile);
      return;
    }
    data = std::move(plain);
  }
  auto shared = std::make_shared<const std::string>(std::move(data));
  std::string dir = std::filesystem::path(path).parent_path().string();
  target.archive_enter(loc, name, path);
  run_buffer(shared, 0, shared->size(), intern_file_name(path), dir, key, 1, 1);
  target.archive_leave(loc, name);
}

void Parser::Impl::record_inline_archive(std::string name) {
  // The body runs from the next token to the matching ArchiveEnd; it is replayed by ReadArchive.
  Token& first = lex->peek();
  InlineArchive a;
  a.data = input->data;
  size_t base = size_t(lex->buffer().data() - input->data->data());
  a.begin = base + first.offset;
  a.file = input->file;
  a.line = first.line;
  a.col = first.col;
  int depth = 0;
  size_t count = 0;
  for (;;) {
    Token& t = lex->next();
    if (t.kind == TokKind::End) {
      error_req("'" + name + "' has no ArchiveEnd", ErrorCode::Nesting);
      lex->structure_comments.clear();
      return;
    }
    ++count;
    if (t.kind != TokKind::Request) continue;
    if (t.name == "ArchiveBegin") ++depth;
    if (t.name == "ArchiveEnd" && depth-- == 0) {
      a.end = base + t.offset;
      break;
    }
  }
  lex->structure_comments.clear();
  if (!expect_no_args()) return;
  inline_archives[name] = std::move(a);
}

// ---- public API ----

std::string find_archive(std::string_view name, const std::vector<std::string>& search_path,
                         std::string_view including_dir) {
  namespace fs = std::filesystem;
  std::string n(name);
  std::replace(n.begin(), n.end(), '\\', '/');
  if (n.empty()) return {};
  std::error_code ec;
  std::vector<std::string> spellings{n};
  constexpr std::string_view kExt = ".rib";
  if (n.size() > kExt.size() && n.compare(n.size() - kExt.size(), kExt.size(), kExt) == 0)
    spellings.push_back(n.substr(0, n.size() - kExt.size()));
  else spellings.push_back(n + std::string(kExt));
  auto try_in = [&](const fs::path& dir) -> std::string {
    for (const std::string& s : spellings) {
      fs::path candidate = dir.empty() ? fs::path(s) : dir / s;
      if (fs::is_regular_file(candidate, ec)) return candidate.string();
    }
    return {};
  };
  if (fs::path(n).is_absolute()) return try_in(fs::path());
  fs::path base(including_dir);
  for (const std::string& entry : search_path) {
    fs::path d(entry);
    if (d.is_relative() && !base.empty()) d = base / d;
    if (std::string found = try_in(d); !found.empty()) return found;
  }
  if (std::string found = try_in(base); !found.empty()) return found;
  return base.empty() ? std::string() : try_in(fs::path());
}

std::vector<std::string> expand_search_path(std::string_view value,
                                            const std::vector<std::string>& previous,
                                            const std::vector<std::string>& standard) {
  std::string v(value);
  std::replace(v.begin(), v.end(), '\\', '/');
  std::vector<std::string> path;
  size_t i = 0;
  while (i <= v.size()) {
    size_t end = v.find_first_of(":;", i);
    // A Windows drive letter ("C:/shaders") is not a separator.
    if (end == i + 1 && v[end] == ':' && std::isalpha(static_cast<unsigned char>(v[i])) &&
        end + 1 < v.size() && v[end + 1] == '/')
      end = v.find_first_of(":;", end + 1);
    if (end == std::string::npos) end = v.size();
    std::string entry = v.substr(i, end - i);
    if (entry == "&") path.insert(path.end(), previous.begin(), previous.end());
    else if (entry == "@") path.insert(path.end(), standard.begin(), standard.end());
    else if (!entry.empty()) path.push_back(std::move(entry));
    i = end + 1;
  }
  return path;
}

Parser::Parser(RiTarget& target, DiagnosticSink& sink, ParseOptions options)
    : impl_(std::make_unique<Impl>(target, sink, std::move(options))) {}

Parser::~Parser() = default;

bool Parser::parse_string(std::string_view text, std::string_view name) {
  size_t before = impl_->errors;
  std::string_view file = intern_file_name(name);
  std::shared_ptr<const std::string> data;
  if (detail::is_gzip(text)) {
    std::string plain, err;
    if (!detail::gunzip(text, impl_->opts.max_file_bytes, &plain, &err)) {
      impl_->report(Severity::Error, ErrorCode::BadFile, SourceLoc{file, 0, 0}, 0, err);
      return false;
    }
    data = std::make_shared<const std::string>(std::move(plain));
  } else {
    if (text.size() > impl_->opts.max_file_bytes) {
      impl_->report(Severity::Error, ErrorCode::Limit, SourceLoc{file, 0, 0}, 0,
                    "input exceeds the size limit");
      return false;
    }
    data = std::make_shared<const std::string>(text);
  }
  std::string dir = std::filesystem::path(std::string(name)).parent_path().string();
  impl_->run_buffer(data, 0, data->size(), file, dir, "string:" + std::string(name), 1, 1);
  return impl_->errors == before;
}

bool Parser::parse_file(const std::string& path) {
  size_t before = impl_->errors;
  std::string_view file = intern_file_name(path);
  std::string data, err;
  if (!buffy::read_file(path, &data, &err, impl_->opts.max_file_bytes)) {
    impl_->report(Severity::Error, ErrorCode::NoFile, SourceLoc{file, 0, 0}, 0, err);
    return false;
  }
  if (detail::is_gzip(data)) {
    std::string plain;
    if (!detail::gunzip(data, impl_->opts.max_file_bytes, &plain, &err)) {
      impl_->report(Severity::Error, ErrorCode::BadFile, SourceLoc{file, 0, 0}, 0, err);
      return false;
    }
    data = std::move(plain);
  }
  auto shared = std::make_shared<const std::string>(std::move(data));
  std::error_code ec;
  std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (ec) key = path;
  std::string dir = std::filesystem::path(path).parent_path().string();
  impl_->run_buffer(shared, 0, shared->size(), file, dir, key, 1, 1);
  return impl_->errors == before;
}

bool Parser::finish() {
  Impl& p = *impl_;
  if (!p.aborted) {
    for (const auto& c : p.conditionals)
      p.report(Severity::Error, ErrorCode::Nesting, c.loc, 0, "IfBegin without IfEnd");
    p.conditionals.clear();
    while (!p.blocks.empty()) {
      Block b = std::move(p.blocks.back());
      p.blocks.pop_back();
      p.report(Severity::Error, ErrorCode::Nesting, b.loc, b.offset,
               std::string(block_begin_name(b.kind)) + " without " +
                   std::string(block_end_name(b.kind)) + " at end of input",
               b.data ? std::string_view(*b.data) : std::string_view());
      p.close_block_on_target(b, b.loc);
    }
  }
  return p.errors == 0;
}

size_t Parser::error_count() const { return impl_->errors; }
size_t Parser::warning_count() const { return impl_->warnings; }

bool parse_file(const std::string& path, RiTarget& target, DiagnosticSink& sink,
                const ParseOptions& options) {
  Parser p(target, sink, options);
  p.parse_file(path);
  return p.finish();
}

bool parse_string(std::string_view text, std::string_view name, RiTarget& target,
                  DiagnosticSink& sink, const ParseOptions& options) {
  Parser p(target, sink, options);
  p.parse_string(text, name);
  return p.finish();
}

}  // namespace ribparse
