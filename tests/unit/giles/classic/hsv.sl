/* Colour spaces, ctransform, space-qualified constructors, ?:, casts, cellnoise tiles. */
surface hsv(float tiles = 8; float sat = 0.8)
{
    float tile = cellnoise(s * tiles, t * tiles);
    color c = color "hsv" (tile, sat, 1);
    color c2 = ctransform("hsv", "rgb", color(tile, sat, 0.5));
    point p = point "world" (s, t, 0);
    vector v = vector "object" (1, 0, 0);
    normal n = normal "camera" (0, 0, 1);
    float lum = .299 * comp(c, 0) + .587 * comp(c, 1) + .114 * comp(c, 2);
    color pick = lum > 0.5 ? c : c2;
    float side = (p . v) * (v . n) + (v ^ vector(n)) . vector(p);
    Oi = Os;
    Ci = Os * pick * (0.5 + 0.5 * float cellnoise(p)) + color(side * 0);
}
