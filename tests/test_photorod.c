/* photorod test runner: one file, one function per test, a line per failure
 * (file:line, the expression and both values), closing "N passed, N failed".
 * Build it in double (default) and float (-DPHOTOROD_REAL=float); the
 * tolerances are TOL(double, float). Usage: test_photorod [name-substring] */
#define PHOTOROD_IMPLEMENTATION
#include "../photorod.h"
#include "test_util.h"
#include <stdlib.h>
#include <string.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "../dev/test_quat.inc"
#include "../dev/test_band.inc"
#include "../dev/test_section.inc"
#include "../dev/test_rod.inc"
#include "../dev/test_photo.inc"

typedef struct { const char *name; void (*fn)(void); } tu_test;
#define T(f) {#f, f}
static const tu_test tu_tests[] = {
    T(test_quat_hamilton_convention), T(test_quat_exp_log_roundtrip), T(test_quat_many_updates),
    T(test_quat_curvature_second_order),
    T(test_band_random_small), T(test_band_random_large), T(test_band_scaled), T(test_band_kkt),
    T(test_band_multi_rhs), T(test_band_singular_zero_column), T(test_band_singular_equal_rows),
    T(test_band_singular_kkt), T(test_band_singular_misc), T(test_band_hand), T(test_band_bad_args),
    T(test_band_add_outside),
    T(test_section_geometry_circle), T(test_section_geometry_rect), T(test_section_gamma_circle),
    T(test_section_gamma_rect), T(test_section_quad_polynomials), T(test_section_quad_moments),
    T(test_section_intensity_signs), T(test_section_args),
    T(test_rod_jacobian_matches_finite_differences), T(test_rod_euler_load_clamped_clamped),
    T(test_rod_straight_twist_torque), T(test_rod_cantilever_frequencies),
    T(test_rod_energy_conserved_trapezoid), T(test_rod_energy_never_rises_with_dissipation),
    T(test_rod_constraints_hold), T(test_rod_convergence_order_space), T(test_rod_convergence_order_time),
    T(test_rod_rotation_invariance), T(test_rod_water_steps_at_1ms), T(test_rod_failed_step_restores_state),
    T(test_photo_straight_rod_relaxes_to_gamma_lambda), T(test_photo_axial_light_and_darkness_change_nothing),
    T(test_photo_time_profile_and_spot), T(test_photo_full_linear_matches_reduced), T(test_photo_fig2_whirls),
    T(test_photo_mirror_light_mirrors_the_whirl), T(test_photo_planar_flaps_while_planar_then_whirls),
    T(test_photo_perpendicular_light_is_stationary_but_unstable), T(test_photo_frequency_rises_with_intensity),
    T(test_photo_splitting_order),
};

int main(int argc, char **argv)
{
    int i, passed = 0, failed = 0;
    printf("photorod %s tests, pr_real = %s\n", PHOTOROD_VERSION, TU_IS_FLOAT ? "float" : "double");
    for (i = 0; i < (int)(sizeof tu_tests / sizeof tu_tests[0]); i++) {
        if (argc > 1 && !strstr(tu_tests[i].name, argv[1])) continue;
        tu_checks_failed = 0;
        tu_tests[i].fn();
        if (tu_checks_failed) { failed++; printf("FAIL %s\n", tu_tests[i].name); }
        else { passed++; printf("ok   %s\n", tu_tests[i].name); }
        fflush(stdout);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
