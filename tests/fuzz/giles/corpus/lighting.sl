/* Custom illuminance lighting: categories, cones, lightsource() message passing, nested
 * functions with extern (after Advanced RenderMan ch. 9 and Gritz's BMRT notes). */
color LocIllumGlossy(normal N; vector V; float roughness, sharpness)
{
    color C = 0;
    float w = 0.18 * (1 - sharpness);
    extern point P;
    illuminance(P, N, PI / 2) {
        float nonspec = 0;
        lightsource("__nonspecular", nonspec);
        if (nonspec < 1) {
            vector H = normalize(normalize(L) + V);
            C += Cl * ((1 - nonspec) * smoothstep(0.72 - w, 0.72 + w, pow(max(0, N . H), 1 / roughness)));
        }
    }
    return C;
}

surface lighting(float Ka = 1, Kd = 0.5, Ks = 0.5, roughness = 0.1, sharpness = 0.5;
                 color specularcolor = 1; string rimcategory = "rim")
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color rim = 0;
    float count = 0;

    void addrim(float weight) {
        extern color rim;
        extern normal Nf;
        extern float count;
        illuminance(rimcategory, P, Nf, PI) {
            rim += weight * Cl * (1 - abs(normalize(L) . Nf));
            count += 1;
        }
    }
    addrim(0.5);

    color diff = 0;
    illuminance("-rim", P) {
        diff += Cl * max(0, normalize(L) . Nf);
        if (count > 100) break;
    }
    Oi = Os;
    Ci = Os * (Cs * (Ka * ambient() + Kd * diff) +
               specularcolor * Ks * LocIllumGlossy(Nf, V, roughness, sharpness) + rim);
}
