/* fuzz_att: the attitude integrator (att.h) fed arbitrary sequences of
 * delta-angle, timed delta-angle and rate samples, with any q0, method and
 * reconstruction: NaN, +-Inf, negative, zero, subnormal and huge dt and
 * increments included. Checked after every call:
 *  - vsr_att_get is finite and unit (att.h: "unit to ~1e-7"; asserted within
 *    1e-6) whatever was fed: the state never becomes NaN;
 *  - every sample is either accepted or rejected, exactly one of them
 *    (accepted + rejected == samples fed), and the documented rejects are
 *    rejected: a non-finite component, |dtheta| or |omega| dt above
 *    VSR_ATT_MAX_STEP, dt not finite and positive; clearly valid samples
 *    (below the limit by 1e-5 relative) are accepted;
 *  - q0_valid is false exactly for a zero or non-finite q0, and the start
 *    attitude is then the identity;
 *  - vsr_rotvec_expm1: non-finite phi -> 0; otherwise 1 + e unit and equal to
 *    the double Q(phi) (seed 4.3).
 *
 * Input: 16 bytes q0, a method byte, a recon byte, then records
 *   op (bits 0-1: 0 dtheta, 1 dtheta_dt, 2 rate, 3 get; bit 7: raw floats,
 *       else small integers scaled to realistic values, so that long
 *       plausible streams occur as well as garbage).
 * Host only (double reference). */
#include <float.h>
#include "fuzz.h"
#include "versor/versor.h"

#define EPS ((double)FLT_EPSILON)
/* |vsr_att_get| - 1 allowed: att.h says "unit to ~2e-7 (4e-7 with steps
 * above 0.05 rad)"; asserted within 1e-6 for every sequence (since the fix
 * of docs/fuzz-findings.md F7). The worst seen is reported per step class. */
#define UNIT_TOL     1e-6
#define BIG_STEP     0.05

/* Worst |q| - 1 seen per method, printed at exit (the figure for the report). */
static double worst_unit[2][5];   /* [big steps seen][method] */
static void report_worst(void)
{
    static const char *name[5] = { "EULER", "EXACT", "RK4", "CONING2", "CONING3" };
    for (int b = 0; b < 2; b++) {
        fprintf(stderr, "att: worst | |vsr_att_get| - 1 | %s:", b ? "with steps > 0.05 rad" : "steps <= 0.05 rad");
        for (int i = 0; i < 5; i++) fprintf(stderr, " %s %.3g", name[i], worst_unit[b][i]);
        fputc('\n', stderr);
    }
}
#define MAX_STEP ((double)VSR_ATT_MAX_STEP)

