/*
 * message_passing: a surface that asks the renderer and the other shaders on its primitive for
 * information: the displacement shader's output `height`, each light's __category and
 * __nonspecular, the object's name, the image format, the renderer's name; it prints a report
 * once per grid when `verbose` is set.
 * Exercises: displacement(), lightsource() inside illuminance, attribute(), option(),
 * rendererinfo(), shadername(), printf, format, concat, match, string locals.
 */
surface
message_passing(
    float Ka = 1, Kd = .6, Ks = .4, roughness = .1;
    float verbose = 0;
    color lowcolor = color(.2, .3, .6), highcolor = color(.9, .8, .6);
    output varying float litcount = 0;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);

    /* the height written by a displacement shader such as corpus/lumpy.sl, if any */
    float height = 0;
    float hasheight = displacement("height", height);
    color Ct = (hasheight != 0) ? mix(lowcolor, highcolor, clamp(height * 10, 0, 1)) : Cs;

    color diff = 0, spec = 0;
    illuminance(P, Nf, PI / 2) {
        float nonspec = 0;
        string category = "";
        lightsource("__nonspecular", nonspec);
        lightsource("__category", category);
        vector Ln = normalize(L);
        diff += Cl * (Ln . Nf);
        if (nonspec < 1 && match("spot|key", category) == 0)
            spec += Cl * specularbrdf(Ln, Nf, V, roughness);
        else if (nonspec < 1)
            spec += 1.5 * Cl * specularbrdf(Ln, Nf, V, roughness);
        litcount += 1;
    }

    if (verbose > 0) {
        uniform string objname = "";
        uniform float fmt[3] = { 0, 0, 0 };
        uniform string renderer = "";
        uniform float shadingrate = 1;
        attribute("identifier:name", objname);
        attribute("ShadingRate", shadingrate);
        option("Format", fmt);
        rendererinfo("renderer", renderer);
        string who = concat(shadername(), " on ", objname, " (surface ",
                            shadername("surface"), ")");
        string size = format("%fx%f", fmt[0], fmt[1]);
        printf("%s in %s rendered by %s at rate %f\n", who, size, renderer, shadingrate);
        printf("first colour %c, normal %p\n", Ct, Nf);
    }

    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diff) + Ks * spec);
}
