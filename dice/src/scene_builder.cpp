// SceneBuilder: graphics state (options, attribute and transform stacks, lights, coordinate
// systems, retained objects, motion blocks) and the primitive requests turned into
// dice primitives. See scene_builder.h for the data flow.
#include "dice/scene_builder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "blobby.h"
#include "nupatch.h"
#include "procedural.h"
#include "prims.h"
#include "subdiv.h"
#include "ribparse/parser.h"
#include "dice/output/maps.h"
#include "surface.h"

namespace dice {

namespace {
constexpr float kDegToRad = float(M_PI) / 180.0f;

M44 to_m44(const ribparse::Matrix& m) {
  return M44(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], m[10], m[11], m[12],
             m[13], m[14], m[15]);
}

// A searchpath value: ':' or ';' separated, "&" = the previous path, "@" kept for the shader
// library's standard folders, a drive letter ("C:/shaders") kept whole (ribparse's rules).
std::vector<std::string> split_path(const std::string& text, const std::vector<std::string>& old) {
  return ribparse::expand_search_path(text, old, {"@"});
}
}  // namespace

struct SceneBuilder::Recorded {
  M44 relative;  // the call's CTM relative to the CTM at ObjectBegin
  std::function<void()> call;
};

struct SceneBuilder::State {
  Options options;
  std::vector<Options> option_stack;
  std::shared_ptr<Attributes> attrs = std::make_shared<Attributes>();
  bool attrs_shared = false;
  M44 ctm;
  // Transform motion: the CTM at each time of ctm_times (empty: static, ctm alone).
  std::vector<M44> ctm_motion;
  std::vector<float> ctm_times;
  struct Saved {
    bool attribute;  // AttributeBegin (else TransformBegin)
    std::shared_ptr<Attributes> attrs;
    M44 ctm;
    std::vector<M44> ctm_motion;
    std::vector<float> ctm_times;
  };
  std::vector<Saved> stack;
  bool in_world = false;
  M44 world_to_camera;
  std::vector<Light> lights;
  std::map<std::string, uint32_t> light_handles;
  std::map<std::string, M44> coordsys;  // space → camera
  std::vector<Object> objects;
  std::map<std::string, std::vector<Recorded>> retained;
  bool recording = false;
  std::string defining;
  M44 object_begin_ctm;
  std::vector<Recorded> current;
  int instancing = 0;
  bool in_motion = false;
  int motion_count = 0;
  // The open MotionBegin block: its times, the CTM it started from, the transforms it holds
  // (matrix, replaces the CTM) and the primitives each of its requests built.
  std::vector<float> motion_times;
  M44 motion_base;
  std::vector<M44> motion_base_motion;
  std::vector<std::pair<M44, bool>> motion_ops;
  std::vector<std::vector<PrimitivePtr>> motion_prims;
  std::string motion_request;
  ribparse::SourceLoc motion_loc;
  // Blobby requests of the block (deformation motion: merged at MotionEnd).
  struct MotionBlobby {
    std::shared_ptr<const detail::BlobbyField> field;
    std::shared_ptr<const detail::PrimitiveInfo> info;
    int nleaf = 0;
    float cell = 0;
  };
  std::vector<MotionBlobby> motion_blobbies;
  // Solids: the open SolidBegin blocks (node indices) and the frame's tree.
  std::vector<int> solids;
  std::shared_ptr<CsgTree> csg;
  std::vector<M44> camera_motion;  // world → camera per time (a moving camera)
  std::vector<float> camera_times;
  uint64_t seq = 0;
  std::map<std::string, int> name_counts;
};

SceneBuilder::SceneBuilder(ribparse::DiagnosticSink& sink, FrameCallback on_frame)
    : sink_(sink), on_frame_(std::move(on_frame)), st_(std::make_unique<State>()) {
  Attributes& a = *st_->attrs;
  ribparse::Basis b;
  ribparse::standard_basis("bezier", &b);
  std::copy(b.m.begin(), b.m.end(), a.ubasis.begin());
  std::copy(b.m.begin(), b.m.end(), a.vbasis.begin());
}
SceneBuilder::~SceneBuilder() = default;

void SceneBuilder::override_crop(float x0, float x1, float y0, float y1) {
  crop_override_ = true;
  crop_[0] = x0, crop_[1] = x1, crop_[2] = y0, crop_[3] = y1;
}

void SceneBuilder::warn_once(const ribparse::SourceLoc& loc, const std::string& what,
                             const std::string& why) {
  if (!warned_.insert(what).second) return;
  ribparse::Diagnostic d;
  d.loc = loc;
  d.severity = ribparse::Severity::Warning;
  d.code = ribparse::ErrorCode::Unimplement;
  d.message = fmt::format("{} is not supported: {} (reported once)", what, why);
  sink_.report(d);
}

void SceneBuilder::error(const ribparse::SourceLoc& loc, const std::string& message) {
  ++errors_;
  ribparse::Diagnostic d;
  d.loc = loc;
  d.severity = ribparse::Severity::Error;
  d.code = ribparse::ErrorCode::Consistency;
  d.message = message;
  sink_.report(d);
}

Attributes& SceneBuilder::attrs_mut() {
  if (st_->attrs_shared) {
    st_->attrs = std::make_shared<Attributes>(*st_->attrs);
    st_->attrs_shared = false;
  }
  return *st_->attrs;
}

M44 SceneBuilder::to_camera() const {
  return st_->in_world ? st_->ctm * st_->world_to_camera : st_->ctm;
}

bool SceneBuilder::motion_skip() {
  if (!st_->in_motion) return false;
  return st_->motion_count++ > 0;  // only the first sample of a motion block is used
}

bool SceneBuilder::record(const ribparse::SourceLoc& loc, std::function<void()> call) {
  if (!st_->recording) return false;
  st_->current.push_back({st_->ctm * st_->object_begin_ctm.inverse(), std::move(call)});
  return true;
}

ShaderUse SceneBuilder::make_shader(const ribparse::SourceLoc& loc, std::string_view name,
                                    const ribparse::ParamList& params) {
  ShaderUse s;
  s.name = std::string(name);
  s.params = params;
  for (const auto& p : params) p.looked_up = true;
  s.shader_to_camera = to_camera();
  s.loc = loc;
  return s;
}

int SceneBuilder::declared_components(std::string_view name) const {
  auto it = declared_.find(name);
  return it == declared_.end() ? 0 : it->second;
}

void SceneBuilder::declare(const ribparse::SourceLoc&, std::string_view name, std::string_view,
                           const ribparse::Declaration& parsed) {
  int c = ribparse::type_components(parsed.type, 3);
  if (parsed.type == ribparse::ParamType::String) c = 0;
  declared_[std::string(name)] = c * std::max(1, parsed.array_size);
}

// ---------------------------------------------------------------- frames and world

void SceneBuilder::frame_begin(const ribparse::SourceLoc&, int frame) {
  st_->option_stack.push_back(st_->options);
  st_->options.frame = frame;
}

void SceneBuilder::frame_end(const ribparse::SourceLoc&) {
  if (!st_->option_stack.empty()) {
    st_->options = st_->option_stack.back();
    st_->option_stack.pop_back();
  }
  st_->lights.clear();
  st_->light_handles.clear();
}

void SceneBuilder::world_begin(const ribparse::SourceLoc&) {
  if (procedural_) return;
  st_->world_to_camera = st_->ctm;
  st_->options.camera.world_to_camera = st_->ctm;
  st_->coordsys["camera"] = M44();
  st_->coordsys["world"] = st_->ctm;
  st_->ctm = M44();
  // A moving camera: world → camera at each time (objects combine it with their own motion).
  st_->camera_motion = std::move(st_->ctm_motion);
  st_->camera_times = std::move(st_->ctm_times);
  st_->ctm_motion.clear();
  st_->ctm_times.clear();
  st_->in_world = true;
  st_->objects.clear();
}

