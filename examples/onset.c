/* SPDX-License-Identifier: MIT OR Unlicense */
/* onset.c - photo-stationary states against intensity, and when they turn
 * (PHYSICS.md section 16).
 *
 * A round fiber between clamps on X has, in the dark, a circle of equilibria:
 * the buckle turned by b about X (section 11). Weak light drives it along the
 * circle at db/dt = G(b) / m_b (pr_turn_drift, section 16.4). A steady state
 * can branch off the circle only where G(b) = 0. So:
 *   1. the drift along the circle: its range over b, its zeros, and where it
 *      has none the predicted turning frequency f / Lambda;
 *   2. from each zero (or, if there is none, from the pre-stressed shape, to
 *      show that Newton finds nothing), natural-parameter continuation of the
 *      photo-stationary state in the intensity from to/points up to --to
 *      (pr_photostationary, each point from the last), with the rightmost
 *      eigenvalues of the linearised motion (pr_linear_stability);
 *   3. where the leading eigenvalue crosses 0, the crossing located by
 *      bisection to 1e-3 of the step, and its kind: a real eigenvalue (a
 *      symmetry-breaking point) or a complex pair (a Hopf point, frequency
 *      Im(lambda) / 2 pi); where the branch ends (Newton stops finding it),
 *      that end located the same way, with the leading eigenvalue there
 *      (near 0 and real at a fold, where a stable state meets a saddle);
 *      then past the end by pseudo-arclength (pr_photostationary_continue):
 *      the intensity's largest value on the way (the fold) and the leading
 *      eigenvalue of the branch beyond it (positive: a saddle).
 *
 *   build/onset                                   Fig. 3A: Lb 0.95, phi 120, psi1 30, psi2 0
 *   build/onset --psi1 90 --to 200 --out out/on   Fig. 3B's psi1 = 90: two steady states
 *   build/onset --section rect --thickness 15e-6 --width 15.75e-6 --to 200
 *                                                 a rectangle (no free turn): one branch from the
 *                                                 pre-stressed shape, and its critical intensity
 *   build/onset --help                            every parameter
 *
 * Output: key=value lines on stdout; with --out DIR also DIR/onset.csv (one
 * row per branch and intensity: converged, residual, the leading eigenvalues)
 * and DIR/onset.svg (Re lambda of the leading eigenvalues against intensity). */
#include "common.h"

#define COUNT 4        /* eigenvalues per point */
#define MAX_POINTS 400 /* intensities per branch */
#define MAX_BRANCH 4

/* the pre-stressed shape turned by b about X (the clamp axis, through the
 * origin), each frame turned back about its own tangent: a point of the dark
 * circle of equilibria (PHYSICS.md section 11) */
static void turned(int n, const pr_real *x0, const pr_quat *q0, double b, pr_real *x, pr_quat *q)
{
    pr_quat qa = pr_q_axis_angle(pr_v3(1, 0, 0), (pr_real)b), qb = pr_q_axis_angle(pr_v3(0, 0, 1), (pr_real)-b);
    int i;
    for (i = 0; i <= n; i++) {
        pr_vec3 p = pr_q_rotate(qa, pr_v3(x0[3 * i], x0[3 * i + 1], x0[3 * i + 2]));
        x[3 * i] = p.x; x[3 * i + 1] = p.y; x[3 * i + 2] = p.z;
    }
    for (i = 0; i < n; i++) q[i] = pr_q_mul(pr_q_mul(qa, q0[i]), qb);
}

/* One point of a branch: the steady state at intensity lam from shape (x, q)
 * (replaced by the result when it converges), its eigenvalues. */
typedef struct point { double lam, residual, re[COUNT], im[COUNT]; int converged, count; } point;

