/* Tests of the banded LU solver: pr_band_ldab, pr_band_add, pr_band_factor,
 * pr_band_solve.  Include after photorod.h (with the implementation) and
 * tests/test_util.h.
 *
 * Every check compares against a reference computed in double, whatever
 * pr_real is: the band matrix is assembled in pr_real, and the reference
 * (a plain dense Gaussian elimination with partial pivoting) is run on the
 * double values of exactly those rounded entries, so the comparison measures
 * the solver's error and not the rounding of the input.
 *
 * Tolerances:
 *   relative residual ||A x - b|| / (||A|| ||x||) (infinity norms), a
 *   backward error: TOL(1e-12, 1e-4).  Stable elimination gives about
 *   (kl + ku) eps, i.e. ~1e-15 / ~1e-6, so this is generous but would still
 *   catch any real bug (a wrong entry or pivot gives O(1)).
 *   solution agreement with the dense solution, ||x - x_dense|| / ||x_dense||:
 *   a forward error, bounded by cond(A) times the backward error, so the
 *   test matrices are built well conditioned: cond < 4 (kl + ku) for
 *   tband_fill_pivoted, cond ~1e1..5e4 (estimated) for the KKT systems and
 *   the small generic ones.  TOL(1e-10, 1e-3); observed worst 2e-14 in
 *   double and 2e-5 in float.
 *
 * Singularity tests use exactly singular matrices (a zero column, equal
 * rows, dependent constraints) and expect PR_ERR_SINGULAR in both
 * precisions; the threshold is documented at pr_band_factor.  Measured with
 * the threshold disabled: the dependent-constraint KKT matrices give a
 * smallest |pivot| / max|A| of at most 1.1e-16 (double) and 9e-8 (float),
 * against thresholds of (kl + ku + 1) eps ~ 3e-15 and 1.6e-6, while every
 * nonsingular test matrix has a smallest ratio >= 1.3e-4.
 */
#include <stdlib.h>
#include <string.h>
#include <limits.h>

/* worst values seen over all solves, for the driver to print */
static double tband_worst_relres;
static double tband_worst_diff;

#define TBAND_RELRES_TOL TOL(1e-12, 1e-4)
#define TBAND_DIFF_TOL TOL(1e-10, 1e-3)

/* ---- deterministic PRNG (splitmix64), no rand() ---- */

typedef struct {
    unsigned long long s;
} tband_rng;

