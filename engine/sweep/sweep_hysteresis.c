/*
** sweep_hysteresis: theta_start and theta_stop of a chained sweep (see
** sweep_hysteresis.h).
*/
#include "sweep_hysteresis.h"

#include <math.h>
#include <stdio.h>

#include "dem_result.h"
#include "h5util.h"
#include "json_build.h"
#include "result_format.h"

#define CRITERION                                                               \
  "the angle's flowing flag: a surface flow layer with inertial number >= "    \
  "analysis.flow_inertial_min at least analysis.flow_min_thickness_d mean "   \
  "diameters deep (the repose criterion)"

void cr_sweep_hysteresis_of(cr_sweep_chain chain, const double *theta_deg,
                            const int *flowing, size_t n,
                            cr_sweep_hysteresis *out) {
  out->chain = chain;
  out->angles_done = n;
  out->theta_deg = out->bracket_deg = out->estimate_deg = NAN;
  if (chain == CR_SWEEP_CHAIN_NONE) return;
  /* up looks for the first flowing angle, down for the first static one */
  int wanted = chain == CR_SWEEP_CHAIN_UP;
  for (size_t i = 0; i < n; i++) {
    if ((flowing[i] != 0) != wanted) continue;
    out->theta_deg = theta_deg[i];
    if (i > 0) out->bracket_deg = theta_deg[i - 1];
    break;
  }
  out->estimate_deg = isfinite(out->bracket_deg)
                          ? 0.5 * (out->theta_deg + out->bracket_deg)
                          : out->theta_deg;
}

void cr_sweep_hysteresis_reasons(const cr_sweep_hysteresis *h, char *theta, char *bracket,
                                 size_t n) {
  int up = h->chain == CR_SWEEP_CHAIN_UP;
  if (h->angles_done == 0)
    snprintf(theta, n, "no angle of the chain finished from its start");
  else if (up)
    snprintf(theta, n, "none of the %zu finished angle%s of the up chain flows: theta_start "
             "lies above the last of them", h->angles_done, h->angles_done == 1 ? "" : "s");
  else
    snprintf(theta, n, "all %zu finished angle%s of the down chain flow: theta_stop lies "
             "below the last of them", h->angles_done, h->angles_done == 1 ? "" : "s");
  if (isnan(h->theta_deg)) snprintf(bracket, n, "%s", theta);
  else
    snprintf(bracket, n, "the chain's first angle %s: %s is only bounded by it",
             up ? "already flows" : "is already static", up ? "theta_start" : "theta_stop");
}

json_t *cr_sweep_hysteresis_to_json(const cr_sweep_hysteresis *h) {
  int up = h->chain == CR_SWEEP_CHAIN_UP, ok = 1;
  json_t *o = json_object();
  if (!o) return NULL;
  cr_json_set(o, "chain", json_string(up ? "up" : "down"), &ok);
  cr_json_set(o, up ? "theta_start_deg" : "theta_stop_deg",
              cr_dem_json_number(h->theta_deg), &ok);
  cr_json_set(o, up ? "static_below_deg" : "flowing_above_deg",
              cr_dem_json_number(h->bracket_deg), &ok);
  cr_json_set(o, "estimate_deg", cr_dem_json_number(h->estimate_deg), &ok);
  cr_json_set(o, "angles_done", json_integer((json_int_t)h->angles_done), &ok);
  cr_json_set(o, "criterion", json_string(CRITERION), &ok);
  char theta[256], bracket[256];
  cr_sweep_hysteresis_reasons(h, theta, bracket, sizeof theta);
  cr_result_reason_if_null(o, up ? "theta_start_deg" : "theta_stop_deg", theta, &ok);
  cr_result_reason_if_null(o, up ? "static_below_deg" : "flowing_above_deg", bracket, &ok);
  cr_result_reason_if_null(o, "estimate_deg", theta, &ok);
  return cr_json_done(o, ok);
}

int cr_sweep_hysteresis_write_h5(hid_t g, const cr_sweep_hysteresis *h) {
  int up = h->chain == CR_SWEEP_CHAIN_UP;
  char theta[256], bracket[256];
  cr_sweep_hysteresis_reasons(h, theta, bracket, sizeof theta);
  int rc = cr_h5_attr_string(g, "hysteresis_chain", up ? "up" : "down") |
           cr_h5_attr_double_why(g, up ? "theta_start_deg" : "theta_stop_deg",
                                 h->theta_deg, theta) |
           cr_h5_attr_double_why(g, up ? "static_below_deg" : "flowing_above_deg",
                                 h->bracket_deg, bracket) |
           cr_h5_attr_double_why(g, "hysteresis_estimate_deg", h->estimate_deg, theta) |
           cr_h5_attr_int(g, "hysteresis_angles_done", (long long)h->angles_done) |
           cr_h5_attr_string(g, "hysteresis_criterion", CRITERION);
  return rc ? -1 : 0;
}
