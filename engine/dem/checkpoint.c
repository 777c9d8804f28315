/*
** checkpoint: the whole sim in one HDF5 file, so that a resumed run is bit
** for bit the uninterrupted one (dem.h).
**
**   /packing    the state as dem_packing_write_h5_loc, plus force and
**               torque (n x 3): the next half-step needs them
**   /params     every dem_params field as an attribute
**   /sim        format, step, time_s, dt, time0_s and step_time0 (the
**               clock: time_s = time0_s + (step - step_time0) dt), counters,
**               need_setup; datasets
**               wall_history (n x 3), wall_touch (the floor's), with side
**               walls wall_history_y_lo, wall_touch_y_lo, wall_history_y_hi,
**               wall_touch_y_hi, and when a list exists
**               nl_first, nl_j, nl_shift, nl_touch, nl_history (m x 3),
**               hold_position (n x 3): the neighbour list and the
**               positions at its build, so that rebuilds happen at the
**               same steps with the same pair order; nl_partition
**               (threads + 1): the first row of each thread's share, as
**               the build set it from overlaps the list no longer holds,
**               so that each contact goes into the same thread's sum
**   /user       the caller's datasets (dem_checkpoint_hook)
** The perturbation RNG is counter-based: its state is (seed, step).
**
** Format 2 added time0_s and step_time0.  Format 1 files (time_s summed per
** run call) still read: their time_s becomes time0_s at their step.
** Format 3 added nl_partition; older files (and a resume on another thread
** count) get the partition recomputed from the list as restored, so they
** continue, but not to the bit.
** Format 4 added the side walls: params side_walls (type) and
** side_walls_friction (NaN: the grains'), and their histories in /sim.
** Older files had none.
** Format 5 added params perturbation_fraction and perturbation_interval_s
** (the sparse, timed kicks); older files read as 1 and 0, their meaning.
** The chosen grains are a function of (seed, step, id): nothing else to
** save.
** A run with a gravity ramp (dem_params.tilt_ramp) adds the params
** tilt_ramp_steps, tilt_ramp_step0 and tilt_ramp_from_deg; files without
** them have no ramp (every file of a run without one stays as it was).
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem_h5.h"
#include "dem_internal.h"
#include "h5_atomic.h"
#include "h5util.h"

#define CHECKPOINT_FORMAT 5
#define CHECKPOINT_FORMAT_OLDEST 1
#define SIM_BAD_FORMAT (-2) /* read_sim: a format this build does not read */

static int write_params(hid_t g, const dem_params *p) {
  const dem_contact_params *c = &p->contact;
  int rc = cr_h5_attr_string(g, "contact_model", c->model);
  rc = rc || cr_h5_attr_double(g, "E_Pa", c->E_Pa);
  rc = rc || cr_h5_attr_double(g, "poisson", c->poisson);
  rc = rc || cr_h5_attr_double(g, "friction", c->friction);
  rc = rc || cr_h5_attr_double(g, "restitution", c->restitution);
  rc = rc || cr_h5_attr_int(g, "damping", (long long)c->damping);
  rc = rc || cr_h5_attr_double(g, "tangential_damping", c->tangential_damping);
  rc = rc || cr_h5_attr_int(g, "limit_damping", c->limit_damping);
  rc = rc || cr_h5_attr_double(g, "timestep_s", p->timestep_s);
  rc = rc || cr_h5_attr_double(g, "timestep_fraction", p->timestep_fraction);
  rc = rc || cr_h5_attr_double(g, "theta_deg", p->theta_deg);
  rc = rc || cr_h5_attr_double(g, "gravity_m_s2", p->gravity_m_s2);
  rc = rc || cr_h5_attr_double(g, "skin_m", p->skin_m);
  rc = rc || cr_h5_attr_int(g, "floor_wall", p->floor_wall);
  rc = rc || cr_h5_attr_double(g, "floor_z_m", p->floor_z_m);
  rc = rc || cr_h5_attr_int(g, "side_walls", (long long)p->side_walls.type);
  rc = rc || cr_h5_attr_double(g, "side_walls_friction",
                               p->side_walls.friction);
  if (p->tilt_ramp.steps > 0) { /* only with a ramp: other files unchanged */
    rc = rc || cr_h5_attr_int(g, "tilt_ramp_steps", p->tilt_ramp.steps);
    rc = rc || cr_h5_attr_int(g, "tilt_ramp_step0", p->tilt_ramp.step0);
    rc = rc || cr_h5_attr_double(g, "tilt_ramp_from_deg", p->tilt_ramp.from_deg);
  }
  rc = rc || cr_h5_attr_double(g, "perturbation_m", p->perturbation_m);
  rc = rc || cr_h5_attr_int(g, "perturbation_every", p->perturbation_every);
  rc = rc || cr_h5_attr_double(g, "perturbation_fraction",
                               p->perturbation_fraction);
  rc = rc || cr_h5_attr_double(g, "perturbation_interval_s",
                               p->perturbation_interval_s);
  long long seed;
  memcpy(&seed, &p->seed, sizeof seed);
  rc = rc || cr_h5_attr_int(g, "seed", seed);
  rc = rc || cr_h5_attr_int(g, "threads", p->threads);
  rc = rc || cr_h5_attr_int(g, "sort_every", p->sort_every);
  return rc ? -1 : 0;
}

