/* rman_checks: RManNotes-style checks and a fuzzy disk, built from rmannotes.sl macros. */
#include "rmannotes.sl"
surface rman_checks(float freq = 8, fuzz = 0.02; color c1 = 1, c2 = color(0.8, 0.1, 0.1))
{
    float ss = repeat(s, freq), tt = repeat(t, freq);
    float col = whichtile(s, freq), row = whichtile(t, freq);
    float check = odd(col + row);
    float r, theta;
    topolar2d(ss - 0.5, tt - 0.5, r, theta);
    float disk = complement(smoothstep(0.3 - fuzz, 0.3, r));
    float rx, ry;
    rotate2d(ss, tt, radians(45), 0.5, 0.5, rx, ry);
    float bar = pulse(0.45, 0.55, fuzz, rx);
    float mask = union(intersection(check, disk), difference(bar, disk));
    Ci = blend(c1, c2, mask);
    Oi = 1;
}
