
/* ---- the scene: every parameter of a simulation ---------------------------
 * A plain struct, SI units, angles in radians. pr_scene_default() fills it
 * with PHYSICS.md section 8 values and the seed's Fig. 2 scene;
 * pr_scene_set() sets any field by name from text (angles in degrees there). */
enum { PR_BC_CLAMPED_CLAMPED = 0, PR_BC_CLAMPED_FREE = 1, PR_BC_FREE_FREE = 2 };
enum { PR_STEPPER_EULER = 0, PR_STEPPER_BDF2 = 1, PR_STEPPER_TRAPEZOID = 2 };
enum { PR_INERTIA_FULL = 0, PR_INERTIA_TRANSLATIONAL = 1, PR_INERTIA_NONE = 2 };
enum { PR_LIGHT_REDUCED = 0, PR_LIGHT_FULL = 1, PR_LIGHT_OFF = 2 };
enum { PR_KINETICS_LINEAR = 0, PR_KINETICS_SATURATING = 1 };

typedef struct pr_scene {
    int n;              /* segments (joints at their ends), 32; 2 .. 100000 */
    pr_real L;          /* [m] fiber length, 15e-3 */
    pr_real D;          /* [m] diameter of a circular section, 15e-6 */
    int section;        /* PR_SECTION_CIRCLE or PR_SECTION_RECT, circle */
    pr_real width;      /* [m] rectangle width b along d2, 15e-6 */
    pr_real thickness;  /* [m] rectangle thickness h along d1, 15e-6 */
    pr_real E;          /* [Pa] Young's modulus, 4e9 */
    pr_real nu;         /* [-] Poisson ratio (G = E / (2 (1 + nu))), 0.5 */
    pr_real rho;        /* [kg/m^3] density, 1200 */
    pr_real Lb;         /* [-] end-to-end distance / L after pre-stress, 0.9 */
    pr_real phi;        /* [rad] pre-twist of the s = L end about +X, 60 deg */
    pr_real intensity;  /* [W/m^2] light intensity Lambda, 300 */
    pr_real psi1;       /* [rad] light angle to +X, 30 deg */
    pr_real psi2;       /* [rad] light azimuth about X from the XY plane, 20 deg */
    pr_real alpha;      /* [m^2/W] cis production per intensity, 1e-3 */
    pr_real tau;        /* [s] cis lifetime, 0.1 */
    pr_real lambda;     /* [-] cis strain per cis fraction, 0.05 */
    pr_real depth;      /* [m] Beer's-law penetration depth d, 0.56e-6 */
    pr_real mu;         /* [Pa s] fluid viscosity (0 = vacuum), 1e-3 (water) */
    pr_real bead_drag;  /* [N s/m] bead drag C_b (identity times this), 1 */
    int bc;             /* PR_BC_*, clamped-clamped */
    pr_real dt;         /* [s] time step the examples use, 1e-3 */
    pr_real t_end;      /* [s] simulated time the examples run, 2 */
    int stepper;        /* PR_STEPPER_*, bdf2 */
    pr_real rho_inf;    /* [-] bdf2 only: spectral radius at infinite stiffness, 0
                           (= BDF2, strongest damping of unresolved modes) .. 1
                           (= trapezoid, none); second order for every value */
    int inertia;        /* PR_INERTIA_*, full */
    int light_model;    /* PR_LIGHT_*, reduced */
    int kinetics;       /* PR_KINETICS_*, linear */
    int newton_max;     /* Newton iterations per (sub-)step before it is split, 25 */
    pr_real newton_tol; /* [-] Newton stops when the scaled update is below this;
                           0 = automatic (1e-9 double, 1e-4 float) */
    int substep_max;    /* halvings of a failing step before PR_ERR_NEWTON, 8 */
    /* the light's time profile and mask (PHYSICS.md section 4 gives steady,
     * uniform light: these default to that) */
    pr_real light_t_on;     /* [s] the light switches on at this time, 0 */
    pr_real light_duration; /* [s] and stays on this long; 0 = for ever */
    pr_real light_ramp;     /* [s] linear ramp from 0 to full after switching on, 0 */
    pr_real pulse_period;   /* [s] square pulses of this period; 0 = steady */
    pr_real pulse_duty;     /* [-] fraction of each period the light is on, 0.5 */
    pr_real spot_center;    /* [-] centre of a lit spot along s, as s/L, 0.5 */
    pr_real spot_width;     /* [-] its width as a fraction of L; 0 = the whole fiber */
    /* resolution of the cross-section rule of light_model full (see
     * pr_section_quad_opts): Gauss points per skin panel, in the core, and
     * angular points of a circle (even) */
    int quad_skin;          /* 6 */
    int quad_core;          /* 6 */
    int quad_theta;         /* 16 */
} pr_scene;

