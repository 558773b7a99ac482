/* ---- banded linear solver: implementation --------------------------------
 * (to be pasted inside the PHOTOROD_IMPLEMENTATION block, after the math
 * macros)
 *
 * Gaussian elimination with partial pivoting on band storage, the unblocked
 * algorithm of LAPACK's dgbtf2 followed by dgbtrs.  With kv = kl + ku,
 * A(i,j) sits at ab[kv + i - j + j*ldab]: column j of the matrix is a
 * contiguous slice of column j of ab, and the diagonal is band row kv.
 *
 * Why ldab = 2 kl + ku + 1 and not kl + ku + 1: when step j exchanges row j
 * with row j + p (p <= kl), row j inherits the entries of row j + p, which
 * reach column j + p + ku.  So U can have up to kl + ku super-diagonals and
 * the extra kl rows on top hold them.
 *
 * Cost: about 2 n kl (kl + ku) flops for the factorization and
 * 2 n (2 kl + ku) per right-hand side for the solve, i.e. linear in n.
 */
#include <limits.h> /* INT_MAX, for pr_band_ldab */

static int pr__band_imin(int a, int b) { return a < b ? a : b; }
static int pr__band_imax(int a, int b) { return a > b ? a : b; }

/* x is finite iff x - x is exactly 0: inf - inf and NaN - NaN are NaN.
 * (Avoids isfinite(), whose float/double selection is a macro dance, and
 * needs no <float.h> limits.  Not valid under -ffast-math.) */
static int pr__band_finite(pr_real x) { return x - x == PHOTOROD_R(0.0); }

/* Start of column j of the band storage.  size_t arithmetic so that
 * j * ldab cannot overflow an int for big problems. */
static pr_real *pr__band_col(pr_real *ab, int ldab, int j)
{
    return ab + (size_t)j * (size_t)ldab;
}

static const pr_real *pr__band_ccol(const pr_real *ab, int ldab, int j)
{
    return ab + (size_t)j * (size_t)ldab;
}

/* The shape checks shared by every entry point.  2 kl + ku + 1 is formed in
 * long long so that absurd kl, ku cannot overflow; once it is known to be
 * <= ldab (an int), kl + ku and every band offset below fit in an int. */
static int pr__band_shape_ok(int n, int kl, int ku, int ldab)
{
    return n >= 1 && kl >= 0 && ku >= 0 &&
           (long long)ldab >= 2LL * kl + ku + 1;
}

PHOTOROD_DEF int pr_band_ldab(int kl, int ku)
{
    long long need;
    if (kl < 0 || ku < 0) return PR_ERR_ARG;
    need = 2LL * kl + ku + 1;
    return need > INT_MAX ? PR_ERR_ARG : (int)need;
}

PHOTOROD_DEF int pr_band_add(pr_real *ab, int ldab, int n, int kl, int ku,
                             int i, int j, pr_real v)
{
    if (ab == NULL || !pr__band_shape_ok(n, kl, ku, ldab)) return PR_ERR_ARG;
    if (i < 0 || j < 0 || i >= n || j >= n) return PR_ERR_ARG;
    if (i - j > kl || j - i > ku) return PR_ERR_ARG;
    pr__band_col(ab, ldab, j)[kl + ku + i - j] += v;
    return PR_OK;
}

/* ---- factorization helpers ---- */

/* max |A(i,j)| over the entries that exist (not over the workspace or the
 * unused corners, which may hold garbage).  Returns -1 if an entry is inf or
 * NaN: such a matrix has no meaningful solution. */
static pr_real pr__band_maxabs(int n, int kl, int ku, const pr_real *ab,
                               int ldab)
{
    int kv = kl + ku, i, j;
    pr_real m = PHOTOROD_R(0.0);
    for (j = 0; j < n; j++) {
        const pr_real *col = pr__band_ccol(ab, ldab, j);
        int i1 = j + pr__band_imin(kl, n - 1 - j);
        for (i = pr__band_imax(0, j - ku); i <= i1; i++) {
            pr_real a = PHOTOROD_FABS(col[kv + i - j]);
            if (!pr__band_finite(a)) return PHOTOROD_R(-1.0);
            if (a > m) m = a;
        }
    }
    return m;
}

