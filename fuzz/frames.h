/* A fuzz-driven CAN bus for the frame-sequence harnesses (fuzz_can.c,
 * fuzz_node.c): the input is a program of operations that put frames on the
 * bus, mixing a coherent IMU sample stream (encoded by the library's own
 * encoders, so CRCs are valid) with every kind of hostile traffic:
 * arbitrary frames, sealed arbitrary frames (valid CRC, "forged"), wrong
 * lengths on the IMU ids, bit flips (bad CRC), duplicates, stale counters,
 * frames of the other encoding, error/remote/extended frames, partial and
 * reordered samples, bursts at one instant, host-clock jumps both ways, and
 * sensor-time jumps (u32 us wrap, backwards, far ahead).
 *
 * Each frame handed to the sink lives in its own heap block whose bytes
 * beyond `len` are poisoned for ASan: the codec promises to read only
 * data[0 .. min(len, 64) - 1], and any read past that is reported. */
#ifndef VERSOR_FUZZ_FRAMES_H
#define VERSOR_FUZZ_FRAMES_H

#include <sanitizer/asan_interface.h>
#include "fuzz.h"
#include "versor/versor.h"

#define FB_HIST 8u                /* recent frames kept for replays and edits */
#define FB_PERIOD_US 1000u        /* nominal sample period of the coherent stream */

typedef void (*fb_sink)(void *ctx, const vsr_can_frame *f, uint64_t rx_us);
typedef void (*fb_poll)(void *ctx, uint64_t now_us);

typedef struct {
    vsr_imu_kind kind;
    vsr_can_ids ids;
    uint64_t rx;              /* host clock, us */
    uint64_t rx_max;          /* the latest host time handed to the sink or poll so far */
    uint64_t t_us;            /* the stream's sensor time, us (the classic wire keeps the low 32 bits) */
    uint32_t seq;
    uint8_t  counter;
    vsr_can_frame hist[FB_HIST];
    unsigned nhist, hist_next;
    bool     forged;          /* a frame that decodes as ours went out that is not the coherent
                                 stream's (or an exact copy): valid-looking forged traffic */
    bool     odd_period;      /* the stream left its nominal period (large jitter) */
    uint32_t frames, samples;
    fb_sink  sink;
    fb_poll  poll;
    void    *ctx;
} fb_bus;

static void fb_init(fb_bus *b, vsr_imu_kind kind, fb_sink sink, fb_poll poll, void *ctx)
{
    memset(b, 0, sizeof *b);
    b->kind = kind;
    b->ids = vsr_can_ids_default();
    b->rx = 1000000u;
    b->t_us = 5000000u;
    b->sink = sink; b->poll = poll; b->ctx = ctx;
}

/* Hands one frame to the sink from a heap copy with its tail poisoned.
 * own: the frame is one of the coherent stream's, or an exact copy of one. */
static void fb_send_as(fb_bus *b, const vsr_can_frame *f, bool own)
{
    vsr_can_msg m;
    if (!own && vsr_can_decode(&b->ids, f, &m) == VSR_CAN_OK) b->forged = true;
    vsr_can_frame *h = (vsr_can_frame *)malloc(sizeof *h);
    if (!h) abort();
    size_t used = f->len < VSR_CAN_MAX_DLEN ? f->len : VSR_CAN_MAX_DLEN;
    memset(h, 0, sizeof *h);
    h->id = f->id; h->len = f->len; h->flags = f->flags;
    memcpy(h->data, f->data, used);
    size_t tail = (size_t)(h->data + used - (uint8_t *)h);
    ASAN_POISON_MEMORY_REGION((uint8_t *)h + tail, sizeof *h - tail);
    b->sink(b->ctx, h, b->rx);
    if (b->rx > b->rx_max) b->rx_max = b->rx;
    ASAN_UNPOISON_MEMORY_REGION((uint8_t *)h + tail, sizeof *h - tail);
    free(h);
    b->hist[b->hist_next] = *f;
    b->hist_next = (b->hist_next + 1u) % FB_HIST;
    if (b->nhist < FB_HIST) b->nhist++;
    b->frames++;
    b->rx += 1u;              /* frames are serialised on a bus: never two at one instant */
}
static void fb_send(fb_bus *b, const vsr_can_frame *f) { fb_send_as(b, f, false); }

static const vsr_can_frame *fb_recent(const fb_bus *b, unsigned k)
{
    if (b->nhist == 0) return NULL;
    return &b->hist[(b->hist_next + FB_HIST - 1u - (k % b->nhist)) % FB_HIST];
}

