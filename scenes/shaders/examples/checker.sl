/*
 * checker: an antialiased checkerboard in (s,t) for floors. Each axis is a square wave box-filtered
 * over the shading element analytically (the difference of its integral across the filter
 * width), so the squares stay clean at grazing angles instead of aliasing.
 * Data flow: (s,t) * frequency -> filter widths from Du/Dv -> filtered square waves in s and t
 *            -> combined checker `which` -> matte + a little gloss.
 */

/* Integral from 0 to x of the square wave of period 2 that is 0 on [0,1) and 1 on [1,2). */
float squareintegral(float x)
{
    return floor(x / 2) + max(0, mod(x, 2) - 1);
}

/* The square wave averaged over [x - w/2, x + w/2]. */
float filteredsquare(float x, w)
{
    return (squareintegral(x + w / 2) - squareintegral(x - w / 2)) / w;
}

surface
checker(
    float Ka = 1, Kd = 0.8, Ks = 0.15, roughness = 0.2;
    float frequency = 8;
    color blackcolor = color(0.08, 0.08, 0.10);
    color whitecolor = color(0.85, 0.84, 0.80);)
{
    float ss = s * frequency;
    float tt = t * frequency;
    float sw = max(abs(Du(ss) * du) + abs(Dv(ss) * dv), 1e-4);
    float tw = max(abs(Du(tt) * du) + abs(Dv(tt) * dv), 1e-4);
    float sq_s = filteredsquare(ss, sw);
    float sq_t = filteredsquare(tt, tw);
    float which = sq_s + sq_t - 2 * sq_s * sq_t;
    color Ct = mix(whitecolor, blackcolor, which);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness));
}
