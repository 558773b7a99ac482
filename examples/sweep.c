/* SPDX-License-Identifier: MIT OR Unlicense */
/* sweep.c - one scene over a grid of one or two parameters: a summary row per point.
 *
 *   ./build/sweep --sweep intensity=100:300:3 --t_end 4                 CSV on stdout
 *   ./build/sweep --sweep intensity=25:500:20 --sweep psi1=0:180:13 \
 *                 --out f.csv --svg f.svg --plot frequency_hz
 *
 * The base scene is the seed's Fig. 3A (Lb 0.95, phi 120 deg, psi1 30 deg,
 * psi2 0 deg, 200 W/m^2, t_end 6 s), changed by any --KEY VALUE scene flag.
 * Each --sweep KEY=START:STOP:COUNT (at most two) gives COUNT values evenly
 * spaced from START to STOP inclusive, in the units pr_scene_set takes (SI,
 * angles in degrees); --sweep KEY=V1,V2,... gives the listed values (the
 * seed's twists 0,15,30,45,60,120,180, say). With two keys the points are the grid, the first key
 * varying slowest; point p = i1 * COUNT2 + i2.
 *
 * Per point: a copy of the base scene with the point's values set by
 * pr_scene_set, pr_sim_create, pr_prestress, steps of dt to t_end with the
 * motion tracker fed the propulsive force (transient --t_transient, default
 * t_end / 3 of that point's scene). A value the scene rejects, or a failure
 * during the run, makes that point's row report the error in `status` (its
 * measured columns empty) and the sweep goes on.
 *
 * CSV columns: point, the swept keys, motion, frequency_hz,
 * frequency_spread_hz, periods, whirl_turns, mean_Fx_N, mean_Fy_N, mean_Fz_N
 * (the propulsive force averaged over the whole periods measured),
 * bulge_radius_min_m, bulge_radius_max_m (the extremes after the transient of
 * the largest node distance from X, the fiber's radius), radius_swing
 * ((max - min) / max of it: above 0.1 the tracker calls a turning motion
 * coupled flapping-whirling), bulge_x_min_m, bulge_x_max_m (where along X
 * the farthest node travels), steps, newton_iters (pre-stress and run), status.
 * With --rtol > 0 the error control picks the steps and dt is the interval
 * at which the point is sampled (steps counts samples).
 * With --orbit 1, before status: orbit_period_s and orbit_largest_mu (the
 * periodic orbit computed from t_end by shooting, pr_periodic_orbit, and its
 * largest non-trivial Floquet multiplier's modulus; above 1: unstable) and
 * orbit_status (ok, none when the run found no periodic motion, or
 * "failed CODE" with the PR_ERR_ code); their cells are empty when there is no orbit.
 *
 * Parallel and sharded runs give the same bytes as a serial one:
 *   - built with OpenMP (make OPENMP=1) the points run in parallel; results
 *     are kept per point and written in point order afterwards;
 *   - --shard I/N runs the contiguous block of points [I*P/N, (I+1)*P/N) and
 *     writes the header line only for I = 0, so the outputs of shards
 *     0 .. N-1 concatenated in that order ARE the serial CSV:
 *         for i in 0 1 2 3; do ./build/sweep ... --shard $i/4 --out part$i.csv; done
 *         cat part0.csv part1.csv part2.csv part3.csv > all.csv
 *     (e.g. a Slurm array: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT).
 *
 * stdout carries the CSV only (unless --out FILE); progress goes to stderr.
 * Exit status: 0 done (even if some points failed), 2 bad input (also a
 * point needing more than EX_MAX_STEPS = 1e9 steps of dt to reach t_end, or
 * a --t_transient after a point's t_end: found before any point runs), 3 an
 * output file or stdout could not be written. */
#include "common.h"
#include <unistd.h> /* isatty */
#ifdef _OPENMP
#include <omp.h>
#endif

#define MAX_SWEEP_KEYS 2
#define MAX_POINTS 10000000L

#define MAX_LIST 256

typedef struct sweep_key {
    const char *name;        /* a pr_scene_set key */
    double start, stop;      /* in pr_scene_set units */
    int count;               /* >= 1 */
    int listed;              /* values from a list V1,V2,... rather than a range */
    const char *text[MAX_LIST]; /* the listed values as given (numbers or words: section=square,rect) */
    double list[MAX_LIST];   /* their numbers (the list index for a word) */
} sweep_key;

typedef struct point_result {
    double value[MAX_SWEEP_KEYS]; /* the swept keys' values (a listed word: its index) */
    int index[MAX_SWEEP_KEYS];    /* their indices along each key */
    int rc;                       /* PR_OK or the error */
    const char *bad;              /* the scene field pr_scene_check named, or NULL */
    int motion, periods;
    double frequency, spread, turns, F[3], rb_min, rb_max, xb_min, xb_max;
    long steps, newton_iters;
    double orbit_period, orbit_mu; /* --orbit 1: the periodic orbit's period, its largest non-trivial |mu| (NaN: none) */
    int orbit_rc;                  /* PR_OK, the orbit's error, or 1: no periodic motion to start from */
} point_result;

