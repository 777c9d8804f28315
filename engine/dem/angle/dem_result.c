/*
** dem_result: HDF5 and JSON output of one angle (see dem_result.h).
*/
#include "dem_result.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5_scales.h"
#include "h5util.h"
#include "json_build.h"
#include "result_format.h"

json_t *cr_dem_json_number(double v) {
  return isfinite(v) ? json_real(v) : json_null();
}

static json_t *json_numbers(const double *v, size_t n) {
  json_t *a = json_array();
  for (size_t i = 0; a && i < n; i++)
    if (json_array_append_new(a, cr_dem_json_number(v[i])) != 0) {
      json_decref(a);
      return NULL;
    }
  return a;
}

#define NO_KINK                                                                \
  "no creep-flow transition: the velocity profile has too few usable depth "  \
  "bins for the two-branch fit (the layer did not flow, or is too thin)"
#define NO_SURFACE                                                             \
  "the surface band (measure.surface_depth_d grains deep) holds fewer grains " \
  "than measure.min_grains"

/* Why a value at z_c (z_c_m, u_x_c_m_s, mu_c and their _err) is missing;
** the same words in the JSON and the HDF5 file. */
static const char *at_zc_reason(const cr_dem_angle_result *res, const char *key) {
  if (!res->transition.found) return NO_KINK;
  if (strstr(key, "_err"))
    return "its error needs the transition found again with each time block left out, "
           "and with fewer than 2 blocks, or a block without it, there is none";
  return "no stress ratio mu at z_c (the profile has no mu there)";
}

/* Why a number of the two-branch fit itself (creep_length_m, sse, ...) is missing. */
static const char *fit_reason(const cr_dem_angle_result *res) {
  return res->transition.found ? "the two-branch fit gives no finite value for it" : NO_KINK;
}

/* The normalized curve (mu/mu_c, u/u_c) of the profile; *n points. */
static int normalized(const cr_dem_angle_result *res, double **x, double **y,
                      size_t *n) {
  const cr_dem_profile *p = &res->profile;
  *x = malloc(sizeof(double) * (p->n ? p->n : 1));
  *y = malloc(sizeof(double) * (p->n ? p->n : 1));
  if (!*x || !*y) {
    free(*x);
    free(*y);
    return -1;
  }
  *n = cr_dem_normalized_curve(cr_dem_angle_u_x_used(res), p->val[res->mu_field],
                               p->n, &res->transition, *x, *y);
  return 0;
}

static int write_profile(hid_t loc, const cr_dem_angle_result *res) {
  const cr_dem_profile *p = &res->profile;
  hid_t g = cr_h5_group(loc, "profile");
  if (g < 0) return -1;
  int rc = cr_h5_write_doubles(g, "z_m", p->z_m, p->n, "m",
                               "bin centre, height above the floor");
  char name[96], desc[256];
  for (int q = 0; rc == 0 && q < CR_DEM_PF_COUNT; q++) {
    const cr_dem_field_info *fi = &cr_dem_profile_fields[q];
    rc = cr_h5_write_doubles(g, fi->name, p->val[q], p->n, fi->units,
                             fi->description);
    snprintf(name, sizeof name, "%s_err", fi->name);
    snprintf(desc, sizeof desc, "standard error (delete-one-block jackknife) of %s",
             fi->name);
    if (rc == 0) rc = cr_h5_write_doubles(g, name, p->err[q], p->n, fi->units, desc);
  }
  if (rc == 0 && res->u_x_since_tilt_m_s)
    rc = cr_h5_write_doubles(g, "u_x_since_tilt_m_s", res->u_x_since_tilt_m_s, p->n,
                             "m/s", "net unwrapped x displacement from the tilt to "
                             "the end / elapsed time, binned at each grain's mean "
                             "height over the run") |
         cr_h5_write_doubles(g, "u_x_since_tilt_m_s_err", res->u_x_since_tilt_err_m_s,
                             p->n, "m/s", "standard error (delete-one-block "
                             "jackknife over the run's time blocks) of "
                             "u_x_since_tilt_m_s") |
         cr_h5_attr_double(g, "since_tilt_s", res->since_tilt_s);
  if (rc == 0)
    rc = cr_h5_attr_double(g, "dz_m", p->dz_m) |
         cr_h5_attr_double(g, "z_lo_m", p->z_lo_m) |
         cr_h5_attr_double(g, "layer_top_m", p->top_m) |
         cr_h5_attr_double(g, "window_s", p->window_s) |
         cr_h5_attr_int(g, "blocks", (long long)p->n_blocks) |
         cr_h5_attr_int(g, "samples", (long long)p->n_samples) |
         cr_h5_attr_int(g, "stress_samples", (long long)p->n_stress_samples);
  if (rc == 0) rc = cr_h5_scale_group(g, "z_m");
  H5Gclose(g);
  return rc ? -1 : 0;
}

