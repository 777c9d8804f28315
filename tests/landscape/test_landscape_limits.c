/*
** test_landscape_limits: the landscape kind's cost limits (issue 15), as
** the daemon hands them to validate (configure, then cr_spec_opts.config).
**   1. 1e6 cells, explicit, 1e10 yr, max_steps 1e12 (years of compute):
**      422 on params.solver.max_steps naming the estimate and the limit;
**   2. 100,000 cells x 100 snapshots at full resolution (once a 678 MB
**      result.json): 422 on params.snapshots_yr naming the estimate;
**      the same with the default result_max_points (strided) is accepted,
**      but not under a server limit of 1 MiB, nor when result.h5 would
**      exceed landscape_max_result_h5_bytes;
**   3. the settings: a lower landscape_max_cell_steps refuses a job the
**      default accepts; a limit that is not a number refuses configure.
*/
#include "test_common.h"

static json_t *validate_with(const char *settings_text, const char *params_text,
                             const char *preset, cr_error *err) {
  json_error_t jerr;
  json_t *settings = settings_text ? json_loads(settings_text, 0, &jerr) : NULL;
  json_t *params = json_loads(params_text, 0, &jerr);
  char note[256];
  cr_error_clear(err);
  void *config = cr_kind_landscape.configure(settings, note, sizeof note, err);
  json_t *canonical = NULL;
  if (config) {
    cr_spec_opts opts = {.config = config};
    canonical = cr_kind_landscape.validate(params, preset, &opts, err);
    cr_kind_landscape.config_free(config);
  }
  json_decref(settings);
  json_decref(params);
  return canonical;
}

static void refused(const char *settings, const char *params, const char *preset,
                    const char *field, const char *words) {
  cr_error err;
  json_t *c = validate_with(settings, params, preset, &err);
  CHECK_MSG(!c && err.code == CR_EINVAL, "accepted: %s", params);
  CHECK_STR(err.field, field);
  CHECK_HAS(err.message, words);
  json_decref(c);
}

static void accepted(const char *settings, const char *params, const char *preset) {
  cr_error err;
  json_t *c = validate_with(settings, params, preset, &err);
  CHECK_MSG(c != NULL, "refused: %s", err.message);
  json_decref(c);
}

/* {"cells": cells, "snapshots_yr": [100 times], extra} */
static void snapshots_spec(char *out, size_t n, long cells, const char *extra) {
  int w = snprintf(out, n, "{\"cells\": %ld, %s \"snapshots_yr\": [", cells, extra);
  for (int k = 0; k < 100; k++)
    w += snprintf(out + w, n - (size_t)w, "%s%g", k ? ", " : "", 1e5 * (k + 1));
  snprintf(out + w, n - (size_t)w, "]}");
}

int main(void) {
  refused(NULL,
          "{\"length_m\": 100, \"cells\": 1000000, \"scheme\": \"explicit\","
          " \"schedule\": [{\"duration_yr\": 1e10, \"uplift_m_per_yr\": 1e-4}],"
          " \"flux_law\": {\"type\": \"linear\", \"D\": 0.01},"
          " \"solver\": {\"max_steps\": 1000000000000}}",
          NULL, "params.solver.max_steps",
          "1000000 cells x 1000000000000 steps = 1e+18 cell-steps exceeds this server's "
          "limit of 1e+13 cell-steps (landscape_max_cell_steps)");
  static char spec[4096];
  snapshots_spec(spec, sizeof spec, 100000,
                 "\"result_max_points\": 2000001, \"solver\": {\"max_steps\": 10000000},");
  refused(NULL, spec, "ocr-fig5", "params.snapshots_yr",
          "estimated result.json of 1.326e+09 bytes (102 profiles");
  snapshots_spec(spec, sizeof spec, 100000, "\"solver\": {\"max_steps\": 10000000},");
  accepted(NULL, spec, "ocr-fig5");
  refused("{\"landscape_max_result_json_bytes\": 1048576}", spec, "ocr-fig5",
          "params.snapshots_yr", "landscape_max_result_json_bytes");
  refused("{\"landscape_max_result_h5_bytes\": 1048576}", spec, "ocr-fig5",
          "params.snapshots_yr", "estimated result.h5 of 2.464e+08 bytes");
  accepted(NULL, "{}", "ocr-fig5");
  refused("{\"landscape_max_cell_steps\": 1000}", "{}", "ocr-fig5", "params.solver.max_steps",
          "limit of 1000 cell-steps");
  cr_error err;
  char note[128];
  json_t *bad = json_pack("{s:s}", "landscape_max_cell_steps", "lots");
  cr_error_clear(&err);
  CHECK(cr_kind_landscape.configure(bad, note, sizeof note, &err) == NULL);
  CHECK_STR(err.field, "landscape_max_cell_steps");
  json_decref(bad);
  return check_report("test_landscape_limits");
}
