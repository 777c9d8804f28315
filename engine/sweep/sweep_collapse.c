/*
** sweep_collapse: the collapse, its fits and the repose angle of a sweep
** (see sweep_collapse.h).
*/
#include "sweep_collapse.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_result.h"
#include "h5_scales.h"
#include "h5util.h"
#include "json_build.h"
#include "profiles.h"
#include "result_format.h"
#include "transition.h"
#include "free_all.h"

void cr_sweep_collapse_free(cr_sweep_collapse *c) {
  CR_FREE_ALL(c->x, c->y, c->point_theta_deg, c->point_run, c->inertial,
              c->mu_ratio, c->inertial_theta_deg);
  memset(c, 0, sizeof *c);
}

static int alloc_points(cr_sweep_collapse *c, size_t cap) {
  size_t n = cap ? cap : 1;
  c->x = malloc(n * sizeof *c->x);
  c->y = malloc(n * sizeof *c->y);
  c->point_theta_deg = malloc(n * sizeof *c->point_theta_deg);
  c->point_run = malloc(n * sizeof *c->point_run);
  c->inertial = malloc(n * sizeof *c->inertial);
  c->mu_ratio = malloc(n * sizeof *c->mu_ratio);
  c->inertial_theta_deg = malloc(n * sizeof *c->inertial_theta_deg);
  return c->x && c->y && c->point_theta_deg && c->point_run && c->inertial &&
                 c->mu_ratio && c->inertial_theta_deg
             ? 0
             : -1;
}

/* Adds run k's points; returns 1 when it contributed (kink found). */
static int add_run(cr_sweep_collapse *c, const cr_dem_angle_result *r,
                   double theta, int k) {
  const cr_dem_profile *p = &r->profile;
  if (!r->transition.found || !(r->transition.mu_c > 0)) return 0;
  size_t m = cr_dem_normalized_curve(cr_dem_angle_u_x_used(r), p->val[r->mu_field], p->n,
                                     &r->transition, c->x + c->n, c->y + c->n);
  for (size_t i = 0; i < m; i++) {
    c->point_theta_deg[c->n + i] = theta;
    c->point_run[c->n + i] = k;
  }
  c->n += m;
  size_t mi = cr_dem_mu_vs_inertial(p->val[r->mu_field], p->val[CR_DEM_PF_INERTIAL],
                                    p->n, r->transition.mu_c,
                                    c->inertial + c->n_inertial,
                                    c->mu_ratio + c->n_inertial);
  for (size_t i = 0; i < mi; i++) c->inertial_theta_deg[c->n_inertial + i] = theta;
  c->n_inertial += mi;
  return 1;
}

static void mean_mu_c(cr_sweep_collapse *c, const double *mu_c, size_t n) {
  c->mu_c = c->mu_c_err = NAN;
  if (n == 0) return;
  double s = 0, ss = 0;
  for (size_t i = 0; i < n; i++) s += mu_c[i];
  c->mu_c = s / (double)n;
  for (size_t i = 0; i < n; i++) ss += (mu_c[i] - c->mu_c) * (mu_c[i] - c->mu_c);
  if (n >= 2) c->mu_c_err = sqrt(ss / (double)(n - 1) / (double)n);
}

