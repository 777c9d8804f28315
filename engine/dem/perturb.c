/*
** perturb: the perturbation of SI 3, x += U[-A, A]^3 on mobile grains at a
** kick (dem.h: perturbation_m, _every, _fraction, _interval_s).
**
** At fraction 1 every mobile grain moves (the original mode, the same
** numbers).  Below 1 a kick moves exactly dem_perturbation_grains_per_kick()
** grains: those with the smallest rank keys (u, id), u = the RNG's fourth
** component for (seed, step, id).  The set is a pure function of the seed,
** the step and the mobile grains' ids, like the displacements, so nothing
** is carried from step to step and a resumed run kicks the same grains.
** An exact count rather than a coin per grain: "the share displaced at each
** kick" is then what was asked for, at every kick, and testable exactly.
** A chosen grain's displacement is the one it gets at fraction 1.
*/
#include <stdlib.h>

#include "dem_internal.h"

enum { PICK_COMPONENT = 3 }; /* 0..2 are the displacement's */

int dem_perturb_reserve(dem_sim *sim, cr_error *err) {
  size_t n = sim->s.n ? sim->s.n : 1;
  if (sim->perturb_pick_cap >= n) return 0;
  dem_perturb_pick *p = realloc(sim->perturb_pick, n * sizeof *p);
  if (!p)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory (perturbation)");
  sim->perturb_pick = p;
  sim->perturb_pick_cap = n;
  return 0;
}

static int pick_less(dem_perturb_pick a, dem_perturb_pick b) {
  return a.u < b.u || (a.u == b.u && a.id < b.id);
}

/* Puts the k-th smallest of a[0..n) at a[k] (Hoare partition, middle
** pivot: the keys are hashes, so no input order is adversarial). */
static void select_kth(dem_perturb_pick *a, size_t n, size_t k) {
  long long lo = 0, hi = (long long)n - 1, kk = (long long)k;
  while (lo < hi) {
    dem_perturb_pick piv = a[lo + (hi - lo) / 2];
    long long i = lo, j = hi;
    while (i <= j) {
      while (pick_less(a[i], piv)) i++;
      while (pick_less(piv, a[j])) j--;
      if (i <= j) {
        dem_perturb_pick t = a[i];
        a[i++] = a[j];
        a[j--] = t;
      }
    }
    if (kk <= j) hi = j;
    else if (kk >= i) lo = i;
    else return; /* between j and i: equal to the pivot, in place */
  }
}

void dem_perturb_choose(dem_sim *sim, uint64_t step_key) {
  const dem_state *s = &sim->s;
  size_t m = 0;
  for (size_t i = 0; i < s->n; i++) {
    if (sim->frozen[i]) continue;
    uint64_t id = (uint64_t)s->id[i];
    sim->perturb_pick[m++] =
        (dem_perturb_pick){dem_rng_bits_keyed(step_key, id, PICK_COMPONENT), id};
  }
  size_t k = dem_perturbation_grains_per_kick(&sim->p, m);
  if (k == 0) return; /* no mobile grain to kick */
  select_kth(sim->perturb_pick, m, k - 1);
  sim->perturb_cut = sim->perturb_pick[k - 1];
}

static void displace(dem_sim *sim, size_t i, uint64_t id, uint64_t key) {
  double A = sim->p.perturbation_m;
  double *x = sim->pos4 + 4 * i;
  for (unsigned c = 0; c < 3; c++)
    x[c] += A * (2.0 * dem_rng_uniform_keyed(key, id, c) - 1.0);
}

void dem_perturb_grains(dem_sim *sim, size_t a0, size_t a1, uint64_t key) {
  const dem_state *s = &sim->s;
  int all = sim->p.perturbation_fraction >= 1;
  dem_perturb_pick cut = sim->perturb_cut;
  for (size_t i = a0; i < a1; i++) {
    if (sim->frozen[i]) continue;
    uint64_t id = (uint64_t)s->id[i];
    dem_perturb_pick me = {all ? 0 : dem_rng_bits_keyed(key, id, PICK_COMPONENT),
                           id};
    if (all || !pick_less(cut, me)) displace(sim, i, id, key);
  }
}
