float fact(float n)
{
    if (n <= 1) return 1;
    return n * fact(n - 1);
}
surface err_recursion() { Ci = fact(s); }
