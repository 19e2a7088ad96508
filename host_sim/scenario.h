/* Simulation scenarios with known truth, for the host harness.
 *
 * Every synthetic scenario is q_nb(t) = q0 (x) A(t) with A one of: identity
 * (static), exp(omega t) (constant rate), the classical cone of docs/coning.md
 * (coning), a smooth random tumble (tumble), or tumble (x) cone (mixed). The
 * body rate omega_b(t) is analytic for all of them; q(t) is analytic except
 * for the tumble part, integrated with RK4 in double (steps <= 1 ms; the
 * tumble's rate is slow, so that is ~1e-15 rad a step). Increments: closed
 * forms where they exist, else Gauss-Legendre (5 points) of the analytic rate;
 * velocity increments by Gauss-Legendre of f_b. Navigation frame NED, gravity g_n = (0, 0, +9.80665) m/s^2; the
 * sensor sits at a fixed point (no translation, no Earth rate), so the
 * specific force is f_b = q_nb^-1 (-g_n). Magnetic field: a fixed m_n.
 *
 * Sample k (k = 0 .. n-1) is taken at t_k = round(k 1e6 / rate) us after the
 * start (integer microseconds, so the wire timestamps are exact); its
 * increments cover (t_{k-1}, t_k], with t_{-1} = -round(1e6 / rate) us. A
 * rate change (rate2_hz > 0) keeps that up to sample k2 = round(rate2_at_s
 * rate), then t_k = t_k2 + round((k - k2) 1e6 / rate2): a sensor whose output
 * rate is reconfigured while it runs (seq stays consecutive).
 *
 * Replay reads a recorded IMU CSV (header names, see scenario.c): time,
 * gyro, accel, optional mag, optional truth quaternion (IMU -> ENU, converted
 * to NED: q_nb = q_ned_enu (x) q_enu_b). Rows with NaN truth carry no truth.
 * Its increments are the recorded rate times the sample interval (the file
 * has rates, not increments), and its truth "omega" is the recorded gyro. */
#ifndef VERSOR_HOST_SCENARIO_H
#define VERSOR_HOST_SCENARIO_H

#include <stddef.h>
#include <stdint.h>
#include "dmath.h"

#define VSR_GRAVITY 9.80665

typedef enum {
    VSR_SCN_STATIC,
    VSR_SCN_CONSTANT,
    VSR_SCN_CONING,
    VSR_SCN_TUMBLE,
    VSR_SCN_MIXED,
    VSR_SCN_REPLAY
} vsr_scn_kind;

typedef struct {
    vsr_scn_kind kind;
    double duration_s;        /* <= 0: replay uses the whole file */
    double rate_hz;           /* sample rate of synthetic scenarios */
    double rate2_hz;          /* > 0: the rate from rate2_at_s on (0 < rate2_at_s < duration_s) */
    double rate2_at_s;
    vsr_dquat q0;             /* constant offset q_n,a (unit) */
    double cone_half_angle;   /* alpha, rad */
    double cone_freq_hz;      /* coning frequency Omega / 2 pi */
    double cone_phase;        /* phi0, rad */
    vsr_dvec3 omega_const;    /* constant-rate scenario, rad/s, body */
    double tumble_rms;        /* rms body rate per axis of the tumble, rad/s */
    double tumble_fmin_hz, tumble_fmax_hz;
    int tumble_terms;         /* sinusoids per axis */
    uint64_t seed;            /* tumble's random amplitudes/frequencies/phases */
    vsr_dvec3 mag_n;          /* magnetic field, NED, uT */
    char replay_path[1024];
    int replay_truth_enu;     /* 1: the file's quaternion is IMU -> ENU (BROAD); 0: already NED */
} vsr_scn_config;

/* One sample: the truth at t_k and the ideal (error-free) sensor outputs. */
typedef struct {
    uint64_t k;               /* sample index = wire seq (before wrapping) */
    uint64_t t_us;            /* t_k, us from the start */
    double t;                 /* t_k, s */
    double dt;                /* t_k - t_{k-1}, s */
    int has_truth;
    vsr_dquat q_nb;           /* truth attitude at t_k (unit) */
    vsr_dvec3 omega_b;        /* truth body rate at t_k, rad/s */
    vsr_dvec3 gyro_b;         /* ideal rate-gyro output at t_k (= omega_b; replay: recorded) */
    vsr_dvec3 f_b;            /* ideal specific force at t_k, m/s^2 */
    vsr_dvec3 dtheta_b;       /* ideal integrating gyro: integral of omega_b over (t_{k-1}, t_k], rad */
    vsr_dvec3 dv_b;           /* integral of f_b over the same interval, m/s */
    int has_mag;
    vsr_dvec3 mag_b;          /* uT */
} vsr_scn_sample;

typedef struct vsr_scn vsr_scn;

/* Defaults: coning, 10 s, 1 kHz, q0 = 130 deg about (1,2,3), alpha = 1 deg at
 * 10.0123 Hz, tumble 1 rad/s rms, 0.05..1 Hz, 4 terms, seed 1. */
void vsr_scn_config_default(vsr_scn_config *c);
/* Parses a scenario name (static, constant, coning, tumble, mixed, replay); -1 if unknown. */
int vsr_scn_kind_parse(const char *name);
const char *vsr_scn_kind_name(vsr_scn_kind k);

/* Opens a scenario (allocates; replay reads the whole file). NULL on error, with a message in err. */
vsr_scn *vsr_scn_open(const vsr_scn_config *c, char *err, size_t errlen);
void vsr_scn_close(vsr_scn *s);
/* Number of samples the scenario will produce. */
uint64_t vsr_scn_count(const vsr_scn *s);
/* The next sample; 0 at the end. */
int vsr_scn_next(vsr_scn *s, vsr_scn_sample *out);
/* Analytic truth body rate at time t (s) for synthetic scenarios; 0 for replay. */
int vsr_scn_omega(const vsr_scn *s, double t, vsr_dvec3 *omega_b);
/* The truth attitude of the first sample (the node's initial attitude); 0 if the scenario has none. */
int vsr_scn_q_first(const vsr_scn *s, vsr_dquat *q_nb);
/* The truth attitude at t_{-1}, the start of the first sample's interval
 * (where an integrator fed from sample 0 on starts); 0 for replay, which has
 * no truth there (then *q_nb is the first sample's, when it has one). */
int vsr_scn_q_init(const vsr_scn *s, vsr_dquat *q_nb);
/* Nominal sample rate, Hz (replay: from the file's first interval). */
double vsr_scn_rate(const vsr_scn *s);

#endif
