/* versor-node: the firmware node's host main. SocketCAN raw socket in, the
 * library's node logic (vsr_node: assembler, checks, vsr_att), LCM out.
 * Never exits on bad input; SIGINT/SIGTERM -> final counters, exit 0.
 * Usage: versor-node --help. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include "versor/node.h"
#include "versor/quat.h"
#include "canio.h"
#include "telemetry.h"

static const char usage[] =
"usage: versor-node --can IFACE [options]\n"
"  --can IFACE        CAN interface (vcan0)\n"
"  --fd               CAN FD: listen to IMU_SAMPLE_FD (delta-angles); default classic (rates)\n"
"  --q0 w,x,y,z       initial attitude q_nb at the first sample (default identity)\n"
"  --method M         euler | exact | rk4 | coning2 | coning3     [coning2]\n"
"  --recon R          cubic | trapezoid (classic rate input)       [cubic]\n"
"  --lcm URL          LCM URL (default $LCM_DEFAULT_URL or LCM's); --no-lcm: none\n"
"  --publish-every N  publish VERSOR_ATTITUDE/IMU for every N-th sample only      [1]\n"
    "  --imu-every N      of those, publish the VERSOR_IMU echo for every N-th only  [1]\n"
"  --print N          print every N-th attitude record on stdout (0: none) [0; 1000 without LCM]\n"
"  --timeout-us US    assembler: partial sample given up after US of host time [library: 10000]\n"
"  --stale-us US      no sample for US of host time = stale input      [library: 50000]\n"
"  --rcvbuf BYTES     socket receive buffer (SO_RCVBUFFORCE as root)  [16777216]\n"
"  --health-hz F      VERSOR_HEALTH rate                              [2]\n"
"  --ready-file PATH  created once the socket is bound (for scripts)\n"
"  --quiet            nothing on stderr but errors\n"
"Publishes VERSOR_ATTITUDE and VERSOR_IMU per sample, VERSOR_HEALTH at --health-hz and at exit.\n"
"On SIGINT/SIGTERM: final counters on stdout as key=value lines (node.*), exit 0.\n";

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static void die(const char *fmt, const char *a)
{
    fprintf(stderr, "versor-node: ");
    fprintf(stderr, fmt, a);
    fprintf(stderr, "\n");
    exit(2);
}

/* How much a library u32 counter grew since it was last seen (mod 2^32). */
static uint32_t grew(uint32_t now, uint32_t seen) { return now - seen; }

typedef struct {
    uint64_t socket_frames;     /* frames read from the socket */
    uint64_t kernel_drops;      /* SO_RXQ_OVFL: the socket's cumulative drop count */
    uint64_t records;           /* output records */
    uint32_t first_seq;         /* the first record's seq (the node's books start there) */
    uint64_t lat_n, lat_sum_us, lat_worst_us;
    uint64_t logic_ns;          /* time inside the library (push/poll/pop) */
    uint64_t att_pub_fail, imu_pub_fail, health_pub;
    uint64_t recv_calls, read_errors;
    uint64_t first_in_ns, last_out_ns; /* monotonic: first frame read, last record out */
    vsr_tel_health_rec total;   /* 64-bit totals of the library's u32 counters published */
    vsr_node_health seen;       /* the library counters when they were last added to total */
} node_stats;

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* Adds what each library counter grew since the last call to st->total.
 * Called after every batch of frames (at most BATCH, each adding a few counts
 * at most), so no u32 counter can wrap unseen: the totals, as frames_received
 * (64-bit), keep the frame account closed past 2^32 frames. */
