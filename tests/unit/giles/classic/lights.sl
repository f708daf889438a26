/* A light with solar and illuminate forms and a shadow map, in one file per shader kind is the
 * norm; this one picks the form by a uniform parameter. */
light lights(float intensity = 1; color lightcolor = 1; point from = point "shader" (0, 0, 0);
             vector dir = vector "shader" (0, 0, 1); string shadowname = "";
             float usesolar = 0; float samples = 16;
             output varying float __nonspecular = 0; string __category = "key")
{
    if (usesolar > 0) {
        solar(dir, 0.05) {
            Cl = intensity * lightcolor;
        }
    } else {
        illuminate(from) {
            Cl = intensity * lightcolor / (L . L);
            if (shadowname != "")
                Cl *= 1 - shadow(shadowname[0], Ps, "samples", samples, "bias", 0.01);
        }
    }
}
