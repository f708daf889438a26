/*
 * blue_marble: veined stone through a colour spline indexed by turbulence-perturbed stripes.
 * Exercises: spline with an explicit basis name, colour arithmetic, header turbulence().
 */
#include "noises.h"

surface
blue_marble(
    float Ka = 1, Kd = .8, Ks = .4, roughness = .05;
    float txtscale = 1;
    float veining = 2.5;
    color specularcolor = 1;)
{
    point PP = transform("shader", P) * txtscale;
    float fw = filterwidthp(PP);
    float t0 = turbulence(PP, fw, 6, 2, 0.5);
    float x = 0.5 + 0.5 * sin((zcomp(PP) + veining * t0) * PI);
    color Ct = spline("catmull-rom", x,
                      color(.25, .25, .35), color(.25, .25, .35),
                      color(.20, .20, .30), color(.20, .30, .65),
                      color(.20, .30, .65), color(.25, .25, .35),
                      color(.15, .15, .26), color(.15, .15, .26));

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) +
               specularcolor * Ks * specular(Nf, V, roughness));
}