static double tband_unif(tband_rng *g) /* uniform in [-1, 1) */
{
    unsigned long long z = (g->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* ---- a band system under test ---- */

typedef struct {
    int n, kl, ku, ldab;
    pr_real *ab;  /* band storage, factored in place */
    pr_real *ab0; /* A as assembled, for residuals and the dense reference */
    int *ipiv;
} tband_sys;

static int tband_inband(const tband_sys *s, int i, int j)
{
    return i >= 0 && j >= 0 && i < s->n && j < s->n && i - j <= s->kl &&
           j - i <= s->ku;
}

static size_t tband_at(const tband_sys *s, int i, int j)
{
    return (size_t)(s->kl + s->ku + i - j) + (size_t)j * (size_t)s->ldab;
}

/* Every storage slot starts as NaN except the true entries of A, which start
 * at 0: any read of the workspace rows, the corners or extra rows by the
 * solver would then poison the result and fail the tests. */
static int tband_alloc(tband_sys *s, int n, int kl, int ku, int extra_rows)
{
    size_t k, len;
    int i, j;
    s->n = n;
    s->kl = kl;
    s->ku = ku;
    s->ldab = pr_band_ldab(kl, ku) + extra_rows;
    len = (size_t)s->ldab * (size_t)n;
    s->ab = (pr_real *)malloc(len * sizeof(pr_real));
    s->ab0 = (pr_real *)malloc(len * sizeof(pr_real));
    s->ipiv = (int *)malloc((size_t)n * sizeof(int));
    if (!s->ab || !s->ab0 || !s->ipiv) return 0;
    for (k = 0; k < len; k++) s->ab[k] = (pr_real)NAN;
    for (j = 0; j < n; j++)
        for (i = j - ku; i <= j + kl; i++)
            if (tband_inband(s, i, j)) s->ab[tband_at(s, i, j)] = PHOTOROD_R(0.0);
    return 1;
}

static void tband_free(tband_sys *s)
{
    free(s->ab);
    free(s->ab0);
    free(s->ipiv);
}

/* remember A as assembled (call before factoring) */
static void tband_commit(tband_sys *s)
{
    memcpy(s->ab0, s->ab, (size_t)s->ldab * (size_t)s->n * sizeof(pr_real));
}

static double tband_get0(const tband_sys *s, int i, int j)
{
    return tband_inband(s, i, j) ? (double)s->ab0[tband_at(s, i, j)] : 0.0;
}

static void tband_add(tband_sys *s, int i, int j, double v)
{
    CHECK(pr_band_add(s->ab, s->ldab, s->n, s->kl, s->ku, i, j, (pr_real)v) ==
          PR_OK);
}

/* Generic random band matrix: entries uniform in [-1, 1) times scale, the
 * diagonal pushed away from 0 by +-shift.  With a small shift this is not
 * diagonally dominant, so pivoting exchanges rows.  Only used for small n:
 * the condition number of such matrices grows exponentially with n (like
 * random triangular matrices); at n = 2000 we saw cond > 1e30 while every
 * pivot was O(1), which no solver could be tested against. */
static void tband_fill_generic(tband_sys *s, tband_rng *g, double shift,
                               double scale)
{
    int i, j;
    for (j = 0; j < s->n; j++)
        for (i = j - s->ku; i <= j + s->kl; i++) {
            double v;
            if (!tband_inband(s, i, j)) continue;
            v = tband_unif(g);
            if (i == j) v += v < 0.0 ? -shift : shift;
            tband_add(s, i, j, scale * v);
        }
}

/* row i of B goes to row t of A (see tband_fill_pivoted) */
static void tband_pivoted_row(tband_sys *s, tband_rng *g, int i, int t,
                              int klb, int kub, double scale)
{
    int j;
    double off = 0.0, u = tband_unif(g);
    for (j = i - klb; j <= i + kub; j++) {
        double v;
        if (j == i || j < 0 || j >= s->n) continue;
        v = tband_unif(g);
        off += fabs(v);
        tband_add(s, t, j, scale * v);
    }
    tband_add(s, t, i, scale * (u < 0.0 ? -1.0 : 1.0) * (1.0 + fabs(u) + off));
}

/* Random band matrix A = P B + E with a known small condition number in
 * which partial pivoting still has to exchange rows:
 *   B has bandwidths (kl-1, ku-1), off-diagonal entries in [-1, 1) and a
 *     diagonal +-(1 + |u| + the row's off-diagonal |b_ij| sum): strictly row
 *     diagonally dominant with margin >= 1, so ||B^-1||_inf <= 1, and in
 *     every column the diagonal is the largest entry;
 *   P swaps disjoint neighbour rows (i, i+1) on a coin flip: a row moves by
 *     one, so P B fits bandwidths (kl, ku), and the big entries now sit next
 *     to the diagonal, where only pivoting finds them;
 *   E is noise over the whole band with |e_ij| <= 0.5 / (kl + ku + 1), so
 *     ||E||_inf <= 0.5 and ||A^-1||_inf <= 1 / (1 - 0.5) = 2.
 * With ||A||_inf < 2 (kl + ku), cond_inf(A) < 4 (kl + ku), under 100 here.
 * If kl or ku is 0 no row may move: P = I and B takes the whole band. */
static void tband_fill_pivoted(tband_sys *s, tband_rng *g, double scale)
{
    int i, klb = s->kl, kub = s->ku, can_swap = s->kl > 0 && s->ku > 0;
    if (can_swap) {
        klb--;
        kub--;
    }
    tband_fill_generic(s, g, 0.0, scale * 0.5 / (s->kl + s->ku + 1));
    for (i = 0; i < s->n; i += 2) {
        int sw = can_swap && i + 1 < s->n && tband_unif(g) < 0.0;
        tband_pivoted_row(s, g, i, i + sw, klb, kub, scale);
        if (i + 1 < s->n) tband_pivoted_row(s, g, i + 1, i + 1 - sw, klb, kub, scale);
    }
}

/* ---- dense reference, always double ---- */

static double *tband_dense(const tband_sys *s)
{
    int i, j, n = s->n;
    double *a = (double *)calloc((size_t)n * (size_t)n, sizeof(double));
    if (!a) return NULL;
    for (j = 0; j < n; j++)
        for (i = j - s->ku; i <= j + s->kl; i++)
            if (tband_inband(s, i, j)) a[(size_t)i * n + j] = tband_get0(s, i, j);
    return a;
}

static void tband_dense_swap(int n, double *a, double *b, int nrhs, int k,
                             int p)
{
    int j;
    for (j = k; j < n; j++) {
        double t = a[(size_t)k * n + j];
        a[(size_t)k * n + j] = a[(size_t)p * n + j];
        a[(size_t)p * n + j] = t;
    }
    for (j = 0; j < nrhs; j++) {
        double t = b[k + (size_t)j * n];
        b[k + (size_t)j * n] = b[p + (size_t)j * n];
        b[p + (size_t)j * n] = t;
    }
}

/* last column with a nonzero in row k of a (>= k) */
static int tband_dense_last(int n, const double *a, int k)
{
    int last = n - 1;
    while (last > k && a[(size_t)k * n + last] == 0.0) last--;
    return last;
}

/* Textbook Gaussian elimination with partial pivoting on a dense row-major
 * n x n a (destroyed); b is n x nrhs column-major (ld n), overwritten by x.
 * Zeros are skipped (rows with a zero multiplier, the trailing zeros of the
 * pivot row): the same arithmetic, but O(n^2) instead of O(n^3) work on
 * band-shaped input, so n = 2000 stays fast.  Returns -1 on an exactly
 * zero pivot. */
static int tband_dense_solve(int n, double *a, double *b, int nrhs)
{
    int i, j, k, r;
    for (k = 0; k < n; k++) {
        int p = k, last;
        for (i = k + 1; i < n; i++)
            if (fabs(a[(size_t)i * n + k]) > fabs(a[(size_t)p * n + k])) p = i;
        if (a[(size_t)p * n + k] == 0.0) return -1;
        if (p != k) tband_dense_swap(n, a, b, nrhs, k, p);
        last = tband_dense_last(n, a, k);
        for (i = k + 1; i < n; i++) {
            double l = a[(size_t)i * n + k] / a[(size_t)k * n + k];
            if (l == 0.0) continue;
            for (j = k + 1; j <= last; j++) a[(size_t)i * n + j] -= l * a[(size_t)k * n + j];
            for (r = 0; r < nrhs; r++) b[i + (size_t)r * n] -= l * b[k + (size_t)r * n];
        }
    }
    for (k = n - 1; k >= 0; k--) {
        int last = tband_dense_last(n, a, k);
        for (r = 0; r < nrhs; r++) {
            double t = b[k + (size_t)r * n];
            for (j = k + 1; j <= last; j++) t -= a[(size_t)k * n + j] * b[j + (size_t)r * n];
            b[k + (size_t)r * n] = t / a[(size_t)k * n + k];
        }
    }
    return 0;
}

/* ---- error measures, in double ---- */

static double tband_norm_inf(const tband_sys *s) /* max row sum of |A| */
{
    int i, j;
    double m = 0.0;
    for (i = 0; i < s->n; i++) {
        double t = 0.0;
        for (j = i - s->kl; j <= i + s->ku; j++) t += fabs(tband_get0(s, i, j));
        if (t > m) m = t;
    }
    return m;
}

/* ||A x - b||_inf / (||A||_inf ||x||_inf) */
static double tband_relres(const tband_sys *s, const pr_real *x, const double *b)
{
    int i, j;
    double rmax = 0.0, xmax = 0.0;
    for (i = 0; i < s->n; i++) {
        double r = -b[i];
        for (j = i - s->kl; j <= i + s->ku; j++)
            if (tband_inband(s, i, j)) r += tband_get0(s, i, j) * (double)x[j];
        if (fabs(r) > rmax) rmax = fabs(r);
        if (fabs((double)x[i]) > xmax) xmax = fabs((double)x[i]);
    }
    return rmax / (tband_norm_inf(s) * xmax);
}

/* ||x - xd||_inf / ||xd||_inf */
static double tband_reldiff(int n, const pr_real *x, const double *xd)
{
    int i;
    double d = 0.0, m = 0.0;
    for (i = 0; i < n; i++) {
        if (fabs((double)x[i] - xd[i]) > d) d = fabs((double)x[i] - xd[i]);
        if (fabs(xd[i]) > m) m = fabs(xd[i]);
    }
    return d / m;
}

static void tband_record(double relres, double diff)
{
    CHECK_NEAR(relres, 0.0, TBAND_RELRES_TOL);
    CHECK_NEAR(diff, 0.0, TBAND_DIFF_TOL);
    if (relres > tband_worst_relres) tband_worst_relres = relres;
    if (diff > tband_worst_diff) tband_worst_diff = diff;
}

/* ---- the common check: factor + solve s, compare with dense GE ---- */

/* Solves nrhs random right-hand sides stored with leading dimension
 * ldb >= n; the padding rows between columns hold a sentinel that must
 * survive.  Returns the number of row exchanges the factorization made. */
static int tband_check_dense(tband_sys *s, tband_rng *g, int nrhs, int ldb)
{
    int n = s->n, i, k, swaps = 0;
    size_t len = (size_t)ldb * (size_t)(nrhs > 0 ? nrhs : 1);
    double *b = (double *)malloc((size_t)n * (size_t)nrhs * sizeof(double) + 1);
    pr_real *x = (pr_real *)malloc(len * sizeof(pr_real));
    double *a = tband_dense(s);
    CHECK(b != NULL && x != NULL && a != NULL);
    if (!b || !x || !a) goto done;
    for (k = 0; k < (int)len; k++) x[k] = PHOTOROD_R(12345.0);
    for (k = 0; k < nrhs; k++)
        for (i = 0; i < n; i++) {
            x[i + (size_t)k * ldb] = (pr_real)tband_unif(g);
            b[i + (size_t)k * n] = (double)x[i + (size_t)k * ldb];
        }
    CHECK(pr_band_factor(n, s->kl, s->ku, s->ab, s->ldab, s->ipiv) == PR_OK);
    CHECK(pr_band_solve(n, s->kl, s->ku, s->ab, s->ldab, s->ipiv, x, ldb,
                        nrhs) == PR_OK);
    for (i = 0; i < n; i++) swaps += s->ipiv[i] != i;
    /* keep b for the residual; solve a copy densely (a is destroyed) */
    {
        double *xd = (double *)malloc((size_t)n * (size_t)nrhs * sizeof(double) + 1);
        CHECK(xd != NULL);
        if (xd) {
            memcpy(xd, b, (size_t)n * (size_t)nrhs * sizeof(double));
            CHECK(tband_dense_solve(n, a, xd, nrhs) == 0);
            for (k = 0; k < nrhs; k++)
                tband_record(tband_relres(s, x + (size_t)k * ldb, b + (size_t)k * n),
                             tband_reldiff(n, x + (size_t)k * ldb, xd + (size_t)k * n));
            free(xd);
        }
    }
    for (k = 0; k < nrhs; k++)
        for (i = n; i < ldb; i++) CHECK(x[i + (size_t)k * ldb] == PHOTOROD_R(12345.0));
done:
    free(a);
    free(x);
    free(b);
    return swaps;
}

/* ---- (a) random band matrices vs dense ---- */

/* generic != 0: tband_fill_generic with shift 0.5, else tband_fill_pivoted */
static void tband_random_case(int n, int kl, int ku, int extra, int generic,
                              unsigned long long seed)
{
    tband_sys s;
    tband_rng g;
    int swaps;
    g.s = seed;
    CHECK(tband_alloc(&s, n, kl, ku, extra));
    if (generic)
        tband_fill_generic(&s, &g, 0.5, 1.0);
    else
        tband_fill_pivoted(&s, &g, 1.0);
    tband_commit(&s);
    swaps = tband_check_dense(&s, &g, 1, n);
    /* the largest entries are off the diagonal: rows must have moved */
    if (kl > 0 && ku > 0 && n >= 50) CHECK(swaps > 0);
    tband_free(&s);
}

static void test_band_random_small(void)
{
    static const int cases[][3] = {
        /* n, kl, ku */
        {10, 0, 0}, {10, 1, 1}, {10, 2, 3}, {10, 3, 0}, {10, 0, 2},
        {10, 4, 9}, {10, 12, 12}, /* band wider than the matrix */
        {50, 1, 1}, {50, 2, 2}, {50, 5, 1}, {50, 1, 7}, {50, 0, 3},
        {50, 6, 0}, {1, 0, 0}, {1, 3, 2}, {2, 1, 1}};
    int c;
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
        tband_random_case(cases[c][0], cases[c][1], cases[c][2], c % 3, 0,
                          1000u + (unsigned)c);
        tband_random_case(cases[c][0], cases[c][1], cases[c][2], c % 2, 1,
                          1100u + (unsigned)c);
    }
}

static void test_band_random_large(void)
{
    static const int cases[][3] = {
        {200, 3, 5}, {200, 8, 2}, {200, 12, 12}, {200, 0, 4}, {2000, 4, 7},
        {2000, 12, 12}, {2000, 10, 3}, {2000, 1, 1}};
    int c;
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++)
        tband_random_case(cases[c][0], cases[c][1], cases[c][2], c % 2, 0,
                          2000u + (unsigned)c);
}

