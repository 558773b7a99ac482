/* SPDX-License-Identifier: MIT OR Unlicense */
/* examples/stability.h - the lowest eigenvalue along a run (seed Figs. 5D, 5E), shared by the
 * examples that take --eig_every K. Include it after common.h.
 *
 * Every K steps (K = 0: never) it calls pr_stability_analysis twice: with the default options
 * (the round-fiber null mode excluded only where it is one) and with the turn about the clamp
 * axis always excluded (PR_EXCLUDE_TURN; see pr_stability in photorod.h for why both). Both are
 * reported as sigma L^2 / (E I): a straight clamped rod under end load P has 4 pi^2 - P L^2/(E I).
 *
 *   ex_eig e;  ex_eig_init(&e, K, t_transient, nsteps);
 *   each step: ex_eig_step(&e, sim, step);        (evaluates when step % K == 0)
 *   series.csv: EX_EIG_CSV_HEADER appended to the header text, ex_eig_csv(f, &e, step) per row
 *   at the end: ex_eig_put(&e) (summary keys), ex_eig_plot(dir, &e, caption) (eig.svg), ex_eig_free(&e) */
#ifndef PHOTOROD_EXAMPLES_STABILITY_H
#define PHOTOROD_EXAMPLES_STABILITY_H

typedef struct ex_eig {
    int every;              /* [steps] evaluate every this many steps; 0 = off */
    double t_transient;     /* [s] the minima are taken after this time */
    int count, max;         /* evaluations kept / room */
    pr_real *t, *sig, *sig_nt; /* [s], [-] the series (sig_nt: the turn excluded) */
    long last_step;         /* the step of the last evaluation (-1: none yet) */
    double min, min_nt;     /* [-] minima after the transient (NaN: none) */
    double t_min;           /* [s] where min was reached */
    int unstable_max;       /* most eigenvalues below 0 at one evaluation after the transient */
    double wall;            /* [s] time spent in the analyses */
} ex_eig;

EX_FN void ex_eig_init(ex_eig *e, int every, double t_transient, long nsteps)
{
    memset(e, 0, sizeof *e);
    e->every = every;
    e->t_transient = t_transient;
    e->max = every > 0 ? (int)(nsteps / every) + 2 : 1;
    e->t = ex_alloc((size_t)e->max, sizeof *e->t);
    e->sig = ex_alloc((size_t)e->max, sizeof *e->sig);
    e->sig_nt = ex_alloc((size_t)e->max, sizeof *e->sig_nt);
    e->last_step = -1;
    e->min = e->min_nt = e->t_min = NAN;
}

/* At step `step` (0 = the pre-stressed state), evaluate if it is time to. */
EX_FN void ex_eig_step(ex_eig *e, pr_sim *sim, long step)
{
    pr_stability a, b;
    pr_stability_opts turn = {PR_EXCLUDE_TURN, PR_MULTIPLIERS_STATIC};
    double t = (double)pr_time(sim), w0;
    if (e->every <= 0 || step % e->every != 0 || e->count >= e->max) return;
    w0 = ex_clock();
    ex_check(sim, pr_stability_analysis(sim, NULL, &a, NULL), "pr_stability_analysis");
    ex_check(sim, pr_stability_analysis(sim, &turn, &b, NULL), "pr_stability_analysis (turn excluded)");
    e->wall += ex_clock() - w0;
    e->t[e->count] = (pr_real)t;
    e->sig[e->count] = a.sigma;
    e->sig_nt[e->count] = b.sigma;
    e->count++;
    e->last_step = step;
    if (t >= e->t_transient) {
        if (!(e->min <= (double)a.sigma)) { e->min = (double)a.sigma; e->t_min = t; }
        if (!(e->min_nt <= (double)b.sigma)) e->min_nt = (double)b.sigma;
        if (a.unstable_modes > e->unstable_max) e->unstable_max = a.unstable_modes;
    }
}

#define EX_EIG_CSV_HEADER ",lowest_eigenvalue,lowest_eigenvalue_noturn" /* the two columns' names */

/* the two columns of a series.csv row written at `step`: empty unless evaluated at that step */
EX_FN void ex_eig_csv(FILE *f, const ex_eig *e, long step)
{
    if (e->count > 0 && e->last_step == step)
        fprintf(f, ",%.9g,%.9g", (double)e->sig[e->count - 1], (double)e->sig_nt[e->count - 1]);
    else
        fputs(",,", f);
}

/* summary keys (the minima are NaN, printed `none` by ex_put_real, when off or nothing came after the transient) */
EX_FN void ex_eig_put(const ex_eig *e)
{
    ex_put_int("eig_every", e->every);
    ex_put_int("eig_evaluations", e->count);
    ex_put_real("min_lowest_eigenvalue", e->min);          /* sigma L^2 / (E I), after t_transient */
    ex_put_real("t_min_lowest_eigenvalue", e->t_min);
    ex_put_int("max_unstable_modes", e->unstable_max);
    ex_put_real("min_lowest_eigenvalue_noturn", e->min_nt);/* the same with the turn about X excluded */
    ex_put_real("eig_ms_per_evaluation", e->count ? 1e3 * e->wall / (2.0 * e->count) : 0);
}

/* eig.svg: both eigenvalues against t, the zero line and the end of the transient */
EX_FN void ex_eig_plot_named(const char *dir, const char *name, const ex_eig *e, const char *caption)
{
    FILE *svg;
    ex_plot p;
    pr_real zt[2], zy[2] = {0, 0}, mt[2], my[2];
    if (e->count < 2) return;
    svg = ex_svg_open(dir, name, 860, 400);
    ex_plot_init(&p, "lowest eigenvalue of the constrained stiffness (seed Fig. 5D, 5E)", "t [s]",
                 "sigma L^2 / (E I)");
    ex_plot_range(&p, e->count, e->t, e->sig, 1);
    ex_plot_range(&p, e->count, e->t, e->sig_nt, 1);
    p.yr[1] += 0.35 * (p.yr[1] - p.yr[0]); /* head room for the legend */
    ex_plot_begin(&p, svg, 0, 0, 860, 350);
    ex_plot_line(&p, e->count, e->t, e->sig, 1, "lowest eigenvalue");
    ex_plot_line(&p, e->count, e->t, e->sig_nt, 1, "the same, turn about X excluded");
    zt[0] = e->t[0]; zt[1] = e->t[e->count - 1];
    ex_plot_line(&p, 2, zt, zy, 1, "0: stability limit");
    mt[0] = mt[1] = (pr_real)e->t_transient;
    my[0] = (pr_real)p.yr[0]; my[1] = (pr_real)p.yr[1];
    if (e->t_transient > (double)zt[0] && e->t_transient < (double)zt[1]) ex_plot_line(&p, 2, mt, my, 1, "end of transient");
    ex_plot_end(&p);
    ex_svg_text(svg, 62, 385, caption);
    ex_svg_close(svg);
}

EX_FN void ex_eig_plot(const char *dir, const ex_eig *e, const char *caption)
{
    ex_eig_plot_named(dir, "eig.svg", e, caption);
}

EX_FN void ex_eig_free(ex_eig *e) { free(e->t); free(e->sig); free(e->sig_nt); }

#endif
