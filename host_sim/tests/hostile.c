/* versor-hostile: hostile traffic on a CAN bus while a valid IMU stream runs
 * (host_sim/tests/hostile.sh: versor-sim sends the stream, versor-node
 * listens). It floods the bus from its own socket and counts every frame it
 * sends by the reject class the node must put it in, so that the node's
 * final counters can be compared exactly:
 *
 *   unknown_id    random 11-bit identifiers that are not the IMU's, and 29-bit
 *                 extended identifiers, random lengths and payloads
 *   bad_len       IMU identifiers with a wrong length (classic 0..7; FD bus:
 *                 FD frames of 12..64 bytes other than 48 on the FD id)
 *   bad_crc       IMU identifiers, right length and format, CRC made wrong
 *   wrong_format  frames of the other encoding on the IMU ids: classic frames
 *                 on the FD id (classic bus); on an FD bus, classic frames with
 *                 valid CRCs on the classic ids and FD frames on them
 *   err_frames    error frames (CAN_ERR_FLAG)
 *   rtr_frames    remote requests on the IMU ids
 *   fd_filtered   (classic bus) CAN FD frames, valid-looking, on the IMU ids:
 *                 a classic socket never receives them (the kernel drops CAN FD
 *                 frames for sockets without CAN_RAW_FD_FRAMES)
 *   replays       exact copies of the stream's TIME (classic) / FD frames it
 *                 has just read (duplicates), and copies of old ones whose
 *                 counter is 7 ahead of the stream's newest (stale counters):
 *                 the node ends each in duplicates or incomplete_frames
 *                 (classic) / duplicates, dup_samples or time_backwards (FD) -
 *                 which one depends on how late the copy arrives, the sum does
 *                 not. Only TIME frames are replayed on the classic bus: a
 *                 TIME copy can never join a live sample (the stream's own TIME
 *                 with a new seq supersedes it), while a late GYRO copy could
 *                 complete a later sample that reuses its counter
 *
 * Bursts of back-to-back frames (sendmmsg, at the bus's maximum rate) every
 * --period-ms, replays in between. Exit report on stdout, key=value
 * (hostile.*). Never sends a frame that could pass for a valid sample.
 * Usage: versor-hostile --can IFACE [--fd] [--duration S] [--burst N]
 *        [--period-ms MS] [--seed N] [--ready-file PATH] */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/socket.h>
#include <linux/can/error.h>
#include "canio.h"
#include "rng.h"
#include "versor/can_imu.h"

enum { C_UNKNOWN, C_LEN, C_CRC, C_FORMAT, C_ERR, C_RTR, C_FD_FILTERED, C_N };
static const char *const class_name[C_N] = { "unknown_id", "bad_len", "bad_crc", "wrong_format", "err_frames",
                                             "rtr_frames", "fd_filtered" };

static volatile sig_atomic_t g_stop;
static void on_signal(int s) { (void)s; g_stop = 1; }

typedef struct {
    vsr_rng rng;
    vsr_can_ids ids;
    int fd_bus;
    uint64_t sent[C_N];
    uint64_t rx_frames, too_late, dups, stale, send_failed, bursts, syscalls, retries, stream_frames_seen;
    /* history of valid stream frames: TIME (classic) or FD frames, by counter */
    vsr_can_frame last_time[VSR_CAN_FD_COUNTER_MOD];
    uint8_t have_time[VSR_CAN_FD_COUNTER_MOD];
    int newest_counter;
    uint32_t last_dup_seq;
    int have_dup;
} hostile;

#define REPLAY_MAX_AGE_US 2000u

static uint32_t rnd(hostile *h, uint32_t n) { return vsr_rng_below(&h->rng, n); }

static int is_ours(const hostile *h, uint32_t id)
{
    return (id >= h->ids.classic_base && id <= h->ids.classic_base + 3u) || id == h->ids.fd_id;
}

/* A portable frame -> Linux frame for the batch; fd: sent as CAN FD. */
static void add(struct canfd_frame *out, uint8_t *fd, size_t *n, const vsr_can_frame *f)
{
    fd[*n] = (uint8_t)vsr_canio_from_portable(f, &out[*n]);
    (*n)++;
}

