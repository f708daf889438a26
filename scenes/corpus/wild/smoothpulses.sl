/* smoothpulses: pulse, smoothpulse and smoothpulsetrain (patterns.h) layered. */
#include "patterns.h"
surface smoothpulses(float period = 0.125)
{
    float a = pulse(0.2, 0.4, s);
    float b = smoothpulse(0.1, 0.2, 0.8, 0.9, t);
    float c = smoothpulsetrain(0.01, 0.03, 0.06, 0.08, period, s + t);
    float d = pulsetrain(0.05, period, t);
    Ci = color(a, b, c) + d * 0.25;
    Oi = 1;
}
