/* The node logic (node.h): assembled samples -> time checks -> vsr_att ->
 * output records and health counters. All time arithmetic is unsigned and
 * wrap-aware; a rejected sample never touches the attitude. */
#include <math.h>
#include "versor/node.h"
#include "versor/quat.h"
#include "versor/vec3.h"
#include "exact.h"


vsr_node_config vsr_node_config_default(vsr_imu_kind kind)
{
    vsr_node_config c;
    c.can = vsr_can_asm_config_default(kind);
    c.method = VSR_ATT_CONING2;
    c.recon = VSR_ATT_RECON_CUBIC;
    c.q0_nb = vsr_quat_identity();
    c.period_us = 0;
    c.bridge_max = 5;
    c.healthy_n = 20;
    c.resync_n = 5;
    c.max_gap_us = 0;   /* automatic */
    c.stale_us = 0;     /* automatic */
    return c;
}

const char *vsr_node_status_name(vsr_node_status s)
{
    switch (s) {
    case VSR_NODE_VALID:    return "valid";
    case VSR_NODE_DEGRADED: return "degraded";
    case VSR_NODE_INVALID:  return "invalid";
    }
    return "?";
}

static bool config_ok(const vsr_node_config *c)
{
    return c->method <= VSR_ATT_CONING3 && c->recon <= VSR_ATT_RECON_TRAPEZOID &&
           vsr_quat_is_finite(c->q0_nb) && vsr_quat_norm(c->q0_nb) > 0.0f &&
           c->healthy_n > 0 && c->bridge_max <= 255u && c->resync_n > 0 &&
           (c->max_gap_us == 0 || c->period_us <= c->max_gap_us);
}

static void att_restart(vsr_node *n, vsr_quat q)
{
    vsr_att_init_recon(&n->att, q, n->cfg.method, n->cfg.recon);
    n->dt_carry = 0.0f;
}

/* d microseconds as float seconds, with the rounding carried from one
 * interval to the next (compensated summation): 1000 us is 0.001f, 4.75e-8
 * too long, and that bias would otherwise scale every integrated angle
 * (soak finding F8). 1e-6 = 1e-6f + 2.5247573e-15. */
static float interval_s(vsr_node *n, uint64_t d)
{
    /* one vcvt below 2^32 us; beyond (gaps of 71 minutes and more) two, not
     * libgcc's u64 -> float, which is double-precision code on the M0+ and RV32 */
    float df = d <= 0xFFFFFFFFu ? (float)(uint32_t)d
                                : (float)(uint32_t)(d >> 32) * 4294967296.0f + (float)(uint32_t)d;
    float t = df * 1e-6f;
    float err = vsr_prod_err(df, 1e-6f, t) + df * 2.5247573e-15f + n->dt_carry;   /* exact d 1e-6 - t, + carry */
    float r = t + err;
    n->dt_carry = err - (r - t);
    return r;
}

bool vsr_node_init(vsr_node *n, const vsr_node_config *cfg)
{
    /* Zeroed bytewise: a zero temporary would put 2 KB on the stack at -O0. */
    for (size_t i = 0; i < sizeof *n; i++) ((unsigned char *)n)[i] = 0;
    /* An invalid cfg (its node part or its assembler part): every default of
     * its encoding (classic when the encoding itself is invalid). */
    vsr_imu_kind kind = cfg != NULL && cfg->can.kind == VSR_IMU_DELTA ? VSR_IMU_DELTA : VSR_IMU_RATE;
    vsr_node_config c = vsr_node_config_default(kind);
    bool ok = cfg == NULL || (config_ok(cfg) && vsr_can_asm_init(&n->can, &cfg->can));
    if (cfg != NULL && ok) { c = *cfg; c.q0_nb = vsr_quat_normalize(cfg->q0_nb); }
    else (void)vsr_can_asm_init(&n->can, &c.can);   /* the defaults: valid */
    n->cfg = c;
    att_restart(n, c.q0_nb);
    n->q_good = c.q0_nb;
    n->h.period_us = c.period_us;
    n->h.status = VSR_NODE_INVALID;
    n->invalid_left = c.healthy_n;
    return ok;
}

