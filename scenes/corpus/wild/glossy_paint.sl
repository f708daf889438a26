/* glossy_paint: car-paint style sharp highlights from LocIllumGlossy. */
#include "locillum.h"
surface glossy_paint(float Ka = 1, Kd = 0.6, Ks = 1, roughness = 0.1, sharpness = 0.8)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * (Cs * (Ka * ambient() + Kd * diffuse(Nf)) +
               Ks * LocIllumGlossy(Nf, -normalize(I), roughness, sharpness));
}
