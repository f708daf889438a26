/*
 * oak: wood with rings, noise-wobbled trunk axis, and pores that are darker in the late wood.
 * Exercises: vector noise, nested function calls, mod/smoothstep, varying mix, pow.
 */
#include "noises.h"

surface
oak(
    float Ka = 1, Kd = .8, Ks = .3, roughness = .1;
    float ringfreq = 8, ringnoise = .02, ringnoisefreq = 1;
    float grainfreq = 25;
    color lightwood = color(0.69, 0.44, 0.25);
    color darkwood = color(0.35, 0.22, 0.08);)
{
    point PP = transform("shader", P);
    point PQ = PP + ringnoise * vsnoise(PP * ringnoisefreq);
    float r = sqrt(xcomp(PQ) * xcomp(PQ) + ycomp(PQ) * ycomp(PQ));
    float ring = repeat(r, ringfreq);
    float ringsharp = pow(smoothstep(0.2, 0.9, ring) * (1 - smoothstep(0.9, 1.0, ring)), 1.5);

    point PG = PP * point(1, 1, 0.05) * grainfreq;
    float pores = smoothstep(0.65, 0.8, float noise(PG));
    float darkness = union(ringsharp, pores * ringsharp * 0.6);
    color Ct = mix(lightwood, darkwood, darkness);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * (1 - darkness) * specular(Nf, V, roughness));
}
