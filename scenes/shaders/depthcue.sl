/*
 * depthcue: the standard depth cue atmosphere (RISpec 3.2.1 Appendix A.4.1).
 * Blends towards `background` with normalized camera depth between mindistance and maxdistance.
 * Decision: Oi is mixed towards opaque as the spec's code does (Aqsis leaves Oi alone).
 */
volume
depthcue(
    float mindistance = 0, maxdistance = 1;
    color background = 0;)
{
    float d;
    d = clamp((depth(P) - mindistance) / (maxdistance - mindistance), 0.0, 1.0);
    Ci = mix(Ci, background, d);
    Oi = mix(Oi, color(1, 1, 1), d);
}
