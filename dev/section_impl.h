
/* ==== cross-sections ========================================================
 * Geometry (A, I1, I2, J), the photo-curvature coefficients gamma1, gamma2,
 * the 2D quadrature rule the full cis-density model carries n_c on, and the
 * local intensity Lambda(y). Conventions: PHYSICS.md sections 3 and 4.
 *
 * Why quadrature with graded panels: light is absorbed in a skin of depth d
 * (Beer's law), d/R = 0.075 for the seed's fiber and as thin as 1e-3 in a
 * sweep. A rule spread evenly over the section would put almost no points in
 * the skin. So every 1D rule here is built from Gauss-Legendre panels whose
 * widths grow geometrically from the lit face, d, 2d, 4d, ..., until the skin
 * is 63 d deep (exp(-63) ~ 4e-28, nothing left to resolve) or the panels
 * reach the middle; one "core" panel covers what remains. Each panel sees an
 * exponential that decays by at most a factor e^(width/d) across it, and a
 * panel that is wide sits deep, where the integrand is already small, so a
 * fixed order per panel gives a uniform relative accuracy for any d.      */

/* panels graded from one face: widths d, 2d, ..., 32 d; the skin is 63 d deep */
enum { PR__SECTION_SKIN_PANELS = 6 };
/* the most points a one-face ("half") rule can have */
enum { PR__SECTION_HALF_MAX = (PR__SECTION_SKIN_PANELS + 1) * PR_SECTION_GL_MAX };
/* Gauss order pr_section_properties uses in each panel. The n-point error
 * bound for exp(-x) on a panel of width t is t^(2n+1) (n!)^4/((2n+1)(2n)!^3)
 * times the value at the panel start; for n = 16 it is 2e-15 on the widest
 * panel that still matters (16 d wide, 15 d deep): gamma to rounding. */
enum { PR__SECTION_PROPS_ORDER = 16 };
/* Defaults of pr_section_quad_opts. Measured: Gauss order 6 puts the
 * 1D error below 4e-9 for d/size >= 1e-3 (6e-10 at the seed's d/R = 0.075);
 * 64 angles leave the linear law exact (see pr_section_quad_points) and the
 * saturating law within 4e-6 at alpha Lambda = 0.3. Seed fiber: 1536 points. */
enum { PR__SECTION_N_SKIN = 6, PR__SECTION_N_CORE = 6, PR__SECTION_N_THETA = 64 };

PHOTOROD_DEF pr_section pr_section_circle(pr_real R)
{
    pr_section s;
    s.shape = PR_SECTION_CIRCLE; s.R = R; s.h = PHOTOROD_R(0); s.b = PHOTOROD_R(0);
    return s;
}
PHOTOROD_DEF pr_section pr_section_rect(pr_real h, pr_real b)
{
    pr_section s;
    s.shape = PR_SECTION_RECT; s.R = PHOTOROD_R(0); s.h = h; s.b = b;
    return s;
}

/* Finite and positive. x - x is 0 for every finite x and NaN for Inf or NaN. */
static int pr__section_positive(pr_real x)
{
    return (x - x) == PHOTOROD_R(0) && x > PHOTOROD_R(0);
}
static int pr__section_finite(pr_real x) { return (x - x) == PHOTOROD_R(0); }

static int pr__section_valid(const pr_section *sec)
{
    if (!sec) return 0;
    if (sec->shape == PR_SECTION_CIRCLE) return pr__section_positive(sec->R);
    if (sec->shape == PR_SECTION_RECT)
        return pr__section_positive(sec->h) && pr__section_positive(sec->b);
    return 0;
}

/* Legendre polynomial P_n(z) and its derivative, by the three-term recurrence
 * j P_j = (2j - 1) z P_{j-1} - (j - 1) P_{j-2}; P_n' = n (z P_n - P_{n-1}) / (z^2 - 1)
 * (|z| < 1 at every root, so the division is safe). */
