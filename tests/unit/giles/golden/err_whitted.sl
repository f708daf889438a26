/* the spec's whitted example declares eta twice and uses an undeclared Kd */
surface err_whitted(float eta = 1.5; float Kr = 0.8; float eta = 1.3)
{
    normal Nf = faceforward(normalize(N), I);
    Ci = Kd * diffuse(Nf) + Kr * trace(P, reflect(I, Nf));
}
