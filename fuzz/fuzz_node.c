/* fuzz_node: the node logic (node.h) fed arbitrary frame sequences
 * (fuzz/frames.h: a coherent IMU stream with hostile traffic, host-clock
 * jumps both ways, sensor-time jumps, u32 us wraps, lost and reordered
 * samples), in either encoding, any integration method. Checked throughout:
 *  - every output record: q_nb finite and unit, rate and dt finite, a legal
 *    status; vsr_node_attitude finite and unit; numeric_faults stays 0
 *    ("never expected");
 *  - vsr_node_push_frame / vsr_node_poll return the number of new records;
 *  - node.h's accounting identities after every call:
 *      can.frames_rx  == can.frames_used + rejected + can.frames_pending
 *      can.samples_ok == samples_in + samples still queued in the assembler
 *      samples_in     == samples_ok + dup_samples + time_backwards + samples_invalid
 *  - recovery: after the hostile program, 200 ms of silence and then a clean
 *    stream at the nominal period, the node is VALID again within
 *    resync_n + healthy_n + a margin of samples, and its attitude follows the
 *    stream (constant rate: q_end = q_start (x) Q(w T), within 2e-5 rad).
 *    Not asserted when the program forged valid-looking frames (a valid CRC
 *    on our ids is indistinguishable from the sensor: SECURITY.md), when the
 *    config was fuzzed, or when the period the node learned is not the
 *    nominal one (documented: learned from the first 8 intervals).
 * Input: a config byte, an option byte (bit 0: start 30 ms before the u32 us
 * wrap), config fields when fuzzed, then fuzz/frames.h operations. */
#include <float.h>
#include "frames.h"

typedef struct {
    vsr_node n;
    unsigned long records;
    vsr_node_output last;
    bool have_last;
} node_ctx;

