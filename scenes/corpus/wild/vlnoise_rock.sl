/* vlnoise_rock: variable-lacunarity noise (VLfBm) for a rough rock, vfBm to bump it. */
#include "noises.h"
surface vlnoise_rock(float freq = 3, scale = 0.8; uniform float octaves = 5; float Kd = 0.9, Km = 0.05)
{
    point PP = transform("shader", P) * freq;
    float fw = filterwidthp(PP);
    float h = VLfBm(PP, fw, octaves, 2.17, 0.5, scale);
    vector bump = vfBm(PP, fw, 3, 2, 0.5);
    normal Nn = normalize(calculatenormal(P + Km * (h * normalize(N) + 0.3 * bump)));
    normal Nf = faceforward(Nn, I);
    color rock = mix(color(0.35, 0.3, 0.25), color(0.6, 0.55, 0.5), smoothstep(-0.5, 0.5, h));
    Oi = Os;
    Ci = Oi * rock * Kd * diffuse(Nf);
}
