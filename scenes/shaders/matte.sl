/*
 * matte: the standard matte surface (RISpec 3.2.1 Appendix A.2.2).
 * Lambertian diffuse plus ambient.
 * Decision: Nf is declared `normal` as in the 3.2.1 listing (the 3.1-era code used `point`).
 */
surface
matte(
    float Ka = 1;
    float Kd = 1;)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Kd * diffuse(Nf));
}
