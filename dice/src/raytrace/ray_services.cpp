// RayServices: slander's ray calls answered with Embree (see ray_services.h).
#include "ray_services.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "footprint.h"
#include "sampling.h"

namespace dice::detail {

namespace {

// The ray whose hit is being shaded on this thread (camera rays: level 0).
struct RayState {
  int level = 0;
  bool shadow = false;
  const std::string* label = nullptr;
  float spread = 0;  // the cone spread of the rays whose hits are being shaded
  // The grid being shaded is of footprint stencils of this many points (footprint.h), 1: not.
  int stencil = 1;
};
thread_local RayState t_state;

struct StateGuard {
  RayState saved;
  StateGuard(int level, bool shadow, const std::string* label, float spread) : saved(t_state) {
    t_state = {level, shadow, label, spread, 1};
  }
  ~StateGuard() { t_state = saved; }
};

bool active(const slander::RayBatch& b, int i) { return !b.mask || b.mask[i]; }

V3 at(const float* const* a, int i) { return V3(a[0][i], a[1][i], a[2][i]); }

// Ray calls of a footprint-stencil grid (footprint.h): the stencil's points are there for the
// derivatives of the hit's shading, so only its first point casts the call's rays (where it
// runs the call) and the others take its answers. Without this every level of rays under a
// stencil cast four times the rays (4^depth over the levels).
class StencilCall {
 public:
  explicit StencilCall(const slander::RayBatch& rb) {
    const int k = t_state.stencil;
    if (k <= 1) return;
    for (int i = 0; i < rb.n; ++i)
      if (i % k && active(rb, i) && active(rb, i - i % k)) copied_.push_back(i);
    if (copied_.empty()) return;
    mask_.assign(size_t(rb.n), 0);
    for (int i = 0; i < rb.n; ++i) mask_[size_t(i)] = active(rb, i) ? 1 : 0;
    for (int i : copied_) mask_[size_t(i)] = 0;
    reduced_ = rb;
    reduced_.mask = mask_.data();
  }
  // The batch to run (null: run the given one).
  const slander::RayBatch* reduced() const { return copied_.empty() ? nullptr : &reduced_; }
  // Copies the first points' answers to the others (null arrays skipped).
  void copy(std::initializer_list<float*> outs) const {
    const int k = t_state.stencil;
    for (float* a : outs)
      if (a)
        for (int i : copied_) a[i] = a[i - i % k];
  }

