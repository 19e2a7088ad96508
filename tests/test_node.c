/* The node logic (node.h): frames through the codec, assembler, time checks
 * and vsr_att to attitude records. Attitude is measured against a double-
 * precision truth built from the quantised rates the wire carries; gaps,
 * wraps, duplicates, time going backwards, resync, staleness and garbage are
 * each checked against the counters, and the books must balance. */
#include "vt.h"
#include "ref.h"
#include "versor/node.h"
#include <string.h>

static vsr_node N;                 /* static: same footprint on the target */
static vsr_node_output LAST;
static unsigned long NREC, NONFINITE;
/* node.h's one exception to the seq books, seen from the records alone: a
 * record of a taken sample whose seq is not after the newest record's is a
 * resync onto old samples, where the books restart; RECOUNTED sums the seqs
 * it makes count twice (from it to the newest counted before). */
static uint32_t REC_TOP;
static bool REC_ANY;
static uint64_t RECOUNTED;
static unsigned long RECOUNTS;

static vsr_vec3 v3(float x, float y, float z) { vsr_vec3 v; v.x = x; v.y = y; v.z = z; return v; }

static void drain_out(void)
{
    vsr_node_output o;
    while (vsr_node_pop_output(&N, &o)) {
        NREC++;
        if (!vsr_quat_is_finite(o.q_nb) || !vsr_vec3_is_finite(o.rate_b) || !isfinite(o.dt_s) ||
            fabs(rq_norm(rq_of(o.q_nb)) - 1.0) > 1e-5) NONFINITE++;
        LAST = o;
        bool taken = !(o.sample.flags & VSR_IMU_F_FAULT) && (o.sample.valid & VSR_IMU_VALID_GYRO);
        if (REC_ANY && taken && (int32_t)(o.seq - REC_TOP) <= 0) {
            RECOUNTED += (uint64_t)(REC_TOP - o.seq) + 1u;
            RECOUNTS++;
            REC_TOP = o.seq;
        } else if (!REC_ANY || (int32_t)(o.seq - REC_TOP) > 0) {
            REC_TOP = o.seq;
        }
        REC_ANY = true;
    }
}

static void reset(const vsr_node_config *c)
{
    VT_CHECK(vsr_node_init(&N, c));
    NREC = 0;
    NONFINITE = 0;
    REC_ANY = false;
    RECOUNTED = 0;
    RECOUNTS = 0;
}

/* A simulated sensor: wire time/seq/counter and the frames it sends. */
typedef struct {
    vsr_imu_kind kind;
    vsr_can_ids ids;
    uint64_t t_us;       /* sensor time of the next sample */
    uint32_t seq;
    uint8_t counter;
    uint64_t rx_us;      /* host clock */
    uint32_t frames;     /* frames pushed */
} sensor;

static sensor sensor_make(vsr_imu_kind kind, uint64_t t0, uint32_t seq0)
{
    sensor s;
    s.kind = kind; s.ids = vsr_can_ids_default(); s.t_us = t0; s.seq = seq0;
    s.counter = (uint8_t)(kind == VSR_IMU_DELTA ? seq0 & 0xFFu : seq0 % 15u);
    s.rx_us = 1000000u; s.frames = 0;
    return s;
}

/* A node reset to the defaults of kind with a 1 kHz period, and its sensor. */
static sensor start_1khz(vsr_imu_kind kind, uint64_t t0, uint32_t seq0)
{
    vsr_node_config c = vsr_node_config_default(kind);
    c.period_us = 1000;
    reset(&c);
    return sensor_make(kind, t0, seq0);
}

/* The next sample: rate w_b (rad/s) for classic, w_b * h for FD, h = dt_us. */
static vsr_imu_sample next_sample(sensor *se, vsr_vec3 w_b, uint32_t dt_us)
{
    se->t_us += dt_us;
    vsr_imu_sample s = vsr_imu_sample_default(se->kind);
    s.time_us = se->t_us;
    s.seq = se->seq++;
    s.counter = se->counter;
    se->counter = vsr_can_counter_next(se->kind, se->counter);
    if (se->kind == VSR_IMU_DELTA) s.dtheta_b = vsr_vec3_scale(w_b, (float)dt_us * 1e-6f);
    else s.gyro_b = w_b;
    return s;
}

static void push_frames(sensor *se, const vsr_imu_sample *s)
{
    vsr_can_frame f[4];
    size_t n = 1;
    if (se->kind == VSR_IMU_DELTA) vsr_can_encode_fd(&se->ids, s, &f[0]);
    else n = vsr_can_encode_classic(&se->ids, s, f);
    for (size_t i = 0; i < n; i++) {
        (void)vsr_node_push_frame(&N, &f[i], se->rx_us += 50u);
        se->frames++;
    }
    se->rx_us += 1000u - 50u * n;
    drain_out();
}

/* s under the sensor's next frame counter: a copy of it that the
 * assembler's duplicate check cannot match, so the node judges it. */
static void recount(sensor *se, vsr_imu_sample *s)
{
    s->counter = se->counter;
    se->counter = vsr_can_counter_next(se->kind, se->counter);
}

/* Sends one sample; returns it. */
static vsr_imu_sample send(sensor *se, vsr_vec3 w_b, uint32_t dt_us)
{
    vsr_imu_sample s = next_sample(se, w_b, dt_us);
    push_frames(se, &s);
    return s;
}

/* healthy_n - 1 more healthy samples at w_b each keep status st, and the next
 * one is VALID: st cleared exactly after the default healthy_n = 20. */
static bool clears_after_healthy_n(sensor *se, vsr_vec3 w_b, vsr_node_status st)
{
    int bad = 0;
    for (int k = 0; k < 19; k++) { send(se, w_b, 1000u); if (LAST.status != st) bad++; }
    send(se, w_b, 1000u);
    return bad == 0 && LAST.status == VSR_NODE_VALID;
}

/* A rate that is an exact multiple of the gyro LSB, so the wire carries it exactly. */
static vsr_vec3 exact_rate(int nx, int ny, int nz)
{
    return v3((float)nx * VSR_CAN_GYRO_LSB, (float)ny * VSR_CAN_GYRO_LSB, (float)nz * VSR_CAN_GYRO_LSB);
}

/* q0 (x) exp(w T) in double: the truth for a constant body rate. */
static rq truth_const(vsr_quat q0, vsr_vec3 w, double T)
{
    rv a = rv_of(w);
    a.x *= T; a.y *= T; a.z *= T;
    return rq_mul(rq_of(q0), rv_to_quat(a));
}

/* The FD equivalent: n increments dth quantised as the wire does. */
static rq truth_fd(vsr_quat q0, vsr_vec3 dth, double n)
{
    rv a;
    a.x = n * (double)dth.x; a.y = n * (double)dth.y; a.z = n * (double)dth.z;
    return rq_mul(rq_of(q0), rv_to_quat(a));
}

static vsr_quat generic_q0(void)
{
    return vsr_quat_normalize(vsr_quat_make(0.3f, -0.5f, 0.7f, 0.4f));
}

/* The very same attitude (not merely close): nothing was integrated. */
static bool same_q(vsr_quat a, vsr_quat b) { return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z; }

static void status_checks_health(void)
{
    VT_CHECK(vsr_node_get_health(&N)->status == vsr_node_get_status(&N));
}

/* ---- steady state: correct attitude, time from timestamps ------------- */

static void classic_constant_rate(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    VT_CHECK(c.method == VSR_ATT_CONING2 && c.can.kind == VSR_IMU_RATE && c.period_us == 0);
    c.q0_nb = generic_q0();
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 777000u, 100);
    vsr_vec3 w = exact_rate(400, -250, 900);
    vt_rng r = vt_rng_make(21);
    uint64_t t0 = 0;
    double worst = 0;
    int bad = 0;
    for (int k = 0; k < 3000; k++) {
        /* Jittered timestamps: 1000 +- 150 us. */
        uint32_t dt = 1000u + (uint32_t)(vt_rng_u64(&r) % 301u) - 150u;
        vsr_imu_sample s = send(&se, w, dt);
        if (k == 0) t0 = s.time_us;
        if (LAST.seq != s.seq || LAST.sample_time_us != s.time_us) bad++;
        double e = rq_angle_between(truth_const(c.q0_nb, w, (double)(s.time_us - t0) * 1e-6), rq_of(LAST.q_nb));
        if (e > worst) worst = e;
        if (k > 0 && fabs((double)LAST.dt_s - dt * 1e-6) > 1e-9) bad++;
        if (k >= 21 && LAST.status != VSR_NODE_VALID) bad++;
        if (k < 20 && LAST.status != VSR_NODE_INVALID) bad++;   /* start-up: healthy_n = 20 */
    }
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(bad == 0 && NREC == 3000 && NONFINITE == 0);
    VT_LE(worst, 2e-5);
    vt_measure("classic_const_rate_3s_err", worst, "rad");
    VT_CHECK(h->samples_in == 3000 && h->samples_ok == 3000 && h->samples_lost == 0 && h->gaps_bridged == 0);
    /* learned: the median of the first 8 intervals (their shortest, as
     * before, was low by up to the 150 us jitter) */
    VT_CHECK(h->period_us >= 950u && h->period_us <= 1050u);
    VT_CHECK(h->can.frames_rx == se.frames && h->can.frames_used == se.frames && h->invalid_periods == 0);
    VT_NEAR(LAST.rate_b.y, w.y, 1e-7);
    status_checks_health();
}

static void fd_constant_rate(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_DELTA);
    VT_CHECK(c.method == VSR_ATT_CONING2 && c.can.kind == VSR_IMU_DELTA);
    c.q0_nb = generic_q0();
    c.period_us = 500;
    reset(&c);
    sensor se = sensor_make(VSR_IMU_DELTA, 1ull << 40, 0xFFFFFFFFu - 1000u);   /* u32 seq wraps too */
    /* An increment that is an exact multiple of 1e-9 rad: 0.4 mrad etc. */
    vsr_vec3 w = v3(0.8f, -0.3f, 1.2f);
    double worst = 0;
    int bad = 0;
    vsr_imu_sample s0 = vsr_imu_sample_default(VSR_IMU_DELTA);
    for (int k = 0; k < 3000; k++) {
        vsr_imu_sample s = send(&se, w, 500u);
        if (k == 0) s0 = s;
        vsr_vec3 dth = LAST.sample.dtheta_b;   /* what the wire carried */
        /* q0 is the attitude at the first sample: k increments since. */
        double e = rq_angle_between(truth_fd(c.q0_nb, dth, (double)k), rq_of(LAST.q_nb));
        if (e > worst) worst = e;
        if (LAST.seq != s.seq) bad++;
    }
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(bad == 0 && NREC == 3000 && NONFINITE == 0);
    VT_LE(worst, 2e-5);
    vt_measure("fd_const_rate_1.5s_err", worst, "rad");
    VT_CHECK(h->samples_ok == 3000 && h->samples_lost == 0 && h->period_us == 500u);
    VT_CHECK(LAST.status == VSR_NODE_VALID && LAST.sample_time_us == s0.time_us + 2999u * 500u);
    VT_NEAR(LAST.rate_b.z, 1.2, 1e-5);
}

/* ---- gaps --------------------------------------------------------------- */

static void gaps(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        vsr_node_config c = vsr_node_config_default(kd);
        c.q0_nb = generic_q0();
        c.period_us = 1000;
        reset(&c);
        sensor se = sensor_make(kd, 50000u, 7);
        vsr_vec3 w = exact_rate(300, 200, -100);
        uint64_t t0 = 0;
        for (int k = 0; k < 40; k++) { vsr_imu_sample s = send(&se, w, 1000u); if (k == 0) t0 = s.time_us; }
        VT_CHECK(LAST.status == VSR_NODE_VALID);
        /* Three samples never arrive: bridged, DEGRADED for healthy_n samples. */
        for (int k = 0; k < 3; k++) (void)next_sample(&se, w, 1000u);
        vsr_imu_sample s = send(&se, w, 1000u);
        const vsr_node_health *h = vsr_node_get_health(&N);
        VT_CHECK(h->gaps_bridged == 1 && h->samples_lost == 3 && LAST.bridged == 3);
        VT_CHECK(LAST.status == VSR_NODE_DEGRADED && LAST.integrated);
        VT_NEAR(LAST.dt_s, 0.004, 1e-9);
        /* Constant rate: bridging loses nothing. */
        double T = (double)(s.time_us - t0) * 1e-6;
        rq truth = kind ? truth_fd(c.q0_nb, LAST.sample.dtheta_b, 43.0) : truth_const(c.q0_nb, w, T);
        VT_LE(rq_angle_between(truth, rq_of(LAST.q_nb)), 1e-5);
        VT_CHECK(clears_after_healthy_n(&se, w, VSR_NODE_DEGRADED));

        /* Fifty missing: a long gap, not integrated across (classic), INVALID
         * until healthy_n healthy samples. */
        vsr_quat before = LAST.q_nb;
        for (int k = 0; k < 50; k++) (void)next_sample(&se, w, 1000u);
        send(&se, w, 1000u);
        VT_CHECK(h->gaps_long == 1 && h->samples_lost == 53 && h->invalid_periods == 1);
        VT_CHECK(LAST.status == VSR_NODE_INVALID);
        if (!kind) VT_CHECK(!LAST.integrated && same_q(before, LAST.q_nb));
        else VT_LE(vsr_quat_angle_between(before, LAST.q_nb), 1.1 * 0.001 * rv_norm(rv_of(w)));  /* its own increment */
        VT_CHECK(clears_after_healthy_n(&se, w, VSR_NODE_INVALID));
        /* The long gap lost exactly its own rotation, nothing else: the attitude
         * equals truth propagated over every interval except the gap. */
        double Tg = kind ? 50.0 : 0.051;   /* classic: the 51 ms interval is skipped */
        double Tnow = kind ? 0.0 : (double)(LAST.sample_time_us - t0) * 1e-6 - Tg;
        rq t2 = kind ? truth_fd(c.q0_nb, LAST.sample.dtheta_b, (double)(LAST.seq - 7u) - Tg)
                     : truth_const(c.q0_nb, w, Tnow);
        VT_LE(rq_angle_between(t2, rq_of(LAST.q_nb)), 2e-5);
        VT_CHECK(NONFINITE == 0 && h->samples_ok == h->samples_in);
        status_checks_health();
    }
}

/* ---- time: u32 wrap, seq wrap, duplicates, backwards, resync ------------ */

static void classic_time_wrap(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.q0_nb = generic_q0();
    reset(&c);
    uint64_t t_start = 0xFFFFFFFFull - 20500u;       /* 20.5 ms before the u32 wrap */
    sensor se = sensor_make(VSR_IMU_RATE, t_start, 65520);   /* seq wraps at 65536 */
    vsr_vec3 w = exact_rate(-500, 100, 700);
    int bad = 0;
    uint64_t t_first = 0;
    uint32_t seq_first = 0;
    for (int k = 0; k < 60; k++) {
        vsr_imu_sample s = send(&se, w, 1000u);
        if (k == 0) { t_first = LAST.sample_time_us; seq_first = LAST.seq; }
        /* Unwrapped: sensor time and seq keep counting past 2^32 and 2^16. */
        if (LAST.sample_time_us != t_start + 1000u * (uint64_t)(k + 1) || LAST.seq != 65520u + (uint32_t)k) bad++;
        if (LAST.sample.time_us != (s.time_us & 0xFFFFFFFFu)) bad++;
    }
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(bad == 0 && t_first == t_start + 1000u && seq_first == 65520u);
    VT_CHECK(h->time_wraps == 1 && h->samples_lost == 0 && h->gaps_bridged == 0 && h->gaps_long == 0);
    VT_CHECK(h->time_backwards == 0 && LAST.sample_time_us > 0xFFFFFFFFull);
    rq truth = truth_const(c.q0_nb, w, 0.059);
    VT_LE(rq_angle_between(truth, rq_of(LAST.q_nb)), 1e-5);
}

