
/* ==== small 3x3 matrices (row-major), for the Jacobian blocks ============= */
typedef struct pr__m3 { pr_real a[3][3]; } pr__m3;

static pr__m3 pr__m3_zero(void) { pr__m3 m; memset(&m, 0, sizeof m); return m; }
static pr__m3 pr__m3_diag(pr_real x, pr_real y, pr_real z)
{
    pr__m3 m = pr__m3_zero();
    m.a[0][0] = x; m.a[1][1] = y; m.a[2][2] = z;
    return m;
}
/* [v]x, the matrix of v x (.) */
static pr__m3 pr__m3_skew(pr_vec3 v)
{
    pr__m3 m = pr__m3_zero();
    m.a[0][1] = -v.z; m.a[0][2] = v.y;
    m.a[1][0] = v.z;  m.a[1][2] = -v.x;
    m.a[2][0] = -v.y; m.a[2][1] = v.x;
    return m;
}
static pr__m3 pr__m3_mul(pr__m3 x, pr__m3 y)
{
    pr__m3 m;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            m.a[i][j] = x.a[i][0] * y.a[0][j] + x.a[i][1] * y.a[1][j] + x.a[i][2] * y.a[2][j];
    return m;
}
static pr__m3 pr__m3_add(pr__m3 x, pr__m3 y)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) x.a[i][j] += y.a[i][j];
    return x;
}
static pr__m3 pr__m3_scale(pr__m3 x, pr_real s)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) x.a[i][j] *= s;
    return x;
}
static pr__m3 pr__m3_T(pr__m3 x)
{
    pr__m3 m;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) m.a[i][j] = x.a[j][i];
    return m;
}
/* a b^T */
static pr__m3 pr__m3_outer(pr_vec3 a, pr_vec3 b)
{
    pr__m3 m;
    pr_real u[3], w[3];
    int i, j;
    u[0] = a.x; u[1] = a.y; u[2] = a.z; w[0] = b.x; w[1] = b.y; w[2] = b.z;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) m.a[i][j] = u[i] * w[j];
    return m;
}
static pr_vec3 pr__m3_apply(pr__m3 m, pr_vec3 v)
{
    return pr_v3(m.a[0][0] * v.x + m.a[0][1] * v.y + m.a[0][2] * v.z,
                 m.a[1][0] * v.x + m.a[1][1] * v.y + m.a[1][2] * v.z,
                 m.a[2][0] * v.x + m.a[2][1] * v.y + m.a[2][2] * v.z);
}
/* rotation matrix of q: its columns are the directors d1, d2, d3 */
static pr__m3 pr__m3_rot(pr_quat q)
{
    pr__m3 m;
    pr_vec3 c[3];
    int i;
    c[0] = pr_q_rotate(q, pr_v3(1, 0, 0));
    c[1] = pr_q_rotate(q, pr_v3(0, 1, 0));
    c[2] = pr_q_rotate(q, pr_v3(0, 0, 1));
    for (i = 0; i < 3; i++) { m.a[0][i] = c[i].x; m.a[1][i] = c[i].y; m.a[2][i] = c[i].z; }
    return m;
}
static pr_vec3 pr__v3_mulc(pr_vec3 a, const pr_real *b) { return pr_v3(a.x * b[0], a.y * b[1], a.z * b[2]); }
static int pr__finite(pr_real x) { return x == x && x - x == PHOTOROD_R(0); }
static int pr__v3_finite(pr_vec3 v) { return pr__finite(v.x) && pr__finite(v.y) && pr__finite(v.z); }

/* ==== memory hooks ========================================================= */
#if defined(PHOTOROD_MALLOC) != defined(PHOTOROD_FREE)
#error "photorod: define both PHOTOROD_MALLOC and PHOTOROD_FREE, or neither"
#endif
#ifndef PHOTOROD_MALLOC
#include <stdlib.h> /* only for the default allocator */
#define PHOTOROD_MALLOC(size) malloc(size)
#define PHOTOROD_FREE(ptr) free(ptr)
#endif
/* a debugging hook: called with (iteration, max scaled residual, largest
 * residual term, step tolerance) at each Newton iteration; nothing by default */
#ifndef PHOTOROD_TRACE_NEWTON
#define PHOTOROD_TRACE_NEWTON(it, rmax, rmag, tol) ((void)0)
#endif
#ifndef PHOTOROD_ASSERT
#define PHOTOROD_ASSERT(c) ((void)0)
#endif

/* ==== errors ============================================================== */
PHOTOROD_DEF const char *pr_error_string(int err)
{
    switch (err) {
    case PR_OK: return "ok";
    case PR_ERR_ARG: return "invalid argument (NULL pointer or out of range)";
    case PR_ERR_SINGULAR: return "singular linear system";
    case PR_ERR_KEY: return "unknown parameter name";
    case PR_ERR_VALUE: return "malformed or out-of-range parameter value";
    case PR_ERR_SCENE: return "inconsistent scene";
    case PR_ERR_MEMORY: return "memory block too small or allocation failed";
    case PR_ERR_NEWTON: return "Newton iteration did not converge, even in sub-steps";
    case PR_ERR_NONFINITE: return "non-finite value in the state";
    case PR_ERR_BC: return "operation not possible with these boundary conditions";
    case PR_ERR_DT: return "time step not finite or not positive";
    default: return "unknown error code";
    }
}

/* ==== the scene =========================================================== */
#define PHOTOROD__DEG (PHOTOROD_PI / PHOTOROD_R(180))

PHOTOROD_DEF pr_scene pr_scene_default(void)
{
    pr_scene s;
    memset(&s, 0, sizeof s);
    s.n = 32;
    s.L = PHOTOROD_R(15e-3);
    s.D = PHOTOROD_R(15e-6);
    s.section = PR_SECTION_CIRCLE;
    s.width = PHOTOROD_R(15e-6);
    s.thickness = PHOTOROD_R(15e-6);
    s.E = PHOTOROD_R(4e9);
    s.nu = PHOTOROD_R(0.5);
    s.rho = PHOTOROD_R(1200);
    s.Lb = PHOTOROD_R(0.9);
    s.phi = PHOTOROD_R(60) * PHOTOROD__DEG;
    s.intensity = PHOTOROD_R(300);
    s.psi1 = PHOTOROD_R(30) * PHOTOROD__DEG;
    s.psi2 = PHOTOROD_R(20) * PHOTOROD__DEG;
    s.alpha = PHOTOROD_R(1e-3);
    s.tau = PHOTOROD_R(0.1);
    s.lambda = PHOTOROD_R(0.05);
    s.depth = PHOTOROD_R(0.56e-6);
    s.mu = PHOTOROD_R(1e-3);
    s.bead_drag = PHOTOROD_R(1);
    s.bc = PR_BC_CLAMPED_CLAMPED;
    s.dt = PHOTOROD_R(1e-3);
    s.t_end = PHOTOROD_R(2);
    s.stepper = PR_STEPPER_BDF2;
    s.rho_inf = PHOTOROD_R(0);
    s.inertia = PR_INERTIA_FULL;
    s.light_model = PR_LIGHT_REDUCED;
    s.kinetics = PR_KINETICS_LINEAR;
    s.newton_max = 25;
    s.newton_tol = PHOTOROD_R(0);
    s.substep_max = 8;
    s.light_t_on = PHOTOROD_R(0);
    s.light_duration = PHOTOROD_R(0);
    s.light_ramp = PHOTOROD_R(0);
    s.pulse_period = PHOTOROD_R(0);
    s.pulse_duty = PHOTOROD_R(0.5);
    s.spot_center = PHOTOROD_R(0.5);
    s.spot_width = PHOTOROD_R(0);
    s.quad_skin = 6;
    s.quad_core = 6;
    s.quad_theta = 16;
    return s;
}

/* Keys: a table of name, kind, field offset, range. Parsing needs no libc
 * beyond string.h: pr__parse_number reads decimal text into a double. */
enum { PR__K_REAL, PR__K_ANGLE, PR__K_INT, PR__K_ENUM };
typedef struct pr__key {
    const char *name;
    int kind;
    size_t offset;
    double lo, hi;        /* allowed range (inclusive unless noted) */
    int lo_open;          /* 1: lo itself is not allowed */
    const char *names;    /* PR__K_ENUM: the value names, '|'-separated, in enum order */
} pr__key;

#define PHOTOROD__OFF(f) offsetof(pr_scene, f)
static const pr__key pr__keys[] = {
    {"n", PR__K_INT, PHOTOROD__OFF(n), 2, 100000, 0, 0},
    {"L", PR__K_REAL, PHOTOROD__OFF(L), 0, 1e3, 1, 0},
    {"D", PR__K_REAL, PHOTOROD__OFF(D), 0, 1, 1, 0},
    {"section", PR__K_ENUM, PHOTOROD__OFF(section), 0, 0, 0, "circle|rect|square"},
    {"width", PR__K_REAL, PHOTOROD__OFF(width), 0, 1, 1, 0},
    {"thickness", PR__K_REAL, PHOTOROD__OFF(thickness), 0, 1, 1, 0},
    {"E", PR__K_REAL, PHOTOROD__OFF(E), 0, 1e13, 1, 0},
    {"nu", PR__K_REAL, PHOTOROD__OFF(nu), -1, 0.5, 1, 0},
    {"rho", PR__K_REAL, PHOTOROD__OFF(rho), 0, 1e5, 0, 0},
    {"Lb", PR__K_REAL, PHOTOROD__OFF(Lb), 0, 1, 1, 0},
    {"phi", PR__K_ANGLE, PHOTOROD__OFF(phi), -36000, 36000, 0, 0},
    {"intensity", PR__K_REAL, PHOTOROD__OFF(intensity), 0, 1e9, 0, 0},
    {"psi1", PR__K_ANGLE, PHOTOROD__OFF(psi1), -360, 360, 0, 0},
    {"psi2", PR__K_ANGLE, PHOTOROD__OFF(psi2), -360, 360, 0, 0},
    {"alpha", PR__K_REAL, PHOTOROD__OFF(alpha), 0, 1e6, 0, 0},
    {"tau", PR__K_REAL, PHOTOROD__OFF(tau), 0, 1e9, 1, 0},
    {"lambda", PR__K_REAL, PHOTOROD__OFF(lambda), -1e3, 1e3, 0, 0},
    {"depth", PR__K_REAL, PHOTOROD__OFF(depth), 0, 1, 1, 0},
    {"mu", PR__K_REAL, PHOTOROD__OFF(mu), 0, 1e6, 0, 0},
    {"bead_drag", PR__K_REAL, PHOTOROD__OFF(bead_drag), 0, 1e12, 1, 0},
    {"bc", PR__K_ENUM, PHOTOROD__OFF(bc), 0, 0, 0, "clamped-clamped|clamped-free|free-free"},
    {"dt", PR__K_REAL, PHOTOROD__OFF(dt), 0, 1e6, 1, 0},
    {"t_end", PR__K_REAL, PHOTOROD__OFF(t_end), 0, 1e9, 0, 0},
    {"stepper", PR__K_ENUM, PHOTOROD__OFF(stepper), 0, 0, 0, "euler|bdf2|trapezoid"},
    {"rho_inf", PR__K_REAL, PHOTOROD__OFF(rho_inf), 0, 1, 0, 0},
    {"inertia", PR__K_ENUM, PHOTOROD__OFF(inertia), 0, 0, 0, "full|translational|none"},
    {"light_model", PR__K_ENUM, PHOTOROD__OFF(light_model), 0, 0, 0, "reduced|full|off"},
    {"kinetics", PR__K_ENUM, PHOTOROD__OFF(kinetics), 0, 0, 0, "linear|saturating"},
    {"newton_max", PR__K_INT, PHOTOROD__OFF(newton_max), 1, 1000, 0, 0},
    {"newton_tol", PR__K_REAL, PHOTOROD__OFF(newton_tol), 0, 1, 0, 0},
    {"substep_max", PR__K_INT, PHOTOROD__OFF(substep_max), 0, 30, 0, 0},
    {"light_t_on", PR__K_REAL, PHOTOROD__OFF(light_t_on), -1e9, 1e9, 0, 0},
    {"light_duration", PR__K_REAL, PHOTOROD__OFF(light_duration), 0, 1e9, 0, 0},
    {"light_ramp", PR__K_REAL, PHOTOROD__OFF(light_ramp), 0, 1e9, 0, 0},
    {"pulse_period", PR__K_REAL, PHOTOROD__OFF(pulse_period), 0, 1e9, 0, 0},
    {"pulse_duty", PR__K_REAL, PHOTOROD__OFF(pulse_duty), 0, 1, 1, 0},
    {"spot_center", PR__K_REAL, PHOTOROD__OFF(spot_center), -1, 2, 0, 0},
    {"spot_width", PR__K_REAL, PHOTOROD__OFF(spot_width), 0, 10, 0, 0},
    {"quad_skin", PR__K_INT, PHOTOROD__OFF(quad_skin), 1, 32, 0, 0},
    {"quad_core", PR__K_INT, PHOTOROD__OFF(quad_core), 1, 32, 0, 0},
    {"quad_theta", PR__K_INT, PHOTOROD__OFF(quad_theta), 4, 4096, 0, 0},
};
#define PHOTOROD__NKEYS ((int)(sizeof pr__keys / sizeof pr__keys[0]))

PHOTOROD_DEF const char *const *pr_scene_keys(void)
{
    static const char *const names[] = {
        "n", "L", "D", "section", "width", "thickness", "E", "nu", "rho", "Lb", "phi",
        "intensity", "psi1", "psi2", "alpha", "tau", "lambda", "depth", "mu", "bead_drag",
        "bc", "dt", "t_end", "stepper", "rho_inf", "inertia", "light_model", "kinetics",
        "newton_max", "newton_tol", "substep_max", "light_t_on", "light_duration", "light_ramp",
        "pulse_period", "pulse_duty", "spot_center", "spot_width", "quad_skin", "quad_core", "quad_theta", 0};
    return names;
}

/* Decimal text to double: [space][sign]digits[.digits][(e|E)[sign]digits],
 * nothing after it but spaces. Returns 1 on success. Exact for integers
 * below 2^53; otherwise within a few ulp (enough for parameters). */
