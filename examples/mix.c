/* SPDX-License-Identifier: MIT OR Unlicense */
/* mix.c - the fiber as a micromixer (the seed's second application): the flow it drives,
 * passive tracers in it, and how well they mix.
 *
 * The fiber runs as in whirl.c (pre-stress, then steady light). After the transient a cloud of
 * passive tracers is seeded in a box around it and moves with the flow the fiber drives
 * (pr_flow_velocity: lines of regularized Stokeslets from the fiber's drag forces, PHYSICS.md
 * section 13), by 4th-order Runge-Kutta over the fiber's own steps (section 13.3). The flow is
 * computed from the fiber's forces and does not act back on it.
 *
 * What is measured (the README defines each):
 *   dispersion    a blob of tracers (a ball of radius 0.05 b, b the box's half width, centred
 *                 halfway along the fiber at y = b/2): the trace of its covariance over the
 *                 initial one, sigma^2(t) / sigma^2(0)
 *   segregation   the box's tracers coloured by the side of the plane y = 0 they start on,
 *                 binned on 4 x 4 x 4 cells of the box: Danckwerts' intensity of segregation
 *                 I = sum_c n_c (c_c - cbar)^2 / (N cbar (1 - cbar)), 1 unmixed, 0 mixed
 *   FTLE          on the plane z = 0 through the axis: the finite-time Lyapunov exponent
 *                 ln(largest singular value of the flow map's gradient) / T over the first
 *                 --ftle_periods periods after seeding
 *   power         the mechanical power the fiber delivers to the fluid, P = sum_k g_k . v_k
 *                 (pr_flow_power), and its integral E
 *
 *   build/mix                          the Fig. 2 whirl as a mixer: 50 periods, snapshots at 0, 10, 50
 *   build/mix --out out/mix            also CSV and SVG files
 *   build/mix --scene flap|rect        the Fig. 5B flapping (while planar), the Fig. 8 rectangle
 *   build/mix --compare 1 --out DIR    the three as mixers over 4 periods each: compare.csv
 *   build/mix --wall_z -4e-3           a no-slip plane z = -4 mm under the fiber
 *   build/mix --help                   every parameter
 *
 * Output: key=value lines on stdout. With --out DIR also
 *   measures.csv   t, periods, dispersion ratio, segregation, power [W], energy [J], per tracer step
 *   measures.svg   dispersion and segregation against periods
 *   tracers.svg    the box's tracers (red: started at y > 0, blue: y < 0) at 0, P/5 and P periods,
 *                  XY and YZ projections, the fiber drawn
 *   ftle.csv, ftle.svg   the FTLE map (x, y, FTLE [1/s])
 *   compare.csv    with --compare 1: one row per mixer
 * With --vtk DIR: ParaView time series over the tracer run (examples/vtk.h): the fiber
 * (series.pvd) and the box's and blob's tracers (tracers.pvd: points with a `tag`, 1 started at
 * y > 0, 0 at y < 0, -1 the blob), a frame every tracer step. */
#include "common.h"
#include "vtk.h"

#define SEG_CELLS 4 /* cells per side of the segregation grid: about 16 tracers a cell at 1000 */

/* A run: the sim, the flow options, the tracer step. */
typedef struct mixer {
    pr_sim *sim;
    pr_flow_opts fo;
    int m;             /* a tracer step is 2 m fiber steps */
    double dt, energy; /* [s] fiber step; [J] energy delivered to the fluid since the seeding */
    double P;          /* [W] the power now */
    vtk_series *vs;    /* NULL: no ParaView frames */
    vtk_cloud *vc;     /* the tracers' frames, with vs */
} mixer;

/* The scene presets: the Fig. 2 whirl (the defaults), Fig. 5B flapping, the Fig. 8 rectangle. */
static void preset(pr_scene *sc, const char *name)
{
    if (strcmp(name, "flap") == 0) {
        sc->Lb = PHOTOROD_R(0.95); sc->phi = 0; sc->intensity = PHOTOROD_R(500);
        sc->psi1 = 0; sc->psi2 = (pr_real)(90 * EX_DEG);
    } else if (strcmp(name, "rect") == 0) {
        sc->Lb = PHOTOROD_R(0.95); sc->phi = (pr_real)(120 * EX_DEG); sc->intensity = PHOTOROD_R(500);
        sc->psi1 = 0; sc->psi2 = 0; sc->section = PR_SECTION_RECT;
        sc->width = (pr_real)15e-6; sc->thickness = (pr_real)22e-6;
    } else if (strcmp(name, "whirl") != 0) ex_die(2, "--scene %s: use whirl, flap or rect", name);
}

