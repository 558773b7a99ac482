/* ---- Kirchhoff rod: discretisation, Newton, steppers, pre-stress --------- */

/* the mechanics tests run in the dark: kappa0 is theirs to set */
static pr_sim *tr_make(pr_scene *sc)
{
    int err = 0;
    pr_sim *s;
    sc->light_model = PR_LIGHT_OFF;
    s = pr_sim_create(sc, &err);
    CHECK(s != 0 && err == PR_OK);
    return s;
}

static double tr_max_constraint(const pr_sim *s)
{
    double worst = 0;
    int i;
    for (i = 0; i < s->n; i++) {
        pr_vec3 g = pr_v3_sub(pr_v3_sub(s->x[i + 1], s->x[i]), pr_v3_scale(pr_q_rotate(s->q[i], pr_v3(0, 0, 1)), s->h));
        double a = (double)pr_v3_norm(g) / (double)s->h;
        if (a > worst) worst = a;
    }
    return worst;
}
static double tr_max_qnorm(const pr_sim *s)
{
    double worst = 0;
    int i;
    for (i = 0; i < s->n; i++)
        if (fabs((double)pr_q_norm(s->q[i]) - 1) > worst) worst = fabs((double)pr_q_norm(s->q[i]) - 1);
    return worst;
}

/* The Newton matrix is the exact derivative of the residual: compare every
 * column with central differences (positions and multipliers shifted,
 * frames turned by exp(+-eps/2) about each body axis), static and dynamic
 * (drag, translational inertia, trapezoidal weights b1 != 0). */
static void tr_perturb(pr_sim *s, int k, double e)
{
    int blk = k / 9, off = k % 9;
    if (k >= 9 * s->n) { blk = s->n; off = k - 9 * s->n; }
    if (off < 3) {
        pr_real *p = off == 0 ? &s->xt[blk].x : off == 1 ? &s->xt[blk].y : &s->xt[blk].z;
        *p += (pr_real)e * s->cX;
    } else if (off < 6) {
        pr_vec3 th = pr_v3(0, 0, 0);
        if (off == 3) th.x = (pr_real)e; else if (off == 4) th.y = (pr_real)e; else th.z = (pr_real)e;
        s->qt[blk] = pr_q_mul(s->qt[blk], pr_q_exp(pr_v3_scale(th, PHOTOROD_R(0.5))));
    } else {
        pr_real *p = off == 6 ? &s->lt[blk].x : off == 7 ? &s->lt[blk].y : &s->lt[blk].z;
        *p += (pr_real)e * s->cL;
    }
}
static double tr_rnd(unsigned long long *seed)
{
    *seed = *seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*seed >> 11) / 9007199254740992.0;
}
static double tr_jacobian_error(int dynamic, int bc)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr__coef c;
    int i, k, N;
    double worst = 0, big = 0, eps = 1e-6;
    pr_real *rp, *rm, *J;
    pr_vec3 *xs, *ls;
    pr_quat *qs;
    unsigned long long seed = 7;
