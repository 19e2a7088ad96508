/* Strapdown attitude integration (src/att.c): every method against the
 * analytic classical-coning truth of docs/coning.md (short runs of 1e5 samples,
 * bounds scaled from the 1000 s targets of bench/accuracy.c), constant rate,
 * jitter, the rate reconstructions and their latency, the methods' orders,
 * the exp(phi) - 1 helper, mid-interval vsr_att_get, input checks, init, and
 * vsr_quat_deriv against finite differences. Portable: runs on the host and
 * on the Cortex-M4F; the truth is generated in double with phase recurrences
 * so that soft double stays cheap there. */
#include "vt.h"
#include "ref.h"
#include "../src/exact.h"

#define PI_D 3.14159265358979323846

static rq rq_make(double w, double x, double y, double z) { rq q = { w, x, y, z }; return q; }
static double err_of(rq truth, vsr_quat est) { return rq_angle_between(truth, rq_of(est)); }
/* | |q| - 1 |, in float (good to ~1e-7, enough for the 1e-6 bounds; cheap on the target). */
static double norm_dev(vsr_quat q) { return (double)fabsf(0.5f * (vsr_quat_dot(q, q) - 1.0f)); }

/* ---- classical coning, generated step by step ---------------------------- */
typedef struct {
    double alpha, Om, t;
    double c, s;           /* cos, sin of the phase Om t + phi0 */
    double hh, ch, sh;     /* last half step and its cos, sin (cached: uniform steps are cheap) */
    double sa2, ca2, sa;   /* sin, cos (alpha/2), sin alpha */
    rq q0;                 /* constant offset: 130 deg about (1, 2, 3) */
} cone;

static const double PHI0 = 0.3;

static void rot_phase(double *c, double *s, double cd, double sd)   /* (c, s) advanced by (cd, sd) */
{
    double c2 = *c * cd - *s * sd, s2 = *s * cd + *c * sd;
    *c = c2; *s = s2;
}

/* cos, sin of the half step d = Om h / 2 < 0.1 by series (no libm call per step). */
static void half_step(cone *k, double h)
{
    if (h == k->hh) return;
    double d = 0.5 * k->Om * h, d2 = d * d;
    k->ch = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    k->sh = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
    k->hh = h;
}

static cone cone_make(double alpha_deg, double f_hz)
{
    cone k;
    k.alpha = alpha_deg * PI_D / 180.0; k.Om = 2.0 * PI_D * f_hz; k.t = 0.0;
    k.sa2 = sin(k.alpha / 2); k.ca2 = cos(k.alpha / 2); k.sa = sin(k.alpha);
    k.c = cos(PHI0); k.s = sin(PHI0); k.hh = -1.0; k.ch = 1.0; k.sh = 0.0;
    double a = 130.0 * PI_D / 180.0, n = sqrt(14.0);
    k.q0 = rq_make(cos(a / 2), sin(a / 2) / n, 2 * sin(a / 2) / n, 3 * sin(a / 2) / n);
    return k;
}

static rq cone_truth(const cone *k)
{
    return rq_mul(k->q0, rq_make(k->ca2, 0.0, k->sa2 * k->c, k->sa2 * k->s));
}

static vsr_vec3 cone_rate(const cone *k)
{
    double s = k->sa2;
    return vsr_vec3_make((float)(-2.0 * k->Om * s * s), (float)(-k->Om * k->sa * k->s), (float)(k->Om * k->sa * k->c));
}

/* Advance by h and return the exact increment over the step. Re-synchronised
 * with sin/cos every 1000 steps against recurrence drift. */
static vsr_vec3 cone_step(cone *k, double h, long step)
{
    double s = k->sa2;
    half_step(k, h);
    double mc = k->c, ms = k->s;
    rot_phase(&mc, &ms, k->ch, k->sh);
    double amp = 2.0 * k->sa * k->sh;
    vsr_vec3 d = vsr_vec3_make((float)(-2.0 * k->Om * s * s * h), (float)(-amp * ms), (float)(amp * mc));
    k->c = mc; k->s = ms;
    rot_phase(&k->c, &k->s, k->ch, k->sh);
    k->t += h;
    if (step % 1000 == 999) { k->c = cos(k->Om * k->t + PHI0); k->s = sin(k->Om * k->t + PHI0); }
    return d;
}

static double eps_n(const cone *k, double h, int n)   /* docs/coning.md eps_N */
{
    double a2W = k->alpha * k->alpha * k->Om, x = k->Om * h;
    if (n == 1) return a2W * x * x / 12.0;
    if (n == 2) return a2W * x * x * x * x / 60.0;
    return a2W * x * x * x * x * x * x / 280.0;
}

typedef struct { double n, st, se, stt, ste; } lsq;
static void lsq_add(lsq *l, double t, double e) { l->n++; l->st += t; l->se += e; l->stt += t * t; l->ste += t * e; }
static double lsq_slope(const lsq *l) { return (l->n * l->ste - l->st * l->se) / (l->n * l->stt - l->st * l->st); }

#define N_CONE 100002L      /* ~100 s at 1 kHz, a multiple of 2 and 3 */
#define CHECK 600L

/* Delta-angle input, every method in one pass: EXACT's drift proves it is
 * the one-sample algorithm; CONING2/3 stay within the scaled targets; every
 * attitude stays unit; mid-interval gets of CONING3 stay on the truth. */
static void test_coning_dtheta(void)
{
    cone k = cone_make(1.0, 10.0123);
    const double h = 1e-3;
    vsr_att s[5];
    for (int m = 0; m < 5; m++) vsr_att_init(&s[m], rq_to_f(cone_truth(&k)), (vsr_att_method)m);
    lsq l[5];
    double maxdev = 0, mid_worst = 0;
    for (int m = 0; m < 5; m++) { lsq z = { 0, 0, 0, 0, 0 }; l[m] = z; }
    for (long n = 0; n < N_CONE; n++) {
        vsr_vec3 d = cone_step(&k, h, n);
        for (int m = 0; m < 5; m++) {
            vsr_att_add_dtheta(&s[m], d);
            double dev = norm_dev(vsr_att_get(&s[m]));
            if (dev > maxdev) maxdev = dev;
        }
        if ((n + 1) % CHECK == 0 || n + 1 == N_CONE) {
            rq tr = cone_truth(&k);
            for (int m = 0; m < 5; m++) lsq_add(&l[m], k.t, err_of(tr, vsr_att_get(&s[m])));
        }
        if (n + 1 > N_CONE - 12) {            /* the last few samples: CONING3 mid-interval too */
            double e = err_of(cone_truth(&k), vsr_att_get(&s[VSR_ATT_CONING3]));
            if (e > mid_worst) mid_worst = e;
        }
    }
    rq tr = cone_truth(&k);
    double T = k.t;
    double e1 = eps_n(&k, h, 1), e2 = eps_n(&k, h, 2);
    double slope_exact = lsq_slope(&l[VSR_ATT_EXACT]), slope_euler = lsq_slope(&l[VSR_ATT_EULER]);
    double err2 = err_of(tr, vsr_att_get(&s[VSR_ATT_CONING2]));
    double err3 = err_of(tr, vsr_att_get(&s[VSR_ATT_CONING3]));
    double errrk = err_of(tr, vsr_att_get(&s[VSR_ATT_RK4]));
    vt_measure("exact_drift_over_eps1", slope_exact / e1, "");
    vt_measure("euler_drift_over_eps1", slope_euler / e1, "");
    vt_measure("coning2_err_100s", err2, "rad");
    vt_measure("coning3_err_100s", err3, "rad");
    vt_measure("rk4_err_100s", errrk, "rad");
    vt_measure("coning_max_norm_dev", maxdev, "");
    VT_CHECK(slope_exact > 0.7 * e1 && slope_exact < 1.3 * e1);
    VT_CHECK(slope_euler > 0.7 * e1 && slope_euler < 1.3 * e1);   /* renormalised Euler is one-sample too */
    /* The 1000 s targets scaled to 100 s: algorithm 2 eps_2 T, float allowance 5e-7. */
    VT_LE(err2, 2.0 * e2 * T + 5e-7);
    VT_LE(errrk, 2.0 * e2 * T + 5e-7);      /* two-sample RK4 carries the two-sample coning term */
    VT_LE(err3, 2e-6);
    VT_LE(mid_worst, 2e-6);
    VT_LE(maxdev, 1e-6);
}

/* Rate input (MEMS): the cubic reconstruction reaches the coning-corrected
 * accuracy, the trapezoid is limited to about eps_1 whatever follows, and
 * vsr_att_get at every sample has no latency (the provisional interval). */
static void test_coning_rate(void)
{
    cone k = cone_make(1.0, 10.0123);
    const double h = 1e-3;
    const float dt = (float)h;
    vsr_att c2, c3, tr2;
    vsr_quat q0 = rq_to_f(cone_truth(&k));
    vsr_att_init(&c2, q0, VSR_ATT_CONING2);
    vsr_att_init(&c3, q0, VSR_ATT_CONING3);
    vsr_att_init_recon(&tr2, q0, VSR_ATT_CONING2, VSR_ATT_RECON_TRAPEZOID);
    lsq lt = { 0, 0, 0, 0, 0 };
    double worst_each = 0, worst_start = 0, maxdev = 0;
    for (long n = 0; n < N_CONE; n++) {
        (void)cone_step(&k, h, n);              /* sample n + 1 at t = (n + 1) h, over the h before it */
        vsr_vec3 w = cone_rate(&k);
        vsr_att_add_rate(&c2, w, dt);
        vsr_att_add_rate(&c3, w, dt);
        vsr_att_add_rate(&tr2, w, dt);
        double dev = norm_dev(vsr_att_get(&c2));
        if (dev > maxdev) maxdev = dev;
        if (n < 5000) {                          /* every sample early on: start-up, latency */
            double e = err_of(cone_truth(&k), vsr_att_get(&c2));
            if (n < 2 && e > worst_start) worst_start = e;   /* first interval still extrapolated */
            if (n >= 2 && e > worst_each) worst_each = e;
        }
        if ((n + 1) % CHECK == 0) lsq_add(&lt, k.t, err_of(cone_truth(&k), vsr_att_get(&tr2)));
    }
    rq tr = cone_truth(&k);
    double e1 = eps_n(&k, h, 1);
    double ec2 = err_of(tr, vsr_att_get(&c2)), ec3 = err_of(tr, vsr_att_get(&c3));
    double st = lsq_slope(&lt);
    vt_measure("rate_cubic_coning2_err_100s", ec2, "rad");
    vt_measure("rate_cubic_coning3_err_100s", ec3, "rad");
    vt_measure("rate_trapezoid_drift_over_eps1", st / e1, "");
    vt_measure("rate_cubic_worst_samples_1_2", worst_start, "rad");
    vt_measure("rate_cubic_worst_samples_3_5000", worst_each, "rad");
    /* bench: 9.6e-9 rad/s for the cubic + CONING2 (docs/coning.md: ~1e-8) */
    VT_LE(ec2, 2e-8 * k.t + 5e-7);
    VT_LE(ec3, 2e-8 * k.t + 5e-7);
    VT_CHECK(st > 0.7 * e1 && st < 1.3 * e1);   /* the trapezoid's limit, CONING2 after it */
    VT_LE(worst_start, 5e-5);                    /* ~ dw/dt h^2 / 2 at 69 rad/s^2 */
    VT_LE(worst_each, 5e-7);
    VT_LE(maxdev, 1e-6);
}