/* one fiber step, the power integrated (trapezoid) */
static void fiber_step(mixer *mx)
{
    double P0 = mx->P;
    pr_real P;
    ex_check(mx->sim, pr_step(mx->sim, (pr_real)mx->dt), "pr_step");
    ex_check(mx->sim, pr_flow_power(mx->sim, &P), "pr_flow_power");
    mx->P = (double)P;
    mx->energy += 0.5 * (P0 + mx->P) * mx->dt;
}

static void flow(const mixer *mx, const pr_real *x, int count, pr_real *u)
{
    ex_check(mx->sim, pr_flow_velocity(mx->sim, x, count, u, &mx->fo), "pr_flow_velocity");
}

/* y = x + a k (3 count values) */
static void axpy(pr_real *y, const pr_real *x, double a, const pr_real *k, int count)
{
    int i;
    for (i = 0; i < 3 * count; i++) y[i] = (pr_real)((double)x[i] + a * (double)k[i]);
}

/* One RK4 step of H = 2 m dt for count tracers X; the fiber advances 2 m steps: the stages at
 * t, t + H/2 and t + H use the fiber's states there (PHYSICS.md 13.3). w: 5 work arrays of 3 count. */
static void rk4_step(mixer *mx, pr_real *X, int count, pr_real *const w[5])
{
    double H = 2 * mx->m * mx->dt;
    int i;
    flow(mx, X, count, w[0]);
    for (i = 0; i < mx->m; i++) fiber_step(mx);
    axpy(w[4], X, H / 2, w[0], count); flow(mx, w[4], count, w[1]);
    axpy(w[4], X, H / 2, w[1], count); flow(mx, w[4], count, w[2]);
    for (i = 0; i < mx->m; i++) fiber_step(mx);
    axpy(w[4], X, H, w[2], count); flow(mx, w[4], count, w[3]);
    for (i = 0; i < 3 * count; i++)
        X[i] = (pr_real)((double)X[i] + H / 6 * ((double)w[0][i] + 2 * (double)w[1][i] + 2 * (double)w[2][i] + (double)w[3][i]));
}

/* a uniform number in [0, 1) from a 64-bit LCG (reproducible on every platform) */
static double uniform(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* The box around the fiber: x in [x0, x1], y and z in [-b, b]. */
typedef struct box { double x0, x1, b; } box;

/* sigma^2: the trace of the covariance of count tracers */
static double spread(const pr_real *X, int count)
{
    double m[3] = {0, 0, 0}, s = 0;
    int i, c;
    for (i = 0; i < count; i++) for (c = 0; c < 3; c++) m[c] += (double)X[3 * i + c] / count;
    for (i = 0; i < count; i++) for (c = 0; c < 3; c++) s += ((double)X[3 * i + c] - m[c]) * ((double)X[3 * i + c] - m[c]);
    return s / count;
}

/* Danckwerts' intensity of segregation of the tracers inside the box (red[i]: the colour) */
static double segregation(const pr_real *X, const unsigned char *red, int count, const box *bx)
{
    static int n[SEG_CELLS * SEG_CELLS * SEG_CELLS], nr[SEG_CELLS * SEG_CELLS * SEG_CELLS];
    int i, c, tot = 0, totr = 0;
    double cbar, s = 0;
    memset(n, 0, sizeof n); memset(nr, 0, sizeof nr);
    for (i = 0; i < count; i++) {
        double u[3] = {((double)X[3 * i] - bx->x0) / (bx->x1 - bx->x0), ((double)X[3 * i + 1] + bx->b) / (2 * bx->b),
                       ((double)X[3 * i + 2] + bx->b) / (2 * bx->b)};
        int k[3], j;
        for (j = 0; j < 3; j++) { if (!(u[j] >= 0 && u[j] < 1)) break; k[j] = (int)(u[j] * SEG_CELLS); }
        if (j < 3) continue; /* outside the box */
        c = (k[0] * SEG_CELLS + k[1]) * SEG_CELLS + k[2];
        n[c]++; nr[c] += red[i]; tot++; totr += red[i];
    }
    if (tot == 0 || totr == 0 || totr == tot) return NAN;
    cbar = (double)totr / tot;
    for (c = 0; c < SEG_CELLS * SEG_CELLS * SEG_CELLS; c++)
        if (n[c]) { double cc = (double)nr[c] / n[c]; s += n[c] * (cc - cbar) * (cc - cbar); }
    return s / (tot * cbar * (1 - cbar));
}

/* The largest singular value of the 3 x 3 matrix F (row-major), by power iteration on F^T F. */
static double largest_singular(const double F[9])
{
    double C[9], v[3] = {1, 0.7, 0.3}, lam = 0;
    int i, j, k, it;
    for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) { C[3 * i + j] = 0; for (k = 0; k < 3; k++) C[3 * i + j] += F[3 * k + i] * F[3 * k + j]; }
    for (it = 0; it < 200; it++) {
        double w[3], nn = 0;
        for (i = 0; i < 3; i++) w[i] = C[3 * i] * v[0] + C[3 * i + 1] * v[1] + C[3 * i + 2] * v[2];
        for (i = 0; i < 3; i++) nn += w[i] * w[i];
        nn = sqrt(nn);
        if (!(nn > 0)) return 0;
        for (i = 0; i < 3; i++) v[i] = w[i] / nn;
        lam = nn;
    }
    return sqrt(lam);
}

