/*
 * patterns.h: the pattern-generation helpers of the classic collections (Advanced RenderMan),
 * written for Buffy with the same names, arguments and meaning.
 *
 *   pulse(edge0, edge1, x)                 1 on [edge0, edge1), else 0
 *   smoothpulse(e0, e1, e2, e3, x)         smoothstep up over [e0,e1], down over [e2,e3]
 *   pulsetrain(edge, period, x)            1 on [0, edge) of every period
 *   smoothpulsetrain(e0, e1, e2, e3, period, x)
 *   filteredpulse/filteredpulsetrain/filteredsmoothpulse/filteredabs/filteredsmoothstep
 *                                          (filterwidth.h) their box-filtered forms
 *   tilepattern(ss, tt, ds, dt, groovewidth, grooveheight, swhichtile, twhichtile, stile, ttile)
 *                                          a brick-like tiling: 1 on tiles, 0 in the grooves
 *   varyEach(Cin, index, Hvary, Svary, Lvary)
 *                                          a colour varied per tile index in HSL
 */
#ifndef PATTERNS_H
#define PATTERNS_H 1

#include "filterwidth.h"

#define pulse(edge0, edge1, x) (step(edge0, x) - step(edge1, x))
#define smoothpulse(e0, e1, e2, e3, x) (smoothstep(e0, e1, x) - smoothstep(e2, e3, x))
#define pulsetrain(edge, period, x) pulse(0, edge, mod(x, period))
#define smoothpulsetrain(e0, e1, e2, e3, period, x) smoothpulse(e0, e1, e2, e3, mod(x, period))

float tilepattern(float ss, tt, ds, dt; float groovewidth, grooveheight;
                  output float swhichtile, twhichtile, stile, ttile)
{
    swhichtile = floor(ss);
    twhichtile = floor(tt);
    stile = ss - swhichtile;
    ttile = tt - twhichtile;
    return filteredpulse(groovewidth, 1, stile, ds) * filteredpulse(grooveheight, 1, ttile, dt);
}

color varyEach(color Cin; float index, Hvary, Svary, Lvary)
{
    color Chsl = ctransform("hsl", Cin);
    float h = comp(Chsl, 0), sat = comp(Chsl, 1), l = comp(Chsl, 2);
    h += Hvary * (float cellnoise(index + 3) - 0.5);
    sat *= 1 - Svary * (float cellnoise(index - 14) - 0.5);
    l *= 1 - Lvary * (float cellnoise(index + 37) - 0.5);
    return ctransform("hsl", "rgb", color(mod(h, 1), clamp(sat, 0, 1), clamp(l, 0, 1)));
}

#endif
