/* versor host telemetry: publishes the node's and the simulator's records on
 * LCM (types in tools/lcmtypes/, channels in docs/lcm.md) from plain
 * C values, so callers never include an LCM header.
 *
 * Host-only (Linux). Every publish function stamps utime with the wall-clock
 * time of the call (CLOCK_REALTIME, microseconds since the Unix epoch) and
 * returns 0 on success, -1 when LCM refused the message. Build and link:
 * $(TELEMETRY_OBJS) $(TELEMETRY_LIBS), compile with $(TELEMETRY_CFLAGS)
 * (mk/lcm.mk). */
#ifndef VERSOR_HOST_TELEMETRY_H
#define VERSOR_HOST_TELEMETRY_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* LCM channel names (docs/lcm.md). */
#define VSR_TEL_CH_ATTITUDE "VERSOR_ATTITUDE"
#define VSR_TEL_CH_TRUTH    "VERSOR_TRUTH"
#define VSR_TEL_CH_IMU      "VERSOR_IMU"
#define VSR_TEL_CH_HEALTH   "VERSOR_HEALTH"
#define VSR_TEL_CH_SIM      "VERSOR_SIM"

/* attitude_t.status values (equal to versor_attitude_t's STATUS_* constants). */
#define VSR_TEL_STATUS_VALID    0
#define VSR_TEL_STATUS_DEGRADED 1
#define VSR_TEL_STATUS_INVALID  2

/* An open LCM publisher (opaque). */
typedef struct vsr_tel vsr_tel;

/* The node's counters, totals since start (frames_pending, period_us: gauges), as
 * published on VERSOR_HEALTH (node_health_t without utime, which
 * vsr_tel_health stamps), in the type's order. One field per counter of
 * vsr_node_health; each field's node counter: docs/lcm.md. Frame account:
 * frames_received == frames_used + frames_pending + rx_bad_crc .. rx_incomplete_frames. */
typedef struct vsr_tel_health_rec {
    int64_t frames_received;      /* frames read from the socket and pushed to the node */
    int64_t frames_used;          /* frames of samples emitted, plus late MAG frames */
    int64_t frames_pending;       /* frames now in partial samples (a gauge) */
    int64_t rx_bad_crc;           /* frames rejected: CRC mismatch */
    int64_t rx_bad_length;        /* frames rejected: our identifier, wrong length */
    int64_t rx_unknown_id;        /* frames rejected: identifier not ours, extended id */
    int64_t rx_wrong_format;      /* frames rejected: wrong FD flag or encoding */
    int64_t rx_error_frames;      /* frames rejected: error frames */
    int64_t rx_remote_frames;     /* frames rejected: remote requests */
    int64_t rx_bad_counter;       /* frames rejected: classic counter 15 */
    int64_t rx_duplicate;         /* frames rejected: frame type repeated for one counter */
    int64_t rx_incomplete_frames; /* frames rejected: of samples never completed */
    int64_t rx_incomplete;        /* samples given up, never completed */
    int64_t rx_counter_jump;      /* samples whose counter is not the previous + 1 */
    int64_t rx_counter_skipped;   /* counter values those jumps skipped (a hint) */
    int64_t rx_mag_late;          /* MAG frames accepted after their sample */
    int64_t rx_queue_overruns;    /* completed samples nobody popped, dropped */
    int64_t rx_time_backwards;    /* samples dropped: time went backwards */
    int64_t samples_in;           /* samples the node took from the assembler */
    int64_t samples_ok;           /* samples taken in time order */
    int64_t samples_duplicate;    /* samples dropped: same seq and time again */
    int64_t samples_invalid;      /* samples not integrated: sensor-invalid */
    int64_t samples_clipped;      /* samples taken with clip bits set */
    int64_t samples_lost;         /* samples (seqs) passed over */
    int64_t gaps_bridged;         /* gaps of 1..bridge_max samples integrated over */
    int64_t gaps_long;            /* longer gaps, not integrated across */
    int64_t invalid_periods;      /* times the status entered INVALID */
    int64_t stale_events;         /* times the input went stale */
    int64_t resyncs;              /* timeline restarts */
    int64_t time_wraps;           /* classic u32 time wraps crossed */
    int64_t att_rejected;         /* samples the integrator refused */
    int64_t numeric_faults;       /* non-finite attitudes caught */
    int64_t output_overruns;      /* records nobody popped, dropped */
    int64_t period_changes;       /* times the learned period was learned again */
    int64_t period_us;            /* the sample period in use (a gauge) */
    int64_t kernel_drops;         /* frames dropped by the kernel (SO_RXQ_OVFL) */
    int64_t worst_latency_us;     /* worst receive-to-publish latency, us */
    int64_t mean_latency_us;      /* mean receive-to-publish latency, us */
} vsr_tel_health_rec;

/* Opens an LCM publisher on url; NULL url means $LCM_DEFAULT_URL or LCM's
 * default (udpm://239.255.76.67:7667?ttl=0). Returns NULL, after saying why
 * on stderr, when LCM cannot be created (e.g. no multicast route). */
vsr_tel *vsr_tel_open(const char *url);

/* Closes the publisher; NULL is allowed. */
void vsr_tel_close(vsr_tel *t);

/* VERSOR_ATTITUDE: q = q_nb (w, x, y, z), body -> NED; rate = omega_b, rad/s;
 * status one of VSR_TEL_STATUS_*. */
int vsr_tel_attitude(vsr_tel *t, int64_t sample_time_us, int32_t seq,
                     const float q[4], const float rate[3], int8_t status);

/* VERSOR_IMU: the decoded sample (body frame): gyro rad/s, accel m/s^2,
 * mag uT or NULL when the sample carries none (then has_mag = 0). */
int vsr_tel_imu(vsr_tel *t, int64_t sample_time_us, int32_t seq,
                const float gyro[3], const float accel[3], const float mag[3],
                int32_t flags);

/* VERSOR_HEALTH: the node's counters. */
int vsr_tel_health(vsr_tel *t, const vsr_tel_health_rec *h);

/* VERSOR_TRUTH: the simulator's true q_nb (w, x, y, z) and omega_b (rad/s)
 * at the sample with this seq / sample_time_us. */
int vsr_tel_truth(vsr_tel *t, int64_t sample_time_us, int32_t seq,
                  const double q[4], const double omega[3]);

/* VERSOR_SIM: simulator progress; done != 0 in the last message of a run. */
int vsr_tel_sim(vsr_tel *t, const char *scenario, double sim_time,
                int64_t frames_sent, int64_t samples_sent, int64_t faults,
                int done);

#ifdef __cplusplus
}
#endif

#endif /* VERSOR_HOST_TELEMETRY_H */
