/* imager_vignette: darkens the frame towards the corners (P is the raster position) and
   writes alpha. */
imager imager_vignette(float xres = 640, yres = 480, strength = 0.5)
{
    float x = xcomp(P) / xres - 0.5, y = ycomp(P) / yres - 0.5;
    float v = 1 - strength * smoothstep(0.2, 0.8, sqrt(x * x + y * y) * 1.4);
    Ci *= v;
    alpha = max(alpha, 0);
}
