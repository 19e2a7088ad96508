/* fuzz_numeric: the numeric API (quat.h, vec3.h, rotation.h, interp.h) fed
 * arbitrary floats as raw bit patterns. Every public function is called; each
 * result is checked against what its header comment documents, and, where the
 * inputs are in range, against a double-precision reference computed here:
 *  - "never NaN" / "unit" / "w >= 0" / "in [0, pi]" wherever promised,
 *  - the documented result for zero and non-finite input, exactly,
 *  - accuracy within a few FLT_EPSILON of the double reference (the bounds of
 *    README "Measured error bounds", with margin).
 * Host only; double is the reference here, not library code. */
#include <float.h>
static void dump_input(void);
#define FZ_DUMP() dump_input()
#include "fuzz.h"
#include "versor/versor.h"

#define EPS      ((double)FLT_EPSILON)
#define TINY     0x1p-149            /* the smallest subnormal float */
#define PI       3.14159265358979323846
#define PI_F     ((double)3.14159265358979f)   /* pi rounded to float: the API's "pi" */

/* ---- double reference helpers --------------------------------------------- */

typedef struct { double w, x, y, z; } dq;
typedef struct { double x, y, z; } dv;

static dq dq_of(vsr_quat q) { dq r = { q.w, q.x, q.y, q.z }; return r; }
static dv dv_of(vsr_vec3 v) { dv r = { v.x, v.y, v.z }; return r; }
static double dq_norm(dq q) { return sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }
static double dv_norm(dv v) { return sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
static dq dq_scale(dq q, double s) { dq r = { q.w * s, q.x * s, q.y * s, q.z * s }; return r; }
static dq dq_mul(dq p, dq q)
{
    dq r = { p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z,
             p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
             p.w * q.y + p.y * q.w + p.z * q.x - p.x * q.z,
             p.w * q.z + p.z * q.w + p.x * q.y - p.y * q.x };
    return r;
}
static dq dq_conj(dq q) { dq r = { q.w, -q.x, -q.y, -q.z }; return r; }
static double dq_maxdiff(dq a, dq b)
{
    double m = fabs(a.w - b.w);
    if (fabs(a.x - b.x) > m) m = fabs(a.x - b.x);
    if (fabs(a.y - b.y) > m) m = fabs(a.y - b.y);
    if (fabs(a.z - b.z) > m) m = fabs(a.z - b.z);
    return m;
}
static double dv_maxdiff(dv a, dv b)
{
    double m = fabs(a.x - b.x);
    if (fabs(a.y - b.y) > m) m = fabs(a.y - b.y);
    if (fabs(a.z - b.z) > m) m = fabs(a.z - b.z);
    return m;
}
/* Rotation angle of a (not necessarily unit) double quaternion, [0, pi]. */
static double dq_angle(dq q) { return 2.0 * atan2(sqrt(q.x * q.x + q.y * q.y + q.z * q.z), fabs(q.w)); }
/* Angle of the rotation between unit-ish a and b, in [0, pi]. */
static double dq_angle_between(dq a, dq b) { return dq_angle(dq_mul(dq_conj(a), b)); }
static dv dq_rotate(dq u, dv v)
{
    dq p = { 0.0, v.x, v.y, v.z };
    dq r = dq_mul(dq_mul(u, p), dq_conj(u));
    dv o = { r.x, r.y, r.z };
    return o;
}

/* Scaled exactly by a power of two so that the largest component is ~1, in
 * double: a reference norm that neither overflows nor underflows. */
static double dq_norm_safe(dq q)
{
    double m = fmax(fmax(fabs(q.w), fabs(q.x)), fmax(fabs(q.y), fabs(q.z)));
    if (!(m > 0.0)) return 0.0;
    return m * dq_norm(dq_scale(q, 1.0 / m));
}


static int q_finite(vsr_quat q) { return isfinite(q.w) && isfinite(q.x) && isfinite(q.y) && isfinite(q.z); }
static int v_finite(vsr_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static int q_zero(vsr_quat q) { return q.w == 0.0f && q.x == 0.0f && q.y == 0.0f && q.z == 0.0f; }
static int v_zero(vsr_vec3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }
static int q_is_identity(vsr_quat q) { return q.w == 1.0f && q.x == 0.0f && q.y == 0.0f && q.z == 0.0f; }
static double q_unit_err(vsr_quat q) { return fabs(dq_norm(dq_of(q)) - 1.0); }

/* The inputs of this run, printed with any finding. */
static const uint8_t *g_data;
static size_t g_size;
static void dump_input(void)
{
    fprintf(stderr, "input floats (bits):");
    for (size_t i = 0; i + 4 <= g_size && i < 4 * 48; i += 4) {
        uint32_t u; memcpy(&u, g_data + i, 4);
        fprintf(stderr, "%s0x%08x", (i / 4) % 8 ? " " : "\n  ", u);
    }
    fputc('\n', stderr);
}
#define CHECK FZ_CHECK
#define CHECK_K FZ_CHECK_KNOWN
#define QF "(%a, %a, %a, %a)"
#define QA(q) (double)(q).w, (double)(q).x, (double)(q).y, (double)(q).z
#define VF "(%a, %a, %a)"
#define VA(v) (double)(v).x, (double)(v).y, (double)(v).z

/* ---- quat.h ------------------------------------------------------------- */

static void check_norm(vsr_quat q)
{
    float n = vsr_quat_norm(q);
    if (isnan(q.w) || isnan(q.x) || isnan(q.y) || isnan(q.z)) {
        CHECK(isnan(n), "norm" QF " = %a, documented NaN", QA(q), (double)n);
        return;
    }
    if (!q_finite(q)) {
        CHECK(isinf(n) && n > 0.0f, "norm" QF " = %a, documented +Inf", QA(q), (double)n);
        return;
    }
    double ref = dq_norm_safe(dq_of(q));
    if (ref > (double)FLT_MAX) {
        CHECK(n >= FLT_MAX * (1.0f - 4.0f * FLT_EPSILON), "norm" QF " = %a, true %a overflows", QA(q), (double)n, ref);
        return;
    }
    CHECK(fabs((double)n - ref) <= 4.0 * EPS * ref + TINY, "norm" QF " = %a, ref %a", QA(q), (double)n, ref);
}

static void check_normalize(vsr_quat q)
{
    vsr_quat r = vsr_quat_normalize(q);
    if (!q_finite(q) || q_zero(q)) {
        CHECK(q_is_identity(r), "normalize" QF " = " QF ", documented identity", QA(q), QA(r));
        return;
    }
    CHECK(q_unit_err(r) <= 4.0 * EPS, "normalize" QF " = " QF " not unit", QA(q), QA(r));
    dq ref = dq_scale(dq_of(q), 1.0 / dq_norm_safe(dq_of(q)));
    CHECK(dq_maxdiff(dq_of(r), ref) <= 4.0 * EPS, "normalize" QF " = " QF " off the direction", QA(q), QA(r));
}

static void check_inv(vsr_quat q)
{
    vsr_quat r = vsr_quat_inv(q);
    if (!q_finite(q) || q_zero(q)) {
        CHECK(q_zero(r), "inv" QF " = " QF ", documented zero quaternion", QA(q), QA(r));
        return;
    }
    double n = dq_norm_safe(dq_of(q));
    double rn = 1.0 / n;                              /* |q^-1| */
    if (rn > 0.5 * (double)FLT_MAX) return;           /* the true inverse is beyond float */
    dq ref = dq_scale(dq_conj(dq_of(q)), rn / n);
    CHECK(dq_maxdiff(dq_of(r), ref) <= 8.0 * EPS * rn + 2.0 * TINY, "inv" QF " = " QF, QA(q), QA(r));
}

static void check_div(vsr_quat q, vsr_quat p)
{
    vsr_quat l = vsr_quat_ldiv(q, p), r = vsr_quat_rdiv(p, q);
    if (!q_finite(p)) return;   /* "zero q -> zero quaternion" read for finite p (0 * Inf is NaN) */
    if (!q_finite(q) || q_zero(q)) {
        CHECK(q_zero(l) && q_zero(r), "ldiv/rdiv by" QF " = " QF " / " QF ", documented zero", QA(q), QA(l), QA(r));
        return;
    }
    double qn = dq_norm_safe(dq_of(q)), pn = dq_norm_safe(dq_of(p));
    double bound = pn / qn;                           /* |q^-1 p| */
    if (bound > 1e37 || !(1.0 / qn < 0.5 * (double)FLT_MAX)) return;
    dq qi = dq_scale(dq_conj(dq_of(q)), 1.0 / (qn * qn));
    if (!isfinite(qn * qn) || qn * qn == 0.0) qi = dq_scale(dq_conj(dq_scale(dq_of(q), 1.0 / qn)), 1.0 / qn);
    dq lref = dq_mul(qi, dq_of(p)), rref = dq_mul(dq_of(p), qi);
    /* inv(q) may be subnormal (|q| > 2^126): its absolute error then scales with |p|. */
    double tol = 16.0 * EPS * bound + 8.0 * TINY * pn + 4.0 * TINY;   /* + underflow of the result */
    CHECK(dq_maxdiff(dq_of(l), lref) <= tol, "ldiv" QF QF " = " QF, QA(q), QA(p), QA(l));
    CHECK(dq_maxdiff(dq_of(r), rref) <= tol, "rdiv" QF QF " = " QF, QA(p), QA(q), QA(r));
}

static void check_simple(vsr_quat p, vsr_quat q, vsr_vec3 v, float s)
{
    /* Component-wise operations are exactly the float operations. */
    vsr_quat a = vsr_quat_add(p, q), d = vsr_quat_sub(p, q), sc = vsr_quat_scale(q, s), c = vsr_quat_conj(q);
    CHECK(fz_f_bits(a.w) == fz_f_bits(p.w + q.w) || (isnan(a.w) && isnan(p.w + q.w)), "add");
    CHECK(fz_f_bits(d.z) == fz_f_bits(p.z - q.z) || (isnan(d.z) && isnan(p.z - q.z)), "sub");
    CHECK(fz_f_bits(sc.y) == fz_f_bits(q.y * s) || (isnan(sc.y) && isnan(q.y * s)), "scale");
    CHECK(fz_f_bits(c.w) == fz_f_bits(q.w) && fz_f_bits(c.x) == (fz_f_bits(q.x) ^ 0x80000000u), "conj");
    CHECK(vsr_quat_is_finite(q) == (q_finite(q) != 0), "is_finite" QF, QA(q));
    CHECK(fz_f_bits(vsr_quat_re(q)) == fz_f_bits(q.w), "re");
    vsr_vec3 ve = vsr_quat_ve(q);
    CHECK(fz_f_bits(ve.y) == fz_f_bits(q.y), "ve");
    vsr_quat fv = vsr_quat_from_vec3(v);
    CHECK(fz_f_bits(fv.w) == 0u && fz_f_bits(fv.z) == fz_f_bits(v.z), "from_vec3");
    CHECK(q_is_identity(vsr_quat_identity()), "identity");
    vsr_quat mk = vsr_quat_make(p.w, p.x, p.y, p.z);
    CHECK(memcmp(&mk, &p, sizeof mk) == 0, "make");
    /* Product and dot against double where nothing overflows. */
    vsr_quat m = vsr_quat_mul(p, q);
    double pn = dq_norm_safe(dq_of(p)), qn = dq_norm_safe(dq_of(q));
    if (q_finite(p) && q_finite(q) && pn * qn < 1e37) {
        dq ref = dq_mul(dq_of(p), dq_of(q));
        CHECK(dq_maxdiff(dq_of(m), ref) <= 8.0 * EPS * pn * qn + 8.0 * TINY, "mul" QF QF " = " QF, QA(p), QA(q), QA(m));
        float dt = vsr_quat_dot(p, q);
        double dref = p.w * (double)q.w + p.x * (double)q.x + p.y * (double)q.y + p.z * (double)q.z;
        CHECK(fabs((double)dt - dref) <= 8.0 * EPS * pn * qn + 8.0 * TINY, "dot");
    }
    /* deriv = 1/2 u (x) (0, omega). */
    vsr_quat dr = vsr_quat_deriv(q, v);
    double vn = dv_norm(dv_of(v));
    if (q_finite(q) && v_finite(v) && qn * vn < 1e37) {
        dq pw = { 0.0, v.x, v.y, v.z };
        dq ref = dq_scale(dq_mul(dq_of(q), pw), 0.5);
        CHECK(dq_maxdiff(dq_of(dr), ref) <= 8.0 * EPS * qn * vn + 8.0 * TINY, "deriv");
    }
}

static void check_parallel(vsr_quat p, vsr_quat q, float tol)
{
    bool par = vsr_quat_parallel(p, q, tol), perp = vsr_quat_perpendicular(p, q, tol);
    vsr_vec3 pv = vsr_quat_ve(p), qv = vsr_quat_ve(q);
    if (!v_finite(pv) || !v_finite(qv)) return;
    if (v_zero(pv) || v_zero(qv)) {
        CHECK(par && perp, "zero vector part: parallel %d perpendicular %d, documented both true", par, perp);
        return;
    }
    if (!(tol >= 0.0f && tol <= 1.0f)) return;
    dv a = dv_of(pv), b = dv_of(qv);
    double na = fmax(fmax(fabs(a.x), fabs(a.y)), fabs(a.z)), nb = fmax(fmax(fabs(b.x), fabs(b.y)), fabs(b.z));
    a.x /= na; a.y /= na; a.z /= na; b.x /= nb; b.y /= nb; b.z /= nb;
    double la = dv_norm(a), lb = dv_norm(b);
    dv cr = { (a.y * b.z - a.z * b.y) / (la * lb), (a.z * b.x - a.x * b.z) / (la * lb), (a.x * b.y - a.y * b.x) / (la * lb) };
    double sn = dv_norm(cr), cs = fabs(a.x * b.x + a.y * b.y + a.z * b.z) / (la * lb);
    /* Decided only away from the threshold (the float computation rounds). */
    if (sn < (double)tol - 1e-5) CHECK(par, "parallel: |sin| %g < tol %g but false" QF QF, sn, (double)tol, QA(p), QA(q));
    if (sn > (double)tol + 1e-5) CHECK(!par, "parallel: |sin| %g > tol %g but true" QF QF, sn, (double)tol, QA(p), QA(q));
    if (cs < (double)tol - 1e-5) CHECK(perp, "perpendicular: |cos| %g < tol %g but false" QF QF, cs, (double)tol, QA(p), QA(q));
    if (cs > (double)tol + 1e-5) CHECK(!perp, "perpendicular: |cos| %g > tol %g but true" QF QF, cs, (double)tol, QA(p), QA(q));
}

static void check_angle(vsr_quat u, vsr_quat a, vsr_quat b)
{
    float an = vsr_quat_angle(u);
    if (!q_finite(u)) {
        CHECK(an == 3.14159265358979f, "angle" QF " = %a, documented pi", QA(u), (double)an);
    } else {
        CHECK(an >= 0.0f && (double)an <= PI_F, "angle" QF " = %a, documented [0, pi]", QA(u), (double)an);
        if (q_zero(u)) CHECK(an == 0.0f, "angle(0) = %a, documented 0", (double)an);
        else {
            double m = fmax(fmax(fabs((double)u.w), fabs((double)u.x)), fmax(fabs((double)u.y), fabs((double)u.z)));
            double ref = dq_angle(dq_scale(dq_of(u), 1.0 / m));
            CHECK(fabs((double)an - ref) <= 8.0 * EPS, "angle" QF " = %a, ref %a", QA(u), (double)an, ref);
        }
    }
    float ab = vsr_quat_angle_between(a, b);
    if (!q_finite(a) || !q_finite(b)) {
        CHECK(ab == 3.14159265358979f, "angle_between = %a, documented pi for non-finite input", (double)ab);
        return;
    }
    CHECK(ab >= 0.0f && (double)ab <= PI_F, "angle_between" QF QF " = %a, documented [0, pi]", QA(a), QA(b), (double)ab);
    double na = dq_norm_safe(dq_of(a)), nb = dq_norm_safe(dq_of(b));
    if (na > 1e-15 && na < 1e15 && nb > 1e-15 && nb < 1e15) {
        double ref = dq_angle_between(dq_of(a), dq_of(b));
        CHECK(fabs((double)ab - ref) <= 32.0 * EPS, "angle_between" QF QF " = %a, ref %a", QA(a), QA(b), (double)ab, ref);
    }
}

/* ---- vec3.h ------------------------------------------------------------- */

static void check_vec3(vsr_vec3 a, vsr_vec3 b)
{
    float n = vsr_vec3_norm(a);
    if (isnan(a.x) || isnan(a.y) || isnan(a.z)) CHECK(isnan(n), "vec3_norm of NaN = %a", (double)n);
    else if (!v_finite(a)) CHECK(isinf(n) && n > 0.0f, "vec3_norm of Inf = %a", (double)n);
    else {
        double m = fmax(fmax(fabs((double)a.x), fabs((double)a.y)), fabs((double)a.z));
        double ref = m > 0.0 ? m * dv_norm((dv){ a.x / m, a.y / m, a.z / m }) : 0.0;
        if (ref <= (double)FLT_MAX)
            CHECK(fabs((double)n - ref) <= 4.0 * EPS * ref + TINY, "vec3_norm" VF " = %a, ref %a", VA(a), (double)n, ref);
    }
    CHECK(vsr_vec3_is_finite(a) == (v_finite(a) != 0), "vec3_is_finite");
    vsr_vec3 c = vsr_vec3_cross(a, b), s = vsr_vec3_add(a, b), d = vsr_vec3_sub(a, b), k = vsr_vec3_scale(a, b.x);
    (void)vsr_vec3_dot(a, b);
    (void)c; (void)s; (void)d; (void)k;
    vsr_vec3 mk = vsr_vec3_make(a.x, a.y, a.z);
    CHECK(memcmp(&mk, &a, sizeof mk) == 0, "vec3_make");
}

/* ---- rotation.h --------------------------------------------------------- */

/* A unit float quaternion from any input (rounded from the double direction);
 * identity when the input has none. */
static vsr_quat unit_of(vsr_quat q)
{
    if (!q_finite(q) || q_zero(q)) return vsr_quat_identity();
    dq d = dq_scale(dq_of(q), 1.0 / dq_norm_safe(dq_of(q)));
    return vsr_quat_make((float)d.w, (float)d.x, (float)d.y, (float)d.z);
}

static void check_rotate(vsr_quat q, vsr_vec3 v)
{
    vsr_quat u = unit_of(q);
    vsr_vec3 r = vsr_quat_rotate(u, v), ri = vsr_quat_rotate_inv(u, v);
    (void)vsr_quat_rotate(q, v);   /* non-unit: defined arithmetic, no promise beyond */
    if (!v_finite(v)) return;
    double vn = dv_norm(dv_of(v));
    if (vn > 1e37) return;
    dv ref = dq_rotate(dq_of(u), dv_of(v)), refi = dq_rotate(dq_conj(dq_of(u)), dv_of(v));
    double tol = 10.0 * EPS * vn + 16.0 * TINY;
    CHECK(dv_maxdiff(dv_of(r), ref) <= tol, "rotate" QF VF " = " VF, QA(u), VA(v), VA(r));
    CHECK(dv_maxdiff(dv_of(ri), refi) <= tol, "rotate_inv" QF VF " = " VF, QA(u), VA(v), VA(ri));
    /* The DCM does the same rotation: M v == rotate(u, v). */
    vsr_mat3 m = vsr_quat_to_mat3(u);
    vsr_vec3 mv = vsr_mat3_mul_vec3(m, v);
    CHECK(dv_maxdiff(dv_of(mv), ref) <= 2.0 * tol, "to_mat3" QF " M v = " VF ", rotate " VF, QA(u), VA(mv), VA(r));
    vsr_mat3 mm = vsr_mat3_mul(m, vsr_quat_to_mat3(vsr_quat_conj(u)));   /* M M^T = I */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            CHECK(fabs((double)mm.m[i][j] - (i == j ? 1.0 : 0.0)) <= 16.0 * EPS, "to_mat3" QF " not orthogonal", QA(u));
}

static void check_rotvec(vsr_vec3 a, vsr_quat q)
{
    vsr_quat r = vsr_quat_from_rotvec(a);
    if (!v_finite(a)) {
        CHECK(q_is_identity(r), "from_rotvec" VF " = " QF ", documented identity", VA(a), QA(r));
    } else {
        CHECK(q_finite(r), "from_rotvec" VF " = " QF ": NaN/Inf for finite input", VA(a), QA(r));
        CHECK(q_unit_err(r) <= 4.0 * EPS, "from_rotvec" VF " = " QF " not unit", VA(a), QA(r));
        double n = dv_norm(dv_of(a));
        /* rotation.h: w >= 0 for |a| <= pi up to the rounding of |a|, which
         * reaches float pi (w = -4.4e-8) from 2 ulp below pi */
        if (n <= PI - 3.0 * 0x1p-22) CHECK(r.w >= 0.0f, "from_rotvec" VF " w < 0 with |a| <= pi - 3 ulp", VA(a));
        if (n < 100.0) {
            double h = 0.5 * n, f = n > 0.0 ? sin(h) / n : 0.5;
            dq ref = { cos(h), f * a.x, f * a.y, f * a.z };
            CHECK(dq_maxdiff(dq_of(r), ref) <= 4.0 * EPS + 2.0 * EPS * n, "from_rotvec" VF " = " QF, VA(a), QA(r));
        }
    }
    vsr_vec3 v = vsr_quat_to_rotvec(q);
    if (!q_finite(q) || q_zero(q)) {
        CHECK(v_zero(v), "to_rotvec" QF " = " VF ", documented zero vector", QA(q), VA(v));
        return;
    }
    CHECK(v_finite(v), "to_rotvec" QF " = " VF " not finite", QA(q), VA(v));
    double vn = dv_norm(dv_of(v));
    CHECK(vn <= PI * (1.0 + 4.0 * EPS), "to_rotvec" QF " |v| = %a, documented [0, pi]", QA(q), vn);
    dq u = dq_scale(dq_of(q), 1.0 / dq_norm_safe(dq_of(q)));
    if (u.w < 0.0) u = dq_scale(u, -1.0);
    double s = sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    double k = s > 0.0 ? 2.0 * atan2(s, u.w) / s : 2.0;
    dv ref = { k * u.x, k * u.y, k * u.z };
    double err = dv_maxdiff(dv_of(v), ref);
    if (vn > PI - 1e-3) { dv neg = { -ref.x, -ref.y, -ref.z }; err = fmin(err, dv_maxdiff(dv_of(v), neg)); }
    CHECK(err <= 8.0 * EPS, "to_rotvec" QF " = " VF ", ref (%a, %a, %a)", QA(q), VA(v), ref.x, ref.y, ref.z);
    /* Round trip from_rotvec(to_rotvec(q)) is the rotation of q. */
    vsr_quat back = vsr_quat_from_rotvec(v);
    double ang = dq_angle_between(dq_of(back), u);
    CHECK(ang <= 32.0 * EPS, "from_rotvec(to_rotvec" QF ") off by %g rad", QA(q), ang);
}

static void check_axis_angle(vsr_vec3 axis, float angle)
{
    vsr_quat r = vsr_quat_from_axis_angle(axis, angle);
    if (!v_finite(axis) || !isfinite(angle) || v_zero(axis)) {
        CHECK(q_is_identity(r), "from_axis_angle" VF " %a = " QF ", documented identity", VA(axis), (double)angle, QA(r));
        return;
    }
    CHECK(q_finite(r) && q_unit_err(r) <= 4.0 * EPS, "from_axis_angle" VF " %a = " QF " not unit", VA(axis), (double)angle, QA(r));
    if (fabs((double)angle) < 100.0) {
        double m = fmax(fmax(fabs((double)axis.x), fabs((double)axis.y)), fabs((double)axis.z));
        dv e = { axis.x / m, axis.y / m, axis.z / m };
        double n = dv_norm(e), h = 0.5 * (double)angle, f = sin(h) / n;
        dq ref = { cos(h), f * e.x, f * e.y, f * e.z };
        CHECK(dq_maxdiff(dq_of(r), ref) <= 8.0 * EPS, "from_axis_angle" VF " %a = " QF, VA(axis), (double)angle, QA(r));
    }
}

/* Davenport's symmetric K of M (traceless): q^T K q / |q|^2 = tr(R(q)^T M),
 * largest for the quaternion of the nearest rotation. */
static void davenport(vsr_mat3 M, double k[4][4])
{
    double m[3][3];
    for (int i = 0; i < 3; i++) for (int j = 0; j < 3; j++) m[i][j] = M.m[i][j];
    double t[4][4] = {
        { m[0][0] + m[1][1] + m[2][2], m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1] },
        { m[2][1] - m[1][2], m[0][0] - m[1][1] - m[2][2], m[0][1] + m[1][0], m[0][2] + m[2][0] },
        { m[0][2] - m[2][0], m[0][1] + m[1][0], m[1][1] - m[0][0] - m[2][2], m[1][2] + m[2][1] },
        { m[1][0] - m[0][1], m[0][2] + m[2][0], m[1][2] + m[2][1], m[2][2] - m[0][0] - m[1][1] } };
    for (int i = 0; i < 4; i++) for (int j = 0; j < 4; j++) k[i][j] = t[i][j];
}

/* q^T K q / |q|^2 */
static double fit(const double k[4][4], dq q)
{
    double v[4] = { q.w, q.x, q.y, q.z }, s = 0.0, n = 0.0;
    for (int i = 0; i < 4; i++) {
        n += v[i] * v[i];
        for (int j = 0; j < 4; j++) s += v[i] * k[i][j] * v[j];
    }
    return s / n;
}

static void check_from_mat3(vsr_mat3 m, vsr_quat q)
{
    vsr_quat r = vsr_quat_from_mat3(m);
    int finite = 1, zero = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            if (!isfinite(m.m[i][j])) finite = 0;
            if (m.m[i][j] != 0.0f) zero = 0;
        }
    if (!finite || zero) {
        CHECK(q_is_identity(r), "from_mat3 non-finite/zero = " QF ", documented identity", QA(r));
    } else {
        CHECK(q_finite(r) && q_unit_err(r) <= 4.0 * EPS, "from_mat3 = " QF ", documented unit always", QA(r));
        CHECK(r.w >= 0.0f, "from_mat3 = " QF ", documented w >= 0", QA(r));
    }
    /* The nearest rotation maximises q^T K q over unit q (Davenport's K of M,
     * in double): no basis quaternion and no normalised column of K may do
     * better than r, beyond r's own rounding (8 eps of |K|_F). Before
     * 2026-12-14 from_mat3 could return an eigenvector of another eigenvalue. */
    if (finite && !zero) {
        double k[4][4], a = 0.0;
        davenport(m, k);
        for (int i = 0; i < 4; i++) for (int j = 0; j < 4; j++) a += k[i][j] * k[i][j];
        double fr = fit(k, dq_of(r)), best = -INFINITY;
        int arg = 0;
        for (int c = 0; c < 4; c++) {
            dq e = { c == 0, c == 1, c == 2, c == 3 }, col = { k[0][c], k[1][c], k[2][c], k[3][c] };
            double fe = fit(k, e), n = dq_norm(col), fc = n > 0.0 ? fit(k, dq_scale(col, 1.0 / n)) : -INFINITY;
            if (fe > best) { best = fe; arg = c; }
            if (fc > best) { best = fc; arg = 4 + c; }
        }
        CHECK(fr >= best - 8.0 * EPS * sqrt(a), "from_mat3 = " QF ": q^T K q = %g, below %g (candidate %d): not the nearest rotation",
              QA(r), fr, best, arg);
    }
    /* The Shepperd-only form: finite for any M, identity for a non-finite one. */
    vsr_quat o = vsr_quat_from_mat3_orthonormal(m);
    if (!finite) CHECK(q_is_identity(o), "from_mat3_orthonormal non-finite = " QF ", documented identity", QA(o));
    else CHECK(q_finite(o) && o.w >= 0.0f, "from_mat3_orthonormal = " QF ", documented finite, w >= 0", QA(o));
    /* An exact rotation matrix gives its quaternion back (up to sign), both ways. */
    vsr_quat u = unit_of(q);
    vsr_mat3 mu = vsr_quat_to_mat3(u);
    vsr_quat b = vsr_quat_from_mat3(mu);
    CHECK(b.w >= 0.0f && q_unit_err(b) <= 4.0 * EPS, "from_mat3(to_mat3" QF ") = " QF, QA(u), QA(b));
    double ang = dq_angle_between(dq_of(b), dq_of(u));
    CHECK(ang <= 32.0 * EPS, "from_mat3(to_mat3" QF ") = " QF ", off by %g rad", QA(u), QA(b), ang);
    /* A positive multiple of it gives the same quaternion (rotation.h), the
     * scale taken from the input. */
    float s = fabsf(m.m[0][0]);
    if (s >= 1e-30f && s <= 1e30f) {
        vsr_mat3 ms;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) ms.m[i][j] = s * mu.m[i][j];
        vsr_quat bs = vsr_quat_from_mat3(ms);
        double as = dq_angle_between(dq_of(bs), dq_of(u));
        CHECK(bs.w >= 0.0f && as <= 32.0 * EPS, "from_mat3(%a to_mat3" QF ") = " QF ", off by %g rad",
              (double)s, QA(u), QA(bs), as);
    }
    vsr_quat bo = vsr_quat_from_mat3_orthonormal(mu);
    CHECK(bo.w >= 0.0f && q_unit_err(bo) <= 8.0 * EPS, "from_mat3_orthonormal(to_mat3" QF ") = " QF, QA(u), QA(bo));
    ang = dq_angle_between(dq_of(bo), dq_of(u));
    CHECK(ang <= 32.0 * EPS, "from_mat3_orthonormal(to_mat3" QF ") = " QF ", off by %g rad", QA(u), QA(bo), ang);
}

