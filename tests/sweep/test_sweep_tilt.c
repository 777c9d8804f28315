/*
** test_sweep_tilt: params.tilt without running a sweep (the runs are
** test_sweep_chain).
**
** 1. The spec: no tilt and {"mode": "sudden"} give the same canonical params
**    (the default is not written, so old hashes stay); ramp and chain forms
**    read back to themselves; every bad form is refused naming its field;
**    a ramp that would overlap the averaging window is refused; the ramp's
**    steps and start angle of each run; the kind's units: one slot per
**    chain.
** 2. The reducer: theta_start / theta_stop and their brackets from known
**    flowing flags, in chain order, with the edge cases (changes at the
**    first angle, never changes, no angle done).
** 3. The engine's gravity ramp: a lone grain in free flight on 1 and 2
**    threads; the gravity of every step is that of the ramp's theta there
**    (reaching theta_deg exactly at step step0 + steps and staying), its
**    velocity is the sum of those kicks (the force of step n uses the
**    gravity of step n), and the ramp survives a checkpoint bit for bit.
*/
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "dem.h"
#include "sweep_angle.h"
#include "sweep_fixture.h"
#include "sweep_hysteresis.h"
#include "sweep_spec.h"

/* ------------------------------------------------------------- spec */

static json_t *validate(const char *extra, cr_error *err) {
  json_t *p = fixture_params(extra);
  cr_spec_opts opts = {.allow_paths = 0};
  cr_error_clear(err);
  json_t *canon = cr_kind_dem_sweep.validate(p, NULL, &opts, err);
  json_decref(p);
  return canon;
}

static void check_bad(const char *extra, const char *field, const char *words) {
  cr_error err;
  json_t *canon = validate(extra, &err);
  CHECK_MSG(canon == NULL, "accepted: %s", extra);
  CHECK_MSG(strcmp(err.field, field) == 0, "%s: field %s, want %s (%s)", extra, err.field,
            field, err.message);
  CHECK_MSG(strstr(err.message, words) != NULL, "%s: message \"%s\" lacks \"%s\"", extra,
            err.message, words);
  json_decref(canon);
}

/* A spec read and derived (explicit dt, so no packing is needed). */
static int read_derived(const char *extra, cr_sweep_spec *s) {
  json_t *p = fixture_params(extra);
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  cr_error err;
  cr_error_clear(&err);
  int rc = cr_sweep_spec_read(p, NULL, &lim, s, &err);
  json_decref(p);
  if (rc) return rc;
  cr_sweep_geometry g;
  cr_sweep_spec_planned_geometry(s, &g);
  rc = cr_sweep_spec_derive(s, &g, &lim, &err);
  CHECK_MSG(rc == 0, "derive: %s", err.message);
  return rc;
}

