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
 *   build/bench_adaptive one SCENE N KEY VALUE [T_END]   one run (KEY dt or
 *                                         rtol), its figures on one line: to time
 *                                         it as a process against another setting
 *   build/bench_adaptive converged        the Fig. 2 settings near 1% against
 *                                         the converged reference (n = 128, dt =
 *                                         tau/400; about a minute) */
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

/* one run: fixed steps of dt (rtol 0) or error-controlled (rtol > 0, dt the first step) */
static run_out run(const scene_def *d, int n, double dt, double rtol, int keep_mid, double t_end)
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
    sc.n = n; sc.dt = (pr_real)dt; sc.rtol = (pr_real)rtol;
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

static row measure(const scene_def *d, int n, const run_out *ref, double dt, double rtol)
{
    run_out o = run(d, n, dt, rtol, 1, d->t_end);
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

static int study(const scene_def *d, int n)
{
    static const double divs[] = {5, 10, 20, 50, 100};
    static const double rtols[] = {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
    row fx[5], ad[7];
    run_out ref = run(d, n, TAU / 400, 0, 1, d->t_end);
    int k;
    if (!ref.ok) { printf("%s n %d: reference run failed\n", d->name, n); return 3; }
    for (k = 0; k < ref.nmid; k++) {
        double r = hypot(ref.mid[3 * k + 1], ref.mid[3 * k + 2]);
        if (r > ref.mid_r) ref.mid_r = r;
    }
    printf("\n### %s, n = %d, %s: reference dt = tau/400: f = %.6f Hz, mean Fx = %.6e N (%.1f s wall)\n\n", d->name, n,
           sizeof(pr_real) == sizeof(float) ? "float" : "double", ref.f, ref.Fx, ref.wall);
    printf("| setting | wall (s) for %.0f s | steps | rejected | Newton/step | err f | err midpoint | err mean Fx | largest | fixed dt's wall at that error / adaptive's | the same for Newton iterations (all attempts) |\n", d->t_end);
    printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (k = 0; k < 5; k++) {
        fx[k] = measure(d, n, &ref, TAU / divs[k], 0);
        printf("| dt = tau/%g | %.3f | %ld | - | %.2f | %.2e | %.2e | %.2e | %.2e |%s |\n", divs[k], fx[k].wall, fx[k].steps,
               fx[k].newton, fx[k].ef, fx[k].em, fx[k].eF, fx[k].emax, fx[k].ok ? "" : " failed");
    }
    for (k = 0; k < 7; k++) {
        double wf, nf;
        ad[k] = measure(d, n, &ref, 1e-3, rtols[k]);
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

/* The Fig. 2 scene against the converged reference of bench_workprec (n =
 * 128, dt = tau/400): the settings near 1% in every error */
static int converged(void)
{
    static const struct { int n; double dt, rtol; } cand[] = {
        {16, TAU / 10, 0}, {24, TAU / 10, 0}, {24, TAU / 20, 0}, {32, TAU / 20, 0}, {24, TAU / 100, 0}, {32, TAU / 100, 0},
        {40, TAU / 100, 0}, {48, TAU / 100, 0}, {40, 1e-3, 3e-3}, {40, 1e-3, 1e-2}, {48, 1e-3, 3e-3}, {48, 1e-3, 1e-2},
        {16, 1e-3, 1e-2}, {16, 1e-3, 3e-3}, {16, 1e-3, 1e-3}, {20, 1e-3, 1e-2}, {20, 1e-3, 3e-3}, {20, 1e-3, 1e-3},
        {24, 1e-3, 1e-2}, {24, 1e-3, 3e-3}, {24, 1e-3, 1e-3}, {24, 1e-3, 3e-4}, {32, 1e-3, 1e-3}, {32, 1e-3, 3e-4},
        {40, 1e-3, 1e-3}, {40, 1e-3, 3e-4}, {40, 1e-3, 1e-4}, {48, 1e-3, 1e-3}, {48, 1e-3, 3e-4},
    };
    run_out ref = run(&scenes[0], 128, TAU / 400, 0, 1, scenes[0].t_end);
    int k, m;
    if (!ref.ok) { printf("reference run failed\n"); return 3; }
    for (k = 0; k < ref.nmid; k++) {
        double r = hypot(ref.mid[3 * k + 1], ref.mid[3 * k + 2]);
        if (r > ref.mid_r) ref.mid_r = r;
    }
    printf("\n### fig2 against the converged reference (n = 128, dt = tau/400): f = %.6f Hz, mean Fx = %.6e N (%.1f s wall)\n\n",
           ref.f, ref.Fx, ref.wall);
    printf("| setting | wall (s) for 6 s | steps | Newton/step | err f | err midpoint | err mean Fx | largest |\n|---|---|---|---|---|---|---|---|\n");
    for (m = 0; m < (int)(sizeof cand / sizeof cand[0]); m++) {
        row w = measure(&scenes[0], cand[m].n, &ref, cand[m].dt, cand[m].rtol);
        if (cand[m].rtol > 0) printf("| n = %d, rtol = %.0e |", cand[m].n, cand[m].rtol);
        else printf("| n = %d, dt = tau/%g |", cand[m].n, TAU / cand[m].dt);
        printf(" %.3f | %ld | %.2f | %.2e | %.2e | %.2e | %.2e |\n", w.wall, w.steps, w.newton, w.ef, w.em, w.eF, w.emax);
    }
    free(ref.mid);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "converged") == 0) return converged();
    if (argc >= 6 && strcmp(argv[1], "one") == 0) {
        const scene_def *d = strcmp(argv[2], "fig5b") == 0 ? &scenes[1] : &scenes[0];
        int n = atoi(argv[3]);
        double v = atof(argv[5]), t_end = argc >= 7 ? atof(argv[6]) : d->t_end;
        run_out o = strcmp(argv[4], "rtol") == 0 ? run(d, n, 1e-3, v, 0, t_end) : run(d, n, v, 0, 0, t_end);
        printf("%s n %d %s %s: ok %d f %.6f Hz mean Fx %.6e N steps %ld rejected %ld newton/step %.2f wall %.3f s\n", d->name,
               n, argv[4], argv[5], o.ok, o.f, o.Fx, o.steps, o.rejected, o.newton, o.wall);
        return o.ok ? 0 : 3;
    }
    printf("# bench_adaptive: error-controlled steps against fixed steps at the same n\n");
    if (study(&scenes[0], 24) || study(&scenes[0], 32) || study(&scenes[1], 32)) return 3;
    diagram();
    return 0;
}
