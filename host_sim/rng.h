/* Seeded pseudo-random numbers for the host harness (xoshiro256**, seeded by
 * splitmix64): the same seed gives the same scenario, noise and faults. */
#ifndef VERSOR_HOST_RNG_H
#define VERSOR_HOST_RNG_H

#include <stdint.h>

typedef struct { uint64_t s[4]; int have_spare; double spare; } vsr_rng;

void     vsr_rng_seed(vsr_rng *r, uint64_t seed);
uint64_t vsr_rng_u64(vsr_rng *r);
double   vsr_rng_uniform(vsr_rng *r);            /* [0, 1), 53 bits */
double   vsr_rng_range(vsr_rng *r, double lo, double hi);
uint32_t vsr_rng_below(vsr_rng *r, uint32_t n);  /* uniform integer in [0, n), unbiased */
double   vsr_rng_normal(vsr_rng *r);             /* standard normal (Marsaglia polar) */
int      vsr_rng_bernoulli(vsr_rng *r, double p); /* 1 with probability p */

#endif