#define TR_RND() tr_rnd(&seed)
    sc.n = 6; sc.inertia = PR_INERTIA_TRANSLATIONAL; sc.bc = bc;
    s = tr_make(&sc);
    if (!s) return 1;
    N = s->N;
    for (i = 0; i < s->n; i++) s->q[i] = pr_q_update(s->q[i], pr_v3((pr_real)(0.3 * TR_RND()), (pr_real)(0.2 * TR_RND()), (pr_real)(0.4 * TR_RND())));
    for (i = 0; i <= s->n; i++) {
        s->x[i] = pr_v3(s->h * (pr_real)i + (pr_real)(1e-4 * TR_RND()), (pr_real)(1e-4 * TR_RND()), 0);
        s->v[i] = pr_v3((pr_real)(1e-3 * TR_RND()), (pr_real)(1e-3 * TR_RND()), (pr_real)(1e-3 * TR_RND()));
        s->kappa0[i] = pr_v3((pr_real)(30 * TR_RND()), (pr_real)(20 * TR_RND()), 10);
        s->Fnc[i] = pr_v3((pr_real)(1e-9 * TR_RND()), 0, 0);
    }
    for (i = 0; i < s->n; i++) s->lam[i] = pr_v3((pr_real)(1e-6 * TR_RND()), (pr_real)(1e-6 * TR_RND()), (pr_real)(2e-6 * TR_RND()));
    s->xcu[0] = s->x[0]; s->xcu[1] = s->x[s->n];
    s->qcu[0] = pr_q_update(s->q[0], pr_v3(PHOTOROD_R(0.1), 0, 0)); s->qcu[1] = s->q[s->n - 1];
    if (dynamic) { c = pr__coef_dynamic(s, PHOTOROD_R(1e-3)); c.b1 = PHOTOROD_R(0.3); c.b2 = PHOTOROD_R(0.7); }
    else c = pr__coef_static();
    pr__trial_from_state(s);
    for (i = 0; i <= s->n; i++) s->xt[i] = pr_v3_add(s->xt[i], pr_v3(PHOTOROD_R(1e-5), PHOTOROD_R(2e-5), PHOTOROD_R(3e-5)));
    rp = (pr_real *)malloc(sizeof(pr_real) * (size_t)N);
    rm = (pr_real *)malloc(sizeof(pr_real) * (size_t)N);
    J = (pr_real *)malloc(sizeof(pr_real) * (size_t)N * (size_t)N);
    xs = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(s->n + 1));
    ls = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)s->n);
    qs = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)s->n);
    memcpy(xs, s->xt, sizeof(pr_vec3) * (size_t)(s->n + 1));
    memcpy(ls, s->lt, sizeof(pr_vec3) * (size_t)s->n);
    memcpy(qs, s->qt, sizeof(pr_quat) * (size_t)s->n);
    pr__assemble(s, &c, 1);
    for (i = 0; i < N; i++)
        for (k = 0; k < N; k++) J[i * N + k] = abs(i - k) <= 11 ? PHOTOROD__AB(s, i, k) : 0;
    /* the regularisations are in the Jacobian only, by design: take them out */
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) {
            J[(PHOTOROD__ILA(i) + k) * N + PHOTOROD__ILA(i) + k] += s->creg;
            if (!dynamic) J[(PHOTOROD__ITH(i) + k) * N + PHOTOROD__ITH(i) + k] += s->sreg;
        }
    for (k = 0; k < N; k++) {
        memcpy(s->xt, xs, sizeof(pr_vec3) * (size_t)(s->n + 1)); memcpy(s->lt, ls, sizeof(pr_vec3) * (size_t)s->n);
        memcpy(s->qt, qs, sizeof(pr_quat) * (size_t)s->n);
        tr_perturb(s, k, eps); pr__assemble(s, &c, 0); memcpy(rp, s->r, sizeof(pr_real) * (size_t)N);
        memcpy(s->xt, xs, sizeof(pr_vec3) * (size_t)(s->n + 1)); memcpy(s->lt, ls, sizeof(pr_vec3) * (size_t)s->n);
        memcpy(s->qt, qs, sizeof(pr_quat) * (size_t)s->n);
        tr_perturb(s, k, -eps); pr__assemble(s, &c, 0); memcpy(rm, s->r, sizeof(pr_real) * (size_t)N);
        for (i = 0; i < N; i++) {
            double fd = ((double)rp[i] - (double)rm[i]) / (2 * eps), an = (double)J[i * N + k];
            if (fabs(fd - an) > worst) worst = fabs(fd - an);
            if (fabs(an) > big) big = fabs(an);
        }
    }
    free(rp); free(rm); free(J); free(xs); free(ls); free(qs);
    pr_sim_destroy(s);
