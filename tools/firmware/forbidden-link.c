/* What only the LINK-level check of `make cross` can see: each function
 * below references nothing the object-level scan (nm -u of the object)
 * refuses, or refuses only by name, but the code the linker pulls in for it
 * from libm, libc or libgcc is double or long-double code, the heap, stdio
 * or errno state. `make test-cross` links this object for M0+, M4F and
 * RV32IMF the way `make cross` links the library and fails unless the image
 * is refused with a line naming each call below (where the target pulls
 * anything in for it). Not part of the library. */
#define _POSIX_C_SOURCE 200809L  /* strdup */
#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

long double canary_sinl(long double x);
char *canary_strdup(const char *s);
void canary_assert(int x);
float canary_fmaf(float a, float b, float c);
float canary_u64(uint64_t u);

/* long double: double on Arm (sin, __aeabi_d*), quad on RV32 (__*tf*). */
long double canary_sinl(long double x) { return sinl(x); }
/* strdup -> malloc, and the heap behind it. */
char *canary_strdup(const char *s) { return strdup(s); }
/* assert -> __assert_func -> fiprintf / fprintf: stdio, and errno state. */
void canary_assert(int x) { assert(x > 0); }
/* M0+: newlib's fmaf is written in double (__aeabi_f2d, dmul, dadd, d2f);
 * with an FPU it is one instruction. */
float canary_fmaf(float a, float b, float c) { return fmaf(a, b, c); }
/* M0+: libgcc's __aeabi_ul2f goes through double (__aeabi_ui2d, dmul, ...);
 * RV32IMF: __floatundisf through __floatunsidf, __muldf3, __adddf3. */
float canary_u64(uint64_t u) { return (float)u; }

/* And stacks the image check cannot bound: a variable-length array and
 * recursion, mutual and direct (the stdio pulled in above adds indirect
 * calls). */
float canary_vla(int n);
float canary_vla(int n)
{
    volatile float t[n];
    t[0] = 1.0f;
    return t[n - 1];
}

unsigned canary_recurse(unsigned n);
__attribute__((noipa)) static unsigned canary_down(unsigned n);
unsigned canary_recurse(unsigned n) { return n ? 2u * canary_down(n - 1u) + 1u : 0u; }
__attribute__((noipa)) static unsigned canary_down(unsigned n) { return n ? 3u * canary_recurse(n - 1u) : 1u; }
/* A function that calls itself (two calls: gcc cannot make both a loop). */
unsigned canary_self(unsigned n);
unsigned canary_self(unsigned n) { return n ? canary_self(n - 1u) ^ (canary_self(n >> 1) + 1u) : 1u; }
