/*
** landscape_kind: the cr_kind adapter of the landscape kind: validate (preset,
** defaults, canonical form) and run (exact steady state, time integration,
** field comparison, output).
*/
#include "landscape_kind.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "field_compare.h"
#include "integrate.h"
#include "landscape_limits.h"
#include "landscape_output.h"
#include "landscape_params.h"
#include "steady_exact.h"
#include "stepper.h"

static json_t *landscape_validate(const json_t *params, const char *preset,
                                  const cr_spec_opts *opts, cr_error *err) {
  /* the landscape kind reads no files; its config holds the cost limits */
  cr_landscape_limits defaults;
  cr_landscape_limits_default(&defaults);
  const cr_landscape_limits *lim = opts && opts->config ? opts->config : &defaults;
  json_t *merged = cr_landscape_apply_preset(params, preset, err);
  if (!merged) return NULL;
  cr_landscape_params p;
  json_t *canonical = NULL;
  if (cr_landscape_params_read(merged, &p, err) == 0 &&
      cr_landscape_check_cost(&p, lim, err) == 0) {
    canonical = cr_landscape_params_to_json(&p);
    if (!canonical) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
  }
  cr_landscape_params_free(&p);
  json_decref(merged);
  return canonical;
}

/* The exact steady state under the last phase's uplift, as asked. */
static int exact_state(const cr_landscape_params *p, const cr_hillslope *hs,
                       cr_steady_exact *se, cr_error *err) {
  double U = p->schedule[p->n_phases - 1].uplift_m_per_yr;
  if (p->exact == CR_EXACT_SKIP) {
    se->exists = 0;
    snprintf(se->reason, sizeof se->reason,
             "not computed (params.steady_state_exact is \"skip\")");
    return 0;
  }
  if (cr_steady_exact_compute(hs, U, se) < 0)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory"), CR_ENOMEM;
  if (!se->exists && p->exact == CR_EXACT_REQUIRE)
    return cr_error_set(err, CR_ENOSTEADY, "params.steady_state_exact",
                        "\"require\" cannot be met: %s", se->reason),
           CR_ENOSTEADY;
  return 0;
}

typedef struct run_parts {
  cr_landscape_params p;
  cr_hillslope hs;
  cr_steady_exact se;
  cr_stepper st;
  cr_land_out out;
  cr_field_fit ff;
} run_parts;

static int run_all(run_parts *r, const json_t *params, const cr_run_ctx *ctx,
                   const char *h5_path, json_t **result, cr_error *err) {
  if (cr_landscape_params_read(params, &r->p, err) < 0) return err->code;
  cr_hs_init(&r->hs, (size_t)r->p.cells, r->p.length_m, r->p.base_level_m,
             r->p.density_ratio, &r->p.law);
  int rc = exact_state(&r->p, &r->hs, &r->se, err);
  if (rc) return rc;
  if (cr_stepper_init(&r->st, &r->p, err) < 0) return err->code;
  if ((rc = cr_land_out_open(&r->out, &r->p, &r->hs, params, h5_path, err)))
    return rc;
  cr_integration run;
  rc = cr_landscape_integrate(&r->p, ctx, &r->st, cr_land_out_snapshot,
                              &r->out, &run, err);
  if (rc) return rc;
  if (r->p.observed.n > 0 &&
      cr_field_compare(&r->hs, r->st.z, r->st.S, &r->p.observed, &r->ff) < 0)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory"), CR_ENOMEM;
  return cr_land_out_finish(&r->out, &r->st, &run, &r->se, &r->ff, result, err);
}

static int landscape_run(const json_t *params, const cr_run_ctx *ctx,
                         const char *h5_path, json_t **result, cr_error *err) {
  run_parts r = {0};
  r.out.file = -1;
  *result = NULL;
  int rc = run_all(&r, params, ctx, h5_path, result, err);
  if (cr_land_out_close(&r.out) < 0 && rc == 0)
    rc = cr_error_set(err, CR_EIO, "", "closing the HDF5 result %s failed",
                      h5_path);
  cr_field_fit_free(&r.ff);
  cr_stepper_free(&r.st);
  cr_steady_exact_free(&r.se);
  cr_landscape_params_free(&r.p);
  if (rc) {
    json_decref(*result);
    *result = NULL;
    if (h5_path) unlink(h5_path); /* no partial output on error */
  }
  return rc;
}

/* A run may start from another landscape job's final profile (the
** daemon resolves it; landscape_params.c refuses an unresolved one). */
static const cr_kind_job_ref landscape_job_ref = {"initial", "/final/z_m", "profile", "z_m",
                                                  "profile"};

static void *landscape_configure(const json_t *settings, char *note, size_t note_size,
                                 cr_error *err) {
  cr_landscape_limits *l = malloc(sizeof *l);
  if (!l) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), NULL;
  if (cr_landscape_limits_from_settings(settings, l, err) < 0) {
    free(l);
    return NULL;
  }
  snprintf(note, note_size, "max %.3g cell-steps, result.json %.3g bytes, result.h5 %.3g bytes",
           l->max_cell_steps, l->max_result_json_bytes, l->max_result_h5_bytes);
  return l;
}

const cr_kind cr_kind_landscape = {
    .name = "landscape",
    .validate = landscape_validate,
    .run = landscape_run,
    .tables = &cr_landscape_tables,
    .format_result = cr_landscape_format_result,
    .job_ref = &landscape_job_ref,
    .configure = landscape_configure,
    .config_free = free,
};
