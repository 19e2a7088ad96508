/* soak: N IMU samples (default 1e6; `make soak` runs 1e8 = 27.8 h at 1 kHz)
 * through the node logic in-process, no bus: the host_sim coning scenario
 * (analytic truth) -> the library's encoder (classic or CAN FD frames, valid
 * CRCs) -> vsr_node_push_frame -> output records. The stream starts 10 min
 * before a u32 us wrap and 300 samples before a u16 seq wrap, so even the
 * short run crosses both; the classic 4-bit counter wraps every 15 samples.
 * Checked on every sample:
 *  - exactly one output record, with the unwrapped seq and sensor time of
 *    the sample; status VALID from sample healthy_n + 1 on, never leaving it;
 *  - | |q_nb| - 1 | <= 1e-6 (att.h: unit to ~1e-7);
 *  - the attitude against the double-precision reference of the same
 *    algorithm fed the same frames (host_sim/reference.c): "the integrator's
 *    level", <= SOAK_ABS + SOAK_REL x the angle integrated so far; the same
 *    bound against the analytic truth for the constant-rate scenario (the
 *    wire carries its rate exactly); for coning the truth error is reported
 *    (it adds the wire's quantisation and the algorithm's own error);
 * and at the end: every counter as expected (N samples ok, none lost,
 * rejected or out of order, time_wraps = the wraps crossed, no numeric
 * fault), and the process's peak RSS unchanged from the start of the stream
 * (the node is fixed-size: nothing may grow). Prints one summary line. */
#define _DEFAULT_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include "reference.h"
#include "scenario.h"
#include "versor/versor.h"

/* The float integration against the exact result (the double reference of
 * its algorithm; for the constant rate also the analytic truth): at most
 * ABS + REL x the rotation angle integrated so far (sum of |increments|).
 * REL = 1e-7 is about one float ulp (6e-8) of relative error on the total
 * angle: the level of a float integrator whose increments are rounded the
 * same way every sample (docs/fuzz-findings.md F8, F9: what the node adds). */
#define SOAK_ABS 1e-6
#define SOAK_REL 1e-7
#define UNIT_BOUND 1e-6

static long max_rss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Angle between two rotations (float node vs double), rad, by atan2. */
static double angle_fd(vsr_quat a, vsr_dquat b)
{
    double rw = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    double rx = a.w * b.x - a.x * b.w - a.y * b.z + a.z * b.y;
    double ry = a.w * b.y - a.y * b.w - a.z * b.x + a.x * b.z;
    double rz = a.w * b.z - a.z * b.w - a.x * b.y + a.y * b.x;
    return 2.0 * atan2(sqrt(rx * rx + ry * ry + rz * rz), fabs(rw));
}
static double angle_dd(vsr_dquat a, vsr_dquat b)
{
    double rw = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
    double rx = a.w * b.x - a.x * b.w - a.y * b.z + a.z * b.y;
    double ry = a.w * b.y - a.y * b.w - a.z * b.x + a.x * b.z;
    double rz = a.w * b.z - a.z * b.w - a.x * b.y + a.y * b.x;
    return 2.0 * atan2(sqrt(rx * rx + ry * ry + rz * rz), fabs(rw));
}
static vsr_vec3 fv(vsr_dvec3 v) { return vsr_vec3_make((float)v.x, (float)v.y, (float)v.z); }

static int failures;
#define FAIL(...) do { fprintf(stderr, "soak: FAIL: " __VA_ARGS__); fputc('\n', stderr); if (++failures > 20) exit(1); } while (0)

