/* Host-only tests of the simulation harness (no CAN needed): scenario truth
 * consistency, IMU error model statistics, fault injector counts, the Linux
 * <-> portable CAN frame conversion.
 * Run by `make test-host`; output and exit status as tests/vt.h. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "vt.h"
#include <linux/can/error.h>
#include "canio.h"
#include "dmath.h"
#include "faults.h"
#include "imu_model.h"
#include "rng.h"
#include "reference.h"
#include "scenario.h"

static const char *broad_csv = "/work/shared/data/broad/01_undisturbed_slow_rotation_A.csv";

/* ---- scenarios ------------------------------------------------------------ */

static vsr_dvec3 fspec(vsr_dquat q_nb) { return vsr_dq_rotate_inv(q_nb, vsr_dv(0.0, 0.0, -VSR_GRAVITY)); }

/* Integrates the scenario's analytic omega_b(t) with RK4 at 1/32 of the
 * sample interval, independently of the scenario's own generator, and
 * compares q, dtheta (Gauss-Legendre of omega) and dv (Simpson of f_b on the
 * test's own q) at every sample; with rate2 > 0 the rate changes to rate2 at
 * at_s (scenario.h: sample k2 = round(at_s rate) is the last at rate). */
static void check_truth_rates(vsr_scn_kind kind, double duration, double rate, double rate2, double at_s, double tol_q)
{
    vsr_scn_config c;
    vsr_scn_config_default(&c);
    c.kind = kind;
    c.duration_s = duration;
    c.rate_hz = rate;
    c.rate2_hz = rate2;
    c.rate2_at_s = at_s;
    c.tumble_rms = 1.5;
    c.tumble_fmax_hz = 2.0;
    char err[256];
    vsr_scn *s = vsr_scn_open(&c, err, sizeof err);
    if (!VT_CHECK(s != NULL)) { printf("    %s\n", err); return; }
    uint64_t k2 = rate2 > 0.0 ? (uint64_t)llround(at_s * rate) : UINT64_MAX;
    uint64_t t2_us = rate2 > 0.0 ? (uint64_t)llround((double)k2 * 1e6 / rate) : 0;
    VT_CHECK(vsr_scn_count(s) == (rate2 > 0.0 ? k2 + 1u + (uint64_t)llround((duration - (double)t2_us * 1e-6) * rate2)
                                              : (uint64_t)llround(duration * rate)));
    vsr_dquat q;
    VT_CHECK(vsr_scn_q_first(s, &q));
    double max_q = 0.0, max_dth = 0.0, max_dv = 0.0, max_w = 0.0, max_f = 0.0, max_mag = 0.0;
    int bad_time = 0, first = 1;
    uint64_t prev_us = 0;
    vsr_scn_sample o;
    while (vsr_scn_next(s, &o)) {
        uint64_t want_us = o.k <= k2 ? (uint64_t)llround((double)o.k * 1e6 / rate)
                                     : t2_us + (uint64_t)llround((double)(o.k - k2) * 1e6 / rate2);
        if (o.t_us != want_us) bad_time++;
        double a = o.t - o.dt, b = o.t;
        if (!first && fabs(o.dt - (double)(o.t_us - prev_us) * 1e-6) > 1e-12) bad_time++;
        prev_us = o.t_us;
        /* dtheta: Gauss-Legendre 3-point on 16 sub-intervals */
        static const double gx[3] = { -0.7745966692414834, 0.0, 0.7745966692414834 };
        static const double gw[3] = { 5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0 };
        vsr_dvec3 dth = vsr_dv(0.0, 0.0, 0.0);
        for (int j = 0; j < 16; j++) {
            double lo = a + (b - a) * j / 16.0, hi = a + (b - a) * (j + 1) / 16.0;
            for (int g = 0; g < 3; g++) {
                vsr_dvec3 w;
                vsr_scn_omega(s, 0.5 * (lo + hi) + 0.5 * (hi - lo) * gx[g], &w);
                dth = vsr_dv_add(dth, vsr_dv_scale(w, 0.5 * (hi - lo) * gw[g]));
            }
        }
        max_dth = fmax(max_dth, vsr_dv_norm(vsr_dv_sub(dth, o.dtheta_b)));
        if (first) {
            /* the first interval precedes the initial attitude: start there */
            first = 0;
            max_q = fmax(max_q, vsr_dq_angle_between(q, o.q_nb));
        } else {
            int n = 32;
            double h = (b - a) / n;
            vsr_dvec3 dv = fspec(q);
            for (int j = 0; j < n; j++) {
                double t = a + j * h;
                vsr_dvec3 w1, w2, w3;
                vsr_scn_omega(s, t, &w1);
                vsr_scn_omega(s, t + 0.5 * h, &w2);
                vsr_scn_omega(s, t + h, &w3);
                vsr_dquat k1 = vsr_dq_deriv(q, w1);
                vsr_dquat k2 = vsr_dq_deriv(vsr_dq_add(q, vsr_dq_scale(k1, 0.5 * h)), w2);
                vsr_dquat k3 = vsr_dq_deriv(vsr_dq_add(q, vsr_dq_scale(k2, 0.5 * h)), w2);
                vsr_dquat k4 = vsr_dq_deriv(vsr_dq_add(q, vsr_dq_scale(k3, h)), w3);
                q = vsr_dq_add(q, vsr_dq_scale(vsr_dq_add(vsr_dq_add(k1, vsr_dq_scale(k2, 2.0)),
                                                          vsr_dq_add(vsr_dq_scale(k3, 2.0), k4)), h / 6.0));
                q = vsr_dq_normalize(q);
                dv = vsr_dv_add(dv, vsr_dv_scale(fspec(q), j == n - 1 ? 1.0 : (j % 2 ? 2.0 : 4.0)));
            }
            dv = vsr_dv_scale(dv, h / 3.0);
            max_q = fmax(max_q, vsr_dq_angle_between(q, o.q_nb));
            max_dv = fmax(max_dv, vsr_dv_norm(vsr_dv_sub(dv, o.dv_b)));
        }
        vsr_dvec3 w;
        vsr_scn_omega(s, o.t, &w);
        max_w = fmax(max_w, vsr_dv_norm(vsr_dv_sub(w, o.omega_b)) + vsr_dv_norm(vsr_dv_sub(o.gyro_b, o.omega_b)));
        max_f = fmax(max_f, vsr_dv_norm(vsr_dv_sub(o.f_b, fspec(o.q_nb))));
        max_mag = fmax(max_mag, fabs(vsr_dv_norm(o.mag_b) - vsr_dv_norm(c.mag_n)));
        VT_CHECK(o.has_truth && o.has_mag);
        if (fabs(vsr_dq_dot(o.q_nb, o.q_nb) - 1.0) > 1e-14) bad_time++;
    }
    VT_CHECK(bad_time == 0);
    printf("  %-8s q %.3g rad, dtheta %.3g rad, dv %.3g m/s%s\n", vsr_scn_kind_name(kind), max_q, max_dth, max_dv,
           rate2 > 0.0 ? " (rate change)" : "");
    VT_LE(max_q, tol_q);
    VT_LE(max_dth, 1e-13);
    VT_LE(max_dv, rate2 > 0.0 ? 1e-10 : 1e-11);            /* the check's own Simpson error: 10 ms intervals */
    VT_LE(max_w, 1e-15);
    VT_LE(max_f, 1e-12);
    VT_LE(max_mag, 1e-11);
    vsr_scn_close(s);
}

