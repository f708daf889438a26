/*
 * exposure_gamma: the exposure/quantization imager idea of RISpec section 16.5, with a gain, a
 * gamma, dithering and an over-exposure warning colour.
 * Exercises: an imager shader, pow and round on colours component-wise via user functions, random(),
 * a comma-separated parameter declaration list, min/max with several arguments.
 */
color powc(color c; float e)
{
    return color(pow(comp(c, 0), e), pow(comp(c, 1), e), pow(comp(c, 2), e));
}

color roundc(color c)
{
    return color(round(comp(c, 0)), round(comp(c, 1)), round(comp(c, 2)));
}

imager
exposure_gamma(float gain = 1.0, gamma = 1.0, one = 255, minval = 0, maxval = 255;
               float dither = 0.5;
               color warncolor = color(1, 0, 1);
               float warn = 0;)
{
    color c = powc(gain * Ci, 1 / gamma);
    float hottest = max(comp(c, 0), comp(c, 1), comp(c, 2));
    if (warn > 0 && hottest > 1)
        c = warncolor;
    color noisy = one * c + dither * (color random() - 0.5);
    Ci = clamp(roundc(noisy), color minval, color maxval) / one;
    Oi = clamp(roundc(one * Oi), color minval, color maxval) / one;
}
