// The public Compiler: wires SourceManager -> Preprocessor -> Parser -> lower_shader ->
// write_slc for one compilation, collecting diagnostics into the Result.
#include "giles/compiler.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "diag_engine.h"
#include "ir.h"
#include "lower.h"
#include "parser.h"
#include "preprocessor.h"

namespace giles {

namespace {

std::string join(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (const auto& d : ds) s += format_diagnostic(d);
  return s;
}

std::vector<Token> all_tokens(Preprocessor& pp) {
  std::vector<Token> toks;
  for (;;) {
    Token t = pp.next();
    bool eof = t.kind == TokKind::Eof;
    toks.push_back(std::move(t));
    if (eof) break;
  }
  return toks;
}

Result compile_from(Preprocessor& pp, SourceManager& sm, DiagEngine& diags) {
  Result r;
  std::vector<Token> toks = all_tokens(pp);
  TranslationUnit tu = parse(std::move(toks), diags);
  for (const auto& item : tu.items)
    if (item->is_shader && r.shader_name.empty()) r.shader_name = item->name;
  if (diags.error_count() == 0) {
    Program prog;
    if (lower_shader(tu, diags, prog) && diags.error_count() == 0) {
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
  return compile_from(pp, sm, diags);
}

Result Compiler::compile_buffer(std::string_view source, std::string_view name) const {
  SourceManager sm;
  DiagEngine diags(sm, options_);
  Preprocessor pp(sm, diags, options_);
  pp.enter_buffer(std::string(source), std::string(name));
  return compile_from(pp, sm, diags);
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

// ---- reading a .slc symbol table (for --info and conditions) ----

namespace {

// Splits a .slc line into tokens (strings kept quoted); comments dropped.
std::vector<std::string> slc_tokens(const std::string& line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    char c = line[i];
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') break;
    std::string tok;
    if (c == '"') {
      tok += c;
      ++i;
      while (i < line.size() && line[i] != '"') {
        if (line[i] == '\\' && i + 1 < line.size()) tok += line[i++];
        tok += line[i++];
      }
      tok += '"';
      ++i;
    } else {
      while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') tok += line[i++];
    }
    out.push_back(tok);
  }
  return out;
}

bool parse_base(const std::string& s, Type& t) {
  std::string b = s;
  t.array = -1;
  size_t lb = s.find('[');
  if (lb != std::string::npos) {
    b = s.substr(0, lb);
    t.array = std::atoi(s.c_str() + lb + 1);
    if (t.array <= 0) return false;
  }
  return parse_type_keyword(b, t.base) && t.base != Base::Void;
}

struct SlcSymbol {
  SymKind kind;
  bool output = false;
  bool varying = false;
  Type type;
  std::string name;
  std::vector<std::string> values;
  std::string line;
  int lineno = 0;
};

bool read_symbols(std::string_view slc, std::string& kind, std::string& name,
                  std::vector<SlcSymbol>& syms, std::vector<std::string>& init_params,
                  std::string& problem, int& problem_line) {
  std::istringstream in{std::string(slc)};
  std::string line;
  int n = 0;
  bool in_code = false;
  while (std::getline(in, line)) {
    ++n;
    auto t = slc_tokens(line);
    if (t.empty()) continue;
    if (n == 1 || (kind.empty() && t[0] == "SLC")) {
      if (t.size() != 2 || t[0] != "SLC" || t[1] != "1") {
        problem = "not a .slc file (expected 'SLC 1')";
        problem_line = n;
        return false;
      }
      kind = "?";
      continue;
    }
    if (kind == "?") {
      if (t.size() != 2 && !(t.size() == 3 && t[2] == "dtime")) {
        problem = "expected '<shadertype> <name> [dtime]'";
        problem_line = n;
        return false;
      }
      kind = t[0];
      name = t[1];
      continue;
    }
    if (t[0] == ".code") {
      in_code = true;
      continue;
    }
    if (in_code) {
      if (t[0] == ".init" && t.size() == 2) init_params.push_back(t[1]);
      continue;
    }
    SlcSymbol s;
    s.line = line;
    s.lineno = n;
    size_t k = 0;
    const std::string& kw = t[k++];
    if (kw == "param") s.kind = SymKind::Param;
    else if (kw == "global") s.kind = SymKind::Global;
    else if (kw == "local") s.kind = SymKind::Local;
    else if (kw == "temp") s.kind = SymKind::Temp;
    else if (kw == "const") s.kind = SymKind::Const;
    else {
      problem = "unknown symbol kind '" + kw + "'";
      problem_line = n;
      return false;
    }
    if (k < t.size() && t[k] == "output") {
      s.output = true;
      ++k;
    }
    if (k + 3 > t.size() || (t[k] != "uniform" && t[k] != "varying") || !parse_base(t[k + 1], s.type)) {
      problem = "malformed symbol line";
      problem_line = n;
      return false;
    }
    s.varying = t[k] == "varying";
    s.name = t[k + 2];
    s.values.assign(t.begin() + static_cast<long>(k + 3), t.end());
    syms.push_back(std::move(s));
  }
  if (kind.empty() || kind == "?") {
    problem = "not a .slc file (expected 'SLC 1')";
    problem_line = 1;
    return false;
  }
  return true;
}

Diagnostic slc_error(const std::string& msg, int line) {
  Diagnostic d;
  d.loc.file = buffy::intern_file_name("<slc>");
  d.loc.line = line;
  d.loc.col = 1;
  d.message = msg;
  return d;
}

}  // namespace

bool read_shader_info(std::string_view slc, ShaderInfo& out, std::vector<Diagnostic>& diags) {
  std::vector<SlcSymbol> syms;
  std::vector<std::string> inits;
  std::string problem;
  int pl = 0;
  out = ShaderInfo{};
  if (!read_symbols(slc, out.type, out.name, syms, inits, problem, pl)) {
    diags.push_back(slc_error(problem, pl));
    return false;
  }
  for (const auto& s : syms) {
    if (s.kind != SymKind::Param) continue;
    ParamInfo p;
    p.name = s.name;
    p.type = base_name(s.type.base);
    if (s.type.array > 0) p.type += "[" + std::to_string(s.type.array) + "]";
    p.storage = s.varying ? "varying" : "uniform";
    p.output = s.output;
    bool computed = std::find(inits.begin(), inits.end(), s.name) != inits.end();
    if (computed) {
      p.default_value = "<expr>";
    } else {
      std::string v;
      for (const auto& x : s.values) v += (v.empty() ? "" : " ") + x;
      if (s.values.size() > 1) v = (s.type.is_array() ? "{" : "(") + v + (s.type.is_array() ? "}" : ")");
      p.default_value = v;
    }
    out.params.push_back(std::move(p));
  }
  return true;
}

std::string format_shader_info(const ShaderInfo& info) {
  std::string s = info.type + " \"" + info.name + "\"\n";
  for (const auto& p : info.params) {
    s += "    \"" + p.name + "\" \"" + (p.output ? "output " : "") + p.storage + " " + p.type + "\"\n";
    s += "\t\tDefault value: " + p.default_value + "\n";
  }
  return s;
}

ExpressionResult Compiler::compile_expression(std::string_view shader_slc, std::string_view expression,
                                              const std::vector<std::pair<std::string, std::string>>& names) const {
  return compile_debug_expression(shader_slc, expression, names, false);
}

ExpressionResult Compiler::compile_watch(std::string_view shader_slc, std::string_view expression,
                                         const std::vector<std::pair<std::string, std::string>>& names) const {
  return compile_debug_expression(shader_slc, expression, names, true);
}

ExpressionResult Compiler::compile_debug_expression(std::string_view shader_slc, std::string_view expression,
                                                    const std::vector<std::pair<std::string, std::string>>& names,
                                                    bool as_value) const {
  ExpressionResult r;
  std::vector<SlcSymbol> syms;
  std::vector<std::string> inits;
  std::string kind, name, problem;
  int pl = 0;
  if (!read_symbols(shader_slc, kind, name, syms, inits, problem, pl)) {
    r.diagnostics.push_back(slc_error(problem, pl));
    return r;
  }
  std::vector<ExternalSymbol> ext;
  // A temporary or constant is read only when a source name is bound to it (a formal that shares
  // its argument's symbol). It is listed as `$bound:NAME` (a `local` the VM binds to NAME, or a
  // constant with its values) so that it cannot clash with the expression's own temporaries.
  std::vector<std::pair<std::string, std::string>> bindings = names;
  for (const auto& s : syms) {
    if (s.kind == SymKind::Temp || s.kind == SymKind::Const) {
      const bool bound = std::any_of(names.begin(), names.end(), [&](const auto& n) { return n.second == s.name; });
      if (!bound) continue;
      ExternalSymbol e;
      e.name = "$bound:" + s.name;
      e.kind = s.kind == SymKind::Const ? SymKind::Const : SymKind::Local;
      e.type = s.type;
      e.varying = s.varying;
      e.line = std::string(s.kind == SymKind::Const ? "const" : "local") + (s.varying ? " varying " : " uniform ") +
               base_name(s.type.base) + (s.type.array > 0 ? "[" + std::to_string(s.type.array) + "]" : "") + " " + e.name;
      if (s.kind == SymKind::Const)
        for (const auto& v : s.values) e.line += " " + v;
      for (auto& b : bindings)
        if (b.second == s.name) b.second = e.name;
      ext.push_back(std::move(e));
      continue;
    }
    ExternalSymbol e;
    std::string line = s.line;
    // Copy the line without its values: the condition reads the running shader's storage.
    std::string kw = s.kind == SymKind::Param ? "param" : s.kind == SymKind::Global ? "global" : "local";
    e.line = kw + (s.output ? " output" : "") + (s.varying ? " varying " : " uniform ") +
             base_name(s.type.base) + (s.type.array > 0 ? "[" + std::to_string(s.type.array) + "]" : "") +
             " " + s.name;
    e.name = s.name;
    e.kind = s.kind;
    e.type = s.type;
    e.varying = s.varying;
    ext.push_back(std::move(e));
  }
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
