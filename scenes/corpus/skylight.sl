/*
 * skylight: ambient-only light from an environment, and a solar light with no arguments.
 * Exercises: solar() with no axis (light from every direction), environment of -L, the
 * nondiffuse/nonspecular conventions as output parameters.
 */
light
skylight(
    float intensity = 1;
    color skycolor = color(0.6, 0.7, 1.0);
    string envname = "";
    output uniform float __nonspecular = 1;)
{
    solar() {
        color c = skycolor;
        if (envname != "")
            c = color environment(envname, -L);
        Cl = intensity * c;
    }
}
