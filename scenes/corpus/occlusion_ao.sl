/*
 * occlusion_ao: ambient occlusion by gathering rays over the hemisphere (the common PRMan/BMRT
 * extension), falling back to the classic ambient() when ray tracing is off; tinted by the
 * environment in the unoccluded direction.
 * Exercises: gather with an else branch and an output "ray:length" token, occlusion() with
 * token options, environment of a computed direction, the same local name in sibling blocks.
 */
surface
occlusion_ao(
    float Ka = 1, Kd = .6;
    float samples = 32;
    float maxdist = 10;
    float usegather = 1;
    string envname = "";)
{
    normal Nf = faceforward(normalize(N), I);
    float hits = 0, misses = 0;
    color ambientcolor;

    if (usegather > 0) {
        float raylength = 0;
        gather("illuminance", P, Nf, PI / 2, samples, "maxdist", maxdist,
               "ray:length", raylength) {
            hits += 1;
        } else {
            misses += 1;
        }
        float occ = hits / max(hits + misses, 1);
        ambientcolor = (1 - occ) * color(1, 1, 1);
    } else {
        float occ = occlusion(P, Nf, samples, "maxdist", maxdist);
        ambientcolor = (1 - occ) * ambient();
    }

    if (envname != "")
        ambientcolor *= color environment(envname, vtransform("world", Nf));

    Oi = Os;
    Ci = Os * Cs * (Ka * ambientcolor + Kd * diffuse(Nf));
}