static int pr__parse_number(const char *s, double *out)
{
    double mant = 0, scale;
    int sign = 1, exp10 = 0, digits = 0, esign = 1, e = 0, edigits = 0;
    while (*s == ' ' || *s == '\t') s++;
    if (*s == '+' || *s == '-') { if (*s == '-') sign = -1; s++; }
    for (; *s >= '0' && *s <= '9'; s++, digits++) {
        if (mant < 1e300) mant = mant * 10 + (*s - '0'); else exp10++;
    }
    if (*s == '.') {
        for (s++; *s >= '0' && *s <= '9'; s++, digits++) {
            if (mant < 1e300) { mant = mant * 10 + (*s - '0'); exp10--; }
        }
    }
    if (digits == 0) return 0;
    if (*s == 'e' || *s == 'E') {
        s++;
        if (*s == '+' || *s == '-') { if (*s == '-') esign = -1; s++; }
        for (; *s >= '0' && *s <= '9'; s++, edigits++)
            if (e < 10000) e = e * 10 + (*s - '0');
        if (edigits == 0) return 0;
    }
    while (*s == ' ' || *s == '\t') s++;
    if (*s != '\0') return 0;
    exp10 += esign * e;
    if (exp10 > 400 || exp10 < -400) { if (mant != 0 && exp10 > 0) return 0; mant = 0; exp10 = 0; }
    /* scale by powers of ten, dividing for negative exponents (10^k is exact
     * up to k = 22, so the common cases round once) */
    scale = 1;
    if (exp10 >= 0) { while (exp10-- > 0) scale *= 10; mant *= scale; }
    else { while (exp10++ < 0) scale *= 10; mant /= scale; }
    if (!(mant - mant == 0)) return 0;
    *out = sign * mant;
    return 1;
}

static int pr__enum_index(const char *names, const char *value)
{
    int idx = 0;
    size_t len = strlen(value);
    const char *p = names;
    while (*p) {
        const char *bar = strchr(p, '|');
        size_t n = bar ? (size_t)(bar - p) : strlen(p);
        if (n == len && strncmp(p, value, n) == 0) return idx;
        idx++;
        if (!bar) break;
        p = bar + 1;
    }
    return -1;
}

PHOTOROD_DEF int pr_scene_set(pr_scene *sc, const char *key, const char *value)
{
    int i;
    double x;
    if (!sc || !key || !value) return PR_ERR_ARG;
    for (i = 0; i < PHOTOROD__NKEYS; i++)
        if (strcmp(pr__keys[i].name, key) == 0) break;
    if (i == PHOTOROD__NKEYS) return PR_ERR_KEY;
    {
        const pr__key *k = &pr__keys[i];
        char *field = (char *)sc + k->offset;
        if (k->kind == PR__K_ENUM) {
            int e = pr__enum_index(k->names, value);
            if (e < 0) return PR_ERR_VALUE;
            if (strcmp(key, "section") == 0) {
                /* "square" is a rectangle whose width is its thickness */
                if (e == 2) { sc->width = sc->thickness; e = PR_SECTION_RECT; }
                else e = (e == 0) ? PR_SECTION_CIRCLE : PR_SECTION_RECT;
            }
            memcpy(field, &e, sizeof e);
            return PR_OK;
        }
        if (!pr__parse_number(value, &x)) return PR_ERR_VALUE;
        if (x < k->lo || x > k->hi || (k->lo_open && x == k->lo)) return PR_ERR_VALUE;
        if (k->kind == PR__K_INT) {
            int v = (int)x;
            if ((double)v != x) return PR_ERR_VALUE;
            memcpy(field, &v, sizeof v);
        } else {
            pr_real v = (pr_real)x;
            if (k->kind == PR__K_ANGLE) v *= PHOTOROD__DEG;
            if (!pr__finite(v) || (k->lo_open && !(v > PHOTOROD_R(0)) && k->lo == 0)) return PR_ERR_VALUE;
            memcpy(field, &v, sizeof v);
        }
    }
    return PR_OK;
}

PHOTOROD_DEF int pr_scene_check(const pr_scene *sc, const char **field)
{
    int i;
    const char *bad = 0;
    if (field) *field = 0;
    if (!sc) return PR_ERR_ARG;
    for (i = 0; i < PHOTOROD__NKEYS && !bad; i++) {
        const pr__key *k = &pr__keys[i];
        const char *f = (const char *)sc + k->offset;
        if (k->kind == PR__K_INT || k->kind == PR__K_ENUM) {
            int v;
            memcpy(&v, f, sizeof v);
            if (k->kind == PR__K_INT && (v < k->lo || v > k->hi)) bad = k->name;
        } else {
            pr_real v;
            double d;
            memcpy(&v, f, sizeof v);
            d = (double)v;
            if (k->kind == PR__K_ANGLE) d /= (double)PHOTOROD__DEG;
            if (!pr__finite(v) || d < k->lo * 1.0000001 - 1e-300 || d > k->hi * 1.0000001 ||
                (k->lo_open && !(d > k->lo)))
                bad = k->name;
        }
    }
    if (!bad && sc->section != PR_SECTION_CIRCLE && sc->section != PR_SECTION_RECT) bad = "section";
    if (!bad && (sc->bc < 0 || sc->bc > 2)) bad = "bc";
    if (!bad && (sc->stepper < 0 || sc->stepper > 2)) bad = "stepper";
    if (!bad && (sc->inertia < 0 || sc->inertia > 2)) bad = "inertia";
    if (!bad && (sc->light_model < 0 || sc->light_model > 2)) bad = "light_model";
    if (!bad && (sc->kinetics < 0 || sc->kinetics > 1)) bad = "kinetics";
    if (!bad && sc->section == PR_SECTION_CIRCLE && sc->quad_theta % 2) bad = "quad_theta";
    /* the drag law needs L > D (PHYSICS.md section 6: ln(L/D) - 0.2 > 0) */
    if (!bad && sc->mu > PHOTOROD_R(0)) {
        pr_real dd = sc->section == PR_SECTION_CIRCLE ? sc->D
                     : PHOTOROD_SQRT(PHOTOROD_R(4) * sc->width * sc->thickness / PHOTOROD_PI);
        if (!(PHOTOROD_LOG(sc->L / dd) > PHOTOROD_R(0.25))) bad = "D";
    }
    if (field) *field = bad;
    return bad ? PR_ERR_SCENE : PR_OK;
}

/* ==== the simulation object =============================================== */
/* Everything pr_step may change lives in one contiguous "state" region, so
 * that a failed step is undone by one memcpy from the backup region. */
typedef struct pr__head {
    pr_real t;          /* [s] time */
    pr_real dt_prev;    /* [s] last accepted step (variable-step BDF2) */
    int have_prev;      /* the history x1, v1, q1, w1 is valid */
    int have_light;     /* lb_prev holds the body light of the previous step */
    pr_vec3 xc[2];      /* [m] clamp positions at s = 0, L */
    pr_quat qc[2];      /* clamp frames at s = 0, L */
} pr__head;

struct pr_sim {
    pr_scene sc;
    int n;               /* segments */
    int N;               /* unknowns of the Newton system, 9 n + 3 */
    int kl, ku, ldab;    /* band of the Newton matrix */
    int err;             /* last error */
    const char *detail;  /* its cause */
    int heap;            /* 1 if made by pr_sim_create */
    int mem_offset;      /* bytes from the malloc'ed pointer to the struct */
    int clamped[2];      /* end 0 / end 1 clamped */
    pr_real h;           /* [m] segment length */
    pr_real area, I1, I2, J;   /* section [m^2], [m^4] */
    pr_real B[3];        /* [N m^2] E I1, E I2, G J */
    pr_real mline;       /* [kg/m] rho A (0 with inertia none) */
    pr_real jline[3];    /* [kg m] rho (I1, I2, I1 + I2) (0 unless inertia full) */
    pr_real Cn, Ct;      /* [Pa s] resistive-force coefficients */
    pr_real gamma1, gamma2; /* [m/W] photo-curvature coefficients */
    pr_real sF, sT, sG;  /* row scales: node force, torque, constraint rows */
    pr_real cX, cL;      /* column scales: positions, multipliers */
    pr_real tol;         /* Newton tolerance on the scaled update */
    pr_real creg;        /* Jacobian-only compliance of the constraints, see pr__assemble */
    pr_real sreg;        /* Jacobian-only rotational stiffness of static solves */
    int use_creg;        /* dynamic steps: creg on (only after a failed attempt) */
    pr_real rmag[3];     /* largest scaled term of the last residual assembly, per
                            row kind: node force, torque, constraint */
    pr_real rtol;        /* Newton also stops when the scaled residual is below this */
    pr_real F_imp;       /* [N] pre-stress imperfection at the mid node, +Y */
    pr_vec3 xcs[2], xcu[2]; /* clamp positions at the start of pr_step / for this solve */
    pr_quat qcs[2], qcu[2]; /* clamp frames likewise */
    pr_stats st;
    /* state region */
    unsigned char *state, *backup;
    size_t state_bytes;
    pr__head *hd;
    pr_vec3 *x, *v, *w, *lam, *x1, *v1, *w1, *Fnc, *Tnc, *kappa0, *xc_to, *lb_prev;
    pr_real *nc;         /* full model: cis fraction, npts per joint slot */
    pr_quat *q, *q1, *qc_to;
    /* work */
    pr_vec3 *xt, *lt, *Fnew, *Tnew, *kt, *lb_now;
    pr_vec3 *k0;         /* the kappa0 the assembly uses: kappa0, or kt in a step */
    pr_real *nct, *qy1, *qy2, *qw; /* full model: trial n_c; the section rule */
    int npts;            /* full model: points per joint slot (0: reduced) */
    pr_quat *qt;
    pr_real *ab, *r;
    int *ipiv;
};

#define PHOTOROD__ALIGN(b) (((b) + 15u) & ~(size_t)15u)

/* byte offsets of every array in the block: one function computes them for
 * pr_sim_size and pr_sim_init alike */
typedef struct pr__layout {
    size_t state, backup, state_bytes, x, v, w, lam, x1, v1, w1, Fnc, Tnc, kappa0, q, q1,
        xt, lt, Fnew, Tnew, qt, ab, r, ipiv, xc_to, qc_to, lb_prev, nc, kt, lb_now, nct, qy1, qy2, qw, total;
} pr__layout;

static size_t pr__take(size_t *at, size_t bytes)
{
    size_t o = *at;
    *at = PHOTOROD__ALIGN(*at + bytes);
    return o;
}

static int pr__band_width(void) { return 11; }

static pr__layout pr__layout_for(int n, int npts)
{
    pr__layout L;
    size_t at = PHOTOROD__ALIGN(sizeof(pr_sim)), s0;
    size_t nn = (size_t)n + 1, ns = (size_t)n, v3 = sizeof(pr_vec3), qq = sizeof(pr_quat);
    size_t N = 9 * (size_t)n + 3;
    int kl = pr__band_width(), ku = kl;
    size_t ldab = (size_t)(2 * kl + ku + 1);
    memset(&L, 0, sizeof L);
    s0 = at;
    L.state = pr__take(&at, sizeof(pr__head));
    L.x = pr__take(&at, nn * v3);
    L.v = pr__take(&at, nn * v3);
    L.x1 = pr__take(&at, nn * v3);
    L.v1 = pr__take(&at, nn * v3);
    L.Fnc = pr__take(&at, nn * v3);
    L.kappa0 = pr__take(&at, nn * v3);
    L.w = pr__take(&at, ns * v3);
    L.w1 = pr__take(&at, ns * v3);
    L.lam = pr__take(&at, ns * v3);
    L.Tnc = pr__take(&at, ns * v3);
    L.q = pr__take(&at, ns * qq);
    L.q1 = pr__take(&at, ns * qq);
    L.lb_prev = pr__take(&at, nn * v3);
    L.nc = pr__take(&at, nn * (size_t)npts * sizeof(pr_real));
    L.xc_to = pr__take(&at, 2 * v3);
    L.qc_to = pr__take(&at, 2 * qq);
    L.state_bytes = at - s0;
    L.backup = pr__take(&at, L.state_bytes);
    L.xt = pr__take(&at, nn * v3);
    L.Fnew = pr__take(&at, nn * v3);
    L.lt = pr__take(&at, ns * v3);
    L.Tnew = pr__take(&at, ns * v3);
    L.qt = pr__take(&at, ns * qq);
    L.kt = pr__take(&at, nn * v3);
    L.lb_now = pr__take(&at, nn * v3);
    L.nct = pr__take(&at, nn * (size_t)npts * sizeof(pr_real));
    L.qy1 = pr__take(&at, (size_t)npts * sizeof(pr_real));
    L.qy2 = pr__take(&at, (size_t)npts * sizeof(pr_real));
    L.qw = pr__take(&at, (size_t)npts * sizeof(pr_real));
    L.r = pr__take(&at, N * sizeof(pr_real));
    L.ab = pr__take(&at, N * ldab * sizeof(pr_real));
    L.ipiv = pr__take(&at, N * sizeof(int));
    L.total = at;
    return L;
}

/* the scene's cross-section as a pr_section, and the full model's rule */
static pr_section pr__scene_section(const pr_scene *sc)
{
    pr_section sec;
    memset(&sec, 0, sizeof sec);
    sec.shape = sc->section;
    if (sc->section == PR_SECTION_CIRCLE) sec.R = sc->D / PHOTOROD_R(2);
    else { sec.h = sc->thickness; sec.b = sc->width; }
    return sec;
}
static pr_section_quad_opts pr__scene_quad_opts(const pr_scene *sc)
{
    pr_section_quad_opts o;
    o.n_skin = sc->quad_skin; o.n_core = sc->quad_core; o.n_theta = sc->quad_theta;
    return o;
}
/* quadrature points per joint the full model carries (0 otherwise) */
static int pr__cis_count(const pr_scene *sc)
{
    pr_section sec = pr__scene_section(sc);
    pr_section_quad_opts o = pr__scene_quad_opts(sc);
    int count = 0;
    if (sc->light_model != PR_LIGHT_FULL) return 0;
    if (pr_section_quad_count(&sec, sc->depth, &o, &count) != PR_OK) return 0;
    return count;
}

PHOTOROD_DEF size_t pr_sim_size(const pr_scene *sc)
{
    if (!sc || pr_scene_check(sc, 0) != PR_OK) return 0;
    return pr__layout_for(sc->n, pr__cis_count(sc)).total + 16; /* + 16: room to align the block */
}

