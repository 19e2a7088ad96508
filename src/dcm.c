/* Direction cosine matrix <-> quaternion. M v_b = v_a for u = q_ab. */
#include "versor/rotation.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

/* Enough for a defect (|M^T M - I|) of 0.1 to converge to float precision. */
#define FROM_MAT3_MAX_STEPS 8
/* Relative size of the part of (K + I) q not along q below which the step
 * is taken as converged (rounding in K alone reaches ~1e-6). */
#define FROM_MAT3_RESIDUAL 4e-6f

vsr_mat3 vsr_quat_to_mat3(vsr_quat u)
{
    /* 1 - 2(y^2 + z^2) form with the doubling folded into the factors: 3 adds,
     * 3 multiplies, 12 multiply-adds; exact to the bound near identity. */
    float x2 = u.x + u.x, y2 = u.y + u.y, z2 = u.z + u.z;
    float xy = u.x * y2, xz = u.x * z2, yz = u.y * z2;
    vsr_mat3 m;
    m.m[0][0] = 1.0f - u.y * y2 - u.z * z2; m.m[0][1] = xy - u.w * z2;  m.m[0][2] = xz + u.w * y2;
    m.m[1][0] = xy + u.w * z2;  m.m[1][1] = 1.0f - u.x * x2 - u.z * z2; m.m[1][2] = yz - u.w * x2;
    m.m[2][0] = xz - u.w * y2;  m.m[2][1] = yz + u.w * x2;  m.m[2][2] = 1.0f - u.x * x2 - u.y * y2;
    return m;
}

vsr_quat vsr_quat_from_mat3(vsr_mat3 M)
{
    float m00 = M.m[0][0], m01 = M.m[0][1], m02 = M.m[0][2];
    float m10 = M.m[1][0], m11 = M.m[1][1], m12 = M.m[1][2];
    float m20 = M.m[2][0], m21 = M.m[2][1], m22 = M.m[2][2];
    /* K + I, with K Bar-Itzhack's symmetric 4x4 matrix of M (eigenvalues 3,
     * -1, -1, -1 for an orthogonal M, whose K + I = 4 q q^T). */
    float kw = 1.0f + m00 + m11 + m22, kx = 1.0f + m00 - m11 - m22;
    float ky = 1.0f - m00 + m11 - m22, kz = 1.0f - m00 - m11 + m22;
    float a = m21 - m12, b = m02 - m20, c = m10 - m01;
    float d = m01 + m10, e = m02 + m20, f = m12 + m21;
    /* Shepperd: the column with the largest diagonal (4w^2, 4x^2, 4y^2 or
     * 4z^2) is q scaled by 4 q_k, never a cancelled small number (exact near
     * pi about any axis), and needs no square root of its own. */
    vsr_quat col;
    if (kw >= kx && kw >= ky && kw >= kz) col = vsr_quat_make(kw, a, b, c);
    else if (kx >= ky && kx >= kz)        col = vsr_quat_make(a, kx, d, e);
    else if (ky >= kz)                    col = vsr_quat_make(b, d, ky, f);
    else                                  col = vsr_quat_make(c, e, f, kz);
    /* For a non-orthogonal M the column is not an eigenvector: power steps
     * q <- (K + I) q converge to the dominant one, the quaternion of the
     * nearest rotation (Frobenius), shrinking the error by about the defect
     * each step. One step is always taken; how far it moved the column (the
     * part of p not along col) says whether more are needed: at rounding
     * level for an orthogonal M, so that case costs one step and one check. */
    vsr_quat q = col;
    for (int it = 0; it < FROM_MAT3_MAX_STEPS; it++) {
        vsr_quat p = vsr_quat_make(kw * q.w + a * q.x + b * q.y + c * q.z,
                                   a * q.w + kx * q.x + d * q.y + e * q.z,
                                   b * q.w + d * q.x + ky * q.y + f * q.z,
                                   c * q.w + e * q.x + f * q.y + kz * q.z);
        float pq = vsr_quat_dot(p, q), qq = vsr_quat_dot(q, q);
        float res = fabsf(p.w * qq - pq * q.w) + fabsf(p.x * qq - pq * q.x)
                  + fabsf(p.y * qq - pq * q.y) + fabsf(p.z * qq - pq * q.z);
        q = vsr_quat_normalize(p);           /* zero or non-finite M -> identity */
        if (!(res > FROM_MAT3_RESIDUAL * pq * qq)) break;   /* NaN stops too */
    }
    return q.w < 0.0f ? vsr_quat_scale(q, -1.0f) : q;
}

