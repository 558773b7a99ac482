/* Work-precision of the error-controlled steps (issue 17): pr_advance_step
 * with rtol = 1e-1 .. 1e-4 against fixed steps dt = tau/5 .. tau/100 at the
 * same n, on two scenes:
 *   fig2   the whirl (Lb 0.9, phi 60, 300 W/m^2, psi1 30, psi2 20), 6 s
 *   fig5b  the planar flapping by snap-through (Lb 0.95, phi 0, 500 W/m^2,
 *          psi1 0, psi2 90), 2 s (it stays planar to about 2.6 s)
 * Errors against a reference run at the same n with dt = tau/400:
 *   err_f    relative error of the frequency (fig2: whole turns after 2 s,
 *            pr_motion; fig5b: the midpoint's y crossing 0 upwards, crossing
 *            times interpolated linearly in the step, after 0.5 s)
 *   err_mid  largest distance of the midpoint from the reference's over the
 *            first 0.6 s, at the run's own step times (the reference
 *            interpolated linearly in its tau/400 steps), relative to the
 *            reference's largest radius
 *   err_Fx   relative error of the mean propulsive force Fx (fig2: pr_motion's
 *            whole periods; fig5b: the trapezoidal mean over 0.5 .. 2 s)
 * The wall time includes the pre-stress. Prints a table per scene and n, then
 * for each adaptive run the ratio of its wall time to that of fixed steps at
 * the same largest error (log-log interpolation between the fixed runs),
 * and the same ratio for the Newton iterations (all attempts, the pre-stress's
 * included: a cost that does not depend on the machine's load),
 * and draws bench/adaptive_<precision>.svg (error against wall time).
 *   build/bench_adaptive                  the study (a minute or two)
 *   build/bench_adaptive rho_inf R        the same with the stepper's rho_inf R
 *                                         for every run (no diagram)
 *   build/bench_adaptive one SCENE N KEY VALUE [T_END [RHO_INF]]   one run (KEY
 *                                         dt or rtol), its figures on one line: to
 *                                         time it as a process against another setting
 *   build/bench_adaptive converged        the Fig. 2 settings near 1% against
 *                                         the converged reference (n = 128, dt =
 *                                         tau/400; about a minute)
 *   build/bench_adaptive converged write FILE   the same, and the reference
 *                                         (f, mean Fx, the midpoint over the first
 *                                         0.6 s) written to FILE
 *   build/bench_adaptive floor N RTOL     the floor of one step (Fig. 2, 1 s): the
 *                                         Newton matrix at the state reached, its
 *                                         factorisation, a solve and the residual timed
 *                                         alone, their flops counted, against the step
 *                                         the run measured
 *   build/bench_adaptive_float converged read FILE   the settings against a
 *                                         reference read from FILE: the float build
 *                                         measured against the double reference
 *                                         (the float build's own n = 128 run is not
 *                                         converged to it: 5e-3 in the midpoint) */
#include "bench.h"

#define TAU 0.1
#define T_CYCLE 0.6

typedef struct scene_def {
    const char *name;
    double t_end, t_transient;
    const char *keys[5][2];
} scene_def;

static const scene_def scenes[2] = {
    {"fig2", 6.0, 2.0, {{"Lb", "0.9"}, {"phi", "60"}, {"intensity", "300"}, {"psi1", "30"}, {"psi2", "20"}}},
    {"fig5b", 2.0, 0.5, {{"Lb", "0.95"}, {"phi", "0"}, {"intensity", "500"}, {"psi1", "0"}, {"psi2", "90"}}},
};

typedef struct run_out {
    int ok;
    double f, Fx, wall, newton, mid_r;
    long steps, rejected;
    double *mid; /* t, y, z of the midpoint at each step over [0, T_CYCLE] */
    int nmid, cap;
} run_out;

/* one run: fixed steps of dt (rtol 0) or error-controlled (rtol > 0, dt the first step), the
 * stepper bdf2 with rho_inf (0: BDF2 itself, the default) */
