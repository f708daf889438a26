// The bucket renderer (see renderer.h for the flow). Pieces are culled, eye-split, split or
// diced here; grids are shaded through slander, projected, and inserted into each overlapped
// bucket's SampleBuffer. Buckets run in anti-diagonal waves with their inputs sorted by piece key;
// a finished bucket is resolved and the Imager shader (if any) runs over its pixels.
#include "dice/renderer.h"

#include "dice/object_shading.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>

#include "bucket_queue.h"
#include "dice/output/sample_buffer.h"
#include "raytrace/area_light.h"
#include "raytrace/ray_services.h"
#include "shading.h"

namespace dice {

namespace {
// Split levels (bits of the piece key's path) before a piece is diced as it is: one child adds
// at most 31 bits (child_key), so 96 keeps every key within PieceKey::kMaxDepth.
constexpr int kMaxSplitDepth = 96;
static_assert(kMaxSplitDepth + 31 <= PieceKey::kMaxDepth);

// CPU time of the calling thread (descheduled time excluded), for the per-bucket cost figures.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// An AOV named after a shader's output variable: the surface's, else the atmosphere's, else the
// displacement's (the order in which a later stage overrides an earlier one's meaning).
bool read_output_variable(const slander::ShadingEngine& e, const slander::ShadingGrid& sg,
                          const std::string& name, int components, float* out) {
  using slander::ShaderType;
  for (ShaderType st : {ShaderType::Surface, ShaderType::Volume, ShaderType::Displacement})
    if (e.read_parameter(st, name, sg, components, out)) return true;
  return false;
}

// read_output_variable for the first n points of the grid (all of it, or a time twin's first half).
bool read_output_first_half(const slander::ShadingEngine& e, const slander::ShadingGrid& sg,
                            const std::string& name, int components, size_t n, std::vector<float>& out) {
  const size_t np = size_t(sg.npoints());
  if (np == n) return read_output_variable(e, sg, name, components, out.data());
  std::vector<float> all(size_t(components) * np);
  if (!read_output_variable(e, sg, name, components, all.data())) return false;
  for (size_t c = 0; c < size_t(components); ++c) std::copy_n(all.begin() + std::ptrdiff_t(c * np), n, out.begin() + std::ptrdiff_t(c * n));
  return true;
}
}  // namespace

// A shaded grid in raster space, kept until every bucket it overlaps has sampled it.
struct ShadedGrid {
  PieceKey key;
  int nu = 0, nv = 0;
  uint32_t object_id = 0;
  bool matte = false, flat = false;
  int csg_node = -1;
  float lod_lo = 0, lod_hi = 1;
  std::vector<float> x, y, z, ci[3], oi[3];
  // Motion: raster x, y and depth at every motion time, time-major (empty: static).
  std::vector<float> times, tx, ty, tz;
  std::vector<std::uint8_t> hidden;  // Sides 1: micropolygons facing away (empty: none)
  std::vector<std::string> aov_names;
  std::vector<int> aov_components;
  std::vector<std::vector<float>> aov_data;  // components × npoints each
  size_t bytes = 0;
  std::atomic<size_t>* live = nullptr;
  ~ShadedGrid() {
    if (live) live->fetch_sub(bytes);
  }
  void insert_into(SampleBuffer& buf) const {
    MicroGrid m;
    m.nu = nu, m.nv = nv;
    m.x = x.data(), m.y = y.data(), m.z = z.data();
    for (int c = 0; c < 3; ++c) m.ci[c] = ci[c].data(), m.oi[c] = oi[c].data();
    std::vector<MicroGridAov> aovs(aov_names.size());
    size_t n = size_t(nu) * size_t(nv);
    for (size_t k = 0; k < aovs.size(); ++k) {
      aovs[k].name = aov_names[k];
      aovs[k].components = aov_components[k];
      for (int c = 0; c < aov_components[k] && c < 3; ++c)
        aovs[k].data[c] = aov_data[k].data() + size_t(c) * n;
    }
    m.aovs = aovs;
    m.object_id = object_id;
    m.matte = matte;
    m.flat = flat;
    m.csg_node = csg_node;
    m.lod_lo = lod_lo, m.lod_hi = lod_hi;
    if (times.size() >= 2) {
      m.ntimes = int(times.size());
      m.times = times.data();
      m.tx = tx.data(), m.ty = ty.data(), m.tz = tz.data();
    }
    if (!hidden.empty()) m.hidden = hidden.data();
    buf.insert(m);
  }
};

struct Renderer::Impl : detail::StageHost {
  const Scene& scene;
  ribparse::DiagnosticSink& sink;
  detail::SharedSink shared_sink;
  std::unique_ptr<slander::Textures> textures;
  std::unique_ptr<detail::Services> services;
  std::vector<std::unique_ptr<slander::ShaderInstance>> lights;
  std::unique_ptr<slander::ShaderInstance> imager;  // Options' Imager; null: none
  std::atomic<bool> imager_runaway{false};
  std::map<const Attributes*, std::unique_ptr<detail::ShaderSet>> sets;
  std::vector<float> displacement_pad;  // per object, camera-space units
  std::vector<std::uint8_t> camera_hidden;  // per object: Attribute "visibility" "camera" 0
  std::vector<std::string> shader_dirs;

