/* aniso_brushed: brushed metal with LocIllumWardAnisotropic along dPdu (locillum.h). */
#include "locillum.h"
surface aniso_brushed(float Ka = 0.1, Kd = 0.1, Ks = 1, xroughness = 0.15, yroughness = 0.5)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    vector xdir = normalize(dPdu);
    Oi = Os;
    Ci = Oi * (Cs * (Ka * ambient() + Kd * diffuse(Nf)) +
               Ks * LocIllumWardAnisotropic(Nf, V, xdir, xroughness, yroughness));
}
