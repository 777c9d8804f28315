/*
** sweep_format: creepctl's readable summary of a dem_sweep result
** (cr_kind.format_result; tests/client/test_format.c): the angle table,
** the collapse and its creep fit, the angle of repose and, for a tilt
** chain, theta_start or theta_stop; beside each missing value, why.
*/
#include <string.h>

#include "result_format.h"
#include "sweep_kind.h"

/* "value ± err" of key in obj, err from KEY_err beside it; "-" if absent. */
static void value_with_error(char *buf, size_t n, const json_t *obj, const char *key) {
  char name[128];
  const json_t *v = json_object_get(obj, key);
  snprintf(name, sizeof name, "%s_err", key);
  const json_t *err = json_object_get(obj, name);
  if (!json_is_number(v)) snprintf(buf, n, "-");
  else if (json_is_number(err)) snprintf(buf, n, "%.6g ± %.3g", json_number_value(v), json_number_value(err));
  else snprintf(buf, n, "%.6g", json_number_value(v));
}

/* An angle in degrees, or why it is missing: its KEY_reason, else
** fallback (a result from before the reasons). */
static void angle_or_reason(FILE *out, const char *row, const json_t *obj, const char *key,
                            const char *fallback) {
  char buf[400];
  const json_t *v = json_object_get(obj, key);
  snprintf(buf, sizeof buf, "%s_reason", key);
  const char *why = json_string_value(json_object_get(obj, buf));
  if (json_is_number(v)) cr_format_row_number(out, row, v, "deg");
  else if (why) {
    snprintf(buf, sizeof buf, "not reached: %s", why);
    cr_format_row(out, row, buf);
  } else cr_format_row(out, row, fallback);
}

static void sweep_table(FILE *out, const json_t *angles) {
  size_t i;
  const json_t *a;
  char c[6][32];
  fprintf(out, "  %9s %13s %11s %14s %9s %15s\n", "theta_deg", "perturb_m", "z_c_m", "u_x(z_c) m/s",
          "mu_c", "surface u_x m/s");
  json_array_foreach(angles, i, a) {
    static const char *const keys[] = {"theta_deg", "perturbation_m", "z_c_m", "u_x_c_m_s", "mu_c",
                                       "surface_u_x_m_s"};
    for (int k = 0; k < 6; k++) cr_format_number(c[k], sizeof c[k], json_object_get(a, keys[k]));
    fprintf(out, "  %9s %13s %11s %14s %9s %15s\n", c[0], c[1], c[2], c[3], c[4], c[5]);
  }
  /* Why a cell shows "-", once per angle and reason. */
  json_array_foreach(angles, i, a) {
    const char *why = json_string_value(json_object_get(a, "z_c_m_reason"));
    const char *surface = json_string_value(json_object_get(a, "surface_u_x_m_s_reason"));
    double th = json_number_value(json_object_get(a, "theta_deg"));
    const char *mu = json_string_value(json_object_get(a, "mu_c_reason"));
    if (why) fprintf(out, "  theta %g: z_c, u_x(z_c), mu_c -: %s\n", th, why);
    else if (mu) fprintf(out, "  theta %g: mu_c -: %s\n", th, mu);
    if (surface) fprintf(out, "  theta %g: surface u_x -: %s\n", th, surface);
  }
}

void cr_sweep_format_result(const json_t *r, FILE *out) {
  const json_t *angles = json_object_get(r, "angles");
  fprintf(out, "dem_sweep result: %zu angle%s\n", json_array_size(angles),
          json_array_size(angles) == 1 ? "" : "s");
  if (json_array_size(angles) > 0) sweep_table(out, angles);
  const json_t *collapse = json_object_get(r, "collapse");
  if (json_is_object(collapse)) {
    char beta[320], mu_c[320];
    value_with_error(beta, sizeof beta, collapse, "beta");
    if (!json_is_number(json_object_get(collapse, "beta")))
      cr_format_measured(beta, sizeof beta, collapse, "beta");
    cr_format_measured(mu_c, sizeof mu_c, collapse, "mu_c");
    fprintf(out, "collapse (u_x/u_x(z_c) vs mu/mu_c)\n");
    cr_format_row(out, "flow exponent beta", beta);
    cr_format_row(out, "mu_c", mu_c);
    const json_t *creep = json_object_get(collapse, "creep_fit");
    if (json_is_object(creep)) {
      char k[320];
      value_with_error(k, sizeof k, creep, "k");
      if (!json_is_number(json_object_get(creep, "k"))) cr_format_measured(k, sizeof k, creep, "k");
      cr_format_row(out, "creep exponent k", k);
    }
    const json_t *pts = json_object_get(collapse, "points");
    if (json_is_array(pts)) {
      char n[32];
      snprintf(n, sizeof n, "%zu", json_array_size(pts));
      cr_format_row(out, "points", n);
    }
  }
  const json_t *hyst = json_object_get(collapse, "hysteresis");
  if (json_is_object(hyst)) { /* tilt.chain: theta_start or theta_stop */
    int up = json_object_get(hyst, "theta_start_deg") != NULL;
    const char *key = up ? "theta_start_deg" : "theta_stop_deg";
    const char *row = up ? "theta_start (up chain)" : "theta_stop (down chain)";
    angle_or_reason(out, row, hyst, key,
                    up ? "not reached (no angle flows)" : "not reached (every angle flows)");
  }
  if (json_object_get(r, "repose_angle_deg"))
    angle_or_reason(out, "repose angle", r, "repose_angle_deg", "not reached (no angle flows)");
}
