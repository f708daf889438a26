// Shading bridge: shader instances from RIB calls, grid globals into slander's ShadingGrid,
// renderer services (coordinate systems, clipping) and the default surface.
#include "shading.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "slander/pixel_space.h"

namespace dice::detail {

void SharedSink::report(const slander::Diagnostic& d) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (d.severity == slander::Severity::Error) ++errors_;
  if (d.severity == slander::Severity::Warning &&
      !warned_.insert(fmt::format("{}:{}:{}: {}", d.loc.file, d.loc.line, d.loc.col, d.message)).second)
    return;
  constexpr int kLimit = 20;
  if (reported_ > kLimit) return;
  ribparse::Diagnostic r = d;
  if (++reported_ > kLimit) {
    r.message = "too many shading messages; further ones are not shown";
    r.source_line.clear();
    r.caret_col = 0;
  }
  to_.report(r);
}

bool Services::space_to_current(std::string_view space, Imath::M44f& m) {
  const Camera& cam = scene_.camera;
  if (space == "camera" || space == "current") {
    m = M44();
  } else if (space == "world") {
    m = cam.world_to_camera();
  } else if (space == "screen") {
    m = cam.camera_to_screen().inverse();
  } else if (space == "NDC") {
    m = cam.camera_to_ndc().inverse();
  } else if (space == "raster") {
    m = cam.camera_to_raster().inverse();
  } else if (auto it = scene_.coordinate_systems.find(std::string(space));
             it != scene_.coordinate_systems.end()) {
    m = it->second;
  } else {
    return false;
  }
  return true;
}

bool Services::option(std::string_view name, slander::ParamValue& out) {
  const Camera& cam = scene_.camera;
  if (name == "Format") {
    out.name = "Format";
    out.type = slander::TypeSpec{slander::BaseType::Float, 3};
    out.floats = {float(cam.xres()), float(cam.yres()), cam.options().pixel_aspect};
    return true;
  }
  // The texture cache's bound as OpenImageIO has it (Option "limits" "texturememory"), in KB.
  if (name == "limits:texturememory" && textures_) {
    out = slander::ParamValue::of_float("limits:texturememory", textures_->memory_limit_mb() * 1024.0f);
    return true;
  }
  if (name == "FrameAspectRatio") {
    out = slander::ParamValue::of_float("FrameAspectRatio",
                                        float(cam.xres()) * cam.options().pixel_aspect / float(cam.yres()));
    return true;
  }
  return false;
}

void Services::clipping(float& near_plane, float& far_plane) {
  near_plane = scene_.camera.near_clip();
  far_plane = scene_.camera.far_clip();
}

std::unique_ptr<slander::ShaderInstance> make_instance(std::shared_ptr<const slander::Program> p,
                                                       const ShaderUse& use) {
  auto inst = std::make_unique<slander::ShaderInstance>(std::move(p));
  inst->shader_to_current = use.shader_to_camera;
  using PT = ribparse::ParamType;
  M44 normal_m = use.shader_to_camera.inverse().transposed();
  for (const ribparse::Param& rp : use.params) {
    slander::ParamValue v;
    v.name = rp.name;
    slander::BaseType base = slander::BaseType::Float;
    switch (rp.type) {
      case PT::Color: base = slander::BaseType::Color; break;
      case PT::Point:
      case PT::HPoint: base = slander::BaseType::Point; break;
      case PT::Vector: base = slander::BaseType::Vector; break;
      case PT::Normal: base = slander::BaseType::Normal; break;
      case PT::Matrix: base = slander::BaseType::Matrix; break;
      case PT::String: base = slander::BaseType::String; break;
      default: base = slander::BaseType::Float; break;
    }
    v.type = slander::TypeSpec{base, rp.array_size > 1 ? rp.array_size : 0};
    if (rp.type == PT::String) {
      v.strings = rp.strings;
    } else if (rp.type == PT::Integer || rp.type == PT::Bool) {
      v.floats.assign(rp.ints.begin(), rp.ints.end());
    } else if (rp.type == PT::HPoint) {
      for (size_t i = 0; i + 3 < rp.floats.size(); i += 4) {
        float w = rp.floats[i + 3] != 0 ? rp.floats[i + 3] : 1.0f;
        for (int c = 0; c < 3; ++c) v.floats.push_back(rp.floats[i + size_t(c)] / w);
      }
    } else {
      v.floats = rp.floats;
    }
    // Points, vectors and normals are given in the space current at the shader call.
    if (base == slander::BaseType::Point || base == slander::BaseType::Vector ||
        base == slander::BaseType::Normal) {
      for (size_t i = 0; i + 2 < v.floats.size(); i += 3) {
        V3 a(v.floats[i], v.floats[i + 1], v.floats[i + 2]), r;
        if (base == slander::BaseType::Point) use.shader_to_camera.multVecMatrix(a, r);
        else if (base == slander::BaseType::Vector) use.shader_to_camera.multDirMatrix(a, r);
        else normal_m.multDirMatrix(a, r);
        v.floats[i] = r.x, v.floats[i + 1] = r.y, v.floats[i + 2] = r.z;
      }
    }
    inst->set_param(std::move(v));
  }
  return inst;
}

