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
        float occluded = 0;
        /* One shadow() per face with a uniform name: the points of a grid may use different
           faces (slander looks a varying texture name up by its first point's value). */
        if (ax >= ay && ax >= az) {
            if (xcomp(Lw) > 0) {
                if (sfpx != "") occluded = shadow(sfpx, Ps, "samples", samples, "width", width,
                                                  "blur", blur, "bias", bias);
            } else if (sfnx != "")
                occluded = shadow(sfnx, Ps, "samples", samples, "width", width, "blur", blur,
                                  "bias", bias);
        } else if (ay >= az) {
            if (ycomp(Lw) > 0) {
                if (sfpy != "") occluded = shadow(sfpy, Ps, "samples", samples, "width", width,
                                                  "blur", blur, "bias", bias);
            } else if (sfny != "")
                occluded = shadow(sfny, Ps, "samples", samples, "width", width, "blur", blur,
                                  "bias", bias);
        } else {
            if (zcomp(Lw) > 0) {
                if (sfpz != "") occluded = shadow(sfpz, Ps, "samples", samples, "width", width,
                                                  "blur", blur, "bias", bias);
            } else if (sfnz != "")
                occluded = shadow(sfnz, Ps, "samples", samples, "width", width, "blur", blur,
                                  "bias", bias);
        }
        Cl = (1 - occluded) * intensity * lightcolor / (L . L);
    }
}
