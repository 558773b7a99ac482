/* Benchmark of the banded LU solver: time of pr_band_factor + pr_band_solve
 * (one right-hand side) for n = 500, 1000, ..., 64000 with kl = ku = 12, and
 * the least-squares exponent p of time ~ n^p (expected: 1, the cost is
 * O(n kl (kl + ku))).
 *
 *   cc -std=c99 -O2 bench/bench_band.c -lm -o bench_band && ./bench_band
 *   (-DPHOTOROD_REAL=float for single precision)
 *
 * The factorization overwrites the matrix, so each repeat restores it with
 * memcpy first; the copy is not timed.  Repeats continue until the timed
 * total is >= 50 ms, and the mean per repeat is reported. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime under -std=c99 */
#define PHOTOROD_IMPLEMENTATION
#include "../photorod.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BB_KL 12
#define BB_KU 12
#define BB_MIN_SECONDS 0.05

static double bb_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* small deterministic PRNG (splitmix64), uniform in [-1, 1) */
static double bb_unif(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* Row i of a diagonally dominant matrix B of bandwidths (kl-1, ku-1) placed
 * as row t of A.  Swapping neighbouring rows (t = i +- 1) keeps A inside
 * (kl, ku) but puts the large entries beside the diagonal, so partial
 * pivoting has to exchange rows as it would on a real indefinite system,
 * while A stays well conditioned (never flagged singular). */
static void bb_row(pr_real *ab, int ldab, int n, int i, int t,
                   unsigned long long *s)
{
    int j;
    double off = 0.0;
    for (j = i - (BB_KL - 1); j <= i + (BB_KU - 1); j++) {
        double v;
        if (j == i || j < 0 || j >= n) continue;
        v = bb_unif(s);
        off += fabs(v);
        pr_band_add(ab, ldab, n, BB_KL, BB_KU, t, j, (pr_real)v);
    }
    pr_band_add(ab, ldab, n, BB_KL, BB_KU, t, i, (pr_real)(1.0 + off));
}

static void bb_matrix(pr_real *ab, int ldab, int n)
{
    unsigned long long s = 12345u;
    int i;
    memset(ab, 0, (size_t)ldab * (size_t)n * sizeof(pr_real));
    for (i = 0; i + 1 < n; i += 2) {
        int sw = bb_unif(&s) < 0.0;
        bb_row(ab, ldab, n, i, i + sw, &s);
        bb_row(ab, ldab, n, i + 1, i + 1 - sw, &s);
    }
    if (n % 2) bb_row(ab, ldab, n, n - 1, n - 1, &s);
}

/* ||A x - b||_inf / (||A||_inf ||x||_inf), b = all ones */
static double bb_relres(const pr_real *ab, int ldab, int n, const pr_real *x)
{
    int i, j, kv = BB_KL + BB_KU;
    double rmax = 0.0, amax = 0.0, xmax = 0.0;
    for (i = 0; i < n; i++) {
        double r = -1.0, a = 0.0;
        for (j = i - BB_KL; j <= i + BB_KU; j++) {
            double v;
            if (j < 0 || j >= n) continue;
            v = (double)ab[(size_t)(kv + i - j) + (size_t)j * (size_t)ldab];
            r += v * (double)x[j];
            a += fabs(v);
        }
        if (fabs(r) > rmax) rmax = fabs(r);
        if (a > amax) amax = a;
        if (fabs((double)x[i]) > xmax) xmax = fabs((double)x[i]);
    }
    return rmax / (amax * xmax);
}

/* mean seconds of factor + solve; *res gets the last solve's residual */
static double bb_time(int n, double *res, int *reps)
{
    int ldab = pr_band_ldab(BB_KL, BB_KU), i, k = 0;
    size_t len = (size_t)ldab * (size_t)n;
    pr_real *a0 = (pr_real *)malloc(len * sizeof(pr_real));
    pr_real *ab = (pr_real *)malloc(len * sizeof(pr_real));
    pr_real *x = (pr_real *)malloc((size_t)n * sizeof(pr_real));
    int *ipiv = (int *)malloc((size_t)n * sizeof(int));
    double total = 0.0;
    if (!a0 || !ab || !x || !ipiv) {
        fprintf(stderr, "out of memory at n = %d\n", n);
        exit(1);
    }
    bb_matrix(a0, ldab, n);
    while (total < BB_MIN_SECONDS || k < 3) {
        double t0;
        memcpy(ab, a0, len * sizeof(pr_real));
        for (i = 0; i < n; i++) x[i] = PHOTOROD_R(1.0);
        t0 = bb_now();
        if (pr_band_factor(n, BB_KL, BB_KU, ab, ldab, ipiv) != PR_OK ||
            pr_band_solve(n, BB_KL, BB_KU, ab, ldab, ipiv, x, n, 1) != PR_OK) {
            fprintf(stderr, "solver failed at n = %d\n", n);
            exit(1);
        }
        total += bb_now() - t0;
        k++;
    }
    *res = bb_relres(a0, ldab, n, x);
    *reps = k;
    free(a0);
    free(ab);
    free(x);
    free(ipiv);
    return total / k;
}

int main(void)
{
    double lx[16], ly[16], sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, slope;
    int m = 0, n, k;
    printf("banded LU factor + solve, kl = ku = %d, precision %s\n", BB_KL,
           sizeof(pr_real) == sizeof(float) ? "float" : "double");
    printf("%8s %12s %14s %6s %12s\n", "n", "seconds", "ns/unknown", "reps",
           "rel.resid");
    for (n = 500; n <= 64000; n *= 2) {
        double res, t;
        int reps;
        t = bb_time(n, &res, &reps);
        printf("%8d %12.6f %14.1f %6d %12.2e\n", n, t, 1e9 * t / n, reps, res);
        lx[m] = log((double)n);
        ly[m] = log(t);
        m++;
    }
    for (k = 0; k < m; k++) {
        sx += lx[k];
        sy += ly[k];
        sxx += lx[k] * lx[k];
        sxy += lx[k] * ly[k];
    }
    slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    printf("least-squares fit: time ~ n^%.3f\n", slope);
    return 0;
}