/* One hostile frame of a random class, counted. */
static void make_one(hostile *h, struct canfd_frame *out, uint8_t *fdv, size_t *n)
{
    vsr_can_frame f;
    memset(&f, 0, sizeof f);
    uint32_t k = rnd(h, 100);
    uint32_t imu_id = h->ids.classic_base + rnd(h, 4);
    if (k < 35) {                                    /* unknown identifiers */
        if (rnd(h, 3) == 0) { f.flags = VSR_CAN_FLAG_EFF; f.id = (uint32_t)(vsr_rng_u64(&h->rng) & 0x1FFFFFFFu); }
        else do f.id = rnd(h, 0x800); while (is_ours(h, f.id));
        f.len = (uint8_t)rnd(h, 9);
        for (unsigned i = 0; i < f.len; i++) f.data[i] = (uint8_t)rnd(h, 256);
        add(out, fdv, n, &f); h->sent[C_UNKNOWN]++;
    } else if (k < 50) {                             /* wrong length on an IMU id */
        if (h->fd_bus) {
            static const uint8_t lens[] = { 12, 16, 20, 24, 32, 64 };
            f.id = h->ids.fd_id; f.flags = VSR_CAN_FLAG_FD; f.len = lens[rnd(h, 6)];
        } else {
            f.id = imu_id; f.len = (uint8_t)rnd(h, 8);
        }
        for (unsigned i = 0; i < f.len; i++) f.data[i] = (uint8_t)rnd(h, 256);
        add(out, fdv, n, &f); h->sent[C_LEN]++;
    } else if (k < 65) {                             /* bad CRC, right length and format */
        if (h->fd_bus) { f.id = h->ids.fd_id; f.flags = VSR_CAN_FLAG_FD; f.len = VSR_CAN_FD_LEN; }
        else { f.id = imu_id; f.len = VSR_CAN_CLASSIC_LEN; }
        for (unsigned i = 0; i < f.len; i++) f.data[i] = (uint8_t)rnd(h, 256);
        vsr_can_seal(&f);
        if (h->fd_bus) f.data[0] ^= (uint8_t)(1u + rnd(h, 255)); else f.data[7] ^= (uint8_t)(1u + rnd(h, 255));
        add(out, fdv, n, &f); h->sent[C_CRC]++;
    } else if (k < 75) {                             /* the other encoding */
        if (h->fd_bus) {
            if (rnd(h, 2)) { f.id = imu_id; f.len = VSR_CAN_CLASSIC_LEN; }          /* valid classic frame */
            else { f.id = imu_id; f.flags = VSR_CAN_FLAG_FD; f.len = VSR_CAN_CLASSIC_LEN; }   /* FD on a classic id */
        } else {
            f.id = h->ids.fd_id; f.len = (uint8_t)rnd(h, 9);                      /* classic frame on the FD id */
        }
        for (unsigned i = 0; i < f.len; i++) f.data[i] = (uint8_t)rnd(h, 256);
        if (f.len == VSR_CAN_CLASSIC_LEN) { f.data[6] &= 0xF7u; vsr_can_seal(&f); }   /* counter < 15, valid CRC */
        add(out, fdv, n, &f); h->sent[C_FORMAT]++;
    } else if (k < 83) {                             /* error frame */
        struct canfd_frame *e = &out[*n];
        memset(e, 0, sizeof *e);
        e->can_id = CAN_ERR_FLAG | (canid_t)(1u << rnd(h, 10));   /* CAN_ERR_TX_TIMEOUT .. CAN_ERR_CNT */
        e->len = CAN_ERR_DLC;
        for (unsigned i = 0; i < CAN_ERR_DLC; i++) e->data[i] = (uint8_t)rnd(h, 256);
        fdv[*n] = 0; (*n)++; h->sent[C_ERR]++;
    } else if (k < 91) {                             /* remote request on an IMU id */
        f.id = rnd(h, 2) ? imu_id : h->ids.fd_id; f.flags = VSR_CAN_FLAG_RTR; f.len = (uint8_t)rnd(h, 9);
        add(out, fdv, n, &f); h->sent[C_RTR]++;
    } else {                                         /* CAN FD, valid-looking, on the IMU ids */
        if (h->fd_bus) { f.id = h->ids.fd_id; f.flags = VSR_CAN_FLAG_FD; f.len = 32; add(out, fdv, n, &f); h->sent[C_LEN]++; return; }
        f.id = rnd(h, 2) ? imu_id : h->ids.fd_id; f.flags = VSR_CAN_FLAG_FD | VSR_CAN_FLAG_BRS;
        f.len = f.id == h->ids.fd_id ? VSR_CAN_FD_LEN : VSR_CAN_CLASSIC_LEN;
        for (unsigned i = 0; i < f.len; i++) f.data[i] = (uint8_t)rnd(h, 256);
        vsr_can_seal(&f);
        add(out, fdv, n, &f); h->sent[C_FD_FILTERED]++;
    }
}

