/* photorod test runner: one file, one function per test, a line per failure
 * (file:line, the expression and both values), closing "N passed, N failed".
 * Build it in double (default) and float (-DPHOTOROD_REAL=float); the
 * tolerances are TOL(double, float). Usage: test_photorod [name-substring] */
#define PHOTOROD_IMPLEMENTATION
#include "../photorod.h"
#include "test_util.h"
#include <stdlib.h>
#include <string.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


/* ======================================================================== */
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


/* ======================================================================== */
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

/* Threshold pivoting (the error control's Newton, PHYSICS.md 14.5, 17):
 * thresh = 1 is partial pivoting (the largest candidate, the first of equal
 * ones, as LAPACK's idamax); with thresh = 0.1 the diagonal is kept when it
 * is at least a tenth of its column's largest candidate, so every
 * multiplier is at most 10, a zero diagonal is still exchanged, and the
 * solution matches dense elimination within the band tests' tolerances. */
static int tband_factor_thresh(tband_sys *s, pr_real thresh)
{
    memcpy(s->ab, s->ab0, (size_t)s->ldab * (size_t)s->n * sizeof(pr_real));
    return pr__band_factor_checked(s->n, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0), thresh, 0);
}

/* the largest |multiplier| of the factors in s (the L part of each column) */
static double tband_max_multiplier(const tband_sys *s)
{
    int j, r;
    double m = 0.0;
    for (j = 0; j < s->n; j++)
        for (r = 1; r <= s->kl && j + r < s->n; r++) {
            double l = fabs((double)s->ab[(size_t)(s->kl + s->ku + r) + (size_t)j * (size_t)s->ldab]);
            if (l > m) m = l;
        }
    return m;
}

static void test_band_threshold_pivot(void)
{
    static const tband_kkt cases[] = {{50, 3, 1, 0, 1.0}, {120, 3, 2, 0, 3.0}, {400, 3, 2, 0, 0.1}, {286, 4, 3, 0, 2.0}};
    /* [[1, 4], [5, 2]] x = [9, 9] -> x = [1, 2]: |1| >= 0.1 |5| keeps the
     * diagonal; [[0.04, 4], [5, 2]] x = [8.04, 9] (the same x) swaps */
    static const double a11[2] = {1.0, 0.04};
    /* the rule on candidate columns: equal magnitudes (the first wins), a
     * diagonal just above and just below a tenth of the largest, a zero one */
    static const double col[][4] = {{1, -3, 3, 2}, {-3, 3, 1, 0}, {0.5, -4, 1, 2}, {0.3, 4, -4, 1}, {0, 0, -1e-30, 0}};
    static const int want_partial[] = {1, 0, 1, 1, 2}, want_thresh[] = {0, 0, 0, 1, 2};
    int c, k, swaps_partial = 0, swaps_thresh = 0;
    for (c = 0; c < (int)(sizeof col / sizeof col[0]); c++) {
        pr_real x[4];
        for (k = 0; k < 4; k++) x[k] = (pr_real)col[c][k];
        CHECK(pr__band_pivot(x, 3, PHOTOROD_R(1)) == want_partial[c]);
        CHECK(pr__band_pivot(x, 3, PHOTOROD_R(0.1)) == want_thresh[c]);
    }
    {   /* a NaN diagonal is kept (and then fails the pivot's finiteness check), as before */
        pr_real x[3];
        x[0] = (pr_real)NAN; x[1] = PHOTOROD_R(2); x[2] = PHOTOROD_R(-5);
        CHECK(pr__band_pivot(x, 2, PHOTOROD_R(1)) == 0 && pr__band_pivot(x, 2, PHOTOROD_R(0.1)) == 0);
    }
    for (c = 0; c < 2; c++) {
        pr_real ab[4 * 2], b[2];
        int ipiv[2], ldab = pr_band_ldab(1, 1);
        for (k = 0; k < 8; k++) ab[k] = PHOTOROD_R(0.0);
        CHECK(pr_band_add(ab, ldab, 2, 1, 1, 0, 0, (pr_real)a11[c]) == PR_OK);
        CHECK(pr_band_add(ab, ldab, 2, 1, 1, 0, 1, PHOTOROD_R(4.0)) == PR_OK);
        CHECK(pr_band_add(ab, ldab, 2, 1, 1, 1, 0, PHOTOROD_R(5.0)) == PR_OK);
        CHECK(pr_band_add(ab, ldab, 2, 1, 1, 1, 1, PHOTOROD_R(2.0)) == PR_OK);
        b[0] = (pr_real)(a11[c] + 8.0);
        b[1] = PHOTOROD_R(9.0);
        CHECK(pr__band_factor_checked(2, 1, 1, ab, ldab, ipiv, PHOTOROD_R(0), PHOTOROD_R(0.1), 0) == PR_OK);
        CHECK(ipiv[0] == (c == 0 ? 0 : 1));
        pr__band_solve_one(2, 1, 1, ab, ldab, ipiv, 0, b);
        CHECK_NEAR(b[0], 1.0, TOL(1e-14, 1e-5));
        CHECK_NEAR(b[1], 2.0, TOL(1e-14, 1e-5));
    }
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
        tband_sys s;
        tband_rng g;
        int i;
        if (!tband_kkt_build(&s, &cases[c], 7000u + (unsigned)c)) { CHECK(0); tband_free(&s); continue; }
        /* thresh 1: partial pivoting, every multiplier at most 1 */
        CHECK(tband_factor_thresh(&s, PHOTOROD_R(1)) == PR_OK);
        for (i = 0; i < s.n; i++) swaps_partial += s.ipiv[i] != i;
        CHECK(tband_max_multiplier(&s) <= 1.0);
        /* thresh 0.1: multipliers at most 10, the solution within the band tests' tolerances */
        CHECK(tband_factor_thresh(&s, PHOTOROD_R(0.1)) == PR_OK);
        for (i = 0; i < s.n; i++) swaps_thresh += s.ipiv[i] != i;
        CHECK(tband_max_multiplier(&s) <= 10.0 * (1.0 + 8.0 * (double)PHOTOROD_EPS));
        g.s = 7100u + (unsigned)c;
        {
            pr_real *x = (pr_real *)malloc((size_t)s.n * sizeof(pr_real));
            double *b = (double *)malloc((size_t)s.n * sizeof(double));
            double *xd = (double *)malloc((size_t)s.n * sizeof(double)), *a = tband_dense(&s);
            CHECK(x != NULL && b != NULL && xd != NULL && a != NULL);
            if (x && b && xd && a) {
                for (i = 0; i < s.n; i++) { x[i] = (pr_real)tband_unif(&g); b[i] = xd[i] = (double)x[i]; }
                pr__band_solve_one(s.n, s.kl, s.ku, s.ab, s.ldab, s.ipiv, 0, x);
                CHECK(tband_dense_solve(s.n, a, xd, 1) == 0);
                tband_record(tband_relres(&s, x, b), tband_reldiff(s.n, x, xd));
            }
            free(x); free(b); free(xd); free(a);
        }
        tband_free(&s);
    }
    /* the point of the threshold: fewer row exchanges than partial pivoting */
    CHECK(swaps_thresh < swaps_partial);
}

/* The frames' step back once a step (pr__coef.yb, pr__try_step): on the
 * Fig. 2 fiber after 20 steps of 1 ms (q_n != q_{n-1}), the residual and
 * the Newton matrix assembled with the step back read from the array
 * pr__chart_back_all fills are the same bytes as with it computed where it
 * is read (yb NULL), and so is the error control's predictor; with a wrong
 * array (zeros) the residual differs, so the array is what is read. */
static void test_chart_back_cache(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr__ctx cx;
    pr_real *r0 = 0, *ab0 = 0;
    pr_quat *q0 = 0;
    size_t lab;
    double back = 0;
    int err, i;
    sc.n = 8;
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    for (i = 0; i < 20; i++) CHECK(pr_step(s, PHOTOROD_R(1e-3)) == PR_OK);
    lab = (size_t)s->N * (size_t)s->ldab;
    r0 = (pr_real *)malloc(sizeof(pr_real) * (size_t)s->N);
    ab0 = (pr_real *)malloc(sizeof(pr_real) * lab);
    q0 = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)s->n);
    if (!r0 || !ab0 || !q0) { CHECK(0); free(r0); free(ab0); free(q0); pr_sim_destroy(s); return; }
    cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    cx.c = pr__coef_dynamic(s, PHOTOROD_R(1e-3));
    CHECK(cx.c.a0 != PHOTOROD_R(0) && cx.c.yb == 0);
    /* computed where read: the residual and matrix at the trial = the state, and the predictor */
    pr__trial_from_state(s);
    pr__assemble(s, &cx, 1);
    memcpy(r0, s->r, sizeof(pr_real) * (size_t)s->N);
    memcpy(ab0, s->ab, sizeof(pr_real) * lab);
    s->adaptive = 1;
    pr__predict_motion(s, &cx, PHOTOROD_R(1e-3));
    memcpy(q0, s->qt, sizeof(pr_quat) * (size_t)s->n);
    /* read from the array */
    cx.c.yb = pr__chart_back_all(s);
    for (i = 0; i < s->n; i++)
        back = fmax(back, fmax(fabs((double)s->yb[i].x), fmax(fabs((double)s->yb[i].y), fabs((double)s->yb[i].z))));
    CHECK(back > 0);
    pr__predict_motion(s, &cx, PHOTOROD_R(1e-3));
    CHECK(memcmp(q0, s->qt, sizeof(pr_quat) * (size_t)s->n) == 0);
    s->adaptive = 0;
    pr__trial_from_state(s);
    pr__assemble(s, &cx, 1);
    CHECK(memcmp(r0, s->r, sizeof(pr_real) * (size_t)s->N) == 0);
    CHECK(memcmp(ab0, s->ab, sizeof(pr_real) * lab) == 0);
    /* a wrong array changes the residual */
    for (i = 0; i < s->n; i++) s->yb[i] = pr_v3(0, 0, 0);
    pr__assemble(s, &cx, 0);
    CHECK(memcmp(r0, s->r, sizeof(pr_real) * (size_t)s->N) != 0);
    printf("  largest step back %.3e rad: the cached and the computed step back give the same bytes\n", back);
    free(r0); free(ab0); free(q0);
    pr_sim_destroy(s);
}

/* The factors' extents (the Newton solver's substitutions, PHYSICS.md
 * 14.5): ext[j] multipliers in L's column j up to its last nonzero, ext[n+j]
 * the first row of U's column j that is not an exact zero. On KKT bands,
 * under both pivotings: everything outside the extents is an exact zero and
 * the entry at each end is not; the factors are the same bits with and
 * without recording them; the solve on the extents gives the same bits as
 * the solve over the whole band; and the extents leave out part of the band
 * (the point of them). */
static void test_band_extents(void)
{
    static const tband_kkt cases[] = {{50, 3, 1, 0, 1.0}, {120, 3, 2, 0, 3.0}, {400, 3, 2, 0, 0.1}, {286, 4, 3, 0, 2.0}};
    int c, t;
    for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++)
        for (t = 0; t < 2; t++) {
            pr_real thresh = t ? PHOTOROD_R(0.1) : PHOTOROD_R(1);
            tband_sys s;
            tband_rng g;
            size_t len;
            pr_real *ab1 = 0, *x = 0, *y = 0;
            int *ext = 0, *ipiv1 = 0, i, j, kv, outside_zero = 1, ends_nonzero = 1, in_range = 1;
            long full = 0, kept = 0;
            if (!tband_kkt_build(&s, &cases[c], 7300u + (unsigned)c)) { CHECK(0); tband_free(&s); continue; }
            kv = s.kl + s.ku;
            len = (size_t)s.ldab * (size_t)s.n;
            ab1 = (pr_real *)malloc(len * sizeof(pr_real));
            ipiv1 = (int *)malloc((size_t)s.n * sizeof(int));
            ext = (int *)malloc(2 * (size_t)s.n * sizeof(int));
            x = (pr_real *)malloc((size_t)s.n * sizeof(pr_real));
            y = (pr_real *)malloc((size_t)s.n * sizeof(pr_real));
            CHECK(ab1 && ipiv1 && ext && x && y);
            if (ab1 && ipiv1 && ext && x && y) {
                CHECK(tband_factor_thresh(&s, thresh) == PR_OK);
                memcpy(ab1, s.ab, len * sizeof(pr_real));
                memcpy(ipiv1, s.ipiv, (size_t)s.n * sizeof(int));
                memcpy(s.ab, s.ab0, len * sizeof(pr_real));
                CHECK(pr__band_factor_checked(s.n, s.kl, s.ku, s.ab, s.ldab, s.ipiv, PHOTOROD_R(0), thresh, ext) == PR_OK);
                CHECK(memcmp(ab1, s.ab, len * sizeof(pr_real)) == 0);
                CHECK(memcmp(ipiv1, s.ipiv, (size_t)s.n * sizeof(int)) == 0);
                for (j = 0; j < s.n; j++) {
                    const pr_real *cj = s.ab + (size_t)j * (size_t)s.ldab;
                    int km = s.kl < s.n - 1 - j ? s.kl : s.n - 1 - j, lo = j - kv > 0 ? j - kv : 0, top = ext[s.n + j];
                    if (ext[j] < 0 || ext[j] > km || top < lo || top > j) { in_range = 0; continue; }
                    for (i = ext[j] + 1; i <= km; i++) outside_zero &= cj[kv + i] == PHOTOROD_R(0);
                    for (i = lo; i < top; i++) outside_zero &= cj[kv + i - j] == PHOTOROD_R(0);
                    if (ext[j] > 0) ends_nonzero &= cj[kv + ext[j]] != PHOTOROD_R(0);
                    if (top < j) ends_nonzero &= cj[kv + top - j] != PHOTOROD_R(0);
                    full += km + (j - lo);
                    kept += ext[j] + (j - top);
                }
                CHECK(in_range && outside_zero && ends_nonzero);
                CHECK(kept < full);
                g.s = 7400u + (unsigned)c;
                for (i = 0; i < s.n; i++) x[i] = y[i] = (pr_real)tband_unif(&g);
                pr__band_solve_one(s.n, s.kl, s.ku, s.ab, s.ldab, s.ipiv, 0, x);
                pr__band_solve_one(s.n, s.kl, s.ku, s.ab, s.ldab, s.ipiv, ext, y);
                CHECK(memcmp(x, y, (size_t)s.n * sizeof(pr_real)) == 0);
                if (c == 2) printf("  KKT band n = %d, thresh %.1f: the substitutions' extents keep %ld of %ld entries\n", s.n,
                                   (double)thresh, kept, full);
            }
            free(ab1); free(ipiv1); free(ext); free(x); free(y);
            tband_free(&s);
        }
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
 *   test_band_threshold_pivot
 *   test_band_extents
 *   test_chart_back_cache
 *   test_band_multi_rhs
 *   test_band_singular_zero_column
 *   test_band_singular_equal_rows
 *   test_band_singular_kkt
 *   test_band_singular_misc
 *   test_band_bad_args
 *   test_band_add_outside
 * (tband_worst_relres / tband_worst_diff hold the worst errors seen.)
 */


/* ======================================================================== */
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


/* ======================================================================== */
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
static double tr_jacobian_error(int dynamic, int bc, int terms)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr__ctx cx;
    pr_vec3 xc[2];
    pr_quat qc[2];
    int i, k, N;
    double worst = 0, big = 0, eps = 1e-6;
    pr_real *rp, *rm, *J;
    pr_vec3 *xs, *ls;
    pr_quat *qs;
    unsigned long long seed = 7;
#define TR_RND() tr_rnd(&seed)
    sc.n = 6; sc.inertia = PR_INERTIA_TRANSLATIONAL; sc.bc = bc;
    if (terms != PR__TERMS_ALL) { /* rotational inertia and the body forces on too */
        sc.inertia = PR_INERTIA_FULL;
        sc.gravity_x = PHOTOROD_R(1); sc.gravity_y = PHOTOROD_R(-9.81); sc.gravity_z = PHOTOROD_R(2);
    }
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
    xc[0] = s->x[0]; xc[1] = s->x[s->n];
    qc[0] = pr_q_update(s->q[0], pr_v3(PHOTOROD_R(0.1), 0, 0)); qc[1] = s->q[s->n - 1];
    cx = pr__ctx_static(s, xc, qc);
    /* the regularisations are in the Jacobian only, by design: leave them out */
    cx.regularise = 0;
    cx.terms = terms;
    if (terms != PR__TERMS_ALL) cx.F_imp = PHOTOROD_R(1e-7);
    if (dynamic) { cx.c = pr__coef_dynamic(s, PHOTOROD_R(1e-3)); cx.c.b1 = PHOTOROD_R(0.3); cx.c.b2 = PHOTOROD_R(0.7); }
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
    pr__assemble(s, &cx, 1);
    for (i = 0; i < N; i++)
        for (k = 0; k < N; k++) J[i * N + k] = abs(i - k) <= PR_BAND_WIDTH ? pr__jac_get(s, i, k) : 0;
    for (k = 0; k < N; k++) {
        memcpy(s->xt, xs, sizeof(pr_vec3) * (size_t)(s->n + 1)); memcpy(s->lt, ls, sizeof(pr_vec3) * (size_t)s->n);
        memcpy(s->qt, qs, sizeof(pr_quat) * (size_t)s->n);
        tr_perturb(s, k, eps); pr__assemble(s, &cx, 0); memcpy(rp, s->r, sizeof(pr_real) * (size_t)N);
        memcpy(s->xt, xs, sizeof(pr_vec3) * (size_t)(s->n + 1)); memcpy(s->lt, ls, sizeof(pr_vec3) * (size_t)s->n);
        memcpy(s->qt, qs, sizeof(pr_quat) * (size_t)s->n);
        tr_perturb(s, k, -eps); pr__assemble(s, &cx, 0); memcpy(rm, s->r, sizeof(pr_real) * (size_t)N);
        for (i = 0; i < N; i++) {
            double fd = ((double)rp[i] - (double)rm[i]) / (2 * eps), an = (double)J[i * N + k];
            if (fabs(fd - an) > worst) worst = fabs(fd - an);
            if (fabs(an) > big) big = fabs(an);
        }
    }
    free(rp); free(rm); free(J); free(xs); free(ls); free(qs);
    pr_sim_destroy(s);
#undef TR_RND
    return big > 0 ? worst / big : worst;
}
static void test_rod_jacobian_matches_finite_differences(void)
{
    /* central differences with eps = 1e-6 are good to ~1e-10 in double; in
     * float the difference quotient itself is noise, so only double counts */
    double e1 = tr_jacobian_error(0, PR_BC_CLAMPED_CLAMPED, PR__TERMS_ALL);
    double e2 = tr_jacobian_error(1, PR_BC_CLAMPED_CLAMPED, PR__TERMS_ALL);
    double e3 = tr_jacobian_error(1, PR_BC_CLAMPED_FREE, PR__TERMS_ALL);
    if (TU_IS_FLOAT) return;
    printf("  Jacobian vs central differences (relative to the largest entry): static %.2e, dynamic %.2e, cantilever %.2e\n", e1, e2, e3);
    CHECK_NEAR(e1, 0, 1e-8);
    CHECK_NEAR(e2, 0, 1e-8);
    CHECK_NEAR(e3, 0, 1e-8);
}

/* The same check for every term of the residual on its own (each term's
 * function adds its own rows and blocks: a wrong block cannot hide behind a
 * larger one), dynamic and static, clamped-clamped and clamped-free. */
static void test_rod_jacobian_of_each_term(void)
{
    static const struct { int term; const char *name; } terms[] = {
        {PR__TERM_CONSTRAINTS, "constraints"}, {PR__TERM_DRAG, "drag"}, {PR__TERM_ROT_INERTIA, "rotational inertia"},
        {PR__TERM_ELASTIC, "elastic"}, {PR__TERM_BODY_FORCES, "body forces"},
        {PR__TERM_TRANS_INERTIA, "translational inertia"}, {PR__TERM_ENDS, "ends"}};
    int t, dyn, bc;
    for (t = 0; t < (int)(sizeof terms / sizeof terms[0]); t++) {
        double worst = 0;
        for (dyn = 0; dyn < 2; dyn++)
            for (bc = 0; bc < 2; bc++) {
                double e = tr_jacobian_error(dyn, bc == 0 ? PR_BC_CLAMPED_CLAMPED : PR_BC_CLAMPED_FREE, terms[t].term);
                if (e > worst) worst = e;
            }
        if (TU_IS_FLOAT) continue;
        printf("  %-22s Jacobian vs central differences: %.2e\n", terms[t].name, worst);
        CHECK_NEAR(worst, 0, 1e-8);
    }
}

/* Issue 13, item 5: the work of one pr_step is bounded. A step that cannot
 * converge (cis lifetime 1e-9 s with a huge negative cis strain) and may
 * halve 20 times (2^20 sub-steps) spent 561k Newton iterations (16 s)
 * before PR_ERR_NEWTON; now at most scene.newton_budget, then
 * PR_ERR_BUDGET with the state as it was. */
static void test_rod_step_work_is_bounded(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_stats st;
    pr_real x0[27], x1[27];
    int k, same = 1, rc;
    CHECK(pr_scene_set(&sc, "n", "8") == PR_OK && pr_scene_set(&sc, "substep_max", "20") == PR_OK);
    CHECK(pr_scene_set(&sc, "tau", "1e-9") == PR_OK && pr_scene_set(&sc, "lambda", "-1e3") == PR_OK);
    s = pr_sim_create(&sc, &k); /* with the light on (tr_make turns it off) */
    CHECK(s != 0);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    pr_nodes(s, x0);
    rc = pr_step(s, sc.dt);
    pr_get_stats(s, &st);
    pr_nodes(s, x1);
    for (k = 0; k < 27; k++) same &= x0[k] == x1[k];
    printf("  a hopeless step: %s after %d Newton iterations (budget %d)\n", pr_error_string(rc), st.newton_iters,
           sc.newton_budget);
    CHECK(rc == PR_ERR_BUDGET || rc == PR_ERR_NEWTON);
    CHECK(st.newton_iters <= sc.newton_budget);
    CHECK(same && pr_time(s) == 0);
    pr_sim_destroy(s);
    /* the pre-stress continuation (the fuzz harness found one running 5 s with
     * newton_max 975) spends at most ten budgets: with a budget of 3 it stops
     * at 30 iterations, the rod straight */
    sc = pr_scene_default();
    sc.newton_budget = 3; sc.n = 8;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_ERR_BUDGET);
    pr_get_stats(s, &st);
    CHECK(st.newton_iters <= 30);
    pr_nodes(s, x1);
    CHECK(x1[3 * 8 + 1] == 0 && x1[3 * 8 + 2] == 0); /* straight */
    pr_sim_destroy(s);
}

/* Issue 13, item 6: time is exact for a constant dt. After k steps of dt,
 * pr_time is fl(k dt), the exact product rounded once (it drifted by k
 * roundings: 4e-5 relative in float after 6000 steps), so the README loop
 * `while (pr_time(sim) < t_end)` takes t_end / dt steps (it took 2001 for
 * t_end = 2, dt = 1 ms, in double); a dt the time cannot resolve is
 * refused (pr_step(1e-9) at t = 0.04 in float returned PR_OK with the time
 * unchanged). */
static void test_rod_time_is_exact(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    int k = 0, exact = 1;
    sc.n = 4; sc.t_end = 2;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    while (pr_time(s) < sc.t_end && k < 3000) {
        if (pr_step(s, sc.dt) != PR_OK) break;
        k++;
        exact &= pr_time(s) == (pr_real)((double)k * (double)sc.dt);
    }
    printf("  the README loop to t_end = 2 s at dt = 1 ms: %d steps\n", k);
    CHECK(k == 2000);
    while (k < 6000 && pr_step(s, sc.dt) == PR_OK) {
        k++;
        exact &= pr_time(s) == (pr_real)((double)k * (double)sc.dt);
    }
    CHECK(k == 6000 && exact);
    {   /* below the resolution at t = 6 s */
        pr_real t = pr_time(s), tiny = (pr_real)(TU_IS_FLOAT ? 1e-7 : 1e-16);
        CHECK(pr_step(s, tiny) == PR_ERR_DT);
        CHECK(pr_time(s) == t);
    }
    pr_sim_destroy(s);
    /* the fuzz harness's findings: a step of 1e-300 s at t = 0 (below the
     * resolution at the scene's time scale tau; it made velocities whose
     * kinetic energy was 0 x inf = NaN), and steps so long that the time
     * overflows (pr_time was inf after PR_OK) */
    sc = pr_scene_default();
    sc.n = 4; sc.inertia = PR_INERTIA_NONE;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    CHECK(pr_step(s, (pr_real)(TU_IS_FLOAT ? 1e-30 : 1e-300)) == PR_ERR_DT && pr_time(s) == 0);
    {
        pr_real big = (pr_real)(TU_IS_FLOAT ? 3e38 : 1e308), e = 0, kt = 0;
        int rc = pr_step(s, big);
        if (rc == PR_OK) rc = pr_step(s, big);
        CHECK(rc != PR_OK);
        CHECK(pr__finite(pr_time(s)));
        CHECK(pr_energies(s, &e, &kt, 0) == PR_OK && kt == 0);
    }
    pr_sim_destroy(s);
}

/* A new end condition (pinned: position held, frame free) is a PR_BC_*
 * value, a name and one case of pr__ends_of_bc. Clamped at s = 0, pinned at
 * s = L, the Euler load is (beta L)^2 E I / L^2 with tan(beta L) = beta L,
 * beta L = 4.4934094579 (20.19 E I / L^2, PHYSICS.md section 10); the pinned
 * end carries no moment, the clamp does; twisting a pinned end is refused. */
static void test_rod_euler_load_clamped_pinned(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_vec3 F0, M0, FL, ML;
    double bl = 4.493409457909064, PE, P;
    CHECK(pr_scene_set(&sc, "bc", "clamped-pinned") == PR_OK && sc.bc == PR_BC_CLAMPED_PINNED);
    sc.n = 64; sc.Lb = PHOTOROD_R(0.9999); sc.phi = 0;
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_OK);
    pr_end_reactions(s, &F0, &M0, &FL, &ML);
    PE = bl * bl * (double)sc.E * M_PI * pow((double)sc.D / 2, 4) / 4 / pow((double)sc.L, 2);
    P = -(double)FL.x;
    printf("  clamped-pinned Euler load: P = %.6e N, 20.19 EI/L^2 = %.6e N, P/P_E - 1 = %.2e\n", P, PE, P / PE - 1);
    CHECK_REL(P, PE, 5e-3);
    CHECK(pr_v3_norm(ML) == 0 && pr_v3_norm(M0) > 0);
    CHECK(s->x[s->n / 2].y > 0);
    CHECK_NEAR(tr_max_constraint(s), 0, TOL(1e-10, 1e-4));
    pr_sim_destroy(s);
    sc.phi = PHOTOROD_R(0.5);
    s = tr_make(&sc);
    if (!s) return;
    CHECK(pr_prestress(s) == PR_ERR_BC);
    pr_sim_destroy(s);
}

/* PHYSICS.md sections 10, 15: a horizontal cantilever (clamped at s = 0 on
 * +X, free at s = L) sags under its weight q = rho A g per length. For a
 * small load the tip deflects by q L^4 / (8 E I) along g (the next order is
 * (deflection / L)^2 relative, here 1e-4), the clamp carries the whole
 * weight, F0 = -rho A L g, and the moment q L^2 / 2. Halving g halves the
 * deflection (linearity), and the sag follows g's direction. */
