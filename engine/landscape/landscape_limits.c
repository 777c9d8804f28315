/*
** landscape_limits: the cost estimates of a landscape job and the daemon's
** limits on them (see landscape_limits.h).
*/
#include "landscape_limits.h"

#include <string.h>

#include "settings.h"

/* The widest number jansson writes (%.17g: "-2.2250738585072014e-308")
** and its separator. */
#define JSON_NUMBER_BYTES 26.0
#define H5_VALUE_BYTES 8.0

void cr_landscape_limits_default(cr_landscape_limits *l) {
  memset(l, 0, sizeof *l);
  l->max_cell_steps = 1e13;
  l->max_result_json_bytes = 64.0 * 1024 * 1024;
  l->max_result_h5_bytes = 1024.0 * 1024 * 1024;
}

int cr_landscape_limits_from_settings(const json_t *settings, cr_landscape_limits *l,
                                      cr_error *err) {
  cr_landscape_limits_default(l);
  if (cr_settings_number(settings, "landscape_max_cell_steps", &l->max_cell_steps, err) ||
      cr_settings_number(settings, "landscape_max_result_json_bytes",
                         &l->max_result_json_bytes, err) ||
      cr_settings_number(settings, "landscape_max_result_h5_bytes",
                         &l->max_result_h5_bytes, err))
    return -1;
  return 0;
}

/* The final profile, the exact steady state and the snapshots. */
static double profiles(const cr_landscape_params *p) {
  return (double)p->n_snapshots + 2.0;
}

static double json_bytes(const cr_landscape_params *p) {
  double points = (double)p->cells + 1;
  if (points > (double)p->result_max_points) points = (double)p->result_max_points;
  double numbers = 5.0 * points * profiles(p) + 5.0 * (double)p->observed.n;
  return numbers * JSON_NUMBER_BYTES;
}

static double h5_bytes(const cr_landscape_params *p) {
  double per_profile = 3.0 * ((double)p->cells + 1);
  return (per_profile * profiles(p) + 2.0 * (double)p->cells) * H5_VALUE_BYTES;
}

int cr_landscape_check_cost(const cr_landscape_params *p, const cr_landscape_limits *l,
                            cr_error *err) {
  double cell_steps = (double)p->cells * (double)p->max_steps;
  if (cell_steps > l->max_cell_steps)
    return cr_error_set(err, CR_EINVAL, "params.solver.max_steps",
                        "estimated cost %ld cells x %lld steps = %.4g cell-steps exceeds "
                        "this server's limit of %.4g cell-steps "
                        "(landscape_max_cell_steps); lower solver.max_steps or cells",
                        p->cells, p->max_steps, cell_steps, l->max_cell_steps);
  double jb = json_bytes(p);
  if (jb > l->max_result_json_bytes)
    return cr_error_set(err, CR_EINVAL, "params.snapshots_yr",
                        "estimated result.json of %.4g bytes (%.0f profiles of up to "
                        "%ld points) exceeds this server's limit of %.4g bytes "
                        "(landscape_max_result_json_bytes); use fewer snapshots or a "
                        "smaller result_max_points",
                        jb, profiles(p), p->result_max_points, l->max_result_json_bytes);
  double hb = h5_bytes(p);
  if (hb > l->max_result_h5_bytes)
    return cr_error_set(err, CR_EINVAL, "params.snapshots_yr",
                        "estimated result.h5 of %.4g bytes (%.0f profiles of %ld cells) "
                        "exceeds this server's limit of %.4g bytes "
                        "(landscape_max_result_h5_bytes); use fewer snapshots or cells",
                        hb, profiles(p), p->cells, l->max_result_h5_bytes);
  return 0;
}
