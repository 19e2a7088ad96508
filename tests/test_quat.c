/* Quaternion algebra: conventions (Hamilton basis, Appendix A properties),
 * error bounds against the double reference, and the corners. */
#include "vt.h"
#include "ref.h"
#include "../src/pow2.h"
#include "versor/rotation.h"
#include <string.h>

#define N_RANDOM 10000

static vsr_quat Q(float w, float x, float y, float z) { return vsr_quat_make(w, x, y, z); }

static bool quat_eq(vsr_quat a, vsr_quat b, float tol)
{
    return fabsf(a.w - b.w) <= tol && fabsf(a.x - b.x) <= tol && fabsf(a.y - b.y) <= tol && fabsf(a.z - b.z) <= tol;
}

static bool is_identity(vsr_quat q) { return quat_eq(q, vsr_quat_identity(), 0.0f); }

/* Seed 2: i^2 = j^2 = k^2 = -1, ij = k, ji = -k, jk = i, kj = -i, ki = j, ik = -j. */
static void test_hamilton_basis(void)
{
    vsr_quat one = Q(1, 0, 0, 0), i = Q(0, 1, 0, 0), j = Q(0, 0, 1, 0), k = Q(0, 0, 0, 1);
    vsr_quat m1 = Q(-1, 0, 0, 0);
    VT_CHECK(quat_eq(vsr_quat_mul(i, i), m1, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(j, j), m1, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(k, k), m1, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(i, j), k, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(j, i), vsr_quat_scale(k, -1), 0));
    VT_CHECK(quat_eq(vsr_quat_mul(j, k), i, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(k, j), vsr_quat_scale(i, -1), 0));
    VT_CHECK(quat_eq(vsr_quat_mul(k, i), j, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(i, k), vsr_quat_scale(j, -1), 0));
    VT_CHECK(quat_eq(vsr_quat_mul(one, k), k, 0) && quat_eq(vsr_quat_mul(k, one), k, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(vsr_quat_mul(i, j), k), m1, 0));   /* ijk = -1 */
}

/* Appendix A.2, each property on random quaternions, to float rounding. */
static void test_appendix_a_properties(void)
{
    vt_rng r = vt_rng_make(11);
    double worst = 0;
    for (int n = 0; n < 1000; n++) {
        vsr_quat p = draw_quat(&r, 2), q = draw_quat(&r, 2), s = draw_quat(&r, 2);
        float a = (float)vt_rng_uniform(&r, -3, 3);
        double scale = 8.0 * (double)(vsr_quat_norm(p) * vsr_quat_norm(q) * vsr_quat_norm(s) + 1.0f);
        double e[12];
        e[0] = rq_dist_sign(vsr_quat_add(p, vsr_quat_add(q, s)), rq_of(vsr_quat_add(vsr_quat_add(p, q), s)));
        e[1] = rq_dist_sign(vsr_quat_add(p, q), rq_of(vsr_quat_add(q, p)));
        e[2] = rq_dist_sign(vsr_quat_mul(p, vsr_quat_mul(q, s)), rq_of(vsr_quat_mul(vsr_quat_mul(p, q), s)));
        e[3] = rq_dist_sign(vsr_quat_scale(q, a), rq_of(vsr_quat_mul(Q(a, 0, 0, 0), q)));
        e[4] = rq_dist_sign(vsr_quat_mul(p, vsr_quat_add(q, s)), rq_of(vsr_quat_add(vsr_quat_mul(p, q), vsr_quat_mul(p, s))));
        e[5] = rq_dist_sign(vsr_quat_mul(vsr_quat_add(p, q), s), rq_of(vsr_quat_add(vsr_quat_mul(p, s), vsr_quat_mul(q, s))));
        e[6] = fabs((double)vsr_quat_norm(q) - sqrt((double)vsr_quat_mul(q, vsr_quat_conj(q)).w));
        e[7] = rq_dist_sign(vsr_quat_conj(vsr_quat_mul(p, q)), rq_of(vsr_quat_mul(vsr_quat_conj(q), vsr_quat_conj(p))));
        /* re and ve as (q +- conj q)/2 */
        vsr_quat sum = vsr_quat_scale(vsr_quat_add(q, vsr_quat_conj(q)), 0.5f);
        vsr_quat dif = vsr_quat_scale(vsr_quat_sub(q, vsr_quat_conj(q)), 0.5f);
        e[8] = fabs((double)(sum.w - vsr_quat_re(q))) + fabs((double)sum.x) + fabs((double)sum.y) + fabs((double)sum.z);
        vsr_vec3 ve = vsr_quat_ve(q);
        e[9] = fabs((double)dif.w) + fabs((double)(dif.x - ve.x)) + fabs((double)(dif.y - ve.y)) + fabs((double)(dif.z - ve.z));
        /* quotients: q (q^-1 p) = p and (p q^-1) q = p */
        e[10] = rq_dist_sign(vsr_quat_mul(q, vsr_quat_ldiv(q, p)), rq_of(p)) / (double)vsr_quat_norm(p);
        e[11] = rq_dist_sign(vsr_quat_mul(vsr_quat_rdiv(p, q), q), rq_of(p)) / (double)vsr_quat_norm(p);
        for (int t = 0; t < 10; t++) if (e[t] / (scale * EPS) > worst) worst = e[t] / (scale * EPS);
        if (e[10] / EPS > worst) worst = e[10] / EPS;
        if (e[11] / EPS > worst) worst = e[11] / EPS;
    }
    vt_measure("appendix_a_worst", worst, "eps(scaled)");
    VT_LE(worst, 16);
    /* PQ != QP in general */
    VT_CHECK(!quat_eq(vsr_quat_mul(Q(0, 1, 0, 0), Q(0, 0, 1, 0)), vsr_quat_mul(Q(0, 0, 1, 0), Q(0, 1, 0, 0)), 0.5f));
    /* vector-quaternion product: -p.q + p x q (seed 3.2.3) */
    vsr_vec3 a = vsr_vec3_make(1, 2, 3), b = vsr_vec3_make(-2, 0.5f, 4);
    vsr_quat ab = vsr_quat_mul(vsr_quat_from_vec3(a), vsr_quat_from_vec3(b));
    vsr_vec3 c = vsr_vec3_cross(a, b);
    VT_CHECK(quat_eq(ab, Q(-vsr_vec3_dot(a, b), c.x, c.y, c.z), 1e-6f));
    /* unit quaternion: U^-1 = conj U */
    vsr_quat u = vsr_quat_normalize(Q(1, 2, 3, 4));
    VT_CHECK(quat_eq(vsr_quat_inv(u), vsr_quat_conj(u), 2e-7f));
}