static void test_spec(void) {
  cr_error err;
  json_t *plain = validate(NULL, &err);
  json_t *sudden = validate("\"tilt\": {\"mode\": \"sudden\"}", &err);
  json_t *empty = validate("\"tilt\": {}", &err);
  CHECK(plain && sudden && empty);
  CHECK_MSG(json_object_get(plain, "tilt") == NULL, "the default tilt is written");
  CHECK_MSG(json_equal(plain, sudden) && json_equal(plain, empty),
            "an explicit sudden tilt changes the canonical params");
  json_decref(plain);
  json_decref(sudden);
  json_decref(empty);

  const char *forms[] = {
      "\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": 50000}",
      "\"tilt\": {\"chain\": \"up\"}",
      "\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": 50000, \"chain\": \"up\"}",
      "\"tilt\": {\"chain\": \"down\"}, \"theta_deg\": [35, 10]"};
  for (size_t i = 0; i < sizeof forms / sizeof forms[0]; i++) {
    json_t *c = validate(forms[i], &err);
    CHECK_MSG(c != NULL, "%s: %s", forms[i], err.message);
    if (!c) continue;
    CHECK_MSG(json_object_get(c, "tilt") != NULL, "%s: tilt not written", forms[i]);
    cr_spec_opts opts = {.allow_paths = 0};
    json_t *again = cr_kind_dem_sweep.validate(c, NULL, &opts, &err);
    CHECK_MSG(again && json_equal(again, c), "%s: canonical form does not read back", forms[i]);
    json_decref(again);
    json_decref(c);
  }

  check_bad("\"tilt\": {\"chain\": \"up\"}, \"theta_deg\": [20]", "params.tilt.chain",
            "at least two angles");
  check_bad("\"tilt\": {\"mode\": \"gentle\"}", "params.tilt.mode", "");
  check_bad("\"tilt\": {\"mode\": \"ramp\"}", "params.tilt.rate_deg_per_s", "required");
  check_bad("\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": 0}",
            "params.tilt.rate_deg_per_s", "");
  check_bad("\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": -3}",
            "params.tilt.rate_deg_per_s", "");
  check_bad("\"tilt\": {\"rate_deg_per_s\": 3}", "params.tilt.rate_deg_per_s",
            "only used with");
  check_bad("\"tilt\": {\"chain\": \"sideways\"}", "params.tilt.chain", "");
  check_bad("\"tilt\": {\"chain\": \"up\", \"speed\": 1}", "params.tilt.speed", "");
  check_bad("\"tilt\": \"ramp\"", "params.tilt", "");
  check_bad("\"tilt\": {\"chain\": \"up\"}, \"theta_deg\": [35, 10]", "params.theta_deg[1]",
            "ascending");
  check_bad("\"tilt\": {\"chain\": \"down\"}", "params.theta_deg[1]", "descending");
  check_bad("\"tilt\": {\"chain\": \"up\"}, \"engine\": \"lammps\"", "params.tilt",
            "native");
  check_bad("\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": 1}, \"engine\": \"lammps\"",
            "params.tilt", "native");
  /* 35 deg at 1000 deg/s is 0.035 s = 5833 steps of 6e-6 s: more than the
  ** 1500 before the window */
  check_bad("\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": 1000}",
            "params.tilt.rate_deg_per_s", "before the averaging window");

  /* the ramp of each run: llround(|dtheta| / (rate dt)) steps from the
  ** previous angle of the chain (or level) */
  cr_sweep_spec s;
  if (read_derived("\"tilt\": {\"mode\": \"ramp\", \"rate_deg_per_s\": 5000, "
                   "\"chain\": \"up\"}, \"theta_deg\": [10, 12, 15], "
                   "\"perturbation_m\": [0, 1e-6]", &s) == 0) {
    CHECK_INT(cr_sweep_spec_runs(&s), 6);
    double from[6] = {0, 0, 10, 10, 12, 12};
    size_t prev[6] = {(size_t)-1, (size_t)-1, 0, 1, 2, 3};
    for (size_t k = 0; k < 6; k++) {
      CHECK_MSG(cr_sweep_spec_prev_run(&s, k) == prev[k], "run %zu: prev %zu", k,
                cr_sweep_spec_prev_run(&s, k));
      CHECK(cr_sweep_spec_start_theta(&s, k) == from[k]);
      double theta = s.theta_deg[k / 2];
      long long want = llround((theta - from[k]) / (5000 * 6e-6));
      CHECK_INT(cr_sweep_spec_ramp_steps(&s, k), want);
      cr_dem_angle_spec a;
      cr_sweep_angle_spec_of(&s, k, &a);
      CHECK_INT(a.sim.tilt_ramp.steps, want);
      CHECK(a.sim.tilt_ramp.step0 == 0 && a.sim.tilt_ramp.from_deg == from[k]);
      CHECK(a.sim.theta_deg == theta);
    }
    cr_sweep_spec_free(&s);
  }
  /* sudden and independent: no ramp, every run from the packing */
  if (read_derived(NULL, &s) == 0) {
    for (size_t k = 0; k < cr_sweep_spec_runs(&s); k++) {
      cr_dem_angle_spec a;
      cr_sweep_angle_spec_of(&s, k, &a);
      CHECK(a.sim.tilt_ramp.steps == 0 && cr_sweep_spec_prev_run(&s, k) == (size_t)-1);
    }
    cr_sweep_spec_free(&s);
  }

  /* worker slots: one per run, one per chain */
  json_t *p = fixture_params("\"perturbation_m\": [0, 1e-6, 2e-6]");
  CHECK_INT(cr_kind_dem_sweep.units(p), 6);
  json_object_set_new(p, "tilt", json_pack("{s:s}", "chain", "up"));
  CHECK_INT(cr_kind_dem_sweep.units(p), 3);
  json_decref(p);
}

