/*
** flux_fit_kind: the cr_kind adapter of the flux_fit kind: validate (Table
** S1 presets, defaults, canonical form) and run (the fits, the normalized
** collapse data, model curves; HDF5 and result JSON).
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flux_fit.h"
#include "flux_fit_kind.h"
#include "h5_scales.h"
#include "h5util.h"
#include "integrate.h"
#include "json_build.h"
#include "json_util.h"
#include "landscape_params.h"
#include "result_format.h"

#ifndef CREEPD_VERSION
#define CREEPD_VERSION "unknown"
#endif

static const char *const LAW_NAMES[CR_FIT_LAWS] = {"glassy", "nonlinear",
                                                   "linear"};
static const char *const UNITS[3][4] = {{"1", "m^2/yr", "1", "1"},
                                        {"m^2/yr", "1"}, {"m^2/yr"}};

static json_t *flux_fit_validate(const json_t *params, const char *preset,
                                 const cr_spec_opts *opts, cr_error *err) {
  (void)opts;
  json_t *merged = cr_fit_apply_preset(params, preset, err);
  if (!merged) return NULL;
  cr_fit_params p;
  json_t *canonical = NULL;
  if (cr_fit_params_read(merged, &p, err) == 0) {
    canonical = cr_fit_params_to_json(&p);
    if (!canonical) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
  }
  cr_fit_params_free(&p);
  json_decref(merged);
  return canonical;
}

typedef struct fit_run {
  cr_fit_params p;
  cr_fit_result fit[CR_FIT_LAWS];
  double *curve_S, *curve_q[CR_FIT_LAWS];
  double *coll_S, *coll_q, *coll_err; /* collapse; NULL without a glassy fit */
  hid_t file;
} fit_run;

static int make_curves(fit_run *r) {
  size_t m = (size_t)r->p.curve_points;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < r->p.n; i++) {
    if (r->p.S[i] < lo) lo = r->p.S[i];
    if (r->p.S[i] > hi) hi = r->p.S[i];
  }
  if (!(r->curve_S = malloc(m * sizeof(double)))) return -1;
  for (size_t j = 0; j < m; j++)
    r->curve_S[j] = lo + (hi - lo) * (double)j / (double)(m - 1);
  for (int l = 0; l < CR_FIT_LAWS; l++) {
    if (!r->fit[l].ok) continue;
    if (!(r->curve_q[l] = malloc(m * sizeof(double)))) return -1;
    for (size_t j = 0; j < m; j++) {
      double S = r->curve_S[j];
      int beyond = r->fit[l].law.type == CR_LAW_NONLINEAR &&
                   S >= r->fit[l].law.S_c;
      r->curve_q[l][j] = beyond ? NAN : cr_flux_q(&r->fit[l].law, S);
    }
  }
  return 0;
}

/* q/q_sc against S/S_c with the glassy fit's (or fixed) S_c and q_sc. */
static int make_collapse(fit_run *r) {
  const cr_fit_result *g = &r->fit[0];
  if (!g->ok) return 0;
  size_t n = r->p.n;
  r->coll_S = malloc(n * sizeof(double));
  r->coll_q = malloc(n * sizeof(double));
  if (r->p.q_err) r->coll_err = malloc(n * sizeof(double));
  if (!r->coll_S || !r->coll_q || (r->p.q_err && !r->coll_err)) return -1;
  for (size_t i = 0; i < n; i++) {
    r->coll_S[i] = r->p.S[i] / g->value[0];
    r->coll_q[i] = r->p.q[i] / g->value[1];
    if (r->coll_err) r->coll_err[i] = r->p.q_err[i] / g->value[1];
  }
  return 0;
}

/* Why parameter a's sigma is missing (NaN), or NULL when it has one.  The
** same words go into the JSON, the HDF5 file and the SQL row. */
static const char *sigma_reason(const cr_fit_result *f, size_t a) {
  if (isfinite(f->sigma[a])) return NULL;
  if (f->fixed[a]) return "held fixed by the spec, not fitted: it has no uncertainty";
  if (!f->identifiable)
    return "not identifiable: the data do not constrain every free parameter (singular "
           "J^T J), so the fit gives no linearized uncertainty; interval_1sigma may still "
           "bound it";
  return "the covariance gives it no finite variance";
}