static void test_product_bound(void)
{
    vt_rng r = vt_rng_make(1);
    double worst = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        double s = pow(10.0, vt_rng_uniform(&r, -3, 3));
        vsr_quat p = draw_quat(&r, s), q = draw_quat(&r, 1.0 / s);
        rq ref = rq_mul(rq_of(p), rq_of(q));
        double e = rq_dist_sign(vsr_quat_mul(p, q), ref) / (rq_norm(rq_of(p)) * rq_norm(rq_of(q)));
        if (e / EPS > worst) worst = e / EPS;
    }
    vt_measure("mul_err", worst, "eps rel to norm(p) norm(q)");
    VT_LE(worst, 4);
}

static void test_norm_normalize_bounds(void)
{
    vt_rng r = vt_rng_make(2);
    double wn = 0, wu = 0, wd = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        double s = pow(10.0, vt_rng_uniform(&r, -30, 30));   /* 1e+-30: the scaled path too */
        vsr_quat q = draw_quat(&r, s);
        double ref = rq_norm(rq_of(q));
        double en = fabs((double)vsr_quat_norm(q) - ref) / ref;
        vsr_quat u = vsr_quat_normalize(q);
        double eu = fabs(rq_norm(rq_of(u)) - 1.0);
        double ed = rq_dist_sign(u, rq_scale(rq_of(q), 1.0 / ref));
        if (en / EPS > wn) wn = en / EPS;
        if (eu / EPS > wu) wu = eu / EPS;
        if (ed / EPS > wd) wd = ed / EPS;
    }
    vt_measure("norm_err", wn, "eps rel");
    vt_measure("normalize_unit_err", wu, "eps");
    vt_measure("normalize_dir_err", wd, "eps");
    VT_LE(wn, 2);
    VT_LE(wu, 2);
    VT_LE(wd, 4);
}