/* the threshold is relative to max|A|: scaling a good matrix by 1e+-12 or
 * 1e+-30 must neither flag it nor change the relative errors */
static void test_band_scaled(void)
{
    static const double scales[] = {1e-12, 1e12, 1e-30, 1e30};
    int c;
    for (c = 0; c < 4; c++) { /* all within float's ~1e+-38 range */
        tband_sys s;
        tband_rng g;
        g.s = 77u;
        CHECK(tband_alloc(&s, 300, 5, 4, 0));
        tband_fill_pivoted(&s, &g, scales[c]);
        tband_commit(&s);
        tband_check_dense(&s, &g, 1, 300);
        tband_free(&s);
    }
}

/* ---- (b) KKT saddle-point systems in rod ordering ----
 * nodes of ns state unknowns x_k, and between consecutive nodes nc
 * multipliers lam_k of a constraint G_k (x_k, x_{k+1}) = 0, interleaved:
 *   x_0, lam_0, x_1, lam_1, ..., lam_{N-2}, x_{N-1}.
 * K (state-state) is assembled from per-element SPD blocks E^T E plus a mass
 * term, so it is banded SPD; the lam-lam block is zero.  The bandwidth is
 * kl = ku = 2 ns + nc - 1 (x_k to x_{k+1}). */

