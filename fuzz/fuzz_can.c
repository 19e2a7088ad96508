/* fuzz_can: the frame decoder and the sample assembler (can_imu.h) fed
 * arbitrary frame sequences (fuzz/frames.h: a coherent IMU stream mixed with
 * hostile traffic). Checked on every frame:
 *  - the decoder reads nothing beyond data[min(len, 64) - 1] (ASan-poisoned);
 *  - vsr_can_asm_push reports the decoder's verdict (the decoder's checks run
 *    first), E_FORMAT for a valid frame of the other encoding, and OK or
 *    E_DUPLICATE otherwise;
 *  - the reported class's counter rises by exactly one, and no other
 *    frame-level reject counter moves (incomplete_frames may: timeouts);
 *  - the accounting identity of can_imu.h holds after every call:
 *      frames_rx == frames_used + vsr_can_asm_rejected() + frames_pending;
 *  - every sample popped is of the configured encoding, has a legal counter,
 *    flags and valid bits, and finite vectors;
 *  - the encoders: a finite in-range value comes back within half an LSB;
 *    NaN encodes as 0 with the valid bit cleared, out-of-range saturates
 *    with the clip bit set (can_imu.h "Quantisation").
 * Input: a kind byte, an option byte (bit 0: start 30 ms before the u32 us
 * wrap), encoder-check values, then fuzz/frames.h operations. */
#include <float.h>
#include "frames.h"

typedef struct {
    vsr_can_asm a;
    vsr_imu_kind kind;
    vsr_can_ids ids;
} can_ctx;

static uint32_t class_count(const vsr_can_asm_stats *st, vsr_can_result r)
{
    switch (r) {
    case VSR_CAN_E_ERRFRAME:   return st->err_frames;
    case VSR_CAN_E_RTR:        return st->rtr_frames;
    case VSR_CAN_E_UNKNOWN_ID: return st->unknown_id;
    case VSR_CAN_E_FORMAT:     return st->wrong_format;
    case VSR_CAN_E_LENGTH:     return st->bad_len;
    case VSR_CAN_E_CRC:        return st->bad_crc;
    case VSR_CAN_E_COUNTER:    return st->bad_counter;
    case VSR_CAN_E_DUPLICATE:  return st->duplicates;
    default:                   return 0;
    }
}

static void check_identity(const vsr_can_asm *a)
{
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(a);
    FZ_CHECK(st->frames_rx == st->frames_used + vsr_can_asm_rejected(st) + st->frames_pending,
             "accounting: rx %u != used %u + rejected %u + pending %u", st->frames_rx, st->frames_used,
             vsr_can_asm_rejected(st), st->frames_pending);
    FZ_CHECK(vsr_can_asm_ready(a) <= VSR_CAN_ASM_QUEUE, "queue over its size");
}

/* Totals over the run, printed at exit: evidence of what the fuzzer reached. */
static vsr_can_asm_stats g_tot;
static unsigned long g_inputs;
static void report_totals(void)
{
    const vsr_can_asm_stats *t = &g_tot;
    fprintf(stderr, "can: %lu sequences, %u frames: %u used, %u samples ok; rejects: err %u rtr %u unknown-id %u "
            "wrong-format %u bad-len %u bad-crc %u bad-counter %u duplicates %u incomplete %u; counter jumps %u, "
            "late mag %u, queue overruns %u\n", g_inputs, t->frames_rx, t->frames_used, t->samples_ok, t->err_frames,
            t->rtr_frames, t->unknown_id, t->wrong_format, t->bad_len, t->bad_crc, t->bad_counter, t->duplicates,
            t->incomplete_frames, t->counter_jumps, t->mag_late, t->queue_overruns);
}
static void add_totals(const vsr_can_asm_stats *s)
{
    uint32_t *d = (uint32_t *)&g_tot;
    const uint32_t *a = (const uint32_t *)s;
    for (size_t i = 0; i < sizeof g_tot / sizeof(uint32_t); i++) d[i] += a[i];
    g_inputs++;
}

static int vfin(vsr_vec3 v) { return isfinite(v.x) && isfinite(v.y) && isfinite(v.z); }

static void drain(can_ctx *c)
{
    vsr_imu_sample s;
    while (vsr_can_asm_pop(&c->a, &s)) {
        FZ_CHECK(s.kind == (uint8_t)c->kind, "sample of kind %u at a kind %d assembler", s.kind, (int)c->kind);
        if (c->kind == VSR_IMU_RATE) FZ_CHECK(s.counter < VSR_CAN_COUNTER_MOD, "classic counter %u", s.counter);
        FZ_CHECK((s.flags & ~VSR_IMU_F_MASK) == 0 && (s.valid & ~VSR_IMU_VALID_ALL) == 0, "flags %#x valid %#x", s.flags, s.valid);
        FZ_CHECK(vfin(s.gyro_b) && vfin(s.accel_b) && vfin(s.dtheta_b) && vfin(s.dvel_b) && vfin(s.mag_b) && isfinite(s.temp_c),
                 "non-finite value in an assembled sample");
    }
    vsr_can_mag m;
    if (vsr_can_asm_pop_mag(&c->a, &m)) FZ_CHECK(vfin(m.mag_b), "non-finite late MAG");
}

