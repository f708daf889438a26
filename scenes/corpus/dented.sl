/*
 * dented: hammered metal dents from turbulence, in shader space so they stick to the object,
 * with true displacement and recomputed normals.
 * Exercises: a displacement shader, ntransform, normalize, calculatenormal, user function from a
 * header, displacement measured in shader-space units (transform of a vector length).
 */
#include "noises.h"

displacement
dented(
    float Km = 1;
    float frequency = 2;
    uniform float octaves = 6;
    float power = 3;)
{
    point PP = transform("shader", P) * frequency;
    float fw = filterwidthp(PP);
    float magnitude = pow(turbulence(PP, fw, octaves, 2, 0.5) * 0.5, power);
    normal Nshader = normalize(ntransform("shader", N));
    /* one shader-space unit along the normal, measured in current space */
    float unit = length(vtransform("shader", "current", vector Nshader));
    P -= Km * magnitude * unit * normalize(N);
    N = calculatenormal(P);
}
