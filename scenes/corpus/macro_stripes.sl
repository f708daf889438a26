/*
 * macro_stripes: stripes whose colours and pattern are configured at compile time by the
 * preprocessor: conditional blocks choose the pattern, token pasting builds variable names,
 * stringizing builds a coordinate-space name, a multi-line macro emits statements.
 * Exercises: #define with and without arguments, # and ##, #if with arithmetic and defined(),
 * #elif, #ifdef/#ifndef/#else, #undef and redefinition, line continuations, #include.
 * Compile with -DSTRIPE_STYLE=2 (or 1, 3) to get the other patterns.
 */
#include "patterns.h"

#ifndef STRIPE_STYLE
#define STRIPE_STYLE 1
#endif

#define NSTRIPES 8
#define HALF (NSTRIPES / 2)

#if STRIPE_STYLE == 1 && defined(NSTRIPES)
#define PATTERN(x) pulse(0.25, 0.75, 0.05, repeat((x), NSTRIPES))
#elif STRIPE_STYLE == 2
#define PATTERN(x) hardpulse(0.4, 0.6, repeat((x), HALF))
#else
#define PATTERN(x) boxstep(0.2, 0.8, repeat((x), NSTRIPES * 2))
#endif

/* colour pairs named by token pasting: warm_a, warm_b, cool_a, cool_b */
#define COLOUR_SET(name, r1, g1, b1, r2, g2, b2) \
    PAIR_DECL(name, color(r1, g1, b1), color(r2, g2, b2))

/* statements from a macro: light a colour with the plastic model */
#define LIGHT_PLASTIC(result, base, nf, v)                                  \
    result = (base) * (Ka * ambient() + Kd * diffuse(nf)) +                 \
             Ks * specular((nf), (v), roughness)

#ifdef BUFFY_NO_SPACE
#define PATTERN_SPACE "object"
#else
#define PATTERN_SPACE SPACE_OF(shader)
#endif

surface
macro_stripes(
    float Ka = 1, Kd = .6, Ks = .4, roughness = .1;
    float usewarm = 1;)
{
    COLOUR_SET(warm, 0.9, 0.3, 0.1, 1.0, 0.85, 0.5);
    COLOUR_SET(cool, 0.1, 0.3, 0.8, 0.8, 0.9, 1.0);

    point PP = transform(PATTERN_SPACE, P);
    float x = PATTERN(xcomp(PP) + 0.5 * ycomp(PP));
    color Ct;
    if (usewarm > 0)
        Ct = PAIR_MIX(warm, x);
    else
        Ct = PAIR_MIX(cool, x);

#undef HALF
#define HALF 0.5
    Ct *= HALF + HALF * (1 - complement(x) * 0.2);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    color lit;
    LIGHT_PLASTIC(lit, Ct, Nf, V);
#if 0
    this text is skipped by the preprocessor, so it need not be valid SL: @#$%
#endif
    Oi = Os;
    Ci = Os * lit;
}
