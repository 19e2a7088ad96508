/* Accuracy benchmark of the strapdown attitude integrator (src/att.c) against
 * the analytic classical-coning truth of docs/coning.md, host only.
 *
 * For every method it measures: the algorithm's own drift, from an
 * independent double-precision re-implementation here (naive
 * normalize(q (x) Q(phi)) is exact enough in double), against the theory
 * eps_N; the float library's error at 60 s and 1000 s and its drift slope;
 * the naive float form for contrast; | |q| - 1 | over the run. Then rate
 * input (reconstructions), a constant-rate run, and jitter.
 *
 * Usage: accuracy [out.md]   (writes the markdown table there too) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "versor/versor.h"
#include "dmath.h"

/* ---- double-precision helpers: host_sim/dmath.h, plus float conversions -- */
typedef vsr_dquat dq;
typedef vsr_dvec3 dv;

static dq dq_of(vsr_quat q) { dq r = { q.w, q.x, q.y, q.z }; return r; }
static vsr_quat dq_to_f(dq q) { return vsr_quat_make((float)q.w, (float)q.x, (float)q.y, (float)q.z); }
static vsr_vec3 dv_to_f(dv v) { return vsr_vec3_make((float)v.x, (float)v.y, (float)v.z); }
static dv dv_of(vsr_vec3 v) { dv r = { v.x, v.y, v.z }; return r; }
static double dq_norm(dq q) { return sqrt(vsr_dq_dot(q, q)); }

/* ---- classical coning (docs/coning.md) ---------------------------------- */
typedef struct { double alpha, Omega, phi0, h; dq q0; } coning;

static coning coning_make(double alpha_deg, double f_hz, double h)
{
    coning c;
    c.alpha = alpha_deg * M_PI / 180.0; c.Omega = 2.0 * M_PI * f_hz; c.phi0 = 0.3; c.h = h;
    double n = sqrt(14.0), a = 130.0 * M_PI / 180.0;      /* 130 deg about (1, 2, 3) */
    dq q0 = { cos(0.5 * a), sin(0.5 * a) / n, 2.0 * sin(0.5 * a) / n, 3.0 * sin(0.5 * a) / n };
    c.q0 = q0;
    return c;
}
static dq coning_truth(const coning *c, double t)
{
    double s = sin(0.5 * c->alpha), co = cos(0.5 * c->alpha), ph = c->Omega * t + c->phi0;
    dq u = { co, 0.0, s * cos(ph), s * sin(ph) };
    return vsr_dq_mul(c->q0, u);
}
static dv coning_rate(const coning *c, double t)
{
    double s = sin(0.5 * c->alpha), ph = c->Omega * t + c->phi0;
    dv w = { -2.0 * c->Omega * s * s, -c->Omega * sin(c->alpha) * sin(ph), c->Omega * sin(c->alpha) * cos(ph) };
    return w;
}
/* Exact increment over [t, t + h]. */
static dv coning_dtheta(const coning *c, double t, double h)
{
    double s = sin(0.5 * c->alpha), ph = c->Omega * (t + 0.5 * h) + c->phi0;
    double k = 2.0 * sin(c->alpha) * sin(0.5 * c->Omega * h);
    dv d = { -2.0 * c->Omega * s * s * h, -k * sin(ph), k * cos(ph) };
    return d;
}
/* eps_N = a^2 W (W h)^(2N) N! / (2^(N+1) (2N+1)!!). */
static double eps_theory(const coning *c, int n)
{
    double fact = 1.0, dfact = 1.0;
    for (int i = 2; i <= n; i++) fact *= i;
    for (int i = 3; i <= 2 * n + 1; i += 2) dfact *= i;
    return c->alpha * c->alpha * c->Omega * pow(c->Omega * c->h, 2.0 * n) * fact / (pow(2.0, n + 1) * dfact);
}

/* ---- the methods in double, written from docs/coning.md ---------------- */
typedef struct { dq q; dv d[2]; int n; vsr_att_method m; } dref;

