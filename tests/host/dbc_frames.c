/* Host half of `make test-dbc`: encodes a fixed set of IMU samples (random
 * ones and every saturation / NaN / flag corner) with the library's encoders
 * and writes
 *   LOG       the frames as a `candump -L` log:  (t) vcan0 080#<hex>, FD as 0C0##1<hex>
 *   DUMP      the same frames as plain `candump vcan0` lines:  vcan0  080   [8]  11 22 ...
 *   EXPECTED  one JSON line per sample: exactly what the encoder was given
 * tools/can/dbc_check.py decodes LOG through tools/can/versor_imu.dbc with
 * cantools and compares every signal with EXPECTED.
 * Usage: dbc_frames LOG DUMP EXPECTED */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "versor/can_imu.h"

static unsigned long long rng_state = 0x5EED5EEDull;
static unsigned long long rnd(void)
{
    rng_state ^= rng_state >> 12; rng_state ^= rng_state << 25; rng_state ^= rng_state >> 27;
    return rng_state * 2685821657736338717ull;
}
static float urand(float a) { return (float)((double)(rnd() >> 11) / 9007199254740992.0 * 2.0 - 1.0) * a; }
static vsr_vec3 vrand(float a) { vsr_vec3 v = {urand(a), urand(a), urand(a)}; return v; }
static vsr_vec3 v3(float x, float y, float z) { vsr_vec3 v = {x, y, z}; return v; }

static void jnum(FILE *f, float x)
{
    if (isnan(x)) fputs("NaN", f);
    else if (isinf(x)) fputs(x > 0 ? "Infinity" : "-Infinity", f);
    else fprintf(f, "%.9g", (double)x);
}
static void jvec(FILE *f, const char *name, vsr_vec3 v)
{
    fprintf(f, ", \"%s\": [", name);
    jnum(f, v.x); fputs(", ", f); jnum(f, v.y); fputs(", ", f); jnum(f, v.z); fputs("]", f);
}

static void write_expected(FILE *f, const vsr_imu_sample *s, size_t nframes)
{
    fprintf(f, "{\"kind\": \"%s\", \"time_us\": %llu, \"seq\": %lu, \"counter\": %u, \"flags\": %u, "
               "\"valid\": %u, \"clip\": %u, \"has_mag\": %s, \"has_temp\": %s, \"frames\": %zu",
            s->kind == VSR_IMU_DELTA ? "delta" : "rate", (unsigned long long)s->time_us, (unsigned long)s->seq,
            s->counter, s->flags, s->valid, s->clip, s->has_mag ? "true" : "false", s->has_temp ? "true" : "false",
            nframes);
    jvec(f, "gyro", s->gyro_b); jvec(f, "accel", s->accel_b);
    jvec(f, "dtheta", s->dtheta_b); jvec(f, "dvel", s->dvel_b); jvec(f, "mag", s->mag_b);
    fputs(", \"temp\": ", f); jnum(f, s->temp_c);
    fputs("}\n", f);
}

static unsigned long long t_log_us = 1700000000000000ull;

static void write_frame(FILE *log, FILE *dump, const vsr_can_frame *fr)
{
    t_log_us += 250;
    bool fd = (fr->flags & VSR_CAN_FLAG_FD) != 0;
    fprintf(log, "(%llu.%06llu) vcan0 %03X#%s", t_log_us / 1000000u, t_log_us % 1000000u, (unsigned)fr->id,
            fd ? "#1" : "");
    fprintf(dump, "  vcan0  %03X  %s[%u]  ", (unsigned)fr->id, fd ? "" : " ", fr->len);
    for (unsigned i = 0; i < fr->len && i < VSR_CAN_MAX_DLEN; i++) {
        fprintf(log, "%02X", fr->data[i]);
        fprintf(dump, "%s%02X", i ? " " : "", fr->data[i]);
    }
    fputc('\n', log);
    fputc('\n', dump);
}

static void emit(FILE *log, FILE *dump, FILE *exp, const vsr_imu_sample *s)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_can_frame fr[VSR_CAN_CLASSIC_MAX_FRAMES];
    size_t n = 1;
    if (s->kind == VSR_IMU_DELTA) vsr_can_encode_fd(&ids, s, &fr[0]);
    else n = vsr_can_encode_classic(&ids, s, fr);
    write_expected(exp, s, n);
    for (size_t i = 0; i < n; i++) write_frame(log, dump, &fr[i]);
}

