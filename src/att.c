/* The strapdown attitude integrator (seed 4.4, ../reference/CONING.md):
 * q_nb(t+h) = q_nb(t) (x) Q(phi), applied additively on a double-float
 * quaternion. Delta-angle and rate inputs, five methods, rate-to-increment
 * reconstruction. See att.h for the conventions. */
#include <float.h>
#include <math.h>
#include "versor/att.h"
#include "versor/quat.h"
#include "versor/vec3.h"

enum { INPUT_NONE, INPUT_DTHETA, INPUT_RATE };

#define MAX_STEP2 (VSR_ATT_MAX_STEP * VSR_ATT_MAX_STEP)
/* Neighbouring spacings further apart than this ratio drop the cubic's far node. */
#define RECON_RATIO 8.0f

/* *hi + *lo += d with the rounding error of hi + d kept in lo (Knuth's
 * TwoSum: no ordering of |hi|, |d| needed; additions only, so FMA
 * contraction cannot touch it). */
static inline void acc(float *hi, float *lo, float d)
{
    float s = *hi + d;
    float bp = s - *hi;
    float ap = s - bp;
    *lo += (*hi - ap) + (d - bp);
    *hi = s;
}

/* q_hi + q_lo += d, component-wise. */
static inline void acc_quat(vsr_att *s, vsr_quat d)
{
    acc(&s->q_hi.w, &s->q_lo.w, d.w);
    acc(&s->q_hi.x, &s->q_lo.x, d.x);
    acc(&s->q_hi.y, &s->q_lo.y, d.y);
    acc(&s->q_hi.z, &s->q_lo.z, d.z);
}

/* Scale q_hi + q_lo to unit norm by adding c q (c = 1/|q| - 1): a scaling
 * cannot rotate, and the add keeps the direction to double-float precision.
 * Folds q_lo into q_hi first so that |q_lo| <= ulp(q_hi)/2 again. */
static void renormalize(vsr_att *s)
{
    vsr_quat h = s->q_hi, l = s->q_lo;
    s->q_hi = vsr_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
    s->q_lo = s->q_hi;
    acc_quat(s, h);
    acc_quat(s, l);
    h = s->q_hi; l = s->q_lo;
    float d = (vsr_quat_dot(h, h) - 1.0f) + 2.0f * vsr_quat_dot(h, l);
    float c;
    if (fabsf(d) < 1e-2f) c = d * (-0.5f + 0.375f * d);   /* (1+d)^-1/2 - 1; next term 5/16 d^3 */
    else c = 1.0f / sqrtf(1.0f + d) - 1.0f;
    acc_quat(s, vsr_quat_scale(h, c));
    s->since_renorm = 0;
}

/* Commit one update: q_nb <- q_nb (x) (1 + e), e = Q(phi) - 1 or the RK4 /
 * Euler increment. */
static void commit(vsr_att *s, vsr_quat e)
{
    acc_quat(s, vsr_quat_mul(s->q_hi, e));
    s->since_renorm++;
    if (s->method == VSR_ATT_EULER || s->method == VSR_ATT_RK4 || s->since_renorm >= VSR_ATT_RENORM_EVERY)
        renormalize(s);
}

static inline vsr_vec3 v3(float x, float y, float z) { return vsr_vec3_make(x, y, z); }
static inline vsr_vec3 vmad(vsr_vec3 a, vsr_vec3 b, float k)   /* a + k b */
{ return v3(a.x + k * b.x, a.y + k * b.y, a.z + k * b.z); }

/* Two-sample rotation vector a + b + (2/3) a x b (CONING.md). */
static inline vsr_vec3 coning2(vsr_vec3 a, vsr_vec3 b)
{ return vmad(vsr_vec3_add(a, b), vsr_vec3_cross(a, b), 2.0f / 3.0f); }

/* Three-sample rotation vector (Lee 1990 / Ignagni "algorithm E"):
 * a + b + c + (9/20) a x c + (27/40) b x (c - a). */
static inline vsr_vec3 coning3(vsr_vec3 a, vsr_vec3 b, vsr_vec3 c)
{
    vsr_vec3 p = vsr_vec3_add(vsr_vec3_add(a, b), c);
    p = vmad(p, vsr_vec3_cross(a, c), 9.0f / 20.0f);
    return vmad(p, vsr_vec3_cross(b, vsr_vec3_sub(c, a)), 27.0f / 40.0f);
}

