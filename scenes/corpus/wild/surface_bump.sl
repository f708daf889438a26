/* surface_bump: PRMan-style displacement inside a surface shader: P and N are assigned. */
surface surface_bump(float Km = 0.02, freq = 12; float Kd = 0.8)
{
    float h = Km * sin(s * freq * 2 * PI) * sin(t * freq * 2 * PI);
    P += h * normalize(N);
    N = calculatenormal(P);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * Cs * Kd * diffuse(Nf);
}
