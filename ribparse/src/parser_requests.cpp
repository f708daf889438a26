// The non-geometric requests: the check hooks of those whose arguments the generated handlers
// read (parser_generated.cpp, Form Check in requests.def), and the hand-written handlers of
// the irregular ones (Declare, archives, DepthOfField, Color/Opacity, Basis, MakeCubeFace-
// Environment, the extension requests, conditional RIB). Nothing reaches the target unless the
// whole request is valid.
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

bool Parser::Impl::check_version(const SourceLoc&, float& v) {
  if (v >= 4.0f) warn_req("RIB protocol version " + std::to_string(v) + " is newer than 3.x");
  return true;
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
  target.declare(req_loc, name, decl, d);
}

bool Parser::Impl::check_ErrorHandler(const SourceLoc&, std::string& name) {
  if (name == "ignore") mode = ErrorMode::Ignore;
  else if (name == "print") mode = ErrorMode::Print;
  else if (name == "abort") mode = ErrorMode::Abort;
  else {
    error_req("unknown handler \"" + name.substr(0, 80) + "\" (ignore, print or abort)",
              ErrorCode::BadToken);
    return false;
  }
  return true;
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

bool Parser::Impl::check_ArchiveEnd(const SourceLoc&) {
  return pop_block(BlockKind::Archive, "ArchiveBegin");
}

// ---- blocks ----

bool Parser::Impl::check_FrameBegin(const SourceLoc&, int& n) {
  if (!push_block(BlockKind::Frame, true, true)) return false;
  frame_number = n;
  return true;
}

bool Parser::Impl::check_FrameEnd(const SourceLoc&) {
  return pop_block(BlockKind::Frame, "FrameBegin");
}

bool Parser::Impl::check_WorldBegin(const SourceLoc&) {
  return push_block(BlockKind::World, true, false);
}

bool Parser::Impl::check_WorldEnd(const SourceLoc&) {
  return pop_block(BlockKind::World, "WorldBegin");
}

bool Parser::Impl::check_AttributeBegin(const SourceLoc&) {
  return push_block(BlockKind::Attribute, true, false);
}

bool Parser::Impl::check_AttributeEnd(const SourceLoc&) {
  return pop_block(BlockKind::Attribute, "AttributeBegin");
}

bool Parser::Impl::check_TransformBegin(const SourceLoc&) {
  return push_block(BlockKind::Transform, false, false);
}

bool Parser::Impl::check_TransformEnd(const SourceLoc&) {
  return pop_block(BlockKind::Transform, "TransformBegin");
}

bool Parser::Impl::check_SolidBegin(const SourceLoc&, std::string& op) {
  if (!one_of(op, {"primitive", "intersection", "union", "difference"})) {
    error_req("unknown operation \"" + op.substr(0, 80) +
                  "\" (primitive, intersection, union or difference)",
              ErrorCode::BadToken);
    return false;
  }
  return push_block(BlockKind::Solid, true, false);
}

bool Parser::Impl::check_SolidEnd(const SourceLoc&) {
  return pop_block(BlockKind::Solid, "SolidBegin");
}

bool Parser::Impl::check_ObjectBegin(const SourceLoc&, std::string& handle) {
  if (!push_block(BlockKind::Object, true, false)) return false;
  object_handles.insert(handle);
  return true;
}

bool Parser::Impl::check_ObjectEnd(const SourceLoc&) {
  return pop_block(BlockKind::Object, "ObjectBegin");
}

bool Parser::Impl::check_ObjectInstance(const SourceLoc&, std::string& handle) {
  if (!object_handles.count(handle)) {
    error_req("unknown object handle " + handle.substr(0, 80), ErrorCode::BadHandle);
    return false;
  }
  return true;
}

bool Parser::Impl::check_MotionBegin(const SourceLoc&, std::vector<float>& times) {
  if (times.empty()) {
    error_req("needs at least one time", ErrorCode::BadMotion);
    return false;
  }
  for (size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) {
      error_req("times must increase", ErrorCode::BadMotion);
      return false;
    }
  if (!push_block(BlockKind::Motion, false, false)) return false;
  motion.active = true;
  motion.times = times;
  motion.count = 0;
  motion.request = RequestId::Count;
  motion.loc = req_loc;
  motion.unexpanded_archive = false;
  return true;
}

bool Parser::Impl::check_MotionEnd(const SourceLoc&) {
  if (motion.active && !motion.unexpanded_archive && motion.count != motion.times.size())
    error_req("the motion block has " + std::to_string(motion.count) + " request(s) for its " +
                  std::to_string(motion.times.size()) + " times",
              ErrorCode::BadMotion);
  if (!pop_block(BlockKind::Motion, "MotionBegin")) return false;
  motion.active = false;
  return true;
}

bool Parser::Impl::check_ResourceBegin(const SourceLoc&) {
  return push_block(BlockKind::Resource, true, false);
}

bool Parser::Impl::check_ResourceEnd(const SourceLoc&) {
  return pop_block(BlockKind::Resource, "ResourceBegin");
}

// ---- camera and display options ----

bool Parser::Impl::check_FrameAspectRatio(const SourceLoc&, float& a) {
  if (!(a > 0)) {
    error_req("frame aspect ratio must be positive", ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_CropWindow(const SourceLoc&, float& xmin, float& xmax, float& ymin,
                                    float& ymax) {
  for (float f : {xmin, xmax, ymin, ymax})
    if (f < 0 || f > 1) {
      error_req("crop window values must lie in [0,1]", ErrorCode::Range);
      return false;
    }
  if (xmin > xmax || ymin > ymax) {
    error_req("crop window minimum exceeds its maximum", ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_Clipping(const SourceLoc&, float& hither, float& yon) {
  if (!(hither > 0) || !(yon > hither)) {
    error_req("needs 0 < near < far", ErrorCode::Range);
    return false;
  }
  return true;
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

bool Parser::Impl::check_Shutter(const SourceLoc&, float& open, float& close) {
  if (close < open) {
    error_req("shutter close is before open", ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_DisplayChannel(const SourceLoc&, std::string& channel, ParamList&) {
  if (channel.find_first_of(" \t") != std::string::npos) {
    Declaration d;
    std::string name, err;
    if (!parse_declaration(channel, &d, &name, &err)) {
      error_req("bad channel declaration \"" + channel.substr(0, 80) + "\": " + err,
                ErrorCode::BadToken);
      return false;
    }
  }
  return true;
}

bool Parser::Impl::check_ColorSamples(const SourceLoc&, std::vector<float>& a,
                                      std::vector<float>& b) {
  if (a.empty() || a.size() % 3 != 0 || b.size() != a.size() || a.size() / 3 > 64) {
    error_req("nRGB and RGBn must both hold 3n values (n from 1 to 64)", ErrorCode::Consistency);
    return false;
  }
  opt.ncomps = int(a.size() / 3);
  return true;
}

bool Parser::Impl::check_Option(const SourceLoc&, std::string& name, ParamList& plist) {
  // Paths written on Windows ("..\\shaders") work as written.
  if (name == "searchpath" || name == "defaultsearchpath")
    for (size_t i = 0; i < plist.size(); ++i)
      for (std::string& v : plist[i].strings) std::replace(v.begin(), v.end(), '\\', '/');
  record_options(name);
  return true;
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

// Color and Opacity: an array, or opt.ncomps floats, of exactly opt.ncomps components.
bool Parser::Impl::arg_color(std::vector<float>& c, const char* what) {
  Token& t = lex->peek();
  if (t.kind == TokKind::ArrayBegin || t.kind == TokKind::FloatArray) {
    if (!arg_float_array(&c, what)) return false;
  } else {
    c.assign(size_t(opt.ncomps), 0.f);
    for (int i = 0; i < opt.ncomps; ++i)
      if (!arg_float(&c[size_t(i)], what)) return false;
  }
  if (!expect_no_args()) return false;
  if (c.size() != size_t(opt.ncomps)) {
    error_req("badcolor: expected " + std::to_string(opt.ncomps) + " components, found " +
                  std::to_string(c.size()),
              ErrorCode::Consistency);
    return false;
  }
  return true;
}

void Parser::Impl::handle_Color() {
  std::vector<float>& c = floats[0];
  if (arg_color(c, "color")) target.color(req_loc, c);
}

void Parser::Impl::handle_Opacity() {
  std::vector<float>& c = floats[0];
  if (arg_color(c, "opacity")) target.opacity(req_loc, c);
}

bool Parser::Impl::check_LightSource(const SourceLoc&, std::string&, std::string& handle,
                                     ParamList&) {
  light_handles.insert(handle);
  return true;
}

bool Parser::Impl::check_AreaLightSource(const SourceLoc&, std::string&, std::string& handle,
                                         ParamList&) {
  light_handles.insert(handle);
  return true;
}

bool Parser::Impl::check_Illuminate(const SourceLoc&, std::string& handle, bool&) {
  if (!light_handles.count(handle)) {
    error_req("unknown light handle " + handle.substr(0, 80), ErrorCode::BadHandle);
    return false;
  }
  return true;
}

bool Parser::Impl::check_ShadingRate(const SourceLoc&, float& v) {
  if (!(v > 0)) {
    error_req("shading rate must be positive", ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_ShadingInterpolation(const SourceLoc&, std::string& type) {
  if (!one_of(type, {"constant", "smooth"})) {
    error_req("unknown type \"" + type.substr(0, 80) + "\" (constant or smooth)",
              ErrorCode::BadToken);
    return false;
  }
  return true;
}

// ---- geometry attributes ----

bool Parser::Impl::check_DetailRange(const SourceLoc&, float& a, float& b, float& c, float& d) {
  if (!(a <= b && b <= c && c <= d)) {
    error_req("values must not decrease", ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_Orientation(const SourceLoc&, std::string& o) {
  if (!one_of(o, {"outside", "inside", "lh", "rh"})) {
    error_req("unknown orientation \"" + o.substr(0, 80) + "\" (outside, inside, lh or rh)",
              ErrorCode::BadToken);
    return false;
  }
  return true;
}

bool Parser::Impl::check_Sides(const SourceLoc&, int& n) {
  if (n != 1 && n != 2) {
    error_req("sides must be 1 or 2", ErrorCode::Range);
    return false;
  }
  return true;
}

bool Parser::Impl::check_Attribute(const SourceLoc&, std::string& name, ParamList&) {
  record_attributes(name);
  return true;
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

bool Parser::Impl::check_TrimCurve(const SourceLoc&, std::vector<int>& ncurves,
                                   std::vector<int>& order, std::vector<float>& knot,
                                   std::vector<float>& mn, std::vector<float>& mx,
                                   std::vector<int>& n, std::vector<float>& u,
                                   std::vector<float>& v, std::vector<float>& w) {
  size_t total = 0;
  for (int c : ncurves) {
    if (c < 1) {
      error_req("every loop needs at least one curve", ErrorCode::Range);
      return false;
    }
    total += size_t(c);
  }
  if (order.size() != total || mn.size() != total || mx.size() != total || n.size() != total) {
    error_req("order, min, max and n must hold one value per curve (" + std::to_string(total) +
                  ")",
              ErrorCode::Consistency);
    return false;
  }
  size_t nknots = 0, ncvs = 0;
  for (size_t i = 0; i < total; ++i) {
    if (order[i] < 1 || n[i] < order[i]) {
      error_req("curve " + std::to_string(i) + " needs order >= 1 and n >= order",
                ErrorCode::Range);
      return false;
    }
    nknots += size_t(n[i]) + size_t(order[i]);
    ncvs += size_t(n[i]);
  }
  if (knot.size() != nknots || u.size() != ncvs || v.size() != ncvs || w.size() != ncvs) {
    error_req("expected " + std::to_string(nknots) + " knots and " + std::to_string(ncvs) +
                  " values in each of u, v, w",
              ErrorCode::Consistency);
    return false;
  }
  return true;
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

// ---- texture utilities ----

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
