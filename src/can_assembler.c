/* The sample assembler (docs/can.md "The sample assembler"):
 * frames -> complete, checked samples, released in counter order, with every
 * reject counted in its own class.
 *
 * Classic: a sample is complete when TIME, GYRO and ACCEL with one counter
 * have arrived; MAG joins it when it arrives first, or later as a "late MAG"
 * (the assembler never waits for it). Partial samples live in a few slots
 * keyed by counter; their order is the counter distance from the last
 * emitted sample ("key"), so samples come out in sequence even when frames
 * of the next sample overtake the current one. A slot is given up
 * (incomplete) on timeout, under slot pressure (the partial slot started
 * longest ago goes), when a later sample has been
 * emitted, or when more than max_hold completed samples wait behind it.
 * FD: one frame is one sample; only duplicates are filtered here.
 * Time checks (backwards, gaps, wrap) are the node's (src/node.c). */
#include "versor/can_imu.h"

static unsigned counter_mod(const vsr_can_asm *a)
{
    return a->cfg.kind == VSR_IMU_DELTA ? VSR_CAN_FD_COUNTER_MOD : VSR_CAN_COUNTER_MOD;
}

/* Position of counter c after the reference: 0 = the next expected sample. */
static unsigned key_of(const vsr_can_asm *a, uint8_t c)
{
    unsigned m = counter_mod(a);
    return ((unsigned)c + m - (unsigned)a->ref_counter - 1u) % m;
}

static uint64_t age(uint64_t now, uint64_t then) { return now >= then ? now - then : 0u; }

static bool slot_complete(const vsr_can_slot *s) { return (s->mask & 0x07u) == 0x07u; }

vsr_can_asm_config vsr_can_asm_config_default(vsr_imu_kind kind)
{
    vsr_can_asm_config c;
    c.kind = kind == VSR_IMU_DELTA ? VSR_IMU_DELTA : VSR_IMU_RATE;
    c.ids = vsr_can_ids_default();
    c.timeout_us = 10000u;
    c.max_hold = 1u;
    return c;
}

bool vsr_can_asm_init(vsr_can_asm *a, const vsr_can_asm_config *cfg)
{
    for (size_t i = 0; i < sizeof *a; i++) ((unsigned char *)a)[i] = 0;   /* no 1 KB temporary */
    bool ok = cfg != NULL && (cfg->kind == VSR_IMU_RATE || cfg->kind == VSR_IMU_DELTA) &&
              vsr_can_ids_ok(&cfg->ids) && cfg->timeout_us > 0u && cfg->max_hold < VSR_CAN_ASM_SLOTS;
    a->cfg = ok ? *cfg : vsr_can_asm_config_default(VSR_IMU_RATE);
    return ok || cfg == NULL;
}

uint32_t vsr_can_asm_rejected(const vsr_can_asm_stats *st)
{
    return st->err_frames + st->rtr_frames + st->unknown_id + st->wrong_format + st->bad_len +
           st->bad_crc + st->bad_counter + st->duplicates + st->incomplete_frames;
}

const vsr_can_asm_stats *vsr_can_asm_stats_get(const vsr_can_asm *a) { return &a->st; }
size_t vsr_can_asm_ready(const vsr_can_asm *a) { return a->q_count; }

bool vsr_can_asm_pop(vsr_can_asm *a, vsr_imu_sample *out)
{
    if (a->q_count == 0) return false;
    if (out != NULL) *out = a->queue[a->q_head];
    a->q_head = (uint8_t)((a->q_head + 1u) % VSR_CAN_ASM_QUEUE);
    a->q_count--;
    return true;
}

const vsr_imu_sample *vsr_can_asm_peek(const vsr_can_asm *a)
{
    return a->q_count != 0 ? &a->queue[a->q_head] : NULL;
}

uint64_t vsr_can_asm_peek_rx_us(const vsr_can_asm *a)
{
    return a->q_count != 0 ? a->queue_rx_us[a->q_head] : 0u;
}

bool vsr_can_asm_pop_mag(vsr_can_asm *a, vsr_can_mag *out)
{
    if (!a->mag_fresh) return false;
    *out = a->mag;
    a->mag_fresh = false;
    return true;
}

