/* GUI test shader: a chirp, stripes whose frequency grows along s (sin(s² f)): the aliasing
   analysis marks where their frequency passes half the pixel sampling rate. */
surface gui_stripes(float f = 360)
{
    float x = sin(s * s * f);
    Ci = color(x * 0.5 + 0.5, 0.4, 0.6 - x * 0.3);
    Oi = 1;
}
