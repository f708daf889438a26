/* Turbulence and fBm in the style of Texturing & Modeling (Ebert et al.), written for Buffy. */
#include "rmannotes.sl"

float fbm(point p; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0, amp = 1;
    varying point pp = p;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * SNOISE(pp);
        amp *= gain;
        pp *= lacunarity;
    }
    return sum;
}

float turbulence(point p; float width; uniform float octaves)
{
    float sum = 0, freq = 1;
    float i;
    for (i = 0; i < octaves; i += 1) {
        float fw = width * freq;
        if (fw > 1) break;
        sum += abs(SNOISE(p * freq)) / freq * (1 - smoothstep(0.25, 1, fw));
        freq *= 2;
    }
    return sum;
}

surface noises(float Ka = 1, Kd = 0.8; float freq = 4; uniform float octaves = 6;
               color c1 = color(0.1, 0.2, 0.6), c2 = color(1, 1, 1))
{
    normal Nf = faceforward(normalize(N), I);
    point Pt = transform("shader", P) * freq;
    float fw = filterwidthp(Pt);
    float f = fbm(Pt, octaves, 2.0, 0.5);
    float tb = turbulence(Pt, fw, octaves);
    color Ct = mix(c1, c2, clamp(0.5 + 0.5 * f, 0, 1)) * (0.5 + tb);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