/* ---- emission --------------------------------------------------------- */

/* Emitted samples are remembered by counter: slot counter mod 16, so the
 * last 16 consecutive counters (all 15 classic ones) have slots of their
 * own, and a slot always holds the newest sample with its counter. */
static unsigned recent_slot(uint8_t counter) { return counter % VSR_CAN_ASM_RECENT; }

static void remember(vsr_can_asm *a, const vsr_imu_sample *s, uint8_t mask, uint64_t now)
{
    unsigned i = recent_slot(s->counter);
    a->recent[i].rx_us = now;
    a->recent[i].seq = s->seq;
    a->recent[i].counter = s->counter;
    a->recent[i].mask = mask;
    a->recent[i].used = 1;
    a->recent[i].order = a->st.samples_ok;   /* emit() has counted it */
}

/* A sample leaves: into the queue (dropping the oldest if nobody popped)
 * with done_us, the rx time that completed it, counted, remembered, and its
 * counter becomes the reference. */
static void emit(vsr_can_asm *a, const vsr_imu_sample *s, uint8_t mask, unsigned nframes,
                 uint64_t done_us, uint64_t now)
{
    unsigned m = counter_mod(a);
    if (a->have_emitted) {
        unsigned d = ((unsigned)s->counter + m - (unsigned)a->ref_counter) % m;
        if (d != 1u) {
            a->st.counter_jumps++;
            a->st.counter_skipped += d == 0u ? m - 1u : d - 1u;
        }
    }
    if (a->q_count == VSR_CAN_ASM_QUEUE) {
        a->q_head = (uint8_t)((a->q_head + 1u) % VSR_CAN_ASM_QUEUE);
        a->q_count--;
        a->st.queue_overruns++;
    }
    unsigned tail = (a->q_head + a->q_count) % VSR_CAN_ASM_QUEUE;
    a->queue[tail] = *s;
    a->queue_rx_us[tail] = done_us;
    a->q_count++;
    a->st.frames_used += nframes;
    a->st.samples_ok++;
    a->ref_counter = s->counter;
    a->have_ref = true;
    a->have_emitted = true;
    remember(a, s, mask, now);
}

/* A slot's frames dropped after they were taken (incomplete_frames). */
static void drop_frames(vsr_can_asm *a, vsr_can_slot *s)
{
    a->st.incomplete_frames += s->nframes;
    s->used = 0;
}

static void give_up(vsr_can_asm *a, vsr_can_slot *s)
{
    drop_frames(a, s);
    a->st.incomplete_samples++;
}

/* A partial slot opened before s was is stale once s leaves. It is for a
 * later counter (release() lets s go only when no partial slot has a
 * smaller key), and a sample does not start after frames of a later one:
 * only the next sample's frames overtake the current one (within a sample
 * frames may come in any order). Its frames are copies delayed past
 * timeout_us, or of a sample given up; left there, the next sample with its
 * counter would take them for its own (review finding: its TIME frame
 * lost, even its seq). They count in incomplete_frames (dropped after they
 * were taken, as a given-up sample's are; they belong to no sample, so
 * incomplete_samples does not count them). */
static void drop_stale(vsr_can_asm *a, const vsr_can_slot *s)
{
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
        vsr_can_slot *x = &a->slot[i];
        if (x->used && x != s && !slot_complete(x) && x->first_rx_us < s->first_rx_us) drop_frames(a, x);
    }
}

/* The same test when a TIME frame comes for slot s of data frames alone: a
 * sample with a smaller counter that started after s's frames came makes
 * them stale (the sample before this one lost its TIME frame, say). */
static bool stale_before_time(const vsr_can_asm *a, const vsr_can_slot *s)
{
    unsigned ks = key_of(a, s->s.counter);
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
        const vsr_can_slot *x = &a->slot[i];
        if (x->used && x->first_rx_us > s->first_rx_us && key_of(a, x->s.counter) < ks) return true;
    }
    return false;
}

static void emit_slot(vsr_can_asm *a, vsr_can_slot *s, uint64_t now)
{
    drop_stale(a, s);
    emit(a, &s->s, s->mask, s->nframes, s->done_rx_us, now);
    s->used = 0;
}

