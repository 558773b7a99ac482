/* Cost of one stability analysis (pr_stability_analysis: the lowest
 * eigenvalue of the constrained stiffness and its mode) against n, at two
 * states of the Fig. 2 scene (Lb 0.9, phi 60 deg, 300 W/m^2, psi1 30, psi2
 * 20, round fiber in water, dt = 1 ms): the pre-stressed equilibrium at
 * t = 0 (the null mode excluded) and the whirling fiber at t = 0.5 s. Each
 * evaluation is repeated for >= 0.3 s; prints microseconds per evaluation,
 * the inverse iterations (band solves), LU factorizations and inertia counts
 * of one evaluation, its ratio to one pr_step at the same state, and the
 * least-squares exponent of time against n. Build in float with
 * -DPHOTOROD_REAL=float (the Makefile builds both). */
#include "bench.h"


/* microseconds per analysis at the sim's state; one result in *st */
static double time_analysis(pr_sim *s, pr_stability *st)
{
    double t0 = now(), t1;
    int reps = 0;
    do {
        if (pr_stability_analysis(s, 0, st, 0) != PR_OK) return -1;
        reps++;
    } while ((t1 = now()) - t0 < 0.3 || reps < 3);
    return 1e6 * (t1 - t0) / reps;
}

int main(void)
{
    static const int ns[] = {16, 32, 64, 128, 256, 512, 1024};
    int k, nk = (int)(sizeof ns / sizeof ns[0]);
    double lx[16], ly[16], sx = 0, sy = 0, sxx = 0, sxy = 0, slope;
    printf("# bench_eig: one pr_stability_analysis, Fig. 2 scene (round fiber in water), dt = 1 ms\n");
    printf("# precision %s; state A = pre-stressed equilibrium (t = 0), B = whirling (t = 0.5 s)\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("%6s %5s %10s %10s %6s %5s %6s %10s %10s\n", "n", "state", "us/eval", "sigma", "iters", "LUs", "counts",
           "us/step", "eval/step");
    for (k = 0; k < nk; k++) {
        pr_scene sc = pr_scene_default();
        pr_sim *s;
        pr_stability st;
        int err, j, state;
        sc.n = ns[k]; sc.stability = 1;
        s = pr_sim_create(&sc, &err);
        if (!s || pr_prestress(s) != PR_OK) { printf("n %d: setup failed\n", ns[k]); return 3; }
        for (state = 0; state < 2; state++) {
            double us, step_us, t0;
            int steps = 0;
            if (state == 1)
                for (j = 0; j < 500; j++)
                    if (pr_step(s, sc.dt) != PR_OK) { printf("n %d: step failed\n", ns[k]); return 3; }
            us = time_analysis(s, &st);
            if (us < 0) { printf("n %d: analysis failed\n", ns[k]); return 3; }
            {   /* the cost of a step there, for scale (on a copy of the run: steps change the state) */
                pr_sim *c = pr_sim_create(&sc, &err);
                if (!c || pr_prestress(c) != PR_OK) return 3;
                for (j = 0; j < 500 * state; j++) pr_step(c, sc.dt);
                t0 = now();
                while (now() - t0 < 0.2 || steps < 3) { pr_step(c, sc.dt); steps++; }
                step_us = 1e6 * (now() - t0) / steps;
                pr_sim_destroy(c);
            }
            printf("%6d %5s %10.1f %10.5f %6d %5d %6d %10.1f %10.2f\n", sc.n, state ? "B" : "A", us, (double)st.sigma,
                   st.iterations, st.factorizations, st.counts, step_us, us / step_us);
            if (state == 1) { lx[k] = log((double)sc.n); ly[k] = log(us); }
        }
        pr_sim_destroy(s);
    }
    for (k = 0; k < nk; k++) { sx += lx[k]; sy += ly[k]; sxx += lx[k] * lx[k]; sxy += lx[k] * ly[k]; }
    slope = (nk * sxy - sx * sy) / (nk * sxx - sx * sx);
    printf("fitted exponent (state B): time per evaluation ~ n^%.3f (n = %d..%d)\n", slope, ns[0], ns[nk - 1]);
    return 0;
}
