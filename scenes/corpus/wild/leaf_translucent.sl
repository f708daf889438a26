/* leaf_translucent: a thin leaf lit from both sides (MaterialThinPlastic). */
#include "material.h"
surface leaf_translucent(float Ka = 1, Kd = 0.6, Kt = 0.4, Ks = 0.2, roughness = 0.2)
{
    normal Nf = faceforward(normalize(N), I);
    float veins = smoothstep(0.01, 0.03, abs(s - 0.5 - 0.1 * sin(t * 20)));
    color base = mix(color(0.3, 0.5, 0.1), Cs, veins);
    Oi = Os;
    Ci = Oi * MaterialThinPlastic(Nf, -normalize(I), base, Ka, Kd, Kt, Ks, roughness);
}
