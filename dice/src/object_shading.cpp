// GridShading: the stages of one diced grid in the render's order (object_shading.h). The
// renderer's shade() and the debugger both go through here.
#include "dice/object_shading.h"

#include <algorithm>
#include <cstring>

#include "shading.h"

namespace dice {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Displacement: return "displacement";
    case Stage::Surface: return "surface";
    case Stage::Atmosphere: return "atmosphere";
    case Stage::Done: return "done";
  }
  return "?";
}

namespace {

// time, dtime (the shutter interval) and dPdtime (P's change over the motion samples per unit
// time) for a moving grid; static grids keep 0.
void fill_motion_globals(const HiderOptions& h, const Grid& g, slander::ShadingGrid& sg) {
  using slander::Global;
  sg.fill(Global::time, h.shutter_open);
  sg.fill(Global::dtime, h.shutter_close - h.shutter_open);
  const float span = g.motion_times.back() - g.motion_times.front();
  if (!(span > 0)) return;
  const Vec3Array& last = g.motion_P.back();
  for (int c = 0; c < 3; ++c) {
    const std::vector<float>& a = c == 0 ? g.P.x : c == 1 ? g.P.y : g.P.z;
    const std::vector<float>& b = c == 0 ? last.x : c == 1 ? last.y : last.z;
    float* out = sg.comp(Global::dPdtime, c);
    const size_t n = g.size();
    for (size_t i = 0; i < n; ++i) out[i] = (b[i] - a[i]) / span;
    if (sg.twin_time > 0) std::memcpy(out + n, out, n * sizeof(float));
  }
}

bool is_moving(const Grid& g) { return g.motion_times.size() >= 2 && g.motion_P.size() + 1 == g.motion_times.size(); }

// Does a shader of the set call Dtime (its moving grids are shaded as time twins)?
bool uses_dtime(const slander::ShaderGroup& group) {
  auto calls = [](const slander::ShaderInstance* s) { return s && s->program && s->program->uses_dtime(); };
  if (calls(group.displacement) || calls(group.surface) || calls(group.atmosphere)) return true;
  return std::any_of(group.lights.begin(), group.lights.end(), calls);
}

// A shader calling Dtime sees a moving grid twice: at shutter open, then (rows nv..2nv) with P at
// the last motion sample; what the renderer keeps comes from the first half. The time between
// the halves, or 0 when the grid is not shaded as a twin.
float twin_span(const Grid& g, const slander::ShaderGroup& group) {
  if (!is_moving(g)) return 0.0f;
  const float span = g.motion_times.back() - g.motion_times.front();
  return span > 0 && uses_dtime(group) ? span : 0.0f;
}

// Sides 1, per micropolygon: its geometric normal (the cross product of its mean u and v
// edges, oriented as the grid's Ng is to dPdu x dPdv) must face the eye at its centre. Fills
// `hidden` (one flag per micropolygon, left empty when every one is visible); false when every
// micropolygon faces away (the grid is culled).
bool sides_cull(const Grid& g, bool persp, std::vector<std::uint8_t>& hidden) {
  const int nu = g.nu, nv = g.nv;
  if (nu < 2 || nv < 2) return false;
  // The grid's orientation (flipped or not), decided by all its points so poles do not matter.
  double orient = 0;
  for (size_t i = 0; i < g.size(); ++i) orient += double((g.dPdu.get(i) % g.dPdv.get(i)) ^ g.Ng.get(i));
  const float sign = orient < 0 ? -1.0f : 1.0f;
  hidden.assign(size_t(nu - 1) * size_t(nv - 1), 0);
  size_t visible = 0;
  for (int v = 0; v + 1 < nv; ++v)
    for (int u = 0; u + 1 < nu; ++u) {
      const size_t i00 = g.index(u, v), i10 = i00 + 1, i01 = i00 + size_t(nu), i11 = i01 + 1;
      const V3 p00 = g.P.get(i00), p10 = g.P.get(i10), p01 = g.P.get(i01), p11 = g.P.get(i11);
      const V3 n = ((p10 - p00) + (p11 - p01)) % ((p01 - p00) + (p11 - p10)) * sign;
      const V3 eye = persp ? (p00 + p10 + p01 + p11) * 0.25f : V3(0, 0, 1);
      const bool front = (n ^ eye) <= 0;
      hidden[size_t(v) * size_t(nu - 1) + size_t(u)] = front ? 0 : 1;
      visible += front;
    }
  if (visible == hidden.size()) hidden.clear();
  return visible > 0;
}

}  // namespace

GridShading::GridShading(detail::StageHost& host, const Primitive& p, Grid& g, std::unique_ptr<Grid> owned)
    : host_(host), g_(&g), owned_(std::move(owned)),
      sg_(g.nu, twin_span(g, host.stage_shaders(p.object).group) > 0 ? 2 * g.nv : g.nv), object_id_(p.object + 1),
      object_(p.object), key_(p.key) {
  const Scene& scene = host_.stage_scene();
  const Object& obj = scene.objects[object_];
  sg_.twin_time = twin_span(g, group());
  detail::fill_shading_grid(g, obj, scene.camera.perspective(), object_id_, key_, sg_);
  if (sg_.twin_time > 0) detail::set_positions(g.motion_P.back(), scene.camera.perspective(), g.size(), sg_);
  moving_ = is_moving(g);
  if (moving_) fill_motion_globals(scene.options.hider, g, sg_);
  if (moving_ && group().displacement) undisplaced_ = g.P;
  pass_empty_stages();
}

GridShading::~GridShading() = default;

const slander::ShaderGroup& GridShading::group() const { return host_.stage_shaders(object_).group; }
const std::vector<GridLight>& GridShading::lights() const { return host_.stage_shaders(object_).light_names; }