static void dref_step(dref *r, dv d)
{
    switch (r->m) {
    case VSR_ATT_EULER: {
        dq p = vsr_dq_mul(r->q, (dq){ 0.0, d.x, d.y, d.z });
        r->q = vsr_dq_normalize((dq){ r->q.w + 0.5 * p.w, r->q.x + 0.5 * p.x, r->q.y + 0.5 * p.y, r->q.z + 0.5 * p.z });
        break;
    }
    case VSR_ATT_EXACT: r->q = vsr_dq_normalize(vsr_dq_mul(r->q, vsr_dq_from_rotvec(d))); break;
    case VSR_ATT_CONING2:
        if (r->n == 0) { r->d[0] = d; r->n = 1; break; }
        r->q = vsr_dq_normalize(vsr_dq_mul(r->q, vsr_dq_from_rotvec(vsr_dv_add(vsr_dv_add(r->d[0], d), vsr_dv_scale(vsr_dv_cross(r->d[0], d), 2.0 / 3.0)))));
        r->n = 0;
        break;
    case VSR_ATT_CONING3:
        if (r->n < 2) { r->d[r->n++] = d; break; }
        {
            dv a = r->d[0], b = r->d[1];
            dv p = vsr_dv_add(vsr_dv_add(vsr_dv_add(a, b), d), vsr_dv_scale(vsr_dv_cross(a, d), 9.0 / 20.0));
            p = vsr_dv_add(p, vsr_dv_scale(vsr_dv_cross(b, vsr_dv_sub(d, a)), 27.0 / 40.0));
            r->q = vsr_dq_normalize(vsr_dq_mul(r->q, vsr_dq_from_rotvec(p)));
        }
        r->n = 0;
        break;
    case VSR_ATT_RK4:
        if (r->n == 0) { r->d[0] = d; r->n = 1; break; }
        {   /* RK4 over the two samples on the linear rate matching both increments */
            dv w0 = vsr_dv_sub(vsr_dv_scale(r->d[0], 3.0), d), wm = vsr_dv_add(r->d[0], d), w1 = vsr_dv_sub(vsr_dv_scale(d, 3.0), r->d[0]);
            dq q = r->q, k[4];
            dv ws[4] = { w0, wm, wm, w1 };
            double cs[4] = { 0.0, 0.5, 0.5, 1.0 };
            for (int i = 0; i < 4; i++) {
                dq qi = q;
                if (i) { qi.w += cs[i] * k[i - 1].w; qi.x += cs[i] * k[i - 1].x; qi.y += cs[i] * k[i - 1].y; qi.z += cs[i] * k[i - 1].z; }
                dq p = vsr_dq_mul(qi, (dq){ 0.0, ws[i].x, ws[i].y, ws[i].z });
                k[i] = (dq){ 0.5 * p.w, 0.5 * p.x, 0.5 * p.y, 0.5 * p.z };
            }
            q.w += (k[0].w + 2 * k[1].w + 2 * k[2].w + k[3].w) / 6.0;
            q.x += (k[0].x + 2 * k[1].x + 2 * k[2].x + k[3].x) / 6.0;
            q.y += (k[0].y + 2 * k[1].y + 2 * k[2].y + k[3].y) / 6.0;
            q.z += (k[0].z + 2 * k[1].z + 2 * k[2].z + k[3].z) / 6.0;
            r->q = vsr_dq_normalize(q);
        }
        r->n = 0;
        break;
    }
}

/* ---- the naive float form, for contrast: q = normalize(q (x) Q(phi)) ---- */
typedef struct { vsr_quat q; vsr_vec3 d[2]; int n; vsr_att_method m; } fnaive;

