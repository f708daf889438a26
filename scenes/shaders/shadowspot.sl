/*
 * shadowspot: the spot light of spotlight.sl with a shadow map (the shadowed spot light that
 * PRMan, Aqsis and Pixie ship beside the RISpec 3.2.1 Appendix A lights). With shadowname ""
 * it is exactly spotlight. The map is filtered over `width` times the lookup's footprint with
 * `samples` percentage-closer samples, widened by `blur` and offset by `bias`.
 */
light
shadowspot(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    point to = point "shader" (0, 0, 1);
    float coneangle = radians(30);
    float conedeltaangle = radians(5);
    float beamdistribution = 2;
    string shadowname = "";
    float samples = 16;
    float width = 1;
    float blur = 0;
    float bias = 0;)
{
    float atten, cosangle;
    uniform vector A = (to - from) / length(to - from);
    illuminate(from, A, coneangle) {
        cosangle = L . A / length(L);
        atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(cos(coneangle), cos(coneangle - conedeltaangle), cosangle);
        if (shadowname != "")
            atten *= 1 - shadow(shadowname, Ps, "samples", samples, "width", width,
                                "blur", blur, "bias", bias);
        Cl = atten * intensity * lightcolor;
    }
}
