surface err_warnings(float per = 4)
{
    float unused = 1;
    float used = pnoise(s, s * per);
    Ci = used * texture("map.tx", s, t, "width", s);
    nosuch();
}
