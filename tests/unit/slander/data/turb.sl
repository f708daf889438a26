surface turb(float octaves = 4)
{
    float mag = 0;
    float freq = 1;
    float i;
    for (i = 0; i < octaves; i += 1) {
        mag += abs(noise(P * freq) - 0.5) / freq;
        freq *= 2;
    }
    Ci = mag;
}
