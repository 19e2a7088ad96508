/* bench — cycles per call of the public versor routines. The same source runs
 * on the host, under QEMU and on a board; it prints greppable lines that
 * `make bench` (bench/report.sh) turns into a table:
 *
 *   clock <source> <bits>         what one tick is (see below)
 *   calib <instructions> <ticks>  a counted loop of known length (Arm only)
 *   bench <routine> <mode> <min> <median>   ticks per call over BENCH_REPS blocks
 *
 * Modes: `thr` independent calls over BENCH_N inputs, inlined where the header
 * inlines the routine (throughput); `lat` each call fed the previous result
 * (latency of a dependency chain); `call` the library's external copy called
 * through a pointer, and `base` the same loop calling an empty function of the
 * same signature: call - base is the routine's own cost net of the loop.
 *
 * Clock: vsr_cycles_now() (DWT CYCCNT on a Cortex-M3/4/7/33 board, rdtsc on
 * x86-64, ...). On a Cortex-M whose DWT does not run (Cortex-M0+, or QEMU,
 * which models none) it falls back to SysTick at the processor clock, 24 bits:
 * core cycles on a board, and under QEMU `-icount shift=0` virtual time at the
 * 25 MHz MPS2 SYSCLK, i.e. 40 executed instructions per tick (calib shows it).
 *
 * -DBENCH_TRACE builds a variant that calls every routine once, for an
 * instruction trace (QEMU -d exec): see bench/report.sh. */
#include <stdio.h>
#include "versor/quat.h"
#include "versor/vec3.h"
#include "versor/rotation.h"
#include "versor/interp.h"
#include "versor/att.h"
#include "versor/cycles.h"
#include "versor/can_imu.h"
#include "versor/node.h"

#ifdef BENCH_TRACE
#define BENCH_N 8
#define BENCH_PASSES 1
#define BENCH_REPS 1
/* Integrator rows trace one renormalisation period, so that its mean holds
 * one renormalisation: 64 updates of 2 samples (CONING2, RK4 on delta-angles:
 * 128 samples) or of 3 (CONING3: 192); the node rows 128 samples too. */
#define TRACE_ATT_BLOCKS 16
#define TRACE_ATT_BLOCKS_CONING3 24
#endif
#ifndef BENCH_N
#define BENCH_N 256        /* inputs per block */
#endif
#ifndef BENCH_PASSES
#define BENCH_PASSES 1     /* passes over the inputs per block (raise for a coarse clock) */
#endif
#ifndef BENCH_REPS
#define BENCH_REPS 15      /* blocks per figure: min and median are reported */
#endif
#define CALLS ((unsigned)BENCH_N * BENCH_PASSES)
#define ALLOC (BENCH_N > 8 ? BENCH_N : 8)   /* the trace variant still reads a few inputs */

/* ---- clock ---- */
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define BENCH_CORTEX_M 1
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#endif
#ifndef BENCH_TRACE
#ifdef BENCH_CORTEX_M
static int use_systick;
#endif
static uint32_t clock_mask = 0xFFFFFFFFu;

static uint32_t clock_now(void)
{
#ifdef BENCH_CORTEX_M
    if (use_systick) return 0x1000000u - SYST_CVR;   /* SysTick counts down */
#endif
    return vsr_cycles_now();
}

static const char *clock_init(void)
{
    if (vsr_cycles_init()) return vsr_cycles_source();
#ifdef BENCH_CORTEX_M
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u;                 /* enable, processor clock, no interrupt */
    use_systick = 1;
    clock_mask = 0xFFFFFFu;
    return "SysTick";
#else
    return vsr_cycles_source();
#endif
}

static uint32_t clock_overhead;

/* Ticks of one run of `block`, net of the clock reads. */
static uint32_t time_block(void (*block)(void))
{
    uint32_t t0 = clock_now();
    block();
    uint32_t t1 = clock_now();
    uint32_t d = (t1 - t0) & clock_mask;
    return d > clock_overhead ? d - clock_overhead : 0u;
}

static void sort_u32(uint32_t *a, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && a[j - 1] > a[j]; j--) { uint32_t t = a[j]; a[j] = a[j - 1]; a[j - 1] = t; }
}

static void report(const char *name, const char *mode, void (*block)(void))
{
    uint32_t t[BENCH_REPS];
    block();                                   /* warm caches and branch predictors */
    for (int r = 0; r < BENCH_REPS; r++) t[r] = time_block(block);
    sort_u32(t, BENCH_REPS);
    printf("bench %s %s %.3f %.3f\n", name, mode, (double)t[0] / CALLS, (double)t[BENCH_REPS / 2] / CALLS);
}

