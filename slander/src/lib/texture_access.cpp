// TextureAccess: SL texture(), environment(), shadow() and textureinfo() over OpenImageIO,
// reached through the OpenImageIO plugin (buffy_oiio/plugin.h), which is loaded on the first
// lookup of a map that exists: a frame without textures never loads it.
//
// Flow of a lookup: name → resolve() through the search path (cached) → the plugin's handle of
// the file → per active point one TextureSystem call with LookupOptions built from
// TextureOptions (varying blur set per point). Shadows do not use OIIO's shadow() (a stub in
// 2.4): the depth map is read once into a DepthMap and filtered here (shadow_map.cpp). Every
// failure is reported once per map name and yields zeros; a plugin that cannot be loaded is
// such a failure.
#include "texture_access.h"

#include "buffy_oiio/plugin.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

#include "bake_map.h"
#include "matrix_ops.h"
#include "shadow_map.h"

namespace slander::lib {

namespace fs = std::filesystem;

// ---- TextureOptions --------------------------------------------------------------------------
bool TextureOptions::apply(std::string_view name, FloatArg value) {
  if (value.data == nullptr) return false;
  const float v = value[0];
  if (name == "blur") {
    sblur = tblur = value;
  } else if (name == "sblur") {
    sblur = value;
  } else if (name == "tblur") {
    tblur = value;
  } else if (name == "width") {
    swidth = twidth = v;
  } else if (name == "swidth") {
    swidth = v;
  } else if (name == "twidth") {
    twidth = v;
  } else if (name == "fill") {
    fill = v;
  } else if (name == "samples") {
    samples = v;
  } else if (name == "bias") {
    bias = value;
  } else {
    return false;
  }
  return true;
}

bool TextureOptions::apply(std::string_view name, std::string_view value) {
  if (name != "filter") return false;
  if (value == "box") filter = TextureFilter::Box;
  else if (value == "triangle") filter = TextureFilter::Triangle;
  else if (value == "gaussian") filter = TextureFilter::Gaussian;
  else if (value == "catmull-rom") filter = TextureFilter::CatmullRom;
  else if (value == "point" || value == "closest") filter = TextureFilter::Point;
  else return false;  // unknown filter names are ignored, the default stays
  return true;
}

// ---- Impl ------------------------------------------------------------------------------------
struct TextureAccess::Impl {
  FaultSink fault;
  BakeMaps bakes;
  std::vector<std::string> search;  // directories
  float memory_limit_mb = 0.0f;

  // The plugin's TextureSystem, made on first use (systems()).
  std::once_flag made;
  std::unique_ptr<buffy_oiio::Textures> ts;
  std::string load_error;

  // The texture system, or nullptr (reported once per map name) when the plugin is unavailable.
  buffy_oiio::Textures* systems(std::string_view name, const char* what) {
    std::call_once(made, [&] {
      if (buffy_oiio::Plugin* p = buffy_oiio::plugin(&load_error)) {
        ts = p->make_textures();
        if (memory_limit_mb > 0.0f) ts->set_memory_limit_mb(memory_limit_mb);
      }
    });
    if (!ts)
      report_once(name, std::string(what) + ": cannot read map \"" + std::string(name) + "\": " + load_error +
                            "; its lookups return 0");
    return ts.get();
  }

  std::mutex mutex;  // guards the maps below
  std::map<std::string, std::string, std::less<>> resolved;  // name → file found
  std::map<std::string, std::string, std::less<>> aliases;   // set_alias: name → file
  std::set<std::string, std::less<>> reported;
  std::set<std::string, std::less<>> mip_checked;  // files checked by check_mipmapped
  std::map<std::string, std::shared_ptr<const detail::DepthMap>, std::less<>> depth_maps;

