/* SPDX-License-Identifier: MIT OR Unlicense */
/* orbit.c - a whirl (or a flap) computed as a periodic orbit, with its Floquet
 * multipliers (PHYSICS.md 16.6).
 *
 * The scene is run for --t_run seconds (the motion tracker measures it after
 * t_run / 3), then on to the next upward crossing of the midpoint's y through
 * its mean. From there pr_periodic_orbit finds the periodic orbit of the
 * stepped system by shooting: Newton-Krylov for the state and the period on
 * that section, GMRES on finite-difference actions of the monodromy (each one
 * integration over one period); then the dominant Floquet multipliers by
 * Arnoldi. The trivial multiplier (along the flow, 1 in theory) is reported
 * apart; the orbit is orbitally stable when every other |mu| < 1. The
 * orbit's frequency differs from the tracker's by the map's first step (it
 * starts without BDF2's history): O((omega dt)^2), 3e-6 at the defaults.
 *
 *   build/orbit                                   the Fig. 2 whirl (1.759 Hz, stable)
 *   build/orbit --Lb 0.95 --phi 0 --intensity 500 --psi1 15 --psi2 90
 *                                                 the Fig. 5C whirl
 *   build/orbit --Lb 0.95 --phi 0 --intensity 500 --psi1 0 --psi2 90 --t_run 1
 *                                                 Fig. 5B: the planar flap, unstable out of the
 *                                                 plane (mu ~ 221 per period)
 *   build/orbit --out out/orb                     also write CSV and SVG files into out/orb/
 *   build/orbit --help                            every parameter
 *
 * Output: key=value lines on stdout (the tracker's and the orbit's frequency,
 * Newton and GMRES counts, the trivial multiplier, the multipliers mu_K_re,
 * mu_K_im, mu_K_abs by decreasing modulus); with --out DIR also
 *   orbit.csv        t, the midpoint's x y z, the largest node radius, over one period of the orbit
 *   multipliers.csv  k, re, im, abs, kind (trivial or floquet)
 *   multipliers.svg  the multipliers in the complex plane with the unit circle */
#include "common.h"

#define MAX_MU 60

