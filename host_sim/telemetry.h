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

/* The node's counters, totals since start, as published on VERSOR_HEALTH
 * (node_health_t without utime, which vsr_tel_health stamps). Reject classes
 * as in docs/can.md; which node counters each field adds: docs/lcm.md. */
typedef struct vsr_tel_health_rec {
    int64_t frames_received;   /* CAN frames read from the socket */
    int64_t rx_bad_crc;        /* frames rejected: CRC mismatch */
    int64_t rx_bad_length;     /* frames rejected: wrong length */
    int64_t rx_unknown_id;     /* frames rejected: identifier not ours */
    int64_t rx_duplicate;      /* frames rejected: repeated counter */
    int64_t rx_counter_jump;   /* counter jumps (samples lost in between) */
    int64_t rx_time_backwards; /* samples rejected: time went backwards */
    int64_t rx_incomplete;     /* samples dropped: never completed */
    int64_t samples_ok;        /* samples assembled and used */
    int64_t samples_lost;      /* samples missing according to counter / seq */
    int64_t gaps_bridged;      /* short gaps integrated over */
    int64_t invalid_periods;   /* times the output went invalid */
    int64_t kernel_drops;      /* socket drops (SO_RXQ_OVFL) */
    int64_t worst_latency_us;  /* worst receive-to-publish latency, us */
    int64_t mean_latency_us;   /* mean receive-to-publish latency, us */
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
