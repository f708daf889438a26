/* glass_material: MaterialGlass (fresnel reflection and refraction through SampleEnvironment). */
#include "material.h"
surface glass_material(float Ka = 0.2, Kd = 0, Ks = 0.5, roughness = 0.05, Kr = 1, reflblur = 0,
                       Kt = 1, refrblur = 0, eta = 1.5; DECLARE_DEFAULTED_ENVPARAMS)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = 1;
    Ci = MaterialGlass(Nf, Cs, Ka, Kd, Ks, roughness, Kr, reflblur, Kt, refrblur, eta, ENVPARAMS);
}
