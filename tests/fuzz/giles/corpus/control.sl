/* control flow: while, for, break N, continue N, ?:, arrays, varying inference */
surface control(float n = 4)
{
    float a[3] = {1, 2, 3};
    float i = 0, j, acc = 0;
    uniform float count = 0;
    while (i < n) {
        for (j = 0; j < 3; j += 1) {
            if (a[j] > s * 4) continue 2;
            if (acc > 10) break 2;
            acc += a[j];
        }
        i += 1;
        count += 1;
    }
    a[1] = acc > 5 ? acc : -acc;
    Ci = color(a[1], count, 0);
}
