/* SPDX-License-Identifier: MIT OR Unlicense */
/* main.c - the seed's Fig. 2 scene on a Cortex-M4F (QEMU's mps2-an386), in
 * float, from a static buffer, printing through semihosting.
 *
 * The scene is the default one (Lb 0.9, phi 60 deg, 300 W/m^2, psi1 30 deg,
 * psi2 20 deg, a circular fiber D 15 um, L 15 mm in water), set through the
 * text keys so the parser is in the image too, at n = MCU_N segments (16 by
 * default). It is pre-stressed, then advanced by 1 s of simulated time
 * (1000 steps of 1 ms) with the reduced light model, by MCU_FULL_STEPS
 * steps with the full light model (the cis fraction over the section), and
 * by 5 steps with the full model on a square section of side D at n 4
 * (whose quadrature is the largest setup frame).
 *
 * Output: key=value lines. A real number is printed twice: in decimal, and
 * exactly as an integer times a power of two (x_exact=M*2^E), which
 * tests/test_mcu.sh compares against the host build of this same file.
 * On the Cortex-M4F also:
 *   stack_setup, stack_step   the peak stack [bytes] below the phase's
 *                frame: the stack is painted with a pattern before setup and
 *                again before the steps, and the lowest word that changed is
 *                found afterwards (library frames, libm and the SysTick
 *                interrupt included)
 *   ticks_steps  SysTick ticks over the steps: under QEMU's -icount shift=0
 *                the virtual clock advances 1 ns per instruction and the
 *                SysTick runs on it; calibration_insns / calibration_ticks
 *                (a loop of a known number of instructions) converts ticks
 *                to instructions
 * Built for the host (cc -DPHOTOROD_REAL=float main.c -lm) it prints the same
 * numbers through stdio, without the stack and instruction counts.
 *
 *   make test-mcu     builds both, runs this under qemu-system-arm, compares */
#define PHOTOROD_IMPLEMENTATION
#include "../../photorod.h"
#include <stdint.h>

#ifndef MCU_N
#define MCU_N 16 /* [-] segments */
#endif
#ifndef MCU_FULL_STEPS
#define MCU_FULL_STEPS 50 /* [-] steps of the full light model (its cost per step) */
#endif
#define MCU_BUF_BYTES (128 * 1024) /* [bytes] the static buffer the sims live in */
#define MCU_TEXT2(x) #x
#define MCU_TEXT(x) MCU_TEXT2(x) /* MCU_N as the text pr_scene_set takes */

/* ---- the platform: output, exit, instruction clock, stack paint --------- */
#if defined(__arm__)
static int semihost(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
void pr_mcu_semihost_puts(const char *s) { semihost(0x04, s); } /* SYS_WRITE0 */
void pr_mcu_semihost_exit(int ok)                              /* SYS_EXIT */
{
    semihost(0x18, (const void *)(uintptr_t)(ok ? 0x20026u : 0x20024u)); /* ApplicationExit / RunTimeError */
    for (;;) {}
}
static void put(const char *s) { pr_mcu_semihost_puts(s); }

/* SysTick on the processor clock, 24 bits, an interrupt per wrap */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
static volatile uint32_t systick_wraps;
void pr_mcu_systick(void) { systick_wraps++; }
static void clock_start(void)
{
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 7u; /* processor clock, interrupt, enable */
    while (SYST_CVR == 0) {} /* the first reload */
}
static uint64_t clock_ticks(void)
{
    uint32_t w, v;
    do { w = systick_wraps; v = SYST_CVR; } while (w != systick_wraps);
    return (uint64_t)w * 0x1000000u + (0xFFFFFFu - v);
}
/* a loop of exactly 2 count instructions (subs, bne) */
static void known_loop(uint32_t count)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(count) : : "cc");
}

extern uint32_t pr_mcu_stack_bottom[], pr_mcu_stack_top[];
#define PAINT 0x5A5AA5A5u
static uintptr_t stack_pointer(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}
/* fill the stack below this frame (less a margin) with the pattern */
__attribute__((noinline)) static void stack_paint(void)
{
    volatile uint32_t *p = pr_mcu_stack_bottom, *end = (volatile uint32_t *)(stack_pointer() - 64);
    while (p < end) *p++ = PAINT;
}
/* bytes used below ref since the last paint */
static long stack_used(uintptr_t ref)
{
    const uint32_t *p = pr_mcu_stack_bottom;
    while (*p == PAINT) p++;
    return (long)(ref - (uintptr_t)p);
}
#define MCU_HAVE_COUNTERS 1
#else
#include <stdio.h>
static void put(const char *s) { fputs(s, stdout); }
#define MCU_HAVE_COUNTERS 0
#endif