static double tr_cantilever_tip(pr_real gy, pr_real gz, int n, pr_vec3 *F0, pr_vec3 *M0)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr__eig eg;
    pr_stability st;
    double tip, worst = 0;
    int i;
    sc.n = n; sc.bc = PR_BC_CLAMPED_FREE; sc.Lb = 1; sc.phi = 0; sc.intensity = 0; sc.stability = 1;
    sc.gravity_y = gy; sc.gravity_z = gz;
    s = tr_make(&sc);
    if (!s) return 0;
    CHECK(pr_prestress(s) == PR_OK); /* Lb = 1, phi = 0: nothing to do for a cantilever */
    CHECK(pr_equilibrium(s) == PR_OK);
    pr_end_reactions(s, F0, M0, 0, 0);
    tip = gz != 0 ? (double)s->x[s->n].z : (double)s->x[s->n].y;
    CHECK_NEAR(tr_max_constraint(s), 0, TOL(1e-10, 1e-4));
    /* the stability analysis' static multipliers carry the weights passed
     * (PHYSICS.md section 15.1): at the equilibrium they are its internal
     * forces, to rounding of the total weight; a cantilever sagging a little
     * is a stable equilibrium (lowest eigenvalue > 0) */
    pr__eig_begin(s, 0, &eg);
    pr__trial_from_state(s);
    pr__eig_static_force(s, &eg.cx);
    for (i = 0; i < s->n; i++) {
        double e = (double)pr_v3_norm(pr_v3_sub(s->lt[i], s->lam[i])) / (double)(s->wline * s->sc.L * PHOTOROD_FABS(gy + gz));
        if (e > worst) worst = e;
    }
    CHECK_NEAR(worst, 0, TOL(1e-9, 1e-4));
    CHECK(pr_stability_analysis(s, 0, &st, 0) == PR_OK);
    CHECK(st.sigma > 0 && st.unstable_modes == 0);
    pr_sim_destroy(s);
    return tip;
}
static void test_rod_gravity_cantilever_sags(void)
{
    pr_scene sc = pr_scene_default();
    double g = 0.981, A = M_PI * pow((double)sc.D / 2, 2), I = A * pow((double)sc.D / 2, 2) / 4;
    double q = (double)sc.rho * A * g, L = (double)sc.L, want = -q * pow(L, 4) / (8 * (double)sc.E * I);
    pr_vec3 F0, M0, F0h, M0h, F0z, M0z;
    double tip = tr_cantilever_tip(-PHOTOROD_R(0.981), 0, 64, &F0, &M0);
    double half = tr_cantilever_tip(-PHOTOROD_R(0.4905), 0, 64, &F0h, &M0h);
    double tipz = tr_cantilever_tip(0, -PHOTOROD_R(0.981), 64, &F0z, &M0z);
    printf("  cantilever under gravity: tip %.6e m, q L^4/(8 EI) %.6e m (rel %.2e); half load ratio %.6f\n",
           tip, want, tip / want - 1, tip / half);
    CHECK_REL(tip, want, 2e-3);     /* O(h^2) at n = 64 and the (tip/L)^2 = 8e-5 nonlinearity */
    CHECK_REL(tip / half, 2, TOL(1e-3, 2e-3));
    CHECK_REL(tipz, tip, TOL(1e-9, 1e-4)); /* a round fiber: the same sag along -Z */
    CHECK_REL(F0.y, q * L, TOL(1e-9, 1e-4)); /* the clamp holds the weight up */
    CHECK_NEAR(F0.x, 0, TOL(1e-9, 1e-4) * q * L);
    CHECK_REL(M0.z, q * L * L / 2, 2e-3); /* counter-clockwise about +Z holds a load along -Y */
    /* Earth's gravity: delta_lin / L = 0.088, where the elastica's next order
     * shows (PHYSICS.md section 15.2): tip = delta_lin (1 - (4/5)(delta_lin/L)^2),
     * retraction (4/7) delta_lin^2 / L, each up to O((delta_lin/L)^2) relative
     * (~1%) and the O(h^2) of n = 128 (~2%) */
    {
        pr_scene sc2 = pr_scene_default();
        pr_sim *s;
        double dl = 10 * want, tipx, tipy, corr = -0.8 * (dl / L) * (dl / L);
        sc2.n = 128; sc2.bc = PR_BC_CLAMPED_FREE; sc2.Lb = 1; sc2.phi = 0; sc2.intensity = 0;
        sc2.gravity_y = -PHOTOROD_R(9.81);
        s = tr_make(&sc2);
        if (!s) return;
        CHECK(pr_prestress(s) == PR_OK && pr_equilibrium(s) == PR_OK);
        tipx = (double)s->x[s->n].x; tipy = (double)s->x[s->n].y;
        printf("  Earth gravity: tip / delta_lin - 1 = %.4e (elastica %.4e), retraction / (delta_lin^2/L) = %.4f (4/7)\n",
               tipy / dl - 1, corr, (L - tipx) / (dl * dl / L));
        CHECK_REL(tipy / dl - 1, corr, 0.05);
        CHECK_REL((L - tipx) / (dl * dl / L), 4.0 / 7, 0.03);
        pr_sim_destroy(s);
    }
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

/* The sub-step walk of pr_step (a loop since issue 16, so the stack does not
 * grow with the halvings) tries the same intervals in the same order as the
 * recursion it replaced: try [f0, f1]; if it fails, [f0, m] then [m, f1] with
 * m = (f0 + f1)/2, down to a depth limit. Both are driven by the same rule
 * (an interval "fails" while it is longer than a length that varies along
 * the step, the pattern of stiff moments), and must agree interval by
 * interval, the fractions exactly. */
typedef struct tw_log { double f0[4096], f1[4096]; int n; } tw_log;
static int tw_fails(double f0, double f1, unsigned pattern)
{
    /* the allowed length at f0: 2^-(0..7) by the bits of the pattern */
    int slot = (int)(f0 * 8.0) & 7, need = (int)((pattern >> (3 * slot)) & 7u);
    return f1 - f0 > ldexp(1.0, -need) * (1 + 1e-12);
}
static int tw_recurse(tw_log *g, double f0, double f1, int depth, int maxdepth, unsigned pattern)
{
    if (g->n < 4096) { g->f0[g->n] = f0; g->f1[g->n] = f1; }
    g->n++;
    if (!tw_fails(f0, f1, pattern)) return 1;
    if (depth >= maxdepth) return 0;
    if (!tw_recurse(g, f0, 0.5 * (f0 + f1), depth + 1, maxdepth, pattern)) return 0;
    return tw_recurse(g, 0.5 * (f0 + f1), f1, depth + 1, maxdepth, pattern);
}
static void test_rod_substep_walk_matches_recursion(void)
{
    static tw_log ref;
    unsigned pattern;
    int trial, bad = 0;
    for (trial = 0; trial < 300; trial++) {
        pr__walk w;
        int maxdepth = trial % 9, i = 0, ok_ref, ok = 0;
        pattern = (unsigned)trial * 2654435761u;
        ref.n = 0;
        ok_ref = tw_recurse(&ref, 0, 1, 0, maxdepth, pattern);
        pr__walk_start(&w);
        for (;;) {
            double f0 = (double)pr__walk_f0(&w), f1 = (double)pr__walk_f1(&w);
            if (i >= ref.n || f0 != ref.f0[i] || f1 != ref.f1[i]) { bad++; break; }
            i++;
            if (!tw_fails(f0, f1, pattern)) { if (pr__walk_next(&w)) { ok = 1; break; } continue; }
            if (w.depth >= maxdepth) break;
            pr__walk_split(&w);
        }
        if (ok != ok_ref || i != ref.n) bad++;
    }
    CHECK(bad == 0);
    /* halved 8 times at the start, then every sub-step succeeds: 2^-8,
     * 2^-8, 2^-7, ..., 2^-1, 9 sub-steps ending on 1 exactly */
    {
        pr__walk w;
        int steps = 0, d;
        double end = 0;
        pr__walk_start(&w);
        for (d = 0; d < 8; d++) pr__walk_split(&w);
        do { steps++; end = (double)pr__walk_f1(&w); } while (!pr__walk_next(&w) && steps < 1000);
        CHECK(steps == 9 && w.depth == 0 && w.k == 1 && end == 1);
    }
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


/* ======================================================================== */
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

/* Issue 13, item 2: the pulse phase of very many periods. At t = N T with N
 * an integer (1e19 periods, beyond any 64-bit long, and 2^40 periods, beyond
 * a 32-bit long) a pulse has just begun: the light is on; a quarter period
 * later too (duty 0.5), three quarters later it is off. No conversion of the
 * count to an integer type (that overflowed: undefined, and 0 on x86-64). */
static void test_photo_pulse_phase_of_many_periods(void)
{
    pr_scene sc = pr_scene_default();
    double T = 1.0 / 1024; /* exact in binary */
    sc.pulse_period = PHOTOROD_R(1e-22); sc.pulse_duty = PHOTOROD_R(0.5);
    CHECK_NEAR(pr_light_factor(&sc, PHOTOROD_R(1e-3), 0), 1, 0);
    sc.pulse_period = (pr_real)T;
    CHECK_NEAR(pr_light_factor(&sc, (pr_real)(1099511627776.0 * T), 0), 1, 0);          /* 2^40 periods */
    if (!TU_IS_FLOAT) { /* float cannot hold t = 2^40 T + T/4 apart from 2^40 T */
        CHECK_NEAR(pr_light_factor(&sc, (pr_real)((1099511627776.0 + 0.25) * T), 0), 1, 0);
        CHECK_NEAR(pr_light_factor(&sc, (pr_real)((1099511627776.0 + 0.75) * T), 0), 0, 0);
    }
    CHECK_NEAR(pr_light_factor(&sc, (pr_real)(3.25 * T), 0), 1, 0);
    CHECK_NEAR(pr_light_factor(&sc, (pr_real)(3.75 * T), 0), 0, 0);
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

/* Seed Fig. 3A at low intensity: a round fiber has no critical intensity in
 * this model (README finding). A turn about X costs no elastic energy, so
 * nothing resists the light's drive along it: the turning rate is set by the
 * photo-curvature gamma Lambda against the drag, and for gamma Lambda small
 * next to the buckle's curvature it is linear in Lambda, f = c Lambda + o(Lambda),
 * with no threshold. The test: at 25 W/m^2 the fiber whirls (not
 * photo-stationary) and f / Lambda there is within 20% of its value at 100
 * W/m^2 (a threshold Lambda_c would make f / Lambda at 25 smaller than at 100
 * by the factor (1 - Lambda_c/25) / (1 - Lambda_c/100), below 0.8 for
 * Lambda_c > 6 W/m^2). dt = 4 ms (tau / 25): the slow whirl takes 36 s for
 * three periods after the transient. */
static void test_photo_low_intensity_still_whirls(void)
{
    static const double lam[2] = {25, 100};
    double f[2];
    int k, motion[2], periods[2];
    for (k = 0; k < 2; k++) {
        pr_scene sc = pr_scene_default();
        pr_motion_result r;
        sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG;
        sc.psi2 = 0; sc.intensity = (pr_real)lam[k]; sc.dt = PHOTOROD_R(0.004);
        sc.t_end = k == 0 ? 36 : 10;
        r = tp_run(sc, k == 0 ? 8.0 : 3.0);
        f[k] = (double)r.frequency;
        motion[k] = r.motion;
        periods[k] = r.periods;
        printf("  Fig. 3A: %g W/m^2: %s, f = %.4f Hz over %d periods, f / Lambda = %.5f Hz m^2/W\n", lam[k],
               pr_motion_name(r.motion), f[k], r.periods, f[k] / lam[k]);
    }
    CHECK(motion[0] == PR_MOTION_WHIRLING && motion[1] == PR_MOTION_WHIRLING);
    CHECK(periods[0] >= 3 && periods[1] >= 3);
    CHECK(f[0] > 0 && fabs(f[0] / lam[0] - f[1] / lam[1]) < 0.2 * f[1] / lam[1]);
}

/* Seed Fig. 4 (Lambda 500, psi1 30, psi2 0): once twisted, f rises with the
 * twist phi, and rises as Lb falls (more buckling). Five runs of 4 s at
 * n = 32. The differences (3-13% in phi, 0.3-0.5% in Lb) are far above the
 * frequency spread of each run (asserted < 1e-3 f) and above the
 * discretisation error of the differences: README, f(Lb 0.9) - f(Lb 0.975)
 * at phi 120 is 0.0216, 0.0205, 0.0202 Hz at n = 32, 64, 128 (5% of it),
 * while n 32 -> 64 moves each f by about 0.004 Hz, the same for all. */
static double tp_fig4_frequency(double Lb, double phi_deg)
{
    pr_scene sc = pr_scene_default();
    pr_motion_result r;
    sc.Lb = (pr_real)Lb; sc.phi = (pr_real)phi_deg * PHOTOROD__DEG; sc.intensity = 500;
    sc.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG; sc.psi2 = 0; sc.t_end = 4;
    r = tp_run(sc, 1.5);
    CHECK(r.periods >= 5 && r.frequency_spread < 1e-3 * r.frequency);
    return (double)r.frequency;
}
static void test_photo_fig4_frequency_rises_with_twist_and_buckling(void)
{
    double f30 = tp_fig4_frequency(0.95, 30), f120 = tp_fig4_frequency(0.95, 120),
           f180 = tp_fig4_frequency(0.95, 180), f90b = tp_fig4_frequency(0.90, 120),
           f975 = tp_fig4_frequency(0.975, 120);
    printf("  Fig. 4, Lb 0.95: f = %.4f, %.4f, %.4f Hz at phi 30, 120, 180 deg\n", f30, f120, f180);
    printf("  Fig. 4, phi 120: f = %.4f, %.4f, %.4f Hz at Lb 0.9, 0.95, 0.975\n", f90b, f120, f975);
    CHECK(f30 < f120 && f120 < f180);
    CHECK(f90b > f120 && f120 > f975);
}

/* Seed Fig. 8 (Lb 0.95, phi 120, Lambda 500, light along +X): the run to
 * t_end 6 s, measured after 2 s. */
static pr_motion_result tp_fig8_run(int section, double width, double thickness)
{
    pr_scene sc = pr_scene_default();
    sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.intensity = 500;
    sc.psi1 = 0; sc.psi2 = 0; sc.t_end = 6;
    sc.section = section;
    if (section != PR_SECTION_CIRCLE) { sc.width = (pr_real)width; sc.thickness = (pr_real)thickness; }
    return tp_run(sc, 2.0);
}

/* Seed Fig. 8A-C: a square fiber whirls uniformly. Why exactly: a square has
 * I1 = I2 and gamma1 = gamma2, so bending, inertia, drag and the reduced
 * photo law are isotropic about the tangent, as for a circle; with the light
 * along X the problem is then symmetric under turns about X, and the steady
 * whirl is a rigid rotation: the bulge radius constant (to the decay of the
 * transient) and the bulge fixed along X. The circle of the same scene for
 * comparison. The square's width is set to 40 um on purpose: a square
 * ignores it (side = thickness), else the section would be anisotropic. */
static void test_section_square_whirls_uniformly(void)
{
    pr_motion_result sq = tp_fig8_run(PR_SECTION_SQUARE, 40e-6, 15e-6), ci = tp_fig8_run(PR_SECTION_CIRCLE, 0, 0);
    double swing_sq = (double)((sq.bulge_radius_max - sq.bulge_radius_min) / sq.bulge_radius_max);
    double swing_ci = (double)((ci.bulge_radius_max - ci.bulge_radius_min) / ci.bulge_radius_max);
    printf("  Fig. 8 square 15 x 15 um: %s, f = %.4f Hz, %.2f turns, bulge radius %.4e..%.4e m (swing %.1e), "
           "bulge x %.3e..%.3e m\n", pr_motion_name(sq.motion), (double)sq.frequency, (double)sq.whirl_turns,
           (double)sq.bulge_radius_min, (double)sq.bulge_radius_max, swing_sq, (double)sq.bulge_x_min,
           (double)sq.bulge_x_max);
    printf("  Fig. 8 circle D 15 um  : %s, f = %.4f Hz, swing %.1e\n", pr_motion_name(ci.motion),
           (double)ci.frequency, swing_ci);
    CHECK(sq.motion == PR_MOTION_WHIRLING && ci.motion == PR_MOTION_WHIRLING);
    CHECK(sq.periods >= 5);
    CHECK(swing_sq < TOL(1e-5, 1e-3) && swing_ci < TOL(1e-5, 1e-3));
    CHECK((double)(sq.bulge_x_max - sq.bulge_x_min) < TOL(1e-4, 1e-2) * 15e-3);
}

/* Seed Fig. 8D-F: the 15 wide x 22 um thick rectangle (I2 = 2.15 I1) breaks
 * that symmetry: it turns about X while its radius swings (coupled
 * flapping-whirling): the bulge radius swings by more than 10% over the
 * cycle, and the bulge travels along X (the seed's red dots), here by more
 * than a tenth of L. */
static void test_section_rect_flaps_while_it_whirls(void)
{
    pr_motion_result r = tp_fig8_run(PR_SECTION_RECT, 15e-6, 22e-6);
    double swing = (double)((r.bulge_radius_max - r.bulge_radius_min) / r.bulge_radius_max);
    printf("  Fig. 8 rect 15 x 22 um: %s, f = %.4f Hz (spread %.1e), %.2f turns, bulge radius %.4e..%.4e m "
           "(swing %.3f), bulge x %.3e..%.3e m\n", pr_motion_name(r.motion), (double)r.frequency,
           (double)r.frequency_spread, (double)r.whirl_turns, (double)r.bulge_radius_min,
           (double)r.bulge_radius_max, swing, (double)r.bulge_x_min, (double)r.bulge_x_max);
    CHECK(r.motion == PR_MOTION_COUPLED);
    CHECK(r.periods >= 3 && fabs((double)r.whirl_turns) >= 3);
    CHECK(swing > 0.1);
    CHECK((double)(r.bulge_x_max - r.bulge_x_min) > 0.1 * 15e-3);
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


/* ---- the public API: scene keys, memory, errors ---------------------------- */

/* pr_advance steps of scene.dt exactly as a loop of pr_step would (the same
 * bytes), shortens the last step to land on the target, drops a sliver
 * below 1e-6 dt, refuses a non-finite target, and pr_run stops at t_end. */
static void test_api_advance_and_run(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *a, *b;
    pr_real *xa, *xb;
    int k, same = 1;
    sc.n = 8; sc.t_end = PHOTOROD_R(0.0125);
    a = tr_make(&sc); b = tr_make(&sc);
    if (!a || !b) return;
    CHECK(pr_prestress(a) == PR_OK && pr_prestress(b) == PR_OK);
    for (k = 0; k < 10; k++) CHECK(pr_step(a, sc.dt) == PR_OK);
    CHECK(pr_advance(b, pr_time(a)) == PR_OK);
    xa = (pr_real *)malloc(sizeof(pr_real) * 27); xb = (pr_real *)malloc(sizeof(pr_real) * 27);
    pr_nodes(a, xa); pr_nodes(b, xb);
    for (k = 0; k < 27; k++) same &= xa[k] == xb[k];
    CHECK(same);
    CHECK(pr_time(b) == pr_time(a));
    /* to 12.5 steps: two more whole steps and a half one */
    CHECK(pr_run(b) == PR_OK);
    CHECK_NEAR(pr_time(b), sc.t_end, TOL(1e-15, 1e-9));
    /* a target already passed, or a sliver away: nothing happens */
    CHECK(pr_advance(b, pr_time(b) - sc.dt) == PR_OK);
    CHECK(pr_advance(b, pr_time(b) + PHOTOROD_R(1e-7) * sc.dt) == PR_OK);
    CHECK_NEAR(pr_time(b), sc.t_end, TOL(1e-15, 1e-9));
    CHECK(pr_advance(b, (pr_real)NAN) == PR_ERR_DT);
    CHECK(pr_advance(0, 1) == PR_ERR_ARG && pr_run(0) == PR_ERR_ARG);
    free(xa); free(xb);
    pr_sim_destroy(a); pr_sim_destroy(b);
}

/* Issue 13, item 1: every size is checked. The full model with the finest
 * rule at n = 340 in double (700 in float; 524288 points per joint) needs at
 * least three copies of the cis field (state, backup, trial) and the three
 * arrays of the rule, (3 (n + 1) + 3) 524288 reals: more than 4 GB. On a
 * 32-bit size_t that does not fit: pr_sim_size is 0, pr_sim_init and
 * pr_sim_create fail with PR_ERR_MEMORY without touching the block (the
 * old code wrapped to ~9.5 MB and wrote past it); on 64 bits the size is
 * at least that bound. And the checked arithmetic itself, at the edge. */
static void test_api_sim_size_overflow_checked(void)
{
    pr_scene sc = pr_scene_default();
    unsigned char small[256];
    size_t bytes;
    double bound;
    int err = 0, npts;
    sc.n = TU_IS_FLOAT ? 700 : 340; sc.light_model = PR_LIGHT_FULL; sc.quad_theta = 4096; sc.quad_skin = 32; sc.quad_core = 32;
    CHECK(pr_scene_check(&sc, 0) == PR_OK);
    npts = pr__cis_count(&sc);
    CHECK(npts == (3 * 32 + 32) * 4096); /* 3 skin panels fit in R = 7.5 um at d = 0.56 um */
    bytes = pr_sim_size(&sc);
    bound = (3.0 * (sc.n + 1) + 3) * (double)npts * (double)sizeof(pr_real);
    printf("  n %d full model, 524288 points per joint: pr_sim_size %.4g bytes, at least %.4g (size_t of %d bits)\n",
           sc.n, (double)bytes, bound, (int)(8 * sizeof(size_t)));
    if (bound > (double)(size_t)-1) CHECK(bytes == 0);
    else CHECK((double)bytes >= bound);
    memset(small, 0x5a, sizeof small);
    CHECK(pr_sim_init(small, sizeof small, &sc, &err) == 0 && err == PR_ERR_MEMORY);
    CHECK(small[0] == 0x5a && small[sizeof small - 1] == 0x5a);
    if (bound > (double)(size_t)-1) CHECK(pr_sim_create(&sc, &err) == 0 && err == PR_ERR_MEMORY);
    CHECK(pr__size_mul((size_t)-1 / 2 + 1, 2) == PHOTOROD__SIZE_BAD);
    CHECK(pr__size_mul((size_t)-1 / 3, 3) == (size_t)-1 / 3 * 3);
    CHECK(pr__size_mul(0, (size_t)-1 / 2) == 0);
    {
        size_t at = PHOTOROD__SIZE_BAD - 64, off;
        at &= ~(size_t)15;
        off = pr__take(&at, 1, 32);  /* fits */
        CHECK(at != PHOTOROD__SIZE_BAD && at == off + 32);
        pr__take(&at, 1, 64);        /* does not */
        CHECK(at == PHOTOROD__SIZE_BAD);
        pr__take(&at, 0, 8);         /* and it sticks */
        CHECK(at == PHOTOROD__SIZE_BAD);
    }
}

/* Issue 13, items 3 and 9: a real parameter must be representable in the
 * working precision (finite, and normal unless 0: bead_drag 1e-40 was a
 * float subnormal whose reciprocal is inf, and the bead went to Inf with
 * every call PR_OK); pr_scene_check takes exactly what pr_scene_set takes
 * (Lb = 1.00000005 through the struct was accepted); a fiber must be slender
 * in vacuum too (D 0.02 with mu 0 ran), and the blame goes to the field that
 * is off (L 1e-30 was blamed on D); an accessor that computes says when its
 * result is not finite. */
static void test_api_values_representable(void)
{
    pr_scene sc = pr_scene_default();
    const char *field = 0, *tiny = TU_IS_FLOAT ? "1e-40" : "1e-320", *under = TU_IS_FLOAT ? "1e-50" : "1e-330";
    pr_sim *s;
    pr_real *x, *v;
    pr_quat *q;
    pr_real e = 0, kt = 0;
    int i, n;
    CHECK(pr_scene_set(&sc, "bead_drag", tiny) == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "bead_radius", tiny) == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "pulse_period", under) == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "bead_drag", "1e-30") == PR_OK); /* normal in both */
    sc = pr_scene_default();
    sc.bead_radius = (pr_real)(TU_IS_FLOAT ? 1e-40 : 1e-320);
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "bead_radius") == 0);
    /* the fuzz harness's finding: a normal bead_radius whose drag 6 pi mu a is not (1.2e-38 in
     * float, 1e-306 in double, mu 1e-3): the check names bead_radius */
    sc = pr_scene_default();
    sc.bead_radius = (pr_real)(TU_IS_FLOAT ? 1.2e-38 : 1e-306);
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "bead_radius") == 0);
    sc = pr_scene_default();
    sc.Lb = (pr_real)1.00000005;
    if (!TU_IS_FLOAT) CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "Lb") == 0);
    CHECK(pr_scene_set(&sc, "Lb", "1.00000005") == PR_ERR_VALUE);
    sc = pr_scene_default();
    sc.D = PHOTOROD_R(0.02); sc.mu = 0;
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "D") == 0);
    sc = pr_scene_default();
    sc.L = PHOTOROD_R(1e-30);
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "L") == 0);
    /* the fuzz harness's findings: a value that rounds onto an open bound
     * (nu -0.99999999 is -1 in float) is refused by pr_scene_set as by
     * pr_scene_check; a section whose I underflows (D 2e-38 in float, 1e-77 in
     * double: R^4 below the smallest normal) fails the check, so pr_sim_size is
     * 0, not a size pr_sim_init then refuses */
    sc = pr_scene_default();
    if (pr_scene_set(&sc, "nu", "-0.99999999") == PR_OK) CHECK(pr_scene_check(&sc, 0) == PR_OK);
    if (TU_IS_FLOAT) CHECK(pr_scene_set(&sc, "nu", "-0.99999999") == PR_ERR_VALUE);
    sc = pr_scene_default();
    sc.D = (pr_real)(TU_IS_FLOAT ? 2e-38 : 1e-77); sc.L = sc.D * 100; sc.mu = 0;
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "D") == 0);
    CHECK(pr_sim_size(&sc) == 0);
    /* velocities whose kinetic energy overflows the precision */
    sc = pr_scene_default();
    sc.n = 4;
    s = tr_make(&sc);
    if (!s) return;
    n = pr_segments(s);
    x = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    v = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(n + 1));
    q = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)n);
    pr_nodes(s, x); pr_frames(s, q);
    for (i = 0; i < 3 * (n + 1); i++) v[i] = (pr_real)(TU_IS_FLOAT ? 1e30 : 1e160);
    CHECK(pr_set_state(s, x, q, v, 0) == PR_OK);
    CHECK(pr_energies(s, &e, &kt, 0) == PR_ERR_NONFINITE);
    free(x); free(v); free(q);
    pr_sim_destroy(s);
}

/* pr_scene_set: every listed key parses; angles are degrees; bad keys and
 * values give the named error and leave the scene as it was. */
static void test_api_scene_set(void)
{
    pr_scene sc = pr_scene_default(), before;
    const char *const *keys = pr_scene_keys();
    const char *field = 0;
    int k;
    CHECK(pr_scene_check(&sc, &field) == PR_OK && field == 0);
    CHECK(pr_scene_set(&sc, "psi1", "90") == PR_OK);
    CHECK_NEAR(sc.psi1, M_PI / 2, TOL(1e-15, 1e-7));
    CHECK(pr_scene_set(&sc, "n", "64") == PR_OK && sc.n == 64);
    {   /* an integer written as a zero with a fraction or an exponent is 0, in both precisions
         * (the review's finding: the float parser refused them) */
        static const char *const zeros[] = {"0", "-0", "0.0", "-0.0", "0.00", "0e-1", "0e11", "0e999", "+0.000e+5"};
        int z;
        for (z = 0; z < (int)(sizeof zeros / sizeof zeros[0]); z++) {
            sc.substep_max = 5;
            CHECK(pr_scene_set(&sc, "substep_max", zeros[z]) == PR_OK && sc.substep_max == 0);
        }
        CHECK(pr_scene_set(&sc, "substep_max", "0.5") == PR_ERR_VALUE && sc.substep_max == 0);
        CHECK(pr_scene_set(&sc, "substep_max", "1.6e1") == PR_OK && sc.substep_max == 16);
        sc.substep_max = 8;
    }
    CHECK(pr_scene_set(&sc, "E", "1.5e9") == PR_OK);
    CHECK_REL(sc.E, 1.5e9, TOL(1e-15, 1e-7));
    CHECK(pr_scene_set(&sc, "bc", "clamped-free") == PR_OK && sc.bc == PR_BC_CLAMPED_FREE);
    CHECK(pr_scene_set(&sc, "section", "square") == PR_OK && sc.section == PR_SECTION_SQUARE);
    CHECK(pr_scene_set(&sc, "stepper", "trapezoid") == PR_OK && sc.stepper == PR_STEPPER_TRAPEZOID);
    CHECK(pr_scene_set(&sc, "light_model", "full") == PR_OK && sc.light_model == PR_LIGHT_FULL);
    before = sc;
    CHECK(pr_scene_set(&sc, "nope", "1") == PR_ERR_KEY);
    CHECK(pr_scene_set(&sc, "Lb", "abc") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "Lb", "1.5") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "Lb", "0") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "n", "1") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "n", "2.5") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "L", "-1") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "mu", "nan") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "dt", "1e999") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "bc", "pinned") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "dt", "") == PR_ERR_VALUE);
    CHECK(pr_scene_set(&sc, "dt", "1e-3x") == PR_ERR_VALUE);
    CHECK(pr_scene_set(0, "dt", "1") == PR_ERR_ARG);
    CHECK(memcmp(&sc, &before, sizeof sc) == 0);
    /* every key the library lists is accepted with some value */
    for (k = 0; keys[k]; k++) {
        pr_scene t = pr_scene_default();
        static const char *tries[] = {"1", "0.5", "2", "16", "0", "clamped-clamped", "circle", "bdf2", "full", "linear", 0};
        int ok = 0, i;
        for (i = 0; tries[i] && !ok; i++) ok = pr_scene_set(&t, keys[k], tries[i]) == PR_OK;
        if (!ok) printf("  key %s accepts none of the trial values\n", keys[k]);
        CHECK(ok);
    }
    /* a scene that parses but is inconsistent: D too large for the drag law */
    sc = pr_scene_default();
    sc.D = sc.L;
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "D") == 0);
    CHECK(strcmp(pr_error_string(PR_ERR_NEWTON), pr_error_string(PR_ERR_DT)) != 0);
}

/* The text parser against the C library (issue 16). In float, pr__parse_decimal
 * and pr__decimal_to_float read decimal text straight into the correctly rounded float without
 * double arithmetic: it must equal strtof bit for bit (glibc's strtof is
 * correctly rounded) on random numbers of 1..30 digits across the whole
 * float range, subnormals included, on the exact midpoints between two
 * floats (ties to even), on a midpoint with a nonzero digit past the 120
 * kept ones (rounds up) and on the double just below a midpoint (rounds
 * down); overflow and a nonzero value that rounds to 0 are refused. INT
 * fields take exact integers only. In double the parser is the one it was:
 * checked against strtod to a few ulp. */
static unsigned long long tp_rng = 0x9E3779B97F4A7C15ull;
static unsigned tp_rand(unsigned n)
{
    tp_rng = tp_rng * 6364136223846793005ull + 1442695040888963407ull;
    return (unsigned)((tp_rng >> 33) % n);
}
static int tp_parse(const char *txt, double *x)
{
#if PHOTOROD__CAT(PHOTOROD__IS_FLOAT_, PHOTOROD_REAL)
    float f;
    pr__decimal dec;
    int ok = pr__parse_decimal(txt, &dec) && pr__decimal_to_float(&dec, &f);
    *x = (double)f;
    return ok;
#else
    return pr__parse_number(txt, x);
#endif
}
/* one case: 1 if the parser agrees with the C library */
static int tp_agrees(const char *txt)
{
    char *end;
    double x = 0;
    int ok = tp_parse(txt, &x);
    if (TU_IS_FLOAT) {
        float ref = strtof(txt, &end), got = (float)x;
        int nonzero = strpbrk(txt, "123456789") != 0 && strpbrk(txt, "123456789") < strpbrk(txt, "eE\0");
        if (isinf(ref) || (ref == 0 && nonzero)) return !ok; /* overflow, underflow: refused */
        return ok && memcmp(&got, &ref, sizeof got) == 0;
    } else {
        double ref = strtod(txt, &end);
        if (isinf(ref) || ref == 0 || fabs(ref) < 1e-300) return 1; /* beyond what this test covers */
        return ok && fabs(x - ref) <= 8 * 2.220446049250313e-16 * fabs(ref);
    }
}
static void test_api_parse_number_exact(void)
{
    char txt[400];
    int i, bad = 0, cases = 0;
    /* random numbers: 1..30 digits, the point anywhere, value 1e-48 .. 1e41 */
    for (i = 0; i < 20000; i++) {
        int nd = 1 + (int)tp_rand(30), point = (int)tp_rand((unsigned)nd + 1), k, len = 0;
        int target = (int)tp_rand(90) - 48, e = target - (point - 1);
        if (tp_rand(2)) txt[len++] = '-';
        for (k = 0; k < nd; k++) {
            if (k == point) txt[len++] = '.';
            txt[len++] = (char)(k == 0 ? '1' + tp_rand(9) : '0' + tp_rand(10));
        }
        sprintf(txt + len, "e%d", e);
        if (!TU_IS_FLOAT && (target < -300 || target > 300)) continue;
        cases++;
        if (!tp_agrees(txt)) { if (bad++ < 5) printf("  parse mismatch: %s\n", txt); }
    }
    /* midpoints between neighbouring floats: exact, plus a digit past the
     * 120 kept ones, and the double just below */
    for (i = 0; TU_IS_FLOAT && i < 5000; i++) {
        unsigned int bits = (unsigned int)tp_rand(0x7F000000u) ;
        float f, g;
        double m;
        char *e;
        memcpy(&f, &bits, sizeof f);
        g = nextafterf(f, INFINITY);
        m = 0.5 * ((double)f + (double)g);
        sprintf(txt, "%.119e", m);
        cases++; if (!tp_agrees(txt)) { if (bad++ < 5) printf("  parse mismatch (midpoint): %s\n", txt); }
        e = strchr(txt, 'e');
        {
            char tail[16];
            strcpy(tail, e);
            strcpy(e, "000001");
            strcat(txt, tail);
        }
        cases++; if (!tp_agrees(txt)) { if (bad++ < 5) printf("  parse mismatch (above midpoint): %s\n", txt); }
        sprintf(txt, "%.119e", nextafter(m, 0.0));
        cases++; if (!tp_agrees(txt)) { if (bad++ < 5) printf("  parse mismatch (below midpoint): %s\n", txt); }
    }
    if (bad) printf("  %d of %d cases differ from the C library\n", bad, cases);
    CHECK(bad == 0);
    /* edges: the largest float, overflow, the smallest subnormal, underflow */
    CHECK(tp_agrees("3.4028234663852886e38") && tp_agrees("3.4028236e38") && tp_agrees("1.4e-45"));
    CHECK(tp_agrees("7.006492321624085e-46") && tp_agrees("7.1e-46") && tp_agrees(" -0.0000e-99 "));
    {
        double x;
        CHECK(tp_parse("-0", &x) && x == 0 && signbit(x));
        CHECK(!tp_parse("1e-999", &x) && tp_parse("0e999", &x) && x == 0);
        CHECK(!tp_parse(".", &x) && !tp_parse("1e", &x) && !tp_parse("1e+", &x) && !tp_parse("1 2", &x));
        CHECK(tp_parse(".5", &x) && x == 0.5 && tp_parse("5.", &x) && x == 5 && tp_parse("\t+2.5E+0 ", &x) && x == 2.5);
    }
    /* through pr_scene_set: reals round to nearest, integers are exact */
    {
        pr_scene sc = pr_scene_default();
        CHECK(pr_scene_set(&sc, "L", "0.0150000000000000000000000000000000000000001") == PR_OK);
        if (TU_IS_FLOAT) CHECK(sc.L == strtof("0.015", 0));
        else CHECK_REL(sc.L, strtod("0.015", 0), 4 * 2.220446049250313e-16);
        /* the bound is compared with the value as written: 1.00000005 rounds
         * to 1 in float, and is refused all the same; an exact bound passes */
        CHECK(pr_scene_set(&sc, "Lb", "1.00000005") == PR_ERR_VALUE);
        /* in float exactly, past the digits a double holds (the double build
         * compares the text's double, which is the bound here) */
        if (TU_IS_FLOAT) CHECK(pr_scene_set(&sc, "Lb", "1.0000000000000000000000000000000000000000000000001") == PR_ERR_VALUE);
        CHECK(pr_scene_set(&sc, "Lb", "100000e-5") == PR_OK && sc.Lb == 1);
        CHECK(pr_scene_set(&sc, "nu", "-1") == PR_ERR_VALUE); /* the open bound itself */
        CHECK(pr_scene_set(&sc, "nu", "-0.9") == PR_OK);
        CHECK(pr_scene_set(&sc, "E", "1e13") == PR_OK && pr_scene_set(&sc, "E", "10000000000001") == PR_ERR_VALUE);
        if (TU_IS_FLOAT) CHECK(pr_scene_set(&sc, "E", "10000000000000.001") == PR_ERR_VALUE);
        CHECK(pr_scene_set(&sc, "n", "1.6e1") == PR_OK && sc.n == 16);
        CHECK(pr_scene_set(&sc, "n", "160e-1") == PR_OK && sc.n == 16);
        CHECK(pr_scene_set(&sc, "n", "16.5") == PR_ERR_VALUE && sc.n == 16);
        CHECK(pr_scene_set(&sc, "n", "1e99") == PR_ERR_VALUE && sc.n == 16);
        CHECK(pr_scene_set(&sc, "newton_budget", "1000000000") == PR_OK && sc.newton_budget == 1000000000);
        CHECK(pr_scene_set(&sc, "newton_budget", "999999999") == PR_OK && sc.newton_budget == 999999999);
        CHECK(pr_scene_set(&sc, "newton_budget", "1000000001") == PR_ERR_VALUE);
        if (TU_IS_FLOAT) CHECK(pr_scene_set(&sc, "n", "16.0000000000000001") == PR_ERR_VALUE);
    }
}

/* The key table's bounds in the working precision: each equals the public
 * row's bound rounded to the precision, or the largest finite value where
 * the bound is beyond the range; an INT field's bounds as int. */
static void test_api_key_bounds_in_precision(void)
{
    int i;
    double big = TU_IS_FLOAT ? 3.4028234663852886e38 : 1.7976931348623157e308;
    for (i = 0; i < PHOTOROD__NKEYS; i++) {
        const pr__key *k = &pr__keys[i];
        double lo = k->f.lo > big ? big : k->f.lo < -big ? -big : k->f.lo;
        double hi = k->f.hi > big ? big : k->f.hi < -big ? -big : k->f.hi;
        CHECK((double)k->lo == (double)(pr_real)lo && (double)k->hi == (double)(pr_real)hi);
        if (k->kind == PR__K_INT) CHECK(k->ilo == k->f.lo && k->ihi == k->f.hi);
    }
    /* a bound beyond the float range, as a row could have it */
    CHECK((double)PHOTOROD__BOUND(1e300) == (TU_IS_FLOAT ? big : 1e300));
    CHECK((double)PHOTOROD__BOUND(-1e300) == (TU_IS_FLOAT ? -big : -1e300));
    CHECK((double)PHOTOROD__BOUND(1e308 * 10) == big); /* inf: the largest finite value */
    CHECK(PHOTOROD__BOUND(2.5) == PHOTOROD_R(2.5));
}

/* pr_sim_init on caller memory: no heap; too small a block is refused. */
static void test_api_sim_init_in_caller_memory(void)
{
    pr_scene sc = pr_scene_default();
    size_t need = pr_sim_size(&sc);
    unsigned char *mem = (unsigned char *)malloc(need + 64);
    pr_sim *s;
    int err = 123;
    CHECK(need > 0);
    s = pr_sim_init(mem, need - 1, &sc, &err);
    CHECK(s == 0 && err == PR_ERR_MEMORY);
    s = pr_sim_init(mem + 3, need, &sc, &err); /* unaligned start is fine */
    CHECK(s != 0 && err == PR_OK);
    if (s) {
        CHECK(pr_prestress(s) == PR_OK);
        CHECK(pr_step(s, sc.dt) == PR_OK);
        CHECK(pr_segments(s) == sc.n);
    }
    sc.n = 1;
    CHECK(pr_sim_size(&sc) == 0);
    CHECK(pr_sim_init(mem, need, &sc, &err) == 0 && err == PR_ERR_SCENE);
    CHECK(pr_sim_create(0, &err) == 0 && err == PR_ERR_ARG);
    free(mem);
}

/* A moving clamp: a cantilever in vacuum moving with its clamp at constant
 * velocity translates rigidly (Galilean invariance of the discrete model). */
static void test_rod_moving_clamp_translates_rigidly(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_real *v;
    pr_quat q0;
    int i, k;
    double worst = 0;
    const double u = 0.01; /* [m/s] along Y */
    sc.n = 16; sc.bc = PR_BC_CLAMPED_FREE; sc.mu = 0; sc.light_model = PR_LIGHT_OFF;
    s = tp_make(&sc, 0);
    if (!s) return;
    v = (pr_real *)calloc(3 * (size_t)(sc.n + 1), sizeof(pr_real));
    for (i = 0; i <= sc.n; i++) v[3 * i + 1] = (pr_real)u;
    {
        pr_real *xyz = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(sc.n + 1));
        pr_quat *q = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)sc.n);
        pr_nodes(s, xyz); pr_frames(s, q);
        q0 = q[0];
        CHECK(pr_set_state(s, xyz, q, v, 0) == PR_OK);
        free(xyz); free(q);
    }
    for (k = 1; k <= 100; k++) {
        CHECK(pr_set_clamp(s, 0, pr_v3(0, (pr_real)(u * k * 1e-3), 0), q0) == PR_OK);
        CHECK(pr_step(s, PHOTOROD_R(1e-3)) == PR_OK);
    }
    for (i = 0; i <= sc.n; i++) {
        double d = fabs((double)s->x[i].y - u * 0.1) + fabs((double)s->x[i].z) + fabs((double)s->x[i].x - (double)s->h * i);
        if (d > worst) worst = d;
    }
    printf("  moving clamp, 100 steps: largest departure from rigid translation %.2e m\n", worst);
    CHECK_NEAR(worst / (double)sc.L, 0, TOL(1e-10, 1e-5));
    free(v);
    pr_sim_destroy(s);
}

/* ---- propulsion (PHYSICS.md section 6) -------------------------------------- */

/* PHYSICS.md section 10: a straight rod translated rigidly at v feels
 * -Cn L v across and -Ct L v along its axis, in any orientation. */
