/*
 * brick: running-bond brick wall in (s,t) with antialiased mortar joints (filterstep) and a
 * per-brick colour variation from cellnoise.
 * Data flow: (s,t) -> brick cell (row offset on odd rows) -> filtered mortar mask `w` ->
 *            brick colour varied per cell -> matte lighting.
 */
surface
brick(
    float Ka = 1, Kd = 1;
    float brickwidth = 0.25, brickheight = 0.08, mortarthickness = 0.01;
    color brickcolor = color(0.55, 0.16, 0.09);
    color mortarcolor = color(0.55, 0.53, 0.50);)
{
    uniform float bmwidth = brickwidth + mortarthickness;
    uniform float bmheight = brickheight + mortarthickness;
    uniform float mwf = mortarthickness * 0.5 / bmwidth;
    uniform float mhf = mortarthickness * 0.5 / bmheight;

    float ss = s / bmwidth;
    float tt = t / bmheight;
    float row = floor(tt);
    if (mod(row, 2) >= 1)
        ss += 0.5;            /* shift alternate rows */
    float column = floor(ss);
    ss -= column;
    tt -= row;

    /* w is 1 inside a brick, 0 in the mortar, antialiased at the edges */
    float dss = filterstep(mwf, ss) - filterstep(1 - mwf, ss);
    float dtt = filterstep(mhf, tt) - filterstep(1 - mhf, tt);
    float w = dss * dtt;

    float vary = float cellnoise(column, row);
    color bc = brickcolor * (0.75 + 0.5 * vary);
    color Ct = mix(mortarcolor, bc, w);

    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
