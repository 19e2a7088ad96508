/* The strapdown attitude integrator (seed 4.4, docs/coning.md):
 * q_nb(t+h) = q_nb(t) (x) Q(phi), applied additively on a double-float
 * quaternion. Delta-angle and rate inputs, five methods, rate-to-increment
 * reconstruction, jitter-aware coning coefficients. See att.h. */
#include <float.h>
#include <math.h>
#include "versor/att.h"
#include "versor/quat.h"
#include "versor/vec3.h"
#include "exact.h"

enum { INPUT_NONE, INPUT_DTHETA, INPUT_RATE };

#define MAX_STEP2 (VSR_ATT_MAX_STEP * VSR_ATT_MAX_STEP)
/* Neighbouring spacings further apart than this ratio drop the cubic's far node. */
#define RECON_RATIO 8.0f

/* Spacings h1/h2 close enough for the polynomial and coning weights. */
static inline bool ratio_ok(float ratio) { return ratio >= 1.0f / RECON_RATIO && ratio <= RECON_RATIO; }
/* Durations within 2^-20 (1e-6) of each other count as equal: exactly 1, no
 * division. A node's microsecond intervals differ from sample to sample only
 * by the ulp the float conversion carries on (1000 us is not a float), and
 * the true ratio is 1; treating them as unequal cost 17 divisions a sample. */
static inline bool same_dur(float a, float b) { return fabsf(a - b) <= b * 0x1p-20f; }
static inline float dur_ratio(float num, float den) { return same_dur(num, den) ? 1.0f : num / den; }
static inline bool is_one(float x) { return !(x < 1.0f || x > 1.0f); }

static inline vsr_vec3 v3(float x, float y, float z) { return vsr_vec3_make(x, y, z); }
static inline vsr_vec3 vmad(vsr_vec3 a, vsr_vec3 b, float k)   /* a + k b */
{ return v3(a.x + k * b.x, a.y + k * b.y, a.z + k * b.z); }

/* --- double-float accumulation -------------------------------------------- */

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

/* a + b, its rounding error added to *err (TwoSum per component). */
static inline vsr_vec3 vsum(vsr_vec3 a, vsr_vec3 b, vsr_vec3 *err)
{
    vsr_vec3 s = vsr_vec3_add(a, b);
    vsr_vec3 bp = vsr_vec3_sub(s, a);
    vsr_vec3 ap = vsr_vec3_sub(s, bp);
    *err = vsr_vec3_add(*err, vsr_vec3_add(vsr_vec3_sub(a, ap), vsr_vec3_sub(b, bp)));
    return s;
}

/* CONING2's measured renormalisation c (see commit_due): |c| < C_VALID is
 * valid (|q|^2 - 1 within 1 %), C_STALE marks it stale. */
#define C_VALID 5e-3f
#define C_STALE 1.0f

/* Scale q_hi + q_lo to unit norm by adding c q (c = 1/|q| - 1): a scaling
 * cannot rotate, and the add keeps the direction to double-float precision.
 * Folds q_lo into q_hi first so that |q_lo| <= ulp(q_hi)/2 again. Far from
 * unit (|q|^2 - 1 = d beyond 1e-2: an RK4 step near VSR_ATT_MAX_STEP can
 * reach |q| = 40) the rounding of c, times |q|, is left over: a second pass
 * takes that from a few 1e-6 to rounding level. */
VSR_NOINLINE static void renormalize(vsr_att *s)   /* out of line: see types.h */
{
    for (int pass = 0; pass < 2; pass++) {
        vsr_quat h = s->q_hi, l = s->q_lo;
        s->q_hi = vsr_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
        s->q_lo = s->q_hi;
        acc_quat(s, h);
        acc_quat(s, l);
        h = s->q_hi; l = s->q_lo;
        float d = (vsr_quat_dot(h, h) - 1.0f) + 2.0f * vsr_quat_dot(h, l);
        if (fabsf(d) < 1e-2f) {   /* (1+d)^-1/2 - 1; next term 5/16 d^3 */
            acc_quat(s, vsr_quat_scale(h, d * (-0.5f + 0.375f * d)));
            break;
        }
        acc_quat(s, vsr_quat_scale(h, 1.0f / VSR_SQRTF(1.0f + d) - 1.0f));
    }
    s->since_renorm = 0;
    s->renorm_c = C_STALE;
}

/* An update above 0.05 rad: the rounding of e = Q(phi) - 1, times |e|, would
 * add up over VSR_ATT_RENORM_EVERY updates to a few 1e-6 of |q| - 1 (fuzz
 * finding F7), so it is renormalised at once. Told by e.w = cos(|phi|/2) - 1
 * alone, which every update computes: one compare. (EULER's and RK4's e are
 * not of that form; they renormalise every update anyway.) */
#define BIG_STEP_W (-3.1249e-4f)   /* cos(0.025) - 1 */
static inline bool big_step(vsr_quat e) { return e.w < BIG_STEP_W; }