typedef struct {
    int nodes, ns, nc;
    int dep;       /* 0: none; 1: a constraint row = 0.37 * another (same
                      block); 2: two rows of neighbouring blocks dependent;
                      3: like 1 plus a 3e-2 perturbation (nearly dependent
                      but fine) */
    double kscale; /* stiffness scale against the O(1) constraints */
} tband_kkt;

static int tband_kkt_n(const tband_kkt *p)
{
    return p->nodes * p->ns + (p->nodes - 1) * p->nc;
}
static int tband_kkt_x(const tband_kkt *p, int k, int a)
{
    return k * (p->ns + p->nc) + a;
}
static int tband_kkt_l(const tband_kkt *p, int k, int c)
{
    return k * (p->ns + p->nc) + p->ns + c;
}

/* global index of local dof a (0..2ns-1) of element k: x_k then x_{k+1} */
static int tband_kkt_dof(const tband_kkt *p, int k, int a)
{
    return a < p->ns ? tband_kkt_x(p, k, a) : tband_kkt_x(p, k + 1, a - p->ns);
}

static void tband_kkt_stiffness(tband_sys *s, const tband_kkt *p, tband_rng *g)
{
    int k, a, b, r, m = 2 * p->ns;
    double e[8][8];
    for (k = 0; k + 1 < p->nodes; k++) {
        for (r = 0; r < m; r++)
            for (a = 0; a < m; a++) e[r][a] = tband_unif(g);
        for (a = 0; a < m; a++)
            for (b = 0; b < m; b++) {
                double t = 0.0;
                for (r = 0; r < m; r++) t += e[r][a] * e[r][b];
                tband_add(s, tband_kkt_dof(p, k, a), tband_kkt_dof(p, k, b),
                          p->kscale * t);
            }
    }
    for (k = 0; k < p->nodes; k++)
        for (a = 0; a < p->ns; a++)
            tband_add(s, tband_kkt_x(p, k, a), tband_kkt_x(p, k, a), p->kscale);
}

