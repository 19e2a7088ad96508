/* The CAN IMU codec and the sample assembler (docs/can.md): byte layout,
 * round trips within half an LSB, every saturation/NaN corner, every decoder
 * error, and the assembler's reject classes counted exactly, with
 * interleaving, reordering, loss, late MAG and random garbage. */
#include "vt.h"
#include "versor/can_imu.h"
#include "versor/vec3.h"
#include <string.h>

#define PI_D 3.14159265358979323846

static vsr_vec3 v3(float x, float y, float z) { vsr_vec3 v; v.x = x; v.y = y; v.z = z; return v; }
static float comp(vsr_vec3 v, int i) { return i == 0 ? v.x : (i == 1 ? v.y : v.z); }
static float urand(vt_rng *r, double lo, double hi) { return (float)vt_rng_uniform(r, lo, hi); }
static vsr_vec3 vrand(vt_rng *r, double a) { return v3(urand(r, -a, a), urand(r, -a, a), urand(r, -a, a)); }

/* Accounting invariant of vsr_can_asm_stats. */
static bool balanced(const vsr_can_asm_stats *st)
{
    return st->frames_rx == st->frames_used + vsr_can_asm_rejected(st) + st->frames_pending;
}

static vsr_imu_sample rate_sample(uint32_t seq, vt_rng *r)
{
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.seq = seq;
    s.counter = (uint8_t)(seq % 15u);
    s.time_us = 5000u + 1000u * (uint64_t)seq;
    s.gyro_b = vrand(r, 30.0);
    s.accel_b = vrand(r, 150.0);
    return s;
}

static vsr_imu_sample delta_sample(uint32_t seq, vt_rng *r)
{
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
    s.seq = seq;
    s.counter = (uint8_t)(seq & 0xFFu);
    s.time_us = 0x123456789ull + 500u * (uint64_t)seq;
    s.dtheta_b = vrand(r, 2.0);
    s.dvel_b = vrand(r, 200.0);
    s.has_temp = true;
    s.temp_c = urand(r, -40.0, 85.0);
    return s;
}

/* ---- constants, layout ------------------------------------------------ */

static void scaling_constants(void)
{
    /* Within half a float ulp of the double values. */
    VT_NEAR(VSR_CAN_GYRO_LSB, 2000.0 * PI_D / 180.0 / 32767.0, 6e-8 * VSR_CAN_GYRO_LSB);
    VT_NEAR(VSR_CAN_ACCEL_LSB, 16.0 * 9.80665 / 32767.0, 6e-8 * VSR_CAN_ACCEL_LSB);
    VT_NEAR(VSR_CAN_MAG_LSB, 0.01, 1e-9);
    VT_NEAR(VSR_CAN_DTHETA_LSB, 1e-9, 1e-16);
    VT_NEAR(VSR_CAN_DVEL_LSB, 1e-7, 1e-14);
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(ids.classic_base == 0x080 && ids.fd_id == 0x0C0 && vsr_can_ids_ok(&ids));
    ids.fd_id = 0x083;
    VT_CHECK(!vsr_can_ids_ok(&ids));
    ids.fd_id = 0x800;
    VT_CHECK(!vsr_can_ids_ok(&ids));
    ids.fd_id = 0x0C0; ids.classic_base = 0x7FD;
    VT_CHECK(!vsr_can_ids_ok(&ids));
    VT_CHECK(vsr_can_counter_next(VSR_IMU_RATE, 14) == 0 && vsr_can_counter_next(VSR_IMU_RATE, 3) == 4);
    VT_CHECK(vsr_can_counter_next(VSR_IMU_DELTA, 255) == 0 && vsr_can_counter_next(VSR_IMU_DELTA, 14) == 15);
}

/* The bytes on the wire for a known sample, against docs/can.md's tables. */
static void classic_layout(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.time_us = 0x1122334455667788ull;   /* only the low 32 bits go out */
    s.seq = 0x0001ABCDu;                 /* only the low 16 */
    s.counter = 20;                      /* 20 % 15 = 5 */
    s.flags = VSR_IMU_F_FAULT;
    s.gyro_b = v3(1.0f * VSR_CAN_GYRO_LSB, -2.0f * VSR_CAN_GYRO_LSB, 300.0f * VSR_CAN_GYRO_LSB);
    s.accel_b = v3(-32767.0f * VSR_CAN_ACCEL_LSB, 0.0f, 256.0f * VSR_CAN_ACCEL_LSB);
    s.has_mag = true;
    s.mag_b = v3(0.01f, -0.02f, 655.35f);
    vsr_can_frame f[4];
    VT_CHECK(vsr_can_encode_classic(&ids, &s, f) == 4);
    static const uint8_t time6[7] = {0x88, 0x77, 0x66, 0x55, 0xCD, 0xAB, 0x05 | ((VSR_IMU_F_FAULT | VSR_IMU_F_MAG) << 4)};
    static const uint8_t gyro6[7] = {0x01, 0x00, 0xFE, 0xFF, 0x2C, 0x01, 0x85};
    static const uint8_t acc6[7] = {0x01, 0x80, 0x00, 0x00, 0x00, 0x01, 0x85};
    static const uint8_t mag6[7] = {0x01, 0x00, 0xFE, 0xFF, 0xFF, 0x7F, 0xC5}; /* 65535 > 32767: z clipped */
    const uint8_t *want[4] = {time6, gyro6, acc6, mag6};
    int bad = 0;
    for (int k = 0; k < 4; k++) {
        VT_CHECK(f[k].id == 0x080u + (uint32_t)k && f[k].len == 8 && f[k].flags == 0);
        for (int i = 0; i < 7; i++) if (f[k].data[i] != want[k][i]) bad++;
        uint8_t crcin[9] = {(uint8_t)f[k].id, 0x00};
        for (int i = 0; i < 7; i++) crcin[2 + i] = f[k].data[i];
        VT_CHECK(f[k].data[7] == vsr_crc8h2f(crcin, 9));
    }
    VT_CHECK(bad == 0);
}

static void fd_layout(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
    s.counter = 0xA5;
    s.seq = 0xDEADBEEFu;
    s.time_us = 0x0102030405060708ull;
    s.dtheta_b = v3(1e-9f, -1e-9f, 0.0f);
    s.dvel_b = v3(0.0f, 1e-7f * 256.0f, -1e-7f * 65536.0f);
    s.has_temp = true;
    s.temp_c = -0.01f;
    vsr_can_frame f;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(f.id == 0x0C0 && f.len == 48 && (f.flags & VSR_CAN_FLAG_FD));
    static const uint8_t want[48] = {
        0, 0, 0xA5, 0x30, 0xEF, 0xBE, 0xAD, 0xDE, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,
        0x01, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0,
        0, 0, 0, 0, 0x00, 0x01, 0, 0, 0x00, 0x00, 0xFF, 0xFF,
        0x00, 0x80, 0x00, 0x80, 0x00, 0x80, 0xFF, 0xFF};
    int bad = 0;
    for (int i = 2; i < 48; i++) if (f.data[i] != want[i]) bad++;
    VT_CHECK(bad == 0);
    uint8_t crcin[48] = {0xC0, 0x00};
    for (int i = 2; i < 48; i++) crcin[i] = f.data[i];
    uint16_t crc = vsr_crc16_ccitt(crcin, 48);
    VT_CHECK(f.data[0] == (crc & 0xFF) && f.data[1] == (crc >> 8));
}

/* ---- round trips ------------------------------------------------------ */

static void classic_round_trip(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(77);
    double worst[3] = {0, 0, 0};
    int bad = 0;
    for (int t = 0; t < 2000; t++) {
        vsr_imu_sample s = rate_sample((uint32_t)vt_rng_u64(&r), &r);
        s.time_us = vt_rng_u64(&r);
        s.flags = (uint8_t)(vt_rng_u64(&r) & 0x0Fu);   /* F_MAG too: the wire's follows has_mag */
        s.has_mag = (t % 3) == 0;
        s.mag_b = vrand(&r, 300.0);
        vsr_can_frame f[4];
        size_t n = vsr_can_encode_classic(&ids, &s, f);
        if (n != (s.has_mag ? 4u : 3u)) { bad++; continue; }
        for (size_t k = 0; k < n; k++) {
            vsr_can_msg m;
            if (vsr_can_decode(&ids, &f[k], &m) != VSR_CAN_OK || m.type != k || m.counter != s.counter) { bad++; continue; }
            if (k == 0) {
                unsigned fl = (s.flags & ~VSR_IMU_F_MAG) | (s.has_mag ? VSR_IMU_F_MAG : 0u);
                if (m.time_us != (uint32_t)s.time_us || m.seq != (uint16_t)s.seq || m.flags != fl) bad++;
                continue;
            }
            vsr_vec3 in = k == 1 ? s.gyro_b : (k == 2 ? s.accel_b : s.mag_b);
            double lsb = k == 1 ? VSR_CAN_GYRO_LSB : (k == 2 ? VSR_CAN_ACCEL_LSB : VSR_CAN_MAG_LSB);
            if (!m.valid || m.clip != 0) bad++;
            for (int i = 0; i < 3; i++) {
                double e = (fabs((double)comp(m.v, i) - (double)comp(in, i)) - 3e-7 * fabs((double)comp(in, i))) / lsb;
                if (e > worst[k - 1]) worst[k - 1] = e;
            }
        }
    }
    VT_CHECK(bad == 0);
    VT_LE(worst[0], 0.5);
    VT_LE(worst[1], 0.5);
    VT_LE(worst[2], 0.5);
}

static void fd_round_trip(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(78);
    double worst_th = 0, worst_dv = 0, worst_mag = 0, worst_t = 0;
    int bad = 0;
    for (int t = 0; t < 2000; t++) {
        vsr_imu_sample s = delta_sample((uint32_t)vt_rng_u64(&r), &r);
        s.time_us = vt_rng_u64(&r);
        s.counter = (uint8_t)vt_rng_u64(&r);
        s.flags = (uint8_t)(vt_rng_u64(&r) & 0x0Fu);
        s.has_mag = (t % 2) == 0;
        s.mag_b = vrand(&r, 320.0);
        vsr_can_frame f;
        vsr_can_encode_fd(&ids, &s, &f);
        vsr_can_msg m;
        if (vsr_can_decode(&ids, &f, &m) != VSR_CAN_OK || m.type != VSR_CAN_MSG_FD) { bad++; continue; }
        const vsr_imu_sample *d = &m.fd;
        unsigned wantv = VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL | (s.has_mag ? VSR_IMU_VALID_MAG : 0u);
        unsigned wantf = (s.flags & ~VSR_IMU_F_MAG) | (s.has_mag ? VSR_IMU_F_MAG : 0u);
        if (d->kind != VSR_IMU_DELTA || d->time_us != s.time_us || d->seq != s.seq || d->counter != s.counter ||
            d->flags != wantf || d->valid != wantv || d->clip != 0 || d->has_mag != s.has_mag || !d->has_temp) bad++;
        for (int i = 0; i < 3; i++) {
            /* Half an LSB plus the float roundings of the scale, the int -> float
             * conversion and the products (5 x 2^-24 relative): float's 24 bits
             * limit the FD resolution above 2^24 LSB. */
            double eth = fabs((double)comp(d->dtheta_b, i) - (double)comp(s.dtheta_b, i)) -
                         3e-7 * fabs((double)comp(s.dtheta_b, i));
            double edv = fabs((double)comp(d->dvel_b, i) - (double)comp(s.dvel_b, i)) -
                         3e-7 * fabs((double)comp(s.dvel_b, i));
            if (eth / 1e-9 > worst_th) worst_th = eth / 1e-9;
            if (edv / 1e-7 > worst_dv) worst_dv = edv / 1e-7;
            if (s.has_mag) {
                double em = (fabs((double)comp(d->mag_b, i) - (double)comp(s.mag_b, i)) - 3e-7 * fabs((double)comp(s.mag_b, i))) / 0.01;
                if (em > worst_mag) worst_mag = em;
            }
        }
        double et = (fabs((double)d->temp_c - (double)s.temp_c) - 3e-7 * fabs((double)s.temp_c)) / 0.01;
        if (et > worst_t) worst_t = et;
    }
    VT_CHECK(bad == 0);
    VT_LE(worst_th, 0.5);
    VT_LE(worst_dv, 0.5);
    VT_LE(worst_mag, 0.5);
    VT_LE(worst_t, 0.5);
}