int cr_sweep_collapse_compute(const cr_sweep_spec *s, double A,
                              const cr_dem_angle_result *const *res,
                              cr_sweep_collapse *c, cr_error *err) {
  memset(c, 0, sizeof *c);
  c->perturbation_m = A;
  c->velocity_window = s->velocity_window;
  size_t runs = cr_sweep_spec_runs(s), cap = 0;
  for (size_t k = 0; k < runs; k++)
    if (res[k]) cap += res[k]->profile.n;
  double *mu_c = malloc((runs ? runs : 1) * sizeof *mu_c);
  double *theta = malloc((runs ? runs : 1) * sizeof *theta);
  int *flowing = malloc((runs ? runs : 1) * sizeof *flowing);
  if (!mu_c || !theta || !flowing || alloc_points(c, cap) < 0) {
    free(mu_c);
    free(theta);
    free(flowing);
    cr_sweep_collapse_free(c);
    return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  }
  size_t n_flag = 0, chain_done = 0;
  int chain_whole = 1; /* a chain's result holds its finished prefix */
  for (size_t k = 0; k < runs; k++) {
    double th, amp;
    cr_sweep_spec_run_pair(s, k, &th, &amp);
    if (amp != A) continue;
    c->n_runs++;
    chain_whole = chain_whole && res[k] != NULL;
    chain_done += chain_whole;
    if (!res[k]) continue;
    c->n_finished++;
    theta[n_flag] = th;
    flowing[n_flag++] = res[k]->flowing;
    if (add_run(c, res[k], th, (int)k)) mu_c[c->runs_used++] = res[k]->transition.mu_c;
  }
  mean_mu_c(c, mu_c, c->runs_used);
  c->creep_ok = cr_dem_fit_creep_branch(c->x, c->y, c->n, -INFINITY, &c->creep) == 0;
  c->flow_ok = cr_dem_fit_flow_branch(c->x, c->y, c->point_run, c->n,
                                      CR_SWEEP_FLOW_X_LO, INFINITY, &c->flow) == 0;
  cr_dem_repose_angle(theta, flowing, n_flag, &c->repose);
  /* with a chain, the runs at A are its angles in chain order */
  cr_sweep_hysteresis_of(s->tilt.chain, theta, flowing, chain_done, &c->hysteresis);
  free(mu_c);
  free(theta);
  free(flowing);
  return 0;
}

/* The flow exponent's error: over angles when there are enough of them. */
static double beta_err(const cr_sweep_collapse *c) {
  if (!c->flow_ok) return NAN;
  return isfinite(c->flow.beta_err_runs) ? c->flow.beta_err_runs : c->flow.beta_err;
}

static json_t *pairs(const double *a, const double *b, size_t n) {
  json_t *arr = json_array();
  int ok = arr != NULL;
  for (size_t i = 0; ok && i < n; i++)
    cr_json_append(arr, json_pack("[o,o]", cr_dem_json_number(a[i]), cr_dem_json_number(b[i])),
                   &ok);
  return cr_json_done(arr, ok);
}

static json_t *numbers(const double *v, size_t n) {
  json_t *arr = json_array();
  int ok = arr != NULL;
  for (size_t i = 0; ok && i < n; i++) cr_json_append(arr, cr_dem_json_number(v[i]), &ok);
  return cr_json_done(arr, ok);
}

/* Why the creep branch has no fit (cr_dem_fit_creep_branch's rule: 2
** points with mu/mu_c < 1 and u_x > 0, not all at one mu/mu_c). */
static void creep_reason(const cr_sweep_collapse *c, char *out, size_t n) {
  size_t usable = 0;
  for (size_t i = 0; i < c->n; i++) usable += c->x[i] < 1 && c->y[i] > 0;
  if (c->runs_used == 0)
    snprintf(out, n, "none of the %zu angle%s run showed a creep-flow transition (z_c), so "
             "the collapse has no creep points", c->n_runs, c->n_runs == 1 ? "" : "s");
  else
    snprintf(out, n, "the creep branch (mu/mu_c below 1, u_x > 0) holds %zu collapse "
             "point%s from the %zu angle%s with a transition; the fit of k needs 2 at "
             "different mu/mu_c", usable, usable == 1 ? "" : "s", c->runs_used,
             c->runs_used == 1 ? "" : "s");
}

void cr_sweep_collapse_repose_reason(const cr_sweep_collapse *c, char *out, size_t n) {
  if (c->n_finished == 0)
    snprintf(out, n, "no angle finished, so no angle could show a surface flow layer");
  else
    snprintf(out, n, "none of the %zu finished angle%s has a surface flow layer (inertial "
             "number >= analysis.flow_inertial_min over analysis.flow_min_thickness_d "
             "mean diameters): the repose angle lies above the largest angle run",
             c->n_finished, c->n_finished == 1 ? "" : "s");
}

