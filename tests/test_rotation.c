/* Rotations and conversions: conventions pinned by tests, error bounds
 * against the double reference, and the corners (near pi, tiny angles,
 * non-orthogonal DCMs, gimbal lock, antiparallel vectors). */
#include "vt.h"
#include "ref.h"

#define N_RANDOM 10000
#define PI 3.14159265358979323846

static void test_rotate(void)
{
    vt_rng r = vt_rng_make(21);
    double worst = 0, worst_inv = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_quat u = draw_unit_quat(&r);
        double s = pow(10.0, vt_rng_uniform(&r, -6, 6));
        vsr_vec3 v = draw_vec3(&r, s);
        /* the reference rotates by the float u's exact (slightly non-unit) value, normalised */
        rq ru = rq_normalize(rq_of(u));
        double nv = rv_norm(rv_of(v));
        double e = rv_dist(vsr_quat_rotate(u, v), rq_rotate(ru, rv_of(v))) / nv;
        double ei = rv_dist(vsr_quat_rotate_inv(u, v), rq_rotate(rq_conj(ru), rv_of(v))) / nv;
        if (e / EPS > worst) worst = e / EPS;
        if (ei / EPS > worst_inv) worst_inv = ei / EPS;
    }
    vt_measure("rotate_err", worst, "eps rel to norm(v)");
    vt_measure("rotate_inv_err", worst_inv, "eps rel to norm(v)");
    VT_LE(worst, 6);
    VT_LE(worst_inv, 6);
    /* seed 3.2.5 / 3.3: a vector along the axis is unchanged; one perpendicular
     * turns by twice the quaternion angle phi, right-handed */
    vsr_quat qz90 = vsr_quat_from_axis_angle(vsr_vec3_make(0, 0, 1), (float)(PI / 2));
    vsr_vec3 ex = vsr_quat_rotate(qz90, vsr_vec3_make(1, 0, 0));
    VT_NEAR(ex.x, 0, 4 * EPS); VT_NEAR(ex.y, 1, 4 * EPS); VT_NEAR(ex.z, 0, 4 * EPS);
    vsr_vec3 ez = vsr_quat_rotate(qz90, vsr_vec3_make(0, 0, 2));
    VT_NEAR(ez.x, 0, 0); VT_NEAR(ez.y, 0, 0); VT_NEAR(ez.z, 2, 2e-7);
    /* the documented range: |v| up to FLT_MAX / 8 stays finite and exact
     * (t = 2 u_v x v reaches 2 |v|; beyond FLT_MAX / 2 it can overflow) */
    double wbig = 0;
    int nonfinite = 0;
    for (int n = 0; n < 2000; n++) {
        vsr_quat u = draw_unit_quat(&r);
        vsr_vec3 d = draw_unit_vec3(&r);
        vsr_vec3 v = vsr_vec3_scale(d, 0x1p125f);
        rq ru = rq_normalize(rq_of(u));
        double nv = rv_norm(rv_of(v));
        vsr_vec3 a = vsr_quat_rotate(u, v), b = vsr_quat_rotate_inv(u, v);
        if (!vsr_vec3_is_finite(a) || !vsr_vec3_is_finite(b)) { nonfinite++; continue; }
        ref_worst(&wbig, rv_dist(a, rq_rotate(ru, rv_of(v))) / nv / EPS);
        ref_worst(&wbig, rv_dist(b, rq_rotate(rq_conj(ru), rv_of(v))) / nv / EPS);
    }
    vt_measure("rotate_err_at_flt_max_over_8", wbig, "eps rel to norm(v)");
    VT_CHECK(nonfinite == 0);
    VT_LE(wbig, 6);
}

/* Seed 3.4, Figures 2a/2b: three 90 deg rotations about x, y, z.
 * Reverse order U3 U2 U1 turns about the initial axes, forward order
 * U1 U2 U3 about the current (body) axes. */
static void test_composition_figures(void)
{
    float h = (float)(PI / 2);
    vsr_quat ux = vsr_quat_from_axis_angle(vsr_vec3_make(1, 0, 0), h);
    vsr_quat uy = vsr_quat_from_axis_angle(vsr_vec3_make(0, 1, 0), h);
    vsr_quat uz = vsr_quat_from_axis_angle(vsr_vec3_make(0, 0, 1), h);
    vsr_vec3 e[3] = { vsr_vec3_make(1, 0, 0), vsr_vec3_make(0, 1, 0), vsr_vec3_make(0, 0, 1) };
    /* 2a: rotate the frame step by step about the fixed axes */
    vsr_quat qa = vsr_quat_mul(uz, vsr_quat_mul(uy, ux));
    for (int k = 0; k < 3; k++) {
        vsr_vec3 step = vsr_quat_rotate(uz, vsr_quat_rotate(uy, vsr_quat_rotate(ux, e[k])));
        vsr_vec3 once = vsr_quat_rotate(qa, e[k]);
        VT_CHECK(fabsf(step.x - once.x) < 1e-6f && fabsf(step.y - once.y) < 1e-6f && fabsf(step.z - once.z) < 1e-6f);
    }
    /* 90x then 90y then 90z about fixed axes: x -> x -> -z -> -z; y -> z -> z -> z... checked numerically */
    vsr_vec3 x_a = vsr_quat_rotate(qa, e[0]);
    VT_NEAR(x_a.x, 0, 1e-6); VT_NEAR(x_a.y, 0, 1e-6); VT_NEAR(x_a.z, -1, 1e-6);
    /* 2b: forward order = each about the current axes: the second rotation is
     * about the once-rotated y axis, the third about the twice-rotated z */
    vsr_quat qb = vsr_quat_mul(ux, vsr_quat_mul(uy, uz));
    vsr_vec3 y1 = vsr_quat_rotate(ux, e[1]);
    vsr_quat uy_cur = vsr_quat_from_axis_angle(y1, h);
    vsr_quat q12 = vsr_quat_mul(uy_cur, ux);
    vsr_vec3 z2 = vsr_quat_rotate(q12, e[2]);
    vsr_quat uz_cur = vsr_quat_from_axis_angle(z2, h);
    vsr_quat q123 = vsr_quat_mul(uz_cur, q12);
    VT_CHECK(vsr_quat_angle_between(qb, q123) < 1e-6f);
    VT_CHECK(vsr_quat_angle_between(qa, qb) > 1.0f);   /* the two orders differ */
    /* frame-named composition: q_nc = q_nb q_bc */
    vsr_quat q_nb = vsr_quat_normalize(vsr_quat_make(0.9f, 0.1f, -0.3f, 0.2f));
    vsr_quat q_bc = vsr_quat_normalize(vsr_quat_make(0.2f, 0.7f, 0.1f, -0.4f));
    vsr_vec3 v_c = vsr_vec3_make(0.3f, -2, 1);
    vsr_vec3 v_n1 = vsr_quat_rotate(q_nb, vsr_quat_rotate(q_bc, v_c));
    vsr_vec3 v_n2 = vsr_quat_rotate(vsr_quat_mul(q_nb, q_bc), v_c);
    VT_CHECK(fabsf(v_n1.x - v_n2.x) < 1e-5f && fabsf(v_n1.y - v_n2.y) < 1e-5f && fabsf(v_n1.z - v_n2.z) < 1e-5f);
}

static double mdist(vsr_mat3 m, rm ref)
{
    double w = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) if (fabs(m.m[i][j] - ref.m[i][j]) > w) w = fabs(m.m[i][j] - ref.m[i][j]);
    return w;
}

