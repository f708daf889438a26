/*
 * orennayar: rough diffuse (the Oren-Nayar qualitative model) from an illuminance loop, for
 * clay, plaster and the moon. With sigma = 0 it is Lambert.
 * Data flow: Nf, V -> per light (L, Cl): angles theta_i, theta_r, azimuth difference -> A + B term
 *            -> accumulate -> Ci.
 */
surface
orennayar(
    float Ka = 1, Kd = 0.9;
    float sigma = 0.4;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    float sigma2 = sigma * sigma;
    float A = 1 - 0.5 * sigma2 / (sigma2 + 0.33);
    float B = 0.45 * sigma2 / (sigma2 + 0.09);
    float cos_r = V . Nf;
    float theta_r = acos(clamp(cos_r, -1, 1));
    vector Vperp = normalize(V - Nf * cos_r);

    color C = 0;
    illuminance(P, Nf, PI / 2) {
        vector Ln = normalize(L);
        float cos_i = Ln . Nf;
        float theta_i = acos(clamp(cos_i, -1, 1));
        float cos_phi = 0;
        if (cos_r < 0.9999 && cos_i < 0.9999)
            cos_phi = normalize(Ln - Nf * cos_i) . Vperp;
        float theta_max = max(theta_i, theta_r);
        float theta_min = min(theta_i, theta_r);
        C += Cl * cos_i * (A + B * max(0, cos_phi) * sin(theta_max) * tan(theta_min));
    }

    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Kd * C);
}