static void widen_counters(const vsr_node *node, node_stats *st)
{
    const vsr_node_health *h = vsr_node_get_health(node), *p = &st->seen;
    const vsr_can_asm_stats *c = &h->can, *pc = &p->can;
    vsr_tel_health_rec *t = &st->total;
    t->frames_used += grew(c->frames_used, pc->frames_used);
    t->rx_bad_crc += grew(c->bad_crc, pc->bad_crc);
    t->rx_bad_length += grew(c->bad_len, pc->bad_len);
    t->rx_unknown_id += grew(c->unknown_id, pc->unknown_id);
    t->rx_wrong_format += grew(c->wrong_format, pc->wrong_format);
    t->rx_error_frames += grew(c->err_frames, pc->err_frames);
    t->rx_remote_frames += grew(c->rtr_frames, pc->rtr_frames);
    t->rx_bad_counter += grew(c->bad_counter, pc->bad_counter);
    t->rx_duplicate += grew(c->duplicates, pc->duplicates);
    t->rx_incomplete_frames += grew(c->incomplete_frames, pc->incomplete_frames);
    t->rx_incomplete += grew(c->incomplete_samples, pc->incomplete_samples);
    t->rx_counter_jump += grew(c->counter_jumps, pc->counter_jumps);
    t->rx_counter_skipped += grew(c->counter_skipped, pc->counter_skipped);
    t->rx_mag_late += grew(c->mag_late, pc->mag_late);
    t->rx_queue_overruns += grew(c->queue_overruns, pc->queue_overruns);
    t->rx_time_backwards += grew(h->time_backwards, p->time_backwards);
    t->samples_in += grew(h->samples_in, p->samples_in);
    t->samples_ok += grew(h->samples_ok, p->samples_ok);
    t->samples_duplicate += grew(h->dup_samples, p->dup_samples);
    t->samples_invalid += grew(h->samples_invalid, p->samples_invalid);
    t->samples_clipped += grew(h->samples_clipped, p->samples_clipped);
    t->samples_lost += grew(h->samples_lost, p->samples_lost);
    t->gaps_bridged += grew(h->gaps_bridged, p->gaps_bridged);
    t->gaps_long += grew(h->gaps_long, p->gaps_long);
    t->invalid_periods += grew(h->invalid_periods, p->invalid_periods);
    t->stale_events += grew(h->stale_events, p->stale_events);
    t->resyncs += grew(h->resyncs, p->resyncs);
    t->time_wraps += grew(h->time_wraps, p->time_wraps);
    t->att_rejected += grew(h->att_rejected, p->att_rejected);
    t->numeric_faults += grew(h->numeric_faults, p->numeric_faults);
    t->output_overruns += grew(h->output_overruns, p->output_overruns);
    t->period_changes += grew(h->period_changes, p->period_changes);
    st->seen = *h;
}

/* The VERSOR_HEALTH record: the widened totals, and what is not a library total. */
static void fill_health(const vsr_node *node, node_stats *st, vsr_tel_health_rec *r)
{
    const vsr_node_health *h = vsr_node_get_health(node);
    widen_counters(node, st);
    *r = st->total;
    r->frames_received = (int64_t)st->socket_frames;   /* each one pushed: can.frames_rx, widened */
    r->frames_pending = h->can.frames_pending;          /* a gauge */
    r->period_us = h->period_us;                        /* a gauge */
    r->kernel_drops = (int64_t)st->kernel_drops;
    r->worst_latency_us = (int64_t)st->lat_worst_us;
    r->mean_latency_us = st->lat_n ? (int64_t)(st->lat_sum_us / st->lat_n) : 0;
}

enum { BATCH = 256 };

typedef struct {
    vsr_node *node;
    vsr_canio *can;
    vsr_tel *tel;
    int print_every, publish_every, imu_every;
    node_stats st;
    struct canfd_frame frames[BATCH];
    char ctrl[BATCH][CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t)) + 64];
    struct mmsghdr msgs[BATCH];
    struct iovec iov[BATCH];
    int n;
} node_ctx;

/* Reads up to BATCH frames without blocking; returns how many. */
static int read_batch(node_ctx *x)
{
    for (int i = 0; i < BATCH; i++) {
        x->iov[i].iov_base = &x->frames[i];
        x->iov[i].iov_len = sizeof x->frames[i];
        memset(&x->msgs[i], 0, sizeof x->msgs[i]);
        x->msgs[i].msg_hdr.msg_iov = &x->iov[i];
        x->msgs[i].msg_hdr.msg_iovlen = 1;
        x->msgs[i].msg_hdr.msg_control = x->ctrl[i];
        x->msgs[i].msg_hdr.msg_controllen = sizeof x->ctrl[i];
    }
    int n = recvmmsg(x->can->fd, x->msgs, BATCH, MSG_DONTWAIT, NULL);
    x->st.recv_calls++;
    if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) x->st.read_errors++;
        n = 0;
    }
    x->n = n;
    return n;
}