static void test_inverse_and_quotients(void)
{
    vt_rng r = vt_rng_make(3);
    double wi = 0, wl = 0, wr = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        double s = pow(10.0, vt_rng_uniform(&r, -30, 30));
        vsr_quat q = draw_quat(&r, s), p = draw_quat(&r, 1);
        rq rqq = rq_of(q), rp = rq_of(p);
        double n2 = rq_norm(rqq) * rq_norm(rqq);
        rq rinv = rq_scale(rq_conj(rqq), 1.0 / n2);
        double ei = rq_dist_sign(vsr_quat_inv(q), rinv) / rq_norm(rinv);
        rq rl = rq_mul(rinv, rp), rr = rq_mul(rp, rinv);   /* q^-1 p, p q^-1 */
        double el = rq_dist_sign(vsr_quat_ldiv(q, p), rl) / (rq_norm(rinv) * rq_norm(rp));
        double er = rq_dist_sign(vsr_quat_rdiv(p, q), rr) / (rq_norm(rinv) * rq_norm(rp));
        if (ei / EPS > wi) wi = ei / EPS;
        if (el / EPS > wl) wl = el / EPS;
        if (er / EPS > wr) wr = er / EPS;
    }
    vt_measure("inv_err", wi, "eps rel");
    vt_measure("ldiv_err", wl, "eps rel");
    vt_measure("rdiv_err", wr, "eps rel");
    VT_LE(wi, 4);
    VT_LE(wl, 8);
    VT_LE(wr, 8);
    /* the quotients solve q X = p and X q = p, and differ in general (seed 3.1.1) */
    vsr_quat q = Q(1, 2, -1, 0.5f), p = Q(-0.3f, 0.2f, 4, 1);
    VT_CHECK(quat_eq(vsr_quat_mul(q, vsr_quat_ldiv(q, p)), p, 1e-5f));
    VT_CHECK(quat_eq(vsr_quat_mul(vsr_quat_rdiv(p, q), q), p, 1e-5f));
    VT_CHECK(!quat_eq(vsr_quat_ldiv(q, p), vsr_quat_rdiv(p, q), 1e-2f));
}

static void test_corners(void)
{
    vsr_quat zero = Q(0, 0, 0, 0);
    float nan = NAN, inf = INFINITY;
    /* zero and non-finite normalise to identity, never NaN; detectable */
    VT_CHECK(is_identity(vsr_quat_normalize(zero)));
    VT_CHECK(vsr_quat_norm(zero) <= 0.0f);
    VT_CHECK(is_identity(vsr_quat_normalize(Q(nan, 0, 0, 0))));
    VT_CHECK(is_identity(vsr_quat_normalize(Q(1, inf, 0, 0))));
    VT_CHECK(is_identity(vsr_quat_normalize(Q(-inf, inf, nan, 1))));
    VT_CHECK(!vsr_quat_is_finite(Q(1, 0, nan, 0)) && !vsr_quat_is_finite(Q(1, 0, 0, -inf)));
    VT_CHECK(vsr_quat_is_finite(Q(1, 0, 0, FLT_MAX)));
    VT_CHECK(isnan(vsr_quat_norm(Q(nan, 1, 0, 0))));
    VT_CHECK(isinf(vsr_quat_norm(Q(inf, 1, 0, 0))));
    /* inverse of zero / non-finite is the zero quaternion */
    VT_CHECK(quat_eq(vsr_quat_inv(zero), zero, 0));
    VT_CHECK(quat_eq(vsr_quat_inv(Q(nan, 1, 1, 1)), zero, 0));
    VT_CHECK(quat_eq(vsr_quat_ldiv(zero, Q(1, 2, 3, 4)), zero, 0));
    VT_CHECK(quat_eq(vsr_quat_rdiv(Q(1, 2, 3, 4), zero), zero, 0));
    /* an inverse that overflows (|q| below 1 / FLT_MAX) is the zero quaternion
     * too, so the quotients stay finite (they gave (inf, nan, nan, nan)) */
    vsr_quat sq = Q(0x1p-149f, 0, 0, 0), sq2 = Q(0x1p-130f, 0x1p-131f, 0, 0);
    VT_CHECK(quat_eq(vsr_quat_inv(sq), zero, 0) && quat_eq(vsr_quat_inv(sq2), zero, 0));
    VT_CHECK(quat_eq(vsr_quat_ldiv(sq, Q(1, 0, 0, 0)), zero, 0));
    VT_CHECK(quat_eq(vsr_quat_rdiv(Q(1, 2, 3, 4), sq2), zero, 0));
    vsr_quat edge = vsr_quat_inv(Q(0x1p-127f, 0, 0, 0));   /* 2^127: still a float */
    VT_CHECK(edge.w == 0x1p127f && edge.x == 0.0f);
    /* 1e+-30 magnitudes: no overflow or underflow in norm, normalise, inverse */
    vsr_quat big = Q(1e30f, -2e30f, 3e30f, 0.5e30f), tiny = Q(1e-30f, -2e-30f, 3e-30f, 0.5e-30f);
    double nb = rq_norm(rq_of(big)), nt = rq_norm(rq_of(tiny));
    VT_NEAR(vsr_quat_norm(big) / nb, 1.0, 2 * EPS);
    VT_NEAR(vsr_quat_norm(tiny) / nt, 1.0, 2 * EPS);
    VT_NEAR(rq_norm(rq_of(vsr_quat_normalize(big))), 1.0, 2 * EPS);
    VT_NEAR(rq_norm(rq_of(vsr_quat_normalize(tiny))), 1.0, 2 * EPS);
    VT_NEAR(rq_norm(rq_of(vsr_quat_inv(big))) * nb, 1.0, 4 * EPS);
    VT_NEAR(rq_norm(rq_of(vsr_quat_inv(tiny))) * nt, 1.0, 4 * EPS);
    vsr_quat sub = Q(1e-40f, 0, 0, 0);   /* subnormal */
    VT_CHECK(is_identity(vsr_quat_normalize(sub)));
    VT_NEAR(vsr_quat_norm(sub) / 1e-40, 1.0, 1e-3);
    /* w = -0: sign of zero never matters */
    vsr_quat mz = Q(-0.0f, 0, 0, 0);
    VT_CHECK(is_identity(vsr_quat_normalize(mz)));
    vsr_quat pi_x = Q(-0.0f, 1, 0, 0);
    VT_NEAR(vsr_quat_angle(pi_x), 3.14159265358979, 4e-7);
    VT_CHECK(quat_eq(vsr_quat_normalize(pi_x), pi_x, 0));
    VT_CHECK(quat_eq(vsr_quat_mul(pi_x, vsr_quat_conj(pi_x)), Q(1, 0, 0, 0), 0));
    /* angle: non-finite -> pi; zero -> 0 */
    VT_NEAR(vsr_quat_angle(Q(nan, 0, 0, 0)), 3.14159265358979, 4e-7);
    VT_NEAR(vsr_quat_angle(zero), 0, 0);
    VT_NEAR(vsr_quat_angle_between(Q(1, 0, 0, 0), Q(inf, 0, 0, 0)), 3.14159265358979, 4e-7);
}

