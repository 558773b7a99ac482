/* ---- photomechanics: light, cis kinetics, splitting, the seed's scenes ---- */

static pr_sim *tp_make(pr_scene *sc, int prestress)
{
    int err = 0;
    pr_sim *s = pr_sim_create(sc, &err);
    CHECK(s != 0 && err == PR_OK);
    if (s && prestress) CHECK(pr_prestress(s) == PR_OK);
    return s;
}

/* run a scene to t_end with a motion tracker; returns the result */
static pr_motion_result tp_run(pr_scene sc, double t_transient)
{
    pr_motion m;
    pr_motion_result r;
    pr_sim *s = tp_make(&sc, 1);
    long k, steps = (long)(sc.t_end / sc.dt + 0.5);
    memset(&r, 0, sizeof r);
    if (!s) return r;
    pr_motion_init(&m, s, -1, (pr_real)t_transient);
    pr_motion_update(&m, s, 0);
    for (k = 0; k < steps; k++) {
        if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
        pr_motion_update(&m, s, 0);
    }
    pr_motion_get(&m, &r);
    pr_sim_destroy(s);
    return r;
}

/* A straight rod between clamps (Lb = 1) lit across its axis, PHYSICS.md
 * section 10: kappa0 = gamma Lambda (1 - exp(-t/tau)) exactly at every joint,
 * the rod stays straight and the clamps carry the moment E I gamma Lambda. */
static void tp_straight_lit(int model)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 *k0, M0, ML;
    int j, k, steps;
    double worst = 0, g2, EI, lam = 300;
    sc.Lb = 1; sc.phi = 0; sc.psi1 = PHOTOROD_PI / 2; sc.psi2 = 0; sc.intensity = (pr_real)lam;
    sc.light_model = model; sc.n = 16;
    s = tp_make(&sc, 1);
    if (!s) return;
    pr_photo_gamma(s, 0, 0);
    g2 = (double)s->gamma2;
    EI = (double)s->B[1];
    k0 = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(sc.n + 1));
    steps = 250; /* 5 tau in steps of tau / 50 */
    for (k = 0; k < steps; k++) {
        double t, want;
        if (pr_step(s, sc.tau / 50) != PR_OK) { CHECK(0); break; }
        t = (double)pr_time(s);
        /* light along +Y = +d1: Lambda1 = Lambda, kappa0_2 = -gamma2 Lambda1 */
        want = -g2 * lam * (1 - exp(-t / (double)sc.tau));
        pr_curvatures(s, 0, k0);
        for (j = 0; j <= sc.n; j++) {
            double e = fabs((double)k0[j].y - want) + fabs((double)k0[j].x) + fabs((double)k0[j].z);
            if (e / (g2 * lam) > worst) worst = e / (g2 * lam);
        }
        if (k == 49) /* t = tau: 1 - 1/e of the way */
            CHECK_REL(k0[sc.n / 2].y, -g2 * lam * (1 - exp(-1.0)), TOL(1e-9, 1e-5));
    }
    pr_end_reactions(s, 0, &M0, 0, &ML);
    printf("  straight rod lit across (%s): max |kappa0 - gamma Lambda (1 - e^-t/tau)| / gamma Lambda = %.2e; "
           "clamp moment %.6e vs E I gamma Lambda (1 - e^-5) = %.6e N m\n",
           model == PR_LIGHT_FULL ? "full" : "reduced", worst, (double)pr_v3_norm(M0), EI * g2 * lam * (1 - exp(-5.0)));
    CHECK_NEAR(worst, 0, TOL(1e-6, 1e-5));
    CHECK_REL(pr_v3_norm(M0), EI * g2 * lam * (1 - exp(-5.0)), TOL(1e-6, 1e-4));
    CHECK_REL(pr_v3_norm(ML), EI * g2 * lam * (1 - exp(-5.0)), TOL(1e-6, 1e-4));
    CHECK_NEAR(pr_v3_norm(pr_v3_add(M0, ML)), 0, TOL(1e-9, 1e-4) * EI * g2 * lam); /* equal and opposite */
    CHECK_NEAR(hypot((double)s->x[sc.n / 2].y, (double)s->x[sc.n / 2].z) / (double)sc.L, 0, TOL(1e-10, 1e-5));
    free(k0);
    pr_sim_destroy(s);
}
static void test_photo_straight_rod_relaxes_to_gamma_lambda(void)
{
    tp_straight_lit(PR_LIGHT_REDUCED);
    tp_straight_lit(PR_LIGHT_FULL);
}

/* Light along the axis (psi1 = 0) bends nothing; no light leaves the
 * pre-stressed shape as it was. */