static run_out run(const scene_def *d, int n, double dt, double rtol, double rho_inf, int keep_mid, double t_end)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_motion m;
    pr_motion_result r;
    pr_stats st;
    pr_vec3 F = pr_v3(0, 0, 0), F_prev;
    pr_real *xyz = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    run_out o;
    int err, k, up = 0;
    double t0, t_prev = 0, y_prev = 0, Fx_int = 0, t_up0 = -1, t_up1 = -1;
    memset(&o, 0, sizeof o);
    for (k = 0; k < 5; k++) pr_scene_set(&sc, d->keys[k][0], d->keys[k][1]);
    sc.n = n; sc.dt = (pr_real)dt; sc.rtol = (pr_real)rtol; sc.rho_inf = (pr_real)rho_inf;
    if (keep_mid) { o.cap = 4096; o.mid = (double *)malloc(sizeof(double) * 3 * (size_t)o.cap); }
    t0 = now();
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) { free(xyz); return o; }
    pr_motion_init(&m, s, -1, (pr_real)d->t_transient);
    pr_motion_update(&m, s, &F);
    pr_nodes(s, xyz);
    y_prev = (double)xyz[3 * (n / 2) + 1];
    while ((double)pr_time(s) < t_end - 1e-9) {
        double t, y;
        int rc = rtol > 0 ? pr_advance_step(s, (pr_real)t_end) : pr_step(s, sc.dt);
        if (rc != PR_OK) { pr_sim_destroy(s); free(xyz); return o; }
        F_prev = F;
        pr_propulsive_force(s, &F);
        pr_motion_update(&m, s, &F);
        pr_nodes(s, xyz);
        t = (double)pr_time(s); y = (double)xyz[3 * (n / 2) + 1];
        if (t > d->t_transient) {
            double a = t_prev > d->t_transient ? t_prev : d->t_transient;
            Fx_int += 0.5 * ((double)F.x + (double)F_prev.x) * (t - a);
            if (y_prev < 0 && y >= 0) { /* an upward crossing, linearly in the step */
                double tc = t_prev + (t - t_prev) * (-y_prev) / (y - y_prev);
                if (t_up0 < 0) t_up0 = tc; else { t_up1 = tc; up++; }
            }
        }
        if (keep_mid && t <= T_CYCLE + 1e-9 && o.nmid < o.cap) {
            o.mid[3 * o.nmid] = t; o.mid[3 * o.nmid + 1] = y; o.mid[3 * o.nmid + 2] = (double)xyz[3 * (n / 2) + 2];
            o.nmid++;
        }
        t_prev = t; y_prev = y;
    }
    o.wall = now() - t0;
    pr_motion_get(&m, &r);
    pr_get_stats(s, &st);
    o.steps = st.total_steps; o.rejected = st.rejected;
    o.newton = (double)st.total_newton / (double)st.total_steps;
    if (strcmp(d->name, "fig2") == 0) {
        o.ok = r.motion == PR_MOTION_WHIRLING;
        o.f = (double)r.frequency; o.Fx = (double)r.mean_quantity.x;
    } else {
        o.ok = up >= 1;
        o.f = up >= 1 ? up / (t_up1 - t_up0) : 0;
        o.Fx = Fx_int / (t_end - d->t_transient);
    }
    pr_sim_destroy(s);
    free(xyz);
    return o;
}

/* the reference's midpoint (y, z) at time t, linear in its steps */
static void ref_at(const run_out *ref, double t, double *y, double *z)
{
    int lo = 0, hi = ref->nmid - 1;
    double a;
    if (t <= ref->mid[0]) { *y = ref->mid[1]; *z = ref->mid[2]; return; }
    if (t >= ref->mid[3 * hi]) { *y = ref->mid[3 * hi + 1]; *z = ref->mid[3 * hi + 2]; return; }
    while (hi - lo > 1) { int md = (lo + hi) / 2; if (ref->mid[3 * md] <= t) lo = md; else hi = md; }
    a = (t - ref->mid[3 * lo]) / (ref->mid[3 * hi] - ref->mid[3 * lo]);
    *y = ref->mid[3 * lo + 1] + a * (ref->mid[3 * hi + 1] - ref->mid[3 * lo + 1]);
    *z = ref->mid[3 * lo + 2] + a * (ref->mid[3 * hi + 2] - ref->mid[3 * lo + 2]);
}

