// Kernels of the texture built-ins (texture, environment, shadow, textureinfo) over the
// renderer's Textures (OpenImageIO through slander/src/lib/texture_access), plus bake3d/texture3d
// point clouds. The ray built-ins (and shadow("raytrace")) are in builtins_ray.cpp.
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "builtins_common.h"
#include "lib/bake_map.h"
#include "lib/texture_access.h"
#include "lookup_log.h"

namespace slander::detail {

namespace {

lib::TextureAccess* textures(Exec& x) {
  RendererServices* sv = x.ctx->services;
  Textures* t = sv ? sv->textures() : nullptr;
  if (!t) {
    report_once(x, "texture lookups need a texture system (none given): results are 0");
    return nullptr;
  }
  return &t->access();
}

// Options from the token/value list; returns the first index after the fixed arguments.
lib::TextureOptions options(Exec& x, const Instruction& in, int first) {
  lib::TextureOptions o;
  for_tokvals(x, in, first, [&](const std::string& name, int val) {
    const Symbol& s = x.sym(val);
    if (s.type.base == BaseType::String) {
      o.apply(name, sval(x, val));
    } else if (s.type.base == BaseType::Float) {
      if (name == "channel") o.first_channel = static_cast<int>(x.d(val)[0]);
      else o.apply(name, farg(x, val));
    }
  });
  return o;
}

// Derivative arrays of a float symbol times du / dv (filter footprint).
void footprint(Exec& x, int sym, float* ddx, float* ddy) {
  if (!x.v(sym)) {
    std::fill(ddx, ddx + x.n, 0.0f);
    std::fill(ddy, ddy + x.n, 0.0f);
    return;
  }
  deriv_u(x, x.d(sym), ddx);
  deriv_v(x, x.d(sym), ddy);
  const float* du = grid_du(x);
  const float* dv = grid_dv(x);
  for (int i = 0; i < x.n; ++i) {
    ddx[i] *= du[i];
    ddy[i] *= dv[i];
  }
}

void fill_zero(Exec& x, int d) {
  View dv = view(x, d);
  int nc = x.sym(d).type.ncomp();
  for_points(x, dv.vs != 0, [&](int i) { for (int c = 0; c < nc; ++c) dv.fr(i, c) = 0.0f; });
}

// The debugger's footprint of a four-corner lookup: the corners' mean and bounding box.
void log_quad(Exec& x, const std::string& name, const lib::TextureOptions& o, const lib::FloatArg* st) {
  std::vector<float> buf(static_cast<std::size_t>(x.n) * 5, 0.0f);
  float *cs = buf.data(), *ct = cs + x.n, *ws = ct + x.n, *wt = ws + x.n, *zero = wt + x.n;
  for (int i = 0; i < x.n; ++i) {
    float smin = st[0][i], smax = smin, tmin = st[1][i], tmax = tmin;
    for (int k = 0; k < 4; ++k) {
      smin = std::min(smin, st[2 * k][i]);
      smax = std::max(smax, st[2 * k][i]);
      tmin = std::min(tmin, st[2 * k + 1][i]);
      tmax = std::max(tmax, st[2 * k + 1][i]);
      cs[i] += 0.25f * st[2 * k][i];
      ct[i] += 0.25f * st[2 * k + 1][i];
    }
    ws[i] = smax - smin;
    wt[i] = tmax - tmin;
  }
  log_lookup(x, "texture", name, {{cs, 1}, {ct, 1}, {ws, 1}, {zero, 1}, {zero, 1}, {wt, 1}, o.swidth, o.twidth});
}

// The debugger's footprint of an environment lookup: the direction's lat-long coordinates (z up,
// texture_access.h) and their differences across the derivatives.
void log_environment(Exec& x, const std::string& name, const lib::TextureOptions& o, const lib::TripleArg& R,
                     const lib::TripleArg& dx, const lib::TripleArg& dy) {
  std::vector<float> buf(static_cast<std::size_t>(x.n) * 6, 0.0f);
  float* f[6];
  for (int k = 0; k < 6; ++k) f[k] = buf.data() + k * x.n;
  auto latlong = [](float a, float b, float c, float& s, float& t) {
    const float len = std::sqrt(a * a + b * b + c * c);
    s = 0.5f + std::atan2(b, a) / (2.0f * static_cast<float>(M_PI));
    t = len > 0.0f ? std::acos(std::clamp(c / len, -1.0f, 1.0f)) / static_cast<float>(M_PI) : 0.5f;
  };
  for (int i = 0; i < x.n; ++i) {
    float s, t, s1, t1, s2, t2;
    latlong(R.x[i], R.y[i], R.z[i], s, t);
    latlong(R.x[i] + dx.x[i], R.y[i] + dx.y[i], R.z[i] + dx.z[i], s1, t1);
    latlong(R.x[i] + dy.x[i], R.y[i] + dy.y[i], R.z[i] + dy.z[i], s2, t2);
    auto wrap = [](float d) { return d - std::round(d); };  // s wraps around the seam
    f[0][i] = s;
    f[1][i] = t;
    f[2][i] = wrap(s1 - s);
    f[3][i] = t1 - t;
    f[4][i] = wrap(s2 - s);
    f[5][i] = t2 - t;
  }
  log_lookup(x, "environment", name,
             {{f[0], 1}, {f[1], 1}, {f[2], 1}, {f[3], 1}, {f[4], 1}, {f[5], 1}, o.swidth, o.twidth});
}

// The debugger's footprint of a shadow-map lookup: P projected into the map (its
// worldtoscreen matrix), the derivatives' ends likewise. Nothing is logged for a map without one.
void log_shadow(Exec& x, const std::string& name, const lib::TextureOptions& o, const lib::TripleArg& P,
                const lib::TripleArg& dx, const lib::TripleArg& dy, const M44& c2w) {
  lib::TextureInfoValue v;
  lib::TextureAccess& ta = x.ctx->services->textures()->access();
  if (ta.resolve(name).empty() || !ta.textureinfo(name, "projectionmatrix", c2w, &v)) return;
  std::vector<float> buf(static_cast<std::size_t>(x.n) * 6, 0.0f);
  float* f[6];
  for (int k = 0; k < 6; ++k) f[k] = buf.data() + k * x.n;
  auto map_st = [&](float a, float b, float c, float& s, float& t) {
    Imath::V3f scr;
    v.matrix.multVecMatrix(Imath::V3f(a, b, c), scr);
    s = 0.5f * (scr.x + 1.0f);
    t = 0.5f * (1.0f - scr.y);
  };
  for (int i = 0; i < x.n; ++i) {
    float s, t, s1, t1, s2, t2;
    map_st(P.x[i], P.y[i], P.z[i], s, t);
    map_st(P.x[i] + dx.x[i], P.y[i] + dx.y[i], P.z[i] + dx.z[i], s1, t1);
    map_st(P.x[i] + dy.x[i], P.y[i] + dy.y[i], P.z[i] + dy.z[i], s2, t2);
    f[0][i] = s;
    f[1][i] = t;
    f[2][i] = s1 - s;
    f[3][i] = t1 - t;
    f[4][i] = s2 - s;
    f[5][i] = t2 - t;
  }
  log_lookup(x, "shadow", name, {{f[0], 1}, {f[1], 1}, {f[2], 1}, {f[3], 1}, {f[4], 1}, {f[5], 1}, o.swidth, o.twidth, false});
}

// The lookup `call(name, mask)` once per distinct name among the active points. A uniform name
// (the usual case) is one call with the grid's mask; a varying one (a light choosing a map per
// point, e.g. shadowpoint's face) is one call per name over the points that hold it.
template <class F>
void for_each_name(Exec& x, int name_sym, int n, bool varying_dst, F&& call) {
  const lib::Mask base = varying_dst ? lmask(x) : nullptr;
  if (!x.v(name_sym) || n <= 1) return call(sval(x, name_sym), base);
  std::vector<std::uint8_t> sub(static_cast<size_t>(n)), done(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    if (done[size_t(i)] || !lib::active(base, i)) continue;
    const std::string& nm = sval(x, name_sym, i);
    for (int j = 0; j < n; ++j) {
      const bool on = j >= i && !done[size_t(j)] && lib::active(base, j) && sval(x, name_sym, j) == nm;
      sub[size_t(j)] = on ? 1 : 0;
      if (on) done[size_t(j)] = 1;
    }
    call(nm, sub.data());
  }
}

template <int FORM>  // 0: (name) uses s,t; 1: (name, s, t); 2: (name, 8 coords)
void k_texture(Exec& x, const Instruction& in) {
  int d = in.args[0];
  lib::TextureAccess* ta = textures(x);
  if (!ta) return fill_zero(x, d);
  int nc = x.sym(d).type.ncomp();
  float* outs[3];
  for (int c = 0; c < nc; ++c) outs[c] = x.d(d) + c * x.cs(d);
  int n = npts(x, d);
  if (FORM == 2) {
    lib::TextureOptions o = options(x, in, 10);
    lib::FloatArg st[8];
    for (int k = 0; k < 8; ++k) st[k] = farg(x, in.args[2 + k]);
    for_each_name(x, in.args[1], n, x.v(d), [&](const std::string& name, lib::Mask m) {
      ta->texture_quad(name, o, st, nc, outs, n, m);
    });
    if (x.ctx->lookups) log_quad(x, sval(x, in.args[1]), o, st);
    return;
  }
  lib::TextureOptions o = options(x, in, FORM == 0 ? 2 : 4);
  ShadingGrid& g = *x.ctx->grid;
  lib::FloatArg s, t;
  float* tmp[4];
  for (int k = 0; k < 4; ++k) tmp[k] = x.scratch(kScratchTexCoords + k, x.stride);
  if (FORM == 0) {
    s = {g.comp(Global::s, 0), 1};
    t = {g.comp(Global::t, 0), 1};
    // footprint from the grid's s,t
    const float* sp = g.comp(Global::s, 0);
    const float* tp = g.comp(Global::t, 0);
    deriv_u(x, sp, tmp[0]);
    deriv_u(x, tp, tmp[1]);
    deriv_v(x, sp, tmp[2]);
    deriv_v(x, tp, tmp[3]);
    const float* du = grid_du(x);
    const float* dv = grid_dv(x);
    for (int i = 0; i < x.n; ++i) {
      tmp[0][i] *= du[i];
      tmp[1][i] *= du[i];
      tmp[2][i] *= dv[i];
      tmp[3][i] *= dv[i];
    }
  } else {
    s = farg(x, in.args[2]);
    t = farg(x, in.args[3]);
    footprint(x, in.args[2], tmp[0], tmp[2]);
    footprint(x, in.args[3], tmp[1], tmp[3]);
  }
  int fs = n > 1 ? 1 : 0;
  for_each_name(x, in.args[1], n, x.v(d), [&](const std::string& name, lib::Mask m) {
    ta->texture(name, o, s, t, {tmp[0], fs}, {tmp[1], fs}, {tmp[2], fs}, {tmp[3], fs}, nc, outs, n, m);
  });
  if (x.ctx->lookups)
    log_lookup(x, "texture", sval(x, in.args[1]), {s, t, {tmp[0], fs}, {tmp[1], fs}, {tmp[2], fs}, {tmp[3], fs}, o.swidth, o.twidth});
}

void triple_footprint(Exec& x, int sym, float** ddx, float** ddy) {
  for (int c = 0; c < 3; ++c) {
    ddx[c] = x.scratch(kScratchFootprintX + c, x.stride);
    ddy[c] = x.scratch(kScratchFootprintY + c, x.stride);
    if (!x.v(sym)) {
      std::fill(ddx[c], ddx[c] + x.n, 0.0f);
      std::fill(ddy[c], ddy[c] + x.n, 0.0f);
      continue;
    }
    deriv_u(x, x.d(sym) + c * x.cs(sym), ddx[c]);
    deriv_v(x, x.d(sym) + c * x.cs(sym), ddy[c]);
    const float* du = grid_du(x);
    const float* dv = grid_dv(x);
    for (int i = 0; i < x.n; ++i) {
      ddx[c][i] *= du[i];
      ddy[c][i] *= dv[i];
    }
  }
}

template <bool QUAD>
void k_environment(Exec& x, const Instruction& in) {
  int d = in.args[0];
  lib::TextureAccess* ta = textures(x);
  if (!ta) return fill_zero(x, d);
  int nc = x.sym(d).type.ncomp();
  float* outs[3];
  for (int c = 0; c < nc; ++c) outs[c] = x.d(d) + c * x.cs(d);
  int n = npts(x, d);
  if (QUAD) {
    lib::TripleArg r4[4];
    for (int k = 0; k < 4; ++k) r4[k] = targ(x, in.args[2 + k]);
    const lib::TextureOptions o = options(x, in, 6);
    for_each_name(x, in.args[1], n, x.v(d), [&](const std::string& name, lib::Mask m) {
      ta->environment_quad(name, o, r4, nc, outs, n, m);
    });
    return;
  }
  float *ddx[3], *ddy[3];
  triple_footprint(x, in.args[2], ddx, ddy);
  int fs = n > 1 ? 1 : 0;
  lib::TripleArg dx{{ddx[0], fs}, {ddx[1], fs}, {ddx[2], fs}}, dy{{ddy[0], fs}, {ddy[1], fs}, {ddy[2], fs}};
  const lib::TextureOptions o = options(x, in, 3);
  for_each_name(x, in.args[1], n, x.v(d), [&](const std::string& name, lib::Mask m) {
    ta->environment(name, o, targ(x, in.args[2]), dx, dy, nc, outs, n, m);
  });
  if (x.ctx->lookups) log_environment(x, sval(x, in.args[1]), options(x, in, 3), targ(x, in.args[2]), dx, dy);
}

M44 current_to_world(Exec& x) {
  M44 w;
  space_to_current(x, "world", w);  // world -> current
  return w.inverse();
}

template <bool QUAD>
void k_shadow(Exec& x, const Instruction& in) {
  int d = in.args[0];
  if (sval(x, in.args[1]) == "raytrace") return k_shadow_raytrace(x, in, QUAD ? 6 : 3);
  lib::TextureAccess* ta = textures(x);
  if (!ta) return fill_zero(x, d);
  int n = npts(x, d);
  M44 c2w = current_to_world(x);
  if (QUAD) {
    lib::TripleArg p4[4];
    for (int k = 0; k < 4; ++k) p4[k] = targ(x, in.args[2 + k]);
    const lib::TextureOptions o = options(x, in, 6);
    for_each_name(x, in.args[1], n, x.v(d), [&](const std::string& name, lib::Mask m) {
      ta->shadow_quad(name, o, p4, c2w, x.d(d), n, m);
    });
    return;
  }
  float *ddx[3], *ddy[3];
  triple_footprint(x, in.args[2], ddx, ddy);
  int fs = n > 1 ? 1 : 0;
  lib::TripleArg dx{{ddx[0], fs}, {ddx[1], fs}, {ddx[2], fs}}, dy{{ddy[0], fs}, {ddy[1], fs}, {ddy[2], fs}};
  const lib::TextureOptions o = options(x, in, 3);
  for_each_name(x, in.args[1], n, x.v(d), [&](const std::string& name, lib::Mask m) {
    ta->shadow(name, o, targ(x, in.args[2]), dx, dy, c2w, x.d(d), n, m);
  });
  if (x.ctx->lookups) log_shadow(x, sval(x, in.args[1]), options(x, in, 3), targ(x, in.args[2]), dx, dy, c2w);
}

void k_textureinfo(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]);
  lib::TextureAccess* ta = textures(x);
  bool ok = false;
  if (ta) {
    lib::TextureInfoValue v;
    if (ta->textureinfo(sval(x, in.args[1]), sval(x, in.args[2]), current_to_world(x), &v)) {
      int out = in.args[3];
      const Symbol& o = x.sym(out);
      View ov = view(x, out);
      using T = lib::TextureInfoValue::Type;
      if (v.type == T::String && o.type.base == BaseType::String && !o.type.is_array()) {
        for (auto& s : x.str[out]) s = v.string;
        ok = true;
      } else if ((v.type == T::Float || v.type == T::FloatArray) && o.type.base == BaseType::Float &&
                 o.type.elements() == static_cast<int>(v.floats.size())) {
        for_points(x, ov.vs != 0, [&](int i) { for (std::size_t k = 0; k < v.floats.size(); ++k) ov.fr(i, static_cast<int>(k)) = v.floats[k]; });
        ok = true;
      } else if (v.type == T::Matrix && o.type.base == BaseType::Matrix && !o.type.is_array()) {
        for_points(x, ov.vs != 0, [&](int i) { ov.set_m(i, v.matrix); });
        ok = true;
      }
    }
  }
  for_points(x, d.vs != 0, [&](int i) { d.fr(i) = ok ? 1.0f : 0.0f; });
}

