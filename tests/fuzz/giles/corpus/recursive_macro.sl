#define A(x) B(x) A(x)
#define B(x) A(x)
surface s() { Ci = A(1); }
