/*
 * shadowdistant: the distant light of distantlight.sl with a shadow map (the shadowed distant
 * light PRMan, Aqsis and Pixie ship beside the RISpec 3.2.1 Appendix A lights; their parameter
 * names). With shadowname "" it is exactly distantlight. The map (rendered from the light with an
 * orthographic projection, made with MakeShadow) is filtered over `width` times the lookup's
 * footprint with `samples` percentage-closer samples, widened by `blur` and offset by `bias`.
 */
light
shadowdistant(
    float intensity = 1;
    color lightcolor = 1;
    point from = point "shader" (0, 0, 0);
    point to = point "shader" (0, 0, 1);
    string shadowname = "";
    float samples = 16;
    float width = 1;
    float blur = 0;
    float bias = 0;)
{
    solar(to - from, 0) {
        Cl = intensity * lightcolor;
        if (shadowname != "")
            Cl *= 1 - shadow(shadowname, Ps, "samples", samples, "width", width, "blur", blur,
                             "bias", bias);
    }
}
