/*
** sim: the DEM time loop (dem.h), LAMMPS's Verlet::run with
**     fix wall/gran (floor), fix freeze (type 2), fix gravity, fix nve/sphere
** (the floor, then the side walls when there are any) in the order of the
** reference deck in.incline, so that the per-grain forces match what
** LAMMPS reports:
**     initial_integrate  v += dt/2 f/m; x += dt v; w += dt/2 T/(0.4 m r^2)
**     neighbour check    rebuild if a grain moved > skin/2 since the build
**     force              pair forces (history advanced), walls,
**                        frozen grains' force and torque zeroed, then
**                        gravity m g added to every grain (frozen included)
**     final_integrate    v += dt/2 f/m; w += dt/2 T/(0.4 m r^2)
**     perturbation       every k steps x += U[-A, A]^3 (mobile grains, or
**                        a share of them chosen per kick: perturb.c)
** A run's first evaluation (setup) rebuilds the list and computes forces
** without advancing the contact history, as LAMMPS's setup does.
**
** Threads: each step the team meets at two barriers.  Thread t integrates
** and reduces grains a0..a1 and evaluates the neighbour rows p0..p1.
** Thread 0 adds its pair forces, torques and virial into the state in
** place (zeroed by each grain's owner after its kick); every other thread
** into its own buffer, which the owner of each grain adds in thread order
** (so the result depends on the thread count, never on timing) and zeroes
** for the next step.  On one thread no buffer is read or written at all:
** at 32,256 grains copying one cost 6% of a step.
**
** State: during a chunk of steps the grains live in the packed arrays
** pos4 (x y z R), kin (v w m frozen) and ft6 (f T), which the pair loop
** and the integrator share; dem_state's arrays are written back from them
** before each rebuild and at the end of each chunk, so callers,
** observers, checkpoints and the rebuild see an up-to-date state.  At
** 32,256 grains the state no longer fits the caches, and keeping a second
** copy current on every step cost a stream of its own.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"

#define INERTIA 0.4 /* moment of inertia of a solid sphere / (m r^2) */
/* Grain-steps per chunk: how often a run checks for cancellation and
** reports progress (~0.3 s at 1e7 particle-steps/s).  Each chunk ends by
** writing dem_state back from the packed state, and the next starts by
** refreshing the packed state: at 4e5 that cost 2-4% at 32k grains. */
#define CHUNK_GRAIN_STEPS 4000000

/* ------------------------------------------------------------ helpers */

/* Gravity at slope theta_deg (the ramp's value of a step, else the
** params' theta). */
static void set_gravity_theta(dem_sim *sim, double theta_deg) {
  /* FixGravity "vector": the direction is normalised, as LAMMPS does. */
  double th = theta_deg * M_PI / 180.0;
  double xdir = sin(th), ydir = 0.0, zdir = -cos(th);
  double length = sqrt(xdir * xdir + ydir * ydir + zdir * zdir);
  double g = sim->p.gravity_m_s2;
  sim->g_acc[0] = g * (xdir / length);
  sim->g_acc[1] = g * (ydir / length);
  sim->g_acc[2] = g * (zdir / length);
}

/* The gravity of step `step`: theta_deg exactly, unless a ramp is on. */
static void set_gravity_at(dem_sim *sim, long long step) {
  set_gravity_theta(sim, dem_params_theta_at(&sim->p, step));
}

/* Whether any of the steps step0+1 .. step0+n is inside the ramp. */
static int ramp_in(const dem_sim *sim, long long step0, long n) {
  const dem_tilt_ramp *r = &sim->p.tilt_ramp;
  return r->steps > 0 && n > 0 && step0 + 1 <= r->step0 + r->steps &&
         step0 + n > r->step0;
}

int dem_sim_alloc_grain_arrays(dem_sim *sim, size_t n, cr_error *err) {
  size_t cap = n ? n : 1;
  free(sim->grain_slab);
  /* the floor's arrays where they always were, the side walls' after
  ** every other (the layout of the others does not change with them) */
  dem_wall *w = sim->walls;
  void **ptr[] = {(void **)&sim->kin,       (void **)&sim->pos4,
                  (void **)&sim->ft6,       (void **)&sim->kick_f,
                  (void **)&sim->kick_r,    (void **)&sim->disp_sq,
                  (void **)&sim->frozen,
                  (void **)&w[0].hist,      (void **)&w[0].touch,
                  (void **)&w[0].cand,
                  (void **)&w[1].hist,      (void **)&w[1].touch,
                  (void **)&w[1].cand,
                  (void **)&w[2].hist,      (void **)&w[2].touch,
                  (void **)&w[2].cand};
  size_t bytes[] = {8 * cap * sizeof(double), 4 * cap * sizeof(double),
                    6 * cap * sizeof(double), cap * sizeof(double),
                    cap * sizeof(double),     cap * sizeof(double),
                    cap,                      3 * cap * sizeof(double),
                    cap,                      cap * sizeof(int),
                    3 * cap * sizeof(double), cap,
                    cap * sizeof(int),        3 * cap * sizeof(double),
                    cap,                      cap * sizeof(int)};
  _Static_assert(DEM_WALLS_MAX == 3, "one row of arrays per wall slot");
  size_t count = sizeof bytes / sizeof bytes[0], offset[16];
  char *slab = calloc(1, dem_slab_layout(bytes, count, offset));
  sim->grain_slab = slab;
  sim->cap_grains = cap;
  for (int k = 0; k < DEM_WALLS_MAX; k++) sim->walls[k].cand_n = 0;
  if (!slab)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory for %zu grains", n);
  for (size_t k = 0; k < count; k++) *ptr[k] = slab + offset[k];
  return 0;
}

static void free_workers(dem_sim *sim) {
  if (sim->workers)
    for (int t = 0; t < sim->nthreads; t++) {
      free(sim->workers[t].buf);
      free(sim->workers[t].cand_p);
      free(sim->workers[t].cand_i);
    }
  free(sim->workers);
  sim->workers = NULL;
  dem_pool_destroy(sim->pool);
  sim->pool = NULL;
}