static void test_dcm(void)
{
    vt_rng r = vt_rng_make(22);
    double wto = 0, wfrom = 0, wconv = 0, wcomp = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_quat u = draw_unit_quat(&r);
        rq ru = rq_normalize(rq_of(u));
        vsr_mat3 m = vsr_quat_to_mat3(u);
        double e = mdist(m, rq_to_mat(ru));
        if (e / EPS > wto) wto = e / EPS;
        /* from a float matrix: compare with the double quaternion of that exact matrix */
        rm rmm = rm_of(m);
        double ef = rq_dist_sign(vsr_quat_from_mat3(m), rm_to_quat(rm_nearest_rotation(rmm)));
        if (ef / EPS > wfrom) wfrom = ef / EPS;
        /* convention: M v == rotate(u, v) */
        vsr_vec3 v = draw_unit_vec3(&r);
        vsr_vec3 a = vsr_mat3_mul_vec3(m, v), b = vsr_quat_rotate(u, v);
        double ec = fabs(a.x - b.x) + fabs(a.y - b.y) + fabs(a.z - b.z);
        if (ec / EPS > wconv) wconv = ec / EPS;
        /* C(q1 q2) = C(q1) C(q2) */
        vsr_quat u2 = draw_unit_quat(&r);
        vsr_mat3 c12 = vsr_quat_to_mat3(vsr_quat_mul(u, u2));
        vsr_mat3 c1c2 = vsr_mat3_mul(m, vsr_quat_to_mat3(u2));
        rm ref;
        for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) ref.m[i][j] = c1c2.m[i][j];
        double em = mdist(c12, ref);
        if (em / EPS > wcomp) wcomp = em / EPS;
    }
    vt_measure("to_mat3_err", wto, "eps");
    vt_measure("from_mat3_err", wfrom, "eps");
    VT_LE(wto, 8);
    VT_LE(wfrom, 8);
    VT_LE(wconv, 12);
    VT_LE(wcomp, 24);
    /* w >= 0 always */
    VT_CHECK(vsr_quat_from_mat3(vsr_quat_to_mat3(vsr_quat_make(-0.5f, 0.5f, 0.5f, 0.5f))).w >= 0.0f);
}

/* A rotation within 1e-4 of pi (about x, y, z for n = 0, 1, 2, then random
 * axes), the double matrix rounded to float. */
static vsr_mat3 mat3_near_pi(vt_rng *r, int n)
{
    vsr_vec3 axis = n < 3 ? vsr_vec3_make(n == 0, n == 1, n == 2) : draw_unit_vec3(r);
    double ang = PI - vt_rng_uniform(r, 0, 1e-4);
    rv ax = rv_of(axis);
    double na = rv_norm(ax);
    rv a = { ax.x / na * ang, ax.y / na * ang, ax.z / na * ang };
    rm rmat = rq_to_mat(rv_to_quat(a));
    vsr_mat3 m;
    for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) m.m[i][j] = (float)rmat.m[i][j];
    return m;
}

/* Rotations within 1e-4 of pi about every axis: Shepperd's pivot keeps full precision. */
static void test_dcm_near_pi(void)
{
    vt_rng r = vt_rng_make(23);
    double worst = 0;
    for (int n = 0; n < 3000; n++) {
        vsr_mat3 m = mat3_near_pi(&r, n);
        rm rmf = rm_of(m);
        double e = rq_dist_sign(vsr_quat_from_mat3(m), rm_to_quat(rm_nearest_rotation(rmf)));
        if (e / EPS > worst) worst = e / EPS;
    }
    vt_measure("from_mat3_near_pi_err", worst, "eps");
    VT_LE(worst, 8);
    /* exactly pi about x, y, z: diag(1,-1,-1) etc. */
    vsr_mat3 px = { { { 1, 0, 0 }, { 0, -1, 0 }, { 0, 0, -1 } } };
    vsr_quat q = vsr_quat_from_mat3(px);
    VT_NEAR(fabsf(q.x), 1, 2 * EPS); VT_NEAR(q.w, 0, 2 * EPS);
    vsr_mat3 pz = { { { -1, 0, 0 }, { 0, -1, 0 }, { 0, 0, 1 } } };
    q = vsr_quat_from_mat3(pz);
    VT_NEAR(fabsf(q.z), 1, 2 * EPS);
}

/* A non-orthogonal DCM (integrated drift, rounding) gives the nearest rotation, unit norm. */
static void test_dcm_non_orthogonal(void)
{
    vt_rng r = vt_rng_make(24);
    double wsmall = 0, wbig = 0, wnorm = 0;
    for (int n = 0; n < 2000; n++) {
        vsr_quat u = draw_unit_quat(&r);
        vsr_mat3 m = vsr_quat_to_mat3(u);
        double defect = n % 2 ? 1e-3 : 3e-2;
        for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) m.m[i][j] += (float)vt_rng_uniform(&r, -defect, defect);
        rm rmm = rm_of(m);
        vsr_quat q = vsr_quat_from_mat3(m);
        double e = rq_dist_sign(q, rm_to_quat(rm_nearest_rotation(rmm)));
        if (n % 2) { if (e > wsmall) wsmall = e; } else if (e > wbig) wbig = e;
        double en = fabs(rq_norm(rq_of(q)) - 1.0);
        if (en / EPS > wnorm) wnorm = en / EPS;
    }
    vt_measure("from_mat3_nearest_err_defect1e-3", wsmall, "abs");
    vt_measure("from_mat3_nearest_err_defect3e-2", wbig, "abs");
    VT_LE(wsmall, 2e-6);
    VT_LE(wbig, 2e-6);
    VT_LE(wnorm, 2);
    /* Far from orthogonal, symmetric with tr >= 0: the w column (1.5, 0, 0, 0)
     * is an exact eigenvector of K + I, but not the dominant one (eigenvalue
     * 1.5 against 3): the nearest rotation is pi about x. */
    vsr_mat3 sym = { { { 1.25f, 0, 0 }, { 0, -0.375f, 0 }, { 0, 0, -0.375f } } };
    vsr_quat qs = vsr_quat_from_mat3(sym);
    VT_NEAR(fabsf(qs.x), 1, 2 * EPS);
    VT_CHECK(qs.w == 0.0f && qs.y == 0.0f && qs.z == 0.0f);
    /* garbage: zero and NaN matrices give the identity */
    vsr_mat3 z = { { { 0 } } };
    vsr_quat qz = vsr_quat_from_mat3(z);
    VT_CHECK(qz.w >= 1.0f && qz.x <= 0.0f && qz.x >= 0.0f);
    vsr_mat3 nn = { { { NAN, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } } };
    VT_CHECK(vsr_quat_is_finite(vsr_quat_from_mat3(nn)));
}

/* A DCM with drift (defects 1e-7 to 1e-3, where the fast path hands over to
 * the rank-one steps): the nearest rotation to rounding, whichever path takes
 * it. The fast path accepts its one step only while the step's error bound
 * (the residual times a bound on the other eigenvalues) is within 2^-24.5. */
static void test_dcm_drift(void)
{
    vt_rng r = vt_rng_make(43);
    double worst = 0;
    for (int n = 0; n < 4000; n++) {
        vsr_mat3 m = vsr_quat_to_mat3(draw_unit_quat(&r));
        double defect = pow(10.0, -7 + (n % 9) * 0.5);
        for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) m.m[i][j] += (float)vt_rng_uniform(&r, -defect, defect);
        rm rmm = rm_of(m);
        ref_worst(&worst, rq_dist_sign(vsr_quat_from_mat3(m), rm_to_quat(rm_nearest_rotation(rmm))) / EPS);
    }
    vt_measure("from_mat3_drift_err", worst, "eps (defects 1e-7 to 1e-3)");
    VT_LE(worst, 3);
}

