// RayScene: tessellation of the scene for rays and the two Embree scenes (see ray_scene.h).
#include "ray_scene.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "../shading.h"

namespace dice::detail {

RayAttributes ray_attributes(const Attributes& a) {
  RayAttributes r;
  ShadowMode hitmode = ShadowMode::Opacity;  // "shade" "transmissionhitmode" "primitive"
  if (auto sh = a.user.find("shade"); sh != a.user.end())
    if (sh->second.get_string("transmissionhitmode", "primitive") == "shader") hitmode = ShadowMode::Shader;
  r.shadow = hitmode;
  if (auto vis = a.user.find("visibility"); vis != a.user.end()) {
    const ribparse::ParamList& p = vis->second;
    r.camera = p.get_int("camera", 1) != 0;
    r.trace = p.get_int("trace", 1) != 0;
    if (const ribparse::Param* t = p.peek("transmission")) {
      if (!t->strings.empty()) {
        // The PRMan 12 string forms.
        const std::string& s = t->strings[0];
        r.shadow = s == "transparent" ? ShadowMode::Transparent
                   : s == "opaque"    ? ShadowMode::Opaque
                   : s == "shader"    ? ShadowMode::Shader
                                      : ShadowMode::Opacity;  // "Os"
      } else if (p.get_int("transmission", 1) == 0) {
        r.shadow = ShadowMode::Transparent;
      }
    }
  }
  if (auto g = a.user.find("grouping"); g != a.user.end()) {
    std::istringstream in(g->second.get_string("membership", ""));
    for (std::string w; in >> w;) r.membership.push_back(w[0] == '+' ? w.substr(1) : w);
  }
  return r;
}

namespace {

// Embree calls this for every candidate hit when a filter is set in the context.
struct FilterContext {
  RTCIntersectContext ctx;  // first member: Embree hands us a pointer to it
  const RayScene* scene = nullptr;
  HitSides sides = HitSides::Both;
  const std::string* subset = nullptr;
};

void corner_weights(const RayGrid& g, unsigned prim, float u, float v, RayHit& h) {
  const uint32_t* q = &g.quads[size_t(prim) * 4];
  for (int k = 0; k < 4; ++k) h.idx[k] = q[k];
  // Embree's quad: triangles (v0, v1, v3) and (v2, v3, v1), u along v0->v1, v along v0->v3.
  if (u + v <= 1.0f) {
    h.w[0] = 1.0f - u - v, h.w[1] = u, h.w[2] = 0.0f, h.w[3] = v;
  } else {
    h.w[0] = 0.0f, h.w[1] = 1.0f - v, h.w[2] = u + v - 1.0f, h.w[3] = 1.0f - u;
  }
}

void filter_hits(const RTCFilterFunctionNArguments* a) {
  const auto* fc = reinterpret_cast<const FilterContext*>(a->context);
  for (unsigned i = 0; i < a->N; ++i) {
    if (a->valid[i] != -1) continue;
    const unsigned geom = RTCHitN_geomID(a->hit, a->N, i);
    const RayGrid& g = fc->scene->grid(geom);
    if (fc->subset) {
      const auto& m = fc->scene->attributes(g.object).membership;
      if (std::find(m.begin(), m.end(), *fc->subset) == m.end()) {
        a->valid[i] = 0;
        continue;
      }
    }
    if (fc->sides != HitSides::Both) {
      RayHit h;
      corner_weights(g, RTCHitN_primID(a->hit, a->N, i), RTCHitN_u(a->hit, a->N, i),
                     RTCHitN_v(a->hit, a->N, i), h);
      const V3 ng = RayScene::lerp(g.grid.Ng, h);
      const V3 d(RTCRayN_dir_x(a->ray, a->N, i), RTCRayN_dir_y(a->ray, a->N, i),
                 RTCRayN_dir_z(a->ray, a->N, i));
      const bool front = (ng ^ d) < 0;
      if (front != (fc->sides == HitSides::Front)) a->valid[i] = 0;
    }
  }
}

RTCRayHit make_ray(const V3& org, const V3& dir, float tnear, float tfar, float time) {
  RTCRayHit rh;
  rh.ray.org_x = org.x, rh.ray.org_y = org.y, rh.ray.org_z = org.z;
  rh.ray.dir_x = dir.x, rh.ray.dir_y = dir.y, rh.ray.dir_z = dir.z;
  rh.ray.tnear = tnear, rh.ray.tfar = tfar;
  rh.ray.time = std::clamp(time, 0.0f, 1.0f);
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

constexpr int kMaxSplitDepth = 40;

// Set while this thread builds the scene: a displacement shader that casts a ray then sees
// nothing (instead of waiting for the build it is part of).
thread_local bool t_building = false;

}  // namespace

RayScene::RayScene(const Scene& scene, ShaderSets sets, slander::RendererServices* services,
                   slander::DiagnosticSink* sink)
    : scene_(scene), sets_(std::move(sets)), services_(services), sink_(sink) {
  for (const Object& o : scene_.objects) attrs_.push_back(ray_attributes(*o.attributes));
}

RayScene::~RayScene() {
  for (RTCScene& s : scenes_)
    if (s) rtcReleaseScene(s);
  if (device_) rtcReleaseDevice(device_);
}

size_t RayScene::micropolygons() const {
  size_t n = 0;
  for (const RayGrid& g : grids_) n += g.quads.size() / 4;
  return n;
}

void RayScene::build() {
  scene_for(RayKind::Trace);
  scene_for(RayKind::Transmission);
}

namespace {

// The grid's vertices at `steps` times evenly spread over the shutter, the motion samples
// interpolated linearly (held at their ends outside them), displacement (P - undisplaced) added.
void fill_steps(const Grid& g, const Vec3Array& undisplaced, float so, float sc, int steps, RayGrid& rg) {
  const size_t n = g.size();
  rg.time_steps = steps;
  rg.vertices.assign(3 * n * size_t(steps) + 1, 0.0f);
  const std::vector<float>& mt = g.motion_times;
  auto sample = [&](size_t k) -> const Vec3Array& { return k == 0 ? (undisplaced.size() ? undisplaced : g.P) : g.motion_P[k - 1]; };
  for (int step = 0; step < steps; ++step) {
    const float time = steps == 1 ? so : so + (sc - so) * float(step) / float(steps - 1);
    size_t k = 0;
    while (k + 2 < mt.size() && time > mt[k + 1]) ++k;
    float a = 0;
    if (mt.size() >= 2 && mt[k + 1] > mt[k]) a = std::clamp((time - mt[k]) / (mt[k + 1] - mt[k]), 0.0f, 1.0f);
    const bool one = mt.size() < 2 || g.motion_P.empty();
    const Vec3Array& A = one ? g.P : sample(k);
    const Vec3Array& B = one ? g.P : sample(k + 1);
    float* out = rg.vertices.data() + size_t(step) * 3 * n;
    for (size_t i = 0; i < n; ++i) {
      V3 p = one ? g.P.get(i) : A.get(i) * (1 - a) + B.get(i) * a;
      if (!one && undisplaced.size()) p += g.P.get(i) - undisplaced.get(i);
      out[3 * i] = p.x, out[3 * i + 1] = p.y, out[3 * i + 2] = p.z;
    }
  }
}

}  // namespace

void RayScene::motion_steps(const Grid& g, const Vec3Array& undisplaced, RayGrid& rg) const {
  const HiderOptions& h = scene_.options.hider;
  const float so = h.shutter_open, sc = h.shutter_close;
  const std::vector<float>& mt = g.motion_times;
  int steps = 1;
  if (!g.motion_P.empty() && mt.size() == g.motion_P.size() + 1 && sc > so) {
    const size_t m = mt.size();
    bool even = std::abs(mt.front() - so) <= 1e-6f * (sc - so) && std::abs(mt.back() - sc) <= 1e-6f * (sc - so);
    for (size_t k = 0; even && k < m; ++k)
      even = std::abs(mt[k] - (so + (sc - so) * float(k) / float(m - 1))) <= 1e-5f * (sc - so);
    steps = even ? int(m) : std::clamp(int(4 * (m - 1) + 1), 2, 129);
  }
  fill_steps(g, undisplaced, so, sc, steps, rg);
}

V3 RayScene::position(const RayHit& h) const {
  const RayGrid& rg = grids_[h.grid];
  if (rg.time_steps <= 1) return lerp(rg.grid.P, h);
  const size_t n = rg.grid.size();
  const float f = std::clamp(h.time, 0.0f, 1.0f) * float(rg.time_steps - 1);
  const int s0 = std::min(int(f), rg.time_steps - 2);
  const float a = f - float(s0);
  V3 p(0.0f);
  for (int k = 0; k < 4; ++k) {
    const float* v0 = rg.vertices.data() + size_t(s0) * 3 * n + 3 * size_t(h.idx[k]);
    const float* v1 = v0 + 3 * n;
    p += V3(v0[0] * (1 - a) + v1[0] * a, v0[1] * (1 - a) + v1[1] * a, v0[2] * (1 - a) + v1[2] * a) * h.w[k];
  }
  return p;
}

void RayScene::tessellate() {
  const Camera& cam = scene_.camera;
  Box3 all;
  for (const Object& o : scene_.objects)
    for (const auto& p : o.primitives) all.extendBy(p->bound());
  const float diag = all.isEmpty() ? 1.0f : (all.max - all.min).length();
  const float behind_size = diag / 16.0f;  // pieces out of view
  const float tiny = diag / 256.0f;        // never split below this
  slander::ShadingEngine engine(services_, sink_);
  std::vector<PrimitivePtr> children;
  for (uint32_t oi = 0; oi < scene_.objects.size(); ++oi) {
    const Object& obj = scene_.objects[oi];
    const RayAttributes& ra = attrs_[oi];
    // An area light's surface is diced even when rays do not see it (it is sampled).
    if (obj.attributes->lod_hidden ||
        (!ra.trace && ra.shadow == ShadowMode::Transparent && obj.attributes->area_light < 0))
      continue;
    const ShaderSet& set = sets_(oi);
    DiceSettings ds;
    ds.camera = &cam;
    ds.shading_rate = std::max(obj.attributes->shading_rate, 1e-3f) * 4.0f;
    ds.max_grid_size = scene_.options.grid_size;
    std::vector<std::shared_ptr<const Primitive>> stack(obj.primitives.rbegin(), obj.primitives.rend());
    while (!stack.empty()) {
      std::shared_ptr<const Primitive> p = std::move(stack.back());
      stack.pop_back();
      const Box3 b = p->bound();
      if (b.isEmpty()) continue;
      const int depth = p->key.depth();
      const float size = (b.max - b.min).length();
      // In view (in front of the eye, over the picture or near it): the camera's estimate.
      bool in_view = !cam.perspective() || b.min.z > cam.near_clip();
      if (in_view) {
        const Box2 r = cam.raster_bound(b);
        const float w = float(cam.xres()), h = float(cam.yres());
        in_view = r.max.x > -w && r.min.x < 2 * w && r.max.y > -h && r.min.y < 2 * h;
      }
      DiceEstimate e = p->estimate(ds);
      const bool group = !e.diceable && e.nu == 0;  // groups and procedurals: always split
      bool split;
      if (group) {
        split = true;
      } else if (in_view) {
        split = !e.diceable && size > tiny;
      } else {
        split = size > behind_size;
        e.nu = e.nv = 9;
        e.diceable = true;
        e.split_u = depth % 2 == 0;
      }
      if (split && depth >= kMaxSplitDepth) {
        if (group) continue;
        split = false;
      }
      if (split) {
        children.clear();
        p->split(e, children);
        for (auto it = children.rbegin(); it != children.rend(); ++it)
          stack.push_back(std::shared_ptr<const Primitive>(std::move(*it)));
        continue;
      }
      // Not diceable but small (or too deep): clamp the grid to the size limit.
      e.nu = std::clamp(e.nu, 2, 1 << 12), e.nv = std::clamp(e.nv, 2, 1 << 12);
      while (int64_t(e.nu - 1) * (e.nv - 1) > ds.max_grid_size && (e.nu > 2 || e.nv > 2)) {
        if (e.nu >= e.nv) e.nu = (e.nu - 1) / 2 + 1;
        else e.nv = (e.nv - 1) / 2 + 1;
      }
      RayGrid rg;
      rg.object = oi;
      if (!p->dice(ds, e, rg.grid)) continue;
      Grid& g = rg.grid;
      const size_t n = g.size();
      if (g.nu < 2 || g.nv < 2) continue;
      Vec3Array undisplaced;  // the motion samples move P before displacement
      if (set.group.displacement && !g.motion_P.empty()) undisplaced = g.P;
      if (set.group.displacement) {
        using slander::Global;
        slander::ShadingGrid sg(g.nu, g.nv);
        fill_shading_grid(g, obj, cam.perspective(), oi + 1, p->key, sg);
        engine.run_displacement(sg, set.group);
        for (size_t i = 0; i < n; ++i) {
          g.P.set(i, V3(sg.comp(Global::P, 0)[i], sg.comp(Global::P, 1)[i], sg.comp(Global::P, 2)[i]));
          g.N.set(i, V3(sg.comp(Global::N, 0)[i], sg.comp(Global::N, 1)[i], sg.comp(Global::N, 2)[i]));
        }
      }
      // What shading hits needs stays; the hider's arrays go.
      g.Ci = Vec3Array(), g.Oi = Vec3Array(), g.raster = Vec3Array();
      motion_steps(g, undisplaced, rg);
      moving_ = moving_ || rg.time_steps > 1;
      g.motion_P.clear();
      rg.quads.reserve(g.micropolygons() * 4);
      for (int v = 0; v + 1 < g.nv; ++v)
        for (int u = 0; u + 1 < g.nu; ++u) {
          const uint32_t i00 = uint32_t(g.index(u, v));
          rg.quads.insert(rg.quads.end(), {i00, i00 + 1, i00 + 1 + uint32_t(g.nu), i00 + uint32_t(g.nu)});
        }
      grids_.push_back(std::move(rg));
    }
  }
}

RTCScene RayScene::scene_for(RayKind kind) const {
  if (t_building) return nullptr;
  auto* self = const_cast<RayScene*>(this);
  const int k = int(kind);
  std::call_once(built_[k], [self, k] {
    // No stealing of the renderer's other tasks while building (they may wait on this scene).
    tbb::this_task_arena::isolate([self, k] {
      std::call_once(self->tessellated_, [self] {
        t_building = true;
        self->tessellate();
        t_building = false;
        self->device_ = rtcNewDevice(nullptr);
      });
      RTCScene s = rtcNewScene(self->device_);
      rtcSetSceneFlags(s, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
      rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_MEDIUM);
      for (uint32_t i = 0; i < self->grids_.size(); ++i) {
        const RayGrid& rg = self->grids_[i];
        const RayAttributes& ra = self->attrs_[rg.object];
        if (k == int(RayKind::Trace) ? !ra.trace : ra.shadow == ShadowMode::Transparent) continue;
        RTCGeometry geom = rtcNewGeometry(self->device_, RTC_GEOMETRY_TYPE_QUAD);
        if (rg.time_steps > 1) rtcSetGeometryTimeStepCount(geom, unsigned(rg.time_steps));
        for (int step = 0; step < rg.time_steps; ++step)
          rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, unsigned(step), RTC_FORMAT_FLOAT3,
                                     rg.vertices.data(), size_t(step) * 3 * sizeof(float) * rg.grid.size(),
                                     3 * sizeof(float), rg.grid.size());
        rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, rg.quads.data(), 0,
                                   4 * sizeof(uint32_t), rg.quads.size() / 4);
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(s, geom, i);
        rtcReleaseGeometry(geom);
      }
      rtcCommitScene(s);
      self->scenes_[k] = s;
    });
  });
  return scenes_[k];
}