static void pr__section_legendre(int n, pr_real z, pr_real *p, pr_real *dp)
{
    pr_real p0 = PHOTOROD_R(1), p1 = z;
    int j;
    for (j = 2; j <= n; j++) {
        pr_real p2 = ((PHOTOROD_R(2) * (pr_real)j - PHOTOROD_R(1)) * z * p1
                      - ((pr_real)j - PHOTOROD_R(1)) * p0) / (pr_real)j;
        p0 = p1;
        p1 = p2;
    }
    *p = p1;
    *dp = (pr_real)n * (z * p1 - p0) / (z * z - PHOTOROD_R(1));
}

/* n-point Gauss-Legendre rule on [-1, 1], nodes ascending. Newton's method on
 * P_n from the asymptotic guess cos(pi (i + 3/4) / (n + 1/2)) converges in a
 * few steps for n <= 32; computing the positive roots and mirroring them makes
 * the rule exactly symmetric, so odd moments vanish. Weights
 * w = 2 / ((1 - z^2) P_n'(z)^2). */
static void pr__section_gauss_legendre(int n, pr_real *x, pr_real *w)
{
    int m = n / 2, i, it;
    pr_real p, dp;
    for (i = 0; i < m; i++) {
        pr_real z = PHOTOROD_COS(PHOTOROD_PI * ((pr_real)i + PHOTOROD_R(0.75))
                                 / ((pr_real)n + PHOTOROD_R(0.5)));
        for (it = 0; it < 100; it++) {
            pr_real dz;
            pr__section_legendre(n, z, &p, &dp);
            dz = p / dp;
            z -= dz;
            if (PHOTOROD_FABS(dz) <= PHOTOROD_R(2) * PHOTOROD_EPS) break;
        }
        pr__section_legendre(n, z, &p, &dp);
        x[n - 1 - i] = z;
        x[i] = -z;
        w[i] = w[n - 1 - i] = PHOTOROD_R(2) / ((PHOTOROD_R(1) - z * z) * dp * dp);
    }
    if (n % 2) { /* the middle root of an odd order is exactly 0 */
        pr__section_legendre(n, PHOTOROD_R(0), &p, &dp);
        x[m] = PHOTOROD_R(0);
        w[m] = PHOTOROD_R(2) / (dp * dp);
    }
}

/* How many skin panels fit in a 1D domain that extends `extent` from the lit
 * face: panel k spans depths [(2^k - 1) d, (2^(k+1) - 1) d]; a panel is added
 * only if it ends short of `extent`, so the core panel is never empty. */
static int pr__section_skin_panels(pr_real extent, pr_real depth)
{
    pr_real edge = PHOTOROD_R(0), width = depth;
    int k = 0;
    while (k < PR__SECTION_SKIN_PANELS && edge + width < extent) {
        edge += width;
        width *= PHOTOROD_R(2);
        k++;
    }
    return k;
}

static int pr__section_half_count(pr_real extent, pr_real depth, int n_skin, int n_core)
{
    return pr__section_skin_panels(extent, depth) * n_skin + n_core;
}

/* Gauss-Legendre on [a, b], appended at s + k, ws + k; returns the new k. */
static int pr__section_panel(pr_real a, pr_real b, int n, const pr_real *gx,
                             const pr_real *gw, pr_real *s, pr_real *ws, int k)
{
    pr_real mid = PHOTOROD_R(0.5) * (a + b), half = PHOTOROD_R(0.5) * (b - a);
    int i;
    for (i = 0; i < n; i++) {
        s[k] = mid + half * gx[i];
        ws[k] = half * gw[i];
        k++;
    }
    return k;
}

/* The "half rule": a 1D rule for int_0^extent g(s) ds, s the depth below one
 * lit face, graded toward s = 0 (see the top of this section). Writes
 * pr__section_half_count(...) depths s[] and weights ws[]; returns that count. */
