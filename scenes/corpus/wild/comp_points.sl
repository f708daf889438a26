/* comp_points: comp/setcomp on points and normals, component-wise maths on colours. */
surface comp_points(float freq = 4)
{
    point p = transform("shader", P);
    setcomp(p, 2, comp(p, 0) * comp(p, 1));
    normal n = normalize(N);
    setcomp(n, 0, abs(comp(n, 0)));
    color c = color(comp(p, 0), comp(p, 1), comp(p, 2)) * freq;
    c = mod(abs(floor(c)), color(2));
    color g = pow(Cs, color(2.2)) * smoothstep(color(0), color(1), c);
    Ci = mix(g, color(1) - g, color(s, t, 0.5)) * comp(n, 2);
    Oi = 1;
}