/* section properties and the derived constants of PHYSICS.md sections 3, 6 */
static int pr__derive(pr_sim *s)
{
    const pr_scene *sc = &s->sc;
    pr_section sec = pr__scene_section(sc);
    pr_section_props pp;
    pr_real G = sc->E / (PHOTOROD_R(2) * (PHOTOROD_R(1) + sc->nu)), deq, lnr, Bref;
    if (pr_section_properties(&sec, sc->depth, sc->alpha, sc->lambda, &pp) != PR_OK) return PR_ERR_SCENE;
    s->area = pp.area; s->I1 = pp.I1; s->I2 = pp.I2; s->J = pp.J;
    s->gamma1 = pp.gamma1; s->gamma2 = pp.gamma2;
    s->B[0] = sc->E * s->I1; s->B[1] = sc->E * s->I2; s->B[2] = G * s->J;
    s->h = sc->L / (pr_real)s->n;
    s->mline = sc->inertia == PR_INERTIA_NONE ? PHOTOROD_R(0) : sc->rho * s->area;
    if (sc->inertia == PR_INERTIA_FULL) {
        s->jline[0] = sc->rho * s->I1; s->jline[1] = sc->rho * s->I2;
        s->jline[2] = sc->rho * (s->I1 + s->I2);
    } else s->jline[0] = s->jline[1] = s->jline[2] = PHOTOROD_R(0);
    /* resistive-force theory, PHYSICS.md section 6; area-equivalent diameter */
    deq = PHOTOROD_SQRT(PHOTOROD_R(4) * s->area / PHOTOROD_PI);
    if (sc->mu > PHOTOROD_R(0)) {
        lnr = PHOTOROD_LOG(sc->L / deq);
        s->Cn = PHOTOROD_R(4) * PHOTOROD_PI * sc->mu / (lnr + PHOTOROD_R(0.84));
        s->Ct = PHOTOROD_R(2) * PHOTOROD_PI * sc->mu / (lnr - PHOTOROD_R(0.2));
    } else s->Cn = s->Ct = PHOTOROD_R(0);
    /* scales that make the Newton matrix O(1): lengths in L, forces in
     * B/L^2, moments in B/L */
    Bref = s->B[0] < s->B[1] ? s->B[0] : s->B[1];
    s->sF = sc->L * sc->L / Bref;
    s->sT = sc->L / Bref;
    s->sG = PHOTOROD_R(1) / sc->L;
    s->cX = sc->L;
    s->cL = Bref / (sc->L * sc->L);
    s->tol = sc->newton_tol > PHOTOROD_R(0) ? sc->newton_tol
             : (PHOTOROD_EPS < PHOTOROD_R(1e-10) ? PHOTOROD_R(1e-9) : PHOTOROD_R(1e-6));
    s->creg = PHOTOROD_EPS < PHOTOROD_R(1e-10) ? PHOTOROD_R(1e-10) : PHOTOROD_R(1e-5);
    s->sreg = PHOTOROD_EPS < PHOTOROD_R(1e-10) ? PHOTOROD_R(1e-8) : PHOTOROD_R(1e-4);
    s->rtol = PHOTOROD_R(8) * PHOTOROD_EPS;
    s->clamped[0] = sc->bc != PR_BC_FREE_FREE;
    s->clamped[1] = sc->bc == PR_BC_CLAMPED_CLAMPED;
    return PR_OK;
}

/* the reference frame: d1 = e_Y, d2 = e_Z, d3 = e_X (PHYSICS.md section 2),
 * the rotation by 120 degrees about (1,1,1) */
static pr_quat pr__q_reference(void)
{
    pr_quat q;
    q.w = q.x = q.y = q.z = PHOTOROD_R(0.5);
    return q;
}

static void pr__set_straight(pr_sim *s)
{
    int i;
    pr__head *hd = s->hd;
    memset(s->state, 0, s->state_bytes);
    for (i = 0; i <= s->n; i++) s->x[i] = pr_v3(s->h * (pr_real)i, 0, 0);
    for (i = 0; i < s->n; i++) s->q[i] = s->q1[i] = pr__q_reference();
    for (i = 0; i <= s->n; i++) s->x1[i] = s->x[i];
    hd->xc[0] = pr_v3(0, 0, 0);
    hd->xc[1] = pr_v3(s->sc.L, 0, 0);
    hd->qc[0] = hd->qc[1] = pr__q_reference();
    s->xc_to[0] = hd->xc[0]; s->xc_to[1] = hd->xc[1];
    s->qc_to[0] = hd->qc[0]; s->qc_to[1] = hd->qc[1];
}

PHOTOROD_DEF pr_sim *pr_sim_init(void *mem, size_t bytes, const pr_scene *sc, int *err)
{
    pr__layout L;
    unsigned char *base;
    pr_sim *s;
    int e = PR_OK;
    if (!err) err = &e;
    *err = PR_OK;
    if (!mem || !sc) { *err = PR_ERR_ARG; return 0; }
    if (pr_scene_check(sc, 0) != PR_OK) { *err = PR_ERR_SCENE; return 0; }
    if (bytes < pr_sim_size(sc)) { *err = PR_ERR_MEMORY; return 0; }
    base = (unsigned char *)mem;
    base += (16u - ((size_t)base & 15u)) & 15u;
    L = pr__layout_for(sc->n, pr__cis_count(sc));
    memset(base, 0, L.total);
    s = (pr_sim *)(void *)base;
    s->sc = *sc;
    s->n = sc->n;
    s->N = 9 * sc->n + 3;
    s->kl = s->ku = pr__band_width();
    s->ldab = 2 * s->kl + s->ku + 1;
    if (pr__derive(s) != PR_OK) { *err = PR_ERR_SCENE; return 0; }
#define PHOTOROD__AT(T, off) ((T *)(void *)(base + (off)))
    s->state = base + L.state;
    s->backup = base + L.backup;
    s->state_bytes = L.state_bytes;
    s->hd = PHOTOROD__AT(pr__head, L.state);
    s->x = PHOTOROD__AT(pr_vec3, L.x);   s->v = PHOTOROD__AT(pr_vec3, L.v);
    s->x1 = PHOTOROD__AT(pr_vec3, L.x1); s->v1 = PHOTOROD__AT(pr_vec3, L.v1);
    s->Fnc = PHOTOROD__AT(pr_vec3, L.Fnc); s->kappa0 = PHOTOROD__AT(pr_vec3, L.kappa0);
    s->w = PHOTOROD__AT(pr_vec3, L.w);   s->w1 = PHOTOROD__AT(pr_vec3, L.w1);
    s->lam = PHOTOROD__AT(pr_vec3, L.lam); s->Tnc = PHOTOROD__AT(pr_vec3, L.Tnc);
    s->q = PHOTOROD__AT(pr_quat, L.q);   s->q1 = PHOTOROD__AT(pr_quat, L.q1);
    s->xc_to = PHOTOROD__AT(pr_vec3, L.xc_to); s->qc_to = PHOTOROD__AT(pr_quat, L.qc_to);
    s->xt = PHOTOROD__AT(pr_vec3, L.xt); s->Fnew = PHOTOROD__AT(pr_vec3, L.Fnew);
    s->lt = PHOTOROD__AT(pr_vec3, L.lt); s->Tnew = PHOTOROD__AT(pr_vec3, L.Tnew);
    s->qt = PHOTOROD__AT(pr_quat, L.qt);
    s->lb_prev = PHOTOROD__AT(pr_vec3, L.lb_prev);
    s->nc = PHOTOROD__AT(pr_real, L.nc);
    s->kt = PHOTOROD__AT(pr_vec3, L.kt);
    s->lb_now = PHOTOROD__AT(pr_vec3, L.lb_now);
    s->nct = PHOTOROD__AT(pr_real, L.nct);
    s->qy1 = PHOTOROD__AT(pr_real, L.qy1);
    s->qy2 = PHOTOROD__AT(pr_real, L.qy2);
    s->qw = PHOTOROD__AT(pr_real, L.qw);
    s->k0 = s->kappa0;
    s->npts = pr__cis_count(sc);
    if (s->npts > 0) {
        pr_section sec = pr__scene_section(sc);
        pr_section_quad_opts o = pr__scene_quad_opts(sc);
        int cnt = 0;
        if (pr_section_quad_points(&sec, sc->depth, &o, s->qy1, s->qy2, s->qw, s->npts, &cnt) != PR_OK ||
            cnt != s->npts) { *err = PR_ERR_SCENE; return 0; }
    }
    s->r = PHOTOROD__AT(pr_real, L.r);
    s->ab = PHOTOROD__AT(pr_real, L.ab);
    s->ipiv = PHOTOROD__AT(int, L.ipiv);
#undef PHOTOROD__AT
    pr__set_straight(s);
    return s;
}

PHOTOROD_DEF pr_sim *pr_sim_create(const pr_scene *sc, int *err)
{
    size_t bytes;
    void *mem;
    pr_sim *s;
    int e = PR_OK;
    if (!err) err = &e;
    if (!sc) { *err = PR_ERR_ARG; return 0; }
    bytes = pr_sim_size(sc);
    if (bytes == 0) { *err = PR_ERR_SCENE; return 0; }
    mem = PHOTOROD_MALLOC(bytes);
    if (!mem) { *err = PR_ERR_MEMORY; return 0; }
    s = pr_sim_init(mem, bytes, sc, err);
    if (!s) { PHOTOROD_FREE(mem); return 0; }
    s->heap = 1;
    /* pr_sim_init may have moved the struct up to 15 bytes for alignment */
    s->mem_offset = (int)((unsigned char *)s - (unsigned char *)mem);
    return s;
}

PHOTOROD_DEF void pr_sim_destroy(pr_sim *s)
{
    if (s && s->heap) PHOTOROD_FREE((unsigned char *)s - s->mem_offset);
}

/* ==== the discrete rod: residual and Jacobian ==============================
 * Unknowns, in band order, segment by segment: [x_i (3), theta_i (3),
 * lambda_i (3)] for i = 0..n-1, then x_n (3). theta_i is a BODY-frame
 * rotation increment of the current iterate (q_i <- q_i exp(theta_i / 2)).
 * Rows in the same order: node force balance (or x_i = clamp position),
 * segment torque balance (body frame), constraint x_{i+1} - x_i - h d3_i.
 * Every coupling is to the neighbouring segment, so the matrix is banded with
 * kl = ku = 11. Rows and columns are scaled (lengths by L, forces by B/L^2,
 * moments by B/L) so that partial pivoting sees O(1) entries. */
#define PHOTOROD__IX(i) (9 * (i))
#define PHOTOROD__ITH(i) (9 * (i) + 3)
#define PHOTOROD__ILA(i) (9 * (i) + 6)

/* One time step of a linear two-step method on every first-order equation
 * y' = f:  a2 y_{n+1} + a1 y_n + a0 y_{n-1} = dt (b2 f_{n+1} + b1 f_n).
 * Static solves set dynamic = 0 (no inertia, no drag, f at the new state). */
typedef struct pr__coef { pr_real a2, a1, a0, b2, b1, dt; int dynamic; } pr__coef;

static pr__coef pr__coef_static(void)
{
    pr__coef c;
    c.a2 = c.b2 = PHOTOROD_R(1); c.a1 = c.a0 = c.b1 = c.dt = PHOTOROD_R(0); c.dynamic = 0;
    return c;
}

/* euler: backward Euler (first order, L-stable).
 * bdf2: c BDF2 + (1 - c) trapezoid with c = (1 - rho_inf)/(1 + rho_inf): every
 * member is second order; its amplification at infinite stiffness is
 * -(1 - c)/(1 + c) = -rho_inf, so rho_inf sets the damping of unresolved modes
 * (0: BDF2, 1: trapezoid, energy-neutral). BDF2 uses the variable-step
 * coefficients with w = dt / dt_prev; the first step (no history) takes the
 * one-step member (c Euler + (1 - c) trapezoid). */
static pr__coef pr__coef_dynamic(const pr_sim *s, pr_real dt)
{
    pr__coef c;
    pr_real cb = PHOTOROD_R(0), w;
    c.dt = dt; c.dynamic = 1;
    if (s->sc.stepper == PR_STEPPER_EULER) cb = PHOTOROD_R(1);
    else if (s->sc.stepper == PR_STEPPER_BDF2)
        cb = (PHOTOROD_R(1) - s->sc.rho_inf) / (PHOTOROD_R(1) + s->sc.rho_inf);
    /* trapezoid part */
    c.a2 = PHOTOROD_R(1) - cb; c.a1 = -(PHOTOROD_R(1) - cb); c.a0 = PHOTOROD_R(0);
    c.b2 = PHOTOROD_R(0.5) * (PHOTOROD_R(1) - cb); c.b1 = c.b2;
    if (s->sc.stepper == PR_STEPPER_BDF2 && s->hd->have_prev) {
        w = dt / s->hd->dt_prev;
        c.a2 += cb * (PHOTOROD_R(1) + PHOTOROD_R(2) * w) / (PHOTOROD_R(1) + w);
        c.a1 += -cb * (PHOTOROD_R(1) + w);
        c.a0 += cb * w * w / (PHOTOROD_R(1) + w);
    } else {
        c.a2 += cb; c.a1 += -cb; /* backward Euler part */
    }
    c.b2 += cb;
    return c;
}

/* velocity at the new time from the positions: the method's x-equation */
static pr_vec3 pr__new_velocity(const pr_sim *s, const pr__coef *c, int i)
{
    pr_vec3 u = pr_v3_add(pr_v3_scale(s->xt[i], c->a2), pr_v3_scale(s->x[i], c->a1));
    if (c->a0 != PHOTOROD_R(0)) u = pr_v3_add(u, pr_v3_scale(s->x1[i], c->a0));
    u = pr_v3_sub(u, pr_v3_scale(s->v[i], c->dt * c->b1));
    return pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
}

/* body angular velocity at the new time: the same equation in the local
 * chart y = rotation vector from q_n, whose rate is dy/dt = Jr(y)^-1 omega;
 * omega = Jr(y) y' with Jr(y) u = u - y x u / 2 + y x (y x u) / 6 (to the
 * order the second-order methods need). */
static pr_vec3 pr__new_omega(const pr_sim *s, const pr__coef *c, int i)
{
    pr_quat qn_conj = pr_q_conj(s->q[i]);
    pr_vec3 y = pr_q_rotvec(pr_q_mul(qn_conj, s->qt[i])), u, yu;
    u = pr_v3_scale(y, c->a2);
    if (c->a0 != PHOTOROD_R(0))
        u = pr_v3_add(u, pr_v3_scale(pr_q_rotvec(pr_q_mul(qn_conj, s->q1[i])), c->a0));
    u = pr_v3_sub(u, pr_v3_scale(s->w[i], c->dt * c->b1));
    u = pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
    yu = pr_v3_cross(y, u);
    return pr_v3_add(pr_v3_sub(u, pr_v3_scale(yu, PHOTOROD_R(0.5))),
                     pr_v3_scale(pr_v3_cross(y, yu), PHOTOROD_R(1) / PHOTOROD_R(6)));
}

