/* SPDX-License-Identifier: MIT OR Unlicense */
/* whirl.c - a buckled, twisted fiber whirling under steady light (the seed's Fig. 2).
 *
 * The fiber is pre-stressed (PHYSICS.md section 5): its ends are brought to
 * Lb L apart and the s = L end is twisted by phi, then both are clamped. At
 * t = 0 a steady beam of intensity Lambda is switched on, travelling along
 * e_L = (cos psi1, sin psi1 cos psi2, sin psi1 sin psi2) (section 4). The lit
 * skin contracts, the spontaneous curvature kappa0 follows the light with the
 * cis lifetime tau, the fiber bends, which changes how it is lit ... and
 * after a transient of a few tau the bulge turns steadily about the X axis
 * (the line through the clamps) at an almost fixed distance from it.
 *
 * The tracker pr_motion follows the midpoint: its whirl angle atan2(z, y)
 * about X, unwrapped, and its radial distance sqrt(y^2 + z^2) (section 7);
 * it classifies the motion after t_transient and measures the frequency
 * from whole turns. At the defaults expect motion=whirling, about 1.76 Hz.
 *
 *   build/whirl                                  Fig. 2: Lb 0.9, phi 60, 300 W/m^2, psi1 30, psi2 20
 *   build/whirl --out out/wh                     also write CSV and SVG files into out/wh/
 *   build/whirl --psi1 90 --t_end 8              light across the axis: it comes to rest
 *   build/whirl --eig_every 10 --out out/wh      the lowest eigenvalue every 10 steps (eig.svg)
 *   build/whirl --help                           every parameter
 *
 * Output: key=value lines on stdout. With --out DIR also
 *   series.csv     t, midpoint x y z, whirl angle [rad], elastic and kinetic energy, per step
 *   prestress.csv  s,x,y,z after pre-stress;  shape.csv  s,x,y,z at t_end
 *   cycle.svg      the fiber over one period after t_end in three projections (Fig. 2 B, D-F)
 *   radial.svg     radial distance against s over that period (Fig. 2C)
 *   kappa0.svg     the lab components of kappa0 over s and t (Fig. 2 G-I)
 *   series.svg     the midpoint's y and z, and its whirl angle, against time
 *   eig.svg        with --eig_every K > 0: the lowest eigenvalue against time (Fig. 5E)
 *
 * Stability (--eig_every K, PHYSICS.md section 7, pr_stability in photorod.h): every K steps the
 * lowest eigenvalue of the constrained stiffness, sigma L^2 / (E I), twice: as it is, and with
 * the turn about X excluded; series.csv gains both columns (empty where not evaluated) and the
 * summary their minima after t_transient (min_lowest_eigenvalue, min_lowest_eigenvalue_noturn).
 * A FINDING: whirling is positive only with the turn excluded; the full value dips to about -3
 * once or twice per turn, along the turn itself, which the fiber is driven along. */
#include "common.h"
#include "stability.h"
#include "snapshots.h"

/* ---- plots --------------------------------------------------------------- */

/* series.svg: the midpoint's y and z [mm] against t, and its whirl angle [turns] against t;
 * a dashed line marks the end of the transient. */
static void plot_series(const char *dir, int rows, const pr_real *t, const pr_real *mid_y, const pr_real *mid_z,
                        const pr_real *turns, double t_transient, const char *caption)
{
    FILE *svg = ex_svg_open(dir, "series.svg", 860, 640);
    ex_plot p;
    ex_plot_init(&p, "the midpoint s = L/2", "t [s]", "position [mm]");
    ex_plot_range(&p, rows, t, mid_y, 1);
    ex_plot_range(&p, rows, t, mid_z, 1);
    p.yr[1] += 0.4 * (p.yr[1] - p.yr[0]); /* head room for the legend */
    ex_plot_begin(&p, svg, 0, 0, 860, 300);
    ex_plot_line(&p, rows, t, mid_y, 1, "y");
    ex_plot_line(&p, rows, t, mid_z, 1, "z");
    vertical_marker(&p, t_transient, "end of transient", 0);
    ex_plot_end(&p);

    ex_plot_init(&p, "whirl angle of the midpoint about X, unwrapped", "t [s]", "angle / 2 pi [turns]");
    ex_plot_range(&p, rows, t, turns, 1);
    ex_plot_begin(&p, svg, 0, 300, 860, 300);
    ex_plot_line(&p, rows, t, turns, 1, NULL);
    vertical_marker(&p, t_transient, "end of transient", 0);
    ex_plot_end(&p);
    ex_svg_text(svg, 62, 628, caption);
    ex_svg_close(svg);
}