/* Publishes / prints one output record and measures its latency. */
static void output_record(node_ctx *x)
{
    vsr_node_output out;
    if (!vsr_node_pop_output(x->node, &out)) return;
    node_stats *st = &x->st;
    if (st->records++ == 0) st->first_seq = out.seq;
    st->last_out_ns = mono_ns();
    float q[4] = { out.q_nb.w, out.q_nb.x, out.q_nb.y, out.q_nb.z };
    float w[3] = { out.rate_b.x, out.rate_b.y, out.rate_b.z };
    if (x->tel && (x->publish_every <= 1 || st->records % (uint64_t)x->publish_every == 0)) {
        if (vsr_tel_attitude(x->tel, (int64_t)out.sample_time_us, (int32_t)out.seq, q, w, (int8_t)out.status) != 0) st->att_pub_fail++;
    }
    if (x->tel && (x->publish_every <= 1 || st->records % (uint64_t)x->publish_every == 0) &&
        (x->imu_every <= 1 || st->records % ((uint64_t)x->imu_every * (uint64_t)(x->publish_every > 1 ? x->publish_every : 1)) == 0)) {
        const vsr_imu_sample *sm = &out.sample;
        float g[3], acc[3], mg[3] = { out.mag_b.x, out.mag_b.y, out.mag_b.z };
        if (sm->kind == VSR_IMU_DELTA) {
            float inv = out.dt_s > 0.0f ? 1.0f / out.dt_s : 0.0f;
            g[0] = sm->dtheta_b.x * inv; g[1] = sm->dtheta_b.y * inv; g[2] = sm->dtheta_b.z * inv;
            acc[0] = sm->dvel_b.x * inv; acc[1] = sm->dvel_b.y * inv; acc[2] = sm->dvel_b.z * inv;
        } else {
            g[0] = sm->gyro_b.x; g[1] = sm->gyro_b.y; g[2] = sm->gyro_b.z;
            acc[0] = sm->accel_b.x; acc[1] = sm->accel_b.y; acc[2] = sm->accel_b.z;
        }
        /* flags: sample flags (bits 0-3), clip bits (8-16), valid bits (20-22) */
        int32_t flags = (int32_t)(sm->flags | (uint32_t)sm->clip << 8 | (uint32_t)sm->valid << 20);
        if (vsr_tel_imu(x->tel, (int64_t)out.sample_time_us, (int32_t)out.seq, g, acc, out.has_mag ? mg : NULL, flags) != 0) st->imu_pub_fail++;
    }
    if (x->print_every > 0 && st->records % (uint64_t)x->print_every == 0)
        printf("att seq=%u t_us=%llu q=%.7f,%.7f,%.7f,%.7f status=%s\n", out.seq,
               (unsigned long long)out.sample_time_us, q[0], q[1], q[2], q[3],
               vsr_node_status_name((vsr_node_status)out.status));
    /* latency: kernel rx timestamp of the completing frame -> record published */
    uint64_t done = vsr_now_us(CLOCK_REALTIME);
    uint64_t lat = done > out.rx_time_us ? done - out.rx_time_us : 0;
    st->lat_n++;
    st->lat_sum_us += lat;
    if (lat > st->lat_worst_us) st->lat_worst_us = lat;
}

