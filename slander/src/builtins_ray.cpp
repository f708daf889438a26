// Kernels of the ray-tracing built-ins: trace (colour, or the hit distance), transmission,
// visibility, occlusion, indirectdiffuse, gather, shadow("raytrace", ...), raylevel, isshadowray
// and rayinfo. The rays themselves are the renderer's (RendererServices; dice traces them with
// Embree); here the call's operands and token/value options become a RayBatch with a seed that
// depends only on the grid and the call (never on the thread).
#include <cmath>
#include <deque>
#include <vector>

#include "builtins_common.h"

namespace slander::detail {

namespace {

RendererServices& services(Exec& x) {
  static RendererServices none;
  return x.ctx->services ? *x.ctx->services : none;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h *= 0xff51afd7ed558ccdull;
  return h ^ (h >> 33);
}

// The token/value options of a ray call from args[first] on. Unknown names are ignored (other
// renderers' options such as "weight"); a value of the wrong type is reported once.
RayOptions ray_options(Exec& x, const Instruction& in, int first) {
  RayOptions o;
  for_tokvals(x, in, first, [&](const std::string& name, int val) {
    const Symbol& s = x.sym(val);
    bool str = s.type.base == BaseType::String && !s.type.is_array();
    bool flt = s.type.base == BaseType::Float && !s.type.is_array();
    auto f = [&] { return x.d(val)[0]; };  // options are uniform: the first point's value
    if (name == "samples" && flt) o.samples = std::clamp(static_cast<int>(f()), 1, 4096);
    else if ((name == "samplecone" || name == "blur") && flt) o.samplecone = std::clamp(f(), 0.0f, 3.1415926f);
    else if (name == "coneangle" && flt) o.coneangle = std::clamp(f(), 0.0f, 1.5707963f);
    else if (name == "maxdist" && flt) o.maxdist = f() > 0 ? f() : 1e30f;
    else if (name == "bias" && flt) o.bias = f() > 0 ? f() : -1.0f;  // 0 (shadowspot's default): the renderer's
    else if (name == "label" && str) o.label = sval(x, val);
    else if (name == "subset" && str) o.subset = sval(x, val);
    else if (name == "hitsides" && str) o.hitsides = sval(x, val);
    else if (name == "distribution" && str) o.distribution = sval(x, val);
    else if (name == "hitmode" && str) o.hitmode = sval(x, val);
    else if (name == "samples" || name == "samplecone" || name == "coneangle" || name == "maxdist" ||
             name == "bias" || name == "label" || name == "subset" || name == "hitsides" ||
             name == "distribution" || name == "hitmode")
      report_once(x, "ray option \"" + name + "\" has the wrong type: ignored");
  });
  if (o.hitsides != "front" && o.hitsides != "back" && o.hitsides != "both") {
    report_once(x, "ray option \"hitsides\" must be \"front\", \"back\" or \"both\": \"both\" is used");
    o.hitsides = "both";
  }
  return o;
}

// The seed of a call: the grid's id, the instruction and (unless `per_site`) how many ray calls
// this run made before (a loop calling trace() gets fresh samples on every iteration; gather's
// samples of one statement must share their sequence, so it seeds per site).
std::uint64_t call_seed(Exec& x, bool per_site) {
  std::uint64_t h = mix(x.ctx->grid ? x.ctx->grid->id : 0, static_cast<std::uint64_t>(x.pc) + 1);
  if (!per_site) h = mix(h, x.ctx->ray_calls);
  ++x.ctx->ray_calls;
  return mix(h, static_cast<std::uint64_t>(services(x).ray_level()));
}

// The grid's dPdtime (origins move with the surface) and each point's footprint width,
// sqrt(|dPdu du x dPdv dv|) (the ray cone's start).
void ray_motion_and_width(Exec& x, RayBatch& r) {
  ShadingGrid* g = x.ctx->grid;
  if (!g) return;
  for (int c = 0; c < 3; ++c) r.dPdtime[c] = g->comp(Global::dPdtime, c);
  float* w = x.scratch(kScratchRayWidth, x.stride);
  const float* du = g->comp(Global::du, 0);
  const float* dv = g->comp(Global::dv, 0);
  for (int i = 0; i < x.n; ++i) {
    const V3 a(g->comp(Global::dPdu, 0)[i], g->comp(Global::dPdu, 1)[i], g->comp(Global::dPdu, 2)[i]);
    const V3 b(g->comp(Global::dPdv, 0)[i], g->comp(Global::dPdv, 1)[i], g->comp(Global::dPdv, 2)[i]);
    const float area = a.cross(b).length() * std::abs(du[i] * dv[i]);
    w[i] = std::isfinite(area) ? std::sqrt(area) : 0.0f;
  }
  r.width = w;
}

// Origin/direction operands as arrays (uniform ones broadcast into scratch).
RayBatch rays(Exec& x, int org, int dir) {
  RayBatch r;
  r.n = x.n;
  r.mask = x.all_on ? nullptr : x.mask;
  for (int c = 0; c < 3; ++c) {
    auto arr = [&](int sym, int slot) -> const float* {
      if (x.v(sym)) return x.d(sym) + c * x.cs(sym);
      float* s = x.scratch(slot + c, x.stride);
      std::fill(s, s + x.n, x.d(sym)[c]);
      return s;
    };
    r.org[c] = arr(org, kScratchRayOrigin);
    r.dir[c] = arr(dir, kScratchRayDir);
  }
  ray_motion_and_width(x, r);
  return r;
}

// The batch of a call (P, dir, options from args[first_option] on) with a fresh seed.
RayBatch ray_call(Exec& x, const Instruction& in, int first_option) {
  RayBatch r = rays(x, in.args[1], in.args[2]);
  r.options = ray_options(x, in, first_option);
  r.seed = call_seed(x, false);
  return r;
}

// Writes n-point arrays into a result symbol (varying: masked points; uniform: point 0).
void store(Exec& x, int d, float* const* src, int ncomp) {
  View dv = view(x, d);
  for_points(x, dv.vs != 0, [&](int i) {
    for (int c = 0; c < ncomp; ++c) dv.fr(i, c) = src[c][i];
  });
}

float* scratch3(Exec& x, int slot, float** out) {
  for (int c = 0; c < 3; ++c) out[c] = x.scratch(slot + c, x.stride);
  return out[0];
}

// trace(P, R, options...): colour (or, for the float row, the distance to the hit).
template <bool DIST>
void k_trace(Exec& x, const Instruction& in) {
  int d = in.args[0];
  RayBatch r = ray_call(x, in, 3);
  float* col[3];
  scratch3(x, kScratchRayColour, col);
  float* dist = x.scratch(kScratchRayResult, x.stride);
  if (DIST) services(x).trace(r, nullptr, nullptr, nullptr, dist);  // nothing is shaded
  else services(x).trace(r, col[0], col[1], col[2], dist);
  if (DIST) store(x, d, &dist, 1);
  else store(x, d, col, 3);
}

void k_transmission(Exec& x, const Instruction& in) {
  int d = in.args[0];
  RayBatch r = ray_call(x, in, 3);
  float* col[3];
  scratch3(x, kScratchRayColour, col);
  services(x).transmission(r, col[0], col[1], col[2]);
  store(x, d, col, 3);
}

void k_visibility(Exec& x, const Instruction& in) {
  int d = in.args[0];
  RayBatch r = rays(x, in.args[1], in.args[2]);
  r.seed = call_seed(x, false);
  float* col[3];
  scratch3(x, kScratchRayColour, col);
  services(x).transmission(r, col[0], col[1], col[2]);
  for (int i = 0; i < x.n; ++i) col[0][i] = (col[0][i] + col[1][i] + col[2][i]) / 3.0f;
  store(x, d, col, 1);
}

// occlusion(P, N [, samples], options...)
void k_occlusion(Exec& x, const Instruction& in) {
  int d = in.args[0];
  bool has_samples = in.args.size() > 3 && x.sym(in.args[3]).type.base == BaseType::Float &&
                     (in.args.size() - 4) % 2 == 0;
  RayBatch r = rays(x, in.args[1], in.args[2]);
  RayOptions o = ray_options(x, in, has_samples ? 4 : 3);
  if (!has_samples) {
    bool given = false;
    for_tokvals(x, in, 3, [&](const std::string& name, int) { given |= name == "samples"; });
    if (!given) o.samples = 16;
  } else {
    o.samples = std::clamp(static_cast<int>(x.d(in.args[3])[0]), 1, 4096);
  }
  r.options = o;
  r.seed = call_seed(x, false);
  float* out = x.scratch(kScratchRayResult, x.stride);
  services(x).occlusion(r, out);
  store(x, d, &out, 1);
}

// indirectdiffuse(P, N, samples, options...)
void k_indirectdiffuse(Exec& x, const Instruction& in) {
  int d = in.args[0];
  RayBatch r = ray_call(x, in, 4);
  r.options.samples = std::clamp(static_cast<int>(x.d(in.args[3])[0]), 1, 4096);
  float* col[3];
  scratch3(x, kScratchRayColour, col);
  services(x).indirectdiffuse(r, col[0], col[1], col[2]);
  store(x, d, col, 3);
}

// gather's category: "illuminance" or "samplepattern"; any other is reported (once per call
// site) and taken as "illuminance".
GatherCategory gather_category(Exec& x, int sym) {
  const std::string name = sval(x, sym);
  if (name == "samplepattern") return GatherCategory::SamplePattern;
  if (name != "illuminance")
    report_once(x, "gather category \"" + name + "\" is not \"illuminance\" or \"samplepattern\": \"illuminance\" is used",
                true);
  return GatherCategory::Illuminance;
}

// gather(i, category, P, dir, angle, samples, params...): sample i of the statement's loop.
// Outputs: every token/value pair whose name has a "surface:", "ray:", "primitive:" (and
// "displacement:"/"atmosphere:", which the hit never runs: left unchanged) prefix.
void k_gather(Exec& x, const Instruction& in) {
  int d = in.args[0];
  RayBatch r = rays(x, in.args[3], in.args[4]);
  const GatherCategory category = gather_category(x, in.args[2]);
  r.options = ray_options(x, in, 7);
  r.seed = call_seed(x, true);
  auto arr = [&](int sym, int slot) -> const float* {
    if (x.v(sym)) return x.d(sym);
    float* s = x.scratch(slot, x.stride);
    std::fill(s, s + x.n, x.d(sym)[0]);
    return s;
  };
  const float* index = arr(in.args[1], kScratchGatherIndex);
  const float* angle = arr(in.args[5], kScratchGatherAngle);
  const float* samples = arr(in.args[6], kScratchGatherSamples);
  std::vector<RayOutput> outs;
  std::vector<int> syms;
  std::deque<std::vector<float>> buffers;  // the outputs' working arrays (any number of them)
  for_tokvals(x, in, 7, [&](const std::string& name, int val) {
    const Symbol& s = x.sym(val);
    if (name.find(':') == std::string::npos || s.type.base == BaseType::String || s.type.is_array() ||
        s.type.base == BaseType::Matrix)
      return;
    RayOutput o;
    o.name = name;
    o.components = s.type.ncomp();
    for (int c = 0; c < o.components && c < 3; ++c) {
      o.data[c] = buffers.emplace_back(static_cast<std::size_t>(x.n)).data();
      // unchanged where nothing is written: start from the variable's value
      for (int i = 0; i < x.n; ++i) o.data[c][i] = x.d(val)[c * x.cs(val) + (x.v(val) ? i : 0)];
    }
    outs.push_back(o);
    syms.push_back(val);
  });
  float* hit = x.scratch(kScratchRayResult, x.stride);
  services(x).gather(r, category, index, angle, samples, outs, hit);
  for (std::size_t k = 0; k < outs.size(); ++k) store(x, syms[k], outs[k].data, std::min(outs[k].components, 3));
  store(x, d, &hit, 1);
}

void k_raylevel(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  float level = static_cast<float>(services(x).ray_level());
  for_points(x, d.vs != 0, [&](int i) { d.fr(i) = level; });
}

void k_isshadowray(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  float s = services(x).is_shadow_ray() ? 1.0f : 0.0f;
  for_points(x, d.vs != 0, [&](int i) { d.fr(i) = s; });
}

// rayinfo(name, output): "depth", "label", "shadow" from the renderer; "origin", "direction"
// and "length" from the grid (I runs from the ray's origin to P, for camera and secondary rays).
void k_rayinfo(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  std::string name = sval(x, in.args[1]);
  int out = in.args[2];
  const Symbol& o = x.sym(out);
  bool ok = false;
  ShadingGrid& g = *x.ctx->grid;
  if ((name == "origin" || name == "direction" || name == "length") && !o.type.is_array()) {
    bool triple = o.type.is_triple();
    if ((name == "length") != triple && (triple || o.type.base == BaseType::Float)) {
      View ov = view(x, out);
      for_points(x, ov.vs != 0, [&](int i) {
        V3 I(g.comp(Global::I, 0)[i], g.comp(Global::I, 1)[i], g.comp(Global::I, 2)[i]);
        V3 P(g.comp(Global::P, 0)[i], g.comp(Global::P, 1)[i], g.comp(Global::P, 2)[i]);
        if (name == "length") ov.fr(i) = I.length();
        else ov.set_t(i, name == "origin" ? P - I : (I.length() > 0 ? I / I.length() : I));
      });
      ok = true;
    }
  } else {
    ParamValue v;
    if (name == "depth") v = ParamValue::of_float(name, static_cast<float>(services(x).ray_level()));
    else if (name == "shadow") v = ParamValue::of_float(name, services(x).is_shadow_ray() ? 1.0f : 0.0f);
    bool found = !v.name.empty() || services(x).rayinfo(name, v);
    if (found) {
      View ov = view(x, out);
      if (v.type.base == BaseType::String && o.type.base == BaseType::String && !o.type.is_array() &&
          !v.strings.empty()) {
        for (auto& s : x.str[out]) s = v.strings[0];
        ok = true;
      } else if (v.type.base == BaseType::Float && o.type.base == BaseType::Float && !o.type.is_array() &&
                 !v.floats.empty()) {
        for_points(x, ov.vs != 0, [&](int i) { ov.fr(i) = v.floats[0]; });
        ok = true;
      }
    }
  }
  for_points(x, d.vs != 0, [&](int i) { d.fr(i) = ok ? 1.0f : 0.0f; });
}

}  // namespace

// shadow("raytrace", P, options...) inside a light's illuminate(): 1 - transmission from P
// towards the light's position (the illuminate point: Ps - L). Elsewhere there is no light
// position: 0 (unshadowed) and a one-time report.
void k_shadow_raytrace(Exec& x, const Instruction& in, int first_option) {
  int d = in.args[0];
  LightResult* lr = x.ctx->light_out;
  float* tr[3];
  scratch3(x, kScratchRayColour, tr);
  if (!lr) {
    report_once(x, "shadow(\"raytrace\", ...) outside a light's illuminate(): no light position, 0 is returned");
    for (int i = 0; i < x.n; ++i) tr[0][i] = 0.0f;
    return store(x, d, tr, 1);
  }
  RayBatch r = rays(x, in.args[2], in.args[2]);
  float* end[3];
  scratch3(x, kScratchRayEnd, end);
  const float* ps[3] = {lr->L(0) + 9 * lr->stride, lr->L(0) + 10 * lr->stride, lr->L(0) + 11 * lr->stride};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < x.n; ++i) end[c][i] = ps[c][i] - lr->L(c)[i];
    r.dir[c] = end[c];
  }
  r.options = ray_options(x, in, first_option);
  r.seed = call_seed(x, false);
  services(x).transmission(r, tr[0], tr[1], tr[2]);
  for (int i = 0; i < x.n; ++i) tr[0][i] = 1.0f - (tr[0][i] + tr[1][i] + tr[2][i]) / 3.0f;
  store(x, d, tr, 1);
}

void register_ray_builtins() {
  register_builtin("trace_cppV", &k_trace<false>);
  register_builtin("trace_fppV", &k_trace<true>);
  register_builtin("transmission_cppV", &k_transmission);
  register_builtin("visibility_fpp", &k_visibility);
  register_builtin("occlusion_fpnfV", &k_occlusion);
  register_builtin("occlusion_fpnV", &k_occlusion);
  register_builtin("indirectdiffuse_cpnfV", &k_indirectdiffuse);
  register_builtin("gather_ffspvffV", &k_gather);
  register_builtin("raylevel_f", &k_raylevel);
  register_builtin("isshadowray_f", &k_isshadowray);
  register_builtin("rayinfo_fsOa", &k_rayinfo);
}

}  // namespace slander::detail
