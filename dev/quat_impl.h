/* ==== vec3 and quaternions ================================================ */
PHOTOROD_DEF pr_vec3 pr_v3(pr_real x, pr_real y, pr_real z) { pr_vec3 r; r.x = x; r.y = y; r.z = z; return r; }
PHOTOROD_DEF pr_vec3 pr_v3_add(pr_vec3 a, pr_vec3 b) { return pr_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
PHOTOROD_DEF pr_vec3 pr_v3_sub(pr_vec3 a, pr_vec3 b) { return pr_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
PHOTOROD_DEF pr_vec3 pr_v3_scale(pr_vec3 a, pr_real s) { return pr_v3(a.x * s, a.y * s, a.z * s); }
PHOTOROD_DEF pr_real pr_v3_dot(pr_vec3 a, pr_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
PHOTOROD_DEF pr_vec3 pr_v3_cross(pr_vec3 a, pr_vec3 b)
{
    return pr_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
PHOTOROD_DEF pr_real pr_v3_norm(pr_vec3 a) { return PHOTOROD_SQRT(pr_v3_dot(a, a)); }

PHOTOROD_DEF pr_quat pr_q_mul(pr_quat a, pr_quat b)
{
    pr_quat r;
    r.w = a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z;
    r.x = a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y;
    r.y = a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x;
    r.z = a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w;
    return r;
}
PHOTOROD_DEF pr_quat pr_q_conj(pr_quat q) { q.x = -q.x; q.y = -q.y; q.z = -q.z; return q; }
PHOTOROD_DEF pr_real pr_q_norm(pr_quat q) { return PHOTOROD_SQRT(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }
PHOTOROD_DEF pr_quat pr_q_normalize(pr_quat q)
{
    pr_real n = pr_q_norm(q), s = n > PHOTOROD_R(0) ? PHOTOROD_R(1) / n : PHOTOROD_R(0);
    q.w *= s; q.x *= s; q.y *= s; q.z *= s;
    return q;
}
/* v' = v + 2 w (u x v) + 2 u x (u x v), u the vector part: two cross products,
 * no matrix. */
PHOTOROD_DEF pr_vec3 pr_q_rotate(pr_quat q, pr_vec3 v)
{
    pr_vec3 u = pr_v3(q.x, q.y, q.z);
    pr_vec3 t = pr_v3_scale(pr_v3_cross(u, v), PHOTOROD_R(2));
    return pr_v3_add(pr_v3_add(v, pr_v3_scale(t, q.w)), pr_v3_cross(u, t));
}
PHOTOROD_DEF pr_vec3 pr_q_rotate_T(pr_quat q, pr_vec3 v) { return pr_q_rotate(pr_q_conj(q), v); }

/* sin(a)/a, accurate at small a (Taylor series below a^2 < 1e-4: the next
 * term a^6/5040 is then below 2e-16) */
static pr_real pr__sinc(pr_real a)
{
    pr_real a2 = a * a;
    if (a2 < PHOTOROD_R(1e-4))
        return PHOTOROD_R(1) - a2 / PHOTOROD_R(6) * (PHOTOROD_R(1) - a2 / PHOTOROD_R(20));
    return PHOTOROD_SIN(a) / a;
}
PHOTOROD_DEF pr_quat pr_q_exp(pr_vec3 v)
{
    pr_real a = pr_v3_norm(v), s = pr__sinc(a);
    pr_quat q;
    q.w = PHOTOROD_COS(a); q.x = s * v.x; q.y = s * v.y; q.z = s * v.z;
    return q;
}
/* log: the angle is atan2(|u|, w), well conditioned at 0 and at pi alike;
 * at tiny |u| the ratio angle/|u| tends to 1/w. */
PHOTOROD_DEF pr_vec3 pr_q_log(pr_quat q)
{
    pr_vec3 u = pr_v3(q.x, q.y, q.z);
    pr_real s = pr_v3_norm(u), k;
    if (s < PHOTOROD_R(1e3) * PHOTOROD_EPS * PHOTOROD_FABS(q.w))
        k = (PHOTOROD_R(1) - s * s / (PHOTOROD_R(3) * q.w * q.w)) / q.w;
    else
        k = PHOTOROD_ATAN2(s, q.w) / s;
    return pr_v3_scale(u, k);
}
PHOTOROD_DEF pr_vec3 pr_q_rotvec(pr_quat q)
{
    if (q.w < PHOTOROD_R(0)) { q.w = -q.w; q.x = -q.x; q.y = -q.y; q.z = -q.z; }
    return pr_v3_scale(pr_q_log(q), PHOTOROD_R(2));
}
PHOTOROD_DEF pr_quat pr_q_axis_angle(pr_vec3 axis, pr_real angle)
{
    pr_real n = pr_v3_norm(axis);
    if (!(n > PHOTOROD_R(0))) { pr_quat one = {1, 0, 0, 0}; return one; }
    return pr_q_exp(pr_v3_scale(axis, PHOTOROD_R(0.5) * angle / n));
}
PHOTOROD_DEF pr_quat pr_q_update(pr_quat q, pr_vec3 theta)
{
    return pr_q_normalize(pr_q_mul(q, pr_q_exp(pr_v3_scale(theta, PHOTOROD_R(0.5)))));
}
PHOTOROD_DEF pr_vec3 pr_q_curvature(pr_quat qa, pr_quat qb, pr_real ds)
{
    pr_quat p = pr_q_mul(pr_q_conj(qa), qb);
    pr_real s = (p.w < PHOTOROD_R(0) ? PHOTOROD_R(-2) : PHOTOROD_R(2)) / ds;
    return pr_v3(s * p.x, s * p.y, s * p.z);
}

