/*
** test_dem_hostile: a packing the engine cannot run is refused at start,
** naming the grain, and a run whose grain leaves the box ends with an
** error naming the grain and the step, never a loop without bound
** (issue 15: a coordinate of 1e15 or a velocity of 1e300 made the
** neighbour wrap spin ~1e17 times, an image count near INT_MAX overflowed).
** An alarm turns a hang into a failure.
**   1. far coordinate, huge velocity, image count INT_MAX, duplicate id,
**      unknown type: dem_sim_create fails with the grain's id in the message;
**   2. a grain thrown 1e15 m away during a run: dem_sim_run fails naming
**      the grain and the step; a grain falling through the floor likewise;
**   3. dem_packing_check itself: the declared radius range, the speed bound,
**      and a sound packing passes.
*/
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem_test.h"

#define N 40
#define LX 0.02
#define LY 0.02
#define LZ 0.05

static void on_alarm(int sig) {
  (void)sig;
  static const char msg[] = "test_dem_hostile: the engine hangs (alarm)\n";
  if (write(2, msg, sizeof msg - 1) < 0) {}
  _exit(1);
}

static int gas(dem_state *s) {
  cr_error err = {0};
  if (dem_test_random_gas(s, N, LX, LY, LZ, 7, &err) == 0) return 0;
  fprintf(stderr, "gas: %s\n", err.message);
  check_failures++;
  return -1;
}

/* Create and run a few steps from s; the first error's message, or "" */
static void run_state(dem_state *s, long steps, char *msg, size_t n) {
  dem_params p;
  dem_params_default(&p);
  cr_error err = {0};
  msg[0] = '\0';
  dem_sim *sim = dem_sim_create(&p, s, &err);
  if (sim && dem_sim_run(sim, steps, NULL, NULL, &err) == 0) err.message[0] = '\0';
  snprintf(msg, n, "%s", err.message);
  if (sim) dem_sim_destroy(sim);
  else dem_state_free(s);
}

typedef void (*spoil_fn)(dem_state *s);
static void far_x(dem_state *s) { s->x[5] = 1e15; }
static void huge_v(dem_state *s) { s->vx[5] = 1e300; }
static void max_image(dem_state *s) {
  s->x[5] = s->hi[0] + 0.25 * (s->hi[0] - s->lo[0]); /* its wrap adds 1 */
  s->ix[5] = INT_MAX;
}
static void dup_id(dem_state *s) { s->id[9] = s->id[5]; }
static void bad_type(dem_state *s) { s->type[5] = 7; }

static void refused_at_start(void) {
  static const struct {
    const char *what;
    spoil_fn spoil;
    const char *says;
  } cases[] = {{"x = 1e15", far_x, "outside the box"},
               {"vx = 1e300", huge_v, "speed"},
               {"ix = INT_MAX", max_image, "image count"},
               {"duplicate id", dup_id, "appears twice"},
               {"type 7", bad_type, "type 7"}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    dem_state s;
    if (gas(&s)) return;
    cases[k].spoil(&s);
    char msg[800], id[32];
    snprintf(id, sizeof id, "grain %lld", s.id[5]);
    run_state(&s, 20, msg, sizeof msg);
    CHECK_MSG(strstr(msg, cases[k].says) != NULL, "%s: got \"%s\"", cases[k].what, msg);
    if (strcmp(cases[k].what, "duplicate id") != 0)
      CHECK_MSG(strstr(msg, id) != NULL, "%s: \"%s\" names no %s", cases[k].what, msg, id);
  }
}

/* A grain moved during a run (as a blow-up would) ends it at the rebuild. */
static void escapes_during_run(double x, double z, const char *says) {
  dem_state s;
  if (gas(&s)) return;
  dem_params p;
  dem_params_default(&p);
  cr_error err = {0};
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  if (!sim) {
    CHECK_MSG(0, "create: %s", err.message);
    dem_state_free(&s);
    return;
  }
  CHECK(dem_sim_run(sim, 10, NULL, NULL, &err) == 0);
  dem_state *st = dem_sim_state(sim);
  if (x) st->x[3] = x;
  if (z) st->z[3] = z;
  char want[64];
  snprintf(want, sizeof want, "grain %lld", st->id[3]);
  int rc = dem_sim_run(sim, 10, NULL, NULL, &err);
  CHECK(rc == CR_ENOSTEADY);
  CHECK_MSG(strstr(err.message, want) && strstr(err.message, says) &&
                strstr(err.message, "at step 11"),
            "got \"%s\"", err.message);
  dem_sim_destroy(sim);
}

