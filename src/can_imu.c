/* The IMU frame codec (docs/can.md): sample -> frames and frame -> fields
 * for the classic (TIME/GYRO/ACCEL/MAG) and CAN FD (IMU_SAMPLE_FD) encodings.
 * Little-endian fields; every integer conversion is explicit and defined for
 * every input (no signed overflow, no out-of-range float -> int cast). */
#include <math.h>
#include "versor/can_imu.h"
#include "versor/vec3.h"

/* ---- little-endian byte access --------------------------------------- */

static void put16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)(v & 0xFFu); p[1] = (uint8_t)(v >> 8); }
static void put32(uint8_t *p, uint32_t v) { put16(p, (uint16_t)(v & 0xFFFFu)); put16(p + 2, (uint16_t)(v >> 16)); }
static void put64(uint8_t *p, uint64_t v) { put32(p, (uint32_t)(v & 0xFFFFFFFFu)); put32(p + 4, (uint32_t)(v >> 32)); }
static uint16_t get16(const uint8_t *p) { return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8)); }
static uint32_t get32(const uint8_t *p) { return (uint32_t)get16(p) | ((uint32_t)get16(p + 2) << 16); }
static uint64_t get64(const uint8_t *p) { return (uint64_t)get32(p) | ((uint64_t)get32(p + 4) << 32); }

/* Two's complement reinterpretation without implementation-defined casts. */
static int16_t as_i16(uint16_t u) { return (u & 0x8000u) ? (int16_t)(-(int32_t)(uint16_t)~u - 1) : (int16_t)u; }
static int32_t as_i32(uint32_t u) { return (u & 0x80000000u) ? -(int32_t)(~u) - 1 : (int32_t)u; }
static uint16_t as_u16(int16_t v) { return (uint16_t)(v < 0 ? (uint16_t)(65536 + (int32_t)v) : (uint16_t)v); }
static uint32_t as_u32(int32_t v) { return v < 0 ? (uint32_t)(-(v + 1)) ^ 0xFFFFFFFFu : (uint32_t)v; }

/* ---- quantisation ----------------------------------------------------- */

/* round(v * inv_lsb) saturated to +-32767; NaN -> 0 and *nan; beyond -> *clip. */
static int16_t quant16(float v, float inv_lsb, bool *clip, bool *nan)
{
    if (isnan(v)) { *nan = true; return 0; }
    float r = roundf(v * inv_lsb);
    if (r > 32767.0f)  { *clip = true; return 32767; }
    if (r < -32767.0f) { *clip = true; return -32767; }
    return (int16_t)r;
}

/* round(v * inv_lsb) saturated to +-2147483647 (2^31 - 1 is not a float: any
 * rounded value >= 2^31 is beyond it). */
static int32_t quant32(float v, float inv_lsb, bool *clip, bool *nan)
{
    if (isnan(v)) { *nan = true; return 0; }
    float r = roundf(v * inv_lsb);
    if (r >= 2147483648.0f)  { *clip = true; return 2147483647; }
    if (r <= -2147483648.0f) { *clip = true; return -2147483647; }
    return (int32_t)r;
}

static float vx(vsr_vec3 v, int i) { return i == 0 ? v.x : (i == 1 ? v.y : v.z); }

/* ---- identifiers and CRC domains ------------------------------------- */

vsr_can_ids vsr_can_ids_default(void)
{
    vsr_can_ids ids;
    ids.classic_base = VSR_CAN_CLASSIC_BASE_DEFAULT;
    ids.fd_id = VSR_CAN_FD_ID_DEFAULT;
    return ids;
}

bool vsr_can_ids_ok(const vsr_can_ids *ids)
{
    return ids->classic_base <= 0x7FCu && ids->fd_id <= 0x7FFu &&
           !(ids->fd_id >= ids->classic_base && ids->fd_id <= ids->classic_base + 3u);
}

/* CRC-8H2F over the identifier's two bytes (low first) then bytes 0-6. */
static uint8_t classic_crc(uint32_t id, const uint8_t *d)
{
    uint8_t idb[2];
    idb[0] = (uint8_t)(id & 0xFFu);
    idb[1] = (uint8_t)((id >> 8) & 0xFFu);
    uint8_t reg = vsr_crc8h2f_update(0xFFu, idb, 2);
    reg = vsr_crc8h2f_update(reg, d, 7);
    return (uint8_t)(reg ^ 0xFFu);
}

