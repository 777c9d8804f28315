/*
** sweep_fixture: small dem_sweep specs and helpers shared by the kind tests:
** validate + run through the cr_kind table, a temporary directory, reading a
** dataset back from the result file, comparing two runs' angles bit for bit.
*/
#ifndef TESTS_SWEEP_FIXTURE_H
#define TESTS_SWEEP_FIXTURE_H

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "h5util.h"
#include "sweep_kind.h"
#include "sweep_limits.h"

/* A small sweep: 200 grains in an 8 x 4 d_mean box, softened E, two angles
** (below and well above repose), short runs.  Time step and skin are
** explicit, so that a run from the same packing loaded by id (whose grains
** fix d_min and d_mean) uses the same ones.  extra is spliced into params. */
static inline json_t *fixture_params(const char *extra) {
  char text[4096];
  snprintf(text, sizeof text,
           "{\"grains\": {\"count\": 200, \"diameter_m\": [0.0026, 0.0042]},"
           " \"box\": {\"L_x_d\": 8, \"L_y_d\": 4},"
           " \"contact\": {\"E_Pa\": 5e6, \"damping\": \"tsuji\"},"
           " \"prepare\": {\"settle_s\": 0.12}, \"timestep_s\": 6e-6, \"skin_m\": 0.001,"
           " \"theta_deg\": [10, 35], \"run_steps\": 3000, \"average_last_steps\": 1500,"
           " \"samples\": 20, \"blocks\": 5, \"bins\": 10, \"seed\": 3%s%s}",
           extra && extra[0] ? ", " : "", extra ? extra : "");
  json_error_t jerr;
  json_t *p = json_loads(text, 0, &jerr);
  if (!p) fprintf(stderr, "fixture_params: %s\n", jerr.text);
  return p;
}

static inline char *fixture_tmpdir(const char *name) {
  char *dir = malloc(256);
  snprintf(dir, 256, "/tmp/%s.XXXXXX", name);
  if (!mkdtemp(dir)) {
    free(dir);
    return NULL;
  }
  return dir;
}

static inline void fixture_rmdir(const char *dir) {
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

/* What a test lends the kind, as the daemon does through the registry: the
** host's packing resolver, the limits (NULL: defaults) and a detailed
** progress callback (gets the progress_user). */
static const cr_kind_host *fixture_host;
static const cr_sweep_limits *fixture_limits;
static cr_progress_detail_fn fixture_detail;

/* Validates and runs params; out_dir gets result.h5, checkpoint/ is the work
** directory.  Returns the run's code; *result on success (or partial). */
static inline int fixture_run(const json_t *params, const char *out_dir,
                              int workers, const atomic_int *cancel,
                              cr_progress_fn progress, void *user,
                              json_t **result, cr_error *err) {
  cr_error_clear(err);
  *result = NULL;
  cr_spec_opts opts = {.allow_paths = 0, .config = fixture_limits, .host = fixture_host};
  json_t *canon = cr_kind_dem_sweep.validate(params, NULL, &opts, err);
  if (!canon) return err->code;
  char h5[512], ckpt[512];
  snprintf(h5, sizeof h5, "%s/result.h5", out_dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint", out_dir);
  mkdir(out_dir, 0750);
  mkdir(ckpt, 0750);
  cr_run_ctx ctx = {.progress = progress, .progress_user = user, .cancel = cancel,
                    .threads = workers, .checkpoint_dir = ckpt,
                    .checkpoint_interval_s = 0.2, .progress_detail = fixture_detail,
                    .config = fixture_limits, .host = fixture_host};
  int rc = cr_kind_dem_sweep.run(canon, &ctx, h5, result, err);
  json_decref(canon);
  return rc;
}

/* Runs after a reference that start from its kept packing by id: the same
** packing, and no preparation to pay for again.  Set fixture_kept to the
** reference's DIR/packing.h5 and lend fixture_kept_host. */
static char fixture_kept[600];
static inline int fixture_kept_resolver(void *user, const char *id, char *path, size_t n,
                                        cr_error *err) {
  (void)user;
  (void)id;
  (void)err;
  snprintf(path, n, "%s", fixture_kept);
  return 0;
}
static const cr_kind_host fixture_kept_host = {fixture_kept_resolver, NULL};

/* params with the packing named by id instead of prepared. */
static inline json_t *fixture_by_id(json_t *p) {
  json_object_del(p, "grains");
  json_object_del(p, "box");
  json_object_del(p, "prepare");
  json_object_set_new(p, "packing", json_pack("{s:s}", "id", "ref"));
  return p;
}

/* The angles' measured content, without wall times and resume flags. */
static inline json_t *fixture_science(const json_t *result) {
  json_t *out = json_array();
  size_t i;
  json_t *a;
  json_array_foreach(json_object_get(result, "angles"), i, a) {
    json_t *c = json_deep_copy(a);
    json_object_del(c, "wall_s");
    json_t *run = json_object_get(c, "run");
    if (run) json_object_del(run, "resumed");
    json_array_append_new(out, c);
  }
  return out;
}

/* Reads a 1-D double dataset of the result file; NULL when absent. */
static inline double *fixture_read(const char *h5, const char *dataset, size_t *n) {
  cr_h5_lock();
  hid_t f = cr_h5_open_read(h5);
  double *v = NULL;
  *n = 0;
  if (f >= 0) {
    if (cr_h5_read_doubles(f, dataset, &v, n) != 0) v = NULL;
    H5Fclose(f);
  }
  cr_h5_unlock();
  return v;
}

#endif