/* Jitter: dt uniform in 1 ms +- 20 %. Rate input and delta-angles with their
 * durations use the jitter-aware coning weights; plain add_dtheta (equal
 * durations assumed) drifts 30x more, which shows that the weights matter. */
static void test_jitter(void)
{
    cone k = cone_make(1.0, 10.0123);
    vt_rng r = vt_rng_make(42);
    vsr_quat q0 = rq_to_f(cone_truth(&k));
    vsr_att d2, d3, plain2, r2, r3;
    vsr_att_init(&d2, q0, VSR_ATT_CONING2);
    vsr_att_init(&d3, q0, VSR_ATT_CONING3);
    vsr_att_init(&plain2, q0, VSR_ATT_CONING2);
    vsr_att_init(&r2, q0, VSR_ATT_CONING2);
    vsr_att_init(&r3, q0, VSR_ATT_CONING3);
    for (long n = 0; n < N_CONE; n++) {
        float dt = (float)(1e-3 * (1.0 + 0.2 * vt_rng_uniform(&r, -1.0, 1.0)));
        vsr_vec3 d = cone_step(&k, (double)dt, n);
        vsr_att_add_dtheta_dt(&d2, d, dt);
        vsr_att_add_dtheta_dt(&d3, d, dt);
        vsr_att_add_dtheta(&plain2, d);
        vsr_vec3 w = cone_rate(&k);
        vsr_att_add_rate(&r2, w, dt);
        vsr_att_add_rate(&r3, w, dt);
    }
    rq tr = cone_truth(&k);
    double ed2 = err_of(tr, vsr_att_get(&d2)), ed3 = err_of(tr, vsr_att_get(&d3));
    double ep = err_of(tr, vsr_att_get(&plain2));
    double er2 = err_of(tr, vsr_att_get(&r2)), er3 = err_of(tr, vsr_att_get(&r3));
    vt_measure("jitter_dtheta_dt_coning2_err", ed2, "rad");
    vt_measure("jitter_dtheta_dt_coning3_err", ed3, "rad");
    vt_measure("jitter_dtheta_equal_assumed_coning2_err", ep, "rad");
    vt_measure("jitter_rate_coning2_err", er2, "rad");
    vt_measure("jitter_rate_coning3_err", er3, "rad");
    VT_LE(ed2, 1.5e-6);
    VT_LE(ed3, 1e-6);
    VT_CHECK(ep > 10.0 * ed2);
    VT_LE(er2, 3e-6);
    VT_LE(er3, 3e-6);
}

/* Constant 100 deg/s about a generic axis, 1e5 samples: rate input (EXACT,
 * cubic; compensated path) and delta-angles (lean path). Truth: the float
 * inputs as given, held constant. Targets scaled from 1e-4 at 1e6 samples. */
static void test_constant_rate(void)
{
    const long n = 100000;
    rv axis = { 0.36, -0.80, 0.48 };
    double an = rv_norm(axis), wr = 100.0 * PI_D / 180.0;
    vsr_vec3 w_b = vsr_vec3_make((float)(axis.x * wr / an), (float)(axis.y * wr / an), (float)(axis.z * wr / an));
    const float dt = 1e-3f;
    vsr_vec3 d_b = vsr_vec3_make(w_b.x * dt, w_b.y * dt, w_b.z * dt);
    rq q0 = rq_normalize(rq_make(0.3, -0.5, 0.7, 0.2));
    vsr_att sr, sd;
    vsr_att_init(&sr, rq_to_f(q0), VSR_ATT_EXACT);
    vsr_att_init(&sd, rq_to_f(q0), VSR_ATT_EXACT);
    double maxdev = 0;
    for (long i = 0; i < n; i++) {
        vsr_att_add_rate(&sr, w_b, dt);
        vsr_att_add_dtheta(&sd, d_b);
        if (i % 100 == 0) { double dv = norm_dev(vsr_att_get(&sr)); if (dv > maxdev) maxdev = dv; }
    }
    rq q0f = rq_normalize(rq_of(rq_to_f(q0)));
    rv wd = rv_of(w_b), dd = rv_of(d_b);
    double tr = (double)n * (double)dt;            /* every sample over its dt */
    rv phr = { wd.x * tr, wd.y * tr, wd.z * tr }, phd = { dd.x * n, dd.y * n, dd.z * n };
    double er = err_of(rq_mul(q0f, rv_to_quat(phr)), vsr_att_get(&sr));
    double ed = err_of(rq_mul(q0f, rv_to_quat(phd)), vsr_att_get(&sd));
    vt_measure("constant_rate_rate_input_err_1e5", er, "rad");
    vt_measure("constant_rate_dtheta_input_err_1e5", ed, "rad");
    VT_LE(er, 1e-5);
    VT_LE(ed, 1e-5);
    VT_LE(maxdev, 1e-6);
}

/* One RK4 step in double over [t, t + T] of dq/dt = ½ q (x) (0, a + b t). */
static rq rk4_step_linear(rq q, rv a, rv b, double t, double T)
{
    rq k[4];
    double ts[4] = { t, t + T / 2, t + T / 2, t + T }, cs[4] = { 0, 0.5, 0.5, 1 };
    for (int j = 0; j < 4; j++) {
        rq qj = q;
        if (j) { qj.w += cs[j] * T * k[j - 1].w; qj.x += cs[j] * T * k[j - 1].x; qj.y += cs[j] * T * k[j - 1].y; qj.z += cs[j] * T * k[j - 1].z; }
        rq w = { 0, a.x + b.x * ts[j], a.y + b.y * ts[j], a.z + b.z * ts[j] };
        k[j] = rq_scale(rq_mul(qj, w), 0.5);
    }
    q.w += T / 6 * (k[0].w + 2 * k[1].w + 2 * k[2].w + k[3].w);
    q.x += T / 6 * (k[0].x + 2 * k[1].x + 2 * k[2].x + k[3].x);
    q.y += T / 6 * (k[0].y + 2 * k[1].y + 2 * k[2].y + k[3].y);
    q.z += T / 6 * (k[0].z + 2 * k[1].z + 2 * k[2].z + k[3].z);
    return q;
}

#define PRE_ROLL 1e-6

/* Orders: rate linear in time (non-commuting), error at T = 2 s against a
 * fine double RK4, step halved. EULER (rectangle) is first order; RK4 on the
 * linear interpolation is exact for the rate, so its error falls as h^4. */
static rq ref_linear(rq q, rv a, rv b, double T)
{
    const int steps = 1000;                  /* error ~(|w| h)^4 ~ 1e-10, far below the measured ones */
    double h = (T + PRE_ROLL) / steps;
    for (int i = 0; i < steps; i++) q = rk4_step_linear(q, a, b, i * h - PRE_ROLL, h);
    return rq_normalize(q);
}

/* The library is started 1 us before t = 0 with the sample at t = 0 (its
 * rate is held over that microsecond, as before any first sample), so that
 * the rate is known at the start of the first step; the reference starts
 * there too. */
static double run_linear(vsr_att_method m, rq q0, rv a, rv b, double T, int steps)
{
    vsr_att s;
    vsr_att_init(&s, rq_to_f(q0), m);
    vsr_att_add_rate(&s, vsr_vec3_make((float)a.x, (float)a.y, (float)a.z), (float)PRE_ROLL);
    double h = T / steps;
    for (int i = 1; i <= steps; i++) {
        double t = i * h;
        vsr_vec3 w = vsr_vec3_make((float)(a.x + b.x * t), (float)(a.y + b.y * t), (float)(a.z + b.z * t));
        vsr_att_add_rate(&s, w, (float)h);
    }
    return err_of(ref_linear(q0, a, b, T), vsr_att_get(&s));   /* PRE_ROLL's effect: ~|b| 1e-12 */
}

static void test_orders(void)
{
    rq q0 = rq_normalize(rq_make(0.9, 0.1, -0.3, 0.3));
    rv a = { 1.5, -1.0, 0.6 }, b = { -1.2, 1.6, 1.2 };
    const double T = 2.0;
    double eu1 = run_linear(VSR_ATT_EULER, q0, a, b, T, 100), eu2 = run_linear(VSR_ATT_EULER, q0, a, b, T, 200);
    double rk1 = run_linear(VSR_ATT_RK4, q0, a, b, T, 10), rk2 = run_linear(VSR_ATT_RK4, q0, a, b, T, 20);
    double ex1 = run_linear(VSR_ATT_EXACT, q0, a, b, T, 100), ex2 = run_linear(VSR_ATT_EXACT, q0, a, b, T, 200);
    vt_measure("euler_order_ratio", eu1 / eu2, "");
    vt_measure("rk4_order_ratio", rk1 / rk2, "");
    vt_measure("exact_cubic_order_ratio", ex1 / ex2, "");
    VT_CHECK(eu1 / eu2 > 1.7 && eu1 / eu2 < 2.3);        /* h^1 */
    VT_CHECK(rk1 / rk2 > 12.0 && rk1 / rk2 < 20.0);      /* h^4 */
    VT_CHECK(ex1 / ex2 > 3.4 && ex1 / ex2 < 4.6);        /* one-sample: h^2 (non-commutativity) */
}

/* Equal component by component (0 == -0). */
static bool same_quat(vsr_quat a, vsr_quat b) { return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z; }

/* Q(phi) - 1 against double over 1e-8 .. 3 rad: both parts to a few eps
 * relative (the point: cos - 1 keeps its precision); 0 -> 0; non-finite -> 0. */
