/*
** test_json_oom: every jansson allocation of a landscape and a flux_fit
** run (validate, run, result JSON) fails in turn, through jansson's own
** allocator hook.  Each such run must fail with an error code, or succeed
** with the very result of an unfailed run: never a half-built result, a
** crash, or (in the ASan build) a leak.
*/
#include "json_fail.h"
#include "test_common.h"

/* Drops the members that measure the run rather than its result. */
static void drop_wall_times(json_t *v) {
  if (json_is_object(v)) {
    json_object_del(v, "wall_time_s");
    const char *key;
    json_t *m;
    json_object_foreach(v, key, m) drop_wall_times(m);
  } else if (json_is_array(v)) {
    for (size_t i = 0; i < json_array_size(v); i++) drop_wall_times(json_array_get(v, i));
  }
}

/* Validate and run with allocation k failing (0: none); the result or NULL. */
static json_t *run_failing(const cr_kind *kind, const json_t *params, long k,
                           const char *h5, cr_error *err) {
  cr_error_clear(err);
  json_fail_arm(k);
  cr_spec_opts opts = {.allow_paths = 0};
  json_t *canonical = kind->validate(params, NULL, &opts, err);
  json_t *result = NULL;
  if (canonical) {
    int rc = kind->run(canonical, NULL, h5, &result, err);
    if (rc) {
      CHECK_MSG(result == NULL, "allocation %ld: run failed (%d) but left a result", k, rc);
      json_decref(result);
      result = NULL;
    }
  }
  json_decref(canonical);
  json_fail_disarm();
  return result;
}

static void every_allocation(const cr_kind *kind, const char *params_text) {
  json_t *params = json_loads(params_text, 0, NULL);
  CHECK(params != NULL);
  if (!params) return;
  char h5[256];
  snprintf(h5, sizeof h5, "%s/%s.h5", t_scratch(), kind->name);
  cr_error err;
  json_t *want = run_failing(kind, params, 0, h5, &err);
  CHECK_MSG(want != NULL, "%s: the unfailed run fails: %s", kind->name, err.message);
  if (!want) {
    json_decref(params);
    return;
  }
  drop_wall_times(want);
  long k, errors = 0;
  for (k = 1;; k++) {
    json_t *got = run_failing(kind, params, k, h5, &err);
    int hit = json_fail_hit;
    if (got) {
      drop_wall_times(got);
      CHECK_MSG(json_equal(got, want), "%s: allocation %ld failed, yet the run "
                "succeeded with another result", kind->name, k);
      json_decref(got);
    } else {
      errors++;
      CHECK_MSG(err.code != CR_OK && err.message[0],
                "%s: allocation %ld: no result and no error", kind->name, k);
    }
    if (!hit) break; /* the run made fewer than k allocations: all tried */
  }
  printf("%s: %ld allocations failed in turn, %ld gave an error\n", kind->name, k - 1,
         errors);
  CHECK_MSG(errors > 10, "%s: only %ld failed allocations gave an error", kind->name, errors);
  json_decref(want);
  json_decref(params);
}

int main(void) {
  json_fail_install();
  /* Small but complete: snapshots, the exact steady state, a field
  ** comparison (z and S), and a schedule of two phases. */
  every_allocation(&cr_kind_landscape,
                   "{\"length_m\": 40, \"cells\": 16, \"schedule\": ["
                   "{\"duration_yr\": 2e4, \"uplift_m_per_yr\": 2e-4},"
                   "{\"duration_yr\": 2e4, \"uplift_m_per_yr\": 1e-4}],"
                   "\"flux_law\": {\"type\": \"linear\", \"D\": 0.01},"
                   "\"snapshots_yr\": [1e4, 3e4],"
                   "\"observed\": {\"x_m\": [5, 20, 35], \"z_m\": [1, 0.8, 0.2],"
                   "\"S\": [0.01, 0.02, 0.05]}}");
  /* Both laws, the collapse and the curves. */
  every_allocation(&cr_kind_flux_fit,
                   "{\"S\": [0.1, 0.2, 0.3, 0.4, 0.6, 0.7], \"q\": [1, 2, 3, 4, 5, 6]}");
  return check_report("test_json_oom");
}
