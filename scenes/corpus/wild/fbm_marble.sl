/* fbm_marble: veined marble from the standard noises.h, its octave loop called under a
   varying condition (uniform counters keep the SIMD meaning). */
#include "noises.h"
surface fbm_marble(float Ka = 1, Kd = 0.7, Ks = 0.4, roughness = 0.1;
                   float veinfreq = 4; uniform float octaves = 6;
                   color veincolor = color(0.2, 0.15, 0.1))
{
    normal Nf = faceforward(normalize(N), I);
    point PP = transform("shader", P);
    float fw = filterwidthp(PP);
    float turb = 0;
    if (zcomp(PP) > -1000)
        turb = turbulence(PP * veinfreq, fw * veinfreq, octaves, 2, 0.5);
    float vein = smoothstep(0.2, 0.6, abs(sin(xcomp(PP) * veinfreq + 4 * turb)));
    color Cm = mix(veincolor, Cs, vein);
    Oi = Os;
    Ci = Oi * (Cm * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, -normalize(I), roughness));
}
