// The public Compiler: wires SourceManager -> Preprocessor -> Parser -> lower_shader ->
// write_slc for one compilation, collecting diagnostics into the Result.
#include "giles/compiler.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "diag_engine.h"
#include "ir.h"
#include "lower.h"
#include "parser.h"
#include "preprocessor.h"
#include "slander/program.h"
#include "slc_symbols.h"

namespace giles {

namespace {

std::string join(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (const auto& d : ds) s += format_diagnostic(d);
  return s;
}

std::vector<Token> all_tokens(Preprocessor& pp) {
  std::vector<Token> toks;
  toks.reserve(1024);
  for (;;) {
    Token t = pp.next();
    bool eof = t.kind == TokKind::Eof;
    toks.push_back(std::move(t));
    if (eof) break;
  }
  return toks;
}

Result compile_from(Preprocessor& pp, SourceManager& sm, DiagEngine& diags, const Options& options) {
  Result r;
  std::vector<Token> toks = all_tokens(pp);
  TranslationUnit tu = parse(std::move(toks), diags);
  for (const auto& item : tu.items)
    if (item->is_shader && r.shader_name.empty()) r.shader_name = item->name;
  if (diags.error_count() == 0) {
    Program prog;
    if (lower_shader(tu, diags, prog, options.max_instructions) && diags.error_count() == 0) {
      std::string text;
      if (prog.shader_kind.empty()) r.no_shader = true;
      else if (write_slc(prog, sm, diags, text)) r.slc = std::move(text);
    }
  }
  r.ok = diags.error_count() == 0 && (!r.slc.empty() || r.no_shader);
  if (!r.ok) r.slc.clear();
  r.diagnostics = std::move(diags.diagnostics());
  return r;
}

}  // namespace

std::string Result::diagnostics_text() const { return join(diagnostics); }
std::string ExpressionResult::diagnostics_text() const { return join(diagnostics); }

std::string standard_include_dir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::vector<fs::path> candidates;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      fs::path bin = exe.parent_path();
      candidates.push_back(bin / "../share/buffy/shaders/include");  // installed
      candidates.push_back(bin / "../../scenes/shaders/include");    // <checkout>/build/bin
      candidates.push_back(bin / "../scenes/shaders/include");
    }
#ifdef BUFFY_SHADER_INCLUDE_DIR
    candidates.push_back(BUFFY_SHADER_INCLUDE_DIR);  // the source tree giles was built from
#endif
    for (const fs::path& c : candidates)
      if (fs::is_regular_file(c / "noises.h", ec)) return fs::weakly_canonical(c, ec).string();
    return std::string();
  }();
  return dir;
}

Compiler::Compiler(Options options) : options_(std::move(options)) {
  if (!options_.standard_includes) return;
  if (const char* env = std::getenv("BUFFY_SHADER_INCLUDE")) {
    std::string s = env;
    for (size_t b = 0; b <= s.size();) {
      size_t e = s.find(':', b);
      if (e == std::string::npos) e = s.size();
      if (e > b) options_.include_paths.push_back(s.substr(b, e - b));
      b = e + 1;
    }
  }
  std::string std_dir = standard_include_dir();
  if (!std_dir.empty()) options_.include_paths.push_back(std_dir);
}

Result Compiler::compile(const std::string& path) const {
  SourceManager sm;
  DiagEngine diags(sm, options_);
  Preprocessor pp(sm, diags, options_);
  if (!pp.enter_file(path)) {
    Result r;
    r.diagnostics = std::move(diags.diagnostics());
    return r;
  }
  return compile_from(pp, sm, diags, options_);
}

Result Compiler::compile_buffer(std::string_view source, std::string_view name) const {
  SourceManager sm;
  DiagEngine diags(sm, options_);
  Preprocessor pp(sm, diags, options_);
  pp.enter_buffer(std::string(source), std::string(name));
  return compile_from(pp, sm, diags, options_);
}

Result Compiler::preprocess(const std::string& path) const {
  SourceManager sm;
  DiagEngine diags(sm, options_);
  Preprocessor pp(sm, diags, options_);
  Result r;
  if (pp.enter_file(path)) r.slc = pp.run_to_text();
  r.ok = diags.error_count() == 0;
  r.diagnostics = std::move(diags.diagnostics());
  return r;
}

Result Compiler::preprocess_buffer(std::string_view source, std::string_view name) const {
  SourceManager sm;
  DiagEngine diags(sm, options_);
  Preprocessor pp(sm, diags, options_);
  pp.enter_buffer(std::string(source), std::string(name));
  Result r;
  r.slc = pp.run_to_text();
  r.ok = diags.error_count() == 0;
  r.diagnostics = std::move(diags.diagnostics());
  return r;
}

