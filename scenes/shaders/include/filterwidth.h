/*
 * filterwidth.h: filter-width estimates and box-filtered versions of the usual step functions
 * (the macros and functions of the classic Advanced RenderMan header, written for Buffy).
 *
 *   filterwidth(x)            width of the float x over one shading element
 *   filterwidthp(p)           the same for a point (square root of its area)
 *   fadeout(g, g_avg, featuresize, fwidth)
 *                             g, faded to its average g_avg as the features get smaller than
 *                             the filter
 *   filteredabs(x, dx)        abs() box-filtered over [x-dx/2, x+dx/2]
 *   filteredsmoothstep(e0, e1, x, dx)
 *   filteredpulse(edge0, edge1, x, dx)
 *   filteredpulsetrain(edge, period, x, dx)
 *   filteredsmoothpulse(e0, e1, e2, e3, x, dx)
 */
#ifndef FILTERWIDTH_H
#define FILTERWIDTH_H 1

#ifndef MINFILTWIDTH
#define MINFILTWIDTH 1.0e-6
#endif

#define filterwidth(x) max(abs(Du(x) * du) + abs(Dv(x) * dv), MINFILTWIDTH)
#define filterwidthp(p) max(sqrt(area(p)), MINFILTWIDTH)
#define fadeout(g, g_avg, featuresize, fwidth) \
    mix(g, g_avg, smoothstep(0.2, 0.6, (fwidth) / (featuresize)))

/* The integral of abs() from 0 to x is x*|x|/2. */
float filteredabs(float x, dx)
{
    float x0 = x - 0.5 * dx, x1 = x0 + dx;
    float r = abs(x);
    if (dx > MINFILTWIDTH)
        r = (sign(x1) * x1 * x1 - sign(x0) * x0 * x0) / (2 * dx);
    return r;
}

/* smoothstep box-filtered: its integral is piecewise cubic/quartic; integrated numerically at the
   two ends of the filter with the closed form of the integral of 3t^2 - 2t^3. */
float integral_smoothstep(float t)
{
    float r = 0;
    if (t <= 0)
        r = 0;
    else if (t >= 1)
        r = t - 0.5;
    else
        r = t * t * t * (1 - 0.5 * t);
    return r;
}

float filteredsmoothstep(float e0, e1, x, dx)
{
    float w = max(e1 - e0, MINFILTWIDTH);
    float r = smoothstep(e0, e1, x);
    if (dx > MINFILTWIDTH) {
        float a = (x - 0.5 * dx - e0) / w, b = (x + 0.5 * dx - e0) / w;
        r = (integral_smoothstep(b) - integral_smoothstep(a)) * w / dx;
    }
    return r;
}

/* 1 inside [edge0, edge1), box-filtered over [x-dx/2, x+dx/2] */
float filteredpulse(float edge0, edge1, x, dx)
{
    float x0 = x - dx / 2, x1 = x0 + dx;
    return max(0, (min(x1, edge1) - max(x0, edge0)) / max(dx, MINFILTWIDTH));
}

/* A pulse train of period `period`, 1 on [0, edge) of each period, box-filtered. */
float filteredpulsetrain(float edge, period, x, dx)
{
    float w = max(dx, MINFILTWIDTH);
    float x0 = x - w / 2, x1 = x0 + w;
    /* integral of the train from 0 to t: floor(t/p)*edge + min(edge, mod(t, p)) */
    float i0 = floor(x0 / period) * edge + min(edge, mod(x0, period));
    float i1 = floor(x1 / period) * edge + min(edge, mod(x1, period));
    return (i1 - i0) / w;
}

/* smoothstep up over [e0, e1], down over [e2, e3], box-filtered */
float filteredsmoothpulse(float e0, e1, e2, e3, x, dx)
{
    return filteredsmoothstep(e0, e1, x, dx) - filteredsmoothstep(e2, e3, x, dx);
}

#endif
