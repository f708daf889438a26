/*
 * bumpy: the standard bumpy displacement (RISpec 3.2.1 Appendix A.5.1).
 * Moves P along the normal by Km times a float texture at (s,t), then recomputes N.
 * Decisions:
 *  - parameter name: Appendix A's code says `Km`, Table 4.9 (and RI_AMPLITUDE) say `amplitude`.
 *    Both are accepted: the displacement is Km * amplitude * texture, both defaulting to 1, so a
 *    RIB that sets either one gets what it asked for.
 *  - empty texturename: no lookup and no displacement (P and N are left as they are), since the
 *    spec's unconditional lookup would read a file named "".
 */
displacement
bumpy(
    float Km = 1;
    float amplitude = 1;
    string texturename = "";)
{
    if (texturename != "") {
        float amp = Km * amplitude * float texture(texturename, s, t);
        P += amp * normalize(N);
        N = calculatenormal(P);
    }
}
