/*
** test_common: small harness for the landscape tests: the shared checks
** (tests/common/check.h: they count failures instead of aborting), a
** scratch directory, and running a spec (JSON text) through a kind's
** validate and run as the daemon will.
*/
#ifndef CR_TEST_COMMON_H
#define CR_TEST_COMMON_H

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "cr_error.h"
#include "flux_fit_kind.h"
#include "landscape_kind.h"

/* A scratch directory, removed (with the files we put in it) at exit. */
static char t_dir[64];
static inline void t_cleanup(void) {
  char cmd[128];
  if (t_dir[0]) {
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", t_dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", t_dir);
  }
}
static inline const char *t_scratch(void) {
  if (!t_dir[0]) {
    snprintf(t_dir, sizeof t_dir, "/tmp/cr_landscape_test.XXXXXX");
    if (!mkdtemp(t_dir)) { perror("mkdtemp"); exit(2); }
    atexit(t_cleanup);
  }
  return t_dir;
}

static inline int t_file_exists(const char *path) { return access(path, F_OK) == 0; }

/* Validates params_text (JSON object text, may be NULL) with preset. */
static inline json_t *t_validate(const cr_kind *kind, const char *params_text,
                                 const char *preset, cr_error *err) {
  cr_error_clear(err);
  json_t *params = NULL;
  if (params_text) {
    json_error_t jerr;
    params = json_loads(params_text, 0, &jerr);
    if (!params) {
      fprintf(stderr, "bad test JSON: %s\n%s\n", jerr.text, params_text);
      exit(2);
    }
  }
  cr_spec_opts opts = {.allow_paths = 0};
  json_t *canonical = kind->validate(params, preset, &opts, err);
  json_decref(params);
  return canonical;
}

/* Validates and runs; returns the result (NULL with *err on failure). */
static inline json_t *t_run_ctx(const cr_kind *kind, const char *params_text,
                                const char *preset, const cr_run_ctx *ctx,
                                const char *h5_name, cr_error *err) {
  json_t *canonical = t_validate(kind, params_text, preset, err);
  if (!canonical) return NULL;
  char path[256];
  snprintf(path, sizeof path, "%s/%s", t_scratch(), h5_name ? h5_name : "run.h5");
  json_t *result = NULL;
  int rc = kind->run(canonical, ctx, path, &result, err);
  json_decref(canonical);
  if (rc) return NULL;
  return result;
}

static inline json_t *t_run(const cr_kind *kind, const char *params_text,
                            const char *preset, cr_error *err) {
  return t_run_ctx(kind, params_text, preset, NULL, NULL, err);
}

static inline double t_num(const json_t *obj, const char *key) {
  const json_t *v = json_object_get(obj, key);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

/* Copies a JSON number array into a malloc'd double array. */
static inline double *t_array(const json_t *obj, const char *key, size_t *n) {
  const json_t *a = json_object_get(obj, key);
  *n = json_array_size(a);
  double *v = malloc((*n ? *n : 1) * sizeof *v);
  for (size_t i = 0; i < *n; i++) v[i] = json_number_value(json_array_get(a, i));
  return v;
}

#endif
