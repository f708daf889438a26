/* spot_incident: a spotlight that reads I (the incident direction) and raylevel(). */
light spot_incident(float intensity = 1; color lightcolor = 1; point from = point "shader" (0, 0, 0);
                    point to = point "shader" (0, 0, 1); float coneangle = radians(30))
{
    vector A = normalize(to - from);
    float rim = raylevel() == 0 ? 1 : 0.5;
    illuminate(from, A, coneangle) {
        float d = normalize(L) . A;
        float view = abs(normalize(I) . A);
        Cl = intensity * lightcolor * smoothstep(cos(coneangle), 1, d) * rim * mix(0.9, 1, view) / (L . L);
    }
}
