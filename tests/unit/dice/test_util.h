// Helpers for the dice unit tests: build primitives directly and dice them at chosen sizes.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dice/camera.h"
#include "dice/grid.h"
#include "dice/scene_builder.h"
#include "ribparse/parser.h"
#include "surface.h"

namespace dice::test {

inline std::shared_ptr<detail::PrimitiveInfo> info(const M44& to_camera = M44(),
                                                   std::shared_ptr<const Attributes> a = nullptr) {
  ribparse::ParamList empty;
  if (!a) a = std::make_shared<Attributes>();
  return detail::make_info(empty, to_camera, std::move(a));
}

inline std::vector<PrimitivePtr> quadric(const detail::QuadricParams& q, const M44& m = M44()) {
  std::vector<PrimitivePtr> out;
  uint64_t seq = 0;
  detail::build_quadric(q, info(m), 0, seq, out);
  return out;
}

inline Grid dice_at(const Primitive& p, int nu, int nv) {
  Camera cam;
  DiceSettings s;
  s.camera = &cam;
  DiceEstimate e;
  e.nu = nu, e.nv = nv, e.diceable = true;
  Grid g;
  p.dice(s, e, g);
  return g;
}

// Splits primitives until only surface pieces remain (the leaves a render would dice).
inline std::vector<PrimitivePtr> leaves(std::vector<PrimitivePtr> work) {
  std::vector<PrimitivePtr> out;
  while (!work.empty()) {
    PrimitivePtr p = std::move(work.back());
    work.pop_back();
    if (dynamic_cast<const detail::SurfacePiece*>(p.get())) {
      out.push_back(std::move(p));
      continue;
    }
    p->split(DiceEstimate{}, work);
  }
  return out;
}

// RIB text through the real parser into SceneBuilder: every frame's Scene and the messages.
struct Built {
  std::vector<Scene> scenes;
  ribparse::CollectingSink sink;
  bool ok = false;  // the parse succeeded
};

inline std::unique_ptr<Built> build(const std::string& rib,
                                    const std::function<void(SceneBuilder&)>& configure = {}) {
  auto b = std::make_unique<Built>();
  SceneBuilder builder(b->sink, [&](Scene& s) { b->scenes.push_back(std::move(s)); });
  if (configure) configure(builder);
  b->ok = ribparse::parse_string(rib, "test.rib", builder, b->sink);
  return b;
}

}  // namespace dice::test
