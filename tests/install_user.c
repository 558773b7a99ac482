/* make test-install: a program built against an installed photorod through
 * pkg-config only (`cc install_user.c $(pkg-config --cflags --libs photorod)`,
 * outside the source tree). Prints the header's version; exit status 0 if a
 * few steps of the default scene run. */
#define PHOTOROD_IMPLEMENTATION
#include <photorod.h>
#include <stdio.h>

int main(void)
{
    pr_scene sc = pr_scene_default();
    int err, k;
    pr_sim *sim;
    if (pr_scene_set(&sc, "n", "8") != PR_OK) return 1;
    sim = pr_sim_create(&sc, &err);
    if (!sim || pr_prestress(sim) != PR_OK) return 1;
    for (k = 0; k < 5; k++)
        if ((err = pr_step(sim, sc.dt)) != PR_OK) { puts(pr_error_string(err)); return 1; }
    printf("%s\n", PHOTOROD_VERSION);
    pr_sim_destroy(sim);
    return 0;
}