size_t vsr_node_outputs_ready(const vsr_node *n) { return n->out_count; }
const vsr_node_output *vsr_node_latest(const vsr_node *n) { return n->have_last ? &n->out[n->last_idx] : NULL; }
vsr_node_status vsr_node_get_status(const vsr_node *n) { return (vsr_node_status)n->h.status; }
vsr_quat vsr_node_attitude(const vsr_node *n) { return n->q_good; }

const vsr_node_health *vsr_node_get_health(const vsr_node *n) { return &n->h; }

bool vsr_node_pop_output(vsr_node *n, vsr_node_output *out)
{
    if (n->out_count == 0) return false;
    *out = n->out[n->out_head];
    n->out_head = (uint8_t)((n->out_head + 1u) % VSR_NODE_QUEUE);
    n->out_count--;
    return true;
}

bool vsr_node_set_attitude(vsr_node *n, vsr_quat q_nb)
{
    if (!vsr_quat_is_finite(q_nb) || !(vsr_quat_norm(q_nb) > 0.0f)) return false;
    vsr_quat q = vsr_quat_normalize(q_nb);
    att_restart(n, q);
    n->q_good = q;
    return true;
}

/* ---- status ----------------------------------------------------------- */

static void set_status(vsr_node *n, vsr_node_status s)
{
    if (s == VSR_NODE_INVALID && n->h.status != VSR_NODE_INVALID) n->h.invalid_periods++;
    n->h.status = (uint8_t)s;
}

static void mark_invalid(vsr_node *n)
{
    n->invalid_left = n->cfg.healthy_n;
    set_status(n, VSR_NODE_INVALID);
}

static void mark_degraded(vsr_node *n) { n->degraded_left = n->cfg.healthy_n; }

/* After a sample: a healthy one counts down INVALID first, then DEGRADED. */
static void settle_status(vsr_node *n, bool healthy)
{
    if (healthy) {
        if (n->invalid_left > 0) n->invalid_left--;
        else if (n->degraded_left > 0) n->degraded_left--;
    }
    if (n->invalid_left > 0) set_status(n, VSR_NODE_INVALID);
    else if (n->degraded_left > 0 || !healthy) set_status(n, VSR_NODE_DEGRADED);
    else set_status(n, VSR_NODE_VALID);
}

/* The thresholds in use: configured, or derived from the period (node.h). */
static uint64_t max_gap_us(const vsr_node *n)
{
    if (n->cfg.max_gap_us != 0) return n->cfg.max_gap_us;
    return n->h.period_us != 0 ? UINT64_MAX : 100000u;
}

static uint64_t stale_us(const vsr_node *n)
{
    if (n->cfg.stale_us != 0) return n->cfg.stale_us;
    uint64_t s = 4u * ((uint64_t)n->cfg.bridge_max + 1u) * n->h.period_us;
    return s > 50000u ? s : 50000u;
}

/* Largest spacing between two samples of one resync candidate run. */
static uint64_t resync_gap_us(const vsr_node *n)
{
    if (n->cfg.max_gap_us != 0) return n->cfg.max_gap_us;
    if (n->h.period_us == 0) return 100000u;
    return ((uint64_t)n->cfg.bridge_max + 2u) * n->h.period_us;
}

/* Whole periods per in interval d, rounded: 1 when d agrees with per
 * (32-bit when it fits, always for classic: one udiv, not __aeabi_uldivmod). */
static uint64_t periods_in(uint64_t d, uint32_t per)
{
    if (d < 0x80000000u) return (uint32_t)(d + per / 2u) / per;
    return d <= UINT64_MAX - per / 2u ? (d + per / 2u) / per : d / per;   /* FD time near 2^64: no wrap */
}

/* True when interval d is off period per by a factor of 2 or more. */
static bool rate_changed(uint64_t d, uint32_t per)
{
    return d / 2u >= per || d <= per / 2u;
}

/* One more learning interval, kept sorted (insertion); the eighth sets the
 * period to the mean of the middle two, rounded (>= 1: every d >= 1, so
 * learning ends there). Relearning (a period known), the eighth sets it only
 * when all eight agree with that mean (a sensor whose rate changed; not a
 * mix of stretched and shortened intervals), and counts the change; either
 * way the next disagreeing interval starts a new eight. */