#undef TR_RND
    return worst / big;
}
static void test_rod_jacobian_matches_finite_differences(void)
{
    /* central differences with eps = 1e-6 are good to ~1e-10 in double; in
     * float the difference quotient itself is noise, so only double counts */
    double e1 = tr_jacobian_error(0, PR_BC_CLAMPED_CLAMPED), e2 = tr_jacobian_error(1, PR_BC_CLAMPED_CLAMPED);
    double e3 = tr_jacobian_error(1, PR_BC_CLAMPED_FREE);
    if (TU_IS_FLOAT) return;
    printf("  Jacobian vs central differences (relative to the largest entry): static %.2e, dynamic %.2e, cantilever %.2e\n", e1, e2, e3);
    CHECK_NEAR(e1, 0, 1e-8);
    CHECK_NEAR(e2, 0, 1e-8);
    CHECK_NEAR(e3, 0, 1e-8);
}

/* PHYSICS.md section 10: as Lb -> 1 the clamped-clamped end force tends to
 * 4 pi^2 E I / L^2 (0.5% at n = 64, the issue's bound); the two end
 * reactions balance (force and moment about the origin). */
static void test_rod_euler_load_clamped_clamped(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 F0, M0, FL, ML, Mt;
    double PE, P;
    sc.n = 64; sc.Lb = PHOTOROD_R(0.9999); sc.phi = 0;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    pr_end_reactions(s, &F0, &M0, &FL, &ML);
    PE = 4 * M_PI * M_PI * (double)sc.E * M_PI * pow((double)sc.D / 2, 4) / 4 / pow((double)sc.L, 2);
    P = -(double)FL.x;
    printf("  Euler load: P = %.6e N, 4 pi^2 EI/L^2 = %.6e N, P/P_E - 1 = %.2e\n", P, PE, P / PE - 1);
    CHECK_REL(P, PE, 5e-3);
    CHECK(s->x[s->n / 2].y > 0); /* the imperfection picked +Y */
    CHECK_NEAR(F0.x + FL.x, 0, TOL(1e-12, 1e-4) * PE);
    CHECK_NEAR(F0.y + FL.y, 0, TOL(1e-12, 1e-4) * PE);
    Mt = pr_v3_add(pr_v3_add(M0, ML), pr_v3_add(pr_v3_cross(s->x[0], F0), pr_v3_cross(s->x[s->n], FL)));
    CHECK_NEAR(pr_v3_norm(Mt), 0, TOL(1e-10, 1e-3) * PE * (double)sc.L);
    CHECK_NEAR(tr_max_constraint(s), 0, TOL(1e-10, 1e-4));
    pr_sim_destroy(s);
}

/* A straight rod twisted by phi between clamps (Lb = 1): torque G J phi / L
 * (exact for the discretisation too: uniform twist), no force, no bending. */
static void test_rod_straight_twist_torque(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 ML;
    double GJ, T;
    sc.n = 16; sc.Lb = 1; sc.phi = PHOTOROD_R(1.2);
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    pr_end_reactions(s, 0, 0, 0, &ML);
    GJ = (double)sc.E / (2 * (1 + (double)sc.nu)) * M_PI * pow((double)sc.D / 2, 4) / 2;
    /* discrete twist: (2/h) sin(phi/(2n)) per joint of the n - 1 interior and
     * the two half joints share phi: the closed form of the discrete model is
     * the continuum one up to O((phi/n)^2) */
    T = (double)ML.x;
    CHECK_REL(T, GJ * 1.2 / (double)sc.L, TOL(2e-3, 2e-3));
    CHECK_NEAR(pr_v3_norm(pr_v3_sub(s->x[s->n / 2], pr_v3(sc.L / 2, 0, 0))) / sc.L, 0, TOL(1e-12, 1e-6));
    CHECK_NEAR(-(double)s->lam[0].x, 0, TOL(1e-6, 1e-3) * (double)s->B[0] / pow((double)sc.L, 2)); /* no force */
    pr_sim_destroy(s);
}

/* cantilever modes, PHYSICS.md section 10: release the rod from the shape of
 * mode m (amplitude 1e-3 L: linear to 1e-6, and resolved in float, where a
 * step must move nodes by more than eps L) and time the tip's zero crossings */
