// Lighting: the illuminance loop (surface side) over the cached results of the light shaders
// run on the same grid, the illuminate/solar bodies (light side), and the built-ins that sum
// over lights (ambient, diffuse, specular, specularbrdf, phong).
#include <cmath>
#include <cstring>

#include "builtins_common.h"
#include "builtin_table.h"
#include "lighting.h"
#include "unit_vectors.h"

namespace slander::detail {

namespace {

// A unit vector (0 for a zero vector), through Imath's length().
[[gnu::always_inline]] inline V3 norm(const V3& v) { return unit_of(v); }

std::string light_category(const ShaderInstance* inst) {
  if (!inst) return "";
  if (const ParamValue* p = inst->find_param("__category"))
    return p->strings.empty() ? "" : p->strings[0];
  if (inst->program) {
    int s = inst->program->find_symbol("__category");
    if (s >= 0 && !inst->program->symbols()[s].strings.empty()) return inst->program->symbols()[s].strings[0];
  }
  return "";
}

bool category_has(const std::string& list, const std::string& cat) {
  std::size_t pos = 0;
  while (pos <= list.size()) {
    std::size_t c = list.find(',', pos);
    std::string item = list.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (item == cat) return true;
    if (c == std::string::npos) break;
    pos = c + 1;
  }
  return false;
}

bool category_match(const std::string& want, const std::string& have) {
  if (want.empty()) return true;
  if (want[0] == '-') return !category_has(have, want.substr(1));
  // a comma-separated list of wanted categories: any of them
  std::size_t pos = 0;
  while (pos <= want.size()) {
    std::size_t c = want.find(',', pos);
    std::string item = want.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
    if (!item.empty() && category_has(have, item)) return true;
    if (c == std::string::npos) break;
    pos = c + 1;
  }
  return false;
}

}  // namespace

int light_count(const Exec& x) { return x.ctx && x.ctx->lights ? static_cast<int>(x.ctx->lights->size()) : 0; }

namespace {

// Which of `run`'s points light lr reaches inside the illuminance's cone (into `out`); 0 when it
// takes no part in the loop (ambient, another category, or no point).
int illuminance_points(Exec& x, const Instruction& in, LightResult* lr, const std::uint8_t* run,
                       std::uint8_t* out) {
  int pos_arg = (in.op == Op::op_illuminance_cat || in.op == Op::op_illuminance_cat_cone) ? 1 : 0;
  bool cone = in.op == Op::op_illuminance_cone || in.op == Op::op_illuminance_cat_cone;
  std::string cat = pos_arg == 1 ? sval(x, in.args[0]) : std::string();
  if (!lr || lr->ambient) return 0;
  if (!cat.empty() && !category_match(cat, light_category(lr->light))) return 0;
  View axis, angle;
  if (cone) {
    axis = view(x, in.args[pos_arg + 1]);
    angle = view(x, in.args[pos_arg + 2]);
  }
  int act = 0;
  for (int i = 0; i < x.n; ++i) {
    std::uint8_t on = run[i] & lr->lit[i];
    if (on && cone) {
      V3 Ls(-lr->L(0)[i], -lr->L(1)[i], -lr->L(2)[i]);
      float a = angle.f(i);
      if (a < 3.14159f) on = norm(Ls).dot(norm(axis.t(i))) >= std::cos(a);
    }
    out[i] = on;
    act += on;
  }
  return act;
}

int illuminance_position(const Instruction& in) {
  return in.args[(in.op == Op::op_illuminance_cat || in.op == Op::op_illuminance_cat_cone) ? 1 : 0];
}

bool is_illuminance(Op op) {
  return op == Op::op_illuminance || op == Op::op_illuminance_cone || op == Op::op_illuminance_cat ||
         op == Op::op_illuminance_cat_cone;
}

}  // namespace

bool illuminance_next(Exec& x, Frame& f) {
  const Instruction& in = x.prog->code()[f.op_pc];
  int ps = illuminance_position(in);
  int nl = light_count(x);
  ShadingGrid& g = *x.ctx->grid;
  for (int li = f.light + 1; li < nl; ++li) {
    LightResult* lr = light_result(x, li, x.d(ps), x.d(ps) + x.cs(ps), x.d(ps) + 2 * x.cs(ps), x.v(ps) ? 1 : 0);
    if (illuminance_points(x, in, lr, f.run, f.mask) == 0) continue;
    for (int c = 0; c < 3; ++c) {
      float* L = g.comp(Global::L, c);
      float* Cl = g.comp(Global::Cl, c);
      float* Ol = g.comp(Global::Ol, c);
      const float* sL = lr->L(c);
      for (int i = 0; i < x.n; ++i) L[i] = -sL[i];
      std::memcpy(Cl, lr->Cl(c), sizeof(float) * x.n);
      std::memcpy(Ol, lr->Ol(c), sizeof(float) * x.n);
    }
    f.light = li;
    x.ctx->current_light = li;
    return true;
  }
  x.ctx->current_light = -1;
  f.light = nl;
  return false;
}

PendingLight pending_light(Exec& x, bool block_end) {
  PendingLight out;
  if (!x.ctx || !x.ctx->lights || x.frames.empty()) return out;
  const int nl = light_count(x);
  const auto& code = x.prog->code();
  auto needs_run = [&](int li) {
    const LightResult& lr = (*x.ctx->lights)[li];
    return lr.light && lr.light->program && !light_cached(x, li, out.pos[0], out.pos[1], out.pos[2], out.pstep_v);
  };
  const Frame* f = nullptr;
  int first = 0;
  const std::uint8_t* run = nullptr;
  const Instruction* in = nullptr;
  if (block_end) {
    f = &x.frames.back();
    if (f->kind != FrameKind::Illuminance) return out;
    in = &code[f->op_pc];
    run = f->run;
    first = f->light + 1;
    int alive = 0;
    for (int i = 0; i < x.n; ++i) alive += run[i];
    if (alive == 0) return out;
  } else {
    if (x.pc < 0 || x.pc >= static_cast<int>(code.size())) return out;
    in = &code[x.pc];
    if (in->op == Op::op_call && in->builtin >= 0 && (builtin_rows()[in->builtin].flags & BF_LIGHTS)) {
      // ambient/diffuse/specular/phong: every light, at P
      ShadingGrid& g = *x.ctx->grid;
      for (int c = 0; c < 3; ++c) out.pos[c] = g.comp(Global::P, c);
      out.pstep_v = 1;
      for (int li = 0; li < nl; ++li)
        if (needs_run(li)) {
          out.light = li;
          return out;
        }
      return out;
    }
    if (!is_illuminance(in->op)) return out;
    run = x.frames.back().mask;
  }
  const int ps = illuminance_position(*in);
  for (int c = 0; c < 3; ++c) out.pos[c] = x.d(ps) + c * x.cs(ps);
  out.pstep_v = x.v(ps) ? 1 : 0;
  std::vector<std::uint8_t> scratch(static_cast<std::size_t>(x.n));
  for (int li = first; li < nl; ++li) {
    LightResult& lr = (*x.ctx->lights)[li];
    if (!lr.light) continue;
    if (needs_run(li)) {
      out.light = li;
      return out;
    }
    if (!lr.light->program && !light_cached(x, li, out.pos[0], out.pos[1], out.pos[2], out.pstep_v)) {
      if (lr.light->host_light) return out;  // computed when the loop gets there (no source to step into)
      continue;                              // nothing to run: the loop skips it
    }
    if (illuminance_points(x, *in, &lr, run, scratch.data()) > 0) return out;  // the loop stops here
  }
  return out;
}

void light_body_begin(Exec& x, Frame& f, const Instruction& in) {
  LightResult* lr = x.ctx->light_out;
  x.illuminated = true;
  if (!lr) return;
  bool solar = in.op == Op::op_solar || in.op == Op::op_solar_cone;
  bool cone = in.op == Op::op_illuminate_cone;
  if (solar) {  // L is the axis (solar_cone) or 0 at every running point: array loops
    View ax = in.op == Op::op_solar_cone ? view(x, in.args[0]) : View{};
    const std::uint8_t* m = f.mask;
    for (int c = 0; c < 3; ++c) {
      float* L = lr->L(c);
      if (!ax.p) {
        for (int i = 0; i < x.n; ++i) L[i] = m[i] ? 0.0f : L[i];
      } else if (!ax.vs) {
        float a = ax.p[c * ax.cs];
        for (int i = 0; i < x.n; ++i) L[i] = m[i] ? a : L[i];
      } else {
        const float* a = ax.p + c * ax.cs;
        for (int i = 0; i < x.n; ++i) L[i] = m[i] ? a[i] : L[i];
      }
    }
    std::uint8_t* lit = x.lit.data();
    for (int i = 0; i < x.n; ++i) lit[i] = m[i] ? std::uint8_t{1} : lit[i];
    return;
  }
  const float* ps[3] = {lr->L(0) + 9 * lr->stride, lr->L(0) + 10 * lr->stride, lr->L(0) + 11 * lr->stride};
  View from = view(x, in.args[0]), axis, angle;
  if (cone) {
    axis = view(x, in.args[1]);
    angle = view(x, in.args[2]);
  }
  for (int i = 0; i < x.n; ++i) {
    if (!f.mask[i]) continue;
    V3 L = V3(ps[0][i], ps[1][i], ps[2][i]) - from.t(i);
    if (cone && angle.f(i) < 3.14159f && norm(L).dot(norm(axis.t(i))) < std::cos(angle.f(i))) {
      f.mask[i] = 0;
      continue;
    }
    lr->L(0)[i] = L.x;
    lr->L(1)[i] = L.y;
    lr->L(2)[i] = L.z;
    x.lit[i] = 1;
  }
}

namespace {

// ---- the light sums (ambient, diffuse, specular) as loops over arrays ----
// They compute exactly what the point-by-point form (norm() of each vector, then the sum over
// the lights) computes, but each step runs over the whole grid in a loop GCC vectorises: unit
// N and V once per call, unit L once per light result (cached in it), N.L, H and N.H for all
// points, then pow() for the points that need it, then the sums. docs/bytecode.md "Speed".

// The unit surface -> light vectors of a light result (norm(-L)), computed once per result.
void unit_L(const Exec& x, LightResult& lr, const float* out[3]) {
  if (!lr.unit_valid) {
    const float* L[3] = {lr.L(0), lr.L(1), lr.L(2)};
    float* u[3] = {lr.Lunit(0), lr.Lunit(1), lr.Lunit(2)};
    unit_soa<true>(x.n, L, 1, u);
    lr.unit_valid = true;
  }
  for (int c = 0; c < 3; ++c) out[c] = lr.Lunit(c);
}

// A triple operand's unit vectors at every point, into three scratch arrays from `slot` on.
void unit_operand(Exec& x, int sym, int slot, const float* out[3]) {
  View v = view(x, sym);
  const float* in[3] = {v.p, v.p + v.cs, v.p + 2 * v.cs};
  float* o[3];
  for (int c = 0; c < 3; ++c) o[c] = x.scratch(slot + c, x.stride);
  unit_soa<false>(x.n, in, v.vs, o);
  for (int c = 0; c < 3; ++c) out[c] = o[c];
}

// The points a light adds to: running (the mask) and lit by it.
std::uint8_t* summed_points(Exec& x, const LightResult& lr) {
  auto* on = reinterpret_cast<std::uint8_t*>(x.scratch(kScratchLightWork + 2, x.stride / 4 + 16));
  const std::uint8_t* lit = lr.lit.data();
  if (x.all_on) {
    for (int i = 0; i < x.n; ++i) on[i] = lit[i] != 0;
  } else {
    for (int i = 0; i < x.n; ++i) on[i] = (lit[i] != 0) & (x.mask[i] != 0);
  }
  return on;
}

// The destination colour of a light sum, set to 0 at the running points.
struct SumDest {
  float* d[3];
  SumDest(Exec& x, int sym) {
    View v = view(x, sym);  // varying: the built-ins' rows say so
    for (int c = 0; c < 3; ++c) {
      d[c] = v.p + c * v.cs;
      if (x.all_on) std::fill(d[c], d[c] + x.n, 0.0f);
      else
        for (int i = 0; i < x.n; ++i) d[c][i] = x.mask[i] ? 0.0f : d[c][i];
    }
  }
};

LightResult* surface_light(Exec& x, int li) {
  ShadingGrid& g = *x.ctx->grid;
  return light_result(x, li, g.comp(Global::P, 0), g.comp(Global::P, 1), g.comp(Global::P, 2), 1);
}

void k_ambient(Exec& x, const Instruction& in) {
  SumDest s(x, in.args[0]);
  int nl = light_count(x), n = x.n;
  for (int li = 0; li < nl; ++li) {
    LightResult* lr = surface_light(x, li);
    if (!lr || !lr->ambient) continue;
    for (int c = 0; c < 3; ++c) {
      float* d = s.d[c];
      const float* cl = lr->Cl(c);
      if (x.all_on) {
        for (int i = 0; i < n; ++i) d[i] = d[i] + cl[i];
      } else {
        for (int i = 0; i < n; ++i) d[i] = x.mask[i] ? d[i] + cl[i] : d[i];
      }
    }
  }
}

void k_diffuse(Exec& x, const Instruction& in) {
  SumDest s(x, in.args[0]);
  const float* nn[3] = {nullptr, nullptr, nullptr};
  int nl = light_count(x), n = x.n;
  float *d0 = s.d[0], *d1 = s.d[1], *d2 = s.d[2];
  for (int li = 0; li < nl; ++li) {
    LightResult* lr = surface_light(x, li);
    if (!lr || lr->ambient) continue;
    if (!nn[0]) unit_operand(x, in.args[1], kScratchLightN, nn);
    const float* u[3];
    unit_L(x, *lr, u);
    const std::uint8_t* on = summed_points(x, *lr);
    const float *c0 = lr->Cl(0), *c1 = lr->Cl(1), *c2 = lr->Cl(2);
    const float *n0 = nn[0], *n1 = nn[1], *n2 = nn[2], *u0 = u[0], *u1 = u[1], *u2 = u[2];
    for (int i = 0; i < n; ++i) {
      float nd = u0[i] * n0[i] + u1[i] * n1[i] + u2[i] * n2[i];
      bool pos = nd > 0.0f, o = on[i] != 0;
      float a0 = c0[i] * nd, a1 = c1[i] * nd, a2 = c2[i] * nd;
      d0[i] = o ? d0[i] + (pos ? a0 : 0.0f) : d0[i];
      d1[i] = o ? d1[i] + (pos ? a1 : 0.0f) : d1[i];
      d2[i] = o ? d2[i] + (pos ? a2 : 0.0f) : d2[i];
    }
  }
}

// The specular lobe: (N.H)^(1/(roughness/8)). RISpec's illustration writes 1/roughness, but PRMan,
// BMRT, Aqsis and Pixie all divide roughness by 8 first (the conformance pack's quadrics and
// surfaces scenes show it), so shaders written for them look the same here. N, L and V are unit.
float brdf(const V3& Ln, const V3& N, const V3& V, float rough) {
  V3 H = norm(Ln + norm(V));
  float nh = std::max(0.0f, norm(N).dot(H));
  return rough > 0.0f ? std::pow(nh, 8.0f / rough) : (nh >= 1.0f ? 1.0f : 0.0f);
}

// Per light: brdf() at the points facing it (N.L > 0), as the loops of the light sums.
void k_specular(Exec& x, const Instruction& in) {
  SumDest s(x, in.args[0]);
  View R = view(x, in.args[3]);
  const float* nn[3] = {nullptr, nullptr, nullptr};
  const float* vn[3] = {nullptr, nullptr, nullptr};
  int nl = light_count(x), n = x.n;
  float *d0 = s.d[0], *d1 = s.d[1], *d2 = s.d[2];
  for (int li = 0; li < nl; ++li) {
    LightResult* lr = surface_light(x, li);
    if (!lr || lr->ambient) continue;
    if (!nn[0]) {
      unit_operand(x, in.args[1], kScratchLightN, nn);
      unit_operand(x, in.args[2], kScratchLightV, vn);
    }
    const float* u[3];
    unit_L(x, *lr, u);
    std::uint8_t* on = summed_points(x, *lr);
    float* nh = x.scratch(kScratchLightWork, x.stride);
    float* lobe = x.scratch(kScratchLightWork + 1, x.stride);
    const float *n0 = nn[0], *n1 = nn[1], *n2 = nn[2], *u0 = u[0], *u1 = u[1], *u2 = u[2];
    const float *v0 = vn[0], *v1 = vn[1], *v2 = vn[2];
    int tiny = 0;
    for (int i = 0; i < n; ++i) {
      float ndl = u0[i] * n0[i] + u1[i] * n1[i] + u2[i] * n2[i];
      float h0, h1, h2;
      unit_fast(u0[i] + v0[i], u1[i] + v1[i], u2[i] + v2[i], h0, h1, h2, tiny);  // H = norm(Ln + norm(V))
      nh[i] = std::max(0.0f, n0[i] * h0 + n1[i] * h1 + n2[i] * h2);
      on[i] = on[i] & static_cast<std::uint8_t>(!(ndl <= 0.0f));  // points facing away add 0
    }
    if (tiny) {
      for (int i = 0; i < n; ++i) {
        V3 h(u0[i] + v0[i], u1[i] + v1[i], u2[i] + v2[i]);
        if (h.dot(h) < kTinyLength2) nh[i] = std::max(0.0f, V3(n0[i], n1[i], n2[i]).dot(norm(h)));
      }
    }
    for (int i = 0; i < n; ++i) {
      if (!on[i]) continue;
      float rough = R.f(i);
      lobe[i] = rough > 0.0f ? std::pow(nh[i], 8.0f / rough) : (nh[i] >= 1.0f ? 1.0f : 0.0f);
    }
    const float *c0 = lr->Cl(0), *c1 = lr->Cl(1), *c2 = lr->Cl(2);
    for (int i = 0; i < n; ++i) {
      bool o = on[i] != 0;
      float b = lobe[i];
      d0[i] = o ? d0[i] + c0[i] * b : d0[i];
      d1[i] = o ? d1[i] + c1[i] * b : d1[i];
      d2[i] = o ? d2[i] + c2[i] * b : d2[i];
    }
  }
}

// Sums f(i, Ln (unit, surface -> light), Cl) over the non-ambient lights, point by point (phong).
template <class F>
void sum_lights(Exec& x, const Instruction& in, F&& f) {
  View d = view(x, in.args[0]);
  for_points(x, true, [&](int i) { d.set_t(i, V3(0.0f)); });
  int nl = light_count(x);
  for (int li = 0; li < nl; ++li) {
    LightResult* lr = surface_light(x, li);
    if (!lr || lr->ambient) continue;
    for_points(x, true, [&](int i) {
      if (!lr->lit[i]) return;
      V3 Ln = norm(V3(-lr->L(0)[i], -lr->L(1)[i], -lr->L(2)[i]));
      V3 Cl(lr->Cl(0)[i], lr->Cl(1)[i], lr->Cl(2)[i]);
      V3 c = f(i, Ln, Cl);
      d.set_t(i, d.t(i) + c);
    });
  }
}

void k_specularbrdf(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), L = view(x, in.args[1]), N = view(x, in.args[2]), V = view(x, in.args[3]), R = view(x, in.args[4]);
  for_points(x, d.vs != 0, [&](int i) { d.set_t(i, V3(brdf(norm(L.t(i)), N.t(i), V.t(i), R.f(i)))); });
}

void k_phong(Exec& x, const Instruction& in) {
  View N = view(x, in.args[1]), V = view(x, in.args[2]), S = view(x, in.args[3]);
  sum_lights(x, in, [&](int i, const V3& Ln, const V3& Cl) {
    V3 n = norm(N.t(i));
    if (Ln.dot(n) <= 0.0f) return V3(0.0f);
    V3 v = norm(V.t(i));
    V3 r = -v - n * (2.0f * (-v).dot(n));
    return Cl * std::pow(std::max(0.0f, r.dot(Ln)), S.f(i));
  });
}

}  // namespace

void register_shading_builtins() {
  register_builtin("ambient_c", &k_ambient);
  register_builtin("diffuse_cn", &k_diffuse);
  register_builtin("specular_cnvf", &k_specular);
  register_builtin("specularbrdf_cvnvf", &k_specularbrdf);
  register_builtin("phong_cnvf", &k_phong);
}

}  // namespace slander::detail
