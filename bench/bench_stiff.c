/* Issue 14, onset with a stiffened turn: rectangles 15 um thick along Y (d1)
 * and 15 (1 + e) um wide, whose pre-stressed buckle (toward +Y) bends the weak
 * axis, with Fig. 3A's light and pre-stress (Lb 0.95, phi 120, psi1 30, psi2
 * 0), n = 32, in water. For each e: the photo-stationary branch from the
 * pre-stressed shape, continued in the intensity (steps of 5 W/m^2, each
 * Newton solve from the last) to where it ends, located by bisection to
 * 0.01 W/m^2, or to where its leading eigenvalue first stops being negative
 * (Lambda_c: "end" or "unstable"), with the leading eigenvalue at the first
 * point and at the last stable one; then time-domain runs as a new user would
 * make them (from the pre-stressed shape, light on at t = 0, dt = 1 ms, 40 s
 * or 2 / e s if longer, the motion tracker over the second half) at 0.95 and
 * 1.05 Lambda_c; for e = 0.05 also at 1.02, 1.1,
 * 1.2 Lambda_c: the frequency just above, against the saddle-node-on-a-
 * circle law f^2 proportional to Lambda - Lambda_c. */
#include "bench.h"

static pr_scene rect(double e, double lam)
{
    pr_scene sc = pr_scene_default();
    sc.n = 32; sc.Lb = (pr_real)0.95; sc.phi = (pr_real)(120 * 3.14159265358979323846 / 180);
    sc.psi1 = (pr_real)(30 * 3.14159265358979323846 / 180); sc.psi2 = 0; sc.intensity = (pr_real)lam;
    sc.section = PR_SECTION_RECT; sc.thickness = (pr_real)15e-6; sc.width = (pr_real)(15e-6 * (1 + e));
    return sc;
}

/* the steady state at lam from shape (x, q); on success (x, q) become it and
 * *re its leading eigenvalue */
static int steady(double e, double lam, pr_real *x, pr_quat *q, double *re)
{
    pr_sim *s = bench_prestressed(rect(e, lam));
    int ok;
    pr_set_state(s, x, q, 0, 0);
    ok = pr_photostationary(s, 0, 0) == PR_OK;
    if (ok) {
        pr_linear_opts o;
        pr_linear lin;
        pr_real r[2], im[2];
        size_t wb;
        void *w;
        memset(&o, 0, sizeof o);
        o.count = 2;
        wb = pr_linear_stability_work_size(s, &o);
        w = malloc(wb);
        pr_linear_stability(s, &o, w, wb, &lin, r, im, 0, 0);
        *re = (double)r[0];
        free(w);
        pr_nodes(s, x); pr_frames(s, q);
    }
    pr_sim_destroy(s);
    return ok;
}

/* Walk the branch from the pre-stressed shape: steps of 5 W/m^2, halved
 * (back from the last good point) when Newton fails, down to 0.01 W/m^2: the
 * end. *lam_u: the first intensity (to the same resolution) at which the
 * leading eigenvalue is not negative, or 0 if the branch stays stable to its
 * end; the walk stops there (the return value is then the last stable point). */
static double branch_end(double e, double *re_first, double *re_end, double *lam_u)
{
    pr_sim *s = bench_prestressed(rect(e, 0));
    int n = 32;
    pr_real *x = malloc(sizeof(pr_real) * 3 * (n + 1)), *xs = malloc(sizeof(pr_real) * 3 * (n + 1));
    pr_quat *q = malloc(sizeof(pr_quat) * n), *qs = malloc(sizeof(pr_quat) * n);
    double lam = 0, step = 5, re = 0;
    pr_nodes(s, x); pr_frames(s, q);
    pr_sim_destroy(s);
    *re_first = 0; *lam_u = 0;
    while (step > 0.01 && lam + step <= 2000) {
        memcpy(xs, x, sizeof(pr_real) * 3 * (n + 1)); memcpy(qs, q, sizeof(pr_quat) * n);
        if (!steady(e, lam + step, xs, qs, &re)) { step *= 0.5; continue; }
        if (re >= 0) { /* unstable there: bisect from the stable side */
            *lam_u = lam + step;
            step *= 0.5;
            continue;
        }
        if (lam == 0) *re_first = re;
        lam += step; *re_end = re;
        memcpy(x, xs, sizeof(pr_real) * 3 * (n + 1)); memcpy(q, qs, sizeof(pr_quat) * n);
    }
    free(x); free(q); free(xs); free(qs);
    return lam;
}

/* a time-domain run from the pre-stressed shape, light on at t = 0: 40 s,
 * and longer for small e (2 / e s: weak light is slow), the tracker after half */
static void run(double e, double lam, char *cls, double *f)
{
    pr_scene sc = rect(e, lam);
    pr_sim *s = bench_prestressed(sc);
    pr_motion m;
    pr_motion_result r;
    double t_end = 2 / e > 40 ? 2 / e : 40;
    pr_motion_init(&m, s, -1, (pr_real)(0.5 * t_end));
    while ((double)pr_time(s) < t_end) {
        if (pr_step(s, sc.dt) != PR_OK) { printf("step failed\n"); exit(1); }
        pr_motion_update(&m, s, 0);
    }
    pr_motion_get(&m, &r);
    strcpy(cls, pr_motion_name(r.motion));
    *f = (double)r.frequency;
    pr_sim_destroy(s);
}

int main(void)
{
    static const double es[5] = {0.01, 0.02, 0.05, 0.1, 0.2}, above[3] = {1.02, 1.1, 1.2};
    double t0 = now(), lc05 = 0;
    int k;
    printf("# bench_stiff: rectangles 15 x 15 (1 + e) um, Fig. 3A light and pre-stress, n = 32, dt = 1 ms, precision %s\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("%6s %12s %8s %14s %14s %24s %24s\n", "e", "Lambda_c", "kind", "lead re first", "lead re end",
           "0.95 Lc: class f[Hz]", "1.05 Lc: class f[Hz]");
    for (k = 0; k < 5; k++) {
        double rf = 0, re = 0, lu = 0, lend = branch_end(es[k], &rf, &re, &lu), f1, f2, lc = lu > 0 ? lu : lend;
        char c1[32], c2[32];
        if (es[k] == 0.05) lc05 = lc;
        run(es[k], 0.95 * lc, c1, &f1);
        run(es[k], 1.05 * lc, c2, &f2);
        printf("%6.2f %12.2f %8s %14.5f %14.5f %15s %8.4f %15s %8.4f\n", es[k], lc, lu > 0 ? "unstable" : "end", rf, re, c1,
               f1, c2, f2);
    }
    printf("\n# e = 0.05 just above Lambda_c = %.2f: f^2 / (Lambda / Lambda_c - 1) is constant for a saddle-node on a circle\n", lc05);
    printf("%10s %12s %12s %14s\n", "Lambda/Lc", "class", "f [Hz]", "f^2/(L/Lc-1)");
    for (k = 0; k < 3; k++) {
        double f;
        char c[32];
        run(0.05, above[k] * lc05, c, &f);
        printf("%10.2f %12s %12.5f %14.5f\n", above[k], c, f, f * f / (above[k] - 1));
    }
    printf("# wall %.1f s\n", now() - t0);
    return 0;
}