static void sink(void *ctx, const vsr_can_frame *f, uint64_t rx)
{
    can_ctx *c = (can_ctx *)ctx;
    vsr_can_asm_stats before = *vsr_can_asm_stats_get(&c->a);
    vsr_can_msg m;
    vsr_can_result d = vsr_can_decode(&c->ids, f, &m);
    FZ_CHECK(vsr_can_result_name(d) != NULL && vsr_can_result_name(d)[0] != '?', "unnamed result %d", (int)d);
    vsr_can_result r = vsr_can_asm_push(&c->a, f, rx);
    const vsr_can_asm_stats *after = vsr_can_asm_stats_get(&c->a);

    if (d != VSR_CAN_OK) FZ_CHECK(r == d, "push says %s, decoder %s", vsr_can_result_name(r), vsr_can_result_name(d));
    else if ((m.type == VSR_CAN_MSG_FD) != (c->kind == VSR_IMU_DELTA))
        FZ_CHECK(r == VSR_CAN_E_FORMAT, "a valid frame of the other encoding: push says %s", vsr_can_result_name(r));
    else FZ_CHECK(r == VSR_CAN_OK || r == VSR_CAN_E_DUPLICATE, "a valid frame: push says %s", vsr_can_result_name(r));

    FZ_CHECK(after->frames_rx == before.frames_rx + 1u, "frames_rx did not count the frame");
    for (int k = VSR_CAN_E_ERRFRAME; k <= VSR_CAN_E_DUPLICATE; k++) {
        uint32_t d0 = class_count(&before, (vsr_can_result)k), d1 = class_count(after, (vsr_can_result)k);
        uint32_t want = d0 + (k == (int)r ? 1u : 0u);
        FZ_CHECK(d1 == want, "frame %s: counter %s went %u -> %u", vsr_can_result_name(r), vsr_can_result_name((vsr_can_result)k), d0, d1);
    }
    check_identity(&c->a);
    if (f->id & 1u) drain(c);   /* leave samples queued sometimes: queue overruns happen too */
    check_identity(&c->a);
}

static void poll_cb(void *ctx, uint64_t now)
{
    can_ctx *c = (can_ctx *)ctx;
    (void)vsr_can_asm_poll(&c->a, now);
    check_identity(&c->a);
    drain(c);
}

/* ---- encoder round trip ------------------------------------------------------ */

/* Decoded value v of the float x sent with LSB lsb and saturation at max_raw. */
static void check_quant(float x, float v, double lsb, double max_raw, bool clip, bool valid, const char *what)
{
    if (isnan(x)) { FZ_CHECK(v == 0.0f && !valid, "%s: NaN sent, got %a valid %d", what, (double)v, valid); return; }
    double want = (double)x / lsb, margin = 1.0 + 1e-6 * max_raw;   /* x * (1/LSB) rounds in float */
    if (fabs(want) > max_raw - margin && fabs(want) < max_raw + margin) return;   /* at the edge: either */
    if (fabs(want) >= max_raw + margin) {
        FZ_CHECK(clip, "%s: %a beyond the range, clip bit not set", what, (double)x);
        FZ_CHECK(fabs(fabs((double)v) - max_raw * lsb) <= 1e-6 * max_raw * lsb, "%s: %a saturated to %a", what, (double)x, (double)v);
        return;
    }
    /* Quantisation: half an LSB, plus the float rounding of x / LSB and raw * LSB. */
    double tol = 0.5 * lsb + 4.0 * (double)FLT_EPSILON * fabs((double)x) + 1e-30;
    FZ_CHECK(fabs((double)v - (double)x) <= tol, "%s: sent %a got %a (LSB %g)", what, (double)x, (double)v, lsb);
}