static void test_angle(void)
{
    vt_rng r = vt_rng_make(4);
    double worst = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_quat a = draw_unit_quat(&r), b = draw_unit_quat(&r);
        double ref = rq_angle_between(rq_of(a), rq_of(b));
        double e = fabs((double)vsr_quat_angle_between(a, b) - ref);
        if (e / EPS > worst) worst = e / EPS;
    }
    vt_measure("angle_between_err", worst, "eps abs rad");
    VT_LE(worst, 16);
    /* tiny angles keep full relative precision (2 atan2 form, not acos) */
    vsr_quat t = vsr_quat_from_rotvec(vsr_vec3_make(0, 0, 1e-6f));
    VT_NEAR(vsr_quat_angle(t) / 1e-6, 1.0, 4 * EPS);
    VT_NEAR(vsr_quat_angle(vsr_quat_scale(t, -3.0f)) / 1e-6, 1.0, 4 * EPS);
    /* non-unit inputs of any scale: the product of 1e20s overflows and of
     * 1e-25s underflows; both still give the 1 rad between them */
    vsr_quat a = draw_unit_quat(&r), b = vsr_quat_mul(a, vsr_quat_from_rotvec(vsr_vec3_make(0.6f, 0, -0.8f)));
    static const float scales[][2] = { { 1e20f, 1e20f }, { 1e-25f, 1e-25f }, { 3e38f, 1e-38f }, { 1e-38f, 2.0f }, { 7.0f, 1.0f } };
    for (int k = 0; k < 5; k++)
        VT_NEAR(vsr_quat_angle_between(vsr_quat_scale(a, scales[k][0]), vsr_quat_scale(b, scales[k][1])), 1.0, 8 * EPS);
    VT_NEAR(vsr_quat_angle_between(vsr_quat_make(0, 0, 0, 0), b), 0, 0);   /* zero -> 0 */
    /* The top of [0, pi] is pi rounded to float (README "Conventions"):
     * reached at exactly pi, never exceeded, also for w = -0 */
    const float pi_f = 3.14159274f;
    VT_CHECK(vsr_quat_angle(vsr_quat_make(0, 1, 0, 0)) == pi_f && vsr_quat_angle(vsr_quat_make(-0.0f, 0, 0, -2)) == pi_f);
    VT_CHECK(vsr_quat_angle_between(vsr_quat_identity(), vsr_quat_make(0, 0, 1, 0)) == pi_f);
    bool top_ok = true;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_quat u = draw_unit_quat(&r);
        u.w *= 1e-6f;   /* near pi */
        top_ok = top_ok && vsr_quat_angle(u) <= pi_f && vsr_quat_angle_between(vsr_quat_identity(), u) <= pi_f;
    }
    VT_CHECK(top_ok);
}