/* ---- saturation, NaN, rounding corners -------------------------------- */

static int16_t gyro_raw(const vsr_can_frame *f, int i)
{
    return (int16_t)(f->data[2 * i] | (f->data[2 * i + 1] << 8));
}

static void classic_corners(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
    vsr_can_frame f[4];
    vsr_can_msg m;
    float fs = 32767.0f * VSR_CAN_GYRO_LSB;

    /* Exactly full scale: +-32767, not clipped. */
    s.gyro_b = v3(fs, -fs, 0.0f);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(gyro_raw(&f[1], 0) == 32767 && gyro_raw(&f[1], 1) == -32767 && gyro_raw(&f[1], 2) == 0);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.clip == 0 && m.valid);

    /* Beyond full scale and infinities: saturate, clip bit per axis. */
    s.gyro_b = v3(fs * 1.001f, -INFINITY, 1e30f);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(gyro_raw(&f[1], 0) == 32767 && gyro_raw(&f[1], 1) == -32767 && gyro_raw(&f[1], 2) == 32767);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.clip == 7 && m.valid);
    s.gyro_b = v3(0.0f, -fs * 2.0f, 0.0f);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.clip == 2 && m.raw[1] == -32767);

    /* NaN: that axis 0, the frame's valid bit clear, no clip. */
    s.gyro_b = v3(1.0f, NAN, -1.0f);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && !m.valid && m.clip == 0 && m.raw[1] == 0);
    VT_CHECK(m.raw[0] == 939 && m.raw[2] == -939);       /* 1 rad/s = 938.7 LSB */
    VT_CHECK(vsr_can_decode(&ids, &f[2], &m) == VSR_CAN_OK && m.valid);   /* ACCEL unaffected */

    /* Rounding to nearest, half an LSB either side of the boundary. */
    float lsb = VSR_CAN_GYRO_LSB;
    s.gyro_b = v3(0.49f * lsb, 0.51f * lsb, -0.51f * lsb);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(gyro_raw(&f[1], 0) == 0 && gyro_raw(&f[1], 1) == 1 && gyro_raw(&f[1], 2) == -1);
    s.gyro_b = v3(1000.49f * lsb, -1000.51f * lsb, 32766.6f * lsb);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(gyro_raw(&f[1], 0) == 1000 && gyro_raw(&f[1], 1) == -1001 && gyro_raw(&f[1], 2) == 32767);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.clip == 0);

    /* Input valid bit clear and input clip bits are sent as given. */
    s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.valid = VSR_IMU_VALID_GYRO;
    s.clip = 0x010;   /* accel y */
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(vsr_can_decode(&ids, &f[2], &m) == VSR_CAN_OK && !m.valid && m.clip == 2);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.valid && m.clip == 0);

    /* -32768 is never sent but decodes as itself. */
    f[1].data[0] = 0x00; f[1].data[1] = 0x80;
    vsr_can_seal(&f[1]);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.raw[0] == -32768);
    VT_NEAR(m.v.x, -32768.0 * (2000.0 * PI_D / 180.0 / 32767.0), 1e-5);

    /* Accel full scale is 16 g. */
    s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.accel_b = v3(16.0f * 9.80665f, -16.0f * 9.80665f, 8.0f * 9.80665f);
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(vsr_can_decode(&ids, &f[2], &m) == VSR_CAN_OK && m.raw[0] == 32767 && m.raw[1] == -32767 &&
             (m.raw[2] == 16383 || m.raw[2] == 16384) && m.clip == 0);
}

static void fd_corners(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
    vsr_can_frame f;
    vsr_can_msg m;

    /* int32 saturation: 2.147483647 rad is the largest delta-angle. */
    s.dtheta_b = v3(2.2f, -2.2f, 2.0f);
    s.dvel_b = v3(INFINITY, -300.0f, 1.0f);
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK);
    VT_NEAR(m.fd.dtheta_b.x, 2.147483647, 1e-6);
    VT_NEAR(m.fd.dtheta_b.y, -2.147483647, 1e-6);
    VT_NEAR(m.fd.dtheta_b.z, 2.0, 1e-6);
    VT_NEAR(m.fd.dvel_b.x, 214.7483647, 1e-4);
    VT_NEAR(m.fd.dvel_b.y, -214.7483647, 1e-4);
    VT_CHECK(m.fd.clip == (VSR_IMU_CLIP_GYRO | VSR_IMU_CLIP_ACCEL));
    VT_CHECK(m.fd.valid == (VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL));
    VT_CHECK(f.data[16] == 0xFF && f.data[17] == 0xFF && f.data[18] == 0xFF && f.data[19] == 0x7F);
    VT_CHECK(f.data[20] == 0x01 && f.data[23] == 0x80);   /* -2147483647, never INT32_MIN */

    /* NaN: 0, the vector's valid bit clear; NaN mag -> "none". */
    s = vsr_imu_sample_default(VSR_IMU_DELTA);
    s.dtheta_b = v3(0.001f, NAN, 0.0f);
    s.has_mag = true;
    s.mag_b = v3(10.0f, NAN, 3.0f);
    s.has_temp = true;
    s.temp_c = NAN;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK);
    VT_CHECK(m.fd.valid == VSR_IMU_VALID_ACCEL && !m.fd.has_mag && !m.fd.has_temp && m.fd.clip == 0);
    VT_NEAR(m.fd.dtheta_b.x, 0.001, 1e-9);
    VT_CHECK(m.fd.dtheta_b.y == 0.0f && (m.fd.flags & VSR_IMU_F_MAG) == 0);

    /* Mag and temperature int16 corners, and 0x8000 on one axis = none. */
    s = vsr_imu_sample_default(VSR_IMU_DELTA);
    s.has_mag = true;
    s.mag_b = v3(327.67f, -327.67f, 400.0f);
    s.has_temp = true;
    s.temp_c = 327.67f;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && m.fd.has_mag);
    VT_NEAR(m.fd.mag_b.x, 327.67, 1e-4);
    VT_NEAR(m.fd.mag_b.y, -327.67, 1e-4);
    VT_NEAR(m.fd.mag_b.z, 327.67, 1e-4);
    VT_NEAR(m.fd.temp_c, 327.67, 1e-4);
    f.data[42] = 0x00; f.data[43] = 0x80;
    vsr_can_seal(&f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && !m.fd.has_mag && !(m.fd.valid & VSR_IMU_VALID_MAG));
}

/* ---- decoder errors --------------------------------------------------- */

static void decoder_errors(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(5);
    vsr_imu_sample s = rate_sample(7, &r);
    vsr_can_frame good[4], f;
    vsr_can_msg m;
    vsr_can_encode_classic(&ids, &s, good);

    f = good[0]; f.flags |= VSR_CAN_FLAG_ERR;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_ERRFRAME);
    f = good[0]; f.flags |= VSR_CAN_FLAG_RTR;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_RTR);
    f = good[0]; f.flags |= VSR_CAN_FLAG_EFF;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_UNKNOWN_ID);
    f = good[0]; f.id = 0x084;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_UNKNOWN_ID);
    f = good[0]; f.id = 0x07F;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_UNKNOWN_ID);
    f = good[0]; f.id = 0x880;   /* beyond 11 bits without EFF */
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_UNKNOWN_ID);
    f = good[0]; f.flags |= VSR_CAN_FLAG_FD;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_FORMAT);
    static const uint8_t lens[] = {0, 1, 7, 9, 12, 48, 64, 65, 255};
    int badlen = 0;
    for (unsigned i = 0; i < sizeof lens; i++) {
        f = good[1]; f.len = lens[i];
        if (vsr_can_decode(&ids, &f, &m) != VSR_CAN_E_LENGTH) badlen++;
    }
    VT_CHECK(badlen == 0);

    /* Every single-bit error in bytes 0-7 of every frame is caught by the CRC. */
    int missed = 0;
    for (int k = 0; k < 3; k++)
        for (int bit = 0; bit < 64; bit++) {
            f = good[k];
            f.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            if (vsr_can_decode(&ids, &f, &m) != VSR_CAN_E_CRC) missed++;
        }
    VT_CHECK(missed == 0);
    /* The identifier is inside the CRC: a GYRO payload under the ACCEL id fails. */
    f = good[1]; f.id = 0x082;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_CRC);

    /* Counter 15 with a correct CRC is malformed. */
    f = good[2];
    f.data[6] = (uint8_t)((f.data[6] & 0xF0u) | 0x0Fu);
    vsr_can_seal(&f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_COUNTER);

    /* FD: classic frame on the FD id, wrong lengths, CRC, identifier. */
    vsr_imu_sample d = delta_sample(9, &r);
    vsr_can_frame fd;
    vsr_can_encode_fd(&ids, &d, &fd);
    VT_CHECK(vsr_can_decode(&ids, &fd, &m) == VSR_CAN_OK);
    f = fd; f.flags = 0;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_FORMAT);
    f = fd; f.len = 64;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_LENGTH);
    f = fd; f.len = 8;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_E_LENGTH);
    missed = 0;
    for (int bit = 0; bit < 48 * 8; bit++) {
        f = fd;
        f.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        if (vsr_can_decode(&ids, &f, &m) != VSR_CAN_E_CRC) missed++;
    }
    VT_CHECK(missed == 0);
    /* Bytes beyond 48 are not covered and do not matter. */
    f = fd; f.data[50] = 0x55;
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK);

    /* Other identifiers: the default ones become foreign. */
    vsr_can_ids alt;
    alt.classic_base = 0x300; alt.fd_id = 0x301 + 10;
    VT_CHECK(vsr_can_ids_ok(&alt));
    vsr_can_frame fa[4];
    vsr_can_encode_classic(&alt, &s, fa);
    VT_CHECK(fa[0].id == 0x300 && fa[2].id == 0x302);
    VT_CHECK(vsr_can_decode(&alt, &fa[2], &m) == VSR_CAN_OK && m.type == VSR_CAN_MSG_ACCEL);
    VT_CHECK(vsr_can_decode(&ids, &fa[2], &m) == VSR_CAN_E_UNKNOWN_ID);
    VT_CHECK(vsr_can_decode(&alt, &good[0], &m) == VSR_CAN_E_UNKNOWN_ID);

    int names = 0;
    for (int e = VSR_CAN_OK; e <= VSR_CAN_E_DUPLICATE; e++)
        if (vsr_can_result_name((vsr_can_result)e)[0] == '?') names++;
    VT_CHECK(names == 0);
}

/* ---- assembler -------------------------------------------------------- */

static vsr_can_asm A;   /* static: the same on a small target stack */

static bool same_rate_sample(const vsr_imu_sample *a, const vsr_imu_sample *b)
{
    bool ok = a->seq == (b->seq & 0xFFFFu) && a->time_us == (b->time_us & 0xFFFFFFFFu) && a->counter == b->counter;
    for (int i = 0; i < 3; i++) {
        ok = ok && fabsf(comp(a->gyro_b, i) - comp(b->gyro_b, i)) <= 0.51f * VSR_CAN_GYRO_LSB;
        ok = ok && fabsf(comp(a->accel_b, i) - comp(b->accel_b, i)) <= 0.51f * VSR_CAN_ACCEL_LSB;
    }
    return ok;
}