static void check_truth(vsr_scn_kind kind, double duration, double rate, double tol_q)
{
    check_truth_rates(kind, duration, rate, 0.0, 0.0, tol_q);
}

/* A rate change: the times follow it, the increments and the truth hold
 * across it; a bad change is refused, with the reason. */
static void check_rate_change(void)
{
    check_truth_rates(VSR_SCN_CONING, 2.0, 1000.0, 100.0, 1.0, 1e-9);
    check_truth_rates(VSR_SCN_MIXED, 2.0, 100.0, 1000.0, 0.5, 1e-9);
    vsr_scn_config c;
    vsr_scn_config_default(&c);
    c.duration_s = 2.0;
    static const double bad[4][2] = { { 100.0, 2.0 }, { 100.0, 0.0 }, { -1.0, 1.0 }, { 2e6, 1.0 } };
    char err[256];
    for (int i = 0; i < 4; i++) {
        c.rate2_hz = bad[i][0];
        c.rate2_at_s = bad[i][1];
        err[0] = '\0';
        VT_CHECK(vsr_scn_open(&c, err, sizeof err) == NULL && strstr(err, "rate change") != NULL);
    }
}

/* Independent closed forms: the cone keeps a constant angle alpha from q0,
 * its formula from docs/coning.md, and the constant-rate rotation exp(omega t). */
