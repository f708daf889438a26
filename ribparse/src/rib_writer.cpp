// RibWriter: formats RiTarget calls as RIB. ASCII output is a normal form: one request per
// line, blocks indented, floats in their shortest round-trip spelling, strings re-escaped, so
// that writing what was parsed from this output gives the same bytes again. Binary output uses
// the App. C.2 encoding: requests defined once (0314) and referenced (0246), encoded strings,
// integers, IEEE floats and float arrays.
#include "ribparse/rib_writer.h"

#include <charconv>
#include <cmath>
#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace ribparse {

struct RibWriter::Impl {
  std::ostream& out;
  WriterOptions opt;
  std::string line;
  int depth = 0;
  bool first_item = true;
  std::unordered_map<std::string, int> codes;

  Impl(std::ostream& o, WriterOptions w) : out(o), opt(w) {}

  void byte(unsigned v) { line += char(v & 0xff); }
  void be(uint64_t v, int n) {
    for (int i = n - 1; i >= 0; --i) byte(unsigned(v >> (8 * i)));
  }
  void space() {
    if (!first_item && !opt.binary) line += ' ';
    first_item = false;
  }

  void begin(std::string_view name) {
    line.clear();
    first_item = true;
    if (opt.binary) {
      std::string key(name);
      auto it = codes.find(key);
      if (it == codes.end()) {
        int code = int(codes.size());
        if (code < 256) {
          it = codes.emplace(key, code).first;
          byte(0314);
          byte(unsigned(code));
          encoded_string(name);
        }
      }
      if (it != codes.end()) {
        byte(0246);
        byte(unsigned(it->second));
      } else {  // more than 256 distinct requests: fall back to the ASCII name
        line += name;
        line += ' ';
      }
      first_item = true;
      return;
    }
    line.append(size_t(std::min(depth, 32) * opt.indent), ' ');  // deep nesting: capped
    line += name;
    first_item = false;
  }
  void end() {
    if (!opt.binary) line += '\n';
    out.write(line.data(), std::streamsize(line.size()));
    line.clear();
  }

  void encoded_string(std::string_view s) {
    if (s.size() < 16) {
      byte(0220 + unsigned(s.size()));
    } else {
      int l = s.size() < (1u << 8) ? 0 : s.size() < (1u << 16) ? 1 : s.size() < (1u << 24) ? 2 : 3;
      byte(0240 + unsigned(l));
      be(s.size(), l + 1);
    }
    line += s;
  }

  void number(float f) {
    space();
    if (f == 0) f = 0;  // -0 would read back as the integer 0
    if (opt.binary) {
      uint32_t u;
      std::memcpy(&u, &f, 4);
      byte(0244);
      be(u, 4);
      return;
    }
    char buf[32];
    auto [p, ec] = std::to_chars(buf, buf + sizeof buf, f);
    line.append(buf, p);
  }
  void integer(long long v) {
    space();
    if (opt.binary) {
      int w = (v >= -128 && v < 128) ? 0 : (v >= -32768 && v < 32768) ? 1
              : (v >= -(1 << 23) && v < (1 << 23)) ? 2 : 3;
      byte(0200 + unsigned(w));
      be(uint64_t(v), w + 1);
      return;
    }
    line += std::to_string(v);
  }
  void string(std::string_view s) {
    space();
    if (opt.binary) {
      encoded_string(s);
      return;
    }
    line += '"';
    for (char c : s) {
      unsigned char u = static_cast<unsigned char>(c);
      switch (c) {
        case '"': line += "\\\""; break;
        case '\\': line += "\\\\"; break;
        case '\n': line += "\\n"; break;
        case '\t': line += "\\t"; break;
        case '\r': line += "\\r"; break;
        case '\b': line += "\\b"; break;
        case '\f': line += "\\f"; break;
        default:
          if (u < 0x20 || u >= 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\%03o", u);
            line += buf;
          } else {
            line += c;
          }
      }
    }
    line += '"';
  }
  void open() {
    space();
    line += '[';
    first_item = true;
  }
  void close() {
    line += ']';
    first_item = false;
  }
  void floats(std::span<const float> v) {
    if (opt.binary) {
      space();
      int l = v.size() < (1u << 8) ? 0 : v.size() < (1u << 16) ? 1 : v.size() < (1u << 24) ? 2 : 3;
      byte(0310 + unsigned(l));
      be(v.size(), l + 1);
      for (float f : v) {
        if (f == 0) f = 0;
        uint32_t u;
        std::memcpy(&u, &f, 4);
        be(u, 4);
      }
      return;
    }
    open();
    for (float f : v) number(f);
    close();
  }
  void ints(std::span<const int> v) {
    open();
    for (int i : v) integer(i);
    close();
  }
  void strings(std::span<const std::string> v) {
    open();
    for (const auto& s : v) string(s);
    close();
  }
  // A light or object handle: integers stay integers.
  void handle(std::string_view h) {
    bool digits = !h.empty() && h.size() < 10;
    for (size_t i = 0; i < h.size() && digits; ++i)
      digits = (h[i] >= '0' && h[i] <= '9') || (i == 0 && h[i] == '-' && h.size() > 1);
    if (digits) integer(std::stoll(std::string(h)));
    else string(h);
  }
  void params(const ParamList& pl) {
    for (const Param& p : pl) {
      if (p.inline_declared) {
        std::string decl = std::string(storage_class_name(p.storage)) + " " +
                           std::string(param_type_name(p.type));
        if (p.array_size > 1) decl += "[" + std::to_string(p.array_size) + "]";
        string(decl + " " + p.name);
      } else {
        string(p.name);
      }
      if (p.type == ParamType::String) strings(p.strings);
      else if (p.type == ParamType::Integer || p.type == ParamType::Bool) ints(p.ints);
      else floats(p.floats);
    }
  }

