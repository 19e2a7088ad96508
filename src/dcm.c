/* Direction cosine matrix <-> quaternion. M v_b = v_a for u = q_ab. */
#include "versor/rotation.h"

/* Enough for a defect (|M^T M - I|) of 0.1 to converge to float precision. */
#define FROM_MAT3_MAX_STEPS 8

vsr_mat3 vsr_quat_to_mat3(vsr_quat u)
{
    /* Homogeneous form: exactly |u|^2 times a rotation, like vsr_quat_rotate,
     * so M v == rotate(u, v) for any u. */
    float ww = u.w * u.w, xx = u.x * u.x, yy = u.y * u.y, zz = u.z * u.z;
    float xy = u.x * u.y, xz = u.x * u.z, yz = u.y * u.z;
    float wx = u.w * u.x, wy = u.w * u.y, wz = u.w * u.z;
    vsr_mat3 m;
    m.m[0][0] = ww + xx - yy - zz; m.m[0][1] = 2.0f * (xy - wz);  m.m[0][2] = 2.0f * (xz + wy);
    m.m[1][0] = 2.0f * (xy + wz);  m.m[1][1] = ww - xx + yy - zz; m.m[1][2] = 2.0f * (yz - wx);
    m.m[2][0] = 2.0f * (xz - wy);  m.m[2][1] = 2.0f * (yz + wx);  m.m[2][2] = ww - xx - yy + zz;
    return m;
}

vsr_quat vsr_quat_from_mat3(vsr_mat3 M)
{
    float m00 = M.m[0][0], m01 = M.m[0][1], m02 = M.m[0][2];
    float m10 = M.m[1][0], m11 = M.m[1][1], m12 = M.m[1][2];
    float m20 = M.m[2][0], m21 = M.m[2][1], m22 = M.m[2][2];
    float tr = m00 + m11 + m22;
    vsr_quat q;
    /* Shepperd: divide by the largest of 4w^2, 4x^2, 4y^2, 4z^2, so the square
     * root is never of a cancelled small number (rotations near pi). */
    if (tr >= m00 && tr >= m11 && tr >= m22) {
        float r = sqrtf(1.0f + tr), k = 0.5f / r;
        q = vsr_quat_make(0.5f * r, (m21 - m12) * k, (m02 - m20) * k, (m10 - m01) * k);
    } else if (m00 >= m11 && m00 >= m22) {
        float r = sqrtf(1.0f + m00 - m11 - m22), k = 0.5f / r;
        q = vsr_quat_make((m21 - m12) * k, 0.5f * r, (m01 + m10) * k, (m02 + m20) * k);
    } else if (m11 >= m22) {
        float r = sqrtf(1.0f - m00 + m11 - m22), k = 0.5f / r;
        q = vsr_quat_make((m02 - m20) * k, (m01 + m10) * k, 0.5f * r, (m12 + m21) * k);
    } else {
        float r = sqrtf(1.0f - m00 - m11 + m22), k = 0.5f / r;
        q = vsr_quat_make((m10 - m01) * k, (m02 + m20) * k, (m12 + m21) * k, 0.5f * r);
    }
    /* Power steps with Bar-Itzhack's K (eigenvalues 3, -1, -1, -1 for an
     * orthogonal M) shifted by +1: q <- (K + I) q. The exact quaternion of an
     * orthogonal M is a fixed point, so one step suffices there; for a
     * non-orthogonal M each step shrinks the distance to the nearest rotation
     * (Frobenius) by about the defect, so repeat while q still moves. */
    float a = m21 - m12, b = m02 - m20, c = m10 - m01;
    float d = m01 + m10, e = m02 + m20, f = m12 + m21;
    float kw = 1.0f + tr, kx = 1.0f + m00 - m11 - m22, ky = 1.0f - m00 + m11 - m22, kz = 1.0f - m00 - m11 + m22;
    for (int it = 0; it < FROM_MAT3_MAX_STEPS; it++) {
        vsr_quat p = vsr_quat_make(kw * q.w + a * q.x + b * q.y + c * q.z,
                                   a * q.w + kx * q.x + d * q.y + e * q.z,
                                   b * q.w + d * q.x + ky * q.y + f * q.z,
                                   c * q.w + e * q.x + f * q.y + kz * q.z);
        p = vsr_quat_normalize(p);           /* zero or non-finite M -> identity */
        float moved = fabsf(p.w - q.w) + fabsf(p.x - q.x) + fabsf(p.y - q.y) + fabsf(p.z - q.z);
        q = p;
        if (!(moved > 4e-7f)) break;
    }
    return q.w < 0.0f ? vsr_quat_scale(q, -1.0f) : q;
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