void SceneBuilder::world_end(const ribparse::SourceLoc& loc) {
  if (procedural_) return;
  Scene scene;
  scene.options = st_->options;
  Options& o = scene.options;
  if (crop_override_) std::copy(crop_, crop_ + 4, o.camera.crop);
  scene.camera = Camera(o.camera);
  HiderOptions& h = o.hider;
  h.xres = scene.camera.xres(), h.yres = scene.camera.yres();
  h.pixel_aspect = o.camera.pixel_aspect;
  h.crop = crop_window_pixels(h.xres, h.yres, o.camera.crop[0], o.camera.crop[1],
                              o.camera.crop[2], o.camera.crop[3]);
  h.near_clip = o.camera.near_clip;
  h.far_clip = o.camera.far_clip;
  scene.camera.fill_hider_options(h);
  if (o.camera.fstop < 1e30f && !scene.camera.perspective())
    warn_once(loc, "DepthOfField with an orthographic projection", "a pinhole camera is used");
  if (st_->csg && !st_->csg->empty()) scene.csg = h.csg = st_->csg;
  {  // for depth-map displays: world → camera and world → screen with the window at [-1,1]²
    const M44 ndc_to_unit(2, 0, 0, 0, 0, -2, 0, 0, 0, 0, 1, 0, -1, 1, 0, 1);
    const M44 w2c = scene.camera.world_to_camera();
    const M44 w2s = w2c * scene.camera.camera_to_ndc() * ndc_to_unit;
    std::copy(&w2c[0][0], &w2c[0][0] + 16, h.world_to_camera);
    std::copy(&w2s[0][0], &w2s[0][0] + 16, h.world_to_screen);
  }
  scene.lights = st_->lights;
  scene.objects = std::move(st_->objects);
  scene.coordinate_systems = st_->coordsys;
  scene.primitive_count = st_->seq;
  scene.rib_path = rib_path_;
  st_->objects.clear();
  st_->in_world = false;
  st_->ctm = st_->world_to_camera;
  st_->ctm_motion = std::move(st_->camera_motion);
  st_->ctm_times = std::move(st_->camera_times);
  st_->camera_motion.clear();
  st_->camera_times.clear();
  st_->csg.reset();
  st_->solids.clear();
  // Lights and objects defined in the world block end with it.
  st_->lights.erase(std::remove_if(st_->lights.begin(), st_->lights.end(),
                                   [](const Light&) { return false; }),
                    st_->lights.end());
  ++frames_;
  for (const DisplayRequest& d : scene.options.displays)
    frame_outputs_[d.name] = fmt::format("frame {}'s Display \"{}\"", scene.options.frame != 0 ? scene.options.frame : frames_, d.type);
  if (on_frame_) on_frame_(scene);
}

// ---------------------------------------------------------------- camera options

void SceneBuilder::format(const ribparse::SourceLoc&, int xres, int yres, float aspect) {
  auto& c = st_->options.camera;
  if (xres > 0) c.xres = xres;
  if (yres > 0) c.yres = yres;
  c.pixel_aspect = aspect > 0 ? aspect : 1.0f;
}
void SceneBuilder::frame_aspect_ratio(const ribparse::SourceLoc&, float aspect) {
  st_->options.camera.frame_aspect = aspect;
}
void SceneBuilder::screen_window(const ribparse::SourceLoc&, float l, float r, float b, float t) {
  auto& c = st_->options.camera;
  c.screen_window_set = true;
  c.screen[0] = l, c.screen[1] = r, c.screen[2] = b, c.screen[3] = t;
}
void SceneBuilder::crop_window(const ribparse::SourceLoc&, float x0, float x1, float y0, float y1) {
  auto& c = st_->options.camera;
  c.crop[0] = std::clamp(x0, 0.0f, 1.0f), c.crop[1] = std::clamp(x1, 0.0f, 1.0f);
  c.crop[2] = std::clamp(y0, 0.0f, 1.0f), c.crop[3] = std::clamp(y1, 0.0f, 1.0f);
}
void SceneBuilder::projection(const ribparse::SourceLoc& loc, std::string_view name,
                              const ribparse::ParamList& params) {
  auto& c = st_->options.camera;
  if (name == "perspective") {
    c.projection = ProjectionKind::Perspective;
    c.fov = params.get_float("fov", 90.0f);
  } else if (name == "orthographic" || name.empty() || name == "null") {
    c.projection = ProjectionKind::Orthographic;
  } else {
    warn_once(loc, fmt::format("Projection \"{}\"", name), "orthographic is used instead");
    c.projection = ProjectionKind::Orthographic;
  }
  st_->ctm = M44();  // transforms after Projection define world → camera
  st_->ctm_motion.clear();
  st_->ctm_times.clear();
}
void SceneBuilder::clipping(const ribparse::SourceLoc&, float hither, float yon) {
  auto& c = st_->options.camera;
  c.near_clip = std::max(hither, 1e-10f);
  c.far_clip = std::max(yon, c.near_clip);
}
void SceneBuilder::clipping_plane(const ribparse::SourceLoc&, float x, float y, float z, float nx,
                                  float ny, float nz) {
  M44 m = to_camera();
  V3 p, n;
  m.multVecMatrix(V3(x, y, z), p);
  m.inverse().transposed().multDirMatrix(V3(nx, ny, nz), n);
  st_->options.camera.clip_planes.push_back({p, n.normalized()});
}
void SceneBuilder::depth_of_field(const ribparse::SourceLoc& loc, float fstop, float focal_length,
                                  float focal_distance) {
  auto& c = st_->options.camera;
  c.fstop = fstop, c.focal_length = focal_length, c.focal_distance = focal_distance;
  if (!(fstop < 1e30f)) return;  // RI_INFINITY: a pinhole
  if (!(fstop > 0) || !(focal_length > 0) || !(focal_distance > focal_length))
    error(loc, "DepthOfField: fstop and focallength must be positive and focaldistance beyond "
               "the focal length; a pinhole camera is used");
}
void SceneBuilder::shutter(const ribparse::SourceLoc& loc, float open, float close) {
  if (!std::isfinite(open) || !std::isfinite(close) || close < open) {
    error(loc, "Shutter: open and close must be finite, close >= open");
    return;
  }
  st_->options.camera.shutter_open = open;
  st_->options.camera.shutter_close = close;
}

// ---------------------------------------------------------------- display options

void SceneBuilder::pixel_variance(const ribparse::SourceLoc& loc, float) {
  warn_once(loc, "PixelVariance", "the pixel samples are fixed");
}
void SceneBuilder::pixel_samples(const ribparse::SourceLoc&, float xs, float ys) {
  st_->options.hider.xsamples = std::max(1, int(std::lround(xs)));
  st_->options.hider.ysamples = std::max(1, int(std::lround(ys)));
}
void SceneBuilder::pixel_filter(const ribparse::SourceLoc& loc, std::string_view filter, float xw,
                                float yw) {
  FilterType t;
  if (!parse_filter_type(filter, t)) {
    warn_once(loc, fmt::format("PixelFilter \"{}\"", filter), "the gaussian filter is used");
    t = FilterType::gaussian;
  }
  st_->options.hider.filter = PixelFilter{t, std::max(xw, 1e-3f), std::max(yw, 1e-3f)};
}
void SceneBuilder::exposure(const ribparse::SourceLoc&, float gain, float gamma) {
  st_->options.hider.gain = gain;
  st_->options.hider.gamma = gamma > 0 ? gamma : 1.0f;
}
void SceneBuilder::imager(const ribparse::SourceLoc& loc, std::string_view name,
                          const ribparse::ParamList& params) {
  if (name.empty() || name == "null") st_->options.imager = ShaderUse{};
  else st_->options.imager = make_shader(loc, name, params);
}
void SceneBuilder::quantize(const ribparse::SourceLoc&, std::string_view type, int one, int min,
                            int max, float dither) {
  Quantize q{one, min, max, dither};
  if (type == "rgba") st_->options.hider.quantize_rgba = q;
  else if (type == "z") st_->options.hider.quantize_z = q;
}
void SceneBuilder::display_channel(const ribparse::SourceLoc&, std::string_view channel,
                                   const ribparse::ParamList& params) {
  for (const auto& p : params) p.looked_up = true;  // exporters' "filter", "quantize", ...
  ribparse::Declaration d;
  std::string name, err;
  if (channel.find_first_of(" \t") == std::string::npos) return;  // a name declared elsewhere
  if (!ribparse::parse_declaration(channel, &d, &name, &err)) return;  // the parser reported it
  int c = ribparse::type_components(d.type, 3);
  if (d.type == ribparse::ParamType::String) c = 0;
  declared_[name] = c * std::max(1, d.array_size);
}