int main(int argc, char **argv)
{
    if (argc != 4) { fprintf(stderr, "usage: %s LOG DUMP EXPECTED\n", argv[0]); return 2; }
    FILE *log = fopen(argv[1], "w"), *dump = fopen(argv[2], "w"), *exp = fopen(argv[3], "w");
    if (!log || !dump || !exp) { perror("dbc_frames"); return 1; }
    const float gfs = 32767.0f * VSR_CAN_GYRO_LSB, afs = 32767.0f * VSR_CAN_ACCEL_LSB;
    unsigned count = 0;

    /* Classic: random in range, then the corners. */
    for (uint32_t k = 0; k < 400; k++) {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
        s.time_us = (k % 7u == 0) ? rnd() : 0xFFFFF000ull + 997u * k;   /* crosses the u32 wrap */
        s.seq = (k % 5u == 0) ? (uint32_t)rnd() : 65500u + k;             /* crosses the u16 wrap */
        s.counter = (uint8_t)(k % 15u);
        s.flags = (uint8_t)(rnd() & 0x0Eu);
        s.gyro_b = vrand(0.99f * gfs);
        s.accel_b = vrand(0.99f * afs);
        s.has_mag = (k % 4u) == 0;
        s.mag_b = vrand(327.0f);
        emit(log, dump, exp, &s); count++;
    }
    static const float edge[] = {0.0f, -0.0f, 1.0f, -1.0f, 1.001f, -1.001f, 2.0f, 1e30f, -1e30f};
    for (unsigned i = 0; i < sizeof edge / sizeof edge[0]; i++) {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
        s.time_us = 1000u * i; s.seq = i; s.counter = (uint8_t)(20u + i);   /* sent as counter % 15 */
        s.gyro_b = v3(edge[i] * gfs, -edge[i] * gfs, 0.5f * edge[i] * gfs);
        s.accel_b = v3(-edge[i] * afs, edge[i] * afs, 0.25f * edge[i] * afs);
        s.has_mag = true;
        s.mag_b = v3(edge[i] * 327.67f, -edge[i] * 327.67f, 100.0f);
        emit(log, dump, exp, &s); count++;
    }
    {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
        s.seq = 77; s.counter = 14; s.flags = VSR_IMU_F_FAULT | VSR_IMU_F_RESERVED;
        s.gyro_b = v3(NAN, 1.0f, -1.0f);
        s.accel_b = v3(INFINITY, -INFINITY, 3.0f);
        s.has_mag = true; s.mag_b = v3(1.0f, NAN, INFINITY);
        emit(log, dump, exp, &s); count++;
        s.gyro_b = v3(0.1f, 0.2f, 0.3f); s.accel_b = v3(0.0f, 0.0f, 9.80665f);
        s.valid = VSR_IMU_VALID_ACCEL;             /* sensor says gyro invalid */
        s.clip = 0x1C0 | 0x002;                    /* clip bits given by the sensor */
        s.mag_b = v3(20.0f, -5.0f, 43.0f);
        emit(log, dump, exp, &s); count++;
    }

    /* FD: random in range, then the corners. */
    for (uint32_t k = 0; k < 400; k++) {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
        s.time_us = (k % 3u == 0) ? rnd() : 1000000000000ull + 500u * k;
        s.seq = (uint32_t)rnd();
        s.counter = (uint8_t)rnd();
        s.flags = (uint8_t)(rnd() & 0x0Fu);
        s.dtheta_b = vrand(2.0f);
        s.dvel_b = vrand(200.0f);
        s.has_mag = (k % 3u) != 1;
        s.mag_b = vrand(327.0f);
        s.has_temp = (k % 5u) != 2;
        s.temp_c = urand(100.0f);
        emit(log, dump, exp, &s); count++;
    }
    static const float fedge[] = {0.0f, 1e-9f, -1e-9f, 2.147f, -2.147f, 2.2f, -3.0f, 1e30f};
    for (unsigned i = 0; i < sizeof fedge / sizeof fedge[0]; i++) {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
        s.time_us = 0xFFFFFFFFFFFFFFFFull - i; s.seq = 0xFFFFFFFFu - i; s.counter = (uint8_t)(255u - i);
        s.dtheta_b = v3(fedge[i], -fedge[i], 0.5f * fedge[i]);
        s.dvel_b = v3(100.0f * fedge[i], -100.0f * fedge[i], 1.0f);
        s.has_mag = true; s.mag_b = v3(fedge[i] * 152.6f, -fedge[i] * 152.6f, 0.0f);
        s.has_temp = true; s.temp_c = fedge[i] * 152.6f;
        emit(log, dump, exp, &s); count++;
    }
    {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
        s.dtheta_b = v3(NAN, 0.001f, -0.001f);
        s.dvel_b = v3(0.5f, -INFINITY, NAN);
        s.has_mag = true; s.mag_b = v3(1.0f, NAN, 2.0f);
        s.has_temp = true; s.temp_c = NAN;
        emit(log, dump, exp, &s); count++;
        s.dtheta_b = v3(0.01f, 0.0f, 0.0f); s.dvel_b = v3(0.0f, 0.0f, 0.0f);
        s.valid = VSR_IMU_VALID_GYRO;   /* dvel and mag invalid */
        s.clip = 0x004;                 /* a dtheta clip bit from the sensor */
        s.mag_b = v3(1.0f, 2.0f, 3.0f);
        emit(log, dump, exp, &s); count++;
    }
    fclose(log); fclose(dump); fclose(exp);
    fprintf(stderr, "dbc_frames: %u samples\n", count);
    return 0;
}
