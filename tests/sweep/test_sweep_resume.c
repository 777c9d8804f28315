/*
** test_sweep_resume: interrupted sweeps resume bit for bit (native engine,
** same thread count), and cancel keeps what finished.
**
** 1. Every angle stops as if killed at a known step inside the averaging
**    window (test hook: checkpoint at step S, 300 more steps lost); the
**    re-run resumes both from their checkpoints; its angles equal an
**    uninterrupted run's bit for bit.  The same with the stop before the
**    window opens.
** 2. Cancel (the run context's flag) once the first angle is done: the run
**    returns CR_ECANCELLED with a partial result holding that angle; the
**    re-run does not recompute it (its record, wall time included, comes
**    back unchanged) and resumes the other from its cancel checkpoint; the
**    final angles again equal the uninterrupted run's bit for bit.  The
**    cancel latency is printed (a figure, not an assertion).
** 3. Sparse, timed kicks (perturbation_fraction 0.2, perturbation_interval_s
**    4.1e-5 s = 6.83 dt: every 7 steps): interrupted inside the window, the
**    resumed sweep equals the uninterrupted one bit for bit; its run
**    section reports the kicks (3000 / 7 = 428) and round(0.2 N_mobile)
**    grains per kick; and the kicks changed the result.
*/
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <time.h>

#include "check.h"
#include "sweep_fixture.h"
#include "sweep_progress.h"
#include "sweep_limits.h"
#include "sweep_run.h"
#include "mono_clock.h"

/* Every run after the reference starts from its kept packing, by id
** (fixture_by_id, fixture_kept_host). */
#define by_id fixture_by_id

