/*
 * spotlight: the standard spot light (RISpec 3.2.1 Appendix A.3.4).
 * A cone of half-angle coneangle around (to - from), softened over conedeltaangle at its edge,
 * with cos^beamdistribution falloff across the beam and 1/distance^2 falloff along it.
 */
light
spotlight(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    point to = point "shader" (0, 0, 1);
    float coneangle = radians(30);
    float conedeltaangle = radians(5);
    float beamdistribution = 2;)
{
    float atten, cosangle;
    uniform vector A = (to - from) / length(to - from);
    illuminate(from, A, coneangle) {
        cosangle = L . A / length(L);
        atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(cos(coneangle), cos(coneangle - conedeltaangle), cosangle);
        Cl = atten * intensity * lightcolor;
    }
}
