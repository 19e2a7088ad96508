/* Direction cosine matrix <-> quaternion. M v_b = v_a for u = q_ab. */
#include "versor/rotation.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include "pow2.h"

/* Enough for a defect (|M^T M - I|) of 0.1 to converge to float precision;
 * an M the power steps do not settle goes to the Jacobi sweeps. */
#define FROM_MAT3_MAX_STEPS 8
/* Steps from Shepperd's column for an M whose K + I is near rank one (drift
 * up to about 3e-2): four always reach 2^-24.5 (rank_one_steps) */
#define FROM_MAT3_RANK_ONE_STEPS 4
/* Cyclic Jacobi sweeps on the 4 x 4 K + I: quadratic convergence, float
 * precision in 4 or 5; they stop once the off-diagonal part is at rounding. */
#define FROM_MAT3_JACOBI_SWEEPS 10
#define FROM_MAT3_JACOBI_OFF 1e-14f

#if defined(VSR_ASM_M_FMA) && defined(__ARM_PCS_VFP)
/* The same 1 - 2(y^2 + z^2) form, hand-ordered for the Cortex-M4F: 3 adds, 4
 * multiplies, 2 subtracts, 3 copies, then 10 multiply-adds back to back and
 * the 9 stores. A function of its own in assembly (file-scope asm): gcc gives
 * any function with a by-value vsr_quat a stack frame it never uses, and a
 * naked one still spills u there. The hard-float ABI brings u in s0-s3 and
 * the result's address in r0; s4-s15 are free. The diagonal shares 1 - 2z^2
 * between m00 and m11: 23 FPU instructions where gcc's 24 stall. */
__asm__(".pushsection .text.vsr_quat_to_mat3,\"ax\",%progbits\n\t"
        ".syntax unified\n\t"
        ".thumb\n\t"
        ".align 2\n\t"
        ".global vsr_quat_to_mat3\n\t"
        ".thumb_func\n\t"
        ".type vsr_quat_to_mat3, %function\n"
        "vsr_quat_to_mat3:\n\t"
        "vadd.f32  s4, s1, s1\n\t"    /* x2 */
        "vadd.f32  s5, s2, s2\n\t"    /* y2 */
        "vadd.f32  s6, s3, s3\n\t"    /* z2 */
        "vmov.f32  s15, #1.0\n\t"
        "vmul.f32  s12, s3, s6\n\t"   /* z z2 */
        "vmul.f32  s10, s0, s6\n\t"   /* w z2 */
        "vmul.f32  s9, s0, s5\n\t"    /* w y2 */
        "vmul.f32  s14, s0, s4\n\t"   /* w x2 */
        "vsub.f32  s7, s15, s12\n\t"  /* 1 - z z2 */
        "vsub.f32  s11, s15, s12\n\t"
        "vmov.f32  s8, s10\n\t"
        "vmov.f32  s13, s9\n\t"
        "vmov.f32  s12, s14\n\t"
        "vfms.f32  s15, s1, s4\n\t"   /* m22 = 1 - x x2 ... */
        "vfms.f32  s7, s2, s5\n\t"    /* m00 = 1 - z z2 - y y2 */
        "vfms.f32  s11, s1, s4\n\t"   /* m11 = 1 - z z2 - x x2 */
        "vfnms.f32 s8, s1, s5\n\t"    /* m01 = x y2 - w z2 */
        "vfma.f32  s10, s1, s5\n\t"   /* m10 = x y2 + w z2 */
        "vfma.f32  s9, s1, s6\n\t"    /* m02 = x z2 + w y2 */
        "vfnms.f32 s13, s1, s6\n\t"   /* m20 = x z2 - w y2 */
        "vfnms.f32 s12, s2, s6\n\t"   /* m12 = y z2 - w x2 */
        "vfma.f32  s14, s2, s6\n\t"   /* m21 = y z2 + w x2 */
        "vfms.f32  s15, s2, s5\n\t"   /* ... - y y2 */
        "vstr      s7, [r0]\n\t"
        "vstr      s8, [r0, #4]\n\t"
        "vstr      s9, [r0, #8]\n\t"
        "vstr      s10, [r0, #12]\n\t"
        "vstr      s11, [r0, #16]\n\t"
        "vstr      s12, [r0, #20]\n\t"
        "vstr      s13, [r0, #24]\n\t"
        "vstr      s14, [r0, #28]\n\t"
        "vstr      s15, [r0, #32]\n\t"
        "bx        lr\n\t"
        ".size vsr_quat_to_mat3, .-vsr_quat_to_mat3\n\t"
        ".popsection");
