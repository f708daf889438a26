surface err_types()
{
    color c = P;
    float f = c;
    point p = c + P;
    string s2 = 1;
    vector v = P ^ c;
    matrix m = 1;
    point q = m * P;
}