/* M = R Q^T diag(1 + s) Q (R the nearest rotation, Q random, |s_i| up to
 * 0.04): across the edge of dcm.c's rank-one steps (every eigenvalue of
 * K + I but the largest within beta / 32 of 0), where the start is furthest
 * from the eigenvector and all four steps are needed; beyond it, the power
 * steps. Against R itself, in double. */
static void test_dcm_rank_one_edge(void)
{
    vt_rng r = vt_rng_make(47);
    double worst = 0;
    for (int n = 0; n < 4000; n++) {
        rm R = rq_to_mat(rq_of(draw_unit_quat(&r))), Q = rq_to_mat(rq_of(draw_unit_quat(&r)));
        double s[3], amp = 0.04 * (0.25 + 0.75 * (n % 16) / 15.0);
        for (int i = 0; i < 3; i++) s[i] = vt_rng_uniform(&r, -amp, amp);
        vsr_mat3 m;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double p = 0;   /* (R Q^T diag(1 + s) Q)_ij */
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++) p += R.m[i][a] * Q.m[b][a] * (1.0 + s[b]) * Q.m[b][j];
                m.m[i][j] = (float)p;
            }
        ref_worst(&worst, rq_dist_sign(vsr_quat_from_mat3(m), rm_to_quat(rm_nearest_rotation(rm_of(m)))) / EPS);
    }
    vt_measure("from_mat3_rank_one_edge_err", worst, "eps (singular values 1 +- 0.04)");
    VT_LE(worst, 3);
}

/* Far from any rotation (entries uniform in [-1, 1], symmetric, diagonal,
 * a rotation plus noise of 0.5; det < 0 too): still the nearest rotation,
 * against Davenport's K solved in double. The error of an eigenvector grows
 * as the gap to the next eigenvalue shrinks, so it is measured times the gap
 * (relative to the spread of the eigenvalues). Before 2026-12-14 one of
 * these M in five came out wrong (up to a half turn): an exact eigenvector
 * of another eigenvalue in Shepperd's column passed the fast path, or
 * started the power steps, which stayed on it; or 8 steps did not settle. */
static void test_dcm_far(void)
{
    /* 7/6 J - 1/2 I (J all ones): the w column of K + I, (3, 0, 0, 0), is an
     * exact eigenvector (eigenvalue 3); the nearest rotation is pi about
     * (1, 1, 1) (eigenvalue 5) */
    float h = 7.0f / 6.0f, d = 2.0f / 3.0f;
    vsr_mat3 sj = { { { d, h, h }, { h, d, h }, { h, h, d } } };
    vsr_quat q = vsr_quat_from_mat3(sj);
    VT_LE(fabs(q.w), EPS);
    VT_NEAR(q.x, 1 / sqrt(3.0), 2 * EPS);
    VT_NEAR(q.y, 1 / sqrt(3.0), 2 * EPS);
    VT_NEAR(q.z, 1 / sqrt(3.0), 2 * EPS);
    /* diag(4, -1/2, -1/2): the w column (4, 0, 0, 0) an eigenvector of
     * eigenvalue 4, as a rotation's; the x column's 6 is the largest: pi about x */
    vsr_mat3 dg = { { { 4, 0, 0 }, { 0, -0.5f, 0 }, { 0, 0, -0.5f } } };
    q = vsr_quat_from_mat3(dg);
    VT_NEAR(q.x, 1, 2 * EPS);
    VT_CHECK(q.w == 0.0f && q.y == 0.0f && q.z == 0.0f);
    /* a tie: -I in x plus a small rotation about x in the yz block. K + I has
     * ky = kz = 2, its largest eigenvalue, twice (pi about y and pi about z are
     * equally near), f = 0, and a w-x coupling: the Jacobi sweeps meet a zero
     * a_yz between equal diagonals, skip it (not 0 / 0), and return one of the
     * two */
    vsr_mat3 tie = { { { -1, 0, 0 }, { 0, 0.25f, -0.2f }, { 0, 0.2f, 0.25f } } };
    q = vsr_quat_from_mat3(tie);
    VT_CHECK(q.w == 0.0f && q.x == 0.0f);
    VT_NEAR(fabsf(q.y) + fabsf(q.z), 1, 2 * EPS);
    /* only a y-z coupling in K + I (f = 0.6, ky = kz = 2): the sweeps must
     * measure and rotate that pair too; pi about (0, 1, 1) / sqrt(2) */
    vsr_mat3 yz = { { { -1, 0, 0 }, { 0, 0.5f, 0.3f }, { 0, 0.3f, 0.5f } } };
    q = vsr_quat_from_mat3(yz);
    VT_CHECK(q.w == 0.0f && q.x == 0.0f);
    VT_NEAR(fabsf(q.y), 1 / sqrt(2.0), 2 * EPS);
    VT_NEAR(fabsf(q.z), 1 / sqrt(2.0), 2 * EPS);
    vt_rng r = vt_rng_make(41);
    double werr = 0, wunit = 0;
    int neg = 0, ndet = 0, wrong = 0;
    for (int n = 0; n < 4000; n++) {
        vsr_mat3 m;
        if (n % 4 == 3) m = vsr_quat_to_mat3(draw_unit_quat(&r));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                float u = (float)vt_rng_uniform(&r, -1, 1);
                switch (n % 4) {
                case 0: m.m[i][j] = u; break;
                case 1: if (j >= i) m.m[i][j] = m.m[j][i] = u; break;
                case 2: m.m[i][j] = i == j ? 3 * u + 1 : 0.0f; break;
                default: m.m[i][j] += 0.5f * u; break;
                }
            }
        rm rmm = rm_of(m);
        double gap;
        rq ref = rm_nearest_quat(rmm, &gap);
        q = vsr_quat_from_mat3(m);
        double e = rq_dist_sign(q, ref);
        ref_worst(&werr, e * gap / EPS);
        if (!(e * gap <= 1e-4)) wrong++;        /* not the nearest rotation, by far */
        ref_worst(&wunit, fabs(rq_norm(rq_of(q)) - 1.0) / EPS);
        if (!(q.w >= 0.0f)) neg++;
        if (rm_det(rmm) < 0) ndet++;
    }
    vt_measure("from_mat3_far_err_times_gap", werr, "eps");
    vt_measure("from_mat3_far_unit_err", wunit, "eps");
    vt_measure("from_mat3_far_wrong", wrong, "of 4000 (error times gap above 1e-4)");
    VT_LE(werr, 4);
    VT_LE(wunit, 2);
    VT_CHECK(neg == 0);
    VT_CHECK(ndet > 500);   /* the draw does reach det < 0 */
}

/* Shepperd alone, for an orthonormal M: the same bound as from_mat3 over
 * every pivot, near pi about every axis, and its documented corners. */