static int sweep_orbit = 0; /* --orbit 1: the orbit columns (PHYSICS.md 16.6) */

/* the summary columns --plot may name */
static const char *const plot_columns[] = {"frequency_hz", "frequency_spread_hz", "periods", "whirl_turns",
                                           "mean_Fx_N", "mean_Fy_N", "mean_Fz_N", "bulge_radius_min_m",
                                           "bulge_radius_max_m", "radius_swing", "bulge_x_min_m",
                                           "bulge_x_max_m", "steps", "newton_iters", "orbit_period_s",
                                           "orbit_largest_mu", NULL};

static double column_value(const point_result *r, int col)
{
    if (r->rc != PR_OK) return NAN;
    switch (col) {
    case 0: return r->frequency;
    case 1: return r->spread;
    case 2: return (double)r->periods;
    case 3: return r->turns;
    case 4: return r->F[0];
    case 5: return r->F[1];
    case 6: return r->F[2];
    case 7: return r->rb_min;
    case 8: return r->rb_max;
    case 9: return r->rb_max > 0 ? (r->rb_max - r->rb_min) / r->rb_max : NAN;
    case 10: return r->xb_min;
    case 11: return r->xb_max;
    case 12: return (double)r->steps;
    case 13: return (double)r->newton_iters;
    case 14: return sweep_orbit ? r->orbit_period : NAN;
    default: return sweep_orbit ? r->orbit_mu : NAN;
    }
}

/* The value of point i of key k: START + (STOP - START) i / (COUNT - 1), STOP exactly at the end. */
static double key_value(const sweep_key *k, int i)
{
    if (k->listed) return k->list[i];
    if (k->count <= 1) return k->start;
    if (i == k->count - 1) return k->stop;
    if (!(k->stop - k->start - (k->stop - k->start) == 0)) { /* STOP - START overflows (1e308:-1e308) */
        double f = (double)i / (double)(k->count - 1);
        return k->start * (1 - f) + k->stop * f;
    }
    return k->start + (k->stop - k->start) * (double)i / (double)(k->count - 1);
}

/* Parse a finite real number filling all of text; 0 if malformed. */
static int parse_real(const char *text, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(text, &end);
    return end != text && *end == '\0' && errno != ERANGE && *v - *v == 0;
}

/* Parse a non-negative decimal integer filling all of text; 0 if malformed. */
static int parse_count(const char *text, long *v)
{
    char *end;
    if (*text < '0' || *text > '9') return 0;
    errno = 0;
    *v = strtol(text, &end, 10);
    return end != text && *end == '\0' && errno != ERANGE;
}

/* --sweep KEY=START:STOP:COUNT or KEY=V1,V2,... into *k (text is kept: it points into argv, which we modify in place). */
static void parse_sweep(char *text, sweep_key *k, const pr_scene *base)
{
    char *eq = strchr(text, '='), *c1, *c2;
    long count;
    pr_scene probe = *base;
    if (!eq || eq == text) ex_die(2, "--sweep %s: expected KEY=START:STOP:COUNT or KEY=V1,V2,...", text);
    *eq = '\0';
    k->name = text;
    if (pr_scene_set(&probe, text, eq + 1) == PR_ERR_KEY) /* the key, before its values */
        ex_die(2, "--sweep %s: %s (try --help)", text, pr_error_string(PR_ERR_KEY));
    if (!strchr(eq + 1, ':')) { /* a list (one value is a list of one) */
        char *v = eq + 1, *comma;
        k->listed = 1;
        k->count = 0;
        for (;;) {
            comma = strchr(v, ',');
            if (comma) *comma = '\0';
            if (k->count >= MAX_LIST) ex_die(2, "--sweep %s: at most %d listed values", text, MAX_LIST);
            probe = *base;
            if (!*v || strchr(v, '"') || pr_scene_set(&probe, text, v) != PR_OK)
                ex_die(2, "--sweep %s: '%s' is not a value of %s", text, v, text);
            k->text[k->count] = v;
            if (!parse_real(v, &k->list[k->count])) k->list[k->count] = k->count;
            k->count++;
            if (!comma) break;
            v = comma + 1;
        }
        return;
    }
    c1 = strchr(eq + 1, ':');
    c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2 || strchr(c2 + 1, ':')) ex_die(2, "--sweep %s=%s: expected KEY=START:STOP:COUNT", text, eq + 1);
    *c1 = '\0'; *c2 = '\0';
    if (!parse_real(eq + 1, &k->start) || !parse_real(c1 + 1, &k->stop))
        ex_die(2, "--sweep %s: START and STOP must be numbers ('%s', '%s')", text, eq + 1, c1 + 1);
    if (!parse_count(c2 + 1, &count) || count < 1 || count > MAX_POINTS)
        ex_die(2, "--sweep %s: COUNT must be an integer from 1 to %ld ('%s')", text, MAX_POINTS, c2 + 1);
    if (count == 1 && k->start != k->stop) ex_die(2, "--sweep %s: COUNT 1 needs START = STOP", text);
    k->count = (int)count;
}

