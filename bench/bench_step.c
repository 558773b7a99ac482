/* Cost of one implicit step against n: the pre-stressed default fiber
 * (Lb 0.9, phi 60 deg) in water, dt = 1 ms, driven by a spontaneous
 * curvature of the size light makes, turning in the body frame at 2 Hz
 * (kappa0 = 250 (cos 4 pi t, sin 4 pi t, 0) 1/m) so that the fiber keeps
 * moving as it does under light. Prints a
 * table (n, microseconds per step, Newton iterations per step) and the
 * least-squares exponent of time against n. Build in float with
 * -DPHOTOROD_REAL=float (the Makefile builds both). */
#include "bench.h"


/* set the turning kappa0, then one step of 1 ms */
static int drive_step(pr_sim *s, pr_vec3 *k0)
{
    int j, n = pr_segments(s);
    double a = 4 * 3.14159265358979 * (double)pr_time(s);
    for (j = 0; j <= n; j++) k0[j] = pr_v3((pr_real)(250 * cos(a)), (pr_real)(250 * sin(a)), 0);
    pr_set_kappa0(s, k0);
    return pr_step(s, PHOTOROD_R(1e-3));
}

int main(void)
{
    static const int ns[] = {16, 32, 64, 128, 256, 512, 1024, 2048};
    int k, nk = (int)(sizeof ns / sizeof ns[0]);
    double lx[16], ly[16], sx = 0, sy = 0, sxx = 0, sxy = 0, slope;
    printf("# bench_step: one pr_step of the pre-stressed default fiber in water, dt = 1 ms\n");
    printf("# precision %s\n", sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("%6s %12s %12s %10s %12s\n", "n", "us/step", "ns/(step n)", "newton/st", "sim bytes");
    for (k = 0; k < nk; k++) {
        pr_scene sc = pr_scene_default();
        pr_sim *s;
        pr_vec3 *k0;
        pr_stats st;
        int err, j, steps = 0, warm = 20;
        double t0, t1 = 0;
        long it0;
        sc.n = ns[k];
        s = pr_sim_create(&sc, &err);
        if (!s || pr_prestress(s) != PR_OK) { printf("n %d: setup failed\n", ns[k]); return 3; }
        k0 = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(sc.n + 1));
        for (j = 0; j < warm; j++) drive_step(s, k0); /* past the first, largest steps */
        pr_get_stats(s, &st);
        it0 = st.total_newton;
        t0 = now();
        while ((t1 = now()) - t0 < 0.3 || steps < 20) {
            if (drive_step(s, k0) != PR_OK) { printf("n %d: step failed\n", ns[k]); return 3; }
            steps++;
        }
        pr_get_stats(s, &st);
        lx[k] = log((double)sc.n);
        ly[k] = log((t1 - t0) / steps);
        printf("%6d %12.1f %12.1f %10.2f %12zu\n", sc.n, 1e6 * (t1 - t0) / steps, 1e9 * (t1 - t0) / steps / sc.n,
               (double)(st.total_newton - it0) / steps, pr_sim_size(&sc));
        free(k0);
        pr_sim_destroy(s);
    }
    for (k = 0; k < nk; k++) { sx += lx[k]; sy += ly[k]; sxx += lx[k] * lx[k]; sxy += lx[k] * ly[k]; }
    slope = (nk * sxy - sx * sy) / (nk * sxx - sx * sx);
    printf("fitted exponent: time per step ~ n^%.3f (n = %d..%d)\n", slope, ns[0], ns[nk - 1]);
    return 0;
}
