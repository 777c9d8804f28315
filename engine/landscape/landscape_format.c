/*
** landscape_format: creepctl's readable summaries of landscape and
** flux_fit results (cr_kind.format_result; tests/client/test_format.c).
*/
#include <math.h>
#include <string.h>

#include "landscape_kind.h"
#include "result_format.h"

/* max - min of a numeric array; NAN if empty or not numbers. */
static double array_range(const json_t *a) {
  double lo = INFINITY, hi = -INFINITY;
  size_t i;
  const json_t *v;
  json_array_foreach(a, i, v) {
    if (!json_is_number(v)) return NAN;
    double x = json_number_value(v);
    lo = x < lo ? x : lo;
    hi = x > hi ? x : hi;
  }
  return hi >= lo ? hi - lo : NAN;
}

static void landscape_steady(FILE *out, const json_t *r) {
  char buf[200];
  const json_t *steady = json_object_get(r, "steady");
  const json_t *dzdt = json_object_get(r, "max_dzdt_m_per_yr");
  int n = snprintf(buf, sizeof buf, "%s", json_is_true(steady) ? "yes" : json_is_false(steady) ? "no" : "-");
  if (json_is_number(dzdt)) snprintf(buf + n, sizeof buf - n, " (max dz/dt %.2g m/yr)", json_number_value(dzdt));
  cr_format_row(out, "steady", buf);
  const json_t *exact = json_object_get(r, "steady_state_exact");
  const json_t *cmp = json_object_get(r, "final_vs_exact");
  if (!json_is_object(exact)) {
    const char *why = json_string_value(json_object_get(r, "steady_state_exact_reason"));
    snprintf(buf, sizeof buf, "none: %s", why ? why : "the law has no steady state here");
    cr_format_row(out, "exact steady state", buf);
  } else if (json_is_object(cmp)) {
    snprintf(buf, sizeof buf, "final differs by max %.2g in S (relative), %.2g m in z",
             json_number_value(json_object_get(cmp, "max_rel_S_error")),
             json_number_value(json_object_get(cmp, "max_abs_z_error_m")));
    cr_format_row(out, "exact steady state", buf);
  } else {
    double exact_relief = array_range(json_object_get(exact, "z_m"));
    const json_t *relief = json_object_get(r, "relief_m");
    if (isfinite(exact_relief) && exact_relief > 0 && json_is_number(relief)) {
      snprintf(buf, sizeof buf, "relief %.6g m (final is %+.3g%%)", exact_relief,
               100.0 * (json_number_value(relief) - exact_relief) / exact_relief);
      cr_format_row(out, "exact steady state", buf);
    }
  }
}

static void landscape_snapshots(FILE *out, const json_t *r) {
  const json_t *snaps = json_object_get(r, "snapshots");
  if (!json_is_array(snaps)) return;
  char buf[512];
  int n = snprintf(buf, sizeof buf, "%zu", json_array_size(snaps));
  size_t i;
  const json_t *s;
  json_array_foreach(snaps, i, s) {
    if (n >= (int)sizeof buf - 40) { snprintf(buf + n, sizeof buf - n, ", ..."); break; }
    n += snprintf(buf + n, sizeof buf - n, "%s%.3g", i ? ", " : " at t = ",
                  json_number_value(json_object_get(s, "t_yr")));
  }
  if (json_array_size(snaps) > 0 && n < (int)sizeof buf - 4) snprintf(buf + n, sizeof buf - n, " yr");
  cr_format_row(out, "snapshots", buf);
}

static void landscape_header(FILE *out, const json_t *r) {
  const char *law = json_string_value(json_object_get(json_object_get(r, "flux_law"), "type"));
  const char *scheme = json_string_value(json_object_get(r, "scheme"));
  fprintf(out, "landscape result");
  if (law || scheme)
    fprintf(out, " (%s%s%s%s%s)", law ? law : "", law ? " law" : "", law && scheme ? ", " : "",
            scheme ? scheme : "", scheme ? " scheme" : "");
  fprintf(out, "\n");
}

/* The result's arrays may be thinned (every stride-th cell). */
static void landscape_cells(FILE *out, const json_t *final) {
  char buf[96];
  const json_t *x = json_object_get(final, "x_m");
  long long stride = json_integer_value(json_object_get(final, "stride"));
  if (!json_is_array(x)) return;
  if (stride > 1) {
    snprintf(buf, sizeof buf, "%zu (every %lld cells)", json_array_size(x), stride);
    cr_format_row(out, "profile points", buf);
  } else {
    snprintf(buf, sizeof buf, "%zu", json_array_size(x));
    cr_format_row(out, "cells", buf);
  }
}

