/*
 * rmannotes.sl: the pattern macros of Steve May's "RManNotes", written for Buffy with the same
 * names, arguments and meaning.
 *
 *   pulse(a, b, fuzz, x)      1 between a and b, with smooth edges fuzz wide
 *   boxstep(a, x)             step(a, x)
 *   repeat(x, freq)           mod(x * freq, 1)
 *   odd(x), even(x)           integer parity tests (1 or 0)
 *   whichtile(x, freq)        floor(x * freq)
 *   blend(a, b, x)            a * (1 - x) + b * x
 *   union(a, b), intersection(a, b), difference(a, b), complement(a)   fuzzy set operations
 *   rotate2d(x, y, rad, ox, oy, rx, ry)    (rx, ry) = (x, y) rotated by rad about (ox, oy)
 *   topolar2d(x, y, r, theta) (r, theta) = polar coordinates of (x, y)
 */
#ifndef RMANNOTES_SL
#define RMANNOTES_SL 1

#define pulse(a, b, fuzz, x) (smoothstep((a) - (fuzz), (a), (x)) - smoothstep((b) - (fuzz), (b), (x)))
#define boxstep(a, x) step(a, x)
#define repeat(x, freq) (mod((x) * (freq), 1.0))
#define odd(x) (mod((x), 2) == 1)
#define even(x) (mod((x), 2) == 0)
#define whichtile(x, freq) (floor((x) * (freq)))
#define blend(a, b, x) ((a) * (1 - (x)) + (b) * (x))
#define union(a, b) ((a) + (b) - (a) * (b))
#define intersection(a, b) ((a) * (b))
#define difference(a, b) ((a) * (1 - (b)))
#define complement(a) (1 - (a))

#define rotate2d(x, y, rad, ox, oy, rx, ry) \
    rx = ((x) - (ox)) * cos(rad) - ((y) - (oy)) * sin(rad) + (ox); \
    ry = ((x) - (ox)) * sin(rad) + ((y) - (oy)) * cos(rad) + (oy)

#define topolar2d(x, y, r, theta) \
    r = sqrt((x) * (x) + (y) * (y)); \
    theta = atan(y, x)

#endif
