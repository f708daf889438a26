/*
 * noises.h: the noise building blocks of the classic shader collections (Advanced RenderMan,
 * BMRT), written for Buffy with the same names, arguments and meaning.
 *
 *   snoise(p), vsnoise(p)             signed noise in [-1,1] (float / vector)
 *   filteredsnoise(p, width)          snoise faded to 0 where its features are finer than width
 *   filteredvsnoise(p, width)
 *   fBm(p, filtwidth, octaves, lacunarity, gain)         fractional Brownian motion
 *   vfBm(p, filtwidth, octaves, lacunarity, gain)        its vector form
 *   turbulence(p, filtwidth, octaves, lacunarity, gain)  fBm of |snoise|
 *   fBm(p, octaves, lacunarity, gain), turbulence(p, octaves, lacunarity, gain): unfiltered
 *   VLNoise(p, scale)                 variable-lacunarity (distorted) noise
 *   VLfBm(p, filtwidth, octaves, lacunarity, gain, scale)
 *   voronoi_f1_3d(p, jitter, f1, pos1), voronoi_f1f2_3d(p, jitter, f1, pos1, f2, pos2),
 *   voronoi_f1_2d(ss, tt, jitter, f1, spos1, tpos1): cellular (Worley) distances to feature points
 *
 * The octave loops count with `uniform float i`: called inside varying code (an if on a varying
 * condition), they keep the SIMD meaning every classic renderer gives them.
 */
#ifndef NOISES_H
#define NOISES_H 1

#include "filterwidth.h"

#define snoise(p) (2 * (float noise(p)) - 1)
#define vsnoise(p) (2 * (vector noise(p)) - 1)
#define snoise2(x, y) (2 * (float noise(x, y)) - 1)

#define filteredsnoise(p, width) (snoise(p) * (1 - smoothstep(0.2, 0.75, width)))
#define filteredvsnoise(p, width) (vsnoise(p) * (1 - smoothstep(0.2, 0.75, width)))

float fBm(point p; float filtwidth; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    varying float fw = filtwidth;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * filteredsnoise(pp, fw);
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

vector vfBm(point p; float filtwidth; uniform float octaves, lacunarity, gain)
{
    varying vector sum = 0;
    varying point pp = p;
    varying float fw = filtwidth;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * filteredvsnoise(pp, fw);
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

float turbulence(point p; float filtwidth; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    varying float fw = filtwidth;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        float n = filteredsnoise(pp, fw);
        sum += amp * filteredabs(n, fw);
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

/* The unfiltered forms (BMRT): no filter width. */
float fBm(point p; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * snoise(pp);
        amp *= gain;
        pp *= lacunarity;
    }
    return sum;
}

float turbulence(point p; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0;
    varying point pp = p;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * abs(snoise(pp));
        amp *= gain;
        pp *= lacunarity;
    }
    return sum;
}

/* Noise looked up at a position displaced by a vector noise: less regular than plain noise. */
float VLNoise(point p; float scale)
{
    point offset = point vsnoise(p + 0.5);
    return snoise(p + scale * offset);
}

float VLfBm(point p; float filtwidth; uniform float octaves, lacunarity, gain; float scale)
{
    varying float sum = 0;
    varying point pp = p;
    varying float fw = filtwidth;
    uniform float amp = 1;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * VLNoise(pp, scale) * (1 - smoothstep(0.2, 0.75, fw));
        amp *= gain;
        pp *= lacunarity;
        fw *= lacunarity;
    }
    return sum;
}

/* Cellular noise: one feature point per unit cell, jittered by cellnoise; f1 (f2) is the distance
   to the nearest (second nearest) feature point, pos1 (pos2) its position. */
void voronoi_f1f2_3d(point p; float jitter; output float f1; output point pos1;
                     output float f2; output point pos2)
{
    point thiscell = point(floor(xcomp(p)) + 0.5, floor(ycomp(p)) + 0.5, floor(zcomp(p)) + 0.5);
    f1 = 1000;
    f2 = 1000;
    pos1 = thiscell;
    pos2 = thiscell;
    uniform float i, j, k;
    for (i = -1; i <= 1; i += 1)
        for (j = -1; j <= 1; j += 1)
            for (k = -1; k <= 1; k += 1) {
                point testcell = thiscell + vector(i, j, k);
                point pos = testcell + jitter * (vector cellnoise(testcell) - 0.5);
                float dist = distance(pos, p);
                if (dist < f1) {
                    f2 = f1;
                    pos2 = pos1;
                    f1 = dist;
                    pos1 = pos;
                } else if (dist < f2) {
                    f2 = dist;
                    pos2 = pos;
                }
            }
}

void voronoi_f1_3d(point p; float jitter; output float f1; output point pos1)
{
    float f2;
    point pos2;
    voronoi_f1f2_3d(p, jitter, f1, pos1, f2, pos2);
}

void voronoi_f1_2d(float ss, tt; float jitter; output float f1; output float spos1, tpos1)
{
    float sthiscell = floor(ss) + 0.5, tthiscell = floor(tt) + 0.5;
    f1 = 1000;
    spos1 = sthiscell;
    tpos1 = tthiscell;
    uniform float i, j;
    for (i = -1; i <= 1; i += 1)
        for (j = -1; j <= 1; j += 1) {
            float stest = sthiscell + i, ttest = tthiscell + j;
            float spos = stest + jitter * (float cellnoise(stest, ttest) - 0.5);
            float tpos = ttest + jitter * (float cellnoise(stest + 23, ttest - 87) - 0.5);
            float ds = spos - ss, dt = tpos - tt;
            float dist = sqrt(ds * ds + dt * dt);
            if (dist < f1) {
                f1 = dist;
                spos1 = spos;
                tpos1 = tpos;
            }
        }
}

#endif
