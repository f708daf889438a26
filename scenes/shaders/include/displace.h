/*
 * displace.h: displacement helpers of the classic collections (Advanced RenderMan), written for
 * Buffy with the same names, arguments and meaning.
 *
 *   Displace(dir, space, amp, truedisp)
 *       moves the surface by amp along the direction dir, measured in the given space ("shader",
 *       "object", "world", "current"): P itself when truedisp != 0 (a displacement shader), else
 *       only the shading normal (bump mapping). Returns the new normal, which it also sets in N.
 *   DisplaceNormal(dir, space, amp): the normal Displace would give, P unchanged.
 */
#ifndef DISPLACE_H
#define DISPLACE_H 1

normal Displace(vector dir; string space; float amp; float truedisp)
{
    extern point P;
    extern normal N;
    vector dirsp = vtransform(space, dir);
    float spacescale = length(dirsp);
    vector Ndisp = normalize(dir) * (amp / max(spacescale, 1.0e-6)) * length(vtransform(space, normalize(dir)));
    point Pnew = P + Ndisp;
    normal Nnew = calculatenormal(Pnew);
    /* keep the original orientation of N */
    if (Nnew . N < 0) Nnew = -Nnew;
    if (truedisp != 0) P = Pnew;
    N = Nnew;
    return Nnew;
}

normal DisplaceNormal(vector dir; string space; float amp)
{
    extern point P;
    extern normal N;
    vector Ndisp = normalize(dir) * amp * length(vtransform(space, normalize(dir)));
    normal Nnew = calculatenormal(P + Ndisp);
    if (Nnew . N < 0) Nnew = -Nnew;
    return Nnew;
}

#endif