/* One sample of the coherent stream: values from the input (int16/int32 wire
 * units, so they are exactly representable), then the frames in an order the
 * input picks, possibly one left out (an incomplete sample), possibly
 * interleaved with one foreign frame. */
static void fb_sample(fb_bus *b, fz_in *in, bool raw_floats)
{
    vsr_imu_sample s = vsr_imu_sample_default(b->kind);
    uint8_t ctl = fz_u8(in);
    /* Jitter of +-12 us, or (rarely) anything up to 65 ms: odd periods. */
    uint32_t step = FB_PERIOD_US;
    if (ctl & 0x01u) step = (uint32_t)((int)FB_PERIOD_US + (int)(int8_t)fz_u8(in) / 10);
    if ((ctl & 0x03u) == 0x03u) { step = fz_u16(in); b->odd_period = true; }
    b->t_us += step;
    b->seq++;
    b->counter = vsr_can_counter_next(b->kind, b->counter);
    s.time_us = b->t_us;
    s.seq = b->seq;
    s.counter = b->counter;
    s.flags = (uint8_t)((ctl & 0x04u) ? (fz_u8(in) & VSR_IMU_F_MASK) : 0u);
    s.valid = (uint8_t)((ctl & 0x08u) ? (fz_u8(in) & VSR_IMU_VALID_ALL) : VSR_IMU_VALID_ALL);
    s.has_mag = (ctl & 0x10u) != 0;
    if (raw_floats) {   /* NaN, Inf, huge: exercises the encoder's saturation */
        s.gyro_b = vsr_vec3_make(fz_float(in), fz_float(in), fz_float(in));
        s.dtheta_b = vsr_vec3_make(fz_float(in), fz_float(in), fz_float(in));
        s.accel_b = vsr_vec3_make(fz_float(in), 0.0f, 0.0f);
        s.mag_b = vsr_vec3_make(fz_float(in), 0.0f, 0.0f);
        s.dvel_b = s.accel_b;
        s.temp_c = fz_float(in);
    } else {
        for (int i = 0; i < 3; i++) {
            int16_t g = (int16_t)fz_u16(in);
            float gv = (float)g * VSR_CAN_GYRO_LSB;
            if (i == 0) { s.gyro_b.x = gv; s.dtheta_b.x = (float)g * 1e-6f; }
            if (i == 1) { s.gyro_b.y = gv; s.dtheta_b.y = (float)g * 1e-6f; }
            if (i == 2) { s.gyro_b.z = gv; s.dtheta_b.z = (float)g * 1e-6f; }
        }
        s.accel_b = vsr_vec3_make(0.0f, 0.0f, -9.80665f);
        s.dvel_b = vsr_vec3_make(0.0f, 0.0f, -9.80665e-3f);
        s.mag_b = vsr_vec3_make(20.0f, 0.0f, 45.0f);
        s.has_temp = true;
        s.temp_c = 25.0f;
    }
    vsr_can_frame fr[VSR_CAN_CLASSIC_MAX_FRAMES];
    size_t nf;
    if (b->kind == VSR_IMU_DELTA) { vsr_can_encode_fd(&b->ids, &s, &fr[0]); nf = 1; }
    else nf = vsr_can_encode_classic(&b->ids, &s, fr);
    uint8_t order = (ctl & 0x20u) ? fz_u8(in) : 0u;
    int drop = (ctl & 0x40u) ? (int)(fz_u8(in) % (unsigned)nf) : -1;
    /* A permutation of nf <= 4 frames from `order` (Lehmer code). */
    unsigned idx[4] = { 0, 1, 2, 3 };
    for (unsigned i = 0; i + 1 < nf; i++) {
        unsigned j = i + (order % (unsigned)(nf - i));
        order = (uint8_t)(order / (nf - i));
        unsigned t = idx[i]; idx[i] = idx[j]; idx[j] = t;
    }
    for (unsigned i = 0; i < nf; i++) {
        if ((int)idx[i] == drop) continue;
        fb_send_as(b, &fr[idx[i]], !raw_floats);
        if ((ctl & 0x80u) && i == 0) {   /* foreign traffic between the frames of one sample */
            vsr_can_frame o = { .id = 0x100u + fz_u8(in), .len = 8, .flags = 0 };
            fb_send(b, &o);
        }
    }
    b->samples++;
    b->rx += (ctl & 0x80u) ? 0u : FB_PERIOD_US - 4u;   /* a burst keeps the host clock still */
}

