/*
 * fbm_clouds: a sky of soft clouds from fBm in shader space, thresholded into cover.
 * Exercises: #include of a header with user functions, uniform formals, an output formal,
 * domain warping with a vector-valued user function, filter width from area().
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
    /* domain warping: a vector fBm bends the lookup point before the scalar fBm */
    float used;
    vector warp = vfBm(PP, fw, 4, 2, 0.5, used);
    float f = fBm(PP + 0.35 * warp, fw, octaves, lacunarity, gain);
    float density = smoothstep(cover, cover + sharpness, f);
    normal Nf = faceforward(normalize(N), I);
    color Ct = mix(skycolor, cloudcolor, density);
    Oi = Os;
    Ci = Os * Ct * (Ka + Kd * diffuse(Nf));
}