static void test_dcm_orthonormal(void)
{
    vt_rng r = vt_rng_make(26);
    double werr = 0, wunit = 0, wagree = 0, wpi = 0;
    int pivots[4] = { 0, 0, 0, 0 };
    for (int n = 0; n < N_RANDOM + 3000; n++) {
        vsr_mat3 m = n < N_RANDOM ? vsr_quat_to_mat3(draw_unit_quat(&r)) : mat3_near_pi(&r, n - N_RANDOM);
        rm rmm = rm_of(m);
        rq want = rm_to_quat(rm_nearest_rotation(rmm));
        vsr_quat q = vsr_quat_from_mat3_orthonormal(m);
        double e = rq_dist_sign(q, want) / EPS;
        if (n < N_RANDOM) { if (e > werr) werr = e; } else if (e > wpi) wpi = e;
        double eu = fabs(rq_norm(rq_of(q)) - 1.0) / EPS;
        if (eu > wunit) wunit = eu;
        double ea = rq_dist_sign(q, rq_of(vsr_quat_from_mat3(m))) / EPS;
        if (ea > wagree) wagree = ea;
        VT_CHECK(q.w >= 0.0f);
        float tr = m.m[0][0] + m.m[1][1] + m.m[2][2];
        int k = tr > 0.0f ? 0 : m.m[0][0] >= m.m[1][1] ? (m.m[0][0] >= m.m[2][2] ? 1 : 3)
                                                       : (m.m[1][1] >= m.m[2][2] ? 2 : 3);
        pivots[k]++;
    }
    vt_measure("from_mat3_orthonormal_err", werr, "eps");
    vt_measure("from_mat3_orthonormal_near_pi_err", wpi, "eps");
    vt_measure("from_mat3_orthonormal_unit_err", wunit, "eps");
    vt_measure("from_mat3_orthonormal_vs_from_mat3", wagree, "eps");
    VT_LE(werr, 8);
    VT_LE(wpi, 8);
    VT_LE(wunit, 4);
    VT_LE(wagree, 8);
    for (int k = 0; k < 4; k++) VT_LE(500, pivots[k]);     /* every pivot exercised */
    /* exactly pi about x, y, z, and w = -0 from a -0 off-diagonal: w >= 0 */
    vsr_mat3 px = { { { 1, 0, 0 }, { 0, -1, -0.0f }, { 0, 0, -1 } } };
    vsr_quat q = vsr_quat_from_mat3_orthonormal(px);
    VT_CHECK(q.w >= 0.0f && fabsf(q.x) == 1.0f && q.y == 0.0f && q.z == 0.0f);
    px.m[1][2] = 0.0f; px.m[2][1] = -0.0f;
    q = vsr_quat_from_mat3_orthonormal(px);
    VT_CHECK(q.w >= 0.0f && fabsf(q.x) == 1.0f);
    vsr_mat3 py = { { { -1, 0, 0 }, { 0, 1, 0 }, { 0, 0, -1 } } };
    q = vsr_quat_from_mat3_orthonormal(py);
    VT_CHECK(q.w >= 0.0f && fabsf(q.y) == 1.0f && q.x == 0.0f && q.z == 0.0f);
    vsr_mat3 pz = { { { -1, 0, 0 }, { 0, -1, 0 }, { 0, 0, 1 } } };
    q = vsr_quat_from_mat3_orthonormal(pz);
    VT_CHECK(q.w >= 0.0f && fabsf(q.z) == 1.0f && q.x == 0.0f && q.y == 0.0f);
    vsr_mat3 id = { { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } } };
    q = vsr_quat_from_mat3_orthonormal(id);
    VT_CHECK(q.w == 1.0f && q.x == 0.0f && q.y == 0.0f && q.z == 0.0f);
    /* documented non-rotations: a zero M gives (0, 1/2, 0, 0); a non-finite
     * entry anywhere, on any pivot's path, or an overflowing sum -> identity */
    vsr_mat3 z = { { { 0 } } };
    q = vsr_quat_from_mat3_orthonormal(z);
    VT_CHECK(q.w == 0.0f && q.x == 0.5f && q.y == 0.0f && q.z == 0.0f);
    const vsr_mat3 bases[4] = { id, px, py, pz };
    const float bad[3] = { NAN, INFINITY, -INFINITY };
    for (int b = 0; b < 4; b++)
        for (int i = 0; i < 9; i++)
            for (int v = 0; v < 3; v++) {
                vsr_mat3 m = bases[b];
                m.m[i / 3][i % 3] = bad[v];
                q = vsr_quat_from_mat3_orthonormal(m);
                VT_CHECK(q.w == 1.0f && q.x == 0.0f && q.y == 0.0f && q.z == 0.0f);
            }
    vsr_mat3 huge = { { { FLT_MAX, 0, 0 }, { 0, FLT_MAX, 0 }, { 0, 0, FLT_MAX } } };
    q = vsr_quat_from_mat3_orthonormal(huge);
    VT_CHECK(q.w == 1.0f && q.x == 0.0f);
    vsr_mat3 big = { { { 1e30f, 0, 0 }, { 0, 1e30f, 0 }, { 0, 0, 1e30f } } };   /* finite, not unit */
    VT_CHECK(vsr_quat_is_finite(vsr_quat_from_mat3_orthonormal(big)));
}

