/* cells2d: flat cobblestones from voronoi_f1_2d. */
#include "noises.h"
surface cells2d(float freq = 8, jitter = 0.8)
{
    float f1, sp, tp;
    voronoi_f1_2d(s * freq, t * freq, jitter, f1, sp, tp);
    float stone = 1 - smoothstep(0.3, 0.5, f1);
    color c = color cellnoise(sp, tp);
    Ci = c * stone;
    Oi = 1;
}