  void report_once(std::string_view name, const std::string& message) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!reported.emplace(name).second) return;
    }
    if (fault) fault(message);
  }

  std::string find(std::string_view name) const {
    if (name.empty()) return {};
    if (auto a = aliases.find(name); a != aliases.end()) return a->second;
    std::error_code ec;
    const fs::path p{std::string(name)};
    if (p.is_absolute() || search.empty()) return fs::is_regular_file(p, ec) ? p.string() : "";
    for (const std::string& dir : search) {
      const fs::path candidate = dir.empty() ? p : fs::path(dir) / p;
      if (fs::is_regular_file(candidate, ec)) return candidate.string();
    }
    return {};
  }

  // The file for a map name, or "" (reported once) when it cannot be used.
  std::string file_for(std::string_view name, const char* what) {
    std::string file;
    {
      std::lock_guard<std::mutex> lock(mutex);
      auto it = resolved.find(name);
      if (it != resolved.end()) {
        file = it->second;
      } else {
        // Misses are not cached: a map rendered by an earlier pass of the same session (a
        // shadow map, say) must be found once it exists.
        file = find(name);
        if (!file.empty()) resolved.emplace(std::string(name), file);
      }
    }
    if (file.empty()) {
      std::string where;
      for (const std::string& d : search) where += (where.empty() ? "" : ":") + (d.empty() ? "." : d);
      report_once(name, std::string(what) + ": cannot find map \"" + std::string(name) + "\"" +
                            (where.empty() ? "" : " (searched " + where + ")") +
                            "; its lookups return 0");
    }
    return file;
  }

  // A plain (scanline, single-level) image used as a texture works, MIP-mapped in memory by
  // OIIO's automip; say so once per file, as the maps should be made with MakeTexture.
  void check_mipmapped(std::string_view name, const std::string& file, const char* what) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!mip_checked.emplace(file).second) return;
    }
    bool readable = false;
    const bool tiled = ts->is_tiled(file, &readable);
    if (!readable) return;  // the lookup reports it
    if (!tiled)
      report_once("mip:" + file, std::string(what) + ": \"" + std::string(name) +
                                     "\" is a plain image, not a MIP-mapped texture; it is "
                                     "MIP-mapped in memory (make it with MakeTexture or "
                                     "`buffy maketx` for speed and filtering quality)");
  }

  void report_oiio(std::string_view name, const char* what) {
    std::string err = ts->error();
    if (err.empty()) err = "unreadable";
    report_once(name, std::string(what) + ": cannot read map \"" + std::string(name) + "\": " + err +
                          "; its lookups return 0");
  }

  // How many of `nchannels` channels from `first` on the file has (OIIO 2.4 asserts when asked
  // for channels past the file's; a 1- or 2-channel grey map read from channel 0 keeps all:
  // gray_to_rgb replicates it).
  static int channels_present(buffy_oiio::Textures& ts, const std::string& file, int first, int nchannels) {
    int nch = 0;
    if (!ts.info_ints(file, "channels", 1, &nch) || nch <= 0) {
      ts.error();  // cleared: the lookup itself reports an unreadable file
      return nchannels;
    }
    if (first == 0 && nch <= 2) return nchannels;
    return std::clamp(nch - first, 0, nchannels);
  }

  static buffy_oiio::LookupOptions base_options(const TextureOptions& opt) {
    buffy_oiio::LookupOptions o;
    o.first_channel = std::max(0, opt.first_channel);
    o.swidth = opt.swidth;
    o.twidth = opt.twidth;
    o.fill = opt.fill;
    switch (opt.filter) {
      case TextureFilter::Point:
        o.interp = buffy_oiio::LookupOptions::Interp::closest;
        o.mip = false;
        break;
      case TextureFilter::Box:
      case TextureFilter::Triangle: o.interp = buffy_oiio::LookupOptions::Interp::bilinear; break;
      case TextureFilter::Gaussian:
      case TextureFilter::CatmullRom: o.interp = buffy_oiio::LookupOptions::Interp::smart_bicubic; break;
    }
    return o;
  }

  std::shared_ptr<const detail::DepthMap> depth_map(std::string_view name, const std::string& file);
};