static vsr_vec3 fv_mad(vsr_vec3 a, vsr_vec3 b, float k) { return vsr_vec3_add(a, vsr_vec3_scale(b, k)); }
static void fnaive_step(fnaive *r, vsr_vec3 d)
{
    switch (r->m) {
    case VSR_ATT_EULER:
        r->q = vsr_quat_normalize(vsr_quat_add(r->q, vsr_quat_mul(r->q, vsr_quat_from_vec3(vsr_vec3_scale(d, 0.5f)))));
        break;
    case VSR_ATT_CONING2:
        if (r->n == 0) { r->d[0] = d; r->n = 1; break; }
        r->q = vsr_quat_normalize(vsr_quat_mul(r->q, vsr_quat_from_rotvec(
                   fv_mad(vsr_vec3_add(r->d[0], d), vsr_vec3_cross(r->d[0], d), 2.0f / 3.0f))));
        r->n = 0;
        break;
    case VSR_ATT_CONING3:
        if (r->n < 2) { r->d[r->n++] = d; break; }
        {
            vsr_vec3 a = r->d[0], b = r->d[1];
            vsr_vec3 p = fv_mad(vsr_vec3_add(vsr_vec3_add(a, b), d), vsr_vec3_cross(a, d), 9.0f / 20.0f);
            p = fv_mad(p, vsr_vec3_cross(b, vsr_vec3_sub(d, a)), 27.0f / 40.0f);
            r->q = vsr_quat_normalize(vsr_quat_mul(r->q, vsr_quat_from_rotvec(p)));
        }
        r->n = 0;
        break;
    case VSR_ATT_RK4:   /* the same RK4, applied as q <- normalize(q + dq) */
        if (r->n == 0) { r->d[0] = d; r->n = 1; break; }
        {
            vsr_vec3 ws[4] = { vsr_vec3_sub(vsr_vec3_scale(r->d[0], 3.0f), d), vsr_vec3_add(r->d[0], d),
                               vsr_vec3_add(r->d[0], d), vsr_vec3_sub(vsr_vec3_scale(d, 3.0f), r->d[0]) };
            float cs[4] = { 0.0f, 0.5f, 0.5f, 1.0f }, wt[4] = { 1.0f, 2.0f, 2.0f, 1.0f };
            vsr_quat k[4], sum = vsr_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
            for (int i = 0; i < 4; i++) {
                vsr_quat qi = i ? vsr_quat_add(r->q, vsr_quat_scale(k[i - 1], cs[i])) : r->q;
                k[i] = vsr_quat_scale(vsr_quat_mul(qi, vsr_quat_from_vec3(ws[i])), 0.5f);
                sum = vsr_quat_add(sum, vsr_quat_scale(k[i], wt[i]));
            }
            r->q = vsr_quat_normalize(vsr_quat_add(r->q, vsr_quat_scale(sum, 1.0f / 6.0f)));
        }
        r->n = 0;
        break;
    default:
        r->q = vsr_quat_normalize(vsr_quat_mul(r->q, vsr_quat_from_rotvec(d)));
        break;
    }
}

/* ---- least-squares slope ------------------------------------------------ */
typedef struct { double n, st, se, stt, ste; } lsq;
static void lsq_add(lsq *l, double t, double e) { l->n++; l->st += t; l->se += e; l->stt += t * t; l->ste += t * e; }
static double lsq_slope(const lsq *l)
{ return (l->n * l->ste - l->st * l->se) / (l->n * l->stt - l->st * l->st); }

static FILE *md;
static void out(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
#include <stdarg.h>
static void out(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt); vprintf(fmt, ap); va_end(ap);
    if (md) { va_start(ap, fmt); vfprintf(md, fmt, ap); va_end(ap); }
}

static const char *mname(vsr_att_method m)
{
    static const char *n[] = { "EULER", "EXACT", "RK4", "CONING2", "CONING3" };
    return n[m];
}

/* ---- 1. delta-angle input: every method ---------------------------------- */
typedef struct {
    double drift_d, err_d, drift_f, err60_f, err_f, naive_f, maxnorm, theory;
} dres;

#define N_LONG 1000002L
#define CHECK_EVERY 600L     /* a multiple of 2 and 3: every method at an interval end */