static void send_frames(hostile *h, vsr_canio *tx, struct canfd_frame *f, const uint8_t *fd, size_t n)
{
    uint64_t sys = 0;
    size_t ok = vsr_canio_send_batch(tx, f, fd, n, 2000, &h->retries, &sys);
    h->syscalls += sys;
    if (ok < n) {
        /* Unsent frames must not be counted: recount from what went out. */
        fprintf(stderr, "versor-hostile: %zu of %zu frames not sent: %s\n", n - ok, n, strerror(errno));
        h->send_failed += n - ok;
    }
}

/* Frames this process replayed, so that its own copies (which the receiving
 * socket sees too) are never taken for the stream's. */
#define OWN_RING 64
static vsr_can_frame own_ring[OWN_RING];
static unsigned own_next, own_n;
static void own_add(const vsr_can_frame *f) { own_ring[own_next] = *f; own_next = (own_next + 1u) % OWN_RING; if (own_n < OWN_RING) own_n++; }
static int own_has(const vsr_can_frame *f)
{
    for (unsigned i = 0; i < own_n; i++)
        if (own_ring[i].id == f->id && own_ring[i].len == f->len && !memcmp(own_ring[i].data, f->data, f->len)) return 1;
    return 0;
}

/* Reads what the stream sent; replays at most one frame per sample. */
static void sniff(hostile *h, vsr_canio *rx, vsr_canio *tx, double p_dup)
{
    static int have_seq;
    static uint32_t newest_seq;
    struct canfd_frame in;
    for (;;) {
        char ctrl[CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t))];
        struct iovec iov = { .iov_base = &in, .iov_len = sizeof in };
        struct msghdr mh = { .msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctrl, .msg_controllen = sizeof ctrl };
        ssize_t r = recvmsg(rx->fd, &mh, MSG_DONTWAIT);
        if (r < 0) return;
        h->rx_frames++;
        uint64_t rx_us = 0;
        for (struct cmsghdr *cm = CMSG_FIRSTHDR(&mh); cm; cm = CMSG_NXTHDR(&mh, cm))
            if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SO_TIMESTAMP) {
                struct timeval tv;
                memcpy(&tv, CMSG_DATA(cm), sizeof tv);
                rx_us = (uint64_t)tv.tv_sec * 1000000u + (uint64_t)tv.tv_usec;
            }
        vsr_can_frame f;
        vsr_canio_to_portable(&in, (size_t)r, &f);
        vsr_can_msg m;
        if (vsr_can_decode(&h->ids, &f, &m) != VSR_CAN_OK) continue;
        if ((m.type == VSR_CAN_MSG_FD) != (h->fd_bus != 0)) continue;
        if (own_has(&f)) continue;
        int c = m.counter;
        if (m.type == VSR_CAN_MSG_TIME || m.type == VSR_CAN_MSG_FD) {
            uint32_t seq = m.type == VSR_CAN_MSG_FD ? m.fd.seq : m.seq;
            uint32_t d = h->fd_bus ? seq - newest_seq : (uint32_t)((seq - newest_seq) & 0xFFFFu);
            if (have_seq && !(d != 0u && d < (h->fd_bus ? 0x80000000u : 0x8000u))) continue;   /* not newer: a copy */
            have_seq = 1; newest_seq = seq;
            h->last_time[c] = f; h->have_time[c] = 1; h->newest_counter = c;
        }
        h->stream_frames_seen++;
        /* Replays only of frames read within REPLAY_MAX_AGE_US of their arrival,
         * so that a copy lands while its sample is still recent at the node. */
        uint64_t now = vsr_now_us(CLOCK_REALTIME);
        if (rx_us == 0 || now > rx_us + REPLAY_MAX_AGE_US) { h->too_late++; continue; }
        struct canfd_frame out[2];
        uint8_t fd[2];
        size_t n = 0;
        if (m.type != VSR_CAN_MSG_TIME && m.type != VSR_CAN_MSG_FD) continue;
        /* A duplicate, at most one per sample (the sample: its seq). */
        uint32_t key = (uint32_t)c + 256u * newest_seq;
        if (vsr_rng_bernoulli(&h->rng, p_dup) && !(h->have_dup && h->last_dup_seq == key)) {
            add(out, fd, &n, &f);
            own_add(&f);
            h->have_dup = 1; h->last_dup_seq = key;
            h->dups++;
        }
        /* A stale counter: an old TIME / FD frame whose counter is 7 ahead of
         * the newest, so that no live sample has it. */
        if (n == 0 && vsr_rng_bernoulli(&h->rng, p_dup)) {
            int mod = h->fd_bus ? (int)VSR_CAN_FD_COUNTER_MOD : (int)VSR_CAN_COUNTER_MOD;
            int sc = (c + 7) % mod;
            if (h->have_time[sc]) { add(out, fd, &n, &h->last_time[sc]); h->stale++; }
        }
        if (n) send_frames(h, tx, out, fd, n);
    }
}