static void tp_rigid_translation_drag(int section)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_quat Q = pr_q_normalize(pr_q_exp(pr_v3(PHOTOROD_R(0.7), PHOTOROD_R(-0.4), PHOTOROD_R(1.3))));
    pr_real *xyz, *v;
    pr_quat *q;
    pr_vec3 t, F;
    double L, D, Cn, Ct, lnr;
    int i, k;
    sc.n = 12; sc.bc = PR_BC_FREE_FREE; sc.section = section;
    sc.width = PHOTOROD_R(15e-6); sc.thickness = PHOTOROD_R(22e-6);
    s = tp_make(&sc, 0);
    if (!s) return;
    xyz = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(sc.n + 1));
    v = (pr_real *)malloc(sizeof(pr_real) * 3 * (size_t)(sc.n + 1));
    q = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)sc.n);
    pr_nodes(s, xyz); pr_frames(s, q);
    for (i = 0; i <= sc.n; i++) {
        pr_vec3 p = pr_q_rotate(Q, pr_v3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
        xyz[3 * i] = p.x; xyz[3 * i + 1] = p.y; xyz[3 * i + 2] = p.z;
    }
    for (i = 0; i < sc.n; i++) q[i] = pr_q_mul(Q, q[i]);
    CHECK(pr_set_state(s, xyz, q, 0, 0) == PR_OK);
    t = pr_q_rotate(Q, pr_v3(1, 0, 0)); /* the axis */
    /* a non-circular section drags as the circle of the same area (PHYSICS.md section 6) */
    L = (double)sc.L;
    D = section == PR_SECTION_CIRCLE ? (double)sc.D
      : section == PR_SECTION_SQUARE ? 22e-6 * sqrt(4 / M_PI) : sqrt(4 * 15e-6 * 22e-6 / M_PI);
    lnr = log(L / D);
    Cn = 4 * M_PI * (double)sc.mu / (lnr + 0.84);
    Ct = 2 * M_PI * (double)sc.mu / (lnr - 0.2);
    for (k = 0; k < 2; k++) {
        /* k = 0: across (a direction perpendicular to t), k = 1: along */
        pr_vec3 u = k == 0 ? pr_v3_cross(t, pr_v3(0, 0, 1)) : t, want;
        u = pr_v3_scale(u, PHOTOROD_R(1e-3) / pr_v3_norm(u));
        for (i = 0; i <= sc.n; i++) { v[3 * i] = u.x; v[3 * i + 1] = u.y; v[3 * i + 2] = u.z; }
        CHECK(pr_drag_force(s, v, &F) == PR_OK);
        want = pr_v3_scale(u, (pr_real)(-(k == 0 ? Cn : Ct) * L));
        CHECK_NEAR(pr_v3_norm(pr_v3_sub(F, want)) / pr_v3_norm(want), 0, TOL(1e-10, 1e-5));
    }
    free(xyz); free(v); free(q);
    pr_sim_destroy(s);
}
static void test_prop_rigid_translation_drag(void)
{
    tp_rigid_translation_drag(PR_SECTION_CIRCLE);
    tp_rigid_translation_drag(PR_SECTION_RECT);   /* 15 x 22 um */
    tp_rigid_translation_drag(PR_SECTION_SQUARE); /* side = thickness 22 um, the width ignored */
}

/* run with the propulsive force fed to the tracker; amplitude of F after the
 * transient (half the largest component range) */
static pr_motion_result tp_run_force(pr_scene sc, double t_transient, double *amp)
{
    pr_motion m;
    pr_motion_result r;
    pr_sim *s = tp_make(&sc, 1);
    pr_vec3 F = pr_v3(0, 0, 0);
    double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    long k, steps = (long)(sc.t_end / sc.dt + 0.5);
    int c;
    memset(&r, 0, sizeof r);
    *amp = 0;
    if (!s) return r;
    pr_motion_init(&m, s, -1, (pr_real)t_transient);
    pr_motion_update(&m, s, &F);
    for (k = 0; k < steps; k++) {
        if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
        pr_propulsive_force(s, &F);
        pr_motion_update(&m, s, &F);
        if ((double)pr_time(s) > t_transient) {
            double f[3];
            f[0] = (double)F.x; f[1] = (double)F.y; f[2] = (double)F.z;
            for (c = 0; c < 3; c++) { if (f[c] < lo[c]) lo[c] = f[c]; if (f[c] > hi[c]) hi[c] = f[c]; }
        }
    }
    for (c = 0; c < 3; c++) if (0.5 * (hi[c] - lo[c]) > *amp) *amp = 0.5 * (hi[c] - lo[c]);
    pr_motion_get(&m, &r);
    pr_sim_destroy(s);
    return r;
}

/* A whirling fiber (Fig. 2 scene): mean Fy, Fz below 2% of the amplitude of
 * F(t); mean Fx non-zero, reversed between psi1 and 180 - psi1 (psi2 -> -psi2). */
static void test_prop_whirling_fiber_pushes_along_x(void)
{
    pr_scene a = pr_scene_default(), b;
    pr_motion_result ra, rb;
    double amp_a, amp_b;
    a.t_end = 6;
    b = a; b.psi1 = PHOTOROD_PI - a.psi1; b.psi2 = -a.psi2;
    ra = tp_run_force(a, 2.0, &amp_a);
    rb = tp_run_force(b, 2.0, &amp_b);
    printf("  mean F over whole periods: (%.3e, %.3e, %.3e) N, amplitude %.3e N; mirrored light: Fx = %.3e N\n",
           (double)ra.mean_quantity.x, (double)ra.mean_quantity.y, (double)ra.mean_quantity.z, amp_a,
           (double)rb.mean_quantity.x);
    CHECK(ra.motion == PR_MOTION_WHIRLING);
    CHECK(fabs((double)ra.mean_quantity.y) < 0.02 * amp_a);
    CHECK(fabs((double)ra.mean_quantity.z) < 0.02 * amp_a);
    CHECK(fabs((double)ra.mean_quantity.x) > 0.02 * amp_a);
    CHECK(ra.mean_quantity.x * rb.mean_quantity.x < 0);
    CHECK_REL(-rb.mean_quantity.x, ra.mean_quantity.x, 0.01);
}

/* The planar swimmer (Fig. 6A: Lb 0.95, phi 0, Lambda 500, psi1 30, psi2 0):
 * while it is planar, Fx comes in spikes during the snap-through, always of
 * one sign: every sample with |Fx| above a quarter of the largest has the
 * same sign (the opposite side's largest excursion is printed). Its planar
 * phase is short: see the flapping test. */
static void test_prop_planar_spikes_one_sign(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    static double fx[3000];
    double fbig = 0, zmax, ymax, t_lost = -1, opposite = 0, y_prev;
    int k, nf = 0, snaps = 0, pos = 0, neg = 0;
    sc.Lb = PHOTOROD_R(0.95); sc.phi = 0; sc.intensity = 500; sc.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG; sc.psi2 = 0;
    s = tp_make(&sc, 1);
    if (!s) return;
    y_prev = (double)s->x[sc.n / 2].y;
    for (k = 0; k < 3000; k++) {
        pr_vec3 F;
        double y;
        if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
        tp_planarity(s, &zmax, &ymax);
        if (zmax > 0.01 * ymax) { t_lost = (double)pr_time(s); break; }
        pr_propulsive_force(s, &F);
        y = (double)s->x[sc.n / 2].y;
        if ((y > 0) != (y_prev > 0)) snaps++;
        y_prev = y;
        fx[nf++] = (double)F.x;
        if (fabs((double)F.x) > fbig) fbig = fabs((double)F.x);
    }
    pr_sim_destroy(s);
    for (k = 0; k < nf; k++) {
        if (fx[k] > 0.25 * fbig) pos++;
        if (fx[k] < -0.25 * fbig) neg++;
    }
    for (k = 0; k < nf; k++)
        if ((neg > pos ? fx[k] : -fx[k]) > opposite) opposite = neg > pos ? fx[k] : -fx[k];
    printf("  planar swimmer: %d snaps while planar (lost at %.2f s); spikes: %d samples above |Fx|/4 negative, %d positive; "
           "largest Fx %.3e N, opposite side up to %.1f%% of it\n", snaps, t_lost, neg, pos, fbig, 100 * opposite / fbig);
    CHECK(snaps >= 1);
    CHECK(pos + neg > 0 && (pos == 0 || neg == 0));
}

/* Fig. 7A, 7D (Fig. 3A scene): mean Fx grows with intensity up to 500 W/m^2
 * and, across the runs, Fx against f is close to a straight line. */
static void test_prop_thrust_grows_with_intensity_and_frequency(void)
{
    static const double lam[4] = {100, 200, 350, 500};
    double f[4], fx[4], mf = 0, mx = 0, sxy = 0, sxx = 0, syy = 0, r2, amp;
    int k;
    for (k = 0; k < 4; k++) {
        pr_scene sc = pr_scene_default();
        pr_motion_result r;
        sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG;
        sc.psi2 = 0; sc.intensity = (pr_real)lam[k]; sc.t_end = k == 0 ? 8 : 5;
        r = tp_run_force(sc, 2.0, &amp);
        f[k] = (double)r.frequency; fx[k] = fabs((double)r.mean_quantity.x);
        CHECK(r.periods >= 2);
    }
    for (k = 0; k < 4; k++) { mf += f[k] / 4; mx += fx[k] / 4; }
    for (k = 0; k < 4; k++) { sxy += (f[k] - mf) * (fx[k] - mx); sxx += (f[k] - mf) * (f[k] - mf); syy += (fx[k] - mx) * (fx[k] - mx); }
    r2 = sxy * sxy / (sxx * syy);
    printf("  thrust |mean Fx| = %.3e %.3e %.3e %.3e N at f = %.3f %.3f %.3f %.3f Hz (100..500 W/m^2); R^2 of Fx vs f = %.4f\n",
           fx[0], fx[1], fx[2], fx[3], f[0], f[1], f[2], f[3], r2);
    for (k = 1; k < 4; k++) CHECK(fx[k] > fx[k - 1]);
    CHECK(r2 > 0.95);
}


/* ======================================================================== */
/* ---- light schedules (PHYSICS.md section 4.5) and the free swimmer (section 12) ---- */

/* The interpolation of "0:30,5:30,5.5:150" for psi1 against the closed form, constant outside;
 * each malformed text refused with its named fault and the scene untouched; a plain number
 * clears the schedule; pr_scene_check refuses an unsorted schedule written into the struct. */
static void test_light_schedule_values_and_errors(void)
{
    pr_scene sc = pr_scene_default(), before;
    const double deg = M_PI / 180;
    const char *why = 0;
    pr_schedule sch;
    const char *field = 0;
    struct { const char *text, *why; } bad[] = {
        {"5:30,1:40", "schedule: times not increasing"}, {"0:30,0:40", "schedule: times not increasing"},
        {"0:1,1:1,2:1,3:1,4:1,5:1,6:1,7:1,8:1", "schedule: more than PR_SCHEDULE_KNOTS knots"},
        {"0:abc", "schedule: a malformed or out-of-range value"}, {"0:400", "schedule: a malformed or out-of-range value"},
        {"x:30", "schedule: a malformed time"}, {":30", "schedule: a malformed time"},
        {"0:30,", "schedule: a knot without ':'"}, {"0:30,5", "schedule: a knot without ':'"},
        {"0:30,1e99:40", "schedule: a malformed time"}};
    int i;
    CHECK(pr_scene_set(&sc, "psi1", "0:30,5:30,5.5:150") == PR_OK);
    CHECK(sc.schedule[PR_SCHEDULE_PSI1].count == 3);
    CHECK_NEAR(pr_schedule_value(&sc, PR_SCHEDULE_PSI1, -1), 30 * deg, TOL(1e-15, 1e-7));
    CHECK_NEAR(pr_schedule_value(&sc, PR_SCHEDULE_PSI1, 2), 30 * deg, TOL(1e-15, 1e-7));
    CHECK_NEAR(pr_schedule_value(&sc, PR_SCHEDULE_PSI1, (pr_real)5.25), 90 * deg, TOL(1e-14, 1e-6));
    CHECK_NEAR(pr_schedule_value(&sc, PR_SCHEDULE_PSI1, (pr_real)5.1), (30 + 120 * 0.2) * deg, TOL(1e-14, 1e-6));
    CHECK_NEAR(pr_schedule_value(&sc, PR_SCHEDULE_PSI1, 9), 150 * deg, TOL(1e-15, 1e-7));
    /* the other fields keep their plain values */
    CHECK(pr_schedule_value(&sc, PR_SCHEDULE_PSI2, 3) == sc.psi2);
    CHECK(pr_schedule_value(&sc, PR_SCHEDULE_INTENSITY, 3) == sc.intensity);
    {   /* the direction at t: from the interpolated angles */
        pr_vec3 e = pr_light_direction_at(&sc, (pr_real)5.25);
        CHECK_NEAR(e.x, cos(90 * deg), TOL(1e-14, 1e-6));
        CHECK_NEAR(e.y, sin(90 * deg) * cos((double)sc.psi2), TOL(1e-14, 1e-6));
    }
    before = sc;
    for (i = 0; i < (int)(sizeof bad / sizeof bad[0]); i++) {
        CHECK(pr_scene_set(&sc, "psi1", bad[i].text) == PR_ERR_VALUE);
        CHECK(memcmp(&sc, &before, sizeof sc) == 0);
        why = 0;
        CHECK(pr_schedule_parse("psi1", bad[i].text, &sch, &why) == PR_ERR_VALUE);
        CHECK(why && strcmp(why, bad[i].why) == 0);
        if (why && strcmp(why, bad[i].why)) printf("  '%s': '%s', expected '%s'\n", bad[i].text, why, bad[i].why);
    }
    CHECK(pr_schedule_parse("mu", "0:1", &sch, &why) == PR_ERR_KEY);
    CHECK(pr_scene_set(&sc, "mu", "0:1") == PR_ERR_VALUE); /* no schedule for other keys */
    CHECK(pr_scene_set(&sc, "intensity", "0:0,1:500") == PR_OK);
    CHECK_NEAR(pr_schedule_value(&sc, PR_SCHEDULE_INTENSITY, (pr_real)0.25), 125, TOL(1e-12, 1e-4));
    CHECK(pr_scene_set(&sc, "intensity", "0:-1") == PR_ERR_VALUE); /* below the field's range */
    CHECK(pr_scene_check(&sc, 0) == PR_OK);
    sc.schedule[PR_SCHEDULE_PSI2].count = 2;
    sc.schedule[PR_SCHEDULE_PSI2].t[0] = 1; sc.schedule[PR_SCHEDULE_PSI2].t[1] = 1;
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE && field && strcmp(field, "psi2") == 0);
    sc.schedule[PR_SCHEDULE_PSI2].count = PR_SCHEDULE_KNOTS + 1;
    CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE);
    CHECK(pr_scene_set(&sc, "psi2", "20") == PR_OK); /* a plain number clears it */
    CHECK(sc.schedule[PR_SCHEDULE_PSI2].count == 0 && pr_scene_check(&sc, 0) == PR_OK);
    CHECK(pr_scene_set(&sc, "psi1", "45") == PR_OK && sc.schedule[PR_SCHEDULE_PSI1].count == 0);
}

/* the nodes after `steps` steps of a scene (pre-stressed), into xyz (3 (n+1) values) */
static int ts_nodes_after(pr_scene sc, int steps, pr_real *xyz)
{
    pr_sim *s = tp_make(&sc, 1);
    int k, ok = s != 0;
    for (k = 0; ok && k < steps; k++) ok = pr_step(s, sc.dt) == PR_OK;
    if (ok) pr_nodes(s, xyz);
    pr_sim_destroy(s);
    return ok;
}

/* A schedule that is constant (one knot, or equal knots) is the plain key bit for bit, in a
 * clamped scene and in a free one; a schedule that changes does change the motion. */
static void test_light_schedule_constant_is_the_plain_key(void)
{
    pr_scene a = pr_scene_default(), b, c;
    pr_real xa[3 * 13], xb[3 * 13], xc[3 * 13];
    int fr;
    a.n = 12;
    for (fr = 0; fr < 2; fr++) {
        if (fr) { CHECK(pr_scene_set(&a, "free", "1") == PR_OK); CHECK(pr_scene_set(&a, "bead_radius", "20e-6") == PR_OK); }
        b = a; c = a;
        CHECK(pr_scene_set(&b, "psi1", "0:30") == PR_OK);
        CHECK(pr_scene_set(&b, "psi2", "-1:20,7:20") == PR_OK);
        CHECK(pr_scene_set(&b, "intensity", "0.01:300,0.02:300,0.5:300") == PR_OK);
        CHECK(pr_scene_set(&c, "psi1", "0:30,0.02:30,0.03:150") == PR_OK);
        CHECK(ts_nodes_after(a, 60, xa) && ts_nodes_after(b, 60, xb) && ts_nodes_after(c, 60, xc));
        CHECK(memcmp(xa, xb, sizeof xa) == 0);
        CHECK(memcmp(xa, xc, sizeof xa) != 0);
    }
}

/* the free swimmer of the tests: the seed's Fig. 6 spatial scene (phi 120, Lb 0.95,
 * 500 W/m^2, psi1 30, psi2 0) on a bead of radius a, no inertia (Stokes) */
static pr_scene ts_free_scene(int n, const char *a)
{
    pr_scene sc = pr_scene_default();
    sc.n = n;
    CHECK(pr_scene_set(&sc, "free", "1") == PR_OK);
    CHECK(pr_scene_set(&sc, "bead_radius", a) == PR_OK);
    CHECK(pr_scene_set(&sc, "inertia", "none") == PR_OK);
    CHECK(pr_scene_set(&sc, "Lb", "0.95") == PR_OK);
    CHECK(pr_scene_set(&sc, "phi", "120") == PR_OK);
    CHECK(pr_scene_set(&sc, "intensity", "500") == PR_OK);
    CHECK(pr_scene_set(&sc, "psi1", "30") == PR_OK);
    CHECK(pr_scene_set(&sc, "psi2", "0") == PR_OK);
    return sc;
}

/* resistive-force coefficients of the scene, from PHYSICS.md section 6 (double) */
static void ts_rft(const pr_scene *sc, double *Cn, double *Ct, double *cs)
{
    double A = sc->section == PR_SECTION_CIRCLE ? M_PI * (double)sc->D * (double)sc->D / 4
               : (double)sc->thickness * (double)(sc->section == PR_SECTION_SQUARE ? sc->thickness : sc->width);
    double D = sqrt(4 * A / M_PI), mu = (double)sc->mu, lnr = log((double)sc->L / D); /* area-equivalent D */
    *Cn = 4 * M_PI * mu / (lnr + 0.84);
    *Ct = 2 * M_PI * mu / (lnr - 0.2);
    *cs = 4 * M_PI * mu * (D / 2) * (D / 2); /* spin drag per length, section 12.1 */
}

/* The external force and torque on fiber plus body (about the bead centre), summed from the
 * accessors: the fiber's RFT drag at each node, its spin drag, the bead's Stokes drag; and the
 * largest single contribution. */
static void ts_free_totals(const pr_sim *s, double *Fres, double *Tres, double *Fbig, double *Tbig)
{
    const pr_scene *sc = pr_sim_scene(s);
    int n = pr_segments(s), i;
    pr_real *x = malloc(sizeof(pr_real) * 3 * (size_t)(n + 1)), *w = malloc(sizeof(pr_real) * 3 * (size_t)n);
    pr_quat *q = malloc(sizeof(pr_quat) * (size_t)n);
    pr_vec3 C, V, W;
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, Cn, Ct, cs, a = (double)sc->bead_radius, mu = (double)sc->mu;
    double h = (double)sc->L / n;
    *Fbig = *Tbig = 0;
    pr_nodes(s, x);
    pr_frames(s, q);
    pr_angular_velocities(s, w);
    pr_body(s, &C, 0, &V, &W);
    ts_rft(sc, &Cn, &Ct, &cs);
    for (i = 0; i <= n; i++) { /* the node loads the step used (Fnc) */
        double f[3] = {(double)s->Fnc[i].x, (double)s->Fnc[i].y, (double)s->Fnc[i].z};
        double r[3] = {(double)x[3 * i] - (double)C.x, (double)x[3 * i + 1] - (double)C.y, (double)x[3 * i + 2] - (double)C.z};
        double t[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
        int k;
        for (k = 0; k < 3; k++) { F[k] += f[k]; T[k] += t[k]; }
        if (sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) > *Fbig) *Fbig = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        if (sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) > *Tbig) *Tbig = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    }
    for (i = 0; i < n; i++) { /* spin drag -cs h w3 d3 */
        pr_vec3 d3 = pr_q_rotate(q[i], pr_v3(0, 0, 1));
        double m = -cs * h * (double)w[3 * i + 2];
        T[0] += m * (double)d3.x; T[1] += m * (double)d3.y; T[2] += m * (double)d3.z;
        if (fabs(m) > *Tbig) *Tbig = fabs(m);
    }
    {   /* the bead */
        double Fb[3] = {-6 * M_PI * mu * a * (double)V.x, -6 * M_PI * mu * a * (double)V.y, -6 * M_PI * mu * a * (double)V.z};
        double Tb[3] = {-8 * M_PI * mu * a * a * a * (double)W.x, -8 * M_PI * mu * a * a * a * (double)W.y,
                        -8 * M_PI * mu * a * a * a * (double)W.z};
        int k;
        for (k = 0; k < 3; k++) { F[k] += Fb[k]; T[k] += Tb[k]; }
        if (sqrt(Fb[0] * Fb[0] + Fb[1] * Fb[1] + Fb[2] * Fb[2]) > *Fbig) *Fbig = sqrt(Fb[0] * Fb[0] + Fb[1] * Fb[1] + Fb[2] * Fb[2]);
        if (sqrt(Tb[0] * Tb[0] + Tb[1] * Tb[1] + Tb[2] * Tb[2]) > *Tbig) *Tbig = sqrt(Tb[0] * Tb[0] + Tb[1] * Tb[1] + Tb[2] * Tb[2]);
    }
    *Fres = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    *Tres = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
    free(x); free(w); free(q);
}

/* Free body: the total external force and torque on fiber plus body are zero at every step,
 * relative to the largest single drag contribution (the Stokes regime: no inertia). The
 * balance is that of the converged equations; a free swimmer's Newton runs to its rounding
 * floor by default (newton_tol 1e-13 in double; at the clamped default 1e-9 the sums would be
 * 1.3e-8 and 1e-7, the pre-stress's internal forces being 1e4 times the drag of a node). In
 * float the floor of the sums is set by that ratio: the bound is 64 eps max|lambda| / (largest
 * drag), measured. */
static void test_free_force_and_torque_zero(void)
{
    pr_scene sc = ts_free_scene(16, "20e-6");
    pr_sim *s;
    double worstF = 0, worstT = 0, floor_f = 0;
    int k, i;
    s = tp_make(&sc, 1);
    if (!s) return;
    for (k = 0; k < 300; k++) {
        double Fr, Tr, Fb, Tb, lmax = 0;
        if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
        ts_free_totals(s, &Fr, &Tr, &Fb, &Tb);
        for (i = 0; i < sc.n; i++) if ((double)pr_v3_norm(s->lam[i]) > lmax) lmax = (double)pr_v3_norm(s->lam[i]);
        if (64 * (double)PHOTOROD_EPS * lmax / Fb > floor_f) floor_f = 64 * (double)PHOTOROD_EPS * lmax / Fb;
        if (Fr / Fb > worstF) worstF = Fr / Fb;
        if (Tr / Tb > worstT) worstT = Tr / Tb;
    }
    printf("  300 steps: worst |sum F| %.2e, |sum T| %.2e of the largest single contribution (float bound %.2e)\n",
           worstF, worstT, floor_f);
    CHECK(worstF < (TU_IS_FLOAT ? floor_f : 1e-10));
    CHECK(worstT < (TU_IS_FLOAT ? floor_f : 1e-10));
    pr_sim_destroy(s);
}

/* Solve the dense n x n system A x = b (partial pivoting, double), in place */
static void ts_dense_solve(double *A, double *b, int n)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        int p = j;
        for (i = j + 1; i < n; i++) if (fabs(A[i * n + j]) > fabs(A[p * n + j])) p = i;
        for (k = 0; k < n; k++) { double t = A[j * n + k]; A[j * n + k] = A[p * n + k]; A[p * n + k] = t; }
        { double t = b[j]; b[j] = b[p]; b[p] = t; }
        for (i = j + 1; i < n; i++) {
            double m = A[i * n + j] / A[j * n + j];
            for (k = j; k < n; k++) A[i * n + k] -= m * A[j * n + k];
            b[i] -= m * b[j];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        for (k = i + 1; k < n; k++) b[i] -= A[i * n + k] * b[k];
        b[i] /= A[i * n + i];
    }
}

/* Rigid-body mobility: with the light off, a constant external force and torque on the body of
 * a stiff pre-stressed swimmer make it move as one rigid body; its velocity and angular
 * velocity solve R (V, Omega) = -(F, T), R the 6 x 6 resistance of RFT on the fiber (node
 * velocities V + Omega x (x - C), the segments' lumped drag and spin drag) plus the Stokes
 * bead, built here from the nodes and frames. */
static void test_free_rigid_mobility(void)
{
    pr_scene sc = ts_free_scene(16, "20e-6");
    pr_sim *s;
    const int n = 16;
    pr_real x[3 * 17];
    pr_quat q[16];
    pr_vec3 C, V, W;
    double R[36], b[6], Cn, Ct, cs, h = (double)sc.L / n, a = (double)sc.bead_radius, mu = (double)sc.mu, err = 0, big = 0;
    /* float: a load 1e-7 N, so that the drag is not lost in the rounding of the pre-stress's
     * internal forces (4e-3 N in this stiff fiber), with steps of 1 ms to keep Omega dt small */
    double load = TU_IS_FLOAT ? 1e-7 : 1e-12, dt = TU_IS_FLOAT ? 1e-3 : 1e-2;
    int k, col, i;
    CHECK(pr_scene_set(&sc, "light_model", "off") == PR_OK);
    CHECK(pr_scene_set(&sc, "E", "1e12") == PR_OK); /* stiff: the drag barely bends it, and it relaxes fast */
    /* not round: a round rod has the zero-energy turn mode (PHYSICS.md section 11), in which the
     * body turns about the axis while the shape stands still and only the spin drag resists */
    CHECK(pr_scene_set(&sc, "section", "rect") == PR_OK);
    CHECK(pr_scene_set(&sc, "width", "22e-6") == PR_OK);
    s = tp_make(&sc, 1);
    if (!s) return;
    CHECK(pr_body_load(s, pr_v3((pr_real)load, (pr_real)(2 * load), (pr_real)(-1.5 * load)),
                       pr_v3((pr_real)(4e-3 * load), (pr_real)(-3e-3 * load), (pr_real)(5e-3 * load))) == PR_OK);
    /* 12 steps: the stiff fiber's own relaxation (under 1 ms) is over; in double steps of 10 ms,
     * so that Newton's tolerance on the positions (tol L) is a velocity error of only tol L / dt */
    for (k = 0; k < 12; k++) CHECK(pr_step(s, (pr_real)dt) == PR_OK);
    pr_nodes(s, x);
    pr_frames(s, q);
    pr_body(s, &C, 0, &V, &W);
    ts_rft(&sc, &Cn, &Ct, &cs);
    for (col = 0; col < 6; col++) {
        double U[3] = {0, 0, 0}, O[3] = {0, 0, 0}, F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, vn[17][3];
        if (col < 3) U[col] = 1; else O[col - 3] = 1;
        for (i = 0; i <= n; i++) {
            double r[3] = {(double)x[3 * i] - (double)C.x, (double)x[3 * i + 1] - (double)C.y, (double)x[3 * i + 2] - (double)C.z};
            vn[i][0] = U[0] + O[1] * r[2] - O[2] * r[1];
            vn[i][1] = U[1] + O[2] * r[0] - O[0] * r[2];
            vn[i][2] = U[2] + O[0] * r[1] - O[1] * r[0];
        }
        for (i = 0; i < n; i++) {
            pr_vec3 dq = pr_q_rotate(q[i], pr_v3(0, 0, 1));
            double d3[3] = {(double)dq.x, (double)dq.y, (double)dq.z}, vb[3], vt, f[3], m;
            int e, j;
            for (j = 0; j < 3; j++) vb[j] = 0.5 * (vn[i][j] + vn[i + 1][j]);
            vt = vb[0] * d3[0] + vb[1] * d3[1] + vb[2] * d3[2];
            for (j = 0; j < 3; j++) f[j] = -h * (Cn * vb[j] + (Ct - Cn) * vt * d3[j]);
            for (e = 0; e < 2; e++) { /* half to each node */
                double r[3] = {(double)x[3 * (i + e)] - (double)C.x, (double)x[3 * (i + e) + 1] - (double)C.y,
                               (double)x[3 * (i + e) + 2] - (double)C.z};
                for (j = 0; j < 3; j++) F[j] += 0.5 * f[j];
                T[0] += 0.5 * (r[1] * f[2] - r[2] * f[1]);
                T[1] += 0.5 * (r[2] * f[0] - r[0] * f[2]);
                T[2] += 0.5 * (r[0] * f[1] - r[1] * f[0]);
            }
            m = -cs * h * (O[0] * d3[0] + O[1] * d3[1] + O[2] * d3[2]);
            for (j = 0; j < 3; j++) T[j] += m * d3[j];
        }
        for (i = 0; i < 3; i++) { F[i] -= 6 * M_PI * mu * a * U[i]; T[i] -= 8 * M_PI * mu * a * a * a * O[i]; }
        for (i = 0; i < 3; i++) { R[i * 6 + col] = F[i]; R[(i + 3) * 6 + col] = T[i]; }
    }
    b[0] = -load; b[1] = -2 * load; b[2] = 1.5 * load; b[3] = -4e-3 * load; b[4] = 3e-3 * load; b[5] = -5e-3 * load;
    ts_dense_solve(R, b, 6);
    {
        double got[6] = {(double)V.x, (double)V.y, (double)V.z, (double)W.x, (double)W.y, (double)W.z};
        double sv = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]), sw = sqrt(b[3] * b[3] + b[4] * b[4] + b[5] * b[5]);
        for (i = 0; i < 6; i++) {
            double e = fabs(got[i] - b[i]) / (i < 3 ? sv : sw);
            if (e > err) err = e;
        }
        big = sv;
    }
    printf("  |V| %.3e m/s, |Omega| %.3e rad/s: largest difference from the resistance matrix %.2e (relative)\n", big,
           sqrt(b[3] * b[3] + b[4] * b[4] + b[5] * b[5]), err);
    CHECK(err < TOL(1e-6, 3e-3));
    pr_sim_destroy(s);
}


/* Limit of a large bead: with a = 1 m the body barely moves (V ~ F / (6 pi mu a) ~ 5e-4 of
 * the fiber's speeds), so the fiber's motion is the clamped scene's: the whirl frequency within
 * 1e-3 and the mean thrust (mean F_x, along the swim axis) within 1e-2. The mean F_y, F_z are
 * 0.3% of the force's amplitude and move with the same 5e-4 relative perturbation, so the whole
 * mean vector differs by 1.2e-2 of |mean F| (printed): bounded here by 1e-3 of the amplitude.
 * Inertia as in the clamped scene (full). */
static void test_free_large_bead_recovers_clamped(void)
{
    pr_scene cl = ts_free_scene(16, "1"), fr;
    pr_motion_result rc, rf;
    double dF, dFx, ampc, ampf;
    CHECK(pr_scene_set(&cl, "inertia", "full") == PR_OK);
    cl.t_end = (pr_real)3.5;
    fr = cl;
    CHECK(pr_scene_set(&cl, "free", "0") == PR_OK);
    rc = tp_run_force(cl, 1.5, &ampc);
    rf = tp_run_force(fr, 1.5, &ampf);
    dF = (double)pr_v3_norm(pr_v3_sub(rf.mean_quantity, rc.mean_quantity));
    dFx = fabs((double)(rf.mean_quantity.x - rc.mean_quantity.x)) / fabs((double)rc.mean_quantity.x);
    printf("  clamped %.5f Hz, mean F (%.4g, %.4g, %.4g) nN; free a = 1 m %.5f Hz, (%.4g, %.4g, %.4g) nN:\n"
           "  frequency %.2e, mean F_x %.2e, |mean F| %.2e relative (%.2e of the amplitude %.0f nN)\n",
           (double)rc.frequency, 1e9 * (double)rc.mean_quantity.x, 1e9 * (double)rc.mean_quantity.y,
           1e9 * (double)rc.mean_quantity.z, (double)rf.frequency, 1e9 * (double)rf.mean_quantity.x,
           1e9 * (double)rf.mean_quantity.y, 1e9 * (double)rf.mean_quantity.z,
           fabs((double)(rf.frequency - rc.frequency)) / (double)rc.frequency, dFx,
           dF / (double)pr_v3_norm(rc.mean_quantity), dF / ampc, 1e9 * ampc);
    CHECK(rc.periods >= 3 && rf.periods >= 3);
    CHECK(fabs((double)(rf.frequency - rc.frequency)) < 1e-3 * (double)rc.frequency);
    CHECK(dFx < 1e-2);
    CHECK(dF < 1e-3 * ampc);
}


/* the trail of a free scene after `steps` steps, and its body's axis (the body frame's X) */
static int ts_trail(pr_scene sc, int steps, pr_vec3 *trail, pr_vec3 *axis)
{
    pr_sim *s = tp_make(&sc, 1);
    pr_quat q;
    int k, ok = s != 0;
    for (k = 0; ok && k < steps; k++) ok = pr_step(s, sc.dt) == PR_OK;
    if (ok) { pr_bead(s, trail, 0); pr_body(s, 0, &q, 0, 0); *axis = pr_q_rotate(q, pr_v3(1, 0, 0)); }
    pr_sim_destroy(s);
    return ok;
}

/* Invariance: turning the whole pre-stressed swimmer (and moving it) together with the light
 * turns its trail: trail' = R trail to 1e-9 of its length. */
static void test_free_rotated_scene_rotates_the_trail(void)
{
    pr_scene sa = ts_free_scene(12, "20e-6"), sb;
    pr_quat R = pr_q_axis_angle(pr_v3((pr_real)0.26726, (pr_real)0.53452, (pr_real)0.80178), (pr_real)0.87);
    pr_vec3 eL = pr_q_rotate(R, pr_light_direction(&sa)), ta, tb, ax, C;
    pr_quat q;
    pr_sim *s;
    double err, len;
    int k, ok = 1;
    sb = sa;
    sb.psi1 = (pr_real)acos((double)eL.x);
    sb.psi2 = (pr_real)atan2((double)eL.z, (double)eL.y);
    CHECK(ts_trail(sa, 150, &ta, &ax));
    s = tp_make(&sb, 1);
    if (!s) return;
    CHECK(pr_body(s, &C, &q, 0, 0) == PR_OK);
    CHECK(pr_body_place(s, pr_v3((pr_real)1e-3, (pr_real)-2e-3, (pr_real)5e-4), pr_q_mul(R, q)) == PR_OK);
    for (k = 0; ok && k < 150; k++) ok = pr_step(s, sb.dt) == PR_OK;
    CHECK(ok);
    pr_bead(s, &tb, 0);
    err = (double)pr_v3_norm(pr_v3_sub(tb, pr_q_rotate(R, ta)));
    len = (double)pr_v3_norm(ta);
    printf("  trail %.3e m; turned and moved scene: |trail' - R trail| = %.2e of it\n", len, err / len);
    CHECK(len > 0 && err < TOL(1e-9, 1e-3) * len);
    pr_sim_destroy(s);
}

/* Invariance: (psi1, psi2) -> (180 - psi1, -psi2) reverses the swimming direction along the
 * swim axis X (the light mirrored front to back; the bead makes the swimmer only nearly
 * symmetric, so the sign is the claim). Steering: a schedule that turns the light that way at
 * 0.4 s reverses it mid-run. */
static void test_free_reversed_light_reverses_the_swimmer(void)
{
    pr_scene sa = ts_free_scene(12, "50e-6"), sb, sc;
    pr_vec3 ta, tb, tc, t0, ax;
    double half;
    sb = sa;
    CHECK(pr_scene_set(&sb, "psi1", "150") == PR_OK);
    CHECK(pr_scene_set(&sb, "psi2", "-0") == PR_OK);
    CHECK(ts_trail(sa, 1000, &ta, &ax) && ts_trail(sb, 1000, &tb, &ax));
    printf("  1 s: psi1 30 moves the bead %.3e m along X, psi1 150 %.3e m\n", (double)ta.x, (double)tb.x);
    CHECK(ta.x * tb.x < 0);
    /* the reversing schedule: psi1 30 until 0.4 s, 150 from 0.5 s */
    sc = sa;
    CHECK(pr_scene_set(&sc, "psi1", "0:30,0.4:30,0.5:150") == PR_OK);
    CHECK(ts_trail(sa, 400, &t0, &ax) && ts_trail(sc, 1400, &tc, &ax));
    half = (double)(tc.x - t0.x);
    printf("  reversing schedule: %.3e m along X by 0.4 s, then %.3e m by 1.4 s\n", (double)t0.x, half);
    CHECK(t0.x * half < 0);
}