static dres run_dtheta(const coning *c, vsr_att_method m, long n, bool float_runs)
{
    dres r; memset(&r, 0, sizeof r);
    dref ref; memset(&ref, 0, sizeof ref); ref.q = coning_truth(c, 0.0); ref.m = m;
    fnaive nv; memset(&nv, 0, sizeof nv); nv.q = dq_to_f(coning_truth(c, 0.0)); nv.m = m;
    vsr_att s;
    vsr_att_init(&s, dq_to_f(coning_truth(c, 0.0)), m);
    lsq ld = { 0 }, lf = { 0 };
    for (long k = 0; k < n; k++) {
        double t = (double)k * c->h;
        dv d = coning_dtheta(c, t, c->h);
        dref_step(&ref, d);
        if (float_runs) {
            vsr_vec3 df = dv_to_f(d);
            vsr_att_add_dtheta(&s, df);
            fnaive_step(&nv, df);
            double nq = dq_norm(dq_of(vsr_att_get(&s)));
            if (fabs(nq - 1.0) > r.maxnorm) r.maxnorm = fabs(nq - 1.0);
        }
        long done = k + 1;
        if (done % CHECK_EVERY == 0 || done == n) {
            double tt = (double)done * c->h;
            dq truth = coning_truth(c, tt);
            double ed = vsr_dq_angle_between(truth, ref.q);
            lsq_add(&ld, tt, ed);
            r.err_d = ed;
            if (float_runs) {
                double ef = vsr_dq_angle_between(truth, dq_of(vsr_att_get(&s)));
                lsq_add(&lf, tt, ef);
                r.err_f = ef;
                if (done == 60000) r.err60_f = ef;
                if (done == n) r.naive_f = vsr_dq_angle_between(truth, dq_of(nv.q));
            }
        }
    }
    r.drift_d = lsq_slope(&ld);
    r.drift_f = float_runs ? lsq_slope(&lf) : 0.0;
    int order = (m == VSR_ATT_CONING3) ? 3 : (m == VSR_ATT_CONING2 || m == VSR_ATT_RK4) ? 2 : 1;
    r.theory = eps_theory(c, order);
    return r;
}

/* ---- 2. rate input -------------------------------------------------------- */
typedef struct { double drift, err60, err, maxnorm, maxerr_mid; } rres;

/* Rate samples of the coning at t[k] (k = 1..n, t[0] = 0 the time of q0 =
 * truth(0)), each with the time since the previous one; truth at the sample
 * time (vsr_att_get has no latency).
 * jitter > 0: t[k] = t[k-1] + h (1 + jitter u), u uniform. */
static rres run_rate(const coning *c, vsr_att_method m, vsr_att_recon rc, long n, double jitter, unsigned seed)
{
    rres r; memset(&r, 0, sizeof r);
    vsr_att s;
    vsr_att_init_recon(&s, dq_to_f(coning_truth(c, 0.0)), m, rc);
    lsq l = { 0 };
    double t = 0.0;
    srand(seed);
    for (long k = 1; k <= n; k++) {
        float dt = (float)c->h;
        if (jitter > 0.0) dt = (float)(c->h * (1.0 + jitter * (2.0 * rand() / (double)RAND_MAX - 1.0)));
        t += (double)dt;   /* the time the library is told */
        vsr_att_add_rate(&s, dv_to_f(coning_rate(c, t)), dt);
        vsr_quat q = vsr_att_get(&s);
        double nq = dq_norm(dq_of(q));
        if (fabs(nq - 1.0) > r.maxnorm) r.maxnorm = fabs(nq - 1.0);
        if (k % CHECK_EVERY == 0 || k == n) {
            double e = vsr_dq_angle_between(coning_truth(c, t), dq_of(q));
            lsq_add(&l, t, e);
            r.err = e;
            if (k == 60000) r.err60 = e;
        }
    }
    r.drift = lsq_slope(&l);
    return r;
}

/* Exact delta-angles over jittered intervals, with (add_dtheta_dt) or
 * without (add_dtheta: equal durations assumed) their durations. */