static void check_euler(vsr_euler e, vsr_quat q)
{
    vsr_quat r = vsr_quat_from_euler(e);
    if (isfinite(e.roll) && isfinite(e.pitch) && isfinite(e.yaw)) {
        CHECK(q_finite(r) && q_unit_err(r) <= 4.0 * EPS, "from_euler(%a, %a, %a) = " QF " not unit",
              (double)e.roll, (double)e.pitch, (double)e.yaw, QA(r));
        CHECK(r.w >= 0.0f, "from_euler w < 0");
        if (fabs((double)e.roll) < 100.0 && fabs((double)e.pitch) < 100.0 && fabs((double)e.yaw) < 100.0) {
            double cr = cos(0.5 * e.roll), sr = sin(0.5 * e.roll), cp = cos(0.5 * e.pitch), sp = sin(0.5 * e.pitch);
            double cy = cos(0.5 * e.yaw), sy = sin(0.5 * e.yaw);
            dq ref = { cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                       cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy };
            double ang = dq_angle_between(dq_of(r), ref);
            CHECK(ang <= 16.0 * EPS * (1.0 + fabs((double)e.roll) + fabs((double)e.pitch) + fabs((double)e.yaw)),
                  "from_euler(%a, %a, %a) off by %g rad", (double)e.roll, (double)e.pitch, (double)e.yaw, ang);
        }
    } else {
        /* Not documented in rotation.h; README "Bad input": non-finite input
         * never produces NaN silently. */
        CHECK(q_finite(r), "from_euler(%a, %a, %a) = " QF ": NaN out of non-finite input (undocumented)",
              (double)e.roll, (double)e.pitch, (double)e.yaw, QA(r));
    }
    vsr_euler o = vsr_quat_to_euler(q);
    if (!q_finite(q) || q_zero(q)) {
        CHECK(o.roll == 0.0f && o.pitch == 0.0f && o.yaw == 0.0f, "to_euler" QF " = (%a, %a, %a), documented zeros",
              QA(q), (double)o.roll, (double)o.pitch, (double)o.yaw);
        return;
    }
    CHECK(fabs((double)o.roll) <= PI_F && fabs((double)o.pitch) <= (double)1.57079633f && fabs((double)o.yaw) <= PI_F,
          "to_euler" QF " = (%a, %a, %a) out of the documented ranges", QA(q), (double)o.roll, (double)o.pitch, (double)o.yaw);
    /* from_euler(to_euler(u)) is u (documented, gimbal lock included). */
    vsr_quat back = vsr_quat_from_euler(o);
    dq u = dq_scale(dq_of(q), 1.0 / dq_norm_safe(dq_of(q)));
    double ang = dq_angle_between(dq_of(back), u);
    CHECK(ang <= 4e-6, "from_euler(to_euler" QF ") off by %g rad", QA(q), ang);
}

