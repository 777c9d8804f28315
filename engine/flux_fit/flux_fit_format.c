/*
** flux_fit_format: creepctl's readable summary of a flux_fit result
** (cr_kind.format_result; tests/client/test_format.c).
*/
#include <string.h>

#include "flux_fit_kind.h"
#include "result_format.h"

static int in_array(const json_t *a, const char *s) {
  size_t i;
  const json_t *v;
  json_array_foreach(a, i, v) if (json_is_string(v) && !strcmp(json_string_value(v), s)) return 1;
  return 0;
}

/* One fitted parameter: "value ± sigma UNIT", "value UNIT (fixed)", or
** "± ? (why)" when sigma is null (its sigma_reason; results from before it:
** "not identifiable"); unit from the fit's
** param_units, none for a dimensionless one ("1"). */
static void fit_parameter(FILE *out, const json_t *fit, const char *name, const char *unit) {
  char buf[512], u[32] = "";
  const json_t *v = json_object_get(json_object_get(fit, "params"), name);
  const json_t *sigma = json_object_get(json_object_get(fit, "sigma"), name);
  if (unit && strcmp(unit, "1") != 0) snprintf(u, sizeof u, " %s", unit);
  if (!json_is_number(v)) snprintf(buf, sizeof buf, "-");
  else if (in_array(json_object_get(fit, "fixed"), name)) snprintf(buf, sizeof buf, "%.6g%s (fixed)", json_number_value(v), u);
  else if (json_is_number(sigma)) snprintf(buf, sizeof buf, "%.6g ± %.3g%s", json_number_value(v), json_number_value(sigma), u);
  else {
    const char *why = json_string_value(json_object_get(json_object_get(fit, "sigma_reason"), name));
    snprintf(buf, sizeof buf, "%.6g%s ± ? (%s)", json_number_value(v), u, why ? why : "not identifiable");
  }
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
    const json_t *units = json_object_get(fit, "param_units");
    json_array_foreach(names, i, name)
      if (json_is_string(name))
        fit_parameter(out, fit, json_string_value(name), json_string_value(json_array_get(units, i)));
  } else {
    const char *key;
    const json_t *v;
    json_object_foreach(json_object_get(fit, "params"), key, v) fit_parameter(out, fit, key, NULL);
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