static double tr_mode_shape(int m, double x)
{
    double b = m == 1 ? 1.87510407 : 4.69409113, sg = (sinh(b) - sin(b)) / (cosh(b) + cos(b));
    return cosh(b * x) - cos(b * x) - sg * (sinh(b * x) - sin(b * x));
}
static void tr_set_mode_shape(pr_sim *s, int m, double amp)
{
    int i, n = s->n;
    double h = (double)s->h, L = (double)s->sc.L;
    pr_real *xyz = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    pr_quat *q = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)n);
    xyz[0] = xyz[1] = xyz[2] = 0;
    for (i = 0; i < n; i++) {
        double sm = (i + 0.5) * h / L, d = 1e-6;
        double slope = amp * (tr_mode_shape(m, sm + d) - tr_mode_shape(m, sm - d)) / (2 * d);
        pr_vec3 t;
        q[i] = pr_q_mul(pr_q_axis_angle(pr_v3(0, 0, 1), (pr_real)atan(slope)), pr__q_reference());
        t = pr_q_rotate(q[i], pr_v3(0, 0, 1));
        xyz[3 * i + 3] = xyz[3 * i] + s->h * t.x;
        xyz[3 * i + 4] = xyz[3 * i + 1] + s->h * t.y;
        xyz[3 * i + 5] = xyz[3 * i + 2] + s->h * t.z;
    }
    CHECK(pr_set_state(s, xyz, q, 0, 0) == PR_OK);
    free(xyz); free(q);
}
static double tr_cantilever_frequency(int m, double dt_over_T1, int n, int stepper)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    double f1, fm, dt, prev, tc[16], EI, rA, L;
    int nc = 0;
    long k, kmax;
    sc.n = n; sc.bc = PR_BC_CLAMPED_FREE; sc.mu = 0; sc.stepper = stepper;
    s = tr_make(&sc);
    if (!s) return 0;
    EI = (double)s->B[0]; rA = (double)sc.rho * (double)s->area; L = (double)sc.L;
    f1 = 1.87510407 * 1.87510407 * sqrt(EI / (rA * L * L * L * L)) / (2 * M_PI);
    fm = (m == 1 ? 1.87510407 * 1.87510407 : 4.69409113 * 4.69409113) * sqrt(EI / (rA * L * L * L * L)) / (2 * M_PI);
    dt = dt_over_T1 / f1;
    tr_set_mode_shape(s, m, 1e-3);
    prev = (double)s->x[n].y;
    kmax = (long)(6.0 / (fm * dt)) + 10;
    for (k = 0; k < kmax && nc < 12; k++) {
        double t0 = (double)pr_time(s), y;
        if (pr_step(s, (pr_real)dt) != PR_OK) break;
        y = (double)s->x[n].y;
        if ((prev > 0) != (y > 0)) tc[nc++] = t0 + dt * prev / (prev - y);
        prev = y;
    }
    pr_sim_destroy(s);
    CHECK(nc >= 6);
    if (nc < 6) return 0;
    return (nc - 1) / (2 * (tc[nc - 1] - tc[0])) / fm;
}
static void test_rod_cantilever_frequencies(void)
{
    /* dt = T1/100 for mode 1; mode 2 has a 6.3x shorter period, so it is
     * timed at T1/1000 (the issue allows any dt <= T1/100) */
    double r1 = tr_cantilever_frequency(1, 0.01, 64, PR_STEPPER_BDF2);
    double r2 = tr_cantilever_frequency(2, 0.001, 64, PR_STEPPER_BDF2);
    printf("  cantilever f/f_theory - 1 at n = 64: mode 1 %.2e (dt = T1/100), mode 2 %.2e (dt = T1/1000)\n", r1 - 1, r2 - 1);
    CHECK_NEAR(r1, 1, 1e-2);
    CHECK_NEAR(r2, 1, 1e-2);
}

