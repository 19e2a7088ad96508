/* Strapdown attitude integration (seed 4.4, docs/coning.md): a fixed-
 * size integrator fed delta-angle samples (integrating IMUs) or rate samples
 * (MEMS gyros), q_nb propagated as q_nb(t+h) = q_nb(t) (x) Q(phi), phi the
 * body-frame rotation vector over the step.
 *
 * Float design: the committed attitude is kept as an unevaluated sum
 * q_hi + q_lo (double-float), updated additively, q += q (x) (Q(phi) - 1),
 * with the rounding error of every add carried in q_lo (TwoSum). The naive
 * q = normalize(q (x) Q(phi)) rounds every component to 6e-8 on every step
 * and drifts ~1 deg in 1000 s of coning; this form stays within ~1e-6 rad of
 * the algorithm's own (double-precision) result over 1e6 samples (bench:
 * CONING2 +3e-7 rad, CONING3 1e-6 rad). The delta-angle path of
 * vsr_att_add_dtheta is lean (no division, no trig); the rate path and
 * vsr_att_add_dtheta_dt also carry the rounding of the increment and of
 * Q(phi) - 1 (exact product errors: fmaf where the FPU fuses), which a
 * constant rate would otherwise repeat every sample (a 3e-8 scale error on
 * the lean path). Renormalisation is additive
 * too (q += c q, a pure scaling, so it cannot turn the attitude): every
 * update for EULER and RK4, every VSR_ATT_RENORM_EVERY updates otherwise,
 * and after any update above 0.05 rad. CONING2's delta-angle path splits
 * each update over two samples, so that no sample does all of it: the
 * second sample of a pair computes it, the next one adds it (vsr_att_get
 * applies it meanwhile), and the periodic renormalisation rides on an add.
 *
 * Inputs are checked: a sample with a non-finite component, an increment
 * |dtheta| or |omega| dt above VSR_ATT_MAX_STEP, or a dt that is not a finite
 * positive number is ignored and counted (vsr_att_rejected); the state never
 * becomes NaN. Mixing inputs on one state works (see vsr_att_add_dtheta) but
 * is meant for switching sources, not for interleaving them. */
#ifndef VERSOR_ATT_H
#define VERSOR_ATT_H
#include "types.h"

typedef enum {
    VSR_ATT_EULER,     /* first order: q += ½ q⊗ω dt, renormalised */
    VSR_ATT_EXACT,     /* exact for constant rate over the sample: q ⊗ Q(Δθ) */
    VSR_ATT_RK4,       /* classical Runge-Kutta on the quaternion ODE */
    VSR_ATT_CONING2,   /* two-sample coning-compensated rotation vector */
    VSR_ATT_CONING3    /* three-sample coning-compensated rotation vector */
} vsr_att_method;

/* How vsr_att_add_rate turns rate samples into increments for EXACT,
 * CONING2 and CONING3 (EULER and RK4 use the rates directly). */
typedef enum {
    /* Default. Integral of the cubic through four rate samples,
     * h/24 (-w[k-1] + 13 w[k] + 13 w[k+1] - w[k+2]) at uniform spacing, the
     * exact non-uniform weights under jitter. The increment of [t[k], t[k+1]]
     * is final one sample later (after w[k+2]); until then vsr_att_get
     * propagates over it with the quadratic through the last three samples,
     * h/12 (-w[k-1] + 8 w[k] + 5 w[k+1]), so it shows no latency, and that
     * provisional part is never accumulated. */
    VSR_ATT_RECON_CUBIC,
    /* (w[k-1] + w[k]) dt / 2, final at once: no latency, but limits coning
     * drift to about a^2 W (W h)^2 / 12 whatever correction follows. */
    VSR_ATT_RECON_TRAPEZOID
} vsr_att_recon;

/* Largest accepted increment per sample, rad (|dtheta|, |omega| dt). */
#define VSR_ATT_MAX_STEP 3.14159265f
/* Updates between two renormalisations for EXACT, CONING2, CONING3. */
#define VSR_ATT_RENORM_EVERY 64u