void SceneBuilder::display(const ribparse::SourceLoc& loc, std::string_view name,
                           std::string_view type, std::string_view mode,
                           const ribparse::ParamList& params) {
  DisplayRequest d;
  d.additional = !name.empty() && name[0] == '+';
  d.name = std::string(d.additional ? name.substr(1) : name);
  d.type = std::string(type);
  d.mode = std::string(mode);
  if (auto q = params.get_ints("quantize"); q.size() >= 3) {
    Quantize qq{q[0], q[1], q[2], params.get_float("dither", 0.5f)};
    d.quantize = qq;
  } else if (auto qf = params.get_floats("quantize"); qf.size() >= 3) {
    d.quantize = Quantize{int(qf[0]), int(qf[1]), int(qf[2]), params.get_float("dither", 0.5f)};
  }
  if (auto o = params.get_ints("origin"); o.size() >= 2) d.origin = std::array<int, 2>{o[0], o[1]};
  if (params.get_string("idtype", "") == "float") d.id_as_float = true;
  for (const auto& p : params) p.looked_up = true;
  auto& list = st_->options.displays;
  if (!d.additional) list.clear();
  list.push_back(std::move(d));
}
void SceneBuilder::hider(const ribparse::SourceLoc& loc, std::string_view type,
                         const ribparse::ParamList& params) {
  if (type == "null") {
    st_->options.hider_type = "null";
    return;
  }
  if (type != "hidden") {
    warn_once(loc, fmt::format("Hider \"{}\"", type), "the \"hidden\" hider is used");
  }
  st_->options.hider_type = "hidden";
  auto& h = st_->options.hider;
  h.jitter = params.get_int("jitter", h.jitter ? 1 : 0) != 0;
  std::string df = params.get_string("depthfilter", "");
  if (!df.empty() && !parse_depth_filter(df, h.depth_filter))
    warn_once(loc, fmt::format("depthfilter \"{}\"", df), "\"min\" is used");
}
void SceneBuilder::color_samples(const ribparse::SourceLoc& loc, std::span<const float> nRGB,
                                 std::span<const float>) {
  if (nRGB.size() != 9) warn_once(loc, "ColorSamples", "colours stay RGB");
}
void SceneBuilder::relative_detail(const ribparse::SourceLoc&, float detail) {
  st_->options.relative_detail = detail;
}
void SceneBuilder::option(const ribparse::SourceLoc& loc, std::string_view name,
                          const ribparse::ParamList& params) {
  Options& o = st_->options;
  if (name == "searchpath") {
    auto set = [&](const char* key, std::vector<std::string>& path) {
      if (const ribparse::Param* p = params.find(key); p && !p->strings.empty())
        path = split_path(p->strings[0], path);
    };
    set("shader", o.shader_path);
    set("texture", o.texture_path);
    set("archive", o.archive_path);
    set("procedural", o.procedural_path);
    return;
  }
  if (name == "limits") {
    if (auto b = params.get_ints("bucketsize"); b.size() >= 2) {
      o.bucket_size[0] = std::clamp(b[0], 1, 1024), o.bucket_size[1] = std::clamp(b[1], 1, 1024);
    } else if (auto bf = params.get_floats("bucketsize"); bf.size() >= 2) {
      o.bucket_size[0] = std::clamp(int(bf[0]), 1, 1024);
      o.bucket_size[1] = std::clamp(int(bf[1]), 1, 1024);
    }
    if (auto g = params.get_ints("gridsize"); !g.empty()) o.grid_size = std::clamp(g[0], 1, 1 << 16);
    else if (auto gf = params.get_floats("gridsize"); !gf.empty())
      o.grid_size = std::clamp(int(gf[0]), 1, 1 << 16);
    if (auto e = params.get_ints("eyesplits"); !e.empty()) o.eye_splits = std::clamp(e[0], 1, 64);
    else if (auto ef = params.get_floats("eyesplits"); !ef.empty())
      o.eye_splits = std::clamp(int(std::clamp(ef[0], 1.0f, 64.0f)), 1, 64);
    if (auto n = params.get_floats("shaderinstructions"); !n.empty())
      o.shader_instructions = n[0] >= 1 ? std::uint64_t(std::min(n[0], 1e18f)) : 0;
    else if (auto ni = params.get_ints("shaderinstructions"); !ni.empty())
      o.shader_instructions = std::uint64_t(std::max(ni[0], 0));
    for (const auto& p : params) p.looked_up = true;
    o.user["limits"] = params;
    return;
  }
  for (const auto& p : params) p.looked_up = true;
  o.user[std::string(name)] = params;
}

void SceneBuilder::extension_request(const ribparse::SourceLoc& loc, std::string_view request,
                                     std::span<const std::string> args,
                                     const ribparse::ParamList& params) {
  for (const auto& p : params) p.looked_up = true;
  // "primitive" is the representation every primitive has here.
  if (request == "GeometricRepresentation" && !args.empty() && args[0] == "primitive") return;
  warn_once(loc, std::string(request),
            request == "System" ? "the command is not run" : "the request is ignored");
}

// ---------------------------------------------------------------- attributes

