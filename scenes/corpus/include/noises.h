/*
 * noises.h: noise-based building blocks shared by the corpus shaders: signed noise, fractional
 * Brownian motion, turbulence and a vector fBm, each antialiased by clamping the octave count to
 * the filter width (frequencies above the Nyquist limit fade out instead of aliasing).
 * Functions are defined here (not macros) so the corpus also covers user functions in headers,
 * output parameters and uniform formals.
 */
#ifndef BUFFY_NOISES_H
#define BUFFY_NOISES_H 1

#include "patterns.h"

#define snoise(p) (2 * (float noise(p)) - 1)
#define vsnoise(p) (2 * (vector noise(p)) - 1)

/* fBm: sum of `octaves` signed-noise octaves; fades octaves finer than the filter width */
float fBm(point p; float filtwidth; uniform float octaves, lacunarity, gain)
{
    uniform float amp = 1;
    varying point pp = p;
    varying float sum = 0, fw = filtwidth;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * snoise(pp) * (1 - smoothstep(0.2, 0.6, fw));
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

/* turbulence: like fBm with |noise|, so creases appear where the noise crosses zero */
float turbulence(point p; float filtwidth; uniform float octaves, lacunarity, gain)
{
    uniform float amp = 1;
    varying point pp = p;
    varying float sum = 0, fw = filtwidth;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * abs(snoise(pp)) * (1 - smoothstep(0.2, 0.6, fw));
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

/* vector fBm; also reports how many octaves were above the filter limit */
vector vfBm(point p; float filtwidth; uniform float octaves, lacunarity, gain;
            output float usedoctaves)
{
    /* all varying: after the varying break, the loop runs on fewer points */
    varying float amp = 1;
    varying point pp = p;
    varying vector sum = 0;
    varying float fw = filtwidth;
    varying float i;
    usedoctaves = 0;
    for (i = 0; i < octaves; i += 1) {
        if (fw > 0.6)
            break;
        sum += amp * vsnoise(pp);
        usedoctaves += 1;
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

#endif /* BUFFY_NOISES_H */
