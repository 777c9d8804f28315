/*
** dem_angle_measure: window and analysis of one inclination (see
** dem_angle_measure.h).
*/
#include "dem_angle_measure.h"

#include <math.h>
#include <stdlib.h>

#include "sweep_analysis.h"

int cr_dem_angle_window_opts(const cr_dem_angle_spec *spec,
                             const cr_dem_frame *f, double floor_z_m,
                             cr_dem_window_opts *o, cr_error *err) {
  const cr_dem_measure_spec *m = &spec->measure;
  cr_dem_window_opts_default(o);
  double d_mean = 0, rho = 0;
  if (cr_dem_frame_grain_means(f, &d_mean, &rho) != 0)
    return cr_error_set(err, CR_EINVAL, "params.packing",
                        "the packing has no mobile (type 1) grains");
  o->n_bins = (size_t)m->bins;
  o->bin_width_m = m->bin_width_d * d_mean;
  o->z_lo_m = floor_z_m;
  o->weighting = m->weighting;
  o->stress_kinetic = m->stress_kinetic;
  double mu_s = spec->sim.contact.friction;
  o->grain_mu_min_load = 1.0 / (3.0 * sqrt(1.0 + mu_s * mu_s));
  long long samples = m->average_last_steps / m->sample_every;
  o->samples_per_block = (size_t)(samples / m->blocks);
  return 0;
}

cr_dem_window *cr_dem_angle_open_window(const cr_dem_angle_spec *spec,
                                        const cr_dem_frame *start,
                                        double floor_z_m, cr_error *err) {
  cr_dem_window_opts o;
  if (cr_dem_angle_window_opts(spec, start, floor_z_m, &o, err) != 0)
    return NULL;
  return cr_dem_window_create(&o, start, err);
}

int cr_dem_angle_open_since_tilt(const cr_dem_angle_spec *spec,
                                 const cr_dem_frame *tilt,
                                 cr_dem_since_tilt **out, cr_error *err) {
  const cr_dem_measure_spec *m = &spec->measure;
  *out = NULL;
  if (m->velocity_window != CR_DEM_VELOCITY_SINCE_TILT) return 0;
  size_t samples = (size_t)(spec->steps / m->sample_every);
  *out = cr_dem_since_tilt_create(tilt, samples, (size_t)m->blocks, err);
  return *out ? 0 : err->code;
}

int cr_dem_angle_check_resumed(const cr_dem_angle_spec *spec,
                               const cr_dem_window *w,
                               const cr_dem_since_tilt *tilt, cr_error *err) {
  if (spec->measure.velocity_window != CR_DEM_VELOCITY_SINCE_TILT) return 0;
  if (w ? cr_dem_window_since_tilt(w) != NULL : tilt != NULL) return 0;
  return cr_error_set(err, CR_EIO, "",
                      "checkpoint: no since-tilt record for velocity_window "
                      "\"since_tilt\" (written by another build?)");
}

const double *cr_dem_angle_u_x_used(const cr_dem_angle_result *res) {
  return res->velocity_window == CR_DEM_VELOCITY_SINCE_TILT
             ? res->u_x_since_tilt_m_s
             : res->profile.val[CR_DEM_PF_U_X];
}

static double jk_se(const double *v, size_t B) {
  double mean = 0, s = 0;
  for (size_t b = 0; b < B; b++) mean += v[b] / (double)B;
  for (size_t b = 0; b < B; b++) s += (v[b] - mean) * (v[b] - mean);
  return B >= 2 ? sqrt(s * (double)(B - 1) / (double)B) : NAN;
}

