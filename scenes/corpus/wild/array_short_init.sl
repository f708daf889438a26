/* array_short_init: array initialisers shorter than the array (the rest 0; a warning). */
surface array_short_init(float weights[4] = {0.5, 0.3, 0.2})
{
    float band[4] = {1, 0.5};
    float sum = 0;
    uniform float i;
    for (i = 0; i < 4; i += 1)
        sum += weights[i] * band[i];
    Ci = sum * Cs;
    Oi = 1;
}