/* Steering: a schedule that tilts the light from psi1 30 to 60 deg at 0.3 s turns the
 * swimmer's heading (the body axis) differently from the steady light: the angle between the
 * two headings after 1.5 s, measured, against the steady light's own turn. */
static void test_free_turning_schedule_turns_the_heading(void)
{
    pr_scene sa = ts_free_scene(12, "50e-6"), sb;
    pr_vec3 ta, tb, aa, ab;
    double turn_a, between;
    sb = sa;
    CHECK(pr_scene_set(&sb, "psi1", "0:30,0.3:30,0.4:60") == PR_OK);
    CHECK(ts_trail(sa, 1500, &ta, &aa) && ts_trail(sb, 1500, &tb, &ab));
    turn_a = acos(fmin(1.0, (double)aa.x));
    between = acos(fmin(1.0, (double)pr_v3_dot(aa, ab)));
    printf("  1.5 s: steady light turns the heading by %.3e rad; the schedule's heading is %.3e rad from it\n", turn_a,
           between);
    CHECK(between > 0.5 * turn_a && between > 1e-3);
}


/* The free swimmer's scene checks name the field at fault; the calls that make no sense for it
 * are refused; a step that fails leaves the state (body included) byte for byte as it was. */
static void test_free_errors_and_failed_step(void)
{
    pr_scene sc = ts_free_scene(8, "20e-6"), bad;
    const char *field = 0;
    pr_sim *s, *c;
    unsigned char *copy;
    pr_vec3 C0, C1;
    pr_quat zq = {0, 0, 0, 0};
    int k;
    bad = sc; bad.bead_radius = 0;
    CHECK(pr_scene_check(&bad, &field) == PR_ERR_SCENE && field && strcmp(field, "bead_radius") == 0);
    bad = sc; bad.mu = 0;
    CHECK(pr_scene_check(&bad, &field) == PR_ERR_SCENE && field && strcmp(field, "mu") == 0);
    bad = sc; bad.bc = PR_BC_CLAMPED_FREE;
    CHECK(pr_scene_check(&bad, &field) == PR_ERR_SCENE && field && strcmp(field, "bc") == 0);
    /* the massless body's algebraic balance needs b1 = 0 (PHYSICS.md 12.2) */
    bad = sc; bad.stepper = PR_STEPPER_TRAPEZOID;
    CHECK(pr_scene_check(&bad, &field) == PR_ERR_SCENE && field && strcmp(field, "stepper") == 0);
    bad = sc; bad.rho_inf = (pr_real)0.5;
    CHECK(pr_scene_check(&bad, &field) == PR_ERR_SCENE && field && strcmp(field, "rho_inf") == 0);
    bad = sc; bad.stepper = PR_STEPPER_EULER;
    CHECK(pr_scene_check(&bad, &field) == PR_OK);
    bad = sc;
    CHECK(pr_scene_set(&bad, "free", "2") == PR_ERR_VALUE);
    s = tp_make(&sc, 1);
    if (!s) return;
    CHECK(pr_set_clamp(s, 1, pr_v3(0, 0, 0), pr__q_reference()) == PR_ERR_BC);
    CHECK(pr_body_load(s, pr_v3((pr_real)NAN, 0, 0), pr_v3(0, 0, 0)) == PR_ERR_VALUE);
    CHECK(pr_body_place(s, pr_v3(0, 0, 0), zq) == PR_ERR_VALUE);
    {   /* finite components whose norm overflows (it would normalise to zero): refused, nothing moved */
        pr_real huge = (pr_real)(sizeof(pr_real) == sizeof(float) ? 3e38 : 1e200);
        pr_quat big;
        pr_real x0[27], x1[27];
        big.w = huge; big.x = huge; big.y = 0; big.z = 0;
        pr_nodes(s, x0);
        CHECK(pr_body_place(s, pr_v3(0, 0, 0), big) == PR_ERR_VALUE);
        pr_nodes(s, x1);
        CHECK(memcmp(x0, x1, sizeof x0) == 0);
    }
    {   /* a clamped scene has no body */
        pr_scene cl = pr_scene_default();
        cl.n = 8;
        c = tp_make(&cl, 0);
        if (c) {
            CHECK(pr_body(c, &C0, 0, 0, 0) == PR_ERR_BC);
            CHECK(pr_body_load(c, pr_v3(0, 0, 0), pr_v3(0, 0, 0)) == PR_ERR_BC);
            pr_sim_destroy(c);
        }
    }
    for (k = 0; k < 20; k++) CHECK(pr_step(s, sc.dt) == PR_OK);
    CHECK(pr_body(s, &C0, 0, 0, 0) == PR_OK);
    copy = malloc(s->state_bytes);
    memcpy(copy, s->state, s->state_bytes);
    s->sc.newton_max = 1; s->sc.substep_max = 0; /* one iteration, no halving: the step cannot converge */
    CHECK(pr_step(s, (pr_real)0.05) == PR_ERR_NEWTON);
    CHECK(memcmp(copy, s->state, s->state_bytes) == 0);
    CHECK(pr_body(s, &C1, 0, 0, 0) == PR_OK && memcmp(&C0, &C1, sizeof C0) == 0);
    s->sc.newton_max = 25; s->sc.substep_max = 8;
    CHECK(pr_step(s, sc.dt) == PR_OK);
    free(copy);
    pr_sim_destroy(s);
}

/* ======================================================================== */
/* ---- stability: the lowest eigenvalue of the constrained Hessian --------- */

/* The dense reference on the same constrained Hessian (pr_stability): the
 * library's static Newton matrix at the state (its pr__eig_build: no
 * regularisations, the chosen multipliers), symmetrised here; G its
 * constraint rows; the clamped displacements removed; the turn (if the
 * library excludes it) one more constraint; an orthonormal basis of null(G)
 * by Gram-Schmidt; the pencil (Z^T H Z, Z^T M Z) by Cholesky and cyclic
 * Jacobi, all in double. Returns the eigenvalues in ev (ascending), their
 * number, and the dense H, M, G-basis for the mode checks. */
typedef struct {
    int np, d;            /* free primal unknowns, null-space dimension */
    int *map;             /* band index of each free primal unknown */
    double *H, *M, *Z;    /* np x np, np (diagonal), np x d */
    double *ev;           /* d eigenvalues, ascending */
    int excluded;
} te_dense;

static void te_jacobi(int n, double *A, double *ev)
{
    int sweep, p, q, k;
    for (sweep = 0; sweep < 100; sweep++) {
        double off = 0, diag = 0;
        for (p = 0; p < n; p++) { diag += A[p * n + p] * A[p * n + p]; for (q = p + 1; q < n; q++) off += A[p * n + q] * A[p * n + q]; }
        if (off <= 1e-32 * diag) break;
        for (p = 0; p < n; p++)
            for (q = p + 1; q < n; q++) {
                double apq = A[p * n + q], th, t, c, s;
                if (fabs(apq) < 1e-300) continue;
                th = (A[q * n + q] - A[p * n + p]) / (2 * apq);
                t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1));
                c = 1 / sqrt(t * t + 1); s = t * c;
                for (k = 0; k < n; k++) { /* columns p, q */
                    double akp = A[k * n + p], akq = A[k * n + q];
                    A[k * n + p] = c * akp - s * akq; A[k * n + q] = s * akp + c * akq;
                }
                for (k = 0; k < n; k++) { /* rows p, q */
                    double apk = A[p * n + k], aqk = A[q * n + k];
                    A[p * n + k] = c * apk - s * aqk; A[q * n + k] = s * apk + c * aqk;
                }
            }
    }
    for (p = 0; p < n; p++) ev[p] = A[p * n + p];
    for (p = 0; p < n; p++) /* sort */
        for (q = p + 1; q < n; q++) if (ev[q] < ev[p]) { double t = ev[p]; ev[p] = ev[q]; ev[q] = t; }
}

static void te_dense_free(te_dense *D) { free(D->map); free(D->H); free(D->M); free(D->Z); free(D->ev); }

static int te_dense_build(pr_sim *s, const pr_stability_opts *opts, te_dense *D)
{
    int N = s->N, i, j, k, m = 0, r, nrow, *pos;
    double *G, *Q, *B, *C, *A, mth = (double)s->h / (double)s->sc.L;
    pr__eig eg;
    pr_real *u = 0, dummy;
    memset(D, 0, sizeof *D);
    pr__eig_begin(s, opts, &eg);
    pr__eig_setup(s, &eg, &u, &dummy); /* the library's matrix in ab, its turn mode in u */
    D->excluded = u != 0;
    D->map = (int *)malloc(sizeof(int) * (size_t)N);
    pos = (int *)malloc(sizeof(int) * (size_t)N);
    for (k = 0; k < N; k++) {
        pos[k] = -1;
        if (pr__var_kind(k) == 2 || pr__var_clamped(s, k)) continue;
        pos[k] = D->np; D->map[D->np++] = k;
    }
    D->H = (double *)calloc((size_t)D->np * (size_t)D->np, sizeof(double));
    D->M = (double *)calloc((size_t)D->np, sizeof(double));
    nrow = 3 * s->n + (u ? 1 : 0);
    G = (double *)calloc((size_t)nrow * (size_t)D->np, sizeof(double));
    for (i = 0; i < D->np; i++) {
        int bi = D->map[i];
        D->M[i] = pr__var_kind(bi) == 1 ? mth : 0;
        for (j = 0; j < D->np; j++) {
            int bj = D->map[j];
            if (abs(bi - bj) <= PR_BAND_WIDTH) D->H[i * D->np + j] = -0.5 * ((double)pr__jac_get(s, bi, bj) + (double)pr__jac_get(s, bj, bi));
        }
    }
    for (k = 0; k < N; k++) {
        if (pr__var_kind(k) != 2) continue;
        for (j = k - 11 < 0 ? 0 : k - 11; j <= k + 11 && j < N; j++)
            if (pos[j] >= 0) G[m * D->np + pos[j]] = (double)pr__jac_get(s, k, j);
        m++;
    }
    if (u) { for (j = 0; j < D->np; j++) G[m * D->np + j] = D->M[j] * (double)u[D->map[j]]; m++; }
    /* orthonormal rows of G (modified Gram-Schmidt, twice), then the complement */
    Q = (double *)calloc((size_t)nrow * (size_t)D->np, sizeof(double));
    for (i = 0, r = 0; i < m; i++) {
        double nrm0 = 0, nrm = 0;
        int pass;
        for (j = 0; j < D->np; j++) { Q[r * D->np + j] = G[i * D->np + j]; nrm0 += G[i * D->np + j] * G[i * D->np + j]; }
        for (pass = 0; pass < 2; pass++)
            for (k = 0; k < r; k++) {
                double dp = 0;
                for (j = 0; j < D->np; j++) dp += Q[k * D->np + j] * Q[r * D->np + j];
                for (j = 0; j < D->np; j++) Q[r * D->np + j] -= dp * Q[k * D->np + j];
            }
        for (j = 0; j < D->np; j++) nrm += Q[r * D->np + j] * Q[r * D->np + j];
        if (nrm <= 1e-12 * nrm0) continue; /* dependent (a taut rod) */
        for (j = 0; j < D->np; j++) Q[r * D->np + j] /= sqrt(nrm);
        r++;
    }
    D->d = D->np - r;
    D->Z = (double *)calloc((size_t)D->np * (size_t)D->d, sizeof(double));
    {
        double *w = (double *)malloc(sizeof(double) * (size_t)D->np);
        int got = 0, e;
        for (e = 0; e < D->np && got < D->d; e++) {
            double nrm = 0;
            int pass;
            for (j = 0; j < D->np; j++) w[j] = j == e ? 1 : 0;
            for (pass = 0; pass < 2; pass++) {
                for (k = 0; k < r; k++) {
                    double dp = 0;
                    for (j = 0; j < D->np; j++) dp += Q[k * D->np + j] * w[j];
                    for (j = 0; j < D->np; j++) w[j] -= dp * Q[k * D->np + j];
                }
                for (k = 0; k < got; k++) {
                    double dp = 0;
                    for (j = 0; j < D->np; j++) dp += D->Z[j * D->d + k] * w[j];
                    for (j = 0; j < D->np; j++) w[j] -= dp * D->Z[j * D->d + k];
                }
            }
            for (j = 0; j < D->np; j++) nrm += w[j] * w[j];
            if (nrm < 0.1) continue;
            for (j = 0; j < D->np; j++) D->Z[j * D->d + got] = w[j] / sqrt(nrm);
            got++;
        }
        free(w);
        if (got != D->d) { free(G); free(Q); free(pos); return 0; }
    }
    /* Hr = Z^T H Z, Mr = Z^T M Z = C C^T, A = C^-1 Hr C^-T */
    B = (double *)calloc((size_t)D->np * (size_t)D->d, sizeof(double)); /* H Z */
    for (i = 0; i < D->np; i++)
        for (k = 0; k < D->d; k++) {
            double sum = 0;
            for (j = 0; j < D->np; j++) sum += D->H[i * D->np + j] * D->Z[j * D->d + k];
            B[i * D->d + k] = sum;
        }
    A = (double *)calloc((size_t)D->d * (size_t)D->d, sizeof(double));
    C = (double *)calloc((size_t)D->d * (size_t)D->d, sizeof(double));
    for (i = 0; i < D->d; i++)
        for (k = 0; k < D->d; k++) {
            double sh = 0, sm = 0;
            for (j = 0; j < D->np; j++) { sh += D->Z[j * D->d + i] * B[j * D->d + k]; sm += D->Z[j * D->d + i] * D->M[j] * D->Z[j * D->d + k]; }
            A[i * D->d + k] = sh; C[i * D->d + k] = sm;
        }
    for (j = 0; j < D->d; j++) { /* Cholesky, lower, in place */
        double sum = C[j * D->d + j];
        for (k = 0; k < j; k++) sum -= C[j * D->d + k] * C[j * D->d + k];
        if (!(sum > 0)) { free(G); free(Q); free(pos); free(A); free(B); free(C); return 0; }
        C[j * D->d + j] = sqrt(sum);
        for (i = j + 1; i < D->d; i++) {
            double t = C[i * D->d + j];
            for (k = 0; k < j; k++) t -= C[i * D->d + k] * C[j * D->d + k];
            C[i * D->d + j] = t / C[j * D->d + j];
        }
    }
    for (k = 0; k < D->d; k++) /* A <- C^-1 A (columns), then A <- A C^-T (rows) */
        for (i = 0; i < D->d; i++) {
            double t = A[i * D->d + k];
            for (j = 0; j < i; j++) t -= C[i * D->d + j] * A[j * D->d + k];
            A[i * D->d + k] = t / C[i * D->d + i];
        }
    for (k = 0; k < D->d; k++)
        for (i = 0; i < D->d; i++) {
            double t = A[k * D->d + i];
            for (j = 0; j < i; j++) t -= C[i * D->d + j] * A[k * D->d + j];
            A[k * D->d + i] = t / C[i * D->d + i];
        }
    for (i = 0; i < D->d; i++) /* symmetrise the rounding */
        for (k = i + 1; k < D->d; k++) A[i * D->d + k] = A[k * D->d + i] = 0.5 * (A[i * D->d + k] + A[k * D->d + i]);
    D->ev = (double *)malloc(sizeof(double) * (size_t)D->d);
    te_jacobi(D->d, A, D->ev);
    free(G); free(Q); free(pos); free(A); free(B); free(C);
    return 1;
}

/* v^T H v / v^T M v and |G v| of a library mode (PHOTOROD_MODE_SIZE values) under the dense matrices */
static double te_mode_rayleigh(const pr_sim *s, const te_dense *D, const pr_real *mode)
{
    double num = 0, den = 0, *v = (double *)calloc((size_t)D->np, sizeof(double));
    int i, j, nx = 3 * (s->n + 1);
    for (i = 0; i < D->np; i++) {
        int b = D->map[i], kind = pr__var_kind(b), node = b / 9, c = b % 3;
        v[i] = kind == 0 ? (double)mode[3 * node + c] : (double)mode[nx + 3 * node + c];
    }
    for (i = 0; i < D->np; i++) { den += D->M[i] * v[i] * v[i]; for (j = 0; j < D->np; j++) num += v[i] * D->H[i * D->np + j] * v[j]; }
    free(v);
    return num / den;
}

/* a pre-stressed sim in the dark (kappa0 is the test's); section
 * PR_SECTION_RECT is the seed's Fig. 8 rectangle, 15 um wide (along d2) and
 * 22 um thick (along d1), TE_RECT_FLAT the same turned, 22 wide, 15 thick */
#define TE_RECT_FLAT 99
static pr_sim *te_make(int n, double Lb, double phi_deg, int section, int bc)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    int err = 0;
    sc.n = n; sc.Lb = (pr_real)Lb; sc.phi = (pr_real)(phi_deg * M_PI / 180); sc.light_model = PR_LIGHT_OFF;
    sc.stability = 1;
    sc.section = section == TE_RECT_FLAT ? PR_SECTION_RECT : section; sc.bc = bc;
    if (section == PR_SECTION_RECT) { sc.width = PHOTOROD_R(15e-6); sc.thickness = PHOTOROD_R(22e-6); }
    if (section == TE_RECT_FLAT) { sc.width = PHOTOROD_R(22e-6); sc.thickness = PHOTOROD_R(15e-6); }
    s = pr_sim_create(&sc, &err);
    CHECK(s != 0);
    if (s && bc == PR_BC_CLAMPED_CLAMPED) CHECK(pr_prestress(s) == PR_OK);
    return s;
}

/* a generic state: frames turned at random, kappa0 and the internal forces at random */
static void te_scramble(pr_sim *s, unsigned long long seed)
{
    int i;
    for (i = 0; i < s->n; i++)
        s->q[i] = pr_q_update(s->q[i], pr_v3((pr_real)(0.2 * (tr_rnd(&seed) - 0.5)), (pr_real)(0.2 * (tr_rnd(&seed) - 0.5)),
                                             (pr_real)(0.2 * (tr_rnd(&seed) - 0.5))));
    for (i = 0; i <= s->n; i++)
        s->kappa0[i] = pr_v3((pr_real)(200 * (tr_rnd(&seed) - 0.5)), (pr_real)(200 * (tr_rnd(&seed) - 0.5)), (pr_real)(50 * tr_rnd(&seed)));
    for (i = 0; i < s->n; i++)
        s->lam[i] = pr_v3((pr_real)(-2e-6 * tr_rnd(&seed)), (pr_real)(4e-7 * (tr_rnd(&seed) - 0.5)), (pr_real)(4e-7 * (tr_rnd(&seed) - 0.5)));
}

/* Issue 6: the banded eigensolver matches the dense one on the same
 * constrained Hessian for n <= 24 to 1e-8 relative (double; float 1e-4):
 * generic (non-equilibrium) states of a round and a rectangular fiber and of
 * a cantilever, with both choices of multipliers; pre-stressed equilibria,
 * the round one with its null mode excluded; the turn excluded under
 * PR_EXCLUDE_TURN. The mode is an eigenvector (its Rayleigh quotient under the
 * dense matrices) and pr_eigenvalues_below counts as the dense spectrum does. */
static void test_eig_matches_dense(void)
{
    static const struct { int n, section, bc, scramble, exclude, mult; double Lb, phi; } cs[] = {
        {12, PR_SECTION_CIRCLE, PR_BC_CLAMPED_CLAMPED, 1, PR_EXCLUDE_NULL, PR_MULTIPLIERS_STATIC, 0.9, 60},
        {24, PR_SECTION_CIRCLE, PR_BC_CLAMPED_CLAMPED, 1, PR_EXCLUDE_NULL, PR_MULTIPLIERS_CURRENT, 0.9, 60},
        {16, PR_SECTION_RECT, PR_BC_CLAMPED_CLAMPED, 1, PR_EXCLUDE_NULL, PR_MULTIPLIERS_STATIC, 0.9, 60},
        {10, PR_SECTION_CIRCLE, PR_BC_CLAMPED_FREE, 1, PR_EXCLUDE_NULL, PR_MULTIPLIERS_STATIC, 1, 0},
        {24, PR_SECTION_CIRCLE, PR_BC_CLAMPED_CLAMPED, 0, PR_EXCLUDE_NULL, PR_MULTIPLIERS_STATIC, 0.9, 60},
        {20, PR_SECTION_RECT, PR_BC_CLAMPED_CLAMPED, 0, PR_EXCLUDE_NULL, PR_MULTIPLIERS_STATIC, 0.95, 120},
        {16, PR_SECTION_CIRCLE, PR_BC_CLAMPED_CLAMPED, 1, PR_EXCLUDE_TURN, PR_MULTIPLIERS_STATIC, 0.95, 0},
    };
    int c;
    for (c = 0; c < (int)(sizeof cs / sizeof cs[0]); c++) {
        pr_stability_opts o;
        pr_stability st;
        te_dense D;
        pr_sim *s = te_make(cs[c].n, cs[c].Lb, cs[c].phi, cs[c].section, cs[c].bc);
        pr_real *mode;
        double rq, lo, rel;
        int k, below = 0, want;
        if (!s) return;
        o.exclude = cs[c].exclude; o.multipliers = cs[c].mult;
        if (cs[c].scramble) te_scramble(s, 1000 + (unsigned long long)c);
        mode = (pr_real *)malloc(sizeof(pr_real) * (size_t)PHOTOROD_MODE_SIZE(cs[c].n));
        k = pr_stability_analysis(s, &o, &st, mode);
        if (k != PR_OK) printf("  case %d: %s\n", c, pr_error_string(k));
        CHECK(k == PR_OK);
        CHECK(te_dense_build(s, &o, &D));
        if (!D.ev) { pr_sim_destroy(s); free(mode); continue; }
        lo = D.ev[0];
        rel = fabs((double)st.sigma - lo) / fabs(lo);
        rq = te_mode_rayleigh(s, &D, mode);
        printf("  n %2d %s %s %s%s: banded %.12g dense %.12g (rel %.1e, next %.5g), mode RQ rel %.1e, excluded %d, "
               "%d iterations, %d factorizations, %d counts\n",
               cs[c].n, cs[c].section == PR_SECTION_CIRCLE ? "circle" : "rect", cs[c].bc == PR_BC_CLAMPED_FREE ? "cantilever" : "clamped",
               cs[c].scramble ? "generic" : "equilibrium", cs[c].exclude == PR_EXCLUDE_TURN ? " turn excluded" : "",
               (double)st.sigma, lo, rel, D.ev[1], fabs(rq - lo) / fabs(lo), st.excluded, st.iterations, st.factorizations,
               st.counts);
        CHECK_NEAR(rel, 0, TOL(1e-8, 1e-4));
        CHECK_NEAR(fabs(rq - lo) / fabs(lo), 0, TOL(1e-8, 1e-4));
        CHECK(st.excluded == D.excluded);
        CHECK(st.excluded == (cs[c].exclude == PR_EXCLUDE_TURN || (!cs[c].scramble && cs[c].section == PR_SECTION_CIRCLE)));
        for (k = 0, want = 0; k < D.d; k++) want += D.ev[k] < 0;
        CHECK(st.unstable_modes == want);
        /* inertia counts between the dense eigenvalues */
        for (k = 0; k < 4 && k + 1 < D.d; k++) {
            double mid = 0.5 * (D.ev[k] + D.ev[k + 1]);
            if (D.ev[k + 1] - D.ev[k] < TOL(1e-6, 1e-2) * (1 + fabs(mid))) continue;
            CHECK(pr_eigenvalues_below(s, &o, (pr_real)mid, &below) == PR_OK);
            CHECK(below == k + 1);
        }
        te_dense_free(&D);
        free(mode);
        pr_sim_destroy(s);
    }
}

/* Issue 6: a straight clamped-clamped rod (Lb = 1) with the internal forces
 * set to -P e_X (the geometric stiffness comes from them): the lowest
 * eigenvalue crosses zero at the Euler load 4 pi^2 E I / L^2 within 0.5% at
 * n = 64. With the metric int |dtheta|^2 ds the bending eigenvalue is
 * sigma = P_E,discrete - P, linear in P, so two values bracket the crossing
 * and linear interpolation finds it; below ~0.83 P_E the lowest is the
 * twist mode pi^2 G J / (E I), which P does not change. */
static void test_eig_euler_crossing(void)
{
    pr_sim *s = te_make(64, 1, 0, PR_SECTION_CIRCLE, PR_BC_CLAMPED_CLAMPED);
    double PE, p[2] = {0.97, 1.03}, sg[2], pc, twist;
    pr_stability st;
    int i, k, below = -1;
    if (!s) return;
    PE = 4 * M_PI * M_PI * (double)s->B[0] / ((double)s->sc.L * (double)s->sc.L);
    for (k = 0; k < 2; k++) {
        for (i = 0; i < s->n; i++) s->lam[i] = pr_v3((pr_real)(-p[k] * PE), 0, 0);
        CHECK(pr_stability_analysis(s, 0, &st, 0) == PR_OK);
        sg[k] = (double)st.sigma;
        CHECK(st.unstable_modes == (k == 0 ? 0 : 2)); /* bending about Y and Z: a double eigenvalue */
    }
    pc = p[0] + (p[1] - p[0]) * sg[0] / (sg[0] - sg[1]);
    for (i = 0; i < s->n; i++) s->lam[i] = pr_v3(0, 0, 0);
    CHECK(pr_stability_analysis(s, 0, &st, 0) == PR_OK);
    twist = M_PI * M_PI * (double)s->B[2] / (double)s->B[0];
    for (i = 0; i < s->n; i++) s->lam[i] = pr_v3((pr_real)(-1.01 * pc * PE), 0, 0);
    CHECK(pr_eigenvalues_below(s, 0, 0, &below) == PR_OK);
    printf("  sigma L^2/EI = %.6f at P = %.2f P_E, %.6f at %.2f P_E: crossing at P = %.6f P_E (%.2e off); "
           "unloaded: %.6f (twist pi^2 GJ/EI = %.6f), below 0 at 1.01 P_cross: %d\n",
           sg[0], p[0], sg[1], p[1], pc, pc - 1, (double)st.sigma, twist, below);
    CHECK_NEAR(pc, 1, 0.005);
    CHECK_NEAR((double)st.sigma, twist, 0.005 * twist);
    CHECK(below == 2);
    CHECK(st.excluded == 0); /* a straight fiber on the axis: the turn moves nothing */
    pr_sim_destroy(s);
}

/* Issue 6: buckled equilibria from the pre-stress are stable: the lowest
 * eigenvalue is positive, for the seed's twisted Lb 0.9 / phi 60 (round: the
 * null mode is excluded, and it is a null mode: its Rayleigh quotient is 0
 * to rounding) and for the untwisted Lb 0.95 of Fig. 5 at t = 0 (likewise),
 * and for a flat rectangle buckled across its thin side (no null mode); with
 * the null mode kept (PR_EXCLUDE_NONE) the lowest is that zero. FINDING: the
 * seed's Fig. 8 rectangle (22 um thick along d1) is pre-stressed toward +Y,
 * across its THICK side: that equilibrium is a saddle (two negative
 * eigenvalues, the lowest about -42 at Lb 0.9 / phi 60): it would rather bend the other
 * way. */
static void test_eig_buckled_equilibrium_positive(void)
{
    static const struct { double Lb, phi; int section; } cs[] = {
        {0.9, 60, PR_SECTION_CIRCLE}, {0.95, 0, PR_SECTION_CIRCLE}, {0.9, 60, TE_RECT_FLAT}, {0.9, 60, PR_SECTION_RECT}};
    int c;
    for (c = 0; c < 4; c++) {
        pr_sim *s = te_make(32, cs[c].Lb, cs[c].phi, cs[c].section, PR_BC_CLAMPED_CLAMPED);
        pr_stability st, all;
        pr_stability_opts none;
        int round = cs[c].section == PR_SECTION_CIRCLE;
        if (!s) return;
        none.exclude = PR_EXCLUDE_NONE; none.multipliers = PR_MULTIPLIERS_STATIC;
        CHECK(pr_stability_analysis(s, 0, &st, 0) == PR_OK);
        CHECK(pr_stability_analysis(s, &none, &all, 0) == PR_OK);
        printf("  Lb %.2f phi %3.0f %s: lowest %.6f, %d unstable (null mode %s, its Rayleigh quotient %.1e); with it kept: %.2e\n",
               cs[c].Lb, cs[c].phi, round ? "circle" : cs[c].section == TE_RECT_FLAT ? "rect 22 wide x 15 thick" : "rect 15 wide x 22 thick",
               (double)st.sigma, st.unstable_modes, st.excluded ? "excluded" : "none", (double)st.excluded_sigma, (double)all.sigma);
        if (cs[c].section == PR_SECTION_RECT) { /* the finding */
            CHECK(st.sigma < -10);
            CHECK(st.unstable_modes >= 1);
            pr_sim_destroy(s);
            continue;
        }
        CHECK(st.sigma > 1);
        CHECK(st.unstable_modes == 0);
        CHECK(st.excluded == round);
        if (round) {
            CHECK_NEAR((double)st.excluded_sigma, 0, TOL(1e-8, 1e-2));
            CHECK_NEAR((double)all.sigma, 0, TOL(1e-7, 2e-2));
        } else {
            CHECK_REL(all.sigma, st.sigma, TOL(1e-9, 1e-4));
        }
        pr_sim_destroy(s);
    }
}

/* the lowest eigenvalue along a run: every `every` steps from t = 0 to t_end;
 * also with the turn about X excluded; and the midpoint's y */
