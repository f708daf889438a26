/*
 * glass: reflection and refraction split by fresnel(), from an environment map or ray tracing.
 * Exercises: fresnel with four output arguments, refract, environment with "blur", trace(),
 * comparison of strings, the ?: operator, vtransform to world space.
 */
surface
glass(
    float Ka = .2, Ks = .6, Kr = 1, Kt = 1, roughness = .05;
    float eta = 1.5;
    string envname = "";
    float envblur = 0;
    float raytrace = 0;
    color filtercolor = color(0.9, 1, 0.95);)
{
    normal Nf = faceforward(normalize(N), I);
    vector In = normalize(I);
    vector V = -In;
    float kr, kt;
    vector Rdir, Tdir;
    float ior = (In . N) < 0 ? 1 / eta : eta;
    fresnel(In, Nf, ior, kr, kt, Rdir, Tdir);

    color refl = 0, refr = 0;
    if (raytrace > 0) {
        refl = trace(P, Rdir);
        refr = trace(P, Tdir);
    } else if (envname != "") {
        refl = color environment(envname, vtransform("world", Rdir), "blur", envblur);
        refr = color environment(envname, vtransform("world", Tdir), "blur", envblur);
    }

    Oi = 1;
    Ci = Ka * ambient() * Cs + Ks * specular(Nf, V, roughness) +
         Kr * kr * refl + Kt * kt * filtercolor * refr;
}