/* One operation of the program. Returns false at the end of input. */
static bool fb_step(fb_bus *b, fz_in *in)
{
    if (!fz_left(in)) return false;
    uint8_t op = fz_u8(in);
    vsr_can_frame f;
    memset(&f, 0, sizeof f);
    const vsr_can_frame *r;
    switch (op & 0x0Fu) {
    case 0: case 1: {   /* an arbitrary frame; 1: with its CRC made valid */
        f.id = fz_u32(in);
        if (!(op & 0x80u)) f.id &= 0x7FFu;
        f.flags = fz_u8(in);
        f.len = fz_u8(in);
        if (op & 0x40u) f.len = (uint8_t)((op & 0x20u) ? VSR_CAN_FD_LEN : VSR_CAN_CLASSIC_LEN);
        for (unsigned i = 0; i < (f.len < VSR_CAN_MAX_DLEN ? f.len : VSR_CAN_MAX_DLEN); i++) f.data[i] = fz_u8(in);
        if ((op & 0x0Fu) == 1u) vsr_can_seal(&f);
        fb_send(b, &f);
        break;
    }
    case 2: case 3: case 4: case 5: case 6:   /* the coherent stream (most often) */
        fb_sample(b, in, false);
        break;
    case 7:
        fb_sample(b, in, true);
        break;
    case 8:   /* an exact duplicate of a recent frame */
        if ((r = fb_recent(b, fz_u8(in))) != NULL) { f = *r; fb_send_as(b, &f, true); }
        break;
    case 9:   /* a recent frame with its counter changed and re-sealed (stale/forged counter) */
        if ((r = fb_recent(b, fz_u8(in))) != NULL) {
            f = *r;
            uint8_t c = fz_u8(in);
            if (f.len == VSR_CAN_CLASSIC_LEN) f.data[6] = (uint8_t)((f.data[6] & 0xF0u) | (c & 0x0Fu));
            else if (f.len == VSR_CAN_FD_LEN) f.data[2] = c;
            vsr_can_seal(&f);
            fb_send(b, &f);
        }
        break;
    case 10:  /* a recent frame with the wrong length (payload kept) */
        if ((r = fb_recent(b, fz_u8(in))) != NULL) {
            f = *r;
            uint8_t l = fz_u8(in);
            if (l == f.len) l = (uint8_t)(l + 1u);
            f.len = l;
            fb_send(b, &f);
        }
        break;
    case 11:  /* a recent frame with one bit flipped (a bad CRC, not re-sealed) */
        if ((r = fb_recent(b, fz_u8(in))) != NULL) {
            f = *r;
            uint8_t bit = fz_u8(in);
            unsigned n = f.len < VSR_CAN_MAX_DLEN ? f.len : VSR_CAN_MAX_DLEN;
            if (n) f.data[(bit >> 3) % n] ^= (uint8_t)(1u << (bit & 7u));
            fb_send(b, &f);
        }
        break;
    case 12:  /* a recent frame as an error / remote / extended / other-encoding frame */
        if ((r = fb_recent(b, fz_u8(in))) != NULL) {
            f = *r;
            f.flags ^= (uint8_t)(1u << (fz_u8(in) % 5u));
            fb_send(b, &f);
        }
        break;
    case 13: {  /* host clock: forwards (poll), or backwards */
        uint32_t d = (op & 0x10u) ? fz_u32(in) : fz_u16(in);
        if (op & 0x20u) b->rx -= d < b->rx ? d : 0u;
        else { b->rx += d; b->poll(b->ctx, b->rx); if (b->rx > b->rx_max) b->rx_max = b->rx; }
        break;
    }
    case 14: {  /* sensor time: a jump ahead (any size: u32 wraps), backwards, or lost samples */
        uint32_t d = fz_u32(in);
        if (op & 0x10u) b->t_us -= (d < b->t_us ? d : 0u);
        else if (op & 0x20u) { unsigned k = d % 40u; b->t_us += (uint64_t)k * FB_PERIOD_US; b->seq += k; }
        else b->t_us += d;
        if (op & 0x40u) b->seq += fz_u16(in);   /* seq jumps too */
        break;
    }
    default:  /* a burst of copies of the last frame at the bus's maximum rate */
        if ((r = fb_recent(b, 0)) != NULL) {
            f = *r;
            unsigned n = fz_u8(in) % 64u;
            for (unsigned i = 0; i < n; i++) fb_send_as(b, &f, true);
        }
        break;
    }
    return true;
}

#endif
