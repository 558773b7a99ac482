/* Frequency of the seed's Fig. 2 scene (Lb 0.9, phi 60, Lambda 300, psi1 30,
 * psi2 20, water) against n and dt: a table of f, its spread, the wall time
 * and the steps. 6 simulated seconds each, frequency over the whole periods
 * after t = 2 s. The last column is the deviation from the finest run. */
#include "bench.h"


/* one run: frequency, spread, wall seconds, Newton iterations per step */
static int run(int n, double dt, double *f, double *spread, double *wall, double *newton)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_motion m;
    pr_motion_result r;
    pr_stats st;
    long k, steps;
    int err;
    double t0;
    sc.n = n; sc.dt = (pr_real)dt; sc.t_end = 6;
    steps = (long)(6.0 / dt + 0.5);
    t0 = now();
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) return 0;
    pr_motion_init(&m, s, -1, PHOTOROD_R(2));
    pr_motion_update(&m, s, 0);
    for (k = 0; k < steps; k++) {
        if (pr_step(s, sc.dt) != PR_OK) { pr_sim_destroy(s); return 0; }
        pr_motion_update(&m, s, 0);
    }
    *wall = now() - t0;
    pr_motion_get(&m, &r);
    pr_get_stats(s, &st);
    *f = (double)r.frequency;
    *spread = (double)r.frequency_spread;
    *newton = (double)st.total_newton / (double)st.total_steps;
    pr_sim_destroy(s);
    return r.motion == PR_MOTION_WHIRLING;
}

int main(void)
{
    static const int ns[] = {16, 32, 64, 128};
    static const double div[] = {10, 20, 50, 100, 200, 400};
    double f[4][6], w[4][6], sp[4][6], nw[4][6], tau = 0.1, ref;
    int i, j, ok[4][6];
    printf("# bench_converge: Fig. 2 scene frequency vs n and dt (tau = 0.1 s), %s, BDF2\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double");
    for (i = 0; i < 4; i++)
        for (j = 0; j < 6; j++) ok[i][j] = run(ns[i], tau / div[j], &f[i][j], &sp[i][j], &w[i][j], &nw[i][j]);
    ref = f[3][5];
    printf("| n | dt | f (Hz) | spread (Hz) | f - f(128, tau/400) | wall (s) for 6 s | Newton/step |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (i = 0; i < 4; i++)
        for (j = 0; j < 6; j++) {
            if (!ok[i][j]) { printf("| %d | tau/%g | failed or not whirling | | | | |\n", ns[i], div[j]); continue; }
            printf("| %d | tau/%g | %.5f | %.1e | %+.2e | %.2f | %.2f |\n", ns[i], div[j], f[i][j], sp[i][j],
                   f[i][j] - ref, w[i][j], nw[i][j]);
        }
    return 0;
}
