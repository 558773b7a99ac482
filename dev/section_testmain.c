/* Development driver for the cross-section kernel: runs test_section.inc.
 *   cc -std=c99 -Wall -Wextra -pedantic -Werror dev/section_testmain.c -lm
 * (add -DPHOTOROD_REAL=float -Wdouble-promotion for the float build)
 * photorod.h is assembled from dev/ (build_header.sh) and so carries the
 * section kernel; by default this tests that copy. To test the dev/ copies
 * whatever photorod.h holds, assemble them with the bare skeleton the way
 * build_header.sh does and name the result:
 *   cat p0_top.h section_decl.h p1_mid.h section_impl.h p2_end.h > /tmp/prs.h
 *   cc ... -DPR_SECTION_HEADER='"/tmp/prs.h"' section_testmain.c -lm     */
#define PHOTOROD_IMPLEMENTATION
#ifdef PR_SECTION_HEADER
#include PR_SECTION_HEADER
#else
#include "../photorod.h"
#endif
#include <string.h>
#include "../tests/test_util.h"
#include "test_section.inc"

typedef void (*ts_fn)(void);

int main(void)
{
    static const struct {
        const char *name;
        ts_fn fn;
    } tests[] = {
#define T(f) {#f, f}
        T(test_section_geometry_circle),
        T(test_section_geometry_rect),
        T(test_section_gamma_circle),
        T(test_section_gamma_rect),
        T(test_section_quad_polynomials),
        T(test_section_quad_moments),
        T(test_section_intensity_signs),
        T(test_section_args),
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
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
