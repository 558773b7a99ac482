
/* ---- cross-sections: properties, photo-curvature, quadrature --------------
 * A section is a circle of radius R or a rectangle of thickness h along d1
 * and width b along d2 (a square is b == h). Body coordinates y1 along d1,
 * y2 along d2, origin at the centroid. SI units throughout.
 *
 *   pr_section s = pr_section_circle(7.5e-6);
 *   pr_section_props p;
 *   pr_section_properties(&s, 0.56e-6, 1e-3, 0.05, &p);  -> p.I1, p.gamma1 ...
 *
 * Photo-curvature (PHYSICS.md section 4): under light of body components
 * (Lambda1, Lambda2) [W/m^2] the reduced model's spontaneous curvature tends
 * to kappa0 = (gamma1 Lambda2, -gamma2 Lambda1), gamma in m/W.
 *
 * Quadrature for the full (cis-density) model: pr_section_quad_points gives
 * points y and weights w with sum_k w_k g(y_k) ~ int g dA, graded so that
 * the Beer's-law skin of depth d is resolved along the whole boundary (light
 * may come from any in-plane direction). Sizes: pr_section_quad_count.
 * The caller owns every array; nothing here allocates. */
enum { PR_SECTION_CIRCLE = 0, PR_SECTION_RECT = 1 };
/* the largest Gauss-Legendre order a quadrature panel may use */
enum { PR_SECTION_GL_MAX = 32 };
/* the largest angular count of the circle rule */
enum { PR_SECTION_THETA_MAX = 1048576 };

typedef struct pr_section {
    int shape;  /* PR_SECTION_CIRCLE or PR_SECTION_RECT */
    pr_real R;  /* [m] circle radius (circle only) */
    pr_real h;  /* [m] rectangle thickness along d1 (rectangle only) */
    pr_real b;  /* [m] rectangle width along d2 (rectangle only; square: b = h) */
} pr_section;

typedef struct pr_section_props {
    pr_real area;   /* [m^2] A */
    pr_real I1;     /* [m^4] int y2^2 dA, bending about d1 (stiffness E I1) */
    pr_real I2;     /* [m^4] int y1^2 dA, bending about d2 (stiffness E I2) */
    pr_real J;      /* [m^4] torsion constant (twisting stiffness G J) */
    pr_real gamma1; /* [m/W] kappa0_1 = gamma1 Lambda2 (light along d2) */
    pr_real gamma2; /* [m/W] kappa0_2 = -gamma2 Lambda1 (light along d1) */
} pr_section_props;

/* Resolution of the 2D rule. Zero in a field means its default; a NULL
 * pointer means all defaults.
 *   field    default  range                     meaning
 *   n_skin   6        1 .. PR_SECTION_GL_MAX    Gauss points per skin panel
 *   n_core   6        1 .. PR_SECTION_GL_MAX    Gauss points per core panel
 *   n_theta  64       4 .. PR_SECTION_THETA_MAX circle: angular points, even
 * Each 1D rule runs from a lit face inward: skin panels of widths d, 2d,
 * 4d, ... until the skin is 63 d deep (exp(-63) ~ 4e-28) or the next panel
 * would reach the end (the middle of a rectangle side, the centre of a
 * circle), then one core panel to the end. Points: circle
 * (k n_skin + n_core) n_theta, rectangle 4 (k1 n_skin + n_core)(k2 n_skin +
 * n_core), k <= 6 the skin panels per face (pr_section_quad_count).
 * n_theta must be even: the grid is then symmetric under y -> -y, which
 * makes the linear-law moments exact in theta despite the kink of the circle
 * profile at the shadow boundary (see the implementation). n_theta is
 * validated but unused for rectangles. Accuracy of the linear-law kappa0
 * against the reduced model at the defaults: <= 4e-9 relative for
 * d/size in [1e-3, 10], any light direction. */
typedef struct pr_section_quad_opts {
    int n_skin;   /* Gauss points per skin panel, 6 */
    int n_core;   /* Gauss points in the core panel, 6 */
    int n_theta;  /* circle: trapezoid points in theta (even), 64 */
} pr_section_quad_opts;

/* A circle of radius R, a rectangle h (along d1) by b (along d2). They do
 * not validate; every function below does. */
