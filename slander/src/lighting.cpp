// Lighting: the illuminance loop (surface side) over the cached results of the light shaders
// run on the same grid, the illuminate/solar bodies (light side), and the built-ins that sum
// over lights (ambient, diffuse, specular, specularbrdf, phong).
#include <cmath>
#include <cstring>

#include "builtins_common.h"
#include "builtin_table.h"
#include "lighting.h"

namespace slander::detail {

namespace {

V3 norm(const V3& v) {
  float l = v.length();
  return l > 0.0f ? v / l : V3(0.0f);
}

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
  const float* ps[3] = {lr->L(0) + 9 * lr->stride, lr->L(0) + 10 * lr->stride, lr->L(0) + 11 * lr->stride};
  View from, axis, angle;
  if (!solar) from = view(x, in.args[0]);
  if (cone) {
    axis = view(x, in.args[1]);
    angle = view(x, in.args[2]);
  }
  if (in.op == Op::op_solar_cone) axis = view(x, in.args[0]);
  for (int i = 0; i < x.n; ++i) {
    if (!f.mask[i]) continue;
    V3 L;
    if (solar) {
      L = in.op == Op::op_solar_cone ? axis.t(i) : V3(0.0f);
    } else {
      L = V3(ps[0][i], ps[1][i], ps[2][i]) - from.t(i);
      if (cone && angle.f(i) < 3.14159f && norm(L).dot(norm(axis.t(i))) < std::cos(angle.f(i))) {
        f.mask[i] = 0;
        continue;
      }
    }
    lr->L(0)[i] = L.x;
    lr->L(1)[i] = L.y;
    lr->L(2)[i] = L.z;
    x.lit[i] = 1;
  }
}

namespace {

// Sums over the non-ambient lights: f(i, Ln (unit, surface -> light), Cl) -> contribution.
template <class F>
void sum_lights(Exec& x, const Instruction& in, F&& f) {
  View d = view(x, in.args[0]);
  ShadingGrid& g = *x.ctx->grid;
  const float* P[3] = {g.comp(Global::P, 0), g.comp(Global::P, 1), g.comp(Global::P, 2)};
  for_points(x, true, [&](int i) { d.set_t(i, V3(0.0f)); });
  int nl = light_count(x);
  for (int li = 0; li < nl; ++li) {
    LightResult* lr = light_result(x, li, P[0], P[1], P[2], 1);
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

void k_ambient(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  ShadingGrid& g = *x.ctx->grid;
  const float* P[3] = {g.comp(Global::P, 0), g.comp(Global::P, 1), g.comp(Global::P, 2)};
  for_points(x, true, [&](int i) { d.set_t(i, V3(0.0f)); });
  int nl = light_count(x);
  for (int li = 0; li < nl; ++li) {
    LightResult* lr = light_result(x, li, P[0], P[1], P[2], 1);
    if (!lr || !lr->ambient) continue;
    for_points(x, true, [&](int i) { d.set_t(i, d.t(i) + V3(lr->Cl(0)[i], lr->Cl(1)[i], lr->Cl(2)[i])); });
  }
}

void k_diffuse(Exec& x, const Instruction& in) {
  View N = view(x, in.args[1]);
  sum_lights(x, in, [&](int i, const V3& Ln, const V3& Cl) {
    float nd = Ln.dot(norm(N.t(i)));
    return nd > 0.0f ? Cl * nd : V3(0.0f);
  });
}

// The specular lobe: (N.H)^(1/(roughness/8)). RISpec's illustration writes 1/roughness, but PRMan,
// BMRT, Aqsis and Pixie all divide roughness by 8 first (the conformance pack's quadrics and
// surfaces scenes show it), so shaders written for them look the same here. N, L and V are unit.
float brdf(const V3& Ln, const V3& N, const V3& V, float rough) {
  V3 H = norm(Ln + norm(V));
  float nh = std::max(0.0f, norm(N).dot(H));
  return rough > 0.0f ? std::pow(nh, 8.0f / rough) : (nh >= 1.0f ? 1.0f : 0.0f);
}

void k_specular(Exec& x, const Instruction& in) {
  View N = view(x, in.args[1]), V = view(x, in.args[2]), R = view(x, in.args[3]);
  sum_lights(x, in, [&](int i, const V3& Ln, const V3& Cl) {
    V3 n = N.t(i);
    if (Ln.dot(norm(n)) <= 0.0f) return V3(0.0f);
    return Cl * brdf(Ln, n, V.t(i), R.f(i));
  });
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
