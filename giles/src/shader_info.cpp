// Shader parameter summaries (giles --info, sloinfo-style) from .slc text, read through slander's
// loader: the same validation the renderer applies, and the one .slc reader in Buffy.
#include <charconv>

#include "giles/compiler.h"
#include "slander/slc_text.h"
#include "slc_symbols.h"

namespace giles {

std::string slc_number(float v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string slc_values(const slander::Symbol& s) {
  std::string v;
  for (const auto& x : s.strings) v += (v.empty() ? "" : " ") + slander::slc_quote(x);
  for (float f : s.values) v += (v.empty() ? "" : " ") + slc_number(f);
  return v;
}

Type giles_type(const slander::TypeSpec& t) {
  Type g;
  switch (t.base) {
    case slander::BaseType::Float: g.base = Base::Float; break;
    case slander::BaseType::Point: g.base = Base::Point; break;
    case slander::BaseType::Vector: g.base = Base::Vector; break;
    case slander::BaseType::Normal: g.base = Base::Normal; break;
    case slander::BaseType::Color: g.base = Base::Color; break;
    case slander::BaseType::Matrix: g.base = Base::Matrix; break;
    case slander::BaseType::String: g.base = Base::String; break;
    case slander::BaseType::Void: g.base = Base::Void; break;
  }
  g.array = t.is_array() ? t.array_len : -1;
  return g;
}

namespace {

std::string default_text(const slander::Symbol& s) {
  if (s.init_begin >= 0) return "<expr>";
  const size_t parts = s.strings.size() + s.values.size();
  std::string v = slc_values(s);
  if (parts > 1) v = (s.type.is_array() ? "{" : "(") + v + (s.type.is_array() ? "}" : ")");
  return v;
}

}  // namespace

ShaderInfo shader_info(const slander::Program& prog) {
  ShaderInfo out;
  out.type = std::string(slander::shader_type_name(prog.type()));
  out.name = prog.name();
  for (int i : prog.parameters()) {
    const slander::Symbol& s = prog.symbols()[static_cast<size_t>(i)];
    ParamInfo p;
    p.name = s.name;
    p.type = slander::type_name(s.type);
    p.storage = s.varying ? "varying" : "uniform";
    p.output = s.output;
    p.default_value = default_text(s);
    out.params.push_back(std::move(p));
  }
  return out;
}

bool read_shader_info(std::string_view slc, std::string_view name, ShaderInfo& out, DiagnosticSink& sink) {
  auto prog = slander::load_slc_text(slc, name, sink);
  if (!prog) return false;
  out = shader_info(*prog);
  return true;
}

bool read_shader_info(std::string_view slc, ShaderInfo& out, std::vector<Diagnostic>& diags) {
  CollectingSink sink;
  const bool ok = read_shader_info(slc, "<slc>", out, sink);
  diags.insert(diags.end(), sink.diagnostics.begin(), sink.diagnostics.end());
  return ok;
}

std::string format_shader_info(const ShaderInfo& info) {
  std::string s = info.type + " \"" + info.name + "\"\n";
  for (const auto& p : info.params) {
    s += "    \"" + p.name + "\" \"" + (p.output ? "output " : "") + p.storage + " " + p.type + "\"\n";
    s += "\t\tDefault value: " + p.default_value + "\n";
  }
  return s;
}

}  // namespace giles
