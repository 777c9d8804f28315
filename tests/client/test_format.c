/*
** test_format: creepctl's printed summaries on canned server JSON (data/):
** job status, the job table, error envelopes, per-kind result summaries,
** durations and timestamps.  Lines are compared exactly where users or
** scripts read them.
*/
#include <math.h>

#include "check.h"
#include "format.h"
#include "result_format.h"
#include "selftest_kind.h"

static const char *data_dir;

static json_t *load(const char *name) {
  char path[1024];
  json_error_t jerr;
  snprintf(path, sizeof path, "%s/%s", data_dir, name);
  json_t *v = json_load_file(path, 0, &jerr);
  if (!v) {
    fprintf(stderr, "cannot load %s: %s (line %d)\n", path, jerr.text, jerr.line);
    exit(2);
  }
  return v;
}

/* Runs fn into a string; caller frees. */
typedef struct { char *buf; size_t len; FILE *f; } capture;
static FILE *cap_open(capture *c) { c->f = open_memstream(&c->buf, &c->len); return c->f; }
static char *cap_close(capture *c) { fclose(c->f); return c->buf; }

/* creepctl's summary of result r (kind NULL: taken from r); caller frees.
** Takes r's reference. */
static char *format_text(const char *kind, json_t *r) {
  capture c;
  ctl_format_result(cap_open(&c), kind, r);
  json_decref(r);
  return cap_close(&c);
}

/* The summary of the result in the data file name. */
static char *format_file(const char *name, const char *kind) {
  return format_text(kind, load(name));
}

static void test_duration_and_time(void) {
  char b[64];
  ctl_format_duration(b, sizeof b, 0); CHECK_STR(b, "0s");
  ctl_format_duration(b, sizeof b, 44.6); CHECK_STR(b, "45s");
  ctl_format_duration(b, sizeof b, 200); CHECK_STR(b, "3m20s");
  ctl_format_duration(b, sizeof b, 7500); CHECK_STR(b, "2h05m");
  ctl_format_duration(b, sizeof b, 3 * 86400 + 4 * 3600 + 59); CHECK_STR(b, "3d04h");
  ctl_format_duration(b, sizeof b, -1); CHECK_STR(b, "--");
  ctl_format_duration(b, sizeof b, NAN); CHECK_STR(b, "--");
  json_t *t = json_integer(1714566896);
  ctl_format_time(b, sizeof b, t); CHECK_STR(b, "2024-05-01T12:34:56Z");
  json_decref(t);
  t = json_string("2024-05-01T12:34:56.789Z");
  ctl_format_time(b, sizeof b, t); CHECK_STR(b, "2024-05-01T12:34:56.789Z");
  json_decref(t);
  ctl_format_time(b, sizeof b, json_null()); CHECK_STR(b, "-");
  ctl_format_time(b, sizeof b, NULL); CHECK_STR(b, "-");
  t = json_real(0.1);
  ctl_format_number(b, sizeof b, t); CHECK_STR(b, "0.1");
  json_decref(t);
  t = json_integer(123456789012LL);
  ctl_format_number(b, sizeof b, t); CHECK_STR(b, "123456789012");
  json_decref(t);
}

static void test_job(void) {
  capture c;
  json_t *job = load("job_running.json");
  ctl_format_job(cap_open(&c), job);
  char *s = cap_close(&c);
  CHECK_STR(s,
            "job 12: landscape \"ocr-fig5\"\n"
            "  state        running, 42.1% (eta 3m20s) t = 8.43e6 yr\n"
            "  priority     0\n"
            "  created      2024-05-01T12:34:56.789Z\n"
            "  started      2024-05-01T12:34:57.001Z\n"
            "  finished     -\n"
            "  spec hash    5d41402abc4b2a76b9719d911017c592aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\n");
  free(s);
  ctl_format_job_line(cap_open(&c), job);
  s = cap_close(&c);
  CHECK_STR(s, "job 12 landscape: running 42.1% (eta 3m20s) t = 8.43e6 yr\n");
  free(s);
  json_decref(job);

  job = load("job_failed.json");
  ctl_format_job(cap_open(&c), job);
  s = cap_close(&c);
  CHECK_HAS(s, "job 13: landscape\n  state        failed\n  priority     5\n");
  CHECK_HAS(s, "  finished     2024-05-01T12:00:02.500Z\n");
  CHECK_HAS(s, "  error        no_steady_state: params.flux_law.S_c: the profile cannot be held below S_c\n"
               "  field        params.flux_law.S_c\n");
  CHECK(!strstr(s, "result"));
  free(s);
  ctl_format_job_error(cap_open(&c), json_object_get(job, "error"));
  s = cap_close(&c);
  CHECK_STR(s, "no_steady_state: params.flux_law.S_c: the profile cannot be held below S_c\n"
               "field: params.flux_law.S_c\n");
  free(s);
  json_decref(job);

  job = load("job_reused.json");
  ctl_format_job(cap_open(&c), job);
  s = cap_close(&c);
  CHECK_HAS(s, "  created      2024-05-01T12:34:56Z\n");
  CHECK_HAS(s, "  reused from  job 9 (identical spec)\n");
  CHECK_HAS(s, "  result       /v1/jobs/14/result\n  result.h5    /v1/jobs/14/result.h5\n");
  free(s);
  json_decref(job);
}