PHOTOROD_DEF pr_scene pr_scene_default(void);
/* Set one parameter from text: `key` as listed above (plus `bc` names
 * clamped-clamped | clamped-free | free-free, `section` circle | square | rect,
 * `stepper` euler | bdf2 | trapezoid, `inertia` full | translational | none,
 * `light_model` reduced | full | off, `kinetics` linear | saturating); angles in
 * degrees. Returns PR_OK, PR_ERR_KEY (unknown key), PR_ERR_VALUE (malformed,
 * not finite, or out of range; the scene is left unchanged) or PR_ERR_ARG. */
PHOTOROD_DEF int pr_scene_set(pr_scene *sc, const char *key, const char *value);
/* Check the whole scene: PR_OK or PR_ERR_SCENE; *field (if not NULL) names
 * the first offending field. */
PHOTOROD_DEF int pr_scene_check(const pr_scene *sc, const char **field);
/* The names pr_scene_set knows, NULL-terminated, for help texts. */
PHOTOROD_DEF const char *const *pr_scene_keys(void);
PHOTOROD_DEF const char *pr_error_string(int err);

/* ---- the simulation ------------------------------------------------------
 * Discretisation (PHYSICS.md sections 2, 3): n segments of length h = L/n,
 * each with a unit-quaternion frame q_i at its midpoint; n+1 nodes x_i.
 * Constraints x_{i+1} - x_i = h d3(q_i) (inextensible, unshearable) carry
 * multipliers lambda_i = the internal force n in segment i (lab frame,
 * positive = tension). Joints j = 1..n-1 between segments j-1 and j, and at
 * a clamped end a half-length joint between the clamp frame and the end
 * segment (j = 0 and j = n), carry m = B (kappa - kappa0). */
typedef struct pr_sim pr_sim;

/* Bytes pr_sim_init needs for this scene; 0 if the scene is invalid. */
PHOTOROD_DEF size_t pr_sim_size(const pr_scene *sc);
/* Build a simulation in caller memory (no heap): the rod straight along +X
 * from the origin, d1 = e_Y, d2 = e_Z, d3 = e_X, at rest, t = 0. Returns NULL
 * and sets *err (PR_ERR_ARG, PR_ERR_SCENE, PR_ERR_MEMORY) on failure. The
 * memory must stay valid while the sim is used; nothing else is allocated. */
PHOTOROD_DEF pr_sim *pr_sim_init(void *mem, size_t bytes, const pr_scene *sc, int *err);
/* The same through PHOTOROD_MALLOC; release with pr_sim_destroy. */
PHOTOROD_DEF pr_sim *pr_sim_create(const pr_scene *sc, int *err);
PHOTOROD_DEF void pr_sim_destroy(pr_sim *sim);

/* Pre-stress (PHYSICS.md section 5): quasi-static continuation from straight
 * to end-to-end distance Lb L and twist phi, the s = L end moving, with an
 * imperfection toward +Y; leaves the rod clamped at rest, t = 0. Needs
 * clamped-clamped (PR_ERR_BC otherwise). On failure the sim is straight. */
PHOTOROD_DEF int pr_prestress(pr_sim *sim);
/* Advance by dt [s] (Newton on the banded system; a failing step is split
 * into halves up to scene.substep_max times). On error the state is exactly
 * as before the call. */
PHOTOROD_DEF int pr_step(pr_sim *sim, pr_real dt);
/* Static equilibrium with the current kappa0 and clamps (Newton from the
 * current shape); velocities are zeroed. */
PHOTOROD_DEF int pr_equilibrium(pr_sim *sim);