typedef struct row { double param, wall, newton, ef, em, eF, emax; long steps, rejected; int ok, adaptive; } row;

static row measure(const scene_def *d, int n, const run_out *ref, double dt, double rtol, double rho_inf)
{
    run_out o = run(d, n, dt, rtol, rho_inf, 1, d->t_end);
    row w;
    int k;
    memset(&w, 0, sizeof w);
    w.adaptive = rtol > 0; w.param = rtol > 0 ? rtol : dt;
    w.ok = o.ok; w.wall = o.wall; w.newton = o.newton; w.steps = o.steps; w.rejected = o.rejected;
    w.ef = o.ok ? fabs(o.f - ref->f) / ref->f : 1;
    w.eF = o.ok ? fabs(o.Fx - ref->Fx) / fabs(ref->Fx) : 1;
    for (k = 0; k < o.nmid; k++) {
        double y, z, e;
        ref_at(ref, o.mid[3 * k], &y, &z);
        e = hypot(o.mid[3 * k + 1] - y, o.mid[3 * k + 2] - z) / ref->mid_r;
        if (e > w.em) w.em = e;
    }
    if (!o.mid || o.nmid == 0) w.em = 1;
    w.emax = w.ef > w.em ? w.ef : w.em;
    if (w.eF > w.emax) w.emax = w.eF;
    free(o.mid);
    return w;
}

/* wall time of fixed steps at the largest error e: log-log interpolation
 * between the fixed runs bracketing e (sorted by dt, error falling); -1 if
 * e is outside their range */
static double fixed_cost_at(const row *fx, int nf, double e, int newton)
{
    int k;
    for (k = 0; k + 1 < nf; k++) {
        double e0 = fx[k].emax, e1 = fx[k + 1].emax;
        if (fx[k].ok && fx[k + 1].ok && ((e0 >= e && e >= e1) || (e0 <= e && e <= e1)) && e0 != e1) {
            double a = (log(e) - log(e0)) / (log(e1) - log(e0));
            double c0 = newton ? fx[k].newton * (double)fx[k].steps : fx[k].wall;
            double c1 = newton ? fx[k + 1].newton * (double)fx[k + 1].steps : fx[k + 1].wall;
            return exp(log(c0) + a * (log(c1) - log(c0)));
        }
    }
    return -1;
}

/* every row of the study, for the diagram */
typedef struct curve { char label[32]; row fx[5], ad[7]; } curve;
static curve curves[3];
static int ncurves;