/* Fixed-size integrator state. Fields are private: use the functions. */
typedef struct {
    vsr_quat q_hi, q_lo;      /* committed q_nb = q_hi + q_lo */
    vsr_vec3 dth[2];          /* increments of the open CONING2/3, RK4 interval */
    vsr_vec3 dth_lo[2];       /* their low parts (rate input) */
    float    dth_dur[2];      /* their durations, s (rate input; 0: delta-angle input) */
    vsr_vec3 phi_pend;        /* body rotation vector from the committed q_nb to the last sample */
    vsr_quat d_due;           /* CONING2's last update q_hi (x) (Q(phi) - 1), added with the next sample */
    float    renorm_c;        /* 1/|q| - 1, measured a commit before CONING2's renormalisation (1: stale) */
    vsr_vec3 w_hist[4];       /* rate samples, newest last */
    float    dt_hist[3];      /* their spacings, newest last */
    uint32_t accepted;        /* samples accepted since init */
    uint32_t rejected;        /* samples ignored since init */
    uint32_t n_rate;          /* rate samples in w_hist (saturates at 4) */
    uint16_t since_renorm;
    uint8_t  method, input, recon, n_dth, pend, q0_ok, due;
} vsr_att;

/* Start from q0 = q_nb at the start of the first sample's interval. q0 is
 * normalised; a zero or non-finite
 * q0 gives the identity (then vsr_att_q0_valid returns false). An unknown
 * method behaves as EXACT. Rate reconstruction: VSR_ATT_RECON_CUBIC. */
void vsr_att_init(vsr_att *s, vsr_quat q0, vsr_att_method method);
/* As vsr_att_init with a chosen rate reconstruction for vsr_att_add_rate. */
void vsr_att_init_recon(vsr_att *s, vsr_quat q0, vsr_att_method method, vsr_att_recon recon);

/* One delta-angle sample, rad, body frame (the integral of omega_b over the
 * sample), all samples of equal duration. EULER: q += ½ q⊗Δθ, renormalised.
 * EXACT: q ⊗ Q(Δθ). RK4: one step over two samples on the linear rate that
 * reproduces both increments (k-values from 3Δθ1-Δθ2, Δθ1+Δθ2, 3Δθ2-Δθ1).
 * CONING2/3: the two- and three-sample rotation vectors of docs/coning.md every 2
 * or 3 samples. This path has no division and no trig below 0.3 rad. After
 * rate samples, the pending rate interval is committed first and the rate
 * history restarts. */
void vsr_att_add_dtheta(vsr_att *s, vsr_vec3 dtheta);

/* As vsr_att_add_dtheta for an increment over dt seconds (dt finite, > 0;
 * only ratios of durations enter, so subnormal to FLT_MAX durations work):
 * for integration intervals that jitter. CONING2 then uses T^2/(6 h1 h2) for
 * the 2/3, CONING3 the jitter-aware weights (see src/att.c), RK4 the linear
 * rate of unequal samples, each while neighbouring durations are within a
 * factor 8 of each other (RECON_RATIO; beyond, the equal-duration weights:
 * a review measured 70 times the error there, at a ratio of 8.1, on a rate
 * that changes axis); the rounding of the update is compensated as on
 * the rate path. Costs a few divisions per update when the durations differ;
 * durations within 1e-6 of each other (relative) count as equal here and on
 * the rate path, with the equal-duration weights and no division. */
void vsr_att_add_dtheta_dt(vsr_att *s, vsr_vec3 dtheta, float dt);