static void test_expm1(void)
{
    vt_rng r = vt_rng_make(5);
    double worst_w = 0, worst_v = 0;
    for (int i = 0; i < 4000; i++) {
        double mag = pow(10.0, vt_rng_uniform(&r, -8.0, 0.5));
        vsr_vec3 u = draw_unit_vec3(&r);
        vsr_vec3 phi = vsr_vec3_make((float)(u.x * mag), (float)(u.y * mag), (float)(u.z * mag));
        rv p = rv_of(phi);
        double n = rv_norm(p);
        double cm1 = -2.0 * sin(n / 4) * sin(n / 4), f = sin(n / 2) / n;
        vsr_quat e = vsr_rotvec_expm1(phi);
        double ew = fabs((double)e.w - cm1) / fabs(cm1);
        double ev = sqrt(pow((double)e.x - f * p.x, 2) + pow((double)e.y - f * p.y, 2) + pow((double)e.z - f * p.z, 2)) / (f * n);
        if (ew > worst_w) worst_w = ew;
        if (ev > worst_v) worst_v = ev;
    }
    vt_measure("expm1_w_rel_err", worst_w / EPS, "eps");
    vt_measure("expm1_v_rel_err", worst_v / EPS, "eps");
    VT_LE(worst_w / EPS, 8);
    VT_LE(worst_v / EPS, 4);
    /* beyond pi (a CONING2/3 vector reaches about 8 rad): the rounding of
     * |phi| dominates, an absolute error within |phi| eps (att.h) */
    double worst_far = 0;
    for (int i = 0; i < 4000; i++) {
        double mag = vt_rng_uniform(&r, PI_D, 8.0);
        vsr_vec3 u = draw_unit_vec3(&r);
        vsr_vec3 phi = vsr_vec3_make((float)(u.x * mag), (float)(u.y * mag), (float)(u.z * mag));
        rv p = rv_of(phi);
        double n = rv_norm(p), f = sin(n / 2) / n;
        vsr_quat e = vsr_rotvec_expm1(phi);
        double err = fmax(fmax(fabs(e.w - (cos(n / 2) - 1)), fabs(e.x - f * p.x)), fmax(fabs(e.y - f * p.y), fabs(e.z - f * p.z)));
        if (err / (n * EPS) > worst_far) worst_far = err / (n * EPS);
    }
    vt_measure("expm1_beyond_pi_abs_err", worst_far, "|phi| eps (pi to 8 rad)");
    VT_LE(worst_far, 1);
    vsr_quat z = vsr_rotvec_expm1(vsr_vec3_make(0, 0, 0));
    VT_CHECK(z.w == 0.0f && z.x == 0.0f && z.y == 0.0f && z.z == 0.0f);
    vsr_quat nn = vsr_rotvec_expm1(vsr_vec3_make(NAN, 0, 0)), ni = vsr_rotvec_expm1(vsr_vec3_make(INFINITY, 1, 0));
    vsr_quat big = vsr_rotvec_expm1(vsr_vec3_make(1e30f, 1e30f, 0));
    VT_CHECK(same_quat(nn, vsr_quat_make(0, 0, 0, 0)) && same_quat(ni, vsr_quat_make(0, 0, 0, 0)) &&
             same_quat(big, vsr_quat_make(0, 0, 0, 0)));
}

/* vsr_att_get between whole intervals: CONING2 after one sample returns
 * q0 (x) Q(d1); CONING3 after two q0 (x) Q(d1 + d2 + (2/3) d1 x d2); after a
 * whole interval, the committed attitude; RK4 likewise. */
static void test_mid_interval(void)
{
    rq q0 = rq_normalize(rq_make(0.2, 0.7, -0.4, 0.5));
    vsr_vec3 d1 = vsr_vec3_make(0.01f, -0.02f, 0.005f), d2 = vsr_vec3_make(-0.004f, 0.015f, 0.02f);
    rv a = rv_of(d1), b = rv_of(d2);
    rv cr = { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
    rv two = { a.x + b.x + 2.0 / 3.0 * cr.x, a.y + b.y + 2.0 / 3.0 * cr.y, a.z + b.z + 2.0 / 3.0 * cr.z };
    vsr_att s2, s3, rk;
    vsr_att_init(&s2, rq_to_f(q0), VSR_ATT_CONING2);
    vsr_att_init(&s3, rq_to_f(q0), VSR_ATT_CONING3);
    vsr_att_init(&rk, rq_to_f(q0), VSR_ATT_RK4);
    vsr_att_add_dtheta(&s2, d1);
    vsr_att_add_dtheta(&s3, d1);
    vsr_att_add_dtheta(&rk, d1);
    VT_LE(err_of(rq_mul(q0, rv_to_quat(a)), vsr_att_get(&s2)), 3e-7);
    VT_LE(err_of(rq_mul(q0, rv_to_quat(a)), vsr_att_get(&s3)), 3e-7);
    VT_LE(err_of(rq_mul(q0, rv_to_quat(a)), vsr_att_get(&rk)), 3e-7);
    vsr_att_add_dtheta(&s2, d2);
    vsr_att_add_dtheta(&s3, d2);
    VT_LE(err_of(rq_mul(q0, rv_to_quat(two)), vsr_att_get(&s2)), 3e-7);   /* committed */
    VT_LE(err_of(rq_mul(q0, rv_to_quat(two)), vsr_att_get(&s3)), 3e-7);   /* provisional */
    VT_LE(norm_dev(vsr_att_get(&s3)), 3e-7);
    /* an untouched state returns q0 */
    vsr_att z;
    vsr_att_init(&z, rq_to_f(q0), VSR_ATT_CONING3);
    VT_LE(err_of(q0, vsr_att_get(&z)), 1e-7);
}

/* Bad samples are ignored and counted; the state never becomes NaN. */

static void test_bad_inputs(void)
{
    for (int m = 0; m < 5; m++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_make(0.5f, 0.5f, 0.5f, 0.5f), (vsr_att_method)m);
        vsr_att_add_dtheta(&s, vsr_vec3_make(1e-3f, 2e-3f, -1e-3f));
        vsr_quat before = vsr_att_get(&s);
        uint32_t acc = vsr_att_accepted(&s);
        const float bad[] = { NAN, INFINITY, -INFINITY, 1e30f };
        uint32_t expect = 0;
        for (int i = 0; i < 4; i++)
            for (int c = 0; c < 3; c++) {
                float v[3] = { 1e-3f, 1e-3f, 1e-3f };
                v[c] = bad[i];
                vsr_att_add_dtheta(&s, vsr_vec3_make(v[0], v[1], v[2]));
                vsr_att_add_dtheta_dt(&s, vsr_vec3_make(v[0], v[1], v[2]), 1e-3f);
                expect += 2;
            }
        vsr_att_add_dtheta(&s, vsr_vec3_make(3.2f, 0.0f, 0.0f));      /* > VSR_ATT_MAX_STEP */
        vsr_att_add_dtheta_dt(&s, vsr_vec3_make(1e-3f, 0, 0), 0.0f);  /* dt <= 0 */
        vsr_att_add_dtheta_dt(&s, vsr_vec3_make(1e-3f, 0, 0), NAN);
        expect += 3;
        VT_CHECK(vsr_att_rejected(&s) == expect);
        VT_CHECK(vsr_att_accepted(&s) == acc);
        VT_CHECK(same_quat(vsr_att_get(&s), before));
        /* rate input: bad rates and bad dt */
        vsr_att r;
        vsr_att_init(&r, vsr_quat_identity(), (vsr_att_method)m);
        vsr_att_add_rate(&r, vsr_vec3_make(0.1f, 0.2f, 0.3f), 1e-3f);
        vsr_att_add_rate(&r, vsr_vec3_make(0.1f, 0.2f, 0.3f), 1e-3f);
        before = vsr_att_get(&r);
        vsr_att_add_rate(&r, vsr_vec3_make(NAN, 0, 0), 1e-3f);
        vsr_att_add_rate(&r, vsr_vec3_make(0, INFINITY, 0), 1e-3f);
        vsr_att_add_rate(&r, vsr_vec3_make(0, 0, 1e30f), 1e-3f);
        vsr_att_add_rate(&r, vsr_vec3_make(0.1f, 0, 0), 0.0f);
        vsr_att_add_rate(&r, vsr_vec3_make(0.1f, 0, 0), -1e-3f);
        vsr_att_add_rate(&r, vsr_vec3_make(0.1f, 0, 0), NAN);
        vsr_att_add_rate(&r, vsr_vec3_make(0.1f, 0, 0), INFINITY);
        vsr_att_add_rate(&r, vsr_vec3_make(4000.0f, 0, 0), 1e-3f);    /* 4 rad in one sample */
        VT_CHECK(vsr_att_rejected(&r) == 8);
        VT_CHECK(same_quat(vsr_att_get(&r), before));
        /* a random stream: garbage mixed with good samples, never NaN, always unit */
        vt_rng g = vt_rng_make(99 + (unsigned long long)m);
        bool ok = true;
        for (int i = 0; i < 3000; i++) {
            union { uint32_t u; float f; } x, y, z, t;
            x.u = (uint32_t)vt_rng_u64(&g); y.u = (uint32_t)vt_rng_u64(&g); z.u = (uint32_t)vt_rng_u64(&g); t.u = (uint32_t)vt_rng_u64(&g);
            int kind = (int)(vt_rng_u64(&g) % 7u);
            if (kind == 0) vsr_att_add_dtheta(&r, vsr_vec3_make(x.f, y.f, z.f));
            else if (kind == 1) vsr_att_add_rate(&r, vsr_vec3_make(x.f, y.f, z.f), t.f);
            else if (kind == 2) vsr_att_add_rate(&r, draw_vec3(&g, 3.0), (float)vt_rng_uniform(&g, 1e-4, 2e-2));
            else if (kind == 3) vsr_att_add_dtheta(&r, draw_vec3(&g, 0.5));
            else if (kind == 4) vsr_att_add_dtheta_dt(&r, vsr_vec3_make(x.f, y.f, z.f), t.f);
            else if (kind == 5)   /* extreme rates over subnormal dt: valid increments, wild neighbours */
                vsr_att_add_rate(&r, vsr_vec3_make((float)vt_rng_uniform(&g, -3e38, 3e38), (float)vt_rng_uniform(&g, -3e38, 3e38), x.f),
                                 (float)vt_rng_uniform(&g, 0.0, 1e-38));
            else vsr_att_add_dtheta_dt(&r, draw_vec3(&g, 1.0), (float)vt_rng_uniform(&g, 0.0, 1e-3));
            vsr_quat q = vsr_att_get(&r);
            if (!vsr_quat_is_finite(q) || norm_dev(q) > 1e-5) ok = false;
        }
        VT_CHECK(ok);
    }
}

