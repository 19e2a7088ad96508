/* versor value types. All are small aggregates of float passed and returned
 * by value: the ARM hard-float ABI keeps them in s-registers.
 *
 * Conventions (README.md "Conventions"):
 *  - q = w + x i + y j + z k, Hamilton product (i j = k), scalar first: the
 *    seed's [q1, q2, q3, q4].
 *  - An attitude q_nb maps body-frame vectors into the navigation frame:
 *    v_n = q_nb v_b q_nb^-1 (seed 3.3, 4.4). Navigation frame NED by default.
 *  - Composition, seed 3.4: q_nc = q_nb (x) q_bc.
 *  - rad, rad/s, seconds. q and -q are the same rotation; functions that
 *    build a rotation from another representation return w >= 0 unless
 *    documented otherwise.
 */
#ifndef VERSOR_TYPES_H
#define VERSOR_TYPES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct { float w, x, y, z; } vsr_quat;        /* w + xi + yj + zk */
typedef struct { float x, y, z; } vsr_vec3;
typedef struct { float m[3][3]; } vsr_mat3;           /* row-major, m[row][col] */
typedef struct { float roll, pitch, yaw; } vsr_euler; /* rad, ZYX: Rz(yaw) Ry(pitch) Rx(roll) */

/* C99 inline: a definition in the header that every translation unit may
 * inline; src/ emits the one external definition (an `extern inline`
 * declaration) so each function also has an address. Needs C99 or later
 * (not gnu89 inline semantics). */
#define VSR_INLINE inline

/* For src/: keep a rarely taken path out of line, so that its register use
 * does not make every call of the common path save s16-s31 (gcc, clang;
 * elsewhere no effect). VSR_COLD also lays it out as unlikely. */
/* VSR_ALWAYS_INLINE: a helper that must be copied into each caller (one
 * copy per branch, so that the branches do not join). */
#if defined(__GNUC__)
#define VSR_NOINLINE __attribute__((noinline))
#define VSR_COLD __attribute__((noinline, cold))
#define VSR_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define VSR_NOINLINE
#define VSR_COLD
#define VSR_ALWAYS_INLINE inline
#endif

/* Hand-ordered FPU code for the Cortex-M with a single-precision FPU and
 * fused multiply-add (FPv4-SP: M4F; FPv5: M7, M33, M55), used by
 * vsr_quat_rotate, vsr_quat_rotate_inv and vsr_quat_to_mat3: the same
 * operation count as gcc 12 -O2 makes of the C, in an order without its
 * stalls (README.md "Compiler flags"). Define VSR_NO_ASM to build the C there
 * too. */
#if defined(__GNUC__) && !defined(VSR_NO_ASM) && defined(__ARM_ARCH_PROFILE) && \
    __ARM_ARCH_PROFILE == 'M' && defined(__ARM_FP) && (__ARM_FP & 4) && defined(__ARM_FEATURE_FMA)
#define VSR_ASM_M_FMA 1
#endif

/* The library's square root: sqrtf (one instruction with -fno-math-errno)
 * where the FPU has one; on an ARM or RISC-V core without a single-precision
 * FPU (Cortex-M0+, M3, RV32IMAC) vsr_sqrtf_soft, correctly rounded as sqrtf,
 * without the errno of newlib's sqrtf wrapper, which pulls newlib's
 * reentrancy state (about 1 KB of .data) into a firmware image. */
float vsr_sqrtf_soft(float x);
#if (defined(__ARM_ARCH_PROFILE) && !(defined(__ARM_FP) && (__ARM_FP & 4))) || \
    (defined(__riscv) && !defined(__riscv_flen))
#define VSR_SQRTF(x) vsr_sqrtf_soft(x)
#else
#define VSR_SQRTF(x) sqrtf(x)
#endif

#endif
