/*
 * ambientlight: the standard ambient light (RISpec 3.2.1 Appendix A.3.1).
 * No illuminate or solar block, so it is non-directional and only feeds ambient().
 */
light
ambientlight(
    float intensity = 1;
    color lightcolor = 1;)
{
    Cl = intensity * lightcolor;
}