  // Shorthands for the common shapes of request.
  void simple(std::string_view name) {
    begin(name);
    end();
  }
  void named(std::string_view req, std::string_view name, const ParamList& pl) {
    begin(req);
    string(name);
    params(pl);
    end();
  }
  void nums(std::string_view req, std::initializer_list<float> v) {
    begin(req);
    for (float f : v) number(f);
    end();
  }
  void push(std::string_view name) {
    simple(name);
    ++depth;
  }
  void pop(std::string_view name) {
    if (depth > 0) --depth;
    simple(name);
  }
};

RibWriter::RibWriter(std::ostream& out, WriterOptions options)
    : impl_(std::make_unique<Impl>(out, options)) {}
RibWriter::~RibWriter() { flush(); }
void RibWriter::flush() { impl_->out.flush(); }

// ---- structure, declarations, protocol ----
void RibWriter::version(const SourceLoc&, float v) { impl_->nums("version", {v}); }
void RibWriter::structure_comment(const SourceLoc&, std::string_view text) {
  if (!impl_->opt.structure_comments) return;
  std::string s = "##" + std::string(text) + "\n";
  impl_->out.write(s.data(), std::streamsize(s.size()));
}
void RibWriter::declare(const SourceLoc&, std::string_view name, std::string_view decl,
                        const Declaration&) {
  auto& w = *impl_;
  w.begin("Declare");
  w.string(name);
  w.string(decl);
  w.end();
}
void RibWriter::error_handler(const SourceLoc&, std::string_view name) {
  auto& w = *impl_;
  w.begin("ErrorHandler");
  w.string(name);
  w.end();
}

// ---- blocks ----
void RibWriter::frame_begin(const SourceLoc&, int frame) {
  auto& w = *impl_;
  w.begin("FrameBegin");
  w.integer(frame);
  w.end();
  ++w.depth;
}
void RibWriter::frame_end(const SourceLoc&) { impl_->pop("FrameEnd"); }
void RibWriter::world_begin(const SourceLoc&) { impl_->push("WorldBegin"); }
void RibWriter::world_end(const SourceLoc&) { impl_->pop("WorldEnd"); }

