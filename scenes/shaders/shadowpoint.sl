/*
 * shadowpoint: the point light of pointlight.sl with six shadow maps, one per world axis
 * direction (the shadowed point light PRMan, Aqsis and Pixie ship; their parameter names
 * sfpx ... sfnz). Each map is rendered from `from` with a 90-degree perspective camera looking
 * along that world axis (+x, -x, +y, -y, +z, -z) and made with MakeShadow. A surface point is
 * looked up in the map of the axis its direction from the light is largest along; a face
 * whose name is "" casts no shadow. With every name "" it is exactly pointlight.
 */
light
shadowpoint(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    string sfpx = "";
    string sfnx = "";
    string sfpy = "";
    string sfny = "";
    string sfpz = "";
    string sfnz = "";
    float samples = 16;
    float width = 1;
    float blur = 0;
    float bias = 0;)
{
    illuminate(from) {
        vector Lw = vtransform("world", L);  /* from the light to the surface point */
        float ax = abs(xcomp(Lw)), ay = abs(ycomp(Lw)), az = abs(zcomp(Lw));
        /* A varying name: the points of one grid may look up different faces. */
        string face;
        if (ax >= ay && ax >= az)
            face = xcomp(Lw) > 0 ? sfpx : sfnx;
        else if (ay >= az)
            face = ycomp(Lw) > 0 ? sfpy : sfny;
        else
            face = zcomp(Lw) > 0 ? sfpz : sfnz;
        float unshadowed = 1;
        if (face != "")
            unshadowed = 1 - shadow(face, Ps, "samples", samples, "width", width, "blur", blur,
                                    "bias", bias);
        Cl = unshadowed * intensity * lightcolor / (L . L);
    }
}
