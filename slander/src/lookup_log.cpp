// Filling the debugger's LookupLog (see lookup_log.h).
#include "lookup_log.h"

#include <algorithm>
#include <cmath>

#include "builtins_common.h"
#include "lib/texture_access.h"

namespace slander::detail {

namespace {

// log2 of the minor axis (in texels) of the ellipse the footprint's two derivative vectors span,
// the aspect limited to 32 (OIIO's anisotropic filter), clamped to the map's levels.
float mip_level(float dsdx, float dtdx, float dsdy, float dtdy, int xres, int yres) {
  if (xres <= 0 || yres <= 0) return 0.0f;
  const double a = double(dsdx) * xres, b = double(dsdy) * xres, c = double(dtdx) * yres, d = double(dtdy) * yres;
  const double sum = a * a + b * b + c * c + d * d, det = a * d - b * c;
  const double root = std::sqrt(std::max(0.0, sum * sum - 4.0 * det * det));
  const double major = std::sqrt(0.5 * (sum + root));
  double minor = std::sqrt(std::max(0.0, 0.5 * (sum - root)));
  minor = std::max(minor, major / 32.0);
  const int levels = 1 + static_cast<int>(std::floor(std::log2(double(std::max(xres, yres)))));
  if (minor <= 1.0) return 0.0f;
  return static_cast<float>(std::min<double>(std::log2(minor), levels - 1));
}

}  // namespace

void log_lookup(Exec& x, const char* call, const std::string& map, const Footprint& f) {
  LookupLog* log = x.ctx ? x.ctx->lookups : nullptr;
  if (!log) return;
  LookupLog::Entry* e = nullptr;
  for (auto& it : log->entries)
    if (it.pc == x.pc) e = &it;
  if (!e) {
    log->entries.emplace_back();
    e = &log->entries.back();
    e->pc = x.pc;
    e->call = call;
  }
  const auto n = static_cast<std::size_t>(x.n);
  for (auto& fl : e->field) fl.assign(n, 0.0f);
  e->ran.assign(n, 0);
  int res[2] = {0, 0};
  RendererServices* sv = x.ctx->services;
  if (Textures* t = sv ? sv->textures() : nullptr) {
    lib::TextureInfoValue v;
    if (!t->access().resolve(map).empty() && t->access().textureinfo(map, "resolution", Imath::M44f(), &v) &&
        v.floats.size() == 2) {
      res[0] = static_cast<int>(v.floats[0]);
      res[1] = static_cast<int>(v.floats[1]);
    }
  }
  for (int i = 0; i < x.n; ++i) {
    if (!x.active(i)) continue;
    const float dsdx = f.dsdx[i] * f.swidth, dsdy = f.dsdy[i] * f.swidth;
    const float dtdx = f.dtdx[i] * f.twidth, dtdy = f.dtdy[i] * f.twidth;
    e->ran[i] = 1;
    e->field[0][i] = f.s[i];
    e->field[1][i] = f.t[i];
    e->field[2][i] = std::abs(dsdx) + std::abs(dsdy);
    e->field[3][i] = std::abs(dtdx) + std::abs(dtdy);
    e->field[4][i] = !f.mip ? 0.0f : mip_level(dsdx, dtdx, dsdy, dtdy, res[0], res[1]);
  }
}

}  // namespace slander::detail