static int make_workers(dem_sim *sim, cr_error *err) {
  int T = sim->p.threads;
  if (sim->pool && sim->nthreads == T && sim->workers) return 0;
  free_workers(sim);
  sim->nthreads = T;
  sim->workers = calloc((size_t)T, sizeof *sim->workers);
  sim->pool = dem_pool_create(T);
  if (!sim->workers || !sim->pool)
    return cr_error_set(err, CR_ENOMEM, "params.threads",
                        "cannot start %d threads", T);
  return 0;
}

/* Force and virial buffers of threads 1..T-1 (thread 0 needs none). */
static int size_buffers(dem_sim *sim, cr_error *err) {
  size_t need = 12 * (sim->s.n ? sim->s.n : 1);
  for (int t = 1; t < sim->nthreads; t++) {
    dem_worker *w = &sim->workers[t];
    if (w->buf_cap < need) {
      free(w->buf);
      w->buf = calloc(need, sizeof(double));
      if (!w->buf) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
      w->buf_cap = need;
    } else {
      memset(w->buf, 0, need * sizeof(double));
    }
  }
  return 0;
}

/* The packing's physical rules (dem_packing_check, the upload's) with the
** fixed speed bound. */
static int check_grains(const dem_sim *sim, cr_error *err) {
  dem_packing_rules r;
  dem_packing_rules_default(&r);
  return dem_packing_check(&sim->s, &r, "params.packing", err) ? -1 : 0;
}

/* The time step's rules on the grains (dem_packing_check_step, which a
** sweep's validation runs on the same packing first: here a safety net). */
static int check_grains_step(const dem_sim *sim, cr_error *err) {
  dem_packing_step_figures m;
  dem_packing_step_figures_of(&sim->s, &m);
  return dem_packing_check_step(&m, sim->dt, "params.packing", err) ? -1 : 0;
}

static void set_wall(dem_sim *sim, int slot, int active, int axis,
                     double pos_m, double side, const double *coeffs) {
  dem_wall *w = &sim->walls[slot];
  if (w->active && !active) {
    /* switched off: no history survives to a later switch back on */
    memset(w->hist, 0, 3 * sim->s.n * sizeof(double));
    memset(w->touch, 0, sim->s.n);
  }
  w->active = active;
  w->axis = axis;
  w->pos_m = pos_m;
  w->side = side;
  w->coeffs = coeffs;
  if (!active) w->cand_n = 0;
}

/* The floor and the side walls from params and the box.  The side walls'
** law is the grains' with the walls' friction, set up by the law itself. */
static int setup_walls(dem_sim *sim, cr_error *err) {
  const dem_params *p = &sim->p;
  int side = p->side_walls.type == DEM_SIDE_WALLS_FLAT;
  if (side) {
    dem_contact_params c = p->contact;
    c.friction = dem_side_walls_friction(p);
    if (sim->law->setup(sim->side_coeffs, &c, sim->dt, err)) return -1;
  }
  set_wall(sim, DEM_WALL_FLOOR, p->floor_wall, 2, p->floor_z_m, 1.0,
           sim->coeffs);
  set_wall(sim, DEM_WALL_Y_LO, side, 1, sim->s.lo[1], 1.0, sim->side_coeffs);
  set_wall(sim, DEM_WALL_Y_HI, side, 1, sim->s.hi[1], -1.0, sim->side_coeffs);
  sim->nwalls = 0;
  for (int k = 0; k < DEM_WALLS_MAX; k++)
    if (sim->walls[k].active) sim->wall_on[sim->nwalls++] = k;
  sim->periodic_y = !side;
  return 0;
}

/* Everything derived from params and the state (create, set_params,
** state_changed, checkpoint read). */
int dem_sim_prepare(dem_sim *sim, cr_error *err) {
  dem_params *p = &sim->p;
  if (dem_params_check(p, err)) return -1;
  if (p->contact.model != sim->model) {
    char tmp[sizeof sim->model];
    snprintf(tmp, sizeof tmp, "%s", p->contact.model);
    memcpy(sim->model, tmp, sizeof tmp);
    p->contact.model = sim->model;
  }
  sim->law = dem_contact_law_find(sim->model);
  if (!sim->law)
    return cr_error_set(err, CR_EINVAL, "params.contact.model",
                        "unknown contact model '%s'", sim->model);
  if (check_grains(sim, err)) return -1;
  double rmax = 0;
  for (size_t i = 0; i < sim->s.n; i++) {
    if (sim->s.radius[i] > rmax) rmax = sim->s.radius[i];
    sim->frozen[i] = sim->s.type[i] == DEM_TYPE_FROZEN;
  }
  sim->cutoff_max = dem_neighbour_cutoff_m(rmax, p->skin_m);
  if (dem_params_check_box(p, sim->s.lo, sim->s.hi, rmax, err)) return -1;
  if (dem_timestep_resolve(p, &sim->s, &sim->dt, err)) return -1;
  if (check_grains_step(sim, err)) return -1;
  if (dem_perturbation_every_steps(p, sim->dt, &sim->perturb_every_run, err))
    return -1;
  if (sim->law->setup(sim->coeffs, &p->contact, sim->dt, err)) return -1;
  if (setup_walls(sim, err)) return -1;
  set_gravity_at(sim, sim->step);
  if (make_workers(sim, err)) return -1;
  return size_buffers(sim, err);
}

dem_sim *dem_sim_create(const dem_params *p, dem_state *state, cr_error *err) {
  dem_sim *sim = calloc(1, sizeof *sim);
  if (!sim) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    return NULL;
  }
  sim->p = *p;
  sim->s = *state;
  memset(state, 0, sizeof *state);
  sim->need_setup = sim->need_rebuild = 1;
  if (dem_sim_alloc_grain_arrays(sim, sim->s.n, err) ||
      dem_sim_prepare(sim, err)) {
    dem_sim_destroy(sim);
    return NULL;
  }
  return sim;
}