static void check_closed_forms(void)
{
    vsr_scn_config c;
    vsr_scn_config_default(&c);
    c.duration_s = 1.0;
    c.cone_half_angle = 3.0 * M_PI / 180.0;
    char err[256];
    vsr_scn *s = vsr_scn_open(&c, err, sizeof err);
    if (!VT_CHECK(s != NULL)) return;
    double worst = 0.0, worst_formula = 0.0;
    vsr_scn_sample o;
    double sa = sin(c.cone_half_angle / 2.0), ca = cos(c.cone_half_angle / 2.0);
    while (vsr_scn_next(s, &o)) {
        worst = fmax(worst, fabs(vsr_dq_angle_between(c.q0, o.q_nb) - c.cone_half_angle));
        double th = 2.0 * M_PI * c.cone_freq_hz * o.t + c.cone_phase;
        vsr_dquat want = vsr_dq_mul(vsr_dq_normalize(c.q0), vsr_dq(ca, 0.0, sa * cos(th), sa * sin(th)));
        worst_formula = fmax(worst_formula, vsr_dq_angle_between(want, o.q_nb));
    }
    VT_LE(worst, 1e-12);
    VT_LE(worst_formula, 1e-12);
    vsr_scn_close(s);

    c.kind = VSR_SCN_CONSTANT;
    c.duration_s = 2.0;
    s = vsr_scn_open(&c, err, sizeof err);
    if (!VT_CHECK(s != NULL)) return;
    worst = 0.0;
    while (vsr_scn_next(s, &o)) {
        vsr_dquat want = vsr_dq_mul(vsr_dq_normalize(c.q0), vsr_dq_from_axis_angle(c.omega_const, vsr_dv_norm(c.omega_const) * o.t));
        worst = fmax(worst, vsr_dq_angle_between(want, o.q_nb));
    }
    VT_LE(worst, 1e-12);
    vsr_scn_close(s);

    /* A rate that does not divide 1 MHz: integer-us sample times, varying intervals. */
    c.kind = VSR_SCN_STATIC;
    c.rate_hz = 3000.0;
    c.duration_s = 1.0;
    s = vsr_scn_open(&c, err, sizeof err);
    if (!VT_CHECK(s != NULL)) return;
    uint64_t last = 0;
    int n = 0;
    while (vsr_scn_next(s, &o)) { last = o.t_us; n++; VT_CHECK(fabs(vsr_dv_norm(o.f_b) - VSR_GRAVITY) < 1e-12); if (vt_failed) break; }
    VT_CHECK(n == 3000 && last == 999667);
    vsr_scn_close(s);
}

static void check_replay(void)
{
    vsr_scn_config c;
    vsr_scn_config_default(&c);
    c.kind = VSR_SCN_REPLAY;
    c.duration_s = 0.0;
    snprintf(c.replay_path, sizeof c.replay_path, "%s", broad_csv);
    char err[256];
    vsr_scn *s = vsr_scn_open(&c, err, sizeof err);
    if (!VT_CHECK(s != NULL)) { printf("    %s\n", err); return; }
    VT_CHECK(vsr_scn_count(s) == 56940);
    VT_NEAR(vsr_scn_rate(s), 285.714, 0.001);
    uint64_t no_truth = 0, n = 0, bad_dt = 0;
    double worst_incl = 0.0, sum_gyro_dt = 0.0, sum_dth = 0.0;
    vsr_dvec3 m_n = vsr_dv(0.0, 0.0, 0.0);
    uint64_t n_mag = 0;
    vsr_scn_sample o;
    while (vsr_scn_next(s, &o)) {
        n++;
        if (!o.has_truth) no_truth++;
        if (fabs(o.dt - 0.0035) > 1.5e-6) bad_dt++;
        sum_gyro_dt += o.gyro_b.z * o.dt;
        sum_dth += o.dtheta_b.z;
        /* at rest (the first 2 s): the accelerometer's direction matches
         * the specific force predicted from the converted (NED) truth */
        if (o.t < 2.0 && o.has_truth) {
            vsr_dvec3 f = fspec(o.q_nb);
            double cosang = vsr_dv_dot(f, o.f_b) / (vsr_dv_norm(f) * vsr_dv_norm(o.f_b));
            worst_incl = fmax(worst_incl, acos(fmin(1.0, cosang)));
        }
        if (o.has_truth && fabs(vsr_dq_dot(o.q_nb, o.q_nb) - 1.0) > 1e-12) bad_dt++;
        if (o.has_truth && o.has_mag) { m_n = vsr_dv_add(m_n, vsr_dq_rotate(o.q_nb, o.mag_b)); n_mag++; }
    }
    /* The recording's ENU reference has its y axis to magnetic north, so the
     * field seen through the NED truth points north and down, not east. */
    m_n = vsr_dv_scale(m_n, 1.0 / (double)n_mag);
    printf("  replay mean field in NED through the truth: %.2f %.2f %.2f uT\n", m_n.x, m_n.y, m_n.z);
    VT_CHECK(m_n.x > 5.0 && fabs(m_n.y) < 0.2 * m_n.x && m_n.z > 20.0);
    VT_CHECK(n == 56940);
    VT_CHECK(no_truth == 162);   /* the README's count of NaN rows */
    VT_CHECK(bad_dt == 0);
    VT_NEAR(sum_dth, sum_gyro_dt, 1e-9);
    vt_measure("replay_static_inclination_deg", worst_incl * 180.0 / M_PI, "deg");
    VT_LE(worst_incl * 180.0 / M_PI, 2.0);
    vsr_dquat q;
    VT_CHECK(vsr_scn_q_first(s, &q));
    vsr_scn_close(s);

    /* Truncated replay and bad files. */
    c.duration_s = 10.0;
    s = vsr_scn_open(&c, err, sizeof err);
    VT_CHECK(s && vsr_scn_count(s) == 2858);
    vsr_scn_close(s);
    snprintf(c.replay_path, sizeof c.replay_path, "/nonexistent.csv");
    VT_CHECK(vsr_scn_open(&c, err, sizeof err) == NULL);
}

