/* projected_decal: a decal applied over the base colour through project.h projections. */
#include "project.h"
surface projected_decal(string texturename = ""; string projection = "planar";
                        string whichspace = "shader"; matrix xform = 1; float blur = 0;
                        float Kd = 0.8)
{
    color base = ApplyColorTextureOver(Cs, texturename, projection, P, whichspace, xform, blur);
    float ss, tt;
    float ok = ProjectTo2D("spherical", P, "object", xform, ss, tt);
    base *= mix(0.8, 1, ok * smoothstep(0.4, 0.6, ss));
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * base * Kd * diffuse(Nf);
}
