surface err_builtins()
{
    float a = sin(1, 2);
    float b = noise("x");
    color c = texture(1, s, t);
    float d = length(Cs);
    float e = lightsource("x", a);
    setxcomp(Ng, 1);
    Ci = a + b + d + e + c;
}