/* {name: reason} for every parameter whose entry in vals is null (a
** sigma, or the interval of a fixed one). */
static json_t *null_reasons(const cr_fit_result *f, const json_t *vals, int *ok) {
  json_t *o = json_object();
  if (!o) *ok = 0;
  for (size_t a = 0; o && a < f->n_params; a++) {
    const char *why = sigma_reason(f, a);
    if (why && json_is_null(json_object_get(vals, f->names[a])))
      cr_json_set(o, f->names[a], json_string(why), ok);
  }
  return o;
}

/* "KEY_reason" beside the fit's other nulls. */
static void fit_reasons(json_t *j, const cr_fit_result *f, int *ok) {
  cr_result_reason_if_null(j, "reduced_chi2", "no degrees of freedom: the fit has as many free "
                           "parameters as points", ok);
  cr_result_reason_if_null(j, "max_abs_correlation", f->identifiable
                           ? "the covariance gives a free parameter no finite variance"
                           : "not identifiable (singular J^T J): no covariance", ok);
}

static json_t *fit_json(const cr_fit_result *f, int l) {
  json_t *j = json_pack("{s:b, s:s}", "ok", f->ok, "message", f->message);
  if (!j || !f->ok) return j;
  json_t *vals = json_object(), *sig = json_object(), *names = json_array(),
         *fixed = json_array(), *cov = json_array(), *iv = json_object(),
         *units = json_array();
  size_t k = f->n_params;
  int ok = 1;
  for (size_t a = 0; a < k; a++) {
    cr_json_set(vals, f->names[a], cr_jnum(f->value[a]), &ok);
    cr_json_set(sig, f->names[a], cr_jnum(f->sigma[a]), &ok);
    cr_json_set(iv, f->names[a],
                f->fixed[a] ? json_null()
                            : json_pack("[o, o]", cr_jnum(f->lo[a]), cr_jnum(f->hi[a])),
                &ok);
    cr_json_append(names, json_string(f->names[a]), &ok);
    cr_json_append(units, json_string(UNITS[l][a]), &ok);
    if (f->fixed[a]) cr_json_append(fixed, json_string(f->names[a]), &ok);
    cr_json_append(cov, cr_jarray(&f->cov[a * k], k), &ok);
  }
  cr_json_set(j, "params", vals, &ok);
  cr_json_set(j, "sigma", sig, &ok);
  /* beside the maps of numbers, not in them: sigma.NAME stays a number or null */
  cr_json_set(j, "sigma_reason", null_reasons(f, sig, &ok), &ok);
  cr_json_set(j, "interval_1sigma", iv, &ok);
  cr_json_set(j, "interval_1sigma_reason", null_reasons(f, iv, &ok), &ok);
  cr_json_set(j, "param_names", names, &ok);
  cr_json_set(j, "param_units", units, &ok); /* "1": dimensionless */
  cr_json_set(j, "fixed", fixed, &ok);
  cr_json_set(j, "covariance", cov, &ok);
  /* The largest correlation between free parameters: near 1, the data do
  ** not separate them and the linearized sigma is not to be trusted. */
  double rho_max = 0.0;
  for (size_t a = 0; a < k; a++)
    for (size_t b = a + 1; b < k; b++)
      if (!f->fixed[a] && !f->fixed[b]) {
        double rho = f->cov[a * k + b] / (f->sigma[a] * f->sigma[b]);
        if (fabs(rho) > rho_max || isnan(rho)) rho_max = fabs(rho);
      }
  cr_json_set(j, "max_abs_correlation", cr_jnum(rho_max), &ok);
  cr_json_set(j, "chi2", cr_jnum(f->chi2), &ok);
  cr_json_set(j, "dof", json_integer(f->dof), &ok);
  cr_json_set(j, "reduced_chi2", cr_jnum(f->dof > 0 ? f->chi2 / (double)f->dof : NAN),
              &ok);
  cr_json_set(j, "rms_log_residual", cr_jnum(f->rms_log_residual), &ok);
  cr_json_set(j, "iterations", json_integer(f->iterations), &ok);
  cr_json_set(j, "converged", json_boolean(f->converged), &ok);
  cr_json_set(j, "identifiable", json_boolean(f->identifiable), &ok);
  cr_json_set(j, "flux_law", cr_flux_law_to_json(&f->law), &ok);
  if (ok) fit_reasons(j, f, &ok);
  return cr_json_done(j, ok);
}