  // Bucket layout.
  PixelRect crop;
  int bw = 16, bh = 16, nbx = 1, nby = 1;
  int margin_x = 1, margin_y = 1;

  struct Inbox {
    std::mutex mutex;
    std::vector<std::shared_ptr<const Primitive>> pieces;
    std::vector<std::shared_ptr<const ShadedGrid>> grids;
  };
  std::vector<std::unique_ptr<Inbox>> inboxes;

  std::atomic<uint64_t> grids{0}, micropolygons{0}, splits{0}, culled{0};
  // Pieces culled at the eyesplits limit this frame that reached in front of the near plane (so
  // something visible may be lost), and the first one's object (reported once per frame).
  mutable std::atomic<uint64_t> eye_limit_culls{0};
  mutable std::atomic<int64_t> eye_limit_object{-1};

  void note_eye_split_limit(const Primitive& p) const {
    if (eye_limit_culls.fetch_add(1) == 0) eye_limit_object = int64_t(p.object);
  }
  // One warning per frame when pieces were culled at the eyesplits limit.
  void report_eye_split_limit() {
    if (eye_limit_culls == 0) return;
    ribparse::Diagnostic d;
    d.severity = ribparse::Severity::Warning;
    const int64_t o = eye_limit_object;
    if (o >= 0 && size_t(o) < scene.objects.size()) d.loc = scene.objects[size_t(o)].loc;
    d.message = fmt::format(
        "{} piece(s) reaching from the eye plane past the near plane were culled after {} eye splits: "
        "geometry near the camera may be missing (Option \"limits\" \"eyesplits\" raises the limit)",
        uint64_t(eye_limit_culls), scene.options.eye_splits);
    shared_sink.report(d);
    eye_limit_culls = 0;
  }
  std::atomic<size_t> live_bytes{0}, peak_bytes{0};
  std::vector<AovSpec> aovs;

  Impl(const Scene& s, ribparse::DiagnosticSink& k) : scene(s), sink(k), shared_sink(k) {}

  const detail::ShaderSet& set_for(const Object& o) const { return *sets.at(o.attributes.get()); }

  // ---- piece decisions (shared by render and grids_of_object) ----
  enum class Decision { Cull, EyeSplit, Split, Dice };
  struct Placement {
    Decision decision = Decision::Cull;
    DiceEstimate estimate;
    int bx = 0, by = 0;  // start bucket
    Box2 raster;         // margin-grown raster bound
  };

  // Splits a piece the way `pl` decided; the children count the eye split.
  static void split_piece(const Primitive& p, const Placement& pl, std::vector<PrimitivePtr>& children) {
    children.clear();
    p.split(pl.estimate, children);
    const int eye = p.eye_splits + (pl.decision == Decision::EyeSplit ? 1 : 0);
    for (auto& c : children) c->eye_splits = uint8_t(std::min(eye, 255));
  }