static void duplicates_and_backwards(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 10000u, 0);
    vsr_vec3 w = exact_rate(100, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    unsigned long n0 = NREC;

    /* The same sample again under a new counter: a duplicate sample. */
    vsr_imu_sample s = next_sample(&se, w, 1000u);
    push_frames(&se, &s);
    vsr_quat q1 = LAST.q_nb;
    recount(&se, &s);
    push_frames(&se, &s);
    VT_CHECK(h->dup_samples == 1 && NREC == n0 + 1);
    /* A sample 5 ms older, new seq: time going backwards, rejected. */
    vsr_imu_sample b = next_sample(&se, w, 1000u);
    b.time_us -= 6000u;
    push_frames(&se, &b);
    VT_CHECK(h->time_backwards == 1 && NREC == n0 + 1 && same_q(q1, vsr_node_attitude(&N)));
    /* Same time, new seq: not advancing, rejected as well. */
    vsr_imu_sample z = next_sample(&se, w, 0u);
    z.time_us = s.time_us;
    push_frames(&se, &z);
    VT_CHECK(h->time_backwards == 2 && NREC == n0 + 1);
    /* The stream goes on: two seqs were skipped by the rejected ones. */
    send(&se, w, 1000u);
    VT_CHECK(NREC == n0 + 2 && LAST.integrated && h->time_backwards == 2 && h->resyncs == 0);
    VT_CHECK(h->samples_lost == 0 && LAST.bridged == 1);   /* the two rejected seqs arrived: not lost */
    VT_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid);
    VT_CHECK(h->can.samples_ok == h->samples_in);
}

/* One bogus sample far ahead (valid CRC): a long gap; the real stream then
 * looks "backwards" until resync_n of its samples agree, then it is adopted. */
static void resync_after_bogus_jump(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = start_1khz(kd, 3000000u, 10);
        vsr_vec3 w = exact_rate(0, 0, 200);
        for (int k = 0; k < 30; k++) send(&se, w, 1000u);
        vsr_imu_sample j = next_sample(&se, w, 1000u);
        j.time_us += kind ? (1ull << 62) : 0x7FFF0000u;   /* far ahead (classic: still "forward") */
        push_frames(&se, &j);
        const vsr_node_health *h = vsr_node_get_health(&N);
        VT_CHECK(h->gaps_long == 1 && LAST.status == VSR_NODE_INVALID);
        uint64_t tj = LAST.sample_time_us;
        for (int k = 0; k < 4; k++) send(&se, w, 1000u);
        VT_CHECK(h->time_backwards == 4 && h->resyncs == 0 && LAST.sample_time_us == tj);
        vsr_imu_sample s = send(&se, w, 1000u);
        VT_CHECK(h->resyncs == 1 && LAST.seq == s.seq && (LAST.sample.time_us == s.time_us || !kind));
        VT_CHECK(LAST.status == VSR_NODE_INVALID && LAST.sample_time_us < tj);
        for (int k = 0; k < 20; k++) send(&se, w, 1000u);
        VT_CHECK(LAST.status == VSR_NODE_VALID && h->time_backwards == 4 && h->gaps_long == 1);
        VT_CHECK(LAST.sample_time_us == (kind ? s.time_us + 20000u : 3000000u + 1000u * 56u));
        VT_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid);
    }
    /* FD: a jump to the last u64 time from a sample below half a period (the
     * first, at 0) is a long gap too; its count of periods once wrapped to
     * 0 there (review finding: integrated over 1.8e13 s, status VALID) */
    sensor se = start_1khz(VSR_IMU_DELTA, 0, 0);
    vsr_vec3 w = exact_rate(0, 0, 200);
    vsr_imu_sample s0 = next_sample(&se, w, 0u), s1 = next_sample(&se, w, 1000u);
    s1.time_us = UINT64_MAX;
    push_frames(&se, &s0);
    push_frames(&se, &s1);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(h->samples_ok == 2 && h->gaps_long == 1 && LAST.status == VSR_NODE_INVALID);
    VT_CHECK(LAST.sample_time_us == UINT64_MAX && vsr_vec3_is_finite(LAST.rate_b));
}

/* ---- stale input, sensor-invalid and clipped samples ------------------ */

static void stale_invalid_clipped(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(10, 20, 30);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(vsr_node_get_status(&N) == VSR_NODE_VALID);
    /* Nothing for 49 ms: fine; 51 ms: stale. */
    (void)vsr_node_poll(&N, se.rx_us + 49000u - 1000u);
    VT_CHECK(h->stale_events == 0 && vsr_node_get_status(&N) == VSR_NODE_VALID);
    (void)vsr_node_poll(&N, se.rx_us + 51000u);
    VT_CHECK(h->stale_events == 1 && vsr_node_get_status(&N) == VSR_NODE_INVALID && h->invalid_periods == 1);
    (void)vsr_node_poll(&N, se.rx_us + 90000u);
    VT_CHECK(h->stale_events == 1);     /* one episode */
    /* The sensor kept running; 60 samples never reached us: long gap. */
    for (int k = 0; k < 60; k++) (void)next_sample(&se, w, 1000u);
    se.rx_us += 60000u;
    send(&se, w, 1000u);
    VT_CHECK(h->gaps_long == 1 && h->samples_lost == 60 && LAST.status == VSR_NODE_INVALID && h->invalid_periods == 1);
    for (int k = 0; k < 20; k++) send(&se, w, 1000u);
    VT_CHECK(LAST.status == VSR_NODE_VALID);

    /* Sensor fault flag: recorded, not integrated, next sample bridges; not lost. */
    vsr_quat q = LAST.q_nb;
    vsr_imu_sample f = next_sample(&se, w, 1000u);
    f.flags = VSR_IMU_F_FAULT;
    push_frames(&se, &f);
    VT_CHECK(h->samples_invalid == 1 && !LAST.integrated && LAST.status == VSR_NODE_DEGRADED);
    VT_CHECK(same_q(q, LAST.q_nb) && LAST.seq == f.seq);
    vsr_imu_sample g = next_sample(&se, w, 1000u);
    g.valid = VSR_IMU_VALID_ACCEL;   /* gyro invalid */
    push_frames(&se, &g);
    VT_CHECK(h->samples_invalid == 2);
    send(&se, w, 1000u);
    VT_CHECK(h->samples_lost == 60 && h->gaps_bridged == 1 && LAST.bridged == 2 && LAST.integrated);
    VT_NEAR(LAST.dt_s, 0.003, 1e-9);

    /* A clipped gyro: integrated, DEGRADED, counted. */
    for (int k = 0; k < 25; k++) send(&se, w, 1000u);
    VT_CHECK(LAST.status == VSR_NODE_VALID);
    send(&se, v3(40.0f, 0.0f, 0.0f), 1000u);
    VT_CHECK(h->samples_clipped == 1 && LAST.status == VSR_NODE_DEGRADED && LAST.integrated);
    VT_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid);
    status_checks_health();
}

/* A 50 Hz sensor with the automatic thresholds: a 100 ms gap of four
 * samples is bridged, not "long", and 70 ms of silence is not stale. */
static void low_rate_automatic_thresholds(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    VT_CHECK(c.max_gap_us == 0 && c.stale_us == 0);
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(30, 0, -30);
    for (int k = 0; k < 30; k++) { send(&se, w, 20000u); se.rx_us += 19000u; }
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(h->period_us == 20000u && LAST.status == VSR_NODE_VALID);
    (void)vsr_node_poll(&N, se.rx_us + 70000u);
    VT_CHECK(h->stale_events == 0);
    for (int k = 0; k < 4; k++) (void)next_sample(&se, w, 20000u);
    se.rx_us += 100000u;
    send(&se, w, 20000u);
    VT_CHECK(h->gaps_bridged == 1 && h->gaps_long == 0 && LAST.status == VSR_NODE_DEGRADED && LAST.bridged == 4);
    /* Five missing once the period is known (120 ms, beyond the 100 ms of the
     * learning phase): still bridged, by the count. */
    for (int k = 0; k < 20; k++) { send(&se, w, 20000u); se.rx_us += 19000u; }
    for (int k = 0; k < 5; k++) (void)next_sample(&se, w, 20000u);
    se.rx_us += 120000u;
    send(&se, w, 20000u);
    VT_CHECK(h->gaps_bridged == 2 && h->gaps_long == 0 && LAST.bridged == 5);
    (void)vsr_node_poll(&N, se.rx_us + 470000u);
    VT_CHECK(h->stale_events == 0);
    (void)vsr_node_poll(&N, se.rx_us + 490000u);
    VT_CHECK(h->stale_events == 1 && vsr_node_get_status(&N) == VSR_NODE_INVALID);
}

/* ---- reordering and interleaving at node level ------------------------ */

static void reorder_interleave(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.q0_nb = generic_q0();
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(-200, 600, 50);
    vsr_can_frame foreign;
    foreign.id = 0x7E8; foreign.len = 8; foreign.flags = 0;
    for (int i = 0; i < 64; i++) foreign.data[i] = 0xAA;
    int bad = 0;
    uint32_t seq_expect = 0;
    for (int k = 0; k < 200; k += 2) {
        vsr_imu_sample a = next_sample(&se, w, 1000u), b = next_sample(&se, w, 1000u);
        vsr_can_frame fa[4], fb[4];
        vsr_can_encode_classic(&se.ids, &a, fa);
        vsr_can_encode_classic(&se.ids, &b, fb);
        /* b's TIME and GYRO overtake a's ACCEL (mailbox priority), foreign
         * frames in between. */
        const vsr_can_frame *order[7] = {&fa[0], &fa[1], &fb[0], &foreign, &fb[1], &fa[2], &fb[2]};
        for (int i = 0; i < 7; i++) {
            (void)vsr_node_push_frame(&N, order[i], se.rx_us += 150u);
            vsr_node_output o;
            while (vsr_node_pop_output(&N, &o)) {
                if (o.seq != seq_expect++) bad++;
                LAST = o;
            }
        }
    }
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(bad == 0 && seq_expect == 200);
    VT_CHECK(h->time_backwards == 0 && h->samples_lost == 0 && h->can.unknown_id == 100 && h->can.incomplete_frames == 0);
    VT_LE(rq_angle_between(truth_const(c.q0_nb, w, 0.199), rq_of(LAST.q_nb)), 1e-5);
}

/* ---- accounting under faults ------------------------------------------- */

/* A sender with faults: frames dropped, corrupted, duplicated, error frames,
 * foreign traffic. Every frame sent is received and ends in exactly one
 * class; every sample sent is either accepted or counted lost. */
static void accounting_under_faults(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        vsr_node_config c = vsr_node_config_default(kd);
        reset(&c);
        sensor se = sensor_make(kd, 123456u, 0);
        vt_rng r = vt_rng_make(31 + (unsigned)kind);
        vsr_vec3 w = exact_rate(50, -60, 70);
        uint32_t sent_frames = 0, dropped = 0;
        const uint32_t NS = 5000;
        for (uint32_t k = 0; k < NS; k++) {
            vsr_imu_sample s = next_sample(&se, w, 1000u);
            s.has_mag = kd == VSR_IMU_RATE && (k % 10u) == 0;
            vsr_can_frame f[4];
            size_t n = 1;
            if (kd == VSR_IMU_DELTA) vsr_can_encode_fd(&se.ids, &s, &f[0]);
            else n = vsr_can_encode_classic(&se.ids, &s, f);
            if (k == NS - 1) n = kd == VSR_IMU_DELTA ? 1 : 3;   /* the last one arrives whole */
            for (size_t i = 0; i < n; i++) {
                uint64_t x = vt_rng_u64(&r);
                if (k > 0 && k < NS - 1 && (x % 100u) == 0) { dropped++; continue; }           /* lost on the bus */
                vsr_can_frame g = f[i];
                if (k > 0 && k < NS - 1 && (x % 100u) == 1) g.data[(x >> 8) % 8u] ^= 0x04;      /* corrupted */
                (void)vsr_node_push_frame(&N, &g, se.rx_us += 100u); sent_frames++;
                if ((x % 100u) == 2) { (void)vsr_node_push_frame(&N, &g, se.rx_us += 10u); sent_frames++; }  /* repeated */
                if ((x % 50u) == 3) {
                    vsr_can_frame e = g; e.flags = VSR_CAN_FLAG_ERR; e.len = 8;
                    (void)vsr_node_push_frame(&N, &e, se.rx_us += 10u); sent_frames++;
                }
                if ((x % 7u) == 4) {
                    vsr_can_frame o = g; o.id = 0x321; o.flags = 0; o.len = 8;
                    (void)vsr_node_push_frame(&N, &o, se.rx_us += 10u); sent_frames++;
                }
            }
            se.rx_us += 500u;
            drain_out();
        }
        (void)vsr_node_poll(&N, se.rx_us + 100000u);
        drain_out();
        const vsr_node_health *h = vsr_node_get_health(&N);
        const vsr_can_asm_stats *st = &h->can;
        VT_CHECK(st->frames_rx == sent_frames);
        VT_CHECK(st->frames_rx == st->frames_used + vsr_can_asm_rejected(st) + st->frames_pending);
        VT_CHECK(st->frames_pending == 0);
        VT_CHECK(st->samples_ok == h->samples_in);
        VT_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid);
        /* Samples: every one sent is accepted or counted lost. */
        VT_CHECK(h->samples_ok + h->samples_lost == NS);
        VT_CHECK(h->dup_samples == 0 && h->time_backwards == 0 && NONFINITE == 0);
        VT_CHECK(st->bad_crc > 0 && st->duplicates > 0 && st->err_frames > 0 && st->unknown_id > 0);
        VT_CHECK(dropped > 0 && h->samples_lost > 0 && h->gaps_bridged > 0);
        if (!kind) VT_CHECK(st->incomplete_samples > 0);
        vt_measure(kind ? "fd_faults_samples_lost" : "classic_faults_samples_lost", h->samples_lost, "samples");
        status_checks_health();
    }
}

/* ---- garbage: any frames, any times, never NaN, books balance --------- */

