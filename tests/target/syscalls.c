/* The few system calls newlib-nano's printf and exit need, over semihosting:
 * stdout/stderr go to the host's console, the heap is the RAM between .bss
 * and the stack, and _exit hands the status to the emulator. On a board,
 * replace _write with a UART driver and _exit with a breakpoint or reset. */
#include <errno.h>
#include <stdint.h>
#include <sys/stat.h>
#include "semihost.h"

#undef errno
extern int errno;

int _write(int fd, const char *buf, int len);
int _read(int fd, char *buf, int len);
int _close(int fd);
int _lseek(int fd, int off, int whence);
int _fstat(int fd, struct stat *st);
int _isatty(int fd);
int _kill(int pid, int sig);
int _getpid(void);
void *_sbrk(intptr_t incr);
void _exit(int status) __attribute__((noreturn));

void semihost_exit(int status)
{
    /* SYS_EXIT_EXTENDED passes the exact code; older hosts only know SYS_EXIT
     * with "success" or "runtime error" (QEMU exits 0 or 1 for those). */
    uintptr_t block[2] = { SH_ADP_STOPPED_APPLICATION_EXIT, (uintptr_t)status };
    semihost_call(SH_SYS_EXIT_EXTENDED, (uintptr_t)block);
    semihost_call(SH_SYS_EXIT, status == 0 ? SH_ADP_STOPPED_APPLICATION_EXIT
                                           : SH_ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {}
}

void _exit(int status) { semihost_exit(status); }

int _write(int fd, const char *buf, int len)
{
    static intptr_t console = -1;      /* the host's ":tt" stream */
    if (fd != 1 && fd != 2) { errno = EBADF; return -1; }
    if (console < 0) {
        static const char tt[] = ":tt";
        uintptr_t args[3] = { (uintptr_t)tt, 4u /* "w" */, sizeof tt - 1u };
        console = (intptr_t)semihost_call(SH_SYS_OPEN, (uintptr_t)args);
        if (console < 0) { errno = EIO; return -1; }
    }
    uintptr_t args[3] = { (uintptr_t)console, (uintptr_t)buf, (uintptr_t)len };
    uintptr_t unwritten = semihost_call(SH_SYS_WRITE, (uintptr_t)args);
    return len - (int)unwritten;
}

void *_sbrk(intptr_t incr)
{
    extern char __heap_start[], __stack_limit[];
    static char *brk = __heap_start;
    if (incr > __stack_limit - brk) { errno = ENOMEM; return (void *)-1; }
    char *old = brk;
    brk += incr;
    return old;
}

int _read(int fd, char *buf, int len) { (void)fd; (void)buf; (void)len; return 0; }
int _close(int fd) { (void)fd; return -1; }
int _lseek(int fd, int off, int whence) { (void)fd; (void)off; (void)whence; return 0; }
int _fstat(int fd, struct stat *st) { (void)fd; st->st_mode = S_IFCHR; return 0; }
int _isatty(int fd) { (void)fd; return 1; }
int _kill(int pid, int sig) { (void)pid; (void)sig; errno = EINVAL; return -1; }
int _getpid(void) { return 1; }