/* The fiber's projection (lab axes a, b) in a tracer plot: its n + 1 nodes in mm. */
static void fiber_line(ex_plot *p, const pr_real *mm, int n, int a, int b)
{
    int i;
    fprintf(p->f, "<polyline clip-path=\"url(#c%d)\" fill=\"none\" stroke=\"black\" stroke-width=\"2.5\" points=\"", p->clip);
    for (i = 0; i <= n; i++)
        fprintf(p->f, "%s%.2f,%.2f", i ? " " : "", pixel_x(p, (double)mm[3 * i + a]), pixel_y(p, (double)mm[3 * i + b]));
    fputs("\"/>\n", p->f);
}

/* A snapshot panel: the tracers (mm) in red and blue, and the fiber (fib: n + 1 nodes, mm). */
static void tracer_panel(FILE *svg, double left, double top, const char *title, const pr_real *mm, const unsigned char *red,
                         int count, const pr_real *fib, int n, int a, int b, const box *bx)
{
    static const char *const lab[3] = {"x [mm]", "y [mm]", "z [mm]"};
    ex_plot p;
    int i;
    ex_plot_init(&p, title, lab[a], lab[b]);
    p.equal = 1;
    p.xr[0] = a == 0 ? 1e3 * bx->x0 : -1e3 * bx->b; p.xr[1] = a == 0 ? 1e3 * bx->x1 : 1e3 * bx->b;
    p.yr[0] = -1e3 * bx->b; p.yr[1] = 1e3 * bx->b;
    ex_plot_begin(&p, svg, left, top, a == 0 ? 440 : 300, 300);
    fprintf(svg, "<g clip-path=\"url(#c%d)\">\n", p.clip);
    for (i = 0; i < count; i++)
        fprintf(svg, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.3\" fill=\"%s\"/>\n", pixel_x(&p, (double)mm[3 * i + a]),
                pixel_y(&p, (double)mm[3 * i + b]), red[i] ? "#d62728" : "#1f77b4");
    fputs("</g>\n", svg);
    fiber_line(&p, fib, n, a, b);
    ex_plot_end(&p);
}

/* What one mixer run measured. */
typedef struct mix_result {
    double frequency, period, periods_run, disp, seg, seg0, energy, ftle_max, ftle_mean, planar_z;
    double tracer_dt;   /* [s] the RK4 step, 2 m dt */
    long tracer_steps;  /* taken */
} mix_result;

/* The options of a run. */
typedef struct mix_opts {
    int tracers, blob, steps_per_period, ftle_n, snapshots;
    double periods, t_transient, ftle_periods, wall_z;
    int wall;
    const char *out, *vtk;
} mix_opts;

/* The fiber's frequency after the transient, from a run of the fiber alone (no tracers):
 * t_transient plus 2 s with the motion tracker (the flapping stays planar that long). 0 if it
 * does not move periodically. */
static double measure_frequency(const pr_scene *scene, double t_transient)
{
    pr_scene sc = *scene;
    int err;
    long k, steps = ex_steps(t_transient + 2, (double)sc.dt);
    pr_motion m;
    pr_motion_result r;
    pr_sim *sim = pr_sim_create(&sc, &err);
    ex_check(sim, err, "pr_sim_create");
    ex_check(sim, pr_prestress(sim), "pr_prestress");
    ex_check(sim, pr_motion_init(&m, sim, sc.n / 2, (pr_real)t_transient), "pr_motion_init");
    for (k = 0; k < steps; k++) {
        ex_check(sim, pr_step(sim, sc.dt), "pr_step");
        ex_check(sim, pr_motion_update(&m, sim, NULL), "pr_motion_update");
    }
    ex_check(sim, pr_motion_get(&m, &r), "pr_motion_get");
    pr_sim_destroy(sim);
    return (double)r.frequency;
}