static void garbage(void)
{
    vt_rng r = vt_rng_make(41);
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        vsr_node_config c = vsr_node_config_default(kd);
        reset(&c);
        vsr_can_ids ids = vsr_can_ids_default();
        uint64_t rx = 0;
        uint32_t pushed = 0;
        for (int k = 0; k < 20000; k++) {
            uint64_t x = vt_rng_u64(&r);
            vsr_can_frame g;
            if ((x & 3u) != 0) {
                /* A well-formed sample with hostile fields: random time/seq/
                 * counter/flags/validity, huge values, time jumps and wraps. */
                vsr_imu_sample s = vsr_imu_sample_default(kd);
                uint64_t y = vt_rng_u64(&r);
                s.time_us = (y & 1u) ? y : (uint64_t)k * 1000u + (y >> 60);
                s.seq = (y & 2u) ? (uint32_t)(y >> 32) : (uint32_t)k;
                s.counter = (uint8_t)((y & 4u) ? (y >> 24) : (uint64_t)k);
                s.flags = (uint8_t)(y >> 40);
                s.valid = (uint8_t)((y & 8u) ? (y >> 48) : 7u);
                s.clip = (uint16_t)(y >> 52);
                s.gyro_b = v3((float)vt_rng_uniform(&r, -40, 40), (float)vt_rng_uniform(&r, -40, 40), 0.0f);
                s.dtheta_b = v3((float)vt_rng_uniform(&r, -3, 3), 0.1f, (float)vt_rng_uniform(&r, -3, 3));
                vsr_can_frame f[4];
                size_t n = 1;
                if ((y & 16u) == 0) vsr_can_encode_fd(&ids, &s, &f[0]);
                else n = vsr_can_encode_classic(&ids, &s, f);
                for (size_t i = 0; i < n; i++) {
                    if ((vt_rng_u64(&r) & 7u) == 0) continue;
                    uint64_t t = (y & 0x7000u) == 0x7000u ? vt_rng_u64(&r) : (rx += 37u);
                    (void)vsr_node_push_frame(&N, &f[i], t); pushed++;
                }
            } else {
                g.id = (uint32_t)((x >> 8) % 0x900u);
                g.len = (uint8_t)(x >> 20);
                g.flags = (uint8_t)((x >> 28) & (x >> 36));
                for (int b = 0; b < 64; b++) g.data[b] = (uint8_t)vt_rng_u64(&r);
                if (x & 0x40u) vsr_can_seal(&g);
                (void)vsr_node_push_frame(&N, &g, rx += 11u); pushed++;
            }
            if ((x & 0xFF0000u) == 0) (void)vsr_node_poll(&N, rx += 100000u);
            drain_out();
            vsr_quat q = vsr_node_attitude(&N);
            if (!vsr_quat_is_finite(q)) NONFINITE++;
        }
        const vsr_node_health *h = vsr_node_get_health(&N);
        const vsr_can_asm_stats *st = &h->can;
        VT_CHECK(NONFINITE == 0 && h->numeric_faults == 0);
        VT_CHECK(st->frames_rx == pushed);
        VT_CHECK(st->frames_rx == st->frames_used + vsr_can_asm_rejected(st) + st->frames_pending);
        VT_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid);
        VT_CHECK(st->samples_ok == h->samples_in + (uint32_t)vsr_can_asm_ready(&N.can));
        VT_CHECK(h->samples_ok > 50 && h->time_backwards > 0 && h->gaps_long > 0);
        VT_CHECK(fabs(rq_norm(rq_of(vsr_node_attitude(&N))) - 1.0) < 1e-5);
    }
}

/* ---- late delivery: stalls, bursts, late copies (node.h's seq books) --- */

static vsr_node REF;               /* the same stream without the extra deliveries */

/* A sample's frames to node nd from host time *rx on, frame_gap_us apart. */
static void feed(vsr_node *nd, const vsr_can_ids *ids, const vsr_imu_sample *s, uint64_t *rx, uint32_t frame_gap_us)
{
    vsr_can_frame f[4];
    size_t n = 1;
    if (s->kind == VSR_IMU_DELTA) vsr_can_encode_fd(ids, s, &f[0]);
    else n = vsr_can_encode_classic(ids, s, f);
    for (size_t i = 0; i < n; i++) (void)vsr_node_push_frame(nd, &f[i], *rx += frame_gap_us);
}

/* Delivers s to N (and to REF at the same host times when also_ref). */
static void deliver(sensor *se, const vsr_imu_sample *s, uint32_t frame_gap_us, bool also_ref)
{
    uint64_t rx_ref = se->rx_us;
    feed(&N, &se->ids, s, &se->rx_us, frame_gap_us);
    drain_out();
    if (also_ref) {
        vsr_node_output o;
        feed(&REF, &se->ids, s, &rx_ref, frame_gap_us);
        while (vsr_node_pop_output(&REF, &o)) {}
    }
}

/* node.h's books for a sender whose seq and time advance together, seqs
 * first..last (unwrapped) received: each is exactly one of samples_ok,
 * samples_invalid, time_backwards with a seq ahead (back_ahead) or
 * samples_lost, plus the seqs counted twice by a resync onto old samples
 * (RECOUNTED, node.h's exception); and the sample identities. */
static bool books_balance(uint64_t first, uint64_t last, uint32_t back_ahead)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    uint64_t sum = (uint64_t)h->samples_ok + h->samples_invalid + back_ahead + h->samples_lost;
    bool ok = VT_CHECK(sum == last - first + 1u + RECOUNTED);
    ok &= VT_CHECK(RECOUNTS <= h->resyncs);
    ok &= VT_CHECK(h->can.samples_ok == h->samples_in + (uint32_t)vsr_can_asm_ready(&N.can));
    ok &= VT_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid);
    if (!ok)
        printf("    seqs %llu..%llu (%llu, + %llu recounted): ok %lu invalid %lu lost %lu (+ %lu backwards ahead) = %llu; "
               "in %lu dup %lu backwards %lu resyncs %lu stale %lu long %lu bridged %lu\n", (unsigned long long)first,
               (unsigned long long)last, (unsigned long long)(last - first + 1u), (unsigned long long)RECOUNTED,
               (unsigned long)h->samples_ok, (unsigned long)h->samples_invalid, (unsigned long)h->samples_lost,
               (unsigned long)back_ahead, (unsigned long long)sum, (unsigned long)h->samples_in,
               (unsigned long)h->dup_samples, (unsigned long)h->time_backwards, (unsigned long)h->resyncs,
               (unsigned long)h->stale_events, (unsigned long)h->gaps_long, (unsigned long)h->gaps_bridged);
    return ok;
}

/* The anomaly seen once in a loaded VM (ok + lost = sent + 3): the sender
 * stalls for longer than stale_us (the node polls, goes stale), then its
 * samples arrive late in a burst, and copies of five of them (a replay, or a
 * gateway repeating) arrive right after, mutually consistent and older than
 * the newest. They are old samples of the live timeline, not a new one: each
 * is time_backwards, the node does not resync onto them, and its attitude is
 * that of the stream alone. (Before the fix: a resync onto the fifth copy,
 * counted ok again, and its two successors counted lost again: + 3.) */
static void late_copies_after_stall(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        vsr_node_config c = vsr_node_config_default(kd);
        c.q0_nb = generic_q0();
        reset(&c);
        VT_CHECK(vsr_node_init(&REF, &c));
        const uint32_t P = 5000;   /* 200 Hz, as in the VM runs */
        sensor se = sensor_make(kd, 7000000u, 500);
        vsr_vec3 w = exact_rate(300, -200, 100);
        static vsr_imu_sample sent[100];
        int ns = 0;
        for (int k = 0; k < 30; k++) {
            sent[ns] = next_sample(&se, w, P);
            deliver(&se, &sent[ns++], 50u, true);
            se.rx_us += P - 200u;
        }
        /* 200 ms without a frame; versor-node polls every 10 ms. */
        for (int k = 0; k < 20; k++) {
            se.rx_us += 10000u;
            (void)vsr_node_poll(&N, se.rx_us);
            (void)vsr_node_poll(&REF, se.rx_us);
        }
        const vsr_node_health *h = vsr_node_get_health(&N);
        VT_CHECK(h->stale_events == 1 && vsr_node_get_status(&N) == VSR_NODE_INVALID);
        /* The 40 samples of the stall arrive at once, then copies of 40..44
         * (older than the samples the assembler remembers: they reach the
         * node, which drops them as time_backwards). */
        for (int k = 0; k < 40; k++) { sent[ns] = next_sample(&se, w, P); deliver(&se, &sent[ns++], 20u, true); }
        for (int k = 40 - 30; k <= 44 - 30; k++) deliver(&se, &sent[30 + k], 20u, false);
        VT_CHECK(h->time_backwards == 5 && h->resyncs == 0 && LAST.seq == sent[ns - 1].seq);
        for (int k = 0; k < 25; k++) {
            sent[ns] = next_sample(&se, w, P);
            deliver(&se, &sent[ns++], 50u, true);
            se.rx_us += P - 200u;
        }
        VT_CHECK(h->resyncs == 0 && h->samples_lost == 0 && h->samples_ok == (uint32_t)ns && h->time_backwards == 5);
        VT_CHECK(h->samples_ok + h->samples_lost == (uint32_t)ns);   /* the identity the VM run checks */
        books_balance(500u, 500u + (uint64_t)ns - 1u, 0);
        VT_CHECK(same_q(vsr_node_attitude(&N), vsr_node_attitude(&REF)) && LAST.status == VSR_NODE_VALID);
        VT_CHECK(NONFINITE == 0);
    }
}

/* node.h's exception: old samples arriving after the timeline has accepted
 * nothing for stale_us look like a sensor that restarted on its old timeline
 * (the protocol cannot tell): resync_n of them are taken, and the books
 * restart at the one taken, so the seqs from it to the newest counted before
 * count twice. Here copies of 20..24 come first after a 100 ms pause (the
 * sensor ran on: 100 samples lost), then the stream resumes at 140. */
static void quiet_copies_taken_as_restart(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = start_1khz(kd, 3000000u, 2000);
        vsr_vec3 w = exact_rate(10, -20, 30);
        static vsr_imu_sample sent[40];
        for (int k = 0; k < 40; k++) { sent[k] = next_sample(&se, w, 1000u); deliver(&se, &sent[k], 50u, false); se.rx_us += 850u; }
        for (int k = 0; k < 10; k++) (void)vsr_node_poll(&N, se.rx_us += 10000u);
        const vsr_node_health *h = vsr_node_get_health(&N);
        VT_CHECK(h->stale_events == 1 && h->resyncs == 0);
        for (int k = 20; k < 25; k++) deliver(&se, &sent[k], 20u, false);
        VT_CHECK(h->resyncs == 1 && h->time_backwards == 4 && LAST.seq == 2024u && LAST.status == VSR_NODE_INVALID);
        VT_CHECK(RECOUNTS == 1 && RECOUNTED == 16u);   /* 2024 .. 2039 */
        for (int k = 0; k < 100; k++) (void)next_sample(&se, w, 1000u);
        for (int k = 0; k < 30; k++) { vsr_imu_sample s = next_sample(&se, w, 1000u); deliver(&se, &s, 50u, false); se.rx_us += 850u; }
        VT_CHECK(h->samples_ok == 71u && h->samples_lost == 115u && LAST.seq == 2169u && LAST.status == VSR_NODE_VALID);
        books_balance(2000u, 2169u, 0);
    }
}

/* A sample whose time is a bogus jump ahead (its seq is right), then the
 * stream, one sample of it lost: the stream's samples are time_backwards with
 * a seq ahead until resync_n of them agree; the lost one is lost. */
static void bogus_jump_books(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = start_1khz(kd, 9000000u, 65500);   /* classic: seq wraps in the run */
        vsr_vec3 w = exact_rate(0, 50, 0);
        for (int k = 0; k < 30; k++) send(&se, w, 1000u);
        vsr_imu_sample j = next_sample(&se, w, 1000u);
        j.time_us += kind ? (1ull << 50) : 0x40000000u;
        push_frames(&se, &j);
        send(&se, w, 1000u);
        (void)next_sample(&se, w, 1000u);                /* never arrives */
        for (int k = 0; k < 4; k++) send(&se, w, 1000u);
        const vsr_node_health *h = vsr_node_get_health(&N);
        VT_CHECK(h->resyncs == 1 && h->time_backwards == 4 && h->samples_lost == 1 && h->gaps_long == 1);
        for (int k = 0; k < 10; k++) send(&se, w, 1000u);
        books_balance(65500u, 65500u + 46u, 4);
        VT_CHECK(LAST.seq == 65546u && RECOUNTS == 0);
    }
}

/* Sensor-invalid samples repeated (a copy under another counter, one that
 * got past the assembler's memory) and overtaking: each seq is counted once. */
static void invalid_repeated_and_reordered(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = start_1khz(kd, 100000u, 40);
        vsr_vec3 w = exact_rate(-30, 0, 60);
        for (int k = 0; k < 30; k++) send(&se, w, 1000u);
        const vsr_node_health *h = vsr_node_get_health(&N);
        /* Three invalid ones, a late copy of the first, then a good one. */
        vsr_imu_sample a[3];
        for (int k = 0; k < 3; k++) { a[k] = next_sample(&se, w, 1000u); a[k].flags = VSR_IMU_F_FAULT; push_frames(&se, &a[k]); }
        vsr_imu_sample a0 = a[0];                            /* under the next counter: past the assembler */
        recount(&se, &a0);
        push_frames(&se, &a0);
        VT_CHECK(h->samples_invalid == 3 && h->time_backwards == 1 && h->can.duplicates == 0);
        send(&se, w, 1000u);
        VT_CHECK(LAST.bridged == 3 && LAST.integrated && h->samples_lost == 0);
        /* The same invalid sample again under the next counter: a duplicate. */
        vsr_imu_sample b = next_sample(&se, w, 1000u);
        b.valid = VSR_IMU_VALID_ACCEL;
        push_frames(&se, &b);
        recount(&se, &b);
        push_frames(&se, &b);
        VT_CHECK(h->samples_invalid == 4 && h->dup_samples == 1);
        /* An invalid sample overtakes a good one: the good one, older than a
         * sample already counted, is time_backwards, and stays lost. */
        vsr_imu_sample g = next_sample(&se, w, 1000u), f = next_sample(&se, w, 1000u);
        f.flags = VSR_IMU_F_FAULT;
        push_frames(&se, &f);
        push_frames(&se, &g);
        send(&se, w, 1000u);
        VT_CHECK(h->samples_invalid == 5 && h->time_backwards == 2 && h->samples_lost == 1);
        VT_CHECK(LAST.bridged == 3 && LAST.integrated && h->resyncs == 0);   /* b, g, f */
        for (int k = 0; k < 5; k++) send(&se, w, 1000u);
        books_balance(40u, LAST.seq, 0);
        VT_CHECK(LAST.seq == 40u + 30u + 3u + 1u + 1u + 2u + 1u + 5u - 1u);
    }
}

/* A sensor that restarts (seq and time from zero) without a pause: its
 * samples are old ones of the current timeline until the timeline has
 * accepted nothing for stale_us (50 ms here); then resync_n of them are
 * taken as the new timeline. */
static void sensor_restart(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = start_1khz(kd, 8000000u, 1000);
        vsr_vec3 w = exact_rate(25, 25, 0);
        for (int k = 0; k < 40; k++) send(&se, w, 1000u);
        uint64_t rx_ok = LAST.rx_time_us;
        se.t_us = 0; se.seq = 0;
        const vsr_node_health *h = vsr_node_get_health(&N);
        int k = 0;
        while (h->resyncs == 0 && k < 200) { send(&se, w, 1000u); k++; }
        VT_CHECK(h->resyncs == 1 && LAST.seq == (uint32_t)(k - 1) && LAST.status == VSR_NODE_INVALID);
        VT_CHECK(LAST.rx_time_us > rx_ok + 50000u && LAST.rx_time_us < rx_ok + 50000u + 6000u);
        VT_CHECK(h->time_backwards == (uint32_t)(k - 1));
        VT_CHECK(h->stale_events == 1);      /* rejected samples are not live input */
        for (int i = 0; i < 20; i++) send(&se, w, 1000u);
        VT_CHECK(LAST.status == VSR_NODE_VALID && LAST.integrated && h->resyncs == 1);
    }
}

