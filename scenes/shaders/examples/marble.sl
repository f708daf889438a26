/*
 * marble: veined marble from turbulence-perturbed stripes through a spline colour ramp.
 * Data flow: P (shader space) -> turbulence loop (turb) -> stripe phase -> spline ramp (Ct)
 *            -> polished lighting (diffuse + tight specular).
 */
surface
marble(
    float Ka = 1, Kd = 0.75, Ks = 0.5, roughness = 0.05;
    float veinfreq = 1.2;
    float turbulence = 3;
    float txtscale = 1;
    color specularcolor = 1;)
{
    point PP = transform("shader", P) * txtscale;

    /* four octaves of turbulence */
    float turb = 0;
    float scale = 1;
    uniform float i;
    for (i = 0; i < 4; i += 1) {
        turb += scale * abs(float noise(PP / scale) - 0.5);
        scale *= 0.5;
    }

    float phase = sin((xcomp(PP) + turbulence * turb) * veinfreq * PI);
    float x = clamp(0.5 + 0.5 * phase, 0, 1);
    color Ct = spline(x,
                      color(0.80, 0.78, 0.72),
                      color(0.80, 0.78, 0.72),
                      color(0.85, 0.83, 0.78),
                      color(0.60, 0.55, 0.50),
                      color(0.92, 0.90, 0.86),
                      color(0.30, 0.26, 0.24),
                      color(0.88, 0.86, 0.82),
                      color(0.88, 0.86, 0.82));

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) +
               specularcolor * Ks * specular(Nf, V, roughness));
}
