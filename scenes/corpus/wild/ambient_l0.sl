/* ambient_l0: the classic ambient light that sets L = 0 outside illuminate/solar. */
light ambient_l0(float intensity = 1; color lightcolor = 1)
{
    Cl = intensity * lightcolor;
    L = 0;
}