void dem_sim_destroy(dem_sim *sim) {
  if (!sim) return;
  free_workers(sim);
  dem_nlist_free(&sim->nl);
  free(sim->perturb_pick);
  free(sim->grain_slab);
  dem_state_free(&sim->s);
  free(sim);
}

void dem_sim_release_state(dem_sim *sim, dem_state *out) {
  *out = sim->s;
  memset(&sim->s, 0, sizeof sim->s);
  dem_sim_destroy(sim);
}

dem_state *dem_sim_state(dem_sim *sim) { return &sim->s; }
const dem_params *dem_sim_params(const dem_sim *sim) { return &sim->p; }
double dem_sim_timestep(const dem_sim *sim) { return sim->dt; }
long long dem_sim_step(const dem_sim *sim) { return sim->step; }
double dem_sim_time_s(const dem_sim *sim) {
  return sim->t0_s + (double)(sim->step - sim->step_t0) * sim->dt;
}
long long dem_sim_sort_count(const dem_sim *sim) { return sim->sort_count; }
long long dem_sim_rebuild_count(const dem_sim *sim) {
  return sim->rebuild_count;
}
void dem_sim_request_setup(dem_sim *sim) { sim->need_setup = 1; }

void dem_sim_restart_clock(dem_sim *sim) {
  sim->step = sim->step_t0 = 0;
  sim->t0_s = 0;
  set_gravity_at(sim, 0);
}

void dem_sim_gravity(const dem_sim *sim, double g_m_s2[3]) {
  for (int c = 0; c < 3; c++) g_m_s2[c] = sim->g_acc[c];
}

void dem_sim_state_changed(dem_sim *sim) {
  for (size_t i = 0; i < sim->s.n; i++)
    sim->frozen[i] = sim->s.type[i] == DEM_TYPE_FROZEN;
  sim->need_setup = sim->need_rebuild = 1;
}

int dem_sim_set_params(dem_sim *sim, const dem_params *p, cr_error *err) {
  dem_params old = sim->p;
  double t_now_s = dem_sim_time_s(sim), dt_old = sim->dt;
  char old_model[sizeof sim->model];
  memcpy(old_model, sim->model, sizeof old_model);
  sim->p = *p;
  if (dem_sim_prepare(sim, err)) {
    /* Keep the sim usable with its previous parameters. */
    sim->p = old;
    memcpy(sim->model, old_model, sizeof old_model);
    sim->p.contact.model = sim->model;
    cr_error tmp = {0};
    dem_sim_prepare(sim, &tmp);
    return -1;
  }
  if (sim->dt != dt_old) {
    sim->t0_s = t_now_s;
    sim->step_t0 = sim->step;
  }
  sim->need_setup = sim->need_rebuild = 1;
  return 0;
}

int dem_sim_set_theta(dem_sim *sim, double theta_deg, cr_error *err) {
  dem_params p = sim->p;
  p.theta_deg = theta_deg;
  return dem_sim_set_params(sim, &p, err);
}

/* ------------------------------------------------------------ phases */

/* fix nve/sphere's per-grain factors dt/2 / m and dt/2 / (0.4 m r^2),
** cached (the same divisions, so the same numbers as computing them each
** step), and zero for frozen grains, which then never move or speed up:
** the integration loops need no branch and vectorise. */
void dem_sim_refresh_kicks(dem_sim *sim, size_t a0, size_t a1) {
  const dem_state *s = &sim->s;
  const double dtf = 0.5 * sim->dt, dtfrotate = dtf / INERTIA;
  double *kf = sim->kick_f, *kr = sim->kick_r;
  for (size_t i = a0; i < a1; i++) {
    int mobile = !sim->frozen[i];
    kf[i] = mobile ? dtf / s->mass[i] : 0.0;
    kr[i] = mobile ? dtfrotate / (s->radius[i] * s->radius[i] * s->mass[i])
                   : 0.0;
  }
}

/* Where the packed state holds each dem_state array it mirrors: x y z in
** pos4 (x y z R), v and w in kin (v w m frozen), f and T in ft6. */
typedef struct packed_column {
  double *soa, *packed;
  size_t stride, offset;
} packed_column;

enum { PACKED_COLUMNS = 15 };

static void packed_columns(dem_sim *sim, packed_column c[PACKED_COLUMNS]) {
  dem_state *s = &sim->s;
  double *soa[PACKED_COLUMNS] = {s->x,  s->y,  s->z,  s->vx, s->vy,
                                 s->vz, s->wx, s->wy, s->wz, s->fx,
                                 s->fy, s->fz, s->tx, s->ty, s->tz};
  for (size_t k = 0; k < PACKED_COLUMNS; k++) {
    c[k].soa = soa[k];
    c[k].packed = k < 3 ? sim->pos4 : k < 9 ? sim->kin : sim->ft6;
    c[k].stride = k < 3 ? 4 : k < 9 ? 8 : 6;
    c[k].offset = k < 3 ? k : k < 9 ? k - 3 : k - 9;
  }
}

/* The packed state from s for grains a0..a1, with R, m and the frozen
** mask.  The frozen slot holds a lane mask, not a number: all 64 bits set
** for a frozen grain, none for a mobile one, so the kernel loads it as its
** select mask as it is. */
void dem_sim_refresh_packed(dem_sim *sim, size_t a0, size_t a1) {
  packed_column c[PACKED_COLUMNS];
  packed_columns(sim, c);
  for (size_t k = 0; k < PACKED_COLUMNS; k++)
    for (size_t i = a0; i < a1; i++)
      c[k].packed[c[k].stride * i + c[k].offset] = c[k].soa[i];
  for (size_t i = a0; i < a1; i++) {
    long long mask = sim->frozen[i] ? -1LL : 0;
    sim->pos4[4 * i + 3] = sim->s.radius[i];
    sim->kin[8 * i + 6] = sim->s.mass[i];
    memcpy(&sim->kin[8 * i + 7], &mask, sizeof mask);
  }
}

