/*
 * toon: cel shading with a hand-written illuminance loop. Each light's diffuse term is quantized
 * into `bands` flat steps, a hard specular dot is added where the half-angle term is high, and
 * a dark outline appears where the surface turns away from the eye.
 * Data flow: illuminance over the lights (L, Cl) -> banded diffuse + hard highlight -> outline -> Ci.
 */
surface
toon(
    float Ka = 0.5, Kd = 1, Ks = 1;
    float bands = 3;
    float shininess = 0.97;
    float outline = 0.25;
    color outlinecolor = color(0.05, 0.05, 0.08);)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color diff = 0;
    color spec = 0;

    illuminance(P, Nf, PI / 2) {
        vector Ln = normalize(L);
        float ndotl = Nf . Ln;
        float level = floor(ndotl * bands + 0.5) / bands;
        diff += Cl * level;
        vector H = normalize(Ln + V);
        if (Nf . H > shininess)
            spec += Cl;
    }

    color Ct = Cs * (Ka * ambient() + Kd * diff) + Ks * spec;
    float facing = abs(Nf . V);
    if (facing < outline)
        Ct = outlinecolor;
    Oi = Os;
    Ci = Os * Ct;
}
