/* tiles_vary: tilepattern() grooves and per-tile colour variation (patterns.h varyEach). */
#include "patterns.h"
surface tiles_vary(float sfreq = 6, tfreq = 6, groove = 0.06; color groovecolor = 0.3;
                   float Hvary = 0.1, Svary = 0.3, Lvary = 0.3)
{
    float ss = s * sfreq, tt = t * tfreq;
    float sw, tw, st, ttile;
    float tile = tilepattern(ss, tt, filterwidth(ss), filterwidth(tt), groove, groove, sw, tw, st, ttile);
    color tc = varyEach(Cs, sw + 13 * tw, Hvary, Svary, Lvary);
    normal Nf = faceforward(normalize(N), I);
    Oi = 1;
    Ci = mix(groovecolor, tc, tile) * diffuse(Nf);
}
