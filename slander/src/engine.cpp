// ShadingEngine: runs shader instances over grids. For each run: bind the program's symbols to
// storage (globals alias the grid's arrays), bind parameters (primitive variable > RIB value >
// init block > constant default), run main with every point active, then collect faults.
// Lights run lazily on the surface's grid (light_result) and are cached per light per grid.
#include "engine.h"

#include <algorithm>
#include <cstring>

#include "lib/color_spaces.h"
#include "lib/texture_access.h"

namespace slander {

// ---- small public types ----
ParamValue ParamValue::of_float(std::string name, float f) {
  ParamValue v;
  v.name = std::move(name);
  v.type = {BaseType::Float, 0};
  v.floats = {f};
  return v;
}
ParamValue ParamValue::of_triple(std::string name, BaseType base, float x, float y, float z) {
  ParamValue v;
  v.name = std::move(name);
  v.type = {base, 0};
  v.floats = {x, y, z};
  return v;
}
ParamValue ParamValue::of_string(std::string name, std::string s) {
  ParamValue v;
  v.name = std::move(name);
  v.type = {BaseType::String, 0};
  v.strings = {std::move(s)};
  return v;
}

ShaderInstance::ShaderInstance(std::shared_ptr<const Program> p) : program(std::move(p)) {}
void ShaderInstance::set_param(ParamValue v) {
  for (auto& p : params)
    if (p.name == v.name) {
      p = std::move(v);
      return;
    }
  params.push_back(std::move(v));
}
const ParamValue* ShaderInstance::find_param(std::string_view name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

void RendererServices::trace(const RayBatch& r, float* red, float* g, float* b, float* dist) {
  for (int i = 0; i < r.n; ++i)
    if (!r.mask || r.mask[i]) {
      if (red) red[i] = g[i] = b[i] = 0.0f;
      if (dist) dist[i] = 1e30f;
    }
}
void RendererServices::transmission(const RayBatch& r, float* red, float* g, float* b) {
  for (int i = 0; i < r.n; ++i)
    if (!r.mask || r.mask[i]) red[i] = g[i] = b[i] = 1.0f;
}
void RendererServices::occlusion(const RayBatch& r, float* out) {
  for (int i = 0; i < r.n; ++i)
    if (!r.mask || r.mask[i]) out[i] = 0.0f;
}
void RendererServices::indirectdiffuse(const RayBatch& r, float* red, float* g, float* b) {
  for (int i = 0; i < r.n; ++i)
    if (!r.mask || r.mask[i]) red[i] = g[i] = b[i] = 0.0f;
}
void RendererServices::gather(const RayBatch& r, GatherCategory, const float*, const float*, const float*,
                              std::vector<RayOutput>&, float* hit) {
  for (int i = 0; i < r.n; ++i)
    if (!r.mask || r.mask[i]) hit[i] = 0.0f;
}

Textures::Textures(DiagnosticSink* sink) {
  access_ = std::make_unique<lib::TextureAccess>([sink](std::string_view m) {
    if (!sink) return;
    Diagnostic d;
    d.severity = Severity::Warning;
    d.message = std::string(m);
    sink->report(d);
  });
}
Textures::~Textures() = default;
void Textures::set_search_path(std::string_view path) {
  access_->set_search_path(path);
}
void Textures::set_memory_limit_mb(float mb) { access_->set_memory_limit_mb(mb); }
void Textures::set_alias(std::string_view name, std::string file) { access_->set_alias(name, std::move(file)); }
float Textures::memory_limit_mb() const { return access_->memory_limit_mb(); }
lib::TextureAccess& Textures::access() { return *access_; }

namespace detail {

void report_once(Exec& x, const std::string& message, bool per_site) {
  if (!x.ctx) return;
  const std::string key = per_site ? std::to_string(x.pc) + "@" + message : message;
  for (const auto& m : x.ctx->reported)
    if (m == key) return;
  x.ctx->reported.push_back(key);
  if (!x.ctx->sink) return;
  Diagnostic d;
  d.severity = Severity::Warning;
  d.message = message;
  if (x.prog) {
    CodeLocation loc = x.prog->location(x.pc);
    if (loc.file >= 0) d.loc.file = intern_file_name(x.prog->files()[loc.file]);
    d.loc.line = loc.line;
    d.loc.col = loc.col;
  }
  x.ctx->sink->report(d);
}

bool space_to_current(Exec& x, std::string_view space, Imath::M44f& m) {
  m.makeIdentity();
  if (space == "current") return true;
  EngineCtx* c = x.ctx;
  if (space == "shader" && c && c->inst) {
    m = c->inst->shader_to_current;
    return true;
  }
  if (space == "object" && c && c->grid) {
    m = c->grid->object_to_current;
    return true;
  }
  if (c && c->services && c->services->space_to_current(space, m)) return true;
  if (space == "camera") return true;  // current is camera space
  report_once(x, "unknown coordinate system '" + std::string(space) + "' (using current)");
  m.makeIdentity();
  return false;
}

void reset_lights(std::vector<LightResult>& out, const std::vector<const ShaderInstance*>& lights) {
  std::size_t n = 0;
  for (const ShaderInstance* l : lights) n += l && l->area ? static_cast<std::size_t>(std::max(1, l->area->samples())) : 1;
  out.resize(n);
  std::size_t k = 0;
  for (const ShaderInstance* l : lights) {
    const int count = l && l->area ? std::max(1, l->area->samples()) : 1;
    for (int j = 0; j < count; ++j, ++k) {
      out[k].light = l;
      out[k].valid = false;
      out[k].area_sample = l && l->area ? j : -1;
    }
  }
}

void init_ctx(EngineCtx& ctx, ShadingEngine& e, ShadingGrid& grid, const ShaderInstance& inst,
              const ShaderGroup* group) {
  ctx.engine = &e;
  ctx.grid = &grid;
  ctx.inst = &inst;
  ctx.group = group;
  ctx.services = e.services();
  ctx.sink = &e.sink();
  ctx.lights = &e.impl().lights;
  ctx.current_light = -1;
  ctx.is_light = false;
  ctx.light_out = nullptr;
  ctx.ray_calls = 0;
  for (int k = 0; k < 5; ++k) {
    ctx.finished[k] = e.impl().finished_grid[k] == &grid ? e.impl().finished[k] : nullptr;
  }
}

namespace {

bool type_fits(const TypeSpec& param, const TypeSpec& value) {
  if (param.elements() != value.elements()) return false;
  if (param.is_triple() && value.is_triple()) return true;
  return param.base == value.base;
}

// Copies floats given per element/component (uniform) into a symbol's storage, broadcast.
void store_uniform(Exec& x, int s, const std::vector<float>& f, const std::vector<std::string>& str) {
  const Symbol& sy = x.sym(s);
  int cnt = sy.varying ? x.n : 1;
  if (sy.type.base == BaseType::String) {
    for (int e = 0; e < sy.type.elements() && e < static_cast<int>(str.size()); ++e)
      for (int i = 0; i < cnt; ++i) x.str[s][e * cnt + i] = str[e];
    return;
  }
  int comps = sy.type.ncomp() * sy.type.elements();
  for (int c = 0; c < comps && c < static_cast<int>(f.size()); ++c) {
    float* p = x.d(s) + c * x.cs(s);
    for (int i = 0; i < cnt; ++i) p[i] = f[c];
  }
}

// Does any instruction of prog write symbol s (a w/m operand, or a call's destination/output)?
bool writes_symbol(const Program& prog, int s) {
  for (const auto& in : prog.code()) {
    std::string_view sig = op_signature(in.op);
    std::size_t ai = 0;
    for (char c : sig) {
      if (c == ' ' || c == 's' || c == 'b') continue;
      if (c == '*') {
        for (; ai < in.args.size(); ++ai)
          if (in.args[ai] == s) return true;  // a call argument may be an output
        break;
      }
      if ((c == 'w' || c == 'm') && ai < in.args.size() && in.args[ai] == s) return true;
      ++ai;
    }
  }
  return false;
}

}  // namespace

bool prepare_exec(Exec& x, EngineCtx& ctx, ShadingGrid& grid, const ShaderInstance& inst,
                  std::uint64_t budget) {
  const Program& prog = *inst.program;
  exec_bind_storage(x, prog, grid.npoints(), grid.stride(), grid.nu(), grid.nv());
  x.ctx = &ctx;
  x.budget = budget;
  const auto& syms = prog.symbols();
  for (std::size_t s = 0; s < syms.size(); ++s) {
    if (syms[s].kind != SymKind::Global) continue;
    Global g = static_cast<Global>(syms[s].global);
    if (ctx.light_out) {
      LightResult& lr = *ctx.light_out;
      float* base = nullptr;
      if (g == Global::L) base = lr.L(0);
      else if (g == Global::Cl) base = lr.Cl(0);
      else if (g == Global::Ol) base = lr.Ol(0);
      else if (g == Global::Ps) base = lr.L(0) + 9 * lr.stride;
      else if (g == Global::P) base = lr.L(0) + 12 * lr.stride;
      else if (g == Global::N && lr.area_sample >= 0) base = lr.L(0) + 18 * lr.stride;  // the area's normal
      if (base) {
        x.data[s] = base;
        continue;
      }
    }
    x.data[s] = grid.comp(g, 0);
    if (ctx.light_out && writes_symbol(prog, static_cast<int>(s))) {
      // a light that writes N, s, t ... gets its own copy: the surface's grid stays intact
      int comps = TypeSpec{global_type(g), 0}.ncomp();
      int cnt = global_varying(g) ? grid.stride() : 1;
      float* priv = x.scratch(kScratchLightGlobals + static_cast<int>(s), comps * cnt);
      for (int c = 0; c < comps; ++c)
        std::memcpy(priv + c * cnt, grid.comp(g, c), sizeof(float) * (global_varying(g) ? grid.npoints() : 1));
      x.data[s] = priv;
    }
  }
  // parameters in declaration order
  for (int s : prog.parameters()) {
    const Symbol& sy = syms[s];
    const PrimVar* pv = ctx.light_out ? nullptr : grid.find_primvar(sy.name);
    if (pv && type_fits(sy.type, pv->type) && (sy.varying || !pv->varying)) {
      int comps = sy.type.ncomp() * sy.type.elements();
      if (sy.type.base == BaseType::String) {
        store_uniform(x, s, {}, pv->strings);
      } else if (!pv->varying) {
        store_uniform(x, s, pv->data, {});
      } else if (static_cast<int>(pv->data.size()) >= comps * x.n) {
        for (int c = 0; c < comps; ++c)
          std::memcpy(x.d(s) + c * x.cs(s), pv->data.data() + static_cast<std::size_t>(c) * x.n, sizeof(float) * x.n);
      }
      continue;
    }
    if (const ParamValue* v = inst.find_param(sy.name)) {
      if (type_fits(sy.type, v->type) || (sy.type.base == v->type.base && !sy.type.is_array())) {
        store_uniform(x, s, v->floats, v->strings);
        continue;
      }
      report_once(x, "parameter '" + sy.name + "' of shader '" + prog.name() + "' is " + type_name(sy.type) + ", the value given is " + type_name(v->type) + " (ignored)");
    }
    if (sy.init_begin >= 0 && sy.init_end > sy.init_begin) {
      exec_start(x, sy.init_begin, sy.init_end);
      if (exec_run(x, nullptr) != RunResult::Done) return false;
    }
  }
  exec_start(x, prog.main_begin(), prog.main_end());
  return true;
}

void collect_faults(const Exec& x, std::vector<FaultCount>& out) {
  for (std::size_t s = 0; s < x.faults.size(); ++s) {
    const SymFaults& f = x.faults[s];
    if (!f.nan && !f.inf && !f.div_zero && !f.domain) continue;
    FaultCount fc;
    fc.symbol = x.prog->symbols()[s].name;
    fc.nan = f.nan;
    fc.inf = f.inf;
    fc.div_zero = f.div_zero;
    fc.domain = f.domain;
    out.push_back(fc);
  }
}

void report_errors(const Exec& x, DiagnosticSink& sink) {
  for (const auto& e : x.errors) sink.report(e);
}

namespace {

// An area light's sample run: Cl / samples, times the transmission from the lit point (Ps) to
// the sample (P); points without a sample are not lit.
void area_sample_weights(Exec& x, LightResult& lr) {
  const std::vector<std::uint8_t>& sampled = lr.sampled;
  const int n = x.n;
  for (int i = 0; i < n; ++i) lr.lit[i] = lr.lit[i] && sampled[i];
  const float w = 1.0f / static_cast<float>(std::max(1, lr.light->area->samples()));
  std::vector<float> tr(static_cast<std::size_t>(3) * n, 1.0f);
  RendererServices* sv = x.ctx->services;
  if (sv) {
    RayBatch rb;
    rb.n = n;
    rb.mask = lr.lit.data();
    for (int c = 0; c < 3; ++c) {
      rb.org[c] = lr.L(0) + (9 + c) * lr.stride;
      rb.dir[c] = lr.L(0) + (12 + c) * lr.stride;  // the end point: the sample
    }
    rb.seed = x.ctx->grid->id * 31 + static_cast<std::uint64_t>(lr.area_sample);
    for (int c = 0; c < 3; ++c) rb.dPdtime[c] = x.ctx->grid->comp(Global::dPdtime, c);  // the lit points move
    sv->transmission(rb, tr.data(), tr.data() + n, tr.data() + 2 * n);
  }
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < n; ++i) lr.Cl(c)[i] = lr.lit[i] ? lr.Cl(c)[i] * w * tr[static_cast<std::size_t>(c) * n + i] : 0.0f;
}

}  // namespace

bool light_cached(const Exec& x, int li, const float* px, const float* py, const float* pz, int pv) {
  if (!x.ctx || !x.ctx->lights || li < 0 || li >= static_cast<int>(x.ctx->lights->size())) return false;
  const LightResult& lr = (*x.ctx->lights)[li];
  const int n = x.n;
  if (!lr.valid || static_cast<int>(lr.pos.size()) != 3 * n) return false;
  const float* pp[3] = {px, py, pz};
  // The positions of the cached run? Bitwise equal arrays (memcmp, the common case: every call
  // of a surface run passes P) are equal as floats but for NaNs, for which a rerun gives the
  // same answer; otherwise the float comparison decides.
  for (int c = 0; c < 3; ++c) {
    if (pv && std::memcmp(lr.pos.data() + c * n, pp[c], sizeof(float) * n) == 0) continue;
    for (int i = 0; i < n; ++i)
      if (lr.pos[c * n + i] != pp[c][pv ? i : 0]) return false;
  }
  return true;
}

LightResult* begin_light_run(Exec& x, int li, const float* px, const float* py, const float* pz, int pv) {
  if (!x.ctx || !x.ctx->lights || li < 0 || li >= static_cast<int>(x.ctx->lights->size())) return nullptr;
  LightResult& lr = (*x.ctx->lights)[li];
  if (!lr.light || !lr.light->program) return nullptr;
  int n = x.n;
  const float* pp[3] = {px, py, pz};
  ShadingGrid& grid = *x.ctx->grid;
  if (lr.stride != x.stride || !lr.buf) {
    lr.stride = x.stride;
    lr.buf = make_aligned_floats(static_cast<std::size_t>(21) * x.stride);
  }
  lr.valid = false;
  lr.unit_valid = false;
  lr.pos.resize(3 * n);
  for (int c = 0; c < 3; ++c) {
    float* ps = lr.L(0) + (9 + c) * lr.stride;
    if (pv) {
      std::memcpy(lr.pos.data() + c * n, pp[c], sizeof(float) * n);
      std::memcpy(ps, pp[c], sizeof(float) * n);
    } else {
      std::fill(lr.pos.begin() + c * n, lr.pos.begin() + (c + 1) * n, pp[c][0]);
      std::fill(ps, ps + n, pp[c][0]);
    }
  }
  const Imath::M44f& s2c = lr.light->shader_to_current;
  for (int c = 0; c < 3; ++c) {
    std::fill(lr.L(c), lr.L(c) + lr.stride, 0.0f);
    std::fill(lr.Cl(c), lr.Cl(c) + lr.stride, 0.0f);
    std::fill(lr.Ol(c), lr.Ol(c) + lr.stride, 1.0f);
    std::fill(lr.L(0) + (12 + c) * lr.stride, lr.L(0) + (13 + c) * lr.stride, s2c[3][c]);  // P: light origin
    std::fill(lr.L(0) + (18 + c) * lr.stride, lr.L(0) + (19 + c) * lr.stride, 0.0f);       // N
  }
  lr.sampled.clear();  // an area light's points that have a sample
  if (lr.area_sample >= 0 && lr.light->area) {
    lr.sampled.assign(static_cast<std::size_t>(n), 0);
    // One seed for all the light's samples (li - area_sample: its first entry), so that they are
    // one stratified set per point.
    const std::uint64_t seed = grid.id * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(li - lr.area_sample);
    for (int i = 0; i < n; ++i) {
      float ps[3], p[3], nn[3];
      for (int c = 0; c < 3; ++c) ps[c] = lr.L(0)[(9 + c) * lr.stride + i];
      if (!lr.light->area->sample(seed, i, lr.area_sample, ps, p, nn)) continue;
      lr.sampled[i] = 1;
      for (int c = 0; c < 3; ++c) {
        lr.L(0)[(12 + c) * lr.stride + i] = p[c];
        lr.L(0)[(18 + c) * lr.stride + i] = nn[c];
      }
    }
  }
  if (!lr.exec) lr.exec = std::make_unique<Exec>();
  if (!lr.ctx) lr.ctx = std::make_shared<EngineCtx>();
  EngineCtx& lc = *lr.ctx;
  init_ctx(lc, *x.ctx->engine, grid, *lr.light, x.ctx->group);
  lc.lights = nullptr;
  lc.is_light = true;
  lc.light_out = &lr;
  if (!prepare_exec(*lr.exec, lc, grid, *lr.light, x.budget)) lr.exec->failed = true;
  return &lr;
}

void end_light_run(Exec& x, LightResult& lr, bool ok) {
  Exec& le = *lr.exec;
  if (!ok && x.ctx->sink) report_errors(le, *x.ctx->sink);
  if (!ok && le.out_of_budget) {
    // A runaway light stops the surface that called it: its grid cannot be finished either.
    x.error("a light shader ran out of its instruction budget");
    x.out_of_budget = true;
  }
  lr.ambient = true;
  for (const auto& in : lr.light->program->code())
    if (op_flags(in.op) & OPF_LIGHT) lr.ambient = false;
  lr.lit.assign(x.stride, 0);
  if (lr.ambient) std::fill(lr.lit.begin(), lr.lit.begin() + x.n, 1);
  else std::copy(le.lit.begin(), le.lit.begin() + x.n, lr.lit.begin());
  if (!lr.sampled.empty()) area_sample_weights(x, lr);
  lr.valid = true;
}

// Runs light li of the group on x's grid for the given positions, or returns the cached result.
LightResult* light_result(Exec& x, int li, const float* px, const float* py, const float* pz, int pv) {
  if (!x.ctx || !x.ctx->lights || li < 0 || li >= static_cast<int>(x.ctx->lights->size())) return nullptr;
  LightResult& lr = (*x.ctx->lights)[li];
  if (light_cached(x, li, px, py, pz, pv)) return &lr;
  if (!lr.light || (!lr.light->program && !lr.light->host_light)) return nullptr;
  if (lr.light->host_light) {
    int n = x.n;
    const float* pp[3] = {px, py, pz};
    if (lr.stride != x.stride || !lr.buf) {
      lr.stride = x.stride;
      lr.buf = make_aligned_floats(static_cast<std::size_t>(21) * x.stride);
    }
    lr.unit_valid = false;
    lr.pos.resize(3 * n);
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < n; ++i) {
        float v = pp[c][pv ? i : 0];
        lr.pos[c * n + i] = v;
        lr.L(0)[(9 + c) * lr.stride + i] = v;  // Ps
      }
    for (int c = 0; c < 3; ++c) {
      std::fill(lr.L(c), lr.L(c) + lr.stride, 0.0f);
      std::fill(lr.Cl(c), lr.Cl(c) + lr.stride, 0.0f);
      std::fill(lr.Ol(c), lr.Ol(c) + lr.stride, 1.0f);
    }
    // The host's light: the same arrays a light shader's run fills (L stored light -> surface).
    lr.lit.assign(x.stride, 0);
    HostLightQuery q;
    q.n = n;
    for (int c = 0; c < 3; ++c) {
      q.Ps[c] = lr.L(0) + (9 + c) * lr.stride;
      q.L[c] = lr.L(c);
      q.Cl[c] = lr.Cl(c);
      q.Ol[c] = lr.Ol(c);
    }
    q.lit = lr.lit.data();
    lr.light->host_light->illuminate(q);
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < n; ++i) lr.L(c)[i] = -lr.L(c)[i];
    lr.ambient = lr.light->host_light->ambient();
    if (lr.ambient) std::fill(lr.lit.begin(), lr.lit.begin() + n, 1);
    lr.exec.reset();
    lr.valid = true;
    return &lr;
  }
  begin_light_run(x, li, px, py, pz, pv);
  Exec& le = *lr.exec;
  const bool ok = !le.failed && exec_run(le, nullptr) == RunResult::Done;
  end_light_run(x, lr, ok);
  return &lr;
}

}  // namespace detail

