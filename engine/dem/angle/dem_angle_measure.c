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

static double jk_se(const double *v, size_t B) {
  double mean = 0, s = 0;
  for (size_t b = 0; b < B; b++) mean += v[b] / (double)B;
  for (size_t b = 0; b < B; b++) s += (v[b] - mean) * (v[b] - mean);
  return B >= 2 ? sqrt(s * (double)(B - 1) / (double)B) : NAN;
}

/* Delete-one-block jackknife of z_c, u_x(z_c), mu_c; the usable bins are
** fixed by the full profile's errors so only the data change.  The error of
** z_c includes the scan resolution (bin height / refine). */
static int transition_errors(const cr_dem_window *w, const cr_dem_profile_opts *po,
                             const cr_dem_kink_opts *ko, cr_dem_angle_result *res) {
  const cr_dem_profile *p = &res->profile;
  size_t n = p->n, B = p->n_blocks;
  res->z_c_err_m = res->u_x_c_err_m_s = res->mu_c_err = NAN;
  if (!res->transition.found || B < 2) return 0;
  double *mem = malloc(sizeof(double) * (n * CR_DEM_PF_COUNT + 3 * B));
  if (!mem) return -1;
  double *val[CR_DEM_PF_COUNT], *zc = mem + n * CR_DEM_PF_COUNT, *uc = zc + B,
         *mc = uc + B;
  for (int q = 0; q < CR_DEM_PF_COUNT; q++) val[q] = mem + n * (size_t)q;
  int all = 1;
  for (size_t b = 0; b < B && all; b++) {
    cr_dem_transition t;
    if (cr_dem_profile_estimate(w, po, (long)b, val) != 0 ||
        cr_dem_find_transition(p->z_m, val[CR_DEM_PF_U_X], p->err[CR_DEM_PF_U_X],
                               val[res->mu_field], n, ko, &t) != 0 ||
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
  cr_dem_kink_opts ko = a->kink;
  ko.z_min_m = floor_z_m + a->z_min_d * d_mean_m;
  cr_dem_profile *p = &res->profile;
  if (cr_dem_find_transition(p->z_m, p->val[CR_DEM_PF_U_X], p->err[CR_DEM_PF_U_X],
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
  if (res) cr_dem_profile_free(&res->profile);
}
