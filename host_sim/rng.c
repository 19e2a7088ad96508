/* xoshiro256** (Blackman & Vigna) with splitmix64 seeding; Marsaglia's polar
 * method for normals. */
#include <math.h>
#include "rng.h"

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void vsr_rng_seed(vsr_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
    r->have_spare = 0;
    r->spare = 0.0;
}

static inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t vsr_rng_u64(vsr_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double vsr_rng_uniform(vsr_rng *r) { return (double)(vsr_rng_u64(r) >> 11) * 0x1p-53; }

double vsr_rng_range(vsr_rng *r, double lo, double hi) { return lo + (hi - lo) * vsr_rng_uniform(r); }

uint32_t vsr_rng_below(vsr_rng *r, uint32_t n)
{
    if (n <= 1) return 0;
    uint64_t lim = UINT64_MAX - (UINT64_MAX % n);
    uint64_t x;
    do x = vsr_rng_u64(r); while (x >= lim);
    return (uint32_t)(x % n);
}

double vsr_rng_normal(vsr_rng *r)
{
    if (r->have_spare) { r->have_spare = 0; return r->spare; }
    double u, v, s;
    do {
        u = 2.0 * vsr_rng_uniform(r) - 1.0;
        v = 2.0 * vsr_rng_uniform(r) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    double m = sqrt(-2.0 * log(s) / s);
    r->spare = v * m;
    r->have_spare = 1;
    return u * m;
}

int vsr_rng_bernoulli(vsr_rng *r, double p)
{
    if (p <= 0.0) return 0;
    if (p >= 1.0) return 1;
    return vsr_rng_uniform(r) < p;
}
