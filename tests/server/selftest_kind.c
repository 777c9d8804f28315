/*
** selftest_kind: the test kinds (see selftest_kind.h).
*/
#include "selftest_kind.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "h5util.h"
#include "kinds.h"
#include "spec_reader.h"
#include "mono_clock.h"

static json_t *selftest_validate(const json_t *params, const char *preset,
                                 const cr_spec_opts *opts, cr_error *err) {
  static const char *const keys[] = {"duration_s", "mode", "n", "fail", NULL};
  static const char *const modes[] = {"sleep", "spin", NULL};
  (void)opts;
  json_t *empty = NULL;
  if (preset && strcmp(preset, "quick") != 0) {
    cr_error_set(err, CR_EINVAL, "preset", "unknown preset \"%.64s\"; known: \"quick\"", preset);
    return NULL;
  }
  if (!params) params = empty = json_object();
  double duration_s;
  long long n;
  int mode, fail;
  int ok = cr_spec_is_object(params, "params", err) == 0 &&
           cr_spec_no_unknown_keys(params, "params", keys, err) == 0 &&
           cr_spec_number(params, "params", "duration_s", 0, 0.05, &duration_s, err) == 0 &&
           cr_rule_range(duration_s, 0, 3600, "params.duration_s", err) == 0 &&
           cr_spec_enum(params, "params", "mode", 0, "sleep", modes, &mode, err) == 0 &&
           cr_spec_integer(params, "params", "n", 0, 8, &n, err) == 0 &&
           cr_rule_range((double)n, 1, 100000, "params.n", err) == 0 &&
           cr_spec_bool(params, "params", "fail", 0, 0, &fail, err) == 0;
  json_decref(empty);
  if (!ok) return NULL;
  return json_pack("{s:f, s:s, s:I, s:b}", "duration_s", duration_s, "mode",
                   modes[mode], "n", (json_int_t)n, "fail", fail);
}

static int write_squares(const char *h5_path, long long n, cr_error *err) {
  double *sq = malloc((size_t)n * sizeof *sq);
  if (!sq) return cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
  for (long long i = 0; i < n; i++) sq[i] = (double)i * (double)i;
  cr_h5_lock();
  hid_t f = cr_h5_create(h5_path);
  int rc = f < 0 ? -1 : 0;
  if (rc == 0) rc = cr_h5_write_doubles(f, "squares", sq, (size_t)n, "1", "i^2 for i < n");
  if (rc == 0) rc = cr_h5_attr_int(f, "n", n);
  if (rc == 0) rc = cr_h5_attr_string(f, "kind", "selftest");
  if (f >= 0 && H5Fclose(f) < 0) rc = -1;
  cr_h5_unlock();
  free(sq);
  return rc < 0 ? cr_error_set(err, CR_EIO, NULL, "cannot write %s", h5_path) : CR_OK;
}

static int selftest_run(const json_t *params, const cr_run_ctx *ctx,
                        const char *h5_path, json_t **result, cr_error *err) {
  double duration_s = json_real_value(json_object_get(params, "duration_s"));
  int spin = strcmp(json_string_value(json_object_get(params, "mode")), "spin") == 0;
  long long n = json_integer_value(json_object_get(params, "n"));
  double t0 = cr_mono_s(), t;
  volatile double sink = 0;
  while ((t = cr_mono_s() - t0) < duration_s) {
    if (cr_run_cancelled(ctx)) return cr_error_set(err, CR_ECANCELLED, NULL, "cancelled");
    cr_run_progress(ctx, t / duration_s, spin ? "spinning" : "sleeping");
    if (spin) {
      for (int i = 0; i < 200000; i++) sink += 1e-9 * i;
    } else {
      struct timespec ts = {0, 5 * 1000 * 1000};
      nanosleep(&ts, NULL);
    }
  }
  if (json_is_true(json_object_get(params, "fail")))
    return cr_error_set(err, CR_ENOSTEADY, "params.fail", "failed on purpose");
  cr_run_progress(ctx, 1.0, "writing");
  int rc = write_squares(h5_path, n, err);
  if (rc != CR_OK) return rc;
  json_t *first = json_array();
  for (long long i = 0; i < n && i < 5; i++) json_array_append_new(first, json_integer(i * i));
  long long sum = (n - 1) * n * (2 * n - 1) / 6;
  *result = json_pack("{s:s, s:I, s:I, s:o, s:f}", "kind", "selftest", "n", (json_int_t)n,
                      "sum_squares", (json_int_t)sum, "first", first, "duration_s",
                      duration_s);
  return *result ? CR_OK : cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
}

