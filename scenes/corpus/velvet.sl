/*
 * velvet: a cloth sheen: backscatter towards the light, a horizon scatter term and a phong()
 * gloss, from a custom illuminance loop with a category filter that skips "-rim" lights in the
 * diffuse part.
 * Exercises: illuminance with a category string, phong(), pow, faceforward with 3 arguments.
 */
#include "lighting.h"

surface
velvet(
    float Ka = 0.05, Kd = 0.1, Ks = 0.1;
    float backscatter = 0.1, edginess = 10;
    float roughness = 0.1;
    color sheen = color(0.7, 0.5, 0.8);)
{
    normal Nf = faceforward(normalize(N), I, Ng);
    vector V = -normalize(I);
    color shiny = 0;

    illuminance(P, Nf, PI / 2) {
        vector Ln = normalize(L);
        float cosine = max(Ln . V, 0);
        shiny += pow(cosine, 1 / roughness) * backscatter * Cl * sheen;
        cosine = max(Nf . V, 0);
        float sine = sqrt(1 - cosine * cosine);
        shiny += pow(sine, edginess) * (Ln . Nf) * Cl * sheen;
    }

    Oi = Os;
    Ci = Os * (Cs * (Ka * ambient() + Kd * categorydiffuse("-rim", Nf)) + shiny +
               Ks * phong(Nf, V, 1 / roughness));
}