static int finite3(vsr_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }
static double norm3(vsr_vec3 v) { return sqrt((double)v.x * v.x + (double)v.y * v.y + (double)v.z * v.z); }
static double qnorm(vsr_quat q) { return sqrt((double)q.w * q.w + (double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z); }

/* A vector: raw float bits, or int16 * scale (realistic magnitudes). */
static vsr_vec3 get_vec(fz_in *in, int raw, float scale)
{
    vsr_vec3 v;
    if (raw) { v.x = fz_float(in); v.y = fz_float(in); v.z = fz_float(in); }
    else {
        v.x = (float)(int16_t)fz_u16(in) * scale;
        v.y = (float)(int16_t)fz_u16(in) * scale;
        v.z = (float)(int16_t)fz_u16(in) * scale;
    }
    return v;
}
/* dt: raw float bits, or u16 * 1e-5 s (0 .. 0.65 s; 0 included). */
static float get_dt(fz_in *in, int raw) { return raw ? fz_float(in) : (float)fz_u16(in) * 1e-5f; }

/* "Clearly valid / clearly rejected" from the double value; 0 means on the
 * boundary (either is right). */
static int expect_step(double step)
{
    if (!(step <= MAX_STEP * (1.0 + 1e-5))) return -1;   /* NaN too */
    if (step < MAX_STEP * (1.0 - 1e-5)) return 1;
    return 0;
}

static void check_expm1(vsr_vec3 phi)
{
    vsr_quat e = vsr_rotvec_expm1(phi);
    double n = norm3(phi);
    if (!finite3(phi) || !(n * n <= (double)FLT_MAX)) {
        /* Non-finite, or |phi|^2 overflows: documented 0 (no rotation). */
        if (!finite3(phi))
            FZ_CHECK(e.w == 0.0f && e.x == 0.0f && e.y == 0.0f && e.z == 0.0f, "expm1 of non-finite phi = (%a, %a, %a, %a)",
                     (double)e.w, (double)e.x, (double)e.y, (double)e.z);
        return;
    }
    vsr_quat one = vsr_quat_make(1.0f + e.w, e.x, e.y, e.z);
    FZ_CHECK(fabs(qnorm(one) - 1.0) <= 4.0 * EPS, "1 + expm1(%a, %a, %a) not unit: %.9g", (double)phi.x, (double)phi.y,
             (double)phi.z, qnorm(one));
    if (n < 100.0) {
        double h = 0.5 * n, f = n > 0.0 ? sin(h) / n : 0.5;
        double s4 = sin(0.25 * n);
        double rw = -2.0 * s4 * s4;
        /* Relative precision in both parts (header): the w part to a few eps of
         * itself, the vector part to a few eps of |phi|/2. */
        /* Argument rounding of n (float) moves sin(n/4) by ~eps n/4: absolute. */
        FZ_CHECK(fabs((double)e.w - rw) <= 8.0 * EPS * fabs(rw) + 2.0 * EPS * n * fabs(s4) + 4.0 * 0x1p-149,
                 "expm1(%a, %a, %a).w = %a, ref %a", (double)phi.x, (double)phi.y, (double)phi.z, (double)e.w, rw);
        double ex = fabs((double)e.x - f * phi.x), ey = fabs((double)e.y - f * phi.y), ez = fabs((double)e.z - f * phi.z);
        double pm = fmax(fmax(fabs((double)phi.x), fabs((double)phi.y)), fabs((double)phi.z));
        double tol = 8.0 * EPS * fabs(f) * pm + 2.0 * EPS * pm + 4.0 * 0x1p-149;
        FZ_CHECK(ex <= tol && ey <= tol && ez <= tol, "expm1(%a, %a, %a) vector part off by %g", (double)phi.x,
                 (double)phi.y, (double)phi.z, fmax(ex, fmax(ey, ez)));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int registered;
    if (!registered) { registered = 1; atexit(report_worst); }
    fz_in in = fz_make(data, size);
    vsr_quat q0;
    q0.w = fz_float(&in); q0.x = fz_float(&in); q0.y = fz_float(&in); q0.z = fz_float(&in);
    uint8_t mb = fz_u8(&in), rb = fz_u8(&in);
    /* Any enum value, unknown ones included (documented: behaves as EXACT). */
    vsr_att_method method = (vsr_att_method)(mb % 7u);
    vsr_att_recon recon = (vsr_att_recon)(rb % 3u);
    vsr_att s;
    vsr_att_init_recon(&s, q0, method, recon);

    int q0_ok = isfinite(q0.w) && isfinite(q0.x) && isfinite(q0.y) && isfinite(q0.z) &&
                (q0.w != 0.0f || q0.x != 0.0f || q0.y != 0.0f || q0.z != 0.0f);
    FZ_CHECK(vsr_att_q0_valid(&s) == (q0_ok != 0), "q0_valid %d for q0 (%a, %a, %a, %a)", vsr_att_q0_valid(&s),
             (double)q0.w, (double)q0.x, (double)q0.y, (double)q0.z);
    vsr_quat g = vsr_att_get(&s);
    if (!q0_ok) FZ_CHECK(g.w == 1.0f && g.x == 0.0f && g.y == 0.0f && g.z == 0.0f, "bad q0 did not start at identity");
    FZ_CHECK(fabs(qnorm(g) - 1.0) <= 4.0 * EPS, "start attitude not unit");

    static int trace = -1;   /* FUZZ_TRACE=1: print every call (to study a finding) */
    if (trace < 0) trace = getenv("FUZZ_TRACE") != NULL;
    if (trace) fprintf(stderr, "q0 (%a, %a, %a, %a) method %d recon %d\n", (double)q0.w, (double)q0.x, (double)q0.y,
                       (double)q0.z, (int)method, (int)recon);
    int big = 0;   /* an accepted increment above BIG_STEP so far */
    uint32_t fed = 0, want_acc = 0, want_rej = 0, either = 0;
    for (int k = 0; fz_left(&in) && k < 20000; k++) {
        uint8_t op = fz_u8(&in);
        int raw = (op & 0x80u) != 0;
        uint32_t acc0 = vsr_att_accepted(&s), rej0 = vsr_att_rejected(&s);
        int expect = 0;   /* 1 accepted, -1 rejected, 0 either */
        double step = 0.0;  /* |increment| of this sample, rad */
        vsr_vec3 v = vsr_vec3_make(0.0f, 0.0f, 0.0f);
        float dt = 0.0f;
        switch (op & 3u) {
        case 0:
            v = get_vec(&in, raw, 2e-4f);   /* dtheta, rad (up to 6.5 rad: too-large steps too) */
            check_expm1(v);
            step = norm3(v);
            expect = finite3(v) ? expect_step(step) : -1;
            vsr_att_add_dtheta(&s, v);
            fed++;
            break;
        case 1:
            v = get_vec(&in, raw, 2e-4f);
            dt = get_dt(&in, raw);
            step = norm3(v);
            expect = !(dt > 0.0f && isfinite(dt)) || !finite3(v) ? -1 : expect_step(step);
            vsr_att_add_dtheta_dt(&s, v, dt);
            fed++;
            break;
        case 2:
            v = get_vec(&in, raw, 1e-3f);   /* rad/s, up to 32.8 rad/s */
            dt = get_dt(&in, raw);
            step = norm3(v) * (double)dt;
            expect = !(dt > 0.0f && isfinite(dt)) || !finite3(v) ? -1 : expect_step(step);
            vsr_att_add_rate(&s, v, dt);
            fed++;
            break;
        default:
            break;
        }
        if (vsr_att_accepted(&s) != acc0 && !(step <= BIG_STEP)) big = 1;
        uint32_t da = vsr_att_accepted(&s) - acc0, dr = vsr_att_rejected(&s) - rej0;
        if ((op & 3u) != 3u) {
            FZ_CHECK(da + dr == 1u, "op %u: accepted +%u rejected +%u (want exactly one)", op, da, dr);
            if (expect > 0) FZ_CHECK(da == 1u, "op %u: a valid sample was rejected", op);
            if (expect < 0) FZ_CHECK(dr == 1u, "op %u: a documented reject was accepted", op);
            if (expect > 0) want_acc++; else if (expect < 0) want_rej++; else either++;
        }
        g = vsr_att_get(&s);
        if (trace)
            fprintf(stderr, "op %u kind %u v (%a, %a, %a) dt %a -> acc %u rej %u q (%a, %a, %a, %a) |q|-1 %.3g\n", op,
                    op & 3u, (double)v.x, (double)v.y, (double)v.z, (double)dt, vsr_att_accepted(&s),
                    vsr_att_rejected(&s), (double)g.w, (double)g.x, (double)g.y, (double)g.z, qnorm(g) - 1.0);
        FZ_CHECK(isfinite(g.w) && isfinite(g.x) && isfinite(g.y) && isfinite(g.z),
                 "vsr_att_get not finite after %u samples (method %d recon %d): (%a, %a, %a, %a)", fed, (int)method,
                 (int)recon, (double)g.w, (double)g.x, (double)g.y, (double)g.z);
        int mi = (int)method <= 4 ? (int)method : 1;
        double ue = fabs(qnorm(g) - 1.0);
        if (ue > worst_unit[big][mi]) worst_unit[big][mi] = ue;
        FZ_CHECK(ue <= UNIT_TOL, "vsr_att_get not unit after %u samples (method %d recon %d): |q| - 1 = %g",
                 fed, (int)method, (int)recon, qnorm(g) - 1.0);
    }
    FZ_CHECK(vsr_att_accepted(&s) + vsr_att_rejected(&s) == fed, "accepted %u + rejected %u != %u fed",
             vsr_att_accepted(&s), vsr_att_rejected(&s), fed);
    FZ_CHECK(vsr_att_accepted(&s) >= want_acc && vsr_att_rejected(&s) >= want_rej &&
             vsr_att_accepted(&s) <= want_acc + either, "accept/reject totals");
    return 0;
}