/* The partial slots before s (a smaller key) are given up: s leaves out of
 * turn, and they would come after it. */
static void give_up_before(vsr_can_asm *a, const vsr_can_slot *s)
{
    unsigned ks = key_of(a, s->s.counter);
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
        vsr_can_slot *x = &a->slot[i];
        if (x->used && !slot_complete(x) && key_of(a, x->s.counter) < ks) give_up(a, x);
    }
}

/* Releases completed slots in key order; a partial slot with a smaller key
 * holds them back until more than max_hold complete samples wait behind it. */
static void release(vsr_can_asm *a, uint64_t now)
{
    for (unsigned iter = 0; iter < 2u * VSR_CAN_ASM_SLOTS; iter++) {
        vsr_can_slot *c = NULL, *p = NULL;
        unsigned kc = 0, kp = 0;
        for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
            vsr_can_slot *s = &a->slot[i];
            if (!s->used || !slot_complete(s)) continue;
            unsigned k = key_of(a, s->s.counter);
            if (c == NULL || k < kc) { c = s; kc = k; }
        }
        if (c == NULL) return;
        for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
            vsr_can_slot *s = &a->slot[i];
            if (!s->used || slot_complete(s)) continue;
            unsigned k = key_of(a, s->s.counter);
            if (k < kc && (p == NULL || k < kp)) { p = s; kp = k; }
        }
        if (p != NULL) {
            unsigned behind = 0;
            for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
                const vsr_can_slot *s = &a->slot[i];
                if (s->used && slot_complete(s) && key_of(a, s->s.counter) > kp) behind++;
            }
            if (behind <= a->cfg.max_hold) return;
            give_up(a, p);
            continue;
        }
        emit_slot(a, c, now);
    }
}

/* Partial slots older than the timeout are given up. Returns true when one
 * was: only then can a completed slot it held back be released. */
static bool expire(vsr_can_asm *a, uint64_t now)
{
    bool any = false;
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
        vsr_can_slot *s = &a->slot[i];
        if (s->used && !slot_complete(s) && age(now, s->first_rx_us) > a->cfg.timeout_us) {
            give_up(a, s);
            any = true;
        }
    }
    return any;
}

static void update_pending(vsr_can_asm *a)
{
    uint32_t n = 0;
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++)
        if (a->slot[i].used) n += a->slot[i].nframes;
    a->st.frames_pending = n;
}

/* ---- classic frames --------------------------------------------------- */

static vsr_can_slot *find_slot(vsr_can_asm *a, uint8_t counter)
{
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++)
        if (a->slot[i].used && a->slot[i].s.counter == counter) return &a->slot[i];
    return NULL;
}

/* The emitted sample with this counter that is still recent: within
 * timeout_us. FD: with this seq too. Classic (any_seq: GYRO, ACCEL and MAG
 * frames carry no seq): only among the last 11 emitted. A frame of a later
 * sample is at most VSR_CAN_ASM_SLOTS counters ahead of the newest emitted,
 * and a copy of one of the last 11 is at least 5 ahead (mod 15), so the two
 * never mix, however fast the frames come (an unpaced replay, a gateway
 * flushing its buffer); copies of older ones are taken as new, as before.
 * So a frame repeated a few periods late, after later samples left, is a
 * duplicate instead of opening a slot that the next sample with its
 * counter would take for its own (node audit 2026-12-14: a late GYRO copy
 * replaced the gyro of the sample 15 later). */
#define RECENT_CLASSIC (VSR_CAN_COUNTER_MOD - VSR_CAN_ASM_SLOTS)
static int find_recent(const vsr_can_asm *a, uint8_t counter, bool any_seq, uint32_t seq, uint64_t now)
{
    unsigned i = recent_slot(counter);   /* one look: no scan per frame */
    if (!a->recent[i].used || a->recent[i].counter != counter || age(now, a->recent[i].rx_us) > a->cfg.timeout_us)
        return -1;
    if (any_seq ? a->st.samples_ok - a->recent[i].order < RECENT_CLASSIC : a->recent[i].seq == seq) return (int)i;
    return -1;
}

