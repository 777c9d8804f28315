/*
** test_dem_perturb: the SI-3 perturbation.  Free grains (no gravity, no
** contacts, no floor) at rest are displaced every k = 2 steps by
** U[-A, A]^3: no step moves a grain by more than A per axis, odd steps do
** not move them, the displacements have mean 0 and variance A^2/3, frozen
** grains never move, and two runs with the same seed agree while another
** seed differs.
*/
#include <stdlib.h>
#include <string.h>

#include "dem_test.h"

#define N 400
#define A 1e-5

static dem_sim *make(uint64_t seed, cr_error *err) {
  dem_state s;
  if (dem_test_random_gas(&s, N, 0.2, 0.2, 0.05, 2, err)) return NULL;
  for (size_t i = 0; i < s.n; i++)
    if (i % 10 == 0) s.type[i] = DEM_TYPE_FROZEN;
  dem_params p;
  dem_params_default(&p);
  p.gravity_m_s2 = 0;
  p.floor_wall = 0;
  p.perturbation_m = A;
  p.perturbation_every = 2;
  p.seed = seed;
  return dem_sim_create(&p, &s, err);
}

int main(void) {
  cr_error err = {0};
  dem_sim *sim = make(5, &err);
  REQUIRE_OK(sim == NULL, err);
  REQUIRE_OK(dem_sim_run(sim, 0, NULL, NULL, &err), err);
  const dem_state *s = dem_sim_state(sim);
  static double prev[N][3];
  double sum = 0, sum2 = 0, maxd = 0;
  long count = 0;
  for (int step = 1; step <= 40; step++) {
    for (size_t i = 0; i < s->n; i++) {
      size_t k = (size_t)s->id[i] - 1;
      prev[k][0] = dem_state_unwrapped_x(s, i);
      prev[k][1] = dem_state_unwrapped_y(s, i);
      prev[k][2] = s->z[i];
    }
    REQUIRE_OK(dem_sim_run(sim, 1, NULL, NULL, &err), err);
    for (size_t i = 0; i < s->n; i++) {
      size_t k = (size_t)s->id[i] - 1;
      double d[3] = {dem_state_unwrapped_x(s, i) - prev[k][0],
                     dem_state_unwrapped_y(s, i) - prev[k][1],
                     s->z[i] - prev[k][2]};
      for (int c = 0; c < 3; c++) {
        if (s->type[i] == DEM_TYPE_FROZEN || step % 2) {
          CHECK_MSG(d[c] == 0, "grain %lld moved on step %d", s->id[i], step);
          continue;
        }
        maxd = fmax(maxd, fabs(d[c]));
        sum += d[c];
        sum2 += d[c] * d[c];
        count++;
      }
    }
  }
  double mean = sum / count, var = sum2 / count - mean * mean;
  printf("%ld displacements: max %.3e, mean %.3e, var / (A^2/3) = %.4f\n",
         count, maxd, mean, var / (A * A / 3));
  CHECK_MSG(maxd <= A * (1 + 1e-9) && maxd > 0.99 * A, "max displacement %g",
        maxd);
  CHECK_MSG(fabs(mean) < 4 * A / sqrt(3.0 * count), "mean %g", mean);
  CHECK_MSG(fabs(var / (A * A / 3) - 1) < 0.03, "variance off");
  dem_sim *a = make(5, &err), *b = make(6, &err);
  REQUIRE_OK(a == NULL || b == NULL, err);
  REQUIRE_OK(dem_sim_run(a, 40, NULL, NULL, &err), err);
  REQUIRE_OK(dem_sim_run(b, 40, NULL, NULL, &err), err);
  const dem_state *sa = dem_sim_state(a), *sb = dem_sim_state(b);
  CHECK_MSG(memcmp(sa->x, s->x, s->n * sizeof *s->x) == 0 &&
            memcmp(sa->id, s->id, s->n * sizeof *s->id) == 0,
        "same seed, same displacements");
  CHECK_MSG(memcmp(sb->x, s->x, s->n * sizeof *s->x) != 0, "other seed differs");
  dem_sim_destroy(a);
  dem_sim_destroy(b);
  dem_sim_destroy(sim);
  return check_report("test_dem_perturb");
}
