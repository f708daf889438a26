/*
 * constant: the standard constant surface (RISpec 3.2.1 Appendix A.2.1).
 * The surface colour is the primitive's colour, unlit: Ci = Os * Cs.
 */
surface
constant()
{
    Oi = Os;
    Ci = Os * Cs;
}