/* --shard I/N with 0 <= I < N. */
static void parse_shard(const char *text, long *I, long *N)
{
    char buf[64], *slash;
    if (strlen(text) >= sizeof buf) ex_die(2, "--shard %s: expected I/N", text);
    strcpy(buf, text);
    slash = strchr(buf, '/');
    if (!slash) ex_die(2, "--shard %s: expected I/N (0 <= I < N)", text);
    *slash = '\0';
    if (!parse_count(buf, I) || !parse_count(slash + 1, N) || *N < 1 || *I >= *N || *N > MAX_POINTS)
        ex_die(2, "--shard %s: expected I/N with 0 <= I < N", text);
}

/* The scene of point p: its values set on a copy of base into *sc; r (zeroed) gets the values
 * and indices, and for a value the scene rejects the error (r->rc, r->bad). PR_OK or the error. */
static int point_scene(const pr_scene *base, const sweep_key *keys, int nkeys, long p, pr_scene *sc,
                       point_result *r)
{
    long idx[MAX_SWEEP_KEYS], rest = p;
    int k, rc;
    const char *bad;
    char text[64];

    *sc = *base;
    for (k = nkeys - 1; k >= 0; k--) { idx[k] = rest % keys[k].count; rest /= keys[k].count; }
    memset(r, 0, sizeof *r);
    for (k = 0; k < nkeys; k++) {
        r->index[k] = (int)idx[k];
        r->value[k] = key_value(&keys[k], (int)idx[k]);
    }
    for (k = 0; k < nkeys; k++) {
        if (keys[k].listed) rc = pr_scene_set(sc, keys[k].name, keys[k].text[idx[k]]);
        else {
            snprintf(text, sizeof text, "%.17g", r->value[k]);
            rc = pr_scene_set(sc, keys[k].name, text);
        }
        if (rc != PR_OK) return r->rc = rc;
    }
    if ((rc = pr_scene_check(sc, &bad)) != PR_OK) { r->bad = bad; return r->rc = rc; }
    return PR_OK;
}

/* Before the run: every point of p0 .. p1-1 whose scene is valid must reach its t_end in at most
 * EX_MAX_STEPS steps of dt and, if --t_transient was given, not end before it; else exit 2 naming
 * the point (rather than overflow a step count, or run a point that measures nothing). */
static void check_points(const pr_scene *base, const sweep_key *keys, int nkeys, long p0, long p1,
                         double t_transient)
{
    pr_scene sc;
    point_result r;
    long p;
    for (p = p0; p < p1; p++) {
        double t_end, dt;
        if (point_scene(base, keys, nkeys, p, &sc, &r) != PR_OK) continue; /* an error row */
        t_end = (double)sc.t_end; dt = (double)sc.dt;
        if (ex_count(t_end / dt) < 0)
            ex_die(2, "--t_end %g / --dt %g (point %ld): %.10g steps, more than the limit of %g steps", t_end, dt, p,
                   t_end / dt, EX_MAX_STEPS);
        if (t_transient > t_end)
            ex_die(2, "--t_transient %g: after --t_end %g (point %ld), nothing would be measured", t_transient,
                   t_end, p);
    }
}

/* --orbit 1: from the end of the run, on to the next upward crossing of the midpoint's y through
 * the tracker's mean, then the periodic orbit from there (pr_periodic_orbit, 4 multipliers) */
static void point_orbit(pr_sim *sim, const pr_motion *m, const pr_motion_result *res, point_result *r)
{
    pr_orbit_opts op;
    pr_orbit o;
    pr_real re[4], im[4], *x;
    void *work;
    size_t wb;
    int n = pr_segments(sim), k, rc = PR_OK;
    double level, y, yp, dt = (double)pr_sim_scene(sim)->dt;
    r->orbit_period = r->orbit_mu = NAN;
    r->orbit_rc = 1;
    /* a swept rtol > 0: dt is the sampling interval, not a step of the orbit's map */
    if (pr_sim_scene(sim)->rtol > 0) { r->orbit_rc = PR_ERR_ARG; return; }
    if (!(res->frequency > 0) || res->motion == PR_MOTION_STATIONARY || res->motion == PR_MOTION_UNKNOWN ||
        !(m->y_mean_t > 0))
        return;
    level = (double)(m->y_mean_sum / m->y_mean_t);
    x = ex_alloc(3 * (size_t)(n + 1), sizeof(pr_real));
    pr_nodes(sim, x);
    yp = (double)x[3 * (n / 2) + 1];
    for (k = 0; rc == PR_OK; k++) {
        if ((double)k * dt > 10 / (double)res->frequency) { free(x); return; } /* no crossing */
        rc = pr_step(sim, pr_sim_scene(sim)->dt);
        pr_nodes(sim, x);
        y = (double)x[3 * (n / 2) + 1];
        if (yp < level && y >= level) break;
        yp = y;
    }
    free(x);
    if (rc != PR_OK) { r->orbit_rc = rc; return; }
    memset(&op, 0, sizeof op);
    op.period = 1 / res->frequency;
    op.multipliers = 4;
    wb = pr_orbit_work_size(sim, &op);
    work = ex_alloc(wb, 1);
    r->orbit_rc = pr_periodic_orbit(sim, &op, work, wb, &o, re, im, 0);
    if (r->orbit_rc == PR_OK) { r->orbit_period = (double)o.period; r->orbit_mu = (double)o.largest; }
    free(work);
}