/* CRC-16/CCITT-FALSE over the identifier's two bytes then bytes 2-47. */
static uint16_t fd_crc(uint32_t id, const uint8_t *d)
{
    uint8_t idb[2];
    idb[0] = (uint8_t)(id & 0xFFu);
    idb[1] = (uint8_t)((id >> 8) & 0xFFu);
    uint16_t reg = vsr_crc16_ccitt_update(0xFFFFu, idb, 2);
    return vsr_crc16_ccitt_update(reg, d + 2, VSR_CAN_FD_LEN - 2u);
}

void vsr_can_seal(vsr_can_frame *f)
{
    if (f->len == VSR_CAN_CLASSIC_LEN) f->data[7] = classic_crc(f->id, f->data);
    else if (f->len == VSR_CAN_FD_LEN) put16(f->data, fd_crc(f->id, f->data));
}

uint8_t vsr_can_counter_next(vsr_imu_kind kind, uint8_t c)
{
    if (kind == VSR_IMU_DELTA) return (uint8_t)((c + 1u) & 0xFFu);
    return (uint8_t)((c % VSR_CAN_COUNTER_MOD + 1u) % VSR_CAN_COUNTER_MOD);
}

void vsr_imu_sample_reset(vsr_imu_sample *s, vsr_imu_kind kind)
{
    vsr_vec3 zero = vsr_vec3_make(0.0f, 0.0f, 0.0f);
    s->time_us = 0;
    s->seq = 0;
    s->counter = 0;
    s->flags = 0;
    s->valid = VSR_IMU_VALID_ALL;
    s->kind = (uint8_t)kind;
    s->clip = 0;
    s->has_mag = false;
    s->has_temp = false;
    s->gyro_b = zero;
    s->accel_b = zero;
    s->dtheta_b = zero;
    s->dvel_b = zero;
    s->mag_b = zero;
    s->temp_c = 0.0f;
}

vsr_imu_sample vsr_imu_sample_default(vsr_imu_kind kind)
{
    vsr_imu_sample s = {0};   /* padding zero too: the sample compares bytewise */
    vsr_imu_sample_reset(&s, kind);
    return s;
}

/* ---- encoders --------------------------------------------------------- */

static void frame_clear(vsr_can_frame *f, uint32_t id, uint8_t len, uint8_t flags)
{
    f->id = id; f->len = len; f->flags = flags;
    for (unsigned i = 0; i < VSR_CAN_MAX_DLEN; i++) f->data[i] = 0;
}

/* GYRO/ACCEL/MAG: 3 x int16, then counter | clip << 4 | valid << 7, CRC. */
static void encode_vec(vsr_can_frame *f, uint32_t id, vsr_vec3 v, float inv_lsb,
                       uint8_t counter, unsigned clip_in, bool valid_in)
{
    frame_clear(f, id, VSR_CAN_CLASSIC_LEN, 0);
    bool nan = false;
    unsigned clip = clip_in & 7u;
    for (int i = 0; i < 3; i++) {
        bool c = false;
        put16(f->data + 2 * i, as_u16(quant16(vx(v, i), inv_lsb, &c, &nan)));
        if (c) clip |= 1u << i;
    }
    bool valid = valid_in && !nan;
    f->data[6] = (uint8_t)(counter | (clip << 4) | (valid ? 0x80u : 0u));
    f->data[7] = classic_crc(id, f->data);
}

size_t vsr_can_encode_classic(const vsr_can_ids *ids, const vsr_imu_sample *s, vsr_can_frame *out)
{
    uint32_t base = ids->classic_base;
    uint8_t counter = (uint8_t)(s->counter % VSR_CAN_COUNTER_MOD);
    unsigned flags = (s->flags & VSR_IMU_F_MASK & ~VSR_IMU_F_MAG) | (s->has_mag ? VSR_IMU_F_MAG : 0u);

    vsr_can_frame *t = &out[0];
    frame_clear(t, base + VSR_CAN_MSG_TIME, VSR_CAN_CLASSIC_LEN, 0);
    put32(t->data, (uint32_t)(s->time_us & 0xFFFFFFFFu));
    put16(t->data + 4, (uint16_t)(s->seq & 0xFFFFu));
    t->data[6] = (uint8_t)(counter | (flags << 4));
    t->data[7] = classic_crc(t->id, t->data);

    encode_vec(&out[1], base + VSR_CAN_MSG_GYRO, s->gyro_b, 1.0f / VSR_CAN_GYRO_LSB, counter,
               s->clip & VSR_IMU_CLIP_GYRO, (s->valid & VSR_IMU_VALID_GYRO) != 0);
    encode_vec(&out[2], base + VSR_CAN_MSG_ACCEL, s->accel_b, 1.0f / VSR_CAN_ACCEL_LSB, counter,
               (s->clip & VSR_IMU_CLIP_ACCEL) >> 3, (s->valid & VSR_IMU_VALID_ACCEL) != 0);
    if (!s->has_mag) return 3;
    encode_vec(&out[3], base + VSR_CAN_MSG_MAG, s->mag_b, 1.0f / VSR_CAN_MAG_LSB, counter,
               (s->clip & VSR_IMU_CLIP_MAG) >> 6, (s->valid & VSR_IMU_VALID_MAG) != 0);
    return 4;
}

