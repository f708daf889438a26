/* A blue marble in the style of the RenderMan Companion, written for Buffy. */
#define MARBLE_OCTAVES 6

surface marble(float Ka = 1, Kd = 0.7, Ks = 0.4, roughness = 0.1;
               float veinfreq = 8; color specularcolor = 1)
{
    color ramp[5] = { color(0.9, 0.9, 1), color(0.4, 0.5, 0.9), color(0.2, 0.2, 0.7),
                      color(0.1, 0.1, 0.4), color(0.9, 0.9, 1) };
    point PP = transform("shader", P) * veinfreq;
    float turb = 0, f;
    float scale = 1;
    for (f = 1; f < pow(2, MARBLE_OCTAVES); f *= 2) {
        turb += abs(noise(PP * f) - 0.5) / f;
    }
    float x = clamp(0.5 + 0.5 * sin(xcomp(PP) + 3 * turb), 0, 1);
    color Ct = spline(x, ramp[0], ramp[0], ramp[1], ramp[2], ramp[3], ramp[4], ramp[4]);
    color Cb = spline("catmull-rom", x, ramp);
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (mix(Ct, Cb, 0.5) * (Ka * ambient() + Kd * diffuse(Nf)) +
               specularcolor * Ks * specular(Nf, V, roughness) * scale);
}
