/* The versor IMU frames on CAN (docs/can.md, "Wire format"): a portable
 * frame type, the sample type, the encoders and decoders of the classic
 * (IMU_TIME/GYRO/ACCEL/MAG, 8 bytes) and CAN FD (IMU_SAMPLE_FD, 48 bytes)
 * encodings, their CRCs, and the sample assembler that turns a stream of
 * frames into checked samples and counts every kind of reject.
 *
 * Wire conventions: little-endian (Intel) fields, 11-bit identifiers from a
 * configurable base, body-frame vectors (gyro_b, accel_b, dtheta_b, dvel_b,
 * mag_b) in the sensor's body axes. No OS header: a host converts its own
 * frame type (SocketCAN struct can_frame / canfd_frame) to vsr_can_frame.
 * Everything here is bounded: no allocation, no recursion, loops over at most
 * 64 bytes or a fixed number of slots; any byte pattern is a defined input. */
#ifndef VERSOR_CAN_IMU_H
#define VERSOR_CAN_IMU_H

#include "types.h"

/* ---- CRCs (src/crc.c) ------------------------------------------------- */

/* AUTOSAR CRC-8H2F: poly 0x2F, init 0xFF, xorout 0xFF, not reflected.
 * Check value over ASCII "123456789": 0xDF. */
uint8_t  vsr_crc8h2f(const uint8_t *data, size_t n);
/* The same CRC in pieces: reg = 0xFF, reg = update(reg, ...) per piece,
 * result = reg ^ 0xFF. */
uint8_t  vsr_crc8h2f_update(uint8_t reg, const uint8_t *data, size_t n);
/* CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no xorout, not reflected.
 * Check value over ASCII "123456789": 0x29B1. */
uint16_t vsr_crc16_ccitt(const uint8_t *data, size_t n);
/* In pieces: reg = 0xFFFF, reg = update(reg, ...); the result is reg. */
uint16_t vsr_crc16_ccitt_update(uint16_t reg, const uint8_t *data, size_t n);

/* ---- Frames ----------------------------------------------------------- */

#define VSR_CAN_MAX_DLEN   64u
#define VSR_CAN_FLAG_FD    0x01u   /* CAN FD frame (FDF) */
#define VSR_CAN_FLAG_ERR   0x02u   /* error frame reported by the controller */
#define VSR_CAN_FLAG_RTR   0x04u   /* remote transmission request */
#define VSR_CAN_FLAG_EFF   0x08u   /* 29-bit extended identifier */
#define VSR_CAN_FLAG_BRS   0x10u   /* FD bit-rate switch (informational) */

/* One CAN or CAN FD frame as the library sees it. id: the bare identifier
 * (11 or 29 bits, no flag bits); len: payload length in bytes (any value is
 * accepted as input; only data[0 .. min(len, 64) - 1] is ever read). */
typedef struct {
    uint32_t id;
    uint8_t  len;
    uint8_t  flags;                    /* VSR_CAN_FLAG_* */
    uint8_t  data[VSR_CAN_MAX_DLEN];
} vsr_can_frame;

/* Identifiers. Defaults 0x080 (classic base: TIME, GYRO, ACCEL, MAG at base+0..3)
 * and 0x0C0 (IMU_SAMPLE_FD). */
#define VSR_CAN_CLASSIC_BASE_DEFAULT 0x080u
#define VSR_CAN_FD_ID_DEFAULT        0x0C0u
typedef struct {
    uint16_t classic_base;  /* 11-bit, <= 0x7FC */
    uint16_t fd_id;         /* 11-bit, outside classic_base .. classic_base+3 */
} vsr_can_ids;

/* The default identifiers {0x080, 0x0C0}. */
vsr_can_ids vsr_can_ids_default(void);
/* True when both identifiers are 11-bit and the FD one does not collide with
 * the classic block. */
bool vsr_can_ids_ok(const vsr_can_ids *ids);

/* Which message a frame carries. */
typedef enum {
    VSR_CAN_MSG_TIME  = 0,   /* classic base+0: u32 time_us, u16 seq, counter, flags */
    VSR_CAN_MSG_GYRO  = 1,   /* classic base+1: 3 x int16 rad/s */
    VSR_CAN_MSG_ACCEL = 2,   /* classic base+2: 3 x int16 m/s^2 */
    VSR_CAN_MSG_MAG   = 3,   /* classic base+3: 3 x int16 uT (lower rate) */
    VSR_CAN_MSG_FD    = 4    /* fd_id: the whole sample in 48 bytes */
} vsr_can_msg_type;