static int study(const scene_def *d, int n, double rho)
{
    static const double divs[] = {5, 10, 20, 50, 100};
    static const double rtols[] = {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
    row fx[5], ad[7];
    run_out ref = run(d, n, TAU / 400, 0, rho, 1, d->t_end);
    int k;
    if (!ref.ok) { printf("%s n %d: reference run failed\n", d->name, n); return 3; }
    for (k = 0; k < ref.nmid; k++) {
        double r = hypot(ref.mid[3 * k + 1], ref.mid[3 * k + 2]);
        if (r > ref.mid_r) ref.mid_r = r;
    }
    printf("\n### %s, n = %d, %s, rho_inf = %g: reference dt = tau/400: f = %.6f Hz, mean Fx = %.6e N (%.1f s wall)\n\n",
           d->name, n, sizeof(pr_real) == sizeof(float) ? "float" : "double", rho, ref.f, ref.Fx, ref.wall);
    printf("| setting | wall (s) for %.0f s | steps | rejected | Newton/step | err f | err midpoint | err mean Fx | largest | fixed dt's wall at that error / adaptive's | the same for Newton iterations (all attempts) |\n", d->t_end);
    printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (k = 0; k < 5; k++) {
        fx[k] = measure(d, n, &ref, TAU / divs[k], 0, rho);
        printf("| dt = tau/%g | %.3f | %ld | - | %.2f | %.2e | %.2e | %.2e | %.2e |%s |\n", divs[k], fx[k].wall, fx[k].steps,
               fx[k].newton, fx[k].ef, fx[k].em, fx[k].eF, fx[k].emax, fx[k].ok ? "" : " failed");
    }
    for (k = 0; k < 7; k++) {
        double wf, nf;
        ad[k] = measure(d, n, &ref, 1e-3, rtols[k], rho);
        wf = fixed_cost_at(fx, 5, ad[k].emax, 0);
        nf = fixed_cost_at(fx, 5, ad[k].emax, 1);
        printf("| rtol = %.0e | %.3f | %ld | %ld | %.2f | %.2e | %.2e | %.2e | %.2e | ", rtols[k], ad[k].wall, ad[k].steps,
               ad[k].rejected, ad[k].newton, ad[k].ef, ad[k].em, ad[k].eF, ad[k].emax);
        if (!ad[k].ok) printf("failed |\n");
        else if (wf < 0) printf("outside the fixed runs' errors |\n");
        else printf("%.2f | %.2f |\n", wf / ad[k].wall, nf / (ad[k].newton * (double)ad[k].steps));
    }
    if (ncurves < 3) {
        curve *c = &curves[ncurves++];
        sprintf(c->label, "%s n=%d", d->name, n);
        memcpy(c->fx, fx, sizeof fx); memcpy(c->ad, ad, sizeof ad);
    }
    free(ref.mid);
    return 0;
}

/* bench/adaptive_<precision>.svg: log10(largest error) against log10(wall), per scene and n a
 * dashed line for fixed dt and a solid one for rtol */
static void polyline(FILE *f, const row *r, int m, const char *color, int dashed, double x0, double y0, double W,
                     double H)
{
    int k;
    fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s points=\"", color,
            dashed ? " stroke-dasharray=\"5,3\"" : "");
    for (k = 0; k < m; k++) {
        double e = r[k].emax < 1e-4 ? 1e-4 : r[k].emax, w = r[k].wall < 1e-3 ? 1e-3 : r[k].wall;
        if (!r[k].ok) continue;
        fprintf(f, "%.1f,%.1f ", x0 + (log10(w) + 3) / 3 * W, y0 + (0 - log10(e)) / 4 * H);
    }
    fprintf(f, "\"/>\n");
}
static void diagram(void)
{
    static const char *colors[3] = {"#1f77b4", "#d62728", "#2ca02c"};
    const char *prec = sizeof(pr_real) == sizeof(float) ? "float" : "double";
    double x0 = 80, y0 = 40, W = 560, H = 400;
    char path[64];
    FILE *f;
    int k;
    sprintf(path, "bench/adaptive_%s.svg", prec);
    f = fopen(path, "w");
    if (!f) return;
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"860\" height=\"520\" font-family=\"sans-serif\" font-size=\"12\">\n");
    fprintf(f, "<rect width=\"860\" height=\"520\" fill=\"white\"/>\n");
    fprintf(f, "<text x=\"%g\" y=\"22\" font-size=\"14\">largest error (f, midpoint, Fx; same-n reference) against wall time, %s</text>\n", x0, prec);
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n", x0, y0, W, H);
    for (k = -3; k <= 0; k++)
        fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">1e%d s</text>\n", x0 + (k + 3) / 3.0 * W, y0 + H + 16, k);
    for (k = -4; k <= 0; k++)
        fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#ddd\"/><text x=\"%g\" y=\"%g\" text-anchor=\"end\">1e%d</text>\n",
                x0, y0 - k / 4.0 * H, x0 + W, y0 - k / 4.0 * H, x0 - 6, y0 - k / 4.0 * H + 4, k);
    for (k = 0; k < ncurves; k++) {
        polyline(f, curves[k].fx, 5, colors[k], 1, x0, y0, W, H);
        polyline(f, curves[k].ad, 7, colors[k], 0, x0, y0, W, H);
        fprintf(f, "<text x=\"%g\" y=\"%g\" fill=\"%s\">%s</text>\n", x0 + W + 12, y0 + 14 + 18 * k, colors[k], curves[k].label);
    }
    fprintf(f, "<text x=\"%g\" y=\"%g\">dashed: fixed dt = tau/5 .. tau/100; solid: rtol = 1e-1 .. 1e-4</text>\n", x0, y0 + H + 40);
    fprintf(f, "</svg>\n");
    fclose(f);
}

