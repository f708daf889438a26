/* shadowray_aware: cheap shading for shadow rays and secondary rays (isshadowray, raylevel,
   rayinfo). */
surface shadowray_aware(float Kd = 0.8, Kr = 0.3)
{
    float depth = 0;
    rayinfo("depth", depth);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    if (isshadowray() != 0) {
        Ci = 0;
    } else {
        color C = Cs * Kd * diffuse(Nf);
        if (raylevel() < 1 && depth < 1)
            C += Kr * trace(P, reflect(normalize(I), Nf));
        Ci = Oi * C;
    }
}