  Placement place(const Primitive& p) const {
    Placement pl;
    const Camera& cam = scene.camera;
    const Object& obj = scene.objects[p.object];
    if (obj.attributes->lod_hidden || camera_hidden[p.object]) return pl;
    Box3 b = p.bound();
    float pad = displacement_pad[p.object];
    b.min -= V3(pad), b.max += V3(pad);
    if (b.isEmpty() || b.max.z < cam.near_clip() || b.min.z > cam.far_clip()) return pl;
    for (const ClipPlane& cp : cam.options().clip_planes) {
      bool all_out = true;
      for (int i = 0; i < 8 && all_out; ++i) {
        V3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
        all_out = ((c - cp.point) ^ cp.normal) > 0;
      }
      if (all_out) return pl;
    }
    int depth = p.key.depth();
    bool crosses_eye = cam.perspective() && b.min.z < cam.eye_split_plane();
    if (crosses_eye) {
      // Split until the parts are behind the near plane (culled above) or wholly in front of the
      // eye-split plane. A piece still crossing at the limit is tiny and lies (almost) wholly
      // behind the near plane: it is culled, as Aqsis and PRMan cull at their eyesplits limit.
      // (Estimating it instead could never dice it: it would split to kMaxSplitDepth, 2^72 pieces.)
      if (p.eye_splits >= scene.options.eye_splits || depth >= kMaxSplitDepth) {
        if (b.max.z > cam.near_clip()) note_eye_split_limit(p);  // part of it could be seen
        return pl;
      }
      pl.bx = pl.by = 0;
      pl.raster = Box2(V2(-1e30f), V2(1e30f));
      pl.decision = Decision::EyeSplit;
      pl.estimate.split_u = depth % 2 == 0;
      return pl;
    } else {
      Box2 r = cam.raster_bound(b);
      if (cam.depth_of_field()) {
        // The lens spreads each point over its circle of confusion (largest at a z extreme).
        const float c = std::min(std::max(cam.coc_radius(std::max(b.min.z, cam.near_clip())),
                                          cam.coc_radius(b.max.z)), 1e7f);
        const float cy = cam.coc_scale_x() > 0 ? c * cam.coc_scale_y() / cam.coc_scale_x() : c;
        r.min -= V2(c, cy), r.max += V2(c, cy);
      }
      r.min -= V2(float(margin_x), float(margin_y));
      r.max += V2(float(margin_x), float(margin_y));
      if (r.max.x < float(crop.x0) || r.min.x > float(crop.x1) || r.max.y < float(crop.y0) ||
          r.min.y > float(crop.y1))
        return pl;
      pl.raster = r;
      pl.bx = std::clamp(int(std::floor((r.min.x - float(crop.x0)) / float(bw))), 0, nbx - 1);
      pl.by = std::clamp(int(std::floor((r.min.y - float(crop.y0)) / float(bh))), 0, nby - 1);
    }
    DiceSettings ds;
    ds.camera = &cam;
    ds.shading_rate = obj.attributes->shading_rate;
    ds.max_grid_size = scene.options.grid_size;
    pl.estimate = p.estimate(ds);
    if (!pl.estimate.diceable && depth < kMaxSplitDepth) {
      pl.decision = Decision::Split;
    } else {
      pl.decision = Decision::Dice;
      if (!pl.estimate.diceable) {
        // Cannot split further: clamp the grid to the size limit.
        while (int64_t(pl.estimate.nu - 1) * (pl.estimate.nv - 1) > ds.max_grid_size &&
               (pl.estimate.nu > 2 || pl.estimate.nv > 2)) {
          if (pl.estimate.nu >= pl.estimate.nv) pl.estimate.nu = (pl.estimate.nu - 1) / 2 + 1;
          else pl.estimate.nv = (pl.estimate.nv - 1) / 2 + 1;
        }
      }
    }
    return pl;
  }

  // place()'s decision for the pieces a surface piece stitches its edges to.
  struct Oracle final : SplitOracle {
    explicit Oracle(const Impl* i) : impl(i) {}
    const Impl* impl;
    Decision decide(const Primitive& p, DiceEstimate& e) const override {
      const Placement pl = impl->place(p);
      e = pl.estimate;
      if (pl.decision == Impl::Decision::Cull) return Decision::Cull;
      return pl.decision == Impl::Decision::Dice ? Decision::Dice : Decision::Split;
    }
  };
  Oracle oracle{this};
  bool stitch = true;  // RenderOptions::stitch of the render under way

  DiceSettings settings_for(const Primitive& p) const {
    DiceSettings ds;
    ds.camera = &scene.camera;
    ds.shading_rate = scene.objects[p.object].attributes->shading_rate;
    ds.max_grid_size = scene.options.grid_size;
    ds.oracle = stitch ? &oracle : nullptr;
    return ds;
  }

  // ---- per-thread state ----
  struct Worker {
    std::unique_ptr<SampleBuffer> samples;
    std::unique_ptr<slander::ShadingEngine> engine;  // surfaces, lights, volumes and the imager
    PixelBlock scratch;
    Grid grid;
  };

  std::unique_ptr<Worker> make_worker() {
    auto w = std::make_unique<Worker>();
    w->samples = std::make_unique<SampleBuffer>(scene.options.hider, aovs);
    w->engine = std::make_unique<slander::ShadingEngine>(services.get(), &shared_sink);
    w->engine->set_instruction_budget(scene.options.shader_instructions);
    return w;
  }

  // StageHost (GridShading's view of the renderer).
  const Scene& stage_scene() const override { return scene; }
  const detail::ShaderSet& stage_shaders(uint32_t object) const override { return set_for(scene.objects[object]); }
  // After a failed stage run: if the shader ran out of its instruction budget, it is flagged so
  // that no later grid runs it this frame (reported once). True when it was a runaway.
  bool note_runaway(bool out_of_budget, const slander::ShaderInstance& inst, std::atomic<bool>& flag) override {
    if (!out_of_budget) return false;
    if (!flag.exchange(true)) {
      slander::Diagnostic d;
      d.severity = slander::Severity::Warning;
      if (inst.program && !inst.program->files().empty()) d.loc.file = inst.program->files()[0];
      d.message = fmt::format(
          "shader \"{}\" is not run again this frame: it ran out of its budget of {} instructions "
          "on one grid (Option \"limits\" \"shaderinstructions\" sets it)",
          inst.program ? inst.program->name() : std::string("?"), scene.options.shader_instructions);
      shared_sink.report(d);
    }
    return true;
  }