static void learn_period(vsr_node *n, uint32_t d)
{
    unsigned i = n->learn_n++;
    for (; i > 0 && n->learn[i - 1] > d; i--) n->learn[i] = n->learn[i - 1];
    n->learn[i] = d;
    if (n->learn_n == VSR_NODE_LEARN_N) {
        uint64_t mid = (uint64_t)n->learn[VSR_NODE_LEARN_N / 2u - 1u] + n->learn[VSR_NODE_LEARN_N / 2u];
        uint32_t m = (uint32_t)((mid + 1u) / 2u);
        n->learn_n = 0;
        if (n->h.period_us == 0) {
            n->h.period_us = m;
        } else if (periods_in(n->learn[0], m) == 1u && periods_in(n->learn[VSR_NODE_LEARN_N - 1u], m) == 1u) {
            n->h.period_us = m;
            n->h.period_changes++;
        }
    }
}

/* A clean interval d (consecutive seqs, nothing in between) with the
 * period learned, not configured: while it is unknown (per 0) every one up
 * to 2^32 - 1 us is learned from, long gaps included (a sensor slower than
 * 10 Hz has nothing else); once learned, one off by a factor of 2 or more
 * is relearning evidence (a rate change below that is not: its intervals
 * are no gaps, though losses are still counted against the old period,
 * node.h), and any other starts the count over. Jitter of up to +-33 %
 * about the true period never relearns: the learned median is then above
 * 2/3 of it. Out of line: the caller's test keeps the steady stream off
 * this path. */
VSR_NOINLINE static void learn_interval(vsr_node *n, uint64_t d, uint32_t per)
{
    if (per == 0) { if (d <= 0xFFFFFFFFu) learn_period(n, (uint32_t)d); }
    else if (d > 0xFFFFFFFFu || !rate_changed(d, per)) n->learn_n = 0;
    else learn_period(n, (uint32_t)d);
}

static void check_stale(vsr_node *n, uint64_t now)
{
    if (!n->have_prev || n->stale) return;
    if (now > n->rx_last && now - n->rx_last > stale_us(n)) {
        n->stale = true;
        n->h.stale_events++;
        mark_invalid(n);
    }
}

/* ---- time ------------------------------------------------------------- */

/* Forward distance from wire time a to b: classic u32 (b after a when
 * 0 < b - a < 2^31 mod 2^32), FD u64. Returns false when b is not after a. */
static bool time_after(bool classic, uint64_t a, uint64_t b, uint64_t *d)
{
    if (classic) {
        uint32_t x = (uint32_t)((b - a) & 0xFFFFFFFFu);
        *d = x;
        return x != 0u && x < 0x80000000u;
    }
    *d = b - a;
    return b > a;
}

/* ---- one sample ------------------------------------------------------- */

static void emit_record(vsr_node *n, const vsr_imu_sample *s, uint64_t done_rx, uint64_t t, uint32_t seq,
                        float dt_s, uint16_t bridged, bool integrated)
{
    if (n->out_count == VSR_NODE_QUEUE) {
        n->out_head = (uint8_t)((n->out_head + 1u) % VSR_NODE_QUEUE);
        n->out_count--;
        n->h.output_overruns++;
    }
    unsigned slot = (n->out_head + n->out_count) % VSR_NODE_QUEUE;
    vsr_node_output *o = &n->out[slot];   /* filled in place */
    o->q_nb = n->q_good;
    o->rate_b = n->rate_last;
    o->status = n->h.status;
    o->seq = seq;
    o->sample_time_us = t;
    o->rx_time_us = done_rx;
    o->dt_s = dt_s;
    o->bridged = bridged;
    o->integrated = integrated;
    o->sample = *s;
    o->has_mag = n->has_mag;
    o->mag_b = n->mag_b;
    o->mag_seq = n->mag_seq;
    n->out_count++;
    n->last_idx = (uint8_t)slot;
    n->have_last = true;
}

static bool usable(const vsr_imu_sample *s)
{
    if ((s->flags & VSR_IMU_F_FAULT) || !(s->valid & VSR_IMU_VALID_GYRO)) return false;
    vsr_vec3 w = s->kind == VSR_IMU_DELTA ? s->dtheta_b : s->gyro_b;
    return vsr_vec3_is_finite(w);    /* cannot fail from int16/int32 wire values */
}

/* Takes the attitude from the integrator; a non-finite result (not expected:
 * att guards its inputs) restarts it from the last good attitude. */
