/* clay: MaterialClay from material.h (Oren-Nayar rough diffuse). */
#include "material.h"
surface clay(float Ka = 1, Kd = 0.8, roughness = 0.5)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * MaterialClay(Nf, Cs, Ka, Kd, roughness);
}