/* The sender dies and a gateway keeps repeating its last sample every
 * millisecond, each time under the next frame counter (so the assembler
 * passes it on): the repeats are dropped (dup_samples) and are not live
 * input, so the node
 * goes stale (INVALID) stale_us after the last sample it used, as on a
 * silent bus, instead of reporting VALID over a frozen attitude. */
static void replay_flood_goes_stale(void)
{
    for (int kind = 0; kind < 2; kind++) {
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = start_1khz(kd, 500000u, 300);
        vsr_vec3 w = exact_rate(5, 0, -5);
        vsr_imu_sample last = send(&se, w, 1000u);
        for (int k = 0; k < 39; k++) last = send(&se, w, 1000u);
        const vsr_node_health *h = vsr_node_get_health(&N);
        VT_CHECK(vsr_node_get_status(&N) == VSR_NODE_VALID && h->stale_events == 0);
        uint64_t rx_used = LAST.rx_time_us;
        vsr_node_status at40 = VSR_NODE_VALID, at60 = VSR_NODE_VALID;
        for (int k = 1; k <= 200; k++) {
            recount(&se, &last);
            push_frames(&se, &last);
            uint64_t quiet = se.rx_us - rx_used;
            if (quiet > 38000u && quiet < 42000u) at40 = vsr_node_get_status(&N);
            if (quiet > 58000u && quiet < 62000u) at60 = vsr_node_get_status(&N);
        }
        VT_CHECK(at40 == VSR_NODE_VALID && at60 == VSR_NODE_INVALID);
        VT_CHECK(h->stale_events == 1 && h->dup_samples == 200u && h->resyncs == 0 && h->samples_ok == 40u);
        VT_CHECK(vsr_node_get_status(&N) == VSR_NODE_INVALID);
    }
}

/* The books under random stall-like delivery, for a sender whose seq and
 * time advance together (one sample per period): a seeded channel mixes, per
 * step, in-order samples; runs of lost samples around bridge_max; sensor-
 * invalid samples; samples broken on the bus (a frame missing or corrupted);
 * repeated and swapped frames; a sample overtaken by its successor; host
 * pauses just below, just above and well beyond stale_us (polled every 10 ms
 * like versor-node), after which the samples of the pause either arrive late
 * in one burst or never; runs of late copies of recent samples; polls at host
 * times later than the frames that follow (the clock seen going back). The
 * streams start near the classic u32 us and u16 seq wraps (FD: u32 seq).
 * After each run: every seq from the first to the last exactly once in ok,
 * invalid or lost (this sender never has time_backwards with a seq ahead),
 * no resync, the sample identities, finite unit records. */
#define HIST_N 48u
static void stall_property(void)
{
#ifndef STALL_SEED                         /* -DSTALL_SEED=.. -DSTALL_RUNS=..: longer host runs */
#define STALL_SEED 0x57A11u
#define STALL_RUNS 24
#endif
    vt_rng r = vt_rng_make(STALL_SEED);
    static vsr_imu_sample hist[HIST_N];
    unsigned long samples = 0, runs_bad = 0;
    uint32_t back = 0, stale = 0, wraps = 0, longg = 0, invalid = 0, resyncs = 0;
    uint64_t recounted = 0;
    for (int run = 0; run < STALL_RUNS; run++) {
        vsr_imu_kind kd = (run & 1) ? VSR_IMU_DELTA : VSR_IMU_RATE;
        uint32_t P = (run & 4) ? 5000u : 1000u;
        vsr_node_config c = vsr_node_config_default(kd);
        if (run & 2) c.period_us = P;            /* else learned */
        reset(&c);
        uint64_t stale_wait = 24u * (uint64_t)P > 50000u ? 24u * (uint64_t)P : 50000u;   /* node.h automatic */
        uint64_t t0 = kd == VSR_IMU_RATE ? 0xFFFFFFFFull - (vt_rng_u64(&r) % (300u * (uint64_t)P))
                                         : (1ull << 40) + vt_rng_u64(&r) % 1000000u;
        uint32_t seq0 = kd == VSR_IMU_RATE ? 65535u - (uint32_t)(vt_rng_u64(&r) % 400u)
                                           : 0xFFFFFFFFu - (uint32_t)(vt_rng_u64(&r) % 400u);
        sensor se = sensor_make(kd, t0, seq0);
        vsr_vec3 w = exact_rate(120, -340, 75);
        unsigned nh = 0;                         /* samples made (index of the next) */
        for (int step = 0; step < 160; step++) {
            unsigned x = step < 3 || step >= 157 ? 0u : (unsigned)(vt_rng_u64(&r) % 100u);
            vsr_imu_sample s;
            if (x < 50u || x >= 90u) {           /* in order, in real time */
                s = next_sample(&se, w, P); hist[nh++ % HIST_N] = s;
                deliver(&se, &s, 50u, false);
                se.rx_us += P - 200u;
            } else if (x < 56u) {                /* lost: 1 .. bridge_max + 2 */
                unsigned k = 1u + (unsigned)(vt_rng_u64(&r) % (c.bridge_max + 2u));
                for (unsigned i = 0; i < k; i++) { s = next_sample(&se, w, P); hist[nh++ % HIST_N] = s; se.rx_us += P; }
            } else if (x < 59u) {                /* sensor-invalid */
                s = next_sample(&se, w, P);
                if (vt_rng_u64(&r) & 1u) s.flags |= VSR_IMU_F_FAULT; else s.valid = VSR_IMU_VALID_ACCEL;
                hist[nh++ % HIST_N] = s;
                deliver(&se, &s, 50u, false);
                se.rx_us += P - 200u;
            } else if (x < 66u) {                /* frame-level: broken, repeated, swapped */
                s = next_sample(&se, w, P); hist[nh++ % HIST_N] = s;
                vsr_can_frame f[5];
                size_t n = 1;
                if (kd == VSR_IMU_DELTA) vsr_can_encode_fd(&se.ids, &s, &f[0]);
                else n = vsr_can_encode_classic(&se.ids, &s, f);
                unsigned i = (unsigned)(vt_rng_u64(&r) % n);
                if (x < 61u) {                   /* broken: missing (classic) or bad CRC */
                    if (kd == VSR_IMU_DELTA) f[0].data[5] ^= 0x10u;
                    else { for (size_t j = i; j + 1 < n; j++) f[j] = f[j + 1]; n--; }
                } else if (x < 64u) {            /* one frame twice */
                    for (size_t j = n; j > i; j--) f[j] = f[j - 1];
                    n++;
                } else if (n > 1) {              /* two adjacent frames swapped */
                    unsigned j = i + 1u < n ? i : i - 1u;
                    vsr_can_frame t = f[j]; f[j] = f[j + 1u]; f[j + 1u] = t;
                }
                for (size_t j = 0; j < n; j++) (void)vsr_node_push_frame(&N, &f[j], se.rx_us += 50u);
                drain_out();
                se.rx_us += P - 200u;
            } else if (x < 68u) {                /* overtaken by its successor */
                vsr_imu_sample a = next_sample(&se, w, P), b = next_sample(&se, w, P);
                hist[nh++ % HIST_N] = a; hist[nh++ % HIST_N] = b;
                deliver(&se, &b, 50u, false);
                deliver(&se, &a, 50u, false);
                se.rx_us += 2u * P - 400u;
            } else if (x < 74u) {                /* a host pause around or beyond stale_us */
                unsigned y = (unsigned)(vt_rng_u64(&r) % 3u);
                uint64_t pause = y == 0 ? stale_wait - 1000u : y == 1 ? stale_wait + 1000u
                                                                  : stale_wait + vt_rng_u64(&r) % (2u * stale_wait);
                uint64_t end = se.rx_us + pause;
                while (se.rx_us + 10000u < end) (void)vsr_node_poll(&N, se.rx_us += 10000u);
                drain_out();
                se.rx_us = end;
                unsigned k = (unsigned)(pause / P);
                if (k > 40u) k = 40u;
                bool burst = (vt_rng_u64(&r) & 1u) != 0;
                for (unsigned i = 0; i < k; i++) {
                    s = next_sample(&se, w, P); hist[nh++ % HIST_N] = s;
                    if (burst) deliver(&se, &s, 20u, false);
                }
            } else if (x < 82u) {                /* a run of late copies of recent samples */
                unsigned avail = nh < HIST_N ? nh : HIST_N;
                unsigned k = 1u + (unsigned)(vt_rng_u64(&r) % 7u);
                unsigned back_by = 3u + (unsigned)(vt_rng_u64(&r) % (avail > 3u ? avail - 3u : 1u));
                if (back_by > avail) back_by = avail;
                unsigned idx = nh - back_by;
                for (unsigned i = 0; i < k && idx < nh; i++) {
                    deliver(&se, &hist[idx % HIST_N], 20u, false);
                    idx += 1u + (unsigned)(vt_rng_u64(&r) % 2u);
                }
            } else {                             /* a poll later than the next frames' times */
                uint64_t now = se.rx_us + vt_rng_u64(&r) % (2u * stale_wait);
                (void)vsr_node_poll(&N, now);
                drain_out();
                if (vt_rng_u64(&r) & 1u) se.rx_us = now;
            }
        }
        (void)vsr_node_poll(&N, se.rx_us + 1000000u);
        drain_out();
        const vsr_node_health *h = vsr_node_get_health(&N);
        /* Seqs 0 .. nh - 1 of this stream; the first and last arrived in order. */
        bool ok = books_balance(0u, (uint64_t)nh - 1u, 0);
        ok &= VT_CHECK(RECOUNTS == h->resyncs && NONFINITE == 0 && h->numeric_faults == 0 && h->output_overruns == 0);
        ok &= VT_CHECK(LAST.seq == (kd == VSR_IMU_RATE ? seq0 + nh - 1u : (uint32_t)(seq0 + nh - 1u)));
        if (!ok) { runs_bad++; printf("    run %d (kind %d, period %lu us%s)\n", run, (int)kd, (unsigned long)P, (run & 2) ? "" : " learned"); }
        samples += nh;
        back += h->time_backwards; stale += h->stale_events; wraps += h->time_wraps; longg += h->gaps_long;
        invalid += h->samples_invalid;
        resyncs += h->resyncs;
        recounted += RECOUNTED;
    }
    VT_CHECK(runs_bad == 0);
    /* The mix did what it says. */
    VT_CHECK(back > 100u && stale > 20u && wraps >= 6u && longg > 20u && invalid > 20u);
    vt_measure("stall_property_samples", (double)samples, "samples");
    vt_measure("stall_property_quiet_resyncs", (double)resyncs, "resyncs");
    vt_measure("stall_property_recounted", (double)recounted, "seqs");
}

/* ---- configuration, records and counters, corner by corner ------------- */
/* (Each check below pins a behaviour that mutation testing, make mutate,
 * found unchecked.) */

/* Each configuration limit of node.h: the bound itself accepted, one past
 * it refused. */
static void config_limits(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.method = VSR_ATT_CONING3;
    c.recon = VSR_ATT_RECON_TRAPEZOID;           /* the last value of each enum */
    VT_CHECK(vsr_node_init(&N, &c));
    c = vsr_node_config_default(VSR_IMU_RATE);
    c.healthy_n = 1; c.resync_n = 1; c.bridge_max = 255;   /* the smallest counts, the largest bridge */
    VT_CHECK(vsr_node_init(&N, &c));
    c.bridge_max = 256;
    VT_CHECK(!vsr_node_init(&N, &c));
    c = vsr_node_config_default(VSR_IMU_RATE);
    c.period_us = 1000; c.max_gap_us = 1000;      /* max_gap_us may equal the period */
    VT_CHECK(vsr_node_init(&N, &c));
    c.max_gap_us = 999;
    VT_CHECK(!vsr_node_init(&N, &c));
}

/* An attitude set from outside (any length) is taken, and integration goes
 * on from it (the integrator restarts there). */
static void set_attitude_then_integrate(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 zero = v3(0.0f, 0.0f, 0.0f);
    for (int k = 0; k < 5; k++) send(&se, zero, 1000u);
    vsr_quat q = generic_q0();
    VT_CHECK(vsr_node_set_attitude(&N, vsr_quat_scale(q, 0.5f)));   /* |q| = 1/2: normalised */
    VT_LE(vsr_quat_angle_between(vsr_node_attitude(&N), q), 1e-7);
    send(&se, zero, 1000u);
    VT_LE(vsr_quat_angle_between(LAST.q_nb, q), 1e-6);           /* went on from q, not from before */
}

/* The records of the first sample, of a sensor-invalid one and of a resync
 * carry no interval: dt_s 0, bridged 0, not integrated. */
static bool no_interval(const vsr_node_output *o) { return o->dt_s == 0.0f && o->bridged == 0 && !o->integrated; }

/* The first sample starts the timeline (an FD rate is 0: no interval yet);
 * seqs skipped before the second sample are lost. Ordinary records say
 * bridged 0. */
static void first_sample_record(void)
{
    sensor se = start_1khz(VSR_IMU_DELTA, 1000000u, 10);
    vsr_vec3 w = v3(0.5f, -0.25f, 1.0f);
    send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(NREC == 1 && no_interval(&LAST));
    VT_CHECK(LAST.rate_b.x == 0.0f && LAST.rate_b.y == 0.0f && LAST.rate_b.z == 0.0f);
    for (int k = 0; k < 2; k++) (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);
    VT_CHECK(h->samples_lost == 2 && LAST.bridged == 2 && LAST.integrated);   /* the books start at the first */
    send(&se, w, 1000u);
    VT_CHECK(LAST.bridged == 0 && LAST.dt_s > 0.0f);
}

/* FD: the node is vsr_att fed with the wire increments: vsr_att_add_dtheta_dt
 * with the record's dt_s per sample (F9), plain vsr_att_add_dtheta repeated
 * over a bridged gap (each missing increment taken equal to the new one),
 * bit for bit. */
static void fd_node_is_att(void)
{
    sensor se = start_1khz(VSR_IMU_DELTA, 1u << 20, 0);
    vsr_att ref;
    vsr_att_init(&ref, vsr_quat_identity(), VSR_ATT_CONING2);
    vt_rng r = vt_rng_make(77);
    int bad = 0, bridged = 0;
    for (int k = 0; k < 300; k++) {
        vsr_vec3 w = v3(0.8f + (float)(k % 7) * 0.01f, -0.3f, 1.2f);
        uint32_t dt = 900u + (uint32_t)(vt_rng_u64(&r) % 201u);          /* jitter: 900..1100 us */
        if (k > 0 && k % 50 == 0) (void)next_sample(&se, w, 1000u);     /* one missing */
        send(&se, w, dt);
        if (k == 0) continue;                                          /* the first is not integrated */
        if (LAST.bridged) {
            bridged++;
            for (int i = 0; i <= LAST.bridged; i++) vsr_att_add_dtheta(&ref, LAST.sample.dtheta_b);
        } else {
            vsr_att_add_dtheta_dt(&ref, LAST.sample.dtheta_b, LAST.dt_s);
        }
        if (!same_q(vsr_att_get(&ref), LAST.q_nb)) bad++;
    }
    VT_CHECK(bad == 0 && bridged == 5);
}

/* Classic: a long gap restarts the integrator at the last good attitude
 * (no interval is reconstructed from the samples before it); the record of
 * the gap says dt_s 0. */
