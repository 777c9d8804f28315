/*
** params: defaults and checks of dem_params, the Rayleigh time and the
** time-step rule (dem.h; docs/dem-engine.md "Time step").
*/
#include <limits.h>
#include <math.h>
#include <string.h>

#include "contact.h"
#include "dem.h"
#include "spec_reader.h"

void dem_params_default(dem_params *p) {
  memset(p, 0, sizeof *p);
  dem_contact_default(&p->contact);
  p->timestep_s = 0.0;
  p->timestep_fraction = 0.04;
  p->theta_deg = 0.0;
  p->gravity_m_s2 = 9.81;
  p->skin_m = 0.001;
  p->floor_wall = 1;
  p->floor_z_m = 0.0;
  p->side_walls.type = DEM_SIDE_WALLS_NONE;
  p->side_walls.friction = NAN;
  p->perturbation_m = 0.0;
  p->perturbation_every = 1;
  p->perturbation_fraction = 1.0;
  p->perturbation_interval_s = 0.0;
  p->seed = 1;
  p->threads = 1;
  p->sort_every = 20;
}

static int finite_ge(double v, double lo, const char *f, cr_error *err) {
  if (!isfinite(v)) return cr_error_set(err, CR_EINVAL, f, "must be finite");
  return cr_rule_ge(v, lo, f, err);
}

double dem_params_theta_at(const dem_params *p, long long step) {
  const dem_tilt_ramp *r = &p->tilt_ramp;
  if (r->steps <= 0 || step >= r->step0 + r->steps) return p->theta_deg;
  if (step <= r->step0) return r->from_deg;
  double f = (double)(step - r->step0) / (double)r->steps;
  return r->from_deg + (p->theta_deg - r->from_deg) * f;
}

static int check_tilt_ramp(const dem_tilt_ramp *r, cr_error *err) {
  if (r->steps < 0 || r->step0 < 0)
    return cr_error_set(err, CR_EINVAL, "params.tilt_ramp",
                        "steps and step0 must be >= 0");
  if (r->steps > 0 && (!isfinite(r->from_deg) || r->from_deg < -90 || r->from_deg > 90))
    return cr_error_set(err, CR_EINVAL, "params.tilt_ramp",
                        "from_deg must be in [-90, 90]");
  return 0;
}

static int check_side_walls(const dem_side_walls *w, cr_error *err) {
  if (w->type != DEM_SIDE_WALLS_NONE && w->type != DEM_SIDE_WALLS_FLAT)
    return cr_error_set(err, CR_EINVAL, "params.side_walls.type",
                        "must be none or flat");
  if (isnan(w->friction)) return 0; /* the grains' */
  return finite_ge(w->friction, 0, "params.side_walls.friction", err);
}

double dem_side_walls_friction(const dem_params *p) {
  return isnan(p->side_walls.friction) ? p->contact.friction
                                       : p->side_walls.friction;
}

/* Three of the largest grains side by side: narrower, a grain could touch
** both walls at once, which the one-history-per-fix wall of LAMMPS (and so
** the engine's) does not model. */
int dem_params_check_box(const dem_params *p, const double lo[3],
                         const double hi[3], double r_max_m, cr_error *err) {
  if (p->side_walls.type == DEM_SIDE_WALLS_NONE) return 0;
  double width = hi[1] - lo[1], need = 3 * (2 * r_max_m);
  if (!(width >= need))
    return cr_error_set(err, CR_EINVAL, "params.side_walls",
                        "the packing's box is %g m wide in y, narrower than "
                        "3 d_max = %g m: side walls need at least that",
                        width, need);
  return 0;
}

double dem_neighbour_cutoff_m(double r_max_m, double skin_m) { return 2 * r_max_m + skin_m; }

int dem_cells_across(double width_m, double cutoff_m) {
  double n = floor(width_m / cutoff_m);
  if (!(n >= 0)) return 0;
  return n < INT_MAX ? (int)n : INT_MAX;
}

static int check_sparse_perturbation(const dem_params *p, cr_error *err) {
  double f = p->perturbation_fraction;
  if (!isfinite(f) || !(f > 0) || f > 1)
    return cr_error_set(err, CR_EINVAL, "params.perturbation_fraction",
                        "must be in (0, 1], got %g", f);
  return finite_ge(p->perturbation_interval_s, 0,
                   "params.perturbation_interval_s", err);
}