/* ------------------------------------------------------------- reducer */

static void check_h(cr_sweep_chain chain, const double *th, const int *fl, size_t n,
                    double want, double bracket, const char *what) {
  cr_sweep_hysteresis h;
  cr_sweep_hysteresis_of(chain, th, fl, n, &h);
  int same = (isnan(want) ? isnan(h.theta_deg) : h.theta_deg == want) &&
             (isnan(bracket) ? isnan(h.bracket_deg) : h.bracket_deg == bracket);
  CHECK_MSG(same, "%s: got %g (bracket %g), want %g (%g)", what, h.theta_deg,
            h.bracket_deg, want, bracket);
  double est = isnan(bracket) ? want : 0.5 * (want + bracket);
  CHECK_MSG(isnan(est) ? isnan(h.estimate_deg) : h.estimate_deg == est, "%s: estimate %g",
            what, h.estimate_deg);
  CHECK(h.angles_done == n && h.chain == chain);
}

/* The JSON of a chain whose answer is missing says why, beside each null. */
static void check_reasons(cr_sweep_chain chain, const double *th, const int *fl, size_t n,
                          const char *key, const char *bracket_key, const char *why,
                          const char *bracket_why) {
  cr_sweep_hysteresis h;
  cr_sweep_hysteresis_of(chain, th, fl, n, &h);
  json_t *j = cr_sweep_hysteresis_to_json(&h);
  char name[64];
  snprintf(name, sizeof name, "%s_reason", key);
  if (why) CHECK_HAS(json_string_value(json_object_get(j, name)), why);
  else CHECK(json_object_get(j, name) == NULL);
  snprintf(name, sizeof name, "%s_reason", bracket_key);
  CHECK_HAS(json_string_value(json_object_get(j, name)), bracket_why);
  json_decref(j);
}

static void test_reducer_reasons(const double *up, const double *down) {
  const int none_fl[] = {0, 0, 0}, all_fl[] = {1, 1, 1};
  check_reasons(CR_SWEEP_CHAIN_UP, up, none_fl, 3, "theta_start_deg", "static_below_deg",
                "none of the 3 finished angles of the up chain flows",
                "none of the 3 finished angles");
  check_reasons(CR_SWEEP_CHAIN_UP, up, all_fl, 3, "theta_start_deg", "static_below_deg", NULL,
                "the chain's first angle already flows: theta_start is only bounded by it");
  check_reasons(CR_SWEEP_CHAIN_UP, up, all_fl, 0, "theta_start_deg", "static_below_deg",
                "no angle of the chain finished", "no angle of the chain finished");
  check_reasons(CR_SWEEP_CHAIN_DOWN, down, all_fl, 3, "theta_stop_deg", "flowing_above_deg",
                "all 3 finished angles of the down chain flow", "all 3 finished angles");
  check_reasons(CR_SWEEP_CHAIN_DOWN, down, none_fl, 1, "theta_stop_deg", "flowing_above_deg",
                NULL, "the chain's first angle is already static");
}