RayHit RayScene::intersect(RayKind kind, const V3& org, const V3& dir, float tnear, float tfar,
                           HitSides sides, const std::string* subset, float time) const {
  RayHit out;
  RTCScene s = scene_for(kind);
  if (!s || !(tfar > tnear)) return out;
  FilterContext fc;
  rtcInitIntersectContext(&fc.ctx);
  fc.scene = this;
  fc.sides = sides;
  fc.subset = subset && !subset->empty() ? subset : nullptr;
  if (fc.sides != HitSides::Both || fc.subset) fc.ctx.filter = &filter_hits;
  RTCRayHit rh = make_ray(org, dir, tnear, tfar, time);
  rtcIntersect1(s, &fc.ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.t = rh.ray.tfar;
  out.grid = rh.hit.geomID;
  out.time = rh.ray.time;
  corner_weights(grids_[out.grid], rh.hit.primID, rh.hit.u, rh.hit.v, out);
  return out;
}

bool RayScene::occluded(RayKind kind, const V3& org, const V3& dir, float tnear, float tfar, float time) const {
  RTCScene s = scene_for(kind);
  if (!s || !(tfar > tnear)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r = make_ray(org, dir, tnear, tfar, time).ray;
  rtcOccluded1(s, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

}  // namespace dice::detail