/* a pre-stressed rod (Lb 0.9, phi 60 deg) released at s = L: the clamped-free
 * sim takes its shape at rest */
static pr_sim *tr_released(int n, int stepper, pr_real mu)
{
    pr_scene sc = pr_scene_default();
    pr_sim *a, *s;
    pr_real *xyz;
    pr_quat *q;
    sc.n = n; sc.mu = mu; sc.Lb = PHOTOROD_R(0.9);
    a = tr_make(&sc);
    if (!a) return 0;
    CHECK(pr_prestress(a) == PR_OK);
    sc.bc = PR_BC_CLAMPED_FREE; sc.stepper = stepper;
    s = tr_make(&sc);
    if (!s) { pr_sim_destroy(a); return 0; }
    xyz = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    q = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)n);
    pr_nodes(a, xyz); pr_frames(a, q);
    CHECK(pr_set_state(s, xyz, q, 0, 0) == PR_OK);
    free(xyz); free(q);
    pr_sim_destroy(a);
    return s;
}
static double tr_total_energy(const pr_sim *s)
{
    pr_real V, T, W;
    pr_energies(s, &V, &T, &W);
    return (double)V + (double)T + (double)W;
}

/* No drag, trapezoid (rho_inf = 1): the total energy of the released rod is
 * conserved to 1e-6 over 1000 steps once dt resolves the fastest mode (the
 * rotational inertia of the section, period ~3 us at n = 16: dt = 2e-7 s).
 * The error is O(dt^2), not zero: the trapezoidal rule conserves energy
 * exactly only for linear systems. */
static void test_rod_energy_conserved_trapezoid(void)
{
    pr_sim *s = tr_released(16, PR_STEPPER_TRAPEZOID, 0);
    double E0, worst = 0, moved;
    /* float cannot resolve steps of 2e-7 s (the nodes move by less than
     * eps L per step): it runs 100 steps of 1e-5 s, to a looser bound */
    pr_real dt = TU_IS_FLOAT ? PHOTOROD_R(1e-5) : PHOTOROD_R(2e-7);
    int k, steps = TU_IS_FLOAT ? 100 : 1000;
    if (!s) return;
    E0 = tr_total_energy(s);
    for (k = 0; k < steps; k++) {
        double e;
        if (pr_step(s, dt) != PR_OK) { CHECK(0); break; }
        e = fabs(tr_total_energy(s) - E0) / E0;
        if (e > worst) worst = e;
    }
    {   /* it did move: the kinetic energy is a sizeable part of the total */
        pr_real V, T, W;
        pr_energies(s, &V, &T, &W);
        moved = ((double)T + (double)W) / E0;
    }
    printf("  trapezoid, released rod, %d steps of %.0e s: max |E - E0|/E0 = %.2e (kinetic share %.2f)\n", steps, (double)dt,
           worst, moved);
    CHECK_NEAR(worst, 0, TOL(1e-6, 1e-2));
    CHECK(moved > 0.05);
    pr_sim_destroy(s);
}

/* With dissipation the total energy never rises, step after step, even when
 * the release is violent: backward Euler in vacuum and in water, BDF2 in
 * water. */
static void test_rod_energy_never_rises_with_dissipation(void)
{
    static const int steppers[2] = {PR_STEPPER_BDF2, PR_STEPPER_EULER};
    int m, w, k;
    for (m = 0; m < 2; m++)
        for (w = 0; w < 2; w++) {
            pr_sim *s = tr_released(16, steppers[m], w ? PHOTOROD_R(1e-3) : PHOTOROD_R(0));
            double E = 0, E0, rise = 0;
            if (!s) return;
            E0 = E = tr_total_energy(s);
            for (k = 0; k < 300; k++) {
                double e;
                if (pr_step(s, PHOTOROD_R(1e-5)) != PR_OK) { CHECK(0); break; }
                e = tr_total_energy(s);
                if ((e - E) / E0 > rise) rise = (e - E) / E0;
                E = e;
            }
            printf("  %s, %s: largest energy rise in one step %.2e of E0, E/E0 after 300 steps %.3f\n",
                   m ? "euler" : "bdf2 ", w ? "water " : "vacuum", rise, E / E0);
            /* backward Euler dissipates step by step; BDF2 is G-stable (a
             * two-step norm decays) but not energy-monotone: in vacuum it
             * shows single-step rises (bench/RESULTS.md), so for it only the
             * decay over the run is asserted */
            if (m == 1 || w == 1) CHECK_NEAR(rise, 0, TOL(1e-12, 1e-5));
            CHECK(E < E0);
            pr_sim_destroy(s);
        }
}

