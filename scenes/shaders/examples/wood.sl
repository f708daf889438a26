/*
 * wood: concentric growth rings around the shader-space z axis, wobbled by noise, with
 * light early wood and dark late wood and a fine grain.
 * Data flow: P (shader space) -> noise-perturbed radius -> ring fraction -> colour mix -> lighting.
 */
surface
wood(
    float Ka = 1, Kd = 0.75, Ks = 0.25, roughness = 0.12;
    float ringscale = 12;
    float wobble = 0.25;
    float grainscale = 60;
    color lightwood = color(0.72, 0.48, 0.26);
    color darkwood = color(0.38, 0.20, 0.09);)
{
    point PP = transform("shader", P);
    point Pw = PP + wobble * (vector noise(PP * 2) - 0.5);

    float r = sqrt(xcomp(Pw) * xcomp(Pw) + ycomp(Pw) * ycomp(Pw)) * ringscale;
    r += 0.3 * float noise(r);
    float ring = mod(r, 1);
    float late = smoothstep(0.55, 0.85, ring) - smoothstep(0.9, 1.0, ring);

    float grain = float noise(PP * grainscale);
    color Ct = mix(lightwood, darkwood, late) * (0.85 + 0.3 * grain);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * (1 - 0.5 * late) * specular(Nf, V, roughness));
}