/* (1 + p) (x) (0, v) for a small quaternion p and vector v. */
static inline vsr_quat one_plus_mul(vsr_quat p, vsr_vec3 v)
{
    vsr_quat pv = vsr_quat_mul(p, vsr_quat_from_vec3(v));
    return vsr_quat_make(pv.w, pv.x + v.x, pv.y + v.y, pv.z + v.z);
}

/* One RK4 step of dq/dt = ½ q (x) (0, w(t)) from q = 1 (seed 4.4), the rate
 * given as angles over the whole step: w0, wm, w1 = w(0) T, w(T/2) T, w(T) T.
 * Returns q(T) - 1; the ODE is linear, so q (x) this is the step from any q. */
static vsr_quat rk4_increment(vsr_vec3 w0, vsr_vec3 wm, vsr_vec3 w1)
{
    vsr_vec3 h0 = vsr_vec3_scale(w0, 0.5f), hm = vsr_vec3_scale(wm, 0.5f), h1 = vsr_vec3_scale(w1, 0.5f);
    vsr_quat k1 = vsr_quat_from_vec3(h0);
    vsr_quat k2 = one_plus_mul(vsr_quat_scale(k1, 0.5f), hm);
    vsr_quat k3 = one_plus_mul(vsr_quat_scale(k2, 0.5f), hm);
    vsr_quat k4 = one_plus_mul(k3, h1);
    vsr_quat m = vsr_quat_add(vsr_quat_add(k1, k4), vsr_quat_scale(vsr_quat_add(k2, k3), 2.0f));
    return vsr_quat_scale(m, 1.0f / 6.0f);
}

/* The rotation vector from the committed attitude to the end of the
 * increments held in the open interval (0, 1 or 2 of them). */
static vsr_vec3 open_phi(const vsr_att *s)
{
    if (s->n_dth == 0) return v3(0.0f, 0.0f, 0.0f);
    if (s->n_dth == 1) return s->dth[0];
    return coning2(s->dth[0], s->dth[1]);
}

/* One increment through the method's update (the common path of both inputs;
 * the input is already checked). Leaves phi_pend = the open interval. */
static void feed(vsr_att *s, vsr_vec3 d)
{
    switch (s->method) {
    case VSR_ATT_EULER:
        commit(s, vsr_quat_from_vec3(vsr_vec3_scale(d, 0.5f)));
        break;
    case VSR_ATT_RK4:
        if (s->n_dth == 0) { s->dth[0] = d; s->n_dth = 1; break; }
        /* The linear rate w(t) = a + b t whose integrals over the two samples
         * are dth[0] and d gives w(0) 2h = 3 d1 - d2, w(h) 2h = d1 + d2,
         * w(2h) 2h = 3 d2 - d1. */
        commit(s, rk4_increment(vsr_vec3_sub(vsr_vec3_scale(s->dth[0], 3.0f), d),
                                vsr_vec3_add(s->dth[0], d),
                                vsr_vec3_sub(vsr_vec3_scale(d, 3.0f), s->dth[0])));
        s->n_dth = 0;
        break;
    case VSR_ATT_CONING2:
        if (s->n_dth == 0) { s->dth[0] = d; s->n_dth = 1; break; }
        commit(s, vsr_rotvec_expm1(coning2(s->dth[0], d)));
        s->n_dth = 0;
        break;
    case VSR_ATT_CONING3:
        if (s->n_dth < 2) { s->dth[s->n_dth++] = d; break; }
        commit(s, vsr_rotvec_expm1(coning3(s->dth[0], s->dth[1], d)));
        s->n_dth = 0;
        break;
    default:   /* VSR_ATT_EXACT */
        commit(s, vsr_rotvec_expm1(d));
        break;
    }
    s->phi_pend = open_phi(s);
    s->pend = s->n_dth != 0;
}

