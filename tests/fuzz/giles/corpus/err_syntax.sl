surface err_syntax()
{
    float a = 1
    float b = (a + ;
    if a > 1) b = 2;
    Ci = color(a, b, 0);
    i++;
}