/* ---- IMU model ------------------------------------------------------------ */

static void stats(const double *x, size_t n, double *mean, double *sd)
{
    double m = 0.0, v = 0.0;
    for (size_t i = 0; i < n; i++) m += x[i];
    m /= (double)n;
    for (size_t i = 0; i < n; i++) v += (x[i] - m) * (x[i] - m);
    *mean = m;
    *sd = sqrt(v / (double)(n - 1));
}

static void check_imu(void)
{
    enum { N = 200000 };
    double *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
    double dt = 1e-3, mean, sd;
    unsigned clip;
    vsr_imu_sensor s;
    vsr_imu_sensor_cfg c;

    /* white noise: rate samples sd = N/sqrt(dt), increments sd = N sqrt(dt); bias = mean */
    memset(&c, 0, sizeof c);
    c.noise = 2e-4;
    c.bias[0] = 1e-3; c.bias[1] = -2e-3; c.bias[2] = 0.5e-3;
    vsr_imu_sensor_init(&s, &c, 7);
    for (size_t i = 0; i < N; i++) { vsr_dvec3 o = vsr_imu_sensor_rate(&s, vsr_dv(0.5, 0.0, 0.0), dt, &clip); x[i] = o.x; y[i] = o.y; }
    stats(x, N, &mean, &sd);
    VT_NEAR(sd, c.noise / sqrt(dt), 0.01 * c.noise / sqrt(dt));
    VT_NEAR(mean, 0.5 + 1e-3, 5.0 * sd / sqrt(N));
    stats(y, N, &mean, &sd);
    VT_NEAR(mean, -2e-3, 5.0 * sd / sqrt(N));
    vsr_imu_sensor_init(&s, &c, 8);
    for (size_t i = 0; i < N; i++) { vsr_dvec3 o = vsr_imu_sensor_incr(&s, vsr_dv(0.0, 0.0, 1e-3), dt, &clip); x[i] = o.z; }
    stats(x, N, &mean, &sd);
    VT_NEAR(sd, c.noise * sqrt(dt), 0.01 * c.noise * sqrt(dt));
    VT_NEAR(mean, 1e-3 + 0.5e-3 * dt, 5.0 * sd / sqrt(N));
    /* white noise is white: lag-1 autocorrelation ~ 0 */
    double r1 = 0.0, r0 = 0.0;
    for (size_t i = 1; i < N; i++) { r1 += (x[i] - mean) * (x[i - 1] - mean); r0 += (x[i] - mean) * (x[i] - mean); }
    VT_LE(fabs(r1 / r0), 5.0 / sqrt(N));

    /* bias random walk: over T the bias spreads by rw sqrt(T) (400 sensors) */
    memset(&c, 0, sizeof c);
    c.bias_rw = 1e-4;
    enum { M = 400 };
    double fin[M];
    for (int m = 0; m < M; m++) {
        vsr_imu_sensor_init(&s, &c, 1000 + (uint64_t)m);
        vsr_dvec3 o = vsr_dv(0, 0, 0);
        for (int i = 0; i < 1000; i++) o = vsr_imu_sensor_rate(&s, vsr_dv(0.0, 0.0, 0.0), 1e-2, &clip);
        fin[m] = o.x;
    }
    stats(fin, M, &mean, &sd);
    VT_NEAR(sd, 1e-4 * sqrt(10.0), 0.12 * 1e-4 * sqrt(10.0));

    /* turn-on bias, scale and misalignment sigmas: spread over many sensors */
    memset(&c, 0, sizeof c);
    c.bias_sigma = 0.01; c.scale_sigma = 0.002; c.misalign = 0.001;
    double bx[M], sx[M], mxy[M];
    for (int m = 0; m < M; m++) {
        vsr_imu_sensor_init(&s, &c, 5000 + (uint64_t)m);
        bx[m] = s.b[0]; sx[m] = s.m[0][0] - 1.0; mxy[m] = s.m[0][1];
    }
    stats(bx, M, &mean, &sd);  VT_NEAR(sd, 0.01, 0.0015);
    stats(sx, M, &mean, &sd);  VT_NEAR(sd, 0.002, 0.0003);
    stats(mxy, M, &mean, &sd); VT_NEAR(sd, 0.001, 0.00015);

    /* fixed scale factor and misalignment act as M x */
    memset(&c, 0, sizeof c);
    c.scale[0] = 0.01; c.scale[1] = -0.02;
    vsr_imu_sensor_init(&s, &c, 1);
    vsr_dvec3 o = vsr_imu_sensor_rate(&s, vsr_dv(2.0, 1.0, 3.0), dt, &clip);
    VT_NEAR(o.x, 2.02, 1e-15); VT_NEAR(o.y, 0.98, 1e-15); VT_NEAR(o.z, 3.0, 1e-15);
    c.misalign = 0.01;
    vsr_imu_sensor_init(&s, &c, 2);
    o = vsr_imu_sensor_rate(&s, vsr_dv(1.0, 0.0, 0.0), dt, &clip);
    VT_NEAR(o.x, 1.01, 1e-15); VT_NEAR(o.y, s.m[1][0], 0.0); VT_CHECK(o.y != 0.0 && fabs(o.y) < 0.06);

    /* quantisation: multiples of the LSB, error <= LSB/2; increments carry
     * their remainder, so the sum stays within LSB/2 of the true sum */
    memset(&c, 0, sizeof c);
    c.lsb = 1e-3;
    vsr_imu_sensor_init(&s, &c, 3);
    vsr_rng r;
    vsr_rng_seed(&r, 99);
    double worst = 0.0, sum_in = 0.0, sum_out = 0.0, worst_sum = 0.0, off_grid = 0.0;
    for (int i = 0; i < N; i++) {
        double v = vsr_rng_range(&r, -0.1, 0.1);
        o = vsr_imu_sensor_rate(&s, vsr_dv(v, 0.0, 0.0), dt, &clip);
        worst = fmax(worst, fabs(o.x - v));
        off_grid = fmax(off_grid, fabs(o.x / c.lsb - nearbyint(o.x / c.lsb)));
    }
    VT_LE(worst, 0.5e-3 * (1.0 + 1e-9));
    VT_LE(off_grid, 1e-9);
    vsr_imu_sensor_init(&s, &c, 4);
    for (int i = 0; i < N; i++) {
        double v = vsr_rng_range(&r, 0.0, 4e-4); /* always below one LSB: plain rounding would lose it all */
        o = vsr_imu_sensor_incr(&s, vsr_dv(v, 0.0, 0.0), dt, &clip);
        sum_in += v; sum_out += o.x;
        worst_sum = fmax(worst_sum, fabs(sum_out - sum_in));
    }
    VT_LE(worst_sum, 0.5e-3 * (1.0 + 1e-6));
    VT_CHECK(sum_out > 0.9 * sum_in);

    /* saturation */
    memset(&c, 0, sizeof c);
    c.range = 10.0;
    vsr_imu_sensor_init(&s, &c, 5);
    o = vsr_imu_sensor_rate(&s, vsr_dv(12.0, -9.0, -11.0), dt, &clip);
    VT_CHECK(o.x == 10.0 && o.y == -9.0 && o.z == -10.0 && clip == 5u);
    o = vsr_imu_sensor_incr(&s, vsr_dv(0.0, 0.02, 0.0), dt, &clip);
    VT_CHECK(fabs(o.y - 0.01) < 1e-15 && clip == 2u);
    o = vsr_imu_sensor_rate(&s, vsr_dv(1.0, 2.0, 3.0), dt, &clip);
    VT_CHECK(clip == 0u);
    free(x);
    free(y);
}