void vsr_att_init_recon(vsr_att *s, vsr_quat q0, vsr_att_method method, vsr_att_recon recon)
{
    vsr_att z = {0};
    *s = z;
    s->method = (uint8_t)(method <= VSR_ATT_CONING3 ? method : VSR_ATT_EXACT);
    s->recon = (uint8_t)(recon == VSR_ATT_RECON_TRAPEZOID ? recon : VSR_ATT_RECON_CUBIC);
    s->q0_ok = vsr_quat_is_finite(q0) && vsr_quat_norm(q0) > 0.0f;
    s->q_hi = s->q0_ok ? vsr_quat_normalize(q0) : vsr_quat_identity();
    s->input = INPUT_NONE;
}

void vsr_att_init(vsr_att *s, vsr_quat q0, vsr_att_method method)
{
    vsr_att_init_recon(s, q0, method, VSR_ATT_RECON_CUBIC);
}

/* --- rate reconstruction --------------------------------------------------- */

/* The rate samples' history: w_hist[3] is the newest (t[k]), dt_hist[2] =
 * t[k] - t[k-1]. */
static void push_rate(vsr_att *s, vsr_vec3 w, float dt)
{
    s->w_hist[0] = s->w_hist[1]; s->w_hist[1] = s->w_hist[2]; s->w_hist[2] = s->w_hist[3];
    s->w_hist[3] = w;
    s->dt_hist[0] = s->dt_hist[1]; s->dt_hist[1] = s->dt_hist[2];
    s->dt_hist[2] = dt;
    if (s->n_rate < 4u) s->n_rate++;
}

static inline bool ratio_ok(float ratio) { return ratio >= 1.0f / RECON_RATIO && ratio <= RECON_RATIO; }

/* Integral over [t_b, t_c] (length h) of the polynomial through the rate
 * samples b, c and, when given, a (p h before b) and d (r h after c): the
 * trapezoid plus divided-difference corrections (Newton form in units of h),
 * written with differences so that a constant rate gives exactly w h.
 * Uniform spacing: h/24 (-a + 13 b + 13 c - d); without a or d the quadratic
 * h/12 (5 b + 8 c - d) or h/12 (-a + 8 b + 5 c). */
static vsr_vec3 interval_integral(const vsr_vec3 *a, vsr_vec3 b, vsr_vec3 c, const vsr_vec3 *d,
                                  float h, float p, float r)
{
    vsr_vec3 d1bc = vsr_vec3_sub(c, b);
    vsr_vec3 in = vsr_vec3_scale(vsr_vec3_add(b, c), 0.5f);
    vsr_vec3 d2abc = v3(0.0f, 0.0f, 0.0f), d2bcd = d2abc;
    if (a) d2abc = vsr_vec3_scale(vsr_vec3_sub(d1bc, vsr_vec3_scale(vsr_vec3_sub(b, *a), 1.0f / p)), 1.0f / (1.0f + p));
    if (d) d2bcd = vsr_vec3_scale(vsr_vec3_sub(vsr_vec3_scale(vsr_vec3_sub(*d, c), 1.0f / r), d1bc), 1.0f / (1.0f + r));
    if (a && d) {
        vsr_vec3 d3 = vsr_vec3_scale(vsr_vec3_sub(d2bcd, d2abc), 1.0f / (1.0f + p + r));
        in = vmad(vmad(in, d2abc, -1.0f / 6.0f), d3, -(1.0f / 12.0f + p * (1.0f / 6.0f)));
    } else if (a) {
        in = vmad(in, d2abc, -1.0f / 6.0f);
    } else if (d) {
        in = vmad(in, d2bcd, -1.0f / 6.0f);
    }
    return vsr_vec3_scale(in, h);
}

/* The increment of the newest interval [t[k-1], t[k]] from what is known now
 * (quadratic through three samples; trapezoid with two). */
static vsr_vec3 newest_interval(const vsr_att *s)
{
    const vsr_vec3 *w = s->w_hist;
    float h = s->dt_hist[2];
    if (s->n_rate >= 3u) {
        float p = s->dt_hist[1] / h;
        if (ratio_ok(p)) return interval_integral(&w[1], w[2], w[3], NULL, h, p, 1.0f);
    }
    return interval_integral(NULL, w[2], w[3], NULL, h, 1.0f, 1.0f);
}

/* RECON_CUBIC after the newest sample: the now final increment of
 * [t[k-2], t[k-1]] (cubic through samples k-3..k), or nothing yet. */
