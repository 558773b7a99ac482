/* ---- banded linear solver: declarations ----------------------------------
 * (to be pasted into the declaration part of photorod.h, after the error
 * enum)
 *
 * LU factorization with partial pivoting of a general n x n band matrix with
 * kl sub-diagonals and ku super-diagonals, in the layout of LAPACK's
 * dgbtrf/dgbtrs, so that data can be exchanged with LAPACK directly:
 *
 *   column-major band storage with ldab >= 2 kl + ku + 1 rows;
 *   A(i,j) (0-based) lives at  ab[(kl + ku + i - j) + j * ldab]
 *   for max(0, j - ku) <= i <= min(n - 1, j + kl).
 *
 * The top kl rows of every column are workspace: row swaps during pivoting
 * push U up to kl further super-diagonals ("fill-in"), and they land there.
 * You do not have to clear them; pr_band_factor does.  Storage slots that do
 * not correspond to a matrix entry (corners, extra rows when ldab is larger)
 * are never read, so they may hold anything.
 *
 * Typical use:
 *   int ldab = pr_band_ldab(kl, ku);         // ab: ldab * n reals, zeroed
 *   pr_band_add(ab, ldab, n, kl, ku, i, j, v); ...   // assemble
 *   if (pr_band_factor(n, kl, ku, ab, ldab, ipiv) == PR_OK)
 *       pr_band_solve(n, kl, ku, ab, ldab, ipiv, b, n, 1);
 *
 * Partial pivoting makes this work for indefinite matrices too, e.g. the
 * saddle-point (KKT) systems [[K, G^T], [G, 0]] of constrained rods, whose
 * zero diagonal block would stop an elimination without row exchanges.
 */

/* Rows of band storage needed for pr_band_factor: 2 kl + ku + 1.
 * Returns PR_ERR_ARG (negative) if kl < 0, ku < 0 or the result would not
 * fit in an int. */
PHOTOROD_DEF int pr_band_ldab(int kl, int ku);

/* A(i,j) += v in band storage (0-based i, j).
 * Returns PR_ERR_ARG, leaving ab untouched, if (i,j) is outside the matrix
 * or outside the band (i - j > kl or j - i > ku; the fill-in workspace rows
 * are not part of the band), if ab is NULL, or if n < 1, kl < 0, ku < 0 or
 * ldab < 2 kl + ku + 1. */
PHOTOROD_DEF int pr_band_add(pr_real *ab, int ldab, int n, int kl, int ku,
                             int i, int j, pr_real v);

/* LU-factor A in place: P A = L U with unit lower L (kl multipliers per
 * column, stored below the diagonal) and upper U of bandwidth kl + ku (stored
 * on and above the diagonal, including the fill-in rows).  ipiv[j] (0-based)
 * is the row exchanged with row j at step j, j <= ipiv[j] <= min(j + kl, n-1).
 *
 * Returns
 *   PR_OK            success; ab and ipiv are ready for pr_band_solve.
 *   PR_ERR_ARG       n < 1, kl < 0, ku < 0, ldab < 2 kl + ku + 1, or a NULL
 *                    pointer; nothing is touched.
 *   PR_ERR_SINGULAR  A has a non-finite entry, or some pivot is zero, not
 *                    finite, or |pivot| <= (kl + ku + 1) * eps * max|A(i,j)|
 *                    (eps = PHOTOROD_EPS, the working precision's epsilon).
 *                    The matrix is singular to working precision (or is so
 *                    badly scaled/conditioned, cond(A) beyond ~1/(kl+ku+1)/eps,
 *                    that no digit of a solution could be trusted).  ab and
 *                    ipiv are then partly overwritten and must not be used.
 * Why this threshold: rounding A to working precision and eliminating with
 * at most kl + 1 rounded operations per entry changes each entry by about
 * (kl + ku + 1) eps max|A|, so a pivot that small is indistinguishable from
 * an exact zero (exactly singular matrices give such pivots after rounding).
 * A pivot is never smaller than sigma_min(A) / ||L|| with ||L|| a small
 * multiple of kl + 1, so well-conditioned matrices stay far above it; the
 * threshold is relative, so scaling A by any power of ten changes nothing. */
PHOTOROD_DEF int pr_band_factor(int n, int kl, int ku, pr_real *ab, int ldab,
                                int *ipiv);

/* pr_band_factor with the caller's threshold: a pivot with
 * |pivot| <= rel_tol * max|A| (or not finite) is PR_ERR_SINGULAR. rel_tol = 0
 * flags only exact zeros. For badly scaled matrices, where a legitimate pivot
 * (a Schur complement of a stiff block, say) can be far below
 * (kl + ku + 1) eps max|A|, the caller knows better than the default; the
 * rod solver uses 0 and lets Newton judge its steps. PR_ERR_ARG for a
 * negative or non-finite rel_tol. */
PHOTOROD_DEF int pr_band_factor_tol(int n, int kl, int ku, pr_real *ab, int ldab,
                                    int *ipiv, pr_real rel_tol);

/* Solve A X = B using the factors from a successful pr_band_factor.  B has
 * nrhs columns stored column-major with leading dimension ldb >= n and is
 * overwritten by X.  nrhs == 0 is allowed and does nothing.
 * Returns
 *   PR_OK            success.
 *   PR_ERR_ARG       n < 1, kl < 0, ku < 0, ldab too small, ldb < n,
 *                    nrhs < 0, a NULL pointer, or an ipiv entry outside
 *                    [j, min(j + kl, n - 1)] (not factors of this shape).
 *   PR_ERR_SINGULAR  a zero or non-finite diagonal of U (the factorization
 *                    had failed).
 * On an error b is left untouched. */
PHOTOROD_DEF int pr_band_solve(int n, int kl, int ku, const pr_real *ab,
                               int ldab, const int *ipiv, pr_real *b, int ldb,
                               int nrhs);