static rres run_jitter_dtheta(const coning *c, vsr_att_method m, bool with_dt, long n, double jitter, unsigned seed)
{
    rres r; memset(&r, 0, sizeof r);
    vsr_att s;
    vsr_att_init(&s, dq_to_f(coning_truth(c, 0.0)), m);
    lsq l = { 0 };
    double t = 0.0;
    srand(seed);
    for (long k = 1; k <= n; k++) {
        float dt = (float)(c->h * (1.0 + jitter * (2.0 * rand() / (double)RAND_MAX - 1.0)));
        vsr_vec3 d = dv_to_f(coning_dtheta(c, t, (double)dt));
        t += (double)dt;
        if (with_dt) vsr_att_add_dtheta_dt(&s, d, dt); else vsr_att_add_dtheta(&s, d);
        if (k % CHECK_EVERY == 0 || k == n) {
            double e = vsr_dq_angle_between(coning_truth(c, t), dq_of(vsr_att_get(&s)));
            lsq_add(&l, t, e);
            r.err = e;
        }
    }
    r.drift = lsq_slope(&l);
    return r;
}

/* Double re-implementation of the reconstructions at uniform spacing, with
 * the two-sample update: the algorithm's own drift for rate input. */
static double run_rate_double(const coning *c, vsr_att_method m, int cubic, long n)
{
    dref ref; memset(&ref, 0, sizeof ref); ref.q = coning_truth(c, 0.0); ref.m = m;
    lsq l = { 0 };
    double h = c->h;
    /* increment of [t[k-1], t[k]] from w[k-2..k+1] (cubic) or w[k-1], w[k] */
    for (long k = 1; k <= n; k++) {
        double t = (double)k * h;
        dv d;
        if (cubic) {
            dv wm = coning_rate(c, t - 2 * h), w0 = coning_rate(c, t - h), w1 = coning_rate(c, t), w2 = coning_rate(c, t + h);
            d = vsr_dv_scale(vsr_dv_add(vsr_dv_scale(vsr_dv_add(w0, w1), 13.0), vsr_dv_scale(vsr_dv_add(wm, w2), -1.0)), h / 24.0);
        } else {
            d = vsr_dv_scale(vsr_dv_add(coning_rate(c, t - h), coning_rate(c, t)), 0.5 * h);
        }
        dref_step(&ref, d);
        if (k % CHECK_EVERY == 0) lsq_add(&l, t, vsr_dq_angle_between(coning_truth(c, t), ref.q));
    }
    return lsq_slope(&l);
}

/* ---- 3. constant rate ------------------------------------------------------ */
static void run_constant(long n, double *err_given, double *err_exact_math, double *maxnorm)
{
    const double deg = M_PI / 180.0;
    dv axis = { 0.36, -0.80, 0.48 };   /* generic, not a coordinate axis */
    double an = sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z);
    dv w = vsr_dv_scale(axis, 100.0 * deg / an);
    vsr_vec3 wf = dv_to_f(w);
    float dtf = 0.001f;
    dq q0 = { 0.3, -0.5, 0.7, 0.2 };
    q0 = vsr_dq_normalize(q0);
    vsr_att s;
    vsr_att_init(&s, dq_to_f(q0), VSR_ATT_EXACT);
    *maxnorm = 0.0;
    for (long k = 0; k < n; k++) {
        vsr_att_add_rate(&s, wf, dtf);
        if (k % 1000 == 0) {
            double nq = dq_norm(dq_of(vsr_att_get(&s)));
            if (fabs(nq - 1.0) > *maxnorm) *maxnorm = fabs(nq - 1.0);
        }
    }
    dq q0f = dq_of(dq_to_f(q0));
    dq qe = dq_of(vsr_att_get(&s));
    /* truth for the inputs as given: the float rate held for n float dt */
    /* n samples, each over its dt */
    dq tg = vsr_dq_mul(vsr_dq_normalize(q0f), vsr_dq_from_rotvec(vsr_dv_scale(dv_of(wf), (double)n * (double)dtf)));
    dq tm = vsr_dq_mul(q0, vsr_dq_from_rotvec(vsr_dv_scale(w, (double)n * 0.001)));
    *err_given = vsr_dq_angle_between(tg, qe);
    *err_exact_math = vsr_dq_angle_between(tm, qe);
}

