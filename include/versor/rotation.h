/* Rotations of vectors and conversions between representations
 * (seed 3.3, 3.4, 4.3). A unit quaternion u = q_ab maps b-frame vectors into
 * the a frame: v_a = u v_b u^-1. */
#ifndef VERSOR_ROTATION_H
#define VERSOR_ROTATION_H

#include "quat.h"
#include "vec3.h"

#if defined(VSR_ASM_M_FMA)
/* v += w_op(w t) + u_v x t in place, t = 2 u_v x v from the doubled u_v
 * (exact), as 3 adds, 3 multiplies and 12 multiply-adds in an order with
 * no stall on a Cortex-M4F (each chain's next step 3 instructions later).
 * w_op "vfma.f32" rotates, "vfms.f32" rotates back. */
#define VSR_ROTATE_ASM_(w_op, u, v) do {                                        \
    float x2_, y2_, z2_, tx_, ty_, tz_;                                       \
    __asm__("vadd.f32 %[x2], %[x], %[x]\n\t"                                   \
            "vadd.f32 %[y2], %[y], %[y]\n\t"                                   \
            "vadd.f32 %[z2], %[z], %[z]\n\t"                                   \
            "vnmul.f32 %[tx], %[z2], %[vy]\n\t"                                \
            "vnmul.f32 %[ty], %[x2], %[vz]\n\t"                                \
            "vnmul.f32 %[tz], %[y2], %[vx]\n\t"                                \
            "vfma.f32 %[tx], %[y2], %[vz]\n\t"                                 \
            "vfma.f32 %[ty], %[z2], %[vx]\n\t"                                 \
            "vfma.f32 %[tz], %[x2], %[vy]\n\t"                                 \
            w_op " %[vx], %[w], %[tx]\n\t"                                     \
            w_op " %[vy], %[w], %[ty]\n\t"                                     \
            w_op " %[vz], %[w], %[tz]\n\t"                                     \
            "vfma.f32 %[vx], %[y], %[tz]\n\t"                                  \
            "vfma.f32 %[vy], %[z], %[tx]\n\t"                                  \
            "vfma.f32 %[vz], %[x], %[ty]\n\t"                                  \
            "vfms.f32 %[vx], %[z], %[ty]\n\t"                                  \
            "vfms.f32 %[vy], %[x], %[tz]\n\t"                                  \
            "vfms.f32 %[vz], %[y], %[tx]"                                        \
            : [vx] "+t"((v).x), [vy] "+t"((v).y), [vz] "+t"((v).z),            \
              [x2] "=&t"(x2_), [y2] "=&t"(y2_), [z2] "=&t"(z2_),               \
              [tx] "=&t"(tx_), [ty] "=&t"(ty_), [tz] "=&t"(tz_)                \
            : [w] "t"((u).w), [x] "t"((u).x), [y] "t"((u).y), [z] "t"((u).z)); \
} while (0)
#endif

/* v_a = u v_b u^-1 (seed 3.3), u = q_ab unit. As t = 2 u_v x v,
 * v' = v + w t + u_v x t: 15 multiply-adds. The form assumes |u| = 1: a
 * non-unit u gives v + |u|^2 (R v - v), R the rotation of u / |u| (not
 * R v = u v u^-1, nor u v conj(u) = |u|^2 R v): normalise first. Finite
 * and exact for |v| up to FLT_MAX / 8 (2^125); t reaches 2 |v|, so above
 * about FLT_MAX / 2 the result can be Inf or NaN (vsr_mat3_mul_vec3 of
 * vsr_quat_to_mat3(u) is not). */
VSR_INLINE vsr_vec3 vsr_quat_rotate(vsr_quat u, vsr_vec3 v)
{
#if defined(VSR_ASM_M_FMA)
    VSR_ROTATE_ASM_("vfma.f32", u, v);
    return v;
#else
    vsr_vec3 uv = vsr_quat_ve(u);
    vsr_vec3 t = vsr_vec3_scale(vsr_vec3_cross(uv, v), 2.0f);
    return vsr_vec3_add(vsr_vec3_add(v, vsr_vec3_scale(t, u.w)), vsr_vec3_cross(uv, t));
#endif
}

/* v_b = u^-1 v_a u, the inverse rotation, u = q_ab unit: with conj(u),
 * v - w t + u_v x t for the same t (the same range: |v| up to FLT_MAX / 8). */
VSR_INLINE vsr_vec3 vsr_quat_rotate_inv(vsr_quat u, vsr_vec3 v)
{
#if defined(VSR_ASM_M_FMA)
    VSR_ROTATE_ASM_("vfms.f32", u, v);
    return v;
#else
    return vsr_quat_rotate(vsr_quat_conj(u), v);
#endif
}