PHOTOROD_DEF pr_real pr_time(const pr_sim *sim);
PHOTOROD_DEF int pr_segments(const pr_sim *sim);
PHOTOROD_DEF const pr_scene *pr_sim_scene(const pr_sim *sim);
/* node positions [m], 3 (n+1) values x0 y0 z0 x1 ... */
PHOTOROD_DEF int pr_nodes(const pr_sim *sim, pr_real *xyz);
/* node velocities [m/s], 3 (n+1) values */
PHOTOROD_DEF int pr_velocities(const pr_sim *sim, pr_real *v);
/* segment frames, n quaternions (w x y z each) */
PHOTOROD_DEF int pr_frames(const pr_sim *sim, pr_quat *q);
/* internal force [N] of each segment, lab frame, n vectors */
PHOTOROD_DEF int pr_internal_forces(const pr_sim *sim, pr_vec3 *f);
/* curvature kappa and spontaneous curvature kappa0 [1/m] at the n+1 joint
 * slots (body components; slots 0 and n are the clamp joints, zero at a free
 * end); either pointer may be NULL */
PHOTOROD_DEF int pr_curvatures(const pr_sim *sim, pr_vec3 *kappa, pr_vec3 *kappa0);
/* set kappa0 at the n+1 joint slots (body components, 1/m) */
PHOTOROD_DEF int pr_set_kappa0(pr_sim *sim, const pr_vec3 *kappa0);
/* Force [N] and moment [N m] the clamps apply to the rod at s = 0 and s = L
 * (lab frame; moments about the end node). Any pointer may be NULL. */
PHOTOROD_DEF int pr_end_reactions(const pr_sim *sim, pr_vec3 *F0, pr_vec3 *M0, pr_vec3 *FL, pr_vec3 *ML);
/* Move a clamp (end 0: s = 0, end 1: s = L) to position [m] and frame q; it
 * takes effect at the end of the next step (prescribed motion). */
PHOTOROD_DEF int pr_set_clamp(pr_sim *sim, int end, pr_vec3 pos, pr_quat q);
/* Energies [J]: elastic (bending + twist), translational and rotational
 * kinetic. Any pointer may be NULL. */
PHOTOROD_DEF int pr_energies(const pr_sim *sim, pr_real *elastic, pr_real *kinetic_t, pr_real *kinetic_r);
/* Replace positions, frames and velocities (3(n+1), n, 3(n+1), 3n values;
 * v and w may be NULL for rest); the frames are renormalised, the history of
 * the multistep method is reset. Positions must satisfy the constraints to
 * the caller's accuracy (they are not projected). */
PHOTOROD_DEF int pr_set_state(pr_sim *sim, const pr_real *xyz, const pr_quat *q, const pr_real *v, const pr_real *w);
/* body angular velocities [rad/s], 3n values */
PHOTOROD_DEF int pr_angular_velocities(const pr_sim *sim, pr_real *w);
/* solver statistics of the last pr_step / pr_prestress / pr_equilibrium */
typedef struct pr_stats {
    int newton_iters;     /* Newton iterations of the last call, all sub-steps */
    int substeps;         /* sub-steps taken by the last pr_step (1 = none) */
    long total_newton;    /* since creation */
    long total_steps;     /* accepted (sub-)steps since creation */
    long total_substeps;  /* steps that had to be split */
} pr_stats;
PHOTOROD_DEF int pr_get_stats(const pr_sim *sim, pr_stats *st);
/* Light (PHYSICS.md section 4): propagation direction e_L of the scene's
 * (psi1, psi2), and the intensity factor in [0, 1] of the time profile and
 * spot at time t and arc length s. */
PHOTOROD_DEF pr_vec3 pr_light_direction(const pr_scene *sc);
PHOTOROD_DEF pr_real pr_light_factor(const pr_scene *sc, pr_real t, pr_real s);
/* photo-curvature coefficients gamma1, gamma2 [m/W] of the sim's section */
PHOTOROD_DEF int pr_photo_gamma(const pr_sim *sim, pr_real *gamma1, pr_real *gamma2);
/* the full model's cis fraction at the quadrature points of joint slot j
 * (count values, count = pr_cis_points(sim)); PR_ERR_ARG if light_model is
 * not full */
