/* Double-precision quaternion and vector helpers for the host harness only
 * (the library itself is float-only). Same conventions as the library:
 * Hamilton product, scalar first, q_nb maps body vectors into the navigation
 * frame, v_n = q_nb v_b q_nb^-1 (seed 3.3, 4.4). */
#ifndef VERSOR_HOST_DMATH_H
#define VERSOR_HOST_DMATH_H

#include <math.h>

typedef struct { double w, x, y, z; } vsr_dquat;
typedef struct { double x, y, z; } vsr_dvec3;

static inline vsr_dquat vsr_dq(double w, double x, double y, double z)
{ vsr_dquat q = { w, x, y, z }; return q; }
static inline vsr_dvec3 vsr_dv(double x, double y, double z)
{ vsr_dvec3 v = { x, y, z }; return v; }

static inline vsr_dquat vsr_dq_identity(void) { return vsr_dq(1.0, 0.0, 0.0, 0.0); }

/* Hamilton product p q; as frames q_ac = mul(q_ab, q_bc). */
static inline vsr_dquat vsr_dq_mul(vsr_dquat p, vsr_dquat q)
{
    return vsr_dq(p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z,
                  p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
                  p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z,
                  p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x);
}
static inline vsr_dquat vsr_dq_conj(vsr_dquat q) { return vsr_dq(q.w, -q.x, -q.y, -q.z); }
static inline vsr_dquat vsr_dq_add(vsr_dquat a, vsr_dquat b) { return vsr_dq(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z); }
static inline vsr_dquat vsr_dq_scale(vsr_dquat a, double s) { return vsr_dq(a.w * s, a.x * s, a.y * s, a.z * s); }
static inline double vsr_dq_dot(vsr_dquat a, vsr_dquat b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }
static inline vsr_dquat vsr_dq_normalize(vsr_dquat q)
{
    double n = sqrt(vsr_dq_dot(q, q));
    return n > 0.0 ? vsr_dq_scale(q, 1.0 / n) : vsr_dq_identity();
}

static inline vsr_dvec3 vsr_dv_add(vsr_dvec3 a, vsr_dvec3 b) { return vsr_dv(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline vsr_dvec3 vsr_dv_sub(vsr_dvec3 a, vsr_dvec3 b) { return vsr_dv(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline vsr_dvec3 vsr_dv_scale(vsr_dvec3 a, double s) { return vsr_dv(a.x * s, a.y * s, a.z * s); }
static inline double vsr_dv_dot(vsr_dvec3 a, vsr_dvec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline double vsr_dv_norm(vsr_dvec3 a) { return sqrt(vsr_dv_dot(a, a)); }
static inline vsr_dvec3 vsr_dv_cross(vsr_dvec3 a, vsr_dvec3 b)
{ return vsr_dv(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }

/* v_a = u v_b u^-1 for unit u = q_ab. */
static inline vsr_dvec3 vsr_dq_rotate(vsr_dquat u, vsr_dvec3 v)
{
    vsr_dvec3 uv = vsr_dv(u.x, u.y, u.z);
    vsr_dvec3 t = vsr_dv_scale(vsr_dv_cross(uv, v), 2.0);
    return vsr_dv_add(vsr_dv_add(v, vsr_dv_scale(t, u.w)), vsr_dv_cross(uv, t));
}
/* v_b = u^-1 v_a u. */
static inline vsr_dvec3 vsr_dq_rotate_inv(vsr_dquat u, vsr_dvec3 v) { return vsr_dq_rotate(vsr_dq_conj(u), v); }

/* The seed's Q(a) = cos(|a|/2) + sin(|a|/2) a/|a| (4.3), series near zero. */
static inline vsr_dquat vsr_dq_from_rotvec(vsr_dvec3 a)
{
    double n2 = vsr_dv_dot(a, a), n = sqrt(n2);
    double c, s; /* s = sin(n/2)/n */
    if (n < 1e-4) { c = 1.0 - n2 / 8.0 + n2 * n2 / 384.0; s = 0.5 - n2 / 48.0 + n2 * n2 / 3840.0; }
    else { c = cos(0.5 * n); s = sin(0.5 * n) / n; }
    return vsr_dq(c, a.x * s, a.y * s, a.z * s);
}
/* Rotation by `angle` rad about `axis` (any non-zero length). */
static inline vsr_dquat vsr_dq_from_axis_angle(vsr_dvec3 axis, double angle)
{
    double n = vsr_dv_norm(axis);
    return n > 0.0 ? vsr_dq_from_rotvec(vsr_dv_scale(axis, angle / n)) : vsr_dq_identity();
}
/* Rotation angle of a^-1 b in [0, pi]: the attitude error e = a* b, 2 atan2(|e_v|, |e_w|). */
static inline double vsr_dq_angle_between(vsr_dquat a, vsr_dquat b)
{
    vsr_dquat e = vsr_dq_mul(vsr_dq_conj(a), b);
    return 2.0 * atan2(sqrt(e.x * e.x + e.y * e.y + e.z * e.z), fabs(e.w));
}
/* Rotation vector of a^-1 b (shortest way), in the frame of a's output side of b: the error
 * vector e with b = a Q(e). */
static inline vsr_dvec3 vsr_dq_error_vec(vsr_dquat a, vsr_dquat b)
{
    vsr_dquat e = vsr_dq_mul(vsr_dq_conj(a), b);
    if (e.w < 0.0) e = vsr_dq_scale(e, -1.0);
    double vn = sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
    if (vn < 1e-300) return vsr_dv(0.0, 0.0, 0.0);
    double k = 2.0 * atan2(vn, e.w) / vn;
    return vsr_dv(e.x * k, e.y * k, e.z * k);
}
/* dq/dt = 1/2 q (0, omega_b) (seed 4.4). */
static inline vsr_dquat vsr_dq_deriv(vsr_dquat q, vsr_dvec3 omega_b)
{ return vsr_dq_scale(vsr_dq_mul(q, vsr_dq(0.0, omega_b.x, omega_b.y, omega_b.z)), 0.5); }

#endif
