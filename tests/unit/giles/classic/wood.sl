/* Wood rings (after the classic "wood" of the RenderMan Repository), written for Buffy. */
surface wood(float Ka = 1, Kd = 0.75, Ks = 0.4, roughness = 0.1;
             float ringscale = 10, grainscale = 60;
             color lightwood = color(0.57, 0.292, 0.125), darkwood = color(0.275, 0.15, 0.06);
             string shadingspace = "shader")
{
    point PP = transform(shadingspace, P);
    PP += noise(PP);
    float r = ringscale * sqrt(xcomp(PP) * xcomp(PP) + zcomp(PP) * zcomp(PP));
    r += abs(noise(r));
    r -= floor(r);
    r = smoothstep(0, 0.8, r) - smoothstep(0.83, 1.0, r);
    color Cwood = mix(lightwood, darkwood, r);
    float grain = noise(PP * grainscale) * 0.5;
    Cwood *= (1 - 0.3 * grain);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * (Cwood * (Ka * ambient() + Kd * diffuse(Nf)) +
               (0.3 * r + 0.7) * Ks * specular(Nf, -normalize(I), roughness));
}