/* the reference as text: "f Fx nmid", then nmid lines "t y z" */
static int ref_write(const run_out *r, const char *path)
{
    FILE *f = fopen(path, "w");
    int k;
    if (!f) return 0;
    fprintf(f, "%.17g %.17g %d\n", r->f, r->Fx, r->nmid);
    for (k = 0; k < r->nmid; k++) fprintf(f, "%.17g %.17g %.17g\n", r->mid[3 * k], r->mid[3 * k + 1], r->mid[3 * k + 2]);
    return fclose(f) == 0;
}

static int ref_read(run_out *r, const char *path)
{
    FILE *f = fopen(path, "r");
    int k, ok;
    memset(r, 0, sizeof *r);
    if (!f) return 0;
    ok = fscanf(f, "%lg %lg %d", &r->f, &r->Fx, &r->nmid) == 3 && r->nmid > 1 && r->nmid < 1000000;
    if (ok) ok = (r->mid = (double *)malloc(sizeof(double) * 3 * (size_t)r->nmid)) != NULL;
    for (k = 0; ok && k < r->nmid; k++)
        ok = fscanf(f, "%lg %lg %lg", &r->mid[3 * k], &r->mid[3 * k + 1], &r->mid[3 * k + 2]) == 3;
    fclose(f);
    if (!ok) { free(r->mid); r->mid = NULL; }
    r->ok = ok;
    return ok;
}

/* The Fig. 2 scene against the converged reference of bench_workprec (n =
 * 128, dt = tau/400): the settings near 1% in every error. mode 0: compute
 * the reference; 1: and write it to path; 2: read it from path */
static int converged(int mode, const char *path)
{
    /* rho: the stepper's rho_inf (0: BDF2, the default) */
    static const struct { int n; double dt, rtol, rho; } cand[] = {
        {16, TAU / 10, 0, 0}, {24, TAU / 10, 0, 0}, {24, TAU / 20, 0, 0}, {32, TAU / 20, 0, 0}, {24, TAU / 100, 0, 0},
        {32, TAU / 100, 0, 0}, {40, TAU / 100, 0, 0}, {48, TAU / 100, 0, 0}, {40, 1e-3, 3e-3, 0}, {40, 1e-3, 1e-2, 0},
        {48, 1e-3, 3e-3, 0}, {48, 1e-3, 1e-2, 0}, {16, 1e-3, 1e-2, 0}, {16, 1e-3, 3e-3, 0}, {16, 1e-3, 1e-3, 0},
        {20, 1e-3, 1e-2, 0}, {20, 1e-3, 3e-3, 0}, {20, 1e-3, 1e-3, 0}, {24, 1e-3, 1e-2, 0}, {24, 1e-3, 3e-3, 0},
        {24, 1e-3, 1e-3, 0}, {24, 1e-3, 3e-4, 0}, {32, 1e-3, 1e-3, 0}, {32, 1e-3, 3e-4, 0}, {40, 1e-3, 1e-3, 0},
        {40, 1e-3, 3e-4, 0}, {40, 1e-3, 1e-4, 0}, {44, 1e-3, 1e-3, 0}, {44, 1e-3, 5e-4, 0}, {48, 1e-3, 1e-3, 0},
        {48, 1e-3, 7e-4, 0}, {48, 1e-3, 5e-4, 0}, {48, 1e-3, 3e-4, 0},
        /* the trapezoid-weighted members (PHYSICS.md section 17) */
        {24, 1e-3, 1e-3, 0.7}, {32, 1e-3, 1e-3, 0.7}, {40, 1e-3, 3e-3, 0.7}, {44, 1e-3, 3e-3, 0.5},
        {44, 1e-3, 3e-3, 0.7}, {44, 1e-3, 5e-3, 0.7}, {48, 1e-3, 5e-3, 0.7}, {48, 1e-3, 1e-3, 0.7},
    };
    run_out ref;
    int k, m;
    if (mode == 2) {
        if (!ref_read(&ref, path)) { printf("cannot read the reference from %s\n", path); return 3; }
    } else {
        ref = run(&scenes[0], 128, TAU / 400, 0, 0, 1, scenes[0].t_end);
        if (!ref.ok) { printf("reference run failed\n"); return 3; }
        if (mode == 1 && !ref_write(&ref, path)) { printf("cannot write the reference to %s\n", path); return 3; }
    }
    for (k = 0; k < ref.nmid; k++) {
        double r = hypot(ref.mid[3 * k + 1], ref.mid[3 * k + 2]);
        if (r > ref.mid_r) ref.mid_r = r;
    }
    printf("\n### fig2 (%s) against the converged reference (n = 128, dt = tau/400%s): f = %.6f Hz, mean Fx = %.6e N\n\n",
           sizeof(pr_real) == sizeof(float) ? "float" : "double", mode == 2 ? ", read from a file" : "", ref.f, ref.Fx);
    printf("| setting | wall (s) for 6 s | steps | Newton/step | err f | err midpoint | err mean Fx | largest |\n|---|---|---|---|---|---|---|---|\n");
    for (m = 0; m < (int)(sizeof cand / sizeof cand[0]); m++) {
        row w = measure(&scenes[0], cand[m].n, &ref, cand[m].dt, cand[m].rtol, cand[m].rho);
        if (cand[m].rtol > 0) printf("| n = %d, rtol = %.0e", cand[m].n, cand[m].rtol);
        else printf("| n = %d, dt = tau/%g", cand[m].n, TAU / cand[m].dt);
        if (cand[m].rho > 0) printf(", rho_inf = %g |", cand[m].rho);
        else printf(" |");
        printf(" %.3f | %ld | %.2f | %.2e | %.2e | %.2e | %.2e |\n", w.wall, w.steps, w.newton, w.ef, w.em, w.eF, w.emax);
    }
    free(ref.mid);
    return 0;
}