/* make G rows dependent as p->dep asks; gk(k, c) is row c of G_k */
#define TBAND_G(k, c) (gm + ((size_t)(k) * p->nc + (c)) * (size_t)(2 * p->ns))
static void tband_kkt_dependent(const tband_kkt *p, double *gm, tband_rng *g)
{
    int a, k0 = (p->nodes - 1) / 2, ns = p->ns;
    if (p->dep == 1 || p->dep == 3)
        for (a = 0; a < 2 * ns; a++)
            TBAND_G(k0, 1)[a] = 0.37 * TBAND_G(k0, 0)[a] +
                                (p->dep == 3 ? 3e-2 * tband_unif(g) : 0.0);
    if (p->dep == 2)
        for (a = 0; a < ns; a++) { /* both rows act on x_{k0+1} only */
            TBAND_G(k0, 0)[a] = 0.0;
            TBAND_G(k0 + 1, 0)[ns + a] = 0.0;
            TBAND_G(k0 + 1, 0)[a] = 0.37 * TBAND_G(k0, 0)[ns + a];
        }
}

static void tband_kkt_constraints(tband_sys *s, const tband_kkt *p, tband_rng *g)
{
    int k, c, a, m = 2 * p->ns;
    size_t len = (size_t)(p->nodes - 1) * p->nc * m;
    double *gm = (double *)malloc(len * sizeof(double) + 1);
    CHECK(gm != NULL);
    if (!gm) return;
    for (k = 0; k < (int)len; k++) gm[k] = tband_unif(g);
    tband_kkt_dependent(p, gm, g);
    for (k = 0; k + 1 < p->nodes; k++)
        for (c = 0; c < p->nc; c++)
            for (a = 0; a < m; a++) {
                int li = tband_kkt_l(p, k, c), xi = tband_kkt_dof(p, k, a);
                tband_add(s, li, xi, TBAND_G(k, c)[a]);
                tband_add(s, xi, li, TBAND_G(k, c)[a]);
            }
    free(gm);
}
#undef TBAND_G

static int tband_kkt_build(tband_sys *s, const tband_kkt *p,
                           unsigned long long seed)
{
    tband_rng g;
    int w = 2 * p->ns + p->nc - 1;
    g.s = seed;
    if (!tband_alloc(s, tband_kkt_n(p), w, w, 0)) return 0;
    tband_kkt_stiffness(s, p, &g);
    tband_kkt_constraints(s, p, &g);
    tband_commit(s);
    return 1;
}

static void tband_kkt_case(const tband_kkt *p, unsigned long long seed,
                           int nrhs)
{
    tband_sys s;
    tband_rng g;
    int k;
    g.s = seed ^ 0xABCDEFull;
    CHECK(tband_kkt_build(&s, p, seed));
    /* the multiplier block really is zero: no pivot-free elimination */
    for (k = 0; k + 1 < p->nodes; k++)
        CHECK(tband_get0(&s, tband_kkt_l(p, k, 0), tband_kkt_l(p, k, 0)) == 0.0);
    CHECK(tband_check_dense(&s, &g, nrhs, s.n) > 0);
    tband_free(&s);
}

