/* while_converge: a per-point Newton iteration in a while loop with a varying exit. */
surface while_converge(float maxiter = 20)
{
    float x = 1 + s * 4, guess = x, iter = 0;
    while (abs(guess * guess - x) > 1e-4 && iter < maxiter) {
        guess = 0.5 * (guess + x / guess);
        iter += 1;
    }
    Ci = color(guess / 3, iter / maxiter, 0);
    Oi = 1;
}
