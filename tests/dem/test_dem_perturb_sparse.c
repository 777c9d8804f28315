/*
** test_dem_perturb_sparse: sparse, timed kicks (perturbation_fraction,
** perturbation_interval_s; issue 13 item 2).  Free grains at rest (no
** gravity, no floor, no contacts), a tenth of them frozen, so that only a
** kick moves anything and a grain's move is exactly its kick:
**   - fraction 1 moves every mobile grain at every kick by exactly
**     A (2 U(seed, step, id, c) - 1), the formula of the original mode;
**   - interval 3.4 dt gives a kick every round(3.4) = 3 steps and none in
**     between; each kick moves exactly max(1, round(f N_mobile)) grains
**     (f = 0.25, 0.123 and 0.001), a different set each kick, each chosen
**     grain by the very move it gets at fraction 1;
**   - the chosen grains do not depend on the thread count (1 and 3);
**   - fraction 0 or 1.5, or an interval below dt, are refused with the
**     field named.
*/
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h" /* dem_rng_uniform: the original kick */
#include "dem_test.h"

#define N 400
#define A 1e-5
#define SEED 11
#define KICK_EVERY 3
#define STEPS 30

static dem_sim *make(double fraction, double interval_dt, int threads,
                     cr_error *err) {
  dem_state s;
  if (dem_test_random_gas(&s, N, 0.2, 0.2, 0.05, 2, err)) return NULL;
  for (size_t i = 0; i < s.n; i++)
    if (i % 10 == 0) s.type[i] = DEM_TYPE_FROZEN;
  dem_params p;
  dem_params_default(&p);
  p.gravity_m_s2 = 0;
  p.floor_wall = 0;
  p.perturbation_m = A;
  p.perturbation_every = KICK_EVERY; /* ignored when an interval is given */
  p.perturbation_fraction = fraction;
  p.seed = SEED;
  p.threads = threads;
  double dt;
  if (dem_timestep_resolve(&p, &s, &dt, err)) return NULL;
  p.perturbation_interval_s = interval_dt * dt;
  return dem_sim_create(&p, &s, err);
}

/* The original mode's move of grain id on a kick at `step`. */
static double kick(long long step, long long id, unsigned c) {
  return A * (2.0 * dem_rng_uniform(SEED, (uint64_t)step, (uint64_t)id, c) - 1.0);
}

typedef struct trace {
  double x[STEPS + 1][N][3]; /* by id - 1, after each step */
  int moved[STEPS + 1];      /* grains that moved on each step */
  unsigned char hit[STEPS + 1][N];
} trace;

static void take(const dem_state *s, double out[N][3]) {
  for (size_t i = 0; i < s->n; i++) {
    double *r = out[s->id[i] - 1];
    r[0] = s->x[i], r[1] = s->y[i], r[2] = s->z[i];
  }
}

/* Runs STEPS single steps, recording positions and who moved; checks
** each move is the original mode's kick bit for bit. */
static int record(dem_sim *sim, trace *t) {
  cr_error err = {0};
  REQUIRE_OK(dem_sim_run(sim, 0, NULL, NULL, &err), err);
  const dem_state *s = dem_sim_state(sim);
  take(s, t->x[0]);
  for (int step = 1; step <= STEPS; step++) {
    REQUIRE_OK(dem_sim_run(sim, 1, NULL, NULL, &err), err);
    take(s, t->x[step]);
    t->moved[step] = 0;
    for (long long id = 1; id <= N; id++) {
      const double *a = t->x[step - 1][id - 1], *b = t->x[step][id - 1];
      int moved = a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
      t->hit[step][id - 1] = (unsigned char)moved;
      t->moved[step] += moved;
      for (unsigned c = 0; moved && c < 3; c++)
        CHECK_MSG(b[c] == a[c] + kick(step, id, c),
                  "step %d grain %lld axis %u: not the original kick", step,
                  id, c);
    }
  }
  return 0;
}

static int mobile_count(dem_sim *sim) {
  const dem_state *s = dem_sim_state(sim);
  int m = 0;
  for (size_t i = 0; i < s->n; i++) m += s->type[i] != DEM_TYPE_FROZEN;
  return m;
}

