/* LCM publishing of the versor records (see telemetry.h). Host-only. */
#include "telemetry.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "versor_attitude_t.h"
#include "versor_imu_sample_t.h"
#include "versor_node_health_t.h"
#include "versor_sim_status_t.h"
#include "versor_truth_t.h"

#if VSR_TEL_STATUS_VALID != VERSOR_ATTITUDE_T_STATUS_VALID || \
    VSR_TEL_STATUS_DEGRADED != VERSOR_ATTITUDE_T_STATUS_DEGRADED || \
    VSR_TEL_STATUS_INVALID != VERSOR_ATTITUDE_T_STATUS_INVALID
#error "telemetry.h status values differ from attitude_t.lcm"
#endif

struct vsr_tel {
    lcm_t *lcm;
};

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + (int64_t)(ts.tv_nsec / 1000);
}

vsr_tel *vsr_tel_open(const char *url)
{
    vsr_tel *t = malloc(sizeof *t);
    if (t == NULL) {
        fprintf(stderr, "telemetry: out of memory\n");
        return NULL;
    }
    t->lcm = lcm_create(url);
    if (t->lcm == NULL) {
        const char *env = getenv("LCM_DEFAULT_URL");
        const char *shown = url != NULL ? url
                          : (env != NULL && env[0] != '\0') ? env
                          : "udpm://239.255.76.67:7667?ttl=0 (LCM default)";
        fprintf(stderr,
                "telemetry: cannot open LCM on %s; UDP multicast needs a route "
                "(ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo)\n",
                shown);
        free(t);
        return NULL;
    }
    return t;
}

void vsr_tel_close(vsr_tel *t)
{
    if (t == NULL) {
        return;
    }
    lcm_destroy(t->lcm);
    free(t);
}

int vsr_tel_attitude(vsr_tel *t, int64_t sample_time_us, int32_t seq,
                     const float q[4], const float rate[3], int8_t status)
{
    versor_attitude_t m;
    memset(&m, 0, sizeof m);
    m.utime = wall_us();
    m.sample_time_us = sample_time_us;
    m.seq = seq;
    memcpy(m.q, q, sizeof m.q);
    memcpy(m.rate, rate, sizeof m.rate);
    m.status = status;
    return versor_attitude_t_publish(t->lcm, VSR_TEL_CH_ATTITUDE, &m) == 0 ? 0 : -1;
}

int vsr_tel_imu(vsr_tel *t, int64_t sample_time_us, int32_t seq,
                const float gyro[3], const float accel[3], const float mag[3],
                int32_t flags)
{
    versor_imu_sample_t m;
    memset(&m, 0, sizeof m);
    m.utime = wall_us();
    m.sample_time_us = sample_time_us;
    m.seq = seq;
    memcpy(m.gyro, gyro, sizeof m.gyro);
    memcpy(m.accel, accel, sizeof m.accel);
    if (mag != NULL) {
        memcpy(m.mag, mag, sizeof m.mag);
        m.has_mag = 1;
    }
    m.flags = flags;
    return versor_imu_sample_t_publish(t->lcm, VSR_TEL_CH_IMU, &m) == 0 ? 0 : -1;
}

int vsr_tel_health(vsr_tel *t, const vsr_tel_health_rec *h)
{
    versor_node_health_t m;
    m.utime = wall_us();
    m.frames_received = h->frames_received;
    m.frames_used = h->frames_used;
    m.frames_pending = h->frames_pending;
    m.rx_bad_crc = h->rx_bad_crc;
    m.rx_bad_length = h->rx_bad_length;
    m.rx_unknown_id = h->rx_unknown_id;
    m.rx_wrong_format = h->rx_wrong_format;
    m.rx_error_frames = h->rx_error_frames;
    m.rx_remote_frames = h->rx_remote_frames;
    m.rx_bad_counter = h->rx_bad_counter;
    m.rx_duplicate = h->rx_duplicate;
    m.rx_incomplete_frames = h->rx_incomplete_frames;
    m.rx_incomplete = h->rx_incomplete;
    m.rx_counter_jump = h->rx_counter_jump;
    m.rx_counter_skipped = h->rx_counter_skipped;
    m.rx_mag_late = h->rx_mag_late;
    m.rx_queue_overruns = h->rx_queue_overruns;
    m.rx_time_backwards = h->rx_time_backwards;
    m.samples_in = h->samples_in;
    m.samples_ok = h->samples_ok;
    m.samples_duplicate = h->samples_duplicate;
    m.samples_invalid = h->samples_invalid;
    m.samples_clipped = h->samples_clipped;
    m.samples_lost = h->samples_lost;
    m.gaps_bridged = h->gaps_bridged;
    m.gaps_long = h->gaps_long;
    m.invalid_periods = h->invalid_periods;
    m.stale_events = h->stale_events;
    m.resyncs = h->resyncs;
    m.time_wraps = h->time_wraps;
    m.att_rejected = h->att_rejected;
    m.numeric_faults = h->numeric_faults;
    m.output_overruns = h->output_overruns;
    m.period_changes = h->period_changes;
    m.period_us = h->period_us;
    m.kernel_drops = h->kernel_drops;
    m.worst_latency_us = h->worst_latency_us;
    m.mean_latency_us = h->mean_latency_us;
    return versor_node_health_t_publish(t->lcm, VSR_TEL_CH_HEALTH, &m) == 0 ? 0 : -1;
}

int vsr_tel_truth(vsr_tel *t, int64_t sample_time_us, int32_t seq,
                  const double q[4], const double omega[3])
{
    versor_truth_t m;
    m.utime = wall_us();
    m.sample_time_us = sample_time_us;
    m.seq = seq;
    memcpy(m.q, q, sizeof m.q);
    memcpy(m.omega, omega, sizeof m.omega);
    return versor_truth_t_publish(t->lcm, VSR_TEL_CH_TRUTH, &m) == 0 ? 0 : -1;
}

int vsr_tel_sim(vsr_tel *t, const char *scenario, double sim_time,
                int64_t frames_sent, int64_t samples_sent, int64_t faults,
                int done)
{
    versor_sim_status_t m;
    m.utime = wall_us();
    /* The generated type holds a non-const char *; LCM only reads it. */
    m.scenario = (char *)(scenario != NULL ? scenario : "");
    m.sim_time = sim_time;
    m.frames_sent = frames_sent;
    m.samples_sent = samples_sent;
    m.faults_injected = faults;
    m.done = (int8_t)(done != 0);
    return versor_sim_status_t_publish(t->lcm, VSR_TEL_CH_SIM, &m) == 0 ? 0 : -1;
}
