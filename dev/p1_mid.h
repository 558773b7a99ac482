#endif /* PHOTOROD_H */

#ifdef PHOTOROD_IMPLEMENTATION
#ifndef PHOTOROD_IMPLEMENTATION_DONE
#define PHOTOROD_IMPLEMENTATION_DONE
#include <math.h>
#include <string.h>

/* Is pr_real float? Paste the type name onto a stem: only
 * PHOTOROD__IS_FLOAT_float is defined, so the #if is 1 for float. */
#define PHOTOROD__IS_FLOAT_float 1
#define PHOTOROD__CAT2(a, b) a##b
#define PHOTOROD__CAT(a, b) PHOTOROD__CAT2(a, b)
#if PHOTOROD__CAT(PHOTOROD__IS_FLOAT_, PHOTOROD_REAL)
#define PHOTOROD_SQRT(x) sqrtf(x)
#define PHOTOROD_EXP(x) expf(x)
#define PHOTOROD_LOG(x) logf(x)
#define PHOTOROD_SIN(x) sinf(x)
#define PHOTOROD_COS(x) cosf(x)
#define PHOTOROD_ATAN2(y, x) atan2f(y, x)
#define PHOTOROD_FABS(x) fabsf(x)
#define PHOTOROD_TANH(x) tanhf(x)
#define PHOTOROD_EXPM1(x) expm1f(x)
#define PHOTOROD_EPS PHOTOROD_R(1.1920929e-7)
#else
#define PHOTOROD_SQRT(x) sqrt(x)
#define PHOTOROD_EXP(x) exp(x)
#define PHOTOROD_LOG(x) log(x)
#define PHOTOROD_SIN(x) sin(x)
#define PHOTOROD_COS(x) cos(x)
#define PHOTOROD_ATAN2(y, x) atan2(y, x)
#define PHOTOROD_FABS(x) fabs(x)
#define PHOTOROD_TANH(x) tanh(x)
#define PHOTOROD_EXPM1(x) expm1(x)
#define PHOTOROD_EPS PHOTOROD_R(2.220446049250313e-16)
#endif
#define PHOTOROD_PI PHOTOROD_R(3.14159265358979323846)