// ---- ShadingEngine ----
ShadingEngine::ShadingEngine(RendererServices* services, DiagnosticSink* sink)
    : services_(services), impl_(std::make_unique<Impl>()) {
  static NullSink null_sink;
  sink_ = sink ? sink : &null_sink;
}
ShadingEngine::~ShadingEngine() = default;

namespace {

bool run_stage(ShadingEngine& e, ShadingEngine::Impl& im, ShadingGrid& grid, const ShaderInstance* inst,
               const ShaderGroup* group, std::vector<FaultCount>& faults, std::uint64_t budget,
               bool& out_of_budget) {
  out_of_budget = false;
  if (!inst || !inst->program) return true;
  int t = static_cast<int>(inst->program->type());
  if (!im.stage[t]) im.stage[t] = std::make_unique<detail::Exec>();
  if (!im.stage_ctx[t]) im.stage_ctx[t] = std::make_shared<detail::EngineCtx>();
  detail::Exec& x = *im.stage[t];
  detail::EngineCtx& ctx = *im.stage_ctx[t];
  detail::init_ctx(ctx, e, grid, *inst, group);
  bool ok = detail::prepare_exec(x, ctx, grid, *inst, budget) &&
            detail::exec_run(x, nullptr) == detail::RunResult::Done;
  detail::collect_faults(x, faults);
  if (!ok) detail::report_errors(x, e.sink());
  out_of_budget = !ok && x.out_of_budget;
  im.finished[t] = &x;
  im.finished_grid[t] = &grid;
  return ok;
}

void reset_lights(ShadingEngine::Impl& im, const ShaderGroup& group) { detail::reset_lights(im.lights, group.lights); }

}  // namespace

