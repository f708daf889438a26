/* GUI test shader: user functions to step into, over and out of. */
float bands(float x; float n)
{
    float f = x * n;
    return f - floor(f);
}

color shade(color base; normal Nf)
{
    return base * (0.2 + 0.8 * diffuse(Nf));
}

surface gui_calls(float count = 6)
{
    float n = count;
    float b = bands(s, n);
    color base = color(b, 0.4, 1 - b);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * shade(base, Nf);
}
