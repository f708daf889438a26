/* uniform_returns: functions declared with uniform and varying return types. */
uniform float bandcount(uniform float n) { return max(1, floor(n)); }
varying float wave(float x) { return 0.5 + 0.5 * sin(x); }
surface uniform_returns(float n = 5.5)
{
    uniform float k = bandcount(n);
    Ci = wave(s * k * 2 * PI) * Cs;
    Oi = 1;
}