/* Run one point: set its values on a copy of base, pre-stress, step to t_end with the tracker. */
static void run_point(const pr_scene *base, const sweep_key *keys, int nkeys, long p, double t_transient,
                      point_result *r)
{
    pr_scene sc;
    pr_sim *sim;
    pr_motion m;
    pr_motion_result res;
    pr_stats st;
    pr_vec3 F;
    long step, nsteps;
    int rc;

    if (point_scene(base, keys, nkeys, p, &sc, r) != PR_OK) return;
    nsteps = ex_count((double)sc.t_end / (double)sc.dt); /* check_points made sure it is <= EX_MAX_STEPS */
    if (nsteps < 0) { r->rc = PR_ERR_VALUE; r->bad = "t_end / dt: too many steps"; return; }
    if (nsteps < 1) nsteps = 1;
    r->steps = nsteps;
    if (t_transient < 0) t_transient = (double)sc.t_end / 3;

    sim = pr_sim_create(&sc, &rc);
    if (!sim || rc != PR_OK) { r->rc = rc != PR_OK ? rc : PR_ERR_MEMORY; pr_sim_destroy(sim); return; }
    if (rc == PR_OK) rc = pr_prestress(sim);
    if (rc == PR_OK) rc = pr_motion_init(&m, sim, -1, (pr_real)t_transient);
    for (step = 0; rc == PR_OK && step <= nsteps; step++) {
        if (step > 0) rc = ex_advance(sim, &sc, 0, step);
        if (rc == PR_OK) rc = pr_propulsive_force(sim, &F);
        if (rc == PR_OK) rc = pr_motion_update(&m, sim, &F);
    }
    if (rc == PR_OK) rc = pr_motion_get(&m, &res);
    if (rc == PR_OK) rc = pr_get_stats(sim, &st);
    if (rc == PR_OK) {
        r->motion = res.motion;
        r->frequency = (double)res.frequency;
        r->spread = (double)res.frequency_spread;
        r->periods = res.periods;
        r->turns = (double)res.whirl_turns;
        r->F[0] = (double)res.mean_quantity.x;
        r->F[1] = (double)res.mean_quantity.y;
        r->F[2] = (double)res.mean_quantity.z;
        r->rb_min = (double)res.bulge_radius_min;
        r->rb_max = (double)res.bulge_radius_max;
        r->xb_min = (double)res.bulge_x_min;
        r->xb_max = (double)res.bulge_x_max;
        r->newton_iters = st.total_newton;
        if (sweep_orbit) point_orbit(sim, &m, &res, r);
    }
    r->rc = rc;
    pr_sim_destroy(sim);
}

/* ",value" with %.10g; a NaN (not computed, e.g. radius_swing without a radius) is an empty cell,
 * as the measured columns of an error row are, never "nan". */
static void put_cell(FILE *f, double v)
{
    if (v != v) fputc(',', f);
    else fprintf(f, ",%.10g", v);
}

/* One CSV row. */
static void write_row(FILE *f, long p, const point_result *r, const sweep_key *keys, int nkeys)
{
    int k;
    fprintf(f, "%ld", p);
    for (k = 0; k < nkeys; k++) {
        if (keys[k].listed) fprintf(f, ",%s", keys[k].text[r->index[k]]); /* as given */
        else put_cell(f, r->value[k]);
    }
    if (r->rc == PR_OK) {
        fprintf(f, ",%s", pr_motion_name(r->motion));
        put_cell(f, r->frequency);
        put_cell(f, r->spread);
        fprintf(f, ",%d", r->periods);
        put_cell(f, r->turns);
        for (k = 0; k < 3; k++) put_cell(f, r->F[k]);
        put_cell(f, r->rb_min);
        put_cell(f, r->rb_max);
        put_cell(f, column_value(r, 9));
        put_cell(f, r->xb_min);
        put_cell(f, r->xb_max);
        fprintf(f, ",%ld,%ld", r->steps, r->newton_iters);
        if (sweep_orbit) {
            put_cell(f, r->orbit_period);
            put_cell(f, r->orbit_mu);
            if (r->orbit_rc == PR_OK || r->orbit_rc == 1) fputs(r->orbit_rc == PR_OK ? ",ok" : ",none", f);
            else fprintf(f, ",failed %d", r->orbit_rc); /* the PR_ERR_ code (its text may hold a comma) */
        }
        fputs(",ok\n", f);
    } else
        fprintf(f, ",,,,,,,,,,,,,,,,%s%s%s%s\n", sweep_orbit ? ",,," : "", pr_error_string(r->rc), r->bad ? ": " : "",
                r->bad ? r->bad : "");
}