bool ShadingEngine::run_displacement(ShadingGrid& grid, const ShaderGroup& group) {
  faults_.clear();
  for (int k = 0; k < 5; ++k) impl_->finished_grid[k] = nullptr;
  return run_stage(*this, *impl_, grid, group.displacement, &group, faults_, budget_, out_of_budget_);
}

bool ShadingEngine::run_surface(ShadingGrid& grid, const ShaderGroup& group) {
  faults_.clear();
  reset_lights(*impl_, group);
  int st = static_cast<int>(ShaderType::Surface), vt = static_cast<int>(ShaderType::Volume);
  impl_->finished_grid[st] = impl_->finished_grid[vt] = nullptr;
  if (!group.displacement) impl_->finished_grid[static_cast<int>(ShaderType::Displacement)] = nullptr;
  grid.fill(Global::Ci, 0.0f, 0.0f, 0.0f);
  grid.fill(Global::Oi, 1.0f, 1.0f, 1.0f);
  return run_stage(*this, *impl_, grid, group.surface, &group, faults_, budget_, out_of_budget_);
}

bool ShadingEngine::run_atmosphere(ShadingGrid& grid, const ShaderGroup& group) {
  faults_.clear();
  return run_stage(*this, *impl_, grid, group.atmosphere, &group, faults_, budget_, out_of_budget_);
}

