/*
 * embossed: displacement from one channel of a texture map, with a blur option and a fallback
 * procedural pattern when no map is given.
 * Exercises: texture() with a channel selector on a string parameter, four-coordinate texture
 * lookup, textureinfo() into an array, Du/Dv of s and t, calculatenormal.
 */
#include "patterns.h"

displacement
embossed(
    float Km = 0.02;
    string texturename = "";
    float channel = 0;
    float blur = 0;)
{
    float h;
    if (texturename != "") {
        uniform float res[2] = { 0, 0 };
        float ok = textureinfo(texturename, "resolution", res);
        float ds = (ok > 0 && res[0] > 0) ? 1 / res[0] : 0;
        float dt = (ok > 0 && res[1] > 0) ? 1 / res[1] : 0;
        if (channel == 0)
            h = float texture(texturename[0], s, t, "blur", blur);
        else
            h = float texture(texturename[1], s - ds, t - dt, s + ds, t - dt,
                              s - ds, t + dt, s + ds, t + dt);
    } else {
        h = pulse(0.3, 0.7, 0.05, repeat(s, 6)) * pulse(0.3, 0.7, 0.05, repeat(t, 6));
    }
    P += Km * h * normalize(N);
    N = calculatenormal(P);
}
