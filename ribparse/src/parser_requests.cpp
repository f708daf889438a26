// Handlers of the non-geometric requests: declarations, blocks, options, attributes,
// transformations, texture utilities, archives and conditional RIB. Each reads its arguments,
// checks them, and calls the target only when the whole request is valid.
#include <algorithm>
#include <cmath>

#include "parser_impl.h"

namespace ribparse {

using namespace detail;

namespace {
bool one_of(std::string_view v, std::initializer_list<std::string_view> options) {
  for (auto o : options)
    if (v == o) return true;
  return false;
}
}  // namespace

// ---- declarations, protocol, errors ----

void Parser::Impl::handle_version() {
  float v;
  if (!arg_float(&v, "version number") || !expect_no_args()) return;
  if (v >= 4.0f) warn_req("RIB protocol version " + std::to_string(v) + " is newer than 3.x");
  target.version(req_loc, v);
}

void Parser::Impl::handle_Declare() {
  std::string name, decl;
  if (!arg_string(&name, "name") || !arg_string(&decl, "declaration") || !expect_no_args()) return;
  if (name.empty() || name.find_first_of(" \t\n") != std::string::npos) {
    error_req("bad name \"" + name.substr(0, 80) + "\"", ErrorCode::BadToken);
    return;
  }
  Declaration d;
  std::string err;
  if (!parse_declaration(decl, &d, nullptr, &err)) {
    error_req("bad declaration \"" + decl.substr(0, 80) + "\" for \"" + name.substr(0, 80) +
                  "\": " + err,
              ErrorCode::BadToken);
    return;
  }
  if (declarations.size() > 1000000 && !declarations.count(name)) {
    error_req("too many declarations", ErrorCode::Limit);
    return;
  }
  declarations[name] = d;
  builtin_declarations.erase(name);
  target.declare(req_loc, name, decl, d);
}

void Parser::Impl::handle_ErrorHandler() {
  std::string name;
  if (!arg_string(&name, "handler") || !expect_no_args()) return;
  if (name == "ignore") mode = ErrorMode::Ignore;
  else if (name == "print") mode = ErrorMode::Print;
  else if (name == "abort") mode = ErrorMode::Abort;
  else {
    error_req("unknown handler \"" + name.substr(0, 80) + "\" (ignore, print or abort)",
              ErrorCode::BadToken);
    return;
  }
  target.error_handler(req_loc, name);
}

// ---- archives ----

void Parser::Impl::handle_ReadArchive() {
  std::string name;
  if (!arg_string(&name, "archive name") || !read_params(ParamContext::Option)) return;
  if (!opts.expand_archives) {
    target.read_archive(req_loc, name, params);
    return;
  }
  read_archive(name);
}

void Parser::Impl::handle_ArchiveBegin() {
  std::string name;
  if (!arg_string(&name, "archive name") || !read_params(ParamContext::Option)) return;
  if (!opts.expand_archives) {
    if (!push_block(BlockKind::Archive, false, false)) return;
    target.archive_begin(req_loc, name, params);
    return;
  }
  record_inline_archive(name);
}

void Parser::Impl::handle_ArchiveEnd() {
  if (!expect_no_args()) return;
  if (!pop_block(BlockKind::Archive, "ArchiveBegin")) return;
  target.archive_end(req_loc);
}

// ---- blocks ----

void Parser::Impl::handle_FrameBegin() {
  int n;
  if (!arg_int(&n, "frame number") || !expect_no_args()) return;
  if (!push_block(BlockKind::Frame, true, true)) return;
  frame_number = n;
  target.frame_begin(req_loc, n);
}

void Parser::Impl::handle_FrameEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::Frame, "FrameBegin")) return;
  target.frame_end(req_loc);
}

void Parser::Impl::handle_WorldBegin() {
  if (!expect_no_args()) return;
  if (!push_block(BlockKind::World, true, false)) return;
  target.world_begin(req_loc);
}

void Parser::Impl::handle_WorldEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::World, "WorldBegin")) return;
  target.world_end(req_loc);
}

void Parser::Impl::handle_AttributeBegin() {
  if (!expect_no_args()) return;
  if (!push_block(BlockKind::Attribute, true, false)) return;
  target.attribute_begin(req_loc);
}

void Parser::Impl::handle_AttributeEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::Attribute, "AttributeBegin")) return;
  target.attribute_end(req_loc);
}