static void classic_long_gap_restarts(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, exact_rate(-200, 100, 0), 1000u);
    for (int k = 0; k < 50; k++) (void)next_sample(&se, exact_rate(0, 0, 0), 1000u);
    vsr_vec3 w = exact_rate(3000, 0, 1500);                       /* a new rate after the gap */
    send(&se, w, 1000u);
    vsr_quat qg = LAST.q_nb;
    uint64_t tg = LAST.sample_time_us;
    VT_CHECK(vsr_node_get_health(&N)->gaps_long == 1 && LAST.dt_s == 0.0f && !LAST.integrated);
    for (int k = 0; k < 10; k++) send(&se, w, 1000u);
    VT_LE(rq_angle_between(truth_const(qg, w, (double)(LAST.sample_time_us - tg) * 1e-6), rq_of(LAST.q_nb)), 1e-6);
}

/* The interval sum: the float dt_s of the records add up to the wire's time
 * (F8: the rounding of each microsecond interval is carried on). */
static void dt_sum_is_wire_time(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    double sum = 0.0;
    uint64_t t0 = 0;
    for (int k = 0; k < 3000; k++) {
        send(&se, exact_rate(1, 0, 0), 1000u);
        if (k == 0) t0 = LAST.sample_time_us;
        else sum += (double)LAST.dt_s;
    }
    double err = fabs(sum - (double)(LAST.sample_time_us - t0) * 1e-6);
    VT_LE(err, 3e-10);
    vt_measure("dt_sum_3s_err", err, "s");
}

/* An FD interval too long for 32 bits (2^33 us, 2.4 h) is still measured. */
static void fd_huge_interval(void)
{
    sensor se = start_1khz(VSR_IMU_DELTA, 5000u, 0);
    vsr_vec3 w = v3(0.1f, 0.0f, 0.0f);
    for (int k = 0; k < 3; k++) send(&se, w, 1000u);
    vsr_imu_sample s = next_sample(&se, w, 1000u);
    s.time_us += 1ull << 33;
    push_frames(&se, &s);
    VT_CHECK(vsr_node_get_health(&N)->gaps_long == 1);
    VT_NEAR(LAST.dt_s, 8589.934592 + 0.001, 8589.9 * 1e-6);
}

/* Classic 1 kHz stream of n samples at rate w from a fresh node (period
 * unknown, the defaults). */
static sensor learning_stream(vsr_imu_kind kind, vsr_vec3 w, int n)
{
    vsr_node_config c = vsr_node_config_default(kind);
    reset(&c);
    sensor se = sensor_make(kind, 0, 0);
    for (int k = 0; k < n; k++) send(&se, w, 1000u);
    return se;
}

/* While the period is still being learned, missing samples are counted by
 * seq: up to bridge_max bridged, more a long gap, and so is any interval
 * beyond 100 ms; a seq that stands still or goes back is no gap. FD rates
 * are the increment over its own interval (a bridged one: over one of the
 * samples it stands for); after a long gap, 0. */
static void gaps_while_learning(void)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(0, 50, 0);
    sensor se = learning_stream(VSR_IMU_RATE, w, 2);
    for (int k = 0; k < 2; k++) (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);
    VT_CHECK(h->period_us == 0 && h->gaps_bridged == 1 && LAST.bridged == 2 && h->samples_lost == 2);
    for (int k = 0; k < 10; k++) (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);                                   /* 10 missing, 11 ms: long by the count */
    VT_CHECK(h->gaps_long == 1 && h->samples_lost == 12 && !LAST.integrated && h->period_us == 0);

    se = learning_stream(VSR_IMU_RATE, w, 2);
    send(&se, w, 150000u);                                 /* next seq, 150 ms later: long by time */
    VT_CHECK(h->gaps_long == 1 && h->samples_lost == 0);

    int bad = 0;
    for (int kind = 0; kind < 3; kind++) {                 /* seq: the same, 3 back, half the range on */
        se = learning_stream(VSR_IMU_RATE, w, 3);
        vsr_imu_sample s = next_sample(&se, w, 1000u);
        s.seq = kind == 0 ? s.seq - 1u : kind == 1 ? s.seq - 4u : s.seq + 0x7FFFu;
        push_frames(&se, &s);
        if (!LAST.integrated || LAST.bridged != 0 || h->gaps_bridged != 0 || h->gaps_long != 0 || h->samples_lost != 0) bad++;
    }
    VT_CHECK(bad == 0);

    se = learning_stream(VSR_IMU_DELTA, v3(1.0f, -2.0f, 0.5f), 2);
    VT_NEAR(LAST.rate_b.y, -2.0, 1e-5);                    /* dtheta / dt_s */
    for (int k = 0; k < 2; k++) (void)next_sample(&se, v3(1.0f, -2.0f, 0.5f), 1000u);
    send(&se, v3(1.0f, -2.0f, 0.5f), 1000u);
    VT_CHECK(LAST.bridged == 2 && h->period_us == 0);
    VT_NEAR(LAST.rate_b.y, -2.0, 1e-5);                    /* dtheta / (dt_s / 3) */
    for (int k = 0; k < 10; k++) (void)next_sample(&se, v3(1.0f, -2.0f, 0.5f), 1000u);
    send(&se, v3(1.0f, -2.0f, 0.5f), 1000u);
    VT_CHECK(h->gaps_long == 1 && LAST.rate_b.x == 0.0f && LAST.rate_b.y == 0.0f && LAST.rate_b.z == 0.0f);
}

/* The learned period is the median of the first 8 consecutive-seq
 * intervals, rounded: 3 of them stretched (a sensor that stalls without
 * skipping a seq) or shortened do not move it; intervals with a seq missing
 * are not learned from. */
static void period_median(void)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(0, 50, 0);
    static const uint32_t runs[3][8] = {
        {1000u, 9000u, 1000u, 1000u, 40000u, 1000u, 1000u, 2500u},   /* three stretched: 1000 */
        {1000u, 10u, 1000u, 1000u, 1u, 1000u, 997u, 300u},           /* three short: (997 + 1000) / 2 rounds up */
        {1200u, 800u, 1100u, 900u, 1050u, 950u, 1000u, 1003u},       /* jitter: (1000 + 1003) / 2 */
    };
    static const uint32_t want[3] = {1000u, 999u, 1002u};
    int bad = 0;
    for (int run = 0; run < 3; run++) {
        sensor se = learning_stream(VSR_IMU_RATE, w, 1);
        for (int k = 0; k < 7; k++) send(&se, w, runs[run][k]);
        if (h->period_us != 0u) bad++;                     /* 7 intervals: still learning */
        send(&se, w, runs[run][7]);
        if (h->period_us != want[run]) { bad++; printf("    run %d: period %lu us\n", run, (unsigned long)h->period_us); }
    }
    VT_CHECK(bad == 0);
    /* an interval with a seq skipped is no learning interval */
    sensor se = learning_stream(VSR_IMU_RATE, w, 1);
    for (int k = 0; k < 4; k++) send(&se, w, 1000u);
    (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);                                   /* 2000 us, one seq missing: bridged */
    for (int k = 0; k < 3; k++) send(&se, w, 1000u);
    VT_CHECK(h->period_us == 0u && h->gaps_bridged == 1);
    send(&se, w, 3000u);
    VT_CHECK(h->period_us == 1000u);                       /* the 8th: 1000 x 7, 3000 */
    /* one beyond the 100 ms of a period still unknown is a long gap, and
     * learned from (the 8th: 1000 x 7, 100 001) */
    se = learning_stream(VSR_IMU_RATE, w, 1);
    for (int k = 0; k < 7; k++) send(&se, w, 1000u);
    send(&se, w, 100001u);
    VT_CHECK(h->period_us == 1000u && h->gaps_long == 1);
    /* FD: one of 2^32 us or more is not (nor a seq skipped); 2^32 - 1 is */
    vsr_node_config c = vsr_node_config_default(VSR_IMU_DELTA);
    reset(&c);
    se = sensor_make(VSR_IMU_DELTA, 0, 0);
    send(&se, w, 1000u);
    for (int k = 0; k < 7; k++) send(&se, w, 1000u);
    se.t_us += 1u;
    send(&se, w, 0xFFFFFFFFu);                             /* 2^32 us */
    VT_CHECK(h->period_us == 0u);
    send(&se, w, 0xFFFFFFFFu);
    VT_CHECK(h->period_us == 1000u);
}

/* A sensor slower than 10 Hz learns its period too: its intervals are long
 * gaps while the period is unknown (max_gap_us 100 ms), and the first 8 set
 * it; then it is VALID after healthy_n. Before 2026-12-15 long gaps were
 * not learned from, so such a sensor stayed INVALID for good (every sample
 * a long gap; classic: none integrated) unless period_us was configured. */
static void slow_sensor_learns(void)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(0, 0, 10);
    int bad = 0;
    for (int kind = 0; kind < 2; kind++) {
        vsr_node_config c = vsr_node_config_default(kind ? VSR_IMU_DELTA : VSR_IMU_RATE);
        reset(&c);
        sensor se = sensor_make(c.can.kind, 0, 0);
        for (int k = 0; k < 8; k++) { send(&se, w, 200000u); se.rx_us += 199000u; }
        if (h->period_us != 0u || h->gaps_long != 7) bad++;
        send(&se, w, 200000u); se.rx_us += 199000u;        /* the 8th interval */
        if (h->period_us != 200000u || h->gaps_long != 8) bad++;
        for (int k = 0; k < 20; k++) {
            send(&se, w, 200000u); se.rx_us += 199000u;
            if (!LAST.integrated || fabs((double)LAST.dt_s - 0.2) > 2e-8) bad++;   /* an ulp: the carried rounding */
        }
        if (LAST.status != VSR_NODE_VALID || h->gaps_long != 8 || h->period_changes != 0) bad++;
        if (bad) printf("    kind %d: period %lu, gaps_long %lu, status %d\n", kind, (unsigned long)h->period_us,
                        (unsigned long)h->gaps_long, LAST.status);
    }
    VT_CHECK(bad == 0);
}

/* Gaps are the samples really missing: by seq when it is consistent (an
 * interval stretched by jitter, 1.6 periods with no seq missing, is no gap;
 * before the 2026-12-14 node audit it was bridged, and an FD delta-angle was
 * then taken twice), capped by time (1.4 periods with a seq skipped by 3:
 * none); bridge_max missing is still bridged; a configured max_gap_us is
 * itself no long gap, and beyond it an interval is long whatever the seq. */
static void gaps_by_time(void)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(10, 0, 0);
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    send(&se, w, 1600u);
    VT_CHECK(LAST.bridged == 0 && h->gaps_bridged == 0 && h->samples_lost == 0 && LAST.status == VSR_NODE_VALID);
    send(&se, w, 1400u);
    VT_CHECK(LAST.bridged == 0 && h->gaps_bridged == 0);
    send(&se, w, 400u);
    VT_CHECK(LAST.bridged == 0 && h->gaps_bridged == 0 && LAST.integrated);
    (void)next_sample(&se, w, 0u);
    (void)next_sample(&se, w, 0u);
    send(&se, w, 1400u);                                   /* 3 seqs on in 1.4 periods: none bridged */
    VT_CHECK(LAST.bridged == 0 && h->gaps_bridged == 0 && h->samples_lost == 2);   /* the books count seqs */
    for (int k = 0; k < 5; k++) (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);                                   /* exactly bridge_max missing */
    VT_CHECK(LAST.bridged == 5 && h->gaps_bridged == 1 && h->gaps_long == 0);

    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.period_us = 1000; c.max_gap_us = 3000;
    reset(&c);
    se = sensor_make(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    for (int k = 0; k < 2; k++) (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);                                   /* = max_gap_us: bridged */
    VT_CHECK(h->gaps_long == 0 && LAST.bridged == 2);
    send(&se, w, 3001u);                                   /* beyond: long, though no seq is missing */
    VT_CHECK(h->gaps_long == 1);

    /* FD at 1 kHz with +-30 % jitter and the period learned (the shortest
     * interval, about 700 us, so intervals from 1050 us looked like two
     * periods): no gap, and every delta-angle is taken once (the audit saw
     * +27 % of the angle) */
    c = vsr_node_config_default(VSR_IMU_DELTA);
    reset(&c);
    se = sensor_make(VSR_IMU_DELTA, 0, 0);
    vt_rng r = vt_rng_make(61);
    double angle = 0.0, rate_err = 0.0;
    vsr_vec3 wf = v3(0.2f, 0.0f, 0.0f);
    for (int k = 0; k < 600; k++) {
        uint32_t dt = k < 10 ? 700u : (uint32_t)vt_rng_uniform(&r, 700.0, 1300.0);   /* learns 700 */
        vsr_imu_sample smp = send(&se, wf, dt);
        if (k > 0) angle += smp.dtheta_b.x;                /* the first sample starts the timeline */
        /* the rate over each jittered interval: 0.2 rad/s (dtheta / period was
         * up to 86 % high, dtheta / 700 us) */
        if (k > 0) rate_err = fmax(rate_err, fabs((double)LAST.rate_b.x - 0.2) + fabs((double)LAST.rate_b.y));
    }
    VT_CHECK(h->gaps_bridged == 0 && h->gaps_long == 0 && h->period_us == 700u && LAST.status == VSR_NODE_VALID);
    VT_NEAR(vsr_quat_angle(vsr_node_attitude(&N)), angle, 1e-5);
    VT_LE(rate_err, 1e-6);
    vt_measure("fd_jitter_rate_err", rate_err, "rad/s (0.2 rad/s, intervals 700..1300 us)");

    /* FD, seq standing still over a 2^32 us jump: lost by time, round(d / period) - 1. */
    se = start_1khz(VSR_IMU_DELTA, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, v3(0.1f, 0.0f, 0.0f), 1000u);
    vsr_imu_sample s = next_sample(&se, v3(0.1f, 0.0f, 0.0f), 1000u);
    s.seq = LAST.sample.seq;
    s.time_us += (1ull << 32) + 250u - 1000u;
    push_frames(&se, &s);
    VT_CHECK(h->samples_lost == 4294967u && h->gaps_long == 1);   /* 4294967.546 periods: rounded up */
    s = next_sample(&se, v3(0.1f, 0.0f, 0.0f), 1000u);
    s.seq = LAST.sample.seq;
    s.time_us = LAST.sample.time_us + (1ull << 32) + 100u;
    push_frames(&se, &s);
    VT_CHECK(h->samples_lost == 2u * 4294967u - 1u);                /* 4294967.396: rounded down */
    s = next_sample(&se, v3(0.1f, 0.0f, 0.0f), 1000u);
    s.seq = LAST.sample.seq;
    s.time_us = LAST.sample.time_us + (3ull << 31);                   /* 6442.45 s: both u32 halves count */
    push_frames(&se, &s);
    VT_NEAR(LAST.dt_s, 6442.450944, 1e-3);                           /* an FD long gap's dt_s: the whole gap */

    /* FD, seq exactly half the u32 range on (time normal): not ahead, nothing lost. */
    se = start_1khz(VSR_IMU_DELTA, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, v3(0.1f, 0.0f, 0.0f), 1000u);
    s = next_sample(&se, v3(0.1f, 0.0f, 0.0f), 1000u);
    s.seq = LAST.sample.seq + 0x80000000u;
    push_frames(&se, &s);
    VT_CHECK(h->samples_lost == 0 && h->gaps_bridged == 0 && h->gaps_long == 0 && LAST.integrated);

    /* A period of 1 us is known too: gaps by time. */
    c = vsr_node_config_default(VSR_IMU_RATE);
    c.period_us = 1;
    reset(&c);
    se = sensor_make(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1u);
    for (int k = 0; k < 3; k++) (void)next_sample(&se, w, 1u);
    send(&se, w, 1u);
    VT_CHECK(LAST.bridged == 3 && h->samples_lost == 3);
    send(&se, w, 4u);                                      /* consecutive seq: no gap */
    VT_CHECK(LAST.bridged == 0 && h->gaps_long == 0);
    send(&se, w, 10u);                                     /* 9 periods missing by time: long */
    VT_CHECK(h->gaps_long == 1);

    /* By time at 1 kHz (consecutive seq): 6.4 periods is 5 missing, no long
     * gap; 6.6 rounds to 6 missing: long. Seq standing still 0.4 periods on:
     * nothing lost. */
    se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    send(&se, w, 6400u);
    VT_CHECK(h->gaps_long == 0 && LAST.bridged == 0 && LAST.integrated);
    send(&se, w, 6600u);
    VT_CHECK(h->gaps_long == 1);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    vsr_imu_sample still = next_sample(&se, w, 400u);
    still.seq = LAST.sample.seq;
    push_frames(&se, &still);
    VT_CHECK(h->samples_lost == 0 && LAST.integrated);

    /* FD at a configured 1-us period: the rate is dtheta over the interval
     * it covers (1 rad/s, the truth; dtheta / period gave 2) */
    c = vsr_node_config_default(VSR_IMU_DELTA);
    c.period_us = 1;
    reset(&c);
    se = sensor_make(VSR_IMU_DELTA, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, v3(1.0f, 0.0f, 0.0f), 1u);
    send(&se, v3(1.0f, 0.0f, 0.0f), 2u);                   /* dtheta 2e-6 over 2 us, no seq missing */
    VT_NEAR(LAST.rate_b.x, 1.0, 1e-5);
    for (int k = 0; k < 10; k++) (void)next_sample(&se, v3(1.0f, 0.0f, 0.0f), 1u);
    send(&se, v3(1.0f, 0.0f, 0.0f), 1u);                   /* 10 missing: long; dtheta / period */
    VT_CHECK(h->gaps_long == 1);
    VT_NEAR(LAST.rate_b.x, 1.0, 1e-5);

    /* FD after a long gap, the period known: dtheta covers its own period */
    c = vsr_node_config_default(VSR_IMU_DELTA);
    c.period_us = 1000;
    reset(&c);
    se = sensor_make(VSR_IMU_DELTA, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, v3(0.0f, 0.5f, 0.0f), 1000u);
    for (int k = 0; k < 10; k++) (void)next_sample(&se, v3(0.0f, 0.5f, 0.0f), 1000u);
    send(&se, v3(0.0f, 0.5f, 0.0f), 1000u);
    VT_CHECK(h->gaps_long == 1 && !LAST.bridged);
    VT_NEAR(LAST.rate_b.y, 0.5, 1e-5);
}