int dem_perturbation_interval_steps(double interval_s, double dt_s,
                                    long *steps, cr_error *err) {
  double n = interval_s / dt_s;
  if (!(n >= 1))
    return cr_error_set(err, CR_EINVAL, "params.perturbation_interval_s",
                        "%g s is shorter than the time step %g s", interval_s,
                        dt_s);
  if (n > 1e15)
    return cr_error_set(err, CR_EINVAL, "params.perturbation_interval_s",
                        "%g s is more than 1e15 time steps", interval_s);
  *steps = lround(n);
  return 0;
}

int dem_perturbation_every_steps(const dem_params *p, double dt_s,
                                 long *every, cr_error *err) {
  if (p->perturbation_interval_s > 0)
    return dem_perturbation_interval_steps(p->perturbation_interval_s, dt_s,
                                           every, err);
  *every = p->perturbation_every;
  return 0;
}

size_t dem_perturbation_grains_per_kick(const dem_params *p, size_t n_mobile) {
  if (p->perturbation_fraction >= 1) return n_mobile;
  size_t m = (size_t)floor(p->perturbation_fraction * (double)n_mobile + 0.5);
  return m == 0 && n_mobile > 0 ? 1 : m;
}

int dem_params_check(const dem_params *p, cr_error *err) {
  /* The law's own rules, the same code as the spec readers'. */
  if (dem_contact_check(&p->contact, "params.contact", err)) return -1;
  if (finite_ge(p->timestep_s, 0, "params.timestep_s", err)) return -1;
  if (p->timestep_s == 0 &&
      (!isfinite(p->timestep_fraction) || p->timestep_fraction <= 0 ||
       p->timestep_fraction > 1))
    return cr_error_set(err, CR_EINVAL, "params.timestep_fraction",
                        "must be in (0, 1]");
  if (!isfinite(p->theta_deg) ||
      cr_rule_range(p->theta_deg, -90, 90, "params.theta_deg", err))
    return cr_error_set(err, CR_EINVAL, "params.theta_deg",
                        "must be in [-90, 90]");
  if (finite_ge(p->gravity_m_s2, 0, "params.gravity_m_s2", err)) return -1;
  if (!isfinite(p->skin_m) || p->skin_m <= 0)
    return cr_error_set(err, CR_EINVAL, "params.skin_m", "must be > 0");
  if (!isfinite(p->floor_z_m))
    return cr_error_set(err, CR_EINVAL, "params.floor_z_m", "must be finite");
  if (check_side_walls(&p->side_walls, err)) return -1;
  if (check_tilt_ramp(&p->tilt_ramp, err)) return -1;
  if (finite_ge(p->perturbation_m, 0, "params.perturbation_m", err)) return -1;
  if (p->perturbation_every < 1)
    return cr_error_set(err, CR_EINVAL, "params.perturbation_every",
                        "must be >= 1, got %ld", p->perturbation_every);
  if (check_sparse_perturbation(p, err)) return -1;
  if (p->threads < 1 || p->threads > DEM_THREADS_MAX)
    return cr_error_set(err, CR_EINVAL, "params.threads",
                        "must be in [1, %d], got %d", DEM_THREADS_MAX,
                        p->threads);
  if (p->sort_every < 0)
    return cr_error_set(err, CR_EINVAL, "params.sort_every", "must be >= 0");
  return 0;
}

double dem_rayleigh_time_s(double radius_m, double density_kg_m3, double E_Pa,
                           double poisson) {
  double G = E_Pa / (2 * (1 + poisson));
  return M_PI * radius_m * sqrt(density_kg_m3 / G) /
         (0.1631 * poisson + 0.8766);
}

/* Shortest Rayleigh time of the packing's grains (mobile ones; all if
** none is): the grain dem_packing_step_figures_of picks, as a sweep's
** validator picks it from a packing's summary. */
static double min_rayleigh(const dem_params *p, const dem_state *s) {
  if (s->n == 0) return INFINITY;
  dem_packing_step_figures m;
  dem_packing_step_figures_of(s, &m);
  return dem_packing_rayleigh_time_s(&m, p->contact.E_Pa, p->contact.poisson);
}

int dem_timestep_resolve(const dem_params *p, const dem_state *s,
                         double *dt_s, cr_error *err) {
  double tr = min_rayleigh(p, s);
  if (!isfinite(tr) || tr <= 0)
    return cr_error_set(err, CR_EINVAL, "params.timestep_s",
                        "no grains to derive a time step from");
  double dt = p->timestep_s > 0 ? p->timestep_s : p->timestep_fraction * tr;
  if (dt > tr)
    return cr_error_set(err, CR_EINVAL, "params.timestep_s",
                        "%g s is above the Rayleigh time %g s of the "
                        "smallest grain (use <= %g s, e.g. 0.04 T_R = %g s)",
                        dt, tr, tr, 0.04 * tr);
  *dt_s = dt;
  return 0;
}