namespace {

// The shader's symbols a debugger expression may read, from its loaded Program. Params, globals and
// locals are listed without their values (the expression reads the running shader's storage).
// A temporary or constant is read only when a source name is bound to it (a formal that shares
// its argument's symbol). It is listed as `$bound:NAME` (a `local` the VM binds to NAME, or a
// constant with its values) so that it cannot clash with the expression's own temporaries.
std::vector<ExternalSymbol> external_symbols(const slander::Program& shader, NameBindings& bindings) {
  const NameBindings names = bindings;
  std::vector<ExternalSymbol> ext;
  for (const slander::Symbol& s : shader.symbols()) {
    const bool temp = s.kind == slander::SymKind::Temp, constant = s.kind == slander::SymKind::Const;
    ExternalSymbol e;
    e.type = giles_type(s.type);
    e.varying = s.varying;
    const std::string type_text = (s.varying ? " varying " : " uniform ") + slander::type_name(s.type) + " ";
    if (temp || constant) {
      const bool bound = std::any_of(names.begin(), names.end(), [&](const auto& n) { return n.second == s.name; });
      if (!bound) continue;
      e.name = "$bound:" + s.name;
      e.kind = constant ? SymKind::Const : SymKind::Local;
      e.line = std::string(constant ? "const" : "local") + type_text + e.name;
      if (constant && (!s.values.empty() || !s.strings.empty())) e.line += " " + slc_values(s);
      for (auto& b : bindings)
        if (b.second == s.name) b.second = e.name;
      ext.push_back(std::move(e));
      continue;
    }
    e.name = s.name;
    e.kind = s.kind == slander::SymKind::Param ? SymKind::Param
             : s.kind == slander::SymKind::Global ? SymKind::Global
                                                  : SymKind::Local;
    e.line = std::string(sym_kind_name(s.kind)) + (s.output ? " output" : "") + type_text + s.name;
    ext.push_back(std::move(e));
  }
  return ext;
}

}  // namespace

ExpressionResult Compiler::compile_expression(std::string_view shader_slc, std::string_view expression,
                                              const NameBindings& names) const {
  return compile_debug_expression(shader_slc, expression, names, false);
}

ExpressionResult Compiler::compile_watch(std::string_view shader_slc, std::string_view expression,
                                         const NameBindings& names) const {
  return compile_debug_expression(shader_slc, expression, names, true);
}

ExpressionResult Compiler::compile_expression(const slander::Program& shader, std::string_view expression,
                                              const NameBindings& names) const {
  return compile_debug_expression(shader, expression, names, false);
}

ExpressionResult Compiler::compile_watch(const slander::Program& shader, std::string_view expression,
                                         const NameBindings& names) const {
  return compile_debug_expression(shader, expression, names, true);
}

ExpressionResult Compiler::compile_debug_expression(std::string_view shader_slc, std::string_view expression,
                                                    const NameBindings& names, bool as_value) const {
  CollectingSink sink;
  auto shader = slander::load_slc_text(shader_slc, "<slc>", sink);
  if (!shader) {
    ExpressionResult r;
    r.diagnostics = std::move(sink.diagnostics);
    return r;
  }
  return compile_debug_expression(*shader, expression, names, as_value);
}

ExpressionResult Compiler::compile_debug_expression(const slander::Program& shader, std::string_view expression,
                                                    const NameBindings& names, bool as_value) const {
  ExpressionResult r;
  NameBindings bindings = names;
  const std::vector<ExternalSymbol> ext = external_symbols(shader, bindings);
  const std::string kind(slander::shader_type_name(shader.type()));
  SourceManager sm;
  Options o = options_;
  o.warnings = false;
  DiagEngine diags(sm, o);
  Preprocessor pp(sm, diags, o);
  pp.enter_buffer(std::string(expression), as_value ? "<watch>" : "<condition>");
  std::vector<Token> toks = all_tokens(pp);
  ExprPtr e = diags.error_count() == 0 ? parse_expression(std::move(toks), diags) : nullptr;
  if (e && diags.error_count() == 0) {
    Program prog;
    std::string result;
    if (lower_condition(*e, kind, ext, diags, prog, result, as_value, bindings)) {
      std::string text;
      if (write_slc(prog, sm, diags, text)) {
        r.slc = std::move(text);
        r.result = result;
        r.ok = true;
      }
    }
  }
  if (diags.error_count() > 0) {
    r.ok = false;
    r.slc.clear();
  }
  r.diagnostics = std::move(diags.diagnostics());
  return r;
}

}  // namespace giles
