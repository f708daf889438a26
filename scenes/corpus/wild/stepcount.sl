/* stepcount: bands counted by a loop that stops early per point (issue 10's for/break case):
   the band index must be ceil(u * bands) at every point. */
surface stepcount(float bands = 10; color lo = color(0.1, 0.2, 0.6), hi = color(1, 0.8, 0.3))
{
    float n = 0;
    uniform float k;
    for (k = 0; k < bands; k += 1) {
        if (k >= u * bands)
            break;
        n += 1;
    }
    Ci = mix(lo, hi, n / bands);
    Oi = 1;
}