static int pr__section_half_rule(pr_real extent, pr_real depth, int n_skin, int n_core,
                                 pr_real *s, pr_real *ws)
{
    pr_real gx[PR_SECTION_GL_MAX], gw[PR_SECTION_GL_MAX];
    pr_real edge = PHOTOROD_R(0), width = depth;
    int npanel = pr__section_skin_panels(extent, depth), k = 0, p;
    pr__section_gauss_legendre(n_skin, gx, gw);
    for (p = 0; p < npanel; p++) {
        k = pr__section_panel(edge, edge + width, n_skin, gx, gw, s, ws, k);
        edge += width;
        width *= PHOTOROD_R(2);
    }
    pr__section_gauss_legendre(n_core, gx, gw);
    return pr__section_panel(edge, extent, n_core, gx, gw, s, ws, k);
}

/* Rectangle, light along +d1 (PHYSICS.md section 4): f_1 = exp(-u/d) with
 * u = y1 + h/2 the depth below the lit face, and
 *   M(h) = int_{-h/2}^{h/2} y1 f_1 dy1 = int_0^h (u - h/2) exp(-u/d) du  (< 0).
 * For d >~ h the integrand nearly cancels (exp(-u/d) ~ 1 and the mean of
 * u - h/2 is 0), losing digits, badly in float. Since int (u - h/2) du = 0 we
 * may subtract the mid value, M = int v (exp(-u/d) - exp(-h/(2d))) du with
 * v = u - h/2, and write the difference with expm1 so it is accurate:
 *   v >= 0:  exp(-h/(2d)) expm1(-v/d)        (both factors <= 1)
 *   v <  0: -exp(-u/d) expm1(v/d)            (never overflows)
 * The integrand v (...) is then <= 0 everywhere: no cancellation at all. */
static pr_real pr__section_rect_moment(pr_real h, pr_real depth)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    pr_real sum = PHOTOROD_R(0), half = PHOTOROD_R(0.5) * h;
    pr_real emid = PHOTOROD_EXP(-half / depth);
    int n = pr__section_half_rule(h, depth, PR__SECTION_PROPS_ORDER, PR__SECTION_PROPS_ORDER, s, ws);
    int k;
    for (k = 0; k < n; k++) {
        pr_real v = s[k] - half, diff;
        if (v >= PHOTOROD_R(0))
            diff = emid * PHOTOROD_EXPM1(-v / depth);
        else
            diff = -PHOTOROD_EXP(-s[k] / depth) * PHOTOROD_EXPM1(v / depth);
        sum += ws[k] * v * diff;
    }
    return sum;
}

/* Circle, light along +d1 (PHYSICS.md section 4, seed eq. s2): on the lit half
 * y1 = -r sin(theta), theta in [0, pi], f = sin(theta) exp(-(R - r)/d), so
 *   int f y1 dA = -int_0^pi sin^2(theta) dtheta int_0^R r^2 exp(-(R - r)/d) dr
 *              = -(pi/2) K.
 * The angular factor pi/2 is exact; K is the hard, skin-confined part, done
 * with the half rule in the depth s = R - r. */
static pr_real pr__section_circle_radial(pr_real R, pr_real depth)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    pr_real sum = PHOTOROD_R(0);
    int n = pr__section_half_rule(R, depth, PR__SECTION_PROPS_ORDER, PR__SECTION_PROPS_ORDER, s, ws);
    int k;
    for (k = 0; k < n; k++) {
        pr_real r = R - s[k];
        sum += ws[k] * r * r * PHOTOROD_EXP(-s[k] / depth);
    }
    return sum;
}

/* Saint-Venant torsion constant of an a x c rectangle, a >= c (Timoshenko):
 *   J = a c^3 [1/3 - (64/pi^5)(c/a) sum_{k odd} tanh(k pi a/(2c)) / k^5].
 * The series converges only like 1/k^4; instead write tanh = 1 - (1 - tanh):
 * sum_{k odd} 1/k^5 = (1 - 2^-5) zeta(5) = 1.0045237627951396..., and
 * 1 - tanh(x) = 2 e^{-2x} / (1 + e^{-2x}) falls by e^{-2 pi a/c} <= 0.0019
 * per term, so a handful of terms reach rounding. Square: 0.1405770 a^4. */