static void test_rotvec(void)
{
    vt_rng r = vt_rng_make(25);
    double wrt = 0, wfrom = 0, wto = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        /* magnitudes log-uniform from 1e-20 to pi */
        double mag = n % 2 ? pow(10.0, vt_rng_uniform(&r, -20, log10(PI))) : vt_rng_uniform(&r, 0, PI);
        vsr_vec3 dir = draw_unit_vec3(&r);
        vsr_vec3 a = vsr_vec3_scale(dir, (float)mag);
        double na = rv_norm(rv_of(a));
        if (!(na > 0)) continue;
        vsr_quat q = vsr_quat_from_rotvec(a);
        double ef = rq_dist_sign(q, rv_to_quat(rv_of(a)));
        /* relative precision of the tiny vector part too */
        rq rq_ref = rv_to_quat(rv_of(a));
        double ev = fabs(q.x - rq_ref.x) + fabs(q.y - rq_ref.y) + fabs(q.z - rq_ref.z);
        double nv = fabs(rq_ref.x) + fabs(rq_ref.y) + fabs(rq_ref.z);
        ev /= nv;
        if (ef / EPS > wfrom) wfrom = ef / EPS;
        if (ev / EPS > wfrom) wfrom = ev / EPS;
        vsr_vec3 b = vsr_quat_to_rotvec(q);
        double et = rv_dist(b, rv_of(a)) / na;
        if (et / EPS > wrt) wrt = et / EPS;
        /* to_rotvec alone against the double inverse of the float quaternion */
        vsr_quat u = draw_unit_quat(&r);
        rv ref = rq_to_rotvec(rq_of(u));
        double nr = rv_norm(ref);
        double eto = rv_dist(vsr_quat_to_rotvec(u), ref) / (nr > 1e-30 ? nr : 1);
        if (eto / EPS > wto) wto = eto / EPS;
    }
    vt_measure("from_rotvec_err", wfrom, "eps rel");
    vt_measure("to_rotvec_err", wto, "eps rel");
    vt_measure("rotvec_roundtrip_err", wrt, "eps rel to norm(a)");
    VT_LE(wfrom, 4);
    VT_LE(wto, 8);
    VT_LE(wrt, 8);
    /* tiny rotation vectors: 1e-20 rad keeps full relative precision */
    vsr_vec3 t = vsr_vec3_make(1e-20f, -2e-20f, 0.5e-20f);
    vsr_vec3 tb = vsr_quat_to_rotvec(vsr_quat_from_rotvec(t));
    VT_NEAR(tb.x / 1e-20, 1, 4 * EPS); VT_NEAR(tb.y / -2e-20, 1, 4 * EPS); VT_NEAR(tb.z / 0.5e-20, 1, 4 * EPS);
    vsr_vec3 t38 = vsr_vec3_make(3e-38f, 0, 0);   /* near FLT_MIN */
    VT_NEAR(vsr_quat_to_rotvec(vsr_quat_from_rotvec(t38)).x / 3e-38, 1, 4 * EPS);
    /* |result| in [0, pi]: -q gives the same vector; a 3pi/2 rotation comes back as -pi/2 */
    vsr_quat q = vsr_quat_from_rotvec(vsr_vec3_make(0, 0, (float)(1.5 * PI)));
    vsr_vec3 back = vsr_quat_to_rotvec(q);
    VT_NEAR(back.z, -PI / 2, 4e-7);
    vsr_vec3 neg = vsr_quat_to_rotvec(vsr_quat_scale(vsr_quat_from_rotvec(vsr_vec3_make(0.1f, 0.2f, 0.3f)), -1));
    VT_NEAR(neg.x, 0.1, 1e-7); VT_NEAR(neg.y, 0.2, 1e-7); VT_NEAR(neg.z, 0.3, 1e-7);
    /* zero, w = -0 and non-finite */
    vsr_vec3 z = vsr_quat_to_rotvec(vsr_quat_make(-0.0f, 0, 0, 0));
    VT_CHECK(z.x == 0 && z.y == 0 && z.z == 0);
    vsr_vec3 pi_x = vsr_quat_to_rotvec(vsr_quat_make(-0.0f, 1, 0, 0));
    VT_NEAR(fabsf(pi_x.x), PI, 4e-7);
    VT_CHECK(vsr_quat_from_rotvec(vsr_vec3_make(NAN, 0, 0)).w >= 1.0f);
    VT_CHECK(vsr_quat_from_rotvec(vsr_vec3_make(0, INFINITY, 0)).w >= 1.0f);
    vsr_vec3 zn = vsr_quat_to_rotvec(vsr_quat_make(NAN, 0, 0, 1));
    VT_CHECK(zn.x == 0 && zn.y == 0 && zn.z == 0);
    /* non-unit input: same vector */
    vsr_vec3 s3 = vsr_quat_to_rotvec(vsr_quat_scale(vsr_quat_from_rotvec(vsr_vec3_make(0.4f, -0.2f, 1)), 1e20f));
    VT_NEAR(s3.x, 0.4, 2e-7); VT_NEAR(s3.z, 1, 4e-7);
    /* axis-angle agrees with the rotation vector and ignores the axis length */
    vsr_quat aa = vsr_quat_from_axis_angle(vsr_vec3_make(0, 3, 4), 0.7f);
    vsr_quat rvq = vsr_quat_from_rotvec(vsr_vec3_make(0, 0.6f * 0.7f, 0.8f * 0.7f));
    VT_CHECK(rq_dist_sign(aa, rq_of(rvq)) < 2 * EPS);
    VT_CHECK(vsr_quat_from_axis_angle(vsr_vec3_make(0, 0, 0), 1.0f).w >= 1.0f);
    VT_CHECK(vsr_quat_from_axis_angle(vsr_vec3_make(1, 0, 0), NAN).w >= 1.0f);
    /* axes whose norm overflows or is subnormal; rotation vectors beyond FLT_MAX (F4, F5) */
    vsr_quat big = vsr_quat_from_axis_angle(vsr_vec3_make(3e38f, 3e38f, 0), 1.0f);
    VT_NEAR(rq_norm(rq_of(big)), 1, 2 * EPS); VT_NEAR(big.x, sin(0.5) / sqrt(2.0), 2 * EPS);
    vsr_quat tiny = vsr_quat_from_axis_angle(vsr_vec3_make(1.4e-45f, 0, 0), 1.0f);
    VT_NEAR(rq_norm(rq_of(tiny)), 1, 2 * EPS); VT_NEAR(tiny.x, sin(0.5), 2 * EPS);
    VT_CHECK(vsr_quat_from_rotvec(vsr_vec3_make(3e38f, 3e38f, 0)).w >= 1.0f);
    /* vec3_normalize: any finite length; zero and non-finite -> zero */
    vsr_vec3 un = vsr_vec3_normalize(vsr_vec3_make(1e-40f, -1e-40f, 0));
    VT_NEAR(un.x, sqrt(0.5), 2 * EPS); VT_NEAR(un.y, -sqrt(0.5), 2 * EPS);
    un = vsr_vec3_normalize(vsr_vec3_make(0, INFINITY, 0));
    VT_CHECK(un.x == 0 && un.y == 0 && un.z == 0);
    un = vsr_vec3_normalize(vsr_vec3_make(0, 0, 0));
    VT_CHECK(un.x == 0 && un.y == 0 && un.z == 0);
}

static void test_euler(void)
{
    vt_rng r = vt_rng_make(26);
    double wrt = 0, wq = 0, wfrom = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        /* |pitch| <= 1.5: away from lock; a quarter of them in 1.4..1.5, where
         * roll and yaw are worst conditioned (1 / cos(pitch), 14 at 1.5) */
        double pmax = 1.5, pmin = n % 4 ? -1.5 : 1.4, sg = n % 8 ? 1 : -1;
        vsr_euler e = { (float)vt_rng_uniform(&r, -PI, PI), (float)(sg * vt_rng_uniform(&r, pmin, pmax)),
                        (float)vt_rng_uniform(&r, -PI, PI) };
        vsr_quat q = vsr_quat_from_euler(e);
        double ef = rq_dist_sign(q, re_to_quat(e.roll, e.pitch, e.yaw));
        if (ef / EPS > wfrom) wfrom = ef / EPS;
        vsr_euler b = vsr_quat_to_euler(q);
        double d[3] = { fabs(b.roll - e.roll), fabs(b.pitch - e.pitch), fabs(b.yaw - e.yaw) };
        for (int k = 0; k < 3; k++) {   /* relative to the conditioning */
            if (d[k] > PI) d[k] = 2 * PI - d[k];
            if (d[k] * cos(e.pitch) / EPS > wrt) wrt = d[k] * cos(e.pitch) / EPS;
        }
        /* quaternion round trip from any attitude, including near lock */
        vsr_quat u = draw_unit_quat(&r);
        double eq = rq_dist_sign(vsr_quat_from_euler(vsr_quat_to_euler(u)), rq_of(u));
        if (eq / EPS > wq) wq = eq / EPS;
    }
    vt_measure("from_euler_err", wfrom, "eps");
    vt_measure("euler_roundtrip_err", wrt, "eps abs rad times cos(pitch)");
    vt_measure("quat_euler_quat_err", wq, "eps");
    VT_LE(wfrom, 8);
    VT_LE(wrt, 8);
    VT_LE(wq, 16);
    /* convention: q = Rz(yaw) Ry(pitch) Rx(roll) as quaternion products */
    vsr_euler e = { 0.3f, -0.4f, 1.2f };
    vsr_quat qx = vsr_quat_from_axis_angle(vsr_vec3_make(1, 0, 0), e.roll);
    vsr_quat qy = vsr_quat_from_axis_angle(vsr_vec3_make(0, 1, 0), e.pitch);
    vsr_quat qz = vsr_quat_from_axis_angle(vsr_vec3_make(0, 0, 1), e.yaw);
    VT_CHECK(rq_dist_sign(vsr_quat_from_euler(e), rq_of(vsr_quat_mul(qz, vsr_quat_mul(qy, qx)))) < 4 * EPS);
    /* pure yaw of +90 deg (NED: nose from north to east) maps body x to n-frame y */
    vsr_vec3 xb = vsr_quat_rotate(vsr_quat_from_euler((vsr_euler){ 0, 0, (float)(PI / 2) }), vsr_vec3_make(1, 0, 0));
    VT_NEAR(xb.y, 1, 1e-7);
    /* positive pitch raises the nose: body x gets a negative down (z) component */
    vsr_vec3 xp = vsr_quat_rotate(vsr_quat_from_euler((vsr_euler){ 0, 0.5f, 0 }), vsr_vec3_make(1, 0, 0));
    VT_CHECK(xp.z < -0.4f);
    /* gimbal lock, documented: roll = 0, yaw carries the vertical rotation, round trip exact */
    for (int s = -1; s <= 1; s += 2) {
        vsr_euler lock = { 0.7f, (float)(s * PI / 2), -0.4f };
        vsr_quat ql = vsr_quat_from_euler(lock);
        vsr_euler bl = vsr_quat_to_euler(ql);
        VT_NEAR(bl.roll, 0, 0);
        VT_NEAR(bl.pitch, s * PI / 2, 4e-4);
        VT_CHECK(vsr_quat_angle_between(vsr_quat_from_euler(bl), ql) < 1e-6f);
        /* yaw - roll (pitch +pi/2) or yaw + roll (pitch -pi/2) is what is observable */
        double expect = s > 0 ? -0.4 - 0.7 : -0.4 + 0.7;
        VT_NEAR(bl.yaw, expect, 1e-6);
    }
    /* ranges */
    vsr_euler rng = vsr_quat_to_euler(vsr_quat_make(-0.1f, 0.2f, -0.9f, 0.3f));
    VT_CHECK(fabsf(rng.roll) <= (float)PI && fabsf(rng.pitch) <= (float)(PI / 2) && fabsf(rng.yaw) <= (float)PI);
    /* non-finite Euler angles -> identity (F3) */
    VT_CHECK(vsr_quat_from_euler((vsr_euler){ NAN, 0, 0 }).w >= 1.0f);
    VT_CHECK(vsr_quat_from_euler((vsr_euler){ 0, INFINITY, 0 }).w >= 1.0f);
    /* zero and NaN -> all zero */
    vsr_euler z = vsr_quat_to_euler(vsr_quat_make(NAN, 0, 0, 0));
    VT_CHECK(z.roll == 0 && z.pitch == 0 && z.yaw == 0);
    z = vsr_quat_to_euler(vsr_quat_make(0, 0, 0, 0));
    VT_CHECK(z.roll == 0 && z.pitch == 0 && z.yaw == 0);
}