/* Why repose.below_deg is missing while theta_deg is known. */
#define REPOSE_NO_BELOW                                                        \
  "every finished angle below the repose angle flows too (or there is none): " \
  "the repose angle is only bounded above by the smallest flowing angle"

/* "KEY_reason" beside the nulls of the creep and flow fits and the repose
** angle's bracket. */
static void add_fit_reasons(json_t *o, const cr_sweep_collapse *c, const char *flow, int *ok) {
  char creep[256], repose[320];
  creep_reason(c, creep, sizeof creep);
  cr_sweep_collapse_repose_reason(c, repose, sizeof repose);
  json_t *cf = json_object_get(o, "creep_fit"), *ff = json_object_get(o, "flow_fit");
  json_t *rp = json_object_get(o, "repose");
  cr_result_reason_if_null(cf, "k", creep, ok);
  cr_result_reason_if_null(cf, "k_err", creep, ok);
  static const char *const flow_keys[] = {"beta", "beta_err", "log_A"};
  for (size_t i = 0; i < sizeof flow_keys / sizeof flow_keys[0]; i++)
    cr_result_reason_if_null(ff, flow_keys[i], flow, ok);
  cr_result_reason_if_null(ff, "beta_err_runs", c->flow_ok ? CR_SWEEP_NO_JACKKNIFE : flow, ok);
  cr_result_reason_if_null(rp, "theta_deg", repose, ok);
  cr_result_reason_if_null(rp, "estimate_deg", repose, ok);
  cr_result_reason_if_null(rp, "below_deg", isnan(c->repose.theta_deg) ? repose
                           : REPOSE_NO_BELOW, ok);
}

void cr_sweep_collapse_mu_c_reason(const cr_sweep_collapse *c, char *out, size_t n) {
  if (c->runs_used == 0)
    snprintf(out, n, "none of the %zu angle%s run showed a creep-flow transition (z_c)",
             (size_t)c->n_runs, c->n_runs == 1 ? "" : "s");
  else
    snprintf(out, n, "one angle with a transition gives mu_c but no spread");
}

/* "KEY_reason" beside each null of the collapse's results. */
static void add_reasons(json_t *o, const cr_sweep_collapse *c, int *ok) {
  char flow[256], mu[160];
  cr_sweep_collapse_mu_c_reason(c, mu, sizeof mu);
  if (c->runs_used == 0)
    snprintf(flow, sizeof flow, "%s, so the collapse has no points", mu);
  else
    snprintf(flow, sizeof flow,
             "the flow branch (mu/mu_c above %g) holds fewer than 3 collapse points from the "
             "%zu angle%s with a transition", CR_SWEEP_FLOW_X_LO, (size_t)c->runs_used,
             c->runs_used == 1 ? "" : "s");
  cr_result_reason_if_null(o, "beta", flow, ok);
  cr_result_reason_if_null(o, "beta_err", c->flow_ok ? "the flow fit gives no error" : flow, ok);
  cr_result_reason_if_null(o, "mu_c", mu, ok);
  cr_result_reason_if_null(o, "mu_c_err", c->runs_used == 0 ? mu
                           : "the spread of mu_c needs at least 2 angles with a transition", ok);
  if (*ok) add_fit_reasons(o, c, flow, ok);
}