/* Feeds the frames of the last read_batch to the node. */
static void handle_batch(node_ctx *x)
{
    node_stats *st = &x->st;
    uint64_t now_rt = vsr_now_us(CLOCK_REALTIME);
    for (int i = 0; i < x->n; i++) {
        uint64_t rx_us = now_rt;
        struct msghdr *mh = &x->msgs[i].msg_hdr;
        for (struct cmsghdr *c = CMSG_FIRSTHDR(mh); c; c = CMSG_NXTHDR(mh, c)) {
            if (c->cmsg_level != SOL_SOCKET) continue;
            if (c->cmsg_type == SO_TIMESTAMP) {
                struct timeval tv;
                memcpy(&tv, CMSG_DATA(c), sizeof tv);
                rx_us = (uint64_t)tv.tv_sec * 1000000u + (uint64_t)tv.tv_usec;
            } else if (c->cmsg_type == SO_RXQ_OVFL) {
                uint32_t d;
                memcpy(&d, CMSG_DATA(c), sizeof d);
                st->kernel_drops = d;   /* the socket's drops since it was opened */
            }
        }
        size_t len = x->msgs[i].msg_len;
        if (len != CAN_MTU && len != CANFD_MTU) { st->read_errors++; continue; }
        st->socket_frames++;
        vsr_can_frame pf;
        vsr_canio_to_portable(&x->frames[i], len, &pf);
        uint64_t t0 = mono_ns();
        if (!st->first_in_ns) st->first_in_ns = t0;
        size_t k = vsr_node_push_frame(x->node, &pf, rx_us);
        st->logic_ns += mono_ns() - t0;
        for (size_t j = 0; j < k; j++) output_record(x);
        while (vsr_node_outputs_ready(x->node)) output_record(x);
    }
    widen_counters(x->node, st);
}

static int parse_q(const char *s, vsr_quat *q)
{
    double v[4];
    char *end;
    const char *p = s;
    for (int i = 0; i < 4; i++) {
        v[i] = strtod(p, &end);
        if (end == p) return -1;
        p = end;
        if (i < 3) { if (*p != ',') return -1; p++; }
    }
    if (*p != '\0') return -1;
    *q = vsr_quat_make((float)v[0], (float)v[1], (float)v[2], (float)v[3]);
    return 0;
}

int main(int argc, char **argv)
{
    const char *iface = NULL, *lcm_url = NULL, *ready_file = NULL;
    int fd_bus = 0, no_lcm = 0, quiet = 0, print_every = -1, publish_every = 1, imu_every = 1, rcvbuf = 16 << 20;
    double health_hz = 2.0;
    vsr_quat q0 = vsr_quat_identity();
    vsr_att_method method = VSR_ATT_CONING2;
    vsr_att_recon recon = VSR_ATT_RECON_CUBIC;
    long timeout_us = -1, stale_us = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED() do { if (!v) die("option %s needs a value", a); i++; } while (0)
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) { fputs(usage, stdout); return 0; }
        else if (!strcmp(a, "--can")) { NEED(); iface = v; }
        else if (!strcmp(a, "--fd")) fd_bus = 1;
        else if (!strcmp(a, "--q0")) { NEED(); if (parse_q(v, &q0)) die("bad --q0 '%s' (w,x,y,z)", v); }
        else if (!strcmp(a, "--method")) {
            NEED();
            static const char *const names[] = { "euler", "exact", "rk4", "coning2", "coning3" };
            int k = -1;
            for (int j = 0; j < 5; j++) if (!strcmp(v, names[j])) k = j;
            if (k < 0) die("unknown --method '%s'", v);
            method = (vsr_att_method)k;
        }
        else if (!strcmp(a, "--recon")) {
            NEED();
            if (!strcmp(v, "cubic")) recon = VSR_ATT_RECON_CUBIC;
            else if (!strcmp(v, "trapezoid")) recon = VSR_ATT_RECON_TRAPEZOID;
            else die("unknown --recon '%s'", v);
        }
        else if (!strcmp(a, "--lcm")) { NEED(); lcm_url = v; }
        else if (!strcmp(a, "--no-lcm")) no_lcm = 1;
        else if (!strcmp(a, "--print")) { NEED(); print_every = atoi(v); }
        else if (!strcmp(a, "--publish-every")) { NEED(); publish_every = atoi(v); }
        else if (!strcmp(a, "--imu-every")) { NEED(); imu_every = atoi(v); }
        else if (!strcmp(a, "--timeout-us")) { NEED(); timeout_us = atol(v); }
        else if (!strcmp(a, "--stale-us")) { NEED(); stale_us = atol(v); }
        else if (!strcmp(a, "--rcvbuf")) { NEED(); rcvbuf = atoi(v); }
        else if (!strcmp(a, "--health-hz")) { NEED(); health_hz = atof(v); }
        else if (!strcmp(a, "--ready-file")) { NEED(); ready_file = v; }
        else if (!strcmp(a, "--quiet")) quiet = 1;
        else die("unknown option '%s' (see --help)", a);
