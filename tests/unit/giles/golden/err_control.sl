float nothing(float x) { if (x > 0) x; }
surface err_control()
{
    float i;
    for (i = 0; i < 3; i += 1)
        break 2;
    continue;
    return;
    illuminate(P) { Cl = 1; }
    illuminance(P) { illuminance(P) { Ci = 1; } }
    Ci = nothing(1);
}
