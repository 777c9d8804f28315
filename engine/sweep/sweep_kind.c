/*
** sweep_kind: the cr_kind adapter of dem_sweep (see sweep_kind.h).
*/
#include "sweep_kind.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep_packing.h"
#include "sweep_run.h"
#include "sweep_spec.h"

/* Reads, resolves the packing's geometry and derives: a spec ready to run. */
static int read_full(const json_t *params, const cr_spec_opts *opts,
                     cr_sweep_spec *s, cr_error *err) {
  cr_sweep_limits lim;
  cr_sweep_limits_get(opts ? opts->config : NULL, &lim);
  if (cr_sweep_spec_read(params, opts, &lim, s, err) < 0) return -1;
  cr_sweep_geometry g;
  int rc = 0;
  if (s->packing == CR_SWEEP_PACKING_PREPARE) {
    cr_sweep_spec_planned_geometry(s, &g);
  } else {
    /* a stored packing (id) is sized from its summary: validation runs on an
    ** HTTP thread and must not read millions of grains */
    int by_id = s->packing == CR_SWEEP_PACKING_ID;
    rc = cr_sweep_packing_path(s, opts ? opts->host : NULL, err);
    if (rc == 0)
      rc = cr_sweep_packing_geometry_of_file(
          s->packing_path, by_id ? "params.packing.id" : "params.packing.file", by_id,
          &g, err);
  }
  if (rc == 0) rc = cr_sweep_spec_derive(s, &g, &lim, err);
  if (rc) {
    cr_sweep_spec_free(s);
    return -1;
  }
  return 0;
}

/* A preset is laid under the params and then read like any spec: one
** reader, one set of rules. */
static json_t *sweep_validate(const json_t *params, const char *preset,
                              const cr_spec_opts *opts, cr_error *err) {
  json_t *merged = cr_sweep_apply_preset(params, preset, err);
  if (!merged) return NULL;
  cr_sweep_spec s;
  int rc = read_full(merged, opts, &s, err);
  json_decref(merged);
  if (rc < 0) return NULL;
  json_t *canon = cr_sweep_spec_to_json(&s);
  cr_sweep_spec_free(&s);
  if (!canon) cr_error_set(err, CR_ENOMEM, "", "out of memory");
  return canon;
}

static int sweep_run_kind(const json_t *params, const cr_run_ctx *ctx,
                          const char *h5_path, json_t **result, cr_error *err) {
  *result = NULL;
  /* Canonical params: a file packing, if any, is already a resolved path. */
  cr_spec_opts opts = {.allow_paths = 1,
                       .config = ctx ? ctx->config : NULL,
                       .host = ctx ? ctx->host : NULL};
  cr_sweep_spec s;
  if (read_full(params, &opts, &s, err) < 0) return err->code ? (int)err->code : CR_EINVAL;
  json_t *canon = cr_sweep_spec_to_json(&s);
  int rc = canon ? cr_sweep_run(&s, canon, ctx, h5_path, result, err)
                 : cr_error_set(err, CR_ENOMEM, "", "out of memory");
  json_decref(canon);
  cr_sweep_spec_free(&s);
  return rc;
}

/* One worker slot per (theta, amplitude) run; with tilt.chain one per
** amplitude (a chain's angles run one after another). */
static int sweep_units(const json_t *params) {
  size_t theta = json_array_size(json_object_get(params, "theta_deg"));
  size_t amp = json_array_size(json_object_get(params, "perturbation_m"));
  int chained = json_object_get(json_object_get(params, "tilt"), "chain") != NULL;
  size_t runs = (chained || !theta ? 1 : theta) * (amp ? amp : 1);
  return runs > 4096 ? 4096 : (int)runs;
}

/* A packing the sweep prepared (RESULT_DIR/packing.h5) becomes one of the
** daemon's packings; one named by id or file is a copy of a known one. */
static void sweep_after_success(const json_t *result, const cr_kind_keep *keep) {
  const json_t *source = json_object_get(json_object_get(result, "packing"), "source");
  if (keep->packing && json_is_string(source) &&
      strcmp(json_string_value(source), "prepared") == 0)
    keep->packing(keep->user, "packing.h5");
}

static void *sweep_configure(const json_t *settings, char *note, size_t note_size,
                             cr_error *err) {
  cr_sweep_limits *l = malloc(sizeof *l);
  if (!l) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), NULL;
  if (cr_sweep_limits_from_settings(settings, l, err) < 0) {
    free(l);
    return NULL;
  }
  snprintf(note, note_size,
           "max %.3g grain-steps, %lld grains, %d angle runs, %d threads per angle, %d MPI "
           "ranks; lammps \"%s\", mpirun \"%s\"%s%s",
           l->max_grain_steps, l->max_grains, l->max_angle_runs, l->max_threads_per_angle,
           l->max_mpi_ranks, l->lammps_command, l->mpirun_command,
           l->mpirun_hostfile[0] ? " --hostfile " : "", l->mpirun_hostfile);
  return l;
}

const cr_kind cr_kind_dem_sweep = {
    .name = "dem_sweep",
    .validate = sweep_validate,
    .run = sweep_run_kind,
    .tables = &cr_sweep_tables,
    .units = sweep_units,
    .format_result = cr_sweep_format_result,
    .after_success = sweep_after_success,
    .configure = sweep_configure,
    .config_free = free,
};
