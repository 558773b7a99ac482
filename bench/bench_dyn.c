/* Issue 14: the photo-stationary state of the seed's Fig. 3B scene at
 * psi1 = 90 (Lb 0.95, phi 120 deg, 200 W/m^2, light along +Y, round fiber in
 * water, full inertia) and its linear stability, against the time domain.
 * For n = 32 and 64: pr_photostationary from the pre-stressed shape (Newton
 * iterations, scaled residual), the rightmost eigenvalues by
 * pr_linear_stability, and the growth rate of a time-domain run started from
 * the steady state with kappa0 perturbed by 1e-9 relative, measured as the
 * slope of log |x(t) - x*| over t = 3..4 s (float: 1..2 s; dt 0.5 and 0.25 ms, BDF2). Then
 * the cost at n = 32 and 128: one steady Newton solve, 4 and 10
 * eigenvalues (best of repeats for >= 0.3 s). The 10 reach into the
 * cluster of kappa0's relaxation modes near -1/tau (about 2 (n + 1) of them,
 * barely split), which the Krylov space must hold: krylov = 2 (n + 1) + 40
 * for them, the default (40) for 4. Build in float with
 * -DPHOTOROD_REAL=float (the Makefile builds both). */
#include "bench.h"

static pr_sim *fig3b(int n)
{
    pr_scene sc = pr_scene_default();
    int err;
    pr_sim *s;
    sc.n = n; sc.Lb = (pr_real)0.95; sc.phi = (pr_real)(120 * 3.14159265358979323846 / 180); sc.intensity = 200;
    sc.psi1 = (pr_real)(3.14159265358979323846 / 2); sc.psi2 = 0;
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) { printf("setup failed\n"); exit(1); }
    return s;
}

/* the eigenvalues nearest the default shift (1/tau); returns the seconds taken */
static double eigen(pr_sim *s, int count, int krylov, pr_real *re, pr_real *im, pr_real *er, pr_linear *lin)
{
    pr_linear_opts o;
    size_t wb;
    void *work;
    double t0;
    int rc;
    memset(&o, 0, sizeof o);
    o.count = count;
    o.krylov = krylov;
    wb = pr_linear_stability_work_size(s, &o);
    work = malloc(wb);
    t0 = now();
    rc = pr_linear_stability(s, &o, work, wb, lin, re, im, er, 0);
    t0 = now() - t0;
    if (rc != PR_OK) printf("# pr_linear_stability: %s (%d of %d converged)\n", pr_error_string(rc), lin->converged, lin->count);
    free(work);
    return t0;
}

/* growth rate of |x - x*| over t = 3..4 s from the steady state, step dt
 * (in float over 1..2 s: the float steady state is off by ~1e-7 relative, which
 * grows out of the linear range by 3 s) */
static double growth(int n, double dt)
{
    pr_sim *s = fig3b(n);
    pr_real *x0 = malloc(sizeof(pr_real) * 3 * (size_t)(n + 1)), *x = malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    pr_vec3 *k0 = malloc(sizeof(pr_vec3) * (size_t)(n + 1));
    double d3 = 0, d4 = 0;
    const double t_end = sizeof(pr_real) == sizeof(float) ? 2.0 : 4.0;
    long k, steps = (long)(t_end / dt + 0.5);
    int i;
    if (pr_photostationary(s, 0, 0) != PR_OK) { printf("steady state failed\n"); exit(1); }
    pr_nodes(s, x0);
    pr_curvatures(s, 0, k0);
    for (i = 0; i <= n; i++) {
        k0[i].x *= (pr_real)(1 + 1e-9 * (i % 3 - 1));
        k0[i].y *= (pr_real)(1 + 1e-9 * (i % 5 - 2));
    }
    pr_set_kappa0(s, k0);
    for (k = 1; k <= steps; k++) {
        if (pr_step(s, (pr_real)dt) != PR_OK) { printf("step failed\n"); exit(1); }
        if (k == (long)((t_end - 1) / dt + 0.5) || k == steps) {
            double d = 0;
            pr_nodes(s, x);
            for (i = 0; i < 3 * (n + 1); i++) d += ((double)x[i] - (double)x0[i]) * ((double)x[i] - (double)x0[i]);
            if (k == steps) d4 = sqrt(d); else d3 = sqrt(d);
        }
    }
    free(x0); free(x); free(k0);
    pr_sim_destroy(s);
    return log(d4 / d3);
}

int main(void)
{
    static const int ns[2] = {32, 64}, cn[2] = {32, 128};
    int t, k;
    printf("# bench_dyn: Fig. 3B scene at psi1 = 90 (Lb 0.95, phi 120, 200 W/m^2, psi2 0), round fiber in water\n");
    printf("# precision %s\n", sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("%4s %6s %10s %10s %14s %12s %12s %12s %12s\n", "n", "newton", "residual", "rounding", "lambda1 [1/s]",
           "lambda2", "td 0.5ms", "td 0.25ms", "td/eig - 1");
    for (t = 0; t < 2; t++) {
        pr_sim *s = fig3b(ns[t]);
        pr_steady st;
        pr_linear lin;
        pr_real re[4], im[4], er[4];
        double g1, g2;
        if (pr_photostationary(s, 0, &st) != PR_OK) { printf("steady state failed\n"); return 1; }
        eigen(s, 4, 0, re, im, er, &lin);
        g1 = growth(ns[t], 5e-4);
        g2 = growth(ns[t], 2.5e-4);
        printf("%4d %6d %10.2e %10.2e %14.6f %12.6f %12.6f %12.6f %12.2e\n", ns[t], st.iterations, (double)st.residual,
               (double)st.rounding, (double)re[0], (double)re[1], g1, g2, g2 / (double)re[0] - 1);
        printf("#   eigenvalues nearest 1/tau:");
        for (k = 0; k < lin.count; k++) printf(" %.6f%+.6fi (err %.1e)", (double)re[k], (double)im[k], (double)er[k]);
        printf("\n");
        pr_sim_destroy(s);
    }
    printf("\n%4s %14s %8s %14s %8s %14s %8s %8s\n", "n", "steady [ms]", "iters", "4 eig [ms]", "solves", "10 eig [ms]", "solves", "conv");
    for (t = 0; t < 2; t++) {
        double best[3] = {1e9, 1e9, 1e9}, t0;
        int its = 0, sol4 = 0, sol10 = 0, reps;
        pr_real re[10], im[10], er[10];
        pr_linear lin;
        for (reps = 0, t0 = now(); now() - t0 < 0.3 || reps < 3; reps++) {
            pr_sim *s = fig3b(cn[t]);
            pr_steady st;
            double a = now(), b;
            pr_photostationary(s, 0, &st);
            b = now() - a;
            if (b < best[0]) best[0] = b;
            its = st.iterations;
            b = eigen(s, 4, 0, re, im, er, &lin); sol4 = lin.solves;
            if (b < best[1]) best[1] = b;
            b = eigen(s, 10, 2 * (cn[t] + 1) + 40, re, im, er, &lin); sol10 = lin.solves;
            if (b < best[2]) best[2] = b;
            pr_sim_destroy(s);
        }
        printf("%4d %14.2f %8d %14.2f %8d %14.2f %8d %8d\n", cn[t], 1e3 * best[0], its, 1e3 * best[1], sol4, 1e3 * best[2], sol10,
               lin.converged);
    }
    return 0;
}