static void test_two_vectors(void)
{
    vt_rng r = vt_rng_make(27);
    double worst = 0, wnear = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_vec3 a = vsr_vec3_scale(draw_unit_vec3(&r), (float)pow(10.0, vt_rng_uniform(&r, -10, 10)));
        vsr_vec3 b = vsr_vec3_scale(draw_unit_vec3(&r), (float)pow(10.0, vt_rng_uniform(&r, -10, 10)));
        vsr_quat q = vsr_quat_from_two_vectors(a, b);
        rv ra = rv_of(a), rb = rv_of(b);
        double na = rv_norm(ra), nb = rv_norm(rb);
        rv an = { ra.x / na, ra.y / na, ra.z / na }, bn = { rb.x / nb, rb.y / nb, rb.z / nb };
        rv got = rq_rotate(rq_of(q), an);
        double e = fabs(got.x - bn.x) + fabs(got.y - bn.y) + fabs(got.z - bn.z);
        /* shortest: the rotation angle equals the angle between the vectors */
        double ang = atan2(rv_norm((rv){ an.y * bn.z - an.z * bn.y, an.z * bn.x - an.x * bn.z, an.x * bn.y - an.y * bn.x }),
                           an.x * bn.x + an.y * bn.y + an.z * bn.z);
        double eang = fabs(vsr_quat_angle(q) - ang);
        if (e / EPS > worst) worst = e / EPS;
        if (eang / EPS > worst) worst = eang / EPS;
        VT_CHECK(q.w >= 0.0f);
        /* near-antiparallel, delta = 1e-3 rad from it: the shortest rotation's
         * axis is ill-conditioned there (error ~ eps / delta), measured */
        vsr_vec3 an_f = vsr_vec3_scale(a, 1.0f / (float)na);
        vsr_vec3 p = vsr_vec3_cross(draw_unit_vec3(&r), an_f);
        p = vsr_vec3_scale(p, 1.0f / vsr_vec3_norm(p));
        vsr_vec3 c = vsr_vec3_add(vsr_vec3_scale(an_f, -cosf(1e-3f)), vsr_vec3_scale(p, sinf(1e-3f)));
        vsr_quat qn = vsr_quat_from_two_vectors(a, c);
        rv rc = rv_of(c);
        double nc = rv_norm(rc);
        rv cn = { rc.x / nc, rc.y / nc, rc.z / nc };
        rv gn = rq_rotate(rq_of(qn), an);
        double en = fabs(gn.x - cn.x) + fabs(gn.y - cn.y) + fabs(gn.z - cn.z);
        if (en > wnear) wnear = en;
    }
    vt_measure("from_two_vectors_err", worst, "eps");
    vt_measure("from_two_vectors_near_antiparallel_err", wnear, "abs (1e-3 rad from antiparallel)");
    VT_LE(worst, 8);
    VT_LE(wnear, 1e-6);
    /* exactly antiparallel, along each axis and a generic direction: rotation by pi, maps from to to */
    vsr_vec3 dirs[4] = { vsr_vec3_make(1, 0, 0), vsr_vec3_make(0, -2, 0), vsr_vec3_make(0, 0, 5), vsr_vec3_make(1, 2, 3) };
    for (int k = 0; k < 4; k++) {
        vsr_quat q = vsr_quat_from_two_vectors(dirs[k], vsr_vec3_scale(dirs[k], -3));
        VT_NEAR(vsr_quat_angle(q), PI, 4e-7);
        VT_NEAR(rq_norm(rq_of(q)), 1, 2 * EPS);
        vsr_vec3 f = vsr_vec3_scale(dirs[k], 1.0f / vsr_vec3_norm(dirs[k]));
        vsr_vec3 g = vsr_quat_rotate(q, f);
        VT_NEAR(g.x, -f.x, 4 * EPS); VT_NEAR(g.y, -f.y, 4 * EPS); VT_NEAR(g.z, -f.z, 4 * EPS);
    }
    /* parallel -> identity; zero / NaN -> identity */
    VT_CHECK(vsr_quat_angle(vsr_quat_from_two_vectors(vsr_vec3_make(1, 2, 3), vsr_vec3_make(2, 4, 6))) < 1e-6f);
    VT_CHECK(vsr_quat_from_two_vectors(vsr_vec3_make(0, 0, 0), vsr_vec3_make(1, 0, 0)).w >= 1.0f);
    VT_CHECK(vsr_quat_from_two_vectors(vsr_vec3_make(NAN, 0, 0), vsr_vec3_make(1, 0, 0)).w >= 1.0f);
}

/* DCM corners found unchecked by mutation testing: from_mat3 gives w >= 0
 * (rotation.h) for rotations and non-orthogonal matrices alike, and the
 * nearest rotation at a defect of 0.1 (the most the power steps settle
 * before Jacobi takes over; test_dcm_far goes further); from_mat3_orthonormal gives the identity when the entries of its
 * pivot column overflow when summed (each half of the sum, or both halves
 * together). */
static void test_dcm_corners(void)
{
    vt_rng r = vt_rng_make(29);
    int neg = 0;
    double worst = 0;
    for (int n = 0; n < 2000; n++) {
        vsr_mat3 m = vsr_quat_to_mat3(draw_unit_quat(&r));
        double defect = n % 2 ? 0.1 : 0.0;
        for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) m.m[i][j] += (float)vt_rng_uniform(&r, -defect, defect);
        vsr_quat q = vsr_quat_from_mat3(m);
        if (!(q.w >= 0.0f)) neg++;
        if (!(n % 2)) continue;
        rm rmm = rm_of(m);
        double e = rq_dist_sign(q, rm_to_quat(rm_nearest_rotation(rmm)));
        if (e > worst) worst = e;
    }
    vt_measure("from_mat3_nearest_err_defect1e-1", worst, "abs");
    VT_CHECK(neg == 0);
    VT_LE(worst, 2e-6);
    static const float big[3][9] = {                     /* m00 m01 m02 / m10 m11 m12 / m20 m21 m22 */
        { 3e38f, 0, 0, 0, 0, 0, 0, 3e38f, 0 },            /* w + x = 6e38 */
        { 0.5f, 0, 3e38f, 3e38f, 0.5f, 0, 0, 0, 0.5f },   /* y + z = 6e38 */
        { 2e38f, 0, 2e38f, 0, 0, 0, 0, 0, 0 },            /* w + x = 2e38, y + z = 2e38 */
    };
    int bad = 0;
    for (int k = 0; k < 3; k++) {
        vsr_mat3 m;
        for (int i = 0; i < 9; i++) m.m[i / 3][i % 3] = big[k][i];
        vsr_quat q = vsr_quat_from_mat3_orthonormal(m);
        if (!(q.w == 1.0f && q.x == 0 && q.y == 0 && q.z == 0)) bad++;
    }
    VT_CHECK(bad == 0);
}