/* s from the packed state for grains a0..a1: positions, velocities,
** spins, forces and torques. */
static void sync_state(dem_sim *sim, size_t a0, size_t a1) {
  packed_column c[PACKED_COLUMNS];
  packed_columns(sim, c);
  for (size_t k = 0; k < PACKED_COLUMNS; k++)
    for (size_t i = a0; i < a1; i++)
      c[k].soa[i] = c[k].packed[c[k].stride * i + c[k].offset];
}

typedef struct team_job {
  dem_sim *sim;
  long nsteps;
  int setup;          /* evaluation only, history frozen */
  int dry;            /* setup evaluation that must not touch the state */
  long long step0;    /* sim->step before the chunk */
  long virial_every;  /* 0: never */
  int failed;         /* set by thread 0 when a rebuild fails */
  cr_error *err;
} team_job;

/* Two doubles in one SSE2 register (GCC vector extension): the kicks below
** do exactly the scalar IEEE multiply and add in each lane. */
typedef double v2d __attribute__((vector_size(16)));

static inline v2d load2(const double *p) {
  v2d v;
  memcpy(&v, p, sizeof v);
  return v;
}

static inline void store2(double *p, v2d v) { memcpy(p, &v, sizeof v); }

/* v += dt/2 f/m and w += dt/2 T/(0.4 m r^2) of one grain: kin holds
** vx vy vz wx wy wz and ft fx fy fz tx ty tz, so the middle pair
** (vz, wx) takes the factors (kf, kr). */
static inline void kick_vw(double *k8, const double *f6, double kf,
                           double kr) {
  store2(k8, load2(k8) + kf * load2(f6));
  store2(k8 + 2, load2(k8 + 2) + (v2d){kf, kr} * load2(f6 + 2));
  store2(k8 + 4, load2(k8 + 4) + kr * load2(f6 + 4));
}

/* x += kx v (kx = dt, 0 for a frozen grain); returns the squared
** displacement from the position at the build. */
static inline double drift(double *x, const double *v, double kx, double xh,
                           double yh, double zh) {
  store2(x, load2(x) + kx * load2(v));
  x[2] += kx * v[2];
  double dx = x[0] - xh, dy = x[1] - yh, dz = x[2] - zh;
  return dx * dx + dy * dy + dz * dz;
}

/* The first half of fix nve/sphere on grains a0..a1, on the packed state:
** v += dt/2 f/m, x += dt v, w += dt/2 T/(0.4 m r^2) with the cached
** per-grain factors (dem_sim_refresh_kicks), the same operations as LAMMPS;
** then the displacement since the build.  Returns the largest squared
** displacement among them. */
static double initial_integrate(dem_sim *sim, size_t a0, size_t a1) {
  const double *restrict kf = sim->kick_f, *restrict kr = sim->kick_r,
                         *restrict ft = sim->ft6;
  const double dt = sim->dt;
  const double *restrict xh = sim->nl.xhold, *restrict yh = sim->nl.yhold,
                         *restrict zh = sim->nl.zhold;
  double *restrict q = sim->pos4, *restrict kin = sim->kin;
  double *restrict disp = sim->disp_sq;
  double maxsq = 0;
  for (size_t i = a0; i < a1; i++) {
    double *v = kin + 8 * i, *x = q + 4 * i;
    kick_vw(v, ft + 6 * i, kf[i], kr[i]);
    double kx = kf[i] != 0.0 ? dt : 0.0; /* frozen grains stay put */
    double rsq = drift(x, v, kx, xh[i], yh[i], zh[i]);
    maxsq = rsq > maxsq ? rsq : maxsq;
    disp[i] = rsq > disp[i] ? rsq : disp[i];
  }
  return maxsq;
}

/* Thread 0 adds into the packed forces and the virial in place, so they
** start each evaluation at zero; the other threads' buffers are zeroed by
** the reduction that reads them. */
static void clear_virial(dem_sim *sim, size_t a0, size_t a1, int virial) {
  if (virial) memset(sim->s.virial + 6 * a0, 0, 6 * (a1 - a0) * sizeof(double));
}

static void clear_forces(dem_sim *sim, size_t a0, size_t a1, int virial) {
  memset(sim->ft6 + 6 * a0, 0, 6 * (a1 - a0) * sizeof(double));
  clear_virial(sim, a0, a1, virial);
}

/* Margin of the screening shortcut over round-off in gaps and distances. */
#define REACH_MARGIN_M 1e-12

/* Every thread folds the team's displacements into its own reach. */
static void update_reach(dem_sim *sim, dem_worker *w) {
  for (int t = 0; t < sim->nthreads; t++)
    if (sim->workers[t].max_disp_sq > w->reach_sq)
      w->reach_sq = sim->workers[t].max_disp_sq;
}

static void pair_forces(dem_sim *sim, int tid, int history_update,
                        int virial) {
  dem_state *s = &sim->s;
  dem_worker *w = &sim->workers[tid];
  dem_screen_update(sim, w, sqrt(w->reach_sq) + REACH_MARGIN_M);
  dem_force_view v = {
      .pos4 = sim->pos4, .kin = sim->kin, .cand_p = w->cand_p,
      .cand_i = w->cand_i, .cand_n = w->cand_n, .jn = sim->nl.jn,
      .shift = sim->nl.shift, .shift_x = sim->shift_x,
      .shift_y = sim->shift_y, .hist = sim->nl.hist, .touch = sim->nl.touch,
      .history_update = history_update};
  double *vir = NULL;
  if (virial) vir = tid == 0 ? s->virial : w->buf + 6 * s->n;
  dem_force_accum acc = {tid == 0 ? sim->ft6 : w->buf, vir, 0};
  sim->law->pair_loop(sim->coeffs, &v, &acc);
  w->contacts = acc.contacts;
}

/* ft += b over one range of interleaved fx fy fz tx ty tz values; b is
** zeroed for the next step. */
static void take_buffer(size_t k0, size_t k1, double *restrict b,
                        double *restrict ft) {
  for (size_t k = k0; k < k1; k++) {
    ft[k] += b[k];
    b[k] = 0.0;
  }
}

