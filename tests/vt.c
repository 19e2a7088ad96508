#include "vt.h"

unsigned long vt_passed, vt_failed;
const char *vt_suite = "?";

bool vt_check(bool ok, const char *file, int line, const char *what)
{
    if (ok) { vt_passed++; return true; }
    vt_failed++;
    printf("FAIL [%s] %s:%d: %s\n", vt_suite, file, line, what);
    return false;
}

bool vt_near(double got, double want, double tol, const char *file, int line, const char *what)
{
    bool ok = fabs(got - want) <= tol;   /* NaN compares false: fails */
    if (!vt_check(ok, file, line, what))
        printf("    got %.9g, want %.9g, tol %.3g\n", got, want, tol);
    return ok;
}

void vt_measure(const char *name, double value, const char *unit)
{
    printf("measure %s %s %.6g %s\n", vt_suite, name, value, unit);
}

vt_rng vt_rng_make(unsigned long long seed)
{
    vt_rng r; r.s = seed ? seed : 0x9E3779B97F4A7C15ull; return r;
}

unsigned long long vt_rng_u64(vt_rng *r)
{
    r->s ^= r->s >> 12; r->s ^= r->s << 25; r->s ^= r->s >> 27;
    return r->s * 2685821657736338717ull;
}

double vt_rng_uniform(vt_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(vt_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0));
}

double vt_rng_normal(vt_rng *r)   /* Box-Muller, one of the pair */
{
    double u1 = vt_rng_uniform(r, 1e-300, 1.0), u2 = vt_rng_uniform(r, 0.0, 1.0);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
