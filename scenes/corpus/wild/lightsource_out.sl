/* lightsource_out: reads a light's output parameter into a uniform variable inside illuminance
   (the SIMD meaning: the value of the light being processed). */
surface lightsource_out(float Kd = 1)
{
    normal Nf = faceforward(normalize(N), I);
    color C = 0;
    uniform float lightkind = 0;
    illuminance(P, Nf, PI / 2) {
        if (lightsource("__kind", lightkind) == 0)
            lightkind = 0;
        C += Cl * (normalize(L) . Nf) * (lightkind == 1 ? 0.5 : 1);
    }
    Oi = Os;
    Ci = Oi * Cs * Kd * C;
}