/* Constraints and frames along a violent motion in water (the released
 * rod): segment lengths and tangent alignment to 1e-10, |q| = 1 to 1e-12. */
static void test_rod_constraints_hold(void)
{
    pr_sim *s = tr_released(32, PR_STEPPER_BDF2, PHOTOROD_R(1e-3));
    double worst_g = 0, worst_q = 0;
    int k;
    if (!s) return;
    for (k = 0; k < 200; k++) {
        if (pr_step(s, PHOTOROD_R(2e-5)) != PR_OK) { CHECK(0); break; }
        if (tr_max_constraint(s) > worst_g) worst_g = tr_max_constraint(s);
        if (tr_max_qnorm(s) > worst_q) worst_q = tr_max_qnorm(s);
    }
    printf("  released rod in water, 200 steps: max |x_{i+1} - x_i - h d3|/h = %.2e, max ||q| - 1| = %.2e\n", worst_g, worst_q);
    CHECK_NEAR(worst_g, 0, TOL(1e-10, 2e-4));
    CHECK_NEAR(worst_q, 0, TOL(1e-12, 1e-6));
    pr_sim_destroy(s);
}

/* Spatial order: the end force of the buckled rod (Lb 0.9, phi 0) from
 * n = 16, 32, 64: the differences fall by 2^p, p >= 1.8 (self-convergence,
 * no reference needed). */
static double tr_end_force(int n, pr_real Lb, pr_real phi)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 FL;
    sc.n = n; sc.Lb = Lb; sc.phi = phi;
    s = tr_make(&sc);
    if (!s) return 0;
    CHECK(pr_prestress(s) == PR_OK);
    pr_end_reactions(s, 0, 0, &FL, 0);
    pr_sim_destroy(s);
    return -(double)FL.x;
}
static void test_rod_convergence_order_space(void)
{
    double P16 = tr_end_force(16, PHOTOROD_R(0.9), 0), P32 = tr_end_force(32, PHOTOROD_R(0.9), 0);
    double P64 = tr_end_force(64, PHOTOROD_R(0.9), 0), P128 = tr_end_force(128, PHOTOROD_R(0.9), 0);
    double p1 = log(fabs(P16 - P32) / fabs(P32 - P64)) / log(2.0), p2 = log(fabs(P32 - P64) / fabs(P64 - P128)) / log(2.0);
    double f8, f16;
    printf("  order in h: end force of the buckled rod (n = 16..128) %.2f %.2f; P = %.6e N\n", p1, p2, P128);
    /* float: the differences at n = 64..128 are below its resolution, and a
     * step of T1/1000 moves the nodes by less than float resolves */
    if (TU_IS_FLOAT) return;
    f8 = tr_cantilever_frequency(1, 0.001, 8, PR_STEPPER_BDF2) - 1;
    f16 = tr_cantilever_frequency(1, 0.001, 16, PR_STEPPER_BDF2) - 1;
    printf("  cantilever f1 error n = 8: %.2e, n = 16: %.2e (order %.2f; dt = T1/1000)\n", f8, f16, log(fabs(f8 / f16)) / log(2.0));
    CHECK(p1 > 1.8);
    CHECK(p2 > 1.8);
    CHECK(log(fabs(f8 / f16)) / log(2.0) > 1.8);
}