#undef NEED
    }
    if (!iface) die("%s", "--can IFACE is required (see --help)");

    vsr_node_config cfg = vsr_node_config_default(fd_bus ? VSR_IMU_DELTA : VSR_IMU_RATE);
    cfg.q0_nb = q0;
    cfg.method = method;
    cfg.recon = recon;
    if (timeout_us > 0) cfg.can.timeout_us = (uint32_t)timeout_us;
    if (stale_us > 0) cfg.stale_us = (uint32_t)stale_us;
    static vsr_node node;
    if (!vsr_node_init(&node, &cfg)) die("%s", "invalid node configuration");

    char err[512];
    vsr_canio can;
    if (vsr_canio_open(&can, iface, fd_bus, 1, rcvbuf, err, sizeof err) != 0) die("%s", err);
    vsr_tel *tel = NULL;
    if (!no_lcm) {
        tel = vsr_tel_open(lcm_url);
        if (!tel) fprintf(stderr, "versor-node: LCM unavailable, printing instead\n");
    }
    if (print_every < 0) print_every = tel ? 0 : 1000;

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;   /* no SA_RESTART: poll() returns EINTR */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    if (!quiet) fprintf(stderr, "versor-node: listening on %s (%s), SO_RCVBUF %d bytes\n", iface, fd_bus ? "CAN FD" : "classic CAN", can.rcvbuf);
    if (ready_file) {
        FILE *f = fopen(ready_file, "w");
        if (f) { fprintf(f, "%d\n", (int)getpid()); fclose(f); }
    }

    static node_ctx ctx;
    ctx.node = &node;
    ctx.can = &can;
    ctx.tel = tel;
    ctx.print_every = print_every;
    ctx.publish_every = publish_every;
    ctx.imu_every = imu_every;
    node_stats *stp = &ctx.st;
    uint64_t health_period_ns = health_hz > 0 ? (uint64_t)(1e9 / health_hz) : 0, last_health = mono_ns();
    struct rusage ru0;
    getrusage(RUSAGE_SELF, &ru0);

    while (!g_stop) {
        struct pollfd p = { .fd = can.fd, .events = POLLIN };
        int pr = poll(&p, 1, 10);
        if (pr > 0) {
            if (read_batch(&ctx) > 0) handle_batch(&ctx);
        } else {
            uint64_t t0 = mono_ns();
            size_t k = vsr_node_poll(&node, vsr_now_us(CLOCK_REALTIME));
            for (size_t j = 0; j < k; j++) output_record(&ctx);
            stp->logic_ns += mono_ns() - t0;
        }
        uint64_t now = mono_ns();
        if (health_period_ns && now - last_health >= health_period_ns) {
            last_health = now;
            vsr_tel_health_rec r;
            fill_health(&node, stp, &r);
            if (tel && vsr_tel_health(tel, &r) == 0) stp->health_pub++;
        }
    }

    /* Drain: whatever is already queued on the socket is processed before the
     * final counters (a sender that has finished has delivered everything). */
    while (read_batch(&ctx) > 0) handle_batch(&ctx);

    struct rusage ru1;
    getrusage(RUSAGE_SELF, &ru1);
    double cpu_us = (double)(ru1.ru_utime.tv_sec - ru0.ru_utime.tv_sec + ru1.ru_stime.tv_sec - ru0.ru_stime.tv_sec) * 1e6 +
                    (double)(ru1.ru_utime.tv_usec - ru0.ru_utime.tv_usec + ru1.ru_stime.tv_usec - ru0.ru_stime.tv_usec);
    vsr_tel_health_rec r;
    fill_health(&node, stp, &r);
    if (tel && vsr_tel_health(tel, &r) == 0) stp->health_pub++;

    const vsr_node_health *h = vsr_node_get_health(&node);
    const vsr_can_asm_stats *c = &h->can;
    printf("node.bus=%s\n", fd_bus ? "fd" : "classic");
    printf("node.socket_frames=%llu\nnode.kernel_drops=%llu\nnode.read_errors=%llu\nnode.recv_calls=%llu\n",
           (unsigned long long)stp->socket_frames, (unsigned long long)stp->kernel_drops,
           (unsigned long long)stp->read_errors, (unsigned long long)stp->recv_calls);
    printf("node.frames_rx=%u\nnode.frames_used=%u\nnode.frames_pending=%u\nnode.frames_rejected=%u\n",
           c->frames_rx, c->frames_used, c->frames_pending, vsr_can_asm_rejected(c));
    printf("node.err_frames=%u\nnode.rtr_frames=%u\nnode.unknown_id=%u\nnode.wrong_format=%u\nnode.bad_len=%u\n"
           "node.bad_crc=%u\nnode.bad_counter=%u\nnode.duplicates=%u\nnode.incomplete_frames=%u\n"
           "node.incomplete_samples=%u\nnode.asm_samples_ok=%u\nnode.counter_jumps=%u\nnode.counter_skipped=%u\n"
           "node.mag_late=%u\nnode.queue_overruns=%u\n",
           c->err_frames, c->rtr_frames, c->unknown_id, c->wrong_format, c->bad_len, c->bad_crc, c->bad_counter,
           c->duplicates, c->incomplete_frames, c->incomplete_samples, c->samples_ok, c->counter_jumps,
           c->counter_skipped, c->mag_late, c->queue_overruns);
    printf("node.samples_in=%u\nnode.samples_ok=%u\nnode.samples_lost=%u\nnode.dup_samples=%u\n"
           "node.time_backwards=%u\nnode.samples_invalid=%u\nnode.samples_clipped=%u\nnode.gaps_bridged=%u\n"
           "node.gaps_long=%u\nnode.invalid_periods=%u\nnode.stale_events=%u\nnode.resyncs=%u\n"
           "node.time_wraps=%u\nnode.att_rejected=%u\nnode.numeric_faults=%u\nnode.output_overruns=%u\n"
           "node.period_us=%u\nnode.period_changes=%u\n",
           h->samples_in, h->samples_ok, h->samples_lost, h->dup_samples, h->time_backwards, h->samples_invalid,
           h->samples_clipped, h->gaps_bridged, h->gaps_long, h->invalid_periods, h->stale_events, h->resyncs,
           h->time_wraps, h->att_rejected, h->numeric_faults, h->output_overruns, h->period_us,
           h->period_changes);
    printf("node.records=%llu\nnode.latency_worst_us=%llu\nnode.latency_mean_us=%.1f\n",
           (unsigned long long)stp->records, (unsigned long long)stp->lat_worst_us,
           stp->lat_n ? (double)stp->lat_sum_us / (double)stp->lat_n : 0.0);
    double busy_s = stp->last_out_ns > stp->first_in_ns ? (double)(stp->last_out_ns - stp->first_in_ns) * 1e-9 : 0.0;
    printf("node.busy_s=%.3f\nnode.samples_per_s=%.0f\n", busy_s, busy_s > 0 ? (double)stp->records / busy_s : 0.0);
    printf("node.cpu_us=%.0f\nnode.cpu_us_per_sample=%.3f\nnode.logic_ns_per_sample=%.0f\n", cpu_us,
           stp->records ? cpu_us / (double)stp->records : 0.0, stp->records ? (double)stp->logic_ns / (double)stp->records : 0.0);
    printf("node.lcm=%d\nnode.att_publish_failed=%llu\nnode.imu_publish_failed=%llu\nnode.health_published=%llu\n",
           tel != NULL, (unsigned long long)stp->att_pub_fail, (unsigned long long)stp->imu_pub_fail,
           (unsigned long long)stp->health_pub);
    const vsr_node_output *last = vsr_node_latest(&node);
    if (last) {
        printf("node.first_seq=%u\n", stp->first_seq);
        printf("node.last_seq=%u\nnode.last_time_us=%llu\nnode.q_last=%.9g,%.9g,%.9g,%.9g\nnode.status=%s\n", last->seq,
               (unsigned long long)last->sample_time_us, last->q_nb.w, last->q_nb.x, last->q_nb.y, last->q_nb.z,
               vsr_node_status_name((vsr_node_status)last->status));
    }
    fflush(stdout);
    vsr_tel_close(tel);
    vsr_canio_close(&can);
    return 0;
}