typedef struct { int count; double t[2000], sig[2000], sig_noturn[2000], y[2000], zrel[2000]; int unstable[2000]; } te_series;
static void te_run_eig(pr_scene sc, double t_end, int every, te_series *out)
{
    pr_sim *s;
    pr_stability_opts turn;
    long k, steps = (long)(t_end / (double)sc.dt + 0.5);
    sc.stability = 1; /* the scene asks for the analysis' memory */
    s = tp_make(&sc, 1);
    out->count = 0;
    if (!s) return;
    turn.exclude = PR_EXCLUDE_TURN; turn.multipliers = PR_MULTIPLIERS_STATIC;
    for (k = 0; k <= steps; k++) {
        if (k % every == 0 && out->count < 2000) {
            pr_stability a, b;
            double zmax, ymax;
            int n = out->count++;
            CHECK(pr_stability_analysis(s, 0, &a, 0) == PR_OK);
            CHECK(pr_stability_analysis(s, &turn, &b, 0) == PR_OK);
            tp_planarity(s, &zmax, &ymax);
            out->t[n] = (double)pr_time(s); out->sig[n] = (double)a.sigma; out->sig_noturn[n] = (double)b.sigma;
            out->unstable[n] = a.unstable_modes; out->y[n] = (double)s->x[sc.n / 2].y; out->zrel[n] = zmax / ymax;
        }
        if (k < steps && pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
    }
    pr_sim_destroy(s);
}

/* Issue 6, seed Figs. 5B, 5D: the planar flapping (Lb 0.95, phi 0, 500 W/m^2,
 * psi1 0, psi2 90) goes negative during each snap-through while it is planar
 * (the first 2 s; in float the planarity is lost within the first second, so
 * only the planar part counts): at every crossing of the midpoint through the
 * X axis the lowest eigenvalue is negative within 20 ms, and so it is with the
 * turn about X excluded (the snap is in the plane). FINDING: it is negative
 * for much longer than the snap, from about 0.1 s before each one, with one
 * unstable mode (out of the plane) until the second (in the plane) joins near
 * the snap. */
static void test_eig_flapping_negative_at_each_snap(void)
{
    static te_series S;
    pr_scene sc = pr_scene_default();
    int k, snaps = 0, ok = 0, ok_nt = 0, neg = 0, j;
    double smin = 1e9;
    sc.Lb = PHOTOROD_R(0.95); sc.phi = 0; sc.intensity = 500; sc.psi1 = 0; sc.psi2 = PHOTOROD_PI / 2;
    te_run_eig(sc, 2.0, 5, &S);
    for (k = 1; k < S.count; k++) {
        if (S.zrel[k] > 0.01) break; /* planar only */
        if (S.sig[k] < 0) neg++;
        if (S.sig[k] < smin) smin = S.sig[k];
        if ((S.y[k] > 0) != (S.y[k - 1] > 0)) {
            int found = 0, found_nt = 0;
            snaps++;
            for (j = 0; j < S.count; j++)
                if (fabs(S.t[j] - 0.5 * (S.t[k] + S.t[k - 1])) <= 0.02) {
                    if (S.sig[j] < 0) found = 1;
                    if (S.sig_noturn[j] < 0) found_nt = 1;
                }
            ok += found; ok_nt += found_nt;
        }
    }
    printf("  Fig. 5B: %d snaps while planar (to t = %.2f s), negative at %d (turn excluded: %d); negative at %d of %d "
           "samples, min %.3f\n", snaps, S.t[k - 1], ok, ok_nt, neg, k, smin);
    CHECK(snaps >= TOL(7, 2));
    CHECK(ok == snaps);
    CHECK(ok_nt == snaps);
    CHECK(smin < -10);
}

/* Issue 6, seed Figs. 5C, 5E and Fig. 2: whirling. FINDING (README): the
 * seed's "positive all along" holds only with the turn about X excluded
 * (PR_EXCLUDE_TURN): then the lowest eigenvalue stays positive after the
 * transient (1 s). The full constrained Hessian goes NEGATIVE during part of
 * every turn, down to about -3 (against -27 in a snap), with one unstable
 * mode, the turn itself: a whirling fiber is driven along the turn (it is no
 * equilibrium) and its geodesic Hessian is negative along it, while the
 * energy along the turn stays convex. The test asserts both. */
static void test_eig_whirling_positive_without_the_turn(void)
{
    static te_series S;
    int scene, k;
    for (scene = 0; scene < 2; scene++) {
        pr_scene sc = pr_scene_default();
        double mn = 1e9, mn_nt = 1e9;
        int maxu = 0;
        if (scene == 0) { sc.Lb = PHOTOROD_R(0.95); sc.phi = 0; sc.intensity = 500; sc.psi1 = PHOTOROD_R(15) * PHOTOROD__DEG; sc.psi2 = PHOTOROD_PI / 2; }
        te_run_eig(sc, 3.0, 10, &S);
        for (k = 0; k < S.count; k++) {
            if (S.t[k] < 1.0) continue;
            if (S.sig[k] < mn) mn = S.sig[k];
            if (S.sig_noturn[k] < mn_nt) mn_nt = S.sig_noturn[k];
            if (S.unstable[k] > maxu) maxu = S.unstable[k];
        }
        printf("  %s: after 1 s, lowest eigenvalue min %.3f (unstable modes at most %d); turn excluded: min %.3f\n",
               scene == 0 ? "Fig. 5C" : "Fig. 2 ", mn, maxu, mn_nt);
        CHECK(mn_nt > 1);
        CHECK(mn < 0 && mn > -6);
        CHECK(maxu == 1);
    }
}

/* pr_stability_analysis leaves the simulation as it was: a run with an
 * analysis every 3 steps retraces one without, bit for bit; errors. */
static void test_eig_leaves_state_and_errors(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *a, *b, *f;
    pr_stability st;
    pr_stability_opts bad;
    int k, count;
    pr_real sigma;
    sc.n = 16; sc.stability = 1;
    a = tp_make(&sc, 1); b = tp_make(&sc, 1);
    if (!a || !b) return;
    for (k = 0; k < 60; k++) {
        if (k % 3 == 0) CHECK(pr_stability_analysis(b, 0, &st, 0) == PR_OK);
        CHECK(pr_step(a, sc.dt) == PR_OK);
        CHECK(pr_step(b, sc.dt) == PR_OK);
    }
    CHECK(memcmp(a->state, b->state, a->state_bytes) == 0);
    CHECK(pr_lowest_eigenvalue(b, &sigma, 0, &k) == PR_OK);
    CHECK(sigma == st.sigma || k > 0);
    CHECK(pr_stability_analysis(0, 0, &st, 0) == PR_ERR_ARG);
    bad.exclude = 3; bad.multipliers = 0;
    CHECK(pr_stability_analysis(b, &bad, &st, 0) == PR_ERR_ARG);
    CHECK(pr_eigenvalues_below(b, 0, 0, 0) == PR_ERR_ARG);
    CHECK(pr_eigenvalues_below(b, 0, (pr_real)(1.0 / 0.0 * 0.0), &count) == PR_ERR_ARG);
    sc.bc = PR_BC_FREE_FREE; sc.light_model = PR_LIGHT_OFF;
    f = pr_sim_create(&sc, &k);
    CHECK(f != 0);
    if (f) CHECK(pr_stability_analysis(f, 0, &st, 0) == PR_ERR_BC);
    CHECK(strcmp(pr_error_string(PR_ERR_EIGEN), pr_error_string(PR_ERR_NEWTON)) != 0);
    pr_sim_destroy(f); pr_sim_destroy(a); pr_sim_destroy(b);
}


/* The Hessian is the second derivative along geodesics: for the returned
 * mode v (at a generic state, the current multipliers), v^T H v = d^2/dt^2
 * W(x + t dx, q exp(t dtheta)) with W = U + sum lambda_i . g_i, by central
 * differences of the energy (double only: 1e-5). And the static multipliers
 * of an equilibrium are its internal forces. */
static void test_eig_hessian_is_geodesic_second_derivative(void)
{
    pr_sim *s = te_make(12, 0.9, 60, PR_SECTION_CIRCLE, PR_BC_CLAMPED_CLAMPED);
    pr_stability_opts cur;
    pr_stability st;
    pr_real *mode;
    pr_quat *q0;
    double W[3], tt = 1e-4, d2, want, worst = 0;
    int i, k, nx;
    if (!s) return;
    /* static multipliers at the equilibrium = its internal forces */
    {
        pr__eig eg;
        pr__eig_begin(s, 0, &eg);
        pr__trial_from_state(s);
        pr__eig_static_force(s, &eg.cx);
        for (i = 0; i < s->n; i++) {
            double e = (double)pr_v3_norm(pr_v3_sub(s->lt[i], s->lam[i])) / (double)pr_v3_norm(s->lam[i]);
            if (e > worst) worst = e;
        }
    }
    te_scramble(s, 77);
    cur.exclude = PR_EXCLUDE_NULL; cur.multipliers = PR_MULTIPLIERS_CURRENT;
    mode = (pr_real *)malloc(sizeof(pr_real) * (size_t)PHOTOROD_MODE_SIZE(12));
    q0 = (pr_quat *)malloc(sizeof(pr_quat) * 12);
    CHECK(pr_stability_analysis(s, &cur, &st, mode) == PR_OK);
    memcpy(q0, s->q, sizeof(pr_quat) * 12);
    nx = 3 * (s->n + 1);
    for (k = -1; k <= 1; k++) {
        pr_real U;
        double c = 0;
        for (i = 0; i < s->n; i++) {
            pr_vec3 th = pr_v3(mode[nx + 3 * i], mode[nx + 3 * i + 1], mode[nx + 3 * i + 2]);
            pr_vec3 d3;
            s->q[i] = pr_q_mul(q0[i], pr_q_exp(pr_v3_scale(th, (pr_real)(0.5 * k * tt))));
            d3 = pr_q_rotate(s->q[i], pr_v3(0, 0, 1));
            c -= (double)s->h * (double)pr_v3_dot(s->lam[i], d3); /* the positions enter linearly */
        }
        pr_energies(s, &U, 0, 0);
        W[k + 1] = (double)U + c;
    }
    memcpy(s->q, q0, sizeof(pr_quat) * 12);
    d2 = (W[2] - 2 * W[1] + W[0]) / (tt * tt);
    want = (double)st.sigma * (double)s->B[0] / (double)s->sc.L; /* (B/L) v^T Hs v, m(v)/L = 1 */
    printf("  static multipliers at an equilibrium vs its internal forces: %.1e; geodesic d2W/dt2 %.10g, "
           "(B/L) sigma %.10g (rel %.1e)\n", worst, d2, want, fabs(d2 - want) / fabs(want));
    CHECK_NEAR(worst, 0, TOL(1e-8, 1e-4));
    if (!TU_IS_FLOAT) CHECK_NEAR(fabs(d2 - want) / fabs(want), 0, 1e-5);
    free(mode); free(q0);
    pr_sim_destroy(s);
}

/* ---- stability at the extremes and bad input (issue 8) --------------------- */

/* every value of the state finite, constraints held to a precision-scaled
 * bound relative to h */
static int tx_state_ok(const pr_sim *s, double ctol)
{
    int i;
    if (!pr__state_finite(s)) return 0;
    for (i = 0; i < s->n; i++) {
        pr_vec3 g = pr_v3_sub(pr_v3_sub(s->x[i + 1], s->x[i]), pr_v3_scale(pr_q_rotate(s->q[i], pr_v3(0, 0, 1)), s->h));
        if (!((double)pr_v3_norm(g) <= ctol * (double)s->h)) return 0;
    }
    return 1;
}

/* One extreme scene: create, pre-stress (when clamped-clamped), take `steps`
 * steps of dt. Every call either succeeds with a finite state whose
 * constraints hold, or fails with a documented code and the state exactly
 * as before the call. Returns the number of calls that failed cleanly. */
static int tx_extreme(const char *what, pr_scene sc, int steps, pr_real dt)
{
    pr_sim *s;
    int err = 0, k, rc, clean_fail = 0;
    unsigned char *copy;
    double ctol = TOL(1e-8, 1e-3);
    s = pr_sim_create(&sc, &err);
    if (!s) {
        printf("  extreme %-28s create: %s\n", what, pr_error_string(err));
        CHECK(err == PR_ERR_SCENE || err == PR_ERR_MEMORY);
        return 1;
    }
    copy = (unsigned char *)malloc(s->state_bytes);
    if (sc.bc == PR_BC_CLAMPED_CLAMPED) {
        rc = pr_prestress(s);
        if (rc != PR_OK) {
            /* documented: PR_ERR_NEWTON / PR_ERR_SINGULAR / PR_ERR_NONFINITE, sim left straight */
            CHECK(rc == PR_ERR_NEWTON || rc == PR_ERR_SINGULAR || rc == PR_ERR_NONFINITE);
            clean_fail++;
        }
        CHECK(tx_state_ok(s, ctol));
    }
    for (k = 0; k < steps; k++) {
        memcpy(copy, s->state, s->state_bytes);
        rc = pr_step(s, dt);
        if (rc != PR_OK) {
            CHECK(rc == PR_ERR_NEWTON || rc == PR_ERR_SINGULAR || rc == PR_ERR_NONFINITE);
            CHECK(memcmp(copy, s->state, s->state_bytes) == 0);
            clean_fail++;
            break;
        }
        if (!tx_state_ok(s, ctol)) { CHECK(tx_state_ok(s, ctol)); break; }
    }
    printf("  extreme %-28s %s (t = %.3g s)\n", what, clean_fail ? "failed cleanly with an error code" : "ran", (double)pr_time(s));
    free(copy);
    pr_sim_destroy(s);
    return clean_fail;
}

/* The ranges of the issue, one at a time from the Fig. 2 scene: dt 1e-6 s to
 * tau; n 2 to 2000; intensity 0 to 1e5 W/m^2; mu 0 to 10 Pa s; Lb 0.5 to
 * 0.9999; phi 0 to 1440 deg; E 1e5 to 1e11 Pa; D/L 1e-4 to 0.1. */
static void test_extremes_finite_or_clean_error(void)
{
    pr_scene base = pr_scene_default(), sc;
    int fails = 0;
    sc = base; fails += tx_extreme("dt = 1e-6 s", sc, 20, PHOTOROD_R(1e-6));
    sc = base; fails += tx_extreme("dt = tau", sc, 10, sc.tau);
    sc = base; sc.n = 2; fails += tx_extreme("n = 2", sc, 20, sc.dt);
    sc = base; sc.n = 2000; fails += tx_extreme("n = 2000", sc, 2, sc.dt);
    sc = base; sc.intensity = 0; fails += tx_extreme("intensity 0", sc, 20, sc.dt);
    sc = base; sc.intensity = PHOTOROD_R(1e5); fails += tx_extreme("intensity 1e5", sc, 50, sc.dt);
    sc = base; sc.mu = 0; fails += tx_extreme("mu 0 (vacuum)", sc, 50, sc.dt);
    sc = base; sc.mu = 10; fails += tx_extreme("mu 10 Pa s", sc, 50, sc.dt);
    sc = base; sc.Lb = PHOTOROD_R(0.5); fails += tx_extreme("Lb 0.5", sc, 20, sc.dt);
    sc = base; sc.Lb = PHOTOROD_R(0.9999); fails += tx_extreme("Lb 0.9999", sc, 20, sc.dt);
    sc = base; sc.phi = 0; fails += tx_extreme("phi 0", sc, 20, sc.dt);
    sc = base; sc.phi = PHOTOROD_R(1440) * PHOTOROD__DEG; fails += tx_extreme("phi 1440 deg", sc, 20, sc.dt);
    sc = base; sc.E = PHOTOROD_R(1e5); fails += tx_extreme("E 1e5 Pa", sc, 20, sc.dt);
    sc = base; sc.E = PHOTOROD_R(1e11); fails += tx_extreme("E 1e11 Pa", sc, 20, sc.dt);
    sc = base; sc.D = sc.L * PHOTOROD_R(1e-4); fails += tx_extreme("D/L 1e-4", sc, 20, sc.dt);
    sc = base; sc.D = sc.L * PHOTOROD_R(0.1); fails += tx_extreme("D/L 0.1", sc, 20, sc.dt);
    sc = base; sc.bc = PR_BC_FREE_FREE; sc.mu = 0; sc.inertia = PR_INERTIA_NONE;
    fails += tx_extreme("free-free, no drag, no inertia", sc, 5, sc.dt);
    printf("  %d of 17 extreme runs ended in a clean error\n", fails);
}

/* A fuzz-style test: random keys and values into pr_scene_set, random dt
 * into pr_step. Nothing may crash (the sanitizer build watches), every call
 * returns a code, and a failed call changes nothing. */
static void test_extremes_fuzz_scene_and_dt(void)
{
    static const char *vals[] = {"", "-", "1e", "nan", "inf", "-inf", "0", "-1", "1e-300", "1e300", "2", "0.5", "180",
                                 "1e5", "abc", "12abc", " 3 ", "+4", "0x10", "1.5e-3", "clamped-clamped", "square", "full",
                                 "9999999999", "-0", "1e-7", "0.9999", "32", "1440"};
    const char *const *keys = pr_scene_keys();
    unsigned long long seed = 12345;
    int nk = 0, k, bad = 0;
    pr_scene sc = pr_scene_default();
    while (keys[nk]) nk++;
    for (k = 0; k < 4000; k++) {
        pr_scene before = sc;
        int rc;
        const char *key, *val;
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        key = (seed >> 33) % 10 == 0 ? "bogus_key" : keys[(seed >> 20) % (unsigned)nk];
        val = vals[(seed >> 40) % (sizeof vals / sizeof vals[0])];
        rc = pr_scene_set(&sc, key, val);
        CHECK(rc == PR_OK || rc == PR_ERR_KEY || rc == PR_ERR_VALUE);
        if (rc != PR_OK) { CHECK(memcmp(&before, &sc, sizeof sc) == 0); bad++; }
        CHECK(pr_scene_check(&sc, 0) == PR_OK || pr_scene_check(&sc, 0) == PR_ERR_SCENE);
    }
    printf("  fuzz: 4000 pr_scene_set calls, %d refused\n", bad);
    {   /* random dt into a small sim */
        pr_scene s2 = pr_scene_default();
        pr_sim *s;
        int err;
        unsigned char *copy;
        s2.n = 8;
        s = pr_sim_create(&s2, &err);
        if (!s) { CHECK(0); return; }
        CHECK(pr_prestress(s) == PR_OK);
        copy = (unsigned char *)malloc(s->state_bytes);
        for (k = 0; k < 60; k++) {
            double e;
            pr_real dt;
            int rc;
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            e = -9 + 10 * (double)(seed >> 11) / 9007199254740992.0; /* 1e-9 .. 10 s */
            dt = (pr_real)pow(10.0, e);
            if (k % 7 == 3) dt = -dt;
            if (k % 11 == 5) dt = (pr_real)(0.0 * (1.0 / 0.0)); /* NaN */
            memcpy(copy, s->state, s->state_bytes);
            rc = pr_step(s, dt);
            CHECK(rc == PR_OK || rc == PR_ERR_DT || rc == PR_ERR_NEWTON || rc == PR_ERR_SINGULAR || rc == PR_ERR_NONFINITE);
            if (rc != PR_OK) CHECK(memcmp(copy, s->state, s->state_bytes) == 0);
            else CHECK(pr__state_finite(s));
        }
        free(copy);
        pr_sim_destroy(s);
    }
}

/* Bad values set directly in the struct (not through text): each named by
 * pr_scene_check, refused by pr_sim_size / pr_sim_init / pr_sim_create. */
static void test_extremes_bad_struct_fields(void)
{
    struct { const char *field; int which; } cases[] = {{"L", 0}, {"D", 1}, {"Lb", 2}, {"Lb", 3}, {"n", 4}, {"E", 5},
                                                        {"tau", 6}, {"dt", 7}, {"mu", 8}, {"phi", 9}};
    int k;
    for (k = 0; k < (int)(sizeof cases / sizeof cases[0]); k++) {
        pr_scene sc = pr_scene_default();
        const char *field = 0;
        int err = 0;
        pr_real nan_ = (pr_real)(0.0 * (1.0 / 0.0));
        switch (cases[k].which) {
        case 0: sc.L = -1; break;
        case 1: sc.D = 0; break;
        case 2: sc.Lb = PHOTOROD_R(1.5); break;
        case 3: sc.Lb = nan_; break;
        case 4: sc.n = 1; break;
        case 5: sc.E = (pr_real)(1.0 / 0.0); break;
        case 6: sc.tau = 0; break;
        case 7: sc.dt = -1; break;
        case 8: sc.mu = -1; break;
        case 9: sc.phi = nan_; break;
        }
        CHECK(pr_scene_check(&sc, &field) == PR_ERR_SCENE);
        CHECK(field && strcmp(field, cases[k].field) == 0);
        CHECK(pr_sim_size(&sc) == 0);
        CHECK(pr_sim_create(&sc, &err) == 0 && err == PR_ERR_SCENE);
    }
}

/* The other switches in their regime: drag off is the limit mu -> 0 (a
 * cantilever ringing in vacuum against one in a fluid 1e-9 as viscous as
 * water: the same frequency), and light off is intensity 0 (the same state,
 * bit for bit). */
static void test_model_drag_off_and_light_off_in_their_regime(void)
{
    pr_scene a = pr_scene_default(), b;
    pr_sim *s1, *s2;
    double f0, f1;
    int k;
    f0 = tr_cantilever_frequency(1, 0.01, 16, PR_STEPPER_BDF2);
    {   /* the same with a whisper of drag: tr_cantilever_frequency uses mu = 0, so do it by hand */
        pr_scene sc = pr_scene_default();
        pr_sim *s;
        double EI, rA, L, fm, dt, prev, tc[16];
        int nc = 0;
        sc.n = 16; sc.bc = PR_BC_CLAMPED_FREE; sc.mu = PHOTOROD_R(1e-12);
        s = tr_make(&sc);
        if (!s) return;
        EI = (double)s->B[0]; rA = (double)sc.rho * (double)s->area; L = (double)sc.L;
        fm = 1.87510407 * 1.87510407 * sqrt(EI / (rA * L * L * L * L)) / (2 * M_PI);
        dt = 0.01 / fm;
        tr_set_mode_shape(s, 1, 1e-3);
        prev = (double)s->x[sc.n].y;
        for (k = 0; k < 2000 && nc < 12; k++) {
            double t0 = (double)pr_time(s), y;
            if (pr_step(s, (pr_real)dt) != PR_OK) break;
            y = (double)s->x[sc.n].y;
            if ((prev > 0) != (y > 0)) tc[nc++] = t0 + dt * prev / (prev - y);
            prev = y;
        }
        pr_sim_destroy(s);
        CHECK(nc >= 6);
        f1 = nc >= 6 ? (nc - 1) / (2 * (tc[nc - 1] - tc[0])) / fm : 0;
    }
    printf("  cantilever f/f1: vacuum %.8f, mu = 1e-12 Pa s %.8f\n", f0, f1);
    CHECK_REL(f1, f0, TOL(1e-6, 1e-4));
    /* light off against intensity 0 */
    a.n = 16;
    b = a;
    a.light_model = PR_LIGHT_OFF;
    b.intensity = 0;
    s1 = tp_make(&a, 1); s2 = tp_make(&b, 1);
    if (!s1 || !s2) return;
    for (k = 0; k < 50; k++) { CHECK(pr_step(s1, a.dt) == PR_OK); CHECK(pr_step(s2, b.dt) == PR_OK); }
    CHECK(memcmp(s1->x, s2->x, sizeof(pr_vec3) * (size_t)(a.n + 1)) == 0);
    pr_sim_destroy(s1); pr_sim_destroy(s2);
}

/* Model only what the scene requires: in water the Fig. 2 fiber is
 * overdamped (drag relaxes the first mode in ~17 ms, inertia in ~0.1 ms; the
 * whirl period is 0.57 s), so leaving out rotational inertia, or all inertia,
 * must not change the whirl (the costs are in bench/RESULTS.md). */
static void test_model_switches_agree_in_their_regime(void)
{
    pr_scene sc = pr_scene_default();
    pr_motion_result full, trans, none;
    sc.t_end = 6;
    full = tp_run(sc, 2.0);
    sc.inertia = PR_INERTIA_TRANSLATIONAL;
    trans = tp_run(sc, 2.0);
    sc.inertia = PR_INERTIA_NONE;
    none = tp_run(sc, 2.0);
    printf("  Fig. 2 whirl: f = %.6f Hz (full inertia), %.6f (no rotational inertia), %.6f (overdamped)\n",
           (double)full.frequency, (double)trans.frequency, (double)none.frequency);
    CHECK(full.motion == PR_MOTION_WHIRLING && trans.motion == PR_MOTION_WHIRLING && none.motion == PR_MOTION_WHIRLING);
    CHECK_REL(trans.frequency, full.frequency, 1e-4);
    CHECK_REL(none.frequency, full.frequency, 1e-3);
}

typedef struct { const char *name; void (*fn)(void); } tu_test;
#define T(f) {#f, f}
/* Issue 13, item 7: the motion class needs data and a threshold that cannot
 * degenerate. With a cis lifetime of 1e-30 s the rest threshold was
 * 1e-3 L / tau = 1.5e25 m/s and a fiber moving at 0.02 m/s was
 * "photo-stationary"; the mechanics' own time (bending in vacuum with
 * inertia, drag in water) now bounds it. One sample after the transient is
 * "unknown", not a class. */
static void test_motion_needs_data_and_a_sane_threshold(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_motion m;
    pr_motion_result res;
    int err, k;
    CHECK(pr_scene_set(&sc, "tau", "1e-30") == PR_OK);
    sc.n = 16;
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(s != 0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    CHECK(pr_motion_init(&m, s, -1, PHOTOROD_R(0.05)) == PR_OK);
    /* the first mode's drag rate (4.73^4 E I / (C_n L^4) = 61 1/s, PHYSICS.md
     * section 8: 17 ms) sets the scale now: 1e-3 L x 61 1/s */
    CHECK(m.speed_tol < PHOTOROD_R(0.1) * sc.L && m.speed_tol > PHOTOROD_R(0.01) * sc.L);
    for (k = 0; k < 100; k++) {
        if (pr_step(s, sc.dt) != PR_OK) break;
        pr_motion_update(&m, s, 0);
    }
    pr_motion_get(&m, &res);
    printf("  tau 1e-30: largest speed %.3g m/s, rest below %.3g m/s: %s\n", (double)res.speed_end, (double)m.speed_tol,
           pr_motion_name(res.motion));
    if (res.speed_end > m.speed_tol) CHECK(res.motion != PR_MOTION_STATIONARY);
    /* one sample past the transient: too little to tell */
    CHECK(pr_motion_init(&m, s, -1, pr_time(s)) == PR_OK);
    pr_motion_update(&m, s, 0);
    CHECK(pr_step(s, sc.dt) == PR_OK);
    pr_motion_update(&m, s, 0);
    pr_motion_get(&m, &res);
    CHECK(res.motion == PR_MOTION_UNKNOWN);
    pr_sim_destroy(s);
}

/* A fiber that turns through slow spots is turning, not at rest, even when
 * the run ends in one (the e = 0.01 rectangle just above its fold, issue 14).
 * Synthetic: the pre-stressed shape turned rigidly about X by
 * b(t) = w0 t + (a / 2) sin(2 w0 t), so b' = w0 (1 + a cos(2 w0 t)): twice a
 * turn the speed dips to (1 - a) of its mean. w0 puts the fastest node at 10x
 * speed_tol on average, a = 0.98 its slow spots at 0.2 speed_tol; the feed
 * ends in a slow spot. Expected: whirling at w0 / 2 pi (a rigid turn keeps the
 * bulge radius); the same shape held still: photo-stationary. */
static void test_motion_turning_through_slow_spots_is_not_rest(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_motion m;
    pr_motion_result res;
    pr_real x0[27], x[27], v[27];
    pr_quat q0[8], q[8];
    double rmax = 0, w0, a = 0.98, T, t, dt;
    int err, i, k, steps;
    sc.n = 8;
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(s != 0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    pr_nodes(s, x0); pr_frames(s, q0);
    for (i = 0; i <= 8; i++) {
        double r = sqrt((double)x0[3 * i + 1] * (double)x0[3 * i + 1] + (double)x0[3 * i + 2] * (double)x0[3 * i + 2]);
        if (r > rmax) rmax = r;
    }
    CHECK(pr_motion_init(&m, s, -1, PHOTOROD_R(0.5)) == PR_OK);
    w0 = 10 * (double)m.speed_tol / rmax;
    T = 2 * M_PI / w0;
    steps = 400 * 6; dt = 6 * T / steps; /* six turns; the last sample at b' = w0 (1 - a) */
    for (k = 0; k <= steps + steps / 24; k++) {
        double b, bd, c, sn;
        t = k * dt;
        b = w0 * t + 0.5 * a * sin(2 * w0 * t);
        bd = w0 * (1 + a * cos(2 * w0 * t));
        c = cos(b); sn = sin(b);
        for (i = 0; i <= 8; i++) {
            double y = (double)x0[3 * i + 1], z = (double)x0[3 * i + 2];
            x[3 * i] = x0[3 * i];
            x[3 * i + 1] = (pr_real)(c * y - sn * z);
            x[3 * i + 2] = (pr_real)(sn * y + c * z);
            v[3 * i] = 0;
            v[3 * i + 1] = (pr_real)(-bd * (double)x[3 * i + 2]);
            v[3 * i + 2] = (pr_real)(bd * (double)x[3 * i + 1]);
        }
        for (i = 0; i < 8; i++) q[i] = pr_q_mul(pr_q_axis_angle(pr_v3(1, 0, 0), (pr_real)b), q0[i]);
        CHECK(pr_set_state(s, x, q, v, 0) == PR_OK);
        s->hd->t = (pr_real)t;
        pr_motion_update(&m, s, 0);
    }
    pr_motion_get(&m, &res);
    printf("  rigid turn with slow spots: ends at %.3g of speed_tol, %.2f turns: %s, f %.6g Hz (w0 / 2 pi %.6g)\n",
           (double)res.speed_end / (double)m.speed_tol, (double)res.whirl_turns, pr_motion_name(res.motion),
           (double)res.frequency, w0 / (2 * M_PI));
    CHECK(res.speed_end < m.speed_tol);
    CHECK(res.motion == PR_MOTION_WHIRLING);
    CHECK_NEAR((double)res.frequency, w0 / (2 * M_PI), TOL(1e-3, 1e-3) * w0 / (2 * M_PI));
    /* the same shape at rest: photo-stationary */
    CHECK(pr_motion_init(&m, s, -1, PHOTOROD_R(0.5)) == PR_OK);
    for (k = 0; k <= 400; k++) {
        CHECK(pr_set_state(s, x0, q0, 0, 0) == PR_OK);
        s->hd->t = (pr_real)(k * dt);
        pr_motion_update(&m, s, 0);
    }
    pr_motion_get(&m, &res);
    CHECK(res.motion == PR_MOTION_STATIONARY);
    pr_sim_destroy(s);
}

/* ==== the flow the fiber drives (PHYSICS.md section 13) ==================== */

/* the Fig. 2 fiber whirling: n 16, pre-stressed, lit for 0.4 s (the bulge turning) */
static pr_sim *tf_whirling(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    int k;
    sc.n = 16;
    s = tp_make(&sc, 1);
    for (k = 0; s && k < 400; k++) if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); break; }
    return s;
}

static pr_vec3 tf_u(const pr_sim *s, pr_vec3 x, const pr_flow_opts *o)
{
    pr_real p[3], u[3] = {0, 0, 0};
    p[0] = x.x; p[1] = x.y; p[2] = x.z;
    CHECK(pr_flow_velocity(s, p, 1, u, o) == PR_OK);
    return pr_v3(u[0], u[1], u[2]);
}

/* a reproducible point in the box [-L, 2L] x [-L, L] x [-L, L] around the fiber */
static pr_vec3 tf_point(unsigned *seed, double L)
{
    double c[3];
    int k;
    for (k = 0; k < 3; k++) { *seed = *seed * 1103515245u + 12345u; c[k] = (double)((*seed >> 8) & 0xffff) / 65535.0; }
    return pr_v3((pr_real)(L * (3 * c[0] - 1)), (pr_real)(L * (2 * c[1] - 1)), (pr_real)(L * (2 * c[2] - 1)));
}

/* the distance from x to the nearest node */
static double tf_dist(const pr_sim *s, pr_vec3 x)
{
    double best = 1e300;
    int i;
    for (i = 0; i <= s->n; i++) {
        double d = (double)pr_v3_norm(pr_v3_sub(x, s->x[i]));
        if (d < best) best = d;
    }
    return best;
}

/* central-difference divergence of the flow at x with step d */
static double tf_div(const pr_sim *s, pr_vec3 x, double d, const pr_flow_opts *o)
{
    double div = 0;
    int k;
    for (k = 0; k < 3; k++) {
        pr_vec3 e = pr_v3(PHOTOROD_R(k == 0), PHOTOROD_R(k == 1), PHOTOROD_R(k == 2)), up, um;
        up = tf_u(s, pr_v3_add(x, pr_v3_scale(e, (pr_real)d)), o);
        um = tf_u(s, pr_v3_sub(x, pr_v3_scale(e, (pr_real)d)), o);
        div += ((double)(k == 0 ? up.x - um.x : k == 1 ? up.y - um.y : up.z - um.z)) / (2 * d);
    }
    return div;
}

/* Section 13.1: every regularized Stokeslet is divergence-free, so the flow is. Central
 * differences (step 1e-6 L in double; 3e-3 L in float, where rounding limits it) at points at
 * least L/5 from every node, free space and with the wall, against |u| / L. */
static void test_flow_divergence_free(void)
{
    pr_sim *s = tf_whirling();
    double L = 15e-3, d = TOL(1e-6, 3e-3) * L, worst = 0, worst_w = 0;
    unsigned seed = 7;
    pr_flow_opts w = pr_flow_defaults();
    int k, done = 0;
    if (!s) return;
    w.wall = 1; w.wall_point = pr_v3(0, 0, (pr_real)-4e-3); w.wall_normal = pr_v3(0, 0, 1);
    for (k = 0; k < 400 && done < 12; k++) {
        pr_vec3 x = tf_point(&seed, L);
        double un, uw;
        if (tf_dist(s, x) < L / 5 || (double)x.z < -3e-3) continue;
        un = (double)pr_v3_norm(tf_u(s, x, NULL));
        uw = (double)pr_v3_norm(tf_u(s, x, &w));
        if (fabs(tf_div(s, x, d, NULL)) / (un / L) > worst) worst = fabs(tf_div(s, x, d, NULL)) / (un / L);
        if (fabs(tf_div(s, x, d, &w)) / (uw / L) > worst_w) worst_w = fabs(tf_div(s, x, d, &w)) / (uw / L);
        done++;
    }
    printf("  |div u| / (|u| / L) at %d points: %.2e free, %.2e with the wall\n", done, worst, worst_w);
    CHECK(done == 12);
    CHECK(worst < TOL(1e-8, 5e-3));
    CHECK(worst_w < TOL(1e-8, 5e-3));
    pr_sim_destroy(s);
}

/* The singular Stokeslet (g + (g . r) r / r^2) / (8 pi mu r) and the Stokes doublet of the
 * first moment D_jk = sum g_j (y - c)_k, -d/dr_k S_ij D_jk / (8 pi mu), at r = x - c. */
static void tf_multipoles(pr_vec3 r, pr_vec3 G, double D[3][3], double mu, double uS[3], double uD[3])
{
    double rv[3] = {(double)r.x, (double)r.y, (double)r.z}, g[3] = {(double)G.x, (double)G.y, (double)G.z};
    double rr = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]), rg = rv[0] * g[0] + rv[1] * g[1] + rv[2] * g[2];
    int i, j, k;
    for (i = 0; i < 3; i++) {
        uS[i] = (g[i] / rr + rg * rv[i] / (rr * rr * rr)) / (8 * M_PI * mu);
        uD[i] = 0;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                double dS = -(i == j) * rv[k] / (rr * rr * rr) + ((i == k) * rv[j] + (j == k) * rv[i]) / (rr * rr * rr)
                            - 3 * rv[i] * rv[j] * rv[k] / (rr * rr * rr * rr * rr);
                uD[i] -= dS * D[j][k] / (8 * M_PI * mu);
            }
    }
}

/* Far away the flow is the Stokeslet of the total force G (closed form), the error that of the
 * next multipole, the doublet of the forces' first moment, falling as size / r relative to the
 * Stokeslet; with the doublet added the rest falls as (size / r)^2. Along one direction at
 * r = 10, 20, 40, 80 L from the clamps' midpoint: the ratios of the errors at 2r and r. */
static void test_flow_far_field(void)
{
    pr_sim *s = tf_whirling();
    pr_vec3 y[64], g[64], G = pr_v3(0, 0, 0), c, dir = pr_v3((pr_real)(1 / sqrt(14.0)), (pr_real)(2 / sqrt(14.0)),
                                                               (pr_real)(3 / sqrt(14.0)));
    double D[3][3] = {{0}}, e0[4], e1[4], L = 15e-3, mu;
    int i, j;
    if (!s) return;
    mu = (double)s->sc.mu;
    CHECK(pr_flow_forces(s, y, g) == PR_OK);
    c = pr_v3_scale(pr_v3_add(s->x[0], s->x[s->n]), PHOTOROD_R(0.5));
    for (i = 0; i < s->n; i++) {
        double gv[3] = {(double)g[i].x, (double)g[i].y, (double)g[i].z};
        double dv[3] = {(double)(y[i].x - c.x), (double)(y[i].y - c.y), (double)(y[i].z - c.z)};
        int k;
        G = pr_v3_add(G, g[i]);
        for (j = 0; j < 3; j++) for (k = 0; k < 3; k++) D[j][k] += gv[j] * dv[k];
    }
    for (i = 0; i < 4; i++) {
        double R = L * 10 * (1 << i), uS[3], uD[3], a = 0, b = 0, n0 = 0;
        pr_vec3 r = pr_v3_scale(dir, (pr_real)R), u = tf_u(s, pr_v3_add(c, r), NULL);
        double uv[3] = {(double)u.x, (double)u.y, (double)u.z};
        tf_multipoles(r, G, D, mu, uS, uD);
        for (j = 0; j < 3; j++) {
            a += (uv[j] - uS[j]) * (uv[j] - uS[j]);
            b += (uv[j] - uS[j] - uD[j]) * (uv[j] - uS[j] - uD[j]);
            n0 += uS[j] * uS[j];
        }
        e0[i] = sqrt(a / n0); e1[i] = sqrt(b / n0);
    }
    printf("  relative error of the Stokeslet at r = 10, 20, 40, 80 L: %.2e %.2e %.2e %.2e\n", e0[0], e0[1], e0[2], e0[3]);
    printf("  with the doublet:                                   %.2e %.2e %.2e %.2e\n", e1[0], e1[1], e1[2], e1[3]);
    CHECK(e0[0] < 0.2);                      /* the Stokeslet leads */
    CHECK_REL(e0[3] / e0[2], 0.5, 0.05);     /* size / r */
    CHECK_REL(e1[3] / e1[2], 0.25, TOL(0.08, 0.3)); /* (size / r)^2 */
    CHECK(e1[3] < 0.1 * e0[3]);
    pr_sim_destroy(s);
}

/* Section 13.2: with the plane on, the image system cancels the flow on the plane exactly
 * (to rounding): a level plane 4 mm below the axis and a tilted one, u at 40 points of each
 * against the largest u at points near the fiber. A fiber node on or behind the plane is
 * refused, and points behind it are at rest. */
static void test_flow_wall_no_slip(void)
{
    pr_sim *s = tf_whirling();
    pr_flow_opts w = pr_flow_defaults();
    pr_vec3 normals[2] = {{0, 0, 1}, {(pr_real)0.3, (pr_real)-0.2, 1}};
    pr_vec3 points[2] = {{0, 0, (pr_real)-4e-3}, {0, 0, (pr_real)-6e-3}};
    double L = 15e-3;
    unsigned seed = 3;
    int p, k;
    if (!s) return;
    for (p = 0; p < 2; p++) {
        pr_vec3 n = pr_v3_scale(normals[p], PHOTOROD_R(1) / pr_v3_norm(normals[p]));
        pr_vec3 e1 = pr_v3_cross(n, pr_v3(1, 0, 0)), e2;
        double big = 0, on = 0;
        e1 = pr_v3_scale(e1, PHOTOROD_R(1) / pr_v3_norm(e1));
        e2 = pr_v3_cross(n, e1);
        w.wall = 1; w.wall_point = points[p]; w.wall_normal = normals[p];
        for (k = 0; k < 40; k++) {
            pr_vec3 x = tf_point(&seed, L), xw;
            double a = (double)pr_v3_dot(pr_v3_sub(x, points[p]), e1), b = (double)pr_v3_dot(pr_v3_sub(x, points[p]), e2);
            /* a point of the plane, and one near the fiber (a node, moved off it) */
            xw = pr_v3_add(points[p], pr_v3_add(pr_v3_scale(e1, (pr_real)a), pr_v3_scale(e2, (pr_real)b)));
            if ((double)pr_v3_norm(tf_u(s, xw, &w)) > on) on = (double)pr_v3_norm(tf_u(s, xw, &w));
            x = pr_v3_add(s->x[k % (s->n + 1)], pr_v3((pr_real)1e-4, (pr_real)1e-4, 0));
            if ((double)pr_v3_norm(tf_u(s, x, &w)) > big) big = (double)pr_v3_norm(tf_u(s, x, &w));
        }
        printf("  plane %d: largest |u| on it %.2e of the largest near the fiber (%.2e m/s)\n", p, on / big, big);
        CHECK(big > 0);
        CHECK(on <= TOL(1e-10, 1e-5) * big);
        {   /* behind the plane: at rest */
            pr_vec3 u = tf_u(s, pr_v3_sub(points[p], pr_v3_scale(n, (pr_real)1e-3)), &w);
            CHECK(u.x == 0 && u.y == 0 && u.z == 0);
        }
    }
    {   /* the clamps on the plane: refused, u untouched */
        pr_real x[3] = {0, 0, (pr_real)0.01}, u[3] = {7, 7, 7};
        w.wall_point = pr_v3(0, 0, 0); w.wall_normal = pr_v3(0, 0, 1);
        CHECK(pr_flow_velocity(s, x, 1, u, &w) == PR_ERR_VALUE);
        CHECK(u[0] == 7 && u[1] == 7 && u[2] == 7);
    }
    pr_sim_destroy(s);
}