  // Shades the diced grid through its stages (GridShading, as the debugger does); null when
  // culled (Sides 1 and facing away after displacement).
  std::shared_ptr<ShadedGrid> shade(Worker& w, const Primitive& p, Grid& g) {
    GridShading gs(*this, p, g);
    while (gs.stage() != Stage::Done) gs.run(*w.engine);
    if (gs.culled()) {
      culled.fetch_add(1);
      return nullptr;
    }
    const Object& obj = scene.objects[p.object];
    const Attributes& a = *obj.attributes;
    slander::ShadingGrid& sg = gs.shading();
    const uint32_t id = gs.object_id();
    const size_t n = g.size();
    const bool moving = gs.moving();
    using slander::Global;

    auto out = std::make_shared<ShadedGrid>();
    out->key = p.key;
    out->nu = g.nu, out->nv = g.nv;
    out->object_id = id;
    out->matte = a.matte;
    out->flat = !a.smooth_shading;
    out->csg_node = obj.csg_node;
    out->lod_lo = a.lod_lo, out->lod_hi = a.lod_hi;
    out->hidden = std::move(gs.hidden());
    out->x.resize(n), out->y.resize(n), out->z.resize(n);
    const Camera& cam = scene.camera;
    for (size_t i = 0; i < n; ++i) {
      V3 r = cam.to_raster(V3(g.P.x[i], g.P.y[i], g.P.z[i]));
      out->x[i] = r.x, out->y[i] = r.y, out->z[i] = g.P.z[i];
    }
    if (moving && scene.options.hider.motion_blur()) {
      const size_t nt = g.motion_times.size();
      out->times = g.motion_times;
      out->tx.resize(nt * n), out->ty.resize(nt * n), out->tz.resize(nt * n);
      std::copy(out->x.begin(), out->x.end(), out->tx.begin());
      std::copy(out->y.begin(), out->y.end(), out->ty.begin());
      std::copy(out->z.begin(), out->z.end(), out->tz.begin());
      for (size_t k = 1; k < nt; ++k) {
        const Vec3Array& pk = g.motion_P[k - 1];
        for (size_t i = 0; i < n; ++i) {
          V3 r = cam.to_raster(V3(pk.x[i], pk.y[i], pk.z[i]));
          out->tx[k * n + i] = r.x, out->ty[k * n + i] = r.y, out->tz[k * n + i] = pk.z[i];
        }
      }
    }
    for (int c = 0; c < 3; ++c) {
      out->ci[c].assign(sg.comp(Global::Ci, c), sg.comp(Global::Ci, c) + n);
      out->oi[c].assign(sg.comp(Global::Oi, c), sg.comp(Global::Oi, c) + n);
    }
    for (const AovSpec& spec : aovs) {
      std::vector<float> data(size_t(spec.components) * n, 0.0f);
      bool found = false;
      if (auto gl = slander::global_from_name(spec.name); gl && slander::global_varying(*gl)) {
        int nc = slander::global_type(*gl) == slander::BaseType::Float ? 1 : 3;
        for (int c = 0; c < spec.components && c < nc; ++c)
          std::memcpy(data.data() + size_t(c) * n, sg.comp(*gl, c), n * sizeof(float));
        found = true;
      } else if (read_output_first_half(*w.engine, sg, spec.name, spec.components, n, data)) {
        found = true;
      } else if (const slander::PrimVar* pv = sg.find_primvar(spec.name)) {
        int nc = std::max(1, pv->type.ncomp());
        const size_t np = size_t(sg.npoints());
        for (int c = 0; c < spec.components && c < nc; ++c)
          for (size_t i = 0; i < n; ++i)
            data[size_t(c) * n + i] = pv->varying ? pv->data[size_t(c) * np + i] : pv->data[size_t(c)];
        found = true;
      }
      if (!found) continue;
      out->aov_names.push_back(spec.name);
      out->aov_components.push_back(spec.components);
      out->aov_data.push_back(std::move(data));
    }
    size_t bytes = sizeof(ShadedGrid) + n * sizeof(float) * (9 + out->tx.size() / std::max<size_t>(n, 1) * 3) + out->hidden.size();
    for (auto& d : out->aov_data) bytes += d.size() * sizeof(float);
    out->bytes = bytes;
    out->live = &live_bytes;
    size_t now = live_bytes.fetch_add(bytes) + bytes;
    size_t peak = peak_bytes.load();
    while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {
    }
    grids.fetch_add(1);
    micropolygons.fetch_add(g.micropolygons());
    return out;
  }

  void forward_piece(int bx, int by, std::shared_ptr<const Primitive> p) {
    Inbox& in = *inboxes[size_t(by * nbx + bx)];
    std::lock_guard<std::mutex> lock(in.mutex);
    in.pieces.push_back(std::move(p));
  }

