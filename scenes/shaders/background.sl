/*
 * background: the standard background imager (RISpec 3.2.1 Appendix A.6.1).
 * Fills the uncovered part of each pixel with `background` and makes the image opaque.
 * Decisions: follows the spec, not Aqsis (no extra bgcolor parameter); it writes alpha, as the
 * spec's code does, although Table 12.5 lists alpha as an input.
 */
imager
background(color background = 1;)
{
    Ci += (1 - alpha) * background;
    Oi = 1;
    alpha = 1;
}
