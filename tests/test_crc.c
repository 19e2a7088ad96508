/* CRC-8H2F and CRC-16/CCITT-FALSE (docs/can.md): catalogue check values,
 * incremental use, and agreement with an independent table-free reference
 * written here the other way round (reflected loop over a shifted register). */
#include "vt.h"
#include "versor/can_imu.h"

static const uint8_t check9[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

/* Reference CRC-8 with the polynomial as a 9-bit divisor, one bit at a time
 * through a 16-bit register (long division), independent of src/crc.c. */
static uint8_t ref_crc8(const uint8_t *p, size_t n, unsigned init, unsigned xorout)
{
    unsigned reg = init;
    for (size_t i = 0; i < n; i++)
        for (int b = 7; b >= 0; b--) {
            unsigned in = (p[i] >> b) & 1u, top = (reg >> 7) & 1u;
            reg = (reg << 1) & 0xFFu;
            if (top ^ in) reg ^= 0x2Fu;
        }
    return (uint8_t)(reg ^ xorout);
}

static uint16_t ref_crc16(const uint8_t *p, size_t n, unsigned init)
{
    unsigned reg = init;
    for (size_t i = 0; i < n; i++)
        for (int b = 7; b >= 0; b--) {
            unsigned in = (p[i] >> b) & 1u, top = (reg >> 15) & 1u;
            reg = (reg << 1) & 0xFFFFu;
            if (top ^ in) reg ^= 0x1021u;
        }
    return (uint16_t)reg;
}

static void check_values(void)
{
    VT_CHECK(vsr_crc8h2f(check9, 9) == 0xDF);
    VT_CHECK(vsr_crc16_ccitt(check9, 9) == 0x29B1);
    /* AUTOSAR SWS_CRCLibrary's CRC-8H2F examples. */
    static const uint8_t z4[4] = {0, 0, 0, 0}, a[3] = {0xF2, 0x01, 0x83},
                         b[4] = {0x0F, 0xAA, 0x00, 0x55}, c[4] = {0x00, 0xFF, 0x55, 0x11},
                         d[9] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF},
                         e[3] = {0x92, 0x6B, 0x55}, f[4] = {0xFF, 0xFF, 0xFF, 0xFF};
    VT_CHECK(vsr_crc8h2f(z4, 4) == 0x12);
    VT_CHECK(vsr_crc8h2f(a, 3) == 0xC2);
    VT_CHECK(vsr_crc8h2f(b, 4) == 0xC6);
    VT_CHECK(vsr_crc8h2f(c, 4) == 0x77);
    VT_CHECK(vsr_crc8h2f(d, 9) == 0x11);
    VT_CHECK(vsr_crc8h2f(e, 3) == 0x33);
    VT_CHECK(vsr_crc8h2f(f, 4) == 0x6C);
    /* Empty input: init ^ xorout. */
    VT_CHECK(vsr_crc8h2f(check9, 0) == 0x00);
    VT_CHECK(vsr_crc16_ccitt(check9, 0) == 0xFFFF);
}

static void incremental_and_reference(void)
{
    uint8_t reg8 = 0xFF;
    uint16_t reg16 = 0xFFFF;
    for (size_t i = 0; i < 9; i++) {
        reg8 = vsr_crc8h2f_update(reg8, check9 + i, 1);
        reg16 = vsr_crc16_ccitt_update(reg16, check9 + i, 1);
    }
    uint8_t fin8 = (uint8_t)(reg8 ^ 0xFFu);
    VT_CHECK(fin8 == 0xDF);
    VT_CHECK(reg16 == 0x29B1);

    vt_rng r = vt_rng_make(0xC4C4);
    uint8_t buf[64];
    int bad8 = 0, bad16 = 0, flips_missed = 0;
    for (int t = 0; t < 300; t++) {
        size_t n = (size_t)(vt_rng_u64(&r) % 65);
        for (size_t i = 0; i < n; i++) buf[i] = (uint8_t)vt_rng_u64(&r);
        uint8_t c8 = vsr_crc8h2f(buf, n);
        uint16_t c16 = vsr_crc16_ccitt(buf, n);
        if (c8 != ref_crc8(buf, n, 0xFF, 0xFF)) bad8++;
        if (c16 != ref_crc16(buf, n, 0xFFFFu)) bad16++;
        /* Every single-bit error is detected by both. */
        if (n > 0) {
            size_t bit = (size_t)(vt_rng_u64(&r) % (n * 8));
            buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            if (vsr_crc8h2f(buf, n) == c8 || vsr_crc16_ccitt(buf, n) == c16) flips_missed++;
        }
    }
    VT_CHECK(bad8 == 0);
    VT_CHECK(bad16 == 0);
    VT_CHECK(flips_missed == 0);
}

/* One byte from every register value (CRC-16: every high byte, random low
 * bytes): the byte-at-a-time steps against the bit-at-a-time reference. */
static void every_register(void)
{
    int bad8 = 0, bad16 = 0;
    vt_rng r = vt_rng_make(0xC5C5);
    for (unsigned reg = 0; reg < 256u; reg++)
        for (unsigned b = 0; b < 256u; b++) {
            uint8_t byte = (uint8_t)b;
            if (vsr_crc8h2f_update((uint8_t)reg, &byte, 1) != ref_crc8(&byte, 1, reg, 0)) bad8++;
            unsigned reg16 = (reg << 8) | (unsigned)(vt_rng_u64(&r) & 0xFFu);
            if (vsr_crc16_ccitt_update((uint16_t)reg16, &byte, 1) != ref_crc16(&byte, 1, reg16)) bad16++;
        }
    VT_CHECK(bad8 == 0);
    VT_CHECK(bad16 == 0);
}

void suite_crc(void)
{
    check_values();
    incremental_and_reference();
    every_register();
}