static int read_params(hid_t g, dem_params *p, char *model, size_t nmodel) {
  dem_params_default(p);
  dem_contact_params *c = &p->contact;
  long long v = 0;
  int rc = cr_h5_read_attr_string(g, "contact_model", model, nmodel);
  c->model = model;
  rc = rc || cr_h5_read_attr_double(g, "E_Pa", &c->E_Pa);
  rc = rc || cr_h5_read_attr_double(g, "poisson", &c->poisson);
  rc = rc || cr_h5_read_attr_double(g, "friction", &c->friction);
  rc = rc || cr_h5_read_attr_double(g, "restitution", &c->restitution);
  rc = rc || cr_h5_read_attr_int(g, "damping", &v);
  c->damping = (dem_damping)v;
  rc = rc || cr_h5_read_attr_double(g, "tangential_damping",
                                    &c->tangential_damping);
  rc = rc || cr_h5_read_attr_int(g, "limit_damping", &v);
  c->limit_damping = (int)v;
  rc = rc || cr_h5_read_attr_double(g, "timestep_s", &p->timestep_s);
  rc = rc || cr_h5_read_attr_double(g, "timestep_fraction", &p->timestep_fraction);
  rc = rc || cr_h5_read_attr_double(g, "theta_deg", &p->theta_deg);
  rc = rc || cr_h5_read_attr_double(g, "gravity_m_s2", &p->gravity_m_s2);
  rc = rc || cr_h5_read_attr_double(g, "skin_m", &p->skin_m);
  rc = rc || cr_h5_read_attr_int(g, "floor_wall", &v);
  p->floor_wall = (int)v;
  rc = rc || cr_h5_read_attr_double(g, "floor_z_m", &p->floor_z_m);
  if (!rc && H5Aexists(g, "side_walls") > 0) { /* format >= 4 */
    rc = cr_h5_read_attr_int(g, "side_walls", &v);
    p->side_walls.type = (dem_side_walls_type)v;
    rc = rc || cr_h5_read_attr_double(g, "side_walls_friction",
                                      &p->side_walls.friction);
  }
  if (!rc && H5Aexists(g, "tilt_ramp_steps") > 0) {
    rc = cr_h5_read_attr_int(g, "tilt_ramp_steps", &p->tilt_ramp.steps);
    rc = rc || cr_h5_read_attr_int(g, "tilt_ramp_step0", &p->tilt_ramp.step0);
    rc = rc || cr_h5_read_attr_double(g, "tilt_ramp_from_deg",
                                      &p->tilt_ramp.from_deg);
  }
  rc = rc || cr_h5_read_attr_double(g, "perturbation_m", &p->perturbation_m);
  rc = rc || cr_h5_read_attr_int(g, "perturbation_every", &v);
  p->perturbation_every = (long)v;
  if (!rc && H5Aexists(g, "perturbation_fraction") > 0) { /* format >= 5 */
    rc = cr_h5_read_attr_double(g, "perturbation_fraction",
                                &p->perturbation_fraction);
    rc = rc || cr_h5_read_attr_double(g, "perturbation_interval_s",
                                      &p->perturbation_interval_s);
  }
  rc = rc || cr_h5_read_attr_int(g, "seed", &v);
  memcpy(&p->seed, &v, sizeof v);
  rc = rc || cr_h5_read_attr_int(g, "threads", &v);
  p->threads = (int)v;
  rc = rc || cr_h5_read_attr_int(g, "sort_every", &v);
  p->sort_every = (int)v;
  return rc ? -1 : 0;
}

