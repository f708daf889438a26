surface err_undeclared()
{
    float a = b + 1;
    Ci = nosuch(a);
    Oi = a2;
}