#else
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
#endif

/* Bar-Itzhack's K + I of M, symmetric: the diagonal kw..kz, the skew parts
 * a, b, c (row w) and the symmetric parts d, e, f. Eigenvalues 4, 0, 0, 0 for
 * an orthogonal M, whose K + I = 4 q q^T; the largest one's eigenvector is the
 * quaternion of the nearest rotation for any M (Davenport's q-method). The
 * squares of its eigenvalues sum to |K + I|_F^2 = 4 |M|_F^2 + 4 (each entry
 * of M enters four entries of K + I with signs whose cross terms cancel). */
typedef struct { float kw, kx, ky, kz, a, b, c, d, e, f; } bar_itzhack;

static inline bar_itzhack bi_of(const vsr_mat3 *M)
{
    float m00 = M->m[0][0], m01 = M->m[0][1], m02 = M->m[0][2];
    float m10 = M->m[1][0], m11 = M->m[1][1], m12 = M->m[1][2];
    float m20 = M->m[2][0], m21 = M->m[2][1], m22 = M->m[2][2];
    bar_itzhack k;
    k.kw = 1.0f + m00 + m11 + m22; k.kx = 1.0f + m00 - m11 - m22;
    k.ky = 1.0f - m00 + m11 - m22; k.kz = 1.0f - m00 - m11 + m22;
    k.a = m21 - m12; k.b = m02 - m20; k.c = m10 - m01;
    k.d = m01 + m10; k.e = m02 + m20; k.f = m12 + m21;
    return k;
}

static inline vsr_quat bi_mul(const bar_itzhack *k, vsr_quat q)
{
    return vsr_quat_make(k->kw * q.w + k->a * q.x + k->b * q.y + k->c * q.z,
                         k->a * q.w + k->kx * q.x + k->d * q.y + k->e * q.z,
                         k->b * q.w + k->d * q.x + k->ky * q.y + k->f * q.z,
                         k->c * q.w + k->e * q.x + k->f * q.y + k->kz * q.z);
}

/* |K + I|_F^2 = 4 |M|_F^2 + 4, from the entries already at hand */
static inline float bi_frob2(const bar_itzhack *k)
{
    float diag = (k->kw * k->kw + k->kx * k->kx) + (k->ky * k->ky + k->kz * k->kz);
    float off = (k->a * k->a + k->b * k->b + k->c * k->c) + (k->d * k->d + k->e * k->e + k->f * k->f);
    return diag + 2.0f * off;
}

/* sum |s p_i - t q_i|: zero when p is parallel to q (p = (t / s) q). */
static inline float off_axis(vsr_quat p, float s, vsr_quat q, float t)
{
    return fabsf(s * p.w - t * q.w) + fabsf(s * p.x - t * q.x) + fabsf(s * p.y - t * q.y) + fabsf(s * p.z - t * q.z);
}

/* Shepperd: a column of K + I with a large diagonal kk (4w^2, 4x^2, 4y^2 or
 * 4z^2) is q scaled by 4 q_k, never a cancelled small number (exact near pi
 * about any axis). The power steps start from the largest of the four. */
static inline vsr_quat shepperd_column(const bar_itzhack *k, float *kk)
{
    if (k->kw >= k->kx && k->kw >= k->ky && k->kw >= k->kz) { *kk = k->kw; return vsr_quat_make(k->kw, k->a, k->b, k->c); }
    if (k->kx >= k->ky && k->kx >= k->kz) { *kk = k->kx; return vsr_quat_make(k->a, k->kx, k->d, k->e); }
    if (k->ky >= k->kz)                   { *kk = k->ky; return vsr_quat_make(k->b, k->d, k->ky, k->f); }
    *kk = k->kz;
    return vsr_quat_make(k->c, k->e, k->f, k->kz);
}

