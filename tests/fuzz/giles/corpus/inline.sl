/* inlining: nested functions, extern, output formals, return under a varying condition */
float clampsum(float x; output float total)
{
    total += x;
    if (x > 1)
        return 1;
    return x;
}

surface inline(float gain = 2)
{
    float total = 0;
    color tint = 1;
    void scaletint(float k) {
        extern color tint;
        tint *= k;
    }
    float c = clampsum(s * gain, total) + clampsum(t, total);
    scaletint(0.5);
    Ci = tint * c * total;
}
