/* The two CRCs of the IMU frames (CAN_PROTOCOL.md): AUTOSAR CRC-8H2F for the
 * classic frames, CRC-16/CCITT-FALSE for the FD frame, MSB first. A byte at
 * a time: bitwise, the two were most of the node's cost per sample (make
 * bench, node_*_sample); the CRC-8 takes a nibble per lookup in a 16-byte
 * table, the CRC-16 needs no table at all. */
#include "versor/can_imu.h"

/* Four MSB-first steps of polynomial 0x2F from the register i << 4. */
static const uint8_t crc8h2f_nibble[16] = {
    0x00, 0x2F, 0x5E, 0x71, 0xBC, 0x93, 0xE2, 0xCD,
    0x57, 0x78, 0x09, 0x26, 0xEB, 0xC4, 0xB5, 0x9A
};

uint8_t vsr_crc8h2f_update(uint8_t reg, const uint8_t *data, size_t n)
{
    unsigned r = reg;
    for (size_t i = 0; i < n; i++) {
        r ^= data[i];
        /* the high nibble's four steps are the table's; the low nibble only
         * shifts up (its bits reach the top after the fourth step) */
        r = ((r << 4) & 0xFFu) ^ crc8h2f_nibble[r >> 4];
        r = ((r << 4) & 0xFFu) ^ crc8h2f_nibble[r >> 4];
    }
    return (uint8_t)r;
}

uint8_t vsr_crc8h2f(const uint8_t *data, size_t n)
{
    return (uint8_t)(vsr_crc8h2f_update(0xFFu, data, n) ^ 0xFFu);
}

/* Polynomial x^16 + x^12 + x^5 + 1: eight steps on the byte x entering the
 * top of the register fold into reg << 8 ^ x' << 12 ^ x' << 5 ^ x' with
 * x' = x ^ (x >> 4) (the feedback of the top four bits lands back inside the
 * byte once, through the x^12 term). */
uint16_t vsr_crc16_ccitt_update(uint16_t reg, const uint8_t *data, size_t n)
{
    unsigned r = reg;
    for (size_t i = 0; i < n; i++) {
        unsigned x = ((r >> 8) ^ data[i]) & 0xFFu;
        x ^= x >> 4;
        r = ((r << 8) ^ (x << 12) ^ (x << 5) ^ x) & 0xFFFFu;
    }
    return (uint16_t)r;
}

uint16_t vsr_crc16_ccitt(const uint8_t *data, size_t n)
{
    return vsr_crc16_ccitt_update(0xFFFFu, data, n);
}
