// make test-link: a C++ program that only includes photorod.h, linked with the
// implementation compiled as C (tests/link_impl.c). It links only if the
// header's extern "C" block gives the C++ declarations the C names; then a
// few calls must give sensible results. Exit status 0 on success.
#include "../photorod.h"
#include <cmath>
#include <cstdio>

static int failures = 0;
#define LINK_CHECK(cond)                                                             \
    do {                                                                             \
        if (!(cond)) {                                                               \
            std::printf("%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);     \
            failures++;                                                              \
        }                                                                            \
    } while (0)

static const int n = 16;  // segments
static pr_real xyz0[3 * (n + 1)], xyz[3 * (n + 1)];

// distance [m] between node a of p and node b of q
static double distance(const pr_real *p, int a, const pr_real *q, int b)
{
    double dx = q[3 * b] - p[3 * a], dy = q[3 * b + 1] - p[3 * a + 1], dz = q[3 * b + 2] - p[3 * a + 2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

int main()
{
    pr_scene sc = pr_scene_default();
    LINK_CHECK(pr_scene_set(&sc, "n", "16") == PR_OK && sc.n == n);
    LINK_CHECK(pr_scene_set(&sc, "Lb", "0.95") == PR_OK);
    LINK_CHECK(pr_scene_set(&sc, "no_such_key", "1") == PR_ERR_KEY);
    LINK_CHECK(pr_scene_set(&sc, "Lb", "banana") == PR_ERR_VALUE && sc.Lb == (pr_real)0.95);

    int err = PR_OK;
    pr_sim *sim = pr_sim_create(&sc, &err);
    if (!sim) {
        std::printf("pr_sim_create: %s\n", pr_error_string(err));
        return 1;
    }
    LINK_CHECK(pr_segments(sim) == n);
    LINK_CHECK(pr_prestress(sim) == PR_OK);
    LINK_CHECK(pr_nodes(sim, xyz0) == PR_OK);
    const double L = (double)sc.L, h = L / n;
    // buckled to end-to-end distance Lb L, the rod bulging off the X axis
    LINK_CHECK(std::fabs(distance(xyz0, 0, xyz0, n) - 0.95 * L) < 1e-6 * L);
    LINK_CHECK(std::fabs((double)xyz0[3 * (n / 2) + 1]) > 0.05 * L);

    int k;
    for (k = 0; k < 20 && (err = pr_step(sim, sc.dt)) == PR_OK; k++) {}
    LINK_CHECK(err == PR_OK && k == 20);
    LINK_CHECK(std::fabs((double)pr_time(sim) - 20 * (double)sc.dt) < 1e-9);
    LINK_CHECK(pr_nodes(sim, xyz) == PR_OK);
    double moved = 0, worst_h = 0;
    for (k = 0; k <= n; k++) {
        moved = std::fmax(moved, distance(xyz0, k, xyz, k));
        if (k < n) worst_h = std::fmax(worst_h, std::fabs(distance(xyz, k, xyz, k + 1) - h) / h);
    }
    LINK_CHECK(moved > 1e-9 * L);  // the light moved the rod
    LINK_CHECK(moved < 0.1 * L);   // but not far in 20 ms
    LINK_CHECK(worst_h < 1e-9);    // inextensible
    LINK_CHECK(distance(xyz0, 0, xyz, 0) < 1e-12 * L && distance(xyz0, n, xyz, n) < 1e-12 * L);  // clamped ends
    LINK_CHECK(pr_nodes(sim, 0) == PR_ERR_ARG);
    pr_sim_destroy(sim);

    std::printf("C++ program linked with the C-compiled implementation: %s\n", failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