static trace tr_all, tr_some, tr_threads;

/* One sparse fraction: the count per kick, the kick steps, a new set per
** kick; at 3 threads the same sets. */
static void check_fraction(double f, int want) {
  cr_error err = {0};
  dem_sim *sim = make(f, 3.4, 1, &err);
  if (!sim) {
    CHECK_MSG(0, "create: %s", err.message);
    return;
  }
  record(sim, &tr_some);
  dem_sim_destroy(sim);
  int changed_sets = 0;
  for (int step = 1; step <= STEPS; step++) {
    int expect = step % KICK_EVERY == 0 ? want : 0;
    CHECK_MSG(tr_some.moved[step] == expect,
              "f %g step %d: %d grains moved, want %d", f, step,
              tr_some.moved[step], expect);
    if (step > KICK_EVERY && step % KICK_EVERY == 0)
      changed_sets += memcmp(tr_some.hit[step], tr_some.hit[step - KICK_EVERY],
                             N) != 0;
  }
  if (want > 1)
    CHECK_MSG(changed_sets == STEPS / KICK_EVERY - 1,
              "f %g: only %d of the kicks chose a new set", f, changed_sets);
  sim = make(f, 3.4, 3, &err);
  if (!sim) {
    CHECK_MSG(0, "create (3 threads): %s", err.message);
    return;
  }
  record(sim, &tr_threads);
  dem_sim_destroy(sim);
  CHECK_MSG(memcmp(tr_threads.hit, tr_some.hit, sizeof tr_some.hit) == 0 &&
                memcmp(tr_threads.x, tr_some.x, sizeof tr_some.x) == 0,
            "f %g: 3 threads chose other grains", f);
  printf("f %g: %d grains per kick, every %d steps\n", f, want, KICK_EVERY);
}

static void check_refused(double f, double interval_dt, const char *field) {
  cr_error err = {0};
  dem_sim *sim = make(f, interval_dt, 1, &err);
  CHECK_MSG(sim == NULL && strcmp(err.field, field) == 0,
            "f %g interval %g dt: %s (field '%s'), want a refusal naming %s", f,
            interval_dt, sim ? "accepted" : err.message, err.field, field);
  dem_sim_destroy(sim);
}

int main(void) {
  cr_error err = {0};
  /* fraction 1, steps: every mobile grain, the original numbers */
  dem_sim *sim = make(1.0, 0, 1, &err);
  REQUIRE_OK(sim == NULL, err);
  int n_mobile = mobile_count(sim);
  record(sim, &tr_all);
  dem_sim_destroy(sim);
  for (int step = 1; step <= STEPS; step++)
    CHECK_MSG(tr_all.moved[step] == (step % KICK_EVERY ? 0 : n_mobile),
              "f 1 step %d: %d moved", step, tr_all.moved[step]);
  CHECK_MSG(n_mobile == 360, "%d mobile grains", n_mobile);

  check_fraction(0.25, 90);  /* 90 exactly */
  check_fraction(0.123, 44); /* 44.28 rounds to 44 */
  check_fraction(0.001, 1);  /* 0.36 rounds to 0: at least one grain */

  dem_params p;
  dem_params_default(&p);
  p.perturbation_fraction = 0.5;
  CHECK(dem_perturbation_grains_per_kick(&p, 5) == 3); /* 2.5: halves up */
  CHECK(dem_perturbation_grains_per_kick(&p, 0) == 0);
  p.perturbation_interval_s = 2.5 * 0x1p-20; /* exactly 2.5 dt */
  long every = 0;
  REQUIRE_OK(dem_perturbation_every_steps(&p, 0x1p-20, &every, &err), err);
  CHECK_MSG(every == 3, "2.5 dt gives %ld steps, want 3 (halves up)", every);

  check_refused(0.0, 0, "params.perturbation_fraction");
  check_refused(1.5, 0, "params.perturbation_fraction");
  check_refused(0.5, 0.9, "params.perturbation_interval_s");
  return check_report("test_dem_perturb_sparse");
}