static int write_transition(hid_t loc, const cr_dem_angle_result *res) {
  const cr_dem_transition *t = &res->transition;
  hid_t g = cr_h5_group(loc, "transition");
  if (g < 0) return -1;
  int rc = cr_h5_attr_int(g, "found", t->found) |
           cr_h5_attr_double_why(g, "z_c_m", t->z_c_m, at_zc_reason(res, "z_c_m")) |
           cr_h5_attr_double_why(g, "z_c_err_m", res->z_c_err_m, at_zc_reason(res, "_err")) |
           cr_h5_attr_double_why(g, "u_x_c_m_s", t->u_x_c_m_s, at_zc_reason(res, "u_x_c_m_s")) |
           cr_h5_attr_double_why(g, "u_x_c_err_m_s", res->u_x_c_err_m_s,
                                 at_zc_reason(res, "_err")) |
           cr_h5_attr_double_why(g, "mu_c", t->mu_c, at_zc_reason(res, "mu_c")) |
           cr_h5_attr_double_why(g, "mu_c_err", res->mu_c_err, at_zc_reason(res, "_err")) |
           cr_h5_attr_double_why(g, "creep_length_m", t->creep_length_m, fit_reason(res)) |
           cr_h5_attr_double_why(g, "flow_slope_1_m", t->flow_slope_1_m, fit_reason(res)) |
           cr_h5_attr_string(g, "flow_model", cr_dem_flow_branch_names[t->flow_model]) |
           cr_h5_attr_double_why(g, "sse", t->sse, fit_reason(res)) |
           cr_h5_attr_double_why(g, "sse_one_line", t->sse_one_line, fit_reason(res)) |
           cr_h5_attr_int(g, "bins_used", (long long)t->n_used) |
           cr_h5_attr_double_why(g, "surface_u_x_m_s", res->surface_u_x_m_s, NO_SURFACE) |
           cr_h5_attr_double(g, "surface_flow_thickness_m",
                             res->surface_flow_thickness_m) |
           cr_h5_attr_int(g, "flowing", res->flowing) |
           cr_h5_attr_string(g, "velocity_window",
                             cr_dem_velocity_window_names[res->velocity_window]);
  H5Gclose(g);
  if (rc) return -1;
  double *x, *y;
  size_t n;
  if (normalized(res, &x, &y, &n) != 0) return -1;
  g = cr_h5_group(loc, "normalized");
  rc = g < 0 ? -1 : 0;
  if (rc == 0)
    rc = cr_h5_write_doubles(g, "mu_over_mu_c", x, n, "1", "mu / mu_c per usable bin") |
         cr_h5_write_doubles(g, "u_over_u_c", y, n, "1", "u_x / u_x(z_c) per usable bin");
  /* the curve u/u_c against mu/mu_c */
  if (rc == 0) rc = cr_h5_scale_group(g, "mu_over_mu_c");
  if (g >= 0) H5Gclose(g);
  free(x);
  free(y);
  return rc ? -1 : 0;
}

/* The kicks of a sparse or timed perturbation (perturbation_fraction < 1 or
** perturbation_interval_s given): the run counts its steps from 0, a kick
** on every step that is a multiple of every_steps.  0 when the run used
** neither (its result keeps the form it always had). */
typedef struct kick_report {
  long every_steps;
  long long kicks, grains_per_kick;
} kick_report;

static int kick_report_of(const cr_dem_angle_spec *spec,
                          const cr_dem_angle_result *res, kick_report *k) {
  const dem_params *p = &spec->sim;
  if (p->perturbation_fraction >= 1 && p->perturbation_interval_s <= 0)
    return 0;
  cr_error err = {0};
  if (dem_perturbation_every_steps(p, res->timestep_s, &k->every_steps, &err))
    k->every_steps = 0; /* not reached: the run resolved it */
  int on = p->perturbation_m > 0 && k->every_steps > 0;
  k->kicks = on ? res->steps / k->every_steps : 0;
  k->grains_per_kick =
      on ? (long long)dem_perturbation_grains_per_kick(p, res->n_mobile) : 0;
  return 1;
}