#define MAX_PLOTS 8

/* The column named by text[0..len), or -1. */
static int find_column(const char *text, size_t len)
{
    int col;
    for (col = 0; plot_columns[col]; col++)
        if (strlen(plot_columns[col]) == len && strncmp(plot_columns[col], text, len) == 0) return col;
    return -1;
}

/* Split text at sep into at most max pieces (in place); the count. */
static int split_list(char *text, char sep, char **piece, int max, const char *what)
{
    int n = 0;
    for (;;) {
        char *c = strchr(text, sep);
        if (n >= max) ex_die(2, "%s: at most %d entries", what, max);
        if (c) *c = '\0';
        piece[n++] = text;
        if (!c) return n;
        text = c + 1;
    }
}

/* The unit of a scene key as pr_scene_set takes it, for an axis label ("" if none known). */
static const char *key_unit(const char *key)
{
    static const char *const deg[] = {"phi", "psi1", "psi2", NULL};
    static const char *const si[][2] = {{"intensity", "W/m^2"}, {"L", "m"}, {"D", "m"}, {"width", "m"},
                                        {"thickness", "m"}, {"E", "Pa"}, {"rho", "kg/m^3"}, {"tau", "s"},
                                        {"depth", "m"}, {"mu", "Pa s"}, {"dt", "s"}, {"t_end", "s"},
                                        {"alpha", "m^2/W"}, {"Lb", "L"}, {NULL, NULL}};
    int i;
    for (i = 0; deg[i]; i++) if (strcmp(key, deg[i]) == 0) return "deg";
    for (i = 0; si[i][0]; i++) if (strcmp(key, si[i][0]) == 0) return si[i][1];
    return "";
}

/* Is key one of the swept ones? */
static int is_swept(const sweep_key *keys, int nkeys, const char *key)
{
    int k;
    for (k = 0; k < nkeys; k++) if (strcmp(keys[k].name, key) == 0) return 1;
    return 0;
}

/* "name value unit, " for the caption, or nothing when the key is swept. */
static void caption_item(char *buf, size_t size, const sweep_key *keys, int nkeys, const char *key, double v,
                         const char *unit)
{
    size_t len = strlen(buf);
    if (is_swept(keys, nkeys, key) || len >= size) return;
    snprintf(buf + len, size - len, ", %s %g%s%s", key, v, *unit ? " " : "", unit);
}

/* No steady periodic motion to measure (photo-stationary, irregular, too short)? */
static int not_periodic(const point_result *r)
{
    return r->rc == PR_OK && r->motion != PR_MOTION_WHIRLING && r->motion != PR_MOTION_COUPLED &&
           r->motion != PR_MOTION_FLAPPING;
}

/* The SVG: column ycol against the first key (xcol < 0) or against column
 * xcol, one line per value of the second key, in the first key's order. */
