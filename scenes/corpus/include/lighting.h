/*
 * lighting.h: hand-written local illumination models shared by the corpus shaders, each an
 * illuminance loop inside a user function (so the loop runs in the caller's shading context).
 * Light categories: lights may declare `output uniform string __category`; the loops here accept
 * a category filter string like "" (all lights) or "-nonspecular".
 */
#ifndef BUFFY_LIGHTING_H
#define BUFFY_LIGHTING_H 1

/* Blinn-Phong highlight, computed by hand rather than by specular() */
color blinnspec(normal Nn; vector V; float exponent)
{
    extern point P;
    color C = 0;
    illuminance(P, Nn, PI / 2) {
        vector H = normalize(normalize(L) + V);
        C += Cl * pow(max(0, Nn . H), exponent);
    }
    return C;
}

/* Lambert diffuse restricted to lights in a category */
color categorydiffuse(string category; normal Nn)
{
    extern point P;
    color C = 0;
    illuminance(category, P, Nn, PI / 2) {
        C += Cl * (normalize(L) . Nn);
    }
    return C;
}

/* Light that wraps past the terminator: `wrap` = 0 is Lambert, 1 lights the whole sphere */
color wrapdiffuse(normal Nn; float wrap)
{
    extern point P;
    color C = 0;
    float cosmax = cos(PI / 2 * (1 + wrap));
    illuminance(P, Nn, PI / 2 * (1 + wrap)) {
        float cosine = normalize(L) . Nn;
        C += Cl * clamp((cosine - cosmax) / (1 - cosmax), 0, 1);
    }
    return C;
}

#endif /* BUFFY_LIGHTING_H */