static void check_same(const json_t *a, const json_t *b, const char *what) {
  json_t *x = fixture_science(a), *y = fixture_science(b);
  CHECK_MSG(json_equal(x, y), "%s: the resumed sweep differs from the uninterrupted one", what);
  if (!json_equal(x, y) && getenv("SWEEP_TEST_DUMP")) {
    json_dump_file(x, "/tmp/sweep_a.json", JSON_INDENT(1) | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
    json_dump_file(y, "/tmp/sweep_b.json", JSON_INDENT(1) | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
  }
  json_decref(x);
  json_decref(y);
}

static int resumed_flag(const json_t *res, int i) {
  json_t *run = json_object_get(json_array_get(json_object_get(res, "angles"), i), "run");
  return json_is_true(json_object_get(run, "resumed"));
}

/* The cancel watcher: sets the flag once angle 0 is done and angle 1 has
** made some progress (seen through the detailed progress). */
static atomic_int cancel_flag;
static atomic_int armed;
static double t_cancel;
static const char *angle_state(const json_t *detail, size_t i) {
  const char *st = json_string_value(
      json_object_get(json_array_get(json_object_get(detail, "angles"), i), "state"));
  return st ? st : "";
}

static void on_detail(void *user, double fraction, const char *message, double eta_s,
                      const json_t *detail) {
  (void)user;
  (void)fraction;
  (void)message;
  (void)eta_s;
  if (!atomic_load(&armed) || json_array_size(json_object_get(detail, "angles")) < 2) return;
  if (!strcmp(angle_state(detail, 0), "done") && !strcmp(angle_state(detail, 1), "running") &&
      !atomic_load(&cancel_flag)) {
    t_cancel = cr_mono_s();
    atomic_store(&cancel_flag, 1);
  }
}

static void test_hook_interrupt(const json_t *params, const json_t *ref,
                                const char *dir, long long at, const char *what) {
  cr_sweep_test_hooks h = {.interrupt_at_step = at, .interrupt_lose_steps = 300,
                           .interrupt_run = (size_t)-1, .keep_work = 0};
  cr_sweep_set_test_hooks(&h);
  json_t *res;
  cr_error err;
  int rc = fixture_run(params, dir, 1, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == CR_ECANCELLED, "%s: interrupted run gave %d (%s)", what, rc, err.message);
  json_decref(res);
  char ck[700];
  snprintf(ck, sizeof ck, "%s/checkpoint/angle-001/checkpoint.h5", dir);
  CHECK_MSG(access(ck, R_OK) == 0, "%s: no checkpoint left", what);
  cr_sweep_set_test_hooks(NULL);
  rc = fixture_run(params, dir, 1, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "%s: resume: %s", what, err.message);
  if (rc == 0) {
    CHECK(resumed_flag(res, 0) && resumed_flag(res, 1));
    check_same(ref, res, what);
  }
  json_decref(res);
}

static void test_cancel(const json_t *params, const json_t *ref, const char *dir) {
  fixture_detail = on_detail;
  atomic_store(&armed, 1);
  json_t *part;
  cr_error err;
  int rc = fixture_run(params, dir, 1, &cancel_flag, NULL, NULL, &part, &err);
  double latency = cr_mono_s() - t_cancel;
  atomic_store(&armed, 0);
  fixture_detail = NULL;
  CHECK_MSG(rc == CR_ECANCELLED, "cancel gave %d (%s)", rc, err.message);
  CHECK(atomic_load(&cancel_flag) == 1);
  fprintf(stderr, "cancel returned %.3f s after the flag was set\n", latency);
  CHECK(part && json_is_true(json_object_get(part, "partial")));
  json_t *angles = json_object_get(part, "angles");
  CHECK_INT(json_array_size(angles), 1);
  double wall0 = json_number_value(json_object_get(json_array_get(angles, 0), "wall_s"));
  atomic_store(&cancel_flag, 0);
  json_t *res;
  rc = fixture_run(params, dir, 1, &cancel_flag, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "after cancel: %s", err.message);
  if (rc == 0) {
    double again = json_number_value(
        json_object_get(json_array_get(json_object_get(res, "angles"), 0), "wall_s"));
    CHECK_MSG(again == wall0, "the finished angle was recomputed (wall %.6f vs %.6f)",
              again, wall0);
    CHECK(resumed_flag(res, 1));
    check_same(ref, res, "cancel");
  }
  json_decref(part);
  json_decref(res);
}

static void test_sparse_resume(const json_t *unperturbed, const char *tmp) {
  json_t *params = by_id(fixture_params(
      "\"perturbation_m\": 1e-5, \"perturbation_fraction\": 0.2,"
      " \"perturbation_interval_s\": 4.1e-5"));
  char d_ref[512], d_in[512];
  snprintf(d_ref, sizeof d_ref, "%s/sparse-ref", tmp);
  snprintf(d_in, sizeof d_in, "%s/sparse-in-window", tmp);
  json_t *ref;
  cr_error err;
  int rc = fixture_run(params, d_ref, 1, NULL, NULL, NULL, &ref, &err);
  CHECK_MSG(rc == 0, "sparse reference: %s", err.message);
  if (rc == 0) {
    json_t *run = json_object_get(json_array_get(json_object_get(ref, "angles"), 0), "run");
    json_t *k = json_object_get(run, "perturbation");
    long long mobile = json_integer_value(json_object_get(run, "mobile_grains"));
    CHECK_MSG(k != NULL, "no run.perturbation in the sparse result");
    CHECK_INT(json_integer_value(json_object_get(k, "every_steps")), 7);
    CHECK_INT(json_integer_value(json_object_get(k, "kicks")), 3000 / 7);
    CHECK_INT(json_integer_value(json_object_get(k, "grains_per_kick")),
              (long long)floor(0.2 * (double)mobile + 0.5));
    CHECK(json_object_get(json_object_get(json_array_get(json_object_get(unperturbed, "angles"), 0),
                                          "run"), "perturbation") == NULL);
    json_t *x = fixture_science(ref), *y = fixture_science(unperturbed);
    CHECK_MSG(!json_equal(x, y), "the sparse kicks changed nothing");
    json_decref(x);
    json_decref(y);
    test_hook_interrupt(params, ref, d_in, 2200, "sparse kicks, inside the window");
  }
  json_decref(ref);
  json_decref(params);
}

int main(void) {
  cr_h5_quiet();
  char *tmp = fixture_tmpdir("test_sweep_resume");
  json_t *params = fixture_params(NULL);
  char d_ref[512], d_in[512], d_pre[512], d_cancel[512];
  snprintf(d_ref, sizeof d_ref, "%s/ref", tmp);
  snprintf(d_in, sizeof d_in, "%s/in-window", tmp);
  snprintf(d_pre, sizeof d_pre, "%s/pre-window", tmp);
  snprintf(d_cancel, sizeof d_cancel, "%s/cancel", tmp);
  json_t *ref;
  cr_error err;
  int rc = fixture_run(params, d_ref, 1, NULL, NULL, NULL, &ref, &err);
  CHECK_MSG(rc == 0, "reference: %s", err.message);
  snprintf(fixture_kept, sizeof fixture_kept, "%s/packing.h5", d_ref);
  fixture_host = &fixture_kept_host;
  json_decref(params);
  params = by_id(fixture_params(NULL));
  if (rc == 0) {
    test_hook_interrupt(params, ref, d_in, 2200, "inside the window");
    test_hook_interrupt(params, ref, d_pre, 800, "before the window");
    test_sparse_resume(ref, tmp);
  }
  /* Cancel needs angles long enough to be caught running: the host sees
  ** progress every 0.2 s at most, and at 10000 steps (about 0.4 s an angle
  ** here) a loaded machine once let angle 1 finish unseen. */
  json_t *slow = by_id(fixture_params(NULL));
  json_object_set_new(slow, "run_steps", json_integer(20000));
  json_object_set_new(slow, "average_last_steps", json_integer(5000));
  char d_slow[512];
  snprintf(d_slow, sizeof d_slow, "%s/slow-ref", tmp);
  json_t *slow_ref;
  /* Two workers: angles do not depend on the scheduling (test_sweep_kind). */
  rc = fixture_run(slow, d_slow, 2, NULL, NULL, NULL, &slow_ref, &err);
  CHECK_MSG(rc == 0, "slow reference: %s", err.message);
  if (rc == 0) test_cancel(slow, slow_ref, d_cancel);
  json_decref(slow_ref);
  json_decref(slow);
  json_decref(ref);
  json_decref(params);
  fixture_host = NULL;
  if (!check_failures) fixture_rmdir(tmp);
  free(tmp);
  return check_report("test_sweep_resume");
}