/* Forces and torques of grains a0..a1: thread 0's sums (in place) plus
** the other threads' buffers in thread order (deterministic), each buffer
** zeroed for the next step. */
static void reduce_forces(dem_sim *sim, size_t a0, size_t a1, int virial) {
  dem_state *s = &sim->s;
  size_t n = s->n;
  for (int t = 1; t < sim->nthreads; t++) {
    double *b = sim->workers[t].buf;
    take_buffer(6 * a0, 6 * a1, b, sim->ft6);
    if (virial) {
      double *src = b + 6 * n;
      for (size_t i = 6 * a0; i < 6 * a1; i++) {
        s->virial[i] += src[i];
        src[i] = 0.0;
      }
    }
  }
}

/* One wall (fix wall/gran) on one mobile grain near it: del is the
** centre minus its foot on the plane, as FixWallGran::post_force forms it
** (for yplane ylo yhi, y - ylo or -(yhi - y), which is y - yhi exactly). */
static int wall_contact(dem_sim *sim, dem_wall *w, size_t i,
                        int history_update) {
  const dem_state *s = &sim->s;
  double d = sim->pos4[4 * i + w->axis] - w->pos_m;
  double *h = w->hist + 3 * i;
  if (d * d > s->radius[i] * s->radius[i]) {
    if (w->touch[i]) {
      h[0] = h[1] = h[2] = 0.0;
      w->touch[i] = 0;
    }
    return 0;
  }
  double del[3] = {0.0, 0.0, 0.0};
  del[w->axis] = d;
  const double *k8 = sim->kin + 8 * i;
  double *f6 = sim->ft6 + 6 * i;
  sim->law->wall(w->coeffs, del, s->radius[i], s->mass[i], k8, k8 + 3, h,
                 history_update, f6, f6 + 3);
  w->touch[i] = 1;
  return 1;
}

/* A grain touches a wall only within R of it, and no grain moves more
** than skin/2 between builds (the rebuild rule), so only grains within
** R + skin/2 of it at the build can touch it before the next: each wall
** is evaluated on those (with a whole skin of margin), in slot order, the
** same grains in the same order as testing every grain, without reading
** every grain's position, radius and flags on every step. */
void dem_sim_index_walls(dem_sim *sim) {
  const dem_state *s = &sim->s;
  for (int q = 0; q < sim->nwalls; q++) {
    dem_wall *w = &sim->walls[sim->wall_on[q]];
    const double *hold = w->axis == 1 ? sim->nl.yhold : sim->nl.zhold;
    size_t k = 0;
    if (hold)
      for (size_t i = 0; i < s->n; i++)
        if (!sim->frozen[i] &&
            (w->side * (hold[i] - w->pos_m) <= s->radius[i] + sim->p.skin_m ||
             w->touch[i]))
          w->cand[k++] = (int)i;
    w->cand_n = k;
  }
}