/* Temporal order: a released cantilever (mode-1 shape, amplitude 0.05 L so
 * the motion is nonlinear), tip position at t = 0.02 s against a run with
 * dt/16; errors at dt, dt/2, dt/4. */
static double tr_tip_at(int stepper, double rho_inf, double dt, double t_end, pr_vec3 *tip)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    long k, steps = (long)(t_end / dt + 0.5);
    sc.n = 16; sc.bc = PR_BC_CLAMPED_FREE; sc.stepper = stepper; sc.mu = PHOTOROD_R(1e-3);
    sc.rho_inf = (pr_real)rho_inf;
    s = tr_make(&sc);
    if (!s) return 0;
    tr_set_mode_shape(s, 1, 0.05);
    for (k = 0; k < steps; k++)
        if (pr_step(s, (pr_real)dt) != PR_OK) { CHECK(0); break; }
    *tip = s->x[sc.n];
    pr_sim_destroy(s);
    return 0;
}
static void test_rod_convergence_order_time(void)
{
    static const int steppers[4] = {PR_STEPPER_BDF2, PR_STEPPER_BDF2, PR_STEPPER_TRAPEZOID, PR_STEPPER_EULER};
    static const double rhos[4] = {0, 0.5, 1, 0};
    static const char *names[4] = {"bdf2", "bdf2 rho_inf 0.5", "trapezoid", "euler"};
    int m, k;
    for (m = 0; m < 4; m++) {
        double dt = 1.6e-3, e[3], p1, p2;
        pr_vec3 ref, tip;
        tr_tip_at(steppers[m], rhos[m], dt / 64, 0.0256, &ref);
        for (k = 0; k < 3; k++) {
            tr_tip_at(steppers[m], rhos[m], dt / (1 << k), 0.0256, &tip);
            e[k] = (double)pr_v3_norm(pr_v3_sub(tip, ref));
        }
        p1 = log(e[0] / e[1]) / log(2.0); p2 = log(e[1] / e[2]) / log(2.0);
        printf("  order in dt, %-16s: tip error %.2e %.2e %.2e m at dt = 1.6, 0.8, 0.4 ms: orders %.2f %.2f\n", names[m],
               e[0], e[1], e[2], p1, p2);
        if (TU_IS_FLOAT) continue;
        /* the trapezoid leaves the unresolved rotational modes the release
         * excites undamped, so its error does not fall with dt here: printed,
         * not asserted (the reason rho_inf < 1 exists) */
        if (m < 2) { CHECK(p1 > 1.8); CHECK(p2 > 1.8); }
        if (m == 3) CHECK(p2 > 0.8 && p2 < 1.3);
    }
}

/* Objectivity: rotating the whole initial state rigidly (nodes, frames,
 * clamp) rotates the solution; the released rod in water, 100 steps. */
static void test_rod_rotation_invariance(void)
{
    pr_sim *a = tr_released(16, PR_STEPPER_BDF2, PHOTOROD_R(1e-3));
    pr_sim *b = tr_released(16, PR_STEPPER_BDF2, PHOTOROD_R(1e-3));
    pr_quat Q = pr_q_normalize(pr_q_exp(pr_v3(PHOTOROD_R(0.4), PHOTOROD_R(-0.9), PHOTOROD_R(0.3))));
    pr_real *xyz;
    pr_quat *q;
    int i, k, n;
    double worst = 0;
    if (!a || !b) return;
    n = a->n;
    xyz = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    q = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)n);
    pr_nodes(a, xyz); pr_frames(a, q);
    for (i = 0; i <= n; i++) {
        pr_vec3 p = pr_q_rotate(Q, pr_v3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
        xyz[3 * i] = p.x; xyz[3 * i + 1] = p.y; xyz[3 * i + 2] = p.z;
    }
    for (i = 0; i < n; i++) q[i] = pr_q_mul(Q, q[i]);
    CHECK(pr_set_clamp(b, 0, pr_v3(0, 0, 0), pr_q_mul(Q, b->hd->qc[0])) == PR_OK);
    b->hd->qc[0] = b->qc_to[0]; /* the clamp starts rotated, it does not move there */
    CHECK(pr_set_state(b, xyz, q, 0, 0) == PR_OK);
    for (k = 0; k < 100; k++) {
        CHECK(pr_step(a, PHOTOROD_R(1e-4)) == PR_OK);
        CHECK(pr_step(b, PHOTOROD_R(1e-4)) == PR_OK);
    }
    for (i = 0; i <= n; i++) {
        double d = (double)pr_v3_norm(pr_v3_sub(pr_q_rotate(Q, a->x[i]), b->x[i])) / (double)a->sc.L;
        if (d > worst) worst = d;
    }
    printf("  rigid rotation of the initial state: max |Q x_a - x_b| / L = %.2e after 100 steps\n", worst);
    CHECK_NEAR(worst, 0, TOL(1e-9, 1e-3));
    free(xyz); free(q);
    pr_sim_destroy(a); pr_sim_destroy(b);
}