static void test_photo_axial_light_and_darkness_change_nothing(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_real *x0, *x1;
    pr_vec3 *k0;
    int i, k;
    double moved = 0, kmax = 0;
    sc.Lb = 1; sc.phi = 0; sc.psi1 = 0; sc.n = 16;
    s = tp_make(&sc, 1);
    if (!s) return;
    k0 = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(sc.n + 1));
    for (k = 0; k < 50; k++) CHECK(pr_step(s, PHOTOROD_R(1e-2)) == PR_OK);
    pr_curvatures(s, 0, k0);
    for (i = 0; i <= sc.n; i++) if (pr_v3_norm(k0[i]) > kmax) kmax = (double)pr_v3_norm(k0[i]);
    CHECK_NEAR(kmax, 0, 1e-30);
    pr_sim_destroy(s);
    free(k0);
    /* darkness: the default pre-stressed fiber, intensity 0, 200 steps */
    sc = pr_scene_default();
    sc.intensity = 0;
    s = tp_make(&sc, 1);
    if (!s) return;
    x0 = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(sc.n + 1));
    x1 = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(sc.n + 1));
    pr_nodes(s, x0);
    for (k = 0; k < 200; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
    pr_nodes(s, x1);
    for (i = 0; i < 3 * (sc.n + 1); i++)
        if (fabs((double)x1[i] - (double)x0[i]) > moved) moved = fabs((double)x1[i] - (double)x0[i]);
    printf("  no light, 200 steps: largest node displacement %.2e L\n", moved / (double)sc.L);
    CHECK_NEAR(moved / (double)sc.L, 0, TOL(1e-12, 1e-6));
    free(x0); free(x1);
    pr_sim_destroy(s);
}

/* The time profile and the spot: nothing before the light switches on,
 * nothing outside the spot, the ramp scales the drive. */
static void test_photo_time_profile_and_spot(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 *k0;
    int j, k;
    sc.Lb = 1; sc.phi = 0; sc.psi1 = PHOTOROD_PI / 2; sc.psi2 = 0; sc.n = 20;
    sc.light_t_on = PHOTOROD_R(0.05); sc.spot_center = PHOTOROD_R(0.25); sc.spot_width = PHOTOROD_R(0.2);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(0.04), PHOTOROD_R(0.25) * sc.L), 0, 0);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(0.06), PHOTOROD_R(0.25) * sc.L), 1, 0);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(0.06), PHOTOROD_R(0.5) * sc.L), 0, 0);
    sc.light_ramp = PHOTOROD_R(0.1);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(0.1), PHOTOROD_R(0.25) * sc.L), 0.5, TOL(1e-12, 1e-6));
    sc.light_ramp = 0; sc.pulse_period = PHOTOROD_R(0.1); sc.pulse_duty = PHOTOROD_R(0.3);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(0.07), PHOTOROD_R(0.25) * sc.L), 1, 0);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(0.09), PHOTOROD_R(0.25) * sc.L), 0, 0);
    sc.pulse_period = 0;
    /* a cantilever (a taut rod between clamps could not bend locally) */
    sc.bc = PR_BC_CLAMPED_FREE;
    s = tp_make(&sc, 0);
    if (!s) return;
    k0 = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(sc.n + 1));
    for (k = 0; k < 4; k++) CHECK(pr_step(s, PHOTOROD_R(0.01)) == PR_OK);
    pr_curvatures(s, 0, k0);
    for (j = 0; j <= sc.n; j++) CHECK_NEAR(pr_v3_norm(k0[j]), 0, 1e-30); /* t = 0.04 < t_on */
    for (k = 0; k < 10; k++) CHECK(pr_step(s, PHOTOROD_R(0.01)) == PR_OK);
    pr_curvatures(s, 0, k0);
    CHECK(pr_v3_norm(k0[5]) > 1);                      /* s = 0.25 L, inside */
    CHECK_NEAR(pr_v3_norm(k0[10]), 0, 1e-30);          /* s = 0.5 L, outside */
    CHECK_NEAR(pr_v3_norm(k0[19]), 0, 1e-30);
    free(k0);
    pr_sim_destroy(s);
}

/* The full cis-density model with the linear law is the reduced model
 * (PHYSICS.md section 4): on the Fig. 2 scene over 0.5 s, kappa0 and the
 * shape agree to 1e-6 relative. */
