/* bench_orbit.c - periodic orbits by shooting and their Floquet multipliers
 * (issue 14, PHYSICS.md 16.6) against the long time-domain runs at the same
 * n and dt:
 *   - Fig. 2 and Fig. 5C whirls: the orbit's frequency against the motion
 *     tracker's, the trivial multiplier, the largest non-trivial |mu|;
 *   - Fig. 5B planar flapping: the orbit in the plane, its out-of-plane
 *     multiplier's rate ln|mu| / T against the growth of |z| in the planar
 *     run, the largest in-plane non-trivial |mu|;
 *   - the Newton tolerance: two solves from different starting points agree;
 *   - the cost of one orbit with 10 multipliers at n = 32 and 128.
 * Prints key=value lines; the figures in bench/RESULTS.md, "Issue 14". */
#include "bench.h"

#define NMU 10
#define PI 3.14159265358979323846

/* y of the midpoint, largest |z| of the nodes */
static void mid_y(pr_sim *s, pr_real *x, double *y, double *zmax)
{
    int n = pr_segments(s), i;
    pr_nodes(s, x);
    *y = (double)x[3 * (n / 2) + 1];
    *zmax = 0;
    for (i = 0; i <= n; i++) *zmax = fmax(*zmax, fabs((double)x[3 * i + 2]));
}

typedef struct run {
    double f_tracker, level, rate; /* [Hz], [m] the mean of y, [1/s] the growth of |z| (planar runs) */
    int periods;
} run;

/* run to t_run feeding the tracker (flapping: its upward y crossings; a fit of
 * log max|z| over [t_fit0, t_run] gives rate), then on to the next upward crossing of the mean */
static int long_run(pr_sim *s, double t_run, double t_fit0, int flapping, run *r)
{
    pr_motion m;
    pr_motion_result mr;
    pr_real *x = malloc(3 * (size_t)(pr_segments(s) + 1) * sizeof(pr_real));
    double y, yp, z, sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
    int k;
    pr_motion_init(&m, s, -1, 1);
    while ((double)pr_time(s) < t_run) {
        if (pr_step(s, pr_sim_scene(s)->dt) != PR_OK) return 1;
        pr_motion_update(&m, s, NULL);
        mid_y(s, x, &y, &z);
        if ((double)pr_time(s) >= t_fit0 && z > 0) {
            double t = (double)pr_time(s), l = log(z);
            sx += t; sy += l; sxx += t * t; sxy += t * l; cnt++;
        }
    }
    pr_motion_get(&m, &mr);
    r->f_tracker = (double)mr.frequency;
    r->periods = mr.periods;
    if (flapping) { /* the mean period of the upward crossings */
        int c = m.flaps.count < PHOTOROD_MOTION_EVENTS ? m.flaps.count : PHOTOROD_MOTION_EVENTS;
        int last = (m.flaps.count - 1) % PHOTOROD_MOTION_EVENTS, first = (m.flaps.count - c) % PHOTOROD_MOTION_EVENTS;
        r->f_tracker = (c - 1) / (double)(m.flaps.t[last] - m.flaps.t[first]);
        r->periods = c - 1;
    }
    r->rate = cnt > 2 ? (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx) : 0;
    r->level = (double)(m.y_mean_sum / m.y_mean_t);
    mid_y(s, x, &yp, &z);
    for (k = 0; k < 1000000; k++) {
        if (pr_step(s, pr_sim_scene(s)->dt) != PR_OK) return 1;
        mid_y(s, x, &y, &z);
        if (yp < r->level && y >= r->level) break;
        yp = y;
    }
    free(x);
    return 0;
}

/* the out-of-plane share of a mode: its z positions and velocities against all of them */
static double out_of_plane(const pr_real *mode, int n)
{
    double zz = 0, all = 0;
    int i, c, part;
    for (part = 0; part < 2; part++)
        for (i = 0; i <= n; i++)
            for (c = 0; c < 3; c++) {
                double a = (double)mode[part * 3 * (n + 1) + 3 * i + c];
                all += a * a;
                if (c == 2) zz += a * a;
            }
    return all > 0 ? zz / all : 0;
}

