/* Cost of a free swimmer's step against a clamped one (issue 15): the seed's Fig. 6 spatial
 * scene (Lb 0.95, phi 120 deg, 500 W/m^2, psi1 30, psi2 0, water), dt = 1 ms, n = 32 (or
 * argv[1]); the clamped fiber, and the same fiber free on a bead of a = 20 um (PHYSICS.md
 * section 12). Both are pre-stressed and run 300 steps past the start; then blocks of 300
 * steps alternate (clamped, free, clamped, ...) nine times, so that a drift of the machine's
 * speed hits both alike; each block is timed in the process's CPU time (a shared machine
 * then slows both without charging one for the other's waits). Prints per mode the median
 * microseconds per step, Newton iterations per step and microseconds per Newton iteration,
 * and the ratios free / clamped. Build in float with -DPHOTOROD_REAL=float (the Makefile
 * builds both). */
#include "bench.h"

/* [s] CPU time of this process */
static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static pr_sim *make(int n, int free_body)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    int err, k;
    sc.n = n;
    pr_scene_set(&sc, "Lb", "0.95");
    pr_scene_set(&sc, "phi", "120");
    pr_scene_set(&sc, "intensity", "500");
    pr_scene_set(&sc, "psi1", "30");
    pr_scene_set(&sc, "psi2", "0");
    if (free_body) { pr_scene_set(&sc, "free", "1"); pr_scene_set(&sc, "bead_radius", "20e-6"); }
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) return 0;
    for (k = 0; k < 300; k++)
        if (pr_step(s, sc.dt) != PR_OK) return 0;
    return s;
}

/* one block of steps: [s] per step, and Newton iterations per step */
static int block(pr_sim *s, int steps, double *sec, double *its)
{
    pr_stats a, b;
    double t0;
    int k;
    memset(&a, 0, sizeof a); memset(&b, 0, sizeof b);
    pr_get_stats(s, &a);
    t0 = cpu_now();
    for (k = 0; k < steps; k++)
        if (pr_step(s, PHOTOROD_R(1e-3)) != PR_OK) return 0;
    *sec = (cpu_now() - t0) / steps;
    pr_get_stats(s, &b);
    *its = (double)(b.total_newton - a.total_newton) / steps;
    return 1;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    enum { R = 9 };
    int n = argc > 1 ? atoi(argv[1]) : 32, r, rounds = R, steps = 300;
    double wall0 = now();
    pr_sim *sc = make(n, 0), *sf = make(n, 1);
    double tc[R], tf[R], ic[R], iff[R], pc[R], pf[R], ratio[R], pratio[R];
    if (!sc || !sf) { printf("setup failed\n"); return 3; }
    for (r = 0; r < rounds; r++) {
        if (!block(sc, steps, &tc[r], &ic[r]) || !block(sf, steps, &tf[r], &iff[r])) { printf("step failed\n"); return 3; }
        pc[r] = tc[r] / ic[r]; pf[r] = tf[r] / iff[r];
        ratio[r] = tf[r] / tc[r]; pratio[r] = pf[r] / pc[r];
    }
    qsort(tc, R, sizeof tc[0], cmp); qsort(tf, R, sizeof tf[0], cmp); qsort(ic, R, sizeof ic[0], cmp);
    qsort(iff, R, sizeof iff[0], cmp); qsort(pc, R, sizeof pc[0], cmp); qsort(pf, R, sizeof pf[0], cmp);
    qsort(ratio, R, sizeof ratio[0], cmp); qsort(pratio, R, sizeof pratio[0], cmp);
    printf("# bench_free: Fig. 6 spatial scene, n = %d, dt = 1 ms, precision %s; medians of %d blocks of %d steps (CPU time)\n", n,
           sizeof(pr_real) == sizeof(float) ? "float" : "double", rounds, steps);
    printf("%-10s %10s %12s %14s\n", "mode", "us/step", "newton/step", "us/iteration");
    printf("%-10s %10.1f %12.2f %14.1f\n", "clamped", 1e6 * tc[R / 2], ic[R / 2], 1e6 * pc[R / 2]);
    printf("%-10s %10.1f %12.2f %14.1f\n", "free", 1e6 * tf[R / 2], iff[R / 2], 1e6 * pf[R / 2]);
    printf("free / clamped per step: median %.3f (min %.3f, max %.3f); per Newton iteration: median %.3f\n",
           ratio[R / 2], ratio[0], ratio[R - 1], pratio[R / 2]);
    printf("(wall time of the whole run %.1f s; machine: see bench/RESULTS.md)\n", now() - wall0);
    pr_sim_destroy(sc); pr_sim_destroy(sf);
    return 0;
}