static void test_table(void) {
  capture c;
  json_t *page = load("list_page.json");
  ctl_format_job_table(cap_open(&c), page);
  char *s = cap_close(&c);
  CHECK_STR(s,
            "      ID  STATE      KIND         PROGRESS  CREATED                   NAME\n"
            "      14  succeeded  flux_fit         100%  2024-05-01T12:40:00.000Z  fit\n"
            "      12  running    landscape       42.1%  2024-05-01T12:34:56.789Z  ocr-fig5\n"
            "       3  queued     dem_sweep              2024-05-01T11:00:00.000Z  \n");
  free(s);
  json_decref(page);
  json_t *empty = json_pack("{s:[],s:n}", "jobs", "next_cursor");
  ctl_format_job_table(cap_open(&c), empty);
  s = cap_close(&c);
  CHECK_STR(s, "no jobs\n");
  free(s);
  json_decref(empty);
}

static void test_http_error(void) {
  capture c;
  const char *env = "{\"error\": {\"code\": \"validation_failed\", \"message\": \"params.flux_law.beta: must be > 0, got -1\", \"field\": \"params.flux_law.beta\"}}";
  ctl_format_http_error(cap_open(&c), 422, env, strlen(env));
  char *s = cap_close(&c);
  CHECK_STR(s, "creepctl: server answered 422 validation_failed: params.flux_law.beta: must be > 0, got -1\n"
               "creepctl: field: params.flux_law.beta\n");
  free(s);
  const char *nofield = "{\"error\": {\"code\": \"conflict\", \"message\": \"job 4 is succeeded\"}}";
  ctl_format_http_error(cap_open(&c), 409, nofield, strlen(nofield));
  s = cap_close(&c);
  CHECK_STR(s, "creepctl: server answered 409 conflict: job 4 is succeeded\n");
  free(s);
  ctl_format_http_error(cap_open(&c), 502, "<html>Bad gateway</html>", 24);
  s = cap_close(&c);
  CHECK_STR(s, "creepctl: server answered 502: <html>Bad gateway</html>\n");
  free(s);
  ctl_format_http_error(cap_open(&c), 500, "", 0);
  s = cap_close(&c);
  CHECK_STR(s, "creepctl: server answered 500\n");
  free(s);
}

static void test_landscape(void) {
  char *s = format_file("result_landscape.json", "landscape");
  /* exact relief is 30.0 - 4.5 = 25.5 m; final 30.5 m is (30.5-25.5)/25.5 = +19.6% */
  CHECK_STR(s,
            "landscape result\n"
            "  final time           2e+07 yr\n"
            "  cells                4\n"
            "  relief               30.5 m\n"
            "  max gradient         1.35\n"
            "  x_c (S > S_c from)   20 m\n"
            "  steady               yes\n"
            "  exact steady state   relief 25.5 m (final is +19.6%)\n"
            "  mass-balance error   1.25e-12\n"
            "  steps                1234 (5 rejected)\n"
            "  snapshots            3 at t = 1e+05, 1e+06, 2e+07 yr\n");
  free(s);
  s = format_file("result_landscape_nosteady.json", NULL); /* kind taken from the result */
  CHECK_HAS(s, "  x_c (S > S_c from)   none: S stays below S_c\n");
  CHECK_HAS(s, "  steady               no\n");
  CHECK_HAS(s, "  exact steady state   none: the law has no steady state here\n");
  CHECK_HAS(s, "  snapshots            0\n");
  free(s);
  /* a real `creepd run` result of the ocr-fig5 preset */
  s = format_file("result_landscape_ocr.json", "landscape");
  CHECK_STR(s,
            "landscape result (glassy law, implicit scheme)\n"
            "  final time           20000000 yr\n"
            "  cells                40\n"
            "  relief               20.1019 m\n"
            "  max gradient         0.65201 (S_c 0.5)\n"
            "  x_c (S > S_c from)   13.1864 m\n"
            "  steady               yes (max dz/dt 5.8e-17 m/yr)\n"
            "  exact steady state   final differs by max 8e-15 in S (relative), 1.1e-14 m in z\n"
            "  mass-balance error   -2.18847e-16\n"
            "  steps                316 (71 rejected)\n"
            "  snapshots            3 at t = 1e+05, 1e+06, 2e+07 yr\n");
  free(s);
  s = format_text("landscape", json_pack("{s:s,s:{s:[i,i],s:i}}", "kind", "landscape", "final",
                                         "x_m", 1, 2, "stride", 500));
  CHECK_HAS(s, "  profile points       2 (every 500 cells)\n");
  free(s);
}