const slander::ShaderInstance* GridShading::shader() const {
  const slander::ShaderGroup& gr = group();
  switch (stage_) {
    case Stage::Displacement: return gr.displacement;
    case Stage::Surface: return gr.surface;
    case Stage::Atmosphere: return gr.atmosphere;
    case Stage::Done: return nullptr;
  }
  return nullptr;
}

// Moves past the stages that have nothing to run here (no shader, or one flagged as a runaway
// this frame), doing what the render does in their place.
void GridShading::pass_empty_stages() {
  const detail::ShaderSet& set = host_.stage_shaders(object_);
  for (;;) {
    switch (stage_) {
      case Stage::Displacement:
        if (set.group.displacement && !set.displacement_runaway.load(std::memory_order_relaxed)) return;
        after_displacement();
        break;
      case Stage::Surface:
        if (set.group.surface && !set.surface_runaway.load(std::memory_order_relaxed)) return;
        detail::default_surface(sg_);
        stage_ = Stage::Atmosphere;
        break;
      case Stage::Atmosphere:
        if (set.group.atmosphere && !set.atmosphere_runaway.load(std::memory_order_relaxed)) return;
        stage_ = Stage::Done;
        break;
      case Stage::Done: return;
    }
  }
}

// Sides 1 culling (after displacement moved P): the grid is culled, or goes on to its surface.
void GridShading::after_displacement() {
  const Scene& scene = host_.stage_scene();
  if (scene.objects[object_].attributes->sides == 1 && !sides_cull(*g_, scene.camera.perspective(), hidden_)) {
    culled_ = true;
    stage_ = Stage::Done;
    return;
  }
  stage_ = Stage::Surface;
}

void GridShading::run(slander::ShadingEngine& engine) {
  if (stage_ == Stage::Done) return;
  const slander::ShaderGroup& gr = group();
  bool ok = true;
  switch (stage_) {
    case Stage::Displacement: ok = engine.run_displacement(sg_, gr); break;
    case Stage::Surface: ok = engine.run_surface(sg_, gr); break;
    case Stage::Atmosphere: ok = engine.run_atmosphere(sg_, gr); break;
    case Stage::Done: break;
  }
  finish_stage(ok, !ok && engine.last_run_out_of_budget());
}

void GridShading::complete(bool ok, bool out_of_budget) {
  if (stage_ != Stage::Done) finish_stage(ok, out_of_budget);
}

void GridShading::finish_stage(bool ok, bool out_of_budget) {
  const detail::ShaderSet& set = host_.stage_shaders(object_);
  switch (stage_) {
    case Stage::Displacement: {
      if (!ok) host_.note_runaway(out_of_budget, *set.group.displacement, set.displacement_runaway);
      // The displaced P, re-snapped at the grid's edges so neighbours still meet.
      using slander::Global;
      Grid& g = *g_;
      const size_t n = g.size();
      for (size_t i = 0; i < n; ++i) {
        g.P.x[i] = sg_.comp(Global::P, 0)[i];
        g.P.y[i] = sg_.comp(Global::P, 1)[i];
        g.P.z[i] = sg_.comp(Global::P, 2)[i];
      }
      g.snap_edges();
      std::memcpy(sg_.comp(Global::P, 0), g.P.x.data(), n * sizeof(float));
      std::memcpy(sg_.comp(Global::P, 1), g.P.y.data(), n * sizeof(float));
      std::memcpy(sg_.comp(Global::P, 2), g.P.z.data(), n * sizeof(float));
      if (host_.stage_scene().camera.perspective()) {
        std::memcpy(sg_.comp(Global::I, 0), g.P.x.data(), n * sizeof(float));
        std::memcpy(sg_.comp(Global::I, 1), g.P.y.data(), n * sizeof(float));
      }
      std::memcpy(sg_.comp(Global::I, 2), g.P.z.data(), n * sizeof(float));
      // The displacement (computed once, at shutter open) moves every motion sample alike.
      if (moving_)
        for (Vec3Array& pk : g.motion_P)
          for (size_t i = 0; i < n; ++i) {
            pk.x[i] += g.P.x[i] - undisplaced_.x[i];
            pk.y[i] += g.P.y[i] - undisplaced_.y[i];
            pk.z[i] += g.P.z[i] - undisplaced_.z[i];
          }
      if (sg_.twin_time > 0)
        detail::set_positions(g.motion_P.back(), host_.stage_scene().camera.perspective(), n, sg_);
      after_displacement();
      break;
    }
    case Stage::Surface:
      if (!ok && host_.note_runaway(out_of_budget, *set.group.surface, set.surface_runaway))
        detail::default_surface(sg_);
      stage_ = Stage::Atmosphere;
      break;
    case Stage::Atmosphere:
      if (!ok) host_.note_runaway(out_of_budget, *set.group.atmosphere, set.atmosphere_runaway);
      stage_ = Stage::Done;
      break;
    case Stage::Done: return;
  }
  pass_empty_stages();
}

void GridShading::raster_positions(std::vector<float>& xy) const {
  const int n = sg_.npoints();
  const Camera& cam = host_.stage_scene().camera;
  xy.resize(size_t(n) * 2);
  for (int i = 0; i < n; ++i) {
    const V3 p(sg_.comp(slander::Global::P, 0)[i], sg_.comp(slander::Global::P, 1)[i],
               sg_.comp(slander::Global::P, 2)[i]);
    const V3 r = cam.to_raster(p);
    xy[size_t(i) * 2] = r.x, xy[size_t(i) * 2 + 1] = r.y;
  }
}

}  // namespace dice
