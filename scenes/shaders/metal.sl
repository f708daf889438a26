/*
 * metal: the standard metal surface (RISpec 3.2.1 Appendix A.2.3).
 * Specular only, tinted by the surface colour.
 * Decision: the specular lobe is the renderer's specularbrdf(); images differ from other
 * renderers' by design (see scenes/README.md).
 */
surface
metal(
    float Ka = 1;
    float Ks = 1;
    float roughness = .1;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Ks * specular(Nf, V, roughness));
}