/* Classic payloads are 8 bytes, the FD sample 48. */
#define VSR_CAN_CLASSIC_LEN 8u
#define VSR_CAN_FD_LEN      48u
/* A classic sample is 3 frames, 4 when the MAG frame is latched with it. */
#define VSR_CAN_CLASSIC_MAX_FRAMES 4u
/* The classic 4-bit counter runs 0..14 (15 values); 15 is malformed. The FD
 * counter is a u8 (0..255, all valid). */
#define VSR_CAN_COUNTER_MOD   15u
#define VSR_CAN_FD_COUNTER_MOD 256u

/* ---- Scaling (LSB values; decode: value = raw * LSB) ------------------ */

/* Classic gyro: (2000 deg/s) / 32767 in rad/s (2000 deg = 34.90658504 rad). */
#define VSR_CAN_GYRO_LSB   (34.90658504f / 32767.0f)
/* Classic accel: (16 g) / 32767, g = 9.80665 m/s^2 (16 g = 156.9064 m/s^2). */
#define VSR_CAN_ACCEL_LSB  (156.9064f / 32767.0f)
/* Magnetic field, classic and FD: 0.01 uT. */
#define VSR_CAN_MAG_LSB    0.01f
/* FD delta-angle 1e-9 rad (int32: +-2.147 rad per sample). */
#define VSR_CAN_DTHETA_LSB 1e-9f
/* FD delta-velocity 1e-7 m/s (int32: +-214.7 m/s per sample). */
#define VSR_CAN_DVEL_LSB   1e-7f
/* FD temperature 0.01 degC. */
#define VSR_CAN_TEMP_LSB   0.01f
/* FD mag value meaning "no magnetometer reading in this sample". */
#define VSR_CAN_FD_MAG_NONE (-32768)

/* ---- The sample ------------------------------------------------------- */

/* Sample flags: the classic TIME frame carries 4 bits (byte 6 bits 4-7),
 * the FD frame the same 4 bits in byte 3 bits 0-3. */
#define VSR_IMU_F_MAG      0x01u  /* a magnetometer reading is latched with this sample */
#define VSR_IMU_F_FAULT    0x02u  /* the sensor reports a fault: do not integrate */
#define VSR_IMU_F_RESERVED 0x0Cu  /* sent as given, carried through on decode */
#define VSR_IMU_F_MASK     0x0Fu

/* Validity bits (classic: bit 7 of byte 7 of GYRO/ACCEL/MAG; FD: byte 3 bits 4-5). */
#define VSR_IMU_VALID_GYRO  0x01u  /* gyro_b (RATE) or dtheta_b (DELTA) */
#define VSR_IMU_VALID_ACCEL 0x02u  /* accel_b (RATE) or dvel_b (DELTA) */
#define VSR_IMU_VALID_MAG   0x04u
#define VSR_IMU_VALID_ALL   0x07u

/* Clip (saturation) bits, per axis: gyro/dtheta x,y,z = bits 0-2, accel/dvel
 * bits 3-5, mag bits 6-8. The classic frames carry them per axis; the FD frame
 * carries one bit per vector (byte 3 bit 6 dtheta, bit 7 dvel), decoded as
 * all three axes of that vector. */
#define VSR_IMU_CLIP_GYRO   0x007u
#define VSR_IMU_CLIP_ACCEL  0x038u
#define VSR_IMU_CLIP_MAG    0x1C0u

typedef enum {
    VSR_IMU_RATE  = 0,   /* classic: rate gyro + accelerometer (gyro_b, accel_b) */
    VSR_IMU_DELTA = 1    /* CAN FD: integrated increments (dtheta_b, dvel_b) */
} vsr_imu_kind;

/* One IMU sample, as the simulator encodes it and the assembler delivers it.
 * Vectors are in the sensor body frame b. */
typedef struct {
    uint64_t time_us;    /* sensor time of the sample's end, us. Classic: the
                            u32 wire value (wraps every 2^32 us = 71.6 min) */
    uint32_t seq;        /* sample sequence number; classic: u16 on the wire */
    uint8_t  counter;    /* frame-group counter: classic 0..14, FD 0..255 */
    uint8_t  flags;      /* VSR_IMU_F_* */
    uint8_t  valid;      /* VSR_IMU_VALID_* */
    uint8_t  kind;       /* vsr_imu_kind */
    uint16_t clip;       /* VSR_IMU_CLIP_* */
    bool     has_mag;    /* mag_b holds a reading */
    bool     has_temp;   /* temp_c holds a reading (FD only) */
    vsr_vec3 gyro_b;     /* RATE: angular rate of b relative to inertial, rad/s */
    vsr_vec3 accel_b;    /* RATE: specific force, m/s^2 */
    vsr_vec3 dtheta_b;   /* DELTA: angle increment over the sample interval, rad */
    vsr_vec3 dvel_b;     /* DELTA: velocity increment, m/s */
    vsr_vec3 mag_b;      /* magnetic field, uT */
    float    temp_c;     /* DELTA: temperature, degC */
} vsr_imu_sample;