/* S = c M with c > 0 making |S|_F = sqrt(3), a rotation's: the same nearest
 * rotation (R of the polar factor R P), and the scale at which K + I has the
 * eigenvalue gap of a rotation (4 against 0 for any positive multiple of
 * one). Rescaled by a power of two first (bit operations and two exact
 * multiplies: newlib's frexpf and ldexpf cost about 900 instructions for the
 * nine entries on a Cortex-M4F), so that the sum of squares neither
 * overflows nor underflows. False for a zero or non-finite M. */
static bool rotation_scale(const vsr_mat3 *M, vsr_mat3 *S)
{
    float mx = 0.0f;
    for (int r = 0; r < 3; r++)                      /* by rows: gcc unrolls these, not a loop of 9 */
        for (int c = 0; c < 3; c++) {
            float a = fabsf(M->m[r][c]);
            if (a > mx) mx = a;                      /* a NaN is skipped: ss catches it */
        }
    if (!(mx > 0.0f && mx <= FLT_MAX)) return false;
    union { float f; uint32_t u; } b;
    b.f = mx;
    int e = (int)(b.u >> 23) - 126;                  /* mx < 2^e (a subnormal mx: e = -126) */
    float s1 = vsr_pow2f(-e / 2), s2 = vsr_pow2f(-e - -e / 2);   /* 2^-e in two steps, -e in [-128, 126] */
    float ss = 0.0f;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            float v = M->m[r][c] * s1 * s2;          /* |v| < 1; exact unless below 2^-126 of the largest */
            S->m[r][c] = v;
            ss += v * v;
        }
    if (!(ss <= 9.0f)) return false;                 /* ss in [2^-46, 9), or NaN */
    float k = VSR_SQRTF(3.0f / ss);
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) S->m[r][c] *= k;
    return true;
}

/* m <- m J and m <- J^T m for the plane rotation J of columns / rows p, q
 * (cosine c, sine s) */
static void rotate_cols(float m[4][4], int p, int q, float c, float s)
{
    for (int r = 0; r < 4; r++) {
        float x = m[r][p], y = m[r][q];
        m[r][p] = c * x - s * y; m[r][q] = s * x + c * y;
    }
}

static void rotate_rows(float m[4][4], int p, int q, float c, float s)
{
    for (int r = 0; r < 4; r++) {
        float x = m[p][r], y = m[q][r];
        m[p][r] = c * x - s * y; m[q][r] = s * x + c * y;
    }
}

/* The eigenvector of the largest eigenvalue of the symmetric A = K + I by
 * cyclic Jacobi rotations (A <- J^T A J zeroes a_pq, V <- V J collects the
 * eigenvectors): every eigenpair, whatever the start, for the M the power
 * steps cannot settle or certify (far from any rotation). A is at rotation
 * scale (|A|_F^2 = 16). Unit (V orthogonal, normalised once more). */
VSR_COLD static vsr_quat jacobi_largest(const bar_itzhack *k)
{
    float a[4][4] = { { k->kw, k->a, k->b, k->c }, { k->a, k->kx, k->d, k->e },
                      { k->b, k->d, k->ky, k->f }, { k->c, k->e, k->f, k->kz } };
    float v[4][4] = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 }, { 0, 0, 0, 1 } };
    for (int sweep = 0; sweep < FROM_MAT3_JACOBI_SWEEPS; sweep++) {
        float off = 0.0f;
        for (int i = 0; i < 3; i++) for (int j = i + 1; j < 4; j++) off += a[i][j] * a[i][j];
        if (!(off > FROM_MAT3_JACOBI_OFF)) break;
        for (int p = 0; p < 3; p++) {
            for (int q = p + 1; q < 4; q++) {
                float apq = a[p][q];
                if (!(fabsf(apq) > 0.0f)) continue;
                /* t = tan of the angle that zeroes a_pq, the smaller root
                 * (|t| <= 1); a theta too large to square gives t = 0 */
                float theta = (a[q][q] - a[p][p]) / (2.0f * apq);
                float t = 1.0f / (fabsf(theta) + VSR_SQRTF(theta * theta + 1.0f));
                if (theta < 0.0f) t = -t;
                float c = 1.0f / VSR_SQRTF(t * t + 1.0f), s = t * c;
                rotate_cols(a, p, q, c, s);      /* A J */
                rotate_rows(a, p, q, c, s);      /* J^T (A J) */
                rotate_cols(v, p, q, c, s);      /* V J */
            }
        }
    }
    int best = 0;
    for (int i = 1; i < 4; i++) if (a[i][i] > a[best][best]) best = i;
    return vsr_quat_normalize(vsr_quat_make(v[0][best], v[1][best], v[2][best], v[3][best]));
}