void SceneBuilder::attribute_begin(const ribparse::SourceLoc&) {
  st_->stack.push_back({true, st_->attrs, st_->ctm, st_->ctm_motion, st_->ctm_times});
  st_->attrs_shared = true;
}
void SceneBuilder::attribute_end(const ribparse::SourceLoc& loc) {
  while (!st_->stack.empty() && !st_->stack.back().attribute) st_->stack.pop_back();
  if (st_->stack.empty()) {
    error(loc, "AttributeEnd without AttributeBegin");
    return;
  }
  st_->attrs = st_->stack.back().attrs;
  st_->ctm = st_->stack.back().ctm;
  st_->ctm_motion = std::move(st_->stack.back().ctm_motion);
  st_->ctm_times = std::move(st_->stack.back().ctm_times);
  st_->attrs_shared = true;
  st_->stack.pop_back();
}
void SceneBuilder::color(const ribparse::SourceLoc&, std::span<const float> c) {
  if (motion_skip()) return;
  if (c.size() >= 3) attrs_mut().color = V3(c[0], c[1], c[2]);
  else if (c.size() == 1) attrs_mut().color = V3(c[0]);
}
void SceneBuilder::opacity(const ribparse::SourceLoc&, std::span<const float> c) {
  if (motion_skip()) return;
  if (c.size() >= 3) attrs_mut().opacity = V3(c[0], c[1], c[2]);
  else if (c.size() == 1) attrs_mut().opacity = V3(c[0]);
}
void SceneBuilder::texture_coordinates(const ribparse::SourceLoc&, const std::array<float, 8>& st) {
  attrs_mut().texture_coords = st;
}
void SceneBuilder::light_source(const ribparse::SourceLoc& loc, std::string_view name,
                                std::string_view handle, const ribparse::ParamList& params) {
  if (procedural_) {
    warn_once(loc, "LightSource inside a procedural", "lights must be declared in the scene");
    return;
  }
  if (motion_skip()) return;
  Light l;
  l.shader = make_shader(loc, name, params);
  l.handle = std::string(handle);
  uint32_t index = uint32_t(st_->lights.size());
  st_->lights.push_back(std::move(l));
  st_->light_handles[std::string(handle)] = index;
  attrs_mut().lights.push_back(index);
}
void SceneBuilder::area_light_source(const ribparse::SourceLoc& loc, std::string_view name,
                                     std::string_view handle, const ribparse::ParamList& params) {
  if (procedural_) {
    warn_once(loc, "LightSource inside a procedural", "lights must be declared in the scene");
    return;
  }
  const size_t before = st_->lights.size();
  light_source(loc, name, handle, params);
  if (st_->lights.size() == before) return;
  // The geometry that follows in this attribute block is the light's surface (sampled with rays:
  // raytrace/area_light.h).
  Light& l = st_->lights.back();
  l.area = true;
  if (auto it = st_->attrs->user.find("light"); it != st_->attrs->user.end()) {
    if (auto f = it->second.get_floats("nsamples"); !f.empty()) l.samples = int(f[0]);
    else if (auto i = it->second.get_ints("nsamples"); !i.empty()) l.samples = i[0];
  }
  l.samples = std::clamp(l.samples, 1, 1024);
  attrs_mut().area_light = int32_t(st_->lights.size() - 1);
}
void SceneBuilder::illuminate(const ribparse::SourceLoc& loc, std::string_view handle, bool on) {
  auto it = st_->light_handles.find(std::string(handle));
  if (it == st_->light_handles.end()) {
    error(loc, fmt::format("Illuminate: unknown light handle \"{}\"", handle));
    return;
  }
  auto& lights = attrs_mut().lights;
  auto pos = std::find(lights.begin(), lights.end(), it->second);
  if (on && pos == lights.end()) lights.push_back(it->second);
  if (!on && pos != lights.end()) lights.erase(pos);
}
void SceneBuilder::surface(const ribparse::SourceLoc& loc, std::string_view name,
                           const ribparse::ParamList& params) {
  if (motion_skip()) return;
  attrs_mut().surface = make_shader(loc, name, params);
}
void SceneBuilder::displacement(const ribparse::SourceLoc& loc, std::string_view name,
                                const ribparse::ParamList& params) {
  if (motion_skip()) return;
  attrs_mut().displacement = make_shader(loc, name, params);
}
void SceneBuilder::atmosphere(const ribparse::SourceLoc& loc, std::string_view name,
                              const ribparse::ParamList& params) {
  if (motion_skip()) return;
  attrs_mut().atmosphere = make_shader(loc, name, params);
}
void SceneBuilder::interior(const ribparse::SourceLoc& loc, std::string_view name,
                            const ribparse::ParamList& params) {
  attrs_mut().interior = make_shader(loc, name, params);
}
void SceneBuilder::exterior(const ribparse::SourceLoc& loc, std::string_view name,
                            const ribparse::ParamList& params) {
  attrs_mut().exterior = make_shader(loc, name, params);
}
void SceneBuilder::shading_rate(const ribparse::SourceLoc& loc, float size) {
  // A micropolygon smaller than a thousandth of a pixel only multiplies the work (and a
  // ShadingRate of 1e-9 would ask for 10^9 micropolygons per pixel): clamp, and say so.
  constexpr float kMinRate = 1e-3f;
  if (!(size >= kMinRate)) {
    ribparse::Diagnostic d;
    d.loc = loc;
    d.severity = ribparse::Severity::Warning;
    d.code = ribparse::ErrorCode::Range;
    d.message = fmt::format("ShadingRate {} is below {} (or not a number): using {}", size, kMinRate, kMinRate);
    sink_.report(d);
  }
  attrs_mut().shading_rate = size >= kMinRate ? size : kMinRate;
}
void SceneBuilder::shading_interpolation(const ribparse::SourceLoc&, std::string_view type) {
  attrs_mut().smooth_shading = type == "smooth";
}
void SceneBuilder::matte(const ribparse::SourceLoc&, bool on) { attrs_mut().matte = on; }
void SceneBuilder::bound(const ribparse::SourceLoc&, const ribparse::Bound&) {
  // A hint only: every primitive computes its own (tighter) bound.
}
void SceneBuilder::detail(const ribparse::SourceLoc&, const ribparse::Bound& b) {
  // The bound is in the current space; its raster area measures the detail (camera space here,
  // projected when a DetailRange needs it).
  Box3 box;
  const M44 m = to_camera();
  for (int i = 0; i < 8; ++i) {
    V3 c(b[(i & 1) ? 1 : 0], b[(i & 2) ? 3 : 2], b[(i & 4) ? 5 : 4]), r;
    m.multVecMatrix(c, r);
    box.extendBy(r);
  }
  Attributes& a = attrs_mut();
  a.detail_bound = box;
  a.has_detail = true;
}
void SceneBuilder::detail_range(const ribparse::SourceLoc& loc, float minv, float lowt, float upt,
                                float maxv) {
  if (!(minv <= lowt && lowt <= upt && upt <= maxv)) {
    error(loc, "DetailRange: minvisible <= lowertransition <= uppertransition <= maxvisible is "
               "required; the range is ignored");
    return;
  }
  Attributes& a = attrs_mut();
  // The detail: raster area of the Detail bound times RelativeDetail (no Detail, or a bound
  // reaching behind the eye: infinite).
  float detail = std::numeric_limits<float>::infinity();
  if (a.has_detail) {
    Camera cam(st_->options.camera);
    if (!cam.perspective() || a.detail_bound.min.z >= cam.near_clip()) {
      Box2 r = cam.raster_bound(a.detail_bound);
      detail = (r.max.x - r.min.x) * (r.max.y - r.min.y) * st_->options.relative_detail;
    }
  }
  // Importance 0..1: ramps up from minvisible to lowertransition, down from uppertransition to
  // maxvisible. A ramping-up representation takes the top of the per-sample LOD value range and
  // a ramping-down one the bottom, so two representations crossing over share the samples.
  a.lod_lo = 0, a.lod_hi = 1, a.lod_hidden = false;
  auto ramp = [](float x, float from, float to) {
    if (!std::isfinite(x)) return 1.0f;
    return to > from ? std::clamp((x - from) / (to - from), 0.0f, 1.0f) : 1.0f;
  };
  if (detail < minv || detail > maxv || (std::isinf(detail) && maxv < 1e37f)) {
    a.lod_hidden = true;
  } else if (detail < lowt) {
    a.lod_lo = 1.0f - ramp(detail, minv, lowt);
  } else if (detail > upt) {
    a.lod_hi = 1.0f - ramp(detail, upt, maxv);
  }
  if (a.lod_lo >= a.lod_hi) a.lod_hidden = true;
}
void SceneBuilder::geometric_approximation(const ribparse::SourceLoc& loc, std::string_view type,
                                           float) {
  warn_once(loc, fmt::format("GeometricApproximation \"{}\"", type), "ShadingRate alone decides");
}
void SceneBuilder::orientation(const ribparse::SourceLoc&, std::string_view o) {
  bool cs_rh = to_camera().determinant() < 0;  // camera space is left-handed
  if (o == "outside") attrs_mut().orientation_rh = cs_rh;
  else if (o == "inside") attrs_mut().orientation_rh = !cs_rh;
  else if (o == "lh") attrs_mut().orientation_rh = false;
  else if (o == "rh") attrs_mut().orientation_rh = true;
}
void SceneBuilder::reverse_orientation(const ribparse::SourceLoc&) {
  attrs_mut().orientation_rh = !st_->attrs->orientation_rh;
}
void SceneBuilder::sides(const ribparse::SourceLoc&, int sides) {
  attrs_mut().sides = sides == 1 ? 1 : 2;
}
void SceneBuilder::attribute(const ribparse::SourceLoc& loc, std::string_view name,
                             const ribparse::ParamList& params) {
  Attributes& a = attrs_mut();
  if (name == "identifier") {
    std::string n = params.get_string("name", "");
    if (!n.empty()) a.identifier = n;
  } else if (name == "displacementbound") {
    a.displacement_bound = std::max(0.0f, params.get_float("sphere", a.displacement_bound));
    a.displacement_bound_space = params.get_string("coordinatesystem", a.displacement_bound_space);
  }
  for (const auto& p : params) p.looked_up = true;
  auto& user = a.user[std::string(name)];
  // Later values of the same parameter replace earlier ones.
  ribparse::ParamList merged;
  for (const auto& p : user)
    if (!params.peek(p.name)) merged.add() = p;
  for (const auto& p : params) merged.add() = p;
  user = merged;
}
void SceneBuilder::basis(const ribparse::SourceLoc&, const ribparse::Basis& u, int ustep,
                         const ribparse::Basis& v, int vstep) {
  Attributes& a = attrs_mut();
  std::copy(u.m.begin(), u.m.end(), a.ubasis.begin());
  std::copy(v.m.begin(), v.m.end(), a.vbasis.begin());
  a.ustep = std::max(1, ustep), a.vstep = std::max(1, vstep);
  a.bicubic_bezier_u = u.name == "bezier";
  a.bicubic_bezier_v = v.name == "bezier";
}
// ---------------------------------------------------------------- transformations

void SceneBuilder::apply_transform(const M44& m, bool replace) {
  State& st = *st_;
  // A motion block inside ObjectBegin: its samples are replayed by ObjectInstance.
  if (st.in_motion && st.recording) record({}, [this, m, replace] { apply_transform(m, replace); });
  if (st.in_motion) {
    // One sample of a moving transform: the CTM follows the first sample until MotionEnd.
    st.motion_ops.emplace_back(m, replace);
    const auto& [m0, r0] = st.motion_ops.front();
    st.ctm = r0 ? m0 : m0 * st.motion_base;
    return;
  }
  st.ctm = replace ? m : m * st.ctm;
  if (replace) {
    st.ctm_motion.clear();
    st.ctm_times.clear();
  }
  for (M44& c : st.ctm_motion) c = m * c;
}
void SceneBuilder::identity(const ribparse::SourceLoc&) { apply_transform(M44(), true); }
void SceneBuilder::transform(const ribparse::SourceLoc&, const ribparse::Matrix& m) {
  apply_transform(to_m44(m), true);
}
void SceneBuilder::concat_transform(const ribparse::SourceLoc&, const ribparse::Matrix& m) {
  apply_transform(to_m44(m), false);
}
void SceneBuilder::perspective(const ribparse::SourceLoc&, float fov) {
  float t = std::tan(std::clamp(fov, 1e-3f, 179.9f) * 0.5f * kDegToRad);
  M44 p(1 / t, 0, 0, 0, 0, 1 / t, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0);
  apply_transform(p, false);
}
void SceneBuilder::translate(const ribparse::SourceLoc&, float dx, float dy, float dz) {
  M44 m;
  m.setTranslation(V3(dx, dy, dz));
  apply_transform(m, false);
}
void SceneBuilder::rotate(const ribparse::SourceLoc&, float angle, float dx, float dy, float dz) {
  V3 axis(dx, dy, dz);
  M44 m;
  if (axis.length() > 0) m.setAxisAngle(axis.normalized(), angle * kDegToRad);
  apply_transform(m, false);
}
void SceneBuilder::scale(const ribparse::SourceLoc&, float sx, float sy, float sz) {
  M44 m;
  m.setScale(V3(sx, sy, sz));
  apply_transform(m, false);
}
void SceneBuilder::skew(const ribparse::SourceLoc&, float angle, float dx1, float dy1, float dz1,
                        float dx2, float dy2, float dz2) {
  // Points shift parallel to v2 by an amount proportional to their component along a (the unit
  // vector perpendicular to v2 in the plane of v1 and v2), so that v1 turns by `angle` towards v2.
  M44 m;
  auto make = [&] {
    V3 v1(dx1, dy1, dz1), v2(dx2, dy2, dz2);
    if (v1.length() == 0 || v2.length() == 0) return;
    V3 b = v2.normalized();
    V3 a1 = v1 - b * (v1 ^ b);
    if (a1.length() == 0) return;
    V3 a = a1.normalized();
    float p = v1 ^ a, q = v1 ^ b;
    float alpha = std::atan2(q, p), target = alpha + angle * kDegToRad;
    if (!(target > -0.5f * float(M_PI) + 1e-4f && target < 0.5f * float(M_PI) - 1e-4f)) return;
    float d = std::tan(target) - q / p;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[r][c] += d * a[r] * b[c];
  };
  make();  // a degenerate skew is the identity (still one sample of a motion block)
  apply_transform(m, false);
}
void SceneBuilder::coordinate_system(const ribparse::SourceLoc&, std::string_view space) {
  st_->coordsys[std::string(space)] = to_camera();
}
void SceneBuilder::coord_sys_transform(const ribparse::SourceLoc& loc, std::string_view space) {
  auto it = st_->coordsys.find(std::string(space));
  if (it == st_->coordsys.end()) {
    error(loc, fmt::format("CoordSysTransform: unknown coordinate system \"{}\"", space));
    return;
  }
  apply_transform(st_->in_world ? it->second * st_->world_to_camera.inverse() : it->second, true);
}
void SceneBuilder::transform_begin(const ribparse::SourceLoc&) {
  st_->stack.push_back({false, nullptr, st_->ctm, st_->ctm_motion, st_->ctm_times});
}
void SceneBuilder::transform_end(const ribparse::SourceLoc& loc) {
  if (st_->stack.empty() || st_->stack.back().attribute) {
    error(loc, "TransformEnd without TransformBegin");
    return;
  }
  st_->ctm = st_->stack.back().ctm;
  st_->ctm_motion = std::move(st_->stack.back().ctm_motion);
  st_->ctm_times = std::move(st_->stack.back().ctm_times);
  st_->stack.pop_back();
}