/* A zero sample of the given kind, every validity bit set, no mag/temp. */
vsr_imu_sample vsr_imu_sample_default(vsr_imu_kind kind);
/* The same, written over *s field by field (padding bytes untouched). */
void vsr_imu_sample_reset(vsr_imu_sample *s, vsr_imu_kind kind);

/* ---- Encoders --------------------------------------------------------- */

/* Quantisation (both encodings): raw = round(value * (1/LSB)), the
 * reciprocal a float constant (so a value within 1e-7 of a half-way point
 * may round to the other neighbour than round(value / LSB)), saturating at
 * +-32767 (int16) or +-2147483647 (int32), never -32768 (the FD "no mag"
 * marker). A saturated axis sets its clip bit (added to s->clip). A NaN axis
 * encodes as 0 and clears the valid bit of its vector; +-Inf saturates with the
 * clip bit set. The wire valid bit is s->valid's bit AND "no NaN".
 * Clip bits already set in s->clip are sent as given. */

/* One classic sample -> frames TIME, GYRO, ACCEL (+ MAG when s->has_mag, which
 * also sets VSR_IMU_F_MAG in TIME; s->flags' own F_MAG bit is ignored, as in FD), in that order (identifier order, as CAN
 * arbitration sends them). The wire keeps counter % 15, seq & 0xFFFF,
 * time_us & 0xFFFFFFFF, flags & 0x0F. Returns the number of frames (3 or 4);
 * out must hold VSR_CAN_CLASSIC_MAX_FRAMES. */
size_t vsr_can_encode_classic(const vsr_can_ids *ids, const vsr_imu_sample *s, vsr_can_frame *out);
/* One FD sample -> one 48-byte IMU_SAMPLE_FD frame (VSR_CAN_FLAG_FD | BRS).
 * Uses dtheta_b, dvel_b, mag_b (when has_mag), temp_c (when has_temp; "no
 * reading", 0x8000, otherwise or for a NaN), counter & 0xFF, the u32 seq and
 * the u64 time. The FD frame has no mag
 * valid or clip bit: a mag with a NaN axis, or with VSR_IMU_VALID_MAG clear,
 * is sent as "no mag" (0x8000), and a saturated mag axis is sent at +-32767
 * without a clip bit. */
void   vsr_can_encode_fd(const vsr_can_ids *ids, const vsr_imu_sample *s, vsr_can_frame *out);
/* Recomputes the CRC of a classic (8-byte) or FD (48-byte) frame in place,
 * after a deliberate edit (fault injection, tests). Other lengths: unchanged. */
void   vsr_can_seal(vsr_can_frame *f);
/* The counter after c: (c + 1) % 15 for classic, (c + 1) % 256 for FD. */
uint8_t vsr_can_counter_next(vsr_imu_kind kind, uint8_t c);

/* ---- Decoder ---------------------------------------------------------- */

/* What happened to a frame. Decoder checks run in this order and the first
 * failing one is reported. */
typedef enum {
    VSR_CAN_OK = 0,          /* decoded (assembler: accepted) */
    VSR_CAN_E_ERRFRAME,      /* error frame (VSR_CAN_FLAG_ERR) */
    VSR_CAN_E_RTR,           /* remote request */
    VSR_CAN_E_UNKNOWN_ID,    /* extended id, or an id that is not one of ours */
    VSR_CAN_E_FORMAT,        /* FD flag does not match the message (an FD frame on a
                                classic id, a classic frame on the FD id), or, at the
                                assembler, a frame of the other encoding */
    VSR_CAN_E_LENGTH,        /* len != 8 (classic) / != 48 (FD) */
    VSR_CAN_E_CRC,           /* CRC mismatch */
    VSR_CAN_E_COUNTER,       /* classic counter 15 (malformed) */
    VSR_CAN_E_DUPLICATE      /* assembler: repeats a frame already received for the
                                counter (repeated counter) */
} vsr_can_result;

