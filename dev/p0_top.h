/* SPDX-License-Identifier: MIT */
/* photorod.h - light-driven elastic fibers in one C header           v0.1.0
 *
 * A Kirchhoff rod (inextensible, unshearable, with inertia and fluid drag)
 * whose spontaneous curvature is driven by light through trans-cis
 * photochemistry: pre-stressed liquid-crystal-elastomer fibers that flap,
 * whirl and swim under steady light (Maghsoodi & Bhattacharya, "Light-induced
 * swirling and locomotion"). The model, with every sign fixed, is PHYSICS.md;
 * section numbers in the comments below refer to it.
 *
 * Do this:
 *     #define PHOTOROD_IMPLEMENTATION
 * before you include this file in ONE C or C++ file to create the
 * implementation; every other file just includes it.
 *
 * QUICK START (compiles as is; link with -lm)
 *
 *     #define PHOTOROD_IMPLEMENTATION
 *     #include "photorod.h"
 *     #include <stdio.h>
 *     int main(void) {
 *         pr_scene sc = pr_scene_default();           // the seed's Fig. 2 scene
 *         int err, k;
 *         pr_scene_set(&sc, "Lb", "0.95");             // text keys, angles in degrees
 *         pr_sim *sim = pr_sim_create(&sc, &err);      // or pr_sim_init on your memory
 *         if (!sim || pr_prestress(sim) != PR_OK) return 1;
 *         for (k = 0; k < 100; k++)
 *             if ((err = pr_step(sim, sc.dt)) != PR_OK) { puts(pr_error_string(err)); break; }
 *         printf("t = %g s\n", (double)pr_time(sim));
 *         pr_sim_destroy(sim);
 *         return 0;
 *     }
 *
 * CONFIGURATION (define before including)
 *     macro                    default          meaning
 *     PHOTOROD_REAL            double           scalar type: double or float (the
 *                                               microcontroller build); libm calls
 *                                               follow (sqrtf ...), no hidden doubles
 *     PHOTOROD_STATIC          (undefined)      give every function static linkage
 *     PHOTOROD_MALLOC(size)    malloc(size)     allocator of pr_sim_create; define
 *     PHOTOROD_FREE(ptr)       free(ptr)          both or neither; pr_sim_init on
 *                                               caller memory needs no heap at all
 *     PHOTOROD_ASSERT(cond)    nothing          checks of the library's own logic
 *     PHOTOROD_TRACE_NEWTON(it, r, rmag, tol)   a debugging hook per Newton iteration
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
    PR_ERR_KEY = -3,        /* pr_scene_set: unknown key */
    PR_ERR_VALUE = -4,      /* pr_scene_set: malformed or out-of-range value */
    PR_ERR_SCENE = -5,      /* the scene is inconsistent (see pr_scene_check) */
    PR_ERR_MEMORY = -6,     /* memory block too small, or allocation failed */
    PR_ERR_NEWTON = -7,     /* a step did not converge, even in sub-steps */
    PR_ERR_NONFINITE = -8,  /* a NaN or Inf appeared; the state was restored */
    PR_ERR_BC = -9,         /* the operation needs other boundary conditions */
    PR_ERR_DT = -10         /* dt not finite or not positive */
};



