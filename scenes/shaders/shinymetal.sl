/*
 * shinymetal: the standard shiny metal surface (RISpec 3.2.1 Appendix A.2.4).
 * metal plus a reflection looked up in an environment map, in world space.
 * Decision (empty texturename): the spec's code calls environment() unconditionally; here the
 * lookup is skipped when texturename is "" so the shader is exactly `metal` without a map
 * (the spec's own rule for renderers without environment mapping, and what Aqsis does).
 */
surface
shinymetal(
    float Ka = 1;
    float Ks = 1;
    float Kr = 1;
    float roughness = .1;
    string texturename = "";)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    vector D = reflect(I, normalize(Nf));
    D = vtransform("current", "world", D);
    color env = 0;
    if (texturename != "")
        env = color environment(texturename, D);
    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Ks * specular(Nf, V, roughness) + Kr * env);
}