void vsr_can_encode_fd(const vsr_can_ids *ids, const vsr_imu_sample *s, vsr_can_frame *out)
{
    frame_clear(out, ids->fd_id, VSR_CAN_FD_LEN, VSR_CAN_FLAG_FD | VSR_CAN_FLAG_BRS);
    uint8_t *d = out->data;
    bool nan_th = false, nan_dv = false, clip_th = (s->clip & VSR_IMU_CLIP_GYRO) != 0,
         clip_dv = (s->clip & VSR_IMU_CLIP_ACCEL) != 0;
    for (int i = 0; i < 3; i++) {
        put32(d + 16 + 4 * i, as_u32(quant32(vx(s->dtheta_b, i), 1.0f / VSR_CAN_DTHETA_LSB, &clip_th, &nan_th)));
        put32(d + 28 + 4 * i, as_u32(quant32(vx(s->dvel_b, i), 1.0f / VSR_CAN_DVEL_LSB, &clip_dv, &nan_dv)));
    }
    /* Mag: no validity bit in the FD frame, so NaN (or no reading) -> "none". */
    bool nan_mag = false, clip_mag = false;
    int16_t m[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) m[i] = quant16(vx(s->mag_b, i), 1.0f / VSR_CAN_MAG_LSB, &clip_mag, &nan_mag);
    bool mag = s->has_mag && !nan_mag && (s->valid & VSR_IMU_VALID_MAG);
    for (int i = 0; i < 3; i++) put16(d + 40 + 2 * i, mag ? as_u16(m[i]) : 0x8000u);
    bool nan_t = false, clip_t = false;
    int16_t temp = quant16(s->temp_c, 1.0f / VSR_CAN_TEMP_LSB, &clip_t, &nan_t);
    put16(d + 46, (s->has_temp && !nan_t) ? as_u16(temp) : 0x8000u);

    bool v_th = (s->valid & VSR_IMU_VALID_GYRO) && !nan_th;
    bool v_dv = (s->valid & VSR_IMU_VALID_ACCEL) && !nan_dv;
    unsigned flags = (s->flags & VSR_IMU_F_MASK & ~VSR_IMU_F_MAG) | (mag ? VSR_IMU_F_MAG : 0u);
    flags |= (v_th ? 0x10u : 0u) | (v_dv ? 0x20u : 0u) | (clip_th ? 0x40u : 0u) | (clip_dv ? 0x80u : 0u);
    d[2] = s->counter;
    d[3] = (uint8_t)flags;
    put32(d + 4, s->seq);
    put64(d + 8, s->time_us);
    put16(d, fd_crc(out->id, d));
}

/* ---- decoder ---------------------------------------------------------- */

const char *vsr_can_result_name(vsr_can_result r)
{
    switch (r) {
    case VSR_CAN_OK:           return "ok";
    case VSR_CAN_E_ERRFRAME:   return "error-frame";
    case VSR_CAN_E_RTR:        return "rtr";
    case VSR_CAN_E_UNKNOWN_ID: return "unknown-id";
    case VSR_CAN_E_FORMAT:     return "wrong-format";
    case VSR_CAN_E_LENGTH:     return "bad-length";
    case VSR_CAN_E_CRC:        return "bad-crc";
    case VSR_CAN_E_COUNTER:    return "bad-counter";
    case VSR_CAN_E_DUPLICATE:  return "duplicate";
    }
    return "?";
}

static vsr_vec3 scaled(const int16_t raw[3], float lsb)
{
    vsr_vec3 v;
    v.x = (float)raw[0] * lsb; v.y = (float)raw[1] * lsb; v.z = (float)raw[2] * lsb;
    return v;
}

static vsr_vec3 scaled32(const uint8_t *p, float lsb)
{
    vsr_vec3 v;
    v.x = (float)as_i32(get32(p)) * lsb;
    v.y = (float)as_i32(get32(p + 4)) * lsb;
    v.z = (float)as_i32(get32(p + 8)) * lsb;
    return v;
}

