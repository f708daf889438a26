/* filtered_stripes: antialiased stripes from filterwidth.h and patterns.h. */
#include "patterns.h"
surface filtered_stripes(float freq = 20, duty = 0.3; color stripecolor = color(0.1, 0.1, 0.4))
{
    float ss = s * freq;
    float fw = filterwidth(ss);
    float stripe = filteredpulsetrain(duty, 1, ss, fw);
    float soft = filteredsmoothpulse(0.2, 0.3, 0.7, 0.8, t, filterwidth(t));
    float edge = filteredabs(t - 0.5, filterwidth(t));
    Ci = mix(Cs, stripecolor, stripe * soft) * (0.5 + edge);
    Oi = 1;
}