/* Gaussian elimination with partial pivoting, in double (the reference solve of the tests) */
static int tf_solve(int n, double *A, double *b)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++) if (fabs(A[(size_t)i * n + k]) > fabs(A[(size_t)p * n + k])) p = i;
        if (A[(size_t)p * n + k] == 0) return 0;
        if (p != k) {
            double t;
            for (j = 0; j < n; j++) { t = A[(size_t)k * n + j]; A[(size_t)k * n + j] = A[(size_t)p * n + j]; A[(size_t)p * n + j] = t; }
            t = b[k]; b[k] = b[p]; b[p] = t;
        }
        for (i = k + 1; i < n; i++) {
            double f = A[(size_t)i * n + k] / A[(size_t)k * n + k];
            if (f == 0) continue;
            for (j = k; j < n; j++) A[(size_t)i * n + j] -= f * A[(size_t)k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (k = n - 1; k >= 0; k--) {
        double t = b[k];
        for (j = k + 1; j < n; j++) t -= A[(size_t)k * n + j] * b[j];
        b[k] = t / A[(size_t)k * n + k];
    }
    return 1;
}

/* The drag of a sphere of radius 1 (mu 1) translating with unit speed along dir (0 = x, 2 = z)
 * with its centre at height hc above the plane z = 0 (hc 0: no plane): N regularized
 * Stokeslets at a Fibonacci lattice on the surface, eps = 0.3 of their spacing, the forces
 * solved so that every point moves with the sphere (the resistance problem). */
static double tf_sphere_drag(int N, double hc, int dir)
{
    int n3 = 3 * N, i, k, c;
    pr_real *y = (pr_real *)calloc((size_t)n3, sizeof *y), *u = (pr_real *)calloc((size_t)n3, sizeof *u);
    double *A = (double *)calloc((size_t)n3 * (size_t)n3, sizeof *A), *b = (double *)calloc((size_t)n3, sizeof *b), F = 0;
    pr_flow_opts o = pr_flow_defaults();
    if (!y || !u || !A || !b) { CHECK(0); free(y); free(u); free(A); free(b); return 0; }
    for (i = 0; i < N; i++) {
        double z = 1 - (2 * i + 1.0) / N, r = sqrt(1 - z * z), ph = i * M_PI * (3 - sqrt(5.0));
        y[3 * i] = (pr_real)(r * cos(ph)); y[3 * i + 1] = (pr_real)(r * sin(ph)); y[3 * i + 2] = (pr_real)(z + hc);
    }
    o.eps = (pr_real)(0.3 * sqrt(4 * M_PI / N));
    if (hc > 0) { o.wall = 1; o.wall_normal = pr_v3(0, 0, 1); }
    for (k = 0; k < N; k++)
        for (c = 0; c < 3; c++) { /* column 3k + c: the velocities of a unit force c at point k */
            pr_real g[3] = {0, 0, 0};
            g[c] = 1;
            CHECK(pr_stokeslets(y + 3 * k, g, 1, 1, &o, y, N, u) == PR_OK);
            for (i = 0; i < n3; i++) A[(size_t)i * n3 + 3 * k + c] = (double)u[i];
        }
    for (i = 0; i < N; i++) b[3 * i + dir] = 1;
    CHECK(tf_solve(n3, A, b));
    for (i = 0; i < N; i++) F += b[3 * i + dir];
    free(y); free(u); free(A); free(b);
    return F / (6 * M_PI);
}

/* Brenner (1961): the drag of a sphere moving toward a plane wall over 6 pi mu a U, the centre
 * at a cosh(alpha) from the wall */
static double tf_brenner(double alpha)
{
    double sum = 0;
    int n;
    for (n = 1; n < 60; n++) {
        double k = n * (n + 1.0) / ((2 * n - 1.0) * (2 * n + 3.0));
        sum += k * ((2 * sinh((2 * n + 1) * alpha) + (2 * n + 1) * sinh(2 * alpha)) /
                    (4 * sinh((n + 0.5) * alpha) * sinh((n + 0.5) * alpha) - (2 * n + 1.0) * (2 * n + 1) * sinh(alpha) * sinh(alpha)) - 1);
    }
    return 4.0 / 3.0 * sinh(alpha) * sum;
}

/* The classic validation (Cortez, Fauci & Medovikov 2005): regularized Stokeslets on a
 * discretised sphere solving the resistance problem give 6 pi mu a within 2% (300 points).
 * And the image system's: near the plane, the drag over the free one against Brenner's exact
 * series (toward the wall, centre at 3.76 a and 10.07 a) and Faxen's series (along the wall,
 * 3.76 a), within 1.5%. */
static void test_flow_sphere_resistance(void)
{
    double free_x = tf_sphere_drag(300, 0, 0), free_z = tf_sphere_drag(300, 0, 2);
    double h2 = cosh(2.0), h3 = cosh(3.0), x = 1 / h2;
    double perp2 = tf_sphere_drag(300, h2, 2) / free_z, perp3 = tf_sphere_drag(300, h3, 2) / free_z;
    double par2 = tf_sphere_drag(300, h2, 0) / free_x;
    double faxen = 1 / (1 - 9.0 / 16 * x + x * x * x / 8 - 45.0 / 256 * x * x * x * x - x * x * x * x * x / 16);
    printf("  sphere, 300 points: drag / (6 pi mu a U) = %.4f (x), %.4f (z)\n", free_x, free_z);
    printf("  near the wall: toward it %.4f (Brenner %.4f) at h = %.2f a, %.4f (%.4f) at %.2f a; along it %.4f (Faxen %.4f)\n",
           perp2, tf_brenner(2.0), h2, perp3, tf_brenner(3.0), h3, par2, faxen);
    CHECK_REL(free_x, 1.0, 0.02);
    CHECK_REL(free_z, 1.0, 0.02);
    CHECK_REL(perp2, tf_brenner(2.0), 0.015);
    CHECK_REL(perp3, tf_brenner(3.0), 0.015);
    CHECK_REL(par2, faxen, 0.015);
}

/* The closed-form line of Stokeslets (section 13.1) is the limit of point blobs along each
 * segment: 2000 Gauss-like midpoints per segment (the reference, computed here), at points
 * near (0.2 mm, 27 blobs) and far from the fiber. */
static void test_flow_line_is_the_limit_of_points(void)
{
    pr_sim *s = tf_whirling();
    enum { M = 2000 };
    pr_real *y, *g;
    pr_vec3 yc[64], gc[64];
    pr_flow_opts o = pr_flow_defaults();
    double worst = 0;
    int i, j, k;
    if (!s) return;
    y = (pr_real *)malloc(3 * sizeof *y * M * (size_t)s->n);
    g = (pr_real *)malloc(3 * sizeof *g * M * (size_t)s->n);
    if (!y || !g) { CHECK(0); free(y); free(g); pr_sim_destroy(s); return; }
    CHECK(pr_flow_forces(s, yc, gc) == PR_OK);
    o.eps = (pr_real)sqrt((double)s->props.area / M_PI); /* the default: the radius */
    for (i = 0; i < s->n; i++)
        for (j = 0; j < M; j++) { /* the midpoint rule along the chord */
            pr_vec3 p = pr_v3_add(s->x[i], pr_v3_scale(pr_v3_sub(s->x[i + 1], s->x[i]), (pr_real)((j + 0.5) / M)));
            size_t q = 3 * ((size_t)i * M + (size_t)j);
            y[q] = p.x; y[q + 1] = p.y; y[q + 2] = p.z;
            g[q] = gc[i].x / M; g[q + 1] = gc[i].y / M; g[q + 2] = gc[i].z / M;
        }
    for (k = 0; k < 6; k++) {
        pr_vec3 x = k < 3 ? pr_v3_add(yc[5 * k + 1], pr_v3(0, (pr_real)2e-4, 0))
                          : pr_v3((pr_real)(0.01 * k), (pr_real)0.004, (pr_real)-0.003);
        pr_real xr[3] = {x.x, x.y, x.z}, ur[3];
        pr_vec3 u = tf_u(s, x, NULL);
        double e;
        CHECK(pr_stokeslets(y, g, M * s->n, s->sc.mu, &o, xr, 1, ur) == PR_OK);
        e = (double)pr_v3_norm(pr_v3_sub(u, pr_v3(ur[0], ur[1], ur[2]))) / (double)pr_v3_norm(u);
        if (e > worst) worst = e;
    }
    printf("  closed-form line against %d point blobs a segment: worst relative difference %.2e\n", M, worst);
    CHECK(worst < TOL(1e-6, 1e-4));
    free(y); free(g);
    pr_sim_destroy(s);
}

/* RFT consistency: the flow the fiber's own forces drive, evaluated on the fiber (its segment
 * centres, eps = the radius), against the fiber's velocity there. Resistive-force theory is
 * a leading-order slender-body theory with relative error O(1 / ln(L / D)) (0.14 here): the
 * ratio is measured and stated, and must be of that order (not asserted tight). */
static void test_flow_rft_consistency(void)
{
    pr_sim *s = tf_whirling();
    pr_vec3 yc[64], gc[64];
    double num = 0, den = 0, lnLD;
    int i;
    if (!s) return;
    lnLD = log(15e-3 / 15e-6);
    CHECK(pr_flow_forces(s, yc, gc) == PR_OK);
    for (i = 1; i < s->n - 1; i++) { /* the interior segments */
        pr_vec3 v = pr_v3_scale(pr_v3_add(s->v[i], s->v[i + 1]), PHOTOROD_R(0.5)), u = tf_u(s, yc[i], NULL);
        num += (double)pr_v3_dot(pr_v3_sub(u, v), pr_v3_sub(u, v));
        den += (double)pr_v3_dot(v, v);
    }
    printf("  flow on the fiber vs its velocity: rms relative difference %.3f (1 / ln(L/D) = %.3f)\n", sqrt(num / den),
           1 / lnLD);
    CHECK(sqrt(num / den) < 3 / lnLD);
    pr_sim_destroy(s);
}

/* Bad arguments are refused with nothing written; no fluid is PR_ERR_VALUE; count 0 is fine;
 * the power delivered to the fluid is positive while the fiber moves. */
static void test_flow_args(void)
{
    pr_sim *s = tf_whirling();
    pr_flow_opts o = pr_flow_defaults();
    pr_real x[3] = {0, 0, (pr_real)0.01}, u[3] = {7, 7, 7}, P = 0, bad[3];
    pr_scene vac = pr_scene_default();
    pr_sim *sv;
    if (!s) return;
    bad[0] = 0; bad[1] = (pr_real)NAN; bad[2] = 0;
    CHECK(pr_flow_velocity(NULL, x, 1, u, NULL) == PR_ERR_ARG);
    CHECK(pr_flow_velocity(s, NULL, 1, u, NULL) == PR_ERR_ARG);
    CHECK(pr_flow_velocity(s, x, 1, NULL, NULL) == PR_ERR_ARG);
    CHECK(pr_flow_velocity(s, x, -1, u, NULL) == PR_ERR_ARG);
    CHECK(pr_flow_velocity(s, bad, 1, u, NULL) == PR_ERR_ARG);
    CHECK(pr_flow_velocity(s, NULL, 0, NULL, NULL) == PR_OK);
    o.eps = -1;
    CHECK(pr_flow_velocity(s, x, 1, u, &o) == PR_ERR_ARG);
    o.eps = (pr_real)NAN;
    CHECK(pr_flow_velocity(s, x, 1, u, &o) == PR_ERR_ARG);
    o = pr_flow_defaults(); o.wall = 1; /* a zero normal */
    CHECK(pr_flow_velocity(s, x, 1, u, &o) == PR_ERR_ARG);
    o.wall_normal = pr_v3(0, 0, 1); o.wall_point = pr_v3(0, 0, -1); o.wall_points = 65;
    CHECK(pr_flow_velocity(s, x, 1, u, &o) == PR_ERR_ARG);
    o.wall = 2; o.wall_points = 0;
    CHECK(pr_flow_velocity(s, x, 1, u, &o) == PR_ERR_ARG);
    CHECK(u[0] == 7 && u[1] == 7 && u[2] == 7);
    CHECK(pr_stokeslets(x, x, 1, 1, NULL, x, 1, u) == PR_ERR_ARG);         /* no eps */
    {   /* the review's findings: a blob whose eps^2 or eps^3 leaves the precision is refused with
         * or without the plane; a count whose 3 count overflows an int is refused */
        pr_flow_opts e = pr_flow_defaults();
        pr_real ys[3] = {0, 0, 1}, tiny = (pr_real)(TU_IS_FLOAT ? 1e-30 : 1e-200), huge = (pr_real)(TU_IS_FLOAT ? 1e30 : 1e200);
        int w;
        for (w = 0; w < 2; w++) {
            e.wall = w; e.wall_normal = pr_v3(0, 0, 1); e.wall_point = pr_v3(0, 0, 0);
            e.eps = tiny;
            CHECK(pr_stokeslets(ys, ys, 1, 1, &e, ys, 1, u) == PR_ERR_ARG);
            e.eps = huge;
            CHECK(pr_stokeslets(ys, ys, 1, 1, &e, ys, 1, u) == PR_ERR_ARG);
        }
        CHECK(u[0] == 7 && u[1] == 7 && u[2] == 7);
        e.eps = 1; e.wall = 0;
        CHECK(pr_stokeslets(ys, ys, 1, 1, &e, ys, INT_MAX / 3 + 1, u) == PR_ERR_ARG);
        CHECK(pr_stokeslets(ys, ys, INT_MAX / 3 + 1, 1, &e, ys, 1, u) == PR_ERR_ARG);
        CHECK(pr_flow_velocity(s, x, INT_MAX / 3 + 1, u, NULL) == PR_ERR_ARG);
    }
    o = pr_flow_defaults(); o.eps = 1;
    CHECK(pr_stokeslets(x, x, 1, 0, &o, x, 1, u) == PR_ERR_VALUE);         /* mu 0 */
    CHECK(pr_flow_power(s, &P) == PR_OK);
    CHECK(P > 0);
    CHECK(pr_flow_power(s, NULL) == PR_ERR_ARG);
    CHECK(pr_flow_forces(NULL, NULL, NULL) == PR_ERR_ARG);
    vac.mu = 0; vac.n = 8;
    sv = tp_make(&vac, 0);
    if (sv) { CHECK(pr_flow_velocity(sv, x, 1, u, NULL) == PR_ERR_VALUE); pr_sim_destroy(sv); }
    pr_sim_destroy(s);
}

/* ======================================================================== */
#include <complex.h>
#undef I /* the header's and the tests' variables named I */
/* ---- steady states and their linear stability (issue 14, PHYSICS.md 16) -- */

/* the seed's Fig. 3B scene at psi1 = 90: Lb 0.95, phi 120, 200 W/m^2, light along +Y */
static pr_sim *td_fig3b(int n, int steady)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    sc.n = n; sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.intensity = 200;
    sc.psi1 = PHOTOROD_PI / 2; sc.psi2 = 0;
    s = tp_make(&sc, 1);
    if (s && steady) CHECK(pr_photostationary(s, 0, 0) == PR_OK);
    return s;
}

/* The coupled Newton matrix (the step's static matrix plus d torque / d kappa0
 * d kappa0* / d theta, PHYSICS.md 16.1) is the derivative of the steady
 * residual R(z) = r(z; kappa0*(q(z))): every column against central
 * differences, at a lit, perturbed, off-equilibrium state. */
static void test_dyn_coupled_jacobian_matches_finite_differences(void)
{
    pr_sim *s = td_fig3b(6, 0);
    pr__ctx cx;
    int i, k, N;
    double worst = 0, big = 0, coupling = 0, eps = 1e-6;
    pr_real *rp, *rm, *J;
    pr_vec3 *xs, *ls;
    pr_quat *qs;
    unsigned long long seed = 11;
    if (!s) return;
    N = s->N;
    for (i = 0; i < s->n; i++)
        s->q[i] = pr_q_update(s->q[i], pr_v3((pr_real)(0.1 * tr_rnd(&seed)), (pr_real)(0.1 * tr_rnd(&seed)), (pr_real)(0.1 * tr_rnd(&seed))));
    for (i = 0; i < s->n; i++) s->lam[i] = pr_v3((pr_real)(1e-6 * tr_rnd(&seed)), (pr_real)(1e-6 * tr_rnd(&seed)), (pr_real)(2e-6 * tr_rnd(&seed)));
    cx = pr__ctx_static(s, s->hd->xc, s->hd->qc);
    cx.regularise = 0;
    cx.k0 = s->kt;
    pr__trial_from_state(s);
    rp = (pr_real *)malloc(sizeof(pr_real) * (size_t)N);
    rm = (pr_real *)malloc(sizeof(pr_real) * (size_t)N);
    J = (pr_real *)malloc(sizeof(pr_real) * (size_t)N * (size_t)N);
    xs = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)(s->n + 1));
    ls = (pr_vec3 *)malloc(sizeof(pr_vec3) * (size_t)s->n);
    qs = (pr_quat *)malloc(sizeof(pr_quat) * (size_t)s->n);
    memcpy(xs, s->xt, sizeof(pr_vec3) * (size_t)(s->n + 1));
    memcpy(ls, s->lt, sizeof(pr_vec3) * (size_t)s->n);
    memcpy(qs, s->qt, sizeof(pr_quat) * (size_t)s->n);
    pr__steady_kappa0(s, s->qt, cx.qc, s->kt);
    pr__assemble(s, &cx, 1);
    for (i = 0; i < N; i++)
        for (k = 0; k < N; k++) J[i * N + k] = abs(i - k) <= PR_BAND_WIDTH ? pr__jac_get(s, i, k) : 0;
    pr__steady_coupling(s, &cx, PHOTOROD_R(1));
    for (i = 0; i < N; i++) /* the coupling's own size: it must matter for the check to mean anything */
        for (k = 0; k < N; k++)
            if (abs(i - k) <= PR_BAND_WIDTH && fabs((double)pr__jac_get(s, i, k) - (double)J[i * N + k]) > coupling)
                coupling = fabs((double)pr__jac_get(s, i, k) - (double)J[i * N + k]);
    for (i = 0; i < N; i++)
        for (k = 0; k < N; k++) J[i * N + k] = abs(i - k) <= PR_BAND_WIDTH ? pr__jac_get(s, i, k) : 0;
    for (k = 0; k < N; k++) {
        int sgn;
        for (sgn = 0; sgn < 2; sgn++) {
            memcpy(s->xt, xs, sizeof(pr_vec3) * (size_t)(s->n + 1)); memcpy(s->lt, ls, sizeof(pr_vec3) * (size_t)s->n);
            memcpy(s->qt, qs, sizeof(pr_quat) * (size_t)s->n);
            tr_perturb(s, k, sgn ? -eps : eps);
            pr__steady_kappa0(s, s->qt, cx.qc, s->kt);
            pr__assemble(s, &cx, 0);
            memcpy(sgn ? rm : rp, s->r, sizeof(pr_real) * (size_t)N);
        }
        for (i = 0; i < N; i++) {
            double fd = ((double)rp[i] - (double)rm[i]) / (2 * eps), an = (double)J[i * N + k];
            if (fabs(fd - an) > worst) worst = fabs(fd - an);
            if (fabs(an) > big) big = fabs(an);
        }
    }
    free(rp); free(rm); free(J); free(xs); free(ls); free(qs);
    pr_sim_destroy(s);
    if (TU_IS_FLOAT) return; /* the difference quotient is noise in float */
    printf("  coupled Jacobian vs central differences: %.2e of the largest entry (the coupling's largest entry %.2e of it)\n",
           worst / big, coupling / big);
    CHECK(coupling / big > 1e-3);
    CHECK_NEAR(worst / big, 0, 1e-8);
}

/* A straight rod between clamps (Lb = 1) lit across its axis, PHYSICS.md
 * section 10: its steady state is straight with kappa0 = gamma Lambda at
 * every interior joint (the light along +Y = d1: kappa0 = (0, -gamma2 Lambda, 0)),
 * and the clamps carry the moment E I gamma Lambda. */
static void test_dyn_straight_rod_steady_state_closed_form(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_steady st;
    pr_vec3 k0[9], F0, M0, FL, ML;
    pr_real g1, g2;
    double worst = 0, ymax = 0;
    int j, i;
    sc.n = 8; sc.Lb = 1; sc.phi = 0; sc.psi1 = PHOTOROD_PI / 2; sc.psi2 = 0; sc.intensity = 100;
    s = tp_make(&sc, 1);
    if (!s) return;
    CHECK(pr_photostationary(s, 0, &st) == PR_OK);
    pr_photo_gamma(s, &g1, &g2);
    pr_curvatures(s, 0, k0);
    for (j = 1; j < sc.n; j++) {
        double e = fabs((double)k0[j].y + (double)g2 * 100) + fabs((double)k0[j].x) + fabs((double)k0[j].z);
        if (e > worst) worst = e;
    }
    for (i = 0; i <= sc.n; i++)
        if (fabs((double)s->x[i].y) + fabs((double)s->x[i].z) > ymax) ymax = fabs((double)s->x[i].y) + fabs((double)s->x[i].z);
    pr_end_reactions(s, &F0, &M0, &FL, &ML);
    printf("  straight lit rod: steady kappa0 off gamma Lambda by %.2e of it, |M0| / (E I gamma Lambda) - 1 = %.2e, "
           "residual %.2e in %d iterations\n",
           worst / ((double)g2 * 100), (double)pr_v3_norm(M0) / ((double)s->B[1] * (double)g2 * 100) - 1,
           (double)st.residual, st.iterations);
    CHECK_NEAR(worst / ((double)g2 * 100), 0, TOL(1e-12, 1e-5));
    CHECK_NEAR(ymax, 0, TOL(1e-15, 1e-9));
    CHECK_REL(pr_v3_norm(M0), (double)s->B[1] * (double)g2 * 100, TOL(1e-9, 1e-4));
    CHECK(st.residual <= 8 * st.rounding + (double)TOL(1e-13, 1e-5));
    pr_sim_destroy(s);
}

/* The Fig. 3B scene at psi1 = 90 (README: a stationary state reached in time,
 * but unstable): Newton converges from the pre-stressed shape in a few
 * iterations to a residual at rounding level; a time step from it does not
 * move it (the steady state of the model, not of the solver); its kappa0 is
 * kappa0*(q) on its own frames; the state is left as it was on failure. */
static void test_dyn_photostationary_converges(void)
{
    pr_sim *s = td_fig3b(8, 0);
    pr_steady st, st0;
    pr_steady_opts o;
    pr_real x0[27], x1[27];
    double dmax = 0;
    int i;
    if (!s) return;
    memset(&o, 0, sizeof o);
    o.max_iter = 1; /* one iteration cannot converge from the dark shape: an error, the state kept */
    pr_nodes(s, x0);
    CHECK(pr_photostationary(s, &o, &st) == PR_ERR_NEWTON);
    pr_nodes(s, x1);
    CHECK(memcmp(x0, x1, sizeof x0) == 0);
    CHECK(pr_steady_residual(s, &st0) == PR_OK);
    CHECK(pr_photostationary(s, 0, &st) == PR_OK);
    printf("  psi1 = 90: residual %.2e before, %.2e (rounding %.2e) after %d Newton iterations\n", (double)st0.residual,
           (double)st.residual, (double)st.rounding, st.iterations);
    CHECK(st0.residual > 1e-3);
    CHECK(st.iterations <= 8);
    CHECK(st.residual <= 8 * st.rounding + (double)TOL(1e-13, 1e-5));
    CHECK(pr_steady_residual(s, &st0) == PR_OK);
    CHECK(st0.residual_kappa0 <= (double)TOL(1e-12, 1e-4));
    pr_nodes(s, x0);
    CHECK(pr_step(s, s->sc.dt) == PR_OK);
    pr_nodes(s, x1);
    for (i = 0; i < 27; i++) if (fabs((double)x1[i] - (double)x0[i]) > dmax) dmax = fabs((double)x1[i] - (double)x0[i]);
    printf("  one step of 1 ms from it moves a node by %.2e L\n", dmax / (double)s->sc.L);
    CHECK(dmax / (double)s->sc.L < TOL(1e-12, 1e-5));
    pr_sim_destroy(s);
}

/* Eigenvalues of a dense real n x n matrix (row-major, destroyed), the test's
 * own solver: Householder reduction to Hessenberg form, then the complex
 * single-shift QR iteration (Wilkinson shifts, Givens rotations, deflation).
 * Returns 0, or 1 without convergence. */
static int td_dense_eigenvalues(double *a, int n, double complex *ev)
{
    double complex *h = (double complex *)malloc(sizeof(double complex) * (size_t)n * (size_t)n);
    double complex *cs = (double complex *)malloc(sizeof(double complex) * 2 * (size_t)n);
    double *v = (double *)malloc(sizeof(double) * (size_t)n);
    int i, j, k, lo, hi, its = 0, rc = 0;
    for (k = 0; k + 2 < n; k++) { /* Householder: zero a[k+2..][k] */
        double al = 0, vv = 0;
        for (i = k + 1; i < n; i++) al += a[i * n + k] * a[i * n + k];
        al = sqrt(al);
        if (al == 0) continue;
        if (a[(k + 1) * n + k] > 0) al = -al;
        for (i = 0; i < n; i++) v[i] = i <= k ? 0 : a[i * n + k];
        v[k + 1] -= al;
        for (i = k + 1; i < n; i++) vv += v[i] * v[i];
        if (vv == 0) continue;
        for (j = 0; j < n; j++) { /* a = (I - 2 v v^T / vv) a */
            double d = 0;
            for (i = k + 1; i < n; i++) d += v[i] * a[i * n + j];
            d *= 2 / vv;
            for (i = k + 1; i < n; i++) a[i * n + j] -= d * v[i];
        }
        for (i = 0; i < n; i++) { /* a = a (I - 2 v v^T / vv) */
            double d = 0;
            for (j = k + 1; j < n; j++) d += a[i * n + j] * v[j];
            d *= 2 / vv;
            for (j = k + 1; j < n; j++) a[i * n + j] -= d * v[j];
        }
    }
    for (i = 0; i < n * n; i++) h[i] = a[i];
    for (i = 0; i < n; i++)
        for (j = 0; j + 1 < i; j++) h[i * n + j] = 0;
    hi = n - 1;
    while (hi >= 0) {
        double complex mu, tr, det, sq, e1, e2;
        if (hi == 0) { ev[0] = h[0]; break; }
        for (lo = hi; lo > 0; lo--)
            if (cabs(h[lo * n + lo - 1]) <= 1e-15 * (cabs(h[lo * n + lo]) + cabs(h[(lo - 1) * n + lo - 1]))) break;
        if (lo == hi) { ev[hi] = h[hi * n + hi]; hi--; its = 0; continue; }
        if (++its > 200) { rc = 1; break; }
        tr = h[(hi - 1) * n + hi - 1] + h[hi * n + hi];
        det = h[(hi - 1) * n + hi - 1] * h[hi * n + hi] - h[(hi - 1) * n + hi] * h[hi * n + hi - 1];
        sq = csqrt(tr * tr / 4 - det);
        e1 = tr / 2 + sq; e2 = tr / 2 - sq;
        mu = cabs(e1 - h[hi * n + hi]) < cabs(e2 - h[hi * n + hi]) ? e1 : e2;
        if (its % 11 == 10) mu = h[hi * n + hi] + cabs(h[hi * n + hi - 1]); /* exceptional shift */
        for (i = lo; i <= hi; i++) h[i * n + i] -= mu;
        for (k = lo; k < hi; k++) {
            double complex x = h[k * n + k], y = h[(k + 1) * n + k], c, s;
            double r = sqrt(creal(x * conj(x)) + creal(y * conj(y)));
            c = r > 0 ? x / r : 1; s = r > 0 ? y / r : 0;
            cs[2 * k] = c; cs[2 * k + 1] = s;
            for (j = k; j <= hi; j++) {
                double complex t1 = h[k * n + j], t2 = h[(k + 1) * n + j];
                h[k * n + j] = conj(c) * t1 + conj(s) * t2;
                h[(k + 1) * n + j] = -s * t1 + c * t2;
            }
        }
        for (k = lo; k < hi; k++) {
            double complex c = cs[2 * k], s = cs[2 * k + 1];
            for (i = lo; i <= (k + 2 < hi ? k + 2 : hi); i++) {
                double complex t1 = h[i * n + k], t2 = h[i * n + k + 1];
                h[i * n + k] = t1 * c + t2 * s;
                h[i * n + k + 1] = -t1 * conj(s) + t2 * conj(c);
            }
        }
        for (i = lo; i <= hi; i++) h[i * n + i] += mu;
    }
    free(h); free(cs); free(v);
    return rc;
}

/* x = M^-1 b for a dense n x n M (destroyed), nb right-hand sides (columns of
 * b, n x nb row-major, overwritten), partial pivoting */
static void td_dense_solve(double *M, int n, double *b, int nb)
{
    int i, j, k, p;
    for (k = 0; k < n; k++) {
        p = k;
        for (i = k + 1; i < n; i++) if (fabs(M[i * n + k]) > fabs(M[p * n + k])) p = i;
        if (p != k) {
            for (j = 0; j < n; j++) { double t = M[k * n + j]; M[k * n + j] = M[p * n + j]; M[p * n + j] = t; }
            for (j = 0; j < nb; j++) { double t = b[k * nb + j]; b[k * nb + j] = b[p * nb + j]; b[p * nb + j] = t; }
        }
        for (i = k + 1; i < n; i++) {
            double l = M[i * n + k] / M[k * n + k];
            if (l == 0) continue;
            for (j = k; j < n; j++) M[i * n + j] -= l * M[k * n + j];
            for (j = 0; j < nb; j++) b[i * nb + j] -= l * b[k * nb + j];
        }
    }
    for (k = n - 1; k >= 0; k--)
        for (j = 0; j < nb; j++) {
            double sum = b[k * nb + j];
            for (i = k + 1; i < n; i++) sum -= M[k * n + i] * b[i * nb + j];
            b[k * nb + j] = sum / M[k * n + k];
        }
}

/* The finite eigenvalues of the pencil A y = lambda B y of the sim's state
 * (pr__lin_A, pr__lin_B applied to unit vectors: the same operators as the
 * library), densely: theta of (A - sigma B)^-1 B, lambda = sigma + 1/theta.
 * Returns their number. */
static int td_dense_pencil(pr_sim *s, double sigma, double complex *lam)
{
    pr__lin ln;
    int S, i, j, cnt = 0;
    double *A, *B, *M, tmax = 0;
    pr_real *e, *f;
    double complex *th;
    pr__lin_setup(s, (pr_real)sigma, &ln);
    S = ln.S;
    A = (double *)malloc(sizeof(double) * (size_t)S * (size_t)S);
    B = (double *)malloc(sizeof(double) * (size_t)S * (size_t)S);
    M = (double *)malloc(sizeof(double) * (size_t)S * (size_t)S);
    e = (pr_real *)calloc((size_t)S, sizeof(pr_real));
    f = (pr_real *)malloc(sizeof(pr_real) * (size_t)S);
    th = (double complex *)malloc(sizeof(double complex) * (size_t)S);
    for (j = 0; j < S; j++) {
        e[j] = 1;
        pr__lin_A(s, &ln, e, f);
        for (i = 0; i < S; i++) A[i * S + j] = (double)f[i];
        pr__lin_B(s, &ln, e, f);
        for (i = 0; i < S; i++) B[i * S + j] = (double)f[i];
        e[j] = 0;
    }
    for (i = 0; i < S * S; i++) M[i] = A[i] - sigma * B[i];
    td_dense_solve(M, S, B, S); /* B <- (A - sigma B)^-1 B */
    CHECK(td_dense_eigenvalues(B, S, th) == 0);
    for (i = 0; i < S; i++) if (cabs(th[i]) > tmax) tmax = cabs(th[i]);
    for (i = 0; i < S; i++)
        if (cabs(th[i]) > 1e-9 * tmax) lam[cnt++] = sigma + 1 / th[i];
    free(A); free(B); free(M); free(e); free(f); free(th);
    return cnt;
}

/* the library's count eigenvalues nearest the shift (checked converged) */
static int td_linear(pr_sim *s, pr_real shift, int count, pr_real *re, pr_real *im, pr_linear *lin)
{
    pr_linear_opts o;
    size_t wb;
    void *work;
    int rc;
    memset(&o, 0, sizeof o);
    o.count = count; o.shift = shift;
    wb = pr_linear_stability_work_size(s, &o);
    work = malloc(wb);
    rc = pr_linear_stability(s, &o, work, wb, lin, re, im, 0, 0);
    free(work);
    return rc;
}

/* Dense check (issue 14): for n <= 12 the Arnoldi eigenvalues match a dense
 * eigensolver of the same pencil to 1e-8 relative (double), at the psi1 = 90
 * steady state (with inertia, drag and light), n = 4 and 10 */
static void test_dyn_eigenvalues_match_dense(void)
{
    static const int ns[2] = {4, 10};
    int t;
    for (t = 0; t < 2; t++) {
        pr_sim *s = td_fig3b(ns[t], 1);
        pr_linear lin;
        pr_real re[6], im[6];
        double complex *lam;
        double worst = 0;
        int nd, k, i;
        if (!s) return;
        CHECK(td_linear(s, 0, 4, re, im, &lin) == PR_OK);
        lam = (double complex *)malloc(sizeof(double complex) * (size_t)pr_linear_state_size(s));
        nd = td_dense_pencil(s, (double)lin.shift, lam);
        for (k = 0; k < lin.count; k++) {
            double best = 1e300, l = cabs((double)re[k] + _Complex_I * (double)im[k]);
            for (i = 0; i < nd; i++) {
                double d = cabs(lam[i] - ((double)re[k] + _Complex_I * (double)im[k]));
                if (d < best) best = d;
            }
            if (best / l > worst) worst = best / l;
        }
        printf("  n = %2d: %d finite dense eigenvalues; the %d nearest the shift %.0f 1/s (rightmost %.6f%+.6fi) "
               "match them to %.2e relative\n", ns[t], nd, lin.count, (double)lin.shift, (double)re[0], (double)im[0], worst);
        CHECK_NEAR(worst, 0, TOL(1e-8, 1e-4));
        free(lam);
        pr_sim_destroy(s);
    }
}

/* Signs and scales of the linearised mechanics, PHYSICS.md 10: a straight
 * round cantilever in the dark. In water without inertia its bending modes
 * relax at lambda_k = -(beta_k L)^4 E I / (C_n L^4) (beta_1 L = 1.87510,
 * beta_2 L = 4.69409), each twice (bending in y and in z); in vacuum with
 * inertia they oscillate undamped at +-i (beta_k L)^2 sqrt(E I / (rho A L^4)). */
