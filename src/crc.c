/* The two CRCs of the IMU frames (CAN_PROTOCOL.md): AUTOSAR CRC-8H2F for the
 * classic frames, CRC-16/CCITT-FALSE for the FD frame. Bitwise, MSB first:
 * at most 64 bytes per frame, so a table buys little and costs flash. */
#include "versor/can_imu.h"

uint8_t vsr_crc8h2f_update(uint8_t reg, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        reg ^= data[i];
        for (int b = 0; b < 8; b++)
            reg = (uint8_t)((reg & 0x80u) ? ((unsigned)reg << 1) ^ 0x2Fu : ((unsigned)reg << 1));
    }
    return reg;
}

uint8_t vsr_crc8h2f(const uint8_t *data, size_t n)
{
    return (uint8_t)(vsr_crc8h2f_update(0xFFu, data, n) ^ 0xFFu);
}

uint16_t vsr_crc16_ccitt_update(uint16_t reg, const uint8_t *data, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        reg = (uint16_t)(reg ^ ((unsigned)data[i] << 8));
        for (int b = 0; b < 8; b++)
            reg = (uint16_t)((reg & 0x8000u) ? ((unsigned)reg << 1) ^ 0x1021u : ((unsigned)reg << 1));
    }
    return reg;
}

uint16_t vsr_crc16_ccitt(const uint8_t *data, size_t n)
{
    return vsr_crc16_ccitt_update(0xFFFFu, data, n);
}
