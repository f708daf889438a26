/* alpha_param: a surface parameter named alpha (a predefined variable only in imagers). */
surface alpha_param(float alpha = 0.5; float Kd = 1)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = alpha;
    Ci = Oi * Cs * Kd * diffuse(Nf);
}
