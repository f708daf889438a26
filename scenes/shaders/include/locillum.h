/*
 * locillum.h: local illumination models of the classic collections (Advanced RenderMan), written
 * for Buffy with the same names, arguments and meaning. N is the (front-facing) normal, V the
 * unit vector towards the viewer (usually -normalize(I)).
 *
 *   LocIllumOrenNayar(N, V, roughness)              rough diffuse (Oren & Nayar 1994)
 *   LocIllumWardAnisotropic(N, V, xdir, xroughness, yroughness)
 *                                                   anisotropic specular (Ward 1992)
 *   LocIllumGlossy(N, V, roughness, sharpness)      a specular with a sharp-edged highlight
 *   LocIllumDiffuseTranslucent(N, V, Kd, Kt)        diffuse from the front plus light from behind
 */
#ifndef LOCILLUM_H
#define LOCILLUM_H 1

color LocIllumOrenNayar(normal N; vector V; float roughness)
{
    float sigma2 = roughness * roughness;
    float A = 1 - 0.5 * sigma2 / (sigma2 + 0.33);
    float B = 0.45 * sigma2 / (sigma2 + 0.09);
    normal Nn = normalize(N);
    vector Vn = normalize(V);
    float theta_r = acos(clamp(Vn . Nn, -1, 1));
    vector V_perp_N = normalize(Vn - Nn * (Vn . Nn));
    color C = 0;
    extern point P;
    illuminance(P, Nn, PI / 2) {
        vector LN = normalize(L);
        float cos_theta_i = LN . Nn;
        float cos_phi_diff = V_perp_N . normalize(LN - Nn * cos_theta_i);
        float theta_i = acos(clamp(cos_theta_i, -1, 1));
        float alpha = max(theta_i, theta_r);
        float beta = min(theta_i, theta_r);
        C += Cl * cos_theta_i * (A + B * max(0, cos_phi_diff) * sin(alpha) * tan(beta));
    }
    return C;
}

color LocIllumWardAnisotropic(normal N; vector V; vector xdir; float xroughness, yroughness)
{
    float sqr(float x) { return x * x; }
    float cos_theta_r = clamp(N . V, 0.0001, 1);
    vector X = xdir / xroughness;
    vector Y = (N ^ xdir) / yroughness;
    color C = 0;
    extern point P;
    illuminance(P, N, PI / 2) {
        vector LN = normalize(L);
        float cos_theta_i = LN . N;
        if (cos_theta_i > 0.0) {
            vector H = normalize(V + LN);
            float rho = exp(-2 * (sqr(X . H) + sqr(Y . H)) / (1 + H . N)) / sqrt(cos_theta_i * cos_theta_r);
            C += Cl * (cos_theta_i * rho);
        }
    }
    return C / (4 * xroughness * yroughness);
}

color LocIllumGlossy(normal N; vector V; float roughness, sharpness)
{
    float w = 0.18 * (1 - sharpness);
    color C = 0;
    extern point P;
    illuminance(P, N, PI / 2) {
        vector H = normalize(normalize(L) + V);
        C += Cl * smoothstep(0.72 - w, 0.72 + w, pow(max(0, N . H), 1 / roughness));
    }
    return C;
}

color LocIllumDiffuseTranslucent(normal N; vector V; float Kd, Kt)
{
    color C = 0;
    extern point P;
    illuminance(P) {
        float d = normalize(L) . N;
        if (d > 0)
            C += Kd * Cl * d;
        else
            C += Kt * Cl * -d;
    }
    return C;
}

#endif