/* Block b deleted: the window's estimate into val, and with since_tilt the
** since-tilt u_x with its block b deleted too into *u (else val's u_x). */
static int estimate_without(const cr_dem_window *w, const cr_dem_profile_opts *po,
                            const cr_dem_angle_result *res, size_t b,
                            double *const val[CR_DEM_PF_COUNT], double *st,
                            const double **u) {
  long wb = b < res->profile.n_blocks ? (long)b : -1;
  if (cr_dem_profile_estimate(w, po, wb, val) != 0) return -1;
  *u = val[CR_DEM_PF_U_X];
  if (res->velocity_window != CR_DEM_VELOCITY_SINCE_TILT) return 0;
  *u = st;
  return cr_dem_since_tilt_estimate(cr_dem_window_since_tilt(w),
                                    cr_dem_window_bins(w), po->min_grains,
                                    (long)b, st);
}

/* Delete-one-block jackknife of z_c, u_x(z_c), mu_c; the usable bins are
** fixed by the full profile's errors so only the data change.  The error of
** z_c includes the scan resolution (bin height / refine).  With since_tilt
** the blocks are the since-tilt record's, and deleting block b also deletes
** the window's block b (both have `blocks` blocks), so that mu's noise
** enters too. */
static int transition_errors(const cr_dem_window *w, const cr_dem_profile_opts *po,
                             const cr_dem_kink_opts *ko, cr_dem_angle_result *res) {
  const cr_dem_profile *p = &res->profile;
  int st_used = res->velocity_window == CR_DEM_VELOCITY_SINCE_TILT;
  size_t n = p->n,
         B = st_used ? cr_dem_since_tilt_blocks(cr_dem_window_since_tilt(w))
                     : p->n_blocks;
  const double *u_err = st_used ? res->u_x_since_tilt_err_m_s : p->err[CR_DEM_PF_U_X];
  res->z_c_err_m = res->u_x_c_err_m_s = res->mu_c_err = NAN;
  if (!res->transition.found || B < 2) return 0;
  double *mem = malloc(sizeof(double) * (n * (CR_DEM_PF_COUNT + 1) + 3 * B));
  if (!mem) return -1;
  double *val[CR_DEM_PF_COUNT], *st = mem + n * CR_DEM_PF_COUNT,
         *zc = st + n, *uc = zc + B, *mc = uc + B;
  for (int q = 0; q < CR_DEM_PF_COUNT; q++) val[q] = mem + n * (size_t)q;
  int all = 1;
  for (size_t b = 0; b < B && all; b++) {
    cr_dem_transition t;
    const double *u;
    if (estimate_without(w, po, res, b, val, st, &u) != 0 ||
        cr_dem_find_transition(p->z_m, u, u_err, val[res->mu_field], n, ko, &t) != 0 ||
        !t.found)
      all = 0;
    else {
      zc[b] = t.z_c_m;
      uc[b] = t.u_x_c_m_s;
      mc[b] = t.mu_c;
    }
  }
  if (all) {
    /* z_c moves on the scan grid: add its resolution (uniform, step/sqrt 12) */
    double step = p->dz_m / (double)(ko->refine ? ko->refine : 1);
    double jk = jk_se(zc, B);
    res->z_c_err_m = sqrt(jk * jk + step * step / 12.0);
    res->u_x_c_err_m_s = jk_se(uc, B);
    res->mu_c_err = jk_se(mc, B);
  }
  free(mem);
  return 0;
}

/* The since-tilt profile on the window's bins when the window carries a
** tracker; velocity_window since_tilt without one is an internal error (a
** backend that cannot track is refused by the spec reader). */
static int since_tilt_profile(cr_dem_window *w, const cr_dem_angle_spec *spec,
                              const cr_dem_profile_opts *po,
                              cr_dem_angle_result *res, cr_error *err) {
  cr_dem_since_tilt *t = cr_dem_window_since_tilt(w);
  res->velocity_window = spec->measure.velocity_window;
  if (!t)
    return res->velocity_window == CR_DEM_VELOCITY_SINCE_TILT
               ? cr_error_set(err, CR_EINTERNAL, "params.velocity_window",
                              "\"since_tilt\" asked for but the run kept no "
                              "since-tilt record")
               : 0;
  if (cr_dem_since_tilt_finish(t, err) != 0) return err->code;
  size_t n = res->profile.n;
  res->since_tilt_s = cr_dem_since_tilt_elapsed_s(t);
  res->u_x_since_tilt_m_s = malloc(sizeof(double) * (n ? n : 1));
  res->u_x_since_tilt_err_m_s = malloc(sizeof(double) * (n ? n : 1));
  if (!res->u_x_since_tilt_m_s || !res->u_x_since_tilt_err_m_s ||
      cr_dem_since_tilt_profile(t, cr_dem_window_bins(w), po->min_grains,
                                res->u_x_since_tilt_m_s,
                                res->u_x_since_tilt_err_m_s) != 0)
    return cr_error_set(err, CR_ENOMEM, "", "analysis: out of memory");
  return 0;
}