// ---- point clouds: bake3d appends "x y z nx ny nz name=v..." records, texture3d reads the
// nearest record's channels.
struct Cloud {
  std::vector<V3> pos;
  std::vector<std::map<std::string, std::vector<float>>> vals;
};
std::mutex g_cloud_mutex;
std::map<std::string, Cloud> g_clouds;

void k_bake3d(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), P = view(x, in.args[3]), N = view(x, in.args[4]);
  std::string file = sval(x, in.args[1]);
  std::ostringstream out;
  std::lock_guard<std::mutex> lock(g_cloud_mutex);
  Cloud& cl = g_clouds[file];
  for_points(x, true, [&](int i) {
    V3 p = P.t(i), nn = N.t(i);
    out << p.x << ' ' << p.y << ' ' << p.z << ' ' << nn.x << ' ' << nn.y << ' ' << nn.z;
    std::map<std::string, std::vector<float>> rec;
    for_tokvals(x, in, 5, [&](const std::string& name, int val) {
      const Symbol& s = x.sym(val);
      if (s.type.base == BaseType::String || s.type.is_array()) return;
      View v = view(x, val);
      std::vector<float> f;
      for (int c = 0; c < s.type.ncomp(); ++c) f.push_back(v.f(i, c));
      out << ' ' << name << '=';
      for (std::size_t k = 0; k < f.size(); ++k) out << (k ? "," : "") << f[k];
      rec[name] = std::move(f);
    });
    out << '\n';
    cl.pos.push_back(p);
    cl.vals.push_back(std::move(rec));
  });
  std::ofstream f(file, std::ios::app);
  bool ok = static_cast<bool>(f);
  if (ok) f << out.str();
  else report_once(x, "bake3d: cannot write '" + file + "'");
  for_points(x, d.vs != 0, [&](int i) { d.fr(i) = ok ? 1.0f : 0.0f; });
}