/* Init: q0 normalised; zero or non-finite q0 -> identity, flagged; an
 * unknown method behaves as EXACT. */
static void test_init(void)
{
    vsr_att s;
    vsr_att_init(&s, vsr_quat_make(3.0f, 0.0f, 4.0f, 0.0f), VSR_ATT_CONING2);
    vsr_quat q = vsr_att_get(&s);
    VT_NEAR(q.w, 0.6, 1e-7);
    VT_NEAR(q.y, 0.8, 1e-7);
    VT_CHECK(vsr_att_q0_valid(&s));
    vsr_att_init(&s, vsr_quat_make(0, 0, 0, 0), VSR_ATT_CONING2);
    VT_CHECK(same_quat(vsr_att_get(&s), vsr_quat_identity()) && !vsr_att_q0_valid(&s));
    vsr_att_init(&s, vsr_quat_make(NAN, 0, 0, 1), VSR_ATT_EXACT);
    VT_CHECK(same_quat(vsr_att_get(&s), vsr_quat_identity()) && !vsr_att_q0_valid(&s));
    vsr_att_init(&s, vsr_quat_make(1e-30f, 0, 0, 1e-30f), VSR_ATT_EXACT);   /* tiny is fine */
    VT_NEAR(vsr_att_get(&s).w, 0.70710678, 1e-7);
    vsr_att u, e;
    vsr_att_init(&u, vsr_quat_identity(), (vsr_att_method)99);
    vsr_att_init(&e, vsr_quat_identity(), VSR_ATT_EXACT);
    vsr_att_add_dtheta(&u, vsr_vec3_make(0.1f, 0.2f, 0.3f));
    vsr_att_add_dtheta(&e, vsr_vec3_make(0.1f, 0.2f, 0.3f));
    VT_CHECK(same_quat(vsr_att_get(&u), vsr_att_get(&e)));
}

/* Gaps and mixed input: a constant rate through a 10-sample gap is still
 * exact; rate samples followed by delta-angles continue seamlessly. */
static void test_gap_and_mixed(void)
{
    vsr_vec3 w = vsr_vec3_make(0.3f, -0.2f, 0.5f);
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_CONING3);
    double t = 0;
    for (int i = 0; i < 50; i++) {
        float dt = (i == 20) ? 1e-2f : 1e-3f;
        vsr_att_add_rate(&s, w, dt);
        t += (double)dt;
    }
    rv wd = rv_of(w);
    rv ph = { wd.x * t, wd.y * t, wd.z * t };
    VT_LE(err_of(rv_to_quat(ph), vsr_att_get(&s)), 2e-7);
    for (int i = 0; i < 30; i++) vsr_att_add_dtheta(&s, vsr_vec3_make(w.x * 1e-3f, w.y * 1e-3f, w.z * 1e-3f));
    t += 30e-3;
    rv ph2 = { wd.x * t, wd.y * t, wd.z * t };
    VT_LE(err_of(rv_to_quat(ph2), vsr_att_get(&s)), 3e-7);
}

/* vsr_quat_deriv = ½ u (x) (0, w_b) equals d/dt [u (x) Q(w_b t)] at t = 0
 * (central difference in double): the body-rate convention of seed 4.4. */
static void test_deriv(void)
{
    vt_rng r = vt_rng_make(3);
    double worst = 0;
    for (int i = 0; i < 200; i++) {
        vsr_quat u = draw_unit_quat(&r);
        vsr_vec3 w = draw_vec3(&r, 5.0);
        rq ud = rq_of(u);
        rv wd = rv_of(w);
        const double h = 1e-5;
        rv wp = { wd.x * h, wd.y * h, wd.z * h }, wm = { -wd.x * h, -wd.y * h, -wd.z * h };
        rq p = rq_mul(ud, rv_to_quat(wp)), m = rq_mul(ud, rv_to_quat(wm));
        rq fd = { (p.w - m.w) / (2 * h), (p.x - m.x) / (2 * h), (p.y - m.y) / (2 * h), (p.z - m.z) / (2 * h) };
        vsr_quat d = vsr_quat_deriv(u, w);
        double e = sqrt(pow(d.w - fd.w, 2) + pow(d.x - fd.x, 2) + pow(d.y - fd.y, 2) + pow(d.z - fd.z, 2)) / (rv_norm(wd) * 0.5);
        if (e > worst) worst = e;
    }
    vt_measure("deriv_vs_fd_rel", worst, "");
    VT_LE(worst, 1e-6);
    /* not the nav-frame form ½ (0, w) u */
    vsr_quat u = vsr_quat_normalize(vsr_quat_make(0.4f, 0.3f, -0.8f, 0.2f));
    vsr_vec3 w = vsr_vec3_make(1, 2, 3);
    vsr_quat left = vsr_quat_scale(vsr_quat_mul(vsr_quat_from_vec3(w), u), 0.5f), d = vsr_quat_deriv(u, w);
    VT_CHECK(fabsf(left.x - d.x) + fabsf(left.y - d.y) + fabsf(left.z - d.z) > 0.1f);
}

/* Fuzz finding F7: updates near VSR_ATT_MAX_STEP kept |q| - 1 at a few 1e-6
 * (RK4 over unequal intervals reached |q| = 44.7 before renormalising).
 * Every method, every input kind, steps of 2.9 rad over intervals that
 * alternate 0.085 s and 0.65 s: unit to the documented 4e-7. */
static void test_large_steps(void)
{
    static const float dts[2] = { 0x1.5b61bap-4f, 0x1.4e3fbcp-1f };
    double worst = 0;
    for (int m = VSR_ATT_EULER; m <= VSR_ATT_CONING3; m++)
        for (int kind = 0; kind < 3; kind++) {
            vsr_att s;
            vsr_att_init(&s, vsr_quat_make(0x1.f0154ap-1f, 0.0f, 0.0f, 0.3f), (vsr_att_method)m);
            vt_rng r = vt_rng_make(70u + (unsigned)(3 * m + kind));
            for (int k = 0; k < 200; k++) {
                float dt = dts[k & 1];
                vsr_vec3 v = vsr_vec3_scale(vsr_vec3_make((float)vt_rng_uniform(&r, -1, 1), (float)vt_rng_uniform(&r, -1, 1),
                                                          (float)vt_rng_uniform(&r, -1, 1)), 1.6f);
                if (kind == 0) vsr_att_add_dtheta(&s, v);
                else if (kind == 1) vsr_att_add_dtheta_dt(&s, v, dt);
                else vsr_att_add_rate(&s, vsr_vec3_scale(v, 1.0f / dt), dt);
                double e = norm_dev(vsr_att_get(&s));
                if (e > worst) worst = e;
            }
            VT_CHECK(vsr_att_rejected(&s) == 0u);
        }
    /* The reproducer of docs/fuzz-findings.md. */
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_RK4);
    vsr_att_add_dtheta_dt(&s, vsr_vec3_make(0x1.0dbf48p+1f, 0x1.49c77ap+0f, 0.0f), 0x1.43bf72p-1f);
    vsr_att_add_dtheta_dt(&s, vsr_vec3_make(-0x1.a36e2ep-13f, 0x1.0dbf48p+1f, 0x1.0dbf48p+1f), 0x1.af9874p-4f);
    double e = norm_dev(vsr_att_get(&s));
    if (e > worst) worst = e;
    vt_measure("large_step_unit_err", worst, "abs");
    VT_LE(worst, 4e-7);
}

/* ---- corners found unchecked by mutation testing (make mutate) ----------- */

/* One fixed axis (no coning: the methods differ only in grouping). */
static const rv AXIS = { 0.48, 0.6, -0.64 };
static vsr_vec3 on_axis(double a) { return vsr_vec3_make((float)(AXIS.x * a), (float)(AXIS.y * a), (float)(AXIS.z * a)); }
static rq about_axis(double angle) { rv a = { AXIS.x * angle, AXIS.y * angle, AXIS.z * angle }; return rv_to_quat(a); }

/* w(t) of degree 1, 2 or 3 and its integral from 0. */
static double poly_rate(int deg, double t)
{
    return deg == 1 ? 1.0 + 20.0 * t : deg == 2 ? 1.0 + 20.0 * t - 200.0 * t * t : 2.0 + 2000.0 * pow(t - 0.3, 3);
}
static double poly_angle(int deg, double t)
{
    return deg == 1 ? t + 10.0 * t * t : deg == 2 ? t + 10.0 * t * t - 200.0 / 3.0 * t * t * t
                    : 2.0 * t + 500.0 * (pow(t - 0.3, 4) - pow(0.3, 4));
}

/* Integral over [a, b] of (t - n1)(t - n2)(t - n3) (Simpson: exact for a cubic). */
static double defect(double a, double b, double n1, double n2, double n3)
{
    double m = 0.5 * (a + b);
    double fa = (a - n1) * (a - n2) * (a - n3), fm = (m - n1) * (m - n2) * (m - n3), fb = (b - n1) * (b - n2) * (b - n3);
    return (b - a) / 6.0 * (fa + 4.0 * fm + fb);
}

/* The angle the documented reconstruction gives for the degree-3 rate: the
 * integral, less 2000 (its cubic coefficient) times the defects of the
 * quadratics it uses, through samples 1-3 over [t0, t1] and [t1, t2], and
 * through the last three over the provisional last interval (the final
 * intervals between use the cubic through their four neighbours: exact). */
static double cubic_recon_angle(const double *t, int k)
{
    double d = defect(t[0], t[1], t[1], t[2], t[3]) + defect(t[1], t[2], t[1], t[2], t[3]) +
               defect(t[k - 1], t[k], t[k - 2], t[k - 1], t[k]);
    return poly_angle(3, t[k]) - 2000.0 * d;
}

/* Rate samples of w(t) on one axis at spacings from `pattern` (0: 4 ms +- 40 %;
 * 1: 2^-8 s and 2^-5 s alternating, neighbour ratios exactly 8 and 1/8;
 * 2: 4 ms with one 40 ms gap, ratio 10; 3: 10 ms +- 30 %), n of them (at
 * most 60); the worst error of vsr_att_get from sample `from` on, against
 * the integral (degree 1, 2) or the reconstruction's own (degree 3). */