static void solve_point(const pr_scene *base, double lam, pr_real *x, pr_quat *q, point *pt, pr_real *xa, pr_quat *qa)
{
    pr_scene sc = *base;
    pr_steady st;
    pr_linear lin;
    pr_real re[COUNT], im[COUNT];
    int err, k;
    pr_sim *sim;
    sc.intensity = (pr_real)lam;
    sim = pr_sim_create(&sc, &err);
    ex_check(sim, err, "pr_sim_create");
    ex_check(sim, pr_prestress(sim), "pr_prestress"); /* the clamps and the dark shape */
    ex_check(sim, pr_set_state(sim, x, q, NULL, NULL), "pr_set_state");
    memset(pt, 0, sizeof *pt);
    pt->lam = lam;
    pt->converged = pr_photostationary(sim, NULL, &st) == PR_OK;
    pt->residual = st.residual;
    if (pt->converged) {
        pr_linear_opts o = {0};
        size_t bytes;
        void *work;
        o.count = COUNT;
        bytes = pr_linear_stability_work_size(sim, &o);
        work = ex_alloc(bytes, 1);
        pr_linear_stability(sim, &o, work, bytes, &lin, re, im, NULL, NULL); /* unconverged: err says so */
        pt->count = lin.count;
        for (k = 0; k < lin.count; k++) { pt->re[k] = re[k]; pt->im[k] = im[k]; }
        free(work);
        ex_check(sim, pr_nodes(sim, xa), "pr_nodes");
        ex_check(sim, pr_frames(sim, qa), "pr_frames");
    }
    pr_sim_destroy(sim);
}

/* From the steady state at lam (shape x, q) past the fold by pseudo-arclength
 * steps (pr_photostationary_continue, ds 0.3 in the scaled unknowns): the
 * largest intensity on the way, and the leading eigenvalue once the intensity
 * has fallen 2% below it (positive: the branch came back as a saddle). */
static void past_fold(const pr_scene *base, double lam, const pr_real *x, const pr_quat *q, double *lam_fold, double *re_after)
{
    pr_scene sc = *base;
    pr_steady st;
    int err, k;
    pr_sim *sim;
    pr_real *mem;
    *lam_fold = NAN; *re_after = NAN;
    sc.intensity = (pr_real)lam;
    sim = pr_sim_create(&sc, &err);
    ex_check(sim, err, "pr_sim_create");
    ex_check(sim, pr_prestress(sim), "pr_prestress");
    ex_check(sim, pr_set_state(sim, x, q, NULL, NULL), "pr_set_state");
    mem = ex_alloc((size_t)PHOTOROD_CONTINUE_SIZE(sc.n), sizeof *mem);
    if (pr_photostationary(sim, NULL, &st) == PR_OK) {
        double lmax = lam;
        for (k = 0; k < 400; k++) {
            double l;
            if (pr_photostationary_continue(sim, (pr_real)0.3, 0, mem, &st) != PR_OK) break;
            l = pr_sim_scene(sim)->intensity;
            if (l > lmax) lmax = l;
            if (l < 0.98 * lmax) {
                pr_linear_opts o = {0};
                pr_linear lin;
                pr_real re[1], im[1];
                size_t bytes;
                void *work;
                o.count = 1;
                bytes = pr_linear_stability_work_size(sim, &o);
                work = ex_alloc(bytes, 1);
                if (pr_linear_stability(sim, &o, work, bytes, &lin, re, im, NULL, NULL) == PR_OK) *re_after = re[0];
                free(work);
                *lam_fold = lmax;
                break;
            }
        }
    }
    free(mem);
    pr_sim_destroy(sim);
}

