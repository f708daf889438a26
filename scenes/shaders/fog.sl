/*
 * fog: the standard exponential fog atmosphere (RISpec 3.2.1 Appendix A.4.2).
 * The fraction of `background` grows as 1 - exp(-travelled distance / distance).
 */
volume
fog(float distance = 1; color background = 0;)
{
    float d;
    d = 1 - exp(-length(I) / distance);
    Ci = mix(Ci, background, d);
    Oi = mix(Oi, color(1, 1, 1), d);
}