/* d/d theta of the rotational-inertia terms of segment i's torque row,
 * b2 (-w x J w) - (a2/dt) J w, through w = Jr(y) u(y), u = cv y + u0 and the
 * chart y = rotvec(q_n* q): dy/dtheta = Jr(y)^-1 ~ I + [y]/2 + [y]^2/12.
 *   d(Jr u)/dy = cv Jr + [u]/2 - ([y x u] + [y][u]) / 6   (Jr to second order)
 *   d(-w x Jw)/dw = [Jw] - [w] J */
static pr__m3 pr__rot_inertia_jacobian(const pr_sim *s, const pr__coef *c, int i, pr_vec3 w, const pr_real *Jd)
{
    pr_quat qn_conj = pr_q_conj(s->q[i]);
    pr_vec3 y = pr_q_rotvec(pr_q_mul(qn_conj, s->qt[i])), u;
    pr_real cv = c->a2 / (c->dt * c->b2);
    pr__m3 I = pr__m3_diag(1, 1, 1), Y = pr__m3_skew(y), Y2 = pr__m3_mul(Y, Y), U, Jr, dfdy, dydth, J, dg;
    u = pr_v3_scale(y, c->a2);
    if (c->a0 != PHOTOROD_R(0))
        u = pr_v3_add(u, pr_v3_scale(pr_q_rotvec(pr_q_mul(qn_conj, s->q1[i])), c->a0));
    u = pr_v3_sub(u, pr_v3_scale(s->w[i], c->dt * c->b1));
    u = pr_v3_scale(u, PHOTOROD_R(1) / (c->dt * c->b2));
    U = pr__m3_skew(u);
    Jr = pr__m3_add(pr__m3_add(I, pr__m3_scale(Y, PHOTOROD_R(-0.5))), pr__m3_scale(Y2, PHOTOROD_R(1) / PHOTOROD_R(6)));
    dfdy = pr__m3_add(pr__m3_add(pr__m3_scale(Jr, cv), pr__m3_scale(U, PHOTOROD_R(0.5))),
                      pr__m3_scale(pr__m3_add(pr__m3_skew(pr_v3_cross(y, u)), pr__m3_mul(Y, U)),
                                   PHOTOROD_R(-1) / PHOTOROD_R(6)));
    dydth = pr__m3_add(pr__m3_add(I, pr__m3_scale(Y, PHOTOROD_R(0.5))), pr__m3_scale(Y2, PHOTOROD_R(1) / PHOTOROD_R(12)));
    J = pr__m3_diag(Jd[0], Jd[1], Jd[2]);
    dg = pr__m3_add(pr__m3_skew(pr__v3_mulc(w, Jd)), pr__m3_scale(pr__m3_mul(pr__m3_skew(w), J), -1));
    return pr__m3_mul(pr__m3_add(pr__m3_scale(dg, c->b2), pr__m3_scale(J, -c->a2 / c->dt)), pr__m3_mul(dfdy, dydth));
}

/* band entry A(i, j), LAPACK layout */
#define PHOTOROD__AB(s, i, j) ((s)->ab[((s)->kl + (s)->ku + (i) - (j)) + (size_t)(j) * (size_t)(s)->ldab])

static void pr__jadd(pr_sim *s, int row0, int col0, pr__m3 M, pr_real scale)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) PHOTOROD__AB(s, row0 + i, col0 + j) += scale * M.a[i][j];
}
/* the row kind of row r: 0 node force, 1 torque, 2 constraint */
static void pr__rmag(pr_sim *s, int row, pr_real a)
{
    int kind = (row % 9) / 3;
    if (a > s->rmag[kind]) s->rmag[kind] = a;
}
/* add a term to three residual rows; remember the largest term, whose
 * rounding sets the floor below which the residual is noise */
static void pr__radd(pr_sim *s, int row0, pr_vec3 v, pr_real scale)
{
    pr_real a = PHOTOROD_FABS(scale) * (PHOTOROD_FABS(v.x) + PHOTOROD_FABS(v.y) + PHOTOROD_FABS(v.z));
    s->r[row0] += scale * v.x; s->r[row0 + 1] += scale * v.y; s->r[row0 + 2] += scale * v.z;
    pr__rmag(s, row0, a);
}

/* Bending and twist at one joint (PHYSICS.md section 3): frames qa (lower s)
 * and qb, distance ell, energy ell/2 (kappa - kappa0)^T B (kappa - kappa0) with
 * kappa = (2/ell) Im(qa* qb). Ta, Tb are the torques (body components of each
 * frame, = minus the gradient in the body rotation increments) and Txy their
 * derivatives d T_x / d theta_y. */
typedef struct pr__joint {
    pr_vec3 Ta, Tb, kappa, m;
    pr__m3 Taa, Tab, Tba, Tbb;
    pr_real energy;
} pr__joint;

static void pr__joint_eval(const pr_sim *s, pr_quat qa, pr_quat qb, pr_real ell, pr_vec3 k0, int jac,
                           pr__joint *o)
{
    pr_quat p = pr_q_mul(pr_q_conj(qa), qb);
    pr_vec3 pv, e, m;
    pr_real pw;
    if (p.w < PHOTOROD_R(0)) { p.w = -p.w; p.x = -p.x; p.y = -p.y; p.z = -p.z; }
    pv = pr_v3(p.x, p.y, p.z); pw = p.w;
    o->kappa = pr_v3_scale(pv, PHOTOROD_R(2) / ell);
    e = pr_v3_sub(o->kappa, k0);
    m = pr__v3_mulc(e, s->B);
    o->m = m;
    o->energy = PHOTOROD_R(0.5) * ell * pr_v3_dot(e, m);
    /* variations: dp from theta_b is p (0, theta_b/2); from theta_a it is
     * (0, -theta_a/2) p, hence the moments -pw m + pv x m on b, pw m + pv x m on a */
    o->Tb = pr_v3_add(pr_v3_scale(m, -pw), pr_v3_cross(pv, m));
    o->Ta = pr_v3_add(pr_v3_scale(m, pw), pr_v3_cross(pv, m));
    if (jac) {
        pr__m3 I = pr__m3_diag(1, 1, 1), S = pr__m3_skew(pv), Sm = pr__m3_skew(m);
        pr__m3 Bk = pr__m3_diag(PHOTOROD_R(2) / ell * s->B[0], PHOTOROD_R(2) / ell * s->B[1],
                                PHOTOROD_R(2) / ell * s->B[2]);
        /* d pv / d theta and d pw / d theta for x = a, b */
        pr__m3 Pb = pr__m3_scale(pr__m3_add(pr__m3_scale(I, pw), S), PHOTOROD_R(0.5));
        pr__m3 Pa = pr__m3_scale(pr__m3_add(pr__m3_scale(I, pw), pr__m3_scale(S, -1)), PHOTOROD_R(-0.5));
        pr_vec3 wb = pr_v3_scale(pv, PHOTOROD_R(-0.5)), wa = pr_v3_scale(pv, PHOTOROD_R(0.5));
        pr__m3 Mb = pr__m3_mul(pr__m3_add(pr__m3_scale(I, -pw), S), Bk);
        pr__m3 Ma = pr__m3_mul(pr__m3_add(pr__m3_scale(I, pw), S), Bk);
        pr__m3 SmPa = pr__m3_mul(Sm, Pa), SmPb = pr__m3_mul(Sm, Pb);
        o->Tba = pr__m3_add(pr__m3_add(pr__m3_scale(pr__m3_outer(m, wa), -1), pr__m3_scale(SmPa, -1)),
                            pr__m3_mul(Mb, Pa));
        o->Tbb = pr__m3_add(pr__m3_add(pr__m3_scale(pr__m3_outer(m, wb), -1), pr__m3_scale(SmPb, -1)),
                            pr__m3_mul(Mb, Pb));
        o->Taa = pr__m3_add(pr__m3_add(pr__m3_outer(m, wa), pr__m3_scale(SmPa, -1)), pr__m3_mul(Ma, Pa));
        o->Tab = pr__m3_add(pr__m3_add(pr__m3_outer(m, wb), pr__m3_scale(SmPb, -1)), pr__m3_mul(Ma, Pb));
    }
}

/* Joint slot j (0..n): its frames (ia/ib = segment index, -1 = clamp frame),
 * their distance, and whether it exists (a free end has no joint). */
static int pr__joint_slot(const pr_sim *s, const pr_quat *q, const pr_quat *qc, int j, pr_quat *qa, pr_quat *qb, int *ia,
                          int *ib, pr_real *ell)
{
    int n = s->n;
    if (j == 0) {
        if (!s->clamped[0]) return 0;
        *ia = -1; *qa = qc[0]; *ib = 0; *qb = q[0]; *ell = PHOTOROD_R(0.5) * s->h;
        return 1;
    }
    if (j == n) {
        if (!s->clamped[1]) return 0;
        *ia = n - 1; *qa = q[n - 1]; *ib = -1; *qb = qc[1]; *ell = PHOTOROD_R(0.5) * s->h;
        return 1;
    }
    *ia = j - 1; *qa = q[j - 1]; *ib = j; *qb = q[j]; *ell = s->h;
    return 1;
}

/* resistive-force drag on a segment moving at vbar with tangent d3,
 * PHYSICS.md section 6: f = -h [Cn (v - (v.d3) d3) + Ct (v.d3) d3] */
static pr_vec3 pr__segment_drag(const pr_sim *s, pr_vec3 vbar, pr_vec3 d3)
{
    pr_real vt = pr_v3_dot(vbar, d3);
    return pr_v3_scale(pr_v3_add(pr_v3_scale(vbar, s->Cn), pr_v3_scale(d3, (s->Ct - s->Cn) * vt)), -s->h);
}

static int pr__node_clamped(const pr_sim *s, int i)
{
    return (i == 0 && s->clamped[0]) || (i == s->n && s->clamped[1]);
}

/* node mass: rho A h, half at the ends (lumped) */
static pr_real pr__node_mass(const pr_sim *s, int i)
{
    return s->mline * s->h * ((i == 0 || i == s->n) ? PHOTOROD_R(0.5) : PHOTOROD_R(1));
}