int main(int argc, char **argv)
{
    double t0 = ex_clock();

    /* ---- parameters: the scene (SI units) and this example's options ---- */
    pr_scene sc = pr_scene_default();
    const char *out = NULL; /* --out DIR */
    double to = 200;        /* [W/m^2] the largest intensity */
    int points = 20;        /* intensities per branch */
    int drift_points = 360; /* samples of the dark circle */
    sc.Lb = (pr_real)0.95; sc.phi = (pr_real)(120 * EX_DEG); sc.psi1 = (pr_real)(30 * EX_DEG); sc.psi2 = 0;
    sc.n = 16;
    ex_opt opts[] = {
        {"to", EX_OPT_REAL, &to, "W/m^2  the largest intensity of the continuation (200)", 1e-6, 1e6},
        {"points", EX_OPT_INT, &points, "K  intensities per branch, to/K apart (20)", 1, MAX_POINTS},
        {"drift_points", EX_OPT_INT, &drift_points, "K  samples of the dark circle (360)", 8, 100000},
        {"out", EX_OPT_STR, &out, "DIR  write onset.csv and onset.svg into DIR", 0, 0},
        {NULL, 0, NULL, NULL, 0, 0}};
    ex_parse(argc, argv, &sc, opts,
             "Photo-stationary states against intensity: the drift along the dark circle, continuation, eigenvalues.");
    if (out) ex_mkdir(out);
    int n = sc.n;

    /* ---- the dark circle: the pre-stressed shape and the drift along it ---- */
    pr_scene lit = sc;
    lit.intensity = (pr_real)to;
    int err;
    pr_sim *sim = pr_sim_create(&lit, &err);
    ex_check(sim, err, "pr_sim_create");
    ex_check(sim, pr_prestress(sim), "pr_prestress");
    pr_real *x0 = ex_alloc(3 * (size_t)(n + 1), sizeof *x0), *x = ex_alloc(3 * (size_t)(n + 1), sizeof *x);
    pr_real *xa = ex_alloc(3 * (size_t)(n + 1), sizeof *xa);
    pr_quat *q0 = ex_alloc((size_t)n, sizeof *q0), *q = ex_alloc((size_t)n, sizeof *q), *qa = ex_alloc((size_t)n, sizeof *qa);
    ex_check(sim, pr_nodes(sim, x0), "pr_nodes");
    ex_check(sim, pr_frames(sim, q0), "pr_frames");
    double rmin = HUGE_VAL, rmax = -HUGE_VAL, period = 0, prev = 0, zeros[MAX_BRANCH], slope[MAX_BRANCH];
    int nz = 0, k, round = 1;
    pr_vec3 B = {0, 0, 0};
    ex_check(sim, pr_sim_section(sim, NULL, NULL, &B), "pr_sim_section");
    if (B.x != B.y) { /* no free turn (a rectangle): no circle, one branch from the pre-stressed shape */
        round = 0;
        drift_points = -1;
        rmin = rmax = NAN;
    }
    for (k = 0; k <= drift_points; k++) {
        double b = 2 * EX_PI * k / drift_points;
        pr_real rate;
        ex_check(sim, pr_turn_drift(sim, (pr_real)b, &rate, NULL, NULL), "pr_turn_drift");
        if (k < drift_points) {
            if (rate < rmin) rmin = rate;
            if (rate > rmax) rmax = rate;
            period += 2 * EX_PI / drift_points / rate;
        }
        if (k > 0 && (prev < 0) != (rate < 0) && nz < MAX_BRANCH) { /* a zero: interpolate */
            zeros[nz] = b - 2 * EX_PI / drift_points * rate / (rate - prev);
            slope[nz++] = (rate - prev) / (2 * EX_PI / drift_points);
        }
        prev = rate;
    }
    pr_sim_destroy(sim);
    ex_put_int("n", n);
    ex_put_real("psi1_deg", sc.psi1 / EX_DEG);
    ex_put_real("psi2_deg", sc.psi2 / EX_DEG);
    ex_put_real("drift_rate_min_per_intensity", rmin / to);  /* [rad/s per W/m^2] */
    ex_put_real("drift_rate_max_per_intensity", rmax / to);
    ex_put_int("drift_zeros", round ? nz : -1); /* -1: no free turn to drift along */
    /* no zero: the fiber turns at every weak intensity with f = Lambda / |int db m_b / G| */
    ex_put_real("predicted_f_over_intensity", round && nz == 0 ? 1 / fabs(period) / to : NAN); /* [Hz m^2/W] */

    /* ---- continuation of each branch in the intensity ---- */
    int nb = nz > 0 ? nz : 1, br, i, c;
    point *pts = ex_alloc((size_t)nb * (size_t)points, sizeof *pts);
    int *npts = ex_alloc((size_t)nb, sizeof *npts);
    for (br = 0; br < nb; br++) {
        double b0 = nz > 0 ? zeros[br] : 0, lam_c = NAN, f_c = NAN, lam_end = NAN, end_re = NAN, lam_fold = NAN, re_fold = NAN;
        const char *kind = "none";
        char key[64];
        turned(n, x0, q0, b0, x, q);
        for (i = 0; i < points; i++) {
            point *pt = pts + (size_t)br * (size_t)points + i;
            solve_point(&sc, to * (i + 1) / points, x, q, pt, xa, qa);
            if (!pt->converged) { /* the branch ends: locate where Newton stops finding it */
                double lo = i > 0 ? pt[-1].lam : 0, hi = pt->lam;
                pr_real *xs = ex_alloc(3 * (size_t)(n + 1), sizeof *xs);
                pr_quat *qs = ex_alloc((size_t)n, sizeof *qs);
                memcpy(xs, x, 3 * (size_t)(n + 1) * sizeof *xs);
                memcpy(qs, q, (size_t)n * sizeof *qs);
                end_re = i > 0 ? pt[-1].re[0] : NAN;
                while (i > 0 && hi - lo > 1e-3 * to / points) {
                    point m;
                    solve_point(&sc, 0.5 * (lo + hi), xs, qs, &m, xa, qa);
                    if (!m.converged) { hi = m.lam; continue; }
                    lo = m.lam; end_re = m.re[0];
                    memcpy(xs, xa, 3 * (size_t)(n + 1) * sizeof *xs); /* walk on from it */
                    memcpy(qs, qa, (size_t)n * sizeof *qs);
                }
                lam_end = i > 0 ? lo : NAN;
                if (i > 0) past_fold(&sc, lo, xs, qs, &lam_fold, &re_fold);
                free(xs); free(qs);
                break;
            }
            memcpy(x, xa, 3 * (size_t)(n + 1) * sizeof *x);
            memcpy(q, qa, (size_t)n * sizeof *q);
            if (i > 0 && isnan(lam_c) && pt[-1].re[0] < 0 && pt->re[0] >= 0) { /* locate the crossing */
                double lo = pt[-1].lam, hi = pt->lam;
                pr_real *xs = ex_alloc(3 * (size_t)(n + 1), sizeof *xs);
                pr_quat *qs = ex_alloc((size_t)n, sizeof *qs);
                point mid = *pt;
                memcpy(xs, x, 3 * (size_t)(n + 1) * sizeof *xs);
                memcpy(qs, q, (size_t)n * sizeof *qs);
                while (hi - lo > 1e-3 * to / points) {
                    point m;
                    solve_point(&sc, 0.5 * (lo + hi), xs, qs, &m, xa, qa);
                    if (!m.converged) break;
                    if (m.re[0] < 0) lo = m.lam; else { hi = m.lam; mid = m; }
                }
                lam_c = 0.5 * (lo + hi);
                kind = mid.im[0] != 0 ? "hopf" : "real";
                f_c = fabs(mid.im[0]) / (2 * EX_PI);
                free(xs); free(qs);
            }
        }
        npts[br] = i;
        snprintf(key, sizeof key, "branch%d_b0_deg", br); ex_put_real(key, b0 / EX_DEG);
        snprintf(key, sizeof key, "branch%d_drift_slope", br); ex_put_real(key, nz > 0 ? slope[br] / to : NAN);
        snprintf(key, sizeof key, "branch%d_converged_points", br); ex_put_int(key, i);
        snprintf(key, sizeof key, "branch%d_last_intensity", br); ex_put_real(key, i > 0 ? pts[(size_t)br * points + i - 1].lam : NAN);
        snprintf(key, sizeof key, "branch%d_leading_re_at_first", br); ex_put_real(key, i > 0 ? pts[(size_t)br * points].re[0] : NAN);
        snprintf(key, sizeof key, "branch%d_stable_at_first", br);
        ex_put_int(key, i > 0 && pts[(size_t)br * points].re[0] < 0);
        snprintf(key, sizeof key, "branch%d_onset_intensity", br); ex_put_real(key, lam_c);
        snprintf(key, sizeof key, "branch%d_onset_kind", br); ex_put_str(key, kind);
        snprintf(key, sizeof key, "branch%d_onset_frequency_hz", br); ex_put_real(key, f_c);
        /* where Newton stops finding the branch (none: it reached --to), located to 1e-3 of the
         * step, and the leading eigenvalue there: near 0 (real) at a fold */
        snprintf(key, sizeof key, "branch%d_end_intensity", br); ex_put_real(key, lam_end);
        snprintf(key, sizeof key, "branch%d_leading_re_at_end", br); ex_put_real(key, end_re);
        /* past the end by pseudo-arclength: a fold if the intensity turns back, and the
         * branch beyond it a saddle if its leading eigenvalue is positive */
        snprintf(key, sizeof key, "branch%d_fold_intensity", br); ex_put_real(key, lam_fold);
        snprintf(key, sizeof key, "branch%d_leading_re_past_fold", br); ex_put_real(key, re_fold);
    }

    /* ---- files ---- */
    if (out) {
        FILE *csv = ex_open(out, "onset.csv", "branch,b0_deg,intensity,converged,residual,re1,im1,re2,im2,re3,im3,re4,im4");
        FILE *svg;
        ex_plot p;
        pr_real *lx = ex_alloc((size_t)points, sizeof *lx), *ly = ex_alloc((size_t)points, sizeof *ly);
        for (br = 0; br < nb; br++)
            for (i = 0; i < points; i++) {
                point *pt = pts + (size_t)br * points + i;
                if (i > npts[br]) break; /* the first failure is a row too */
                fprintf(csv, "%d,%.9g,%.9g,%d,%.3g", br, (nz > 0 ? zeros[br] : 0) / EX_DEG, to * (i + 1) / points,
                        pt->converged, pt->residual);
                for (c = 0; c < COUNT; c++)
                    if (c < pt->count) fprintf(csv, ",%.9g,%.9g", pt->re[c], pt->im[c]);
                    else fprintf(csv, ",none,none");
                fputc('\n', csv);
            }
        ex_close(csv);
        svg = ex_svg_open(out, "onset.svg", 760, 460);
        ex_plot_init(&p, "leading eigenvalues of the photo-stationary states", "intensity [W/m^2]", "Re lambda [1/s]");
        for (br = 0; br < nb; br++)
            for (c = 0; c < 2; c++)
                for (i = 0; i < npts[br]; i++) {
                    lx[i] = (pr_real)pts[(size_t)br * points + i].lam;
                    ly[i] = (pr_real)pts[(size_t)br * points + i].re[c];
                    ex_plot_range(&p, 1, lx + i, ly + i, 1);
                }
        lx[0] = 0; ly[0] = 0;
        ex_plot_range(&p, 1, lx, ly, 1);
        ex_plot_begin(&p, svg, 0, 0, 760, 440);
        for (br = 0; br < nb; br++)
            for (c = 0; c < 2; c++) {
                char label[64];
                for (i = 0; i < npts[br]; i++) {
                    lx[i] = (pr_real)pts[(size_t)br * points + i].lam;
                    ly[i] = (pr_real)pts[(size_t)br * points + i].re[c];
                }
                snprintf(label, sizeof label, "b0 = %.0f deg, lambda %d", (nz > 0 ? zeros[br] : 0) / EX_DEG, c + 1);
                if (npts[br] > 0) ex_plot_line(&p, npts[br], lx, ly, 1, label);
            }
        lx[0] = 0; lx[1] = (pr_real)to; ly[0] = ly[1] = 0;
        ex_plot_line(&p, 2, lx, ly, 1, "0");
        ex_plot_end(&p);
        if (round && nz == 0)
            ex_svg_text(svg, 80, 455, "no zero of the drift: no photo-stationary state; the fiber turns at every intensity");
        ex_svg_close(svg);
        free(lx); free(ly);
        ex_put_str("out", out);
    }
    free(pts); free(npts); free(x0); free(x); free(xa); free(q0); free(q); free(qa);
    ex_put_real("wall_s", ex_clock() - t0);
    ex_done();
    return 0;
}