static json_t *result_json(const fit_run *r, double wall_s) {
  const cr_fit_params *p = &r->p;
  json_t *fits = json_object(), *curves = json_object();
  int ok = fits && curves;
  cr_json_set(curves, "S", cr_jarray(r->curve_S, (size_t)p->curve_points), &ok);
  for (int l = 0; l < CR_FIT_LAWS; l++) {
    if (!p->want[l]) continue;
    cr_json_set(fits, LAW_NAMES[l], fit_json(&r->fit[l], l), &ok);
    if (r->curve_q[l])
      cr_json_set(curves, LAW_NAMES[l], cr_jarray(r->curve_q[l], (size_t)p->curve_points),
                  &ok);
  }
  json_t *coll = json_null();
  if (r->coll_S) {
    coll = json_pack("{s:f, s:f, s:s, s:o, s:o}", "S_c", r->fit[0].value[0],
                     "q_sc", r->fit[0].value[1], "source",
                     r->fit[0].fixed[0] && r->fit[0].fixed[1]
                         ? "fixed S_c and q_sc" : "glassy fit",
                     "S_over_S_c", cr_jarray(r->coll_S, p->n), "q_over_q_sc",
                     cr_jarray(r->coll_q, p->n));
    if (!coll) ok = 0;
    if (r->coll_err) cr_json_set(coll, "q_err_over_q_sc", cr_jarray(r->coll_err, p->n), &ok);
  }
  if (!ok) {
    json_decref(fits);
    json_decref(curves);
    json_decref(coll);
    return NULL;
  }
  json_t *res = json_pack("{s:s, s:I, s:s, s:s, s:o, s:o, s:o, s:o}", "kind",
                          "flux_fit", "n_points", (json_int_t)p->n, "uncertainty",
                          p->from_errors ? "from_errors" : "from_residuals",
                          "creep_form", cr_creep_form_name(p->creep_form), "fits",
                          fits, "collapse", coll, "curves", curves, "wall_time_s",
                          cr_jnum(wall_s));
  ok = res != NULL;
  cr_result_reason_if_null(res, "collapse", !p->want[0]
                           ? "the collapse is scaled by the glassy fit, and params.laws "
                             "does not ask for it"
                           : "the collapse is scaled by the glassy fit, which failed", &ok);
  return cr_json_done(res, ok);
}

/* Attribute NAME_reason of dataset sigma beside each NaN in it. */
static int h5_sigma_reasons(hid_t g, const cr_fit_result *f) {
  hid_t d = H5Dopen2(g, "sigma", H5P_DEFAULT);
  if (d < 0) return -1;
  int rc = 0;
  for (size_t a = 0; rc == 0 && a < f->n_params; a++) {
    char name[64];
    const char *why = sigma_reason(f, a);
    snprintf(name, sizeof name, "%s_reason", f->names[a]);
    if (why) rc = cr_h5_attr_string(d, name, why);
  }
  if (H5Dclose(d) < 0) rc = -1;
  return rc;
}

/* The parameter vectors along param (the names), the covariance's rows
** along param and its columns along param_col (the same names: a
** dimension appears once per array in netCDF and xarray). */
static int h5_fit_scales(hid_t g, const cr_fit_result *f) {
  static const char *const vectors[] = {"values", "sigma", "interval_lo", "interval_hi",
                                        "covariance", NULL};
  static const char *const columns[] = {"covariance", NULL};
  return cr_h5_write_strings(g, "param", f->names, f->n_params, "1",
                             "parameter name (param_names)") ||
         cr_h5_write_strings(g, "param_col", f->names, f->n_params, "1",
                             "parameter name, the covariance's columns") ||
         cr_h5_scale_along(g, "param", 0, vectors) ||
         cr_h5_scale_along(g, "param_col", 1, columns)
             ? -1
             : 0;
}