void cr_landscape_format_result(const json_t *r, FILE *out) {
  const json_t *final = json_object_get(r, "final");
  char buf[96], s1[32], s2[32];
  landscape_header(out, r);
  cr_format_row_number(out, "final time", json_object_get(final, "t_yr"), "yr");
  landscape_cells(out, final);
  cr_format_row_number(out, "relief", json_object_get(r, "relief_m"), "m");
  const json_t *S_c = json_object_get(json_object_get(r, "flux_law"), "S_c");
  cr_format_number(s1, sizeof s1, json_object_get(r, "max_gradient"));
  if (json_is_number(S_c)) {
    snprintf(buf, sizeof buf, "%s (S_c %.6g)", s1, json_number_value(S_c));
    cr_format_row(out, "max gradient", buf);
  } else {
    cr_format_row(out, "max gradient", s1);
  }
  const json_t *x_c = json_object_get(r, "x_c_m");
  if (json_is_number(x_c)) cr_format_row_number(out, "x_c (S > S_c from)", x_c, "m");
  else cr_format_row(out, "x_c (S > S_c from)", "none: S stays below S_c");
  landscape_steady(out, r);
  cr_format_row_number(out, "mass-balance error", json_object_get(r, "mass_balance_error"), "");
  cr_format_number(s1, sizeof s1, json_object_get(r, "steps"));
  cr_format_number(s2, sizeof s2, json_object_get(r, "rejected_steps"));
  snprintf(buf, sizeof buf, "%s (%s rejected)", s1, s2);
  cr_format_row(out, "steps", buf);
  landscape_snapshots(out, r);
}

static int in_array(const json_t *a, const char *s) {
  size_t i;
  const json_t *v;
  json_array_foreach(a, i, v) if (json_is_string(v) && !strcmp(json_string_value(v), s)) return 1;
  return 0;
}

/* One fitted parameter: "value ± sigma", "(fixed)", or "± ?" when the data
** cannot constrain it (sigma null). */
static void fit_parameter(FILE *out, const json_t *fit, const char *name) {
  char buf[96];
  const json_t *v = json_object_get(json_object_get(fit, "params"), name);
  const json_t *sigma = json_object_get(json_object_get(fit, "sigma"), name);
  if (!json_is_number(v)) snprintf(buf, sizeof buf, "-");
  else if (in_array(json_object_get(fit, "fixed"), name)) snprintf(buf, sizeof buf, "%.6g (fixed)", json_number_value(v));
  else if (json_is_number(sigma)) snprintf(buf, sizeof buf, "%.6g ± %.3g", json_number_value(v), json_number_value(sigma));
  else snprintf(buf, sizeof buf, "%.6g ± ? (not identifiable)", json_number_value(v));
  cr_format_row(out, name, buf);
}

static void flux_fit_one(FILE *out, const char *law, const json_t *fit) {
  if (!json_is_true(json_object_get(fit, "ok"))) {
    const char *msg = json_string_value(json_object_get(fit, "message"));
    fprintf(out, "%s fit failed: %s\n", law, msg ? msg : "(no message)");
    return;
  }
  const json_t *rchi2 = json_object_get(fit, "reduced_chi2");
  fprintf(out, "%s fit (%s", law, json_is_true(json_object_get(fit, "converged")) ? "converged" : "NOT converged");
  if (json_is_number(rchi2)) fprintf(out, ", chi2/dof %.3g", json_number_value(rchi2));
  fprintf(out, ")\n");
  const json_t *names = json_object_get(fit, "param_names");
  size_t i;
  const json_t *name;
  if (json_is_array(names)) {
    json_array_foreach(names, i, name) if (json_is_string(name)) fit_parameter(out, fit, json_string_value(name));
  } else {
    const char *key;
    const json_t *v;
    json_object_foreach(json_object_get(fit, "params"), key, v) fit_parameter(out, fit, key);
  }
  cr_format_row_number(out, "rms log residual", json_object_get(fit, "rms_log_residual"), "");
}

void cr_flux_fit_format_result(const json_t *r, FILE *out) {
  const char *unc = json_string_value(json_object_get(r, "uncertainty"));
  const char *form = json_string_value(json_object_get(r, "creep_form"));
  char n[32];
  cr_format_number(n, sizeof n, json_object_get(r, "n_points"));
  fprintf(out, "flux_fit result: %s points", n);
  if (unc) fprintf(out, ", uncertainties %s", !strcmp(unc, "from_errors") ? "from q_err" : "from the scatter");
  if (form) fprintf(out, ", creep form %s", form);
  fprintf(out, "\n");
  const char *law;
  const json_t *fit;
  json_object_foreach(json_object_get(r, "fits"), law, fit) flux_fit_one(out, law, fit);
  const json_t *collapse = json_object_get(r, "collapse");
  const json_t *pts = json_object_get(collapse, "S_over_S_c");
  if (json_is_array(pts)) {
    const char *src = json_string_value(json_object_get(collapse, "source"));
    fprintf(out, "collapse: %zu points (S/S_c, q/q_sc), scaled by the %s\n", json_array_size(pts),
            src ? src : "fit");
  }
}