static void asm_in_order(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_can_asm_config cfg = vsr_can_asm_config_default(VSR_IMU_RATE);
    VT_CHECK(vsr_can_asm_init(&A, &cfg));
    vt_rng r = vt_rng_make(11);
    int bad = 0, got = 0, mags = 0;
    uint32_t frames = 0;
    for (uint32_t k = 0; k < 100; k++) {   /* counters wrap 14 -> 0 six times */
        vsr_imu_sample s = rate_sample(k, &r);
        s.has_mag = (k % 10) == 3;
        s.mag_b = v3(20.0f, -5.0f, 40.0f);
        vsr_can_frame f[4];
        size_t n = vsr_can_encode_classic(&ids, &s, f);
        for (size_t i = 0; i < n; i++) {
            if (vsr_can_asm_push(&A, &f[i], 1000u * k + i) != VSR_CAN_OK) bad++;
            frames++;
            /* Completes at ACCEL (frame 2), never waits for MAG. */
            if (vsr_can_asm_ready(&A) != (i == 2 ? 1u : 0u)) bad++;
            vsr_imu_sample o;
            if (vsr_can_asm_pop(&A, &o)) {
                got++;
                if (!same_rate_sample(&o, &s) || o.has_mag || o.valid != (VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL)) bad++;
                if (o.kind != VSR_IMU_RATE || o.clip != 0) bad++;
            }
        }
        vsr_can_mag m;
        if (vsr_can_asm_pop_mag(&A, &m)) {
            mags++;
            if (!s.has_mag || m.seq != k || !m.valid || fabsf(m.mag_b.z - 40.0f) > 0.01f) bad++;
        }
    }
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(bad == 0);
    VT_CHECK(got == 100 && mags == 10);
    VT_CHECK(st->frames_rx == frames && st->frames_used == frames && st->samples_ok == 100);
    VT_CHECK(vsr_can_asm_rejected(st) == 0 && st->frames_pending == 0 && st->counter_jumps == 0);
    VT_CHECK(st->mag_late == 10 && balanced(st));
}

/* Pushes one crafted frame and checks the result. */
static int push_expect(vsr_can_frame f, uint64_t t, vsr_can_result want)
{
    vsr_can_result got = vsr_can_asm_push(&A, &f, t);
    if (got != want) { printf("    push: got %s, want %s\n", vsr_can_result_name(got), vsr_can_result_name(want)); return 1; }
    return 0;
}

static void asm_reject_classes(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    vt_rng r = vt_rng_make(12);
    vsr_imu_sample s = rate_sample(40, &r);
    vsr_can_frame g[4], f;
    vsr_can_encode_classic(&ids, &s, g);
    vsr_imu_sample d = delta_sample(3, &r);
    vsr_can_frame fd;
    vsr_can_encode_fd(&ids, &d, &fd);
    int bad = 0;
    uint64_t t = 100;

    f = g[0]; f.flags = VSR_CAN_FLAG_ERR;                     bad += push_expect(f, t++, VSR_CAN_E_ERRFRAME);
    f = g[0]; f.flags = VSR_CAN_FLAG_RTR; f.len = 0;          bad += push_expect(f, t++, VSR_CAN_E_RTR);
    f = g[0]; f.flags = VSR_CAN_FLAG_RTR;                     bad += push_expect(f, t++, VSR_CAN_E_RTR);
    for (int i = 0; i < 3; i++) { f = g[0]; f.id = 0x123u + (uint32_t)i; bad += push_expect(f, t++, VSR_CAN_E_UNKNOWN_ID); }
    bad += push_expect(fd, t++, VSR_CAN_E_FORMAT);            /* a valid FD sample at a classic node */
    f = g[1]; f.flags = VSR_CAN_FLAG_FD;                      bad += push_expect(f, t++, VSR_CAN_E_FORMAT);
    f = g[1]; f.len = 6;                                      bad += push_expect(f, t++, VSR_CAN_E_LENGTH);
    f = g[1]; f.data[3] ^= 0x10;                              bad += push_expect(f, t++, VSR_CAN_E_CRC);
    f = g[2]; f.data[7] ^= 0x01;                              bad += push_expect(f, t++, VSR_CAN_E_CRC);
    f = g[2]; f.data[6] |= 0x0F; vsr_can_seal(&f);            bad += push_expect(f, t++, VSR_CAN_E_COUNTER);
    bad += push_expect(g[0], t++, VSR_CAN_OK);
    bad += push_expect(g[0], t++, VSR_CAN_E_DUPLICATE);       /* TIME again, same seq */
    bad += push_expect(g[1], t++, VSR_CAN_OK);
    bad += push_expect(g[1], t++, VSR_CAN_E_DUPLICATE);       /* GYRO again */
    bad += push_expect(g[2], t++, VSR_CAN_OK);                /* complete */
    bad += push_expect(g[2], t++, VSR_CAN_E_DUPLICATE);       /* ACCEL of an emitted sample */
    bad += push_expect(g[0], t++, VSR_CAN_E_DUPLICATE);       /* the whole sample resent */
    bad += push_expect(g[1], t++, VSR_CAN_E_DUPLICATE);
    VT_CHECK(bad == 0);

    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(st->frames_rx == 20);
    VT_CHECK(st->err_frames == 1 && st->rtr_frames == 2 && st->unknown_id == 3 && st->wrong_format == 2);
    VT_CHECK(st->bad_len == 1 && st->bad_crc == 2 && st->bad_counter == 1 && st->duplicates == 5);
    VT_CHECK(st->samples_ok == 1 && st->frames_used == 3 && st->incomplete_frames == 0);
    VT_CHECK(vsr_can_asm_rejected(st) == 17 && balanced(st));
    vsr_imu_sample o;
    VT_CHECK(vsr_can_asm_pop(&A, &o) && same_rate_sample(&o, &s) && !vsr_can_asm_pop(&A, &o));
}

/* Frames of one sample interleaved with foreign traffic and with frames of
 * the next sample; the next sample's frames overtaking the current ones. */
static void asm_interleave_reorder(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    vt_rng r = vt_rng_make(13);
    vsr_imu_sample s[40];
    vsr_can_frame f[40][4];
    for (uint32_t k = 0; k < 40; k++) {
        s[k] = rate_sample(k + 12, &r);   /* counters 12, 13, 14, 0, ... */
        vsr_can_encode_classic(&ids, &s[k], f[k]);
    }
    vsr_can_frame foreign;
    foreign.id = 0x100; foreign.len = 8; foreign.flags = 0;
    for (int i = 0; i < 64; i++) foreign.data[i] = (uint8_t)i;
    int bad = 0, got = 0, nforeign = 0;
    uint64_t t = 0;
    uint32_t next = 0;
    /* Pairs (k, k+1) in the order T(k) T(k+1) G(k+1) A(k+1) G(k) A(k):
     * k+1 completes first but must come out after k. */
    for (uint32_t k = 0; k < 40; k += 2) {
        const vsr_can_frame *seqf[6] = {&f[k][0], &f[k + 1][0], &f[k + 1][1], &f[k + 1][2], &f[k][1], &f[k][2]};
        for (int i = 0; i < 6; i++) {
            if (vsr_can_asm_push(&A, seqf[i], t += 100) != VSR_CAN_OK) bad++;
            if ((vt_rng_u64(&r) & 1u) != 0) { (void)vsr_can_asm_push(&A, &foreign, t += 10); nforeign++; }
            vsr_imu_sample o;
            while (vsr_can_asm_pop(&A, &o)) {
                if (!same_rate_sample(&o, &s[next])) bad++;
                next++;
                got++;
            }
        }
    }
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(bad == 0 && got == 40);
    VT_CHECK(st->unknown_id == (uint32_t)nforeign && st->samples_ok == 40 && st->frames_used == 120);
    VT_CHECK(st->counter_jumps == 0 && st->incomplete_samples == 0 && balanced(st));

    /* MAG first, then TIME/GYRO/ACCEL: the reading is in the sample. MAG after
     * ACCEL but before the pop: patched into the queued sample. */
    t += 20000;   /* past timeout_us: the samples with these counters 15 back are no longer recent */
    vsr_imu_sample m = rate_sample(100, &r);
    m.has_mag = true; m.mag_b = v3(1.0f, 2.0f, 3.0f);
    vsr_can_frame fm[4];
    vsr_can_encode_classic(&ids, &m, fm);
    vsr_imu_sample o;
    (void)vsr_can_asm_push(&A, &fm[3], t += 100);
    for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &fm[i], t += 100);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.has_mag && (o.valid & VSR_IMU_VALID_MAG) && fabsf(o.mag_b.y - 2.0f) < 0.006f);
    m = rate_sample(101, &r);
    m.has_mag = true; m.mag_b = v3(-1.0f, -2.0f, -3.0f);
    vsr_can_encode_classic(&ids, &m, fm);
    for (int i = 0; i < 4; i++) (void)vsr_can_asm_push(&A, &fm[i], t += 100);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.has_mag && fabsf(o.mag_b.z + 3.0f) < 0.006f);
    vsr_can_mag lm;
    VT_CHECK(!vsr_can_asm_pop_mag(&A, &lm));
    /* A second MAG for the same sample is a duplicate. */
    VT_CHECK(vsr_can_asm_push(&A, &fm[3], t += 100) == VSR_CAN_E_DUPLICATE);
    VT_CHECK(balanced(vsr_can_asm_stats_get(&A)));
}

/* Lost frames: the sample is given up (incomplete) when the next ones are
 * complete, or on timeout; counter jumps are counted. */
static void asm_loss_and_timeout(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    vt_rng r = vt_rng_make(14);
    vsr_can_frame f[4];
    vsr_imu_sample o;
    uint64_t t = 0;
    int got = 0, bad = 0;
    for (uint32_t k = 0; k < 30; k++) {
        vsr_imu_sample s = rate_sample(k, &r);
        vsr_can_encode_classic(&ids, &s, f);
        for (int i = 0; i < 3; i++) {
            if (k == 10 && i == 1) continue;          /* GYRO of sample 10 lost */
            if (k >= 20 && k < 23) continue;          /* samples 20..22 lost entirely */
            (void)vsr_can_asm_push(&A, &f[i], t += 300);
        }
        while (vsr_can_asm_pop(&A, &o)) { got++; if (o.seq == 10 || (o.seq >= 20 && o.seq < 23)) bad++; }
    }
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(bad == 0 && got == 26);
    VT_CHECK(st->incomplete_samples == 1 && st->incomplete_frames == 2);
    VT_CHECK(st->counter_jumps == 2 && st->counter_skipped == 4);
    VT_CHECK(balanced(st) && st->frames_pending == 0);

    /* A lone TIME frame: pending until the timeout passes, then incomplete. */
    vsr_imu_sample s = rate_sample(30, &r);
    vsr_can_encode_classic(&ids, &s, f);
    (void)vsr_can_asm_push(&A, &f[0], t += 300);
    VT_CHECK(st->frames_pending == 1 && balanced(st));
    VT_CHECK(vsr_can_asm_poll(&A, t + 10000u) == 0 && st->frames_pending == 1);
    VT_CHECK(vsr_can_asm_poll(&A, t + 10001u) == 0 && st->frames_pending == 0 && st->incomplete_frames == 3);
    VT_CHECK(balanced(st));
    /* A host clock going backwards does not expire anything. */
    (void)vsr_can_asm_push(&A, &f[1], t + 20000u);
    VT_CHECK(vsr_can_asm_poll(&A, 5) == 0 && st->frames_pending == 1);

    /* Nobody pops: the oldest samples are dropped and counted. */
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (uint32_t k = 0; k < 6; k++) {
        vsr_imu_sample q = rate_sample(k, &r);
        vsr_can_encode_classic(&ids, &q, f);
        for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &f[i], 1000u * k + (uint64_t)i);
    }
    VT_CHECK(vsr_can_asm_ready(&A) == VSR_CAN_ASM_QUEUE && st->queue_overruns == 6u - VSR_CAN_ASM_QUEUE);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 6u - VSR_CAN_ASM_QUEUE);
}

