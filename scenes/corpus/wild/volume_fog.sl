/* volume_fog: an exponential fog volume with a noise-modulated density. */
#include "noises.h"
volume volume_fog(float distance = 20; color background = 0; float noisefreq = 0.5)
{
    float d = length(I);
    float density = 1 + 0.5 * fBm(P * noisefreq, 3, 2, 0.5);
    float k = 1 - exp(-d * density / distance);
    Ci = mix(Ci, background, k);
    Oi = mix(Oi, color(1), k);
}