/* The flops of one band factorisation of ab (a copy is factored): the
 * library's elimination (pr__band_factor_checked) replayed step by step with
 * its own pieces, counting a division per multiplier and a multiply and a
 * subtract per entry updated; the updates the elimination skips (U(j,c) = 0)
 * are not counted. Also the mean reach ju - j of U's rows, and the swaps. */
typedef struct fl_count { double flops, reach, swaps; } fl_count;

static fl_count factor_flops(const pr_sim *s, const pr_real *ab0, pr_real thresh, pr_real *work)
{
    int n = s->N, kl = s->kl, ku = s->ku, ldab = s->ldab, kv = kl + ku, j, ju = 0, c, last;
    int *utop = (int *)malloc(sizeof(int) * (size_t)n); /* as the Newton solver's: updates stop at the extents */
    fl_count o = {0, 0, 0};
    if (!utop) { printf("out of memory\n"); exit(1); }
    for (j = 0; j < n; j++) utop[j] = j;
    memcpy(work, ab0, sizeof(pr_real) * (size_t)ldab * (size_t)n);
    pr__band_clear_fill(n, kl, work, ldab);
    for (j = 0; j < n; j++) {
        int km = pr__band_imin(kl, n - 1 - j);
        pr_real *cj = pr__band_col(work, ldab, j);
        int p = pr__band_pivot(cj + kv, km, thresh);
        ju = pr__band_imax(ju, j + pr__band_imin(ku + p, n - 1 - j));
        if (p != 0) { pr__band_swap_rows(work, ldab, kv, j, p, ju); o.swaps++; }
        o.reach += ju - j;
        o.flops += km;
        /* row j (U's) is final here: the elimination changes only the rows below */
        last = pr__band_eliminate(work, ldab, kv, j, km, ju, utop);
        for (c = j + 1; c <= ju; c++)
            if (pr__band_col(work, ldab, c)[kv + j - c] != PHOTOROD_R(0)) o.flops += 2.0 * last;
    }
    o.reach /= n; o.swaps /= n;
    free(utop);
    return o;
}

/* flops of one solve on the factors in s (the Newton solver's, with their
 * extents): forward 2 a multiplier up to a column's last nonzero, backward a
 * division and 2 an entry of U's column from its first nonzero */
