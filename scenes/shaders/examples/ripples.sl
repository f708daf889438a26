/*
 * ripples: concentric decaying waves around a centre in (s,t), a displacement shader that moves
 * P along the normal and recomputes N with calculatenormal (the 3.2 way; bump() is gone).
 * Data flow: (s,t) -> distance to centre -> damped sine height -> P += height * Nn -> N.
 */
displacement
ripples(
    float amplitude = 0.03;
    float wavelength = 0.08;
    float damping = 3;
    float centers = 0.5, centert = 0.5;)
{
    float ds = s - centers;
    float dt = t - centert;
    float r = sqrt(ds * ds + dt * dt);
    float height = amplitude * sin(2 * PI * r / wavelength) * exp(-damping * r);
    normal Nn = normalize(N);
    P += height * Nn;
    N = calculatenormal(P);
}