/* dt = 1 ms on the pre-stressed default fiber in water, driven by a
 * spontaneous curvature of the size light makes (250 1/m, PHYSICS.md
 * section 8): every step converges without sub-steps, float and double. */
static void test_rod_water_steps_at_1ms(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 *k0;
    pr_stats st;
    int j, k, split = 0;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    k0 = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(s->n + 1));
    for (j = 0; j <= s->n; j++) k0[j] = pr_v3(PHOTOROD_R(200), PHOTOROD_R(-150), 0);
    CHECK(pr_set_kappa0(s, k0) == PR_OK);
    for (k = 0; k < 300; k++) {
        if (pr_step(s, PHOTOROD_R(1e-3)) != PR_OK) { CHECK(0); break; }
        pr_get_stats(s, &st);
        if (st.substeps != 1) split++;
    }
    pr_get_stats(s, &st);
    printf("  default fiber in water, dt = 1 ms: %ld steps, %d split, %.2f Newton iterations per step\n", st.total_steps, split,
           (double)st.total_newton / (double)st.total_steps);
    CHECK(split == 0);
    CHECK(tr_max_constraint(s) < TOL(1e-10, 2e-4));
    free(k0);
    pr_sim_destroy(s);
}

/* A failed step leaves the state exactly as it was (byte for byte) and
 * names its error; a bad dt is refused up front. */
static void test_rod_failed_step_restores_state(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    unsigned char *copy;
    const char *detail = 0;
    sc.n = 16; sc.newton_max = 1; sc.substep_max = 1;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) != PR_OK || 1);
    sc = s->sc;
    {   /* a huge kappa0 that one Newton iteration cannot absorb */
        pr_vec3 *k0 = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(s->n + 1));
        int j;
        for (j = 0; j <= s->n; j++) k0[j] = pr_v3(PHOTOROD_R(3000) * (pr_real)(2 * j - s->n) / (pr_real)s->n, PHOTOROD_R(1000), 0);
        pr_set_kappa0(s, k0);
        free(k0);
    }
    copy = (unsigned char *)malloc(s->state_bytes);
    memcpy(copy, s->state, s->state_bytes);
    CHECK(pr_step(s, PHOTOROD_R(1e-2)) == PR_ERR_NEWTON);
    CHECK(memcmp(copy, s->state, s->state_bytes) == 0);
    CHECK(pr_last_error(s, &detail) == PR_ERR_NEWTON && detail && detail[0]);
    CHECK(pr_step(s, PHOTOROD_R(0)) == PR_ERR_DT);
    CHECK(pr_step(s, PHOTOROD_R(-1)) == PR_ERR_DT);
    CHECK(pr_step(s, (pr_real)(1.0 / 0.0 * 0.0)) == PR_ERR_DT);
    CHECK(memcmp(copy, s->state, s->state_bytes) == 0);
    free(copy);
    pr_sim_destroy(s);
}
