/* vt — versor's tiny test harness. Runs unchanged on the host and on a
 * bare-metal Cortex-M4F (no fork, no files, output through printf only).
 * A check that fails prints file:line and the values; the runner's last line
 * is "N passed, N failed" and its exit status is non-zero on any failure. */
#ifndef VT_H
#define VT_H

#include <stdio.h>
#include <math.h>
#include <float.h>
#include <stdbool.h>

extern unsigned long vt_passed, vt_failed;
extern const char *vt_suite;

/* Records one check; prints only failures (and the suite they belong to). */
bool vt_check(bool ok, const char *file, int line, const char *what);
/* |got - want| <= tol, NaN never passes; prints both values on failure. */
bool vt_near(double got, double want, double tol, const char *file, int line, const char *what);
/* Prints a measured figure in a fixed, greppable form: "measure <suite> <name> <value> <unit>". */
void vt_measure(const char *name, double value, const char *unit);

#define VT_CHECK(cond)             vt_check((cond), __FILE__, __LINE__, #cond)
#define VT_NEAR(got, want, tol)    vt_near((double)(got), (double)(want), (double)(tol), __FILE__, __LINE__, #got " ~ " #want)
/* got <= bound, NaN fails: for measured error bounds. */
#define VT_LE(got, bound)          vt_check((double)(got) <= (double)(bound), __FILE__, __LINE__, #got " <= " #bound) \
                                   ? true : (printf("    %s = %.6g, bound %.6g\n", #got, (double)(got), (double)(bound)), false)

/* Deterministic generator so host and target draw the same inputs (xorshift64*). */
typedef struct { unsigned long long s; } vt_rng;
vt_rng   vt_rng_make(unsigned long long seed);
unsigned long long vt_rng_u64(vt_rng *r);
double   vt_rng_uniform(vt_rng *r, double lo, double hi);
double   vt_rng_normal(vt_rng *r);

#endif