/* A decoded frame. Which fields mean something depends on type: a classic
 * frame (TIME/GYRO/ACCEL/MAG) writes every field except fd, setting those
 * its type does not carry to zero; an FD frame writes type, counter and fd
 * and zeroes the rest. */
typedef struct {
    uint8_t  type;        /* vsr_can_msg_type */
    uint8_t  counter;
    uint8_t  flags;       /* TIME: sample flags (VSR_IMU_F_*) */
    uint8_t  clip;        /* GYRO/ACCEL/MAG: clip x,y,z in bits 0-2 */
    bool     valid;       /* GYRO/ACCEL/MAG: the valid bit */
    uint16_t seq;         /* TIME */
    uint32_t time_us;     /* TIME */
    int16_t  raw[3];      /* GYRO/ACCEL/MAG: the wire integers */
    vsr_vec3 v;           /* GYRO rad/s, ACCEL m/s^2, MAG uT (raw * LSB) */
    vsr_imu_sample fd;    /* FD: the whole sample (kind VSR_IMU_DELTA) */
} vsr_can_msg;

/* Decodes one frame of either encoding (whichever the node is configured
 * for: the assembler enforces that). Never reads beyond data[63]; *out is
 * written only on VSR_CAN_OK. */
vsr_can_result vsr_can_decode(const vsr_can_ids *ids, const vsr_can_frame *f, vsr_can_msg *out);
/* A short fixed name for a result ("ok", "crc", ...), for logs. */
const char *vsr_can_result_name(vsr_can_result r);

/* ---- The sample assembler (src/can_assembler.c) ------------------------ */

#define VSR_CAN_ASM_SLOTS  4u   /* partial classic samples kept at once */
#define VSR_CAN_ASM_QUEUE  4u   /* completed samples waiting for vsr_can_asm_pop */
#define VSR_CAN_ASM_RECENT 16u  /* emitted samples remembered (one per counter mod 16) to spot
                                   duplicates / late MAG within timeout_us: FD copies by seq;
                                   classic GYRO/ACCEL/MAG copies (no seq) among the last 11,
                                   which no later sample's counter can match */

typedef struct {
    vsr_imu_kind kind;       /* which encoding this node listens to: VSR_IMU_RATE
                                (classic) or VSR_IMU_DELTA (FD) */
    vsr_can_ids  ids;
    uint32_t timeout_us;     /* a partial sample older than this (rx time) is given
                                up as incomplete; also how long an emitted counter
                                stays "recent" for duplicate detection. Default
                                10000; keep it below 13 sample periods */
    uint8_t  max_hold;       /* completed samples held back waiting for an earlier
                                partial one before that one is given up. Default 1 */
} vsr_can_asm_config;

/* Default: classic, default ids, timeout 10 ms, max_hold 1. */
vsr_can_asm_config vsr_can_asm_config_default(vsr_imu_kind kind);

/* Frame counters. Every pushed frame ends in exactly one of: frames_used,
 * one reject class, incomplete_frames, or (for now) frames_pending, so
 *   frames_rx == frames_used + vsr_can_asm_rejected(s) + frames_pending.
 * They are u32 totals and wrap at 2^32 (49.7 days of frames at 1 kHz,
 * 16.6 days of classic samples' three frames), the identity then holding
 * mod 2^32: widen them by differences if a longer total matters. */
typedef struct {
    uint32_t frames_rx;          /* every frame pushed */
    uint32_t frames_used;        /* frames of samples that were completed and emitted,
                                    plus MAG frames accepted after their sample */
    uint32_t frames_pending;     /* frames now waiting in partial samples (a gauge) */
    uint32_t err_frames;         /* error frames */
    uint32_t rtr_frames;         /* remote requests */
    uint32_t unknown_id;         /* other traffic: ids that are not ours, extended ids */
    uint32_t wrong_format;       /* our ids with the wrong FD flag, or frames of the
                                    other encoding (e.g. FD frames at a classic node) */
    uint32_t bad_len;            /* wrong length */
    uint32_t bad_crc;            /* CRC mismatch */
    uint32_t bad_counter;        /* classic counter 15 */
    uint32_t duplicates;         /* a frame type repeated for one counter (repeated counter) */
    uint32_t incomplete_frames;  /* frames of samples given up (never completed), and stale
                                    copies dropped after they were taken (docs/can.md) */
    uint32_t incomplete_samples; /* samples given up */
    uint32_t samples_ok;         /* samples completed and emitted */
    uint32_t counter_jumps;      /* emitted sample's counter is not the previous + 1 */
    uint32_t counter_skipped;    /* counter values skipped by those jumps (mod 15 / 256:
                                    a hint; the node counts lost samples from seq/time) */
    uint32_t mag_late;           /* MAG frames accepted after their sample was emitted */
    uint32_t queue_overruns;     /* completed samples dropped because nobody popped them */
} vsr_can_asm_stats;