/* The first candidate of wall w at or after grain a. */
static size_t wall_first(const dem_wall *w, size_t a) {
  size_t lo = 0, hi = w->cand_n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if ((size_t)w->cand[mid] < a) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/* fix freeze (force and torque of frozen grains zeroed), then fix gravity.
** A grain is mobile where its kick factor dt/2m is non-zero (frozen grains
** get 0, dem_sim_refresh_kicks): multiplying by a 1 or 0 keeps the loop
** free of branches. */
static void freeze_and_gravity(size_t a0, size_t a1,
                               const double *restrict kick_f,
                               const double *restrict kin, const double g[3],
                               double *restrict ft) {
  const double gx = g[0], gy = g[1], gz = g[2];
  for (size_t i = a0; i < a1; i++) {
    /* 1 or 0: exact for mobile grains; a frozen grain's zeroed force may
    ** come out as -0.0, which nothing reads */
    double keep = kick_f[i] != 0.0 ? 1.0 : 0.0;
    double *f = ft + 6 * i, m = kin[8 * i + 6];
    f[0] = f[0] * keep + m * gx;
    f[1] = f[1] * keep + m * gy;
    f[2] = f[2] * keep + m * gz;
    f[3] *= keep;
    f[4] *= keep;
    f[5] *= keep;
  }
}

/* fix wall/gran of each wall, in the deck's order, on its candidates among
** grains a0..a1; returns the wall contacts. */
static size_t plane_walls(dem_sim *sim, size_t a0, size_t a1,
                          int history_update) {
  size_t walls = 0;
  for (int q = 0; q < sim->nwalls; q++) {
    dem_wall *w = &sim->walls[sim->wall_on[q]];
    for (size_t k = wall_first(w, a0); k < w->cand_n && (size_t)w->cand[k] < a1;
         k++)
      walls += (size_t)wall_contact(sim, w, (size_t)w->cand[k],
                                    history_update);
  }
  return walls;
}

/* The fixes in the deck's order on grains a0..a1: walls, then fix freeze
** (frozen grains' force and torque zeroed), then fix gravity on every
** grain; returns the wall contacts. */
static size_t fixes_post_force(dem_sim *sim, size_t a0, size_t a1,
                               int history_update) {
  size_t walls = plane_walls(sim, a0, a1, history_update);
  freeze_and_gravity(a0, a1, sim->kick_f, sim->kin, sim->g_acc, sim->ft6);
  return walls;
}

/* Thread 0 rebuilds while the others wait; all see the same outcome. */
static int team_rebuild(team_job *job, int tid, long long step) {
  dem_sim *sim = job->sim;
  dem_pool_barrier(sim->pool);
  if (tid == 0) {
    sim->rebuild_step = step;
    int sort = sim->p.sort_every > 0 &&
               (sim->rebuild_count == 0 ||
                ++sim->rebuilds_since_sort >= sim->p.sort_every);
    if (sort) sim->rebuilds_since_sort = 0;
    if (dem_neighbor_rebuild(sim, sort, job->err)) job->failed = 1;
  }
  dem_pool_barrier(sim->pool);
  return job->failed;
}

static int need_rebuild(const dem_sim *sim) {
  double trig = 0.25 * sim->p.skin_m * sim->p.skin_m;
  for (int t = 0; t < sim->nthreads; t++)
    if (sim->workers[t].max_disp_sq > trig) return 1;
  return 0;
}

/* Displacements since the build without moving (setup evaluations, e.g.
** after a perturbation moved grains at the end of the last step). */
static void note_displacements(dem_sim *sim, dem_worker *w) {
  const dem_state *s = &sim->s;
  const dem_nlist *nl = &sim->nl;
  double maxsq = 0;
  for (size_t i = w->a0; i < w->a1; i++) {
    double dx = s->x[i] - nl->xhold[i], dy = s->y[i] - nl->yhold[i];
    double dz = s->z[i] - nl->zhold[i];
    double rsq = dx * dx + dy * dy + dz * dz;
    if (rsq > maxsq) maxsq = rsq;
    if (rsq > sim->disp_sq[i]) sim->disp_sq[i] = rsq;
  }
  w->max_disp_sq = maxsq;
}

static void team_setup(void *arg, int tid) {
  team_job *job = arg;
  dem_sim *sim = job->sim;
  int virial = job->virial_every > 0;
  if (!job->dry && team_rebuild(job, tid, sim->step)) return;
  dem_worker *w = &sim->workers[tid];
  dem_sim_refresh_packed(sim, w->a0, w->a1);
  clear_forces(sim, w->a0, w->a1, virial);
  note_displacements(sim, w);
  dem_pool_barrier(sim->pool);
  update_reach(sim, w);
  pair_forces(sim, tid, 0, virial);
  dem_pool_barrier(sim->pool);
  reduce_forces(sim, w->a0, w->a1, virial);
  w->wall_contacts = fixes_post_force(sim, w->a0, w->a1, 0);
  sync_state(sim, w->a0, w->a1);
}

/* The second half of fix nve/sphere on the packed state. */
static void final_integrate(dem_sim *sim, size_t a0, size_t a1) {
  const double *restrict kf = sim->kick_f, *restrict kr = sim->kick_r,
                         *restrict ft = sim->ft6;
  double *restrict kin = sim->kin;
  for (size_t i = a0; i < a1; i++)
    kick_vw(kin + 8 * i, ft + 6 * i, kf[i], kr[i]);
}

/* From fix freeze and gravity to the next step's drift in one pass over
** grains a0..a1, where no perturbation falls between the halves: each
** grain gets the operations of freeze_and_gravity, final_integrate,
** initial_integrate and clear_forces (the forces, not the virial) in that
** order, so the bits are those of the separate loops, with one trip
** through the grain's arrays instead of four.  Returns the largest squared
** displacement since the build, as initial_integrate. */
static double turn_over(dem_sim *sim, size_t a0, size_t a1) {
  const double *restrict kf = sim->kick_f, *restrict kr = sim->kick_r;
  const double dt = sim->dt;
  const double *restrict xh = sim->nl.xhold, *restrict yh = sim->nl.yhold,
                         *restrict zh = sim->nl.zhold;
  double *restrict q = sim->pos4, *restrict kin = sim->kin,
                   *restrict ft = sim->ft6, *restrict disp = sim->disp_sq;
  const v2d gxy = {sim->g_acc[0], sim->g_acc[1]};
  const double gz = sim->g_acc[2];
  double maxsq = 0;
  for (size_t i = a0; i < a1; i++) {
    double *v = kin + 8 * i, *f = ft + 6 * i, *x = q + 4 * i;
    double keep = kf[i] != 0.0 ? 1.0 : 0.0, m = v[6];
    /* the fixed forces stay in registers: stored and reloaded as pairs
    ** across the stores, they would stall store forwarding */
    v2d f01 = load2(f) * keep + m * gxy, f34 = load2(f + 3) * keep;
    double f2 = f[2] * keep + m * gz, f5 = f[5] * keep;
    v2d f23 = {f2, f34[0]}, f45 = {f34[1], f5}, kvw = {kf[i], kr[i]};
    for (int half = 0; half < 2; half++) {
      store2(v, load2(v) + kf[i] * f01);
      store2(v + 2, load2(v + 2) + kvw * f23);
      store2(v + 4, load2(v + 4) + kr[i] * f45);
    }
    double rsq = drift(x, v, keep * dt, xh[i], yh[i], zh[i]); /* dt or 0 */
    maxsq = rsq > maxsq ? rsq : maxsq;
    disp[i] = rsq > disp[i] ? rsq : disp[i];
    store2(f, (v2d){0.0, 0.0});
    store2(f + 2, (v2d){0.0, 0.0});
    store2(f + 4, (v2d){0.0, 0.0});
  }
  return maxsq;
}

/* Grains per tile of the per-grain phases: the end of one step and the
** start of the next run tile by tile, so that a tile's arrays are still in
** cache from one phase to the next (at 32,256 grains they no longer fit in
** the caches whole).  Without a perturbation between the halves the
** phases from fix freeze to the drift are one loop (turn_over), otherwise
** each is its own vectorised loop; either way the per-grain operations and
** their order are those of LAMMPS's fixes, so the results are the same. */
#define TILE_GRAINS 256

typedef struct step_plan {
  int virial_now, virial_next; /* this step samples the virial; the next */
  int perturb_now;
  uint64_t perturb_key;
  int start_next;              /* the next step's first half follows */
} step_plan;

/* The grain phases after the force evaluation of one step, then (if
** start_next) the first half of the next step, tile by tile. */
static void grain_phases(dem_sim *sim, dem_worker *w, const step_plan *sp) {
  size_t walls = 0;
  double maxsq = 0;
  for (size_t t0 = w->a0; t0 < w->a1; t0 += TILE_GRAINS) {
    size_t t1 = t0 + TILE_GRAINS < w->a1 ? t0 + TILE_GRAINS : w->a1;
    reduce_forces(sim, t0, t1, sp->virial_now);
    if (sp->start_next && !sp->perturb_now) {
      walls += plane_walls(sim, t0, t1, 1);
      double m = turn_over(sim, t0, t1); /* forces cleared there */
      maxsq = m > maxsq ? m : maxsq;
      clear_virial(sim, t0, t1, sp->virial_next);
      continue;
    }
    walls += fixes_post_force(sim, t0, t1, 1);
    final_integrate(sim, t0, t1);
    if (sp->perturb_now) dem_perturb_grains(sim, t0, t1, sp->perturb_key);
    if (!sp->start_next) continue;
    double m = initial_integrate(sim, t0, t1);
    maxsq = m > maxsq ? m : maxsq;
    clear_forces(sim, t0, t1, sp->virial_next);
  }
  w->wall_contacts = walls;
  if (sp->start_next) w->max_disp_sq = maxsq;
}

static int virial_at(const team_job *job, long long step) {
  return job->virial_every > 0 && step % job->virial_every == 0;
}

/* One chunk of steps on the team.  Per grain, a step is: first half of
** the integrator, [barrier, rebuild check, pair forces, barrier], reduce,
** fixes, second half, perturbation; grain_phases runs the part after the
** second barrier together with the next step's first half. */
static void team_steps(void *arg, int tid) {
  team_job *job = arg;
  dem_sim *sim = job->sim;
  dem_worker *w = &sim->workers[tid];
  int perturb_on = sim->p.perturbation_m > 0;
  int sparse = sim->p.perturbation_fraction < 1;
  /* a ramp's gravity changes every step: thread 0 sets it between the
  ** barriers, where nobody reads it (only the fixes after the second do) */
  int ramp_on = ramp_in(sim, job->step0, job->nsteps);
  /* per-grain caches (after a checkpoint restore nothing else fills them;
  ** the team meets at a barrier before anyone reads another's grains) */
  dem_sim_refresh_kicks(sim, w->a0, w->a1);
  dem_sim_refresh_packed(sim, w->a0, w->a1);
  if (job->nsteps > 0) {
    w->max_disp_sq = initial_integrate(sim, w->a0, w->a1);
    clear_forces(sim, w->a0, w->a1, virial_at(job, job->step0 + 1));
  }
  for (long k = 0; k < job->nsteps; k++) {
    long long step = job->step0 + k + 1;
    dem_pool_barrier(sim->pool);
    if (need_rebuild(sim)) {
      /* the rebuild works on s and refreshes the packed state from it */
      sync_state(sim, w->a0, w->a1);
      if (team_rebuild(job, tid, step)) return;
      w = &sim->workers[tid];
    }
    update_reach(sim, w);
    if (ramp_on && tid == 0) set_gravity_at(sim, step);
    step_plan sp = {.virial_now = virial_at(job, step),
                    .virial_next = virial_at(job, step + 1),
                    .perturb_now = perturb_on &&
                                   step % sim->perturb_every_run == 0,
                    .start_next = k + 1 < job->nsteps};
    if (sp.perturb_now)
      sp.perturb_key = dem_rng_step_key(sim->p.seed, (uint64_t)step);
    pair_forces(sim, tid, 1, sp.virial_now);
    if (sp.perturb_now && sparse && tid == 0)
      dem_perturb_choose(sim, sp.perturb_key);
    dem_pool_barrier(sim->pool);
    grain_phases(sim, w, &sp);
  }
  sync_state(sim, w->a0, w->a1);
}

/* ------------------------------------------------------------ runs */

static int ensure_virial(dem_sim *sim, cr_error *err) {
  if (sim->s.virial) return 0;
  sim->s.virial = calloc(6 * (sim->s.n ? sim->s.n : 1), sizeof(double));
  if (!sim->s.virial)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory (virial)");
  return 0;
}

static void sum_contacts(dem_sim *sim) {
  size_t c = 0;
  for (int t = 0; t < sim->nthreads; t++)
    c += sim->workers[t].contacts + sim->workers[t].wall_contacts;
  sim->contacts_last = c;
}

static int do_setup(dem_sim *sim, long virial_every, cr_error *err) {
  team_job job = {.sim = sim, .setup = 1, .virial_every = virial_every,
                  .err = err};
  if (virial_every && ensure_virial(sim, err)) return -1;
  dem_pool_run(sim->pool, team_setup, &job);
  if (job.failed) return -1;
  sum_contacts(sim);
  sim->need_setup = sim->need_rebuild = 0;
  return 0;
}

int dem_sim_run(dem_sim *sim, long steps, const dem_observer *obs,
                const cr_run_ctx *ctx, cr_error *err) {
  if (steps < 0)
    return cr_error_set(err, CR_EINVAL, "params.steps", "must be >= 0");
  long every = obs && obs->fn && obs->every > 0 ? obs->every : 0;
  long vevery = every && obs->need_virial ? every : 0;
  if (vevery && ensure_virial(sim, err)) return err->code;
  if (sim->p.perturbation_m > 0 && sim->p.perturbation_fraction < 1 &&
      dem_perturb_reserve(sim, err))
    return err->code;
  if (sim->p.tilt_ramp.steps > 0) set_gravity_at(sim, sim->step);
  if (sim->need_setup &&
      do_setup(sim, vevery && sim->step % vevery == 0 ? 1 : 0, err))
    return err->code;
  long chunk_max = (long)(CHUNK_GRAIN_STEPS / (sim->s.n + 1)) + 1;
  long done = 0;
  while (done < steps) {
    if (cr_run_cancelled(ctx))
      return cr_error_set(err, CR_ECANCELLED, "", "cancelled at step %lld",
                          sim->step);
    long chunk = steps - done < chunk_max ? steps - done : chunk_max;
    if (every) {
      long to_obs = every - (long)(sim->step % every);
      if (to_obs < chunk) chunk = to_obs;
    }
    team_job job = {.sim = sim, .nsteps = chunk, .step0 = sim->step,
                    .virial_every = vevery, .err = err};
    dem_pool_run(sim->pool, team_steps, &job);
    if (job.failed) return err->code ? err->code : CR_EINTERNAL;
    sim->step += chunk;
    done += chunk;
    sum_contacts(sim);
    if (every && sim->step % every == 0) {
      int rc = obs->fn(obs->user, sim, err);
      if (rc) {
        if (err && err->code == CR_OK)
          cr_error_set(err, (cr_code)rc, "", "stopped by the observer");
        return rc;
      }
    }
    cr_run_progress(ctx, (double)done / (double)steps, "dem steps");
  }
  return 0;
}

int dem_sim_compute_virial(dem_sim *sim, cr_error *err) {
  if (ensure_virial(sim, err)) return -1;
  if (sim->need_rebuild) {
    sim->rebuild_step = sim->step;
    if (dem_neighbor_rebuild(sim, sim->p.sort_every > 0, err)) return -1;
    sim->need_rebuild = 0;
  }
  /* Evaluate at the current state without keeping anything but the
  ** virial: forces, torques, history and touch flags are restored. */
  size_t n = sim->s.n, np = sim->nl.npairs, nw = DEM_WALLS_MAX;
  double *save = malloc((6 * n + 3 * np + 3 * nw * n + 1) * sizeof(double));
  unsigned char *tsave = malloc(np + nw * n + 1);
  if (!save || !tsave) {
    free(save);
    free(tsave);
    return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  }
  dem_state *s = &sim->s;
  double *arr[6] = {s->fx, s->fy, s->fz, s->tx, s->ty, s->tz};
  for (int k = 0; k < 6; k++) memcpy(save + k * n, arr[k], n * sizeof(double));
  memcpy(save + 6 * n, sim->nl.hist, 3 * np * sizeof(double));
  memcpy(tsave, sim->nl.touch, np);
  for (size_t k = 0; k < nw; k++) {
    memcpy(save + 6 * n + 3 * np + 3 * k * n, sim->walls[k].hist,
           3 * n * sizeof(double));
    memcpy(tsave + np + k * n, sim->walls[k].touch, n);
  }
  team_job job = {.sim = sim, .setup = 1, .dry = 1, .virial_every = 1,
                  .err = err};
  dem_pool_run(sim->pool, team_setup, &job);
  for (int k = 0; k < 6; k++) memcpy(arr[k], save + k * n, n * sizeof(double));
  memcpy(sim->nl.hist, save + 6 * n, 3 * np * sizeof(double));
  memcpy(sim->nl.touch, tsave, np);
  for (size_t k = 0; k < nw; k++) {
    memcpy(sim->walls[k].hist, save + 6 * n + 3 * np + 3 * k * n,
           3 * n * sizeof(double));
    memcpy(sim->walls[k].touch, tsave + np + k * n, n);
  }
  free(save);
  free(tsave);
  return 0;
}

/* ------------------------------------------------------------ measures */

static int pair_delta(const dem_sim *sim, size_t i, int p, double *delta) {
  const dem_state *s = &sim->s;
  int j = sim->nl.jn[p];
  unsigned c = sim->nl.shift[p];
  double dx = s->x[i] - (s->x[j] + sim->shift_x[c]);
  double dy = s->y[i] - (s->y[j] + sim->shift_y[c]);
  double dz = s->z[i] - s->z[j];
  double rsq = dx * dx + dy * dy + dz * dz, rs = s->radius[i] + s->radius[j];
  if (!(rsq < rs * rs)) return 0;
  *delta = rs - sqrt(rsq);
  return 1;
}

/* Centre minus foot on the plane of wall w, along its axis, m. */
static double wall_gap(const dem_state *s, const dem_wall *w, size_t i) {
  return (w->axis == 1 ? s->y[i] : s->z[i]) - w->pos_m;
}

void dem_sim_energy(const dem_sim *sim, dem_energy *out) {
  const dem_state *s = &sim->s;
  memset(out, 0, sizeof *out);
  double lx = s->hi[0] - s->lo[0], ly = s->hi[1] - s->lo[1];
  for (size_t i = 0; i < s->n; i++) {
    if (sim->frozen[i]) continue;
    double m = s->mass[i], r = s->radius[i];
    out->kinetic_J +=
        0.5 * m * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
    out->rotational_J += 0.5 * INERTIA * m * r * r *
                         (s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] +
                          s->wz[i] * s->wz[i]);
    double xu = s->x[i] + s->ix[i] * lx, yu = s->y[i] + s->iy[i] * ly;
    out->gravity_J -= m * (sim->g_acc[0] * xu + sim->g_acc[1] * yu +
                           sim->g_acc[2] * s->z[i]);
    for (int q = 0; q < sim->nwalls; q++) {
      const dem_wall *w = &sim->walls[sim->wall_on[q]];
      double d = wall_gap(s, w, i);
      if (d * d <= r * r)
        out->elastic_J += sim->law->wall_energy(w->coeffs, r - fabs(d), r);
    }
  }
  if (sim->need_rebuild || !sim->nl.first) return; /* no list yet */
  for (size_t i = 0; i < sim->nl.n; i++)
    for (int p = sim->nl.first[i]; p < sim->nl.first[i + 1]; p++) {
      double delta;
      if (pair_delta(sim, i, p, &delta))
        out->elastic_J += sim->law->pair_energy(
            sim->coeffs, delta, s->radius[i], s->radius[sim->nl.jn[p]]);
    }
}

size_t dem_sim_contacts(const dem_sim *sim, int *per_grain) {
  const dem_state *s = &sim->s;
  size_t total = 0;
  if (per_grain) memset(per_grain, 0, s->n * sizeof *per_grain);
  if (!sim->need_rebuild && sim->nl.first)
    for (size_t i = 0; i < sim->nl.n; i++)
      for (int p = sim->nl.first[i]; p < sim->nl.first[i + 1]; p++) {
        double delta;
        if (!pair_delta(sim, i, p, &delta)) continue;
        total++;
        if (per_grain) {
          per_grain[i]++;
          per_grain[sim->nl.jn[p]]++;
        }
      }
  for (int q = 0; q < sim->nwalls; q++)
    for (size_t i = 0; i < s->n; i++) {
      double d = wall_gap(s, &sim->walls[sim->wall_on[q]], i);
      if (sim->frozen[i] || d * d > s->radius[i] * s->radius[i]) continue;
      total++;
      if (per_grain) per_grain[i]++;
    }
  return total;
}