static void test_parallel_perpendicular(void)
{
    vsr_quat a = Q(0.3f, 1, 2, 3), b = Q(-5, 2, 4, 6), c = Q(1, -2, 1, 0), d = Q(1, 0, 0, 0);
    VT_CHECK(vsr_quat_parallel(a, b, 1e-6f));
    VT_CHECK(!vsr_quat_parallel(a, c, 1e-3f));
    VT_CHECK(vsr_quat_perpendicular(a, c, 1e-6f));
    VT_CHECK(!vsr_quat_perpendicular(a, b, 1e-3f));
    VT_CHECK(vsr_quat_parallel(a, d, 0) && vsr_quat_perpendicular(a, d, 0));   /* zero vector part */
    VT_CHECK(vsr_quat_parallel(Q(0, 1e-30f, 2e-30f, 3e-30f), Q(0, 1e30f, 2e30f, 3e30f), 1e-6f));
    VT_CHECK(!vsr_quat_parallel(Q(0, NAN, 0, 0), a, 1));
    /* vector parts whose norm overflows or is subnormal (fuzz finding F2) */
    VT_CHECK(!vsr_quat_parallel(Q(0, -3.39e38f, 0, 1.75e38f), Q(0, 1, 0, 0), 0));
    VT_CHECK(!vsr_quat_perpendicular(Q(0, -3.39e38f, 0, 1.75e38f), Q(0, 1, 0, 0), 0));
    VT_CHECK(vsr_quat_parallel(Q(0, 1.47e-39f, 0, 0), Q(0, 1, 0, 0), 0.1f));
    VT_CHECK(vsr_quat_perpendicular(Q(0, 1.47e-39f, 0, 0), Q(0, 0, 1, 0), 0.1f));
    /* seed 3.2.4 definitions: S = p_v q_v; parallel iff S - conj S = 0, perpendicular iff S + conj S = 0 */
    vsr_quat s_ab = vsr_quat_mul(vsr_quat_from_vec3(vsr_quat_ve(a)), vsr_quat_from_vec3(vsr_quat_ve(b)));
    VT_CHECK(vsr_vec3_norm(vsr_quat_ve(vsr_quat_sub(s_ab, vsr_quat_conj(s_ab)))) < 1e-5f);
    vsr_quat s_ac = vsr_quat_mul(vsr_quat_from_vec3(vsr_quat_ve(a)), vsr_quat_from_vec3(vsr_quat_ve(c)));
    VT_CHECK(fabsf(vsr_quat_add(s_ac, vsr_quat_conj(s_ac)).w) < 1e-6f);
}

static void test_deriv(void)
{
    /* dU/dt = U P^b / 2 (seed 4.4) against a central difference of U(t) = U0 Q(omega t) */
    vsr_quat u0 = vsr_quat_normalize(Q(0.5f, -0.1f, 0.7f, 0.2f));
    vsr_vec3 w = vsr_vec3_make(0.3f, -1.2f, 0.8f);
    rq ru0 = rq_of(u0);
    double h = 1e-4;
    rv wp = { w.x * h, w.y * h, w.z * h }, wm = { -w.x * h, -w.y * h, -w.z * h };
    rq up = rq_mul(ru0, rv_to_quat(wp)), um = rq_mul(ru0, rv_to_quat(wm));
    rq fd = rq_scale((rq){ up.w - um.w, up.x - um.x, up.y - um.y, up.z - um.z }, 1.0 / (2 * h));
    VT_CHECK(rq_dist_sign(vsr_quat_deriv(u0, w), fd) < 1e-6);
    /* the derivative of a unit quaternion is tangent: u . du = 0 */
    VT_NEAR(vsr_quat_dot(u0, vsr_quat_deriv(u0, w)), 0.0, 1e-7);
    /* n-frame form: dU/dt = P^n U / 2 with P^n = U P^b conj(U) */
    vsr_vec3 w_n = vsr_quat_rotate(u0, w);
    vsr_quat dn = vsr_quat_scale(vsr_quat_mul(vsr_quat_from_vec3(w_n), u0), 0.5f);
    VT_CHECK(quat_eq(dn, vsr_quat_deriv(u0, w), 1e-6f));
}

/* Corners found unchecked by mutation testing (make mutate): a NaN in any
 * one component makes norm_scaled NaN (not Inf), also next to an Inf; the
 * predicates hold at tol 0 for exactly parallel / perpendicular parts, and
 * for a zero vector part at any tol; the
 * angle ignores the scale of u, near FLT_MAX and near FLT_MIN. */