bool ShadingEngine::shade(ShadingGrid& grid, const ShaderGroup& group) {
  std::vector<FaultCount> all;
  bool ok = run_displacement(grid, group);
  all = faults_;
  ok = run_surface(grid, group) && ok;
  all.insert(all.end(), faults_.begin(), faults_.end());
  ok = run_atmosphere(grid, group) && ok;
  all.insert(all.end(), faults_.begin(), faults_.end());
  faults_ = std::move(all);
  return ok;
}

bool ShadingEngine::read_parameter(ShaderType stage, std::string_view name, const ShadingGrid& grid,
                                   int components, float* out) const {
  int t = static_cast<int>(stage);
  const detail::Exec* x = impl_->finished[t];
  if (!x || impl_->finished_grid[t] != &grid || !x->prog) return false;
  int idx = x->prog->find_symbol(name);
  if (idx < 0) return false;
  const Symbol& sy = x->prog->symbols()[idx];
  if (sy.kind != SymKind::Param || sy.type.base == BaseType::String) return false;
  int n = grid.npoints(), nc = sy.type.ncomp();
  const float* d = x->data[idx];
  int cs = x->cstep[idx];
  bool varying = x->vary[idx] != 0;
  for (int c = 0; c < components; ++c) {
    float* row = out + static_cast<std::size_t>(c) * n;
    if (c >= nc) std::fill(row, row + n, 0.0f);
    else if (varying) std::copy(d + static_cast<std::size_t>(c) * cs, d + static_cast<std::size_t>(c) * cs + n, row);
    else std::fill(row, row + n, d[c]);
  }
  return true;
}