/* ---- output without printf (no float-to-double promotion) --------------- */
static void put_int(const char *key, long long v)
{
    char buf[24], *p = buf + sizeof buf;
    unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
    *--p = '\0';
    do { *--p = (char)('0' + (int)(u % 10)); u /= 10; } while (u);
    if (v < 0) *--p = '-';
    if (key) { put(key); put("="); }
    put(p);
    if (key) put("\n");
}

/* v = M 2^E exactly (M a 24-bit integer), and in decimal to 7 digits */
static void put_real(const char *key, float v)
{
    uint32_t b;
    long long m;
    int e;
    memcpy(&b, &v, sizeof b);
    e = (int)((b >> 23) & 0xFF);
    m = (long long)(b & 0x7FFFFFu);
    if (e == 0) e = 1; else m |= 0x800000;
    e -= 150;
    if (b >> 31) m = -m;
    put(key); put("=");
    {   /* decimal: sign, then d.dddddd e+XX by scaling in float */
        float a = v < 0 ? -v : v;
        int x10 = 0, i;
        long digits;
        if (v < 0) put("-");
        if (a != 0) {
            while (a >= 10.0f) { a /= 10.0f; x10++; }
            while (a < 1.0f) { a *= 10.0f; x10--; }
        }
        digits = (long)(a * 1e6f + 0.5f);
        if (digits >= 10000000) { digits /= 10; x10++; }
        {
            char d[8];
            for (i = 6; i >= 0; i--) { d[i] = (char)('0' + digits % 10); digits /= 10; }
            d[7] = '\0';
            { char c[2] = {d[0], '\0'}; put(c); }
            put("."); put(d + 1); put("e"); put_int(0, x10);
        }
    }
    put("\n");
    put(key); put("_exact="); put_int(0, m); put("*2^"); put_int(0, e); put("\n");
}

/* ---- the simulation ------------------------------------------------------- */
static uint64_t sim_memory[MCU_BUF_BYTES / sizeof(uint64_t)]; /* the sims live here */
static pr_real nodes[3 * (MCU_N + 1)];

/* the Fig. 2 scene as text (what a configuration file would hold) */
static const char *const fig2[][2] = {
    {"Lb", "0.9"}, {"phi", "60"}, {"intensity", "300"}, {"psi1", "30"}, {"psi2", "20"},
    {"D", "15e-6"}, {"L", "0.015"}, {"dt", "1e-3"}, {"mu", "1.0e-3"}, {"tau", "0.1"},
};

static int scene(pr_scene *sc, const char *light_model, const char *section, const char *n, const char *quad,
                 const char *bead)
{
    int i;
    *sc = pr_scene_default();
    for (i = 0; i < (int)(sizeof fig2 / sizeof fig2[0]); i++)
        if (pr_scene_set(sc, fig2[i][0], fig2[i][1]) != PR_OK) return 0;
    /* bead: the free swimmer's bead radius as text, NULL for the clamped scene */
    if (bead && (pr_scene_set(sc, "free", "1") != PR_OK || pr_scene_set(sc, "bead_radius", bead) != PR_OK)) return 0;
    return pr_scene_set(sc, "n", n) == PR_OK && sc->n <= MCU_N /* the nodes array holds MCU_N + 1 */ &&
           pr_scene_set(sc, "light_model", light_model) == PR_OK && pr_scene_set(sc, "section", section) == PR_OK &&
           pr_scene_set(sc, "quad_skin", quad) == PR_OK && pr_scene_set(sc, "quad_core", quad) == PR_OK;
}

/* one phase: set up (scene, init, pre-stress), then advance by steps of dt */
static int phase(const char *name, const char *light_model, const char *section, const char *n, const char *quad,
                 const char *bead, int steps)
{
    pr_scene sc;
    pr_sim *sim;
    int err = PR_OK, ok;
    size_t bytes;
#if MCU_HAVE_COUNTERS
    uintptr_t ref = stack_pointer();
    uint64_t t0, t1;
    stack_paint();
#endif
    put("phase="); put(name); put("\n");
    if (!scene(&sc, light_model, section, n, quad, bead)) { put("error=scene\n"); return 0; }
    bytes = pr_sim_size(&sc);
    put_int("pr_sim_size", (long long)bytes);
    sim = pr_sim_init(sim_memory, sizeof sim_memory, &sc, &err);
    if (!sim) { put("error="); put(pr_error_string(err)); put("\n"); return 0; }
    err = pr_prestress(sim);
    if (err != PR_OK) { put("error="); put(pr_error_string(err)); put("\n"); return 0; }
#if MCU_HAVE_COUNTERS
    put_int("stack_setup", stack_used(ref));
    stack_paint();
    t0 = clock_ticks();
#endif
    err = pr_advance(sim, (pr_real)steps * sc.dt);
#if MCU_HAVE_COUNTERS
    t1 = clock_ticks();
    put_int("stack_step", stack_used(ref));
    put_int("ticks_steps", (long long)(t1 - t0));
#endif
    ok = err == PR_OK;
    if (!ok) { put("error="); put(pr_error_string(err)); put("\n"); }
    put_int("steps", steps);
    put_real("t", pr_time(sim));
    pr_nodes(sim, nodes);
    put_real("mid_x", nodes[3 * (sc.n / 2)]);
    put_real("mid_y", nodes[3 * (sc.n / 2) + 1]);
    put_real("mid_z", nodes[3 * (sc.n / 2) + 2]);
    return ok;
}

