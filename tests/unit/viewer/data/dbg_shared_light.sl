// A point light whose falloff is the shared header's function.
#include "dbg_shared.h"
light dbg_shared_light(float intensity = 4; point from = point "shader" (0, 0, 0)) {
  illuminate(from) {
    Cl = intensity * dbg_fade(length(L));
  }
}
