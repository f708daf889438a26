float f(float x) { return g(x); }
float g(float x) { return f(x); }
surface s() { Ci = f(1); }