static int write_kicks(hid_t loc, const cr_dem_angle_spec *spec,
                       const cr_dem_angle_result *res) {
  kick_report k;
  if (!kick_report_of(spec, res, &k)) return 0;
  hid_t g = cr_h5_group(loc, "perturbation");
  if (g < 0) return -1;
  int rc = cr_h5_attr_double(g, "fraction", spec->sim.perturbation_fraction) |
           cr_h5_attr_double(g, "interval_s", spec->sim.perturbation_interval_s) |
           cr_h5_attr_int(g, "every_steps", k.every_steps) |
           cr_h5_attr_int(g, "kicks", k.kicks) |
           cr_h5_attr_int(g, "grains_per_kick", k.grains_per_kick);
  H5Gclose(g);
  return rc ? -1 : 0;
}

/* {fraction, interval_s (null: in steps), every_steps, kicks,
** grains_per_kick}, or NULL when kick_report_of has nothing to say. */
static json_t *kicks_json(const cr_dem_angle_spec *spec,
                          const cr_dem_angle_result *res, int *ok) {
  kick_report k;
  if (!kick_report_of(spec, res, &k)) return NULL;
  const dem_params *p = &spec->sim;
  json_t *o = json_pack(
      "{s:f, s:o, s:I, s:I, s:I}", "fraction", p->perturbation_fraction,
      "interval_s",
      p->perturbation_interval_s > 0 ? json_real(p->perturbation_interval_s)
                                     : json_null(),
      "every_steps", (json_int_t)k.every_steps, "kicks", (json_int_t)k.kicks,
      "grains_per_kick", (json_int_t)k.grains_per_kick);
  if (!o) *ok = 0;
  return o;
}

int cr_dem_result_write_h5(hid_t loc, const cr_dem_angle_spec *spec,
                           const cr_dem_angle_result *res) {
  int rc = cr_h5_attr_double(loc, "theta_deg", spec->sim.theta_deg) |
           cr_h5_attr_double(loc, "perturbation_m", spec->sim.perturbation_m) |
           cr_h5_attr_double(loc, "timestep_s", res->timestep_s) |
           cr_h5_attr_double(loc, "simulated_s", res->sim_time_s) |
           cr_h5_attr_int(loc, "steps", res->steps) |
           cr_h5_attr_int(loc, "grains", (long long)res->n_grains) |
           cr_h5_attr_int(loc, "mobile_grains", (long long)res->n_mobile) |
           cr_h5_attr_double(loc, "d_mean_m", res->d_mean_m) |
           cr_h5_attr_double(loc, "rho_kg_m3", res->rho_kg_m3);
  if (rc || write_kicks(loc, spec, res)) return -1;
  return write_profile(loc, res) || write_transition(loc, res) ? -1 : 0;
}

static json_t *profile_json(const cr_dem_angle_result *res) {
  const cr_dem_profile *p = &res->profile;
  json_t *o = json_object();
  if (!o || json_object_set_new(o, "z_m", json_numbers(p->z_m, p->n))) goto fail;
  char name[96];
  for (int q = 0; q < CR_DEM_PF_COUNT; q++) {
    const char *fname = cr_dem_profile_fields[q].name;
    snprintf(name, sizeof name, "%s_err", fname);
    if (json_object_set_new(o, fname, json_numbers(p->val[q], p->n)) ||
        json_object_set_new(o, name, json_numbers(p->err[q], p->n)))
      goto fail;
  }
  if (res->u_x_since_tilt_m_s &&
      (json_object_set_new(o, "u_x_since_tilt_m_s",
                           json_numbers(res->u_x_since_tilt_m_s, p->n)) ||
       json_object_set_new(o, "u_x_since_tilt_m_s_err",
                           json_numbers(res->u_x_since_tilt_err_m_s, p->n))))
    goto fail;
  return o;
fail:
  json_decref(o);
  return NULL;
}

static json_t *transition_json(const cr_dem_transition *t) {
  return json_pack("{s:b, s:o, s:s, s:o, s:o, s:o, s:I, s:I, s:I}", "found",
                   t->found, "creep_length_m", cr_dem_json_number(t->creep_length_m),
                   "flow_model", cr_dem_flow_branch_names[t->flow_model],
                   "flow_slope_1_m", cr_dem_json_number(t->flow_slope_1_m), "sse",
                   cr_dem_json_number(t->sse), "sse_one_line",
                   cr_dem_json_number(t->sse_one_line), "bins_used",
                   (json_int_t)t->n_used, "bins_below", (json_int_t)t->n_below,
                   "bins_above", (json_int_t)t->n_above);
}