static void write_svg(const char *path, const sweep_key *keys, int nkeys, long p0, long p1,
                      const point_result *res, int ycol, int xcol, const char *heading, const pr_scene *base)
{
    char dir[4096], xlabel[96], title[240], caption[240], label[64];
    const char *slash = strrchr(path, '/'), *name = slash ? slash + 1 : path;
    long n2 = nkeys > 1 ? keys[1].count : 1, n1 = keys[0].count, i1, i2, np;
    pr_real *x = ex_alloc((size_t)n1, sizeof *x), *y = ex_alloc((size_t)n1, sizeof *y);
    FILE *svg;
    ex_plot p;
    int pass;
    long rings = 0;

    if (!slash) strcpy(dir, ".");
    else if (slash == path) strcpy(dir, "/");
    else {
        size_t len = (size_t)(slash - path);
        if (len >= sizeof dir) ex_die(3, "%s: path too long", path);
        memcpy(dir, path, len); dir[len] = '\0';
    }
    if (!*name) ex_die(2, "--svg %s: not a file name", path);
    if (xcol < 0 && *key_unit(keys[0].name)) snprintf(xlabel, sizeof xlabel, "%s [%s]", keys[0].name, key_unit(keys[0].name));
    else snprintf(xlabel, sizeof xlabel, "%s", xcol < 0 ? keys[0].name : plot_columns[xcol]);
    snprintf(title, sizeof title, "%s%s%s against %s", heading ? heading : "", heading ? ": " : "",
             plot_columns[ycol], xlabel);
    if (base->section == PR_SECTION_CIRCLE) snprintf(label, sizeof label, "circle D %g um", (double)base->D * 1e6);
    else if (base->section == PR_SECTION_SQUARE) snprintf(label, sizeof label, "square %g um", (double)base->thickness * 1e6);
    else snprintf(label, sizeof label, "rect %g wide x %g thick um", (double)base->width * 1e6,
                  (double)base->thickness * 1e6);
    snprintf(caption, sizeof caption, "%s", is_swept(keys, nkeys, "section") ? "section swept" : label);
    caption_item(caption, sizeof caption, keys, nkeys, "Lb", (double)base->Lb, "");
    caption_item(caption, sizeof caption, keys, nkeys, "phi", (double)base->phi / EX_DEG, "deg");
    caption_item(caption, sizeof caption, keys, nkeys, "intensity", (double)base->intensity, "W/m^2");
    caption_item(caption, sizeof caption, keys, nkeys, "psi1", (double)base->psi1 / EX_DEG, "deg");
    caption_item(caption, sizeof caption, keys, nkeys, "psi2", (double)base->psi2 / EX_DEG, "deg");
    caption_item(caption, sizeof caption, keys, nkeys, "n", (double)base->n, "");
    caption_item(caption, sizeof caption, keys, nkeys, "dt", (double)base->dt, "s");
    caption_item(caption, sizeof caption, keys, nkeys, "t_end", (double)base->t_end, "s");
    svg = ex_svg_open(dir, name, 860, 520);
    ex_plot_init(&p, title, xlabel, plot_columns[ycol]);
    for (pass = 0; pass < 2; pass++) { /* 0: the ranges, 1: the lines */
        if (pass == 1) {
            if (nkeys > 1) p.yr[1] += 0.25 * (p.yr[1] - p.yr[0]); /* head room for the legend */
            ex_plot_begin(&p, svg, 0, 0, 860, 490);
        }
        for (i2 = 0; i2 < n2; i2++) {
            np = 0;
            for (i1 = 0; i1 < n1; i1++) {
                long q = i1 * n2 + i2;
                if (q < p0 || q >= p1) continue; /* not in this shard */
                x[np] = (pr_real)(xcol < 0 ? res[q - p0].value[0] : column_value(&res[q - p0], xcol));
                y[np] = (pr_real)column_value(&res[q - p0], ycol);
                np++;
            }
            if (np == 0) continue;
            if (pass == 0) { ex_plot_range(&p, (int)np, x, y, 1); continue; }
            if (nkeys > 1 && keys[1].listed)
                snprintf(label, sizeof label, "%s = %s", keys[1].name, keys[1].text[i2]);
            else if (nkeys > 1)
                snprintf(label, sizeof label, "%s = %g", keys[1].name, key_value(&keys[1], (int)i2));
            else label[0] = '\0';
            ex_plot_line(&p, (int)np, x, y, 1, NULL);
            p.nseries--; /* the dots in the same colour as their line */
            ex_plot_dots(&p, (int)np, x, y, 1, label);
            /* a ring round the points without a steady periodic motion */
            np = 0;
            for (i1 = 0; i1 < n1; i1++) {
                long q = i1 * n2 + i2;
                double a, b;
                if (q < p0 || q >= p1 || !not_periodic(&res[q - p0])) continue;
                a = xcol < 0 ? res[q - p0].value[0] : column_value(&res[q - p0], xcol);
                b = column_value(&res[q - p0], ycol);
                if (a - a != 0 || b - b != 0) continue;
                fprintf(svg, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"7\" fill=\"none\" stroke=\"black\"/>\n",
                        pixel_x(&p, a), pixel_y(&p, b));
                np++;
            }
            rings += np;
        }
    }
    ex_plot_end(&p);
    ex_svg_text(svg, 62, 512, caption);
    if (rings)
        ex_svg_text(svg, 62, 496, "ringed: no steady periodic motion (photo-stationary or irregular; see the CSV's motion)");
    ex_svg_close(svg);
    free(x); free(y);
}

/* The pictures: --plot Y[~X],... matched one for one by --svg FILE,... and --title A|B|... */
typedef struct pictures {
    int n, nsvg, ntitles;
    int ycol[MAX_PLOTS], xcol[MAX_PLOTS]; /* xcol -1: against the first swept key */
    char *svg[MAX_PLOTS], *title[MAX_PLOTS];
    char *text[3];                        /* the split copies of the three arguments */
} pictures;

/* A modifiable copy of text (freed by the caller). */
static char *copy_text(const char *text)
{
    char *c = ex_alloc(strlen(text) + 1, 1);
    strcpy(c, text);
    return c;
}

