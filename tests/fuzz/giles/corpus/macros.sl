/* preprocessor: function-like macros with # and ##, #if/#elif, defined(), #line */
#define SQR(x) ((x) * (x))
#define GLUE(a, b) a##b
#define NAME(x) #x
#define LEVEL 2
#if LEVEL > 3
#error "not taken"
#elif defined(LEVEL) && LEVEL == 2
#define SCALE 0.5
#else
#define SCALE 1
#endif
surface macros(float GLUE(K, a) = SCALE; string label = NAME(hello world))
{
#define Ka (Ka + 0)
    float self = Ka;
#line 100 "virtual.sl"
    Ci = SQR(Ka) * self;
}
