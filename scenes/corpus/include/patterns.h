/*
 * patterns.h: pattern-building macros for the corpus shaders, in the style of the classic
 * "rmannotes" collection (written afresh for Buffy). Everything here is a macro, so it exercises
 * the preprocessor: function-like macros, nested expansion, # and ##, include guards.
 *
 * Conventions: arguments are fully parenthesized; results are floats in [0,1] unless noted.
 */
#ifndef BUFFY_PATTERNS_H
#define BUFFY_PATTERNS_H 1

/* 1 on [a,b), 0 elsewhere, with a soft edge of width fuzz before each boundary */
#define pulse(a, b, fuzz, x) \
    (smoothstep((a) - (fuzz), (a), (x)) - smoothstep((b) - (fuzz), (b), (x)))

/* hard-edged version of pulse */
#define hardpulse(a, b, x) (step((a), (x)) - step((b), (x)))

/* a linear ramp from 0 at a to 1 at b, clamped */
#define boxstep(a, b, x) clamp(((x) - (a)) / ((b) - (a)), 0, 1)

/* tiling: position inside the current tile, index of the tile, parity tests */
#define repeat(x, freq) (mod((x) * (freq), 1.0))
#define whichtile(x, freq) (floor((x) * (freq)))
#define odd(x) (mod((x), 2) == 1)
#define even(x) (mod((x), 2) == 0)

/* combining masks like sets */
#define blend(a, b, x) ((a) * (1 - (x)) + (b) * (x))
#define union(a, b) ((a) + (b) - (a) * (b))
#define intersection(a, b) ((a) * (b))
#define difference(a, b) ((a) * (1 - (b)))
#define complement(a) (1 - (a))

/* 2-D rotation of (x,y) by rad around (ox,oy) into (rx,ry) */
#define rotate2d(x, y, rad, ox, oy, rx, ry) \
    rx = ((x) - (ox)) * cos(rad) - ((y) - (oy)) * sin(rad) + (ox); \
    ry = ((x) - (ox)) * sin(rad) + ((y) - (oy)) * cos(rad) + (oy)

/* polar coordinates of (x,y) */
#define topolar2d(x, y, r, theta) \
    r = sqrt((x) * (x) + (y) * (y)); \
    theta = atan((y), (x))

/* filter widths (Advanced RenderMan style): how much x changes across one shading element */
#define MINFILTERWIDTH 1.0e-6
#define filterwidth(x) max(abs(Du(x) * du) + abs(Dv(x) * dv), MINFILTERWIDTH)
#define filterwidthp(p) max(sqrt(area(p)), MINFILTERWIDTH)

/* token pasting and stringizing: declare a named colour pair, and a string of a name */
#define PAIR_DECL(name, a, b) color name##_a = a; color name##_b = b
#define PAIR_MIX(name, x) mix(name##_a, name##_b, (x))
#define STRINGIZE(x) #x
#define SPACE_OF(x) STRINGIZE(x)

#endif /* BUFFY_PATTERNS_H */