#endif

/* ---- inputs and outputs (external, so the compiler keeps every store) ---- */
vsr_quat q1[ALLOC], q2[ALLOC], oq[ALLOC];
vsr_vec3 v1[ALLOC], v2[ALLOC], rv[ALLOC], dth[ALLOC], ov[ALLOC];
vsr_mat3 m1[ALLOC], m2[ALLOC], m3[ALLOC], m4[ALLOC], om[ALLOC];   /* rotations; defect 1e-4; far; 1e-5 */
vsr_euler e1[ALLOC], oe[ALLOC];
float f1[ALLOC], of[ALLOC];
bool ob[ALLOC];
vsr_att att;

static uint32_t rng_state = 2463534242u;
static float uniform(float lo, float hi)      /* xorshift32 */
{
    rng_state ^= rng_state << 13; rng_state ^= rng_state >> 17; rng_state ^= rng_state << 5;
    return lo + (hi - lo) * ((float)(rng_state >> 8) * (1.0f / 16777216.0f));
}
static vsr_vec3 random_vec3(float r) { return vsr_vec3_make(uniform(-r, r), uniform(-r, r), uniform(-r, r)); }
static vsr_quat random_unit_quat(void)
{
    return vsr_quat_normalize(vsr_quat_make(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)));
}

/* q with its largest component in slot k (w, x, y, z), |w| < 1/2 unless k is
 * w: Shepperd's pivot k in from_mat3 (a trace of the first inputs then models
 * each of its branches). */
static vsr_quat pivot_quat(vsr_quat q, unsigned k)
{
    float c[4] = { q.w, q.x, q.y, q.z };
    unsigned big = 0;
    for (unsigned j = 1; j < 4; j++) if (fabsf(c[j]) > fabsf(c[big])) big = j;
    float t = c[k]; c[k] = c[big]; c[big] = t;
    if (k != 0) c[0] *= 0.25f;
    return vsr_quat_normalize(vsr_quat_make(c[0], c[1], c[2], c[3]));
}

static void make_inputs(void)
{
    for (unsigned i = 0; i < ALLOC; i++) {
        q1[i] = random_unit_quat();
        if (i < 4) q1[i] = pivot_quat(q1[i], i);
        q2[i] = random_unit_quat();
        v1[i] = random_vec3(1.0f);
        v2[i] = random_vec3(1.0f);
        rv[i] = random_vec3(1.5f);             /* rotation vectors up to ~2.6 rad */
        dth[i] = random_vec3(2e-3f);           /* a 1 kHz gyro at up to 2 rad/s */
        m1[i] = vsr_quat_to_mat3(q1[i]);
        e1[i] = vsr_quat_to_euler(q1[i]);
        f1[i] = uniform(0.0f, 1.0f);
    }
    /* after the others, so that their inputs stay as they were: a DCM
     * integrated with drift (defect 1e-4, then 1e-5), and matrices far from any rotation */
    for (unsigned i = 0; i < ALLOC; i++)
        for (unsigned k = 0; k < 9; k++) {
            m2[i].m[k / 3][k % 3] = m1[i].m[k / 3][k % 3] + uniform(-1e-4f, 1e-4f);
            m3[i].m[k / 3][k % 3] = uniform(-1.0f, 1.0f);
        }
    for (unsigned i = 0; i < ALLOC; i++)
        for (unsigned k = 0; k < 9; k++) m4[i].m[k / 3][k % 3] = m1[i].m[k / 3][k % 3] + uniform(-1e-5f, 1e-5f);
}

/* A yardstick for the DCM -> quaternion target, not a library routine: the
 * least work of vsr_quat_from_mat3's contract (the nearest rotation) on one
 * pivot, with the library's signature: Bar-Itzhack's K + I of M, one power
 * step on Shepperd's w column and the normalisation; no pivot choice, no
 * check, no fallback (so wrong near pi and far from a rotation). */