namespace {

float blur_at(const FloatArg& a, int i) { return a.data ? a[i] : 0.0f; }

detail::PcfFilter pcf_filter(TextureFilter f) {
  switch (f) {
    case TextureFilter::Triangle: return detail::PcfFilter::Triangle;
    case TextureFilter::Gaussian: return detail::PcfFilter::Gaussian;
    case TextureFilter::CatmullRom: return detail::PcfFilter::CatmullRom;
    default: return detail::PcfFilter::Box;
  }
}

void zero_outputs(float* const* out, int nchannels, int n, Mask mask) {
  for (int c = 0; c < nchannels; ++c)
    for (int i = 0; i < n; ++i)
      if (active(mask, i)) out[c][i] = 0.0f;
}

// Minimum shadow footprint edge, in map texels.
constexpr float kMinTexels = 2.0f;

void widen_to_texels(float& ds, float& dt, int w, int h, bool along_s) {
  const float len = std::hypot(ds * static_cast<float>(w), dt * static_cast<float>(h));
  if (len >= kMinTexels) return;
  if (len > 1e-6f) {
    ds *= kMinTexels / len;
    dt *= kMinTexels / len;
  } else if (along_s) {
    ds = kMinTexels / static_cast<float>(w), dt = 0.0f;
  } else {
    ds = 0.0f, dt = kMinTexels / static_cast<float>(h);
  }
}

int clamp_channels(int nchannels) { return nchannels < 1 ? 1 : (nchannels > 4 ? 4 : nchannels); }

Imath::M44f matrix_from(const float* m) {
  return Imath::M44f(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], m[10], m[11],
                     m[12], m[13], m[14], m[15]);
}

// The per-point loop of texture() and environment() (`what`): the map found (else zeros and
// false), then at each active point where `looks(i)`, `lookup(ts, handle, o, i, present,
// result)` for the channels the map has (the others opt.fill). The first failed lookup is
// reported, and it and every later point get zeros; points that do not look get zeros quietly.
template <class Impl, class Looks, class Lookup>
bool lookup_points(Impl& impl, std::string_view name, const char* what, const TextureOptions& opt,
                   int nchannels, float* const* out, int n, Mask mask, const Looks& looks,
                   const Lookup& lookup) {
  nchannels = clamp_channels(nchannels);
  const std::string file = impl.file_for(name, what);
  if (file.empty()) {
    zero_outputs(out, nchannels, n, mask);
    return false;
  }
  buffy_oiio::Textures* ts = impl.systems(name, what);
  if (!ts) {
    zero_outputs(out, nchannels, n, mask);
    return false;
  }
  impl.check_mipmapped(name, file, what);
  void* handle = ts->handle(file);
  buffy_oiio::LookupOptions o = Impl::base_options(opt);
  const int present = Impl::channels_present(*ts, file, o.first_channel, nchannels);
  float result[4];
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    o.sblur = blur_at(opt.sblur, i);
    o.tblur = blur_at(opt.tblur, i);
    const bool aims = looks(i);
    for (int c = present; c < nchannels; ++c) result[c] = opt.fill;
    if (ok && aims && handle && (present == 0 || lookup(*ts, handle, o, i, present, result))) {
      for (int c = 0; c < nchannels; ++c) out[c][i] = result[c];
    } else {
      if (ok && aims) {
        impl.report_oiio(name, what);
        ok = false;
      }
      for (int c = 0; c < nchannels; ++c) out[c][i] = 0.0f;
    }
  }
  return ok;
}

}  // namespace

