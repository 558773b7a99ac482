/* bench/bench.h - what every benchmark program shares: the library, the C
 * headers they use, and a monotonic clock. Include it first. */
#ifndef PHOTOROD_BENCH_H
#define PHOTOROD_BENCH_H
#define _POSIX_C_SOURCE 200809L /* clock_gettime under -std=c99 */
#define PHOTOROD_IMPLEMENTATION
#include "../photorod.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* [s] a monotonic wall clock */
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* a sim of scene sc, pre-stressed; a bench cannot go on without it (inline:
 * no warning in the benches that do not use it) */
static inline pr_sim *bench_prestressed(pr_scene sc)
{
    int err;
    pr_sim *s = pr_sim_create(&sc, &err);
    if (!s || pr_prestress(s) != PR_OK) { printf("setup failed\n"); exit(1); }
    return s;
}
#endif