/* ---- fault injector ------------------------------------------------------- */

/* Dummy sample: frames with ids 0x80.. (+0x83 MAG every 4th) whose payload
 * is [k0 k1 k2 i ~k0 ~k1 ~k2 ~i] (k the sample index, i the frame number; FD:
 * zeros after that), so the auditor recovers (k, i) and sees any flipped bit. */
static size_t make_sample(uint32_t k, int fd, vsr_out_frame *f)
{
    size_t n = fd ? 1 : (k % 4 == 0 ? 4 : 3);
    for (size_t i = 0; i < n; i++) {
        memset(&f[i], 0, sizeof f[i]);
        f[i].f.can_id = fd ? 0xC0 : 0x80 + (uint32_t)i;
        f[i].f.len = fd ? 48 : 8;
        f[i].fd = (uint8_t)fd;
        f[i].essential = (uint8_t)(fd || i < 3);
        uint8_t b[4] = { (uint8_t)k, (uint8_t)(k >> 8), (uint8_t)(k >> 16), (uint8_t)i };
        for (int j = 0; j < 4; j++) { f[i].f.data[j] = b[j]; f[i].f.data[4 + j] = (uint8_t)~b[j]; }
    }
    return n;
}

/* (k, i) of an audited frame and the number of flipped bits seen (with one
 * flip (k, i) may be wrong: the caller knows them from the stream). */