std::shared_ptr<const detail::DepthMap> TextureAccess::Impl::depth_map(std::string_view name,
                                                                       const std::string& file) {
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = depth_maps.find(file);
    if (it != depth_maps.end()) return it->second;
  }
  std::shared_ptr<detail::DepthMap> map;
  buffy_oiio::DepthImage img;
  std::string err;
  if (!systems(name, "shadow")) {
    // reported
  } else if (!ts->read_depth(file, img, err)) {
    report_once(name, "shadow: cannot read map \"" + std::string(name) + "\": " + err + "; its lookups return 0");
  } else if (img.width <= 0 || img.height <= 0 || static_cast<long long>(img.width) * img.height > (1LL << 28)) {
    report_once(name, "shadow: map \"" + std::string(name) + "\" has an unusable size " + std::to_string(img.width) +
                          "x" + std::to_string(img.height));
  } else if (!img.has_matrices) {
    report_once(name, "shadow: map \"" + std::string(name) +
                          "\" lacks the worldtocamera/worldtoscreen matrices of a shadow map; "
                          "its lookups return 0");
  } else {
    auto m = std::make_shared<detail::DepthMap>();
    m->width = img.width;
    m->height = img.height;
    m->z = std::move(img.z);
    m->world_to_camera = matrix_from(img.world_to_camera.data());
    m->world_to_screen = matrix_from(img.world_to_screen.data());
    map = std::move(m);
  }
  std::lock_guard<std::mutex> lock(mutex);
  depth_maps[file] = map;  // also remembers failures (nullptr)
  return map;
}

// ---- TextureAccess ---------------------------------------------------------------------------
TextureAccess::TextureAccess(FaultSink fault) : impl_(std::make_unique<Impl>()) {
  impl_->fault = std::move(fault);
}

TextureAccess::~TextureAccess() { write_bakes(); }

void TextureAccess::set_search_path(std::string_view path) {
  std::vector<std::string> dirs;
  size_t start = 0;
  while (start <= path.size()) {
    size_t end = path.find_first_of(":;", start);
    if (end == std::string_view::npos) end = path.size();
    std::string entry(path.substr(start, end - start));
    if (entry == "&") entry.clear();  // RenderMan's "previous path" marker: keep current dir
    if (std::find(dirs.begin(), dirs.end(), entry) == dirs.end()) dirs.push_back(entry);
    start = end + 1;
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->search = std::move(dirs);
  impl_->resolved.clear();
  impl_->reported.clear();
}

void TextureAccess::set_alias(std::string_view name, std::string file) {
  // A file rewritten since it was last read is read again.
  if (buffy_oiio::Textures* ts = impl_->systems(name, "texture")) ts->invalidate(file);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->mip_checked.insert(file);
  impl_->resolved.erase(std::string(name));
  impl_->aliases[std::string(name)] = std::move(file);
}

void TextureAccess::set_memory_limit_mb(float mb) {
  if (!(mb > 0.0f)) return;
  impl_->memory_limit_mb = mb;
  if (impl_->ts) impl_->ts->set_memory_limit_mb(mb);
}

float TextureAccess::memory_limit_mb() const {
  // As OpenImageIO's cache has it now (the texture system is made if it was not yet).
  buffy_oiio::Textures* ts = impl_->systems("texturememory", "limits");
  return ts ? ts->memory_limit_mb() : 0.0f;
}

std::string TextureAccess::resolve(std::string_view name) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->find(name);
}

bool TextureAccess::texture(std::string_view name, const TextureOptions& opt, FloatArg s,
                            FloatArg t, FloatArg dsdx, FloatArg dtdx, FloatArg dsdy,
                            FloatArg dtdy, int nchannels, float* const* out, int n, Mask mask) {
  return lookup_points(
      *impl_, name, "texture", opt, nchannels, out, n, mask, [](int) { return true; },
      [&](buffy_oiio::Textures& ts, void* handle, const buffy_oiio::LookupOptions& o, int i,
          int present, float* result) {
        return ts.texture(handle, o, s[i], t[i], dsdx[i], dtdx[i], dsdy[i], dtdy[i], present,
                          result);
      });
}

