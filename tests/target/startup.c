/* Minimal Cortex-M4F start-up: the vector table, a reset handler that
 * enables the FPU, copies .data from flash, zeroes .bss and calls main, and a
 * fault handler that reports instead of hanging. Symbols come from
 * mps2-an386.ld. Copy this file and the linker script to start a board port. */
#include <stdint.h>
#include <stdlib.h>
#include "semihost.h"

extern uint32_t __data_load[], __data_start[], __data_end[];
extern uint32_t __bss_start[], __bss_end[];
extern uint32_t __stack_top[];

int main(void);
void Reset_Handler(void) __attribute__((noreturn));
void Fault_Handler(void) __attribute__((noreturn));

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)   /* Coprocessor Access Control */
#define SCB_CFSR  (*(volatile uint32_t *)0xE000ED28u)   /* Configurable Fault Status */
#define SCB_CCR   (*(volatile uint32_t *)0xE000ED14u)   /* Configuration and Control */

void Reset_Handler(void)
{
    /* Full access to CP10/CP11 (the FPU) before any floating-point
     * instruction runs; the barriers make it take effect now (ARMv7-M ARM B3.2.20). */
    SCB_CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#ifdef VSR_TRAP_UNALIGNED
    /* ARMv6-M code (a Cortex-M0+ build) on an ARMv7-M core: fault on an
     * unaligned access as the M0+ would (CCR.UNALIGN_TRP). On a core
     * without an FPU the CPACR write above is ignored. */
    SCB_CCR |= 1u << 3;
#endif

    for (uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;)
        *dst++ = *src++;
    for (uint32_t *dst = __bss_start; dst < __bss_end;)
        *dst++ = 0u;

    exit(main());          /* exit() flushes stdio, then _exit() reports the status */
}

/* Any fault (or an unexpected interrupt) ends the run with a message and a
 * failing status, so a crashed test never looks like a pass. */
void Fault_Handler(void)
{
    static const char hex[] = "0123456789abcdef";
    char msg[] = "\nFAULT: exception taken, CFSR=0x????????\n";
    uint32_t cfsr = SCB_CFSR;
    for (int i = 0; i < 8; i++)
        msg[32 + i] = hex[(cfsr >> (28 - 4 * i)) & 0xFu];
    semihost_call(SH_SYS_WRITE0, (uintptr_t)msg);
    semihost_exit(3);
}

/* The vector table: the initial stack pointer, then the 15 system
 * exceptions (entries 7-10 and 13 are reserved). No device IRQs are used. */
struct vector_table {
    uint32_t *initial_sp;
    void (*handler[15])(void);
};

__attribute__((section(".vectors"), used))
static const struct vector_table vectors = {
    __stack_top,
    {
        Reset_Handler,
        Fault_Handler,   /* NMI */
        Fault_Handler,   /* HardFault */
        Fault_Handler,   /* MemManage */
        Fault_Handler,   /* BusFault */
        Fault_Handler,   /* UsageFault */
        0, 0, 0, 0,
        Fault_Handler,   /* SVCall */
        Fault_Handler,   /* DebugMonitor */
        0,
        Fault_Handler,   /* PendSV */
        Fault_Handler,   /* SysTick */
    }
};
