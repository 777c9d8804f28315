/*
** test_sweep_chain: chained angles (params.tilt.chain) on the native engine.
**
** 1. An up chain of three angles: its first angle is the independent
**    sweep's first angle bit for bit (both start from the packing); the
**    second starts from the first's final state: the state
**    cr_native_angle_start builds for it equals angle-000/final.h5 in
**    positions, images, velocities, angular velocities, forces, torques and
**    contact and wall histories, bit for bit, at step 0 with theta 20; and
**    running that state for the angle's steps gives angle-001/final.h5 bit
**    for bit (the angle ran from it).  The result reports theta_start from
**    the angles' flowing flags.
** 2. Resume in the middle of the chain is the uninterrupted chain bit for
**    bit: a stop inside angle 1's window (its own checkpoint), a stop before
**    its window with the checkpoint removed (it starts again from angle 0's
**    final state), a stop in angle 0 (the chain's first).
** 3. A down chain with a ramp: a stop inside angle 1's ramp resumes bit for
**    bit, and the ramp changes the chain's results (it is applied).
*/
#include <math.h>
#include <stdatomic.h>

#include "check.h"
#include "dem.h"
#include "dem_internal.h"
#include "sweep_fixture.h"
#include "sweep_native.h"
#include "sweep_run.h"
#include "sweep_spec.h"

#define CHAIN_UP "\"theta_deg\": [10, 20, 35], \"tilt\": {\"chain\": \"up\"}"
#define CHAIN_DOWN_RAMP                                                        \
  "\"theta_deg\": [35, 20, 10], \"tilt\": {\"mode\": \"ramp\", "               \
  "\"rate_deg_per_s\": 5000, \"chain\": \"down\"}"

#define by_id fixture_by_id

static json_t *angle(const json_t *res, size_t i) {
  return json_array_get(json_object_get(res, "angles"), i);
}

static int same_json(const json_t *a, const json_t *b) {
  json_t *x = json_deep_copy(a), *y = json_deep_copy(b);
  json_t *arr_x = json_pack("{s:[o]}", "angles", x), *arr_y = json_pack("{s:[o]}", "angles", y);
  json_t *sx = fixture_science(arr_x), *sy = fixture_science(arr_y);
  int same = json_equal(sx, sy);
  json_decref(arr_x);
  json_decref(arr_y);
  json_decref(sx);
  json_decref(sy);
  return same;
}

static void check_same(const json_t *a, const json_t *b, const char *what) {
  json_t *x = fixture_science(a), *y = fixture_science(b);
  CHECK_MSG(json_array_size(x) == 3 && json_equal(x, y),
            "%s: the resumed chain differs from the uninterrupted one", what);
  json_decref(x);
  json_decref(y);
}

/* ------------------------------------------------------------- states */

/* The datasets of two dem checkpoints that make the dynamic state (with
** list: the neighbour list and its contact history too). */
static void compare_states(const char *a, const char *b, int list, const char *what) {
  static const char *const names[] = {
      "packing/id",     "packing/position", "packing/image",    "packing/velocity",
      "packing/omega",  "packing/force",    "packing/torque",   "sim/wall_history",
      "sim/wall_touch", "sim/nl_first",     "sim/nl_j",         "sim/nl_shift",
      "sim/nl_touch",   "sim/nl_history",   NULL};
  for (int i = 0; names[i] && (list || strncmp(names[i], "sim/nl_", 7)); i++) {
    size_t na, nb;
    double *va = fixture_read(a, names[i], &na), *vb = fixture_read(b, names[i], &nb);
    CHECK_MSG(va && vb, "%s: %s missing", what, names[i]);
    if (va && vb)
      CHECK_MSG(na == nb && na > 0 && memcmp(va, vb, na * sizeof *va) == 0,
                "%s: %s differs (%zu vs %zu values)", what, names[i], na, nb);
    free(va);
    free(vb);
  }
}

static int noop(void *user, dem_sim *sim, cr_error *err) {
  (void)user;
  (void)sim;
  (void)err;
  return 0;
}