bool TextureAccess::texture_quad(std::string_view name, const TextureOptions& opt,
                                 const FloatArg* st, int nchannels, float* const* out, int n,
                                 Mask mask) {
  // Reduce each quadrilateral to centre + axis-aligned footprint, then use the derivative form.
  std::vector<float> buf(static_cast<size_t>(n) * 4, 0.0f);
  float* cs = buf.data();
  float* ct = cs + n;
  float* ws = ct + n;
  float* wt = ws + n;
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    float smin = st[0][i], smax = smin, tmin = st[1][i], tmax = tmin, ssum = 0, tsum = 0;
    for (int k = 0; k < 4; ++k) {
      const float sv = st[2 * k][i], tv = st[2 * k + 1][i];
      smin = std::min(smin, sv);
      smax = std::max(smax, sv);
      tmin = std::min(tmin, tv);
      tmax = std::max(tmax, tv);
      ssum += sv;
      tsum += tv;
    }
    cs[i] = 0.25f * ssum;
    ct[i] = 0.25f * tsum;
    ws[i] = smax - smin;
    wt[i] = tmax - tmin;
  }
  const float zero = 0.0f;
  return texture(name, opt, FloatArg::varying(cs), FloatArg::varying(ct), FloatArg::varying(ws),
                 FloatArg::uniform(&zero), FloatArg::uniform(&zero), FloatArg::varying(wt),
                 nchannels, out, n, mask);
}

bool TextureAccess::environment(std::string_view name, const TextureOptions& opt,
                                const TripleArg& R, const TripleArg& dRdx, const TripleArg& dRdy,
                                int nchannels, float* const* out, int n, Mask mask) {
  // A zero direction looks nowhere.
  const auto looks = [&](int i) { return R.x[i] * R.x[i] + R.y[i] * R.y[i] + R.z[i] * R.z[i] > 0.0f; };
  return lookup_points(
      *impl_, name, "environment", opt, nchannels, out, n, mask, looks,
      [&](buffy_oiio::Textures& ts, void* handle, const buffy_oiio::LookupOptions& o, int i,
          int present, float* result) {
        const float r[3] = {R.x[i], R.y[i], R.z[i]};
        const float dx[3] = {dRdx.x[i], dRdx.y[i], dRdx.z[i]};
        const float dy[3] = {dRdy.x[i], dRdy.y[i], dRdy.z[i]};
        return ts.environment(handle, o, r, dx, dy, present, result);
      });
}

bool TextureAccess::environment_quad(std::string_view name, const TextureOptions& opt,
                                     const TripleArg* R4, int nchannels, float* const* out,
                                     int n, Mask mask) {
  // Centre direction = mean of the unit directions; the footprint is an isotropic cone wide
  // enough to contain all four (order-independent).
  std::vector<float> buf(static_cast<size_t>(n) * 9, 0.0f);
  float* p[9];
  for (int k = 0; k < 9; ++k) p[k] = buf.data() + static_cast<size_t>(k) * n;
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    Imath::V3f d[4], c(0.0f);
    for (int k = 0; k < 4; ++k) {
      d[k] = Imath::V3f(R4[k].x[i], R4[k].y[i], R4[k].z[i]);
      const float len = d[k].length();
      if (len > 0.0f) d[k] /= len;
      c += d[k];
    }
    const float clen = c.length();
    if (clen > 0.0f) c /= clen;
    float spread = 0.0f;
    for (int k = 0; k < 4; ++k) spread = std::max(spread, (d[k] - c).length());
    // Two unit vectors perpendicular to c.
    const Imath::V3f helper = std::fabs(c.x) < 0.9f ? Imath::V3f(1, 0, 0) : Imath::V3f(0, 1, 0);
    const Imath::V3f u = c.cross(helper).normalized() * (2.0f * spread);
    const Imath::V3f v = c.cross(u.normalized()) * (2.0f * spread);
    p[0][i] = c.x; p[1][i] = c.y; p[2][i] = c.z;
    p[3][i] = u.x; p[4][i] = u.y; p[5][i] = u.z;
    p[6][i] = v.x; p[7][i] = v.y; p[8][i] = v.z;
  }
  return environment(name, opt, TripleArg::varying(p[0], p[1], p[2]),
                     TripleArg::varying(p[3], p[4], p[5]), TripleArg::varying(p[6], p[7], p[8]),
                     nchannels, out, n, mask);
}