/* ---- 4. orders: rate linear in time, step halved -------------------------- */
static dq ref_linear(dq q, dv a, dv b, double t0, double T)
{
    const int steps = 20000;
    double h = (T - t0) / steps;
    for (int i = 0; i < steps; i++) {
        double t = t0 + i * h, ts[4] = { t, t + h / 2, t + h / 2, t + h }, cs[4] = { 0, 0.5, 0.5, 1 };
        dq k[4];
        for (int j = 0; j < 4; j++) {
            dq qj = q;
            if (j) { qj.w += cs[j] * h * k[j - 1].w; qj.x += cs[j] * h * k[j - 1].x; qj.y += cs[j] * h * k[j - 1].y; qj.z += cs[j] * h * k[j - 1].z; }
            dq p = vsr_dq_mul(qj, (dq){ 0.0, a.x + b.x * ts[j], a.y + b.y * ts[j], a.z + b.z * ts[j] });
            k[j] = (dq){ 0.5 * p.w, 0.5 * p.x, 0.5 * p.y, 0.5 * p.z };
        }
        q.w += h / 6 * (k[0].w + 2 * k[1].w + 2 * k[2].w + k[3].w);
        q.x += h / 6 * (k[0].x + 2 * k[1].x + 2 * k[2].x + k[3].x);
        q.y += h / 6 * (k[0].y + 2 * k[1].y + 2 * k[2].y + k[3].y);
        q.z += h / 6 * (k[0].z + 2 * k[1].z + 2 * k[2].z + k[3].z);
    }
    return vsr_dq_normalize(q);
}

/* Rate samples of w = a + b t at t = i T/n (i = 1..n) after one at t = 0
 * over a 1 us pre-roll (so the rate is known from the start). */
