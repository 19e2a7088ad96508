/* Cycle counting for benchmarks: a free-running 32-bit counter read in a few
 * instructions, no OS. Take differences (b - a wraps correctly modulo 2^32).
 * What is counted depends on the target (vsr_cycles_source() names it):
 *  - Cortex-M3/M4/M7/M33/M55 (ARMv7-M, ARMv8-M mainline): DWT->CYCCNT, core
 *    clock cycles, after vsr_cycles_init();
 *  - x86-64 / i386: rdtsc, the constant-rate time-stamp counter (reference
 *    cycles, not core cycles when the clock scales);
 *  - AArch64: cntvct_el0, the generic timer (CNTFRQ_EL0 Hz, not core cycles);
 *  - RISC-V: rdcycle (Zicntr `cycle` CSR, core cycles);
 *  - anything else (Cortex-M0/M0+/M23, ARMv7-A, ...): no cycle counter:
 *    vsr_cycles_now() returns 0 and vsr_cycles_init() returns false. */
#ifndef VERSOR_CYCLES_H
#define VERSOR_CYCLES_H
#include "types.h"

#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && \
    !defined(__ARM_ARCH_6M__) && !defined(__ARM_ARCH_8M_BASE__)
#define VSR_CYCLES_DWT 1
/* Cortex-M debug registers (ARMv7-M ARM C1.6, C1.8; ARMv8-M the same). */
#define VSR_DEMCR      (*(volatile uint32_t *)0xE000EDFCu) /* bit 24 TRCENA */
#define VSR_DWT_CTRL   (*(volatile uint32_t *)0xE0001000u) /* bit 0 CYCCNTENA, bit 25 NOCYCCNT */
#define VSR_DWT_CYCCNT (*(volatile uint32_t *)0xE0001004u)
#define VSR_DWT_LAR    (*(volatile uint32_t *)0xE0001FB0u) /* lock access (Cortex-M7) */
#endif

/* Starts the counter where that needs software (DWT: set DEMCR.TRCENA,
 * unlock DWT->LAR with 0xC5ACCE55 for the Cortex-M7, zero CYCCNT, set
 * CTRL.CYCCNTENA) and returns whether it advances. False on targets without a
 * counter, and on emulators that do not model it (QEMU's Cortex-M has no DWT). */
bool vsr_cycles_init(void);

/* "DWT CYCCNT", "rdtsc", "cntvct_el0", "rdcycle" or "none". */
const char *vsr_cycles_source(void);

/* The counter now, low 32 bits. A few instructions; an ordering barrier
 * only as the architecture needs (isb on AArch64). */
VSR_INLINE uint32_t vsr_cycles_now(void)
{
#if defined(VSR_CYCLES_DWT)
    return VSR_DWT_CYCCNT;
#elif defined(__x86_64__) || defined(__i386__)
    uint32_t lo, hi;
    __asm__ volatile("rdtsc" : "=a"(lo), "=d"(hi));
    (void)hi;
    return lo;
#elif defined(__aarch64__)
    uint64_t t;
    __asm__ volatile("isb\n\tmrs %0, cntvct_el0" : "=r"(t) :: "memory");
    return (uint32_t)t;
#elif defined(__riscv)
    unsigned long c;
    __asm__ volatile("rdcycle %0" : "=r"(c));
    return (uint32_t)c;
#else
    return 0u;
#endif
}

#endif
