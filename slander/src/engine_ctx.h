// What a running shader knows about its surroundings: the grid, the shader instance, the group
// (lights and message-passing partners), the renderer's services, and the engine's light cache.
// Built-ins that need the renderer (spaces, lights, textures, rays, messages) go through here.
#pragma once

#include <Imath/ImathMatrix.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "exec.h"
#include "lookup_log.h"

namespace slander::detail {

// One light's results on one grid (the light shader ran with Ps = the illuminance position).
struct EngineCtx;

struct LightResult {
  const ShaderInstance* light = nullptr;
  std::shared_ptr<EngineCtx> ctx;  // the light run's context
  bool valid = false;
  bool ambient = false;  // no illuminate/solar: contributes to ambient() only
  int area_sample = -1;  // an area light's sample this result is (light->area), else -1
  std::vector<std::uint8_t> sampled;  // an area sample run: the points that have a sample
  std::vector<float> pos;  // the positions it was computed for (3 * n), for cache checks
  // L (light -> surface), Cl, Ol, Ps, P, the unit surface -> light vector, and an area light
  // sample's N: 21 arrays of stride floats.
  AlignedFloats buf;
  int stride = 0;
  std::vector<std::uint8_t> lit;
  std::unique_ptr<Exec> exec;  // the finished light run (for lightsource())
  bool unit_valid = false;     // Lunit holds normalize(-L) of this result (lighting.cpp)
  float* L(int c) { return buf.get() + c * stride; }
  float* Cl(int c) { return buf.get() + (3 + c) * stride; }
  float* Ol(int c) { return buf.get() + (6 + c) * stride; }
  float* Lunit(int c) { return buf.get() + (15 + c) * stride; }
};

struct EngineCtx {
  ShadingEngine* engine = nullptr;
  ShadingGrid* grid = nullptr;
  const ShaderInstance* inst = nullptr;
  const ShaderGroup* group = nullptr;
  RendererServices* services = nullptr;
  DiagnosticSink* sink = nullptr;
  // Lights of the group (cache shared by every illuminance/diffuse/... of this surface run).
  std::vector<LightResult>* lights = nullptr;
  // The light whose illuminance body is running (lightsource()), or -1.
  int current_light = -1;
  // Finished runs of this grid's other shaders, for surface()/displacement()/atmosphere().
  const Exec* finished[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};  // by ShaderType
  // For a light run: the light-private arrays P/L/Cl/Ol and the illuminated points.
  bool is_light = false;
  LightResult* light_out = nullptr;  // a light run writes its L/Cl/Ol here
  std::vector<std::string> reported;  // faults reported once per message (or site)
  std::uint32_t ray_calls = 0;        // ray calls of this run so far (seeds their samples)
  LookupLog* lookups = nullptr;       // the debugger's record of texture lookups (lookup_log.h)
};

// "space" -> matrix mapping its points to current. false (and a one-time report) if unknown.
bool space_to_current(Exec& x, std::string_view space, Imath::M44f& m);
// Reports a runtime warning once per distinct text (texture missing, unknown space ...) in a
// run; per_site: once per text and instruction (each call site reports its own).
void report_once(Exec& x, const std::string& message, bool per_site = false);

// Lights (lighting.cpp): the cached result of light `li` for positions P (SoA pointers with
// component step), running it if needed.
LightResult* light_result(Exec& x, int li, const float* px, const float* py, const float* pz, int pstep_v);
int light_count(const Exec& x);
// light_result in two halves, for the debugger (which runs the light under its hook between
// them): whether light li's cached result is for these positions; begin: the light's arrays and
// its Exec prepared at its first instruction (null: not a light shader); end: after its run
// (ok = it ran to its end), the result cached as light_result caches it.
bool light_cached(const Exec& x, int li, const float* px, const float* py, const float* pz, int pstep_v);
LightResult* begin_light_run(Exec& x, int li, const float* px, const float* py, const float* pz, int pstep_v);
void end_light_run(Exec& x, LightResult& lr, bool ok);

// The light shader the next advance of x would run (a light query not answered by the cache):
// before the instruction at x.pc (an illuminance or a light-summing built-in), or (block_end)
// at the end of an illuminance body, where the loop moves on to its next light. `light` -1:
// none. Predicts exactly the lights light_result would run, in the same order.
struct PendingLight {
  int light = -1;
  const float* pos[3] = {nullptr, nullptr, nullptr};
  int pstep_v = 1;
};
PendingLight pending_light(Exec& x, bool block_end);

}  // namespace slander::detail