/* vsr_can_asm_peek reads the oldest sample in place; pop(NULL) drops it. */
static void asm_peek_drop(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    vt_rng r = vt_rng_make(16);
    vsr_can_frame f[4];
    vsr_imu_sample s[2], o;
    VT_CHECK(vsr_can_asm_peek(&A) == NULL && !vsr_can_asm_pop(&A, NULL) && vsr_can_asm_peek_rx_us(&A) == 0);
    for (uint32_t k = 0; k < 2; k++) {
        s[k] = rate_sample(k, &r);
        vsr_can_encode_classic(&ids, &s[k], f);
        for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &f[i], 1000u * k + (uint64_t)i);
    }
    const vsr_imu_sample *p = vsr_can_asm_peek(&A);
    VT_CHECK(p != NULL && same_rate_sample(p, &s[0]) && vsr_can_asm_peek(&A) == p && vsr_can_asm_ready(&A) == 2);
    VT_CHECK(vsr_can_asm_peek_rx_us(&A) == 2u);            /* its third frame's rx time */
    VT_CHECK(vsr_can_asm_pop(&A, NULL) && vsr_can_asm_ready(&A) == 1);
    p = vsr_can_asm_peek(&A);
    VT_CHECK(p != NULL && same_rate_sample(p, &s[1]) && vsr_can_asm_peek_rx_us(&A) == 1002u);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && same_rate_sample(&o, &s[1]));
    VT_CHECK(vsr_can_asm_peek(&A) == NULL && !vsr_can_asm_pop(&A, NULL) && !vsr_can_asm_pop(&A, &o));
}

/* A complete sample held behind a partial one leaves when a later frame's
 * push finds the partial one timed out (no poll needed), carrying the rx
 * time of the frame that completed it, not of the one that released it; a
 * MAG frame joining it while held does not change that time. */
static void asm_held_released_by_push(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));   /* max_hold 1, timeout 10 ms */
    vt_rng r = vt_rng_make(17);
    vsr_can_frame a[4], b[4], x;
    vsr_imu_sample sa = rate_sample(0, &r), sb = rate_sample(1, &r), o;
    vsr_can_encode_classic(&ids, &sa, a);
    vsr_can_encode_classic(&ids, &sb, b);
    (void)vsr_can_asm_push(&A, &a[0], 100);               /* sample 0: TIME only */
    for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &b[i], 200u + (uint64_t)i);
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(vsr_can_asm_ready(&A) == 0 && st->frames_pending == 4);   /* 1 held behind 0 */
    sb.has_mag = true; sb.mag_b = vsr_vec3_make(20.0f, -5.0f, 40.0f); sb.valid |= VSR_IMU_VALID_MAG;
    VT_CHECK(vsr_can_encode_classic(&ids, &sb, b) == 4);
    VT_CHECK(vsr_can_asm_push(&A, &b[3], 5000u) == VSR_CAN_OK && st->frames_pending == 5);
    x = a[1]; x.id = 0x123u;                               /* any frame, here foreign */
    VT_CHECK(vsr_can_asm_push(&A, &x, 10100u) == VSR_CAN_E_UNKNOWN_ID);
    VT_CHECK(vsr_can_asm_ready(&A) == 0);                  /* 0 is exactly 10 ms old: kept */
    VT_CHECK(vsr_can_asm_push(&A, &x, 10101u) == VSR_CAN_E_UNKNOWN_ID);
    VT_CHECK(vsr_can_asm_ready(&A) == 1 && st->incomplete_samples == 1 && st->frames_pending == 0);
    VT_CHECK(vsr_can_asm_peek_rx_us(&A) == 202u);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && same_rate_sample(&o, &sb) && o.has_mag && balanced(st));
    VT_CHECK(vsr_can_asm_peek_rx_us(&A) == 0u);
}

static void asm_fd(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_can_asm_config cfg = vsr_can_asm_config_default(VSR_IMU_DELTA);
    VT_CHECK(vsr_can_asm_init(&A, &cfg));
    vt_rng r = vt_rng_make(15);
    vsr_can_frame f, c[4];
    vsr_imu_sample o;
    int got = 0, bad = 0;
    for (uint32_t k = 250; k < 270; k++) {   /* u8 counter wraps 255 -> 0 */
        if (k == 260) continue;              /* one lost */
        vsr_imu_sample s = delta_sample(k, &r);
        vsr_can_encode_fd(&ids, &s, &f);
        if (vsr_can_asm_push(&A, &f, 200u * k) != VSR_CAN_OK) bad++;
        if (vsr_can_asm_peek_rx_us(&A) != 200u * k) bad++;
        if (k == 255 && vsr_can_asm_push(&A, &f, 200u * k + 1) != VSR_CAN_E_DUPLICATE) bad++;
        while (vsr_can_asm_pop(&A, &o)) {
            got++;
            if (o.seq != k || o.time_us != s.time_us || fabsf(o.dtheta_b.x - s.dtheta_b.x) > 1e-9f + 3e-7f * fabsf(s.dtheta_b.x)) bad++;
        }
        vsr_can_encode_classic(&ids, &s, c);   /* classic frames at an FD node */
        if (vsr_can_asm_push(&A, &c[0], 200u * k + 2) != VSR_CAN_E_FORMAT) bad++;
    }
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(bad == 0 && got == 19);
    VT_CHECK(st->samples_ok == 19 && st->duplicates == 1 && st->wrong_format == 19);
    VT_CHECK(st->counter_jumps == 1 && st->counter_skipped == 1 && balanced(st));
    /* Invalid configurations are refused and replaced by the defaults. */
    cfg.ids.fd_id = cfg.ids.classic_base;
    VT_CHECK(!vsr_can_asm_init(&A, &cfg) && A.cfg.kind == VSR_IMU_RATE);
    cfg = vsr_can_asm_config_default(VSR_IMU_RATE);
    cfg.max_hold = VSR_CAN_ASM_SLOTS;
    VT_CHECK(!vsr_can_asm_init(&A, &cfg));
}

/* Random frames near our identifiers (random bytes, lengths, flags, some with
 * a valid CRC) mixed into a real stream: nothing crashes, every real sample
 * that was not hit comes out right, the books balance, nothing is NaN. */
static void asm_garbage(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(16);
    int bad = 0;
    for (int kind = 0; kind < 2; kind++) {
        vsr_can_asm_config cfg = vsr_can_asm_config_default(kind ? VSR_IMU_DELTA : VSR_IMU_RATE);
        VT_CHECK(vsr_can_asm_init(&A, &cfg));
        uint64_t t = 0;
        uint32_t pushed = 0, out = 0;
        for (uint32_t k = 0; k < 3000; k++) {
            vsr_can_frame f[4];
            size_t n;
            vsr_imu_sample s = kind ? delta_sample(k, &r) : rate_sample(k, &r);
            if (kind) { vsr_can_encode_fd(&ids, &s, &f[0]); n = 1; }
            else n = vsr_can_encode_classic(&ids, &s, f);
            for (size_t i = 0; i < n; i++) {
                (void)vsr_can_asm_push(&A, &f[i], t += 50); pushed++;
                unsigned junk = (unsigned)(vt_rng_u64(&r) % 3u);
                for (unsigned j = 0; j < junk; j++) {
                    vsr_can_frame g;
                    uint64_t x = vt_rng_u64(&r);
                    g.id = (x & 1u) ? 0x080u + (uint32_t)((x >> 1) % 5u) : (x & 2u) ? 0x0C0u : (uint32_t)(x >> 8);
                    g.len = (uint8_t)(x >> 16);
                    if (x & 4u) g.len = (x & 8u) ? 8u : 48u;
                    g.flags = (uint8_t)((x >> 24) & (x >> 32));
                    for (int b = 0; b < 64; b++) g.data[b] = (uint8_t)vt_rng_u64(&r);
                    if (x & 16u) vsr_can_seal(&g);
                    uint64_t tj = (x & 0xF00u) == 0xF00u ? vt_rng_u64(&r) : (t += 7);  /* wild rx times too */
                    (void)vsr_can_asm_push(&A, &g, tj); pushed++;
                }
                vsr_imu_sample o;
                while (vsr_can_asm_pop(&A, &o)) {
                    out++;
                    if (!vsr_vec3_is_finite(o.gyro_b) || !vsr_vec3_is_finite(o.accel_b) ||
                        !vsr_vec3_is_finite(o.dtheta_b) || !vsr_vec3_is_finite(o.dvel_b) ||
                        !vsr_vec3_is_finite(o.mag_b) || !isfinite(o.temp_c)) bad++;
                }
            }
        }
        const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
        VT_CHECK(st->frames_rx == pushed && balanced(st));
        VT_CHECK(st->samples_ok == out + st->queue_overruns);
        /* Most real samples survive (garbage with a valid CRC can collide). */
        VT_CHECK(out > 2000u);
        VT_CHECK(st->bad_crc > 0 && st->bad_len > 0 && st->unknown_id > 0);
    }
    VT_CHECK(bad == 0);
}

/* vsr_imu_sample_reset writes every field of vsr_imu_sample_default. */
static void sample_reset_fields(void)
{
    for (int k = 0; k < 2; k++) {
        vsr_imu_kind kind = k ? VSR_IMU_DELTA : VSR_IMU_RATE;
        vsr_imu_sample d = vsr_imu_sample_default(kind), s;
        for (size_t i = 0; i < sizeof s; i++) ((unsigned char *)&s)[i] = 0xA5;   /* NaN floats, odd ints */
        vsr_imu_sample_reset(&s, kind);
        bool ok = s.time_us == d.time_us && s.seq == d.seq && s.counter == d.counter && s.flags == d.flags &&
                  s.valid == VSR_IMU_VALID_ALL && s.kind == (uint8_t)kind && s.clip == d.clip &&
                  !s.has_mag && !s.has_temp && s.temp_c == d.temp_c;
        const vsr_vec3 *vs[5] = { &s.gyro_b, &s.accel_b, &s.dtheta_b, &s.dvel_b, &s.mag_b };
        for (int v = 0; v < 5; v++) ok = ok && vs[v]->x == 0.0f && vs[v]->y == 0.0f && vs[v]->z == 0.0f;
        VT_CHECK(ok && d.kind == (uint8_t)kind);
    }
}

/* ---- corners found unchecked by mutation testing (make mutate) -------- */

/* The identifier limits: classic_base up to 0x7FC, fd_id up to 0x7FF (and it
 * decodes there), fd_id just past the classic block. */
static void ids_limits(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    ids.classic_base = 0x7FC;
    VT_CHECK(vsr_can_ids_ok(&ids));
    ids = vsr_can_ids_default();
    ids.fd_id = ids.classic_base + 4u;
    VT_CHECK(vsr_can_ids_ok(&ids));
    ids.fd_id = 0x7FF;
    VT_CHECK(vsr_can_ids_ok(&ids));
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
    s.seq = 77;
    vsr_can_frame f;
    vsr_can_msg m;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(f.id == 0x7FFu && vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && m.fd.seq == 77u);
}

/* Identifiers other than the defaults, with a high byte: the CRCs cover both
 * identifier bytes (against vsr_crc8h2f / vsr_crc16_ccitt over the bytes
 * docs/can.md lists) and every message type decodes as itself. */
