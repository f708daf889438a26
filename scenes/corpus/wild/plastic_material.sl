/* plastic_material: MaterialPlastic, MaterialRoughMetal, MaterialMatte chosen by a parameter. */
#include "material.h"
surface plastic_material(float Ka = 1, Kd = 0.5, Ks = 0.5, roughness = 0.1; float which = 0;
                         color specularcolor = 1)
{
    normal Nf = faceforward(normalize(N), I);
    color C;
    if (which == 0)
        C = MaterialPlastic(Nf, Cs, Ka, Kd, Ks, roughness);
    else if (which == 1)
        C = MaterialRoughMetal(Nf, Cs, Ka, Kd, Ks, roughness);
    else
        C = MaterialMatte(Nf, Cs, Ka, Kd);
    Oi = Os;
    Ci = Oi * C;
}
