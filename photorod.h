/* SPDX-License-Identifier: MIT */
/* photorod.h - light-driven elastic fibers in one C header           v0.1.0
 *
 * A Kirchhoff rod (inextensible, unshearable, with inertia and fluid drag)
 * whose spontaneous curvature is driven by light through trans-cis
 * photochemistry: pre-stressed liquid-crystal-elastomer fibers that flap,
 * whirl and swim under steady light (Maghsoodi & Bhattacharya, "Light-induced
 * swirling and locomotion"). The model, with every sign fixed, is PHYSICS.md
 * (top level of this repository); section numbers in the comments below
 * refer to it.
 *
 * Do this:
 *     #define PHOTOROD_IMPLEMENTATION
 * before you include this file in ONE C or C++ file to create the
 * implementation; every other file just includes it.
 *
 * QUICK START (compiles as is; link with -lm; make check builds and runs it)
 *
 *     #define PHOTOROD_IMPLEMENTATION
 *     #include "photorod.h"
 *     #include <stdio.h>
 *     int main(void) {
 *         pr_scene sc = pr_scene_default();           // the seed's Fig. 2 scene
 *         pr_motion m;                                 // the motion tracker
 *         pr_motion_result res;
 *         int err;
 *         pr_scene_set(&sc, "t_end", "3");             // text keys, angles in degrees
 *         pr_sim *sim = pr_sim_create(&sc, &err);      // or pr_sim_init on your memory
 *         if (!sim || pr_prestress(sim) != PR_OK) return 1;  // buckle, twist, clamp
 *         pr_motion_init(&m, sim, -1, 1);              // the midpoint, after 1 s
 *         while (pr_time(sim) < sc.t_end) {            // light on at t = 0
 *             if ((err = pr_step(sim, sc.dt)) != PR_OK) { puts(pr_error_string(err)); break; }
 *             pr_motion_update(&m, sim, NULL);
 *         }
 *         pr_motion_get(&m, &res);
 *         printf("%s at %.3f Hz, bulge radius %.2f mm\n", pr_motion_name(res.motion),
 *                (double)res.frequency, 1e3 * (double)res.bulge_radius_max);
 *         pr_sim_destroy(sim);
 *         return err != PR_OK;
 *     }
 *
 * API BY TASK
 *     describe  pr_scene_default, pr_scene_set (text keys), pr_scene_check,
 *               pr_scene_keys, pr_scene_field_info (the scene table), pr_error_string,
 *               pr_schedule_parse / pr_schedule_value (light schedules in time)
 *     create    pr_sim_size + pr_sim_init (your memory), or pr_sim_create /
 *               pr_sim_destroy; pr_prestress (buckle, twist, clamp), pr_set_state,
 *               pr_set_kappa0, pr_set_clamp (move an end)
 *     step      pr_step (one step of dt), pr_advance (to a time, steps of scene.dt,
 *               or error-controlled with scene.rtol > 0), pr_advance_step (one
 *               error-controlled step), pr_run (to scene.t_end), pr_equilibrium
 *               (static), pr_get_stats, pr_last_error
 *     read      pr_time, pr_segments, pr_nodes, pr_velocities, pr_frames,
 *               pr_angular_velocities, pr_curvatures (kappa, kappa0),
 *               pr_internal_forces, pr_end_reactions, pr_energies, pr_cis_points,
 *               pr_cis_fraction, pr_sim_section (A, I, B), pr_photo_gamma, pr_sim_scene
 *     analyse   pr_motion_init / _update / _get (motion class, frequency, turns,
 *               bulge), pr_radial_distance, pr_propulsive_force, pr_drag_force,
 *               pr_bead, pr_stability_analysis, pr_lowest_eigenvalue,
 *               pr_eigenvalues_below
 *     swim free pr_body (the free swimmer's body), pr_body_load, pr_body_place
 *     dynamics  pr_photostationary (the steady state under light, by Newton),
 *               pr_steady_residual, pr_linear_stability (rightmost eigenvalues of
 *               the linearised motion), pr_linear_stability_work_size,
 *               pr_linear_state_size, pr_turn_drift (weak light's drift along a
 *               round fiber's dark circle of equilibria), pr_photostationary_continue
 *               (pseudo-arclength continuation in the intensity),
 *               pr_photostationary_continue_key (the same in another scene key), pr_periodic_orbit
 *               (a periodic orbit by shooting, its Floquet multipliers),
 *               pr_orbit_work_size, pr_orbit_state_size
 *     parts     pr_v3_*, pr_q_* (unit quaternions), pr_band_* (band LU),
 *               pr_section_* (properties, quadrature, local intensity), pr_light_*
 *
 * CONFIGURATION (define before including)
 *     macro                    default          meaning
 *     PHOTOROD_REAL            double           scalar type: double or float (the
 *                                               microcontroller build); libm calls
 *                                               follow (sqrtf ...), no double
 *                                               arithmetic at all in float, the
 *                                               text parser included
 *     PHOTOROD_STATIC          (undefined)      give every function static linkage
 *     PHOTOROD_MALLOC(size)    malloc(size)     allocator of pr_sim_create; define
 *     PHOTOROD_FREE(ptr)       free(ptr)          both or neither; pr_sim_init on
 *                                               caller memory needs no heap at all
 *     PHOTOROD_TRACE_NEWTON(it, r, rmag, tol)   a debugging hook per Newton iteration
 *     PHOTOROD_SQRT(x) ...     sqrt or sqrtf    the libm calls; define all nine or none
 *                                               (SQRT EXP LOG SIN COS ATAN2 FABS EXPM1 FLOOR)
 *
 * UNITS AND CONVENTIONS
 *     SI units; angles in radians everywhere except the text keys of
 *     pr_scene_set, which take degrees. Lab frame X Y Z; the rod runs from
 *     (0,0,0) toward +X with d3 = e_X, d1 = e_Y, d2 = e_Z in its reference
 *     state (PHYSICS.md section 2). Quaternions pr_quat {w, x, y, z}: Hamilton
 *     product, unit norm, active rotation (pr_q_rotate maps body to lab
 *     components). Curvature kappa is the body-frame Darboux vector:
 *     d_i' = kappa x d_i; kappa1, kappa2 bend, kappa3 twists.
 *
 * MEMORY
 *     A pr_sim lives in one block of pr_sim_size(&scene) bytes, given by you
 *     (pr_sim_init) or taken once through PHOTOROD_MALLOC (pr_sim_create).
 *     Nothing is allocated after creation. No global mutable state.
 *     Stack (float, Cortex-M4F, arm-none-eabi-gcc -O2; examples/mcu, make
 *     test-mcu): pr_step and pr_advance at most 1.5 KB, whatever the light
 *     model and however often a step is halved; setup (pr_sim_init,
 *     pr_prestress) 3 KB for a circular section, 9.8 KB for a rectangle or
 *     square with light_model full (its quadrature rule).
 *
 * ERRORS
 *     Every function returns an error code (PR_OK = 0, PR_ERR_* < 0) or
 *     reports one through an int *err; pr_error_string() names it and
 *     pr_last_error() gives the sim's last error with a short cause. The
 *     library never prints, never aborts; a failed step leaves the state as
 *     it was.
 *
 * THREADING
 *     Each pr_sim is independent: run different sims on different threads.
 *     One sim must not be used from two threads at once.
 */
#ifndef PHOTOROD_H
#define PHOTOROD_H

#define PHOTOROD_VERSION "0.1.0"


#include <stddef.h>

#ifdef __cplusplus
extern "C" { /* a C-compiled implementation links into C++ programs */
#endif

/* ---- configuration -------------------------------------------------------
 * PHOTOROD_REAL      scalar type, double (default) or float
 * PHOTOROD_STATIC    define to give every function static linkage
 */
#ifndef PHOTOROD_REAL
#define PHOTOROD_REAL double
#endif
typedef PHOTOROD_REAL pr_real;

#ifdef PHOTOROD_STATIC
#if defined(__GNUC__) || defined(__clang__)
#define PHOTOROD_DEF static __attribute__((unused)) /* a file may use only some */
#else
#define PHOTOROD_DEF static
#endif
#else
#define PHOTOROD_DEF extern
#endif

/* literal in the working precision: PHOTOROD_R(0.5) */
#define PHOTOROD_R(x) ((pr_real)(x))

/* Error codes: every public function returns one (0 = success) or reports
 * one through an int *err argument. pr_error_string() names each. */
enum {
    PR_OK = 0,
    PR_ERR_ARG = -1,        /* a NULL pointer or an out-of-range argument */
    PR_ERR_SINGULAR = -2,   /* a linear system is singular (zero pivot) */
    PR_ERR_KEY = -3,        /* pr_scene_set: unknown key; pr_photostationary_continue_key: unknown or not supported */
    PR_ERR_VALUE = -4,      /* pr_scene_set: malformed or out-of-range value */
    PR_ERR_SCENE = -5,      /* the scene is inconsistent (see pr_scene_check) */
    PR_ERR_MEMORY = -6,     /* memory block too small, or allocation failed */
    PR_ERR_NEWTON = -7,     /* a step did not converge, even in sub-steps */
    PR_ERR_NONFINITE = -8,  /* a NaN or Inf appeared; the state was restored */
    PR_ERR_BC = -9,         /* the operation needs other boundary conditions */
    PR_ERR_DT = -10,        /* dt not finite, not positive, or below the resolution of the time */
    PR_ERR_EIGEN = -11,     /* the eigenvalue iteration did not converge */
    PR_ERR_BUDGET = -12     /* a call spent its Newton budget (scene.newton_budget); the state was restored */
};



/* ---- vec3 and unit quaternions -------------------------------------------
 * pr_quat is {w, x, y, z}, Hamilton product, unit norm, ACTIVE rotation:
 * pr_q_rotate(q, v) = q v q* maps body components to lab components
 * (for a frame q the directors are d_j = pr_q_rotate(q, e_j)).
 * pr_q_exp(v) = (cos|v|, sin|v| v/|v|): a rotation by the angle 2|v| about v,
 * so a body-frame rotation vector theta updates a frame by q * exp(theta/2). */
typedef struct pr_vec3 { pr_real x, y, z; } pr_vec3;
typedef struct pr_quat { pr_real w, x, y, z; } pr_quat;

PHOTOROD_DEF pr_vec3 pr_v3(pr_real x, pr_real y, pr_real z);
PHOTOROD_DEF pr_vec3 pr_v3_add(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_vec3 pr_v3_sub(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_vec3 pr_v3_scale(pr_vec3 a, pr_real s);
PHOTOROD_DEF pr_real pr_v3_dot(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_vec3 pr_v3_cross(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_real pr_v3_norm(pr_vec3 a);
PHOTOROD_DEF pr_quat pr_q_mul(pr_quat a, pr_quat b);
PHOTOROD_DEF pr_quat pr_q_conj(pr_quat q);
PHOTOROD_DEF pr_real pr_q_norm(pr_quat q);
PHOTOROD_DEF pr_quat pr_q_normalize(pr_quat q);
/* v -> q v q* (body to lab) and its transpose q* v q (lab to body) */
PHOTOROD_DEF pr_vec3 pr_q_rotate(pr_quat q, pr_vec3 v);
PHOTOROD_DEF pr_vec3 pr_q_rotate_T(pr_quat q, pr_vec3 v);
/* exp of the pure quaternion (0, v); exact inverse of pr_q_log for |v| < pi */
PHOTOROD_DEF pr_quat pr_q_exp(pr_vec3 v);
/* log of a unit quaternion: v with exp(v) = q, |v| in [0, pi] */
PHOTOROD_DEF pr_vec3 pr_q_log(pr_quat q);
/* rotation vector (angle in [0, pi] times axis) of the rotation q stands for */
PHOTOROD_DEF pr_vec3 pr_q_rotvec(pr_quat q);
/* a rotation by angle about a unit axis */
PHOTOROD_DEF pr_quat pr_q_axis_angle(pr_vec3 axis, pr_real angle);
/* frame update q <- q * exp(theta/2) with theta in BODY components, renormalised */
PHOTOROD_DEF pr_quat pr_q_update(pr_quat q, pr_vec3 theta);
/* Curvature (Darboux) vector, body components, between frames qa at s and qb
 * at s + ds: kappa = (2/ds) Im(qa* qb) (sign chosen so Re >= 0). For a
 * rotation by angle a = |kappa| ds this is (2/ds) sin(a/2): exact to
 * O(ds^2) at the midpoint s + ds/2 (PHYSICS.md section 2). */
PHOTOROD_DEF pr_vec3 pr_q_curvature(pr_quat qa, pr_quat qb, pr_real ds);

/* ---- banded linear solver ------------------------------------------------
 * LU factorization with partial pivoting of a general n x n band matrix with
 * kl sub-diagonals and ku super-diagonals, in the layout of LAPACK's
 * dgbtrf/dgbtrs, so that data can be exchanged with LAPACK directly:
 *
 *   column-major band storage with ldab >= 2 kl + ku + 1 rows;
 *   A(i,j) (0-based) lives at  ab[(kl + ku + i - j) + j * ldab]
 *   for max(0, j - ku) <= i <= min(n - 1, j + kl).
 *
 * The top kl rows of every column are workspace: row swaps during pivoting
 * push U up to kl further super-diagonals ("fill-in"), and they land there.
 * You do not have to clear them; pr_band_factor does.  Storage slots that do
 * not correspond to a matrix entry (corners, extra rows when ldab is larger)
 * are never read, so they may hold anything.
 *
 * Typical use:
 *   int ldab = pr_band_ldab(kl, ku);         // ab: ldab * n reals, zeroed
 *   pr_band_add(ab, ldab, n, kl, ku, i, j, v); ...   // assemble
 *   if (pr_band_factor(n, kl, ku, ab, ldab, ipiv) == PR_OK)
 *       pr_band_solve(n, kl, ku, ab, ldab, ipiv, b, n, 1);
 *
 * Partial pivoting makes this work for indefinite matrices too, e.g. the
 * saddle-point (KKT) systems [[K, G^T], [G, 0]] of constrained rods, whose
 * zero diagonal block would stop an elimination without row exchanges.
 */

/* Rows of band storage needed for pr_band_factor: 2 kl + ku + 1.
 * Returns PR_ERR_ARG (negative) if kl < 0, ku < 0 or the result would not
 * fit in an int. */
PHOTOROD_DEF int pr_band_ldab(int kl, int ku);

/* A(i,j) += v in band storage (0-based i, j).
 * Returns PR_ERR_ARG, leaving ab untouched, if (i,j) is outside the matrix
 * or outside the band (i - j > kl or j - i > ku; the fill-in workspace rows
 * are not part of the band), if ab is NULL, or if n < 1, kl < 0, ku < 0 or
 * ldab < 2 kl + ku + 1. */
PHOTOROD_DEF int pr_band_add(pr_real *ab, int ldab, int n, int kl, int ku,
                             int i, int j, pr_real v);

/* LU-factor A in place: P A = L U with unit lower L (kl multipliers per
 * column, stored below the diagonal) and upper U of bandwidth kl + ku (stored
 * on and above the diagonal, including the fill-in rows).  ipiv[j] (0-based)
 * is the row exchanged with row j at step j, j <= ipiv[j] <= min(j + kl, n-1).
 *
 * Returns
 *   PR_OK            success; ab and ipiv are ready for pr_band_solve.
 *   PR_ERR_ARG       n < 1, kl < 0, ku < 0, ldab < 2 kl + ku + 1, or a NULL
 *                    pointer; nothing is touched.
 *   PR_ERR_SINGULAR  A has a non-finite entry, or some pivot is zero, not
 *                    finite, or |pivot| <= (kl + ku + 1) * eps * max|A(i,j)|
 *                    (eps = PHOTOROD_EPS, the working precision's epsilon).
 *                    The matrix is singular to working precision (or is so
 *                    badly scaled/conditioned, cond(A) beyond ~1/(kl+ku+1)/eps,
 *                    that no digit of a solution could be trusted).  ab and
 *                    ipiv are then partly overwritten and must not be used.
 * Why this threshold: rounding A to working precision and eliminating with
 * at most kl + 1 rounded operations per entry changes each entry by about
 * (kl + ku + 1) eps max|A|, so a pivot that small is indistinguishable from
 * an exact zero (exactly singular matrices give such pivots after rounding).
 * A pivot is never smaller than sigma_min(A) / ||L|| with ||L|| a small
 * multiple of kl + 1, so well-conditioned matrices stay far above it; the
 * threshold is relative, so scaling A by any power of ten changes nothing. */
PHOTOROD_DEF int pr_band_factor(int n, int kl, int ku, pr_real *ab, int ldab,
                                int *ipiv);

/* pr_band_factor with the caller's threshold: a pivot with
 * |pivot| <= rel_tol * max|A| (or not finite) is PR_ERR_SINGULAR. rel_tol = 0
 * flags only exact zeros. For badly scaled matrices, where a legitimate pivot
 * (a Schur complement of a stiff block, say) can be far below
 * (kl + ku + 1) eps max|A|, the caller knows better than the default; the
 * rod solver uses 0 and lets Newton judge its steps. PR_ERR_ARG for a
 * negative or non-finite rel_tol. */
PHOTOROD_DEF int pr_band_factor_tol(int n, int kl, int ku, pr_real *ab, int ldab,
                                    int *ipiv, pr_real rel_tol);

/* Solve A X = B using the factors from a successful pr_band_factor.  B has
 * nrhs columns stored column-major with leading dimension ldb >= n and is
 * overwritten by X.  nrhs == 0 is allowed and does nothing.
 * Returns
 *   PR_OK            success.
 *   PR_ERR_ARG       n < 1, kl < 0, ku < 0, ldab too small, ldb < n,
 *                    nrhs < 0, a NULL pointer, or an ipiv entry outside
 *                    [j, min(j + kl, n - 1)] (not factors of this shape).
 *   PR_ERR_SINGULAR  a zero or non-finite diagonal of U (the factorization
 *                    had failed).
 * On an error b is left untouched. */
PHOTOROD_DEF int pr_band_solve(int n, int kl, int ku, const pr_real *ab,
                               int ldab, const int *ipiv, pr_real *b, int ldb,
                               int nrhs);

/* ---- cross-sections: properties, photo-curvature, quadrature --------------
 * A section is a circle of radius R or a rectangle of thickness h along d1
 * and width b along d2 (a square is b == h). Body coordinates y1 along d1,
 * y2 along d2, origin at the centroid. SI units throughout.
 *
 *   pr_section s = pr_section_circle(7.5e-6);
 *   pr_section_props p;
 *   pr_section_properties(&s, 0.56e-6, 1e-3, 0.05, &p);  -> p.I1, p.gamma1 ...
 *
 * Photo-curvature (PHYSICS.md section 4): under light of body components
 * (Lambda1, Lambda2) [W/m^2] the reduced model's spontaneous curvature tends
 * to kappa0 = (gamma1 Lambda2, -gamma2 Lambda1), gamma in m/W.
 *
 * Quadrature for the full (cis-density) model: pr_section_quad_points gives
 * points y and weights w with sum_k w_k g(y_k) ~ int g dA, graded so that
 * the Beer's-law skin of depth d is resolved along the whole boundary (light
 * may come from any in-plane direction). Sizes: pr_section_quad_count.
 * The caller owns every array; nothing here allocates. */
/* section shapes; a scene's PR_SECTION_SQUARE is a rectangle of side `thickness` */
enum { PR_SECTION_CIRCLE = 0, PR_SECTION_RECT = 1, PR_SECTION_SQUARE = 2 };
/* the largest Gauss-Legendre order a quadrature panel may use */
enum { PR_SECTION_GL_MAX = 32 };
/* the largest angular count of the circle rule */
enum { PR_SECTION_THETA_MAX = 1048576 };

typedef struct pr_section {
    int shape;  /* PR_SECTION_CIRCLE or PR_SECTION_RECT (PR_SECTION_SQUARE is a scene value only) */
    pr_real R;  /* [m] circle radius (circle only) */
    pr_real h;  /* [m] rectangle thickness along d1 (rectangle only) */
    pr_real b;  /* [m] rectangle width along d2 (rectangle only; square: b = h) */
} pr_section;

typedef struct pr_section_props {
    pr_real area;   /* [m^2] A */
    pr_real I1;     /* [m^4] int y2^2 dA, bending about d1 (stiffness E I1) */
    pr_real I2;     /* [m^4] int y1^2 dA, bending about d2 (stiffness E I2) */
    pr_real J;      /* [m^4] torsion constant (twisting stiffness G J) */
    pr_real gamma1; /* [m/W] kappa0_1 = gamma1 Lambda2 (light along d2) */
    pr_real gamma2; /* [m/W] kappa0_2 = -gamma2 Lambda1 (light along d1) */
} pr_section_props;

/* Resolution of the 2D rule. Zero in a field means its default; a NULL
 * pointer means all defaults.
 *   field    default  range                     meaning
 *   n_skin   6        1 .. PR_SECTION_GL_MAX    Gauss points per skin panel
 *   n_core   6        1 .. PR_SECTION_GL_MAX    Gauss points per core panel
 *   n_theta  64       4 .. PR_SECTION_THETA_MAX circle: angular points, even
 * Each 1D rule runs from a lit face inward: skin panels of widths d, 2d,
 * 4d, ... until the skin is 63 d deep (exp(-63) ~ 4e-28) or the next panel
 * would reach the end (the middle of a rectangle side, the centre of a
 * circle), then one core panel to the end. Points: circle
 * (k n_skin + n_core) n_theta, rectangle 4 (k1 n_skin + n_core)(k2 n_skin +
 * n_core), k <= 6 the skin panels per face (pr_section_quad_count).
 * n_theta must be even: the grid is then symmetric under y -> -y, which
 * makes the linear-law moments exact in theta despite the kink of the circle
 * profile at the shadow boundary (see the implementation). n_theta is
 * validated but unused for rectangles. Accuracy of the linear-law kappa0
 * against the reduced model at the defaults: <= 4e-9 relative for
 * d/size in [1e-3, 10], any light direction. */
typedef struct pr_section_quad_opts {
    int n_skin;   /* Gauss points per skin panel, 6 */
    int n_core;   /* Gauss points in the core panel, 6 */
    int n_theta;  /* circle: trapezoid points in theta (even), 64 */
} pr_section_quad_opts;

/* A circle of radius R, a rectangle h (along d1) by b (along d2). They do
 * not validate; every function below does. */
PHOTOROD_DEF pr_section pr_section_circle(pr_real R);
PHOTOROD_DEF pr_section pr_section_rect(pr_real h, pr_real b);

/* Area, second moments, torsion constant and the photo-curvature
 * coefficients for penetration depth `depth` [m], cis production `alpha`
 * [m^2/W] and cis strain `lambda` [-] (PHYSICS.md section 4):
 *   gamma1 = -(alpha lambda / I1) int f_2 y2 dA,
 *   gamma2 = -(alpha lambda / I2) int f_1 y1 dA,
 * f_j the Beer's-law profile for light along +d_j, computed by graded
 * Gauss-Legendre quadrature (relative error near rounding for depth/size
 * from 1e-3 to 10). J: circle pi R^4 / 2; rectangle the Saint-Venant series.
 * PR_ERR_ARG (and *out untouched) for NULL pointers, an unknown shape, sizes
 * or depth not finite and positive, alpha or lambda not finite. */
PHOTOROD_DEF int pr_section_properties(const pr_section *sec, pr_real depth,
                                       pr_real alpha, pr_real lambda,
                                       pr_section_props *out);

/* opts with each zero field replaced by its default (opts may be NULL).
 * Does not validate: pr_section_quad_count does. */
PHOTOROD_DEF pr_section_quad_opts pr_section_quad_defaults(const pr_section_quad_opts *opts);

/* The number of points pr_section_quad_points writes for this section, depth
 * [m] and resolution (opts may be NULL), in *count. PR_ERR_ARG for a bad
 * section, depth or opts field (out of the table's range, odd n_theta). */
PHOTOROD_DEF int pr_section_quad_count(const pr_section *sec, pr_real depth,
                                       const pr_section_quad_opts *opts, int *count);

/* Fill y1[k], y2[k] [m] and w[k] [m^2], k < *count, with a rule for
 * int g(y1, y2) dA over the section: all w > 0; exact (in exact arithmetic)
 * for polynomials of degree <= 2 min(n_skin, n_core) - 1 in y1 and in y2
 * (rectangle), or for g r a polynomial in r of that degree times a
 * trigonometric polynomial of degree < n_theta in theta (circle; the area
 * element r is inside w). So area, I1, I2 are exact for any valid opts.
 *   rectangle: tensor product of 1D rules in y1 and y2, each graded toward
 *              both faces; points ordered with y2 varying fastest.
 *   circle:    polar grid, radial rule graded toward r = R times the
 *              trapezoid rule at theta_j = 2 pi j / n_theta from +d1 toward
 *              +d2; points ordered with theta varying fastest.
 * capacity is the length of each array. PR_ERR_ARG, nothing written, for a
 * NULL pointer (count may be NULL), bad arguments as for
 * pr_section_quad_count, or capacity below the count. */
PHOTOROD_DEF int pr_section_quad_points(const pr_section *sec, pr_real depth,
                                        const pr_section_quad_opts *opts,
                                        pr_real *y1, pr_real *y2, pr_real *w,
                                        int capacity, int *count);

/* The local intensity Lambda(y) [W/m^2] at the point (y1, y2) [m] of the
 * section under light of body components (Lambda1, Lambda2) [W/m^2], signed
 * (PHYSICS.md section 4), in *out (n_c = alpha Lambda(y) at steady state):
 *   rectangle: |Lambda1| f_1(y1) + |Lambda2| f_2(y2); Lambda_j > 0 lights the
 *              face at y_j = -h/2 (or -b/2), Lambda_j < 0 the opposite face;
 *   circle:    Lambda_perp sin(theta) exp(-(R - r)/d) on the lit half (the
 *              side the light comes from, y . Lambda < 0), 0 on the dark half;
 *              theta from the diameter perpendicular to the light.
 * Points outside the section are not rejected; the depth below the surface
 * is clamped at 0 so that f stays in [0, 1]. The depth is recomputed from
 * y, so in float it is known to ~eps size, a relative eps size/d of the
 * skin (1e-4 at d/size = 1e-3). PR_ERR_ARG (*out = 0 if out is not NULL)
 * for a bad section or depth, or a non-finite y or Lambda. */
PHOTOROD_DEF int pr_section_intensity(const pr_section *sec, pr_real depth,
                                      pr_real y1, pr_real y2,
                                      pr_real Lambda1, pr_real Lambda2,
                                      pr_real *out);

/* ---- the scene: every parameter of a simulation ---------------------------
 * A plain struct, SI units, angles in radians. pr_scene_default() fills it
 * with PHYSICS.md section 8 values and the seed's Fig. 2 scene;
 * pr_scene_set() sets any field by name from text (angles in degrees there).
 *
 * ONE TABLE drives it: each row below is one field, and the struct, the
 * defaults, pr_scene_set's keys, pr_scene_check's ranges, pr_scene_keys and
 * pr_scene_field_info (the examples' --help) are all generated from it. A new
 * parameter is one row. Columns:
 *   X(kind, name, default, lo, hi, lo_open, value names, unit, meaning)
 * kind REAL (pr_real), ANGLE (pr_real in radians; default and range in
 * degrees, as the text keys take them), INT (int), ENUM (int: the index of its
 * value name, 0 .. count - 1). The range is [lo, hi] (lo excluded if lo_open).
 * A value out of range makes pr_scene_set return PR_ERR_VALUE and
 * pr_scene_check PR_ERR_SCENE. */
/* end conditions at s = 0 and s = L: clamped holds position and frame,
 * pinned the position only (no moment), free nothing */
enum { PR_BC_CLAMPED_CLAMPED = 0, PR_BC_CLAMPED_FREE = 1, PR_BC_FREE_FREE = 2, PR_BC_CLAMPED_PINNED = 3 };
enum { PR_STEPPER_EULER = 0, PR_STEPPER_BDF2 = 1, PR_STEPPER_TRAPEZOID = 2 };
enum { PR_INERTIA_FULL = 0, PR_INERTIA_TRANSLATIONAL = 1, PR_INERTIA_NONE = 2 };
enum { PR_LIGHT_REDUCED = 0, PR_LIGHT_FULL = 1, PR_LIGHT_OFF = 2 };
enum { PR_KINETICS_LINEAR = 0, PR_KINETICS_SATURATING = 1 };

#define PHOTOROD_SCENE_FIELDS(X) \
    X(INT, n, 32, 2, 100000, 0, 0, "-", "segments (joints at their ends)") \
    X(REAL, L, 15e-3, 0, 1e3, 1, 0, "m", "fiber length") \
    X(REAL, D, 15e-6, 0, 1, 1, 0, "m", "diameter of a circular section") \
    X(ENUM, section, PR_SECTION_CIRCLE, 0, 0, 0, "circle|rect|square", "-", \
      "cross-section: circle (D), rect (thickness x width) or square (side thickness)") \
    X(REAL, width, 15e-6, 0, 1, 1, 0, "m", "rectangle width b along d2 (a square ignores it; valid all the same)") \
    X(REAL, thickness, 15e-6, 0, 1, 1, 0, "m", "rectangle thickness h along d1, the square's side") \
    X(REAL, E, 4e9, 0, 1e13, 1, 0, "Pa", "Young's modulus") \
    X(REAL, nu, 0.5, -1, 0.5, 1, 0, "-", "Poisson ratio (G = E / (2 (1 + nu)))") \
    X(REAL, rho, 1200, 0, 1e5, 0, 0, "kg/m^3", "density") \
    X(REAL, Lb, 0.9, 0, 1, 1, 0, "-", "end-to-end distance / L after pre-stress") \
    X(ANGLE, phi, 60, -36000, 36000, 0, 0, "deg", "pre-twist of the s = L end about +X") \
    X(REAL, intensity, 300, 0, 1e9, 0, 0, "W/m^2", "light intensity Lambda") \
    X(ANGLE, psi1, 30, -360, 360, 0, 0, "deg", "light angle to +X") \
    X(ANGLE, psi2, 20, -360, 360, 0, 0, "deg", "light azimuth about X from the XY plane") \
    X(REAL, alpha, 1e-3, 0, 1e6, 0, 0, "m^2/W", "cis production per intensity") \
    X(REAL, tau, 0.1, 0, 1e9, 1, 0, "s", "cis lifetime") \
    X(REAL, lambda, 0.05, -1e3, 1e3, 0, 0, "-", "cis strain per cis fraction") \
    X(REAL, depth, 0.56e-6, 0, 1, 1, 0, "m", "Beer's-law penetration depth d") \
    X(REAL, mu, 1e-3, 0, 1e6, 0, 0, "Pa s", "fluid viscosity (0 = vacuum; 1e-3 water)") \
    X(REAL, bead_drag, 1, 0, 1e12, 1, 0, "N s/m", "bead drag C_b (identity times this; 1 is the seed's)") \
    X(REAL, bead_radius, 0, 0, 1, 0, 0, "m", "if > 0, C_b = 6 pi mu a of a Stokes sphere instead") \
    X(REAL, gravity_x, 0, -1e6, 1e6, 0, 0, "m/s^2", "uniform gravity g, X component (a body force rho A g)") \
    X(REAL, gravity_y, 0, -1e6, 1e6, 0, 0, "m/s^2", "gravity, Y component") \
    X(REAL, gravity_z, 0, -1e6, 1e6, 0, 0, "m/s^2", "gravity, Z component") \
    X(ENUM, bc, PR_BC_CLAMPED_CLAMPED, 0, 0, 0, "clamped-clamped|clamped-free|free-free|clamped-pinned", "-", \
      "end conditions at s = 0 and s = L") \
    X(REAL, dt, 1e-3, 0, 1e6, 1, 0, "s", "time step of pr_advance and pr_run") \
    X(REAL, t_end, 2, 0, 1e9, 0, 0, "s", "simulated time of pr_run") \
    X(REAL, rtol, 0, 0, 1, 0, 0, "-", \
      "pr_advance, pr_run: relative tolerance of each step's local error (dt then only the first step); " \
      "0 = fixed steps of dt") \
    X(REAL, atol, 0, 0, 1e3, 0, 0, "m, rad", \
      "with rtol > 0: absolute tolerance, in metres for node positions and radians for frames and the " \
      "light's kappa0 per joint; 0 = rtol L and rtol rad") \
    X(ENUM, stepper, PR_STEPPER_BDF2, 0, 0, 0, "euler|bdf2|trapezoid", "-", "time stepper") \
    X(REAL, rho_inf, 0, 0, 1, 0, 0, "-", \
      "bdf2 only: spectral radius at infinite stiffness, 0 (= BDF2, strongest damping of unresolved " \
      "modes) .. 1 (= trapezoid, none); second order for every value") \
    X(ENUM, inertia, PR_INERTIA_FULL, 0, 0, 0, "full|translational|none", "-", "inertia the model carries") \
    X(ENUM, light_model, PR_LIGHT_REDUCED, 0, 0, 0, "reduced|full|off", "-", \
      "photochemistry: kappa0 per joint, or the cis fraction over the section") \
    X(ENUM, kinetics, PR_KINETICS_LINEAR, 0, 0, 0, "linear|saturating", "-", "cis kinetics of light_model full") \
    X(INT, newton_max, 25, 1, 1000, 0, 0, "-", "Newton iterations per (sub-)step before it is split") \
    X(REAL, newton_tol, 0, 0, 1, 0, 0, "-", \
      "Newton stops when the scaled update is below this; 0 = automatic (1e-9 double, 1e-6 float; " \
      "1e-13 double for a free swimmer)") \
    X(INT, substep_max, 8, 0, 30, 0, 0, "-", "halvings of a failing step before PR_ERR_NEWTON") \
    X(INT, newton_budget, 5000, 1, 1000000000, 0, 0, "-", \
      "Newton iterations one pr_step or pr_equilibrium may spend in all (pr_prestress ten times that; then PR_ERR_BUDGET)") \
    X(REAL, light_t_on, 0, -1e9, 1e9, 0, 0, "s", "the light switches on at this time") \
    X(REAL, light_duration, 0, 0, 1e9, 0, 0, "s", "and stays on this long; 0 = for ever") \
    X(REAL, light_ramp, 0, 0, 1e9, 0, 0, "s", "linear ramp from 0 to full after switching on") \
    X(REAL, pulse_period, 0, 0, 1e9, 0, 0, "s", "square pulses of this period; 0 = steady") \
    X(REAL, pulse_duty, 0.5, 0, 1, 1, 0, "-", "fraction of each period the light is on") \
    X(REAL, spot_center, 0.5, -1, 2, 0, 0, "-", "centre of a lit spot along s, as s/L") \
    X(REAL, spot_width, 0, 0, 10, 0, 0, "-", "its width as a fraction of L; 0 = the whole fiber") \
    X(INT, quad_skin, 6, 1, 32, 0, 0, "-", "light_model full: Gauss points per skin panel (pr_section_quad_opts)") \
    X(INT, quad_core, 6, 1, 32, 0, 0, "-", "light_model full: Gauss points in the core panel") \
    X(INT, quad_theta, 16, 4, 4096, 0, 0, "-", "light_model full: angular points of a circle (even)") \
    X(INT, stability, 0, 0, 1, 0, 0, "-", \
      "1: memory for pr_stability_analysis, 16 (9 n + 3) reals more (a scene that does not ask does not pay)") \
    X(INT, free, 0, 0, 1, 0, 0, "-", \
      "1: a free swimmer: both clamps on a rigid body (a bead of radius bead_radius > 0), force- and torque-free " \
      "(PHYSICS.md section 12; needs clamped-clamped and mu > 0)")

#define PHOTOROD__TYPE_REAL pr_real
#define PHOTOROD__TYPE_ANGLE pr_real
#define PHOTOROD__TYPE_INT int
#define PHOTOROD__TYPE_ENUM int
/* Light schedules (PHYSICS.md section 4.5): intensity, psi1 and psi2 may be
 * piecewise-linear functions of time. pr_scene_set takes them as text
 * "t0:v0,t1:v1,..." (times [s] strictly increasing, values in the field's
 * unit and range: degrees for the angles), e.g. psi1 "0:30,5:30,5.5:150";
 * constant before t0 and after the last knot. A plain number sets the
 * constant field and clears its schedule (count 0), so a scene without
 * schedules is what it always was. */
enum { PR_SCHEDULE_KNOTS = 8 };
enum { PR_SCHEDULE_INTENSITY = 0, PR_SCHEDULE_PSI1 = 1, PR_SCHEDULE_PSI2 = 2, PR_SCHEDULE_FIELDS = 3 };
typedef struct pr_schedule {
    pr_real t[PR_SCHEDULE_KNOTS]; /* [s] knot times, strictly increasing */
    pr_real v[PR_SCHEDULE_KNOTS]; /* values at the knots (angles in radians) */
    int count;                    /* knots in use; 0: the plain field holds for all times */
} pr_schedule;

#define PHOTOROD__SCENE_MEMBER(kind, name, def, lo, hi, lo_open, names, unit, meaning) PHOTOROD__TYPE_##kind name;
typedef struct pr_scene {
    PHOTOROD_SCENE_FIELDS(PHOTOROD__SCENE_MEMBER)
    pr_schedule schedule[PR_SCHEDULE_FIELDS]; /* [PR_SCHEDULE_*]: intensity, psi1, psi2 in time
                                                 (all count 0 by default) */
} pr_scene;
#undef PHOTOROD__SCENE_MEMBER

/* One row of the table, for help texts and tools: pr_scene_field_info(i)
 * for i = 0, 1, ... until it returns NULL. */
typedef struct pr_scene_field {
    const char *name;     /* the key of pr_scene_set */
    const char *unit;     /* SI unit ("deg" for angles, "-" for none) */
    const char *meaning;  /* one line */
    const char *names;    /* an enum's value names, '|'-separated; NULL otherwise */
    double def;           /* the default (an enum: its index; an angle: degrees) */
    double lo, hi;        /* the range (the same units), as the table writes it; a float
                             build only reads these as data: pr_scene_set compares the
                             text with them exactly, pr_scene_check the value with them
                             rounded to float (a bound beyond the float range as the
                             largest float) */
    int lo_open;          /* 1: lo itself is not allowed */
} pr_scene_field;

PHOTOROD_DEF pr_scene pr_scene_default(void);
/* Set one parameter from text: `key` as in the table above, angles in
 * degrees, an enum by its value name. Returns PR_OK, PR_ERR_KEY (unknown
 * key), PR_ERR_VALUE (malformed, not finite, or out of range; the scene is
 * left unchanged) or PR_ERR_ARG. */
PHOTOROD_DEF int pr_scene_set(pr_scene *sc, const char *key, const char *value);
/* A schedule's text (see pr_schedule) for the key "intensity", "psi1" or
 * "psi2" into *out: PR_OK, PR_ERR_KEY (another key) or PR_ERR_VALUE with
 * *why (if not NULL) naming the fault: "schedule: a malformed time",
 * "schedule: a malformed or out-of-range value", "schedule: times not
 * increasing", "schedule: more than PR_SCHEDULE_KNOTS knots", "schedule: a
 * knot without ':'", "schedule: empty". *out is untouched on failure.
 * pr_scene_set calls it for a text with a ':' (and returns its code). */
PHOTOROD_DEF int pr_schedule_parse(const char *key, const char *text, pr_schedule *out, const char **why);
/* The value of schedule field f (PR_SCHEDULE_*) of the scene at time t: the
 * plain field when its schedule is empty, else the piecewise-linear
 * interpolation (constant outside the knots). */
PHOTOROD_DEF pr_real pr_schedule_value(const pr_scene *sc, int f, pr_real t);
/* Check the whole scene: PR_OK or PR_ERR_SCENE; *field (if not NULL) names
 * the first offending field. */
PHOTOROD_DEF int pr_scene_check(const pr_scene *sc, const char **field);
/* The names pr_scene_set knows, NULL-terminated, for help texts. */
PHOTOROD_DEF const char *const *pr_scene_keys(void);
/* Row i of the scene table (NULL past the last). */
PHOTOROD_DEF const pr_scene_field *pr_scene_field_info(int i);
PHOTOROD_DEF const char *pr_error_string(int err);

/* ---- the simulation ------------------------------------------------------
 * Discretisation (PHYSICS.md sections 2, 3): n segments of length h = L/n,
 * each with a unit-quaternion frame q_i at its midpoint; n+1 nodes x_i.
 * Constraints x_{i+1} - x_i = h d3(q_i) (inextensible, unshearable) carry
 * multipliers lambda_i = the internal force n in segment i (lab frame,
 * positive = tension). Joints j = 1..n-1 between segments j-1 and j, and at
 * a clamped end a half-length joint between the clamp frame and the end
 * segment (j = 0 and j = n), carry m = B (kappa - kappa0). */
typedef struct pr_sim pr_sim;
/* The layout of the Newton system (PHYSICS.md section 14): unknowns per
 * segment [x_i, theta_i, lambda_i] (and 3 for the last node, N = 9 n + 3),
 * and the half band width kl = ku of its matrix. */
enum { PR_SEGMENT_UNKNOWNS = 9, PR_BAND_WIDTH = 11 };

/* Bytes pr_sim_init needs for this scene; 0 if the scene is invalid or its
 * size does not fit a size_t (then pr_sim_init and pr_sim_create fail with
 * PR_ERR_MEMORY). Every size computation is checked for overflow. */
PHOTOROD_DEF size_t pr_sim_size(const pr_scene *sc);
/* Build a simulation in caller memory (no heap): the rod straight along +X
 * from the origin, d1 = e_Y, d2 = e_Z, d3 = e_X, at rest, t = 0. Returns NULL
 * and sets *err (PR_ERR_ARG, PR_ERR_SCENE, PR_ERR_MEMORY) on failure. The
 * memory must stay valid while the sim is used; nothing else is allocated. */
PHOTOROD_DEF pr_sim *pr_sim_init(void *mem, size_t bytes, const pr_scene *sc, int *err);
/* The same through PHOTOROD_MALLOC; release with pr_sim_destroy. */
PHOTOROD_DEF pr_sim *pr_sim_create(const pr_scene *sc, int *err);
PHOTOROD_DEF void pr_sim_destroy(pr_sim *sim);

/* Pre-stress (PHYSICS.md section 5): quasi-static continuation from straight
 * to end-to-end distance Lb L and twist phi, the s = L end moving, with an
 * imperfection toward +Y; leaves the rod clamped at rest, t = 0. Needs both
 * end positions held, and both frames for phi != 0 (PR_ERR_BC otherwise,
 * the state untouched). With Lb = 1 and phi = 0 there is nothing to do for
 * any ends: the straight rod at rest. On failure the sim is straight. */
PHOTOROD_DEF int pr_prestress(pr_sim *sim);
/* Advance by dt [s] (Newton on the banded system; a failing step is split
 * into halves up to scene.substep_max times). On error the state is exactly
 * as before the call. */
PHOTOROD_DEF int pr_step(pr_sim *sim, pr_real dt);
/* Advance to time t [s] in steps of scene.dt, the last one shortened to land
 * on t (a remainder within 1e-6 dt of a whole step is a whole step, one
 * below 1e-6 dt is dropped: no sliver steps). On an error
 * the sim stays at the last step that succeeded; t not after pr_time is
 * PR_OK with nothing done, t not finite is PR_ERR_DT. pr_run advances to
 * scene.t_end.
 * With scene.rtol > 0 the steps are error-controlled instead: each step's
 * local error estimate (positions against atol + rtol |x|, frame rotations
 * and the light's kappa0 angle per joint against atol) must be below 1 in
 * the RMS, else the step is retried shorter; dt is only the first step, the
 * next one is proposed from the estimate (stats.rejected counts the retries). */
PHOTOROD_DEF int pr_advance(pr_sim *sim, pr_real t);
/* rtol > 0 only: one accepted error-controlled step toward t, never past it
 * (to sample a run at the steps the error control takes); PR_ERR_ARG with
 * rtol = 0. */
PHOTOROD_DEF int pr_advance_step(pr_sim *sim, pr_real t);
PHOTOROD_DEF int pr_run(pr_sim *sim);
/* Static equilibrium with the current kappa0 and clamps (Newton from the
 * current shape); velocities are zeroed. */
PHOTOROD_DEF int pr_equilibrium(pr_sim *sim);

PHOTOROD_DEF pr_real pr_time(const pr_sim *sim);
PHOTOROD_DEF int pr_segments(const pr_sim *sim);
PHOTOROD_DEF const pr_scene *pr_sim_scene(const pr_sim *sim);
/* node positions [m], 3 (n+1) values x0 y0 z0 x1 ... */
PHOTOROD_DEF int pr_nodes(const pr_sim *sim, pr_real *xyz);
/* node velocities [m/s], 3 (n+1) values */
PHOTOROD_DEF int pr_velocities(const pr_sim *sim, pr_real *v);
/* segment frames, n quaternions (w x y z each) */
PHOTOROD_DEF int pr_frames(const pr_sim *sim, pr_quat *q);
/* internal force [N] of each segment, lab frame, n vectors */
PHOTOROD_DEF int pr_internal_forces(const pr_sim *sim, pr_vec3 *f);
/* curvature kappa and spontaneous curvature kappa0 [1/m] at the n+1 joint
 * slots (body components; slots 0 and n are the clamp joints, zero at a free
 * end); either pointer may be NULL */
PHOTOROD_DEF int pr_curvatures(const pr_sim *sim, pr_vec3 *kappa, pr_vec3 *kappa0);
/* set kappa0 at the n+1 joint slots (body components, 1/m) */
PHOTOROD_DEF int pr_set_kappa0(pr_sim *sim, const pr_vec3 *kappa0);
/* Force [N] and moment [N m] the clamps apply to the rod at s = 0 and s = L
 * (lab frame; moments about the end node). Any pointer may be NULL. */
PHOTOROD_DEF int pr_end_reactions(const pr_sim *sim, pr_vec3 *F0, pr_vec3 *M0, pr_vec3 *FL, pr_vec3 *ML);
/* Move a clamp (end 0: s = 0, end 1: s = L) to position [m] and frame q; it
 * takes effect at the end of the next step (prescribed motion). */
PHOTOROD_DEF int pr_set_clamp(pr_sim *sim, int end, pr_vec3 pos, pr_quat q);
/* Energies [J]: elastic (bending + twist), translational and rotational
 * kinetic. Any pointer may be NULL. The accessors that compute (energies,
 * reactions, forces, the bead) return PR_ERR_NONFINITE when a result is not
 * finite (a float overflow), the values written as they are. */
PHOTOROD_DEF int pr_energies(const pr_sim *sim, pr_real *elastic, pr_real *kinetic_t, pr_real *kinetic_r);
/* Replace positions, frames and velocities (3(n+1), n, 3(n+1), 3n values;
 * v and w may be NULL for rest); the frames are renormalised, the history of
 * the multistep method is reset. Positions must satisfy the constraints to
 * the caller's accuracy (they are not projected). A free swimmer's body
 * stays where it is; its clamps hold nodes 0 and n from the next step. */
PHOTOROD_DEF int pr_set_state(pr_sim *sim, const pr_real *xyz, const pr_quat *q, const pr_real *v, const pr_real *w);
/* body angular velocities [rad/s], 3n values */
PHOTOROD_DEF int pr_angular_velocities(const pr_sim *sim, pr_real *w);
/* solver statistics of the last pr_step / pr_prestress / pr_equilibrium */
typedef struct pr_stats {
    int newton_iters;     /* Newton iterations of the last call, all sub-steps */
    int substeps;         /* sub-steps taken by the last pr_step (1 = none) */
    long total_newton;    /* since creation */
    long total_steps;     /* accepted (sub-)steps since creation */
    long total_substeps;  /* steps that had to be split */
    long rejected;        /* rtol > 0: steps pr_advance tried and took back (error test or Newton) */
} pr_stats;
PHOTOROD_DEF int pr_get_stats(const pr_sim *sim, pr_stats *st);
/* Light (PHYSICS.md section 4): propagation direction e_L of the scene's
 * (psi1, psi2), and the intensity factor in [0, 1] of the time profile and
 * spot at time t and arc length s. */
PHOTOROD_DEF pr_vec3 pr_light_direction(const pr_scene *sc);
/* the same at time t with the schedules of psi1, psi2 (section 4.5); equal
 * to pr_light_direction bit for bit when there are none */
PHOTOROD_DEF pr_vec3 pr_light_direction_at(const pr_scene *sc, pr_real t);
PHOTOROD_DEF pr_real pr_light_factor(const pr_scene *sc, pr_real t, pr_real s);
/* photo-curvature coefficients gamma1, gamma2 [m/W] of the sim's section */
PHOTOROD_DEF int pr_photo_gamma(const pr_sim *sim, pr_real *gamma1, pr_real *gamma2);
/* The sim's cross-section (the scene's as a pr_section: a square is a
 * rectangle), its properties (A, I1, I2, J, gamma1, gamma2) and its
 * stiffnesses B = (E I1, E I2, G J) [N m^2]; any pointer may be NULL. */
PHOTOROD_DEF int pr_sim_section(const pr_sim *sim, pr_section *sec, pr_section_props *props, pr_vec3 *stiffness);
/* the full model's cis fraction at the quadrature points of joint slot j
 * (count values, count = pr_cis_points(sim)); PR_ERR_ARG if light_model is
 * not full */
PHOTOROD_DEF int pr_cis_points(const pr_sim *sim);
PHOTOROD_DEF int pr_cis_fraction(const pr_sim *sim, int j, pr_real *nc);

/* last error of this sim and a short static text naming its cause */
PHOTOROD_DEF int pr_last_error(const pr_sim *sim, const char **detail);

/* ---- motion analysis (PHYSICS.md section 7) --------------------------------
 * A tracker the caller feeds after every step. It follows one node (the
 * midpoint by default): its whirl angle about X, atan2(z, y), unwrapped; its
 * radial distance sqrt(y^2 + z^2); upward crossings of y through its running
 * mean; full turns of the angle; the largest node speed; the bulge (the node
 * farthest from X: its radius and its position along X). After t_transient
 * it keeps the times of those events (the last PHOTOROD_MOTION_EVENTS of each) and,
 * if given, the running integral of a vector quantity (the propulsive force,
 * say) at each event, so averages over whole periods need no storage of the
 * series. pr_motion_result classifies the motion and measures its frequency. */
enum {
    PR_MOTION_UNKNOWN = 0,     /* too short a run to tell */
    PR_MOTION_STATIONARY = 1,  /* photo-stationary: the motion has died out */
    PR_MOTION_FLAPPING = 2,    /* planar oscillation through the axis, no net turn */
    PR_MOTION_WHIRLING = 3,    /* monotonic turning about X, bulge radius within 10% */
    PR_MOTION_COUPLED = 4,     /* turning while the bulge radius swings by more than 10% */
    PR_MOTION_IRREGULAR = 5    /* moving, but neither periodic turning nor flapping */
};
#define PHOTOROD_MOTION_EVENTS 64
typedef struct pr_motion_events {
    int count;                         /* events recorded (may exceed the ring) */
    pr_real t[PHOTOROD_MOTION_EVENTS];       /* [s] event times, ring buffer */
    pr_vec3 integral[PHOTOROD_MOTION_EVENTS];/* running integral of the quantity at each */
} pr_motion_events;
typedef struct pr_motion {
    int node;                 /* tracked node, n/2 */
    pr_real t_transient;      /* [s] events before this time are ignored */
    pr_real speed_tol;        /* [m/s] below this largest node speed it is at rest */
    /* running state */
    int started, measuring;   /* fed once / past t_transient */
    int samples;              /* updates past t_transient (fewer than 3: the motion is unknown) */
    pr_real t, angle, y_prev, y_mean_sum, y_mean_t, turns_at_transient, angle_last_turn;
    pr_real r_min, r_max, speed_last;
    pr_real rb_min, rb_max, xb_min, xb_max; /* the bulge after t_transient */
    pr_vec3 p_prev, integral, q_prev;
    pr_motion_events turns;   /* full turns of the whirl angle (either sense) */
    pr_motion_events flaps;   /* upward crossings of y through its mean */
} pr_motion;
typedef struct pr_motion_result {
    int motion;               /* PR_MOTION_* */
    pr_real frequency;        /* [Hz] 1 / mean period over whole periods */
    pr_real frequency_spread; /* [Hz] standard deviation of 1/period over them */
    int periods;              /* whole periods measured */
    pr_real t_first, t_last;  /* [s] the window of those periods */
    pr_vec3 mean_quantity;    /* average of the integrated quantity over the window */
    pr_real whirl_turns;      /* net turns of the tracked node about X after t_transient
                                 (sign: right-handed about +X) */
    pr_real radius_min, radius_max; /* [m] of the tracked node after t_transient */
    pr_real bulge_radius_min, bulge_radius_max; /* [m] extremes after t_transient of the
                                 largest node radius (the fiber's radius: seed's red dots) */
    pr_real bulge_x_min, bulge_x_max; /* [m] range of X of the farthest node after t_transient */
    pr_real speed_end;        /* [m/s] largest node speed at the last update */
} pr_motion_result;
/* start tracking node (-1: the midpoint) of sim; events count after t_transient */
PHOTOROD_DEF int pr_motion_init(pr_motion *m, const pr_sim *sim, int node, pr_real t_transient);
/* feed the state after a step; quantity (may be NULL) is integrated in time */
PHOTOROD_DEF int pr_motion_update(pr_motion *m, const pr_sim *sim, const pr_vec3 *quantity);
PHOTOROD_DEF int pr_motion_get(const pr_motion *m, pr_motion_result *res);
PHOTOROD_DEF const char *pr_motion_name(int motion);
/* radial distance sqrt(y^2 + z^2) of every node from the X axis, n+1 values */
PHOTOROD_DEF int pr_radial_distance(const pr_sim *sim, pr_real *r);

/* ---- propulsion (PHYSICS.md section 6) -------------------------------------
 * The propulsive force F(t) = int_0^L f_drag ds [N, lab frame] of the last
 * step (the resistive-force drag of every segment at the new state). */
PHOTOROD_DEF int pr_propulsive_force(const pr_sim *sim, pr_vec3 *F);
/* The same drag for given node velocities v (3(n+1) values) and the current
 * frames, without stepping: F = -sum_i h [Cn v_perp + Ct v_par] with v the
 * segment's mean velocity. */
PHOTOROD_DEF int pr_drag_force(const pr_sim *sim, const pr_real *v, pr_vec3 *F);
/* Bead drag C_b [N s/m] of the scene (the seed's identity times bead_drag,
 * or 6 pi mu a for a Stokes sphere of radius bead_radius) and the bead:
 * V = -F / C_b, position = int V dt since t = 0 (trapezoidal, every step;
 * no feedback on the fiber). */
PHOTOROD_DEF pr_real pr_bead_drag(const pr_scene *sc);
PHOTOROD_DEF int pr_bead(const pr_sim *sim, pr_vec3 *position, pr_vec3 *velocity);

/* ---- the free swimmer (scene.free = 1, PHYSICS.md section 12) ---------------
 * A rigid body carries both clamps: a bead of radius a = bead_radius whose
 * centre sits a behind the s = 0 clamp (along the fiber's tangent there),
 * and a massless, drag-free frame holding the s = L clamp where the
 * pre-stress left it. It is set when the first step starts (its frame is
 * then the identity) and moves so that fiber plus body are free of force
 * and torque; pr_bead's position is then the centre's trail since then,
 * its velocity the centre's. pr_body: the centre [m], the body frame, the
 * centre's velocity [m/s] and the angular velocity [rad/s] (lab); before
 * the first step where the body will be set, at rest. PR_ERR_BC if the
 * scene is not free (pointers may be NULL). */
PHOTOROD_DEF int pr_body(const pr_sim *sim, pr_vec3 *centre, pr_quat *frame, pr_vec3 *velocity, pr_vec3 *omega);
/* An external force [N] and torque [N m] (lab, the torque about the bead
 * centre) on the body in every later step, 0 by default: a tether, an
 * optical trap, a test's probe. */
PHOTOROD_DEF int pr_body_load(pr_sim *sim, pr_vec3 F, pr_vec3 T);
/* Move the whole swimmer rigidly so that its body has centre `centre` and
 * frame `frame`: nodes, frames, velocities, clamps, body and their history
 * (the body light history in body components is kept: turn the light with
 * it for the same motion). Sets the body if it is not set yet. PR_ERR_VALUE
 * (nothing changed) for a centre or frame not finite, a zero frame or one
 * whose norm overflows. pr_prestress starts from the straight rod at the
 * origin: place the body after it. */
PHOTOROD_DEF int pr_body_place(pr_sim *sim, pr_vec3 centre, pr_quat frame);

/* ---- the flow the fiber drives (PHYSICS.md section 13) ---------------------
 * The fluid velocity around the fiber from the forces it exerts on the fluid
 * at the current state: segment k pushes the fluid with g_k = -f_k (minus its
 * resistive-force drag, section 6.1), spread uniformly along the segment's
 * chord, a line of regularized Stokeslets (Cortez 2001; Cortez, Fauci &
 * Medovikov 2005 in 3D) integrated along the chord in closed form.
 * Divergence-free for any blob size eps; far away the Stokeslet of the total
 * force. Options (pr_flow_opts, NULL for the defaults):
 *   eps          blob size [m]; 0 = the fiber's radius (area-equivalent D/2)
 *   wall         1: a no-slip plane through wall_point with normal wall_normal
 *                (toward the fluid, any length), by the regularized image
 *                system of section 13.2: u = 0 on the plane exactly. Each
 *                segment is then wall_points point blobs at Gauss-Legendre
 *                points (0 = automatic: about one per 2 eps, 2..64), since the
 *                images are summed point by point. Points behind the plane
 *                get u = 0 (the solid); a fiber node on or behind it is
 *                PR_ERR_VALUE.
 * O(count x n); OpenMP over the points where built with -fopenmp. */
typedef struct pr_flow_opts {
    pr_real eps;          /* [m] blob size; 0 = the fiber's radius */
    int wall;             /* 1: a no-slip plane; 0: free space */
    pr_vec3 wall_point;   /* [m] a point of the plane */
    pr_vec3 wall_normal;  /* the plane's normal, pointing into the fluid */
    int wall_points;      /* with the wall: point blobs per segment, 0 = automatic, at most 64 */
} pr_flow_opts;
/* all zero: eps = the radius, no wall */
PHOTOROD_DEF pr_flow_opts pr_flow_defaults(void);
/* u[3i..3i+2] [m/s]: the fluid velocity at points[3i..3i+2] [m], i < count.
 * PR_ERR_ARG for NULL pointers, count < 0, non-finite points or bad opts;
 * PR_ERR_VALUE for no fluid (mu = 0) or a fiber node on or behind the wall;
 * u is written only on PR_OK (or PR_ERR_NONFINITE). */
PHOTOROD_DEF int pr_flow_velocity(const pr_sim *sim, const pr_real *points, int count, pr_real *u,
                                  const pr_flow_opts *opts);
/* Each segment's centre [m] and the force g_k [N] it exerts on the fluid (n
 * each; either may be NULL), and the mechanical power the fiber delivers to
 * the fluid, P = sum_k g_k . vbar_k [W] (>= 0 for the drag law). */
PHOTOROD_DEF int pr_flow_forces(const pr_sim *sim, pr_vec3 *centre, pr_vec3 *g);
PHOTOROD_DEF int pr_flow_power(const pr_sim *sim, pr_real *P);
/* The building block: regularized Stokeslets of point forces g[3k..] [N] at
 * y[3k..] [m], k < nforces, in a fluid of viscosity mu [Pa s], at count
 * points x: u [m/s]. opts->eps (> 0) is the blob size, opts->wall as above
 * (wall_points unused). PR_ERR_ARG for bad arguments, PR_ERR_VALUE for a
 * force on or behind the wall. */
PHOTOROD_DEF int pr_stokeslets(const pr_real *y, const pr_real *g, int nforces, pr_real mu, const pr_flow_opts *opts,
                               const pr_real *x, int count, pr_real *u);

/* ---- stability (PHYSICS.md section 7) --------------------------------------
 * The lowest eigenvalue of the second variation of the potential energy at
 * the current state: elastic energy with the current kappa0 (no inertia, no
 * drag), restricted to the constraints x_{i+1} - x_i = h d3_i and to the
 * boundary conditions (clamped nodes and clamp frames fixed). Negative: the
 * state is not a stable equilibrium shape (snap-through); positive: it is.
 * O(n) per call: inertia counts on the symmetric KKT matrix (Sylvester's law,
 * frontal block LDL^T) bracket it, shifted inverse iteration with the band LU
 * of [[H - s M, G^T], [G, 0]] (the Newton system's banded order, kl = ku = 11)
 * converges to it from below, the Rayleigh quotient gives the value.
 *
 * THE QUADRATIC FORM. H is the Hessian of the Lagrangian
 *     W(x, q) = U(q) + sum_i lambda_i . (x_{i+1} - x_i - h d3(q_i)),
 * U the elastic energy with the current kappa0 and lambda_i the sim's
 * current internal forces (pr_internal_forces: the reactions at an
 * equilibrium; during a motion they also carry the inertia and the drag), in
 * the chart (dx, dtheta) -> (x + dx, q_i exp(dtheta_i / 2)), dtheta_i a BODY
 * rotation vector: v^T H v = d^2/dt^2 W(x + t dx, q exp(t dtheta / 2)) at t = 0,
 * the second derivative along geodesics. It is the symmetric part of the
 * static Newton matrix; away from an equilibrium that matrix is not
 * symmetric (its antisymmetric part is 1/2 [g]x of the torque residual g),
 * at an equilibrium it is. The tangent space is G v = 0, G the linearised
 * constraints; clamped node displacements are zero.
 *
 * THE METRIC. As in the seed (supplement, the constraint int eta^T eta ds =
 * 1 on the rotations), the rotations only:
 *     m(v) = sum_i h |dtheta_i|^2   (the discrete int_0^L |dtheta|^2 ds) [m],
 * positive definite on the tangent space when at least one end is clamped.
 * The eigenvalue sigma = min v^T H v / m(v) over the tangent space is a force
 * [N]; it is REPORTED NONDIMENSIONAL, as sigma L^2 / (E I), E I the smaller
 * bending stiffness min(E I1, E I2). Scale: for a straight clamped-clamped
 * rod under end compression P the first bending mode has, in the continuum,
 * sigma = 4 pi^2 E I / L^2 - P exactly (reported: 4 pi^2 - P L^2 / (E I)), so
 * it crosses zero at the Euler load; the first twist mode of the straight rod
 * is at pi^2 G J / (E I) (6.58 for a round fiber with nu = 0.5). The sign, and
 * the number of negative eigenvalues, do not depend on the metric (Sylvester).
 *
 * THE MULTIPLIERS lambda_i. An equilibrium has them; any other state (a
 * fiber in motion, a shape set by hand) does not, and the Hessian depends on
 * them through the geometric stiffness. PR_MULTIPLIERS_STATIC (the default)
 * takes those of the potential energy alone, without drag or inertia: every
 * segment carries one force F (the node balances), F the least-squares fit of
 * the torque balance, sum_i |T_i + h e3 x R_i^T F|^2 -> min (the part the
 * torques leave open, the tension of a straight rod, is the mean of the
 * current internal forces); with one free end F = 0. This makes H the
 * Riemannian Hessian of the energy on the constraint manifold (the frames,
 * with the metric m, the positions following from them). At an equilibrium F
 * is its reaction. PR_MULTIPLIERS_CURRENT takes the sim's internal forces as
 * they are (pr_internal_forces; in a motion they carry the drag).
 *
 * THE TURN ABOUT THE CLAMP AXIS. Between two clamps on one axis (tangents
 * along it), turning the whole fiber about the axis while each frame turns
 * back about its own tangent moves no clamp. With B1 = B2 and no spontaneous
 * bending (kappa0_1 = kappa0_2 = 0 at every joint) it changes no energy
 * either: the round-fiber NULL MODE, an exact zero eigenvalue at an
 * equilibrium. PR_EXCLUDE_NULL (the default) excludes that mode when it
 * exists: the eigenproblem is solved on the m-orthogonal complement of the
 * turn in the tangent space (one more, bordering, constraint); excluded = 1
 * says so and excluded_sigma is the turn's own Rayleigh quotient (0 to
 * rounding at an equilibrium). PR_EXCLUDE_TURN excludes the turn whenever the
 * clamps allow it, also under light (where it is not a null mode: a whirling
 * fiber moves along it, driven, and the geodesic Hessian is negative along
 * it during part of every turn while the energy along the turn itself stays
 * convex). PR_EXCLUDE_NONE never excludes. A straight fiber on the axis is
 * carried into itself by the turn: nothing is excluded then. */
enum { PR_EXCLUDE_NULL = 0, PR_EXCLUDE_TURN = 1, PR_EXCLUDE_NONE = 2 };
enum { PR_MULTIPLIERS_STATIC = 0, PR_MULTIPLIERS_CURRENT = 1 };
typedef struct pr_stability_opts {
    int exclude;           /* PR_EXCLUDE_*, null (zero-initialised = the defaults) */
    int multipliers;       /* PR_MULTIPLIERS_*, static */
} pr_stability_opts;
typedef struct pr_stability {
    pr_real sigma;         /* [-] lowest eigenvalue, as sigma L^2 / (E I) (above) */
    pr_real sigma_N;       /* [N] the same in SI: sigma of m(v) = int |dtheta|^2 ds */
    pr_real residual;      /* [-] |(H - sigma M) v + G^T mu| / |v| in the metric's norms,
                              like sigma: an eigenvalue lies within it of sigma */
    int unstable_modes;    /* eigenvalues below 0 (an excluded turn not counted) */
    int excluded;          /* 1: the turn about the clamp axis was excluded */
    pr_real excluded_sigma;/* [-] Rayleigh quotient of the excluded turn (0 if none), like sigma */
    int iterations;        /* inverse iterations (band solves) */
    int factorizations;    /* band LU factorizations (shifts) */
    int counts;            /* inertia counts */
} pr_stability;
/* Number of entries of a mode shape: 6 n + 3 (below). */
#define PHOTOROD_MODE_SIZE(n) (6 * (n) + 3)
/* The lowest eigenvalue and its mode at the current state. opts may be NULL
 * (the defaults). res receives the figures above; mode (may be NULL) receives PHOTOROD_MODE_SIZE(n) values: the node
 * displacements dx_i / L (lab frame, 3 (n+1) values x0 y0 z0 x1 ...), then
 * the segment rotations dtheta_i (body frame, radians, 3 n values),
 * normalised to m(v) / L = sum_i (h/L) |dtheta_i|^2 = 1, its sign such that
 * its largest displacement component is positive. It leaves the simulation
 * exactly as it was (it uses the sim's work arrays; pr_step continues
 * identically) and allocates nothing. Returns PR_OK, PR_ERR_ARG, PR_ERR_BC
 * (free-free: the rigid translations have no metric), PR_ERR_SINGULAR or
 * PR_ERR_EIGEN (no convergence; res then holds the last iterate). */
PHOTOROD_DEF int pr_stability_analysis(pr_sim *sim, const pr_stability_opts *opts, pr_stability *res,
                                       pr_real *mode);
/* The same with the default options, the value only: *sigma as
 * sigma L^2 / (E I); mode and iterations (inverse iterations) may be NULL. */
PHOTOROD_DEF int pr_lowest_eigenvalue(pr_sim *sim, pr_real *sigma, pr_real *mode, int *iterations);
/* How many eigenvalues of the same problem lie below sigma_below (as
 * sigma L^2 / (E I)): an inertia count, no iteration (opts may be NULL). */
PHOTOROD_DEF int pr_eigenvalues_below(pr_sim *sim, const pr_stability_opts *opts, pr_real sigma_below, int *count);

/* ---- steady states and their linear stability (PHYSICS.md section 16) -----
 * The fiber as a dynamical system. Its state is the shape (nodes, frames), the
 * velocities (with inertia) and the spontaneous curvature kappa0; a steady
 * state is a shape at rest, in equilibrium, whose kappa0 equals its
 * photo-stationary value on the rod's own frames:
 *     kappa0_j = kappa_in_j + Gamma c_j Lambda,   c_j = (e_L . d2, -e_L . d1, 0)
 * at each joint, d1, d2 of the joint's frame (PHYSICS.md 4; kappa_in's twist
 * component is kept, its bending components are 0). The light is taken as it
 * is at the sim's current time (time profile and spot frozen there).
 *
 * pr_photostationary solves the coupled steady problem by Newton from the
 * current state: the static rows of PHYSICS.md 14.8 with kappa0 = kappa0*(q),
 * the Jacobian including d kappa0* / d q, banded like the step's (O(n) per
 * iteration). On success the sim is left at rest there (like pr_equilibrium)
 * with kappa0 = kappa0*(q) (the full model: its cis field at its steady value
 * alpha Lambda(y)), so pr_step continues from the steady state. Light models:
 * reduced, full with linear kinetics, off (then it is pr_equilibrium). The
 * saturating kinetics is refused (PR_ERR_SCENE). On error the state is left
 * exactly as it was. */
typedef struct pr_steady_opts {
    int max_iter;          /* Newton iterations, 0 = 50 */
    pr_real tol;           /* [-] largest scaled Newton correction to stop at, 0 = the scene's newton tol */
} pr_steady_opts;
typedef struct pr_steady {
    pr_real residual;      /* [-] the largest scaled residual of the steady problem at the end:
                              node forces in units of B/L^2, torques in B/L, constraints in L,
                              kappa0 - kappa0*(q) in 1/L (B = min(E I1, E I2)) */
    pr_real residual_force, residual_torque, residual_constraint, residual_kappa0; /* [-] its parts */
    pr_real rounding;      /* [-] the rounding floor of the residual (eps times its largest term) */
    int iterations;        /* Newton iterations (band factorisations) */
} pr_steady;
/* opts and res may be NULL. Returns PR_OK, PR_ERR_ARG, PR_ERR_BC (free-free),
 * PR_ERR_SCENE (saturating kinetics), PR_ERR_NEWTON, PR_ERR_BUDGET,
 * PR_ERR_NONFINITE, PR_ERR_SINGULAR; res holds the last iterate's figures. */
PHOTOROD_DEF int pr_photostationary(pr_sim *sim, const pr_steady_opts *opts, pr_steady *res);
/* The same residual at the current state, nothing changed (the velocities are
 * not part of it: a moving fiber may have a small one). */
PHOTOROD_DEF int pr_steady_residual(pr_sim *sim, pr_steady *res);

/* PSEUDO-ARCLENGTH CONTINUATION of the photo-stationary branch in the
 * intensity (PHYSICS.md 16.5): from the current steady state, one step of
 * length ds along the branch in the space (z, p = Lambda / lambda_ref), z the
 * scaled Newton unknowns: a predictor along the unit tangent, then Newton on
 * R(z, Lambda) = 0 bordered by t . ((z, p) - (z0, p0)) = ds (two band solves
 * per iteration with one LU), so that it passes folds, where the intensity
 * turns back. mem: caller memory of PHOTOROD_CONTINUE_SIZE(n) reals; its
 * first 9 n + 4 are the unit tangent (dz, dp): all zero on the first call
 * (then computed, oriented toward increasing intensity), carried from call
 * to call (each new tangent keeps the old one's orientation, so the walk
 * goes on through a fold); the rest is scratch. On success the sim is at the
 * new steady state (at rest, as pr_photostationary leaves it) and its
 * scene's intensity is the new Lambda (pr_sim_scene); on error both are left
 * as they were (the tangent is the one at the start). lambda_ref [W/m^2]: the
 * intensity's scale in the arclength (0 = 100). Returns the codes of
 * pr_photostationary, PR_ERR_ARG, PR_ERR_SCENE (light off), and PR_ERR_NEWTON
 * also when the branch would go below Lambda = 0. */
#define PHOTOROD_CONTINUE_SIZE(n) (3 * (9 * (n) + 4))
PHOTOROD_DEF int pr_photostationary_continue(pr_sim *sim, pr_real ds, pr_real lambda_ref, pr_real *mem, pr_steady *res);
/* The same in any scene key the steady state depends on without moving the
 * clamps (PHYSICS.md 16.5): "intensity" (the call above, p_ref its
 * lambda_ref), "psi1", "psi2", "E", "nu", "alpha", "lambda", and with the
 * reduced light model the section's "D" (circle), "thickness" (rect,
 * square), "width" (rect) and "depth". p = value / p_ref (SI; an angle in
 * radians; the same p_ref on every call of one walk); p_ref 0: 1 rad for an
 * angle, else the key's default (pr_scene_default). dR/dp by a central
 * difference. mem as above (a new zero tangent for a new key). On
 * success the scene's key holds the new value (pr_sim_scene), the sim's
 * derived quantities (stiffnesses, Gamma) follow it; on error all is left as
 * it was. Returns the codes above, and PR_ERR_KEY for an unknown key or one
 * not supported (Lb, phi, L move the clamps; tau, mu, ... do not enter the
 * steady state; a geometry key the section or light model does not use),
 * PR_ERR_NEWTON also when the key would leave its range. */
PHOTOROD_DEF int pr_photostationary_continue_key(pr_sim *sim, const char *key, pr_real ds, pr_real p_ref, pr_real *mem,
                                                 pr_steady *res);

/* LINEAR STABILITY of the current state taken as steady (at rest, its kappa0;
 * call pr_photostationary first): the eigenvalues lambda [1/s] of the
 * linearised first-order system  A y = lambda B y  (PHYSICS.md 16.2) whose
 * state y holds, in this order (pr_linear_state_size(sim) = 17 n + 8 reals):
 *     z   the 9 n + 3 Newton unknowns in their scaled units and band order
 *         (dx / L, body rotations dtheta [rad], dlambda / (B/L^2))
 *     u   3 (n+1) node velocities / L [1/s] (lab frame)
 *     w   3 n body angular velocities [1/s]
 *     k   2 (n+1): kappa0's bending components (1, 2) at each joint slot, times L
 * The multipliers and held nodes are algebraic (B = 0 there); the pencil's
 * infinite eigenvalues never show. Without inertia the velocities are slaved
 * (drag), with light off kappa0 is fixed.
 * Shift-invert Arnoldi: the eigenvalues nearest the real shift sigma, from
 * the Krylov space of (A - sigma B)^-1 B, each solve one band LU of the
 * 9 n + 3 system (the velocities and kappa0 eliminated, PHYSICS.md 16.3), and
 * the Ritz values by a dense Hessenberg QR of the small projected matrix. They
 * are returned in decreasing order of the real part; with sigma to the right
 * of the spectrum (the default 1/tau is, for a state that is not unstable
 * faster than that) they are the rightmost. */
typedef struct pr_linear_opts {
    int count;             /* eigenvalues wanted, 0 = 4 (1 .. 64); a cluster (kappa0's nearly
                              degenerate relaxation at -1/tau) converges slowly: ask for more
                              only with a larger krylov */
    int krylov;            /* Arnoldi vectors, 0 = max(3 count + 10, 40), capped by the state size */
    int restarts;          /* explicit restarts, 0 = 30 */
    pr_real shift;         /* [1/s] sigma; 0 = 1 / tau */
    pr_real tol;           /* [-] relative residual of a Ritz pair of the inverted operator;
                              0 = 1e-12 (double), 2e-5 (float) */
} pr_linear_opts;
typedef struct pr_linear {
    int count;             /* eigenvalues returned */
    int converged;         /* of them converged to tol */
    int unstable;          /* of them with a positive real part */
    int restarts;          /* restarts used */
    int solves;            /* band solves (operator applications) */
    int state_size;        /* pr_linear_state_size */
    pr_real residual;      /* [1/s] with modes: the largest |A y - lambda B y| / |B y| of the
                              returned pairs (Euclidean norms of the state's rows), else 0 */
    pr_real shift;         /* [1/s] the shift used */
} pr_linear;
/* Entries of the state y. */
PHOTOROD_DEF int pr_linear_state_size(const pr_sim *sim);
/* Bytes of caller memory pr_linear_stability needs for these options (0 for
 * bad arguments). Nothing else is needed: the band LU uses the sim's own
 * Newton work arrays (the state is not touched). */
PHOTOROD_DEF size_t pr_linear_stability_work_size(const pr_sim *sim, const pr_linear_opts *opts);
/* re, im (count entries each, may be NULL): the eigenvalues [1/s]; err (may
 * be NULL): an error estimate of each [1/s] (the Ritz residual over |theta|^2);
 * modes (may be NULL): 2 count state vectors, mode k's real part at
 * modes + 2 k S, its imaginary part at modes + (2 k + 1) S (S the state size),
 * unit Euclidean norm. Returns PR_OK, PR_ERR_ARG, PR_ERR_MEMORY (work too
 * small), PR_ERR_BC (free-free), PR_ERR_SCENE (saturating kinetics, or a
 * free swimmer: its body is not in the linearised state),
 * PR_ERR_SINGULAR (A - sigma B singular: try another shift), PR_ERR_EIGEN
 * (not converged; the figures are the last Ritz values). The simulation's
 * state is left exactly as it was. */
PHOTOROD_DEF int pr_linear_stability(pr_sim *sim, const pr_linear_opts *opts, void *work, size_t work_bytes,
                                     pr_linear *res, pr_real *re, pr_real *im, pr_real *err, pr_real *modes);

/* THE FREE TURN UNDER WEAK LIGHT (PHYSICS.md 16.4). A round fiber (B1 = B2)
 * between clamps on one axis has, in the dark, a circle of equilibria: the
 * shape turned by b about the axis with each frame turned back about its own
 * tangent. Weak light drives it along the circle; to leading order in the
 * intensity the drift is  db/dt = G(b) / m_b  with G the light's generalised
 * force along the turn (the torques of kappa0*(q) - kappa0 projected on the
 * turn, its left and right null vector) and m_b the drag of the turn (RFT,
 * no inertia). A steady state can branch off the circle at Lambda -> 0 only
 * where G(b) = 0; where G never vanishes the fiber turns at every intensity,
 * with period T = int_0^2pi db m_b / G(b), proportional to 1 / Lambda.
 * pr_turn_drift evaluates it for the current state turned by b [rad] (the
 * state should be a dark equilibrium, e.g. pre-stressed; the light is the
 * scene's, so the rate is for its intensity): *rate [rad/s], positive for a
 * right-handed turn about the axis from the s = 0 clamp to the s = L clamp;
 * G [N m] and m_b [N m s] may be NULL. Nothing in the state changes.
 * Returns PR_OK, PR_ERR_ARG, PR_ERR_BC (no clamps on one axis, or no turn:
 * a straight fiber), PR_ERR_SCENE (B1 != B2, no drag (mu = 0), the
 * saturating kinetics, or a free swimmer). */
PHOTOROD_DEF int pr_turn_drift(pr_sim *sim, pr_real b, pr_real *rate, pr_real *G, pr_real *m_b);

/* PERIODIC ORBITS BY SHOOTING (PHYSICS.md 16.6). The one-period map P_T of
 * the scene's implicit stepper (steps of scene.dt, the last one shortened
 * to land on T), acting on the state y (pr_orbit_state_size(sim) reals,
 * scaled to O(1), in this order):
 *     x / L      3 (n+1) node positions (held nodes: 0, not part of the map)
 *     v T0 / L   3 (n+1) node velocities, T0 = opts.period (the guess)
 *     theta      3 n rotation vectors [rad] of the frames about reference
 *                frames (those of the starting state): q = q_ref exp(theta)
 *     w T0       3 n body angular velocities
 *     kappa0 L   2 (n+1) bending components of kappa0 at the joint slots
 *     n_c        (n+1) npts cis fractions (full model)
 * Each period starts like a fresh pr_step: without the two-step history
 * (BDF2's first step is backward Euler, the light not extrapolated), so
 * the map is a function of y alone (16.6). Newton-Krylov on
 *     P_T(y) - y = 0,   y_sec - y_sec(start) = 0
 * for (y, T): the phase condition is a Poincare section, the coordinate
 * opts.coord of node opts.node at its value in the starting state (start
 * the call at a crossing, e.g. of the midpoint's y through its mean). GMRES
 * on the Jacobian [[M - I, dP/dT], [e_sec, 0]], M = dP/dy the monodromy,
 * each action one finite-difference integration over one period. Then, if
 * opts.multipliers > 0, the Floquet multipliers: the eigenvalues of M by
 * Arnoldi (opts.krylov finite-difference actions) and a dense Hessenberg
 * QR; the one whose Ritz vector lies along the flow dP/dT is the trivial
 * multiplier 1 (reported apart), the others are returned by decreasing
 * modulus. On success the sim is left at the orbit's section point (time
 * unchanged, no history); on error the state is left as it was. Needs an
 * autonomous scene: no light schedule, pulses or duration, the light's ramp
 * over, clamps at rest; the stepper euler, or bdf2 with rho_inf = 0 (a
 * trapezoid part needs the last step's forces: history). */
typedef struct pr_orbit_opts {
    pr_real period;        /* [s] the guess of T (required, at least 2 dt) */
    int node;              /* section node, -1 (or 0) = the midpoint n/2 */
    int coord;             /* section coordinate: 0 = y, 1 = z, 2 = x */
    int max_iter;          /* Newton iterations, 0 = 20 */
    int krylov;            /* GMRES and Arnoldi vectors, 0 = 30 (capped by the state size) */
    int multipliers;       /* non-trivial Floquet multipliers wanted, 0 = none (at most krylov - 1) */
    pr_real tol;           /* [-] Newton stops when |dT| / T and the largest |dy| are below this;
                              0 = 1e-10 (double), 1e-3 (float: the steps' rounding) */
    pr_real fd;            /* [-] the finite-difference step on y's scale, 0 = 10 sqrt(eps) */
    pr_real step_tol;      /* [-] the steps' Newton tolerance during the shooting (the map is
                              defined only to it), 0 = the scene's, at most 1e-12 (double) */
} pr_orbit_opts;
typedef struct pr_orbit {
    pr_real period;        /* [s] T */
    pr_real frequency;     /* [Hz] 1 / T */
    pr_real residual;      /* [-] largest |P_T(y) - y| of the scaled state at the end */
    pr_real correction;    /* [-] the last Newton correction |dT| / T */
    int iterations;        /* Newton iterations */
    int gmres;             /* GMRES iterations in all */
    int flows;             /* integrations over one period */
    long steps;            /* time steps in all */
    int state_size;        /* pr_orbit_state_size */
    int count;             /* non-trivial multipliers returned */
    pr_real trivial_re, trivial_im; /* the multiplier along the flow (1 in theory) */
    pr_real trivial_align; /* |cos| of the angle between its Ritz vector and the flow dP/dT */
    pr_real largest;       /* the largest |mu| of the non-trivial ones returned */
    pr_real ritz_residual; /* [-] the largest Arnoldi residual |M v - mu v| of the returned pairs */
} pr_orbit;
/* Entries of y. */
PHOTOROD_DEF int pr_orbit_state_size(const pr_sim *sim);
/* Bytes of caller memory pr_periodic_orbit needs (0 for bad arguments). */
PHOTOROD_DEF size_t pr_orbit_work_size(const pr_sim *sim, const pr_orbit_opts *opts);
/* re, im (opts.multipliers entries each, may be NULL): the non-trivial
 * multipliers; modes (may be NULL): 2 multipliers state vectors, mode k's
 * real part at modes + 2 k S, imaginary part at modes + (2 k + 1) S. Returns
 * PR_OK, PR_ERR_ARG, PR_ERR_MEMORY (work too small), PR_ERR_SCENE (a free
 * swimmer, a non-autonomous scene, or a stepper with history), PR_ERR_BC
 * (clamps moving), PR_ERR_NEWTON (no convergence in max_iter), PR_ERR_EIGEN
 * (the projected QR failed), or the error of a failed step. */
PHOTOROD_DEF int pr_periodic_orbit(pr_sim *sim, const pr_orbit_opts *opts, void *work, size_t work_bytes,
                                   pr_orbit *res, pr_real *re, pr_real *im, pr_real *modes);

#ifdef __cplusplus
}
#endif
#endif /* PHOTOROD_H */

#ifdef PHOTOROD_IMPLEMENTATION
#ifndef PHOTOROD_IMPLEMENTATION_DONE
#define PHOTOROD_IMPLEMENTATION_DONE
#include <math.h>
#include <string.h>

/* ==== integration with your codebase ======================================
 * Every hook the implementation uses, here at its top; define any of them
 * before including the file to replace it. */

/* the allocator of pr_sim_create (nothing else allocates): both or neither */
#if defined(PHOTOROD_MALLOC) != defined(PHOTOROD_FREE)
#error "photorod: define both PHOTOROD_MALLOC and PHOTOROD_FREE, or neither"
#endif
#ifndef PHOTOROD_MALLOC
#include <stdlib.h> /* only for the default allocator */
#define PHOTOROD_MALLOC(size) malloc(size)
#define PHOTOROD_FREE(ptr) free(ptr)
#endif

/* a debugging hook: called with (iteration, max scaled residual, largest
 * residual term, step tolerance) at each Newton iteration; nothing by default */
#ifndef PHOTOROD_TRACE_NEWTON
#define PHOTOROD_TRACE_NEWTON(it, rmax, rmag, tol) ((void)0)
#endif

/* The libm calls, in the working precision: a float build calls sqrtf and
 * so on (no hidden double arithmetic). Define PHOTOROD_SQRT to supply all
 * nine yourself (a fixed set: SQRT EXP LOG SIN COS ATAN2 FABS EXPM1 FLOOR). Is
 * pr_real float? Paste the type name onto a stem: only
 * PHOTOROD__IS_FLOAT_float is defined, so the #if is 1 for float. */
#define PHOTOROD__IS_FLOAT_float 1
/* Kept out of line where inlining would stack the frames of the terms of
 * the residual on each other (the step path's stack on a small target,
 * issue 16); a call per term and Newton iteration costs nothing measurable. */
#if defined(__GNUC__) || defined(__clang__)
#define PHOTOROD__NOINLINE __attribute__((noinline))
#else
#define PHOTOROD__NOINLINE
#endif
/* The small leaf functions of the step path (vec3, quaternion and 3x3
 * algebra, the band and Jacobian accessors) are marked inline: gcc -O2
 * inlines an unmarked function only below 15 instructions (--param
 * max-inline-insns-auto; 30 at -O3), so at the Makefile's -O2 they were
 * calls, and the step ran 1.6x slower than at -O3 (issue 17). The public
 * ones among them get the mark in C only (a C++ inline function need not
 * be emitted for other files to link to), and only those that call no hook
 * (a user's static PHOTOROD_SQRT may not be called from an inline function
 * with external linkage). Inlining changes no result: C99 forbids
 * contracting a * b + c across statements and gcc and clang do not contract
 * at -std=c99, so every operation rounds as before. */
#if defined(__cplusplus) || (defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L)
#define PHOTOROD__INLINE inline
#else
#define PHOTOROD__INLINE /* C89 has no inline */
#endif
#if !defined(__cplusplus) && defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L
#define PHOTOROD__RESTRICT restrict
#elif defined(__GNUC__) || defined(__clang__)
#define PHOTOROD__RESTRICT __restrict__
#else
#define PHOTOROD__RESTRICT
#endif
#if !defined(__cplusplus) && defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L && !defined(__GNUC_GNU_INLINE__)
#define PHOTOROD__INLINE_PUBLIC inline /* with the extern declaration: the external definition */
#else
#define PHOTOROD__INLINE_PUBLIC /* C++, or gcc's gnu89 inline (which would emit no symbol) */
#endif
#define PHOTOROD__CAT2(a, b) a##b
#define PHOTOROD__CAT(a, b) PHOTOROD__CAT2(a, b)
#if PHOTOROD__CAT(PHOTOROD__IS_FLOAT_, PHOTOROD_REAL)
#define PHOTOROD_EPS PHOTOROD_R(1.1920929e-7)
#define PHOTOROD__REAL_MIN PHOTOROD_R(1.17549435e-38) /* the smallest normal float */
#define PHOTOROD__REAL_MAX_D 3.4028234663852886e38 /* the largest float, as a double constant */
#ifndef PHOTOROD_SQRT
#define PHOTOROD_SQRT(x) sqrtf(x)
#define PHOTOROD_EXP(x) expf(x)
#define PHOTOROD_LOG(x) logf(x)
#define PHOTOROD_SIN(x) sinf(x)
#define PHOTOROD_COS(x) cosf(x)
#define PHOTOROD_ATAN2(y, x) atan2f(y, x)
#define PHOTOROD_FABS(x) fabsf(x)
#define PHOTOROD_EXPM1(x) expm1f(x)
#define PHOTOROD_FLOOR(x) floorf(x)
#endif
#else
#define PHOTOROD_EPS PHOTOROD_R(2.220446049250313e-16)
#define PHOTOROD__REAL_MIN PHOTOROD_R(2.2250738585072014e-308) /* the smallest normal double */
#define PHOTOROD__REAL_MAX_D 1.7976931348623157e308 /* the largest double */
#ifndef PHOTOROD_SQRT
#define PHOTOROD_SQRT(x) sqrt(x)
#define PHOTOROD_EXP(x) exp(x)
#define PHOTOROD_LOG(x) log(x)
#define PHOTOROD_SIN(x) sin(x)
#define PHOTOROD_COS(x) cos(x)
#define PHOTOROD_ATAN2(y, x) atan2(y, x)
#define PHOTOROD_FABS(x) fabs(x)
#define PHOTOROD_EXPM1(x) expm1(x)
#define PHOTOROD_FLOOR(x) floor(x)
#endif
#endif
#define PHOTOROD_PI PHOTOROD_R(3.14159265358979323846)
#define PHOTOROD__REAL_MAX PHOTOROD_R(PHOTOROD__REAL_MAX_D)

/* ---- precision-dependent tolerances ---------------------------------------
 * Every tolerance that depends on the precision, in one place: the value in
 * double (eps 2.2e-16) and in float (eps 1.2e-7), each with its reason.
 *   name                   double  float  reason
 *   PHOTOROD__TOL_NEWTON   1e-9    1e-6   default of scene.newton_tol: Newton stops when the
 *                                         largest scaled update (lengths / L, radians, forces
 *                                         / (B/L^2)) is below it; far below any discretisation
 *                                         error, and in float about 10 eps, the smallest
 *                                         update of O(1) unknowns that rounding resolves
 *   PHOTOROD__TOL_NEWTON_FREE 1e-13 1e-6  the same for a free swimmer (PHYSICS.md section 12),
 *                                         whose point is that fiber plus body are force- and
 *                                         torque-free: at 1e-9 the sums are 1e-8 of a node's
 *                                         drag (the pre-stress's internal forces are 1e4 times
 *                                         larger), at 1e-13 at rounding (4e-11); Newton then
 *                                         stops on its noise test, at 1% more iterations
 *   PHOTOROD__CREG         1e-10   1e-5   Jacobian-only compliance of the constraints on a
 *                                         retry (pr__term_constraints): it must exceed the
 *                                         rounding of an O(1) pivot (~1e6 eps in double,
 *                                         ~100 eps in float) without steering a converging step
 *   PHOTOROD__SREG         1e-8    1e-4   Jacobian-only rotational stiffness of static solves
 *                                         (pr__static_regularisation): the same, for the round
 *                                         rod's null mode, whose pivot rounds 100x worse
 *   PHOTOROD__TOL_EIGEN    1e-12   2e-5   relative change of the Rayleigh quotient at which
 *                                         the inverse iteration stops (~1e4 eps, ~170 eps)
 * Tolerances tied to eps itself (Newton's noise floor 8 eps, the band
 * factorisation's (kl + ku + 1) eps) are written where they are used. */
#define PHOTOROD__BY_PRECISION(d, f) (PHOTOROD_EPS < PHOTOROD_R(1e-10) ? PHOTOROD_R(d) : PHOTOROD_R(f))
#define PHOTOROD__TOL_NEWTON PHOTOROD__BY_PRECISION(1e-9, 1e-6)
#define PHOTOROD__TOL_NEWTON_FREE PHOTOROD__BY_PRECISION(1e-13, 1e-6)
#define PHOTOROD__CREG PHOTOROD__BY_PRECISION(1e-10, 1e-5)
#define PHOTOROD__SREG PHOTOROD__BY_PRECISION(1e-8, 1e-4)
#define PHOTOROD__TOL_EIGEN PHOTOROD__BY_PRECISION(1e-12, 2e-5)


/* ==== vec3 and quaternions ================================================ */
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_v3(pr_real x, pr_real y, pr_real z) { pr_vec3 r; r.x = x; r.y = y; r.z = z; return r; }
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_v3_add(pr_vec3 a, pr_vec3 b) { return pr_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_v3_sub(pr_vec3 a, pr_vec3 b) { return pr_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_v3_scale(pr_vec3 a, pr_real s) { return pr_v3(a.x * s, a.y * s, a.z * s); }
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_real pr_v3_dot(pr_vec3 a, pr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_v3_cross(pr_vec3 a, pr_vec3 b)
{
    return pr_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
PHOTOROD_DEF pr_real pr_v3_norm(pr_vec3 a) { return PHOTOROD_SQRT(pr_v3_dot(a, a)); }

PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_quat pr_q_mul(pr_quat a, pr_quat b)
{
    pr_quat r;
    r.w = a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z;
    r.x = a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y;
    r.y = a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x;
    r.z = a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w;
    return r;
}
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_quat pr_q_conj(pr_quat q) { q.x = -q.x; q.y = -q.y; q.z = -q.z; return q; }
/* The functions below call libm through the hooks: each is a static inline
 * pr__ body that the step path calls, and a public wrapper. */
static PHOTOROD__INLINE pr_real pr__q_norm(pr_quat q)
{
    return PHOTOROD_SQRT(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
}
static PHOTOROD__INLINE pr_quat pr__q_normalize(pr_quat q)
{
    pr_real n = pr__q_norm(q), s = n > PHOTOROD_R(0) ? PHOTOROD_R(1) / n : PHOTOROD_R(0);
    q.w *= s; q.x *= s; q.y *= s; q.z *= s;
    return q;
}
PHOTOROD_DEF pr_real pr_q_norm(pr_quat q) { return pr__q_norm(q); }
PHOTOROD_DEF pr_quat pr_q_normalize(pr_quat q) { return pr__q_normalize(q); }
/* v' = v + 2 w (u x v) + 2 u x (u x v), u the vector part: two cross products,
 * no matrix. */
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_q_rotate(pr_quat q, pr_vec3 v)
{
    pr_vec3 u = pr_v3(q.x, q.y, q.z);
    pr_vec3 t = pr_v3_scale(pr_v3_cross(u, v), PHOTOROD_R(2));
    return pr_v3_add(pr_v3_add(v, pr_v3_scale(t, q.w)), pr_v3_cross(u, t));
}
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_q_rotate_T(pr_quat q, pr_vec3 v) { return pr_q_rotate(pr_q_conj(q), v); }

/* sin(a)/a, accurate at small a (Taylor series below a^2 < 1e-4: the next
 * term a^6/5040 is then below 2e-16) */
static PHOTOROD__INLINE pr_real pr__sinc(pr_real a)
{
    pr_real a2 = a * a;
    if (a2 < PHOTOROD_R(1e-4))
        return PHOTOROD_R(1) - a2 / PHOTOROD_R(6) * (PHOTOROD_R(1) - a2 / PHOTOROD_R(20));
    return PHOTOROD_SIN(a) / a;
}
static PHOTOROD__INLINE pr_quat pr__q_exp(pr_vec3 v)
{
    pr_real a = pr_v3_norm(v), s = pr__sinc(a);
    pr_quat q;
    q.w = PHOTOROD_COS(a); q.x = s * v.x; q.y = s * v.y; q.z = s * v.z;
    return q;
}
/* log: the angle is atan2(|u|, w), well conditioned at 0 and at pi alike;
 * at tiny |u| the ratio angle/|u| tends to 1/w. */
static PHOTOROD__INLINE pr_vec3 pr__q_log(pr_quat q)
{
    pr_vec3 u = pr_v3(q.x, q.y, q.z);
    pr_real s = pr_v3_norm(u), k;
    if (s < PHOTOROD_R(1e3) * PHOTOROD_EPS * PHOTOROD_FABS(q.w))
        k = (PHOTOROD_R(1) - s * s / (PHOTOROD_R(3) * q.w * q.w)) / q.w;
    else
        k = PHOTOROD_ATAN2(s, q.w) / s;
    return pr_v3_scale(u, k);
}
static PHOTOROD__INLINE pr_vec3 pr__q_rotvec(pr_quat q)
{
    if (q.w < PHOTOROD_R(0)) { q.w = -q.w; q.x = -q.x; q.y = -q.y; q.z = -q.z; }
    return pr_v3_scale(pr__q_log(q), PHOTOROD_R(2));
}
static PHOTOROD__INLINE pr_quat pr__q_update(pr_quat q, pr_vec3 theta)
{
    return pr__q_normalize(pr_q_mul(q, pr__q_exp(pr_v3_scale(theta, PHOTOROD_R(0.5)))));
}
PHOTOROD_DEF pr_quat pr_q_exp(pr_vec3 v) { return pr__q_exp(v); }
PHOTOROD_DEF pr_vec3 pr_q_log(pr_quat q) { return pr__q_log(q); }
PHOTOROD_DEF pr_vec3 pr_q_rotvec(pr_quat q) { return pr__q_rotvec(q); }
PHOTOROD_DEF pr_quat pr_q_update(pr_quat q, pr_vec3 theta) { return pr__q_update(q, theta); }
PHOTOROD_DEF pr_quat pr_q_axis_angle(pr_vec3 axis, pr_real angle)
{
    pr_real n = pr_v3_norm(axis);
    if (!(n > PHOTOROD_R(0))) { pr_quat one = {1, 0, 0, 0}; return one; }
    return pr_q_exp(pr_v3_scale(axis, PHOTOROD_R(0.5) * angle / n));
}
PHOTOROD_DEF PHOTOROD__INLINE_PUBLIC pr_vec3 pr_q_curvature(pr_quat qa, pr_quat qb, pr_real ds)
{
    pr_quat p = pr_q_mul(pr_q_conj(qa), qb);
    pr_real s = (p.w < PHOTOROD_R(0) ? PHOTOROD_R(-2) : PHOTOROD_R(2)) / ds;
    return pr_v3(s * p.x, s * p.y, s * p.z);
}

/* ==== banded linear solver =================================================
 * Gaussian elimination with partial pivoting on band storage, the unblocked
 * algorithm of LAPACK's dgbtf2 followed by dgbtrs.  With kv = kl + ku,
 * A(i,j) sits at ab[kv + i - j + j*ldab]: column j of the matrix is a
 * contiguous slice of column j of ab, and the diagonal is band row kv.
 *
 * Why ldab = 2 kl + ku + 1 and not kl + ku + 1: when step j exchanges row j
 * with row j + p (p <= kl), row j inherits the entries of row j + p, which
 * reach column j + p + ku.  So U can have up to kl + ku super-diagonals and
 * the extra kl rows on top hold them.
 *
 * Cost: about 2 n kl (kl + ku) flops for the factorization and
 * 2 n (2 kl + ku) per right-hand side for the solve, i.e. linear in n.
 */
#include <limits.h> /* INT_MAX, for pr_band_ldab */

static PHOTOROD__INLINE int pr__band_imin(int a, int b) { return a < b ? a : b; }
static PHOTOROD__INLINE int pr__band_imax(int a, int b) { return a > b ? a : b; }

/* x is finite iff x - x is exactly 0: inf - inf and NaN - NaN are NaN.
 * (Avoids isfinite(), whose float/double selection is a macro dance, and
 * needs no <float.h> limits.  Not valid under -ffast-math.) */
static PHOTOROD__INLINE int pr__band_finite(pr_real x) { return x - x == PHOTOROD_R(0.0); }

/* Start of column j of the band storage.  size_t arithmetic so that
 * j * ldab cannot overflow an int for big problems. */
static PHOTOROD__INLINE pr_real *pr__band_col(pr_real *ab, int ldab, int j)
{
    return ab + (size_t)j * (size_t)ldab;
}

static PHOTOROD__INLINE const pr_real *pr__band_ccol(const pr_real *ab, int ldab, int j)
{
    return ab + (size_t)j * (size_t)ldab;
}

/* The shape checks shared by every entry point.  2 kl + ku + 1 is formed in
 * long long so that absurd kl, ku cannot overflow; once it is known to be
 * <= ldab (an int), kl + ku and every band offset below fit in an int. */
static int pr__band_shape_ok(int n, int kl, int ku, int ldab)
{
    return n >= 1 && kl >= 0 && ku >= 0 &&
           (long long)ldab >= 2LL * kl + ku + 1;
}

PHOTOROD_DEF int pr_band_ldab(int kl, int ku)
{
    long long need;
    if (kl < 0 || ku < 0) return PR_ERR_ARG;
    need = 2LL * kl + ku + 1;
    return need > INT_MAX ? PR_ERR_ARG : (int)need;
}

PHOTOROD_DEF int pr_band_add(pr_real *ab, int ldab, int n, int kl, int ku,
                             int i, int j, pr_real v)
{
    if (ab == NULL || !pr__band_shape_ok(n, kl, ku, ldab)) return PR_ERR_ARG;
    if (i < 0 || j < 0 || i >= n || j >= n) return PR_ERR_ARG;
    if (i - j > kl || j - i > ku) return PR_ERR_ARG;
    pr__band_col(ab, ldab, j)[kl + ku + i - j] += v;
    return PR_OK;
}

/* ---- factorization helpers ---- */

/* max |A(i,j)| over the entries that exist (not over the workspace or the
 * unused corners, which may hold garbage).  Returns -1 if an entry is inf or
 * NaN: such a matrix has no meaningful solution. */
static pr_real pr__band_maxabs(int n, int kl, int ku, const pr_real *ab,
                               int ldab)
{
    int kv = kl + ku, i, j;
    pr_real m = PHOTOROD_R(0.0);
    for (j = 0; j < n; j++) {
        const pr_real *col = pr__band_ccol(ab, ldab, j);
        int i1 = j + pr__band_imin(kl, n - 1 - j);
        for (i = pr__band_imax(0, j - ku); i <= i1; i++) {
            pr_real a = PHOTOROD_FABS(col[kv + i - j]);
            if (!pr__band_finite(a)) return PHOTOROD_R(-1.0);
            if (a > m) m = a;
        }
    }
    return m;
}

/* The fill-in rows 0..kl-1 start as zeros: they are U's super-diagonals
 * ku+1..ku+kl, which are zero in A and only become nonzero through swaps. */
static void pr__band_clear_fill(int n, int kl, pr_real *ab, int ldab)
{
    int i, j;
    for (j = 0; j < n; j++) {
        pr_real *col = pr__band_col(ab, ldab, j);
        for (i = 0; i < kl; i++) col[i] = PHOTOROD_R(0.0);
    }
}

/* Offset p in 0..km of the largest |x[p]| (first one on ties, as LAPACK's
 * idamax).  Choosing the largest candidate keeps every multiplier <= 1 in
 * magnitude, which is what makes elimination stable without symmetry or
 * definiteness: a zero on the diagonal is simply never chosen.
 * Threshold pivoting (thresh < 1; Duff, Erisman and Reid, "Direct methods
 * for sparse matrices", 7.8): the diagonal is kept when it is at least thresh
 * times the largest candidate. Multipliers are then at most 1/thresh, and a
 * row swap, which widens U (the rows of U reach ku + p), happens only where
 * the diagonal is small. thresh = 1 is partial pivoting, bit for bit. */
static int pr__band_pivot(const pr_real *x, int km, pr_real thresh)
{
    int p = 0, r;
    pr_real best = PHOTOROD_FABS(x[0]);
    for (r = 1; r <= km; r++) {
        pr_real a = PHOTOROD_FABS(x[r]);
        if (a > best) {
            best = a;
            p = r;
        }
    }
    if (thresh < PHOTOROD_R(1) && PHOTOROD_FABS(x[0]) >= thresh * best) return 0;
    return p;
}

/* Exchange rows j and j + p in columns j..ju.  Columns left of j hold only
 * multipliers, which LAPACK (and pr_band_solve) keep in the order they were
 * made, so they are not swapped. */
static void pr__band_swap_rows(pr_real *ab, int ldab, int kv, int j, int p,
                               int ju)
{
    int c;
    for (c = j; c <= ju; c++) {
        pr_real *col = pr__band_col(ab, ldab, c);
        pr_real t = col[kv + j - c];
        col[kv + j - c] = col[kv + j + p - c];
        col[kv + j + p - c] = t;
    }
}

/* y[r] -= u x[r], r = 0..m-1, for two slices of different columns (which
 * never overlap: hence restrict). Four independent statements a pass let
 * gcc -O2 pack them into SIMD instructions (its -O2 vectorizer refuses a
 * loop of unknown length that needs an alias check or a remainder; -O3
 * accepts it); each element is still one rounded multiply and subtract,
 * so the result is the same bits. */
static PHOTOROD__INLINE void pr__band_axpy(pr_real *PHOTOROD__RESTRICT y, const pr_real *PHOTOROD__RESTRICT x,
                                           pr_real u, int m)
{
    int r = 0;
    for (; r + 4 <= m; r += 4) {
        y[r] -= x[r] * u;
        y[r + 1] -= x[r + 1] * u;
        y[r + 2] -= x[r + 2] * u;
        y[r + 3] -= x[r + 3] * u;
    }
    for (; r < m; r++) y[r] -= x[r] * u;
}

/* One elimination step below pivot (j,j): the multipliers
 * l_r = A(j+r,j) / A(j,j), r = 1..km, overwrite the entries they annihilate,
 * then rows j+1..j+km of columns j+1..ju lose l_r times row j.  Column by
 * column, so the inner loop runs over contiguous memory.
 * It returns the index of the last nonzero multiplier: the KKT bands are
 * sparse inside, and a column's last multipliers are often exact zeros (no
 * coupling that far down). With utop (the Newton solver's factorisation,
 * which records the extents) the update stops there, and utop[c] becomes j
 * where U(j,c) is column c's first nonzero above its diagonal (row j is
 * final once swapped, and the steps run down the rows). Leaving out
 * y -= 0 u leaves every finite y as it was, up to the sign of an exact zero
 * (-0 - (-0) is +0). Without utop (the public factorisation) the update
 * covers the whole column, as LAPACK's: an overflow inside the elimination
 * then still ends as a NaN pivot (0 inf), PR_ERR_SINGULAR. In the Newton
 * solver it ends as a non-finite update, which Newton refuses. */
static int pr__band_eliminate(pr_real *ab, int ldab, int kv, int j, int km,
                              int ju, int *utop)
{
    pr_real *cj = pr__band_col(ab, ldab, j);
    pr_real piv = cj[kv];
    int c, r, last = 0, rows;
    for (r = 1; r <= km; r++) {
        cj[kv + r] /= piv;
        if (cj[kv + r] != PHOTOROD_R(0.0)) last = r;
    }
    rows = utop ? last : km;
    for (c = j + 1; c <= ju; c++) {
        pr_real *cc = pr__band_col(ab, ldab, c);
        pr_real u = cc[kv + j - c]; /* U(j,c) */
        if (u == PHOTOROD_R(0.0)) continue; /* common in sparse KKT bands */
        if (utop && utop[c] > j) utop[c] = j; /* the first j that reaches column c */
        pr__band_axpy(cc + kv + j + 1 - c, cj + kv + 1, u, rows);
    }
    return last;
}

PHOTOROD_DEF int pr_band_factor(int n, int kl, int ku, pr_real *ab, int ldab,
                                int *ipiv)
{
    if (kl < 0 || ku < 0 || kl > 1000000 || ku > 1000000)
        return pr_band_factor_tol(n, kl, ku, ab, ldab, ipiv, PHOTOROD_R(0));
    return pr_band_factor_tol(n, kl, ku, ab, ldab, ipiv, PHOTOROD_R(kl + ku + 1) * PHOTOROD_EPS);
}

/* The elimination itself, for a shape already checked: a pivot not above
 * tiny, or not finite, is PR_ERR_SINGULAR. The Newton solver calls it
 * directly with tiny = 0 (pr__newton): the public entry's scan of the whole
 * band for inf and NaN cost 8% of a step (Fig. 2, n = 24, tau/10), and a
 * NaN there shows up as a NaN pivot or a NaN update, which Newton refuses.
 * With ext (2n ints, or NULL) it also records the factors' extents for
 * pr__band_solve_one, and stops each update at them (pr__band_eliminate):
 * ext[j] multipliers in column j up to its last nonzero, and ext[n + j] the
 * first row of U's column j that is not an exact zero (j itself if none). */
static int pr__band_factor_checked(int n, int kl, int ku, pr_real *ab, int ldab, int *ipiv, pr_real tiny,
                                   pr_real thresh, int *ext)
{
    int kv = kl + ku, j, ju = 0, last;
    int *utop = ext ? ext + n : 0;
    pr__band_clear_fill(n, kl, ab, ldab);
    if (utop)
        for (j = 0; j < n; j++) utop[j] = j;
    for (j = 0; j < n; j++) {
        /* candidates: rows j..j+km of column j (the band ends km below) */
        int km = pr__band_imin(kl, n - 1 - j);
        pr_real *cj = pr__band_col(ab, ldab, j);
        int p = pr__band_pivot(cj + kv, km, thresh);
        pr_real apiv = PHOTOROD_FABS(cj[kv + p]);
        ipiv[j] = j + p;
        /* written as !(a > tiny) so that a NaN pivot also fails */
        if (!(apiv > tiny) || !pr__band_finite(apiv)) return PR_ERR_SINGULAR;
        /* ju = last column any U row so far reaches; row j now ends at
         * j + p + ku (capped at n-1; the sum is formed so it cannot
         * overflow) */
        ju = pr__band_imax(ju, j + pr__band_imin(ku + p, n - 1 - j));
        if (p != 0) pr__band_swap_rows(ab, ldab, kv, j, p, ju);
        last = pr__band_eliminate(ab, ldab, kv, j, km, ju, utop);
        if (ext) ext[j] = last;
    }
    return PR_OK;
}

PHOTOROD_DEF int pr_band_factor_tol(int n, int kl, int ku, pr_real *ab, int ldab,
                                    int *ipiv, pr_real rel_tol)
{
    pr_real amax;
    if (ab == NULL || ipiv == NULL || !pr__band_shape_ok(n, kl, ku, ldab))
        return PR_ERR_ARG;
    amax = pr__band_maxabs(n, kl, ku, ab, ldab);
    if (amax < PHOTOROD_R(0.0)) return PR_ERR_SINGULAR; /* inf or NaN in A */
    if (!(rel_tol >= PHOTOROD_R(0.0)) || !pr__band_finite(rel_tol)) return PR_ERR_ARG;
    return pr__band_factor_checked(n, kl, ku, ab, ldab, ipiv, rel_tol * amax, PHOTOROD_R(1), 0);
}

/* ---- solve helpers ---- */

/* Reject factors that cannot have come from pr_band_factor for this shape,
 * before b is touched: an out-of-range ipiv would make the solve write out
 * of bounds, a zero diagonal would divide by zero. */
static int pr__band_check_factors(int n, int kl, int ku, const pr_real *ab,
                                  int ldab, const int *ipiv)
{
    int j;
    for (j = 0; j < n; j++) {
        pr_real d = pr__band_ccol(ab, ldab, j)[kl + ku];
        if (ipiv[j] < j || ipiv[j] > n - 1 || ipiv[j] - j > kl)
            return PR_ERR_ARG;
        if (d == PHOTOROD_R(0.0) || !pr__band_finite(d))
            return PR_ERR_SINGULAR;
    }
    return PR_OK;
}

/* x := L^{-1} P x, replaying the row exchanges and eliminations of the
 * factorization in the same order on the right-hand side (column j's
 * multipliers up to llen[j], the extents' first half, or with NULL all of
 * them; the row exchange happens either way). */
static void pr__band_forward(int n, int kl, int ku, const pr_real *ab,
                             int ldab, const int *ipiv, const int *llen, pr_real *x)
{
    int kv = kl + ku, j;
    for (j = 0; j < n - 1; j++) {
        const pr_real *cj = pr__band_ccol(ab, ldab, j);
        int km = llen ? llen[j] : pr__band_imin(kl, n - 1 - j), p = ipiv[j];
        pr_real t = x[p];
        x[p] = x[j];
        x[j] = t;
        if (t == PHOTOROD_R(0.0)) continue;
        pr__band_axpy(x + j + 1, cj + kv + 1, t, km);
    }
}

/* x := U^{-1} x, back substitution by columns: once x[j] is known its
 * multiple of column j of U (rows j-kv..j-1; from utop[j], the first that is
 * not an exact zero, with the extents) is removed from the rows above, which
 * again walks contiguous memory. */
static void pr__band_backward(int n, int kl, int ku, const pr_real *ab,
                              int ldab, const int *utop, pr_real *x)
{
    int kv = kl + ku, i, j;
    for (j = n - 1; j >= 0; j--) {
        const pr_real *cj = pr__band_ccol(ab, ldab, j);
        pr_real t = x[j] / cj[kv];
        x[j] = t;
        if (t == PHOTOROD_R(0.0)) continue;
        i = utop ? utop[j] : pr__band_imax(0, j - kv);
        pr__band_axpy(x + i, cj + kv + i - j, t, j - i);
    }
}

/* one right-hand side x := A^-1 x on factors known to be good (the Newton
 * solver's own, whose pivots its factorisation checked: the public entry's
 * scan of ipiv and the diagonal, O(n) branches a solve, is skipped there).
 * With the factors' extents ext (pr__band_factor_checked; NULL: the whole
 * band) the substitutions leave out the exact zeros at the ends of L's and
 * U's columns, the same values up to the sign of an exact zero: on the
 * Fig. 2 scene (n = 48, rtol 1e-3) they are half of U's band and a fifth of
 * L's. */
static void pr__band_solve_one(int n, int kl, int ku, const pr_real *ab, int ldab, const int *ipiv, const int *ext,
                               pr_real *x)
{
    pr__band_forward(n, kl, ku, ab, ldab, ipiv, ext, x);
    pr__band_backward(n, kl, ku, ab, ldab, ext ? ext + n : 0, x);
}

PHOTOROD_DEF int pr_band_solve(int n, int kl, int ku, const pr_real *ab,
                               int ldab, const int *ipiv, pr_real *b, int ldb,
                               int nrhs)
{
    int k, rc;
    if (ab == NULL || ipiv == NULL || b == NULL ||
        !pr__band_shape_ok(n, kl, ku, ldab) || ldb < n || nrhs < 0)
        return PR_ERR_ARG;
    rc = pr__band_check_factors(n, kl, ku, ab, ldab, ipiv);
    if (rc != PR_OK) return rc;
    /* each column of B is an independent right-hand side; solving one
     * contiguous vector at a time keeps the inner loops stride-1 */
    for (k = 0; k < nrhs; k++) pr__band_solve_one(n, kl, ku, ab, ldab, ipiv, 0, b + (size_t)k * (size_t)ldb);
    return PR_OK;
}

/* ==== cross-sections ========================================================
 * Geometry (A, I1, I2, J), the photo-curvature coefficients gamma1, gamma2,
 * the 2D quadrature rule the full cis-density model carries n_c on, and the
 * local intensity Lambda(y). Conventions: PHYSICS.md sections 3 and 4.
 *
 * Why quadrature with graded panels: light is absorbed in a skin of depth d
 * (Beer's law), d/R = 0.075 for the seed's fiber and as thin as 1e-3 in a
 * sweep. A rule spread evenly over the section would put almost no points in
 * the skin. So every 1D rule here is built from Gauss-Legendre panels whose
 * widths grow geometrically from the lit face, d, 2d, 4d, ..., until the skin
 * is 63 d deep (exp(-63) ~ 4e-28, nothing left to resolve) or the panels
 * reach the middle; one "core" panel covers what remains. Each panel sees an
 * exponential that decays by at most a factor e^(width/d) across it, and a
 * panel that is wide sits deep, where the integrand is already small, so a
 * fixed order per panel gives a uniform relative accuracy for any d.      */

/* panels graded from one face: widths d, 2d, ..., 32 d; the skin is 63 d deep */
enum { PR__SECTION_SKIN_PANELS = 6 };
/* the most points a one-face ("half") rule can have */
enum { PR__SECTION_HALF_MAX = (PR__SECTION_SKIN_PANELS + 1) * PR_SECTION_GL_MAX };
/* Gauss order pr_section_properties uses in each panel. The n-point error
 * bound for exp(-x) on a panel of width t is t^(2n+1) (n!)^4/((2n+1)(2n)!^3)
 * times the value at the panel start; for n = 16 it is 2e-15 on the widest
 * panel that still matters (16 d wide, 15 d deep): gamma to rounding. */
enum { PR__SECTION_PROPS_ORDER = 16 };
/* Defaults of pr_section_quad_opts. Measured: Gauss order 6 puts the
 * 1D error below 4e-9 for d/size >= 1e-3 (6e-10 at the seed's d/R = 0.075);
 * 64 angles leave the linear law exact (see pr_section_quad_points) and the
 * saturating law within 4e-6 at alpha Lambda = 0.3. Seed fiber: 1536 points. */
enum { PR__SECTION_N_SKIN = 6, PR__SECTION_N_CORE = 6, PR__SECTION_N_THETA = 64 };

PHOTOROD_DEF pr_section pr_section_circle(pr_real R)
{
    pr_section s;
    s.shape = PR_SECTION_CIRCLE; s.R = R; s.h = PHOTOROD_R(0); s.b = PHOTOROD_R(0);
    return s;
}
PHOTOROD_DEF pr_section pr_section_rect(pr_real h, pr_real b)
{
    pr_section s;
    s.shape = PR_SECTION_RECT; s.R = PHOTOROD_R(0); s.h = h; s.b = b;
    return s;
}

/* Finite and positive. x - x is 0 for every finite x and NaN for Inf or NaN. */
static int pr__section_positive(pr_real x)
{
    return (x - x) == PHOTOROD_R(0) && x > PHOTOROD_R(0);
}
static int pr__section_finite(pr_real x) { return (x - x) == PHOTOROD_R(0); }

/* Every function below that depends on the shape has one switch over it,
 * with an error default: a new shape is a case in each. */
static int pr__section_valid(const pr_section *sec)
{
    if (!sec) return 0;
    switch (sec->shape) {
    case PR_SECTION_CIRCLE: return pr__section_positive(sec->R);
    case PR_SECTION_RECT: return pr__section_positive(sec->h) && pr__section_positive(sec->b);
    default: return 0;
    }
}

/* Legendre polynomial P_n(z) and its derivative, by the three-term recurrence
 * j P_j = (2j - 1) z P_{j-1} - (j - 1) P_{j-2}; P_n' = n (z P_n - P_{n-1}) / (z^2 - 1)
 * (|z| < 1 at every root, so the division is safe). */
static void pr__section_legendre(int n, pr_real z, pr_real *p, pr_real *dp)
{
    pr_real p0 = PHOTOROD_R(1), p1 = z;
    int j;
    for (j = 2; j <= n; j++) {
        pr_real p2 = ((PHOTOROD_R(2) * (pr_real)j - PHOTOROD_R(1)) * z * p1
                      - ((pr_real)j - PHOTOROD_R(1)) * p0) / (pr_real)j;
        p0 = p1;
        p1 = p2;
    }
    *p = p1;
    *dp = (pr_real)n * (z * p1 - p0) / (z * z - PHOTOROD_R(1));
}

/* n-point Gauss-Legendre rule on [-1, 1], nodes ascending. Newton's method on
 * P_n from the asymptotic guess cos(pi (i + 3/4) / (n + 1/2)) converges in a
 * few steps for n <= 32; computing the positive roots and mirroring them makes
 * the rule exactly symmetric, so odd moments vanish. Weights
 * w = 2 / ((1 - z^2) P_n'(z)^2). */
static void pr__section_gauss_legendre(int n, pr_real *x, pr_real *w)
{
    int m = n / 2, i, it;
    pr_real p, dp;
    for (i = 0; i < m; i++) {
        pr_real z = PHOTOROD_COS(PHOTOROD_PI * ((pr_real)i + PHOTOROD_R(0.75))
                                 / ((pr_real)n + PHOTOROD_R(0.5)));
        for (it = 0; it < 100; it++) {
            pr_real dz;
            pr__section_legendre(n, z, &p, &dp);
            dz = p / dp;
            z -= dz;
            if (PHOTOROD_FABS(dz) <= PHOTOROD_R(2) * PHOTOROD_EPS) break;
        }
        pr__section_legendre(n, z, &p, &dp);
        x[n - 1 - i] = z;
        x[i] = -z;
        w[i] = w[n - 1 - i] = PHOTOROD_R(2) / ((PHOTOROD_R(1) - z * z) * dp * dp);
    }
    if (n % 2) { /* the middle root of an odd order is exactly 0 */
        pr__section_legendre(n, PHOTOROD_R(0), &p, &dp);
        x[m] = PHOTOROD_R(0);
        w[m] = PHOTOROD_R(2) / (dp * dp);
    }
}

/* How many skin panels fit in a 1D domain that extends `extent` from the lit
 * face: panel k spans depths [(2^k - 1) d, (2^(k+1) - 1) d]; a panel is added
 * only if it ends short of `extent`, so the core panel is never empty. */
static int pr__section_skin_panels(pr_real extent, pr_real depth)
{
    pr_real edge = PHOTOROD_R(0), width = depth;
    int k = 0;
    while (k < PR__SECTION_SKIN_PANELS && edge + width < extent) {
        edge += width;
        width *= PHOTOROD_R(2);
        k++;
    }
    return k;
}

static int pr__section_half_count(pr_real extent, pr_real depth, int n_skin, int n_core)
{
    return pr__section_skin_panels(extent, depth) * n_skin + n_core;
}

/* Gauss-Legendre on [a, b], appended at s + k, ws + k; returns the new k. */
static int pr__section_panel(pr_real a, pr_real b, int n, const pr_real *gx,
                             const pr_real *gw, pr_real *s, pr_real *ws, int k)
{
    pr_real mid = PHOTOROD_R(0.5) * (a + b), half = PHOTOROD_R(0.5) * (b - a);
    int i;
    for (i = 0; i < n; i++) {
        s[k] = mid + half * gx[i];
        ws[k] = half * gw[i];
        k++;
    }
    return k;
}

/* The "half rule": a 1D rule for int_0^extent g(s) ds, s the depth below one
 * lit face, graded toward s = 0 (see the top of this section). Writes
 * pr__section_half_count(...) depths s[] and weights ws[]; returns that count. */
static int pr__section_half_rule(pr_real extent, pr_real depth, int n_skin, int n_core,
                                 pr_real *s, pr_real *ws)
{
    pr_real gx[PR_SECTION_GL_MAX], gw[PR_SECTION_GL_MAX];
    pr_real edge = PHOTOROD_R(0), width = depth;
    int npanel = pr__section_skin_panels(extent, depth), k = 0, p;
    pr__section_gauss_legendre(n_skin, gx, gw);
    for (p = 0; p < npanel; p++) {
        k = pr__section_panel(edge, edge + width, n_skin, gx, gw, s, ws, k);
        edge += width;
        width *= PHOTOROD_R(2);
    }
    pr__section_gauss_legendre(n_core, gx, gw);
    return pr__section_panel(edge, extent, n_core, gx, gw, s, ws, k);
}

/* Rectangle, light along +d1 (PHYSICS.md section 4): f_1 = exp(-u/d) with
 * u = y1 + h/2 the depth below the lit face, and
 *   M(h) = int_{-h/2}^{h/2} y1 f_1 dy1 = int_0^h (u - h/2) exp(-u/d) du  (< 0).
 * For d >~ h the integrand nearly cancels (exp(-u/d) ~ 1 and the mean of
 * u - h/2 is 0), losing digits, badly in float. Since int (u - h/2) du = 0 we
 * may subtract the mid value, M = int v (exp(-u/d) - exp(-h/(2d))) du with
 * v = u - h/2, and write the difference with expm1 so it is accurate:
 *   v >= 0:  exp(-h/(2d)) expm1(-v/d)        (both factors <= 1)
 *   v <  0: -exp(-u/d) expm1(v/d)            (never overflows)
 * The integrand v (...) is then <= 0 everywhere: no cancellation at all. */
static pr_real pr__section_rect_moment(pr_real h, pr_real depth)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    pr_real sum = PHOTOROD_R(0), half = PHOTOROD_R(0.5) * h;
    pr_real emid = PHOTOROD_EXP(-half / depth);
    int n = pr__section_half_rule(h, depth, PR__SECTION_PROPS_ORDER, PR__SECTION_PROPS_ORDER, s, ws);
    int k;
    for (k = 0; k < n; k++) {
        pr_real v = s[k] - half, diff;
        if (v >= PHOTOROD_R(0))
            diff = emid * PHOTOROD_EXPM1(-v / depth);
        else
            diff = -PHOTOROD_EXP(-s[k] / depth) * PHOTOROD_EXPM1(v / depth);
        sum += ws[k] * v * diff;
    }
    return sum;
}

/* Circle, light along +d1 (PHYSICS.md section 4, seed eq. s2): on the lit half
 * y1 = -r sin(theta), theta in [0, pi], f = sin(theta) exp(-(R - r)/d), so
 *   int f y1 dA = -int_0^pi sin^2(theta) dtheta int_0^R r^2 exp(-(R - r)/d) dr
 *              = -(pi/2) K.
 * The angular factor pi/2 is exact; K is the hard, skin-confined part, done
 * with the half rule in the depth s = R - r. */
static pr_real pr__section_circle_radial(pr_real R, pr_real depth)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    pr_real sum = PHOTOROD_R(0);
    int n = pr__section_half_rule(R, depth, PR__SECTION_PROPS_ORDER, PR__SECTION_PROPS_ORDER, s, ws);
    int k;
    for (k = 0; k < n; k++) {
        pr_real r = R - s[k];
        sum += ws[k] * r * r * PHOTOROD_EXP(-s[k] / depth);
    }
    return sum;
}

/* Saint-Venant torsion constant of an a x c rectangle, a >= c (Timoshenko):
 *   J = a c^3 [1/3 - (64/pi^5)(c/a) sum_{k odd} tanh(k pi a/(2c)) / k^5].
 * The series converges only like 1/k^4; instead write tanh = 1 - (1 - tanh):
 * sum_{k odd} 1/k^5 = (1 - 2^-5) zeta(5) = 1.0045237627951396..., and
 * 1 - tanh(x) = 2 e^{-2x} / (1 + e^{-2x}) falls by e^{-2 pi a/c} <= 0.0019
 * per term, so a handful of terms reach rounding. Square: 0.1405770 a^4. */
static pr_real pr__section_rect_torsion(pr_real h, pr_real b)
{
    pr_real a = h > b ? h : b, c = h > b ? b : h, q = c / a;
    pr_real tail = PHOTOROD_R(0);
    int k;
    for (k = 1; k < 200; k += 2) {
        pr_real kr = (pr_real)k;
        pr_real e = PHOTOROD_EXP(-kr * PHOTOROD_PI / q); /* e^{-2x}, x = k pi a/(2c) */
        pr_real term = PHOTOROD_R(2) * e / (PHOTOROD_R(1) + e) / (kr * kr * kr * kr * kr);
        tail += term;
        if (term <= PHOTOROD_EPS * PHOTOROD_R(1e-3)) break;
    }
    return a * c * c * c * (PHOTOROD_R(1) / PHOTOROD_R(3)
        - PHOTOROD_R(64) / (PHOTOROD_PI * PHOTOROD_PI * PHOTOROD_PI * PHOTOROD_PI * PHOTOROD_PI)
          * q * (PHOTOROD_R(1.0045237627951396161) - tail));
}

static void pr__section_props_circle(pr_real R, pr_real depth, pr_real al, pr_section_props *p)
{
    pr_real R2 = R * R;
    p->area = PHOTOROD_PI * R2;
    p->I1 = p->I2 = PHOTOROD_R(0.25) * PHOTOROD_PI * R2 * R2;
    p->J = PHOTOROD_R(0.5) * PHOTOROD_PI * R2 * R2;
    /* gamma = -(alpha lambda / I) int f y dA = (alpha lambda / I)(pi/2) K,
     * the same about both axes by symmetry */
    p->gamma1 = p->gamma2 = al * PHOTOROD_R(0.5) * PHOTOROD_PI * pr__section_circle_radial(R, depth) / p->I1;
}

static void pr__section_props_rect(pr_real h, pr_real b, pr_real depth, pr_real al, pr_section_props *p)
{
    p->area = h * b;
    p->I1 = h * b * b * b / PHOTOROD_R(12);
    p->I2 = b * h * h * h / PHOTOROD_R(12);
    p->J = pr__section_rect_torsion(h, b);
    /* light along d1 varies across h only: int f_1 y1 dA = b M(h);
     * light along d2 across b: int f_2 y2 dA = h M(b) */
    p->gamma2 = -al * b * pr__section_rect_moment(h, depth) / p->I2;
    p->gamma1 = -al * h * pr__section_rect_moment(b, depth) / p->I1;
}

PHOTOROD_DEF int pr_section_properties(const pr_section *sec, pr_real depth,
                                       pr_real alpha, pr_real lambda,
                                       pr_section_props *out)
{
    pr_section_props p;
    pr_real al;
    if (!pr__section_valid(sec) || !out || !pr__section_positive(depth)
        || !pr__section_finite(alpha) || !pr__section_finite(lambda))
        return PR_ERR_ARG;
    al = alpha * lambda;
    switch (sec->shape) {
    case PR_SECTION_CIRCLE: pr__section_props_circle(sec->R, depth, al, &p); break;
    case PR_SECTION_RECT: pr__section_props_rect(sec->h, sec->b, depth, al, &p); break;
    default: return PR_ERR_ARG;
    }
    *out = p;
    return PR_OK;
}

PHOTOROD_DEF pr_section_quad_opts pr_section_quad_defaults(const pr_section_quad_opts *opts)
{
    pr_section_quad_opts o;
    o.n_skin = o.n_core = o.n_theta = 0;
    if (opts) o = *opts;
    if (o.n_skin == 0) o.n_skin = PR__SECTION_N_SKIN;
    if (o.n_core == 0) o.n_core = PR__SECTION_N_CORE;
    if (o.n_theta == 0) o.n_theta = PR__SECTION_N_THETA;
    return o;
}

/* Validate and count; *o gets the resolved opts. Counts stay far below
 * INT_MAX: at most 224 radial points times 2^20 angles, or 448^2. */
static int pr__section_quad_setup(const pr_section *sec, pr_real depth,
                                  const pr_section_quad_opts *opts,
                                  pr_section_quad_opts *o, int *count)
{
    *o = pr_section_quad_defaults(opts);
    if (!pr__section_valid(sec) || !pr__section_positive(depth)) return PR_ERR_ARG;
    if (o->n_skin < 1 || o->n_skin > PR_SECTION_GL_MAX
        || o->n_core < 1 || o->n_core > PR_SECTION_GL_MAX
        || o->n_theta < 4 || o->n_theta > PR_SECTION_THETA_MAX || o->n_theta % 2)
        return PR_ERR_ARG;
    switch (sec->shape) {
    case PR_SECTION_CIRCLE:
        *count = pr__section_half_count(sec->R, depth, o->n_skin, o->n_core) * o->n_theta;
        return PR_OK;
    case PR_SECTION_RECT:
        *count = 4 * pr__section_half_count(PHOTOROD_R(0.5) * sec->h, depth, o->n_skin, o->n_core)
                   * pr__section_half_count(PHOTOROD_R(0.5) * sec->b, depth, o->n_skin, o->n_core);
        return PR_OK;
    default: return PR_ERR_ARG;
    }
}

PHOTOROD_DEF int pr_section_quad_count(const pr_section *sec, pr_real depth,
                                       const pr_section_quad_opts *opts, int *count)
{
    pr_section_quad_opts o;
    int n = 0, err;
    if (!count) return PR_ERR_ARG;
    err = pr__section_quad_setup(sec, depth, opts, &o, &n);
    *count = err == PR_OK ? n : 0;
    return err;
}

/* A full 1D rule over [-H, H] graded toward both faces: the half rule of
 * extent H mirrored, y = -H + s for the face at -H and y = H - s for the face
 * at +H (each face keeps its own full resolution). Returns the count. */
static int pr__section_two_face_rule(pr_real H, pr_real depth, int n_skin, int n_core,
                                     pr_real *y, pr_real *wy)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    int n = pr__section_half_rule(H, depth, n_skin, n_core, s, ws), k;
    for (k = 0; k < n; k++) {
        y[k] = s[k] - H;
        y[2 * n - 1 - k] = H - s[k];
        wy[k] = wy[2 * n - 1 - k] = ws[k];
    }
    return 2 * n;
}

/* rectangle: tensor product, light from any direction is a sum of two face
 * profiles, each varying along one axis only (PHYSICS.md section 4) */
static void pr__quad_rect(const pr_section *sec, pr_real depth, const pr_section_quad_opts *o,
                          pr_real *y1, pr_real *y2, pr_real *w)
{
    pr_real a[2 * PR__SECTION_HALF_MAX], wa[2 * PR__SECTION_HALF_MAX];
    pr_real c[2 * PR__SECTION_HALF_MAX], wc[2 * PR__SECTION_HALF_MAX];
    int na = pr__section_two_face_rule(PHOTOROD_R(0.5) * sec->h, depth, o->n_skin, o->n_core, a, wa);
    int nc = pr__section_two_face_rule(PHOTOROD_R(0.5) * sec->b, depth, o->n_skin, o->n_core, c, wc);
    int i, j;
    for (i = 0; i < na; i++)
        for (j = 0; j < nc; j++) {
            y1[i * nc + j] = a[i];
            y2[i * nc + j] = c[j];
            w[i * nc + j] = wa[i] * wc[j];
        }
}

/* Circle: polar grid, r = R - s from the half rule in the depth s, times the
 * trapezoid rule in theta, which is spectrally accurate for smooth periodic
 * integrands; the area element is r dr dtheta.
 * The circle's Lambda(y) has a kink at the shadow boundary, which moves with
 * the light, and a kink costs the trapezoid rule its spectral accuracy
 * (O(1/n^2) for odd n_theta, measured). But with n_theta even the grid is
 * symmetric under y -> -y (the second half of the angles stored as exact
 * negatives of the first), so a first moment sums pairs
 * w (Lambda(y) - Lambda(-y)) y, and since max(0, x) - max(0, -x) = x,
 *   Lambda(y) - Lambda(-y) = -(y1 Lambda1 + y2 Lambda2)/r e^{-(R-r)/d},
 * a smooth function: the linear-law kappa0 is exact in theta for any even
 * n_theta >= 4. A nonlinear n_c (the saturating law) keeps a kink and
 * converges like 1/n_theta^3. */
static void pr__quad_circle(const pr_section *sec, pr_real depth, const pr_section_quad_opts *o,
                            pr_real *y1, pr_real *y2, pr_real *w)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    int nr = pr__section_half_rule(sec->R, depth, o->n_skin, o->n_core, s, ws);
    int nt = o->n_theta, half = nt / 2, i, j;
    pr_real dtheta = PHOTOROD_R(2) * PHOTOROD_PI / (pr_real)nt;
    /* unit circle in row 0 first, then each row i >= 1 scaled from it,
     * row 0 last */
    for (j = 0; j < half; j++) {
        pr_real t = dtheta * (pr_real)j;
        y1[j] = PHOTOROD_COS(t);
        y2[j] = PHOTOROD_SIN(t);
        y1[j + half] = -y1[j];
        y2[j + half] = -y2[j];
    }
    for (i = nr - 1; i >= 0; i--) {
        pr_real r = sec->R - s[i], wi = ws[i] * r * dtheta;
        for (j = 0; j < nt; j++) {
            y1[i * nt + j] = r * y1[j];
            y2[i * nt + j] = r * y2[j];
            w[i * nt + j] = wi;
        }
    }
}

PHOTOROD_DEF int pr_section_quad_points(const pr_section *sec, pr_real depth,
                                        const pr_section_quad_opts *opts,
                                        pr_real *y1, pr_real *y2, pr_real *w,
                                        int capacity, int *count)
{
    pr_section_quad_opts o;
    int n = 0, err;
    if (count) *count = 0;
    if (!y1 || !y2 || !w) return PR_ERR_ARG;
    err = pr__section_quad_setup(sec, depth, opts, &o, &n);
    if (err != PR_OK) return err;
    if (capacity < n) return PR_ERR_ARG;
    switch (sec->shape) {
    case PR_SECTION_RECT: pr__quad_rect(sec, depth, &o, y1, y2, w); break;
    case PR_SECTION_CIRCLE: pr__quad_circle(sec, depth, &o, y1, y2, w); break;
    default: return PR_ERR_ARG;
    }
    if (count) *count = n;
    return PR_OK;
}

/* Beer's law below a face: exp(-s/d), the depth s clamped at 0 so f <= 1
 * for points on the surface that rounding put marginally outside. */
static pr_real pr__section_beer(pr_real s, pr_real depth)
{
    return PHOTOROD_EXP(-(s > PHOTOROD_R(0) ? s : PHOTOROD_R(0)) / depth);
}

/* PHYSICS.md section 4: sum_j |Lambda_j| f_j; light along +d_j (Lambda_j > 0)
 * enters through the face at -h/2 (or -b/2) */
static pr_real pr__intensity_rect(const pr_section *sec, pr_real depth, pr_real y1, pr_real y2,
                                  pr_real Lambda1, pr_real Lambda2)
{
    pr_real L = PHOTOROD_R(0), H = PHOTOROD_R(0.5) * sec->h, B = PHOTOROD_R(0.5) * sec->b;
    if (Lambda1 > PHOTOROD_R(0)) L += Lambda1 * pr__section_beer(y1 + H, depth);
    else if (Lambda1 < PHOTOROD_R(0)) L -= Lambda1 * pr__section_beer(H - y1, depth);
    if (Lambda2 > PHOTOROD_R(0)) L += Lambda2 * pr__section_beer(y2 + B, depth);
    else if (Lambda2 < PHOTOROD_R(0)) L -= Lambda2 * pr__section_beer(B - y2, depth);
    return L;
}

/* PHYSICS.md section 4: Lambda_perp sin(theta) exp(-(R - r)/d) on the lit
 * half. With e = (Lambda1, Lambda2)/Lambda_perp the in-plane light direction,
 * the lit half is y . e < 0 and sin(theta) = -(y . e)/r, so
 * Lambda_perp sin(theta) = -(y1 Lambda1 + y2 Lambda2)/r: no angle, no
 * normalisation needed. At r = 0 the angle is undefined; return 0. */
static pr_real pr__intensity_circle(const pr_section *sec, pr_real depth, pr_real y1, pr_real y2,
                                    pr_real Lambda1, pr_real Lambda2)
{
    pr_real r = PHOTOROD_SQRT(y1 * y1 + y2 * y2);
    pr_real proj = -(y1 * Lambda1 + y2 * Lambda2);
    if (proj > PHOTOROD_R(0) && r > PHOTOROD_R(0)) return proj / r * pr__section_beer(sec->R - r, depth);
    return PHOTOROD_R(0);
}

/* the local intensity of a valid section, no checks (the full model's hot
 * path; pr_section_intensity validates) */
static pr_real pr__section_intensity_at(const pr_section *sec, pr_real depth, pr_real y1, pr_real y2,
                                        pr_real Lambda1, pr_real Lambda2)
{
    switch (sec->shape) {
    case PR_SECTION_RECT: return pr__intensity_rect(sec, depth, y1, y2, Lambda1, Lambda2);
    case PR_SECTION_CIRCLE: return pr__intensity_circle(sec, depth, y1, y2, Lambda1, Lambda2);
    default: return PHOTOROD_R(0);
    }
}

PHOTOROD_DEF int pr_section_intensity(const pr_section *sec, pr_real depth,
                                      pr_real y1, pr_real y2,
                                      pr_real Lambda1, pr_real Lambda2,
                                      pr_real *out)
{
    if (out) *out = PHOTOROD_R(0);
    if (!out || !pr__section_valid(sec) || !pr__section_positive(depth)
        || !pr__section_finite(y1) || !pr__section_finite(y2)
        || !pr__section_finite(Lambda1) || !pr__section_finite(Lambda2))
        return PR_ERR_ARG;
    *out = pr__section_intensity_at(sec, depth, y1, y2, Lambda1, Lambda2);
    return PR_OK;
}

/* ==== small 3x3 matrices (row-major), for the Jacobian blocks ============= */
typedef struct pr__m3 { pr_real a[3][3]; } pr__m3;

/* rotation matrix of q: its columns are the directors d1, d2, d3 */
static PHOTOROD__INLINE pr__m3 pr__m3_rot(pr_quat q)
{
    pr__m3 m;
    pr_vec3 c[3];
    int i;
    c[0] = pr_q_rotate(q, pr_v3(1, 0, 0));
    c[1] = pr_q_rotate(q, pr_v3(0, 1, 0));
    c[2] = pr_q_rotate(q, pr_v3(0, 0, 1));
    for (i = 0; i < 3; i++) { m.a[0][i] = c[i].x; m.a[1][i] = c[i].y; m.a[2][i] = c[i].z; }
    return m;
}
/* Diagonal, cross-product and outer-product matrices, products, sums,
 * scalings and transposes on caller storage: o = x y, x + y, s x, x^T (o may
 * be x or y except in mul_to and T_to). They replaced value forms that took and
 * returned pr__m3 by value: a compiler keeps a 36-byte (float) or
 * 72-byte (double) temporary for each such call, which made the step path
 * need 3 KB of stack on a Cortex-M4F (issue 16); each element is the same
 * expression as before, so the results are the same bits. */
static PHOTOROD__INLINE void pr__m3_diag_to(pr__m3 *o, pr_real x, pr_real y, pr_real z)
{
    memset(o, 0, sizeof *o);
    o->a[0][0] = x; o->a[1][1] = y; o->a[2][2] = z;
}
static PHOTOROD__INLINE void pr__m3_skew_to(pr__m3 *o, pr_vec3 v)
{
    memset(o, 0, sizeof *o);
    o->a[0][1] = -v.z; o->a[0][2] = v.y;
    o->a[1][0] = v.z;  o->a[1][2] = -v.x;
    o->a[2][0] = -v.y; o->a[2][1] = v.x;
}
static PHOTOROD__INLINE void pr__m3_mul_to(pr__m3 *o, const pr__m3 *x, const pr__m3 *y)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            o->a[i][j] = x->a[i][0] * y->a[0][j] + x->a[i][1] * y->a[1][j] + x->a[i][2] * y->a[2][j];
}
static PHOTOROD__INLINE void pr__m3_add_to(pr__m3 *o, const pr__m3 *x, const pr__m3 *y)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) o->a[i][j] = x->a[i][j] + y->a[i][j];
}
static PHOTOROD__INLINE void pr__m3_scale_to(pr__m3 *o, const pr__m3 *x, pr_real s)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) o->a[i][j] = x->a[i][j] * s;
}
static PHOTOROD__INLINE void pr__m3_T_to(pr__m3 *o, const pr__m3 *x)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) o->a[i][j] = x->a[j][i];
}
static PHOTOROD__INLINE void pr__m3_outer_to(pr__m3 *o, pr_vec3 a, pr_vec3 b)
{
    pr_real u[3], w[3];
    int i, j;
    u[0] = a.x; u[1] = a.y; u[2] = a.z; w[0] = b.x; w[1] = b.y; w[2] = b.z;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) o->a[i][j] = u[i] * w[j];
}
static PHOTOROD__INLINE pr_vec3 pr__v3_mulc(pr_vec3 a, const pr_real *b) { return pr_v3(a.x * b[0], a.y * b[1], a.z * b[2]); }
static PHOTOROD__INLINE int pr__finite(pr_real x) { return x == x && x - x == PHOTOROD_R(0); }
static PHOTOROD__INLINE int pr__v3_finite(pr_vec3 v) { return pr__finite(v.x) && pr__finite(v.y) && pr__finite(v.z); }

/* ==== errors ============================================================== */
PHOTOROD_DEF const char *pr_error_string(int err)
{
    switch (err) {
    case PR_OK: return "ok";
    case PR_ERR_ARG: return "invalid argument (NULL pointer or out of range)";
    case PR_ERR_SINGULAR: return "singular linear system";
    case PR_ERR_KEY: return "unknown parameter name";
    case PR_ERR_VALUE: return "malformed or out-of-range parameter value";
    case PR_ERR_SCENE: return "inconsistent scene";
    case PR_ERR_MEMORY: return "memory block too small or allocation failed";
    case PR_ERR_NEWTON: return "Newton iteration did not converge, even in sub-steps";
    case PR_ERR_NONFINITE: return "non-finite value in the state";
    case PR_ERR_BC: return "operation not possible with these boundary conditions";
    case PR_ERR_DT: return "time step not finite or not positive";
    case PR_ERR_EIGEN: return "eigenvalue iteration did not converge";
    case PR_ERR_BUDGET: return "the call spent its Newton budget (scene newton_budget)";
    default: return "unknown error code";
    }
}

/* ==== the scene =========================================================== */
#define PHOTOROD__DEG (PHOTOROD_PI / PHOTOROD_R(180))

/* The scene table (PHOTOROD_SCENE_FIELDS) as data: one pr__key per field,
 * with its offset in pr_scene and its range in the types the checks use,
 * converted when the table is compiled: lo, hi in the working precision,
 * an INT field's as int. So a float build compares floats and ints only,
 * never the doubles of the public row. A bound beyond the range of the
 * precision (1e300 in float) becomes the largest finite value of that sign:
 * the same set of values passes, since a larger one cannot be represented.
 * Parsing needs no libc beyond string.h: in double, pr__parse_number reads
 * decimal text into a double; in float, pr__parse_decimal and
 * pr__decimal_to_float read it straight into the correctly rounded float
 * with integer arithmetic. */
enum { PR__K_REAL, PR__K_ANGLE, PR__K_INT, PR__K_ENUM };
typedef struct pr__key {
    pr_scene_field f;     /* the public row */
    int kind;             /* PR__K_* */
    size_t offset;        /* of the field in pr_scene */
    pr_real lo, hi;       /* f.lo, f.hi rounded to the precision (degrees for an angle) */
    int ilo, ihi;         /* an INT field's range; 0 otherwise */
} pr__key;

#define PHOTOROD__BOUND(x)                                                                                   \
    ((x) > PHOTOROD__REAL_MAX_D ? PHOTOROD__REAL_MAX : (x) < -PHOTOROD__REAL_MAX_D ? -PHOTOROD__REAL_MAX : \
                                                                                    PHOTOROD_R(x))
#define PHOTOROD__IBOUND_REAL(x) 0
#define PHOTOROD__IBOUND_ANGLE(x) 0
#define PHOTOROD__IBOUND_INT(x) (x)
#define PHOTOROD__IBOUND_ENUM(x) 0
#define PHOTOROD__KEY_ROW(kind, name, def, lo, hi, lo_open, names, unit, meaning)                        \
    {{#name, unit, meaning, names, (double)(def), lo, hi, lo_open}, PR__K_##kind, offsetof(pr_scene, name), \
     PHOTOROD__BOUND(lo), PHOTOROD__BOUND(hi), PHOTOROD__IBOUND_##kind(lo), PHOTOROD__IBOUND_##kind(hi)},
static const pr__key pr__keys[] = {PHOTOROD_SCENE_FIELDS(PHOTOROD__KEY_ROW)};
#undef PHOTOROD__KEY_ROW
#define PHOTOROD__NKEYS ((int)(sizeof pr__keys / sizeof pr__keys[0]))

/* a field's default in the working precision: angles from degrees */
#define PHOTOROD__DEFAULT_REAL(def) PHOTOROD_R(def)
#define PHOTOROD__DEFAULT_ANGLE(def) PHOTOROD_R(def) * PHOTOROD__DEG
#define PHOTOROD__DEFAULT_INT(def) def
#define PHOTOROD__DEFAULT_ENUM(def) def
#define PHOTOROD__DEFAULT_ROW(kind, name, def, lo, hi, lo_open, names, unit, meaning) \
    s.name = PHOTOROD__DEFAULT_##kind(def);

PHOTOROD_DEF pr_scene pr_scene_default(void)
{
    pr_scene s;
    memset(&s, 0, sizeof s);
    PHOTOROD_SCENE_FIELDS(PHOTOROD__DEFAULT_ROW)
    return s;
}
#undef PHOTOROD__DEFAULT_ROW

PHOTOROD_DEF const char *const *pr_scene_keys(void)
{
#define PHOTOROD__NAME_ROW(kind, name, def, lo, hi, lo_open, names, unit, meaning) #name,
    static const char *const names[] = {PHOTOROD_SCENE_FIELDS(PHOTOROD__NAME_ROW) 0};
#undef PHOTOROD__NAME_ROW
    return names;
}

PHOTOROD_DEF const pr_scene_field *pr_scene_field_info(int i)
{
    return i >= 0 && i < PHOTOROD__NKEYS ? &pr__keys[i].f : 0;
}

/* The end of a number's text, shared by both parsers: an optional exponent
 * (e|E)[sign]digits into *e (0 if none; its size capped at 10000, far past
 * any range), then nothing but spaces. Returns 1 if that is what s holds. */
static int pr__parse_exponent_end(const char *s, int *e)
{
    int esign = 1, edigits = 0;
    *e = 0;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-') { if (*s == '-') esign = -1; s++; }
        for (; *s >= '0' && *s <= '9'; s++, edigits++)
            if (*e < 10000) *e = *e * 10 + (*s - '0');
        if (edigits == 0) return 0;
    }
    while (*s == ' ' || *s == '\t') s++;
    *e *= esign;
    return *s == '\0';
}

#if !PHOTOROD__CAT(PHOTOROD__IS_FLOAT_, PHOTOROD_REAL)
/* Decimal text to double: [space][sign]digits[.digits][(e|E)[sign]digits],
 * nothing after it but spaces. Returns 1 on success. Exact for integers
 * below 2^53; otherwise within a few ulp (enough for parameters). */
static int pr__parse_number(const char *s, double *out)
{
    double mant = 0, scale;
    int sign = 1, exp10 = 0, digits = 0, e = 0, nonzero;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '+' || *s == '-') { if (*s == '-') sign = -1; s++; }
    for (; *s >= '0' && *s <= '9'; s++, digits++) {
        if (mant < 1e300) mant = mant * 10 + (*s - '0'); else exp10++;
    }
    if (*s == '.') {
        for (s++; *s >= '0' && *s <= '9'; s++, digits++) {
            if (mant < 1e300) { mant = mant * 10 + (*s - '0'); exp10--; }
        }
    }
    if (digits == 0) return 0;
    if (!pr__parse_exponent_end(s, &e)) return 0;
    exp10 += e;
    if (mant != 0 && (exp10 > 400 || exp10 < -400)) return 0; /* overflow or underflow */
    if (exp10 > 400 || exp10 < -400) exp10 = 0;                 /* 0e-999 is 0 */
    /* scale by powers of ten, dividing for negative exponents (10^k is exact
     * up to k = 22, so the common cases round once) */
    scale = 1;
    nonzero = mant != 0;
    if (exp10 >= 0) { while (exp10-- > 0) scale *= 10; mant *= scale; }
    else { while (exp10++ < 0) scale *= 10; mant /= scale; }
    if (!(mant - mant == 0)) return 0;
    if (nonzero && mant == 0) return 0; /* underflow: the text is not 0, the number would be */
    *out = sign * mant;
    return 1;
}

/* a REAL or ANGLE field's text as a double, in the table's range (the
 * value as written, before rounding to the precision); an angle in radians */
static int pr__text_real(const pr__key *k, const char *value, pr_real *v)
{
    double x;
    if (!pr__parse_number(value, &x)) return 0;
    if (x < k->f.lo || x > k->f.hi || (k->f.lo_open && x == k->f.lo)) return 0;
    *v = (pr_real)x;
    if (k->kind == PR__K_ANGLE) *v *= PHOTOROD__DEG;
    return !(x != 0 && *v == PHOTOROD_R(0));
}

/* an INT field's text: a number whose double is an integer in range */
static int pr__text_int(const pr__key *k, const char *value, int *v)
{
    double x;
    if (!pr__parse_number(value, &x)) return 0;
    if (x < k->f.lo || x > k->f.hi) return 0;
    *v = (int)x;
    return (double)*v == x;
}
#else
/* ---- decimal text to float without double arithmetic --------------------
 * The text [space][sign]digits[.digits][(e|E)[sign]digits][space] (the
 * grammar of the double build) is read into a decimal: its first
 * PR__DEC_DIGITS significant digits M exactly, the exponent E (value
 * M 10^E) and whether a nonzero digit was dropped after them (sticky). The
 * float is then found exactly with big integers: the power of two u of its
 * last bit, q = floor(M 10^E / 2^u) by long division, and the remainder
 * against half a unit (round half to even). Every float and every midpoint
 * between two floats has at most 113 significant decimal digits, so with
 * 120 kept the dropped ones only break a tie, which the sticky flag does:
 * the result is the correctly rounded float (the same as a correct strtof),
 * subnormals included. */
enum { PR__DEC_DIGITS = 120, PR__BIG_LIMBS = 24 };
typedef struct pr__decimal {
    unsigned char d[PR__DEC_DIGITS]; /* significant digits, d[0] nonzero */
    int nd;                          /* how many (0: the value is zero) */
    int exp10;                       /* value = d[0..nd) as an integer times 10^exp10 */
    int sticky;                      /* a nonzero digit after the kept ones */
    int neg;
} pr__decimal;

static int pr__parse_decimal(const char *s, pr__decimal *dec)
{
    int digits = 0, e = 0, frac = 0;
    dec->nd = 0; dec->exp10 = 0; dec->sticky = 0; dec->neg = 0;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '+' || *s == '-') { dec->neg = *s == '-'; s++; }
    for (;; s++) {
        if (*s == '.' && !frac) { frac = 1; continue; }
        if (!(*s >= '0' && *s <= '9')) break;
        digits++;
        if (dec->nd == 0 && *s == '0') { dec->exp10 -= frac; continue; } /* a leading zero */
        if (dec->nd < PR__DEC_DIGITS) { dec->d[dec->nd++] = (unsigned char)(*s - '0'); dec->exp10 -= frac; }
        else { dec->sticky |= *s != '0'; dec->exp10 += !frac; }
    }
    if (digits == 0) return 0;
    if (!pr__parse_exponent_end(s, &e)) return 0;
    dec->exp10 += e;
    while (dec->nd > 0 && dec->d[dec->nd - 1] == 0) { dec->nd--; dec->exp10++; }
    return 1;
}

/* little-endian 32-bit limbs, PR__BIG_LIMBS of them (768 bits: the largest
 * number below is under 600 bits) */
typedef struct pr__big { unsigned long w[PR__BIG_LIMBS]; } pr__big;
static void pr__big_muladd(pr__big *a, unsigned long m, unsigned long add)
{
    int i;
    for (i = 0; i < PR__BIG_LIMBS; i++) {
        unsigned long long t = (unsigned long long)a->w[i] * m + add;
        a->w[i] = (unsigned long)(t & 0xFFFFFFFFu);
        add = (unsigned long)(t >> 32);
    }
}
static void pr__big_pow10(pr__big *a, int k)
{
    for (; k >= 9; k -= 9) pr__big_muladd(a, 1000000000ul, 0);
    for (; k > 0; k--) pr__big_muladd(a, 10, 0);
}
static void pr__big_shl(pr__big *a, int bits)
{
    int i, limbs = bits / 32, b = bits % 32;
    for (i = PR__BIG_LIMBS - 1; i >= 0; i--) {
        unsigned long hi = i - limbs >= 0 ? a->w[i - limbs] : 0, lo = i - limbs - 1 >= 0 ? a->w[i - limbs - 1] : 0;
        a->w[i] = b ? ((hi << b) | (lo >> (32 - b))) & 0xFFFFFFFFu : hi;
    }
}
static void pr__big_shr1(pr__big *a)
{
    int i;
    for (i = 0; i < PR__BIG_LIMBS; i++)
        a->w[i] = ((a->w[i] >> 1) | (i + 1 < PR__BIG_LIMBS ? a->w[i + 1] << 31 : 0)) & 0xFFFFFFFFu;
}
static int pr__big_cmp(const pr__big *a, const pr__big *b)
{
    int i;
    for (i = PR__BIG_LIMBS - 1; i >= 0; i--)
        if (a->w[i] != b->w[i]) return a->w[i] < b->w[i] ? -1 : 1;
    return 0;
}
static void pr__big_sub(pr__big *a, const pr__big *b) /* a -= b, a >= b */
{
    int i;
    unsigned long borrow = 0;
    for (i = 0; i < PR__BIG_LIMBS; i++) {
        unsigned long long t = (unsigned long long)a->w[i] - b->w[i] - borrow;
        a->w[i] = (unsigned long)(t & 0xFFFFFFFFu);
        borrow = (unsigned long)(t >> 63);
    }
}
static int pr__big_bits(const pr__big *a)
{
    int i, b;
    for (i = PR__BIG_LIMBS - 1; i >= 0; i--)
        if (a->w[i]) { for (b = 31; !(a->w[i] >> b); b--) {} return 32 * i + b + 1; }
    return 0;
}

/* the decimal as the nearest float: 0 for overflow, or for a nonzero value
 * that rounds to 0 */
static int pr__decimal_to_float(const pr__decimal *dec, float *out)
{
    pr__big num, den, t;
    int i, b, u, j;
    unsigned long q = 0, bits;
    if (dec->nd == 0) { *out = dec->neg ? -0.0f : 0.0f; return 1; }
    if (dec->nd + dec->exp10 > 40) return 0;  /* >= 10^40: beyond the largest float */
    if (dec->nd + dec->exp10 < -45) return 0; /* < 10^-46: below half the smallest subnormal */
    memset(&num, 0, sizeof num);
    memset(&den, 0, sizeof den);
    for (i = 0; i < dec->nd; i++) pr__big_muladd(&num, 10, dec->d[i]);
    den.w[0] = 1;
    if (dec->exp10 >= 0) pr__big_pow10(&num, dec->exp10); else pr__big_pow10(&den, -dec->exp10);
    /* b = floor(log2(num / den)) */
    b = pr__big_bits(&num) - pr__big_bits(&den);
    t = b >= 0 ? den : num;
    pr__big_shl(&t, b >= 0 ? b : -b);
    if (b >= 0 ? pr__big_cmp(&num, &t) < 0 : pr__big_cmp(&t, &den) < 0) b--;
    /* the last bit of the result: 2^(b - 23), or 2^-149 for a subnormal */
    u = b - 23 > -149 ? b - 23 : -149;
    if (u < 0) pr__big_shl(&num, -u); else pr__big_shl(&den, u);
    /* q = floor(num / den) < 2^25, num the remainder */
    t = den;
    pr__big_shl(&t, 24);
    for (j = 24; j >= 0; j--) {
        if (pr__big_cmp(&num, &t) >= 0) { pr__big_sub(&num, &t); q |= 1ul << j; }
        pr__big_shr1(&t);
    }
    pr__big_shl(&num, 1);
    i = pr__big_cmp(&num, &den); /* twice the remainder against a unit */
    if (i > 0 || (i == 0 && (dec->sticky || (q & 1)))) q++;
    if (q == 0) return 0;
    if (q >> 24) { q >>= 1; u++; }
    if (q >> 23) {
        if (u + 23 + 127 > 254) return 0;
        bits = ((unsigned long)(u + 23 + 127) << 23) | (q & 0x7FFFFFu);
    } else bits = q; /* a subnormal: u = -149 */
    if (dec->neg) bits |= 0x80000000u;
    {
        unsigned int w = (unsigned int)bits; /* float and unsigned int are both 32 bits here */
        memcpy(out, &w, sizeof *out);
    }
    return 1;
}

/* The decimal against a double of the scene table, exactly, by the double's
 * bits (no double arithmetic): -1, 0 or 1. The caller has checked that the
 * decimal is a float (nonzero: at least 2^-150, below 2^128), so when the
 * binary orders of magnitude differ by more than a few the answer is
 * plain, and otherwise both sides stay under 620 bits. */
static int pr__decimal_cmp_bound(const pr__decimal *dec, const double *bound)
{
    unsigned long long b, mant;
    int neg, ex, bl, d10, i, c;
    long lo10, hi10;
    pr__big left, right;
    memcpy(&b, bound, sizeof b);
    neg = (int)(b >> 63);
    ex = (int)((b >> 52) & 0x7FF);
    mant = b & ((1ull << 52) - 1);
    if (ex) mant |= 1ull << 52; else ex = 1;
    ex -= 1075; /* |bound| = mant 2^ex */
    if (dec->nd == 0) return mant == 0 ? 0 : neg ? 1 : -1;
    if (mant == 0 || dec->neg != neg) return dec->neg ? -1 : 1;
    for (bl = 0; bl < 64 && (mant >> bl); bl++) {}
    bl += ex;                    /* 2^(bl-1) <= |bound| < 2^bl */
    d10 = dec->nd + dec->exp10;  /* 10^(d10-1) <= |decimal| < 10^d10 */
    /* bounds on (d10 - 1) log2(10) from below and d10 log2(10) from above
     * (3.321 < log2(10) < 3.322) */
    lo10 = (long)(d10 - 1) * ((d10 - 1) >= 0 ? 3321L : 3322L) / 1000 - 1;
    hi10 = (long)d10 * (d10 >= 0 ? 3322L : 3321L) / 1000 + 1;
    if (lo10 >= bl) c = 1;
    else if (hi10 <= bl - 1) c = -1;
    else {
        memset(&left, 0, sizeof left);
        memset(&right, 0, sizeof right);
        for (i = 0; i < dec->nd; i++) pr__big_muladd(&left, 10, dec->d[i]);
        right.w[0] = (unsigned long)(mant & 0xFFFFFFFFu);
        right.w[1] = (unsigned long)(mant >> 32);
        if (dec->exp10 >= 0) pr__big_pow10(&left, dec->exp10); else pr__big_pow10(&right, -dec->exp10);
        if (ex >= 0) pr__big_shl(&right, ex); else pr__big_shl(&left, -ex);
        c = pr__big_cmp(&left, &right);
    }
    return neg ? -c : c;
}

/* Decimal text to an int: the value must be an integer (exactly: 16.0 and
 * 1.6e1 are 16, 16.5 and 16.0000000000000001 are not) that fits an int;
 * a zero is 0 whatever its fraction or exponent (0.0, 0e999) */
static int pr__parse_int(const char *s, int *out)
{
    pr__decimal dec;
    long long v = 0;
    int i;
    if (!pr__parse_decimal(s, &dec)) return 0;
    if (dec.nd == 0 && !dec.sticky) { *out = 0; return 1; }
    if (dec.sticky || dec.exp10 < 0) return 0;
    if (dec.nd + dec.exp10 > 10) return 0;
    for (i = 0; i < dec.nd; i++) v = v * 10 + dec.d[i];
    for (i = 0; i < dec.exp10; i++) v *= 10;
    if (v > 2147483647LL) return 0;
    *out = (int)(dec.neg ? -v : v);
    return 1;
}

/* a REAL or ANGLE field's text as the nearest float; the value as written
 * must be in the table's range (compared exactly, as the double build
 * compares its double), and pr__key_set then checks the rounded value as
 * pr__key_ok does; an angle in radians */
static int pr__text_real(const pr__key *k, const char *value, pr_real *v)
{
    pr__decimal dec;
    float x;
    int clo;
    if (!pr__parse_decimal(value, &dec) || !pr__decimal_to_float(&dec, &x)) return 0;
    clo = pr__decimal_cmp_bound(&dec, &k->f.lo);
    if (clo < 0 || (k->f.lo_open && clo == 0) || pr__decimal_cmp_bound(&dec, &k->f.hi) > 0) return 0;
    *v = x;
    if (k->kind == PR__K_ANGLE) *v *= PHOTOROD__DEG;
    return !(x != 0 && *v == PHOTOROD_R(0));
}

/* an INT field's text: an integer in range */
static int pr__text_int(const pr__key *k, const char *value, int *v)
{
    return pr__parse_int(value, v) && *v >= k->ilo && *v <= k->ihi;
}
#endif

/* the number of value names of an enum field */
static int pr__enum_count(const char *names)
{
    int count = 1;
    for (; *names; names++) count += *names == '|';
    return count;
}

static int pr__enum_index(const char *names, const char *value)
{
    int idx = 0;
    size_t len = strlen(value);
    const char *p = names;
    while (*p) {
        const char *bar = strchr(p, '|');
        size_t n = bar ? (size_t)(bar - p) : strlen(p);
        if (n == len && strncmp(p, value, n) == 0) return idx;
        idx++;
        if (!bar) break;
        p = bar + 1;
    }
    return -1;
}

/* A real parameter must be finite and, unless 0, a normal number of the
 * working precision: a subnormal one (bead_drag 1e-40 in float) has lost
 * its digits, and its reciprocal overflows. */
static int pr__representable(pr_real v)
{
    return pr__finite(v) && (v == PHOTOROD_R(0) || PHOTOROD_FABS(v) >= PHOTOROD__REAL_MIN);
}

static int pr__key_ok(const pr__key *k, const pr_scene *sc);

/* the field k of sc from the text value: PR_OK or PR_ERR_VALUE (sc untouched) */
static int pr__key_set(const pr__key *k, pr_scene *sc, const char *value)
{
    char *field = (char *)sc + k->offset;
    if (k->kind == PR__K_ENUM) {
        int e = pr__enum_index(k->f.names, value);
        if (e < 0) return PR_ERR_VALUE;
        memcpy(field, &e, sizeof e);
        return PR_OK;
    }
    if (k->kind == PR__K_INT) {
        int v;
        if (!pr__text_int(k, value, &v)) return PR_ERR_VALUE;
        memcpy(field, &v, sizeof v);
    } else {
        pr_real v;
        pr_scene probe = *sc;
        if (!pr__text_real(k, value, &v)) return PR_ERR_VALUE;
        /* the value as rounded to the precision must pass the field's own
         * check (-0.99999999 rounds to the open bound -1 of nu in float) */
        memcpy((char *)&probe + k->offset, &v, sizeof v);
        if (!pr__key_ok(k, &probe)) return PR_ERR_VALUE;
        memcpy(field, &v, sizeof v);
    }
    return PR_OK;
}

/* ---- light schedules (PHYSICS.md section 4.5) ----------------------------
 * The fields a schedule may drive, in PR_SCHEDULE_* order. */
static const char *const pr__schedule_keys[PR_SCHEDULE_FIELDS] = {"intensity", "psi1", "psi2"};

static int pr__schedule_field(const char *key)
{
    int f;
    for (f = 0; f < PR_SCHEDULE_FIELDS; f++)
        if (strcmp(pr__schedule_keys[f], key) == 0) return f;
    return -1;
}

static const pr__key *pr__key_named(const char *name)
{
    int i;
    for (i = 0; i < PHOTOROD__NKEYS; i++)
        if (strcmp(pr__keys[i].f.name, name) == 0) return &pr__keys[i];
    return 0;
}

/* one token [a, b) of a schedule's text into buf (NUL-terminated); 0 if too long */
static int pr__schedule_token(const char *a, const char *b, char *buf, size_t size)
{
    size_t len = (size_t)(b - a);
    if (len + 1 > size) return 0;
    memcpy(buf, a, len);
    buf[len] = '\0';
    return 1;
}

PHOTOROD_DEF int pr_schedule_parse(const char *key, const char *text, pr_schedule *out, const char **why)
{
    const pr__key *kv, *kt = pr__key_named("light_t_on"); /* a time: any finite s in [-1e9, 1e9] */
    pr_schedule sch;
    const char *p = text, *dummy;
    char buf[96];
    if (!why) why = &dummy;
    *why = 0;
    if (!key || !text || !out) return PR_ERR_ARG;
    if (pr__schedule_field(key) < 0) return PR_ERR_KEY;
    kv = pr__key_named(key);
    memset(&sch, 0, sizeof sch);
    for (;;) {
        const char *colon = strchr(p, ':'), *comma = strchr(p, ',');
        pr_real t, v;
        if (!comma) comma = p + strlen(p);
        if (!colon || colon > comma) { *why = *p || sch.count ? "schedule: a knot without ':'" : "schedule: empty"; return PR_ERR_VALUE; }
        if (sch.count == PR_SCHEDULE_KNOTS) { *why = "schedule: more than PR_SCHEDULE_KNOTS knots"; return PR_ERR_VALUE; }
        if (!pr__schedule_token(p, colon, buf, sizeof buf) || !pr__text_real(kt, buf, &t)) {
            *why = "schedule: a malformed time"; return PR_ERR_VALUE;
        }
        if (!pr__schedule_token(colon + 1, comma, buf, sizeof buf) || !pr__text_real(kv, buf, &v) ||
            !pr__representable(v)) {
            *why = "schedule: a malformed or out-of-range value"; return PR_ERR_VALUE;
        }
        if (sch.count > 0 && !(t > sch.t[sch.count - 1])) { *why = "schedule: times not increasing"; return PR_ERR_VALUE; }
        sch.t[sch.count] = t; sch.v[sch.count] = v; sch.count++;
        if (!*comma) break;
        p = comma + 1;
    }
    *out = sch;
    return PR_OK;
}

/* a schedule is well formed: count in range, times finite and increasing,
 * values in the field's range */
static int pr__schedule_ok(const pr_scene *sc, int f)
{
    const pr_schedule *sch = &sc->schedule[f];
    const pr__key *k = pr__key_named(pr__schedule_keys[f]);
    pr_scene probe = *sc;
    int i;
    if (sch->count < 0 || sch->count > PR_SCHEDULE_KNOTS) return 0;
    for (i = 0; i < sch->count; i++) {
        if (!pr__finite(sch->t[i]) || (i > 0 && !(sch->t[i] > sch->t[i - 1]))) return 0;
        memcpy((char *)&probe + k->offset, &sch->v[i], sizeof(pr_real));
        if (!pr__key_ok(k, &probe)) return 0;
    }
    return 1;
}

PHOTOROD_DEF pr_real pr_schedule_value(const pr_scene *sc, int f, pr_real t)
{
    const pr_schedule *sch;
    pr_real plain;
    int i;
    if (!sc || f < 0 || f >= PR_SCHEDULE_FIELDS) return PHOTOROD_R(0);
    plain = f == PR_SCHEDULE_INTENSITY ? sc->intensity : f == PR_SCHEDULE_PSI1 ? sc->psi1 : sc->psi2;
    sch = &sc->schedule[f];
    if (sch->count <= 0 || sch->count > PR_SCHEDULE_KNOTS) return plain;
    if (!(t > sch->t[0])) return sch->v[0];
    for (i = 1; i < sch->count; i++)
        if (t < sch->t[i]) {
            pr_real w = (t - sch->t[i - 1]) / (sch->t[i] - sch->t[i - 1]);
            return sch->v[i - 1] + w * (sch->v[i] - sch->v[i - 1]);
        }
    return sch->v[sch->count - 1];
}

PHOTOROD_DEF int pr_scene_set(pr_scene *sc, const char *key, const char *value)
{
    int i, f;
    if (!sc || !key || !value) return PR_ERR_ARG;
    f = pr__schedule_field(key);
    if (f >= 0 && strchr(value, ':')) return pr_schedule_parse(key, value, &sc->schedule[f], 0);
    for (i = 0; i < PHOTOROD__NKEYS; i++)
        if (strcmp(pr__keys[i].f.name, key) == 0) {
            int rc = pr__key_set(&pr__keys[i], sc, value);
            if (rc == PR_OK && f >= 0) memset(&sc->schedule[f], 0, sizeof sc->schedule[f]);
            return rc;
        }
    return PR_ERR_KEY;
}

/* Is the field k of sc in its range? Reals: representable, and within the
 * bounds rounded to the working precision the way pr_scene_set rounds a
 * value (so exactly the values pr_scene_set accepts pass, in either
 * precision: rounding is monotonic). */
static int pr__key_ok(const pr__key *k, const pr_scene *sc)
{
    const char *f = (const char *)sc + k->offset;
    if (k->kind == PR__K_INT || k->kind == PR__K_ENUM) {
        int v;
        memcpy(&v, f, sizeof v);
        if (k->kind == PR__K_ENUM) return v >= 0 && v < pr__enum_count(k->f.names);
        return v >= k->ilo && v <= k->ihi;
    } else {
        pr_real v, lo = k->lo, hi = k->hi;
        memcpy(&v, f, sizeof v);
        if (k->kind == PR__K_ANGLE) { lo *= PHOTOROD__DEG; hi *= PHOTOROD__DEG; }
        return pr__representable(v) && v >= lo && v <= hi && !(k->f.lo_open && !(v > lo));
    }
}

static pr_section pr__scene_section(const pr_scene *sc);

/* The section's properties and the stiffnesses must be positive normal
 * numbers of the precision, and the Newton scales L^2 / B finite (D 1e-37
 * in float: R^4 underflows, B = 0, every scale inf). */
static int pr__section_representable(const pr_scene *sc)
{
    pr_section sec = pr__scene_section(sc);
    pr_section_props p;
    pr_real G = sc->E / (PHOTOROD_R(2) * (PHOTOROD_R(1) + sc->nu)), Bmin;
    if (pr_section_properties(&sec, sc->depth, sc->alpha, sc->lambda, &p) != PR_OK) return 0;
    Bmin = sc->E * (p.I1 < p.I2 ? p.I1 : p.I2);
    return p.area >= PHOTOROD__REAL_MIN && p.I1 >= PHOTOROD__REAL_MIN && p.I2 >= PHOTOROD__REAL_MIN &&
           p.J >= PHOTOROD__REAL_MIN && Bmin >= PHOTOROD__REAL_MIN && G * p.J >= PHOTOROD__REAL_MIN &&
           pr__finite(sc->E * p.I1) && pr__finite(sc->E * p.I2) && pr__finite(G * p.J) &&
           pr__finite(p.gamma1) && pr__finite(p.gamma2) && pr__finite(sc->L * sc->L / Bmin) &&
           Bmin / (sc->L * sc->L) >= PHOTOROD__REAL_MIN;
}

/* the checks that involve more than one field; NULL or the field to blame */
static const char *pr__scene_cross_check(const pr_scene *sc)
{
    int f;
    for (f = 0; f < PR_SCHEDULE_FIELDS; f++)
        if (!pr__schedule_ok(sc, f)) return pr__schedule_keys[f];
    /* the free swimmer (PHYSICS.md section 12): a bead in a fluid carries both clamps */
    if (sc->free) {
        if (!(sc->bead_radius > PHOTOROD_R(0))) return "bead_radius";
        if (!(sc->mu > PHOTOROD_R(0))) return "mu";
        if (sc->bc != PR_BC_CLAMPED_CLAMPED) return "bc";
        /* the body has no inertia, so its balance is algebraic: a method that
         * weights the old forces (b1 != 0: trapezoid, or bdf2 with rho_inf > 0)
         * leaves its alternating mode undamped (rho = -1 for a massless drag
         * balance) and the body's torque balance then never closes
         * (PHYSICS.md 12.2): euler or bdf2 with rho_inf = 0 only */
        if (sc->stepper == PR_STEPPER_TRAPEZOID) return "stepper";
        if (sc->stepper == PR_STEPPER_BDF2 && sc->rho_inf != PHOTOROD_R(0)) return "rho_inf";
        if (!pr__finite(PHOTOROD_R(8) * PHOTOROD_PI * sc->mu * sc->bead_radius * sc->bead_radius * sc->bead_radius) ||
            !(PHOTOROD_R(8) * PHOTOROD_PI * sc->mu * sc->bead_radius * sc->bead_radius * sc->bead_radius >= PHOTOROD__REAL_MIN))
            return "bead_radius";
    }
    if (sc->section == PR_SECTION_CIRCLE && sc->quad_theta % 2) return "quad_theta";
    if (!pr__section_representable(sc)) return sc->section == PR_SECTION_CIRCLE ? "D" : "thickness";
    {   /* the bead's drag C_b, and 1 / C_b, representable (bead_radius 1.2e-38 in float is normal,
         * 6 pi mu a is not: the bead velocity F / C_b was 0 x inf) */
        pr_real cb = pr_bead_drag(sc);
        if (cb != PHOTOROD_R(0) && !(cb >= PHOTOROD__REAL_MIN && pr__finite(PHOTOROD_R(1) / cb)))
            return sc->bead_radius > PHOTOROD_R(0) ? "bead_radius" : "bead_drag";
    }
    /* A slender fiber, in a fluid or not: the drag law needs ln(L/D) - 0.2 > 0
     * (PHYSICS.md section 6), and the rod model a section smaller than the
     * length; one rule, ln(L/D) > 0.25 (L > 1.28 D), with the area-equivalent
     * D. Blamed on the length or on the section's size, whichever is further
     * from its default. */
    {
        pr_real b = sc->section == PR_SECTION_SQUARE ? sc->thickness : sc->width;
        pr_real dd = sc->section == PR_SECTION_CIRCLE ? sc->D
                     : PHOTOROD_SQRT(PHOTOROD_R(4) * b * sc->thickness / PHOTOROD_PI);
        if (!(PHOTOROD_LOG(sc->L / dd) > PHOTOROD_R(0.25))) {
            pr_scene def = pr_scene_default();
            pr_real off_L = PHOTOROD_FABS(PHOTOROD_LOG(sc->L / def.L));
            pr_real off_D = PHOTOROD_FABS(PHOTOROD_LOG(dd / def.D));
            if (off_L > off_D) return "L";
            return sc->section == PR_SECTION_CIRCLE ? "D" : "thickness";
        }
    }
    return 0;
}

PHOTOROD_DEF int pr_scene_check(const pr_scene *sc, const char **field)
{
    int i;
    const char *bad = 0;
    if (field) *field = 0;
    if (!sc) return PR_ERR_ARG;
    for (i = 0; i < PHOTOROD__NKEYS && !bad; i++)
        if (!pr__key_ok(&pr__keys[i], sc)) bad = pr__keys[i].f.name;
    if (!bad) bad = pr__scene_cross_check(sc);
    if (field) *field = bad;
    return bad ? PR_ERR_SCENE : PR_OK;
}

/* ==== the simulation object =============================================== */
/* Everything pr_step may change lives in one contiguous "state" region, so
 * that a failed step is undone by one memcpy from the backup region. */
typedef struct pr__head {
    pr_real t;          /* [s] time: the sum of all steps, rounded once (see pr__time_add) */
    pr_real t_c;        /* [s] what that rounding left out */
    pr_real dt_prev;    /* [s] last accepted step (variable-step BDF2) */
    pr_real dt_next;    /* [s] rtol > 0: the step the error control proposes next (0: scene.dt) */
    int have_prev;      /* the history x1, v1, q1, w1 is valid */
    int have_light;     /* lb_prev holds the body light of the previous step */
    pr_vec3 bead;       /* [m] bead position, int V dt */
    pr_vec3 xc[2];      /* [m] clamp positions at s = 0, L */
    pr_quat qc[2];      /* clamp frames at s = 0, L */
    /* the free swimmer's body (scene.free, PHYSICS.md section 12) */
    int body_set;       /* the body carries the clamps (set at the first step, pr__body_init) */
    pr_vec3 bc, bc1;    /* [m] the body's reference point, the s = 0 clamp, now and one step back (a
                           point near the fiber: a far bead centre would round the clamps in float) */
    pr_quat bq, bq1;    /* body frame, now and one step back (the identity when the body was set) */
    pr_vec3 bv;         /* [m/s] velocity of the reference point (lab) */
    pr_vec3 bcb;        /* [m] the bead centre from the reference point, body components */
    pr_vec3 bw;         /* [rad/s] angular velocity of the body (body components) */
    pr_vec3 bc0;        /* [m] bead centre when the body was set: the trail is bc - bc0 */
    pr_vec3 bp[2];      /* [m] the clamps' positions from the reference point, body components */
    pr_quat bqc[2];     /* the clamps' frames relative to the body frame */
    pr_vec3 bF, bT, bM; /* [N], [N m] of the last step: the bead's drag force and torque, the clamp
                           joints' moment on the body (lab; the b1 terms of the body rows) */
} pr__head;

/* What an end holds (PHYSICS.md section 5): its node's position and its
 * frame, independently; scene.bc sets both ends (pr__ends_of_bc). */
typedef struct pr__end { int pos_fixed, rot_fixed; } pr__end;

/* the rod columns the body rows reach: x_0, theta_0, lambda_0, x_1 and
 * x_{n-1}, theta_{n-1}, lambda_{n-1}, x_n (fewer where they overlap, n = 2) */
#define PHOTOROD__BODY_COLS 24
struct pr_sim {
    pr_scene sc;
    int n;               /* segments */
    int N;               /* unknowns of the Newton system, 9 n + 3 */
    int kl, ku, ldab;    /* band of the Newton matrix */
    int err;             /* last error */
    const char *detail;  /* its cause */
    char detail_text[128]; /* a cause with a number in it (pr__fail_twist) */
    int heap;            /* 1 if made by pr_sim_create */
    int mem_offset;      /* bytes from the malloc'ed pointer to the struct */
    pr__end end[2];      /* s = 0 / s = L: what is held (from scene.bc) */
    pr_real h;           /* [m] segment length */
    pr_real area, I1, I2, J;   /* section [m^2], [m^4] */
    pr_real B[3];        /* [N m^2] E I1, E I2, G J */
    pr_real mline;       /* [kg/m] rho A (0 with inertia none) */
    pr_real wline;       /* [kg/m] rho A, the mass that gravity pulls (whatever the inertia) */
    int has_body_forces; /* the scene has body forces (pr__node_body_force is not 0) */
    pr_section sec;      /* the cross-section, cached at creation */
    pr_section_props props; /* its properties */
    pr_real jline[3];    /* [kg m] rho (I1, I2, I1 + I2) (0 unless inertia full) */
    pr_real Cn, Ct;      /* [Pa s] resistive-force coefficients */
    pr_real gamma1, gamma2; /* [m/W] photo-curvature coefficients */
    pr_real sF, sT, sG;  /* row scales: node force, torque, constraint rows */
    pr_real cX, cL;      /* column scales: positions, multipliers */
    pr_real tol;         /* Newton tolerance on the scaled update */
    pr_real creg;        /* Jacobian-only compliance of the constraints, see pr__assemble */
    pr_real sreg;        /* Jacobian-only rotational stiffness of static solves */
    pr_real rmag[3];     /* largest scaled term of the last residual assembly, per
                            row kind: node force, torque, constraint */
    pr_real rtol;        /* Newton also stops when the scaled residual is below this */
    int adaptive;        /* inside an error-controlled pr_advance: the predictors, Newton's stop and give-up (section 17) */
    int lu_kept;         /* the band holds the factors of the last error-controlled step's Newton */
    pr_real lu_print;    /* ... with this fingerprint (pr__lu_fingerprint) */
    long factorisations; /* Newton's band factorisations since creation (bench, tests) */
    pr_stats st;
    /* state region */
    unsigned char *state, *backup;
    size_t state_bytes;
    pr__head *hd;
    pr_vec3 *x, *v, *w, *lam, *lam1, *x1, *v1, *w1, *Fnc, *Tnc, *kappa0, *xc_to, *lb_prev;
    pr_real *nc;         /* full model: cis fraction, npts per joint slot */
    pr_quat *q, *q1, *qc_to;
    /* work */
    pr_vec3 *xt, *lt, *Fnew, *Tnew, *kt, *lb_now;
    pr_vec3 *yb;         /* the frames' step back in the chart, once a step (pr__coef.yb) */
    pr_real *nct, *qy1, *qy2, *qw; /* full model: trial n_c; the section rule */
    int npts;            /* full model: points per joint slot (0: reduced) */
    pr_quat *qt;
    pr_real *ab, *r;
    int *ipiv;
    int *lu_ext;         /* the Newton factors' extents: N multiplier counts, N first rows of U (pr__band_factor_checked) */
    pr_real *ek;         /* stability: the symmetric KKT matrix, 12 diagonals (see pr__eig_build) */
    /* free swimmer (PHYSICS.md section 12): the body's trial state and its bordered Newton system */
    pr_vec3 btc;         /* [m] trial reference point of the body */
    pr_quat btq;         /* trial body frame */
    pr_vec3 bFext, bText; /* [N], [N m] external load on the body (pr_body_load; 0) */
    pr_real *bB;         /* N x 6: the body's columns of the rod rows, then A^-1 of them */
    pr_real bCv[6][PHOTOROD__BODY_COLS]; /* the body rows' entries in the rod columns bCc */
    int bCc[PHOTOROD__BODY_COLS], bCn;   /* those columns, and their count */
    pr_real bS[6][6];    /* the body rows' own block D, then the Schur complement D - C A^-1 B, factored */
    int bpiv[6];
    pr_real br[6];       /* the body rows' residual (scaled), then their Newton correction */
    pr_real *ew;         /* stability: 4 vectors of N: iterate, solve, bordered solve, null mode */
};

#define PHOTOROD__ALIGN(b) (((b) + 15u) & ~(size_t)15u)

/* byte offsets of every array in the block: one function computes them for
 * pr_sim_size and pr_sim_init alike */
typedef struct pr__layout {
    size_t state, backup, state_bytes, x, v, w, lam, lam1, x1, v1, w1, Fnc, Tnc, kappa0, q, q1,
        xt, lt, Fnew, Tnew, yb, qt, ab, r, ipiv, lu_ext, ek, ew, bB, xc_to, qc_to, lb_prev, nc, kt, lb_now, nct, qy1, qy2, qw, total;
} pr__layout;

/* Sizes are checked: a product or sum that does not fit a size_t (a 32-bit
 * size_t holds 4 GB: n = 340 with a fine full-model rule needs more) gives
 * the sentinel PHOTOROD__SIZE_BAD, which sticks through every later sum. */
#define PHOTOROD__SIZE_BAD ((size_t)-1)
static size_t pr__size_mul(size_t a, size_t b)
{
    if (a == PHOTOROD__SIZE_BAD || b == PHOTOROD__SIZE_BAD) return PHOTOROD__SIZE_BAD;
    return b != 0 && a > PHOTOROD__SIZE_BAD / b ? PHOTOROD__SIZE_BAD : a * b;
}
/* the offset of an array of count * size bytes at *at; *at moves past it,
 * aligned to 16 bytes (or becomes PHOTOROD__SIZE_BAD) */
static size_t pr__take(size_t *at, size_t count, size_t size)
{
    size_t o = *at;
    if (o == PHOTOROD__SIZE_BAD || count == PHOTOROD__SIZE_BAD ||
        (size != 0 && count > (PHOTOROD__SIZE_BAD - 15u - o) / size)) {
        *at = PHOTOROD__SIZE_BAD;
        return o;
    }
    *at = PHOTOROD__ALIGN(o + count * size);
    return o;
}


static pr__layout pr__layout_for(int n, int npts, int stability, int free_body)
{
    pr__layout L;
    size_t at = PHOTOROD__ALIGN(sizeof(pr_sim)), s0;
    size_t nn = (size_t)n + 1, ns = (size_t)n, v3 = sizeof(pr_vec3), qq = sizeof(pr_quat);
    size_t N = PR_SEGMENT_UNKNOWNS * (size_t)n + 3;
    int kl = PR_BAND_WIDTH, ku = kl;
    size_t ldab = (size_t)(2 * kl + ku + 1);
    memset(&L, 0, sizeof L);
    s0 = at;
    L.state = pr__take(&at, 1, sizeof(pr__head));
    L.x = pr__take(&at, nn, v3);
    L.v = pr__take(&at, nn, v3);
    L.x1 = pr__take(&at, nn, v3);
    L.v1 = pr__take(&at, nn, v3);
    L.Fnc = pr__take(&at, nn, v3);
    L.kappa0 = pr__take(&at, nn, v3);
    L.w = pr__take(&at, ns, v3);
    L.w1 = pr__take(&at, ns, v3);
    L.lam = pr__take(&at, ns, v3);
    L.lam1 = pr__take(&at, ns, v3);
    L.Tnc = pr__take(&at, ns, v3);
    L.q = pr__take(&at, ns, qq);
    L.q1 = pr__take(&at, ns, qq);
    L.lb_prev = pr__take(&at, nn, v3);
    L.nc = pr__take(&at, pr__size_mul(nn, (size_t)npts), sizeof(pr_real));
    L.xc_to = pr__take(&at, 2, v3);
    L.qc_to = pr__take(&at, 2, qq);
    L.state_bytes = at == PHOTOROD__SIZE_BAD ? PHOTOROD__SIZE_BAD : at - s0;
    L.backup = pr__take(&at, 1, L.state_bytes);
    L.xt = pr__take(&at, nn, v3);
    L.Fnew = pr__take(&at, nn, v3);
    L.lt = pr__take(&at, ns, v3);
    L.Tnew = pr__take(&at, ns, v3);
    L.yb = pr__take(&at, ns, v3);
    L.qt = pr__take(&at, ns, qq);
    L.kt = pr__take(&at, nn, v3);
    L.lb_now = pr__take(&at, nn, v3);
    L.nct = pr__take(&at, pr__size_mul(nn, (size_t)npts), sizeof(pr_real));
    L.qy1 = pr__take(&at, (size_t)npts, sizeof(pr_real));
    L.qy2 = pr__take(&at, (size_t)npts, sizeof(pr_real));
    L.qw = pr__take(&at, (size_t)npts, sizeof(pr_real));
    L.r = pr__take(&at, N, sizeof(pr_real));
    L.ab = pr__take(&at, pr__size_mul(N, ldab), sizeof(pr_real));
    L.ipiv = pr__take(&at, N, sizeof(int));
    L.lu_ext = pr__take(&at, pr__size_mul(2, N), sizeof(int));
    L.ek = pr__take(&at, stability ? pr__size_mul(N, (size_t)(kl + 1)) : 0, sizeof(pr_real));
    L.ew = pr__take(&at, stability ? pr__size_mul(4, N) : 0, sizeof(pr_real));
    L.bB = pr__take(&at, free_body ? pr__size_mul(6, N) : 0, sizeof(pr_real));
    L.total = at;
    return L;
}

/* the scene's cross-section as a pr_section, and the full model's rule */
static pr_section pr__scene_section(const pr_scene *sc)
{
    pr_section sec;
    memset(&sec, 0, sizeof sec);
    switch (sc->section) {
    case PR_SECTION_CIRCLE: sec = pr_section_circle(sc->D / PHOTOROD_R(2)); break;
    case PR_SECTION_RECT: sec = pr_section_rect(sc->thickness, sc->width); break;
    case PR_SECTION_SQUARE: sec = pr_section_rect(sc->thickness, sc->thickness); break;
    default: sec.shape = -1; break; /* invalid: every pr_section_* call refuses it */
    }
    return sec;
}
static pr_section_quad_opts pr__scene_quad_opts(const pr_scene *sc)
{
    pr_section_quad_opts o;
    o.n_skin = sc->quad_skin; o.n_core = sc->quad_core; o.n_theta = sc->quad_theta;
    return o;
}
/* quadrature points per joint the full model carries (0 otherwise) */
static int pr__cis_count(const pr_scene *sc)
{
    pr_section sec = pr__scene_section(sc);
    pr_section_quad_opts o = pr__scene_quad_opts(sc);
    int count = 0;
    if (sc->light_model != PR_LIGHT_FULL) return 0;
    if (pr_section_quad_count(&sec, sc->depth, &o, &count) != PR_OK) return 0;
    return count;
}

/* the bytes of the block, 0 for an invalid scene or one too large for size_t */
PHOTOROD_DEF size_t pr_sim_size(const pr_scene *sc)
{
    size_t total;
    if (!sc || pr_scene_check(sc, 0) != PR_OK) return 0;
    total = pr__layout_for(sc->n, pr__cis_count(sc), sc->stability, sc->free).total;
    return total > PHOTOROD__SIZE_BAD - 16u ? 0 : total + 16; /* + 16: room to align the block */
}

/* The one place that says what each scene.bc holds at each end. A new end
 * condition is a PR_BC_* value, its name in the scene table and a case here. */
static int pr__ends_of_bc(int bc, pr__end end[2])
{
    const pr__end clamped = {1, 1}, pinned = {1, 0}, free_end = {0, 0};
    switch (bc) {
    case PR_BC_CLAMPED_CLAMPED: end[0] = clamped; end[1] = clamped; return PR_OK;
    case PR_BC_CLAMPED_FREE: end[0] = clamped; end[1] = free_end; return PR_OK;
    case PR_BC_FREE_FREE: end[0] = free_end; end[1] = free_end; return PR_OK;
    case PR_BC_CLAMPED_PINNED: end[0] = clamped; end[1] = pinned; return PR_OK;
    default: return PR_ERR_SCENE;
    }
}

/* section properties and the derived constants of PHYSICS.md sections 3, 6 */
static int pr__derive(pr_sim *s)
{
    const pr_scene *sc = &s->sc;
    pr_section sec = pr__scene_section(sc);
    pr_section_props pp;
    pr_real G = sc->E / (PHOTOROD_R(2) * (PHOTOROD_R(1) + sc->nu)), deq, lnr, Bref;
    if (pr_section_properties(&sec, sc->depth, sc->alpha, sc->lambda, &pp) != PR_OK) return PR_ERR_SCENE;
    s->props = pp;
    s->area = pp.area; s->I1 = pp.I1; s->I2 = pp.I2; s->J = pp.J;
    s->gamma1 = pp.gamma1; s->gamma2 = pp.gamma2;
    s->B[0] = sc->E * s->I1; s->B[1] = sc->E * s->I2; s->B[2] = G * s->J;
    s->h = sc->L / (pr_real)s->n;
    s->mline = sc->inertia == PR_INERTIA_NONE ? PHOTOROD_R(0) : sc->rho * s->area;
    if (sc->inertia == PR_INERTIA_FULL) {
        s->jline[0] = sc->rho * s->I1; s->jline[1] = sc->rho * s->I2;
        s->jline[2] = sc->rho * (s->I1 + s->I2);
    } else s->jline[0] = s->jline[1] = s->jline[2] = PHOTOROD_R(0);
    /* resistive-force theory, PHYSICS.md section 6; area-equivalent diameter */
    deq = PHOTOROD_SQRT(PHOTOROD_R(4) * s->area / PHOTOROD_PI);
    if (sc->mu > PHOTOROD_R(0)) {
        lnr = PHOTOROD_LOG(sc->L / deq);
        s->Cn = PHOTOROD_R(4) * PHOTOROD_PI * sc->mu / (lnr + PHOTOROD_R(0.84));
        s->Ct = PHOTOROD_R(2) * PHOTOROD_PI * sc->mu / (lnr - PHOTOROD_R(0.2));
    } else s->Cn = s->Ct = PHOTOROD_R(0);
    /* scales that make the Newton matrix O(1): lengths in L, forces in
     * B/L^2, moments in B/L */
    Bref = s->B[0] < s->B[1] ? s->B[0] : s->B[1];
    s->sF = sc->L * sc->L / Bref;
    s->sT = sc->L / Bref;
    s->sG = PHOTOROD_R(1) / sc->L;
    s->cX = sc->L;
    s->cL = Bref / (sc->L * sc->L);
    s->tol = sc->newton_tol > PHOTOROD_R(0) ? sc->newton_tol : sc->free ? PHOTOROD__TOL_NEWTON_FREE : PHOTOROD__TOL_NEWTON;
    s->creg = PHOTOROD__CREG;
    s->sreg = PHOTOROD__SREG;
    s->rtol = PHOTOROD_R(8) * PHOTOROD_EPS;
    s->adaptive = 0;
    s->wline = sc->rho * s->area;
    s->has_body_forces = sc->gravity_x != PHOTOROD_R(0) || sc->gravity_y != PHOTOROD_R(0) || sc->gravity_z != PHOTOROD_R(0);
    s->sec = sec;
    return pr__ends_of_bc(sc->bc, s->end);
}

/* the reference frame: d1 = e_Y, d2 = e_Z, d3 = e_X (PHYSICS.md section 2),
 * the rotation by 120 degrees about (1,1,1) */
static pr_quat pr__q_reference(void)
{
    pr_quat q;
    q.w = q.x = q.y = q.z = PHOTOROD_R(0.5);
    return q;
}

static void pr__set_straight(pr_sim *s)
{
    int i;
    pr__head *hd = s->hd;
    memset(s->state, 0, s->state_bytes);
    for (i = 0; i <= s->n; i++) s->x[i] = pr_v3(s->h * (pr_real)i, 0, 0);
    for (i = 0; i < s->n; i++) s->q[i] = s->q1[i] = pr__q_reference();
    for (i = 0; i <= s->n; i++) s->x1[i] = s->x[i];
    hd->xc[0] = pr_v3(0, 0, 0);
    hd->xc[1] = pr_v3(s->sc.L, 0, 0);
    hd->qc[0] = hd->qc[1] = pr__q_reference();
    s->xc_to[0] = hd->xc[0]; s->xc_to[1] = hd->xc[1];
    s->qc_to[0] = hd->qc[0]; s->qc_to[1] = hd->qc[1];
}

PHOTOROD_DEF pr_sim *pr_sim_init(void *mem, size_t bytes, const pr_scene *sc, int *err)
{
    pr__layout L;
    unsigned char *base;
    pr_sim *s;
    int e = PR_OK;
    if (!err) err = &e;
    *err = PR_OK;
    if (!mem || !sc) { *err = PR_ERR_ARG; return 0; }
    if (pr_scene_check(sc, 0) != PR_OK) { *err = PR_ERR_SCENE; return 0; }
    /* too large for this machine's size_t (pr_sim_size 0), or a block too small */
    if (pr_sim_size(sc) == 0 || bytes < pr_sim_size(sc)) { *err = PR_ERR_MEMORY; return 0; }
    base = (unsigned char *)mem;
    base += (16u - ((size_t)base & 15u)) & 15u;
    L = pr__layout_for(sc->n, pr__cis_count(sc), sc->stability, sc->free);
    memset(base, 0, L.total);
    s = (pr_sim *)(void *)base;
    s->sc = *sc;
    s->n = sc->n;
    s->N = PR_SEGMENT_UNKNOWNS * sc->n + 3;
    s->kl = s->ku = PR_BAND_WIDTH;
    s->ldab = 2 * s->kl + s->ku + 1;
    if (pr__derive(s) != PR_OK) { *err = PR_ERR_SCENE; return 0; }
#define PHOTOROD__AT(T, off) ((T *)(void *)(base + (off)))
    s->state = base + L.state;
    s->backup = base + L.backup;
    s->state_bytes = L.state_bytes;
    s->hd = PHOTOROD__AT(pr__head, L.state);
    s->x = PHOTOROD__AT(pr_vec3, L.x);   s->v = PHOTOROD__AT(pr_vec3, L.v);
    s->x1 = PHOTOROD__AT(pr_vec3, L.x1); s->v1 = PHOTOROD__AT(pr_vec3, L.v1);
    s->Fnc = PHOTOROD__AT(pr_vec3, L.Fnc); s->kappa0 = PHOTOROD__AT(pr_vec3, L.kappa0);
    s->w = PHOTOROD__AT(pr_vec3, L.w);   s->w1 = PHOTOROD__AT(pr_vec3, L.w1);
    s->lam = PHOTOROD__AT(pr_vec3, L.lam); s->Tnc = PHOTOROD__AT(pr_vec3, L.Tnc);
    s->lam1 = PHOTOROD__AT(pr_vec3, L.lam1);
    s->q = PHOTOROD__AT(pr_quat, L.q);   s->q1 = PHOTOROD__AT(pr_quat, L.q1);
    s->xc_to = PHOTOROD__AT(pr_vec3, L.xc_to); s->qc_to = PHOTOROD__AT(pr_quat, L.qc_to);
    s->xt = PHOTOROD__AT(pr_vec3, L.xt); s->Fnew = PHOTOROD__AT(pr_vec3, L.Fnew);
    s->lt = PHOTOROD__AT(pr_vec3, L.lt); s->Tnew = PHOTOROD__AT(pr_vec3, L.Tnew);
    s->yb = PHOTOROD__AT(pr_vec3, L.yb);
    s->qt = PHOTOROD__AT(pr_quat, L.qt);
    s->lb_prev = PHOTOROD__AT(pr_vec3, L.lb_prev);
    s->nc = PHOTOROD__AT(pr_real, L.nc);
    s->kt = PHOTOROD__AT(pr_vec3, L.kt);
    s->lb_now = PHOTOROD__AT(pr_vec3, L.lb_now);
    s->nct = PHOTOROD__AT(pr_real, L.nct);
    s->qy1 = PHOTOROD__AT(pr_real, L.qy1);
    s->qy2 = PHOTOROD__AT(pr_real, L.qy2);
    s->qw = PHOTOROD__AT(pr_real, L.qw);
    s->npts = pr__cis_count(sc);
    if (s->npts > 0) {
        pr_section_quad_opts o = pr__scene_quad_opts(sc);
        int cnt = 0;
        if (pr_section_quad_points(&s->sec, sc->depth, &o, s->qy1, s->qy2, s->qw, s->npts, &cnt) != PR_OK ||
            cnt != s->npts) { *err = PR_ERR_SCENE; return 0; }
    }
    s->r = PHOTOROD__AT(pr_real, L.r);
    s->ab = PHOTOROD__AT(pr_real, L.ab);
    s->ipiv = PHOTOROD__AT(int, L.ipiv);
    s->lu_ext = PHOTOROD__AT(int, L.lu_ext);
    s->ek = PHOTOROD__AT(pr_real, L.ek);
    s->ew = PHOTOROD__AT(pr_real, L.ew);
    s->bB = PHOTOROD__AT(pr_real, L.bB);
#undef PHOTOROD__AT
    pr__set_straight(s);
    return s;
}

PHOTOROD_DEF pr_sim *pr_sim_create(const pr_scene *sc, int *err)
{
    size_t bytes;
    void *mem;
    pr_sim *s;
    int e = PR_OK;
    if (!err) err = &e;
    if (!sc) { *err = PR_ERR_ARG; return 0; }
    if (pr_scene_check(sc, 0) != PR_OK) { *err = PR_ERR_SCENE; return 0; }
    bytes = pr_sim_size(sc);
    if (bytes == 0) { *err = PR_ERR_MEMORY; return 0; }
    mem = PHOTOROD_MALLOC(bytes);
    if (!mem) { *err = PR_ERR_MEMORY; return 0; }
    s = pr_sim_init(mem, bytes, sc, err);
    if (!s) { PHOTOROD_FREE(mem); return 0; }
    s->heap = 1;
    /* pr_sim_init may have moved the struct up to 15 bytes for alignment */
    s->mem_offset = (int)((unsigned char *)s - (unsigned char *)mem);
    return s;
}

PHOTOROD_DEF void pr_sim_destroy(pr_sim *s)
{
    if (s && s->heap) PHOTOROD_FREE((unsigned char *)s - s->mem_offset);
}

/* ==== the discrete rod: residual and Jacobian ==============================
 * Unknowns, in band order, segment by segment: [x_i (3), theta_i (3),
 * lambda_i (3)] for i = 0..n-1, then x_n (3). theta_i is a BODY-frame
 * rotation increment of the current iterate (q_i <- q_i exp(theta_i / 2)).
 * Rows in the same order: node force balance (or x_i = held position),
 * segment torque balance (body frame), constraint x_{i+1} - x_i - h d3_i.
 * Every coupling is to the neighbouring segment, so the matrix is banded with
 * kl = ku = PR_BAND_WIDTH. Rows and columns are scaled (lengths by L, forces
 * by B/L^2, moments by B/L) so that partial pivoting sees O(1) entries.
 *
 * The residual is a sum of TERMS, each in one function below, each adding
 * its rows and Jacobian blocks (PHYSICS.md section 14 gives the equations):
 *   pr__term_constraints     inextensibility and unshearability, the
 *                            multipliers' forces and torques
 *   pr__term_drag            resistive-force drag (section 6)
 *   pr__term_rot_inertia     rotational inertia (section 3)
 *   pr__term_elastic         bending and twist at the joints (section 3)
 *   pr__term_body_forces     gravity and the pre-stress imperfection
 *   pr__term_trans_inertia   translational inertia (section 3)
 *   pr__term_ends            a held end node: x = its clamp position (section 5)
 * pr__assemble calls them in this order (the order fixes the rounding of the
 * sums, so it is part of the behaviour). Every input a term reads besides the
 * state is in the solve context pr__ctx, an argument. */
#define PHOTOROD__IX(i) (PR_SEGMENT_UNKNOWNS * (i))
#define PHOTOROD__ITH(i) (PR_SEGMENT_UNKNOWNS * (i) + 3)
#define PHOTOROD__ILA(i) (PR_SEGMENT_UNKNOWNS * (i) + 6)

/* One time step of a linear two-step method on every first-order equation
 * y' = f:  a2 y_{n+1} + a1 y_n + a0 y_{n-1} = dt (b2 f_{n+1} + b1 f_n).
 * Static solves set dynamic = 0 (no inertia, no drag, f at the new state). */
/* yb: the frames' step back in the chart, rotvec(q_n* q_{n-1}) per segment,
 * computed once a step (pr__try_step; it does not change while Newton
 * iterates), or NULL: computed where it is read (pr__chart_back) */
typedef struct pr__coef { pr_real a2, a1, a0, b2, b1, dt; int dynamic; const pr_vec3 *yb; } pr__coef;

/* the terms of the residual, as bits of pr__ctx.terms */
enum {
    PR__TERM_CONSTRAINTS = 1, PR__TERM_DRAG = 2, PR__TERM_ROT_INERTIA = 4, PR__TERM_ELASTIC = 8,
    PR__TERM_BODY_FORCES = 16, PR__TERM_TRANS_INERTIA = 32, PR__TERM_ENDS = 64, PR__TERMS_ALL = 127
};

/* The solve context: everything a Newton solve reads besides the state. */
typedef struct pr__ctx {
    pr__coef c;         /* the time-stepping coefficients (static: a2 = b2 = 1) */
    const pr_vec3 *k0;  /* [1/m] spontaneous curvature at the n+1 joint slots */
    pr_vec3 xc[2];      /* [m] where the ends are held in this solve (s = 0, L) */
    pr_quat qc[2];      /* their clamp frames */
    int regularise;     /* the Jacobian-only regularisations (off for the stability analysis) */
    int soft_tension;   /* the constraint compliance everywhere (a retry after a failed solve) */
    pr_real F_imp;      /* [N] pre-stress imperfection at the middle node, +Y */
    int terms;          /* PR__TERM_* bits to assemble (PR__TERMS_ALL) */
    long budget;        /* Newton iterations the public call may spend in all (stats.newton_iters) */
} pr__ctx;

static pr__coef pr__coef_static(void)
{
    pr__coef c;
    c.a2 = c.b2 = PHOTOROD_R(1); c.a1 = c.a0 = c.b1 = c.dt = PHOTOROD_R(0); c.dynamic = 0; c.yb = 0;
    return c;
}

/* euler: backward Euler (first order, L-stable).
 * bdf2: c BDF2 + (1 - c) trapezoid with c = (1 - rho_inf)/(1 + rho_inf): every
 * member is second order; its amplification at infinite stiffness is
 * -(1 - c)/(1 + c) = -rho_inf, so rho_inf sets the damping of unresolved modes
 * (0: BDF2, 1: trapezoid, energy-neutral). BDF2 uses the variable-step
 * coefficients with w = dt / dt_prev; the first step (no history) takes the
 * one-step member (c Euler + (1 - c) trapezoid). */
static pr__coef pr__coef_dynamic(const pr_sim *s, pr_real dt)
{
    pr__coef c;
    pr_real cb = PHOTOROD_R(0), w;
    c.dt = dt; c.dynamic = 1; c.yb = 0;
    if (s->sc.stepper == PR_STEPPER_EULER) cb = PHOTOROD_R(1);
    else if (s->sc.stepper == PR_STEPPER_BDF2)
        cb = (PHOTOROD_R(1) - s->sc.rho_inf) / (PHOTOROD_R(1) + s->sc.rho_inf);
    /* trapezoid part */
    c.a2 = PHOTOROD_R(1) - cb; c.a1 = -(PHOTOROD_R(1) - cb); c.a0 = PHOTOROD_R(0);
    c.b2 = PHOTOROD_R(0.5) * (PHOTOROD_R(1) - cb); c.b1 = c.b2;
    if (s->sc.stepper == PR_STEPPER_BDF2 && s->hd->have_prev) {
        w = dt / s->hd->dt_prev;
        c.a2 += cb * (PHOTOROD_R(1) + PHOTOROD_R(2) * w) / (PHOTOROD_R(1) + w);
        c.a1 += -cb * (PHOTOROD_R(1) + w);
        c.a0 += cb * w * w / (PHOTOROD_R(1) + w);
    } else {
        c.a2 += cb; c.a1 += -cb; /* backward Euler part */
    }
    c.b2 += cb;
    return c;
}

/* A static solve with the ends held at xc, qc, kappa0 as committed, every
 * term and the regularisations on. */
static pr__ctx pr__ctx_static(const pr_sim *s, const pr_vec3 *xc, const pr_quat *qc)
{
    pr__ctx cx;
    cx.c = pr__coef_static();
    cx.k0 = s->kappa0;
    cx.xc[0] = xc[0]; cx.xc[1] = xc[1];
    cx.qc[0] = qc[0]; cx.qc[1] = qc[1];
    cx.regularise = 1;
    cx.soft_tension = 0;
    cx.F_imp = PHOTOROD_R(0);
    cx.terms = PR__TERMS_ALL;
    cx.budget = s->sc.newton_budget;
    return cx;
}

/* velocity at the new time from the positions: the method's x-equation */
static pr_vec3 pr__new_velocity(const pr_sim *s, const pr__coef *c, int i)
{
    pr_vec3 u = pr_v3_add(pr_v3_scale(s->xt[i], c->a2), pr_v3_scale(s->x[i], c->a1));
    if (c->a0 != PHOTOROD_R(0)) u = pr_v3_add(u, pr_v3_scale(s->x1[i], c->a0));
    u = pr_v3_sub(u, pr_v3_scale(s->v[i], c->dt * c->b1));
    return pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
}

/* segment i's frame one step back in the chart of q_n: rotvec(q_n* q_{n-1}) */
static pr_vec3 pr__chart_back(const pr_sim *s, const pr__coef *c, int i)
{
    return c->yb ? c->yb[i] : pr__q_rotvec(pr_q_mul(pr_q_conj(s->q[i]), s->q1[i]));
}

/* The same equation for the frames, in the local chart y = rotation vector
 * from q_n: u = dy/dt at the new time (before the chart's Jacobian). */
static pr_vec3 pr__chart_rate(const pr_sim *s, const pr__coef *c, int i, pr_vec3 y)
{
    pr_vec3 u = pr_v3_scale(y, c->a2);
    if (c->a0 != PHOTOROD_R(0)) u = pr_v3_add(u, pr_v3_scale(pr__chart_back(s, c, i), c->a0));
    u = pr_v3_sub(u, pr_v3_scale(s->w[i], c->dt * c->b1));
    return pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
}

/* body angular velocity at the new time: the chart's rate is
 * dy/dt = Jr(y)^-1 omega, so omega = Jr(y) u with
 * Jr(y) u = u - y x u / 2 + y x (y x u) / 6 (to the order the second-order
 * methods need). */
static pr_vec3 pr__new_omega(const pr_sim *s, const pr__coef *c, int i)
{
    pr_vec3 y = pr__q_rotvec(pr_q_mul(pr_q_conj(s->q[i]), s->qt[i])), u, yu;
    u = pr__chart_rate(s, c, i, y);
    yu = pr_v3_cross(y, u);
    return pr_v3_add(pr_v3_sub(u, pr_v3_scale(yu, PHOTOROD_R(0.5))),
                     pr_v3_scale(pr_v3_cross(y, yu), PHOTOROD_R(1) / PHOTOROD_R(6)));
}

/* d/d theta of the rotational-inertia terms of segment i's torque row,
 * b2 (-w x J w) - (a2/dt) J w, through w = Jr(y) u(y), u = cv y + u0 and the
 * chart y = rotvec(q_n* q): dy/dtheta = Jr(y)^-1 ~ I + [y]/2 + [y]^2/12.
 *   d(Jr u)/dy = cv Jr + [u]/2 - ([y x u] + [y][u]) / 6   (Jr to second order)
 *   d(-w x Jw)/dw = [Jw] - [w] J */
static void pr__rot_inertia_jacobian(const pr_sim *s, const pr__coef *c, int i, pr_vec3 w, const pr_real *Jd,
                                     pr__m3 *out)
{
    pr_vec3 y = pr__q_rotvec(pr_q_mul(pr_q_conj(s->q[i]), s->qt[i])), u;
    pr_real cv = c->a2 / (c->dt * c->b2);
    pr__m3 I, Y, Y2, U, A, C, dfdy, dydth, J;
    pr__m3_diag_to(&I, 1, 1, 1);
    pr__m3_skew_to(&Y, y);
    pr__m3_mul_to(&Y2, &Y, &Y);
    u = pr__chart_rate(s, c, i, y);
    pr__m3_skew_to(&U, u);
    /* Jr = I - Y/2 + Y^2/6 (in A) */
    pr__m3_scale_to(&A, &Y, PHOTOROD_R(-0.5));
    pr__m3_add_to(&A, &I, &A);
    pr__m3_scale_to(&C, &Y2, PHOTOROD_R(1) / PHOTOROD_R(6));
    pr__m3_add_to(&A, &A, &C);
    /* dfdy = cv Jr + U/2 - ([y x u] + Y U)/6 */
    pr__m3_scale_to(&dfdy, &A, cv);
    pr__m3_scale_to(&C, &U, PHOTOROD_R(0.5));
    pr__m3_add_to(&dfdy, &dfdy, &C);
    pr__m3_skew_to(&A, pr_v3_cross(y, u));
    pr__m3_mul_to(&C, &Y, &U);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_scale_to(&A, &A, PHOTOROD_R(-1) / PHOTOROD_R(6));
    pr__m3_add_to(&dfdy, &dfdy, &A);
    /* dydth = I + Y/2 + Y^2/12 */
    pr__m3_scale_to(&A, &Y, PHOTOROD_R(0.5));
    pr__m3_add_to(&dydth, &I, &A);
    pr__m3_scale_to(&C, &Y2, PHOTOROD_R(1) / PHOTOROD_R(12));
    pr__m3_add_to(&dydth, &dydth, &C);
    pr__m3_diag_to(&J, Jd[0], Jd[1], Jd[2]);
    /* dg = [J w] - [w] J (in A) */
    pr__m3_skew_to(&A, pr__v3_mulc(w, Jd));
    pr__m3_skew_to(&C, w);
    pr__m3_mul_to(&U, &C, &J);
    pr__m3_scale_to(&U, &U, -1);
    pr__m3_add_to(&A, &A, &U);
    /* (b2 dg - (a2/dt) J) (dfdy dydth) */
    pr__m3_scale_to(&A, &A, c->b2);
    pr__m3_scale_to(&C, &J, -c->a2 / c->dt);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_mul_to(&C, &dfdy, &dydth);
    pr__m3_mul_to(out, &A, &C);
}

/* entry A(i, j) of the band storage of the Newton matrix, LAPACK layout */
static PHOTOROD__INLINE pr_real *pr__jac_at(pr_sim *s, int i, int j)
{
    return s->ab + ((size_t)(s->kl + s->ku + i - j) + (size_t)j * (size_t)s->ldab);
}
static PHOTOROD__INLINE pr_real pr__jac_get(const pr_sim *s, int i, int j)
{
    return s->ab[(size_t)(s->kl + s->ku + i - j) + (size_t)j * (size_t)s->ldab];
}
static PHOTOROD__INLINE void pr__jadd(pr_sim *s, int row0, int col0, const pr__m3 *M, pr_real scale)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) *pr__jac_at(s, row0 + i, col0 + j) += scale * M->a[i][j];
}
/* the row kind of row r: 0 node force, 1 torque, 2 constraint */
static PHOTOROD__INLINE void pr__rmag(pr_sim *s, int row, pr_real a)
{
    int kind = (row % PR_SEGMENT_UNKNOWNS) / 3;
    if (a > s->rmag[kind]) s->rmag[kind] = a;
}
/* add a term to three residual rows; remember the largest term, whose
 * rounding sets the floor below which the residual is noise */
static PHOTOROD__INLINE void pr__radd(pr_sim *s, int row0, pr_vec3 v, pr_real scale)
{
    pr_real a = PHOTOROD_FABS(scale) * (PHOTOROD_FABS(v.x) + PHOTOROD_FABS(v.y) + PHOTOROD_FABS(v.z));
    s->r[row0] += scale * v.x; s->r[row0 + 1] += scale * v.y; s->r[row0 + 2] += scale * v.z;
    pr__rmag(s, row0, a);
}

/* Bending and twist at one joint (PHYSICS.md section 3): frames qa (lower s)
 * and qb, distance ell, energy ell/2 (kappa - kappa0)^T B (kappa - kappa0) with
 * kappa = (2/ell) Im(qa* qb). Ta, Tb are the torques (body components of each
 * frame, = minus the gradient in the body rotation increments) and Txy their
 * derivatives d T_x / d theta_y. */
typedef struct pr__joint {
    pr_vec3 Ta, Tb, kappa, m;
    pr__m3 Taa, Tab, Tba, Tbb;
    pr_real energy;
} pr__joint;

/* the torque derivatives of a joint: p = qa* qb = (pw, pv), m its moment */
PHOTOROD__NOINLINE static void pr__joint_jacobian(const pr_sim *s, pr_real pw, pr_vec3 pv, pr_vec3 m, pr_real ell, pr__joint *o)
{
    pr__m3 I, S, Sm, Bk, Pa, Pb, Ma, Mb, SmPa, SmPb, A, C;
    pr_vec3 wb = pr_v3_scale(pv, PHOTOROD_R(-0.5)), wa = pr_v3_scale(pv, PHOTOROD_R(0.5));
    pr__m3_diag_to(&I, 1, 1, 1);
    pr__m3_skew_to(&S, pv);
    pr__m3_skew_to(&Sm, m);
    pr__m3_diag_to(&Bk, PHOTOROD_R(2) / ell * s->B[0], PHOTOROD_R(2) / ell * s->B[1], PHOTOROD_R(2) / ell * s->B[2]);
    /* d pv / d theta and d pw / d theta for x = a, b: Pb = (pw I + S)/2,
     * Pa = -(pw I - S)/2 */
    pr__m3_scale_to(&A, &I, pw);
    pr__m3_add_to(&A, &A, &S);
    pr__m3_scale_to(&Pb, &A, PHOTOROD_R(0.5));
    pr__m3_scale_to(&A, &I, pw);
    pr__m3_scale_to(&C, &S, -1);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_scale_to(&Pa, &A, PHOTOROD_R(-0.5));
    /* Mb = (-pw I + S) Bk, Ma = (pw I + S) Bk */
    pr__m3_scale_to(&A, &I, -pw);
    pr__m3_add_to(&A, &A, &S);
    pr__m3_mul_to(&Mb, &A, &Bk);
    pr__m3_scale_to(&A, &I, pw);
    pr__m3_add_to(&A, &A, &S);
    pr__m3_mul_to(&Ma, &A, &Bk);
    pr__m3_mul_to(&SmPa, &Sm, &Pa);
    pr__m3_mul_to(&SmPb, &Sm, &Pb);
    /* Tba = -m wa^T - Sm Pa + Mb Pa, Tbb the same with wb, Pb */
    pr__m3_outer_to(&A, m, wa);
    pr__m3_scale_to(&A, &A, -1);
    pr__m3_scale_to(&C, &SmPa, -1);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_mul_to(&C, &Mb, &Pa);
    pr__m3_add_to(&o->Tba, &A, &C);
    pr__m3_outer_to(&A, m, wb);
    pr__m3_scale_to(&A, &A, -1);
    pr__m3_scale_to(&C, &SmPb, -1);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_mul_to(&C, &Mb, &Pb);
    pr__m3_add_to(&o->Tbb, &A, &C);
    /* Taa = m wa^T - Sm Pa + Ma Pa, Tab the same with wb, Pb */
    pr__m3_outer_to(&A, m, wa);
    pr__m3_scale_to(&C, &SmPa, -1);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_mul_to(&C, &Ma, &Pa);
    pr__m3_add_to(&o->Taa, &A, &C);
    pr__m3_outer_to(&A, m, wb);
    pr__m3_scale_to(&C, &SmPb, -1);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_mul_to(&C, &Ma, &Pb);
    pr__m3_add_to(&o->Tab, &A, &C);
}

static void pr__joint_eval(const pr_sim *s, pr_quat qa, pr_quat qb, pr_real ell, pr_vec3 k0, int jac,
                           pr__joint *o)
{
    pr_quat p = pr_q_mul(pr_q_conj(qa), qb);
    pr_vec3 pv, e, m;
    pr_real pw;
    if (p.w < PHOTOROD_R(0)) { p.w = -p.w; p.x = -p.x; p.y = -p.y; p.z = -p.z; }
    pv = pr_v3(p.x, p.y, p.z); pw = p.w;
    o->kappa = pr_v3_scale(pv, PHOTOROD_R(2) / ell);
    e = pr_v3_sub(o->kappa, k0);
    m = pr__v3_mulc(e, s->B);
    o->m = m;
    o->energy = PHOTOROD_R(0.5) * ell * pr_v3_dot(e, m);
    /* variations: dp from theta_b is p (0, theta_b/2); from theta_a it is
     * (0, -theta_a/2) p, hence the moments -pw m + pv x m on b, pw m + pv x m on a */
    o->Tb = pr_v3_add(pr_v3_scale(m, -pw), pr_v3_cross(pv, m));
    o->Ta = pr_v3_add(pr_v3_scale(m, pw), pr_v3_cross(pv, m));
    if (jac) pr__joint_jacobian(s, pw, pv, m, ell, o);
}

/* Joint slot j (0..n): its frames (ia/ib = segment index, -1 = clamp frame),
 * their distance, and whether it exists: an end whose rotation is not held
 * has no joint (a free or pinned end is moment-free). */
static int pr__joint_slot(const pr_sim *s, const pr_quat *q, const pr_quat *qc, int j, pr_quat *qa, pr_quat *qb, int *ia,
                          int *ib, pr_real *ell)
{
    int n = s->n;
    if (j == 0) {
        if (!s->end[0].rot_fixed) return 0;
        *ia = -1; *qa = qc[0]; *ib = 0; *qb = q[0]; *ell = PHOTOROD_R(0.5) * s->h;
        return 1;
    }
    if (j == n) {
        if (!s->end[1].rot_fixed) return 0;
        *ia = n - 1; *qa = q[n - 1]; *ib = -1; *qb = qc[1]; *ell = PHOTOROD_R(0.5) * s->h;
        return 1;
    }
    *ia = j - 1; *qa = q[j - 1]; *ib = j; *qb = q[j]; *ell = s->h;
    return 1;
}

/* resistive-force drag on a segment moving at vbar with tangent d3,
 * PHYSICS.md section 6: f = -h [Cn (v - (v.d3) d3) + Ct (v.d3) d3] */
static pr_vec3 pr__segment_drag(const pr_sim *s, pr_vec3 vbar, pr_vec3 d3)
{
    pr_real vt = pr_v3_dot(vbar, d3);
    return pr_v3_scale(pr_v3_add(pr_v3_scale(vbar, s->Cn), pr_v3_scale(d3, (s->Ct - s->Cn) * vt)), -s->h);
}

/* node i's position is held (an end whose position is fixed) */
static int pr__node_held(const pr_sim *s, int i)
{
    return (i == 0 && s->end[0].pos_fixed) || (i == s->n && s->end[1].pos_fixed);
}

/* the share of node i in a quantity per length (lumped): h, half at the ends */
static pr_real pr__node_length(const pr_sim *s, int i)
{
    return s->h * ((i == 0 || i == s->n) ? PHOTOROD_R(0.5) : PHOTOROD_R(1));
}
/* node mass: rho A h, half at the ends (0 with inertia none) */
static pr_real pr__node_mass(const pr_sim *s, int i) { return s->mline * pr__node_length(s, i); }

/* Both ends held L apart: an inextensible rod between them is straight and
 * its tension indeterminate (see pr__term_constraints). */
static int pr__taut(const pr_sim *s, const pr__ctx *cx)
{
    return s->end[0].pos_fixed && s->end[1].pos_fixed &&
           pr_v3_norm(pr_v3_sub(cx->xc[1], cx->xc[0])) > s->sc.L * (PHOTOROD_R(1) - PHOTOROD_R(1e-6));
}

/* Inextensibility (PHYSICS.md section 14): the constraint rows
 * x_{i+1} - x_i - h d3(q_i) = 0 and the multiplier lambda_i's pull on both
 * nodes and its torque on the segment. */
PHOTOROD__NOINLINE static void pr__term_constraints(pr_sim *s, const pr__ctx *cx, int jac)
{
    const pr_real h = s->h, b1 = cx->c.b1, b2 = cx->c.b2;
    const pr_vec3 e3 = pr_v3(0, 0, 1);
    pr__m3 E3, I, R, RT, A, C;
    const int taut = pr__taut(s, cx);
    int i, k;
    pr__m3_skew_to(&E3, e3);
    pr__m3_diag_to(&I, 1, 1, 1);
    for (i = 0; i < s->n; i++) {
        const int ix0 = PHOTOROD__IX(i), ith = PHOTOROD__ITH(i), ila = PHOTOROD__ILA(i), ix1 = PHOTOROD__IX(i + 1);
        pr_vec3 d3, lam = s->lt[i], lb;
        R = pr__m3_rot(s->qt[i]);
        pr__m3_T_to(&RT, &R);
        d3 = pr_v3(R.a[0][2], R.a[1][2], R.a[2][2]);
        lb = pr_v3(RT.a[0][0] * lam.x + RT.a[0][1] * lam.y + RT.a[0][2] * lam.z,
                   RT.a[1][0] * lam.x + RT.a[1][1] * lam.y + RT.a[1][2] * lam.z,
                   RT.a[2][0] * lam.x + RT.a[2][1] * lam.y + RT.a[2][2] * lam.z); /* R^T lambda */
        pr__radd(s, ila, pr_v3_sub(pr_v3_sub(s->xt[i + 1], s->xt[i]), pr_v3_scale(d3, h)), s->sG);
        /* the difference of positions of size |x| rounds at eps |x| */
        pr__rmag(s, ila, s->sG * (pr_v3_norm(s->xt[i + 1]) + pr_v3_norm(s->xt[i])));
        /* the multiplier pulls node i along +lambda, node i+1 along -lambda */
        pr__radd(s, ix0, lam, s->sF);
        pr__radd(s, ix1, pr_v3_scale(lam, -1), s->sF);
        /* its torque about the segment centre, body frame: h e3 x (R^T lambda),
         * weighted like the other forces (at n+1 by b2, at n by b1) */
        pr__radd(s, ith, pr_v3_cross(e3, lb), s->sT * h * b2);
        if (b1 != PHOTOROD_R(0))
            pr__radd(s, ith, pr_v3_cross(e3, pr_q_rotate_T(s->q[i], lam)), s->sT * h * b1);
        if (!jac) continue;
        pr__jadd(s, ila, ix1, &I, s->sG * s->cX);
        pr__jadd(s, ila, ix0, &I, -s->sG * s->cX);
        pr__m3_mul_to(&A, &R, &E3);
        pr__jadd(s, ila, ith, &A, s->sG * h);
        /* A straight rod between two clamps has an indeterminate tension
         * (an inextensible rod carries any axial force without moving), a
         * singular Jacobian. A tiny compliance -creg in the JACOBIAN only
         * (never in the residual) picks the smallest change of tension;
         * Newton still converges to the exact constraints. It is used
         * when the clamps hold the rod taut (end-to-end distance L) and
         * on a retry after a failed solve: in a slightly bent rod the
         * tension is determined, but so weakly (near a clamp, behind
         * inertia, or in float) that creg would take over the step. */
        if ((cx->soft_tension || taut) && cx->regularise)
            for (k = 0; k < 3; k++) *pr__jac_at(s, ila + k, ila + k) -= taut ? PHOTOROD_R(1e-3) : s->creg;
        pr__jadd(s, ix0, ila, &I, s->sF * s->cL);
        pr__jadd(s, ix1, ila, &I, -s->sF * s->cL);
        pr__m3_mul_to(&A, &E3, &RT);
        pr__jadd(s, ith, ila, &A, s->sT * h * b2 * s->cL);
        pr__m3_skew_to(&C, lb);
        pr__m3_mul_to(&A, &E3, &C);
        pr__jadd(s, ith, ith, &A, s->sT * h * b2);
        if (b1 != PHOTOROD_R(0)) {
            C = pr__m3_rot(s->q[i]);
            pr__m3_T_to(&R, &C);
            pr__m3_mul_to(&A, &E3, &R);
            pr__jadd(s, ith, ila, &A, s->sT * h * b1 * s->cL);
        }
    }
}

/* the drag's Jacobian blocks for segment i (nodes ix0, ix1, rotation ith) */
static void pr__drag_jacobian(pr_sim *s, const pr__ctx *cx, int i, pr_vec3 vbar, pr_vec3 d3, pr_real cv)
{
    const pr_real h = s->h, b2 = cx->c.b2;
    const int ix0 = PHOTOROD__IX(i), ith = PHOTOROD__ITH(i), ix1 = PHOTOROD__IX(i + 1);
    pr_real vt = pr_v3_dot(vbar, d3);
    pr_real sv = s->sF * s->cX * b2 * cv * PHOTOROD_R(0.25);
    pr__m3 I, RE3, Dv, Dq, A, C;
    pr__m3_diag_to(&I, 1, 1, 1);
    A = pr__m3_rot(s->qt[i]);
    pr__m3_skew_to(&C, pr_v3(0, 0, 1));
    pr__m3_mul_to(&RE3, &A, &C);
    /* Dv = -h (Cn I + (Ct - Cn) d3 d3^T) */
    pr__m3_scale_to(&A, &I, s->Cn);
    pr__m3_outer_to(&C, d3, d3);
    pr__m3_scale_to(&C, &C, s->Ct - s->Cn);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_scale_to(&Dv, &A, -h);
    /* Dq = h (Ct - Cn) (d3 vbar^T + vt I) R [e3]x */
    pr__m3_outer_to(&A, d3, vbar);
    pr__m3_scale_to(&C, &I, vt);
    pr__m3_add_to(&A, &A, &C);
    pr__m3_mul_to(&C, &A, &RE3);
    pr__m3_scale_to(&Dq, &C, h * (s->Ct - s->Cn));
    /* a held node's row belongs to pr__term_ends */
    if (!pr__node_held(s, i)) {
        pr__jadd(s, ix0, ix0, &Dv, sv); pr__jadd(s, ix0, ix1, &Dv, sv);
        pr__jadd(s, ix0, ith, &Dq, s->sF * b2 * PHOTOROD_R(0.5));
    }
    if (!pr__node_held(s, i + 1)) {
        pr__jadd(s, ix1, ix0, &Dv, sv); pr__jadd(s, ix1, ix1, &Dv, sv);
        pr__jadd(s, ix1, ith, &Dq, s->sF * b2 * PHOTOROD_R(0.5));
    }
}

/* Resistive-force drag (PHYSICS.md section 6) on each segment at its mean
 * velocity, half to each node; the node forces Fnew enter the node rows
 * weighted like the other forces (b2 at n+1, b1 at n). Off in vacuum and in
 * static solves. */
PHOTOROD__NOINLINE static void pr__term_drag(pr_sim *s, const pr__ctx *cx, int jac)
{
    const pr__coef *c = &cx->c;
    const pr_real h = s->h, cv = c->dynamic ? c->a2 / (c->dt * c->b2) : PHOTOROD_R(0);
    int i;
    if (!c->dynamic || !(s->Cn > PHOTOROD_R(0))) return;
    for (i = 0; i < s->n; i++) {
        pr_vec3 d3 = pr_q_rotate(s->qt[i], pr_v3(0, 0, 1));
        pr_vec3 vbar = pr_v3_scale(pr_v3_add(pr__new_velocity(s, c, i), pr__new_velocity(s, c, i + 1)),
                                   PHOTOROD_R(0.5));
        pr_vec3 f = pr__segment_drag(s, vbar, d3);
        /* the same rounding of velocities, through the drag */
        pr__rmag(s, PHOTOROD__IX(i), s->sF * c->b2 * h * s->Cn * cv * (pr_v3_norm(s->xt[i]) + h));
        s->Fnew[i] = pr_v3_add(s->Fnew[i], pr_v3_scale(f, PHOTOROD_R(0.5)));
        s->Fnew[i + 1] = pr_v3_add(s->Fnew[i + 1], pr_v3_scale(f, PHOTOROD_R(0.5)));
        if (jac) pr__drag_jacobian(s, cx, i, vbar, d3, cv);
    }
    for (i = 0; i <= s->n; i++) {
        if (pr__node_held(s, i)) continue; /* pr__term_ends owns that row */
        pr__radd(s, PHOTOROD__IX(i), s->Fnew[i], s->sF * c->b2);
        if (c->b1 != PHOTOROD_R(0)) pr__radd(s, PHOTOROD__IX(i), s->Fnc[i], s->sF * c->b1);
    }
}

/* The fiber's drag against spinning about its own axis (PHYSICS.md section
 * 12.1), in free swimmers only: a torque -c_s omega_3 e3 per segment, body
 * components, c_s = 4 pi mu R^2 h (a Stokes cylinder turning about its axis,
 * R the area-equivalent radius). RFT has no such term; between clamps the
 * clamps hold the spin, but a free body can turn the whole fiber about its
 * axis while its shape stands still (the turn mode of section 11), and
 * then nothing else resists. Its Jacobian takes d omega / d theta = cv I
 * (the leading term; Newton only converges a little slower). */
PHOTOROD__NOINLINE static void pr__term_spin_drag(pr_sim *s, const pr__ctx *cx, int jac)
{
    const pr__coef *c = &cx->c;
    pr_real cs, cv;
    int i;
    if (!s->sc.free || !c->dynamic) return;
    cs = PHOTOROD_R(4) * PHOTOROD_PI * s->sc.mu * s->area / PHOTOROD_PI * s->h; /* 4 pi mu R^2 h, R^2 = A / pi */
    cv = c->a2 / (c->dt * c->b2);
    for (i = 0; i < s->n; i++) {
        pr_vec3 wn = pr__new_omega(s, c, i);
        s->Tnew[i].z -= cs * wn.z;
        if (jac) *pr__jac_at(s, PHOTOROD__ITH(i) + 2, PHOTOROD__ITH(i) + 2) -= s->sT * c->b2 * cs * cv;
    }
}

/* Rotational inertia (PHYSICS.md section 3): J omega' = T - omega x J omega
 * in the body frame; the gyroscopic torque joins the elastic ones in Tnew. */
PHOTOROD__NOINLINE static void pr__term_rot_inertia(pr_sim *s, const pr__ctx *cx, int jac)
{
    const pr__coef *c = &cx->c;
    const pr_real cv = c->dynamic ? c->a2 / (c->dt * c->b2) : PHOTOROD_R(0);
    int i, k;
    if (!c->dynamic || !(s->jline[0] > PHOTOROD_R(0))) return;
    for (i = 0; i < s->n; i++) {
        const int ith = PHOTOROD__ITH(i);
        pr_vec3 wn = pr__new_omega(s, c, i), Jw, dJw;
        pr_real Jd[3];
        for (k = 0; k < 3; k++) Jd[k] = s->jline[k] * s->h;
        Jw = pr__v3_mulc(wn, Jd);
        s->Tnew[i] = pr_v3_sub(s->Tnew[i], pr_v3_cross(wn, Jw));
        dJw = pr_v3_add(pr_v3_scale(Jw, c->a2), pr__v3_mulc(pr_v3_scale(s->w[i], c->a1), Jd));
        if (c->a0 != PHOTOROD_R(0)) dJw = pr_v3_add(dJw, pr__v3_mulc(pr_v3_scale(s->w1[i], c->a0), Jd));
        pr__radd(s, ith, dJw, -s->sT / c->dt);
        /* the chart y = rotvec(q_n* q) rounds at eps absolute */
        pr__rmag(s, ith, s->sT * Jd[2] * c->a2 * cv / c->dt);
        if (jac) {
            pr__m3 Jth;
            pr__rot_inertia_jacobian(s, c, i, wn, Jd, &Jth);
            pr__jadd(s, ith, ith, &Jth, s->sT);
        }
    }
}

/* A static solve of a round rod between clamps on the X axis has an exact
 * null mode (PHYSICS.md section 11): turning the buckle about X while each
 * frame turns back about its own tangent changes no curvature magnitude
 * (B1 = B2) and moves no clamp. Its Jacobian is singular; a tiny rotational
 * stiffness -sreg in the Jacobian only keeps Newton steps out of that mode
 * (the residual, and so the solution, is exact). Dynamic steps have inertia
 * or drag there. */
PHOTOROD__NOINLINE static void pr__static_regularisation(pr_sim *s, const pr__ctx *cx)
{
    int i, k;
    if (cx->c.dynamic || !cx->regularise) return;
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) *pr__jac_at(s, PHOTOROD__ITH(i) + k, PHOTOROD__ITH(i) + k) -= s->sreg;
}

/* Bending and twist (PHYSICS.md section 3): m = B (kappa - kappa0) at every
 * joint slot, its torques on the two frames it joins (into Tnew). */
PHOTOROD__NOINLINE static void pr__term_elastic(pr_sim *s, const pr__ctx *cx, int jac)
{
    const pr_real Bmax = s->B[2] > s->B[0] ? s->B[2] : s->B[0], w = s->sT * cx->c.b2;
    int j;
    for (j = 0; j <= s->n; j++) {
        pr_quat qa, qb;
        int ia, ib;
        pr_real ell;
        pr__joint jt;
        if (!pr__joint_slot(s, s->qt, cx->qc, j, &qa, &qb, &ia, &ib, &ell)) continue;
        pr__joint_eval(s, qa, qb, ell, cx->k0[j], jac, &jt);
        if (ia >= 0) s->Tnew[ia] = pr_v3_add(s->Tnew[ia], jt.Ta);
        if (ib >= 0) s->Tnew[ib] = pr_v3_add(s->Tnew[ib], jt.Tb);
        /* rounding floor of the joint moments: they cancel in the sums, and
         * kappa = (2/ell) Im(qa* qb) carries an error eps 2/ell from the
         * product of O(1) quaternion components */
        pr__rmag(s, PHOTOROD__ITH(0), w * (PHOTOROD_FABS(jt.Ta.x) + PHOTOROD_FABS(jt.Ta.y) +
                                          PHOTOROD_FABS(jt.Ta.z) + Bmax * PHOTOROD_R(2) / ell));
        if (!jac) continue;
        if (ia >= 0) pr__jadd(s, PHOTOROD__ITH(ia), PHOTOROD__ITH(ia), &jt.Taa, w);
        if (ia >= 0 && ib >= 0) pr__jadd(s, PHOTOROD__ITH(ia), PHOTOROD__ITH(ib), &jt.Tab, w);
        if (ia >= 0 && ib >= 0) pr__jadd(s, PHOTOROD__ITH(ib), PHOTOROD__ITH(ia), &jt.Tba, w);
        if (ib >= 0) pr__jadd(s, PHOTOROD__ITH(ib), PHOTOROD__ITH(ib), &jt.Tbb, w);
    }
}

/* torque rows: b2 T(n+1) + b1 T(n) of the torques collected in Tnew (elastic,
 * gyroscopic) */
PHOTOROD__NOINLINE static void pr__torque_rows(pr_sim *s, const pr__ctx *cx)
{
    int i;
    for (i = 0; i < s->n; i++) {
        pr__radd(s, PHOTOROD__ITH(i), s->Tnew[i], s->sT * cx->c.b2);
        if (cx->c.b1 != PHOTOROD_R(0)) pr__radd(s, PHOTOROD__ITH(i), s->Tnc[i], s->sT * cx->c.b1);
    }
}

/* The scene's body force on node i [N], the one home of every body force:
 * the node rows, the end reactions and the stability analysis' static
 * multipliers all read it. Uniform gravity g (PHYSICS.md section 15), lumped
 * like the mass: rho A g h, half at the ends. A new body force is a term
 * here (and its flag in pr__derive's has_body_forces). */
static pr_vec3 pr__node_body_force(const pr_sim *s, int i)
{
    pr_vec3 g = pr_v3(s->sc.gravity_x, s->sc.gravity_y, s->sc.gravity_z);
    return pr_v3_scale(g, s->wline * pr__node_length(s, i));
}

/* Body forces on the free nodes: the scene's, constant in time, so the
 * method weights them by b2 + b1 = 1; and in pre-stress the imperfection
 * F_imp along +Y at the middle node (static solves only). */
PHOTOROD__NOINLINE static void pr__term_body_forces(pr_sim *s, const pr__ctx *cx)
{
    int i;
    if (s->has_body_forces)
        for (i = 0; i <= s->n; i++)
            if (!pr__node_held(s, i))
                pr__radd(s, PHOTOROD__IX(i), pr__node_body_force(s, i), s->sF * (cx->c.b2 + cx->c.b1));
    if (!cx->c.dynamic && cx->F_imp != PHOTOROD_R(0))
        pr__radd(s, PHOTOROD__IX(s->n / 2), pr_v3(0, cx->F_imp, 0), s->sF);
}

/* Translational inertia (PHYSICS.md section 3): the node's momentum change
 * -M (a2 v_{n+1} + a1 v_n + a0 v_{n-1}) / dt in its force row. */
PHOTOROD__NOINLINE static void pr__term_trans_inertia(pr_sim *s, const pr__ctx *cx, int jac)
{
    const pr__coef *c = &cx->c;
    const pr_real cv = c->dynamic ? c->a2 / (c->dt * c->b2) : PHOTOROD_R(0);
    int i;
    if (!c->dynamic || !(s->mline > PHOTOROD_R(0))) return;
    for (i = 0; i <= s->n; i++) {
        const int ix = PHOTOROD__IX(i);
        pr_real M = pr__node_mass(s, i);
        if (pr__node_held(s, i)) continue;
        pr_vec3 dp = pr_v3_add(pr_v3_scale(pr__new_velocity(s, c, i), c->a2), pr_v3_scale(s->v[i], c->a1));
        if (c->a0 != PHOTOROD_R(0)) dp = pr_v3_add(dp, pr_v3_scale(s->v1[i], c->a0));
        pr__radd(s, ix, dp, -s->sF * M / c->dt);
        /* v comes from differences of positions of size |x|: the inertia
         * term rounds at eps M |x| cv / dt */
        pr__rmag(s, ix, s->sF * M * c->a2 * cv / c->dt * (pr_v3_norm(s->xt[i]) + s->h));
        if (jac) {
            pr__m3 I;
            pr__m3_diag_to(&I, 1, 1, 1);
            pr__jadd(s, ix, ix, &I, -s->sF * s->cX * M * c->a2 * cv / c->dt);
        }
    }
}

/* A held end (PHYSICS.md section 5): its node row becomes x = clamp position,
 * replacing whatever the other terms put there. */
PHOTOROD__NOINLINE static void pr__term_ends(pr_sim *s, const pr__ctx *cx, int jac)
{
    int e, k, col;
    for (e = 0; e < 2; e++) {
        const int i = e == 0 ? 0 : s->n, ix = PHOTOROD__IX(i);
        const int lo = ix - s->kl < 0 ? 0 : ix - s->kl;
        if (!s->end[e].pos_fixed) continue;
        for (k = 0; k < 3; k++) {
            int hi = ix + k + s->ku > s->N - 1 ? s->N - 1 : ix + k + s->ku;
            if (jac) {
                for (col = lo; col <= hi; col++)
                    if (col >= ix + k - s->kl) *pr__jac_at(s, ix + k, col) = PHOTOROD_R(0);
                *pr__jac_at(s, ix + k, ix + k) = s->sG * s->cX;
            }
            s->r[ix + k] = PHOTOROD_R(0);
        }
        pr__radd(s, ix, pr_v3_sub(s->xt[i], cx->xc[e]), s->sG);
    }
}

/* The residual r (and with jac the Newton matrix ab) of the terms cx->terms
 * at the trial state xt, qt, lt. Fnew and Tnew receive the new drag forces
 * and torques, rmag the largest term per row kind. */
static void pr__assemble(pr_sim *s, const pr__ctx *cx, int jac)
{
    const int t = cx->terms;
    int i;
    memset(s->r, 0, (size_t)s->N * sizeof(pr_real));
    if (jac) memset(s->ab, 0, (size_t)s->N * (size_t)s->ldab * sizeof(pr_real));
    s->rmag[0] = s->rmag[1] = s->rmag[2] = PHOTOROD_R(0);
    for (i = 0; i <= s->n; i++) s->Fnew[i] = pr_v3(0, 0, 0);
    for (i = 0; i < s->n; i++) s->Tnew[i] = pr_v3(0, 0, 0);
    if (t & PR__TERM_CONSTRAINTS) pr__term_constraints(s, cx, jac);
    if (t & PR__TERM_DRAG) { pr__term_drag(s, cx, jac); pr__term_spin_drag(s, cx, jac); }
    if (t & PR__TERM_ROT_INERTIA) pr__term_rot_inertia(s, cx, jac);
    if (jac) pr__static_regularisation(s, cx);
    if (t & PR__TERM_ELASTIC) pr__term_elastic(s, cx, jac);
    pr__torque_rows(s, cx);
    if (t & PR__TERM_BODY_FORCES) pr__term_body_forces(s, cx);
    if (t & PR__TERM_TRANS_INERTIA) pr__term_trans_inertia(s, cx, jac);
    if (t & PR__TERM_ENDS) pr__term_ends(s, cx, jac);
}

/* ==== the free swimmer's body (PHYSICS.md section 12) ======================
 * A rigid body carries both clamps: a bead of radius a whose centre C sits
 * a behind the s = 0 clamp (along that clamp's tangent at the moment the body
 * is set), and a massless, drag-free frame that holds the s = L clamp where
 * the pre-stress left it. Its 6 unknowns (the centre, scaled like the
 * positions, and a body rotation vector of its frame Q, Q <- Q exp(theta/2))
 * border the band: the held-node rows x_e = C + R(Q) p_e and the clamp
 * joints' torques depend on them, and its two balance rows (force, torque
 * about C) on the rod's unknowns near both ends. The step solves the
 * bordered system by block elimination (pr__body_factor, pr__body_solve). */

/* is the body part of this solve: a free scene's dynamic step */
static int pr__body_on(const pr_sim *s, const pr__ctx *cx) { return s->sc.free && cx->c.dynamic; }

static pr_real pr__body_drag_t(const pr_sim *s) { return PHOTOROD_R(6) * PHOTOROD_PI * s->sc.mu * s->sc.bead_radius; }
static pr_real pr__body_drag_r(const pr_sim *s)
{
    pr_real a = s->sc.bead_radius;
    return PHOTOROD_R(8) * PHOTOROD_PI * s->sc.mu * a * a * a;
}

/* the clamps a body at (c, q) holds: positions and frames */
static void pr__body_clamps(const pr_sim *s, pr_vec3 c, pr_quat q, pr_vec3 *xc, pr_quat *qc)
{
    int e;
    for (e = 0; e < 2; e++) {
        xc[e] = pr_v3_add(c, pr_q_rotate(q, s->hd->bp[e]));
        qc[e] = pr_q_normalize(pr_q_mul(q, s->hd->bqc[e]));
    }
}

/* Set the body on the clamps where they are (after the pre-stress): the
 * bead centre a behind the s = 0 clamp along its tangent, the body frame
 * the identity, at rest. */
static void pr__body_init(pr_sim *s)
{
    pr__head *hd = s->hd;
    pr_quat one;
    int e;
    one.w = PHOTOROD_R(1); one.x = one.y = one.z = PHOTOROD_R(0);
    hd->bc = hd->bc1 = hd->xc[0];
    hd->bcb = pr_v3_scale(pr_q_rotate(hd->qc[0], pr_v3(0, 0, 1)), -s->sc.bead_radius);
    hd->bc0 = pr_v3_add(hd->bc, hd->bcb);
    hd->bq = hd->bq1 = one;
    hd->bv = hd->bw = hd->bF = hd->bT = hd->bM = pr_v3(0, 0, 0);
    for (e = 0; e < 2; e++) { hd->bp[e] = pr_v3_sub(hd->xc[e], hd->bc); hd->bqc[e] = hd->qc[e]; }
    hd->body_set = 1;
}

/* the bead centre of a body at (c, q) */
static pr_vec3 pr__body_centre(const pr_sim *s, pr_vec3 c, pr_quat q) { return pr_v3_add(c, pr_q_rotate(q, s->hd->bcb)); }

/* the reference point's velocity at the new time: the method's x-equation (as pr__new_velocity) */
static pr_vec3 pr__body_velocity(const pr_sim *s, const pr__coef *c)
{
    const pr__head *hd = s->hd;
    pr_vec3 u = pr_v3_add(pr_v3_scale(s->btc, c->a2), pr_v3_scale(hd->bc, c->a1));
    if (c->a0 != PHOTOROD_R(0)) u = pr_v3_add(u, pr_v3_scale(hd->bc1, c->a0));
    u = pr_v3_sub(u, pr_v3_scale(hd->bv, c->dt * c->b1));
    return pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
}

/* the body's angular velocity at the new time, body components: the chart
 * of PHYSICS.md section 14.3 (as pr__new_omega) */
static pr_vec3 pr__body_omega(const pr_sim *s, const pr__coef *c)
{
    const pr__head *hd = s->hd;
    pr_vec3 y = pr_q_rotvec(pr_q_mul(pr_q_conj(hd->bq), s->btq)), u, yu;
    u = pr_v3_scale(y, c->a2);
    if (c->a0 != PHOTOROD_R(0)) u = pr_v3_add(u, pr_v3_scale(pr_q_rotvec(pr_q_mul(pr_q_conj(hd->bq), hd->bq1)), c->a0));
    u = pr_v3_sub(u, pr_v3_scale(hd->bw, c->dt * c->b1));
    u = pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
    yu = pr_v3_cross(y, u);
    return pr_v3_add(pr_v3_sub(u, pr_v3_scale(yu, PHOTOROD_R(0.5))),
                     pr_v3_scale(pr_v3_cross(y, yu), PHOTOROD_R(1) / PHOTOROD_R(6)));
}

/* What one end passes to the body at the trial state: the end node's load
 * F, the clamp joint's moment M on the clamp frame (lab), the joint's torque
 * on the end segment (its body components: what the body's rotation changes
 * in the rod rows), the arm from the bead centre to the end node. */
typedef struct pr__body_end { pr_vec3 F, M, Tseg, arm; pr_real mag; } pr__body_end;

/* What the body rows read at the trial state (xt, qt, lt, btc, btq). */
typedef struct pr__body_eval {
    pr_vec3 xc[2];    /* [m] the clamps the trial body holds */
    pr_quat qc[2];    /* their frames */
    pr_vec3 C;        /* [m] the bead centre */
    pr__body_end end[2];
    pr_vec3 F, T;     /* the body's force balance and torque balance about C [N], [N m] (lab) */
    pr_vec3 M;        /* the clamp joints' moment on the body (lab), new state */
    pr_vec3 Fb, Tb;   /* the bead's drag force and torque, new state */
    pr_real magF, magT; /* the largest terms of F and T (rounding floors) */
} pr__body_eval;

/* The force end node i (0 or n) passes to the body: its multiplier, its
 * share of the drag (b2 new + b1 old, as in a node row), its weight, minus
 * its momentum change (the held node moves with the body). */
static pr_vec3 pr__body_node_load(const pr_sim *s, const pr__ctx *cx, int i, pr_real *mag)
{
    const pr__coef *c = &cx->c;
    const int seg = i == 0 ? 0 : s->n - 1;
    pr_vec3 d3 = pr_q_rotate(s->qt[seg], pr_v3(0, 0, 1)), f, lam;
    pr_vec3 vbar = pr_v3_scale(pr_v3_add(pr__new_velocity(s, c, seg), pr__new_velocity(s, c, seg + 1)), PHOTOROD_R(0.5));
    f = pr_v3_scale(pr__segment_drag(s, vbar, d3), PHOTOROD_R(0.5) * c->b2);
    if (c->b1 != PHOTOROD_R(0)) f = pr_v3_add(f, pr_v3_scale(s->Fnc[i], c->b1));
    lam = i == 0 ? s->lt[0] : pr_v3_scale(s->lt[s->n - 1], -1);
    *mag = pr_v3_norm(lam) + pr_v3_norm(f);
    f = pr_v3_add(f, lam);
    if (s->has_body_forces) f = pr_v3_add(f, pr__node_body_force(s, i));
    if (s->mline > PHOTOROD_R(0)) {
        pr_real M = pr__node_mass(s, i);
        pr_vec3 dp = pr_v3_add(pr_v3_scale(pr__new_velocity(s, c, i), c->a2), pr_v3_scale(s->v[i], c->a1));
        if (c->a0 != PHOTOROD_R(0)) dp = pr_v3_add(dp, pr_v3_scale(s->v1[i], c->a0));
        f = pr_v3_sub(f, pr_v3_scale(dp, M / c->dt));
    }
    return f;
}

/* end e (0: s = 0, 1: s = L) of the trial state, the clamps and centre in o;
 * the clamp joint only with joint (a change of positions or multipliers
 * leaves it as it was) */
static void pr__body_end_at(const pr_sim *s, const pr__ctx *cx, int e, const pr__body_eval *o, pr__body_end *d, int joint)
{
    const int n = s->n, i = e == 0 ? 0 : n;
    pr__joint jt;
    d->F = pr__body_node_load(s, cx, i, &d->mag);
    d->arm = pr_v3_sub(pr_v3_sub(s->xt[i], s->btc), pr_v3_sub(o->C, s->btc)); /* from the centre, short differences first */
    if (!joint) return;
    if (e == 0) {
        pr__joint_eval(s, o->qc[0], s->qt[0], PHOTOROD_R(0.5) * s->h, cx->k0[0], 0, &jt);
        d->M = pr_q_rotate(o->qc[0], jt.Ta); d->Tseg = jt.Tb;
    } else {
        pr__joint_eval(s, s->qt[n - 1], o->qc[1], PHOTOROD_R(0.5) * s->h, cx->k0[n], 0, &jt);
        d->M = pr_q_rotate(o->qc[1], jt.Tb); d->Tseg = jt.Ta;
    }
}

/* The body's balance from its two ends and the bead (PHYSICS.md section 12):
 *   F = F_0 + F_n + b2 F_bead + b1 F_bead(t) + F_ext = 0,
 *   T = (x_0 - C) x F_0 + (x_n - C) x F_n + b2 (M + T_bead) + b1 (M + T_bead)(t) + T_ext = 0,
 * F_e the end nodes' loads, M the clamp joints' moment on the clamp frames,
 * F_bead = -6 pi mu a V, T_bead = -8 pi mu a^3 Omega. */
static void pr__body_balance(const pr_sim *s, const pr__ctx *cx, pr__body_eval *o)
{
    const pr__coef *c = &cx->c;
    const pr__head *hd = s->hd;
    const pr__body_end *d0 = &o->end[0], *dn = &o->end[1];
    o->M = pr_v3_add(d0->M, dn->M);
    o->F = pr_v3_add(pr_v3_add(d0->F, dn->F), pr_v3_add(pr_v3_scale(o->Fb, c->b2), s->bFext));
    o->T = pr_v3_add(pr_v3_cross(d0->arm, d0->F), pr_v3_cross(dn->arm, dn->F));
    o->T = pr_v3_add(o->T, pr_v3_add(pr_v3_scale(pr_v3_add(o->M, o->Tb), c->b2), s->bText));
    if (c->b1 != PHOTOROD_R(0)) {
        o->F = pr_v3_add(o->F, pr_v3_scale(hd->bF, c->b1));
        o->T = pr_v3_add(o->T, pr_v3_scale(pr_v3_add(hd->bM, hd->bT), c->b1));
    }
    o->magF = d0->mag + dn->mag + pr_v3_norm(o->Fb) + pr_v3_norm(s->bFext);
    o->magT = pr_v3_norm(d0->arm) * d0->mag + pr_v3_norm(dn->arm) * dn->mag + pr_v3_norm(o->M) + pr_v3_norm(o->Tb) +
              pr_v3_norm(s->bText) + s->B[0] * PHOTOROD_R(4) / s->h;
}

/* everything the body rows read, at the trial state */
PHOTOROD__NOINLINE static void pr__body_eval_at(const pr_sim *s, const pr__ctx *cx, pr__body_eval *o)
{
    const pr__coef *c = &cx->c;
    pr_vec3 V, W;
    pr__body_clamps(s, s->btc, s->btq, o->xc, o->qc);
    W = pr_q_rotate(s->btq, pr__body_omega(s, c));
    o->C = pr__body_centre(s, s->btc, s->btq);
    V = pr_v3_add(pr__body_velocity(s, c), pr_v3_cross(W, pr_v3_sub(o->C, s->btc))); /* the centre's */
    o->Fb = pr_v3_scale(V, -pr__body_drag_t(s));
    o->Tb = pr_v3_scale(W, -pr__body_drag_r(s));
    pr__body_end_at(s, cx, 0, o, &o->end[0], 1);
    pr__body_end_at(s, cx, 1, o, &o->end[1], 1);
    pr__body_balance(s, cx, o);
}

/* the body rows' residual (scaled: force rows like node rows, torque rows
 * like torque rows) into br, their rounding floors into rmag */
static void pr__body_residual(pr_sim *s, const pr__body_eval *o)
{
    s->br[0] = s->sF * o->F.x; s->br[1] = s->sF * o->F.y; s->br[2] = s->sF * o->F.z;
    s->br[3] = s->sT * o->T.x; s->br[4] = s->sT * o->T.y; s->br[5] = s->sT * o->T.z;
    if (s->sF * o->magF > s->rmag[0]) s->rmag[0] = s->sF * o->magF;
    if (s->sT * o->magT > s->rmag[1]) s->rmag[1] = s->sT * o->magT;
}

/* the rod columns the body rows reach, each once, in increasing order */
static void pr__body_columns(pr_sim *s)
{
    const int n = s->n;
    const int lo[4] = {PHOTOROD__IX(0), PHOTOROD__IX(1), PHOTOROD__IX(n - 1), PHOTOROD__IX(n)};
    const int len[4] = {9, 3, 9, 3};
    int r, k;
    s->bCn = 0;
    for (r = 0; r < 4; r++)
        for (k = lo[r]; k < lo[r] + len[r]; k++)
            if (s->bCn == 0 || k > s->bCc[s->bCn - 1]) s->bCc[s->bCn++] = k;
}

/* Move the trial state along scaled unknown `col` by d (col < N: a rod
 * unknown; N + k: the body's k-th), the Newton's sign convention. */
static void pr__body_nudge(pr_sim *s, int col, pr_real d)
{
    int kind, comp;
    pr_real v[3] = {0, 0, 0};
    if (col >= s->N) {
        comp = (col - s->N) % 3;
        v[comp] = d;
        if (col - s->N < 3) s->btc = pr_v3_add(s->btc, pr_v3_scale(pr_v3(v[0], v[1], v[2]), s->cX));
        else s->btq = pr_q_update(s->btq, pr_v3(v[0], v[1], v[2]));
        return;
    }
    kind = (col % PR_SEGMENT_UNKNOWNS) / 3;
    comp = col % 3;
    v[comp] = d;
    if (kind == 0) s->xt[col / PR_SEGMENT_UNKNOWNS] = pr_v3_add(s->xt[col / PR_SEGMENT_UNKNOWNS], pr_v3_scale(pr_v3(v[0], v[1], v[2]), s->cX));
    else if (kind == 1) s->qt[col / PR_SEGMENT_UNKNOWNS] = pr_q_update(s->qt[col / PR_SEGMENT_UNKNOWNS], pr_v3(v[0], v[1], v[2]));
    else s->lt[col / PR_SEGMENT_UNKNOWNS] = pr_v3_add(s->lt[col / PR_SEGMENT_UNKNOWNS], pr_v3_scale(pr_v3(v[0], v[1], v[2]), s->cL));
}

/* The bordered Jacobian (Jacobian only: the residual is exact). The
 * held-node rows in the body columns are exact: x_e - C - R(Q) p_e has the
 * derivatives -I (centre) and R(Q) [p_e]x (rotation). Everything else the
 * body touches is a few local terms (two segments' drag, two joints, the
 * bead), differentiated by forward differences of pr__body_eval_at column
 * by column (step sqrt(eps) in the scaled unknowns): O(1) work, no O(n). */
PHOTOROD__NOINLINE static void pr__body_jacobian(pr_sim *s, const pr__ctx *cx, const pr__body_eval *o0)
{
    const int N = s->N, n = s->n;
    const pr_real d = PHOTOROD_SQRT(PHOTOROD_EPS), w = s->sT * cx->c.b2;
    pr__m3 R, P, RP;
    int e, k, m, col;
    memset(s->bB, 0, (size_t)N * 6u * sizeof(pr_real));
    R = pr__m3_rot(s->btq);
    for (e = 0; e < 2; e++) {
        const int ix = PHOTOROD__IX(e == 0 ? 0 : n);
        pr__m3_skew_to(&P, s->hd->bp[e]);
        pr__m3_mul_to(&RP, &R, &P);
        for (k = 0; k < 3; k++) {
            s->bB[(size_t)k * (size_t)N + (size_t)(ix + k)] = -s->sG * s->cX;
            for (m = 0; m < 3; m++) s->bB[(size_t)(3 + m) * (size_t)N + (size_t)(ix + k)] = s->sG * RP.a[k][m];
        }
    }
    pr__body_columns(s);
    for (col = 0; col < s->bCn + 6; col++) {
        const int u = col < s->bCn ? s->bCc[col] : N + col - s->bCn;
        const int seg = u < N ? u / PR_SEGMENT_UNKNOWNS : 0, kind = u < N ? (u % PR_SEGMENT_UNKNOWNS) / 3 : 0;
        pr_vec3 x0 = u < N && seg <= n ? s->xt[seg] : s->btc, l0 = pr_v3(0, 0, 0);
        pr_quat q0 = u < N && seg < n ? s->qt[seg] : s->btq;
        pr_vec3 c0 = s->btc;
        pr_quat b0 = s->btq;
        pr__body_eval o = *o0;
        pr_real g[12];
        if (u < N && kind == 2) l0 = s->lt[seg];
        pr__body_nudge(s, u, d);
        if (u >= N) pr__body_eval_at(s, cx, &o); /* the body moves the clamps: everything */
        else {  /* a rod unknown near one end (near both for n = 2): only that end's terms */
            if (u < PHOTOROD__IX(2)) pr__body_end_at(s, cx, 0, &o, &o.end[0], kind == 1);
            if (u >= PHOTOROD__IX(n - 1)) pr__body_end_at(s, cx, 1, &o, &o.end[1], kind == 1);
            pr__body_balance(s, cx, &o);
        }
        /* restore exactly (not by subtracting: no drift) */
        if (u >= N) { s->btc = c0; s->btq = b0; }
        else if (kind == 0) s->xt[seg] = x0;
        else if (kind == 1) s->qt[seg] = q0;
        else s->lt[seg] = l0;
        g[0] = s->sF * (o.F.x - o0->F.x); g[1] = s->sF * (o.F.y - o0->F.y); g[2] = s->sF * (o.F.z - o0->F.z);
        g[3] = s->sT * (o.T.x - o0->T.x); g[4] = s->sT * (o.T.y - o0->T.y); g[5] = s->sT * (o.T.z - o0->T.z);
        g[6] = w * (o.end[0].Tseg.x - o0->end[0].Tseg.x); g[7] = w * (o.end[0].Tseg.y - o0->end[0].Tseg.y);
        g[8] = w * (o.end[0].Tseg.z - o0->end[0].Tseg.z); g[9] = w * (o.end[1].Tseg.x - o0->end[1].Tseg.x);
        g[10] = w * (o.end[1].Tseg.y - o0->end[1].Tseg.y); g[11] = w * (o.end[1].Tseg.z - o0->end[1].Tseg.z);
        for (k = 0; k < 12; k++) g[k] /= d;
        if (u < N) { for (k = 0; k < 6; k++) s->bCv[k][col] = g[k]; continue; }
        for (k = 0; k < 6; k++) s->bS[k][u - N] = g[k];
        /* the body's rotation turns the clamp frames: the clamp joints' torques on the end segments */
        if (u - N >= 3)
            for (k = 0; k < 3; k++) {
                s->bB[(size_t)(u - N) * (size_t)N + (size_t)(PHOTOROD__ITH(0) + k)] += g[6 + k];
                s->bB[(size_t)(u - N) * (size_t)N + (size_t)(PHOTOROD__ITH(n - 1) + k)] += g[9 + k];
            }
    }
}

/* The body's part of one assembly: the clamps where the trial body holds
 * them (into *cb, the context the rod terms read), after the rod's terms
 * the body rows, and with jac their Jacobian. */
static void pr__body_clamps_of_trial(const pr_sim *s, pr__ctx *cb)
{
    pr__body_clamps(s, s->btc, s->btq, cb->xc, cb->qc);
}
PHOTOROD__NOINLINE static void pr__body_rows(pr_sim *s, const pr__ctx *cb, int jac)
{
    pr__body_eval o;
    pr__body_eval_at(s, cb, &o);
    pr__body_residual(s, &o);
    if (jac) pr__body_jacobian(s, cb, &o);
}

/* The Newton system's assembly: the rod's terms, bordered by the body's rows
 * and columns in a free dynamic step (not inlined: the context's copy and
 * the body's work stay off the stack of a clamped scene's step, whose peak
 * the microcontroller build bounds). */
PHOTOROD__NOINLINE static void pr__assemble_bordered(pr_sim *s, const pr__ctx *cx, int jac)
{
    pr__ctx cb = *cx;
    pr__body_clamps_of_trial(s, &cb);
    pr__assemble(s, &cb, jac);
    pr__body_rows(s, &cb, jac);
}
static void pr__assemble_system(pr_sim *s, const pr__ctx *cx, int jac)
{
    if (pr__body_on(s, cx)) pr__assemble_bordered(s, cx, jac);
    else pr__assemble(s, cx, jac);
}

/* 6 x 6 LU with partial pivoting in place; PR_ERR_SINGULAR on a zero pivot */
static int pr__dense6_factor(pr_real a[6][6], int *piv)
{
    int j, i, k;
    for (j = 0; j < 6; j++) {
        int p = j;
        for (i = j + 1; i < 6; i++)
            if (PHOTOROD_FABS(a[i][j]) > PHOTOROD_FABS(a[p][j])) p = i;
        piv[j] = p;
        if (!(a[p][j] != PHOTOROD_R(0)) || !pr__finite(a[p][j])) return PR_ERR_SINGULAR;
        if (p != j)
            for (k = 0; k < 6; k++) { pr_real t = a[j][k]; a[j][k] = a[p][k]; a[p][k] = t; }
        for (i = j + 1; i < 6; i++) {
            a[i][j] /= a[j][j];
            for (k = j + 1; k < 6; k++) a[i][k] -= a[i][j] * a[j][k];
        }
    }
    return PR_OK;
}
static void pr__dense6_solve(pr_real a[6][6], const int *piv, pr_real *b)
{
    int i, k;
    for (i = 0; i < 6; i++) {
        pr_real t = b[piv[i]]; b[piv[i]] = b[i]; b[i] = t;
        for (k = 0; k < i; k++) b[i] -= a[i][k] * b[k];
    }
    for (i = 5; i >= 0; i--) {
        for (k = i + 1; k < 6; k++) b[i] -= a[i][k] * b[k];
        b[i] /= a[i][i];
    }
}

/* Block elimination of the bordered system [A B; C D] (PHYSICS.md section
 * 12.3), after A's band LU (the Newton's own, checked, with its extents):
 * Z = A^-1 B (six band solves, into bB) and the Schur complement
 * S = D - C Z (6 x 6, factored). O(n). */
PHOTOROD__NOINLINE static int pr__body_factor(pr_sim *s)
{
    int j, k, m;
    for (k = 0; k < 6; k++)
        pr__band_solve_one(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->lu_ext, s->bB + (size_t)k * (size_t)s->N);
    for (j = 0; j < 6; j++)
        for (k = 0; k < 6; k++)
            for (m = 0; m < s->bCn; m++) s->bS[j][k] -= s->bCv[j][m] * s->bB[(size_t)k * (size_t)s->N + (size_t)s->bCc[m]];
    return pr__dense6_factor(s->bS, s->bpiv);
}

/* the bordered solve: r, br (the residuals) become the corrections
 * z - Z y and y = S^-1 (br - C z), z = A^-1 r */
PHOTOROD__NOINLINE static int pr__body_solve(pr_sim *s)
{
    int j, m, k;
    pr__band_solve_one(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->lu_ext, s->r);
    for (j = 0; j < 6; j++)
        for (m = 0; m < s->bCn; m++) s->br[j] -= s->bCv[j][m] * s->r[s->bCc[m]];
    pr__dense6_solve(s->bS, s->bpiv, s->br);
    for (k = 0; k < 6; k++)
        for (j = 0; j < s->N; j++) s->r[j] -= s->bB[(size_t)k * (size_t)s->N + (size_t)j] * s->br[k];
    return PR_OK;
}

/* Inside the error control the Newton factorisation pivots by threshold
 * (pr__band_pivot): a swap only where the diagonal is below a tenth of the
 * largest candidate, as UMFPACK's default. Fewer swaps keep U's rows
 * shorter, so the elimination updates fewer entries; how many fewer depends
 * on the rod and the step (PHYSICS.md 17). (The substitutions' work follows
 * the factors' extents, pr__band_solve_one.) Fixed steps keep partial
 * pivoting, so their results stay the same bits. */
#define PHOTOROD__PIVOT_THRESHOLD PHOTOROD_R(0.1)

/* The linear algebra of one Newton iteration (factor unless a chord step,
 * then solve): the band alone, or bordered by the body. */
static int pr__newton_solve(pr_sim *s, const pr__ctx *cx, int factor)
{
    int rc;
    if (factor) {
        s->factorisations++;
        rc = pr__band_factor_checked(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0),
                                     s->adaptive ? PHOTOROD__PIVOT_THRESHOLD : PHOTOROD_R(1), s->lu_ext);
        if (rc != PR_OK) return rc;
        if (pr__body_on(s, cx) && (rc = pr__body_factor(s)) != PR_OK) return rc;
    }
    if (pr__body_on(s, cx)) return pr__body_solve(s);
    pr__band_solve_one(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->lu_ext, s->r);
    return PR_OK;
}

/* the body rows' residual in the Newton's stopping test (rows of kind 0, 1) */
static void pr__body_residual_max(const pr_sim *s, const pr__ctx *cx, pr_real *rmax, pr_real *worst)
{
    int k;
    if (!pr__body_on(s, cx)) return;
    for (k = 0; k < 6; k++) {
        pr_real a = PHOTOROD_FABS(s->br[k]);
        if (a > rmax[k / 3]) rmax[k / 3] = a;
        if (a > *worst) *worst = a;
    }
}

/* The symmetric KKT form of the static Newton matrix just assembled, entry
 * (i, j) (|i - j| <= PR_BAND_WIDTH), for the stability analysis (PHYSICS.md
 * section 14): minus the symmetric part of the primal block (the Hessian
 * of the Lagrangian), the constraint rows as they are, zero between
 * multipliers; a held node's unknowns decouple (identity). */
static pr_real pr__kkt_entry(const pr_sim *s, int i, int j)
{
    int ki = (i % PR_SEGMENT_UNKNOWNS) / 3, kj = (j % PR_SEGMENT_UNKNOWNS) / 3;
    if ((ki == 0 && pr__node_held(s, i / PR_SEGMENT_UNKNOWNS)) || (kj == 0 && pr__node_held(s, j / PR_SEGMENT_UNKNOWNS)))
        return i == j ? PHOTOROD_R(1) : PHOTOROD_R(0);
    if (ki == 2 && kj == 2) return PHOTOROD_R(0);
    if (ki == 2) return pr__jac_get(s, i, j);
    if (kj == 2) return pr__jac_get(s, j, i);
    return -PHOTOROD_R(0.5) * (pr__jac_get(s, i, j) + pr__jac_get(s, j, i));
}

/* ==== light and photochemistry (PHYSICS.md section 4) =====================
 * Splitting: each step first advances the spontaneous curvature EXPLICITLY
 * over [t, t + dt] from the frames at t, exactly for its linear relaxation,
 * then the mechanics IMPLICITLY with the new kappa0. The light a joint sees in
 * its body frame, l(t) = Lambda (e_L . d1, e_L . d2), is taken linear in time
 * over the step, extrapolated from the last two steps, and the time profile at
 * the step's midpoint; with that forcing the linear law
 *   tau kappa0' = -(kappa0 - kappa_in) + F(t),  F = (gamma1 l2, -gamma2 l1, 0)
 * has the closed-form step (E = exp(-dt/tau), F linear with slope F'):
 *   kappa0 <- kappa_in + (kappa0 - kappa_in) E + F(t) (1 - E) + F' (dt - tau (1 - E)),
 * unconditionally stable, exact for light that changes linearly, second
 * order in dt overall (the first step, with no history, is first order). */
PHOTOROD_DEF pr_vec3 pr_light_direction(const pr_scene *sc)
{
    if (!sc) return pr_v3(0, 0, 0);
    return pr_v3(PHOTOROD_COS(sc->psi1), PHOTOROD_SIN(sc->psi1) * PHOTOROD_COS(sc->psi2),
                 PHOTOROD_SIN(sc->psi1) * PHOTOROD_SIN(sc->psi2));
}

PHOTOROD_DEF pr_vec3 pr_light_direction_at(const pr_scene *sc, pr_real t)
{
    pr_real p1, p2;
    if (!sc) return pr_v3(0, 0, 0);
    if (sc->schedule[PR_SCHEDULE_PSI1].count == 0 && sc->schedule[PR_SCHEDULE_PSI2].count == 0)
        return pr_light_direction(sc);
    p1 = pr_schedule_value(sc, PR_SCHEDULE_PSI1, t);
    p2 = pr_schedule_value(sc, PR_SCHEDULE_PSI2, t);
    return pr_v3(PHOTOROD_COS(p1), PHOTOROD_SIN(p1) * PHOTOROD_COS(p2), PHOTOROD_SIN(p1) * PHOTOROD_SIN(p2));
}

PHOTOROD_DEF pr_real pr_light_factor(const pr_scene *sc, pr_real t, pr_real s)
{
    pr_real g = PHOTOROD_R(1), tau_on;
    if (!sc || sc->light_model == PR_LIGHT_OFF) return PHOTOROD_R(0);
    tau_on = t - sc->light_t_on;
    if (tau_on < PHOTOROD_R(0)) return PHOTOROD_R(0);
    if (sc->light_duration > PHOTOROD_R(0) && tau_on >= sc->light_duration) return PHOTOROD_R(0);
    if (sc->light_ramp > PHOTOROD_R(0) && tau_on < sc->light_ramp) g = tau_on / sc->light_ramp;
    if (sc->pulse_period > PHOTOROD_R(0)) {
        pr_real ph = tau_on / sc->pulse_period;
        ph -= PHOTOROD_FLOOR(ph); /* no conversion to an integer: ph may exceed any long */
        if (ph >= sc->pulse_duty) return PHOTOROD_R(0);
    }
    if (sc->spot_width > PHOTOROD_R(0) &&
        PHOTOROD_FABS(s / sc->L - sc->spot_center) > PHOTOROD_R(0.5) * sc->spot_width)
        return PHOTOROD_R(0);
    return g;
}

PHOTOROD_DEF int pr_sim_section(const pr_sim *s, pr_section *sec, pr_section_props *props, pr_vec3 *stiffness)
{
    if (!s) return PR_ERR_ARG;
    if (sec) *sec = s->sec;
    if (props) *props = s->props;
    if (stiffness) *stiffness = pr_v3(s->B[0], s->B[1], s->B[2]);
    return PR_OK;
}

PHOTOROD_DEF int pr_photo_gamma(const pr_sim *s, pr_real *gamma1, pr_real *gamma2)
{
    if (!s) return PR_ERR_ARG;
    if (gamma1) *gamma1 = s->gamma1;
    if (gamma2) *gamma2 = s->gamma2;
    return PR_OK;
}

/* arc length of joint slot j: interior joints at j h, clamp half-joints at
 * the middle of their half segment */
static pr_real pr__joint_s(const pr_sim *s, int j)
{
    if (j == 0) return PHOTOROD_R(0.25) * s->h;
    if (j == s->n) return s->sc.L - PHOTOROD_R(0.25) * s->h;
    return (pr_real)j * s->h;
}

/* body frame at a joint: the geodesic midpoint of its two frames, which for
 * unit quaternions in one hemisphere is their normalised sum */
static pr_quat pr__joint_frame(pr_quat qa, pr_quat qb)
{
    pr_quat m;
    pr_real sg = qa.w * qb.w + qa.x * qb.x + qa.y * qb.y + qa.z * qb.z < PHOTOROD_R(0) ? PHOTOROD_R(-1) : PHOTOROD_R(1);
    m.w = qa.w + sg * qb.w; m.x = qa.x + sg * qb.x; m.y = qa.y + sg * qb.y; m.z = qa.z + sg * qb.z;
    return pr_q_normalize(m);
}

/* full model, one quadrature point: tau n' = -n + alpha Lambda(y) (linear) or
 * tau n' = alpha Lambda (1 - n) - n (saturating), Lambda(y) going linearly
 * from L0 to L1 over the step (linear law, exact) or held at the mean
 * (saturating law, exact for constant light) */
static pr_real pr__cis_relax(const pr_sim *s, pr_real n, pr_real L0, pr_real L1, pr_real dt)
{
    pr_real a = s->sc.alpha, tau = s->sc.tau;
    if (s->sc.kinetics == PR_KINETICS_LINEAR) {
        pr_real E = PHOTOROD_EXP(-dt / tau), one_m_E = -PHOTOROD_EXPM1(-dt / tau);
        return n * E + a * L0 * one_m_E + a * (L1 - L0) / dt * (dt - tau * one_m_E);
    } else {
        pr_real aL = a * PHOTOROD_R(0.5) * (L0 + L1), rate = (PHOTOROD_R(1) + aL) / tau;
        pr_real neq = aL / (PHOTOROD_R(1) + aL);
        return neq + (n - neq) * PHOTOROD_EXP(-rate * dt);
    }
}

/* kappa0 from the cis fraction by quadrature:
 * kappa0_1 = -(lambda/I1) int n y2 dA, kappa0_2 = (lambda/I2) int n y1 dA */
static pr_vec3 pr__kappa0_from_cis(const pr_sim *s, const pr_real *n)
{
    pr_real m1 = PHOTOROD_R(0), m2 = PHOTOROD_R(0);
    int k;
    for (k = 0; k < s->npts; k++) { m1 += s->qw[k] * n[k] * s->qy2[k]; m2 += s->qw[k] * n[k] * s->qy1[k]; }
    return pr_v3(-s->sc.lambda / s->I1 * m1, s->sc.lambda / s->I2 * m2, 0);
}

/* The light a joint sees over the step (PHYSICS.md section 4.2): per unit
 * intensity l0 = (e_L . d1, e_L . d2) in its body frame at t, l1 the same
 * extrapolated to t + dt from the last step, and g the intensity at the
 * step's midpoint (time profile and spot). Returns 0 for a slot without a
 * joint (an end that holds no frame: nothing to bend). */
typedef struct pr__body_light {
    pr_vec3 l0, l1, lm; /* lm: l a step back (the quadratic forcing only) */
    pr_real g;
} pr__body_light;

static int pr__joint_light(const pr_sim *s, int j, pr_vec3 eL, pr_real tmid, pr_real dt, pr__body_light *bl)
{
    pr_quat qa, qb;
    int ia, ib;
    pr_real ell;
    pr_vec3 eb;
    if (!pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell)) return 0;
    eb = pr_q_rotate_T(pr__joint_frame(qa, qb), eL);
    bl->g = pr_light_factor(&s->sc, tmid, pr__joint_s(s, j)) * pr_schedule_value(&s->sc, PR_SCHEDULE_INTENSITY, tmid);
    bl->l0 = pr_v3(eb.x, eb.y, 0);
    bl->l1 = bl->l0;
    if (s->hd->have_light && s->hd->dt_prev > PHOTOROD_R(0))
        bl->l1 = pr_v3_add(bl->l0, pr_v3_scale(pr_v3_sub(bl->l0, s->lb_prev[j]), dt / s->hd->dt_prev));
    return 1;
}

/* J = int_0^h s (s - h) e^{-(h - s)/tau} ds / tau = tau^2 ((2 + x)(1 - e^-x) - 2x),
 * x = h/tau: the weight of the quadratic part of the forcing (PHYSICS.md
 * section 17). Below x = 1 by its series, sum_{m >= 3} (-1)^m (m - 2) x^m / m!
 * (-h^3 / (6 tau) to leading order), where the closed form cancels. */
static pr_real pr__quadratic_weight(pr_real h, pr_real tau)
{
    pr_real x = h / tau, term, sum = PHOTOROD_R(0);
    int m;
    if (x >= PHOTOROD_R(1))
        return tau * tau * ((PHOTOROD_R(2) + x) * -PHOTOROD_EXPM1(-x) - PHOTOROD_R(2) * x);
    term = x * x / PHOTOROD_R(2); /* x^m / m! at m = 2 */
    for (m = 3; m <= 22; m++) {
        term *= -x / (pr_real)m; /* (-1)^m x^m / m! */
        sum += (pr_real)(m - 2) * term;
    }
    return tau * tau * sum;
}

/* Reduced model, one joint: the exact step of
 * tau kappa0' = -(kappa0 - kappa_in) + F, F = Gamma c Lambda linear over
 * the step, c = (e_L.d2, -e_L.d1, 0) (kappa_in = 0; the twist is kept).
 * With Jq != 0 (inside the error control, PHYSICS.md section 17) F is the
 * quadratic through F(t - h1) (from lm), F(t) and F(t + dt): the linear
 * part plus b s (s - dt), b its second divided difference, which adds b Jq. */
static pr_vec3 pr__photo_reduced(const pr_sim *s, int j, const pr__body_light *bl, pr_real dt, pr_real E,
                                 pr_real one_m_E, pr_real Jq)
{
    pr_vec3 F0 = pr_v3(s->gamma1 * bl->g * bl->l0.y, -s->gamma2 * bl->g * bl->l0.x, 0);
    pr_vec3 F1 = pr_v3(s->gamma1 * bl->g * bl->l1.y, -s->gamma2 * bl->g * bl->l1.x, 0);
    pr_vec3 k = pr_v3_scale(s->kappa0[j], E);
    k = pr_v3_add(k, pr_v3_scale(F0, one_m_E));
    k = pr_v3_add(k, pr_v3_scale(pr_v3_sub(F1, F0), (dt - s->sc.tau * one_m_E) / dt));
    if (Jq != PHOTOROD_R(0)) {
        pr_real h1 = s->hd->dt_prev;
        pr_vec3 Fm = pr_v3(s->gamma1 * bl->g * bl->lm.y, -s->gamma2 * bl->g * bl->lm.x, 0);
        pr_vec3 b = pr_v3_scale(pr_v3_sub(pr_v3_scale(pr_v3_sub(F1, F0), PHOTOROD_R(1) / dt),
                                          pr_v3_scale(pr_v3_sub(F0, Fm), PHOTOROD_R(1) / h1)),
                                PHOTOROD_R(1) / (dt + h1));
        k = pr_v3_add(k, pr_v3_scale(b, Jq));
    }
    k.z = s->kappa0[j].z;
    return k;
}

/* Full model, one joint: the cis fraction at every quadrature point from its
 * local intensity at both ends of the step, then kappa0 by quadrature */
static pr_vec3 pr__photo_full(pr_sim *s, int j, const pr__body_light *bl, pr_real dt)
{
    const pr_real *n0 = s->nc + (size_t)j * (size_t)s->npts;
    pr_real *n1 = s->nct + (size_t)j * (size_t)s->npts, d = s->sc.depth;
    pr_vec3 k0;
    int k;
    for (k = 0; k < s->npts; k++) {
        pr_real L0 = pr__section_intensity_at(&s->sec, d, s->qy1[k], s->qy2[k], bl->g * bl->l0.x, bl->g * bl->l0.y);
        pr_real L1 = pr__section_intensity_at(&s->sec, d, s->qy1[k], s->qy2[k], bl->g * bl->l1.x, bl->g * bl->l1.y);
        n1[k] = pr__cis_relax(s, n0[k], L0, L1, dt);
    }
    k0 = pr__kappa0_from_cis(s, n1);
    k0.z = s->kappa0[j].z;
    return k0;
}

/* Inside the error control (PHYSICS.md section 17) the light at the step's
 * end, l1, is read on the frames Newton starts from: the quadratic
 * predictor's (pr__predict_motion_quadratic), which miss the step's result
 * by O(h^3), where the linear extrapolation of l from the last two steps
 * misses it by O(h^2). Not for the free swimmer (its clamps are the body's). */
static int pr__light_on_predictor(const pr_sim *s, const pr__ctx *cx)
{
    return s->adaptive && s->hd->have_prev && s->hd->dt_prev > PHOTOROD_R(0) && !pr__body_on(s, cx);
}

/* the body light of joint j on the frames q (clamp frames qc) for the light
 * direction eL: (e_L . d1, e_L . d2, 0) in the joint's body frame */
static pr_vec3 pr__joint_light_on(const pr_sim *s, const pr_quat *q, const pr_quat *qc, int j, pr_vec3 eL)
{
    pr_quat qa, qb;
    int ia, ib;
    pr_real ell;
    pr_vec3 eb;
    if (!pr__joint_slot(s, q, qc, j, &qa, &qb, &ia, &ib, &ell)) return pr_v3(0, 0, 0);
    eb = pr_q_rotate_T(pr__joint_frame(qa, qb), eL);
    return pr_v3(eb.x, eb.y, 0);
}

/* the explicit half of the splitting: kt (and nct) at t + dt from the
 * committed state at t; lb_now gets the body light l(t) of each joint.
 * The end light l1 is read on the predictor's frames (the trial state,
 * clamps cx->qc) inside the error control, else extrapolated. */
PHOTOROD__NOINLINE static void pr__photo_predict(pr_sim *s, const pr__ctx *cx, pr_real dt)
{
    const pr_scene *sc = &s->sc;
    pr_vec3 eL = pr_light_direction_at(sc, s->hd->t); /* the light of l(t), section 4.5 */
    int on_pred = pr__light_on_predictor(s, cx);
    pr_vec3 eL1 = on_pred ? pr_light_direction_at(sc, s->hd->t + dt) : eL;
    pr_real tmid = s->hd->t + PHOTOROD_R(0.5) * dt;
    pr_real E = PHOTOROD_EXP(-dt / sc->tau), one_m_E = -PHOTOROD_EXPM1(-dt / sc->tau);
    /* the quadratic forcing: the reduced law with the predictor's l1 and a history */
    int quad = on_pred && s->hd->have_light && sc->light_model == PR_LIGHT_REDUCED;
    pr_real Jq = quad ? pr__quadratic_weight(dt, sc->tau) : PHOTOROD_R(0);
    int j;
    for (j = 0; j <= s->n; j++) {
        pr__body_light bl;
        s->kt[j] = s->kappa0[j];
        if (sc->light_model == PR_LIGHT_OFF) continue;
        if (!pr__joint_light(s, j, eL, tmid, dt, &bl)) { s->lb_now[j] = pr_v3(0, 0, 0); continue; }
        s->lb_now[j] = bl.l0;
        if (on_pred) bl.l1 = pr__joint_light_on(s, s->qt, cx->qc, j, eL1);
        bl.lm = s->lb_prev[j];
        switch (sc->light_model) {
        case PR_LIGHT_REDUCED: s->kt[j] = pr__photo_reduced(s, j, &bl, dt, E, one_m_E, Jq); break;
        case PR_LIGHT_FULL: s->kt[j] = pr__photo_full(s, j, &bl, dt); break;
        default: break; /* unreachable: pr_scene_check allows no other value */
        }
    }
}

/* accept the photochemistry of a step */
PHOTOROD__NOINLINE static void pr__photo_commit(pr_sim *s)
{
    if (s->sc.light_model == PR_LIGHT_OFF) return;
    memcpy(s->kappa0, s->kt, (size_t)(s->n + 1) * sizeof(pr_vec3));
    memcpy(s->lb_prev, s->lb_now, (size_t)(s->n + 1) * sizeof(pr_vec3));
    if (s->npts > 0) memcpy(s->nc, s->nct, (size_t)(s->n + 1) * (size_t)s->npts * sizeof(pr_real));
    s->hd->have_light = 1;
}

PHOTOROD_DEF int pr_cis_points(const pr_sim *s) { return s ? s->npts : 0; }
PHOTOROD_DEF int pr_cis_fraction(const pr_sim *s, int j, pr_real *nc)
{
    if (!s || !nc || j < 0 || j > s->n || s->npts == 0) return PR_ERR_ARG;
    memcpy(nc, s->nc + (size_t)j * (size_t)s->npts, (size_t)s->npts * sizeof(pr_real));
    return PR_OK;
}

/* ==== Newton on the banded system ========================================= */
static void pr__trial_from_state(pr_sim *s)
{
    memcpy(s->xt, s->x, (size_t)(s->n + 1) * sizeof(pr_vec3));
    memcpy(s->qt, s->q, (size_t)s->n * sizeof(pr_quat));
    memcpy(s->lt, s->lam, (size_t)s->n * sizeof(pr_vec3));
    s->btc = s->hd->bc; s->btq = s->hd->bq; /* the free swimmer's body, if any */
}

/* apply the scaled Newton correction -r (r holds the solution of J d = r;
 * br the body's, when it is part of the solve) */
static int pr__apply_update(pr_sim *s, const pr__ctx *cx, pr_real *step_out)
{
    int i, k;
    pr_real step = PHOTOROD_R(0), rot = PHOTOROD_R(0), damp = PHOTOROD_R(1);
    const pr_real rot_max = PHOTOROD_R(0.5); /* [rad] largest rotation per iteration */
    for (k = 0; k < s->N; k++) {
        pr_real a = PHOTOROD_FABS(s->r[k]);
        if (!pr__finite(s->r[k])) return PR_ERR_NONFINITE;
        if (a > step) step = a;
    }
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) {
            pr_real a = PHOTOROD_FABS(s->r[PHOTOROD__ITH(i) + k]);
            if (a > rot) rot = a;
        }
    if (pr__body_on(s, cx))
        for (k = 0; k < 6; k++) {
            pr_real a = PHOTOROD_FABS(s->br[k]);
            if (!pr__finite(s->br[k])) return PR_ERR_NONFINITE;
            if (a > step) step = a;
            if (k >= 3 && a > rot) rot = a;
        }
    /* a guard for the first iterations of a large load step: never rotate a
     * frame by more than rot_max at once (scaling keeps the direction) */
    if (rot > rot_max) damp = rot_max / rot;
    if (pr__body_on(s, cx)) {
        const pr_real *d = s->br;
        s->btc = pr_v3_sub(s->btc, pr_v3_scale(pr_v3(d[0], d[1], d[2]), damp * s->cX));
        s->btq = pr_q_update(s->btq, pr_v3(-damp * d[3], -damp * d[4], -damp * d[5]));
    }
    for (i = 0; i <= s->n; i++) {
        const pr_real *d = s->r + PHOTOROD__IX(i);
        s->xt[i] = pr_v3_sub(s->xt[i], pr_v3_scale(pr_v3(d[0], d[1], d[2]), damp * s->cX));
    }
    for (i = 0; i < s->n; i++) {
        const pr_real *d = s->r + PHOTOROD__ITH(i), *l = s->r + PHOTOROD__ILA(i);
        s->qt[i] = pr__q_update(s->qt[i], pr_v3(-damp * d[0], -damp * d[1], -damp * d[2]));
        s->lt[i] = pr_v3_sub(s->lt[i], pr_v3_scale(pr_v3(l[0], l[1], l[2]), damp * s->cL));
    }
    *step_out = step * damp;
    return damp < PHOTOROD_R(1) ? 1 : PR_OK;
}

/* The turn about the clamp axis a: nodes turn about a, each frame by a about
 * the lab axis and back about its own tangent, the forces turn with the
 * nodes. It moves no clamp when both clamps lie on the axis with tangents
 * along it; with null_only it is also required to be the static null mode of
 * a round rod (see pr__assemble): B1 = B2 and no spontaneous bending.
 * Returns 1 and fills u (scaled unknowns) if so. */
static int pr__turn_mode(pr_sim *s, const pr__ctx *cx, pr_real *u, int null_only)
{
    pr_vec3 a = pr_v3_sub(cx->xc[1], cx->xc[0]), e3 = pr_v3(0, 0, 1);
    pr_real na = pr_v3_norm(a);
    int i, j, e;
    if (!s->end[0].pos_fixed || !s->end[1].pos_fixed || !(na > PHOTOROD_R(0))) return 0;
    if (null_only && s->B[0] != s->B[1]) return 0;
    a = pr_v3_scale(a, PHOTOROD_R(1) / na);
    for (e = 0; e < 2; e++) /* a held frame must be carried into itself */
        if (s->end[e].rot_fixed &&
            pr_v3_norm(pr_v3_cross(pr_q_rotate(cx->qc[e], e3), a)) > PHOTOROD_R(1e3) * PHOTOROD_EPS) return 0;
    for (j = 0; null_only && j <= s->n; j++)
        if (cx->k0[j].x != PHOTOROD_R(0) || cx->k0[j].y != PHOTOROD_R(0)) return 0;
    for (i = 0; i <= s->n; i++) {
        pr_vec3 dx = pr_v3_scale(pr_v3_cross(a, pr_v3_sub(s->xt[i], cx->xc[0])), PHOTOROD_R(1) / s->cX);
        u[PHOTOROD__IX(i)] = dx.x; u[PHOTOROD__IX(i) + 1] = dx.y; u[PHOTOROD__IX(i) + 2] = dx.z;
        if (i == s->n) break;
        {
            pr_vec3 th = pr_v3_sub(pr_q_rotate_T(s->qt[i], a), e3);
            pr_vec3 dl = pr_v3_scale(pr_v3_cross(a, s->lt[i]), PHOTOROD_R(1) / s->cL);
            u[PHOTOROD__ITH(i)] = th.x; u[PHOTOROD__ITH(i) + 1] = th.y; u[PHOTOROD__ITH(i) + 2] = th.z;
            u[PHOTOROD__ILA(i)] = dl.x; u[PHOTOROD__ILA(i) + 1] = dl.y; u[PHOTOROD__ILA(i) + 2] = dl.z;
        }
    }
    return 1;
}

static int pr__null_mode(pr_sim *s, const pr__ctx *cx, pr_real *u) { return pr__turn_mode(s, cx, u, 1); }

/* remove the null-mode part of a static Newton step (r holds the step):
 * rounding noise alone would move the solution along it */
static void pr__project_out_null_mode(pr_sim *s, const pr__ctx *cx)
{
    pr_real *u = s->ab; /* the factors are no longer needed: reuse their storage */
    pr_real uu = PHOTOROD_R(0), ur = PHOTOROD_R(0);
    int k;
    if (!pr__null_mode(s, cx, u)) return;
    for (k = 0; k < s->N; k++) { uu += u[k] * u[k]; ur += u[k] * s->r[k]; }
    if (uu > PHOTOROD_R(0))
        for (k = 0; k < s->N; k++) s->r[k] -= ur / uu * u[k];
}

/* Newton's iteration. In dynamic steps, once a step has shrunk below 1e-2
 * (scaled), the next iterations keep the factorised Jacobian and only
 * re-evaluate the residual (a chord iteration): linear convergence, but at
 * the cost of an assembly and a solve; a chord step that does not at least
 * halve the last one refactorises. Static solves always refactorise. */
/* The factors' fingerprint: the U diagonal weighted by 1..N, a sum that any
 * other use of the band storage (an equilibrium, a stability analysis, a
 * scratch vector) changes. */
static pr_real pr__lu_fingerprint(const pr_sim *s)
{
    pr_real sum = PHOTOROD_R(0);
    int j;
    for (j = 0; j < s->N; j++) sum += (pr_real)(j + 1) * s->ab[(size_t)(s->kl + s->ku) + (size_t)j * (size_t)s->ldab];
    return sum;
}

/* Inside the error control (PHYSICS.md section 17) a step's Newton starts
 * with chord steps on the factors of the last step's (a modified Newton,
 * as CVODE does), while each update is below 0.3 of the one before; else
 * it refactorises. Measured on the Fig. 2 scene, n = 24: 0.8 instead of
 * 2.2 factorisations per step, 5.9 instead of 3.1 iterations (3.7 with the
 * multipliers' predictor and relative stop below). */
#define PHOTOROD__CHORD_RATE PHOTOROD_R(0.3)
static int pr__lu_reusable(pr_sim *s, const pr__ctx *cx)
{
    int ok = s->adaptive && cx->c.dynamic && !pr__body_on(s, cx) && s->lu_kept &&
             pr__lu_fingerprint(s) == s->lu_print;
    s->lu_kept = 0;
    return ok;
}

/* Newton converged: inside the error control its factors are kept for the
 * next step, if the band holds them (factored: not a Jacobian assembled
 * since) */
static int pr__newton_done(pr_sim *s, const pr__ctx *cx, int factored)
{
    if (factored && s->adaptive && cx->c.dynamic && !pr__body_on(s, cx)) {
        s->lu_kept = 1;
        s->lu_print = pr__lu_fingerprint(s);
    }
    return PR_OK;
}

/* Inside the error control the multipliers converge relative to their size,
 * in the spirit of CVODE's weights atol + rtol |y|, with one weight for the
 * whole rod: their scaled update counts divided by the largest scaled
 * multiplier (when above 1). The tension is tens of its scale cL on the
 * Fig. 2 scene, so an absolute rtol/10 held it to 1e-6 of itself, two or
 * three chord steps after the positions and frames had converged
 * (PHYSICS.md section 17). Not on a step much shorter than the one before
 * (one that lands on a target): the next step, many times longer, carries
 * its error on amplified by about h / (2 h_short) through the two-step
 * formula, and the relative stop then cost 9% of the midpoint's
 * displacement with output slivers of 1e-5 s (measured, Fig. 2 scene). */
static pr_real pr__multiplier_weight(const pr_sim *s)
{
    pr_real m = PHOTOROD_R(0);
    int i;
    for (i = 0; i < s->n; i++) {
        pr_real a = PHOTOROD_FABS(s->lt[i].x), b = PHOTOROD_FABS(s->lt[i].y), c = PHOTOROD_FABS(s->lt[i].z);
        a = a > b ? a : b;
        a = a > c ? a : c;
        if (a > m) m = a;
    }
    m /= s->cL;
    return m > PHOTOROD_R(1) ? PHOTOROD_R(1) / m : PHOTOROD_R(1);
}

/* the largest scaled update of the last solve, the multipliers' rows times
 * wl (the body's rows, if any, as they are) */
static pr_real pr__update_size(const pr_sim *s, const pr__ctx *cx, pr_real wl)
{
    pr_real m = PHOTOROD_R(0);
    int k;
    for (k = 0; k < s->N; k++) {
        pr_real a = PHOTOROD_FABS(s->r[k]);
        if ((k % PR_SEGMENT_UNKNOWNS) >= 6) a *= wl;
        if (a > m) m = a;
    }
    if (pr__body_on(s, cx))
        for (k = 0; k < 6; k++)
            if (PHOTOROD_FABS(s->br[k]) > m) m = PHOTOROD_FABS(s->br[k]);
    return m;
}

/* Inside the error control Newton gives up early on a step it is not
 * converging on: after PHOTOROD__GIVE_UP updates the residual must have
 * fallen to PHOTOROD__GIVE_UP_DROP of its first value. The controller then
 * retries a quarter of the step, which costs less than the 2 x newton_max
 * iterations (with the soft-tension retry) the fixed steps spend before
 * they split (measured, Fig. 5B scene at rtol 0.1: 50 iterations per failed
 * step; PHYSICS.md section 17). */
#define PHOTOROD__GIVE_UP 6
#define PHOTOROD__GIVE_UP_DROP PHOTOROD_R(0.1)

static int pr__newton(pr_sim *s, const pr__ctx *cx, int *iters)
{
    const pr__coef *c = &cx->c;
    int it, rc, reuse = pr__lu_reusable(s, cx), have_lu = reuse, chord;
    pr_real step = PHOTOROD_R(1), last = PHOTOROD_R(0), last_step = PHOTOROD_R(1), first = PHOTOROD_R(0);
    pr_real wl = s->adaptive && PHOTOROD_R(1.5) * c->dt >= s->hd->dt_prev ? pr__multiplier_weight(s) : PHOTOROD_R(1);
    *iters = 0;
    for (it = 0; it < s->sc.newton_max; it++) {
        pr_real rmax[3], worst = PHOTOROD_R(0);
        int k, noise;
        /* the work of one pr_step is bounded, however it sub-steps */
        if (s->st.newton_iters >= cx->budget) return PR_ERR_BUDGET;
        chord = c->dynamic && have_lu && (reuse || last_step < PHOTOROD_R(1e-2));
        pr__assemble_system(s, cx, !chord);
        rmax[0] = rmax[1] = rmax[2] = PHOTOROD_R(0);
        for (k = 0; k < s->N; k++) {
            pr_real a = PHOTOROD_FABS(s->r[k]);
            if (!pr__finite(a)) return PR_ERR_NONFINITE;
            if (a > rmax[(k % PR_SEGMENT_UNKNOWNS) / 3]) rmax[(k % PR_SEGMENT_UNKNOWNS) / 3] = a;
            if (a > worst) worst = a;
        }
        pr__body_residual_max(s, cx, rmax, &worst);
        /* Converged at rounding level: each kind of row is a sum of terms no
         * larger than rmag[kind], so a residual below eps rmag is certainly
         * rounding noise; one below rtol rmag (a few eps: the bound is
         * pessimistic) counts as noise once Newton stops reducing it. */
        noise = 1;
        for (k = 0; k < 3; k++)
            if (rmax[k] > s->rtol * s->rmag[k]) noise = 0;
        PHOTOROD_TRACE_NEWTON(it, worst, s->rmag[0] + s->rmag[1] + s->rmag[2], s->tol);
        if (noise && it > 0 && worst > PHOTOROD_R(0.5) * last) return pr__newton_done(s, cx, chord);
        for (k = 0; k < 3; k++)
            if (rmax[k] > PHOTOROD_EPS * s->rmag[k]) noise = 0;
        if (noise) return pr__newton_done(s, cx, chord);
        if (it == 0) first = worst;
        else if (s->adaptive && it >= PHOTOROD__GIVE_UP && worst > PHOTOROD__GIVE_UP_DROP * first) return PR_ERR_NEWTON;
        last = worst;
        /* threshold 0: the scaled system has legitimately tiny pivots (the
         * tension behind a large inertia block); a truly singular one shows
         * up as a step Newton cannot use */
        *iters = it + 1;
        s->st.newton_iters++;
        s->st.total_newton++;
        rc = pr__newton_solve(s, cx, !chord);
        if (rc != PR_OK) return rc;
        have_lu = 1;
        if (!c->dynamic && cx->F_imp == PHOTOROD_R(0)) pr__project_out_null_mode(s, cx);
        rc = pr__apply_update(s, cx, &step);
        PHOTOROD_TRACE_NEWTON(-1, step, PHOTOROD_R(0), s->tol);
        if (rc < 0) return rc;
        if (rc == PR_OK && (s->adaptive ? pr__update_size(s, cx, wl) : step) < s->tol) return pr__newton_done(s, cx, 1);
        /* a chord step that did not halve the last (on the last step's
         * factors: that did not shrink to 0.3 of it): refactorise next time */
        if (chord && reuse && it > 0 && step > PHOTOROD__CHORD_RATE * last_step) have_lu = reuse = 0;
        else if (chord && !reuse && step > PHOTOROD_R(0.5) * last_step) have_lu = 0;
        last_step = rc == PR_OK ? step : PHOTOROD_R(1);
    }
    return PR_ERR_NEWTON;
}

/* The clamp motion of one pr_step: the ends move from where they were at its
 * start (xc0, qc0) to their targets xc_to, qc_to (pr_set_clamp). */
typedef struct pr__span { pr_vec3 xc0[2]; pr_quat qc0[2]; pr_real T; } pr__span;

/* the ends at fraction f of the pr_step into cx: positions linear, frames
 * along the geodesic qs exp(f log(qs* qe)) */
PHOTOROD__NOINLINE static void pr__clamps_at(const pr_sim *s, const pr__span *sp, pr_real f, pr__ctx *cx)
{
    int e;
    for (e = 0; e < 2; e++) {
        pr_vec3 lg = pr_q_log(pr_q_mul(pr_q_conj(sp->qc0[e]), s->qc_to[e]));
        cx->xc[e] = pr_v3_add(sp->xc0[e], pr_v3_scale(pr_v3_sub(s->xc_to[e], sp->xc0[e]), f));
        cx->qc[e] = pr_q_normalize(pr_q_mul(sp->qc0[e], pr_q_exp(pr_v3_scale(lg, f))));
    }
}

/* the bead (PHYSICS.md section 6): V = -F / C_b, trapezoidal in time; a
 * free swimmer's bead is its body's centre (section 12) */
static void pr__bead_advance(pr_sim *s, pr_real dt)
{
    pr_vec3 F0 = pr_v3(0, 0, 0), F1 = pr_v3(0, 0, 0);
    pr_real Cb = pr_bead_drag(&s->sc);
    int i;
    if (s->sc.free) { s->hd->bead = pr_v3_sub(pr__body_centre(s, s->hd->bc, s->hd->bq), s->hd->bc0); return; }
    for (i = 0; i <= s->n; i++) { F0 = pr_v3_add(F0, s->Fnc[i]); F1 = pr_v3_add(F1, s->Fnew[i]); }
    if (Cb > PHOTOROD_R(0))
        s->hd->bead = pr_v3_sub(s->hd->bead, pr_v3_scale(pr_v3_add(F0, F1), PHOTOROD_R(0.5) * dt / Cb));
}

/* The time as a compensated sum (Neumaier's, renormalised every step): t is
 * the sum of all the steps rounded once, t_c the rest, so k steps of dt give
 * fl(k dt) in either precision (a loop `while (pr_time(sim) < t_end)` takes
 * t_end / dt steps) instead of drifting by k rounding errors (4e-5 relative
 * in float over 6000 steps). Needs IEEE arithmetic as written (no
 * -ffast-math). */
static void pr__time_add(pr__head *hd, pr_real dt)
{
    pr_real sum = hd->t + dt, e;
    e = PHOTOROD_FABS(hd->t) >= PHOTOROD_FABS(dt) ? (hd->t - sum) + dt : (dt - sum) + hd->t; /* sum + e = t + dt */
    e += hd->t_c;
    hd->t = sum + e;
    hd->t_c = e - (hd->t - sum);
}

/* accept the Newton solution of a dynamic step: shift the history */
PHOTOROD__NOINLINE static void pr__commit_dynamic(pr_sim *s, const pr__ctx *cx)
{
    const pr__coef *c = &cx->c;
    int i;
    pr__bead_advance(s, c->dt);
    for (i = 0; i <= s->n; i++) {
        pr_vec3 vn = pr__new_velocity(s, c, i);
        s->x1[i] = s->x[i]; s->v1[i] = s->v[i];
        s->x[i] = s->xt[i]; s->v[i] = vn;
        s->Fnc[i] = s->Fnew[i];
    }
    for (i = 0; i < s->n; i++) {
        pr_vec3 wn = pr__new_omega(s, c, i);
        s->q1[i] = s->q[i]; s->w1[i] = s->w[i];
        s->q[i] = s->qt[i]; s->w[i] = wn;
        /* lam1 is read only with a history (the predictor), and this is
         * where one begins: no slope for the multipliers without one */
        s->lam1[i] = s->hd->have_prev ? s->lam[i] : s->lt[i];
        s->lam[i] = s->lt[i];
        s->Tnc[i] = s->Tnew[i];
    }
    pr__time_add(s->hd, c->dt);
    s->hd->dt_prev = c->dt;
    s->hd->have_prev = 1;
    s->hd->xc[0] = cx->xc[0]; s->hd->xc[1] = cx->xc[1];
    s->hd->qc[0] = cx->qc[0]; s->hd->qc[1] = cx->qc[1];
}

/* A static solve leaves a free swimmer's body at rest where it is (it holds
 * the clamps the solve held): no velocity, no history, and the clamp moment
 * of the static state for the b1 terms of the next step. */
PHOTOROD__NOINLINE static void pr__body_rest(pr_sim *s)
{
    pr__head *hd = s->hd;
    pr__joint j0, jn;
    const int n = s->n;
    if (!hd->body_set) return;
    hd->bv = hd->bw = hd->bF = hd->bT = pr_v3(0, 0, 0);
    hd->bc1 = hd->bc; hd->bq1 = hd->bq;
    pr__joint_eval(s, hd->qc[0], s->q[0], PHOTOROD_R(0.5) * s->h, s->kappa0[0], 0, &j0);
    pr__joint_eval(s, s->q[n - 1], hd->qc[1], PHOTOROD_R(0.5) * s->h, s->kappa0[n], 0, &jn);
    hd->bM = pr_v3_add(pr_q_rotate(hd->qc[0], j0.Ta), pr_q_rotate(hd->qc[1], jn.Tb));
}

/* accept a static solution: at rest, no history */
static void pr__commit_static(pr_sim *s, const pr__ctx *cx)
{
    int i;
    for (i = 0; i <= s->n; i++) {
        s->x[i] = s->x1[i] = s->xt[i];
        s->v[i] = s->v1[i] = s->Fnc[i] = pr_v3(0, 0, 0);
    }
    for (i = 0; i < s->n; i++) {
        s->q[i] = s->q1[i] = s->qt[i];
        s->w[i] = s->w1[i] = pr_v3(0, 0, 0);
        s->lam[i] = s->lt[i];
        s->Tnc[i] = s->Tnew[i];
    }
    s->hd->have_prev = 0;
    s->hd->xc[0] = cx->xc[0]; s->hd->xc[1] = cx->xc[1];
    s->hd->qc[0] = cx->qc[0]; s->hd->qc[1] = cx->qc[1];
    if (s->sc.free) pr__body_rest(s);
}

static int pr__state_finite(const pr_sim *s)
{
    int i;
    if (!pr__v3_finite(s->hd->bead) || !pr__finite(s->hd->t)) return 0;
    if (!pr__v3_finite(s->hd->bc) || !pr__v3_finite(s->hd->bv) || !pr__v3_finite(s->hd->bw) ||
        !pr__finite(s->hd->bq.w) || !pr__finite(s->hd->bq.x) || !pr__finite(s->hd->bq.y) || !pr__finite(s->hd->bq.z))
        return 0;
    for (i = 0; i <= s->n; i++)
        if (!pr__v3_finite(s->x[i]) || !pr__v3_finite(s->v[i])) return 0;
    for (i = 0; i < s->n; i++)
        if (!pr__v3_finite(s->w[i]) || !pr__v3_finite(s->lam[i]) || !pr__finite(s->q[i].w) ||
            !pr__finite(s->q[i].x) || !pr__finite(s->q[i].y) || !pr__finite(s->q[i].z))
            return 0;
    return 1;
}

/* x0 + h v0 + c h^2 with c = (back - x0 + h1 v0) / h1^2: the quadratic
 * with slope v0 at x0 that passes through `back` a step h1 earlier */
static pr_vec3 pr__predict_quadratic(pr_vec3 x0, pr_vec3 v0, pr_vec3 back, pr_real h, pr_real h1)
{
    pr_vec3 c = pr_v3_scale(pr_v3_add(pr_v3_sub(back, x0), pr_v3_scale(v0, h1)), PHOTOROD_R(1) / (h1 * h1));
    return pr_v3_add(pr_v3_add(x0, pr_v3_scale(v0, h)), pr_v3_scale(c, h * h));
}

/* Newton's starting point in an error-controlled step: the quadratic
 * through the last two states with the last velocity (positions, and the
 * frames in body rotation vectors, theta(-h1) = rotvec(q* q1)), one order
 * closer than x + dt v: 10-15% fewer Newton iterations (bench_adaptive) */
static void pr__predict_motion_quadratic(pr_sim *s, const pr__coef *c, pr_real dt)
{
    pr_real h1 = s->hd->dt_prev;
    int i;
    for (i = 0; i <= s->n; i++) s->xt[i] = pr__predict_quadratic(s->x[i], s->v[i], s->x1[i], dt, h1);
    for (i = 0; i < s->n; i++) {
        pr_vec3 back = pr__chart_back(s, c, i);
        s->qt[i] = pr__q_update(s->q[i], pr__predict_quadratic(pr_v3(0, 0, 0), s->w[i], back, dt, h1));
        /* the multipliers (the section forces) on the line through the
         * last two steps: they have no velocity of their own to carry on */
        s->lt[i] = pr_v3_add(s->lam[i], pr_v3_scale(pr_v3_sub(s->lam[i], s->lam1[i]), dt / h1));
    }
}

/* Newton's starting point: the state carried on at its velocities,
 * x + dt v and q exp(dt w / 2) (held nodes at their clamps). It is one
 * Newton iteration closer than the old state when the motion is smooth, and
 * harmless when it is not (Newton corrects the constraints it breaks). */
PHOTOROD__NOINLINE static void pr__predict_motion(pr_sim *s, const pr__ctx *cx, pr_real dt)
{
    int i;
    if (!s->hd->have_prev) return;
    if (s->adaptive && s->hd->dt_prev > PHOTOROD_R(0)) {
        pr__predict_motion_quadratic(s, &cx->c, dt);
        if (s->end[0].pos_fixed) s->xt[0] = cx->xc[0];
        if (s->end[1].pos_fixed) s->xt[s->n] = cx->xc[1];
        return;
    }
    for (i = 0; i <= s->n; i++) s->xt[i] = pr_v3_add(s->x[i], pr_v3_scale(s->v[i], dt));
    if (s->end[0].pos_fixed) s->xt[0] = cx->xc[0];
    if (s->end[1].pos_fixed) s->xt[s->n] = cx->xc[1];
    for (i = 0; i < s->n; i++) s->qt[i] = pr__q_update(s->q[i], pr_v3_scale(s->w[i], dt));
}

/* The free body at the start of a step (PHYSICS.md section 12): set on the
 * clamps at the first step, then carried on at its velocities like the rod
 * (pr__predict_motion), the held nodes on the clamps it carries. */
PHOTOROD__NOINLINE static void pr__body_predict(pr_sim *s, pr_real dt)
{
    pr_vec3 xc[2];
    pr_quat qc[2];
    if (!s->hd->body_set) pr__body_init(s);
    s->btc = s->hd->bc; s->btq = s->hd->bq;
    if (s->hd->have_prev) {
        s->btc = pr_v3_add(s->hd->bc, pr_v3_scale(s->hd->bv, dt));
        s->btq = pr_q_update(s->hd->bq, pr_v3_scale(s->hd->bw, dt));
    }
    pr__body_clamps(s, s->btc, s->btq, xc, qc);
    s->xt[0] = xc[0]; s->xt[s->n] = xc[1];
}

/* Accept the body's Newton solution (before the rod's history moves on:
 * its velocities read the old state): shift its history, keep the bead's
 * drag and the clamp moment for the b1 terms of the next step, and put the
 * clamps where it holds them (into cx, which the commit stores). */
PHOTOROD__NOINLINE static void pr__body_commit(pr_sim *s, pr__ctx *cx)
{
    pr__head *hd = s->hd;
    pr__body_eval o;
    pr_vec3 V, w;
    int e;
    pr__body_clamps_of_trial(s, cx);
    pr__body_eval_at(s, cx, &o);
    V = pr__body_velocity(s, &cx->c);
    w = pr__body_omega(s, &cx->c);
    hd->bc1 = hd->bc; hd->bq1 = hd->bq;
    hd->bc = s->btc; hd->bq = s->btq;
    hd->bv = V; hd->bw = w;
    hd->bF = o.Fb; hd->bT = o.Tb; hd->bM = o.M;
    for (e = 0; e < 2; e++) { s->xc_to[e] = cx->xc[e]; s->qc_to[e] = cx->qc[e]; }
}

/* Newton from the trial state, and once more from the committed state with
 * the tension regularised (a straight rod between clamps) if that fails;
 * the iterations are counted in the stats. */
static int pr__solve_with_retry(pr_sim *s, pr__ctx *cx, int *iters)
{
    int rc, more = 0;
    rc = pr__newton(s, cx, iters);
    if (rc != PR_OK) {
        cx->soft_tension = 1;
        pr__trial_from_state(s);
        rc = pr__newton(s, cx, &more);
        cx->soft_tension = 0;
        *iters += more;
    }
    return rc; /* pr__newton counted the iterations in the stats */
}

/* The frames' step back, read by the rotational inertia of every residual
 * of a two-step method (a0 != 0) and by the error control's predictor:
 * once a step instead of at every Newton iteration (an atan2 a segment; the
 * same bits). Not inlined: its frame is gone before Newton's deepest calls
 * (the step path's stack, tests/test_mcu.sh). */
PHOTOROD__NOINLINE static const pr_vec3 *pr__chart_back_all(pr_sim *s)
{
    int i;
    for (i = 0; i < s->n; i++) s->yb[i] = pr__q_rotvec(pr_q_mul(pr_q_conj(s->q[i]), s->q1[i]));
    return s->yb;
}

/* one step of length dt from the committed state, the ends at fraction f1
 * of the pr_step: the light explicitly, then the mechanics implicitly with
 * the new kappa0 (PHYSICS.md section 14) */
PHOTOROD__NOINLINE static int pr__try_step(pr_sim *s, const pr__span *sp, pr_real dt, pr_real f1)
{
    pr__ctx cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    int it = 0, rc;
    cx.c = pr__coef_dynamic(s, dt);
    if (s->hd->have_prev && (cx.c.a0 != PHOTOROD_R(0) || s->adaptive)) cx.c.yb = pr__chart_back_all(s);
    pr__clamps_at(s, sp, f1, &cx);
    pr__trial_from_state(s);
    pr__predict_motion(s, &cx, dt);
    if (pr__body_on(s, &cx)) pr__body_predict(s, dt);
    pr__photo_predict(s, &cx, dt); /* after the predictor: it may read its frames */
    cx.k0 = s->kt;
    rc = pr__solve_with_retry(s, &cx, &it);
    if (rc != PR_OK) return rc;
    if (pr__body_on(s, &cx)) pr__body_commit(s, &cx);
    pr__photo_commit(s); /* before the frames move on: lb_now is l(t) */
    pr__commit_dynamic(s, &cx);
    s->st.total_steps++;
    return pr__state_finite(s) ? PR_OK : PR_ERR_NONFINITE;
}

/* The pr_step in sub-steps: try it in one go, else in two halves, each
 * again in halves, down to scene.substep_max halvings (the intervals in
 * order, left to right, as a recursion would take them). The sub-step is
 * [k, k + 1] 2^-depth of the step: after a success, k moves on and the
 * walk climbs while the interval done was a right half. A loop, not a
 * recursion: the stack does not grow with the halvings. The fractions are
 * exact dyadic numbers (in float up to 24 halvings). */
typedef struct pr__walk {
    unsigned long k; /* the sub-step [k, k + 1] unit */
    int depth;       /* halvings: unit = 2^-depth */
    pr_real unit;
} pr__walk;
static void pr__walk_start(pr__walk *w) { w->k = 0; w->depth = 0; w->unit = PHOTOROD_R(1); }
static pr_real pr__walk_f0(const pr__walk *w) { return (pr_real)w->k * w->unit; }
static pr_real pr__walk_f1(const pr__walk *w) { return (pr_real)(w->k + 1) * w->unit; }
/* the sub-step succeeded: on to the next; 1 when the step is complete */
static int pr__walk_next(pr__walk *w)
{
    w->k++;
    while (w->depth > 0 && !(w->k & 1)) { w->k >>= 1; w->depth--; w->unit *= PHOTOROD_R(2); }
    return w->depth == 0;
}
/* it failed: its left half next */
static void pr__walk_split(pr__walk *w) { w->k <<= 1; w->depth++; w->unit *= PHOTOROD_R(0.5); }

static int pr__advance(pr_sim *s, const pr__span *sp, int halvings)
{
    pr__walk w;
    int rc;
    pr__walk_start(&w);
    for (;;) {
        pr_real f0 = pr__walk_f0(&w), f1 = pr__walk_f1(&w);
        rc = pr__try_step(s, sp, sp->T * (f1 - f0), f1);
        if (rc == PR_OK) {
            s->st.substeps++;
            if (pr__walk_next(&w)) return PR_OK;
            continue;
        }
        if (w.depth >= halvings || rc == PR_ERR_BUDGET) return rc;
        if (w.depth == 0) s->st.total_substeps++;
        pr__walk_split(&w);
    }
}

static int pr__fail(pr_sim *s, int rc, const char *detail)
{
    if (s) { s->err = rc; s->detail = detail; }
    return rc;
}

/* pr_step with at most `halvings` halvings of a failing step */
static int pr__step(pr_sim *s, pr_real dt, int halvings)
{
    pr__span sp;
    pr_real next;
    int rc, e;
    if (!s) return PR_ERR_ARG;
    if (!pr__finite(dt) || !(dt > PHOTOROD_R(0))) return pr__fail(s, PR_ERR_DT, "pr_step: dt");
    /* A step the time cannot resolve would leave pr_time where it is: dt
     * must be at least eps max(|t|, tau), the resolution of the time at the
     * scene's own time scale (a dt of 1e-300 s would make velocities of
     * 1e290 m/s). The sum is assigned first: an x87 FPU would compare it in
     * extended precision. */
    next = s->hd->t + dt;
    if (!(next != s->hd->t) ||
        !(dt >= PHOTOROD_EPS * (PHOTOROD_FABS(s->hd->t) > s->sc.tau ? PHOTOROD_FABS(s->hd->t) : s->sc.tau)))
        return pr__fail(s, PR_ERR_DT, "pr_step: dt below the resolution of the time");
    s->st.newton_iters = 0;
    s->st.substeps = 0;
    memcpy(s->backup, s->state, s->state_bytes);
    for (e = 0; e < 2; e++) { sp.xc0[e] = s->hd->xc[e]; sp.qc0[e] = s->hd->qc[e]; }
    sp.T = dt;
    rc = pr__advance(s, &sp, halvings);
    if (rc != PR_OK) {
        memcpy(s->state, s->backup, s->state_bytes);
        return pr__fail(s, rc, rc == PR_ERR_BUDGET ? "pr_step: the Newton budget of the step is spent"
                                                   : "pr_step: Newton failed at the smallest sub-step");
    }
    s->err = PR_OK;
    return PR_OK;
}

PHOTOROD_DEF int pr_step(pr_sim *s, pr_real dt) { return s ? pr__step(s, dt, s->sc.substep_max) : PR_ERR_ARG; }

/* ==== error-controlled steps (rtol > 0; PHYSICS.md section 17) =============
 * pr_advance picks each step from an estimate of its local error, Milne's
 * device as BDF codes use it: the step's result against a predictor of the
 * same order built from the history alone. For y''' smooth, the predictor
 * misses y(t + h) by Cp h^3 y''' and the corrector (the stepper) by
 * C h^3 y''', so their difference is (C + Cp) h^3 y''' and the error is
 * C / (C + Cp) times it. */

/* the pre-step copy of a state array, in the backup pr_step made */
static const void *pr__before(const pr_sim *s, const void *p)
{
    return s->backup + ((const unsigned char *)p - s->state);
}

/* C: the stepper's local error per h^3 x''' (per h^2 x'' for Euler).
 * The bdf2 family's x-equation is c BDF2 + (1 - c) trapezoid; on the exact
 * solution BDF2's left side leaves -h^3 x'''/3 with leading coefficient
 * 3/2, the trapezoid's -h^3 x'''/12 with 1: C = (c/3 + (1 - c)/12) / (1 + c/2),
 * 2/9 for BDF2, 1/12 for the trapezoid (constant steps; the variable-step
 * constants differ by O(h/h_prev - 1), which the safety factor absorbs). */
static pr_real pr__error_constant(const pr_sim *s)
{
    pr_real c = PHOTOROD_R(0);
    if (s->sc.stepper == PR_STEPPER_EULER) return PHOTOROD_R(0.5);
    if (s->sc.stepper == PR_STEPPER_BDF2) c = (PHOTOROD_R(1) - s->sc.rho_inf) / (PHOTOROD_R(1) + s->sc.rho_inf);
    return (c / PHOTOROD_R(3) + (PHOTOROD_R(1) - c) / PHOTOROD_R(12)) / (PHOTOROD_R(1) + PHOTOROD_R(0.5) * c);
}

/* The order the error estimate sees: 2 (error ~ h^3) for the bdf2 family
 * with a history, 1 otherwise (Euler; and the first step, whose predictor
 * is x + h v only). */
static int pr__estimate_order(const pr_sim *s, const pr__head *hd0)
{
    return s->sc.stepper != PR_STEPPER_EULER && hd0->have_prev && hd0->dt_prev > PHOTOROD_R(0) ? 2 : 1;
}

/* The predictor of a node from the pre-step state: the quadratic through
 * x0 with slope v0 that passes through x1 a step h1 back
 * (pr__predict_quadratic; x0 + h v0 without a history). It misses x(t + h)
 * by x''' h^2 (h + h1) / 6: Cp = (1 + h1/h) / 6. */
static pr_vec3 pr__predictor(pr_vec3 x0, pr_vec3 v0, pr_vec3 back, pr_real h, pr_real h1, int order)
{
    return order == 2 ? pr__predict_quadratic(x0, v0, back, h, h1) : pr_v3_add(x0, pr_v3_scale(v0, h));
}

/* weighted sum of squares of one error vector, component by component */
static pr_real pr__wsq(pr_vec3 e, pr_vec3 scale)
{
    pr_real a = e.x / scale.x, b = e.y / scale.y, c = e.z / scale.z;
    return a * a + b * b + c * c;
}

/* The light's share (the explicit half of the splitting, PHYSICS.md section
 * 14): the error of the fixed steps' light half, whose l1 is extrapolated
 * from the last two steps; against the light the new frames actually see,
 * the reduced law's kappa0 would differ by Gamma g (dl_y, -dl_x) (h - tau (1 -
 * e^-h/tau)) / h. Inside the error control the step itself goes on with the
 * more accurate light half (l1 on the predictor's frames, the quadratic
 * forcing: pr__photo_predict), so this is the estimate of the lower-order
 * method, as embedded Runge-Kutta pairs use it ("local extrapolation";
 * PHYSICS.md section 17; the estimate of the step's own light error, an
 * O(h^4) one, let the error follow rtol only as rtol^0.3, measured).
 * Times L it is an angle [rad]: what such an error of
 * kappa0 all along the fiber turns its far end by. (The full model's linear
 * law is the reduced one, PHYSICS.md section 4.) Measured: it is this share
 * that sets the steps of the Fig. 2 and Fig. 5B scenes (bench_adaptive;
 * weighted by the segment length instead, the steps came out 2x longer and
 * the frequency error 10x larger at the same rtol). */
static pr_real pr__light_error_sq(pr_sim *s, pr_real h, pr_real t0, const pr__head *hd0, pr_real atol_r, int *count)
{
    const pr_vec3 *lb_before = (const pr_vec3 *)pr__before(s, s->lb_prev);
    pr_vec3 eL = pr_light_direction(&s->sc);
    pr_real one_m_E = -PHOTOROD_EXPM1(-h / s->sc.tau), f = (h - s->sc.tau * one_m_E) / h, sum = PHOTOROD_R(0);
    int j;
    if (s->sc.light_model == PR_LIGHT_OFF) return PHOTOROD_R(0);
    for (j = 0; j <= s->n; j++) {
        pr__body_light bl;
        pr_vec3 l1 = s->lb_prev[j], dl, dk; /* lb_prev is now the pre-step l0 */
        if (!pr__joint_light(s, j, eL, t0 + PHOTOROD_R(0.5) * h, h, &bl)) continue;
        if (hd0->have_light && hd0->dt_prev > PHOTOROD_R(0))
            l1 = pr_v3_add(l1, pr_v3_scale(pr_v3_sub(l1, lb_before[j]), h / hd0->dt_prev));
        dl = pr_v3_sub(bl.l0, l1);
        dk = pr_v3(s->gamma1 * bl.g * dl.y * f, -s->gamma2 * bl.g * dl.x * f, 0);
        sum += pr__wsq(pr_v3_scale(dk, s->sc.L), pr_v3(atol_r, atol_r, atol_r));
        *count += 2;
    }
    return sum;
}

/* The weighted RMS of the local error of the step just taken (h, from the
 * state in the backup to the state now): node positions against atol_x +
 * rtol |x|, the light's kappa0 angles against atol_r. Below 1 the step is
 * accurate enough. The frames are not in it: their bending follows the
 * positions (x_{i+1} - x_i = h d3), and their twist has a mode of its own,
 * the section's rotational inertia against GJ (period about 1 us at n = 32),
 * which no fluid torque damps in this model (PHYSICS.md section 6): estimated,
 * it holds the step at microseconds once a snap has excited it (measured:
 * the psi1 = 90 scene), while steps longer than its period damp it (BDF2). */
static pr_real pr__step_error(pr_sim *s, pr_real h, pr_real atol_x, pr_real atol_r)
{
    const pr__head *hd0 = (const pr__head *)pr__before(s, s->hd);
    const pr_vec3 *x0 = (const pr_vec3 *)pr__before(s, s->x), *v0 = (const pr_vec3 *)pr__before(s, s->v);
    const pr_vec3 *xb = (const pr_vec3 *)pr__before(s, s->x1);
    int order = pr__estimate_order(s, hd0), i, count = 0;
    pr_real h1 = hd0->dt_prev, C = pr__error_constant(s), K, sum = PHOTOROD_R(0), rtol = s->sc.rtol;
    /* K = C / (C + Cp); without a history the whole difference counts */
    K = order == 2 ? C / (C + (PHOTOROD_R(1) + h1 / h) / PHOTOROD_R(6))
                   : (s->sc.stepper == PR_STEPPER_EULER && hd0->have_prev ? PHOTOROD_R(0.5) : PHOTOROD_R(1));
    for (i = 0; i <= s->n; i++) {
        pr_vec3 p = pr__predictor(x0[i], v0[i], xb[i], h, h1, order), sc;
        sc = pr_v3(atol_x + rtol * PHOTOROD_FABS(s->x[i].x), atol_x + rtol * PHOTOROD_FABS(s->x[i].y),
                   atol_x + rtol * PHOTOROD_FABS(s->x[i].z));
        sum += pr__wsq(pr_v3_scale(pr_v3_sub(s->x[i], p), K), sc);
        count += 3;
    }
    sum += pr__light_error_sq(s, h, hd0->t, hd0, atol_r, &count);
    return PHOTOROD_SQRT(sum / (pr_real)count);
}

/* the step factor the controller proposes for an error estimate err:
 * SAFETY err^(-1/(order + 1)), between 0.2 and GROW_MAX (below 1 + sqrt 2,
 * where variable-step BDF2 stops being zero-stable; and at most 1 right
 * after a rejection, which keeps a step from failing twice) */
#define PHOTOROD__SAFETY PHOTOROD_R(0.8)
#define PHOTOROD__GROW_MAX PHOTOROD_R(1.5)
static pr_real pr__step_factor(pr_real err, int order, int after_reject)
{
    pr_real f, hi = after_reject ? PHOTOROD_R(1) : PHOTOROD__GROW_MAX;
    if (err == PHOTOROD_R(0)) return hi;          /* nothing moved */
    if (!(err > PHOTOROD_R(0)) || !pr__finite(err)) return PHOTOROD_R(0.2); /* NaN or inf: shrink */
    f = PHOTOROD__SAFETY * PHOTOROD_EXP(-PHOTOROD_LOG(err) / (pr_real)(order + 1));
    return f < PHOTOROD_R(0.2) ? PHOTOROD_R(0.2) : f > hi ? hi : f;
}

/* pr_advance with rtol > 0: steps of the proposed size (scene.dt first),
 * the last one shortened to land on t; a step whose error estimate exceeds
 * 1 is taken back and retried shorter, as is one where Newton fails (a
 * quarter of the step; no halvings inside it: on the psi1 = 90 scene they
 * cost 1.6x the time to 8 s); at most 40 retries in a row.
 * With `one`, back after the first accepted step. On an error the sim stays
 * at the last step that succeeded. */
static int pr__adaptive_steps(pr_sim *s, pr_real t, int one)
{
    pr_real atol_x = s->sc.atol > PHOTOROD_R(0) ? s->sc.atol : s->sc.rtol * s->sc.L;
    pr_real atol_r = s->sc.atol > PHOTOROD_R(0) ? s->sc.atol : s->sc.rtol;
    int retries = 0, halvings = 0; /* the controller shortens a failing step itself */
    while (t - s->hd->t > PHOTOROD_R(1e-6) * s->sc.dt) {
        pr_real left = t - s->hd->t, h = s->hd->dt_next > PHOTOROD_R(0) ? s->hd->dt_next : s->sc.dt, err, f;
        pr_real proposed = h;
        long steps = s->st.total_steps;
        int rc, landing = 0;
        if (h >= PHOTOROD_R(0.99) * left) { h = left; landing = 1; } /* no sliver after this one */
        rc = pr__step(s, h, halvings);
        if (rc == PR_OK) {
            int order = pr__estimate_order(s, (const pr__head *)pr__before(s, s->hd));
            err = pr__step_error(s, h, atol_x, atol_r);
            f = pr__step_factor(err, order, retries > 0);
            /* Newton's effort too: a step that needed a retry or sub-steps
             * (more than newton_max iterations) was too long for Newton, one
             * that needed more than 6 is as long as it should get */
            if (s->st.newton_iters > s->sc.newton_max) f = f < PHOTOROD_R(0.5) ? f : PHOTOROD_R(0.5);
            else if (s->st.newton_iters > 6 && f > PHOTOROD_R(1)) f = PHOTOROD_R(1);
            if (err <= PHOTOROD_R(1)) {
                s->hd->dt_next = landing && proposed > h * f ? proposed : h * f;
                retries = 0;
                if (one) return PR_OK;
                continue;
            }
            memcpy(s->state, s->backup, s->state_bytes); /* rejected: as before the step */
            s->st.total_steps = steps;
        } else if (rc == PR_ERR_NEWTON) {
            f = PHOTOROD_R(0.25);
        } else {
            return rc; /* the state is as before the step (pr_step) */
        }
        s->st.rejected++;
        if (++retries > 40)
            return pr__fail(s, PR_ERR_NEWTON, "pr_advance: 40 steps in a row failed the error test or Newton");
        s->hd->dt_next = h * f;
    }
    return PR_OK;
}

/* Inside the error control Newton starts from the predictors and, with the
 * automatic newton_tol, stops at a scaled update of rtol / 10 (lengths / L:
 * a tenth of the error the step may make; CVODE's rule; the multipliers
 * relative to their size, pr__multiplier_weight) */
static int pr__advance_adaptive(pr_sim *s, pr_real t, int one)
{
    pr_real tol = s->tol;
    int rc;
    if (s->sc.newton_tol == PHOTOROD_R(0) && PHOTOROD_R(0.1) * s->sc.rtol > s->tol)
        s->tol = PHOTOROD_R(0.1) * s->sc.rtol;
    s->adaptive = 1;
    rc = pr__adaptive_steps(s, t, one);
    s->adaptive = 0;
    s->tol = tol;
    return rc;
}

PHOTOROD_DEF int pr_advance(pr_sim *s, pr_real t)
{
    int rc;
    if (!s) return PR_ERR_ARG;
    if (!pr__finite(t)) return pr__fail(s, PR_ERR_DT, "pr_advance: t");
    if (s->sc.rtol > PHOTOROD_R(0)) return pr__advance_adaptive(s, t, 0);
    while (t - s->hd->t > PHOTOROD_R(1e-6) * s->sc.dt) {
        pr_real left = t - s->hd->t;
        /* whole steps of dt while they fit (to 1e-6 dt: a target k dt away
         * takes k steps of exactly dt), then the rest */
        rc = pr_step(s, left > s->sc.dt * (PHOTOROD_R(1) - PHOTOROD_R(1e-6)) ? s->sc.dt : left);
        if (rc != PR_OK) return rc;
    }
    return PR_OK;
}

PHOTOROD_DEF int pr_advance_step(pr_sim *s, pr_real t)
{
    if (!s) return PR_ERR_ARG;
    if (!pr__finite(t)) return pr__fail(s, PR_ERR_DT, "pr_advance_step: t");
    if (!(s->sc.rtol > PHOTOROD_R(0))) return pr__fail(s, PR_ERR_ARG, "pr_advance_step: needs scene.rtol > 0");
    return pr__advance_adaptive(s, t, 1);
}

PHOTOROD_DEF int pr_run(pr_sim *s) { return s ? pr_advance(s, s->sc.t_end) : PR_ERR_ARG; }

/* static equilibrium of the context cx (its ends, kappa0, loads) from the
 * committed shape */
static int pr__static_solve(pr_sim *s, pr__ctx *cx, int *iters)
{
    int rc;
    *iters = 0;
    pr__trial_from_state(s);
    rc = pr__solve_with_retry(s, cx, iters);
    if (rc != PR_OK) return rc;
    pr__commit_static(s, cx);
    return pr__state_finite(s) ? PR_OK : PR_ERR_NONFINITE;
}

/* the ends hold no position at all: no static problem (rigid translations) */
static int pr__unanchored(const pr_sim *s) { return !s->end[0].pos_fixed && !s->end[1].pos_fixed; }

PHOTOROD_DEF int pr_equilibrium(pr_sim *s)
{
    pr__ctx cx;
    int rc, it;
    if (!s) return PR_ERR_ARG;
    if (pr__unanchored(s)) return pr__fail(s, PR_ERR_BC, "pr_equilibrium: a free-free rod has no equilibrium");
    s->st.newton_iters = 0;
    memcpy(s->backup, s->state, s->state_bytes);
    cx = pr__ctx_static(s, s->xc_to, s->qc_to);
    rc = pr__static_solve(s, &cx, &it);
    if (rc != PR_OK) {
        memcpy(s->state, s->backup, s->state_bytes);
        return pr__fail(s, rc, "pr_equilibrium: Newton failed");
    }
    s->err = PR_OK;
    return PR_OK;
}

/* A start off the straight line for the continuation: the first clamped
 * buckling mode w = A (1 - cos(2 pi s / L)) / 2 toward +Y, with the amplitude
 * A = (2/pi) sqrt(L Delta) that shortens it by Delta = p (1 - Lb) L to first
 * order; the nodes follow from the tangents, so the constraints hold. (From
 * the exactly straight rod Newton cannot shorten it: the shortening is of
 * second order in the deflection.) */
static void pr__buckled_guess(pr_sim *s, pr_real p)
{
    pr_real Delta = p * (PHOTOROD_R(1) - s->sc.Lb) * s->sc.L, A, k = PHOTOROD_R(2) * PHOTOROD_PI / s->sc.L;
    int i;
    if (!(Delta > PHOTOROD_R(0))) return;
    A = PHOTOROD_R(2) / PHOTOROD_PI * PHOTOROD_SQRT(s->sc.L * Delta);
    for (i = 0; i < s->n; i++) {
        pr_real sm = ((pr_real)i + PHOTOROD_R(0.5)) * s->h;
        pr_real ang = PHOTOROD_ATAN2(PHOTOROD_R(0.5) * A * k * PHOTOROD_SIN(k * sm), PHOTOROD_R(1));
        s->q[i] = s->q1[i] = pr_q_mul(pr_q_axis_angle(pr_v3(0, 0, 1), ang), pr__q_reference());
        s->x[i + 1] = s->x1[i + 1] = pr_v3_add(s->x[i], pr_v3_scale(pr_q_rotate(s->q[i], pr_v3(0, 0, 1)), s->h));
    }
}

/* Pre-stress, PHYSICS.md section 5: parameter p from 0 to 1 moves the s = L
 * clamp to (L (1 - p (1 - Lb)), 0, 0) and turns it by p phi about +X; a load
 * 1e-3 of the Euler load at the middle node, along +Y, picks the +Y branch and
 * is removed for the final solve. Steps grow when Newton is fast and halve
 * when it fails. */
static void pr__prestress_ends(const pr_sim *s, pr_real p, pr__ctx *cx)
{
    pr_real xend = s->sc.L * (PHOTOROD_R(1) - p * (PHOTOROD_R(1) - s->sc.Lb));
    cx->xc[1] = pr_v3(xend, 0, 0);
    cx->qc[1] = pr_q_mul(pr_q_axis_angle(pr_v3(1, 0, 0), p * s->sc.phi), pr__q_reference());
}

/* the largest rotation [rad] between neighbouring segments (twist and
 * bending together) */
static pr_real pr__max_joint_angle(const pr_sim *s)
{
    pr_real amax = PHOTOROD_R(0);
    int i;
    for (i = 0; i + 1 < s->n; i++) {
        pr_quat p = pr_q_mul(pr_q_conj(s->q[i]), s->q[i + 1]);
        pr_real u = PHOTOROD_SQRT(p.x * p.x + p.y * p.y + p.z * p.z);
        pr_real a = PHOTOROD_R(2) * PHOTOROD_ATAN2(u, PHOTOROD_FABS(p.w));
        if (a > amax) amax = a;
    }
    return amax;
}

/* A heavily twisted rod (issue 17): beyond one turn the continuation's
 * predictor also turns every frame about its tangent by its share of the
 * load step's end rotation, dphi (i + 1/2) / n, so each joint starts with
 * its share dphi / n, not the end joint with all of dphi: the same load
 * steps take 2.4x fewer Newton iterations (27 turns, n = 400) and end on
 * the same equilibrium. (Up to one turn the continuation is as it was: the
 * figures' pre-stresses stay the same bits.) */
#define PHOTOROD__TWIST_SPREAD (PHOTOROD_R(2) * PHOTOROD_PI)
static void pr__prestress_spread_twist(pr_sim *s, pr_real dphi)
{
    int i;
    for (i = 0; i < s->n; i++)
        s->q[i] = pr__q_update(s->q[i], pr_v3(0, 0, dphi * ((pr_real)i + PHOTOROD_R(0.5)) / (pr_real)s->n));
}

/* The joint twist the rod cannot hold (PHYSICS.md section 18): the discrete twist energy (2 GJ /
 * l) sin^2(theta/2) of a joint (PHYSICS.md section 3) gives the torque (GJ
 * / l) sin(theta), largest at theta = 90 deg: beyond it more twist takes
 * less torque and the continuation cannot go on. It stops at 80 degrees.
 * The message names an n for which the twist would stay below: that of
 * the uniform twist |phi| / n, or, if more, the largest joint twist
 * reached (theta at load fraction p) carried on to the full load and
 * spread over more joints, n theta / (p 80 deg), with 20% to spare: the
 * twist gathers as the load grows (27 turns on 0.1 m, Lb 0.97: n = 100
 * fails at p = 0.82 with theta = 80 deg; 128 .. 146 fail too, 150 succeeds;
 * the message says 154). */
#define PHOTOROD__TWIST_MAX (PHOTOROD_R(80) * PHOTOROD_PI / PHOTOROD_R(180))
static int pr__fail_twist(pr_sim *s, pr_real theta, pr_real p)
{
    static const char head[] = "pr_prestress: twist per segment above 80 deg (the discrete twist torque peaks at 90): use n >= ";
    char digits[24];
    /* in pr_real: the float build does no double arithmetic (test-mcu) */
    pr_real need = PHOTOROD_FABS(s->sc.phi) / PHOTOROD__TWIST_MAX * PHOTOROD_R(1.0001); /* a tie is not below */
    pr_real reached = PHOTOROD_R(1.2) * (pr_real)s->n * theta / (p * PHOTOROD__TWIST_MAX);
    long nmin;
    int k = 0, j;
    if (reached > need) need = reached;
    nmin = need < PHOTOROD_R(99999) ? (long)need + 1 : 100000; /* the scene's largest n */
    do { digits[k++] = (char)('0' + nmin % 10); nmin /= 10; } while (nmin > 0 && k < 23);
    memcpy(s->detail_text, head, sizeof head - 1);
    for (j = 0; j < k; j++) s->detail_text[sizeof head - 1 + (size_t)j] = digits[k - 1 - j];
    s->detail_text[sizeof head - 1 + (size_t)k] = '\0';
    s->err = PR_ERR_NEWTON;
    s->detail = s->detail_text;
    return PR_ERR_NEWTON;
}

/* the continuation from p = 0 to 1; returns the last solve's code (and
 * PR__TWIST_LIMIT when a joint's twist reached PHOTOROD__TWIST_MAX, with
 * that twist and the load fraction in limit[0], limit[1]) */
#define PR__TWIST_LIMIT 1
static int pr__prestress_continue(pr_sim *s, pr__ctx *cx, pr_real limit[2])
{
    pr_real p = PHOTOROD_R(0), dp = PHOTOROD_R(1) / PHOTOROD_R(16), dp_max = PHOTOROD_R(0.25), scale;
    int rc = PR_OK, it, i, spread = PHOTOROD_FABS(s->sc.phi) > PHOTOROD__TWIST_SPREAD;
    /* at most 30 degrees of end rotation per load step: each joint must
     * follow the clamp continuously (a quaternion does not tell a turn by
     * 2 pi from none), and the load path must stay on its branch (measured,
     * 27 turns: with 120 degrees per load step and the twist spread it ended
     * on an unstable helix, 10 unstable modes; with 30 and 60 on the stable
     * state of the old path) */
    if (PHOTOROD_FABS(s->sc.phi) * dp_max > PHOTOROD_PI / PHOTOROD_R(6))
        dp_max = PHOTOROD_PI / PHOTOROD_R(6) / PHOTOROD_FABS(s->sc.phi);
    if (dp > dp_max) dp = dp_max;
    while (p < PHOTOROD_R(1)) {
        pr_real pn = p + dp > PHOTOROD_R(1) ? PHOTOROD_R(1) : p + dp;
        pr__prestress_ends(s, pn, cx);
        /* predictor: shrink the current shape along X to the new end */
        memcpy(s->backup, s->state, s->state_bytes);
        scale = cx->xc[1].x / s->hd->xc[1].x;
        for (i = 0; i <= s->n; i++) s->x[i].x *= scale;
        if (spread) pr__prestress_spread_twist(s, (pn - p) * s->sc.phi);
        rc = pr__static_solve(s, cx, &it);
        if (rc == PR_ERR_BUDGET) break; /* no halving helps: the call's work is spent */
        if (rc == PR_OK && spread && (limit[0] = pr__max_joint_angle(s)) > PHOTOROD__TWIST_MAX) {
            limit[1] = pn;
            return PR__TWIST_LIMIT;
        }
        if (rc == PR_OK) {
            p = pn;
            if (it <= 6) dp = dp * PHOTOROD_R(1.5) > dp_max ? dp_max : dp * PHOTOROD_R(1.5);
        } else {
            memcpy(s->state, s->backup, s->state_bytes);
            dp *= PHOTOROD_R(0.5);
            if (dp < PHOTOROD_R(1e-5)) break;
        }
    }
    return rc;
}

PHOTOROD_DEF int pr_prestress(pr_sim *s)
{
    pr__ctx cx;
    pr_real Bmin, limit[2] = {0, 1};
    int rc, it;
    if (!s) return PR_ERR_ARG;
    /* nothing to do but straighten: the straight rod is the pre-stressed
     * state, whatever the ends */
    if (s->sc.Lb == PHOTOROD_R(1) && s->sc.phi == PHOTOROD_R(0)) {
        pr__set_straight(s);
        s->st.newton_iters = 0;
        s->err = PR_OK;
        return PR_OK;
    }
    if (!s->end[0].pos_fixed || !s->end[1].pos_fixed)
        return pr__fail(s, PR_ERR_BC, "pr_prestress: needs both end positions held (Lb < 1 or phi != 0)");
    if (s->sc.phi != PHOTOROD_R(0) && (!s->end[0].rot_fixed || !s->end[1].rot_fixed))
        return pr__fail(s, PR_ERR_BC, "pr_prestress: phi != 0 needs both end frames held");
    pr__set_straight(s);
    s->st.newton_iters = 0;
    pr__buckled_guess(s, PHOTOROD_R(1) / PHOTOROD_R(16));
    Bmin = s->B[0] < s->B[1] ? s->B[0] : s->B[1];
    cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    /* the continuation's many load steps: ten times the budget of a step */
    cx.budget = 10L * s->sc.newton_budget;
    /* the imperfection load; none for Lb = 1, where an inextensible rod
     * between the clamps cannot deflect and would need infinite tension */
    cx.F_imp = s->sc.Lb < PHOTOROD_R(1)
                   ? PHOTOROD_R(1e-3) * PHOTOROD_R(4) * PHOTOROD_PI * PHOTOROD_PI * Bmin / (s->sc.L * s->sc.L)
                   : PHOTOROD_R(0);
    rc = pr__prestress_continue(s, &cx, limit);
    if (rc == PR__TWIST_LIMIT) {
        pr__set_straight(s);
        return pr__fail_twist(s, limit[0], limit[1]);
    }
    cx.F_imp = PHOTOROD_R(0);
    if (rc == PR_OK) rc = pr__static_solve(s, &cx, &it);
    if (rc != PR_OK) {
        pr__set_straight(s);
        return pr__fail(s, rc, "pr_prestress: continuation failed");
    }
    s->xc_to[0] = s->hd->xc[0]; s->xc_to[1] = s->hd->xc[1];
    s->qc_to[0] = s->hd->qc[0]; s->qc_to[1] = s->hd->qc[1];
    s->hd->t = s->hd->t_c = PHOTOROD_R(0);
    s->err = PR_OK;
    return PR_OK;
}

/* ==== accessors ============================================================ */
PHOTOROD_DEF pr_real pr_time(const pr_sim *s) { return s ? s->hd->t : PHOTOROD_R(0); }
PHOTOROD_DEF int pr_segments(const pr_sim *s) { return s ? s->n : 0; }
PHOTOROD_DEF const pr_scene *pr_sim_scene(const pr_sim *s) { return s ? &s->sc : 0; }

static void pr__v3_out(const pr_vec3 *v, int count, pr_real *out)
{
    int i;
    for (i = 0; i < count; i++) { out[3 * i] = v[i].x; out[3 * i + 1] = v[i].y; out[3 * i + 2] = v[i].z; }
}
PHOTOROD_DEF int pr_nodes(const pr_sim *s, pr_real *xyz)
{
    if (!s || !xyz) return PR_ERR_ARG;
    pr__v3_out(s->x, s->n + 1, xyz);
    return PR_OK;
}
PHOTOROD_DEF int pr_velocities(const pr_sim *s, pr_real *v)
{
    if (!s || !v) return PR_ERR_ARG;
    pr__v3_out(s->v, s->n + 1, v);
    return PR_OK;
}
PHOTOROD_DEF int pr_angular_velocities(const pr_sim *s, pr_real *w)
{
    if (!s || !w) return PR_ERR_ARG;
    pr__v3_out(s->w, s->n, w);
    return PR_OK;
}
PHOTOROD_DEF int pr_frames(const pr_sim *s, pr_quat *q)
{
    if (!s || !q) return PR_ERR_ARG;
    memcpy(q, s->q, (size_t)s->n * sizeof(pr_quat));
    return PR_OK;
}
PHOTOROD_DEF int pr_internal_forces(const pr_sim *s, pr_vec3 *f)
{
    if (!s || !f) return PR_ERR_ARG;
    memcpy(f, s->lam, (size_t)s->n * sizeof(pr_vec3));
    return PR_OK;
}
PHOTOROD_DEF int pr_curvatures(const pr_sim *s, pr_vec3 *kappa, pr_vec3 *kappa0)
{
    int j;
    if (!s) return PR_ERR_ARG;
    for (j = 0; j <= s->n; j++) {
        pr_quat qa, qb;
        int ia, ib;
        pr_real ell;
        pr__joint jt;
        if (kappa0) kappa0[j] = s->kappa0[j];
        if (!kappa) continue;
        if (!pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell)) { kappa[j] = pr_v3(0, 0, 0); continue; }
        pr__joint_eval(s, qa, qb, ell, s->kappa0[j], 0, &jt);
        kappa[j] = jt.kappa;
    }
    return PR_OK;
}
PHOTOROD_DEF int pr_set_kappa0(pr_sim *s, const pr_vec3 *k0)
{
    int j;
    if (!s || !k0) return PR_ERR_ARG;
    for (j = 0; j <= s->n; j++)
        if (!pr__v3_finite(k0[j])) return pr__fail(s, PR_ERR_VALUE, "pr_set_kappa0: not finite");
    memcpy(s->kappa0, k0, (size_t)(s->n + 1) * sizeof(pr_vec3));
    return PR_OK;
}
/* The force a held end applies to its node: the node balance
 * clamp force + internal force + drag share + weight share = 0 (the held
 * node does not move). */
static pr_vec3 pr__end_force(const pr_sim *s, int e)
{
    int i = e == 0 ? 0 : s->n;
    pr_vec3 f;
    if (!s->end[e].pos_fixed) return pr_v3(0, 0, 0);
    /* the internal force pulls node 0 along +lambda_0, node n along -lambda_{n-1} */
    f = e == 0 ? pr_v3_scale(pr_v3_add(s->lam[0], s->Fnc[0]), -1) : pr_v3_sub(s->lam[s->n - 1], s->Fnc[i]);
    if (s->has_body_forces) f = pr_v3_sub(f, pr__node_body_force(s, i));
    return f;
}

PHOTOROD_DEF int pr_end_reactions(const pr_sim *s, pr_vec3 *F0, pr_vec3 *M0, pr_vec3 *FL, pr_vec3 *ML)
{
    int n;
    if (!s) return PR_ERR_ARG;
    n = s->n;
    if (F0) *F0 = pr__end_force(s, 0);
    if (FL) *FL = pr__end_force(s, 1);
    if (M0) {
        pr__joint jt;
        *M0 = pr_v3(0, 0, 0);
        if (s->end[0].rot_fixed) {
            pr__joint_eval(s, s->hd->qc[0], s->q[0], PHOTOROD_R(0.5) * s->h, s->kappa0[0], 0, &jt);
            *M0 = pr_q_rotate(s->q[0], jt.Tb);
        }
    }
    if (ML) {
        pr__joint jt;
        *ML = pr_v3(0, 0, 0);
        if (s->end[1].rot_fixed) {
            pr__joint_eval(s, s->q[n - 1], s->hd->qc[1], PHOTOROD_R(0.5) * s->h, s->kappa0[n], 0, &jt);
            *ML = pr_q_rotate(s->q[n - 1], jt.Ta);
        }
    }
    /* no non-finite value passes silently (float overflow of a huge load) */
    if ((F0 && !pr__v3_finite(*F0)) || (FL && !pr__v3_finite(*FL)) || (M0 && !pr__v3_finite(*M0)) ||
        (ML && !pr__v3_finite(*ML)))
        return PR_ERR_NONFINITE;
    return PR_OK;
}
PHOTOROD_DEF int pr_set_clamp(pr_sim *s, int end, pr_vec3 pos, pr_quat q)
{
    if (!s || end < 0 || end > 1) return PR_ERR_ARG;
    if (s->sc.free) return pr__fail(s, PR_ERR_BC, "pr_set_clamp: a free swimmer's body carries its clamps");
    if (!pr__v3_finite(pos) || !pr__finite(q.w) || !pr__finite(q.x) || !pr__finite(q.y) || !pr__finite(q.z) ||
        !(pr_q_norm(q) > PHOTOROD_R(0)))
        return pr__fail(s, PR_ERR_VALUE, "pr_set_clamp: position or frame not finite");
    s->xc_to[end] = pos;
    s->qc_to[end] = pr_q_normalize(q);
    return PR_OK;
}
PHOTOROD_DEF int pr_energies(const pr_sim *s, pr_real *elastic, pr_real *kin_t, pr_real *kin_r)
{
    int i, j;
    pr_real V = 0, T = 0, W = 0;
    if (!s) return PR_ERR_ARG;
    for (j = 0; j <= s->n; j++) {
        pr_quat qa, qb;
        int ia, ib;
        pr_real ell;
        pr__joint jt;
        if (!pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell)) continue;
        pr__joint_eval(s, qa, qb, ell, s->kappa0[j], 0, &jt);
        V += jt.energy;
    }
    /* the kinetic energy the model carries: none for the inertia it leaves out */
    for (i = 0; i <= s->n && s->mline > PHOTOROD_R(0); i++)
        T += PHOTOROD_R(0.5) * pr__node_mass(s, i) * pr_v3_dot(s->v[i], s->v[i]);
    for (i = 0; i < s->n && s->jline[0] > PHOTOROD_R(0); i++) {
        pr_real Jd[3];
        Jd[0] = s->jline[0] * s->h; Jd[1] = s->jline[1] * s->h; Jd[2] = s->jline[2] * s->h;
        W += PHOTOROD_R(0.5) * pr_v3_dot(s->w[i], pr__v3_mulc(s->w[i], Jd));
    }
    if (elastic) *elastic = V;
    if (kin_t) *kin_t = T;
    if (kin_r) *kin_r = W;
    return pr__finite(V) && pr__finite(T) && pr__finite(W) ? PR_OK : PR_ERR_NONFINITE;
}
PHOTOROD_DEF int pr_set_state(pr_sim *s, const pr_real *xyz, const pr_quat *q, const pr_real *v, const pr_real *w)
{
    int i;
    if (!s || !xyz || !q) return PR_ERR_ARG;
    for (i = 0; i < 3 * (s->n + 1); i++)
        if (!pr__finite(xyz[i]) || (v && !pr__finite(v[i]))) return pr__fail(s, PR_ERR_VALUE, "pr_set_state: not finite");
    for (i = 0; i < s->n; i++)
        if (!pr__finite(q[i].w) || !pr__finite(q[i].x) || !pr__finite(q[i].y) || !pr__finite(q[i].z) ||
            !(pr_q_norm(q[i]) > PHOTOROD_R(0)) || (w && (!pr__finite(w[3 * i]) || !pr__finite(w[3 * i + 1]) ||
                                                      !pr__finite(w[3 * i + 2]))))
            return pr__fail(s, PR_ERR_VALUE, "pr_set_state: not finite");
    for (i = 0; i <= s->n; i++) {
        s->x[i] = s->x1[i] = pr_v3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        s->v[i] = s->v1[i] = v ? pr_v3(v[3 * i], v[3 * i + 1], v[3 * i + 2]) : pr_v3(0, 0, 0);
        s->Fnc[i] = pr_v3(0, 0, 0);
    }
    for (i = 0; i < s->n; i++) {
        s->q[i] = s->q1[i] = pr_q_normalize(q[i]);
        s->w[i] = s->w1[i] = w ? pr_v3(w[3 * i], w[3 * i + 1], w[3 * i + 2]) : pr_v3(0, 0, 0);
    }
    /* forces at the new state, for the trapezoidal part of the next step */
    {
        pr__ctx cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
        pr__trial_from_state(s);
        pr__assemble(s, &cx, 0);
        memcpy(s->Tnc, s->Tnew, (size_t)s->n * sizeof(pr_vec3));
    }
    s->hd->have_prev = 0;
    return PR_OK;
}
PHOTOROD_DEF int pr_get_stats(const pr_sim *s, pr_stats *st)
{
    if (!s || !st) return PR_ERR_ARG;
    *st = s->st;
    return PR_OK;
}
PHOTOROD_DEF int pr_last_error(const pr_sim *s, const char **detail)
{
    if (!s) return PR_ERR_ARG;
    if (detail) *detail = s->detail ? s->detail : "";
    return s->err;
}

/* ==== propulsion (PHYSICS.md section 6) =================================== */
PHOTOROD_DEF int pr_propulsive_force(const pr_sim *s, pr_vec3 *F)
{
    int i;
    if (!s || !F) return PR_ERR_ARG;
    *F = pr_v3(0, 0, 0);
    for (i = 0; i <= s->n; i++) *F = pr_v3_add(*F, s->Fnc[i]);
    return pr__v3_finite(*F) ? PR_OK : PR_ERR_NONFINITE;
}
PHOTOROD_DEF int pr_drag_force(const pr_sim *s, const pr_real *v, pr_vec3 *F)
{
    int i;
    if (!s || !v || !F) return PR_ERR_ARG;
    *F = pr_v3(0, 0, 0);
    for (i = 0; i < s->n; i++) {
        pr_vec3 vbar = pr_v3((v[3 * i] + v[3 * i + 3]) * PHOTOROD_R(0.5), (v[3 * i + 1] + v[3 * i + 4]) * PHOTOROD_R(0.5),
                             (v[3 * i + 2] + v[3 * i + 5]) * PHOTOROD_R(0.5));
        *F = pr_v3_add(*F, pr__segment_drag(s, vbar, pr_q_rotate(s->q[i], pr_v3(0, 0, 1))));
    }
    return pr__v3_finite(*F) ? PR_OK : PR_ERR_NONFINITE;
}
PHOTOROD_DEF pr_real pr_bead_drag(const pr_scene *sc)
{
    if (!sc) return PHOTOROD_R(0);
    if (sc->bead_radius > PHOTOROD_R(0)) return PHOTOROD_R(6) * PHOTOROD_PI * sc->mu * sc->bead_radius;
    return sc->bead_drag;
}
PHOTOROD_DEF int pr_bead(const pr_sim *s, pr_vec3 *position, pr_vec3 *velocity)
{
    pr_vec3 F, V;
    pr_real Cb;
    if (!s) return PR_ERR_ARG;
    pr_propulsive_force(s, &F);
    Cb = pr_bead_drag(&s->sc);
    V = Cb > PHOTOROD_R(0) ? pr_v3_scale(F, -PHOTOROD_R(1) / Cb) : pr_v3(0, 0, 0);
    if (s->sc.free) pr_body(s, 0, 0, &V, 0);
    if (position) *position = s->hd->bead;
    if (velocity) *velocity = V;
    return pr__v3_finite(V) && pr__v3_finite(s->hd->bead) ? PR_OK : PR_ERR_NONFINITE;
}

/* ==== the free swimmer (PHYSICS.md section 12) ============================= */
/* the body as pr__body_init will set it, if it is not set yet */
static void pr__body_pose(const pr_sim *s, pr_vec3 *c, pr_quat *q)
{
    if (s->hd->body_set) { *c = pr__body_centre(s, s->hd->bc, s->hd->bq); *q = s->hd->bq; return; }
    *c = pr_v3_sub(s->hd->xc[0], pr_v3_scale(pr_q_rotate(s->hd->qc[0], pr_v3(0, 0, 1)), s->sc.bead_radius));
    q->w = PHOTOROD_R(1); q->x = q->y = q->z = PHOTOROD_R(0);
}

PHOTOROD_DEF int pr_body(const pr_sim *s, pr_vec3 *centre, pr_quat *frame, pr_vec3 *velocity, pr_vec3 *omega)
{
    pr_vec3 c;
    pr_quat q;
    if (!s) return PR_ERR_ARG;
    if (!s->sc.free) return PR_ERR_BC;
    pr__body_pose(s, &c, &q);
    if (centre) *centre = c;
    if (frame) *frame = q;
    if (s->hd->body_set) {
        pr_vec3 W = pr_q_rotate(s->hd->bq, s->hd->bw);
        if (velocity) *velocity = pr_v3_add(s->hd->bv, pr_v3_cross(W, pr_v3_sub(c, s->hd->bc)));
        if (omega) *omega = W;
    } else {
        if (velocity) *velocity = pr_v3(0, 0, 0);
        if (omega) *omega = pr_v3(0, 0, 0);
    }
    return PR_OK;
}

PHOTOROD_DEF int pr_body_load(pr_sim *s, pr_vec3 F, pr_vec3 T)
{
    if (!s) return PR_ERR_ARG;
    if (!s->sc.free) return pr__fail(s, PR_ERR_BC, "pr_body_load: the scene is not free");
    if (!pr__v3_finite(F) || !pr__v3_finite(T)) return pr__fail(s, PR_ERR_VALUE, "pr_body_load: not finite");
    s->bFext = F; s->bText = T;
    return PR_OK;
}

/* the rigid motion x -> c1 + R (x - c0) on a lab point, R v on a lab vector */
static pr_vec3 pr__rigid_point(pr_vec3 x, pr_vec3 c0, pr_vec3 c1, pr_quat R)
{
    return pr_v3_add(c1, pr_q_rotate(R, pr_v3_sub(x, c0)));
}

PHOTOROD_DEF int pr_body_place(pr_sim *s, pr_vec3 centre, pr_quat frame)
{
    pr__head *hd;
    pr_vec3 c0;
    pr_quat q0, R;
    int i, e;
    if (!s) return PR_ERR_ARG;
    if (!s->sc.free) return pr__fail(s, PR_ERR_BC, "pr_body_place: the scene is not free");
    if (!pr__v3_finite(centre) || !pr__finite(frame.w) || !pr__finite(frame.x) || !pr__finite(frame.y) ||
        !pr__finite(frame.z) || !(pr_q_norm(frame) > PHOTOROD_R(0)) || !pr__finite(pr_q_norm(frame)))
        return pr__fail(s, PR_ERR_VALUE, "pr_body_place: centre or frame not finite (or its norm not)");
    hd = s->hd;
    if (!hd->body_set) pr__body_init(s);
    c0 = pr__body_centre(s, hd->bc, hd->bq); q0 = hd->bq;
    R = pr_q_normalize(pr_q_mul(pr_q_normalize(frame), pr_q_conj(q0)));
    /* lab points and vectors turn and move; body components (omega, the
     * segment torques, the body light) stay as they are */
    for (i = 0; i <= s->n; i++) {
        s->x[i] = pr__rigid_point(s->x[i], c0, centre, R);
        s->x1[i] = pr__rigid_point(s->x1[i], c0, centre, R);
        s->v[i] = pr_q_rotate(R, s->v[i]); s->v1[i] = pr_q_rotate(R, s->v1[i]);
        s->Fnc[i] = pr_q_rotate(R, s->Fnc[i]);
    }
    for (i = 0; i < s->n; i++) {
        s->q[i] = pr_q_normalize(pr_q_mul(R, s->q[i])); s->q1[i] = pr_q_normalize(pr_q_mul(R, s->q1[i]));
        s->lam[i] = pr_q_rotate(R, s->lam[i]); s->lam1[i] = pr_q_rotate(R, s->lam1[i]);
    }
    for (e = 0; e < 2; e++) {
        hd->xc[e] = pr__rigid_point(hd->xc[e], c0, centre, R); hd->qc[e] = pr_q_normalize(pr_q_mul(R, hd->qc[e]));
        s->xc_to[e] = hd->xc[e]; s->qc_to[e] = hd->qc[e];
    }
    hd->bc1 = pr__rigid_point(hd->bc1, c0, centre, R);
    hd->bc0 = pr__rigid_point(hd->bc0, c0, centre, R);
    hd->bc = pr__rigid_point(hd->bc, c0, centre, R);
    hd->bq = pr_q_normalize(frame);
    hd->bq1 = pr_q_normalize(pr_q_mul(R, hd->bq1));
    hd->bv = pr_q_rotate(R, hd->bv);
    hd->bF = pr_q_rotate(R, hd->bF); hd->bT = pr_q_rotate(R, hd->bT); hd->bM = pr_q_rotate(R, hd->bM);
    hd->bead = pr_v3_sub(centre, hd->bc0);
    return PR_OK;
}

/* ==== the flow the fiber drives (PHYSICS.md section 13) ==================== */

/* asinh(z) for z >= 0 without a libm call beyond log and sqrt: the series
 * below 0.01 (log(1 + z) would lose the digits of a small z) */
static pr_real pr__asinh_pos(pr_real z)
{
    if (z < PHOTOROD_R(0.01)) {
        pr_real z2 = z * z;
        return z * (PHOTOROD_R(1) - z2 * (PHOTOROD_R(1) / 6 - z2 * (PHOTOROD_R(3) / 40 - z2 * PHOTOROD_R(5) / 112)));
    }
    return PHOTOROD_LOG(z + PHOTOROD_SQRT(z * z + PHOTOROD_R(1)));
}

/* The regularized Stokeslet of a point force g at distance r = x - y, times
 * 8 pi mu (section 13.1): [g (r^2 + 2 e2) + r (r . g)] / (r^2 + e2)^(3/2),
 * e2 = eps^2. */
static pr_vec3 pr__stokeslet(pr_vec3 r, pr_vec3 g, pr_real e2)
{
    pr_real r2 = pr_v3_dot(r, r), rho2 = r2 + e2, rho3 = rho2 * PHOTOROD_SQRT(rho2);
    return pr_v3_scale(pr_v3_add(pr_v3_scale(g, r2 + PHOTOROD_R(2) * e2), pr_v3_scale(r, pr_v3_dot(r, g))), PHOTOROD_R(1) / rho3);
}

/* The same integrated along a segment from a, unit tangent t, length len,
 * with the force per length phi, in closed form (section 13.1); w = x - a.
 * With sigma the distance along t from the foot of x, c^2 = |w_perp|^2 + e2,
 * rho^2 = sigma^2 + c^2, the four integrals over sigma in [-w.t, len - w.t]:
 *   I1 = int 1/rho, I3 = int 1/rho^3, J3 = int sigma/rho^3, K3 = int sigma^2/rho^3 = I1 - c^2 I3,
 * I1, I3 and J3 written without the cancellation of a far point's nearly
 * equal end values. */
static pr_vec3 pr__stokeslet_line(pr_vec3 w, pr_vec3 t, pr_real len, pr_vec3 phi, pr_real e2)
{
    pr_real wt = pr_v3_dot(w, t);
    pr_vec3 wp = pr_v3_sub(w, pr_v3_scale(t, wt));
    pr_real c2 = pr_v3_dot(wp, wp) + e2, c = PHOTOROD_SQRT(c2);
    pr_real s0 = -wt, s1 = len - wt;
    pr_real r0 = PHOTOROD_SQRT(s0 * s0 + c2), r1 = PHOTOROD_SQRT(s1 * s1 + c2);
    pr_real I1, I3, J3, K3, tp = pr_v3_dot(t, phi), wpp = pr_v3_dot(wp, phi);
    if (s0 * s1 > PHOTOROD_R(0)) { /* x beyond an end of the segment: both ends on one side */
        pr_real d = s1 * r0 + s0 * r1;  /* no cancellation: s0, s1 of one sign */
        I1 = pr__asinh_pos(len * (s1 + s0) / d);
        I3 = len * (s1 + s0) / (d * r0 * r1);
    } else { /* x beside the segment: the ends on either side of its foot */
        I1 = pr__asinh_pos(s1 / c) + pr__asinh_pos(-s0 / c);
        I3 = (s1 / r1 - s0 / r0) / c2;
    }
    J3 = len * (s1 + s0) / ((r0 + r1) * r0 * r1);
    K3 = I1 - c2 * I3;
    {
        pr_vec3 u = pr_v3_scale(phi, I1 + e2 * I3);
        u = pr_v3_add(u, pr_v3_scale(wp, wpp * I3));
        u = pr_v3_sub(u, pr_v3_scale(pr_v3_add(pr_v3_scale(wp, tp), pr_v3_scale(t, wpp)), J3));
        return pr_v3_add(u, pr_v3_scale(t, tp * K3));
    }
}

/* A regularized Stokeslet at y above a no-slip plane with unit normal n
 * (toward the fluid), height hgt = (y - p) . n > 0, and its image system
 * (section 13.2), times 8 pi mu; r = x - y. The images sit at
 * y* = y - 2 hgt n: minus the Stokeslet, a potential dipole, a Stokeslet
 * doublet and a rotlet, each regularized with the same eps, so that on the
 * plane (|x - y| = |x - y*|) they cancel the Stokeslet exactly. */
static pr_vec3 pr__stokeslet_wall(pr_vec3 r, pr_vec3 g, pr_real e2, pr_vec3 n, pr_real hgt)
{
    pr_vec3 R = pr_v3_add(r, pr_v3_scale(n, PHOTOROD_R(2) * hgt)); /* x - y* */
    pr_real rho2 = pr_v3_dot(R, R) + e2, irho = PHOTOROD_R(1) / PHOTOROD_SQRT(rho2);
    pr_real i3 = irho * irho * irho, i5 = i3 * irho * irho;
    pr_real gn = pr_v3_dot(g, n), Rn = pr_v3_dot(R, n);
    pr_vec3 gm = pr_v3_sub(g, pr_v3_scale(n, PHOTOROD_R(2) * gn)); /* the mirrored force M g */
    pr_vec3 gpar = pr_v3_sub(g, pr_v3_scale(n, gn));               /* its part along the plane */
    pr_real Rgm = pr_v3_dot(R, gm), gmn = pr_v3_dot(gm, n);
    /* Q (M g): the potential dipole, 2 (1/rho^3 - 3 e2/rho^5) M g - 6 R (R . M g)/rho^5 */
    pr_vec3 Q = pr_v3_sub(pr_v3_scale(gm, PHOTOROD_R(2) * (i3 - PHOTOROD_R(3) * e2 * i5)), pr_v3_scale(R, PHOTOROD_R(6) * Rgm * i5));
    /* D: the Stokeslet doublet sum_k (M g)_k d/dR_k (S(R) n) */
    pr_vec3 D = pr_v3_scale(n, -Rgm * (i3 + PHOTOROD_R(3) * e2 * i5));
    pr_vec3 u;
    D = pr_v3_add(D, pr_v3_scale(pr_v3_add(pr_v3_scale(gm, Rn), pr_v3_scale(R, gmn)), i3));
    D = pr_v3_sub(D, pr_v3_scale(R, PHOTOROD_R(3) * Rn * Rgm * i5));
    u = pr_v3_sub(pr__stokeslet(r, g, e2), pr__stokeslet(R, g, e2));
    u = pr_v3_add(u, pr_v3_scale(pr_v3_sub(pr_v3_scale(Q, PHOTOROD_R(0.5) * hgt), D), PHOTOROD_R(2) * hgt));
    /* the rotlet that the regularization needs for forces along the plane */
    u = pr_v3_add(u, pr_v3_scale(pr_v3_sub(pr_v3_scale(gpar, Rn), pr_v3_scale(n, pr_v3_dot(R, gpar))),
                                 PHOTOROD_R(6) * hgt * e2 * i5));
    return u;
}

/* The flow options resolved: blob size, the plane (unit normal), points per segment. */
typedef struct pr__flow {
    pr_real e2, mu8;   /* eps^2 [m^2]; 8 pi mu [Pa s] */
    int wall, m;       /* the plane on; Gauss points per segment */
    pr_vec3 p, nrm;    /* a point of the plane, its unit normal */
    pr_real gx[64], gw[64]; /* Gauss-Legendre points in [0, 1] and weights (sum 1) */
} pr__flow;

/* Gauss-Legendre points and weights on [0, 1] by Newton on P_m (m <= 64) */
static void pr__gauss_legendre(int m, pr_real *x, pr_real *w)
{
    int i, k, it;
    for (i = 0; i < m; i++) {
        pr_real z = PHOTOROD_COS(PHOTOROD_PI * (PHOTOROD_R(i) + PHOTOROD_R(0.75)) / (PHOTOROD_R(m) + PHOTOROD_R(0.5)));
        pr_real dp = PHOTOROD_R(1);
        for (it = 0; it < 100; it++) {
            pr_real p0 = PHOTOROD_R(1), p1 = z, dz;
            for (k = 2; k <= m; k++) {
                pr_real p2 = ((PHOTOROD_R(2 * k - 1)) * z * p1 - PHOTOROD_R(k - 1) * p0) / PHOTOROD_R(k);
                p0 = p1; p1 = p2;
            }
            if (m == 1) { p1 = z; p0 = PHOTOROD_R(1); }
            dp = PHOTOROD_R(m) * (z * p1 - p0) / (z * z - PHOTOROD_R(1));
            dz = p1 / dp;
            z -= dz;
            if (PHOTOROD_FABS(dz) <= PHOTOROD_R(4) * PHOTOROD_EPS) break;
        }
        x[i] = PHOTOROD_R(0.5) * (PHOTOROD_R(1) - z);
        w[i] = PHOTOROD_R(1) / ((PHOTOROD_R(1) - z * z) * dp * dp);
    }
}

/* opts checked and resolved against the fiber radius (0 if no sim), mu and
 * the segment length seg (0: point forces, no Gauss points needed) */
static int pr__flow_setup(const pr_flow_opts *o, pr_real radius, pr_real mu, pr_real seg, pr__flow *fl)
{
    pr_flow_opts d = pr_flow_defaults();
    pr_real eps, nn;
    if (!o) o = &d;
    if (!pr__finite(o->eps) || o->eps < PHOTOROD_R(0) || (o->wall != 0 && o->wall != 1)) return PR_ERR_ARG;
    if (o->wall_points < 0 || o->wall_points > 64) return PR_ERR_ARG;
    eps = o->eps > PHOTOROD_R(0) ? o->eps : radius;
    if (!(eps > PHOTOROD_R(0))) return PR_ERR_ARG;
    if (!(mu > PHOTOROD_R(0)) || !pr__finite(mu)) return PR_ERR_VALUE; /* no fluid */
    fl->e2 = eps * eps;
    fl->mu8 = PHOTOROD_R(8) * PHOTOROD_PI * mu;
    fl->wall = o->wall;
    fl->m = 0;
    /* eps^2 and eps^3 (the kernels' 1 / rho^3 at a force) representable */
    if (!(fl->e2 >= PHOTOROD__REAL_MIN) || !pr__finite(fl->e2 * eps) || !(fl->e2 * eps >= PHOTOROD__REAL_MIN))
        return PR_ERR_ARG;
    if (!fl->wall) return PR_OK;
    nn = pr_v3_norm(o->wall_normal);
    if (!pr__v3_finite(o->wall_point) || !(nn > PHOTOROD_R(0)) || !pr__finite(nn)) return PR_ERR_ARG;
    fl->p = o->wall_point;
    fl->nrm = pr_v3_scale(o->wall_normal, PHOTOROD_R(1) / nn);
    if (!(seg > PHOTOROD_R(0))) return PR_OK; /* point forces (pr_stokeslets): no segments to sample */
    fl->m = o->wall_points;
    if (fl->m == 0) { /* about one point per 2 eps along a segment */
        pr_real per = seg / (PHOTOROD_R(2) * eps);
        fl->m = per < PHOTOROD_R(2) ? 2 : per > PHOTOROD_R(64) ? 64 : (int)per + 1;
        if (fl->m > 64) fl->m = 64;
    }
    pr__gauss_legendre(fl->m, fl->gx, fl->gw);
    return PR_OK;
}

/* height of y above the plane (> 0: the fluid side) */
static pr_real pr__flow_height(const pr__flow *fl, pr_vec3 y) { return pr_v3_dot(pr_v3_sub(y, fl->p), fl->nrm); }

/* segment i: its ends a, b and the force g it exerts on the fluid */
static void pr__flow_segment(const pr_sim *s, int i, pr_vec3 *a, pr_vec3 *b, pr_vec3 *g)
{
    pr_vec3 vbar = pr_v3_scale(pr_v3_add(s->v[i], s->v[i + 1]), PHOTOROD_R(0.5));
    *a = s->x[i];
    *b = s->x[i + 1];
    *g = pr_v3_scale(pr__segment_drag(s, vbar, pr_q_rotate(s->q[i], pr_v3(0, 0, 1))), -PHOTOROD_R(1));
}

/* u [m/s] at count <= PR__FLOW_BLOCK points x (3 count values) from the whole
 * fiber. Segments outermost, so that each segment's force and chord are
 * computed once per block of points, not once per point; each point still
 * sums the segments in order. Returns 0 if a value is not finite. */
#define PR__FLOW_BLOCK 32
static int pr__flow_block(const pr_sim *s, const pr__flow *fl, const pr_real *x, int count, pr_real *u)
{
    pr_vec3 xp[PR__FLOW_BLOCK], acc[PR__FLOW_BLOCK];
    int fluid[PR__FLOW_BLOCK]; /* 0: behind the wall, at rest */
    int i, j, p, ok = 1;
    for (p = 0; p < count; p++) {
        xp[p] = pr_v3(x[3 * p], x[3 * p + 1], x[3 * p + 2]);
        acc[p] = pr_v3(0, 0, 0);
        fluid[p] = !fl->wall || pr__flow_height(fl, xp[p]) >= PHOTOROD_R(0);
    }
    for (i = 0; i < s->n; i++) {
        pr_vec3 a, b, g, ab, t, phi;
        pr_real len;
        pr__flow_segment(s, i, &a, &b, &g);
        ab = pr_v3_sub(b, a);
        len = pr_v3_norm(ab);
        if (!fl->wall) { /* the uniform line of forces, in closed form */
            if (!(len > PHOTOROD_R(0))) continue;
            t = pr_v3_scale(ab, PHOTOROD_R(1) / len);
            phi = pr_v3_scale(g, PHOTOROD_R(1) / len);
            for (p = 0; p < count; p++)
                acc[p] = pr_v3_add(acc[p], pr__stokeslet_line(pr_v3_sub(xp[p], a), t, len, phi, fl->e2));
            continue;
        }
        for (j = 0; j < fl->m; j++) { /* point blobs at the Gauss points, each with its images */
            pr_vec3 y = pr_v3_add(a, pr_v3_scale(ab, fl->gx[j])), gj = pr_v3_scale(g, fl->gw[j]);
            pr_real hgt = pr__flow_height(fl, y);
            for (p = 0; p < count; p++)
                if (fluid[p]) acc[p] = pr_v3_add(acc[p], pr__stokeslet_wall(pr_v3_sub(xp[p], y), gj, fl->e2, fl->nrm, hgt));
        }
    }
    for (p = 0; p < count; p++) {
        pr_vec3 v = pr_v3_scale(acc[p], PHOTOROD_R(1) / fl->mu8);
        u[3 * p] = v.x; u[3 * p + 1] = v.y; u[3 * p + 2] = v.z;
        ok &= pr__v3_finite(v);
    }
    return ok;
}

PHOTOROD_DEF pr_flow_opts pr_flow_defaults(void)
{
    pr_flow_opts o;
    memset(&o, 0, sizeof o);
    return o;
}

/* the points: non-NULL if count > 0, finite; 3 count fits an int */
static int pr__points_ok(const pr_real *x, int count)
{
    int i;
    if (count < 0 || count > INT_MAX / 3 || (count > 0 && !x)) return 0;
    for (i = 0; i < 3 * count; i++) if (!pr__finite(x[i])) return 0;
    return 1;
}

PHOTOROD_DEF int pr_flow_velocity(const pr_sim *s, const pr_real *points, int count, pr_real *u,
                                  const pr_flow_opts *opts)
{
    pr__flow fl;
    int i, rc, bad = 0;
    pr_real radius;
    if (!s || !pr__points_ok(points, count) || (count > 0 && !u)) return PR_ERR_ARG;
    radius = PHOTOROD_SQRT(s->props.area / PHOTOROD_PI);
    rc = pr__flow_setup(opts, radius, s->sc.mu, s->h, &fl);
    if (rc != PR_OK) return rc;
    if (fl.wall)
        for (i = 0; i <= s->n; i++) if (!(pr__flow_height(&fl, s->x[i]) > PHOTOROD_R(0))) return PR_ERR_VALUE;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 2) reduction(| : bad)
#endif
    for (i = 0; i < count; i += PR__FLOW_BLOCK) { /* blocks of points; dynamic: a thread on a busy core */
        int m = count - i < PR__FLOW_BLOCK ? count - i : PR__FLOW_BLOCK;
        bad |= !pr__flow_block(s, &fl, points + 3 * i, m, u + 3 * i);
    }
    return bad ? PR_ERR_NONFINITE : PR_OK;
}

PHOTOROD_DEF int pr_flow_forces(const pr_sim *s, pr_vec3 *centre, pr_vec3 *g)
{
    int i;
    if (!s) return PR_ERR_ARG;
    for (i = 0; i < s->n; i++) {
        pr_vec3 a, b, gi;
        pr__flow_segment(s, i, &a, &b, &gi);
        if (centre) centre[i] = pr_v3_scale(pr_v3_add(a, b), PHOTOROD_R(0.5));
        if (g) g[i] = gi;
    }
    return PR_OK;
}

PHOTOROD_DEF int pr_flow_power(const pr_sim *s, pr_real *P)
{
    int i;
    pr_real sum = PHOTOROD_R(0);
    if (!s || !P) return PR_ERR_ARG;
    for (i = 0; i < s->n; i++) {
        pr_vec3 a, b, g;
        pr__flow_segment(s, i, &a, &b, &g);
        sum += pr_v3_dot(g, pr_v3_scale(pr_v3_add(s->v[i], s->v[i + 1]), PHOTOROD_R(0.5)));
    }
    *P = sum;
    return pr__finite(sum) ? PR_OK : PR_ERR_NONFINITE;
}

PHOTOROD_DEF int pr_stokeslets(const pr_real *y, const pr_real *g, int nforces, pr_real mu, const pr_flow_opts *opts,
                               const pr_real *x, int count, pr_real *u)
{
    pr__flow fl;
    int i, k, rc, bad = 0;
    if (!pr__points_ok(y, nforces) || !pr__points_ok(g, nforces) || !pr__points_ok(x, count) || (count > 0 && !u) || !opts)
        return PR_ERR_ARG;
    rc = pr__flow_setup(opts, PHOTOROD_R(0), mu, PHOTOROD_R(0), &fl);
    if (rc != PR_OK) return rc;
    if (fl.wall)
        for (k = 0; k < nforces; k++)
            if (!(pr__flow_height(&fl, pr_v3(y[3 * k], y[3 * k + 1], y[3 * k + 2])) > PHOTOROD_R(0))) return PR_ERR_VALUE;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 64) private(k) reduction(| : bad)
#endif
    for (i = 0; i < count; i++) {
        pr_vec3 xi = pr_v3(x[3 * i], x[3 * i + 1], x[3 * i + 2]), v = pr_v3(0, 0, 0);
        if (!fl.wall || pr__flow_height(&fl, xi) >= PHOTOROD_R(0))
            for (k = 0; k < nforces; k++) {
                pr_vec3 yk = pr_v3(y[3 * k], y[3 * k + 1], y[3 * k + 2]), gk = pr_v3(g[3 * k], g[3 * k + 1], g[3 * k + 2]);
                pr_vec3 r = pr_v3_sub(xi, yk);
                v = pr_v3_add(v, fl.wall ? pr__stokeslet_wall(r, gk, fl.e2, fl.nrm, pr__flow_height(&fl, yk))
                                         : pr__stokeslet(r, gk, fl.e2));
            }
        v = pr_v3_scale(v, PHOTOROD_R(1) / fl.mu8);
        u[3 * i] = v.x; u[3 * i + 1] = v.y; u[3 * i + 2] = v.z;
        bad |= !pr__v3_finite(v);
    }
    return bad ? PR_ERR_NONFINITE : PR_OK;
}

/* ==== the motion tracker (PHYSICS.md section 7) =========================== */
PHOTOROD_DEF const char *pr_motion_name(int motion)
{
    switch (motion) {
    case PR_MOTION_STATIONARY: return "photo-stationary";
    case PR_MOTION_FLAPPING: return "flapping";
    case PR_MOTION_WHIRLING: return "whirling";
    case PR_MOTION_COUPLED: return "coupled-flapping-whirling";
    case PR_MOTION_IRREGULAR: return "irregular";
    default: return "unknown";
    }
}

PHOTOROD_DEF int pr_radial_distance(const pr_sim *s, pr_real *r)
{
    int i;
    if (!s || !r) return PR_ERR_ARG;
    for (i = 0; i <= s->n; i++) r[i] = PHOTOROD_SQRT(s->x[i].y * s->x[i].y + s->x[i].z * s->x[i].z);
    return PR_OK;
}

/* At rest: slower than a thousandth of L per response time, the response
 * the slowest of the light's (1/tau) and the mechanics' rates, those of the
 * first clamped-clamped bending mode (PHYSICS.md section 8, beta L = 4.730):
 * with inertia (beta L)^2 sqrt(E I / (rho A)) / L^2 (681 1/s, 108 Hz, for
 * the seed's fiber), in a fluid (beta L)^4 E I / (C_n L^4) (61 1/s, 17 ms).
 * No single one can make the threshold degenerate (tau -> 0 made L / tau
 * huge and a moving fiber "at rest"). */
static pr_real pr__rest_speed(const pr_sim *s)
{
    const pr_real bl2 = PHOTOROD_R(22.3733); /* 4.7300^2 */
    pr_real L = s->sc.L, Bmin = s->B[0] < s->B[1] ? s->B[0] : s->B[1], rate = PHOTOROD_R(1) / s->sc.tau;
    if (s->mline > PHOTOROD_R(0)) {
        pr_real r = bl2 * PHOTOROD_SQRT(Bmin / s->mline) / (L * L);
        if (r < rate) rate = r;
    }
    if (s->Cn > PHOTOROD_R(0)) {
        pr_real r = bl2 * bl2 * Bmin / (s->Cn * L * L * L * L);
        if (r < rate) rate = r;
    }
    return PHOTOROD_R(1e-3) * L * rate;
}

PHOTOROD_DEF int pr_motion_init(pr_motion *m, const pr_sim *s, int node, pr_real t_transient)
{
    if (!m || !s || node > s->n || !pr__finite(t_transient)) return PR_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->node = node < 0 ? s->n / 2 : node;
    m->t_transient = t_transient;
    m->speed_tol = pr__rest_speed(s);
    return PR_OK;
}

static void pr__motion_event(pr_motion_events *e, pr_real t, pr_vec3 integral)
{
    int k = e->count % PHOTOROD_MOTION_EVENTS;
    e->t[k] = t;
    e->integral[k] = integral;
    e->count++;
}

/* the largest node speed, and the bulge: the node farthest from X (its
 * radius and its X) */
static void pr__motion_scan(const pr_sim *s, pr_real *speed, pr_real *rb, pr_real *xb)
{
    int i;
    *speed = PHOTOROD_R(0); *rb = PHOTOROD_R(-1); *xb = PHOTOROD_R(0);
    for (i = 0; i <= s->n; i++) {
        pr_real v = pr_v3_norm(s->v[i]);
        pr_real ri = PHOTOROD_SQRT(s->x[i].y * s->x[i].y + s->x[i].z * s->x[i].z);
        if (v > *speed) *speed = v;
        if (ri > *rb) { *rb = ri; *xb = s->x[i].x; }
    }
}

/* The turn between the two radial vectors, in (-pi, pi]; when they are
 * antiparallel to rounding (a planar motion crossing the axis in one step)
 * the sign of +-pi is noise: take the one back toward the last full turn,
 * so that flapping through the axis adds no turns. */
static pr_real pr__motion_turn(const pr_motion *m, pr_vec3 p)
{
    pr_real cr = m->p_prev.y * p.z - m->p_prev.z * p.y, dt_ = m->p_prev.y * p.y + m->p_prev.z * p.z;
    pr_real da = PHOTOROD_ATAN2(cr, dt_);
    if (dt_ < PHOTOROD_R(0) && PHOTOROD_FABS(cr) <= PHOTOROD_R(1e-3) * PHOTOROD_FABS(dt_))
        da = (m->angle > m->angle_last_turn ? PHOTOROD_R(-1) : PHOTOROD_R(1)) * PHOTOROD_FABS(da);
    return da;
}

/* restart the extremes at this sample (before and at the end of the transient) */
static void pr__motion_reset_extremes(pr_motion *m, pr_real r, pr_real rb, pr_real xb)
{
    m->turns_at_transient = m->angle;
    m->angle_last_turn = m->angle;
    m->r_min = m->r_max = r;
    m->rb_min = m->rb_max = rb;
    m->xb_min = m->xb_max = xb;
}

static void pr__motion_extremes(pr_motion *m, pr_real r, pr_real rb, pr_real xb)
{
    if (r < m->r_min) m->r_min = r;
    if (r > m->r_max) m->r_max = r;
    if (rb < m->rb_min) m->rb_min = rb;
    if (rb > m->rb_max) m->rb_max = rb;
    if (xb < m->xb_min) m->xb_min = xb;
    if (xb > m->xb_max) m->xb_max = xb;
}

/* the events of the sample (t, p) after (m->t, previous p): a full turn in
 * either sense since the last one, and y crossing its mean upward, each at
 * its interpolated time */
static void pr__motion_record(pr_motion *m, pr_real t, pr_vec3 p, pr_real a_prev, pr_real ymean)
{
    pr_real turn = PHOTOROD_R(2) * PHOTOROD_PI;
    if (PHOTOROD_FABS(m->angle - m->angle_last_turn) >= turn) {
        pr_real sgn = m->angle > m->angle_last_turn ? PHOTOROD_R(1) : PHOTOROD_R(-1);
        pr_real target = m->angle_last_turn + sgn * turn;
        pr_real f = (target - a_prev) / (m->angle - a_prev);
        pr__motion_event(&m->turns, m->t + f * (t - m->t), m->integral);
        m->angle_last_turn = target;
    }
    if (m->y_prev < ymean && p.y >= ymean) {
        pr_real f = (ymean - m->y_prev) / (p.y - m->y_prev);
        pr__motion_event(&m->flaps, m->t + f * (t - m->t), m->integral);
    }
}

PHOTOROD_DEF int pr_motion_update(pr_motion *m, const pr_sim *s, const pr_vec3 *quantity)
{
    pr_vec3 p;
    pr_real t, r, a_prev, speed, ymean, rb, xb;
    if (!m || !s || m->node > s->n) return PR_ERR_ARG;
    p = s->x[m->node];
    t = s->hd->t;
    pr__motion_scan(s, &speed, &rb, &xb);
    m->speed_last = speed;
    r = PHOTOROD_SQRT(p.y * p.y + p.z * p.z);
    if (!m->started) {
        m->started = 1;
        m->t = t; m->p_prev = p; m->y_prev = p.y;
        if (quantity) m->q_prev = *quantity;
        m->r_min = m->r_max = r;
        m->rb_min = m->rb_max = rb;
        m->xb_min = m->xb_max = xb;
        return PR_OK;
    }
    a_prev = m->angle;
    m->angle += pr__motion_turn(m, p);
    /* trapezoidal integral of the quantity */
    if (quantity) {
        m->integral = pr_v3_add(m->integral, pr_v3_scale(pr_v3_add(*quantity, m->q_prev), PHOTOROD_R(0.5) * (t - m->t)));
        m->q_prev = *quantity;
    }
    /* running mean of y (time-weighted) */
    m->y_mean_sum += PHOTOROD_R(0.5) * (p.y + m->p_prev.y) * (t - m->t);
    m->y_mean_t += t - m->t;
    ymean = m->y_mean_t > PHOTOROD_R(0) ? m->y_mean_sum / m->y_mean_t : PHOTOROD_R(0);
    if (t >= m->t_transient) {
        if (!m->measuring) { m->measuring = 1; pr__motion_reset_extremes(m, r, rb, xb); }
        m->samples++;
        pr__motion_extremes(m, r, rb, xb);
        pr__motion_record(m, t, p, a_prev, ymean);
    } else pr__motion_reset_extremes(m, r, rb, xb);
    m->y_prev = p.y;
    m->p_prev = p;
    m->t = t;
    return PR_OK;
}

/* frequency and its spread from the recorded events (whole periods) */
static int pr__motion_periods(const pr_motion_events *e, pr_motion_result *res)
{
    int n = e->count < PHOTOROD_MOTION_EVENTS ? e->count : PHOTOROD_MOTION_EVENTS, k, first = e->count - n;
    pr_real sum = PHOTOROD_R(0), sum2 = PHOTOROD_R(0), t0, t1, mean;
    if (n < 2) return 0;
    for (k = 1; k < n; k++) {
        pr_real a = e->t[(first + k - 1) % PHOTOROD_MOTION_EVENTS], b = e->t[(first + k) % PHOTOROD_MOTION_EVENTS];
        pr_real f = PHOTOROD_R(1) / (b - a);
        sum += f; sum2 += f * f;
    }
    t0 = e->t[first % PHOTOROD_MOTION_EVENTS];
    t1 = e->t[(first + n - 1) % PHOTOROD_MOTION_EVENTS];
    res->periods = n - 1;
    res->t_first = t0; res->t_last = t1;
    res->frequency = (pr_real)(n - 1) / (t1 - t0);
    mean = sum / (pr_real)(n - 1);
    res->frequency_spread = PHOTOROD_SQRT(PHOTOROD_FABS(sum2 / (pr_real)(n - 1) - mean * mean));
    res->mean_quantity = pr_v3_scale(pr_v3_sub(e->integral[(first + n - 1) % PHOTOROD_MOTION_EVENTS],
                                               e->integral[first % PHOTOROD_MOTION_EVENTS]), PHOTOROD_R(1) / (t1 - t0));
    return 1;
}

/* Classification: at rest if the fastest node is slower than speed_tol at
 * the last update and it has not turned twice since the transient (a fiber
 * just above a saddle-node on the circle of turned states turns through
 * slow spots where its speed dips below speed_tol: it is turning, not at
 * rest, wherever the run ends; issue 14's e = 0.01 rectangle);
 * turning if at least two full turns after the transient, then whirling when
 * the bulge radius (the largest node radius: the fiber's radius about X, not
 * the midpoint's, which moves along the fiber as the shape turns) holds
 * within 10% of its largest value (coupled flapping-whirling otherwise); flapping
 * if y crosses its mean periodically with less than 3/4 turn net (a motion
 * through the axis may end half a turn off);
 * irregular if moving otherwise, or if the periods spread by more than 10%;
 * unknown with fewer than 3 updates after t_transient. */
PHOTOROD_DEF int pr_motion_get(const pr_motion *m, pr_motion_result *res)
{
    pr_real turns;
    if (!m || !res) return PR_ERR_ARG;
    memset(res, 0, sizeof *res);
    turns = (m->angle - m->turns_at_transient) / (PHOTOROD_R(2) * PHOTOROD_PI);
    res->whirl_turns = turns;
    res->radius_min = m->r_min;
    res->radius_max = m->r_max;
    res->bulge_radius_min = m->rb_min;
    res->bulge_radius_max = m->rb_max;
    res->bulge_x_min = m->xb_min;
    res->bulge_x_max = m->xb_max;
    res->speed_end = m->speed_last;
    res->motion = PR_MOTION_UNKNOWN;
    if (!m->started || m->t < m->t_transient || m->samples < 3) return PR_OK; /* too little to tell */
    if (m->speed_last < m->speed_tol && PHOTOROD_FABS(turns) < PHOTOROD_R(2)) {
        res->motion = PR_MOTION_STATIONARY;
        return PR_OK;
    }
    if (PHOTOROD_FABS(turns) >= PHOTOROD_R(2) && pr__motion_periods(&m->turns, res)) {
        res->motion = (m->rb_max - m->rb_min) <= PHOTOROD_R(0.1) * m->rb_max ? PR_MOTION_WHIRLING : PR_MOTION_COUPLED;
    } else if (PHOTOROD_FABS(turns) < PHOTOROD_R(0.75) && m->flaps.count >= 3 && pr__motion_periods(&m->flaps, res)) {
        res->motion = PR_MOTION_FLAPPING;
    } else {
        if (!pr__motion_periods(&m->flaps, res)) pr__motion_periods(&m->turns, res);
        res->motion = PR_MOTION_IRREGULAR;
        return PR_OK;
    }
    if (res->frequency_spread > PHOTOROD_R(0.1) * res->frequency) res->motion = PR_MOTION_IRREGULAR;
    return PR_OK;
}

/* ==== stability (PHYSICS.md section 7) ====================================
 * The constrained eigenproblem of pr_stability_analysis, in the Newton
 * system's scaled unknowns (positions in L, rotations in radians,
 * multipliers in B/L^2) and order:
 *     [[Hs - s M, Gs^T], [Gs, 0]] [v; mu] = [M w; 0],
 * Hs = (L/B) H (B = min(B1, B2)) and Gs the scaled constraint rows, both
 * read off the static Newton matrix A = [[-Hns, -Gs^T], [Gs, 0]] (without the
 * Jacobian-only regularisations): Hs is minus the symmetric part of its
 * primal block. M = (h/L) I on the rotations, 0 elsewhere, so the scaled
 * eigenvalue is sigma L^2 / B. Clamped node rows and columns are the
 * identity (their displacement is 0).
 * Two degeneracies are removed exactly:
 *   - taut (a straight rod between clamps L apart): the axial components of
 *     the constraints sum to the fixed clamp distance, one of them is
 *     redundant and G loses a rank. The axial multiplier of the middle
 *     segment is then made soft (-a a^T in its diagonal block): its
 *     constraint still holds, implied by the others, so the eigenproblem is
 *     unchanged and the matrix regular.
 *   - the round-fiber null mode u (pr__null_mode): one more constraint
 *     b^T v = 0, b = M u, by bordering: two solves per iteration, and one
 *     more row in the inertia count.
 * Inertia: for G of full rank m, the KKT matrix K(s) has m + (eigenvalues
 * below s) negative eigenvalues (m + 1 + ... with the border), so a count of
 * the negative pivots of a symmetric factorisation K = L D L^T counts the
 * eigenvalues below s. The factorisation is frontal in blocks [x0 th0 la0 x1],
 * [th1 la1 x2], ..., [th_{n-1} la_{n-1} x_n], which couple only to their
 * neighbours, with Bunch-Parlett 1x1 / 2x2 pivots inside each block. */
#define PHOTOROD__EKW (PR_BAND_WIDTH + 1) /* stored diagonals of the symmetric matrix: kl + 1 */
#define PHOTOROD__FRONT (12 + PR_SEGMENT_UNKNOWNS + 1) /* largest front: block 0's 12 unknowns, the next block's 9, the border */

static int pr__var_kind(int k) { return (k % PR_SEGMENT_UNKNOWNS) / 3; } /* 0 position, 1 rotation, 2 multiplier */

/* the symmetric matrix K0 = K(0), K0(i, j) for any i, j (0 outside the band) */
static pr_real pr__ek(const pr_sim *s, int i, int j)
{
    if (i < j) { int t = i; i = j; j = t; }
    return i - j >= PHOTOROD__EKW ? PHOTOROD_R(0) : s->ek[(size_t)j * PHOTOROD__EKW + (size_t)(i - j)];
}
/* K(shift)(i, j) */
static pr_real pr__ek_shift(const pr_sim *s, int i, int j, pr_real shift)
{
    pr_real v = pr__ek(s, i, j);
    if (i == j && pr__var_kind(i) == 1) v -= shift * s->h / s->sc.L;
    return v;
}
static int pr__var_clamped(const pr_sim *s, int k) { return pr__var_kind(k) == 0 && pr__node_held(s, k / PR_SEGMENT_UNKNOWNS); }

/* The analysis asked for (pr_stability_opts, checked) and the static
 * context it reads the state in: the ends where they are, the committed
 * kappa0, no regularisation (it would shift the eigenvalues). */
typedef struct pr__eig { pr__ctx cx; int exclude, multipliers; } pr__eig;

/* The static multipliers (see pr_stability): every segment carries the same
 * force F (the node balances without drag or inertia), the one whose torques
 * h e3 x (R_i^T F) best balance the elastic torques T_i in the metric's
 * norm, sum_i |T_i + h e3 x R_i^T F|^2 -> min; the part of F the torques do
 * not determine (the tension of a straight rod) is kept from the mean of
 * the current internal forces. A free end carries no force: F = 0. Into lt;
 * needs the trial state. */
/* x = A^+ b for a symmetric 3x3 A (destroyed): the pseudo-inverse by a
 * Jacobi eigen-decomposition A = V diag(d) V^T, eigenvalues below
 * sqrt(eps) max(d) treated as zero (the directions b does not determine) */
static void pr__sym3_pinv_solve(pr_real A[3][3], const pr_real b[3], pr_real x[3])
{
    pr_real V[3][3], d[3], lmax = PHOTOROD_R(0), cut;
    int j, k, sweep;
    for (j = 0; j < 3; j++) for (k = 0; k < 3; k++) V[j][k] = j == k ? PHOTOROD_R(1) : PHOTOROD_R(0);
    for (sweep = 0; sweep < 30; sweep++) {
        pr_real off = PHOTOROD_FABS(A[0][1]) + PHOTOROD_FABS(A[0][2]) + PHOTOROD_FABS(A[1][2]);
        int p, q;
        if (!(off > PHOTOROD_EPS * PHOTOROD_EPS * (PHOTOROD_FABS(A[0][0]) + PHOTOROD_FABS(A[1][1]) + PHOTOROD_FABS(A[2][2]))))
            break;
        for (p = 0; p < 2; p++)
            for (q = p + 1; q < 3; q++) {
                pr_real th, tn, cs, sn, tau;
                if (A[p][q] == PHOTOROD_R(0)) continue;
                th = (A[q][q] - A[p][p]) / (PHOTOROD_R(2) * A[p][q]);
                tn = (th >= PHOTOROD_R(0) ? PHOTOROD_R(1) : PHOTOROD_R(-1)) /
                     (PHOTOROD_FABS(th) + PHOTOROD_SQRT(th * th + PHOTOROD_R(1)));
                cs = PHOTOROD_R(1) / PHOTOROD_SQRT(tn * tn + PHOTOROD_R(1)); sn = tn * cs; tau = sn / (PHOTOROD_R(1) + cs);
                for (k = 0; k < 3; k++) {
                    pr_real akp, akq;
                    if (k == p || k == q) continue;
                    akp = A[k][p]; akq = A[k][q];
                    A[k][p] = A[p][k] = akp - sn * (akq + tau * akp);
                    A[k][q] = A[q][k] = akq + sn * (akp - tau * akq);
                }
                A[p][p] -= tn * A[p][q]; A[q][q] += tn * A[p][q]; A[p][q] = A[q][p] = PHOTOROD_R(0);
                for (k = 0; k < 3; k++) {
                    pr_real vkp = V[k][p], vkq = V[k][q];
                    V[k][p] = vkp - sn * (vkq + tau * vkp);
                    V[k][q] = vkq + sn * (vkp - tau * vkq);
                }
            }
    }
    for (j = 0; j < 3; j++) { d[j] = A[j][j]; if (d[j] > lmax) lmax = d[j]; }
    cut = PHOTOROD_SQRT(PHOTOROD_EPS) * lmax;
    for (j = 0; j < 3; j++) x[j] = PHOTOROD_R(0);
    for (k = 0; k < 3; k++) {
        pr_real vb = V[0][k] * b[0] + V[1][k] * b[1] + V[2][k] * b[2];
        if (!(d[k] > cut)) continue;
        for (j = 0; j < 3; j++) x[j] += V[j][k] * vb / d[k];
    }
}

/* Under body forces the static internal force changes along the rod by the
 * loads passed (PHYSICS.md section 15.1): lambda_i = F + G_i with
 * G_i = sum of the body forces on the free nodes k > i. Adds G_i to lt,
 * less its mean when F came from the mean of the current forces. */
static void pr__eig_add_weights(pr_sim *s, int less_mean)
{
    pr_vec3 Gsum = pr_v3(0, 0, 0), G = pr_v3(0, 0, 0);
    int i;
    if (!s->has_body_forces) return;
    for (i = s->n - 1; i >= 0; i--) { /* s->Fnew[i] as scratch for G_i */
        if (!pr__node_held(s, i + 1)) G = pr_v3_add(G, pr__node_body_force(s, i + 1));
        s->Fnew[i] = G;
        Gsum = pr_v3_add(Gsum, G);
    }
    Gsum = less_mean ? pr_v3_scale(Gsum, PHOTOROD_R(1) / (pr_real)s->n) : pr_v3(0, 0, 0);
    for (i = 0; i < s->n; i++) s->lt[i] = pr_v3_add(s->lt[i], pr_v3_sub(s->Fnew[i], Gsum));
}

static void pr__eig_static_force(pr_sim *s, const pr__ctx *cx)
{
    pr_real A[3][3], b[3], x[3], h = s->h;
    pr_vec3 Fm = pr_v3(0, 0, 0), r;
    int i, j, k;
    for (i = 0; i < s->n; i++) Fm = pr_v3_add(Fm, s->lt[i]);
    Fm = pr_v3_scale(Fm, PHOTOROD_R(1) / (pr_real)s->n);
    if (!(s->end[0].pos_fixed && s->end[1].pos_fixed)) Fm = pr_v3(0, 0, 0);
    for (i = 0; i < s->n; i++) s->lt[i] = Fm;
    pr__eig_add_weights(s, s->end[0].pos_fixed && s->end[1].pos_fixed);
    if (!(s->end[0].pos_fixed && s->end[1].pos_fixed)) return;
    /* the torque residuals at F = Fm: normal equations for the correction */
    pr__assemble(s, cx, 0);
    for (j = 0; j < 3; j++) { b[j] = PHOTOROD_R(0); for (k = 0; k < 3; k++) A[j][k] = PHOTOROD_R(0); }
    for (i = 0; i < s->n; i++) {
        pr__m3 R = pr__m3_rot(s->qt[i]);
        pr_vec3 d3 = pr_v3(R.a[0][2], R.a[1][2], R.a[2][2]), ct;
        pr_real dd[3];
        r = pr_v3_scale(pr_v3(s->r[PHOTOROD__ITH(i)], s->r[PHOTOROD__ITH(i) + 1], s->r[PHOTOROD__ITH(i) + 2]),
                        PHOTOROD_R(1) / s->sT);
        /* C_i = h [e3]x R^T: C^T C = h^2 (I - d3 d3^T), C^T r = -h R (e3 x r) */
        ct = pr_q_rotate(s->qt[i], pr_v3_cross(pr_v3(0, 0, 1), r));
        b[0] += h * ct.x; b[1] += h * ct.y; b[2] += h * ct.z;
        dd[0] = d3.x; dd[1] = d3.y; dd[2] = d3.z;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) A[j][k] += h * h * ((j == k ? PHOTOROD_R(1) : PHOTOROD_R(0)) - dd[j] * dd[k]);
    }
    pr__sym3_pinv_solve(A, b, x);
    for (i = 0; i < s->n; i++) s->lt[i] = pr_v3_add(s->lt[i], pr_v3(x[0], x[1], x[2]));
}

/* Assemble the static Newton matrix at the current state without the
 * regularisations and store K0; returns 1 if the rod is taut. The work
 * arrays xt, qt, lt (and ab, r, Fnew, Tnew) are overwritten, the state is
 * not touched. */
static int pr__eig_build(pr_sim *s, const pr__eig *eg)
{
    int N = s->N, i, j, taut;
    pr_vec3 a;
    pr__trial_from_state(s);
    if (eg->multipliers == PR_MULTIPLIERS_STATIC) pr__eig_static_force(s, &eg->cx);
    pr__assemble(s, &eg->cx, 1);
    for (j = 0; j < N; j++)
        for (i = j; i < N && i < j + PHOTOROD__EKW; i++)
            s->ek[(size_t)j * PHOTOROD__EKW + (size_t)(i - j)] = pr__kkt_entry(s, i, j);
    a = pr_v3_sub(eg->cx.xc[1], eg->cx.xc[0]);
    taut = pr__taut(s, &eg->cx);
    if (taut) {
        int k0 = PHOTOROD__ILA(s->n / 2), p, q;
        pr_real ax[3];
        a = pr_v3_scale(a, PHOTOROD_R(1) / pr_v3_norm(a));
        ax[0] = a.x; ax[1] = a.y; ax[2] = a.z;
        for (q = 0; q < 3; q++)
            for (p = q; p < 3; p++) s->ek[(size_t)(k0 + q) * PHOTOROD__EKW + (size_t)(p - q)] -= ax[p] * ax[q];
    }
    return taut;
}

/* The null mode's rotations (into u, scaled unknowns) if it exists and is
 * not trivial; returns 1 then. Needs pr__eig_build's trial state. */
static int pr__eig_null_mode(pr_sim *s, const pr__eig *eg, pr_real *u)
{
    pr_real mu = PHOTOROD_R(0), mth = s->h / s->sc.L;
    int i, k;
    if (!pr__turn_mode(s, &eg->cx, u, eg->exclude != PR_EXCLUDE_TURN)) return 0;
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) mu += mth * u[PHOTOROD__ITH(i) + k] * u[PHOTOROD__ITH(i) + k];
    /* a fiber straight along the axis is carried into itself: no mode */
    return mu > PHOTOROD_R(1e4) * PHOTOROD_EPS;
}

/* symmetric elimination of the pivot slot p (1x1) or slots p, q (2x2) from
 * the other live slots act[0..na); only the live part of F is updated */
static void pr__front_eliminate(pr_real F[PHOTOROD__FRONT][PHOTOROD__FRONT], const int *act, int na, int p, int q)
{
    int a, b;
    if (q < 0) {
        pr_real d = PHOTOROD_R(1) / F[p][p];
        for (a = 0; a < na; a++) {
            int i = act[a];
            pr_real li = F[i][p] * d;
            if (li == PHOTOROD_R(0)) continue;
            for (b = 0; b <= a; b++) {
                int j = act[b];
                F[i][j] -= li * F[p][j];
                F[j][i] = F[i][j];
            }
        }
    } else {
        pr_real a11 = F[p][p], a12 = F[p][q], a22 = F[q][q], det = a11 * a22 - a12 * a12;
        for (a = 0; a < na; a++) {
            int i = act[a];
            pr_real ap, aq; /* (F[i][p], F[i][q]) D^-1 */
            if (F[i][p] == PHOTOROD_R(0) && F[i][q] == PHOTOROD_R(0)) continue;
            ap = (F[i][p] * a22 - F[i][q] * a12) / det;
            aq = (F[i][q] * a11 - F[i][p] * a12) / det;
            for (b = 0; b <= a; b++) {
                int j = act[b];
                F[i][j] -= ap * F[p][j] + aq * F[q][j];
                F[j][i] = F[i][j];
            }
        }
    }
}

/* The front of the frontal LDL^T: slots holding the live unknowns (g = the
 * unknown in a slot, -1 for the border), the active slots act[0..na). */
typedef struct pr__front {
    pr_real F[PHOTOROD__FRONT][PHOTOROD__FRONT];
    int g[PHOTOROD__FRONT], used[PHOTOROD__FRONT], act[PHOTOROD__FRONT], na;
} pr__front;

/* load unknowns lo..hi-1 of K(shift) (bordered by M u) into free slots;
 * returns 1 if an entry is not finite (no count can be trusted then) */
static int pr__front_load(const pr_sim *s, pr__front *fr, int lo, int hi, pr_real shift, const pr_real *u)
{
    pr_real mth = s->h / s->sc.L;
    int k, a, bad = 0;
    for (k = lo; k < hi; k++) {
        int t = 0;
        while (fr->used[t]) t++;
        fr->used[t] = 1; fr->g[t] = k;
        for (a = 0; a < fr->na; a++) {
            int m = fr->act[a];
            pr_real v;
            if (fr->g[m] < 0) v = (u && pr__var_kind(k) == 1) ? mth * u[k] : PHOTOROD_R(0);
            else v = k - fr->g[m] < PHOTOROD__EKW ? pr__ek(s, k, fr->g[m]) : PHOTOROD_R(0);
            fr->F[t][m] = fr->F[m][t] = v;
            bad |= !pr__finite(v);
        }
        fr->F[t][t] = pr__ek_shift(s, k, k, shift);
        bad |= !pr__finite(fr->F[t][t]);
        fr->act[fr->na++] = t;
    }
    return bad;
}

/* One Bunch-Parlett pivot among the candidate slots cl[0..*nc): a 1x1 pivot
 * if the largest diagonal is at least alpha times the largest off-diagonal,
 * else the 2x2 block of that off-diagonal; its negative eigenvalues join
 * *count. Only an exact zero (or a NaN) stops the count (returns 1): the
 * scaled system has legitimately tiny pivots (a multiplier behind a stiff
 * block), and Sylvester's count survives rounding unless the matrix is
 * itself within rounding of a singular one. */
static int pr__front_pivot(pr__front *fr, int *cl, int *nc, int *count)
{
    static const pr_real alpha = PHOTOROD_R(0.6403882032022076); /* Bunch-Parlett: (1 + sqrt 17) / 8 */
    pr_real dmax = -PHOTOROD_R(1), omax = PHOTOROD_R(0);
    int pd = 0, po = 0, qo = 1, p, q, i, j, a;
    for (i = 0; i < *nc; i++) {
        if (PHOTOROD_FABS(fr->F[cl[i]][cl[i]]) > dmax) { dmax = PHOTOROD_FABS(fr->F[cl[i]][cl[i]]); pd = i; }
        for (j = i + 1; j < *nc; j++)
            if (PHOTOROD_FABS(fr->F[cl[i]][cl[j]]) > omax) { omax = PHOTOROD_FABS(fr->F[cl[i]][cl[j]]); po = i; qo = j; }
    }
    if (dmax >= alpha * omax) {
        if (!(dmax > PHOTOROD_R(0))) return 1;
        p = cl[pd]; q = -1;
        if (fr->F[p][p] < PHOTOROD_R(0)) (*count)++;
        cl[pd] = cl[--*nc];
    } else {
        pr_real det;
        if (!(omax > PHOTOROD_R(0))) return 1;
        p = cl[po]; q = cl[qo];
        det = fr->F[p][p] * fr->F[q][q] - fr->F[p][q] * fr->F[p][q];
        if (det < PHOTOROD_R(0)) (*count)++;
        else if (fr->F[p][p] + fr->F[q][q] < PHOTOROD_R(0)) *count += 2;
        /* remove qo first (the larger index), then po */
        cl[qo] = cl[--*nc];
        cl[po] = cl[--*nc];
    }
    /* the live slots without the pivots */
    for (a = 0, i = 0; a < fr->na; a++)
        if (fr->act[a] != p && fr->act[a] != q) fr->act[i++] = fr->act[a];
    fr->na = i;
    fr->used[p] = 0;
    if (q >= 0) fr->used[q] = 0;
    pr__front_eliminate(fr->F, fr->act, fr->na, p, q);
    return 0;
}

/* Negative eigenvalues of K(shift), bordered by b = M u if u: *neg. Returns
 * 0, or 1 if a pivot was at rounding level (the count is not to be trusted:
 * try a slightly different shift). The front holds the unknowns of the block
 * being eliminated and of the next one (and the border) in reusable slots. */
static int pr__eig_inertia(const pr_sim *s, pr_real shift, const pr_real *u, int *neg)
{
    pr__front fr;
    int cl[PHOTOROD__FRONT];
    int blk, nb = s->n, i, count = 0;
    fr.na = 0;
    for (i = 0; i < PHOTOROD__FRONT; i++) fr.used[i] = 0;
    if (u) { fr.g[0] = -1; fr.F[0][0] = PHOTOROD_R(0); fr.used[0] = 1; fr.act[fr.na++] = 0; }
    for (blk = 0; blk <= nb; blk++) {
        /* load the unknowns of block blk (none after the last): [x0 th0 la0
         * x1], then [th_i la_i x_{i+1}] */
        int lo = blk == 0 ? 0 : PR_SEGMENT_UNKNOWNS * blk + 3, hi = blk == 0 ? 12 : PR_SEGMENT_UNKNOWNS * blk + 12;
        int a, nc = 0;
        if (blk == nb) lo = hi = 0;
        if (pr__front_load(s, &fr, lo, hi, shift, u)) return 1;
        if (blk == 0) continue; /* block 0 goes once block 1 is in */
        /* eliminate the unknowns below lo (after the last block: all, and the border) */
        for (a = 0; a < fr.na; a++)
            if (blk == nb || (fr.g[fr.act[a]] >= 0 && fr.g[fr.act[a]] < lo)) cl[nc++] = fr.act[a];
        while (nc > 0)
            if (pr__front_pivot(&fr, cl, &nc, &count)) return 1;
    }
    *neg = count;
    return 0;
}

/* eigenvalues below shift: the count, trying slightly lower shifts when the
 * factorisation is at rounding level; *used is the shift counted at */
static int pr__eig_count(pr_sim *s, pr_real shift, const pr_real *u, int *count, pr_real *used, int *ncounts)
{
    int k, neg = 0;
    pr_real sh = shift, d = PHOTOROD_R(1e-3) * (PHOTOROD_R(1) + PHOTOROD_FABS(shift));
    for (k = 0; k < 8; k++) {
        (*ncounts)++;
        if (pr__eig_inertia(s, sh, u, &neg) == 0) {
            *count = neg - 3 * s->n - (u ? 1 : 0);
            if (used) *used = sh;
            return *count < 0 ? PR_ERR_SINGULAR : PR_OK;
        }
        sh = shift - d;
        d *= PHOTOROD_R(4);
    }
    return PR_ERR_SINGULAR;
}

/* band LU of K(shift) in ab */
static int pr__eig_factor(pr_sim *s, pr_real shift)
{
    int N = s->N, i, j;
    memset(s->ab, 0, (size_t)N * (size_t)s->ldab * sizeof(pr_real));
    for (j = 0; j < N; j++)
        for (i = j - s->ku < 0 ? 0 : j - s->ku; i <= j + s->kl && i < N; i++) *pr__jac_at(s, i, j) = pr__ek_shift(s, i, j, shift);
    return pr_band_factor_tol(N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0));
}

/* sum over the rotation unknowns of a_k b_k */
static pr_real pr__eig_dot_th(const pr_sim *s, const pr_real *a, const pr_real *b)
{
    pr_real sum = PHOTOROD_R(0);
    int i, k;
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) sum += a[PHOTOROD__ITH(i) + k] * b[PHOTOROD__ITH(i) + k];
    return sum;
}

/* y = K^-1 [M w; 0] on the border b^T y = 0 (b = M u, z = K^-1 [b; 0], bz = b^T z) */
static int pr__eig_solve(pr_sim *s, const pr_real *w, pr_real *y, const pr_real *u, const pr_real *z, pr_real bz)
{
    pr_real mth = s->h / s->sc.L;
    int k, rc;
    for (k = 0; k < s->N; k++) y[k] = pr__var_kind(k) == 1 ? mth * w[k] : PHOTOROD_R(0);
    rc = pr_band_solve(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, y, s->N, 1);
    if (rc != PR_OK) return rc;
    if (u) {
        pr_real beta = mth * pr__eig_dot_th(s, u, y) / bz;
        for (k = 0; k < s->N; k++) y[k] -= beta * z[k];
    }
    return PR_OK;
}

/* the factorisation at a new shift, and the bordered solve z, bz */
static int pr__eig_refactor(pr_sim *s, pr_real shift, const pr_real *u, pr_real *z, pr_real *bz, int *nfact)
{
    pr_real mth = s->h / s->sc.L;
    int k, rc;
    (*nfact)++;
    rc = pr__eig_factor(s, shift);
    if (rc != PR_OK) return rc;
    if (!u) return PR_OK;
    for (k = 0; k < s->N; k++) z[k] = pr__var_kind(k) == 1 ? mth * u[k] : PHOTOROD_R(0);
    rc = pr_band_solve(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, z, s->N, 1);
    if (rc != PR_OK) return rc;
    *bz = mth * pr__eig_dot_th(s, u, z);
    return pr__finite(*bz) && *bz != PHOTOROD_R(0) ? PR_OK : PR_ERR_SINGULAR;
}

/* u^T Hs u / u^T M u over the primal unknowns */
static pr_real pr__eig_rayleigh(const pr_sim *s, const pr_real *u)
{
    pr_real num = PHOTOROD_R(0), den = s->h / s->sc.L * pr__eig_dot_th(s, u, u);
    int i, j;
    for (j = 0; j < s->N; j++) {
        if (pr__var_kind(j) == 2 || pr__var_clamped(s, j)) continue;
        for (i = j; i < s->N && i < j + PHOTOROD__EKW; i++) {
            if (pr__var_kind(i) == 2 || pr__var_clamped(s, i)) continue;
            num += (i == j ? PHOTOROD_R(1) : PHOTOROD_R(2)) * u[i] * pr__ek(s, i, j) * u[j];
        }
    }
    return den > PHOTOROD_R(0) ? num / den : PHOTOROD_R(0);
}

/* the setup shared by the public functions: K0 and the null mode */
static int pr__eig_setup(pr_sim *s, const pr__eig *eg, pr_real **u, pr_real *null_sigma)
{
    pr_real *eu = s->ew + 3 * (size_t)s->N;
    if (pr__unanchored(s)) return PR_ERR_BC;
    pr__eig_build(s, eg);
    memset(eu, 0, (size_t)s->N * sizeof(pr_real));
    *u = eg->exclude != PR_EXCLUDE_NONE && pr__eig_null_mode(s, eg, eu) ? eu : 0;
    if (null_sigma) *null_sigma = *u ? pr__eig_rayleigh(s, eu) : PHOTOROD_R(0);
    return PR_OK;
}

/* check the options (NULL: the defaults) and set up the analysis */
static int pr__eig_begin(const pr_sim *s, const pr_stability_opts *opts, pr__eig *eg)
{
    pr_stability_opts o;
    if (opts) o = *opts;
    else o.exclude = o.multipliers = 0;
    if (o.exclude < 0 || o.exclude > 2 || o.multipliers < 0 || o.multipliers > 1) return PR_ERR_ARG;
    eg->exclude = o.exclude;
    eg->multipliers = o.multipliers;
    eg->cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    eg->cx.regularise = 0;
    return PR_OK;
}

/* The inverse iteration's state: iterate v, solve y, bordered solve z (with
 * bz), the turn u excluded (or NULL), the shift and the Rayleigh quotients. */
typedef struct pr__eig_run {
    pr_real *v, *y, *z, *u, bz, mth;
    pr_real sft, rho, rho_prev, d, d_prev, hi;
    int have_hi, moves;
} pr__eig_run;

/* a certified lower bound: -1, -8, -64, ... until nothing lies below; also
 * an upper bound hi when a count found something below */
static int pr__eig_lower_bound(pr_sim *s, pr__eig_run *e, pr_stability *st)
{
    pr_real lo = PHOTOROD_R(-1), used;
    int k, c = 0, rc;
    for (k = 0;; k++) {
        rc = pr__eig_count(s, lo, e->u, &c, &used, &st->counts);
        if (rc != PR_OK) return rc;
        lo = used;
        if (c == 0) break;
        e->hi = lo; e->have_hi = 1; /* something lies below hi */
        if (k > 24) return PR_ERR_EIGEN;
        lo *= PHOTOROD_R(8);
    }
    e->sft = lo;
    return PR_OK;
}

/* a fixed pseudo-random start on the rotations (deterministic runs); the
 * seed's bits are below 2^23, so the conversion is exact in any precision */
static void pr__eig_start(const pr_sim *s, pr_real *v)
{
    unsigned long seed = 12345u;
    int k;
    for (k = 0; k < s->N; k++) {
        seed = (seed * 1103515245u + 12345u) & 0x7fffffffu;
        v[k] = pr__var_kind(k) == 1 ? (pr_real)(long)(seed >> 8) / PHOTOROD_R(4194304) - PHOTOROD_R(1) : PHOTOROD_R(0);
    }
}

/* one inverse iteration: y = K^-1 M v, rho, the residual, v = y / |y|_M */
static int pr__eig_iteration(pr_sim *s, pr__eig_run *e, pr_stability *st)
{
    pr_real yMv, yMy, res = PHOTOROD_R(0), beta = PHOTOROD_R(0), nrm;
    int k, rc = pr__eig_solve(s, e->v, e->y, e->u, e->z, e->bz);
    if (rc != PR_OK) return rc;
    yMv = e->mth * pr__eig_dot_th(s, e->y, e->v);
    yMy = e->mth * pr__eig_dot_th(s, e->y, e->y);
    if (!(yMy > PHOTOROD_R(0)) || !pr__finite(yMy)) return PR_ERR_SINGULAR;
    e->rho = e->sft + yMv / yMy;
    /* residual of (rho, y): M v - beta b - (rho - s) M y, in the M^-1 norm over |y|_M */
    if (e->u) beta = e->mth * pr__eig_dot_th(s, e->u, e->y) / e->bz; /* 0 after the correction; kept for clarity */
    for (k = 0; k < s->N; k++) {
        pr_real r;
        if (pr__var_kind(k) != 1) continue;
        r = e->mth * (e->v[k] - (e->u ? beta * e->u[k] : PHOTOROD_R(0)) - (e->rho - e->sft) * e->y[k]);
        res += r * r / e->mth;
    }
    st->residual = PHOTOROD_SQRT(res / yMy);
    nrm = PHOTOROD_R(1) / PHOTOROD_SQRT(yMy);
    for (k = 0; k < s->N; k++) e->v[k] = e->y[k] * nrm;
    return PR_OK;
}

/* Slow convergence: move the shift up toward the upper bound min(rho, hi),
 * keeping it certified (the first Rayleigh quotient of the random start is
 * a poor bound: wait for the second, unless a count gave one). */
static int pr__eig_move_shift(pr_sim *s, pr__eig_run *e, pr_stability *st, int it)
{
    const int maxmoves = 12;
    pr_real t, used = PHOTOROD_R(0);
    int k, c = 0, rc;
    if (!e->have_hi || e->rho < e->hi) { e->hi = e->rho; e->have_hi = it >= 2 || e->have_hi; }
    if (!(e->moves < maxmoves && e->have_hi && (it == 1 || e->d > PHOTOROD_R(0.02) * e->d_prev) && e->hi > e->sft))
        return PR_OK;
    t = e->sft + PHOTOROD_R(0.9) * (e->hi - e->sft);
    for (k = 0; k < 4; k++) {
        rc = pr__eig_count(s, t, e->u, &c, &used, &st->counts);
        if (rc != PR_OK) return rc;
        if (c == 0) break;
        if (used < e->hi) e->hi = used;
        t = e->sft + PHOTOROD_R(0.25) * (t - e->sft);
    }
    if (c == 0 && used > e->sft) {
        e->sft = used;
        e->moves++;
        return pr__eig_refactor(s, e->sft, e->u, e->z, &e->bz, &st->factorizations);
    }
    return PR_OK;
}

/* the mode in the public layout (node displacements, then rotations), its
 * sign such that its largest displacement component is positive */
static void pr__eig_mode_out(const pr_sim *s, const pr_real *v, pr_real *mode)
{
    int n = s->n, i, k, big = 0, nx = 3 * (n + 1);
    pr_real sign;
    for (i = 0; i <= n; i++)
        for (k = 0; k < 3; k++) mode[3 * i + k] = v[PHOTOROD__IX(i) + k];
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) mode[nx + 3 * i + k] = v[PHOTOROD__ITH(i) + k];
    for (i = 1; i < PHOTOROD_MODE_SIZE(n); i++)
        if (PHOTOROD_FABS(mode[i]) > PHOTOROD_FABS(mode[big]) * (PHOTOROD_R(1) + PHOTOROD_R(1e-3)) &&
            (i < nx || PHOTOROD_FABS(mode[big]) == PHOTOROD_R(0) || big >= nx))
            big = i;
    sign = mode[big] < PHOTOROD_R(0) ? PHOTOROD_R(-1) : PHOTOROD_R(1);
    for (i = 0; i < PHOTOROD_MODE_SIZE(n); i++) mode[i] *= sign;
}

/* Shifted inverse iteration from a certified lower bound. Each shift s is
 * below the lowest eigenvalue sigma1 (an inertia count of 0 says so), so the
 * iteration converges to sigma1's mode at the rate (sigma1 - s)/(sigma2 - s);
 * the Rayleigh quotient rho >= sigma1 of every iterate is an upper bound, and
 * while convergence is slow the shift moves up to s + 0.9 (rho - s) (or less,
 * until a count certifies it). */
static int pr__eig_iterate(pr_sim *s, const pr__eig *eg, pr_stability *st, pr_real *mode)
{
    const int maxit = 100;
    const pr_real tol = PHOTOROD__TOL_EIGEN;
    pr__eig_run e;
    pr_real noise, kmax = PHOTOROD_R(0);
    int c = 0, k, rc, it, converged = 0;
    memset(&e, 0, sizeof e);
    e.mth = s->h / s->sc.L; e.bz = PHOTOROD_R(1);
    e.v = s->ew; e.y = s->ew + s->N; e.z = s->ew + 2 * (size_t)s->N;
    rc = pr__eig_setup(s, eg, &e.u, &st->excluded_sigma);
    if (rc != PR_OK) return rc;
    st->excluded = e.u != 0;
    /* rounding floor of a Rayleigh quotient: eps |Hs| / |M| */
    for (k = 0; k < s->N; k++)
        if (pr__var_kind(k) == 1 && PHOTOROD_FABS(pr__ek(s, k, k)) > kmax) kmax = PHOTOROD_FABS(pr__ek(s, k, k));
    noise = PHOTOROD_R(64) * PHOTOROD_EPS * kmax / e.mth;
    rc = pr__eig_lower_bound(s, &e, st);
    if (rc == PR_OK) rc = pr__eig_refactor(s, e.sft, e.u, e.z, &e.bz, &st->factorizations);
    if (rc != PR_OK) return rc;
    pr__eig_start(s, e.v);
    for (it = 1; it <= maxit; it++) {
        rc = pr__eig_iteration(s, &e, st);
        if (rc != PR_OK) return rc;
        e.d = PHOTOROD_FABS(e.rho - e.rho_prev);
        if (it >= 2 && e.d <= tol * (PHOTOROD_R(1) + PHOTOROD_FABS(e.rho))) { converged = 1; break; }
        /* stalled at the rounding floor (eps |Hs| / |M| bounds it; the
         * Rayleigh quotient usually does much better) */
        if (it >= 4 && e.d <= noise && e.d >= PHOTOROD_R(0.5) * e.d_prev) { converged = 1; break; }
        rc = pr__eig_move_shift(s, &e, st, it);
        if (rc != PR_OK) return rc;
        e.rho_prev = e.rho;
        e.d_prev = e.d;
    }
    st->iterations = it > maxit ? maxit : it;
    st->sigma = e.rho;
    st->sigma_N = e.rho * (s->B[0] < s->B[1] ? s->B[0] : s->B[1]) / (s->sc.L * s->sc.L);
    if (e.rho - st->residual > PHOTOROD_R(0) || e.sft >= PHOTOROD_R(0)) st->unstable_modes = 0;
    else {
        rc = pr__eig_count(s, PHOTOROD_R(0), e.u, &c, 0, &st->counts);
        if (rc != PR_OK) return rc;
        st->unstable_modes = c;
    }
    if (mode) pr__eig_mode_out(s, e.v, mode);
    if (!converged && e.d > PHOTOROD_R(1e3) * (tol * (PHOTOROD_R(1) + PHOTOROD_FABS(e.rho)) + noise)) return PR_ERR_EIGEN;
    return PR_OK;
}

PHOTOROD_DEF int pr_stability_analysis(pr_sim *s, const pr_stability_opts *opts, pr_stability *res, pr_real *mode)
{
    pr_stability local;
    pr__eig eg;
    int rc;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (!s) return PR_ERR_ARG;
    if (!s->sc.stability)
        return pr__fail(s, PR_ERR_SCENE, "pr_stability_analysis: the scene was made with stability = 0");
    if (pr__unanchored(s))
        return pr__fail(s, PR_ERR_BC, "pr_stability_analysis: a free-free rod has rigid translations");
    if (pr__eig_begin(s, opts, &eg) != PR_OK) return pr__fail(s, PR_ERR_ARG, "pr_stability_analysis: opts");
    rc = pr__eig_iterate(s, &eg, res, mode);
    if (rc != PR_OK) return pr__fail(s, rc, "pr_stability_analysis: the eigenvalue iteration failed");
    return PR_OK;
}

PHOTOROD_DEF int pr_lowest_eigenvalue(pr_sim *s, pr_real *sigma, pr_real *mode, int *iterations)
{
    pr_stability st;
    int rc = pr_stability_analysis(s, 0, &st, mode);
    if (sigma) *sigma = st.sigma;
    if (iterations) *iterations = st.iterations;
    return rc;
}

PHOTOROD_DEF int pr_eigenvalues_below(pr_sim *s, const pr_stability_opts *opts, pr_real sigma_below, int *count)
{
    pr__eig eg;
    pr_real *u = 0;
    int rc, nc = 0, c = 0;
    if (count) *count = 0;
    if (!s || !count || !pr__finite(sigma_below)) return PR_ERR_ARG;
    if (!s->sc.stability)
        return pr__fail(s, PR_ERR_SCENE, "pr_eigenvalues_below: the scene was made with stability = 0");
    if (pr__unanchored(s))
        return pr__fail(s, PR_ERR_BC, "pr_eigenvalues_below: a free-free rod has rigid translations");
    if (pr__eig_begin(s, opts, &eg) != PR_OK) return pr__fail(s, PR_ERR_ARG, "pr_eigenvalues_below: opts");
    rc = pr__eig_setup(s, &eg, &u, 0);
    if (rc == PR_OK) rc = pr__eig_count(s, sigma_below, u, &c, 0, &nc);
    if (rc != PR_OK) return pr__fail(s, rc, "pr_eigenvalues_below: inertia count failed");
    *count = c;
    return PR_OK;
}

/* ==== steady states and their linear stability (PHYSICS.md section 16) ====
 * Photo-stationary states by Newton on the coupled steady problem, and the
 * rightmost eigenvalues of the linearised motion about one by shift-invert
 * Arnoldi. Both reuse the step's residual terms (pr__assemble) and band LU;
 * what is new is the coupling of kappa0 to the frames (16.1) and the
 * elimination of the velocities and kappa0 from the shifted pencil (16.3). */

/* One joint's photo-stationary kappa0 and its derivatives (PHYSICS.md 16.1):
 * kappa0* = (gamma1 g eb.y, -gamma2 g eb.x, kappa0_z), eb = e_L in the joint
 * frame qm (pr__joint_frame: the normalised sum of its two frames), g the
 * intensity now. With jac: Ca, Cb = d kappa0* / d theta of the frames below
 * and above (rows 0, 1; row 2 is 0): a body rotation w of qm turns eb by
 * d eb = eb x w, and w = (r_w I + [r_v]) theta / |qa + sg qb| with
 * r = qm* qa (qm* sg qb for b); Ta_k, Tb_k = d T / d kappa0 of the joint's
 * torques on the two frames (the moment m = B (kappa - kappa0)). */
typedef struct pr__photo_joint {
    pr_vec3 k0, eb;        /* [1/m] kappa0*; e_L in the joint's body frame */
    pr__m3 Ca, Cb;         /* [1/m per rad] d kappa0* / d theta_a, d theta_b */
    pr__m3 Ta_k, Tb_k;     /* [N m^2] d Ta / d kappa0, d Tb / d kappa0 */
    int ia, ib;            /* segment indices, -1 = clamp frame */
} pr__photo_joint;

/* d kappa0* / d theta through one frame x (a or b), r = qm* x (sign applied) */
static void pr__photo_frame_derivative(const pr_sim *s, pr_quat r, pr_real nrm, pr_vec3 eb, pr_real g, pr__m3 *C)
{
    pr__m3 W, Eb, D, I;
    int k;
    pr__m3_diag_to(&I, r.w, r.w, r.w);
    pr__m3_skew_to(&W, pr_v3(r.x, r.y, r.z));
    pr__m3_add_to(&W, &I, &W);
    pr__m3_scale_to(&W, &W, PHOTOROD_R(1) / nrm);
    pr__m3_skew_to(&Eb, eb);
    pr__m3_mul_to(&D, &Eb, &W); /* d eb / d theta */
    for (k = 0; k < 3; k++) {
        C->a[0][k] = s->gamma1 * g * D.a[1][k];
        C->a[1][k] = -s->gamma2 * g * D.a[0][k];
        C->a[2][k] = PHOTOROD_R(0);
    }
}

/* Joint slot j at frames q (clamp frames qc); 0 if the slot has no joint.
 * With light off kappa0* is kappa0 itself and nothing couples. */
static int pr__photo_joint_eval(const pr_sim *s, const pr_quat *q, const pr_quat *qc, int j, int jac,
                                pr__photo_joint *o)
{
    pr_quat qa, qb, qm, p, sb;
    pr_real ell, g, sg, nrm;
    pr_vec3 pv;
    pr__m3 A, Bd;
    int k;
    if (!pr__joint_slot(s, q, qc, j, &qa, &qb, &o->ia, &o->ib, &ell)) return 0;
    qm = pr__joint_frame(qa, qb);
    o->eb = pr_q_rotate_T(qm, pr_light_direction(&s->sc));
    if (s->sc.light_model == PR_LIGHT_OFF) {
        o->k0 = s->kappa0[j];
        g = PHOTOROD_R(0);
    } else {
        g = pr_light_factor(&s->sc, s->hd->t, pr__joint_s(s, j)) * s->sc.intensity;
        o->k0 = pr_v3(s->gamma1 * g * o->eb.y, -s->gamma2 * g * o->eb.x, s->kappa0[j].z);
    }
    if (!jac) return 1;
    sg = qa.w * qb.w + qa.x * qb.x + qa.y * qb.y + qa.z * qb.z < PHOTOROD_R(0) ? PHOTOROD_R(-1) : PHOTOROD_R(1);
    sb.w = sg * qb.w; sb.x = sg * qb.x; sb.y = sg * qb.y; sb.z = sg * qb.z;
    p.w = qa.w + sb.w; p.x = qa.x + sb.x; p.y = qa.y + sb.y; p.z = qa.z + sb.z;
    nrm = pr_q_norm(p);
    pr__photo_frame_derivative(s, pr_q_mul(pr_q_conj(qm), qa), nrm, o->eb, g, &o->Ca);
    pr__photo_frame_derivative(s, pr_q_mul(pr_q_conj(qm), sb), nrm, o->eb, g, &o->Cb);
    /* the joint's torques (pr__joint_eval): Ta = pw m + pv x m, Tb = -pw m + pv x m
     * with m = B (kappa - kappa0): d/d kappa0 is -(pw I + [pv]) B, (pw I - [pv]) B */
    p = pr_q_mul(pr_q_conj(qa), qb);
    if (p.w < PHOTOROD_R(0)) { p.w = -p.w; p.x = -p.x; p.y = -p.y; p.z = -p.z; }
    pv = pr_v3(p.x, p.y, p.z);
    pr__m3_diag_to(&Bd, s->B[0], s->B[1], s->B[2]);
    pr__m3_skew_to(&A, pv);
    o->Ta_k = A; o->Tb_k = A;
    for (k = 0; k < 3; k++) { o->Ta_k.a[k][k] += p.w; o->Tb_k.a[k][k] -= p.w; }
    pr__m3_mul_to(&A, &o->Ta_k, &Bd); pr__m3_scale_to(&o->Ta_k, &A, PHOTOROD_R(-1));
    pr__m3_mul_to(&A, &o->Tb_k, &Bd); pr__m3_scale_to(&o->Tb_k, &A, PHOTOROD_R(-1));
    return 1;
}

/* the light model is one the steady problem knows: reduced, off, or full with
 * the linear law (whose steady cis field gives the reduced kappa0 exactly) */
static int pr__steady_model_ok(const pr_sim *s)
{
    return s->sc.light_model != PR_LIGHT_FULL || s->sc.kinetics == PR_KINETICS_LINEAR;
}

/* Full model: the steady cis field of joint j, alpha Lambda(y) at each point
 * (the linear law's fixed point), into n; the light g eb (PHYSICS.md 4) */
static void pr__steady_cis(const pr_sim *s, int j, pr_vec3 eb, pr_real *n)
{
    pr_real g = pr_light_factor(&s->sc, s->hd->t, pr__joint_s(s, j)) * s->sc.intensity;
    int k;
    for (k = 0; k < s->npts; k++)
        n[k] = s->sc.alpha * pr__section_intensity_at(&s->sec, s->sc.depth, s->qy1[k], s->qy2[k], g * eb.x, g * eb.y);
}

/* kappa0*(q) at every joint slot into k0 (a slot without a joint keeps its
 * kappa0); the full model by quadrature of its steady cis field (in nct) */
static void pr__steady_kappa0(pr_sim *s, const pr_quat *q, const pr_quat *qc, pr_vec3 *k0)
{
    int j;
    for (j = 0; j <= s->n; j++) {
        pr__photo_joint pj;
        k0[j] = s->kappa0[j];
        if (!pr__photo_joint_eval(s, q, qc, j, 0, &pj)) continue;
        k0[j] = pj.k0;
        if (s->npts > 0 && s->sc.light_model == PR_LIGHT_FULL) {
            pr_real *nj = s->nct + (size_t)j * (size_t)s->npts;
            pr__steady_cis(s, j, pj.eb, nj);
            k0[j] = pr__kappa0_from_cis(s, nj);
            k0[j].z = s->kappa0[j].z;
        }
    }
}

/* Add factor * d(torque rows)/d kappa0 * d kappa0* / d theta to the Newton
 * matrix at the trial frames: the coupling of PHYSICS.md 16.1 (a joint couples
 * its two neighbouring segments, inside the band). */
static void pr__steady_coupling(pr_sim *s, const pr__ctx *cx, pr_real factor)
{
    const pr_real w = s->sT * cx->c.b2 * factor;
    int j;
    if (s->sc.light_model == PR_LIGHT_OFF) return;
    for (j = 0; j <= s->n; j++) {
        pr__photo_joint pj;
        pr__m3 A;
        if (!pr__photo_joint_eval(s, s->qt, cx->qc, j, 1, &pj)) continue;
        if (pj.ia >= 0) {
            pr__m3_mul_to(&A, &pj.Ta_k, &pj.Ca); pr__jadd(s, PHOTOROD__ITH(pj.ia), PHOTOROD__ITH(pj.ia), &A, w);
            if (pj.ib >= 0) { pr__m3_mul_to(&A, &pj.Ta_k, &pj.Cb); pr__jadd(s, PHOTOROD__ITH(pj.ia), PHOTOROD__ITH(pj.ib), &A, w); }
        }
        if (pj.ib >= 0) {
            pr__m3_mul_to(&A, &pj.Tb_k, &pj.Cb); pr__jadd(s, PHOTOROD__ITH(pj.ib), PHOTOROD__ITH(pj.ib), &A, w);
            if (pj.ia >= 0) { pr__m3_mul_to(&A, &pj.Tb_k, &pj.Ca); pr__jadd(s, PHOTOROD__ITH(pj.ib), PHOTOROD__ITH(pj.ia), &A, w); }
        }
    }
}

/* the residual just assembled, per row kind, and its rounding floor */
static void pr__steady_measure(const pr_sim *s, pr_steady *res)
{
    pr_real rmax[3] = {0, 0, 0};
    int k;
    for (k = 0; k < s->N; k++) {
        pr_real a = PHOTOROD_FABS(s->r[k]);
        int kind = (k % PR_SEGMENT_UNKNOWNS) / 3;
        if (!(a <= rmax[kind])) rmax[kind] = a; /* a NaN sticks */
    }
    res->residual_force = rmax[0]; res->residual_torque = rmax[1]; res->residual_constraint = rmax[2];
    res->rounding = PHOTOROD_EPS * (s->rmag[0] > s->rmag[1] ? (s->rmag[0] > s->rmag[2] ? s->rmag[0] : s->rmag[2])
                                                           : (s->rmag[1] > s->rmag[2] ? s->rmag[1] : s->rmag[2]));
    res->residual = rmax[0];
    if (!(rmax[1] <= res->residual)) res->residual = rmax[1];
    if (!(rmax[2] <= res->residual)) res->residual = rmax[2];
    if (!(res->residual_kappa0 <= res->residual)) res->residual = res->residual_kappa0;
}

/* Newton on the coupled steady problem from the trial state: before each
 * assembly kappa0 = kappa0*(qt) (into kt, which cx->k0 points to), the
 * Jacobian with the coupling. It stops like pr__newton: a scaled correction
 * below tol, or a residual at its rounding floor. */
static int pr__steady_newton(pr_sim *s, pr__ctx *cx, int maxit, pr_real tol, int *iters)
{
    pr_real last = PHOTOROD_R(0), step = PHOTOROD_R(1);
    int it, rc, k;
    for (it = 0; it < maxit; it++) {
        pr_real rmax[3] = {0, 0, 0}, worst = PHOTOROD_R(0);
        int noise = 1;
        if (s->st.newton_iters >= cx->budget) return PR_ERR_BUDGET;
        pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
        pr__assemble(s, cx, 1);
        pr__steady_coupling(s, cx, PHOTOROD_R(1.0));
        for (k = 0; k < s->N; k++) {
            pr_real a = PHOTOROD_FABS(s->r[k]);
            if (!pr__finite(a)) return PR_ERR_NONFINITE;
            if (a > rmax[(k % PR_SEGMENT_UNKNOWNS) / 3]) rmax[(k % PR_SEGMENT_UNKNOWNS) / 3] = a;
            if (a > worst) worst = a;
        }
        for (k = 0; k < 3; k++)
            if (rmax[k] > s->rtol * s->rmag[k]) noise = 0;
        if (noise && it > 0 && worst > PHOTOROD_R(0.5) * last) return PR_OK;
        for (k = 0; k < 3; k++)
            if (rmax[k] > PHOTOROD_EPS * s->rmag[k]) noise = 0;
        if (noise) return PR_OK;
        last = worst;
        (*iters)++;
        s->st.newton_iters++;
        s->st.total_newton++;
        rc = pr_band_factor_tol(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0));
        if (rc == PR_OK) rc = pr_band_solve(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->r, s->N, 1);
        if (rc != PR_OK) return rc;
        pr__project_out_null_mode(s, cx); /* only in the dark: a circle of steady states */
        rc = pr__apply_update(s, cx, &step);
        if (rc < 0) return rc;
        if (rc == PR_OK && step < tol) return PR_OK;
    }
    return PR_ERR_NEWTON;
}

/* the residual of the trial state with kappa0 = k0 (cx->k0), and
 * |kappa0 - kappa0*(qt)| L, into res; kt is overwritten */
static void pr__steady_evaluate(pr_sim *s, const pr__ctx *cx, pr_steady *res)
{
    int j;
    pr_real dk = PHOTOROD_R(0);
    pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
    for (j = 0; j <= s->n; j++) {
        pr_real a = PHOTOROD_FABS(cx->k0[j].x - s->kt[j].x), b = PHOTOROD_FABS(cx->k0[j].y - s->kt[j].y);
        if (!(a <= dk)) dk = a;
        if (!(b <= dk)) dk = b;
    }
    res->residual_kappa0 = dk * s->sc.L;
    pr__assemble(s, cx, 0);
    pr__steady_measure(s, res);
}

/* accept the steady state: at rest (pr__commit_static), kappa0 = kappa0*, the
 * body light history at its steady value (the next step extrapolates no
 * change), the full model's cis field at its fixed point */
static void pr__steady_commit(pr_sim *s, const pr__ctx *cx)
{
    int j;
    pr__commit_static(s, cx);
    pr__steady_kappa0(s, s->q, s->hd->qc, s->kt);
    memcpy(s->kappa0, s->kt, (size_t)(s->n + 1) * sizeof(pr_vec3));
    if (s->sc.light_model == PR_LIGHT_OFF) return;
    for (j = 0; j <= s->n; j++) {
        pr__photo_joint pj;
        s->lb_prev[j] = pr_v3(0, 0, 0);
        if (!pr__photo_joint_eval(s, s->q, s->hd->qc, j, 0, &pj)) continue;
        s->lb_prev[j] = pr_v3(pj.eb.x, pj.eb.y, 0);
    }
    if (s->npts > 0) memcpy(s->nc, s->nct, (size_t)(s->n + 1) * (size_t)s->npts * sizeof(pr_real));
    s->hd->have_light = 1;
}

PHOTOROD_DEF int pr_photostationary(pr_sim *s, const pr_steady_opts *opts, pr_steady *res)
{
    pr_steady local;
    pr__ctx cx;
    int rc, it = 0, maxit = 50;
    pr_real tol;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (!s) return PR_ERR_ARG;
    tol = s->tol;
    if (opts) {
        if (opts->max_iter < 0 || opts->max_iter > 100000 || !pr__finite(opts->tol) || opts->tol < PHOTOROD_R(0))
            return pr__fail(s, PR_ERR_ARG, "pr_photostationary: opts");
        if (opts->max_iter > 0) maxit = opts->max_iter;
        if (opts->tol > PHOTOROD_R(0)) tol = opts->tol;
    }
    if (pr__unanchored(s)) return pr__fail(s, PR_ERR_BC, "pr_photostationary: a free-free rod has no steady state");
    if (!pr__steady_model_ok(s))
        return pr__fail(s, PR_ERR_SCENE, "pr_photostationary: the saturating kinetics is not supported");
    s->st.newton_iters = 0;
    memcpy(s->backup, s->state, s->state_bytes);
    cx = pr__ctx_static(s, s->xc_to, s->qc_to);
    cx.k0 = s->kt;
    pr__trial_from_state(s);
    rc = pr__steady_newton(s, &cx, maxit, tol, &it);
    if (rc != PR_OK && rc != PR_ERR_BUDGET) { /* once more with the tension regularised */
        cx.soft_tension = 1;
        pr__trial_from_state(s);
        rc = pr__steady_newton(s, &cx, maxit, tol, &it);
        cx.soft_tension = 0;
    }
    res->iterations = it;
    if (rc == PR_OK) {
        pr__steady_commit(s, &cx);
        rc = pr__state_finite(s) ? PR_OK : PR_ERR_NONFINITE;
    }
    if (rc == PR_OK) {
        pr__ctx ce = pr__ctx_static(s, s->hd->xc, s->hd->qc);
        pr__trial_from_state(s);
        pr__steady_evaluate(s, &ce, res);
        s->err = PR_OK;
        return PR_OK;
    }
    pr__steady_evaluate(s, &cx, res); /* the last iterate's figures */
    memcpy(s->state, s->backup, s->state_bytes);
    return pr__fail(s, rc, "pr_photostationary: Newton failed");
}

PHOTOROD_DEF int pr_steady_residual(pr_sim *s, pr_steady *res)
{
    pr__ctx cx;
    if (!s || !res) return PR_ERR_ARG;
    memset(res, 0, sizeof *res);
    if (!pr__steady_model_ok(s))
        return pr__fail(s, PR_ERR_SCENE, "pr_steady_residual: the saturating kinetics is not supported");
    cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    pr__trial_from_state(s);
    pr__steady_evaluate(s, &cx, res);
    return PR_OK;
}

/* ---- linear stability of a steady state (PHYSICS.md 16.2, 16.3) ----------
 * The pencil A y = lambda B y on the state y = [z, u, w, k] (pr_linear_state_size):
 *   node rows (free node i):  A_x z + sF (D (L u))_i        = lambda sF L M_i u_i
 *   held node rows:           A_x z (x_i = clamp)           = 0
 *   torque rows (segment i):  A_th z + sT T_k k / L          = lambda sT J_i w_i
 *   constraint rows:          A_la z                         = 0
 *   u rows (free node i):     u_i                            = lambda x_i   (held: u_i = 0)
 *   w rows (segment i):       w_i                            = lambda theta_i
 *   k rows (joint j, lit):    -k_j + L C_j theta             = lambda tau k_j   (else -k_j = 0)
 * A_* = the static Newton matrix without regularisation (scaled rows and
 * columns, PHYSICS.md 14.5), D the drag at rest (linear in the velocity), T_k
 * and C the coupling of pr__photo_joint. (A - sigma B) y = f is solved by
 * eliminating u, w, k: u = f_u + sigma x, w = f_w + sigma theta,
 * k = (L C theta - f_k) / (1 + sigma tau), which leaves the banded system
 * K(sigma) z = rhs whose matrix is the step's Newton matrix with a2 / dt =
 * sigma, b2 = 1 at rest (drag sigma D, inertia -sigma^2 M) plus the coupling
 * over (1 + sigma tau). */
typedef struct pr__lin {
    pr_real sigma, tau;  /* [1/s] shift; [s] the cis lifetime */
    int N, S, ou, ow, ok; /* Newton unknowns, state size, offsets of u, w, k in y */
    int light;           /* kappa0 evolves (the light model is not off) */
} pr__lin;

PHOTOROD_DEF int pr_linear_state_size(const pr_sim *s)
{
    return s ? PR_SEGMENT_UNKNOWNS * s->n + 3 + 3 * (s->n + 1) + 3 * s->n + 2 * (s->n + 1) : 0;
}

static void pr__lin_setup(const pr_sim *s, pr_real sigma, pr__lin *ln)
{
    ln->sigma = sigma;
    ln->tau = s->sc.tau;
    ln->N = s->N;
    ln->ou = s->N;
    ln->ow = ln->ou + 3 * (s->n + 1);
    ln->ok = ln->ow + 3 * s->n;
    ln->S = ln->ok + 2 * (s->n + 1);
    ln->light = s->sc.light_model != PR_LIGHT_OFF;
}

/* joint slot j carries a kappa0 that evolves */
static int pr__lin_active(const pr_sim *s, const pr__lin *ln, int j)
{
    pr_quat qa, qb;
    int ia, ib;
    pr_real ell;
    return ln->light && pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell);
}

/* K(sigma) into ab at the state (coupling 0: without the kappa0 coupling,
 * which at sigma = 0 leaves A's z block) */
static void pr__lin_assemble(pr_sim *s, const pr__lin *ln, pr_real sigma, int coupling)
{
    pr__ctx cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    cx.regularise = 0;
    cx.c.dynamic = 1; cx.c.dt = ln->tau; cx.c.b2 = PHOTOROD_R(1); cx.c.b1 = PHOTOROD_R(0);
    cx.c.a2 = sigma * ln->tau; cx.c.a1 = -cx.c.a2; cx.c.a0 = PHOTOROD_R(0);
    pr__trial_from_state(s);
    pr__assemble(s, &cx, 1);
    if (ln->light && coupling) pr__steady_coupling(s, &cx, PHOTOROD_R(1) / (PHOTOROD_R(1) + sigma * ln->tau));
}

/* y's B: f = B y */
static void pr__lin_B(const pr_sim *s, const pr__lin *ln, const pr_real *y, pr_real *f)
{
    int i, c;
    memset(f, 0, (size_t)ln->S * sizeof(pr_real));
    for (i = 0; i <= s->n; i++) {
        pr_real sm = s->sF * s->sc.L * pr__node_mass(s, i);
        if (pr__node_held(s, i)) continue;
        for (c = 0; c < 3; c++) {
            f[PHOTOROD__IX(i) + c] = sm * y[ln->ou + 3 * i + c];
            f[ln->ou + 3 * i + c] = y[PHOTOROD__IX(i) + c];
        }
    }
    for (i = 0; i < s->n; i++)
        for (c = 0; c < 3; c++) {
            f[PHOTOROD__ITH(i) + c] = s->sT * s->jline[c] * s->h * y[ln->ow + 3 * i + c];
            f[ln->ow + 3 * i + c] = y[PHOTOROD__ITH(i) + c];
        }
    for (i = 0; i <= s->n; i++)
        if (pr__lin_active(s, ln, i))
            for (c = 0; c < 2; c++) f[ln->ok + 2 * i + c] = ln->tau * y[ln->ok + 2 * i + c];
}

/* out (node rows of z) += scale sF (D (L u)): the drag at rest of node
 * velocities L u (u in the layout of y's u part), free nodes only */
static void pr__lin_drag(const pr_sim *s, const pr_real *u, pr_real scale, pr_real *out)
{
    int i;
    if (!(s->Cn > PHOTOROD_R(0))) return;
    for (i = 0; i < s->n; i++) {
        pr_vec3 vb = pr_v3_scale(pr_v3(u[3 * i] + u[3 * i + 3], u[3 * i + 1] + u[3 * i + 4], u[3 * i + 2] + u[3 * i + 5]),
                                 PHOTOROD_R(0.5) * s->sc.L);
        pr_vec3 f = pr__segment_drag(s, vb, pr_q_rotate(s->q[i], pr_v3(0, 0, 1)));
        pr_real w = PHOTOROD_R(0.5) * s->sF * scale;
        if (!pr__node_held(s, i)) {
            out[PHOTOROD__IX(i)] += w * f.x; out[PHOTOROD__IX(i) + 1] += w * f.y; out[PHOTOROD__IX(i) + 2] += w * f.z;
        }
        if (!pr__node_held(s, i + 1)) {
            out[PHOTOROD__IX(i + 1)] += w * f.x; out[PHOTOROD__IX(i + 1) + 1] += w * f.y;
            out[PHOTOROD__IX(i + 1) + 2] += w * f.z;
        }
    }
}

/* M v for a 3x3 block */
static pr_vec3 pr__m3_apply(const pr__m3 *M, pr_vec3 v)
{
    return pr_v3(M->a[0][0] * v.x + M->a[0][1] * v.y + M->a[0][2] * v.z,
                 M->a[1][0] * v.x + M->a[1][1] * v.y + M->a[1][2] * v.z,
                 M->a[2][0] * v.x + M->a[2][1] * v.y + M->a[2][2] * v.z);
}
static pr_vec3 pr__v3_at(const pr_real *a) { return pr_v3(a[0], a[1], a[2]); }
static void pr__v3_addto(pr_real *a, pr_vec3 v, pr_real scale) { a[0] += scale * v.x; a[1] += scale * v.y; a[2] += scale * v.z; }

/* The coupling at the state's lit joints: if out, its torque rows +=
 * scale sT T_k k / L (k in y's k layout); if kout, kout = L C theta with
 * theta from z's rotations. */
static void pr__lin_coupling(pr_sim *s, const pr__lin *ln, const pr_real *k, pr_real scale, pr_real *out,
                             const pr_real *z, pr_real *kout)
{
    int j;
    for (j = 0; j <= s->n; j++) {
        pr__photo_joint pj;
        if (!pr__lin_active(s, ln, j) || !pr__photo_joint_eval(s, s->q, s->hd->qc, j, 1, &pj)) continue;
        if (out) {
            pr_vec3 dk = pr_v3(k[2 * j] / s->sc.L, k[2 * j + 1] / s->sc.L, 0);
            if (pj.ia >= 0) pr__v3_addto(out + PHOTOROD__ITH(pj.ia), pr__m3_apply(&pj.Ta_k, dk), scale * s->sT);
            if (pj.ib >= 0) pr__v3_addto(out + PHOTOROD__ITH(pj.ib), pr__m3_apply(&pj.Tb_k, dk), scale * s->sT);
        }
        if (kout) {
            pr_vec3 d = pr_v3(0, 0, 0);
            if (pj.ia >= 0) d = pr_v3_add(d, pr__m3_apply(&pj.Ca, pr__v3_at(z + PHOTOROD__ITH(pj.ia))));
            if (pj.ib >= 0) d = pr_v3_add(d, pr__m3_apply(&pj.Cb, pr__v3_at(z + PHOTOROD__ITH(pj.ib))));
            kout[2 * j] = s->sc.L * d.x; kout[2 * j + 1] = s->sc.L * d.y;
        }
    }
}

/* f = A y (for checks: the dense pencil of the tests); ab is overwritten */
static void pr__lin_A(pr_sim *s, const pr__lin *ln, const pr_real *y, pr_real *f)
{
    int i, j, c;
    memset(f, 0, (size_t)ln->S * sizeof(pr_real));
    pr__lin_assemble(s, ln, PHOTOROD_R(0), 0); /* the static matrix, no coupling */
    for (i = 0; i < ln->N; i++) {
        int lo = i - s->kl < 0 ? 0 : i - s->kl, hi = i + s->ku >= ln->N ? ln->N - 1 : i + s->ku;
        pr_real sum = PHOTOROD_R(0);
        for (j = lo; j <= hi; j++) sum += pr__jac_get(s, i, j) * y[j];
        f[i] = sum;
    }
    pr__lin_drag(s, y + ln->ou, PHOTOROD_R(1), f);
    pr__lin_coupling(s, ln, y + ln->ok, PHOTOROD_R(1), f, y, f + ln->ok); /* torques += T_k k / L; f_k = L C theta */
    for (i = 0; i <= s->n; i++)
        for (c = 0; c < 3; c++) f[ln->ou + 3 * i + c] = y[ln->ou + 3 * i + c];
    for (i = 0; i < s->n; i++)
        for (c = 0; c < 3; c++) f[ln->ow + 3 * i + c] = y[ln->ow + 3 * i + c];
    for (j = 0; j <= s->n; j++)
        for (c = 0; c < 2; c++) f[ln->ok + 2 * j + c] -= y[ln->ok + 2 * j + c];
}

/* yo = (A - sigma B)^-1 B yi with K(sigma) factorised in ab (PHYSICS.md
 * 16.3); f (S reals) is scratch */
static int pr__lin_op(pr_sim *s, const pr__lin *ln, const pr_real *yi, pr_real *yo, pr_real *f)
{
    const pr_real sg = ln->sigma, dk = PHOTOROD_R(1) / (PHOTOROD_R(1) + sg * ln->tau);
    pr_real *r = s->r;
    int i, c, rc;
    pr__lin_B(s, ln, yi, f);
    memcpy(r, f, (size_t)ln->N * sizeof(pr_real));
    /* node rows: - sF (D - sigma M)(L f_u); torque rows: + sigma sT J f_w + T_k f_k / (L (1 + sigma tau)) */
    pr__lin_drag(s, f + ln->ou, PHOTOROD_R(-1), r);
    for (i = 0; i <= s->n; i++)
        if (!pr__node_held(s, i))
            pr__v3_addto(r + PHOTOROD__IX(i), pr__v3_at(f + ln->ou + 3 * i), sg * s->sF * s->sc.L * pr__node_mass(s, i));
    for (i = 0; i < s->n; i++)
        for (c = 0; c < 3; c++) r[PHOTOROD__ITH(i) + c] += sg * s->sT * s->jline[c] * s->h * f[ln->ow + 3 * i + c];
    pr__lin_coupling(s, ln, f + ln->ok, dk, r, 0, 0);
    rc = pr_band_solve(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, r, s->N, 1);
    if (rc != PR_OK) return rc;
    memcpy(yo, r, (size_t)ln->N * sizeof(pr_real));
    for (i = 0; i <= s->n; i++)
        for (c = 0; c < 3; c++)
            yo[ln->ou + 3 * i + c] = f[ln->ou + 3 * i + c] + (pr__node_held(s, i) ? PHOTOROD_R(0) : sg * r[PHOTOROD__IX(i) + c]);
    for (i = 0; i < s->n; i++)
        for (c = 0; c < 3; c++) yo[ln->ow + 3 * i + c] = f[ln->ow + 3 * i + c] + sg * r[PHOTOROD__ITH(i) + c];
    memset(yo + ln->ok, 0, 2 * (size_t)(s->n + 1) * sizeof(pr_real));
    pr__lin_coupling(s, ln, 0, 0, 0, r, yo + ln->ok); /* L C theta */
    for (i = 0; i <= s->n; i++)
        for (c = 0; c < 2; c++) {
            pr_real *kk = yo + ln->ok + 2 * i + c;
            *kk = pr__lin_active(s, ln, i) ? (*kk - f[ln->ok + 2 * i + c]) * dk : -f[ln->ok + 2 * i + c];
        }
    for (i = 0; i < ln->S; i++)
        if (!pr__finite(yo[i])) return PR_ERR_NONFINITE;
    return PR_OK;
}

/* Eigenvalues wr + i wi of the upper Hessenberg matrix a (n x n, row stride
 * lda, destroyed) by the Francis double-shift QR iteration with exceptional
 * shifts (the classical EISPACK hqr, as in Numerical Recipes); deflation when
 * a subdiagonal falls below eps times its neighbours. Returns 0, or 1 after
 * 60 iterations without a deflation. */
#define PHOTOROD__HA(i, j) a[(size_t)((i) - 1) * (size_t)lda + (size_t)((j) - 1)]
static pr_real pr__sign(pr_real a, pr_real b) { return b >= PHOTOROD_R(0) ? PHOTOROD_FABS(a) : -PHOTOROD_FABS(a); }
static int pr__hqr(pr_real *a, int lda, int n, pr_real *wr, pr_real *wi)
{
    int nn, m, l, k, j, its, i, mmin;
    pr_real z = 0, y, x, w, v, u, t, s, r = 0, q = 0, p = 0, anorm = PHOTOROD_R(0);
    for (i = 1; i <= n; i++)
        for (j = i - 1 > 1 ? i - 1 : 1; j <= n; j++) anorm += PHOTOROD_FABS(PHOTOROD__HA(i, j));
    nn = n;
    t = PHOTOROD_R(0);
    while (nn >= 1) {
        its = 0;
        do {
            for (l = nn; l >= 2; l--) {
                s = PHOTOROD_FABS(PHOTOROD__HA(l - 1, l - 1)) + PHOTOROD_FABS(PHOTOROD__HA(l, l));
                if (s == PHOTOROD_R(0)) s = anorm;
                if (PHOTOROD_FABS(PHOTOROD__HA(l, l - 1)) <= PHOTOROD_EPS * s) { PHOTOROD__HA(l, l - 1) = PHOTOROD_R(0); break; }
            }
            x = PHOTOROD__HA(nn, nn);
            if (l == nn) { /* one root */
                wr[nn - 1] = x + t; wi[nn - 1] = PHOTOROD_R(0); nn--;
            } else {
                y = PHOTOROD__HA(nn - 1, nn - 1);
                w = PHOTOROD__HA(nn, nn - 1) * PHOTOROD__HA(nn - 1, nn);
                if (l == nn - 1) { /* two roots */
                    p = PHOTOROD_R(0.5) * (y - x);
                    q = p * p + w;
                    z = PHOTOROD_SQRT(PHOTOROD_FABS(q));
                    x += t;
                    if (q >= PHOTOROD_R(0)) {
                        z = p + pr__sign(z, p);
                        wr[nn - 2] = wr[nn - 1] = x + z;
                        if (z != PHOTOROD_R(0)) wr[nn - 1] = x - w / z;
                        wi[nn - 2] = wi[nn - 1] = PHOTOROD_R(0);
                    } else {
                        wr[nn - 2] = wr[nn - 1] = x + p;
                        wi[nn - 2] = z; wi[nn - 1] = -z;
                    }
                    nn -= 2;
                } else {
                    if (its == 60) return 1;
                    if (its == 10 || its == 20) { /* exceptional shift */
                        t += x;
                        for (i = 1; i <= nn; i++) PHOTOROD__HA(i, i) -= x;
                        s = PHOTOROD_FABS(PHOTOROD__HA(nn, nn - 1)) + PHOTOROD_FABS(PHOTOROD__HA(nn - 1, nn - 2));
                        y = x = PHOTOROD_R(0.75) * s;
                        w = PHOTOROD_R(-0.4375) * s * s;
                    }
                    ++its;
                    for (m = nn - 2; m >= l; m--) {
                        z = PHOTOROD__HA(m, m);
                        r = x - z;
                        s = y - z;
                        p = (r * s - w) / PHOTOROD__HA(m + 1, m) + PHOTOROD__HA(m, m + 1);
                        q = PHOTOROD__HA(m + 1, m + 1) - z - r - s;
                        r = PHOTOROD__HA(m + 2, m + 1);
                        s = PHOTOROD_FABS(p) + PHOTOROD_FABS(q) + PHOTOROD_FABS(r);
                        p /= s; q /= s; r /= s;
                        if (m == l) break;
                        u = PHOTOROD_FABS(PHOTOROD__HA(m, m - 1)) * (PHOTOROD_FABS(q) + PHOTOROD_FABS(r));
                        v = PHOTOROD_FABS(p) * (PHOTOROD_FABS(PHOTOROD__HA(m - 1, m - 1)) + PHOTOROD_FABS(z) +
                                                PHOTOROD_FABS(PHOTOROD__HA(m + 1, m + 1)));
                        if (u <= PHOTOROD_EPS * v) break;
                    }
                    for (i = m + 2; i <= nn; i++) {
                        PHOTOROD__HA(i, i - 2) = PHOTOROD_R(0);
                        if (i != m + 2) PHOTOROD__HA(i, i - 3) = PHOTOROD_R(0);
                    }
                    for (k = m; k <= nn - 1; k++) {
                        if (k != m) {
                            p = PHOTOROD__HA(k, k - 1);
                            q = PHOTOROD__HA(k + 1, k - 1);
                            r = PHOTOROD_R(0);
                            if (k != nn - 1) r = PHOTOROD__HA(k + 2, k - 1);
                            if ((x = PHOTOROD_FABS(p) + PHOTOROD_FABS(q) + PHOTOROD_FABS(r)) != PHOTOROD_R(0)) {
                                p /= x; q /= x; r /= x;
                            }
                        }
                        if ((s = pr__sign(PHOTOROD_SQRT(p * p + q * q + r * r), p)) != PHOTOROD_R(0)) {
                            if (k == m) {
                                if (l != m) PHOTOROD__HA(k, k - 1) = -PHOTOROD__HA(k, k - 1);
                            } else
                                PHOTOROD__HA(k, k - 1) = -s * x;
                            p += s;
                            x = p / s; y = q / s; z = r / s;
                            q /= p; r /= p;
                            for (j = k; j <= nn; j++) {
                                p = PHOTOROD__HA(k, j) + q * PHOTOROD__HA(k + 1, j);
                                if (k != nn - 1) {
                                    p += r * PHOTOROD__HA(k + 2, j);
                                    PHOTOROD__HA(k + 2, j) -= p * z;
                                }
                                PHOTOROD__HA(k + 1, j) -= p * y;
                                PHOTOROD__HA(k, j) -= p * x;
                            }
                            mmin = nn < k + 3 ? nn : k + 3;
                            for (i = l; i <= mmin; i++) {
                                p = x * PHOTOROD__HA(i, k) + y * PHOTOROD__HA(i, k + 1);
                                if (k != nn - 1) {
                                    p += z * PHOTOROD__HA(i, k + 2);
                                    PHOTOROD__HA(i, k + 2) -= p * r;
                                }
                                PHOTOROD__HA(i, k + 1) -= p * q;
                                PHOTOROD__HA(i, k) -= p;
                            }
                        }
                    }
                }
            }
        } while (l < nn - 1);
    }
    return 0;
}
#undef PHOTOROD__HA

/* The eigenvector y = yr + i yi (unit norm) of the real m x m matrix H (row
 * stride ldh) for its eigenvalue tr + i ti, by two steps of inverse
 * iteration with the complex LU (partial pivoting) of H - theta I in cr, ci
 * (m x m each); piv: m ints. */
static void pr__hess_eigvec(const pr_real *H, int ldh, int m, pr_real tr, pr_real ti, pr_real *cr, pr_real *ci,
                            int *piv, pr_real *yr, pr_real *yi)
{
    pr_real hn = PHOTOROD_R(0), tiny;
    int i, j, k, it;
    for (i = 0; i < m; i++)
        for (j = 0; j < m; j++) {
            cr[i * m + j] = H[(size_t)i * (size_t)ldh + (size_t)j] - (i == j ? tr : PHOTOROD_R(0));
            ci[i * m + j] = i == j ? -ti : PHOTOROD_R(0);
            hn += PHOTOROD_FABS(H[(size_t)i * (size_t)ldh + (size_t)j]);
        }
    tiny = PHOTOROD_EPS * (hn > PHOTOROD_R(0) ? hn : PHOTOROD_R(1));
    for (k = 0; k < m; k++) { /* LU with partial pivoting; a zero pivot becomes eps |H| */
        pr_real best = -PHOTOROD_R(1), pr_, pi_, d;
        int p = k;
        for (i = k; i < m; i++) {
            pr_real a = PHOTOROD_FABS(cr[i * m + k]) + PHOTOROD_FABS(ci[i * m + k]);
            if (a > best) { best = a; p = i; }
        }
        piv[k] = p;
        if (p != k)
            for (j = 0; j < m; j++) {
                pr_real t = cr[k * m + j]; cr[k * m + j] = cr[p * m + j]; cr[p * m + j] = t;
                t = ci[k * m + j]; ci[k * m + j] = ci[p * m + j]; ci[p * m + j] = t;
            }
        if (PHOTOROD_FABS(cr[k * m + k]) + PHOTOROD_FABS(ci[k * m + k]) < tiny) { cr[k * m + k] = tiny; ci[k * m + k] = PHOTOROD_R(0); }
        pr_ = cr[k * m + k]; pi_ = ci[k * m + k]; d = pr_ * pr_ + pi_ * pi_;
        for (i = k + 1; i < m; i++) {
            pr_real ar = cr[i * m + k], ai = ci[i * m + k];
            pr_real lr = (ar * pr_ + ai * pi_) / d, li = (ai * pr_ - ar * pi_) / d;
            cr[i * m + k] = lr; ci[i * m + k] = li;
            for (j = k + 1; j < m; j++) {
                cr[i * m + j] -= lr * cr[k * m + j] - li * ci[k * m + j];
                ci[i * m + j] -= lr * ci[k * m + j] + li * cr[k * m + j];
            }
        }
    }
    for (i = 0; i < m; i++) { yr[i] = PHOTOROD_R(1); yi[i] = PHOTOROD_R(0); }
    for (it = 0; it < 3; it++) {
        pr_real nrm = PHOTOROD_R(0);
        for (k = 0; k < m; k++) /* the row swaps (whole rows were swapped: all first) */
            if (piv[k] != k) {
                pr_real t = yr[k]; yr[k] = yr[piv[k]]; yr[piv[k]] = t;
                t = yi[k]; yi[k] = yi[piv[k]]; yi[piv[k]] = t;
            }
        for (k = 0; k < m; k++) { /* forward: L */
            for (i = k + 1; i < m; i++) {
                yr[i] -= cr[i * m + k] * yr[k] - ci[i * m + k] * yi[k];
                yi[i] -= cr[i * m + k] * yi[k] + ci[i * m + k] * yr[k];
            }
        }
        for (k = m - 1; k >= 0; k--) { /* backward: U */
            pr_real sr = yr[k], si = yi[k], ur = cr[k * m + k], ui = ci[k * m + k], d = ur * ur + ui * ui;
            for (j = k + 1; j < m; j++) {
                sr -= cr[k * m + j] * yr[j] - ci[k * m + j] * yi[j];
                si -= cr[k * m + j] * yi[j] + ci[k * m + j] * yr[j];
            }
            yr[k] = (sr * ur + si * ui) / d; yi[k] = (si * ur - sr * ui) / d;
        }
        for (i = 0; i < m; i++) nrm += yr[i] * yr[i] + yi[i] * yi[i];
        nrm = PHOTOROD_SQRT(nrm);
        if (!(nrm > PHOTOROD_R(0)) || !pr__finite(nrm)) nrm = PHOTOROD_R(1);
        for (i = 0; i < m; i++) { yr[i] /= nrm; yi[i] /= nrm; }
    }
}

/* The caller's work block of pr_linear_stability, in one layout function
 * (sizes and pointers alike): the Krylov basis V ((m+1) S), the projected
 * matrix H ((m+1) m), its copy for the QR, the Ritz values, the complex LU of
 * the eigenvector solves, the wanted Ritz vectors, one scratch state. */
typedef struct pr__lin_work {
    pr_real *V, *H, *Hq, *wr, *wi, *cr, *ci, *yr, *yi, *f;
    int *piv, *sel;
} pr__lin_work;

static size_t pr__lin_layout(size_t S, size_t m, size_t count, unsigned char *base, pr__lin_work *w)
{
    size_t at = 0, R = sizeof(pr_real), o[12];
    o[0] = pr__take(&at, pr__size_mul(m + 1, S), R);
    o[1] = pr__take(&at, pr__size_mul(m + 1, m), R);
    o[2] = pr__take(&at, pr__size_mul(m, m), R);
    o[3] = pr__take(&at, m, R);
    o[4] = pr__take(&at, m, R);
    o[5] = pr__take(&at, pr__size_mul(m, m), R);
    o[6] = pr__take(&at, pr__size_mul(m, m), R);
    o[7] = pr__take(&at, pr__size_mul(count, m), R);
    o[8] = pr__take(&at, pr__size_mul(count, m), R);
    o[9] = pr__take(&at, S, R);
    o[10] = pr__take(&at, m, sizeof(int));
    o[11] = pr__take(&at, count, sizeof(int));
    if (base && at != PHOTOROD__SIZE_BAD) {
        w->V = (pr_real *)(void *)(base + o[0]); w->H = (pr_real *)(void *)(base + o[1]);
        w->Hq = (pr_real *)(void *)(base + o[2]); w->wr = (pr_real *)(void *)(base + o[3]);
        w->wi = (pr_real *)(void *)(base + o[4]); w->cr = (pr_real *)(void *)(base + o[5]);
        w->ci = (pr_real *)(void *)(base + o[6]); w->yr = (pr_real *)(void *)(base + o[7]);
        w->yi = (pr_real *)(void *)(base + o[8]); w->f = (pr_real *)(void *)(base + o[9]);
        w->piv = (int *)(void *)(base + o[10]); w->sel = (int *)(void *)(base + o[11]);
    }
    return at == PHOTOROD__SIZE_BAD ? 0 : at + 16; /* + 16: room to align the block */
}

/* the options with their defaults; 0 for bad ones */
static int pr__lin_opts(const pr_sim *s, const pr_linear_opts *opts, pr_linear_opts *o)
{
    int S = pr_linear_state_size(s);
    if (opts) *o = *opts;
    else memset(o, 0, sizeof *o);
    if (o->count < 0 || o->count > 64 || o->krylov < 0 || o->krylov > 1000 || o->restarts < 0 ||
        o->restarts > 10000 || !pr__finite(o->shift) || !pr__finite(o->tol) || o->tol < PHOTOROD_R(0))
        return 0;
    if (o->count == 0) o->count = 4;
    if (o->krylov == 0) o->krylov = 3 * o->count + 10 > 40 ? 3 * o->count + 10 : 40;
    if (o->krylov > S) o->krylov = S;
    if (o->count > o->krylov - 1) o->count = o->krylov - 1;
    if (o->restarts == 0) o->restarts = 30;
    if (o->shift == PHOTOROD_R(0)) o->shift = PHOTOROD_R(1) / s->sc.tau;
    if (o->tol == PHOTOROD_R(0)) o->tol = PHOTOROD__BY_PRECISION(1e-12, 2e-5);
    return o->count >= 1;
}

PHOTOROD_DEF size_t pr_linear_stability_work_size(const pr_sim *s, const pr_linear_opts *opts)
{
    pr_linear_opts o;
    if (!s || !pr__lin_opts(s, opts, &o)) return 0;
    return pr__lin_layout((size_t)pr_linear_state_size(s), (size_t)o.krylov, (size_t)o.count, 0, 0);
}

static pr_real pr__lin_norm(const pr_real *v, int S)
{
    pr_real sum = PHOTOROD_R(0);
    int i;
    for (i = 0; i < S; i++) sum += v[i] * v[i];
    return PHOTOROD_SQRT(sum);
}

/* a fixed pseudo-random start (deterministic runs) on every component */
static void pr__lin_start(int S, pr_real *v)
{
    unsigned long seed = 271828u;
    int k;
    for (k = 0; k < S; k++) {
        seed = (seed * 1103515245u + 12345u) & 0x7fffffffu;
        v[k] = (pr_real)(long)(seed >> 8) / PHOTOROD_R(4194304) - PHOTOROD_R(1);
    }
}

/* v -= its projections on the basis vectors V[0..j] (S entries each), by
 * classical Gram-Schmidt done twice, the coefficients added to column j of H
 * (row stride m): the orthogonalisation of both Arnoldi runs, the
 * linearisation's and the monodromy's */
static void pr__orthogonalise(const pr_real *V, int S, int j, pr_real *v, pr_real *H, int m)
{
    int i, k, pass;
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i <= j; i++) {
            const pr_real *vi = V + (size_t)i * (size_t)S;
            pr_real d = PHOTOROD_R(0);
            for (k = 0; k < S; k++) d += vi[k] * v[k];
            for (k = 0; k < S; k++) v[k] -= d * vi[k];
            H[(size_t)i * (size_t)m + (size_t)j] += d;
        }
}

/* Arnoldi from the unit vector V[0]: V[0..m], H (m+1 x m, row stride m) with
 * classical Gram-Schmidt done twice; *mm = the dimension reached (less than
 * m on an invariant subspace) */
static int pr__lin_arnoldi(pr_sim *s, const pr__lin *ln, pr__lin_work *w, int m, int *mm, int *solves)
{
    const int S = ln->S;
    int j, k, rc;
    memset(w->H, 0, (size_t)(m + 1) * (size_t)m * sizeof(pr_real));
    for (j = 0; j < m; j++) {
        pr_real *vn = w->V + (size_t)(j + 1) * (size_t)S, nrm, n0;
        rc = pr__lin_op(s, ln, w->V + (size_t)j * (size_t)S, vn, w->f);
        (*solves)++;
        if (rc != PR_OK) return rc;
        n0 = pr__lin_norm(vn, S);
        pr__orthogonalise(w->V, S, j, vn, w->H, m);
        nrm = pr__lin_norm(vn, S);
        w->H[(size_t)(j + 1) * (size_t)m + (size_t)j] = nrm;
        *mm = j + 1;
        if (!(nrm > PHOTOROD_R(64) * PHOTOROD_EPS * n0)) { /* an invariant subspace: exact Ritz values */
            w->H[(size_t)(j + 1) * (size_t)m + (size_t)j] = PHOTOROD_R(0);
            return PR_OK;
        }
        for (k = 0; k < S; k++) vn[k] /= nrm;
    }
    return PR_OK;
}

/* the Ritz values theta of H (mm x mm), the count nearest the shift (largest
 * |theta|) into sel, their eigenvectors into yr, yi, and their residuals
 * |h_{mm+1,mm} y_mm| / |theta| into res; returns the number converged to
 * tol, or -1 if the QR failed */
static int pr__lin_ritz(pr__lin_work *w, int m, int mm, int count, pr_real tol, pr_real *res)
{
    int i, j, c, conv = 0;
    pr_real hlast = w->H[(size_t)mm * (size_t)m + (size_t)(mm - 1)];
    for (i = 0; i < mm; i++)
        for (j = 0; j < mm; j++) w->Hq[(size_t)i * (size_t)mm + (size_t)j] = w->H[(size_t)i * (size_t)m + (size_t)j];
    if (pr__hqr(w->Hq, mm, mm, w->wr, w->wi)) return -1;
    for (c = 0; c < count; c++) { /* selection by |theta|, largest first */
        int best = -1;
        pr_real bm = -PHOTOROD_R(1);
        for (i = 0; i < mm; i++) {
            pr_real a = w->wr[i] * w->wr[i] + w->wi[i] * w->wi[i];
            for (j = 0; j < c; j++)
                if (w->sel[j] == i) break;
            if (j == c && a > bm) { bm = a; best = i; }
        }
        w->sel[c] = best;
    }
    for (c = 0; c < count; c++) {
        int k = w->sel[c];
        pr_real *yr = w->yr + (size_t)c * (size_t)m, *yi = w->yi + (size_t)c * (size_t)m, th;
        memset(yr, 0, (size_t)m * sizeof(pr_real));
        memset(yi, 0, (size_t)m * sizeof(pr_real));
        if (k < 0) { res[c] = PHOTOROD__REAL_MAX; continue; }
        pr__hess_eigvec(w->H, m, mm, w->wr[k], w->wi[k], w->cr, w->ci, w->piv, yr, yi);
        th = PHOTOROD_SQRT(w->wr[k] * w->wr[k] + w->wi[k] * w->wi[k]);
        res[c] = PHOTOROD_FABS(hlast) * PHOTOROD_SQRT(yr[mm - 1] * yr[mm - 1] + yi[mm - 1] * yi[mm - 1]) /
                 (th > PHOTOROD_R(0) ? th : PHOTOROD_R(1));
        if (res[c] <= tol) conv++;
    }
    return conv;
}

/* out = V y: a Ritz vector (y of mm entries) in the full space of S entries,
 * V the Krylov basis, one column of S after another (the linearisation's
 * Arnoldi and the monodromy's share it) */
static void pr__basis_combine(const pr_real *V, int S, int mm, const pr_real *y, pr_real *out)
{
    int j, k;
    memset(out, 0, (size_t)S * sizeof(pr_real));
    for (j = 0; j < mm; j++)
        for (k = 0; k < S; k++) out[k] += y[j] * V[(size_t)j * (size_t)S + (size_t)k];
}

/* lambda = sigma + 1 / theta of selected Ritz value c */
static void pr__lin_lambda(const pr__lin_work *w, pr_real sigma, int c, pr_real *lr, pr_real *li)
{
    int k = w->sel[c];
    pr_real a = w->wr[k], b = w->wi[k], d = a * a + b * b;
    *lr = sigma + a / d;
    *li = -b / d;
}

/* the mode of selected Ritz value c into out (real part, then imaginary
 * part, S each), unit norm, its largest entry real and positive */
static void pr__lin_mode(const pr__lin_work *w, int S, int m, int mm, int c, pr_real *out)
{
    pr_real *re = out, *im = out + S, nrm = PHOTOROD_R(0), big = -PHOTOROD_R(1), cr = PHOTOROD_R(1), ci = PHOTOROD_R(0);
    int k;
    pr__basis_combine(w->V, S, mm, w->yr + (size_t)c * (size_t)m, re);
    pr__basis_combine(w->V, S, mm, w->yi + (size_t)c * (size_t)m, im);
    for (k = 0; k < S; k++) {
        pr_real a = re[k] * re[k] + im[k] * im[k];
        nrm += a;
        if (a > big) { big = a; cr = re[k]; ci = im[k]; }
    }
    nrm = PHOTOROD_SQRT(nrm);
    big = PHOTOROD_SQRT(big);
    if (!(nrm > PHOTOROD_R(0)) || !(big > PHOTOROD_R(0))) return;
    cr /= big * nrm; ci /= big * nrm; /* multiply by conj(c) / (|c| |y|) */
    for (k = 0; k < S; k++) {
        pr_real a = re[k], b = im[k];
        re[k] = a * cr + b * ci;
        im[k] = b * cr - a * ci;
    }
}

/* |A y - lambda B y| / |B y| for y = yr + i yi (at y, S each), lambda = lr + i li;
 * t: 4 S reals of scratch; ab is overwritten */
static pr_real pr__lin_pair_residual(pr_sim *s, const pr__lin *ln, const pr_real *y, pr_real lr, pr_real li, pr_real *t)
{
    const int S = ln->S;
    pr_real *Ar = t, *Ai = t + S, *Br = t + 2 * (size_t)S, *Bi = t + 3 * (size_t)S, num = PHOTOROD_R(0), den = PHOTOROD_R(0);
    int k;
    pr__lin_A(s, ln, y, Ar);
    pr__lin_A(s, ln, y + S, Ai);
    pr__lin_B(s, ln, y, Br);
    pr__lin_B(s, ln, y + S, Bi);
    for (k = 0; k < S; k++) {
        pr_real rr = Ar[k] - lr * Br[k] + li * Bi[k], ri = Ai[k] - lr * Bi[k] - li * Br[k];
        num += rr * rr + ri * ri;
        den += Br[k] * Br[k] + Bi[k] * Bi[k];
    }
    return den > PHOTOROD_R(0) ? PHOTOROD_SQRT(num / den) : PHOTOROD_SQRT(num);
}

PHOTOROD_DEF int pr_linear_stability(pr_sim *s, const pr_linear_opts *opts, void *work, size_t bytes,
                                     pr_linear *res, pr_real *re, pr_real *im, pr_real *err, pr_real *modes)
{
    pr_linear local;
    pr_linear_opts o;
    pr__lin ln;
    pr__lin_work w;
    unsigned char *base;
    pr_real resid[64], lr[64], li[64];
    int order[64], rc, S, m, mm = 0, conv = 0, it, c, k;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (!s) return PR_ERR_ARG;
    if (!pr__lin_opts(s, opts, &o)) return pr__fail(s, PR_ERR_ARG, "pr_linear_stability: opts");
    if (!work) return pr__fail(s, PR_ERR_ARG, "pr_linear_stability: work");
    if (pr__unanchored(s)) return pr__fail(s, PR_ERR_BC, "pr_linear_stability: a free-free rod has rigid translations");
    if (!pr__steady_model_ok(s))
        return pr__fail(s, PR_ERR_SCENE, "pr_linear_stability: the saturating kinetics is not supported");
    if (s->sc.free) /* the body's six unknowns are not in the linearised state (PHYSICS.md 16.2) */
        return pr__fail(s, PR_ERR_SCENE, "pr_linear_stability: a free swimmer's body is not in the linearisation");
    S = pr_linear_state_size(s);
    m = o.krylov;
    if (bytes < pr__lin_layout((size_t)S, (size_t)m, (size_t)o.count, 0, 0))
        return pr__fail(s, PR_ERR_MEMORY, "pr_linear_stability: work too small (pr_linear_stability_work_size)");
    base = (unsigned char *)work;
    base += (16u - ((size_t)base & 15u)) & 15u;
    pr__lin_layout((size_t)S, (size_t)m, (size_t)o.count, base, &w);
    pr__lin_setup(s, o.shift, &ln);
    res->shift = o.shift; res->state_size = S;
    if (PHOTOROD_FABS(PHOTOROD_R(1) + o.shift * ln.tau) < PHOTOROD_R(1e-3))
        return pr__fail(s, PR_ERR_SINGULAR, "pr_linear_stability: the shift is -1/tau, kappa0's own rate");
    pr__lin_assemble(s, &ln, o.shift, 1);
    rc = pr_band_factor_tol(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0));
    if (rc != PR_OK) return pr__fail(s, PR_ERR_SINGULAR, "pr_linear_stability: A - sigma B is singular");
    /* the start: a random vector through the operator (its image has no part
     * along the pencil's infinite eigenvalues, whose Jordan chains the
     * constraints make up to 3 long: 3 applications) */
    pr__lin_start(S, w.V + S);
    for (k = 0; k < 3 && rc == PR_OK; k++) { /* three times: the constraints' chains are of index 3 */
        rc = pr__lin_op(s, &ln, w.V + (k % 2 ? 0 : S), w.V + (k % 2 ? S : 0), w.f);
        res->solves++;
    }
    for (it = 0; rc == PR_OK; it++) {
        pr_real nrm = pr__lin_norm(w.V, S);
        if (!(nrm > PHOTOROD_R(0))) { rc = PR_ERR_EIGEN; break; }
        for (k = 0; k < S; k++) w.V[k] /= nrm;
        rc = pr__lin_arnoldi(s, &ln, &w, m, &mm, &res->solves);
        if (rc != PR_OK) break;
        conv = pr__lin_ritz(&w, m, mm, o.count > mm ? mm : o.count, o.tol, resid);
        if (conv < 0) { rc = PR_ERR_EIGEN; break; }
        res->restarts = it;
        if (conv == (o.count > mm ? mm : o.count) || it >= o.restarts) break;
        /* explicit restart from the sum of the wanted Ritz vectors */
        memset(w.V, 0, (size_t)S * sizeof(pr_real));
        for (c = 0; c < (o.count > mm ? mm : o.count); c++) {
            pr__basis_combine(w.V, S, mm, w.yr + (size_t)c * (size_t)m, w.f);
            for (k = 0; k < S; k++) w.V[k] += w.f[k];
            pr__basis_combine(w.V, S, mm, w.yi + (size_t)c * (size_t)m, w.f);
            for (k = 0; k < S; k++) w.V[k] += w.f[k];
        }
    }
    if (rc != PR_OK && rc != PR_ERR_EIGEN) return pr__fail(s, rc, "pr_linear_stability: a shifted solve failed");
    if (rc == PR_ERR_EIGEN) return pr__fail(s, rc, "pr_linear_stability: the projected QR did not converge");
    res->count = o.count > mm ? mm : o.count;
    res->converged = conv;
    for (c = 0; c < res->count; c++) { pr__lin_lambda(&w, o.shift, c, &lr[c], &li[c]); order[c] = c; }
    for (c = 1; c < res->count; c++) { /* decreasing real part, then imaginary part */
        int t = order[c];
        for (k = c; k > 0 && (lr[order[k - 1]] < lr[t] || (lr[order[k - 1]] == lr[t] && li[order[k - 1]] < li[t])); k--)
            order[k] = order[k - 1];
        order[k] = t;
    }
    for (c = 0; c < res->count; c++) {
        int q = order[c], kk = w.sel[q];
        pr_real th2 = w.wr[kk] * w.wr[kk] + w.wi[kk] * w.wi[kk];
        if (re) re[c] = lr[q];
        if (im) im[c] = li[q];
        if (err) err[c] = resid[q] / PHOTOROD_SQRT(th2); /* |d lambda| = |d theta| / |theta|^2 */
        if (lr[q] > PHOTOROD_R(0)) res->unstable++;
        if (modes) pr__lin_mode(&w, S, m, mm, q, modes + 2 * (size_t)c * (size_t)S);
    }
    if (modes && m + 1 >= 4) /* the pencil's own residual, V as scratch (the modes are out) */
        for (c = 0; c < res->count; c++) {
            pr_real r = pr__lin_pair_residual(s, &ln, modes + 2 * (size_t)c * (size_t)S, re ? re[c] : lr[order[c]],
                                              im ? im[c] : li[order[c]], w.V);
            if (!(r <= res->residual)) res->residual = r;
        }
    if (conv < res->count) return pr__fail(s, PR_ERR_EIGEN, "pr_linear_stability: not all eigenvalues converged");
    s->err = PR_OK;
    return PR_OK;
}

/* ---- the free turn under weak light (PHYSICS.md 16.4) ---------------------- */
/* the state turned by b about the clamp axis a (through xc0), each frame
 * turned back about its own tangent, into the trial arrays xt, qt, lt */
static void pr__turned_state(pr_sim *s, pr_vec3 a, pr_real b)
{
    pr_quat qa = pr_q_axis_angle(a, b), qb = pr_q_axis_angle(pr_v3(0, 0, 1), -b);
    pr_vec3 c = s->hd->xc[0];
    int i;
    for (i = 0; i <= s->n; i++) s->xt[i] = pr_v3_add(c, pr_q_rotate(qa, pr_v3_sub(s->x[i], c)));
    for (i = 0; i < s->n; i++) {
        s->qt[i] = pr_q_normalize(pr_q_mul(pr_q_mul(qa, s->q[i]), qb));
        s->lt[i] = pr_q_rotate(qa, s->lam[i]);
    }
}

PHOTOROD_DEF int pr_turn_drift(pr_sim *s, pr_real b, pr_real *rate, pr_real *G, pr_real *m_b)
{
    pr__ctx cx;
    pr_vec3 a;
    pr_real *u, g = PHOTOROD_R(0), m = PHOTOROD_R(0);
    int i, k;
    if (!s || !rate || !pr__finite(b)) return PR_ERR_ARG;
    *rate = PHOTOROD_R(0);
    if (s->B[0] != s->B[1]) return pr__fail(s, PR_ERR_SCENE, "pr_turn_drift: B1 != B2: no free turn");
    if (!(s->Cn > PHOTOROD_R(0))) return pr__fail(s, PR_ERR_SCENE, "pr_turn_drift: no drag (mu = 0)");
    if (!pr__steady_model_ok(s)) return pr__fail(s, PR_ERR_SCENE, "pr_turn_drift: the saturating kinetics");
    if (s->sc.free) return pr__fail(s, PR_ERR_SCENE, "pr_turn_drift: a free swimmer (the turn's drag has the body's)");
    a = pr_v3_sub(s->hd->xc[1], s->hd->xc[0]);
    if (!(pr_v3_norm(a) > PHOTOROD_R(0))) return pr__fail(s, PR_ERR_BC, "pr_turn_drift: the clamps coincide");
    a = pr_v3_scale(a, PHOTOROD_R(1) / pr_v3_norm(a));
    cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    cx.regularise = 0;
    cx.k0 = s->kt;
    pr__turned_state(s, a, b);
    u = s->ab; /* scratch: N reals of the band storage */
    if (!pr__turn_mode(s, &cx, u, 0) || !(pr__eig_dot_th(s, u, u) > PHOTOROD_R(1e4) * PHOTOROD_EPS))
        return pr__fail(s, PR_ERR_BC, "pr_turn_drift: no turn about the clamp axis (clamps off one axis, or straight)");
    /* the drag of the turn: -sum over segments of f . vbar for node velocities dx/db */
    for (i = 0; i < s->n; i++) {
        pr_vec3 vb = pr_v3_scale(pr_v3_add(pr__v3_at(u + PHOTOROD__IX(i)), pr__v3_at(u + PHOTOROD__IX(i + 1))),
                                 PHOTOROD_R(0.5) * s->cX);
        m -= pr_v3_dot(pr__segment_drag(s, vb, pr_q_rotate(s->qt[i], pr_v3(0, 0, 1))), vb);
    }
    /* the light's torques on the turned dark state, projected on the turn's
     * rotations (u stays in ab: an assembly without the Jacobian leaves it) */
    pr__steady_kappa0(s, s->qt, cx.qc, s->kt);
    pr__assemble(s, &cx, 0);
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) g += u[PHOTOROD__ITH(i) + k] * s->r[PHOTOROD__ITH(i) + k] / s->sT;
    *rate = g / m;
    if (G) *G = g;
    if (m_b) *m_b = m;
    return PR_OK;
}

/* ---- pseudo-arclength continuation in the intensity (PHYSICS.md 16.5) ------ */
/* dR/dp at the trial state, p = Lambda / lambda_ref: R is linear in kappa0*,
 * which is linear in Lambda, so dR/dp = R(lambda_ref) - R(0) exactly; into out */
static void pr__steady_dR_dp(pr_sim *s, pr__ctx *cx, pr_real lref, pr_real *out)
{
    pr_real keep = s->sc.intensity;
    int k;
    s->sc.intensity = lref;
    pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
    pr__assemble(s, cx, 0);
    memcpy(out, s->r, (size_t)s->N * sizeof(pr_real));
    s->sc.intensity = PHOTOROD_R(0);
    pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
    pr__assemble(s, cx, 0);
    for (k = 0; k < s->N; k++) out[k] -= s->r[k];
    s->sc.intensity = keep;
}

/* The continued parameter (PHYSICS.md 16.5): the intensity (key NULL: the
 * analytic dR/dp above) or a scene key k, p = value / ref. A key's value is
 * set with the sim's own derivation (pr__derive), keeping the Newton scales
 * and tolerances of the call's start (fix), so z means one thing in a call. */
typedef struct pr__cpar {
    const pr__key *k;   /* NULL: the intensity */
    pr_real ref;        /* the value's scale */
    pr_real sF, sT, sG, cX, cL, tol, creg, sreg, rtol; /* the sim's at the start */
    int adaptive;
} pr__cpar;

static pr_real pr__cpar_value(const pr_sim *s, const pr__cpar *c)
{
    pr_real v;
    if (!c->k) return s->sc.intensity;
    memcpy(&v, (const char *)&s->sc + c->k->offset, sizeof v);
    return v;
}

/* set the parameter to p (fix 1: the start's scales back after the derivation) */
static void pr__cpar_set(pr_sim *s, const pr__cpar *c, pr_real p, int fix)
{
    pr_real v = p * c->ref;
    if (!c->k) { s->sc.intensity = v; return; }
    memcpy((char *)&s->sc + c->k->offset, &v, sizeof v);
    (void)pr__derive(s); /* checked by the caller's pr__cpar_ok */
    s->tol = c->tol; s->creg = c->creg; s->sreg = c->sreg; s->rtol = c->rtol; s->adaptive = c->adaptive;
    if (fix) { s->sF = c->sF; s->sT = c->sT; s->sG = c->sG; s->cX = c->cX; s->cL = c->cL; }
}

/* the value and everything derived from it as they were at the start */
static void pr__cpar_restore(pr_sim *s, const pr__cpar *c, pr_real keep)
{
    if (!c->k) { s->sc.intensity = keep; return; }
    memcpy((char *)&s->sc + c->k->offset, &keep, sizeof keep);
    (void)pr__derive(s);
    s->tol = c->tol; s->creg = c->creg; s->sreg = c->sreg; s->rtol = c->rtol; s->adaptive = c->adaptive;
    s->sF = c->sF; s->sT = c->sT; s->sG = c->sG; s->cX = c->cX; s->cL = c->cL;
}

/* is p a value the scene accepts (the intensity: p >= 0)? The parameter is
 * left at p (fix 1) */
static int pr__cpar_ok(pr_sim *s, const pr__cpar *c, pr_real p)
{
    pr_section_props pp;
    pr_section sec;
    int ok;
    if (!pr__finite(p)) return 0;
    pr__cpar_set(s, c, p, 1); /* the caller goes on at p */
    if (!c->k) return p >= PHOTOROD_R(0);
    sec = pr__scene_section(&s->sc);
    ok = pr__key_ok(c->k, &s->sc) && pr_section_properties(&sec, s->sc.depth, s->sc.alpha, s->sc.lambda, &pp) == PR_OK;
    return ok;
}

/* dR/dp at the trial state into out, the parameter at p on return: the
 * intensity's exactly, a key's by a central difference (step eps^(1/4): its
 * error h^2 only slows Newton and tilts the predictor, never the root) */
static void pr__cpar_dR(pr_sim *s, pr__ctx *cx, const pr__cpar *c, pr_real p, pr_real *out)
{
    pr_real h = PHOTOROD_SQRT(PHOTOROD_SQRT(PHOTOROD_EPS)) * (PHOTOROD_R(1) + PHOTOROD_FABS(p)), pp = p + h, pm = p - h;
    int k;
    if (!c->k) { pr__steady_dR_dp(s, cx, c->ref, out); return; }
    pr__cpar_set(s, c, pp, 1);
    pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
    pr__assemble(s, cx, 0);
    memcpy(out, s->r, (size_t)s->N * sizeof(pr_real));
    pr__cpar_set(s, c, pm, 1);
    pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
    pr__assemble(s, cx, 0);
    for (k = 0; k < s->N; k++) out[k] = (out[k] - s->r[k]) / (pp - pm);
    pr__cpar_set(s, c, p, 1);
}

/* the unit tangent (dz, dp) at the trial state, J dz + R_p dp = 0: b = J^-1 R_p,
 * t = (-b, 1) / |.|, oriented like old (or toward dp > 0 if old is 0); rp and
 * b are N scratch reals each (b may alias t) */
static int pr__steady_tangent(pr_sim *s, pr__ctx *cx, const pr__cpar *c, pr_real p, pr_real *rp, pr_real *t)
{
    pr_real nrm = PHOTOROD_R(1), dot = PHOTOROD_R(0);
    int k, rc, N = s->N;
    pr__cpar_dR(s, cx, c, p, rp);
    pr__steady_kappa0(s, s->qt, cx->qc, s->kt);
    pr__assemble(s, cx, 1);
    pr__steady_coupling(s, cx, PHOTOROD_R(1));
    rc = pr_band_factor_tol(N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0));
    if (rc == PR_OK) rc = pr_band_solve(N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, rp, N, 1);
    if (rc != PR_OK) return rc;
    for (k = 0; k < N; k++) nrm += rp[k] * rp[k];
    nrm = PHOTOROD_SQRT(nrm);
    for (k = 0; k <= N; k++) dot += t[k] * (k < N ? -rp[k] : PHOTOROD_R(1));
    if (dot == PHOTOROD_R(0)) dot = PHOTOROD_R(1); /* first call: toward increasing p */
    for (k = 0; k < N; k++) t[k] = (dot < PHOTOROD_R(0) ? rp[k] : -rp[k]) / nrm;
    t[N] = (dot < PHOTOROD_R(0) ? PHOTOROD_R(-1) : PHOTOROD_R(1)) / nrm;
    return pr__finite(nrm) ? PR_OK : PR_ERR_NONFINITE;
}

/* x -= L d_x, q <- q exp(-d_th / 2), lambda -= (B/L^2) d_la for d in r, as one
 * call of pr__apply_update after the same damping of d and dp */
static int pr__steady_apply(pr_sim *s, const pr__ctx *cx, pr_real *dp, pr_real *step)
{
    pr_real rot = PHOTOROD_R(0), damp = PHOTOROD_R(1);
    int i, k;
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++)
            if (PHOTOROD_FABS(s->r[PHOTOROD__ITH(i) + k]) > rot) rot = PHOTOROD_FABS(s->r[PHOTOROD__ITH(i) + k]);
    if (rot > PHOTOROD_R(0.5)) damp = PHOTOROD_R(0.5) / rot;
    for (k = 0; k < s->N; k++) s->r[k] *= damp;
    *dp *= damp;
    k = pr__apply_update(s, cx, step);
    return k < 0 ? k : PR_OK;
}

/* one step along the branch in the parameter c (checked by the callers) */
static int pr__continue(pr_sim *s, pr__cpar *c, pr_real ds, pr_real *t, pr_steady *res)
{
    pr__ctx cx;
    pr_real *rp, *acc, p0, p, dp, step = PHOTOROD_R(1), keep, tn = PHOTOROD_R(0);
    const char *why = "pr_photostationary_continue: Newton failed";
    int N, k, it, rc = PR_ERR_NEWTON, maxit = 50;
    N = s->N;
    rp = t + (N + 1);
    acc = t + 2 * (N + 1);
    keep = pr__cpar_value(s, c);
    p0 = keep / c->ref;
    s->st.newton_iters = 0;
    memcpy(s->backup, s->state, s->state_bytes);
    cx = pr__ctx_static(s, s->xc_to, s->qc_to);
    cx.k0 = s->kt;
    pr__trial_from_state(s);
    for (k = 0; k <= N; k++) tn += t[k] * t[k];
    if (tn == PHOTOROD_R(0)) { /* a first call: the tangent here */
        rc = pr__steady_tangent(s, &cx, c, p0, rp, t);
        if (rc != PR_OK) { pr__cpar_restore(s, c, keep); return pr__fail(s, rc, "pr_photostationary_continue: the tangent"); }
    }
    /* predictor: ds along the tangent (the update subtracts what r holds) */
    for (k = 0; k < N; k++) s->r[k] = -ds * t[k];
    dp = -ds * t[N];
    rc = pr__steady_apply(s, &cx, &dp, &step);
    for (k = 0; k < N; k++) acc[k] = -s->r[k];
    p = p0 - dp;
    acc[N] = p - p0;
    for (it = 0; rc == PR_OK; it++) {
        pr_real nres = -ds, ta = PHOTOROD_R(0), tb = PHOTOROD_R(0), den;
        if (it >= maxit) { rc = PR_ERR_NEWTON; break; }
        if (!pr__cpar_ok(s, c, p)) { /* below Lambda = 0, or out of the key's range */
            why = "pr_photostationary_continue: the parameter would leave its range";
            rc = PR_ERR_NEWTON;
            break;
        }
        if (s->st.newton_iters >= cx.budget) { rc = PR_ERR_BUDGET; break; }
        pr__cpar_dR(s, &cx, c, p, rp);
        pr__steady_kappa0(s, s->qt, cx.qc, s->kt);
        pr__assemble(s, &cx, 1);
        pr__steady_coupling(s, &cx, PHOTOROD_R(1));
        for (k = 0; k <= N; k++) nres += t[k] * acc[k];
        if (it > 0) { /* at the rounding floor (as pr__steady_newton): converged */
            pr_real rmax[3] = {0, 0, 0};
            int noise = PHOTOROD_FABS(nres) <= PHOTOROD_R(64) * PHOTOROD_EPS * (PHOTOROD_R(1) + PHOTOROD_FABS(ds));
            for (k = 0; k < N; k++)
                if (PHOTOROD_FABS(s->r[k]) > rmax[(k % PR_SEGMENT_UNKNOWNS) / 3]) rmax[(k % PR_SEGMENT_UNKNOWNS) / 3] = PHOTOROD_FABS(s->r[k]);
            for (k = 0; k < 3; k++)
                if (rmax[k] > s->rtol * s->rmag[k]) noise = 0;
            if (noise) break;
        }
        s->st.newton_iters++;
        s->st.total_newton++;
        res->iterations++;
        rc = pr_band_factor_tol(N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0));
        if (rc == PR_OK) rc = pr_band_solve(N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->r, N, 1);
        if (rc == PR_OK) rc = pr_band_solve(N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, rp, N, 1);
        if (rc != PR_OK) break;
        /* the bordered system [[J, R_p], [t_z, t_p]] (dz, dp) = (R, N): dz = a - b dp */
        for (k = 0; k < N; k++) { ta += t[k] * s->r[k]; tb += t[k] * rp[k]; }
        den = t[N] - tb;
        if (!(PHOTOROD_FABS(den) > PHOTOROD_R(0))) { rc = PR_ERR_SINGULAR; break; }
        dp = (nres - ta) / den;
        for (k = 0; k < N; k++) s->r[k] -= rp[k] * dp;
        rc = pr__steady_apply(s, &cx, &dp, &step);
        if (rc != PR_OK) break;
        for (k = 0; k < N; k++) acc[k] -= s->r[k];
        p -= dp;
        acc[N] -= dp;
        if (step < s->tol && PHOTOROD_FABS(dp) < s->tol) break;
    }
    if (rc == PR_OK && !pr__cpar_ok(s, c, p)) {
        why = "pr_photostationary_continue: the parameter would leave its range";
        rc = PR_ERR_NEWTON;
    }
    if (rc == PR_OK) rc = pr__steady_tangent(s, &cx, c, p, rp, t);
    if (rc == PR_OK) {
        pr__ctx ce;
        pr__cpar_set(s, c, p, 0); /* the new value's own scales from here on */
        pr__steady_commit(s, &cx);
        rc = pr__state_finite(s) ? PR_OK : PR_ERR_NONFINITE;
        ce = pr__ctx_static(s, s->hd->xc, s->hd->qc);
        pr__trial_from_state(s);
        pr__steady_evaluate(s, &ce, res);
    }
    if (rc == PR_OK) { s->err = PR_OK; return PR_OK; }
    memcpy(s->state, s->backup, s->state_bytes);
    pr__cpar_restore(s, c, keep);
    return pr__fail(s, rc, why);
}

/* the checks both entry points share; NULL if the sim can be continued */
static const char *pr__continue_refusal(pr_sim *s, int *rc)
{
    *rc = PR_ERR_BC;
    if (pr__unanchored(s)) return "pr_photostationary_continue: a free-free rod has no steady state";
    *rc = PR_ERR_SCENE;
    if (!pr__steady_model_ok(s) || s->sc.light_model == PR_LIGHT_OFF)
        return "pr_photostationary_continue: needs the light on (reduced, or full with the linear law)";
    *rc = PR_OK;
    return 0;
}

static void pr__cpar_start(const pr_sim *s, pr__cpar *c)
{
    c->sF = s->sF; c->sT = s->sT; c->sG = s->sG; c->cX = s->cX; c->cL = s->cL;
    c->tol = s->tol; c->creg = s->creg; c->sreg = s->sreg; c->rtol = s->rtol; c->adaptive = s->adaptive;
}

PHOTOROD_DEF int pr_photostationary_continue(pr_sim *s, pr_real ds, pr_real lref, pr_real *t, pr_steady *res)
{
    pr_steady local;
    pr__cpar c;
    const char *why;
    int rc;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (!s || !t || !pr__finite(ds) || ds == PHOTOROD_R(0) || !pr__finite(lref) || lref < PHOTOROD_R(0)) return PR_ERR_ARG;
    if ((why = pr__continue_refusal(s, &rc)) != 0) return pr__fail(s, rc, why);
    memset(&c, 0, sizeof c);
    c.ref = lref == PHOTOROD_R(0) ? PHOTOROD_R(100) : lref;
    pr__cpar_start(s, &c);
    return pr__continue(s, &c, ds, t, res);
}

/* the keys the steady problem depends on without moving the clamps; for the
 * geometry keys, only where the section uses them and the reduced model's
 * Gamma (the full model's quadrature points are laid out once, at creation) */
static const char *pr__continue_key_refusal(const pr_sim *s, const char *key)
{
    static const char *const always[] = {"intensity", "psi1", "psi2", "E", "nu", "alpha", "lambda"};
    int i, sec = s->sc.section, reduced = s->sc.light_model == PR_LIGHT_REDUCED;
    for (i = 0; i < (int)(sizeof always / sizeof always[0]); i++)
        if (strcmp(key, always[i]) == 0) return 0;
    if (strcmp(key, "Lb") == 0 || strcmp(key, "phi") == 0 || strcmp(key, "L") == 0)
        return "pr_photostationary_continue_key: Lb, phi and L move the clamps (not supported)";
    if (strcmp(key, "D") == 0 || strcmp(key, "width") == 0 || strcmp(key, "thickness") == 0 || strcmp(key, "depth") == 0) {
        if (!reduced) return "pr_photostationary_continue_key: a geometry key needs the reduced light model";
        if (strcmp(key, "depth") == 0) return 0;
        if (strcmp(key, "D") == 0) return sec == PR_SECTION_CIRCLE ? 0 : "pr_photostationary_continue_key: D, but the section is not a circle";
        if (strcmp(key, "thickness") == 0) return sec != PR_SECTION_CIRCLE ? 0 : "pr_photostationary_continue_key: thickness, but the section is a circle";
        return sec == PR_SECTION_RECT ? 0 : "pr_photostationary_continue_key: width, but the section is not a rectangle";
    }
    if (!pr__key_named(key)) return "pr_photostationary_continue_key: unknown key";
    return "pr_photostationary_continue_key: the steady state does not depend on this key, or it is not a real one (not supported)";
}

PHOTOROD_DEF int pr_photostationary_continue_key(pr_sim *s, const char *key, pr_real ds, pr_real pref, pr_real *t,
                                                 pr_steady *res)
{
    pr_steady local;
    pr__cpar c;
    const char *why;
    int rc;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (!s || !key || !t || !pr__finite(ds) || ds == PHOTOROD_R(0) || !pr__finite(pref) || pref < PHOTOROD_R(0)) return PR_ERR_ARG;
    if (strcmp(key, "intensity") == 0) return pr_photostationary_continue(s, ds, pref, t, res);
    if ((why = pr__continue_key_refusal(s, key)) != 0) return pr__fail(s, PR_ERR_KEY, why);
    if ((why = pr__continue_refusal(s, &rc)) != 0) return pr__fail(s, rc, why);
    memset(&c, 0, sizeof c);
    c.k = pr__key_named(key);
    c.ref = pref;
    /* the same scale on every call of a walk: 1 rad, or the key's default */
    if (c.ref == PHOTOROD_R(0)) c.ref = c.k->kind == PR__K_ANGLE ? PHOTOROD_R(1) : PHOTOROD_FABS((pr_real)c.k->f.def);
    pr__cpar_start(s, &c);
    return pr__continue(s, &c, ds, t, res);
}

/* ---- periodic orbits by shooting (PHYSICS.md 16.6) -------------------------- */
/* the one-period map's bookkeeping: the state copies it starts from */
typedef struct pr__orb {
    int S, sec;              /* state size; the index of the section coordinate in y */
    int ou, oth, ow, ok, onc;/* offsets of y's parts (x at 0) */
    pr_real T0, dt, fd;      /* [s] the time scale of the velocities; the step; the FD step */
    unsigned char *base;     /* the starting state block (reference frames, multipliers' guesses) */
    unsigned char *mid;      /* the state before the last, shortened step */
    const pr_quat *qref;     /* the reference frames (in base) */
    int flows;
    long steps;
} pr__orb;

PHOTOROD_DEF int pr_orbit_state_size(const pr_sim *s)
{
    return s ? 12 * s->n + 6 + 2 * (s->n + 1) + s->npts * (s->n + 1) : 0;
}

/* kappa0 (and the cis field) of slot j evolve: the light is on and the slot has a joint */
static int pr__orb_slot_active(const pr_sim *s, int j)
{
    pr_quat qa, qb;
    int ia, ib;
    pr_real ell;
    return s->sc.light_model != PR_LIGHT_OFF && pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell);
}

/* y from the sim's state (the layout of pr_periodic_orbit) */
static void pr__orb_pack(const pr_sim *s, const pr__orb *o, pr_real *y)
{
    const pr_real L = s->sc.L, vs = o->T0 / L;
    int i, c;
    memset(y, 0, (size_t)o->S * sizeof(pr_real));
    for (i = 0; i <= s->n; i++) {
        if (pr__node_held(s, i)) continue;
        y[3 * i] = s->x[i].x / L; y[3 * i + 1] = s->x[i].y / L; y[3 * i + 2] = s->x[i].z / L;
        y[o->ou + 3 * i] = s->v[i].x * vs; y[o->ou + 3 * i + 1] = s->v[i].y * vs; y[o->ou + 3 * i + 2] = s->v[i].z * vs;
    }
    for (i = 0; i < s->n; i++) {
        pr_vec3 th = pr_q_rotvec(pr_q_mul(pr_q_conj(o->qref[i]), s->q[i]));
        y[o->oth + 3 * i] = th.x; y[o->oth + 3 * i + 1] = th.y; y[o->oth + 3 * i + 2] = th.z;
        y[o->ow + 3 * i] = s->w[i].x * o->T0; y[o->ow + 3 * i + 1] = s->w[i].y * o->T0;
        y[o->ow + 3 * i + 2] = s->w[i].z * o->T0;
    }
    for (i = 0; i <= s->n; i++) {
        if (!pr__orb_slot_active(s, i)) continue;
        y[o->ok + 2 * i] = s->kappa0[i].x * L; y[o->ok + 2 * i + 1] = s->kappa0[i].y * L;
        for (c = 0; c < s->npts; c++) y[o->onc + i * s->npts + c] = s->nc[(size_t)i * (size_t)s->npts + (size_t)c];
    }
}

/* the sim's state from y: the starting block with y's entries written in,
 * without history (every period starts like a fresh step, 16.6) */
static void pr__orb_unpack(pr_sim *s, const pr__orb *o, const pr_real *y)
{
    const pr_real L = s->sc.L, vs = L / o->T0;
    int i, c;
    memcpy(s->state, o->base, s->state_bytes);
    for (i = 0; i <= s->n; i++) {
        if (pr__node_held(s, i)) continue;
        s->x[i] = pr_v3(L * y[3 * i], L * y[3 * i + 1], L * y[3 * i + 2]);
        s->v[i] = pr_v3(vs * y[o->ou + 3 * i], vs * y[o->ou + 3 * i + 1], vs * y[o->ou + 3 * i + 2]);
    }
    for (i = 0; i < s->n; i++) {
        pr_vec3 th = pr_v3(y[o->oth + 3 * i], y[o->oth + 3 * i + 1], y[o->oth + 3 * i + 2]);
        s->q[i] = pr_q_normalize(pr_q_mul(o->qref[i], pr_q_exp(pr_v3_scale(th, PHOTOROD_R(0.5)))));
        s->w[i] = pr_v3(y[o->ow + 3 * i] / o->T0, y[o->ow + 3 * i + 1] / o->T0, y[o->ow + 3 * i + 2] / o->T0);
    }
    for (i = 0; i <= s->n; i++) {
        if (!pr__orb_slot_active(s, i)) continue;
        s->kappa0[i].x = y[o->ok + 2 * i] / L; s->kappa0[i].y = y[o->ok + 2 * i + 1] / L;
        for (c = 0; c < s->npts; c++) s->nc[(size_t)i * (size_t)s->npts + (size_t)c] = y[o->onc + i * s->npts + c];
    }
    s->hd->have_prev = 0;
    s->hd->have_light = 0;
    s->hd->dt_prev = PHOTOROD_R(0);
}

/* the steps of one period T: k whole steps of dt, then the rest r in
 * [0.01 dt, 1.01 dt] (a sliver below 0.01 dt joins the last whole step) */
static int pr__orb_split(const pr__orb *o, pr_real T, pr_real *r)
{
    int k = (int)PHOTOROD_FLOOR(T / o->dt);
    *r = T - (pr_real)k * o->dt;
    if (*r < PHOTOROD_R(0.01) * o->dt && k > 0) { k--; *r += o->dt; }
    return k;
}

/* out = P_T(y) (the sim ends there); if fT, also fT = T0 dP/dT by central
 * differences in the last step's length */
static int pr__orb_flow(pr_sim *s, pr__orb *o, const pr_real *y, pr_real T, pr_real *out, pr_real *fT, pr_real *scratch)
{
    pr_real r, d;
    int k = pr__orb_split(o, T, &r), i, rc = PR_OK;
    pr__orb_unpack(s, o, y);
    o->flows++;
    for (i = 0; i < k && rc == PR_OK; i++) rc = pr_step(s, o->dt);
    if (rc != PR_OK) return rc;
    memcpy(o->mid, s->state, s->state_bytes);
    rc = pr_step(s, r);
    o->steps += k + 1;
    if (rc != PR_OK) return rc;
    pr__orb_pack(s, o, out);
    if (!fT) return PR_OK;
    d = PHOTOROD_R(0.05) * r;
    memcpy(s->state, o->mid, s->state_bytes);
    rc = pr_step(s, r + d);
    if (rc != PR_OK) return rc;
    pr__orb_pack(s, o, fT);
    memcpy(s->state, o->mid, s->state_bytes);
    rc = pr_step(s, r - d);
    o->steps += 2;
    if (rc != PR_OK) return rc;
    pr__orb_pack(s, o, scratch);
    for (i = 0; i < o->S; i++) fT[i] = o->T0 * (fT[i] - scratch[i]) / (PHOTOROD_R(2) * d);
    return PR_OK;
}

/* Mv = (P_T(y + e v) - P) / e, the monodromy's action by a finite difference
 * (P = P_T(y)); yt is scratch */
static int pr__orb_monodromy(pr_sim *s, pr__orb *o, const pr_real *y, pr_real T, const pr_real *P, const pr_real *v,
                             pr_real *Mv, pr_real *yt)
{
    pr_real vn = PHOTOROD_R(0), yn = PHOTOROD_R(0), e;
    int i, rc;
    for (i = 0; i < o->S; i++) {
        if (PHOTOROD_FABS(v[i]) > vn) vn = PHOTOROD_FABS(v[i]);
        if (PHOTOROD_FABS(y[i]) > yn) yn = PHOTOROD_FABS(y[i]);
    }
    if (!(vn > PHOTOROD_R(0))) { memset(Mv, 0, (size_t)o->S * sizeof(pr_real)); return PR_OK; }
    e = o->fd * (PHOTOROD_R(1) + yn) / vn;
    for (i = 0; i < o->S; i++) yt[i] = y[i] + e * v[i];
    rc = pr__orb_flow(s, o, yt, T, Mv, 0, 0);
    if (rc != PR_OK) return rc;
    for (i = 0; i < o->S; i++) Mv[i] = (Mv[i] - P[i]) / e;
    return PR_OK;
}

/* ---- Arnoldi on a caller-supplied linear map: its dominant eigenvalues ---- */
typedef int (*pr__map_fn)(void *ctx, const pr_real *in, pr_real *out);
typedef struct pr__map_eig {
    pr_real *V;              /* (m+1) x S: the orthonormal Krylov basis */
    pr_real *H;              /* (m+1) x m, row stride m */
    pr_real *Hq, *wr, *wi;   /* m x m copy for the QR; the Ritz values */
    pr_real *cr, *ci, *yr, *yi; /* m x m each: complex LU scratch; Ritz vectors (row c: pair c) */
    pr_real *res;            /* m: the Ritz residuals |h_{m+1,m} y_m| */
    int *piv;                /* m */
} pr__map_eig;

/* mm <= m Arnoldi steps of map from the unit vector V[0] (classical
 * Gram-Schmidt twice); then the Ritz values and vectors of H. Returns PR_OK,
 * the map's error, or PR_ERR_EIGEN (QR not converged). */
static int pr__map_arnoldi(int S, int m, pr__map_fn map, void *ctx, pr__map_eig *w, int *mm)
{
    int j, i, k, rc;
    *mm = m;
    memset(w->H, 0, (size_t)(m + 1) * (size_t)m * sizeof(pr_real));
    for (j = 0; j < m; j++) {
        pr_real *vj = w->V + (size_t)(j + 1) * (size_t)S, nrm = PHOTOROD_R(0);
        rc = map(ctx, w->V + (size_t)j * (size_t)S, vj);
        if (rc != PR_OK) return rc;
        pr__orthogonalise(w->V, S, j, vj, w->H, m);
        for (k = 0; k < S; k++) nrm += vj[k] * vj[k];
        nrm = PHOTOROD_SQRT(nrm);
        w->H[(j + 1) * m + j] = nrm;
        if (!(nrm > PHOTOROD_R(1e3) * PHOTOROD_EPS * (PHOTOROD_FABS(w->H[j * m + j]) + PHOTOROD_R(1e-30)))) {
            *mm = j + 1; /* an invariant subspace: its eigenvalues are exact */
            w->H[(j + 1) * m + j] = PHOTOROD_R(0);
            break;
        }
        for (k = 0; k < S; k++) vj[k] /= nrm;
    }
    for (i = 0; i < *mm; i++)
        for (j = 0; j < *mm; j++) w->Hq[i * *mm + j] = w->H[i * m + j];
    if (pr__hqr(w->Hq, *mm, *mm, w->wr, w->wi)) return PR_ERR_EIGEN;
    for (k = 0; k < *mm; k++) {
        pr_real *yr = w->yr + (size_t)k * (size_t)m, *yi = w->yi + (size_t)k * (size_t)m, last;
        pr__hess_eigvec(w->H, m, *mm, w->wr[k], w->wi[k], w->cr, w->ci, w->piv, yr, yi);
        last = PHOTOROD_SQRT(yr[*mm - 1] * yr[*mm - 1] + yi[*mm - 1] * yi[*mm - 1]);
        w->res[k] = w->H[*mm * m + *mm - 1] * last;
    }
    return PR_OK;
}

/* the layout of pr__map_eig in base (or only its size) */
static size_t pr__map_eig_layout(size_t S, size_t m, unsigned char *base, pr__map_eig *w)
{
    size_t at = 0, R = sizeof(pr_real), o[10];
    o[0] = pr__take(&at, pr__size_mul(m + 1, S), R);
    o[1] = pr__take(&at, (m + 1) * m, R);
    o[2] = pr__take(&at, m * m, R);
    o[3] = pr__take(&at, m, R);
    o[4] = pr__take(&at, m, R);
    o[5] = pr__take(&at, m * m, R);
    o[6] = pr__take(&at, m * m, R);
    o[7] = pr__take(&at, 2 * m * m, R); /* yr, then yi */
    o[8] = pr__take(&at, m, R);
    o[9] = pr__take(&at, m, sizeof(int));
    if (base && w && at != PHOTOROD__SIZE_BAD) {
        w->V = (pr_real *)(void *)(base + o[0]); w->H = (pr_real *)(void *)(base + o[1]);
        w->Hq = (pr_real *)(void *)(base + o[2]); w->wr = (pr_real *)(void *)(base + o[3]);
        w->wi = (pr_real *)(void *)(base + o[4]); w->cr = (pr_real *)(void *)(base + o[5]);
        w->ci = (pr_real *)(void *)(base + o[6]); w->yr = (pr_real *)(void *)(base + o[7]);
        w->yi = w->yr + m * m; w->res = (pr_real *)(void *)(base + o[8]);
        w->piv = (int *)(void *)(base + o[9]);
    }
    return at;
}

/* the map of the Arnoldi on the monodromy */
typedef struct pr__orb_map { pr_sim *s; pr__orb *o; const pr_real *y, *P; pr_real T, *yt; } pr__orb_map;
static int pr__orb_map_apply(void *ctx, const pr_real *in, pr_real *out)
{
    pr__orb_map *c = (pr__orb_map *)ctx;
    return pr__orb_monodromy(c->s, c->o, c->y, c->T, c->P, in, out, c->yt);
}

/* everything pr_periodic_orbit keeps in the caller's memory */
typedef struct pr__orb_work {
    pr__map_eig e;           /* its V ((m+1) x (S+1)) is also the GMRES basis */
    pr_real *y, *P, *fT, *t1, *t2, *g, *cs, *sn, *Hg; /* Hg: GMRES Hessenberg (m+1) x m */
} pr__orb_work;

static size_t pr__orb_layout(size_t S, size_t m, size_t bytes_state, unsigned char *base, pr__orb_work *w,
                             unsigned char **b0, unsigned char **b1)
{
    size_t at = 0, R = sizeof(pr_real), o[12];
    o[0] = pr__take(&at, 1, bytes_state);
    o[1] = pr__take(&at, 1, bytes_state);
    o[2] = pr__take(&at, S + 1, R);
    o[3] = pr__take(&at, S + 1, R);
    o[4] = pr__take(&at, S + 1, R);
    o[5] = pr__take(&at, S + 1, R);
    o[6] = pr__take(&at, S + 1, R);
    o[7] = pr__take(&at, m + 1, R);
    o[8] = pr__take(&at, m + 1, R);
    o[9] = pr__take(&at, m + 1, R);
    o[10] = pr__take(&at, (m + 1) * m, R);
    o[11] = pr__take(&at, 1, pr__map_eig_layout(S + 1, m, 0, 0));
    if (base && w && at != PHOTOROD__SIZE_BAD) {
        *b0 = base + o[0]; *b1 = base + o[1];
        w->y = (pr_real *)(void *)(base + o[2]); w->P = (pr_real *)(void *)(base + o[3]);
        w->fT = (pr_real *)(void *)(base + o[4]); w->t1 = (pr_real *)(void *)(base + o[5]);
        w->t2 = (pr_real *)(void *)(base + o[6]); w->g = (pr_real *)(void *)(base + o[7]);
        w->cs = (pr_real *)(void *)(base + o[8]); w->sn = (pr_real *)(void *)(base + o[9]);
        w->Hg = (pr_real *)(void *)(base + o[10]);
        pr__map_eig_layout(S + 1, m, base + o[11], &w->e);
    }
    return at == PHOTOROD__SIZE_BAD ? at : at + 16u;
}

static int pr__orb_krylov(const pr_sim *s, const pr_orbit_opts *op)
{
    int m = op->krylov > 0 ? op->krylov : 30, S = pr_orbit_state_size(s);
    if (m > S) m = S;
    if (m > 200) m = 200;
    return m;
}

PHOTOROD_DEF size_t pr_orbit_work_size(const pr_sim *s, const pr_orbit_opts *op)
{
    if (!s || !op || op->krylov < 0 || op->multipliers < 0) return 0;
    return pr__orb_layout((size_t)pr_orbit_state_size(s), (size_t)pr__orb_krylov(s, op), s->state_bytes, 0, 0, 0, 0);
}

/* J v for the Newton-Krylov system in (y, T / T0): (M v_y - v_y + fT v_T, v_y[sec]) */
static int pr__orb_jac(pr_sim *s, pr__orb *o, pr__orb_work *w, pr_real T, const pr_real *v, pr_real *Jv)
{
    int i, rc = pr__orb_monodromy(s, o, w->y, T, w->P, v, Jv, w->t2);
    if (rc != PR_OK) return rc;
    for (i = 0; i < o->S; i++) Jv[i] += w->fT[i] * v[o->S] - v[i];
    Jv[o->S] = v[o->sec];
    return PR_OK;
}

/* GMRES (no restart, zero start) for J d = rhs (length S + 1, in t1): d into
 * t1; stops at |r| <= eta |rhs| or after m iterations; *its counts them */
static int pr__orb_gmres(pr_sim *s, pr__orb *o, pr__orb_work *w, int m, pr_real T, pr_real eta, int *its)
{
    const int S1 = o->S + 1;
    pr_real *V = w->e.V, *H = w->Hg, beta = pr__lin_norm(w->t1, S1);
    int j, i, k, rc, jm = 0;
    *its = 0;
    if (!(beta > PHOTOROD_R(0))) return PR_OK;
    for (k = 0; k < S1; k++) V[k] = w->t1[k] / beta;
    memset(w->g, 0, (size_t)(m + 1) * sizeof(pr_real));
    w->g[0] = beta;
    for (j = 0; j < m; j++) {
        pr_real *vj = V + (size_t)(j + 1) * (size_t)S1, h, t;
        rc = pr__orb_jac(s, o, w, T, V + (size_t)j * (size_t)S1, vj);
        if (rc != PR_OK) return rc;
        (*its)++;
        for (i = 0; i <= j; i++) { /* modified Gram-Schmidt */
            const pr_real *vi = V + (size_t)i * (size_t)S1;
            pr_real d = PHOTOROD_R(0);
            for (k = 0; k < S1; k++) d += vi[k] * vj[k];
            for (k = 0; k < S1; k++) vj[k] -= d * vi[k];
            H[i * m + j] = d;
        }
        h = pr__lin_norm(vj, S1);
        H[(j + 1) * m + j] = h;
        if (h > PHOTOROD_R(0))
            for (k = 0; k < S1; k++) vj[k] /= h;
        for (i = 0; i < j; i++) { /* the earlier Givens rotations */
            t = w->cs[i] * H[i * m + j] + w->sn[i] * H[(i + 1) * m + j];
            H[(i + 1) * m + j] = -w->sn[i] * H[i * m + j] + w->cs[i] * H[(i + 1) * m + j];
            H[i * m + j] = t;
        }
        t = PHOTOROD_SQRT(H[j * m + j] * H[j * m + j] + h * h);
        w->cs[j] = t > PHOTOROD_R(0) ? H[j * m + j] / t : PHOTOROD_R(1);
        w->sn[j] = t > PHOTOROD_R(0) ? h / t : PHOTOROD_R(0);
        H[j * m + j] = t;
        H[(j + 1) * m + j] = PHOTOROD_R(0);
        w->g[j + 1] = -w->sn[j] * w->g[j];
        w->g[j] *= w->cs[j];
        jm = j + 1;
        if (PHOTOROD_FABS(w->g[j + 1]) <= eta * beta || !(h > PHOTOROD_R(0))) break;
    }
    for (i = jm - 1; i >= 0; i--) { /* back substitution into g */
        for (k = i + 1; k < jm; k++) w->g[i] -= H[i * m + k] * w->g[k];
        if (!(PHOTOROD_FABS(H[i * m + i]) > PHOTOROD_R(0))) return PR_ERR_SINGULAR;
        w->g[i] /= H[i * m + i];
    }
    memset(w->t1, 0, (size_t)S1 * sizeof(pr_real));
    for (i = 0; i < jm; i++)
        for (k = 0; k < S1; k++) w->t1[k] += w->g[i] * V[(size_t)i * (size_t)S1 + (size_t)k];
    return PR_OK;
}

/* the scene is an autonomous system with a one-step state (16.6) */
static const char *pr__orb_refusal(const pr_sim *s)
{
    int f;
    if (s->sc.free) return "pr_periodic_orbit: a free swimmer (its body is not in the orbit's state)";
    for (f = 0; f < PR_SCHEDULE_FIELDS; f++)
        if (s->sc.schedule[f].count > 0) return "pr_periodic_orbit: a light schedule (not autonomous)";
    if (s->sc.light_model != PR_LIGHT_OFF &&
        (s->sc.pulse_period > PHOTOROD_R(0) || s->sc.light_duration > PHOTOROD_R(0) ||
         s->hd->t < s->sc.light_t_on + s->sc.light_ramp))
        return "pr_periodic_orbit: the light changes in time (pulses, duration, or before its ramp ends)";
    if (s->sc.stepper == PR_STEPPER_TRAPEZOID || (s->sc.stepper == PR_STEPPER_BDF2 && s->sc.rho_inf != PHOTOROD_R(0)))
        return "pr_periodic_orbit: a trapezoid part in the stepper (its step needs the last step's forces)";
    return 0;
}

/* the Floquet multipliers at the converged orbit (y, P, fT in w) */
static int pr__orb_multipliers(pr_sim *s, pr__orb *o, pr__orb_work *w, int m, pr_real T, int want, pr_orbit *res,
                               pr_real *re, pr_real *im, pr_real *modes)
{
    pr__orb_map mc;
    pr_real fn = pr__lin_norm(w->fT, o->S), best = PHOTOROD_R(-1);
    int mm, k, c, j, rc, triv = -1, order[200];
    mc.s = s; mc.o = o; mc.y = w->y; mc.P = w->P; mc.T = T; mc.yt = w->t2;
    pr__lin_start(o->S, w->e.V);
    {
        pr_real nrm = pr__lin_norm(w->e.V, o->S);
        for (k = 0; k < o->S; k++) w->e.V[k] /= nrm;
    }
    rc = pr__map_arnoldi(o->S, m, pr__orb_map_apply, &mc, &w->e, &mm);
    if (rc != PR_OK) return rc;
    /* the trivial multiplier: the Ritz vector closest to the flow's direction */
    for (k = 0; k < mm; k++) {
        pr_real ar, ai, al;
        pr__basis_combine(w->e.V, o->S, mm, w->e.yr + (size_t)k * (size_t)m, w->t1);
        pr__basis_combine(w->e.V, o->S, mm, w->e.yi + (size_t)k * (size_t)m, w->t2);
        ar = ai = PHOTOROD_R(0);
        for (j = 0; j < o->S; j++) { ar += w->t1[j] * w->fT[j]; ai += w->t2[j] * w->fT[j]; }
        al = PHOTOROD_SQRT(ar * ar + ai * ai) / (fn > PHOTOROD_R(0) ? fn : PHOTOROD_R(1));
        if (al > best) { best = al; triv = k; }
    }
    res->trivial_re = w->e.wr[triv]; res->trivial_im = w->e.wi[triv]; res->trivial_align = best;
    for (k = 0, c = 0; k < mm; k++) /* the rest by decreasing modulus */
        if (k != triv) {
            pr_real a = w->e.wr[k] * w->e.wr[k] + w->e.wi[k] * w->e.wi[k];
            for (j = c; j > 0; j--) {
                pr_real b = w->e.wr[order[j - 1]] * w->e.wr[order[j - 1]] + w->e.wi[order[j - 1]] * w->e.wi[order[j - 1]];
                if (b >= a) break;
                order[j] = order[j - 1];
            }
            order[j] = k;
            c++;
        }
    res->count = want < c ? want : c;
    res->ritz_residual = w->e.res[triv];
    for (c = 0; c < res->count; c++) {
        k = order[c];
        if (re) re[c] = w->e.wr[k];
        if (im) im[c] = w->e.wi[k];
        if (c == 0) res->largest = PHOTOROD_SQRT(w->e.wr[k] * w->e.wr[k] + w->e.wi[k] * w->e.wi[k]);
        if (w->e.res[k] > res->ritz_residual) res->ritz_residual = w->e.res[k];
        if (modes) {
            pr__basis_combine(w->e.V, o->S, mm, w->e.yr + (size_t)k * (size_t)m, modes + 2 * (size_t)c * (size_t)o->S);
            pr__basis_combine(w->e.V, o->S, mm, w->e.yi + (size_t)k * (size_t)m, modes + (2 * (size_t)c + 1) * (size_t)o->S);
        }
    }
    return PR_OK;
}

static int pr__periodic_orbit(pr_sim *s, const pr_orbit_opts *op, void *work, size_t bytes, pr_orbit *res,
                              pr_real *re, pr_real *im, pr_real *modes);
PHOTOROD_DEF int pr_periodic_orbit(pr_sim *s, const pr_orbit_opts *op, void *work, size_t bytes, pr_orbit *res,
                                   pr_real *re, pr_real *im, pr_real *modes)
{
    pr_real keep;
    int rc;
    if (!s || !op) return pr__periodic_orbit(s, op, work, bytes, res, re, im, modes);
    /* the steps' own tolerance: the shooting map is defined only to it (16.6) */
    keep = s->tol;
    if (op->step_tol > PHOTOROD_R(0)) s->tol = op->step_tol;
    else if (sizeof(pr_real) >= sizeof(double) && s->tol > PHOTOROD_R(1e-12)) s->tol = PHOTOROD_R(1e-12);
    rc = pr__periodic_orbit(s, op, work, bytes, res, re, im, modes);
    s->tol = keep;
    return rc;
}
static int pr__periodic_orbit(pr_sim *s, const pr_orbit_opts *op, void *work, size_t bytes, pr_orbit *res,
                              pr_real *re, pr_real *im, pr_real *modes)
{
    pr_orbit local;
    pr__orb o;
    pr__orb_work w;
    unsigned char *base;
    const char *why;
    pr_real T, tol, level;
    int m, it, k, rc = PR_OK, node, conv = 0, e;
    if (!res) res = &local;
    memset(res, 0, sizeof *res);
    if (!s || !op || !work || !pr__finite(op->period) || !pr__finite(op->tol) || !pr__finite(op->fd) ||
        op->tol < PHOTOROD_R(0) || op->fd < PHOTOROD_R(0) || !pr__finite(op->step_tol) || op->step_tol < PHOTOROD_R(0) || op->coord < 0 || op->coord > 2 || op->max_iter < 0 ||
        op->node < -1 || op->node > s->n || op->krylov < 0 || op->multipliers < 0)
        return s ? pr__fail(s, PR_ERR_ARG, "pr_periodic_orbit: arguments") : PR_ERR_ARG;
    if ((why = pr__orb_refusal(s)) != 0) return pr__fail(s, PR_ERR_SCENE, why);
    for (e = 0; e < 2; e++)
        if (pr_v3_norm(pr_v3_sub(s->xc_to[e], s->hd->xc[e])) > PHOTOROD_R(0) ||
            s->qc_to[e].w != s->hd->qc[e].w || s->qc_to[e].x != s->hd->qc[e].x || s->qc_to[e].y != s->hd->qc[e].y ||
            s->qc_to[e].z != s->hd->qc[e].z)
            return pr__fail(s, PR_ERR_BC, "pr_periodic_orbit: a clamp is moving (not autonomous)");
    if (!(op->period >= PHOTOROD_R(2) * s->sc.dt)) return pr__fail(s, PR_ERR_ARG, "pr_periodic_orbit: period below 2 dt");
    m = pr__orb_krylov(s, op);
    if (op->multipliers >= m) return pr__fail(s, PR_ERR_ARG, "pr_periodic_orbit: multipliers >= krylov");
    o.S = pr_orbit_state_size(s);
    if (bytes < pr__orb_layout((size_t)o.S, (size_t)m, s->state_bytes, 0, 0, 0, 0))
        return pr__fail(s, PR_ERR_MEMORY, "pr_periodic_orbit: work too small (pr_orbit_work_size)");
    base = (unsigned char *)work;
    base += (16u - ((size_t)base & 15u)) & 15u;
    pr__orb_layout((size_t)o.S, (size_t)m, s->state_bytes, base, &w, &o.base, &o.mid);
    memcpy(o.base, s->state, s->state_bytes);
    memcpy(s->backup, s->state, s->state_bytes); /* pr_step overwrites backup: base is the copy that counts */
    o.qref = (const pr_quat *)(const void *)(o.base + ((const unsigned char *)s->q - s->state));
    o.ou = 3 * (s->n + 1); o.oth = 2 * o.ou; o.ow = o.oth + 3 * s->n; o.ok = o.ow + 3 * s->n;
    o.onc = o.ok + 2 * (s->n + 1);
    o.T0 = op->period; o.dt = s->sc.dt;
    o.fd = op->fd > PHOTOROD_R(0) ? op->fd : PHOTOROD_R(10) * PHOTOROD_SQRT(PHOTOROD_EPS);
    o.flows = 0; o.steps = 0;
    node = op->node < 0 || op->node == 0 ? s->n / 2 : op->node;
    if (pr__node_held(s, node)) return pr__fail(s, PR_ERR_ARG, "pr_periodic_orbit: the section node is held");
    o.sec = 3 * node + (op->coord == 0 ? 1 : op->coord == 1 ? 2 : 0);
    tol = op->tol > PHOTOROD_R(0) ? op->tol : sizeof(pr_real) < sizeof(double) ? PHOTOROD_R(1e-3) : PHOTOROD_R(1e-10);
    pr__orb_pack(s, &o, w.y);
    level = w.y[o.sec];
    w.y[o.S] = PHOTOROD_R(1); /* T / T0 */
    for (it = 0; it < (op->max_iter > 0 ? op->max_iter : 20); it++) {
        pr_real fmax = PHOTOROD_R(0), dmax = PHOTOROD_R(0), ymax = PHOTOROD_R(0);
        int its;
        T = o.T0 * w.y[o.S];
        if (!(T >= PHOTOROD_R(2) * o.dt)) { rc = PR_ERR_NEWTON; break; }
        rc = pr__orb_flow(s, &o, w.y, T, w.P, w.fT, w.t1);
        if (rc != PR_OK) break;
        for (k = 0; k < o.S; k++) {
            w.t1[k] = w.y[k] - w.P[k]; /* the right-hand side -F */
            if (PHOTOROD_FABS(w.t1[k]) > fmax) fmax = PHOTOROD_FABS(w.t1[k]);
        }
        w.t1[o.S] = level - w.y[o.sec];
        res->residual = fmax;
        if (conv) break; /* the residual at the converged point, P and fT there */
        rc = pr__orb_gmres(s, &o, &w, m, T, sizeof(pr_real) < sizeof(double) ? PHOTOROD_R(1e-3) : PHOTOROD_R(1e-7), &its);
        res->gmres += its;
        res->iterations++;
        if (rc != PR_OK) break;
        for (k = 0; k < o.S; k++) {
            if (PHOTOROD_FABS(w.t1[k]) > dmax) dmax = PHOTOROD_FABS(w.t1[k]);
            if (PHOTOROD_FABS(w.y[k]) > ymax) ymax = PHOTOROD_FABS(w.y[k]);
        }
        if (dmax > PHOTOROD_R(0.1) * (PHOTOROD_R(1) + ymax)) /* a damped step far from the orbit */
            for (k = 0; k <= o.S; k++) w.t1[k] *= PHOTOROD_R(0.1) * (PHOTOROD_R(1) + ymax) / dmax;
        for (k = 0; k <= o.S; k++) w.y[k] += w.t1[k];
        res->correction = PHOTOROD_FABS(w.t1[o.S]) / w.y[o.S];
        if (res->correction < tol && dmax < tol * (PHOTOROD_R(1) + ymax)) conv = 1;
    }
    res->flows = o.flows; res->steps = o.steps; res->state_size = o.S;
    T = o.T0 * w.y[o.S];
    res->period = T; res->frequency = PHOTOROD_R(1) / T;
    if (rc == PR_OK && !conv) rc = PR_ERR_NEWTON;
    if (rc == PR_OK && op->multipliers > 0) {
        rc = pr__orb_multipliers(s, &o, &w, m, T, op->multipliers, res, re, im, modes);
        res->flows = o.flows; res->steps = o.steps;
    }
    if (rc != PR_OK) {
        memcpy(s->state, o.base, s->state_bytes);
        return pr__fail(s, rc, rc == PR_ERR_NEWTON ? "pr_periodic_orbit: Newton did not converge"
                               : rc == PR_ERR_EIGEN ? "pr_periodic_orbit: the projected QR did not converge"
                                                    : "pr_periodic_orbit: a step of the shooting failed");
    }
    pr__orb_unpack(s, &o, w.y); /* the section point, at the starting time (base's) */
    s->err = PR_OK;
    return PR_OK;
}
#endif /* PHOTOROD_IMPLEMENTATION_DONE */
#endif /* PHOTOROD_IMPLEMENTATION */

/*
 * LICENSE (MIT)
 * Copyright (c) 2026 the photorod authors
 * Permission is hereby granted, free of charge, to any person obtaining a copy
 * of this software and associated documentation files (the "Software"), to
 * deal in the Software without restriction, including without limitation the
 * rights to use, copy, modify, merge, publish, distribute, sublicense, and/or
 * sell copies of the Software, and to permit persons to whom the Software is
 * furnished to do so, subject to the following conditions: the above
 * copyright notice and this permission notice shall be included in all
 * copies or substantial portions of the Software. THE SOFTWARE IS PROVIDED
 * "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED.
 */
