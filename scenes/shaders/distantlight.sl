/*
 * distantlight: the standard distant light (RISpec 3.2.1 Appendix A.3.2).
 * Parallel light along (to - from), both given in "shader" space.
 * Decision: the spec listing is missing the `)` that closes the parameter list; added here.
 */
light
distantlight(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    point to = point "shader" (0, 0, 1);)
{
    solar(to - from, 0.0)
        Cl = intensity * lightcolor;
}