static int write_bytes(hid_t g, const char *name, const unsigned char *b,
                       size_t n, const char *desc) {
  long long *v = malloc((n + 1) * sizeof *v);
  if (!v) return -1;
  for (size_t i = 0; i < n; i++) v[i] = b[i];
  int rc = cr_h5_write_ints(g, name, v, n, "1", desc);
  free(v);
  return rc;
}

static int read_bytes(hid_t g, const char *name, unsigned char *b, size_t n) {
  long long *v;
  size_t got;
  if (cr_h5_read_ints(g, name, &v, &got)) return -1;
  int rc = got == n ? 0 : -1;
  for (size_t i = 0; !rc && i < n; i++) b[i] = (unsigned char)v[i];
  free(v);
  return rc;
}

static int write_partition(hid_t g, const dem_sim *sim) {
  int T = sim->nthreads;
  long long rows[DEM_THREADS_MAX + 1];
  for (int t = 0; t < T; t++) rows[t] = (long long)sim->workers[t].p0;
  rows[T] = (long long)sim->workers[T - 1].p1;
  return cr_h5_write_ints(g, "nl_partition", rows, (size_t)T + 1, "1",
                          "first neighbour row of each thread, then n");
}

/* Checkpoint names of the side walls' datasets, by wall slot. */
static const char *const side_history_name[DEM_WALLS_MAX] = {
    NULL, "wall_history_y_lo", "wall_history_y_hi"};
static const char *const side_touch_name[DEM_WALLS_MAX] = {
    NULL, "wall_touch_y_lo", "wall_touch_y_hi"};

static int write_side_walls(hid_t g, const dem_sim *sim) {
  size_t n = sim->s.n;
  int rc = 0;
  for (int k = DEM_WALL_Y_LO; k <= DEM_WALL_Y_HI; k++) {
    const dem_wall *w = &sim->walls[k];
    if (!w->active) continue;
    rc = rc || cr_h5_write_doubles_2d(g, side_history_name[k], w->hist, n, 3,
                                      "m", "side wall tangential history");
    rc = rc || write_bytes(g, side_touch_name[k], w->touch, n,
                           "1 while touching the side wall");
  }
  return rc;
}

/* One wall's history (n x 3) and touch flags; -1 if absent or misshapen. */
static int read_wall(hid_t g, const char *hist_name, const char *touch_name,
                     dem_wall *w, size_t n) {
  double *h;
  size_t got;
  if (cr_h5_read_doubles(g, hist_name, &h, &got)) return -1;
  if (got == 3 * n) memcpy(w->hist, h, got * sizeof *h);
  free(h);
  return got != 3 * n || read_bytes(g, touch_name, w->touch, n) ? -1 : 0;
}

static int write_sim(hid_t g, const dem_sim *sim) {
  const dem_nlist *nl = &sim->nl;
  size_t n = sim->s.n;
  int has_list = !sim->need_rebuild && nl->first && nl->n == n;
  int rc = cr_h5_attr_int(g, "format", CHECKPOINT_FORMAT);
  rc = rc || cr_h5_attr_int(g, "step", sim->step);
  rc = rc || cr_h5_attr_double(g, "time_s", dem_sim_time_s(sim));
  rc = rc || cr_h5_attr_double(g, "time0_s", sim->t0_s);
  rc = rc || cr_h5_attr_int(g, "step_time0", sim->step_t0);
  rc = rc || cr_h5_attr_double(g, "dt_s", sim->dt);
  rc = rc || cr_h5_attr_int(g, "sort_count", sim->sort_count);
  rc = rc || cr_h5_attr_int(g, "rebuild_count", sim->rebuild_count);
  rc = rc || cr_h5_attr_int(g, "rebuilds_since_sort", sim->rebuilds_since_sort);
  rc = rc || cr_h5_attr_int(g, "need_setup", sim->need_setup);
  rc = rc || cr_h5_attr_int(g, "has_list", has_list);
  const dem_wall *floor = &sim->walls[DEM_WALL_FLOOR];
  rc = rc || cr_h5_write_doubles_2d(g, "wall_history", floor->hist, n, 3,
                                    "m", "floor contact tangential history");
  rc = rc || write_bytes(g, "wall_touch", floor->touch, n,
                         "1 while touching the floor");
  rc = rc || write_side_walls(g, sim);
  if (rc || !has_list) return rc ? -1 : 0;
  size_t m = nl->npairs;
  long long *v = malloc((m + n + 2) * sizeof *v);
  if (!v) return -1;
  for (size_t i = 0; i <= n; i++) v[i] = nl->first[i];
  rc = cr_h5_write_ints(g, "nl_first", v, n + 1, "1", "CSR row starts");
  for (size_t k = 0; k < m; k++) v[k] = nl->jn[k];
  rc = rc || cr_h5_write_ints(g, "nl_j", v, m, "1", "partner slot");
  free(v);
  rc = rc || write_bytes(g, "nl_shift", nl->shift, m, "partner image code");
  rc = rc || write_bytes(g, "nl_touch", nl->touch, m, "1 while in contact");
  rc = rc || cr_h5_write_doubles_2d(g, "nl_history", nl->hist, m, 3, "m",
                                    "tangential displacement, i's frame");
  rc = rc || dem_h5_write_vec3(g, "hold_position", nl->xhold, nl->yhold,
                               nl->zhold, n, "m", "positions at the build");
  return rc || write_partition(g, sim) ? -1 : 0;
}