static void test_band_kkt(void)
{
    static const tband_kkt cases[] = {
        /* nodes, ns, nc, dep, kscale */
        {2, 1, 1, 0, 1.0},    {3, 3, 1, 0, 1.0},    {20, 2, 1, 0, 10.0},
        {50, 3, 1, 0, 1.0},   {120, 3, 2, 0, 3.0},  {500, 3, 1, 0, 1.0},
        {400, 3, 2, 0, 0.1},  {286, 4, 3, 0, 2.0},  {60, 3, 2, 3, 1.0}};
    int c;
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++)
        tband_kkt_case(&cases[c], 5000u + (unsigned)c, 1);
}

/* ---- (c) several right-hand sides at once ---- */

static void test_band_multi_rhs(void)
{
    tband_sys s;
    tband_rng g;
    tband_kkt p = {100, 3, 2, 0, 1.0};
    g.s = 31u;
    CHECK(tband_alloc(&s, 150, 4, 6, 1));
    tband_fill_pivoted(&s, &g, 1.0);
    tband_commit(&s);
    tband_check_dense(&s, &g, 7, 150 + 5); /* ldb > n: padding kept */
    tband_free(&s);
    CHECK(tband_kkt_build(&s, &p, 32u));
    tband_check_dense(&s, &g, 4, s.n);
    /* nrhs = 0 is a no-op */
    {
        pr_real b[1];
        b[0] = PHOTOROD_R(3.0);
        CHECK(pr_band_solve(s.n, s.kl, s.ku, s.ab, s.ldab, s.ipiv, b, s.n, 0) ==
              PR_OK);
        CHECK(b[0] == PHOTOROD_R(3.0));
    }
    tband_free(&s);
}

/* ---- (d) singular inputs ---- */

static int tband_factor_rc(tband_sys *s)
{
    return pr_band_factor(s->n, s->kl, s->ku, s->ab, s->ldab, s->ipiv);
}

static void test_band_singular_zero_column(void)
{
    tband_sys s;
    tband_rng g;
    int i, col;
    for (col = 0; col < 40; col += 13) { /* first, inner and last columns */
        g.s = 41u + (unsigned)col;
        CHECK(tband_alloc(&s, 40, 3, 2, 0));
        tband_fill_generic(&s, &g, 3.0, 1.0);
        for (i = 0; i < 40; i++)
            if (tband_inband(&s, i, col)) s.ab[tband_at(&s, i, col)] = PHOTOROD_R(0.0);
        CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
        tband_free(&s);
    }
}

/* rows r and r + d equal (d <= kl + ku so both fit in the band: equal on the
 * columns both rows can reach, zero elsewhere) */
static void tband_equal_rows(int n, int kl, int ku, int r, int d,
                             unsigned long long seed)
{
    tband_sys s;
    tband_rng g;
    int j;
    g.s = seed;
    CHECK(tband_alloc(&s, n, kl, ku, 0));
    tband_fill_generic(&s, &g, 2.0, 1.0);
    for (j = r - kl; j <= r + d + ku; j++) {
        int both = tband_inband(&s, r, j) && tband_inband(&s, r + d, j);
        if (tband_inband(&s, r, j) && !both) s.ab[tband_at(&s, r, j)] = PHOTOROD_R(0.0);
        if (tband_inband(&s, r + d, j))
            s.ab[tband_at(&s, r + d, j)] = both ? s.ab[tband_at(&s, r, j)] : PHOTOROD_R(0.0);
    }
    CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
    tband_free(&s);
}

static void test_band_singular_equal_rows(void)
{
    int t;
    for (t = 0; t < 10; t++) {
        tband_equal_rows(60, 3, 4, 20 + t, 1 + t % 4, 60u + (unsigned)t);
        tband_equal_rows(60, 5, 1, 7 + 5 * t, 1 + t % 6, 70u + (unsigned)t);
    }
    tband_equal_rows(30, 2, 2, 0, 1, 80u);  /* first rows */
    tband_equal_rows(30, 2, 2, 28, 1, 81u); /* last rows */
}

/* dependent constraint rows: the exact dependency is lost when 0.37 * g is
 * rounded, so this also checks that the threshold catches matrices that
 * are singular only up to rounding, in float and in double */
static void test_band_singular_kkt(void)
{
    int t;
    for (t = 0; t < 12; t++) {
        tband_sys s;
        tband_kkt p1 = {30, 3, 2, 1, 1.0}, p2 = {30, 3, 1, 2, 1.0};
        p1.nodes = p2.nodes = 9 + 40 * t;
        p1.kscale = p2.kscale = t % 3 == 0 ? 1.0 : (t % 3 == 1 ? 10.0 : 0.1);
        CHECK(tband_kkt_build(&s, &p1, 90u + (unsigned)t));
        CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
        tband_free(&s);
        CHECK(tband_kkt_build(&s, &p2, 190u + (unsigned)t));
        CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
        tband_free(&s);
    }
}