/* Power steps q <- (K + I) q from Shepperd's column (normalised) towards the
 * eigenvector of the largest eigenvalue, the quaternion of the nearest
 * rotation (Frobenius); at most FROM_MAT3_MAX_STEPS. Only an M whose K + I
 * is not near rank one (a defect beyond about 3e-2, a multiple of a rotation,
 * far from any rotation), or a zero or non-finite one, comes here; it is brought to a
 * rotation's scale first (any multiple of a rotation then converges at once,
 * and nothing can overflow). A step whose start was within angle d of the
 * eigenvector of lambda = q.p ends within d mu / (lambda - mu), mu =
 * sqrt(16 - lambda^2) bounding the other eigenvalues, and d <= rho lambda /
 * (lambda - mu) for the part rho of p not along q: accepted once that is
 * within 2^-24 (for an M near a rotation, mu ~ its defect: a step or two).
 * Otherwise (far from any rotation: a small or uncertain gap, or a start
 * that is an eigenvector of another eigenvalue, where the steps would stay)
 * the Jacobi sweeps decide. */
VSR_COLD static vsr_quat power_steps(const vsr_mat3 *M)   /* out of line: see types.h */
{
    vsr_mat3 S;
    if (!rotation_scale(M, &S)) return vsr_quat_identity();   /* zero or non-finite M */
    bar_itzhack k = bi_of(&S);
    float kk, all = bi_frob2(&k);                              /* 16 to rounding */
    vsr_quat q = vsr_quat_normalize(shepperd_column(&k, &kk));
    for (int it = 0; it < FROM_MAT3_MAX_STEPS; it++) {
        vsr_quat p = bi_mul(&k, q);
        float lambda = vsr_quat_dot(p, q);
        float rho = off_axis(p, 1.0f, q, lambda);              /* |q| = 1 */
        float d = all - lambda * lambda, mu = d > 0.0f ? VSR_SQRTF(d) : 0.0f;   /* not fmaxf: a libm call on some targets */
        q = vsr_quat_normalize(p);
        if (lambda > mu && rho * mu <= 0x1p-24f * (lambda - mu) * lambda) return q;
    }
    return jacobi_largest(&k);
}

/* A bound on kk^2 e^2 from g, the |G|_F^2 of G = kk (K + I) - col col^T as
 * evaluated: the factor 2 and the 2^-46 pk^2 cover G's rounding
 * (rank_one_steps has the argument). */
static VSR_ALWAYS_INLINE float rank_one_bound(float g, float pk2)
{
    return (2.0f + 0x1p-16f) * g + 0x1p-46f * pk2;
}

