/* compiles, with warnings: unused variable, 'output' on a local, a varying texture width */
surface warn_only()
{
    float unused = 1;
    output float pointless = 2;
    Ci = pointless * texture("map.tx", s, t, "swidth", s);
}