static void test_flux_fit(void) {
  char *s = format_file("result_flux_fit.json", "flux_fit");
  CHECK_STR(s,
            "flux_fit result: 40 points, uncertainties from q_err, creep form zero_at_flat\n"
            "glassy fit (converged, chi2/dof 1.13)\n"
            "  S_c                  0.513 ± 0.012\n"
            "  q_sc                 0.000111 ± 4e-06 m^2/yr\n"
            "  A                    9010 ± ? (not identifiable)\n"
            "  beta                 1.5 ± 0.08\n"
            "  rms log residual     0.031\n"
            "nonlinear fit (NOT converged, chi2/dof 2.05)\n"
            "  K                    0.0021 ± 0.0003 m^2/yr\n"
            "  S_c                  1.25 (fixed)\n"
            "  rms log residual     0.2\n"
            "linear fit failed: too few points with S > 0\n"
            "collapse: 3 points (S/S_c, q/q_sc), scaled by the glassy fit\n");
  free(s);
}

static void test_dem_sweep(void) {
  char *s = format_file("result_dem_sweep.json", "dem_sweep");
  CHECK_STR(s,
            "dem_sweep result: 2 angles\n"
            "  theta_deg     perturb_m       z_c_m   u_x(z_c) m/s      mu_c surface u_x m/s\n"
            "         20             0      0.0123        1.5e-06     0.431           2e-05\n"
            "         26         1e-05      0.0201       0.000325    0.4402           0.125\n"
            "collapse (u_x/u_x(z_c) vs mu/mu_c)\n"
            "  flow exponent beta   1.62 ± 0.11\n"
            "  mu_c                 0.437\n"
            "  points               3\n"
            "  repose angle         25.5 deg\n");
  free(s);
}

/* The field comparison's RMSEs, and why one is missing. */
static void test_landscape_field(void) {
  json_t *r = json_pack("{s:s, s:n, s:s, s:{s:i, s:f, s:n, s:s}}", "kind", "landscape", "x_c_m",
                        "x_c_m_reason", "the linear law has no critical gradient S_c",
                        "field_comparison", "points", 3, "rmse_z_m", 0.5, "rmse_S", "rmse_S_reason",
                        "params.observed gives no S");
  char *s = format_text("landscape", r);
  CHECK_HAS(s, "  x_c (S > S_c from)   none: the linear law has no critical gradient S_c\n");
  CHECK_HAS(s, "  observed points      3\n  RMSE elevation       0.5 m\n"
               "  RMSE gradient        - (params.observed gives no S)\n");
  free(s);
}

/* A null beside its reason: the summary says why (issue 18). */
static void test_dem_sweep_reasons(void) {
  json_t *r = json_pack(
      "{s:s, s:[{s:f, s:f, s:n, s:s, s:n, s:n, s:f, s:b}],"
      " s:{s:n, s:s, s:n, s:s, s:[]}}",
      "kind", "dem_sweep", "angles", "theta_deg", 20.0, "perturbation_m", 0.0, "z_c_m",
      "z_c_m_reason", "no creep-flow transition", "u_x_c_m_s", "mu_c", "surface_u_x_m_s",
      1e-6, "flowing", 0, "collapse", "beta", "beta_reason", "none of the 1 angle run showed a "
      "creep-flow transition (z_c), so the collapse has no points", "mu_c", "mu_c_reason",
      "none of the 1 angle run showed a creep-flow transition (z_c)", "points");
  char *s = format_text("dem_sweep", r);
  CHECK_HAS(s, "  theta 20: z_c, u_x(z_c), mu_c -: no creep-flow transition\n");
  CHECK_HAS(s, "  flow exponent beta   - (none of the 1 angle run showed a creep-flow transition (z_c), "
               "so the collapse has no points)\n");
  CHECK_HAS(s, "  mu_c                 - (none of the 1 angle run showed a creep-flow transition (z_c))\n");
  free(s);
  json_t *o = json_pack("{s:n, s:f}", "beta", "mu_c", 0.4);
  int ok = 1;
  cr_result_reason_if_null(o, "beta", "why", &ok);
  cr_result_reason_if_null(o, "mu_c", "not null: no reason", &ok);
  cr_result_reason_if_null(o, "absent", "absent: no reason", &ok);
  CHECK(ok);
  CHECK_STR(json_string_value(json_object_get(o, "beta_reason")), "why");
  CHECK(json_object_get(o, "mu_c_reason") == NULL && json_object_get(o, "absent_reason") == NULL);
  json_decref(o);
}

