/*
 * pointlight: the standard point light (RISpec 3.2.1 Appendix A.3.3).
 * Light radiates from `from` in all directions and falls off as 1/distance^2.
 */
light
pointlight(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);)
{
    illuminate(from)
        Cl = intensity * lightcolor / (L . L);
}
