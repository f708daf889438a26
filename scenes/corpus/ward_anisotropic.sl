/*
 * ward_anisotropic: brushed metal with Greg Ward's anisotropic highlight, written as a custom
 * illuminance loop; the brushing direction follows dPdu.
 * Exercises: illuminance with a cone, vector algebra with ^ and ., exp, sqrt, varying conditionals
 * inside the light loop.
 */
surface
ward_anisotropic(
    float Ka = 1, Kd = .1, Ks = 1;
    float xroughness = .15, yroughness = .5;
    color specularcolor = 1;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    vector xdir = normalize(dPdu);
    vector ydir = normalize(Nf ^ xdir);
    float cos_r = Nf . V;
    color spec = 0;

    illuminance(P, Nf, PI / 2) {
        vector Ln = normalize(L);
        float cos_i = Ln . Nf;
        if (cos_i * cos_r > 0) {
            vector H = normalize(V + Ln);
            float hx = (H . xdir) / xroughness;
            float hy = (H . ydir) / yroughness;
            float hn = H . Nf;
            float rho = exp(-2 * (hx * hx + hy * hy) / (1 + hn)) / sqrt(cos_i * cos_r);
            spec += Cl * cos_i * rho;
        }
    }

    Oi = Os;
    Ci = Os * (Cs * (Ka * ambient() + Kd * diffuse(Nf)) +
               specularcolor * Ks * spec / (4 * xroughness * yroughness));
}