static int decode_sample(const vsr_out_frame *o, uint32_t *k, int *i)
{
    int flips = 0;
    uint8_t b[4];
    for (int j = 0; j < 4; j++) {
        uint8_t x = o->f.data[j], y = (uint8_t)~o->f.data[4 + j];
        flips += __builtin_popcount(x ^ y);
        b[j] = x;
    }
    for (int j = 8; j < o->f.len; j++) flips += __builtin_popcount(o->f.data[j]);
    *k = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16;
    *i = b[3];
    return flips;
}

static const uint32_t own_ids[] = { 0x80, 0x81, 0x82, 0x83, 0xC0 };

static void audit(int fd, const vsr_fault_cfg *cfg, uint32_t n_samples, vsr_fault_counts *got, vsr_fault_counts *seen)
{
    vsr_faults f;
    static vsr_out_frame in[8], out[VSR_FAULT_MAX_OUT];
    VT_CHECK(vsr_faults_init(&f, cfg, 42, n_samples, fd, own_ids, 5) == 0);
    memset(seen, 0, sizeof *seen);
    uint8_t *intact = calloc(n_samples, 1);   /* bit per frame index that arrived intact */
    uint8_t *touched = calloc(n_samples, 1);  /* any frame of the sample arrived, intact or not */
    int64_t last_k = -1, last_i = -1;
    uint64_t out_total = 0, first_last_hit = 0, bad_flips = 0;
    for (uint32_t k = 0; k < n_samples; k++) {
        size_t n_in = make_sample(k, fd, in);
        size_t n = vsr_faults_sample(&f, in, n_in, out);
        if (k + 1 == n_samples) n += vsr_faults_flush(&f, out + n);
        out_total += n;
        for (size_t j = 0; j < n; j++) {
            const vsr_out_frame *o = &out[j];
            int ours = 0;
            for (int q = 0; q < 5; q++) ours |= own_ids[q] == o->f.can_id;
            if (!ours) { seen->burst_frames++; continue; }
            uint32_t kk;
            int fi;
            int flips = decode_sample(o, &kk, &fi);
            if (flips > 1) { bad_flips++; continue; }
            if (flips == 1) {
                /* the frame id tells the classic frame number; the sample is the one
                 * being sent now (corruption never moves a frame) */
                kk = k;
                fi = fd ? 0 : (int)(o->f.can_id - 0x80);
                seen->corrupt_frames++;
                if (fd || fi < 3) seen->corrupt_broken++;
                if (kk == 0 || kk + VSR_FAULT_TAIL >= n_samples) first_last_hit++;
                touched[kk] = 1;
                continue;
            }
            touched[kk] = 1;
            int faulted = 1;
            if ((int64_t)kk == last_k && fi == last_i) seen->dup_frames++;
            else if ((int64_t)kk < last_k) seen->reorder_across++;
            else if ((int64_t)kk == last_k && fi < last_i) seen->reorder_within++;
            else faulted = 0;
            if (faulted && (kk == 0 || kk + VSR_FAULT_TAIL >= n_samples)) first_last_hit++;
            intact[kk] |= (uint8_t)(1u << fi);
            if (!((int64_t)kk < last_k)) { last_k = kk; last_i = fi; }
        }
    }
    for (uint32_t k = 0; k < n_samples; k++) {
        vsr_out_frame ref[8];
        size_t n_in = make_sample(k, fd, ref);
        if (!touched[k]) {
            seen->drop_samples++;
            seen->drop_frames += n_in;
            if (k == 0 || k + VSR_FAULT_TAIL >= n_samples) first_last_hit++;
        }
    }
    seen->frames_out = out_total;
    *got = f.n;
    VT_CHECK(bad_flips == 0);
    VT_CHECK(first_last_hit == 0);
    free(intact);
    free(touched);
    vsr_faults_free(&f);
}

