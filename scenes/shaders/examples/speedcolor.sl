/*
 * speedcolor: a surface tinted by how fast it moves, under stripes fixed in world space that it
 * slides through. Dtime(P) is the surface's velocity (camera space per unit time; 0 when it
 * does not move); Dtime of the stripes' phase is how fast they sweep over a point during the
 * shutter, so it widens their filter: on a fast surface they wash out as on film. Data flow:
 * Dtime(P) -> speed -> slow..fast colour; world P -> phase, Dtime(phase) -> filtered stripes.
 */
surface
speedcolor(
    float maxspeed = 2;
    color slow = color(0.2, 0.35, 0.9), fast = color(1, 0.3, 0.1);
    float frequency = 6;)
{
    float speed = length(Dtime(P));
    color tint = mix(slow, fast, clamp(speed / maxspeed, 0, 1));
    point Pw = transform("world", P);
    float phase = frequency * (xcomp(Pw) + ycomp(Pw));
    /* one unit of time's change of the phase widens the box filter of the stripes */
    float width = abs(Dtime(phase)) + abs(Du(phase) * du) + abs(Dv(phase) * dv);
    float stripes = filterstep(0.5, mod(phase, 1), mod(phase, 1) + width);
    normal Nf = faceforward(normalize(N), I);
    float facing = abs(normalize(I) . Nf);
    Oi = Os;
    Ci = Os * Cs * tint * (0.25 + 0.75 * facing) * (1 - 0.5 * stripes);
}