static void test_dyn_cantilever_modes_closed_form(void)
{
    int vac;
    for (vac = 0; vac < 2; vac++) {
        pr_scene sc = pr_scene_default();
        pr_sim *s;
        pr_linear lin;
        pr_real re[4], im[4];
        double EI, r1, r2;
        sc.n = 32; sc.bc = PR_BC_CLAMPED_FREE; sc.Lb = 1; sc.phi = 0; sc.light_model = PR_LIGHT_OFF;
        sc.inertia = vac ? PR_INERTIA_TRANSLATIONAL : PR_INERTIA_NONE;
        if (vac) sc.mu = 0;
        s = tp_make(&sc, 1);
        if (!s) return;
        EI = (double)s->B[0];
        if (!vac) {
            r1 = -pow(1.87510, 4) * EI / ((double)s->Cn * pow((double)sc.L, 4));
            r2 = -pow(4.69409, 4) * EI / ((double)s->Cn * pow((double)sc.L, 4));
            CHECK(td_linear(s, (pr_real)(0.5 * r1), 4, re, im, &lin) == PR_OK);
            printf("  cantilever in water: lambda %.6f %.6f %.5f %.5f 1/s, closed form %.6f (x2), %.5f (x2)\n",
                   (double)re[0], (double)re[1], (double)re[2], (double)re[3], r1, r2);
            CHECK_REL(re[0], r1, 2e-3); CHECK_REL(re[1], r1, 2e-3);
            CHECK_REL(re[2], r2, 1e-2); CHECK_REL(re[3], r2, 1e-2);
            CHECK(fabs((double)im[0]) + fabs((double)im[1]) + fabs((double)im[2]) + fabs((double)im[3]) <= TOL(1e-8, 1e-3) * fabs(r2));
        } else {
            double w1 = pow(1.87510, 2) * sqrt(EI / ((double)s->mline * pow((double)sc.L, 4)));
            CHECK(td_linear(s, (pr_real)(0.1 * w1), 4, re, im, &lin) == PR_OK);
            printf("  cantilever in vacuum: lambda %.3e%+.6fi, %.3e%+.6fi (x2), closed form +-%.6fi 1/s (17.03 Hz)\n",
                   (double)re[0], (double)im[0], (double)re[1], (double)im[1], w1);
            CHECK_REL(fabs((double)im[0]), w1, 3e-3); CHECK_REL(fabs((double)im[3]), w1, 3e-3);
            CHECK(fabs((double)re[0]) + fabs((double)re[3]) <= TOL(1e-8, 1e-3) * w1); /* no dissipation */
        }
        pr_sim_destroy(s);
    }
}

/* Issue 14, psi1 = 90 (Fig. 3B scene): the unstable eigenvalue of the
 * photo-stationary state is the growth rate the time-domain run measures from
 * it (the distance of the nodes from the steady shape, perturbed at rounding
 * level by kappa0 * (1 + 1e-9 k)), n = 8, dt = 1 ms, within 2%. */
static void test_dyn_psi1_90_growth_matches_time_domain(void)
{
    pr_sim *s = td_fig3b(8, 1);
    pr_linear lin;
    pr_real re[4], im[4], x0[27], x[27];
    pr_vec3 k0[9];
    double d1 = 0, d2 = 0, rate;
    int i, k;
    if (!s) return;
    CHECK(td_linear(s, 0, 2, re, im, &lin) == PR_OK);
    CHECK(lin.unstable >= 1 && im[0] == 0);
    pr_nodes(s, x0);
    pr_curvatures(s, 0, k0);
    for (i = 0; i <= 8; i++) { k0[i].x *= (pr_real)(1 + 1e-9 * (i % 3 - 1)); k0[i].y *= (pr_real)(1 + 1e-9 * (i % 5 - 2)); }
    pr_set_kappa0(s, k0);
    for (k = 1; k <= 2500; k++) {
        CHECK(pr_step(s, s->sc.dt) == PR_OK);
        if (k == 1500 || k == 2500) {
            double d = 0;
            pr_nodes(s, x);
            for (i = 0; i < 27; i++) d += ((double)x[i] - (double)x0[i]) * ((double)x[i] - (double)x0[i]);
            if (k == 1500) d1 = sqrt(d); else d2 = sqrt(d);
        }
    }
    rate = log(d2 / d1) / 1.0;
    printf("  psi1 = 90, n = 8: eigenvalues %.5f, %.5f 1/s; the time-domain growth over 1.5..2.5 s %.5f 1/s (%.2e relative)\n",
           (double)re[0], (double)re[1], rate, rate / (double)re[0] - 1);
    CHECK_REL(rate, re[0], 0.02);
    pr_sim_destroy(s);
}

/* bad arguments are errors, and pr_linear_stability leaves the state as it was */
static void test_dyn_args_and_state_kept(void)
{
    pr_sim *s = td_fig3b(6, 1);
    pr_linear_opts o;
    pr_linear lin;
    pr_real re[4], im[4], before[21], after[21];
    unsigned char *snap;
    size_t wb;
    void *work;
    if (!s) return;
    memset(&o, 0, sizeof o);
    wb = pr_linear_stability_work_size(s, &o);
    CHECK(wb > 0);
    work = malloc(wb);
    snap = (unsigned char *)malloc(s->state_bytes);
    memcpy(snap, s->state, s->state_bytes);
    pr_nodes(s, before);
    CHECK(pr_linear_stability(s, &o, work, wb, &lin, re, im, 0, 0) == PR_OK);
    pr_nodes(s, after);
    CHECK(memcmp(snap, s->state, s->state_bytes) == 0);
    CHECK(memcmp(before, after, sizeof before) == 0);
    CHECK(pr_linear_stability(s, &o, work, wb - 17, &lin, re, im, 0, 0) == PR_ERR_MEMORY);
    CHECK(pr_linear_stability(s, &o, 0, wb, &lin, re, im, 0, 0) == PR_ERR_ARG);
    CHECK(pr_linear_stability(0, &o, work, wb, &lin, re, im, 0, 0) == PR_ERR_ARG);
    o.count = -1;
    CHECK(pr_linear_stability_work_size(s, &o) == 0);
    CHECK(pr_linear_stability(s, &o, work, wb, &lin, re, im, 0, 0) == PR_ERR_ARG);
    o.count = 0; o.shift = (pr_real)(-1) / s->sc.tau;
    CHECK(pr_linear_stability(s, &o, work, wb, &lin, re, im, 0, 0) == PR_ERR_SINGULAR);
    CHECK(pr_photostationary(0, 0, 0) == PR_ERR_ARG);
    CHECK(pr_steady_residual(s, 0) == PR_ERR_ARG);
    CHECK(memcmp(snap, s->state, s->state_bytes) == 0);
    free(work); free(snap);
    pr_sim_destroy(s);
    {
        pr_scene sc = pr_scene_default();
        pr_steady st;
        sc.n = 6; sc.light_model = PR_LIGHT_FULL; sc.kinetics = PR_KINETICS_SATURATING;
        s = tp_make(&sc, 1);
        if (s) { CHECK(pr_photostationary(s, 0, &st) == PR_ERR_SCENE); pr_sim_destroy(s); }
        sc = pr_scene_default();
        sc.n = 6; sc.bc = PR_BC_FREE_FREE; sc.Lb = 1; sc.phi = 0;
        s = tp_make(&sc, 1);
        if (s) { CHECK(pr_photostationary(s, 0, &st) == PR_ERR_BC); pr_sim_destroy(s); }
        /* a free swimmer: its body is not in the linearised state, nor in the turn's drag */
        sc = pr_scene_default();
        sc.n = 6; sc.free = 1; sc.bead_radius = (pr_real)20e-6;
        s = tp_make(&sc, 1);
        CHECK(s != 0);
        if (s) {
            pr_real rate = 0;
            memset(&o, 0, sizeof o);
            wb = pr_linear_stability_work_size(s, &o);
            work = malloc(wb);
            CHECK(pr_linear_stability(s, &o, work, wb, &lin, re, im, 0, 0) == PR_ERR_SCENE);
            CHECK(pr_turn_drift(s, 0, &rate, 0, 0) == PR_ERR_SCENE);
            free(work);
            pr_sim_destroy(s);
        }
    }
}

/* The full light model with the linear law has the reduced model's steady
 * state: the same shape to the quadrature's accuracy, its cis field at
 * alpha Lambda(y), and no motion in a step from it. */
static void test_dyn_full_model_steady_state_matches_reduced(void)
{
    pr_sim *a = td_fig3b(6, 1), *b;
    pr_scene sc;
    pr_real xa[21], xb[21];
    double d = 0, dmax = 0;
    int i;
    if (!a) return;
    sc = a->sc;
    sc.light_model = PR_LIGHT_FULL;
    b = tp_make(&sc, 1);
    if (!b) { pr_sim_destroy(a); return; }
    CHECK(pr_photostationary(b, 0, 0) == PR_OK);
    pr_nodes(a, xa); pr_nodes(b, xb);
    for (i = 0; i < 21; i++) if (fabs((double)xa[i] - (double)xb[i]) > d) d = fabs((double)xa[i] - (double)xb[i]);
    CHECK(pr_step(b, b->sc.dt) == PR_OK);
    pr_nodes(b, xa);
    for (i = 0; i < 21; i++) if (fabs((double)xa[i] - (double)xb[i]) > dmax) dmax = fabs((double)xa[i] - (double)xb[i]);
    printf("  full model (linear law) vs reduced steady state: nodes differ by %.2e L; a step from it moves them %.2e L\n",
           d / (double)sc.L, dmax / (double)sc.L);
    CHECK_NEAR(d / (double)sc.L, 0, TOL(1e-8, 5e-4));
    CHECK_NEAR(dmax / (double)sc.L, 0, TOL(1e-11, 1e-5));
    pr_sim_destroy(a); pr_sim_destroy(b);
}

/* The free turn under weak light (PHYSICS.md 16.4, pr_turn_drift): the drift
 * rate along the dark circle of the Fig. 3A scene (n = 12, 40 W/m^2).
 * Symmetries: light along the axis (psi1 = 0) drives every point of the circle
 * alike (the rate does not depend on b); psi1 -> 180 - psi1 (a half turn of
 * the problem about Y) reverses the period. psi1 = 30 never stops (G has no
 * zero: no steady state branches off the circle, the fiber turns); psi1 = 90
 * has zeros (the photo-stationary states). The period is proportional to
 * 1/Lambda. */
static double td_drift_period(double psi1_deg, double lambda, double *rmin, double *rmax)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    double T = 0;
    int k, K = 72;
    sc.n = 12; sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.psi1 = (pr_real)psi1_deg * PHOTOROD__DEG;
    sc.psi2 = 0; sc.intensity = (pr_real)lambda;
    s = tp_make(&sc, 1);
    *rmin = 1e300; *rmax = -1e300;
    if (!s) return 0;
    for (k = 0; k < K; k++) {
        pr_real r = 0;
        CHECK(pr_turn_drift(s, (pr_real)(2 * M_PI * k / K), &r, 0, 0) == PR_OK);
        if ((double)r < *rmin) *rmin = (double)r;
        if ((double)r > *rmax) *rmax = (double)r;
        T += 2 * M_PI / K / (double)r;
    }
    pr_sim_destroy(s);
    return T;
}
static void test_dyn_turn_drift_symmetries(void)
{
    double a0, b0, a30, b30, a150, b150, a90, b90, a2, b2;
    double T0 = td_drift_period(0, 40, &a0, &b0), T30 = td_drift_period(30, 40, &a30, &b30);
    double T150 = td_drift_period(150, 40, &a150, &b150), T30b = td_drift_period(30, 80, &a2, &b2);
    td_drift_period(90, 40, &a90, &b90);
    printf("  drift along the dark circle at 40 W/m^2: psi1 0: %.6f..%.6f rad/s; 30: %.6f..%.6f (period %.4f s); "
           "150: period %.4f s; 90: %.2e..%.2e\n", a0, b0, a30, b30, T30, T150, a90, b90);
    CHECK_NEAR(b0 - a0, 0, TOL(1e-9, 1e-4) * fabs(a0));
    CHECK(a0 != 0 && T0 != 0);
    CHECK_REL(T150, -T30, TOL(1e-9, 1e-4));
    CHECK_REL(T30b, 0.5 * T30, TOL(1e-9, 1e-4));
    CHECK(a30 * b30 > 0); /* no zero: it turns */
    CHECK(a90 < 0 && b90 > 0); /* zeros: steady states */
}

/* Two independent computations of one number (PHYSICS.md 16.4): at psi1 = 90
 * and weak light (0.1 W/m^2) the photo-stationary state next to the
 * pre-stressed shape (b* = 0, a zero of the drift by the mirror symmetry
 * z -> -z) has a slow eigenvalue that, to leading order in Lambda, is the
 * slope of the drift along the dark circle, d(db/dt)/db at b* (central
 * differences of pr_turn_drift); positive: that state is unstable. */
static void test_dyn_slow_eigenvalue_is_the_drift_slope(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_linear lin;
    pr_real re[2], im[2], rp = 0, rm = 0;
    double slope, db = TOL(1e-3, 5e-2); /* float: larger, the rate near b* is small */
    sc.n = 12; sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.psi1 = PHOTOROD_PI / 2; sc.psi2 = 0;
    sc.intensity = PHOTOROD_R(0.1);
    s = tp_make(&sc, 1);
    if (!s) return;
    CHECK(pr_turn_drift(s, (pr_real)db, &rp, 0, 0) == PR_OK);
    CHECK(pr_turn_drift(s, (pr_real)-db, &rm, 0, 0) == PR_OK);
    slope = ((double)rp - (double)rm) / (2 * db);
    CHECK(pr_photostationary(s, 0, 0) == PR_OK);
    CHECK(td_linear(s, PHOTOROD_R(1e-3), 1, re, im, &lin) == PR_OK);
    printf("  psi1 = 90 at 0.1 W/m^2: slow eigenvalue %.6e 1/s, drift slope %.6e 1/s (%.2e relative)\n", (double)re[0], slope,
           (double)re[0] / slope - 1);
    CHECK(slope > 0 && re[0] > 0);
    /* the next order in Lambda: ~1e-3 at 0.1 W/m^2; in float the slow rate
     * (1e-4 of the matrix's scale) is resolved to its sign only */
    if (!TU_IS_FLOAT) CHECK_REL(re[0], slope, 5e-3);
    pr_sim_destroy(s);
}

/* Pseudo-arclength continuation passes the fold where a rectangle's steady
 * branch ends (15 x 15.75 um, Fig. 3A light, n = 8): along the walk the
 * intensity rises to a largest value and falls again; the states stay steady
 * (residual at rounding level); the leading eigenvalue is negative before the
 * fold and positive after it (a real eigenvalue through 0: stable node meets
 * saddle); the largest intensity agrees with where natural-parameter steps
 * from the same start stop converging (bisected to 0.05 W/m^2). */
static void test_dyn_arclength_passes_the_fold(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s, *w;
    pr_real *mem, re[2], im[2];
    pr_linear lin;
    pr_steady st;
    double lmax = 0, re_before = 0, re_after = 0, worst = 0, lo = 5, hi = 200;
    int k, n = 8, past = 0;
    sc.n = n; sc.Lb = PHOTOROD_R(0.95); sc.phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG;
    sc.psi2 = 0; sc.intensity = 5; sc.section = PR_SECTION_RECT; sc.thickness = PHOTOROD_R(15e-6);
    sc.width = PHOTOROD_R(15.75e-6);
    s = tp_make(&sc, 1);
    if (!s) return;
    CHECK(pr_photostationary(s, 0, 0) == PR_OK);
    mem = (pr_real *)calloc(PHOTOROD_CONTINUE_SIZE(n), sizeof(pr_real));
    CHECK(pr_photostationary_continue(s, PHOTOROD_R(0.3), 0, 0, 0) == PR_ERR_ARG);
    for (k = 0; k < 200 && !past; k++) {
        double lam;
        if (pr_photostationary_continue(s, PHOTOROD_R(0.3), 0, mem, &st) != PR_OK) { CHECK(0); break; }
        lam = (double)pr_sim_scene(s)->intensity;
        if ((double)st.residual > worst) worst = (double)st.residual;
        CHECK(td_linear(s, 0, 1, re, im, &lin) == PR_OK);
        if (lam > lmax) { lmax = lam; re_before = (double)re[0]; }
        else if (lam < lmax - 2) { past = 1; re_after = (double)re[0]; }
    }
    /* natural-parameter steps: bisect where Newton stops finding the branch */
    while (hi - lo > 0.05) {
        pr_scene c = sc;
        double mid = 0.5 * (lo + hi), l;
        int ok = 1;
        c.intensity = 5;
        w = tp_make(&c, 1);
        if (!w) break;
        for (l = 5; ok && l <= mid; l += (mid - l < 2.5 && mid > l) ? mid - l : 2.5) {
            pr_real x[27];
            pr_quat q[8];
            pr_sim *v;
            c.intensity = (pr_real)l;
            v = tp_make(&c, 1);
            pr_nodes(w, x); pr_frames(w, q);
            pr_set_state(v, x, q, 0, 0);
            ok = pr_photostationary(v, 0, 0) == PR_OK;
            pr_sim_destroy(w);
            w = v;
            if (l == mid) break;
        }
        pr_sim_destroy(w);
        if (ok) lo = mid; else hi = mid;
    }
    printf("  arclength: largest intensity %.3f W/m^2 (natural steps stop at %.2f..%.2f), leading eigenvalue %.4f before, "
           "%+.4f after the fold; residuals <= %.1e\n", lmax, lo, hi, re_before, re_after, worst);
    CHECK(past);
    CHECK(re_before < 0 && re_after > 0);
    CHECK(lmax >= lo - 0.05 && lmax <= hi + 0.5);
    CHECK(worst < TOL(1e-12, 1e-4));
    free(mem);
    pr_sim_destroy(s);
}

/* the rectangle scene of the fold test (15 x 15.75 um, Fig. 3A light, n = 8) at intensity 5 */
static pr_sim *tk_rect(pr_scene *sc)
{
    pr_sim *s;
    *sc = pr_scene_default();
    sc->n = 8; sc->Lb = PHOTOROD_R(0.95); sc->phi = PHOTOROD_R(120) * PHOTOROD__DEG; sc->psi1 = PHOTOROD_R(30) * PHOTOROD__DEG;
    sc->psi2 = 0; sc->intensity = 5; sc->section = PR_SECTION_RECT; sc->thickness = PHOTOROD_R(15e-6);
    sc->width = PHOTOROD_R(15.75e-6);
    s = tp_make(sc, 1);
    if (s) CHECK(pr_photostationary(s, 0, 0) == PR_OK);
    return s;
}

static double tk_node_gap(pr_sim *a, pr_sim *b)
{
    pr_real xa[27], xb[27];
    double g = 0;
    int k;
    pr_nodes(a, xa); pr_nodes(b, xb);
    for (k = 0; k < 27; k++) if (fabs((double)xa[k] - (double)xb[k]) > g) g = fabs((double)xa[k] - (double)xb[k]);
    return g / (double)pr_sim_scene(a)->L;
}

/* Continuation in a key other than the intensity.
 * alpha: kappa0* is linear in alpha Lambda (Gamma ~ alpha lambda, PHYSICS.md
 * 4), so with p = alpha / alpha0 and p = Lambda / Lambda0 the two walks solve
 * the same R(z, p) = 0 and, with the same ds, step to the same points: the
 * alpha walk (dR/dp by differences) tracks the intensity walk (analytic)
 * through the rectangle's fold, within the tilt of the differenced tangent
 * (sqrt(eps) relative) times the arclength walked.
 * psi1: the walk's states match natural steps (pr_photostationary from the
 * last one, psi1 set with pr_scene_set) within the Newton tolerance.
 * E: with the clamps fixed, no gravity and kappa0* free of E, the shape does
 * not depend on E (only the multipliers, in proportion): the walk raises E
 * and leaves the nodes. */
static void test_dyn_continue_in_a_scene_key(void)
{
    pr_scene sc;
    pr_sim *a = tk_rect(&sc), *b = tk_rect(&sc), *w;
    pr_real *ma, *mb;
    pr_steady st;
    double pmax = 0, gap = 0, dpw = 0, nat = 0, bound, tol, walked = 0;
    int k, past = 0, N = PHOTOROD_CONTINUE_SIZE(8);
    if (!a || !b) return;
    ma = (pr_real *)calloc((size_t)N, sizeof(pr_real));
    mb = (pr_real *)calloc((size_t)N, sizeof(pr_real));
    for (k = 0; k < 120 && !past; k++) {
        double pa, pb;
        if (pr_photostationary_continue_key(a, "alpha", PHOTOROD_R(1), 0, ma, &st) != PR_OK) { CHECK(0); break; }
        if (pr_photostationary_continue(b, PHOTOROD_R(1), 5, mb, 0) != PR_OK) { CHECK(0); break; }
        walked += 1;
        pa = (double)pr_sim_scene(a)->alpha / 1e-3;
        pb = (double)pr_sim_scene(b)->intensity / 5;
        if (fabs(pa - pb) > dpw) dpw = fabs(pa - pb);
        if (tk_node_gap(a, b) > gap) gap = tk_node_gap(a, b);
        if (pa > pmax) pmax = pa;
        else if (pa < pmax - 1) past = 1;
    }
    bound = 10 * walked * sqrt((double)PHOTOROD_EPS) + 10 * (double)TOL(1e-9, 1e-6);
    printf("  alpha walk: largest alpha %.5g (x Lambda0 = %.3f W/m^2 against the intensity fold), %d steps; vs the "
           "intensity walk |dp| <= %.2e, |dx|/L <= %.2e (bound %.1e)\n", pmax * 1e-3, pmax * 5, k, dpw, gap, bound);
    CHECK(past);
    CHECK(dpw < bound && gap < bound);
    CHECK(pr_sim_scene(a)->intensity == 5 && pr_sim_scene(b)->alpha == PHOTOROD_R(1e-3));
    pr_sim_destroy(a); pr_sim_destroy(b);

    /* psi1 against natural steps */
    a = tk_rect(&sc); w = tk_rect(&sc);
    memset(ma, 0, sizeof(pr_real) * (size_t)N);
    tol = (double)TOL(1e-9, 1e-6);
    for (k = 0; a && w && k < 6; k++) {
        char text[64];
        pr_real x[27];
        pr_quat q[8];
        pr_sim *v;
        pr_scene c = *pr_sim_scene(w);
        if (pr_photostationary_continue_key(a, "psi1", PHOTOROD_R(0.1), 0, ma, 0) != PR_OK) { CHECK(0); break; }
        sprintf(text, "%.17g", (double)pr_sim_scene(a)->psi1 / (double)PHOTOROD__DEG);
        CHECK(pr_scene_set(&c, "psi1", text) == PR_OK);
        v = tp_make(&c, 1);
        if (!v) break;
        pr_nodes(w, x); pr_frames(w, q);
        pr_set_state(v, x, q, 0, 0);
        CHECK(pr_photostationary(v, 0, 0) == PR_OK);
        pr_sim_destroy(w);
        w = v;
        if (tk_node_gap(a, w) > nat) nat = tk_node_gap(a, w);
    }
    printf("  psi1 walk to %.2f deg: natural steps agree to |dx|/L <= %.2e (Newton tolerance %.0e)\n",
           a ? (double)pr_sim_scene(a)->psi1 / (double)PHOTOROD__DEG : 0.0, nat, tol);
    CHECK(a && (double)pr_sim_scene(a)->psi1 > 31 * (double)PHOTOROD__DEG);
    CHECK(nat < 100 * tol);
    pr_sim_destroy(w);

    /* E: the state does not move */
    if (a) {
        pr_real x0[27], x1[27];
        double moved = 0;
        memset(ma, 0, sizeof(pr_real) * (size_t)N);
        pr_nodes(a, x0);
        for (k = 0; k < 3; k++) CHECK(pr_photostationary_continue_key(a, "E", PHOTOROD_R(0.25), 0, ma, 0) == PR_OK);
        pr_nodes(a, x1);
        for (k = 0; k < 27; k++) if (fabs((double)x1[k] - (double)x0[k]) > moved) moved = fabs((double)x1[k] - (double)x0[k]);
        printf("  E walk: E %.4g Pa after 3 steps of 0.25 (the multipliers move with E), nodes moved %.1e L\n",
               (double)pr_sim_scene(a)->E, moved / (double)sc.L);
        CHECK((double)pr_sim_scene(a)->E > 4e9 * 1.001);
        CHECK(moved / (double)sc.L < 10 * tol);
    }
    free(ma); free(mb);
    pr_sim_destroy(a);
}

/* Refusals leave the sim exactly as it was: an unknown key, keys that move
 * the clamps (Lb, phi), keys the steady state does not depend on (tau), a
 * geometry key the section does not use (D on a rectangle), and a walk
 * that would take nu past its bound 0.5 (the default; the first tangent
 * points to increasing nu): PR_ERR_NEWTON, the state, the scene and its
 * derived scales back (the same residual bit for bit). */
static void test_dyn_continue_key_refusals(void)
{
    pr_scene sc;
    pr_sim *s;
    pr_real *mem, x0[27], x1[27];
    pr_steady r0, r1;
    pr_scene before;
    static const char *const bad[] = {"nosuch", "Lb", "phi", "tau", "mu", "D", "n"};
    int k;
    s = tk_rect(&sc);
    if (!s) return;
    mem = (pr_real *)calloc(PHOTOROD_CONTINUE_SIZE(8), sizeof(pr_real));
    before = *pr_sim_scene(s);
    pr_nodes(s, x0);
    CHECK(pr_steady_residual(s, &r0) == PR_OK);
    CHECK(pr_photostationary_continue_key(s, 0, PHOTOROD_R(0.1), 0, mem, 0) == PR_ERR_ARG);
    for (k = 0; k < (int)(sizeof bad / sizeof bad[0]); k++) CHECK(pr_photostationary_continue_key(s, bad[k], PHOTOROD_R(0.1), 0, mem, 0) == PR_ERR_KEY);
    CHECK(pr_photostationary_continue_key(s, "nu", PHOTOROD_R(0.1), 0, mem, 0) == PR_ERR_NEWTON);
    pr_nodes(s, x1);
    CHECK(pr_steady_residual(s, &r1) == PR_OK);
    CHECK(memcmp(&before, pr_sim_scene(s), sizeof before) == 0);
    CHECK(memcmp(x0, x1, sizeof x0) == 0);
    CHECK(r0.residual == r1.residual && r0.residual_torque == r1.residual_torque);
    {
        const char *why = 0;
        CHECK(pr_last_error(s, &why) == PR_ERR_NEWTON && why && strstr(why, "range"));
        printf("  refusals: PR_ERR_KEY for %d keys; nu above 0.5: %s\n", (int)(sizeof bad / sizeof bad[0]), why ? why : "?");
    }
    free(mem);
    pr_sim_destroy(s);
}

/* The modes: each returned pair (lambda, y) satisfies the pencil A y = lambda
 * B y (the library's own residual |A y - lambda B y| / |B y|, small against
 * |lambda|), the unstable mode at psi1 = 90 is real (its imaginary part 0
 * after the phase fix), and it moves the nodes mostly across the light (z). */
static void test_dyn_modes_satisfy_the_pencil(void)
{
    pr_sim *s = td_fig3b(8, 1);
    pr_linear_opts o;
    pr_linear lin;
    pr_real re[4], im[4], *modes, *work;
    double zmax = 0, ymax = 0, imax = 0;
    size_t wb;
    int S, i;
    if (!s) return;
    memset(&o, 0, sizeof o);
    S = pr_linear_state_size(s);
    wb = pr_linear_stability_work_size(s, &o);
    work = (pr_real *)malloc(wb);
    modes = (pr_real *)malloc(sizeof(pr_real) * 8 * (size_t)S);
    CHECK(pr_linear_stability(s, &o, work, wb, &lin, re, im, 0, modes) == PR_OK);
    for (i = 0; i <= 8; i++) {
        if (fabs((double)modes[9 * i + 2]) > zmax) zmax = fabs((double)modes[9 * i + 2]); /* node rows of z: dz / L */
        if (fabs((double)modes[9 * i + 1]) > ymax) ymax = fabs((double)modes[9 * i + 1]);
    }
    for (i = 0; i < S; i++) if (fabs((double)modes[S + i]) > imax) imax = fabs((double)modes[S + i]);
    printf("  modes: largest pencil residual %.2e 1/s (lambda1 %.4f); the unstable mode: |dz|max %.3f, |dy|max %.3f, "
           "imaginary part %.1e\n", (double)lin.residual, (double)re[0], zmax, ymax, imax);
    CHECK(lin.residual < TOL(1e-8, 1e-3) * fabs((double)re[0]));
    CHECK(imax < TOL(1e-10, 1e-4));
    CHECK(zmax > 3 * ymax); /* light along Y: the symmetry-breaking mode moves the nodes mostly along Z */
    free(work); free(modes);
    pr_sim_destroy(s);
}

/* ---- error-controlled steps (issue 17) ------------------------------------ */

/* A straight free-free rod in water, translating sideways: uniform drag on a
 * uniform rod keeps it straight, so every node obeys m v' = -C_n v, closed
 * form v = v0 e^(-t/T), y = v0 T (1 - e^(-t/T)), T = rho A / C_n (the
 * lumped masses and drags share the same lengths). The state at t = 0 with
 * the exact history a step h back. */
static void ta_translation(pr_sim *s, pr_real h, double v0, double T)
{
    int i;
    double yb = v0 * T * (1 - exp((double)h / T)), vb = v0 * exp((double)h / T);
    pr__set_straight(s);
    for (i = 0; i <= s->n; i++) {
        s->x[i] = pr_v3(s->h * (pr_real)i, 0, 0); s->v[i] = pr_v3(0, (pr_real)v0, 0);
        s->x1[i] = pr_v3(s->h * (pr_real)i, (pr_real)yb, 0); s->v1[i] = pr_v3(0, (pr_real)vb, 0);
        /* the drag at t = 0, which the trapezoid part (rho_inf > 0) weights by b1 */
        s->Fnc[i] = pr_v3(0, -pr__node_length(s, i) * s->Cn * (pr_real)v0, 0);
    }
    for (i = 0; i < s->n; i++) { s->q1[i] = s->q[i]; s->w[i] = s->w1[i] = s->lam[i] = pr_v3(0, 0, 0); }
    s->hd->t = 0; s->hd->t_c = 0;
    s->hd->dt_prev = h; s->hd->have_prev = 1;
}

/* The estimator's order and constant on that closed form: one step of h
 * from the exact history; the true local error |x - y(h)| against the
 * estimate (atol 1 m, rtol 0: the RMS estimate in metres). Both must fall as
 * h^3, and the estimate must be the error, to O(h): C / (C + Cp) = 2/5 of
 * the predictor-corrector difference for BDF2. The same for the family's
 * member rho_inf = 0.5 (c = 1/3: C = 1/7, PHYSICS.md section 17), whose true
 * error must then be C(1/3) / C(BDF2) = 9/14 of BDF2's at the same h: part
 * of why the trapezoid-weighted members are more accurate at the same steps
 * (over a run they gain more than this ratio, section 17). */
static void ta_estimator_order(double rho_inf, double tru[3])
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    double T, v0 = 1, est[3];
    int k, i;
    sc.n = 8; sc.bc = PR_BC_FREE_FREE; sc.Lb = 1; sc.phi = 0; sc.rho_inf = (pr_real)rho_inf;
    s = tr_make(&sc);
    if (!s) return;
    T = (double)s->mline / (double)s->Cn;
    for (k = 0; k < 3; k++) {
        pr_real h = (pr_real)(T / (4 << k));
        double y = v0 * T * (1 - exp(-(double)h / T)), sum = 0;
        ta_translation(s, h, v0, T);
        if (pr_step(s, h) != PR_OK) { CHECK(0); break; }
        for (i = 0; i <= s->n; i++) {
            double dy = (double)s->x[i].y - y, dx = (double)s->x[i].x - (double)s->h * i, dz = (double)s->x[i].z;
            sum += dx * dx + dy * dy + dz * dz;
        }
        tru[k] = sqrt(sum / (3.0 * (s->n + 1)));
        est[k] = (double)pr__step_error(s, h, 1, 1);
    }
    printf("  sideways drag, rho_inf %.1f, T = %.3e s, h = T/4, T/8, T/16: true local error %.3e %.3e %.3e m, estimate %.3e %.3e %.3e m\n",
           rho_inf, T, tru[0], tru[1], tru[2], est[0], est[1], est[2]);
    printf("  orders: true %.2f %.2f, estimate %.2f %.2f; estimate / true %.3f %.3f %.3f\n", log(tru[0] / tru[1]) / log(2.0),
           log(tru[1] / tru[2]) / log(2.0), log(est[0] / est[1]) / log(2.0), log(est[1] / est[2]) / log(2.0),
           est[0] / tru[0], est[1] / tru[1], est[2] / tru[2]);
    /* float resolves the positions to ~1e-9 m: the first halving only */
    for (k = 0; k < (TU_IS_FLOAT ? 1 : 2); k++) {
        double pe = log(est[k] / est[k + 1]) / log(2.0), pt = log(tru[k] / tru[k + 1]) / log(2.0);
        CHECK(pe > 2.7 && pe < 3.3);
        CHECK(pt > 2.7 && pt < 3.3);
    }
    for (k = 0; k < (TU_IS_FLOAT ? 2 : 3); k++) CHECK(est[k] / tru[k] > 0.7 && est[k] / tru[k] < 1.4);
    pr_sim_destroy(s);
}
static void test_adaptive_estimator_order(void)
{
    double bdf2[3] = {0, 0, 0}, half[3] = {0, 0, 0};
    int k = TU_IS_FLOAT ? 1 : 2; /* the shortest step float resolves */
    ta_estimator_order(0, bdf2);
    ta_estimator_order(0.5, half);
    printf("  true local error, rho_inf 0.5 over BDF2: %.3f %.3f %.3f (9/14 = %.3f)\n", half[0] / bdf2[0],
           half[1] / bdf2[1], half[2] / bdf2[2], 9.0 / 14.0);
    CHECK(fabs(half[k] / bdf2[k] - 9.0 / 14.0) < 0.1 * 9.0 / 14.0);
}

/* The light half inside the error control (PHYSICS.md section 17): the
 * reduced law with the forcing quadratic through F(t - h), F(t), F(t + h).
 * Forcing A sin(w t + 1) (w tau = 1) from kappa0(0) = 0 has the closed form
 * kappa0(h) = p(h) - p(0) e^{-h/tau}, p(t) = A (sin(w t + 1) - w tau cos(w t + 1)) / (1 + (w tau)^2);
 * the quadratic forcing's local error falls as h^4, the linear one's (the
 * fixed steps', with the exact end light) as h^3. And the weight Jq: its
 * series below x = 1 meets the closed form, and tends to -h^3 / (6 tau). */
static void test_adaptive_light_quadratic_order(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    double tau, w, A, eq[3], el[3];
    int k;
    sc.n = 4;
    s = tr_make(&sc);
    if (!s) return;
    tau = (double)s->sc.tau; w = 1 / tau; A = (double)s->gamma1;
    for (k = 0; k < 3; k++) {
        double h = tau / (2 << k), ex;
        pr_real E = PHOTOROD_EXP(-(pr_real)h / s->sc.tau), one_m_E = -PHOTOROD_EXPM1(-(pr_real)h / s->sc.tau);
        pr__body_light bl;
        pr_vec3 kq, kl;
        bl.g = 1;
        bl.lm = pr_v3(0, (pr_real)sin(1 - w * h), 0);
        bl.l0 = pr_v3(0, (pr_real)sin(1.0), 0);
        bl.l1 = pr_v3(0, (pr_real)sin(1 + w * h), 0);
        s->kappa0[1] = pr_v3(0, 0, 0);
        s->hd->dt_prev = (pr_real)h;
        kq = pr__photo_reduced(s, 1, &bl, (pr_real)h, E, one_m_E, pr__quadratic_weight((pr_real)h, s->sc.tau));
        kl = pr__photo_reduced(s, 1, &bl, (pr_real)h, E, one_m_E, 0);
        ex = A / (1 + w * w * tau * tau) *
             (sin(1 + w * h) - w * tau * cos(1 + w * h) - (sin(1.0) - w * tau * cos(1.0)) * exp(-h / tau));
        eq[k] = fabs((double)kq.x - ex);
        el[k] = fabs((double)kl.x - ex);
        CHECK(fabs((double)kq.y) < 1e-30 && fabs((double)kl.y) < 1e-30);
    }
    printf("  forcing A sin(t / tau + 1), h = tau/2, /4, /8: quadratic error %.3e %.3e %.3e (orders %.2f %.2f), linear %.3e %.3e %.3e "
           "(orders %.2f %.2f)\n", eq[0], eq[1], eq[2], log(eq[0] / eq[1]) / log(2.0), log(eq[1] / eq[2]) / log(2.0), el[0],
           el[1], el[2], log(el[0] / el[1]) / log(2.0), log(el[1] / el[2]) / log(2.0));
    for (k = 0; k < (TU_IS_FLOAT ? 1 : 2); k++) {
        double pq = log(eq[k] / eq[k + 1]) / log(2.0), pl = log(el[k] / el[k + 1]) / log(2.0);
        CHECK(pq > 3.7 && pq < 4.5);
        CHECK(pl > 2.7 && pl < 3.3);
    }
    CHECK(eq[1] < el[1] / 10);
    /* the weight: closed form at x = 1 against the series just below, and the leading term */
    {
        double tu = 1, j1 = (double)pr__quadratic_weight(PHOTOROD_R(1), PHOTOROD_R(1));
        double jb = (double)pr__quadratic_weight(PHOTOROD_R(0.999999), PHOTOROD_R(1));
        double js = (double)pr__quadratic_weight(PHOTOROD_R(1e-3), PHOTOROD_R(1)), x = 1e-3;
        double jc = 3 * (1 - exp(-1.0)) - 2; /* (2 + x)(1 - e^-x) - 2x at x = 1 */
        CHECK_REL(j1, jc, TOL(1e-12, 1e-5));
        CHECK_REL(jb, j1, TOL(1e-5, 1e-4));
        CHECK_REL(js, tu * x * x * x * (-1.0 / 6 + x / 12 - x * x / 40), TOL(1e-9, 1e-5));
    }
    pr_sim_destroy(s);
}

