// Diffuse, faded with distance by the shared header's function.
#include "dbg_shared.h"
surface dbg_shared_surf(float Kd = 0.8) {
  normal Nf = faceforward(normalize(N), I);
  color sum = 0;
  illuminance(P, Nf, PI / 2) {
    sum += Cl * (normalize(L) . Nf);
  }
  Ci = Cs * Kd * sum * dbg_fade(length(I) - 4);
  Oi = Os;
}
