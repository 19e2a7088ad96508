/* Interpolation: slerp against the double reference, its corners, nlerp, and
 * the seed's 4.5 construction. */
#include <float.h>
#include "vt.h"
#include "ref.h"

#define N_RANDOM 10000

static void test_slerp_bound(void)
{
    vt_rng r = vt_rng_make(31);
    double worst = 0, wunit = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_quat a = draw_unit_quat(&r), b = draw_unit_quat(&r);
        if (n % 4 == 1) b = vsr_quat_normalize(vsr_quat_add(a, vsr_quat_scale(draw_quat(&r, 1), 1e-3f)));  /* close */
        if (n % 4 == 2) b = vsr_quat_scale(b, -1.0f);
        float t = (float)vt_rng_uniform(&r, 0, 1);
        vsr_quat s = vsr_quat_slerp(a, b, t);
        double e = rq_dist_sign(s, rq_slerp(rq_of(a), rq_of(b), t));
        if (e / EPS > worst) worst = e / EPS;
        double eu = fabs(rq_norm(rq_of(s)) - 1);
        if (eu / EPS > wunit) wunit = eu / EPS;
    }
    vt_measure("slerp_err", worst, "eps");
    vt_measure("slerp_unit_err", wunit, "eps");
    VT_LE(worst, 16);
    VT_LE(wunit, 2);
}

/* t outside [0, 1]: constant rate for any t (the weights (1 - t) a + t b
 * cancel at large |t|, and their small-angle series holds for |t| <= 1 only).
 * The error is measured in units of eps (1 + |t|): the inputs' own rounding
 * (an ulp across the arc, at any angle) is carried |t| times. */
static void test_slerp_extrapolate(void)
{
    static const float ts[] = { -1e6f, -1000.0f, -3.0f, -1.0f, -1e-3f, 1.001f, 1.5f, 2.0f, 10.0f, 100.0f, 1000.0f, 1e6f };
    vt_rng r = vt_rng_make(33);
    double worst = 0;
    for (int n = 0; n < 2000; n++) {
        vsr_quat a = draw_unit_quat(&r), b = draw_unit_quat(&r);
        if (n % 3 == 1) b = vsr_quat_normalize(vsr_quat_add(a, vsr_quat_scale(draw_quat(&r, 1), 1e-3f)));   /* close */
        if (n % 3 == 2) b = vsr_quat_mul(a, vsr_quat_from_rotvec(vsr_vec3_make(0, 0, 1.999e-3f)));   /* 4-D angle just under the series limit */
        for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
            double e = rq_dist_sign(vsr_quat_slerp(a, b, ts[k]), rq_slerp(rq_of(a), rq_of(b), ts[k]));
            double rel = e / (EPS * (1.0 + fabs((double)ts[k])));
            if (rel > worst) worst = rel;
        }
    }
    vt_measure("slerp_extrapolate_err", worst, "eps (1 + |t|)");
    VT_LE(worst, 8);
    /* interp.h: a t whose angle t th overflows gives the identity (a unit,
     * finite result however large t is); 2e38 still extrapolates */
    vsr_quat a = vsr_quat_normalize(vsr_quat_make(0.3f, -0.5f, 0.7f, 0.1f));
    vsr_quat b = vsr_quat_normalize(vsr_quat_make(-0.2f, 0.4f, 0.1f, 0.9f));
    vsr_quat big = vsr_quat_slerp(a, b, FLT_MAX), nbig = vsr_quat_slerp(a, b, -FLT_MAX);
    VT_CHECK(big.w == 1.0f && big.x == 0.0f && big.y == 0.0f && big.z == 0.0f);
    VT_CHECK(nbig.w == 1.0f && nbig.x == 0.0f && nbig.y == 0.0f && nbig.z == 0.0f);
    vsr_quat two = vsr_quat_slerp(a, b, 2e38f);
    VT_CHECK(vsr_quat_is_finite(two) && fabs(rq_norm(rq_of(two)) - 1.0) < 4 * EPS && two.w != 1.0f);
}