static void test_reducer(void) {
  const double up[] = {20, 22, 24, 26, 28};
  const int up_fl[] = {0, 0, 1, 0, 1}; /* a later relapse does not matter */
  check_h(CR_SWEEP_CHAIN_UP, up, up_fl, 5, 24, 22, "up");
  check_h(CR_SWEEP_CHAIN_UP, up, up_fl, 2, NAN, NAN, "up, not reached yet");
  const int all_fl[] = {1, 1, 1, 1, 1};
  check_h(CR_SWEEP_CHAIN_UP, up, all_fl, 5, 20, NAN, "up, flows at once");
  check_h(CR_SWEEP_CHAIN_UP, up, all_fl, 0, NAN, NAN, "up, nothing done");
  const double down[] = {30, 27, 25, 23, 21};
  const int down_fl[] = {1, 1, 1, 0, 0};
  check_h(CR_SWEEP_CHAIN_DOWN, down, down_fl, 5, 23, 25, "down");
  const int none_fl[] = {0, 0, 0, 0, 0};
  check_h(CR_SWEEP_CHAIN_DOWN, down, none_fl, 5, 30, NAN, "down, static at once");
  check_h(CR_SWEEP_CHAIN_DOWN, down, all_fl, 5, NAN, NAN, "down, never stops");
  check_h(CR_SWEEP_CHAIN_UP, up, none_fl, 5, NAN, NAN, "up, never flows");

  cr_sweep_hysteresis h;
  cr_sweep_hysteresis_of(CR_SWEEP_CHAIN_UP, up, up_fl, 5, &h);
  json_t *j = cr_sweep_hysteresis_to_json(&h);
  CHECK(j && json_number_value(json_object_get(j, "theta_start_deg")) == 24);
  CHECK(j && json_number_value(json_object_get(j, "static_below_deg")) == 22);
  CHECK(j && json_is_string(json_object_get(j, "criterion")));
  json_decref(j);
  cr_sweep_hysteresis_of(CR_SWEEP_CHAIN_DOWN, down, down_fl, 5, &h);
  j = cr_sweep_hysteresis_to_json(&h);
  CHECK(j && json_number_value(json_object_get(j, "theta_stop_deg")) == 23);
  CHECK(j && json_number_value(json_object_get(j, "flowing_above_deg")) == 25);
  CHECK(j && json_object_get(j, "theta_stop_deg_reason") == NULL &&
        json_object_get(j, "flowing_above_deg_reason") == NULL);
  json_decref(j);
  test_reducer_reasons(up, down);
}

/* ------------------------------------------------------------- engine */

#define RAMP_FROM 5.0
#define RAMP_TO 25.0
#define RAMP_STEP0 30
#define RAMP_STEPS 120
#define RUN_STEPS 200
#define DT 1e-5

static void gravity_of(double theta_deg, double g, double out[3]) {
  double th = theta_deg * M_PI / 180.0;
  double x = sin(th), z = -cos(th), len = sqrt(x * x + z * z);
  out[0] = g * (x / len);
  out[1] = 0;
  out[2] = g * (z / len);
}

static double want_theta(long long n) {
  if (n <= RAMP_STEP0) return RAMP_FROM;
  if (n >= RAMP_STEP0 + RAMP_STEPS) return RAMP_TO;
  return RAMP_FROM + (RAMP_TO - RAMP_FROM) * ((double)(n - RAMP_STEP0) / RAMP_STEPS);
}

typedef struct ramp_obs {
  int bad;
  long long first_bad;
} ramp_obs;

static int on_step(void *user, dem_sim *sim, cr_error *err) {
  (void)err;
  ramp_obs *o = user;
  double g[3], w[3];
  dem_sim_gravity(sim, g);
  gravity_of(want_theta(dem_sim_step(sim)), 9.81, w);
  if (memcmp(g, w, sizeof g) != 0 && !o->bad++) o->first_bad = dem_sim_step(sim);
  return 0;
}

static dem_sim *lone_grain(int threads, cr_error *err) {
  dem_state s;
  if (dem_state_alloc(&s, 1, err)) return NULL;
  s.radius[0] = 0.001;
  s.mass[0] = dem_sphere_mass(0.001, 2500);
  s.x[0] = s.y[0] = 0.005;
  s.z[0] = 1.0; /* far above the floor for the whole flight */
  s.lo[0] = s.lo[1] = s.lo[2] = 0;
  s.hi[0] = s.hi[1] = 0.01;
  s.hi[2] = 2;
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = 5e6;
  p.timestep_s = DT;
  p.theta_deg = RAMP_TO;
  p.threads = threads;
  p.tilt_ramp.steps = RAMP_STEPS;
  p.tilt_ramp.step0 = RAMP_STEP0;
  p.tilt_ramp.from_deg = RAMP_FROM;
  dem_sim *sim = dem_sim_create(&p, &s, err);
  if (!sim) dem_state_free(&s);
  return sim;
}