// ---- camera and display options ----
void RibWriter::format(const SourceLoc&, int x, int y, float aspect) {
  auto& w = *impl_;
  w.begin("Format");
  w.integer(x);
  w.integer(y);
  w.number(aspect);
  w.end();
}
void RibWriter::frame_aspect_ratio(const SourceLoc&, float a) {
  impl_->nums("FrameAspectRatio", {a});
}
void RibWriter::screen_window(const SourceLoc&, float l, float r, float b, float t) {
  impl_->nums("ScreenWindow", {l, r, b, t});
}
void RibWriter::crop_window(const SourceLoc&, float a, float b, float c, float d) {
  impl_->nums("CropWindow", {a, b, c, d});
}
void RibWriter::projection(const SourceLoc&, std::string_view name, const ParamList& p) {
  impl_->named("Projection", name, p);
}
void RibWriter::clipping(const SourceLoc&, float n, float f) { impl_->nums("Clipping", {n, f}); }
void RibWriter::clipping_plane(const SourceLoc&, float x, float y, float z, float nx, float ny,
                               float nz) {
  impl_->nums("ClippingPlane", {x, y, z, nx, ny, nz});
}
void RibWriter::depth_of_field(const SourceLoc&, float fstop, float fl, float fd) {
  if (fstop >= 1e38f && fl == 0 && fd == 0) impl_->simple("DepthOfField");
  else impl_->nums("DepthOfField", {fstop, fl, fd});
}
void RibWriter::shutter(const SourceLoc&, float a, float b) { impl_->nums("Shutter", {a, b}); }
void RibWriter::pixel_variance(const SourceLoc&, float v) { impl_->nums("PixelVariance", {v}); }
void RibWriter::pixel_samples(const SourceLoc&, float x, float y) {
  impl_->nums("PixelSamples", {x, y});
}
void RibWriter::pixel_filter(const SourceLoc&, std::string_view f, float x, float y) {
  auto& w = *impl_;
  w.begin("PixelFilter");
  w.string(f);
  w.number(x);
  w.number(y);
  w.end();
}
void RibWriter::exposure(const SourceLoc&, float g, float gamma) {
  impl_->nums("Exposure", {g, gamma});
}
void RibWriter::imager(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Imager", n, p);
}
void RibWriter::quantize(const SourceLoc&, std::string_view type, int one, int mn, int mx,
                         float d) {
  auto& w = *impl_;
  w.begin("Quantize");
  w.string(type);
  w.integer(one);
  w.integer(mn);
  w.integer(mx);
  w.number(d);
  w.end();
}
void RibWriter::display(const SourceLoc&, std::string_view name, std::string_view type,
                        std::string_view mode, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Display");
  w.string(name);
  w.string(type);
  w.string(mode);
  w.params(p);
  w.end();
}
void RibWriter::display_channel(const SourceLoc&, std::string_view channel, const ParamList& p) {
  impl_->named("DisplayChannel", channel, p);
}
void RibWriter::hider(const SourceLoc&, std::string_view t, const ParamList& p) {
  impl_->named("Hider", t, p);
}
void RibWriter::color_samples(const SourceLoc&, std::span<const float> a,
                              std::span<const float> b) {
  auto& w = *impl_;
  w.begin("ColorSamples");
  w.floats(a);
  w.floats(b);
  w.end();
}
void RibWriter::relative_detail(const SourceLoc&, float d) { impl_->nums("RelativeDetail", {d}); }
void RibWriter::option(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Option", n, p);
}