/* Sum of the reject classes (err, rtr, unknown id, wrong format, length, CRC,
 * counter, duplicates, incomplete frames). */
uint32_t vsr_can_asm_rejected(const vsr_can_asm_stats *st);

/* A magnetometer reading that arrived after its sample was emitted. */
typedef struct {
    vsr_vec3 mag_b;      /* uT */
    uint32_t seq;        /* seq of the sample it was latched with (wire u16 for classic) */
    uint8_t  counter;
    uint16_t clip;       /* VSR_IMU_CLIP_MAG bits */
    bool     valid;
} vsr_can_mag;

/* Partial sample slot (fields are not part of the contract). */
typedef struct {
    vsr_imu_sample s;
    uint64_t first_rx_us;
    uint64_t done_rx_us; /* rx time of the frame that completed it */
    uint8_t  mask;       /* bit per vsr_can_msg_type received */
    uint8_t  nframes;
    uint8_t  used;
} vsr_can_slot;

/* The assembler: caller-allocated, fixed size (fields are not part of the contract). */
typedef struct {
    vsr_can_asm_config cfg;
    vsr_can_asm_stats  st;
    vsr_can_slot slot[VSR_CAN_ASM_SLOTS];
    vsr_imu_sample queue[VSR_CAN_ASM_QUEUE];
    uint64_t queue_rx_us[VSR_CAN_ASM_QUEUE];   /* ... and the rx time that completed each */
    uint8_t  q_head, q_count;
    struct { uint64_t rx_us; uint32_t seq, order; uint8_t counter, mask, used; } recent[VSR_CAN_ASM_RECENT];
    uint8_t  ref_counter;    /* counter of the last emitted sample (or the key origin) */
    bool     have_ref;
    bool     have_emitted;
    bool     mag_fresh;
    vsr_can_mag mag;
    uint64_t last_rx_us;
} vsr_can_asm;

/* Initialises a with cfg (NULL: classic defaults). Returns false, and
 * initialises with the defaults, when cfg is invalid (bad ids, kind). */
bool vsr_can_asm_init(vsr_can_asm *a, const vsr_can_asm_config *cfg);
/* Feeds one frame received at host time rx_time_us (any monotonic us clock;
 * a clock going backwards is tolerated). Returns the frame's fate: VSR_CAN_OK
 * when accepted (the sample may or may not be complete: see vsr_can_asm_ready),
 * otherwise the reject class that was counted. Frames of one sample may
 * interleave with any other traffic and with frames of the next samples.
 * Completed samples are released in counter order. */
vsr_can_result vsr_can_asm_push(vsr_can_asm *a, const vsr_can_frame *f, uint64_t rx_time_us);
/* Gives up partial samples older than the timeout at host time now_us
 * (call it when no frame arrived for a while). Returns the samples now ready. */
size_t vsr_can_asm_poll(vsr_can_asm *a, uint64_t now_us);
/* Number of completed samples waiting. */
size_t vsr_can_asm_ready(const vsr_can_asm *a);
/* Takes the oldest completed sample (out NULL: drops it); false when none. */
bool vsr_can_asm_pop(vsr_can_asm *a, vsr_imu_sample *out);
/* The oldest completed sample in place, NULL when none: valid until the next
 * call that changes a (the node reads it there instead of copying it out). */
const vsr_imu_sample *vsr_can_asm_peek(const vsr_can_asm *a);
/* The rx time (vsr_can_asm_push's rx_time_us) of the frame that completed
 * the oldest completed sample, 0 when none: for classic frames the last of
 * its TIME, GYRO and ACCEL frames, even when the sample then waited behind
 * an older incomplete one until a later push or poll released it. */
uint64_t vsr_can_asm_peek_rx_us(const vsr_can_asm *a);
/* Takes the latest late MAG reading (see vsr_can_mag); false when none is new. */
bool vsr_can_asm_pop_mag(vsr_can_asm *a, vsr_can_mag *out);
/* The counters. */
const vsr_can_asm_stats *vsr_can_asm_stats_get(const vsr_can_asm *a);

#endif
