/* bumpy_displace: displacement through displace.h's Displace() and fBm. */
#include "displace.h"
#include "noises.h"
displacement bumpy_displace(float Km = 0.05, freq = 4; uniform float octaves = 4; float truedisp = 1)
{
    point PP = transform("shader", P);
    float amp = Km * fBm(PP * freq, filterwidthp(PP) * freq, octaves, 2, 0.5);
    Displace(normalize(N), "shader", amp, truedisp);
}
