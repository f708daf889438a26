/*
 * fbm_turbulence: antialiased turbulence, the classic octave loop.
 * Each octave adds |2*noise-1| scaled by `amp` into the accumulator `mag`; the loop stops early
 * (a varying break) where the octave's frequency would be finer than the shading element, so
 * points near the camera run more iterations than distant ones: a loop whose trip count differs
 * across the grid, which is what the debugger's mask display shows.
 * Data flow: P (shader space) -> octave loop -> mag -> colour ramp -> plastic-like lighting.
 */
surface
fbm_turbulence(
    float Ka = 1, Kd = 0.8, Ks = 0.3, roughness = 0.15;
    float frequency = 3;
    float octaves = 8;
    float lacunarity = 2;
    float gain = 0.5;
    color basecolor = color(0.12, 0.10, 0.35);
    color veincolor = color(0.95, 0.80, 0.45);)
{
    point PP = transform("shader", P) * frequency;
    float pixelwidth = sqrt(area(PP));

    float mag = 0;
    float amp = 1;
    float freq = 1;
    float octave;   /* varying: the break below makes the loop's trip count vary */
    for (octave = 0; octave < octaves; octave += 1) {
        if (pixelwidth * freq > 0.5)
            break;
        mag += amp * abs(2 * float noise(PP * freq) - 1);
        amp *= gain;
        freq *= lacunarity;
    }
    mag = clamp(mag, 0, 1);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color Ct = mix(basecolor, veincolor, smoothstep(0.1, 0.7, mag));
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness));
}