static void test_mutation_corners(void)
{
    int bad = 0;
    for (int i = 0; i < 4; i++) {
        float c[4] = { 1, 2, 3, 4 };
        c[i] = NAN;
        if (!isnan(vsr_quat_norm_scaled(c[0], c[1], c[2], c[3]))) bad++;
        c[(i + 1) % 4] = INFINITY;
        if (!isnan(vsr_quat_norm_scaled(c[0], c[1], c[2], c[3]))) bad++;
    }
    VT_CHECK(bad == 0);
    vsr_quat p = Q(0.3f, 0, -2, 0);                    /* on an axis: the cross product is exactly 0, FMA or not */
    VT_CHECK(vsr_quat_parallel(p, Q(-1, 0, 8, 0), 0.0f));
    VT_CHECK(vsr_quat_perpendicular(Q(1, 1, 0, 0), Q(-1, 0, 0, 3), 0.0f));
    /* a zero vector part is parallel and perpendicular to everything (quat.h), whatever tol */
    VT_CHECK(vsr_quat_parallel(Q(1, 0, 0, 0), p, -1.0f) && vsr_quat_perpendicular(p, Q(2, 0, 0, 0), -1.0f));
    VT_CHECK(vsr_quat_parallel(Q(1, 0, 0, 0), Q(3, 0, 0, 0), -1.0f));
    vsr_quat u = vsr_quat_normalize(Q(0.3f, -0.5f, 0.7f, 0.4f));
    float a = vsr_quat_angle(u);
    VT_NEAR(vsr_quat_angle(vsr_quat_scale(u, 1e30f)), a, 4 * EPS);
    VT_NEAR(vsr_quat_angle(vsr_quat_scale(u, 1e-30f)), a, 4 * EPS);
}

/* The vector routines against double: |v| (relative) and v/|v| over 1e+-37
 * (|v|^2 under- and overflows in float, the scaled path), a x b relative to
 * |a| |b|. */
static void test_vec3_bounds(void)
{
    vt_rng r = vt_rng_make(9);
    double wn = 0, wd = 0, wc = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_vec3 v = draw_vec3(&r, pow(10.0, vt_rng_uniform(&r, -37, 37)));
        rv d = rv_of(v);
        double ref = rv_norm(d);
        double en = fabs((double)vsr_vec3_norm(v) - ref) / ref;
        vsr_vec3 u = vsr_vec3_normalize(v);
        double ed = rv_dist(u, (rv){ d.x / ref, d.y / ref, d.z / ref });
        vsr_vec3 a = draw_vec3(&r, 10.0), b = draw_vec3(&r, 0.1);
        rv ra = rv_of(a), rb = rv_of(b);
        rv rc = { ra.y * rb.z - ra.z * rb.y, ra.z * rb.x - ra.x * rb.z, ra.x * rb.y - ra.y * rb.x };
        vsr_vec3 c = vsr_vec3_cross(a, b);
        double ec = rv_dist(c, rc) / (rv_norm(ra) * rv_norm(rb));
        ref_worst(&wn, en / EPS);
        ref_worst(&wd, ed / EPS);
        ref_worst(&wc, ec / EPS);
    }
    vt_measure("vec3_norm_err", wn, "eps rel");
    vt_measure("vec3_normalize_err", wd, "eps");
    vt_measure("vec3_cross_err", wc, "eps rel to norm(a) norm(b)");
    VT_LE(wn, 2);
    VT_LE(wd, 4);
    VT_LE(wc, 2);
}

/* ---- condition outcomes found untaken by make test-coverage ------------- */

/* Each component alone non-finite: is_finite false, the scaled norm NaN or
 * Inf (vec3.h); a vector part that is not finite in q alone: neither
 * parallel nor perpendicular (quat.h). */
static void test_coverage_corners(void)
{
    int bad = 0;
    for (int i = 0; i < 3; i++) {
        float c[3] = { 1, 2, 3 };
        c[i] = NAN;
        if (vsr_vec3_is_finite(vsr_vec3_make(c[0], c[1], c[2]))) bad++;
        if (!isnan(vsr_vec3_norm_scaled(c[0], c[1], c[2]))) bad++;
        c[i] = -INFINITY;
        if (vsr_vec3_is_finite(vsr_vec3_make(c[0], c[1], c[2]))) bad++;
        if (!(vsr_vec3_norm_scaled(c[0], c[1], c[2]) == INFINITY)) bad++;
    }
    VT_CHECK(bad == 0);
    vsr_quat p = Q(1, 2, 3, 4), qn = Q(1, 0, NAN, 0);
    VT_CHECK(!vsr_quat_parallel(p, qn, 1.0f) && !vsr_quat_perpendicular(p, qn, 1.0f));
}


/* The rescaling routines at the ends of the float range: subnormal
 * components (down to 2^-149) and components above 2^126, where the power of
 * two is applied in two steps. norm, normalize and inv of q, and norm and
 * normalize of its vector part, against double on the float components (a
 * subnormal norm within its half ulp: the error relative to FLT_MIN). */