static double solve_flops(const pr_sim *s)
{
    int n = s->N, j;
    double f = 0;
    for (j = 0; j < n; j++) {
        if (j < n - 1) f += 2.0 * s->lu_ext[j];
        f += 1.0 + 2.0 * (j - s->lu_ext[n + j]);
    }
    return f;
}

/* [s] the mean time of what(s, arg) over repeats filling 50 ms */
typedef enum { T_JAC, T_RES, T_FAC_PARTIAL, T_FAC_THRESH, T_SOLVE } t_what;
static double time_it(pr_sim *s, const pr__ctx *cx, const pr_real *ab0, t_what what)
{
    double t0, t = 0;
    long reps = 0;
    size_t len = sizeof(pr_real) * (size_t)s->ldab * (size_t)s->N;
    pr_real *rhs = (pr_real *)malloc(sizeof(pr_real) * (size_t)s->N);
    int k;
    if (!rhs) { printf("out of memory\n"); exit(1); }
    for (k = 0; k < s->N; k++) rhs[k] = (pr_real)1e-3 * (pr_real)((k * 7919) % 1000 - 500);
    if (what == T_SOLVE) {
        memcpy(s->ab, ab0, len);
        pr__band_factor_checked(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0), PHOTOROD__PIVOT_THRESHOLD,
                                s->lu_ext);
    }
    while (t < 0.05) {
        if (what == T_FAC_PARTIAL || what == T_FAC_THRESH) memcpy(s->ab, ab0, len);
        if (what == T_SOLVE) memcpy(s->r, rhs, sizeof(pr_real) * (size_t)s->N);
        t0 = now();
        if (what == T_JAC) pr__assemble(s, cx, 1);
        else if (what == T_RES) pr__assemble(s, cx, 0);
        else if (what == T_SOLVE) pr__band_solve_one(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->lu_ext, s->r);
        else pr__band_factor_checked(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0),
                                     what == T_FAC_THRESH ? PHOTOROD__PIVOT_THRESHOLD : PHOTOROD_R(1), s->lu_ext);
        t += now() - t0;
        reps++;
    }
    free(rhs);
    return t / (double)reps;
}

