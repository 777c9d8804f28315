/*
** rng: counter-based random numbers for the perturbation (SI 3).
**
** A number is a pure function of (seed, step, grain id, component), so the
** stream needs no state beyond the seed and the step counter (both in the
** checkpoint), and it is the same for any thread count or grain order.
** The mixer is the splitmix64 finaliser applied in a chain.
*/
#include <stdint.h>

#include "dem_internal.h"

static inline uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t dem_rng_step_key(uint64_t seed, uint64_t step) {
  return mix64(mix64(seed) ^ step);
}

uint64_t dem_rng_bits_keyed(uint64_t step_key, uint64_t id, unsigned k) {
  return mix64(step_key ^ ((id << 2) | (k & 3u)));
}

double dem_rng_uniform_keyed(uint64_t step_key, uint64_t id, unsigned k) {
  uint64_t u = dem_rng_bits_keyed(step_key, id, k);
  return (double)(u >> 11) * 0x1.0p-53;
}

double dem_rng_uniform(uint64_t seed, uint64_t step, uint64_t id, unsigned k) {
  return dem_rng_uniform_keyed(dem_rng_step_key(seed, step), id, k);
}