/* The sim pre-stressed and past its transient (the fiber alone), with the power it delivers. */
static void mixer_start(mixer *mx, const pr_scene *sc, const mix_opts *o)
{
    long k, steps = o->t_transient > 0 ? ex_steps(o->t_transient, mx->dt) : 0;
    int err;
    pr_real P;
    mx->sim = pr_sim_create(sc, &err);
    ex_check(mx->sim, err, "pr_sim_create");
    ex_check(mx->sim, pr_prestress(mx->sim), "pr_prestress");
    for (k = 0; k < steps; k++) ex_check(mx->sim, pr_step(mx->sim, sc->dt), "pr_step");
    ex_check(mx->sim, pr_flow_power(mx->sim, &P), "pr_flow_power");
    mx->P = (double)P;
}

/* The box around the fiber now: along it, and 1.25 times its largest radius about X. */
static box fiber_box(const pr_sim *sim)
{
    int i, n = pr_segments(sim);
    pr_real *xyz = ex_alloc(3 * ((size_t)n + 1), sizeof *xyz), far = 0;
    box bx;
    ex_check(sim, pr_nodes(sim, xyz), "pr_nodes");
    for (i = 0; i <= n; i++) {
        pr_real r = PHOTOROD_SQRT(xyz[3 * i + 1] * xyz[3 * i + 1] + xyz[3 * i + 2] * xyz[3 * i + 2]);
        if (r > far) far = r;
    }
    bx.x0 = 0.05 * (double)xyz[3 * n]; bx.x1 = 0.95 * (double)xyz[3 * n]; bx.b = 1.25 * (double)far;
    free(xyz);
    return bx;
}

/* The tracers into X: nb in the box (red[i]: started at y > 0), nbl in the blob (a ball of radius
 * 0.05 b halfway along at y = b/2), and the FTLE grid's nodes on z = 0 with their 6 neighbours at
 * +-fd (7 per node, nf nodes), from a fixed seed. */
static void seed_tracers(pr_real *X, unsigned char *red, int nb, int nbl, int nf, double fd, const mix_opts *o, const box *bx)
{
    unsigned long long seed = 12345;
    double blob_r = 0.05 * bx->b;
    int i, j, k, c;
    for (i = 0; i < nb; i++) {
        double p[3];
        do {
            p[0] = bx->x0 + (bx->x1 - bx->x0) * uniform(&seed);
            p[1] = bx->b * (2 * uniform(&seed) - 1);
            p[2] = bx->b * (2 * uniform(&seed) - 1);
        } while (o->wall && p[2] <= o->wall_z);
        for (c = 0; c < 3; c++) X[3 * i + c] = (pr_real)p[c];
        red[i] = p[1] > 0;
    }
    for (i = 0; i < nbl; i++) { /* uniform in a ball */
        double p[3], r2;
        do { for (c = 0; c < 3; c++) p[c] = 2 * uniform(&seed) - 1; r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2]; } while (r2 > 1);
        X[3 * (nb + i)] = (pr_real)(0.5 * (bx->x0 + bx->x1) + blob_r * p[0]);
        X[3 * (nb + i) + 1] = (pr_real)(0.5 * bx->b + blob_r * p[1]);
        X[3 * (nb + i) + 2] = (pr_real)(blob_r * p[2]);
    }
    for (j = 0; j < nf; j++) { /* node j of the FTLE grid on z = 0 and its 6 neighbours at +-fd */
        int ix = j % o->ftle_n, iy = j / o->ftle_n;
        double p[3] = {bx->x0 + (bx->x1 - bx->x0) * (ix + 0.5) / o->ftle_n, -bx->b + 2 * bx->b * (iy + 0.5) / (o->ftle_n / 2), 0};
        for (k = 0; k < 7; k++)
            for (c = 0; c < 3; c++)
                X[3 * (nb + nbl + 7 * j + k) + c] = (pr_real)(p[c] + (k > 0 && (k - 1) / 2 == c ? ((k - 1) % 2 ? -fd : fd) : 0));
    }
}

/* The FTLE of each of the nf grid nodes after time T, from its 6 neighbours q (7 tracers a node):
 * the flow map's gradient by central differences; their largest and mean into res. */
static void ftle_of_grid(const pr_real *q, int nf, double fd, double T, pr_real *ftle, mix_result *res)
{
    int j, c, k;
    for (j = 0; j < nf; j++, q += 21) {
        double F[9];
        for (c = 0; c < 3; c++)
            for (k = 0; k < 3; k++) F[3 * k + c] = ((double)q[3 * (1 + 2 * c) + k] - (double)q[3 * (2 + 2 * c) + k]) / (2 * fd);
        ftle[j] = (pr_real)(T > 0 ? log(largest_singular(F)) / T : NAN);
        if ((double)ftle[j] > res->ftle_max) res->ftle_max = (double)ftle[j];
        res->ftle_mean += (double)ftle[j] / nf;
    }
}