static void decode_fd(const uint8_t *d, vsr_can_msg *m)
{
    vsr_imu_sample *s = &m->fd;
    unsigned flags = d[3];
    s->kind = VSR_IMU_DELTA;
    s->counter = d[2];
    s->seq = get32(d + 4);
    s->time_us = get64(d + 8);
    s->dtheta_b = scaled32(d + 16, VSR_CAN_DTHETA_LSB);
    s->dvel_b = scaled32(d + 28, VSR_CAN_DVEL_LSB);
    int16_t mag[3];
    bool has_mag = true;
    for (int i = 0; i < 3; i++) {
        uint16_t u = get16(d + 40 + 2 * i);
        if (u == 0x8000u) has_mag = false;
        mag[i] = as_i16(u);
    }
    s->has_mag = has_mag;
    if (has_mag) s->mag_b = scaled(mag, VSR_CAN_MAG_LSB);
    uint16_t t = get16(d + 46);
    s->has_temp = t != 0x8000u;
    if (s->has_temp) s->temp_c = (float)as_i16(t) * VSR_CAN_TEMP_LSB;
    s->flags = (uint8_t)(flags & VSR_IMU_F_MASK);
    s->valid = (uint8_t)(((flags & 0x10u) ? VSR_IMU_VALID_GYRO : 0u) |
                         ((flags & 0x20u) ? VSR_IMU_VALID_ACCEL : 0u) |
                         (has_mag ? VSR_IMU_VALID_MAG : 0u));
    s->clip = (uint16_t)(((flags & 0x40u) ? VSR_IMU_CLIP_GYRO : 0u) | ((flags & 0x80u) ? VSR_IMU_CLIP_ACCEL : 0u));
    m->counter = s->counter;
    m->flags = s->flags;
}

/* Checks first, then writes *out directly: no whole-message temporary (a
 * 140-byte clear and copy per frame, most of the decoder's cost on a
 * Cortex-M). A classic frame writes every field but fd. */
vsr_can_result vsr_can_decode(const vsr_can_ids *ids, const vsr_can_frame *f, vsr_can_msg *out)
{
    if (f->flags & VSR_CAN_FLAG_ERR) return VSR_CAN_E_ERRFRAME;
    if (f->flags & VSR_CAN_FLAG_RTR) return VSR_CAN_E_RTR;
    if ((f->flags & VSR_CAN_FLAG_EFF) || f->id > 0x7FFu) return VSR_CAN_E_UNKNOWN_ID;

    bool fd = (f->flags & VSR_CAN_FLAG_FD) != 0;
    const uint8_t *d = f->data;
    if (f->id >= ids->classic_base && f->id <= ids->classic_base + 3u) {
        uint8_t type = (uint8_t)(f->id - ids->classic_base);
        if (fd) return VSR_CAN_E_FORMAT;
        if (f->len != VSR_CAN_CLASSIC_LEN) return VSR_CAN_E_LENGTH;
        if (classic_crc(f->id, d) != d[7]) return VSR_CAN_E_CRC;
        uint8_t counter = (uint8_t)(d[6] & 0x0Fu);
        if (counter >= VSR_CAN_COUNTER_MOD) return VSR_CAN_E_COUNTER;
        out->type = type;
        out->counter = counter;
        if (type == VSR_CAN_MSG_TIME) {
            out->time_us = get32(d);
            out->seq = get16(d + 4);
            out->flags = (uint8_t)(d[6] >> 4);
            out->clip = 0;
            out->valid = false;
            for (int i = 0; i < 3; i++) out->raw[i] = 0;
            out->v.x = 0.0f; out->v.y = 0.0f; out->v.z = 0.0f;
        } else {
            out->time_us = 0;
            out->seq = 0;
            out->flags = 0;
            for (int i = 0; i < 3; i++) out->raw[i] = as_i16(get16(d + 2 * i));
            out->clip = (uint8_t)((d[6] >> 4) & 7u);
            out->valid = (d[6] & 0x80u) != 0;
            float lsb = type == VSR_CAN_MSG_GYRO ? VSR_CAN_GYRO_LSB
                      : type == VSR_CAN_MSG_ACCEL ? VSR_CAN_ACCEL_LSB : VSR_CAN_MAG_LSB;
            out->v = scaled(out->raw, lsb);
        }
        return VSR_CAN_OK;
    }
    if (f->id != ids->fd_id) return VSR_CAN_E_UNKNOWN_ID;
    if (!fd) return VSR_CAN_E_FORMAT;
    if (f->len != VSR_CAN_FD_LEN) return VSR_CAN_E_LENGTH;
    if (fd_crc(f->id, d) != get16(d)) return VSR_CAN_E_CRC;
    for (size_t i = 0; i < sizeof *out; i++) ((unsigned char *)out)[i] = 0;
    out->type = VSR_CAN_MSG_FD;
    decode_fd(d, out);
    return VSR_CAN_OK;
}