// ---- attributes ----
void RibWriter::attribute_begin(const SourceLoc&) { impl_->push("AttributeBegin"); }
void RibWriter::attribute_end(const SourceLoc&) { impl_->pop("AttributeEnd"); }
void RibWriter::color(const SourceLoc&, std::span<const float> c) {
  auto& w = *impl_;
  w.begin("Color");
  w.floats(c);
  w.end();
}
void RibWriter::opacity(const SourceLoc&, std::span<const float> c) {
  auto& w = *impl_;
  w.begin("Opacity");
  w.floats(c);
  w.end();
}
void RibWriter::texture_coordinates(const SourceLoc&, const std::array<float, 8>& st) {
  auto& w = *impl_;
  w.begin("TextureCoordinates");
  w.floats(st);
  w.end();
}
void RibWriter::light_source(const SourceLoc&, std::string_view name, std::string_view handle,
                             const ParamList& p) {
  auto& w = *impl_;
  w.begin("LightSource");
  w.string(name);
  w.handle(handle);
  w.params(p);
  w.end();
}
void RibWriter::area_light_source(const SourceLoc&, std::string_view name,
                                  std::string_view handle, const ParamList& p) {
  auto& w = *impl_;
  w.begin("AreaLightSource");
  w.string(name);
  w.handle(handle);
  w.params(p);
  w.end();
}
void RibWriter::illuminate(const SourceLoc&, std::string_view handle, bool on) {
  auto& w = *impl_;
  w.begin("Illuminate");
  w.handle(handle);
  w.integer(on ? 1 : 0);
  w.end();
}
void RibWriter::surface(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Surface", n, p);
}
void RibWriter::displacement(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Displacement", n, p);
}
void RibWriter::atmosphere(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Atmosphere", n, p);
}
void RibWriter::interior(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Interior", n, p);
}
void RibWriter::exterior(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Exterior", n, p);
}
void RibWriter::shader_layer(const SourceLoc&, std::string_view type, std::string_view name,
                             std::string_view layer, const ParamList& p) {
  auto& w = *impl_;
  w.begin("ShaderLayer");
  w.string(type);
  w.string(name);
  w.string(layer);
  w.params(p);
  w.end();
}
void RibWriter::connect_shader_layers(const SourceLoc&, std::string_view type,
                                      std::string_view l1, std::string_view v1,
                                      std::string_view l2, std::string_view v2) {
  auto& w = *impl_;
  w.begin("ConnectShaderLayers");
  for (auto s : {type, l1, v1, l2, v2}) w.string(s);
  w.end();
}
void RibWriter::shading_rate(const SourceLoc&, float s) { impl_->nums("ShadingRate", {s}); }
void RibWriter::shading_interpolation(const SourceLoc&, std::string_view t) {
  auto& w = *impl_;
  w.begin("ShadingInterpolation");
  w.string(t);
  w.end();
}
void RibWriter::matte(const SourceLoc&, bool on) {
  auto& w = *impl_;
  w.begin("Matte");
  w.integer(on ? 1 : 0);
  w.end();
}
void RibWriter::bound(const SourceLoc&, const Bound& b) {
  auto& w = *impl_;
  w.begin("Bound");
  w.floats(b);
  w.end();
}
void RibWriter::detail(const SourceLoc&, const Bound& b) {
  auto& w = *impl_;
  w.begin("Detail");
  w.floats(b);
  w.end();
}
void RibWriter::detail_range(const SourceLoc&, float a, float b, float c, float d) {
  impl_->nums("DetailRange", {a, b, c, d});
}
void RibWriter::geometric_approximation(const SourceLoc&, std::string_view t, float v) {
  auto& w = *impl_;
  w.begin("GeometricApproximation");
  w.string(t);
  w.number(v);
  w.end();
}
void RibWriter::orientation(const SourceLoc&, std::string_view o) {
  auto& w = *impl_;
  w.begin("Orientation");
  w.string(o);
  w.end();
}
void RibWriter::reverse_orientation(const SourceLoc&) { impl_->simple("ReverseOrientation"); }
void RibWriter::sides(const SourceLoc&, int n) {
  auto& w = *impl_;
  w.begin("Sides");
  w.integer(n);
  w.end();
}
void RibWriter::attribute(const SourceLoc&, std::string_view n, const ParamList& p) {
  impl_->named("Attribute", n, p);
}
void RibWriter::basis(const SourceLoc&, const Basis& u, int ustep, const Basis& v, int vstep) {
  auto& w = *impl_;
  w.begin("Basis");
  if (u.name.empty()) w.floats(u.m);
  else w.string(u.name);
  w.integer(ustep);
  if (v.name.empty()) w.floats(v.m);
  else w.string(v.name);
  w.integer(vstep);
  w.end();
}
void RibWriter::trim_curve(const SourceLoc&, std::span<const int> ncurves,
                           std::span<const int> order, std::span<const float> knot,
                           std::span<const float> mn, std::span<const float> mx,
                           std::span<const int> n, std::span<const float> u,
                           std::span<const float> v, std::span<const float> wt) {
  auto& w = *impl_;
  w.begin("TrimCurve");
  w.ints(ncurves);
  w.ints(order);
  w.floats(knot);
  w.floats(mn);
  w.floats(mx);
  w.ints(n);
  w.floats(u);
  w.floats(v);
  w.floats(wt);
  w.end();
}

