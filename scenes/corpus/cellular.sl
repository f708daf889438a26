/*
 * cellular: Worley (cellular) noise: the distances to the nearest and second-nearest feature
 * points among the 27 neighbouring cells, giving cracked-earth or scales patterns.
 * Exercises: triple nested for loops, continue, a user function with two output parameters,
 * point arithmetic, cellnoise returning a point, distance().
 */
void worley(point p; float jitter; output float f1, f2)
{
    point cell = point(floor(xcomp(p)), floor(ycomp(p)), floor(zcomp(p)));
    float i, j, k;
    f1 = 1e6;
    f2 = 1e6;
    for (i = -1; i <= 1; i += 1) {
        for (j = -1; j <= 1; j += 1) {
            for (k = -1; k <= 1; k += 1) {
                point testcell = cell + vector(i, j, k);
                point feature = testcell + jitter * (vector cellnoise(testcell) - 0.5) + 0.5;
                float d = distance(feature, p);
                if (d >= f2)
                    continue;
                if (d < f1) {
                    f2 = f1;
                    f1 = d;
                } else {
                    f2 = d;
                }
            }
        }
    }
}

surface
cellular(
    float Ka = 1, Kd = .8, Ks = .2, roughness = .2;
    float frequency = 4, jitter = 1;
    float crackwidth = 0.06;
    color cellcolor = color(.75, .55, .35);
    color crackcolor = color(.15, .1, .05);)
{
    point PP = transform("shader", P) * frequency;
    float f1, f2;
    worley(PP, jitter, f1, f2);
    float crack = 1 - smoothstep(0, crackwidth, f2 - f1);
    color Ct = mix(cellcolor * (0.7 + 0.6 * f1), crackcolor, crack);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * (1 - crack) * specular(Nf, V, roughness));
}