static inline void after_commit(vsr_att *s, vsr_quat e)
{
    s->since_renorm++;
    if (s->method == VSR_ATT_EULER || s->method == VSR_ATT_RK4 || s->since_renorm >= VSR_ATT_RENORM_EVERY ||
        big_step(e))
        renormalize(s);
}

/* Commit one update: q_nb <- q_nb (x) (1 + e), e = Q(phi) - 1 or the RK4 /
 * Euler increment. */
static void commit(vsr_att *s, vsr_quat e)
{
    acc_quat(s, vsr_quat_mul(s->q_hi, e));
    after_commit(s, e);
}

/* As commit, e having a known low vector part e_lo: q_hi (x) (0, e_lo) is
 * far below ulp(q_hi) and goes straight into q_lo. */
static void commit_split(vsr_att *s, vsr_quat e, vsr_vec3 e_lo)
{
    acc_quat(s, vsr_quat_mul(s->q_hi, e));
    vsr_quat d = vsr_quat_mul(s->q_hi, vsr_quat_from_vec3(e_lo));
    s->q_lo = vsr_quat_add(s->q_lo, d);
    after_commit(s, e);
}

/* Q(phi + phi_lo) - 1 = e + (0, e_lo): the series of vsr_rotvec_expm1 with the
 * rounding of f = sin(n/2)/n and of f phi recovered (Fast2Sum, vsr_prod_err), so that
 * a constant increment does not repeat the same rounding every sample. */
static void expm1_split(vsr_vec3 phi, vsr_vec3 phi_lo, vsr_quat *e, vsr_vec3 *e_lo)
{
    float n2 = vsr_vec3_dot(phi, phi);
    if (!(n2 < 0.09f)) {                           /* steps this large do not repeat by the million */
        *e = vsr_rotvec_expm1_large(phi);
        *e_lo = v3(0.0f, 0.0f, 0.0f);
        return;
    }
    float t = n2 * (-1.0f / 48.0f + n2 * (1.0f / 3840.0f));
    float f = 0.5f + t;
    float f_lo = t - (f - 0.5f);                     /* Fast2Sum: 0.5 > |t|, f - 0.5 exact */
    e->w = n2 * (-0.125f + n2 * (1.0f / 384.0f - n2 * (1.0f / 46080.0f)));
    e->x = f * phi.x; e->y = f * phi.y; e->z = f * phi.z;
    e_lo->x = vsr_prod_err(f, phi.x, e->x) + (f_lo * phi.x + f * phi_lo.x);
    e_lo->y = vsr_prod_err(f, phi.y, e->y) + (f_lo * phi.y + f * phi_lo.y);
    e_lo->z = vsr_prod_err(f, phi.z, e->z) + (f_lo * phi.z + f * phi_lo.z);
}

/* --- update algorithms ------------------------------------------------------ */

/* Two-sample rotation vector a + b + k a x b, k = 2/3 for equal durations
 * (docs/coning.md), T^2 / (6 h1 h2) for durations h1, h2 (exact for a linear rate;
 * it is the 2/3 of any spacing). */
static inline vsr_vec3 coning2(vsr_vec3 a, vsr_vec3 b, float k)
{ return vmad(vsr_vec3_add(a, b), vsr_vec3_cross(a, b), k); }

/* Three-sample cross-product weights k12, k13, k23 of
 * a + b + c + k12 a x b + k13 a x c + k23 b x c. Equal durations: Lee 1990 /
 * Ignagni's (27/40, 9/20, 27/40), i.e. (9/20) a x c + (27/40) b x (c - a).
 * Durations h1, h2, h3: the weights closest to those (least change) that
 * still cancel pure coning to order (W h)^3 and (W h)^5, the two orders the
 * equal-duration set cancels; so jitter costs almost nothing. */