static void test_band_singular_misc(void)
{
    tband_sys s;
    tband_rng g;
    pr_real one[3];
    int ipiv[3];
    /* all zeros: max|A| = 0, so even the relative threshold is 0 */
    CHECK(tband_alloc(&s, 12, 2, 1, 0));
    CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
    tband_free(&s);
    /* n = 1 */
    one[0] = PHOTOROD_R(0.0);
    CHECK(pr_band_factor(1, 0, 0, one, 1, ipiv) == PR_ERR_SINGULAR);
    /* an inf or a NaN entry anywhere in the band */
    g.s = 5u;
    CHECK(tband_alloc(&s, 30, 2, 3, 0));
    tband_fill_generic(&s, &g, 3.0, 1.0);
    s.ab[tband_at(&s, 0, 3)] = (pr_real)INFINITY; /* far corner of U */
    CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
    tband_free(&s);
    g.s = 6u;
    CHECK(tband_alloc(&s, 30, 2, 3, 0));
    tband_fill_generic(&s, &g, 3.0, 1.0);
    s.ab[tband_at(&s, 29, 27)] = (pr_real)NAN;
    CHECK(tband_factor_rc(&s) == PR_ERR_SINGULAR);
    tband_free(&s);
    /* solving with a zero U diagonal (failed factors) is refused */
    one[0] = PHOTOROD_R(0.0);
    one[1] = PHOTOROD_R(2.0);
    ipiv[0] = 0;
    CHECK(pr_band_solve(1, 0, 0, one, 1, ipiv, one + 1, 1, 1) == PR_ERR_SINGULAR);
    CHECK(one[1] == PHOTOROD_R(2.0));
}

/* 1x1 and a tiny hand case: [[0, 1], [2, 3]] x = [1, 8] -> x = [2.5, 1] */
static void test_band_hand(void)
{
    pr_real ab[4 * 2], b[2], a1[1], b1[1];
    int ipiv[2], ldab = pr_band_ldab(1, 1), k;
    for (k = 0; k < 8; k++) ab[k] = PHOTOROD_R(0.0);
    CHECK(ldab == 4);
    CHECK(pr_band_add(ab, ldab, 2, 1, 1, 0, 1, PHOTOROD_R(1.0)) == PR_OK);
    CHECK(pr_band_add(ab, ldab, 2, 1, 1, 1, 0, PHOTOROD_R(2.0)) == PR_OK);
    CHECK(pr_band_add(ab, ldab, 2, 1, 1, 1, 1, PHOTOROD_R(1.0)) == PR_OK);
    CHECK(pr_band_add(ab, ldab, 2, 1, 1, 1, 1, PHOTOROD_R(2.0)) == PR_OK);
    CHECK(ab[(1 + 1 + 1 - 1) + 1 * 4] == PHOTOROD_R(3.0)); /* += accumulates */
    b[0] = PHOTOROD_R(1.0);
    b[1] = PHOTOROD_R(8.0);
    CHECK(pr_band_factor(2, 1, 1, ab, ldab, ipiv) == PR_OK);
    CHECK(ipiv[0] == 1 && ipiv[1] == 1); /* zero diagonal: row exchange */
    CHECK(pr_band_solve(2, 1, 1, ab, ldab, ipiv, b, 2, 1) == PR_OK);
    CHECK_NEAR(b[0], 2.5, TOL(1e-15, 1e-6));
    CHECK_NEAR(b[1], 1.0, TOL(1e-15, 1e-6));
    a1[0] = PHOTOROD_R(-4.0);
    b1[0] = PHOTOROD_R(2.0);
    CHECK(pr_band_factor(1, 0, 0, a1, 1, ipiv) == PR_OK);
    CHECK(pr_band_solve(1, 0, 0, a1, 1, ipiv, b1, 1, 1) == PR_OK);
    CHECK(b1[0] == PHOTOROD_R(-0.5));
}

/* ---- (e) bad arguments ---- */