static pr_real pr__section_rect_torsion(pr_real h, pr_real b)
{
    pr_real a = h > b ? h : b, c = h > b ? b : h, q = c / a;
    pr_real tail = PHOTOROD_R(0);
    int k;
    for (k = 1; k < 200; k += 2) {
        pr_real kr = (pr_real)k;
        pr_real e = PHOTOROD_EXP(-kr * PHOTOROD_PI / q); /* e^{-2x}, x = k pi a/(2c) */
        pr_real term = PHOTOROD_R(2) * e / (PHOTOROD_R(1) + e) / (kr * kr * kr * kr * kr);
        tail += term;
        if (term <= PHOTOROD_EPS * PHOTOROD_R(1e-3)) break;
    }
    return a * c * c * c * (PHOTOROD_R(1) / PHOTOROD_R(3)
        - PHOTOROD_R(64) / (PHOTOROD_PI * PHOTOROD_PI * PHOTOROD_PI * PHOTOROD_PI * PHOTOROD_PI)
          * q * (PHOTOROD_R(1.0045237627951396161) - tail));
}

PHOTOROD_DEF int pr_section_properties(const pr_section *sec, pr_real depth,
                                       pr_real alpha, pr_real lambda,
                                       pr_section_props *out)
{
    pr_section_props p;
    pr_real al;
    if (!pr__section_valid(sec) || !out || !pr__section_positive(depth)
        || !pr__section_finite(alpha) || !pr__section_finite(lambda))
        return PR_ERR_ARG;
    al = alpha * lambda;
    if (sec->shape == PR_SECTION_CIRCLE) {
        pr_real R = sec->R, R2 = R * R;
        p.area = PHOTOROD_PI * R2;
        p.I1 = p.I2 = PHOTOROD_R(0.25) * PHOTOROD_PI * R2 * R2;
        p.J = PHOTOROD_R(0.5) * PHOTOROD_PI * R2 * R2;
        /* gamma = -(alpha lambda / I) int f y dA = (alpha lambda / I)(pi/2) K,
         * the same about both axes by symmetry */
        p.gamma1 = p.gamma2 = al * PHOTOROD_R(0.5) * PHOTOROD_PI
                              * pr__section_circle_radial(R, depth) / p.I1;
    } else {
        pr_real h = sec->h, b = sec->b;
        p.area = h * b;
        p.I1 = h * b * b * b / PHOTOROD_R(12);
        p.I2 = b * h * h * h / PHOTOROD_R(12);
        p.J = pr__section_rect_torsion(h, b);
        /* light along d1 varies across h only: int f_1 y1 dA = b M(h);
         * light along d2 across b: int f_2 y2 dA = h M(b) */
        p.gamma2 = -al * b * pr__section_rect_moment(h, depth) / p.I2;
        p.gamma1 = -al * h * pr__section_rect_moment(b, depth) / p.I1;
    }
    *out = p;
    return PR_OK;
}

PHOTOROD_DEF pr_section_quad_opts pr_section_quad_defaults(const pr_section_quad_opts *opts)
{
    pr_section_quad_opts o;
    o.n_skin = o.n_core = o.n_theta = 0;
    if (opts) o = *opts;
    if (o.n_skin == 0) o.n_skin = PR__SECTION_N_SKIN;
    if (o.n_core == 0) o.n_core = PR__SECTION_N_CORE;
    if (o.n_theta == 0) o.n_theta = PR__SECTION_N_THETA;
    return o;
}

/* Validate and count; *o gets the resolved opts. Counts stay far below
 * INT_MAX: at most 224 radial points times 2^20 angles, or 448^2. */
static int pr__section_quad_setup(const pr_section *sec, pr_real depth,
                                  const pr_section_quad_opts *opts,
                                  pr_section_quad_opts *o, int *count)
{
    *o = pr_section_quad_defaults(opts);
    if (!pr__section_valid(sec) || !pr__section_positive(depth)) return PR_ERR_ARG;
    if (o->n_skin < 1 || o->n_skin > PR_SECTION_GL_MAX
        || o->n_core < 1 || o->n_core > PR_SECTION_GL_MAX
        || o->n_theta < 4 || o->n_theta > PR_SECTION_THETA_MAX || o->n_theta % 2)
        return PR_ERR_ARG;
    if (sec->shape == PR_SECTION_CIRCLE)
        *count = pr__section_half_count(sec->R, depth, o->n_skin, o->n_core) * o->n_theta;
    else
        *count = 4 * pr__section_half_count(PHOTOROD_R(0.5) * sec->h, depth, o->n_skin, o->n_core)
                   * pr__section_half_count(PHOTOROD_R(0.5) * sec->b, depth, o->n_skin, o->n_core);
    return PR_OK;
}

