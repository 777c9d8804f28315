/*
** landscape_format: creepctl's readable summary of a landscape result
** (cr_kind.format_result; tests/client/test_format.c).
*/
#include <math.h>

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

/* The comparison with params.observed: its RMSEs, or why one is missing. */
static void landscape_field(FILE *out, const json_t *fc) {
  if (!json_is_object(fc)) return;
  char buf[160];
  cr_format_row_number(out, "observed points", json_object_get(fc, "points"), "");
  if (json_is_number(json_object_get(fc, "rmse_z_m")))
    cr_format_row_number(out, "RMSE elevation", json_object_get(fc, "rmse_z_m"), "m");
  else {
    cr_format_measured(buf, sizeof buf, fc, "rmse_z_m");
    cr_format_row(out, "RMSE elevation", buf);
  }
  cr_format_measured(buf, sizeof buf, fc, "rmse_S");
  cr_format_row(out, "RMSE gradient", buf);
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
  const char *x_c_why = json_string_value(json_object_get(r, "x_c_m_reason"));
  if (json_is_number(x_c)) cr_format_row_number(out, "x_c (S > S_c from)", x_c, "m");
  else {
    snprintf(buf, sizeof buf, "none: %s", x_c_why ? x_c_why : "S stays below S_c");
    cr_format_row(out, "x_c (S > S_c from)", buf);
  }
  landscape_steady(out, r);
  cr_format_row_number(out, "mass-balance error", json_object_get(r, "mass_balance_error"), "");
  cr_format_number(s1, sizeof s1, json_object_get(r, "steps"));
  cr_format_number(s2, sizeof s2, json_object_get(r, "rejected_steps"));
  snprintf(buf, sizeof buf, "%s (%s rejected)", s1, s2);
  cr_format_row(out, "steps", buf);
  landscape_snapshots(out, r);
  landscape_field(out, json_object_get(r, "field_comparison"));
}
