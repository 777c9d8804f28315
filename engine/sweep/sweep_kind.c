/*
** sweep_kind: the cr_kind adapter of dem_sweep (see sweep_kind.h).
*/
#include "sweep_kind.h"

#include <string.h>

#include "sweep_packing.h"
#include "sweep_run.h"
#include "sweep_spec.h"

/* Reads, resolves the packing's geometry and derives: a spec ready to run. */
static int read_full(const json_t *params, const cr_spec_opts *opts,
                     cr_sweep_spec *s, cr_error *err) {
  cr_sweep_limits lim;
  cr_sweep_get_limits(&lim);
  if (cr_sweep_spec_read(params, opts, &lim, s, err) < 0) return -1;
  cr_sweep_geometry g;
  int rc = 0;
  if (s->packing == CR_SWEEP_PACKING_PREPARE) {
    cr_sweep_spec_planned_geometry(s, &g);
  } else {
    /* a stored packing (id) is sized from its summary: validation runs on an
    ** HTTP thread and must not read millions of grains */
    int by_id = s->packing == CR_SWEEP_PACKING_ID;
    rc = cr_sweep_packing_path(s, err);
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

static json_t *sweep_validate(const json_t *params, const char *preset,
                              const cr_spec_opts *opts, cr_error *err) {
  if (preset) {
    cr_error_set(err, CR_EINVAL, "preset", "dem_sweep has no presets, got \"%.64s\"",
                 preset);
    return NULL;
  }
  cr_sweep_spec s;
  if (read_full(params, opts, &s, err) < 0) return NULL;
  json_t *canon = cr_sweep_spec_to_json(&s);
  cr_sweep_spec_free(&s);
  if (!canon) cr_error_set(err, CR_ENOMEM, "", "out of memory");
  return canon;
}

static int sweep_run_kind(const json_t *params, const cr_run_ctx *ctx,
                          const char *h5_path, json_t **result, cr_error *err) {
  *result = NULL;
  /* Canonical params: a file packing, if any, is already a resolved path. */
  cr_spec_opts opts = {1, NULL};
  cr_sweep_spec s;
  if (read_full(params, &opts, &s, err) < 0) return err->code ? (int)err->code : CR_EINVAL;
  json_t *canon = cr_sweep_spec_to_json(&s);
  int rc = canon ? cr_sweep_run(&s, canon, ctx, h5_path, result, err)
                 : cr_error_set(err, CR_ENOMEM, "", "out of memory");
  json_decref(canon);
  cr_sweep_spec_free(&s);
  return rc;
}

const cr_kind cr_kind_dem_sweep = {"dem_sweep", sweep_validate, sweep_run_kind};