static void take_attitude(vsr_node *n)
{
    vsr_quat q = vsr_att_get(&n->att);
    float n2 = vsr_quat_dot(q, q);   /* |q| within 1e-3 of 1 (false for NaN and Inf) */
    if (!(n2 > 0.998001f && n2 < 1.002001f)) {
        n->h.numeric_faults++;
        att_restart(n, n->q_good);
        mark_invalid(n);
        return;
    }
    n->q_good = q;
}

/* The unwrapped seq of wire seq raw: classic u16 extended by its signed
 * distance from the newest seq counted (seq_top); FD as is. */
static uint32_t seq_unwrap(const vsr_node *n, bool classic, uint32_t raw)
{
    if (!n->have_top || !classic) return raw;
    uint16_t d = (uint16_t)((raw - n->seq_top) & 0xFFFFu);
    return (d & 0x8000u) ? n->seq_top - (uint32_t)(0x10000u - d) : n->seq_top + d;
}

/* The unwrapped time of wire time raw (classic: signed 32-bit distance from
 * the newest sample taken or counted invalid, so that a long run of invalid
 * ones unwraps too; FD as is). Never below zero. */
static uint64_t time_unwrap(const vsr_node *n, bool classic, uint64_t raw)
{
    if (!n->have_prev || !classic) return raw;
    uint32_t d = (uint32_t)((raw - n->front_raw) & 0xFFFFFFFFu);
    if (!(d & 0x80000000u)) return n->front_t + d;
    uint32_t back = (uint32_t)(0u - d);
    return n->front_t >= back ? n->front_t - back : raw;
}

/* True when wire seq distance sd (mod 2^16 classic, 2^32 FD) is ahead. */
static bool seq_ahead(bool classic, uint32_t sd)
{
    return sd != 0u && sd < (classic ? 0x8000u : 0x80000000u);
}

/* No sample in time order (taken, or counted invalid) for stale_us of host
 * time: the timeline has gone quiet (a host clock that went back restarts
 * the wait). */
static bool timeline_quiet(vsr_node *n, uint64_t rx)
{
    if (rx < n->rx_ok) n->rx_ok = rx;
    return rx - n->rx_ok > stale_us(n);
}

/* ---- the books (node.h): every seq up to seq_top is counted once ------ */

static void add_lost(vsr_node *n, uint64_t k)
{
    uint64_t t = (uint64_t)n->h.samples_lost + k;
    n->h.samples_lost = (uint32_t)(t > 0xFFFFFFFFu ? 0xFFFFFFFFu : t);
}

/* True when unwrapped seq q is not counted yet (ahead of seq_top). */
static bool books_ahead(const vsr_node *n, uint32_t q)
{
    uint32_t a = q - n->seq_top;
    return !n->have_top || (a != 0u && a < 0x80000000u);
}

/* Counts q, ahead of seq_top, in the caller's class: the seqs between never
 * arrived (so far) and are lost. */
static void books_take(vsr_node *n, uint32_t q)
{
    if (n->have_top) add_lost(n, (uint64_t)(q - n->seq_top) - 1u);
    n->seq_top = q;
    n->have_top = true;
}

/* A sample after the newest one (taken or counted invalid) whose u32 time
 * is below that one's has passed a classic wrap: counted as it passes. */
static void count_wrap(vsr_node *n, bool classic, uint64_t raw)
{
    if (classic && n->have_prev && (uint32_t)(raw & 0xFFFFFFFFu) < (uint32_t)(n->front_raw & 0xFFFFFFFFu)) n->h.time_wraps++;
}

/* The newest sample taken or counted invalid: later ones must be after it. */
static void set_front(vsr_node *n, const vsr_imu_sample *s, uint64_t t)
{
    n->front_raw = s->time_us;
    n->front_t = t;
    n->front_seq = s->seq;
}

/* A sample the timeline used (taken, or counted invalid in time order): the
 * input is live. Repeats, late copies and replays are not: a replay flood, or
 * a sensor restarted on an old timeline, goes stale after stale_us. */
static void live(vsr_node *n, uint64_t rx)
{
    n->rx_last = rx;
    n->rx_ok = rx;   /* the timeline is not quiet: old samples do not resync */
    n->stale = false;
}

/* What a sample in time order (taken, or counted invalid) brings besides its
 * rate: the magnetometer reading, and the clip count when it is taken.
 * Dropped samples (repeats, late copies) bring neither. */