/* Angle 1 of the chain in ref_dir, rebuilt outside the orchestrator. */
static void test_start_state(const json_t *params, const char *ref_dir, const char *tmp) {
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  cr_error err;
  cr_error_clear(&err);
  cr_sweep_spec s;
  cr_spec_opts opts = {.allow_paths = 0};
  int rc = cr_sweep_spec_read(params, &opts, &lim, &s, &err);
  CHECK_MSG(rc == 0, "spec: %s", err.message);
  if (rc) return;
  cr_sweep_geometry g;
  cr_sweep_spec_planned_geometry(&s, &g);
  rc = cr_sweep_spec_derive(&s, &g, &lim, &err);
  CHECK_MSG(rc == 0, "derive: %s", err.message);
  cr_sweep_angle_job job;
  memset(&job, 0, sizeof job);
  job.spec = &s;
  job.index = 1;
  cr_sweep_angle_spec_of(&s, 1, &job.angle);
  char final0[700], final1[700], start1[700], mine1[700];
  snprintf(final0, sizeof final0, "%s/checkpoint/angle-000/" CR_SWEEP_FINAL_STATE, ref_dir);
  snprintf(final1, sizeof final1, "%s/checkpoint/angle-001/" CR_SWEEP_FINAL_STATE, ref_dir);
  snprintf(start1, sizeof start1, "%s/start1.h5", tmp);
  snprintf(mine1, sizeof mine1, "%s/mine1.h5", tmp);
  snprintf(job.start_h5, sizeof job.start_h5, "%s", final0);
  dem_sim *sim = rc == 0 ? cr_native_angle_start(&job, &err) : NULL;
  CHECK_MSG(sim != NULL, "angle 1's start: %s", err.message);
  if (sim) {
    CHECK(dem_sim_step(sim) == 0 && dem_sim_time_s(sim) == 0);
    CHECK(dem_sim_params(sim)->theta_deg == 20);
    CHECK(dem_sim_params(sim)->seed == job.angle.sim.seed);
    CHECK(dem_checkpoint_write(sim, start1, NULL, &err) == 0);
    compare_states(final0, start1, 0, "angle 1's start vs angle 0's final state");
    /* the contact history it carries into its first (setup) rebuild: the
    ** list as angle 0 left it (a checkpoint written before that rebuild
    ** holds no list) */
    dem_sim *f0 = dem_checkpoint_read(final0, 1, NULL, &err);
    CHECK_MSG(f0 != NULL, "angle 0's final state: %s", err.message);
    if (f0) {
      const dem_nlist *a = &f0->nl, *b = &sim->nl;
      int same = a->n == b->n && a->npairs == b->npairs && a->npairs > 0 &&
                 !memcmp(a->first, b->first, (a->n + 1) * sizeof *a->first) &&
                 !memcmp(a->jn, b->jn, a->npairs * sizeof *a->jn) &&
                 !memcmp(a->shift, b->shift, a->npairs) &&
                 !memcmp(a->touch, b->touch, a->npairs) &&
                 !memcmp(a->hist, b->hist, 3 * a->npairs * sizeof *a->hist);
      CHECK_MSG(same, "angle 1 does not start with angle 0's contact history");
      size_t touching = 0;
      for (size_t k = 0; k < a->npairs; k++) touching += a->touch[k];
      CHECK_MSG(touching > 0, "angle 0 ends without contacts: nothing compared");
      dem_sim_destroy(f0);
    }
    /* the backend's steps: to the window, then sampled with the virial */
    long long steps = job.angle.steps, w0 = steps - job.angle.measure.average_last_steps;
    dem_observer obs = {.every = (long)job.angle.measure.sample_every, .need_virial = 1,
                        .fn = noop};
    rc = dem_sim_run(sim, (long)w0, NULL, NULL, &err);
    if (rc == 0) rc = dem_sim_run(sim, (long)(steps - w0), &obs, NULL, &err);
    CHECK_MSG(rc == 0, "angle 1 by hand: %s", err.message);
    if (rc == 0 && dem_checkpoint_write(sim, mine1, NULL, &err) == 0)
      compare_states(final1, mine1, 1, "angle 1 by hand vs the chain's");
    dem_sim_destroy(sim);
  }
  cr_sweep_spec_free(&s);
}

/* theta_start of the result against the angles' flowing flags. */
static void check_theta_start(const json_t *res) {
  const json_t *h = json_object_get(json_object_get(res, "collapse"), "hysteresis");
  CHECK_MSG(h != NULL, "no hysteresis in the chain's collapse");
  if (!h) return;
  CHECK_STR(json_string_value(json_object_get(h, "chain")), "up");
  double want = NAN, below = NAN;
  for (size_t i = 0; i < 3; i++)
    if (json_is_true(json_object_get(angle(res, i), "flowing"))) {
      want = json_number_value(json_object_get(angle(res, i), "theta_deg"));
      if (i > 0) below = json_number_value(json_object_get(angle(res, i - 1), "theta_deg"));
      break;
    }
  const json_t *got = json_object_get(h, "theta_start_deg");
  CHECK_MSG(isnan(want) ? json_is_null(got) : json_number_value(got) == want,
            "theta_start %g, the flags say %g", json_number_value(got), want);
  const json_t *gb = json_object_get(h, "static_below_deg");
  CHECK(isnan(below) ? json_is_null(gb) : json_number_value(gb) == below);
  fprintf(stderr, "up chain: theta_start %g deg (static below: %g)\n", want, below);
}

/* ------------------------------------------------------------- resume */