bool ShadingEngine::run_imager(ShadingGrid& grid, const ShaderInstance& imager) {
  faults_.clear();
  return run_stage(*this, *impl_, grid, &imager, nullptr, faults_, budget_, out_of_budget_);
}

bool ShadingEngine::run_light(ShadingGrid& grid, const ShaderInstance& light) {
  faults_.clear();
  ShaderGroup g;
  g.lights = {&light};
  reset_lights(*impl_, g);
  detail::Exec x;
  detail::EngineCtx ctx;
  ShaderInstance dummy(light.program);
  detail::init_ctx(ctx, *this, grid, dummy, &g);
  x.ctx = &ctx;
  x.n = grid.npoints();
  x.stride = grid.stride();
  x.budget = budget_;
  detail::LightResult* lr = detail::light_result(x, 0, grid.comp(Global::P, 0), grid.comp(Global::P, 1),
                                                 grid.comp(Global::P, 2), 1);
  if (!lr) return false;
  for (int c = 0; c < 3; ++c) {
    float* L = grid.comp(Global::L, c);
    for (int i = 0; i < grid.npoints(); ++i) L[i] = -lr->L(c)[i];
    std::memcpy(grid.comp(Global::Cl, c), lr->Cl(c), sizeof(float) * grid.npoints());
    std::memcpy(grid.comp(Global::Ol, c), lr->Ol(c), sizeof(float) * grid.npoints());
  }
  if (lr->exec) detail::collect_faults(*lr->exec, faults_);
  bool ok = !lr->exec || !lr->exec->failed;
  impl_->lights.clear();
  return ok;
}

}  // namespace slander