/* tracers.svg: the box's tracers (mm) and the fiber at three times, XY and YZ */
static void plot_tracers(const char *dir, const char *label, const pr_real *snap, const pr_real *snap_fib, const unsigned char *red,
                         int nb, int n, const double per[3], const box *bx)
{
    FILE *svg = ex_svg_open(dir, "tracers.svg", 3 * 470, 670);
    char title[96];
    int k;
    for (k = 0; k < 3; k++) {
        snprintf(title, sizeof title, "%s: %.3g periods (XY)", label, per[k]);
        tracer_panel(svg, 470 * k, 0, title, snap + 3 * (size_t)nb * k, red, nb, snap_fib + 3 * (n + 1) * k, n, 0, 1, bx);
        snprintf(title, sizeof title, "%.3g periods (YZ, along X)", per[k]);
        tracer_panel(svg, 470 * k + 70, 330, title, snap + 3 * (size_t)nb * k, red, nb, snap_fib + 3 * (n + 1) * k, n, 1, 2, bx);
    }
    ex_svg_text(svg, 20, 660, "red: tracers that started at y > 0, blue: y < 0; black: the fiber at that time");
    ex_svg_close(svg);
}

/* measures.svg: dispersion and segregation against periods (rows values each) */
static void plot_measures(const char *dir, const char *label, int rows, const pr_real *per, const pr_real *disp, const pr_real *seg)
{
    FILE *svg = ex_svg_open(dir, "measures.svg", 860, 620);
    ex_plot p;
    ex_plot_init(&p, "dispersion of the blob: sigma^2(t) / sigma^2(0)", "periods", "ratio");
    ex_plot_range(&p, rows, per, disp, 1);
    ex_plot_begin(&p, svg, 0, 0, 860, 290);
    ex_plot_line(&p, rows, per, disp, 1, NULL);
    ex_plot_end(&p);
    ex_plot_init(&p, "intensity of segregation (Danckwerts), 4 x 4 x 4 cells", "periods", "I");
    ex_plot_range(&p, rows, per, seg, 1);
    p.yr[0] = 0;
    ex_plot_begin(&p, svg, 0, 300, 860, 290);
    ex_plot_line(&p, rows, per, seg, 1, NULL);
    ex_plot_end(&p);
    ex_svg_text(svg, 62, 610, label);
    ex_svg_close(svg);
}

/* ftle.csv and ftle.svg: the map on the grid of o->ftle_n x o->ftle_n / 2 nodes */
static void write_ftle(const char *dir, const char *label, const pr_real *ftle, const mix_opts *o, const box *bx)
{
    FILE *f = ex_open(dir, "ftle.csv", "x,y,ftle_1_s"), *svg;
    int j, nf = o->ftle_n * (o->ftle_n / 2);
    ex_plot p;
    char cap[160];
    double lo = 1e300, hi = -1e300;
    for (j = 0; j < nf; j++) {
        int ix = j % o->ftle_n, iy = j / o->ftle_n;
        fprintf(f, "%.9g,%.9g,%.9g\n", bx->x0 + (bx->x1 - bx->x0) * (ix + 0.5) / o->ftle_n,
                -bx->b + 2 * bx->b * (iy + 0.5) / (o->ftle_n / 2), (double)ftle[j]);
        if ((double)ftle[j] < lo) lo = (double)ftle[j];
        if ((double)ftle[j] > hi) hi = (double)ftle[j];
    }
    ex_close(f);
    svg = ex_svg_open(dir, "ftle.svg", 860, 470);
    ex_plot_init(&p, "finite-time Lyapunov exponent on the plane z = 0", "x [mm]", "y [mm]");
    p.xr[0] = 1e3 * bx->x0; p.xr[1] = 1e3 * bx->x1; p.yr[0] = -1e3 * bx->b; p.yr[1] = 1e3 * bx->b;
    ex_plot_begin(&p, svg, 0, 0, 780, 420);
    ex_plot_grid(&p, o->ftle_n, o->ftle_n / 2, ftle, lo, hi > lo ? hi : lo + 1, "[1/s]");
    ex_plot_end(&p);
    snprintf(cap, sizeof cap, "%s: over %.3g periods from the seeding (%d x %d points)", label, o->ftle_periods, o->ftle_n,
             o->ftle_n / 2);
    ex_svg_text(svg, 62, 455, cap);
    ex_svg_close(svg);
}