bool TextureAccess::shadow(std::string_view name, const TextureOptions& opt, const TripleArg& P,
                           const TripleArg& dPdx, const TripleArg& dPdy,
                           const Imath::M44f& current_to_world, float* out, int n, Mask mask) {
  const std::string file = impl_->file_for(name, "shadow");
  std::shared_ptr<const detail::DepthMap> map = file.empty() ? nullptr : impl_->depth_map(name, file);
  if (!map) {
    for (int i = 0; i < n; ++i)
      if (active(mask, i)) out[i] = 0.0f;
    return false;
  }
  const int samples = static_cast<int>(std::lround(std::clamp(opt.samples, 1.0f, 1024.0f)));
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    const Imath::V3f p(P.x[i], P.y[i], P.z[i]);
    const Imath::V3f dx(dPdx.x[i], dPdx.y[i], dPdx.z[i]);
    const Imath::V3f dy(dPdy.x[i], dPdy.y[i], dPdy.z[i]);
    const Imath::V3f wp = transform_point(current_to_world, p);
    const detail::MapPoint c = detail::project(*map, wp);
    if (!c.in_front) {
      out[i] = 0.0f;
      continue;
    }
    const detail::MapPoint a = detail::project(*map, transform_point(current_to_world, p + dx));
    const detail::MapPoint b = detail::project(*map, transform_point(current_to_world, p + dy));
    float ds1 = (a.s - c.s) * opt.swidth, dt1 = (a.t - c.t) * opt.twidth;
    float ds2 = (b.s - c.s) * opt.swidth, dt2 = (b.t - c.t) * opt.twidth;
    // The receiver's depth gradient in map coordinates, from its depths at P + dPdx, P + dPdy.
    float dzds = 0.0f, dzdt = 0.0f;
    {
      const float es1 = a.s - c.s, et1 = a.t - c.t, es2 = b.s - c.s, et2 = b.t - c.t;
      const float dz1 = a.depth - c.depth, dz2 = b.depth - c.depth;
      const float det = es1 * et2 - es2 * et1;
      if (a.in_front && b.in_front && std::fabs(det) > 1e-12f) {
        dzds = (dz1 * et2 - dz2 * et1) / det;
        dzdt = (es1 * dz2 - es2 * dz1) / det;
      }
    }
    // At least kMinTexels texels along each edge: a smaller footprint would alias the map's
    // texels into stair steps (and a zero one would compare a single texel).
    widen_to_texels(ds1, dt1, map->width, map->height, true);
    widen_to_texels(ds2, dt2, map->width, map->height, false);
    // Blur widens the footprint along s and t by the given fraction of the map.
    const float sb = blur_at(opt.sblur, i), tb = blur_at(opt.tblur, i);
    ds1 += sb;
    dt2 += tb;
    out[i] = detail::pcf(*map, c.s, c.t, ds1, dt1, ds2, dt2, c.depth, blur_at(opt.bias, i), samples,
                         static_cast<std::uint32_t>(i), pcf_filter(opt.filter), dzds, dzdt);
  }
  return true;
}