static int write_packing(hid_t f, const dem_state *s, cr_error *err) {
  hid_t g = cr_h5_group(f, "packing");
  if (g < 0) return cr_error_set(err, CR_EIO, "", "HDF5: cannot create group");
  int rc = dem_packing_write_h5_loc(g, s, err);
  if (!rc && (dem_h5_write_vec3(g, "force", s->fx, s->fy, s->fz, s->n, "N",
                                "force of the last evaluation") ||
              dem_h5_write_vec3(g, "torque", s->tx, s->ty, s->tz, s->n, "N m",
                                "torque of the last evaluation")))
    rc = cr_error_set(err, CR_EIO, "", "HDF5: cannot write forces");
  H5Gclose(g);
  return rc;
}

static int write_all(hid_t f, const dem_sim *sim,
                     const dem_checkpoint_hook *hook, cr_error *err) {
  if (write_packing(f, &sim->s, err)) return err->code;
  hid_t g = cr_h5_group(f, "params");
  int bad = g < 0 || write_params(g, &sim->p);
  if (g >= 0) H5Gclose(g);
  if (bad) return cr_error_set(err, CR_EIO, "", "HDF5: cannot write params");
  g = cr_h5_group(f, "sim");
  bad = g < 0 || write_sim(g, sim);
  if (g >= 0) H5Gclose(g);
  if (bad) return cr_error_set(err, CR_EIO, "", "HDF5: cannot write sim");
  g = cr_h5_group(f, "user");
  if (g < 0) return cr_error_set(err, CR_EIO, "", "HDF5: cannot create /user");
  int rc = hook && hook->write ? hook->write(hook->user, g, err) : 0;
  H5Gclose(g);
  if (rc && err->code == CR_OK)
    cr_error_set(err, CR_EIO, "", "checkpoint hook failed");
  return rc ? err->code : 0;
}

int dem_checkpoint_write(const dem_sim *sim, const char *path,
                         const dem_checkpoint_hook *hook, cr_error *err) {
  cr_h5_atomic a;
  if (cr_h5_atomic_begin(&a, path, err)) return err->code;
  int rc = write_all(a.fid, sim, hook, err);
  if (rc) {
    cr_h5_atomic_abort(&a);
    return rc;
  }
  return cr_h5_atomic_commit(&a, err);
}

static int grow_list(dem_nlist *nl, size_t n, size_t m) {
  nl->first = malloc((n + 1) * sizeof *nl->first);
  nl->jn = malloc((m + 1) * sizeof *nl->jn);
  nl->shift = malloc(m + 1);
  nl->touch = malloc(m + 1);
  nl->hist = malloc(3 * (m + 1) * sizeof *nl->hist);
  nl->gap = malloc((m + 1) * sizeof *nl->gap);
  nl->row_end = malloc((n + 1) * sizeof *nl->row_end);
  nl->next_gap = malloc((n + 1) * sizeof *nl->next_gap);
  nl->cap_row_end = n + 1;
  nl->xhold = malloc((n + 1) * sizeof(double));
  nl->yhold = malloc((n + 1) * sizeof(double));
  nl->zhold = malloc((n + 1) * sizeof(double));
  nl->cap_first = n + 1;
  nl->cap_pairs = m + 1;
  nl->cap_hold = n + 1;
  return nl->first && nl->jn && nl->shift && nl->touch && nl->hist && nl->gap && nl->row_end &&
                 nl->next_gap && nl->xhold && nl->yhold && nl->zhold
             ? 0
             : -1;
}