/* A free slot for counter c: under pressure the partial slot started
 * longest ago is given up, the smaller key on a tie. In a stream that is the
 * earliest sample; a stale or bogus TIME frame that opened a slot of its own
 * goes before the sample now assembling. Complete slots are never pushed
 * out: each waits for a partial one with a smaller key (release() leaves no
 * other), so emitting it would break the counter order. */
static vsr_can_slot *open_slot(vsr_can_asm *a, uint8_t counter, uint64_t now)
{
    if (!a->have_ref) {
        a->ref_counter = (uint8_t)((counter + VSR_CAN_COUNTER_MOD - 1u) % VSR_CAN_COUNTER_MOD);
        a->have_ref = true;
    }
    vsr_can_slot *victim = &a->slot[0];   /* kept only if every slot were complete */
    bool found = false;
    unsigned kv = 0;
    for (unsigned i = 0; i < VSR_CAN_ASM_SLOTS; i++) {
        vsr_can_slot *s = &a->slot[i];
        if (!s->used) { victim = s; break; }
        if (slot_complete(s)) continue;
        unsigned k = key_of(a, s->s.counter);
        if (!found || s->first_rx_us < victim->first_rx_us ||
            (s->first_rx_us == victim->first_rx_us && k < kv)) { victim = s; kv = k; found = true; }
    }
    if (victim->used) give_up(a, victim);
    vsr_imu_sample_reset(&victim->s, VSR_IMU_RATE);   /* in place: no 88-byte temporary */
    victim->s.valid = 0;
    victim->s.counter = counter;
    victim->first_rx_us = now;
    victim->mask = 0;
    victim->nframes = 0;
    victim->used = 1;
    return victim;
}

static void slot_add(vsr_can_slot *s, const vsr_can_msg *m)
{
    vsr_imu_sample *x = &s->s;
    switch (m->type) {
    case VSR_CAN_MSG_TIME:
        x->time_us = m->time_us; x->seq = m->seq; x->flags = m->flags;
        break;
    case VSR_CAN_MSG_GYRO:
        x->gyro_b = m->v;
        x->clip = (uint16_t)(x->clip | m->clip);
        if (m->valid) x->valid |= VSR_IMU_VALID_GYRO;
        break;
    case VSR_CAN_MSG_ACCEL:
        x->accel_b = m->v;
        x->clip = (uint16_t)(x->clip | ((unsigned)m->clip << 3));
        if (m->valid) x->valid |= VSR_IMU_VALID_ACCEL;
        break;
    default: /* MAG */
        x->mag_b = m->v;
        x->has_mag = true;
        x->clip = (uint16_t)(x->clip | ((unsigned)m->clip << 6));
        if (m->valid) x->valid |= VSR_IMU_VALID_MAG;
        break;
    }
    s->mask = (uint8_t)(s->mask | (1u << m->type));
    s->nframes++;
}

/* A MAG frame after its sample left: patch the queued copy if it is still
 * there, otherwise offer it through vsr_can_asm_pop_mag. */
static void late_mag(vsr_can_asm *a, int r, const vsr_can_msg *m)
{
    a->recent[r].mask |= 1u << VSR_CAN_MSG_MAG;
    a->st.frames_used++;
    a->st.mag_late++;
    for (unsigned i = 0; i < a->q_count; i++) {
        vsr_imu_sample *q = &a->queue[(a->q_head + i) % VSR_CAN_ASM_QUEUE];
        if (q->counter == m->counter && q->seq == a->recent[r].seq) {
            q->mag_b = m->v;
            q->has_mag = true;
            q->clip = (uint16_t)(q->clip | ((unsigned)m->clip << 6));
            if (m->valid) q->valid |= VSR_IMU_VALID_MAG;
            return;
        }
    }
    a->mag.mag_b = m->v;
    a->mag.seq = a->recent[r].seq;
    a->mag.counter = m->counter;
    a->mag.clip = (uint16_t)((unsigned)m->clip << 6);
    a->mag.valid = m->valid;
    a->mag_fresh = true;
}