static void parse_pictures(const char *plot_arg, const char *svg_arg, const char *title_arg, pictures *pic)
{
    char *plot[MAX_PLOTS];
    int i;
    memset(pic, 0, sizeof *pic);
    pic->text[0] = copy_text(plot_arg);
    pic->n = split_list(pic->text[0], ',', plot, MAX_PLOTS, "--plot");
    for (i = 0; i < pic->n; i++) {
        char *tilde = strchr(plot[i], '~');
        pic->ycol[i] = find_column(plot[i], tilde ? (size_t)(tilde - plot[i]) : strlen(plot[i]));
        pic->xcol[i] = tilde ? find_column(tilde + 1, strlen(tilde + 1)) : -1;
        if (pic->ycol[i] < 0 || (tilde && pic->xcol[i] < 0))
            ex_die(2, "--plot %s: expected Y or Y~X, numeric summary columns (e.g. frequency_hz, mean_Fx_N)", plot[i]);
    }
    if (svg_arg) {
        pic->text[1] = copy_text(svg_arg);
        pic->nsvg = split_list(pic->text[1], ',', pic->svg, MAX_PLOTS, "--svg");
        if (pic->nsvg != pic->n) ex_die(2, "--svg: %d files for %d --plot entries", pic->nsvg, pic->n);
    }
    if (title_arg) {
        pic->text[2] = copy_text(title_arg);
        pic->ntitles = split_list(pic->text[2], '|', pic->title, MAX_PLOTS, "--title");
        if (pic->ntitles != pic->n) ex_die(2, "--title: %d headings for %d --plot entries", pic->ntitles, pic->n);
    }
}

/* Fail now, not after the run, if path cannot be written (exit 3) or names no file (exit 2). */
static void check_writable(const char *path, const char *option)
{
    const char *slash = strrchr(path, '/');
    FILE *probe;
    if (!*(slash ? slash + 1 : path)) ex_die(2, "%s %s: not a file name", option, path);
    probe = fopen(path, "w");
    if (!probe) ex_die(3, "%s: cannot open for writing: %s", path, strerror(errno));
    fclose(probe);
}

/* --sweep is repeatable: take its values out of argv (into sweep_text) and
 * the rest into rest, for ex_parse; the number of keys. */
static int take_sweep_args(int argc, char **argv, char **rest, int *nrest, char **sweep_text)
{
    int i, nkeys = 0;
    if (argc > 0 && argv[0]) {
        const char *slash = strrchr(argv[0], '/');
        ex__prog = slash ? slash + 1 : argv[0];
    }
    *nrest = 0;
    rest[(*nrest)++] = argc > 0 ? argv[0] : (char *)"sweep";
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--sweep") == 0) {
            if (i + 1 >= argc || strncmp(argv[i + 1], "--", 2) == 0) ex_die(2, "--sweep: missing value");
            if (nkeys >= MAX_SWEEP_KEYS) ex_die(2, "--sweep: at most %d keys", MAX_SWEEP_KEYS);
            sweep_text[nkeys++] = argv[++i];
        } else {
            rest[(*nrest)++] = argv[i];
        }
    }
    return nkeys;
}

/* Points p0 .. p1-1 into res[0 .. p1-p0), in parallel when built with
 * OpenMP (each point its own pr_sim; the results do not depend on the
 * schedule), with a progress line on stderr. */
static void run_points(const pr_scene *sc, const sweep_key *keys, int nkeys, long p0, long p1, long total,
                       double t_transient, point_result *res)
{
    long p, done = 0;
    int tty = isatty(2);
    fprintf(stderr, "%s: %ld points (%ld..%ld of %ld)\n", ex__prog, p1 - p0, p0, p1 > p0 ? p1 - 1 : p0, total);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic)
#endif
    for (p = p0; p < p1; p++) {
        long d;
        run_point(sc, keys, nkeys, p, t_transient, &res[p - p0]);
#ifdef _OPENMP
#pragma omp critical(sweep_progress)
#endif
        {
            d = ++done;
            if (tty) fprintf(stderr, "\r%s: %ld / %ld points done", ex__prog, d, p1 - p0);
            else fprintf(stderr, "%s: %ld / %ld points done\n", ex__prog, d, p1 - p0);
        }
    }
    if (tty && p1 > p0) fputc('\n', stderr);
}

/* The CSV of points p0 .. p1-1 in point order, the header line only if asked (shard 0). */
static void write_csv(FILE *csv, int header, const sweep_key *keys, int nkeys, long p0, long p1,
                      const point_result *res)
{
    long p;
    int k;
    if (header) {
        fputs("point", csv);
        for (k = 0; k < nkeys; k++) fprintf(csv, ",%s", keys[k].name);
        fputs(",motion,frequency_hz,frequency_spread_hz,periods,whirl_turns,mean_Fx_N,mean_Fy_N,mean_Fz_N,"
              "bulge_radius_min_m,bulge_radius_max_m,radius_swing,bulge_x_min_m,bulge_x_max_m,steps,newton_iters,", csv);
        if (sweep_orbit) fputs("orbit_period_s,orbit_largest_mu,orbit_status,", csv);
        fputs("status\n", csv);
    }
    for (p = p0; p < p1; p++) write_row(csv, p, &res[p - p0], keys, nkeys);
}

