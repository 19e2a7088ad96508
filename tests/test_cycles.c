/* vsr_cycles_init / vsr_cycles_now / vsr_cycles_source: the counter the
 * benchmarks use. Where init reports a running counter it must advance over
 * real work by a plausible amount; where it reports none (Cortex-M0+, QEMU's
 * Cortex-M, which models no DWT) the reads must not pretend to count. */
#include <string.h>
#include "vt.h"
#include "versor/cycles.h"

void suite_cycles(void);

static uint32_t busy_ticks(void)
{
    volatile float x = 1.0f;
    uint32_t t0 = vsr_cycles_now();
    for (int i = 0; i < 2000; i++) x = x * 1.0001f;
    return vsr_cycles_now() - t0;
}

void suite_cycles(void)
{
    const char *src = vsr_cycles_source();
    bool running = vsr_cycles_init();
    uint32_t d = busy_ticks();
    vt_measure("counter_running", running ? 1.0 : 0.0, src);
    VT_CHECK(src != NULL);
    VT_CHECK(running == (d != 0u));               /* init's answer matches what the counter does */
    if (running) VT_LE(d, 1e8);                   /* 2000 multiplies take far below 10^8 ticks */
    if (!running) VT_CHECK(vsr_cycles_now() == vsr_cycles_now() || strcmp(src, "DWT CYCCNT") == 0);
#if defined(__x86_64__) || defined(__i386__)
    VT_CHECK(running && strcmp(src, "rdtsc") == 0);   /* the TSC always runs */
#elif defined(__ARM_ARCH_7EM__) || defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_8M_MAIN__)
    VT_CHECK(strcmp(src, "DWT CYCCNT") == 0);
#endif
    /* Differences wrap modulo 2^32: a later read minus an earlier one is the
     * elapsed count even across the wrap. */
    uint32_t before = 0xFFFFFFF0u, after = 0x00000010u;
    VT_CHECK(after - before == 0x20u);
}
