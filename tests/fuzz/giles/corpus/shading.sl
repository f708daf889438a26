/* illuminance with category and cone, lightsource(), texture channel, spaces and matrices */
surface shading(string map = "grid.tx"; float Kd = 0.8)
{
    normal Nf = faceforward(normalize(N), I);
    color C = 0;
    illuminance("-fill", P, Nf, PI / 2) {
        float ns = 0;
        lightsource("__nonspecular", ns);
        C += Cl * (1 - ns) * (normalize(L) . Nf);
    }
    float alpha = texture(map[3], s, t, "blur", 0.01);
    point Pw = transform("world", P);
    matrix m = matrix "object" 1;
    Ci = Kd * C * alpha * color "hsv" (0.5, 1, 1) + color(xcomp(Pw), determinant(m), 0);
}