__attribute__((noinline)) vsr_quat bench_floor_from_mat3(vsr_mat3 m);
__attribute__((noinline)) vsr_quat bench_floor_from_mat3(vsr_mat3 m)
{
    float m00 = m.m[0][0], m01 = m.m[0][1], m02 = m.m[0][2];
    float m10 = m.m[1][0], m11 = m.m[1][1], m12 = m.m[1][2];
    float m20 = m.m[2][0], m21 = m.m[2][1], m22 = m.m[2][2];
    float kw = 1.0f + m00 + m11 + m22, kx = 1.0f + m00 - m11 - m22;
    float ky = 1.0f - m00 + m11 - m22, kz = 1.0f - m00 - m11 + m22;
    float a = m21 - m12, b = m02 - m20, c = m10 - m01;
    float d = m01 + m10, e = m02 + m20, f = m12 + m21;
    vsr_quat p = vsr_quat_make(kw * kw + a * a + b * b + c * c, a * kw + kx * a + d * b + e * c,
                               b * kw + d * a + ky * b + f * c, c * kw + e * a + f * b + kz * c);
    float pp = vsr_quat_dot(p, p);
    return vsr_quat_scale(p, sqrtf(pp) * (1.0f / pp));
}

/* ---- inlined loops: throughput (independent) and latency (chained) ---- */
#define LOOP for (unsigned p_ = 0; p_ < BENCH_PASSES; p_++) for (unsigned i = 0; i < BENCH_N; i++)
#define THR(name, stmt) static void thr_##name(void) { LOOP { stmt; } }
#define LAT(name, type, init, stmt, out) \
    static void lat_##name(void) { type x = init; LOOP { stmt; } out = x; }

THR(quat_mul, oq[i] = vsr_quat_mul(q1[i], q2[i]))
LAT(quat_mul, vsr_quat, q1[0], x = vsr_quat_mul(x, q2[i]), oq[0])
THR(quat_ldiv, oq[i] = vsr_quat_ldiv(q1[i], q2[i]))
LAT(quat_ldiv, vsr_quat, q1[0], x = vsr_quat_ldiv(q2[i], x), oq[0])
THR(quat_normalize, oq[i] = vsr_quat_normalize(q1[i]))
LAT(quat_normalize, vsr_quat, q1[0], x = vsr_quat_normalize(vsr_quat_add(x, q2[i])), oq[0])
THR(quat_inv, oq[i] = vsr_quat_inv(q1[i]))
LAT(quat_inv, vsr_quat, q1[0], x = vsr_quat_inv(x), oq[0])
THR(quat_norm, of[i] = vsr_quat_norm(q1[i]))
THR(quat_angle, of[i] = vsr_quat_angle(q1[i]))
THR(quat_angle_between, of[i] = vsr_quat_angle_between(q1[i], q2[i]))
THR(quat_deriv, oq[i] = vsr_quat_deriv(q1[i], v1[i]))
THR(quat_rotate, ov[i] = vsr_quat_rotate(q1[i], v1[i]))
LAT(quat_rotate, vsr_vec3, v1[0], x = vsr_quat_rotate(q1[i], x), ov[0])
THR(quat_rotate_inv, ov[i] = vsr_quat_rotate_inv(q1[i], v1[i]))
LAT(quat_rotate_inv, vsr_vec3, v1[0], x = vsr_quat_rotate_inv(q1[i], x), ov[0])
THR(quat_to_mat3, om[i] = vsr_quat_to_mat3(q1[i]))
THR(quat_from_mat3, oq[i] = vsr_quat_from_mat3(m1[i]))
THR(quat_from_mat3_orthonormal, oq[i] = vsr_quat_from_mat3_orthonormal(m1[i]))
THR(floor_from_mat3, oq[i] = bench_floor_from_mat3(m1[i]))
THR(quat_from_mat3_defect, oq[i] = vsr_quat_from_mat3(m2[i]))
THR(quat_from_mat3_far, oq[i] = vsr_quat_from_mat3(m3[i]))
THR(quat_from_mat3_drift, oq[i] = vsr_quat_from_mat3(m4[i]))
LAT(mat3_roundtrip, vsr_quat, q1[0], x = vsr_quat_from_mat3(vsr_quat_to_mat3(x)), oq[0])
THR(quat_from_euler, oq[i] = vsr_quat_from_euler(e1[i]))
THR(quat_to_euler, oe[i] = vsr_quat_to_euler(q1[i]))
LAT(euler_roundtrip, vsr_quat, q1[0], x = vsr_quat_from_euler(vsr_quat_to_euler(x)), oq[0])
THR(quat_from_rotvec, oq[i] = vsr_quat_from_rotvec(rv[i]))
THR(quat_to_rotvec, ov[i] = vsr_quat_to_rotvec(q1[i]))
LAT(rotvec_roundtrip, vsr_vec3, rv[0], x = vsr_quat_to_rotvec(vsr_quat_from_rotvec(x)), ov[0])
THR(quat_from_axis_angle, oq[i] = vsr_quat_from_axis_angle(v1[i], f1[i]))
THR(quat_from_two_vectors, oq[i] = vsr_quat_from_two_vectors(v1[i], v2[i]))
THR(quat_slerp, oq[i] = vsr_quat_slerp(q1[i], q2[i], f1[i]))
LAT(quat_slerp, vsr_quat, q1[0], x = vsr_quat_slerp(x, q2[i], f1[i]), oq[0])
THR(quat_nlerp, oq[i] = vsr_quat_nlerp(q1[i], q2[i], f1[i]))
LAT(quat_nlerp, vsr_quat, q1[0], x = vsr_quat_nlerp(x, q2[i], f1[i]), oq[0])
THR(mat3_mul_vec3, ov[i] = vsr_mat3_mul_vec3(m1[i], v1[i]))
LAT(mat3_mul_vec3, vsr_vec3, v1[0], x = vsr_mat3_mul_vec3(m1[i], x), ov[0])
THR(mat3_mul, om[i] = vsr_mat3_mul(m1[i], m1[BENCH_N - 1 - i]))
LAT(mat3_mul, vsr_mat3, m1[0], x = vsr_mat3_mul(m1[i], x), om[0])