static void test_photo_full_linear_matches_reduced(void)
{
    pr_scene sr = pr_scene_default(), sf;
    pr_sim *a, *b;
    pr_vec3 *ka, *kb;
    int j, k;
    double dk = 0, kmax = 0, dx = 0, xmax = 0;
    sf = sr;
    sf.light_model = PR_LIGHT_FULL; sf.kinetics = PR_KINETICS_LINEAR;
    a = tp_make(&sr, 1); b = tp_make(&sf, 1);
    if (!a || !b) return;
    printf("  full model: %d quadrature points per joint\n", pr_cis_points(b));
    for (k = 0; k < 500; k++) {
        CHECK(pr_step(a, sr.dt) == PR_OK);
        CHECK(pr_step(b, sf.dt) == PR_OK);
    }
    ka = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(sr.n + 1));
    kb = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(sr.n + 1));
    pr_curvatures(a, 0, ka); pr_curvatures(b, 0, kb);
    for (j = 0; j <= sr.n; j++) {
        if ((double)pr_v3_norm(pr_v3_sub(ka[j], kb[j])) > dk) dk = (double)pr_v3_norm(pr_v3_sub(ka[j], kb[j]));
        if ((double)pr_v3_norm(ka[j]) > kmax) kmax = (double)pr_v3_norm(ka[j]);
        if ((double)pr_v3_norm(pr_v3_sub(a->x[j], b->x[j])) > dx) dx = (double)pr_v3_norm(pr_v3_sub(a->x[j], b->x[j]));
        if (hypot((double)a->x[j].y, (double)a->x[j].z) > xmax) xmax = hypot((double)a->x[j].y, (double)a->x[j].z);
    }
    printf("  full vs reduced after 0.5 s: kappa0 %.2e, shape %.2e (relative)\n", dk / kmax, dx / xmax);
    CHECK_NEAR(dk / kmax, 0, TOL(1e-6, 1e-3));
    CHECK_NEAR(dx / xmax, 0, TOL(1e-6, 1e-3));
    free(ka); free(kb);
    pr_sim_destroy(a); pr_sim_destroy(b);
}

/* Seed Fig. 2: after the transient the fiber whirls periodically, the
 * radial distance of the midpoint nearly invariant (within 10%). */
static void test_photo_fig2_whirls(void)
{
    pr_scene sc = pr_scene_default();
    pr_motion_result r;
    sc.t_end = 6;
    r = tp_run(sc, 2.0);
    printf("  Fig. 2 scene: %s, f = %.4f Hz (spread %.1e over %d periods), %.2f turns, radius %.3e..%.3e m\n",
           pr_motion_name(r.motion), (double)r.frequency, (double)r.frequency_spread, r.periods, (double)r.whirl_turns,
           (double)r.radius_min, (double)r.radius_max);
    CHECK(r.motion == PR_MOTION_WHIRLING);
    CHECK(r.periods >= 3);
    CHECK(r.frequency_spread < 0.01 * r.frequency);
    CHECK((r.radius_max - r.radius_min) < 0.1 * r.radius_max);
}

/* Seed Fig. 3B / S3: f(psi1, psi2) = f(180 - psi1, -psi2) with the opposite
 * sense of turning (the two problems are images under a half turn about Y). */
static void test_photo_mirror_light_mirrors_the_whirl(void)
{
    pr_scene a = pr_scene_default(), b;
    pr_motion_result ra, rb;
    a.t_end = 6;
    b = a;
    b.psi1 = PHOTOROD_PI - a.psi1; b.psi2 = -a.psi2;
    ra = tp_run(a, 2.0);
    rb = tp_run(b, 2.0);
    printf("  psi (30, 20): f = %.5f Hz, %.2f turns; psi (150, -20): f = %.5f Hz, %.2f turns\n", (double)ra.frequency,
           (double)ra.whirl_turns, (double)rb.frequency, (double)rb.whirl_turns);
    CHECK(ra.motion == PR_MOTION_WHIRLING && rb.motion == PR_MOTION_WHIRLING);
    CHECK_REL(rb.frequency, ra.frequency, 0.01);
    CHECK(ra.whirl_turns * rb.whirl_turns < 0);
}

/* the largest |z| and |y| of the nodes: planarity of a fiber buckled in XY */
static void tp_planarity(const pr_sim *s, double *zmax, double *ymax)
{
    int i;
    *zmax = *ymax = 0;
    for (i = 0; i <= s->n; i++) {
        if (fabs((double)s->x[i].z) > *zmax) *zmax = fabs((double)s->x[i].z);
        if (fabs((double)s->x[i].y) > *ymax) *ymax = fabs((double)s->x[i].y);
    }
}