static void pr__assemble(pr_sim *s, const pr__coef *c, int jac)
{
    const int n = s->n;
    const pr_real h = s->h, b1 = c->b1, b2 = c->b2;
    const pr_vec3 e3 = pr_v3(0, 0, 1);
    const pr__m3 E3 = pr__m3_skew(e3), I = pr__m3_diag(1, 1, 1);
    pr_real cv = c->dynamic ? c->a2 / (c->dt * c->b2) : PHOTOROD_R(0);
    int i, j, k, taut = s->clamped[0] && s->clamped[1] &&
                        pr_v3_norm(pr_v3_sub(s->xcu[1], s->xcu[0])) > s->sc.L * (PHOTOROD_R(1) - PHOTOROD_R(1e-6));
    memset(s->r, 0, (size_t)s->N * sizeof(pr_real));
    if (jac) memset(s->ab, 0, (size_t)s->N * (size_t)s->ldab * sizeof(pr_real));
    s->rmag[0] = s->rmag[1] = s->rmag[2] = PHOTOROD_R(0);
    for (i = 0; i <= n; i++) s->Fnew[i] = pr_v3(0, 0, 0);
    for (i = 0; i < n; i++) s->Tnew[i] = pr_v3(0, 0, 0);

    for (i = 0; i < n; i++) {
        const int ix0 = PHOTOROD__IX(i), ith = PHOTOROD__ITH(i), ila = PHOTOROD__ILA(i), ix1 = PHOTOROD__IX(i + 1);
        pr__m3 R = pr__m3_rot(s->qt[i]), RT = pr__m3_T(R), RE3 = pr__m3_mul(R, E3);
        pr_vec3 d3 = pr_v3(R.a[0][2], R.a[1][2], R.a[2][2]);
        pr_vec3 lam = s->lt[i], lb = pr__m3_apply(RT, lam);
        /* constraint: x_{i+1} - x_i - h d3 = 0 */
        pr__radd(s, ila, pr_v3_sub(pr_v3_sub(s->xt[i + 1], s->xt[i]), pr_v3_scale(d3, h)), s->sG);
        {   /* the difference of positions of size |x| rounds at eps |x| */
            pr__rmag(s, ila, s->sG * (pr_v3_norm(s->xt[i + 1]) + pr_v3_norm(s->xt[i])));
        }
        /* the multiplier pulls node i along +lambda, node i+1 along -lambda */
        pr__radd(s, ix0, lam, s->sF);
        pr__radd(s, ix1, pr_v3_scale(lam, -1), s->sF);
        /* its torque about the segment centre, body frame: h e3 x (R^T lambda),
         * weighted like the other forces (at n+1 by b2, at n by b1) */
        pr__radd(s, ith, pr_v3_cross(e3, lb), s->sT * h * b2);
        if (b1 != PHOTOROD_R(0))
            pr__radd(s, ith, pr_v3_cross(e3, pr_q_rotate_T(s->q[i], lam)), s->sT * h * b1);
        if (jac) {
            pr__jadd(s, ila, ix1, I, s->sG * s->cX);
            pr__jadd(s, ila, ix0, I, -s->sG * s->cX);
            pr__jadd(s, ila, ith, RE3, s->sG * h);
            /* A straight rod between two clamps has an indeterminate tension
             * (an inextensible rod carries any axial force without moving), a
             * singular Jacobian. A tiny compliance -creg in the JACOBIAN only
             * (never in the residual) picks the smallest change of tension;
             * Newton still converges to the exact constraints. It is used
             * when the clamps hold the rod taut (end-to-end distance L) and
             * on a retry after a failed solve: in a slightly bent rod the
             * tension is determined, but so weakly (near a clamp, behind
             * inertia, or in float) that creg would take over the step. */
            if (s->use_creg || taut)
                for (k = 0; k < 3; k++) PHOTOROD__AB(s, ila + k, ila + k) -= taut ? PHOTOROD_R(1e-3) : s->creg;
            pr__jadd(s, ix0, ila, I, s->sF * s->cL);
            pr__jadd(s, ix1, ila, I, -s->sF * s->cL);
            pr__jadd(s, ith, ila, pr__m3_mul(E3, RT), s->sT * h * b2 * s->cL);
            pr__jadd(s, ith, ith, pr__m3_mul(E3, pr__m3_skew(lb)), s->sT * h * b2);
            if (b1 != PHOTOROD_R(0))
                pr__jadd(s, ith, ila, pr__m3_mul(E3, pr__m3_T(pr__m3_rot(s->q[i]))), s->sT * h * b1 * s->cL);
        }
        if (!c->dynamic) continue;
        /* drag on the segment at its mean velocity, half to each node */
        if (s->Cn > PHOTOROD_R(0)) {
            pr_vec3 vbar = pr_v3_scale(pr_v3_add(pr__new_velocity(s, c, i), pr__new_velocity(s, c, i + 1)),
                                       PHOTOROD_R(0.5));
            pr_vec3 f = pr__segment_drag(s, vbar, d3);
            {   /* the same rounding of velocities, through the drag */
                pr__rmag(s, ix0, s->sF * b2 * h * s->Cn * cv * (pr_v3_norm(s->xt[i]) + h));
            }
            s->Fnew[i] = pr_v3_add(s->Fnew[i], pr_v3_scale(f, PHOTOROD_R(0.5)));
            s->Fnew[i + 1] = pr_v3_add(s->Fnew[i + 1], pr_v3_scale(f, PHOTOROD_R(0.5)));
            if (jac) {
                pr_real vt = pr_v3_dot(vbar, d3);
                pr__m3 Dv = pr__m3_scale(pr__m3_add(pr__m3_scale(I, s->Cn),
                                                    pr__m3_scale(pr__m3_outer(d3, d3), s->Ct - s->Cn)), -h);
                pr__m3 Dq = pr__m3_scale(pr__m3_mul(pr__m3_add(pr__m3_outer(d3, vbar), pr__m3_scale(I, vt)), RE3),
                                         h * (s->Ct - s->Cn));
                pr_real sv = s->sF * s->cX * b2 * cv * PHOTOROD_R(0.25);
                pr__jadd(s, ix0, ix0, Dv, sv); pr__jadd(s, ix0, ix1, Dv, sv);
                pr__jadd(s, ix1, ix0, Dv, sv); pr__jadd(s, ix1, ix1, Dv, sv);
                pr__jadd(s, ix0, ith, Dq, s->sF * b2 * PHOTOROD_R(0.5));
                pr__jadd(s, ix1, ith, Dq, s->sF * b2 * PHOTOROD_R(0.5));
            }
        }
        /* rotational inertia: J omega' = T - omega x J omega (body frame) */
        if (s->jline[0] > PHOTOROD_R(0)) {
            pr_vec3 wn = pr__new_omega(s, c, i), Jw, dJw;
            pr_real Jd[3];
            for (k = 0; k < 3; k++) Jd[k] = s->jline[k] * h;
            Jw = pr__v3_mulc(wn, Jd);
            s->Tnew[i] = pr_v3_sub(s->Tnew[i], pr_v3_cross(wn, Jw));
            dJw = pr_v3_add(pr_v3_scale(Jw, c->a2), pr__v3_mulc(pr_v3_scale(s->w[i], c->a1), Jd));
            if (c->a0 != PHOTOROD_R(0)) dJw = pr_v3_add(dJw, pr__v3_mulc(pr_v3_scale(s->w1[i], c->a0), Jd));
            pr__radd(s, ith, dJw, -s->sT / c->dt);
            {   /* the chart y = rotvec(q_n* q) rounds at eps absolute */
                pr__rmag(s, ith, s->sT * Jd[2] * c->a2 * cv / c->dt);
            }
            if (jac) pr__jadd(s, ith, ith, pr__rot_inertia_jacobian(s, c, i, wn, Jd), s->sT);
        }
    }

    /* A static solve of a round rod between clamps on the X axis has an exact
     * null mode: turning the buckle about X while each frame turns back about
     * its own tangent changes no curvature magnitude (B1 = B2) and moves no
     * clamp. Its Jacobian is singular; a tiny rotational stiffness -sreg in
     * the Jacobian only keeps Newton steps out of that mode (the residual, and
     * so the solution, is exact). Dynamic steps have inertia or drag there. */
    if (jac && !c->dynamic)
        for (i = 0; i < n; i++)
            for (k = 0; k < 3; k++) PHOTOROD__AB(s, PHOTOROD__ITH(i) + k, PHOTOROD__ITH(i) + k) -= s->sreg;

    /* bending and twist at the joints */
    for (j = 0; j <= n; j++) {
        pr_quat qa, qb;
        int ia, ib;
        pr_real ell;
        pr__joint jt;
        if (!pr__joint_slot(s, s->qt, s->qcu, j, &qa, &qb, &ia, &ib, &ell)) continue;
        pr__joint_eval(s, qa, qb, ell, s->k0[j], jac, &jt);
        if (ia >= 0) s->Tnew[ia] = pr_v3_add(s->Tnew[ia], jt.Ta);
        if (ib >= 0) s->Tnew[ib] = pr_v3_add(s->Tnew[ib], jt.Tb);
        {   /* rounding floor of the joint moments: they cancel in the sums,
             * and kappa = (2/ell) Im(qa* qb) carries an error eps 2/ell from
             * the product of O(1) quaternion components */
            pr_real Bmax = s->B[2] > s->B[0] ? s->B[2] : s->B[0];
            pr__rmag(s, PHOTOROD__ITH(0), s->sT * b2 * (PHOTOROD_FABS(jt.Ta.x) + PHOTOROD_FABS(jt.Ta.y) +
                                                       PHOTOROD_FABS(jt.Ta.z) + Bmax * PHOTOROD_R(2) / ell));
        }
        if (jac) {
            pr_real w = s->sT * b2;
            if (ia >= 0) pr__jadd(s, PHOTOROD__ITH(ia), PHOTOROD__ITH(ia), jt.Taa, w);
            if (ia >= 0 && ib >= 0) pr__jadd(s, PHOTOROD__ITH(ia), PHOTOROD__ITH(ib), jt.Tab, w);
            if (ia >= 0 && ib >= 0) pr__jadd(s, PHOTOROD__ITH(ib), PHOTOROD__ITH(ia), jt.Tba, w);
            if (ib >= 0) pr__jadd(s, PHOTOROD__ITH(ib), PHOTOROD__ITH(ib), jt.Tbb, w);
        }
    }

    /* torque rows: b2 T(n+1) + b1 T(n) (elastic, gyroscopic) */
    for (i = 0; i < n; i++) {
        pr__radd(s, PHOTOROD__ITH(i), s->Tnew[i], s->sT * b2);
        if (b1 != PHOTOROD_R(0)) pr__radd(s, PHOTOROD__ITH(i), s->Tnc[i], s->sT * b1);
    }
    /* node rows: drag, inertia, the imperfection; clamped nodes: x = clamp */
    for (i = 0; i <= n; i++) {
        const int ix = PHOTOROD__IX(i);
        if (pr__node_clamped(s, i)) {
            int col, lo = ix - s->kl < 0 ? 0 : ix - s->kl;
            for (k = 0; k < 3; k++) {
                int hi = ix + k + s->ku > s->N - 1 ? s->N - 1 : ix + k + s->ku;
                if (jac) {
                    for (col = lo; col <= hi; col++)
                        if (col >= ix + k - s->kl) PHOTOROD__AB(s, ix + k, col) = PHOTOROD_R(0);
                    PHOTOROD__AB(s, ix + k, ix + k) = s->sG * s->cX;
                }
                s->r[ix + k] = PHOTOROD_R(0);
            }
            pr__radd(s, ix, pr_v3_sub(s->xt[i], s->xcu[i == 0 ? 0 : 1]), s->sG);
            continue;
        }
        pr__radd(s, ix, s->Fnew[i], s->sF * b2);
        if (c->dynamic && b1 != PHOTOROD_R(0)) pr__radd(s, ix, s->Fnc[i], s->sF * b1);
        if (!c->dynamic && i == n / 2 && s->F_imp != PHOTOROD_R(0)) pr__radd(s, ix, pr_v3(0, s->F_imp, 0), s->sF);
        if (c->dynamic && s->mline > PHOTOROD_R(0)) {
            pr_real M = pr__node_mass(s, i);
            pr_vec3 dp = pr_v3_add(pr_v3_scale(pr__new_velocity(s, c, i), c->a2), pr_v3_scale(s->v[i], c->a1));
            if (c->a0 != PHOTOROD_R(0)) dp = pr_v3_add(dp, pr_v3_scale(s->v1[i], c->a0));
            pr__radd(s, ix, dp, -s->sF * M / c->dt);
            {   /* v comes from differences of positions of size |x|: the
                 * inertia term rounds at eps M |x| cv / dt */
                pr__rmag(s, ix, s->sF * M * c->a2 * cv / c->dt * (pr_v3_norm(s->xt[i]) + s->h));
            }
            if (jac) pr__jadd(s, ix, ix, I, -s->sF * s->cX * M * c->a2 * cv / c->dt);
        }
    }
}

/* ==== light and photochemistry (PHYSICS.md section 4) =====================
 * Splitting: each step first advances the spontaneous curvature EXPLICITLY
 * over [t, t + dt] from the frames at t, exactly for its linear relaxation,
 * then the mechanics IMPLICITLY with the new kappa0. The light a joint sees in
 * its body frame, l(t) = Lambda (e_L . d1, e_L . d2), is taken linear in time
 * over the step, extrapolated from the last two steps, and the time profile at
 * the step's midpoint; with that forcing the linear law
 *   tau kappa0' = -(kappa0 - kappa_in) + F(t),  F = (gamma1 l2, -gamma2 l1, 0)
 * has the closed-form step (E = exp(-dt/tau), F linear with slope F'):
 *   kappa0 <- kappa_in + (kappa0 - kappa_in) E + F(t) (1 - E) + F' (dt - tau (1 - E)),
 * unconditionally stable, exact for light that changes linearly, second
 * order in dt overall (the first step, with no history, is first order). */
PHOTOROD_DEF pr_vec3 pr_light_direction(const pr_scene *sc)
{
    if (!sc) return pr_v3(0, 0, 0);
    return pr_v3(PHOTOROD_COS(sc->psi1), PHOTOROD_SIN(sc->psi1) * PHOTOROD_COS(sc->psi2),
                 PHOTOROD_SIN(sc->psi1) * PHOTOROD_SIN(sc->psi2));
}

PHOTOROD_DEF pr_real pr_light_factor(const pr_scene *sc, pr_real t, pr_real s)
{
    pr_real g = PHOTOROD_R(1), tau_on;
    if (!sc || sc->light_model == PR_LIGHT_OFF) return PHOTOROD_R(0);
    tau_on = t - sc->light_t_on;
    if (tau_on < PHOTOROD_R(0)) return PHOTOROD_R(0);
    if (sc->light_duration > PHOTOROD_R(0) && tau_on >= sc->light_duration) return PHOTOROD_R(0);
    if (sc->light_ramp > PHOTOROD_R(0) && tau_on < sc->light_ramp) g = tau_on / sc->light_ramp;
    if (sc->pulse_period > PHOTOROD_R(0)) {
        pr_real ph = tau_on / sc->pulse_period;
        ph -= (pr_real)(long)ph;
        if (ph >= sc->pulse_duty) return PHOTOROD_R(0);
    }
    if (sc->spot_width > PHOTOROD_R(0) &&
        PHOTOROD_FABS(s / sc->L - sc->spot_center) > PHOTOROD_R(0.5) * sc->spot_width)
        return PHOTOROD_R(0);
    return g;
}

PHOTOROD_DEF int pr_photo_gamma(const pr_sim *s, pr_real *gamma1, pr_real *gamma2)
{
    if (!s) return PR_ERR_ARG;
    if (gamma1) *gamma1 = s->gamma1;
    if (gamma2) *gamma2 = s->gamma2;
    return PR_OK;
}

/* arc length of joint slot j: interior joints at j h, clamp half-joints at
 * the middle of their half segment */
static pr_real pr__joint_s(const pr_sim *s, int j)
{
    if (j == 0) return PHOTOROD_R(0.25) * s->h;
    if (j == s->n) return s->sc.L - PHOTOROD_R(0.25) * s->h;
    return (pr_real)j * s->h;
}

/* body frame at a joint: the geodesic midpoint of its two frames, which for
 * unit quaternions in one hemisphere is their normalised sum */
static pr_quat pr__joint_frame(pr_quat qa, pr_quat qb)
{
    pr_quat m;
    pr_real sg = qa.w * qb.w + qa.x * qb.x + qa.y * qb.y + qa.z * qb.z < PHOTOROD_R(0) ? PHOTOROD_R(-1) : PHOTOROD_R(1);
    m.w = qa.w + sg * qb.w; m.x = qa.x + sg * qb.x; m.y = qa.y + sg * qb.y; m.z = qa.z + sg * qb.z;
    return pr_q_normalize(m);
}

/* full model, one quadrature point: tau n' = -n + alpha Lambda(y) (linear) or
 * tau n' = alpha Lambda (1 - n) - n (saturating), Lambda(y) going linearly
 * from L0 to L1 over the step (linear law, exact) or held at the mean
 * (saturating law, exact for constant light) */
static pr_real pr__cis_relax(const pr_sim *s, pr_real n, pr_real L0, pr_real L1, pr_real dt)
{
    pr_real a = s->sc.alpha, tau = s->sc.tau;
    if (s->sc.kinetics == PR_KINETICS_LINEAR) {
        pr_real E = PHOTOROD_EXP(-dt / tau), one_m_E = -PHOTOROD_EXPM1(-dt / tau);
        return n * E + a * L0 * one_m_E + a * (L1 - L0) / dt * (dt - tau * one_m_E);
    } else {
        pr_real aL = a * PHOTOROD_R(0.5) * (L0 + L1), rate = (PHOTOROD_R(1) + aL) / tau;
        pr_real neq = aL / (PHOTOROD_R(1) + aL);
        return neq + (n - neq) * PHOTOROD_EXP(-rate * dt);
    }
}

/* kappa0 from the cis fraction by quadrature:
 * kappa0_1 = -(lambda/I1) int n y2 dA, kappa0_2 = (lambda/I2) int n y1 dA */
