/* continue_rings: rings accumulated with a varying continue: later assignments see fewer points. */
surface continue_rings(float rings = 12)
{
    float r = distance(point(s, t, 0), point(0.5, 0.5, 0)) * rings;
    float acc = 0, last = 0;
    uniform float k;
    for (k = 0; k < rings; k += 1) {
        last = k;
        if (abs(r - k) > 0.5)
            continue;
        acc += 1 - abs(r - k) * 2;
    }
    Ci = color(acc, last / rings, 0);
    Oi = 1;
}
