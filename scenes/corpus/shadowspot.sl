/*
 * shadowspot: a spotlight with a shadow map, a soft cone and a light category.
 * Exercises: illuminate with axis and angle, shadow() with "blur", "samples" and "bias" options,
 * output uniform string __category, uniform vector locals, smoothstep in the cone.
 */
light
shadowspot(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    point to = point "shader" (0, 0, 1);
    float coneangle = radians(30), conedeltaangle = radians(5);
    float beamdistribution = 2;
    string shadowname = "";
    float samples = 16, blur = 0.01, bias = 0.01;
    output uniform string __category = "spot";)
{
    uniform vector A = normalize(to - from);
    uniform float outer = cos(coneangle);
    uniform float inner = cos(coneangle - conedeltaangle);
    illuminate(from, A, coneangle) {
        float cosangle = (L . A) / length(L);
        float atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(outer, inner, cosangle);
        if (shadowname != "")
            atten *= 1 - shadow(shadowname, Ps, "samples", samples, "blur", blur, "bias", bias);
        Cl = atten * intensity * lightcolor;
    }
}