PHOTOROD_DEF pr_section pr_section_circle(pr_real R);
PHOTOROD_DEF pr_section pr_section_rect(pr_real h, pr_real b);

/* Area, second moments, torsion constant and the photo-curvature
 * coefficients for penetration depth `depth` [m], cis production `alpha`
 * [m^2/W] and cis strain `lambda` [-] (PHYSICS.md section 4):
 *   gamma1 = -(alpha lambda / I1) int f_2 y2 dA,
 *   gamma2 = -(alpha lambda / I2) int f_1 y1 dA,
 * f_j the Beer's-law profile for light along +d_j, computed by graded
 * Gauss-Legendre quadrature (relative error near rounding for depth/size
 * from 1e-3 to 10). J: circle pi R^4 / 2; rectangle the Saint-Venant series.
 * PR_ERR_ARG (and *out untouched) for NULL pointers, an unknown shape, sizes
 * or depth not finite and positive, alpha or lambda not finite. */
PHOTOROD_DEF int pr_section_properties(const pr_section *sec, pr_real depth,
                                       pr_real alpha, pr_real lambda,
                                       pr_section_props *out);

/* opts with each zero field replaced by its default (opts may be NULL).
 * Does not validate: pr_section_quad_count does. */
PHOTOROD_DEF pr_section_quad_opts pr_section_quad_defaults(const pr_section_quad_opts *opts);

/* The number of points pr_section_quad_points writes for this section, depth
 * [m] and resolution (opts may be NULL), in *count. PR_ERR_ARG for a bad
 * section, depth or opts field (out of the table's range, odd n_theta). */
PHOTOROD_DEF int pr_section_quad_count(const pr_section *sec, pr_real depth,
                                       const pr_section_quad_opts *opts, int *count);

/* Fill y1[k], y2[k] [m] and w[k] [m^2], k < *count, with a rule for
 * int g(y1, y2) dA over the section: all w > 0; exact (in exact arithmetic)
 * for polynomials of degree <= 2 min(n_skin, n_core) - 1 in y1 and in y2
 * (rectangle), or for g r a polynomial in r of that degree times a
 * trigonometric polynomial of degree < n_theta in theta (circle; the area
 * element r is inside w). So area, I1, I2 are exact for any valid opts.
 *   rectangle: tensor product of 1D rules in y1 and y2, each graded toward
 *              both faces; points ordered with y2 varying fastest.
 *   circle:    polar grid, radial rule graded toward r = R times the
 *              trapezoid rule at theta_j = 2 pi j / n_theta from +d1 toward
 *              +d2; points ordered with theta varying fastest.
 * capacity is the length of each array. PR_ERR_ARG, nothing written, for a
 * NULL pointer (count may be NULL), bad arguments as for
 * pr_section_quad_count, or capacity below the count. */
PHOTOROD_DEF int pr_section_quad_points(const pr_section *sec, pr_real depth,
                                        const pr_section_quad_opts *opts,
                                        pr_real *y1, pr_real *y2, pr_real *w,
                                        int capacity, int *count);

/* The local intensity Lambda(y) [W/m^2] at the point (y1, y2) [m] of the
 * section under light of body components (Lambda1, Lambda2) [W/m^2], signed
 * (PHYSICS.md section 4), in *out (n_c = alpha Lambda(y) at steady state):
 *   rectangle: |Lambda1| f_1(y1) + |Lambda2| f_2(y2); Lambda_j > 0 lights the
 *              face at y_j = -h/2 (or -b/2), Lambda_j < 0 the opposite face;
 *   circle:    Lambda_perp sin(theta) exp(-(R - r)/d) on the lit half (the
 *              side the light comes from, y . Lambda < 0), 0 on the dark half;
 *              theta from the diameter perpendicular to the light.
 * Points outside the section are not rejected; the depth below the surface
 * is clamped at 0 so that f stays in [0, 1]. The depth is recomputed from
 * y, so in float it is known to ~eps size, a relative eps size/d of the
 * skin (1e-4 at d/size = 1e-3). PR_ERR_ARG (*out = 0 if out is not NULL)
 * for a bad section or depth, or a non-finite y or Lambda. */
PHOTOROD_DEF int pr_section_intensity(const pr_section *sec, pr_real depth,
                                      pr_real y1, pr_real y2,
                                      pr_real Lambda1, pr_real Lambda2,
                                      pr_real *out);