static void check_two_vectors(vsr_vec3 f, vsr_vec3 t)
{
    vsr_quat r = vsr_quat_from_two_vectors(f, t);
    if (!v_finite(f) || !v_finite(t) || v_zero(f) || v_zero(t)) {
        CHECK(q_is_identity(r), "from_two_vectors" VF VF " = " QF ", documented identity", VA(f), VA(t), QA(r));
        return;
    }
    CHECK(q_finite(r) && q_unit_err(r) <= 4.0 * EPS, "from_two_vectors" VF VF " = " QF " not unit", VA(f), VA(t), QA(r));
    CHECK(r.w >= 0.0f, "from_two_vectors" VF VF " = " QF ", documented w >= 0", VA(f), VA(t), QA(r));
    double mf = fmax(fmax(fabs((double)f.x), fabs((double)f.y)), fabs((double)f.z));
    double mt = fmax(fmax(fabs((double)t.x), fabs((double)t.y)), fabs((double)t.z));
    dv fd = { f.x / mf, f.y / mf, f.z / mf }, td = { t.x / mt, t.y / mt, t.z / mt };
    double nf = dv_norm(fd), nt = dv_norm(td);
    fd.x /= nf; fd.y /= nf; fd.z /= nf; td.x /= nt; td.y /= nt; td.z /= nt;
    dv rf = dq_rotate(dq_of(r), fd);
    CHECK(dv_maxdiff(rf, td) <= 32.0 * EPS, "from_two_vectors" VF VF " = " QF " maps from to (%a, %a, %a)",
          VA(f), VA(t), QA(r), rf.x, rf.y, rf.z);
}

