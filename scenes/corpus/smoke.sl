/*
 * smoke: a ray-marched participating medium. The volume shader walks from the eye (P - I) to the
 * surface point P in fixed steps, reads a noise density at each step, attenuates what is behind
 * and adds in-scattered light, front to back.
 * Exercises: a volume shader, a while loop with a varying trip count (ray lengths differ), break
 * on full opacity, user function calls in the loop, exp, color arithmetic.
 */
#include "noises.h"

float smokedensity(point Pw; uniform float freq, octaves)
{
    float d = fBm(Pw * freq, 0, octaves, 2, 0.5);
    return clamp(0.5 + d, 0, 1);
}

volume
smoke(
    float density = 0.6;
    float stepsize = 0.1;
    float freq = 1.5, octaves = 3;
    color scattercolor = color(0.8, 0.8, 0.85);
    float maxsteps = 200;)
{
    point origin = P - I;
    vector dir = normalize(I);
    float raylength = length(I);
    float dist = 0;
    float steps = 0;
    color Cacc = 0;
    color Oacc = 0;

    while (dist < raylength && steps < maxsteps) {
        point Pm = transform("shader", origin + dist * dir);
        float dtau = density * smokedensity(Pm, freq, octaves) * stepsize;
        float alphastep = 1 - exp(-dtau);
        Cacc += (1 - Oacc) * alphastep * scattercolor;
        Oacc += (1 - Oacc) * alphastep;
        if (comp(Oacc, 0) > 0.995)
            break;
        dist += stepsize;
        steps += 1;
    }

    Ci = Cacc + (1 - Oacc) * Ci;
    Oi = Oacc + (1 - Oacc) * Oi;
}