// bake(file, s, t, value): the active points' samples go to the renderer's bake maps
// (TextureAccess::bakes), written as a texture when the frame ends.
void k_bake(Exec& x, const Instruction& in) {
  lib::TextureAccess* ta = textures(x);
  if (!ta) return;  // reported once by textures()
  const std::string& file = sval(x, in.args[0]);
  int n = x.n, nc = x.sym(in.args[3]).type.ncomp();
  std::vector<float> broadcast[5];
  auto arr = [&](int sym, int c, std::vector<float>& buf) -> const float* {
    if (x.v(sym)) return x.d(sym) + c * x.cs(sym);
    buf.assign(static_cast<std::size_t>(n), x.d(sym)[c]);
    return buf.data();
  };
  const float* s = arr(in.args[1], 0, broadcast[0]);
  const float* t = arr(in.args[2], 0, broadcast[1]);
  const float* v[3] = {nullptr, nullptr, nullptr};
  for (int c = 0; c < nc; ++c) v[c] = arr(in.args[3], c, broadcast[2 + c]);
  if (!ta->bakes().add(file, nc, n, s, t, v, lmask(x)))
    report_once(x, "bake: '" + file + "' was baked with values of another type in this frame");
}

void k_texture3d(Exec& x, const Instruction& in) {
  View d = view(x, in.args[0]), P = view(x, in.args[2]);
  std::string file = sval(x, in.args[1]);
  std::lock_guard<std::mutex> lock(g_cloud_mutex);
  auto it = g_clouds.find(file);
  if (it == g_clouds.end()) {
    std::ifstream f(file);
    if (!f) {
      report_once(x, "texture3d: cannot read '" + file + "'");
      for_points(x, d.vs != 0, [&](int i) { d.fr(i) = 0.0f; });
      return;
    }
    Cloud cl;
    std::string line;
    int count = 0;
    while (std::getline(f, line) && count++ < 4000000) {
      std::istringstream ls(line);
      V3 p, nn;
      if (!(ls >> p.x >> p.y >> p.z >> nn.x >> nn.y >> nn.z)) continue;
      std::map<std::string, std::vector<float>> rec;
      std::string kv;
      while (ls >> kv) {
        auto eq = kv.find('=');
        if (eq == std::string::npos) continue;
        std::vector<float> vals;
        std::istringstream vs(kv.substr(eq + 1));
        std::string num;
        while (std::getline(vs, num, ',')) vals.push_back(std::strtof(num.c_str(), nullptr));
        rec[kv.substr(0, eq)] = vals;
      }
      cl.pos.push_back(p);
      cl.vals.push_back(std::move(rec));
    }
    it = g_clouds.emplace(file, std::move(cl)).first;
  }
  const Cloud& cl = it->second;
  for_points(x, d.vs != 0, [&](int i) {
    if (cl.pos.empty()) {
      d.fr(i) = 0.0f;
      return;
    }
    V3 p = P.t(i);
    std::size_t best = 0;
    float bd = 1e30f;
    for (std::size_t k = 0; k < cl.pos.size(); ++k) {
      float dd = (cl.pos[k] - p).length2();
      if (dd < bd) {
        bd = dd;
        best = k;
      }
    }
    bool all = true;
    for_tokvals(x, in, 4, [&](const std::string& name, int val) {
      auto f = cl.vals[best].find(name);
      if (f == cl.vals[best].end()) {
        all = false;
        return;
      }
      View o = view(x, val);
      int nc = x.sym(val).type.ncomp();
      for (int c = 0; c < nc && c < static_cast<int>(f->second.size()); ++c)
        if (o.vs || i == 0) o.fr(i, c) = f->second[c];
    });
    d.fr(i) = all ? 1.0f : 0.0f;
  });
}

}  // namespace

void register_texture_builtins() {
  register_builtin("texture_fsV", &k_texture<0>);
  register_builtin("texture_fsffV", &k_texture<1>);
  register_builtin("texture_fsffffffffV", &k_texture<2>);
  register_builtin("texture_csV", &k_texture<0>);
  register_builtin("texture_csffV", &k_texture<1>);
  register_builtin("texture_csffffffffV", &k_texture<2>);
  register_builtin("environment_fspV", &k_environment<false>);
  register_builtin("environment_fsppppV", &k_environment<true>);
  register_builtin("environment_cspV", &k_environment<false>);
  register_builtin("environment_csppppV", &k_environment<true>);
  register_builtin("shadow_fspV", &k_shadow<false>);
  register_builtin("shadow_fsppppV", &k_shadow<true>);
  register_builtin("textureinfo_fssOa", &k_textureinfo);
  register_builtin("bake3d_fsspnV", &k_bake3d);
  for (const char* id : {"bake_xsfff", "bake_xsffc", "bake_xsffp", "bake_xsffv", "bake_xsffn"})
    register_builtin(id, &k_bake);
  register_builtin("texture3d_fspnV", &k_texture3d);
}

}  // namespace slander::detail
