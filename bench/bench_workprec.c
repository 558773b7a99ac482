/* Work-precision study of the Fig. 2 scene (Lb 0.9, phi 60, Lambda 300,
 * psi1 30, psi2 20, water): error against wall time for each stepper x dt x n
 * x model level, in the precision this file is built with (the Makefile
 * builds a double and a float version). Errors against a converged reference
 * run computed here (n = 128, dt = tau/400, BDF2, reduced model):
 *   err_f   relative error of the whirling frequency (whole periods after 2 s)
 *   err_mid largest distance of the midpoint from the reference's over the
 *           first 0.6 s (the first cycle), relative to the reference radius
 *   err_Fx  relative error of the mean propulsive force Fx (whole periods)
 * Writes bench/workprec_<precision>.csv and bench/workprec_<precision>.svg
 * (log-log error against time, one line per stepper x n x model, points along
 * dt), and prints a table plus the cheapest setting for 10%, 1%, 0.1%. */
#include "bench.h"

#define T_END 6.0
#define T_TRANSIENT 2.0
#define T_CYCLE 0.6
#define TAU 0.1


typedef struct run_out {
    int ok;
    double f, Fx, wall, newton;
    double *mid;     /* midpoint (y, z) every dt over [0, T_CYCLE] */
    int nmid;
} run_out;

/* one run; the midpoint track is kept with stride `every` steps */
static run_out run(int n, double dt, int stepper, int model, int keep_mid)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_motion m;
    pr_motion_result r;
    pr_stats st;
    pr_vec3 F = pr_v3(0, 0, 0);
    run_out o;
    long k, steps = (long)(T_END / dt + 0.5);
    int err;
    double t0;
    memset(&o, 0, sizeof o);
    sc.n = n; sc.dt = (pr_real)dt; sc.stepper = stepper; sc.light_model = model;
    if (keep_mid) o.mid = (double *)malloc(sizeof(double) * 2 * (size_t)(T_CYCLE / dt + 2));
    t0 = now();
    s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) { free(o.mid); o.mid = 0; return o; }
    pr_motion_init(&m, s, -1, (pr_real)T_TRANSIENT);
    pr_motion_update(&m, s, &F);
    for (k = 0; k < steps; k++) {
        if (pr_step(s, sc.dt) != PR_OK) { pr_sim_destroy(s); return o; }
        pr_propulsive_force(s, &F);
        pr_motion_update(&m, s, &F);
        if (keep_mid && (double)pr_time(s) <= T_CYCLE + 1e-9) {
            pr_real xyz[3 * 129 + 3];
            pr_nodes(s, xyz);
            o.mid[2 * o.nmid] = (double)xyz[3 * (n / 2) + 1];
            o.mid[2 * o.nmid + 1] = (double)xyz[3 * (n / 2) + 2];
            o.nmid++;
        }
    }
    o.wall = now() - t0;
    pr_motion_get(&m, &r);
    pr_get_stats(s, &st);
    o.ok = r.motion == PR_MOTION_WHIRLING;
    o.f = (double)r.frequency;
    o.Fx = (double)r.mean_quantity.x;
    o.newton = (double)st.total_newton / (double)st.total_steps;
    pr_sim_destroy(s);
    return o;
}

typedef struct row {
    const char *stepper, *model;
    int n;
    double dt, wall, err_f, err_mid, err_Fx, newton;
    int ok;
} row;

