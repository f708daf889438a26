/*
 * palette_plastic: plastic whose colour is picked per cell from a palette given as an array
 * parameter, or blended along a spline through the same array.
 * Exercises: array shader parameters with array defaults, array indexing with a varying index,
 * the spline array form with a basis name, local arrays, a for loop over an array, cellnoise.
 */
surface
palette_plastic(
    float Ka = 1, Kd = .5, Ks = .5, roughness = .1;
    color palette[5] = { color(.9, .2, .2), color(.95, .6, .1), color(.95, .9, .3),
                         color(.2, .6, .3), color(.2, .35, .8) };
    float weights[5] = { 1, 1, 1, 1, 1 };
    float frequency = 6;
    float smooth = 0;)
{
    /* normalize the weights into a cumulative table */
    float cumulative[5];
    float total = 0, i;
    for (i = 0; i < 5; i += 1)
        total += weights[i];
    float running = 0;
    for (i = 0; i < 5; i += 1) {
        running += weights[i] / max(total, 1e-6);
        cumulative[i] = running;
    }

    color Ct;
    if (smooth > 0) {
        Ct = spline("linear", mod(s * frequency, 1), palette);
    } else {
        float pick = float cellnoise(floor(s * frequency), floor(t * frequency));
        float index = 4;
        for (i = 4; i >= 0; i -= 1)
            if (pick < cumulative[i])
                index = i;
        Ct = palette[index];
    }

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness));
}