static void coning3_weights(float h1, float h2, float h3, float k[3])
{
    k[0] = 27.0f / 40.0f; k[1] = 9.0f / 20.0f; k[2] = 27.0f / 40.0f;
    if (!(h1 > 0.0f && h2 > 0.0f && h3 > 0.0f) || (same_dur(h1, h2) && same_dur(h3, h2))) return;
    /* u = h / mean(h) through ratios to h2: no sum of durations (F13) */
    float q1 = h1 / h2, q3 = h3 / h2, ib = 3.0f / (q1 + 1.0f + q3);
    float u1 = q1 * ib, u2 = ib, u3 = q3 * ib;
    if (!(ratio_ok(u1) && ratio_ok(u2) && ratio_ok(u3))) return;   /* no meaningful coning weights */
    /* Axial coning product of a_i x a_j, orders W^3 (A0) and W^5 (A1), and the
     * exact correction (b0, b1), in units of the mean duration. */
    float a0[3] = { 0.5f * u1 * u2 * (u1 + u2), 0.5f * u1 * u3 * (u1 + 2.0f * u2 + u3), 0.5f * u2 * u3 * (u2 + u3) };
    float a1[3] = { -(1.0f / 24.0f) * a0[0] * 2.0f * (u1 * u1 + u1 * u2 + u2 * u2),
                    -(1.0f / 24.0f) * a0[1] * 2.0f * (u1 * u1 + 2.0f * u1 * u2 + u1 * u3 + 2.0f * u2 * u2 + 2.0f * u2 * u3 + u3 * u3),
                    -(1.0f / 24.0f) * a0[2] * 2.0f * (u2 * u2 + u2 * u3 + u3 * u3) };
    float r0 = 9.0f / 4.0f, r1 = -243.0f / 240.0f;
    float m00 = 0.0f, m01 = 0.0f, m11 = 0.0f;
    for (int i = 0; i < 3; i++) {
        r0 -= a0[i] * k[i]; r1 -= a1[i] * k[i];
        m00 += a0[i] * a0[i]; m01 += a0[i] * a1[i]; m11 += a1[i] * a1[i];
    }
    float det = m00 * m11 - m01 * m01;
    if (!(det > 1e-6f * m00 * m11)) return;            /* cannot happen for positive h; stay safe */
    float l0 = (m11 * r0 - m01 * r1) / det, l1 = (m00 * r1 - m01 * r0) / det;
    for (int i = 0; i < 3; i++) k[i] += a0[i] * l0 + a1[i] * l1;
}

/* Equal durations, two cross products: a + b + c + (9/20) a x c + (27/40) b x (c - a). */
static inline vsr_vec3 coning3_equal(vsr_vec3 a, vsr_vec3 b, vsr_vec3 c)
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

/* RK4 over two increments d1, d2 (durations h1, h2; 0 = equal) on the linear
 * rate whose integrals over the two samples are d1 and d2. Equal durations:
 * w(0) T = 3 d1 - d2, w(T/2) T = d1 + d2, w(T) T = 3 d2 - d1. Otherwise in
 * the ratio rho = h1 / h2 only (T / h1 = (1 + rho) / rho, T / h2 = 1 + rho,
 * h1 / T = rho / (1 + rho)): no sum or product of durations, which
 * overflows near FLT_MAX and underflows among subnormals (fuzz finding F13). */
static vsr_quat rk4_two(vsr_vec3 d1, vsr_vec3 d2, float h1, float h2)
{
    float rho = h1 > 0.0f && h2 > 0.0f ? h1 / h2 : 0.0f;
    if (!ratio_ok(rho))
        return rk4_increment(vsr_vec3_sub(vsr_vec3_scale(d1, 3.0f), d2), vsr_vec3_add(d1, d2),
                             vsr_vec3_sub(vsr_vec3_scale(d2, 3.0f), d1));
    /* means r1 = d1/h1, r2 = d2/h2; w = a + b t, b = 2 (r2 - r1)/T, a = r1 - b h1/2 */
    float s = 1.0f + rho;
    vsr_vec3 r1 = vsr_vec3_scale(d1, s / rho), r2 = vsr_vec3_scale(d2, s);     /* r T */
    vsr_vec3 bt = vsr_vec3_scale(vsr_vec3_sub(r2, r1), 2.0f);                   /* b T^2 */
    vsr_vec3 w0 = vmad(r1, bt, -0.5f * (rho / s));
    return rk4_increment(w0, vmad(w0, bt, 0.5f), vsr_vec3_add(w0, bt));
}

/* --- the open interval ------------------------------------------------------ */

/* The rotation vector from the committed attitude to the end of the
 * increments held in the open interval (0, 1 or 2 of them). */
static vsr_vec3 open_phi(const vsr_att *s)
{
    if (s->n_dth == 0) return v3(0.0f, 0.0f, 0.0f);
    if (s->n_dth == 1) return s->dth[0];
    return coning2(s->dth[0], s->dth[1], 2.0f / 3.0f);
}

static inline void hold(vsr_att *s, vsr_vec3 d, vsr_vec3 lo, float dur)
{
    s->dth[s->n_dth] = d; s->dth_lo[s->n_dth] = lo; s->dth_dur[s->n_dth] = dur;
    s->n_dth++;
}

/* One increment d (+ low part lo) of duration dur (0: unknown, equal
 * durations assumed) through the method's update; the input is checked.
 * dur > 0 selects the compensated and jitter-aware path (rate input,
 * vsr_att_add_dtheta_dt); dur == 0 the lean one. Leaves phi_pend = the
 * open interval. */
