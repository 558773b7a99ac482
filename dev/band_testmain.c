/* Development driver for the banded solver: builds photorod.h's
 * implementation plus the dev/ band files and runs test_band.inc.
 *   cc -std=c99 -Wall -Wextra -pedantic -Werror dev/band_testmain.c -lm
 * (add -DPHOTOROD_REAL=float -Wdouble-promotion for the float build) */
#define PHOTOROD_IMPLEMENTATION
#include "../photorod.h"
/* photorod.h now carries the band solver, pasted from band_decl.h and
 * band_impl.h.  To test the dev/ copies against a photorod.h without it
 * (an older one, or while they differ), build with -DPR_BAND_FROM_DEV. */
#ifdef PR_BAND_FROM_DEV
#include "band_decl.h"
#include "band_impl.h"
#endif
#include "../tests/test_util.h"
#include "test_band.inc"

typedef void (*tband_fn)(void);

int main(void)
{
    static const struct {
        const char *name;
        tband_fn fn;
    } tests[] = {
#define T(f) {#f, f}
        T(test_band_hand),
        T(test_band_random_small),
        T(test_band_random_large),
        T(test_band_scaled),
        T(test_band_kkt),
        T(test_band_multi_rhs),
        T(test_band_singular_zero_column),
        T(test_band_singular_equal_rows),
        T(test_band_singular_kkt),
        T(test_band_singular_misc),
        T(test_band_bad_args),
        T(test_band_add_outside),
#undef T
    };
    int k, passed = 0, failed = 0;
    for (k = 0; k < (int)(sizeof tests / sizeof tests[0]); k++) {
        tu_checks_failed = 0;
        tests[k].fn();
        if (tu_checks_failed) {
            printf("FAIL %s (%d checks)\n", tests[k].name, tu_checks_failed);
            failed++;
        } else {
            passed++;
        }
    }
    printf("precision %s: worst relative residual %.3g, worst diff to dense %.3g\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double",
           tband_worst_relres, tband_worst_diff);
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
