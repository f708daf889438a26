/* light shader forms: illuminate with a cone, solar, output parameters */
light lights(float intensity = 1; point from = point "shader" (0, 0, 0);
             vector axis = (0, 0, 1); float angle = 0.5;
             output varying float __nonspecular = 0)
{
    if (intensity > 1) {
        illuminate(from, axis, angle) {
            Cl = intensity / (L . L);
        }
    } else {
        solar() {
            Cl = color(intensity);
            __nonspecular = 1;
        }
    }
}