  void process_bucket(int bx, int by, Worker& w, Framebuffer& fb) {
    PixelRect rect{crop.x0 + bx * bw, crop.y0 + by * bh, std::min(crop.x1, crop.x0 + (bx + 1) * bw),
                   std::min(crop.y1, crop.y0 + (by + 1) * bh)};
    w.samples->reset(rect);
    Inbox& in = *inboxes[size_t(by * nbx + bx)];
    std::vector<std::shared_ptr<const Primitive>> pieces;
    std::vector<std::shared_ptr<const ShadedGrid>> grids_in;
    {
      std::lock_guard<std::mutex> lock(in.mutex);
      pieces.swap(in.pieces);
      grids_in.swap(in.grids);
    }
    std::sort(grids_in.begin(), grids_in.end(),
              [](const auto& a, const auto& b) { return a->key < b->key; });
    for (const auto& g : grids_in) g->insert_into(*w.samples);
    grids_in.clear();
    std::sort(pieces.begin(), pieces.end(),
              [](const auto& a, const auto& b) { return a->key < b->key; });
    // Depth-first over this bucket's pieces; later-bucket children are forwarded.
    std::vector<std::shared_ptr<const Primitive>> stack(pieces.rbegin(), pieces.rend());
    std::vector<PrimitivePtr> children;
    while (!stack.empty()) {
      std::shared_ptr<const Primitive> p = std::move(stack.back());
      stack.pop_back();
      Placement pl = place(*p);
      if (pl.decision == Decision::Cull) {
        culled.fetch_add(1);
        continue;
      }
      if ((pl.by > by || pl.bx > bx) && pl.decision != Decision::EyeSplit) {
        forward_piece(std::max(pl.bx, bx), std::max(pl.by, by), std::move(p));
        continue;
      }
      if (pl.decision == Decision::EyeSplit || pl.decision == Decision::Split) {
        split_piece(*p, pl, children);
        splits.fetch_add(1);
        for (auto it = children.rbegin(); it != children.rend(); ++it)
          stack.push_back(std::shared_ptr<const Primitive>(std::move(*it)));
        continue;
      }
      if (!p->dice(settings_for(*p), pl.estimate, w.grid)) continue;
      std::shared_ptr<ShadedGrid> sg = shade(w, *p, w.grid);
      if (!sg) continue;
      sg->insert_into(*w.samples);
      // Forward to every later bucket the grid's raster bound (with the filter margin) touches.
      // (Over every motion time, grown by the circle of confusion of each point's depth.)
      float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
      const bool timed = !sg->tx.empty();
      const std::vector<float>& X = timed ? sg->tx : sg->x;
      const std::vector<float>& Y = timed ? sg->ty : sg->y;
      const std::vector<float>& Z = timed ? sg->tz : sg->z;
      const HiderOptions& ho = scene.options.hider;
      for (size_t i = 0; i < X.size(); ++i) {
        if (!(Z[i] > 0) || !std::isfinite(X[i]) || !std::isfinite(Y[i])) continue;
        float gx = 0, gy = 0;
        if (ho.depth_of_field()) {
          const float d = std::fabs(ho.dof_inv_focus - 1.0f / Z[i]);
          gx = std::min(std::fabs(ho.dof_kx) * d, 1e7f), gy = std::min(std::fabs(ho.dof_ky) * d, 1e7f);
        }
        x0 = std::min(x0, X[i] - gx), x1 = std::max(x1, X[i] + gx);
        y0 = std::min(y0, Y[i] - gy), y1 = std::max(y1, Y[i] + gy);
      }
      if (x0 > x1) continue;
      auto bucket_of = [&](float v, int origin, int size, int count) {
        return std::clamp(int(std::floor((v - float(origin)) / float(size))), 0, count - 1);
      };
      int gx0 = std::max(bx, bucket_of(x0 - float(margin_x), crop.x0, bw, nbx));
      int gx1 = bucket_of(x1 + float(margin_x), crop.x0, bw, nbx);
      int gy0 = std::max(by, bucket_of(y0 - float(margin_y), crop.y0, bh, nby));
      int gy1 = bucket_of(y1 + float(margin_y), crop.y0, bh, nby);
      std::shared_ptr<const ShadedGrid> shared = sg;
      for (int yy = gy0; yy <= gy1; ++yy)
        for (int xx = gx0; xx <= gx1; ++xx) {
          if (xx == bx && yy == by) continue;
          if (yy == by && xx < bx) continue;
          Inbox& target = *inboxes[size_t(yy * nbx + xx)];
          std::lock_guard<std::mutex> lock(target.mutex);
          target.grids.push_back(shared);
        }
    }
    ImagerHook hook;
    if (imager && !imager_runaway.load(std::memory_order_relaxed))
      hook = [this, &w](PixelBlock& block) {
        detail::run_imager(*w.engine, *imager, block, scene.camera.xres(), scene.camera.yres());
        if (w.engine->last_run_out_of_budget()) note_runaway(true, *imager, imager_runaway);
      };
    finish_bucket(*w.samples, hook, fb, w.scratch);
  }
};

Renderer::Renderer(const Scene& scene, ShaderLibrary& shaders, ribparse::DiagnosticSink& sink)
    : scene_(scene), shaders_(shaders), sink_(sink), impl_(std::make_unique<Impl>(scene, sink)) {
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    ObjectInfo info;
    info.id = uint32_t(i + 1);
    info.name = o.name;
    info.request = o.request;
    info.surface = o.attributes->surface.name;
    info.displacement = o.attributes->displacement.name;
    info.atmosphere = o.attributes->atmosphere.name;
    for (uint32_t l : o.attributes->lights)
      if (l < scene.lights.size()) info.lights.push_back(scene.lights[l].shader.name);
    info.loc = o.loc;
    objects_.push_back(std::move(info));
  }
}

