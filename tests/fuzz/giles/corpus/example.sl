/* example.sl */
float half(float x)
{
    return x * 0.5;
}

surface example(float Kd = 0.5; float Kh = Kd * 2; color tint = color(1, 0.5, 0.25))
{
    float f = 0;
    if (s > 0.5)
        f = half(t);
    else
        f = 1;
    float i;
    for (i = 0; i < 3; i += 1)
        f += noise(P * i);
    Ci = Cs * tint * f * Kh;
    Oi = Os;
}
