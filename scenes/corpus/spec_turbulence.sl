/*
 * spec_turbulence: the turbulence idea of RISpec section 16.1 rewritten: octaves of noise in a
 * named coordinate system, stopping at the filter width (a varying while loop), used as opacity.
 * Exercises: transform to a named space, area(), while with a varying condition, premultiplied Ci.
 */
surface
spec_turbulence(float Kd = .8, Ka = .2; string space = "shader")
{
    float a, scale, sum;
    point M;

    M = transform(space, P);
    scale = 1;
    sum = 0;
    a = sqrt(area(M));
    while (a < scale) {
        sum += scale * float noise(M / scale);
        scale *= 0.5;
    }
    Oi = clamp(sum, 0, 1);
    Ci = Cs * Oi * (Ka + Kd * (I . N) * (I . N) / ((I . I) * (N . N)));
}