// ---- transformations ----
void RibWriter::identity(const SourceLoc&) { impl_->simple("Identity"); }
void RibWriter::transform(const SourceLoc&, const Matrix& m) {
  auto& w = *impl_;
  w.begin("Transform");
  w.floats(m);
  w.end();
}
void RibWriter::concat_transform(const SourceLoc&, const Matrix& m) {
  auto& w = *impl_;
  w.begin("ConcatTransform");
  w.floats(m);
  w.end();
}
void RibWriter::perspective(const SourceLoc&, float fov) { impl_->nums("Perspective", {fov}); }
void RibWriter::translate(const SourceLoc&, float x, float y, float z) {
  impl_->nums("Translate", {x, y, z});
}
void RibWriter::rotate(const SourceLoc&, float a, float x, float y, float z) {
  impl_->nums("Rotate", {a, x, y, z});
}
void RibWriter::scale(const SourceLoc&, float x, float y, float z) {
  impl_->nums("Scale", {x, y, z});
}
void RibWriter::skew(const SourceLoc&, float a, float x1, float y1, float z1, float x2, float y2,
                     float z2) {
  impl_->nums("Skew", {a, x1, y1, z1, x2, y2, z2});
}
void RibWriter::coordinate_system(const SourceLoc&, std::string_view s) {
  auto& w = *impl_;
  w.begin("CoordinateSystem");
  w.string(s);
  w.end();
}
void RibWriter::coord_sys_transform(const SourceLoc&, std::string_view s) {
  auto& w = *impl_;
  w.begin("CoordSysTransform");
  w.string(s);
  w.end();
}
void RibWriter::transform_begin(const SourceLoc&) { impl_->push("TransformBegin"); }
void RibWriter::transform_end(const SourceLoc&) { impl_->pop("TransformEnd"); }

