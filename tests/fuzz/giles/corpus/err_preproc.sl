#include "does_not_exist.h"
#define F(a, b) a + b
#if 1 / 0
#endif
#ifdef
#endif
#bogus
surface err_preproc() { Ci = F(1); }
#if 1