static void other_ids(void)
{
    vsr_can_ids ids;
    ids.classic_base = 0x5A4; ids.fd_id = 0x3C7;
    vt_rng r = vt_rng_make(19);
    vsr_imu_sample s = rate_sample(9, &r);
    s.has_mag = true;
    s.mag_b = v3(1.0f, 2.0f, 3.0f);
    vsr_can_frame f[4];
    VT_CHECK(vsr_can_encode_classic(&ids, &s, f) == 4);
    int bad = 0;
    for (int k = 0; k < 4; k++) {
        uint8_t crcin[9] = {(uint8_t)(f[k].id & 0xFFu), (uint8_t)(f[k].id >> 8)};
        for (int i = 0; i < 7; i++) crcin[2 + i] = f[k].data[i];
        vsr_can_msg m;
        if (f[k].data[7] != vsr_crc8h2f(crcin, 9)) bad++;
        if (vsr_can_decode(&ids, &f[k], &m) != VSR_CAN_OK || m.type != (uint8_t)k) bad++;
    }
    vsr_imu_sample d = delta_sample(4, &r);
    vsr_can_frame g;
    vsr_can_encode_fd(&ids, &d, &g);
    uint8_t crcin[48] = {0xC7, 0x03};
    for (int i = 2; i < 48; i++) crcin[i] = g.data[i];
    uint16_t crc = vsr_crc16_ccitt(crcin, 48);
    VT_CHECK(bad == 0 && g.data[0] == (crc & 0xFF) && g.data[1] == (crc >> 8));
}

/* A decoded message sets the fields its type does not carry to zero (can_imu.h):
 * TIME no vector, GYRO no time, FD nothing but type, counter, flags and fd. */
static void decode_zeroes_other_fields(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(20);
    vsr_imu_sample s = rate_sample(3, &r);
    vsr_can_frame f[4], g;
    vsr_can_encode_classic(&ids, &s, f);
    vsr_can_msg m;
    for (size_t i = 0; i < sizeof m; i++) ((unsigned char *)&m)[i] = 0xA5;
    VT_CHECK(vsr_can_decode(&ids, &f[0], &m) == VSR_CAN_OK && m.type == VSR_CAN_MSG_TIME);
    VT_CHECK(m.clip == 0 && !m.valid && m.raw[0] == 0 && m.raw[1] == 0 && m.raw[2] == 0);
    VT_CHECK(m.v.x == 0.0f && m.v.y == 0.0f && m.v.z == 0.0f);
    for (size_t i = 0; i < sizeof m; i++) ((unsigned char *)&m)[i] = 0xA5;
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.type == VSR_CAN_MSG_GYRO);
    VT_CHECK(m.time_us == 0 && m.seq == 0 && m.flags == 0);
    vsr_imu_sample d = delta_sample(5, &r);
    vsr_can_encode_fd(&ids, &d, &g);
    for (size_t i = 0; i < sizeof m; i++) ((unsigned char *)&m)[i] = 0xA5;
    VT_CHECK(vsr_can_decode(&ids, &g, &m) == VSR_CAN_OK && m.type == VSR_CAN_MSG_FD);
    VT_CHECK(m.clip == 0 && !m.valid && m.seq == 0 && m.time_us == 0);
    VT_CHECK(m.raw[0] == 0 && m.raw[1] == 0 && m.raw[2] == 0 && m.v.x == 0.0f && m.v.y == 0.0f && m.v.z == 0.0f);
}

/* The encoders write every byte of the frame: beyond len, zeros (frames
 * compare bytewise), whatever the buffer held. */
static void encode_clears_frame(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(21);
    vsr_imu_sample s = rate_sample(1, &r), d = delta_sample(1, &r);
    vsr_can_frame f[4], g;
    for (size_t i = 0; i < sizeof f; i++) ((unsigned char *)f)[i] = 0xAA;
    for (size_t i = 0; i < sizeof g; i++) ((unsigned char *)&g)[i] = 0xAA;
    size_t n = vsr_can_encode_classic(&ids, &s, f);
    vsr_can_encode_fd(&ids, &d, &g);
    int bad = 0;
    for (size_t k = 0; k < n; k++) for (int i = 8; i < 64; i++) if (f[k].data[i] != 0) bad++;
    for (int i = 48; i < 64; i++) if (g.data[i] != 0) bad++;
    VT_CHECK(bad == 0);
}

/* Clip bits given in s->clip go out as given, each vector's in its own frame
 * (gyro x, accel y, mag z here), also on an axis that is not saturated; a
 * saturated z axis with the valid bit clear leaves it clear. */
static void clip_bits_as_given(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.clip = 0x001 | 0x010 | 0x100;
    s.has_mag = true;
    vsr_can_frame f[4];
    vsr_can_msg m;
    VT_CHECK(vsr_can_encode_classic(&ids, &s, f) == 4);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.clip == 1);
    VT_CHECK(vsr_can_decode(&ids, &f[2], &m) == VSR_CAN_OK && m.clip == 2);
    VT_CHECK(vsr_can_decode(&ids, &f[3], &m) == VSR_CAN_OK && m.clip == 4);
    s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.gyro_b = v3(0.0f, 0.0f, 1000.0f);
    s.valid = VSR_IMU_VALID_ACCEL;
    vsr_can_encode_classic(&ids, &s, f);
    VT_CHECK(vsr_can_decode(&ids, &f[1], &m) == VSR_CAN_OK && m.clip == 4 && !m.valid && m.raw[2] == 32767);
}

/* int32 saturation at exactly +-2^31 LSB (the float a value rounds to
 * there): +-2147483647 with the clip bit, each sign alone. */
static void fd_exact_int32_limits(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    float lim = 2147483648.0f * VSR_CAN_DTHETA_LSB;
    VT_CHECK(roundf(lim * (1.0f / VSR_CAN_DTHETA_LSB)) == 2147483648.0f);   /* the corner exists */
    for (int sign = 0; sign < 2; sign++) {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
        s.dtheta_b = v3(sign ? -lim : lim, 0.0f, 0.0f);
        vsr_can_frame f;
        vsr_can_msg m;
        vsr_can_encode_fd(&ids, &s, &f);
        VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && m.fd.clip == VSR_IMU_CLIP_GYRO);
        VT_CHECK(f.data[16] == (sign ? 0x01 : 0xFF) && f.data[19] == (sign ? 0x80 : 0x7F));
    }
}

/* FD validity: a vector whose valid bit is clear goes out invalid (no NaN
 * needed), without touching the flags; none valid decodes as none. */
static void fd_valid_bits(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
    vsr_can_frame f;
    vsr_can_msg m;
    s.valid = VSR_IMU_VALID_GYRO;
    s.flags = 0;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && m.fd.valid == VSR_IMU_VALID_GYRO && m.fd.flags == 0);
    s.valid = 0;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && m.fd.valid == 0 && m.fd.flags == 0);
}

/* The default sample (can_imu.h): zero time, seq, counter, flags, clip and
 * temperature; every validity bit; no mag or temperature. */
static void sample_default_values(void)
{
    vsr_imu_sample d = vsr_imu_sample_default(VSR_IMU_RATE);
    VT_CHECK(d.time_us == 0 && d.seq == 0 && d.counter == 0 && d.flags == 0 && d.clip == 0);
    VT_CHECK(d.temp_c == 0.0f && d.valid == VSR_IMU_VALID_ALL && !d.has_mag && !d.has_temp);
}

/* The frames of a classic sample with the given seq and counter (time from
 * the seq), into f; returns the number of frames. */
static size_t frames_of(uint32_t seq, uint8_t counter, bool mag, vsr_can_frame f[4])
{
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.seq = seq;
    s.counter = counter;
    s.time_us = 1000u * (uint64_t)seq;
    s.gyro_b = v3(0.01f * (float)seq, 0.0f, 0.0f);
    s.has_mag = mag;
    s.mag_b = v3(1.0f, 2.0f, (float)seq);
    return vsr_can_encode_classic(&ids, &s, f);
}

/* Pushes frames i0..i1-1 of a sample at host time t. */
static void push_range(const vsr_can_frame *f, int i0, int i1, uint64_t t)
{
    for (int i = i0; i < i1; i++) (void)vsr_can_asm_push(&A, &f[i], t);
}

/* Pops every ready sample; returns how many, the first max seqs into seqs[]. */
static int pop_seqs(uint32_t *seqs, int max)
{
    int n = 0;
    vsr_imu_sample o;
    while (vsr_can_asm_pop(&A, &o)) { if (n < max) seqs[n] = o.seq; n++; }
    return n;
}

/* The configuration: max_hold 1 and timeout 10 ms by default; a timeout of
 * 1 us is valid. */
static void asm_config_values(void)
{
    vsr_can_asm_config c = vsr_can_asm_config_default(VSR_IMU_RATE);
    VT_CHECK(c.max_hold == 1u && c.timeout_us == 10000u);
    c.timeout_us = 1u;
    VT_CHECK(vsr_can_asm_init(&A, &c));
}

/* Counter jumps: the same counter twice in a row skips all the others (14
 * classic, 255 FD). */
static void asm_counter_repeat_skips(void)
{
    vsr_can_frame f[4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f, 0, (int)frames_of(1, 4, false, f), 100);
    push_range(f, 0, (int)frames_of(2, 4, false, f), 200);   /* a new seq under the same counter */
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(st->samples_ok == 2 && st->counter_jumps == 1 && st->counter_skipped == 14);
    vsr_can_asm_config c = vsr_can_asm_config_default(VSR_IMU_DELTA);
    VT_CHECK(vsr_can_asm_init(&A, &c));
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample d = vsr_imu_sample_default(VSR_IMU_DELTA);
    vsr_can_frame g;
    for (uint32_t k = 0; k < 2; k++) {
        d.seq = k; d.counter = 9;
        vsr_can_encode_fd(&ids, &d, &g);
        VT_CHECK(vsr_can_asm_push(&A, &g, 100u * k) == VSR_CAN_OK);
    }
    VT_CHECK(st->counter_jumps == 1 && st->counter_skipped == 255);
}

/* Two emitted samples are remembered: a repeat of the one before the last
 * is still a duplicate. After a new sample took over a counter, a repeat of
 * the new one is the duplicate (the old one is forgotten). */
static void asm_recent_samples(void)
{
    vsr_can_frame f[4], g[4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f, 0, (int)frames_of(1, 1, false, f), 100);
    push_range(g, 0, (int)frames_of(2, 2, false, g), 200);
    VT_CHECK(vsr_can_asm_push(&A, &f[0], 300) == VSR_CAN_E_DUPLICATE);
    VT_CHECK(vsr_can_asm_push(&A, &g[1], 10200) == VSR_CAN_E_DUPLICATE);   /* timeout_us after it: still */
    VT_CHECK(vsr_can_asm_push(&A, &g[1], 10201) == VSR_CAN_OK);            /* one us more: a new sample */

    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f, 0, (int)frames_of(1, 7, false, f), 100);    /* remembered first */
    push_range(g, 0, (int)frames_of(2, 7, false, g), 200);    /* new seq, same counter */
    VT_CHECK(vsr_can_asm_push(&A, &g[0], 300) == VSR_CAN_E_DUPLICATE);
    VT_CHECK(vsr_can_asm_stats_get(&A)->samples_ok == 2);
}

/* A complete sample leaves at once when the partial one next to it is later
 * (the next sample's frames overtook it). */