static double poly_run(vsr_att_method m, int deg, int pattern, int n, int from)
{
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), m);
    vt_rng r = vt_rng_make(123);
    double t[61] = { 0 }, worst = 0;
    for (int k = 1; k <= n; k++) {
        float dt = pattern == 0 ? (float)(4e-3 * (1.0 + 0.4 * vt_rng_uniform(&r, -1.0, 1.0)))
                 : pattern == 1 ? ((k & 1) ? 0x1p-8f : 0x1p-5f)
                 : pattern == 2 ? (k == 10 ? 40e-3f : 4e-3f) : (float)(10e-3 * (1.0 + 0.3 * vt_rng_uniform(&r, -1.0, 1.0)));
        t[k] = t[k - 1] + (double)dt;
        vsr_att_add_rate(&s, on_axis(poly_rate(deg, t[k])), dt);
        if (k < from) continue;
        double want = deg == 3 ? cubic_recon_angle(t, k) : poly_angle(deg, t[k]);
        double e = err_of(about_axis(want), vsr_att_get(&s));
        if (e > worst) worst = e;
    }
    return worst;
}

/* RECON_CUBIC on one axis: a rate linear in time is integrated exactly from
 * the second sample on (the first interval on the line through samples 1
 * and 2), a quadratic one from the third (every interval, final or
 * provisional, on the quadratic or cubic through its neighbours), for any
 * spacing with neighbour ratios within 8 (exactly 8 too) and, linear, across
 * a gap beyond it; a cubic one under jitter exactly as documented (the
 * cubic on the final intervals, quadratics at the start and the end). */
static void test_rate_polynomials(void)
{
    double worst = 0;
    static const vsr_att_method ms[3] = { VSR_ATT_EXACT, VSR_ATT_CONING2, VSR_ATT_CONING3 };
    for (int i = 0; i < 3; i++) {
        double e[5] = { poly_run(ms[i], 1, 0, 60, 2), poly_run(ms[i], 2, 0, 60, 3), poly_run(ms[i], 2, 1, 20, 3),
                        poly_run(ms[i], 1, 2, 30, 2), poly_run(ms[i], 3, 3, 60, 3) };
        for (int j = 0; j < 5; j++) if (e[j] > worst) worst = e[j];
    }
    vt_measure("rate_polynomial_worst", worst, "rad");
    VT_LE(worst, 3e-7);
}

/* The documented uniform-spacing increments of RECON_CUBIC over [t[j-1], t[j]]
 * after samples w[1..k] (h = 1), each replaced by the closing sample's own
 * w[j] h when it exceeds VSR_ATT_MAX_STEP: final cubic h/24 (-1, 13, 13, -1),
 * at the start the quadratics h/12 (23, -16, 5) and h/12 (5, 8, -1), the
 * provisional h/12 (-1, 8, 5), (w1 + w2) / 2 and the line (3 w1 - w2) / 2. */
static double capped(double mean, double own, double h)
{
    return fabs(mean * h) <= (double)VSR_ATT_MAX_STEP ? mean * h : own * h;
}
static double cubic_angle(const double *w, int k, double h)
{
    if (k == 1) return w[1] * h;
    if (k == 2) return capped((3 * w[1] - w[2]) / 2, w[1], h) + capped((w[1] + w[2]) / 2, w[2], h);
    double a = capped((23 * w[1] - 16 * w[2] + 5 * w[3]) / 12, w[1], h) + capped((5 * w[1] + 8 * w[2] - w[3]) / 12, w[2], h);
    for (int j = 3; j < k; j++) a += capped((-w[j - 2] + 13 * w[j - 1] + 13 * w[j] - w[j + 1]) / 24, w[j], h);
    return a + capped((-w[k - 2] + 8 * w[k - 1] + 5 * w[k]) / 12, w[k], h);
}

/* Rates that jump by orders of magnitude (one axis, 1 ms): an increment the
 * reconstruction overshoots beyond VSR_ATT_MAX_STEP is the closing sample's
 * own w h instead, in every interval kind, final or provisional. */
static void test_increment_cap(void)
{
    const double h = 1e-3;
    vt_rng r = vt_rng_make(321);
    double worst = 0;
    int caps = 0;
    for (int run = 0; run < 20; run++) {
        double w[41];
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_EXACT);
        for (int k = 1; k <= 40; k++) {
            uint64_t x = vt_rng_u64(&r);
            double spike = vt_rng_uniform(&r, 2500.0, 3100.0);
            w[k] = (x % 3u) == 0 ? ((x & 8u) ? spike : -spike) : vt_rng_uniform(&r, -50.0, 50.0);
            w[k] = (double)(float)w[k];
            vsr_att_add_rate(&s, on_axis(w[k]), (float)h);
            double e = err_of(about_axis(cubic_angle(w, k, h)), vsr_att_get(&s));
            if (e > worst) worst = e;
        }
        if (fabs(w[1] * 23 - 16 * w[2] + 5 * w[3]) / 12 * h > 3.2) caps++;
    }
    vt_measure("increment_cap_worst", worst, "rad");
    VT_LE(worst, 2e-5);
    VT_CHECK(caps > 0);
}

/* The angle one step of a turns by: a, but 2 atan(a / 2) for EULER (q + ½ q a, renormalised). */
static double step_angle(int m, double a) { return m == VSR_ATT_EULER ? 2.0 * atan(0.5 * a) : a; }

/* Switching input kinds (att.h): rate samples, then delta-angles, then rates
 * again, on one axis so that the truth is the sum: the pending rate
 * intervals are committed once when delta-angles start (every method, both
 * reconstructions), a delta-angle held open by RK4 is committed when rates
 * start, and the first rate sample after delta-angles integrates back with
 * its own rate (the history restarted). */
static void test_mixed_inputs(void)
{
    double worst = 0;
    for (int m = VSR_ATT_EULER; m <= VSR_ATT_CONING3; m++)
        for (int rc = 0; rc < 2; rc++) {
            vsr_att s;
            vsr_att_init_recon(&s, vsr_quat_identity(), (vsr_att_method)m, rc ? VSR_ATT_RECON_TRAPEZOID : VSR_ATT_RECON_CUBIC);
            const float dt = 1e-3f;
            double angle = 0;
            for (int n = 1; n <= 5; n++) {                  /* rates, then delta-angles, several times */
                for (int k = 0; k < n; k++) { vsr_att_add_rate(&s, on_axis(2.0 * n), dt); angle += step_angle(m, 2.0 * n * (double)dt); }
                double e = err_of(about_axis(angle), vsr_att_get(&s));
                if (e > worst) worst = e;
                for (int k = 0; k < 7 - n; k++) { vsr_att_add_dtheta(&s, on_axis(0.01 * n)); angle += step_angle(m, (double)(float)(0.01 * n)); }
                if ((7 - n) % 6 == 0 || m != VSR_ATT_RK4) {   /* RK4 holds an odd delta-angle open */
                    e = err_of(about_axis(angle), vsr_att_get(&s));
                    if (e > worst) worst = e;
                }
            }
            vsr_att_add_rate(&s, on_axis(3.0), dt);
            angle += step_angle(m, 3.0 * (double)dt);
            double e = err_of(about_axis(angle), vsr_att_get(&s));
            if (e > worst) worst = e;
        }
    vt_measure("mixed_inputs_worst", worst, "rad");
    VT_LE(worst, 1e-6);
}


/* Every accepted sample is counted, on each entry point (the CONING2
 * delta-angle hot path included); none rejected. */
static void test_accepted_counted(void)
{
    for (int m = VSR_ATT_EULER; m <= VSR_ATT_CONING3; m++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), (vsr_att_method)m);
        for (int k = 0; k < 3; k++) vsr_att_add_dtheta(&s, on_axis(1e-3));
        for (int k = 0; k < 2; k++) vsr_att_add_dtheta_dt(&s, on_axis(1e-3), 1e-3f);
        for (int k = 0; k < 2; k++) vsr_att_add_rate(&s, on_axis(1.0), 1e-3f);
        vsr_att_add_dtheta(&s, on_axis(1e-3));
        VT_CHECK(vsr_att_accepted(&s) == 8u && vsr_att_rejected(&s) == 0u);
    }
}

/* The limits themselves are accepted (att.h: "above VSR_ATT_MAX_STEP" is
 * refused): |dtheta| and |omega| dt of exactly VSR_ATT_MAX_STEP on every
 * entry point (the CONING2 hot path too), dt = FLT_MAX. RK4 keeps a previous
 * rate whose increment over the new dt is exactly the limit. */
static void test_step_limits(void)
{
    vsr_vec3 mx = vsr_vec3_make(VSR_ATT_MAX_STEP, 0.0f, 0.0f), zero = vsr_vec3_make(0.0f, 0.0f, 0.0f);
    for (int m = VSR_ATT_EULER; m <= VSR_ATT_CONING3; m++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), (vsr_att_method)m);
        vsr_att_add_dtheta(&s, mx);
        vsr_att_add_dtheta(&s, mx);
        vsr_att_add_dtheta_dt(&s, mx, 1e-3f);
        vsr_att_add_dtheta_dt(&s, zero, FLT_MAX);
        vsr_att_add_rate(&s, mx, 1.0f);
        vsr_att_add_rate(&s, zero, FLT_MAX);
        VT_CHECK(vsr_att_accepted(&s) == 6u && vsr_att_rejected(&s) == 0u);
    }
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_RK4);
    vsr_att_add_rate(&s, mx, 1.0f);                       /* pi over its 1 s */
    vsr_quat q1 = vsr_att_get(&s);
    vsr_att_add_rate(&s, zero, 1.0f);                     /* linear from pi rad/s to 0: about pi / 2 more */
    VT_NEAR(vsr_quat_angle_between(q1, vsr_att_get(&s)), 0.5 * PI_D, 0.05);   /* RK4 over a pi step: ~1 % */
}

/* The compensated delta-angle path at large constant increments on one
 * axis: 0.25 rad (EXACT: the series goes up to 0.3 rad) and pairs of 0.12
 * rad (CONING2, 0.24), on the truth; and 1e4 increments of 0.29 rad keep the
 * rounding of the increment from adding up (2900 rad turned). */
