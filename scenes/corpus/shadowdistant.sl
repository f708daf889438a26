/*
 * shadowdistant: a distant light with an optional shadow map, tagged nonspecular-capable.
 * Exercises: solar with axis and zero angle, shadow() with the channel selector, output
 * parameters read by surfaces through lightsource(): __nonspecular, __category.
 */
light
shadowdistant(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    point to = point "shader" (0, 0, 1);
    string shadowname = "";
    float width = 1;
    output uniform float __nonspecular = 0;
    output uniform string __category = "key";)
{
    solar(to - from, 0) {
        float unshadowed = 1;
        if (shadowname != "")
            unshadowed = 1 - shadow(shadowname[0], Ps, "width", width);
        Cl = intensity * lightcolor * unshadowed;
    }
}
