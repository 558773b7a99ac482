/* Tests of the cross-section kernel (section_decl.h / section_impl.h).
 * Every reference value is computed here from the closed forms of PHYSICS.md
 * sections 3 and 4 (or a classical formula), in double, never pasted from a
 * run of the code under test. Needs photorod.h (with the section kernel) and
 * tests/test_util.h included before it. */

#define TS_ALPHA 1e-3   /* [m^2/W] PHYSICS.md section 8 */
#define TS_LAMBDA 0.05  /* [-] */
#define TS_R 7.5e-6     /* [m] seed fiber radius */
#define TS_H 22e-6      /* [m] Fig. 8 rectangle: thickness along d1 */
#define TS_B 15e-6      /* [m] and width along d2 */
#define TS_CAP 40000    /* room for the default rule at d/R = 1e-3 */

static const double ts_ratios[] = {1e-3, 1e-2, 0.075, 0.3, 1.0, 10.0};
#define TS_NRATIO ((int)(sizeof ts_ratios / sizeof ts_ratios[0]))

/* PHYSICS.md section 4, circle:
 * gamma = (2 alpha lambda / R^4) [d R^2 - 2 d^2 R + 2 d^3 (1 - exp(-R/d))] */
static double ts_gamma_circle(double R, double d)
{
    double al = TS_ALPHA * TS_LAMBDA;
    return 2.0 * al / (R * R * R * R)
           * (d * R * R - 2.0 * d * d * R + 2.0 * d * d * d * (-expm1(-R / d)));
}
/* PHYSICS.md section 4, rectangle, light across the side h:
 * gamma = (12 alpha lambda / h^3) [(h d/2 - d^2)(1 - exp(-h/d)) + h d exp(-h/d)] */
static double ts_gamma_rect(double h, double d)
{
    double al = TS_ALPHA * TS_LAMBDA;
    return 12.0 * al / (h * h * h)
           * ((0.5 * h * d - d * d) * (-expm1(-h / d)) + h * d * exp(-h / d));
}
/* Saint-Venant series summed directly, many terms, smallest first:
 * J = a c^3 [1/3 - (64/pi^5)(c/a) sum_{k odd} tanh(k pi a/(2c))/k^5], a >= c.
 * The tail beyond k = K is below 1/(8 K^4) ~ 1e-22. */
static double ts_torsion_series(double a, double c)
{
    const double pi = 3.14159265358979323846;
    double sum = 0.0;
    long k;
    for (k = 200001; k >= 1; k -= 2) {
        double kk = (double)k;
        sum += tanh(kk * pi * a / (2.0 * c)) / (kk * kk * kk * kk * kk);
    }
    return a * c * c * c * (1.0 / 3.0 - 64.0 / (pi * pi * pi * pi * pi) * (c / a) * sum);
}

/* pr_section_properties with the project's alpha, lambda; zeroed on failure */
static pr_section_props ts_props(const pr_section *s, double d)
{
    pr_section_props p;
    memset(&p, 0, sizeof p);
    CHECK(pr_section_properties(s, (pr_real)d, PHOTOROD_R(TS_ALPHA),
                                PHOTOROD_R(TS_LAMBDA), &p) == PR_OK);
    return p;
}

static void test_section_geometry_circle(void)
{
    const double pi = 3.14159265358979323846, R = TS_R;
    pr_section s = pr_section_circle((pr_real)R);
    pr_section_props p;
    p = ts_props(&s, 0.56e-6);
    CHECK_REL(p.area, pi * R * R, TOL(1e-15, 1e-6));
    CHECK_REL(p.I1, pi * R * R * R * R / 4.0, TOL(1e-15, 1e-6));
    CHECK_REL(p.I2, pi * R * R * R * R / 4.0, TOL(1e-15, 1e-6));
    CHECK_REL(p.J, pi * R * R * R * R / 2.0, TOL(1e-15, 1e-6));
}