int main(int argc, char **argv)
{
    uint64_t n = argc > 1 ? (uint64_t)strtod(argv[1], NULL) : 1000000u;
    int fd = argc > 2 && strcmp(argv[2], "fd") == 0;
    int constant = argc > 3 && strcmp(argv[3], "constant") == 0;
    if (n < 1000u) { fprintf(stderr, "usage: soak [N >= 1000] [classic|fd] [coning|constant]\n"); return 2; }

    vsr_scn_config sc;
    vsr_scn_config_default(&sc);
    sc.kind = constant ? VSR_SCN_CONSTANT : VSR_SCN_CONING;
    /* Constant rate: a rate (classic) or increment (FD) that the wire carries
     * exactly, so the analytic truth is what the node is told. */
    if (fd) sc.omega_const = vsr_dv((double)(1100000.0f * VSR_CAN_DTHETA_LSB) / 1e-3, (double)(-1500000.0f * VSR_CAN_DTHETA_LSB) / 1e-3,
                                    (double)(400000.0f * VSR_CAN_DTHETA_LSB) / 1e-3);
    else sc.omega_const = vsr_dv((double)(900.0f * VSR_CAN_GYRO_LSB), (double)(-1200.0f * VSR_CAN_GYRO_LSB), (double)(300.0f * VSR_CAN_GYRO_LSB));
    sc.rate_hz = 1000.0;
    sc.duration_s = (double)n / sc.rate_hz;
    char err[256];
    vsr_scn *scn = vsr_scn_open(&sc, err, sizeof err);
    if (!scn) { fprintf(stderr, "soak: scenario: %s\n", err); return 2; }
    if (vsr_scn_count(scn) < n) n = vsr_scn_count(scn);

    const uint64_t T0 = 0x100000000ull - 600000000ull;   /* sensor clock 10 min before a u32 wrap */
    const uint32_t S0 = 65536u - 300u;                     /* seq 300 samples before a u16 wrap */
    const uint64_t RX0 = 7000000u;                         /* host clock */
    vsr_imu_kind kind = fd ? VSR_IMU_DELTA : VSR_IMU_RATE;
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_dquat q_first;
    vsr_scn_q_first(scn, &q_first);
    vsr_node_config cfg = vsr_node_config_default(kind);
    cfg.q0_nb = vsr_quat_make((float)q_first.w, (float)q_first.x, (float)q_first.y, (float)q_first.z);
    static vsr_node node;   /* fixed size, ~2 KB: static, as firmware would place it */
    if (!vsr_node_init(&node, &cfg)) { fprintf(stderr, "soak: node config rejected\n"); return 2; }
    vsr_ref ref;
    vsr_ref_init(&ref, vsr_dq(cfg.q0_nb.w, cfg.q0_nb.x, cfg.q0_nb.y, cfg.q0_nb.z), fd);

    double theta = 0.0, worst_ratio = 0.0, max_unit = 0.0, max_ref = 0.0, max_truth = 0.0, err_truth = 0.0, err_ref_truth = 0.0, max_ref_truth = 0.0;
    uint64_t t_prev = 0, k_max_ref = 0, frames = 0, wraps = 0, first_valid = 0;
    int valid_seen = 0;
    long rss0 = 0;
    double t_start = now_s();
    vsr_scn_sample smp;
    uint64_t k = 0;
    for (; k < n && vsr_scn_next(scn, &smp); k++) {
        vsr_imu_sample s = vsr_imu_sample_default(kind);
        uint64_t t_wire = T0 + smp.t_us;
        s.time_us = t_wire;
        s.seq = S0 + (uint32_t)k;
        s.counter = (uint8_t)(fd ? (k & 0xFFu) : (k % VSR_CAN_COUNTER_MOD));
        s.gyro_b = fv(smp.gyro_b);
        s.accel_b = fv(smp.f_b);
        s.dtheta_b = fv(smp.dtheta_b);
        s.dvel_b = fv(smp.dv_b);
        vsr_can_frame fr[VSR_CAN_CLASSIC_MAX_FRAMES];
        size_t nf = fd ? (vsr_can_encode_fd(&ids, &s, fr), 1u) : vsr_can_encode_classic(&ids, &s, fr);
        uint64_t rx = RX0 + smp.t_us + 150u;
        size_t made = 0;
        for (size_t i = 0; i < nf; i++) made += vsr_node_push_frame(&node, &fr[i], rx + i);
        frames += nf;
        if (k > 0 && (t_wire >> 32) != (t_prev >> 32)) wraps++;
        t_prev = t_wire;
        if (k > 0) vsr_ref_add_wire(&ref, &ids, fr, nf, smp.dt);

        vsr_node_output o;
        if (made != 1u || !vsr_node_pop_output(&node, &o) || vsr_node_outputs_ready(&node) != 0) {
            FAIL("sample %llu: %zu records", (unsigned long long)k, made);
            continue;
        }
        if (o.seq != S0 + (uint32_t)k || o.sample_time_us != t_wire)
            FAIL("sample %llu: record seq %u time %llu, want %u %llu", (unsigned long long)k, o.seq,
                 (unsigned long long)o.sample_time_us, S0 + (uint32_t)k, (unsigned long long)t_wire);
        if (o.status == VSR_NODE_VALID && !valid_seen) { valid_seen = 1; first_valid = k; }
        if (valid_seen && o.status != VSR_NODE_VALID)
            FAIL("sample %llu: status %s after VALID", (unsigned long long)k, vsr_node_status_name((vsr_node_status)o.status));
        vsr_quat q = o.q_nb;
        double un = fabs(sqrt((double)q.w * q.w + (double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z) - 1.0);
        if (!(un <= UNIT_BOUND)) FAIL("sample %llu: |q| - 1 = %g", (unsigned long long)k, un);
        if (un > max_unit) max_unit = un;
        if (k > 0) theta += fd ? sqrt(vsr_dv_dot(smp.dtheta_b, smp.dtheta_b)) : sqrt(vsr_dv_dot(smp.gyro_b, smp.gyro_b)) * smp.dt;
        double bound = SOAK_ABS + SOAK_REL * theta;
        vsr_dquat qr = vsr_ref_get(&ref);
        double er = angle_fd(q, qr);
        if (!(er <= bound)) FAIL("sample %llu: %g rad from the double reference (bound %g)", (unsigned long long)k, er, bound);
        if (er / bound > worst_ratio) worst_ratio = er / bound;
        if (er > max_ref) { max_ref = er; k_max_ref = k; }
        err_truth = angle_fd(q, smp.q_nb);
        if (constant) {
            if (!(err_truth <= bound)) FAIL("sample %llu: %g rad from the truth (bound %g)", (unsigned long long)k, err_truth, bound);
            if (err_truth / bound > worst_ratio) worst_ratio = err_truth / bound;
        }
        if (err_truth > max_truth) max_truth = err_truth;
        err_ref_truth = angle_dd(qr, smp.q_nb);
        if (err_ref_truth > max_ref_truth) max_ref_truth = err_ref_truth;
        if (k == 1000u) {   /* after a warm-up that prints as a failure would: every page the loop touches */
            fprintf(stderr, "soak: warm-up %llu samples, vs reference %.3g rad, rss %ld kB\n", (unsigned long long)k, er, max_rss_kb());
            rss0 = max_rss_kb();
        }
        if ((k + 1u) % 10000000u == 0u)
            fprintf(stderr, "soak: %llu samples (%.0f s simulated), max |q|-1 %.2g, vs reference %.3g rad, vs truth %.3g rad, "
                    "rss %ld kB, %.0f s\n", (unsigned long long)(k + 1u), smp.t, max_unit, max_ref, err_truth,
                    max_rss_kb(), now_s() - t_start);
    }
    double took = now_s() - t_start;
    long rss1 = max_rss_kb();
    vsr_scn_close(scn);

    const vsr_node_health *h = vsr_node_get_health(&node);
    const vsr_can_asm_stats *st = &h->can;
    if (k != n) FAIL("scenario ended after %llu of %llu samples", (unsigned long long)k, (unsigned long long)n);
    if (h->samples_in != (uint32_t)n || h->samples_ok != (uint32_t)n) FAIL("samples in %u ok %u, want %llu", h->samples_in, h->samples_ok, (unsigned long long)n);
    if (h->samples_lost || h->dup_samples || h->time_backwards || h->samples_invalid || h->samples_clipped ||
        h->gaps_bridged || h->gaps_long || h->stale_events || h->resyncs || h->att_rejected || h->numeric_faults ||
        h->output_overruns)
        FAIL("unexpected counters: lost %u dup %u back %u invalid %u clipped %u bridged %u long %u stale %u resync %u "
             "att_rejected %u numeric %u overruns %u", h->samples_lost, h->dup_samples, h->time_backwards,
             h->samples_invalid, h->samples_clipped, h->gaps_bridged, h->gaps_long, h->stale_events, h->resyncs,
             h->att_rejected, h->numeric_faults, h->output_overruns);
    if (h->time_wraps != (fd ? 0u : (uint32_t)wraps)) FAIL("time_wraps %u, crossed %llu", h->time_wraps, (unsigned long long)wraps);
    if (st->frames_rx != (uint32_t)frames || st->frames_used != (uint32_t)frames || vsr_can_asm_rejected(st) != 0 ||
        st->counter_jumps != 0 || st->samples_ok != (uint32_t)n)
        FAIL("assembler: rx %u used %u rejected %u counter jumps %u samples %u (frames sent %llu)", st->frames_rx,
             st->frames_used, vsr_can_asm_rejected(st), st->counter_jumps, st->samples_ok, (unsigned long long)frames);
    if (h->period_us != 1000u) FAIL("learned period %u us", h->period_us);
    if (!valid_seen || first_valid > (uint64_t)cfg.healthy_n + 1u) FAIL("VALID first at sample %llu", (unsigned long long)first_valid);
    if (rss1 != rss0) FAIL("peak RSS grew from %ld kB to %ld kB", rss0, rss1);

    printf("soak %s %s: %llu samples (%.1f h simulated) in %.1f s (%.2f us/sample); u32 us wraps crossed %llu (node time_wraps %u), "
           "u16 seq wraps %llu; max | |q|-1 | %.2g; vs double reference max %.3g rad (sample %llu); vs truth final %.3g, "
           "max %.3g rad (reference vs truth final %.3g, max %.3g); angle integrated %.4g rad, worst error / bound %.2f; node %zu bytes, peak RSS %ld -> %ld kB; %s\n",
           fd ? "fd" : "classic", constant ? "constant-rate" : "coning", (unsigned long long)k, smp.t / 3600.0, took, 1e6 * took / (double)(k ? k : 1),
           (unsigned long long)wraps, h->time_wraps, (unsigned long long)((S0 + k) >> 16), max_unit, max_ref,
           (unsigned long long)k_max_ref, err_truth, max_truth, err_ref_truth, max_ref_truth, theta, worst_ratio, sizeof node, rss0, rss1,
           failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
