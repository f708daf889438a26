/* A fog volume using depth() and a uniform loop (volume shaders: P, I, Ci, Oi only). */
volume imager_volume(float distance = 1; color background = 0; float steps = 4)
{
    float d = 1 - exp(-length(I) / distance);
    uniform float k;
    color acc = 0;
    for (k = 0; k < steps; k += 1)
        acc += mix(Ci, background, d) / steps;
    Ci = acc;
    Oi = mix(Oi, color(1, 1, 1), d);
}