/* The period: learned from exactly the first 8 consecutive-seq intervals
 * (a shorter ninth does not count); a configured one is never relearned. */
static void period_learning(void)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(0, 0, 10);
    sensor se = learning_stream(VSR_IMU_RATE, w, 8);
    VT_CHECK(h->period_us == 0);                           /* 7 intervals */
    send(&se, w, 1000u);
    VT_CHECK(h->period_us == 1000u);                       /* the 8th */
    send(&se, w, 900u);
    VT_CHECK(h->period_us == 1000u);
    se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 20; k++) send(&se, w, 800u);
    VT_CHECK(h->period_us == 1000u && h->gaps_long == 0);
}

/* A learned period is learned again when the sensor's rate changes: the
 * first 8 clean intervals at the new rate (each off by a factor of 2 or
 * more, all within half a period of their median) set it, once
 * (period_changes). Before the node audit of 2026-12-15 it never was: a
 * sensor that went from 1 kHz to 100 Hz after learning had every later
 * sample a long gap, INVALID for good (classic: none integrated), and one
 * that went from 100 Hz to 1 kHz had its lost samples bridged as none. */
static void period_relearned(void)
{
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(0, 0, 10);
    int bad = 0;
    for (int kind = 0; kind < 2; kind++) {                 /* classic, FD: 1 kHz, then 100 Hz */
        vsr_imu_kind kd = kind ? VSR_IMU_DELTA : VSR_IMU_RATE;
        sensor se = learning_stream(kd, w, 50);
        if (h->period_us != 1000u) bad++;
        for (int k = 0; k < 7; k++) send(&se, w, 10000u);
        if (h->period_us != 1000u || h->gaps_long != 7 || h->period_changes != 0) bad++;
        send(&se, w, 10000u);                              /* the 8th: relearned */
        if (h->period_us != 10000u || h->gaps_long != 8 || h->period_changes != 1) bad++;
        for (int k = 0; k < 20; k++) {
            send(&se, w, 10000u);
            if (!LAST.integrated || fabs((double)LAST.dt_s - 0.01) > 1e-9) bad++;
        }
        if (LAST.status != VSR_NODE_VALID || h->gaps_long != 8 || h->period_changes != 1 || h->samples_lost != 0) bad++;
        if (fabs((double)LAST.rate_b.z - (double)w.z) > 1e-6) bad++;   /* FD: dtheta / 10 ms */
        if (bad) printf("    kind %d: period %lu, gaps_long %lu, changes %lu, status %d\n", kind,
                        (unsigned long)h->period_us, (unsigned long)h->gaps_long, (unsigned long)h->period_changes, LAST.status);
    }
    VT_CHECK(bad == 0);

    /* 100 Hz, then 1 kHz: no long gap on the way; then 2 lost at 1 kHz are bridged as 2 */
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 12; k++) send(&se, w, 10000u);
    VT_CHECK(h->period_us == 10000u);
    for (int k = 0; k < 8; k++) send(&se, w, 1000u);
    VT_CHECK(h->period_us == 1000u && h->period_changes == 1 && h->gaps_long == 0);
    for (int k = 0; k < 2; k++) (void)next_sample(&se, w, 1000u);
    send(&se, w, 1000u);
    VT_CHECK(LAST.bridged == 2 && h->gaps_bridged == 1 && h->samples_lost == 2);

    /* An agreeing clean interval starts the eight over; one with a seq
     * skipped neither counts nor starts over */
    se = learning_stream(VSR_IMU_RATE, w, 20);
    for (int k = 0; k < 7; k++) send(&se, w, 3000u);
    send(&se, w, 1000u);
    for (int k = 0; k < 7; k++) send(&se, w, 3000u);
    VT_CHECK(h->period_us == 1000u && h->period_changes == 0);
    se = learning_stream(VSR_IMU_RATE, w, 20);             /* the same after a count of 1 */
    send(&se, w, 3000u);
    send(&se, w, 1000u);
    for (int k = 0; k < 7; k++) send(&se, w, 3000u);
    VT_CHECK(h->period_us == 1000u && h->period_changes == 0);
    (void)next_sample(&se, w, 3000u);
    send(&se, w, 3000u);                                   /* 6 ms, one seq missing */
    VT_CHECK(h->period_us == 1000u && h->period_changes == 0);
    send(&se, w, 3000u);                                   /* the 8th clean one */
    VT_CHECK(h->period_us == 3000u && h->period_changes == 1);

    /* Eight that disagree with the period but not with each other's median
     * (stretched and shortened alike): no change, and a new eight starts */
    se = learning_stream(VSR_IMU_RATE, w, 20);
    static const uint32_t mixed[8] = {3000u, 300u, 3000u, 300u, 3000u, 300u, 3000u, 400u};
    for (int k = 0; k < 8; k++) send(&se, w, mixed[k]);
    VT_CHECK(h->period_us == 1000u && h->period_changes == 0);
    for (int k = 0; k < 8; k++) send(&se, w, k % 2 ? 2600u : 3400u);   /* +-13 %: agree with 3000 */
    VT_CHECK(h->period_us == 3000u && h->period_changes == 1);
    for (int k = 0; k < 16; k++) send(&se, w, k % 2 ? 5999u : 1501u);   /* just inside a factor of 2 */
    VT_CHECK(h->period_us == 3000u && h->period_changes == 1);
    for (int k = 0; k < 8; k++) send(&se, w, 6000u);   /* twice the period: relearned */
    VT_CHECK(h->period_us == 6000u && h->period_changes == 2);
    for (int k = 0; k < 8; k++) send(&se, w, 3000u);   /* half of it: relearned */
    VT_CHECK(h->period_us == 3000u && h->period_changes == 3);

    /* One outlier among the eight, the shortest or the longest, is enough
     * to keep the period */
    for (int side = 0; side < 2; side++) {
        se = learning_stream(VSR_IMU_RATE, w, 20);
        for (int k = 0; k < 8; k++) send(&se, w, k != 3 ? 3000u : side ? 9000u : 300u);
        VT_CHECK(h->period_us == 1000u && h->period_changes == 0);
    }

    /* FD intervals up to 2^32 - 1 us count; a longer one starts over */
    c = vsr_node_config_default(VSR_IMU_DELTA);
    reset(&c);
    se = sensor_make(VSR_IMU_DELTA, 0, 0);
    for (int k = 0; k < 10; k++) send(&se, w, 1000u);
    for (int k = 0; k < 7; k++) send(&se, w, 0xFFFFFFFFu);
    send(&se, w, 0xFFFFFFFFu);
    VT_CHECK(h->period_us == 0xFFFFFFFFu && h->period_changes == 1);
    for (int k = 0; k < 7; k++) send(&se, w, 1000u);
    se.t_us += 1u;
    send(&se, w, 0xFFFFFFFFu);                             /* 2^32 us: not counted, starts over */
    send(&se, w, 1000u);
    VT_CHECK(h->period_us == 0xFFFFFFFFu && h->period_changes == 1);
    for (int k = 0; k < 7; k++) send(&se, w, 1000u);
    VT_CHECK(h->period_us == 1000u && h->period_changes == 2);

    /* The smallest periods: 1 us, then 2 us (twice it) */
    c = vsr_node_config_default(VSR_IMU_DELTA);
    reset(&c);
    se = sensor_make(VSR_IMU_DELTA, 0, 0);
    for (int k = 0; k < 9; k++) send(&se, w, 1u);
    VT_CHECK(h->period_us == 1u);
    for (int k = 0; k < 8; k++) send(&se, w, 2u);
    VT_CHECK(h->period_us == 2u && h->period_changes == 1);

    /* A configured period is kept: every 10 ms interval stays a long gap */
    se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 10000u);
    VT_CHECK(h->period_us == 1000u && h->period_changes == 0 && h->gaps_long == 29 && LAST.status == VSR_NODE_INVALID);
}

/* A classic 1 kHz timeline (period configured; max_gap_us as given, 0 the
 * default), a bogus sample far ahead, then the real stream again with its
 * samples spacing_us apart (seq ahead): the number of resyncs after n of them. */
static uint32_t resync_with_max_gap(uint32_t max_gap_us, uint32_t spacing_us, int n)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.period_us = 1000;
    c.max_gap_us = max_gap_us;
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 3000000u, 10);
    vsr_vec3 w = exact_rate(0, 0, 200);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    vsr_imu_sample j = next_sample(&se, w, 1000u);
    j.time_us += 0x7FFF0000u;
    push_frames(&se, &j);
    for (int k = 0; k < n; k++) send(&se, w, spacing_us);
    return vsr_node_get_health(&N)->resyncs;
}

/* A resync run: resync_n samples, each after the one before it and at most
 * (bridge_max + 2) periods later; a sample out of line starts a new run, and
 * so does any sample the timeline accepts. */
static void resync_run_consistency(void)
{
    VT_CHECK(resync_with_max_gap(0, 7000u, 5) == 1);       /* (5 + 2) periods apart */
    VT_CHECK(resync_with_max_gap(0, 7001u, 10) == 0);      /* one us more */

    /* Times going back within the run: never consistent. */
    sensor se = start_1khz(VSR_IMU_RATE, 3000000u, 10);
    vsr_vec3 w = exact_rate(0, 0, 200);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    for (int k = 0; k < 10; k++) {
        vsr_imu_sample b = next_sample(&se, w, 0u);
        b.time_us = se.t_us - 2000u - 1000u * (uint64_t)k;
        push_frames(&se, &b);
    }
    VT_CHECK(h->time_backwards == 10 && h->resyncs == 0);

    /* Backwards samples between accepted ones (each consistent with the one
     * before it): every accepted sample ends the run. */
    for (int k = 0; k < 10; k++) {
        send(&se, w, 1000u);
        vsr_imu_sample b = next_sample(&se, w, 0u);
        b.time_us -= 500u;
        push_frames(&se, &b);
    }
    VT_CHECK(h->time_backwards == 20 && h->resyncs == 0);
}

/* A resync from a VALID timeline (the sensor restarted its clock, seq going
 * on): INVALID again (an INVALID period counted), a record without an
 * interval, and the integrator restarted: the new rate is integrated from
 * the resync attitude alone. */
static void resync_from_valid(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 10000000u, 0);
    for (int k = 0; k < 30; k++) send(&se, exact_rate(0, 0, 0), 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(LAST.status == VSR_NODE_VALID && h->invalid_periods == 0);
    se.t_us = 20000u;
    vsr_vec3 w = exact_rate(3000, -1000, 0);
    for (int k = 0; k < 5; k++) send(&se, w, 1000u);
    VT_CHECK(h->resyncs == 1 && LAST.status == VSR_NODE_INVALID && h->invalid_periods == 1 && no_interval(&LAST));
    vsr_quat qr = LAST.q_nb;
    uint64_t tr = LAST.sample_time_us;
    for (int k = 0; k < 10; k++) send(&se, w, 1000u);
    VT_LE(rq_angle_between(truth_const(qr, w, (double)(LAST.sample_time_us - tr) * 1e-6), rq_of(LAST.q_nb)), 1e-6);
}

/* Classic: a resync after the u32 wrap keeps the unwrapped time (the new
 * timeline's times are behind, on the same unwrapped clock). */
static void resync_after_wrap(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.period_us = 1000;
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 0xFFFFFFFFull - 20500u, 100);
    vsr_vec3 w = exact_rate(0, 100, 0);
    for (int k = 0; k < 40; k++) send(&se, w, 1000u);
    VT_CHECK(LAST.sample_time_us > 0xFFFFFFFFull);
    vsr_imu_sample j = next_sample(&se, w, 1000u);
    j.time_us += 0x7FFF0000u;                               /* a bogus jump ahead */
    push_frames(&se, &j);
    for (int k = 0; k < 5; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(h->resyncs == 1 && LAST.sample_time_us == se.t_us && LAST.sample_time_us > 0xFFFFFFFFull);
}