static void test_section_geometry_rect(void)
{
    double h = TS_H, b = TS_B, a = 15e-6;
    pr_section s = pr_section_rect((pr_real)h, (pr_real)b), sq, swapped, thin;
    pr_section_props p, q;
    p = ts_props(&s, 0.56e-6);
    CHECK_REL(p.area, h * b, TOL(1e-15, 1e-6));
    CHECK_REL(p.I1, h * b * b * b / 12.0, TOL(1e-15, 1e-6)); /* int y2^2 dA */
    CHECK_REL(p.I2, b * h * h * h / 12.0, TOL(1e-15, 1e-6)); /* int y1^2 dA */
    /* J: here h > b, so the long side a = h, the short side c = b */
    CHECK_REL(p.J, ts_torsion_series(h, b), TOL(1e-13, 1e-6));
    /* J does not care which side is along d1 */
    swapped = pr_section_rect((pr_real)b, (pr_real)h);
    q = ts_props(&swapped, 0.56e-6);
    CHECK_REL(q.J, p.J, TOL(1e-15, 1e-6));
    CHECK_REL(q.I1, p.I2, TOL(1e-15, 1e-6));

    /* square: the classical 0.140577 a^4 (Timoshenko & Goodier), 6 digits */
    sq = pr_section_rect((pr_real)a, (pr_real)a);
    q = ts_props(&sq, 0.56e-6);
    CHECK_NEAR((double)q.J / (a * a * a * a), 0.140577, TOL(5e-7, 2e-6));
    CHECK_REL(q.J, ts_torsion_series(a, a), TOL(1e-13, 1e-6));

    /* long thin strip, b/h = 100: J ~ (b h^3/3)(1 - 0.630 h/b); the next term
     * is O((h/b)^5) and 0.630 is rounded (0.6302), so 1e-5 relative */
    thin = pr_section_rect(PHOTOROD_R(1e-6), PHOTOROD_R(100e-6));
    q = ts_props(&thin, 0.56e-6);
    CHECK_REL(q.J, 100e-6 * 1e-18 / 3.0 * (1.0 - 0.630 * 0.01), 1e-5);
    CHECK_REL(q.J, ts_torsion_series(100e-6, 1e-6), TOL(1e-13, 1e-6));
}

static void test_section_gamma_circle(void)
{
    double R = TS_R;
    pr_section s = pr_section_circle((pr_real)R);
    int i;
    for (i = 0; i < TS_NRATIO; i++) {
        double d = ts_ratios[i] * R;
        pr_section_props p;
        p = ts_props(&s, d);
        CHECK_REL(p.gamma1, ts_gamma_circle(R, d), TOL(1e-10, 1e-5));
        CHECK_REL(p.gamma2, ts_gamma_circle(R, d), TOL(1e-10, 1e-5));
    }
    /* and on a fine sweep, 41 depths log-spaced over d/R = 1e-3 .. 10, so a
     * depth that falls awkwardly between panel edges is covered too */
    for (i = 0; i <= 40; i++) {
        double d = pow(10.0, -3.0 + 0.1 * i) * R;
        pr_section_props p = ts_props(&s, d);
        CHECK_REL(p.gamma1, ts_gamma_circle(R, d), TOL(1e-10, 1e-5));
    }
    /* thin skin: gamma ~ 2 alpha lambda d / R^2 (1 - 2 d/R), PHYSICS.md */
    {
        double d = 1e-3 * R;
        pr_section_props p;
        p = ts_props(&s, d);
        CHECK_REL(p.gamma1, 2.0 * TS_ALPHA * TS_LAMBDA * d / (R * R), 3e-3);
    }
}

