/* Arm semihosting: the debugger (or QEMU with -semihosting-config
 * enable=on,target=native) services `bkpt 0xAB` with r0 = operation and
 * r1 = argument. Operation numbers from Arm's "Semihosting for AArch32 and
 * AArch64" specification. Without a debugger attached, bkpt faults, so a
 * board build replaces these calls (e.g. _write to a UART). */
#ifndef SEMIHOST_H
#define SEMIHOST_H

#include <stdint.h>

enum {
    SH_SYS_OPEN          = 0x01,
    SH_SYS_WRITE0        = 0x04,
    SH_SYS_WRITE         = 0x05,
    SH_SYS_EXIT          = 0x18,
    SH_SYS_EXIT_EXTENDED = 0x20
};
#define SH_ADP_STOPPED_APPLICATION_EXIT 0x20026u  /* "exit(0)" */
#define SH_ADP_STOPPED_RUNTIME_ERROR    0x20023u  /* a failure without a code */

static inline uintptr_t semihost_call(uintptr_t op, uintptr_t arg)
{
    register uintptr_t r0 __asm__("r0") = op;
    register uintptr_t r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Ends the program with `status` as the emulator's (or debugger's) exit code. */
void semihost_exit(int status) __attribute__((noreturn));

#endif