static vsr_can_result push_classic(vsr_can_asm *a, const vsr_can_msg *m, uint64_t now)
{
    uint8_t bit = (uint8_t)(1u << m->type);
    vsr_can_slot *s = find_slot(a, m->counter);
    if (s != NULL && m->type == VSR_CAN_MSG_TIME && !(s->mask & bit) && stale_before_time(a, s)) {
        drop_frames(a, s);   /* drop_stale's case: not this sample's frames */
        s = NULL;
    }
    if (s != NULL && (s->mask & bit)) {
        /* The same counter again: a repeat, unless a TIME frame with a new seq
         * starts another sample with this counter (the old one is over). */
        if (m->type != VSR_CAN_MSG_TIME || m->seq == s->s.seq) { a->st.duplicates++; return VSR_CAN_E_DUPLICATE; }
        if (slot_complete(s)) { give_up_before(a, s); release(a, now); }   /* s leaves, in counter order */
        else give_up(a, s);
        s = NULL;
    }
    if (s == NULL) {
        int r = find_recent(a, m->counter, true, 0u, now);
        if (r >= 0) {
            if (m->type == VSR_CAN_MSG_MAG && !(a->recent[r].mask & bit)) { late_mag(a, r, m); return VSR_CAN_OK; }
            if (m->type != VSR_CAN_MSG_TIME || m->seq == a->recent[r].seq) { a->st.duplicates++; return VSR_CAN_E_DUPLICATE; }
            a->recent[r].used = 0;   /* a new sample reusing the counter */
        }
        s = open_slot(a, m->counter, now);
    }
    /* A TIME frame joining a slot opened by GYRO/ACCEL/MAG frames. */
    bool was_complete = slot_complete(s);
    slot_add(s, m);
    if (!was_complete && slot_complete(s)) s->done_rx_us = now;
    return VSR_CAN_OK;
}

/* ---- FD frames -------------------------------------------------------- */

static vsr_can_result push_fd(vsr_can_asm *a, const vsr_can_msg *m, uint64_t now)
{
    if (find_recent(a, m->fd.counter, false, m->fd.seq, now) >= 0) { a->st.duplicates++; return VSR_CAN_E_DUPLICATE; }
    emit(a, &m->fd, 1u << VSR_CAN_MSG_FD, 1u, now, now);
    return VSR_CAN_OK;
}

/* ---- entry points ----------------------------------------------------- */

vsr_can_result vsr_can_asm_push(vsr_can_asm *a, const vsr_can_frame *f, uint64_t rx_time_us)
{
    a->st.frames_rx++;
    a->last_rx_us = rx_time_us;
    /* Every push and poll ends with a release, so only a slot given up now
     * can have left a completed one releasable before this frame joins. */
    if (a->cfg.kind == VSR_IMU_RATE && expire(a, rx_time_us)) release(a, rx_time_us);

    vsr_can_msg m;
    vsr_can_result r = vsr_can_decode(&a->cfg.ids, f, &m);
    if (r == VSR_CAN_OK && (m.type == VSR_CAN_MSG_FD) != (a->cfg.kind == VSR_IMU_DELTA)) r = VSR_CAN_E_FORMAT;
    switch (r) {
    case VSR_CAN_OK:
        r = a->cfg.kind == VSR_IMU_DELTA ? push_fd(a, &m, rx_time_us) : push_classic(a, &m, rx_time_us);
        break;
    case VSR_CAN_E_ERRFRAME:   a->st.err_frames++; break;
    case VSR_CAN_E_RTR:        a->st.rtr_frames++; break;
    case VSR_CAN_E_UNKNOWN_ID: a->st.unknown_id++; break;
    case VSR_CAN_E_FORMAT:     a->st.wrong_format++; break;
    case VSR_CAN_E_LENGTH:     a->st.bad_len++; break;
    case VSR_CAN_E_CRC:        a->st.bad_crc++; break;
    case VSR_CAN_E_COUNTER:    a->st.bad_counter++; break;
    default: break;
    }
    if (a->cfg.kind == VSR_IMU_RATE) release(a, rx_time_us);
    update_pending(a);
    return r;
}

size_t vsr_can_asm_poll(vsr_can_asm *a, uint64_t now_us)
{
    if (a->cfg.kind == VSR_IMU_RATE) {
        expire(a, now_us);
        release(a, now_us);
        update_pending(a);
    }
    return a->q_count;
}