json_t *cr_sweep_collapse_to_json(const cr_sweep_collapse *c) {
  double nan = NAN;
  json_t *flow = json_pack(
      "{s:o,s:o,s:o,s:o,s:o,s:I,s:I}", "beta",
      cr_dem_json_number(c->flow_ok ? c->flow.beta : nan), "beta_err",
      cr_dem_json_number(c->flow_ok ? c->flow.beta_err : nan), "beta_err_runs",
      cr_dem_json_number(c->flow_ok ? c->flow.beta_err_runs : nan), "log_A",
      cr_dem_json_number(c->flow_ok ? c->flow.log_A : nan), "x_lo",
      json_real(CR_SWEEP_FLOW_X_LO), "points_used",
      (json_int_t)(c->flow_ok ? c->flow.n_used : 0), "runs_used",
      (json_int_t)(c->flow_ok ? c->flow.n_runs : 0));
  json_t *creep = json_pack("{s:o,s:o,s:I}", "k",
                            cr_dem_json_number(c->creep_ok ? c->creep.k : nan), "k_err",
                            cr_dem_json_number(c->creep_ok ? c->creep.k_err : nan),
                            "points_used",
                            (json_int_t)(c->creep_ok ? c->creep.n_used : 0));
  json_t *repose = json_pack("{s:o,s:o,s:o}", "theta_deg",
                             cr_dem_json_number(c->repose.theta_deg), "below_deg",
                             cr_dem_json_number(c->repose.below_deg), "estimate_deg",
                             cr_dem_json_number(c->repose.estimate_deg));
  json_t *o = json_pack(
      "{s:f,s:o,s:o,s:o,s:o,s:I,s:I,s:o,s:o,s:o,s:o,s:o,s:o,s:o}", "perturbation_m",
      c->perturbation_m, "beta", cr_dem_json_number(c->flow_ok ? c->flow.beta : nan),
      "beta_err", cr_dem_json_number(beta_err(c)), "mu_c", cr_dem_json_number(c->mu_c),
      "mu_c_err", cr_dem_json_number(c->mu_c_err), "angles", (json_int_t)c->n_runs,
      "angles_used", (json_int_t)c->runs_used, "points", pairs(c->x, c->y, c->n),
      "point_theta_deg", numbers(c->point_theta_deg, c->n), "flow_fit", flow,
      "creep_fit", creep, "mu_over_mu_c_vs_inertial",
      pairs(c->inertial, c->mu_ratio, c->n_inertial), "inertial_theta_deg",
      numbers(c->inertial_theta_deg, c->n_inertial), "repose", repose);
  /* absent: "average_last" (results of specs without the field unchanged) */
  int ok = o != NULL;
  if (c->velocity_window != CR_DEM_VELOCITY_AVERAGE_LAST)
    cr_json_set(o, "velocity_window",
                json_string(cr_dem_velocity_window_names[c->velocity_window]), &ok);
  /* absent without a tilt chain, likewise */
  if (c->hysteresis.chain != CR_SWEEP_CHAIN_NONE)
    cr_json_set(o, "hysteresis", cr_sweep_hysteresis_to_json(&c->hysteresis), &ok);
  add_reasons(o, c, &ok);
  return cr_json_done(o, ok);
}

void cr_sweep_collapse_flow_reason(const cr_sweep_collapse *c, char *out, size_t n) {
  size_t usable = 0;
  for (size_t i = 0; i < c->n; i++)
    usable += c->x[i] > CR_SWEEP_FLOW_X_LO && c->y[i] > 0;
  if (c->flow_ok) snprintf(out, n, "fitted on %zu points", c->flow.n_used);
  else if (usable < 3)
    snprintf(out, n, "flow branch not fitted: %zu usable points (mu/mu_c > %g, u_x > 0) "
             "of %zu angles with a kink, 3 needed", usable, CR_SWEEP_FLOW_X_LO, c->runs_used);
  else snprintf(out, n, "flow branch not fitted: the fit failed on %zu points", usable);
}