void Parser::Impl::handle_TransformBegin() {
  if (!expect_no_args()) return;
  if (!push_block(BlockKind::Transform, false, false)) return;
  target.transform_begin(req_loc);
}

void Parser::Impl::handle_TransformEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::Transform, "TransformBegin")) return;
  target.transform_end(req_loc);
}

void Parser::Impl::handle_SolidBegin() {
  std::string op;
  if (!arg_string(&op, "operation") || !expect_no_args()) return;
  if (!one_of(op, {"primitive", "intersection", "union", "difference"})) {
    error_req("unknown operation \"" + op.substr(0, 80) +
                  "\" (primitive, intersection, union or difference)",
              ErrorCode::BadToken);
    return;
  }
  if (!push_block(BlockKind::Solid, true, false)) return;
  target.solid_begin(req_loc, op);
}

void Parser::Impl::handle_SolidEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::Solid, "SolidBegin")) return;
  target.solid_end(req_loc);
}

void Parser::Impl::handle_ObjectBegin() {
  std::string handle;
  if (!arg_handle(&handle, "object handle") || !expect_no_args()) return;
  if (!push_block(BlockKind::Object, true, false)) return;
  object_handles.insert(handle);
  target.object_begin(req_loc, handle);
}

void Parser::Impl::handle_ObjectEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::Object, "ObjectBegin")) return;
  target.object_end(req_loc);
}

void Parser::Impl::handle_ObjectInstance() {
  std::string handle;
  if (!arg_handle(&handle, "object handle") || !expect_no_args()) return;
  if (!object_handles.count(handle)) {
    error_req("unknown object handle " + handle.substr(0, 80), ErrorCode::BadHandle);
    return;
  }
  target.object_instance(req_loc, handle);
}

void Parser::Impl::handle_MotionBegin() {
  std::vector<float>& times = floats[0];
  if (!arg_float_array(&times, "times") || !expect_no_args()) return;
  if (times.empty()) {
    error_req("needs at least one time", ErrorCode::BadMotion);
    return;
  }
  for (size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) {
      error_req("times must increase", ErrorCode::BadMotion);
      return;
    }
  if (!push_block(BlockKind::Motion, false, false)) return;
  motion.active = true;
  motion.times = times;
  motion.count = 0;
  motion.request = RequestId::Count;
  motion.loc = req_loc;
  motion.unexpanded_archive = false;
  target.motion_begin(req_loc, motion.times);
}

void Parser::Impl::handle_MotionEnd() {
  if (!expect_no_args()) return;
  if (motion.active && !motion.unexpanded_archive && motion.count != motion.times.size())
    error_req("the motion block has " + std::to_string(motion.count) + " request(s) for its " +
                  std::to_string(motion.times.size()) + " times",
              ErrorCode::BadMotion);
  if (!pop_block(BlockKind::Motion, "MotionBegin")) return;
  motion.active = false;
  target.motion_end(req_loc);
}

void Parser::Impl::handle_ResourceBegin() {
  if (!expect_no_args()) return;
  if (!push_block(BlockKind::Resource, true, false)) return;
  target.resource_begin(req_loc);
}

void Parser::Impl::handle_ResourceEnd() {
  if (!expect_no_args() || !pop_block(BlockKind::Resource, "ResourceBegin")) return;
  target.resource_end(req_loc);
}

// ---- camera and display options ----

void Parser::Impl::handle_Format() {
  int x, y;
  float aspect;
  if (!arg_int(&x, "xresolution") || !arg_int(&y, "yresolution") ||
      !arg_float(&aspect, "pixelaspectratio") || !expect_no_args())
    return;
  target.format(req_loc, x, y, aspect);
}

void Parser::Impl::handle_FrameAspectRatio() {
  float a;
  if (!arg_float(&a, "frameaspectratio") || !expect_no_args()) return;
  if (!(a > 0)) {
    error_req("frame aspect ratio must be positive", ErrorCode::Range);
    return;
  }
  target.frame_aspect_ratio(req_loc, a);
}

void Parser::Impl::handle_ScreenWindow() {
  float v[4];
  if (!arg_floats(v, 4, "screen window") || !expect_no_args()) return;
  target.screen_window(req_loc, v[0], v[1], v[2], v[3]);
}

void Parser::Impl::handle_CropWindow() {
  float v[4];
  if (!arg_floats(v, 4, "crop window") || !expect_no_args()) return;
  for (float f : v)
    if (f < 0 || f > 1) {
      error_req("crop window values must lie in [0,1]", ErrorCode::Range);
      return;
    }
  if (v[0] > v[1] || v[2] > v[3]) {
    error_req("crop window minimum exceeds its maximum", ErrorCode::Range);
    return;
  }
  target.crop_window(req_loc, v[0], v[1], v[2], v[3]);
}