static void feed(vsr_att *s, vsr_vec3 d, vsr_vec3 lo, float dur)
{
    vsr_quat e;
    vsr_vec3 e_lo;
    bool precise = dur > 0.0f;
    switch (s->method) {
    case VSR_ATT_EULER:
        commit_split(s, vsr_quat_from_vec3(vsr_vec3_scale(d, 0.5f)), vsr_vec3_scale(lo, 0.5f));
        break;
    case VSR_ATT_RK4:
        if (s->n_dth == 0) { hold(s, d, lo, dur); break; }
        commit(s, rk4_two(s->dth[0], d, s->dth_dur[0], dur));
        s->n_dth = 0;
        break;
    case VSR_ATT_CONING2:
        if (s->n_dth == 0) { hold(s, d, lo, dur); break; }
        s->n_dth = 0;
        {
            /* equal intervals (the usual case: no division), else the
             * jitter-aware weight (h1 + h2)^2 / (6 h1 h2) */
            float h1 = s->dth_dur[0], k = 2.0f / 3.0f;
            bool equal = same_dur(h1, dur);
            float rho = precise && !equal ? h1 / dur : 1.0f;
            if (!(precise && ratio_ok(rho))) {              /* the lean path: no division, no trig */
                commit(s, vsr_rotvec_expm1(coning2(s->dth[0], d, k)));
            } else {
                /* (h1 + h2)^2 / (6 h1 h2) in the ratio alone: no overflow or
                 * underflow at extreme durations (F13) */
                if (!equal) k = (1.0f + rho) * (1.0f + rho) / (6.0f * rho);
                vsr_vec3 err = vsr_vec3_add(s->dth_lo[0], lo);
                vsr_vec3 phi = vsum(s->dth[0], d, &err);
                phi = vsum(phi, vsr_vec3_scale(vsr_vec3_cross(s->dth[0], d), k), &err);
                expm1_split(phi, err, &e, &e_lo);
                commit_split(s, e, e_lo);
            }
        }
        break;
    case VSR_ATT_CONING3:
        if (s->n_dth < 2) { hold(s, d, lo, dur); break; }
        s->n_dth = 0;
        {
            if (!precise) {                                 /* the hot path */
                commit(s, vsr_rotvec_expm1(coning3_equal(s->dth[0], s->dth[1], d)));
            } else {
                float k[3];
                coning3_weights(s->dth_dur[0], s->dth_dur[1], dur, k);
                vsr_vec3 a = s->dth[0], b = s->dth[1];
                vsr_vec3 err = vsr_vec3_add(vsr_vec3_add(s->dth_lo[0], s->dth_lo[1]), lo);
                vsr_vec3 phi = vsum(vsum(a, b, &err), d, &err);
                vsr_vec3 cr = vsr_vec3_scale(vsr_vec3_cross(a, b), k[0]);
                cr = vmad(cr, vsr_vec3_cross(a, d), k[1]);
                cr = vmad(cr, vsr_vec3_cross(b, d), k[2]);
                phi = vsum(phi, cr, &err);
                expm1_split(phi, err, &e, &e_lo);
                commit_split(s, e, e_lo);
            }
        }
        break;
    default:   /* VSR_ATT_EXACT */
        if (!precise) { commit(s, vsr_rotvec_expm1(d)); break; }
        expm1_split(d, lo, &e, &e_lo);
        commit_split(s, e, e_lo);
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
    s->renorm_c = C_STALE;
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


/* Mean rate over [t_b, t_c] (length h) of the polynomial through the rate
 * samples b, c and, when given, a (p h before b) and d (r h after c): the
 * trapezoid plus divided-difference corrections (Newton form in units of h),
 * written with differences so that a constant rate gives exactly w.
 * Times h, uniform spacing: h/24 (-a + 13 b + 13 c - d); without a or d the
 * quadratic h/12 (5 b + 8 c - d) or h/12 (-a + 8 b + 5 c). */
static vsr_vec3 interval_mean(const vsr_vec3 *a, vsr_vec3 b, vsr_vec3 c, const vsr_vec3 *d, float p, float r)
{
    vsr_vec3 d1bc = vsr_vec3_sub(c, b);
    vsr_vec3 in = vsr_vec3_scale(vsr_vec3_add(b, c), 0.5f);
    vsr_vec3 d2abc = v3(0.0f, 0.0f, 0.0f), d2bcd = d2abc;
    bool eq = is_one(p) && is_one(r);   /* equal spacing: the weights are constants */
    if (a) d2abc = vsr_vec3_scale(vsr_vec3_sub(d1bc, vsr_vec3_scale(vsr_vec3_sub(b, *a), eq ? 1.0f : 1.0f / p)),
                                  eq ? 0.5f : 1.0f / (1.0f + p));
    if (d) d2bcd = vsr_vec3_scale(vsr_vec3_sub(vsr_vec3_scale(vsr_vec3_sub(*d, c), eq ? 1.0f : 1.0f / r), d1bc),
                                  eq ? 0.5f : 1.0f / (1.0f + r));
    if (a && d) {
        vsr_vec3 d3 = vsr_vec3_scale(vsr_vec3_sub(d2bcd, d2abc), eq ? 1.0f / 3.0f : 1.0f / (1.0f + p + r));
        in = vmad(vmad(in, d2abc, -1.0f / 6.0f), d3, -(1.0f / 12.0f + p * (1.0f / 6.0f)));
    } else if (a) {
        in = vmad(in, d2abc, -1.0f / 6.0f);
    } else if (d) {
        in = vmad(in, d2bcd, -1.0f / 6.0f);
    }
    return in;
}

/* mean h = hi + lo exactly (vsr_prod_err: the product's rounding error). */
static inline vsr_vec3 times_split(vsr_vec3 mean, float h, vsr_vec3 *lo)
{
    vsr_vec3 hi = vsr_vec3_scale(mean, h);
    *lo = v3(vsr_prod_err(mean.x, h, hi.x), vsr_prod_err(mean.y, h, hi.y), vsr_prod_err(mean.z, h, hi.z));
    return hi;
}

/* The increment mean h of an interval, or own h if that exceeds
 * VSR_ATT_MAX_STEP: own is the rate of the sample closing the interval,
 * whose |own| h was checked on arrival. Only rates that jump by orders of
 * magnitude between samples get there; it keeps every increment bounded. */
static vsr_vec3 increment(vsr_vec3 mean, vsr_vec3 own, float h, vsr_vec3 *lo)
{
    vsr_vec3 d = times_split(mean, h, lo);
    if (vsr_vec3_dot(d, d) <= MAX_STEP2) return d;
    return times_split(own, h, lo);
}

/* Mean rate over the newest interval [t[k-1], t[k]] from what is known now,
 * n_rate >= 3 (rate_pending's last case): quadratic through the three newest
 * samples, trapezoid next to a gap. */
static vsr_vec3 newest_mean(const vsr_att *s)
{
    const vsr_vec3 *w = s->w_hist;
    float p = dur_ratio(s->dt_hist[1], s->dt_hist[2]);
    if (ratio_ok(p)) return interval_mean(&w[1], w[2], w[3], NULL, p, 1.0f);
    return interval_mean(NULL, w[2], w[3], NULL, 1.0f, 1.0f);
}

/* RECON_CUBIC, n_rate >= 3: mean rate over [t[k-2], t[k-1]], now final
 * (cubic through samples k-3..k; quadratic at the start or next to a gap). */
static vsr_vec3 cubic_final_mean(const vsr_att *s)
{
    const vsr_vec3 *w = s->w_hist;
    float h = s->dt_hist[1];
    float r = dur_ratio(s->dt_hist[2], h), p = 1.0f;
    const vsr_vec3 *d = ratio_ok(r) ? &w[3] : NULL;
    const vsr_vec3 *a = NULL;
    if (s->n_rate >= 4u) {
        p = dur_ratio(s->dt_hist[0], h);
        if (ratio_ok(p)) a = &w[0];
    }
    return interval_mean(a, w[1], w[2], d, a ? p : 1.0f, d ? r : 1.0f);
}

/* The first interval, [t0, t1] before the first sample, which has no sample
 * at its start: the polynomial through the first samples extrapolated back.
 * n_rate == 2 (provisional): the line through samples 1, 2; n_rate == 3
 * (final): the quadratic through 1, 2, 3, uniform h/12 (23 w1 - 16 w2 + 5 w3).
 * Constant w1 next to a gap. */
static vsr_vec3 first_mean(const vsr_att *s)
{
    const vsr_vec3 *w = s->w_hist + (s->n_rate == 2u ? 1 : 0);     /* w[1], w[2], w[3]: samples 1, 2, 3 */
    const float *dt = s->dt_hist + (s->n_rate == 2u ? 1 : 0);      /* dt[0] = t1 - t0, dt[1], dt[2] */
    float p = dur_ratio(dt[0], dt[1]);
    if (!ratio_ok(p)) return w[1];
    vsr_vec3 d1 = vsr_vec3_sub(w[2], w[1]);
    vsr_vec3 m = vmad(w[1], d1, -0.5f * p);
    if (s->n_rate == 2u) return m;
    float r = dur_ratio(dt[2], dt[1]);
    if (!ratio_ok(r)) return m;
    vsr_vec3 d2 = vsr_vec3_scale(vsr_vec3_sub(vsr_vec3_scale(vsr_vec3_sub(w[3], w[2]), is_one(r) ? 1.0f : 1.0f / r), d1),
                                 is_one(r) ? 0.5f : 1.0f / (1.0f + r));
    return vmad(m, d2, p * (p * (1.0f / 3.0f) + 0.5f));
}

/* Composition of two rotation vectors to second order, a then b:
 * a + b + ½ a x b (the rest is bounded and never accumulated). */
static inline vsr_vec3 compose2(vsr_vec3 a, vsr_vec3 b)
{ return vmad(vsr_vec3_add(a, b), vsr_vec3_cross(a, b), 0.5f); }

/* RECON_CUBIC: the increments not final yet, in time order (0, 1 or 2). */
static int rate_pending(const vsr_att *s, vsr_vec3 d[2], vsr_vec3 lo[2], float dur[2])
{
    const vsr_vec3 *w = s->w_hist;
    if (s->n_rate == 0u) return 0;
    if (s->n_rate == 1u) { d[0] = times_split(w[3], s->dt_hist[2], &lo[0]); dur[0] = s->dt_hist[2]; return 1; }
    if (s->n_rate == 2u) {
        d[0] = increment(first_mean(s), w[2], s->dt_hist[1], &lo[0]); dur[0] = s->dt_hist[1];
        d[1] = increment(interval_mean(NULL, w[2], w[3], NULL, 1.0f, 1.0f), w[3], s->dt_hist[2], &lo[1]);
        dur[1] = s->dt_hist[2];
        return 2;
    }
    d[0] = increment(newest_mean(s), w[3], s->dt_hist[2], &lo[0]); dur[0] = s->dt_hist[2];
    return 1;
}

/* Leaving rate input: make the provisional intervals final. */
static void end_rate_input(vsr_att *s)
{
    if (s->recon == VSR_ATT_RECON_CUBIC && s->method != VSR_ATT_EULER && s->method != VSR_ATT_RK4) {
        vsr_vec3 d[2], lo[2];
        float dur[2];
        int n = rate_pending(s, d, lo, dur);
        for (int i = 0; i < n; i++) feed(s, d[i], lo[i], dur[i]);
    }
    s->n_rate = 0;
}

/* --- public entry points --------------------------------------------------- */

/* Checks a delta-angle sample and counts it; after_rate: the input may be
 * rates so far (then their interval is closed first). */
static VSR_ALWAYS_INLINE bool take_dtheta(vsr_att *s, vsr_vec3 dtheta, bool after_rate)
{
    float n2 = vsr_vec3_dot(dtheta, dtheta);
    if (!(n2 <= MAX_STEP2)) { s->rejected++; return false; }   /* NaN, Inf, overflow, too large */
    if (after_rate && s->input == INPUT_RATE) end_rate_input(s);
    s->input = INPUT_DTHETA;
    s->accepted++;
    return true;
}

/* Any method, any previous input: checks, then the common path, given three
 * floats (see add_dtheta_any). after_rate: the input may be rates so far. */
static VSR_ALWAYS_INLINE void add_dtheta_floats(vsr_att *s, float x, float y, float z, bool after_rate)
{
    vsr_vec3 dtheta = v3(x, y, z);
    if (take_dtheta(s, dtheta, after_rate)) feed(s, dtheta, v3(0.0f, 0.0f, 0.0f), 0.0f);
}

/* The first delta-angle sample after rate samples: the rate interval is
 * closed first (a call the sample has to be kept across). */
VSR_COLD static void add_dtheta_after_rate(vsr_att *s, float x, float y, float z)
{
    add_dtheta_floats(s, x, y, z, true);
}

/* Any method, any previous input but rates. Out of line and given three
 * floats, so that vsr_att_add_dtheta's hot path needs no stack copy of the
 * sample; the switch from rate input apart, so that this one makes no call
 * before feed's (and keeps the sample in registers). */
VSR_NOINLINE static void add_dtheta_any(vsr_att *s, float x, float y, float z)
{
    add_dtheta_floats(s, x, y, z, false);
}

/* --- CONING2's split update (vsr_att_add_dtheta's hot path) ---------------
 * The second sample of a pair computes the update d_due = q_hi (x) e,
 * e = Q(phi) - 1, and the next sample adds it to q_hi + q_lo, so that
 * neither sample does the whole update; vsr_att_get adds it meanwhile.
 * due: 0 none, DUE_ADD pending, DUE_BIG pending and above 0.05 rad (F7:
 * renormalised at once, as after_commit does). The periodic renormalisation
 * is split too: the commit that brings since_renorm to
 * VSR_ATT_RENORM_EVERY - 1 measures c = 1/|q| - 1 (renorm_c), the next one
 * applies it (commit_due_slow). renorm_c is C_STALE otherwise: from init,
 * and after every renormalisation. Any other commit after the measurement
 * brings since_renorm to VSR_ATT_RENORM_EVERY and renormalises; one that
 * brings it to VSR_ATT_RENORM_EVERY - 1 instead leaves no measurement, and
 * the next commit_due finds it stale (as it finds a c of a |q| not within
 * 1 % of 1, not seen): renormalize does the job then. */
enum { DUE_ADD = 1, DUE_BIG = 2 };
#define BIG_PHI2 (0.05f * 0.05f)   /* |phi|^2 of a step above 0.05 rad */

/* *hi + *lo += d by Fast2Sum: the rounding error of hi + d is exact when
 * |hi| >= |d| (Dekker), the usual case: |d| is about |phi| / 2 and hi a
 * component of a unit quaternion. Otherwise (a component within |d| of
 * zero) it is within 2^-24 |d|, the size of d's own rounding. */
static inline void acc_fast(float *hi, float *lo, float d)
{
    float s = *hi + d;
    *lo += d - (s - *hi);
    *hi = s;
}

/* The same with q_lo folded into d already: *lo becomes the error alone. */
static inline void set_fast(float *hi, float *lo, float d)
{
    float s = *hi + d;
    *lo = d - (s - *hi);
    *hi = s;
}

/* commit_due's other cases. The renormalisation measured one commit
 * earlier rides on the add: (1 + c)(q + d) = q + d + c (q + d), with q_lo
 * folded into the sum (|q_lo| <= ulp(q_hi) / 2 again). A big step, a
 * measurement another update has made stale, or a |q| not within 1 % of 1
 * (not seen) is added as commit does and left to renormalize. */
VSR_NOINLINE static void commit_due_slow(vsr_att *s)
{
    vsr_quat h = s->q_hi, l = s->q_lo, d = s->d_due;
    float c = s->renorm_c;
    bool carry = s->due == DUE_ADD && fabsf(c) < C_VALID;   /* NaN fails */
    s->due = 0;
    if (!carry) {
        acc_quat(s, d);
        renormalize(s);
        return;
    }
    set_fast(&s->q_hi.w, &s->q_lo.w, d.w + (c * (h.w + d.w) + l.w));
    set_fast(&s->q_hi.x, &s->q_lo.x, d.x + (c * (h.x + d.x) + l.x));
    set_fast(&s->q_hi.y, &s->q_lo.y, d.y + (c * (h.y + d.y) + l.y));
    set_fast(&s->q_hi.z, &s->q_lo.z, d.z + (c * (h.z + d.z) + l.z));
    s->since_renorm = 0;
    s->renorm_c = C_STALE;
}

/* Commit d_due, counting the update towards the periodic renormalisation.
 * Out of line: the hot path's tail call. */
VSR_NOINLINE static void commit_due(vsr_att *s)
{
    unsigned n = ++s->since_renorm;
    if (s->due != DUE_ADD || n >= VSR_ATT_RENORM_EVERY) { commit_due_slow(s); return; }
    s->due = 0;
    acc_fast(&s->q_hi.w, &s->q_lo.w, s->d_due.w);
    acc_fast(&s->q_hi.x, &s->q_lo.x, s->d_due.x);
    acc_fast(&s->q_hi.y, &s->q_lo.y, s->d_due.y);
    acc_fast(&s->q_hi.z, &s->q_lo.z, s->d_due.z);
    if (n == VSR_ATT_RENORM_EVERY - 1) {
        /* c = 1/|q| - 1 of the q just committed, as in renormalize (|q|^2 - 1
         * = x, series to x^2); the next commit applies it */
        vsr_quat h = s->q_hi, l = s->q_lo;
        float hh = (h.w * h.w + h.x * h.x) + (h.y * h.y + h.z * h.z);
        float hl = (h.w * l.w + h.x * l.x) + (h.y * l.y + h.z * l.z);
        float x = (hh - 1.0f) + (hl + hl);
        s->renorm_c = x * (-0.5f + 0.375f * x);
    }
}

/* Every entry point but the CONING2 hot path commits a due update first
 * (add_dtheta_any never finds one: only that path makes them, and it is
 * taken for every CONING2 delta-angle sample after the first). */
static inline void settle(vsr_att *s)
{
    if (s->due) commit_due(s);
}

/* The second sample's update for an increment phi of 0.05 rad or more (a
 * big step, told here by |phi| rather than by e.w): out of line, so that
 * the hot path makes no call (and takes the series without a second range
 * check). */
VSR_NOINLINE static void coning2_due_big(vsr_att *s, float px, float py, float pz)
{
    s->d_due = vsr_quat_mul(s->q_hi, vsr_rotvec_expm1(v3(px, py, pz)));
    s->due = DUE_BIG;
}

/* The hot path (CAN FD delta-angles): what take_dtheta and feed do for
 * CONING2 after delta-angle samples, the update split over two samples
 * (above). The sample as three floats: gcc copies a by-value vsr_vec3 to
 * the stack first. */
VSR_NOINLINE static void coning2_dtheta(vsr_att *s, float ax, float ay, float az)
{
    float n2 = ax * ax + ay * ay + az * az;
    if (!(n2 <= MAX_STEP2)) { s->rejected++; return; }
    s->accepted++;
    if (s->n_dth == 0) {
        s->dth[0].x = ax; s->dth[0].y = ay; s->dth[0].z = az; s->dth_dur[0] = 0.0f; s->n_dth = 1;
        s->phi_pend.x = ax; s->phi_pend.y = ay; s->phi_pend.z = az; s->pend = 1;
        if (s->due) commit_due(s);
        return;
    }
    s->n_dth = 0; s->pend = 0;
    vsr_vec3 phi = coning2(s->dth[0], v3(ax, ay, az), 2.0f / 3.0f);
    float p2 = phi.x * phi.x + phi.y * phi.y + phi.z * phi.z;   /* as vsr_rotvec_expm1 */
    if (!(p2 < BIG_PHI2)) { coning2_due_big(s, phi.x, phi.y, phi.z); return; }
    s->d_due = vsr_quat_mul(s->q_hi, vsr_rotvec_expm1_small(phi, p2));
    s->due = DUE_ADD;
}

void vsr_att_add_dtheta(vsr_att *s, vsr_vec3 dtheta)
{
    if (s->method == VSR_ATT_CONING2 && s->input == INPUT_DTHETA) coning2_dtheta(s, dtheta.x, dtheta.y, dtheta.z);
    else if (s->input == INPUT_RATE) add_dtheta_after_rate(s, dtheta.x, dtheta.y, dtheta.z);
    else add_dtheta_any(s, dtheta.x, dtheta.y, dtheta.z);
}

void vsr_att_add_dtheta_dt(vsr_att *s, vsr_vec3 dtheta, float dt)
{
    settle(s);
    if (!(dt > 0.0f && dt <= FLT_MAX)) { s->rejected++; return; }
    if (take_dtheta(s, dtheta, true)) feed(s, dtheta, v3(0.0f, 0.0f, 0.0f), dt);
}

void vsr_att_add_rate(vsr_att *s, vsr_vec3 omega_b, float dt)
{
    settle(s);
    vsr_vec3 own = vsr_vec3_scale(omega_b, dt);   /* |omega| dt without under/overflow of |omega|^2 */
    if (!(dt > 0.0f && dt <= FLT_MAX) || !(vsr_vec3_dot(own, own) <= MAX_STEP2)) { s->rejected++; return; }
    s->input = INPUT_RATE;
    s->accepted++;
    vsr_vec3 w_prev = s->n_rate ? s->w_hist[3] : omega_b, lo;   /* constant before the first sample */
    push_rate(s, omega_b, dt);
    switch (s->method) {
    case VSR_ATT_EULER: {
        vsr_vec3 d = times_split(omega_b, dt, &lo);
        feed(s, d, lo, dt);
        return;
    }
    case VSR_ATT_RK4:
        /* One step per sample, the rate linear between the two samples. An
         * open two-sample interval (mixed input) is closed first. */
        if (s->n_dth) { commit(s, vsr_rotvec_expm1(s->dth[0])); s->n_dth = 0; }
        vsr_vec3 prev = vsr_vec3_scale(w_prev, dt);
        if (!(vsr_vec3_dot(prev, prev) <= MAX_STEP2)) w_prev = omega_b;
        commit(s, rk4_increment(vsr_vec3_scale(w_prev, dt),
                                vsr_vec3_add(vsr_vec3_scale(w_prev, 0.5f * dt), vsr_vec3_scale(omega_b, 0.5f * dt)),
                                vsr_vec3_scale(omega_b, dt)));
        s->pend = 0;
        return;
    default:
        break;
    }
    if (s->recon == VSR_ATT_RECON_TRAPEZOID) {
        vsr_vec3 d = increment(interval_mean(NULL, w_prev, omega_b, NULL, 1.0f, 1.0f), omega_b, dt, &lo);
        feed(s, d, lo, dt);
        return;
    }
    if (s->n_rate == 3u) {             /* the first interval, now final */
        vsr_vec3 d = increment(first_mean(s), s->w_hist[1], s->dt_hist[0], &lo);
        feed(s, d, lo, s->dt_hist[0]);
    }
    if (s->n_rate >= 3u) {
        vsr_vec3 d = increment(cubic_final_mean(s), s->w_hist[2], s->dt_hist[1], &lo);
        feed(s, d, lo, s->dt_hist[1]);
    }
    /* Provisional intervals: propagated by vsr_att_get, never committed. */
    vsr_vec3 pd[2], plo[2];
    float pdur[2];
    int np = rate_pending(s, pd, plo, pdur);
    vsr_vec3 phi = open_phi(s);
    for (int i = 0; i < np; i++) phi = compose2(phi, pd[i]);
    s->phi_pend = phi;
    s->pend = 1;
}

vsr_quat vsr_att_get(const vsr_att *s)
{
    vsr_quat q = vsr_quat_add(s->q_hi, s->q_lo);
    if (s->due) {                      /* CONING2's split update (never pend as well) */
        q = vsr_quat_add(q, s->d_due);
        return s->due == DUE_BIG ? vsr_quat_normalize(q) : q;
    }
    if (!s->pend) return q;
    vsr_quat e = vsr_rotvec_expm1(s->phi_pend);
    q = vsr_quat_add(q, vsr_quat_mul(q, e));
    return big_step(e) ? vsr_quat_normalize(q) : q;   /* as after_commit: F7 */
}

uint32_t vsr_att_rejected(const vsr_att *s) { return s->rejected; }
uint32_t vsr_att_accepted(const vsr_att *s) { return s->accepted; }
bool vsr_att_q0_valid(const vsr_att *s) { return s->q0_ok != 0; }