// ---------------------------------------------------------------- objects

void SceneBuilder::attach_motion(detail::PrimitiveInfo& info) const {
  const State& st = *st_;
  const bool object_moves = !st.ctm_motion.empty();
  const bool camera_moves = st.in_world && !st.camera_motion.empty();
  if (!object_moves && !camera_moves) {
    // A sample of a deforming primitive carries the block's times, so that every sample's
    // pieces share it (merge_motion pairs them without copying it per piece).
    const bool blur = st.options.camera.shutter_close > st.options.camera.shutter_open;
    if (st.in_motion && blur && st.motion_times.size() >= 2) info.motion_times = st.motion_times;
    return;
  }
  const std::vector<float>& times = object_moves ? st.ctm_times : st.camera_times;
  // A moving camera combines with a moving object only when their times agree.
  const bool camera = camera_moves && (!object_moves || st.camera_times == st.ctm_times);
  info.motion_times = times;
  info.motion_to_camera.resize(times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    const M44& obj = object_moves ? st.ctm_motion[k] : st.ctm;
    const M44& cam = camera ? st.camera_motion[k] : st.world_to_camera;
    info.motion_to_camera[k] = st.in_world ? obj * cam : obj;
  }
}

void SceneBuilder::add_object(const ribparse::SourceLoc& loc, std::string_view request,
                              std::vector<PrimitivePtr> prims) {
  if (st_->in_motion) {
    // One sample of a deforming primitive: kept until MotionEnd merges the samples.
    if (st_->motion_prims.empty()) {
      st_->motion_request = std::string(request);
      st_->motion_loc = loc;
    }
    st_->motion_prims.push_back(std::move(prims));
    return;
  }
  if (prims.empty()) return;
  if (procedural_) {
    for (auto& p : prims) collected_.push_back(std::move(p));
    st_->attrs_shared = true;
    return;
  }
  Object o;
  if (!st_->solids.empty()) {
    // Geometry directly inside a union/intersection/difference is its own primitive solid.
    int node = st_->solids.back();
    if (st_->csg->nodes()[size_t(node)].op != CsgOp::Primitive)
      node = st_->csg->add(CsgOp::Primitive, node);
    o.csg_node = node;
  }
  const Attributes& a = *st_->attrs;
  if (!a.identifier.empty()) {
    o.name = a.identifier;
  } else {
    int n = ++st_->name_counts[std::string(request)];
    o.name = fmt::format("{}_{}", request, n);
  }
  o.attributes = st_->attrs;
  st_->attrs_shared = true;
  o.object_to_camera = to_camera();
  o.loc = loc;
  o.request = std::string(request);
  for (auto& p : prims) o.primitives.push_back(std::shared_ptr<const Primitive>(std::move(p)));
  st_->objects.push_back(std::move(o));
}

std::shared_ptr<detail::PrimitiveInfo> SceneBuilder::primitive_info(const ribparse::ParamList& params) {
  st_->attrs_shared = true;
  auto info = detail::make_info(params, to_camera(), st_->attrs);
  attach_motion(*info);
  return info;
}

bool SceneBuilder::perspective() const { return st_->options.camera.projection == ProjectionKind::Perspective; }

void SceneBuilder::quadric(const ribparse::SourceLoc& loc, std::string_view request,
                           const void* qp, const ribparse::ParamList& params) {
  if (st_->attrs->lod_hidden) return;
  const auto& q = *static_cast<const detail::QuadricParams*>(qp);
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  detail::build_quadric(q, info, uint32_t(st_->objects.size()), st_->seq, prims);
  add_object(loc, request, std::move(prims));
}

#define DICE_RECORD(...)                                          \
  if (record(loc, [=, this, params = ribparse::ParamList(params)] { __VA_ARGS__; })) return;

