/*
 * material.h: the material functions of the classic collections (Advanced RenderMan), written for
 * Buffy with the same names, arguments and meaning. Nf is the forward-facing normal, V the unit
 * vector towards the viewer (-normalize(I)); each returns the reflected colour (multiply by Oi).
 *
 *   MaterialMatte(Nf, basecolor, Ka, Kd)
 *   MaterialPlastic(Nf, basecolor, Ka, Kd, Ks, roughness)
 *   MaterialRoughMetal(Nf, basecolor, Ka, Kd, Ks, roughness)
 *   MaterialClay(Nf, basecolor, Ka, Kd, roughness)                 (Oren-Nayar diffuse)
 *   MaterialShinyMetal(Nf, basecolor, Ka, Ks, Kr, roughness, blur, ENVPARAMS)
 *   MaterialThinPlastic(Nf, V, basecolor, Ka, Kd, Kt, Ks, roughness)   lit from both sides
 *   MaterialGlass(Nf, basecolor, Ka, Kd, Ks, roughness, Kr, reflblur, Kt, refrblur, eta, ENVPARAMS)
 */
#ifndef MATERIAL_H
#define MATERIAL_H 1

#include "locillum.h"
#include "reflections.h"

color MaterialMatte(normal Nf; color basecolor; float Ka, Kd)
{
    return basecolor * (Ka * ambient() + Kd * diffuse(Nf));
}

color MaterialPlastic(normal Nf; color basecolor; float Ka, Kd, Ks, roughness)
{
    extern vector I;
    return basecolor * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, -normalize(I), roughness);
}

color MaterialRoughMetal(normal Nf; color basecolor; float Ka, Kd, Ks, roughness)
{
    extern vector I;
    return basecolor * (Ka * ambient() + Kd * diffuse(Nf) + Ks * specular(Nf, -normalize(I), roughness));
}

color MaterialClay(normal Nf; color basecolor; float Ka, Kd, roughness)
{
    extern vector I;
    return basecolor * (Ka * ambient() + Kd * LocIllumOrenNayar(Nf, -normalize(I), roughness));
}

color MaterialShinyMetal(normal Nf; color basecolor; float Ka, Ks, Kr, roughness, blur;
                         DECLARE_ENVPARAMS)
{
    extern point P;
    extern vector I;
    vector IN = normalize(I);
    vector R = reflect(IN, Nf);
    color env = SampleEnvironment(P, R, Kr, blur, ENVPARAMS);
    return basecolor * (Ka * ambient() + Ks * specular(Nf, -IN, roughness) + env);
}

color MaterialThinPlastic(normal Nf; vector V; color basecolor; float Ka, Kd, Kt, Ks, roughness)
{
    return basecolor * (Ka * ambient() + LocIllumDiffuseTranslucent(Nf, V, Kd, Kt)) +
           Ks * specular(Nf, V, roughness);
}

color MaterialGlass(normal Nf; color basecolor; float Ka, Kd, Ks, roughness, Kr, reflblur, Kt,
                    refrblur, eta; DECLARE_ENVPARAMS)
{
    extern point P;
    extern vector I;
    vector IN = normalize(I);
    float kr, kt;
    vector R, T;
    fresnel(IN, Nf, (IN . Nf < 0) ? 1 / eta : eta, kr, kt, R, T);
    color C = basecolor * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, -IN, roughness);
    C += SampleEnvironment(P, R, Kr * kr, reflblur, ENVPARAMS);
    C += basecolor * SampleEnvironment(P, T, Kt * kt, refrblur, ENVPARAMS);
    return C;
}

#endif
