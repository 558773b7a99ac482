/* ---- vec3 and unit quaternions -------------------------------------------
 * pr_quat is {w, x, y, z}, Hamilton product, unit norm, ACTIVE rotation:
 * pr_q_rotate(q, v) = q v q* maps body components to lab components
 * (for a frame q the directors are d_j = pr_q_rotate(q, e_j)).
 * pr_q_exp(v) = (cos|v|, sin|v| v/|v|): a rotation by the angle 2|v| about v,
 * so a body-frame rotation vector theta updates a frame by q * exp(theta/2). */
typedef struct pr_vec3 { pr_real x, y, z; } pr_vec3;
typedef struct pr_quat { pr_real w, x, y, z; } pr_quat;

PHOTOROD_DEF pr_vec3 pr_v3(pr_real x, pr_real y, pr_real z);
PHOTOROD_DEF pr_vec3 pr_v3_add(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_vec3 pr_v3_sub(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_vec3 pr_v3_scale(pr_vec3 a, pr_real s);
PHOTOROD_DEF pr_real pr_v3_dot(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_vec3 pr_v3_cross(pr_vec3 a, pr_vec3 b);
PHOTOROD_DEF pr_real pr_v3_norm(pr_vec3 a);
PHOTOROD_DEF pr_quat pr_q_mul(pr_quat a, pr_quat b);
PHOTOROD_DEF pr_quat pr_q_conj(pr_quat q);
PHOTOROD_DEF pr_real pr_q_norm(pr_quat q);
PHOTOROD_DEF pr_quat pr_q_normalize(pr_quat q);
/* v -> q v q* (body to lab) and its transpose q* v q (lab to body) */
PHOTOROD_DEF pr_vec3 pr_q_rotate(pr_quat q, pr_vec3 v);
PHOTOROD_DEF pr_vec3 pr_q_rotate_T(pr_quat q, pr_vec3 v);
/* exp of the pure quaternion (0, v); exact inverse of pr_q_log for |v| < pi */
PHOTOROD_DEF pr_quat pr_q_exp(pr_vec3 v);
/* log of a unit quaternion: v with exp(v) = q, |v| in [0, pi] */
PHOTOROD_DEF pr_vec3 pr_q_log(pr_quat q);
/* rotation vector (angle in [0, pi] times axis) of the rotation q stands for */
PHOTOROD_DEF pr_vec3 pr_q_rotvec(pr_quat q);
/* a rotation by angle about a unit axis */
PHOTOROD_DEF pr_quat pr_q_axis_angle(pr_vec3 axis, pr_real angle);
/* frame update q <- q * exp(theta/2) with theta in BODY components, renormalised */
PHOTOROD_DEF pr_quat pr_q_update(pr_quat q, pr_vec3 theta);
/* Curvature (Darboux) vector, body components, between frames qa at s and qb
 * at s + ds: kappa = (2/ds) Im(qa* qb) (sign chosen so Re >= 0). For a
 * rotation by angle a = |kappa| ds this is (2/ds) sin(a/2): exact to
 * O(ds^2) at the midpoint s + ds/2 (PHYSICS.md section 2). */
PHOTOROD_DEF pr_vec3 pr_q_curvature(pr_quat qa, pr_quat qb, pr_real ds);