static int h5_fit(hid_t parent, int l, const cr_fit_result *f) {
  hid_t g = cr_h5_group(parent, LAW_NAMES[l]);
  if (g < 0) return -1;
  int rc = cr_h5_attr_int(g, "ok", f->ok) < 0 ||
           cr_h5_attr_string(g, "message", f->message) < 0;
  if (!rc && f->ok) {
    char names[128] = "", units[128] = "";
    for (size_t a = 0; a < f->n_params; a++) {
      size_t u = strlen(names), v = strlen(units);
      snprintf(names + u, sizeof names - u, "%s%s", a ? "," : "", f->names[a]);
      snprintf(units + v, sizeof units - v, "%s%s", a ? "," : "", UNITS[l][a]);
    }
    rc = cr_h5_attr_string(g, "param_names", names) < 0 ||
         cr_h5_attr_string(g, "param_units", units) < 0 ||
         cr_h5_write_doubles(g, "values", f->value, f->n_params,
                             units, "fitted (or fixed) parameters, in the order "
                                    "and units of param_names/param_units") < 0 ||
         cr_h5_write_doubles(g, "sigma", f->sigma, f->n_params, units,
                             "one-sigma uncertainties (NaN: fixed or "
                             "unconstrained)") < 0 ||
         cr_h5_write_doubles(g, "interval_lo", f->lo, f->n_params, units,
                             "lower end of the profile-likelihood 1-sigma "
                             "interval (0: unbounded below)") < 0 ||
         cr_h5_write_doubles(g, "interval_hi", f->hi, f->n_params, units,
                             "upper end of the profile-likelihood 1-sigma "
                             "interval (inf: unbounded above)") < 0 ||
         cr_h5_write_doubles_2d(g, "covariance", f->cov, f->n_params,
                                f->n_params, "products of param_units",
                                "parameter covariance") < 0 ||
         cr_h5_attr_double(g, "chi2", f->chi2) < 0 ||
         cr_h5_attr_int(g, "dof", f->dof) < 0 ||
         cr_h5_attr_double(g, "rms_log_residual", f->rms_log_residual) < 0 ||
         h5_sigma_reasons(g, f) < 0 || h5_fit_scales(g, f) < 0;
  }
  H5Gclose(g);
  return rc ? -1 : 0;
}

static int h5_write(const fit_run *r, const char *params_text) {
  const cr_fit_params *p = &r->p;
  hid_t f = r->file;
  if (cr_h5_attr_string(f, "kind", "flux_fit") < 0 ||
      cr_h5_attr_string(f, "creepd_version", CREEPD_VERSION) < 0 ||
      cr_h5_attr_string(f, "params", params_text) < 0)
    return -1;
  hid_t g = cr_h5_group(f, "data");
  if (g < 0) return -1;
  int rc = cr_h5_write_doubles(g, "S", p->S, p->n, "1", "field gradient") < 0 ||
           cr_h5_write_doubles(g, "q_m2_per_yr", p->q, p->n, "m^2/yr",
                               "field volumetric sediment flux per unit width") < 0 ||
           (p->q_err && cr_h5_write_doubles(g, "q_err_m2_per_yr", p->q_err, p->n,
                                            "m^2/yr", "one-sigma error of q") < 0);
  if (!rc) rc = cr_h5_scale_group(g, "S") < 0;
  H5Gclose(g);
  if (rc || (g = cr_h5_group(f, "fit")) < 0) return -1;
  for (int l = 0; !rc && l < CR_FIT_LAWS; l++)
    if (p->want[l]) rc = h5_fit(g, l, &r->fit[l]);
  H5Gclose(g);
  if (rc || (g = cr_h5_group(f, "curves")) < 0) return -1;
  size_t m = (size_t)p->curve_points;
  rc = cr_h5_write_doubles(g, "S", r->curve_S, m, "1", "gradient grid") < 0;
  for (int l = 0; !rc && l < CR_FIT_LAWS; l++) {
    char name[64];
    snprintf(name, sizeof name, "%s_q_m2_per_yr", LAW_NAMES[l]);
    if (r->curve_q[l])
      rc = cr_h5_write_doubles(g, name, r->curve_q[l], m, "m^2/yr",
                               "fitted law on the gradient grid") < 0;
  }
  if (!rc) rc = cr_h5_scale_group(g, "S") < 0;
  H5Gclose(g);
  if (rc || !r->coll_S) return rc ? -1 : 0;
  if ((g = cr_h5_group(f, "collapse")) < 0) return -1;
  rc = cr_h5_write_doubles(g, "S_over_S_c", r->coll_S, p->n, "1",
                           "normalized gradient S/S_c") < 0 ||
       cr_h5_write_doubles(g, "q_over_q_sc", r->coll_q, p->n, "1",
                           "normalized flux q/q_sc") < 0 ||
       (r->coll_err && cr_h5_write_doubles(g, "q_err_over_q_sc", r->coll_err,
                                           p->n, "1", "normalized error") < 0) ||
       cr_h5_attr_double(g, "S_c", r->fit[0].value[0]) < 0 ||
       cr_h5_attr_double(g, "q_sc_m2_per_yr", r->fit[0].value[1]) < 0 ||
       cr_h5_scale_group(g, "S_over_S_c") < 0;
  H5Gclose(g);
  return rc ? -1 : 0;
}