/* The seed's Q(a) = cos(a/2) + sin(a/2) a_hat (4.3): rotation by |a| about a.
 * Full relative precision from |a| = 1e-38 up (series below 0.3 rad); past a
 * few rad the error grows as |a| eps, the rounding of the angle itself (7 ulp
 * at |a| = 8, 20 at 25). Non-finite a, or |a| beyond FLT_MAX -> identity.
 * w >= 0 for |a| <= pi up to the rounding of |a|: w = cos(|a| / 2) is
 * -4.4e-8 at |a| = float pi (3.14159274f > pi), and |a| rounds to it from
 * 2 ulp below; beyond pi, w < 0 as the angle asks. */
vsr_quat vsr_quat_from_rotvec(vsr_vec3 a);

/* The seed's Q^-1(u) = 2 atan(|u_v| / u_r) u_hat (4.3), taking the short way:
 * the angle in [0, pi] (float pi; u and -u give the same vector; at exactly
 * pi the sign follows u_v); the vector's norm, rounded, may exceed it by 2
 * ulp (3.1415932 at w = 0). u need not be unit. Zero or non-finite u -> zero
 * vector. */
vsr_vec3 vsr_quat_to_rotvec(vsr_quat u);

/* Rotation by `angle` rad about `axis` (any length): cos(angle/2) +
 * sin(angle/2) axis/|axis|, so w >= 0 only for |angle| <= pi (beyond, the
 * same rotation with w < 0, as the angle asks; float pi, 3.14159274f, is
 * beyond: w = -4.4e-8 there). Zero or non-finite axis or angle -> identity. */
vsr_quat vsr_quat_from_axis_angle(vsr_vec3 axis, float angle);

/* The direction cosine matrix of a unit u = q_ab: M v_b == vsr_quat_rotate(u, v_b),
 * so C(q1 q2) = C(q1) C(q2). Written as 1 - 2(y^2 + z^2), ...: u must be unit
 * to float precision (normalise first otherwise); no hidden normalisation. */
vsr_mat3 vsr_quat_to_mat3(vsr_quat u);

/* The quaternion of M (w >= 0): of M itself for a rotation, of the nearest
 * rotation (Frobenius) for any other M, however far from one (det < 0 too).
 * Shepperd's method picks a well-conditioned pivot (exact near pi about any
 * axis); shifted power steps on Bar-Itzhack's K matrix then make it the
 * eigenvector of K's largest eigenvalue (Davenport's q-method), certified
 * by how far K is from rank one: one step for an orthogonal M or one with
 * drift up to about 5e-5 (each entry off by that much; half of those at
 * 1e-4); up to four steps for drift up to about 3e-2; beyond, power steps on M brought to a rotation's scale (|M|_F =
 * sqrt(3); the nearest rotation does not change, so s R for any s > 0 gives
 * R), a few for a defect up to about 0.1. An M those steps cannot settle or
 * certify (far from any rotation) goes to Jacobi sweeps on K. Where K's two largest eigenvalues nearly tie, the nearest
 * rotation itself is ill-conditioned: the error grows as 1/gap (unit tests:
 * 1.4 eps times the relative gap). Unit norm always; non-finite or zero M ->
 * identity. */
vsr_quat vsr_quat_from_mat3(vsr_mat3 m);

/* The quaternion of a rotation matrix M (w >= 0) by Shepperd's method alone,
 * for an M known to be orthonormal (from vsr_quat_to_mat3, or kept so by the
 * caller): a few eps from the exact quaternion of such an M (unit tests: 2.0
 * eps, from_mat3 1.4), at less than half the cost, with no correction. Any other M gives a finite quaternion that is
 * neither unit nor the nearest rotation (|q| is off by about the defect
 * |M^T M - I|; a zero M gives (0, 1/2, 0, 0)): use vsr_quat_from_mat3 there.
 * A non-finite M, or one whose entries overflow when summed -> identity. */
vsr_quat vsr_quat_from_mat3_orthonormal(vsr_mat3 m);

/* q = Rz(yaw) Ry(pitch) Rx(roll): body b from NED n, q_nb. w >= 0.
 * A non-finite angle -> identity. */
vsr_quat vsr_quat_from_euler(vsr_euler e);

/* ZYX Euler angles of u = q_nb: roll in [-pi, pi], pitch in [-pi/2, pi/2],
 * yaw in [-pi, pi]. Gimbal lock (|pitch| = pi/2 to float precision): roll is
 * 0 and yaw carries the whole rotation about the vertical, so
 * from_euler(to_euler(u)) is still u. Non-unit u is normalised; zero or
 * non-finite u -> all zero. */
vsr_euler vsr_quat_to_euler(vsr_quat u);

/* The shortest rotation taking direction `from` to direction `to` (any
 * lengths): rotate(q, from/|from|) == to/|to|, w >= 0. Antiparallel inputs ->
 * a rotation by pi about an axis perpendicular to `from`. A zero or non-finite
 * vector -> identity. */
vsr_quat vsr_quat_from_two_vectors(vsr_vec3 from, vsr_vec3 to);

/* Matrix helpers for the DCM: M v and A B. */
vsr_vec3 vsr_mat3_mul_vec3(vsr_mat3 m, vsr_vec3 v);
vsr_mat3 vsr_mat3_mul(vsr_mat3 a, vsr_mat3 b);

#endif