static void test_dtheta_dt_large(void)
{
    double worst = 0;
    for (int i = 0; i < 2; i++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), i ? VSR_ATT_CONING2 : VSR_ATT_EXACT);
        vsr_vec3 d = on_axis(i ? 0.12 : 0.25);
        for (int k = 1; k <= 100; k++) {
            vsr_att_add_dtheta_dt(&s, d, 1e-3f);
            if (i && (k & 1)) continue;
            rv dd = rv_of(d), a = { dd.x * k, dd.y * k, dd.z * k };
            double e = err_of(rv_to_quat(a), vsr_att_get(&s));
            if (e > worst) worst = e;
        }
    }
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_EXACT);
    vsr_vec3 d = on_axis(0.29);
    const int n = 10000;
    for (int k = 0; k < n; k++) vsr_att_add_dtheta_dt(&s, d, 1e-3f);
    rv dd = rv_of(d), a = { dd.x * n, dd.y * n, dd.z * n };
    double e_long = err_of(rv_to_quat(a), vsr_att_get(&s));
    vt_measure("dtheta_dt_large_worst", worst, "rad");
    vt_measure("dtheta_dt_2900rad_err", e_long, "rad");
    VT_LE(worst, 1e-6);
    VT_LE(e_long, 2e-5);
}

/* Q(phi) in double from a rotation vector given as float components sum. */
static rq rq_from_rv(rv a) { return rv_to_quat(a); }
static rv rv_add_cross(rv s, vsr_vec3 a, vsr_vec3 b, double k)
{
    rv x = rv_of(a), y = rv_of(b);
    s.x += k * (x.y * y.z - x.z * y.y); s.y += k * (x.z * y.x - x.x * y.z); s.z += k * (x.x * y.y - x.y * y.x);
    return s;
}

/* CONING2: a delta-angle without a duration (vsr_att_add_dtheta) pairs with
 * the equal-duration 2/3 whatever the duration of the other (also through
 * the hot path after a timed pair). CONING3: durations with a ratio to their
 * mean beyond 8 use the equal-duration weights (27/40, 9/20, 27/40). */
static void test_weights_fallback(void)
{
    vsr_vec3 a = vsr_vec3_make(0.08f, -0.03f, 0.05f), b = vsr_vec3_make(-0.02f, 0.09f, 0.04f), c = vsr_vec3_make(0.05f, 0.05f, -0.07f);
    rv ra = rv_of(a), rb = rv_of(b), rc = rv_of(c);
    rv sab = { ra.x + rb.x, ra.y + rb.y, ra.z + rb.z };
    rq want2 = rq_from_rv(rv_add_cross(sab, a, b, 2.0 / 3.0));
    double worst = 0;
    for (int k = 0; k < 3; k++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_CONING2);
        rq want = want2;
        if (k) {                                           /* a timed pair first: 2 c about one axis */
            vsr_att_add_dtheta_dt(&s, c, 2e-3f);
            vsr_att_add_dtheta_dt(&s, c, 2e-3f);
            rv c2 = { 2 * rc.x, 2 * rc.y, 2 * rc.z };
            want = rq_mul(rq_from_rv(c2), want2);
        }
        vsr_att_add_dtheta(&s, a);
        vsr_att_add_dtheta_dt(&s, b, k == 1 ? 1e-3f : 0.5f);
        double e = err_of(want, vsr_att_get(&s));
        if (e > worst) worst = e;
    }
    static const float durs[3][3] = { { 10e-3f, 0.5e-3f, 10e-3f }, { 1e-3f, 1e-3f, 30e-3f }, { 30e-3f, 1e-3f, 1e-3f } };
    for (int k = 0; k < 3; k++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_CONING3);
        vsr_att_add_dtheta_dt(&s, a, durs[k][0]);
        vsr_att_add_dtheta_dt(&s, b, durs[k][1]);
        vsr_att_add_dtheta_dt(&s, c, durs[k][2]);
        rv sum = { ra.x + rb.x + rc.x, ra.y + rb.y + rc.y, ra.z + rb.z + rc.z };
        sum = rv_add_cross(rv_add_cross(rv_add_cross(sum, a, b, 27.0 / 40.0), a, c, 9.0 / 20.0), b, c, 27.0 / 40.0);
        double e = err_of(rq_from_rv(sum), vsr_att_get(&s));
        if (e > worst) worst = e;
    }
    vt_measure("weights_fallback_worst", worst, "rad");
    VT_LE(worst, 2e-7);
}


/* Constant rates (random axes, ~2 rad/s), rate input, 1e5 samples (~200
 * rad): EXACT, CONING2 and CONING3 carry the rounding of each increment
 * (the low parts of phi and of Q(phi) - 1) instead of repeating it; about
 * one axis, the held increments' low parts too. */
static void test_constant_rates_compensated(void)
{
    vt_rng r = vt_rng_make(5);
    double worst = 0;
    const float dt = 1e-3f;
    const long n = 100000;
    static const vsr_att_method ms[3] = { VSR_ATT_EXACT, VSR_ATT_CONING2, VSR_ATT_CONING3 };
    for (int j = 0; j < 6; j++) {
        vsr_vec3 w = draw_vec3(&r, 2.0);
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), ms[j % 3]);
        for (long i = 0; i < n; i++) vsr_att_add_rate(&s, w, dt);
        rv wd = rv_of(w);
        double T = (double)n * (double)dt;
        rv ph = { wd.x * T, wd.y * T, wd.z * T };
        double e = err_of(rv_to_quat(ph), vsr_att_get(&s));
        if (e > worst) worst = e;
    }
    vt_measure("constant_rates_1e5_worst", worst, "rad");
    VT_LE(worst, 2e-6);
    /* About one axis (no coning: the angle is w * sum(dt) exactly) and well
     * inside the attitude's own rounding, the low part of every held
     * increment must reach the commit: CONING2 at equal intervals, CONING3
     * at intervals cycling 1, 1.1, 0.9 ms (its two held increments then have
     * different low parts). 1e5 samples, 0.3 rad/s: CONING2 4.8e-8 rad on
     * the x86-64 host, 1.4e-7 with FMA (M4F, RV32IMF), CONING3 1.7e-8 on
     * both; its held low part left out, CONING2 drifts to 6.4e-7 (7.3e-7 on
     * the M4F), and CONING3 with one taken twice to 2.4e-7 .. 3.5e-7. */
    static const float dts[3] = { 1e-3f, 1.1e-3f, 0.9e-3f };
    double held[2];
    for (int j = 0; j < 2; j++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_identity(), j ? VSR_ATT_CONING3 : VSR_ATT_CONING2);
        double T = 0;
        for (long i = 0; i < n; i++) {
            float h = j ? dts[i % 3] : dt;
            vsr_att_add_rate(&s, vsr_vec3_make(0.3f, 0.0f, 0.0f), h);
            T += (double)h;
        }
        rv ph = { (double)0.3f * T, 0.0, 0.0 };
        held[j] = err_of(rv_to_quat(ph), vsr_att_get(&s));
    }
    vt_measure("one_axis_held_low_parts_coning2_1e5", held[0], "rad");
    vt_measure("one_axis_held_low_parts_coning3_jitter_1e5", held[1], "rad");
    VT_LE(held[0], 3e-7);
    VT_LE(held[1], 1e-7);
}


/* The increment of a + b t over [t0, t1]. */
static vsr_vec3 lin_increment(rv a, rv b, double t0, double t1)
{
    double h = t1 - t0, m = 0.5 * (t1 * t1 - t0 * t0);
    return vsr_vec3_make((float)(a.x * h + b.x * m), (float)(a.y * h + b.y * m), (float)(a.z * h + b.z * m));
}

/* RK4 on delta-angles with durations 4 and 8 ms (vsr_att_add_dtheta_dt): each
 * pair is one RK4 step on the linear rate that reproduces both increments,
 * which for a rate linear in time is that rate (against the same RK4 step in
 * double on it). */
static void test_rk4_unequal(void)
{
    rv a = { 1.5, -1.0, 0.6 }, b = { -12.0, 16.0, 12.0 };
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_RK4);
    rq q = rq_make(1, 0, 0, 0);
    double t = 0, worst = 0;
    for (int k = 0; k < 20; k++) {
        double h1 = 4e-3, h2 = 8e-3;
        vsr_att_add_dtheta_dt(&s, lin_increment(a, b, t, t + h1), (float)h1);
        vsr_att_add_dtheta_dt(&s, lin_increment(a, b, t + h1, t + h1 + h2), (float)h2);
        q = rq_normalize(rk4_step_linear(q, a, b, t, h1 + h2));
        t += h1 + h2;
        double e = err_of(q, vsr_att_get(&s));
        if (e > worst) worst = e;
    }
    vt_measure("rk4_unequal_pairs_worst", worst, "rad");
    VT_LE(worst, 3e-7);
}

/* Switching from rates to delta-angles with unequal spacings, under a rate
 * linear in time (its increments known exactly) that turns fast (the cross
 * products count): the pending intervals are fed with their own durations,
 * so CONING2 pairs them with T^2 / (6 h1 h2); CONING3 groups them with the
 * next delta-angle; one rate sample pairs with a timed delta-angle. */
static void test_switch_weights(void)
{
    rv a = { 30.0, 0.0, 0.0 }, b = { 0.0, 3e4, -1e4 };
    static const double dts[4] = { 1e-3, 2e-3, 1e-3, 2e-3 };
    double worst = 0;
    for (int n = 1; n <= 4; n++) {                       /* n rate samples, then the switch */
        for (int m3 = 0; m3 < 2; m3++) {
            if (m3 && n != 2) continue;
            vsr_att s;
            vsr_att_init(&s, vsr_quat_identity(), m3 ? VSR_ATT_CONING3 : VSR_ATT_CONING2);
            double t[5] = { 0 };
            vsr_vec3 I[4];
            for (int k = 1; k <= n; k++) {
                t[k] = t[k - 1] + dts[k - 1];
                vsr_att_add_rate(&s, vsr_vec3_make((float)(a.x + b.x * t[k]), (float)(a.y + b.y * t[k]), (float)(a.z + b.z * t[k])),
                                 (float)dts[k - 1]);
                I[k - 1] = lin_increment(a, b, t[k - 1], t[k]);
                if (n == 1) I[0] = vsr_vec3_scale(vsr_vec3_make((float)(a.x + b.x * t[1]), (float)(a.y + b.y * t[1]),
                                                                (float)(a.z + b.z * t[1])), (float)dts[0]);   /* held constant */
            }
            vsr_vec3 d = vsr_vec3_make(0.0f, 0.0f, 0.02f);
            rq want;
            if (n == 1) {                                 /* the one pending increment pairs with a timed one */
                vsr_att_add_dtheta_dt(&s, d, 2e-3f);
                rv sum = { rv_of(I[0]).x + d.x, rv_of(I[0]).y + d.y, rv_of(I[0]).z + d.z };
                want = rv_to_quat(rv_add_cross(sum, I[0], d, 9.0 / 12.0));
            } else if (m3) {                              /* CONING3: (I1, I2, d), equal-duration weights */
                vsr_att_add_dtheta(&s, d);
                rv x = rv_of(I[0]), y = rv_of(I[1]);
                rv sum = { x.x + y.x + d.x, x.y + y.y + d.y, x.z + y.z + d.z };
                sum = rv_add_cross(rv_add_cross(rv_add_cross(sum, I[0], I[1], 27.0 / 40.0), I[0], d, 9.0 / 20.0), I[1], d, 27.0 / 40.0);
                want = rv_to_quat(sum);
            } else {                                      /* CONING2: pairs (I1, I2) and (I3, I4), k = 9/12 */
                vsr_att_add_dtheta(&s, vsr_vec3_make(0.0f, 0.0f, 0.0f));
                rq q = rq_make(1, 0, 0, 0);
                for (int p = 0; p + 1 < n; p += 2) {
                    rv x = rv_of(I[p]), y = rv_of(I[p + 1]);
                    rv sum = { x.x + y.x, x.y + y.y, x.z + y.z };
                    q = rq_mul(q, rv_to_quat(rv_add_cross(sum, I[p], I[p + 1], 9.0 / 12.0)));
                }
                if (n & 1) q = rq_mul(q, rv_to_quat(rv_of(I[n - 1])));
                want = q;
            }
            double e = err_of(want, vsr_att_get(&s));
            if (e > worst) worst = e;
        }
    }
    vt_measure("switch_weights_worst", worst, "rad");
    VT_LE(worst, 1e-6);
}