Renderer::~Renderer() = default;

const ObjectInfo* Renderer::object(uint32_t id) const {
  return id >= 1 && id <= objects_.size() ? &objects_[id - 1] : nullptr;
}

bool Renderer::prepare() {
  Impl& m = *impl_;
  const Options& o = scene_.options;
  m.shader_dirs = shaders_.search_dirs(o.shader_path, scene_.rib_path);
  m.textures = std::make_unique<slander::Textures>(&m.shared_sink);
  {
    std::string tp;
    for (const auto& d : o.texture_path) tp += (tp.empty() ? "" : ":") + d;
    if (!scene_.rib_path.empty()) {
      std::string folder = scene_.rib_path.substr(0, scene_.rib_path.find_last_of('/') + 1);
      if (!folder.empty()) tp += (tp.empty() ? "" : ":") + folder;
    }
    tp += std::string(tp.empty() ? "" : ":") + ".";
    m.textures->set_search_path(tp);
  }
  // Option "limits" "texturememory" (kilobytes, as in PRMan, Aqsis and Pixie).
  if (auto lim = o.user.find("limits"); lim != o.user.end()) {
    if (auto kb = lim->second.get_floats("texturememory"); !kb.empty())
      m.textures->set_memory_limit_mb(kb[0] / 1024.0f);
    else if (auto kbi = lim->second.get_ints("texturememory"); !kbi.empty())
      m.textures->set_memory_limit_mb(float(kbi[0]) / 1024.0f);
  }
  m.services = std::make_unique<detail::RayServices>(
      scene_, m.textures.get(),
      [&m](uint32_t o) -> const detail::ShaderSet& { return m.set_for(m.scene.objects[o]); }, &m.shared_sink);
  auto load = [&](const ShaderUse& use, slander::ShaderType want)
      -> std::unique_ptr<slander::ShaderInstance> {
    if (use.empty() || use.name == "null") return nullptr;
    auto program = shaders_.load(use.name, m.shader_dirs, use.loc,
                                 want == slander::ShaderType::Surface
                                     ? "the default surface is used"
                                     : "the shader is left out");
    if (!program) return nullptr;
    if (program->type() != want) {
      ribparse::Diagnostic d;
      d.loc = use.loc;
      d.severity = ribparse::Severity::Error;
      d.code = ribparse::ErrorCode::NoShader;
      d.message = fmt::format("shader \"{}\" is a {} shader, not a {} shader", use.name,
                              slander::shader_type_name(program->type()),
                              slander::shader_type_name(want));
      sink_.report(d);
      return nullptr;
    }
    return detail::make_instance(std::move(program), use);
  };
  m.imager = load(o.imager, slander::ShaderType::Imager);
  m.lights.clear();
  for (const Light& l : scene_.lights) m.lights.push_back(load(l.shader, slander::ShaderType::Light));
  // Area lights: the geometry after each AreaLightSource is its surface, sampled with rays.
  // One without geometry behaves as LightSource (with a warning).
  for (size_t i = 0; i < scene_.lights.size(); ++i) {
    if (!scene_.lights[i].area || !m.lights[i]) continue;
    const bool shaped = std::any_of(scene_.objects.begin(), scene_.objects.end(),
                                    [&](const Object& o) { return o.attributes->area_light == int32_t(i); });
    if (shaped) {
      m.lights[i]->area = std::make_shared<detail::GridAreaLight>(static_cast<detail::RayServices&>(*m.services).ray_scene(), int32_t(i), scene_.lights[i].samples);
    } else {
      ribparse::Diagnostic d;
      d.loc = scene_.lights[i].shader.loc;
      d.severity = ribparse::Severity::Warning;
      d.code = ribparse::ErrorCode::Unimplement;
      d.message = "AreaLightSource without geometry in its attribute block behaves as LightSource";
      sink_.report(d);
    }
  }
  m.sets.clear();
  m.displacement_pad.clear();
  m.camera_hidden.clear();
  for (const Object& obj : scene_.objects) {
    const Attributes* a = obj.attributes.get();
    m.camera_hidden.push_back(!detail::ray_attributes(*a).camera);
    if (!m.sets.count(a)) {
      auto set = std::make_unique<detail::ShaderSet>();
      set->surface = load(a->surface, slander::ShaderType::Surface);
      set->displacement = load(a->displacement, slander::ShaderType::Displacement);
      set->atmosphere = load(a->atmosphere, slander::ShaderType::Volume);
      set->group.surface = set->surface.get();
      set->group.displacement = set->displacement.get();
      set->group.atmosphere = set->atmosphere.get();
      set->default_surface = !set->surface;
      for (uint32_t l : a->lights)
        if (l < m.lights.size() && m.lights[l]) {
          set->group.lights.push_back(m.lights[l].get());
          set->light_names.push_back({scene_.lights[l].shader.name, scene_.lights[l].handle});
        }
      m.sets[a] = std::move(set);
    }
    // Displacement bound: a sphere radius in its space, as camera-space length.
    float pad = 0;
    if (a->displacement_bound > 0) {
      M44 sp = obj.object_to_camera;
      if (a->displacement_bound_space != "object" && a->displacement_bound_space != "shader") {
        Imath::M44f s;
        if (m.services->space_to_current(a->displacement_bound_space, s)) sp = s;
      }
      float scale = 0;
      for (int r = 0; r < 3; ++r)
        scale = std::max(scale, V3(sp[r][0], sp[r][1], sp[r][2]).length());
      pad = a->displacement_bound * scale;
    }
    m.displacement_pad.push_back(pad);
  }
  return true;
}