int main(int argc, char **argv)
{
    pr_scene sc = pr_scene_default();
    sweep_key keys[MAX_SWEEP_KEYS];
    pictures pic;
    int nkeys, k, nrest, i;
    const char *sweep_dummy = NULL; /* --sweep is taken out of argv before ex_parse; listed for --help */
    const char *out = NULL, *svg_arg = NULL, *plot_arg = "frequency_hz", *title_arg = NULL, *shard = NULL;
    double t_transient = -1;
    long total = 1, shard_i = 0, shard_n = 1, p0, p1;
    char **rest = ex_alloc((size_t)argc + 1, sizeof *rest);
    char *sweep_text[MAX_SWEEP_KEYS];
    point_result *res;
    FILE *csv;
    ex_opt opts[] = {
        {"sweep", EX_OPT_STR, &sweep_dummy, "KEY=START:STOP:COUNT or KEY=V1,V2,...  sweep a scene key (repeatable, at most 2)", 0, 0},
        {"shard", EX_OPT_STR, &shard, "I/N  run only the I-th of N contiguous blocks of points (0-based)", 0, 0},
        {"out", EX_OPT_STR, &out, "FILE  write the CSV to FILE (default: stdout)", 0, 0},
        {"svg", EX_OPT_STR, &svg_arg, "FILE[,FILE...]  draw the --plot pictures into these files", 0, 0},
        {"plot", EX_OPT_STR, &plot_arg,
         "Y[~X][,...]  summary column Y against the first swept key, or against column X (frequency_hz)", 0, 0},
        {"title", EX_OPT_STR, &title_arg, "TEXT[|TEXT...]  heading of each picture", 0, 0},
        {"t_transient", EX_OPT_REAL, &t_transient, "SECONDS  measure the motion after this time (t_end/3)", 0, 1e6},
        {"orbit", EX_OPT_INT, &sweep_orbit,
         "0|1  also the periodic orbit from t_end: columns orbit_period_s, orbit_largest_mu, orbit_status (0)", 0, 1},
        {NULL, 0, NULL, NULL, 0, 0}};
    static const char about[] =
        "Run one scene (the seed's Fig. 3A by default) over a grid of one or two keys and write a summary\n"
        "row per point as CSV. Values in pr_scene_set units (angles in degrees). Shards concatenated in\n"
        "order reproduce the whole sweep's CSV.";

    /* the base scene: the seed's Fig. 3A */
    pr_scene_set(&sc, "Lb", "0.95");
    pr_scene_set(&sc, "phi", "120");
    pr_scene_set(&sc, "psi1", "30");
    pr_scene_set(&sc, "psi2", "0");
    pr_scene_set(&sc, "intensity", "200");
    pr_scene_set(&sc, "t_end", "6");

    /* ---- the command line ---- */
    nkeys = take_sweep_args(argc, argv, rest, &nrest, sweep_text);
    ex_parse(nrest, rest, &sc, opts, about);
    if (nkeys == 0) ex_die(2, "no --sweep KEY=START:STOP:COUNT given (try --help)");
    if (sweep_orbit && sc.rtol > 0) ex_die(2, "--orbit 1: the periodic orbit needs fixed steps of --dt (--rtol 0)");
    for (k = 0; k < nkeys; k++) {
        parse_sweep(sweep_text[k], &keys[k], &sc);
        if (k == 1 && strcmp(keys[0].name, keys[1].name) == 0) ex_die(2, "--sweep %s: given twice", keys[1].name);
        total *= keys[k].count;
        if (total > MAX_POINTS) ex_die(2, "--sweep: more than %ld points", MAX_POINTS);
    }
    if (shard) parse_shard(shard, &shard_i, &shard_n);
    parse_pictures(plot_arg, svg_arg, title_arg, &pic);

    /* this shard's contiguous block of points; the outputs opened before the run */
    p0 = (long)((long long)shard_i * total / shard_n); /* (the product may pass 2^31) */
    p1 = (long)((long long)(shard_i + 1) * total / shard_n);
    res = ex_alloc((size_t)(p1 - p0), sizeof *res);
    check_points(&sc, keys, nkeys, p0, p1, t_transient); /* exits 2 before any output on a step count too large */
    csv = out ? ex_open_path(out, NULL) : stdout;
    for (i = 0; i < pic.nsvg; i++) check_writable(pic.svg[i], "--svg");

    /* ---- the run, then the CSV in point order and the pictures ---- */
    run_points(&sc, keys, nkeys, p0, p1, total, t_transient, res);
    write_csv(csv, shard_i == 0, keys, nkeys, p0, p1, res);
    if (out) ex_close(csv);
    else if (fflush(stdout) != 0 || ferror(stdout)) ex_die(3, "error writing the CSV to stdout");
    for (i = 0; i < pic.nsvg; i++)
        write_svg(pic.svg[i], keys, nkeys, p0, p1, res, pic.ycol[i], pic.xcol[i],
                  pic.ntitles ? pic.title[i] : NULL, &sc);
    free(res);
    for (i = 0; i < 3; i++) free(pic.text[i]);
    free(rest);
    ex_done(); /* (the CSV on stdout was checked above; this catches anything else) */
    return 0;
}
