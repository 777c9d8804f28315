/*
** test_rng: deterministic normal deviates (xorshift64 + Box-Muller) for the
** analysis tests' synthetic data; each test seeds rng_state itself.
*/
#ifndef CR_TEST_RNG_H
#define CR_TEST_RNG_H

#include <math.h>
#include <stdint.h>

static uint64_t rng_state;
static double uniform01(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return ((double)(rng_state >> 11) + 0.5) / 9007199254740992.0;
}
static double normal(void) {
  return sqrt(-2 * log(uniform01())) * cos(2 * M_PI * uniform01());
}

#endif