bool Renderer::render(Framebuffer& fb, const RenderOptions& ro) {
  Impl& m = *impl_;
  auto t0 = std::chrono::steady_clock::now();
  if (m.displacement_pad.size() != scene_.objects.size() && !prepare()) return false;
  const Options& o = scene_.options;
  m.aovs = fb.aovs();
  m.crop = o.hider.crop_or_full();
  m.stitch = ro.stitch;
  // Only the picture is rendered (a FrameAspectRatio picture may be smaller than the raster).
  m.crop.x1 = std::min(m.crop.x1, scene_.camera.picture_width());
  m.crop.y1 = std::min(m.crop.y1, scene_.camera.picture_height());
  m.bw = std::max(1, o.bucket_size[0]), m.bh = std::max(1, o.bucket_size[1]);
  m.nbx = std::max(1, (m.crop.width() + m.bw - 1) / m.bw);
  m.nby = std::max(1, (m.crop.height() + m.bh - 1) / m.bh);
  m.margin_x = SampleBuffer::margin(o.hider.filter.xwidth);
  m.margin_y = SampleBuffer::margin(o.hider.filter.ywidth);
  m.inboxes.clear();
  for (int i = 0; i < m.nbx * m.nby; ++i) m.inboxes.push_back(std::make_unique<Impl::Inbox>());
  m.grids = m.micropolygons = m.splits = m.culled = 0;
  m.live_bytes = m.peak_bytes = 0;
  if (m.crop.empty() || o.hider_type == "null") {
    stats_ = RenderStats{};
    return true;
  }
  // Roots go to the bucket where their bound starts.
  for (const Object& obj : scene_.objects)
    for (const auto& p : obj.primitives) {
      Impl::Placement pl = m.place(*p);
      if (pl.decision == Impl::Decision::Cull) {
        m.culled.fetch_add(1);
        continue;
      }
      m.forward_piece(pl.bx, pl.by, p);
    }
  int threads = ro.threads > 0 ? ro.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<std::unique_ptr<Impl::Worker>> workers;
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  int total = m.nbx * m.nby;
  std::vector<float> bucket_cpu(size_t(total), 0.0f);
  detail::BucketQueue queue(m.nbx, m.nby);
  arena.execute([&] {
    // One loop per thread, each taking ready buckets until all are done (bucket_queue.h).
    tbb::parallel_for(
        tbb::blocked_range<int>(0, threads, 1),
        [&](const tbb::blocked_range<int>&) {
          int b = 0;
          while (queue.next(b)) {
            auto& w = workers.local();
            if (!w) w = m.make_worker();
            const double c0 = thread_cpu_seconds();
            // Isolated: a thread waiting inside nested parallel work (ray-tracing set-up) must
            // not pick up another bucket loop, which could wait for this very bucket.
            tbb::this_task_arena::isolate([&] { m.process_bucket(b % m.nbx, b / m.nbx, *w, fb); });
            bucket_cpu[size_t(b)] = float(thread_cpu_seconds() - c0);
            queue.finish(b);
            int n = ++done;
            if (ro.progress) {
              std::lock_guard<std::mutex> lock(progress_mutex);
              ro.progress(n, total);
            }
          }
        },
        tbb::simple_partitioner());
  });
  m.inboxes.clear();
  m.report_eye_split_limit();
  stats_.grids = m.grids, stats_.micropolygons = m.micropolygons;
  stats_.splits = m.splits, stats_.culled = m.culled;
  stats_.buckets = uint64_t(total);
  stats_.peak_grid_bytes = m.peak_bytes;
  stats_.buckets_x = m.nbx, stats_.buckets_y = m.nby;
  stats_.bucket_cpu_seconds = std::move(bucket_cpu);
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m.shared_sink.errors() == 0;
}