/* The first interval next to a spacing ratio beyond 8 (1 ms, then 10 ms):
 * integrated with the first sample's rate held constant (att.h), the rest
 * exact for a rate linear in time. */
static void test_first_interval_gap(void)
{
    vsr_att s;
    vsr_att_init(&s, vsr_quat_identity(), VSR_ATT_EXACT);
    static const float dts[4] = { 1e-3f, 10e-3f, 10e-3f, 10e-3f };
    double t = 0, worst = 0, w1 = 0;
    for (int k = 0; k < 4; k++) {
        t += (double)dts[k];
        double w = (double)(float)poly_rate(1, t);
        if (k == 0) w1 = w;
        vsr_att_add_rate(&s, on_axis(w), dts[k]);
        if (k == 0) continue;
        double want = w1 * (double)dts[0] + poly_angle(1, t) - poly_angle(1, (double)dts[0]);
        double e = err_of(about_axis(want), vsr_att_get(&s));
        if (e > worst) worst = e;
    }
    VT_LE(worst, 1e-7);
}

/* CONING3 under strong coning (5 deg at 25 Hz, |W h| up to 0.2) with
 * durations that repeat 0.6, 1.4, 1.0 ms, or 1, 1, 1.5 ms (two equal): the
 * jitter-aware weights cancel the same orders as equal durations do, so the
 * error stays that of equal durations (the equal-duration set would leave
 * the (W h)^3 order). */
static double coning3_pattern(const double *hs)
{
    cone k = cone_make(5.0, 25.0);
    vsr_att s;
    vsr_att_init(&s, rq_to_f(cone_truth(&k)), VSR_ATT_CONING3);
    for (long n = 0; n < 6000; n++) {
        double h = hs[n % 3];
        vsr_att_add_dtheta_dt(&s, cone_step(&k, h, n), (float)h);
    }
    return err_of(cone_truth(&k), vsr_att_get(&s));
}
static void test_coning3_durations(void)
{
    static const double eq[3] = { 1e-3, 1e-3, 1e-3 }, p1[3] = { 0.6e-3, 1.4e-3, 1e-3 }, p2[3] = { 1e-3, 1e-3, 1.5e-3 };
    static const double eq2[3] = { 7e-3 / 6.0, 7e-3 / 6.0, 7e-3 / 6.0 };
    double e0 = coning3_pattern(eq), e1 = coning3_pattern(p1), e02 = coning3_pattern(eq2), e2 = coning3_pattern(p2);
    vt_measure("coning3_strong_equal_err", e0, "rad");
    vt_measure("coning3_strong_jitter_err", e1, "rad");
    vt_measure("coning3_strong_two_equal_err", e2, "rad");
    VT_LE(e1, 3.0 * e0 + 1e-6);
    VT_LE(e2, 3.0 * e02 + 1e-6);
}

/* Durations enter only through their ratios, so scaling every duration by a
 * power of two (and the rates by its inverse) must give the same attitude,
 * bit for bit, from subnormal to near-FLT_MAX durations. Before fuzz finding
 * F13 (docs/fuzz-findings.md) the sums and products of durations in RK4's
 * linear rate, CONING2's (h1 + h2)^2 / (6 h1 h2) and CONING3's mean
 * overflowed or underflowed there: RK4 returned NaN at 2^127 s, CONING2
 * dropped the update (counted accepted) beyond 2^63 s and below 2^-63 s. */
static vsr_quat run_scaled(vsr_att_method m, int rate, float scale)
{
    static const float pattern[6] = { 1.0f, 2.0f, 1.5f, 1.0f, 1.25f, 1.0f };
    vsr_att a;
    vsr_att_init(&a, vsr_quat_identity(), m);
    for (int i = 0; i < 6; i++) {
        float h = pattern[i] * scale;
        vsr_vec3 d = vsr_vec3_make(0.05f + 0.01f * (float)i, 0.02f * (float)(i % 3), -0.03f);   /* rad over h */
        if (rate) vsr_att_add_rate(&a, vsr_vec3_scale(d, 1.0f / h), h);
        else vsr_att_add_dtheta_dt(&a, d, h);
    }
    VT_CHECK(vsr_att_accepted(&a) == 6u && vsr_att_rejected(&a) == 0u);
    return vsr_att_get(&a);
}

static void test_extreme_durations(void)
{
    static const vsr_att_method ms[5] = { VSR_ATT_EULER, VSR_ATT_EXACT, VSR_ATT_RK4, VSR_ATT_CONING2, VSR_ATT_CONING3 };
    /* powers of two: 1/h and the durations scale exactly (rates stay normal floats) */
    static const float dth_scales[4] = { 0x1p-140f, 0x1p-80f, 0x1p64f, 0x1p125f };
    static const float rate_scales[3] = { 0x1p-80f, 0x1p64f, 0x1p100f };
    for (int k = 0; k < 5; k++) {
        vsr_quat r0 = run_scaled(ms[k], 0, 1.0f), r1 = run_scaled(ms[k], 1, 1.0f);
        VT_CHECK(vsr_quat_angle(r0) > 0.3f && vsr_quat_angle(r1) > 0.3f);   /* six increments of 0.06 rad and more */
        for (int i = 0; i < 4; i++) {
            vsr_quat q = run_scaled(ms[k], 0, dth_scales[i]);
            VT_CHECK(q.w == r0.w && q.x == r0.x && q.y == r0.y && q.z == r0.z);
        }
        for (int i = 0; i < 3; i++) {
            vsr_quat q = run_scaled(ms[k], 1, rate_scales[i]);
            VT_CHECK(q.w == r1.w && q.x == r1.x && q.y == r1.y && q.z == r1.z);
        }
    }
}

/* vsr_prod_err, the integrator's exact product error (Dekker's split on the
 * host and the M0+, fmaf where the FPU fuses), bit for bit against double
 * (a b is exact in double, and so is a b - p): factors from 2^-60 to 2^60,
 * and a huge rate over a tiny duration (a factor beyond 2^100, scaled). */
static float draw_float(vt_rng *g, int e_lo, int e_hi)
{
    unsigned long long r = vt_rng_u64(g);
    int e = e_lo + (int)(r % (unsigned long long)(e_hi - e_lo + 1));
    union { uint32_t u; float f; } b;
    b.u = (uint32_t)((r >> 32) & 0x807FFFFFu) | ((uint32_t)(e + 127) << 23);
    return b.f;
}

static void test_prod_err(void)
{
    vt_rng g = vt_rng_make(2026);
    long bad = 0, n = 0;
    for (int i = 0; i < 200000; i++) {
        float a, b;
        if (i % 4 == 3) { a = draw_float(&g, 100, 127); b = draw_float(&g, -126, 2 - (int)(vt_rng_u64(&g) % 20u) - 100); }
        else { a = draw_float(&g, -60, 60); b = draw_float(&g, -60, 60); }
        if (i % 8 == 7) { float t = a; a = b; b = t; }
        float p = a * b;
        if (!isfinite(p) || fabsf(p) < 0x1p-100f) continue;
        float want = (float)((double)a * (double)b - (double)p);
        float got = vsr_prod_err(a, b, p);
        if (got != want || signbit(got) != signbit(want)) {
            if (bad++ < 3) printf("    a %a b %a: %a, want %a\n", a, b, got, want);
        }
        n++;
    }
    VT_CHECK(bad == 0 && n > 150000);
    vt_measure("prod_err_mismatches", (double)bad, "of 200000 products (bit for bit against double)");
}

/* A sample rejected right after a whole interval (a CONING2 pair, whose
 * update is still due: att.c "CONING2's split update") commits what was due
 * and adds nothing: no half of the pair is applied a second time. */
static void test_rejected_after_interval(void)
{
    double worst = 0;
    for (int m = VSR_ATT_EULER; m <= VSR_ATT_CONING3; m++) {
        vsr_att s;
        vsr_att_init(&s, vsr_quat_normalize(vsr_quat_make(0.8f, -0.2f, 0.4f, 0.3f)), (vsr_att_method)m);
        for (int k = 0; k < 6; k++) vsr_att_add_dtheta(&s, vsr_vec3_make(2e-3f, -1e-3f * (float)k, 1.5e-3f));
        rq before = rq_of(vsr_att_get(&s));
        vsr_att_add_dtheta_dt(&s, vsr_vec3_make(1e-3f, 0, 0), 0.0f);   /* dt <= 0 */
        double e = err_of(before, vsr_att_get(&s));
        vsr_att_add_rate(&s, vsr_vec3_make(NAN, 0, 0), 1e-3f);
        double e2 = err_of(before, vsr_att_get(&s));
        vsr_att_add_dtheta(&s, vsr_vec3_make(0, INFINITY, 0));
        double e3 = err_of(before, vsr_att_get(&s));
        e = fmax(e, fmax(e2, e3));
        if (e > worst) worst = e;
        VT_CHECK(vsr_att_rejected(&s) == 3u && vsr_att_accepted(&s) == 6u);
    }
    vt_measure("rejected_after_interval_worst", worst, "rad");
    VT_LE(worst, 1e-6);   /* the pair's first half again would be 2.5e-3 rad */
}