/* ---- interp.h ----------------------------------------------------------- */

static double dq_dot(dq p, dq q) { return p.w * q.w + p.x * q.x + p.y * q.y + p.z * q.z; }

static void check_slerp(vsr_quat a, vsr_quat b, float t)
{
    /* For t in [0, 1] and finite non-zero a, b: both normalised in double,
     * b facing a (the shorter arc), and their dot product, for the slerp and
     * nlerp checks. */
    bool pair = t >= 0.0f && t <= 1.0f && q_finite(a) && q_finite(b) && !q_zero(a) && !q_zero(b);
    dq ad = { 0, 0, 0, 0 }, bd = ad;
    double dot = 0.0;
    if (pair) {
        ad = dq_scale(dq_of(a), 1.0 / dq_norm_safe(dq_of(a)));
        bd = dq_scale(dq_of(b), 1.0 / dq_norm_safe(dq_of(b)));
        dot = dq_dot(ad, bd);
        if (dot < 0.0) { bd = dq_scale(bd, -1.0); dot = -dot; }
    }
    vsr_quat r = vsr_quat_slerp(a, b, t);
    if (!q_finite(a) || !q_finite(b) || !isfinite(t)) {
        CHECK(q_is_identity(r), "slerp non-finite = " QF ", documented identity", QA(r));
    } else {
        CHECK(q_finite(r) && q_unit_err(r) <= 4.0 * EPS, "slerp" QF QF " %a = " QF ", documented unit", QA(a), QA(b), (double)t, QA(r));
        if (pair) {
            /* Constant rate along the shorter arc: at 4-D angle t th from a. */
            double th = acos(fmin(dot, 1.0));
            dq rd = dq_of(r);
            double ra = acos(fmax(-1.0, fmin(1.0, dq_dot(ad, rd))));
            double rb = acos(fmax(-1.0, fmin(1.0, dq_dot(bd, rd))));
            /* a.b = 0 to rounding: either arc is the shorter one. */
            if (dot < 1e-6 && fabs(rb - (1.0 - t) * th) > fabs(PI - rb - (1.0 - t) * th)) rb = PI - rb;
            /* acos near 1 loses half the digits: compare with a sqrt(eps) margin. */
            CHECK(fabs(ra - t * th) <= 1e-3 * th + 2e-3 && fabs(rb - (1.0 - t) * th) <= 1e-3 * th + 2e-3,
                  "slerp" QF QF " %a = " QF ": %g, %g from the ends, want %g, %g",
                  QA(a), QA(b), (double)t, QA(r), ra, rb, t * th, (1.0 - t) * th);
        }
    }
    vsr_quat n = vsr_quat_nlerp(a, b, t);
    CHECK(q_finite(n) && q_unit_err(n) <= 4.0 * EPS, "nlerp" QF QF " %a = " QF ", documented unit", QA(a), QA(b), (double)t, QA(n));
    if (pair && q_finite(n) && dot > 1e-6) {
        /* the shorter arc at any scale (F14): on the half of the 4-sphere
         * that holds a and the b facing it (a.b decided in double) */
        dq nd = dq_of(n);
        CHECK(dq_dot(nd, ad) >= -8.0 * EPS && dq_dot(nd, bd) >= -8.0 * EPS,
              "nlerp" QF QF " %a = " QF ": not on the shorter arc", QA(a), QA(b), (double)t, QA(n));
    }
}

