/*
 * screen: a metal screen (wire mesh): the wires are opaque metal, the holes transparent, so
 * Oi varies across the surface and what is behind shows through.
 * Exercises: opacity Oi < 1 from a pattern, premultiplied output, the rmannotes-style mask
 * algebra (union, complement), filtered pulses with filterwidth().
 */
#include "patterns.h"

float filteredpulse(float edge0, edge1, x, w)
{
    float x0 = x - w / 2, x1 = x + w / 2;
    /* integral of the pulse over [x0, x1] divided by the width */
    return max(0, min(x1, edge1) - max(x0, edge0)) / w;
}

surface
screen(
    float Ka = 1, Ks = .8, roughness = .15;
    float density = 0.25;
    float frequency = 20;)
{
    float ss = repeat(s, frequency), tt = repeat(t, frequency);
    float ws = filterwidth(s * frequency), wt = filterwidth(t * frequency);
    float wire_s = filteredpulse(0, density, ss, ws) + filteredpulse(1, 1 + density, ss, ws);
    float wire_t = filteredpulse(0, density, tt, wt) + filteredpulse(1, 1 + density, tt, wt);
    float wire = union(clamp(wire_s, 0, 1), clamp(wire_t, 0, 1));

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    float holes = complement(wire);
    Oi = (1 - holes) * Os;
    Ci = Oi * Cs * (Ka * ambient() + Ks * specular(Nf, V, roughness));
}