/* The fill-in rows 0..kl-1 start as zeros: they are U's super-diagonals
 * ku+1..ku+kl, which are zero in A and only become nonzero through swaps. */
static void pr__band_clear_fill(int n, int kl, pr_real *ab, int ldab)
{
    int i, j;
    for (j = 0; j < n; j++) {
        pr_real *col = pr__band_col(ab, ldab, j);
        for (i = 0; i < kl; i++) col[i] = PHOTOROD_R(0.0);
    }
}

/* Offset p in 0..km of the largest |x[p]| (first one on ties, as LAPACK's
 * idamax).  Choosing the largest candidate keeps every multiplier <= 1 in
 * magnitude, which is what makes elimination stable without symmetry or
 * definiteness: a zero on the diagonal is simply never chosen. */
static int pr__band_pivot(const pr_real *x, int km)
{
    int p = 0, r;
    pr_real best = PHOTOROD_FABS(x[0]);
    for (r = 1; r <= km; r++) {
        pr_real a = PHOTOROD_FABS(x[r]);
        if (a > best) {
            best = a;
            p = r;
        }
    }
    return p;
}

/* Exchange rows j and j + p in columns j..ju.  Columns left of j hold only
 * multipliers, which LAPACK (and pr_band_solve) keep in the order they were
 * made, so they are not swapped. */
static void pr__band_swap_rows(pr_real *ab, int ldab, int kv, int j, int p,
                               int ju)
{
    int c;
    for (c = j; c <= ju; c++) {
        pr_real *col = pr__band_col(ab, ldab, c);
        pr_real t = col[kv + j - c];
        col[kv + j - c] = col[kv + j + p - c];
        col[kv + j + p - c] = t;
    }
}

/* One elimination step below pivot (j,j): the multipliers
 * l_r = A(j+r,j) / A(j,j), r = 1..km, overwrite the entries they annihilate,
 * then rows j+1..j+km of columns j+1..ju lose l_r times row j.  Column by
 * column, so the inner loop runs over contiguous memory. */
static void pr__band_eliminate(pr_real *ab, int ldab, int kv, int j, int km,
                               int ju)
{
    pr_real *cj = pr__band_col(ab, ldab, j);
    pr_real piv = cj[kv];
    int c, r;
    for (r = 1; r <= km; r++) cj[kv + r] /= piv;
    for (c = j + 1; c <= ju; c++) {
        pr_real *cc = pr__band_col(ab, ldab, c);
        pr_real u = cc[kv + j - c]; /* U(j,c) */
        if (u == PHOTOROD_R(0.0)) continue; /* common in sparse KKT bands */
        for (r = 1; r <= km; r++) cc[kv + j + r - c] -= cj[kv + r] * u;
    }
}

PHOTOROD_DEF int pr_band_factor(int n, int kl, int ku, pr_real *ab, int ldab,
                                int *ipiv)
{
    if (kl < 0 || ku < 0 || kl > 1000000 || ku > 1000000)
        return pr_band_factor_tol(n, kl, ku, ab, ldab, ipiv, PHOTOROD_R(0));
    return pr_band_factor_tol(n, kl, ku, ab, ldab, ipiv, PHOTOROD_R(kl + ku + 1) * PHOTOROD_EPS);
}

PHOTOROD_DEF int pr_band_factor_tol(int n, int kl, int ku, pr_real *ab, int ldab,
                                    int *ipiv, pr_real rel_tol)
{
    int kv, j, ju = 0;
    pr_real amax, tiny;
    if (ab == NULL || ipiv == NULL || !pr__band_shape_ok(n, kl, ku, ldab))
        return PR_ERR_ARG;
    kv = kl + ku; /* only now known not to overflow */
    amax = pr__band_maxabs(n, kl, ku, ab, ldab);
    if (amax < PHOTOROD_R(0.0)) return PR_ERR_SINGULAR; /* inf or NaN in A */
    if (!(rel_tol >= PHOTOROD_R(0.0)) || !pr__band_finite(rel_tol)) return PR_ERR_ARG;
    tiny = rel_tol * amax;
    pr__band_clear_fill(n, kl, ab, ldab);
    for (j = 0; j < n; j++) {
        /* candidates: rows j..j+km of column j (the band ends km below) */
        int km = pr__band_imin(kl, n - 1 - j);
        pr_real *cj = pr__band_col(ab, ldab, j);
        int p = pr__band_pivot(cj + kv, km);
        pr_real apiv = PHOTOROD_FABS(cj[kv + p]);
        ipiv[j] = j + p;
        /* written as !(a > tiny) so that a NaN pivot also fails */
        if (!(apiv > tiny) || !pr__band_finite(apiv)) return PR_ERR_SINGULAR;
        /* ju = last column any U row so far reaches; row j now ends at
         * j + p + ku (capped at n-1; the sum is formed so it cannot
         * overflow) */
        ju = pr__band_imax(ju, j + pr__band_imin(ku + p, n - 1 - j));
        if (p != 0) pr__band_swap_rows(ab, ldab, kv, j, p, ju);
        pr__band_eliminate(ab, ldab, kv, j, km, ju);
    }
    return PR_OK;
}

