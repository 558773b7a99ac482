/* SPDX-License-Identifier: MIT OR Unlicense */
/* buckle.c - pre-stress only: buckle a clamped fiber and twist it.
 *
 * The fiber starts straight along +X. Its s = L end is moved toward the s = 0
 * end until the end-to-end distance is Lb L and turned about +X by phi, then
 * both ends are clamped (PHYSICS.md section 5). No light, no time stepping.
 * We report the force and torque the clamp at s = L needs to hold the fiber,
 * and compare the force with the clamped-clamped Euler load 4 pi^2 E I / L^2,
 * which it approaches as Lb -> 1.
 *
 *   build/buckle                                   the default scene: Lb 0.9, phi 60 deg
 *   build/buckle --Lb 0.95 --phi 120 --out out/bk  also write the shape to out/bk/
 *   build/buckle --help                            every parameter
 *
 * Output: key=value lines on stdout; with --out DIR also DIR/prestress.csv
 * (s,x,y,z of every node, metres) and DIR/prestress.svg (three projections). */
#include "common.h"

/* One projection of the centerline: lab axes a and b (0 = X, 1 = Y, 2 = Z) of the node
 * positions in mm, with the ends and the midpoint marked. */
static void projection(FILE *svg, double left, double top, double width, double height,
                       const char *title, const pr_real *mm, int n, int a, int b)
{
    static const char *const axis_label[3] = {"x [mm]", "y [mm]", "z [mm]"};
    pr_real marks[9]; /* nodes 0, n/2, n */
    int k, node[3];
    ex_plot p;
    node[0] = 0; node[1] = n / 2; node[2] = n;
    for (k = 0; k < 9; k++) marks[k] = mm[3 * node[k / 3] + k % 3];

    ex_plot_init(&p, title, axis_label[a], axis_label[b]);
    p.equal = 1; /* a shape: the same scale on both axes */
    ex_plot_range(&p, n + 1, mm + a, mm + b, 3);
    ex_plot_begin(&p, svg, left, top, width, height);
    ex_plot_line(&p, n + 1, mm + a, mm + b, 3, "centerline");
    ex_plot_dots(&p, 3, marks + a, marks + b, 3, "s = 0, L/2, L");
    ex_plot_end(&p);
}

int main(int argc, char **argv)
{
    double t0 = ex_clock();

    /* ---- parameters: the scene (SI units) and this example's one option ---- */
    pr_scene sc = pr_scene_default();
    const char *out = NULL; /* --out DIR: where to write the files; none by default */
    ex_opt opts[] = {
        {"out", EX_OPT_STR, &out, "DIR  write prestress.csv and prestress.svg into DIR", 0, 0},
        {NULL, 0, NULL, NULL, 0, 0}};
    ex_parse(argc, argv, &sc, opts,
             "Pre-stress a clamped fiber to end-to-end distance Lb L and twist phi; print the end reactions.");
    if (out) ex_mkdir(out); /* now, so that a bad directory fails before the run */

    int n = sc.n;        /* [-] segments; nodes 0..n at s = i L / n */
    double L = sc.L;     /* [m] fiber length */

    /* ---- the run: one quasi-static continuation from straight ---- */
    int err;
    pr_sim *sim = pr_sim_create(&sc, &err);
    ex_check(sim, err, "pr_sim_create");
    pr_vec3 B = {0, 0, 0}; /* [N m^2] bending stiffnesses E I1, E I2 and twist G J of the section */
    ex_check(sim, pr_sim_section(sim, NULL, NULL, &B), "pr_sim_section");
    double EI = B.x < B.y ? B.x : B.y; /* it buckles about its weaker axis */
    double euler_load = 4 * EX_PI * EX_PI * EI / (L * L); /* [N] clamped-clamped Euler load */
    ex_check(sim, pr_prestress(sim), "pr_prestress");

    /* ---- results ---- */
    pr_real *xyz = ex_alloc(3 * (size_t)(n + 1), sizeof *xyz); /* [m] x0 y0 z0 x1 ... */
    pr_vec3 FL, ML;   /* [N], [N m] force and moment the clamp at s = L applies to the fiber */
    pr_real elastic;  /* [J] bending + twist energy stored by the pre-stress */
    pr_stats st = {0};
    ex_check(sim, pr_nodes(sim, xyz), "pr_nodes");
    ex_check(sim, pr_end_reactions(sim, NULL, NULL, &FL, &ML), "pr_end_reactions");
    ex_check(sim, pr_energies(sim, &elastic, NULL, NULL), "pr_energies");
    ex_check(sim, pr_get_stats(sim, &st), "pr_get_stats");

    /* In compression the fiber pushes the clamp toward +X, so the clamp pushes back along -X. */
    double end_force = -(double)FL.x; /* [N] compressive end force */
    double max_radius = 0;            /* [m] largest distance of a node from the X axis */
    int i;
    for (i = 0; i <= n; i++) {
        double r = sqrt((double)xyz[3 * i + 1] * xyz[3 * i + 1] + (double)xyz[3 * i + 2] * xyz[3 * i + 2]);
        if (r > max_radius) max_radius = r;
    }

    ex_put_int("n", n);
    ex_put_real("L_m", L);
    ex_put_real("Lb", sc.Lb);
    ex_put_real("phi_deg", sc.phi / EX_DEG);
    ex_put_str("section", sc.section == PR_SECTION_CIRCLE ? "circle" : sc.section == PR_SECTION_SQUARE ? "square" : "rect");
    ex_put_real("end_force_N", end_force);
    ex_put_real("end_torque_Nm", ML.x);
    ex_put_real("euler_load_N", euler_load);
    ex_put_real("force_over_euler", end_force / euler_load);
    ex_put_real("max_radius_m", max_radius);
    ex_put_real("elastic_energy_J", elastic);
    ex_put_int("newton_iters", st.total_newton);

    /* ---- files ---- */
    if (out) {
        FILE *csv, *svg;
        char caption[128];
        pr_real *mm = ex_alloc(3 * (size_t)(n + 1), sizeof *mm); /* node positions in mm, for the plots */
        csv = ex_open(out, "prestress.csv", "s,x,y,z");
        for (i = 0; i <= n; i++)
            fprintf(csv, "%.9g,%.9g,%.9g,%.9g\n", L * i / n, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        ex_close(csv);

        for (i = 0; i < 3 * (n + 1); i++) mm[i] = xyz[i] * PHOTOROD_R(1e3);
        svg = ex_svg_open(out, "prestress.svg", 980, 620);
        projection(svg, 0, 0, 640, 310, "top view (XY)", mm, n, 0, 1);
        projection(svg, 0, 310, 640, 310, "side view (XZ)", mm, n, 0, 2);
        projection(svg, 640, 0, 340, 310, "end view (YZ, along X)", mm, n, 1, 2);
        snprintf(caption, sizeof caption, "pre-stress: Lb = %g, phi = %g deg, n = %d", (double)sc.Lb, sc.phi / EX_DEG, n);
        ex_svg_text(svg, 670, 360, caption);
        snprintf(caption, sizeof caption, "end force %.4g N = %.4g x Euler load", end_force, end_force / euler_load);
        ex_svg_text(svg, 670, 380, caption);
        ex_svg_close(svg);
        free(mm);
        ex_put_str("out", out);
    }

    free(xyz);
    pr_sim_destroy(sim);
    ex_put_real("wall_s", ex_clock() - t0);
    ex_done(); /* exit 3 if the summary did not reach stdout */
    return 0;
}
