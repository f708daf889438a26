/*
 * paintedplastic: the standard painted plastic surface (RISpec 3.2.1 Appendix A.2.6).
 * plastic whose diffuse colour is multiplied by a texture map looked up at (s,t).
 * Decision (empty texturename): the lookup is skipped and the texture colour is 1 when
 * texturename is "", so the shader is exactly `plastic` without a map (the spec's rule for
 * renderers without texture mapping; Aqsis does the same).
 */
surface
paintedplastic(
    float Ka = 1;
    float Kd = .5;
    float Ks = .5;
    float roughness = .1;
    color specularcolor = 1;
    string texturename = "";)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color Ct = 1;
    if (texturename != "")
        Ct = color texture(texturename);
    Oi = Os;
    Ci = Os * (Cs * Ct * (Ka * ambient() + Kd * diffuse(Nf)) +
               specularcolor * Ks * specular(Nf, V, roughness));
}
