/*
 * project.h: texture projections of the classic collections (Advanced RenderMan), written for
 * Buffy with the same names, arguments and meaning.
 *
 *   ProjectTo2D(projection, P, whichspace, xform, ss, tt)
 *       2D texture coordinates of P for the projection "st" (the surface's s, t), "planar"
 *       (x, y of P in the space), "perspective" (x/z, y/z), "spherical" (longitude, latitude in
 *       [0,1]) or "cylindrical" (angle, height); P is taken to whichspace, then by xform.
 *       Returns 1 for a known projection, else 0 (ss, tt = s, t).
 *   GetColorTextureAndAlpha(texname, projection, P, whichspace, xform, blur, alphachannel, Ct, alpha)
 *       Ct = the colour texture at the projected coordinates; alpha = channel alphachannel
 *       (or 1 when alphachannel < 0). Returns 1 when a texture name is given.
 *   ApplyColorTextureOver(basecolor, texname, projection, P, whichspace, xform, blur)
 *       basecolor with the texture composited over it by its alpha (channel 3).
 *   ApplyFloatTextureOver(baseval, texname, projection, P, whichspace, xform, blur)
 */
#ifndef PROJECT_H
#define PROJECT_H 1

float ProjectTo2D(string projection; point P; string whichspace; matrix xform;
                  output float ss, tt)
{
    extern float s, t;
    point Pproj = transform(xform, transform(whichspace, P));
    float known = 1;
    ss = s;
    tt = t;
    if (projection == "st") {
        ss = s;
        tt = t;
    } else if (projection == "planar") {
        ss = xcomp(Pproj);
        tt = ycomp(Pproj);
    } else if (projection == "perspective") {
        float z = max(zcomp(Pproj), 1.0e-6);
        ss = xcomp(Pproj) / z;
        tt = ycomp(Pproj) / z;
    } else if (projection == "spherical") {
        vector V = normalize(vector Pproj);
        ss = (-atan(ycomp(V), xcomp(V)) + PI) / (2 * PI);
        tt = 0.5 - asin(clamp(zcomp(V), -1, 1)) / PI;
    } else if (projection == "cylindrical") {
        ss = (-atan(ycomp(Pproj), xcomp(Pproj)) + PI) / (2 * PI);
        tt = zcomp(Pproj);
    } else {
        known = 0;
    }
    return known;
}

float GetColorTextureAndAlpha(string texname, projection; point P; string whichspace;
                              matrix xform; float blur; float alphachannel;
                              output color Ct; output float alpha)
{
    float ok = 0;
    Ct = 0;
    alpha = 0;
    if (texname != "") {
        float ss, tt;
        ProjectTo2D(projection, P, whichspace, xform, ss, tt);
        Ct = color texture(texname, ss, tt, "blur", blur);
        alpha = 1;
        if (alphachannel >= 0)
            alpha = float texture(texname[alphachannel], ss, tt, "blur", blur, "fill", 1);
        ok = 1;
    }
    return ok;
}

color ApplyColorTextureOver(color basecolor; string texname, projection; point P;
                            string whichspace; matrix xform; float blur)
{
    color Ct;
    float alpha;
    color C = basecolor;
    if (GetColorTextureAndAlpha(texname, projection, P, whichspace, xform, blur, 3, Ct, alpha) != 0)
        C = Ct + (1 - alpha) * basecolor;
    return C;
}

float ApplyFloatTextureOver(float baseval; string texname, projection; point P;
                            string whichspace; matrix xform; float blur)
{
    float val = baseval;
    if (texname != "") {
        float ss, tt;
        ProjectTo2D(projection, P, whichspace, xform, ss, tt);
        float f = float texture(texname, ss, tt, "blur", blur);
        float alpha = float texture(texname[1], ss, tt, "blur", blur, "fill", 1);
        val = f + (1 - alpha) * baseval;
    }
    return val;
}

#endif
