/*
 * fbm_clouds: a sky of soft clouds from fBm in shader space, thresholded into cover.
 * Exercises: #include of a header with user functions, uniform formals, filter width from area().
 */
#include "noises.h"

surface
fbm_clouds(
    float Ka = 1, Kd = 0.2;
    float frequency = 2, octaves = 6, lacunarity = 2.1, gain = 0.55;
    float cover = 0.1, sharpness = 0.4;
    color skycolor = color(0.25, 0.45, 0.85);
    color cloudcolor = color(1, 1, 1);)
{
    point PP = transform("shader", P) * frequency;
    float fw = filterwidthp(PP);
    float f = fBm(PP, fw, octaves, lacunarity, gain);
    float density = smoothstep(cover, cover + sharpness, f);
    normal Nf = faceforward(normalize(N), I);
    color Ct = mix(skycolor, cloudcolor, density);
    Oi = Os;
    Ci = Os * Ct * (Ka + Kd * diffuse(Nf));
}