static double qn(vsr_quat q) { return sqrt((double)q.w * q.w + (double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z); }
static int qfin(vsr_quat q) { return isfinite(q.w) && isfinite(q.x) && isfinite(q.y) && isfinite(q.z); }
static int vfin(vsr_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

/* Totals over the run, printed at exit. */
static unsigned long t_inputs, t_records, t_recovered, t_forged, t_cfg, t_period;
static vsr_node_health t_h;
static void report(void)
{
    fprintf(stderr, "node: %lu sequences, %lu records; recovery checked %lu (skipped: forged %lu, fuzzed config %lu, "
            "learned period off %lu); samples in %u ok %u lost %u dup %u backwards %u invalid %u; gaps bridged %u long %u; "
            "stale %u resyncs %u wraps %u att_rejected %u numeric_faults %u period_changes %u\n", t_inputs, t_records, t_recovered,
            t_forged, t_cfg, t_period, t_h.samples_in, t_h.samples_ok, t_h.samples_lost, t_h.dup_samples,
            t_h.time_backwards, t_h.samples_invalid, t_h.gaps_bridged, t_h.gaps_long, t_h.stale_events, t_h.resyncs,
            t_h.time_wraps, t_h.att_rejected, t_h.numeric_faults, t_h.period_changes);
}

static void check_node(node_ctx *c)
{
    const vsr_node_health *h = vsr_node_get_health(&c->n);
    const vsr_can_asm_stats *st = &h->can;
    FZ_CHECK(st->frames_rx == st->frames_used + vsr_can_asm_rejected(st) + st->frames_pending,
             "frame accounting: rx %u used %u rejected %u pending %u", st->frames_rx, st->frames_used,
             vsr_can_asm_rejected(st), st->frames_pending);
    FZ_CHECK(st->samples_ok == h->samples_in + vsr_can_asm_ready(&c->n.can),
             "sample accounting: assembler %u, node in %u, queued %zu", st->samples_ok, h->samples_in, vsr_can_asm_ready(&c->n.can));
    FZ_CHECK(h->samples_in == h->samples_ok + h->dup_samples + h->time_backwards + h->samples_invalid,
             "node accounting: in %u != ok %u + dup %u + back %u + invalid %u", h->samples_in, h->samples_ok,
             h->dup_samples, h->time_backwards, h->samples_invalid);
    FZ_CHECK(h->numeric_faults == 0, "numeric fault (non-finite attitude caught): %u", h->numeric_faults);
    FZ_CHECK(h->status <= VSR_NODE_INVALID && vsr_node_get_status(&c->n) == (vsr_node_status)h->status, "status %u", h->status);
    vsr_quat q = vsr_node_attitude(&c->n);
    FZ_CHECK(qfin(q) && fabs(qn(q) - 1.0) <= 1e-5, "vsr_node_attitude (%a, %a, %a, %a), |q| - 1 = %g", (double)q.w,
             (double)q.x, (double)q.y, (double)q.z, qn(q) - 1.0);
    FZ_CHECK(vsr_node_outputs_ready(&c->n) <= VSR_NODE_QUEUE, "output queue over its size");
}

static void check_record(node_ctx *c, const vsr_node_output *o)
{
    FZ_CHECK(qfin(o->q_nb) && fabs(qn(o->q_nb) - 1.0) <= 1e-5, "record q_nb (%a, %a, %a, %a) not unit", (double)o->q_nb.w,
             (double)o->q_nb.x, (double)o->q_nb.y, (double)o->q_nb.z);
    FZ_CHECK(vfin(o->rate_b) && isfinite(o->dt_s) && o->dt_s >= 0.0f, "record rate/dt not finite");
    FZ_CHECK(o->status <= VSR_NODE_INVALID, "record status %u", o->status);
    FZ_CHECK(vfin(o->sample.gyro_b) && vfin(o->sample.dtheta_b) && vfin(o->mag_b), "record sample not finite");
    FZ_CHECK(vsr_node_status_name((vsr_node_status)o->status)[0] != '?', "status name");
    c->records++;
    c->last = *o;
    c->have_last = true;
}

static void drain(node_ctx *c, size_t made, uint32_t over0, size_t ready0)
{
    size_t ready = vsr_node_outputs_ready(&c->n);
    uint32_t over = vsr_node_get_health(&c->n)->output_overruns - over0;
    FZ_CHECK(made == ready + over - ready0, "returned %zu new records; queue %zu -> %zu, overruns +%u", made, ready0, ready, over);
    if (made) {
        const vsr_node_output *l = vsr_node_latest(&c->n);
        FZ_CHECK(l != NULL && qfin(l->q_nb), "latest record");
    }
    vsr_node_output o;
    if ((made & 1u) || ready == VSR_NODE_QUEUE)
        while (vsr_node_pop_output(&c->n, &o)) check_record(c, &o);
}

static void sink(void *ctx, const vsr_can_frame *f, uint64_t rx)
{
    node_ctx *c = (node_ctx *)ctx;
    size_t ready0 = vsr_node_outputs_ready(&c->n);
    uint32_t over0 = vsr_node_get_health(&c->n)->output_overruns;
    size_t made = vsr_node_push_frame(&c->n, f, rx);
    drain(c, made, over0, ready0);
    check_node(c);
}

static void poll_cb(void *ctx, uint64_t now)
{
    node_ctx *c = (node_ctx *)ctx;
    size_t ready0 = vsr_node_outputs_ready(&c->n);
    uint32_t over0 = vsr_node_get_health(&c->n)->output_overruns;
    size_t made = vsr_node_poll(&c->n, now);
    drain(c, made, over0, ready0);
    check_node(c);
}

/* The clean stream of the recovery check: constant wire values, nominal period. */
static vsr_quat clean_sample(fb_bus *b, node_ctx *c, vsr_vec3 *rate)
{
    vsr_imu_sample s = vsr_imu_sample_default(b->kind);
    b->t_us += FB_PERIOD_US;
    b->seq++;
    b->counter = vsr_can_counter_next(b->kind, b->counter);
    s.time_us = b->t_us; s.seq = b->seq; s.counter = b->counter;
    s.gyro_b = vsr_vec3_make(900.0f * VSR_CAN_GYRO_LSB, -1200.0f * VSR_CAN_GYRO_LSB, 300.0f * VSR_CAN_GYRO_LSB);
    s.dtheta_b = vsr_vec3_make(600000.0f * VSR_CAN_DTHETA_LSB, -800000.0f * VSR_CAN_DTHETA_LSB, 0.0f);
    s.accel_b = vsr_vec3_make(0.0f, 0.0f, -9.80665f);
    s.dvel_b = vsr_vec3_make(0.0f, 0.0f, -9.80665e-3f);
    vsr_can_frame fr[VSR_CAN_CLASSIC_MAX_FRAMES];
    size_t nf = b->kind == VSR_IMU_DELTA ? (vsr_can_encode_fd(&b->ids, &s, fr), 1u) : vsr_can_encode_classic(&b->ids, &s, fr);
    for (size_t i = 0; i < nf; i++) fb_send_as(b, &fr[i], true);
    b->rx += FB_PERIOD_US - nf;
    vsr_can_msg m;
    if (b->kind == VSR_IMU_DELTA) { (void)vsr_can_decode(&b->ids, &fr[0], &m); *rate = m.fd.dtheta_b; }
    else { (void)vsr_can_decode(&b->ids, &fr[1], &m); *rate = m.v; }   /* the decoded values */
    return vsr_node_attitude(&c->n);
}

/* q (x) Q(phi) in double. */
static void qmul_rotvec(const double q[4], const double phi[3], double out[4])
{
    double n = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
    double c = cos(0.5 * n), f = n > 0.0 ? sin(0.5 * n) / n : 0.5;
    double r[4] = { c, f * phi[0], f * phi[1], f * phi[2] };
    out[0] = q[0] * r[0] - q[1] * r[1] - q[2] * r[2] - q[3] * r[3];
    out[1] = q[0] * r[1] + q[1] * r[0] + q[2] * r[3] - q[3] * r[2];
    out[2] = q[0] * r[2] + q[2] * r[0] + q[3] * r[1] - q[1] * r[3];
    out[3] = q[0] * r[3] + q[3] * r[0] + q[1] * r[2] - q[2] * r[1];
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int registered;
    if (!registered) { registered = 1; atexit(report); }
    fz_in in = fz_make(data, size);
    uint8_t head = fz_u8(&in), opt = fz_u8(&in);
    vsr_imu_kind kind = (head & 1u) ? VSR_IMU_DELTA : VSR_IMU_RATE;
    vsr_node_config cfg = vsr_node_config_default(kind);
    cfg.method = (vsr_att_method)((head >> 1) % 5u);
    cfg.recon = (head & 0x10u) ? VSR_ATT_RECON_TRAPEZOID : VSR_ATT_RECON_CUBIC;
    bool fixed_period = (head & 0x20u) != 0;
    if (fixed_period) cfg.period_us = FB_PERIOD_US;
    bool cfg_fuzzed = (head & 0xC0u) == 0xC0u;
    if (cfg_fuzzed) {   /* any values; invalid ones make init fall back to the defaults */
        cfg.q0_nb = vsr_quat_make(fz_float(&in), fz_float(&in), fz_float(&in), fz_float(&in));
        cfg.period_us = fz_u16(&in);
        cfg.bridge_max = fz_u16(&in);
        cfg.healthy_n = fz_u16(&in);
        cfg.resync_n = fz_u16(&in);
        cfg.max_gap_us = fz_u32(&in);
        cfg.stale_us = fz_u32(&in);
        cfg.can.timeout_us = fz_u16(&in);
        cfg.can.max_hold = fz_u8(&in);
    } else if (head & 0x40u) {
        cfg.q0_nb = vsr_quat_from_axis_angle(vsr_vec3_make(1.0f, 1.0f, 0.0f), 2.0f);
    }
    node_ctx *c = (node_ctx *)calloc(1, sizeof *c);   /* on the heap: ASan sees its bounds */
    if (!c) abort();
    (void)vsr_node_init(&c->n, &cfg);
    kind = c->n.cfg.can.kind;
    check_node(c);

    fb_bus b;
    fb_init(&b, kind, sink, poll_cb, c);
    b.ids = c->n.cfg.can.ids;
    if (opt & 1u) b.t_us = 0x100000000ull - 30000u;   /* 30 ms before the u32 us wrap */
    for (int k = 0; k < 3000 && fb_step(&b, &in); k++) {}

    /* Recovery: silence, then the clean stream. The silence starts from the
     * latest host time the node has seen (the program may have turned the
     * clock back) and after a poll past the assembler's timeout, which gives
     * up what it held and releases completed samples held behind it: a
     * sample released by a poll counts as received at the poll (node.h), so
     * without it the silence would end at the recovery's own poll and the
     * node would rightly take the stream's old samples for late copies (F10). */
    uint64_t t0 = (b.rx > b.rx_max ? b.rx : b.rx_max) + (uint64_t)c->n.cfg.can.timeout_us + 1u;
    poll_cb(c, t0);
    b.rx = t0 + 200000u;
    poll_cb(c, b.rx);
    const vsr_node_config *nc = &c->n.cfg;
    unsigned n_settle = (unsigned)nc->resync_n + (unsigned)nc->healthy_n + 40u;
    if (n_settle > 400u) n_settle = 400u;
    vsr_vec3 rate = vsr_vec3_make(0.0f, 0.0f, 0.0f);
    for (unsigned i = 0; i < n_settle; i++) (void)clean_sample(&b, c, &rate);
    bool forged = b.forged || b.odd_period;
    uint32_t per = vsr_node_get_health(&c->n)->period_us;
    /* within a factor of 2 of the stream's: a learned period off by more is
     * learned again from the clean samples (node.h), and within it the
     * stream's intervals are no gaps */
    bool period_ok = per / 2u < FB_PERIOD_US && FB_PERIOD_US / 2u < per;
    if (forged) t_forged++;
    else if (cfg_fuzzed) t_cfg++;
    else if (!period_ok) t_period++;
    else {
        FZ_CHECK(vsr_node_get_status(&c->n) == VSR_NODE_VALID,
                 "not VALID after %u clean samples (status %s, period %u us, kind %d method %d)", n_settle,
                 vsr_node_status_name(vsr_node_get_status(&c->n)), per, (int)kind, (int)nc->method);
        /* The attitude follows the stream: 20 more samples at the constant rate. */
        vsr_quat q0 = vsr_node_attitude(&c->n);
        for (unsigned i = 0; i < 20u; i++) {
            (void)clean_sample(&b, c, &rate);
            if (getenv("FUZZ_TRACE")) {
                const vsr_node_output *l = vsr_node_latest(&c->n);
                vsr_quat qq = vsr_node_attitude(&c->n);
                fprintf(stderr, "clean %u: seq %u t %llu dt %g status %u integrated %d bridged %u q (%.9f %.9f %.9f %.9f) rate (%g %g %g)\n", i,
                        l->seq, (unsigned long long)l->sample_time_us, (double)l->dt_s, l->status, l->integrated, l->bridged,
                        (double)qq.w, (double)qq.x, (double)qq.y, (double)qq.z, (double)rate.x, (double)rate.y, (double)rate.z);
            }
        }
        vsr_quat q1 = vsr_node_attitude(&c->n);
        double k = kind == VSR_IMU_DELTA ? 20.0 : 20.0 * FB_PERIOD_US * 1e-6;   /* FD: 20 increments; classic: rate x 20 ms */
        double phi[3] = { k * rate.x, k * rate.y, k * rate.z };
        double a[4] = { q0.w, q0.x, q0.y, q0.z }, want[4];
        qmul_rotvec(a, phi, want);
        /* angle of conj(want) (x) q1, by atan2 (acos of a dot product would read
         * the float norm error of q1 as an angle) */
        double rw = want[0] * q1.w + want[1] * q1.x + want[2] * q1.y + want[3] * q1.z;
        double rx = want[0] * q1.x - want[1] * q1.w - want[2] * q1.z + want[3] * q1.y;
        double ry = want[0] * q1.y - want[2] * q1.w - want[3] * q1.x + want[1] * q1.z;
        double rz = want[0] * q1.z - want[3] * q1.w - want[1] * q1.y + want[2] * q1.x;
        double err = 2.0 * atan2(sqrt(rx * rx + ry * ry + rz * rz), fabs(rw));
        FZ_CHECK(err <= 2e-5, "after recovery the attitude is off the stream by %g rad (kind %d method %d)", err,
                 (int)kind, (int)nc->method);
        FZ_CHECK(vsr_node_get_status(&c->n) == VSR_NODE_VALID, "left VALID on a clean stream");
        t_recovered++;
    }
    poll_cb(c, b.rx + 1000000u);
    const vsr_node_health *h = vsr_node_get_health(&c->n);
    t_h.samples_in += h->samples_in; t_h.samples_ok += h->samples_ok; t_h.samples_lost += h->samples_lost;
    t_h.dup_samples += h->dup_samples; t_h.time_backwards += h->time_backwards; t_h.samples_invalid += h->samples_invalid;
    t_h.gaps_bridged += h->gaps_bridged; t_h.gaps_long += h->gaps_long; t_h.stale_events += h->stale_events;
    t_h.resyncs += h->resyncs; t_h.time_wraps += h->time_wraps; t_h.att_rejected += h->att_rejected;
    t_h.numeric_faults += h->numeric_faults; t_h.period_changes += h->period_changes;
    t_inputs++;
    t_records += c->records;
    free(c);
    return 0;
}