PHOTOROD_DEF int pr_section_quad_count(const pr_section *sec, pr_real depth,
                                       const pr_section_quad_opts *opts, int *count)
{
    pr_section_quad_opts o;
    int n = 0, err;
    if (!count) return PR_ERR_ARG;
    err = pr__section_quad_setup(sec, depth, opts, &o, &n);
    *count = err == PR_OK ? n : 0;
    return err;
}

/* A full 1D rule over [-H, H] graded toward both faces: the half rule of
 * extent H mirrored, y = -H + s for the face at -H and y = H - s for the face
 * at +H (each face keeps its own full resolution). Returns the count. */
static int pr__section_two_face_rule(pr_real H, pr_real depth, int n_skin, int n_core,
                                     pr_real *y, pr_real *wy)
{
    pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
    int n = pr__section_half_rule(H, depth, n_skin, n_core, s, ws), k;
    for (k = 0; k < n; k++) {
        y[k] = s[k] - H;
        y[2 * n - 1 - k] = H - s[k];
        wy[k] = wy[2 * n - 1 - k] = ws[k];
    }
    return 2 * n;
}

PHOTOROD_DEF int pr_section_quad_points(const pr_section *sec, pr_real depth,
                                        const pr_section_quad_opts *opts,
                                        pr_real *y1, pr_real *y2, pr_real *w,
                                        int capacity, int *count)
{
    pr_section_quad_opts o;
    int n = 0, err, i, j;
    if (count) *count = 0;
    if (!y1 || !y2 || !w) return PR_ERR_ARG;
    err = pr__section_quad_setup(sec, depth, opts, &o, &n);
    if (err != PR_OK) return err;
    if (capacity < n) return PR_ERR_ARG;

    if (sec->shape == PR_SECTION_RECT) {
        /* tensor product: light from any direction is a sum of two face
         * profiles, each varying along one axis only (PHYSICS.md section 4) */
        pr_real a[2 * PR__SECTION_HALF_MAX], wa[2 * PR__SECTION_HALF_MAX];
        pr_real c[2 * PR__SECTION_HALF_MAX], wc[2 * PR__SECTION_HALF_MAX];
        int na = pr__section_two_face_rule(PHOTOROD_R(0.5) * sec->h, depth, o.n_skin, o.n_core, a, wa);
        int nc = pr__section_two_face_rule(PHOTOROD_R(0.5) * sec->b, depth, o.n_skin, o.n_core, c, wc);
        for (i = 0; i < na; i++)
            for (j = 0; j < nc; j++) {
                y1[i * nc + j] = a[i];
                y2[i * nc + j] = c[j];
                w[i * nc + j] = wa[i] * wc[j];
            }
    } else {
        /* polar grid: r = R - s from the half rule in the depth s, times the
         * trapezoid rule in theta, which is spectrally accurate for smooth
         * periodic integrands; the area element is r dr dtheta.
         * The circle's Lambda(y) has a kink at the shadow boundary, which
         * moves with the light, and a kink costs the trapezoid rule its
         * spectral accuracy (O(1/n^2) for odd n_theta, measured). But with
         * n_theta even the grid is symmetric under y -> -y (the second half
         * of the angles stored as exact negatives of the first), so a first
         * moment sums pairs w (Lambda(y) - Lambda(-y)) y, and since
         * max(0, x) - max(0, -x) = x,
         *   Lambda(y) - Lambda(-y) = -(y1 Lambda1 + y2 Lambda2)/r e^{-(R-r)/d},
         * a smooth function: the linear-law kappa0 is exact in theta for any
         * even n_theta >= 4. A nonlinear n_c (the saturating law) keeps a
         * kink and converges like 1/n_theta^3. */
        pr_real s[PR__SECTION_HALF_MAX], ws[PR__SECTION_HALF_MAX];
        int nr = pr__section_half_rule(sec->R, depth, o.n_skin, o.n_core, s, ws);
        int nt = o.n_theta, half = nt / 2;
        pr_real dtheta = PHOTOROD_R(2) * PHOTOROD_PI / (pr_real)nt;
        /* unit circle in row 0 first, then each row i >= 1 scaled from it,
         * row 0 last */
        for (j = 0; j < half; j++) {
            pr_real t = dtheta * (pr_real)j;
            y1[j] = PHOTOROD_COS(t);
            y2[j] = PHOTOROD_SIN(t);
            y1[j + half] = -y1[j];
            y2[j + half] = -y2[j];
        }
        for (i = nr - 1; i >= 0; i--) {
            pr_real r = sec->R - s[i], wi = ws[i] * r * dtheta;
            for (j = 0; j < nt; j++) {
                y1[i * nt + j] = r * y1[j];
                y2[i * nt + j] = r * y2[j];
                w[i * nt + j] = wi;
            }
        }
    }
    if (count) *count = n;
    return PR_OK;
}