static void test_section_gamma_rect(void)
{
    /* square, and the Fig. 8 rectangle (b != h): gamma1 (light along d2)
     * attenuates across the width b, gamma2 (light along d1) across h */
    double sizes[2][2] = {{TS_B, TS_B}, {TS_H, TS_B}};
    int k, i;
    for (k = 0; k < 2; k++) {
        double h = sizes[k][0], b = sizes[k][1];
        pr_section s = pr_section_rect((pr_real)h, (pr_real)b);
        for (i = 0; i < TS_NRATIO; i++) {
            double d = ts_ratios[i] * h;
            pr_section_props p;
            p = ts_props(&s, d);
            CHECK_REL(p.gamma1, ts_gamma_rect(b, d), TOL(1e-10, 1e-5));
            CHECK_REL(p.gamma2, ts_gamma_rect(h, d), TOL(1e-10, 1e-5));
            if (k == 1) /* d/b too, over the same range */
            {
                d = ts_ratios[i] * b;
                p = ts_props(&s, d);
                CHECK_REL(p.gamma1, ts_gamma_rect(b, d), TOL(1e-10, 1e-5));
                CHECK_REL(p.gamma2, ts_gamma_rect(h, d), TOL(1e-10, 1e-5));
            }
        }
    }
    /* fine sweep, d/h = 1e-3 .. 10 */
    for (i = 0; i <= 40; i++) {
        double h = TS_H, b = TS_B, d = pow(10.0, -3.0 + 0.1 * i) * h;
        pr_section s = pr_section_rect((pr_real)h, (pr_real)b);
        pr_section_props p = ts_props(&s, d);
        CHECK_REL(p.gamma1, ts_gamma_rect(b, d), TOL(1e-10, 1e-5));
        CHECK_REL(p.gamma2, ts_gamma_rect(h, d), TOL(1e-10, 1e-5));
    }
    /* thin skin: gamma2 ~ 6 alpha lambda d / h^2 (1 - 2 d/h), PHYSICS.md */
    {
        double h = TS_H, d = 1e-3 * h;
        pr_section s = pr_section_rect((pr_real)h, PHOTOROD_R(TS_B));
        pr_section_props p;
        p = ts_props(&s, d);
        CHECK_REL(p.gamma2, 6.0 * TS_ALPHA * TS_LAMBDA * d / (h * h), 3e-3);
        CHECK(p.gamma1 > p.gamma2); /* the narrower side bends more easily */
    }
}

/* Fill the rule into static buffers (they are large); returns the count. */
static pr_real ts_y1[TS_CAP], ts_y2[TS_CAP], ts_w[TS_CAP];
static int ts_rule(const pr_section *s, double d, const pr_section_quad_opts *o)
{
    int n = -1, m = -2;
    CHECK(pr_section_quad_count(s, (pr_real)d, o, &n) == PR_OK);
    CHECK(n > 0 && n <= TS_CAP);
    if (n <= 0 || n > TS_CAP) return 0;
    CHECK(pr_section_quad_points(s, (pr_real)d, o, ts_y1, ts_y2, ts_w, TS_CAP, &m) == PR_OK);
    CHECK(m == n);
    return n;
}

static void test_section_quad_polynomials(void)
{
    const double pi = 3.14159265358979323846, R = TS_R, h = TS_H, b = TS_B;
    pr_section c = pr_section_circle((pr_real)R), r = pr_section_rect((pr_real)h, (pr_real)b);
    pr_section_quad_opts small;
    int i, k, n;
    small.n_skin = 2; small.n_core = 3; small.n_theta = 8; /* exact to degree 3, angles < 8 */
    for (i = 0; i < TS_NRATIO; i++) {
        for (k = 0; k < 2; k++) {
            const pr_section_quad_opts *o = k ? &small : NULL;
            double A = 0, m1 = 0, m2 = 0, m12 = 0, I1 = 0, I2 = 0, r4 = 0, wmin = 1;
            int j, inside = 1;
            /* circle: area, I1 = I2 = pi R^4/4, int r^4 dA = pi R^6/3 */
            n = ts_rule(&c, ts_ratios[i] * R, o);
            for (j = 0; j < n; j++) {
                double y1 = (double)ts_y1[j], y2 = (double)ts_y2[j], w = (double)ts_w[j];
                A += w; m1 += w * y1; m2 += w * y2; m12 += w * y1 * y2;
                I1 += w * y2 * y2; I2 += w * y1 * y1;
                r4 += w * (y1 * y1 + y2 * y2) * (y1 * y1 + y2 * y2);
                if (w < wmin) wmin = w;
                if (y1 * y1 + y2 * y2 > R * R * (1.0 + 1e-6)) inside = 0;
            }
            CHECK(wmin > 0.0);
            CHECK(inside);
            CHECK_REL(A, pi * R * R, TOL(1e-13, 1e-5));
            CHECK_NEAR(m1 / (R * R * R), 0.0, TOL(1e-14, 1e-6));
            CHECK_NEAR(m2 / (R * R * R), 0.0, TOL(1e-14, 1e-6));
            CHECK_NEAR(m12 / (R * R * R * R), 0.0, TOL(1e-14, 1e-6));
            CHECK_REL(I1, pi * R * R * R * R / 4.0, TOL(1e-13, 1e-5));
            CHECK_REL(I2, pi * R * R * R * R / 4.0, TOL(1e-13, 1e-5));
            if (!k) CHECK_REL(r4, pi * R * R * R * R * R * R / 3.0, TOL(1e-13, 1e-5));

            /* rectangle: area, I1 = h b^3/12, I2 = b h^3/12, int y1^4 = b h^5/80 */
            A = m1 = m2 = m12 = I1 = I2 = r4 = 0; wmin = 1; inside = 1;
            n = ts_rule(&r, ts_ratios[i] * h, o);
            for (j = 0; j < n; j++) {
                double y1 = (double)ts_y1[j], y2 = (double)ts_y2[j], w = (double)ts_w[j];
                A += w; m1 += w * y1; m2 += w * y2; m12 += w * y1 * y2;
                I1 += w * y2 * y2; I2 += w * y1 * y1; r4 += w * y1 * y1 * y1 * y1;
                if (w < wmin) wmin = w;
                if (fabs(y1) > 0.5 * h || fabs(y2) > 0.5 * b) inside = 0;
            }
            CHECK(wmin > 0.0);
            CHECK(inside);
            CHECK_REL(A, h * b, TOL(1e-13, 1e-5));
            CHECK_NEAR(m1 / (h * h * b), 0.0, TOL(1e-14, 1e-6));
            CHECK_NEAR(m2 / (h * b * b), 0.0, TOL(1e-14, 1e-6));
            CHECK_NEAR(m12 / (h * h * b * b), 0.0, TOL(1e-14, 1e-6));
            CHECK_REL(I1, h * b * b * b / 12.0, TOL(1e-13, 1e-5));
            CHECK_REL(I2, b * h * h * h / 12.0, TOL(1e-13, 1e-5));
            if (!k) CHECK_REL(r4, b * h * h * h * h * h / 80.0, TOL(1e-13, 1e-5));
        }
    }
}