// ---- primitives ----
void RibWriter::polygon(const SourceLoc&, int, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Polygon");
  w.params(p);
  w.end();
}
void RibWriter::general_polygon(const SourceLoc&, std::span<const int> nv, const ParamList& p) {
  auto& w = *impl_;
  w.begin("GeneralPolygon");
  w.ints(nv);
  w.params(p);
  w.end();
}
void RibWriter::points_polygons(const SourceLoc&, std::span<const int> nv,
                                std::span<const int> v, const ParamList& p) {
  auto& w = *impl_;
  w.begin("PointsPolygons");
  w.ints(nv);
  w.ints(v);
  w.params(p);
  w.end();
}
void RibWriter::points_general_polygons(const SourceLoc&, std::span<const int> nl,
                                        std::span<const int> nv, std::span<const int> v,
                                        const ParamList& p) {
  auto& w = *impl_;
  w.begin("PointsGeneralPolygons");
  w.ints(nl);
  w.ints(nv);
  w.ints(v);
  w.params(p);
  w.end();
}
void RibWriter::patch(const SourceLoc&, std::string_view type, const ParamList& p) {
  impl_->named("Patch", type, p);
}
void RibWriter::patch_mesh(const SourceLoc&, std::string_view type, int nu,
                           std::string_view uwrap, int nv, std::string_view vwrap,
                           const ParamList& p) {
  auto& w = *impl_;
  w.begin("PatchMesh");
  w.string(type);
  w.integer(nu);
  w.string(uwrap);
  w.integer(nv);
  w.string(vwrap);
  w.params(p);
  w.end();
}
void RibWriter::nu_patch(const SourceLoc&, int nu, int uorder, std::span<const float> uknot,
                         float umin, float umax, int nv, int vorder, std::span<const float> vknot,
                         float vmin, float vmax, const ParamList& p) {
  auto& w = *impl_;
  w.begin("NuPatch");
  w.integer(nu);
  w.integer(uorder);
  w.floats(uknot);
  w.number(umin);
  w.number(umax);
  w.integer(nv);
  w.integer(vorder);
  w.floats(vknot);
  w.number(vmin);
  w.number(vmax);
  w.params(p);
  w.end();
}
void RibWriter::subdivision_mesh(const SourceLoc&, std::string_view scheme,
                                 std::span<const int> nv, std::span<const int> v,
                                 std::span<const std::string> tags, std::span<const int> nargs,
                                 std::span<const int> intargs, std::span<const float> floatargs,
                                 const ParamList& p) {
  auto& w = *impl_;
  w.begin("SubdivisionMesh");
  w.string(scheme);
  w.ints(nv);
  w.ints(v);
  w.strings(tags);
  w.ints(nargs);
  w.ints(intargs);
  w.floats(floatargs);
  w.params(p);
  w.end();
}
void RibWriter::sphere(const SourceLoc&, float r, float zmin, float zmax, float tmax,
                       const ParamList& p) {
  auto& w = *impl_;
  w.begin("Sphere");
  for (float f : {r, zmin, zmax, tmax}) w.number(f);
  w.params(p);
  w.end();
}
void RibWriter::cone(const SourceLoc&, float h, float r, float tmax, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Cone");
  for (float f : {h, r, tmax}) w.number(f);
  w.params(p);
  w.end();
}
void RibWriter::cylinder(const SourceLoc&, float r, float zmin, float zmax, float tmax,
                         const ParamList& p) {
  auto& w = *impl_;
  w.begin("Cylinder");
  for (float f : {r, zmin, zmax, tmax}) w.number(f);
  w.params(p);
  w.end();
}
void RibWriter::hyperboloid(const SourceLoc&, const std::array<float, 3>& p1,
                            const std::array<float, 3>& p2, float tmax, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Hyperboloid");
  for (float f : p1) w.number(f);
  for (float f : p2) w.number(f);
  w.number(tmax);
  w.params(p);
  w.end();
}
void RibWriter::paraboloid(const SourceLoc&, float r, float zmin, float zmax, float tmax,
                           const ParamList& p) {
  auto& w = *impl_;
  w.begin("Paraboloid");
  for (float f : {r, zmin, zmax, tmax}) w.number(f);
  w.params(p);
  w.end();
}
void RibWriter::disk(const SourceLoc&, float h, float r, float tmax, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Disk");
  for (float f : {h, r, tmax}) w.number(f);
  w.params(p);
  w.end();
}
void RibWriter::torus(const SourceLoc&, float a, float b, float c, float d, float e,
                      const ParamList& p) {
  auto& w = *impl_;
  w.begin("Torus");
  for (float f : {a, b, c, d, e}) w.number(f);
  w.params(p);
  w.end();
}
void RibWriter::points(const SourceLoc&, int, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Points");
  w.params(p);
  w.end();
}
void RibWriter::curves(const SourceLoc&, std::string_view type, std::span<const int> nv,
                       std::string_view wrap, const ParamList& p) {
  auto& w = *impl_;
  w.begin("Curves");
  w.string(type);
  w.ints(nv);
  w.string(wrap);
  w.params(p);
  w.end();
}
void RibWriter::blobby(const SourceLoc&, int nleaf, std::span<const int> code,
                       std::span<const float> flt, std::span<const std::string> str,
                       const ParamList& p) {
  auto& w = *impl_;
  w.begin("Blobby");
  w.integer(nleaf);
  w.ints(code);
  w.floats(flt);
  w.strings(str);
  w.params(p);
  w.end();
}
void RibWriter::procedural(const SourceLoc&, std::string_view name,
                           std::span<const std::string> args, const Bound& b) {
  auto& w = *impl_;
  w.begin("Procedural");
  w.string(name);
  w.strings(args);
  w.floats(b);
  w.end();
}
void RibWriter::geometry(const SourceLoc&, std::string_view type, const ParamList& p) {
  impl_->named("Geometry", type, p);
}