static void test_extreme_magnitudes(void)
{
    static const float mags[6] = { 0x1p-149f, 0x1p-140f, 3e-42f, 1e-39f, 2e38f, 3.3e38f };
    static const float dir[4] = { 0.3f, -0.5f, 0.7f, 0.4f };
    double worst = 0.0;
    int bad = 0;
    for (int i = 0; i < 6; i++) {
        for (int k = 0; k < 4; k++) {
            float c[4];
            for (int j = 0; j < 4; j++) c[j] = mags[i] * dir[(j + k) % 4];
            vsr_quat q = vsr_quat_make(c[0], c[1], c[2], c[3]);
            double n = sqrt((double)c[0] * c[0] + (double)c[1] * c[1] + (double)c[2] * c[2] + (double)c[3] * c[3]);
            double nv = sqrt((double)c[1] * c[1] + (double)c[2] * c[2] + (double)c[3] * c[3]);
            /* a subnormal norm has subnormal ulps: relative to max(n, FLT_MIN) */
            double e_n = fabs(vsr_quat_norm(q) - n) / fmax(n, FLT_MIN);
            vsr_quat u = vsr_quat_normalize(q);
            double e_u = fabs(u.w - c[0] / n) + fabs(u.x - c[1] / n) + fabs(u.y - c[2] / n) + fabs(u.z - c[3] / n);
            vsr_vec3 v = vsr_vec3_normalize(vsr_vec3_make(c[1], c[2], c[3]));
            double e_v = fabs(v.x - c[1] / nv) + fabs(v.y - c[2] / nv) + fabs(v.z - c[3] / nv);
            double e_vn = fabs(vsr_vec3_norm(vsr_vec3_make(c[1], c[2], c[3])) - nv) / fmax(nv, FLT_MIN);
            double e = fmax(fmax(e_n, e_vn), fmax(e_u, e_v)) / FLT_EPSILON;
            if (!(e <= 4.0)) { bad++; printf("    mag %g k %d: %g eps\n", (double)mags[i], k, e); }
            if (e > worst) worst = e;
            /* inverse: zero where it overflows (|q| below 1 / FLT_MAX), else
             * conj(q) / |q|^2, subnormal above about 1e38 */
            vsr_quat r = vsr_quat_inv(q);
            double n2 = n * n, ri[4] = { c[0] / n2, -c[1] / n2, -c[2] / n2, -c[3] / n2 };
            if (n < 1.0 / FLT_MAX) { if (!(r.w == 0.0f && r.x == 0.0f && r.y == 0.0f && r.z == 0.0f)) bad++; }
            else {
                double got[4] = { r.w, r.x, r.y, r.z };
                for (int j = 0; j < 4; j++)
                    if (!(fabs(got[j] - ri[j]) <= 3.0 * FLT_EPSILON * fabs(ri[j]) + 0x1p-149)) bad++;
            }
        }
    }
    /* from_two_vectors depends on the directions alone: vectors scaled by
     * 2^-140 ... 2^127 give the rotation of the same vectors scaled back
     * (exactly: powers of two; subnormal components keep fewer bits) */
    static const int pw[5] = { -140, -130, -60, 100, 127 };
    vsr_vec3 f = vsr_vec3_make(0.3f, -0.8f, 0.5f), t = vsr_vec3_make(-0.6f, 0.2f, 0.9f);
    double worst2 = 0.0;
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++) {
            vsr_vec3 fs = vsr_vec3_scale(f, ldexpf(1.0f, pw[i])), ts = vsr_vec3_scale(t, ldexpf(1.0f, pw[j]));
            vsr_quat r = vsr_quat_from_two_vectors(fs, ts);
            vsr_vec3 fb = vsr_vec3_scale(vsr_vec3_scale(fs, ldexpf(1.0f, -pw[i] / 2)), ldexpf(1.0f, -pw[i] + pw[i] / 2));
            vsr_vec3 tb = vsr_vec3_scale(vsr_vec3_scale(ts, ldexpf(1.0f, -pw[j] / 2)), ldexpf(1.0f, -pw[j] + pw[j] / 2));
            vsr_quat r0 = vsr_quat_from_two_vectors(fb, tb);   /* 2^-p in two exact steps */
            double d = (fabs(r.w - r0.w) + fabs(r.x - r0.x) + fabs(r.y - r0.y) + fabs(r.z - r0.z)) / FLT_EPSILON;
            if (d > worst2) worst2 = d;
        }
    VT_CHECK(bad == 0);
    VT_LE(worst2, 1.0);
    vt_measure("extreme_magnitude_err", worst, "eps (norm, normalize, vec3 norm and normalize; 2^-149 to 3.3e38)");
    vt_measure("extreme_two_vectors_diff", worst2, "eps (vectors scaled by 2^-140 to 2^127 against unit scale)");
}

/* vsr_sqrtf_soft (src/sqrt.c, the square root of cores without an FPU one)
 * bit for bit as sqrtf: [1, 4) (both exponent parities, every 7th float on
 * the host, every 997th on a target), random positive floats from 2^-149 to
 * FLT_MAX, both sides of the subnormal boundary, and the specials. */