int main(int argc, char **argv)
{
    double wall0 = ex_clock();

    /* ---- parameters: the scene (SI units) and this example's options ---- */
    pr_scene sc = pr_scene_default(); /* Fig. 2: Lb 0.9, phi 60 deg, 300 W/m^2, psi1 30 deg, psi2 20 deg,
                                         a circular fiber D 15 um, L 15 mm in water */
    sc.t_end = PHOTOROD_R(6);         /* [s] it whirls within a second; t_end/3 leaves ~7 turns to measure */
    const char *out = NULL;           /* --out DIR: where to write the files; none by default */
    double t_transient = -1;          /* [s] the tracker ignores what happens before; -1 = t_end / 3 */
    int K = 12;                       /* [-] snapshots over one period in cycle.svg and radial.svg */
    int eig_every = 0;                /* [steps] lowest eigenvalue every this many steps; 0 = off */
    ex_opt opts[] = {
        {"out", EX_OPT_STR, &out, "DIR  write CSV and SVG files into DIR", 0, 0},
        {"t_transient", EX_OPT_REAL, &t_transient, "SECONDS  measure the motion after this time (t_end/3)", 0, 1e6},
        {"snapshots", EX_OPT_INT, &K, "K  snapshots over one period in the plots (12)", 1, MAX_SNAPSHOTS},
        {"eig_every", EX_OPT_INT, &eig_every, "K  lowest eigenvalue of the stiffness every K steps, 0 = off (0)", 0, 1e9},
        {NULL, 0, NULL, NULL, 0, 0}};
    ex_parse(argc, argv, &sc, opts,
             "Light a buckled, twisted, clamped fiber and measure its whirling (the seed's Fig. 2).");
    if (t_transient < 0) t_transient = (double)sc.t_end / 3;
    else if (t_transient > (double)sc.t_end) /* given, and nonsense */
        ex_die(2, "--t_transient %g: after --t_end %g, nothing would be measured", t_transient, (double)sc.t_end);
    sampling sp = sampling_plan(&sc);             /* the steps the series and kappa0 maps keep (exits 2 if
                                                     more than EX_MAX_STEPS) */
    if (out) ex_mkdir(out); /* now, so that a bad directory fails before the run */

    int n = sc.n, mid = n / 2;                    /* [-] segments; the tracked node */
    double L = sc.L, dt = sc.dt;                  /* [m] length, [s] time step */
    long nsteps = sp.nsteps, row_every = sp.row_every, col_every = sp.col_every;
    int rows_max = sp.rows_max, cols_max = sp.cols_max;

    /* ---- pre-stress: buckle to Lb, twist by phi, clamp ---- */
    int err, i, c;
    if (eig_every > 0) sc.stability = 1; /* the analysis' memory, only when asked for */
    pr_sim *sim = pr_sim_create(&sc, &err);
    ex_check(sim, err, "pr_sim_create");
    ex_check(sim, pr_prestress(sim), "pr_prestress");

    pr_real *xyz = ex_alloc(3 * (size_t)(n + 1), sizeof *xyz); /* [m] node positions x0 y0 z0 x1 ... */
    pr_quat *q = ex_alloc((size_t)n, sizeof *q);                /* segment frames */
    pr_vec3 *k0 = ex_alloc((size_t)n + 1, sizeof *k0);          /* [1/m] kappa0, body components */
    pr_vec3 *k0lab = ex_alloc((size_t)n + 1, sizeof *k0lab);    /* [1/m] kappa0, lab components */
    ex_check(sim, pr_nodes(sim, xyz), "pr_nodes");
    if (out) write_centerline(out, "prestress.csv", xyz, n, L);

    /* what we keep for the plots: the midpoint series and the kappa0 maps */
    pr_real *ser_t = ex_alloc((size_t)rows_max, sizeof *ser_t);     /* [s] */
    pr_real *ser_y = ex_alloc((size_t)rows_max, sizeof *ser_y);     /* [mm] */
    pr_real *ser_z = ex_alloc((size_t)rows_max, sizeof *ser_z);     /* [mm] */
    pr_real *ser_turns = ex_alloc((size_t)rows_max, sizeof *ser_turns); /* [turns] */
    pr_real *map[3];                                                /* [1/m] map[c][j cols_max + i] */
    for (c = 0; c < 3; c++) map[c] = ex_alloc((size_t)cols_max * (size_t)(n + 1), sizeof *map[c]);
    int rows = 0, cols = 0;
    FILE *csv = out ? ex_open(out, "series.csv", "t,mid_x,mid_y,mid_z,whirl_angle,elastic_J,kinetic_J" EX_EIG_CSV_HEADER)
                    : NULL;
    ex_eig eig; /* the lowest eigenvalue every eig_every steps (stability.h) */
    ex_eig_init(&eig, eig_every, t_transient, nsteps);

    /* ---- the time loop: steady light from t = 0, the tracker fed after every step ---- */
    pr_motion m;
    ex_check(sim, pr_motion_init(&m, sim, mid, (pr_real)t_transient), "pr_motion_init");
    long step;
    for (step = 0; step <= nsteps; step++) {
        if (step > 0) ex_check(sim, pr_step(sim, sc.dt), "pr_step");
        ex_check(sim, pr_motion_update(&m, sim, NULL), "pr_motion_update");
        ex_eig_step(&eig, sim, step);
        if (step % row_every == 0 || step == nsteps) { /* a row of the series */
            pr_real elastic, kin_t, kin_r;
            double t = (double)pr_time(sim);
            ex_check(sim, pr_nodes(sim, xyz), "pr_nodes");
            ex_check(sim, pr_energies(sim, &elastic, &kin_t, &kin_r), "pr_energies");
            if (csv) {
                fprintf(csv, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", t, (double)xyz[3 * mid], (double)xyz[3 * mid + 1],
                        (double)xyz[3 * mid + 2], (double)m.angle, (double)elastic, (double)kin_t + (double)kin_r);
                ex_eig_csv(csv, &eig, step);
                fputc('\n', csv);
            }
            if (rows < rows_max) {
                ser_t[rows] = (pr_real)t;
                ser_y[rows] = xyz[3 * mid + 1] * PHOTOROD_R(1e3);
                ser_z[rows] = xyz[3 * mid + 2] * PHOTOROD_R(1e3);
                ser_turns[rows] = (pr_real)((double)m.angle / (2 * EX_PI));
                rows++;
            }
        }
        if (step % col_every == 0 && cols < cols_max) /* a column of the kappa0 maps */
            kappa0_column(sim, q, k0, k0lab, map, cols_max, cols++);
    }
    if (csv) ex_close(csv);

    /* ---- what the tracker saw, and the state at t_end ---- */
    pr_motion_result res = {0};
    pr_stats st = {0};
    ex_check(sim, pr_motion_get(&m, &res), "pr_motion_get");
    ex_check(sim, pr_get_stats(sim, &st), "pr_get_stats");
    long newton_iters = st.total_newton; /* of the pre-stress and the main run */
    ex_check(sim, pr_nodes(sim, xyz), "pr_nodes");
    if (out) write_centerline(out, "shape.csv", xyz, n, L);
    double max_radius = node_radius(xyz, farthest_node(xyz, n)); /* [m] at t_end, any node */
    double t_main = (double)pr_time(sim);

    /* ---- one more period for the pictures: K snapshots evenly over 1/f ---- */
    double period = res.frequency > 0 ? 1 / (double)res.frequency : 0; /* [s] */
    int nsnap = 1;                                                      /* snapshot 0: the state at t_end */
    pr_real *snap = ex_alloc((size_t)K * 3 * (size_t)(n + 1), sizeof *snap);   /* [mm] */
    pr_real *snap_r = ex_alloc((size_t)K * (size_t)(n + 1), sizeof *snap_r);   /* [mm] radial distance */
    take_snapshot(sim, xyz, snap, snap_r, 0);
    long cycle_steps = out && period > 0 ? ex_count(period / dt) : -1; /* -1: beyond EX_MAX_STEPS */
    if (out && period > 0 && period <= 4 * (double)sc.t_end && cycle_steps >= 0) { /* (not a crawl that would take for ever) */
        long done = 0;
        int k;
        for (k = 1; k < K; k++) {
            long target = (long)((double)k * (double)cycle_steps / K + 0.5); /* <= cycle_steps */
            for (; done < target; done++) ex_check(sim, pr_step(sim, sc.dt), "pr_step (cycle)");
            take_snapshot(sim, xyz, snap, snap_r, k);
        }
        nsnap = K;
    }
    for (i = 0; i < nsnap * (n + 1); i++) snap_r[i] *= PHOTOROD_R(1e3);

    /* ---- summary ---- */
    ex_put_int("n", n);
    ex_put_real("dt", dt);
    ex_put_real("t_end", (double)sc.t_end);
    ex_put_real("Lb", (double)sc.Lb);
    ex_put_real("phi_deg", (double)sc.phi / EX_DEG);
    ex_put_real("intensity_W_m2", (double)sc.intensity);
    ex_put_real("psi1_deg", (double)sc.psi1 / EX_DEG);
    ex_put_real("psi2_deg", (double)sc.psi2 / EX_DEG);
    ex_put_real("t_transient", t_transient);
    ex_put_str("motion", pr_motion_name(res.motion));
    ex_put_real("frequency_hz", (double)res.frequency);
    ex_put_real("frequency_spread_hz", (double)res.frequency_spread);
    ex_put_int("periods", res.periods);
    ex_put_real("whirl_turns", (double)res.whirl_turns);    /* + : right-handed about +X */
    ex_put_real("max_radius_m", max_radius);                /* largest node distance from X at t_end */
    put_radii(&res);                                        /* after the transient */
    ex_put_real("speed_end_m_s", (double)res.speed_end);
    ex_put_int("steps", nsteps);
    ex_put_int("newton_iters", newton_iters);
    ex_eig_put(&eig);

    /* ---- pictures ---- */
    if (out) {
        char line1[160], line2[160], line3[160], line4[160], first[32], last[32];
        const char *caption[4];
        pr_real *s_mm = ex_alloc((size_t)n + 1, sizeof *s_mm);
        for (i = 0; i <= n; i++) s_mm[i] = (pr_real)(1e3 * L * i / n);
        scene_captions(&sc, line1, line3, line4);
        caption[0] = line3; caption[1] = line4; caption[2] = pr_motion_name(res.motion); caption[3] = line2;
        if (nsnap > 1) {
            snprintf(line2, sizeof line2, "f = %.4g Hz: %d snapshots over one period", (double)res.frequency, nsnap);
            snprintf(first, sizeof first, "t=%.3g s", t_main);
            snprintf(last, sizeof last, "+%.3g s", period * (nsnap - 1) / nsnap);
        } else {
            snprintf(line2, sizeof line2, "no period measured: the shape at t_end only");
            snprintf(first, sizeof first, "t=%.3g s", t_main);
            snprintf(last, sizeof last, " ");
        }
        plot_cycle(out, snap, nsnap, n, caption, first, last);
        plot_radial(out, s_mm, snap_r, nsnap, n, line1, first, last);
        plot_kappa0(out, map, cols, n, t_main, 1e3 * L, line1);
        plot_series(out, rows, ser_t, ser_y, ser_z, ser_turns, t_transient, line1);
        ex_eig_plot(out, &eig, line1);
        free(s_mm);
        ex_put_str("out", out);
    }

    for (c = 0; c < 3; c++) free(map[c]);
    free(ser_t); free(ser_y); free(ser_z); free(ser_turns);
    ex_eig_free(&eig);
    free(snap); free(snap_r); free(xyz); free(q); free(k0); free(k0lab);
    pr_sim_destroy(sim);
    ex_put_real("wall_s", ex_clock() - wall0);
    ex_done(); /* exit 3 if the summary did not reach stdout */
    return 0;
}
