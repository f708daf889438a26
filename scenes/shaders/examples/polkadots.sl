/*
 * polkadots: soft polka dots on a glossy base, written with user functions so the debugger can
 * step into, over and out of them: dotmask() returns a value and an output parameter,
 * tileof() is called from inside dotmask() (a nested call), and glossy() is a small lighting
 * model called once per shade.
 * Data flow: (s,t) -> tileof (cell index, cell-local coordinates) -> dotmask (coverage, cell id)
 *            -> colour per cell -> glossy() -> Ci.
 */

/* The cell of a repeating tiling and the coordinates inside it, both outputs. */
void tileof(float x, y, freq; output float cellx, celly, fx, fy)
{
    cellx = floor(x * freq);
    celly = floor(y * freq);
    fx = x * freq - cellx;
    fy = y * freq - celly;
}

/* Coverage of a soft dot in the current cell; also returns the cell's random id. */
float dotmask(float x, y, freq, radius, softness; output float cellid)
{
    float cx, cy, fx, fy;
    tileof(x, y, freq, cx, cy, fx, fy);
    cellid = float cellnoise(cx, cy);
    float d = sqrt((fx - 0.5) * (fx - 0.5) + (fy - 0.5) * (fy - 0.5));
    return 1 - smoothstep(radius - softness, radius + softness, d);
}

color glossy(normal Nf; vector V; color base; float Ka, Kd, Ks, roughness)
{
    return base * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, V, roughness);
}

surface
polkadots(
    float Ka = 1, Kd = 0.7, Ks = 0.5, roughness = 0.1;
    float frequency = 8;
    float radius = 0.3;
    float softness = 0.03;
    color basecolor = color(0.10, 0.30, 0.55);
    color dotcolor = color(0.98, 0.85, 0.20);)
{
    float id;
    float dots = dotmask(s, t, frequency, radius, softness, id);
    color dc = dotcolor;
    if (id > 0.66)
        dc = color(0.95, 0.40, 0.30);
    else if (id < 0.33)
        dc = color(0.95, 0.95, 0.90);
    color Ct = mix(basecolor, dc, dots);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * glossy(Nf, V, Ct, Ka, Kd, Ks, roughness);
}
