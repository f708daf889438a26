/* Extensions classic shaders use: texture channels, environment, matrices, arrays, printf,
 * message passing, gather, occlusion, rayinfo, break N / continue N. */
surface extras(string texname = "", envname = ""; float Kr = 0.5;
               float weights[3] = {0.25, 0.5, 0.25}; uniform float samples = 8;
               output varying color aov_occl = 0)
{
    color Ct = Cs;
    if (texname != "") {
        Ct *= color texture(texname, s, t, "blur", 0.01, "filter", "gaussian");
        float a = texture(texname[3], s, t);
        Ct *= a;
        float info[2];
        if (textureinfo(texname, "resolution", info) != 0)
            printf("%s is %f x %f\n", texname, info[0], info[1]);
    }
    normal Nf = faceforward(normalize(N), I);
    vector R = reflect(normalize(I), Nf);
    if (envname != "")
        Ct += Kr * color environment(envname, vtransform("world", R));
    matrix m = matrix "world" 1;
    matrix m2 = translate(m, vector(1, 2, 3)) * rotate(m, PI / 4, vector(0, 0, 1));
    point Pw = transform(m2, P);
    float d = determinant(m2) + comp(m2, 0, 1);
    setcomp(m, 3, 3, d);
    float i, j, acc = 0;
    for (i = 0; i < 3; i += 1) {
        for (j = 0; j < 3; j += 1) {
            if (j > i) continue 2;
            if (acc > 10) break 2;
            acc += weights[i] * weights[j];
        }
    }
    float occl = occlusion(P, Nf, samples, "maxdist", 10);
    aov_occl = color(occl);
    color hitc = 0, sum = 0;
    gather("illuminance", P, R, 0.2, samples, "surface:Ci", hitc) {
        sum += hitc;
    } else {
        sum += color(0.1);
    }
    float depth = 0;
    rayinfo("depth", depth);
    float hasid = 0;
    string name = "";
    hasid = attribute("identifier:name", name);
    float kd = 0.5;
    surface("Kd", kd);
    Oi = Os;
    Ci = Os * Ct * (1 - occl) * acc + sum / samples + color(xcomp(Pw) * 0, depth * 0, hasid * kd * 0);
}