static pr_vec3 pr__kappa0_from_cis(const pr_sim *s, const pr_real *n)
{
    pr_real m1 = PHOTOROD_R(0), m2 = PHOTOROD_R(0);
    int k;
    for (k = 0; k < s->npts; k++) { m1 += s->qw[k] * n[k] * s->qy2[k]; m2 += s->qw[k] * n[k] * s->qy1[k]; }
    return pr_v3(-s->sc.lambda / s->I1 * m1, s->sc.lambda / s->I2 * m2, 0);
}

/* the explicit half of the splitting: kt (and nct) at t + dt from the
 * committed state at t; lb_now gets the body light l(t) of each joint */
static void pr__photo_predict(pr_sim *s, pr_real dt)
{
    const pr_scene *sc = &s->sc;
    pr_vec3 eL = pr_light_direction(sc);
    pr_real tmid = s->hd->t + PHOTOROD_R(0.5) * dt;
    pr_real E = PHOTOROD_EXP(-dt / sc->tau), one_m_E = -PHOTOROD_EXPM1(-dt / sc->tau);
    int j, k;
    for (j = 0; j <= s->n; j++) {
        pr_quat qa, qb, qj;
        int ia, ib;
        pr_real ell, g;
        pr_vec3 l0, l1, eb;
        if (sc->light_model == PR_LIGHT_OFF) { s->kt[j] = s->kappa0[j]; continue; }
        if (!pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell)) {
            /* a free end: no joint, nothing to bend */
            s->kt[j] = s->kappa0[j]; s->lb_now[j] = pr_v3(0, 0, 0);
            continue;
        }
        qj = pr__joint_frame(qa, qb);
        eb = pr_q_rotate_T(qj, eL);
        g = pr_light_factor(sc, tmid, pr__joint_s(s, j)) * sc->intensity;
        l0 = pr_v3(eb.x, eb.y, 0);                     /* per unit intensity */
        l1 = l0;
        if (s->hd->have_light && s->hd->dt_prev > PHOTOROD_R(0))
            l1 = pr_v3_add(l0, pr_v3_scale(pr_v3_sub(l0, s->lb_prev[j]), dt / s->hd->dt_prev));
        s->lb_now[j] = l0;
        if (sc->light_model == PR_LIGHT_REDUCED) {
            /* F = Gamma c Lambda with c = (e_L.d2, -e_L.d1, 0) */
            pr_vec3 F0 = pr_v3(s->gamma1 * g * l0.y, -s->gamma2 * g * l0.x, 0);
            pr_vec3 F1 = pr_v3(s->gamma1 * g * l1.y, -s->gamma2 * g * l1.x, 0);
            pr_vec3 k = pr_v3_scale(s->kappa0[j], E);  /* kappa_in = 0 */
            k = pr_v3_add(k, pr_v3_scale(F0, one_m_E));
            k = pr_v3_add(k, pr_v3_scale(pr_v3_sub(F1, F0), (dt - sc->tau * one_m_E) / dt));
            k.z = s->kappa0[j].z;
            s->kt[j] = k;
        } else {
            pr_section sec = pr__scene_section(sc);
            const pr_real *n0 = s->nc + (size_t)j * (size_t)s->npts;
            pr_real *n1 = s->nct + (size_t)j * (size_t)s->npts;
            for (k = 0; k < s->npts; k++) {
                pr_real L0 = PHOTOROD_R(0), L1 = PHOTOROD_R(0);
                pr_section_intensity(&sec, sc->depth, s->qy1[k], s->qy2[k], g * l0.x, g * l0.y, &L0);
                pr_section_intensity(&sec, sc->depth, s->qy1[k], s->qy2[k], g * l1.x, g * l1.y, &L1);
                n1[k] = pr__cis_relax(s, n0[k], L0, L1, dt);
            }
            s->kt[j] = pr__kappa0_from_cis(s, n1);
            s->kt[j].z = s->kappa0[j].z;
        }
    }
}

/* accept the photochemistry of a step */
static void pr__photo_commit(pr_sim *s)
{
    if (s->sc.light_model == PR_LIGHT_OFF) return;
    memcpy(s->kappa0, s->kt, (size_t)(s->n + 1) * sizeof(pr_vec3));
    memcpy(s->lb_prev, s->lb_now, (size_t)(s->n + 1) * sizeof(pr_vec3));
    if (s->npts > 0) memcpy(s->nc, s->nct, (size_t)(s->n + 1) * (size_t)s->npts * sizeof(pr_real));
    s->hd->have_light = 1;
}

PHOTOROD_DEF int pr_cis_points(const pr_sim *s) { return s ? s->npts : 0; }
PHOTOROD_DEF int pr_cis_fraction(const pr_sim *s, int j, pr_real *nc)
{
    if (!s || !nc || j < 0 || j > s->n || s->npts == 0) return PR_ERR_ARG;
    memcpy(nc, s->nc + (size_t)j * (size_t)s->npts, (size_t)s->npts * sizeof(pr_real));
    return PR_OK;
}

/* ==== Newton on the banded system ========================================= */
static void pr__trial_from_state(pr_sim *s)
{
    memcpy(s->xt, s->x, (size_t)(s->n + 1) * sizeof(pr_vec3));
    memcpy(s->qt, s->q, (size_t)s->n * sizeof(pr_quat));
    memcpy(s->lt, s->lam, (size_t)s->n * sizeof(pr_vec3));
}

/* apply the scaled Newton correction -r (r holds the solution of J d = r) */
static int pr__apply_update(pr_sim *s, pr_real *step_out)
{
    int i, k;
    pr_real step = PHOTOROD_R(0), rot = PHOTOROD_R(0), damp = PHOTOROD_R(1);
    const pr_real rot_max = PHOTOROD_R(0.5); /* [rad] largest rotation per iteration */
    for (k = 0; k < s->N; k++) {
        pr_real a = PHOTOROD_FABS(s->r[k]);
        if (!pr__finite(s->r[k])) return PR_ERR_NONFINITE;
        if (a > step) step = a;
    }
    for (i = 0; i < s->n; i++)
        for (k = 0; k < 3; k++) {
            pr_real a = PHOTOROD_FABS(s->r[PHOTOROD__ITH(i) + k]);
            if (a > rot) rot = a;
        }
    /* a guard for the first iterations of a large load step: never rotate a
     * frame by more than rot_max at once (scaling keeps the direction) */
    if (rot > rot_max) damp = rot_max / rot;
    for (i = 0; i <= s->n; i++) {
        const pr_real *d = s->r + PHOTOROD__IX(i);
        s->xt[i] = pr_v3_sub(s->xt[i], pr_v3_scale(pr_v3(d[0], d[1], d[2]), damp * s->cX));
    }
    for (i = 0; i < s->n; i++) {
        const pr_real *d = s->r + PHOTOROD__ITH(i), *l = s->r + PHOTOROD__ILA(i);
        s->qt[i] = pr_q_update(s->qt[i], pr_v3(-damp * d[0], -damp * d[1], -damp * d[2]));
        s->lt[i] = pr_v3_sub(s->lt[i], pr_v3_scale(pr_v3(l[0], l[1], l[2]), damp * s->cL));
    }
    *step_out = step * damp;
    return damp < PHOTOROD_R(1) ? 1 : PR_OK;
}

/* The static null mode of a round rod between clamps on one axis a (see
 * pr__assemble): nodes turn about a, each frame by a about the lab axis and
 * back about its own tangent, the forces turn with the nodes. It exists when
 * B1 = B2, no spontaneous bending, both clamps on the axis with tangents
 * along it. Returns 1 and fills u (scaled unknowns) if so. */
static int pr__null_mode(pr_sim *s, pr_real *u)
{
    pr_vec3 a = pr_v3_sub(s->xcu[1], s->xcu[0]), e3 = pr_v3(0, 0, 1);
    pr_real na = pr_v3_norm(a);
    int i, j, e;
    if (!s->clamped[0] || !s->clamped[1] || s->B[0] != s->B[1] || !(na > PHOTOROD_R(0))) return 0;
    a = pr_v3_scale(a, PHOTOROD_R(1) / na);
    for (e = 0; e < 2; e++)
        if (pr_v3_norm(pr_v3_cross(pr_q_rotate(s->qcu[e], e3), a)) > PHOTOROD_R(1e3) * PHOTOROD_EPS) return 0;
    for (j = 0; j <= s->n; j++)
        if (s->k0[j].x != PHOTOROD_R(0) || s->k0[j].y != PHOTOROD_R(0)) return 0;
    for (i = 0; i <= s->n; i++) {
        pr_vec3 dx = pr_v3_scale(pr_v3_cross(a, pr_v3_sub(s->xt[i], s->xcu[0])), PHOTOROD_R(1) / s->cX);
        u[PHOTOROD__IX(i)] = dx.x; u[PHOTOROD__IX(i) + 1] = dx.y; u[PHOTOROD__IX(i) + 2] = dx.z;
        if (i == s->n) break;
        {
            pr_vec3 th = pr_v3_sub(pr_q_rotate_T(s->qt[i], a), e3);
            pr_vec3 dl = pr_v3_scale(pr_v3_cross(a, s->lt[i]), PHOTOROD_R(1) / s->cL);
            u[PHOTOROD__ITH(i)] = th.x; u[PHOTOROD__ITH(i) + 1] = th.y; u[PHOTOROD__ITH(i) + 2] = th.z;
            u[PHOTOROD__ILA(i)] = dl.x; u[PHOTOROD__ILA(i) + 1] = dl.y; u[PHOTOROD__ILA(i) + 2] = dl.z;
        }
    }
    return 1;
}

/* remove the null-mode part of a static Newton step (r holds the step):
 * rounding noise alone would move the solution along it */
static void pr__project_out_null_mode(pr_sim *s)
{
    pr_real *u = s->ab; /* the factors are no longer needed: reuse their storage */
    pr_real uu = PHOTOROD_R(0), ur = PHOTOROD_R(0);
    int k;
    if (!pr__null_mode(s, u)) return;
    for (k = 0; k < s->N; k++) { uu += u[k] * u[k]; ur += u[k] * s->r[k]; }
    if (uu > PHOTOROD_R(0))
        for (k = 0; k < s->N; k++) s->r[k] -= ur / uu * u[k];
}

static int pr__newton(pr_sim *s, const pr__coef *c, int *iters)
{
    int it, rc;
    pr_real step, last = PHOTOROD_R(0);
    *iters = 0;
    for (it = 0; it < s->sc.newton_max; it++) {
        pr_real rmax[3], worst = PHOTOROD_R(0);
        int k, noise;
        pr__assemble(s, c, 1);
        rmax[0] = rmax[1] = rmax[2] = PHOTOROD_R(0);
        for (k = 0; k < s->N; k++) {
            pr_real a = PHOTOROD_FABS(s->r[k]);
            if (!pr__finite(a)) return PR_ERR_NONFINITE;
            if (a > rmax[(k % 9) / 3]) rmax[(k % 9) / 3] = a;
            if (a > worst) worst = a;
        }
        /* Converged at rounding level: each kind of row is a sum of terms no
         * larger than rmag[kind], so a residual below eps rmag is certainly
         * rounding noise; one below rtol rmag (a few eps: the bound is
         * pessimistic) counts as noise once Newton stops reducing it. */
        noise = 1;
        for (k = 0; k < 3; k++)
            if (rmax[k] > s->rtol * s->rmag[k]) noise = 0;
        PHOTOROD_TRACE_NEWTON(it, worst, s->rmag[0] + s->rmag[1] + s->rmag[2], s->tol);
        if (noise && it > 0 && worst > PHOTOROD_R(0.5) * last) return PR_OK;
        for (k = 0; k < 3; k++)
            if (rmax[k] > PHOTOROD_EPS * s->rmag[k]) noise = 0;
        if (noise) return PR_OK;
        last = worst;
        /* threshold 0: the scaled system has legitimately tiny pivots (the
         * tension behind a large inertia block); a truly singular one shows
         * up as a step Newton cannot use */
        rc = pr_band_factor_tol(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, PHOTOROD_R(0));
        *iters = it + 1;
        if (rc != PR_OK) return rc;
        rc = pr_band_solve(s->N, s->kl, s->ku, s->ab, s->ldab, s->ipiv, s->r, s->N, 1);
        if (rc != PR_OK) return rc;
        if (!c->dynamic && s->F_imp == PHOTOROD_R(0)) pr__project_out_null_mode(s);
        rc = pr__apply_update(s, &step);
        PHOTOROD_TRACE_NEWTON(-1, step, PHOTOROD_R(0), s->tol);
        if (rc < 0) return rc;
        if (rc == PR_OK && step < s->tol) return PR_OK;
    }
    return PR_ERR_NEWTON;
}

/* the clamps at fraction f of the current pr_step: positions linear, frames
 * along the geodesic qs exp(f log(qs* qe)) */
static void pr__clamps_at(pr_sim *s, pr_real f)
{
    int e;
    for (e = 0; e < 2; e++) {
        pr_vec3 lg = pr_q_log(pr_q_mul(pr_q_conj(s->qcs[e]), s->qc_to[e]));
        s->xcu[e] = pr_v3_add(s->xcs[e], pr_v3_scale(pr_v3_sub(s->xc_to[e], s->xcs[e]), f));
        s->qcu[e] = pr_q_normalize(pr_q_mul(s->qcs[e], pr_q_exp(pr_v3_scale(lg, f))));
    }
}

/* accept the Newton solution of a dynamic step: shift the history */
static void pr__commit_dynamic(pr_sim *s, const pr__coef *c)
{
    int i;
    for (i = 0; i <= s->n; i++) {
        pr_vec3 vn = pr__new_velocity(s, c, i);
        s->x1[i] = s->x[i]; s->v1[i] = s->v[i];
        s->x[i] = s->xt[i]; s->v[i] = vn;
        s->Fnc[i] = s->Fnew[i];
    }
    for (i = 0; i < s->n; i++) {
        pr_vec3 wn = pr__new_omega(s, c, i);
        s->q1[i] = s->q[i]; s->w1[i] = s->w[i];
        s->q[i] = s->qt[i]; s->w[i] = wn;
        s->lam[i] = s->lt[i];
        s->Tnc[i] = s->Tnew[i];
    }
    s->hd->t += c->dt;
    s->hd->dt_prev = c->dt;
    s->hd->have_prev = 1;
    s->hd->xc[0] = s->xcu[0]; s->hd->xc[1] = s->xcu[1];
    s->hd->qc[0] = s->qcu[0]; s->hd->qc[1] = s->qcu[1];
}