/* Its own table, from params and result, to show that a kind needs no edit
** elsewhere for its SQL row (test_http_basic.py reads it). */
static const cr_kind_migration selftest_migrations[] = {
    {1, "selftest summaries",
     "CREATE TABLE selftest_summaries (\n"
     "  job_id INTEGER PRIMARY KEY REFERENCES jobs(id),\n"
     "  mode TEXT,\n"
     "  n INTEGER\n"
     ");\n",
     0},
    {2, "selftest summaries: the sum",
     "ALTER TABLE selftest_summaries ADD COLUMN sum_squares INTEGER;\n", 0},
};

static const cr_kind_column selftest_cols[] = {
    {"mode", CR_COL_PARAMS, "mode"},
    {"n", CR_COL_RESULT, "n"},
    {"sum_squares", CR_COL_RESULT, "sum_squares"},
};

static const cr_kind_tables selftest_tables = {
    selftest_migrations, 2, "selftest_summaries", selftest_cols, 3, NULL, 0};

static void selftest_format(const json_t *result, FILE *out) {
  fprintf(out, "selftest result: n %lld, sum of squares %lld\n",
          (long long)json_integer_value(json_object_get(result, "n")),
          (long long)json_integer_value(json_object_get(result, "sum_squares")));
}

const cr_kind selftest_kind = {.name = "selftest",
                               .validate = selftest_validate,
                               .run = selftest_run,
                               .tables = &selftest_tables,
                               .format_result = selftest_format};

static json_t *cli_validate(const json_t *params, const char *preset,
                            const cr_spec_opts *opts, cr_error *err) {
  static const char *const keys[] = {"input", NULL};
  (void)preset;
  if (cr_spec_is_object(params, "params", err) < 0 ||
      cr_spec_no_unknown_keys(params, "params", keys, err) < 0)
    return NULL;
  const json_t *in = json_object_get(params, "input");
  if (!json_is_string(in)) {
    cr_error_set(err, CR_EINVAL, "params.input", "must be a file name");
    return NULL;
  }
  if (!opts || !opts->allow_paths) {
    cr_error_set(err, CR_EINVAL, "params.input", "file paths are accepted only by `creepd run`");
    return NULL;
  }
  char path[4096];
  const char *name = json_string_value(in);
  snprintf(path, sizeof path, "%s/%s", name[0] == '/' || !opts->base_dir ? "" : opts->base_dir,
           name);
  const char *full = name[0] == '/' ? name : path;
  json_error_t jerr;
  json_t *numbers = json_load_file(full, 0, &jerr);
  if (!json_is_array(numbers)) {
    json_decref(numbers);
    cr_error_set(err, CR_EINVAL, "params.input", "cannot read a JSON array from %s", full);
    return NULL;
  }
  return json_pack("{s:s, s:o}", "input", full, "numbers", numbers);
}

static int cli_run(const json_t *params, const cr_run_ctx *ctx, const char *h5_path,
                   json_t **result, cr_error *err) {
  (void)ctx;
  const json_t *numbers = json_object_get(params, "numbers");
  double sum = 0;
  for (size_t i = 0; i < json_array_size(numbers); i++)
    sum += json_number_value(json_array_get(numbers, i));
  int rc = write_squares(h5_path, 1, err);
  if (rc != CR_OK) return rc;
  *result = json_pack("{s:s, s:f}", "kind", "selftest_cli", "sum", sum);
  return *result ? CR_OK : cr_error_set(err, CR_ENOMEM, NULL, "out of memory");
}

const cr_kind selftest_cli_kind = {.name = "selftest_cli", .validate = cli_validate, .run = cli_run};

void selftest_register_kinds(void) {
  kinds_register(&selftest_kind, 0);
  kinds_register(&selftest_cli_kind, KIND_CLI_ONLY);
}
