/*
** test_json_oom: the job object (job_json.c) and the error envelope
** (http_errors.c) with every jansson allocation failing in turn, through
** jansson's allocator hook: each attempt gives NULL or the very object of
** an unfailed call, never a job with a member silently missing.
*/
#include <jansson.h>
#include <stdlib.h>

#include "check.h"
#include "json_fail.h"
#include "http_errors.h"
#include "job_json.h"

typedef json_t *(*build_fn)(const void *arg);

/* Tries build with allocation 1, 2, ... failing until one call makes
** fewer allocations than that; returns how many were tried. */
static long every_allocation(const char *what, build_fn build, const void *arg) {
  json_t *want = build(arg);
  CHECK_MSG(want != NULL, "%s: the unfailed call fails", what);
  long k;
  for (k = 1; want; k++) {
    json_fail_arm(k);
    json_t *got = build(arg);
    json_fail_disarm();
    CHECK_MSG(!got || json_equal(got, want), "%s: allocation %ld failed, yet a different "
              "object came back", what, k);
    json_decref(got);
    if (!json_fail_hit) break;
  }
  json_decref(want);
  return k - 1;
}

static json_t *job_full(const void *arg) { return job_to_json(arg, 1); }
static json_t *job_short(const void *arg) { return job_to_json(arg, 0); }
static json_t *error_body(const void *arg) {
  (void)arg;
  return json_error_body("invalid_params", "must be positive", "params.cells");
}

int main(void) {
  json_fail_install();
  job_row r = {0};
  r.id = 42;
  snprintf(r.kind, sizeof r.kind, "dem_sweep");
  r.name = "oom";
  r.state = JOB_FAILED;
  r.progress_fraction = 0.5;
  snprintf(r.progress_message, sizeof r.progress_message, "failed");
  r.has_eta = 1;
  r.eta_s = 3;
  r.created_at_ms = 1700000000000;
  r.started_at_ms = 1700000001000;
  r.finished_at_ms = 1700000002000;
  snprintf(r.spec_hash, sizeof r.spec_hash, "%064d", 7);
  snprintf(r.error_code, sizeof r.error_code, "invalid_params");
  r.error_message = "theta_deg must be below 90";
  snprintf(r.error_field, sizeof r.error_field, "params.theta_deg");
  r.reused_from = 7;
  r.progress_detail = "{\"phase\": \"angles\", \"angles\": [{\"theta_deg\": 10}], "
                      "\"fraction\": 0.9}";
  r.spec = "{\"kind\": \"dem_sweep\", \"params\": {\"seed\": 3}}";
  r.params = "{\"seed\": 3, \"theta_deg\": [10, 35]}";
  long n = every_allocation("job_to_json full", job_full, &r);
  CHECK_MSG(n > 20, "job_to_json full: only %ld allocations", n);
  n = every_allocation("job_to_json", job_short, &r);
  CHECK_MSG(n > 10, "job_to_json: only %ld allocations", n);
  n = every_allocation("json_error_body", error_body, NULL);
  CHECK_MSG(n > 3, "json_error_body: only %ld allocations", n);
  /* The detail's own fraction loses to the plain one. */
  json_t *j = job_to_json(&r, 0);
  CHECK(j && json_real_value(json_object_get(json_object_get(j, "progress"), "fraction")) == 0.5);
  json_decref(j);
  return check_report("test_json_oom");
}
