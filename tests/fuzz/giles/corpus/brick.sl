/* Antialiased bricks with filterstep (after Advanced RenderMan ch. 11), written for Buffy. */


#define BRICKWIDTH 0.25
#define BRICKHEIGHT 0.08
#define MORTARTHICKNESS 0.01
#define BMWIDTH (BRICKWIDTH + MORTARTHICKNESS)
#define BMHEIGHT (BRICKHEIGHT + MORTARTHICKNESS)
#define MWF (MORTARTHICKNESS * 0.5 / BMWIDTH)
#define MHF (MORTARTHICKNESS * 0.5 / BMHEIGHT)

float filteredpulse(float edge0, edge1, x, fw)
{
    float x0 = x - fw * 0.5, x1 = x0 + fw;
    return max(0, (min(x1, edge1) - max(x0, edge0)) / fw);
}

surface brick(float Ka = 1, Kd = 1; color Cbrick = color(0.5, 0.15, 0.14);
              color Cmortar = color(0.5, 0.5, 0.5))
{
    color Ct;
    normal Nf = faceforward(normalize(N), I);
    float ss = s / BMWIDTH, tt = t / BMHEIGHT;
    float sw = filterwidth(ss), tw = filterwidth(tt);
    if (mod(tt * 0.5, 1) > 0.5)
        ss += 0.5;
    float w = filterstep(MWF, mod(ss, 1), "width", sw) - filterstep(1 - MWF, mod(ss, 1), "width", sw);
    float h = filterstep(MHF, mod(tt, 1), mod(tt, 1) + tw) -
              filterstep(1 - MHF, mod(tt, 1), "filter", "gaussian");
    float p = filteredpulse(MWF, 1 - MWF, mod(ss, 1), sw);
    Ct = mix(Cmortar, Cbrick, w * h * p);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