/* One mixer: pre-stress, the transient, then the tracers for o->periods periods. */
static mix_result run_mixer(const pr_scene *scene, const mix_opts *o, const char *label)
{
    mix_result res;
    pr_scene sc = *scene;
    mixer mx;
    box bx;
    int i, j, n = sc.n;
    double f = measure_frequency(scene, o->t_transient);
    memset(&res, 0, sizeof res);
    memset(&mx, 0, sizeof mx);
    res.frequency = f;
    if (!(f > 0)) ex_die(3, "%s: the fiber does not move periodically after %g s: nothing to mix", label, o->t_transient);
    res.period = 1 / f;
    mx.dt = (double)sc.dt;
    mx.m = (int)(res.period / (2 * mx.dt * o->steps_per_period) + 0.5);
    if (mx.m < 1) mx.m = 1;
    mx.fo = pr_flow_defaults();
    if (o->wall) { mx.fo.wall = 1; mx.fo.wall_point = pr_v3(0, 0, (pr_real)o->wall_z); mx.fo.wall_normal = pr_v3(0, 0, 1); }
    mixer_start(&mx, &sc, o);
    bx = fiber_box(mx.sim);
    /* the tracers: the box's (coloured by side), the blob's, the FTLE grid's (7 per node) */
    int nb = o->tracers, nbl = o->blob, nf = o->ftle_n > 0 ? o->ftle_n * (o->ftle_n / 2) : 0;
    int total = nb + nbl + 7 * nf, c;
    pr_real *X = ex_alloc(3 * (size_t)total, sizeof *X), *w[5], *snap = NULL, *snap_fib = NULL;
    unsigned char *red = ex_alloc((size_t)nb, 1);
    double fd = 1e-3 * bx.b;
    for (c = 0; c < 5; c++) w[c] = ex_alloc(3 * (size_t)total, sizeof *w[c]);
    seed_tracers(X, red, nb, nbl, nf, fd, o, &bx);
    double sig0 = nbl > 1 ? spread(X + 3 * nb, nbl) : NAN;
    res.seg0 = segregation(X, red, nb, &bx);
    /* the run: tracer steps until o->periods periods; the FTLE tracers until o->ftle_periods */
    double H = 2 * mx.m * mx.dt, t0 = (double)pr_time(mx.sim);
    long nsteps = (long)(o->periods * res.period / H + 0.5), ftle_steps = (long)(o->ftle_periods * res.period / H + 0.5), st;
    int active = total, snaps = o->snapshots ? 3 : 0, done_snaps = 0;
    long snap_at[3] = {0, nsteps / 5, nsteps};
    pr_real *ftle = nf ? ex_alloc((size_t)nf, sizeof *ftle) : NULL;
    FILE *csv = o->out ? ex_open(o->out, "measures.csv", "t,periods,dispersion_ratio,segregation,power_W,energy_J") : NULL;
    pr_real *ser_p = ex_alloc((size_t)nsteps + 1, sizeof *ser_p), *ser_d = ex_alloc((size_t)nsteps + 1, sizeof *ser_d);
    pr_real *ser_s = ex_alloc((size_t)nsteps + 1, sizeof *ser_s);
    double ymax_planar = 0, zmax_planar = 0;
    pr_real *xyz = ex_alloc(3 * ((size_t)n + 1), sizeof *xyz);
    if (snaps) {
        snap = ex_alloc(3 * 3 * (size_t)nb, sizeof *snap);
        snap_fib = ex_alloc(3 * 3 * ((size_t)n + 1), sizeof *snap_fib);
    }
    pr_real *tag = ex_alloc((size_t)(nb + nbl), sizeof *tag); /* 1 red, 0 blue, -1 the blob */
    for (i = 0; i < nb + nbl; i++) tag[i] = (pr_real)(i < nb ? red[i] : -1);
    if (o->vtk) {
        mx.vs = ex_alloc(1, sizeof *mx.vs); vtk_open(mx.vs, o->vtk, mx.sim);
        mx.vc = ex_alloc(1, sizeof *mx.vc); vtk_cloud_open(mx.vc, o->vtk, "tracers");
    }
    if (nsteps < 1) ex_die(2, "--periods %g: less than one tracer step (%g s)", o->periods, H);
    res.tracer_dt = H;
    res.tracer_steps = nsteps;
    for (st = 0; st <= nsteps; st++) {
        double t = (double)pr_time(mx.sim), per = (t - t0) / res.period;
        double disp = nbl > 1 ? spread(X + 3 * nb, nbl) / sig0 : NAN, seg = segregation(X, red, nb, &bx);
        if (csv) fprintf(csv, "%.6f,%.6g,%.9g,%.9g,%.9g,%.9g\n", t, per, disp, seg, mx.P, mx.energy);
        ser_p[st] = (pr_real)per; ser_d[st] = (pr_real)disp; ser_s[st] = (pr_real)seg;
        res.disp = disp; res.seg = seg; res.periods_run = per; res.energy = mx.energy;
        if (mx.vs) { vtk_frame(mx.vs, mx.sim); vtk_cloud_frame(mx.vc, t, X, nb + nbl, tag); }
        {   /* is the fiber planar (the flapping mixer)? */
            ex_check(mx.sim, pr_nodes(mx.sim, xyz), "pr_nodes");
            for (i = 0; i <= n; i++) {
                if (fabs((double)xyz[3 * i + 1]) > ymax_planar) ymax_planar = fabs((double)xyz[3 * i + 1]);
                if (fabs((double)xyz[3 * i + 2]) > zmax_planar) zmax_planar = fabs((double)xyz[3 * i + 2]);
            }
        }
        while (done_snaps < snaps && st == snap_at[done_snaps]) { /* (two may fall on one step) */
            for (i = 0; i < 3 * nb; i++) snap[3 * (size_t)nb * done_snaps + i] = (pr_real)(1e3 * (double)X[i]);
            for (i = 0; i < 3 * (n + 1); i++) snap_fib[3 * (n + 1) * done_snaps + i] = (pr_real)(1e3 * (double)xyz[i]);
            done_snaps++;
        }
        if (nf && st == ftle_steps) {
            ftle_of_grid(X + 3 * (nb + nbl), nf, fd, t - t0, ftle, &res);
            active = nb + nbl; /* the FTLE tracers are done */
        }
        if (st < nsteps) rk4_step(&mx, X, active, w);
    }
    res.planar_z = ymax_planar > 0 ? zmax_planar / ymax_planar : NAN;
    if (csv) ex_close(csv);
    if (mx.vs) { vtk_close(mx.vs); free(mx.vs); vtk_cloud_close(mx.vc); free(mx.vc); }
    free(tag);

    if (o->out && snaps) {
        double per[3];
        for (j = 0; j < 3; j++) per[j] = (double)ser_p[snap_at[j]];
        plot_tracers(o->out, label, snap, snap_fib, red, nb, n, per, &bx);
    }
    if (o->out) plot_measures(o->out, label, (int)nsteps + 1, ser_p, ser_d, ser_s);
    if (o->out && nf) write_ftle(o->out, label, ftle, o, &bx);
    for (c = 0; c < 5; c++) free(w[c]);
    free(X); free(red); free(xyz); free(snap); free(snap_fib); free(ftle); free(ser_p); free(ser_d); free(ser_s);
    pr_sim_destroy(mx.sim);
    return res;
}

