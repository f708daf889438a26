float f(float x) { x = 2; return x; }
surface err_readonly()
{
    E = point(0);
    L = vector(1);
    PI = 3;
    Ci = f(s);
}