/* Beer's law below a face: exp(-s/d), the depth s clamped at 0 so f <= 1
 * for points on the surface that rounding put marginally outside. */
static pr_real pr__section_beer(pr_real s, pr_real depth)
{
    return PHOTOROD_EXP(-(s > PHOTOROD_R(0) ? s : PHOTOROD_R(0)) / depth);
}

PHOTOROD_DEF int pr_section_intensity(const pr_section *sec, pr_real depth,
                                      pr_real y1, pr_real y2,
                                      pr_real Lambda1, pr_real Lambda2,
                                      pr_real *out)
{
    pr_real L = PHOTOROD_R(0);
    if (out) *out = PHOTOROD_R(0);
    if (!out || !pr__section_valid(sec) || !pr__section_positive(depth)
        || !pr__section_finite(y1) || !pr__section_finite(y2)
        || !pr__section_finite(Lambda1) || !pr__section_finite(Lambda2))
        return PR_ERR_ARG;
    if (sec->shape == PR_SECTION_RECT) {
        /* PHYSICS.md section 4: sum_j |Lambda_j| f_j; light along +d_j
         * (Lambda_j > 0) enters through the face at -h/2 (or -b/2) */
        pr_real H = PHOTOROD_R(0.5) * sec->h, B = PHOTOROD_R(0.5) * sec->b;
        if (Lambda1 > PHOTOROD_R(0)) L += Lambda1 * pr__section_beer(y1 + H, depth);
        else if (Lambda1 < PHOTOROD_R(0)) L -= Lambda1 * pr__section_beer(H - y1, depth);
        if (Lambda2 > PHOTOROD_R(0)) L += Lambda2 * pr__section_beer(y2 + B, depth);
        else if (Lambda2 < PHOTOROD_R(0)) L -= Lambda2 * pr__section_beer(B - y2, depth);
    } else {
        /* PHYSICS.md section 4: Lambda_perp sin(theta) exp(-(R - r)/d) on the
         * lit half. With e = (Lambda1, Lambda2)/Lambda_perp the in-plane light
         * direction, the lit half is y . e < 0 and sin(theta) = -(y . e)/r, so
         * Lambda_perp sin(theta) = -(y1 Lambda1 + y2 Lambda2)/r: no angle, no
         * normalisation needed. At r = 0 the angle is undefined; return 0. */
        pr_real r = PHOTOROD_SQRT(y1 * y1 + y2 * y2);
        pr_real proj = -(y1 * Lambda1 + y2 * Lambda2);
        if (proj > PHOTOROD_R(0) && r > PHOTOROD_R(0))
            L = proj / r * pr__section_beer(sec->R - r, depth);
    }
    *out = L;
    return PR_OK;
}
