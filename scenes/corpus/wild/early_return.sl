/* early_return: a user function with a varying early return inside a loop, called under a
   varying condition. */
float firsthit(float x; uniform float steps)
{
    float r = 0;
    uniform float i;
    for (i = 0; i < steps; i += 1) {
        if (noise(x * 7 + i) > 0.6)
            return i / steps;
        r += 1 / steps;
    }
    return r;
}
surface early_return(float steps = 8)
{
    float h = 1;
    if (t > 0.25)
        h = firsthit(s, steps);
    Ci = color(h, h * h, 1 - h);
    Oi = 1;
}