/* Classic time exactly half the u32 range ahead is not after. */
static void classic_half_range(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(0, 100, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    send(&se, w, 0x80000000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(h->time_backwards == 1 && h->gaps_long == 0 && NREC == 30);
}

/* stale_us exactly: not stale yet; one us more: stale. Old samples likewise
 * join a resync run only after more than stale_us of quiet. */
static void stale_boundaries(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(0, 100, 0);
    vsr_imu_sample old[5];
    for (int k = 0; k < 30; k++) { vsr_imu_sample s = send(&se, w, 1000u); if (k < 5) old[k] = s; }
    const vsr_node_health *h = vsr_node_get_health(&N);
    uint64_t rx = LAST.rx_time_us;
    (void)vsr_node_poll(&N, rx + 50000u);
    VT_CHECK(h->stale_events == 0);
    (void)vsr_node_poll(&N, rx + 50001u);
    VT_CHECK(h->stale_events == 1);

    se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    rx = LAST.rx_time_us;
    for (int k = 0; k < 5; k++) {                          /* five old samples, all at rx + stale_us */
        vsr_can_frame f[4];
        size_t n = vsr_can_encode_classic(&se.ids, &old[k], f);
        for (size_t i = 0; i < n; i++) (void)vsr_node_push_frame(&N, &f[i], rx + 50000u);
    }
    drain_out();
    VT_CHECK(h->resyncs == 0 && h->time_backwards == 5);
}

/* A classic sample whose MAG frame overtakes its ACCEL frame, so that the
 * reading is part of the sample when it is complete. */
static void push_mag_first(sensor *se, const vsr_imu_sample *s)
{
    vsr_can_frame f[4];
    VT_CHECK(vsr_can_encode_classic(&se->ids, s, f) == 4);
    static const int order[4] = {0, 1, 3, 2};
    for (int i = 0; i < 4; i++) (void)vsr_node_push_frame(&N, &f[order[i]], se->rx_us += 50u);
    se->rx_us += 800u;
    drain_out();
}

/* What a sample in time order brings besides its rate (node.c latch): the
 * first sample's, a sensor-invalid one's and a resync sample's magnetometer
 * reading is latched; clip bits count for samples taken only. */
static void latch_paths(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_vec3 w = exact_rate(1, 2, 3);
    vsr_imu_sample f = next_sample(&se, v3(40.0f, 0.0f, 0.0f), 1000u);   /* clipped */
    f.has_mag = true; f.mag_b = v3(10.0f, 0.0f, 0.0f);
    push_mag_first(&se, &f);
    VT_CHECK(h->samples_ok == 1 && LAST.has_mag && LAST.mag_seq == f.seq && h->samples_clipped == 1);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    vsr_imu_sample b = next_sample(&se, v3(40.0f, 0.0f, 0.0f), 1000u);
    b.flags = VSR_IMU_F_FAULT; b.has_mag = true; b.mag_b = v3(20.0f, 0.0f, 0.0f);
    push_mag_first(&se, &b);
    VT_CHECK(h->samples_invalid == 1 && LAST.has_mag && LAST.mag_seq == b.seq && h->samples_clipped == 1);
    VT_NEAR(LAST.mag_b.x, 20.0, 1e-3);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    /* seq going on, time 1 s back (a sensor clock reset): the fifth resyncs */
    se.t_us -= 1000000u;
    for (int k = 0; k < 4; k++) send(&se, w, 1000u);
    vsr_imu_sample r5 = next_sample(&se, v3(40.0f, 0.0f, 0.0f), 1000u);
    r5.has_mag = true; r5.mag_b = v3(30.0f, 0.0f, 0.0f);
    push_mag_first(&se, &r5);
    VT_CHECK(h->resyncs == 1 && LAST.seq == r5.seq && LAST.has_mag && LAST.mag_seq == r5.seq && h->samples_clipped == 2);
    VT_NEAR(LAST.mag_b.x, 30.0, 1e-3);
}

/* The magnetometer (docs/lcm.md has_mag): a valid reading in a sample is
 * latched with its wire seq into that record and every later one, an invalid
 * one is ignored; a MAG frame after its sample left (the usual order: the
 * sample is complete at ACCEL) is latched when it arrives, into the next
 * records, and one with its valid bit clear makes has_mag 0. */
static void mag_latched(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(1, 2, 3);
    send(&se, w, 1000u);
    VT_CHECK(!LAST.has_mag);                                /* no reading yet */
    vsr_imu_sample s = next_sample(&se, w, 1000u);
    s.has_mag = true;
    s.mag_b = v3(20.0f, -5.0f, 40.0f);
    push_mag_first(&se, &s);
    VT_CHECK(LAST.seq == s.seq && LAST.has_mag && LAST.mag_seq == s.seq);
    VT_NEAR(LAST.mag_b.x, 20.0, 1e-4);
    send(&se, w, 1000u);
    VT_CHECK(LAST.has_mag && LAST.mag_seq == s.seq);        /* kept */
    vsr_imu_sample bad = next_sample(&se, w, 1000u);
    bad.has_mag = true;
    bad.mag_b = v3(1.0f, 1.0f, 1.0f);
    bad.valid = VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL;
    push_mag_first(&se, &bad);
    VT_CHECK(LAST.seq == bad.seq && LAST.has_mag && LAST.mag_seq == s.seq);   /* ignored */
    VT_NEAR(LAST.mag_b.x, 20.0, 1e-4);

    /* a late copy of an older sample with a reading is dropped (time
     * backwards): it does not replace the newest reading (node audit) */
    vsr_imu_sample old = s;
    old.mag_b = v3(-50.0f, 0.0f, 0.0f);
    recount(&se, &old);
    push_mag_first(&se, &old);
    send(&se, w, 1000u);
    VT_CHECK(LAST.has_mag && LAST.mag_seq == s.seq && vsr_node_get_health(&N)->time_backwards == 1);
    VT_NEAR(LAST.mag_b.x, 20.0, 1e-4);

    vsr_imu_sample late = next_sample(&se, w, 1000u);       /* frames in identifier order */
    late.has_mag = true;
    late.mag_b = v3(-7.0f, 8.0f, 9.0f);
    push_frames(&se, &late);
    VT_CHECK(LAST.seq == late.seq && LAST.mag_seq == s.seq);   /* its record is out before its MAG */
    send(&se, w, 1000u);
    VT_CHECK(LAST.has_mag && LAST.mag_seq == late.seq && vsr_node_get_health(&N)->can.mag_late == 1);
    VT_NEAR(LAST.mag_b.x, -7.0, 1e-4);
    vsr_imu_sample late_bad = next_sample(&se, w, 1000u);
    late_bad.has_mag = true;
    late_bad.valid = VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL;
    push_frames(&se, &late_bad);
    send(&se, w, 1000u);
    VT_CHECK(!LAST.has_mag && vsr_node_get_health(&N)->can.mag_late == 2);

    /* a late MAG frame of a dropped sample (a replay in identifier order:
     * TIME, GYRO, ACCEL, MAG) or of one a later sample overtook does not
     * replace the newest reading (review finding) */
    vsr_imu_sample newest = next_sample(&se, w, 1000u);
    newest.has_mag = true;
    newest.mag_b = v3(3.0f, 0.0f, 0.0f);
    push_frames(&se, &newest);
    send(&se, w, 1000u);
    VT_CHECK(LAST.has_mag && LAST.mag_seq == newest.seq && vsr_node_get_health(&N)->can.mag_late == 3);
    vsr_imu_sample replay = late;
    recount(&se, &replay);
    uint32_t tb = vsr_node_get_health(&N)->time_backwards;
    push_frames(&se, &replay);
    send(&se, w, 1000u);
    VT_CHECK(vsr_node_get_health(&N)->time_backwards == tb + 1 && vsr_node_get_health(&N)->can.mag_late == 4);
    VT_CHECK(LAST.has_mag && LAST.mag_seq == newest.seq);
    VT_NEAR(LAST.mag_b.x, 3.0, 1e-4);
    vsr_imu_sample a = next_sample(&se, w, 1000u), b = next_sample(&se, w, 1000u);
    a.has_mag = true;
    a.mag_b = v3(-9.0f, 0.0f, 0.0f);
    vsr_can_frame fa[4], fb[4];
    VT_CHECK(vsr_can_encode_classic(&se.ids, &a, fa) == 4 && vsr_can_encode_classic(&se.ids, &b, fb) == 3);
    for (int i = 0; i < 3; i++) (void)vsr_node_push_frame(&N, &fa[i], se.rx_us += 50u);
    for (int i = 0; i < 3; i++) (void)vsr_node_push_frame(&N, &fb[i], se.rx_us += 50u);
    (void)vsr_node_push_frame(&N, &fa[3], se.rx_us += 50u);   /* a's MAG after b */
    se.rx_us += 1650u;
    drain_out();
    send(&se, w, 1000u);
    VT_CHECK(LAST.has_mag && LAST.mag_seq == newest.seq && vsr_node_get_health(&N)->can.mag_late == 5);
    VT_NEAR(LAST.mag_b.x, 3.0, 1e-4);
}

/* A sensor-invalid sample (fault flag) between two good ones, half a period
 * after the first: its record has no interval, the next good sample bridges
 * nothing, and the status is DEGRADED for healthy_n samples (the invalid
 * one is not healthy). An invalid sample with the newest time but a new seq
 * is time going backwards, not a repeat. A stream of invalid samples alone
 * is live input. */
static void invalid_sample_effects(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(5, 5, 5);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_imu_sample f = next_sample(&se, w, 500u);
    f.flags = VSR_IMU_F_FAULT;
    push_frames(&se, &f);
    VT_CHECK(h->samples_invalid == 1 && no_interval(&LAST) && LAST.status == VSR_NODE_DEGRADED);
    int bad = 0;
    for (int k = 0; k < 19; k++) { send(&se, w, k == 0 ? 500u : 1000u); if (LAST.status != VSR_NODE_DEGRADED || LAST.bridged) bad++; }
    send(&se, w, 1000u);
    VT_CHECK(bad == 0 && LAST.status == VSR_NODE_VALID && h->gaps_bridged == 0);

    vsr_imu_sample g = next_sample(&se, w, 1000u);
    g.flags = VSR_IMU_F_FAULT;
    push_frames(&se, &g);
    vsr_imu_sample g2 = next_sample(&se, w, 0u);            /* same time, next seq */
    g2.flags = VSR_IMU_F_FAULT;
    push_frames(&se, &g2);
    VT_CHECK(h->samples_invalid == 2 && h->time_backwards == 1 && h->dup_samples == 0);

    vsr_imu_sample old[5];
    for (int k = 0; k < 45; k++) {                          /* healthy again */
        vsr_imu_sample s = send(&se, w, 1000u);
        if (k >= 10 && k < 15) old[k - 10] = s;
    }
    uint32_t inv0 = h->samples_invalid;
    int st_bad = 0;
    for (int k = 0; k < 100; k++) {                         /* 100 ms of invalid samples only */
        vsr_imu_sample x = next_sample(&se, w, 1000u);
        x.flags = VSR_IMU_F_FAULT;
        push_frames(&se, &x);
        /* the first bridge_max (5) are DEGRADED; past them the attitude is not
         * being propagated: INVALID (before the 2026-12-14 node audit a fault
         * run stayed DEGRADED with a frozen attitude however long it lasted) */
        if (LAST.status != (k < 5 ? VSR_NODE_DEGRADED : VSR_NODE_INVALID)) st_bad++;
    }
    VT_CHECK(inv0 == 2 && h->samples_invalid == 102 && h->stale_events == 0 && st_bad == 0);
    /* a replay of 5 old good samples now: the stream is live, so they are
     * time going backwards, not a resync (review finding: the quiet time
     * was measured from the last sample taken, 100 ms before) */
    uint32_t tb0 = h->time_backwards;
    for (int k = 0; k < 5; k++) { recount(&se, &old[k]); push_frames(&se, &old[k]); }
    VT_CHECK(h->resyncs == 0 && h->time_backwards == tb0 + 5 && h->stale_events == 0);
    send(&se, w, 1000u);                                     /* after a long gap: restarts */
    VT_CHECK(h->gaps_long == 1 && LAST.status == VSR_NODE_INVALID && !LAST.integrated);
}

/* Classic: sensor-invalid samples only for 40 minutes, across the u32 wrap
 * and longer than 2^31 us: their records' time still unwraps forward, the
 * wrap is counted once, and the first good sample after them is a long gap
 * on the same timeline (review finding: the unwrap was measured from the
 * last sample taken, so the records went back by 2^32 us and the good
 * samples after them were time going backwards until they resynced). */
static void long_invalid_run_unwraps(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 3000000000u, 0);
    vsr_vec3 w = exact_rate(1, 1, 1);
    for (int k = 0; k < 40; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    int back = 0;
    uint64_t prev_t = LAST.sample_time_us;
    for (int k = 0; k < 24000; k++) {                        /* 100 ms apart: 2400 s */
        vsr_imu_sample x = next_sample(&se, w, 100000u);
        x.flags = VSR_IMU_F_FAULT;
        push_frames(&se, &x);
        if (LAST.sample_time_us != se.t_us || LAST.sample_time_us <= prev_t) back++;
        prev_t = LAST.sample_time_us;
    }
    VT_CHECK(back == 0 && h->samples_invalid == 24000 && h->time_wraps == 1 && h->stale_events == 0);
    vsr_imu_sample g = send(&se, w, 1000u);
    VT_CHECK(LAST.seq == g.seq && LAST.sample_time_us == se.t_us && !LAST.integrated);
    VT_CHECK(h->gaps_long == 1 && h->time_backwards == 0 && h->resyncs == 0 && h->time_wraps == 1);
    for (int k = 0; k < 20; k++) send(&se, w, 1000u);
    VT_CHECK(LAST.status == VSR_NODE_DEGRADED && LAST.sample_time_us == se.t_us && h->samples_ok == 61);   /* INVALID counted down first */
    /* the newest sample's seq again (under a new frame counter): at its time
     * a repeat, at an earlier one time going backwards */
    vsr_imu_sample c = LAST.sample;
    recount(&se, &c);
    push_frames(&se, &c);
    VT_CHECK(h->dup_samples == 1 && h->time_backwards == 0);
    c.time_us -= 500u;
    recount(&se, &c);
    push_frames(&se, &c);
    VT_CHECK(h->dup_samples == 1 && h->time_backwards == 1);
}

/* The first sample taken may not be after the invalid ones before it: one
 * older than them is rejected (no timeline yet to integrate on). */
static void first_good_behind_invalid(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 10000u, 5);
    vsr_vec3 w = exact_rate(5, 0, 0);
    vsr_imu_sample f = next_sample(&se, w, 1000u);
    f.flags = VSR_IMU_F_FAULT;
    push_frames(&se, &f);
    vsr_imu_sample s = next_sample(&se, w, 0u);
    s.time_us -= 5000u;
    push_frames(&se, &s);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(NREC == 1 && h->time_backwards == 1 && h->samples_ok == 0);
}

/* A step the integrator refuses (|dtheta| = 3.5 rad > pi): counted once per
 * sample, the attitude untouched, INVALID for healthy_n healthy samples. */
static void att_rejected_counted(void)
{
    sensor se = start_1khz(VSR_IMU_DELTA, 0, 0);
    vsr_vec3 w = v3(0.3f, 0.0f, 0.0f);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_quat q = LAST.q_nb;
    vsr_vec3 huge = v3(2000.0f, 2000.0f, 2000.0f);          /* rad/s: 2 rad per axis in 1 ms */
    send(&se, huge, 1000u);
    VT_CHECK(h->att_rejected == 1 && LAST.status == VSR_NODE_INVALID && h->invalid_periods == 1);
    VT_CHECK(same_q(q, LAST.q_nb));
    VT_CHECK(!LAST.integrated && LAST.dt_s == 0.0f);        /* the record says so (node audit) */
    {   /* FD while the period is still being learned: a refused step's rate is 0 */
        vsr_node_config cd = vsr_node_config_default(VSR_IMU_DELTA);
        static vsr_node M;
        VT_CHECK(vsr_node_init(&M, &cd));
        sensor sm = sensor_make(VSR_IMU_DELTA, 0, 0);
        for (int k = 0; k < 4; k++) {
            vsr_imu_sample x = next_sample(&sm, k < 3 ? w : huge, 1000u);
            vsr_can_frame fx;
            vsr_can_encode_fd(&sm.ids, &x, &fx);
            (void)vsr_node_push_frame(&M, &fx, sm.rx_us += 1000u);
        }
        const vsr_node_output *lo = vsr_node_latest(&M);
        VT_CHECK(vsr_node_get_health(&M)->att_rejected == 1 && vsr_node_get_health(&M)->period_us == 0 &&
                 lo != NULL && !lo->integrated && lo->rate_b.x == 0.0f && lo->rate_b.y == 0.0f);
    }
    send(&se, huge, 1000u);
    VT_CHECK(h->att_rejected == 2);
    for (int k = 0; k < 3; k++) (void)next_sample(&se, huge, 1000u);
    send(&se, huge, 1000u);                                  /* after 3 missing: four increments fed, one sample */
    VT_CHECK(h->att_rejected == 3 && !LAST.integrated && LAST.bridged == 3);
    for (int k = 0; k < 20; k++) send(&se, w, 1000u);        /* INVALID counts down first, then the bridge's DEGRADED */
    VT_CHECK(clears_after_healthy_n(&se, w, VSR_NODE_DEGRADED));
}

/* A clipped gyro: DEGRADED for healthy_n samples after it. */
static void clipped_degrades(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(10, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    vsr_imu_sample c = send(&se, v3(40.0f, 0.0f, 0.0f), 1000u);
    VT_CHECK(LAST.status == VSR_NODE_DEGRADED && vsr_node_get_health(&N)->samples_clipped == 1);
    send(&se, w, 1000u);
    recount(&se, &c);                                        /* a late copy (new frame counter), dropped */
    push_frames(&se, &c);
    VT_CHECK(vsr_node_get_health(&N)->time_backwards == 1 && vsr_node_get_health(&N)->samples_clipped == 1);
    int bad = 0;
    for (int k = 0; k < 18; k++) { send(&se, w, 1000u); if (LAST.status != VSR_NODE_DEGRADED) bad++; }
    send(&se, w, 1000u);                                     /* the 20th healthy one after the clip */
    VT_CHECK(bad == 0 && LAST.status == VSR_NODE_VALID);
}

/* A non-finite or non-unit attitude out of the integrator (not expected:
 * made here by hand) is counted, replaced by the last good one, and the
 * integrator restarts there: INVALID, once. */
static void numeric_fault_restarts(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(100, 0, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    vsr_quat good = LAST.q_nb;
    N.att.q_hi = vsr_quat_scale(N.att.q_hi, 1.1f);          /* white box: |q|^2 = 1.21 */
    N.att.since_renorm = 0;
    send(&se, w, 1000u);
    VT_CHECK(h->numeric_faults == 1 && LAST.status == VSR_NODE_INVALID && h->invalid_periods == 1);
    VT_CHECK(same_q(good, LAST.q_nb));
    send(&se, w, 1000u);
    VT_CHECK(h->numeric_faults == 1 && LAST.status == VSR_NODE_INVALID);
    VT_LE(vsr_quat_angle_between(LAST.q_nb, good), 0.0012);
    N.att.q_hi.x = NAN;
    send(&se, w, 1000u);
    VT_CHECK(h->numeric_faults == 2 && vsr_quat_is_finite(LAST.q_nb) && NONFINITE == 0);
}

/* vsr_node_push_frame and vsr_node_poll return the records they made, also
 * the ones nobody popped; vsr_node_poll gives up a timed-out partial sample
 * and releases the complete one it held back, whose record keeps the rx
 * time of the frame that completed it. */
static void push_poll_return_records(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 0, 0);
    size_t made = 0, frames = 0;
    for (int k = 0; k < 10; k++) {
        vsr_imu_sample s = next_sample(&se, exact_rate(1, 2, 3), 1000u);
        vsr_can_frame f[4];
        size_t n = vsr_can_encode_classic(&se.ids, &s, f);
        for (size_t i = 0; i < n; i++) {
            size_t m = vsr_node_push_frame(&N, &f[i], se.rx_us += 300u);
            made += m;
            if (m) frames++;
        }
    }
    VT_CHECK(made == 10 && frames == 10 && vsr_node_get_health(&N)->output_overruns == 10u - VSR_NODE_QUEUE);
    drain_out();

    vsr_imu_sample a = next_sample(&se, exact_rate(1, 2, 3), 1000u), b = next_sample(&se, exact_rate(1, 2, 3), 1000u);
    vsr_can_frame fa[4], fb[4];
    vsr_can_encode_classic(&se.ids, &a, fa);
    vsr_can_encode_classic(&se.ids, &b, fb);
    made = vsr_node_push_frame(&N, &fa[0], se.rx_us += 100u);                 /* a: TIME only */
    for (int i = 0; i < 3; i++) made += vsr_node_push_frame(&N, &fb[i], se.rx_us += 100u);
    VT_CHECK(made == 0);                                                        /* b waits for a */
    VT_CHECK(vsr_node_poll(&N, se.rx_us + 5000u) == 0);
    VT_CHECK(vsr_node_poll(&N, se.rx_us + 10001u) == 1);                        /* a given up, b out */
    drain_out();
    VT_CHECK(LAST.seq == b.seq && vsr_node_get_health(&N)->can.incomplete_samples == 1);
    VT_CHECK(LAST.rx_time_us == se.rx_us);      /* b's third frame, not the poll that released it */
}

/* ---- API corners --------------------------------------------------------- */

/* The health record's assembler counters are the assembler's own, every
 * field (src/node.c copies them one by one): each counter set to its own
 * value (white box), one frame pushed, the two structs compare equal. */
static void can_stats_copied(void)
{
    sensor se = start_1khz(VSR_IMU_RATE, 0, 0);
    send(&se, exact_rate(1, 0, 0), 1000u);
    uint32_t *c = (uint32_t *)(void *)&N.can.st;
    for (size_t i = 0; i < sizeof N.can.st / sizeof *c; i++) c[i] = 1000u * (uint32_t)(i + 1u);
    vsr_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x7FFu; f.len = 8;
    (void)vsr_node_push_frame(&N, &f, se.rx_us);
    const vsr_node_health *h = vsr_node_get_health(&N);
    VT_CHECK(h->can.frames_rx == 1001u && h->can.unknown_id == 6001u);
    VT_CHECK(memcmp(&h->can, vsr_can_asm_stats_get(&N.can), sizeof h->can) == 0);
}

static void api_corners(void)
{
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.q0_nb = vsr_quat_make(0.0f, 0.0f, 0.0f, 0.0f);
    VT_CHECK(!vsr_node_init(&N, &c));
    VT_CHECK(same_q(vsr_node_attitude(&N), vsr_quat_identity()));
    c = vsr_node_config_default(VSR_IMU_RATE);
    c.q0_nb = vsr_quat_make(2.0f, 0.0f, 0.0f, 0.0f);   /* normalised */
    VT_CHECK(vsr_node_init(&N, &c) && vsr_node_attitude(&N).w == 1.0f);
    c.can.ids.fd_id = c.can.ids.classic_base + 1u;
    VT_CHECK(!vsr_node_init(&N, &c));
    /* an invalid cfg: every default of its encoding (node.h), the FD ones for
     * an FD cfg whose assembler part is bad (it fell back to classic, keeping
     * the rest of the invalid cfg, before the 2026-12-14 node audit) */
    vsr_node_config d = vsr_node_config_default(VSR_IMU_DELTA);
    d.can.ids.fd_id = d.can.ids.classic_base + 1u;
    d.healthy_n = 7;
    VT_CHECK(!vsr_node_init(&N, &d) && N.cfg.can.kind == VSR_IMU_DELTA && N.cfg.healthy_n == 20 &&
             N.cfg.can.ids.fd_id == vsr_can_ids_default().fd_id);
    d = vsr_node_config_default(VSR_IMU_DELTA);
    d.can.timeout_us = 0;
    VT_CHECK(!vsr_node_init(&N, &d) && N.cfg.can.kind == VSR_IMU_DELTA && N.can.cfg.timeout_us > 0);
    d = vsr_node_config_default(VSR_IMU_DELTA);
    d.resync_n = 0;
    VT_CHECK(!vsr_node_init(&N, &d) && N.cfg.can.kind == VSR_IMU_DELTA && N.cfg.resync_n == 5);
    VT_CHECK(vsr_node_init(&N, NULL) && N.cfg.can.kind == VSR_IMU_RATE);
    VT_CHECK(vsr_node_latest(&N) == NULL && vsr_node_get_status(&N) == VSR_NODE_INVALID);

    vsr_quat q = vsr_quat_normalize(vsr_quat_make(1.0f, 2.0f, 3.0f, 4.0f));
    VT_CHECK(vsr_node_set_attitude(&N, vsr_quat_scale(q, 3.0f)));
    VT_LE(vsr_quat_angle_between(vsr_node_attitude(&N), q), 1e-6);
    VT_CHECK(!vsr_node_set_attitude(&N, vsr_quat_make(NAN, 0.0f, 0.0f, 1.0f)));
    VT_CHECK(!vsr_node_set_attitude(&N, vsr_quat_make(0.0f, 0.0f, 0.0f, 0.0f)));
    VT_LE(vsr_quat_angle_between(vsr_node_attitude(&N), q), 1e-6);

    /* Records nobody pops: the oldest are dropped and counted. */
    sensor se = sensor_make(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 10; k++) {
        vsr_imu_sample s = next_sample(&se, exact_rate(1, 2, 3), 1000u);
        vsr_can_frame f[4];
        size_t n = vsr_can_encode_classic(&se.ids, &s, f);
        for (size_t i = 0; i < n; i++) (void)vsr_node_push_frame(&N, &f[i], se.rx_us += 300u);
    }
    VT_CHECK(vsr_node_outputs_ready(&N) == VSR_NODE_QUEUE && vsr_node_get_health(&N)->output_overruns == 10u - VSR_NODE_QUEUE);
    vsr_node_output o;
    VT_CHECK(vsr_node_pop_output(&N, &o) && o.seq == 10u - VSR_NODE_QUEUE);
    VT_CHECK(vsr_node_latest(&N) != NULL && vsr_node_latest(&N)->seq == 9u);
    /* The newest record stays readable when every record is popped, and is
     * the same as the last one popped. */
    vsr_node_output last = o;
    while (vsr_node_pop_output(&N, &o)) last = o;
    const vsr_node_output *l = vsr_node_latest(&N);
    VT_CHECK(l != NULL && l->seq == 9u && last.seq == 9u && l->sample_time_us == last.sample_time_us &&
             same_q(l->q_nb, last.q_nb) && l->status == last.status);
    int names = 0;
    for (int s = 0; s <= 2; s++) if (vsr_node_status_name((vsr_node_status)s)[0] == '?') names++;
    VT_CHECK(names == 0 && VSR_NODE_VALID == 0 && VSR_NODE_DEGRADED == 1 && VSR_NODE_INVALID == 2);
}

/* ---- condition outcomes found untaken by make test-coverage ------------- */

/* An unknown status has the name "?"; each bad configuration field alone is
 * refused (node.h); a configured stale_us and max_gap_us are the thresholds
 * used; a classic timeline that would unwrap to before zero keeps its wire
 * time (node.h: never below zero). */
static void node_coverage_corners(void)
{
    VT_CHECK(strcmp(vsr_node_status_name((vsr_node_status)99), "?") == 0);
    for (int k = 0; k < 5; k++) {
        vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
        if (k == 4) c.q0_nb = vsr_quat_make(1, NAN, 0, 0);
        if (k == 0) c.method = (vsr_att_method)99;
        if (k == 1) c.recon = (vsr_att_recon)99;
        if (k == 2) c.healthy_n = 0;
        if (k == 3) c.resync_n = 0;
        VT_CHECK(!vsr_node_init(&N, &c));
    }
    vsr_node_config c = vsr_node_config_default(VSR_IMU_RATE);
    c.period_us = 1000;
    c.stale_us = 20000;
    reset(&c);
    sensor se = sensor_make(VSR_IMU_RATE, 0, 0);
    vsr_vec3 w = exact_rate(0, 100, 0);
    for (int k = 0; k < 30; k++) send(&se, w, 1000u);
    const vsr_node_health *h = vsr_node_get_health(&N);
    uint64_t rx = LAST.rx_time_us;
    (void)vsr_node_poll(&N, rx + 20000u);
    VT_CHECK(h->stale_events == 0);
    (void)vsr_node_poll(&N, rx + 20001u);
    VT_CHECK(h->stale_events == 1);
    VT_CHECK(resync_with_max_gap(9000u, 9000u, 5) == 1);    /* max_gap_us is the run's limit (default: 7000) */
    VT_CHECK(resync_with_max_gap(9000u, 9001u, 10) == 0);
    /* A resync onto a classic timeline that unwraps to before zero (9096 us
     * before the current time of 5000 us): its wire time is kept, and the
     * stream then wraps past 2^32 as usual. */
    se = start_1khz(VSR_IMU_RATE, 0, 0);
    for (int k = 0; k < 5; k++) send(&se, w, 1000u);
    se.t_us = 0xFFFFF000u - 1000u;
    int rn = (int)vsr_node_config_default(VSR_IMU_RATE).resync_n;
    for (int k = 0; k < rn; k++) send(&se, w, 1000u);
    VT_CHECK(h->resyncs == 1 && LAST.sample_time_us == se.t_us);
    for (int k = 0; k < 10; k++) send(&se, w, 1000u);
    VT_CHECK(h->time_wraps == 1 && LAST.sample_time_us == se.t_us && se.t_us > 0xFFFFFFFFu);
    /* While the period is learned: a seq first seen with its time going back
     * (rejected, the seq counted), then again with a good time: taken, but no
     * interval to learn from (it is not the seq after the newest counted), so
     * the period is learned one clean interval later. */
    se = learning_stream(VSR_IMU_RATE, w, 3);
    vsr_imu_sample bad = next_sample(&se, w, 1000u), good = bad;
    bad.time_us -= 5000u;
    push_frames(&se, &bad);
    recount(&se, &good);
    push_frames(&se, &good);
    VT_CHECK(h->time_backwards == 1 && h->samples_ok == 4 && h->samples_lost == 0);
    for (int k = 0; k < 5; k++) send(&se, w, 1000u);        /* 2 + 5 clean intervals of LEARN_N = 8 */
    VT_CHECK(h->period_us == 0);
    send(&se, w, 1000u);
    VT_CHECK(h->period_us == 1000u);
}

void suite_node(void)
{
    classic_constant_rate();
    fd_constant_rate();
    gaps();
    classic_time_wrap();
    duplicates_and_backwards();
    resync_after_bogus_jump();
    stale_invalid_clipped();
    low_rate_automatic_thresholds();
    reorder_interleave();
    accounting_under_faults();
    garbage();
    late_copies_after_stall();
    quiet_copies_taken_as_restart();
    bogus_jump_books();
    invalid_repeated_and_reordered();
    sensor_restart();
    replay_flood_goes_stale();
    stall_property();
    config_limits();
    set_attitude_then_integrate();
    first_sample_record();
    fd_node_is_att();
    classic_long_gap_restarts();
    dt_sum_is_wire_time();
    fd_huge_interval();
    gaps_while_learning();
    period_median();
    gaps_by_time();
    period_learning();
    period_relearned();
    slow_sensor_learns();
    resync_run_consistency();
    resync_from_valid();
    resync_after_wrap();
    classic_half_range();
    stale_boundaries();
    mag_latched();
    latch_paths();
    invalid_sample_effects();
    long_invalid_run_unwraps();
    first_good_behind_invalid();
    att_rejected_counted();
    clipped_degrades();
    numeric_fault_restarts();
    push_poll_return_records();
    can_stats_copied();
    api_corners();
    node_coverage_corners();
}