 private:
  std::vector<int> copied_;
  std::vector<std::uint8_t> mask_;
  slander::RayBatch reduced_;
};

V3 unit_or_zero(const V3& v) {
  const float l = v.length();
  return l > 0 && std::isfinite(l) ? v / l : V3(0.0f);
}

HitSides sides_of(const slander::RayOptions& o) {
  return o.hitsides == "front" ? HitSides::Front : o.hitsides == "back" ? HitSides::Back : HitSides::Both;
}

// The next search interval past a hit at t (the same micropolygon, or its neighbour sharing the
// edge, is not found again).
float past(float t) { return t + std::max(1e-6f, t * 1e-5f); }

// Samples of a call made while shading a ray hit: a quarter per level (at least one), so nested
// sampled calls (a glossy surface seeing another) cost about as much as the first level.
int samples_at_level(int samples) {
  const int level = std::min(t_state.level, 15);
  return std::max(1, std::max(1, samples) >> (2 * level));
}

constexpr int kMaxTraceLayers = 8;
constexpr int kMaxShadowLayers = 64;

}  // namespace

RayServices::RayServices(const Scene& scene, slander::Textures* textures, RayScene::ShaderSets sets,
                         slander::DiagnosticSink* sink)
    : Services(scene, textures), scene_(scene), sets_(sets), sink_(sink), rays_(scene, sets, this, sink) {
  if (auto t = scene.options.user.find("trace"); t != scene.options.user.end()) {
    max_depth_ = std::clamp(t->second.get_int("maxdepth", max_depth_), 0, 1000);
    bias_ = std::max(0.0f, t->second.get_float("bias", bias_));
  }
}

RayServices::~RayServices() = default;

float RayServices::ray_time(const slander::RayBatch& rb, int i, int s) const {
  if (!rays_.has_motion()) return 0.0f;
  return rays::unit(rays::mix(rays::mix(rb.seed ^ 0x7f4a7c15ull, uint64_t(i)), uint64_t(s) + 0x3c6ef372ull));
}

V3 RayServices::moved(const slander::RayBatch& rb, int i, const V3& org, float time) const {
  if (!rb.dPdtime[0] || time == 0.0f) return org;
  const HiderOptions& h = scene_.options.hider;
  const V3 v(rb.dPdtime[0][i], rb.dPdtime[1][i], rb.dPdtime[2][i]);
  return org + v * (time * (h.shutter_close - h.shutter_open));
}

void RayServices::start_cone(const slander::RayBatch& rb, int i, float cone, int samples, Ray& ray) const {
  ray.width = rb.width && std::isfinite(rb.width[i]) ? std::max(0.0f, rb.width[i]) : 0.0f;
  if (t_state.level > 0) ray.spread = t_state.spread;
  else if (scene_.camera.perspective()) ray.spread = ray.org.length() > 0 ? ray.width / ray.org.length() : 0.0f;
  else ray.spread = 0;
  if (cone > 0) ray.spread += 2.0f * cone / std::sqrt(float(std::max(1, samples)));
}

int RayServices::ray_level() { return t_state.level; }
bool RayServices::is_shadow_ray() { return t_state.shadow; }

bool RayServices::rayinfo(std::string_view name, slander::ParamValue& out) {
  if (name == "label") {
    out = slander::ParamValue::of_string("label", t_state.label ? *t_state.label : std::string());
    return true;
  }
  if (name == "maxdepth") {
    out = slander::ParamValue::of_float("maxdepth", float(max_depth_));
    return true;
  }
  return false;
}

slander::ShadingEngine& RayServices::engine(int level) {
  auto& stack = engines_.local();
  while (int(stack.size()) <= level) {
    stack.push_back(std::make_unique<slander::ShadingEngine>(this, sink_));
    stack.back()->set_instruction_budget(uint64_t(1) << 34);
  }
  return *stack[size_t(level)];
}

void RayServices::shade_hits(const std::vector<RayHit>& hits, const std::vector<V3>& origins, bool shadow,
                             const std::string& label, uint64_t seed, const AfterShade& after,
                             const std::vector<V3>* dirs, const std::vector<float>* widths, float spread) {
  using slander::Global;
  // Hits grouped by object, in hit order (deterministic).
  std::map<uint32_t, std::vector<size_t>> by_object;
  for (size_t k = 0; k < hits.size(); ++k)
    if (hits[k].hit) by_object[rays_.grid(hits[k].grid).object].push_back(k);
  const int level = t_state.level + 1;
  StateGuard guard(level, shadow, &label, spread);
  slander::ShadingEngine& e = engine(level);
  const HiderOptions& h = scene_.options.hider;
  for (const auto& [object, members] : by_object) {
    const Object& obj = scene_.objects[object];
    const ShaderSet& set = sets_(object);
    // The shading points: one per hit, or a footprint stencil per hit (footprint.h) when the
    // object's shaders take derivatives: a 2 x 2m grid, hit j's points at 4j .. 4j + 3.
    const bool stencil = dirs && widths && needs_derivatives(set.group);
    std::vector<RayHit> pts;
    std::vector<size_t> owner;  // the member each point shades for
    pts.reserve(members.size() * (stencil ? 4 : 1));
    for (size_t j = 0; j < members.size(); ++j) {
      const RayHit& hit = hits[members[j]];
      if (!stencil) {
        pts.push_back(hit);
        owner.push_back(j);
        continue;
      }
      RayHit q[4];
      footprint_stencil(rays_, hit, (*dirs)[members[j]], (*widths)[members[j]], q);
      for (const RayHit& p : q) {
        pts.push_back(p);
        owner.push_back(j);
      }
    }
    const int m = int(pts.size());
    slander::ShadingGrid sg(stencil ? 2 : m, stencil ? m / 2 : 1);
    const Grid& first = rays_.grid(hits[members[0]].grid).grid;
    for (int j = 0; j < m; ++j) {
      const RayHit& hit = pts[size_t(j)];
      const Grid& g = rays_.grid(hit.grid).grid;
      auto put3 = [&](Global gl, const V3& v) { sg.set(gl, j, v.x, v.y, v.z); };
      const V3 P = rays_.position(hit);
      put3(Global::P, P);
      put3(Global::N, RayScene::lerp(g.N, hit));
      put3(Global::Ng, RayScene::lerp(g.Ng, hit));
      put3(Global::dPdu, RayScene::lerp(g.dPdu, hit));
      put3(Global::dPdv, RayScene::lerp(g.dPdv, hit));
      put3(Global::Cs, RayScene::lerp(g.Cs, hit));
      put3(Global::Os, RayScene::lerp(g.Os, hit));
      put3(Global::I, P - origins[members[owner[size_t(j)]]]);
      sg.set(Global::u, j, RayScene::lerp(g.u, hit));
      sg.set(Global::v, j, RayScene::lerp(g.v, hit));
      sg.set(Global::s, j, RayScene::lerp(g.s, hit));
      sg.set(Global::t, j, RayScene::lerp(g.t, hit));
    }
    for (Global gl : {Global::dPdtime, Global::Ci, Global::Oi, Global::E}) sg.fill(gl, 0, 0, 0);
    sg.fill(Global::du, stencil ? 1.0f : 0.0f);  // single hits are not neighbours: derivatives are 0
    sg.fill(Global::dv, stencil ? 1.0f : 0.0f);
    for (int b = 0; stencil && b + 3 < m; b += 4) {  // a stencil's dPdu du, dPdv dv: its edges
      auto at = [&](int k) { return V3(sg.comp(Global::P, 0)[k], sg.comp(Global::P, 1)[k], sg.comp(Global::P, 2)[k]); };
      const V3 eu = at(b + 1) - at(b), ev = at(b + 2) - at(b);
      for (int k = b; k < b + 4; ++k) {
        sg.set(Global::dPdu, k, eu.x, eu.y, eu.z);
        sg.set(Global::dPdv, k, ev.x, ev.y, ev.z);
      }
    }
    sg.fill(Global::time, h.shutter_open);
    for (int j = 0; j < m; ++j)  // the hit's ray time
      sg.set(Global::time, j, h.shutter_open + pts[size_t(j)].time * (h.shutter_close - h.shutter_open));
    sg.fill(Global::dtime, h.shutter_close - h.shutter_open);
    sg.fill(Global::ncomps, 3);
    sg.fill(Global::alpha, 1);
    // Primitive variables (the first hit's grid names them): interpolated, varying.
    for (const GridVar& v : first.vars) {
      slander::PrimVar pv;
      pv.name = v.name;
      slander::BaseType base = v.type == VarType::Color    ? slander::BaseType::Color
                               : v.type == VarType::Point  ? slander::BaseType::Point
                               : v.type == VarType::Vector ? slander::BaseType::Vector
                               : v.type == VarType::Normal ? slander::BaseType::Normal
                               : v.type == VarType::Matrix ? slander::BaseType::Matrix
                               : v.type == VarType::String ? slander::BaseType::String
                                                           : slander::BaseType::Float;
      pv.type = slander::TypeSpec{base, v.array_size > 1 ? v.array_size : 0};
      if (base == slander::BaseType::String) {
        pv.varying = false;
        pv.strings = v.strings;
        sg.primvars.push_back(std::move(pv));
        continue;
      }
      pv.varying = true;
      const size_t nc = size_t(std::max(1, v.components));
      pv.data.assign(nc * size_t(m), 0.0f);
      for (int j = 0; j < m; ++j) {
        const RayHit& hit = pts[size_t(j)];
        const Grid& g = rays_.grid(hit.grid).grid;
        const GridVar* gv = g.find_var(v.name);
        if (!gv || size_t(gv->components) != nc) continue;
        const size_t gn = g.size();
        for (size_t c = 0; c < nc; ++c) {
          float val = 0;
          if (gv->uniform) val = c < gv->data.size() ? gv->data[c] : 0.0f;
          else
            for (int k = 0; k < 4; ++k) val += gv->data[c * gn + hit.idx[k]] * hit.w[k];
          pv.data[c * size_t(m) + size_t(j)] = val;
        }
      }
      sg.primvars.push_back(std::move(pv));
    }
    sg.id = rays::mix(rays::mix(seed, object), uint64_t(level));
    sg.object_to_current = obj.object_to_camera;
    t_state.stencil = stencil ? 4 : 1;  // its ray calls: StencilCall
    if (set.group.surface) e.run_surface(sg, set.group);
    else default_surface(sg);
    if (set.group.atmosphere && !shadow) e.run_atmosphere(sg, set.group);
    after(members, e, sg, stencil ? 4 : 1);
  }
}

void RayServices::radiance(std::vector<Ray>& rays, const slander::RayOptions& o, uint64_t seed, float* r,
                           float* g, float* b, float* dist) {
  using slander::Global;
  const HitSides sides = sides_of(o);
  std::vector<RayHit> hits;
  std::vector<V3> origins;
  for (int layer = 0; layer < kMaxTraceLayers && !rays.empty(); ++layer) {
    hits.assign(rays.size(), RayHit{});
    origins.resize(rays.size());
    for (size_t k = 0; k < rays.size(); ++k) {
      const Ray& ray = rays[k];
      hits[k] = rays_.intersect(RayKind::Trace, ray.org, ray.dir, ray.tnear, ray.tfar, sides, &o.subset, ray.time);
      origins[k] = ray.org;
      if (layer == 0 && dist && hits[k].hit) dist[ray.point] = std::min(dist[ray.point], hits[k].t);
    }
    if (!r) return;
    std::vector<Ray> next;
    std::vector<V3> dirs(rays.size());
    std::vector<float> widths(rays.size(), 0.0f);
    double spread = 0;
    for (size_t k = 0; k < rays.size(); ++k) {
      dirs[k] = rays[k].dir;
      widths[k] = rays[k].width + hits[k].t * rays[k].dir.length() * rays[k].spread;
      spread += rays[k].spread;
    }
    shade_hits(hits, origins, false, o.label, rays::mix(seed, uint64_t(layer)),
               [&](const std::vector<size_t>& members, slander::ShadingEngine&, slander::ShadingGrid& sg, int stride) {
                 for (size_t j = 0; j < members.size(); ++j) {
                   Ray& ray = rays[members[j]];
                   const int i = int(j) * stride;
                   float* out[3] = {r, g, b};
                   float left = 0;
                   for (int c = 0; c < 3; ++c) {
                     out[c][ray.point] += ray.weight * ray.through[c] * sg.comp(Global::Ci, c)[i];
                     ray.through[c] *= std::clamp(1.0f - sg.comp(Global::Oi, c)[i], 0.0f, 1.0f);
                     left = std::max(left, ray.through[c]);
                   }
                   if (left > 0.004f) {
                     Ray cont = ray;
                     cont.tnear = past(hits[members[j]].t);
                     next.push_back(cont);
                   }
                 }
               },
               &dirs, &widths, rays.empty() ? 0.0f : float(spread / double(rays.size())));
    // Keep the continuing rays in a fixed order (by their index in this layer).
    std::sort(next.begin(), next.end(), [](const Ray& a, const Ray& c) {
      return a.point != c.point ? a.point < c.point : a.tnear < c.tnear;
    });
    rays.swap(next);
  }
}

void RayServices::trace(const slander::RayBatch& rb, float* r, float* g, float* b, float* dist) {
  if (const StencilCall sc(rb); sc.reduced()) {
    trace(*sc.reduced(), r, g, b, dist);
    sc.copy({r, g, b, dist});
    return;
  }
  const slander::RayOptions& o = rb.options;
  for (int i = 0; i < rb.n; ++i) {
    if (!active(rb, i)) continue;
    if (r) r[i] = g[i] = b[i] = 0.0f;
    if (dist) dist[i] = 1e30f;
  }
  if (t_state.level >= max_depth_) return;
  const float bias = o.bias >= 0 ? o.bias : bias_;
  // Without a cone (or motion) the rays would all be the same: one.
  const int ns = o.samplecone > 0 || rays_.has_motion() ? samples_at_level(o.samples) : 1;
  std::vector<Ray> rays;
  for (int i = 0; i < rb.n; ++i) {
    if (!active(rb, i)) continue;
    const V3 d = unit_or_zero(at(rb.dir, i));
    if (d == V3(0.0f)) continue;
    const rays::Rotation rot = rays::rotation(rb.seed, uint64_t(i));
    for (int s = 0; s < ns; ++s) {
      Ray ray;
      ray.point = uint32_t(i);
      ray.time = ray_time(rb, i, s);
      ray.org = moved(rb, i, at(rb.org, i), ray.time);
      ray.dir = o.samplecone > 0 ? rays::cone_sample(d, o.samplecone, false, uint32_t(s), uint32_t(ns), rot) : d;
      start_cone(rb, i, o.samplecone, ns, ray);
      ray.tnear = bias;
      ray.tfar = o.maxdist;
      ray.weight = 1.0f / float(ns);
      rays.push_back(ray);
    }
  }
  if (rays.empty()) return;
  radiance(rays, o, rb.seed, r, g, b, dist);
}

void RayServices::indirectdiffuse(const slander::RayBatch& rb, float* r, float* g, float* b) {
  if (const StencilCall sc(rb); sc.reduced()) {
    indirectdiffuse(*sc.reduced(), r, g, b);
    sc.copy({r, g, b});
    return;
  }
  const slander::RayOptions& o = rb.options;
  for (int i = 0; i < rb.n; ++i)
    if (active(rb, i)) r[i] = g[i] = b[i] = 0.0f;
  if (t_state.level >= max_depth_) return;
  const float bias = o.bias >= 0 ? o.bias : bias_;
  const int ns = samples_at_level(o.samples);
  const bool cosine = o.distribution != "uniform";
  std::vector<Ray> rays;
  for (int i = 0; i < rb.n; ++i) {
    if (!active(rb, i)) continue;
    const V3 n = unit_or_zero(at(rb.dir, i));
    if (n == V3(0.0f)) continue;
    const rays::Rotation rot = rays::rotation(rb.seed, uint64_t(i));
    for (int s = 0; s < ns; ++s) {
      Ray ray;
      ray.point = uint32_t(i);
      ray.time = ray_time(rb, i, s);
      ray.org = moved(rb, i, at(rb.org, i), ray.time);
      ray.dir = rays::cone_sample(n, o.coneangle, cosine, uint32_t(s), uint32_t(ns), rot);
      start_cone(rb, i, o.coneangle, ns, ray);
      ray.tnear = bias;
      ray.tfar = o.maxdist;
      ray.weight = 1.0f / float(ns);
      rays.push_back(ray);
    }
  }
  if (!rays.empty()) radiance(rays, o, rb.seed, r, g, b, nullptr);
}

void RayServices::transmission(const slander::RayBatch& rb, float* r, float* g, float* b) {
  if (const StencilCall sc(rb); sc.reduced()) {
    transmission(*sc.reduced(), r, g, b);
    sc.copy({r, g, b});
    return;
  }
  using slander::Global;
  const slander::RayOptions& o = rb.options;
  for (int i = 0; i < rb.n; ++i)
    if (active(rb, i)) r[i] = g[i] = b[i] = 0.0f;
  const float bias = o.bias >= 0 ? o.bias : bias_;
  const int ns = o.samplecone > 0 || rays_.has_motion() ? samples_at_level(o.samples) : 1;  // else the same ray
  const HitSides sides = sides_of(o);
  std::vector<Ray> rays;
  for (int i = 0; i < rb.n; ++i) {
    if (!active(rb, i)) continue;
    const V3 org = at(rb.org, i), seg = at(rb.dir, i) - org;
    const float len = seg.length();
    const bool open = t_state.level >= max_depth_ || !(len > bias) || !std::isfinite(len);
    if (open) {
      r[i] = g[i] = b[i] = 1.0f;
      continue;
    }
    const V3 d = seg / len;
    const rays::Rotation rot = rays::rotation(rb.seed, uint64_t(i));
    for (int s = 0; s < ns; ++s) {
      Ray ray;
      ray.point = uint32_t(i);
      ray.time = ray_time(rb, i, s);
      ray.org = moved(rb, i, org, ray.time);
      ray.dir = o.samplecone > 0 ? rays::cone_sample(d, o.samplecone, false, uint32_t(s), uint32_t(ns), rot) : d;
      start_cone(rb, i, o.samplecone, ns, ray);
      ray.tnear = bias;
      ray.tfar = std::min(len - bias, o.maxdist);
      ray.weight = 1.0f / float(ns);
      rays.push_back(ray);
    }
  }
  std::vector<RayHit> hits, shaded;
  std::vector<V3> origins;
  std::vector<size_t> shaded_ray;
  for (int layer = 0; layer < kMaxShadowLayers && !rays.empty(); ++layer) {
    std::vector<Ray> next;
    shaded.clear(), origins.clear(), shaded_ray.clear();
    for (Ray& ray : rays) {
      const RayHit h = rays_.intersect(RayKind::Transmission, ray.org, ray.dir, ray.tnear, ray.tfar, sides, &o.subset, ray.time);
      if (!h.hit) {
        r[ray.point] += ray.weight * ray.through[0];
        g[ray.point] += ray.weight * ray.through[1];
        b[ray.point] += ray.weight * ray.through[2];
        continue;
      }
      ray.tnear = past(h.t);
      const ShadowMode mode = rays_.attributes(rays_.grid(h.grid).object).shadow;
      const ShadowMode eff = o.hitmode == "shader" ? ShadowMode::Shader
                             : o.hitmode == "primitive" && mode == ShadowMode::Shader ? ShadowMode::Opacity
                                                                                       : mode;
      if (eff == ShadowMode::Opaque) continue;
      if (eff == ShadowMode::Shader) {
        shaded.push_back(h);
        origins.push_back(ray.org);
        shaded_ray.push_back(size_t(&ray - rays.data()));
        continue;
      }
      const V3 os = RayScene::lerp(rays_.grid(h.grid).grid.Os, h);
      float left = 0;
      for (int c = 0; c < 3; ++c) {
        ray.through[c] *= std::clamp(1.0f - os[c], 0.0f, 1.0f);
        left = std::max(left, ray.through[c]);
      }
      if (left > 0.0f) next.push_back(ray);
    }
    if (!shaded.empty()) {
      std::vector<V3> dirs(shaded.size());
      std::vector<float> widths(shaded.size());
      double spread = 0;
      for (size_t k = 0; k < shaded.size(); ++k) {
        const Ray& ray = rays[shaded_ray[k]];
        dirs[k] = ray.dir;
        widths[k] = ray.width + shaded[k].t * ray.spread;
        spread += ray.spread;
      }
      shade_hits(shaded, origins, true, o.label, rays::mix(rb.seed, uint64_t(layer)),
                 [&](const std::vector<size_t>& members, slander::ShadingEngine&, slander::ShadingGrid& sg, int stride) {
                   for (size_t j = 0; j < members.size(); ++j) {
                     Ray& ray = rays[shaded_ray[members[j]]];
                     float left = 0;
                     for (int c = 0; c < 3; ++c) {
                       ray.through[c] *= std::clamp(1.0f - sg.comp(Global::Oi, c)[int(j) * stride], 0.0f, 1.0f);
                       left = std::max(left, ray.through[c]);
                     }
                     if (left > 0.0f) next.push_back(ray);
                   }
                 },
                 &dirs, &widths, float(spread / double(shaded.size())));
      std::sort(next.begin(), next.end(), [](const Ray& a, const Ray& c) {
        return a.point != c.point ? a.point < c.point : a.tnear < c.tnear;
      });
    }
    rays.swap(next);
  }
}

void RayServices::occlusion(const slander::RayBatch& rb, float* out) {
  if (const StencilCall sc(rb); sc.reduced()) {
    occlusion(*sc.reduced(), out);
    sc.copy({out});
    return;
  }
  const slander::RayOptions& o = rb.options;
  const float bias = o.bias >= 0 ? o.bias : bias_;
  const int ns = samples_at_level(o.samples);
  const bool cosine = o.distribution != "uniform";
  const HitSides sides = sides_of(o);
  const bool any_hit = sides == HitSides::Both && o.subset.empty();
  for (int i = 0; i < rb.n; ++i) {
    if (!active(rb, i)) continue;
    out[i] = 0.0f;
    const V3 n = unit_or_zero(at(rb.dir, i));
    if (n == V3(0.0f) || t_state.level >= max_depth_) continue;
    const rays::Rotation rot = rays::rotation(rb.seed, uint64_t(i));
    int blocked = 0;
    for (int s = 0; s < ns; ++s) {
      const float time = ray_time(rb, i, s);
      const V3 p = moved(rb, i, at(rb.org, i), time);
      const V3 d = rays::cone_sample(n, o.coneangle, cosine, uint32_t(s), uint32_t(ns), rot);
      blocked += any_hit ? rays_.occluded(RayKind::Transmission, p, d, bias, o.maxdist, time)
                         : rays_.intersect(RayKind::Transmission, p, d, bias, o.maxdist, sides, &o.subset, time).hit;
    }
    out[i] = float(blocked) / float(ns);
  }
}

void RayServices::gather(const slander::RayBatch& rb, slander::GatherCategory category, const float* index,
                         const float* angle, const float* samples, std::vector<slander::RayOutput>& outputs,
                         float* hit) {
  if (const StencilCall sc(rb); sc.reduced()) {
    gather(*sc.reduced(), category, index, angle, samples, outputs, hit);
    sc.copy({hit});
    for (slander::RayOutput& out : outputs) sc.copy({out.data[0], out.data[1], out.data[2]});
    return;
  }
  using slander::Global;
  const slander::RayOptions& o = rb.options;
  const float bias = o.bias >= 0 ? o.bias : bias_;
  const bool cosine = o.distribution != "uniform";
  const HitSides sides = sides_of(o);
  const bool trace = category == slander::GatherCategory::Illuminance;  // samplepattern: directions only
  std::vector<RayHit> hits(size_t(rb.n));
  std::vector<V3> origins(size_t(rb.n)), dirs(size_t(rb.n));
  std::vector<float> widths(size_t(rb.n), 0.0f);
  double spread_sum = 0;
  int rays_cast = 0;
  for (int i = 0; i < rb.n; ++i) {
    if (!active(rb, i)) continue;
    hit[i] = 0.0f;
    const V3 axis = unit_or_zero(at(rb.dir, i));
    if (axis == V3(0.0f)) continue;
    const uint32_t n = uint32_t(std::clamp(samples[i], 1.0f, 1e6f));
    const uint32_t k = uint32_t(std::clamp(index[i], 0.0f, float(n - 1)));
    const V3 d = rays::cone_sample(axis, std::clamp(angle[i], 0.0f, 3.1415926f), cosine, k, n,
                                   rays::rotation(rb.seed, uint64_t(i)));
    const float time = ray_time(rb, i, int(k));
    origins[size_t(i)] = moved(rb, i, at(rb.org, i), time);
    dirs[size_t(i)] = d;
    if (trace && t_state.level < max_depth_)
      hits[size_t(i)] = rays_.intersect(RayKind::Trace, origins[size_t(i)], d, bias, o.maxdist, sides, &o.subset, time);
    hit[i] = !trace || hits[size_t(i)].hit ? 1.0f : 0.0f;
    Ray cone;
    cone.org = origins[size_t(i)];
    start_cone(rb, i, std::clamp(angle[i], 0.0f, 3.1415926f), int(n), cone);
    widths[size_t(i)] = cone.width + (hits[size_t(i)].hit ? hits[size_t(i)].t : 0.0f) * cone.spread;
    spread_sum += cone.spread;
    ++rays_cast;
  }
  bool shade = false;
  for (slander::RayOutput& out : outputs) {
    const std::string& nm = out.name;
    if (!trace && nm != "ray:direction" && nm != "ray:origin") continue;  // nothing was hit
    shade |= nm.rfind("surface:", 0) == 0;
    for (int i = 0; i < rb.n; ++i) {
      if (!active(rb, i)) continue;
      const RayHit& h = hits[size_t(i)];
      auto put = [&](const V3& v) {
        for (int c = 0; c < out.components && c < 3; ++c) out.data[c][i] = v[c];
      };
      if (nm == "ray:direction") put(dirs[size_t(i)] * (h.hit ? h.t : 1.0f));
      else if (nm == "ray:origin") put(origins[size_t(i)]);
      else if (nm == "ray:length" && out.components == 1) out.data[0][i] = h.hit ? h.t : 1e30f;
      if (!h.hit || nm.rfind("primitive:", 0) != 0) continue;
      const Grid& g = rays_.grid(h.grid).grid;
      const std::string v = nm.substr(10);
      if (out.components == 3) {
        const Vec3Array* a = v == "P" ? &g.P : v == "N" ? &g.N : v == "Ng" ? &g.Ng : v == "Cs" ? &g.Cs
                             : v == "Os" ? &g.Os : v == "dPdu" ? &g.dPdu : v == "dPdv" ? &g.dPdv : nullptr;
        if (a) put(a == &g.P ? rays_.position(h) : RayScene::lerp(*a, h));
      } else if (out.components == 1) {
        const std::vector<float>* a = v == "s" ? &g.s : v == "t" ? &g.t : v == "u" ? &g.u : v == "v" ? &g.v : nullptr;
        if (a) out.data[0][i] = RayScene::lerp(*a, h);
      }
    }
  }
  if (!shade) return;
  shade_hits(hits, origins, false, o.label, rb.seed,
             [&](const std::vector<size_t>& members, slander::ShadingEngine& e, slander::ShadingGrid& sg, int stride) {
               const int m = sg.npoints();  // members.size() * stride
               std::vector<float> vals;
               for (slander::RayOutput& out : outputs) {
                 if (out.name.rfind("surface:", 0) != 0) continue;
                 const std::string v = out.name.substr(8);
                 const int nc = std::min(out.components, 3);
                 vals.assign(size_t(nc) * size_t(m), 0.0f);
                 bool ok = false;
                 if (auto gl = slander::global_from_name(v); gl && slander::global_varying(*gl)) {
                   const int gc = slander::global_type(*gl) == slander::BaseType::Float ? 1 : 3;
                   if (gc == nc) {
                     for (int c = 0; c < nc; ++c)
                       std::copy(sg.comp(*gl, c), sg.comp(*gl, c) + m, vals.begin() + c * m);
                     ok = true;
                   }
                 } else {
                   ok = e.read_parameter(slander::ShaderType::Surface, v, sg, nc, vals.data());
                 }
                 if (!ok) continue;
                 for (size_t j = 0; j < members.size(); ++j)
                   for (int c = 0; c < nc; ++c) out.data[c][members[j]] = vals[size_t(c * m) + j * size_t(stride)];
               }
             },
             &dirs, &widths, rays_cast ? float(spread_sum / rays_cast) : 0.0f);
}

}  // namespace dice::detail