static void test_slerp_corners(void)
{
    vsr_quat a = vsr_quat_normalize(vsr_quat_make(0.3f, -0.5f, 0.7f, 0.1f));
    vsr_quat b = vsr_quat_normalize(vsr_quat_make(-0.2f, 0.4f, 0.1f, 0.9f));
    /* end points, shortest path (the result at t=1 is b or -b) */
    VT_CHECK(rq_dist_sign(vsr_quat_slerp(a, b, 0), rq_of(a)) < 2 * EPS);
    VT_CHECK(rq_dist_sign(vsr_quat_slerp(a, b, 1), rq_of(b)) < 4 * EPS);
    /* constant angular rate: angle(a, slerp(t)) = t angle(a, b) */
    float th = vsr_quat_angle_between(a, b);
    for (int k = 1; k < 10; k++) {
        float t = (float)k / 10.0f;
        VT_NEAR(vsr_quat_angle_between(a, vsr_quat_slerp(a, b, t)), t * th, 8 * EPS);
    }
    /* shorter arc: with -b the path is the same rotation sequence */
    vsr_quat s1 = vsr_quat_slerp(a, b, 0.3f), s2 = vsr_quat_slerp(a, vsr_quat_scale(b, -1), 0.3f);
    VT_CHECK(rq_dist_sign(s1, rq_of(s2)) < 4 * EPS);
    /* nearly equal inputs: 1e-6 rad apart, no 0/0, still on the arc */
    vsr_quat c = vsr_quat_mul(a, vsr_quat_from_rotvec(vsr_vec3_make(1e-6f, 0, 0)));
    vsr_quat m = vsr_quat_slerp(a, c, 0.5f);
    VT_CHECK(vsr_quat_is_finite(m));
    VT_NEAR(vsr_quat_angle_between(a, m), 0.5e-6, 1e-7);
    VT_CHECK(rq_dist_sign(vsr_quat_slerp(a, a, 0.7f), rq_of(a)) < 2 * EPS);
    /* antipodal inputs (b = -a, the same rotation): the result is that rotation */
    vsr_quat na = vsr_quat_scale(a, -1);
    VT_CHECK(rq_dist_sign(vsr_quat_slerp(a, na, 0.5f), rq_of(a)) < 2 * EPS);
    /* 180 deg rotations apart (a.b = 0 on the 4-sphere): still unit and halfway */
    vsr_quat e = vsr_quat_mul(a, vsr_quat_make(0, 1, 0, 0));
    vsr_quat h = vsr_quat_slerp(a, e, 0.5f);
    VT_NEAR(vsr_quat_angle_between(a, h), 3.14159265358979 / 2, 8 * EPS);
    /* non-unit inputs are normalised; non-finite -> identity */
    VT_CHECK(rq_dist_sign(vsr_quat_slerp(vsr_quat_scale(a, 7), vsr_quat_scale(b, 0.01f), 0.4f),
                          rq_of(vsr_quat_slerp(a, b, 0.4f))) < 4 * EPS);
    vsr_quat bad = vsr_quat_slerp(a, vsr_quat_make(NAN, 0, 0, 0), 0.5f);
    VT_CHECK(bad.w >= 1.0f && bad.x <= 0.0f && bad.x >= 0.0f);
    VT_CHECK(vsr_quat_slerp(a, b, NAN).w >= 1.0f);
    /* zero quaternion (normalises to identity) gives a unit result */
    VT_NEAR(rq_norm(rq_of(vsr_quat_slerp(vsr_quat_make(0, 0, 0, 0), b, 0.5f))), 1, 2 * EPS);
}