#ifdef MCU_RATE_KEY
/* bench/bench_mcu_rate.sh: with MCU_RATE_KEY and MCU_RATE_VALUE (e.g. "rtol",
 * "3e-3"; or "dt", "0.01") main runs only this: the Fig. 2 scene at n = MCU_N
 * with that key (and the stepper's rho_inf MCU_RATE_RHO, if defined),
 * pre-stressed, then 1 s of simulated time by pr_advance */
static int rate_phase(void)
{
    pr_scene sc;
    pr_sim *sim;
    pr_stats st;
    int err = PR_OK;
#if MCU_HAVE_COUNTERS
    uint64_t t0, t1;
#endif
    put("phase=rate\n");
    if (!scene(&sc, "reduced", "circle", MCU_TEXT(MCU_N), "6", 0) ||
        pr_scene_set(&sc, MCU_RATE_KEY, MCU_RATE_VALUE) != PR_OK) { put("error=scene\n"); return 0; }
#ifdef MCU_RATE_RHO
    if (pr_scene_set(&sc, "rho_inf", MCU_RATE_RHO) != PR_OK) { put("error=scene\n"); return 0; }
#endif
    sim = pr_sim_init(sim_memory, sizeof sim_memory, &sc, &err);
    if (!sim || pr_prestress(sim) != PR_OK) { put("error=setup\n"); return 0; }
#if MCU_HAVE_COUNTERS
    t0 = clock_ticks();
#endif
    err = pr_advance(sim, (pr_real)1);
#if MCU_HAVE_COUNTERS
    t1 = clock_ticks();
    put_int("ticks_steps", (long long)(t1 - t0));
#endif
    pr_get_stats(sim, &st);
    put_int("steps", st.total_steps);
    put_int("newton", st.total_newton);
    put_real("t", pr_time(sim));
    return err == PR_OK;
}
#endif

int main(void)
{
    pr_scene sc = pr_scene_default();
    int ok;
    /* the sizes for the README: n = 16 and 32, reduced and full light model */
    pr_scene_set(&sc, "n", "16");
    put_int("pr_sim_size_n16_reduced", (long long)pr_sim_size(&sc));
    pr_scene_set(&sc, "n", "32");
    put_int("pr_sim_size_n32_reduced", (long long)pr_sim_size(&sc));
    pr_scene_set(&sc, "light_model", "full");
    put_int("pr_sim_size_n32_full", (long long)pr_sim_size(&sc));
    pr_scene_set(&sc, "n", "16");
    put_int("pr_sim_size_n16_full", (long long)pr_sim_size(&sc));
    put_int("buffer_bytes", (long long)sizeof sim_memory);
#if MCU_HAVE_COUNTERS
    {
        uint64_t c0, c1;
        clock_start();
        c0 = clock_ticks();
        known_loop(1000000);
        c1 = clock_ticks();
        put_int("calibration_insns", 2000000);
        put_int("calibration_ticks", (long long)(c1 - c0));
    }
#endif
#ifdef MCU_RATE_KEY
    ok = rate_phase();
    put(ok ? "result=ok\n" : "result=FAILED\n");
    return ok ? 0 : 1;
#endif
    ok = phase("reduced", "reduced", "circle", MCU_TEXT(MCU_N), "6", 0, 1000);
    ok = phase("full", "full", "circle", MCU_TEXT(MCU_N), "6", 0, MCU_FULL_STEPS) && ok;
    /* the free swimmer (issue 15): its bordered step is the deepest path */
    ok = phase("free", "reduced", "circle", MCU_TEXT(MCU_N), "6", "20e-6", 100) && ok;
    /* the full light model on a square section (side = D): the rectangle's
     * quadrature is the largest setup frame; n 4 and 2 Gauss points per
     * panel keep its block small (at n 16 with the default 6 it is 527 KB) */
    ok = phase("full_square", "full", "square", "4", "2", 0, 5) && ok;
    put(ok ? "result=ok\n" : "result=FAILED\n");
    return ok ? 0 : 1;
}
