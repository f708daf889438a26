/*
 * groundfog: fog that is thick near the ground and thins with height, integrated analytically
 * along the ray (the density falls off exponentially with world-space height).
 * Exercises: a volume shader, transform to "world", conditional on a small denominator, mix.
 */
volume
groundfog(
    float density = 0.5;
    float falloff = 1.5;
    float groundheight = 0;
    color fogcolor = color(0.75, 0.78, 0.8);)
{
    point Pw = transform("world", P);
    point Ew = transform("world", P - I);
    float h0 = ycomp(Ew) - groundheight;
    float h1 = ycomp(Pw) - groundheight;
    float len = length(Pw - Ew);
    float dh = h1 - h0;
    float optical;
    if (abs(dh) < 1e-4)
        optical = density * len * exp(-falloff * h0);
    else
        optical = density * len * (exp(-falloff * h0) - exp(-falloff * h1)) / (falloff * dh);
    float d = 1 - exp(-max(optical, 0));
    Ci = mix(Ci, fogcolor, d);
    Oi = mix(Oi, color 1, d);
}
