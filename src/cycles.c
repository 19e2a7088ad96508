/* The cycle counter: start-up and the external copy of vsr_cycles_now. */
#include "versor/cycles.h"

extern inline uint32_t vsr_cycles_now(void);

const char *vsr_cycles_source(void)
{
#if defined(VSR_CYCLES_DWT)
    return "DWT CYCCNT";
#elif defined(__x86_64__) || defined(__i386__)
    return "rdtsc";
#elif defined(__aarch64__)
    return "cntvct_el0";
#elif defined(__riscv)
    return "rdcycle";
#else
    return "none";
#endif
}

#if defined(VSR_CYCLES_DWT) || defined(__x86_64__) || defined(__i386__) || \
    defined(__aarch64__) || defined(__riscv)
/* True when two reads separated by some work differ: the counter runs. */
static bool vsr_cycles_advance(void)
{
    uint32_t t0 = vsr_cycles_now();
    for (volatile uint32_t i = 0u; i < 64u; i++) {}
    return vsr_cycles_now() != t0;
}
#endif

bool vsr_cycles_init(void)
{
#if defined(VSR_CYCLES_DWT)
    VSR_DEMCR |= 1u << 24;                 /* TRCENA: power the DWT and ITM */
    if (VSR_DWT_CTRL & (1u << 25)) return false;  /* NOCYCCNT: no counter fitted */
    VSR_DWT_LAR = 0xC5ACCE55u;             /* unlock (needed on Cortex-M7, ignored elsewhere) */
    VSR_DWT_CYCCNT = 0u;
    VSR_DWT_CTRL |= 1u;                    /* CYCCNTENA */
    return vsr_cycles_advance();
#elif defined(__x86_64__) || defined(__i386__) || defined(__aarch64__) || defined(__riscv)
    return vsr_cycles_advance();
#else
    return false;
#endif
}
