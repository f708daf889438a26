// The C ABI of slander/embed.h over slander (ShadingEngine, ShadingGrid) and giles.
// Host lights become ShaderInstances carrying a HostLight (shading_engine.h) whose illuminate()
// converts between the VM's component arrays and the host's interleaved points.
#include "slander/embed.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "buffy/read_file.h"
#include "giles/compiler.h"
#include "slander/program.h"
#include "slander/shading_engine.h"
#include "slander/shared_textures.h"

namespace {

thread_local std::string g_last_error;

void set_error(std::string text) {
  if (text.empty()) text = "error";
  if (text.back() != '\n') text += '\n';
  g_last_error = std::move(text);
}

// The host's one space; maps from the process-wide texture system.
class EmbedServices : public slander::RendererServices {
 public:
  bool space_to_current(std::string_view space, Imath::M44f& m) override {
    if (space == "current" || space == "world" || space == "camera") {
      m = Imath::M44f();
      return true;
    }
    return false;
  }
  slander::Textures* textures() override { return &slander::shared_textures(); }
};

class CallbackLight : public slander::HostLight {
 public:
  explicit CallbackLight(const slander_light& l) : l_(l) {}
  bool ambient() const override { return l_.ambient != 0; }
  void illuminate(const slander::HostLightQuery& q) const override {
    const std::size_t n = std::size_t(q.n);
    std::vector<float> P(3 * n), L(3 * n, 0.0f), Cl(3 * n, 0.0f);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) P[3 * i + c] = q.Ps[c][i];
    if (l_.fn) l_.fn(l_.user, q.n, P.data(), L.data(), Cl.data(), q.lit);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        q.L[c][i] = L[3 * i + c];
        q.Cl[c][i] = Cl[3 * i + c];
      }
  }

 private:
  slander_light l_;
};

std::vector<const char*> paths_of(const char* const* p) {
  std::vector<const char*> v;
  if (p)
    for (; *p; ++p) v.push_back(*p);
  return v;
}

