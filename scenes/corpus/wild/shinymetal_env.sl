/* shinymetal_env: MaterialShinyMetal with the reflections.h environment parameters. */
#include "material.h"
surface shinymetal_env(float Ka = 1, Ks = 1, Kr = 0.5, roughness = 0.1, blur = 0;
                       DECLARE_DEFAULTED_ENVPARAMS)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * MaterialShinyMetal(Nf, Cs, Ka, Ks, Kr, roughness, blur, ENVPARAMS);
}