static int read_list(hid_t g, dem_sim *sim) {
  size_t n = sim->s.n, m, got;
  long long *v;
  if (cr_h5_read_ints(g, "nl_first", &v, &got)) return -1;
  if (got != n + 1) {
    free(v);
    return -1;
  }
  m = (size_t)v[n];
  dem_nlist *nl = &sim->nl;
  if (grow_list(nl, n, m)) {
    free(v);
    return -1;
  }
  for (size_t i = 0; i <= n; i++) nl->first[i] = (int)v[i];
  free(v);
  if (cr_h5_read_ints(g, "nl_j", &v, &got)) return -1;
  int rc = got == m ? 0 : -1;
  for (size_t k = 0; !rc && k < m; k++) {
    if (v[k] < 0 || (size_t)v[k] >= n) rc = -1;
    else nl->jn[k] = (int)v[k];
  }
  free(v);
  double *h;
  rc = rc || read_bytes(g, "nl_shift", nl->shift, m);
  rc = rc || read_bytes(g, "nl_touch", nl->touch, m);
  if (!rc && !cr_h5_read_doubles(g, "nl_history", &h, &got)) {
    if (got == 3 * m) memcpy(nl->hist, h, got * sizeof *h);
    else rc = -1;
    free(h);
  } else {
    rc = -1;
  }
  rc = rc || dem_h5_read_vec3(g, "hold_position", nl->xhold, nl->yhold,
                              nl->zhold, n);
  nl->npairs = m;
  nl->n = n;
  /* Gaps at the build are not stored: screen every pair until the next
  ** build (the results do not depend on the screen, only the speed). */
  for (size_t k = 0; k < m; k++) nl->gap[k] = -INFINITY;
  dem_screen_reset(nl);
  for (size_t k = 0; !rc && k < m; k++)
    if (nl->shift[k] > 8) rc = -1;
  return rc ? -1 : 0;
}

/* The partition the run was using; recomputed where the file has none or
** has one for another thread count. */
static int read_partition(hid_t g, long long format, dem_sim *sim) {
  int T = sim->nthreads;
  long long *v = NULL;
  size_t got = 0;
  if (format >= 3 && cr_h5_read_ints(g, "nl_partition", &v, &got)) return -1;
  if (got != (size_t)T + 1) {
    free(v);
    return dem_partition(sim);
  }
  size_t rows[DEM_THREADS_MAX + 1];
  int bad = v[0] != 0 || v[T] != (long long)sim->s.n;
  for (int t = 0; !bad && t < T; t++) {
    bad = v[t + 1] < v[t];
    rows[t] = (size_t)v[t];
  }
  rows[T] = sim->s.n;
  free(v);
  return bad ? -1 : dem_partition_set(sim, rows);
}

/* The clock (see dem_internal.h); format 1 kept only the time reached. */
static int read_clock(hid_t g, long long format, dem_sim *sim) {
  if (format == 1) {
    sim->step_t0 = sim->step;
    return cr_h5_read_attr_double(g, "time_s", &sim->t0_s);
  }
  return cr_h5_read_attr_double(g, "time0_s", &sim->t0_s) ||
         cr_h5_read_attr_int(g, "step_time0", &sim->step_t0) ||
         sim->step_t0 < 0 || sim->step_t0 > sim->step;
}