bool ends_with(const std::string& s, const char* suffix) {
  std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

struct slander_shader {
  std::shared_ptr<const slander::Program> prog;
  std::unique_ptr<slander::ShaderInstance> inst;
  slander::CollectingSink sink;
  EmbedServices services;
  std::unique_ptr<slander::ShadingEngine> engine;
  std::vector<std::string> param_types;
  std::string type;
};

struct slander_grid {
  std::unique_ptr<slander::ShadingGrid> g;
  std::map<std::string, std::pair<int, std::vector<float>>, std::less<>> outputs;  // SoA
};

namespace {

slander_shader* make_shader(const std::string& slc, const std::string& name) {
  auto s = std::make_unique<slander_shader>();
  s->prog = slander::load_slc_text(slc, name, s->sink);
  if (!s->prog) {
    set_error(s->sink.text());
    return nullptr;
  }
  s->sink.diagnostics.clear();
  s->inst = std::make_unique<slander::ShaderInstance>(s->prog);
  s->engine = std::make_unique<slander::ShadingEngine>(&s->services, &s->sink);
  for (int p : s->prog->parameters()) s->param_types.push_back(slander::type_name(s->prog->symbols()[p].type));
  s->type = std::string(slander::shader_type_name(s->prog->type()));
  return s.release();
}

slander_shader* from_giles(const giles::Result& r, const std::string& name) {
  if (!r.ok) {
    set_error(r.diagnostics_text());
    return nullptr;
  }
  if (r.no_shader) {
    set_error(name + ": error: the source defines no shader");
    return nullptr;
  }
  return make_shader(r.slc, name);
}

giles::Options giles_options(const char* const* include_paths) {
  giles::Options o;
  for (const char* p : paths_of(include_paths)) o.include_paths.emplace_back(p);
  return o;
}

const slander::Symbol* param_symbol(const slander_shader* s, const char* name) {
  if (!s || !name) return nullptr;
  int i = s->prog->find_symbol(name);
  if (i < 0 || s->prog->symbols()[i].kind != slander::SymKind::Param) return nullptr;
  return &s->prog->symbols()[i];
}

}  // namespace

extern "C" {

const char* slander_last_error(void) { return g_last_error.c_str(); }

slander_shader* slander_shader_load(const char* path, const char* const* include_paths) {
  if (!path) {
    set_error("slander_shader_load: no path");
    return nullptr;
  }
  std::string p(path);
  if (ends_with(p, ".sl")) return from_giles(giles::Compiler(giles_options(include_paths)).compile(p), p);
  std::string text, error;
  if (!buffy::read_file(p, &text, &error)) {
    set_error(p + ": error: " + error);
    return nullptr;
  }
  return make_shader(text, p);
}

slander_shader* slander_shader_compile(const char* source, const char* name, const char* const* include_paths) {
  std::string n = name ? name : "<source>";
  return from_giles(giles::Compiler(giles_options(include_paths)).compile_buffer(source ? source : "", n), n);
}

slander_shader* slander_shader_load_slc(const char* slc_text, const char* name) {
  return make_shader(slc_text ? slc_text : "", name ? name : "<slc>");
}

void slander_shader_free(slander_shader* shader) { delete shader; }

const char* slander_shader_name(const slander_shader* s) { return s ? s->prog->name().c_str() : ""; }
const char* slander_shader_type(const slander_shader* s) { return s ? s->type.c_str() : ""; }
int slander_shader_param_count(const slander_shader* s) { return s ? int(s->prog->parameters().size()) : 0; }
const char* slander_shader_param_name(const slander_shader* s, int i) {
  if (!s || i < 0 || i >= slander_shader_param_count(s)) return nullptr;
  return s->prog->symbols()[s->prog->parameters()[i]].name.c_str();
}
const char* slander_shader_param_type(const slander_shader* s, int i) {
  if (!s || i < 0 || i >= slander_shader_param_count(s)) return nullptr;
  return s->param_types[i].c_str();
}
int slander_shader_param_is_output(const slander_shader* s, int i) {
  if (!s || i < 0 || i >= slander_shader_param_count(s)) return -1;
  return s->prog->symbols()[s->prog->parameters()[i]].output ? 1 : 0;
}

int slander_shader_set_float(slander_shader* s, const char* name, const float* values, int count) {
  const slander::Symbol* sy = param_symbol(s, name);
  if (!sy || sy->type.base == slander::BaseType::String) {
    set_error(std::string("slander_shader_set_float: no numeric parameter '") + (name ? name : "") + "'");
    return -1;
  }
  const int want = sy->type.ncomp() * sy->type.elements();
  if (!values || (count != want && count != 1)) {
    set_error(std::string("slander_shader_set_float: '") + name + "' (" + slander::type_name(sy->type) +
              ") wants " + std::to_string(want) + " float(s), got " + std::to_string(count));
    return -1;
  }
  slander::ParamValue pv;
  pv.name = name;
  pv.type = sy->type;
  if (count == 1) pv.floats.assign(std::size_t(want), values[0]);
  else pv.floats.assign(values, values + want);
  s->inst->set_param(std::move(pv));
  return 0;
}

int slander_shader_set_string(slander_shader* s, const char* name, const char* value) {
  const slander::Symbol* sy = param_symbol(s, name);
  if (!sy || sy->type.base != slander::BaseType::String || !value) {
    set_error(std::string("slander_shader_set_string: no string parameter '") + (name ? name : "") + "'");
    return -1;
  }
  slander::ParamValue pv;
  pv.name = name;
  pv.type = sy->type;
  pv.strings.assign(std::size_t(sy->type.elements()), value);
  s->inst->set_param(std::move(pv));
  return 0;
}

void slander_shader_set_texture_path(slander_shader* s, const char* path) {
  if (s) slander::shared_textures().set_search_path(path ? path : "");
}

void slander_shader_set_budget(slander_shader* s, unsigned long long n) {
  if (s) s->engine->set_instruction_budget(n);
}

slander_grid* slander_grid_new(int nu, int nv) {
  if (nu < 1 || nv < 1 || nu > 65536 || nv > 65536 || static_cast<long long>(nu) * nv > (1ll << 26)) {
    set_error("slander_grid_new: nu and nv must be in 1..65536 (at most 2^26 points)");
    return nullptr;
  }
  auto* g = new slander_grid;
  g->g = std::make_unique<slander::ShadingGrid>(nu, nv);
  return g;
}

void slander_grid_free(slander_grid* g) { delete g; }
int slander_grid_points(const slander_grid* g) { return g ? g->g->npoints() : 0; }

int slander_grid_set(slander_grid* g, const char* name, const float* values) {
  std::optional<slander::Global> gl;
  if (g && name) gl = slander::global_from_name(name);
  if (!gl || !values) {
    set_error(std::string("slander_grid_set: no global '") + (name ? name : "") + "'");
    return -1;
  }
  const int nc = slander::TypeSpec{slander::global_type(*gl), 0}.ncomp();
  const int n = slander::global_varying(*gl) ? g->g->npoints() : 1;
  for (int c = 0; c < nc; ++c) {
    float* d = g->g->comp(*gl, c);
    for (int i = 0; i < n; ++i) d[i] = values[std::size_t(i) * nc + c];
  }
  return nc;
}

int slander_grid_set_varying(slander_grid* g, const char* name, const char* type, const float* values) {
  const slander::BaseType base = type ? slander::base_from_name(type).value_or(slander::BaseType::Void)
                                     : slander::BaseType::Void;
  if (!g || !name || !values || base == slander::BaseType::String || base == slander::BaseType::Void) {
    set_error(std::string("slander_grid_set_varying: '") + (name ? name : "") +
              "' needs a float, point, vector, normal, color or matrix type and values");
    return -1;
  }
  slander::PrimVar pv;
  pv.name = name;
  pv.type = {base, 0};
  pv.varying = true;
  const int nc = pv.type.ncomp(), n = g->g->npoints();
  pv.data.resize(std::size_t(nc) * n);
  for (int c = 0; c < nc; ++c)
    for (int i = 0; i < n; ++i) pv.data[std::size_t(c) * n + i] = values[std::size_t(i) * nc + c];
  auto& pvs = g->g->primvars;
  auto it = std::find_if(pvs.begin(), pvs.end(), [&](const slander::PrimVar& p) { return p.name == name; });
  if (it != pvs.end()) *it = std::move(pv);
  else pvs.push_back(std::move(pv));
  return nc;
}

int slander_grid_get(const slander_grid* g, const char* name, float* out) {
  if (!g || !name) return -1;
  const int n = g->g->npoints();
  if (auto it = g->outputs.find(std::string_view(name)); it != g->outputs.end()) {
    const int nc = it->second.first;
    if (out)
      for (int c = 0; c < nc; ++c)
        for (int i = 0; i < n; ++i) out[std::size_t(i) * nc + c] = it->second.second[std::size_t(c) * n + i];
    return nc;
  }
  auto gl = slander::global_from_name(name);
  if (!gl) {
    set_error(std::string("slander_grid_get: no global or output '") + name + "'");
    return -1;
  }
  const int nc = slander::TypeSpec{slander::global_type(*gl), 0}.ncomp();
  const bool varying = slander::global_varying(*gl);
  if (out)
    for (int c = 0; c < nc; ++c) {
      const float* d = g->g->comp(*gl, c);
      for (int i = 0; i < n; ++i) out[std::size_t(i) * nc + c] = d[varying ? i : 0];
    }
  return nc;
}

int slander_run(slander_shader* s, slander_grid* g, const slander_light* lights, int nlights) {
  if (!s || !g) {
    set_error("slander_run: no shader or grid");
    return -1;
  }
  s->sink.diagnostics.clear();
  g->outputs.clear();
  std::vector<std::unique_ptr<slander::ShaderInstance>> light_insts;
  slander::ShaderGroup group;
  for (int i = 0; i < nlights && lights; ++i) {
    auto li = std::make_unique<slander::ShaderInstance>(nullptr);
    li->host_light = std::make_shared<CallbackLight>(lights[i]);
    group.lights.push_back(li.get());
    light_insts.push_back(std::move(li));
  }
  slander::ShadingEngine& e = *s->engine;
  slander::ShadingGrid& grid = *g->g;
  slander::DiagnosticSink* previous_sink = slander::set_thread_texture_sink(&s->sink);
  const slander::ShaderType type = s->prog->type();
  bool ok = false;
  switch (type) {
    case slander::ShaderType::Surface:
      group.surface = s->inst.get();
      ok = e.run_surface(grid, group);
      break;
    case slander::ShaderType::Displacement:
      group.displacement = s->inst.get();
      ok = e.run_displacement(grid, group);
      break;
    case slander::ShaderType::Volume:
      group.atmosphere = s->inst.get();
      ok = e.run_atmosphere(grid, group);
      break;
    case slander::ShaderType::Imager:
      ok = e.run_imager(grid, *s->inst);
      break;
    case slander::ShaderType::Light:
      ok = e.run_light(grid, *s->inst);
      break;
  }
  if (type != slander::ShaderType::Light)
    for (int p : s->prog->parameters()) {
      const slander::Symbol& sy = s->prog->symbols()[p];
      if (!sy.output || sy.type.base == slander::BaseType::String || sy.type.is_array()) continue;
      std::vector<float> v(std::size_t(sy.type.ncomp()) * grid.npoints());
      if (e.read_parameter(type, sy.name, grid, sy.type.ncomp(), v.data()))
        g->outputs[sy.name] = {sy.type.ncomp(), std::move(v)};
    }
  slander::set_thread_texture_sink(previous_sink);
  if (!ok) {
    set_error(s->sink.text());
    return -1;
  }
  return 0;
}

}  // extern "C"
