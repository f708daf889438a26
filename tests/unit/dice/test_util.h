// Helpers for the dice unit tests: build primitives directly and dice them at chosen sizes.
#pragma once

#include <memory>
#include <vector>

#include "dice/camera.h"
#include "dice/grid.h"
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

}  // namespace dice::test