/* ---- solve helpers ---- */

/* Reject factors that cannot have come from pr_band_factor for this shape,
 * before b is touched: an out-of-range ipiv would make the solve write out
 * of bounds, a zero diagonal would divide by zero. */
static int pr__band_check_factors(int n, int kl, int ku, const pr_real *ab,
                                  int ldab, const int *ipiv)
{
    int j;
    for (j = 0; j < n; j++) {
        pr_real d = pr__band_ccol(ab, ldab, j)[kl + ku];
        if (ipiv[j] < j || ipiv[j] > n - 1 || ipiv[j] - j > kl)
            return PR_ERR_ARG;
        if (d == PHOTOROD_R(0.0) || !pr__band_finite(d))
            return PR_ERR_SINGULAR;
    }
    return PR_OK;
}

/* x := L^{-1} P x, replaying the row exchanges and eliminations of the
 * factorization in the same order on the right-hand side. */
static void pr__band_forward(int n, int kl, int ku, const pr_real *ab,
                             int ldab, const int *ipiv, pr_real *x)
{
    int kv = kl + ku, j, r;
    for (j = 0; j < n - 1; j++) {
        const pr_real *cj = pr__band_ccol(ab, ldab, j);
        int km = pr__band_imin(kl, n - 1 - j), p = ipiv[j];
        pr_real t = x[p];
        x[p] = x[j];
        x[j] = t;
        if (t == PHOTOROD_R(0.0)) continue;
        for (r = 1; r <= km; r++) x[j + r] -= cj[kv + r] * t;
    }
}

/* x := U^{-1} x, back substitution by columns: once x[j] is known its
 * multiple of column j of U (rows j-kv..j-1) is removed from the rows above,
 * which again walks contiguous memory. */
static void pr__band_backward(int n, int kl, int ku, const pr_real *ab,
                              int ldab, pr_real *x)
{
    int kv = kl + ku, i, j;
    for (j = n - 1; j >= 0; j--) {
        const pr_real *cj = pr__band_ccol(ab, ldab, j);
        pr_real t = x[j] / cj[kv];
        x[j] = t;
        if (t == PHOTOROD_R(0.0)) continue;
        for (i = pr__band_imax(0, j - kv); i < j; i++) x[i] -= cj[kv + i - j] * t;
    }
}

PHOTOROD_DEF int pr_band_solve(int n, int kl, int ku, const pr_real *ab,
                               int ldab, const int *ipiv, pr_real *b, int ldb,
                               int nrhs)
{
    int k, rc;
    if (ab == NULL || ipiv == NULL || b == NULL ||
        !pr__band_shape_ok(n, kl, ku, ldab) || ldb < n || nrhs < 0)
        return PR_ERR_ARG;
    rc = pr__band_check_factors(n, kl, ku, ab, ldab, ipiv);
    if (rc != PR_OK) return rc;
    /* each column of B is an independent right-hand side; solving one
     * contiguous vector at a time keeps the inner loops stride-1 */
    for (k = 0; k < nrhs; k++) {
        pr_real *x = b + (size_t)k * (size_t)ldb;
        pr__band_forward(n, kl, ku, ab, ldab, ipiv, x);
        pr__band_backward(n, kl, ku, ab, ldab, x);
    }
    return PR_OK;
}
