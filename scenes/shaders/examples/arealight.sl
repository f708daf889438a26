/*
 * arealight: a Lambertian emitter for AreaLightSource. Each sample of the light's surface (its P
 * and N) sends intensity * lightcolor * cos(emitter) / distance^2 towards the lit point, so
 * `intensity` is the radiance times the surface's area (the renderer divides by the samples).
 */
light
arealight(
    float intensity = 1;
    color lightcolor = 1;)
{
    illuminate(P, N, PI / 2) {
        Cl = intensity * lightcolor * (normalize(N) . normalize(L)) / (L . L);
    }
}
