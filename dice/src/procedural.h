// Internal: RiProcedural (procedural.cpp).
//
//   Procedural request --> ProceduralPrimitive (bound, captured graphics state)
//   first split (when a bucket reaches its bound) --> a fresh SceneBuilder started inside the
//   world with the captured state parses the archive / the program's output --> its primitives
//   become the procedural's children (same object: picking names the Procedural request)
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dice/scene.h"

namespace dice {

// What a procedural's contents start from (the state at the Procedural request).
struct ProceduralState {
  Options options;
  std::shared_ptr<const Attributes> attrs;
  M44 ctm;  // object → world
  M44 world_to_camera;
  std::map<std::string, M44> coordsys;
  std::vector<Light> lights;
  std::string rib_path;
  int depth = 0;  // nesting of procedurals
  bool allow_programs = false;
};

namespace detail {
// Nested procedurals deeper than this are an error.
constexpr int kMaxProceduralDepth = 16;

// Builds the primitive for one Procedural request, or returns null with `error`.
PrimitivePtr make_procedural(std::string name, std::vector<std::string> args, const Box3& bound,
                             std::shared_ptr<const ProceduralState> state, std::string* error);
}  // namespace detail
}  // namespace dice
