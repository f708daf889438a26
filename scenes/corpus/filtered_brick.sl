/*
 * filtered_brick: bricks and mortar with filterstep() edges, the rows found with whichtile()
 * and odd(). Exercises: macros from patterns.h, filterstep in both its
 * explicit-interval and token-list forms, uniform locals computed from parameters, cellnoise per brick.
 */
#include "patterns.h"

surface
filtered_brick(
    float Ka = 1, Kd = 1;
    uniform float brickwidth = .25, brickheight = .08, mortarthickness = .01;
    color brickcolor = color(.5, .15, .14);
    color mortarcolor = color(.5, .5, .5);)
{
    uniform float bmwidth = brickwidth + mortarthickness;
    uniform float bmheight = brickheight + mortarthickness;
    uniform float mwf = mortarthickness * 0.5 / bmwidth;
    uniform float mhf = mortarthickness * 0.5 / bmheight;

    float ss = s / bmwidth;
    float tt = t / bmheight;
    float row = whichtile(tt, 1);
    if (odd(row))
        ss += 0.5;
    float col = whichtile(ss, 1);
    ss = repeat(ss, 1);
    tt = repeat(tt, 1);

    float sw = filterwidth(ss), tw = filterwidth(tt);
    /* s edges: the explicit-interval form; t edges: the derivative form with token options */
    float ws = filterstep(mwf, ss - sw / 2, ss + sw / 2) -
               filterstep(1 - mwf, ss - sw / 2, ss + sw / 2);
    float wt = filterstep(mhf, tt, "width", 1.5, "filter", "gaussian") -
               filterstep(1 - mhf, tt, "width", 1.5, "filter", "gaussian");
    float inbrick = intersection(ws, wt);

    color bc = brickcolor * (0.8 + 0.4 * float cellnoise(col + 0.5, row + 0.5));
    color Ct = blend(mortarcolor, bc, inbrick);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