static void interrupted(const json_t *params, const json_t *ref, const char *dir,
                        size_t run, long long at, int drop_checkpoint, const char *what) {
  cr_sweep_test_hooks h = {.interrupt_at_step = at, .interrupt_lose_steps = 300,
                           .interrupt_run = run};
  cr_sweep_set_test_hooks(&h);
  json_t *res;
  cr_error err;
  int rc = fixture_run(params, dir, 1, NULL, NULL, NULL, &res, &err);
  cr_sweep_set_test_hooks(NULL);
  CHECK_MSG(rc == CR_ECANCELLED, "%s: interrupted run gave %d (%s)", what, rc, err.message);
  json_decref(res);
  char ck[700], next[700];
  snprintf(ck, sizeof ck, "%s/checkpoint/angle-%03zu/checkpoint.h5", dir, run);
  snprintf(next, sizeof next, "%s/checkpoint/angle-%03zu/result.h5", dir, run + 1);
  CHECK_MSG(access(ck, R_OK) == 0, "%s: no checkpoint left", what);
  CHECK_MSG(access(next, F_OK) != 0, "%s: the next angle of the chain ran", what);
  if (drop_checkpoint) CHECK(unlink(ck) == 0);
  rc = fixture_run(params, dir, 1, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "%s: resume: %s", what, err.message);
  if (rc == 0) check_same(ref, res, what);
  json_decref(res);
}

int main(void) {
  cr_h5_quiet();
  char *tmp = fixture_tmpdir("test_sweep_chain");
  char d_ref[512], d_indep[512], d[512];
  snprintf(d_ref, sizeof d_ref, "%s/ref", tmp);
  snprintf(d_indep, sizeof d_indep, "%s/indep", tmp);
  json_t *chain = fixture_params(CHAIN_UP);
  cr_sweep_test_hooks keep = {.keep_work = 1};
  cr_sweep_set_test_hooks(&keep);
  json_t *ref;
  cr_error err;
  int rc = fixture_run(chain, d_ref, 2, NULL, NULL, NULL, &ref, &err);
  cr_sweep_set_test_hooks(NULL);
  CHECK_MSG(rc == 0, "chain: %s", err.message);
  snprintf(fixture_kept, sizeof fixture_kept, "%s/packing.h5", d_ref);
  fixture_host = &fixture_kept_host;
  json_t *indep_p = by_id(fixture_params("\"theta_deg\": [10, 20, 35]"));
  json_t *indep = NULL;
  if (rc == 0) {
    check_theta_start(ref);
    rc = fixture_run(indep_p, d_indep, 2, NULL, NULL, NULL, &indep, &err);
    CHECK_MSG(rc == 0, "independent: %s", err.message);
  }
  if (rc == 0) {
    CHECK_MSG(same_json(angle(ref, 0), angle(indep, 0)),
              "the chain's first angle differs from the independent sweep's");
    CHECK_MSG(!same_json(angle(ref, 1), angle(indep, 1)),
              "the chain's second angle equals the independent one: not chained");
    test_start_state(chain, d_ref, tmp);
  }
  json_t *chain_id = by_id(fixture_params(CHAIN_UP));
  if (rc == 0) {
    snprintf(d, sizeof d, "%s/in-window", tmp);
    interrupted(chain_id, ref, d, 1, 2200, 0, "angle 1, inside its window");
    snprintf(d, sizeof d, "%s/no-checkpoint", tmp);
    interrupted(chain_id, ref, d, 1, 800, 1, "angle 1, its checkpoint lost");
    snprintf(d, sizeof d, "%s/first", tmp);
    interrupted(chain_id, ref, d, 0, 800, 0, "angle 0, the chain's first");
  }
  /* a down chain with a ramp, stopped inside angle 1's ramp (35 -> 20 deg
  ** at 5000 deg/s: 500 steps) */
  json_t *down = by_id(fixture_params(CHAIN_DOWN_RAMP));
  json_t *down_sudden = by_id(fixture_params("\"theta_deg\": [35, 20, 10], "
                                             "\"tilt\": {\"chain\": \"down\"}"));
  json_t *down_ref = NULL, *sudden_ref = NULL;
  if (rc == 0) {
    snprintf(d, sizeof d, "%s/down-ref", tmp);
    rc = fixture_run(down, d, 1, NULL, NULL, NULL, &down_ref, &err);
    CHECK_MSG(rc == 0, "down chain: %s", err.message);
  }
  if (rc == 0) {
    snprintf(d, sizeof d, "%s/down-sudden", tmp);
    rc = fixture_run(down_sudden, d, 1, NULL, NULL, NULL, &sudden_ref, &err);
    CHECK_MSG(rc == 0, "down chain, sudden: %s", err.message);
  }
  if (rc == 0) {
    CHECK_MSG(!same_json(angle(down_ref, 1), angle(sudden_ref, 1)),
              "the ramp changes nothing");
    const json_t *h = json_object_get(json_object_get(down_ref, "collapse"), "hysteresis");
    CHECK(h && !strcmp(json_string_value(json_object_get(h, "chain")), "down"));
    CHECK(h && json_object_get(h, "theta_stop_deg") != NULL);
    snprintf(d, sizeof d, "%s/down-ramp", tmp);
    interrupted(down, down_ref, d, 1, 300, 0, "angle 1, inside its ramp");
  }
  json_decref(down_ref);
  json_decref(sudden_ref);
  json_decref(down);
  json_decref(down_sudden);
  json_decref(chain_id);
  json_decref(indep);
  json_decref(indep_p);
  json_decref(ref);
  json_decref(chain);
  fixture_host = NULL;
  if (!check_failures) fixture_rmdir(tmp);
  free(tmp);
  return check_report("test_sweep_chain");
}