int main(int argc, char **argv)
{
    const char *iface = NULL, *ready = NULL;
    int fd_bus = 0;
    double duration = 5.0, period_ms = 40.0, p_dup = 0.2;
    unsigned burst = 400;
    uint64_t seed = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--fd")) fd_bus = 1;
        else if (!v) { fprintf(stderr, "versor-hostile: %s needs a value (see the header of hostile.c)\n", a); return 2; }
        else if (!strcmp(a, "--can")) { iface = v; i++; }
        else if (!strcmp(a, "--duration")) { duration = atof(v); i++; }
        else if (!strcmp(a, "--burst")) { burst = (unsigned)atoi(v); i++; }
        else if (!strcmp(a, "--period-ms")) { period_ms = atof(v); i++; }
        else if (!strcmp(a, "--replay-p")) { p_dup = atof(v); i++; }
        else if (!strcmp(a, "--seed")) { seed = strtoull(v, NULL, 0); i++; }
        else if (!strcmp(a, "--ready-file")) { ready = v; i++; }
        else { fprintf(stderr, "versor-hostile: unknown option %s\n", a); return 2; }
    }
    if (!iface || burst == 0 || burst > 100000u) { fprintf(stderr, "versor-hostile: --can IFACE required, 0 < --burst <= 100000\n"); return 2; }

    static hostile h;
    vsr_rng_seed(&h.rng, seed);
    h.ids = vsr_can_ids_default();
    h.fd_bus = fd_bus;
    h.newest_counter = -1;
    char err[256];
    vsr_canio tx, rx;
    if (vsr_canio_open(&tx, iface, 1, 0, 0, err, sizeof err) != 0) { fprintf(stderr, "versor-hostile: %s\n", err); return 2; }
    if (vsr_canio_open(&rx, iface, fd_bus, 1, 16 << 20, err, sizeof err) != 0) { fprintf(stderr, "versor-hostile: %s\n", err); return 2; }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (ready) { FILE *f = fopen(ready, "w"); if (f) fclose(f); }

    struct canfd_frame *out = calloc(burst, sizeof *out);
    uint8_t *fdv = calloc(burst, 1);
    if (!out || !fdv) return 2;
    uint64_t t0 = vsr_now_us(CLOCK_MONOTONIC), next = t0;
    while (!g_stop && vsr_now_us(CLOCK_MONOTONIC) - t0 < (uint64_t)(duration * 1e6)) {
        uint64_t now = vsr_now_us(CLOCK_MONOTONIC);
        if (now >= next) {
            size_t n = 0;
            uint64_t before[C_N];
            memcpy(before, h.sent, sizeof before);
            while (n < burst) make_one(&h, out, fdv, &n);
            uint64_t failed0 = h.send_failed;
            send_frames(&h, &tx, out, fdv, n);
            if (h.send_failed != failed0) memcpy(h.sent, before, sizeof before);   /* a partial burst: not counted */
            h.bursts++;
            next = now + (uint64_t)(period_ms * 1e3);
        }
        struct pollfd p = { .fd = rx.fd, .events = POLLIN };
        (void)poll(&p, 1, 1);
        sniff(&h, &rx, &tx, p_dup);
    }
    sniff(&h, &rx, &tx, 0.0);

    printf("hostile.bus=%s\nhostile.bursts=%llu\nhostile.burst_size=%u\n", fd_bus ? "fd" : "classic",
           (unsigned long long)h.bursts, burst);
    uint64_t total = 0;
    for (int c = 0; c < C_N; c++) { printf("hostile.%s=%llu\n", class_name[c], (unsigned long long)h.sent[c]); total += h.sent[c]; }
    printf("hostile.dups=%llu\nhostile.stale=%llu\nhostile.replays=%llu\n", (unsigned long long)h.dups,
           (unsigned long long)h.stale, (unsigned long long)(h.dups + h.stale));
    printf("hostile.frames_sent=%llu\nhostile.send_failed=%llu\nhostile.send_retries=%llu\nhostile.syscalls=%llu\n"
           "hostile.stream_frames_seen=%llu\nhostile.rx_frames=%llu\nhostile.replay_skipped_late=%llu\n", (unsigned long long)(total + h.dups + h.stale),
           (unsigned long long)h.send_failed, (unsigned long long)h.retries, (unsigned long long)h.syscalls,
           (unsigned long long)h.stream_frames_seen, (unsigned long long)h.rx_frames, (unsigned long long)h.too_late);
    fflush(stdout);
    vsr_canio_close(&tx);
    vsr_canio_close(&rx);
    return h.send_failed ? 1 : 0;
}
