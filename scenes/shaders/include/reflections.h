/*
 * reflections.h: environment and reflection lookups of the classic collections (Advanced
 * RenderMan), written for Buffy with the same names, arguments and meaning.
 *
 *   DECLARE_ENVPARAMS, DECLARE_DEFAULTED_ENVPARAMS   the shader parameters of an environment:
 *        envname ("" = none, "raytrace" = traced), envspace, envrad, rayjitter, raysamples
 *   ENVPARAMS                                         the same names, as arguments
 *   Environment(envname, envspace, envrad, P, R, blur)
 *                         the environment map in direction R, as seen from P inside a sphere of
 *                         radius envrad (0: infinitely far) in envspace
 *   SampleEnvironment(P, R, Kr, blur, ENVPARAMS)       Kr * Environment(...), or a traced ray
 *   ReflMap(reflname, P, blur, alpha)                 a planar reflection map looked up at the
 *                         screen position of P; alpha receives its coverage
 */
#ifndef REFLECTIONS_H
#define REFLECTIONS_H 1

#define DECLARE_ENVPARAMS \
    string envname, envspace; uniform float envrad; float rayjitter, raysamples
#define DECLARE_DEFAULTED_ENVPARAMS \
    string envname = "", envspace = "world"; uniform float envrad = 100; \
    float rayjitter = 0, raysamples = 1
#define ENVPARAMS envname, envspace, envrad, rayjitter, raysamples

/* Where a ray from P along R leaves the sphere of radius rad around the origin of envspace. */
vector envdir(string envspace; uniform float envrad; point P; vector R)
{
    point Psp = transform(envspace, P);
    vector Rsp = normalize(vtransform(envspace, R));
    vector dir = Rsp;
    if (envrad > 0) {
        float b = 2 * (vector Psp . Rsp);
        float c = (vector Psp . vector Psp) - envrad * envrad;
        float disc = b * b - 4 * c;
        if (disc >= 0) {
            float t0 = (-b + sqrt(disc)) / 2;
            if (t0 > 0) dir = vector(Psp + t0 * Rsp);
        }
    }
    return dir;
}

color Environment(string envname, envspace; uniform float envrad; point P; vector R; float blur)
{
    color C = 0;
    if (envname != "") {
        vector dir = envdir(envspace, envrad, P, R);
        C = color environment(envname, dir, "blur", blur);
    }
    return C;
}

color SampleEnvironment(point P; vector R; float Kr, blur; DECLARE_ENVPARAMS)
{
    color C = 0;
    if (Kr > 0 && envname != "") {
        if (envname == "raytrace")
            C = trace(P, R);
        else
            C = Environment(envname, envspace, envrad, P, R, blur);
        C *= Kr;
    }
    return C;
}

color ReflMap(string reflname; point P; float blur; output float alpha)
{
    point Pndc = transform("NDC", P);
    float x = xcomp(Pndc), y = ycomp(Pndc);
    alpha = float texture(reflname[3], x, y, "blur", blur, "fill", 1);
    return color texture(reflname, x, y, "blur", blur);
}

#endif