/* ---- condition outcomes found untaken by make test-coverage ------------- */

/* A CONING3 interval whose third sample has no duration (add_dtheta after two
 * add_dtheta_dt) takes the equal-duration weights, as three add_dtheta do;
 * a duration that is infinite (or NaN, zero, negative) is rejected. */
static void test_att_coverage_corners(void)
{
    vsr_att a, b;
    vsr_quat q0 = vsr_quat_normalize(vsr_quat_make(0.9f, 0.1f, -0.3f, 0.2f));
    vsr_att_init(&a, q0, VSR_ATT_CONING3);
    vsr_att_init(&b, q0, VSR_ATT_CONING3);
    vsr_vec3 d[3] = { vsr_vec3_make(1e-3f, 2e-3f, 0), vsr_vec3_make(0, 2e-3f, 1e-3f), vsr_vec3_make(2e-3f, 0, -1e-3f) };
    vsr_att_add_dtheta_dt(&a, d[0], 1e-3f);
    vsr_att_add_dtheta_dt(&a, d[1], 1.2e-3f);
    vsr_att_add_dtheta(&a, d[2]);
    for (int i = 0; i < 3; i++) vsr_att_add_dtheta(&b, d[i]);
    vsr_quat qa = vsr_att_get(&a), qb = vsr_att_get(&b);
    VT_CHECK(qa.w == qb.w && qa.x == qb.x && qa.y == qb.y && qa.z == qb.z);
    static const float bad[4] = { INFINITY, NAN, 0.0f, -1e-3f };
    for (int i = 0; i < 4; i++) vsr_att_add_dtheta_dt(&a, d[0], bad[i]);
    VT_CHECK(vsr_att_rejected(&a) == 4u && vsr_att_accepted(&a) == 3u);
}

/* CONING2's split delta-angle update (src/att.c, "CONING2's split
 * update"), white box: the renormalisation measured on one commit and
 * applied on the next brings a q made non-unit by hand back to unit without
 * turning it (against a twin left unit); a |q| too far from unit for the
 * measured c, a measurement another entry point has made stale, and a step
 * above 0.05 rad take renormalize instead, also unit. */
static vsr_vec3 cone_like(int n)   /* a turning 1e-3 rad increment */
{
    double a = 0.37 * n;
    return vsr_vec3_make((float)(1e-3 * cos(a)), (float)(1e-3 * sin(a)), 4e-4f);
}

static double twin_angle(const vsr_att *a, const vsr_att *b)
{
    return rq_angle_between(rq_of(vsr_att_get(a)), rq_of(vsr_att_get(b)));
}

static void test_coning2_split(void)
{
    vsr_quat q0 = vsr_quat_normalize(vsr_quat_make(0.3f, -0.5f, 0.7f, 0.2f));
    static const float scale[3] = { 1.001f, 1.1f, 1.0f };
    for (int c = 0; c < 3; c++) {
        vsr_att s, t;
        vsr_att_init(&s, q0, VSR_ATT_CONING2);
        vsr_att_init(&t, q0, VSR_ATT_CONING2);
        int n = 0;
        for (; n < 11; n++) { vsr_att_add_dtheta(&s, cone_like(n)); vsr_att_add_dtheta(&t, cone_like(n)); }
        VT_CHECK(s.due == 0);                                /* nothing pending made from the old q */
        s.q_hi = vsr_quat_scale(s.q_hi, scale[c]);          /* c = 0: the carried c; 1: too far for it */
        bool measured = false, stale = false;
        for (; n < 400; n++) {
            if (c == 2 && s.n_dth == 1 && s.due == 0 && s.since_renorm == VSR_ATT_RENORM_EVERY - 2) {
                /* the 63rd commit through another entry point: no measurement */
                vsr_att_add_dtheta_dt(&s, cone_like(n), 1e-3f);
                vsr_att_add_dtheta_dt(&t, cone_like(n), 1e-3f);
                stale = s.since_renorm == VSR_ATT_RENORM_EVERY - 1 && !(fabsf(s.renorm_c) < 0.5f);
                continue;
            }
            vsr_att_add_dtheta(&s, cone_like(n));
            vsr_att_add_dtheta(&t, cone_like(n));
            if (s.since_renorm == VSR_ATT_RENORM_EVERY - 1 && fabsf(s.renorm_c) < 0.5f) measured = true;
        }
        double dev = norm_dev(vsr_att_get(&s)), ang = twin_angle(&s, &t);
        VT_LE(dev, 2e-7);
        VT_LE(norm_dev(vsr_att_get(&t)), 2e-7);
        VT_LE(ang, 3e-7);
        VT_CHECK(c == 2 ? stale : measured);
        if (c == 0) { vt_measure("coning2_carried_renorm_norm_dev", dev, ""); vt_measure("coning2_carried_renorm_turn", ang, "rad"); }
    }
    /* The carried renormalisation is (1 + c)(q + d), c = 1/|q| - 1 measured
     * from q_hi + q_lo one commit earlier, and it is what that commit does
     * (not renormalize): q_hi scaled by 1.002 and 1e-5 q_hi added to q_lo
     * by hand before the measuring commit (|q|^2 - 1 = 4e-3: the series'
     * second term and q_lo's part both count), d_due a pure scaling 0.01 q_hi
     * before the applying one, so that |q| after it is |q + d| / |q|
     * (1.00999...), where renormalize would give 1. */
    vsr_att s;
    vsr_att_init(&s, q0, VSR_ATT_CONING2);
    int n = 0;
    while (!(s.since_renorm == VSR_ATT_RENORM_EVERY - 2 && s.due)) vsr_att_add_dtheta(&s, cone_like(n++));
    s.q_lo = vsr_quat_add(s.q_lo, vsr_quat_scale(s.q_hi, 1e-5f));
    s.q_hi = vsr_quat_scale(s.q_hi, 1.002f);
    vsr_att_add_dtheta(&s, cone_like(n++));                    /* commits, measures */
    VT_CHECK(s.since_renorm == VSR_ATT_RENORM_EVERY - 1 && s.due == 0);
    vsr_att_add_dtheta(&s, cone_like(n++));                    /* the next update, pending */
    s.d_due = vsr_quat_scale(s.q_hi, 0.01f);
    rq h = rq_of(s.q_hi), l = rq_of(s.q_lo), d = rq_of(s.d_due);
    rq q = { h.w + l.w, h.x + l.x, h.y + l.y, h.z + l.z }, qd = { q.w + d.w, q.x + d.x, q.y + d.y, q.z + d.z };
    double want = rq_norm(qd) / rq_norm(q);
    vsr_att_add_dtheta(&s, cone_like(n++));                    /* commits with the carry */
    rq got = { (double)s.q_hi.w + (double)s.q_lo.w, (double)s.q_hi.x + (double)s.q_lo.x,
               (double)s.q_hi.y + (double)s.q_lo.y, (double)s.q_hi.z + (double)s.q_lo.z };
    VT_CHECK(s.since_renorm == 0);
    VT_LE(fabs(rq_norm(got) - want), 1e-7);
    vt_measure("coning2_carry_norm_err", fabs(rq_norm(got) - want), "");
    /* Steps above 0.05 rad (F7): the commit renormalises at once, so the
     * committed q stays unit through long runs of them, and vsr_att_get
     * normalises the pending one. */
    vsr_att_init(&s, q0, VSR_ATT_CONING2);
    double worst = 0, worst_get = 0;
    for (n = 0; n < 400; n++) {
        vsr_vec3 dth = vsr_vec3_scale(cone_like(n), n % 11 == 0 ? 60.0f : 1400.0f);   /* 0.06 .. 1.5 rad */
        vsr_att_add_dtheta(&s, dth);
        vsr_quat c = vsr_quat_add(s.q_hi, s.q_lo);
        double e = norm_dev(c), g = norm_dev(vsr_att_get(&s));
        if (e > worst) worst = e;
        if (g > worst_get) worst_get = g;
    }
    vt_measure("coning2_big_steps_norm_dev", worst, "");
    vt_measure("coning2_big_steps_get_norm_dev", worst_get, "");
    VT_LE(worst, 2e-7);
    VT_LE(worst_get, 2e-7);
}

/* |q| - 1 of vsr_att_get at constant updates just below the 0.05-rad
 * threshold that renormalises at once, where the rounding of Q(phi) - 1
 * adds up over VSR_ATT_RENORM_EVERY updates (found by an audit of the
 * documented bound, 2026-12-14: 5.6e-7 where att.h said ~2e-7): within
 * att.h's 6e-7 there and its ~2e-7 at 0.0125 rad per update, every method. */
static void test_norm_near_big_step(void)
{
    static const int per_update[5] = { 1, 1, 2, 2, 3 };   /* EULER, EXACT, RK4, CONING2, CONING3 */
    static const double update[2] = { 0.0125, 0.0499 };
    double worst[2] = { 0, 0 };
    for (int m = VSR_ATT_EULER; m <= VSR_ATT_CONING3; m++)
        for (int u = 0; u < 2; u++) {
            float a = (float)(update[u] / per_update[m] / sqrt(3.0));
            vsr_att s;
            vsr_att_init(&s, vsr_quat_identity(), (vsr_att_method)m);
            for (int k = 0; k < 3000; k++) {
                vsr_att_add_dtheta(&s, vsr_vec3_make(a, a, a));
                double e = norm_dev(vsr_att_get(&s));
                if (e > worst[u]) worst[u] = e;
            }
        }
    vt_measure("norm_dev_updates_0.0125", worst[0], "");
    vt_measure("norm_dev_updates_0.0499", worst[1], "");
    VT_LE(worst[0], 2.5e-7);
    VT_LE(worst[1], 6e-7);
}

void suite_att(void)
{
    test_norm_near_big_step();
    test_coning2_split();
    test_large_steps();
    test_expm1();
    test_deriv();
    test_init();
    test_mid_interval();
    test_bad_inputs();
    test_gap_and_mixed();
    test_orders();
    test_constant_rate();
    test_coning_dtheta();
    test_coning_rate();
    test_jitter();
    test_rate_polynomials();
    test_increment_cap();
    test_mixed_inputs();
    test_rejected_after_interval();
    test_accepted_counted();
    test_step_limits();
    test_dtheta_dt_large();
    test_weights_fallback();
    test_constant_rates_compensated();
    test_rk4_unequal();
    test_switch_weights();
    test_first_interval_gap();
    test_coning3_durations();
    test_extreme_durations();
    test_prod_err();
    test_att_coverage_corners();
}
