surface err_uniform(float Kd = 1)
{
    uniform float u1 = s;
    uniform float u2 = 0;
    if (t > 0.5)
        u2 = 1;
    Kd = noise(P);
    Ci = u1 + u2 + Kd;
}