static void test_sqrt_soft(void)
{
#if defined(__arm__) || defined(__riscv)
    const uint32_t stride = 997u; const int n_rand = 5000;
#else
    const uint32_t stride = 7u; const int n_rand = 300000;
#endif
    long bad = 0, n = 0;
    union { uint32_t u; float f; } b;
    for (uint32_t u = 0x3F800000u; u < 0x40800000u; u += stride) {
        b.u = u;
        float got = vsr_sqrtf_soft(b.f), want = sqrtf(b.f);
        if (memcmp(&got, &want, sizeof got) != 0 && bad++ < 3) printf("    sqrt(%a): %a, want %a\n", b.f, got, want);
        n++;
    }
    vt_rng g = vt_rng_make(1729);
    for (int i = 0; i < n_rand; i++) {
        b.u = (uint32_t)vt_rng_u64(&g) % 0x7F800000u;          /* positive, finite, subnormals too */
        float got = vsr_sqrtf_soft(b.f), want = sqrtf(b.f);
        if (memcmp(&got, &want, sizeof got) != 0 && bad++ < 6) printf("    sqrt(%a): %a, want %a\n", b.f, got, want);
        n++;
    }
    VT_CHECK(bad == 0);
    float z = vsr_sqrtf_soft(-0.0f);
    VT_CHECK(z == 0.0f && signbit(z) && vsr_sqrtf_soft(0.0f) == 0.0f && !signbit(vsr_sqrtf_soft(0.0f)));
    VT_CHECK(vsr_sqrtf_soft(INFINITY) == INFINITY && isnan(vsr_sqrtf_soft(-1.0f)) && isnan(vsr_sqrtf_soft(NAN)) &&
             isnan(vsr_sqrtf_soft(-INFINITY)) && isnan(vsr_sqrtf_soft(-0x1p-149f)));
    VT_CHECK(vsr_sqrtf_soft(0x1p-149f) == sqrtf(0x1p-149f) && vsr_sqrtf_soft(FLT_MAX) == sqrtf(FLT_MAX));
    /* the two sides of the subnormal boundary: FLT_MIN and the largest subnormal */
    VT_CHECK(vsr_sqrtf_soft(FLT_MIN) == sqrtf(FLT_MIN) && vsr_sqrtf_soft(0x1.fffffcp-127f) == sqrtf(0x1.fffffcp-127f));
    vt_measure("sqrt_soft_mismatches", (double)bad, "against sqrtf, bit for bit");
    (void)n;
}

/* src/pow2.h, the bit-operation frexpf / ldexpf the rescaling routines use:
 * the same exponent as frexpf for every positive float drawn (subnormals
 * too), and x 2^e bit for bit as ldexpf wherever the result is normal or
 * zero, within one subnormal ulp where it is subnormal, infinite where
 * ldexpf overflows. */
static void test_pow2(void)
{
    vt_rng g = vt_rng_make(314);
    long bad_e = 0, bad_x = 0, sub = 0;
    for (int i = 0; i < 100000; i++) {
        union { uint32_t u; float f; } b;
        b.u = (uint32_t)vt_rng_u64(&g) & 0x7FFFFFFFu;
        if (i % 5 == 0) b.u &= 0x007FFFFFu;                 /* subnormal (or zero) */
        if (!isfinite(b.f) || b.f == 0.0f) continue;
        int e0;
        (void)frexpf(b.f, &e0);
        if (vsr_frexp_e(b.f) != e0) bad_e++;
        int e = (int)(vt_rng_u64(&g) % 507u) - 252;          /* [-252, 254] */
        float want = ldexpf(b.f, e), got = vsr_ldexpf(b.f, e);
        if (memcmp(&want, &got, sizeof want) == 0) continue;
        if (fabsf(want) < FLT_MIN && fabsf(got - want) <= 0x1p-149f) { sub++; continue; }
        if (bad_x++ < 3) printf("    %a 2^%d: %a, want %a\n", b.f, e, got, want);
    }
    VT_CHECK(bad_e == 0 && bad_x == 0);
    vt_measure("pow2_ldexp_subnormal_1ulp", (double)sub, "of 100000 (double rounding below FLT_MIN)");
}

void suite_quat(void)
{
    test_hamilton_basis();
    test_appendix_a_properties();
    test_product_bound();
    test_norm_normalize_bounds();
    test_vec3_bounds();
    test_inverse_and_quotients();
    test_corners();
    test_angle();
    test_parallel_perpendicular();
    test_deriv();
    test_mutation_corners();
    test_coverage_corners();
    test_pow2();
    test_sqrt_soft();
    test_extreme_magnitudes();
}