/* One rate sample omega_b (rad/s, body) measured at t[k], dt = t[k] - t[k-1]
 * (s) the time since the previous sample. The first rate sample after init
 * (or after delta-angle samples) integrates over its dt back to the attitude
 * given at init: with RECON_CUBIC on the quadratic through the first three
 * samples (the line through the first two stands in after the second; final
 * after the third, so that a quadratic rate is exact from there on),
 * otherwise
 * with its rate held constant. Any positive dt works (jitter, bridged
 * gaps; a spacing ratio beyond 8 between neighbours drops the cubic to lower
 * order there). EULER: q += ½ q⊗ω[k] dt. RK4: one step per sample, rate
 * linear between ω[k-1] and ω[k]. EXACT, CONING2/3: increments reconstructed
 * as chosen at init (vsr_att_recon), coning weights from the actual dt. */
void vsr_att_add_rate(vsr_att *s, vsr_vec3 omega_b, float dt);

/* q_nb at the time of the last accepted sample (w >= 0 not enforced; unit to
 * ~2e-7 for updates up to about 0.0125 rad (an update: one sample of EULER
 * or EXACT, the two or three of a CONING2, RK4 or CONING3 interval); up to
 * 6e-7 for updates approaching 0.05 rad, whose rounding of Q(phi) - 1 adds
 * up over the VSR_ATT_RENORM_EVERY updates between renormalisations (5.6e-7
 * measured: EXACT at 0.0499 rad per sample); 4e-7 for larger ones: an update
 * above 0.05 rad is renormalised at once, fuzz finding F7 in
 * docs/fuzz-findings.md). Between whole update intervals of CONING2/3/RK4, and over the
 * provisional last rate interval of RECON_CUBIC, it is the committed attitude
 * propagated by the pending increments (their two-sample composition); that
 * propagation is recomputed, never accumulated. */
vsr_quat vsr_att_get(const vsr_att *s);

/* Samples ignored since init (non-finite, too large, dt <= 0 or non-finite). */
uint32_t vsr_att_rejected(const vsr_att *s);
/* Samples accepted since init. */
uint32_t vsr_att_accepted(const vsr_att *s);
/* False when the q0 given at init was zero or non-finite (identity used). */
bool vsr_att_q0_valid(const vsr_att *s);

/* Q(phi) - 1 = [-2 sin^2(|phi|/4), (sin(|phi|/2)/|phi|) phi] (seed 4.3's Q,
 * minus one): the increment the additive update adds, with no cancellation
 * in either part: for |phi| <= pi a relative error of a few ulp (8 at the
 * most seen, near |phi| = 1 and 5; series below 0.3 rad, no division or trig
 * there). Beyond pi (a CONING2/3 vector can reach about 8 rad) the rounding
 * of |phi| itself dominates: an absolute error within |phi| eps (0.62
 * |phi| eps in the unit tests, to 8 rad), so relative precision is lost
 * where sin(|phi| / 2) nears 0 (|phi| near 2 pi).
 * A non-finite phi, or one whose |phi|^2 overflows, gives 0 (no rotation). */
vsr_quat vsr_rotvec_expm1_large(vsr_vec3 phi);
/* vsr_rotvec_expm1's series for n2 = |phi|^2 < 0.09 (no check): for a
 * caller that knows the range already. */
VSR_INLINE vsr_quat vsr_rotvec_expm1_small(vsr_vec3 phi, float n2)
{
    /* cos(n/2) - 1 and sin(n/2)/n: omitted terms n^8/10321920 and n^6/645120. */
    float cm1 = n2 * (-0.125f + n2 * (1.0f / 384.0f - n2 * (1.0f / 46080.0f)));
    float f = 0.5f + n2 * (-1.0f / 48.0f + n2 * (1.0f / 3840.0f));
    vsr_quat e; e.w = cm1; e.x = f * phi.x; e.y = f * phi.y; e.z = f * phi.z;
    return e;
}
VSR_INLINE vsr_quat vsr_rotvec_expm1(vsr_vec3 phi)
{
    float n2 = phi.x * phi.x + phi.y * phi.y + phi.z * phi.z;
    if (!(n2 < 0.09f)) return vsr_rotvec_expm1_large(phi);
    return vsr_rotvec_expm1_small(phi, n2);
}

#endif