static void test_nlerp(void)
{
    vt_rng r = vt_rng_make(32);
    double wunit = 0, wdev = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_quat a = draw_unit_quat(&r), b = draw_unit_quat(&r);
        float t = (float)vt_rng_uniform(&r, 0, 1);
        vsr_quat q = vsr_quat_nlerp(a, b, t);
        double eu = fabs(rq_norm(rq_of(q)) - 1);
        if (eu / EPS > wunit) wunit = eu / EPS;
        /* on the same great circle as slerp, at most a few degrees off in parameter */
        double d = rq_angle_between(rq_of(q), rq_slerp(rq_of(a), rq_of(b), t));
        if (d > wdev) wdev = d;
    }
    vt_measure("nlerp_unit_err", wunit, "eps");
    vt_measure("nlerp_vs_slerp_max", wdev, "rad");
    VT_LE(wunit, 2);
    VT_LE(wdev, 0.15);   /* the known non-constant rate of nlerp: < 8.6 deg over 90 deg arcs */
    vsr_quat a = vsr_quat_normalize(vsr_quat_make(1, 2, 3, 4));
    VT_CHECK(rq_dist_sign(vsr_quat_nlerp(a, vsr_quat_scale(a, -1), 0.5f), rq_of(a)) < 2 * EPS);
    VT_CHECK(rq_dist_sign(vsr_quat_nlerp(a, vsr_quat_make(0, 0, 0, 0), 1.0f), rq_of(a)) < 2 * EPS);   /* degenerate -> a */
    /* the shorter arc at any scale (F14: a.b underflowed to 0 or overflowed
     * to NaN, and b was not negated): tiny, huge and nearly perpendicular */
    static const float scales[4] = { 0x1p-84f, 0x1p-60f, 0x1p70f, 0x1p120f };
    for (int n = 0; n < 400; n++) {
        vsr_quat ua = draw_unit_quat(&r), ub = draw_unit_quat(&r);
        float sa = scales[n % 4], sb = scales[(n / 4) % 4];
        float t = (float)vt_rng_uniform(&r, 0, 1);
        vsr_quat ref = vsr_quat_nlerp(ua, ub, t);   /* unit inputs: the sign of a.b is plain */
        if (vsr_quat_dot(ua, ub) > -1e-3f && vsr_quat_dot(ua, ub) < 1e-3f) continue;
        vsr_quat q = vsr_quat_nlerp(vsr_quat_scale(ua, sa), vsr_quat_scale(ub, sb), t);
        if (sa != sb) continue;   /* unequal scales weight the ends differently: only the arc is checked */
        VT_LE(rq_dist_sign(q, rq_of(ref)), 4 * EPS);
    }
    for (int n = 0; n < 400; n++) {   /* unequal scales: same half of the 4-sphere as the unit-input result */
        vsr_quat ua = draw_unit_quat(&r), ub = draw_unit_quat(&r);
        if (vsr_quat_dot(ua, ub) > -1e-3f && vsr_quat_dot(ua, ub) < 1e-3f) continue;
        vsr_quat q = vsr_quat_nlerp(vsr_quat_scale(ua, scales[n % 4]), vsr_quat_scale(ub, scales[(n / 4) % 4]), 0.5f);
        vsr_quat ubs = vsr_quat_dot(ua, ub) < 0.0f ? vsr_quat_scale(ub, -1.0f) : ub;
        VT_CHECK(vsr_quat_dot(q, ua) >= 0.0f && vsr_quat_dot(q, ubs) >= 0.0f);
    }
    vsr_quat ta = vsr_quat_make(0x1p-84f, 0, 0, 0), tb = vsr_quat_make(-0x1.8p-85f, 0x1p-84f, 0, 0);
    vsr_quat tq = vsr_quat_nlerp(ta, tb, 0.5f);
    VT_CHECK(tq.w > 0.8f && tq.x < -0.4f);   /* (0.868, -0.496, 0, 0), not (0.243, 0.970, 0, 0) */
    /* a subnormal combination is still normalised (F1) */
    vsr_quat sn = vsr_quat_nlerp(vsr_quat_make(7e-45f, 0, 0, 0), vsr_quat_make(0, 0, 0, 0), 0.0f);
    VT_NEAR(sn.w, 1, 0); VT_CHECK(vsr_quat_is_finite(sn));
}

/* Seed 4.5: U_x0 = U10 (cos phi + u21 sin phi) walks the great circle from
 * U10 (phi = 0) to U20 (phi = phi21 = acos(re U21)). */
static void test_interp_seed(void)
{
    vt_rng r = vt_rng_make(33);
    double worst = 0;
    for (int n = 0; n < 1000; n++) {
        vsr_quat u10 = draw_unit_quat(&r), u20 = draw_unit_quat(&r);
        if (vsr_quat_dot(u10, u20) < 0) u20 = vsr_quat_scale(u20, -1);   /* compare on the short arc */
        rq u21 = rq_mul(rq_conj(rq_of(u10)), rq_of(u20));
        double phi21 = acos(u21.w > 1 ? 1 : u21.w);
        float frac = (float)vt_rng_uniform(&r, 0, 1);
        vsr_quat x = vsr_quat_interp_seed(u10, u20, (float)(frac * phi21));
        /* on the short arc it is slerp at t = frac */
        double e = rq_dist_sign(x, rq_slerp(rq_of(u10), rq_of(u20), frac));
        if (e / EPS > worst) worst = e / EPS;
    }
    vt_measure("interp_seed_err", worst, "eps");
    VT_LE(worst, 16);
    vsr_quat u10 = vsr_quat_normalize(vsr_quat_make(0.1f, 0.9f, -0.3f, 0.2f));
    vsr_quat u20 = vsr_quat_normalize(vsr_quat_make(0.8f, -0.1f, 0.5f, 0.2f));
    VT_CHECK(rq_dist_sign(vsr_quat_interp_seed(u10, u20, 0), rq_of(u10)) < 2 * EPS);
    rq u21 = rq_mul(rq_conj(rq_of(u10)), rq_of(u20));
    VT_CHECK(rq_dist_sign(vsr_quat_interp_seed(u10, u20, (float)acos(u21.w)), rq_of(u20)) < 8 * EPS);
    /* nearly antipodal with a subnormal relative vector part (F6): finite, unit */
    vsr_quat na = vsr_quat_interp_seed(vsr_quat_make(-1, 7e-45f, 0, 0), vsr_quat_make(1, 0, 0, 0), 1.0f);
    VT_CHECK(vsr_quat_is_finite(na)); VT_NEAR(rq_norm(rq_of(na)), 1, 2 * EPS);
    /* equal inputs: phi21 = 0, phi clamps to it; returns U10. Beyond phi21 it stops at U20. */
    VT_CHECK(rq_dist_sign(vsr_quat_interp_seed(u10, u10, 0.3f), rq_of(u10)) < 2 * EPS);
    VT_CHECK(rq_dist_sign(vsr_quat_interp_seed(u10, u20, 3.0f), rq_of(u20)) < 8 * EPS);
}