static void check_encoders(fz_in *in)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
    float g[3], a0 = fz_float(in), m0 = fz_float(in);
    for (int i = 0; i < 3; i++) g[i] = fz_float(in);
    s.gyro_b = vsr_vec3_make(g[0], g[1], g[2]);
    s.accel_b = vsr_vec3_make(a0, 0.0f, 0.0f);
    s.mag_b = vsr_vec3_make(m0, 0.0f, 0.0f);
    s.has_mag = true;
    s.counter = fz_u8(in);
    s.seq = fz_u32(in);
    s.time_us = fz_u64(in);
    vsr_can_frame fr[VSR_CAN_CLASSIC_MAX_FRAMES];
    size_t n = vsr_can_encode_classic(&ids, &s, fr);
    FZ_CHECK(n == 4, "classic with mag: %zu frames", n);
    vsr_can_msg m[4];
    for (size_t i = 0; i < n; i++) FZ_CHECK(vsr_can_decode(&ids, &fr[i], &m[i]) == VSR_CAN_OK, "encoded frame %zu does not decode", i);
    FZ_CHECK(m[0].time_us == (uint32_t)s.time_us && m[0].seq == (uint16_t)s.seq && m[0].counter == s.counter % 15u, "TIME fields");
    const double glsb = (double)VSR_CAN_GYRO_LSB;
    check_quant(g[0], m[1].v.x, glsb, 32767.0, m[1].clip & 1u, m[1].valid, "gyro x");
    check_quant(g[1], m[1].v.y, glsb, 32767.0, m[1].clip & 2u, m[1].valid, "gyro y");
    check_quant(g[2], m[1].v.z, glsb, 32767.0, m[1].clip & 4u, m[1].valid, "gyro z");
    check_quant(a0, m[2].v.x, (double)VSR_CAN_ACCEL_LSB, 32767.0, m[2].clip & 1u, m[2].valid, "accel x");
    check_quant(m0, m[3].v.x, (double)VSR_CAN_MAG_LSB, 32767.0, m[3].clip & 1u, m[3].valid, "mag x");
    bool any_nan = isnan(g[0]) || isnan(g[1]) || isnan(g[2]);
    FZ_CHECK(m[1].valid == !any_nan, "gyro valid %d with NaN %d", m[1].valid, any_nan);

    vsr_imu_sample d = vsr_imu_sample_default(VSR_IMU_DELTA);
    d.dtheta_b = s.gyro_b;
    d.dvel_b = s.accel_b;
    d.counter = s.counter; d.seq = s.seq; d.time_us = s.time_us;
    vsr_can_frame ff;
    vsr_can_encode_fd(&ids, &d, &ff);
    vsr_can_msg mf;
    FZ_CHECK(vsr_can_decode(&ids, &ff, &mf) == VSR_CAN_OK, "encoded FD frame does not decode");
    FZ_CHECK(mf.fd.time_us == d.time_us && mf.fd.seq == d.seq && mf.fd.counter == d.counter, "FD header fields");
    bool vt = (mf.fd.valid & VSR_IMU_VALID_GYRO) != 0, ct = (mf.fd.clip & VSR_IMU_CLIP_GYRO) != 0;
    check_quant(g[0], mf.fd.dtheta_b.x, (double)VSR_CAN_DTHETA_LSB, 2147483647.0, ct, vt, "dtheta x");
    check_quant(g[2], mf.fd.dtheta_b.z, (double)VSR_CAN_DTHETA_LSB, 2147483647.0, ct, vt, "dtheta z");
    FZ_CHECK(vt == !any_nan, "dtheta valid %d with NaN %d", vt, any_nan);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_in in = fz_make(data, size);
    uint8_t head = fz_u8(&in), opt = fz_u8(&in);
    check_encoders(&in);

    can_ctx c;
    c.kind = (head & 1u) ? VSR_IMU_DELTA : VSR_IMU_RATE;
    vsr_can_asm_config cfg = vsr_can_asm_config_default(c.kind);
    if (head & 2u) {   /* other identifiers, timeout and hold (any values: invalid ones fall back) */
        cfg.ids.classic_base = fz_u16(&in);
        cfg.ids.fd_id = fz_u16(&in);
        cfg.timeout_us = fz_u32(&in);
        cfg.max_hold = fz_u8(&in);
    }
    bool ok = vsr_can_asm_init(&c.a, &cfg);
    bool cfg_ok = vsr_can_ids_ok(&cfg.ids) && cfg.timeout_us > 0u && cfg.max_hold < VSR_CAN_ASM_SLOTS;
    FZ_CHECK(ok == cfg_ok, "init %d for ids %#x/%#x timeout %u hold %u", ok, cfg.ids.classic_base, cfg.ids.fd_id,
             cfg.timeout_us, cfg.max_hold);
    c.ids = c.a.cfg.ids;
    c.kind = c.a.cfg.kind;
    check_identity(&c.a);

    fb_bus b;
    fb_init(&b, c.kind, sink, poll_cb, &c);
    b.ids = c.ids;
    if (opt & 1u) b.t_us = 0x100000000ull - 30000u;   /* 30 ms before the u32 us wrap */
    for (int k = 0; k < 4000 && fb_step(&b, &in); k++) {}
    poll_cb(&c, b.rx + 10000000u);
    static int registered;
    if (!registered) { registered = 1; atexit(report_totals); }
    add_totals(vsr_can_asm_stats_get(&c.a));
    return 0;
}
