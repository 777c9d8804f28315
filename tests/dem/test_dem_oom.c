/*
** test_dem_oom: a run whose neighbour rebuild runs out of memory fails with
** CR_ENOMEM and leaves a simulation that is safe to query and to run again.
**
** The test is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,
** so every allocation of the engine passes through the wrappers below;
** when armed, the k-th allocation from then on fails.  For k = 1, 2, ...
** a few steps run with the k-th allocation failing, until a run succeeds
** with the failure not reached; the skin is so thin that every step or two
** rebuilds, so the failures hit rebuilds inside a run's steps.
** After each failure: the energy and contact queries (which read the
** neighbour list) must not read a half-built list (ASan would see it), the
** next run must succeed, and its list must hold every touching pair that
** brute force finds.
*/
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "dem_test.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);

static long fail_countdown; /* 0: off; the allocation that makes it 0 fails */

static int should_fail(void) {
  long left = __atomic_load_n(&fail_countdown, __ATOMIC_SEQ_CST);
  return left > 0 && __atomic_sub_fetch(&fail_countdown, 1, __ATOMIC_SEQ_CST) == 0;
}

void *__wrap_malloc(size_t n) { return should_fail() ? NULL : __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t size) {
  return should_fail() ? NULL : __real_calloc(n, size);
}
void *__wrap_realloc(void *p, size_t n) {
  return should_fail() ? NULL : __real_realloc(p, n);
}

#define N 120

/* Touching pairs by brute force over the 9 periodic images. */
static size_t touching_pairs(const dem_state *s) {
  double lx = s->hi[0] - s->lo[0], ly = s->hi[1] - s->lo[1];
  size_t count = 0;
  for (size_t i = 0; i < s->n; i++)
    for (size_t j = i + 1; j < s->n; j++) {
      if (s->type[i] == DEM_TYPE_FROZEN && s->type[j] == DEM_TYPE_FROZEN)
        continue;
      for (int sx = -1; sx <= 1; sx++)
        for (int sy = -1; sy <= 1; sy++) {
          double dx = s->x[i] - (s->x[j] + sx * lx);
          double dy = s->y[i] - (s->y[j] + sy * ly), dz = s->z[i] - s->z[j];
          double rs = s->radius[i] + s->radius[j];
          count += dx * dx + dy * dy + dz * dz < rs * rs;
        }
    }
  return count;
}

static dem_sim *make(int threads, cr_error *err) {
  dem_state s;
  if (dem_test_random_gas(&s, N, 0.021, 0.0135, 0.05, 3, err)) return NULL;
  for (size_t i = 0; i < s.n; i++) {
    s.radius[i] *= 1.08; /* overlaps: contacts with history everywhere */
    s.vx[i] = 0.1 * (double)((int)(i % 7) - 3);
  }
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = 5e5;
  p.gravity_m_s2 = 0;
  p.floor_wall = 0;
  p.sort_every = 1; /* every rebuild sorts: the longest path */
  p.skin_m = 2e-6;  /* grains outrun skin/2 in a step or two: the rebuilds
                    ** happen inside the run's steps, not in its setup */
  p.threads = threads;
  return dem_sim_create(&p, &s, err);
}

static void fail_each_allocation(int threads) {
  cr_error err = {0};
  dem_sim *sim = make(threads, &err);
  CHECK_MSG(sim != NULL, "create: %s", err.message);
  if (!sim) return;
  CHECK_MSG(dem_sim_run(sim, 20, NULL, NULL, &err) == 0, "%s", err.message);
  int failures = 0, done = 0;
  for (long k = 1; k < 10000 && !done; k++) {
    cr_error e = {0};
    fail_countdown = k;
    int rc = dem_sim_run(sim, 5, NULL, NULL, &e);
    done = fail_countdown > 0; /* the k-th allocation was never reached */
    fail_countdown = 0;
    if (done) {
      CHECK_MSG(rc == 0, "run without a failed allocation: %s", e.message);
      break;
    }
    if (rc == 0) continue; /* an allocation whose failure is tolerated */
    failures++;
    CHECK_MSG(e.code == CR_ENOMEM, "allocation %ld: code %d (%s)", k, e.code,
          e.message);
    dem_energy en;
    dem_sim_energy(sim, &en); /* must not read the failed list */
    size_t c = dem_sim_contacts(sim, NULL);
    CHECK_MSG(c == 0, "allocation %ld: %zu contacts read from a failed list", k,
          c);
    CHECK_MSG(dem_sim_run(sim, 5, NULL, NULL, &e) == 0, "run after failure %ld: %s",
          k, e.message);
    size_t want = touching_pairs(dem_sim_state(sim));
    c = dem_sim_contacts(sim, NULL);
    CHECK_MSG(c == want, "after failure %ld: %zu contacts listed, %zu touching", k,
          c, want);
  }
  printf("%d thread(s): %d failed allocations handled\n", threads, failures);
  CHECK_MSG(done, "the rebuild never ran without failing");
  CHECK_MSG(failures > 5, "only %d allocations failed", failures);
  dem_sim_destroy(sim);
}

int main(void) {
  fail_each_allocation(1);
  fail_each_allocation(2);
  return check_report("test_dem_oom");
}