/* Jacobian reuse inside the error control (PHYSICS.md section 17): the Fig.
 * 2 scene at n = 8, rtol 1e-3, to 0.5 s, with the chord steps on the last
 * step's factors and without (lu_kept cleared before each step). Fewer
 * factorisations per step with them (at most 0.7x), and the same motion to
 * a tenth of the tolerance (rtol L / 10: Newton stops at rtol / 10 either way). */
static void test_adaptive_jacobian_reuse(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s[2];
    pr_real x[2][27];
    long f[2], steps[2];
    double d = 0;
    int err, k, i, guard;
    sc.n = 8; sc.rtol = PHOTOROD_R(1e-3); sc.dt = PHOTOROD_R(1e-3);
    for (k = 0; k < 2; k++) {
        pr_stats st;
        long f0;
        s[k] = pr_sim_create(&sc, &err);
        if (!s[k]) { CHECK(0); return; }
        CHECK(pr_prestress(s[k]) == PR_OK);
        f0 = s[k]->factorisations;
        for (guard = 0; pr_time(s[k]) < PHOTOROD_R(0.5) && guard < 5000; guard++) {
            if (k == 1) s[k]->lu_kept = 0;
            if (pr_advance_step(s[k], PHOTOROD_R(0.5)) != PR_OK) { CHECK(0); break; }
        }
        pr_get_stats(s[k], &st);
        f[k] = s[k]->factorisations - f0; steps[k] = st.total_steps;
        pr_nodes(s[k], x[k]);
        pr_sim_destroy(s[k]);
    }
    for (i = 0; i < 27; i++) d = fabs((double)(x[0][i] - x[1][i])) > d ? fabs((double)(x[0][i] - x[1][i])) : d;
    printf("  Fig. 2 scene, n = 8, rtol 1e-3, 0.5 s: %.2f factorisations per step reusing (%ld steps), %.2f without (%ld); "
           "nodes differ by %.2e m (rtol L / 10 = %.2e m)\n", (double)f[0] / (double)steps[0], steps[0],
           (double)f[1] / (double)steps[1], steps[1], d, 1e-4 * (double)sc.L);
    CHECK((double)f[0] / (double)steps[0] < 0.7 * (double)f[1] / (double)steps[1]);
    CHECK(d < 1e-4 * (double)sc.L);
}

/* pr_advance_step, stepping the pre-stressed fiber (n = 8) with the light
 * switched on at once at t_on: in the dark the rod is at rest and the steps
 * grow; the switch is a sharp event: a step across it is rejected and the
 * steps just after it are much shorter than those before. */
static void test_adaptive_rejects_at_a_sharp_event(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_stats st;
    double t_on = 0.3, h_dark = 0, h_event = 1e9;
    int err, guard = 0;
    sc.n = 8; sc.rtol = PHOTOROD_R(1e-3); sc.dt = PHOTOROD_R(1e-3); sc.light_t_on = (pr_real)t_on;
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    while ((double)pr_time(s) < t_on + 0.1 && guard++ < 2000) {
        double t0 = (double)pr_time(s), h;
        if (pr_advance_step(s, PHOTOROD_R(1)) != PR_OK) { CHECK(0); break; }
        h = (double)pr_time(s) - t0;
        if ((double)pr_time(s) <= t_on && h > h_dark) h_dark = h;
        if (t0 >= t_on && h < h_event) h_event = h;
    }
    pr_get_stats(s, &st);
    printf("  light on at %.2f s: longest step in the dark %.3e s, shortest in the next 0.1 s %.3e s, %ld steps, %ld rejected\n",
           t_on, h_dark, h_event, st.total_steps, st.rejected);
    CHECK(st.rejected >= 1);
    CHECK(h_event < h_dark / 4);
    pr_sim_destroy(s);
}

/* The error contract: a failing error-controlled step (a Newton budget of
 * 2 iterations) returns the error with the state exactly as before; rtol =
 * 0 refuses pr_advance_step; a passed target does nothing. */
static void test_adaptive_error_leaves_state(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_real xa[27], xb[27];
    pr_quat qa[8], qb[8];
    pr_real ta;
    int err, k, same = 1;
    sc.n = 8; sc.rtol = PHOTOROD_R(1e-3);
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    CHECK(pr_advance(s, PHOTOROD_R(0.2)) == PR_OK);
    CHECK_NEAR(pr_time(s), 0.2, TOL(1e-15, 1e-7));
    ta = pr_time(s);
    CHECK(pr_advance(s, PHOTOROD_R(0.1)) == PR_OK); /* already passed: nothing */
    CHECK(pr_time(s) == ta);
    pr_nodes(s, xa); pr_frames(s, qa);
    s->sc.newton_budget = 2;
    CHECK(pr_advance(s, PHOTOROD_R(0.4)) == PR_ERR_BUDGET);
    pr_nodes(s, xb); pr_frames(s, qb);
    for (k = 0; k < 27; k++) same &= xa[k] == xb[k];
    for (k = 0; k < 8; k++) same &= qa[k].w == qb[k].w && qa[k].x == qb[k].x && qa[k].y == qb[k].y && qa[k].z == qb[k].z;
    CHECK(same);
    CHECK(pr_time(s) == ta);
    s->sc.newton_budget = sc.newton_budget;
    CHECK(pr_advance_step(s, PHOTOROD_R(0.4)) == PR_OK && pr_time(s) > ta);
    s->sc.rtol = 0;
    CHECK(pr_advance_step(s, PHOTOROD_R(0.4)) == PR_ERR_ARG);
    CHECK(pr_advance_step(0, 1) == PR_ERR_ARG);
    pr_sim_destroy(s);
}

/* Tolerance proportionality: the Fig. 2 scene at n = 8 to 1 s, the
 * midpoint against a fixed-step run of dt = tau/400 (the same n): the
 * largest node error over the run (at every 0.05 s) at rtol 1e-4 at least
 * 10x below that at rtol 1e-2 (BDF2), the steps fewer at the looser tolerance.
 * (The largest over the run, not the error at one instant: with the light
 * half of PHYSICS.md section 17 the error at 0.5 s alone sat in a dip of
 * the rtol 1e-2 run, 3x below its largest.) */
static void tp_nodes_at(pr_sim *s, int c, pr_real *x)
{
    CHECK(pr_advance(s, (pr_real)(0.05 * (c + 1))) == PR_OK);
    pr_nodes(s, x);
}
static void ta_error_follows_rtol(double rho_inf, double e[2])
{
    static const double rtols[2] = {1e-2, 1e-4};
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    static pr_real ref[20][27];
    pr_real x[27];
    long steps[2];
    int err, k, i, c;
    sc.n = 8; sc.dt = PHOTOROD_R(2.5e-4);
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    for (c = 0; c < 20; c++) { /* steps of dt: pr_advance to a float target can leave a sliver */
        for (i = 0; i < 200; i++) CHECK(pr_step(s, sc.dt) == PR_OK);
        pr_nodes(s, ref[c]);
    }
    pr_sim_destroy(s);
    for (k = 0; k < 2; k++) {
        pr_stats st;
        double d = 0;
        sc.rtol = (pr_real)rtols[k]; sc.dt = PHOTOROD_R(1e-3); sc.rho_inf = (pr_real)rho_inf;
        s = pr_sim_create(&sc, &err);
        if (!s) { CHECK(0); return; }
        CHECK(pr_prestress(s) == PR_OK);
        for (c = 0; c < 20; c++) {
            tp_nodes_at(s, c, x);
            for (i = 0; i < 27; i++) d = fabs((double)(x[i] - ref[c][i])) > d ? fabs((double)(x[i] - ref[c][i])) : d;
        }
        pr_get_stats(s, &st);
        e[k] = d; steps[k] = st.total_steps;
        pr_sim_destroy(s);
    }
    printf("  Fig. 2 scene, n = 8, 1 s, rho_inf %.1f: largest node error %.2e m (rtol 1e-2, %ld steps), %.2e m (rtol 1e-4, %ld steps)\n",
           rho_inf, e[0], steps[0], e[1], steps[1]);
    CHECK(steps[0] < steps[1]);
}
/* With rho_inf = 0.5 (a trapezoid-weighted member, as the 1% setting's,
 * PHYSICS.md section 17) the error must fall with rtol too, and be below
 * BDF2's at both tolerances: the steps are the same (they follow the light's
 * share), the error constant smaller. A second-order method's error would
 * fall as rtol^(2/3), 21x here; BDF2 is held to 10x. This member's error at
 * rtol 1e-2 is already several times below BDF2's and falls less steeply
 * (measured about 7x in double, 9x in float), so it is held to 5x: a
 * control that ignored rtol would fail it. */
static void test_adaptive_error_follows_rtol(void)
{
    double bdf2[2] = {1, 1}, half[2] = {1, 1};
    ta_error_follows_rtol(0, bdf2);
    CHECK(bdf2[1] < bdf2[0] / 10);
    ta_error_follows_rtol(0.5, half);
    CHECK(half[1] < half[0] / 5);
    CHECK(half[0] < bdf2[0] && half[1] < bdf2[1]);
}

/* Output times that force slivers (issue 17): the Fig. 2 scene at n = 8,
 * rtol 1e-3, to 0.5 s, reported every 10 ms, once as pr_advance(t) alone
 * and once as pr_advance(t - 1e-5) then pr_advance(t). The 1e-5 s landing
 * step is followed by one hundreds of times longer, which carries its error
 * on amplified through the two-step formula (PHYSICS.md section 17): the
 * largest node error against fixed steps of tau/400, over the 50 reports,
 * must stay within 2x that of the run without slivers (or rtol L, if
 * larger). A landing step converged its multipliers only relative to their
 * size once, and was 15x off. */
static double ts_largest_error(const pr_scene *sc, double sliver, pr_real ref[50][27], long *steps)
{
    pr_sim *s;
    pr_stats st;
    pr_real x[27];
    double d = 0;
    int err, c, i;
    s = pr_sim_create(sc, &err);
    if (!s) { CHECK(0); return 1; }
    CHECK(pr_prestress(s) == PR_OK);
    for (c = 0; c < 50; c++) {
        double t = 0.01 * (c + 1);
        if (sliver > 0) CHECK(pr_advance(s, (pr_real)(t - sliver)) == PR_OK);
        CHECK(pr_advance(s, (pr_real)t) == PR_OK);
        pr_nodes(s, x);
        for (i = 0; i < 27; i++) d = fabs((double)(x[i] - ref[c][i])) > d ? fabs((double)(x[i] - ref[c][i])) : d;
    }
    pr_get_stats(s, &st);
    *steps = st.total_steps;
    pr_sim_destroy(s);
    return d;
}
static void test_adaptive_output_slivers(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    static pr_real ref[50][27];
    double e0, e1;
    long n0, n1;
    int err, c, i;
    sc.n = 8; sc.dt = PHOTOROD_R(2.5e-4);
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    for (c = 0; c < 50; c++) {
        for (i = 0; i < 40; i++) CHECK(pr_step(s, sc.dt) == PR_OK);
        pr_nodes(s, ref[c]);
    }
    pr_sim_destroy(s);
    sc.rtol = PHOTOROD_R(1e-3); sc.dt = PHOTOROD_R(1e-3);
    e0 = ts_largest_error(&sc, 0, ref, &n0);
    e1 = ts_largest_error(&sc, 1e-5, ref, &n1);
    printf("  Fig. 2 scene, n = 8, rtol 1e-3, reports every 10 ms to 0.5 s: largest node error %.2e m (%ld steps), "
           "with 1e-5 s slivers %.2e m (%ld steps); rtol L = %.2e m\n", e0, n0, e1, n1, 1e-3 * (double)sc.L);
    CHECK(e1 <= 2 * (e0 > 1e-3 * (double)sc.L ? e0 : 1e-3 * (double)sc.L));
}

/* A heavily twisted rod (issue 17): 10 turns on L = 0.1 m, D = 0.7 mm, Lb
 * 0.97. The discrete twist torque of a joint, (GJ / l) sin(theta), peaks at
 * theta = 90 deg; the continuation stops when a joint passes 80 deg. At n =
 * 40 the uniform twist alone is 3600 / 40 = 90 deg: it fails at once with
 * the reason, naming an n at least floor(3600 / 80) + 1 = 46; that n
 * succeeds, and its equilibrium is stable (no negative eigenvalue). */
static void test_prestress_heavy_twist_named_limit(void)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    const char *detail = "", *at;
    int err, named = 0;
    pr_scene_set(&sc, "L", "0.1"); pr_scene_set(&sc, "D", "0.7e-3"); pr_scene_set(&sc, "Lb", "0.97");
    pr_scene_set(&sc, "phi", "3600");
    sc.n = 40;
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_ERR_NEWTON);
    pr_last_error(s, &detail);
    printf("  10 turns, n = 40: %s\n", detail);
    CHECK(strstr(detail, "twist per segment above 80 deg") != NULL);
    at = strstr(detail, "use n >= ");
    CHECK(at != NULL);
    if (at) named = atoi(at + strlen("use n >= "));
    CHECK(named >= 46 && named <= 100);
    pr_sim_destroy(s);
    if (named < 46 || named > 100) return;
    sc.n = named; sc.stability = 1;
    s = pr_sim_create(&sc, &err);
    if (!s) { CHECK(0); return; }
    CHECK(pr_prestress(s) == PR_OK);
    {
        pr_stability_opts o;
        pr_stability r;
        memset(&o, 0, sizeof o);
        CHECK(pr_stability_analysis(s, &o, &r, NULL) == PR_OK);
        printf("  10 turns, n = %d (the n named): pre-stressed, lowest eigenvalue %.3e, %d unstable modes\n", named,
               (double)r.sigma, r.unstable_modes);
        CHECK(r.unstable_modes == 0);
    }
    pr_sim_destroy(s);
}

/* ---- periodic orbits by shooting (PHYSICS.md 16.6) ---------------------- */
/* The exact flow over T of x' = A x, A = Q D Q (Q = I - 2 u u^T a reflection,
 * D block diagonal: pairs a_k +- i b_k, then real a_k): its eigenvalues are
 * exp(a_k T) (cos, sin)(b_k T), known in closed form. */
typedef struct to_linear { int S, pairs; double T, a[8], b[8], u[8]; } to_linear;
static void to_reflect(const to_linear *c, double *v)
{
    double d = 0;
    int k;
    for (k = 0; k < c->S; k++) d += c->u[k] * v[k];
    for (k = 0; k < c->S; k++) v[k] -= 2 * d * c->u[k];
}
static int to_linear_flow(void *ctx, const pr_real *in, pr_real *out)
{
    const to_linear *c = (const to_linear *)ctx;
    double v[8], w[8];
    int k;
    for (k = 0; k < c->S; k++) v[k] = (double)in[k];
    to_reflect(c, v);
    for (k = 0; k < c->S; k++) {
        double g = exp(c->a[k] * c->T);
        if (k < 2 * c->pairs) { /* the rotation of the pair (k, k + 1) by b T */
            double cs = cos(c->b[k] * c->T), sn = sin(c->b[k] * c->T);
            w[k] = g * (cs * v[k] - sn * v[k + 1]);
            w[k + 1] = g * (sn * v[k] + cs * v[k + 1]);
            k++;
        } else
            w[k] = g * v[k];
    }
    to_reflect(c, w);
    for (k = 0; k < c->S; k++) out[k] = (pr_real)w[k];
    return PR_OK;
}

/* Arnoldi on a linear flow with a known monodromy gives its multipliers exactly */
static void test_orbit_arnoldi_known_monodromy(void)
{
    to_linear c;
    pr__map_eig w;
    static unsigned char mem[1 << 16];
    double nu = 0;
    int k, j, mm, found = 0;
    c.S = 8; c.pairs = 2; c.T = 0.7;
    c.a[0] = c.a[1] = -0.3; c.b[0] = c.b[1] = 2.0;  /* mu = e^(-0.21) e^(+-1.4 i) */
    c.a[2] = c.a[3] = -2.0; c.b[2] = c.b[3] = 0.5;
    c.a[4] = 0; c.a[5] = 0.8; c.a[6] = -1.0; c.a[7] = -4.0; /* mu = 1 (the scalar x' = 0), e^(0.56), ... */
    for (k = 0; k < 8; k++) { c.u[k] = 1 + 0.3 * k; nu += c.u[k] * c.u[k]; }
    for (k = 0; k < 8; k++) c.u[k] /= sqrt(nu);
    CHECK(pr__map_eig_layout(8, 8, 0, 0) <= sizeof mem);
    pr__map_eig_layout(8, 8, mem, &w);
    pr__lin_start(8, w.V);
    { pr_real n0 = pr__lin_norm(w.V, 8); for (k = 0; k < 8; k++) w.V[k] /= n0; }
    CHECK(pr__map_arnoldi(8, 8, to_linear_flow, &c, &w, &mm) == PR_OK);
    CHECK(mm == 8);
    for (k = 0; k < 8; k++) { /* every exact multiplier is among the Ritz values */
        double g = exp(c.a[k] * c.T), er = g, ei = 0, best = 1e300;
        if (k < 4) { double sg = k % 2 ? -1 : 1; er = g * cos(c.b[k] * c.T); ei = sg * g * sin(c.b[k] * c.T); }
        for (j = 0; j < mm; j++) {
            double d = hypot((double)w.wr[j] - er, (double)w.wi[j] - ei) / g;
            if (d < best) best = d;
        }
        if (best < TOL(1e-12, 2e-5)) found++;
        else printf("  multiplier %d (%.6f %+.6fi): nearest Ritz value off by %.2e relative\n", k, er, ei, best);
    }
    printf("  linear flow, 8 states: %d of 8 multipliers exact (to %.0e relative)\n", found, TOL(1e-12, 2e-5));
    CHECK(found == 8);
}

/* the Fig. 2 whirl at n = 8 run to t_run, then to the next upward crossing of
 * the midpoint's y through the tracker's mean; m holds the tracker */
static pr_sim *to_whirl(double dt, double t_run, pr_motion *m)
{
    pr_scene sc = pr_scene_default();
    pr_sim *s;
    pr_real x[27], yp, level;
    int err, k;
    sc.n = 8; sc.dt = (pr_real)dt;
    s = pr_sim_create(&sc, &err);
    CHECK(s && pr_prestress(s) == PR_OK);
    if (!s) return 0;
    pr_motion_init(m, s, -1, 2);
    while (pr_time(s) < (pr_real)t_run) {
        if (pr_step(s, sc.dt) != PR_OK) { CHECK(0); return s; }
        pr_motion_update(m, s, NULL);
    }
    level = m->y_mean_sum / m->y_mean_t;
    pr_nodes(s, x);
    yp = x[13];
    for (k = 0; k < 100000; k++) {
        CHECK(pr_step(s, sc.dt) == PR_OK);
        pr_nodes(s, x);
        if (yp < level && x[13] >= level) break;
        yp = x[13];
    }
    return s;
}

/* A small whirl's orbit converges; its period is the long run's (to the one
 * backward-Euler step per period that starts the map: (omega dt)^2,
 * PHYSICS.md 16.6); its trivial multiplier is 1 to the same order, along the
 * flow; the others are inside the unit circle; the sim is left on the orbit. */
static void test_orbit_small_whirl(void)
{
    const double dt = 2e-3;
    pr_motion m;
    pr_motion_result mr;
    pr_orbit_opts op;
    pr_orbit r;
    pr_real re[6], im[6], x0[27], x1[27];
    pr_sim *s = to_whirl(dt, 12, &m);
    double om, bound, d = 0;
    void *work;
    size_t wb;
    int i;
    if (!s) return;
    pr_motion_get(&m, &mr);
    CHECK(mr.motion == PR_MOTION_WHIRLING && mr.periods >= 10);
    memset(&op, 0, sizeof op);
    op.period = 1 / mr.frequency;
    op.multipliers = 6;
    wb = pr_orbit_work_size(s, &op);
    work = malloc(wb);
    CHECK(work && pr_periodic_orbit(s, &op, work, wb, &r, re, im, 0) == PR_OK);
    om = 2 * M_PI * (double)r.frequency;
    bound = om * dt * om * dt;
    printf("  Fig. 2, n = 8, dt = 2 ms: orbit %.9f Hz, tracker %.9f Hz (%.2e relative, bound (omega dt)^2 = %.1e); "
           "%d Newton, %d GMRES, %d flows\n", (double)r.frequency, (double)mr.frequency,
           (double)(r.frequency / mr.frequency - 1), bound, r.iterations, r.gmres, r.flows);
    printf("  trivial multiplier %.7f %+.1ei (along the flow: %.5f), largest other |mu| %.5f\n", (double)r.trivial_re,
           (double)r.trivial_im, (double)r.trivial_align, (double)r.largest);
    CHECK_REL(r.frequency, mr.frequency, bound + TOL(1e-12, 2e-3));
    CHECK(fabs((double)r.trivial_re - 1) < bound + TOL(1e-6, 3e-2) && r.trivial_im == 0);
    CHECK(r.trivial_align > TOL(0.999, 0.98));
    CHECK(r.count == 6 && r.largest < 1);
    for (i = 0; i < 6; i++) CHECK(hypot((double)re[i], (double)im[i]) <= (double)r.largest * (1 + 1e-6));
    CHECK(r.residual < TOL(1e-9, 3e-3));
    /* left on the orbit: one period later the nodes are back */
    pr_nodes(s, x0);
    CHECK(pr_advance(s, pr_time(s) + r.period) == PR_OK);
    pr_nodes(s, x1);
    for (i = 0; i < 27; i++) d = fmax(d, fabs((double)x1[i] - (double)x0[i]));
    printf("  one period from the returned state: nodes back to %.2e m (L = %.0e m)\n", d, (double)s->sc.L);
    CHECK(d < TOL(1e-9, 2e-4) * (double)s->sc.L);
    free(work);
    pr_sim_destroy(s);
}

/* refusals and bad arguments are errors that leave the state as it was */
static void test_orbit_errors_keep_the_state(void)
{
    pr_scene sc = pr_scene_default();
    pr_orbit_opts op;
    pr_orbit r;
    pr_real x0[27], x1[27];
    pr_sim *s;
    void *work;
    size_t wb;
    int err, i, same = 1;
    sc.n = 8;
    s = pr_sim_create(&sc, &err);
    CHECK(s && pr_prestress(s) == PR_OK);
    if (!s) return;
    for (i = 0; i < 50; i++) CHECK(pr_step(s, s->sc.dt) == PR_OK);
    memset(&op, 0, sizeof op);
    op.period = PHOTOROD_R(0.5);
    wb = pr_orbit_work_size(s, &op);
    work = malloc(wb);
    pr_nodes(s, x0);
    CHECK(pr_periodic_orbit(s, &op, work, wb - 17, &r, 0, 0, 0) == PR_ERR_MEMORY);
    CHECK(pr_periodic_orbit(s, &op, 0, wb, &r, 0, 0, 0) == PR_ERR_ARG);
    CHECK(pr_periodic_orbit(0, &op, work, wb, &r, 0, 0, 0) == PR_ERR_ARG);
    op.period = s->sc.dt;
    CHECK(pr_periodic_orbit(s, &op, work, wb, &r, 0, 0, 0) == PR_ERR_ARG);
    op.period = PHOTOROD_R(0.5); op.multipliers = 30;
    CHECK(pr_periodic_orbit(s, &op, work, wb, &r, 0, 0, 0) == PR_ERR_ARG);
    op.multipliers = 0; op.max_iter = 1; /* one Newton step from off the orbit: not converged */
    CHECK(pr_periodic_orbit(s, &op, work, wb, &r, 0, 0, 0) == PR_ERR_NEWTON);
    op.max_iter = 0;
    s->sc.pulse_period = PHOTOROD_R(0.1);
    CHECK(pr_periodic_orbit(s, &op, work, wb, &r, 0, 0, 0) == PR_ERR_SCENE);
    s->sc.pulse_period = 0; s->sc.stepper = PR_STEPPER_TRAPEZOID;
    CHECK(pr_periodic_orbit(s, &op, work, wb, &r, 0, 0, 0) == PR_ERR_SCENE);
    s->sc.stepper = PR_STEPPER_BDF2; s->sc.free = 1;
    CHECK(pr_periodic_orbit(s, &op, work, wb, &r, 0, 0, 0) == PR_ERR_SCENE);
    s->sc.free = 0;
    pr_nodes(s, x1);
    for (i = 0; i < 27; i++) same &= x0[i] == x1[i];
    CHECK(same);
    free(work);
    pr_sim_destroy(s);
}

static const tu_test tu_tests[] = {
    T(test_quat_hamilton_convention), T(test_quat_exp_log_roundtrip), T(test_quat_many_updates),
    T(test_quat_curvature_second_order),
    T(test_band_random_small), T(test_band_random_large), T(test_band_scaled), T(test_band_kkt), T(test_band_threshold_pivot), T(test_band_extents), T(test_chart_back_cache),
    T(test_band_multi_rhs), T(test_band_singular_zero_column), T(test_band_singular_equal_rows),
    T(test_band_singular_kkt), T(test_band_singular_misc), T(test_band_hand), T(test_band_bad_args),
    T(test_band_add_outside),
    T(test_section_geometry_circle), T(test_section_geometry_rect), T(test_section_gamma_circle),
    T(test_section_gamma_rect), T(test_section_quad_polynomials), T(test_section_quad_moments),
    T(test_section_intensity_signs), T(test_section_args),
    T(test_rod_jacobian_matches_finite_differences), T(test_rod_jacobian_of_each_term), T(test_rod_gravity_cantilever_sags), T(test_rod_euler_load_clamped_pinned), T(test_rod_step_work_is_bounded), T(test_rod_time_is_exact), T(test_motion_needs_data_and_a_sane_threshold),
    T(test_rod_euler_load_clamped_clamped),
    T(test_rod_straight_twist_torque), T(test_rod_cantilever_frequencies),
    T(test_rod_energy_conserved_trapezoid), T(test_rod_energy_never_rises_with_dissipation),
    T(test_rod_constraints_hold), T(test_rod_convergence_order_space), T(test_rod_convergence_order_time),
    T(test_rod_rotation_invariance), T(test_rod_water_steps_at_1ms), T(test_rod_failed_step_restores_state), T(test_rod_substep_walk_matches_recursion),
    T(test_photo_straight_rod_relaxes_to_gamma_lambda), T(test_photo_axial_light_and_darkness_change_nothing),
    T(test_photo_time_profile_and_spot), T(test_photo_pulse_phase_of_many_periods), T(test_photo_full_linear_matches_reduced), T(test_photo_fig2_whirls),
    T(test_photo_mirror_light_mirrors_the_whirl), T(test_photo_planar_flaps_while_planar_then_whirls),
    T(test_photo_perpendicular_light_is_stationary_but_unstable), T(test_photo_frequency_rises_with_intensity),
    T(test_photo_low_intensity_still_whirls), T(test_photo_fig4_frequency_rises_with_twist_and_buckling),
    T(test_section_square_whirls_uniformly), T(test_section_rect_flaps_while_it_whirls), T(test_photo_splitting_order),
    T(test_prop_rigid_translation_drag), T(test_prop_whirling_fiber_pushes_along_x), T(test_prop_planar_spikes_one_sign),
    T(test_prop_thrust_grows_with_intensity_and_frequency),
    T(test_extremes_finite_or_clean_error), T(test_extremes_fuzz_scene_and_dt), T(test_extremes_bad_struct_fields),
    T(test_model_switches_agree_in_their_regime), T(test_model_drag_off_and_light_off_in_their_regime),
    T(test_api_scene_set), T(test_api_parse_number_exact), T(test_api_key_bounds_in_precision), T(test_api_values_representable), T(test_api_sim_size_overflow_checked), T(test_api_advance_and_run), T(test_api_sim_init_in_caller_memory), T(test_rod_moving_clamp_translates_rigidly),
    T(test_eig_matches_dense), T(test_eig_euler_crossing), T(test_eig_buckled_equilibrium_positive),
    T(test_eig_flapping_negative_at_each_snap), T(test_eig_whirling_positive_without_the_turn),
    T(test_eig_hessian_is_geodesic_second_derivative), T(test_eig_leaves_state_and_errors),
    T(test_flow_divergence_free), T(test_flow_far_field), T(test_flow_wall_no_slip), T(test_flow_sphere_resistance),
    T(test_flow_line_is_the_limit_of_points), T(test_flow_rft_consistency), T(test_flow_args),
    T(test_light_schedule_values_and_errors), T(test_light_schedule_constant_is_the_plain_key),
    T(test_free_force_and_torque_zero), T(test_free_rigid_mobility), T(test_free_large_bead_recovers_clamped),
    T(test_free_rotated_scene_rotates_the_trail), T(test_free_reversed_light_reverses_the_swimmer),
    T(test_free_turning_schedule_turns_the_heading), T(test_free_errors_and_failed_step),
    T(test_motion_turning_through_slow_spots_is_not_rest),
    T(test_dyn_coupled_jacobian_matches_finite_differences), T(test_dyn_straight_rod_steady_state_closed_form),
    T(test_dyn_photostationary_converges), T(test_dyn_eigenvalues_match_dense), T(test_dyn_cantilever_modes_closed_form),
    T(test_dyn_psi1_90_growth_matches_time_domain), T(test_dyn_args_and_state_kept),
    T(test_dyn_full_model_steady_state_matches_reduced), T(test_dyn_turn_drift_symmetries),
    T(test_dyn_slow_eigenvalue_is_the_drift_slope), T(test_dyn_arclength_passes_the_fold), T(test_dyn_continue_in_a_scene_key), T(test_dyn_continue_key_refusals),
    T(test_dyn_modes_satisfy_the_pencil),
    T(test_adaptive_estimator_order), T(test_adaptive_light_quadratic_order), T(test_adaptive_jacobian_reuse), T(test_adaptive_rejects_at_a_sharp_event), T(test_adaptive_error_leaves_state),
    T(test_adaptive_error_follows_rtol), T(test_adaptive_output_slivers), T(test_prestress_heavy_twist_named_limit),
    T(test_orbit_arnoldi_known_monodromy), T(test_orbit_small_whirl), T(test_orbit_errors_keep_the_state),
};

/* `--quick` (make check) runs only these: a few fast tests of every area, about
 * 3 s of the 38 s the whole double suite takes on this project's 2-core machine
 * (seconds per test in the comments). Each entry must name a test of tu_tests;
 * an unknown name counts as a failure. */
static const char *const tu_quick[] = {
    "test_quat_hamilton_convention", "test_quat_exp_log_roundtrip",            /* 0.02 0.02 */
    "test_quat_curvature_second_order",                                        /* 0.02 */
    "test_band_random_small", "test_band_kkt", "test_band_singular_kkt",       /* 0.02 0.34 0.03 */
    "test_band_bad_args",                                                      /* 0.01 */
    "test_section_gamma_circle", "test_section_gamma_rect",                    /* 0.01 0.01 */
    "test_section_quad_moments", "test_section_args",                          /* 0.02 0.02 */
    "test_api_scene_set", "test_api_sim_init_in_caller_memory",                /* 0.01 0.02 */
    "test_extremes_bad_struct_fields", "test_extremes_fuzz_scene_and_dt",      /* 0.01 0.08 */
    "test_rod_jacobian_matches_finite_differences",                            /* 0.02 */
    "test_rod_euler_load_clamped_clamped", "test_rod_straight_twist_torque",   /* 0.02 0.02 */
    "test_rod_water_steps_at_1ms", "test_rod_constraints_hold",                /* 0.08 0.07 */
    "test_rod_failed_step_restores_state", "test_rod_cantilever_frequencies",  /* 0.02 0.40 */
    "test_photo_straight_rod_relaxes_to_gamma_lambda",                         /* 0.11 */
    "test_photo_axial_light_and_darkness_change_nothing",                      /* 0.04 */
    "test_photo_time_profile_and_spot",                                        /* 0.02 */
    "test_prop_rigid_translation_drag",                                        /* 0.01 */
    "test_photo_fig2_whirls",                                                  /* 1.50 */
    "test_eig_matches_dense", "test_eig_euler_crossing",                       /* 0.06 0.01 */
    "test_eig_leaves_state_and_errors",                                        /* 0.03 */
    "test_rod_jacobian_of_each_term", "test_rod_gravity_cantilever_sags",      /* 0.03 0.07 */
    "test_rod_euler_load_clamped_pinned", "test_api_advance_and_run",          /* 0.05 0.02 */
    "test_api_values_representable", "test_api_sim_size_overflow_checked",     /* 0.02 0.01 */
    "test_photo_pulse_phase_of_many_periods", "test_rod_time_is_exact",        /* 0.01 0.15 */
    "test_rod_step_work_is_bounded", "test_motion_needs_data_and_a_sane_threshold", /* 0.30 0.03 */
    "test_flow_wall_no_slip", "test_flow_args",                                /* 0.2 0.2 */
    "test_light_schedule_values_and_errors", "test_free_errors_and_failed_step", /* 0.01 0.03 */
    "test_dyn_photostationary_converges", "test_dyn_eigenvalues_match_dense",  /* 0.01 0.05 */
    NULL
};

/* test_photorod [--quick] [NAME]: the tests whose name contains NAME (all
 * without it), of the quick list only with --quick */
int main(int argc, char **argv)
{
    const int count = (int)(sizeof tu_tests / sizeof tu_tests[0]);
    const char *filter = NULL;
    int i, k, quick = 0, passed = 0, failed = 0;
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else filter = argv[i];
    }
    printf("photorod %s tests, pr_real = %s%s\n", PHOTOROD_VERSION, TU_IS_FLOAT ? "float" : "double",
           quick ? ", quick subset" : "");
    for (k = 0; quick && tu_quick[k]; k++) {
        for (i = 0; i < count && strcmp(tu_quick[k], tu_tests[i].name); i++) {}
        if (i == count) { failed++; printf("FAIL %s (in tu_quick, but no such test)\n", tu_quick[k]); }
    }
    for (i = 0; i < count; i++) {
        if (filter && !strstr(tu_tests[i].name, filter)) continue;
        for (k = 0; quick && tu_quick[k] && strcmp(tu_quick[k], tu_tests[i].name); k++) {}
        if (quick && !tu_quick[k]) continue;
        tu_checks_failed = 0;
        tu_tests[i].fn();
        if (tu_checks_failed) { failed++; printf("FAIL %s\n", tu_tests[i].name); }
        else { passed++; printf("ok   %s\n", tu_tests[i].name); }
        fflush(stdout);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
