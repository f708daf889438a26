// giles --info through slander's loader (see slc_info.h).
#include "slc_info.h"

#include <charconv>

#include "slander/program.h"
#include "slander/slc_text.h"

namespace giles_cli {

namespace {

// The shortest text that reads back as the same float (what giles wrote for it, e.g. "0.5").
std::string number(float v) {
  if (v == 0) v = 0;  // no "-0"
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string default_text(const slander::Symbol& s) {
  if (s.init_begin >= 0) return "<expr>";
  std::vector<std::string> parts;
  for (const auto& x : s.strings) parts.push_back(slander::slc_quote(x));
  for (float v : s.values) parts.push_back(number(v));
  std::string v;
  for (const auto& p : parts) v += (v.empty() ? "" : " ") + p;
  if (parts.size() > 1) v = (s.type.is_array() ? "{" : "(") + v + (s.type.is_array() ? "}" : ")");
  return v;
}

}  // namespace

bool slc_shader_info(std::string_view slc, std::string_view name, giles::ShaderInfo& out,
                     buffy::DiagnosticSink& sink) {
  auto prog = slander::load_slc_text(slc, name, sink);
  if (!prog) return false;
  out = giles::ShaderInfo{};
  out.type = std::string(slander::shader_type_name(prog->type()));
  out.name = prog->name();
  for (int i : prog->parameters()) {
    const slander::Symbol& s = prog->symbols()[static_cast<size_t>(i)];
    giles::ParamInfo p;
    p.name = s.name;
    p.type = slander::type_name(s.type);
    p.storage = s.varying ? "varying" : "uniform";
    p.output = s.output;
    p.default_value = default_text(s);
    out.params.push_back(std::move(p));
  }
  return true;
}

}  // namespace giles_cli