/* interp_seed corners (found unchecked by mutation testing): a non-finite
 * phi gives U10 itself (interp.h); a negative one is clamped to 0; antipodal
 * inputs give U10. */
static void test_interp_seed_phi(void)
{
    vsr_quat u10 = vsr_quat_normalize(vsr_quat_make(0.1f, 0.9f, -0.3f, 0.2f));
    vsr_quat u20 = vsr_quat_normalize(vsr_quat_make(0.8f, -0.1f, 0.5f, 0.2f));
    const float bad[3] = { NAN, INFINITY, -INFINITY };
    int wrong = 0;
    for (int i = 0; i < 3; i++) {
        vsr_quat x = vsr_quat_interp_seed(u10, u20, bad[i]);
        if (!(x.w == u10.w && x.x == u10.x && x.y == u10.y && x.z == u10.z)) wrong++;
    }
    VT_CHECK(wrong == 0);
    VT_CHECK(rq_dist_sign(vsr_quat_interp_seed(u10, u20, -0.5f), rq_of(u10)) < 2 * EPS);
    /* U20 = -U10: U21 = -1 has no direction; U10 itself, unit (not cos(phi) U10).
     * Components +-1/2: U21 is exactly -1, with or without FMA contraction. */
    vsr_quat h = vsr_quat_make(0.5f, -0.5f, 0.5f, 0.5f);
    vsr_quat x = vsr_quat_interp_seed(h, vsr_quat_scale(h, -1.0f), 1.0f);
    VT_CHECK(x.w == h.w && x.x == h.x && x.y == h.y && x.z == h.z);
}

/* ---- condition outcomes found untaken by make test-coverage ------------- */

/* slerp extrapolating between equal inputs gives a (no tangent); a non-finite
 * b or t -> identity (interp.h); nlerp whose combination is exactly zero
 * (t = -1 between a and 2a) -> a normalised; interp_seed with a non-finite
 * phi, or a U21 whose vector part overflows, -> U10. */
static void test_interp_coverage_corners(void)
{
    vsr_quat a = vsr_quat_normalize(vsr_quat_make(0.5f, -0.1f, 0.3f, 0.8f));
    vsr_quat e = vsr_quat_slerp(a, a, 2.0f);
    VT_LE(rq_dist_sign(e, rq_of(a)), 2 * EPS);
    vsr_quat nb = vsr_quat_slerp(a, vsr_quat_make(1, NAN, 0, 0), 0.5f), nt = vsr_quat_slerp(a, a, NAN);
    vsr_quat na = vsr_quat_slerp(vsr_quat_make(INFINITY, 0, 0, 0), a, 0.5f);
    VT_CHECK(nb.w == 1.0f && nb.x == 0.0f && nt.w == 1.0f && nt.x == 0.0f && na.w == 1.0f && na.x == 0.0f);
    /* nlerp overflowing to a non-finite combination -> a normalised */
    vsr_quat big = vsr_quat_scale(a, 3e38f), o = vsr_quat_nlerp(big, vsr_quat_scale(a, -3e38f), 3.0f);
    VT_LE(rq_dist_sign(o, rq_of(a)), 2 * EPS);
    vsr_quat z = vsr_quat_nlerp(a, vsr_quat_scale(a, 2.0f), -1.0f);
    VT_LE(rq_dist_sign(z, rq_of(a)), 2 * EPS);
    vsr_quat b = vsr_quat_normalize(vsr_quat_make(0.1f, 0.9f, -0.2f, 0.3f));
    vsr_quat s1 = vsr_quat_interp_seed(a, b, NAN);
    VT_CHECK(s1.w == a.w && s1.x == a.x && s1.y == a.y && s1.z == a.z);
    vsr_quat h1 = vsr_quat_make(1e30f, 1e30f, 0, 0), h2 = vsr_quat_make(1e30f, 0, 1e30f, 0);
    vsr_quat s2 = vsr_quat_interp_seed(h1, h2, 0.1f);
    VT_CHECK(s2.w == h1.w && s2.x == h1.x && s2.y == h1.y && s2.z == h1.z);
}

void suite_interp(void)
{
    test_slerp_bound();
    test_slerp_extrapolate();
    test_slerp_corners();
    test_nlerp();
    test_interp_seed();
    test_interp_seed_phi();
    test_interp_coverage_corners();
}