/* The creep fit, the repose angle, theta_start and a sigma: each missing
** value is printed with the reason the result gives for it. */
static void test_more_reasons(void) {
  json_t *r = json_pack(
      "{s:s, s:[], s:n, s:s, s:{s:n, s:s, s:n, s:s, s:{s:n, s:s}, s:{s:s, s:n, s:s}}}",
      "kind", "dem_sweep", "angles", "repose_angle_deg", "repose_angle_deg_reason",
      "none of the 1 finished angle has a surface flow layer", "collapse", "beta",
      "beta_reason", "b", "mu_c", "mu_c_reason", "m", "creep_fit", "k", "k_reason",
      "the creep branch holds 1 collapse point", "hysteresis", "chain", "up",
      "theta_start_deg", "theta_start_deg_reason", "none of the 2 finished angles flows");
  char *s = format_text("dem_sweep", r);
  CHECK_HAS(s, "  creep exponent k     - (the creep branch holds 1 collapse point)\n");
  CHECK_HAS(s, "  theta_start (up chain) not reached: none of the 2 finished angles flows\n");
  CHECK_HAS(s, "  repose angle         not reached: none of the 1 finished angle has a surface "
               "flow layer\n");
  free(s);
  r = json_pack("{s:s, s:[{s:f, s:n, s:s, s:n, s:n, s:n, s:s}], s:{s:n, s:n, s:{s:f, s:f}}}",
                "kind", "dem_sweep", "angles", "theta_deg", 20.0, "mu_c", "mu_c_reason",
                "no stress ratio mu at z_c", "z_c_m", "u_x_c_m_s", "surface_u_x_m_s",
                "surface_u_x_m_s_reason", "too few grains", "collapse", "beta", "mu_c",
                "creep_fit", "k", 3.5, "k_err", 0.25);
  s = format_text("dem_sweep", r);
  CHECK_HAS(s, "  creep exponent k     3.5 ± 0.25\n");
  CHECK_HAS(s, "  theta 20: mu_c -: no stress ratio mu at z_c\n");
  CHECK_HAS(s, "  theta 20: surface u_x -: too few grains\n");
  free(s);
  r = json_pack("{s:s, s:{s:{s:b, s:b, s:[s], s:[s], s:{s:f}, s:{s:n}, s:{s:s}}}}", "kind",
                "flux_fit", "fits", "nonlinear", "ok", 1, "converged", 1, "param_names", "K",
                "param_units", "m^2/yr", "params", "K", 0.002, "sigma", "K", "sigma_reason",
                "K", "not identifiable: the data do not constrain every free parameter");
  s = format_text("flux_fit", r);
  CHECK_HAS(s, "  K                    0.002 m^2/yr ± ? (not identifiable: the data do not "
               "constrain every free parameter)\n");
  free(s);
}

static void test_unknown_kind(void) {
  char *s = format_text("mystery", json_pack("{s:s,s:{s:f}}", "kind", "mystery", "x", "y", 0.5));
  CHECK_STR(s, "{\n  \"kind\": \"mystery\",\n  \"x\": {\n    \"y\": 0.5\n  }\n}\n");
  free(s);
}

/* A kind creepctl was never told of (the test daemon's selftest kind,
** registered as a kind's one registry line would): its own summary. */
static void test_registered_kind(void) {
  selftest_register_kinds();
  char *s = format_text("selftest", json_pack("{s:s,s:i,s:i}", "kind", "selftest", "n", 7,
                                              "sum_squares", 91));
  CHECK_STR(s, "selftest result: n 7, sum of squares 91\n");
  free(s);
}

int main(int argc, char **argv) {
  data_dir = argc > 1 ? argv[1] : "data";
  test_duration_and_time();
  test_job();
  test_table();
  test_http_error();
  test_landscape();
  test_flux_fit();
  test_dem_sweep();
  test_dem_sweep_reasons();
  test_more_reasons();
  test_landscape_field();
  test_unknown_kind();
  test_registered_kind();
  return check_report("test_format");
}