/* Steps from Shepperd's column col of the K + I of an M near a rotation,
 * certified by how far K + I is from the rank one col col^T / kk. With
 * E = K + I - col col^T / kk and e >= |E|_2, every eigenvalue but the
 * largest lies within e of 0 and the largest within e of beta = pk / kk
 * (Weyl), so each step shrinks the tangent of the angle to its eigenvector
 * by e / (beta - e) or better, and col starts within sin = e / (beta - e)
 * of it (Davis-Kahan). G = kk (K + I) - col col^T is evaluated entry by entry
 * (no difference of large sums, unlike |K + I|_F^2 - lambda^2): its rounding
 * stays near 2^-24 pk (2^-23 pk where the products are not fused), so e is
 * known to about 2^-23 beta. gb bounds kk^2 e^2 = |G|_F^2 (the factor 2 and
 * the 2^-46 pk^2 cover the rounding of G where the products are fused:
 * |dG|_F <= 2^-24 (kk |K + I|_F + |G|_F), kk |K + I|_F <= pk + |G|_F;
 * unfused, gb can fall short by another 2^-46 pk^2, far inside the slack of
 * every threshold it meets: 2^-26 where 2^-24.5 is needed).
 * Asking e < beta / 32 (the largest eigenvalue is then the one near beta)
 * puts the start within tan 0.0323, and four steps within 0.0323 / 31^4 =
 * 3.5e-8 < 2^-24.5 whatever the residual: a DCM with drift from about 5e-5
 * to 3e-2 is settled here, without rescaling. The residual res (as in
 * vsr_quat_from_mat3: d <= res / (kk pk)) only says when fewer steps do:
 * d^2 (e / beta)^(2n) < 2^-49, (e / beta)^2 <= gb / pk^2. p is the first step,
 * (K + I) col; *p becomes the last one (not normalised; |p|^2 < 1e7). False
 * (p untouched) when K + I is not that near rank one, or for a NaN. */
static bool rank_one_steps(const bar_itzhack *k, vsr_quat col, float kk, float pk, float res, vsr_quat *p)
{
    float gww = kk * k->kw - col.w * col.w, gxx = kk * k->kx - col.x * col.x;
    float gyy = kk * k->ky - col.y * col.y, gzz = kk * k->kz - col.z * col.z;
    float gwx = kk * k->a - col.w * col.x, gwy = kk * k->b - col.w * col.y, gwz = kk * k->c - col.w * col.z;
    float gxy = kk * k->d - col.x * col.y, gxz = kk * k->e - col.x * col.z, gyz = kk * k->f - col.y * col.z;
    float diag = (gww * gww + gxx * gxx) + (gyy * gyy + gzz * gzz);
    float off = (gwx * gwx + gwy * gwy + gwz * gwz) + (gxy * gxy + gxz * gxz + gyz * gyz);
    float pk2 = pk * pk, kp = kk * pk;
    float gb = rank_one_bound(diag + 2.0f * off, pk2);
    if (!(gb < 0x1p-10f * pk2)) return false;
    float lhs = res * res * gb, rhs = 0x1p-49f * (kp * kp) * pk2;
    for (int n = 1; n < FROM_MAT3_RANK_ONE_STEPS && !(lhs < rhs); n++) {
        *p = bi_mul(k, *p);
        lhs *= gb;
        rhs *= pk2;
    }
    return true;
}

/* from_mat3 past its fast path: the rank-one steps from Shepperd's column
 * (the largest), else the power steps. Out of line, and given M alone, so
 * that the fast path keeps K + I in registers and passes nothing on (see
 * types.h). Unit, w >= 0. */
VSR_COLD static vsr_quat from_mat3_slow(const vsr_mat3 *M)
{
    bar_itzhack k = bi_of(M);
    float kk;
    vsr_quat col = shepperd_column(&k, &kk), p = bi_mul(&k, col);
    float pk = vsr_quat_dot(col, col), res = off_axis(p, kk, col, pk), r = 1.0f;
    if (!rank_one_steps(&k, col, kk, pk, res, &p)) {
        p = power_steps(M);          /* far from a rotation, zero, non-finite or extreme M */
    } else {
        float pp = vsr_quat_dot(p, p);
        r = VSR_SQRTF(pp) * (1.0f / pp);
    }
    return vsr_quat_scale(p, p.w < 0.0f ? -r : r);
}