/* copysignf(0.5f, x) as four integer instructions (gcc 12 spends six). */
static inline float half_with_sign_of(float x)
{
    union { float f; uint32_t u; } b;
    b.f = x;
    b.u = (b.u & 0x80000000u) | 0x3f000000u;
    return b.f;
}

/* q = col / (2 sqrt(kk)) for Shepperd's column col of K + I = 4 q q^T and its
 * diagonal entry kk = 4 q_k^2, half = +-1/2 making w >= 0. Every entry of M
 * enters col once: a non-finite M, or one so large that the sum of col
 * overflows, gives the identity. Each pivot returns through its own copy (no
 * joins: the four paths cost 67-79 cycles on a Cortex-M4F). */
static inline vsr_quat shepperd_scale(vsr_quat col, float kk, float half)
{
    float sum = (col.w + col.x) + (col.y + col.z);
    if (!isfinite(sum)) return vsr_quat_identity();
    return vsr_quat_scale(col, half / sqrtf(kk));
}

vsr_quat vsr_quat_from_mat3_orthonormal(vsr_mat3 M)
{
    float m00 = M.m[0][0], m01 = M.m[0][1], m02 = M.m[0][2];
    float m10 = M.m[1][0], m11 = M.m[1][1], m12 = M.m[1][2];
    float m20 = M.m[2][0], m21 = M.m[2][1], m22 = M.m[2][2];
    float tr = m00 + m11 + m22;
    /* Shepperd's pivot, taken as soon as it is known to be good: the column
     * k of K + I whose diagonal kk = 4 q_k^2 is at least 1 (tr > 0 makes
     * 1 + tr > 1; otherwise the largest of the other three, which sum to
     * 3 - tr >= 3). */
    if (tr > 0.0f)
        return shepperd_scale(vsr_quat_make(1.0f + tr, m21 - m12, m02 - m20, m10 - m01), 1.0f + tr, 0.5f);
    if (m00 >= m11) {                  /* two compares on every path */
        if (m00 >= m22) {
            float kk = 1.0f + m00 - m11 - m22, w = m21 - m12;
            return shepperd_scale(vsr_quat_make(w, kk, m01 + m10, m02 + m20), kk, half_with_sign_of(w));
        }
    } else if (m11 >= m22) {
        float kk = 1.0f - m00 + m11 - m22, w = m02 - m20;
        return shepperd_scale(vsr_quat_make(w, m01 + m10, kk, m12 + m21), kk, half_with_sign_of(w));
    }
    float kk = 1.0f - m00 - m11 + m22, w = m10 - m01;
    return shepperd_scale(vsr_quat_make(w, m02 + m20, m12 + m21, kk), kk, half_with_sign_of(w));
}

vsr_vec3 vsr_mat3_mul_vec3(vsr_mat3 m, vsr_vec3 v)
{
    return vsr_vec3_make(m.m[0][0] * v.x + m.m[0][1] * v.y + m.m[0][2] * v.z,
                         m.m[1][0] * v.x + m.m[1][1] * v.y + m.m[1][2] * v.z,
                         m.m[2][0] * v.x + m.m[2][1] * v.y + m.m[2][2] * v.z);
}

vsr_mat3 vsr_mat3_mul(vsr_mat3 a, vsr_mat3 b)
{
    vsr_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}