bool TextureAccess::shadow_quad(std::string_view name, const TextureOptions& opt,
                                const TripleArg* P4, const Imath::M44f& current_to_world,
                                float* out, int n, Mask mask) {
  const std::string file = impl_->file_for(name, "shadow");
  std::shared_ptr<const detail::DepthMap> map = file.empty() ? nullptr : impl_->depth_map(name, file);
  if (!map) {
    for (int i = 0; i < n; ++i)
      if (active(mask, i)) out[i] = 0.0f;
    return false;
  }
  const int samples = static_cast<int>(std::lround(std::clamp(opt.samples, 1.0f, 1024.0f)));
  for (int i = 0; i < n; ++i) {
    if (!active(mask, i)) continue;
    float smin = 1e30f, smax = -1e30f, tmin = 1e30f, tmax = -1e30f, depth = 0.0f;
    bool front = true;
    for (int k = 0; k < 4; ++k) {
      const Imath::V3f p(P4[k].x[i], P4[k].y[i], P4[k].z[i]);
      const detail::MapPoint m = detail::project(*map, transform_point(current_to_world, p));
      front = front && m.in_front;
      smin = std::min(smin, m.s);
      smax = std::max(smax, m.s);
      tmin = std::min(tmin, m.t);
      tmax = std::max(tmax, m.t);
      depth += 0.25f * m.depth;
    }
    if (!front) {
      out[i] = 0.0f;
      continue;
    }
    float ds = (smax - smin) * opt.swidth, dt = (tmax - tmin) * opt.twidth, zero_s = 0, zero_t = 0;
    widen_to_texels(ds, zero_t, map->width, map->height, true);
    widen_to_texels(zero_s, dt, map->width, map->height, false);
    ds += blur_at(opt.sblur, i);
    dt += blur_at(opt.tblur, i);
    out[i] = detail::pcf(*map, 0.5f * (smin + smax), 0.5f * (tmin + tmax), ds, 0.0f, 0.0f, dt,
                         depth, blur_at(opt.bias, i), samples, static_cast<std::uint32_t>(i),
                         pcf_filter(opt.filter));
  }
  return true;
}

bool TextureAccess::textureinfo(std::string_view name, std::string_view dataname,
                                const Imath::M44f& current_to_world, TextureInfoValue* value) {
  const std::string file = impl_->file_for(name, "textureinfo");
  if (file.empty()) return false;
  buffy_oiio::Textures* ts = impl_->systems(name, "textureinfo");
  if (!ts) return false;
  auto matrix = [&](const char* attr, Imath::M44f* m) {
    float v[16];
    if (!ts->info_matrix(file, attr, v)) return false;
    *m = matrix_from(v);
    return true;
  };
  if (dataname == "resolution") {
    int res[2];
    if (!ts->info_ints(file, "resolution", 2, res)) {
      impl_->report_oiio(name, "textureinfo");
      return false;
    }
    value->type = TextureInfoValue::Type::FloatArray;
    value->floats = {static_cast<float>(res[0]), static_cast<float>(res[1])};
    return true;
  }
  if (dataname == "channels") {
    int ch = 0;
    if (!ts->info_ints(file, "channels", 1, &ch)) {
      impl_->report_oiio(name, "textureinfo");
      return false;
    }
    value->type = TextureInfoValue::Type::Float;
    value->floats = {static_cast<float>(ch)};
    return true;
  }
  if (dataname == "type") {
    std::string f;
    ts->info_string(file, "textureformat", f);
    std::string type = "texture";
    Imath::M44f unused;
    int channels = 0;
    ts->info_ints(file, "channels", 1, &channels);
    if (f == "Shadow") {
      type = "shadow";
    } else if (f.find("Environment") != std::string::npos) {
      type = "environment";
    } else if (channels == 1 && matrix("worldtoscreen", &unused)) {
      type = "shadow";  // a depth render saved as a plain image, matrices attached
    }
    value->type = TextureInfoValue::Type::String;
    value->string = type;
    return true;
  }
  if (dataname == "viewingmatrix" || dataname == "projectionmatrix") {
    Imath::M44f m;
    if (!matrix(dataname == "viewingmatrix" ? "worldtocamera" : "worldtoscreen", &m)) return false;
    value->type = TextureInfoValue::Type::Matrix;
    value->matrix = current_to_world * m;  // row vectors: current → world → map camera/screen
    return true;
  }
  return false;
}

BakeMaps& TextureAccess::bakes() { return impl_->bakes; }

void TextureAccess::write_bakes() {
  if (impl_->bakes.empty()) return;
  impl_->bakes.write_all(BakeMaps::kDefaultResolution, [this](const std::string& message) {
    if (impl_->fault) impl_->fault(message);
  });
  invalidate_all();
}

void TextureAccess::invalidate_all() {
  if (impl_->ts) impl_->ts->invalidate_all();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->depth_maps.clear();
  impl_->resolved.clear();
  impl_->reported.clear();
  impl_->mip_checked.clear();
}

}  // namespace slander::lib