/* Seed Fig. 5B (Lb 0.95, phi 0, psi1 0, Lambda 500): the planar fiber flaps,
 * snapping between the up and down states, while it stays planar. FINDING
 * (README): the planar motion is unstable to out-of-plane perturbations in
 * the 3D model: rounding errors in z grow exponentially at a rate that does
 * not change with n or dt (10.7 1/s at n = 32 and n = 64), and after a few
 * seconds the fiber turns about X. The test measures the flapping on the
 * planar part (|z| < 1% |y|) and the growth of z. Seed Fig. 5C (psi1 15,
 * psi2 90) whirls, faster than the flapping. */
static void test_photo_planar_flaps_while_planar_then_whirls(void)
{
    pr_scene sc = pr_scene_default();
    pr_scene sw;
    pr_sim *s;
    pr_motion_result rw;
    double tc[64], zlog[2] = {0, 0}, tz[2] = {0, 0}, f_flap = 0, y_prev, t_lost = -1, rate;
    int nc = 0, k;
    sc.Lb = PHOTOROD_R(0.95); sc.phi = 0; sc.intensity = 500; sc.psi1 = 0; sc.psi2 = PHOTOROD_PI / 2;
    s = tp_make(&sc, 1);
    if (!s) return;
    y_prev = (double)s->x[sc.n / 2].y;
    for (k = 0; k < 3000; k++) {
        double zmax, ymax, y, t0 = (double)pr_time(s);
        if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
        tp_planarity(s, &zmax, &ymax);
        y = (double)s->x[sc.n / 2].y;
        if (zmax > 0.01 * ymax) { t_lost = (double)pr_time(s); break; }
        /* zero crossings of the midpoint's y after the first 0.1 s */
        if (t0 > 0.1 && (y > 0) != (y_prev > 0) && nc < 64) tc[nc++] = t0 + (double)sc.dt * y_prev / (y_prev - y);
        y_prev = y;
        /* two samples of the out-of-plane growth, once it is above rounding */
        if (zmax > TOL(1e-12, 1e-7) * (double)sc.L && zlog[0] == 0) { zlog[0] = log(zmax); tz[0] = (double)pr_time(s); }
        if (zmax > TOL(1e-8, 1e-5) * (double)sc.L && zlog[1] == 0) { zlog[1] = log(zmax); tz[1] = (double)pr_time(s); }
    }
    pr_sim_destroy(s);
    if (nc >= 3) f_flap = (nc - 1) / (2 * (tc[nc - 1] - tc[0]));
    rate = tz[1] > tz[0] ? (zlog[1] - zlog[0]) / (tz[1] - tz[0]) : 0;
    printf("  Fig. 5B: flaps at %.3f Hz (%d half periods while planar); planarity lost at t = %.2f s; "
           "out-of-plane growth rate %.2f 1/s\n", f_flap, nc - 1, t_lost, rate);
    CHECK(nc >= 3);
    CHECK(t_lost > 0);      /* the instability is real and it does happen */
    CHECK(rate > 1);
    sw = sc;
    sw.psi1 = PHOTOROD_R(15) * PHOTOROD__DEG; sw.t_end = 6;
    rw = tp_run(sw, 2.0);
    printf("  Fig. 5C: %s at %.3f Hz (flapping / whirling = %.2f)\n", pr_motion_name(rw.motion), (double)rw.frequency,
           f_flap / (double)rw.frequency);
    CHECK(rw.motion == PR_MOTION_WHIRLING);
    CHECK(f_flap > 0 && f_flap < rw.frequency);
}

/* psi1 = 90 (seed Fig. 3B scene: Lb 0.95, phi 120, Lambda 200, psi2 0): the
 * fiber comes to a photo-stationary state. FINDING (README): that state is
 * unstable to the symmetry-breaking mode (the turn about X a round fiber
 * makes at no cost): |z| of the midpoint grows from rounding at 3.9 1/s
 * (n = 32 and n = 64 agree to 1.4%) and after ~6 s the fiber drifts slowly
 * and irregularly. The test asserts the stationary state at t = 1.5 s and
 * the exponential growth. */