static double run_order(vsr_att_method m, int n)
{
    dq q0 = vsr_dq_normalize((dq){ 0.9, 0.1, -0.3, 0.3 });
    dv a = { 1.5, -1.0, 0.6 }, b = { -1.2, 1.6, 1.2 };
    const double T = 2.0, pre = 1e-6;
    vsr_att s;
    vsr_att_init(&s, dq_to_f(q0), m);
    vsr_att_add_rate(&s, dv_to_f(a), (float)pre);
    for (int i = 1; i <= n; i++) {
        double t = T * i / n;
        vsr_att_add_rate(&s, dv_to_f(vsr_dv_add(a, vsr_dv_scale(b, t))), (float)(T / n));
    }
    return vsr_dq_angle_between(ref_linear(q0, a, b, -pre, T), dq_of(vsr_att_get(&s)));
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : NULL;
    if (path) { md = fopen(path, "w"); if (!md) { perror(path); return 1; } }

    coning c = coning_make(1.0, 10.0123, 1e-3);
    out("# versor attitude integration: accuracy\n\n");
    out("Classical coning (docs/coning.md): alpha = 1 deg, f = 10.0123 Hz, q0 = 130 deg about (1, 2, 3), "
        "exact delta-angles at 1 kHz, %ld samples (%.3f s). Error = angle of truth* (x) estimate.\n\n", N_LONG, N_LONG * c.h);
    out("## Delta-angle input, every method\n\n");
    out("| method | drift, double (rad/s) | theory (rad/s) | drift/theory | error double 1000 s | float drift (rad/s) | float error 60 s | float error 1000 s | naive float 1000 s | max abs(norm - 1) |\n");
    out("|---|---|---|---|---|---|---|---|---|---|\n");
    dres res[5];
    for (int m = 0; m < 5; m++) {
        res[m] = run_dtheta(&c, (vsr_att_method)m, N_LONG, true);
        const char *th = m == VSR_ATT_EULER ? "eps_1" : m == VSR_ATT_EXACT ? "eps_1" : m == VSR_ATT_RK4 ? "eps_2" : m == VSR_ATT_CONING2 ? "eps_2" : "eps_3";
        out("| %s | %.3e | %.3e (%s) | %.3f | %.3e | %.3e | %.3e | %.3e | %.3e | %.1e |\n", mname((vsr_att_method)m),
            res[m].drift_d, res[m].theory, th, res[m].drift_d / res[m].theory, res[m].err_d, res[m].drift_f,
            res[m].err60_f, res[m].err_f, res[m].naive_f, res[m].maxnorm);
    }
    out("\nTheory: eps_N = a^2 W (W h)^(2N) N! / (2^(N+1) (2N+1)!!). EULER renormalised is a rotation by "
        "2 atan(|dth|/2) about dth, so one-sample like EXACT; RK4 here runs over two samples on the linear "
        "rate that matches both increments, which reproduces the two-sample coning term. In the ODE's step "
        "sense EULER is first order and RK4 fourth (see Orders below); in the coning sense they are N = 1 and N = 2.\n\n");

    /* CONING3's own drift at alpha = 1 deg, 10 Hz sits near the ~a^4 floor: check at 0.1 deg, 50 Hz. */
    coning c3 = coning_make(0.1, 50.0, 1e-3);
    dres r3 = run_dtheta(&c3, VSR_ATT_CONING3, 300000, false);
    dres r2 = run_dtheta(&c3, VSR_ATT_CONING2, 300000, false);
    out("Formula check at alpha = 0.1 deg, f = 50 Hz (300 s, double): CONING3 drift %.3e rad/s, eps_3 = %.3e (ratio %.3f); "
        "CONING2 drift %.3e rad/s, eps_2 = %.3e (ratio %.3f).\n\n",
        r3.drift_d, r3.theory, r3.drift_d / r3.theory, r2.drift_d, r2.theory, r2.drift_d / r2.theory);

    out("## Targets\n\n| target | measured | bound | result |\n|---|---|---|---|\n");
    int fails = 0;
#define TARGET(name, val, bound, ok) do { bool ok_ = (ok); fails += !ok_; \
        out("| %s | %.3e | %s | %s |\n", name, (double)(val), bound, ok_ ? "pass" : "FAIL"); } while (0)
    double e1 = res[VSR_ATT_EXACT].theory;
    char b[96];
    snprintf(b, sizeof b, "eps_1 +- 30%% = [%.3e, %.3e]", 0.7 * e1, 1.3 * e1);
    TARGET("EXACT float drift slope (rad/s)", res[VSR_ATT_EXACT].drift_f, b,
           res[VSR_ATT_EXACT].drift_f > 0.7 * e1 && res[VSR_ATT_EXACT].drift_f < 1.3 * e1);
    double b2 = 2.0 * res[VSR_ATT_CONING2].err_d + 5e-6;
    snprintf(b, sizeof b, "2 x double (%.3e) + 5e-6 = %.3e", res[VSR_ATT_CONING2].err_d, b2);
    TARGET("CONING2 float error 1000 s (rad)", res[VSR_ATT_CONING2].err_f, b, res[VSR_ATT_CONING2].err_f <= b2);
    TARGET("CONING3 float error 1000 s (rad)", res[VSR_ATT_CONING3].err_f, "2e-5", res[VSR_ATT_CONING3].err_f <= 2e-5);
    double mx = 0.0;
    for (int m = 0; m < 5; m++) if (res[m].maxnorm > mx) mx = res[m].maxnorm;

    /* rate input */
    long nr = 1000000L;
    double ce, cm, cn;
    run_constant(nr, &ce, &cm, &cn);
    if (cn > mx) mx = cn;
    TARGET("constant 100 deg/s, EXACT, 1e6 rate samples: error (rad)", ce, "1e-4", ce <= 1e-4);
    TARGET("all: max abs(norm - 1), every sample of the delta-angle runs, constant rate", mx, "1e-5", mx <= 1e-5);
    out("\nConstant rate: error against the truth of the inputs as given (float rate, float dt = %.10g s) %.3e rad; "
        "against the exact-math rate and 1 ms (includes the caller's float rounding of omega and dt) %.3e rad.\n\n",
        (double)0.001f, ce, cm);

    out("## Rate input (MEMS gyros): reconstruction of increments\n\n");
    out("Rate samples of the same coning at 1 kHz, %ld samples; error of vsr_att_get at each sample time "
        "(for RECON_CUBIC the last interval is the provisional quadratic, so no latency).\n\n", nr);
    out("| method | reconstruction | float drift (rad/s) | double drift, same algorithm (rad/s) | error 60 s | error 1000 s | max abs(norm - 1) |\n|---|---|---|---|---|---|---|\n");
    struct { vsr_att_method m; vsr_att_recon rc; const char *name; int cubic; } rr[] = {
        { VSR_ATT_EULER, VSR_ATT_RECON_CUBIC, "w[k] dt (rectangle)", -1 },
        { VSR_ATT_RK4, VSR_ATT_RECON_CUBIC, "linear rate, RK4 per sample", -1 },
        { VSR_ATT_EXACT, VSR_ATT_RECON_TRAPEZOID, "trapezoid", 0 },
        { VSR_ATT_EXACT, VSR_ATT_RECON_CUBIC, "four-sample cubic", 1 },
        { VSR_ATT_CONING2, VSR_ATT_RECON_TRAPEZOID, "trapezoid", 0 },
        { VSR_ATT_CONING2, VSR_ATT_RECON_CUBIC, "four-sample cubic", 1 },
        { VSR_ATT_CONING3, VSR_ATT_RECON_CUBIC, "four-sample cubic", 1 },
    };
    for (size_t i = 0; i < sizeof rr / sizeof rr[0]; i++) {
        rres x = run_rate(&c, rr[i].m, rr[i].rc, nr, 0.0, 1);
        char dd[32] = "-";
        if (rr[i].cubic >= 0) snprintf(dd, sizeof dd, "%.3e", run_rate_double(&c, rr[i].m, rr[i].cubic, nr));
        out("| %s | %s | %.3e | %s | %.3e | %.3e | %.1e |\n", mname(rr[i].m), rr[i].name, x.drift, dd, x.err60, x.err, x.maxnorm);
    }
    out("\n## Jitter (variable dt)\n\n");
    out("Same coning, dt uniform in 1 ms +- 20 %%, %ld samples (rates at the jittered times, or exact delta-angles over the jittered intervals), the library told each dt.\n\n", nr);
    out("| method | reconstruction | drift (rad/s) | error 1000 s |\n|---|---|---|---|\n");
    for (size_t i = 3; i < sizeof rr / sizeof rr[0]; i++) {
        rres x = run_rate(&c, rr[i].m, rr[i].rc, nr, 0.2, 7);
        out("| %s | %s | %.3e | %.3e |\n", mname(rr[i].m), rr[i].name, x.drift, x.err);
    }
    for (int m = VSR_ATT_CONING2; m <= VSR_ATT_CONING3; m++)
        for (int wd = 0; wd < 2; wd++) {
            rres x = run_jitter_dtheta(&c, (vsr_att_method)m, wd != 0, N_LONG, 0.2, 7);
            out("| %s | delta-angles, %s | %.3e | %.3e |\n", mname((vsr_att_method)m),
                wd ? "vsr_att_add_dtheta_dt (durations known)" : "vsr_att_add_dtheta (equal durations assumed)", x.drift, x.err);
        }
    out("\n## Orders (rate input, w = a + b t with a, b not parallel, 2 s, step halved)\n\n");
    out("| method | h | error (rad) | error at h/2 | ratio | order |\n|---|---|---|---|---|---|\n");
    struct { vsr_att_method m; int n; } ord[] = { { VSR_ATT_EULER, 100 }, { VSR_ATT_RK4, 10 }, { VSR_ATT_EXACT, 100 } };
    for (int i = 0; i < 3; i++) {
        double e1 = run_order(ord[i].m, ord[i].n), e2 = run_order(ord[i].m, 2 * ord[i].n);
        out("| %s | %.3g s | %.3e | %.3e | %.2f | %.2f |\n", mname(ord[i].m), 2.0 / ord[i].n, e1, e2, e1 / e2, log(e1 / e2) / log(2.0));
    }
    out("\nEULER: first order; RK4 (linear rate between samples): fourth; EXACT with the cubic "
        "reconstruction: second (one-sample, the non-commutativity it ignores).\n");
    out("\n%s\n", fails ? "SOME TARGETS FAILED" : "All targets met.");
    if (md) fclose(md);
    return fails ? 1 : 0;
}