static void asm_complete_not_held_by_later(void)
{
    vsr_can_frame a[4], b[4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    frames_of(1, 1, false, a);
    frames_of(2, 2, false, b);
    push_range(a, 0, 2, 100);
    push_range(b, 0, 1, 110);
    push_range(a, 2, 3, 120);
    VT_CHECK(vsr_can_asm_ready(&A) == 1);
}

/* More than max_hold complete samples behind a partial one: it is given up,
 * wherever their slots are (here the first complete one took slot 0). */
static void asm_held_beyond_max_hold(void)
{
    vsr_can_frame s0[4], a[4], b[4], c[4], d[4];
    uint32_t seqs[8];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(s0, 0, (int)frames_of(0, 0, false, s0), 100);    /* the reference */
    frames_of(1, 1, false, a); frames_of(2, 2, false, b);
    push_range(a, 0, 1, 200);                                    /* slot 0 */
    push_range(b, 0, 2, 210);                                    /* slot 1 */
    push_range(a, 1, 3, 220);                                    /* 1 complete: out, slot 0 free */
    VT_CHECK(pop_seqs(seqs, 8) == 2 && seqs[1] == 1u);
    push_range(c, 0, (int)frames_of(3, 3, false, c), 230);      /* slot 0, held behind 2 */
    VT_CHECK(vsr_can_asm_ready(&A) == 0);
    push_range(d, 0, (int)frames_of(4, 4, false, d), 240);      /* a second one behind 2: 2 given up */
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(pop_seqs(seqs, 8) == 2 && seqs[0] == 3u && seqs[1] == 4u);
    VT_CHECK(st->incomplete_samples == 1 && st->incomplete_frames == 2 && balanced(st));
}

/* A MAG frame held back in its slot while a partial sample blocks it: when a
 * frame finds the partial one timed out, the complete sample is released
 * first, so its MAG frame (arriving then) is a late one. */
static void asm_release_before_next_frame(void)
{
    vsr_can_frame a[4], b[4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    frames_of(1, 1, false, a);
    frames_of(2, 2, true, b);
    push_range(a, 0, 1, 100);
    push_range(b, 0, 3, 200);
    VT_CHECK(vsr_can_asm_ready(&A) == 0);
    VT_CHECK(vsr_can_asm_push(&A, &b[3], 10101u) == VSR_CAN_OK);
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    vsr_imu_sample o;
    VT_CHECK(st->mag_late == 1 && st->incomplete_samples == 1);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 2u && o.has_mag);   /* patched in the queue */
}

/* Slot pressure: with every slot partial, a new sample pushes out the one
 * with the smallest key (the oldest), wherever its slot; a free slot is
 * used first. */
static void asm_slot_pressure(void)
{
    vsr_can_frame f[6][4];
    uint32_t seqs[8];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (uint32_t k = 0; k < 6; k++) frames_of(k, (uint8_t)k, false, f[k]);
    push_range(f[0], 0, 3, 100);                                 /* the reference, out */
    VT_CHECK(pop_seqs(NULL, 0) == 1);
    for (int k = 1; k <= 4; k++) push_range(f[k], 0, 1, 100u + (uint64_t)k);   /* four partial */
    push_range(f[5], 0, 1, 110);                                 /* 1 given up */
    for (int k = 2; k <= 5; k++) push_range(f[k], 1, 3, 120u + (uint64_t)k);
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(pop_seqs(seqs, 8) == 4 && seqs[0] == 2u && seqs[3] == 5u && st->incomplete_samples == 1);

    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f[0], 0, 3, 100);
    for (int k = 1; k <= 4; k++) push_range(f[k], 0, 1, 100u + (uint64_t)k);
    push_range(f[1], 1, 3, 106);                                 /* 1 out: slot 0 free */
    VT_CHECK(pop_seqs(NULL, 0) == 2);
    push_range(f[5], 0, 3, 110);
    for (int k = 2; k <= 4; k++) push_range(f[k], 1, 3, 120u + (uint64_t)k);
    VT_CHECK(pop_seqs(seqs, 8) == 4 && st->incomplete_samples == 0 && seqs[0] == 2u && seqs[3] == 5u);
}

/* Slot pressure from stale TIME frames (versor-hostile's replays: old TIME
 * frames whose counters no live sample has yet): a fifth one arriving while
 * a sample is assembling pushes out the stale slot started longest ago, not
 * the live sample, although that one has the smallest key. */
/* A frame repeated a few periods late (a bus that delays a copy), after
 * later samples left: a duplicate, never part of the sample 15 later with
 * the same counter. Before the 2026-12-14 node audit only 2 emitted samples
 * were remembered: sample 20's GYRO copy, 7 ms late, opened a slot of its
 * own, and sample 35 (same counter, 8 ms later) took its gyro from it.
 * Classic data frames match only the last 11 emitted, so a burst whose
 * counters come round within the timeout loses nothing. FD: a copy of any
 * of the last 16 samples is a duplicate too (it carries its seq). */
static void asm_late_copy_not_joined(void)
{
    vt_rng r = vt_rng_make(77);
    vsr_can_ids ids = vsr_can_ids_default();
    static vsr_imu_sample s[40];
    static vsr_can_frame f[40][4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (int k = 0; k < 40; k++) { s[k] = rate_sample((uint32_t)k, &r); vsr_can_encode_classic(&ids, &s[k], f[k]); }
    int bad = 0, got = 0;
    vsr_imu_sample o;
    for (int k = 0; k < 40; k++) {
        uint64_t t0 = 1000000u + (uint64_t)k * 1000u;
        for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &f[k][i], t0 + (uint64_t)i * 50u);
        if (k == 27) VT_CHECK(vsr_can_asm_push(&A, &f[20][1], t0 + 500u) == VSR_CAN_E_DUPLICATE);
        while (vsr_can_asm_pop(&A, &o)) { if (got >= 40 || !same_rate_sample(&o, &s[got])) bad++; got++; }
    }
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(bad == 0 && got == 40 && st->duplicates == 1 && st->incomplete_samples == 0 && balanced(st));

    /* The same 40 in a burst (100 us of host time for them all, as an
     * unpaced replay or a gateway flushing its buffer delivers them), every
     * sample's ACCEL before its TIME: a counter comes round within the
     * timeout, and no frame is taken for a copy of the sample 15 earlier */
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    static const int order[3] = { 2, 0, 1 };
    got = 0; bad = 0;
    for (int k = 0; k < 40; k++) {
        for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &f[k][order[i]], 2000000u + (uint64_t)(3 * k + i));
        while (vsr_can_asm_pop(&A, &o)) { if (got >= 40 || !same_rate_sample(&o, &s[got])) bad++; got++; }
    }
    VT_CHECK(bad == 0 && got == 40 && st->duplicates == 0 && st->incomplete_samples == 0 && balanced(st));
    /* the boundary: three samples lost, so sample 15 is 4 counters ahead and
     * shares its counter with sample 0, 12 back: its ACCEL is no copy */
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    int n = 0;
    for (int k = 0; k < 12; k++) { push_range(f[k], 0, 3, 3000000u + (uint64_t)k); n += pop_seqs(NULL, 0); }
    for (int i = 0; i < 3; i++) (void)vsr_can_asm_push(&A, &f[15][order[i]], 3000100u + (uint64_t)i);
    n += pop_seqs(NULL, 0);
    VT_CHECK(n == 13 && st->duplicates == 0 && st->incomplete_samples == 0 && balanced(st));

    vsr_can_asm_config cfg = vsr_can_asm_config_default(VSR_IMU_DELTA);
    VT_CHECK(vsr_can_asm_init(&A, &cfg));
    vsr_can_frame fd[20];
    for (int k = 0; k < 20; k++) {
        vsr_imu_sample d = delta_sample((uint32_t)k, &r);
        vsr_can_encode_fd(&ids, &d, &fd[k]);
        VT_CHECK(vsr_can_asm_push(&A, &fd[k], 1000000u + (uint64_t)k * 500u) == VSR_CAN_OK);
        if (k == 18) VT_CHECK(vsr_can_asm_push(&A, &fd[3], 1000000u + (uint64_t)k * 500u + 100u) == VSR_CAN_E_DUPLICATE);   /* 15 back */
    }
    VT_CHECK(vsr_can_asm_stats_get(&A)->duplicates == 1 && vsr_can_asm_stats_get(&A)->samples_ok == 20);
}

/* The remembered samples by counter (slot counter mod 16): slot 0 works
 * like any other (a classic duplicate and a late MAG of counter 0; FD
 * copies of counters 0 and 16). A new sample that reuses a counter frees
 * the old sample's memory: after its slot is pushed out, its next frame
 * opens a slot of its own, it is no duplicate of the old sample. */
static void asm_recent_slots(void)
{
    vsr_can_frame f[4], g[4], h[5][4];
    uint32_t seqs[8];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    VT_CHECK(frames_of(30, 0, true, f) == 4);
    push_range(f, 0, 3, 1000);                                   /* TIME, GYRO, ACCEL: out */
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 30u);
    VT_CHECK(vsr_can_asm_push(&A, &f[1], 1100) == VSR_CAN_E_DUPLICATE);
    VT_CHECK(vsr_can_asm_push(&A, &f[3], 1200) == VSR_CAN_OK && vsr_can_asm_stats_get(&A)->mag_late == 1);

    frames_of(40, 3, false, g);
    push_range(g, 0, 3, 2000);                                   /* counter 3: out */
    VT_CHECK(pop_seqs(seqs, 8) == 1);
    frames_of(41, 3, false, h[0]);                               /* counter 3 again, a new seq */
    push_range(h[0], 0, 1, 2100);
    for (int k = 1; k < 5; k++) { frames_of(41u + (uint32_t)k, (uint8_t)(3 + k), false, h[k]); push_range(h[k], 0, 1, 2100u + (uint64_t)k); }
    /* four slots: the counter-3 sample (started first) was pushed out */
    uint32_t dup0 = vsr_can_asm_stats_get(&A)->duplicates;
    VT_CHECK(vsr_can_asm_push(&A, &h[0][1], 2200) == VSR_CAN_OK && vsr_can_asm_stats_get(&A)->duplicates == dup0);

    vsr_can_asm_config cfg = vsr_can_asm_config_default(VSR_IMU_DELTA);
    VT_CHECK(vsr_can_asm_init(&A, &cfg));
    vsr_can_ids ids = vsr_can_ids_default();
    vt_rng r = vt_rng_make(79);
    vsr_can_frame fd[2];
    for (int k = 0; k < 2; k++) {
        vsr_imu_sample d = delta_sample((uint32_t)(16 * k), &r);   /* counters 0 and 16: slot 0 */
        vsr_can_encode_fd(&ids, &d, &fd[k]);
        VT_CHECK(vsr_can_asm_push(&A, &fd[k], 3000u + (uint64_t)k * 100u) == VSR_CAN_OK);
        VT_CHECK(vsr_can_asm_push(&A, &fd[k], 3050u + (uint64_t)k * 100u) == VSR_CAN_E_DUPLICATE);
    }
    VT_CHECK(vsr_can_asm_push(&A, &fd[0], 3300) == VSR_CAN_OK);   /* counter 0's slot now holds 16's */
}

static void asm_slot_pressure_stale(void)
{
    vsr_can_frame f0[4], live[4], stale[4][4];
    uint32_t seqs[8];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f0, 0, (int)frames_of(100, 0, false, f0), 100);  /* the reference, out */
    VT_CHECK(pop_seqs(NULL, 0) == 1);
    for (int k = 0; k < 4; k++) frames_of(90u - (uint32_t)k, (uint8_t)(5 + k), false, stale[k]);
    for (int k = 0; k < 3; k++) push_range(stale[k], 0, 1, 101u + (uint64_t)k);   /* counters 5, 6, 7 */
    frames_of(101, 1, false, live);
    push_range(live, 0, 2, 104);                                 /* TIME, GYRO of the live sample */
    push_range(stale[3], 0, 1, 105);                             /* counter 8: the counter-5 slot goes */
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(st->incomplete_samples == 1 && st->incomplete_frames == 1 && st->frames_pending == 5);
    /* the oldest wherever its slot: counter 8 reused the first slot, so the
     * counter-6 slot goes */
    vsr_can_frame s9[4];
    frames_of(86, 9, false, s9);
    push_range(s9, 0, 1, 106);
    VT_CHECK(st->incomplete_samples == 2 && st->incomplete_frames == 2 && st->frames_pending == 5);
    /* the live sample completes and leaves: counter 7's slot, opened before
     * it, is stale (drop_stale), 8's and 9's, opened after, stay */
    push_range(live, 2, 3, 107);
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 101u);
    VT_CHECK(st->incomplete_samples == 2 && st->incomplete_frames == 3 && st->duplicates == 0 && st->frames_pending == 2 && balanced(st));

    /* started at the same time: the smaller key goes, wherever its slot */
    vsr_can_frame g[6][4];
    static const uint8_t order[4] = { 3, 1, 4, 2 };
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (uint32_t k = 0; k < 6; k++) frames_of(k, (uint8_t)k, false, g[k]);
    push_range(g[0], 0, 3, 100);
    VT_CHECK(pop_seqs(NULL, 0) == 1);
    for (int i = 0; i < 4; i++) push_range(g[order[i]], 0, 1, 200);
    push_range(g[5], 0, 1, 200);                                 /* 1 given up */
    for (int k = 2; k <= 5; k++) push_range(g[k], 1, 3, 210);
    VT_CHECK(pop_seqs(seqs, 8) == 4 && seqs[0] == 2u && seqs[3] == 5u);
    VT_CHECK(st->incomplete_samples == 1 && st->incomplete_frames == 1 && balanced(st));
}