static void check_faults(void)
{
    vsr_fault_cfg c;
    memset(&c, 0, sizeof c);
    VT_CHECK(vsr_fault_cfg_parse(&c, "drop=0.01,corrupt=0.02,dup=0.03,reorder=0.04,burst=50,bursts=3") == 0);
    VT_CHECK(c.drop == 0.01 && c.corrupt == 0.02 && c.dup == 0.03 && c.reorder == 0.04 && c.burst == 50 && c.bursts == 3);
    vsr_fault_cfg bad;
    memset(&bad, 0, sizeof bad);
    VT_CHECK(vsr_fault_cfg_parse(&bad, "drop=0.5,corrupt=0.6") != 0);
    VT_CHECK(vsr_fault_cfg_parse(&bad, "nonsense=1") != 0);
    VT_CHECK(vsr_fault_cfg_parse(&bad, "drop=x") != 0);
    VT_CHECK(vsr_fault_cfg_parse(&bad, "drop") != 0);

    for (int fd = 0; fd <= 1; fd++) {
        uint32_t n = 100000;
        vsr_fault_counts got, seen;
        audit(fd, &c, n, &got, &seen);
        printf("  %s: drop %llu corrupt %llu (broken %llu) dup %llu reorder %llu/%llu burst %llu\n", fd ? "fd" : "classic",
               (unsigned long long)got.drop_samples, (unsigned long long)got.corrupt_frames,
               (unsigned long long)got.corrupt_broken, (unsigned long long)got.dup_frames,
               (unsigned long long)got.reorder_within, (unsigned long long)got.reorder_across,
               (unsigned long long)got.burst_frames);
        VT_CHECK(got.samples == n);
        VT_CHECK(got.drop_samples == seen.drop_samples);
        VT_CHECK(got.drop_frames == seen.drop_frames);
        VT_CHECK(got.corrupt_frames == seen.corrupt_frames);
        VT_CHECK(got.corrupt_broken == seen.corrupt_broken);
        VT_CHECK(got.dup_frames == seen.dup_frames);
        VT_CHECK(got.reorder_within == seen.reorder_within);
        VT_CHECK(got.reorder_across == seen.reorder_across);
        VT_CHECK(got.burst_frames == seen.burst_frames && got.burst_frames == 150 && got.bursts == 3);
        VT_CHECK(got.frames_out == seen.frames_out);
        VT_CHECK(got.frames_out == got.frames_in - got.drop_frames + got.dup_frames + got.burst_frames);
        VT_CHECK(fd ? got.reorder_within == 0 : got.reorder_across == 0);
        /* rates match the probabilities (5 sigma; reorder across skips the next sample's draw) */
        double pn = n;
        VT_NEAR(got.drop_samples, 0.01 * pn, 5.0 * sqrt(0.01 * pn));
        VT_NEAR(got.corrupt_frames, 0.02 * pn, 5.0 * sqrt(0.02 * pn));
        VT_NEAR(got.dup_frames, 0.03 * pn, 5.0 * sqrt(0.03 * pn));
        VT_NEAR((double)(got.reorder_within + got.reorder_across), 0.04 * pn, 5.0 * sqrt(0.04 * pn) + 0.04 * 0.04 * pn);
    }

    /* same seed, same stream */
    vsr_faults a, b;
    static vsr_out_frame in[8], oa[VSR_FAULT_MAX_OUT], ob[VSR_FAULT_MAX_OUT];
    vsr_faults_init(&a, &c, 5, 1000, 0, own_ids, 5);
    vsr_faults_init(&b, &c, 5, 1000, 0, own_ids, 5);
    int same = 1;
    for (uint32_t k = 0; k < 1000; k++) {
        size_t n_in = make_sample(k, 0, in);
        size_t na = vsr_faults_sample(&a, in, n_in, oa), nb = vsr_faults_sample(&b, in, n_in, ob);
        if (na != nb || memcmp(oa, ob, na * sizeof oa[0]) != 0) same = 0;
    }
    VT_CHECK(same);
    vsr_faults_free(&a);
    vsr_faults_free(&b);
}

/* ---- double reference of the node's algorithm ----------------------------- */

/* CONING2 on exact increments drifts at the theory's alpha^2 Omega (Omega h)^4 / 60
 * (docs/coning.md: 5.00e-9 rad/s at 1 deg, 10.0123 Hz, 1 kHz); on rate samples with
 * the cubic reconstruction it stays near 1e-8 rad/s. */
static void check_reference(void)
{
    for (int fd = 0; fd <= 1; fd++) {
        vsr_scn_config c;
        vsr_scn_config_default(&c);
        c.duration_s = 20.0;
        char err[256];
        vsr_scn *s = vsr_scn_open(&c, err, sizeof err);
        if (!VT_CHECK(s != NULL)) return;
        vsr_dquat q;
        vsr_scn_q_first(s, &q);
        vsr_ref r;
        vsr_ref_init(&r, q, fd);
        vsr_scn_sample o, last = { 0 };
        while (vsr_scn_next(s, &o)) {
            if (o.k > 0) vsr_ref_add_ideal(&r, o.omega_b, o.dtheta_b, o.dt);
            last = o;
        }
        double e = vsr_dq_angle_between(last.q_nb, vsr_ref_get(&r));
        double a = c.cone_half_angle, om = 2.0 * M_PI * c.cone_freq_hz, h = 1e-3;
        double theory = a * a * om * pow(om * h, 4) / 60.0 * last.t;
        printf("  reference %s: error %.3g rad after %.0f s (coning2 theory %.3g)\n", fd ? "fd" : "rate", e, last.t, theory);
        if (fd) VT_NEAR(e, theory, 0.3 * theory);
        else VT_LE(e, 5e-7);
        vsr_scn_close(s);
    }
}

