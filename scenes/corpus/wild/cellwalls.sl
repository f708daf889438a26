/* cellwalls: Worley cells (voronoi_f1f2_3d from noises.h) with dark walls between cells. */
#include "noises.h"
surface cellwalls(float freq = 6, jitter = 1, wall = 0.08; color wallcolor = 0.05)
{
    float f1, f2;
    point p1, p2;
    voronoi_f1f2_3d(transform("shader", P) * freq, jitter, f1, p1, f2, p2);
    color cell = color cellnoise(p1);
    float w = smoothstep(0, wall, f2 - f1);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * mix(wallcolor, cell, w) * diffuse(Nf);
}