/* ---- corners found unchecked by mutation testing (make mutate) ---------- */

/* to_rotvec: the identity and -identity give exactly zero; at exactly pi the
 * sign follows u_v (rotation.h), for w = +0 and -0 alike; an infinite u gives
 * zero; small angles (the series below |u_v| = 1e-3 w) to 2 eps relative
 * against the double inverse of the same float quaternion. */
static void test_rotvec_corners(void)
{
    vsr_vec3 z = vsr_quat_to_rotvec(vsr_quat_identity()), zn = vsr_quat_to_rotvec(vsr_quat_make(-1, 0, 0, 0));
    VT_CHECK(z.x == 0 && z.y == 0 && z.z == 0 && zn.x == 0 && zn.y == 0 && zn.z == 0);
    vsr_vec3 px = vsr_quat_to_rotvec(vsr_quat_make(0.0f, 1, 0, 0)), pxm = vsr_quat_to_rotvec(vsr_quat_make(-0.0f, 1, 0, 0));
    vsr_vec3 py = vsr_quat_to_rotvec(vsr_quat_make(0.0f, 0, -1, 0));
    VT_CHECK(px.x > 3.14159f && pxm.x > 3.14159f && py.y < -3.14159f);
    int bad = 0;
    for (int i = 0; i < 4; i++) {
        float c[4] = { 0.5f, 0.5f, 0.5f, 0.5f };
        c[i] = INFINITY;
        vsr_vec3 v = vsr_quat_to_rotvec(vsr_quat_make(c[0], c[1], c[2], c[3]));
        if (v.x != 0 || v.y != 0 || v.z != 0) bad++;
    }
    VT_CHECK(bad == 0);
    vt_rng r = vt_rng_make(27);
    double worst = 0;
    for (int n = 0; n < 2000; n++) {
        vsr_vec3 a = vsr_vec3_scale(draw_unit_vec3(&r), (float)pow(10.0, vt_rng_uniform(&r, -6, log10(1.9e-3))));
        vsr_quat q = vsr_quat_from_rotvec(a);
        rv ref = rq_to_rotvec(rq_of(q));
        double e = rv_dist(vsr_quat_to_rotvec(q), ref) / rv_norm(ref);
        if (e / EPS > worst) worst = e / EPS;
    }
    vt_measure("to_rotvec_small_err", worst, "eps rel");
    VT_LE(worst, 2);
}

/* Euler: from_euler gives w >= 0 (rotation.h); a zero or non-finite u gives
 * all zero angles; at gimbal lock (hab / hcd within 1e-7) roll is 0 and yaw
 * carries the rotation, just inside the threshold too. */
static void test_euler_corners(void)
{
    vt_rng r = vt_rng_make(28);
    int bad = 0;
    for (int n = 0; n < 1000; n++) {
        vsr_euler e = { (float)vt_rng_uniform(&r, -PI, PI), (float)vt_rng_uniform(&r, -PI / 2, PI / 2), (float)vt_rng_uniform(&r, -PI, PI) };
        if (!(vsr_quat_from_euler(e).w >= 0.0f)) bad++;
    }
    VT_CHECK(bad == 0);
    const float bads[3] = { NAN, INFINITY, 0.0f };
    for (int i = 0; i < 3; i++) {
        vsr_quat u = i == 2 ? vsr_quat_make(0, 0, 0, 0) : vsr_quat_make(0.5f, bads[i], 0.5f, 0.5f);
        vsr_euler e = vsr_quat_to_euler(u);
        if (e.roll != 0 || e.pitch != 0 || e.yaw != 0) bad++;
    }
    VT_CHECK(bad == 0);
    /* pitch near +pi/2, yaw - roll = -2 atan(0.6 / 0.8): u = (w, 0.3, y, -0.3)
     * with w - y = 2 ulp, so hab / hcd = 6.6e-8 (x + z = 0 exactly) */
    float w = 0.64031243f, y = nextafterf(nextafterf(w, 0.0f), 0.0f);
    vsr_quat u = vsr_quat_make(w, 0.3f, y, -0.3f);
    vsr_quat n = vsr_quat_normalize(u);
    float hab = hypotf(n.w - n.y, n.x + n.z), hcd = hypotf(n.y + n.w, n.z - n.x);
    VT_CHECK(hab > 0.5e-7f * hcd && hab <= 1e-7f * hcd);       /* the case exists */
    vsr_euler e = vsr_quat_to_euler(u);
    VT_CHECK(e.roll == 0.0f && fabsf(e.pitch - (float)(PI / 2)) < 3e-7f);
    VT_NEAR(e.yaw, -2.0 * atan2(0.6, 2.0 * 0.64031243), 1e-6);
}

/* from_two_vectors: a zero or non-finite vector on either side gives the
 * identity; components far apart in magnitude (1e-30 and 3e37) are rescaled
 * by the largest, whichever axis it is on. */
static void test_two_vectors_corners(void)
{
    vsr_vec3 v = vsr_vec3_make(1, 2, 3), zero = vsr_vec3_make(0, 0, 0);
    vsr_vec3 nan = vsr_vec3_make(NAN, 0, 1), inf = vsr_vec3_make(0, INFINITY, 1);
    const vsr_vec3 *from[4] = { &v, &nan, &v, &v }, *to[4] = { &zero, &v, &nan, &inf };
    int bad = 0;
    for (int i = 0; i < 4; i++) {
        vsr_quat q = vsr_quat_from_two_vectors(*from[i], *to[i]);
        if (!(q.w == 1.0f && q.x == 0 && q.y == 0 && q.z == 0)) bad++;
    }
    VT_CHECK(bad == 0);
    double worst = 0;
    for (int axis = 0; axis < 3; axis++) {
        float c[3] = { 1e-30f, 1e-30f, 1e-30f }, d[3] = { -2e36f, 1e-30f, 5e-31f };
        c[axis] = 3e37f;
        vsr_vec3 f = vsr_vec3_make(c[0], c[1], c[2]), t = vsr_vec3_make(d[axis], d[(axis + 1) % 3], d[(axis + 2) % 3]);
        vsr_quat q = vsr_quat_from_two_vectors(f, t);
        rv fd = rv_of(f), td = rv_of(t);
        double nf = rv_norm(fd), nt = rv_norm(td);
        rv fu = { fd.x / nf, fd.y / nf, fd.z / nf }, tu = { td.x / nt, td.y / nt, td.z / nt };
        double e = rv_dist(vsr_quat_rotate(q, rv_to_f(fu)), tu);
        ref_worst(&worst, e);
    }
    VT_LE(worst, 4 * EPS);
}

/* Axis-angle against double over axes of any length (1e+-30) and angles in
 * [-2 pi, 2 pi]; the matrix products against double on rotation matrices. */