/* 0, -1 on a bad group, SIM_BAD_FORMAT (*format set) on an unknown format. */
static int read_sim(hid_t g, dem_sim *sim, long long *format) {
  long long v = 0, has_list = 0;
  double dt;
  *format = -1;
  if (cr_h5_read_attr_int(g, "format", format)) return -1;
  if (*format < CHECKPOINT_FORMAT_OLDEST || *format > CHECKPOINT_FORMAT)
    return SIM_BAD_FORMAT;
  int rc = cr_h5_read_attr_int(g, "step", &sim->step);
  rc = rc || read_clock(g, *format, sim);
  rc = rc || cr_h5_read_attr_double(g, "dt_s", &dt);
  rc = rc || cr_h5_read_attr_int(g, "sort_count", &sim->sort_count);
  rc = rc || cr_h5_read_attr_int(g, "rebuild_count", &sim->rebuild_count);
  rc = rc || cr_h5_read_attr_int(g, "rebuilds_since_sort", &v);
  sim->rebuilds_since_sort = (int)v;
  rc = rc || cr_h5_read_attr_int(g, "need_setup", &v);
  sim->need_setup = (int)v;
  rc = rc || cr_h5_read_attr_int(g, "has_list", &has_list);
  if (rc) return -1;
  size_t n = sim->s.n;
  if (read_wall(g, "wall_history", "wall_touch",
                &sim->walls[DEM_WALL_FLOOR], n))
    return -1;
  for (int k = DEM_WALL_Y_LO; k <= DEM_WALL_Y_HI; k++)
    if (sim->walls[k].active &&
        read_wall(g, side_history_name[k], side_touch_name[k],
                  &sim->walls[k], n))
      return -1;
  if (dt != sim->dt) return -1; /* same params must give the same step */
  sim->need_rebuild = !has_list;
  if (!has_list) {
    sim->need_setup = 1;
    return 0;
  }
  return read_list(g, sim) || read_partition(g, *format, sim);
}

static dem_sim *read_all(hid_t f, int threads, const dem_checkpoint_hook *hook,
                         cr_error *err) {
  dem_sim *sim = calloc(1, sizeof *sim);
  if (!sim) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    return NULL;
  }
  hid_t g = H5Gopen2(f, "params", H5P_DEFAULT);
  int bad = g < 0 || read_params(g, &sim->p, sim->model, sizeof sim->model);
  if (g >= 0) H5Gclose(g);
  if (bad) {
    cr_error_set(err, CR_EIO, "", "checkpoint: bad /params");
    goto fail;
  }
  if (threads > 0) sim->p.threads = threads;
  g = H5Gopen2(f, "packing", H5P_DEFAULT);
  if (g < 0) {
    cr_error_set(err, CR_EIO, "", "checkpoint: no /packing");
    goto fail;
  }
  if (dem_packing_read_h5_loc(g, &sim->s, err)) {
    H5Gclose(g);
    goto fail;
  }
  dem_state *s = &sim->s;
  bad = dem_h5_read_vec3(g, "force", s->fx, s->fy, s->fz, s->n) ||
        dem_h5_read_vec3(g, "torque", s->tx, s->ty, s->tz, s->n);
  H5Gclose(g);
  if (bad) {
    cr_error_set(err, CR_EIO, "", "checkpoint: no forces");
    goto fail;
  }
  if (dem_sim_alloc_grain_arrays(sim, s->n, err) || dem_sim_prepare(sim, err))
    goto fail;
  g = H5Gopen2(f, "sim", H5P_DEFAULT);
  long long format = -1;
  bad = g < 0 ? -1 : read_sim(g, sim, &format);
  if (g >= 0) H5Gclose(g);
  if (bad == SIM_BAD_FORMAT) {
    cr_error_set(err, CR_EIO, "",
                 "checkpoint: format %lld, this build reads formats %d to %d",
                 format, CHECKPOINT_FORMAT_OLDEST, CHECKPOINT_FORMAT);
    goto fail;
  }
  if (bad) {
    cr_error_set(err, CR_EIO, "", "checkpoint: bad /sim");
    goto fail;
  }
  if (!sim->need_rebuild) dem_neighbor_set_shifts(sim);
  g = H5Gopen2(f, "user", H5P_DEFAULT);
  int rc = 0;
  if (g >= 0) {
    rc = hook && hook->read ? hook->read(hook->user, g, err) : 0;
    H5Gclose(g);
  }
  if (rc) {
    if (err->code == CR_OK) cr_error_set(err, CR_EIO, "", "checkpoint hook failed");
    goto fail;
  }
  return sim;
fail:
  dem_sim_destroy(sim);
  return NULL;
}

dem_sim *dem_checkpoint_read(const char *path, int threads,
                             const dem_checkpoint_hook *hook, cr_error *err) {
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  dem_sim *sim = NULL;
  if (f < 0)
    cr_error_set(err, CR_EIO, "", "cannot open checkpoint %s", path);
  else
    sim = read_all(f, threads, hook, err);
  if (f >= 0) H5Fclose(f);
  cr_h5_unlock();
  return sim;
}