// The object's pieces split and diced with the render's decisions, in its order; `cb` gets each
// diced grid (valid during the call) and returns false to stop.
bool Renderer::walk_object(uint32_t id, const std::function<bool(const Primitive&, Grid&)>& cb) {
  Impl& m = *impl_;
  const Object* obj = scene_.object_by_id(id);
  if (!obj) return false;
  if (m.displacement_pad.size() != scene_.objects.size()) prepare();
  const Options& o = scene_.options;
  m.crop = o.hider.crop_or_full();
  m.stitch = true;  // the debugger's grids are the default render's
  m.bw = std::max(1, o.bucket_size[0]), m.bh = std::max(1, o.bucket_size[1]);
  m.nbx = std::max(1, (m.crop.width() + m.bw - 1) / m.bw);
  m.nby = std::max(1, (m.crop.height() + m.bh - 1) / m.bh);
  m.margin_x = SampleBuffer::margin(o.hider.filter.xwidth);
  m.margin_y = SampleBuffer::margin(o.hider.filter.ywidth);
  Grid grid;
  std::vector<PrimitivePtr> children;
  for (const auto& root : obj->primitives) {
    std::vector<std::shared_ptr<const Primitive>> stack{root};
    while (!stack.empty()) {
      std::shared_ptr<const Primitive> p = std::move(stack.back());
      stack.pop_back();
      Impl::Placement pl = m.place(*p);
      if (pl.decision == Impl::Decision::Cull) continue;
      if (pl.decision == Impl::Decision::EyeSplit || pl.decision == Impl::Decision::Split) {
        Impl::split_piece(*p, pl, children);
        for (auto it = children.rbegin(); it != children.rend(); ++it)
          stack.push_back(std::shared_ptr<const Primitive>(std::move(*it)));
        continue;
      }
      if (!p->dice(m.settings_for(*p), pl.estimate, grid)) continue;
      if (!cb(*p, grid)) return true;
    }
  }
  return true;
}

bool Renderer::grids_of_object(uint32_t id, const GridCallback& cb) {
  Impl& m = *impl_;
  return walk_object(id, [&](const Primitive& p, Grid& grid) {
    grid.project(scene_.camera);
    GridShading gs(m, p, grid);
    DebugGrid dg;
    dg.object_id = id;
    dg.key = p.key;
    dg.grid = &grid;
    dg.shading = &gs.shading();
    dg.shaders = &gs.group();
    return cb(dg);
  });
}

std::vector<std::unique_ptr<GridShading>> Renderer::shade_object_grids(uint32_t id, Stage up_to, ShadingHook* hook,
                                                                       size_t max_grids,
                                                                       slander::ShadingEngine* engine) {
  Impl& m = *impl_;
  std::vector<std::unique_ptr<GridShading>> out;
  std::unique_ptr<slander::ShadingEngine> own;
  if (!engine && up_to != Stage::Displacement) {
    own = make_shading_engine();
    engine = own.get();
  }
  walk_object(id, [&](const Primitive& p, Grid& grid) {
    auto copy = std::make_unique<Grid>(grid);
    Grid& g = *copy;
    auto gs = std::make_unique<GridShading>(m, p, g, std::move(copy));
    if (hook && !hook->grid(*gs)) return false;
    while (gs->stage() < up_to && gs->stage() != Stage::Done)
      if (!hook || !hook->stage(*gs)) gs->run(*engine);
    if (!gs->culled()) out.push_back(std::move(gs));
    return out.size() < max_grids;
  });
  return out;
}

std::unique_ptr<slander::ShadingEngine> Renderer::make_shading_engine(buffy::DiagnosticSink* sink) {
  Impl& m = *impl_;
  if (m.displacement_pad.size() != scene_.objects.size()) prepare();
  auto e = std::make_unique<slander::ShadingEngine>(m.services.get(), sink ? sink : &m.shared_sink);
  e->set_instruction_budget(scene_.options.shader_instructions);
  return e;
}

void Renderer::raster_positions(const slander::ShadingGrid& g, std::vector<float>& x,
                                std::vector<float>& y) const {
  int n = g.npoints();
  x.resize(size_t(n)), y.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    V3 p(g.comp(slander::Global::P, 0)[i], g.comp(slander::Global::P, 1)[i],
         g.comp(slander::Global::P, 2)[i]);
    V3 r = scene_.camera.to_raster(p);
    x[size_t(i)] = r.x, y[size_t(i)] = r.y;
  }
}

}  // namespace dice