static void test_photo_perpendicular_light_is_stationary_but_unstable(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    double vmax = 0, z1 = 0, z2 = 0, rate;
    int i, k;
    sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.intensity = 200;
    sc.psi1 = PHOTOROD_PI / 2; sc.psi2 = 0;
    s = tp_make(&sc, 1);
    if (!s) return;
    if (TU_IS_FLOAT) {
        /* float leaves the pre-stress asymmetric by ~1e-6 m (1e8 times the
         * rounding of double), so the instability shows within a second and
         * the stationary state is never reached: measure the growth only */
        for (k = 0; k < 500; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
        z1 = fabs((double)s->x[sc.n / 2].z);
        for (k = 0; k < 700; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
        z2 = fabs((double)s->x[sc.n / 2].z);
        rate = log(z2 / z1) / 0.7;
    } else {
        for (k = 0; k < 1500; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
        for (i = 0; i <= sc.n; i++) if ((double)pr_v3_norm(s->v[i]) > vmax) vmax = (double)pr_v3_norm(s->v[i]);
        printf("  psi1 = 90: largest node speed at t = 1.5 s: %.2e m/s\n", vmax);
        CHECK(vmax < 1e-5); /* whirling at 200 W/m^2 moves nodes at ~1e-2 m/s */
        for (k = 0; k < 1000; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
        z1 = fabs((double)s->x[sc.n / 2].z);
        for (k = 0; k < 1000; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
        z2 = fabs((double)s->x[sc.n / 2].z);
        rate = log(z2 / z1) / 1.0;
    }
    printf("  psi1 = 90: midpoint |z| grows from %.2e m to %.2e m: rate %.2f 1/s\n", z1, z2, rate);
    CHECK(rate > 2 && rate < 6);
    pr_sim_destroy(s);
}

/* Seed Fig. 3A (Lb 0.95, phi 120, psi1 30, psi2 0): f rises with intensity.
 * FINDING (README): no critical intensity appears: f is nearly proportional
 * to Lambda down to 5 W/m^2 (f / Lambda = 0.0063 Hz m^2/W at 5..10 W/m^2,
 * 0.0071 at 100), as a round fiber turns at no elastic cost; the linear fit
 * over 100..300 W/m^2 extrapolates to f = 0 at a few W/m^2 at most. */
static void test_photo_frequency_rises_with_intensity(void)
{
    static const double lam[3] = {100, 200, 300};
    double f[3], slope, icpt;
    int k;
    for (k = 0; k < 3; k++) {
        pr_scene sc = pr_scene_default();
        pr_motion_result r;
        sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG;
        sc.psi2 = 0; sc.intensity = (pr_real)lam[k]; sc.t_end = k == 0 ? 9 : 6;
        r = tp_run(sc, 2.0);
        f[k] = (double)r.frequency;
        CHECK(r.motion == PR_MOTION_WHIRLING);
    }
    slope = (f[2] - f[0]) / (lam[2] - lam[0]);
    icpt = lam[0] - f[0] / slope;
    printf("  Fig. 3A: f = %.4f, %.4f, %.4f Hz at 100, 200, 300 W/m^2; line through the ends meets f = 0 at %.1f W/m^2\n",
           f[0], f[1], f[2], icpt);
    CHECK(f[0] > 0 && f[1] > f[0] && f[2] > f[1]);
    CHECK(icpt < 30); /* no threshold of the size of the intensities used */
}

/* Order of the explicit-implicit splitting with BDF2: the Fig. 2 scene from
 * the pre-stress to t = 0.2 s, node positions against dt / 16: errors fall as
 * dt^2 (the light is extrapolated linearly over each step). Euler: dt^1. */
static void tp_state_at(int stepper, double dt, double t_end, pr_real *xyz)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    long k, steps = (long)(t_end / dt + 0.5);
    sc.stepper = stepper; sc.n = 16;
    s = tp_make(&sc, 1);
    if (!s) return;
    for (k = 0; k < steps; k++) CHECK(pr_step(s, (pr_real)dt) == PR_OK);
    pr_nodes(s, xyz);
    pr_sim_destroy(s);
}
static void test_photo_splitting_order(void)
{
    static const int steppers[2] = {PR_STEPPER_BDF2, PR_STEPPER_EULER};
    pr_real ref[51], x[51];
    int m, k, i;
    for (m = 0; m < 2; m++) {
        double e[3], p1, p2, dt = 4e-3;
        tp_state_at(steppers[m], dt / 16, 0.2, ref);
        for (k = 0; k < 3; k++) {
            tp_state_at(steppers[m], dt / (1 << k), 0.2, x);
            e[k] = 0;
            for (i = 0; i < 51; i++) if (fabs((double)x[i] - (double)ref[i]) > e[k]) e[k] = fabs((double)x[i] - (double)ref[i]);
        }
        p1 = log(e[0] / e[1]) / log(2.0); p2 = log(e[1] / e[2]) / log(2.0);
        printf("  light + mechanics, %s: node error %.2e %.2e %.2e m at dt = 4, 2, 1 ms: orders %.2f %.2f\n",
               m ? "euler" : "bdf2 ", e[0], e[1], e[2], p1, p2);
        if (TU_IS_FLOAT) continue;
        if (m == 0) { CHECK(p1 > 1.8); CHECK(p2 > 1.8); }
        else CHECK(p2 > 0.8 && p2 < 1.3);
    }
}