/* from_mat3's fast path on Shepperd's column col of K + I (row k, col_k =
 * kk), given what its certificate needs of the rest of K + I: the 3 x 3
 * block off row and column k (diagonal r0, r1, r2; r01, r02, r12) and col's
 * other entries c0, c1, c2 in the same order. One power step p = (K + I)
 * col, certified by how far K + I is from the rank one col col^T / kk
 * (rank_one_steps has the argument): with e >= |K + I - col col^T / kk|_2
 * and beta = pk / kk, every other eigenvalue lies within e of 0, col within
 * sin e / (beta - e) of the largest one's eigenvector (Davis-Kahan), and
 * the step shrinks that tangent by e / (beta - e) once more. G = kk (K + I)
 * - col col^T has row and column k zero, so its block gives |G|_F^2 >=
 * (kk e)^2; bound adds rank_one_steps' margin for G's rounding, and
 * (e / beta)^2 <= bound / pk^2 < 2^-26 leaves the step within 2^-26
 * (1 + 2^-12)^2 of the eigenvector: p is the answer. An orthonormal M has
 * e at rounding level (bound near 2^-40 pk^2); a DCM with drift up to about
 * 5e-5 passes too (each entry off by that much; half of them at 1e-4);
 * beyond, rank_one_steps (drift up to about 3e-2), then the power steps. The comparison is strict, so a NaN or an overflow fails.
 * The fast 1/|p| needs no range check: the eigenvalues sum to 4 and all but
 * beta are within e of 0, so beta is in [3.99, 4.01], kk in [1, 4.01],
 * 1 <= pk <= 17 and |p|^2 < 300. p_k is pk (row k of K + I times col).
 * Inline in each pivot's branch: no join, no register shuffle. */
static VSR_ALWAYS_INLINE vsr_quat from_column(const vsr_mat3 *M, const bar_itzhack *k, vsr_quat col, float kk,
                                   float r0, float r1, float r2, float r01, float r02, float r12,
                                   float c0, float c1, float c2)
{
    float g0 = kk * r0 - c0 * c0, g1 = kk * r1 - c1 * c1, g2 = kk * r2 - c2 * c2;
    float g01 = kk * r01 - c0 * c1, g02 = kk * r02 - c0 * c2, g12 = kk * r12 - c1 * c2;
    float g = (g0 * g0 + g1 * g1 + g2 * g2) + 2.0f * (g01 * g01 + g02 * g02 + g12 * g12);
    float pk = vsr_quat_dot(col, col), pk2 = pk * pk;
    if (!(rank_one_bound(g, pk2) < 0x1p-26f * pk2))
        return from_mat3_slow(M);                    /* drift beyond 5e-5, far, zero, non-finite */
    vsr_quat p = bi_mul(k, col);
    float pp = vsr_quat_dot(p, p);
    float r = VSR_SQRTF(pp) * (1.0f / pp);           /* 1/|p|: independent operations, as in vsr_quat_normalize */
    return vsr_quat_scale(p, p.w < 0.0f ? -r : r);   /* w >= 0 */
}

/* Shepperd's pivot, taken as soon as kk >= 1 (|q_k| >= 1/2) is known, for
 * any M: w when kw = 1 + tr >= 1 (so a zero M gives the identity),
 * otherwise the largest of the other three (they sum to 3 - tr > 3). */
vsr_quat vsr_quat_from_mat3(vsr_mat3 M)
{
    bar_itzhack k = bi_of(&M);
    if (k.kw >= 1.0f)
        return from_column(&M, &k, vsr_quat_make(k.kw, k.a, k.b, k.c), k.kw, k.kx, k.ky, k.kz, k.d, k.e, k.f, k.a, k.b, k.c);
    if (k.kx >= k.ky && k.kx >= k.kz)
        return from_column(&M, &k, vsr_quat_make(k.a, k.kx, k.d, k.e), k.kx, k.kw, k.ky, k.kz, k.b, k.c, k.f, k.a, k.d, k.e);
    if (k.ky >= k.kz)
        return from_column(&M, &k, vsr_quat_make(k.b, k.d, k.ky, k.f), k.ky, k.kw, k.kx, k.kz, k.a, k.c, k.e, k.b, k.d, k.f);
    return from_column(&M, &k, vsr_quat_make(k.c, k.e, k.f, k.kz), k.kz, k.kw, k.kx, k.ky, k.a, k.b, k.d, k.c, k.e, k.f);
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
    return vsr_quat_scale(col, half / VSR_SQRTF(kk));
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
