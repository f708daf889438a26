/* Session test shader: a varying index past the end of an array (a run-time warning). */
surface dbg_index()
{
    float a[3] = {1, 2, 3};
    float k = 5 + 0 * s;
    Ci = a[k];
    Oi = Os;
}
