/* ao_gather: ambient occlusion three ways: occlusion() with and without a sample count, and a
   gather loop counting hits. */
surface ao_gather(float samples = 16, maxdist = 10; float Kd = 1)
{
    normal Nf = faceforward(normalize(N), I);
    float occ1 = occlusion(P, Nf, samples, "maxdist", maxdist);
    float occ2 = occlusion(P, Nf, "maxdist", maxdist);
    float hits = 0;
    gather("illuminance", P, Nf, PI / 2, samples, "maxdist", maxdist)
        hits += 1;
    float occ3 = hits / max(samples, 1);
    Oi = Os;
    Ci = Oi * Cs * Kd * (1 - (occ1 + occ2 + occ3) / 3);
}