static void checker_rules(void) {
  dem_state s;
  if (gas(&s)) return;
  dem_packing_rules r;
  dem_packing_rules_default(&r);
  cr_error err = {0};
  CHECK(dem_packing_check(&s, &r, "body", &err) == 0);
  r.r_min_m = 0.0013, r.r_max_m = 0.0015; /* the gas has 1.3 .. 2.1 mm radii */
  CHECK(dem_packing_check(&s, &r, "body", &err) == CR_EINVAL);
  CHECK_HAS(err.message, "declared range");
  CHECK_STR(err.field, "body");
  dem_packing_rules_default(&r);
  s.vz[0] = 1.5 * DEM_PACKING_SPEED_MAX_M_S;
  cr_error_clear(&err);
  CHECK(dem_packing_check(&s, &r, "body", &err) == CR_EINVAL);
  CHECK_HAS(err.message, "speed");
  s.vz[0] = 0;
  s.z[0] = s.hi[2] + 1; /* far above the box's top */
  cr_error_clear(&err);
  CHECK(dem_packing_check(&s, &r, "body", &err) == CR_EINVAL);
  s.z[0] = s.lo[2] + 0.003;
  /* r_min / dt: a grain moving its radius in a step, at most the bound */
  CHECK_NEAR(dem_packing_speed_limit_m_s(0.0013, 1e-5), 130, 0, 1e-12);
  CHECK_NEAR(dem_packing_speed_limit_m_s(0.0013, 1e-9), DEM_PACKING_SPEED_MAX_M_S, 0, 0);
  dem_packing_step_figures m;
  s.vx[1] = 3, s.vy[1] = 4;          /* 5 m/s */
  s.wz[2] = 2000 / s.radius[2];       /* surface speed 2000 m/s */
  dem_packing_step_figures_of(&s, &m);
  CHECK_NEAR(m.speed_max_m_s, 5, 0, 1e-12);
  CHECK_INT(m.speed_max_id, s.id[1]);
  CHECK_NEAR(m.spin_speed_max_m_s, 2000, 0, 1e-12);
  CHECK_INT(m.spin_speed_max_id, s.id[2]);
  cr_error_clear(&err);
  CHECK(dem_packing_check_step(&m, 1e-3, "params.timestep_s", &err) == CR_EINVAL);
  CHECK_STR(err.field, "params.timestep_s");
  char want[160];
  snprintf(want, sizeof want, "grain %lld of the packing has a speed of 5 m/s; a time step "
           "of 0.001 s allows at most %g m/s", s.id[1], m.r_min_m / 1e-3);
  CHECK_HAS(err.message, want);
  cr_error_clear(&err);
  CHECK(dem_packing_check_step(&m, 1e-7, "params.packing.id", &err) == CR_EINVAL);
  snprintf(want, sizeof want, "grain %lld of the packing has a surface speed of its spin "
           "of 2000 m/s; a time step of 1e-07 s allows at most 1000 m/s", s.id[2]);
  CHECK_HAS(err.message, want);
  m.spin_speed_max_m_s = 1;
  cr_error_clear(&err);
  CHECK_INT(dem_packing_check_step(&m, 1e-7, "params.packing.id", &err), 0);
  m.speed_max_m_s = NAN; /* never passes */
  CHECK(dem_packing_check_step(&m, 1e-7, "params.packing.id", &err) == CR_EINVAL);
  dem_state_free(&s);
}

/* A subnormal length is a reader's garbage (a pointer read as a double:
** HDF5 once put 4.66e-310 into a box bound); 0 is a length like others. */
static void subnormal_lengths(void) {
  dem_state s;
  if (gas(&s)) return;
  dem_packing_rules r;
  dem_packing_rules_default(&r);
  cr_error err = {0};
  double y0 = s.y[0], lo_y = s.lo[1], r0 = s.radius[0];
  s.y[0] = 0;
  CHECK_INT(dem_packing_check(&s, &r, "body", &err), 0);
  s.y[0] = 4.66292282192963e-310;
  CHECK(dem_packing_check(&s, &r, "body", &err) == CR_EINVAL);
  char want[64];
  snprintf(want, sizeof want, "grain %lld: y = ", s.id[0]);
  CHECK_HAS(err.message, want);
  CHECK_HAS(err.message, "is subnormal");
  s.y[0] = y0;
  s.lo[1] = 4.66292282192963e-310;
  cr_error_clear(&err);
  CHECK(dem_packing_check(&s, &r, "body", &err) == CR_EINVAL);
  CHECK_HAS(err.message, "the box's bound in y");
  s.lo[1] = lo_y;
  s.radius[0] = 1e-310;
  cr_error_clear(&err);
  CHECK(dem_packing_check(&s, &r, "body", &err) == CR_EINVAL);
  CHECK_HAS(err.message, "not subnormal");
  s.radius[0] = r0;
  cr_error_clear(&err);
  CHECK_INT(dem_packing_check(&s, &r, "body", &err), 0);
  dem_state_free(&s);
}

int main(void) {
  signal(SIGALRM, on_alarm);
  alarm(60);
  refused_at_start();
  escapes_during_run(1e15, 0, "left the box");
  escapes_during_run(0, -1.0, "left the box");
  checker_rules();
  subnormal_lengths();
  return check_report("test_dem_hostile");
}