void Parser::Impl::handle_Projection() {
  std::string name;
  if (!arg_string(&name, "projection name") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  target.projection(req_loc, name, params);
}

void Parser::Impl::handle_Clipping() {
  float v[2];
  if (!arg_floats(v, 2, "clipping planes") || !expect_no_args()) return;
  if (!(v[0] > 0) || !(v[1] > v[0])) {
    error_req("needs 0 < near < far", ErrorCode::Range);
    return;
  }
  target.clipping(req_loc, v[0], v[1]);
}

void Parser::Impl::handle_ClippingPlane() {
  float v[6];
  if (!arg_floats(v, 6, "plane") || !expect_no_args()) return;
  target.clipping_plane(req_loc, v[0], v[1], v[2], v[3], v[4], v[5]);
}

void Parser::Impl::handle_DepthOfField() {
  if (at_request_end()) {
    target.depth_of_field(req_loc, 1e38f, 0, 0);
    return;
  }
  float v[3];
  if (!arg_floats(v, 3, "fstop focallength focaldistance") || !expect_no_args()) return;
  target.depth_of_field(req_loc, v[0], v[1], v[2]);
}

void Parser::Impl::handle_Shutter() {
  float v[2];
  if (!arg_floats(v, 2, "shutter times") || !expect_no_args()) return;
  if (v[1] < v[0]) {
    error_req("shutter close is before open", ErrorCode::Range);
    return;
  }
  target.shutter(req_loc, v[0], v[1]);
}

void Parser::Impl::handle_PixelVariance() {
  float v;
  if (!arg_float(&v, "variation") || !expect_no_args()) return;
  target.pixel_variance(req_loc, v);
}

void Parser::Impl::handle_PixelSamples() {
  float v[2];
  if (!arg_floats(v, 2, "samples") || !expect_no_args()) return;
  target.pixel_samples(req_loc, v[0], v[1]);
}

void Parser::Impl::handle_PixelFilter() {
  std::string filter;
  float w[2];
  if (!arg_string(&filter, "filter") || !arg_floats(w, 2, "filter width") || !expect_no_args())
    return;
  target.pixel_filter(req_loc, filter, w[0], w[1]);
}

void Parser::Impl::handle_Exposure() {
  float v[2];
  if (!arg_floats(v, 2, "gain gamma") || !expect_no_args()) return;
  target.exposure(req_loc, v[0], v[1]);
}

void Parser::Impl::handle_Imager() {
  shader_request(&RiTarget::imager);
}

void Parser::Impl::handle_Quantize() {
  std::string type;
  int one, mn, mx;
  float dither;
  if (!arg_string(&type, "type") || !arg_int(&one, "one") || !arg_int(&mn, "min") ||
      !arg_int(&mx, "max") || !arg_float(&dither, "ditheramplitude") || !expect_no_args())
    return;
  target.quantize(req_loc, type, one, mn, mx, dither);
}

void Parser::Impl::handle_Display() {
  std::string name, type, mode_str;
  if (!arg_string(&name, "display name") || !arg_string(&type, "display type") ||
      !arg_string(&mode_str, "display mode") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  target.display(req_loc, name, type, mode_str, params);
}

void Parser::Impl::handle_DisplayChannel() {
  std::string channel;
  if (!arg_string(&channel, "channel") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  if (channel.find_first_of(" \t") != std::string::npos) {
    Declaration d;
    std::string name, err;
    if (!parse_declaration(channel, &d, &name, &err)) {
      error_req("bad channel declaration \"" + channel.substr(0, 80) + "\": " + err,
                ErrorCode::BadToken);
      return;
    }
  }
  target.display_channel(req_loc, channel, params);
}

void Parser::Impl::handle_Hider() {
  std::string type;
  if (!arg_string(&type, "hider type") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  target.hider(req_loc, type, params);
}

void Parser::Impl::handle_ColorSamples() {
  std::vector<float>& a = floats[0];
  std::vector<float>& b = floats[1];
  if (!arg_float_array(&a, "nRGB") || !arg_float_array(&b, "RGBn") || !expect_no_args()) return;
  if (a.empty() || a.size() % 3 != 0 || b.size() != a.size() || a.size() / 3 > 64) {
    error_req("nRGB and RGBn must both hold 3n values (n from 1 to 64)", ErrorCode::Consistency);
    return;
  }
  opt.ncomps = int(a.size() / 3);
  target.color_samples(req_loc, a, b);
}

void Parser::Impl::handle_RelativeDetail() {
  float v;
  if (!arg_float(&v, "relativedetail") || !expect_no_args()) return;
  target.relative_detail(req_loc, v);
}

void Parser::Impl::handle_Option() {
  std::string name;
  if (!arg_string(&name, "option name") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  // Paths written on Windows ("..\\shaders") work as written.
  if (name == "searchpath" || name == "defaultsearchpath")
    for (size_t i = 0; i < params.size(); ++i)
      for (std::string& v : params[i].strings) std::replace(v.begin(), v.end(), '\\', '/');
  record_options(name);
  target.option(req_loc, name, params);
}

void Parser::Impl::record_options(std::string_view name) {
  for (const Param& p : params) {
    Value v;
    if (!p.strings.empty()) v = Value{true, 0, p.strings[0]};
    else if (!p.ints.empty()) v.num = p.ints[0];
    else if (!p.floats.empty()) v.num = p.floats[0];
    else continue;
    opt.options[std::string(name) + ":" + p.name] = v;
    if (name == "searchpath" && p.name == "archive" && !p.strings.empty()) {
      opt.archive_path = expand_search_path(
          p.strings[0], opt.archive_path_set ? opt.archive_path : opts.archive_search_path,
          opts.archive_search_path);
      opt.archive_path_set = true;
    }
  }
}

void Parser::Impl::record_attributes(std::string_view name) {
  for (const Param& p : params) {
    Value v;
    if (!p.strings.empty()) v = Value{true, 0, p.strings[0]};
    else if (!p.ints.empty()) v.num = p.ints[0];
    else if (!p.floats.empty()) v.num = p.floats[0];
    else continue;
    attr.attributes[std::string(name) + ":" + p.name] = v;
  }
}

// ---- shading attributes ----

void Parser::Impl::shader_request(void (RiTarget::*fn)(const SourceLoc&, std::string_view,
                                                       const ParamList&)) {
  std::string name;
  if (!arg_string(&name, "shader name") || !read_params(ParamContext::Shader) ||
      !validate_uniform_params(true))
    return;
  (target.*fn)(req_loc, name, params);
}

void Parser::Impl::handle_Color() {
  std::vector<float>& c = floats[0];
  Token& t = lex->peek();
  if (t.kind == TokKind::ArrayBegin || t.kind == TokKind::FloatArray) {
    if (!arg_float_array(&c, "color")) return;
  } else {
    c.assign(size_t(opt.ncomps), 0.f);
    for (int i = 0; i < opt.ncomps; ++i)
      if (!arg_float(&c[size_t(i)], "color")) return;
  }
  if (!expect_no_args()) return;
  if (c.size() != size_t(opt.ncomps)) {
    error_req("badcolor: expected " + std::to_string(opt.ncomps) + " components, found " +
                  std::to_string(c.size()),
              ErrorCode::Consistency);
    return;
  }
  target.color(req_loc, c);
}

void Parser::Impl::handle_Opacity() {
  std::vector<float>& c = floats[0];
  Token& t = lex->peek();
  if (t.kind == TokKind::ArrayBegin || t.kind == TokKind::FloatArray) {
    if (!arg_float_array(&c, "opacity")) return;
  } else {
    c.assign(size_t(opt.ncomps), 0.f);
    for (int i = 0; i < opt.ncomps; ++i)
      if (!arg_float(&c[size_t(i)], "opacity")) return;
  }
  if (!expect_no_args()) return;
  if (c.size() != size_t(opt.ncomps)) {
    error_req("badcolor: expected " + std::to_string(opt.ncomps) + " components, found " +
                  std::to_string(c.size()),
              ErrorCode::Consistency);
    return;
  }
  target.opacity(req_loc, c);
}

void Parser::Impl::handle_TextureCoordinates() {
  std::array<float, 8> st;
  if (!arg_floats(st.data(), 8, "texture coordinates") || !expect_no_args()) return;
  target.texture_coordinates(req_loc, st);
}

void Parser::Impl::handle_LightSource() {
  std::string name, handle;
  if (!arg_string(&name, "shader name") || !arg_handle(&handle, "light handle") ||
      !read_params(ParamContext::Shader) || !validate_uniform_params(true))
    return;
  light_handles.insert(handle);
  target.light_source(req_loc, name, handle, params);
}

void Parser::Impl::handle_AreaLightSource() {
  std::string name, handle;
  if (!arg_string(&name, "shader name") || !arg_handle(&handle, "light handle") ||
      !read_params(ParamContext::Shader) || !validate_uniform_params(true))
    return;
  light_handles.insert(handle);
  target.area_light_source(req_loc, name, handle, params);
}

void Parser::Impl::handle_Illuminate() {
  std::string handle;
  int on;
  if (!arg_handle(&handle, "light handle") || !arg_int(&on, "onoff") || !expect_no_args()) return;
  if (!light_handles.count(handle)) {
    error_req("unknown light handle " + handle.substr(0, 80), ErrorCode::BadHandle);
    return;
  }
  target.illuminate(req_loc, handle, on != 0);
}

void Parser::Impl::handle_Surface() { shader_request(&RiTarget::surface); }
void Parser::Impl::handle_Displacement() { shader_request(&RiTarget::displacement); }
void Parser::Impl::handle_Atmosphere() { shader_request(&RiTarget::atmosphere); }
void Parser::Impl::handle_Interior() { shader_request(&RiTarget::interior); }
void Parser::Impl::handle_Exterior() { shader_request(&RiTarget::exterior); }

void Parser::Impl::handle_ShaderLayer() {
  std::string type, name, layer;
  if (!arg_string(&type, "shader type") || !arg_string(&name, "shader name") ||
      !arg_string(&layer, "layer name") || !read_params(ParamContext::Shader) ||
      !validate_uniform_params(true))
    return;
  target.shader_layer(req_loc, type, name, layer, params);
}

void Parser::Impl::handle_ConnectShaderLayers() {
  std::string type, l1, v1, l2, v2;
  if (!arg_string(&type, "shader type") || !arg_string(&l1, "layer1") ||
      !arg_string(&v1, "variable1") || !arg_string(&l2, "layer2") ||
      !arg_string(&v2, "variable2") || !expect_no_args())
    return;
  target.connect_shader_layers(req_loc, type, l1, v1, l2, v2);
}

void Parser::Impl::handle_ShadingRate() {
  float v;
  if (!arg_float(&v, "size") || !expect_no_args()) return;
  if (!(v > 0)) {
    error_req("shading rate must be positive", ErrorCode::Range);
    return;
  }
  target.shading_rate(req_loc, v);
}

void Parser::Impl::handle_ShadingInterpolation() {
  std::string type;
  if (!arg_string(&type, "type") || !expect_no_args()) return;
  if (!one_of(type, {"constant", "smooth"})) {
    error_req("unknown type \"" + type.substr(0, 80) + "\" (constant or smooth)",
              ErrorCode::BadToken);
    return;
  }
  target.shading_interpolation(req_loc, type);
}

void Parser::Impl::handle_Matte() {
  int on;
  if (!arg_int(&on, "onoff") || !expect_no_args()) return;
  target.matte(req_loc, on != 0);
}

// ---- geometry attributes ----

void Parser::Impl::handle_Bound() {
  Bound b;
  if (!arg_floats(b.data(), 6, "bound") || !expect_no_args()) return;
  target.bound(req_loc, b);
}

void Parser::Impl::handle_Detail() {
  Bound b;
  if (!arg_floats(b.data(), 6, "bound") || !expect_no_args()) return;
  target.detail(req_loc, b);
}

void Parser::Impl::handle_DetailRange() {
  float v[4];
  if (!arg_floats(v, 4, "detail range") || !expect_no_args()) return;
  if (!(v[0] <= v[1] && v[1] <= v[2] && v[2] <= v[3])) {
    error_req("values must not decrease", ErrorCode::Range);
    return;
  }
  target.detail_range(req_loc, v[0], v[1], v[2], v[3]);
}

void Parser::Impl::handle_GeometricApproximation() {
  std::string type;
  float value;
  if (!arg_string(&type, "type") || !arg_float(&value, "value") || !expect_no_args()) return;
  target.geometric_approximation(req_loc, type, value);
}

void Parser::Impl::handle_Orientation() {
  std::string o;
  if (!arg_string(&o, "orientation") || !expect_no_args()) return;
  if (!one_of(o, {"outside", "inside", "lh", "rh"})) {
    error_req("unknown orientation \"" + o.substr(0, 80) + "\" (outside, inside, lh or rh)",
              ErrorCode::BadToken);
    return;
  }
  target.orientation(req_loc, o);
}

void Parser::Impl::handle_ReverseOrientation() {
  if (!expect_no_args()) return;
  target.reverse_orientation(req_loc);
}

void Parser::Impl::handle_Sides() {
  int n;
  if (!arg_int(&n, "sides") || !expect_no_args()) return;
  if (n != 1 && n != 2) {
    error_req("sides must be 1 or 2", ErrorCode::Range);
    return;
  }
  target.sides(req_loc, n);
}

void Parser::Impl::handle_Attribute() {
  std::string name;
  if (!arg_string(&name, "attribute name") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  record_attributes(name);
  target.attribute(req_loc, name, params);
}

void Parser::Impl::handle_Basis() {
  Basis b[2];
  int step[2];
  for (int i = 0; i < 2; ++i) {
    const char* what = i == 0 ? "ubasis" : "vbasis";
    Token& t = lex->peek();
    if (t.kind == TokKind::String) {
      std::string name = lex->next().str;
      if (!standard_basis(name, &b[i])) {
        error_req("badbasis: unknown basis \"" + name.substr(0, 80) +
                      "\" (bezier, b-spline, catmull-rom, hermite or power)",
                  ErrorCode::BadToken);
        return;
      }
    } else {
      if (!arg_floats(b[i].m.data(), 16, what)) return;
    }
    if (!arg_int(&step[i], i == 0 ? "ustep" : "vstep")) return;
    if (step[i] < 1 || step[i] > 4) {
      error_req(std::string(i == 0 ? "ustep" : "vstep") + " must be 1 to 4", ErrorCode::Range);
      return;
    }
  }
  if (!expect_no_args()) return;
  attr.ustep = step[0];
  attr.vstep = step[1];
  target.basis(req_loc, b[0], step[0], b[1], step[1]);
}

void Parser::Impl::handle_TrimCurve() {
  std::vector<int>& ncurves = ints[0];
  std::vector<int>& order = ints[1];
  std::vector<int>& n = ints[2];
  std::vector<float>& knot = floats[0];
  std::vector<float>& mn = floats[1];
  std::vector<float>& mx = floats[2];
  std::vector<float>& u = floats[3];
  std::vector<float>& v = floats[4];
  std::vector<float>& w = floats[5];
  if (!arg_int_array(&ncurves, "ncurves") || !arg_int_array(&order, "order") ||
      !arg_float_array(&knot, "knot") || !arg_float_array(&mn, "min") ||
      !arg_float_array(&mx, "max") || !arg_int_array(&n, "n") || !arg_float_array(&u, "u") ||
      !arg_float_array(&v, "v") || !arg_float_array(&w, "w") || !expect_no_args())
    return;
  size_t total = 0;
  for (int c : ncurves) {
    if (c < 1) {
      error_req("every loop needs at least one curve", ErrorCode::Range);
      return;
    }
    total += size_t(c);
  }
  if (order.size() != total || mn.size() != total || mx.size() != total || n.size() != total) {
    error_req("order, min, max and n must hold one value per curve (" + std::to_string(total) +
                  ")",
              ErrorCode::Consistency);
    return;
  }
  size_t nknots = 0, ncvs = 0;
  for (size_t i = 0; i < total; ++i) {
    if (order[i] < 1 || n[i] < order[i]) {
      error_req("curve " + std::to_string(i) + " needs order >= 1 and n >= order",
                ErrorCode::Range);
      return;
    }
    nknots += size_t(n[i]) + size_t(order[i]);
    ncvs += size_t(n[i]);
  }
  if (knot.size() != nknots || u.size() != ncvs || v.size() != ncvs || w.size() != ncvs) {
    error_req("expected " + std::to_string(nknots) + " knots and " + std::to_string(ncvs) +
                  " values in each of u, v, w",
              ErrorCode::Consistency);
    return;
  }
  target.trim_curve(req_loc, ncurves, order, knot, mn, mx, n, u, v, w);
}

void Parser::Impl::handle_Resource() {
  std::string handle, type;
  if (!arg_string(&handle, "resource handle") || !arg_string(&type, "resource type") ||
      !read_params(ParamContext::Option) || !validate_uniform_params())
    return;
  target.resource(req_loc, handle, type, params);
}

// ---- requests outside RISpec 3.2 (PRMan, BMRT, later versions) ----

// `nargs` string arguments, then a parameter list when `params` is set.
void Parser::Impl::extension_request(int nargs, bool with_params) {
  std::vector<std::string>& args = strings[0];
  args.resize(size_t(nargs));
  for (int i = 0; i < nargs; ++i)
    if (!arg_string(&args[size_t(i)], i == 0 ? "name" : "handle")) return;
  if (with_params) {
    if (!read_params(ParamContext::Shader) || !validate_uniform_params(true)) return;
  } else {
    if (!expect_no_args()) return;
    params.clear();
  }
  target.extension_request(req_loc, request_info(req).name, args, params);
}

void Parser::Impl::handle_GeometricRepresentation() { extension_request(1, false); }
void Parser::Impl::handle_Camera() { extension_request(1, true); }
void Parser::Impl::handle_PixelSampleImager() { extension_request(1, true); }
void Parser::Impl::handle_Shader() { extension_request(2, true); }
void Parser::Impl::handle_System() { extension_request(1, false); }
void Parser::Impl::handle_ScopedCoordinateSystem() { extension_request(1, false); }
void Parser::Impl::handle_Bxdf() { extension_request(2, true); }
void Parser::Impl::handle_Pattern() { extension_request(2, true); }
void Parser::Impl::handle_Light() { extension_request(2, true); }
void Parser::Impl::handle_Integrator() { extension_request(2, true); }
void Parser::Impl::handle_DisplayFilter() { extension_request(2, true); }
void Parser::Impl::handle_SampleFilter() { extension_request(2, true); }

// ---- transformations ----

void Parser::Impl::handle_Identity() {
  if (!expect_no_args()) return;
  target.identity(req_loc);
}

void Parser::Impl::handle_Transform() {
  Matrix m;
  if (!arg_floats(m.data(), 16, "matrix") || !expect_no_args()) return;
  target.transform(req_loc, m);
}

void Parser::Impl::handle_ConcatTransform() {
  Matrix m;
  if (!arg_floats(m.data(), 16, "matrix") || !expect_no_args()) return;
  target.concat_transform(req_loc, m);
}

void Parser::Impl::handle_Perspective() {
  float fov;
  if (!arg_float(&fov, "fov") || !expect_no_args()) return;
  target.perspective(req_loc, fov);
}

void Parser::Impl::handle_Translate() {
  float v[3];
  if (!arg_floats(v, 3, "translation") || !expect_no_args()) return;
  target.translate(req_loc, v[0], v[1], v[2]);
}

void Parser::Impl::handle_Rotate() {
  float v[4];
  if (!arg_floats(v, 4, "angle and axis") || !expect_no_args()) return;
  target.rotate(req_loc, v[0], v[1], v[2], v[3]);
}

void Parser::Impl::handle_Scale() {
  float v[3];
  if (!arg_floats(v, 3, "scale") || !expect_no_args()) return;
  target.scale(req_loc, v[0], v[1], v[2]);
}

void Parser::Impl::handle_Skew() {
  float v[7];
  if (!arg_floats(v, 7, "skew") || !expect_no_args()) return;
  target.skew(req_loc, v[0], v[1], v[2], v[3], v[4], v[5], v[6]);
}

void Parser::Impl::handle_CoordinateSystem() {
  std::string name;
  if (!arg_string(&name, "space name") || !expect_no_args()) return;
  target.coordinate_system(req_loc, name);
}

void Parser::Impl::handle_CoordSysTransform() {
  std::string name;
  if (!arg_string(&name, "space name") || !expect_no_args()) return;
  target.coord_sys_transform(req_loc, name);
}

// ---- texture utilities ----

void Parser::Impl::handle_MakeTexture() {
  std::string pic, tex, sw, tw, filter;
  float w[2];
  if (!arg_string(&pic, "picture name") || !arg_string(&tex, "texture name") ||
      !arg_string(&sw, "swrap") || !arg_string(&tw, "twrap") || !arg_string(&filter, "filter") ||
      !arg_floats(w, 2, "filter width") || !read_params(ParamContext::Option) ||
      !validate_uniform_params())
    return;
  target.make_texture(req_loc, pic, tex, sw, tw, filter, w[0], w[1], params);
}

void Parser::Impl::handle_MakeLatLongEnvironment() {
  std::string pic, tex, filter;
  float w[2];
  if (!arg_string(&pic, "picture name") || !arg_string(&tex, "texture name") ||
      !arg_string(&filter, "filter") || !arg_floats(w, 2, "filter width") ||
      !read_params(ParamContext::Option) || !validate_uniform_params())
    return;
  target.make_lat_long_environment(req_loc, pic, tex, filter, w[0], w[1], params);
}

void Parser::Impl::handle_MakeCubeFaceEnvironment() {
  std::vector<std::string>& faces = strings[0];
  faces.assign(6, {});
  static const char* names[] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (int i = 0; i < 6; ++i)
    if (!arg_string(&faces[size_t(i)], names[i])) return;
  std::string tex, filter;
  float fov, w[2];
  if (!arg_string(&tex, "texture name") || !arg_float(&fov, "fov") ||
      !arg_string(&filter, "filter") || !arg_floats(w, 2, "filter width") ||
      !read_params(ParamContext::Option) || !validate_uniform_params())
    return;
  target.make_cube_face_environment(req_loc, faces, tex, fov, filter, w[0], w[1], params);
}

void Parser::Impl::handle_MakeShadow() {
  std::string pic, tex;
  if (!arg_string(&pic, "picture name") || !arg_string(&tex, "texture name") ||
      !read_params(ParamContext::Option) || !validate_uniform_params())
    return;
  target.make_shadow(req_loc, pic, tex, params);
}

void Parser::Impl::handle_MakeOcclusion() {
  std::vector<std::string>& pics = strings[0];
  std::string tex;
  if (!arg_string_array(&pics, "picture names") || !arg_string(&tex, "texture name") ||
      !read_params(ParamContext::Option) || !validate_uniform_params())
    return;
  target.make_occlusion(req_loc, pics, tex, params);
}

// ---- conditional RIB ----

namespace {
struct Lookup {
  const Parser::Impl& p;
  const Value* operator()(std::string_view name) const {
    static thread_local Value frame;
    if (name == "Frame") {
      frame = Value{false, double(p.frame_number), ""};
      return &frame;
    }
    std::string key = name.find(':') == std::string_view::npos ? "user:" + std::string(name)
                                                               : std::string(name);
    auto a = p.attr.attributes.find(key);
    if (a != p.attr.attributes.end()) return &a->second;
    auto o = p.opt.options.find(key);
    if (o != p.opt.options.end()) return &o->second;
    return nullptr;
  }
};
}  // namespace

void Parser::Impl::handle_IfBegin() {
  std::string expr;
  bool parent = conditionals.empty() || conditionals.back().active;
  if (!arg_string(&expr, "condition")) return;
  if (!expect_no_args()) return;
  if (conditionals.size() > 1000) {
    error_req("conditionals nested too deeply", ErrorCode::Limit);
    return;
  }
  ConditionalFrame f;
  f.parent_active = parent;
  f.loc = req_loc;
  if (parent) {
    bool value = false;
    std::string err;
    if (!evaluate_condition(expr, Lookup{*this}, &value, &err)) {
      error_req(err, ErrorCode::Syntax);
      value = false;
    }
    f.active = value;
    f.taken = value;
  } else {
    f.taken = true;  // no branch of an inactive conditional runs
  }
  conditionals.push_back(f);
}

void Parser::Impl::handle_ElseIf() {
  std::string expr;
  if (!arg_string(&expr, "condition") || !expect_no_args()) return;
  if (conditionals.empty()) {
    error_plain(req_name() + " without IfBegin", ErrorCode::Nesting);
    return;
  }
  ConditionalFrame& f = conditionals.back();
  if (f.seen_else) {
    error_req("after Else", ErrorCode::Nesting);
    return;
  }
  if (f.taken || !f.parent_active) {
    f.active = false;
    return;
  }
  bool value = false;
  std::string err;
  if (!evaluate_condition(expr, Lookup{*this}, &value, &err)) {
    error_req(err, ErrorCode::Syntax);
    value = false;
  }
  f.active = value;
  f.taken = value;
}

void Parser::Impl::handle_Else() {
  if (!expect_no_args()) return;
  if (conditionals.empty()) {
    error_plain(req_name() + " without IfBegin", ErrorCode::Nesting);
    return;
  }
  ConditionalFrame& f = conditionals.back();
  if (f.seen_else) {
    error_req("given twice", ErrorCode::Nesting);
    return;
  }
  f.seen_else = true;
  f.active = !f.taken && f.parent_active;
  f.taken = true;
}

void Parser::Impl::handle_IfEnd() {
  if (!expect_no_args()) return;
  if (conditionals.empty()) {
    error_plain(req_name() + " without IfBegin", ErrorCode::Nesting);
    return;
  }
  conditionals.pop_back();
}

}  // namespace ribparse