static int write_file(fit_run *r, const json_t *params, const char *h5_path,
                      cr_error *err) {
  char *text = json_dumps(params, JSON_COMPACT | JSON_SORT_KEYS);
  if (!text) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), CR_ENOMEM;
  cr_h5_lock();
  r->file = cr_h5_create(h5_path);
  int rc = r->file < 0 || h5_write(r, text) < 0;
  if (r->file >= 0 && H5Fclose(r->file) < 0) rc = 1;
  r->file = -1;
  cr_h5_unlock();
  free(text);
  if (rc) return cr_error_set(err, CR_EIO, "", "writing the HDF5 result %s failed",
                              h5_path), CR_EIO;
  return 0;
}

static void free_run(fit_run *r) {
  free(r->curve_S);
  for (int l = 0; l < CR_FIT_LAWS; l++) free(r->curve_q[l]);
  free(r->coll_S);
  free(r->coll_q);
  free(r->coll_err);
  cr_fit_params_free(&r->p);
}

static int flux_fit_run(const json_t *params, const cr_run_ctx *ctx,
                        const char *h5_path, json_t **result, cr_error *err) {
  double t0 = cr_monotonic_s();
  fit_run r;
  memset(&r, 0, sizeof r);
  r.file = -1;
  *result = NULL;
  int rc = 0;
  if (cr_fit_params_read(params, &r.p, err) < 0) {
    rc = err->code;
    goto done;
  }
  for (int l = 0; l < CR_FIT_LAWS; l++) {
    if (cr_run_cancelled(ctx)) {
      rc = cr_error_set(err, CR_ECANCELLED, "", "cancelled");
      goto done;
    }
    char msg[64];
    snprintf(msg, sizeof msg, "fitting the %s law", LAW_NAMES[l]);
    cr_run_progress(ctx, (double)l / CR_FIT_LAWS, msg);
    if (r.p.want[l]) cr_fit_law(&r.p, l, &r.fit[l]);
  }
  if (make_curves(&r) < 0 || make_collapse(&r) < 0) {
    rc = cr_error_set(err, CR_ENOMEM, "", "out of memory");
    goto done;
  }
  if ((rc = write_file(&r, params, h5_path, err)) != 0) goto done;
  *result = result_json(&r, cr_monotonic_s() - t0);
  if (!*result) rc = cr_error_set(err, CR_ENOMEM, "", "out of memory");
  cr_run_progress(ctx, 1.0, "fits done");
done:
  free_run(&r);
  if (rc && h5_path) unlink(h5_path);
  return rc;
}

const cr_kind cr_kind_flux_fit = {
    .name = "flux_fit",
    .validate = flux_fit_validate,
    .run = flux_fit_run,
    .tables = &cr_flux_fit_tables,
    .format_result = cr_flux_fit_format_result,
};