int cr_sweep_collapse_write_h5(hid_t g, const cr_sweep_collapse *c) {
  double nan = NAN;
  char flow_why[160], creep_why[256], repose_why[320], mu_why[160];
  cr_sweep_collapse_mu_c_reason(c, mu_why, sizeof mu_why);
  cr_sweep_collapse_flow_reason(c, flow_why, sizeof flow_why);
  creep_reason(c, creep_why, sizeof creep_why);
  cr_sweep_collapse_repose_reason(c, repose_why, sizeof repose_why);
  int rc = cr_h5_attr_double(g, "perturbation_m", c->perturbation_m) |
           cr_h5_attr_double_why(g, "beta", c->flow_ok ? c->flow.beta : nan, flow_why) |
           cr_h5_attr_double_why(g, "beta_err", beta_err(c), flow_why) |
           cr_h5_attr_double_why(g, "beta_err_regression",
                                 c->flow_ok ? c->flow.beta_err : nan, flow_why) |
           cr_h5_attr_double_why(g, "flow_log_A", c->flow_ok ? c->flow.log_A : nan,
                                 flow_why) |
           cr_h5_attr_double(g, "flow_x_lo", CR_SWEEP_FLOW_X_LO) |
           cr_h5_attr_double_why(g, "creep_k", c->creep_ok ? c->creep.k : nan, creep_why) |
           cr_h5_attr_double_why(g, "creep_k_err", c->creep_ok ? c->creep.k_err : nan,
                                 creep_why) |
           cr_h5_attr_double_why(g, "mu_c", c->mu_c, mu_why) |
           cr_h5_attr_double_why(g, "mu_c_err", c->mu_c_err,
                                 c->runs_used < 2 ? "fewer than 2 angles with a kink: no "
                                                    "spread over angles" : NULL) |
           cr_h5_attr_int(g, "angles_used", (long long)c->runs_used) |
           cr_h5_attr_double_why(g, "repose_angle_deg", c->repose.theta_deg, repose_why) |
           cr_h5_attr_double_why(g, "repose_below_deg", c->repose.below_deg,
                                 isnan(c->repose.theta_deg) ? repose_why : REPOSE_NO_BELOW) |
           cr_h5_attr_double_why(g, "repose_estimate_deg", c->repose.estimate_deg,
                                 repose_why) |
           cr_h5_attr_string(g, "velocity_window",
                             cr_dem_velocity_window_names[c->velocity_window]);
  rc |= cr_h5_write_doubles(g, "mu_over_mu_c", c->x, c->n, "1",
                            "mu / mu_c of each usable bin of every angle");
  rc |= cr_h5_write_doubles(g, "u_over_u_c", c->y, c->n, "1",
                            "u_x / u_x(z_c) of the same bins");
  rc |= cr_h5_write_doubles(g, "point_theta_deg", c->point_theta_deg, c->n, "deg",
                            "inclination of the angle each point comes from");
  rc |= cr_h5_write_doubles(g, "inertial_number", c->inertial, c->n_inertial, "1",
                            "inertial number of each bin (Fig. S3)");
  rc |= cr_h5_write_doubles(g, "inertial_mu_over_mu_c", c->mu_ratio, c->n_inertial,
                            "1", "mu / mu_c of the same bins");
  rc |= cr_h5_write_doubles(g, "inertial_theta_deg", c->inertial_theta_deg,
                            c->n_inertial, "deg", "inclination of each bin's angle");
  /* the collapse's points along mu/mu_c, the mu(I) points along I (two
  ** sets of points, of lengths that may or may not agree) */
  static const char *const along_mu[] = {"u_over_u_c", "point_theta_deg", NULL};
  static const char *const along_i[] = {"inertial_mu_over_mu_c", "inertial_theta_deg", NULL};
  if (rc == 0)
    rc = cr_h5_scale_along(g, "mu_over_mu_c", 0, along_mu) |
         cr_h5_scale_along(g, "inertial_number", 0, along_i);
  if (c->hysteresis.chain != CR_SWEEP_CHAIN_NONE)
    rc |= cr_sweep_hysteresis_write_h5(g, &c->hysteresis);
  return rc ? -1 : 0;
}