/* the summary lines of one mixer, keys with a prefix */
static void put_result(const char *pre, const mix_result *r)
{
    char k[96];
#define PUT(name, v) (snprintf(k, sizeof k, "%s%s", pre, name), ex_put_real(k, v))
    PUT("frequency_hz", r->frequency);
    PUT("periods", r->periods_run);
    PUT("dispersion_ratio", r->disp);
    PUT("segregation_start", r->seg0);
    PUT("segregation_end", r->seg);
    PUT("energy_J", r->energy);
    PUT("mean_power_W", r->periods_run > 0 ? r->energy / (r->periods_run * r->period) : NAN);
    PUT("dispersion_growth_per_period", r->periods_run > 0 ? log(r->disp) / r->periods_run : NAN);
    PUT("segregation_decay_per_period", r->periods_run > 0 ? log(r->seg0 / r->seg) / r->periods_run : NAN);
    PUT("segregation_decay_per_uJ", r->energy > 0 ? log(r->seg0 / r->seg) / (1e6 * r->energy) : NAN);
    PUT("largest_z_over_y", r->planar_z);
#undef PUT
}

int main(int argc, char **argv)
{
    double wall0 = ex_clock();
    pr_scene sc = pr_scene_default(); /* the Fig. 2 whirl; --scene picks another preset first */
    const char *scene_name = "whirl";
    mix_opts o;
    int compare = 0, i;
    memset(&o, 0, sizeof o);
    o.tracers = 1000; o.blob = 200; o.steps_per_period = 50; o.ftle_n = 32; o.snapshots = 1;
    o.periods = 50; o.t_transient = 2; o.ftle_periods = 2; o.wall_z = NAN;
    ex_opt opts[] = {
        {"out", EX_OPT_STR, &o.out, "DIR  write CSV and SVG files into DIR", 0, 0},
        {"vtk", EX_OPT_STR, &o.vtk, "DIR  ParaView time series of the fiber and the tracers over the tracer run", 0, 0},
        {"scene", EX_OPT_STR, &scene_name, "whirl|flap|rect  Fig. 2, Fig. 5B, the Fig. 8 rectangle (whirl)", 0, 0},
        {"tracers", EX_OPT_INT, &o.tracers, "N  tracers in the box (1000)", 2, 1e6},
        {"blob", EX_OPT_INT, &o.blob, "N  tracers in the dispersion blob (200)", 2, 1e6},
        {"periods", EX_OPT_REAL, &o.periods, "P  periods of tracer run after the transient (50)", 0.01, 1e4},
        {"steps_per_period", EX_OPT_INT, &o.steps_per_period, "K  RK4 tracer steps per period (50)", 4, 1e5},
        {"t_transient", EX_OPT_REAL, &o.t_transient, "SECONDS  the fiber alone before the seeding (2)", 0, 1e4},
        {"ftle", EX_OPT_INT, &o.ftle_n, "N  FTLE grid N x N/2 on z = 0, 0 = none (32)", 0, 400},
        {"ftle_periods", EX_OPT_REAL, &o.ftle_periods, "P  the FTLE's time, in periods (2)", 0.01, 1e3},
        {"wall_z", EX_OPT_REAL, &o.wall_z, "Z  a no-slip plane z = Z [m] under the fiber (none)", -1, 1},
        {"compare", EX_OPT_INT, &compare, "0|1  the three mixers over 4 periods each, compare.csv (0)", 0, 1},
        {NULL, 0, NULL, NULL, 0, 0}};
    /* the preset first, so that scene keys on the command line change it */
    for (i = 1; i + 1 < argc; i++) if (strcmp(argv[i], "--scene") == 0) preset(&sc, argv[i + 1]);
    ex_parse(argc, argv, &sc, opts, "The fiber as a micromixer: the flow it drives, tracers in it, how well they mix.");
    ex_refuse_rtol(&sc);
    o.wall = o.wall_z == o.wall_z;
    if (o.ftle_n % 2) ex_die(2, "--ftle %d: use an even number", o.ftle_n);
    if (o.ftle_n && o.ftle_periods > o.periods) ex_die(2, "--ftle_periods %g: more than --periods %g", o.ftle_periods, o.periods);
    if (o.out) ex_mkdir(o.out);
    if (o.vtk) ex_mkdir(o.vtk);
    ex_put_int("n", sc.n);
    ex_put_real("dt", (double)sc.dt);
    ex_put_real("t_transient", o.t_transient);
    ex_put_int("tracers", o.tracers);
    ex_put_int("blob_tracers", o.blob);
    ex_put_real("wall_z", o.wall ? o.wall_z : NAN);
    /* a random mixture's segregation on the grid is about cells / tracers (binomial noise): */
    ex_put_real("segregation_random", (double)(SEG_CELLS * SEG_CELLS * SEG_CELLS) / o.tracers); /* the floor */
    if (!compare) {
        mix_result r = run_mixer(&sc, &o, scene_name);
        ex_put_str("scene", scene_name);
        ex_put_real("tracer_dt_s", r.tracer_dt);
        ex_put_int("tracer_steps", r.tracer_steps);
        put_result("", &r);
        ex_put_real("ftle_max_1_s", o.ftle_n ? r.ftle_max : NAN);
        ex_put_real("ftle_mean_1_s", o.ftle_n ? r.ftle_mean : NAN);
    } else {
        static const char *const names[3] = {"whirl", "flap", "rect"};
        static const double transient[3] = {2, 0.5, 2}; /* the flapping leaves its plane after ~2.6 s */
        FILE *csv = o.out ? ex_open(o.out, "compare.csv",
                                    "mixer,frequency_hz,periods,dispersion_ratio,segregation_start,segregation_end,energy_J,"
                                    "mean_power_W,dispersion_growth_per_period,segregation_decay_per_period,"
                                    "segregation_decay_per_uJ,largest_z_over_y") : NULL;
        mix_opts oc = o;
        int k;
        oc.periods = 4; oc.ftle_n = 0; oc.snapshots = 0; oc.out = NULL; oc.vtk = NULL;
        for (k = 0; k < 3; k++) {
            pr_scene s2 = pr_scene_default();
            char pre[16];
            mix_result r;
            s2.n = sc.n; s2.dt = sc.dt;
            preset(&s2, names[k]);
            oc.t_transient = transient[k];
            r = run_mixer(&s2, &oc, names[k]);
            snprintf(pre, sizeof pre, "%s_", names[k]);
            put_result(pre, &r);
            if (csv)
                fprintf(csv, "%s,%.6g,%.4g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3g\n", names[k], r.frequency, r.periods_run,
                        r.disp, r.seg0, r.seg, r.energy, r.energy / (r.periods_run * r.period), log(r.disp) / r.periods_run,
                        log(r.seg0 / r.seg) / r.periods_run, log(r.seg0 / r.seg) / (1e6 * r.energy), r.planar_z);
        }
        if (csv) ex_close(csv);
    }
    if (o.out) ex_put_str("out", o.out);
    ex_put_real("wall_s", ex_clock() - wall0);
    ex_done();
    return 0;
}