/* accept a static solution: at rest, no history */
static void pr__commit_static(pr_sim *s)
{
    int i;
    for (i = 0; i <= s->n; i++) {
        s->x[i] = s->x1[i] = s->xt[i];
        s->v[i] = s->v1[i] = s->Fnc[i] = pr_v3(0, 0, 0);
    }
    for (i = 0; i < s->n; i++) {
        s->q[i] = s->q1[i] = s->qt[i];
        s->w[i] = s->w1[i] = pr_v3(0, 0, 0);
        s->lam[i] = s->lt[i];
        s->Tnc[i] = s->Tnew[i];
    }
    s->hd->have_prev = 0;
    s->hd->xc[0] = s->xcu[0]; s->hd->xc[1] = s->xcu[1];
    s->hd->qc[0] = s->qcu[0]; s->hd->qc[1] = s->qcu[1];
}

static int pr__state_finite(const pr_sim *s)
{
    int i;
    for (i = 0; i <= s->n; i++)
        if (!pr__v3_finite(s->x[i]) || !pr__v3_finite(s->v[i])) return 0;
    for (i = 0; i < s->n; i++)
        if (!pr__v3_finite(s->w[i]) || !pr__v3_finite(s->lam[i]) || !pr__finite(s->q[i].w) ||
            !pr__finite(s->q[i].x) || !pr__finite(s->q[i].y) || !pr__finite(s->q[i].z))
            return 0;
    return 1;
}

/* one step from the committed state, clamps at fraction f1 of the pr_step */
static int pr__try_step(pr_sim *s, pr_real dt, pr_real f1)
{
    pr__coef c = pr__coef_dynamic(s, dt);
    int it, rc;
    pr__clamps_at(s, f1);
    pr__photo_predict(s, dt);
    s->k0 = s->kt;
    pr__trial_from_state(s);
    rc = pr__newton(s, &c, &it);
    s->st.newton_iters += it;
    s->st.total_newton += it;
    if (rc != PR_OK) { /* again with the tension regularised (a straight rod between clamps) */
        s->use_creg = 1;
        pr__trial_from_state(s);
        rc = pr__newton(s, &c, &it);
        s->use_creg = 0;
        s->st.newton_iters += it;
        s->st.total_newton += it;
    }
    s->k0 = s->kappa0;
    if (rc != PR_OK) return rc;
    pr__photo_commit(s); /* before the frames move on: lb_now is l(t) */
    pr__commit_dynamic(s, &c);
    s->st.total_steps++;
    return pr__state_finite(s) ? PR_OK : PR_ERR_NONFINITE;
}

/* advance from fraction f0 to f1 of the pr_step (length T): try in one go,
 * else in two halves, down to scene.substep_max halvings */
static int pr__advance(pr_sim *s, pr_real T, pr_real f0, pr_real f1, int depth)
{
    int rc;
    unsigned char *save = 0;
    (void)save;
    rc = pr__try_step(s, T * (f1 - f0), f1);
    if (rc == PR_OK) { s->st.substeps++; return PR_OK; }
    if (depth >= s->sc.substep_max) return rc;
    if (depth == 0) s->st.total_substeps++;
    rc = pr__advance(s, T, f0, PHOTOROD_R(0.5) * (f0 + f1), depth + 1);
    if (rc != PR_OK) return rc;
    return pr__advance(s, T, PHOTOROD_R(0.5) * (f0 + f1), f1, depth + 1);
}

static int pr__fail(pr_sim *s, int rc, const char *detail)
{
    if (s) { s->err = rc; s->detail = detail; }
    return rc;
}

PHOTOROD_DEF int pr_step(pr_sim *s, pr_real dt)
{
    int rc, e;
    if (!s) return PR_ERR_ARG;
    if (!pr__finite(dt) || !(dt > PHOTOROD_R(0))) return pr__fail(s, PR_ERR_DT, "pr_step: dt");
    s->st.newton_iters = 0;
    s->st.substeps = 0;
    memcpy(s->backup, s->state, s->state_bytes);
    for (e = 0; e < 2; e++) { s->xcs[e] = s->hd->xc[e]; s->qcs[e] = s->hd->qc[e]; }
    rc = pr__advance(s, dt, PHOTOROD_R(0), PHOTOROD_R(1), 0);
    if (rc != PR_OK) {
        memcpy(s->state, s->backup, s->state_bytes);
        return pr__fail(s, rc, "pr_step: Newton failed at the smallest sub-step");
    }
    s->err = PR_OK;
    return PR_OK;
}

/* static equilibrium with the clamps where they are now */
static int pr__static_solve(pr_sim *s, int *iters)
{
    pr__coef c = pr__coef_static();
    int rc, more;
    pr__trial_from_state(s);
    rc = pr__newton(s, &c, iters);
    if (rc != PR_OK) { /* again with the tension regularised (a straight rod between clamps) */
        s->use_creg = 1;
        pr__trial_from_state(s);
        rc = pr__newton(s, &c, &more);
        s->use_creg = 0;
        *iters += more;
    }
    s->st.newton_iters += *iters;
    s->st.total_newton += *iters;
    if (rc != PR_OK) return rc;
    pr__commit_static(s);
    return pr__state_finite(s) ? PR_OK : PR_ERR_NONFINITE;
}

PHOTOROD_DEF int pr_equilibrium(pr_sim *s)
{
    int rc, it, e;
    if (!s) return PR_ERR_ARG;
    if (s->sc.bc == PR_BC_FREE_FREE) return pr__fail(s, PR_ERR_BC, "pr_equilibrium: a free-free rod has no equilibrium");
    s->st.newton_iters = 0;
    memcpy(s->backup, s->state, s->state_bytes);
    for (e = 0; e < 2; e++) { s->xcu[e] = s->xc_to[e]; s->qcu[e] = s->qc_to[e]; }
    rc = pr__static_solve(s, &it);
    if (rc != PR_OK) {
        memcpy(s->state, s->backup, s->state_bytes);
        return pr__fail(s, rc, "pr_equilibrium: Newton failed");
    }
    s->err = PR_OK;
    return PR_OK;
}

/* A start off the straight line for the continuation: the first clamped
 * buckling mode w = A (1 - cos(2 pi s / L)) / 2 toward +Y, with the amplitude
 * A = (2/pi) sqrt(L Delta) that shortens it by Delta = p (1 - Lb) L to first
 * order; the nodes follow from the tangents, so the constraints hold. (From
 * the exactly straight rod Newton cannot shorten it: the shortening is of
 * second order in the deflection.) */
static void pr__buckled_guess(pr_sim *s, pr_real p)
{
    pr_real Delta = p * (PHOTOROD_R(1) - s->sc.Lb) * s->sc.L, A, k = PHOTOROD_R(2) * PHOTOROD_PI / s->sc.L;
    int i;
    if (!(Delta > PHOTOROD_R(0))) return;
    A = PHOTOROD_R(2) / PHOTOROD_PI * PHOTOROD_SQRT(s->sc.L * Delta);
    for (i = 0; i < s->n; i++) {
        pr_real sm = ((pr_real)i + PHOTOROD_R(0.5)) * s->h;
        pr_real ang = PHOTOROD_ATAN2(PHOTOROD_R(0.5) * A * k * PHOTOROD_SIN(k * sm), PHOTOROD_R(1));
        s->q[i] = s->q1[i] = pr_q_mul(pr_q_axis_angle(pr_v3(0, 0, 1), ang), pr__q_reference());
        s->x[i + 1] = s->x1[i + 1] = pr_v3_add(s->x[i], pr_v3_scale(pr_q_rotate(s->q[i], pr_v3(0, 0, 1)), s->h));
    }
}

/* Pre-stress, PHYSICS.md section 5: parameter p from 0 to 1 moves the s = L
 * clamp to (L (1 - p (1 - Lb)), 0, 0) and turns it by p phi about +X; a load
 * 1e-3 of the Euler load at the middle node, along +Y, picks the +Y branch and
 * is removed for the final solve. Steps grow when Newton is fast and halve
 * when it fails. */
PHOTOROD_DEF int pr_prestress(pr_sim *s)
{
    pr_real p = PHOTOROD_R(0), dp = PHOTOROD_R(1) / PHOTOROD_R(16), dp_max = PHOTOROD_R(0.25), Bmin, scale;
    int rc = PR_OK, it, i;
    if (!s) return PR_ERR_ARG;
    if (s->sc.bc != PR_BC_CLAMPED_CLAMPED) return pr__fail(s, PR_ERR_BC, "pr_prestress: needs bc clamped-clamped");
    pr__set_straight(s);
    pr__buckled_guess(s, PHOTOROD_R(1) / PHOTOROD_R(16));
    s->st.newton_iters = 0;
    Bmin = s->B[0] < s->B[1] ? s->B[0] : s->B[1];
    /* the imperfection load; none for Lb = 1, where an inextensible rod
     * between the clamps cannot deflect and would need infinite tension */
    s->F_imp = s->sc.Lb < PHOTOROD_R(1)
                   ? PHOTOROD_R(1e-3) * PHOTOROD_R(4) * PHOTOROD_PI * PHOTOROD_PI * Bmin / (s->sc.L * s->sc.L)
                   : PHOTOROD_R(0);
    /* at most 30 degrees of end rotation per load step: each joint must
     * follow the clamp continuously (a quaternion does not tell a turn by
     * 2 pi from none) */
    if (PHOTOROD_FABS(s->sc.phi) * dp_max > PHOTOROD_PI / PHOTOROD_R(6))
        dp_max = PHOTOROD_PI / PHOTOROD_R(6) / PHOTOROD_FABS(s->sc.phi);
    if (dp > dp_max) dp = dp_max;
    s->xcu[0] = s->hd->xc[0]; s->qcu[0] = s->hd->qc[0];
    while (p < PHOTOROD_R(1)) {
        pr_real pn = p + dp > PHOTOROD_R(1) ? PHOTOROD_R(1) : p + dp;
        pr_real xend = s->sc.L * (PHOTOROD_R(1) - pn * (PHOTOROD_R(1) - s->sc.Lb));
        s->xcu[1] = pr_v3(xend, 0, 0);
        s->qcu[1] = pr_q_mul(pr_q_axis_angle(pr_v3(1, 0, 0), pn * s->sc.phi), pr__q_reference());
        /* predictor: shrink the current shape along X to the new end */
        memcpy(s->backup, s->state, s->state_bytes);
        scale = xend / s->hd->xc[1].x;
        for (i = 0; i <= s->n; i++) s->x[i].x *= scale;
        rc = pr__static_solve(s, &it);
        if (rc == PR_OK) {
            p = pn;
            if (it <= 6) dp = dp * PHOTOROD_R(1.5) > dp_max ? dp_max : dp * PHOTOROD_R(1.5);
        } else {
            memcpy(s->state, s->backup, s->state_bytes);
            dp *= PHOTOROD_R(0.5);
            if (dp < PHOTOROD_R(1e-5)) break;
        }
    }
    s->F_imp = PHOTOROD_R(0);
    if (rc == PR_OK) rc = pr__static_solve(s, &it);
    if (rc != PR_OK) {
        pr__set_straight(s);
        return pr__fail(s, rc, "pr_prestress: continuation failed");
    }
    s->xc_to[0] = s->hd->xc[0]; s->xc_to[1] = s->hd->xc[1];
    s->qc_to[0] = s->hd->qc[0]; s->qc_to[1] = s->hd->qc[1];
    s->hd->t = PHOTOROD_R(0);
    s->err = PR_OK;
    return PR_OK;
}

/* ==== accessors ============================================================ */
PHOTOROD_DEF pr_real pr_time(const pr_sim *s) { return s ? s->hd->t : PHOTOROD_R(0); }
PHOTOROD_DEF int pr_segments(const pr_sim *s) { return s ? s->n : 0; }
PHOTOROD_DEF const pr_scene *pr_sim_scene(const pr_sim *s) { return s ? &s->sc : 0; }

