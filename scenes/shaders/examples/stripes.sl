/*
 * stripes: candy stripes along s, shaded differently on each side of a varying if/else: the
 * coloured stripes are glossy plastic, the white stripes are matte. Stepping through it shows
 * the running mask split between the two branches.
 * Data flow: s -> stripe test -> (glossy branch | matte branch) -> Ci.
 */
surface
stripes(
    float Ka = 1, Kd = 0.6, Ks = 0.6, roughness = 0.08;
    float frequency = 10;
    float fuzz = 0.04;
    color stripecolor = color(0.85, 0.10, 0.12);
    color backcolor = color(0.95, 0.95, 0.92);)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);

    float x = mod(s * frequency + t * 2, 1);
    float edge = smoothstep(0.5 - fuzz, 0.5 + fuzz, x) - smoothstep(1 - fuzz, 1, x);
    color Ct;
    if (x < 0.5) {
        Ct = mix(stripecolor, backcolor, edge);
        Ci = Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness);
    } else {
        Ct = mix(stripecolor, backcolor, edge);
        Ci = Ct * (Ka * ambient() + Kd * diffuse(Nf));
    }
    Oi = Os;
    Ci *= Os;
}