// ---- solids, objects, motion ----
void RibWriter::solid_begin(const SourceLoc&, std::string_view op) {
  auto& w = *impl_;
  w.begin("SolidBegin");
  w.string(op);
  w.end();
  ++w.depth;
}
void RibWriter::solid_end(const SourceLoc&) { impl_->pop("SolidEnd"); }
void RibWriter::object_begin(const SourceLoc&, std::string_view handle) {
  auto& w = *impl_;
  w.begin("ObjectBegin");
  w.handle(handle);
  w.end();
  ++w.depth;
}
void RibWriter::object_end(const SourceLoc&) { impl_->pop("ObjectEnd"); }
void RibWriter::object_instance(const SourceLoc&, std::string_view handle) {
  auto& w = *impl_;
  w.begin("ObjectInstance");
  w.handle(handle);
  w.end();
}
void RibWriter::motion_begin(const SourceLoc&, std::span<const float> times) {
  auto& w = *impl_;
  w.begin("MotionBegin");
  w.floats(times);
  w.end();
  ++w.depth;
}
void RibWriter::motion_end(const SourceLoc&) { impl_->pop("MotionEnd"); }

// ---- texture utilities ----
void RibWriter::make_texture(const SourceLoc&, std::string_view pic, std::string_view tex,
                             std::string_view sw, std::string_view tw, std::string_view filter,
                             float swidth, float twidth, const ParamList& p) {
  auto& w = *impl_;
  w.begin("MakeTexture");
  for (auto s : {pic, tex, sw, tw, filter}) w.string(s);
  w.number(swidth);
  w.number(twidth);
  w.params(p);
  w.end();
}
void RibWriter::make_lat_long_environment(const SourceLoc&, std::string_view pic,
                                          std::string_view tex, std::string_view filter,
                                          float swidth, float twidth, const ParamList& p) {
  auto& w = *impl_;
  w.begin("MakeLatLongEnvironment");
  for (auto s : {pic, tex, filter}) w.string(s);
  w.number(swidth);
  w.number(twidth);
  w.params(p);
  w.end();
}
void RibWriter::make_cube_face_environment(const SourceLoc&, std::span<const std::string> faces,
                                           std::string_view tex, float fov,
                                           std::string_view filter, float swidth, float twidth,
                                           const ParamList& p) {
  auto& w = *impl_;
  w.begin("MakeCubeFaceEnvironment");
  for (const auto& f : faces) w.string(f);
  w.string(tex);
  w.number(fov);
  w.string(filter);
  w.number(swidth);
  w.number(twidth);
  w.params(p);
  w.end();
}
void RibWriter::make_shadow(const SourceLoc&, std::string_view pic, std::string_view tex,
                            const ParamList& p) {
  auto& w = *impl_;
  w.begin("MakeShadow");
  w.string(pic);
  w.string(tex);
  w.params(p);
  w.end();
}
void RibWriter::make_occlusion(const SourceLoc&, std::span<const std::string> pics,
                               std::string_view tex, const ParamList& p) {
  auto& w = *impl_;
  w.begin("MakeOcclusion");
  w.strings(pics);
  w.string(tex);
  w.params(p);
  w.end();
}

// ---- resources and archives ----
void RibWriter::resource(const SourceLoc&, std::string_view handle, std::string_view type,
                         const ParamList& p) {
  auto& w = *impl_;
  w.begin("Resource");
  w.string(handle);
  w.string(type);
  w.params(p);
  w.end();
}
void RibWriter::extension_request(const SourceLoc&, std::string_view request,
                                  std::span<const std::string> args, const ParamList& p) {
  auto& w = *impl_;
  w.begin(request);
  for (const std::string& a : args) w.string(a);
  w.params(p);
  w.end();
}
void RibWriter::resource_begin(const SourceLoc&) { impl_->push("ResourceBegin"); }
void RibWriter::resource_end(const SourceLoc&) { impl_->pop("ResourceEnd"); }
void RibWriter::read_archive(const SourceLoc&, std::string_view name, const ParamList& p) {
  impl_->named("ReadArchive", name, p);
}
void RibWriter::archive_begin(const SourceLoc&, std::string_view name, const ParamList& p) {
  impl_->named("ArchiveBegin", name, p);
  ++impl_->depth;
}
void RibWriter::archive_end(const SourceLoc&) { impl_->pop("ArchiveEnd"); }
void RibWriter::archive_enter(const SourceLoc&, std::string_view, std::string_view) {}
void RibWriter::archive_leave(const SourceLoc&, std::string_view) {}

}  // namespace ribparse
