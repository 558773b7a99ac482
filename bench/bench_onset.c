/* Issue 14, onset: the predictions of the steady-state analysis against time-
 * domain runs, n = 32, dt = 1 ms (BDF2), round fiber in water.
 * 1. Fig. 3A scene (Lb 0.95, phi 120, psi1 30, psi2 0): pr_turn_drift has no
 *    zero on the dark circle, so no photo-stationary state branches off it
 *    and the fiber turns at every weak intensity with the predicted
 *    f / Lambda = 1 / (Lambda int db m_b / G). Measured: the motion
 *    tracker's frequency at 5, 10 and 25 W/m^2 (after a transient of 2
 *    periods, over 2 more).
 * 2. The same scene at psi1 = 90: the stable branch that starts at b = 180
 *    deg, continued in steps of 10 W/m^2 to 0.95 and 1.05 times its Hopf
 *    intensity (build/onset's figure, given here), its leading eigenvalue
 *    there, and the time domain from the steady state with kappa0 perturbed
 *    by 1e-6: the frequency of the midpoint's z (upward zero crossings of
 *    z - z* after 2 s) and the growth rate of |x - x*| between t = 3 s and
 *    3 s + 2 T (T the measured period: a complex mode repeats its shape every
 *    period, so the ratio is exp(2 T Re lambda) exactly). */
#include "bench.h"

static pr_scene fig3(double psi1_deg, double lam)
{
    pr_scene sc = pr_scene_default();
    sc.n = 32; sc.Lb = (pr_real)0.95; sc.phi = (pr_real)(120 * 3.14159265358979323846 / 180);
    sc.psi1 = (pr_real)(psi1_deg * 3.14159265358979323846 / 180); sc.psi2 = 0; sc.intensity = (pr_real)lam;
    return sc;
}

/* the drift's predicted f / Lambda [Hz m^2/W] (0 if G has a zero) */
static double predicted(void)
{
    pr_sim *s = bench_prestressed(fig3(30, 100));
    double T = 0;
    int k, K = 720, sign = 0;
    for (k = 0; k < K; k++) {
        pr_real r;
        if (pr_turn_drift(s, (pr_real)(2 * 3.14159265358979323846 * k / K), &r, 0, 0) != PR_OK) exit(1);
        if (k == 0) sign = r > 0 ? 1 : -1;
        if ((r > 0 ? 1 : -1) != sign) return 0;
        T += 2 * 3.14159265358979323846 / K / (double)r;
    }
    pr_sim_destroy(s);
    return 1 / fabs(T) / 100;
}

static double measured_frequency(double lam, double f_guess)
{
    pr_scene sc = fig3(30, lam);
    pr_sim *s = bench_prestressed(sc);
    pr_motion m;
    pr_motion_result r;
    double T = 1 / f_guess, t_end = 4.5 * T + 1;
    pr_motion_init(&m, s, -1, (pr_real)(2 * T + 1));
    while ((double)pr_time(s) < t_end) {
        if (pr_step(s, sc.dt) != PR_OK) { printf("step failed\n"); exit(1); }
        pr_motion_update(&m, s, 0);
    }
    pr_motion_get(&m, &r);
    pr_sim_destroy(s);
    return (double)r.frequency;
}

/* the b = 180 branch at psi1 = 90 continued to lam; sim left there */
static pr_sim *branch180(double lam)
{
    pr_scene sc = fig3(90, 10);
    pr_sim *s = bench_prestressed(sc);
    int n = sc.n, i;
    pr_real *x = malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    pr_quat *q = malloc(sizeof(pr_quat) * (size_t)n);
    pr_quat qa = pr_q_axis_angle(pr_v3(1, 0, 0), (pr_real)3.14159265358979323846);
    pr_quat qb = pr_q_axis_angle(pr_v3(0, 0, 1), (pr_real)-3.14159265358979323846);
    double l;
    pr_nodes(s, x); pr_frames(s, q);
    for (i = 0; i <= n; i++) {
        pr_vec3 p = pr_q_rotate(qa, pr_v3(x[3 * i], x[3 * i + 1], x[3 * i + 2]));
        x[3 * i] = p.x; x[3 * i + 1] = p.y; x[3 * i + 2] = p.z;
    }
    for (i = 0; i < n; i++) q[i] = pr_q_mul(pr_q_mul(qa, q[i]), qb);
    for (l = 10;; l += 10) {
        double li = l < lam ? l : lam;
        pr_sim_destroy(s);
        s = bench_prestressed(fig3(90, li));
        pr_set_state(s, x, q, 0, 0);
        if (pr_photostationary(s, 0, 0) != PR_OK) { printf("branch lost at %g\n", li); exit(1); }
        pr_nodes(s, x); pr_frames(s, q);
        if (li == lam) break;
    }
    free(x); free(q);
    return s;
}

