/*
 * loop_control: a sparkle pattern found by searching nested loops: for each of a few layers,
 * scan candidate glints and stop early with multi-level break and continue.
 * Exercises: break N and continue N (levels), while inside for, varying loop exits, a uniform
 * outer loop with a varying inner loop, early-out flags.
 */
surface
loop_control(
    float Ka = 1, Kd = .7;
    float layers = 4;
    float candidates = 6;
    float threshold = 0.92;
    color glint = color(1, 0.95, 0.8);)
{
    float found = 0;
    float layer, c;
    float sparkle = 0;
    for (layer = 0; layer < layers; layer += 1) {
        float freq = 8 * pow(2, layer);
        c = 0;
        while (c < candidates) {
            float n = float cellnoise(floor(s * freq) + 17 * c, floor(t * freq) + 31 * layer);
            c += 1;
            if (n < 0.2)
                continue;          /* next candidate */
            if (n < 0.4)
                continue 2;        /* skip the rest of this layer */
            if (n > threshold) {
                sparkle = (n - threshold) / (1 - threshold);
                found = layer + 1;
                break 2;           /* done with every layer */
            }
        }
    }

    normal Nf = faceforward(normalize(N), I);
    color base = Cs * (Ka * ambient() + Kd * diffuse(Nf));
    Oi = Os;
    Ci = Os * (base + sparkle * glint * (found > 0 ? 1 / found : 0));
}