int cr_dem_angle_analyse_means(cr_dem_window *w, const cr_dem_angle_spec *spec,
                               double d_mean_m, double rho_kg_m3,
                               double floor_z_m, cr_dem_angle_result *res,
                               cr_error *err) {
  const cr_dem_analysis_spec *a = &spec->analysis;
  res->d_mean_m = d_mean_m;
  res->rho_kg_m3 = rho_kg_m3;
  res->mu_field = a->mu_field;
  if (cr_dem_window_finish(w, err) != 0) return err->code;
  cr_dem_profile_opts po = {.rho_kg_m3 = rho_kg_m3,
                            .d_mean_m = d_mean_m,
                            .min_grains = spec->measure.min_grains};
  if (cr_dem_profile_compute(w, &po, &res->profile, err) != 0) return err->code;
  if (since_tilt_profile(w, spec, &po, res, err) != 0) return err->code;
  cr_dem_kink_opts ko = a->kink;
  ko.z_min_m = floor_z_m + a->z_min_d * d_mean_m;
  cr_dem_profile *p = &res->profile;
  int st_used = res->velocity_window == CR_DEM_VELOCITY_SINCE_TILT;
  if (cr_dem_find_transition(p->z_m, cr_dem_angle_u_x_used(res),
                             st_used ? res->u_x_since_tilt_err_m_s
                                     : p->err[CR_DEM_PF_U_X],
                             p->val[res->mu_field], p->n, &ko,
                             &res->transition) != 0 ||
      transition_errors(w, &po, &ko, res) != 0)
    return cr_error_set(err, CR_ENOMEM, "", "analysis: out of memory");
  if (cr_dem_profile_surface_u_x(w, &po, a->surface_depth_d * d_mean_m,
                                 &res->surface_u_x_m_s) != 0)
    return cr_error_set(err, CR_ENOMEM, "", "analysis: out of memory");
  res->surface_flow_thickness_m = cr_dem_surface_flow_thickness(
      p->val[CR_DEM_PF_INERTIAL], p->n, p->dz_m, a->flow_inertial_min);
  res->flowing = res->surface_flow_thickness_m >=
                 a->flow_min_thickness_d * d_mean_m * (1 - 1e-12);
  return 0;
}

int cr_dem_angle_analyse(cr_dem_window *w, const cr_dem_frame *last,
                         const cr_dem_angle_spec *spec, double floor_z_m,
                         cr_dem_angle_result *res, cr_error *err) {
  double d_mean = 0, rho = 0;
  if (cr_dem_frame_grain_means(last, &d_mean, &rho) != 0)
    return cr_error_set(err, CR_EINVAL, "params.packing",
                        "the packing has no mobile (type 1) grains");
  return cr_dem_angle_analyse_means(w, spec, d_mean, rho, floor_z_m, res, err);
}

void cr_dem_angle_result_free(cr_dem_angle_result *res) {
  if (!res) return;
  cr_dem_profile_free(&res->profile);
  free(res->u_x_since_tilt_m_s);
  free(res->u_x_since_tilt_err_m_s);
  res->u_x_since_tilt_m_s = res->u_x_since_tilt_err_m_s = NULL;
}