int main(void)
{
    static const double lams[3] = {5, 10, 25};
    double t0 = now(), pf = predicted(), lc = 156.88, fr[2] = {0.95, 1.05};
    int k;
    printf("# bench_onset: Fig. 3A scene (Lb 0.95, phi 120, psi2 0), n = 32, dt = 1 ms, precision %s\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("# psi1 = 30: predicted f / Lambda = %.6f Hz m^2/W (pr_turn_drift: no zero on the dark circle)\n", pf);
    printf("%12s %14s %14s %12s\n", "Lambda", "f measured", "f predicted", "meas/pred-1");
    for (k = 0; k < 3; k++) {
        double f = measured_frequency(lams[k], pf * lams[k]);
        printf("%12.1f %14.6f %14.6f %12.2e\n", lams[k], f, pf * lams[k], f / (pf * lams[k]) - 1);
    }
    printf("\n# psi1 = 90, the branch from b = 180 deg; Hopf at %.2f W/m^2 (build/onset --n 32 --psi1 90)\n", lc);
    printf("%12s %12s %12s %12s %12s %12s\n", "Lambda", "Re lambda1", "Im/2pi [Hz]", "td rate", "td f [Hz]", "|x-x*| 3+2T");
    for (k = 0; k < 2; k++) {
        pr_sim *s = branch180(fr[k] * lc);
        int n = pr_segments(s), i, crossings = 0;
        pr_real re[4], im[4], *x0 = malloc(sizeof(pr_real) * 3 * (size_t)(n + 1)), *x = malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
        pr_vec3 *k0 = malloc(sizeof(pr_vec3) * (size_t)(n + 1));
        pr_linear_opts o;
        pr_linear lin;
        size_t wb;
        void *w;
        double d4 = 0, d8 = 0, zprev = 0, tfirst = 0, tlast = 0, *hist = malloc(sizeof(double) * 10001), T;
        long k3;
        long step;
        memset(&o, 0, sizeof o);
        wb = pr_linear_stability_work_size(s, &o);
        w = malloc(wb);
        pr_linear_stability(s, &o, w, wb, &lin, re, im, 0, 0);
        pr_nodes(s, x0);
        pr_curvatures(s, 0, k0);
        for (i = 0; i <= n; i++) { k0[i].x *= (pr_real)(1 + 1e-6 * (i % 3 - 1)); k0[i].y *= (pr_real)(1 + 1e-6 * (i % 5 - 2)); }
        pr_set_kappa0(s, k0);
        for (step = 1; step <= 10000; step++) {
            double z, d = 0;
            if (pr_step(s, PHOTOROD_R(1e-3)) != PR_OK) { printf("step failed\n"); return 1; }
            pr_nodes(s, x);
            z = (double)x[3 * (n / 2) + 2] - (double)x0[3 * (n / 2) + 2];
            if (step > 2000 && zprev < 0 && z >= 0) { if (!crossings) tfirst = step * 1e-3; tlast = step * 1e-3; crossings++; }
            zprev = z;
            for (i = 0; i < 3 * (n + 1); i++) d += ((double)x[i] - (double)x0[i]) * ((double)x[i] - (double)x0[i]);
            hist[step] = sqrt(d);
        }
        /* one complex mode repeats its shape every period T: |x - x*| at t and
         * t + 2 T differ by exp(2 T Re lambda) exactly (t = 3 s) */
        T = crossings > 1 ? (tlast - tfirst) / (crossings - 1) : 1;
        k3 = 3000 + (long)(2 * T / 1e-3 + 0.5);
        if (k3 > 10000) k3 = 10000;
        d4 = hist[3000]; d8 = hist[k3];
        printf("%12.2f %12.5f %12.5f %12.5f %12.5f %12.2e\n", fr[k] * lc, (double)re[0], fabs((double)im[0]) / (2 * 3.14159265358979323846),
               log(d8 / d4) / ((double)(k3 - 3000) * 1e-3), crossings > 1 ? (crossings - 1) / (tlast - tfirst) : 0.0, d8);
        printf("#   its eigenvalues nearest 1/tau: %.5f%+.5fi %.5f%+.5fi %.5f%+.5fi %.5f%+.5fi\n", (double)re[0], (double)im[0],
               (double)re[1], (double)im[1], (double)re[2], (double)im[2], (double)re[3], (double)im[3]);
        free(x0); free(x); free(k0); free(w); free(hist);
        pr_sim_destroy(s);
    }
    printf("# wall %.1f s\n", now() - t0);
    return 0;
}