static void test_band_bad_args(void)
{
    pr_real ab[6 * 4], b[8];
    int ipiv[4], k;
    for (k = 0; k < 24; k++) ab[k] = PHOTOROD_R(0.0);
    for (k = 0; k < 8; k++) b[k] = PHOTOROD_R(1.0);
    CHECK(pr_band_ldab(1, 2) == 5);
    CHECK(pr_band_ldab(0, 0) == 1);
    CHECK(pr_band_ldab(-1, 2) == PR_ERR_ARG);
    CHECK(pr_band_ldab(1, -2) == PR_ERR_ARG);
    CHECK(pr_band_ldab(INT_MAX / 2, 2) == PR_ERR_ARG); /* overflow */
    CHECK(pr_band_ldab(1, INT_MAX) == PR_ERR_ARG);
    CHECK(pr_band_factor(0, 1, 1, ab, 4, ipiv) == PR_ERR_ARG);
    CHECK(pr_band_factor(-3, 1, 1, ab, 4, ipiv) == PR_ERR_ARG);
    CHECK(pr_band_factor(4, -1, 1, ab, 4, ipiv) == PR_ERR_ARG);
    CHECK(pr_band_factor(4, 1, -1, ab, 4, ipiv) == PR_ERR_ARG);
    CHECK(pr_band_factor(4, 1, 1, ab, 3, ipiv) == PR_ERR_ARG); /* ldab < 4 */
    CHECK(pr_band_factor(4, INT_MAX, INT_MAX, ab, 4, ipiv) == PR_ERR_ARG);
    CHECK(pr_band_factor(4, 1, 1, NULL, 4, ipiv) == PR_ERR_ARG);
    CHECK(pr_band_factor(4, 1, 1, ab, 4, NULL) == PR_ERR_ARG);
    /* a valid factorization to test solve's checks against */
    for (k = 0; k < 4; k++) ab[2 + 4 * k] = PHOTOROD_R(2.0);
    CHECK(pr_band_factor(4, 1, 1, ab, 4, ipiv) == PR_OK);
    CHECK(pr_band_solve(0, 1, 1, ab, 4, ipiv, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, -1, 1, ab, 4, ipiv, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, 1, -1, ab, 4, ipiv, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, 1, 1, ab, 3, ipiv, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, 1, 1, NULL, 4, ipiv, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, 1, 1, ab, 4, NULL, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, 1, 1, ab, 4, ipiv, NULL, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, 1, 1, ab, 4, ipiv, b, 3, 1) == PR_ERR_ARG); /* ldb<n */
    CHECK(pr_band_solve(4, 1, 1, ab, 4, ipiv, b, 4, -1) == PR_ERR_ARG);
    CHECK(pr_band_solve(4, INT_MAX, INT_MAX, ab, 4, ipiv, b, 4, 1) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, 4, 4, INT_MAX, INT_MAX, 0, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    ipiv[1] = 3; /* beyond j + kl: not a factorization with kl = 1 */
    CHECK(pr_band_solve(4, 1, 1, ab, 4, ipiv, b, 4, 2) == PR_ERR_ARG);
    ipiv[1] = 0; /* before j */
    CHECK(pr_band_solve(4, 1, 1, ab, 4, ipiv, b, 4, 2) == PR_ERR_ARG);
    for (k = 0; k < 8; k++) CHECK(b[k] == PHOTOROD_R(1.0)); /* untouched */
    ipiv[1] = 1;
    CHECK(pr_band_solve(4, 1, 1, ab, 4, ipiv, b, 4, 2) == PR_OK);
    for (k = 0; k < 8; k++) CHECK(b[k] == PHOTOROD_R(0.5));
}

/* ---- (f) pr_band_add outside the band ---- */

static void test_band_add_outside(void)
{
    pr_real ab[6 * 5]; /* n = 5, kl = 1, ku = 2: ldab = 5 (+1 spare) */
    int k, i, j, n = 5, kl = 1, ku = 2, ldab = 6;
    for (k = 0; k < 30; k++) ab[k] = PHOTOROD_R(0.0);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, 2, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, 0, 3, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, 4, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, -1, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, 0, -1, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, 5, 4, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, kl, ku, 4, 5, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(NULL, ldab, n, kl, ku, 0, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, 4, n, kl, ku, 0, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, 0, kl, ku, 0, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    CHECK(pr_band_add(ab, ldab, n, -1, ku, 0, 0, PHOTOROD_R(1.0)) == PR_ERR_ARG);
    for (k = 0; k < 30; k++) CHECK(ab[k] == PHOTOROD_R(0.0)); /* untouched */
    /* every in-band entry lands in its LAPACK slot, and only there */
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int rc = pr_band_add(ab, ldab, n, kl, ku, i, j, PHOTOROD_R(1.0));
            int in = i - j <= kl && j - i <= ku;
            CHECK(rc == (in ? PR_OK : PR_ERR_ARG));
            if (in) CHECK(ab[(kl + ku + i - j) + j * ldab] == PHOTOROD_R(1.0));
        }
    for (k = 0, i = 0; k < 30; k++) i += ab[k] != PHOTOROD_R(0.0);
    CHECK(i == 16); /* diagonal 5, sub 4, super 4 + 3 */
}

/* Test functions, in the order to run them:
 *   test_band_hand
 *   test_band_random_small
 *   test_band_random_large
 *   test_band_scaled
 *   test_band_kkt
 *   test_band_multi_rhs
 *   test_band_singular_zero_column
 *   test_band_singular_equal_rows
 *   test_band_singular_kkt
 *   test_band_singular_misc
 *   test_band_bad_args
 *   test_band_add_outside
 * (tband_worst_relres / tband_worst_diff hold the worst errors seen.)
 */
