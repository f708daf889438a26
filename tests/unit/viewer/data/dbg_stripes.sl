/* Session test shader: stripes sin(s * f) for the aliasing analysis. */
surface dbg_stripes(float f = 10)
{
    float x = sin(s * f);
    Ci = color(x * 0.5 + 0.5, 0.5, 0.5);
    Oi = 1;
}