static void latch(vsr_node *n, const vsr_imu_sample *s, bool taken)
{
    if (s->has_mag && (s->valid & VSR_IMU_VALID_MAG)) { n->has_mag = true; n->mag_b = s->mag_b; n->mag_seq = s->seq; }
    if (taken && (s->clip & VSR_IMU_CLIP_GYRO)) n->h.samples_clipped++;
}

/* Makes s (received at host time rx, unwrapped time t) the current sample of
 * the timeline, taken: its magnetometer reading and clip bits with it. */
static void advance(vsr_node *n, const vsr_imu_sample *s, uint64_t t, bool classic, uint64_t rx)
{
    live(n, rx);
    n->t_prev = t;
    n->seq_prev = seq_unwrap(n, classic, s->seq);
    n->raw_prev = s->time_us;
    n->seq_raw_prev = (uint16_t)(s->seq & 0xFFFFu);
    n->have_prev = true;
    n->cand = false;
    n->invalid_run = 0;
    set_front(n, s, n->t_prev);
    latch(n, s, true);
}

/* rx: when the node takes s (the push or poll that released it: liveness);
 * done: the rx time of the frame that completed it (the record's rx_time_us). */
static void process_sample(vsr_node *n, const vsr_imu_sample *s, uint64_t rx, uint64_t done)
{
    bool classic = n->cfg.can.kind == VSR_IMU_RATE;
    n->h.samples_in++;
    bool ok_input = usable(s);
    vsr_vec3 zero = vsr_vec3_make(0.0f, 0.0f, 0.0f);
    uint32_t q = seq_unwrap(n, classic, s->seq);
    bool ahead = books_ahead(n, q);
    /* After the newest sample taken or counted invalid? If not, it is a
     * repeat, a late or reordered one, or that newest time was bogus. */
    uint64_t df = 0;
    bool fresh = !n->have_top || time_after(classic, n->front_raw, s->time_us, &df);

    if (!ok_input) {
        /* Sensor-invalid: counted, not integrated, time not advanced (the next
         * good sample bridges over it), unless it repeats or goes back. */
        if (!fresh) {
            if (df == 0u && s->seq == n->front_seq) { n->h.dup_samples++; return; }
            n->h.time_backwards++;
            if (ahead) books_take(n, q);
            return;
        }
        n->h.samples_invalid++;
        if (ahead) books_take(n, q);
        live(n, rx);
        uint64_t t = time_unwrap(n, classic, s->time_us);
        count_wrap(n, classic, s->time_us);
        set_front(n, s, t);
        latch(n, s, false);
        /* More than bridge_max in a row: the attitude is not propagated over
         * that long (the next good sample comes after a long gap) */
        if (n->invalid_run <= n->cfg.bridge_max) n->invalid_run++;   /* stops at bridge_max + 1 */
        if (n->invalid_run > n->cfg.bridge_max) mark_invalid(n);
        else mark_degraded(n);
        settle_status(n, false);
        emit_record(n, s, done, t, q, 0.0f, 0, false);
        return;
    }
    if (!n->have_prev && fresh) {
        if (ahead) books_take(n, q);
        else n->seq_top = q;   /* seq inconsistent with the invalid ones before */
        advance(n, s, time_unwrap(n, classic, s->time_us), classic, rx);
        n->h.samples_ok++;
        n->rate_last = classic ? s->gyro_b : zero;
        settle_status(n, false);
        emit_record(n, s, done, n->t_prev, n->seq_prev, 0.0f, 0, false);
        return;
    }

    uint64_t d = 0;
    uint32_t sd = 0;
    bool after = false;
    if (n->have_prev) {
        /* Fresh (after the newest sample taken or counted invalid, itself at
         * or after the current one): after the current one, by the unwrapped
         * time, since sensor-invalid samples may have run for 2^31 us or more
         * since it. Otherwise d == 0 marks the current time again. */
        if (fresh) { after = true; d = time_unwrap(n, classic, s->time_us) - n->t_prev; }
        else (void)time_after(classic, n->raw_prev, s->time_us, &d);
        sd = (s->seq - (classic ? n->seq_raw_prev : n->seq_prev)) & (classic ? 0xFFFFu : 0xFFFFFFFFu);
    }

    if (!after) {
        if (n->have_prev && d == 0u && sd == 0u) { n->h.dup_samples++; return; }
        /* Not after the current time: rejected, unless it completes a run of
         * resync_n samples consistent among themselves (a sensor reset, or the
         * current time was a bogus jump ahead): then that run is the timeline.
         * A sample whose seq is already counted is an old sample of this
         * timeline (a late copy, a replay, a reordered one): it joins a run
         * only once the timeline has taken or counted invalid nothing for
         * stale_us (a sensor that restarts falls silent first), so late copies
         * never resync. */
        bool joins = ahead || timeline_quiet(n, rx);
        if (joins) {
            uint64_t dc = 0;
            if (n->cand && time_after(classic, n->cand_raw, s->time_us, &dc) && dc <= resync_gap_us(n)) n->cand_n++;
            else { n->cand = true; n->cand_n = 1; }
            n->cand_raw = s->time_us;
        }
        if (!joins || n->cand_n < n->cfg.resync_n) {
            n->h.time_backwards++;
            /* Its seq, if ahead, is not "lost": it arrived and was rejected. */
            if (ahead) books_take(n, q);
            return;
        }
        n->h.resyncs++;
        n->h.samples_ok++;
        if (ahead) books_take(n, q);
        else n->seq_top = q;   /* old seqs: the books restart here (have_top: a seq not ahead was counted) */
        advance(n, s, time_unwrap(n, classic, s->time_us), classic, rx);
        att_restart(n, n->q_good);
        mark_invalid(n);
        n->rate_last = classic ? s->gyro_b : zero;
        emit_record(n, s, done, n->t_prev, n->seq_prev, 0.0f, 0, false);
        return;
    }

    /* Missing samples: by seq when it is consistent, by time otherwise. The
     * books count seqs; a gap bridged (and, for delta-angles, the increments
     * held over it) is the samples really missing: min(seq, time), so that
     * an interval stretched by jitter, with no seq missing, is no gap (an
     * integrating IMU's delta-angle covers it; it was taken twice before),
     * and a seq glitch with time normal is none either. A long gap is judged
     * by time (and max_gap_us): the attitude is not held across it. */
    bool seq_ok = seq_ahead(classic, sd);
    bool next = ahead && n->have_top && q - n->seq_top == 1u;   /* nothing in between */
    uint32_t per = n->h.period_us;
    uint64_t miss_t = 0;
    if (per > 0) {
        uint64_t k = periods_in(d, per);
        miss_t = k > 0 ? k - 1u : 0u;
    } else if (seq_ok) {
        miss_t = sd - 1u;
    }
    if (ahead) books_take(n, q);
    else { add_lost(n, miss_t); n->seq_top = q; }   /* seq inconsistent: the time gap */
    uint64_t miss = seq_ok && per > 0 && sd - 1u < miss_t ? sd - 1u : miss_t;
    bool long_gap = d > max_gap_us(n) || miss_t > n->cfg.bridge_max;
    bool bridged = !long_gap && miss > 0u;

    /* Learn the period from clean consecutive-seq intervals: their median
     * (the shortest, as before, is low by the jitter's amplitude); a learned
     * one again from 8 in a row that disagree with it (the first 8 at a new
     * rate: until then a slower sensor's intervals are long gaps). A steady
     * stream, d in (per / 2, 1.5 per] with no count to start over, skips the
     * call: rate_changed takes none of those (per 0: none is steady). */
    bool steady = d - ((uint64_t)(per / 2u) + 1u) < per && n->learn_n == 0;
    if (sd == 1u && next && !steady && n->cfg.period_us == 0) learn_interval(n, d, per);
    count_wrap(n, classic, s->time_us);
    advance(n, s, n->t_prev + d, classic, rx);

    float dt_s = interval_s(n, d);
    uint16_t nb = (uint16_t)(bridged ? miss : 0u);
    bool healthy = !bridged && !(s->clip & VSR_IMU_CLIP_GYRO);
    bool integrated = true;
    uint32_t rej0 = vsr_att_rejected(&n->att);

    if (long_gap) {
        n->h.gaps_long++;
        att_restart(n, n->q_good);
        if (classic) { integrated = false; dt_s = 0.0f; }
        else vsr_att_add_dtheta(&n->att, s->dtheta_b);   /* its own interval is measured */
        mark_invalid(n);
        healthy = false;
    } else {
        if (bridged) { n->h.gaps_bridged++; mark_degraded(n); }
        if (classic) vsr_att_add_rate(&n->att, s->gyro_b, dt_s);
        else if (miss == 0u && dt_s > 0.0f) vsr_att_add_dtheta_dt(&n->att, s->dtheta_b, dt_s);   /* compensated (F9) */
        else for (uint64_t i = 0; i <= miss; i++) vsr_att_add_dtheta(&n->att, s->dtheta_b); /* rate hold */
    }
    if (vsr_att_rejected(&n->att) != rej0) {   /* one sample, however many increments it fed */
        n->h.att_rejected++;
        integrated = false;
        dt_s = 0.0f;
        mark_invalid(n);
        healthy = false;
    }
    if (s->clip & VSR_IMU_CLIP_GYRO) mark_degraded(n);
    take_attitude(n);

    /* Rate: the gyro, or the increment over the interval it covers, as the
     * integrator took it (the period after a long gap or a refused step). */
    if (classic) {
        n->rate_last = s->gyro_b;
    } else {
        /* 1 / interval, one division; miss <= bridge_max here (a u16): one vcvt */
        float inv_h = !long_gap && integrated ? (float)(uint32_t)(miss + 1u) / dt_s
                                              : per > 0 ? 1e6f / (float)per : 0.0f;
        n->rate_last = vsr_vec3_scale(s->dtheta_b, inv_h);
        if (!vsr_vec3_is_finite(n->rate_last)) n->rate_last = zero;
    }
    n->h.samples_ok++;
    settle_status(n, healthy);
    emit_record(n, s, done, n->t_prev, n->seq_prev, dt_s, nb, integrated);
}

