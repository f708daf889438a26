/* extern_nested: nested functions reading and writing the enclosing shader's variables. */
surface extern_nested(float Kd = 0.8, freq = 3)
{
    float total = 0;
    color tint = 1;
    float layer(float f) {
        extern float total;
        extern float s, t;
        float v = 0.5 + 0.5 * sin(s * f * 2 * PI) * sin(t * f * 2 * PI);
        total += v;
        return v;
    }
    void tinted(float amount) {
        extern color tint;
        extern float Kd;
        tint = mix(tint, color(1, 0.5, 0.2), amount * Kd);
    }
    float a = layer(freq), b = layer(freq * 2);
    tinted(a * b);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Oi * Cs * tint * (total / 2) * diffuse(Nf);
}
