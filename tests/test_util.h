/* Minimal test harness shared by the runner: one function per test, a line
 * per failure with file:line and the values compared. */
#ifndef PHOTOROD_TEST_UTIL_H
#define PHOTOROD_TEST_UTIL_H
#include <stdio.h>
#include <math.h>

static int tu_checks_failed; /* failures inside the running test */

#define CHECK(cond)                                                        \
    do {                                                                   \
        if (!(cond)) {                                                     \
            printf("%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
            tu_checks_failed++;                                            \
        }                                                                  \
    } while (0)

/* |a - b| <= tol (absolute) */
#define CHECK_NEAR(a, b, tol)                                               \
    do {                                                                    \
        double tu_a = (double)(a), tu_b = (double)(b), tu_t = (double)(tol); \
        if (!(fabs(tu_a - tu_b) <= tu_t)) {                                 \
            printf("%s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", \
                   __FILE__, __LINE__, #a, tu_a, #b, tu_b, fabs(tu_a - tu_b), tu_t); \
            tu_checks_failed++;                                             \
        }                                                                   \
    } while (0)

/* |a - b| <= rtol * |b| (relative to the reference b) */
#define CHECK_REL(a, b, rtol)                                               \
    do {                                                                    \
        double tu_a = (double)(a), tu_b = (double)(b), tu_t = (double)(rtol); \
        if (!(fabs(tu_a - tu_b) <= tu_t * fabs(tu_b))) {                    \
            printf("%s:%d: CHECK_REL failed: %s = %.17g, %s = %.17g, rel = %.3g > %.3g\n", \
                   __FILE__, __LINE__, #a, tu_a, #b, tu_b,                  \
                   fabs(tu_a - tu_b) / (fabs(tu_b) > 0 ? fabs(tu_b) : 1.0), tu_t); \
            tu_checks_failed++;                                             \
        }                                                                   \
    } while (0)

/* a tolerance for the precision under test: TOL(double value, float value) */
#define TU_IS_FLOAT (sizeof(pr_real) == sizeof(float))
#define TOL(d, f) (TU_IS_FLOAT ? (double)(f) : (double)(d))

#endif
