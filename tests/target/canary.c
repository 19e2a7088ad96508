/* The runner's own failure paths, run by `make test-target` after the suites:
 * linked with the same main.c, vt.c and start-up code, one check that passes
 * and one that fails must end the run with "1 passed, 1 failed" and exit
 * status 1; built with -DCANARY_FAULT, an undefined instruction must reach
 * Fault_Handler and exit 3; with -DCANARY_UNALIGNED (the M0+ build on a
 * Cortex-M3), an unaligned load must too. A runner that exits 0 here would
 * hide failures. */
#include "vt.h"

void suite_canary(void);

void suite_canary(void)
{
    VT_CHECK(1 + 1 == 2);
#ifdef CANARY_FAULT
    __builtin_trap();          /* udf: UsageFault, escalated to HardFault */
#endif
#ifdef CANARY_UNALIGNED        /* the M0+ run: an unaligned word load must fault */
    static unsigned int words[2];
    unsigned char *volatile at = (unsigned char *)words + 1;   /* hidden from gcc: a plain ldr */
    VT_CHECK(*(volatile unsigned int *)(void *)at == 0u);
#endif
    VT_CHECK(1 + 1 == 3);      /* deliberately false */
}