int main(void)
{
    static const int ns[] = {8, 12, 16, 24, 32, 64};
    static const double divs[] = {5, 10, 20, 50, 100};
    static const int steppers[] = {PR_STEPPER_EULER, PR_STEPPER_BDF2};
    static const char *snames[] = {"euler", "bdf2"};
    const char *prec = sizeof(pr_real) == sizeof(float) ? "float" : "double";
    double dt_ref = TAU / 400, ref_r;
    run_out ref;
    row rows[200];
    int nr = 0, i, j, m, k, lvl;
    char path[64];
    FILE *csv, *svg;

    ref = run(128, dt_ref, PR_STEPPER_BDF2, PR_LIGHT_REDUCED, 1);
    if (!ref.ok) { printf("reference run failed\n"); return 3; }
    ref_r = 0;
    for (k = 0; k < ref.nmid; k++) {
        double rr = hypot(ref.mid[2 * k], ref.mid[2 * k + 1]);
        if (rr > ref_r) ref_r = rr;
    }
    printf("# bench_workprec: Fig. 2 scene, %s; reference n = 128, dt = tau/400, BDF2: f = %.6f Hz, mean Fx = %.6e N, "
           "%.1f s wall\n", prec, ref.f, ref.Fx, ref.wall);
    for (lvl = 0; lvl < 2; lvl++)
        for (m = 0; m < 2; m++)
            for (i = 0; i < 6; i++)
                for (j = 0; j < 5; j++) {
                    double dt = TAU / divs[j];
                    int stride = (int)(dt / dt_ref + 0.5);
                    run_out o;
                    row *w;
                    /* the full model: BDF2, n <= 32 only (it costs 10-50x) */
                    if (lvl == 1 && (m == 0 || ns[i] > 32 || ns[i] < 12)) continue;
                    o = run(ns[i], dt, steppers[m], lvl ? PR_LIGHT_FULL : PR_LIGHT_REDUCED, 1);
                    w = &rows[nr++];
                    w->stepper = snames[m]; w->model = lvl ? "full" : "reduced";
                    w->n = ns[i]; w->dt = dt; w->ok = o.ok; w->wall = o.wall; w->newton = o.newton;
                    w->err_f = o.ok ? fabs(o.f - ref.f) / ref.f : 1;
                    w->err_Fx = o.ok ? fabs(o.Fx - ref.Fx) / fabs(ref.Fx) : 1;
                    w->err_mid = 0;
                    for (k = 0; k < o.nmid && (k + 1) * stride - 1 < ref.nmid; k++) {
                        int kr = (k + 1) * stride - 1;
                        double d = hypot(o.mid[2 * k] - ref.mid[2 * kr], o.mid[2 * k + 1] - ref.mid[2 * kr + 1]) / ref_r;
                        if (d > w->err_mid) w->err_mid = d;
                    }
                    if (!o.mid) w->err_mid = 1;
                    free(o.mid);
                }
    printf("| stepper | model | n | dt | wall (s) for %.0f s | Newton/step | err f | err midpoint | err mean Fx |\n", T_END);
    printf("|---|---|---|---|---|---|---|---|---|\n");
    for (k = 0; k < nr; k++)
        printf("| %s | %s | %d | tau/%g | %.3f | %.2f | %.2e | %.2e | %.2e |%s\n", rows[k].stepper, rows[k].model, rows[k].n,
               TAU / rows[k].dt, rows[k].wall, rows[k].newton, rows[k].err_f, rows[k].err_mid, rows[k].err_Fx,
               rows[k].ok ? "" : " not whirling");
    /* cheapest setting per accuracy: every error measure below the target */
    {
        static const double target[3] = {0.1, 0.01, 0.001};
        for (i = 0; i < 3; i++) {
            int best = -1;
            for (k = 0; k < nr; k++) {
                double e = rows[k].err_f;
                if (rows[k].err_mid > e) e = rows[k].err_mid;
                if (rows[k].err_Fx > e) e = rows[k].err_Fx;
                if (rows[k].ok && e <= target[i] && (best < 0 || rows[k].wall < rows[best].wall)) best = k;
            }
            if (best < 0) printf("target %g: no setting reached it\n", target[i]);
            else
                printf("target %g: %s, %s, n = %d, dt = tau/%g: %.3f s wall for %.0f simulated s (%.3f s per 5 s); "
                       "errors f %.1e, midpoint %.1e, Fx %.1e\n", target[i], rows[best].stepper, rows[best].model,
                       rows[best].n, TAU / rows[best].dt, rows[best].wall, T_END, rows[best].wall * 5 / T_END,
                       rows[best].err_f, rows[best].err_mid, rows[best].err_Fx);
        }
    }
    /* CSV */
    sprintf(path, "bench/workprec_%s.csv", prec);
    csv = fopen(path, "w");
    if (csv) {
        fprintf(csv, "precision,stepper,model,n,dt,wall_s,newton_per_step,err_f,err_mid,err_Fx,whirling\n");
        for (k = 0; k < nr; k++)
            fprintf(csv, "%s,%s,%s,%d,%.6g,%.6g,%.4g,%.6g,%.6g,%.6g,%d\n", prec, rows[k].stepper, rows[k].model, rows[k].n,
                    rows[k].dt, rows[k].wall, rows[k].newton, rows[k].err_f, rows[k].err_mid, rows[k].err_Fx, rows[k].ok);
        fclose(csv);
    }
    /* SVG: log10(max error) against log10(wall), a polyline per stepper x model x n */
    sprintf(path, "bench/workprec_%s.svg", prec);
    svg = fopen(path, "w");
    if (svg) {
        static const char *colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                                       "#7f7f7f", "#bcbd22", "#17becf"};
        double x0 = 80, y0 = 40, W = 600, H = 420, lx0 = -2, lx1 = 2, ly0 = -5, ly1 = 0;
        int c = 0, lab = 0;
        fprintf(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"520\" font-family=\"sans-serif\" font-size=\"12\">\n");
        fprintf(svg, "<rect width=\"900\" height=\"520\" fill=\"white\"/>\n");
        fprintf(svg, "<text x=\"%g\" y=\"22\" font-size=\"14\">Fig. 2 scene, %s: largest of the three errors against wall time (6 s simulated)</text>\n", x0, prec);
        fprintf(svg, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n", x0, y0, W, H);
        for (k = (int)lx0; k <= (int)lx1; k++)
            fprintf(svg, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#ddd\"/><text x=\"%g\" y=\"%g\" text-anchor=\"middle\">1e%d</text>\n",
                    x0 + (k - lx0) / (lx1 - lx0) * W, y0, x0 + (k - lx0) / (lx1 - lx0) * W, y0 + H,
                    x0 + (k - lx0) / (lx1 - lx0) * W, y0 + H + 16, k);
        for (k = (int)ly0; k <= (int)ly1; k++)
            fprintf(svg, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#ddd\"/><text x=\"%g\" y=\"%g\" text-anchor=\"end\">1e%d</text>\n",
                    x0, y0 + (ly1 - k) / (ly1 - ly0) * H, x0 + W, y0 + (ly1 - k) / (ly1 - ly0) * H, x0 - 6,
                    y0 + (ly1 - k) / (ly1 - ly0) * H + 4, k);
        fprintf(svg, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">wall time [s]</text>\n", x0 + W / 2, y0 + H + 34);
        fprintf(svg, "<text x=\"20\" y=\"%g\" transform=\"rotate(-90 20 %g)\" text-anchor=\"middle\">max(err f, err midpoint, err Fx)</text>\n",
                y0 + H / 2, y0 + H / 2);
        for (k = 0; k < nr;) {
            int e = k;
            while (e < nr && rows[e].n == rows[k].n && strcmp(rows[e].stepper, rows[k].stepper) == 0 &&
                   strcmp(rows[e].model, rows[k].model) == 0) e++;
            fprintf(svg, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s points=\"", colors[c % 10],
                    strcmp(rows[k].stepper, "euler") == 0 ? " stroke-dasharray=\"5,3\"" : "");
            for (j = k; j < e; j++) {
                double er = rows[j].err_f;
                if (rows[j].err_mid > er) er = rows[j].err_mid;
                if (rows[j].err_Fx > er) er = rows[j].err_Fx;
                if (er < 1e-5) er = 1e-5;
                fprintf(svg, "%.1f,%.1f ", x0 + (log10(rows[j].wall) - lx0) / (lx1 - lx0) * W,
                        y0 + (ly1 - log10(er)) / (ly1 - ly0) * H);
            }
            fprintf(svg, "\"/>\n");
            fprintf(svg, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"%s\" stroke-width=\"2\"%s/><text x=\"%g\" y=\"%g\">%s %s n=%d</text>\n",
                    x0 + W + 15, y0 + 10 + 16 * lab, x0 + W + 40, y0 + 10 + 16 * lab, colors[c % 10],
                    strcmp(rows[k].stepper, "euler") == 0 ? " stroke-dasharray=\"5,3\"" : "", x0 + W + 45,
                    y0 + 14 + 16 * lab, rows[k].stepper, rows[k].model, rows[k].n);
            c++; lab++;
            k = e;
        }
        fprintf(svg, "<text x=\"%g\" y=\"%g\">points along each line: dt = tau/5 .. tau/100 (right = smaller dt)</text>\n", x0,
                y0 + H + 52);
        fprintf(svg, "</svg>\n");
        fclose(svg);
    }
    free(ref.mid);
    return 0;
}