/* ---- external copies through a pointer, against a same-signature baseline ---- */
#define KIND(kind, ret, params, args, out, base_body)                              \
    static ret base_##kind params { base_body }                                     \
    static ret (*volatile fp_##kind) params;                                        \
    static void call_##kind(void)                                                   \
    { ret (*g) params = fp_##kind; LOOP { out g args; } }

KIND(qq_q, vsr_quat, (vsr_quat a, vsr_quat b), (q1[i], q2[i]), oq[i] =, (void)b; return a;)
KIND(q_q, vsr_quat, (vsr_quat a), (q1[i]), oq[i] =, return a;)
KIND(q_f, float, (vsr_quat a), (q1[i]), of[i] =, return a.w;)
KIND(qq_f, float, (vsr_quat a, vsr_quat b), (q1[i], q2[i]), of[i] =, (void)b; return a.w;)
KIND(qqf_b, bool, (vsr_quat a, vsr_quat b, float t), (q1[i], q2[i], f1[i]), ob[i] =, (void)b; (void)t; return a.w > 0.0f;)
KIND(qv_v, vsr_vec3, (vsr_quat a, vsr_vec3 v), (q1[i], v1[i]), ov[i] =, (void)a; return v;)
KIND(qv_q, vsr_quat, (vsr_quat a, vsr_vec3 v), (q1[i], v1[i]), oq[i] =, (void)v; return a;)
KIND(q_m, vsr_mat3, (vsr_quat a), (q1[i]), om[i] =, (void)a; return m1[0];)
KIND(m_q, vsr_quat, (vsr_mat3 m), (m1[i]), oq[i] =, (void)m; return q1[0];)
KIND(md_q, vsr_quat, (vsr_mat3 m), (m2[i]), oq[i] =, (void)m; return q1[0];)
KIND(mf_q, vsr_quat, (vsr_mat3 m), (m3[i]), oq[i] =, (void)m; return q1[0];)
KIND(ms_q, vsr_quat, (vsr_mat3 m), (m4[i]), oq[i] =, (void)m; return q1[0];)
KIND(e_q, vsr_quat, (vsr_euler e), (e1[i]), oq[i] =, (void)e; return q1[0];)
KIND(q_e, vsr_euler, (vsr_quat a), (q1[i]), oe[i] =, (void)a; return e1[0];)
KIND(v_q, vsr_quat, (vsr_vec3 v), (rv[i]), oq[i] =, (void)v; return q1[0];)
KIND(q_v, vsr_vec3, (vsr_quat a), (q1[i]), ov[i] =, (void)a; return v1[0];)
KIND(vf_q, vsr_quat, (vsr_vec3 v, float t), (v1[i], f1[i]), oq[i] =, (void)v; (void)t; return q1[0];)
KIND(vv_q, vsr_quat, (vsr_vec3 v, vsr_vec3 w), (v1[i], v2[i]), oq[i] =, (void)v; (void)w; return q1[0];)
KIND(qqf_q, vsr_quat, (vsr_quat a, vsr_quat b, float t), (q1[i], q2[i], f1[i]), oq[i] =, (void)b; (void)t; return a;)
KIND(mv_v, vsr_vec3, (vsr_mat3 m, vsr_vec3 v), (m1[i], v1[i]), ov[i] =, (void)m; return v;)
KIND(mm_m, vsr_mat3, (vsr_mat3 a, vsr_mat3 b), (m1[i], m1[BENCH_N - 1 - i]), om[i] =, (void)b; return a;)
KIND(v_f, float, (vsr_vec3 v), (v1[i]), of[i] =, return v.x;)
KIND(vv_v, vsr_vec3, (vsr_vec3 v, vsr_vec3 w), (v1[i], v2[i]), ov[i] =, (void)w; return v;)
KIND(av, void, (vsr_att *s, vsr_vec3 d), (&att, dth[i]), , (void)s; (void)d;)
KIND(avf, void, (vsr_att *s, vsr_vec3 w, float dt), (&att, v1[i], 1e-3f), , (void)s; (void)w; (void)dt;)
KIND(avd, void, (vsr_att *s, vsr_vec3 d, float dt), (&att, dth[i], 1e-3f), , (void)s; (void)d; (void)dt;)
KIND(a_q, vsr_quat, (const vsr_att *s), (&att), oq[i] =, (void)s; return q1[0];)

/* ---- the node: one IMU sample's frames per call, the stream continuing ----
 * Each call encodes the next sample (seq and time one period on) and pushes
 * its frames (classic: TIME, GYRO, ACCEL; FD: one frame); the baseline encodes
 * the same and pushes them into an empty function, so call - base is
 * vsr_node_push_frame's cost per sample. Records are not popped: the full
 * queue's overrun path (three instructions) replaces the pop. */
#define NODE_PERIOD_US 1000u
static vsr_node nd;
static vsr_imu_kind node_kind;
static uint32_t node_k;
static size_t base_node(vsr_node *n, const vsr_can_frame *f, uint64_t rx) { (void)n; (void)f; (void)rx; return 0; }
static size_t (*volatile fp_node)(vsr_node *, const vsr_can_frame *, uint64_t);
static void set_node(int b) { fp_node = b ? base_node : vsr_node_push_frame; }
static size_t node_sample(const vsr_can_ids *ids, vsr_can_frame *f, uint64_t *rx)
{
    vsr_imu_sample s = vsr_imu_sample_default(node_kind);
    unsigned i = node_k % BENCH_N;
    s.seq = node_k;
    s.time_us = (uint64_t)(node_k + 1u) * NODE_PERIOD_US;
    *rx = s.time_us;
    node_k++;
    if (node_kind == VSR_IMU_RATE) {
        s.counter = (uint8_t)(s.seq % 15u);
        s.gyro_b = v1[i];                                  /* up to 1 rad/s */
        s.accel_b = vsr_vec3_make(0.0f, 0.0f, -9.81f);
        return vsr_can_encode_classic(ids, &s, f);
    }
    s.counter = (uint8_t)s.seq;
    s.dtheta_b = dth[i];                                   /* up to 2 rad/s at 1 kHz */
    s.dvel_b = vsr_vec3_make(0.0f, 0.0f, -9.81e-3f);
    vsr_can_encode_fd(ids, &s, f);
    return 1;
}
static void call_node(void)
{
    size_t (*g)(vsr_node *, const vsr_can_frame *, uint64_t) = fp_node;
    vsr_can_ids ids = vsr_can_ids_default();
    LOOP {
        vsr_can_frame f[VSR_CAN_CLASSIC_MAX_FRAMES];
        uint64_t rx;
        size_t nf = node_sample(&ids, f, &rx);
        for (size_t j = 0; j < nf; j++) g(&nd, &f[j], rx);
    }
}
/* A node past its start-up (period learnt, INVALID cleared) on each encoding.
 * Its own loop, not call_node: the trace attributes every push made from a
 * call_ function to the row being traced, and this runs before the row. */
static void node_start(vsr_imu_kind kind)
{
    node_kind = kind;
    node_k = 0;
    vsr_node_config cfg = vsr_node_config_default(kind);
    vsr_node_init(&nd, &cfg);
    vsr_can_ids ids = vsr_can_ids_default();
    for (unsigned j = 0; j < 64; j++) {
        vsr_can_frame f[VSR_CAN_CLASSIC_MAX_FRAMES];
        uint64_t rx;
        size_t nf = node_sample(&ids, f, &rx);
        for (size_t m = 0; m < nf; m++) vsr_node_push_frame(&nd, &f[m], rx);
    }
}
static void node_classic(void) { node_start(VSR_IMU_RATE); }
static void node_fd(void) { node_start(VSR_IMU_DELTA); }

/* One row per routine: the inlined loops (may be absent), the pointer kind. */
struct routine {
    const char *name;
    void (*thr)(void), (*lat)(void);
    void (*set)(int base);           /* points the kind's pointer at the routine or the baseline */
    void (*call)(void);
    const char *kind;                /* the signature: names base_<kind>, the empty baseline */
    int method;                      /* vsr_att method, -1 otherwise */
    void (*prep)(void);              /* a stream row's start (the node), or NULL */
};

#define SET_AS(name, kind, fn) static void set_##name(int b) { fp_##kind = b ? base_##kind : fn; }
#define SET(kind, fn) SET_AS(fn, kind, fn)
SET(qq_q, vsr_quat_mul) SET(qq_q, vsr_quat_ldiv) SET(q_q, vsr_quat_normalize) SET(q_q, vsr_quat_inv)
SET(q_f, vsr_quat_norm) SET(q_f, vsr_quat_angle) SET(qq_f, vsr_quat_dot) SET(qq_f, vsr_quat_angle_between)
SET(qqf_b, vsr_quat_parallel) SET(qv_q, vsr_quat_deriv)
SET(qv_v, vsr_quat_rotate) SET(qv_v, vsr_quat_rotate_inv) SET(q_m, vsr_quat_to_mat3) SET(m_q, vsr_quat_from_mat3)
SET(m_q, vsr_quat_from_mat3_orthonormal) SET(m_q, bench_floor_from_mat3)
SET_AS(from_mat3_defect, md_q, vsr_quat_from_mat3) SET_AS(from_mat3_far, mf_q, vsr_quat_from_mat3)
SET_AS(from_mat3_drift, ms_q, vsr_quat_from_mat3)
SET(e_q, vsr_quat_from_euler) SET(q_e, vsr_quat_to_euler) SET(v_q, vsr_quat_from_rotvec) SET(q_v, vsr_quat_to_rotvec)
SET(vf_q, vsr_quat_from_axis_angle) SET(vv_q, vsr_quat_from_two_vectors)
SET(qqf_q, vsr_quat_slerp) SET(qqf_q, vsr_quat_nlerp) SET(mv_v, vsr_mat3_mul_vec3) SET(mm_m, vsr_mat3_mul)
SET(v_f, vsr_vec3_norm) SET(vv_v, vsr_vec3_cross)
SET(av, vsr_att_add_dtheta) SET(avf, vsr_att_add_rate) SET(avd, vsr_att_add_dtheta_dt) SET(a_q, vsr_att_get)

#define ROW(name, thr, lat, fn, kind) { name, thr, lat, set_##fn, call_##kind, #kind, -1, 0 }
#define ATT(name, fn, kind, method) { name, 0, 0, set_##fn, call_##kind, #kind, method, 0 }
#define NODE(name, kind) { name, 0, 0, set_node, call_node, "node", -1, kind }
static const struct routine routines[] = {
    ROW("quat_mul", thr_quat_mul, lat_quat_mul, vsr_quat_mul, qq_q),
    ROW("quat_ldiv", thr_quat_ldiv, lat_quat_ldiv, vsr_quat_ldiv, qq_q),
    ROW("quat_dot", 0, 0, vsr_quat_dot, qq_f),
    ROW("quat_norm", thr_quat_norm, 0, vsr_quat_norm, q_f),
    ROW("quat_normalize", thr_quat_normalize, lat_quat_normalize, vsr_quat_normalize, q_q),
    ROW("quat_inv", thr_quat_inv, lat_quat_inv, vsr_quat_inv, q_q),
    ROW("quat_angle", thr_quat_angle, 0, vsr_quat_angle, q_f),
    ROW("quat_angle_between", thr_quat_angle_between, 0, vsr_quat_angle_between, qq_f),
    ROW("quat_parallel", 0, 0, vsr_quat_parallel, qqf_b),
    ROW("quat_deriv", thr_quat_deriv, 0, vsr_quat_deriv, qv_q),
    ROW("quat_rotate", thr_quat_rotate, lat_quat_rotate, vsr_quat_rotate, qv_v),
    ROW("quat_rotate_inv", thr_quat_rotate_inv, lat_quat_rotate_inv, vsr_quat_rotate_inv, qv_v),
    ROW("quat_to_mat3", thr_quat_to_mat3, 0, vsr_quat_to_mat3, q_m),
    ROW("quat_from_mat3", thr_quat_from_mat3, lat_mat3_roundtrip, vsr_quat_from_mat3, m_q),
    ROW("quat_from_mat3_orthonormal", thr_quat_from_mat3_orthonormal, 0, vsr_quat_from_mat3_orthonormal, m_q),
    ROW("floor_from_mat3", thr_floor_from_mat3, 0, bench_floor_from_mat3, m_q),
    ROW("quat_from_mat3_defect1e-5", thr_quat_from_mat3_drift, 0, from_mat3_drift, ms_q),
    ROW("quat_from_mat3_defect1e-4", thr_quat_from_mat3_defect, 0, from_mat3_defect, md_q),
    ROW("quat_from_mat3_far", thr_quat_from_mat3_far, 0, from_mat3_far, mf_q),
    ROW("quat_from_euler", thr_quat_from_euler, 0, vsr_quat_from_euler, e_q),
    ROW("quat_to_euler", thr_quat_to_euler, lat_euler_roundtrip, vsr_quat_to_euler, q_e),
    ROW("quat_from_rotvec", thr_quat_from_rotvec, 0, vsr_quat_from_rotvec, v_q),
    ROW("quat_to_rotvec", thr_quat_to_rotvec, lat_rotvec_roundtrip, vsr_quat_to_rotvec, q_v),
    ROW("quat_from_axis_angle", thr_quat_from_axis_angle, 0, vsr_quat_from_axis_angle, vf_q),
    ROW("quat_from_two_vectors", thr_quat_from_two_vectors, 0, vsr_quat_from_two_vectors, vv_q),
    ROW("quat_slerp", thr_quat_slerp, lat_quat_slerp, vsr_quat_slerp, qqf_q),
    ROW("quat_nlerp", thr_quat_nlerp, lat_quat_nlerp, vsr_quat_nlerp, qqf_q),
    ROW("mat3_mul_vec3", thr_mat3_mul_vec3, lat_mat3_mul_vec3, vsr_mat3_mul_vec3, mv_v),
    ROW("mat3_mul", thr_mat3_mul, lat_mat3_mul, vsr_mat3_mul, mm_m),
    ROW("vec3_norm", 0, 0, vsr_vec3_norm, v_f),
    ROW("vec3_cross", 0, 0, vsr_vec3_cross, vv_v),
    ATT("att_get", vsr_att_get, a_q, VSR_ATT_CONING2),
    ATT("att_dtheta_euler", vsr_att_add_dtheta, av, VSR_ATT_EULER),
    ATT("att_dtheta_exact", vsr_att_add_dtheta, av, VSR_ATT_EXACT),
    ATT("att_dtheta_rk4", vsr_att_add_dtheta, av, VSR_ATT_RK4),
    ATT("att_dtheta_coning2", vsr_att_add_dtheta, av, VSR_ATT_CONING2),
    ATT("att_dtheta_coning3", vsr_att_add_dtheta, av, VSR_ATT_CONING3),
    ATT("att_dtheta_dt_exact", vsr_att_add_dtheta_dt, avd, VSR_ATT_EXACT),
    ATT("att_dtheta_dt_coning2", vsr_att_add_dtheta_dt, avd, VSR_ATT_CONING2),
    ATT("att_dtheta_dt_coning3", vsr_att_add_dtheta_dt, avd, VSR_ATT_CONING3),
    ATT("att_rate_euler", vsr_att_add_rate, avf, VSR_ATT_EULER),
    ATT("att_rate_exact", vsr_att_add_rate, avf, VSR_ATT_EXACT),
    ATT("att_rate_rk4", vsr_att_add_rate, avf, VSR_ATT_RK4),
    ATT("att_rate_coning2", vsr_att_add_rate, avf, VSR_ATT_CONING2),
    ATT("att_rate_coning3", vsr_att_add_rate, avf, VSR_ATT_CONING3),
    NODE("node_classic_sample", node_classic),
    NODE("node_fd_sample", node_fd),
};
#define NROUTINES (sizeof routines / sizeof routines[0])

/* A counted loop of exactly 2 n instructions (Thumb-2 subs, bne). */
#if defined(BENCH_CORTEX_M) && !defined(BENCH_TRACE)
static void calibrate(void)
{
    uint32_t n = 20000u, t[BENCH_REPS];
    for (int r = 0; r < BENCH_REPS; r++) {
        uint32_t k = n, t0 = clock_now();
        __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(k) :: "cc");
        t[r] = (clock_now() - t0) & clock_mask;
    }
    sort_u32(t, BENCH_REPS);
    printf("calib %lu %lu\n", (unsigned long)(2u * n), (unsigned long)t[0]);
}
#endif

static float checksum(void)
{
    float s = 0.0f;
    for (unsigned i = 0; i < BENCH_N; i++)
        s += oq[i].w + ov[i].x + om[i].m[2][2] + oe[i].yaw + of[i] + (ob[i] ? 1.0f : 0.0f);
    return s + att.q_hi.w;
}

/* Out of line and empty: a breakpoint for tools. callgrind dumps its counts
 * after each call (--dump-after=bench_row_done), the trace marks a new row. */
__attribute__((noinline)) void bench_row_done(void);
__attribute__((noinline)) void bench_row_done(void) { __asm__ volatile("" ::: "memory"); }

/* Integrator rows run on a state a few samples into a stream of the row's input kind. */
static void att_prepare(const struct routine *r)
{
    vsr_att_init(&att, q1[1], (vsr_att_method)r->method);
    for (unsigned j = 0; j < 6; j++) {
        if (r->call == call_avf) vsr_att_add_rate(&att, v1[j], 1e-3f);
        else if (r->call == call_avd) vsr_att_add_dtheta_dt(&att, dth[j], 1e-3f);
        else vsr_att_add_dtheta(&att, dth[j]);
    }
}

#ifdef BENCH_TRACE
/* Blocks of BENCH_N calls a row traces: one for a routine, a renormalisation
 * period for the integrator, as many for the node. */
static int trace_blocks(const struct routine *r)
{
    if (r->method == VSR_ATT_CONING3) return TRACE_ATT_BLOCKS_CONING3;
    return r->method >= 0 || r->prep ? TRACE_ATT_BLOCKS : 1;
}
#endif

int main(void)
{
    make_inputs();
#ifdef BENCH_TRACE
    /* Every routine's external copy, called on the first BENCH_N inputs (the
     * integrator: TRACE_ATT_BLOCKS x BENCH_N samples); rows are separated by
     * bench_row_done() and listed first so the trace can be attributed. */
    for (unsigned k = 0; k < NROUTINES; k++)
        printf("trace %u %s %u\n", k, routines[k].name, (unsigned)(trace_blocks(&routines[k]) * BENCH_N));
    for (unsigned k = 0; k < NROUTINES; k++) {
        const struct routine *r = &routines[k];
        if (r->method >= 0) att_prepare(r);
        if (r->prep) r->prep();
        r->set(0);
        bench_row_done();
        for (int b = 0; b < trace_blocks(r); b++) r->call();
    }
    bench_row_done();
    return checksum() != checksum();         /* keeps the outputs live */
#else
    const char *src = clock_init();
    uint32_t t[BENCH_REPS];
    for (int r = 0; r < BENCH_REPS; r++) { uint32_t t0 = clock_now(); t[r] = (clock_now() - t0) & clock_mask; }
    sort_u32(t, BENCH_REPS);
    clock_overhead = t[0];
    printf("clock %s %d calls %u reps %d overhead %lu\n", src, clock_mask == 0xFFFFFFu ? 24 : 32,
           CALLS, BENCH_REPS, (unsigned long)clock_overhead);
#ifdef BENCH_CORTEX_M
    calibrate();
#endif
    bench_row_done();
    for (unsigned k = 0; k < NROUTINES; k++) {
        const struct routine *r = &routines[k];
        if (r->thr) report(r->name, "thr", r->thr);
        if (r->lat) report(r->name, "lat", r->lat);
        if (r->method >= 0) att_prepare(r);
        if (r->prep) r->prep();
        r->set(0);
        report(r->name, "call", r->call);
        if (r->prep) {               /* the stream was the normal path: every sample taken, healthy */
            const vsr_node_health *h = vsr_node_get_health(&nd);
            printf("node %s samples_ok %lu of %lu lost %lu status %s\n", r->name, (unsigned long)h->samples_ok,
                   (unsigned long)node_k, (unsigned long)h->samples_lost, vsr_node_status_name(vsr_node_get_status(&nd)));
        }
        r->set(1);
        report(r->name, "base", r->call);
        printf("kind %s %s\n", r->name, r->kind);
        bench_row_done();
    }
    printf("checksum %.6g\n", (double)checksum());
    return 0;
#endif
}
