/* storage inference with control dependence: what a partial mask makes varying */
float firstabove(float x)
{
    float r = 0;
    uniform float i;
    for (i = 0; i < 4; i += 1) {
        if (i > x)
            return r;
        r += 1;
    }
    return r;
}

surface storage(float Kd = 1)
{
    float n = 0, before = 0, after = 0, same = 0;
    uniform float k;
    for (k = 0; k < 10; k += 1) {
        before = k;           /* later iterations run with fewer points */
        if (k >= u * 10)
            break;
        n += 1;
    }
    for (k = 0; k < 3; k += 1) {
        if (k > 5)            /* uniform: no point is left behind */
            break;
        same += Kd;
    }
    float c = 0;
    for (k = 0; k < 3; k += 1) {
        if (v > k)
            continue;
        c += 1;
    }
    illuminance(P) {
        after = 1;
    }
    float h = 0;
    if (s > 0.5)
        h = firstabove(t * 4);
    Ci = color(n + before + same, c + after, h);
}