/* kappa0 from the 2D rule and the local intensity (PHYSICS.md section 4,
 * n_c = alpha Lambda(y)): kappa0_1 = -(lambda alpha / I1) sum w Lambda y2,
 * kappa0_2 = (lambda alpha / I2) sum w Lambda y1, against the reduced model
 * kappa0 = (gamma1 Lambda2, -gamma2 Lambda1) with the closed-form gammas, for
 * light from many in-plane directions beta. */
static void test_section_quad_moments(void)
{
    const double pi = 3.14159265358979323846, Lam = 300.0;
    const double betas[] = {0.0, 0.5 * pi, pi, -0.5 * pi, 0.25 * pi, 0.3, 1.1, 2.5, -2.0, 3.0};
    const double ratios[] = {1e-3, 0.075, 1.0, 10.0};
    int shape, i, k, j;
    for (shape = 0; shape < 3; shape++) {
        double h = shape == 1 ? TS_B : TS_H, b = TS_B, R = TS_R;
        pr_section s = shape == 0 ? pr_section_circle((pr_real)R)
                                  : pr_section_rect((pr_real)h, (pr_real)b);
        double I1 = shape == 0 ? pi * R * R * R * R / 4.0 : h * b * b * b / 12.0;
        double I2 = shape == 0 ? I1 : b * h * h * h / 12.0;
        for (i = 0; i < 4; i++) {
            double d = ratios[i] * (shape == 0 ? R : h);
            double g1 = shape == 0 ? ts_gamma_circle(R, d) : ts_gamma_rect(b, d);
            double g2 = shape == 0 ? ts_gamma_circle(R, d) : ts_gamma_rect(h, d);
            int n = ts_rule(&s, d, NULL);
            for (k = 0; k < (int)(sizeof betas / sizeof betas[0]); k++) {
                double L1 = Lam * cos(betas[k]), L2 = Lam * sin(betas[k]);
                double my1 = 0, my2 = 0, k1, k2, err, scale;
                for (j = 0; j < n; j++) {
                    pr_real Ly = PHOTOROD_R(-1);
                    CHECK(pr_section_intensity(&s, (pr_real)d, ts_y1[j], ts_y2[j],
                                               (pr_real)L1, (pr_real)L2, &Ly) == PR_OK);
                    my1 += (double)ts_w[j] * (double)Ly * (double)ts_y1[j];
                    my2 += (double)ts_w[j] * (double)Ly * (double)ts_y2[j];
                }
                k1 = -(TS_LAMBDA * TS_ALPHA / I1) * my2;
                k2 = (TS_LAMBDA * TS_ALPHA / I2) * my1;
                scale = (g1 > g2 ? g1 : g2) * Lam;
                err = sqrt((k1 - g1 * L2) * (k1 - g1 * L2) + (k2 + g2 * L1) * (k2 + g2 * L1));
                /* double: the default rule's 1D error, measured <= 4e-9 over
                 * d/size = 1e-3 .. 10. float: the points y are stored in
                 * float, so the depth below the surface of a skin point is
                 * known only to ~eps size, a relative eps size/d of the skin;
                 * measured <= max(1e-6, 0.2 eps size/d) */
                CHECK_NEAR(err / scale, 0.0, TOL(1e-8, 2e-6 + 6e-8 / ratios[i]));
            }
        }
    }
}

