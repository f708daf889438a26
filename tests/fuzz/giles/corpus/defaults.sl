/* parameters: constant and computed defaults, arrays, strings, matrices, varying params */
surface defaults(float Ka = 1; float Kb = Ka * 2 + 1;
                 color c = 0.5; point p = point "world" (1, 2, 3);
                 float arr[3] = {1, 2, 3}; string tex = "wood.tx";
                 matrix m = 1; varying float vf = 0.25;
                 output varying color glow = color(1, 0, 0); float neg = -2)
{
    Ci = c * Kb * arr[2] * vf + glow * neg * comp(m, 0, 0) + color(xcomp(p), 0, 0);
    glow = Ci;
    if (tex == "") Ci = 0;
}
