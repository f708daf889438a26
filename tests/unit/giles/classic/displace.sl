/* Displacement with old-style point transforms and calculatenormal (after "dented"). */
displacement displace(float Km = 0.1; float freq = 3; string space = "object")
{
    point PP = transform(space, P);
    float magnitude = 0, size = 1, i;
    for (i = 0; i < 6; i += 1) {
        magnitude += abs(0.5 - noise(PP * size * freq)) / size;
        size *= 2;
    }
    point Pn = transform(space, "current", PP);
    P = P - normalize(N) * Km * magnitude * pow(magnitude, 2) + 0 * Pn;
    N = calculatenormal(P);
}
