/*
 * starfield: a night sky of twinkling stars on a tileable background: one star at most per
 * cell, placed and sized by cellnoise, tinted by a periodic noise so the pattern wraps in s.
 * Exercises: pnoise with uniform periods (float and point forms), cellnoise of a point and of
 * (point, float), random(), the 4-D noise form with time, break out of a loop.
 */
surface
starfield(
    float density = 0.3;
    float frequency = 40;
    float twinkle = 0.3;
    uniform float period = 8;
    color skycolor = color(0.01, 0.01, 0.04);)
{
    float ss = s * frequency, tt = t * frequency;
    point cellp = point(floor(ss), floor(tt), 0);
    float present = float cellnoise(cellp);
    color Ct = skycolor * (0.5 + float pnoise(s * period, t * period, period, period));

    if (present < density) {
        point centre = cellp + vector cellnoise(cellp, 1) * 0.8 + 0.1;
        float d = distance(point(ss, tt, 0), point(xcomp(centre), ycomp(centre), 0));
        float size = 0.05 + 0.1 * float cellnoise(cellp, 2);
        float bright = 1 - smoothstep(0, size, d);
        float flicker = 1 - twinkle * float noise(cellp * 7.3, time * 3);
        color tint = color pnoise(point(s, t, 0) * period, point(period, period, period));
        Ct += bright * flicker * mix(color 1, tint, 0.4);
    }

    /* a rare shooting star: the first random trial that hits wins */
    float trial;
    for (trial = 0; trial < 4; trial += 1) {
        if (float random() < 0.00005) {
            Ct += color(1, 0.9, 0.7);
            break;
        }
    }
    Oi = 1;
    Ci = Ct;
}