static void test_section_intensity_signs(void)
{
    const double e = 2.718281828459045, Lam = 300.0, d = 0.56e-6;
    double h = TS_H, b = TS_B, R = TS_R;
    pr_section r = pr_section_rect((pr_real)h, (pr_real)b), c = pr_section_circle((pr_real)R);
    pr_real v = PHOTOROD_R(-1);
    pr_real pd = (pr_real)d, pL = (pr_real)Lam, H = (pr_real)(0.5 * h), B = (pr_real)(0.5 * b);
    pr_real Rr = (pr_real)R, z = PHOTOROD_R(0);
    double s45 = 0.70710678118654752;

    /* rectangle, light along +d1 lights the face y1 = -h/2 */
    CHECK(pr_section_intensity(&r, pd, -H, z, pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam, TOL(1e-15, 1e-6));
    CHECK(pr_section_intensity(&r, pd, -H + pd, PHOTOROD_R(3e-6), pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam / e, TOL(1e-14, 1e-5));
    CHECK(pr_section_intensity(&r, pd, H, z, pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam * exp(-h / d), TOL(1e-12, 1e-4));
    /* along -d1: the mirror, from the face at +h/2 */
    CHECK(pr_section_intensity(&r, pd, H, z, -pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam, TOL(1e-15, 1e-6));
    CHECK(pr_section_intensity(&r, pd, -H, z, -pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam * exp(-h / d), TOL(1e-12, 1e-4));
    /* along +d2 lights y2 = -b/2, along -d2 lights y2 = +b/2 */
    CHECK(pr_section_intensity(&r, pd, z, -B, z, pL, &v) == PR_OK);
    CHECK_REL(v, Lam, TOL(1e-15, 1e-6));
    CHECK(pr_section_intensity(&r, pd, z, B, z, -pL, &v) == PR_OK);
    CHECK_REL(v, Lam, TOL(1e-15, 1e-6));
    /* oblique light (3, -4): each lit face with its projected intensity;
     * the corner (-h/2, +b/2) is on both lit faces */
    CHECK(pr_section_intensity(&r, pd, -H, B, PHOTOROD_R(3), PHOTOROD_R(-4), &v) == PR_OK);
    CHECK_REL(v, 7.0, TOL(1e-15, 1e-6));
    CHECK(pr_section_intensity(&r, pd, H, -B, PHOTOROD_R(3), PHOTOROD_R(-4), &v) == PR_OK);
    CHECK_REL(v, 3.0 * exp(-h / d) + 4.0 * exp(-b / d), TOL(1e-12, 1e-4));
    /* no light, no intensity */
    CHECK(pr_section_intensity(&r, pd, z, z, z, z, &v) == PR_OK);
    CHECK(v == PHOTOROD_R(0));

    /* circle, light along +d1: the lit half is y1 < 0 */
    CHECK(pr_section_intensity(&c, pd, -Rr, z, pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam, TOL(1e-15, 1e-6));
    CHECK(pr_section_intensity(&c, pd, -(Rr - pd), z, pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam / e, TOL(1e-14, 1e-5));
    CHECK(pr_section_intensity(&c, pd, Rr, z, pL, z, &v) == PR_OK);
    CHECK(v == PHOTOROD_R(0));                       /* dark half */
    CHECK(pr_section_intensity(&c, pd, PHOTOROD_R(0.5) * Rr, PHOTOROD_R(0.5) * Rr, pL, z, &v) == PR_OK);
    CHECK(v == PHOTOROD_R(0));                       /* dark half, inside */
    CHECK(pr_section_intensity(&c, pd, z, Rr, pL, z, &v) == PR_OK);
    CHECK_NEAR(v, 0.0, TOL(1e-12, 1e-4));            /* shadow boundary: sin 0 */
    /* 45 degrees past the shadow boundary: sin(theta) = 1/sqrt 2 */
    CHECK(pr_section_intensity(&c, pd, -(pr_real)s45 * Rr, (pr_real)s45 * Rr, pL, z, &v) == PR_OK);
    CHECK_REL(v, Lam * s45, TOL(1e-14, 1e-5));
    /* light along -d2: the lit side is y2 > 0 */
    CHECK(pr_section_intensity(&c, pd, z, Rr, z, -pL, &v) == PR_OK);
    CHECK_REL(v, Lam, TOL(1e-15, 1e-6));
    CHECK(pr_section_intensity(&c, pd, z, -Rr, z, -pL, &v) == PR_OK);
    CHECK(v == PHOTOROD_R(0));
    /* oblique light (3, 4), Lambda_perp = 5, hits the point -R (3, 4)/5 head on */
    CHECK(pr_section_intensity(&c, pd, -PHOTOROD_R(0.6) * Rr, -PHOTOROD_R(0.8) * Rr,
                               PHOTOROD_R(3), PHOTOROD_R(4), &v) == PR_OK);
    CHECK_REL(v, 5.0, TOL(1e-14, 1e-5));
    CHECK(pr_section_intensity(&c, pd, PHOTOROD_R(0.6) * Rr, PHOTOROD_R(0.8) * Rr,
                               PHOTOROD_R(3), PHOTOROD_R(4), &v) == PR_OK);
    CHECK(v == PHOTOROD_R(0));
    /* the centre, where the angle is undefined, gets 0 */
    CHECK(pr_section_intensity(&c, pd, z, z, pL, z, &v) == PR_OK);
    CHECK(v == PHOTOROD_R(0));
}

static void test_section_args(void)
{
    pr_section c = pr_section_circle(PHOTOROD_R(7.5e-6)), bad;
    pr_section_props p;
    pr_section_quad_opts o;
    pr_real d = PHOTOROD_R(0.56e-6), nan = (pr_real)NAN, inf = (pr_real)HUGE_VAL, v;
    pr_real y1[8], y2[8], w[8];
    int n = 0, m = 0;

    CHECK(pr_section_properties(NULL, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), NULL) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, PHOTOROD_R(0), PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, -d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, nan, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, inf, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, d, nan, PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    CHECK(pr_section_properties(&c, d, PHOTOROD_R(1e-3), inf, &p) == PR_ERR_ARG);
    bad = c; bad.R = PHOTOROD_R(0);
    CHECK(pr_section_properties(&bad, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    bad.R = nan;
    CHECK(pr_section_properties(&bad, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    bad = pr_section_rect(PHOTOROD_R(1e-5), -PHOTOROD_R(1e-5));
    CHECK(pr_section_properties(&bad, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    bad = pr_section_rect(inf, PHOTOROD_R(1e-5));
    CHECK(pr_section_properties(&bad, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);
    bad = c; bad.shape = 7;
    CHECK(pr_section_properties(&bad, d, PHOTOROD_R(1e-3), PHOTOROD_R(0.05), &p) == PR_ERR_ARG);

    /* defaults: zero fields filled in, others kept */
    o.n_skin = 0; o.n_core = 5; o.n_theta = 0;
    o = pr_section_quad_defaults(&o);
    CHECK(o.n_skin == 6 && o.n_core == 5 && o.n_theta == 64);
    o = pr_section_quad_defaults(NULL);
    CHECK(o.n_skin == 6 && o.n_core == 6 && o.n_theta == 64);

    CHECK(pr_section_quad_count(NULL, d, NULL, &n) == PR_ERR_ARG);
    CHECK(pr_section_quad_count(&c, d, NULL, NULL) == PR_ERR_ARG);
    CHECK(pr_section_quad_count(&c, PHOTOROD_R(0), NULL, &n) == PR_ERR_ARG);
    CHECK(n == 0);
    o.n_skin = -1; o.n_core = 0; o.n_theta = 0;
    CHECK(pr_section_quad_count(&c, d, &o, &n) == PR_ERR_ARG);
    o.n_skin = PR_SECTION_GL_MAX + 1;
    CHECK(pr_section_quad_count(&c, d, &o, &n) == PR_ERR_ARG);
    o.n_skin = 0; o.n_core = PR_SECTION_GL_MAX + 1;
    CHECK(pr_section_quad_count(&c, d, &o, &n) == PR_ERR_ARG);
    o.n_core = 0; o.n_theta = 2;
    CHECK(pr_section_quad_count(&c, d, &o, &n) == PR_ERR_ARG);
    o.n_theta = 65; /* odd: the antipodal symmetry would be lost */
    CHECK(pr_section_quad_count(&c, d, &o, &n) == PR_ERR_ARG);
    o.n_theta = PR_SECTION_THETA_MAX + 2;
    CHECK(pr_section_quad_count(&c, d, &o, &n) == PR_ERR_ARG);

    /* a tiny rule: with d = R no skin panel fits (the first would end at
     * depth d = R), so 1 core point times 4 angles -> count 4 */
    o.n_skin = 1; o.n_core = 1; o.n_theta = 4;
    CHECK(pr_section_quad_count(&c, PHOTOROD_R(7.5e-6), &o, &n) == PR_OK);
    CHECK(n == 4);
    CHECK(pr_section_quad_points(&c, PHOTOROD_R(7.5e-6), &o, y1, y2, w, 3, &m) == PR_ERR_ARG);
    CHECK(m == 0);
    CHECK(pr_section_quad_points(&c, PHOTOROD_R(7.5e-6), &o, NULL, y2, w, 8, &m) == PR_ERR_ARG);
    w[4] = PHOTOROD_R(-7);
    CHECK(pr_section_quad_points(&c, PHOTOROD_R(7.5e-6), &o, y1, y2, w, 8, NULL) == PR_OK);
    CHECK(w[4] == PHOTOROD_R(-7)); /* nothing written past the count */
    CHECK(pr_section_quad_points(&c, PHOTOROD_R(7.5e-6), &o, y1, y2, w, 4, &m) == PR_OK);
    CHECK(m == 4);

    v = PHOTOROD_R(5);
    CHECK(pr_section_intensity(&c, d, nan, PHOTOROD_R(0), PHOTOROD_R(1), PHOTOROD_R(0), &v) == PR_ERR_ARG);
    CHECK(v == PHOTOROD_R(0));
    CHECK(pr_section_intensity(&c, d, PHOTOROD_R(0), PHOTOROD_R(0), inf, PHOTOROD_R(0), &v) == PR_ERR_ARG);
    CHECK(pr_section_intensity(&c, -d, PHOTOROD_R(0), PHOTOROD_R(0), PHOTOROD_R(1), PHOTOROD_R(0), &v) == PR_ERR_ARG);
    CHECK(pr_section_intensity(NULL, d, PHOTOROD_R(0), PHOTOROD_R(0), PHOTOROD_R(1), PHOTOROD_R(0), &v) == PR_ERR_ARG);
    CHECK(pr_section_intensity(&c, d, PHOTOROD_R(0), PHOTOROD_R(0), PHOTOROD_R(1), PHOTOROD_R(0), NULL) == PR_ERR_ARG);
}

/* Functions in this file:
 *   test_section_geometry_circle   A, I1, I2, J of a circle
 *   test_section_geometry_rect     A, I1, I2, J of rectangles and a square
 *   test_section_gamma_circle      gamma vs closed form, d/R = 1e-3 .. 10
 *   test_section_gamma_rect        gamma1 (uses b), gamma2 (uses h), square and b != h
 *   test_section_quad_polynomials  2D rule: area, first and second moments exact
 *   test_section_quad_moments      2D rule + local intensity = reduced model, any beta
 *   test_section_intensity_signs   lit faces, mirror, dark half, oblique light
 *   test_section_args              PR_ERR_ARG cases, defaults, capacity
 */