static void pr__v3_out(const pr_vec3 *v, int count, pr_real *out)
{
    int i;
    for (i = 0; i < count; i++) { out[3 * i] = v[i].x; out[3 * i + 1] = v[i].y; out[3 * i + 2] = v[i].z; }
}
PHOTOROD_DEF int pr_nodes(const pr_sim *s, pr_real *xyz)
{
    if (!s || !xyz) return PR_ERR_ARG;
    pr__v3_out(s->x, s->n + 1, xyz);
    return PR_OK;
}
PHOTOROD_DEF int pr_velocities(const pr_sim *s, pr_real *v)
{
    if (!s || !v) return PR_ERR_ARG;
    pr__v3_out(s->v, s->n + 1, v);
    return PR_OK;
}
PHOTOROD_DEF int pr_angular_velocities(const pr_sim *s, pr_real *w)
{
    if (!s || !w) return PR_ERR_ARG;
    pr__v3_out(s->w, s->n, w);
    return PR_OK;
}
PHOTOROD_DEF int pr_frames(const pr_sim *s, pr_quat *q)
{
    if (!s || !q) return PR_ERR_ARG;
    memcpy(q, s->q, (size_t)s->n * sizeof(pr_quat));
    return PR_OK;
}
PHOTOROD_DEF int pr_internal_forces(const pr_sim *s, pr_vec3 *f)
{
    if (!s || !f) return PR_ERR_ARG;
    memcpy(f, s->lam, (size_t)s->n * sizeof(pr_vec3));
    return PR_OK;
}
PHOTOROD_DEF int pr_curvatures(const pr_sim *s, pr_vec3 *kappa, pr_vec3 *kappa0)
{
    int j;
    if (!s) return PR_ERR_ARG;
    for (j = 0; j <= s->n; j++) {
        pr_quat qa, qb;
        int ia, ib;
        pr_real ell;
        pr__joint jt;
        if (kappa0) kappa0[j] = s->kappa0[j];
        if (!kappa) continue;
        if (!pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell)) { kappa[j] = pr_v3(0, 0, 0); continue; }
        pr__joint_eval(s, qa, qb, ell, s->kappa0[j], 0, &jt);
        kappa[j] = jt.kappa;
    }
    return PR_OK;
}
PHOTOROD_DEF int pr_set_kappa0(pr_sim *s, const pr_vec3 *k0)
{
    int j;
    if (!s || !k0) return PR_ERR_ARG;
    for (j = 0; j <= s->n; j++)
        if (!pr__v3_finite(k0[j])) return pr__fail(s, PR_ERR_VALUE, "pr_set_kappa0: not finite");
    memcpy(s->kappa0, k0, (size_t)(s->n + 1) * sizeof(pr_vec3));
    return PR_OK;
}
PHOTOROD_DEF int pr_end_reactions(const pr_sim *s, pr_vec3 *F0, pr_vec3 *M0, pr_vec3 *FL, pr_vec3 *ML)
{
    int n;
    if (!s) return PR_ERR_ARG;
    n = s->n;
    /* node balance: clamp force = -(internal force + drag share) */
    if (F0) *F0 = s->clamped[0] ? pr_v3_scale(pr_v3_add(s->lam[0], s->Fnc[0]), -1) : pr_v3(0, 0, 0);
    if (FL) *FL = s->clamped[1] ? pr_v3_sub(s->lam[n - 1], s->Fnc[n]) : pr_v3(0, 0, 0);
    if (M0) {
        pr__joint jt;
        *M0 = pr_v3(0, 0, 0);
        if (s->clamped[0]) {
            pr__joint_eval(s, s->hd->qc[0], s->q[0], PHOTOROD_R(0.5) * s->h, s->kappa0[0], 0, &jt);
            *M0 = pr_q_rotate(s->q[0], jt.Tb);
        }
    }
    if (ML) {
        pr__joint jt;
        *ML = pr_v3(0, 0, 0);
        if (s->clamped[1]) {
            pr__joint_eval(s, s->q[n - 1], s->hd->qc[1], PHOTOROD_R(0.5) * s->h, s->kappa0[n], 0, &jt);
            *ML = pr_q_rotate(s->q[n - 1], jt.Ta);
        }
    }
    return PR_OK;
}
PHOTOROD_DEF int pr_set_clamp(pr_sim *s, int end, pr_vec3 pos, pr_quat q)
{
    if (!s || end < 0 || end > 1) return PR_ERR_ARG;
    if (!pr__v3_finite(pos) || !pr__finite(q.w) || !pr__finite(q.x) || !pr__finite(q.y) || !pr__finite(q.z) ||
        !(pr_q_norm(q) > PHOTOROD_R(0)))
        return pr__fail(s, PR_ERR_VALUE, "pr_set_clamp: position or frame not finite");
    s->xc_to[end] = pos;
    s->qc_to[end] = pr_q_normalize(q);
    return PR_OK;
}
PHOTOROD_DEF int pr_energies(const pr_sim *s, pr_real *elastic, pr_real *kin_t, pr_real *kin_r)
{
    int i, j;
    pr_real V = 0, T = 0, W = 0;
    if (!s) return PR_ERR_ARG;
    for (j = 0; j <= s->n; j++) {
        pr_quat qa, qb;
        int ia, ib;
        pr_real ell;
        pr__joint jt;
        if (!pr__joint_slot(s, s->q, s->hd->qc, j, &qa, &qb, &ia, &ib, &ell)) continue;
        pr__joint_eval(s, qa, qb, ell, s->kappa0[j], 0, &jt);
        V += jt.energy;
    }
    /* the kinetic energy the model carries: none for the inertia it leaves out */
    for (i = 0; i <= s->n; i++) T += PHOTOROD_R(0.5) * pr__node_mass(s, i) * pr_v3_dot(s->v[i], s->v[i]);
    for (i = 0; i < s->n; i++) {
        pr_real Jd[3];
        Jd[0] = s->jline[0] * s->h; Jd[1] = s->jline[1] * s->h; Jd[2] = s->jline[2] * s->h;
        W += PHOTOROD_R(0.5) * pr_v3_dot(s->w[i], pr__v3_mulc(s->w[i], Jd));
    }
    if (elastic) *elastic = V;
    if (kin_t) *kin_t = T;
    if (kin_r) *kin_r = W;
    return PR_OK;
}
PHOTOROD_DEF int pr_set_state(pr_sim *s, const pr_real *xyz, const pr_quat *q, const pr_real *v, const pr_real *w)
{
    int i;
    if (!s || !xyz || !q) return PR_ERR_ARG;
    for (i = 0; i < 3 * (s->n + 1); i++)
        if (!pr__finite(xyz[i]) || (v && !pr__finite(v[i]))) return pr__fail(s, PR_ERR_VALUE, "pr_set_state: not finite");
    for (i = 0; i < s->n; i++)
        if (!pr__finite(q[i].w) || !pr__finite(q[i].x) || !pr__finite(q[i].y) || !pr__finite(q[i].z) ||
            !(pr_q_norm(q[i]) > PHOTOROD_R(0)) || (w && (!pr__finite(w[3 * i]) || !pr__finite(w[3 * i + 1]) ||
                                                      !pr__finite(w[3 * i + 2]))))
            return pr__fail(s, PR_ERR_VALUE, "pr_set_state: not finite");
    for (i = 0; i <= s->n; i++) {
        s->x[i] = s->x1[i] = pr_v3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        s->v[i] = s->v1[i] = v ? pr_v3(v[3 * i], v[3 * i + 1], v[3 * i + 2]) : pr_v3(0, 0, 0);
        s->Fnc[i] = pr_v3(0, 0, 0);
    }
    for (i = 0; i < s->n; i++) {
        s->q[i] = s->q1[i] = pr_q_normalize(q[i]);
        s->w[i] = s->w1[i] = w ? pr_v3(w[3 * i], w[3 * i + 1], w[3 * i + 2]) : pr_v3(0, 0, 0);
    }
    /* forces at the new state, for the trapezoidal part of the next step */
    {
        pr__coef c = pr__coef_static();
        int e;
        for (e = 0; e < 2; e++) { s->xcu[e] = s->hd->xc[e]; s->qcu[e] = s->hd->qc[e]; }
        pr__trial_from_state(s);
        pr__assemble(s, &c, 0);
        memcpy(s->Tnc, s->Tnew, (size_t)s->n * sizeof(pr_vec3));
    }
    s->hd->have_prev = 0;
    return PR_OK;
}
PHOTOROD_DEF int pr_get_stats(const pr_sim *s, pr_stats *st)
{
    if (!s || !st) return PR_ERR_ARG;
    *st = s->st;
    return PR_OK;
}
PHOTOROD_DEF int pr_last_error(const pr_sim *s, const char **detail)
{
    if (!s) return PR_ERR_ARG;
    if (detail) *detail = s->detail ? s->detail : "";
    return s->err;
}

/* ==== motion analysis (PHYSICS.md section 7) ============================== */
PHOTOROD_DEF const char *pr_motion_name(int motion)
{
    switch (motion) {
    case PR_MOTION_STATIONARY: return "photo-stationary";
    case PR_MOTION_FLAPPING: return "flapping";
    case PR_MOTION_WHIRLING: return "whirling";
    case PR_MOTION_COUPLED: return "coupled-flapping-whirling";
    case PR_MOTION_IRREGULAR: return "irregular";
    default: return "unknown";
    }
}

PHOTOROD_DEF int pr_radial_distance(const pr_sim *s, pr_real *r)
{
    int i;
    if (!s || !r) return PR_ERR_ARG;
    for (i = 0; i <= s->n; i++) r[i] = PHOTOROD_SQRT(s->x[i].y * s->x[i].y + s->x[i].z * s->x[i].z);
    return PR_OK;
}

PHOTOROD_DEF int pr_motion_init(pr_motion *m, const pr_sim *s, int node, pr_real t_transient)
{
    if (!m || !s || node > s->n || !pr__finite(t_transient)) return PR_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->node = node < 0 ? s->n / 2 : node;
    m->t_transient = t_transient;
    /* at rest: slower than a thousandth of L per tau */
    m->speed_tol = PHOTOROD_R(1e-3) * s->sc.L / s->sc.tau;
    return PR_OK;
}

static void pr__motion_event(pr_motion_events *e, pr_real t, pr_vec3 integral)
{
    int k = e->count % PR_MOTION_EVENTS;
    e->t[k] = t;
    e->integral[k] = integral;
    e->count++;
}

PHOTOROD_DEF int pr_motion_update(pr_motion *m, const pr_sim *s, const pr_vec3 *quantity)
{
    pr_vec3 p;
    pr_real t, r, a_prev, da, speed = PHOTOROD_R(0), ymean;
    int i;
    if (!m || !s || m->node > s->n) return PR_ERR_ARG;
    p = s->x[m->node];
    t = s->hd->t;
    for (i = 0; i <= s->n; i++) {
        pr_real v = pr_v3_norm(s->v[i]);
        if (v > speed) speed = v;
    }
    m->speed_last = speed;
    r = PHOTOROD_SQRT(p.y * p.y + p.z * p.z);
    if (!m->started) {
        m->started = 1;
        m->t = t; m->p_prev = p; m->y_prev = p.y;
        if (quantity) m->q_prev = *quantity;
        m->r_min = m->r_max = r;
        return PR_OK;
    }
    /* the turn between the two radial vectors, in (-pi, pi] */
    da = PHOTOROD_ATAN2(m->p_prev.y * p.z - m->p_prev.z * p.y, m->p_prev.y * p.y + m->p_prev.z * p.z);
    a_prev = m->angle;
    m->angle += da;
    /* trapezoidal integral of the quantity */
    if (quantity) {
        m->integral = pr_v3_add(m->integral, pr_v3_scale(pr_v3_add(*quantity, m->q_prev), PHOTOROD_R(0.5) * (t - m->t)));
        m->q_prev = *quantity;
    }
    /* running mean of y (time-weighted) */
    m->y_mean_sum += PHOTOROD_R(0.5) * (p.y + m->p_prev.y) * (t - m->t);
    m->y_mean_t += t - m->t;
    ymean = m->y_mean_t > PHOTOROD_R(0) ? m->y_mean_sum / m->y_mean_t : PHOTOROD_R(0);
    if (t >= m->t_transient) {
        pr_real turn = PHOTOROD_R(2) * PHOTOROD_PI;
        if (m->turns.count == 0 && m->flaps.count == 0 && m->r_min == m->r_max) {
            m->turns_at_transient = m->angle;
            m->angle_last_turn = m->angle;
            m->r_min = m->r_max = r;
        }
        if (r < m->r_min) m->r_min = r;
        if (r > m->r_max) m->r_max = r;
        /* a full turn in either sense since the last one */
        if (PHOTOROD_FABS(m->angle - m->angle_last_turn) >= turn) {
            pr_real sgn = m->angle > m->angle_last_turn ? PHOTOROD_R(1) : PHOTOROD_R(-1);
            pr_real target = m->angle_last_turn + sgn * turn;
            pr_real f = (target - a_prev) / (m->angle - a_prev);
            pr__motion_event(&m->turns, m->t + f * (t - m->t), m->integral);
            m->angle_last_turn = target;
        }
        /* y crossing its mean upward */
        if (m->y_prev < ymean && p.y >= ymean) {
            pr_real f = (ymean - m->y_prev) / (p.y - m->y_prev);
            pr__motion_event(&m->flaps, m->t + f * (t - m->t), m->integral);
        }
    } else {
        m->turns_at_transient = m->angle;
        m->angle_last_turn = m->angle;
        m->r_min = m->r_max = r;
    }
    m->y_prev = p.y;
    m->p_prev = p;
    m->t = t;
    return PR_OK;
}

/* frequency and its spread from the recorded events (whole periods) */
static int pr__motion_periods(const pr_motion_events *e, pr_motion_result *res)
{
    int n = e->count < PR_MOTION_EVENTS ? e->count : PR_MOTION_EVENTS, k, first = e->count - n;
    pr_real sum = PHOTOROD_R(0), sum2 = PHOTOROD_R(0), t0, t1, mean;
    if (n < 2) return 0;
    for (k = 1; k < n; k++) {
        pr_real a = e->t[(first + k - 1) % PR_MOTION_EVENTS], b = e->t[(first + k) % PR_MOTION_EVENTS];
        pr_real f = PHOTOROD_R(1) / (b - a);
        sum += f; sum2 += f * f;
    }
    t0 = e->t[first % PR_MOTION_EVENTS];
    t1 = e->t[(first + n - 1) % PR_MOTION_EVENTS];
    res->periods = n - 1;
    res->t_first = t0; res->t_last = t1;
    res->frequency = (pr_real)(n - 1) / (t1 - t0);
    mean = sum / (pr_real)(n - 1);
    res->frequency_spread = PHOTOROD_SQRT(PHOTOROD_FABS(sum2 / (pr_real)(n - 1) - mean * mean));
    res->mean_quantity = pr_v3_scale(pr_v3_sub(e->integral[(first + n - 1) % PR_MOTION_EVENTS],
                                               e->integral[first % PR_MOTION_EVENTS]), PHOTOROD_R(1) / (t1 - t0));
    return 1;
}

/* Classification: at rest if the fastest node is slower than speed_tol;
 * turning if at least two full turns after the transient, then whirling when
 * the radius holds within 10% (coupled flapping-whirling otherwise); flapping
 * if y crosses its mean periodically with less than half a turn net;
 * irregular if moving otherwise, or if the periods spread by more than 10%. */
PHOTOROD_DEF int pr_motion_get(const pr_motion *m, pr_motion_result *res)
{
    pr_real turns;
    if (!m || !res) return PR_ERR_ARG;
    memset(res, 0, sizeof *res);
    turns = (m->angle - m->turns_at_transient) / (PHOTOROD_R(2) * PHOTOROD_PI);
    res->whirl_turns = turns;
    res->radius_min = m->r_min;
    res->radius_max = m->r_max;
    res->speed_end = m->speed_last;
    res->motion = PR_MOTION_UNKNOWN;
    if (!m->started || m->t < m->t_transient) return PR_OK;
    if (m->speed_last < m->speed_tol) { res->motion = PR_MOTION_STATIONARY; return PR_OK; }
    if (PHOTOROD_FABS(turns) >= PHOTOROD_R(2) && pr__motion_periods(&m->turns, res)) {
        res->motion = (m->r_max - m->r_min) <= PHOTOROD_R(0.1) * m->r_max ? PR_MOTION_WHIRLING : PR_MOTION_COUPLED;
    } else if (PHOTOROD_FABS(turns) < PHOTOROD_R(0.5) && m->flaps.count >= 3 && pr__motion_periods(&m->flaps, res)) {
        res->motion = PR_MOTION_FLAPPING;
    } else {
        if (!pr__motion_periods(&m->flaps, res)) pr__motion_periods(&m->turns, res);
        res->motion = PR_MOTION_IRREGULAR;
        return PR_OK;
    }
    if (res->frequency_spread > PHOTOROD_R(0.1) * res->frequency) res->motion = PR_MOTION_IRREGULAR;
    return PR_OK;
}
