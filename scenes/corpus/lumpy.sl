/*
 * lumpy: the RISpec section 14.1 idea of a displacement shader with an output variable: noise
 * lumps whose height is published for the surface shader to read with displacement("height", h).
 * Exercises: output varying shader parameter, displacement, calculatenormal, noise of a point.
 */
displacement
lumpy(
    float a = 0.05;
    float frequency = 4;
    output varying float height = 0;)
{
    float h = a * (float noise(transform("shader", P) * frequency) - 0.5);
    P += h * normalize(N);
    N = calculatenormal(P);
    height = h;
}