namespace {
// n values of `a` into every copy of the grid in `sg` (one, or two for a time twin).
void copy1(slander::ShadingGrid& sg, slander::Global gl, int c, const float* a, size_t n) {
  for (size_t at = 0; at + n <= size_t(sg.npoints()); at += n) std::memcpy(sg.comp(gl, c) + at, a, n * sizeof(float));
}
void copy3(slander::ShadingGrid& sg, slander::Global gl, const Vec3Array& a, size_t n) {
  copy1(sg, gl, 0, a.x.data(), n);
  copy1(sg, gl, 1, a.y.data(), n);
  copy1(sg, gl, 2, a.z.data(), n);
}
void copy1(slander::ShadingGrid& sg, slander::Global gl, const std::vector<float>& a, size_t n) {
  copy1(sg, gl, 0, a.data(), n);
}
slander::BaseType base_of(VarType t) {
  switch (t) {
    case VarType::Color: return slander::BaseType::Color;
    case VarType::Point: return slander::BaseType::Point;
    case VarType::Vector: return slander::BaseType::Vector;
    case VarType::Normal: return slander::BaseType::Normal;
    case VarType::Matrix: return slander::BaseType::Matrix;
    case VarType::String: return slander::BaseType::String;
    default: return slander::BaseType::Float;
  }
}
}  // namespace

void set_positions(const Vec3Array& P, bool perspective, size_t at, slander::ShadingGrid& sg) {
  using slander::Global;
  const size_t n = P.x.size();
  for (int c = 0; c < 3; ++c) {
    const float* src = c == 0 ? P.x.data() : c == 1 ? P.y.data() : P.z.data();
    std::memcpy(sg.comp(Global::P, c) + at, src, n * sizeof(float));
    if (perspective || c == 2) std::memcpy(sg.comp(Global::I, c) + at, src, n * sizeof(float));
    else std::memset(sg.comp(Global::I, c) + at, 0, n * sizeof(float));
  }
}

void fill_shading_grid(const Grid& g, const Object& obj, bool perspective, uint32_t object_id,
                       const PieceKey& key, slander::ShadingGrid& sg) {
  using slander::Global;
  size_t n = g.size();
  copy3(sg, Global::P, g.P, n);
  copy3(sg, Global::N, g.N, n);
  copy3(sg, Global::Ng, g.Ng, n);
  copy3(sg, Global::dPdu, g.dPdu, n);
  copy3(sg, Global::dPdv, g.dPdv, n);
  copy3(sg, Global::Cs, g.Cs, n);
  copy3(sg, Global::Os, g.Os, n);
  copy1(sg, Global::u, g.u, n);
  copy1(sg, Global::v, g.v, n);
  copy1(sg, Global::s, g.s, n);
  copy1(sg, Global::t, g.t, n);
  sg.fill(Global::du, g.du);
  sg.fill(Global::dv, g.dv);
  // I: from the eye to the point (orthographic: along +z).
  set_positions(g.P, perspective, 0, sg);
  if (sg.npoints() > int(n)) set_positions(g.P, perspective, n, sg);
  sg.fill(Global::E, 0, 0, 0);
  sg.fill(Global::Ci, 0, 0, 0);
  sg.fill(Global::Oi, 0, 0, 0);
  sg.fill(Global::dPdtime, 0, 0, 0);
  sg.fill(Global::time, 0);
  sg.fill(Global::dtime, 0);
  sg.fill(Global::ncomps, 3);
  sg.fill(Global::alpha, 1);
  sg.primvars.clear();
  for (const GridVar& v : g.vars) {
    slander::PrimVar pv;
    pv.name = v.name;
    pv.type = slander::TypeSpec{base_of(v.type), v.array_size > 1 ? v.array_size : 0};
    pv.varying = !v.uniform;
    if (pv.varying && sg.npoints() > int(n)) {  // a time twin: each element/component block twice
      pv.data.reserve(v.data.size() * 2);
      for (size_t b = 0; b + n <= v.data.size(); b += n) {
        pv.data.insert(pv.data.end(), v.data.begin() + std::ptrdiff_t(b), v.data.begin() + std::ptrdiff_t(b + n));
        pv.data.insert(pv.data.end(), v.data.begin() + std::ptrdiff_t(b), v.data.begin() + std::ptrdiff_t(b + n));
      }
    } else {
      pv.data = v.data;
    }
    pv.strings = v.strings;
    sg.primvars.push_back(std::move(pv));
  }
  // A stable seed per object and piece, so a debug session reproduces random().
  uint64_t h = 1469598103934665603ull;
  for (uint64_t x : {uint64_t(object_id), key.root, key.path_lo()}) {
    h ^= x;
    h *= 1099511628211ull;
  }
  if (key.path_hi()) h = (h ^ key.path_hi()) * 1099511628211ull;  // beyond 63 levels
  sg.id = h;
  sg.object_to_current = obj.object_to_camera;
}