static int floor_study(int n, double rtol)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_stats st0, st1;
    pr__ctx cx;
    pr_real *ab0, *work;
    size_t len;
    long f0;
    double w0, w1, steps, iters, facs, tJ, tR, tFp, tFt, tS, fs;
    fl_count cp, ct;
    int k;
    for (k = 0; k < 5; k++) pr_scene_set(&sc, scenes[0].keys[k][0], scenes[0].keys[k][1]);
    sc.n = n; sc.dt = (pr_real)1e-3; sc.rtol = (pr_real)rtol;
    s = bench_prestressed(sc);
    if (pr_advance(s, (pr_real)0.5) != PR_OK) { printf("run failed\n"); return 3; }
    pr_get_stats(s, &st0); f0 = s->factorisations; w0 = now();
    if (pr_advance(s, (pr_real)1.0) != PR_OK) { printf("run failed\n"); return 3; }
    w1 = now(); pr_get_stats(s, &st1);
    steps = (double)(st1.total_steps - st0.total_steps);
    iters = (double)(st1.total_newton - st0.total_newton) / steps;
    facs = (double)(s->factorisations - f0) / steps;
    /* the Newton matrix of a step from the state reached, at the mean step
     * length (the last step landed on t = 1 s: it is shorter) */
    cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    cx.c = pr__coef_dynamic(s, (pr_real)(0.5 / steps));
    cx.k0 = s->kappa0;
    pr__trial_from_state(s);
    pr__assemble(s, &cx, 1);
    len = sizeof(pr_real) * (size_t)s->ldab * (size_t)s->N;
    ab0 = (pr_real *)malloc(len); work = (pr_real *)malloc(len);
    if (!ab0 || !work) { printf("out of memory\n"); return 3; }
    memcpy(ab0, s->ab, len);
    cp = factor_flops(s, ab0, PHOTOROD_R(1), work);
    ct = factor_flops(s, ab0, PHOTOROD__PIVOT_THRESHOLD, work);
    tJ = time_it(s, &cx, ab0, T_JAC); tR = time_it(s, &cx, ab0, T_RES);
    tFp = time_it(s, &cx, ab0, T_FAC_PARTIAL); tFt = time_it(s, &cx, ab0, T_FAC_THRESH);
    tS = time_it(s, &cx, ab0, T_SOLVE);
    fs = solve_flops(s); /* on the threshold factors T_SOLVE made */
    printf("### the floor of a step: Fig. 2, n = %d (N = %d unknowns, kl = ku = %d), rtol = %g, %s\n\n", n, s->N, s->kl,
           rtol, sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("measured over 0.5 .. 1 s: %.0f steps, %.2f Newton iterations and %.2f factorisations a step, %.1f us a step\n\n",
           steps, iters, facs, 1e6 * (w1 - w0) / steps);
    printf("| piece | kflop | us | GFLOP/s |\n|---|---|---|---|\n");
    printf("| factorisation, partial pivoting (swaps at %.0f%% of columns, U rows reach %.1f) | %.1f | %.2f | %.2f |\n",
           100 * cp.swaps, cp.reach, cp.flops / 1e3, 1e6 * tFp, cp.flops / tFp / 1e9);
    printf("| factorisation, threshold 0.1 (swaps at %.0f%%, reach %.1f) | %.1f | %.2f | %.2f |\n", 100 * ct.swaps, ct.reach,
           ct.flops / 1e3, 1e6 * tFt, ct.flops / tFt / 1e9);
    printf("| solve (forward and back) | %.1f | %.2f | %.2f |\n", fs / 1e3, 1e6 * tS, fs / tS / 1e9);
    printf("| residual alone | | %.2f | |\n| residual and Jacobian | | %.2f | |\n\n", 1e6 * tR, 1e6 * tJ);
    printf("one factorisation a step (threshold), %.2f iterations: %.1f kflop of band algebra in %.1f us (with the Jacobian and the residuals); "
           "the step as run: %.2f factorisations, %.1f us\n",
           iters, (ct.flops + iters * fs) / 1e3, 1e6 * (tJ + tFt + iters * (tR + tS)), facs, 1e6 * (w1 - w0) / steps);
    free(ab0); free(work);
    pr_sim_destroy(s);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "converged") == 0) {
        if (argc >= 4 && strcmp(argv[2], "write") == 0) return converged(1, argv[3]);
        if (argc >= 4 && strcmp(argv[2], "read") == 0) return converged(2, argv[3]);
        return converged(0, NULL);
    }
    if (argc >= 4 && strcmp(argv[1], "floor") == 0) return floor_study(atoi(argv[2]), atof(argv[3]));
    if (argc >= 6 && strcmp(argv[1], "one") == 0) {
        const scene_def *d = strcmp(argv[2], "fig5b") == 0 ? &scenes[1] : &scenes[0];
        int n = atoi(argv[3]);
        double v = atof(argv[5]), t_end = argc >= 7 ? atof(argv[6]) : d->t_end;
        double rho = argc >= 8 ? atof(argv[7]) : 0;
        run_out o = strcmp(argv[4], "rtol") == 0 ? run(d, n, 1e-3, v, rho, 0, t_end) : run(d, n, v, 0, rho, 0, t_end);
        printf("%s n %d %s %s rho_inf %g: ok %d f %.6f Hz mean Fx %.6e N steps %ld rejected %ld newton/step %.2f wall %.4f s\n", d->name,
               n, argv[4], argv[5], rho, o.ok, o.f, o.Fx, o.steps, o.rejected, o.newton, o.wall);
        return o.ok ? 0 : 3;
    }
    {
        /* the study, with rho_inf R (no diagram) or BDF2's 0 (the diagram) */
        int given = argc >= 3 && strcmp(argv[1], "rho_inf") == 0;
        double rho = given ? atof(argv[2]) : 0;
        printf("# bench_adaptive: error-controlled steps against fixed steps at the same n\n");
        if (study(&scenes[0], 24, rho) || study(&scenes[0], 32, rho) || study(&scenes[1], 32, rho)) return 3;
        if (!given) diagram();
    }
    return 0;
}
