/* Model only what the scene requires: the cost and the result of each
 * switch on the Fig. 2 scene (n = 32, dt = 1 ms, 6 s, BDF2): frequency of the
 * whirl (whole periods after 2 s), wall time, and memory (pr_sim_size). */
#include "bench.h"


static void run(const char *what, pr_scene sc, int eig_every)
{
    pr_sim *s;
    pr_motion m;
    pr_motion_result r;
    long k, steps = (long)(sc.t_end / sc.dt + 0.5);
    int err;
    double t0 = now();
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) { printf("| %s | setup failed |\n", what); return; }
    pr_motion_init(&m, s, -1, PHOTOROD_R(2));
    pr_motion_update(&m, s, 0);
    for (k = 0; k < steps; k++) {
        if (pr_step(s, sc.dt) != PR_OK) { printf("| %s | step failed |\n", what); pr_sim_destroy(s); return; }
        pr_motion_update(&m, s, 0);
        if (eig_every > 0 && k % eig_every == 0) {
            pr_stability st;
            pr_stability_analysis(s, 0, &st, 0);
        }
    }
    pr_motion_get(&m, &r);
    printf("| %s | %s | %.5f | %.3f | %zu |\n", what, pr_motion_name(r.motion), (double)r.frequency, now() - t0,
           pr_sim_size(&sc));
    pr_sim_destroy(s);
}

int main(void)
{
    pr_scene base = pr_scene_default(), sc;
    base.t_end = 6;
    printf("# bench_switches: Fig. 2 scene, n = 32, dt = 1 ms, 6 s simulated, %s\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("| model | motion | f (Hz) | wall (s) | sim bytes |\n|---|---|---|---|---|\n");
    run("complete: full inertia, drag, reduced light", base, 0);
    sc = base; sc.inertia = PR_INERTIA_TRANSLATIONAL; run("rotational inertia off", sc, 0);
    sc = base; sc.inertia = PR_INERTIA_NONE; run("inertia off (overdamped)", sc, 0);
    sc = base; sc.light_model = PR_LIGHT_FULL; run("full cis model (384 points per joint)", sc, 0);
    sc = base; sc.stability = 1; run("stability every 10 steps", sc, 10);
    sc = base; sc.stability = 1; run("stability memory, never called", sc, 0);
    sc = base; sc.mu = 0; run("drag off (vacuum: another physics)", sc, 0);
    sc = base; sc.light_model = PR_LIGHT_OFF; run("light off (stays at rest)", sc, 0);
    return 0;
}