void default_surface(slander::ShadingGrid& sg) {
  using slander::Global;
  int n = sg.npoints();
  const float *nx = sg.comp(Global::N, 0), *ny = sg.comp(Global::N, 1), *nz = sg.comp(Global::N, 2);
  const float *ix = sg.comp(Global::I, 0), *iy = sg.comp(Global::I, 1), *iz = sg.comp(Global::I, 2);
  for (int i = 0; i < n; ++i) {
    float ln = std::sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
    float li = std::sqrt(ix[i] * ix[i] + iy[i] * iy[i] + iz[i] * iz[i]);
    float d = ln > 0 && li > 0 ? std::fabs(nx[i] * ix[i] + ny[i] * iy[i] + nz[i] * iz[i]) / (ln * li)
                               : 1.0f;
    float k = 0.2f + 0.8f * d;
    for (int c = 0; c < 3; ++c) {
      float os = sg.comp(Global::Os, c)[i];
      sg.comp(Global::Ci, c)[i] = os * sg.comp(Global::Cs, c)[i] * k;
      sg.comp(Global::Oi, c)[i] = os;
    }
  }
}

void run_imager(slander::ShadingEngine& engine, const slander::ShaderInstance& imager,
                PixelBlock& block, int xres, int yres) {
  using slander::Global;
  const int w = block.width(), h = block.height();
  if (w <= 0 || h <= 0) return;
  const size_t total = size_t(w) * size_t(h);
  // Pixels ordered by alpha's bit pattern (a total order, NaN included), then by raster index.
  std::vector<std::pair<uint32_t, uint32_t>> order(total);
  for (size_t i = 0; i < total; ++i) order[i] = {std::bit_cast<uint32_t>(block.a[i]), uint32_t(i)};
  std::sort(order.begin(), order.end());
  uint64_t group = 0;
  for (size_t begin = 0; begin < total; ++group) {
    size_t end = begin + 1;
    while (end < total && order[end].first == order[begin].first) ++end;
    const size_t n = end - begin;
    const bool whole = n == total;  // the block's own shape: true neighbours for derivatives
    slander::ShadingGrid sg(whole ? w : int(n), whole ? h : 1);
    const float a_in = block.a[order[begin].second];
    float *cr = sg.comp(Global::Ci, 0), *cg = sg.comp(Global::Ci, 1), *cb = sg.comp(Global::Ci, 2);
    for (size_t k = 0; k < n; ++k) {
      const size_t i = order[begin + k].second;
      slander::set_pixel_globals(sg, int(k), block.rect.x0 + int(i % size_t(w)),
                                 block.rect.y0 + int(i / size_t(w)), xres, yres);
      cr[k] = block.r[i], cg[k] = block.g[i], cb[k] = block.b[i];
      for (int c = 0; c < 3; ++c) sg.comp(Global::Oi, c)[k] = a_in;
    }
    sg.fill(Global::alpha, a_in);
    sg.fill(Global::ncomps, 3);
    sg.fill(Global::time, 0);
    sg.fill(Global::dtime, 0);
    // A stable random() seed per bucket and group.
    uint64_t seed = 1469598103934665603ull;
    for (uint64_t x : {uint64_t(uint32_t(block.rect.x0)), uint64_t(uint32_t(block.rect.y0)), group}) {
      seed ^= x;
      seed *= 1099511628211ull;
    }
    sg.id = seed;
    if (engine.run_imager(sg, imager)) {
      const float a_out = sg.comp(Global::alpha, 0)[0];
      const bool alpha_changed = std::bit_cast<uint32_t>(a_out) != std::bit_cast<uint32_t>(a_in);
      const float *o0 = sg.comp(Global::Oi, 0), *o1 = sg.comp(Global::Oi, 1), *o2 = sg.comp(Global::Oi, 2);
      for (size_t k = 0; k < n; ++k) {
        const size_t i = order[begin + k].second;
        block.r[i] = cr[k], block.g[i] = cg[k], block.b[i] = cb[k];
        if (alpha_changed) block.a[i] = a_out;
        else if (o0[k] != a_in || o1[k] != a_in || o2[k] != a_in) block.a[i] = (o0[k] + o1[k] + o2[k]) / 3.0f;
      }
    } else if (engine.last_run_out_of_budget()) {
      return;  // a runaway imager: the caller stops running it
    }
    begin = end;
  }
}

}  // namespace dice::detail
