/* Shared helpers for the libFuzzer harnesses (host only: clang's libFuzzer,
 * ASan, UBSan). An input is read as a stream: bytes, little-endian words, and
 * floats taken as raw IEEE-754 bit patterns, so that NaNs with any payload,
 * +-Inf, subnormals, +-0 and huge values all occur. Reading past the end
 * yields zeros (the fuzzer learns to grow the input when that matters).
 * A failed check prints what was expected, then aborts: libFuzzer saves the
 * input as a crash artifact and the run fails. */
#ifndef VERSOR_FUZZ_H
#define VERSOR_FUZZ_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const uint8_t *p;
    size_t n, at;
} fz_in;

/* The current input, for the survey mode's reproducer files. */
static const uint8_t *fz_cur_p;
static size_t fz_cur_n;

static inline fz_in fz_make(const uint8_t *p, size_t n)
{
    fz_in in = { p, n, 0 };
    fz_cur_p = p; fz_cur_n = n;
    return in;
}
static inline int fz_left(const fz_in *in) { return in->at < in->n; }

static inline uint8_t fz_u8(fz_in *in) { return in->at < in->n ? in->p[in->at++] : 0; }
static inline uint16_t fz_u16(fz_in *in) { uint16_t a = fz_u8(in); return (uint16_t)(a | (uint16_t)(fz_u8(in) << 8)); }
static inline uint32_t fz_u32(fz_in *in) { uint32_t a = fz_u16(in); return a | ((uint32_t)fz_u16(in) << 16); }
static inline uint64_t fz_u64(fz_in *in) { uint64_t a = fz_u32(in); return a | ((uint64_t)fz_u32(in) << 32); }

static inline float fz_bits_f(uint32_t u) { float f; memcpy(&f, &u, sizeof f); return f; }
static inline uint32_t fz_f_bits(float f) { uint32_t u; memcpy(&u, &f, sizeof u); return u; }
/* A float from four raw bytes: every bit pattern. */
static inline float fz_float(fz_in *in) { return fz_bits_f(fz_u32(in)); }

/* Aborts with a message (the input that caused it is saved by libFuzzer).
 * With FUZZ_CONTINUE=1 in the environment, a survey mode: each failing check
 * (by line) is reported once and the run goes on, to list every distinct
 * finding in one run; each one's input is written to survey-line<N>. */
static inline int fz_survey(int line)
{
    static unsigned char seen[4096];
    static int mode = -1;
    if (mode < 0) mode = getenv("FUZZ_CONTINUE") != NULL;
    if (!mode) return 0;
    if (line >= 0 && line < 4096 && seen[line]) return 2;
    if (line >= 0 && line < 4096) seen[line] = 1;
    char name[64];
    snprintf(name, sizeof name, "survey-line%d", line);   /* a reproducer, in the working directory */
    FILE *f = fopen(name, "wb");
    if (f) { if (fz_cur_n) fwrite(fz_cur_p, 1, fz_cur_n, f); fclose(f); }
    return 1;
}
/* Known findings (docs/fuzz-findings.md): a check that fails for an input
 * inside a reported violation's narrow domain is counted under that finding's
 * name instead of stopping the run, so that the fuzzer keeps hunting for new
 * ones; the counts are printed at exit. Build with -DFZ_STRICT
 * (make fuzz FUZZ_STRICT=1) to stop on them too. */
#define FZ_MAX_KNOWN 16
static unsigned long fz_known_hits[FZ_MAX_KNOWN];
static void fz_known_report(void)
{
    for (int i = 0; i < FZ_MAX_KNOWN; i++)
        if (fz_known_hits[i])
            fprintf(stderr, "known finding F%d: %lu failed checks in its domain (docs/fuzz-findings.md)\n", i, fz_known_hits[i]);
}
static inline int fz_known(int id, int in_domain)
{
#ifdef FZ_STRICT
    (void)id; (void)in_domain; (void)fz_known_report;
    return 0;
#else
    static int registered;
    if (!in_domain || id < 0 || id >= FZ_MAX_KNOWN) return 0;
    if (!registered) { registered = 1; atexit(fz_known_report); }
    fz_known_hits[id]++;
    return 1;
#endif
}

#ifndef FZ_DUMP
#define FZ_DUMP() ((void)0)   /* a harness may define it to print its decoded input */
#endif
#define FZ_FAIL(...) FZ_FAIL_COND("", __VA_ARGS__)
#define FZ_FAIL_COND(cond, ...) do { int fz_m_ = fz_survey(__LINE__); if (fz_m_ == 2) break; FZ_DUMP(); \
                          fprintf(stderr, "\nFUZZ FINDING %s:%d: %s%s\n  ", __FILE__, __LINE__, \
                                  (cond)[0] ? "check failed: " : "", (cond)); \
                          fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); if (!fz_m_) abort(); } while (0)
#define FZ_CHECK(cond, ...) do { if (!(cond)) FZ_FAIL_COND(#cond, __VA_ARGS__); } while (0)
/* FZ_CHECK, except that a failure with `domain` true is counted as known finding F<id>. */
#define FZ_CHECK_KNOWN(id, domain, cond, ...) \
    do { if (!(cond) && !fz_known((id), (domain))) FZ_FAIL_COND(#cond, __VA_ARGS__); } while (0)

#endif