int main(int argc, char **argv)
{
    pr_scene sc = pr_scene_default();
    double t_run = 6, t0 = ex_clock(), level, yp, y;
    int multipliers = 10, krylov = 30, rc, err, n, i, k, unstable = 0;
    const char *out = NULL;
    pr_sim *s;
    pr_motion m;
    pr_motion_result mr;
    pr_orbit_opts op;
    pr_orbit o;
    pr_real re[MAX_MU], im[MAX_MU], *x;
    void *work;
    size_t wb;
    ex_opt opts[] = {
        {"t_run", EX_OPT_REAL, &t_run, "S  the run before the orbit, tracked after S/3 (6)", 1e-3, 1e6},
        {"multipliers", EX_OPT_INT, &multipliers, "K  non-trivial multipliers (10)", 0, MAX_MU},
        {"krylov", EX_OPT_INT, &krylov, "K  GMRES and Arnoldi vectors (30)", 2, 200},
        {"out", EX_OPT_STR, &out, "DIR  write orbit.csv, multipliers.csv and multipliers.svg into DIR", 0, 0},
        {NULL, 0, NULL, NULL, 0, 0}};
    ex_parse(argc, argv, &sc, opts, "A whirl or flap as a periodic orbit by shooting, and its Floquet multipliers.");
    if (multipliers >= krylov) ex_die(2, "--multipliers must be below --krylov");
    ex_refuse_rtol(&sc);
    ex_steps(t_run, (double)sc.dt);
    if (out) ex_mkdir(out);
    s = pr_sim_create(&sc, &err);
    if (!s) ex_die(1, "pr_sim_create: %s", pr_error_string(err));
    ex_check(s, pr_prestress(s), "pr_prestress");
    n = pr_segments(s);
    x = ex_alloc(3 * (size_t)(n + 1), sizeof(pr_real));
    pr_motion_init(&m, s, -1, (pr_real)(t_run / 3));
    while (pr_time(s) < (pr_real)t_run) {
        ex_check(s, pr_step(s, sc.dt), "pr_step");
        pr_motion_update(&m, s, NULL);
    }
    pr_motion_get(&m, &mr);
    ex_put_str("tracker_motion", pr_motion_name(mr.motion));
    ex_put_real("tracker_hz", (double)mr.frequency);
    if (!(mr.frequency > 0) || m.y_mean_t <= 0) ex_die(1, "no periodic motion to start from (try a longer --t_run)");
    /* on to the next upward crossing of the mean: the section */
    level = (double)(m.y_mean_sum / m.y_mean_t);
    pr_nodes(s, x);
    yp = (double)x[3 * (n / 2) + 1];
    for (k = 0;; k++) {
        if ((double)k * (double)sc.dt > 10 / (double)mr.frequency) ex_die(1, "the midpoint's y does not cross its mean");
        ex_check(s, pr_step(s, sc.dt), "pr_step");
        pr_nodes(s, x);
        y = (double)x[3 * (n / 2) + 1];
        if (yp < level && y >= level) break;
        yp = y;
    }
    memset(&op, 0, sizeof op);
    op.period = 1 / mr.frequency;
    op.multipliers = multipliers;
    op.krylov = krylov;
    wb = pr_orbit_work_size(s, &op);
    work = ex_alloc(wb, 1);
    rc = pr_periodic_orbit(s, &op, work, wb, &o, re, im, 0);
    ex_check(s, rc, "pr_periodic_orbit");
    ex_put_real("orbit_hz", (double)o.frequency);
    ex_put_real("period_s", (double)o.period);
    ex_put_real("orbit_vs_tracker", (double)(o.frequency / mr.frequency) - 1);
    ex_put_int("newton", o.iterations);
    ex_put_int("gmres", o.gmres);
    ex_put_int("flows", o.flows);
    ex_put_int("steps", o.steps);
    ex_put_int("state_size", o.state_size);
    ex_put_real("residual", (double)o.residual);
    ex_put_real("last_correction", (double)o.correction);
    if (multipliers > 0) {
        ex_put_real("trivial_re", (double)o.trivial_re);
        ex_put_real("trivial_im", (double)o.trivial_im);
        ex_put_real("trivial_along_flow", (double)o.trivial_align);
        ex_put_real("largest_mu_abs", (double)o.largest);
        for (i = 0; i < o.count; i++) {
            char key[32];
            double a = hypot((double)re[i], (double)im[i]);
            snprintf(key, sizeof key, "mu_%d_re", i + 1); ex_put_real(key, (double)re[i]);
            snprintf(key, sizeof key, "mu_%d_im", i + 1); ex_put_real(key, (double)im[i]);
            snprintf(key, sizeof key, "mu_%d_abs", i + 1); ex_put_real(key, a);
            if (a > 1) unstable++;
        }
        ex_put_int("unstable_multipliers", unstable);
        ex_put_str("orbit", unstable ? "unstable" : "orbitally_stable");
    }
    if (out) {
        FILE *csv = ex_open(out, "orbit.csv", "t_s,x_mid_m,y_mid_m,z_mid_m,radius_max_m");
        FILE *svg;
        ex_plot p;
        pr_real cx[201], cy[201];
        double tstart = (double)pr_time(s);
        for (k = 0;; k++) { /* one period from the section point, steps of dt, the last shortened */
            double r = 0;
            pr_nodes(s, x);
            for (i = 0; i <= n; i++) r = fmax(r, hypot((double)x[3 * i + 1], (double)x[3 * i + 2]));
            fprintf(csv, "%.9g,%.9g,%.9g,%.9g,%.9g\n", (double)pr_time(s) - tstart, (double)x[3 * (n / 2)],
                    (double)x[3 * (n / 2) + 1], (double)x[3 * (n / 2) + 2], r);
            if ((double)pr_time(s) - tstart >= (double)o.period * (1 - 1e-9)) break;
            ex_check(s, pr_advance(s, (pr_real)fmin(tstart + (double)(k + 1) * (double)sc.dt, tstart + (double)o.period)),
                     "pr_advance");
        }
        ex_close(csv);
        csv = ex_open(out, "multipliers.csv", "k,re,im,abs,kind");
        if (multipliers > 0)
            fprintf(csv, "0,%.9g,%.9g,%.9g,trivial\n", (double)o.trivial_re, (double)o.trivial_im,
                    hypot((double)o.trivial_re, (double)o.trivial_im));
        for (i = 0; i < o.count; i++)
            fprintf(csv, "%d,%.9g,%.9g,%.9g,floquet\n", i + 1, (double)re[i], (double)im[i], hypot((double)re[i], (double)im[i]));
        ex_close(csv);
        svg = ex_svg_open(out, "multipliers.svg", 560, 560);
        ex_plot_init(&p, "Floquet multipliers", "Re mu", "Im mu");
        p.equal = 1;
        for (i = 0; i <= 200; i++) { cx[i] = (pr_real)cos(2 * EX_PI * i / 200); cy[i] = (pr_real)sin(2 * EX_PI * i / 200); }
        ex_plot_range(&p, 201, cx, cy, 1);
        if (o.count > 0) ex_plot_range(&p, o.count, re, im, 1);
        ex_plot_begin(&p, svg, 0, 0, 560, 540);
        ex_plot_line(&p, 201, cx, cy, 1, "unit circle");
        if (o.count > 0) ex_plot_dots(&p, o.count, re, im, 1, "multipliers");
        if (multipliers > 0) ex_plot_dots(&p, 1, &o.trivial_re, &o.trivial_im, 1, "trivial (along the flow)");
        ex_plot_end(&p);
        ex_svg_close(svg);
        ex_put_str("out", out);
    }
    free(work);
    free(x);
    pr_sim_destroy(s);
    ex_put_real("wall_s", ex_clock() - t0);
    ex_done();
    return 0;
}