static void one_case(const char *name, pr_scene sc, int n, double t_run, int flapping)
{
    pr_sim *s;
    run r;
    pr_orbit_opts op;
    pr_orbit o, o2;
    pr_real re[NMU], im[NMU], *modes;
    void *work;
    size_t wb;
    int err, S, i, rc;
    double t0, t_orbit, f_again = 0, worst_in = 0, rate_out = 0;
    sc.n = n;
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) { printf("%s: setup failed\n", name); return; }
    if (long_run(s, t_run, flapping ? 0.5 : t_run, flapping, &r)) { printf("%s: long run failed\n", name); return; }
    if (flapping) { /* the orbit from early in the planar run, |z| still ~1e-12 of |y| (the rate from the long one) */
        run r1;
        pr_sim_destroy(s);
        s = pr_sim_create(&sc, &err);
        if (!s || pr_prestress(s) != PR_OK || long_run(s, 1.0, 1.0, 1, &r1)) { printf("%s: early run failed\n", name); return; }
    }
    memset(&op, 0, sizeof op);
    op.period = (pr_real)(1 / r.f_tracker);
    op.multipliers = NMU;
    wb = pr_orbit_work_size(s, &op);
    S = pr_orbit_state_size(s);
    work = malloc(wb);
    modes = malloc(2 * NMU * (size_t)S * sizeof(pr_real));
    t0 = now();
    rc = pr_periodic_orbit(s, &op, work, wb, &o, re, im, modes);
    t_orbit = now() - t0;
    printf("%s n=%d dt=%g rc=%d tracker_hz=%.10f tracker_periods=%d orbit_hz=%.10f rel=%.2e newton=%d gmres=%d "
           "flows=%d steps=%ld residual=%.2e last_dT_over_T=%.1e trivial=%.6f%+.1ei align=%.5f largest=%.5f "
           "ritz_residual=%.1e orbit_s=%.2f state=%d\n",
           name, n, (double)sc.dt, rc, r.f_tracker, r.periods, (double)o.frequency, (double)o.frequency / r.f_tracker - 1,
           o.iterations, o.gmres, o.flows, o.steps, (double)o.residual, (double)o.correction, (double)o.trivial_re,
           (double)o.trivial_im, (double)o.trivial_align, (double)o.largest, (double)o.ritz_residual, t_orbit, S);
    for (i = 0; i < o.count; i++) {
        double a = hypot((double)re[i], (double)im[i]), oop = out_of_plane(modes + 2 * (size_t)i * (size_t)S, n);
        printf("  mu_%d=%.6f%+.6fi |mu|=%.6f out_of_plane=%.3f\n", i, (double)re[i], (double)im[i], a, oop);
        if (flapping && oop > 0.5 && rate_out == 0) rate_out = log(a) / (double)o.period;
        if (flapping && oop <= 0.5 && a > worst_in) worst_in = a;
    }
    if (flapping)
        printf("%s planar: time_domain_z_rate=%.4f floquet_rate=%.4f rel=%.2e largest_in_plane=%.5f\n", name, r.rate,
               rate_out, rate_out / r.rate - 1, worst_in);
    else { /* the Newton tolerance: a second solve on the same section from a perturbed start
              (kappa0 by 1e-4 relative, velocities by 1e-4 relative) */
        pr_vec3 *k0 = malloc((size_t)(n + 1) * sizeof(pr_vec3));
        pr_real *xs = malloc(3 * (size_t)(n + 1) * sizeof(pr_real)), *vs = malloc(3 * (size_t)(n + 1) * sizeof(pr_real));
        pr_quat *fr = malloc((size_t)n * sizeof(pr_quat));
        pr_real *ws = malloc(3 * (size_t)n * sizeof(pr_real));
        pr_curvatures(s, 0, k0);
        for (i = 0; i <= n; i++) { k0[i].x *= (pr_real)(1 + 1e-4 * (i % 3 - 1)); k0[i].y *= (pr_real)(1 - 1e-4 * (i % 5 - 2)); }
        pr_set_kappa0(s, k0);
        pr_nodes(s, xs); pr_velocities(s, vs); pr_frames(s, fr); pr_angular_velocities(s, ws);
        for (i = 0; i < 3 * (n + 1); i++) vs[i] *= (pr_real)(1 + 1e-4 * (i % 7 - 3));
        pr_set_state(s, xs, fr, vs, ws);
        op.multipliers = 0;
        if (pr_periodic_orbit(s, &op, work, wb, &o2, 0, 0, 0) == PR_OK) f_again = (double)o2.frequency;
        printf("%s again (same section, perturbed start): orbit_hz=%.12f first=%.12f rel=%.1e newton=%d\n", name, f_again,
               (double)o.frequency, f_again / (double)o.frequency - 1, o2.iterations);
        free(k0); free(xs); free(vs); free(fr); free(ws);
    }
    if (0) { /* (unused) */
        pr_real *x = malloc(3 * (size_t)(n + 1) * sizeof(pr_real));
        double y, yp, z;
        int k, c = 0;
        op.multipliers = 0;
        pr_advance(s, pr_time(s) + (pr_real)(0.3 / r.f_tracker)); /* off the orbit's section point */
        mid_y(s, x, &yp, &z);
        for (k = 0; k < 1000000 && c < 3; k++) {
            if (pr_step(s, sc.dt) != PR_OK) break;
            mid_y(s, x, &y, &z);
            if (yp < r.level && y >= r.level) c++;
            yp = y;
        }
        if (pr_periodic_orbit(s, &op, work, wb, &o2, 0, 0, 0) == PR_OK) f_again = (double)o2.frequency;
        printf("%s again: orbit_hz=%.12f first=%.12f rel=%.1e\n", name, f_again, (double)o.frequency,
               f_again / (double)o.frequency - 1);
        free(x);
    }
    free(work);
    free(modes);
    pr_sim_destroy(s);
}

int main(int argc, char **argv)
{
    pr_scene fig2 = pr_scene_default(), flap = pr_scene_default(), fig5c;
    int big = argc > 1 ? atoi(argv[1]) : 128;
    flap.Lb = PHOTOROD_R(0.95); flap.phi = 0; flap.intensity = 500; flap.psi1 = 0;
    flap.psi2 = (pr_real)(PI / 2);
    fig5c = flap;
    fig5c.psi1 = (pr_real)(15 * PI / 180);
    one_case("fig2", fig2, 32, 12, 0);
    one_case("fig5c", fig5c, 32, 12, 0);
    one_case("fig5b", flap, 32, 2.49, 1);
    if (big > 0) one_case("fig2", fig2, big, 6, 0);
    return 0;
}
