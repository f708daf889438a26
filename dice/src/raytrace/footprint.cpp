// Ray-cone footprints at hits (see footprint.h).
#include "footprint.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "slander/builtin_rows.h"
#include "slander/opcodes.h"

namespace dice::detail {

namespace {

void bilinear(float a, float b, float w[4]) {
  w[0] = (1 - a) * (1 - b), w[1] = a * (1 - b), w[2] = a * b, w[3] = (1 - a) * b;
}

// What a program's derivative-taking calls are: `other` any but shadow(); `shadow_names` the
// symbols naming the maps of its shadow() calls (a "raytrace" shadow takes none).
struct DerivUse {
  bool other = false;
  std::vector<int> shadow_names;
};

const DerivUse& program_derivatives(const slander::Program& p) {
  thread_local std::unordered_map<const slander::Program*, DerivUse> cache;
  auto it = cache.find(&p);
  if (it != cache.end()) return it->second;
  const auto& rows = slander::builtin_rows();
  DerivUse use;
  for (const slander::Instruction& in : p.code()) {
    if (in.op != slander::Op::op_call || in.builtin < 0 || size_t(in.builtin) >= rows.size()) continue;
    const slander::BuiltinRow& row = rows[size_t(in.builtin)];
    if (!(row.flags & slander::BF_DERIV)) continue;
    if (row.name == "shadow" && in.args.size() > 1) use.shadow_names.push_back(in.args[1]);
    else use.other = true;
  }
  if (cache.size() > 4096) cache.clear();
  return cache[&p] = std::move(use);
}

// The string a call's map operand has in this instance: a constant's, or a parameter's (the
// instance's value, else its default); null when it is computed.
const std::string* map_name(const slander::ShaderInstance& inst, int sym) {
  const auto& syms = inst.program->symbols();
  if (sym < 0 || size_t(sym) >= syms.size()) return nullptr;
  const slander::Symbol& s = syms[size_t(sym)];
  if (s.kind == slander::SymKind::Const) return s.strings.empty() ? nullptr : &s.strings[0];
  if (s.kind != slander::SymKind::Param || s.type.base != slander::BaseType::String) return nullptr;
  if (const slander::ParamValue* v = inst.find_param(s.name)) return v->strings.empty() ? nullptr : &v->strings[0];
  if (s.init_begin >= 0) return nullptr;  // a default computed by code
  return s.strings.empty() ? nullptr : &s.strings[0];
}

bool instance_derivatives(const slander::ShaderInstance* inst) {
  if (!inst || !inst->program) return false;
  const DerivUse& use = program_derivatives(*inst->program);
  if (use.other) return true;
  for (int sym : use.shadow_names) {
    const std::string* name = map_name(*inst, sym);
    if (!name || *name != "raytrace") return true;
  }
  return false;
}

}  // namespace

bool needs_derivatives(const slander::ShaderGroup& group) {
  if (instance_derivatives(group.surface)) return true;
  for (const slander::ShaderInstance* l : group.lights)
    if (instance_derivatives(l)) return true;
  return false;
}

void footprint_stencil(const RayScene& scene, const RayHit& hit, const V3& dir, float W, RayHit q[4]) {
  for (int k = 0; k < 4; ++k) q[k] = hit;
  if (!(W > 0) || !std::isfinite(W)) return;
  const Grid& g = scene.grid(hit.grid).grid;
  const V3 p0 = g.P.get(hit.idx[0]), p1 = g.P.get(hit.idx[1]), p2 = g.P.get(hit.idx[2]), p3 = g.P.get(hit.idx[3]);
  // Embree's (u, v) on the quad from the corner weights (ray_scene.cpp's corner_weights).
  float u, v;
  if (hit.w[2] == 0.0f) u = hit.w[1], v = hit.w[3];
  else u = 1.0f - hit.w[3], v = 1.0f - hit.w[1];
  // The bilinear patch's tangents at (u, v) and its normal.
  const V3 eu = (p1 - p0) * (1 - v) + (p2 - p3) * v;
  const V3 ev = (p3 - p0) * (1 - u) + (p2 - p1) * u;
  V3 n = eu.cross(ev);
  const float nl = n.length();
  if (!(nl > 0) || !std::isfinite(nl)) return;
  n /= nl;
  const float dl = dir.length();
  if (!(dl > 0)) return;
  const V3 d = dir / dl;
  const float cosine = std::abs(d.dot(n));
  V3 a = d - n * d.dot(n);
  a = a.length() > 1e-4f ? a.normalized() : eu.normalized();
  const V3 b = n.cross(a);
  const V3 X = a * (W / std::max(cosine, 0.05f)), Y = b * W;
  // Quad parameter offsets whose surface offsets are X and Y (least squares on eu, ev).
  const double A = eu.dot(eu), B = eu.dot(ev), C = ev.dot(ev), det = A * C - B * B;
  if (!(det > 0)) return;
  auto solve = [&](const V3& T, float& da, float& db) {
    const double r1 = eu.dot(T), r2 = ev.dot(T);
    da = float(std::clamp((C * r1 - B * r2) / det, -64.0, 64.0));
    db = float(std::clamp((A * r2 - B * r1) / det, -64.0, 64.0));
  };
  float dax, dbx, day, dby;
  solve(X, dax, dbx);
  solve(Y, day, dby);
  float w0[4];
  bilinear(u, v, w0);
  const float offs[4][2] = {{0, 0}, {dax, dbx}, {day, dby}, {dax + day, dbx + dby}};
  for (int k = 1; k < 4; ++k) {
    float wk[4];
    bilinear(u + offs[k][0], v + offs[k][1], wk);
    for (int c = 0; c < 4; ++c) q[k].w[c] = hit.w[c] + wk[c] - w0[c];
  }
}

}  // namespace dice::detail
