/* Publishes deterministic versor records through host_sim/telemetry.c, so a
 * subscriber (tools/tests/tel_check.py, tools/versor-monitor) can check every
 * field on the other side of real LCM. For sample i (seq = 100 + i):
 *   truth    q = rotation of a_i = 0.05 i rad about unit (1, 2, 2)/3, omega = (0.1, -0.2, 0.3)
 *   attitude q = float(truth q), rate = (0.1, -0.2, 0.3), status = i % 3
 *   imu      gyro = (0.1, -0.2, 0.3), accel = (0, 0, -9.80665), mag = (20, 0, 45) on even i only,
 *            flags = i
 * then one health record with counter k = 1000 k + count and one sim status
 * ("telemetry-selftest", sim_time = 0.01 count, frames 3 count, samples count,
 * faults 7, done 1).
 * Usage: tel_publish [count [period_ms]]   (default 5 samples, 20 ms apart). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "telemetry.h"

static void sleep_ms(long ms)
{
    struct timespec ts = { ms / 1000, (ms % 1000) * 1000000L };
    nanosleep(&ts, NULL);
}

int main(int argc, char **argv)
{
    int count = argc > 1 ? atoi(argv[1]) : 5;
    long period_ms = argc > 2 ? atol(argv[2]) : 20;
    vsr_tel *t = vsr_tel_open(NULL);
    if (t == NULL) {
        return 2;
    }
    int fails = 0;
    const double axis[3] = { 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0 };
    const float rate[3] = { 0.1f, -0.2f, 0.3f };
    const double omega[3] = { 0.1, -0.2, 0.3 };
    const float accel[3] = { 0.0f, 0.0f, -9.80665f };
    const float mag[3] = { 20.0f, 0.0f, 45.0f };
    for (int i = 0; i < count; i++) {
        int32_t seq = 100 + i;
        int64_t ts = 1000000 + 10000 * (int64_t)i;
        double a = 0.05 * i;
        double s = sin(0.5 * a);
        double qt[4] = { cos(0.5 * a), s * axis[0], s * axis[1], s * axis[2] };
        float qe[4] = { (float)qt[0], (float)qt[1], (float)qt[2], (float)qt[3] };
        fails += vsr_tel_truth(t, ts, seq, qt, omega) != 0;
        fails += vsr_tel_imu(t, ts, seq, rate, accel, (i % 2 == 0) ? mag : NULL, i) != 0;
        fails += vsr_tel_attitude(t, ts, seq, qe, rate, (int8_t)(i % 3)) != 0;
        sleep_ms(period_ms);
    }
    vsr_tel_health_rec h;
    int64_t *c = &h.frames_received;
    for (int k = 0; k < (int)(sizeof h / sizeof h.frames_received); k++) {
        c[k] = 1000 * (int64_t)(k + 1) + count;
    }
    fails += vsr_tel_health(t, &h) != 0;
    fails += vsr_tel_sim(t, "telemetry-selftest", 0.01 * count, 3 * (int64_t)count,
                         count, 7, 1) != 0;
    vsr_tel_close(t);
    if (fails != 0) {
        fprintf(stderr, "tel_publish: %d publish calls failed\n", fails);
        return 1;
    }
    printf("tel_publish: published %d samples + health + sim\n", count);
    return 0;
}