void SceneBuilder::sphere(const ribparse::SourceLoc& loc, float radius, float zmin, float zmax,
                          float thetamax, const ribparse::ParamList& params) {
  DICE_RECORD(sphere(loc, radius, zmin, zmax, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Sphere, q.a = radius, q.b = zmin, q.c = zmax, q.thetamax = thetamax;
  quadric(loc, "Sphere", &q, params);
}
void SceneBuilder::cone(const ribparse::SourceLoc& loc, float height, float radius, float thetamax,
                        const ribparse::ParamList& params) {
  DICE_RECORD(cone(loc, height, radius, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Cone, q.a = height, q.b = radius, q.thetamax = thetamax;
  quadric(loc, "Cone", &q, params);
}
void SceneBuilder::cylinder(const ribparse::SourceLoc& loc, float radius, float zmin, float zmax,
                            float thetamax, const ribparse::ParamList& params) {
  DICE_RECORD(cylinder(loc, radius, zmin, zmax, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Cylinder, q.a = radius, q.b = zmin, q.c = zmax;
  q.thetamax = thetamax;
  quadric(loc, "Cylinder", &q, params);
}
void SceneBuilder::hyperboloid(const ribparse::SourceLoc& loc, const std::array<float, 3>& p1,
                               const std::array<float, 3>& p2, float thetamax,
                               const ribparse::ParamList& params) {
  DICE_RECORD(hyperboloid(loc, p1, p2, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Hyperboloid;
  q.p1 = V3(p1[0], p1[1], p1[2]), q.p2 = V3(p2[0], p2[1], p2[2]), q.thetamax = thetamax;
  quadric(loc, "Hyperboloid", &q, params);
}
void SceneBuilder::paraboloid(const ribparse::SourceLoc& loc, float rmax, float zmin, float zmax,
                              float thetamax, const ribparse::ParamList& params) {
  DICE_RECORD(paraboloid(loc, rmax, zmin, zmax, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Paraboloid, q.a = rmax, q.b = zmin, q.c = zmax;
  q.thetamax = thetamax;
  quadric(loc, "Paraboloid", &q, params);
}
void SceneBuilder::disk(const ribparse::SourceLoc& loc, float height, float radius, float thetamax,
                        const ribparse::ParamList& params) {
  DICE_RECORD(disk(loc, height, radius, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Disk, q.a = height, q.b = radius, q.thetamax = thetamax;
  quadric(loc, "Disk", &q, params);
}
void SceneBuilder::torus(const ribparse::SourceLoc& loc, float rmaj, float rmin, float phimin,
                         float phimax, float thetamax, const ribparse::ParamList& params) {
  DICE_RECORD(torus(loc, rmaj, rmin, phimin, phimax, thetamax, params))
  detail::QuadricParams q;
  q.kind = detail::QuadricKind::Torus, q.a = rmaj, q.b = rmin, q.c = phimin, q.d = phimax;
  q.thetamax = thetamax;
  quadric(loc, "Torus", &q, params);
}

void SceneBuilder::polygons_common(const ribparse::SourceLoc& loc, std::string_view request,
                                   std::vector<int> nloops, std::vector<int> nverts,
                                   std::vector<int> verts, const ribparse::ParamList& params) {
  if (st_->attrs->lod_hidden) return;
  std::vector<V3> P = detail::read_positions(params);
  if (P.empty()) {
    error(loc, fmt::format("{}: no \"P\" given", request));
    return;
  }
  auto info = primitive_info(params);
  info->polygon = true;
  std::vector<PrimitivePtr> prims;
  std::string err;
  if (!detail::build_polygons(nloops, nverts, verts, P, info, uint32_t(st_->objects.size()),
                              st_->seq, prims, &err)) {
    error(loc, fmt::format("{}: {}", request, err));
    return;
  }
  add_object(loc, request, std::move(prims));
}

void SceneBuilder::polygon(const ribparse::SourceLoc& loc, int nvertices,
                           const ribparse::ParamList& params) {
  DICE_RECORD(polygon(loc, nvertices, params))
  std::vector<int> verts(static_cast<size_t>(std::max(0, nvertices)));
  for (int i = 0; i < nvertices; ++i) verts[size_t(i)] = i;
  polygons_common(loc, "Polygon", {1}, {nvertices}, verts, params);
}
void SceneBuilder::general_polygon(const ribparse::SourceLoc& loc, std::span<const int> nvertices,
                                   const ribparse::ParamList& params) {
  std::vector<int> nv(nvertices.begin(), nvertices.end());
  DICE_RECORD(general_polygon(loc, nv, params))
  int total = 0;
  for (int n : nv) total += std::max(0, n);
  std::vector<int> verts(static_cast<size_t>(total));
  for (int i = 0; i < total; ++i) verts[size_t(i)] = i;
  polygons_common(loc, "GeneralPolygon", {int(nv.size())}, nv, verts, params);
}
void SceneBuilder::points_polygons(const ribparse::SourceLoc& loc, std::span<const int> nvertices,
                                   std::span<const int> vertices,
                                   const ribparse::ParamList& params) {
  std::vector<int> nv(nvertices.begin(), nvertices.end()), vs(vertices.begin(), vertices.end());
  DICE_RECORD(points_polygons(loc, nv, vs, params))
  std::vector<int> nl(nv.size(), 1);
  polygons_common(loc, "PointsPolygons", nl, nv, vs, params);
}
void SceneBuilder::points_general_polygons(const ribparse::SourceLoc& loc,
                                           std::span<const int> nloops,
                                           std::span<const int> nvertices,
                                           std::span<const int> vertices,
                                           const ribparse::ParamList& params) {
  std::vector<int> nl(nloops.begin(), nloops.end()), nv(nvertices.begin(), nvertices.end()),
      vs(vertices.begin(), vertices.end());
  DICE_RECORD(points_general_polygons(loc, nl, nv, vs, params))
  polygons_common(loc, "PointsGeneralPolygons", nl, nv, vs, params);
}

void SceneBuilder::patch(const ribparse::SourceLoc& loc, std::string_view type,
                         const ribparse::ParamList& params) {
  std::string t(type);
  DICE_RECORD(patch(loc, t, params))
  int n = type == "bicubic" ? 4 : 2;
  patch_mesh_impl(loc, type, n, "nonperiodic", n, "nonperiodic", params);
}
void SceneBuilder::patch_mesh(const ribparse::SourceLoc& loc, std::string_view type, int nu,
                              std::string_view uwrap, int nv, std::string_view vwrap,
                              const ribparse::ParamList& params) {
  std::string t(type), uw(uwrap), vw(vwrap);
  DICE_RECORD(patch_mesh(loc, t, nu, uw, nv, vw, params))
  patch_mesh_impl(loc, type, nu, uwrap, nv, vwrap, params);
}
void SceneBuilder::patch_mesh_impl(const ribparse::SourceLoc& loc, std::string_view type, int nu,
                                   std::string_view uwrap, int nv, std::string_view vwrap,
                                   const ribparse::ParamList& params) {
  if (st_->attrs->lod_hidden) return;
  bool bicubic = type == "bicubic";
  if (!bicubic && type != "bilinear") {
    error(loc, fmt::format("PatchMesh: unknown type \"{}\"", type));
    return;
  }
  std::vector<V3> P = detail::read_positions(params, nu, nv);
  const char* request = (nu == (bicubic ? 4 : 2) && nv == nu && uwrap == "nonperiodic" &&
                         vwrap == "nonperiodic")
                            ? "Patch"
                            : "PatchMesh";
  if (P.empty()) {
    error(loc, fmt::format("{}: no \"P\", \"Pw\" or \"Pz\" given", request));
    return;
  }
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  std::string err;
  if (!detail::build_patch_mesh(bicubic, nu, uwrap == "periodic", nv, vwrap == "periodic", P,
                                info, uint32_t(st_->objects.size()), st_->seq, prims, &err)) {
    error(loc, fmt::format("{}: {}", request, err));
    return;
  }
  add_object(loc, request, std::move(prims));
}

// ---- NuPatch and TrimCurve (nupatch.cpp, trim.cpp)
void SceneBuilder::trim_curve(const ribparse::SourceLoc& loc, std::span<const int> ncurves,
                              std::span<const int> order, std::span<const float> knot,
                              std::span<const float> min, std::span<const float> max,
                              std::span<const int> n, std::span<const float> u,
                              std::span<const float> v, std::span<const float> w) {
  auto loops = std::make_shared<TrimLoops>();
  std::string err;
  if (!detail::build_trim_loops(ncurves, order, knot, min, max, n, u, v, w, *loops, &err)) {
    error(loc, fmt::format("TrimCurve: {}", err));
    return;
  }
  attrs_mut().trim = loops->loops.empty() ? nullptr : std::move(loops);
}
void SceneBuilder::nu_patch(const ribparse::SourceLoc& loc, int nu, int uorder,
                            std::span<const float> uknot, float umin, float umax, int nv,
                            int vorder, std::span<const float> vknot, float vmin, float vmax,
                            const ribparse::ParamList& params) {
  std::vector<float> uk(uknot.begin(), uknot.end()), vk(vknot.begin(), vknot.end());
  DICE_RECORD(nu_patch(loc, nu, uorder, uk, umin, umax, nv, vorder, vk, vmin, vmax, params))
  if (st_->attrs->lod_hidden) return;
  detail::NuPatchParams np;
  np.nu = nu, np.uorder = uorder, np.nv = nv, np.vorder = vorder;
  np.uknot = uk, np.vknot = vk;
  np.umin = umin, np.umax = umax, np.vmin = vmin, np.vmax = vmax;
  size_t count = size_t(std::max(0, nu)) * size_t(std::max(0, nv));
  if (auto pw = params.find("Pw"); pw && pw->floats.size() == count * 4) {
    np.Pw = pw->floats;
  } else {
    std::vector<V3> P = detail::read_positions(params, nu, nv);
    if (P.size() != count) {
      error(loc, "NuPatch: expected nu*nv points in \"P\", \"Pw\" or \"Pz\"");
      return;
    }
    np.Pw.reserve(count * 4);
    for (const V3& p : P) np.Pw.insert(np.Pw.end(), {p.x, p.y, p.z, 1.0f});
  }
  const Attributes& a = *st_->attrs;
  if (a.trim) {
    auto sense = a.user.find("trimcurve");
    bool outside = sense != a.user.end() && sense->second.get_string("sense", "inside") == "outside";
    if (outside != a.trim->keep_outside) {
      auto t = std::make_shared<TrimLoops>(*a.trim);
      t->keep_outside = outside;
      np.trim = t;
    } else {
      np.trim = a.trim;
    }
  }
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  std::string err;
  if (!detail::build_nupatch(np, info, uint32_t(st_->objects.size()), st_->seq, prims, &err)) {
    error(loc, fmt::format("NuPatch: {}", err));
    return;
  }
  add_object(loc, "NuPatch", std::move(prims));
}

// Primitives of the later issue: valid requests, reported once and skipped.
void SceneBuilder::subdivision_mesh(const ribparse::SourceLoc& loc, std::string_view scheme,
                                    std::span<const int> nvertices, std::span<const int> vertices,
                                    std::span<const std::string> tags, std::span<const int> nargs,
                                    std::span<const int> intargs, std::span<const float> floatargs,
                                    const ribparse::ParamList& params) {
  detail::SubdivInput in;
  in.scheme = std::string(scheme);
  in.nverts.assign(nvertices.begin(), nvertices.end());
  in.verts.assign(vertices.begin(), vertices.end());
  in.tags.assign(tags.begin(), tags.end());
  in.nargs.assign(nargs.begin(), nargs.end());
  in.intargs.assign(intargs.begin(), intargs.end());
  in.floatargs.assign(floatargs.begin(), floatargs.end());
  DICE_RECORD(subdivision_mesh(loc, in.scheme, in.nverts, in.verts, in.tags, in.nargs, in.intargs,
                               in.floatargs, params))
  if (st_->attrs->lod_hidden) return;
  in.P = detail::read_positions(params);
  if (in.P.empty()) {
    error(loc, "SubdivisionMesh: no \"P\" given");
    return;
  }
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  std::string err, warn;
  if (!detail::build_subdivision_mesh(in, info, uint32_t(st_->objects.size()), st_->seq, prims,
                                      &err, &warn)) {
    error(loc, fmt::format("SubdivisionMesh: {}", err));
    return;
  }
  if (!warn.empty()) {
    ribparse::Diagnostic d;
    d.loc = loc;
    d.severity = ribparse::Severity::Warning;
    d.code = ribparse::ErrorCode::Consistency;
    d.message = fmt::format("SubdivisionMesh: {}", warn);
    sink_.report(d);
  }
  add_object(loc, "SubdivisionMesh", std::move(prims));
}
void SceneBuilder::points(const ribparse::SourceLoc& loc, int npoints,
                          const ribparse::ParamList& params) {
  DICE_RECORD(points(loc, npoints, params))
  if (st_->attrs->lod_hidden) return;
  std::vector<V3> P = detail::read_positions(params);
  if (P.empty() || (npoints > 0 && P.size() != size_t(npoints))) {
    error(loc, "Points: \"P\" must hold npoints points");
    return;
  }
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  std::string err;
  if (!detail::build_points(P, info, perspective(), uint32_t(st_->objects.size()), st_->seq, prims, &err)) {
    error(loc, fmt::format("Points: {}", err));
    return;
  }
  add_object(loc, "Points", std::move(prims));
}
void SceneBuilder::curves(const ribparse::SourceLoc& loc, std::string_view type,
                          std::span<const int> nvertices, std::string_view wrap,
                          const ribparse::ParamList& params) {
  std::string t(type), w(wrap);
  std::vector<int> nv(nvertices.begin(), nvertices.end());
  DICE_RECORD(curves(loc, t, nv, w, params))
  if (st_->attrs->lod_hidden) return;
  if (t != "linear" && t != "cubic") {
    error(loc, fmt::format("Curves: unknown type \"{}\" (linear or cubic)", t));
    return;
  }
  if (w != "periodic" && w != "nonperiodic") {
    error(loc, fmt::format("Curves: unknown wrap \"{}\" (periodic or nonperiodic)", w));
    return;
  }
  detail::CurvesInput in;
  in.cubic = t == "cubic";
  in.periodic = w == "periodic";
  in.nvertices = nv;
  in.P = detail::read_positions(params);
  in.vbasis = st_->attrs->vbasis;
  in.vstep = st_->attrs->vstep;
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  std::string err;
  if (!detail::build_curves(in, info, perspective(), uint32_t(st_->objects.size()), st_->seq, prims, &err)) {
    error(loc, fmt::format("Curves: {}", err));
    return;
  }
  add_object(loc, "Curves", std::move(prims));
}
void SceneBuilder::blobby(const ribparse::SourceLoc& loc, int nleaf, std::span<const int> code,
                          std::span<const float> floats, std::span<const std::string> strings,
                          const ribparse::ParamList& params) {
  detail::BlobbyField::Input in;
  in.nleaf = nleaf;
  in.code.assign(code.begin(), code.end());
  in.floats.assign(floats.begin(), floats.end());
  in.strings.assign(strings.begin(), strings.end());
  DICE_RECORD(blobby(loc, in.nleaf, in.code, in.floats, in.strings, params))
  if (st_->attrs->lod_hidden) return;
  std::string err, warn;
  const M44 obj_to_world = to_camera() * st_->world_to_camera.inverse();
  auto field = detail::BlobbyField::compile(in, obj_to_world, detail::load_blobby_depth_map, &err, &warn);
  if (!warn.empty()) {
    ribparse::Diagnostic d;
    d.loc = loc;
    d.severity = ribparse::Severity::Warning;
    d.code = ribparse::ErrorCode::Consistency;
    d.message = fmt::format("Blobby: {}", warn);
    sink_.report(d);
  }
  if (!field) {
    error(loc, fmt::format("Blobby: {}", err));
    return;
  }
  auto info = primitive_info(params);
  std::vector<PrimitivePtr> prims;
  const float cell = detail::blobby_cell_size(Camera(st_->options.camera), *field, *info);
  if (!detail::build_blobby(field, info, nleaf, cell, uint32_t(st_->objects.size()), st_->seq,
                            prims, &err)) {
    error(loc, fmt::format("Blobby: {}", err));
    return;
  }
  if (st_->in_motion) st_->motion_blobbies.push_back({field, info, nleaf, cell});
  add_object(loc, "Blobby", std::move(prims));
}
void SceneBuilder::procedural(const ribparse::SourceLoc& loc, std::string_view name,
                              std::span<const std::string> args, const ribparse::Bound& bound) {
  std::string n(name);
  std::vector<std::string> a(args.begin(), args.end());
  ribparse::Bound bd = bound;
  if (motion_skip()) return;
  if (record(loc, [=, this] { procedural(loc, n, a, bd); })) return;
  if (st_->attrs->lod_hidden) return;
  auto state = std::make_shared<ProceduralState>();
  state->options = st_->options;
  state->attrs = st_->attrs;
  st_->attrs_shared = true;
  state->ctm = st_->ctm;
  state->world_to_camera = st_->world_to_camera;
  state->coordsys = st_->coordsys;
  state->lights = st_->lights;
  state->rib_path = procedural_ ? procedural_->rib_path : rib_path_;
  state->depth = procedural_ ? procedural_->depth + 1 : 0;
  auto user = st_->options.user.find("user");
  bool rib_allows = user != st_->options.user.end() &&
                    (user->second.get_int("allowrunprogram", 0) != 0 ||
                     user->second.get_float("allowrunprogram", 0) != 0);
  state->allow_programs = allow_programs_ || rib_allows || (procedural_ && procedural_->allow_programs);
  if (state->depth >= detail::kMaxProceduralDepth) {
    error(loc, fmt::format("Procedural \"{}\": nested more than {} levels deep", n,
                           detail::kMaxProceduralDepth));
    return;
  }
  Box3 box(V3(bd[0], bd[2], bd[4]), V3(bd[1], bd[3], bd[5]));
  std::string err;
  PrimitivePtr p = detail::make_procedural(n, a, box, state, &err);
  if (!p) {
    error(loc, fmt::format("Procedural \"{}\": {}", n, err));
    return;
  }
  p->object = uint32_t(st_->objects.size());
  p->key.root = st_->seq++;
  std::vector<PrimitivePtr> prims;
  prims.push_back(std::move(p));
  add_object(loc, "Procedural", std::move(prims));
}
void SceneBuilder::begin_procedural(std::shared_ptr<const ProceduralState> state) {
  procedural_ = std::move(state);
  const ProceduralState& s = *procedural_;
  st_->options = s.options;
  st_->attrs = std::make_shared<Attributes>(*s.attrs);
  st_->attrs_shared = false;
  st_->ctm = s.ctm;
  st_->world_to_camera = s.world_to_camera;
  st_->coordsys = s.coordsys;
  st_->lights = s.lights;
  st_->in_world = true;
  rib_path_ = s.rib_path;
}
std::vector<PrimitivePtr> SceneBuilder::take_primitives() { return std::move(collected_); }
void SceneBuilder::geometry(const ribparse::SourceLoc& loc, std::string_view type,
                            const ribparse::ParamList&) {
  warn_once(loc, fmt::format("Geometry \"{}\"", type), "no implementation-specific geometry");
}
void SceneBuilder::solid_begin(const ribparse::SourceLoc& loc, std::string_view op) {
  CsgOp kind;
  if (op == "primitive") kind = CsgOp::Primitive;
  else if (op == "union") kind = CsgOp::Union;
  else if (op == "intersection") kind = CsgOp::Intersection;
  else if (op == "difference") kind = CsgOp::Difference;
  else {
    error(loc, fmt::format("SolidBegin: unknown operation \"{}\" (\"primitive\", \"union\", "
                           "\"intersection\" or \"difference\"); treated as \"union\"", op));
    kind = CsgOp::Union;
  }
  if (!st_->csg) st_->csg = std::make_shared<CsgTree>();
  if (st_->csg->size() >= 32767) {
    error(loc, "SolidBegin: too many solids in one frame");
    st_->solids.push_back(st_->solids.empty() ? st_->csg->add(kind, -1) : st_->solids.back());
    return;
  }
  st_->solids.push_back(st_->csg->add(kind, st_->solids.empty() ? -1 : st_->solids.back()));
}
void SceneBuilder::solid_end(const ribparse::SourceLoc& loc) {
  if (st_->solids.empty()) {
    error(loc, "SolidEnd without SolidBegin");
    return;
  }
  st_->solids.pop_back();
}

void SceneBuilder::object_begin(const ribparse::SourceLoc& loc, std::string_view handle) {
  if (st_->recording) {
    error(loc, "ObjectBegin inside an object definition");
    return;
  }
  st_->recording = true;
  st_->defining = std::string(handle);
  st_->object_begin_ctm = st_->ctm;
  st_->current.clear();
  st_->stack.push_back({true, st_->attrs, st_->ctm, st_->ctm_motion, st_->ctm_times});
  st_->attrs_shared = true;
}
void SceneBuilder::object_end(const ribparse::SourceLoc& loc) {
  if (!st_->recording) {
    error(loc, "ObjectEnd without ObjectBegin");
    return;
  }
  st_->recording = false;
  st_->retained[st_->defining] = std::move(st_->current);
  st_->current.clear();
  attribute_end(loc);
}
void SceneBuilder::object_instance(const ribparse::SourceLoc& loc, std::string_view handle) {
  auto it = st_->retained.find(std::string(handle));
  if (it == st_->retained.end()) {
    error(loc, fmt::format("ObjectInstance: unknown object \"{}\"", handle));
    return;
  }
  if (st_->instancing > 8) {
    error(loc, "ObjectInstance nested too deeply");
    return;
  }
  if (st_->recording) {
    std::string h(handle);
    record(loc, [this, loc, h] { object_instance(loc, h); });
    return;
  }
  ++st_->instancing;
  M44 saved = st_->ctm;
  std::vector<M44> saved_motion = st_->ctm_motion;
  for (const Recorded& r : it->second) {
    st_->ctm = r.relative * saved;
    for (size_t k = 0; k < saved_motion.size(); ++k) st_->ctm_motion[k] = r.relative * saved_motion[k];
    r.call();
  }
  st_->ctm = saved;
  st_->ctm_motion = std::move(saved_motion);
  --st_->instancing;
}
void SceneBuilder::motion_begin(const ribparse::SourceLoc& loc, std::span<const float> times) {
  State& st = *st_;
  if (st.recording && !st.in_motion) {
    std::vector<float> t(times.begin(), times.end());
    record(loc, [this, loc, t] { motion_begin(loc, t); });
  }
  if (st.in_motion) {
    error(loc, "MotionBegin inside a motion block");
    return;
  }
  st.motion_times.assign(times.begin(), times.end());
  bool ascending = !st.motion_times.empty();
  for (size_t i = 0; i < st.motion_times.size(); ++i)
    ascending = ascending && std::isfinite(st.motion_times[i]) &&
                (i == 0 || st.motion_times[i] > st.motion_times[i - 1]);
  if (!ascending) {
    error(loc, "MotionBegin: the times must be finite and increasing");
    st.motion_times.assign(1, 0.0f);  // the block's first request is used
  }
  st.in_motion = true;
  st.motion_count = 0;
  st.motion_base = st.ctm;
  st.motion_base_motion = st.ctm_motion;
  st.motion_ops.clear();
  st.motion_prims.clear();
  st.motion_blobbies.clear();
}
void SceneBuilder::motion_end(const ribparse::SourceLoc& loc) {
  State& st = *st_;
  if (st.recording && st.in_motion) record(loc, [this, loc] { motion_end(loc); });
  if (!st.in_motion) {
    error(loc, "MotionEnd without MotionBegin");
    return;
  }
  st.in_motion = false;
  st.motion_count = 0;
  const size_t n = st.motion_times.size();
  // Without a shutter interval only the block's first request counts (the shutter-open one).
  const bool blur = st.options.camera.shutter_close > st.options.camera.shutter_open && n >= 2;
  // (The parser reports a block whose request count differs from its times; its first
  // request is used.)
  if (!st.motion_ops.empty()) {
    const bool moving = blur && st.motion_ops.size() == n;
    // The earlier motion of the CTM combines with this one when the times agree.
    const bool base_moves = !st.motion_base_motion.empty() && st.ctm_times == st.motion_times;
    auto sample = [&](size_t k) {
      const auto& [m, replace] = st.motion_ops[k];
      return replace ? m : m * (base_moves ? st.motion_base_motion[k] : st.motion_base);
    };
    st.ctm = sample(0);
    if (moving) {
      st.ctm_motion.resize(n);
      for (size_t k = 0; k < n; ++k) st.ctm_motion[k] = sample(k);
      st.ctm_times = st.motion_times;
    } else if (!base_moves) {
      st.ctm_motion.clear();
      st.ctm_times.clear();
    }
  }
  if (!st.motion_prims.empty()) {
    std::vector<std::vector<PrimitivePtr>> samples = std::move(st.motion_prims);
    st.motion_prims.clear();
    const std::string request = st.motion_request;
    std::vector<PrimitivePtr> prims;
    std::string err;
    std::vector<State::MotionBlobby> blobbies = std::move(st.motion_blobbies);
    st.motion_blobbies.clear();
    if (blur && samples.size() == n && request == "Blobby") {
      // Deformation: polygonised at the first time, each point carried by its leaves (blobby.h).
      bool same = blobbies.size() == n;
      for (size_t k = 1; same && k < n; ++k)
        same = blobbies[k].nleaf == blobbies[0].nleaf && blobbies[k].field->same_program(*blobbies[0].field);
      std::vector<std::shared_ptr<const detail::BlobbyField>> later;
      for (size_t k = 1; same && k < n; ++k) later.push_back(blobbies[k].field);
      if (same && detail::build_blobby(blobbies[0].field, blobbies[0].info, blobbies[0].nleaf,
                                       blobbies[0].cell, uint32_t(st.objects.size()), st.seq,
                                       prims, &err, std::move(later))) {
        add_object(st.motion_loc, request, std::move(prims));
      } else {
        if (!same) err = "the samples' code (opcodes and operands) differs";
        error(st.motion_loc, fmt::format("Blobby in a motion block: {}; its first sample is used", err));
        add_object(st.motion_loc, request, std::move(samples.front()));
      }
    } else if (blur && samples.size() == n && detail::merge_motion(st.motion_times, samples, prims, &err)) {
      add_object(st.motion_loc, request, std::move(prims));
    } else {
      if (blur && samples.size() == n)
        error(st.motion_loc, fmt::format("{} in a motion block: {}; its first sample is used", request, err));
      add_object(st.motion_loc, request, std::move(samples.front()));
    }
  }
  st.motion_ops.clear();
}
// Maps are made when the request is read (RISpec §7.1), so a later frame can use them.
namespace {
MapRequest map_request(MapKind kind, const Options& o, const std::string& rib_path,
                       const ribparse::ParamList& params) {
  MapRequest r;
  r.kind = kind;
  r.search.push_back("");
  for (const auto& d : o.texture_path) r.search.push_back(d);
  const size_t slash = rib_path.find_last_of('/');
  if (slash != std::string::npos) r.search.push_back(rib_path.substr(0, slash));
  r.compression = params.get_string("compression", "zip");
  r.format = params.get_string("format", "");
  return r;
}
}  // namespace
void SceneBuilder::make_map_now(const ribparse::SourceLoc& loc, const MapRequest& r) {
  std::string err;
  if (make_map(r, err)) return;
  // A picture an earlier frame's display writes but that is not there: that frame was not
  // rendered (buffy render --frames) or could not write it.
  for (const std::string& in : r.inputs)
    if (auto it = frame_outputs_.find(in); it != frame_outputs_.end() && err.find(in) != std::string::npos)
      err += fmt::format(" ({} writes it: render that frame first; --frames may have skipped it)", it->second);
  error(loc, r.output.empty() ? err : fmt::format("{}: {}", r.output, err));
}
void SceneBuilder::make_texture(const ribparse::SourceLoc& loc, std::string_view picture,
                                std::string_view texture, std::string_view swrap,
                                std::string_view twrap, std::string_view filter, float swidth,
                                float twidth, const ribparse::ParamList& params) {
  MapRequest r = map_request(MapKind::texture, st_->options, rib_path_, params);
  r.inputs = {std::string(picture)};
  r.output = texture;
  r.swrap = swrap, r.twrap = twrap, r.filter = filter, r.swidth = swidth, r.twidth = twidth;
  make_map_now(loc, r);
}
void SceneBuilder::make_lat_long_environment(const ribparse::SourceLoc& loc,
                                             std::string_view picture, std::string_view texture,
                                             std::string_view filter, float swidth, float twidth,
                                             const ribparse::ParamList& params) {
  MapRequest r = map_request(MapKind::latlong, st_->options, rib_path_, params);
  r.inputs = {std::string(picture)};
  r.output = texture;
  r.filter = filter, r.swidth = swidth, r.twidth = twidth;
  make_map_now(loc, r);
}
void SceneBuilder::make_cube_face_environment(const ribparse::SourceLoc& loc,
                                              std::span<const std::string> faces,
                                              std::string_view texture, float fov,
                                              std::string_view filter, float swidth, float twidth,
                                              const ribparse::ParamList& params) {
  MapRequest r = map_request(MapKind::cubeface, st_->options, rib_path_, params);
  r.inputs.assign(faces.begin(), faces.end());
  r.output = texture;
  r.fov = fov, r.filter = filter, r.swidth = swidth, r.twidth = twidth;
  make_map_now(loc, r);
}
void SceneBuilder::make_shadow(const ribparse::SourceLoc& loc, std::string_view picture,
                               std::string_view texture, const ribparse::ParamList& params) {
  MapRequest r = map_request(MapKind::shadow, st_->options, rib_path_, params);
  r.inputs = {std::string(picture)};
  r.output = texture;
  make_map_now(loc, r);
}

}  // namespace dice