/* velocity Verlet by hand: v += dt/2 g(n-1), then v += dt/2 g(n) */
static double hand_vx(long long steps) {
  double v = 0, g0[3], g1[3];
  gravity_of(want_theta(0), 9.81, g0);
  for (long long n = 1; n <= steps; n++) {
    gravity_of(want_theta(n), 9.81, g1);
    v += 0.5 * DT * g0[0];
    v += 0.5 * DT * g1[0];
    memcpy(g0, g1, sizeof g0);
  }
  return v;
}

static void test_engine_ramp(int threads, long every) {
  cr_error err;
  cr_error_clear(&err);
  dem_sim *sim = lone_grain(threads, &err);
  CHECK_MSG(sim != NULL, "lone grain: %s", err.message);
  if (!sim) return;
  CHECK(dem_params_theta_at(dem_sim_params(sim), RAMP_STEP0 + RAMP_STEPS) == RAMP_TO);
  CHECK(dem_params_theta_at(dem_sim_params(sim), RAMP_STEP0 + RAMP_STEPS - 1) < RAMP_TO);
  CHECK(dem_params_theta_at(dem_sim_params(sim), RAMP_STEP0 + RAMP_STEPS / 2) ==
        0.5 * (RAMP_FROM + RAMP_TO));
  ramp_obs o = {0, 0};
  dem_observer obs = {.every = every, .fn = on_step, .user = &o};
  int rc = dem_sim_run(sim, RUN_STEPS / 2, &obs, NULL, &err);
  /* through a checkpoint in the middle of the ramp */
  char path[] = "/tmp/test_sweep_tilt.XXXXXX";
  int fd = mkstemp(path);
  if (fd >= 0) close(fd);
  if (rc == 0) rc = dem_checkpoint_write(sim, path, NULL, &err);
  dem_sim *back = rc == 0 ? dem_checkpoint_read(path, threads, NULL, &err) : NULL;
  unlink(path);
  CHECK_MSG(back != NULL, "checkpoint: %s", err.message);
  if (back) {
    CHECK(dem_sim_params(back)->tilt_ramp.steps == RAMP_STEPS &&
          dem_sim_params(back)->tilt_ramp.step0 == RAMP_STEP0 &&
          dem_sim_params(back)->tilt_ramp.from_deg == RAMP_FROM);
    rc = dem_sim_run(back, RUN_STEPS / 2, &obs, NULL, &err);
    CHECK_MSG(rc == 0, "run: %s", err.message);
    rc = dem_sim_run(sim, RUN_STEPS / 2, &obs, NULL, &err);
    CHECK_MSG(rc == 0, "run: %s", err.message);
    const dem_state *a = dem_sim_state(sim), *b = dem_sim_state(back);
    CHECK_MSG(a->vx[0] == b->vx[0] && a->x[0] == b->x[0] && a->z[0] == b->z[0],
              "%d threads: the ramp does not resume bit for bit", threads);
    dem_sim_destroy(back);
  }
  CHECK_MSG(o.bad == 0, "%d threads, every %ld: %d steps with the wrong gravity, first %lld",
            threads, every, o.bad, o.first_bad);
  double v = dem_sim_state(sim)->vx[0], want = hand_vx(RUN_STEPS);
  CHECK_MSG(fabs(v - want) <= 1e-12 * fabs(want),
            "%d threads: u_x %.17g, want %.17g (the kicks of the ramp)", threads, v, want);
  double g[3], w[3];
  dem_sim_gravity(sim, g);
  gravity_of(RAMP_TO, 9.81, w);
  CHECK(memcmp(g, w, sizeof g) == 0);
  dem_sim_destroy(sim);
}

int main(void) {
  cr_h5_quiet();
  test_spec();
  test_reducer();
  test_engine_ramp(1, 1);
  test_engine_ramp(1, 7);
  test_engine_ramp(2, 1);
  test_engine_ramp(2, 13);
  return check_report("test_sweep_tilt");
}
