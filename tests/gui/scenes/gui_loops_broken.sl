/* GUI test shader: a uniform loop with a varying if inside, then a varying while loop. */
surface gui_loops(float octaves = 4)
{
    float sum = 0;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += s * (i + 1) +;
        if (t > 0.5)
            sum += 0.25;
    }
    Oi = Os;
    Ci = Os * color(sum / 12, 0, 0.3);
}
