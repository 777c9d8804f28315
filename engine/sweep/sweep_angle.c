/*
** sweep_angle: per-run specs and seeds, and the finished-angle record (see
** sweep_angle.h).
*/
#include "sweep_angle.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "dem_angle_measure.h"
#include "h5_atomic.h"
#include "h5util.h"

static uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

static uint64_t bits_of(double v) {
  uint64_t u;
  v = v == 0 ? 0.0 : v; /* -0 and 0 are the same angle */
  memcpy(&u, &v, sizeof u);
  return u;
}

uint64_t cr_sweep_run_seed(const cr_sweep_spec *s, double theta_deg,
                           double perturbation_m) {
  uint64_t h = splitmix64((uint64_t)s->seed);
  h = splitmix64(h ^ bits_of(theta_deg));
  return splitmix64(h ^ bits_of(perturbation_m));
}

void cr_sweep_angle_spec_of(const cr_sweep_spec *s, size_t k,
                            cr_dem_angle_spec *out) {
  memset(out, 0, sizeof *out);
  double theta, amp;
  cr_sweep_spec_run_pair(s, k, &theta, &amp);
  dem_params *p = &out->sim;
  dem_params_default(p);
  p->contact = s->contact;
  /* The resolved step, so that both engines use the very same dt. */
  p->timestep_s = s->d.timestep_s;
  p->timestep_fraction = s->timestep_fraction;
  p->theta_deg = theta;
  p->gravity_m_s2 = s->gravity_m_s2;
  p->skin_m = s->d.skin_m;
  p->floor_wall = s->floor_wall;
  p->floor_z_m = 0;
  /* flat walls, or the planes behind rough walls' grains */
  cr_dem_side_walls_planes(&s->side_walls, &p->side_walls);
  p->perturbation_m = amp;
  p->perturbation_every = (long)s->perturbation_every;
  p->perturbation_fraction = s->perturbation_fraction;
  p->perturbation_interval_s = s->perturbation_interval_s;
  p->seed = cr_sweep_run_seed(s, theta, amp);
  p->threads = (int)s->threads_per_angle;
  /* tilt "ramp": from the previous angle of a chain (or level) to theta
  ** over the run's first steps; each run's clock starts at 0 */
  p->tilt_ramp.steps = cr_sweep_spec_ramp_steps(s, k);
  p->tilt_ramp.step0 = 0;
  p->tilt_ramp.from_deg = p->tilt_ramp.steps > 0 ? cr_sweep_spec_start_theta(s, k) : 0;
  out->steps = s->d.run_steps;
  cr_dem_measure_spec *m = &out->measure;
  cr_dem_measure_spec_default(m);
  m->average_last_steps = s->d.average_steps;
  m->sample_every = s->d.sample_every_steps;
  m->blocks = s->blocks;
  m->bins = s->bins_by_width ? 1 : s->bins;
  m->bin_width_d = s->bins_by_width ? s->bin_width_d : 0;
  m->weighting = s->bin_weighting ? CR_DEM_WEIGHT_CENTRE : CR_DEM_WEIGHT_VOLUME;
  m->stress_kinetic = s->stress_kinetic;
  m->min_grains = s->min_grains_per_bin;
  m->velocity_window = s->velocity_window;
  out->analysis = s->analysis;
}

/* ------------------------------------------------------------- record */

static int write_record(hid_t f, const cr_sweep_angle_record *r) {
  return cr_h5_attr_string(f, "engine", r->engine) |
         cr_h5_attr_int(f, "steps", r->steps) |
         cr_h5_attr_int(f, "grains", r->n_grains) |
         cr_h5_attr_int(f, "mobile_grains", r->n_mobile) |
         cr_h5_attr_double(f, "timestep_s", r->timestep_s) |
         cr_h5_attr_double(f, "simulated_s", r->sim_time_s) |
         cr_h5_attr_double(f, "wall_s", r->wall_s) |
         cr_h5_attr_double(f, "d_mean_m", r->d_mean_m) |
         cr_h5_attr_double(f, "rho_kg_m3", r->rho_kg_m3) |
         cr_h5_attr_double(f, "floor_z_m", r->floor_z_m) |
         cr_h5_attr_int(f, "resumed", r->resumed);
}

static int read_record(hid_t f, cr_sweep_angle_record *r) {
  long long resumed = 0;
  int rc = cr_h5_read_attr_string(f, "engine", r->engine, sizeof r->engine) |
           cr_h5_read_attr_int(f, "steps", &r->steps) |
           cr_h5_read_attr_int(f, "grains", &r->n_grains) |
           cr_h5_read_attr_int(f, "mobile_grains", &r->n_mobile) |
           cr_h5_read_attr_double(f, "timestep_s", &r->timestep_s) |
           cr_h5_read_attr_double(f, "simulated_s", &r->sim_time_s) |
           cr_h5_read_attr_double(f, "wall_s", &r->wall_s) |
           cr_h5_read_attr_double(f, "d_mean_m", &r->d_mean_m) |
           cr_h5_read_attr_double(f, "rho_kg_m3", &r->rho_kg_m3) |
           cr_h5_read_attr_double(f, "floor_z_m", &r->floor_z_m) |
           cr_h5_read_attr_int(f, "resumed", &resumed);
  r->resumed = (int)resumed;
  return rc ? -1 : 0;
}

int cr_sweep_angle_save(const char *dir, const cr_sweep_angle_record *rec,
                        const cr_dem_window *w, cr_error *err) {
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/result.h5", dir);
  cr_h5_atomic a;
  if (cr_h5_atomic_begin(&a, path, err)) return err->code;
  int rc = write_record(a.fid, rec);
  if (rc == 0) {
    hid_t g = cr_h5_group(a.fid, "window");
    rc = g < 0 ? -1 : cr_dem_window_write_h5(w, g, err);
    if (g >= 0) H5Gclose(g);
  }
  if (rc) {
    cr_h5_atomic_abort(&a);
    return cr_error_set(err, CR_EIO, "", "cannot write %s", path);
  }
  return cr_h5_atomic_commit(&a, err);
}

int cr_sweep_angle_load(const char *dir, cr_sweep_angle_record *rec,
                        cr_dem_window **w, cr_error *err) {
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/result.h5", dir);
  *w = NULL;
  memset(rec, 0, sizeof *rec);
  if (access(path, F_OK) != 0) return 1;
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  int rc = f < 0 ? -1 : read_record(f, rec);
  if (rc == 0) {
    hid_t g = H5Gopen2(f, "window", H5P_DEFAULT);
    *w = g < 0 ? NULL : cr_dem_window_read_h5(g, err);
    if (g >= 0) H5Gclose(g);
    if (!*w) rc = -1;
  }
  if (f >= 0) H5Fclose(f);
  cr_h5_unlock();
  if (rc) return cr_error_set(err, CR_EIO, "", "unreadable angle result %s", path);
  return 0;
}

int cr_sweep_angle_result(const cr_dem_angle_spec *spec,
                          const cr_sweep_angle_record *rec, cr_dem_window *w,
                          cr_dem_angle_result *res, cr_error *err) {
  memset(res, 0, sizeof *res);
  int rc = cr_dem_angle_analyse_means(w, spec, rec->d_mean_m, rec->rho_kg_m3,
                                      rec->floor_z_m, res, err);
  if (rc) return rc;
  res->timestep_s = rec->timestep_s;
  res->sim_time_s = rec->sim_time_s;
  res->steps = rec->steps;
  res->n_grains = (size_t)rec->n_grains;
  res->n_mobile = (size_t)rec->n_mobile;
  res->resumed = rec->resumed;
  return 0;
}
