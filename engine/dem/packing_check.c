/*
** packing_check: the physical rules of a packing (dem.h), the one checker
** that an upload (server/packings.c), a sweep or `dem` job loading one
** (engine/sweep/sweep_packing.c, engine/dem/kind/dem_kind.c) and every
** engine start (sim.c, dem_sim_prepare) run.
**
** Why each rule: a coordinate far outside the box made the neighbour wrap
** loop ~10^17 times (and overflow the image count); a velocity of 1e300
** does the same after one step; an image count near INT_MAX overflows on
** the next wrap; duplicate ids break the contact history (it is filed by
** partner id) and the LAMMPS data a sweep writes; an unknown type is
** neither mobile nor frozen in LAMMPS's fix groups; a subnormal length is
** a reader's garbage (see subnormal()).
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"

static int cmp_ll(const void *a, const void *b) {
  long long x = *(const long long *)a, y = *(const long long *)b;
  return (x > y) - (x < y);
}

/* A duplicate id, or 0; -1 when out of memory. */
static long long duplicate_id(const dem_state *s) {
  long long *ids = malloc((s->n ? s->n : 1) * sizeof *ids);
  if (!ids) return -1;
  memcpy(ids, s->id, s->n * sizeof *ids);
  qsort(ids, s->n, sizeof *ids, cmp_ll);
  long long dup = 0;
  for (size_t k = 1; k < s->n && !dup; k++)
    if (ids[k] == ids[k - 1]) dup = ids[k];
  free(ids);
  return dup;
}

/* A length (m) or mass (kg) of a packing that is subnormal, below
** DBL_MIN = 2.2e-308, is no physical value, and no computation of the
** engine's yields one (a wrapped coordinate is a multiple of the box's
** rounding, some 1e-18 m).  It is what 8 bytes of a pointer read as a
** double look like (a heap address 0x0000_55xx_xxxx_xxxx is 4.7e-310):
** HDF5 1.10.8 read one past its own buffer into a box bound of a corrupt
** file (tests/server/hdf5-hostile/attribute-message-over-read.h5) and
** the packing passed every other rule. */
static int subnormal(double v) { return fpclassify(v) == FP_SUBNORMAL; }

static int check_box(const dem_state *s, const char *field, cr_error *err) {
  for (int k = 0; k < 3; k++) {
    if (!isfinite(s->lo[k]) || !isfinite(s->hi[k]) || !(s->hi[k] > s->lo[k]) ||
        !isfinite(s->hi[k] - s->lo[k]))
      return cr_error_set(err, CR_EINVAL, field,
                          "the box is empty or not finite in %c", "xyz"[k]);
    if (subnormal(s->lo[k]) || subnormal(s->hi[k]))
      return cr_error_set(err, CR_EINVAL, field,
                          "the box's bound in %c (%g, %g m) is subnormal, below any "
                          "physical length: a corrupt file", "xyz"[k], s->lo[k], s->hi[k]);
  }
  return 0;
}

/* x and y: within one period of the box (the engine wraps one period per
** neighbour build, and a state saved between builds may lie up to skin/2
** outside); z: within one grain diameter of the box's floor and top. */
static int check_position(const dem_state *s, size_t i, const char *field,
                          cr_error *err) {
  double p[3] = {s->x[i], s->y[i], s->z[i]};
  for (int k = 0; k < 3; k++) {
    double slack = k < 2 ? s->hi[k] - s->lo[k] : 2 * s->radius[i];
    if (!isfinite(p[k]) || p[k] < s->lo[k] - slack || p[k] > s->hi[k] + slack)
      return cr_error_set(err, CR_EINVAL, field,
                          "grain %lld: %c = %g m is outside the box [%g, %g] m", s->id[i],
                          "xyz"[k], p[k], s->lo[k], s->hi[k]);
    if (subnormal(p[k]))
      return cr_error_set(err, CR_EINVAL, field,
                          "grain %lld: %c = %g m is subnormal, below any physical length: "
                          "a corrupt file", s->id[i], "xyz"[k], p[k]);
  }
  int img[3] = {s->ix[i], s->iy[i], s->iz[i]};
  for (int k = 0; k < 3; k++)
    if (img[k] > DEM_IMAGE_MAX || img[k] < -DEM_IMAGE_MAX)
      return cr_error_set(err, CR_EINVAL, field,
                          "grain %lld: image count %c = %d is beyond +-%d", s->id[i],
                          "xyz"[k], img[k], DEM_IMAGE_MAX);
  return 0;
}

static double grain_speed(const dem_state *s, size_t i) {
  return sqrt(s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
}

static double grain_spin(const dem_state *s, size_t i) {
  return sqrt(s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i]);
}

/* Speed and the surface speed of the spin, both at most speed_max. */
static int check_motion(const dem_state *s, size_t i, double speed_max,
                        const char *field, cr_error *err) {
  double v = grain_speed(s, i), w = grain_spin(s, i);
  if (!isfinite(v) || v > speed_max)
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld: speed %g m/s is above %g m/s", s->id[i], v,
                        speed_max);
  if (!isfinite(w) || w * s->radius[i] > speed_max)
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld: spin %g rad/s (surface speed %g m/s) is above "
                        "%g m/s", s->id[i], w, w * s->radius[i], speed_max);
  return 0;
}