/* Under slot pressure a complete sample is never pushed out ahead of the
 * partial one it waits for: here the complete counter-2 sample is the
 * oldest slot (counter 1 restarted with a new seq after it), and the
 * partial counter-1 slot goes instead, so the output stays in counter order. */
static void asm_slot_pressure_keeps_order(void)
{
    vsr_can_frame f[6][4], r1[4];
    uint32_t seqs[8];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (uint32_t k = 0; k < 6; k++) frames_of(k, (uint8_t)k, false, f[k]);
    frames_of(16, 1, false, r1);                                 /* counter 1 again, a new seq */
    push_range(f[0], 0, 3, 100);
    VT_CHECK(pop_seqs(NULL, 0) == 1);
    push_range(f[1], 0, 1, 100);
    push_range(f[2], 0, 3, 101);                                 /* complete, held behind 1 */
    push_range(r1, 0, 1, 102);                                   /* 1 given up, a new partial 1 */
    push_range(f[3], 0, 1, 103);
    push_range(f[4], 0, 1, 104);
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(vsr_can_asm_ready(&A) == 0 && st->incomplete_samples == 1);
    push_range(f[5], 0, 1, 105);                                 /* the partial 1 goes, 2 is released */
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 2u && st->incomplete_samples == 2);
    push_range(r1, 1, 3, 106);                                   /* the rest of 1: too late */
    for (int k = 3; k <= 5; k++) push_range(f[k], 1, 3, 107);
    VT_CHECK(pop_seqs(seqs, 8) == 3 && seqs[0] == 3u && seqs[2] == 5u && balanced(st));
}

/* A 1 kHz classic stream (frames_of: gyro.x = 0.01 seq) with one GYRO copy
 * (of sample 20) pushed after sample `after` at host time t_copy; sample 20
 * loses its ACCEL when lose20. Returns the samples popped whose gyro is not
 * their own (0: none mixed), and how many samples came out (*n). */
static int stream_with_stale_copy(int after, uint64_t t_copy, bool lose20, int *n)
{
    vsr_can_frame f[40][4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (int k = 0; k < 40; k++) frames_of((uint32_t)k, (uint8_t)(k % 15), false, f[k]);
    int mixed = 0;
    *n = 0;
    for (int k = 0; k < 40; k++) {
        uint64_t t0 = 1000000u + 1000u * (uint64_t)k;
        for (int i = 0; i < 3; i++)
            if (!(lose20 && k == 20 && i == 2)) (void)vsr_can_asm_push(&A, &f[k][i], t0 + 50u * (uint64_t)i);
        if (k == after) (void)vsr_can_asm_push(&A, &f[20][1], t_copy);
        vsr_imu_sample o;
        while (vsr_can_asm_pop(&A, &o)) { (*n)++; if (fabsf(o.gyro_b.x - 0.01f * (float)o.seq) > 1e-3f) mixed++; }
    }
    return mixed;
}

/* A GYRO copy that no recent sample catches (delayed past timeout_us, or of
 * a sample given up) opens a slot of its own; a sample does not start after
 * a later one's frames, so once an earlier sample leaves, that slot is
 * stale: its frame is a duplicate. Before (review finding) the next sample
 * with its counter took the copy's gyro for its own, and its own GYRO was
 * dropped as the duplicate. */
static void asm_stale_copy_never_joins(void)
{
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    int n = 0;
    /* 12.5 ms late, after sample 32 (counter 5 lands 3 ahead of 32's) */
    VT_CHECK(stream_with_stale_copy(32, 1032500u, false, &n) == 0 && n == 40);
    VT_CHECK(st->incomplete_frames == 1 && st->incomplete_samples == 0 && st->frames_pending == 0 && balanced(st));
    /* 10.5, 11.5 and 13.5 ms late: 5, 4 and 2 ahead */
    VT_CHECK(stream_with_stale_copy(30, 1030500u, false, &n) == 0 && n == 40 && st->incomplete_frames == 1);
    VT_CHECK(stream_with_stale_copy(31, 1031500u, false, &n) == 0 && n == 40 && st->incomplete_frames == 1);
    VT_CHECK(stream_with_stale_copy(33, 1033500u, false, &n) == 0 && n == 40 && st->incomplete_frames == 1 && balanced(st));
    /* sample 20 given up (its ACCEL lost), its GYRO again 6 ms later */
    VT_CHECK(stream_with_stale_copy(26, 1026000u, true, &n) == 0 && n == 39);
    VT_CHECK(st->incomplete_frames == 3 && st->incomplete_samples == 1 && st->frames_pending == 0 && balanced(st));
}

/* The TIME frame of a sample whose slot holds data frames alone: they are
 * stale when a sample before it (a smaller counter) started after them
 * (stale_before_time), wherever that one's slot; not when it started before
 * (the next sample's frames overtaking the current one) nor at the same
 * host time (the order is unknown: the frames stay). */
static void asm_stale_before_time(void)
{
    vsr_can_frame f0[4], f1[4], f2[4], old[4];
    uint32_t seqs[8];
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    frames_of(10, 0, false, f0);
    frames_of(11, 1, false, f1);
    frames_of(12, 2, false, f2);
    frames_of(97, 2, false, old);                                /* counter 2, 15 samples before 12 */
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f0, 0, 1, 100);                                   /* 10 opens slot 0 */
    push_range(old, 1, 2, 101);                                  /* a stale GYRO with counter 2: slot 1 */
    push_range(f0, 1, 3, 102);                                   /* 10 leaves: slot 0 free */
    push_range(f1, 1, 3, 103);                                   /* 11, its TIME lost: slot 0, after it */
    push_range(f2, 0, 3, 104);                                   /* 12's TIME: the stale GYRO goes */
    VT_CHECK(st->incomplete_frames == 1 && st->incomplete_samples == 0 && st->duplicates == 0);
    (void)vsr_can_asm_poll(&A, 20000u);                          /* 11 times out, 12 leaves */
    vsr_imu_sample o;
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 10u);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 12u && fabsf(o.gyro_b.x - 0.12f) < 1e-3f);   /* its own gyro */
    VT_CHECK(st->incomplete_samples == 1 && vsr_can_asm_ready(&A) == 0 && balanced(st));

    /* the next sample's GYRO first, while the current one assembles: kept */
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f0, 0, 3, 100);
    (void)pop_seqs(NULL, 0);
    push_range(f1, 0, 2, 101);                                   /* 11 assembling */
    push_range(f2, 1, 2, 102);                                   /* 12's GYRO overtakes */
    push_range(f2, 0, 1, 103);                                   /* 12's TIME joins it */
    push_range(f1, 2, 3, 104);
    push_range(f2, 2, 3, 105);
    VT_CHECK(pop_seqs(seqs, 8) == 2 && seqs[0] == 11u && seqs[1] == 12u && st->incomplete_frames == 0 && balanced(st));

    /* a sample before it started at the same host time as the data frames */
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f0, 0, 3, 100);
    (void)pop_seqs(NULL, 0);
    push_range(f2, 1, 2, 101);                                   /* 12's GYRO ... */
    push_range(f1, 1, 3, 101);                                   /* ... and 11's data, TIME lost, at once */
    push_range(f2, 0, 1, 102);
    push_range(f2, 2, 3, 103);
    VT_CHECK(st->incomplete_frames == 0 && vsr_can_asm_peek(&A) == NULL);   /* 12 complete, held behind 11 */
    (void)vsr_can_asm_poll(&A, 20000u);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 12u && fabsf(o.gyro_b.x - 0.12f) < 1e-3f && st->incomplete_samples == 1);

    /* a new sample with a held one's counter, the slots full: the held one
     * leaves first (release), so no partial slot is pushed out */
    vsr_can_frame f4[4], f5[4], g2[4];
    frames_of(14, 4, false, f4);
    frames_of(15, 5, false, f5);
    frames_of(27, 2, false, g2);
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f0, 0, 3, 100);
    (void)pop_seqs(NULL, 0);
    push_range(f1, 0, 1, 101);                                   /* 11 partial */
    push_range(f2, 0, 3, 102);                                   /* 12 complete, held */
    push_range(f4, 0, 1, 103);
    push_range(f5, 0, 1, 104);                                   /* four slots in use */
    push_range(g2, 0, 1, 105);                                   /* counter 2 again: 11 goes, 12 leaves */
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 12u && st->incomplete_samples == 1 && st->frames_pending == 3);
}

/* 20 000 samples at 1 kHz in wire order, 1 % of the frames lost and 2 % of
 * them copied with a delay of up to 13.5 periods (beyond timeout_us, but
 * less than the 15 of the counter's cycle less the next sample's lead):
 * every sample out is whole, its own frames only, in seq order. Before the
 * review fixes about 1 in 2000 took a copy's reading. */
static void asm_copies_never_mix(void)
{
    enum { NS = 20000, MAXC = 64 };
    static struct { vsr_can_frame f; uint64_t t; } cp[MAXC];   /* copies not yet sent */
    int ncp = 0, mixed = 0, order = 0, out = 0, dropped_copies = 0;
    long last = -1;
    vt_rng r = vt_rng_make(71);
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    for (int k = 0; k <= NS; k++) {
        vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE);
        s.seq = (uint32_t)k; s.counter = (uint8_t)(k % 15); s.time_us = 1000u * (uint64_t)k;
        s.gyro_b = v3((float)(k % 3000) * VSR_CAN_GYRO_LSB, 0.0f, 0.0f);
        s.accel_b = v3((float)(k % 3000) * VSR_CAN_ACCEL_LSB, 0.0f, 0.0f);
        vsr_can_frame f[4];
        size_t nf = k < NS ? vsr_can_encode_classic(&ids, &s, f) : 0u;
        for (size_t i = 0; i <= nf; i++) {
            /* the bus in time order: the copies due before this frame, the
             * earliest first, then the frame (after the last: every copy) */
            uint64_t t = i < nf ? 1000000u + 1000u * (uint64_t)k + 50u * i : UINT64_MAX;
            for (;;) {
                int m = -1;
                for (int c = 0; c < ncp; c++) if (cp[c].t <= t && (m < 0 || cp[c].t < cp[m].t)) m = c;
                if (m < 0) break;
                (void)vsr_can_asm_push(&A, &cp[m].f, cp[m].t);
                cp[m] = cp[--ncp];
            }
            if (i == nf) break;
            if (vt_rng_u64(&r) % 100u != 0u) (void)vsr_can_asm_push(&A, &f[i], t);   /* 1 % lost */
            if (vt_rng_u64(&r) % 50u == 0u) {                                      /* 2 % copied */
                if (ncp < MAXC) { cp[ncp].f = f[i]; cp[ncp].t = t + 1u + vt_rng_u64(&r) % 13500u; ncp++; }
                else dropped_copies++;
            }
            vsr_imu_sample o;
            while (vsr_can_asm_pop(&A, &o)) {
                long q = (long)(o.time_us / 1000u);
                int g = (int)lroundf(o.gyro_b.x / VSR_CAN_GYRO_LSB), ac = (int)lroundf(o.accel_b.x / VSR_CAN_ACCEL_LSB);
                if (o.seq != (uint32_t)q || g != (int)(q % 3000) || ac != (int)(q % 3000)) mixed++;
                if (q <= last) order++;
                last = q;
                out++;
            }
        }
    }
    (void)vsr_can_asm_poll(&A, UINT64_MAX / 2u);
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    vt_measure("asm_copies_mixed", (double)mixed, "samples of 20000 (1 % frames lost, 2 % copied up to 13.5 periods late)");
    VT_CHECK(dropped_copies == 0 && st->duplicates > 500u && st->incomplete_frames > 100u);
    VT_CHECK(mixed == 0 && order == 0 && out > NS * 9 / 10 && balanced(st));
}