static void check_interp_seed(vsr_quat a, vsr_quat b, float phi)
{
    vsr_quat u10 = unit_of(a), u20 = unit_of(b);
    vsr_quat r = vsr_quat_interp_seed(u10, u20, phi);
    (void)vsr_quat_interp_seed(a, b, phi);   /* non-unit: no promise beyond defined behaviour */
    if (!isfinite(phi)) return;
    vsr_quat u21f = vsr_quat_mul(vsr_quat_conj(u10), u20);
    if (u21f.x == 0.0f && u21f.y == 0.0f && u21f.z == 0.0f) return;   /* U20 = +-U10: no arc direction */
    CHECK(q_finite(r) && q_unit_err(r) <= 8.0 * EPS, "interp_seed" QF QF " %a = " QF " not unit", QA(u10), QA(u20), (double)phi, QA(r));
    /* At quaternion angle clamp(phi, 0, phi21) from U10 along the arc. */
    dq u21 = dq_mul(dq_conj(dq_of(u10)), dq_of(u20));
    double phi21 = atan2(sqrt(u21.x * u21.x + u21.y * u21.y + u21.z * u21.z), u21.w);
    double want = fmin(fmax((double)phi, 0.0), phi21);
    dq rel = dq_mul(dq_conj(dq_of(u10)), dq_of(r));
    double got = atan2(sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z), rel.w);
    if (phi21 > 1e-3) CHECK(fabs(got - want) <= 64.0 * EPS, "interp_seed" QF QF " %a: at %g, want %g", QA(u10), QA(u20), (double)phi, got, want);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    g_data = data; g_size = size;
    fz_in in = fz_make(data, size);
    vsr_quat p, q;
    vsr_vec3 v, w;
    vsr_mat3 m;
    p.w = fz_float(&in); p.x = fz_float(&in); p.y = fz_float(&in); p.z = fz_float(&in);
    q.w = fz_float(&in); q.x = fz_float(&in); q.y = fz_float(&in); q.z = fz_float(&in);
    v.x = fz_float(&in); v.y = fz_float(&in); v.z = fz_float(&in);
    w.x = fz_float(&in); w.y = fz_float(&in); w.z = fz_float(&in);
    float s = fz_float(&in), t = fz_float(&in);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) m.m[i][j] = fz_float(&in);
    vsr_euler e;
    e.roll = v.x; e.pitch = v.y; e.yaw = v.z;

    check_simple(p, q, v, s);
    check_norm(p); check_norm(q);
    check_normalize(p); check_normalize(q);
    check_inv(p);
    check_div(q, p);
    check_parallel(p, q, t);
    check_angle(p, p, q);
    check_vec3(v, w);
    check_rotate(p, v);
    check_rotvec(v, q);
    check_axis_angle(w, s);
    check_from_mat3(m, q);
    check_euler(e, p);
    check_two_vectors(v, w);
    check_slerp(p, q, t);
    check_interp_seed(p, q, s);
    return 0;
}