static int check_grain(const dem_state *s, size_t i, const dem_packing_rules *r,
                       const char *field, cr_error *err) {
  if (s->id[i] < 1)
    return cr_error_set(err, CR_EINVAL, field, "grain id %lld must be >= 1", s->id[i]);
  if (s->type[i] != DEM_TYPE_MOBILE && s->type[i] != DEM_TYPE_FROZEN)
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld: type %d is unknown (%d mobile, %d frozen base)",
                        s->id[i], s->type[i], DEM_TYPE_MOBILE, DEM_TYPE_FROZEN);
  double rad = s->radius[i], m = s->mass[i];
  if (!(rad > 0) || !isfinite(rad) || !(m > 0) || !isfinite(m) || subnormal(rad) ||
      subnormal(m))
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld has radius %g m and mass %g kg (both must be > 0, "
                        "and not subnormal)",
                        s->id[i], rad, m);
  /* the declared range, to a rounding of its stored value */
  if (r->r_max_m > 0 && (rad < r->r_min_m * (1 - 1e-12) || rad > r->r_max_m * (1 + 1e-12)))
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld: radius %g m is outside the declared range [%g, %g] m",
                        s->id[i], rad, r->r_min_m, r->r_max_m);
  if (2 * rad > s->hi[0] - s->lo[0] || 2 * rad > s->hi[1] - s->lo[1])
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld: diameter %g m is wider than the box", s->id[i],
                        2 * rad);
  if (check_position(s, i, field, err)) return -1;
  return check_motion(s, i, r->speed_max_m_s, field, err);
}

void dem_packing_rules_default(dem_packing_rules *r) {
  memset(r, 0, sizeof *r);
  r->speed_max_m_s = DEM_PACKING_SPEED_MAX_M_S;
}

int dem_packing_check(const dem_state *s, const dem_packing_rules *r,
                      const char *field, cr_error *err) {
  if (check_box(s, field, err)) return err->code;
  for (size_t i = 0; i < s->n; i++)
    if (check_grain(s, i, r, field, err)) return err->code;
  long long dup = duplicate_id(s);
  if (dup < 0) return cr_error_set(err, CR_ENOMEM, field, "out of memory");
  if (dup > 0)
    return cr_error_set(err, CR_EINVAL, field, "grain id %lld appears twice", dup);
  return 0;
}

/* The grain of the shortest Rayleigh time, which is proportional to
** r sqrt(rho) for every modulus: mobile grains first, all if none is. */
static void rayleigh_grain(const dem_state *s, dem_packing_step_figures *m) {
  double best = INFINITY;
  for (int pass = 0; pass < 2 && !isfinite(best); pass++)
    for (size_t i = 0; i < s->n; i++) {
      if (pass == 0 && s->type[i] == DEM_TYPE_FROZEN) continue;
      double r = s->radius[i], rho = s->mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
      double key = r * sqrt(rho);
      if (key < best) {
        best = key;
        m->rayleigh_r_m = r;
        m->rayleigh_density_kg_m3 = rho;
      }
    }
}

double dem_packing_rayleigh_time_s(const dem_packing_step_figures *m, double E_Pa,
                                   double poisson) {
  return dem_rayleigh_time_s(m->rayleigh_r_m, m->rayleigh_density_kg_m3, E_Pa, poisson);
}

void dem_packing_step_figures_of(const dem_state *s, dem_packing_step_figures *m) {
  memset(m, 0, sizeof *m);
  rayleigh_grain(s, m);
  m->r_min_m = INFINITY;
  for (size_t i = 0; i < s->n; i++) {
    double v = grain_speed(s, i), w = grain_spin(s, i) * s->radius[i];
    if (s->radius[i] < m->r_min_m) m->r_min_m = s->radius[i];
    if (!(v <= m->speed_max_m_s)) { /* NaN included: the check refuses it */
      m->speed_max_m_s = v;
      m->speed_max_id = s->id[i];
    }
    if (!(w <= m->spin_speed_max_m_s)) {
      m->spin_speed_max_m_s = w;
      m->spin_speed_max_id = s->id[i];
    }
  }
  if (s->n == 0) m->r_min_m = 0;
}

double dem_packing_speed_limit_m_s(double r_min_m, double dt_s) {
  double v = r_min_m / dt_s;
  return isfinite(v) && v < DEM_PACKING_SPEED_MAX_M_S ? v : DEM_PACKING_SPEED_MAX_M_S;
}

int dem_packing_check_step(const dem_packing_step_figures *m, double dt_s, const char *field,
                           cr_error *err) {
  double limit = dem_packing_speed_limit_m_s(m->r_min_m, dt_s);
  const char *what = "speed";
  double v = m->speed_max_m_s;
  long long id = m->speed_max_id;
  if (!(m->speed_max_m_s <= limit) || !(m->spin_speed_max_m_s <= limit)) {
    if (m->speed_max_m_s <= limit) {
      what = "surface speed of its spin";
      v = m->spin_speed_max_m_s;
      id = m->spin_speed_max_id;
    }
    return cr_error_set(err, CR_EINVAL, field,
                        "grain %lld of the packing has a %s of %g m/s; a time step of "
                        "%g s allows at most %g m/s (the smallest grain's radius %g m "
                        "per step, r_min / dt, so that no contact is stepped over, and "
                        "at most %g m/s)", id, what, v, dt_s, limit, m->r_min_m,
                        DEM_PACKING_SPEED_MAX_M_S);
  }
  return 0;
}
