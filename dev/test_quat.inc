/* ---- quaternion kernel ---------------------------------------------------- */

static double tq_qdiff(pr_quat a, pr_quat b)
{
    double d = fabs((double)a.w - (double)b.w);
    if (fabs((double)a.x - (double)b.x) > d) d = fabs((double)a.x - (double)b.x);
    if (fabs((double)a.y - (double)b.y) > d) d = fabs((double)a.y - (double)b.y);
    if (fabs((double)a.z - (double)b.z) > d) d = fabs((double)a.z - (double)b.z);
    return d;
}

/* Hamilton's rules i j = k, j k = i, k i = j, i i = -1, and the active
 * rotation: q = rotation by 90 degrees about z maps x to y. */
static void test_quat_hamilton_convention(void)
{
    pr_quat i = {0, 1, 0, 0}, j = {0, 0, 1, 0}, k = {0, 0, 0, 1}, m;
    pr_vec3 v;
    m = pr_q_mul(i, j); CHECK(tq_qdiff(m, k) == 0);
    m = pr_q_mul(j, k); CHECK(tq_qdiff(m, i) == 0);
    m = pr_q_mul(k, i); CHECK(tq_qdiff(m, j) == 0);
    m = pr_q_mul(i, i); CHECK(m.w == -1 && m.x == 0 && m.y == 0 && m.z == 0);
    v = pr_q_rotate(pr_q_axis_angle(pr_v3(0, 0, 1), PHOTOROD_PI / 2), pr_v3(1, 0, 0));
    CHECK_NEAR(v.x, 0, TOL(1e-15, 1e-7));
    CHECK_NEAR(v.y, 1, TOL(1e-15, 1e-7));
    CHECK_NEAR(v.z, 0, TOL(1e-15, 1e-7));
    /* rotate_T undoes rotate; rotate(a b) = rotate(a) rotate(b) */
    {
        pr_quat a = pr_q_normalize(pr_q_exp(pr_v3(PHOTOROD_R(0.3), PHOTOROD_R(-0.7), PHOTOROD_R(1.1))));
        pr_quat b = pr_q_normalize(pr_q_exp(pr_v3(PHOTOROD_R(-1.2), PHOTOROD_R(0.4), PHOTOROD_R(0.2))));
        pr_vec3 u = pr_v3(PHOTOROD_R(0.5), PHOTOROD_R(-2), PHOTOROD_R(3));
        pr_vec3 w1 = pr_q_rotate_T(a, pr_q_rotate(a, u));
        pr_vec3 w2 = pr_q_rotate(pr_q_mul(a, b), u), w3 = pr_q_rotate(a, pr_q_rotate(b, u));
        CHECK_NEAR(w1.x, u.x, TOL(1e-14, 1e-5)); CHECK_NEAR(w1.y, u.y, TOL(1e-14, 1e-5));
        CHECK_NEAR(w1.z, u.z, TOL(1e-14, 1e-5));
        CHECK_NEAR(w2.x, w3.x, TOL(1e-14, 1e-5)); CHECK_NEAR(w2.y, w3.y, TOL(1e-14, 1e-5));
        CHECK_NEAR(w2.z, w3.z, TOL(1e-14, 1e-5));
        /* conjugate is the inverse of a unit quaternion */
        CHECK(tq_qdiff(pr_q_mul(a, pr_q_conj(a)), pr_q_exp(pr_v3(0, 0, 0))) < TOL(1e-15, 1e-7));
    }
}

/* exp(log q) = q and log(exp v) = v for rotation angles 1e-12 .. pi - 1e-9
 * (|v| = angle / 2) about several axes: the issue's 1e-14 in double. */