static json_t *run_json(const cr_dem_angle_spec *spec,
                        const cr_dem_angle_result *r) {
  const cr_dem_profile *p = &r->profile;
  json_t *o = json_pack(
      "{s:I, s:I, s:I, s:f, s:f, s:f, s:I, s:I, s:f, s:f, s:f, s:I, s:f, s:b}",
      "grains", (json_int_t)r->n_grains, "mobile_grains", (json_int_t)r->n_mobile,
      "steps", (json_int_t)r->steps, "timestep_s", r->timestep_s, "simulated_s",
      r->sim_time_s, "window_s", p->window_s, "blocks", (json_int_t)p->n_blocks,
      "samples", (json_int_t)p->n_samples, "d_mean_m", r->d_mean_m, "rho_kg_m3",
      r->rho_kg_m3, "layer_top_m", p->top_m, "bins", (json_int_t)p->n, "dz_m",
      p->dz_m, "resumed", r->resumed);
  int ok = o != NULL;
  json_t *kicks = ok ? kicks_json(spec, r, &ok) : NULL;
  if (kicks) cr_json_set(o, "perturbation", kicks, &ok);
  return cr_json_done(o, ok);
}

static json_t *normalized_json(const cr_dem_angle_result *res) {
  double *x, *y;
  size_t n;
  if (normalized(res, &x, &y, &n) != 0) return NULL;
  json_t *o = json_pack("{s:o, s:o}", "mu_over_mu_c", json_numbers(x, n),
                        "u_over_u_c", json_numbers(y, n));
  free(x);
  free(y);
  return o;
}

/* "KEY_reason" beside each null of the measured fields: why it is missing. */
static void add_reasons(json_t *o, const cr_dem_angle_result *res, int *ok) {
  static const char *const at_zc[] = {"z_c_m", "z_c_err_m", "u_x_c_m_s", "u_x_c_err_m_s", "mu_c",
                                      "mu_c_err"};
  for (size_t i = 0; i < sizeof at_zc / sizeof at_zc[0]; i++)
    cr_result_reason_if_null(o, at_zc[i], at_zc_reason(res, at_zc[i]), ok);
  cr_result_reason_if_null(o, "surface_u_x_m_s", NO_SURFACE, ok);
  /* the two-branch fit's own numbers exist only where it found the kink */
  static const char *const fit_keys[] = {"creep_length_m", "flow_slope_1_m", "sse", "sse_one_line"};
  json_t *tr = json_object_get(o, "transition");
  for (size_t i = 0; tr && i < sizeof fit_keys / sizeof fit_keys[0]; i++)
    cr_result_reason_if_null(tr, fit_keys[i], fit_reason(res), ok);
  json_t *kicks = json_object_get(json_object_get(o, "run"), "perturbation");
  if (kicks)
    cr_result_reason_if_null(kicks, "interval_s", "no perturbation_interval_s: the kicks are "
                             "spaced in steps (every_steps), not in seconds", ok);
}

json_t *cr_dem_result_to_json(const cr_dem_angle_spec *spec,
                              const cr_dem_angle_result *res) {
  const cr_dem_transition *t = &res->transition;
  json_t *o = json_pack(
      "{s:f, s:f, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:b, s:o, s:o, s:o, s:o}",
      "theta_deg", spec->sim.theta_deg, "perturbation_m", spec->sim.perturbation_m,
      "z_c_m", cr_dem_json_number(t->z_c_m), "z_c_err_m",
      cr_dem_json_number(res->z_c_err_m), "u_x_c_m_s",
      cr_dem_json_number(t->u_x_c_m_s), "u_x_c_err_m_s",
      cr_dem_json_number(res->u_x_c_err_m_s), "mu_c", cr_dem_json_number(t->mu_c),
      "mu_c_err", cr_dem_json_number(res->mu_c_err), "surface_u_x_m_s",
      cr_dem_json_number(res->surface_u_x_m_s), "surface_flow_thickness_m",
      cr_dem_json_number(res->surface_flow_thickness_m), "flowing", res->flowing,
      "transition", transition_json(t), "profile", profile_json(res),
      "normalized", normalized_json(res), "run", run_json(spec, res));
  /* absent: "average_last" (results of specs without the field unchanged) */
  int ok = o != NULL;
  add_reasons(o, res, &ok);
  if (res->velocity_window != CR_DEM_VELOCITY_AVERAGE_LAST) {
    cr_json_set(o, "velocity_window",
                json_string(cr_dem_velocity_window_names[res->velocity_window]), &ok);
    cr_json_set(o, "since_tilt_s", json_real(res->since_tilt_s), &ok);
  }
  return cr_json_done(o, ok);
}
