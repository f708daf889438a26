/* rmannotes.sl: pattern macros in the style of Steve May's RenderMan Notes (written for Buffy). */
#ifndef RMANNOTES_SL
#define RMANNOTES_SL 1

#define pulse(a,b,fuzz,x) (smoothstep((a)-(fuzz),(a),(x)) - smoothstep((b)-(fuzz),(b),(x)))
#define boxstep(a,b,x) clamp(((x)-(a))/((b)-(a)),0,1)
#define repeat(x,freq) (mod((x) * (freq), 1.0))
#define odd(x) (mod((x), 2) == 1)
#define even(x) (mod((x), 2) == 0)
#define whichtile(x,freq) (floor((x) * (freq)))
#define rotate2d(x,y,rad,ox,oy,rx,ry) \
    rx = ((x) - (ox)) * cos(rad) - ((y) - (oy)) * sin(rad) + (ox); \
    ry = ((x) - (ox)) * sin(rad) + ((y) - (oy)) * cos(rad) + (oy)
#define blend(a,b,x) ((a) * (1 - (x)) + (b) * (x))
#define union(a,b) max(a,b)
#define intersection(a,b) ((a) * (b))
#define difference(a,b) ((a) * (1 - (b)))
#define complement(a) (1 - (a))
#define SNOISE(p) (2 * (noise(p)) - 1)
#define VSNOISE(p) (2 * (vector noise(p)) - 1)
#define MINFILTERWIDTH 1e-7
#define filterwidth(x) max(abs(Du(x)*du) + abs(Dv(x)*dv), MINFILTERWIDTH)
#define filterwidthp(p) max(sqrt(area(p)), MINFILTERWIDTH)
#define CAT(a,b) a##b
#define STR(x) #x

#endif
