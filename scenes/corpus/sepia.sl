/*
 * sepia: an imager that tones the picture brown through a luminance computed in the XYZ colour
 * space, and darkens the corners (a vignette computed from the raster position and the image size).
 * Exercises: an imager shader, ctransform, comp/setcomp, option("Format") into an array, arrays
 * with a constant index, color "hsv" constructor.
 */
imager
sepia(
    float amount = 1;
    float vignette = 0.4;
    color tone = color "hsv" (0.09, 0.45, 1);)
{
    color xyz = ctransform("rgb", "xyz", Ci);
    float lum = comp(xyz, 1);
    color toned = lum * tone;
    color result = mix(Ci, toned, amount);

    uniform float fmt[3] = { 640, 480, 1 };
    option("Format", fmt);
    float x = xcomp(P) / fmt[0] - 0.5;
    float y = ycomp(P) / fmt[1] - 0.5;
    float r2 = (x * x + y * y) * 2;
    float dark = 1 - vignette * smoothstep(0.2, 1, r2);
    setcomp(result, 0, comp(result, 0) * dark);
    setcomp(result, 1, comp(result, 1) * dark);
    setcomp(result, 2, comp(result, 2) * dark);
    Ci = result;
}