/* d = s field by field: gcc compiles the 72-byte struct assignment into a
 * memcpy call (about 56 instructions on the M4F, once per frame); this is
 * 18 loads and stores. test_node's can_stats_copied fails when a field is
 * added to vsr_can_asm_stats and not here. */
static void copy_can_stats(vsr_can_asm_stats *d, const vsr_can_asm_stats *s)
{
    d->frames_rx = s->frames_rx; d->frames_used = s->frames_used;
    d->frames_pending = s->frames_pending; d->err_frames = s->err_frames;
    d->rtr_frames = s->rtr_frames; d->unknown_id = s->unknown_id;
    d->wrong_format = s->wrong_format; d->bad_len = s->bad_len; d->bad_crc = s->bad_crc;
    d->bad_counter = s->bad_counter; d->duplicates = s->duplicates;
    d->incomplete_frames = s->incomplete_frames; d->incomplete_samples = s->incomplete_samples;
    d->samples_ok = s->samples_ok; d->counter_jumps = s->counter_jumps;
    d->counter_skipped = s->counter_skipped; d->mag_late = s->mag_late;
    d->queue_overruns = s->queue_overruns;
}

/* Moves the assembler's output through the node, each sample read in place. */
static size_t drain(vsr_node *n, uint64_t rx)
{
    size_t made = 0;
    vsr_can_mag m;
    const vsr_imu_sample *s;
    while ((s = vsr_can_asm_peek(&n->can)) != NULL) {
        uint8_t oc = n->out_count;
        uint32_t ov = n->h.output_overruns;
        process_sample(n, s, rx, vsr_can_asm_peek_rx_us(&n->can));
        (void)vsr_can_asm_pop(&n->can, NULL);
        made += (size_t)(n->out_count - oc) + (n->h.output_overruns - ov);
    }
    /* A late MAG frame counts for the newest sample in time order only: not
     * for a dropped repeat, late copy or replay, nor for a sample a later one
     * has overtaken (the reading would go back in time). */
    if (vsr_can_asm_pop_mag(&n->can, &m) && m.seq == n->front_seq) {
        n->has_mag = m.valid; n->mag_b = m.mag_b; n->mag_seq = m.seq;
    }
    copy_can_stats(&n->h.can, vsr_can_asm_stats_get(&n->can));   /* live: a kept health pointer stays current */
    return made;
}

size_t vsr_node_push_frame(vsr_node *n, const vsr_can_frame *f, uint64_t rx_time_us)
{
    check_stale(n, rx_time_us);
    (void)vsr_can_asm_push(&n->can, f, rx_time_us);
    return drain(n, rx_time_us);
}

size_t vsr_node_poll(vsr_node *n, uint64_t now_us)
{
    (void)vsr_can_asm_poll(&n->can, now_us);
    size_t made = drain(n, now_us);
    check_stale(n, now_us);
    return made;
}