static void test_quat_exp_log_roundtrip(void)
{
    static const double axes[4][3] = {{1, 0, 0}, {0.6, 0.8, 0}, {0.36, -0.48, 0.8}, {-0.2, 0.3, -0.9327379}};
    double worst_q = 0, worst_v = 0, angle;
    int a;
    for (a = 0; a < 4; a++) {
        double an = sqrt(axes[a][0] * axes[a][0] + axes[a][1] * axes[a][1] + axes[a][2] * axes[a][2]);
        for (angle = 1e-12; angle < M_PI; angle *= 1.7) {
            double ang = angle > M_PI - 1e-9 ? M_PI - 1e-9 : angle, k = 0.5 * ang / an;
            pr_vec3 v = pr_v3((pr_real)(k * axes[a][0]), (pr_real)(k * axes[a][1]), (pr_real)(k * axes[a][2]));
            pr_quat q = pr_q_exp(v), q2 = pr_q_exp(pr_q_log(q));
            pr_vec3 v2 = pr_q_log(q);
            double dv = fabs((double)v2.x - (double)v.x);
            if (fabs((double)v2.y - (double)v.y) > dv) dv = fabs((double)v2.y - (double)v.y);
            if (fabs((double)v2.z - (double)v.z) > dv) dv = fabs((double)v2.z - (double)v.z);
            if (tq_qdiff(q, q2) > worst_q) worst_q = tq_qdiff(q, q2);
            if (dv > worst_v) worst_v = dv;
        }
        {   /* the end of the range exactly */
            double k = 0.5 * (M_PI - 1e-9) / an;
            pr_vec3 v = pr_v3((pr_real)(k * axes[a][0]), (pr_real)(k * axes[a][1]), (pr_real)(k * axes[a][2]));
            pr_vec3 v2 = pr_q_log(pr_q_exp(v));
            if (fabs((double)v2.x - (double)v.x) > worst_v) worst_v = fabs((double)v2.x - (double)v.x);
        }
    }
    CHECK_NEAR(worst_q, 0, TOL(1e-14, 1e-6));
    CHECK_NEAR(worst_v, 0, TOL(1e-14, 1e-6));
    /* rotation vector: angle in [0, pi] whatever the sign of q */
    {
        pr_quat q = pr_q_axis_angle(pr_v3(0, 1, 0), PHOTOROD_R(2.5)), mq = q;
        pr_vec3 r1, r2;
        mq.w = -q.w; mq.x = -q.x; mq.y = -q.y; mq.z = -q.z;
        r1 = pr_q_rotvec(q); r2 = pr_q_rotvec(mq);
        CHECK_NEAR(r1.y, 2.5, TOL(1e-14, 1e-6));
        CHECK_NEAR(r2.y, 2.5, TOL(1e-14, 1e-6));
    }
}

/* 1e6 successive small frame updates keep |q| = 1 (renormalisation) and
 * compose to the right total rotation about a fixed axis. */
static void test_quat_many_updates(void)
{
    pr_quat q = pr_q_exp(pr_v3(0, 0, 0));
    double worst = 0, dtheta = 1e-6;
    long k;
    for (k = 0; k < 1000000; k++) {
        double nrm;
        q = pr_q_update(q, pr_v3((pr_real)(0.6 * dtheta), 0, (pr_real)(0.8 * dtheta)));
        nrm = fabs((double)pr_q_norm(q) - 1.0);
        if (nrm > worst) worst = nrm;
    }
    CHECK_NEAR(worst, 0, TOL(1e-12, 1e-6));
    {   /* total angle 1 rad about (0.6, 0, 0.8) */
        pr_vec3 r = pr_q_rotvec(q);
        CHECK_NEAR(r.x, 0.6, TOL(1e-8, 2e-2));
        CHECK_NEAR(r.z, 0.8, TOL(1e-8, 2e-2));
    }
}

/* The discrete curvature (2/ds) Im(qa* qb) of frames sampled from a known
 * Darboux field is second-order accurate at the midpoint: a helix with
 * varying twist. Frames are integrated exactly enough by many tiny steps. */
static void tq_frame_at(double s, pr_quat *q)
{
    /* body Darboux vector kappa(s) = (2 + s, 1 - s, 3 s^2): integrate q' = q (0, kappa/2) */
    int k, steps = 4000;
    double ds = s / steps;
    pr_quat r = pr_q_exp(pr_v3(0, 0, 0));
    for (k = 0; k < steps; k++) {
        double sm = (k + 0.5) * ds;
        r = pr_q_update(r, pr_v3((pr_real)((2 + sm) * ds), (pr_real)((1 - sm) * ds), (pr_real)(3 * sm * sm * ds)));
    }
    *q = r;
}
static void test_quat_curvature_second_order(void)
{
    double err[3];
    int k;
    if (TU_IS_FLOAT) { /* frames integrated in float are too noisy for an order */
        pr_quat a, b;
        pr_vec3 kap;
        tq_frame_at(0.4, &a); tq_frame_at(0.5, &b);
        kap = pr_q_curvature(a, b, PHOTOROD_R(0.1));
        CHECK_NEAR(kap.x, 2.45, 2e-2);
        CHECK_NEAR(kap.y, 0.55, 2e-2);
        return;
    }
    for (k = 0; k < 3; k++) {
        double ds = 0.2 / (1 << k), s0 = 0.5 - ds / 2, sm = 0.5;
        pr_quat a, b;
        pr_vec3 kap;
        tq_frame_at(s0, &a); tq_frame_at(s0 + ds, &b);
        kap = pr_q_curvature(a, b, (pr_real)ds);
        err[k] = sqrt(pow(kap.x - (2 + sm), 2) + pow(kap.y - (1 - sm), 2) + pow(kap.z - 3 * sm * sm, 2));
    }
    printf("  curvature error at ds = 0.2, 0.1, 0.05: %.3e %.3e %.3e, orders %.2f %.2f\n", err[0], err[1], err[2],
           log(err[0] / err[1]) / log(2.0), log(err[1] / err[2]) / log(2.0));
    CHECK(log(err[0] / err[1]) / log(2.0) > 1.8);
    CHECK(log(err[1] / err[2]) / log(2.0) > 1.8);
}
