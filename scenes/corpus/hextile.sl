/*
 * hextile: hexagonal tiles with grout, the tile grid rotated and scaled by a matrix built in the
 * shader, each tile tinted by its cell.
 * Exercises: matrix locals and constructors, translate/rotate/scale on matrices, transform by a
 * matrix, determinant, matrix inverse by division, comp on a matrix, point components.
 */
surface
hextile(
    float Ka = 1, Kd = .8, Ks = .3, roughness = .1;
    float tilesize = 0.1;
    float groutwidth = 0.06;
    float angle = 15;
    color tilecolor = color(.2, .5, .45), groutcolor = color(.8, .78, .7);)
{
    matrix m = 1;
    m = rotate(m, radians(angle), vector(0, 0, 1));
    m = scale(m, point(1 / tilesize, 1 / tilesize, 1));
    m = translate(m, vector(0.25, 0.1, 0));
    float det = determinant(m);
    matrix inv = 1 / m;
    float sanity = comp(m * inv, 0, 0);   /* 1 when the inverse is right */

    point st = transform(m, point(s, t, 0));
    float x = xcomp(st), y = ycomp(st);

    /* hex grid: rows of height sqrt(3)/2, odd rows shifted by half a tile */
    uniform float rowh = sqrt(3) / 2;
    float row = floor(y / rowh);
    float xs = x + (mod(row, 2) == 1 ? 0.5 : 0);
    float col = floor(xs);
    float fx = xs - col - 0.5, fy = y / rowh - row - 0.5;
    /* distance to the hexagon edge, approximated by the max of three slab distances */
    float ax = abs(fx), ay = abs(fy * rowh);
    float hexd = max(ax, ax * 0.5 + ay * 0.866);
    float grout = smoothstep(0.5 - groutwidth, 0.5 - groutwidth * 0.5, hexd);

    color tint = color cellnoise(col, row) * 0.3 + 0.85;
    color Ct = mix(tilecolor * tint, groutcolor, grout) * (det != 0 ? sanity : 1);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * (1 - grout) * specular(Nf, V, roughness));
}