/* ---- Linux <-> portable CAN frames ------------------------------------------ */

static bool same_portable(const vsr_can_frame *a, const vsr_can_frame *b)
{
    return a->id == b->id && a->flags == b->flags && a->len == b->len && memcmp(a->data, b->data, a->len) == 0;
}

static void check_canio(void)
{
    static const struct { uint32_t id; uint8_t flags, len; } cases[] = {
        { 0x123, 0, 8 }, { 0x7FF, 0, 0 }, { 0x1ABCDEF0, VSR_CAN_FLAG_EFF, 5 },
        { 0x321, VSR_CAN_FLAG_RTR, 0 }, { 0x1FFFFFFF, VSR_CAN_FLAG_EFF | VSR_CAN_FLAG_RTR, 0 },
        { 0x040, VSR_CAN_FLAG_ERR, 8 },                        /* CAN_ERR_BUSOFF */
        { 0x200, VSR_CAN_FLAG_ERR, 8 },                        /* CAN_ERR_CNT */
        { 0x1FFFFFFF, VSR_CAN_FLAG_ERR, 8 },                   /* every error class bit */
        { 0x150, VSR_CAN_FLAG_FD, 64 }, { 0x150, VSR_CAN_FLAG_FD | VSR_CAN_FLAG_BRS, 12 },
        { 0x1000150, VSR_CAN_FLAG_FD | VSR_CAN_FLAG_BRS | VSR_CAN_FLAG_EFF, 48 },
    };
    int bad = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        vsr_can_frame p, back;
        memset(&p, 0, sizeof p);
        p.id = cases[i].id; p.flags = cases[i].flags; p.len = cases[i].len;
        for (unsigned k = 0; k < p.len; k++) p.data[k] = (uint8_t)(37u * k + i);
        struct canfd_frame lf;
        int fd = vsr_canio_from_portable(&p, &lf);
        if (fd != ((p.flags & VSR_CAN_FLAG_FD) != 0)) bad++;
        if (((lf.can_id & CAN_ERR_FLAG) != 0) != ((p.flags & VSR_CAN_FLAG_ERR) != 0)) bad++;
        vsr_canio_to_portable(&lf, fd ? CANFD_MTU : CAN_MTU, &back);
        if (!same_portable(&p, &back)) { bad++; printf("    case %zu: id %#x flags %#x -> %#x flags %#x\n", i,
                                                   (unsigned)p.id, p.flags, (unsigned)back.id, back.flags); }
    }
    VT_CHECK(bad == 0);
    /* A length past the frame's capacity is cut, not copied past the buffer. */
    vsr_can_frame p, back;
    memset(&p, 0, sizeof p);
    p.id = 0x10; p.len = 64;
    struct canfd_frame lf;
    VT_CHECK(vsr_canio_from_portable(&p, &lf) == 0 && lf.len == CAN_MAX_DLEN);
    lf.len = 200;
    vsr_canio_to_portable(&lf, CANFD_MTU, &back);
    VT_CHECK(back.len == CANFD_MAX_DLEN && (back.flags & VSR_CAN_FLAG_FD));
    /* A Linux error frame as the kernel delivers it (can_id = CAN_ERR_FLAG | class). */
    memset(&lf, 0, sizeof lf);
    lf.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED; lf.len = CAN_ERR_DLC;
    vsr_canio_to_portable(&lf, CAN_MTU, &back);
    VT_CHECK(back.flags == VSR_CAN_FLAG_ERR && back.id == CAN_ERR_RESTARTED && back.len == CAN_ERR_DLC);
}

int main(void)
{
    vt_suite = "scenario";
    check_truth(VSR_SCN_STATIC, 1.0, 1000.0, 1e-12);
    check_truth(VSR_SCN_CONSTANT, 2.0, 1000.0, 1e-10);
    check_truth(VSR_SCN_CONING, 2.0, 1000.0, 1e-9);
    check_truth(VSR_SCN_TUMBLE, 5.0, 1000.0, 1e-9);
    check_truth(VSR_SCN_MIXED, 3.0, 1000.0, 1e-9);
    check_truth(VSR_SCN_CONING, 1.0, 285.714, 1e-8);
    check_rate_change();
    check_closed_forms();
    vt_suite = "replay";
    check_replay();
    vt_suite = "imu_model";
    check_imu();
    vt_suite = "faults";
    check_faults();
    vt_suite = "reference";
    check_reference();
    vt_suite = "canio";
    check_canio();
    printf("%lu passed, %lu failed\n", vt_passed, vt_failed);
    return vt_failed ? 1 : 0;
}