PHOTOROD_DEF int pr_cis_points(const pr_sim *sim);
PHOTOROD_DEF int pr_cis_fraction(const pr_sim *sim, int j, pr_real *nc);

/* last error of this sim and a short static text naming its cause */
PHOTOROD_DEF int pr_last_error(const pr_sim *sim, const char **detail);

/* ---- motion analysis (PHYSICS.md section 7) --------------------------------
 * A tracker the caller feeds after every step. It follows one node (the
 * midpoint by default): its whirl angle about X, atan2(z, y), unwrapped; its
 * radial distance sqrt(y^2 + z^2); upward crossings of y through its running
 * mean; full turns of the angle; the largest node speed. After t_transient
 * it keeps the times of those events (the last PR_MOTION_EVENTS of each) and,
 * if given, the running integral of a vector quantity (the propulsive force,
 * say) at each event, so averages over whole periods need no storage of the
 * series. pr_motion_result classifies the motion and measures its frequency. */
enum {
    PR_MOTION_UNKNOWN = 0,     /* too short a run to tell */
    PR_MOTION_STATIONARY = 1,  /* photo-stationary: the motion has died out */
    PR_MOTION_FLAPPING = 2,    /* planar oscillation through the axis, no net turn */
    PR_MOTION_WHIRLING = 3,    /* monotonic turning about X at a nearly fixed radius */
    PR_MOTION_COUPLED = 4,     /* turning while the radius swings by more than 10% */
    PR_MOTION_IRREGULAR = 5    /* moving, but neither periodic turning nor flapping */
};
#define PR_MOTION_EVENTS 64
typedef struct pr_motion_events {
    int count;                         /* events recorded (may exceed the ring) */
    pr_real t[PR_MOTION_EVENTS];       /* [s] event times, ring buffer */
    pr_vec3 integral[PR_MOTION_EVENTS];/* running integral of the quantity at each */
} pr_motion_events;
typedef struct pr_motion {
    int node;                 /* tracked node, n/2 */
    pr_real t_transient;      /* [s] events before this time are ignored */
    pr_real speed_tol;        /* [m/s] below this largest node speed it is at rest */
    /* running state */
    int started;
    pr_real t, angle, y_prev, y_mean_sum, y_mean_t, turns_at_transient, angle_last_turn;
    pr_real r_min, r_max, speed_last;
    pr_vec3 p_prev, integral, q_prev;
    pr_motion_events turns;   /* full turns of the whirl angle (either sense) */
    pr_motion_events flaps;   /* upward crossings of y through its mean */
} pr_motion;
typedef struct pr_motion_result {
    int motion;               /* PR_MOTION_* */
    pr_real frequency;        /* [Hz] 1 / mean period over whole periods */
    pr_real frequency_spread; /* [Hz] standard deviation of 1/period over them */
    int periods;              /* whole periods measured */
    pr_real t_first, t_last;  /* [s] the window of those periods */
    pr_vec3 mean_quantity;    /* average of the integrated quantity over the window */
    pr_real whirl_turns;      /* net turns of the tracked node about X after t_transient
                                 (sign: right-handed about +X) */
    pr_real radius_min, radius_max; /* [m] of the tracked node after t_transient */
    pr_real speed_end;        /* [m/s] largest node speed at the last update */
} pr_motion_result;
/* start tracking node (-1: the midpoint) of sim; events count after t_transient */
PHOTOROD_DEF int pr_motion_init(pr_motion *m, const pr_sim *sim, int node, pr_real t_transient);
/* feed the state after a step; quantity (may be NULL) is integrated in time */
PHOTOROD_DEF int pr_motion_update(pr_motion *m, const pr_sim *sim, const pr_vec3 *quantity);
PHOTOROD_DEF int pr_motion_get(const pr_motion *m, pr_motion_result *res);
PHOTOROD_DEF const char *pr_motion_name(int motion);
/* radial distance sqrt(y^2 + z^2) of every node from the X axis, n+1 values */
PHOTOROD_DEF int pr_radial_distance(const pr_sim *sim, pr_real *r);