static void test_axis_angle_mat3_bounds(void)
{
    vt_rng r = vt_rng_make(31);
    double wa = 0, wm = 0, wv = 0;
    for (int n = 0; n < N_RANDOM; n++) {
        vsr_vec3 axis = draw_vec3(&r, pow(10.0, vt_rng_uniform(&r, -30, 30)));
        float angle = (float)vt_rng_uniform(&r, -2 * PI, 2 * PI);
        rv ax = rv_of(axis);
        double na = rv_norm(ax);
        rv a = { ax.x / na * angle, ax.y / na * angle, ax.z / na * angle };
        double ea = rq_dist_sign(vsr_quat_from_axis_angle(axis, angle), rv_to_quat(a));
        vsr_mat3 m1 = vsr_quat_to_mat3(draw_unit_quat(&r)), m2 = vsr_quat_to_mat3(draw_unit_quat(&r));
        vsr_mat3 m = vsr_mat3_mul(m1, m2);
        double em = 0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double ref = (double)m1.m[i][0] * m2.m[0][j] + (double)m1.m[i][1] * m2.m[1][j] + (double)m1.m[i][2] * m2.m[2][j];
                em = fmax(em, fabs(m.m[i][j] - ref));
            }
        vsr_vec3 v = draw_vec3(&r, 10.0);
        vsr_vec3 mv = vsr_mat3_mul_vec3(m1, v);
        double ref[3];
        for (int i = 0; i < 3; i++) ref[i] = (double)m1.m[i][0] * v.x + (double)m1.m[i][1] * v.y + (double)m1.m[i][2] * v.z;
        double ev = rv_dist(mv, (rv){ ref[0], ref[1], ref[2] }) / rv_norm(rv_of(v));
        ref_worst(&wa, ea / EPS);
        ref_worst(&wm, em / EPS);
        ref_worst(&wv, ev / EPS);
    }
    vt_measure("from_axis_angle_err", wa, "eps");
    vt_measure("mat3_mul_err", wm, "eps abs");
    vt_measure("mat3_mul_vec3_err", wv, "eps rel to norm(v)");
    VT_LE(wa, 8);
    VT_LE(wm, 4);
    VT_LE(wv, 4);
}

/* ---- condition outcomes found untaken by make test-coverage ------------- */

/* from_euler: one non-finite angle -> identity (rotation.h); from_two_vectors
 * antiparallel where the least-aligned basis axis is y or z; from_mat3 of s R
 * for any scale s in 1e+-30 is R, the nearest rotation (before 2026-12-14 the
 * power steps ran at M's own scale: 1e-2 R gave nearly the identity, 1e6 R an
 * error of 0.07), and of any matrix a unit quaternion, w >= 0 (rotation.h). */
static void test_rotation_coverage_corners(void)
{
    vsr_euler en = { 0.1f, 0.2f, NAN }, ep = { 0.1f, INFINITY, 0.3f };
    vsr_quat qe = vsr_quat_from_euler(en), qp = vsr_quat_from_euler(ep);
    VT_CHECK(qe.w == 1.0f && qe.x == 0.0f && qp.w == 1.0f && qp.z == 0.0f);
    static const float fs[2][3] = { { 0.5f, 1.0f, 0.1f }, { 1.0f, 0.2f, 0.5f } };
    for (int k = 0; k < 2; k++) {
        vsr_vec3 f = vsr_vec3_make(fs[k][0], fs[k][1], fs[k][2]);
        vsr_quat q = vsr_quat_from_two_vectors(f, vsr_vec3_scale(f, -2.0f));
        vsr_vec3 r = vsr_quat_rotate(q, vsr_vec3_normalize(f)), fn = vsr_vec3_normalize(f);
        VT_LE(fabs(r.x + fn.x) + fabs(r.y + fn.y) + fabs(r.z + fn.z), 4 * EPS);
        VT_NEAR(rq_norm(rq_of(q)), 1, 2 * EPS);
        VT_CHECK(q.w >= 0.0f && fabsf(q.w) < 4 * EPS);
    }
    vsr_mat3 inf = { { { 1, 0, 0 }, { 0, INFINITY, 0 }, { 0, 0, 1 } } };
    vsr_quat qi = vsr_quat_from_mat3(inf);
    VT_CHECK(qi.w == 1.0f && qi.x == 0.0f && qi.y == 0.0f && qi.z == 0.0f);
    /* 1e8 I: Shepperd's column is an exact eigenvector, but K + I is far from
     * rank one (the other eigenvalues are 1 - 1e8): the power steps give the
     * identity */
    vsr_mat3 sI = { { { 1e8f, 0, 0 }, { 0, 1e8f, 0 }, { 0, 0, 1e8f } } };
    vsr_quat q8 = vsr_quat_from_mat3(sI);
    VT_CHECK(q8.w == 1.0f && q8.x == 0.0f && q8.y == 0.0f && q8.z == 0.0f);
    /* 1e12 I: both sides of the rank-one check overflow, and inf < inf must
     * refuse it (the fast 1/|p| of |p|^2 = inf would be NaN) */
    vsr_mat3 tI = { { { 1e12f, 0, 0 }, { 0, 1e12f, 0 }, { 0, 0, 1e12f } } };
    vsr_quat q12 = vsr_quat_from_mat3(tI);
    VT_CHECK(q12.w == 1.0f && q12.x == 0.0f && q12.y == 0.0f && q12.z == 0.0f);
    /* FLT_MAX R, R = pi about x: rescaled like any other M (its largest entry is FLT_MAX itself) */
    vsr_mat3 fm = { { { FLT_MAX, 0, 0 }, { 0, -FLT_MAX, 0 }, { 0, 0, -FLT_MAX } } };
    vsr_quat qf = vsr_quat_from_mat3(fm);
    VT_CHECK(fabsf(qf.x) == 1.0f && qf.w == 0.0f && qf.y == 0.0f && qf.z == 0.0f);
    vt_rng r = vt_rng_make(32);
    double wbig = 0, wunit = 0;
    int neg = 0;
    for (int n = 0; n < 2000; n++) {
        vsr_quat u = draw_unit_quat(&r);
        vsr_mat3 m = vsr_quat_to_mat3(u), sm, any;
        float sc = (float)pow(10.0, vt_rng_uniform(&r, -30, 30));
        for (int i = 0; i < 9; i++) {
            sm.m[i / 3][i % 3] = sc * m.m[i / 3][i % 3];
            any.m[i / 3][i % 3] = (float)vt_rng_uniform(&r, -1, 1);
        }
        rm rmm = rm_of(m);   /* the nearest rotation of the unscaled float matrix */
        vsr_quat qs = vsr_quat_from_mat3(sm), qa = vsr_quat_from_mat3(any);
        double es = rq_dist_sign(qs, rm_to_quat(rm_nearest_rotation(rmm)));
        ref_worst(&wbig, es / EPS);
        double e2 = fabs(rq_norm(rq_of(qa)) - 1.0);
        ref_worst(&wunit, e2 / EPS);
        if (!(qs.w >= 0.0f && qa.w >= 0.0f)) neg++;
    }
    vt_measure("from_mat3_scaled_rotation_err", wbig, "eps (s R, s in 1e+-30)");
    vt_measure("from_mat3_any_unit_err", wunit, "eps");
    VT_LE(wbig, 8);
    VT_LE(wunit, 2);
    VT_CHECK(neg == 0);
}

void suite_rotation(void)
{
    test_rotate();
    test_composition_figures();
    test_dcm();
    test_dcm_near_pi();
    test_dcm_non_orthogonal();
    test_dcm_far();
    test_dcm_drift();
    test_dcm_rank_one_edge();
    test_dcm_orthonormal();
    test_rotvec();
    test_axis_angle_mat3_bounds();
    test_euler();
    test_two_vectors();
    test_rotvec_corners();
    test_euler_corners();
    test_two_vectors_corners();
    test_dcm_corners();
    test_rotation_coverage_corners();
}