static bool cubic_final(const vsr_att *s, vsr_vec3 *out)
{
    const vsr_vec3 *w = s->w_hist;
    if (s->n_rate < 3u) return false;
    float h = s->dt_hist[1];
    float r = s->dt_hist[2] / h;
    const vsr_vec3 *d = ratio_ok(r) ? &w[3] : NULL;
    const vsr_vec3 *a = NULL;
    float p = 1.0f;
    if (s->n_rate >= 4u) {
        p = s->dt_hist[0] / h;
        if (ratio_ok(p)) a = &w[0];
    }
    if (!d) r = 1.0f;
    *out = interval_integral(a, w[1], w[2], d, h, p, r);
    return true;
}

/* Composition of two rotation vectors to second order, a then b:
 * a + b + ½ a x b (the rest is bounded and never accumulated). */
static inline vsr_vec3 compose2(vsr_vec3 a, vsr_vec3 b)
{ return vmad(vsr_vec3_add(a, b), vsr_vec3_cross(a, b), 0.5f); }

/* Leaving rate input: make the provisional newest interval final. */
static void end_rate_input(vsr_att *s)
{
    if (s->recon == VSR_ATT_RECON_CUBIC && s->n_rate >= 2u &&
        s->method != VSR_ATT_EULER && s->method != VSR_ATT_RK4)
        feed(s, newest_interval(s));
    s->n_rate = 0;
}

/* --- public entry points --------------------------------------------------- */

void vsr_att_add_dtheta(vsr_att *s, vsr_vec3 dtheta)
{
    float n2 = vsr_vec3_dot(dtheta, dtheta);
    if (!(n2 <= MAX_STEP2)) { s->rejected++; return; }   /* NaN, Inf, overflow, too large */
    if (s->input == INPUT_RATE) end_rate_input(s);
    s->input = INPUT_DTHETA;
    s->accepted++;
    feed(s, dtheta);
}

void vsr_att_add_rate(vsr_att *s, vsr_vec3 omega_b, float dt)
{
    float n2 = vsr_vec3_dot(omega_b, omega_b);
    if (!(dt > 0.0f && dt <= FLT_MAX) || !(n2 * dt * dt <= MAX_STEP2)) { s->rejected++; return; }
    s->input = INPUT_RATE;
    s->accepted++;
    vsr_vec3 w_prev = s->n_rate ? s->w_hist[3] : omega_b;   /* constant before the first sample */
    push_rate(s, omega_b, dt);
    switch (s->method) {
    case VSR_ATT_EULER:
        feed(s, vsr_vec3_scale(omega_b, dt));
        return;
    case VSR_ATT_RK4:
        /* One step per sample, rate linear between the two samples. Any open
         * two-sample delta-angle interval is closed first (mixed input). */
        if (s->n_dth) { commit(s, vsr_rotvec_expm1(s->dth[0])); s->n_dth = 0; }
        commit(s, rk4_increment(vsr_vec3_scale(w_prev, dt),
                                vsr_vec3_scale(vsr_vec3_add(w_prev, omega_b), 0.5f * dt),
                                vsr_vec3_scale(omega_b, dt)));
        s->pend = 0;
        return;
    default:
        break;
    }
    if (s->recon == VSR_ATT_RECON_TRAPEZOID || s->n_rate == 1u) {
        /* The first interval: rate constant before the first sample. */
        feed(s, s->n_rate == 1u ? vsr_vec3_scale(omega_b, dt) : interval_integral(NULL, w_prev, omega_b, NULL, dt, 1.0f, 1.0f));
        return;
    }
    vsr_vec3 fin;
    if (cubic_final(s, &fin)) feed(s, fin);
    /* Provisional newest interval: propagated by vsr_att_get, never committed. */
    s->phi_pend = compose2(open_phi(s), newest_interval(s));
    s->pend = 1;
}

vsr_quat vsr_att_get(const vsr_att *s)
{
    vsr_quat q = vsr_quat_add(s->q_hi, s->q_lo);
    if (!s->pend) return q;
    return vsr_quat_add(q, vsr_quat_mul(q, vsr_rotvec_expm1(s->phi_pend)));
}

uint32_t vsr_att_rejected(const vsr_att *s) { return s->rejected; }
uint32_t vsr_att_accepted(const vsr_att *s) { return s->accepted; }
bool vsr_att_q0_valid(const vsr_att *s) { return s->q0_ok != 0; }