/* A TIME frame with a new seq for a counter whose slot is in use ends that
 * sample: emitted if complete (here held back: the partial sample before it
 * is given up, so the output stays in counter order), given up if not. */
static void asm_new_sample_same_counter(void)
{
    vsr_can_frame a[4], b[4], b2[4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    frames_of(1, 1, false, a);
    frames_of(2, 2, false, b);
    frames_of(20, 2, false, b2);                                 /* counter 2 again, seq 20 */
    push_range(a, 0, 1, 100);
    push_range(b, 0, 3, 110);                                    /* complete, held behind 1 */
    push_range(b2, 0, 1, 120);
    const vsr_can_asm_stats *st = vsr_can_asm_stats_get(&A);
    VT_CHECK(st->samples_ok == 1 && st->incomplete_samples == 1 && vsr_can_asm_ready(&A) == 1);
    /* the rest of 1 now is too late: 1 never comes out after 2 (review
     * finding: it was, a counter jump of 14); its frames wait as a partial
     * sample and hold 20 back until they time out */
    push_range(a, 1, 3, 130);
    push_range(b2, 1, 3, 140);
    uint32_t seqs[8];
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 2u);
    (void)vsr_can_asm_poll(&A, 100000u);
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 20u && st->incomplete_samples == 2 && st->counter_jumps == 1);
    VT_CHECK(st->samples_ok == 2 && st->frames_pending == 0 && balanced(st));

    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(b, 0, 2, 110);                                    /* partial */
    push_range(b2, 0, 1, 120);
    VT_CHECK(st->samples_ok == 0 && st->incomplete_samples == 1 && st->incomplete_frames == 2 && balanced(st));

    /* only the partial samples before it go: one after it stays */
    vsr_can_frame c[4];
    frames_of(3, 3, false, c);
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(a, 0, 1, 100);
    push_range(b, 0, 3, 110);
    push_range(c, 0, 1, 115);
    push_range(b2, 0, 1, 120);
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 2u && st->incomplete_samples == 1 && st->frames_pending == 2);
    push_range(c, 1, 3, 130);
    VT_CHECK(pop_seqs(seqs, 8) == 1 && seqs[0] == 3u && balanced(st));
}

/* A slot is reset for each sample: clip bits and a MAG reading of the
 * sample before in that slot do not carry over. */
static void asm_slot_starts_clean(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE), o;
    vsr_can_frame f[4];
    s.seq = 1; s.counter = 1; s.time_us = 1000;
    s.clip = VSR_IMU_CLIP_GYRO | VSR_IMU_CLIP_ACCEL | VSR_IMU_CLIP_MAG;
    s.has_mag = true;
    vsr_can_encode_classic(&ids, &s, f);
    static const int order[4] = {0, 1, 3, 2};                    /* MAG inside the sample */
    for (int i = 0; i < 4; i++) (void)vsr_can_asm_push(&A, &f[order[i]], 100);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.has_mag && o.clip == (VSR_IMU_CLIP_GYRO | VSR_IMU_CLIP_ACCEL | VSR_IMU_CLIP_MAG));
    s = vsr_imu_sample_default(VSR_IMU_RATE);
    s.seq = 2; s.counter = 2; s.time_us = 2000;
    push_range(f, 0, (int)vsr_can_encode_classic(&ids, &s, f), 200);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && !o.has_mag && o.clip == 0);
}

/* Keys: the counter of the last emitted sample is the farthest ahead (a new
 * sample under it waits behind the next counter's partial one); before
 * anything was emitted the first frame's counter is the next one. */
static void asm_key_order(void)
{
    vsr_can_frame f[4], g[4];
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(f, 0, (int)frames_of(1, 5, false, f), 100);      /* counter 5 emitted */
    VT_CHECK(pop_seqs(NULL, 0) == 1);
    frames_of(2, 6, false, f);
    push_range(f, 0, 1, 200);                                    /* counter 6: partial */
    push_range(g, 0, (int)frames_of(30, 5, false, g), 210);     /* counter 5 again: complete */
    VT_CHECK(vsr_can_asm_ready(&A) == 0);

    VT_CHECK(vsr_can_asm_init(&A, NULL));
    frames_of(2, 5, false, f);
    push_range(f, 0, 1, 100);                                    /* the first frame: counter 5 */
    push_range(g, 0, (int)frames_of(1, 4, false, g), 110);      /* counter 4: behind it */
    VT_CHECK(vsr_can_asm_ready(&A) == 0);
}

/* Late MAG frames: the queued sample with that counter and seq is patched
 * (also the second one in the queue, and not another with the same seq),
 * with its clip bits and valid bit; one whose sample was popped is offered
 * through pop_mag with its clip bits. */
static void asm_late_mag_patch(void)
{
    vsr_can_ids ids = vsr_can_ids_default();
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_RATE), o;
    vsr_can_frame f1[4], f2[4];
    s.seq = 7; s.counter = 1; s.time_us = 1000; s.has_mag = true;
    s.mag_b = v3(1.0f, 1.0f, 1.0f);
    vsr_can_encode_classic(&ids, &s, f1);
    s.counter = 2;                                              /* the same sample under the next counter */
    s.mag_b = v3(2.0f, 2.0f, 2.0f);
    s.clip = 0x040;                                             /* mag x */
    vsr_can_encode_classic(&ids, &s, f2);
    push_range(f1, 0, 3, 100);
    push_range(f2, 0, 3, 110);
    VT_CHECK(vsr_can_asm_push(&A, &f2[3], 120) == VSR_CAN_OK);  /* late, for the second */
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.counter == 1 && !o.has_mag && !(o.valid & VSR_IMU_VALID_MAG));
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.counter == 2 && o.has_mag && (o.valid & VSR_IMU_VALID_MAG) && o.clip == 0x040);
    VT_NEAR(o.mag_b.x, 2.0, 1e-4);

    s.seq = 8; s.counter = 3; s.valid = VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL;   /* mag invalid */
    vsr_can_encode_classic(&ids, &s, f1);
    push_range(f1, 0, 3, 200);
    VT_CHECK(vsr_can_asm_push(&A, &f1[3], 210) == VSR_CAN_OK);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.has_mag && !(o.valid & VSR_IMU_VALID_MAG));

    s.seq = 9; s.counter = 4; s.clip = 0x080;                   /* mag y */
    vsr_can_encode_classic(&ids, &s, f1);
    push_range(f1, 0, 3, 300);
    VT_CHECK(vsr_can_asm_pop(&A, NULL));
    vsr_can_mag m;
    VT_CHECK(vsr_can_asm_push(&A, &f1[3], 310) == VSR_CAN_OK && vsr_can_asm_pop_mag(&A, &m));
    VT_CHECK(m.seq == 9u && m.clip == 0x080 && !m.valid);
}

/* ---- condition outcomes found untaken by make test-coverage ------------- */

/* The assembler refuses each bad configuration field alone and takes the
 * default (can_imu.h); an FD sample with a reading but no MAG validity bit
 * goes out as "no reading", and a NaN dvel clears the ACCEL bit; an unknown
 * result has the name "?". */
static void can_coverage_corners(void)
{
    for (int k = 0; k < 4; k++) {
        vsr_can_asm_config c = vsr_can_asm_config_default(VSR_IMU_DELTA);
        if (k == 0) c.kind = (vsr_imu_kind)7;
        if (k == 1) c.ids.fd_id = c.ids.classic_base + 2u;
        if (k == 2) c.timeout_us = 0;
        if (k == 3) c.max_hold = VSR_CAN_ASM_SLOTS;
        VT_CHECK(!vsr_can_asm_init(&A, &c));
        VT_CHECK(A.cfg.kind == VSR_IMU_RATE && A.cfg.timeout_us == 10000u && A.cfg.max_hold == 1u);
    }
    vsr_can_ids ids = vsr_can_ids_default();
    vsr_imu_sample s = vsr_imu_sample_default(VSR_IMU_DELTA);
    vsr_can_frame f;
    vsr_can_msg m;
    s.has_mag = true;
    s.mag_b = v3(10, 20, 30);
    s.valid = VSR_IMU_VALID_GYRO | VSR_IMU_VALID_ACCEL;
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && !m.fd.has_mag && !(m.fd.valid & VSR_IMU_VALID_MAG));
    s = vsr_imu_sample_default(VSR_IMU_DELTA);
    s.dvel_b = v3(0, NAN, 0);
    vsr_can_encode_fd(&ids, &s, &f);
    VT_CHECK(vsr_can_decode(&ids, &f, &m) == VSR_CAN_OK && !(m.fd.valid & VSR_IMU_VALID_ACCEL) &&
             (m.fd.valid & VSR_IMU_VALID_GYRO));
    VT_CHECK(strcmp(vsr_can_result_name((vsr_can_result)99), "?") == 0);
    /* Two queued samples under one counter (a new seq reusing it): a late MAG
     * for that counter patches the newer one only. */
    vsr_can_frame g1[4], g2[4];
    vsr_imu_sample o;
    VT_CHECK(vsr_can_asm_init(&A, NULL));
    push_range(g1, 0, (int)frames_of(1, 4, false, g1), 100);
    VT_CHECK(frames_of(2, 4, true, g2) == 4);
    push_range(g2, 0, 3, 200);
    VT_CHECK(vsr_can_asm_push(&A, &g2[3], 210) == VSR_CAN_OK);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 1 && !o.has_mag);
    VT_CHECK(vsr_can_asm_pop(&A, &o) && o.seq == 2 && o.has_mag);
    VT_NEAR(o.mag_b.z, 2.0, 0.1);
}

void suite_can(void)
{
    scaling_constants();
    classic_layout();
    fd_layout();
    classic_round_trip();
    fd_round_trip();
    classic_corners();
    fd_corners();
    decoder_errors();
    sample_reset_fields();
    asm_in_order();
    asm_reject_classes();
    asm_interleave_reorder();
    asm_loss_and_timeout();
    asm_peek_drop();
    asm_held_released_by_push();
    asm_fd();
    asm_garbage();
    ids_limits();
    other_ids();
    decode_zeroes_other_fields();
    encode_clears_frame();
    clip_bits_as_given();
    fd_exact_int32_limits();
    fd_valid_bits();
    sample_default_values();
    asm_config_values();
    asm_counter_repeat_skips();
    asm_recent_samples();
    asm_complete_not_held_by_later();
    asm_held_beyond_max_hold();
    asm_release_before_next_frame();
    asm_slot_pressure();
    asm_late_copy_not_joined();
    asm_recent_slots();
    asm_slot_pressure_stale();
    asm_slot_pressure_keeps_order();
    asm_new_sample_same_counter();
    asm_stale_copy_never_joins();
    asm_stale_before_time();
    asm_copies_never_mix();
    asm_slot_starts_clean();
    asm_key_order();
    asm_late_mag_patch();
    can_coverage_corners();
}
